//! Helpers of the reliability tests (`tests/fmu_catalog.rs`, `fmu_state_bytes.rs`,
//! `fmu_sequences.rs`, `fmu_solver_stress.rs`, `fmu_concurrency.rs`, `fmu_memory.rs`; see
//! docs/RELIABILITY.md). A test file includes them with
//!
//! ```ignore
//! mod common; // the shared library loader and model description (tests/common/mod.rs)
//! #[path = "common/reliability/mod.rs"]
//! mod reliability;
//! ```
//!
//! `api_ops` and `state_bytes_check` depend on nothing but `fmi2_cs` and the valve crate:
//! the fuzz targets in `fuzz/` include them by path.
#![allow(dead_code)]

#[macro_use]
pub mod api_ops;
pub mod c_fmu;
pub mod prng;
pub mod reference;
pub mod state_bytes_check;

/// The regression cases of a fuzz target, sorted: `tests/cases/<target>/*.bin`, or every file
/// of the directory `FMU_CASES_DIR` when it is set (e.g. a whole fuzz corpus). Also returns
/// the directory, for messages.
pub fn regression_cases(target: &str) -> (String, Vec<std::path::PathBuf>) {
    let custom = std::env::var("FMU_CASES_DIR").ok();
    let dir = custom
        .clone()
        .unwrap_or_else(|| format!("{}/tests/cases/{target}", env!("CARGO_MANIFEST_DIR")));
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file() && (custom.is_some() || p.extension().is_some_and(|e| e == "bin")))
        .collect();
    paths.sort();
    (dir, paths)
}
