//! The C boundary: one generic function per FMI function, called by the thin `extern "C"`
//! wrappers that [`export_fmi2!`](crate::export_fmi2) generates. All `unsafe` pointer
//! handling of the crate is here.
//!
//! Each function
//!
//! * returns `fmi2Error` for a NULL `fmi2Component` or one whose tag is not that of a live
//!   instance of this model (nothing can be logged then: there is no logger);
//! * runs the whole call inside `catch_unwind`: a panic returns `fmi2Fatal`, marks the
//!   instance `fatal` and is logged (a panic must never unwind into the importer);
//! * checks the FMI state first, then every pointer argument: a NULL array with a non-zero
//!   count (or a misaligned one) is `fmi2Error` with a log naming the function and the
//!   argument; a NULL array with count 0 is fine;
//! * then hands slices and Rust values to [`Instance`].
//!
//! The functions are public for the macro only; an FMU crate does not call them.
//!
//! # Safety
//!
//! Every `unsafe fn` here requires what the FMI 2.0 standard requires of an importer: `c` is
//! NULL or an instance returned by `fmi2Instantiate` of this FMU and not yet freed, and it is
//! not used by two threads at once; every pointer argument is NULL or valid for the count that
//! goes with it, for the duration of the call.

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr::NonNull;

use crate::instance::{FmuState, Instance};
use crate::logging::Logger;
use crate::machine as m;
use crate::model::{Fmi2Model, FmuType};
use crate::status::Status;
use crate::sys;
use crate::variables::VarType;

type Op<T> = Result<T, Status>;

/// FMU states handed out to the importer as `fmi2FMUstate` pointers. The instance owns them:
/// pointers are checked against this list before any use (a foreign or freed pointer is
/// refused without being dereferenced), and `fmi2FreeInstance` frees those the importer did
/// not free.
pub(crate) struct StateRegistry<M> {
    live: Vec<NonNull<FmuState<M>>>,
}

// SAFETY: the registry exclusively owns the boxes its pointers came from (like a
// `Vec<Box<FmuState<M>>>`), so sending it is sending `FmuState<M>`s, which are `Send` when `M`
// is.
unsafe impl<M: Send> Send for StateRegistry<M> {}

impl<M> StateRegistry<M> {
    pub(crate) fn new() -> Self {
        StateRegistry { live: Vec::new() }
    }

    /// Boxes `state` and returns the pointer for the importer.
    pub(crate) fn insert(&mut self, state: FmuState<M>) -> NonNull<FmuState<M>> {
        let ptr = NonNull::from(Box::leak(Box::new(state)));
        self.live.push(ptr);
        ptr
    }

    /// The registered state behind an importer's pointer, `None` if it is not one of ours.
    pub(crate) fn find(&self, ptr: sys::fmi2FMUstate) -> Option<NonNull<FmuState<M>>> {
        self.live
            .iter()
            .copied()
            .find(|p| p.as_ptr().cast::<c_void>() == ptr)
    }

    /// Frees a registered state; `false` if it is not one of ours.
    pub(crate) fn remove(&mut self, ptr: sys::fmi2FMUstate) -> bool {
        match self
            .live
            .iter()
            .position(|p| p.as_ptr().cast::<c_void>() == ptr)
        {
            Some(i) => {
                let p = self.live.swap_remove(i);
                // SAFETY: `p` came from `Box::leak` in `insert` and was just removed from the
                // list, so this is the only owner and the box is freed exactly once.
                drop(unsafe { Box::from_raw(p.as_ptr()) });
                true
            }
            None => false,
        }
    }

    /// Number of live states.
    pub(crate) fn len(&self) -> usize {
        self.live.len()
    }
}

impl<M> Drop for StateRegistry<M> {
    fn drop(&mut self) {
        for p in self.live.drain(..) {
            // SAFETY: as in `remove`: each pointer is owned only by this list.
            drop(unsafe { Box::from_raw(p.as_ptr()) });
        }
    }
}

fn flatten(r: Op<Status>) -> Status {
    r.unwrap_or_else(|s| s)
}

/// Text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-string payload".to_owned()
    }
}

