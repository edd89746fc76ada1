#!/usr/bin/env bash
# Re-runs the reproduction of every finding (F1-F7, F2b, F4c of
# scripts/reliability/README.md: tests in tests/fmi_faults.rs, those still
# open marked #[ignore = "bug: ..."], and the C driver's panic mode) and says,
# for each, whether it still reproduces. A test that passes while still
# marked #[ignore] guards a fix: remove its #[ignore]. Exit status 0 either way.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
out="${OUT:-$target/reliability}"
mkdir -p "$out"

cargo build --release --lib >/dev/null 2>&1
tests=(
  tiny_positive_steps_are_accepted
  huge_steps_return_within_the_call_bound
  a_step_beyond_the_work_budget_ends_in_discard_at_the_time_reached
  raising_the_torque_after_initialisation_is_not_a_divergence
  degenerate_masses_are_refused_at_initialisation
  refitted_checksum_with_non_finite_values_is_refused
  refitted_checksum_with_non_finite_solver_or_output_values_is_refused
  inconsistent_state_is_refused_or_harmless
  every_state_the_fmu_hands_out_deserialises
)
for t in "${tests[@]}"; do
  log="$out/finding-$t.log"
  if cargo test --release --test fmi_faults -- --include-ignored --exact "$t" --test-threads=1 >"$log" 2>&1 \
    && grep -q 'test result: ok. 1 passed' "$log"; then
    echo "FIXED        $t"
  else
    echo "REPRODUCES   $t: $(grep -m1 -A1 "panicked at tests" "$log" | tail -1 | cut -c1-160)"
  fi
done

# F5: a caught panic stays off stderr (the library's own test, in a child process).
if cargo test --release --lib -- --exact fmi::c_api::tests::a_caught_panic_prints_nothing_and_keeps_its_message \
  >"$out/finding-f5.log" 2>&1 && grep -q 'test result: ok. 1 passed' "$out/finding-f5.log"; then
  echo "FIXED        a_caught_panic_prints_nothing_and_keeps_its_message"
else
  echo "REPRODUCES   a_caught_panic_prints_nothing_and_keeps_its_message: see $out/finding-f5.log"
fi

# F4a/F5: the inconsistent state that made fmi2DoStep panic, whose panic
# message went to stderr (the default panic hook): the C driver reports
# whether the state is refused now, or else what the library printed.
gcc -O1 -g -Wall -o "$out/fmu_driver" scripts/reliability/fmu_driver.c -ldl -lpthread -lm
md="$root/modelDescription/modelDescription.xml"
guid="$(grep -o 'guid="[^"]*"' "$md" | head -1 | cut -d'"' -f2)"
vr_of() { grep -o "name=\"$1\" valueReference=\"[0-9]*\"" "$md" | grep -o '[0-9]*"$' | tr -d '"'; }
outs="$(grep 'causality="output"' "$md" | grep -o 'valueReference="[0-9]*"' | grep -o '[0-9]*')"
"$out/fmu_driver" panic "$target/release/libplanetary_gearbox.so" "$guid" "$(vr_of input_torque)" \
  "$(vr_of input_speed)" "$(echo "$outs" | head -1)" "$(echo "$outs" | tail -1)" | sed 's/^/             /'
