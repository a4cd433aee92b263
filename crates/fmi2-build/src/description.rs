//! The parsed content of an FMI 2.0 `modelDescription.xml`: the part of the standard this
//! project uses, with the attributes a variable inherits from its `declaredType` already
//! resolved, so that code generation and documentation read one flat record per variable.

use std::fmt;

/// FMI 2.0 base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum VarType {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
    /// `<Enumeration>`.
    Enumeration,
}

impl VarType {
    /// The element name in the XML (`Real`, `Integer`, ...).
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        }
    }

    /// Parses an element name; `None` for anything that is not a base type.
    pub fn from_xml_name(name: &str) -> Option<Self> {
        Some(match name {
            "Real" => VarType::Real,
            "Integer" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            "Enumeration" => VarType::Enumeration,
            _ => return None,
        })
    }
}

// The causality and variability attributes are the runtime's own enums, so that the generated
// tables and the checks of the FMI layer speak the same words.
pub use hybrid_model::{Causality, Variability};

/// FMI 2.0 `initial` attribute. Inputs and the independent variable have none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Initial {
    /// `exact`: the start value is the initial value.
    Exact,
    /// `approx`: the start value is an iteration start.
    Approx,
    /// `calculated`: computed by the FMU during initialization; no start value.
    Calculated,
}

impl Initial {
    /// The attribute value in the XML.
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }

    /// Parses an attribute value.
    pub fn from_xml_name(name: &str) -> Option<Self> {
        Some(match name {
            "exact" => Initial::Exact,
            "approx" => Initial::Approx,
            "calculated" => Initial::Calculated,
            _ => return None,
        })
    }
}

/// A typed start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Real (always finite).
    Real(f64),
    /// Integer or enumeration item value.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
}

impl fmt::Display for Value {
    /// Writes the value the way the XML spells it (`true`, `42`, shortest round-trip real).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{b}"),
            Value::String(s) => f.write_str(s),
        }
    }
}

/// One `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// Unit name, e.g. `Pa`.
    pub name: String,
    /// Exponents of the SI base units (`kg m s A K mol cd rad`) and factor/offset, if given.
    pub base_unit: Option<BaseUnit>,
    /// The unit's display units.
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: `value_SI = factor * value_unit + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseUnit {
    /// Exponents in the order of [`BaseUnit::NAMES`].
    pub exponents: [i32; 8],
    /// Factor to the SI base units.
    pub factor: f64,
    /// Offset to the SI base units.
    pub offset: f64,
}

impl BaseUnit {
    /// Attribute names of the exponents, in the order of [`BaseUnit::exponents`].
    pub const NAMES: [&'static str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
}

/// `<DisplayUnit>`: `value_display = factor * value_unit + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    /// Display unit name, e.g. `MPa`.
    pub name: String,
    /// Factor from the unit to the display unit.
    pub factor: f64,
    /// Offset from the unit to the display unit.
    pub offset: f64,
}

impl DisplayUnit {
    /// Converts a value in the unit into this display unit.
    pub fn from_unit(&self, value: f64) -> f64 {
        self.factor * value + self.offset
    }
}

/// One `<SimpleType>` of `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    /// Type name, referenced by a variable's `declaredType`.
    pub name: String,
    /// Base type.
    pub ty: VarType,
    /// Description.
    pub description: Option<String>,
    /// Physical quantity.
    pub quantity: Option<String>,
    /// Unit (Real).
    pub unit: Option<String>,
    /// Default display unit (Real).
    pub display_unit: Option<String>,
    /// Minimum (Real, Integer, Enumeration).
    pub min: Option<f64>,
    /// Maximum (Real, Integer, Enumeration).
    pub max: Option<f64>,
    /// Nominal value (Real).
    pub nominal: Option<f64>,
}

/// One `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    /// Category name passed to `fmi2SetDebugLogging`.
    pub name: String,
    /// What the category reports.
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: Option<f64>,
    /// Stop time, s.
    pub stop_time: Option<f64>,
    /// Relative tolerance.
    pub tolerance: Option<f64>,
    /// Communication step size, s.
    pub step_size: Option<f64>,
}

/// `<ModelExchange>` or `<CoSimulation>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Interface {
    /// `modelIdentifier`: the name of the shared library and the prefix of its functions.
    pub model_identifier: String,
    /// Every attribute as written (capability flags included), in document order.
    pub attributes: Vec<(String, String)>,
}

impl Interface {
    /// The value of one attribute, if written.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// One `<Unknown>` of `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// 1-based index of the variable in `<ModelVariables>`.
    pub index: usize,
    /// 1-based indices of the knowns it depends on; `None`: all knowns.
    pub dependencies: Option<Vec<usize>>,
    /// Kind of each dependency (`dependent`, `constant`, ...), if given.
    pub dependencies_kind: Option<Vec<String>>,
    /// Line in the XML, for messages.
    pub line: u32,
}