/// The instance behind `c`, or `None` if `c` is NULL, misaligned or not tagged as a live
/// instance of `M`.
///
/// # Safety
///
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` of this FMU (for a pointer
/// already freed or of another FMU the tag check is a best effort, not a guarantee).
unsafe fn live_instance<M: Fmi2Model>(c: sys::fmi2Component) -> Option<NonNull<Instance<M>>> {
    let ptr = NonNull::new(c.cast::<Instance<M>>())?;
    if !ptr.as_ptr().is_aligned() {
        return None;
    }
    // SAFETY: by the contract above `ptr` points to an `Instance<M>`, which is `repr(C)` with
    // its `u64` tag first; reading the tag refuses pointers of another model or FMU.
    let tag = unsafe { ptr.cast::<u64>().read() };
    Instance::<M>::is_live_tag(tag).then_some(ptr)
}

/// Runs `body` on the instance behind `c` inside the panic boundary.
///
/// # Safety
///
/// As for [`live_instance`], and `c` not used by another thread during the call (the FMI
/// standard's rule for importers).
unsafe fn with_instance<M: Fmi2Model>(
    func: &'static str,
    c: sys::fmi2Component,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> sys::fmi2Status {
    // SAFETY: forwarded.
    let Some(ptr) = (unsafe { live_instance::<M>(c) }) else {
        return Status::Error.to_raw();
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live instance (checked tag), used by this thread only during the call.
        body(unsafe { &mut *ptr.as_ptr() })
    }));
    match result {
        Ok(status) => status.to_raw(),
        Err(payload) => {
            let message = panic_message(&*payload);
            // Marking and logging must not panic out either; a payload whose drop panics is
            // caught as well.
            let _ = catch_unwind(AssertUnwindSafe(move || {
                drop(payload);
                // SAFETY: as above; the `&mut` of the panicked call is gone after unwinding.
                unsafe { (*ptr.as_ptr()).mark_fatal(func, &message) };
            }));
            Status::Fatal.to_raw()
        }
    }
}

/// `body` on the live instance `c` if the state machine allows `rule` in its state
/// ([`Instance::run`]), panics caught ([`with_instance`]).
///
/// # Safety
///
/// As for [`with_instance`].
unsafe fn run_rule<M: Fmi2Model>(
    c: sys::fmi2Component,
    rule: m::FnRule,
    body: impl FnOnce(&mut Instance<M>) -> Op<Status>,
) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(rule.name, c, |inst| flatten(inst.run(rule, body))) }
}

/// The getters of values: `op` with the `nvr` value references `vr` and the importer's `nvr`
/// elements of `value` to fill, under `rule` ([`run_rule`]).
///
/// # Safety
///
/// As for [`with_instance`]; `vr` and `value` NULL or `nvr` elements.
unsafe fn get_values<M: Fmi2Model, T>(
    c: sys::fmi2Component,
    rule: m::FnRule,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    op: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Op<Status>,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let out = out_slice(s, rule.name, "value[]", value, nvr)?;
            op(s, vrs, out)
        })
    }
}

/// The status getters: `*value = get(instance, kind)` under `rule` ([`run_rule`]).
///
/// # Safety
///
/// As for [`with_instance`]; `value` NULL or valid for writing.
unsafe fn status_value<M: Fmi2Model, T>(
    c: sys::fmi2Component,
    rule: m::FnRule,
    value: *mut T,
    kind: sys::fmi2StatusKind,
    get: impl FnOnce(&mut Instance<M>, sys::fmi2StatusKind) -> Op<T>,
) -> sys::fmi2Status {
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let out = out_value(s, rule.name, "value", value)?;
            *out = get(s, kind)?;
            Ok(Status::Ok)
        })
    }
}

/// The Model Exchange arrays the model fills: `op` with the importer's `n` elements of
/// `array` (named `what` in messages), under `rule` ([`run_rule`]).
///
/// # Safety
///
/// As for [`with_instance`]; `array` NULL or `n` writable elements.
unsafe fn model_array<M: Fmi2Model>(
    c: sys::fmi2Component,
    rule: m::FnRule,
    what: &str,
    array: *mut sys::fmi2Real,
    n: usize,
    op: impl FnOnce(&mut Instance<M>, &mut [f64]) -> Op<Status>,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let out = out_slice(s, rule.name, what, array, n)?;
            op(s, out)
        })
    }
}

/// A slice from an input array of the importer; an error naming `what` if it is NULL (or
/// misaligned) with `n > 0`.
///
/// # Safety
///
/// A non-NULL `ptr` must point to `n` initialized `T` that stay unchanged during the call.
unsafe fn in_slice<'a, T>(
    inst: &mut Instance<impl Fmi2Model>,
    func: &str,
    what: &str,
    ptr: *const T,
    n: usize,
) -> Op<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(inst, func, what, ptr, n)?;
    // SAFETY: non-NULL, aligned, `n * size_of::<T>() <= isize::MAX` (checked), and valid for
    // `n` elements by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from an output array of the importer (see [`in_slice`]).
///
/// # Safety
///
/// A non-NULL `ptr` must point to `n` writable `T` not otherwise accessed during the call.
unsafe fn out_slice<'a, T>(
    inst: &mut Instance<impl Fmi2Model>,
    func: &str,
    what: &str,
    ptr: *mut T,
    n: usize,
) -> Op<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(inst, func, what, ptr, n)?;
    // SAFETY: as in `in_slice`, plus exclusive access by the caller's contract. Every `T` used
    // here (numbers and pointers) is valid for any bit pattern, so the previous content does
    // not matter.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

fn check_array<T>(
    inst: &mut Instance<impl Fmi2Model>,
    func: &str,
    what: &str,
    ptr: *const T,
    n: usize,
) -> Op<()> {
    if ptr.is_null() {
        return inst.fail(func, format!("{what} is NULL but its length is {n}"));
    }
    if !ptr.is_aligned() {
        return inst.fail(func, format!("{what} is not aligned for its element type"));
    }
    if n.checked_mul(size_of::<T>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return inst.fail(func, format!("{what} has an impossible length {n}"));
    }
    Ok(())
}

/// A reference to a single output value of the importer.
///
/// # Safety
///
/// A non-NULL `ptr` must be valid for writing one `T`.
unsafe fn out_value<'a, T>(
    inst: &mut Instance<impl Fmi2Model>,
    func: &str,
    what: &str,
    ptr: *mut T,
) -> Op<&'a mut T> {
    // A single value, not an array: its NULL message says no length.
    if ptr.is_null() {
        return inst.fail(func, format!("{what} is NULL"));
    }
    // SAFETY: forwarded.
    let s = unsafe { out_slice(inst, func, what, ptr, 1) }?;
    Ok(&mut s[0])
}

/// A Rust string of a C string argument.
///
/// # Safety
///
/// A non-NULL `s` must be a NUL-terminated string valid during the call.
unsafe fn str_arg<'a>(
    inst: &mut Instance<impl Fmi2Model>,
    func: &str,
    what: &str,
    s: *const c_char,
) -> Op<&'a str> {
    if s.is_null() {
        return inst.fail(func, format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    match unsafe { CStr::from_ptr(s) }.to_str() {
        Ok(s) => Ok(s),
        Err(e) => inst.fail(func, format!("{what} is not UTF-8: {e}")),
    }
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// Returns NULL, after logging the reason when a logger is available, if `functions` or
/// `functions->logger` is NULL, `instanceName` or `fmuGUID` is NULL, `fmuType` is not
/// an interface the model implements ([`Fmi2Model::MODEL_EXCHANGE`],
/// [`Fmi2Model::CO_SIMULATION`]), the GUID is not the model's, the variable table is invalid, or the
/// model refuses to instantiate (or panics). `fmuResourceLocation` and `componentEnvironment`
/// may be NULL. The instance is allocated by Rust; `allocateMemory`/`freeMemory` are not used
/// (nothing in FMI 2.0 must be freed by the importer) and may be NULL.
///
/// # Safety
///
/// Pointer arguments must be NULL or valid as the FMI 2.0 standard says; the callbacks must
/// stay callable until `fmi2FreeInstance` (the struct itself is copied).
pub unsafe fn instantiate<M: Fmi2Model>(
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    guid: sys::fmi2String,
    resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    visible: sys::fmi2Boolean,
    logging_on: sys::fmi2Boolean,
) -> sys::fmi2Component {
    let func = m::INSTANTIATE.name;
    if functions.is_null() || !functions.is_aligned() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL, aligned, valid by the caller's contract; copied once.
    let callbacks = unsafe { functions.read() };
    let Some(logger_fn) = callbacks.logger else {
        return std::ptr::null_mut();
    };
    let env = callbacks.componentEnvironment;
    let name = if instance_name.is_null() {
        None
    } else {
        // SAFETY: non-NULL C string by the caller's contract.
        Some(
            unsafe { CStr::from_ptr(instance_name) }
                .to_string_lossy()
                .into_owned(),
        )
    };
    let on = logging_on != 0;
    let shown_name = name.clone().unwrap_or_default();
    let logger = || Logger::callback(logger_fn, env, &shown_name, M::LOG_CATEGORIES, on);
    let result = catch_unwind(AssertUnwindSafe(|| {
        let mut log = logger();
        if name.is_none() {
            log.log_status(Status::Error, &format!("{func}: instanceName is NULL"));
            return std::ptr::null_mut();
        }
        let ty = match fmu_type {
            sys::fmi2Type_fmi2ModelExchange => FmuType::ModelExchange,
            sys::fmi2Type_fmi2CoSimulation => FmuType::CoSimulation,
            _ => {
                log.log_status(
                    Status::Error,
                    &format!(
                        "{func}: fmuType = {fmu_type} (unknown) is not an fmi2Type \
                         (fmi2ModelExchange = {}, fmi2CoSimulation = {})",
                        sys::fmi2Type_fmi2ModelExchange,
                        sys::fmi2Type_fmi2CoSimulation
                    ),
                );
                return std::ptr::null_mut();
            }
        };
        if guid.is_null() {
            log.log_status(Status::Error, &format!("{func}: fmuGUID is NULL"));
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL C string by the caller's contract.
        let guid = unsafe { CStr::from_ptr(guid) }.to_string_lossy();
        let resource = if resource_location.is_null() {
            None
        } else {
            // SAFETY: non-NULL C string by the caller's contract.
            match unsafe { CStr::from_ptr(resource_location) }.to_str() {
                Ok(r) => Some(r),
                Err(e) => {
                    log.log_status(
                        Status::Error,
                        &format!("{func}: fmuResourceLocation is not UTF-8: {e}"),
                    );
                    return std::ptr::null_mut();
                }
            }
        };
        match Instance::<M>::create(log, ty, &guid, resource, visible != 0) {
            Ok(instance) => Box::into_raw(Box::new(instance)).cast(),
            Err(_) => std::ptr::null_mut(),
        }
    }));
    result.unwrap_or_else(|payload| {
        let message = panic_message(&*payload);
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(payload);
            logger().log_status(
                Status::Fatal,
                &format!("{func}: panic in the FMU: {message}"),
            );
        }));
        std::ptr::null_mut()
    })
}

/// `fmi2FreeInstance`: frees the instance and every FMU state it handed out. NULL or a
/// pointer that is not a live instance is ignored.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `c` must not be used afterwards.
pub unsafe fn free_instance<M: Fmi2Model>(c: sys::fmi2Component) {
    // SAFETY: forwarded.
    let Some(ptr) = (unsafe { live_instance::<M>(c) }) else {
        return;
    };
    // A panic in a destructor is caught: the memory may leak then, nothing worse.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is the live `Box<Instance<M>>` made by `instantiate`; clearing its tag
        // first makes a second `fmi2FreeInstance` (while the memory is not reused) a no-op.
        unsafe {
            (*ptr.as_ptr()).mark_freed();
            drop(Box::from_raw(ptr.as_ptr()));
        }
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `categories` NULL or `n_categories` C strings.
pub unsafe fn set_debug_logging<M: Fmi2Model>(
    c: sys::fmi2Component,
    logging_on: sys::fmi2Boolean,
    n_categories: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    let rule = m::SET_DEBUG_LOGGING;
    // SAFETY: forwarded; the closure only touches `categories` as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let ptrs = in_slice(s, rule.name, "categories[]", categories, n_categories)?;
            let mut names = Vec::with_capacity(ptrs.len());
            for (i, &p) in ptrs.iter().enumerate() {
                names.push(str_arg(s, rule.name, &format!("categories[{i}]"), p)?);
            }
            s.op_set_debug_logging(logging_on != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn setup_experiment<M: Fmi2Model>(
    c: sys::fmi2Component,
    tolerance_defined: sys::fmi2Boolean,
    tolerance: sys::fmi2Real,
    start_time: sys::fmi2Real,
    stop_time_defined: sys::fmi2Boolean,
    stop_time: sys::fmi2Real,
) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe {
        with_instance::<M>(m::SETUP_EXPERIMENT.name, c, |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn enter_initialization_mode<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe {
        with_instance::<M>(m::ENTER_INITIALIZATION_MODE.name, c, |inst| {
            inst.enter_initialization_mode()
        })
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn exit_initialization_mode<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe {
        with_instance::<M>(m::EXIT_INITIALIZATION_MODE.name, c, |inst| {
            inst.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn terminate<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(m::TERMINATE.name, c, |inst| inst.terminate()) }
}

/// `fmi2Reset`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn reset<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(m::RESET.name, c, |inst| inst.reset()) }
}

/// `fmi2GetReal`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `vr` and `value` NULL or `nvr` elements.
pub unsafe fn get_real<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe { get_values::<M, _>(c, m::GET_REAL, vr, nvr, value, Instance::op_get_real) }
}

/// `fmi2GetInteger`.
///
/// # Safety
///
/// As for [`get_real`].
pub unsafe fn get_integer<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *mut sys::fmi2Integer,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe { get_values::<M, _>(c, m::GET_INTEGER, vr, nvr, value, Instance::op_get_integer) }
}

/// `fmi2GetBoolean` (writes `fmi2True` / `fmi2False`).
///
/// # Safety
///
/// As for [`get_real`].
pub unsafe fn get_boolean<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        get_values::<M, _>(c, m::GET_BOOLEAN, vr, nvr, value, |s, vrs, out| {
            let mut bools = vec![false; vrs.len()];
            let status = s.op_get_boolean(vrs, &mut bools)?;
            for (o, b) in out.iter_mut().zip(bools) {
                *o = boolean(b);
            }
            Ok(status)
        })
    }
}

/// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` of this instance
/// (or until it is reset or freed).
///
/// # Safety
///
/// As for [`get_real`].
pub unsafe fn get_string<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    let rule = m::GET_STRING;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let out = out_slice(s, rule.name, "value[]", value, nvr)?;
            let status = s.op_get_string(vrs)?;
            for (o, string) in out.iter_mut().zip(s.last_strings()) {
                *o = string.as_ptr();
            }
            Ok(status)
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `vr` and `value` NULL or `nvr` elements.
pub unsafe fn set_real<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Real,
) -> sys::fmi2Status {
    let rule = m::SET_REAL;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let values = in_slice(s, rule.name, "value[]", value, nvr)?;
            s.op_set_real(vrs, values)
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
///
/// As for [`set_real`].
pub unsafe fn set_integer<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Integer,
) -> sys::fmi2Status {
    let rule = m::SET_INTEGER;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let values = in_slice(s, rule.name, "value[]", value, nvr)?;
            s.op_set_integer(vrs, values)
        })
    }
}

