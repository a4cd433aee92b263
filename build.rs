//! Generates the value-reference accessors and the FMI variable table from
//! `modelDescription.xml`, the single source of the FMU's variables (see `crates/fmi2-build`).

use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-changed=modelDescription.xml");
    println!("cargo::rerun-if-changed=build.rs");
    // Export only the fmi2* entry points: hide the symbols of statically linked C code
    // (fmi-sys's logger) from the cdylib's dynamic symbol table.
    println!("cargo::rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");

    let manifest_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo"));
    let cfg = fmi2_build::Config {
        version: std::env::var("CARGO_PKG_VERSION").ok(),
        ..fmi2_build::Config::default()
    };
    if let Err(e) = fmi2_build::generate(&manifest_dir.join("modelDescription.xml"), &out_dir, &cfg)
    {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
