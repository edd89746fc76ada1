//! Builds the FMU's shared library for every platform the FMU carries:
//!
//! - `linux64`: linked by `zig cc` against glibc 2.17 stubs, with zig's
//!   static unwinder in place of `libgcc_s`, so that the library needs
//!   nothing beyond libc, libm, libpthread and libdl and no glibc newer than
//!   2.17. Without zig, or with `--host-linker`, the host's linker is used and
//!   the library needs the host's glibc and libgcc_s (fmu_build says so).
//! - `win64`: the `x86_64-pc-windows-gnu` Rust target linked by mingw-w64's
//!   `x86_64-w64-mingw32-gcc` (or `FMU_MINGW_CC`); Rust links libgcc's
//!   unwinder statically, so the DLL imports system DLLs only.
//! - `darwin64`: `x86_64-apple-darwin` (macOS 10.12 and later) and
//!   `aarch64-apple-darwin` (macOS 11 and later) linked by LLVM's `ld64.lld`
//!   against zig's libSystem stub (a text-based `.tbd`, its arm64e entries
//!   read as arm64: lld 16 reads neither arm64e.x1 nor arm64e as arm64),
//!   merged into one universal (fat) Mach-O, which is what FMI 2.0 tools on
//!   Apple silicon load from `binaries/darwin64`. Not zig's own linker: it
//!   accepts `-exported_symbols_list` but ignores it, and the dylib would
//!   export some 2600 internal Rust symbols beside the fmi2 functions.
//!   lld signs the arm64 slice ad hoc, as macOS requires.
//!
//! Zig comes from the `ziglang` package of PyPI (in the project's `.venv`,
//! which `scripts/venv.sh` makes) or from `FMU_ZIG` (a `zig` executable); the
//! Rust targets, mingw-w64 and lld from `scripts/cross.sh`. A platform whose
//! toolchain is missing is left out of the FMU with a message, unless it was
//! asked for by name (`--platforms`), which makes it an error.

use std::path::{Path, PathBuf};
use std::process::Command;

use planetary_gearbox::fmi::MODEL_IDENTIFIER;

/// The Rust target of the `binaries/linux64` library.
const LINUX: &str = "x86_64-unknown-linux-gnu";
/// The oldest glibc the Linux library links against (Rust's own minimum).
const GLIBC_FLOOR: &str = "2.17";
/// The Rust target of the `binaries/win64` DLL.
const WINDOWS: &str = "x86_64-pc-windows-gnu";
/// The Rust targets of the universal `binaries/darwin64` dylib (the minimum
/// macOS version is Rust's own for each: 10.12 and 11.0).
const DARWIN: [&str; 2] = ["x86_64-apple-darwin", "aarch64-apple-darwin"];

/// The SDK version written into the macOS slices (`-platform_version`).
const DARWIN_SDK: &str = "11.0";

/// The platforms an FMU can carry, in the order of `binaries/`.
pub const PLATFORMS: [&str; 3] = ["linux64", "win64", "darwin64"];

/// One platform's library, as it goes into the archive.
pub struct Binary {
    /// `binaries/<platform>/<modelIdentifier>.<ext>`.
    pub zip_path: String,
    pub bytes: Vec<u8>,
}

/// How to run zig: `FMU_ZIG` (a `zig` executable) or the project's
/// `python -m ziglang`, if it answers `version`.
fn find_zig(root: &Path) -> Option<Vec<String>> {
    let cmd: Vec<String> = match std::env::var("FMU_ZIG") {
        Ok(zig) => vec![zig],
        Err(_) => vec![
            root.join(".venv/bin/python").display().to_string(),
            "-m".into(),
            "ziglang".into(),
        ],
    };
    answers(&cmd, "version").then_some(cmd)
}

/// mingw-w64's C compiler (`FMU_MINGW_CC` or `x86_64-w64-mingw32-gcc`), if it runs.
fn find_mingw() -> Option<String> {
    let cc = std::env::var("FMU_MINGW_CC").unwrap_or_else(|_| "x86_64-w64-mingw32-gcc".into());
    answers(std::slice::from_ref(&cc), "--version").then_some(cc)
}

