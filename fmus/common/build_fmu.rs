//! The build script shared by the rig FMUs: the code generated from `modelDescription.xml`.
//! (Each `build.rs` prints the linker argument that keeps the cdylib's exports to `fmi2*`
//! itself.)

use std::path::PathBuf;

/// Runs the code generation of `fmi2-build` for the crate being built, with the default
/// Rust roots (`Variables` with `params`, `inputs`, `outputs`), and checks the XML's version
/// against the package version.
pub fn generate() {
    println!("cargo::rerun-if-changed=modelDescription.xml");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=../common/build_fmu.rs");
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