/// `fmi2SetBoolean` (any non-zero value is true).
///
/// # Safety
///
/// As for [`set_real`].
pub unsafe fn set_boolean<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Boolean,
) -> sys::fmi2Status {
    let rule = m::SET_BOOLEAN;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let values = in_slice(s, rule.name, "value[]", value, nvr)?;
            let bools: Vec<bool> = values.iter().map(|&b| b != 0).collect();
            s.op_set_boolean(vrs, &bools)
        })
    }
}

/// `fmi2SetString`: a NULL `value[i]` or one that is not UTF-8 is `fmi2Error`, logged with
/// the variable's name.
///
/// # Safety
///
/// As for [`set_real`]; each non-NULL `value[i]` a C string.
pub unsafe fn set_string<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    let rule = m::SET_STRING;
    // SAFETY: forwarded; the arrays and strings are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let ptrs = in_slice(s, rule.name, "value[]", value, nvr)?;
            s.check_settable(rule.name, VarType::String, vrs)?;
            let mut strings = Vec::with_capacity(nvr);
            for (i, (&vr, &p)) in vrs.iter().zip(ptrs).enumerate() {
                let what = format!("value[{i}] (for {})", s.var_name(VarType::String, vr));
                strings.push(str_arg(s, rule.name, &what, p)?);
            }
            s.op_set_string(vrs, &strings)
        })
    }
}

