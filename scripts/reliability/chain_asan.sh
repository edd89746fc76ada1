#!/usr/bin/env bash
# The drivetrain chain (scripts/reliability/chain.py) with AddressSanitizer.
#
# The gearbox library is built with `-Zsanitizer=address`, which needs a
# nightly rustc (`cargo +nightly`; stable rustc refuses -Z flags). Only the
# crate and its dependencies are instrumented: std stays as shipped (its
# instrumented build needs `-Zbuild-std` and the rust-src component). The
# cdylib does not carry the ASan runtime, so the run preloads gcc's
# libasan (same runtime lineage, ABI v8). ASan's malloc/free interposition
# then checks every heap operation of the process, Python's (PYTHONMALLOC=
# malloc), pythonfmu's and ours: double and invalid frees, heap overflows
# into malloc's metadata (the "corrupted double-linked list" kind), and, in
# the instrumented code, every out-of-bounds or after-free access.
#
# The instrumented library replaces the one in a copy of the FMU
# ($OUT/PlanetaryGearbox-asan.fmu); the chain runs RUNS times (default 20).
# Reports go to $OUT/asan.<pid>. Knobs: RUNS, STEPS, FREE, ORDER, ONLY, OUT
# (target/reliability/chain), LIBASAN (path of libasan.so).
# First a control: a double free in the same setting must be reported. Prints
# the control's line and one summary line; exit status 1 on any report or
# abnormal exit.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
RUNS="${RUNS:-20}" STEPS="${STEPS:-200}" FREE="${FREE:-fmpy}" ORDER="${ORDER:-gearbox-last}" ONLY="${ONLY:-all}"
out="${OUT:-$root/target/reliability/chain}"
mkdir -p "$out"
libasan="${LIBASAN:-$(gcc -print-file-name=libasan.so)}"
[ -f "$libasan" ] || { echo "no libasan.so (apt-get install libasan8 gcc)"; exit 2; }
cargo +nightly --version >/dev/null 2>&1 || { echo "ASan needs a nightly toolchain (rustup toolchain install nightly): -Zsanitizer is unstable"; exit 2; }
python="$("$root/scripts/reliability/chain_fmus.sh" "$out")"
[ -f "$root/target/fmu/PlanetaryGearbox.fmu" ] || cargo run --release -q -p fmu_build >/dev/null

# --target: RUSTFLAGS then apply to the library only, not to build scripts
# and proc macros (which cannot be sanitized).
RUSTFLAGS="-Zsanitizer=address" cargo +nightly build --release --lib \
  --target x86_64-unknown-linux-gnu --target-dir "$root/target/asan" >&2
lib="$root/target/asan/x86_64-unknown-linux-gnu/release/libplanetary_gearbox.so"
fmu="$out/PlanetaryGearbox-asan.fmu"
"$python" - "$root/target/fmu/PlanetaryGearbox.fmu" "$lib" "$fmu" <<'EOF'
import sys, zipfile
src, lib, dst = sys.argv[1:]
with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = open(lib, "rb").read() if item.filename.endswith("/PlanetaryGearbox.so") else zin.read(item)
        zout.writestr(item, data)
EOF
[ "$(nm -D "$lib" | grep -c ' U __asan_')" -gt 0 ] || { echo "the library is not instrumented"; exit 2; }

# Control: with the preload, a double free in the same interpreter must be reported.
control="$(LD_PRELOAD="$libasan" PYTHONMALLOC=malloc ASAN_OPTIONS=detect_leaks=0 "$python" -c '
import ctypes; libc = ctypes.CDLL(None); libc.malloc.restype = ctypes.c_void_p
p = libc.malloc(16); libc.free(ctypes.c_void_p(p)); libc.free(ctypes.c_void_p(p))' 2>&1 || true)"
case "$control" in
  *"AddressSanitizer: attempting double-free"*) echo "control: ASan reports a double free in this setting" ;;
  *) echo "control failed: ASan did not report a double free (is $libasan preloadable?)"; exit 2 ;;
esac
rm -f "$out"/asan.*
aborts=0 other=0
start=$(date +%s)
for i in $(seq 1 "$RUNS"); do
  tmp="$(mktemp -d)"
  set +e
  LD_PRELOAD="$libasan" PYTHONMALLOC=malloc \
    ASAN_OPTIONS="detect_leaks=0:log_path=$out/asan:print_legend=0" \
    "$python" scripts/reliability/chain.py --gearbox "$fmu" --motor "$out/DcMotor.fmu" \
    --load "$out/LoadMachine.fmu" --steps "$STEPS" --free "$FREE" --order "$ORDER" --only "$ONLY" \
    --tmp "$tmp" >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  set -e
  if [ $rc -eq 134 ]; then aborts=$((aborts + 1)); fi
  if [ $rc -ne 0 ] && [ $rc -ne 134 ] || ! grep -q '^chain: exit$' "$tmp/stdout"; then
    other=$((other + 1)); { echo "run $i: exit $rc"; cat "$tmp/stdout" "$tmp/stderr"; } >"$out/asan-fail-$i.log"
  fi
  rm -rf "$tmp"
done
reports="$(cat "$out"/asan.* 2>/dev/null | grep -c '^==[0-9]*==ERROR: AddressSanitizer' || true)"
ours="$(cat "$out"/asan.* 2>/dev/null | grep -c 'planetary_gearbox\|PlanetaryGearbox' || true)"
echo "asan chain (free $FREE, only $ONLY, $STEPS steps): $RUNS runs, $aborts aborts, $other other abnormal exits, $reports AddressSanitizer reports ($ours lines naming the gearbox library); $(( $(date +%s) - start )) s; reports in $out/asan.*"
[ "$reports" = 0 ] && [ $aborts -eq 0 ] && [ $other -eq 0 ]
