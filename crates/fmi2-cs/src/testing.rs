//! Test support for FMU crates (feature `testing`): a recording logger for the importer side,
//! and an FMU shared library loaded as an importer loads it, with every FMI 2.0 function typed
//! by the standard's own typedefs.
//!
//! The recorder: `fmi2CallbackLogger` is variadic and a variadic function cannot be *defined*
//! in stable Rust (`c_variadic` is unstable). The recorder is therefore a plain 6-argument
//! `extern "C" fn(env, instanceName, status, category, format, message)` transmuted to the
//! variadic type. This is sound for this use on the supported targets: on x86_64 System V (and
//! on AArch64 Linux) the first six integer/pointer arguments travel in the same registers
//! whether they are fixed or variadic (the caller's extra `%al` vector count on x86_64 is
//! ignored by a non-variadic callee), so the callee reads `format` and the one `%s` argument
//! exactly. The layer always calls the logger with the format "%s" and exactly one string
//! argument, which the recorder checks (anything else is recorded as a violation).
#![allow(non_snake_case)]

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::sys;

/// One recorded log message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rec {
    /// `instanceName` as passed by the FMU.
    pub instance: String,
    /// `fmi2Status` of the message.
    pub status: sys::fmi2Status,
    /// Category.
    pub category: String,
    /// The message (the one `%s` argument).
    pub message: String,
}

/// Messages of one instance; its address is the instance's `componentEnvironment`.
#[derive(Debug, Default)]
pub struct Recorder {
    /// Messages in order.
    pub records: Mutex<Vec<Rec>>,
    /// Calls that broke the rules (NULL name or category, a format other than "%s").
    pub violations: Mutex<Vec<String>>,
}

impl Recorder {
    /// Removes and returns the messages recorded so far.
    pub fn take(&self) -> Vec<Rec> {
        std::mem::take(&mut *self.records.lock().unwrap())
    }

    /// A copy of the messages recorded so far.
    pub fn all(&self) -> Vec<Rec> {
        self.records.lock().unwrap().clone()
    }

    /// A copy of the rule violations recorded so far.
    pub fn violations(&self) -> Vec<String> {
        self.violations.lock().unwrap().clone()
    }

    /// True if some message contains every one of `needles`.
    pub fn has(&self, needles: &[&str]) -> bool {
        self.all()
            .iter()
            .any(|r| needles.iter().all(|n| r.message.contains(n)))
    }
}

/// Calls of the recorder with a NULL `componentEnvironment` (process-wide; a test counter only).
pub static NULL_ENV_CALLS: AtomicUsize = AtomicUsize::new(0);

fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the FMU passes NUL-terminated strings (checked non-NULL above).
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

unsafe extern "C" fn record(
    env: sys::fmi2ComponentEnvironment,
    instance: sys::fmi2String,
    status: sys::fmi2Status,
    category: sys::fmi2String,
    format: sys::fmi2String,
    message: *const c_char,
) {
    if env.is_null() {
        NULL_ENV_CALLS.fetch_add(1, Ordering::SeqCst);
        return;
    }
    // SAFETY: tests pass the address of a live Recorder as componentEnvironment.
    let rec = unsafe { &*(env as *const Recorder) };
    let (instance, category, format) = (text(instance), text(category), text(format));
    let mut bad = Vec::new();
    if instance.is_none() {
        bad.push("NULL instanceName".to_owned());
    }
    if category.is_none() {
        bad.push("NULL category".to_owned());
    }
    if format.as_deref() != Some("%s") {
        bad.push(format!("format {format:?} is not \"%s\""));
    }
    let message = if format.as_deref() == Some("%s") {
        text(message).unwrap_or_default()
    } else {
        String::new()
    };
    if !bad.is_empty() {
        rec.violations.lock().unwrap().extend(bad);
    }
    rec.records.lock().unwrap().push(Rec {
        instance: instance.unwrap_or_default(),
        status,
        category: category.unwrap_or_default(),
        message,
    });
}

type Fixed6 = unsafe extern "C" fn(
    sys::fmi2ComponentEnvironment,
    sys::fmi2String,
    sys::fmi2Status,
    sys::fmi2String,
    sys::fmi2String,
    *const c_char,
);

