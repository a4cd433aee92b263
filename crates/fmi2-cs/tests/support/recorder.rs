//! A recording FMI logger for the tests.
//!
//! `fmi2CallbackLogger` is variadic and a variadic function cannot be *defined* in stable Rust
//! (`c_variadic` is unstable). The recorder is therefore a plain 6-argument
//! `extern "C" fn(env, instanceName, status, category, format, message)` transmuted to the
//! variadic type. This is sound for this use on the supported targets: on x86_64 System V (and
//! on AArch64 Linux) the first six integer/pointer arguments travel in the same registers
//! whether they are fixed or variadic (the caller's extra `%al` vector count on x86_64 is
//! ignored by a non-variadic callee), so the callee reads `format` and the one `%s` argument
//! exactly. The layer always calls the logger with the format "%s" and exactly one string
//! argument, which the recorder checks.

#![allow(dead_code)]

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi2_cs::sys;

/// One recorded message.
#[derive(Debug, Clone)]
pub struct Rec {
    pub instance: String,
    pub status: sys::fmi2Status,
    pub category: String,
    pub message: String,
}

/// Messages of one instance (its `componentEnvironment`).
#[derive(Default)]
pub struct Recorder {
    pub records: Mutex<Vec<Rec>>,
    /// Calls that broke the rules (NULL name/category, format other than "%s").
    pub violations: Mutex<Vec<String>>,
}

impl Recorder {
    pub fn take(&self) -> Vec<Rec> {
        std::mem::take(&mut *self.records.lock().unwrap())
    }

    pub fn all(&self) -> Vec<Rec> {
        self.records.lock().unwrap().clone()
    }

    pub fn violations(&self) -> Vec<String> {
        self.violations.lock().unwrap().clone()
    }
}

/// Calls of the logger with a NULL `componentEnvironment`.
pub static NULL_ENV_CALLS: AtomicUsize = AtomicUsize::new(0);

unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the layer passes NUL-terminated strings.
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
    // SAFETY: env is the `Recorder` the test passed as componentEnvironment.
    let rec = unsafe { &*(env as *const Recorder) };
    // SAFETY: strings from the layer.
    let (instance, category, format) = unsafe { (text(instance), text(category), text(format)) };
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
    // SAFETY: the one vararg of "%s".
    let message = if format.as_deref() == Some("%s") {
        unsafe { text(message) }.unwrap_or_default()
    } else {
        format.clone().unwrap_or_default()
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
    // SAFETY: see the module documentation: same size (function pointers), and the call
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
    unsafe { libc_calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: plain free.
    unsafe { libc_free(p) }
}

unsafe extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(n: usize, size: usize) -> *mut c_void;
    #[link_name = "free"]
    fn libc_free(p: *mut c_void);
}

/// Callback functions with the recorder as logger and `rec` as environment (NULL if `None`).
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
