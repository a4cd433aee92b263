//! API-call programs over the safe Rust mirror of the FMI 2.0 functions,
//! `fmi2_cs::Instance<M>` of any FMU model `M` of the workspace: a byte string is decoded into a sequence of calls (which
//! function, which variables, which values, which times) and run against one instance, and
//! every property below is checked after every call.
//!
//! Shared, by `#[path]`, between `tests/fmu_sequences.rs` (byte strings from a seeded PRNG and
//! the committed regression cases in `tests/cases/api_sequence/`) and the fuzz target
//! `fuzz/fuzz_targets/api_sequence.rs` (byte strings from libFuzzer). It depends on nothing but
//! `fmi2_cs` and the valve crate, so that both can include it.
//!
//! Properties; a violation panics with the property, the offending call and the calls before
//! it:
//!
//! 1. No call panics (the Rust API has no panic boundary, so a panic in the layer or the model
//!    surfaces as a test failure or a fuzzer crash) and no call returns `fmi2Fatal`.
//! 2. A call in a state in which the FMI 2.0 state machine (section 4.2.4; table `allowed`
//!    below, written from the standard, not from the layer) does not allow it returns
//!    `fmi2Error` with a log saying "not allowed in state <state>".
//! 3. A call with arguments the layer must refuse (unknown or mistyped value reference,
//!    variable not settable or readable in this state, NaN/inf, outside `[min, max]`, bad
//!    communication point or step size, unknown log category, ...) returns `fmi2Error`, and a
//!    refused setter or step leaves the model's state bytes exactly as they were.
//! 4. The state machine state after every call is the one the standard prescribes for the call
//!    and its status (`fmi2Error` -> error, `fmi2Discard` from a step -> stepFailed, ...).
//! 5. Every status other than `fmi2OK` is explained by a log message of that status starting
//!    with the C name of the function, and no message is more severe than the status returned.
//! 6. No Real value returned with `fmi2OK` is NaN or infinite (`fmi2GetReal`, output
//!    derivatives, directional derivatives, `fmi2GetRealStatus`); after every successful
//!    `fmi2DoStep` all Real outputs can be read and are finite, and the time is exactly
//!    `t + h`; after a discarded step the time is `t` and `fmi2GetStatus` says `fmi2Discard`.
//! 7. Restoring an FMU state and repeating a step gives the same status and bit-identical
//!    outputs.
//! 8. Serialized FMU state bytes deserialize and serialize again to the same bytes; the same
//!    bytes with one bit flipped, truncated, extended or emptied are refused with `fmi2Error`.
//! 9. Every call returns within [`Limits::per_call`].

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use fmi2_cs::{
    Causality, Fmi2Model, FmuState, FmuType, Instance, LogRecord, MachineState, Status, VarInfo,
    VarType, Variability, sys,
};

/// Bounds of a run.
#[derive(Debug, Clone)]
pub struct Limits {
    /// Longest time one call may take (property 9).
    pub per_call: Duration,
    /// Most FMU states kept at once.
    pub max_states: usize,
}

impl Default for Limits {
    fn default() -> Self {
        // A step is at most 100 000 integrator steps (stiff-ode's max_steps), about 0.3 s in a
        // release build; 10 s leaves room for a debug build and a loaded machine while still
        // catching a hang.
        Limits {
            per_call: Duration::from_secs(10),
            max_states: 4,
        }
    }
}

impl Limits {
    /// The limits of the fuzz targets (`fuzz/fuzz_targets/api_sequence*.rs`): 2 s per call,
    /// so that a slow call is reported well before libFuzzer's own timeout of the whole
    /// program (10 s in scripts/reliability).
    pub fn fuzzing() -> Limits {
        Limits {
            per_call: Duration::from_secs(2),
            ..Limits::default()
        }
    }
}

/// What a run did (summed over runs by the callers).
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// Programs run.
    pub programs: u64,
    /// API calls made.
    pub calls: u64,
    /// Calls by returned status: OK, Warning, Discard, Error, Fatal.
    pub by_status: [u64; 5],
    /// Calls by the state they were made in (`MachineState::ALL` order).
    pub by_state: [u64; 9],
    /// Successful `fmi2DoStep` calls.
    pub steps_ok: u64,
    /// Discarded `fmi2DoStep` calls.
    pub steps_discarded: u64,
    /// Replays of a step from a restored state (property 7).
    pub replays: u64,
    /// State byte round trips (property 8).
    pub round_trips: u64,
    /// Longest call.
    pub max_call: Duration,
}

impl Summary {
    /// Adds `other` to `self`.
    pub fn add(&mut self, other: &Summary) {
        self.programs += other.programs;
        self.calls += other.calls;
        for i in 0..5 {
            self.by_status[i] += other.by_status[i];
        }
        for i in 0..9 {
            self.by_state[i] += other.by_state[i];
        }
        self.steps_ok += other.steps_ok;
        self.steps_discarded += other.steps_discarded;
        self.replays += other.replays;
        self.round_trips += other.round_trips;
        self.max_call = self.max_call.max(other.max_call);
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [ok, warn, discard, error, fatal] = self.by_status;
        write!(
            f,
            "{} programs, {} calls (OK {ok}, Warning {warn}, Discard {discard}, Error {error}, \
             Fatal {fatal}); calls by state:",
            self.programs, self.calls
        )?;
        for (s, n) in MachineState::ALL.iter().zip(self.by_state) {
            write!(f, " {} {n}", s.name())?;
        }
        write!(
            f,
            "; {} steps OK, {} discarded, {} replays, {} state-byte round trips; longest call \
             {:?}",
            self.steps_ok, self.steps_discarded, self.replays, self.round_trips, self.max_call
        )
    }
}

/// Runs the program `data` (see the module documentation); panics on a violated property.
pub fn run<M: Fmi2Model>(data: &[u8], limits: &Limits) -> Summary {
    run_as::<M>(FmuType::CoSimulation, data, limits)
}

/// [`run`] on an instance of type `ty`: in Model Exchange the steps are the importer's (set
/// time and states along the derivatives, completed integrator step, event iteration), and the
/// Co-Simulation functions must be refused.
pub fn run_as<M: Fmi2Model>(ty: FmuType, data: &[u8], limits: &Limits) -> Summary {
    let mut r = Runner::<M>::new(ty, data, limits.clone());
    while !r.src.done() {
        r.op();
    }
    r.summary.programs = 1;
    r.summary
}

/// What a fast run of random programs must reach, so that a generator that stopped getting
/// deep fails instead of passing vacuously.
#[derive(Debug, Clone, Copy)]
pub struct Depth {
    /// Successful steps.
    pub steps_ok: u64,
    /// Discarded steps (an FMU whose steps cannot be discarded: 0).
    pub steps_discarded: u64,
    /// Replays from restored states.
    pub replays: u64,
    /// State-byte round trips.
    pub round_trips: u64,
}

impl Depth {
    /// What 1000 programs reach on every FMU of the workspace (the valve, whose steps are
    /// longer, reaches more).
    pub const ANY: Depth = Depth {
        steps_ok: 5_000,
        steps_discarded: 20,
        replays: 1_000,
        round_trips: 1_000,
    };

    /// What 1000 Model Exchange programs reach on every FMU (steps: completed integrator
    /// steps; no step is discarded or replayed in Model Exchange).
    pub const MODEL_EXCHANGE: Depth = Depth {
        steps_ok: 5_000,
        steps_discarded: 0,
        replays: 0,
        round_trips: 1_000,
    };
}

/// Runs the programs `program(seed)` for `seeds` on `M` (panicking with the seed that
/// violates a property), prints the summary, and checks that every state but fatal was
/// visited and, for `programs >= fast`, that the run reached `depth`.
pub fn check_random_programs<M: Fmi2Model>(
    seeds: std::ops::Range<u64>,
    program: impl Fn(u64) -> Vec<u8>,
    fast: u64,
    depth: Depth,
) -> Summary {
    check_random_programs_as::<M>(FmuType::CoSimulation, seeds, program, fast, depth)
}

