//! Generates the value-reference accessors and the FMI variable table from
//! `modelDescription.xml`, the single source of the FMU's variables, and keeps the cdylib's
//! exports to `fmi2*` (see `fmi2_build::fmu_build_script`).

fn main() {
    fmi2_build::fmu_build_script();
}
