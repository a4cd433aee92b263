//! Static description of an FMU's variables, as generated from `modelDescription.xml` by
//! `fmi2-build`. The generic layer uses it for argument checks (unknown value reference, wrong
//! type, causality and variability rules of the FMI 2.0 state machine, NaN, min/max).

/// FMI 2.0 base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl VarType {
    /// The element name in the XML (`Real`, `Integer`, ...).
    pub const fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// FMI 2.0 `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Causality {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local` (the default).
    Local,
    /// `independent`.
    Independent,
}

impl Causality {
    /// The attribute value in the XML.
    pub const fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }

    /// Parses an attribute value.
    pub fn from_xml_name(name: &str) -> Option<Self> {
        [
            Causality::Parameter,
            Causality::CalculatedParameter,
            Causality::Input,
            Causality::Output,
            Causality::Local,
            Causality::Independent,
        ]
        .into_iter()
        .find(|c| c.xml_name() == name)
    }
}

/// FMI 2.0 `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Variability {
    /// `constant`.
    Constant,
    /// `fixed`.
    Fixed,
    /// `tunable`.
    Tunable,
    /// `discrete`.
    Discrete,
    /// `continuous` (the default).
    Continuous,
}

impl Variability {
    /// The attribute value in the XML.
    pub const fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }

    /// Parses an attribute value.
    pub fn from_xml_name(name: &str) -> Option<Self> {
        [
            Variability::Constant,
            Variability::Fixed,
            Variability::Tunable,
            Variability::Discrete,
            Variability::Continuous,
        ]
        .into_iter()
        .find(|v| v.xml_name() == name)
    }
}

/// One scalar variable of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarInfo {
    /// Structured name, e.g. `pc.D1`.
    pub name: &'static str,
    /// Value reference.
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Declared `min` (Real and Integer), `f64::NEG_INFINITY` when absent.
    pub min: f64,
    /// Declared `max` (Real and Integer), `f64::INFINITY` when absent.
    pub max: f64,
    /// Declared `nominal` (Real), 1.0 when absent; sets finite-difference increments.
    pub nominal: f64,
    /// Unit name (Real), empty when absent.
    pub unit: &'static str,
}

impl VarInfo {
    /// A variable with no `min`, `max`, `nominal` or unit declared (the defaults the XML
    /// implies).
    pub const fn new(
        name: &'static str,
        vr: u32,
        ty: VarType,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        VarInfo {
            name,
            vr,
            ty,
            causality,
            variability,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            nominal: 1.0,
            unit: "",
        }
    }
}

/// A continuous state as Model Exchange sees it: the variable that holds it and the variable
/// that holds its time derivative (`der(...)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateVar {
    /// Value reference of the state variable.
    pub state: u32,
    /// Value reference of its derivative.
    pub derivative: u32,
}

/// The facts of `modelDescription.xml` that the model and the layer need; `fmi2-build`
/// generates it as `DESCRIPTION`.
#[derive(Debug, Clone, Copy)]
pub struct Description {
    /// `modelIdentifier`.
    pub model_identifier: &'static str,
    /// `guid`.
    pub guid: &'static str,
    /// Every scalar variable, sorted by value reference.
    pub variables: &'static [VarInfo],
    /// `<LogCategories>`, in the order of the XML.
    pub log_categories: &'static [&'static str],
    /// The continuous states in the order of `<Derivatives>`: the model's `N` states, then
    /// its quadratures.
    pub states: &'static [StateVar],
    /// `numberOfEventIndicators`.
    pub event_indicators: usize,
    /// Whether the description declares `<ModelExchange>`.
    pub model_exchange: bool,
    /// Whether the description declares `<CoSimulation>`.
    pub co_simulation: bool,
}

impl Description {
    /// The declared variable with value reference `vr` and type Real, if any.
    pub fn real(&self, vr: u32) -> Option<&'static VarInfo> {
        self.variables
            .iter()
            .find(|v| v.vr == vr && v.ty == VarType::Real)
    }
}