/// [`check_random_programs`] on instances of type `ty` (states reached: those of `ty`).
pub fn check_random_programs_as<M: Fmi2Model>(
    ty: FmuType,
    seeds: std::ops::Range<u64>,
    program: impl Fn(u64) -> Vec<u8>,
    fast: u64,
    depth: Depth,
) -> Summary {
    let limits = Limits::default();
    let started = Instant::now();
    let mut total = Summary::default();
    for seed in seeds.clone() {
        let data = program(seed);
        let result = std::panic::catch_unwind(|| run_as::<M>(ty, &data, &limits));
        match result {
            Ok(s) => total.add(&s),
            Err(_) => panic!(
                "the program of seed {seed} violates a property on {} (message above); \
                 FMU_SEQUENCES=1 FMU_SEQUENCES_SEED={seed} reproduces it",
                M::MODEL_IDENTIFIER
            ),
        }
    }
    println!(
        "{}: seeds {}..{}: {total} in {:?}",
        M::MODEL_IDENTIFIER,
        seeds.start,
        seeds.end,
        started.elapsed()
    );
    let [_, _, _, _, fatal] = total.by_status;
    assert_eq!(fatal, 0);
    for (i, (s, count)) in MachineState::ALL.iter().zip(&total.by_state).enumerate() {
        let of_type = match ty {
            FmuType::CoSimulation => i < 6,
            FmuType::ModelExchange => !matches!(
                s,
                MachineState::StepComplete | MachineState::StepFailed | MachineState::Fatal
            ),
        };
        assert!(
            !of_type || *count > 0,
            "state {} never visited: {total}",
            s.name()
        );
    }
    if seeds.end - seeds.start >= fast {
        assert!(total.steps_ok >= depth.steps_ok, "{total}");
        assert!(total.steps_discarded >= depth.steps_discarded, "{total}");
        assert!(total.replays >= depth.replays, "{total}");
        assert!(total.round_trips >= depth.round_trips, "{total}");
    }
    total
}

/// The programs a suite runs by default, in a release build in seconds.
pub const FAST_PROGRAMS: u64 = 1000;

/// The seeds of a suite's programs: `FMU_SEQUENCES` programs (default [`FAST_PROGRAMS`])
/// from the seed `FMU_SEQUENCES_SEED` (default 0).
pub fn seeds_from_env() -> std::ops::Range<u64> {
    let env = |name: &str| {
        std::env::var(name).ok().map(|v| {
            v.parse::<u64>()
                .unwrap_or_else(|_| panic!("{name}={v} is not a number"))
        })
    };
    let first = env("FMU_SEQUENCES_SEED").unwrap_or(0);
    first..first + env("FMU_SEQUENCES").unwrap_or(FAST_PROGRAMS)
}

/// The regression cases of a fuzz target, sorted: `tests/cases/<target>/*.bin` of the
/// repository (found from the including crate's directory up, so that the rig FMUs' tests find
/// them too), or every file of the directory `FMU_CASES_DIR` when it is set (e.g. a whole fuzz
/// corpus). Also returns the directory, for messages.
pub fn regression_cases(target: &str) -> (String, Vec<std::path::PathBuf>) {
    let custom = std::env::var("FMU_CASES_DIR").ok();
    let dir = custom.clone().unwrap_or_else(|| {
        let sub = format!("tests/cases/{target}");
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .ancestors()
            .map(|d| d.join(&sub))
            .find(|d| d.is_dir())
            .unwrap_or_else(|| panic!("no {sub} above {}", env!("CARGO_MANIFEST_DIR")))
            .display()
            .to_string()
    });
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file() && (custom.is_some() || p.extension().is_some_and(|e| e == "bin")))
        .collect();
    paths.sort();
    (dir, paths)
}

/// Replays the committed cases of the fuzz target `target` (`api_sequence`: Co-Simulation,
/// `api_sequence_me`: Model Exchange) on `M`, panicking with the case that violates a
/// property. `FMU_CASES_LIST=1` prints what each case did.
pub fn replay_cases<M: Fmi2Model>(target: &str) -> Summary {
    let ty = if target.ends_with("_me") {
        FmuType::ModelExchange
    } else {
        FmuType::CoSimulation
    };
    let (dir, paths) = regression_cases(target);
    assert!(!paths.is_empty(), "no cases in {dir}");
    let list = std::env::var_os("FMU_CASES_LIST").is_some();
    let mut total = Summary::default();
    for path in &paths {
        let data = std::fs::read(path).expect("read case");
        let result = std::panic::catch_unwind(|| run_as::<M>(ty, &data, &Limits::default()));
        match result {
            Ok(s) => {
                if list {
                    println!(
                        "{}\t{:?}\t{}\t{}\t{}\t{}",
                        path.display(),
                        s.by_state,
                        s.steps_ok,
                        s.steps_discarded,
                        s.replays,
                        s.round_trips
                    );
                }
                total.add(&s);
            }
            Err(_) => panic!(
                "{} violates a property on {} (message above)",
                path.display(),
                M::MODEL_IDENTIFIER
            ),
        }
    }
    println!(
        "{}: {} {target} cases: {total}",
        M::MODEL_IDENTIFIER,
        paths.len()
    );
    total
}

/// Declares the test `random_api_sequences_keep_every_property` for the model type `$model`
/// (by default to reach [`Depth::ANY`]):
/// 1000 seeded programs (`prng::program`; `FMU_SEQUENCES=<programs>` and
/// `FMU_SEQUENCES_SEED=<first seed>` for a long run); with `model_exchange`, the same in
/// Model Exchange; with `regression_cases`, the test `fuzz_regression_cases` replaying every
/// committed case of both interface types ([`replay_cases`]). The
/// including crate has the modules `api_ops` and `prng` (`tests/common/reliability/`).
#[allow(unused_macros)]
macro_rules! sequence_suite {
    ($model:ty) => {
        sequence_suite!($model, api_ops::Depth::ANY);
    };
    (regression_cases $model:ty) => {
        /// Every committed fuzzer case (`tests/cases/api_sequence/` in Co-Simulation,
        /// `tests/cases/api_sequence_me/` in Model Exchange) still keeps every property.
        #[test]
        fn fuzz_regression_cases() {
            api_ops::replay_cases::<$model>("api_sequence");
            api_ops::replay_cases::<$model>("api_sequence_me");
        }
    };
    (model_exchange $model:ty) => {
        #[test]
        fn random_model_exchange_sequences_keep_every_property() {
            api_ops::check_random_programs_as::<$model>(
                fmi2_cs::FmuType::ModelExchange,
                api_ops::seeds_from_env(),
                prng::program,
                api_ops::FAST_PROGRAMS,
                api_ops::Depth::MODEL_EXCHANGE,
            );
        }
    };
    ($model:ty, $depth:expr) => {
        #[test]
        fn random_api_sequences_keep_every_property() {
            api_ops::check_random_programs::<$model>(
                api_ops::seeds_from_env(),
                prng::program,
                api_ops::FAST_PROGRAMS,
                $depth,
            );
        }
    };
}

// -------------------------------------------------------------------------------------------
// Reading the program

/// The program bytes; reads past the end give zeros (and end the run after the current call).
struct Source<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Source<'a> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// In `[0, 1]`.
    fn frac(&mut self) -> f64 {
        f64::from(self.u16()) / 65535.0
    }

    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    fn bytes(&mut self, n: usize) -> &'a [u8] {
        let start = self.at.min(self.data.len());
        let end = (start + n).min(self.data.len());
        self.at += n;
        &self.data[start..end]
    }
}

// -------------------------------------------------------------------------------------------
// The oracle: what the FMI 2.0 standard says, written independently of the layer

/// The FMI functions of the Rust API.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetState,
    SetState,
    Serialize,
    Deserialize,
    Directional,
    SetInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominals,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
}

