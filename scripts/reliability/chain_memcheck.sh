#!/usr/bin/env bash
# The drivetrain chain (scripts/reliability/chain.py) under valgrind memcheck,
# exit path included: PYTHONMALLOC=malloc (so that valgrind sees Python's
# allocations) and a short run (STEPS, default 20 steps). Every error and
# every definitely/indirectly lost block is attributed by the objects in its
# stack: "gearbox" when a frame is in the gearbox FMU's library
# (PlanetaryGearbox.so), "pythonfmu" when one is in a pythonfmu FMU's library
# (DcMotor.so, LoadMachine.so: libpythonfmu-export), else "other" (the
# Python interpreter, ctypes/libffi, numpy, the loader).
#
# Knobs: STEPS, FREE, ORDER, ONLY, EXIT (as chain_repeat.sh), GEARBOX_FMU, OUT
# (target/reliability/chain). Log: $OUT/memcheck-chain.log. Prints one summary
# line; exit status 1 if any error or lost block reaches the gearbox library.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
STEPS="${STEPS:-20}" FREE="${FREE:-fmpy}" ORDER="${ORDER:-gearbox-last}" ONLY="${ONLY:-all}"
out="${OUT:-$root/target/reliability/chain}"
mkdir -p "$out"
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)"; exit 2; }
python="$("$root/scripts/reliability/chain_fmus.sh" "$out")"
gearbox="${GEARBOX_FMU:-$root/target/fmu/PlanetaryGearbox.fmu}"
[ -f "$gearbox" ] || cargo run --release -q -p fmu_build >/dev/null
log="$out/memcheck-chain${TAG:+-$TAG}.log"
tmp="$(mktemp -d)"
start=$(date +%s)
set +e
PYTHONMALLOC=malloc valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --num-callers=50 --error-limit=no --log-file="$log" \
  "$python" scripts/reliability/chain.py --gearbox "$gearbox" --motor "$out/DcMotor.fmu" \
  --load "$out/LoadMachine.fmu" --steps "$STEPS" --free "$FREE" --order "$ORDER" --only "$ONLY" --exit "${EXIT:-normal}" \
  --tmp "$tmp" >"$out/memcheck-chain.out" 2>&1
rc=$?
set -e
rm -rf "$tmp"
# Blocks are separated by valgrind's blank "==pid== " lines; a block with a
# stack ("at 0x"/"by 0x" lines) is an error or loss record, classified by
# the objects its frames name. The kinds per class go to $log.summary.
counts="$(awk -v summary="$log.summary" '
  function flush() {
    if (has) { c = gb ? "gearbox" : (pf ? "pythonfmu" : "other"); n[c]++; kinds[c ": " head]++ }
    has = 0; gb = 0; pf = 0; head = ""
  }
  /^==[0-9]+== $/ { flush(); next }
  head == "" { head = $0; sub(/^==[0-9]+== /, "", head); gsub(/[0-9,]+ bytes in [0-9,]+ blocks/, "N bytes in N blocks", head); sub(/ in loss record.*/, "", head) }
  /^==[0-9]+== +(at|by) 0x/ { has = 1 }
  /PlanetaryGearbox\.so|planetary_gearbox/ { gb = 1 }
  /DcMotor\.so|LoadMachine\.so|pythonfmu/ { pf = 1 }
  END { flush(); for (k in kinds) print kinds[k], k > summary; print n["gearbox"] + 0, n["pythonfmu"] + 0, n["other"] + 0 }' "$log")"
read -r gearbox_n pythonfmu_n other_n <<<"$counts"
errors="$(grep -o 'ERROR SUMMARY: [0-9,]* errors' "$log" | tail -1 | grep -o '[0-9,]*' | head -1 | tr -d ,)"
definite="$(grep -o 'definitely lost: [0-9,]* bytes in [0-9,]* blocks' "$log" | tail -1 | cut -d: -f2)"
echo "memcheck chain (free $FREE, only $ONLY, $STEPS steps): exit status $rc, ${errors:-?} errors (leaks of definite/indirect kind included; definitely lost:${definite:- 0 bytes}); reports by stack: $gearbox_n reach the gearbox library, $pythonfmu_n pythonfmu's, $other_n neither; $(grep -c '^chain: exit$' "$out/memcheck-chain.out" || true) clean exit line; $(( $(date +%s) - start )) s; log $log"
[ "$gearbox_n" = 0 ] && [ $rc -eq 0 ]
