#!/usr/bin/env bash
# Memory and thread checks of the FMU's shared library (the shipped one, as
# fmu_build links it) through a small C master,
# scripts/reliability/fmu_driver.c:
#
#   memcheck  loop    instantiate/initialise/step/serialise/deserialise/free, LOOPS times
#   memcheck  dlopen  DLOPEN dlopen/dlsym/instantiate/free/dlclose cycles
#   memcheck  threads THREADS instances stepped on as many threads
#   memcheck  corrupt truncated, bit-flipped, other-GUID, future-version and
#                     huge-length serialised states (SAMPLE payload bit flips)
#   memcheck  panic   the state that once made fmi2DoStep panic (finding F4a,
#                     now refused): no leak; what the library prints
#   memcheck  fuzz    the Rust property fuzzer (tests/fmi_fuzz.rs), FUZZ_VG_CASES
#                     cases of 3 instances on 3 threads
#   helgrind  threads THREADS instances on as many threads: data races
#   helgrind  fuzz    the Rust fuzzer under helgrind (FUZZ_VG_CASES cases); only
#                     reports that reach FMU code count (the harness's own
#                     std::sync locks are futex-based and invisible to helgrind)
#
# Expects: 0 memcheck errors, nothing definitely or indirectly lost, 0
# helgrind errors in the C driver and none reaching FMU code in the fuzzer,
# and every driver check passed. Logs go to $OUT (default
# target/reliability). Prints one summary line per run; exit status 1 if any
# expectation fails.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
out="${OUT:-$root/target/reliability}"
LOOPS="${LOOPS:-10}" DLOPEN="${DLOPEN:-1000}" THREADS="${THREADS:-4}" SAMPLE="${SAMPLE:-300}"
FUZZ_VG_CASES="${FUZZ_VG_CASES:-6}"
mkdir -p "$out"
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)"; exit 2; }

# The library the FMU ships: fmu_build links it with zig (glibc 2.17, no
# libgcc_s) under target/fmu_build/x86_64-unknown-linux-gnu; the host-linked one is
# used only where fmu_build fell back to the host's linker.
cargo build --release --lib
cargo run --release -q -p fmu_build >/dev/null
target="${CARGO_TARGET_DIR:-$root/target}"
lib="$target/fmu_build/x86_64-unknown-linux-gnu/release/libplanetary_gearbox.so"
[ -f "$lib" ] || lib="$target/release/libplanetary_gearbox.so"
echo "library under test: $lib"
fuzz_bin="$(cargo test --release --test fmi_fuzz --no-run 2>&1 | grep -o '[^ (]*/deps/fmi_fuzz-[0-9a-f]*' | tail -1)"
driver="$out/fmu_driver"
gcc -O1 -g -Wall -Wextra -o "$driver" scripts/reliability/fmu_driver.c -ldl -lpthread -lm

