//! Checks of value references, access rules and values against the variable table.
//!
//! # Access rules (FMI 2.0, section 4.2.4)
//!
//! Setting (`fmi2SetXXX`):
//!
//! | variable                                  | instantiated | initializationMode | stepComplete |
//! |-------------------------------------------|:---:|:---:|:---:|
//! | `parameter`, `fixed`                      | yes | yes | no  |
//! | `parameter`, `tunable`                    | yes | yes | yes |
//! | `input`                                   | yes | yes | yes |
//! | `constant`, `calculatedParameter`, `output`, `local`, `independent` | no | no | no |
//!
//! (The standard also lets a `local` or `output` with `initial="exact"`/`"approx"` be set in
//! `instantiated`; [`VarInfo`] has no `initial`, so they are refused.)
//!
//! Model Exchange (section 3.2.3) has the same rules in `instantiated` and
//! `initializationMode`; in `eventMode` inputs and tunable parameters may be set (as in
//! `stepComplete`), in `continuousTimeMode` only inputs of variability `continuous`.
//!
//! # Bounds with rounding
//!
//! A Real within [`BOUND_ULPS`] units in the last place of its declared `min` or `max` is
//! accepted and handed to the model as that bound: an importer's own interpolation of a
//! constant input table can land a hair outside (fmpy sent `40000000.00000001`, one ulp above
//! a 40 MPa maximum). Four ulps are at most a relative `9e-16`, far below any physical meaning and far
//! above the one or two ulps such arithmetic produces. Anything further outside is refused.
//!
//! Reading (`fmi2GetXXX`): in `instantiated`, only variables whose start value is by
//! definition the value (`initial="exact"`): `constant`s, `parameter`s and `input`s; others
//! (outputs, calculated parameters, locals) have no defined value before initialization and
//! are refused. In `initializationMode`, `stepComplete`, `stepFailed`, `terminated` and `error`
//! every variable may be read.

use crate::machine::MachineState;
use crate::model::FmuType;
use crate::variables::{Causality, VarInfo, VarType, Variability};

const fn type_code(ty: VarType) -> u8 {
    match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    }
}

/// Lookup of variables by (base type, value reference), whatever the order of the table.
#[derive(Debug, Clone)]
pub(crate) struct VarIndex {
    vars: &'static [VarInfo],
    /// `(type code, vr, index in vars)`, sorted by `(type code, vr)`; for aliases the first
    /// table entry comes first (stable sort).
    keys: Vec<(u8, u32, usize)>,
}

impl VarIndex {
    /// Builds the index.
    pub(crate) fn new(vars: &'static [VarInfo]) -> Self {
        let mut keys: Vec<(u8, u32, usize)> = vars
            .iter()
            .enumerate()
            .map(|(i, v)| (type_code(v.ty), v.vr, i))
            .collect();
        keys.sort_by_key(|&(t, vr, _)| (t, vr));
        VarIndex { vars, keys }
    }

    fn position(&self, ty: VarType, vr: u32) -> Option<&'static VarInfo> {
        let key = (type_code(ty), vr);
        let at = self.keys.partition_point(|&(t, v, _)| (t, v) < key);
        match self.keys.get(at) {
            Some(&(t, v, i)) if (t, v) == key => Some(&self.vars[i]),
            _ => None,
        }
    }

    /// The variable of base type `ty` with value reference `vr`, or a message saying why not
    /// (unknown reference, or a variable of another type).
    pub(crate) fn find(&self, ty: VarType, vr: u32) -> Result<&'static VarInfo, String> {
        if let Some(v) = self.position(ty, vr) {
            return Ok(v);
        }
        let others: Vec<String> = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ]
        .into_iter()
        .filter(|&t| t != ty)
        .filter_map(|t| self.position(t, vr))
        .map(|v| format!("the {} variable {}", v.ty.xml_name(), v.name))
        .collect();
        if others.is_empty() {
            Err(format!(
                "unknown value reference {vr} (no {} variable has it)",
                ty.xml_name()
            ))
        } else {
            Err(format!(
                "value reference {vr} is {}, not a {}",
                others.join(" and "),
                ty.xml_name()
            ))
        }
    }
}

/// Checks a variable table once, at instantiation: bounds ordered and not NaN, Real nominal
/// finite and positive, names non-empty, parameters fixed or tunable.
pub(crate) fn validate_table(vars: &[VarInfo]) -> Result<(), String> {
    for v in vars {
        let what = format!("variable {:?} (vr {})", v.name, v.vr);
        if v.name.is_empty() {
            return Err(format!("{what} has an empty name"));
        }
        if matches!(v.ty, VarType::Real | VarType::Integer)
            && (v.min.is_nan() || v.max.is_nan() || v.min > v.max)
        {
            return Err(format!("{what} has min = {} > max = {}", v.min, v.max));
        }
        if v.ty == VarType::Real && !(v.nominal.is_finite() && v.nominal > 0.0) {
            return Err(format!(
                "{what} has nominal = {}, not a finite positive number",
                v.nominal
            ));
        }
        if matches!(
            v.causality,
            Causality::Parameter | Causality::CalculatedParameter
        ) && !matches!(v.variability, Variability::Fixed | Variability::Tunable)
        {
            return Err(format!(
                "{what} is a {} of variability {}, which must be fixed or tunable",
                v.causality.xml_name(),
                v.variability.xml_name()
            ));
        }
    }
    Ok(())
}

