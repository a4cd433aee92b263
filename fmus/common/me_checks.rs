//! Model Exchange through the C API of any FMU of the workspace, as an importer drives it:
//! the library loaded with `dlopen`, an instance of type `fmi2ModelExchange`, and the
//! variables, states and `<ModelStructure>` read from the FMU's own `modelDescription.xml`
//! (through `fmi2_build`, never a hand-made list). The valve's `tests/fmu_model_exchange.rs`
//! and each rig FMU's `tests/fmu.rs` include this file (`#[path]`) and call its
//! checks with their own [`Subject`]:
//!
//! * [`declared_structure_covers_the_detected_sparsity`] perturbs every state and input at
//!   every operating point, and every derivative or output that moves by more than round-off
//!   ([`moves`]) must be declared as depending on it (`<Derivatives>`, `<Outputs>`); every
//!   parameter and input is perturbed before initialization, and every initial unknown that
//!   moves so must be declared as depending on it (`<InitialUnknowns>`). The declared lists are the union over the points, which
//!   cover the model's modes: a declared dependency that no point shows fails too, so the
//!   lists cannot grow beyond what the model does;
//! * [`directional_derivatives_match_central_differences`] compares
//!   `fmi2GetDirectionalDerivative` of every derivative and output along every state and
//!   input with central differences
//!   through `fmi2SetContinuousStates`, `fmi2SetReal`, `fmi2GetDerivatives` and `fmi2GetReal`;
//! * [`bad_calls_are_refused_and_the_instance_recovers`] checks that wrong `nx`/`ni`, NULL
//!   arrays, NaN states and time, time going back, `fmi2SetContinuousStates` outside continuousTimeMode,
//!   variables set in the wrong mode, and functions of the other interface type each give
//!   `fmi2Error` with a message naming the function, and the instance reproduces a reference
//!   run after `fmi2Reset` and after restoring an FMU state;
//! * [`serialized_states_round_trip_in_continuous_time_mode`] checks that an FMU state serialized in
//!   continuousTimeMode, deserialized and restored into a second instance, gives the same
//!   states, derivatives, event indicators and outputs bit for bit, and the same continuation;
//! * [`corrupted_state_bytes_are_refused_or_restored_sanely`] checks that seeded corruptions of such a
//!   state (most with the checksum fixed, so that they reach the model's payload) are refused
//!   with a message and no change, or restore to finite values;
//! * random call sequences of Model Exchange, legal and illegal, each status against the
//!   state machine of FMI 2.0 section 3.2.3, are the programs of
//!   `tests/common/reliability/api_ops.rs`, which every FMU's tests run in both interface
//!   types;
//! * [`initialization_mode_gives_the_initial_values`] checks that states, derivatives, event indicators
//!   and outputs read in initializationMode are those that initialization then fixes.
#![allow(dead_code)]

/// Declares the suite's checks as `#[test]` functions of the including test crate, each on the
/// `subject()` that the crate defines (its FMU and operating points): the declared structure,
/// directional derivatives, serialized states, bad calls, the values of initialization mode
/// and 2000 corrupted state payloads.
#[allow(unused_macros)]
macro_rules! me_suite {
    () => {
        me_suite!(@tests
            declared_structure_covers_the_detected_sparsity(),
            directional_derivatives_match_central_differences(),
            serialized_states_round_trip_in_continuous_time_mode(),
            bad_calls_are_refused_and_the_instance_recovers(),
            initialization_mode_gives_the_initial_values(),
            corrupted_state_bytes_are_refused_or_restored_sanely(2000),
        );
    };
    // `me_suite!("label" => ["name" = start, ...], ...)`: the suite with `subject()` defined
    // as the crate's library (`SUBJECT`, `rig_fmu_tests!`) at these operating points.
    ($($label:literal => [$($name:literal = $start:expr),* $(,)?]),+ $(,)?) => {
        fn subject() -> me_checks::Subject<'static> {
            let (fmu, md) = me_checks::load(&SUBJECT.library(), env!("CARGO_MANIFEST_DIR"));
            let points = vec![$(me_checks::Point {
                label: $label,
                starts: vec![$(($name, me_checks::Start::from($start))),*],
            }),+];
            me_checks::Subject { fmu, md, points }
        }

        me_suite!();
    };
    (@tests $($check:ident($($arg:expr)?)),* $(,)?) => {
        $(
            #[test]
            fn $check() {
                me_checks::$check(&subject() $(, $arg)?);
            }
        )*
    };
}

use std::collections::{BTreeMap, BTreeSet};
use std::ffi::c_char;
use std::ptr::{null, null_mut};

use fmi2_build::{Causality, Initial, ModelDescription, VarType, Variability, Variable};
use fmi2_cs::sys;
use fmi2_cs::testing::{LoadedFmu, Recorder, instantiate};

/// `fmi2OK`.
pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
/// `fmi2Error`.
pub const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;

/// A start value of a variable, set before `fmi2SetupExperiment`.
#[derive(Debug, Clone, Copy)]
pub enum Start {
    /// Real.
    Real(f64),
    /// Integer (or enumeration).
    Integer(i32),
    /// Boolean.
    Boolean(bool),
}

impl From<f64> for Start {
    fn from(x: f64) -> Self {
        Start::Real(x)
    }
}

impl From<bool> for Start {
    fn from(b: bool) -> Self {
        Start::Boolean(b)
    }
}

/// An operating point: the start values an instance is initialized with, and the mode that
/// initialization (a steady state, or the model's own start) gives it.
#[derive(Debug, Clone)]
pub struct Point {
    /// What the point is (shown in failure messages).
    pub label: &'static str,
    /// Start values by variable name.
    pub starts: Vec<(&'static str, Start)>,
}

/// The FMU under test.
pub struct Subject<'a> {
    /// The loaded library.
    pub fmu: &'a LoadedFmu,
    /// Its model description.
    pub md: &'a ModelDescription,
    /// Operating points that together reach every mode whose equations differ.
    pub points: Vec<Point>,
}

