//! Generates the value-reference accessors and the FMI variable table from
//! `modelDescription.xml` (see `crates/fmi2-build`), and keeps the cdylib's exports to `fmi2*`.

#[path = "../common/build_fmu.rs"]
mod build_fmu;

fn main() {
    // Export only the fmi2* entry points: hide the symbols of statically linked C code
    // (fmi-sys's logger) from the cdylib's dynamic symbol table.
    println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    build_fmu::generate();
}
