#!/usr/bin/env bash
# Installs what the FMU's cross-platform builds and tests need, when missing
# (reruns only check): the Rust targets of the Windows and macOS libraries
# (rustup) and, from Debian's packages, mingw-w64's C compiler (the Windows
# linker and the test master's compiler), LLVM's lld (ld64.lld, the macOS
# linker) and wine64 (runs the Windows test master). Zig (the Linux linker,
# and the macOS libSystem stub) comes with .venv (scripts/venv.sh).
set -euo pipefail
targets=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin)
if command -v rustup >/dev/null; then
  installed="$(rustup target list --installed)"
  for t in "${targets[@]}"; do
    if ! grep -qx "$t" <<<"$installed"; then
      rustup target add "$t" >&2
    fi
  done
else
  echo "cross.sh: no rustup: the Rust targets ${targets[*]} must come with the toolchain" >&2
fi
packages=()
command -v x86_64-w64-mingw32-gcc >/dev/null || packages+=(gcc-mingw-w64-x86-64-win32)
compgen -c ld64.lld | grep -q . || packages+=(lld-16)
command -v wine64 >/dev/null || [ -x /usr/lib/wine/wine64 ] || packages+=(wine64)
if [ "${#packages[@]}" -gt 0 ]; then
  sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  echo "cross.sh: installing ${packages[*]} (apt-get)" >&2
  "${sudo[@]}" apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${packages[@]}" >&2
fi
