//! The rules of FMI 2.0 (and of this project) that hold between the parts of a model
//! description: unique names and value references, legal causality/variability/initial,
//! required start values, declared types and units, a complete `<ModelStructure>`, and a
//! content-derived GUID. Every problem is reported, not only the first.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::description::{Causality, Initial, ModelDescription, Unknown, VarType, Variability};
use crate::guid::content_guid;

/// The command that rewrites the `guid` attribute to the content GUID.
pub const UPDATE_GUID_COMMAND: &str = "cargo run -p fmu-pack -- update-guid";

/// Checks a parsed model description against the text it was parsed from (for the GUID).
///
/// Returns all problems found, one line each, prefixed with the XML line where known.
pub fn check(md: &ModelDescription, xml_text: &str) -> Result<(), Vec<String>> {
    let mut c = Checker {
        md,
        problems: Vec::new(),
    };
    c.header(xml_text);
    c.units_and_types();
    c.variables();
    c.model_structure();
    if c.problems.is_empty() {
        Ok(())
    } else {
        Err(c.problems)
    }
}

struct Checker<'a> {
    md: &'a ModelDescription,
    problems: Vec<String>,
}

impl Checker<'_> {
    fn push(&mut self, line: Option<u32>, msg: impl Into<String>) {
        let msg = msg.into();
        self.problems.push(match line {
            Some(l) => format!("line {l}: {msg}"),
            None => msg,
        });
    }

    fn header(&mut self, xml_text: &str) {
        let md = self.md;
        if md.fmi_version != "2.0" {
            self.push(
                None,
                format!("fmiVersion is `{}`, expected `2.0`", md.fmi_version),
            );
        }
        if !matches!(
            md.variable_naming_convention.as_str(),
            "flat" | "structured"
        ) {
            self.push(
                None,
                format!(
                    "variableNamingConvention `{}` is neither `flat` nor `structured`",
                    md.variable_naming_convention
                ),
            );
        }
        if md.co_simulation.is_none() && md.model_exchange.is_none() {
            self.push(
                None,
                "neither <CoSimulation> nor <ModelExchange> is present",
            );
        }
        for i in [&md.co_simulation, &md.model_exchange]
            .into_iter()
            .flatten()
        {
            if !is_c_identifier(&i.model_identifier) {
                self.push(
                    None,
                    format!(
                        "modelIdentifier `{}` is not a valid C identifier",
                        i.model_identifier
                    ),
                );
            }
        }
        if let Some(t) = &md.generation_date_and_time
            && !is_xs_date_time(t)
        {
            self.push(
                None,
                format!(
                    "generationDateAndTime `{t}` is not an xs:dateTime (e.g. 2024-01-31T12:00:00Z)"
                ),
            );
        }
        let mut seen = HashSet::new();
        for c in &md.log_categories {
            if !seen.insert(c.name.as_str()) {
                self.push(None, format!("log category `{}` is defined twice", c.name));
            }
        }
        let expected = content_guid(xml_text);
        if md.guid != expected {
            self.push(
                None,
                format!(
                    "guid is `{}` but the content GUID is `{expected}`: the file changed since the guid \
                     was last set; run `{UPDATE_GUID_COMMAND}` (from the workspace root) to fix it",
                    md.guid
                ),
            );
        }
    }

    fn units_and_types(&mut self) {
        let md = self.md;
        let mut units = HashSet::new();
        for u in &md.units {
            if !units.insert(u.name.as_str()) {
                self.push(None, format!("unit `{}` is defined twice", u.name));
            }
            let mut du = HashSet::new();
            for d in &u.display_units {
                if !du.insert(d.name.as_str()) {
                    self.push(
                        None,
                        format!(
                            "display unit `{}` of unit `{}` is defined twice",
                            d.name, u.name
                        ),
                    );
                }
                if d.factor == 0.0 {
                    self.push(None, format!("display unit `{}` has factor 0", d.name));
                }
            }
        }
        let mut types = HashSet::new();
        for t in &md.types {
            if !types.insert(t.name.as_str()) {
                self.push(None, format!("type `{}` is defined twice", t.name));
            }
            self.unit_ref(
                None,
                &format!("type `{}`", t.name),
                t.unit.as_deref(),
                t.display_unit.as_deref(),
            );
        }
    }

    /// Checks that a unit and display unit are declared in `<UnitDefinitions>`.
    fn unit_ref(
        &mut self,
        line: Option<u32>,
        what: &str,
        unit: Option<&str>,
        display: Option<&str>,
    ) {
        match (unit, display) {
            (None, Some(d)) => {
                self.push(line, format!("{what} has displayUnit `{d}` but no unit"));
            }
            (Some(u), d) => match self.md.unit(u) {
                None => self.push(
                    line,
                    format!("{what}: unit `{u}` is not declared in <UnitDefinitions>"),
                ),
                Some(unit) => {
                    if let Some(d) = d
                        && !unit.display_units.iter().any(|x| x.name == d)
                    {
                        self.push(
                            line,
                            format!("{what}: display unit `{d}` is not declared under unit `{u}`"),
                        );
                    }
                }
            },
            (None, None) => {}
        }
    }

    fn variables(&mut self) {
        let md = self.md;
        let mut names: HashMap<&str, u32> = HashMap::new();
        let mut vrs: HashMap<u32, &str> = HashMap::new();
        for v in &md.variables {
            let line = Some(v.line);
            let who = format!("variable `{}`", v.name);
            if v.name.is_empty() {
                self.push(line, "a variable has an empty name");
            }
            if let Some(first) = names.insert(&v.name, v.line) {
                self.push(line, format!("{who} is also defined on line {first}"));
            }
            if let Some(other) = vrs.insert(v.vr, &v.name) {
                self.push(
                    line,
                    format!(
                        "{who} has valueReference {} like `{other}` (value references must be unique, \
                         no aliases)",
                        v.vr
                    ),
                );
            }
            if !legal_causality_variability(v.causality, v.variability) {
                self.push(
                    line,
                    format!(
                        "{who}: causality=\"{}\" with variability=\"{}\" is not allowed",
                        v.causality.xml_name(),
                        v.variability.xml_name()
                    ),
                );
            } else if v.initial_written && !legal_initial(v.causality, v.variability, v.initial) {
                self.push(
                    line,
                    format!(
                        "{who}: initial=\"{}\" is not allowed with causality=\"{}\" and variability=\"{}\"",
                        v.initial.map_or("", Initial::xml_name),
                        v.causality.xml_name(),
                        v.variability.xml_name()
                    ),
                );
            }
            if v.variability == Variability::Continuous && v.ty != VarType::Real {
                self.push(
                    line,
                    format!("{who} is {} and cannot be continuous", v.ty.xml_name()),
                );
            }
            match &v.declared_type {
                None if v.ty == VarType::Enumeration => {
                    self.push(line, format!("{who}: an Enumeration needs a declaredType"));
                }
                None => {}
                Some(d) => match md.types.iter().find(|t| &t.name == d) {
                    None => self.push(
                        line,
                        format!("{who}: declaredType `{d}` is not in <TypeDefinitions>"),
                    ),
                    Some(t) if t.ty != v.ty => self.push(
                        line,
                        format!(
                            "{who} is {} but its declaredType `{d}` is {}",
                            v.ty.xml_name(),
                            t.ty.xml_name()
                        ),
                    ),
                    Some(_) => {}
                },
            }
            self.unit_ref(line, &who, v.unit.as_deref(), v.display_unit.as_deref());
            let needs_start = matches!(v.initial, Some(Initial::Exact | Initial::Approx))
                || v.causality == Causality::Input;
            let forbids_start =
                v.initial == Some(Initial::Calculated) || v.causality == Causality::Independent;
            match (&v.start, needs_start, forbids_start) {
                (None, true, _) => self.push(line, format!("{who} needs a start value")),
                (Some(_), _, true) => self.push(
                    line,
                    format!(
                        "{who} must not have a start value (initial=\"calculated\" or independent)"
                    ),
                ),
                _ => {}
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max)
                && lo > hi
            {
                self.push(line, format!("{who}: min {lo} is above max {hi}"));
            }
            if let Some(start) = v.start.as_ref().and_then(start_as_f64)
                && (v.min.is_some_and(|lo| start < lo) || v.max.is_some_and(|hi| start > hi))
            {
                self.push(
                    line,
                    format!(
                        "{who}: start {start} is outside [{}, {}]",
                        v.min.unwrap_or(f64::NEG_INFINITY),
                        v.max.unwrap_or(f64::INFINITY)
                    ),
                );
            }
            if v.nominal.is_some_and(|n| n <= 0.0) {
                self.push(line, format!("{who}: nominal must be positive"));
            }
            if v.ty != VarType::Real && (v.unit.is_some() || v.nominal.is_some()) {
                self.push(
                    line,
                    format!("{who}: only Real variables have unit and nominal"),
                );
            }
        }
    }

    fn model_structure(&mut self) {
        let md = self.md;
        // Outputs: exactly the outputs, ascending, each once.
        let listed = self.unknown_list("Outputs", &md.outputs);
        let expected: BTreeSet<usize> = md
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect();
        for i in expected.difference(&listed) {
            let v = &md.variables[i - 1];
            self.push(
                Some(v.line),
                format!(
                    "output `{}` (index {i}) is missing from <ModelStructure><Outputs>",
                    v.name
                ),
            );
        }
        for u in &md.outputs {
            if let Some(v) = md.variable_at(u.index)
                && v.causality != Causality::Output
            {
                self.push(
                    Some(u.line),
                    format!(
                        "<Outputs> lists `{}` (index {}), which is not an output",
                        v.name, u.index
                    ),
                );
            }
        }
        // Dependencies of outputs refer to knowns: inputs (and, with Model Exchange, states).
        let has_states = !md.derivatives.is_empty();
        for u in &md.outputs {
            for &d in u.dependencies.iter().flatten() {
                if let Some(v) = md.variable_at(d)
                    && v.causality != Causality::Input
                    && !(has_states && v.variability == Variability::Continuous)
                {
                    self.push(
                        Some(u.line),
                        format!(
                            "output index {} depends on `{}` (index {d}), which is not an input",
                            u.index, v.name
                        ),
                    );
                }
            }
        }
        self.unknown_list("Derivatives", &md.derivatives);
        // InitialUnknowns: the set the standard prescribes (section 3.4.1 / 4.4.1).
        let listed = self.unknown_list("InitialUnknowns", &md.initial_unknowns);
        let calc = |i: usize| {
            md.variable_at(i)
                .is_some_and(|v| matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
        };
        let mut expected: BTreeSet<usize> = md
            .variables
            .iter()
            .enumerate()
            .filter(|(i, v)| {
                (v.causality == Causality::Output && calc(i + 1))
                    || v.causality == Causality::CalculatedParameter
            })
            .map(|(i, _)| i + 1)
            .collect();
        for d in &md.derivatives {
            if calc(d.index) {
                expected.insert(d.index);
            }
            if let Some(s) = md.variable_at(d.index).and_then(|v| v.derivative)
                && calc(s)
            {
                expected.insert(s);
            }
        }
        let name = |i: &usize| {
            md.variable_at(*i)
                .map_or_else(|| format!("#{i}"), |v| v.name.clone())
        };
        let missing: Vec<String> = expected.difference(&listed).map(name).collect();
        let extra: Vec<String> = listed.difference(&expected).map(name).collect();
        if !missing.is_empty() {
            self.push(
                None,
                format!("<InitialUnknowns> lacks {}", missing.join(", ")),
            );
        }
        if !extra.is_empty() {
            self.push(
                None,
                format!(
                    "<InitialUnknowns> must not list {} (only outputs with initial approx/calculated, \
                     calculated parameters, and states/derivatives with initial approx/calculated)",
                    extra.join(", ")
                ),
            );
        }
    }

    /// Checks one `<Unknown>` list (indices valid, ascending, unique; dependencies well formed)
    /// and returns the set of indices it lists.
    fn unknown_list(&mut self, list: &str, unknowns: &[Unknown]) -> BTreeSet<usize> {
        let n = self.md.variables.len();
        let mut set = BTreeSet::new();
        let mut last = 0;
        for u in unknowns {
            let line = Some(u.line);
            if u.index == 0 || u.index > n {
                self.push(
                    line,
                    format!("<{list}>: index {} is not a variable (1..={n})", u.index),
                );
            } else if u.index <= last {
                self.push(
                    line,
                    format!(
                        "<{list}>: index {} is repeated or out of ascending order",
                        u.index
                    ),
                );
            }
            last = last.max(u.index);
            set.insert(u.index);
            if let Some(deps) = &u.dependencies {
                let mut prev = 0;
                for &d in deps {
                    if d == 0 || d > n {
                        self.push(line, format!("<{list}>: dependency {d} is not a variable"));
                    } else if d <= prev {
                        self.push(
                            line,
                            format!("<{list}>: dependencies must be ascending and unique ({d})"),
                        );
                    }
                    prev = d;
                }
            }
            match (&u.dependencies, &u.dependencies_kind) {
                (None, Some(_)) => self.push(
                    line,
                    format!("<{list}>: dependenciesKind without dependencies"),
                ),
                (Some(d), Some(k)) if d.len() != k.len() => self.push(
                    line,
                    format!(
                        "<{list}>: {} dependencies but {} dependenciesKind",
                        d.len(),
                        k.len()
                    ),
                ),
                _ => {}
            }
            for k in u.dependencies_kind.iter().flatten() {
                if !matches!(
                    k.as_str(),
                    "dependent" | "constant" | "fixed" | "tunable" | "discrete"
                ) {
                    self.push(line, format!("<{list}>: unknown dependenciesKind `{k}`"));
                }
            }
        }
        set
    }
}

