#!/usr/bin/env bash
# The main job on the paper's default case: builds everything and the FMU,
# runs the healthy-vs-cracked paper case through the FMU (fmpy) and through
# the CLI, and writes the figures and data of the stiffness models, the modal
# analysis, the time response, the drivetrain co-simulation and the drivetrain
# as an SSP system (libcosim and fmpy) into out/ (or $1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out}"
cd "$root"
python="$("$root/scripts/venv.sh")"
"$root/scripts/cross.sh"
cargo build --release --workspace
cargo run --release -q -p fmu_build
cargo run --release -q -p fmu_build -- --ports torque
cargo run --release -q -p fmu_build -- --ports speed
mkdir -p "$out"
bin="$root/target/release/gearbox"
"$python" examples/fmu_paper_case.py --fmu target/fmu/PlanetaryGearbox.fmu --out "$out"
"$bin" paper --out "$out/paper"
"$python" examples/plot_stiffness.py --gearbox "$bin" --out "$out"
"$python" examples/plot_modes.py --gearbox "$bin" --out "$out"
"$python" examples/plot_campbell.py --gearbox "$bin" --out "$out"
"$python" examples/plot_runup.py --gearbox "$bin" --out "$out"
"$python" examples/drivetrain_cosim.py --fmu target/fmu/PlanetaryGearbox.fmu --out "$out"
"$python" examples/drivetrain_system.py --out "$out/drivetrain_system"
"$python" examples/drivetrain_cycle.py --out "$out"
echo "figures and data written to $out"