/// The library at `library` and the `modelDescription.xml` of `manifest_dir`, loaded once per
/// test process.
pub fn load(
    library: &std::path::Path,
    manifest_dir: &str,
) -> &'static (LoadedFmu, ModelDescription) {
    static LOADED: std::sync::OnceLock<(LoadedFmu, ModelDescription)> = std::sync::OnceLock::new();
    LOADED.get_or_init(|| {
        let xml = std::path::Path::new(manifest_dir).join("modelDescription.xml");
        (
            LoadedFmu::load(library).expect("the library loads and resolves all functions"),
            fmi2_build::load(&xml).expect("modelDescription.xml loads"),
        )
    })
}

/// `fmi2EventInfo` as read back.
#[derive(Debug, Clone, Copy)]
pub struct Info {
    /// `newDiscreteStatesNeeded`.
    pub again: bool,
    /// `valuesOfContinuousStatesChanged`.
    pub states_changed: bool,
}

/// One Model Exchange instance with its logger; freed on drop.
pub struct Me<'a> {
    /// The library.
    pub fmu: &'a LoadedFmu,
    /// The component.
    pub c: sys::fmi2Component,
    /// What it logged.
    pub rec: Box<Recorder>,
    _cb: Box<sys::fmi2CallbackFunctions>,
    /// Number of continuous states.
    pub nx: usize,
    /// Number of event indicators.
    pub nz: usize,
}

impl<'a> Me<'a> {
    /// `fmi2Instantiate(fmi2ModelExchange)` with the description's GUID, logging on.
    pub fn new(s: &Subject<'a>) -> Self {
        Self::of_type(s, sys::fmi2Type_fmi2ModelExchange).expect("fmi2Instantiate succeeds")
    }

    /// An instance of type `ty`; `None` if `fmi2Instantiate` returned NULL.
    pub fn of_type(s: &Subject<'a>, ty: sys::fmi2Type) -> Option<Self> {
        let rec = Box::new(Recorder::default());
        let (c, cb) = instantiate(s.fmu, "me-test", ty, &s.md.guid, &rec, true);
        (!c.is_null()).then(|| Me {
            fmu: s.fmu,
            c,
            rec,
            _cb: cb,
            nx: s.md.states().len(),
            nz: s.md.number_of_event_indicators,
        })
    }

