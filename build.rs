//! Keeps the FMU's shared library resident once loaded (`-z nodelete`), so that
//! masters that load and unload it thousands of times never unmap code that
//! the runtime still references. The flag is an ELF linker option: only
//! Linux targets get it (the Windows DLL and the macOS dylib are linked
//! without it).
fn main() {
    // Only this file matters: without the line cargo would rerun the script,
    // and rebuild the crate, whenever any file of the package changes (the
    // model description fmu_build rewrites, figures, outputs).
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
