//! Return statuses of the FMI 2.0 API, as a Rust enum.

use crate::sys;

/// Status of an FMI call or of a log message (`fmi2Status` without `fmi2Pending`, which this
/// layer never returns because every step runs synchronously).
///
/// The order is by severity, so `a.max(b)` is the worse of two statuses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// `fmi2OK`: all well.
    Ok,
    /// `fmi2Warning`: things are not quite right, but the computation can continue.
    Warning,
    /// `fmi2Discard`: the step was not done (Co-Simulation); the instance is as before it.
    Discard,
    /// `fmi2Error`: the instance cannot go on; it may be reset, restored or freed.
    Error,
    /// `fmi2Fatal`: the instance is corrupted; it may only be freed.
    Fatal,
}

impl Status {
    /// The C value (`fmi2Status`) of this status.
    pub const fn to_raw(self) -> sys::fmi2Status {
        match self {
            Status::Ok => sys::fmi2Status_fmi2OK,
            Status::Warning => sys::fmi2Status_fmi2Warning,
            Status::Discard => sys::fmi2Status_fmi2Discard,
            Status::Error => sys::fmi2Status_fmi2Error,
            Status::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }

    /// The status for a C value, `None` for `fmi2Pending` or an unknown value.
    pub const fn from_raw(raw: sys::fmi2Status) -> Option<Status> {
        match raw {
            sys::fmi2Status_fmi2OK => Some(Status::Ok),
            sys::fmi2Status_fmi2Warning => Some(Status::Warning),
            sys::fmi2Status_fmi2Discard => Some(Status::Discard),
            sys::fmi2Status_fmi2Error => Some(Status::Error),
            sys::fmi2Status_fmi2Fatal => Some(Status::Fatal),
            _ => None,
        }
    }

    /// The name used in the C API, e.g. `fmi2Discard`.
    pub const fn c_name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.c_name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_roundtrip_and_order() {
        for s in [
            Status::Ok,
            Status::Warning,
            Status::Discard,
            Status::Error,
            Status::Fatal,
        ] {
            assert_eq!(Status::from_raw(s.to_raw()), Some(s));
        }
        assert_eq!(Status::from_raw(sys::fmi2Status_fmi2Pending), None);
        assert!(Status::Ok < Status::Warning && Status::Error < Status::Fatal);
    }
}
