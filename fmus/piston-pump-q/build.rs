//! Generates the value-reference accessors and the FMI variable table from
//! `modelDescription.xml` (derived from the model's, see `tests/description.rs`), and keeps the
//! cdylib's exports to `fmi2*` (see `fmi2_build::fmu_build_script`).
//!
//! The model's crate is linked as a library and exports the model's own `fmi2*` functions too;
//! the linker keeps the first definition it meets, the variant's own (its objects come before
//! the libraries), instead of refusing the duplicates (in the test programs too, which link
//! both libraries). `tests/fmu.rs` instantiates the library
//! with the variant's GUID and reads the variant's variables, which fails with the model's
//! functions.

fn main() {
    println!("cargo::rustc-link-arg=-Wl,--allow-multiple-definition");
    fmi2_build::fmu_build_script();
}