/// The registered FMU state behind `state`, or a logged error.
fn registered<M: Fmi2Model>(
    inst: &mut Instance<M>,
    func: &str,
    state: sys::fmi2FMUstate,
) -> Op<NonNull<FmuState<M>>> {
    if state.is_null() {
        return inst.fail(func, "FMUstate is NULL");
    }
    match inst.states.find(state) {
        Some(p) => Ok(p),
        None => inst.fail(
            func,
            format!("FMUstate {state:p} is not a live FMU state of this instance"),
        ),
    }
}

/// `fmi2GetFMUstate`: a new state if `*FMUstate` is NULL, else overwrites that state (which
/// must be a live state of this instance).
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `fmu_state` NULL or valid for reading and writing one pointer.
pub unsafe fn get_fmu_state<M: Fmi2Model>(
    c: sys::fmi2Component,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let rule = m::GET_FMU_STATE;
    // SAFETY: forwarded; `fmu_state` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let slot = out_value(s, rule.name, "FMUstate", fmu_state)?;
            let snapshot = s.snapshot();
            if slot.is_null() {
                *slot = s.states.insert(snapshot).as_ptr().cast();
            } else {
                let mut p = registered(s, rule.name, *slot)?;
                // SAFETY: a live box owned by the registry, not otherwise borrowed.
                *p.as_mut() = snapshot;
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn set_fmu_state<M: Fmi2Model>(
    c: sys::fmi2Component,
    fmu_state: sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let rule = m::SET_FMU_STATE;
    // SAFETY: forwarded.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let p = registered(s, rule.name, fmu_state)?;
            // SAFETY: a live box owned by the registry; `op_restore` does not touch the
            // registry, so the box stays alive and unaliased during the call.
            s.op_restore(p.as_ref())
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` (nothing if it is NULL) and sets it to NULL.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `fmu_state` NULL or valid for reading and writing one pointer.
pub unsafe fn free_fmu_state<M: Fmi2Model>(
    c: sys::fmi2Component,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let rule = m::FREE_FMU_STATE;
    // SAFETY: forwarded; `fmu_state` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let slot = out_value(s, rule.name, "FMUstate", fmu_state)?;
            if slot.is_null() {
                return Ok(Status::Ok);
            }
            if !s.states.remove(*slot) {
                let p = *slot;
                return s.fail(
                    rule.name,
                    format!("*FMUstate {p:p} is not a live FMU state of this instance"),
                );
            }
            *slot = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `size` NULL or valid for writing.
pub unsafe fn serialized_fmu_state_size<M: Fmi2Model>(
    c: sys::fmi2Component,
    fmu_state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    let rule = m::SERIALIZED_FMU_STATE_SIZE;
    // SAFETY: forwarded; `size` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let p = registered(s, rule.name, fmu_state)?;
            let out = out_value(s, rule.name, "size", size)?;
            // SAFETY: a live box owned by the registry, only read here.
            *out = crate::state_bytes::encode(p.as_ref()).len();
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be exactly what `fmi2SerializedFMUstateSize`
/// returned.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `serialized_state` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmi2Model>(
    c: sys::fmi2Component,
    fmu_state: sys::fmi2FMUstate,
    serialized_state: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    let rule = m::SERIALIZE_FMU_STATE;
    // SAFETY: forwarded; the buffer is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let p = registered(s, rule.name, fmu_state)?;
            // SAFETY: a live box owned by the registry, only read here.
            let bytes = crate::state_bytes::encode(p.as_ref());
            if size != bytes.len() {
                return s.fail(
                    rule.name,
                    format!(
                        "size = {size}, but the serialized state has {} bytes (see \
                         fmi2SerializedFMUstateSize)",
                        bytes.len()
                    ),
                );
            }
            let out = out_slice(s, rule.name, "serializedState[]", serialized_state, size)?;
            for (o, b) in out.iter_mut().zip(&bytes) {
                *o = *b as sys::fmi2Byte;
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a new state if `*FMUstate` is NULL, else overwrites that state
/// (which must be a live state of this instance). Refused bytes leave `*FMUstate` and the
/// instance's model and time unchanged (the call returns `fmi2Error`, so the state machine
/// goes to `error`, as for every `fmi2Error`).
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `serialized_state` NULL or `size` readable bytes, `fmu_state`
/// NULL or valid for reading and writing one pointer.
pub unsafe fn deserialize_fmu_state<M: Fmi2Model>(
    c: sys::fmi2Component,
    serialized_state: *const sys::fmi2Byte,
    size: usize,
    fmu_state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let rule = m::DESERIALIZE_FMU_STATE;
    // SAFETY: forwarded; the buffers are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let bytes = in_slice(
                s,
                rule.name,
                "serializedState[]",
                serialized_state.cast::<u8>(),
                size,
            )?;
            let slot = out_value(s, rule.name, "FMUstate", fmu_state)?;
            let target = if slot.is_null() {
                None
            } else {
                Some(registered(s, rule.name, *slot)?)
            };
            let state = s.op_deserialize(bytes)?;
            match target {
                None => *slot = s.states.insert(state).as_ptr().cast(),
                // SAFETY: a live box owned by the registry, not otherwise borrowed.
                Some(mut p) => *p.as_mut() = state,
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi2GetDirectionalDerivative`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); each array NULL or of its count.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Fmi2Model>(
    c: sys::fmi2Component,
    v_unknown_ref: *const sys::fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const sys::fmi2ValueReference,
    n_known: usize,
    dv_known: *const sys::fmi2Real,
    dv_unknown: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    let rule = m::GET_DIRECTIONAL_DERIVATIVE;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let unknowns = in_slice(s, rule.name, "vUnknown_ref[]", v_unknown_ref, n_unknown)?;
            let knowns = in_slice(s, rule.name, "vKnown_ref[]", v_known_ref, n_known)?;
            let seed = in_slice(s, rule.name, "dvKnown[]", dv_known, n_known)?;
            let out = out_slice(s, rule.name, "dvUnknown[]", dv_unknown, n_unknown)?;
            s.op_directional(unknowns, knowns, seed, out)
        })
    }
}