/// LLVM's Mach-O linker: `FMU_LD64_LLD`, else `ld64.lld` or a versioned
/// `ld64.lld-NN` (Debian's lld-NN packages) on the PATH.
fn find_ld64_lld() -> Option<String> {
    if let Ok(ld) = std::env::var("FMU_LD64_LLD") {
        return answers(std::slice::from_ref(&ld), "--version").then_some(ld);
    }
    std::iter::once("ld64.lld".to_string())
        .chain((14..=21).rev().map(|v| format!("ld64.lld-{v}")))
        .find(|ld| answers(std::slice::from_ref(ld), "--version"))
}

/// Writes zig's libSystem stub, made readable for lld, into `dir` and
/// returns `dir`: the library directory of the macOS links.
fn darwin_libsystem(zig: &[String], dir: &Path) -> Result<PathBuf, String> {
    let env = Command::new(&zig[0])
        .args(&zig[1..])
        .arg("env")
        .output()
        .map_err(|e| format!("zig env: {e}"))?;
    let env = String::from_utf8_lossy(&env.stdout);
    // `.zig_exe = "/…/zig",` (zig 0.14 and later) or `"zig_exe": "/…/zig",`.
    let exe = env
        .lines()
        .find(|l| l.contains("zig_exe"))
        .and_then(|l| l.split('"').rev().nth(1))
        .ok_or("zig env names no zig_exe")?;
    let tbd = Path::new(exe)
        .parent()
        .ok_or("zig_exe without a directory")?
        .join("lib/libc/darwin/libSystem.tbd");
    let text = std::fs::read_to_string(&tbd).map_err(|e| format!("{}: {e}", tbd.display()))?;
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    std::fs::write(dir.join("libSystem.tbd"), tbd_for_lld(&text)).map_err(|e| e.to_string())?;
    Ok(dir.to_path_buf())
}

/// Rewrites the target lists (`[ x86_64-macos, arm64e-macos, … ]`) of a
/// text-based stub for lld: arm64e becomes arm64 (what the arm64 slice
/// links against; the symbols are the same), arm64e.x1 goes.
fn tbd_for_lld(text: &str) -> String {
    let is_target = |t: &str| {
        t.rsplit_once('-').is_some_and(|(arch, os)| {
            (os == "macos" || os == "maccatalyst")
                && !arch.is_empty()
                && arch
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        })
    };
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(open) = rest.find('[') {
        out.push_str(&rest[..open]);
        let Some(len) = rest[open..].find(']') else {
            break;
        };
        let list = &rest[open + 1..open + len];
        let tokens: Vec<&str> = list
            .split(',')
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .collect();
        if !tokens.is_empty() && tokens.iter().all(|t| is_target(t)) {
            let mut kept: Vec<String> = Vec::new();
            for t in tokens.iter().filter(|t| !t.contains(".x1-")) {
                let t = t.replace("arm64e-", "arm64-");
                if !kept.contains(&t) {
                    kept.push(t);
                }
            }
            out.push_str(&format!("[ {} ]", kept.join(", ")));
        } else {
            out.push_str(&rest[open..=open + len]);
        }
        rest = &rest[open + len + 1..];
    }
    out.push_str(rest);
    out
}

/// Writes the macOS linker wrapper: rustc calls it like `cc`, it calls
/// `ld64.lld` with the same link (the `-Wl,` options unpacked, the minimum
/// version as `-platform_version`, libc and libm being libSystem), naming
/// the dylib `@rpath/<modelIdentifier>.dylib` rather than its build path.
fn write_darwin_linker(
    dir: &Path,
    triple: &str,
    ld: &str,
    libdir: &Path,
) -> Result<PathBuf, String> {
    let script = format!(
        r#"#!/bin/sh
# Written by fmu_build: ld64.lld as the linker of the FMU's {triple} library,
# called by rustc as if it were cc.
set -f
n=$#
for a in "$@"; do
  case "$a" in
    -Wl,*) old="$IFS"; IFS=,; for w in ${{a#-Wl,}}; do set -- "$@" "$w"; done; IFS="$old" ;;
    -mmacosx-version-min=*) set -- "$@" -platform_version macos "${{a#-mmacosx-version-min=}}" {DARWIN_SDK} ;;
    -dynamiclib) set -- "$@" -dylib ;;
    -nodefaultlibs|-lc|-lm) ;;
    *) set -- "$@" "$a" ;;
  esac