/// Short description for messages, e.g. `tau (fixed parameter)`.
pub(crate) fn describe(v: &VarInfo) -> String {
    if v.variability == Variability::Constant {
        format!("{} (constant)", v.name)
    } else {
        format!(
            "{} ({} {})",
            v.name,
            v.variability.xml_name(),
            v.causality.xml_name()
        )
    }
}

/// Whether `v` may be set in `state` of an instance of type `ty`; `Err` says why not.
pub(crate) fn may_set(v: &VarInfo, state: MachineState, ty: FmuType) -> Result<(), String> {
    use MachineState::{
        ContinuousTimeMode, EventMode, InitializationMode, Instantiated, StepComplete,
    };
    let allowed: &[MachineState] = match (v.causality, v.variability) {
        (_, Variability::Constant) => &[],
        (Causality::Input, Variability::Continuous) => &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            StepComplete,
        ],
        (Causality::Parameter, Variability::Tunable) | (Causality::Input, _) => {
            &[Instantiated, InitializationMode, EventMode, StepComplete]
        }
        (Causality::Parameter, _) => &[Instantiated, InitializationMode],
        _ => &[],
    };
    if allowed.contains(&state) {
        Ok(())
    } else if allowed.is_empty() {
        Err(format!("{} can never be set", describe(v)))
    } else {
        let names: Vec<&str> = allowed
            .iter()
            .filter(|s| s.exists_for(ty))
            .map(|s| s.name())
            .collect();
        Err(format!(
            "{} cannot be set in state {}, only in {}",
            describe(v),
            state.name(),
            names.join(", ")
        ))
    }
}

/// Whether `v` may be read in `state` (the function's own state rule already passed).
pub(crate) fn may_get(v: &VarInfo, state: MachineState) -> Result<(), String> {
    let exact_start = v.variability == Variability::Constant
        || matches!(v.causality, Causality::Parameter | Causality::Input);
    if state == MachineState::Instantiated && !exact_start {
        Err(format!(
            "{} has no value before fmi2EnterInitializationMode (state instantiated)",
            describe(v)
        ))
    } else {
        Ok(())
    }
}

/// How many units in the last place a Real may lie outside a declared bound and still be
/// taken as the bound (see the module documentation).
pub const BOUND_ULPS: u64 = 4;

/// Position of a finite `x` on the line of all finite doubles (adjacent doubles differ by 1,
/// `-0.0` and `0.0` are both 0).
fn ordinal(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    if bits < 0 { i64::MIN - bits } else { bits }
}

/// Number of doubles between the finite `a` and `b` (0 if equal).
fn ulps_apart(a: f64, b: f64) -> u64 {
    (i128::from(ordinal(a)) - i128::from(ordinal(b)))
        .unsigned_abs()
        .try_into()
        .unwrap_or(u64::MAX)
}

/// The value to hand to the model for `value` of `v`: `value` itself when it is finite and
/// within the declared range, the bound when it is at most [`BOUND_ULPS`] outside it; else
/// why it is refused.
pub(crate) fn check_real(v: &VarInfo, value: f64) -> Result<f64, String> {
    if !value.is_finite() {
        return Err(format!("{} = {value} is not a finite number", v.name));
    }
    for bound in [v.min, v.max] {
        let outside = if bound == v.min {
            value < bound
        } else {
            value > bound
        };
        if outside && bound.is_finite() && ulps_apart(value, bound) <= BOUND_ULPS {
            return Ok(bound);
        }
    }
    check_range(v, value, &value.to_string())?;
    Ok(value)
}

/// `value` is within the declared range of `v`.
pub(crate) fn check_integer(v: &VarInfo, value: i32) -> Result<(), String> {
    check_range(v, f64::from(value), &value.to_string())
}