impl Func {
    fn c_name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInit => "fmi2EnterInitializationMode",
            Func::ExitInit => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetState => "fmi2GetFMUstate",
            Func::SetState => "fmi2SetFMUstate",
            Func::Serialize => "fmi2SerializeFMUstate",
            Func::Deserialize => "fmi2DeSerializeFMUstate",
            Func::Directional => "fmi2GetDirectionalDerivative",
            Func::SetInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
            Func::SetTime => "fmi2SetTime",
            Func::SetContinuousStates => "fmi2SetContinuousStates",
            Func::GetDerivatives => "fmi2GetDerivatives",
            Func::GetEventIndicators => "fmi2GetEventIndicators",
            Func::GetContinuousStates => "fmi2GetContinuousStates",
            Func::GetNominals => "fmi2GetNominalsOfContinuousStates",
            Func::EnterEventMode => "fmi2EnterEventMode",
            Func::NewDiscreteStates => "fmi2NewDiscreteStates",
            Func::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
        }
    }

    /// Whether the function is one of Model Exchange only (`Some(true)`), of Co-Simulation
    /// only (`Some(false)`), or of both (`None`).
    fn model_exchange_only(self) -> Option<bool> {
        match self {
            Func::SetInputDerivatives
            | Func::GetOutputDerivatives
            | Func::DoStep
            | Func::CancelStep
            | Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => Some(false),
            Func::SetTime
            | Func::SetContinuousStates
            | Func::GetDerivatives
            | Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetNominals
            | Func::EnterEventMode
            | Func::NewDiscreteStates
            | Func::EnterContinuousTimeMode
            | Func::CompletedIntegratorStep => Some(true),
            _ => None,
        }
    }
}

/// May `f` be called in state `s` of an instance of type `ty` (a function of the other type
/// never)?
fn allowed(f: Func, s: MachineState, ty: FmuType) -> bool {
    match (ty, f.model_exchange_only()) {
        (FmuType::CoSimulation, Some(true)) | (FmuType::ModelExchange, Some(false)) => false,
        (FmuType::CoSimulation, _) => allowed_cs(f, s),
        (FmuType::ModelExchange, _) => allowed_me(f, s),
    }
}

/// FMI 2.0 section 3.2.3, Model Exchange: may `f` be called in state `s`? Deviations of the
/// layer that the standard permits are marked.
fn allowed_me(f: Func, s: MachineState) -> bool {
    use MachineState::*;
    let not_fatal = s != Fatal;
    match f {
        Func::SetDebugLogging
        | Func::Reset
        | Func::GetState
        | Func::SetState
        | Func::Serialize
        | Func::Deserialize
        | Func::GetReal
        | Func::GetInteger
        | Func::GetBoolean
        | Func::GetString => not_fatal,
        // The layer answers the nominals in every state but fatal (they are fixed).
        Func::GetNominals => not_fatal,
        Func::SetupExperiment | Func::EnterInit => s == Instantiated,
        Func::ExitInit => s == InitializationMode,
        Func::Terminate | Func::EnterEventMode | Func::SetTime => {
            matches!(s, EventMode | ContinuousTimeMode)
        }
        Func::SetReal => matches!(
            s,
            Instantiated | InitializationMode | EventMode | ContinuousTimeMode
        ),
        // Discrete variables change at events only.
        Func::SetInteger | Func::SetBoolean | Func::SetString => {
            matches!(s, Instantiated | InitializationMode | EventMode)
        }
        // The standard also allows `error`; the layer refuses there (documented in machine.rs).
        Func::Directional => matches!(
            s,
            InitializationMode | EventMode | ContinuousTimeMode | Terminated
        ),
        Func::NewDiscreteStates | Func::EnterContinuousTimeMode => s == EventMode,
        Func::SetContinuousStates | Func::CompletedIntegratorStep => s == ContinuousTimeMode,
        Func::GetDerivatives | Func::GetEventIndicators | Func::GetContinuousStates => matches!(
            s,
            InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
        ),
        _ => false,
    }
}

/// FMI 2.0 section 4.2.4, Co-Simulation: may `f` be called in state `s`? Deviations of the
/// layer that the standard permits are marked.
fn allowed_cs(f: Func, s: MachineState) -> bool {
    use MachineState::*;
    let not_fatal = s != Fatal;
    match f {
        Func::SetDebugLogging
        | Func::Reset
        | Func::GetState
        | Func::SetState
        | Func::Serialize
        | Func::Deserialize => not_fatal,
        // The standard allows reading in `instantiated` only for variables with a start value
        // (checked per variable in `readable`).
        Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => not_fatal,
        Func::SetupExperiment | Func::EnterInit => s == Instantiated,
        Func::ExitInit => s == InitializationMode,
        Func::Terminate => matches!(s, StepComplete | StepFailed),
        Func::SetReal
        | Func::SetInteger
        | Func::SetBoolean
        | Func::SetString
        | Func::SetInputDerivatives => {
            matches!(s, Instantiated | InitializationMode | StepComplete)
        }
        // The standard also allows `error`; the layer refuses there (documented in machine.rs).
        Func::Directional => matches!(
            s,
            InitializationMode | StepComplete | StepFailed | Terminated
        ),
        Func::GetOutputDerivatives => matches!(s, StepComplete | StepFailed | Terminated | Error),
        Func::DoStep => s == StepComplete,
        // Only in stepInProgress, which a synchronous FMU never is in.
        Func::CancelStep => false,
        Func::GetStatus
        | Func::GetRealStatus
        | Func::GetIntegerStatus
        | Func::GetBooleanStatus
        | Func::GetStringStatus => matches!(s, StepComplete | StepFailed | Terminated),
        _ => false,
    }
}

/// The variable of base type `ty` with value reference `vr`.
fn find<M: Fmi2Model>(ty: VarType, vr: u32) -> Option<&'static VarInfo> {
    M::VARIABLES.iter().find(|v| v.ty == ty && v.vr == vr)
}

/// May `v` be set in `s` (FMI 2.0 sections 3.2.3 and 4.2.4, the footnotes of `fmi2SetXXX`)?
/// After initialization (stepComplete, eventMode) only inputs and tunable parameters, in
/// continuousTimeMode only inputs.
fn settable(v: &VarInfo, s: MachineState) -> bool {
    use MachineState::*;
    if !matches!(
        s,
        Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode
    ) {
        return false;
    }
    match v.causality {
        Causality::Input => true,
        Causality::Parameter => match s {
            Instantiated | InitializationMode => true,
            ContinuousTimeMode => false,
            _ => v.variability == Variability::Tunable,
        },
        _ => false,
    }
}

/// May `v` be read in `s`? Before initialization only variables whose start value is their
/// value (parameters, inputs, constants).
fn readable(v: &VarInfo, s: MachineState) -> bool {
    s != MachineState::Fatal
        && (s != MachineState::Instantiated
            || matches!(v.causality, Causality::Parameter | Causality::Input)
            || v.variability == Variability::Constant)
}

fn in_range(v: &VarInfo, x: f64) -> bool {
    x.is_finite() && x >= v.min && x <= v.max
}

/// The state after a call that returned a success status, if the call does not decide it
/// itself.
#[derive(Debug, Clone, Copy)]
enum Next {
    Same,
    To(MachineState),
    /// `fmi2DoStep`: stepComplete after OK, stepFailed after Discard.
    Step,
}

fn state_index(s: MachineState) -> usize {
    MachineState::ALL.iter().position(|x| *x == s).unwrap_or(0)
}

const STATUS_KINDS: [sys::fmi2StatusKind; 4] = [
    sys::fmi2StatusKind_fmi2DoStepStatus,
    sys::fmi2StatusKind_fmi2PendingStatus,
    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
    sys::fmi2StatusKind_fmi2Terminated,
];

// -------------------------------------------------------------------------------------------
// The runner

struct Runner<'a, M: Fmi2Model> {
    ty: FmuType,
    src: Source<'a>,
    inst: Instance<M>,
    saved: Vec<FmuState<M>>,
    history: VecDeque<String>,
    limits: Limits,
    summary: Summary,
}

fn new_instance<M: Fmi2Model>(ty: FmuType, logging_on: bool) -> Instance<M> {
    Instance::with_memory_log(ty, "seq", M::GUID, None, logging_on)
        .unwrap_or_else(|log| panic!("instantiating {} failed: {log:?}", M::MODEL_IDENTIFIER))
}

fn real_outputs<M: Fmi2Model>() -> impl Iterator<Item = &'static VarInfo> {
    M::VARIABLES
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality == Causality::Output)
}

impl<'a, M: Fmi2Model> Runner<'a, M> {
    fn new(ty: FmuType, data: &'a [u8], limits: Limits) -> Self {
        Runner {
            ty,
            src: Source { data, at: 0 },
            inst: new_instance::<M>(ty, false),
            saved: Vec::new(),
            history: VecDeque::new(),
            limits,
            summary: Summary::default(),
        }
    }