/// One `<ScalarVariable>`, with the attributes of its `declaredType` folded in.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `pc.D1`.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Description.
    pub description: Option<String>,
    /// Causality (default `local`).
    pub causality: Causality,
    /// Variability (default `continuous`).
    pub variability: Variability,
    /// Effective `initial`: as written, else the standard's default for the causality and
    /// variability; `None` where the standard allows none (inputs, independent).
    pub initial: Option<Initial>,
    /// Whether `initial` was written in the XML.
    pub initial_written: bool,
    /// Base type.
    pub ty: VarType,
    /// `declaredType`, if any.
    pub declared_type: Option<String>,
    /// Quantity (own, else the declared type's).
    pub quantity: Option<String>,
    /// Unit (own, else the declared type's).
    pub unit: Option<String>,
    /// Display unit (own, else the declared type's).
    pub display_unit: Option<String>,
    /// Start value.
    pub start: Option<Value>,
    /// Minimum (own, else the declared type's).
    pub min: Option<f64>,
    /// Maximum (own, else the declared type's).
    pub max: Option<f64>,
    /// Nominal (own, else the declared type's).
    pub nominal: Option<f64>,
    /// `derivative` (Real): 1-based index of the state this variable is the derivative of.
    pub derivative: Option<usize>,
    /// Line in the XML, for messages.
    pub line: u32,
}

/// The whole model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion`.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version`.
    pub version: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`.
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (default `flat`).
    pub variable_naming_convention: String,
    /// `numberOfEventIndicators` (default 0).
    pub number_of_event_indicators: usize,
    /// `<ModelExchange>`, if present.
    pub model_exchange: Option<Interface>,
    /// `<CoSimulation>`, if present.
    pub co_simulation: Option<Interface>,
    /// `<UnitDefinitions>`.
    pub units: Vec<Unit>,
    /// `<TypeDefinitions>`.
    pub types: Vec<SimpleType>,
    /// `<LogCategories>`.
    pub log_categories: Vec<LogCategory>,
    /// `<DefaultExperiment>`, if present.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`, in document order (index `i` is ScalarVariable index `i + 1`).
    pub variables: Vec<Variable>,
    /// `<ModelStructure><Outputs>`.
    pub outputs: Vec<Unknown>,
    /// `<ModelStructure><Derivatives>`.
    pub derivatives: Vec<Unknown>,
    /// `<ModelStructure><InitialUnknowns>`.
    pub initial_unknowns: Vec<Unknown>,
}

impl ModelDescription {
    /// The model identifier: Co-Simulation's, else Model Exchange's.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .or(self.model_exchange.as_ref())
            .map(|i| i.model_identifier.as_str())
    }

    /// The variable with a 1-based ScalarVariable index, as used by `<ModelStructure>`.
    pub fn variable_at(&self, index: usize) -> Option<&Variable> {
        index.checked_sub(1).and_then(|i| self.variables.get(i))
    }

    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The unit definition with this name.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The display unit of a variable (its own, else its type's), resolved in
    /// `<UnitDefinitions>`; `None` if it has none or it is not defined.
    pub fn display_unit_of(&self, var: &Variable) -> Option<&DisplayUnit> {
        let unit = self.unit(var.unit.as_deref()?)?;
        let name = var.display_unit.as_deref()?;
        unit.display_units.iter().find(|d| d.name == name)
    }

    /// The continuous states in the order of `<Derivatives>` (else of the derivative
    /// variables in `<ModelVariables>`): `(state, derivative)` variables.
    pub fn states(&self) -> Vec<(&Variable, &Variable)> {
        let ders: Vec<&Variable> = if self.derivatives.is_empty() {
            self.variables
                .iter()
                .filter(|v| v.derivative.is_some())
                .collect()
        } else {
            self.derivatives
                .iter()
                .filter_map(|u| self.variable_at(u.index))
                .collect()
        };
        ders.into_iter()
            .filter_map(|d| Some((self.variable_at(d.derivative?)?, d)))
            .collect()
    }

    /// Whether `var` is a continuous state or the derivative of one.
    pub fn is_state_or_derivative(&self, var: &Variable) -> bool {
        var.derivative.is_some() || self.states().iter().any(|(s, _)| s.name == var.name)
    }

    /// The variables sorted by value reference.
    pub fn variables_by_vr(&self) -> Vec<&Variable> {
        let mut v: Vec<&Variable> = self.variables.iter().collect();
        v.sort_by_key(|v| v.vr);
        v
    }

    /// Names of the knowns an output depends on according to `<ModelStructure><Outputs>`:
    /// `None` if the output is not listed or its `dependencies` are absent (all knowns).
    pub fn output_dependencies(&self, var: &Variable) -> Option<Vec<&str>> {
        let index = self.variables.iter().position(|v| v.name == var.name)? + 1;
        let unknown = self.outputs.iter().find(|u| u.index == index)?;
        let deps = unknown.dependencies.as_ref()?;
        Some(
            deps.iter()
                .filter_map(|&i| self.variable_at(i).map(|v| v.name.as_str()))
                .collect(),
        )
    }
}