fn check_range(v: &VarInfo, value: f64, shown: &str) -> Result<(), String> {
    if value < v.min || value > v.max {
        Err(format!(
            "{} = {shown} is outside its range [{}, {}]",
            v.name, v.min, v.max
        ))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Real variable with value reference 0.
    fn real(name: &'static str, causality: Causality, variability: Variability) -> VarInfo {
        VarInfo::new(name, 0, VarType::Real, causality, variability)
    }

    static UNSORTED: [VarInfo; 4] = [
        VarInfo::new(
            "b",
            7,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
        ),
        VarInfo::new(
            "a",
            2,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
        ),
        VarInfo::new(
            "n",
            2,
            VarType::Integer,
            Causality::Parameter,
            Variability::Fixed,
        ),
        VarInfo::new(
            "alias_b",
            7,
            VarType::Real,
            Causality::Local,
            Variability::Continuous,
        ),
    ];

    #[test]
    fn lookup_unsorted_sparse_and_typed() {
        let idx = VarIndex::new(&UNSORTED);
        assert_eq!(idx.find(VarType::Real, 2).unwrap().name, "a");
        assert_eq!(idx.find(VarType::Integer, 2).unwrap().name, "n");
        assert_eq!(
            idx.find(VarType::Real, 7).unwrap().name,
            "b",
            "first alias wins"
        );
        let e = idx.find(VarType::Boolean, 2).unwrap_err();
        assert!(
            e.contains("the Real variable a") && e.contains("the Integer variable n"),
            "{e}"
        );
        let e = idx.find(VarType::Real, 3).unwrap_err();
        assert!(e.contains("unknown value reference 3"), "{e}");
    }

    #[test]
    fn set_rules() {
        use MachineState::*;
        let fixed = real("p", Causality::Parameter, Variability::Fixed);
        let tunable = real("k", Causality::Parameter, Variability::Tunable);
        let input = real("u", Causality::Input, Variability::Continuous);
        let output = real("y", Causality::Output, Variability::Continuous);
        let cs = FmuType::CoSimulation;
        let me = FmuType::ModelExchange;
        assert!(may_set(&fixed, Instantiated, cs).is_ok());
        assert!(may_set(&fixed, InitializationMode, cs).is_ok());
        let e = may_set(&fixed, StepComplete, cs).unwrap_err();
        assert_eq!(
            e,
            "p (fixed parameter) cannot be set in state stepComplete, only in instantiated, \
             initializationMode"
        );
        assert!(may_set(&tunable, StepComplete, cs).is_ok());
        assert!(may_set(&input, StepComplete, cs).is_ok());
        assert!(may_set(&output, Instantiated, cs).is_err());
        // Model Exchange: eventMode like stepComplete, continuousTimeMode continuous inputs only.
        assert!(may_set(&fixed, EventMode, me).is_err());
        assert!(may_set(&tunable, EventMode, me).is_ok());
        assert!(may_set(&input, EventMode, me).is_ok());
        assert!(may_set(&input, ContinuousTimeMode, me).is_ok());
        let e = may_set(&tunable, ContinuousTimeMode, me).unwrap_err();
        assert_eq!(
            e,
            "k (tunable parameter) cannot be set in state continuousTimeMode, only in \
             instantiated, initializationMode, eventMode"
        );
        let mut discrete_input = input;
        discrete_input.variability = Variability::Discrete;
        assert!(may_set(&discrete_input, EventMode, me).is_ok());
        assert!(may_set(&discrete_input, ContinuousTimeMode, me).is_err());
        assert!(may_get(&output, Instantiated).is_err());
        assert!(may_get(&output, InitializationMode).is_ok());
        assert!(may_get(&fixed, Instantiated).is_ok());
    }

    #[test]
    fn value_checks() {
        let mut v = real("x", Causality::Input, Variability::Continuous);
        v.min = 0.0;
        v.max = 2.0;
        assert!(check_real(&v, 1.0).is_ok());
        assert_eq!(
            check_real(&v, f64::NAN).unwrap_err(),
            "x = NaN is not a finite number"
        );
        assert_eq!(
            check_real(&v, 3.5).unwrap_err(),
            "x = 3.5 is outside its range [0, 2]"
        );
        assert!(check_integer(&v, -1).is_err());
    }

    #[test]
    fn values_a_few_ulps_outside_a_bound_are_the_bound() {
        let mut v = real("p_u", Causality::Input, Variability::Continuous);
        v.min = -4e7;
        v.max = 4e7;
        // What fmpy sent for a constant 40 MPa input table: one ulp above the maximum.
        let sent: f64 = "40000000.00000001".parse().unwrap();
        assert!(sent > v.max);
        assert_eq!(check_real(&v, sent), Ok(4e7));
        assert_eq!(check_real(&v, -sent), Ok(-4e7));
        let mut x = v.max;
        for _ in 0..BOUND_ULPS {
            x = x.next_up();
        }
        assert_eq!(check_real(&v, x), Ok(4e7));
        assert!(check_real(&v, x.next_up()).is_err());
        assert_eq!(
            check_real(&v, 4.0000001e7).unwrap_err(),
            "p_u = 40000001 is outside its range [-40000000, 40000000]"
        );
        // Inside the range nothing is changed, not even next to a bound.
        assert_eq!(check_real(&v, 4e7f64.next_down()), Ok(4e7f64.next_down()));
        // Around zero the distance counts doubles across the sign.
        v.min = 0.0;
        assert_eq!(check_real(&v, -f64::from_bits(1)), Ok(0.0));
        assert!(check_real(&v, -1e-300).is_err());
    }

    #[test]
    fn table_validation() {
        let mut v = real("x", Causality::Input, Variability::Continuous);
        assert!(validate_table(&[v]).is_ok());
        v.nominal = 0.0;
        assert!(validate_table(&[v]).unwrap_err().contains("nominal"));
        v.nominal = 1.0;
        v.min = 3.0;
        v.max = 1.0;
        assert!(validate_table(&[v]).unwrap_err().contains("min"));
    }
}