    /// Adds a line to the call history (the last 48 calls are kept).
    fn remember(&mut self, line: String) {
        while self.history.len() >= 48 {
            self.history.pop_front();
        }
        self.history.push_back(line);
    }

    fn violated(&self, what: &str) -> ! {
        let calls: Vec<&str> = self.history.iter().map(String::as_str).collect();
        panic!(
            "property violated: {what}\ncalls (oldest first, last is the offending one):\n  {}",
            calls.join("\n  ")
        );
    }

    /// [`Self::call`] for a call after which the state machine stays where it was.
    fn same(
        &mut self,
        f: Func,
        desc: String,
        refused: bool,
        body: impl FnOnce(&mut Instance<M>) -> Status,
    ) -> Status {
        self.call(f, desc, refused, Next::Same, body)
    }

    /// [`Self::same`] for a call that returns a value on success: the status and the value.
    fn same_with<T>(
        &mut self,
        f: Func,
        desc: String,
        refused: bool,
        body: impl FnOnce(&mut Instance<M>) -> Result<T, Status>,
    ) -> (Status, Option<T>) {
        let mut got = None;
        let status = self.same(f, desc, refused, |i| match body(i) {
            Ok(x) => {
                got = Some(x);
                Status::Ok
            }
            Err(e) => e,
        });
        (status, got)
    }

    /// Runs one API call `body` of function `f` with all per-call checks. `refused`: the
    /// arguments are such that the layer must refuse them. Returns the status.
    fn call(
        &mut self,
        f: Func,
        desc: String,
        refused: bool,
        next: Next,
        body: impl FnOnce(&mut Instance<M>) -> Status,
    ) -> Status {
        let before = self.inst.machine_state();
        // Refused setters and steps, and discarded steps, must leave the model as it was.
        let watch_model = f == Func::DoStep
            || (refused
                && matches!(
                    f,
                    Func::SetReal
                        | Func::SetInteger
                        | Func::SetBoolean
                        | Func::SetString
                        | Func::SetupExperiment
                        | Func::SetInputDerivatives
                        | Func::Deserialize
                ));
        let model_before = watch_model.then(|| self.inst.model().serialize_state());
        self.remember(format!("[{}] {desc}", before.name()));
        let t0 = Instant::now();
        let status = body(&mut self.inst);
        let took = t0.elapsed();
        let log = self.inst.take_log();
        self.history
            .back_mut()
            .expect("pushed above")
            .push_str(&format!(" -> {status} ({took:?})"));
        self.summary.calls += 1;
        // The variants are in the order of `by_status`.
        self.summary.by_status[status as usize] += 1;
        self.summary.by_state[state_index(before)] += 1;
        self.summary.max_call = self.summary.max_call.max(took);

        if took > self.limits.per_call {
            self.violated(&format!(
                "the call took {took:?}, over {:?}",
                self.limits.per_call
            ));
        }
        if status == Status::Fatal {
            self.violated(&format!("fmi2Fatal; log {log:?}"));
        }
        let may = allowed(f, before, self.ty);
        if !may || refused {
            if status != Status::Error {
                self.violated(&format!(
                    "expected fmi2Error ({}), got {status}; log {log:?}",
                    if may {
                        "invalid arguments"
                    } else {
                        "call not allowed in this state"
                    }
                ));
            }
            let own_type = f.model_exchange_only() != Some(self.ty == FmuType::CoSimulation);
            if !may && f != Func::CancelStep && own_type {
                let needle = format!("not allowed in state {}", before.name());
                if !log.iter().any(|r| r.message.contains(&needle)) {
                    self.violated(&format!("no log saying \"{needle}\": {log:?}"));
                }
            }
        }
        self.check_log(f, status, &log);
        let after = self.inst.machine_state();
        let expected = match (status, next) {
            (Status::Error, _) => MachineState::Error,
            (_, Next::Same) => before,
            (_, Next::To(s)) => s,
            (Status::Ok | Status::Warning, Next::Step) => MachineState::StepComplete,
            (_, Next::Step) => MachineState::StepFailed,
        };
        if after != expected {
            self.violated(&format!(
                "state {} after {status}, expected {}",
                after.name(),
                expected.name()
            ));
        }
        if let Some(bytes) = model_before
            && matches!(status, Status::Error | Status::Discard)
            && (refused || status == Status::Discard)
            && self.inst.model().serialize_state() != bytes
        {
            self.violated(&format!(
                "a {} call changed the model's state bytes",
                if refused { "refused" } else { "discarded" }
            ));
        }
        status
    }

    /// Property 5.
    fn check_log(&self, f: Func, status: Status, log: &[LogRecord]) {
        if let Some(r) = log.iter().find(|r| r.status > status) {
            self.violated(&format!(
                "a log message of status {} in a call that returned {status}: {r:?}",
                r.status
            ));
        }
        if status != Status::Ok {
            let prefix = format!("{}:", f.c_name());
            if !log
                .iter()
                .any(|r| r.status == status && r.message.starts_with(&prefix))
            {
                self.violated(&format!(
                    "{status} without a log message of that status starting with \"{prefix}\": \
                     {log:?}"
                ));
            }
        }
    }