/// `fmi2SetRealInputDerivatives`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); each array NULL or `nvr` elements.
pub unsafe fn set_real_input_derivatives<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    order: *const sys::fmi2Integer,
    value: *const sys::fmi2Real,
) -> sys::fmi2Status {
    let rule = m::SET_REAL_INPUT_DERIVATIVES;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let orders = in_slice(s, rule.name, "order[]", order, nvr)?;
            let values = in_slice(s, rule.name, "value[]", value, nvr)?;
            s.op_set_input_derivatives(vrs, orders, values)
        })
    }
}

/// `fmi2GetRealOutputDerivatives`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); each array NULL or `nvr` elements.
pub unsafe fn get_real_output_derivatives<M: Fmi2Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    order: *const sys::fmi2Integer,
    value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    let rule = m::GET_REAL_OUTPUT_DERIVATIVES;
    // SAFETY: forwarded; the arrays are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let vrs = in_slice(s, rule.name, "vr[]", vr, nvr)?;
            let orders = in_slice(s, rule.name, "order[]", order, nvr)?;
            let out = out_slice(s, rule.name, "value[]", value, nvr)?;
            s.op_get_output_derivatives(vrs, orders, out)
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn do_step<M: Fmi2Model>(
    c: sys::fmi2Component,
    current_communication_point: sys::fmi2Real,
    communication_step_size: sys::fmi2Real,
    no_set_fmu_state_prior_to_current_point: sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe {
        with_instance::<M>(m::DO_STEP.name, c, |inst| {
            inst.do_step(
                current_communication_point,
                communication_step_size,
                no_set_fmu_state_prior_to_current_point != 0,
            )
        })
    }
}

