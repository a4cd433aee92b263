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
