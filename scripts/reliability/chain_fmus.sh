#!/usr/bin/env bash
# Builds the two pythonfmu FMUs of the drivetrain chain (DcMotor.fmu,
# LoadMachine.fmu from scripts/reliability/chain/*.py) into DIR (argument),
# installing pythonfmu into the project's .venv when it is missing. They are
# build products: never committed. Prints the venv's python.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
dir="$1"
mkdir -p "$dir"
python="$("$root/scripts/venv.sh")"
"$python" -c 'import pythonfmu' 2>/dev/null ||
  "$python" -m pip install --quiet --disable-pip-version-check -r "$root/scripts/reliability/chain/requirements.txt" >&2
for src in dc_motor:DcMotor load_machine:LoadMachine; do
  file="$root/scripts/reliability/chain/${src%%:*}.py" fmu="$dir/${src##*:}.fmu"
  if [ ! -f "$fmu" ] || [ "$file" -nt "$fmu" ]; then
    "$(dirname "$python")/pythonfmu" build -f "$file" -d "$dir" >&2
  fi
done
echo "$python"