/// The recorder as an `fmi2CallbackLogger` (see the module documentation).
pub fn logger() -> sys::fmi2CallbackLogger {
    // SAFETY: see the module documentation: same size (function pointers), and the calling
    // convention of the arguments used is identical on the supported targets.
    Some(unsafe {
        std::mem::transmute::<
            Fixed6,
            unsafe extern "C" fn(
                sys::fmi2ComponentEnvironment,
                sys::fmi2String,
                sys::fmi2Status,
                sys::fmi2String,
                sys::fmi2String,
                ...
            ),
        >(record as Fixed6)
    })
}

unsafe extern "C" fn alloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: plain calloc.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: plain free of what alloc returned (or NULL).
    unsafe { libc::free(p) }
}

/// Callback functions with the recorder as logger and `rec` as environment (NULL if `None`).
/// Keep the box alive as long as the instance.
pub fn callbacks(rec: Option<&Recorder>) -> Box<sys::fmi2CallbackFunctions> {
    Box::new(sys::fmi2CallbackFunctions {
        logger: logger(),
        allocateMemory: Some(alloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: rec.map_or(std::ptr::null_mut(), |r| {
            r as *const Recorder as *mut c_void
        }),
    })
}

/// A component of `fmu` from `fmi2Instantiate(name, ty, guid)` without resources, not visible,
/// with the callbacks of [`callbacks`] logging into `rec` (which must outlive it, as must the
/// returned callbacks); NULL if `fmi2Instantiate` refused.
pub fn instantiate(
    fmu: &LoadedFmu,
    name: &str,
    ty: sys::fmi2Type,
    guid: &str,
    rec: &Recorder,
    logging_on: bool,
) -> (sys::fmi2Component, Box<sys::fmi2CallbackFunctions>) {
    let cb = callbacks(Some(rec));
    let name = CString::new(name).expect("a name without NUL");
    let guid = CString::new(guid).expect("a GUID without NUL");
    // SAFETY: valid strings, and callbacks that the caller keeps alive with the instance.
    let c = unsafe {
        (fmu.fmi2Instantiate)(
            name.as_ptr(),
            ty,
            guid.as_ptr(),
            std::ptr::null(),
            &*cb,
            0,
            i32::from(logging_on),
        )
    };
    (c, cb)
}

macro_rules! fmu_functions {
    ($($name:ident : $ty:ident),* $(,)?) => {
        /// The C names of all FMI 2.0 functions: the 25 common and 9 Co-Simulation ones in
        /// the order of the standard's header, then the 10 Model Exchange ones
        /// ([`MODEL_EXCHANGE_FUNCTIONS`]).
        pub const FUNCTIONS: [&str; 44] = [$(stringify!($name)),*];

        /// An FMU shared library loaded with `dlopen`, every function resolved with `dlsym`
        /// (as fmpy does: a missing one fails the load).
        pub struct LoadedFmu {
            $(
                #[doc = concat!("`", stringify!($name), "`.")]
                pub $name: <sys::$ty as FnOf>::F,
            )*
            _lib: libloading::Library,
        }

        impl LoadedFmu {
            /// Loads the library at `path` and resolves all 44 functions.
            pub fn load(path: &Path) -> Result<Self, String> {
                // SAFETY: loading an FMU runs no initialisers beyond Rust's own.
                let lib = unsafe { libloading::Library::new(path) }
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol's type is the standard's typedef for this name.
                    let $name: <sys::$ty as FnOf>::F = unsafe {
                        let sym = lib
                            .get::<sys::$ty>(concat!(stringify!($name), "\0").as_bytes())
                            .map_err(|e| format!("{}: {e}", stringify!($name)))?;
                        (*sym).ok_or_else(|| format!("{} is NULL", stringify!($name)))?
                    };
                )*
                Ok(Self { $($name,)* _lib: lib })
            }
        }
    };
}

/// The function-pointer type inside a standard `Option<unsafe extern "C" fn ...>` typedef.
pub trait FnOf {
    /// The function pointer.
    type F: Copy;
}

impl<F: Copy> FnOf for Option<F> {
    type F = F;
}

fmu_functions! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE,
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
}

/// The C names of the 10 FMI 2.0 Model Exchange functions (the last 10 of [`FUNCTIONS`]).
pub const MODEL_EXCHANGE_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// The C names of the 9 FMI 2.0 Co-Simulation functions.
pub const CO_SIMULATION_FUNCTIONS: [&str; 9] = [
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The exported dynamic symbols of the shared library at `path`, by `nm -D --defined-only`.
pub fn exported_symbols(path: &Path) -> Result<Vec<String>, String> {
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(path)
        .output()
        .map_err(|e| format!("running nm: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "nm failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let mut names: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_owned))
        .collect();
    names.sort();
    Ok(names)
}
