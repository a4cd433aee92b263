//! The recording logger now lives in the crate (`fmi2_cs::testing`, feature `testing`), for
//! FMU crates' tests too; the tests here keep their `recorder::` paths through this re-export.
#![allow(unused_imports)]

pub use fmi2_cs::testing::{NULL_ENV_CALLS, Rec, Recorder, callbacks, logger};