    /// The error messages logged since the last call, joined.
    pub fn log(&self) -> String {
        self.rec
            .take()
            .into_iter()
            .map(|r| r.message)
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Sets a start value by name (panics unless OK).
    pub fn start(&self, md: &ModelDescription, name: &str, value: Start) {
        let v = md
            .variable(name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        // SAFETY: a live instance, one value.
        let st = unsafe {
            match value {
                Start::Real(x) => (self.fmu.fmi2SetReal)(self.c, &v.vr, 1, &x),
                Start::Integer(i) => (self.fmu.fmi2SetInteger)(self.c, &v.vr, 1, &i),
                Start::Boolean(b) => {
                    let b = sys::fmi2Boolean::from(b);
                    (self.fmu.fmi2SetBoolean)(self.c, &v.vr, 1, &b)
                }
            }
        };
        assert_eq!(st, OK, "setting {name} = {value:?}: {}", self.log());
    }

    /// `fmi2SetupExperiment(start 0)` and `fmi2EnterInitializationMode`.
    pub fn enter(&self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                (self.fmu.fmi2SetupExperiment)(self.c, 0, 0.0, 0.0, 0, 0.0),
                OK
            );
            assert_eq!(
                (self.fmu.fmi2EnterInitializationMode)(self.c),
                OK,
                "{}",
                self.log()
            );
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit(&self) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2ExitInitializationMode)(self.c) }
    }

    /// `fmi2NewDiscreteStates`.
    pub fn new_discrete_states(&self) -> (sys::fmi2Status, Info) {
        let mut e = sys::fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        // SAFETY: a live instance and a writable event info.
        let st = unsafe { (self.fmu.fmi2NewDiscreteStates)(self.c, &mut e) };
        (
            st,
            Info {
                again: e.newDiscreteStatesNeeded != 0,
                states_changed: e.valuesOfContinuousStatesChanged != 0,
            },
        )
    }

    /// Event iteration until no new discrete states are needed (panics after 20).
    pub fn iterate(&self) {
        for _ in 0..20 {
            let (st, info) = self.new_discrete_states();
            assert_eq!(st, OK, "fmi2NewDiscreteStates: {}", self.log());
            if !info.again {
                return;
            }
        }
        panic!("event iteration does not converge");
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_ct(&self) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2EnterContinuousTimeMode)(self.c) }
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event(&self) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2EnterEventMode)(self.c) }
    }

    /// `fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn completed(&self) -> sys::fmi2Status {
        let (mut enter, mut term) = (0, 0);
        // SAFETY: a live instance and two writable flags.
        unsafe { (self.fmu.fmi2CompletedIntegratorStep)(self.c, 1, &mut enter, &mut term) }
    }

    /// `fmi2SetTime`.
    pub fn set_time(&self, t: f64) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2SetTime)(self.c, t) }
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_x(&self, x: &[f64]) -> sys::fmi2Status {
        // SAFETY: a live instance, `x.len()` readable values.
        unsafe { (self.fmu.fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }

    /// `n` values of the array getter `get` named `what` (panics unless OK).
    fn array(
        &self,
        what: &str,
        n: usize,
        get: <sys::fmi2GetDerivativesTYPE as fmi2_cs::testing::FnOf>::F,
    ) -> Vec<f64> {
        let mut v = vec![f64::NAN; n];
        // SAFETY: a live instance, `n` writable values.
        let st = unsafe { get(self.c, v.as_mut_ptr(), n) };
        assert_eq!(st, OK, "{what}: {}", self.log());
        v
    }

    /// `fmi2GetContinuousStates` (panics unless OK).
    pub fn x(&self) -> Vec<f64> {
        let get = self.fmu.fmi2GetContinuousStates;
        self.array("fmi2GetContinuousStates", self.nx, get)
    }

    /// `fmi2GetDerivatives` (panics unless OK).
    pub fn dx(&self) -> Vec<f64> {
        self.array("fmi2GetDerivatives", self.nx, self.fmu.fmi2GetDerivatives)
    }

    /// `fmi2GetEventIndicators` (panics unless OK).
    pub fn z(&self) -> Vec<f64> {
        let get = self.fmu.fmi2GetEventIndicators;
        self.array("fmi2GetEventIndicators", self.nz, get)
    }

    /// `fmi2GetNominalsOfContinuousStates` (panics unless OK).
    pub fn nominals(&self) -> Vec<f64> {
        let get = self.fmu.fmi2GetNominalsOfContinuousStates;
        self.array("fmi2GetNominalsOfContinuousStates", self.nx, get)
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: u32, x: f64) -> sys::fmi2Status {
        // SAFETY: a live instance, one value.
        unsafe { (self.fmu.fmi2SetReal)(self.c, &vr, 1, &x) }
    }

    /// `fmi2GetReal` of several variables (panics unless OK).
    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: a live instance, as many values as references.
        let st = unsafe { (self.fmu.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(st, OK, "fmi2GetReal: {}", self.log());
        v
    }

    /// `fmi2GetDirectionalDerivative`.
    pub fn directional(
        &self,
        unknowns: &[u32],
        known: u32,
        seed: f64,
    ) -> (sys::fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; unknowns.len()];
        // SAFETY: a live instance; arrays of the lengths given.
        let st = unsafe {
            (self.fmu.fmi2GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                &known,
                1,
                &seed,
                out.as_mut_ptr(),
            )
        };
        (st, out)
    }

    /// `fmi2GetFMUstate` (panics unless OK).
    pub fn get_state(&self) -> sys::fmi2FMUstate {
        let mut s: sys::fmi2FMUstate = null_mut();
        // SAFETY: a live instance; the state is freed by the caller.
        let st = unsafe { (self.fmu.fmi2GetFMUstate)(self.c, &mut s) };
        assert_eq!(st, OK, "fmi2GetFMUstate: {}", self.log());
        s
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: sys::fmi2FMUstate) -> sys::fmi2Status {
        // SAFETY: a live instance and a state of this library.
        unsafe { (self.fmu.fmi2SetFMUstate)(self.c, s) }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, mut s: sys::fmi2FMUstate) {
        // SAFETY: a state of this instance, freed once.
        assert_eq!(unsafe { (self.fmu.fmi2FreeFMUstate)(self.c, &mut s) }, OK);
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate` (panics unless OK).
    pub fn serialize(&self, s: sys::fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live instance and a state of it; a buffer of the size it asked for.
        unsafe {
            assert_eq!((self.fmu.fmi2SerializedFMUstateSize)(self.c, s, &mut n), OK);
            let mut bytes = vec![0u8; n];
            let st =
                (self.fmu.fmi2SerializeFMUstate)(self.c, s, bytes.as_mut_ptr() as *mut c_char, n);
            assert_eq!(st, OK, "fmi2SerializeFMUstate: {}", self.log());
            bytes
        }
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize(&self, bytes: &[u8]) -> (sys::fmi2Status, sys::fmi2FMUstate) {
        let mut s: sys::fmi2FMUstate = null_mut();
        // SAFETY: a live instance, `bytes.len()` readable bytes.
        let st = unsafe {
            (self.fmu.fmi2DeSerializeFMUstate)(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            )
        };
        (st, s)
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2Reset)(self.c) }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> sys::fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.fmi2Terminate)(self.c) }
    }
}

impl Drop for Me<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.fmu.fmi2FreeInstance)(self.c) };
    }
}

/// The description's facts the checks use, by role.
pub struct Roles<'a> {
    /// The continuous states, in the order of `<Derivatives>`, with their 1-based indices.
    pub states: Vec<(usize, &'a Variable)>,
    /// The derivatives, in the same order, with their indices.
    pub derivatives: Vec<(usize, &'a Variable)>,
    /// The continuous Real inputs, with their indices.
    pub inputs: Vec<(usize, &'a Variable)>,
    /// The continuous Real outputs, with their indices.
    pub outputs: Vec<(usize, &'a Variable)>,
    /// The knowns of initialization: inputs and parameters with `initial = exact`.
    pub init_knowns: Vec<(usize, &'a Variable)>,
    /// The initial unknowns that are Real, with their indices.
    pub init_unknowns: Vec<(usize, &'a Variable)>,
}

fn index_of(md: &ModelDescription, v: &Variable) -> usize {
    md.variables.iter().position(|w| w.name == v.name).unwrap() + 1
}

/// Sorts the description's variables into the roles of `<ModelStructure>`.
pub fn roles(md: &ModelDescription) -> Roles<'_> {
    let with_index = |v: &'_ Variable| (index_of(md, v), md.variable(&v.name).unwrap());
    let states = md.states();
    let outputs = md
        .variables
        .iter()
        .filter(|v| {
            v.causality == Causality::Output
                && v.ty == VarType::Real
                && v.variability == Variability::Continuous
        })
        .map(with_index)
        .collect();
    let inputs = md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.ty == VarType::Real)
        .map(with_index)
        .collect();
    let init_knowns = md
        .variables
        .iter()
        .filter(|v| {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.initial != Some(Initial::Calculated))
        })
        .map(with_index)
        .collect();
    let init_unknowns = md
        .initial_unknowns
        .iter()
        .filter_map(|u| md.variable_at(u.index).map(|v| (u.index, v)))
        .filter(|(_, v)| v.ty == VarType::Real)
        .collect();
    Roles {
        states: states.iter().map(|(s, _)| with_index(s)).collect(),
        derivatives: states.iter().map(|(_, d)| with_index(d)).collect(),
        inputs,
        outputs,
        init_knowns,
        init_unknowns,
    }
}

/// An instance initialized at `p` and taken to continuousTimeMode at t = 0.
pub fn in_continuous_time<'a>(s: &Subject<'a>, p: &Point) -> Me<'a> {
    let me = Me::new(s);
    for (name, value) in &p.starts {
        me.start(s.md, name, *value);
    }
    me.enter();
    assert_eq!(
        me.exit(),
        OK,
        "{}: fmi2ExitInitializationMode: {}",
        p.label,
        me.log()
    );
    me.iterate();
    assert_eq!(me.enter_ct(), OK, "{}: {}", p.label, me.log());
    me
}

/// The declared dependencies of a list of unknowns: index -> set of known indices (`None`:
/// the attribute is absent, i.e. every known).
fn declared(list: &[fmi2_build::Unknown]) -> BTreeMap<usize, Option<BTreeSet<usize>>> {
    list.iter()
        .map(|u| {
            (
                u.index,
                u.dependencies.as_ref().map(|d| d.iter().copied().collect()),
            )
        })
        .collect()
}

/// The values that a perturbation can move: derivatives then Real outputs.
fn observe(me: &Me<'_>, out_vrs: &[u32]) -> Vec<f64> {
    let mut v = me.dx();
    v.extend(me.reals(out_vrs));
    v
}

/// How far a value must move, in units in the last place of the larger of the two values,
/// for a perturbation to count as a dependency: the perturbations move a value that depends
/// on the known by about 1e-6 of its size times the sensitivity (millions of ulps), while
/// the same value computed along another path of floating-point operations (an iterative
/// solution, a sum regrouped by the compiler) differs by a few ulps. A move from or to
/// exactly zero always counts.
pub const ROUND_OFF_ULPS: f64 = 64.0;

/// Whether `moved` differs from `base` by more than round-off ([`ROUND_OFF_ULPS`]).
pub fn moves(base: f64, moved: f64) -> bool {
    let size = base.abs().max(moved.abs());
    (moved - base).abs() > ROUND_OFF_ULPS * f64::EPSILON * size
}

/// Adds to `seen` the unknowns (row indices) whose value differs between `base` and `moved`
/// by more than round-off ([`moves`]).
fn record_moves(
    base: &[f64],
    moved: &[f64],
    rows: &[usize],
    known: usize,
    seen: &mut BTreeMap<usize, BTreeSet<usize>>,
) {
    for ((b, m), &row) in base.iter().zip(moved).zip(rows) {
        if moves(*b, *m) {
            seen.entry(row).or_default().insert(known);
        }
    }
}

/// A perturbation of `x` that stays inside `[min, max]`: about 1e-6 of its size, away from
/// the nearer bound.
fn nudge(x: f64, nominal: f64, min: Option<f64>, max: Option<f64>) -> f64 {
    let h = 1e-6 * x.abs().max(nominal);
    if max.is_some_and(|m| x + h > m)
        || (min.is_some_and(|m| x - h < m) && x + h <= max.unwrap_or(f64::INFINITY))
    {
        if max.is_some_and(|m| x + h > m) {
            x - h
        } else {
            x + h
        }
    } else {
        x + h
    }
}

/// The continuous-time sparsity at every point: (unknown index -> known indices), for the
/// derivatives and the Real outputs together.
pub fn detected_continuous_time(s: &Subject<'_>) -> BTreeMap<usize, BTreeSet<usize>> {
    let r = roles(s.md);
    let out_vrs: Vec<u32> = r.outputs.iter().map(|(_, v)| v.vr).collect();
    let rows: Vec<usize> = r
        .derivatives
        .iter()
        .chain(&r.outputs)
        .map(|(i, _)| *i)
        .collect();
    let mut seen = BTreeMap::new();
    for p in &s.points {
        let me = in_continuous_time(s, p);
        let x0 = me.x();
        let nominal = me.nominals();
        let base = observe(&me, &out_vrs);
        for (j, (idx, _)) in r.states.iter().enumerate() {
            for sign in [1.0, -1.0] {
                let mut x = x0.clone();
                x[j] += sign * 1e-6 * x0[j].abs().max(nominal[j]);
                assert_eq!(me.set_x(&x), OK, "{}: {}", p.label, me.log());
                record_moves(&base, &observe(&me, &out_vrs), &rows, *idx, &mut seen);
            }
        }
        assert_eq!(me.set_x(&x0), OK);
        assert_eq!(
            observe(&me, &out_vrs),
            base,
            "{}: the states restored",
            p.label
        );
        for (idx, u) in &r.inputs {
            let u0 = me.reals(&[u.vr])[0];
            let moved = nudge(u0, u.nominal.unwrap_or(1.0), u.min, u.max);
            assert_eq!(
                me.set_real(u.vr, moved),
                OK,
                "{}: {} = {moved}: {}",
                p.label,
                u.name,
                me.log()
            );
            record_moves(&base, &observe(&me, &out_vrs), &rows, *idx, &mut seen);
            assert_eq!(me.set_real(u.vr, u0), OK);
        }
    }
    seen
}

/// The initialization sparsity over every point: (initial unknown index -> known indices).
pub fn detected_initialization(s: &Subject<'_>) -> BTreeMap<usize, BTreeSet<usize>> {
    let r = roles(s.md);
    let vrs: Vec<u32> = r.init_unknowns.iter().map(|(_, v)| v.vr).collect();
    let rows: Vec<usize> = r.init_unknowns.iter().map(|(i, _)| *i).collect();
    // Initial unknowns after fmi2ExitInitializationMode, with the point's starts and one
    // known moved (or none).
    let initial = |p: &Point, moved: Option<(&Variable, Start)>| -> Option<Vec<f64>> {
        let me = Me::new(s);
        for (name, value) in &p.starts {
            me.start(s.md, name, *value);
        }
        if let Some((v, value)) = moved {
            me.start(s.md, &v.name, value);
        }
        me.enter();
        if me.exit() != OK {
            return None;
        }
        Some(me.reals(&vrs))
    };
    let mut seen = BTreeMap::new();
    for p in &s.points {
        let base = initial(p, None).unwrap_or_else(|| panic!("{} initializes", p.label));
        for (idx, v) in &r.init_knowns {
            let current = p.starts.iter().find(|(n, _)| *n == v.name).map(|(_, s)| *s);
            let moved = match (v.ty, current) {
                (VarType::Real, c) => {
                    let x = match c {
                        Some(Start::Real(x)) => x,
                        _ => match &v.start {
                            Some(fmi2_build::Value::Real(x)) => *x,
                            _ => continue,
                        },
                    };
                    Start::Real(nudge(
                        x,
                        v.nominal.unwrap_or(1.0).min(x.abs().max(1e-300)),
                        v.min,
                        v.max,
                    ))
                }
                (VarType::Boolean, c) => {
                    let b = match c {
                        Some(Start::Boolean(b)) => b,
                        _ => matches!(v.start, Some(fmi2_build::Value::Boolean(true))),
                    };
                    Start::Boolean(!b)
                }
                (VarType::Integer | VarType::Enumeration, c) => {
                    let i = match c {
                        Some(Start::Integer(i)) => i,
                        _ => match v.start {
                            Some(fmi2_build::Value::Integer(i)) => i,
                            _ => continue,
                        },
                    };
                    let up = i + 1;
                    Start::Integer(if v.max.is_some_and(|m| f64::from(up) > m) {
                        i - 1
                    } else {
                        up
                    })
                }
                _ => continue,
            };
            // A discrete switch may make the point meaningless (e.g. no solution); it then
            // shows no dependency here, and another point covers that mode.
            if let Some(after) = initial(p, Some((v, moved))) {
                record_moves(&base, &after, &rows, *idx, &mut seen);
            }
        }
    }
    seen
}

fn names(md: &ModelDescription, set: &BTreeSet<usize>) -> Vec<String> {
    set.iter()
        .map(|&i| {
            md.variable_at(i)
                .map_or(format!("#{i}"), |v| v.name.clone())
        })
        .collect()
}

/// Compares detected and declared dependencies; returns the problems found.
fn compare(
    md: &ModelDescription,
    list: &str,
    declared: &BTreeMap<usize, Option<BTreeSet<usize>>>,
    detected: &BTreeMap<usize, BTreeSet<usize>>,
) -> Vec<String> {
    let mut problems = Vec::new();
    let empty = BTreeSet::new();
    for (&row, decl) in declared {
        let name = &md.variable_at(row).unwrap().name;
        let got = detected.get(&row).unwrap_or(&empty);
        let Some(decl) = decl else {
            problems.push(format!(
                "{list}: {name} declares no dependency list (detected {:?})",
                names(md, got)
            ));
            continue;
        };
        let missing: BTreeSet<usize> = got.difference(decl).copied().collect();
        let unseen: BTreeSet<usize> = decl.difference(got).copied().collect();
        if !missing.is_empty() {
            problems.push(format!(
                "{list}: {name} depends on {:?}, not declared",
                names(md, &missing)
            ));
        }
        if !unseen.is_empty() {
            problems.push(format!(
                "{list}: {name} declares {:?}, which no operating point shows",
                names(md, &unseen)
            ));
        }
    }
    problems
}

/// See the module documentation. Prints the detected lists as `<ModelStructure>` would write
/// them, so that a changed model shows the lines to write.
pub fn declared_structure_covers_the_detected_sparsity(s: &Subject<'_>) {
    let md = s.md;
    let ct = detected_continuous_time(s);
    let init = detected_initialization(s);
    let print = |title: &str, m: &BTreeMap<usize, BTreeSet<usize>>| {
        println!("{title}:");
        for (row, deps) in m {
            let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
            println!(
                "  {row} {}: \"{}\"",
                md.variable_at(*row).unwrap().name,
                list.join(" ")
            );
        }
    };
    print("detected continuous-time dependencies", &ct);
    print("detected initial dependencies", &init);
    let mut problems = compare(md, "<Derivatives>", &declared(&md.derivatives), &ct);
    // Only Real continuous outputs can be perturbed; a discrete output (a mode number)
    // changes at events only and declares no dependency.
    let real_outputs: BTreeSet<usize> = roles(md).outputs.iter().map(|(i, _)| *i).collect();
    let outputs: BTreeMap<_, _> = declared(&md.outputs)
        .into_iter()
        .filter(|(i, _)| real_outputs.contains(i))
        .collect();
    problems.extend(compare(md, "<Outputs>", &outputs, &ct));
    let real_init: BTreeSet<usize> = roles(md).init_unknowns.iter().map(|(i, _)| *i).collect();
    let initial: BTreeMap<_, _> = declared(&md.initial_unknowns)
        .into_iter()
        .filter(|(i, _)| real_init.contains(i))
        .collect();
    problems.extend(compare(md, "<InitialUnknowns>", &initial, &init));
    for u in md
        .outputs
        .iter()
        .filter(|u| !real_outputs.contains(&u.index))
    {
        assert_eq!(
            u.dependencies.as_deref(),
            Some(&[][..]),
            "discrete output {} lists dependencies",
            u.index
        );
    }
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// See the module documentation. The central differences step each state by 1e-6 of its
/// size (or nominal) and each input by 1e-6 of its size; an entry agrees when it is within
/// `1e-4` of its own size plus `1e-6` of the largest entry of its row scaled to the known's
/// nominal (the rounding of the difference quotient of that row).
pub fn directional_derivatives_match_central_differences(s: &Subject<'_>) {
    let r = roles(s.md);
    let unknowns: Vec<u32> = r
        .derivatives
        .iter()
        .chain(&r.outputs)
        .map(|(_, v)| v.vr)
        .collect();
    let row_names: Vec<&str> = r
        .derivatives
        .iter()
        .chain(&r.outputs)
        .map(|(_, v)| v.name.as_str())
        .collect();
    let out_vrs: Vec<u32> = r.outputs.iter().map(|(_, v)| v.vr).collect();
    let mut compared = 0usize;
    for p in &s.points {
        let me = in_continuous_time(s, p);
        let x0 = me.x();
        let nominal = me.nominals();
        // Columns: (known name, vr, nominal, directional derivative, central difference).
        let mut columns = Vec::new();
        for (j, (_, sv)) in r.states.iter().enumerate() {
            let (st, dd) = me.directional(&unknowns, sv.vr, 1.0);
            assert_eq!(st, OK, "{}: d/d{}: {}", p.label, sv.name, me.log());
            let h = 1e-6 * x0[j].abs().max(nominal[j]);
            let at = |d: f64| {
                let mut x = x0.clone();
                x[j] += d;
                assert_eq!(me.set_x(&x), OK, "{}: {}", p.label, me.log());
                observe(&me, &out_vrs)
            };
            let (hi, lo) = (at(h), at(-h));
            assert_eq!(me.set_x(&x0), OK);
            let cd: Vec<f64> = hi
                .iter()
                .zip(&lo)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            columns.push((sv.name.clone(), nominal[j], dd, cd));
        }
        for (_, u) in &r.inputs {
            let (st, dd) = me.directional(&unknowns, u.vr, 1.0);
            assert_eq!(st, OK, "{}: d/d{}: {}", p.label, u.name, me.log());
            let u0 = me.reals(&[u.vr])[0];
            let size = u0.abs().max(u.nominal.unwrap_or(1.0));
            let h = 1e-6 * size;
            let (up, down) = if u.max.is_some_and(|m| u0 + h > m) {
                (u0, u0 - 2.0 * h)
            } else if u.min.is_some_and(|m| u0 - h < m) {
                (u0 + 2.0 * h, u0)
            } else {
                (u0 + h, u0 - h)
            };
            let at = |x: f64| {
                assert_eq!(me.set_real(u.vr, x), OK, "{}: {}", p.label, me.log());
                observe(&me, &out_vrs)
            };
            let (hi, lo) = (at(up), at(down));
            assert_eq!(me.set_real(u.vr, u0), OK);
            let cd: Vec<f64> = hi
                .iter()
                .zip(&lo)
                .map(|(a, b)| (a - b) / (up - down))
                .collect();
            columns.push((u.name.clone(), size, dd, cd));
        }
        for i in 0..unknowns.len() {
            let row_scale = columns
                .iter()
                .map(|(_, n, _, cd)| (cd[i] * n).abs())
                .fold(0.0, f64::max);
            for (name, n, dd, cd) in &columns {
                let tol = 1e-4 * cd[i].abs() + 1e-6 * row_scale / n;
                assert!(
                    (dd[i] - cd[i]).abs() <= tol,
                    "{}: d {} / d {name}: directional {} vs central difference {} (tolerance {tol:e})",
                    p.label,
                    row_names[i],
                    dd[i],
                    cd[i]
                );
                compared += 1;
            }
        }
    }
    println!("{compared} entries agree");
    assert!(compared > 0);
}

/// The states, derivatives, event indicators and Real outputs of an instance, bit for bit.
fn snapshot(me: &Me<'_>, out_vrs: &[u32]) -> Vec<u64> {
    let mut v = me.x();
    v.extend(me.dx());
    v.extend(me.z());
    v.extend(me.reals(out_vrs));
    v.into_iter().map(f64::to_bits).collect()
}

/// A short continuous-time run from the current point: a few explicit Euler steps of
/// `h_s`, each with `fmi2SetTime`, `fmi2SetContinuousStates` and
/// `fmi2CompletedIntegratorStep`, and the snapshot at its end.
fn continue_run(me: &Me<'_>, t0: f64, h_s: f64, out_vrs: &[u32]) -> Vec<u64> {
    let mut t = t0;
    for _ in 0..5 {
        let x: Vec<f64> = me
            .x()
            .iter()
            .zip(me.dx())
            .map(|(x, d)| x + h_s * d)
            .collect();
        t += h_s;
        assert_eq!(me.set_time(t), OK, "{}", me.log());
        assert_eq!(me.set_x(&x), OK, "{}", me.log());
        assert_eq!(me.completed(), OK, "{}", me.log());
    }
    snapshot(me, out_vrs)
}

/// The reference run every recovery is checked against: the first point, initialized and
/// integrated a few steps.
fn reference_run(s: &Subject<'_>) -> Vec<u64> {
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    let me = in_continuous_time(s, &s.points[0]);
    continue_run(&me, 0.0, 1e-7, &out_vrs)
}

/// After `fmi2Reset`, the instance runs the reference run again, bit for bit.
fn assert_reset_reproduces(s: &Subject<'_>, me: &Me<'_>, reference: &[u64], what: &str) {
    assert_eq!(me.reset(), OK, "{what}: fmi2Reset: {}", me.log());
    let p = &s.points[0];
    for (name, value) in &p.starts {
        me.start(s.md, name, *value);
    }
    me.enter();
    assert_eq!(me.exit(), OK, "{what}: after fmi2Reset: {}", me.log());
    me.iterate();
    assert_eq!(me.enter_ct(), OK);
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    assert_eq!(
        continue_run(me, 0.0, 1e-7, &out_vrs),
        reference,
        "{what}: the run after fmi2Reset differs"
    );
}

/// See the module documentation.
pub fn serialized_states_round_trip_in_continuous_time_mode(s: &Subject<'_>) {
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    for p in &s.points {
        let a = in_continuous_time(s, p);
        // Mid continuous-time mode: some steps integrated, time and states moved.
        let _ = continue_run(&a, 0.0, 1e-7, &out_vrs);
        let state = a.get_state();
        let bytes = a.serialize(state);
        a.free_state(state);
        let before = snapshot(&a, &out_vrs);
        let then = continue_run(&a, 5e-7, 1e-7, &out_vrs);

        let b = Me::new(s);
        let (st, restored) = b.deserialize(&bytes);
        assert_eq!(st, OK, "{}: fmi2DeSerializeFMUstate: {}", p.label, b.log());
        assert_eq!(
            b.set_state(restored),
            OK,
            "{}: fmi2SetFMUstate: {}",
            p.label,
            b.log()
        );
        b.free_state(restored);
        assert_eq!(
            snapshot(&b, &out_vrs),
            before,
            "{}: the restored instance differs",
            p.label
        );
        // Still in continuousTimeMode: the same steps give the same values.
        assert_eq!(
            continue_run(&b, 5e-7, 1e-7, &out_vrs),
            then,
            "{}: the continuation differs",
            p.label
        );
        // The bytes serialize back to themselves.
        let again = b.get_state();
        // Serializing the restored instance's state gives the bytes of the first one's
        // continuation, not the original: compare with a fresh restore instead.
        b.free_state(again);
        let (st, copy) = b.deserialize(&bytes);
        assert_eq!(st, OK);
        assert_eq!(
            b.serialize(copy),
            bytes,
            "{}: the bytes do not serialize back to themselves",
            p.label
        );
        b.free_state(copy);
        // A truncated or altered payload is refused, and the instance is still usable.
        let (st, _) = b.deserialize(&bytes[..bytes.len() / 2]);
        assert_eq!(st, ERROR, "{}: half a payload is accepted", p.label);
        assert!(b.log().contains("fmi2DeSerializeFMUstate"));
    }
}

/// One bad call: what it is, the call (on an instance in continuousTimeMode at the first
/// point, a few steps in), and the words its log message must contain.
type BadCall = (
    &'static str,
    Box<dyn Fn(&Me<'_>) -> sys::fmi2Status>,
    Vec<String>,
);

/// The bad calls every FMU must refuse.
fn bad_calls(s: &Subject<'_>) -> Vec<BadCall> {
    let md = s.md;
    let r = roles(md);
    let nx = r.states.len();
    let input = r.inputs[0].1.vr;
    let fixed = md
        .variables
        .iter()
        .find(|v| {
            v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
                && v.ty == VarType::Real
        })
        .expect("a fixed Real parameter")
        .vr;
    let discrete = md.variables.iter().find(|v| {
        v.causality == Causality::Parameter && matches!(v.ty, VarType::Boolean | VarType::Integer)
    });
    let w = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut calls: Vec<BadCall> = vec![
        (
            "fmi2GetContinuousStates with nx + 1",
            Box::new(move |me| {
                let mut x = vec![0.0; nx + 1];
                // SAFETY: a live instance, nx + 1 writable values.
                unsafe { (me.fmu.fmi2GetContinuousStates)(me.c, x.as_mut_ptr(), nx + 1) }
            }),
            w(&["fmi2GetContinuousStates", &(nx + 1).to_string()]),
        ),
        (
            "fmi2SetContinuousStates with nx - 1",
            Box::new(move |me| {
                let x = me.x();
                // SAFETY: a live instance, nx - 1 readable values.
                unsafe { (me.fmu.fmi2SetContinuousStates)(me.c, x.as_ptr(), nx - 1) }
            }),
            w(&["fmi2SetContinuousStates", &(nx - 1).to_string()]),
        ),
        (
            "fmi2GetEventIndicators with ni + 1",
            Box::new(move |me| {
                let n = me.nz + 1;
                let mut z = vec![0.0; n];
                // SAFETY: a live instance, n writable values.
                unsafe { (me.fmu.fmi2GetEventIndicators)(me.c, z.as_mut_ptr(), n) }
            }),
            w(&["fmi2GetEventIndicators"]),
        ),
        (
            "fmi2GetDerivatives into NULL",
            Box::new(move |me| {
                // SAFETY: the FMU must check the NULL pointer before writing.
                unsafe { (me.fmu.fmi2GetDerivatives)(me.c, null_mut(), nx) }
            }),
            w(&["fmi2GetDerivatives", "NULL"]),
        ),
        (
            "fmi2SetContinuousStates from NULL",
            Box::new(move |me| {
                // SAFETY: the FMU must check the NULL pointer before reading.
                unsafe { (me.fmu.fmi2SetContinuousStates)(me.c, null(), nx) }
            }),
            w(&["fmi2SetContinuousStates", "NULL"]),
        ),
        (
            "fmi2GetNominalsOfContinuousStates into NULL",
            Box::new(move |me| {
                // SAFETY: as above.
                unsafe { (me.fmu.fmi2GetNominalsOfContinuousStates)(me.c, null_mut(), nx) }
            }),
            w(&["fmi2GetNominalsOfContinuousStates", "NULL"]),
        ),
        (
            "a NaN state",
            Box::new(|me| {
                let mut x = me.x();
                x[0] = f64::NAN;
                me.set_x(&x)
            }),
            w(&["fmi2SetContinuousStates", "NaN"]),
        ),
        (
            "a NaN time",
            Box::new(|me| me.set_time(f64::NAN)),
            w(&["fmi2SetTime", "NaN"]),
        ),
        (
            "time going back",
            Box::new(|me| me.set_time(-1.0)),
            w(&["fmi2SetTime", "-1"]),
        ),
        (
            "fmi2SetContinuousStates in eventMode",
            Box::new(|me| {
                let x = me.x();
                assert_eq!(me.enter_event(), OK);
                me.set_x(&x)
            }),
            w(&["fmi2SetContinuousStates", "eventMode"]),
        ),
        (
            "an input set in terminated",
            Box::new(move |me| {
                assert_eq!(me.terminate(), OK);
                let u = me.reals(&[input])[0];
                me.set_real(input, u)
            }),
            w(&["fmi2SetReal", "terminated"]),
        ),
        (
            "a fixed parameter set in continuousTimeMode",
            Box::new(move |me| {
                let p = me.reals(&[fixed])[0];
                me.set_real(fixed, p)
            }),
            w(&["fmi2SetReal"]),
        ),
        (
            "fmi2EnterContinuousTimeMode in continuousTimeMode",
            Box::new(|me| me.enter_ct()),
            w(&["fmi2EnterContinuousTimeMode", "continuousTimeMode"]),
        ),
        (
            "fmi2NewDiscreteStates in continuousTimeMode",
            Box::new(|me| me.new_discrete_states().0),
            w(&["fmi2NewDiscreteStates", "continuousTimeMode"]),
        ),
        (
            "fmi2DoStep (Co-Simulation) on a Model Exchange instance",
            // SAFETY: a live instance.
            Box::new(|me| unsafe { (me.fmu.fmi2DoStep)(me.c, 0.0, 1e-3, 1) }),
            w(&["fmi2DoStep", "Co-Simulation"]),
        ),
    ];
    if let Some(v) = discrete {
        let (vr, ty) = (v.vr, v.ty);
        calls.push((
            "a discrete parameter set in continuousTimeMode",
            Box::new(move |me| {
                // SAFETY: a live instance, one value.
                unsafe {
                    if ty == VarType::Boolean {
                        let mut b = 0;
                        assert_eq!((me.fmu.fmi2GetBoolean)(me.c, &vr, 1, &mut b), OK);
                        (me.fmu.fmi2SetBoolean)(me.c, &vr, 1, &b)
                    } else {
                        let mut i = 0;
                        assert_eq!((me.fmu.fmi2GetInteger)(me.c, &vr, 1, &mut i), OK);
                        (me.fmu.fmi2SetInteger)(me.c, &vr, 1, &i)
                    }
                }
            }),
            w(&["continuousTimeMode"]),
        ));
    }
    calls
}

/// See the module documentation.
pub fn bad_calls_are_refused_and_the_instance_recovers(s: &Subject<'_>) {
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    let reference = reference_run(s);
    // The continuation from the point where each bad call is made, on a fresh instance.
    let fresh = in_continuous_time(s, &s.points[0]);
    let _ = continue_run(&fresh, 0.0, 1e-7, &out_vrs);
    let continuation = continue_run(&fresh, 5e-7, 1e-7, &out_vrs);
    for (what, call, words) in bad_calls(s) {
        let me = in_continuous_time(s, &s.points[0]);
        let _ = continue_run(&me, 0.0, 1e-7, &out_vrs);
        let saved = me.get_state();
        me.log();
        assert_eq!(call(&me), ERROR, "{what} is not refused");
        let log = me.log();
        assert!(
            words.iter().all(|w| log.contains(w.as_str())),
            "{what}: the message {log:?} does not name {words:?}"
        );
        // Refused calls put the instance into error; restoring the state saved before makes
        // it continue exactly as a fresh one, and so does fmi2Reset.
        assert_eq!(
            me.set_state(saved),
            OK,
            "{what}: fmi2SetFMUstate: {}",
            me.log()
        );
        assert_eq!(
            continue_run(&me, 5e-7, 1e-7, &out_vrs),
            continuation,
            "{what}: the run after restoring differs"
        );
        me.free_state(saved);
        assert_eq!(call(&me), ERROR, "{what} is not refused the second time");
        assert_reset_reproduces(s, &me, &reference, what);
    }
}

/// xorshift64*: a small seeded generator, enough to pick calls.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n
    }
}

/// In initializationMode, `fmi2GetContinuousStates`, `fmi2GetDerivatives`,
/// `fmi2GetEventIndicators` and `fmi2GetReal` of the outputs give the values that
/// `fmi2ExitInitializationMode` then fixes, bit for bit, at every point.
pub fn initialization_mode_gives_the_initial_values(s: &Subject<'_>) {
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    for p in &s.points {
        let me = Me::new(s);
        for (name, value) in &p.starts {
            me.start(s.md, name, *value);
        }
        me.enter();
        let during = snapshot(&me, &out_vrs);
        assert_eq!(me.exit(), OK, "{}: {}", p.label, me.log());
        assert_eq!(
            snapshot(&me, &out_vrs),
            during,
            "{}: the values changed at fmi2ExitInitializationMode",
            p.label
        );
    }
}

/// Seeded corruptions of a state serialized in continuousTimeMode (`edits` of them: bits
/// flipped at random places, mostly with the checksum fixed, or the bytes cut short): each is refused with `fmi2Error` and a
/// message naming `fmi2DeSerializeFMUstate`, leaving the instance exactly as it was, or
/// accepted, and then restoring it either succeeds with finite states, derivatives and event
/// indicators (each array may instead be refused with a message naming the non-finite
/// value), or is refused. Afterwards the instance still reproduces the reference run
/// after `fmi2Reset`.
pub fn corrupted_state_bytes_are_refused_or_restored_sanely(s: &Subject<'_>, edits: u64) {
    let out_vrs: Vec<u32> = roles(s.md).outputs.iter().map(|(_, v)| v.vr).collect();
    let reference = reference_run(s);
    let a = in_continuous_time(s, &s.points[0]);
    let _ = continue_run(&a, 0.0, 1e-7, &out_vrs);
    let state = a.get_state();
    let genuine = a.serialize(state);
    a.free_state(state);
    let b = in_continuous_time(s, &s.points[0]);
    let before = snapshot(&b, &out_vrs);
    let (mut refused, mut restored, mut refused_later) = (0, 0, 0);
    for seed in 0..edits {
        let mut rng = Rng(0xA076_1D64_78BD_642F ^ (seed + 1).wrapping_mul(0xE703_7ED1_A0B4_28DB));
        let mut bytes = genuine.clone();
        if rng.below(5) == 0 {
            bytes.truncate(rng.below(bytes.len()));
        } else {
            for _ in 0..1 + rng.below(4) {
                let i = rng.below(bytes.len());
                bytes[i] ^= 1 << rng.below(8);
            }
            // Mostly with the checksum (the last four bytes, CRC-32 of the rest) made to
            // match, so that the edits reach the model's payload and its checks.
            if rng.below(4) != 0 {
                let n = bytes.len() - 4;
                let crc = fmi2_cs::state_bytes::crc32(&bytes[..n]);
                bytes[n..].copy_from_slice(&crc.to_le_bytes());
            }
        }
        b.log();
        let (st, copy) = b.deserialize(&bytes);
        if st != OK {
            assert_eq!(st, ERROR, "seed {seed}: status {st}");
            assert!(
                b.log().contains("fmi2DeSerializeFMUstate"),
                "seed {seed}: no message"
            );
            // The refusal put the instance into error: back to where it was.
            assert_eq!(b.reset(), OK);
            let me = &b;
            for (name, value) in &s.points[0].starts {
                me.start(s.md, name, *value);
            }
            me.enter();
            assert_eq!(me.exit(), OK);
            me.iterate();
            assert_eq!(me.enter_ct(), OK);
            assert_eq!(
                snapshot(&b, &out_vrs),
                before,
                "seed {seed}: the instance changed"
            );
            refused += 1;
            continue;
        }
        if b.set_state(copy) == OK {
            // Each array is finite, or refused with a message (a payload can hold values
            // within their ranges whose equations still give NaN: the layer's check of the
            // returned values keeps them from the importer).
            for which in 0..3 {
                let n = if which == 2 { b.nz } else { b.nx };
                let mut v = vec![f64::NAN; n];
                // SAFETY: a live instance, n writable values.
                let st = unsafe {
                    match which {
                        0 => (b.fmu.fmi2GetContinuousStates)(b.c, v.as_mut_ptr(), n),
                        1 => (b.fmu.fmi2GetDerivatives)(b.c, v.as_mut_ptr(), n),
                        _ => (b.fmu.fmi2GetEventIndicators)(b.c, v.as_mut_ptr(), n),
                    }
                };
                if st == OK {
                    assert!(v.iter().all(|x| x.is_finite()), "seed {seed}: {v:?}");
                } else {
                    assert_eq!(st, ERROR, "seed {seed}");
                    assert!(
                        b.log().contains("not a finite number"),
                        "seed {seed}: no reason logged"
                    );
                    refused_later += 1;
                    break;
                }
            }
            restored += 1;
        }
        b.free_state(copy);
        assert_reset_reproduces(s, &b, &reference, &format!("seed {seed}"));
    }
    println!(
        "{edits} corrupted states: {refused} refused, {restored} restored \
         ({refused_later} of them refused when evaluated)"
    );
    assert!(refused > 0);
}
