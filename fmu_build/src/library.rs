//! Builds the FMU's shared library so that it loads on old and minimal
//! Linux systems: linked by `zig cc` against glibc 2.17 stubs, with zig's
//! static unwinder in place of `libgcc_s`, the library needs nothing beyond
//! libc, libm, libpthread and libdl and no glibc newer than 2.17. Zig comes
//! from the `ziglang` package of PyPI (in the project's `.venv`, which
//! `scripts/venv.sh` makes) or from `FMU_ZIG` (a `zig` executable). Without
//! zig, or with `--host-linker`, the host's linker is used and the library
//! needs the host's glibc and libgcc_s (fmu_build says so).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Rust target the FMU's `binaries/linux64` library is built for.
const TARGET: &str = "x86_64-unknown-linux-gnu";
/// The oldest glibc the library links against (Rust's own minimum).
const GLIBC_FLOOR: &str = "2.17";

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
    Command::new(&cmd[0])
        .args(&cmd[1..])
        .arg("version")
        .output()
        .is_ok_and(|o| o.status.success())
        .then_some(cmd)
}

/// Writes the linker wrapper that cargo calls: `zig cc` for glibc 2.17.
fn write_linker(dir: &Path, zig: &[String]) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let quoted: Vec<String> = zig.iter().map(|a| format!("'{a}'")).collect();
    let script = format!(
        "#!/bin/sh\n# Written by fmu_build: zig as the linker of the FMU's library.\nexec {} cc -target x86_64-linux-gnu.{GLIBC_FLOOR} \"$@\"\n",
        quoted.join(" ")
    );
    let path = dir.join("zig-cc");
    std::fs::write(&path, script).map_err(|e| e.to_string())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| e.to_string())?;
    }
    Ok(path)
}

/// Builds the release shared library and returns its path; `host_linker`
/// skips zig.
pub fn build(root: &Path, host_linker: bool) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let target_dir = std::env::var("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| root.join("target"));
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release", "--lib", "-p", "planetary_gearbox"])
        .current_dir(root);
    let zig = if host_linker { None } else { find_zig(root) };
    let lib = match &zig {
        Some(zig) => {
            // A target directory of its own: the linker setting also applies
            // to the host's build scripts (same triple), and sharing
            // `target/` would make this build and the host's rebuild each
            // other's whole dependency tree every time.
            let zig_dir = target_dir.join("fmu_build");
            let linker = write_linker(&zig_dir, zig)?;
            cmd.args(["--target", TARGET])
                .arg("--target-dir")
                .arg(&zig_dir)
                .env(
                    format!("CARGO_TARGET_{}_LINKER", TARGET.to_uppercase().replace('-', "_")),
                    linker,
                );
            zig_dir.join(TARGET).join("release")
        }
        None => {
            eprintln!(
                "fmu_build: {}: linking with the host's linker, so the FMU needs this machine's glibc (or newer) and libgcc_s",
                if host_linker { "--host-linker" } else { "zig not found (run scripts/venv.sh for the ziglang package, or set FMU_ZIG)" }
            );
            target_dir.join("release")
        }
    }
    .join("libplanetary_gearbox.so");
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err("building the shared library failed".into());
    }
    lib.exists()
        .then_some(lib.clone())
        .ok_or(format!("{} was not built", lib.display()))
}
