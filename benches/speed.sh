#!/usr/bin/env bash
# Speed of the Rust model against the plain NumPy/SciPy baseline
# (benches/baseline_scipy.py), both on the default (paper) case: healthy,
# 30 N·m, 1000 rpm, default tolerance, one core each.
#
#   benches/speed.sh            # from anywhere inside the checkout
#   SPEED_RECORD=1.0 benches/speed.sh   # SciPy recorded seconds (default 0.3)
#
# Prints the Rust bench line (`cargo bench --bench simulate`), the SciPy
# figures, and the ratio of simulated seconds per wall-clock second, Rust
# over SciPy. If the Rust bench is missing or fails, says so and still runs
# the baseline. The two runs simulate different spans (Rust: 0.2 s settling
# + 1.0 s recorded, best of 3; SciPy: 0.2 s + SPEED_RECORD, one run); at
# constant speed the cost per simulated second does not depend on the span.
set -euo pipefail

cd "$(dirname "$0")/.."

record="${SPEED_RECORD:-0.3}"
gearbox="${CARGO_TARGET_DIR:-target}/release/gearbox"

echo "== cargo build --release" >&2
cargo build --release --quiet

python="$(scripts/venv.sh)"

rust_rate=""
echo "== cargo bench --bench simulate" >&2
if [ -f benches/simulate.rs ] && grep -q '^name = "simulate"' Cargo.toml; then
  if bench_out="$(cargo bench --quiet --bench simulate)"; then
    printf '%s\n' "$bench_out" | grep '^rust:' || true
    rust_line="$(printf '%s\n' "$bench_out" | grep '^rust: sim_s_per_wall_s=' | tail -n 1 || true)"
    if [ -n "$rust_line" ]; then
      rust_rate="$(printf '%s\n' "$rust_line" | sed -n 's/.*sim_s_per_wall_s=\([-+0-9.eE]*\).*/\1/p')"
    else
      echo "rust: the simulate bench printed no 'rust: sim_s_per_wall_s=' line"
    fi
  else
    echo "rust: cargo bench --bench simulate failed (see above); no Rust figure"
  fi
else
  echo "rust: no simulate bench yet (benches/simulate.rs with [[bench]] name = \"simulate\"); no Rust figure"
fi

echo "== benches/baseline_scipy.py --duration $record" >&2
py_json="$("$python" benches/baseline_scipy.py --gearbox "$gearbox" \
  --duration "$record" --json)"
py_summary="$(printf '%s' "$py_json" | "$python" -c '
import json, sys
r = json.load(sys.stdin)
p = r["peak_velocity_mm_s"]
print("scipy: sim_s_per_wall_s=%.4f rhs=%d wall_s=%.2f simulated_s=%.3f rtol=%g "
      "stiffness_steps=%s peaks_mm_s sun=%.3f planet1=%.3f ring=%.3f" % (
          r["sim_s_per_wall_s"], r["rhs_evaluations"], r["wall_s"], r["simulated_s"],
          r["rtol"], r["stiffness_steps"], p["sun.rotating.vy"], p["planet[1].vy"],
          p["ring.rotating.vy"]))
print(r["sim_s_per_wall_s"])
')"
printf '%s\n' "$py_summary" | head -n 1
py_rate="$(printf '%s\n' "$py_summary" | tail -n 1)"

if [ -n "$rust_rate" ]; then
  awk -v r="$rust_rate" -v p="$py_rate" 'BEGIN {
    printf "ratio: rust/scipy = %.1f (rust %.3f, scipy %.4f simulated s per wall s)\n", r / p, r, p
  }'
else
  echo "ratio: n/a (no Rust figure)"
fi