/// FMI 2.0 table of legal causality/variability combinations.
fn legal_causality_variability(c: Causality, v: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match v {
        V::Constant => matches!(c, C::Output | C::Local),
        V::Fixed | V::Tunable => matches!(c, C::Parameter | C::CalculatedParameter | C::Local),
        V::Discrete => matches!(c, C::Input | C::Output | C::Local),
        V::Continuous => matches!(c, C::Input | C::Output | C::Local | C::Independent),
    }
}

/// FMI 2.0 table of the `initial` values allowed for a (legal) causality/variability pair.
fn legal_initial(c: Causality, v: Variability, i: Option<Initial>) -> bool {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (c, v) {
        (C::Input | C::Independent, _) => i.is_none(),
        (_, V::Constant) | (C::Parameter, _) => i == Some(I::Exact),
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => {
            matches!(i, Some(I::Approx | I::Calculated))
        }
        _ => i.is_some(),
    }
}

fn start_as_f64(v: &crate::description::Value) -> Option<f64> {
    match v {
        crate::description::Value::Real(x) => Some(*x),
        crate::description::Value::Integer(i) => Some(f64::from(*i)),
        _ => None,
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

/// `YYYY-MM-DDThh:mm:ss[.fff][Z|(+|-)hh:mm]`.
fn is_xs_date_time(s: &str) -> bool {
    let b = s.as_bytes();
    let digits =
        |r: std::ops::Range<usize>| b.get(r).is_some_and(|x| x.iter().all(u8::is_ascii_digit));
    if b.len() < 19
        || !digits(0..4)
        || b[4] != b'-'
        || !digits(5..7)
        || b[7] != b'-'
        || !digits(8..10)
        || b[10] != b'T'
        || !digits(11..13)
        || b[13] != b':'
        || !digits(14..16)
        || b[16] != b':'
        || !digits(17..19)
    {
        return false;
    }
    let mut rest = &s[19..];
    if let Some(frac) = rest.strip_prefix('.') {
        let n = frac.bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 {
            return false;
        }
        rest = &frac[n..];
    }
    match rest.as_bytes() {
        [] | [b'Z'] => true,
        [b'+' | b'-', h1, h2, b':', m1, m2] => [h1, h2, m1, m2].iter().all(|c| c.is_ascii_digit()),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn date_time_forms() {
        assert!(is_xs_date_time("2024-01-31T12:00:00Z"));
        assert!(is_xs_date_time("2024-01-31T12:00:00.125+01:00"));
        assert!(is_xs_date_time("2024-01-31T12:00:00"));
        assert!(!is_xs_date_time("2024-01-31 12:00:00Z"));
        assert!(!is_xs_date_time("yesterday"));
    }

    #[test]
    fn initial_rules() {
        use Causality as C;
        use Variability as V;
        assert!(legal_initial(C::Parameter, V::Fixed, Some(Initial::Exact)));
        assert!(!legal_initial(
            C::Parameter,
            V::Fixed,
            Some(Initial::Calculated)
        ));
        assert!(!legal_initial(
            C::Input,
            V::Continuous,
            Some(Initial::Exact)
        ));
        assert!(legal_initial(
            C::Output,
            V::Continuous,
            Some(Initial::Calculated)
        ));
        assert!(!legal_causality_variability(C::Parameter, V::Continuous));
        assert!(!legal_causality_variability(C::Output, V::Fixed));
    }
}