# GUID and value references from the committed model description (a test
# keeps it identical to what the library generates).
md="$root/modelDescription/modelDescription.xml"
guid="$(grep -o 'guid="[^"]*"' "$md" | head -1 | cut -d'"' -f2)"
vr_of() { grep -o "name=\"$1\" valueReference=\"[0-9]*\"" "$md" | grep -o '[0-9]*"$' | tr -d '"'; }
outs="$(grep 'causality="output"' "$md" | grep -o 'valueReference="[0-9]*"' | grep -o '[0-9]*')"
first="$(echo "$outs" | head -1)" last="$(echo "$outs" | tail -1)"
count="$(echo "$outs" | wc -l)"
if [ $((last - first + 1)) -ne "$count" ]; then
  echo "outputs are not contiguous value references"; exit 2
fi
args=("$lib" "$guid" "$(vr_of input_torque)" "$(vr_of input_speed)" "$first" "$last")
# The resources folder of the packaged FMU (fmi2Instantiate checks it).
rm -rf "$out/fmu" && mkdir -p "$out/fmu"
python3 -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' \
  "$root/target/fmu/PlanetaryGearbox.fmu" "$out/fmu"
export FMU_RESOURCES="file://$out/fmu/resources"

status=0
summary() { # tool mode log driver-output
  local tool="$1" mode="$2" log="$3" dout="$4"
  local errors definite indirect possible reachable checks
  errors="$(grep -o 'ERROR SUMMARY: [0-9,]* errors' "$log" | tail -1 | grep -o '[0-9,]*' | head -1 | tr -d ,)"
  checks="$(grep -o 'driver .*: [0-9]* checks, [0-9]* failures' "$dout" | tail -1)"
  if [ "$tool" = memcheck ]; then
    definite="$(grep -o 'definitely lost: [0-9,]* bytes in [0-9,]* blocks' "$log" | tail -1 | cut -d: -f2)"
    indirect="$(grep -o 'indirectly lost: [0-9,]* bytes in [0-9,]* blocks' "$log" | tail -1 | cut -d: -f2)"
    possible="$(grep -o 'possibly lost: [0-9,]* bytes in [0-9,]* blocks' "$log" | tail -1 | cut -d: -f2)"
    reachable="$(grep -o 'still reachable: [0-9,]* bytes in [0-9,]* blocks' "$log" | tail -1 | cut -d: -f2)"
    grep -q 'All heap blocks were freed' "$log" && definite=" 0 bytes in 0 blocks" indirect=" 0 bytes in 0 blocks" possible=" 0 bytes in 0 blocks" reachable=" 0 bytes in 0 blocks"
    echo "memcheck $mode: ${errors:-?} errors; definitely lost:${definite:- 0 bytes}; indirectly lost:${indirect:- 0 bytes}; possibly lost:${possible:- 0 bytes}; still reachable:${reachable:- 0 bytes}; $checks"
    case "$definite$indirect" in *" 0 bytes in 0 blocks"*" 0 bytes in 0 blocks"|"") ;; *) status=1 ;; esac
  elif [ "$mode" = fuzz ]; then
    # The Rust harness synchronises through std::sync::Mutex, atomics and
    # channels (futex-based, invisible to helgrind), so helgrind reports its
    # own bookkeeping; what counts is a report whose stacks reach FMU code.
    local contexts fmu
    contexts="$(grep -o 'errors from [0-9,]* contexts' "$log" | tail -1 | grep -o '[0-9,]*' | tr -d ,)"
    # The FMU's panic hook is one Box, installed under std's futex-based
    # Once by the first fmi2 call on some thread and dropped by the test
    # harness's main thread at exit (in this Rust process the FMU and the
    # harness share one std): such reports are counted apart.
    local counts fmu hook
    counts="$(awk '/^==[0-9]+== (Possible data race|Thread #[0-9]+)/{inb=1; hit=0; hook=0; next}
                inb && /install_quiet_panic_hook/{hook=1}
                inb && /planetary_gearbox|fmi2[A-Z]|libplanetary/{hit=1}
                inb && /^==[0-9]+== $/{if (hit && hook) h++; else if (hit) n++; inb=0} END{print n+0, h+0}' "$log")"
    fmu="${counts% *}" hook="${counts#* }"
    echo "helgrind fuzz: ${errors:-?} reports in ${contexts:-?} contexts, $fmu with FMU code in their stacks, $hook on the panic hook's hand-over (std's futex-based Once; the rest: the harness's futex-based locks and atomics, all invisible to helgrind); $checks"
    [ "$fmu" = 0 ] || status=1
    errors=0
  else
    echo "helgrind $mode: ${errors:-?} errors (races, lock-order violations, misuse of the pthread API); $checks"
  fi
  [ "${errors:-1}" = 0 ] || status=1
  grep -q ' 0 failures' "$dout" || status=1
}

run() { # tool mode n extra-valgrind-args...
  local tool="$1" mode="$2" n="$3"; shift 3
  local log="$out/$tool-$mode.log" dout="$out/$tool-$mode.out"
  set +e
  if [ "$mode" = fuzz ]; then
    FUZZ_CASES="$n" FUZZ_CALL_BOUND_S=600 valgrind --tool="$tool" "$@" --log-file="$log" \
      "$fuzz_bin" fuzz_c_abi_state_machine_and_outputs --exact --nocapture --test-threads=1 >"$dout" 2>&1
    # The harness's verdict stands in for the driver's count.
    if grep -q 'test result: ok. 1 passed' "$dout"; then
      echo "driver fuzz: $(grep -o '[0-9]* calls, [0-9]* failures' "$dout" | tail -1 | sed 's/calls/checks/')" >>"$dout"
    fi
  else
    valgrind --tool="$tool" "$@" --log-file="$log" "$driver" "$mode" "${args[@]}" "$n" >"$dout" 2>&1
  fi
  set -e
  summary "$tool" "$mode" "$log" "$dout"
  if [ "$mode" = panic ]; then grep '^panic:' "$dout" | sed 's/^/  /'; fi
}

memcheck=(--leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=definite,indirect --track-origins=yes)
start=$(date +%s)
run memcheck loop "$LOOPS" "${memcheck[@]}"
run memcheck dlopen "$DLOPEN" "${memcheck[@]}"
run memcheck threads "$THREADS" "${memcheck[@]}"
run memcheck corrupt "$SAMPLE" "${memcheck[@]}"
run memcheck panic 1 "${memcheck[@]}"
run memcheck fuzz "$FUZZ_VG_CASES" "${memcheck[@]}"
run helgrind threads "$THREADS"
run helgrind fuzz "$FUZZ_VG_CASES"
echo "valgrind checks done in $(( $(date +%s) - start )) s; logs in $out; $( [ $status = 0 ] && echo PASS || echo FAIL )"
exit $status
