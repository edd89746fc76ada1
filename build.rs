//! Keeps the FMU's shared library resident once loaded (`-z nodelete`), so that
//! masters that load and unload it thousands of times never unmap code that
//! the runtime still references.
fn main() {
    // Only this file matters: without the line cargo would rerun the script,
    // and rebuild the crate, whenever any file of the package changes (the
    // model description fmu_build rewrites, figures, outputs).
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
