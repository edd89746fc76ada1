#!/usr/bin/env bash
# Instruction counts (valgrind's callgrind), the measure a code change is
# judged by: free of the shared machine's noise, the same twice for the same
# binary and inputs.
#
#   benches/instructions.sh        # from anywhere inside the checkout
#
# Prints the instructions of stepping alone, the start left out as the
# difference of a longer and a shorter run:
#   - `gearbox simulate` of the paper's cracked case (the paper's unmodified
#     teeth, a crack in the sun) and of the defaults, at the default 57 kHz
#     sampling: 30 ms (0.05 s less 0.02 s, both after 5 ms of settling);
#   - the FMU's stepping at 1e-4 s communication steps against the native run
#     of the same span recorded at 10 kHz (the `fmu_step` bench's two
#     functions): 40 ms (0.05 s less 0.01 s), and their ratio.
# Needs valgrind (Debian: apt-get install valgrind). Not a test: no thresholds.
set -euo pipefail

cd "$(dirname "$0")/.."

if ! command -v valgrind > /dev/null; then
  echo "instructions.sh: valgrind is not installed (Debian: apt-get install valgrind)" >&2
  exit 1
fi

echo "== cargo build --release, cargo bench --bench fmu_step --no-run" >&2
cargo build --release --quiet
fmu_step="$(cargo bench --bench fmu_step --no-run 2>&1 \
  | sed -n 's/.*Executable benches\/fmu_step.rs (\(.*\))/\1/p' | tail -n 1)"
gearbox="${CARGO_TARGET_DIR:-target}/release/gearbox"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/paper_cracked.toml" <<'EOF'
"sun.tip_relief" = 0.0
"planet.tip_relief" = 0.0
"ring.tip_relief" = 0.0
"crack.gear" = "sun"
EOF

# Instructions of the command "$@" (callgrind's total, or within the functions
# matching $TOGGLE when it is set).
count() {
  local toggle=()
  [ -n "${TOGGLE:-}" ] && toggle=(--toggle-collect="$TOGGLE")
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "${toggle[@]}" "$@" 2>&1 >/dev/null \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

simulate() {
  local short long
  short="$(count "$gearbox" simulate "$@" --settle 0.005 --duration 0.02)"
  long="$(count "$gearbox" simulate "$@" --settle 0.005 --duration 0.05)"
  echo $((long - short))
}

cracked="$(simulate --config "$work/paper_cracked.toml")"
defaults="$(simulate)"
awk -v c="$cracked" -v d="$defaults" 'BEGIN {
  printf "gearbox simulate, 30 ms: paper cracked case %.1f M, defaults %.1f M\n", c / 1e6, d / 1e6
}'

fmu() {
  local short long
  short="$(FMU_STEP_DURATION=0.01 TOGGLE="*$1*" count "$fmu_step" --bench)"
  long="$(FMU_STEP_DURATION=0.05 TOGGLE="*$1*" count "$fmu_step" --bench)"
  echo $((long - short))
}

fmu_run="$(fmu fmu_run)"
native_run="$(fmu native_run)"
awk -v f="$fmu_run" -v n="$native_run" 'BEGIN {
  printf "FMU 1e-4 s doSteps, 40 ms: %.1f M; native run, 10 kHz samples: %.1f M; FMU/native = %.3f\n",
    f / 1e6, n / 1e6, f / n
}'