    fn check_finite(&self, what: &str, values: &[f64]) {
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            self.violated(&format!("{what} returned {x} with fmi2OK: {values:?}"));
        }
    }

    // ---------------------------------------------------------------------------------------
    // Argument generators

    /// A value reference: mostly one of the table (of any type), sometimes one that does not
    /// exist.
    fn pick_vr(&mut self) -> u32 {
        let b = self.src.u8();
        match b {
            0..=239 => M::VARIABLES[b as usize % M::VARIABLES.len()].vr,
            240..=247 => self.src.u32(),
            248 => 0,
            249 => u32::MAX,
            _ => M::VARIABLES.iter().map(|v| v.vr).max().unwrap_or(0) + 1,
        }
    }

    /// A value reference of one of `pool`, or sometimes any.
    fn pick_from(&mut self, pool: &[u32]) -> u32 {
        let b = self.src.u8();
        if b < 224 && !pool.is_empty() {
            pool[b as usize % pool.len()]
        } else {
            self.pick_vr()
        }
    }

    /// A Real for `v` (`None`: unknown variable): mostly inside its range, also its bounds,
    /// just outside, NaN, infinities, zero, any bit pattern, any magnitude.
    fn real_value(&mut self, v: Option<&VarInfo>) -> f64 {
        let (lo, hi, nom) = v.map_or((f64::NEG_INFINITY, f64::INFINITY, 1.0), |v| {
            (v.min, v.max, v.nominal)
        });
        let sel = self.src.u8() % 32;
        let f = self.src.frac();
        let inside = if lo.is_finite() && hi.is_finite() {
            lo + (hi - lo) * f
        } else if lo.is_finite() {
            lo + 4.0 * nom * f
        } else if hi.is_finite() {
            hi - 4.0 * nom * f
        } else {
            nom * (8.0 * f - 4.0)
        };
        match sel {
            0..=20 => inside,
            21 => {
                if lo.is_finite() {
                    lo
                } else {
                    -1e6 * nom
                }
            }
            22 => {
                if hi.is_finite() {
                    hi
                } else {
                    1e6 * nom
                }
            }
            23 => f64::NAN,
            24 => f64::INFINITY,
            25 => f64::NEG_INFINITY,
            26 => {
                if lo.is_finite() {
                    lo - nom * (1e-9 + f)
                } else {
                    -1e300
                }
            }
            27 => {
                if hi.is_finite() {
                    hi + nom * (1e-9 + f)
                } else {
                    1e300
                }
            }
            28 => f64::from_bits(self.src.u64()),
            29 => nom * 10f64.powi((f * 40.0) as i32 - 20),
            30 => 0.0,
            _ => -0.0,
        }
    }

    /// A valid value for an input: a pressure (Pa, from zero absolute) mostly above
    /// atmospheric, up to 30 MPa over it; else inside its declared range, within four nominals
    /// of zero on an unbounded side.
    fn input_value(&mut self, vr: u32) -> f64 {
        const P_ATM: f64 = 101_325.0;
        let f = self.src.frac();
        let v = find::<M>(VarType::Real, vr).expect("an input");
        if v.unit == "Pa" && v.min <= P_ATM {
            match self.src.u8() % 8 {
                0 => v.min,
                1 => P_ATM,
                _ => P_ATM + 30e6_f64.min(v.max - P_ATM) * f,
            }
        } else {
            let lo = if v.min.is_finite() {
                v.min
            } else {
                -4.0 * v.nominal
            };
            let hi = if v.max.is_finite() {
                v.max
            } else {
                4.0 * v.nominal
            };
            lo + (hi - lo) * f
        }
    }

    fn step_size(&mut self) -> f64 {
        match self.src.u8() % 12 {
            0 => 1e-6,
            1 => 1e-5,
            2..=5 => 1e-4,
            6 => 5e-4,
            7 => 1e-3,
            8 => 1e-2,
            9 => 0.1,
            10 => 1.0,
            _ => 1e-4 * (1.0 + self.src.frac()),
        }
    }

    fn inputs() -> Vec<u32> {
        M::VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect()
    }

    // ---------------------------------------------------------------------------------------
    // Operations

    fn op(&mut self) {
        let b = self.src.u8();
        if self.inst.machine_state() == MachineState::Error && b >= 96 {
            // Most programs would otherwise stay in `error` once there: recover as an
            // importer would, from a saved state or from scratch.
            if b >= 176 && !self.saved.is_empty() {
                self.set_state();
            } else {
                self.bring_up();
            }
            return;
        }
        match b % 32 {
            0 => self.reset(),
            1 => self.setup_experiment(),
            2 => {
                self.enter();
            }
            3 => {
                self.exit();
            }
            4 => self.bring_up(),
            5 => self.set_real(),
            6 => self.set_input(),
            7 => self.get_real(),
            8 => {
                self.read_outputs("fmi2GetReal of all outputs");
            }
            9 => self.set_integer(),
            10 => self.get_integer(),
            11 => self.set_boolean(),
            12 => self.get_boolean(),
            13 => self.strings(),
            14 if self.ty == FmuType::ModelExchange => self.me_any(),
            15..=17 | 29 | 31 if self.ty == FmuType::ModelExchange => self.me_step(),
            14 => self.do_step_any(),
            15..=17 => {
                let h = self.step_size();
                self.do_step(self.inst.time(), h, false, false);
            }
            18 => self.get_state(),
            19 => self.set_state(),
            20 => self.round_trip(),
            21 => self.deserialize_raw(),
            22 => {
                self.call(
                    Func::Terminate,
                    "fmi2Terminate".into(),
                    false,
                    Next::To(MachineState::Terminated),
                    |i| i.terminate(),
                );
            }
            23 => self.debug_logging(),
            24 => self.directional(),
            25 => self.set_input_derivatives(),
            26 => self.get_output_derivatives(),
            27 => {
                self.same(Func::CancelStep, "fmi2CancelStep".into(), true, |i| {
                    i.cancel_step()
                });
            }
            28 => self.status_query(),
            29 => self.replay(),
            30 => self.recreate(),
            _ => {
                let h = self.step_size();
                let t = self.inst.time();
                self.do_step(t, h, true, false);
            }
        }
    }

    fn reset(&mut self) {
        self.call(
            Func::Reset,
            "fmi2Reset".into(),
            false,
            Next::To(MachineState::Instantiated),
            |i| i.reset(),
        );
    }

    fn setup_experiment(&mut self) {
        let tol = match self.src.u8() % 8 {
            0..=2 => None,
            3 => Some(1e-6),
            4 => Some(1e-2),
            5 => Some(0.5),
            6 => Some(0.0),
            _ => Some(self.real_value(None)),
        };
        let start = match self.src.u8() % 6 {
            0..=2 => 0.0,
            3 => 1.5,
            4 => -2.0,
            _ => self.real_value(None),
        };
        let stop = match self.src.u8() % 6 {
            0..=2 => None,
            3 => Some(start + 1.0),
            4 => Some(start - 1.0),
            _ => Some(self.real_value(None)),
        };
        let refused = !start.is_finite()
            || tol.is_some_and(|t| !(t.is_finite() && t > 0.0))
            || stop.is_some_and(|s| !(s.is_finite() && s >= start));
        self.same(
            Func::SetupExperiment,
            format!("fmi2SetupExperiment(tol {tol:?}, start {start:?}, stop {stop:?})"),
            refused,
            |i| i.setup_experiment(tol, start, stop),
        );
    }

    fn enter(&mut self) -> Status {
        self.call(
            Func::EnterInit,
            "fmi2EnterInitializationMode".into(),
            false,
            Next::To(MachineState::InitializationMode),
            |i| i.enter_initialization_mode(),
        )
    }

    fn exit(&mut self) -> Status {
        self.call(
            Func::ExitInit,
            "fmi2ExitInitializationMode".into(),
            false,
            Next::To(match self.ty {
                FmuType::CoSimulation => MachineState::StepComplete,
                FmuType::ModelExchange => MachineState::EventMode,
            }),
            |i| i.exit_initialization_mode(),
        )
    }

    /// Reset, experiment from `t = 0`, valid inputs, initialization: the quick way into
    /// stepComplete, so that random programs get deep.
    fn bring_up(&mut self) {
        self.reset();
        if self.inst.machine_state() != MachineState::Instantiated {
            return;
        }
        self.same(
            Func::SetupExperiment,
            "fmi2SetupExperiment(None, 0, None)".into(),
            false,
            |i| i.setup_experiment(None, 0.0, None),
        );
        for vr in Self::inputs() {
            let x = self.input_value(vr);
            self.same(
                Func::SetReal,
                format!("fmi2SetReal(vr {vr} = {x:?})"),
                false,
                |i| i.set_real(&[vr], &[x]),
            );
        }
        if self.enter() == Status::Ok
            && self.exit() == Status::Ok
            && self.ty == FmuType::ModelExchange
        {
            self.enter_continuous_time();
        }
    }

    // ---------------------------------------------------------------------------------------
    // Model Exchange

    /// From eventMode: event iteration until no new discrete states are needed (at most 10
    /// rounds), then continuousTimeMode.
    fn enter_continuous_time(&mut self) {
        for _ in 0..10 {
            match self.new_discrete_states() {
                Some(info) if info.new_discrete_states_needed => {}
                Some(_) => break,
                None => return,
            }
        }
        self.call(
            Func::EnterContinuousTimeMode,
            "fmi2EnterContinuousTimeMode".into(),
            false,
            Next::To(MachineState::ContinuousTimeMode),
            |i| i.enter_continuous_time_mode(),
        );
    }

    fn new_discrete_states(&mut self) -> Option<fmi2_cs::EventInfo> {
        let (_, info) = self.same_with(
            Func::NewDiscreteStates,
            "fmi2NewDiscreteStates".into(),
            false,
            |i| i.new_discrete_states(),
        );
        info
    }

    /// An array getter of Model Exchange (`f` one of them) with `n` values, `n` the right size
    /// or not; the values if OK (all finite, property 6).
    fn me_array(&mut self, f: Func, n: usize) -> Option<Vec<f64>> {
        let right = match f {
            Func::GetEventIndicators => M::N_EVENT_INDICATORS,
            _ => M::N_STATES,
        };
        let mut v = vec![0.0; n];
        let status = self.same(
            f,
            format!("{}({n} values)", f.c_name()),
            n != right,
            |i| match f {
                Func::GetDerivatives => i.get_derivatives(&mut v),
                Func::GetEventIndicators => i.get_event_indicators(&mut v),
                Func::GetContinuousStates => i.get_continuous_states(&mut v),
                _ => i.get_nominals_of_continuous_states(&mut v),
            },
        );
        (status == Status::Ok).then(|| {
            self.check_finite(f.c_name(), &v);
            v
        })
    }

    /// A Model Exchange call with arguments from the program, valid or not.
    fn me_any(&mut self) {
        let nx = M::N_STATES;
        match self.src.u8() % 8 {
            0 => {
                // Time going back is refused, but from which time on (the last accepted
                // point, which a restored state moves) is the layer's; `me_checks.rs` checks
                // it. Here only a time that is no number must be refused.
                let t = self.real_value(None);
                self.same(
                    Func::SetTime,
                    format!("fmi2SetTime({t:?})"),
                    !t.is_finite(),
                    |i| i.set_time(t),
                );
            }
            1 => {
                let n = if self.src.u8().is_multiple_of(8) {
                    nx + 1
                } else {
                    nx
                };
                let x: Vec<f64> = (0..n).map(|_| self.real_value(None)).collect();
                let refused = n != nx || x.iter().any(|v| !v.is_finite());
                self.same(
                    Func::SetContinuousStates,
                    format!("fmi2SetContinuousStates({x:?})"),
                    refused,
                    |i| i.set_continuous_states(&x),
                );
            }
            2..=5 => {
                let f = [
                    Func::GetDerivatives,
                    Func::GetEventIndicators,
                    Func::GetContinuousStates,
                    Func::GetNominals,
                ][usize::from(self.src.u8() % 4)];
                let right = if f == Func::GetEventIndicators {
                    M::N_EVENT_INDICATORS
                } else {
                    nx
                };
                let n = if self.src.u8().is_multiple_of(8) {
                    right + 1
                } else {
                    right
                };
                self.me_array(f, n);
            }
            6 => {
                self.call(
                    Func::EnterEventMode,
                    "fmi2EnterEventMode".into(),
                    false,
                    Next::To(MachineState::EventMode),
                    |i| i.enter_event_mode(),
                );
            }
            _ => {
                if self.inst.machine_state() == MachineState::EventMode {
                    self.enter_continuous_time();
                } else {
                    self.new_discrete_states();
                }
            }
        }
    }

    /// One step of an importer's explicit Euler integrator: time and states advanced along the
    /// derivatives, the completed step, and the event iteration the FMU asks for or an event
    /// indicator's sign change calls for.
    fn me_step(&mut self) {
        if self.inst.machine_state() == MachineState::EventMode {
            self.enter_continuous_time();
        }
        let h = self.step_size() * 1e-2;
        let (Some(x), Some(dx), Some(z0)) = (
            self.me_array(Func::GetContinuousStates, M::N_STATES),
            self.me_array(Func::GetDerivatives, M::N_STATES),
            self.me_array(Func::GetEventIndicators, M::N_EVENT_INDICATORS),
        ) else {
            return;
        };
        let t = self.inst.time() + h;
        if self.same(Func::SetTime, format!("fmi2SetTime({t:?})"), false, |i| {
            i.set_time(t)
        }) != Status::Ok
        {
            return;
        }
        let x1: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
        let refused = x1.iter().any(|v| !v.is_finite());
        if self.same(
            Func::SetContinuousStates,
            format!("fmi2SetContinuousStates({x1:?})"),
            refused,
            |i| i.set_continuous_states(&x1),
        ) != Status::Ok
        {
            return;
        }
        let Some(z1) = self.me_array(Func::GetEventIndicators, M::N_EVENT_INDICATORS) else {
            return;
        };
        let (status, enter) = self.same_with(
            Func::CompletedIntegratorStep,
            "fmi2CompletedIntegratorStep(true)".into(),
            false,
            |i| i.completed_integrator_step(true),
        );
        if status != Status::Ok {
            return;
        }
        self.summary.steps_ok += 1;
        let crossed = z0.iter().zip(&z1).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        if enter == Some(true) || crossed {
            let st = self.call(
                Func::EnterEventMode,
                "fmi2EnterEventMode".into(),
                false,
                Next::To(MachineState::EventMode),
                |i| i.enter_event_mode(),
            );
            if st == Status::Ok {
                self.enter_continuous_time();
            }
        }
    }

    fn set_real(&mut self) {
        let n = 1 + self.src.u8() as usize % 3;
        let state = self.inst.machine_state();
        let mut vrs = Vec::with_capacity(n);
        let mut values = Vec::with_capacity(n);
        let mut refused = false;
        for _ in 0..n {
            let vr = self.pick_vr();
            let v = find::<M>(VarType::Real, vr);
            let x = self.real_value(v);
            refused |= v.is_none_or(|v| !settable(v, state) || !in_range(v, x));
            vrs.push(vr);
            values.push(x);
        }
        if self.src.u8() == 255 {
            values.pop();
            refused = true;
        }
        self.same(
            Func::SetReal,
            format!("fmi2SetReal({vrs:?} = {values:?})"),
            refused,
            |i| i.set_real(&vrs, &values),
        );
    }

    fn set_input(&mut self) {
        let vr = self.pick_from(&Self::inputs());
        let v = find::<M>(VarType::Real, vr);
        let x = match v {
            Some(v) if v.causality == Causality::Input => self.input_value(vr),
            _ => self.real_value(v),
        };
        let state = self.inst.machine_state();
        let refused = v.is_none_or(|v| !settable(v, state) || !in_range(v, x));
        self.same(
            Func::SetReal,
            format!("fmi2SetReal(vr {vr} = {x:?})"),
            refused,
            |i| i.set_real(&[vr], &[x]),
        );
    }

    fn get_real(&mut self) {
        let n = self.src.u8() as usize % 4;
        let state = self.inst.machine_state();
        let vrs: Vec<u32> = (0..n).map(|_| self.pick_vr()).collect();
        let refused = vrs
            .iter()
            .any(|&vr| find::<M>(VarType::Real, vr).is_none_or(|v| !readable(v, state)));
        let mut values = vec![0.0; n];
        let status = self.same(
            Func::GetReal,
            format!("fmi2GetReal({vrs:?})"),
            refused,
            |i| i.get_real(&vrs, &mut values),
        );
        if status == Status::Ok {
            self.check_finite("fmi2GetReal", &values);
        }
    }

    /// Reads all Real outputs; returns them if that succeeded.
    fn read_outputs(&mut self, desc: &str) -> Option<Vec<f64>> {
        let vrs: Vec<u32> = real_outputs::<M>().map(|v| v.vr).collect();
        let mut values = vec![0.0; vrs.len()];
        let refused = self.inst.machine_state() == MachineState::Instantiated;
        let status = self.same(Func::GetReal, desc.to_owned(), refused, |i| {
            i.get_real(&vrs, &mut values)
        });
        (status == Status::Ok).then(|| {
            self.check_finite("fmi2GetReal of the outputs", &values);
            values
        })
    }

    fn int_value(&mut self) -> i32 {
        match self.src.u8() % 8 {
            0..=2 => 1,
            3 => 2,
            4 => 0,
            5 => 3,
            6 => -1,
            _ => self.src.u32() as i32,
        }
    }

    /// `fmi2Set<type>` of one variable `vr` of base type `ty` to `x`; refused unless settable
    /// now and `fits` its range.
    fn set_one<T: Copy + std::fmt::Display>(
        &mut self,
        f: Func,
        ty: VarType,
        (vr, x): (u32, T),
        fits: impl Fn(&VarInfo) -> bool,
        set: impl FnOnce(&mut Instance<M>, u32, T) -> Status,
    ) {
        let state = self.inst.machine_state();
        let refused = find::<M>(ty, vr).is_none_or(|v| !(settable(v, state) && fits(v)));
        self.same(f, format!("{}(vr {vr} = {x})", f.c_name()), refused, |i| {
            set(i, vr, x)
        });
    }

    /// `fmi2Get<type>` of one variable picked of base type `ty`; the variable and its value if
    /// the call succeeded.
    fn get_one<T: Copy + Default>(
        &mut self,
        f: Func,
        ty: VarType,
        get: impl FnOnce(&mut Instance<M>, u32, &mut T) -> Status,
    ) -> Option<(&'static VarInfo, T)> {
        let vr = self.pick_vr();
        let state = self.inst.machine_state();
        let v = find::<M>(ty, vr);
        let refused = v.is_none_or(|v| !readable(v, state));
        let mut x = T::default();
        let status = self.same(f, format!("{}(vr {vr})", f.c_name()), refused, |i| {
            get(i, vr, &mut x)
        });
        v.filter(|_| status == Status::Ok).map(|v| (v, x))
    }

    fn set_integer(&mut self) {
        let arg = (self.pick_vr(), self.int_value());
        let fits = |v: &VarInfo| f64::from(arg.1) >= v.min && f64::from(arg.1) <= v.max;
        self.set_one(Func::SetInteger, VarType::Integer, arg, fits, |i, vr, x| {
            i.set_integer(&[vr], &[x])
        });
    }

    fn get_integer(&mut self) {
        let read = self.get_one(Func::GetInteger, VarType::Integer, |i, vr, x: &mut i32| {
            i.get_integer(&[vr], std::slice::from_mut(x))
        });
        if let Some((v, x)) = read
            && !(f64::from(x) >= v.min && f64::from(x) <= v.max)
        {
            self.violated(&format!(
                "{} = {x} is outside [{}, {}]",
                v.name, v.min, v.max
            ));
        }
    }

    fn set_boolean(&mut self) {
        let arg = (self.pick_vr(), self.src.bool());
        self.set_one(
            Func::SetBoolean,
            VarType::Boolean,
            arg,
            |_| true,
            |i, vr, x| i.set_boolean(&[vr], &[x]),
        );
    }

    fn get_boolean(&mut self) {
        self.get_one(Func::GetBoolean, VarType::Boolean, |i, vr, x: &mut bool| {
            i.get_boolean(&[vr], std::slice::from_mut(x))
        });
    }

    /// No FMU of the workspace has String variables: any value reference is refused, none is
    /// fine.
    fn strings(&mut self) {
        let n = self.src.u8() as usize % 2;
        let vrs: Vec<u32> = (0..n).map(|_| self.pick_vr()).collect();
        let refused = vrs
            .iter()
            .any(|&vr| find::<M>(VarType::String, vr).is_none());
        if self.src.bool() {
            let values = vec!["x"; n];
            self.same(
                Func::SetString,
                format!("fmi2SetString({vrs:?})"),
                refused,
                |i| i.set_string(&vrs, &values),
            );
        } else {
            self.same(
                Func::GetString,
                format!("fmi2GetString({vrs:?})"),
                refused,
                |i| i.get_string(&vrs),
            );
        }
    }

    /// `fmi2DoStep` with any communication point and step size.
    fn do_step_any(&mut self) {
        let now = self.inst.time();
        let t = match self.src.u8() % 8 {
            0..=2 => now,
            3 => now + 1e-12 * now.abs().max(1.0),
            4 => now + 1e-3,
            5 => now - 1e-4,
            6 => f64::NAN,
            _ => f64::from_bits(self.src.u64()),
        };
        let h = match self.src.u8() % 10 {
            0..=3 => self.step_size(),
            4 => 0.0,
            5 => -1e-4,
            6 => f64::INFINITY,
            7 => f64::NAN,
            8 => f64::MIN_POSITIVE * self.src.frac(),
            _ => f64::from_bits(self.src.u64()),
        };
        let flag = self.src.bool();
        self.do_step(t, h, flag, true);
    }

    fn do_step(&mut self, t: f64, h: f64, flag: bool, check_args: bool) -> Status {
        let now = self.inst.time();
        let refused = check_args
            && !(t.is_finite()
                && h.is_finite()
                && h > 0.0
                && (t - now).abs() <= fmi2_cs::time_tolerance(now));
        let status = self.call(
            Func::DoStep,
            format!("fmi2DoStep(t {t:?}, h {h:?}, {flag})"),
            refused,
            Next::Step,
            |i| i.do_step(t, h, flag),
        );
        match status {
            Status::Ok => {
                self.summary.steps_ok += 1;
                if self.inst.time() != t + h {
                    self.violated(&format!(
                        "time {} after the step, not t + h",
                        self.inst.time()
                    ));
                }
                if self
                    .read_outputs("fmi2GetReal of all outputs after the step")
                    .is_none()
                {
                    self.violated("the outputs cannot be read after a successful step");
                }
            }
            Status::Discard => {
                self.summary.steps_discarded += 1;
                if self.inst.time() != t {
                    self.violated(&format!(
                        "time {} after a discarded step, not t",
                        self.inst.time()
                    ));
                }
                let s = self.inst.get_status(sys::fmi2StatusKind_fmi2DoStepStatus);
                if s != Ok(Status::Discard) {
                    self.violated(&format!("fmi2GetStatus after a discarded step: {s:?}"));
                }
                self.inst.take_log();
            }
            _ => {}
        }
        status
    }

    fn get_state(&mut self) {
        let (_, got) = self.same_with(Func::GetState, "fmi2GetFMUstate".into(), false, |i| {
            i.get_fmu_state()
        });
        if let Some(s) = got {
            self.keep(s);
        }
    }

    fn keep(&mut self, s: FmuState<M>) {
        if self.saved.len() < self.limits.max_states {
            self.saved.push(s);
        } else {
            let k = self.src.u8() as usize % self.saved.len();
            self.saved[k] = s;
        }
    }

    fn set_state(&mut self) {
        if self.saved.is_empty() {
            return;
        }
        let k = self.src.u8() as usize % self.saved.len();
        let s = self.saved[k].clone();
        self.call(
            Func::SetState,
            format!(
                "fmi2SetFMUstate(#{k}: {} at t = {})",
                s.machine_state().name(),
                s.time()
            ),
            false,
            Next::To(s.machine_state()),
            |i| i.set_fmu_state(&s),
        );
    }

    /// Property 8.
    fn round_trip(&mut self) {
        if self.saved.is_empty() {
            return;
        }
        let k = self.src.u8() as usize % self.saved.len();
        let s = self.saved[k].clone();
        let (_, bytes) = self.same_with(
            Func::Serialize,
            format!("fmi2SerializeFMUstate(#{k})"),
            false,
            |i| i.serialize_fmu_state(&s),
        );
        let Some(bytes) = bytes else {
            return;
        };
        let (status, back) = self.same_with(
            Func::Deserialize,
            format!("fmi2DeSerializeFMUstate({} genuine bytes)", bytes.len()),
            false,
            |i| i.deserialize_fmu_state(&bytes),
        );
        let Some(back) = back else {
            let log = self.inst.take_log();
            self.violated(&format!(
                "genuine state bytes were refused ({status}): {log:?}"
            ));
        };
        match self.inst.serialize_fmu_state(&back) {
            Ok(again) if again == bytes => {}
            other => self.violated(&format!(
                "deserialized bytes serialize differently: {:?}",
                other.map(|b| b.len())
            )),
        }
        self.inst.take_log();
        self.summary.round_trips += 1;
        self.keep(back);
        let mut bad = bytes.clone();
        let what = match self.src.u8() % 5 {
            0 => return,
            1 => {
                let at = self.src.u16() as usize % bad.len();
                let bit = self.src.u8() % 8;
                bad[at] ^= 1 << bit;
                format!("bit {bit} of byte {at} flipped")
            }
            2 => {
                let n = self.src.u16() as usize % bad.len();
                bad.truncate(n);
                format!("truncated to {n}")
            }
            3 => {
                bad.push(self.src.u8());
                "one byte appended".to_owned()
            }
            _ => {
                bad.clear();
                "empty".to_owned()
            }
        };
        self.same(
            Func::Deserialize,
            format!("fmi2DeSerializeFMUstate({} bytes: {what})", bad.len()),
            true,
            |i| i.deserialize_fmu_state(&bad).err().unwrap_or(Status::Ok),
        );
    }

    /// Bytes straight from the program: refused unless they happen to be a valid state.
    fn deserialize_raw(&mut self) {
        let n = self.src.u8() as usize;
        let bytes = self.src.bytes(n).to_vec();
        let (status, got) = self.same_with(
            Func::Deserialize,
            format!("fmi2DeSerializeFMUstate({} program bytes)", bytes.len()),
            false,
            |i| i.deserialize_fmu_state(&bytes),
        );
        if let Some(s) = got {
            self.keep(s);
        } else if status != Status::Error {
            self.violated(&format!("refused state bytes returned {status}"));
        }
    }

    fn debug_logging(&mut self) {
        let on = self.src.bool();
        let all = fmi2_cs::all_categories(M::LOG_CATEGORIES);
        let n = self.src.u8() as usize % 3;
        let mut cats: Vec<&str> = Vec::new();
        let mut refused = false;
        for _ in 0..n {
            let b = self.src.u8() as usize;
            if b < 240 {
                cats.push(all[b % all.len()]);
            } else {
                cats.push("logNoSuchCategory");
                refused = true;
            }
        }
        self.same(
            Func::SetDebugLogging,
            format!("fmi2SetDebugLogging({on}, {cats:?})"),
            refused,
            |i| i.set_debug_logging(on, &cats),
        );
    }

    fn directional(&mut self) {
        let outputs: Vec<u32> = real_outputs::<M>().map(|v| v.vr).collect();
        let inputs = Self::inputs();
        let state = self.inst.machine_state();
        let nu = 1 + self.src.u8() as usize % 3;
        let nk = 1 + self.src.u8() as usize % 2;
        let unknowns: Vec<u32> = (0..nu).map(|_| self.pick_from(&outputs)).collect();
        let knowns: Vec<u32> = (0..nk).map(|_| self.pick_from(&inputs)).collect();
        let seeds: Vec<f64> = (0..nk)
            .map(|_| {
                if self.src.u8() < 200 {
                    1.0
                } else {
                    self.real_value(None)
                }
            })
            .collect();
        let bad_unknown = unknowns.iter().any(|&vr| {
            find::<M>(VarType::Real, vr).is_none_or(|v| {
                !matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Local
                )
            })
        });
        let bad_known = knowns.iter().zip(&seeds).any(|(&vr, s)| {
            !s.is_finite()
                || find::<M>(VarType::Real, vr).is_none_or(|v| match v.causality {
                    Causality::Input => false,
                    Causality::Parameter => {
                        v.variability != Variability::Tunable
                            && state != MachineState::InitializationMode
                    }
                    // In Model Exchange the continuous states (locals or outputs) are knowns
                    // too; this oracle does not know which are states, so either answer goes.
                    Causality::Local | Causality::Output => self.ty == FmuType::CoSimulation,
                    _ => true,
                })
        });
        let mut out = vec![0.0; nu];
        let status = self.same(
            Func::Directional,
            format!("fmi2GetDirectionalDerivative({unknowns:?} by {knowns:?}, seed {seeds:?})"),
            bad_unknown || bad_known,
            |i| i.get_directional_derivative(&unknowns, &knowns, &seeds, &mut out),
        );
        if status == Status::Ok {
            self.check_finite("fmi2GetDirectionalDerivative", &out);
        }
    }

    fn set_input_derivatives(&mut self) {
        let inputs = Self::inputs();
        let n = 1 + self.src.u8() as usize % 3;
        let mut vrs = Vec::new();
        let mut orders = Vec::new();
        let mut values = Vec::new();
        let mut refused = false;
        for _ in 0..n {
            let vr = self.pick_from(&inputs);
            let order = [1, 2, 1, 1, 2, 0, 3, -1][self.src.u8() as usize % 8];
            let v = find::<M>(VarType::Real, vr);
            let x = match v {
                Some(v) if v.causality == Causality::Input && self.src.u8() < 200 => {
                    // A rate that can take the input across its range within 1 ms to 10 s.
                    let span = v.max - v.min;
                    let f = self.src.frac();
                    (2.0 * f - 1.0) * span * 10f64.powi(i32::from(self.src.u8() % 5) - 1)
                }
                _ => self.real_value(None),
            };
            refused |=
                v.is_none_or(|v| v.causality != Causality::Input) || order < 1 || !x.is_finite();
            vrs.push(vr);
            orders.push(order);
            values.push(x);
        }
        let status = self.same(
            Func::SetInputDerivatives,
            format!("fmi2SetRealInputDerivatives({vrs:?}, orders {orders:?}, {values:?})"),
            refused,
            |i| i.set_real_input_derivatives(&vrs, &orders, &values),
        );
        if status == Status::Ok && self.src.bool() {
            // Step along the ramp at once (it may leave the input range: a discard).
            let h = self.step_size();
            self.do_step(self.inst.time(), h, false, false);
        }
    }

    fn get_output_derivatives(&mut self) {
        let outputs: Vec<u32> = real_outputs::<M>().map(|v| v.vr).collect();
        let n = 1 + self.src.u8() as usize % 3;
        let vrs: Vec<u32> = (0..n).map(|_| self.pick_from(&outputs)).collect();
        let orders: Vec<i32> = (0..n)
            .map(|_| [1, 1, 1, 2, 0][self.src.u8() as usize % 5])
            .collect();
        let refused = vrs.iter().zip(&orders).any(|(&vr, &o)| {
            o < 1 || find::<M>(VarType::Real, vr).is_none_or(|v| v.causality != Causality::Output)
        });
        let mut out = vec![0.0; n];
        let status = self.same(
            Func::GetOutputDerivatives,
            format!("fmi2GetRealOutputDerivatives({vrs:?}, orders {orders:?})"),
            refused,
            |i| i.get_real_output_derivatives(&vrs, &orders, &mut out),
        );
        if status == Status::Ok {
            self.check_finite("fmi2GetRealOutputDerivatives", &out);
        }
    }

    fn status_query(&mut self) {
        let b = self.src.u8();
        let kind = if b < 240 {
            STATUS_KINDS[b as usize % 4]
        } else {
            self.src.u32() as sys::fmi2StatusKind
        };
        let f = [
            Func::GetStatus,
            Func::GetRealStatus,
            Func::GetIntegerStatus,
            Func::GetBooleanStatus,
            Func::GetStringStatus,
        ][self.src.u8() as usize % 5];
        let mut real = None;
        let before = self.inst.machine_state();
        let status = self.same(f, format!("{}(kind {kind})", f.c_name()), false, |i| {
            let r = match f {
                Func::GetStatus => i.get_status(kind).map(|_| ()),
                Func::GetRealStatus => i.get_real_status(kind).map(|x| real = Some(x)),
                Func::GetIntegerStatus => i.get_integer_status(kind).map(|_| ()),
                Func::GetBooleanStatus => i.get_boolean_status(kind).map(|_| ()),
                _ => i.get_string_status(kind),
            };
            r.err().unwrap_or(Status::Ok)
        });
        let supported = matches!(
            (f, kind),
            (Func::GetStatus, sys::fmi2StatusKind_fmi2DoStepStatus)
                | (
                    Func::GetRealStatus,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime
                )
                | (Func::GetBooleanStatus, sys::fmi2StatusKind_fmi2Terminated)
        );
        if allowed(f, before, self.ty) {
            let want = if supported {
                Status::Ok
            } else {
                Status::Discard
            };
            if status != want {
                self.violated(&format!(
                    "{} returned {status}, expected {want}",
                    f.c_name()
                ));
            }
        }
        if let Some(x) = real {
            self.check_finite("fmi2GetRealStatus", &[x]);
        }
    }

    /// Property 7.
    fn replay(&mut self) {
        if self.inst.machine_state() != MachineState::StepComplete {
            return;
        }
        let Ok(saved) = self.inst.get_fmu_state() else {
            self.violated("fmi2GetFMUstate failed in stepComplete");
        };
        let t = self.inst.time();
        let h = self.step_size();
        let first = self.do_step(t, h, false, false);
        let out1 = self.read_outputs("fmi2GetReal of the outputs (first run)");
        let time1 = self.inst.time();
        self.call(
            Func::SetState,
            "fmi2SetFMUstate(before the step)".into(),
            false,
            Next::To(MachineState::StepComplete),
            |i| i.set_fmu_state(&saved),
        );
        let second = self.do_step(t, h, false, false);
        let out2 = self.read_outputs("fmi2GetReal of the outputs (replay)");
        let bits = |o: &Option<Vec<f64>>| {
            o.as_ref()
                .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>())
        };
        if first != second
            || time1.to_bits() != self.inst.time().to_bits()
            || bits(&out1) != bits(&out2)
        {
            self.violated(&format!(
                "a replayed step differs: {first} vs {second}, {out1:?} vs {out2:?}"
            ));
        }
        self.summary.replays += 1;
    }

    fn recreate(&mut self) {
        let good = !self.src.u8().is_multiple_of(4);
        let logging = self.src.bool();
        let guid = if good {
            M::GUID.to_owned()
        } else {
            "{00000000-0000-0000-0000-000000000000}".to_owned()
        };
        self.remember(format!("fmi2Instantiate(guid {guid}, loggingOn {logging})"));
        match Instance::<M>::with_memory_log(self.ty, "seq", &guid, None, logging) {
            Ok(i) if good => self.inst = i,
            Ok(_) => self.violated("a wrong GUID was accepted"),
            Err(log) if good => self.violated(&format!("instantiation failed: {log:?}")),
            Err(log) => {
                if !log
                    .iter()
                    .any(|r| r.message.starts_with("fmi2Instantiate:") && r.message.contains(&guid))
                {
                    self.violated(&format!("wrong GUID refused without naming it: {log:?}"));
                }
            }
        }
    }
}
