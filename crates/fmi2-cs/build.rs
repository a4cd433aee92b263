//! Links the example FMU (`examples/lag_fmu.rs`) as an FMU crate should be linked: symbols of
//! static libraries (fmi-sys's C logger) stay hidden, so only the `fmi2*` functions are
//! exported. FMU crates need the same line with `rustc-cdylib-link-arg`.

fn main() {
    println!("cargo:rustc-link-arg=-Wl,--exclude-libs,ALL");
    println!("cargo:rerun-if-changed=build.rs");
}