/// `fmi2CancelStep`: always `fmi2Error` (steps are synchronous).
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn cancel_step<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(m::CANCEL_STEP.name, c, |inst| inst.cancel_step()) }
}

/// `fmi2GetStatus`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `value` NULL or valid for writing.
pub unsafe fn get_status<M: Fmi2Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Status,
) -> sys::fmi2Status {
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        status_value::<M, _>(c, m::GET_STATUS, value, kind, |s, kind| {
            Ok(s.op_get_status(kind)?.to_raw())
        })
    }
}

/// `fmi2GetRealStatus`.
///
/// # Safety
///
/// As for [`get_status`].
pub unsafe fn get_real_status<M: Fmi2Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        status_value::<M, _>(
            c,
            m::GET_REAL_STATUS,
            value,
            kind,
            Instance::op_get_real_status,
        )
    }
}

/// `fmi2GetIntegerStatus`.
///
/// # Safety
///
/// As for [`get_status`].
pub unsafe fn get_integer_status<M: Fmi2Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Integer,
) -> sys::fmi2Status {
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        status_value::<M, _>(
            c,
            m::GET_INTEGER_STATUS,
            value,
            kind,
            Instance::op_get_integer_status,
        )
    }
}

/// `fmi2GetBooleanStatus`.
///
/// # Safety
///
/// As for [`get_status`].
pub unsafe fn get_boolean_status<M: Fmi2Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        status_value::<M, _>(c, m::GET_BOOLEAN_STATUS, value, kind, |s, kind| {
            Ok(boolean(s.op_get_boolean_status(kind)?))
        })
    }
}