done
shift "$n"
exec '{ld}' -L '{libdir}' -install_name '@rpath/{MODEL_IDENTIFIER}.dylib' "$@"
"#,
        libdir = libdir.display()
    );
    write_script(&dir.join(format!("ld64-{triple}")), &script)
}

fn answers(cmd: &[String], arg: &str) -> bool {
    Command::new(&cmd[0])
        .args(&cmd[1..])
        .arg(arg)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Whether rustup (or the toolchain) has the standard library of `triple`.
fn has_rust_target(triple: &str) -> bool {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    Command::new(rustc)
        .args(["--print", "target-libdir", "--target", triple])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| std::fs::read_dir(String::from_utf8_lossy(&o.stdout).trim()).ok())
        .is_some_and(|mut dir| {
            dir.any(|e| e.is_ok_and(|e| e.file_name().to_string_lossy().starts_with("libstd-")))
        })
}

/// Writes a linker wrapper for cargo: `exec <command> "$@"`.
fn write_linker(dir: &Path, name: &str, command: &[String]) -> Result<PathBuf, String> {
    let quoted: Vec<String> = command.iter().map(|a| format!("'{a}'")).collect();
    write_script(
        &dir.join(name),
        &format!(
            "#!/bin/sh\n# Written by fmu_build: the linker of the FMU's library.\nexec {} \"$@\"\n",
            quoted.join(" ")
        ),
    )
}

/// Writes an executable shell script (a linker wrapper) and returns its path.
fn write_script(path: &Path, text: &str) -> Result<PathBuf, String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    std::fs::write(path, text).map_err(|e| e.to_string())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| e.to_string())?;
    }
    Ok(path.to_path_buf())
}

fn linker_env(triple: &str) -> String {
    format!(
        "CARGO_TARGET_{}_LINKER",
        triple.to_uppercase().replace('-', "_")
    )
}

/// A `cargo build --release --lib` of the gearbox library, without the
/// command-line tool's dependencies (the `cli` feature).
fn cargo_build(root: &Path) -> Command {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args([
        "build",
        "--release",
        "--lib",
        "-p",
        "planetary_gearbox",
        "--no-default-features",
    ])
    .current_dir(root);
    cmd
}

fn run(mut cmd: Command) -> Result<(), String> {
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    status
        .success()
        .then_some(())
        .ok_or("building the shared library failed".into())
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{} was not built: {e}", path.display()))
}

