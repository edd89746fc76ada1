#!/usr/bin/env bash
# Runs the drivetrain chain (scripts/reliability/chain.py: a pythonfmu DC
# motor, the gearbox FMU and a pythonfmu load, stepped by fmpy in one Python
# process) RUNS times, each in a fresh process, and counts abnormal exits:
# a signal (SIGABRT from glibc's heap checks, SIGSEGV), a non-zero status, or
# a run that did not reach its last line ("chain: exit"). The stderr of every
# abnormal run is kept in $OUT/fail-<n>.log; with GDB=1 an aborted run is
# repeated under gdb for the native frames.
#
# Knobs (environment): RUNS (200), STEPS (200 steps of 1e-4 s), FREE (fmpy |
# instance | none: how the FMUs are freed before exit), ORDER (gearbox-last |
# gearbox-first), ONLY (all | gearbox | python), EXIT (normal | os: os._exit
# after flushing), SHIM (1: preload chain/no_pythonfmu_finalize.c, the control
# experiment that removes pythonfmu's use-after-free at exit), GEARBOX_FMU (default: built
# by fmu_build into target/fmu), OUT (target/reliability/chain).
#
# Prints one summary line: "chain ...: RUNS runs, A aborts, S other signals,
# E error exits, I incomplete; T s". Exit status 1 if any run was abnormal.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
RUNS="${RUNS:-200}" STEPS="${STEPS:-200}" FREE="${FREE:-fmpy}" ORDER="${ORDER:-gearbox-last}" ONLY="${ONLY:-all}"
out="${OUT:-$root/target/reliability/chain}"
mkdir -p "$out"
python="$("$root/scripts/reliability/chain_fmus.sh" "$out")"
gearbox="${GEARBOX_FMU:-$root/target/fmu/PlanetaryGearbox.fmu}"
[ -f "$gearbox" ] || cargo run --release -q -p fmu_build >/dev/null

preload=""
if [ "${SHIM:-0}" = 1 ]; then
  gcc -shared -fPIC -O2 -o "$out/no_pythonfmu_finalize.so" scripts/reliability/chain/no_pythonfmu_finalize.c
  preload="$out/no_pythonfmu_finalize.so"
fi
aborts=0 signals=0 errors=0 incomplete=0
start=$(date +%s)
for i in $(seq 1 "$RUNS"); do
  tmp="$(mktemp -d)"
  set +e
  LD_PRELOAD="$preload" "$python" -X faulthandler scripts/reliability/chain.py --gearbox "$gearbox" \
    --motor "$out/DcMotor.fmu" --load "$out/LoadMachine.fmu" --steps "$STEPS" \
    --free "$FREE" --order "$ORDER" --only "$ONLY" --exit "${EXIT:-normal}" --out "$tmp/chain.csv" --tmp "$tmp" \
    >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  set -e
  kind=""
  if [ $rc -eq 134 ] || [ $rc -eq 262 ]; then kind=abort; aborts=$((aborts + 1))
  elif [ $rc -gt 128 ]; then kind="signal $((rc - 128))"; signals=$((signals + 1))
  elif [ $rc -ne 0 ]; then kind="exit $rc"; errors=$((errors + 1))
  elif ! grep -q '^chain: exit$' "$tmp/stdout"; then kind=incomplete; incomplete=$((incomplete + 1))
  fi
  if [ -n "$kind" ]; then
    { echo "run $i: $kind"; cat "$tmp/stdout" "$tmp/stderr"; } >"$out/fail-$i.log"
    echo "run $i: $kind: $(grep -m1 -E 'corrupted|free\(\)|malloc|Fatal|Error' "$tmp/stderr" || tail -1 "$tmp/stderr")"
    if [ "$kind" = abort ] && [ "${GDB:-0}" = 1 ]; then
      gdb -q -batch -ex run -ex bt -ex 'info sharedlibrary' --args "$python" scripts/reliability/chain.py \
        --gearbox "$gearbox" --motor "$out/DcMotor.fmu" --load "$out/LoadMachine.fmu" --steps "$STEPS" \
        --free "$FREE" --order "$ORDER" --only "$ONLY" --tmp "$tmp" >>"$out/fail-$i.log" 2>&1 || true
    fi
  fi
  rm -rf "$tmp"
done
bad=$((aborts + signals + errors + incomplete))
echo "chain (free $FREE, order $ORDER, only $ONLY, exit ${EXIT:-normal}${preload:+, shim}, $STEPS steps): $RUNS runs, $aborts aborts, $signals other signals, $errors error exits, $incomplete incomplete; $(( $(date +%s) - start )) s; logs in $out"
[ $bad -eq 0 ]