/// `fmi2GetStringStatus`.
///
/// # Safety
///
/// As for [`get_status`].
pub unsafe fn get_string_status<M: Fmi2Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    let rule = m::GET_STRING_STATUS;
    // SAFETY: forwarded; `value` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            out_value(s, rule.name, "value", value)?;
            s.op_get_string_status(kind)?;
            Ok(Status::Ok)
        })
    }
}

/// `fmi2EnterEventMode`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn enter_event_mode<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(m::ENTER_EVENT_MODE.name, c, |inst| inst.enter_event_mode()) }
}

/// `fmi2NewDiscreteStates`: fills `*fmi2eventInfo` (`nextEventTime` is 0 when
/// `nextEventTimeDefined` is false).
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `event_info` NULL or
/// valid for writing one `fmi2EventInfo`.
pub unsafe fn new_discrete_states<M: Fmi2Model>(
    c: sys::fmi2Component,
    event_info: *mut sys::fmi2EventInfo,
) -> sys::fmi2Status {
    let rule = m::NEW_DISCRETE_STATES;
    // SAFETY: forwarded; `event_info` is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let out = out_value(s, rule.name, "fmi2eventInfo", event_info)?;
            let info = s.op_new_discrete_states()?;
            *out = sys::fmi2EventInfo {
                newDiscreteStatesNeeded: boolean(info.new_discrete_states_needed),
                terminateSimulation: boolean(info.terminate_simulation),
                nominalsOfContinuousStatesChanged: boolean(
                    info.nominals_of_continuous_states_changed,
                ),
                valuesOfContinuousStatesChanged: boolean(info.values_of_continuous_states_changed),
                nextEventTimeDefined: boolean(info.next_event_time.is_some()),
                nextEventTime: info.next_event_time.unwrap_or(0.0),
            };
            Ok(Status::Ok)
        })
    }
}