/// Builds the release library for each platform of `wanted` (every platform
/// whose toolchain is here when `None`) and returns them in [`PLATFORMS`]
/// order; `host_linker` links the Linux one with the host's toolchain.
pub fn build(
    root: &Path,
    host_linker: bool,
    wanted: Option<&[String]>,
) -> Result<Vec<Binary>, String> {
    let target_dir = std::env::var("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| root.join("target"));
    // A target directory of its own: the linker setting of the host's triple
    // also applies to the host's build scripts, and sharing `target/` would
    // make this build and the host's rebuild each other's whole dependency
    // tree every time.
    let cross_dir = target_dir.join("fmu_build");
    let asked = |p: &str| wanted.is_none_or(|w| w.iter().any(|x| x == p));
    let mut missing = Vec::new();
    let zig = if host_linker { None } else { find_zig(root) };
    let zig_missing = "zig not found (run scripts/venv.sh for the ziglang package, or set FMU_ZIG)";

    // Every --target build in one cargo call: one dependency graph over both
    // cores, the host's build scripts compiled once.
    let mut cmd = cargo_build(root);
    cmd.arg("--target-dir").arg(&cross_dir);
    let mut cross = false;
    let mut target = |cmd: &mut Command, triple: &str, linker: PathBuf| {
        cmd.args(["--target", triple])
            .env(linker_env(triple), linker);
        cross = true;
    };

    // The Linux library's linker also links the host's build scripts, and it
    // is set whenever zig is here, whichever platforms are built: building a
    // subset then does not relink the build scripts and so rebuild every
    // target's dependencies for the next full build.
    let zig_linker = match &zig {
        Some(zig) => {
            let mut command = zig.clone();
            command.extend([
                "cc".into(),
                "-target".into(),
                format!("x86_64-linux-gnu.{GLIBC_FLOOR}"),
            ]);
            let linker = write_linker(&cross_dir, "zig-cc", &command)?;
            cmd.env(linker_env(LINUX), &linker);
            Some(linker)
        }
        None => None,
    };
    let linux_lib = match (zig_linker, asked("linux64")) {
        (_, false) => None,
        (Some(linker), true) => {
            target(&mut cmd, LINUX, linker);
            Some(
                cross_dir
                    .join(LINUX)
                    .join("release/libplanetary_gearbox.so"),
            )
        }
        (None, true) => {
            eprintln!(
                "fmu_build: {}: linking with the host's linker, so the FMU needs this machine's glibc (or newer) and libgcc_s",
                if host_linker { "--host-linker" } else { zig_missing }
            );
            run(cargo_build(root))?;
            Some(target_dir.join("release/libplanetary_gearbox.so"))
        }
    };

    let mut win_lib = None;
    if asked("win64") {
        match (find_mingw(), has_rust_target(WINDOWS)) {
            (Some(cc), true) => {
                target(
                    &mut cmd,
                    WINDOWS,
                    write_linker(&cross_dir, "mingw-cc", &[cc])?,
                );
                win_lib = Some(
                    cross_dir
                        .join(WINDOWS)
                        .join("release/planetary_gearbox.dll"),
                );
            }
            (cc, has) => missing.push(format!(
                "win64 needs {} (scripts/cross.sh installs them)",
                [
                    cc.is_none()
                        .then_some("mingw-w64's x86_64-w64-mingw32-gcc (or FMU_MINGW_CC)"),
                    (!has).then_some("the Rust target x86_64-pc-windows-gnu"),
                ]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(" and ")
            )),
        }
    }

    let mut darwin_libs = Vec::new();
    if asked("darwin64") {
        let targets_missing: Vec<&str> =
            DARWIN.into_iter().filter(|t| !has_rust_target(t)).collect();
        let lld = find_ld64_lld();
        match (&zig, &lld) {
            (Some(zig), Some(lld)) if targets_missing.is_empty() => {
                let libdir = darwin_libsystem(zig, &cross_dir.join("darwin-libsystem"))?;
                for triple in DARWIN {
                    target(&mut cmd, triple, write_darwin_linker(&cross_dir, triple, lld, &libdir)?);
                    darwin_libs.push(cross_dir.join(triple).join("release/libplanetary_gearbox.dylib"));
                }
            }
            _ => missing.push(format!(
                "darwin64 needs {}",
                [
                    zig.is_none().then_some(zig_missing.to_string()),
                    lld.is_none().then_some("LLVM's ld64.lld (or FMU_LD64_LLD; scripts/cross.sh installs Debian's lld-16)".to_string()),
                    (!targets_missing.is_empty()).then(|| format!(
                        "the Rust targets {} (scripts/cross.sh adds them)",
                        targets_missing.join(", ")
                    )),
                ]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(" and ")
            )),
        }
    }

    if wanted.is_some() && !missing.is_empty() {
        return Err(missing.join("; "));
    }
    for m in &missing {
        eprintln!("fmu_build: left out of the FMU: {m}");
    }
    if cross {
        run(cmd)?;
    }

    let mut binaries = Vec::new();
    if let Some(lib) = linux_lib {
        binaries.push(Binary {
            zip_path: format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
            bytes: read(&lib)?,
        });
    }
    if let Some(lib) = win_lib {
        binaries.push(Binary {
            zip_path: format!("binaries/win64/{MODEL_IDENTIFIER}.dll"),
            bytes: read(&lib)?,
        });
    }
    if !darwin_libs.is_empty() {
        let slices = darwin_libs
            .iter()
            .map(|p| read(p))
            .collect::<Result<Vec<_>, _>>()?;
        binaries.push(Binary {
            zip_path: format!("binaries/darwin64/{MODEL_IDENTIFIER}.dylib"),
            bytes: universal_macho(&slices)?,
        });
    }
    if binaries.is_empty() {
        return Err("no platform to build".into());
    }
    Ok(binaries)
}

/// Merges thin 64-bit Mach-O files into one universal ("fat") file, as
/// Apple's `lipo -create` does: a big-endian `fat_header`, one `fat_arch` per
/// slice (CPU type and subtype from the slice's own header), each slice at a
/// 16 KiB boundary (arm64's page size, also a multiple of x86-64's).
pub fn universal_macho(slices: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    const FAT_MAGIC: u32 = 0xcafe_babe;
    const MH_MAGIC_64: u32 = 0xfeed_facf;
    const ALIGN_LOG2: u32 = 14;
    let align = 1usize << ALIGN_LOG2;
    let header_len = 8 + 20 * slices.len();
    let mut out = Vec::new();
    out.extend(FAT_MAGIC.to_be_bytes());
    out.extend((slices.len() as u32).to_be_bytes());
    let mut offset = header_len.next_multiple_of(align);
    let mut placed = Vec::new();
    for s in slices {
        let word = |at: usize| {
            s.get(at..at + 4)
                .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
                .ok_or("a Mach-O slice shorter than its header".to_string())
        };
        if word(0)? != MH_MAGIC_64 {
            return Err("not a little-endian 64-bit Mach-O file".into());
        }
        let size = u32::try_from(s.len()).map_err(|_| "a Mach-O slice over 4 GiB")?;
        let start = u32::try_from(offset).map_err(|_| "a universal Mach-O over 4 GiB")?;
        for v in [word(4)?, word(8)?, start, size, ALIGN_LOG2] {
            out.extend(v.to_be_bytes());
        }
        placed.push(offset);
        offset = (offset + s.len()).next_multiple_of(align);
    }
    for (s, at) in slices.iter().zip(placed) {
        out.resize(at, 0);
        out.extend_from_slice(s);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::universal_macho;

    fn thin(cputype: u32, subtype: u32, len: usize) -> Vec<u8> {
        let mut v = vec![0xab; len];
        v[..4].copy_from_slice(&0xfeed_facf_u32.to_le_bytes());
        v[4..8].copy_from_slice(&cputype.to_le_bytes());
        v[8..12].copy_from_slice(&subtype.to_le_bytes());
        v
    }

    fn be(b: &[u8], at: usize) -> u32 {
        u32::from_be_bytes(b[at..at + 4].try_into().unwrap())
    }

    #[test]
    fn universal_macho_places_each_slice_at_its_declared_offset() {
        let x86 = thin(0x0100_0007, 3, 20_000);
        let arm = thin(0x0100_000c, 0, 5_000);
        let fat = universal_macho(&[x86.clone(), arm.clone()]).unwrap();
        assert_eq!(be(&fat, 0), 0xcafe_babe);
        assert_eq!(be(&fat, 4), 2);
        for (k, slice) in [x86, arm].iter().enumerate() {
            let arch = 8 + 20 * k;
            let (offset, size) = (be(&fat, arch + 8) as usize, be(&fat, arch + 12) as usize);
            assert_eq!(
                be(&fat, arch),
                u32::from_le_bytes(slice[4..8].try_into().unwrap())
            );
            assert_eq!(
                be(&fat, arch + 4),
                u32::from_le_bytes(slice[8..12].try_into().unwrap())
            );
            assert_eq!(offset % (1 << 14), 0);
            assert_eq!(be(&fat, arch + 16), 14);
            assert_eq!(&fat[offset..offset + size], &slice[..]);
        }
    }

    #[test]
    fn tbd_targets_become_what_lld_reads() {
        let text = "targets: [ x86_64-macos, arm64e-macos, \n  arm64e.x1-macos ]\nsymbols: [ _a, _b ]\nlibs: [ '/usr/lib/x.dylib' ]\n  - targets: [ arm64-macos, arm64e-macos ]\n";
        assert_eq!(
            super::tbd_for_lld(text),
            "targets: [ x86_64-macos, arm64-macos ]\nsymbols: [ _a, _b ]\nlibs: [ '/usr/lib/x.dylib' ]\n  - targets: [ arm64-macos ]\n"
        );
    }

    #[test]
    fn universal_macho_refuses_what_is_not_a_thin_macho() {
        assert!(universal_macho(&[vec![0; 64]]).is_err());
        assert!(universal_macho(&[vec![0xcf, 0xfa]]).is_err());
    }
}