/// `fmi2True` or `fmi2False`.
fn boolean(b: bool) -> sys::fmi2Boolean {
    (if b { sys::fmi2True } else { sys::fmi2False }) as sys::fmi2Boolean
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn enter_continuous_time_mode<M: Fmi2Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe {
        with_instance::<M>(m::ENTER_CONTINUOUS_TIME_MODE.name, c, |inst| {
            inst.enter_continuous_time_mode()
        })
    }
}

/// `fmi2CompletedIntegratorStep`: `*terminateSimulation` is always `fmi2False` on success.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `enter_event_mode` and
/// `terminate_simulation` NULL or valid for writing.
pub unsafe fn completed_integrator_step<M: Fmi2Model>(
    c: sys::fmi2Component,
    no_set_fmu_state_prior_to_current_point: sys::fmi2Boolean,
    enter_event_mode: *mut sys::fmi2Boolean,
    terminate_simulation: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    let rule = m::COMPLETED_INTEGRATOR_STEP;
    // SAFETY: forwarded; the two pointers are used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let enter = out_value(s, rule.name, "enterEventMode", enter_event_mode)?;
            let terminate = out_value(s, rule.name, "terminateSimulation", terminate_simulation)?;
            let event =
                s.op_completed_integrator_step(no_set_fmu_state_prior_to_current_point != 0)?;
            *enter = boolean(event);
            *terminate = boolean(false);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetTime`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)).
pub unsafe fn set_time<M: Fmi2Model>(
    c: sys::fmi2Component,
    time: sys::fmi2Real,
) -> sys::fmi2Status {
    // SAFETY: forwarded.
    unsafe { with_instance::<M>(m::SET_TIME.name, c, |inst| inst.set_time(time)) }
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `x` NULL or `nx`
/// elements.
pub unsafe fn set_continuous_states<M: Fmi2Model>(
    c: sys::fmi2Component,
    x: *const sys::fmi2Real,
    nx: usize,
) -> sys::fmi2Status {
    let rule = m::SET_CONTINUOUS_STATES;
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        run_rule::<M>(c, rule, |s| {
            let x = in_slice(s, rule.name, "x[]", x, nx)?;
            s.op_set_continuous_states(x)
        })
    }
}

/// `fmi2GetDerivatives`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `derivatives` NULL or
/// `nx` writable elements.
pub unsafe fn get_derivatives<M: Fmi2Model>(
    c: sys::fmi2Component,
    derivatives: *mut sys::fmi2Real,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        model_array::<M>(
            c,
            m::GET_DERIVATIVES,
            "derivatives[]",
            derivatives,
            nx,
            Instance::op_get_derivatives,
        )
    }
}

/// `fmi2GetEventIndicators`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `event_indicators` NULL
/// or `ni` writable elements.
pub unsafe fn get_event_indicators<M: Fmi2Model>(
    c: sys::fmi2Component,
    event_indicators: *mut sys::fmi2Real,
    ni: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        model_array::<M>(
            c,
            m::GET_EVENT_INDICATORS,
            "eventIndicators[]",
            event_indicators,
            ni,
            Instance::op_get_event_indicators,
        )
    }
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `x` NULL or `nx`
/// writable elements.
pub unsafe fn get_continuous_states<M: Fmi2Model>(
    c: sys::fmi2Component,
    x: *mut sys::fmi2Real,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        model_array::<M>(
            c,
            m::GET_CONTINUOUS_STATES,
            "x[]",
            x,
            nx,
            Instance::op_get_continuous_states,
        )
    }
}

/// `fmi2GetNominalsOfContinuousStates`.
///
/// # Safety
///
/// As for every function of this module (see [Safety](self#safety)); `x_nominal` NULL or `nx`
/// writable elements.
pub unsafe fn get_nominals_of_continuous_states<M: Fmi2Model>(
    c: sys::fmi2Component,
    x_nominal: *mut sys::fmi2Real,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded; the array is used as the contract allows.
    unsafe {
        model_array::<M>(
            c,
            m::GET_NOMINALS_OF_CONTINUOUS_STATES,
            "x_nominal[]",
            x_nominal,
            nx,
            Instance::op_get_nominals,
        )
    }
}
