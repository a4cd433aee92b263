//! Reading `modelDescription.xml` into a [`ModelDescription`]. This step only checks what it
//! needs to build the record (well-formed XML, numbers that parse, known attribute values);
//! the rules between elements are checked in [`crate::check()`].

use roxmltree::{Document, Node};

use crate::description::{
    BaseUnit, Causality, DefaultExperiment, DisplayUnit, Initial, Interface, LogCategory,
    ModelDescription, SimpleType, Unit, Unknown, Value, VarType, Variability, Variable,
};

/// Parses the text of a `modelDescription.xml`.
///
/// Errors name the line of the offending element.
pub fn parse(text: &str) -> Result<ModelDescription, String> {
    let doc = Document::parse(text).map_err(|e| format!("malformed XML: {e}"))?;
    let p = Parser { doc: &doc };
    p.model_description(doc.root_element())
}

/// The FMI 2.0 default of `initial` for a causality and variability (standard, section 2.2.7);
/// `None` where no `initial` is defined (inputs, independent) or the combination is illegal.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (variability, causality) {
        (V::Constant, C::Output | C::Local) => Some(Initial::Exact),
        (V::Fixed | V::Tunable, C::Parameter) => Some(Initial::Exact),
        (V::Fixed | V::Tunable, C::CalculatedParameter | C::Local) => Some(Initial::Calculated),
        (V::Discrete | V::Continuous, C::Output | C::Local) => Some(Initial::Calculated),
        _ => None,
    }
}

struct Parser<'a, 'input> {
    doc: &'a Document<'input>,
}

impl<'a, 'input> Parser<'a, 'input> {
    fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    fn err(&self, node: Node, msg: impl std::fmt::Display) -> String {
        format!(
            "line {}: <{}>: {msg}",
            self.line(node),
            node.tag_name().name()
        )
    }

    fn opt_string(&self, node: Node, attr: &str) -> Option<String> {
        node.attribute(attr).map(str::to_owned)
    }

    fn required(&self, node: Node, attr: &str) -> Result<String, String> {
        node.attribute(attr)
            .map(str::to_owned)
            .ok_or_else(|| self.err(node, format!("attribute `{attr}` is missing")))
    }

    /// The required attribute `attr` as an unsigned integer; `what` names it in the message.
    fn required_unsigned<T: std::str::FromStr>(
        &self,
        node: Node,
        attr: &str,
        what: &str,
    ) -> Result<T, String> {
        let text = self.required(node, attr)?;
        text.trim()
            .parse::<T>()
            .map_err(|_| self.err(node, format!("{what} `{text}` is not an unsigned integer")))
    }

    fn opt_f64(&self, node: Node, attr: &str) -> Result<Option<f64>, String> {
        match node.attribute(attr) {
            None => Ok(None),
            Some(s) => parse_real(s)
                .map(Some)
                .ok_or_else(|| self.err(node, format!("`{attr}=\"{s}\"` is not a finite number"))),
        }
    }

    fn opt_i32(&self, node: Node, attr: &str) -> Result<Option<i32>, String> {
        match node.attribute(attr) {
            None => Ok(None),
            Some(s) => {
                s.trim().parse::<i32>().map(Some).map_err(|_| {
                    self.err(node, format!("`{attr}=\"{s}\"` is not a 32-bit integer"))
                })
            }
        }
    }

    fn children<'b>(&self, node: Node<'b, 'input>, name: &'b str) -> Vec<Node<'b, 'input>> {
        node.children()
            .filter(|c| c.is_element() && c.tag_name().name() == name)
            .collect()
    }

    fn child<'b>(&self, node: Node<'b, 'input>, name: &'b str) -> Option<Node<'b, 'input>> {
        node.children()
            .find(|c| c.is_element() && c.tag_name().name() == name)
    }

    /// `parse` of each `<item>` of the element `list`; none where the element is absent.
    fn each<'b, T>(
        &self,
        list: Option<Node<'b, 'input>>,
        item: &'b str,
        parse: impl Fn(Node<'b, 'input>) -> Result<T, String>,
    ) -> Result<Vec<T>, String> {
        list.map_or(Ok(Vec::new()), |l| {
            self.children(l, item).into_iter().map(parse).collect()
        })
    }

    fn model_description(&self, root: Node) -> Result<ModelDescription, String> {
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(self.err(root, "the root element must be <fmiModelDescription>"));
        }
        let interface = |name: &str| -> Result<Option<Interface>, String> {
            self.child(root, name)
                .map(|n| {
                    Ok(Interface {
                        model_identifier: self.required(n, "modelIdentifier")?,
                        attributes: n
                            .attributes()
                            .map(|a| (a.name().to_owned(), a.value().to_owned()))
                            .collect(),
                    })
                })
                .transpose()
        };
        let structure = self.child(root, "ModelStructure");
        let unknowns = |name: &str| -> Result<Vec<Unknown>, String> {
            let list = structure.and_then(|s| self.child(s, name));
            self.each(list, "Unknown", |u| self.unknown(u))
        };
        let type_definitions = self.child(root, "TypeDefinitions");
        let types = self.each(type_definitions, "SimpleType", |n| self.simple_type(n))?;
        let Some(model_variables) = self.child(root, "ModelVariables") else {
            return Err(self.err(root, "<ModelVariables> is missing"));
        };
        let variables = self.each(Some(model_variables), "ScalarVariable", |n| {
            self.variable(n, &types)
        })?;
        Ok(ModelDescription {
            fmi_version: self.required(root, "fmiVersion")?,
            model_name: self.required(root, "modelName")?,
            guid: self.required(root, "guid")?,
            description: self.opt_string(root, "description"),
            author: self.opt_string(root, "author"),
            version: self.opt_string(root, "version"),
            copyright: self.opt_string(root, "copyright"),
            license: self.opt_string(root, "license"),
            generation_tool: self.opt_string(root, "generationTool"),
            generation_date_and_time: self.opt_string(root, "generationDateAndTime"),
            variable_naming_convention: self
                .opt_string(root, "variableNamingConvention")
                .unwrap_or_else(|| "flat".to_owned()),
            number_of_event_indicators: match self.opt_string(root, "numberOfEventIndicators") {
                None => 0,
                Some(n) => n.parse().map_err(|_| {
                    self.err(
                        root,
                        format!("numberOfEventIndicators = {n:?} is not a count"),
                    )
                })?,
            },
            model_exchange: interface("ModelExchange")?,
            co_simulation: interface("CoSimulation")?,
            units: self.each(self.child(root, "UnitDefinitions"), "Unit", |n| {
                self.unit(n)
            })?,
            types,
            log_categories: self.each(self.child(root, "LogCategories"), "Category", |n| {
                Ok(LogCategory {
                    name: self.required(n, "name")?,
                    description: self.opt_string(n, "description"),
                })
            })?,
            default_experiment: self
                .child(root, "DefaultExperiment")
                .map(|n| {
                    Ok::<_, String>(DefaultExperiment {
                        start_time: self.opt_f64(n, "startTime")?,
                        stop_time: self.opt_f64(n, "stopTime")?,
                        tolerance: self.opt_f64(n, "tolerance")?,
                        step_size: self.opt_f64(n, "stepSize")?,
                    })
                })
                .transpose()?,
            variables,
            outputs: unknowns("Outputs")?,
            derivatives: unknowns("Derivatives")?,
            initial_unknowns: unknowns("InitialUnknowns")?,
        })
    }

    fn unit(&self, n: Node) -> Result<Unit, String> {
        let base_unit = match self.child(n, "BaseUnit") {
            None => None,
            Some(b) => {
                let mut exponents = [0; 8];
                for (e, name) in exponents.iter_mut().zip(BaseUnit::NAMES) {
                    *e = self.opt_i32(b, name)?.unwrap_or(0);
                }
                Some(BaseUnit {
                    exponents,
                    factor: self.opt_f64(b, "factor")?.unwrap_or(1.0),
                    offset: self.opt_f64(b, "offset")?.unwrap_or(0.0),
                })
            }
        };
        let display_units = self
            .children(n, "DisplayUnit")
            .into_iter()
            .map(|d| {
                Ok(DisplayUnit {
                    name: self.required(d, "name")?,
                    factor: self.opt_f64(d, "factor")?.unwrap_or(1.0),
                    offset: self.opt_f64(d, "offset")?.unwrap_or(0.0),
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(Unit {
            name: self.required(n, "name")?,
            base_unit,
            display_units,
        })
    }

    /// The single type element (`Real`, `Integer`, ...) of a `SimpleType` or `ScalarVariable`.
    fn type_element<'b>(&self, n: Node<'b, 'input>) -> Result<(VarType, Node<'b, 'input>), String> {
        let typed: Vec<_> = n
            .children()
            .filter(|c| c.is_element())
            .filter_map(|c| VarType::from_xml_name(c.tag_name().name()).map(|t| (t, c)))
            .collect();
        match typed.as_slice() {
            [one] => Ok(*one),
            [] => Err(self.err(
                n,
                "needs exactly one of <Real>, <Integer>, <Boolean>, <String>, <Enumeration>",
            )),
            _ => Err(self.err(n, "has more than one type element")),
        }
    }

    fn simple_type(&self, n: Node) -> Result<SimpleType, String> {
        let (ty, t) = self.type_element(n)?;
        Ok(SimpleType {
            name: self.required(n, "name")?,
            ty,
            description: self.opt_string(n, "description"),
            quantity: self.opt_string(t, "quantity"),
            unit: self.opt_string(t, "unit"),
            display_unit: self.opt_string(t, "displayUnit"),
            min: self.opt_f64(t, "min")?,
            max: self.opt_f64(t, "max")?,
            nominal: self.opt_f64(t, "nominal")?,
        })
    }

    fn variable(&self, n: Node, types: &[SimpleType]) -> Result<Variable, String> {
        let name = self.required(n, "name")?;
        let vr =
            self.required_unsigned(n, "valueReference", &format!("`{name}`: valueReference"))?;
        let causality = match n.attribute("causality") {
            None => Causality::Local,
            Some(s) => Causality::from_xml_name(s)
                .ok_or_else(|| self.err(n, format!("`{name}`: unknown causality `{s}`")))?,
        };
        let variability = match n.attribute("variability") {
            None => Variability::Continuous,
            Some(s) => Variability::from_xml_name(s)
                .ok_or_else(|| self.err(n, format!("`{name}`: unknown variability `{s}`")))?,
        };
        let initial_written = n.attribute("initial");
        let initial = match initial_written {
            None => default_initial(causality, variability),
            Some(s) => Some(
                Initial::from_xml_name(s)
                    .ok_or_else(|| self.err(n, format!("`{name}`: unknown initial `{s}`")))?,
            ),
        };
        let (ty, t) = self
            .type_element(n)
            .map_err(|e| format!("{e} (variable `{name}`)"))?;
        let declared_type = self.opt_string(t, "declaredType");
        let base = declared_type
            .as_deref()
            .and_then(|d| types.iter().find(|s| s.name == d));
        let start = match t.attribute("start") {
            None => None,
            Some(s) => Some(parse_value(ty, s).ok_or_else(|| {
                self.err(
                    t,
                    format!("`{name}`: start `{s}` is not a valid {}", ty.xml_name()),
                )
            })?),
        };
        let inherit = |own: Option<String>, f: fn(&SimpleType) -> Option<String>| {
            own.or_else(|| base.and_then(f))
        };
        Ok(Variable {
            description: self.opt_string(n, "description"),
            causality,
            variability,
            initial,
            initial_written: initial_written.is_some(),
            ty,
            quantity: inherit(self.opt_string(t, "quantity"), |s| s.quantity.clone()),
            unit: inherit(self.opt_string(t, "unit"), |s| s.unit.clone()),
            display_unit: inherit(self.opt_string(t, "displayUnit"), |s| {
                s.display_unit.clone()
            }),
            declared_type,
            start,
            min: self.opt_f64(t, "min")?.or(base.and_then(|s| s.min)),
            max: self.opt_f64(t, "max")?.or(base.and_then(|s| s.max)),
            nominal: self.opt_f64(t, "nominal")?.or(base.and_then(|s| s.nominal)),
            derivative: self
                .opt_i32(t, "derivative")?
                .map(|d| usize::try_from(d).map_err(|_| self.err(t, "negative `derivative`")))
                .transpose()?,
            line: self.line(n),
            name,
            vr,
        })
    }

    fn unknown(&self, u: Node) -> Result<Unknown, String> {
        let index = self.required_unsigned(u, "index", "index")?;
        let dependencies = match u.attribute("dependencies") {
            None => None,
            Some(s) => Some(
                s.split_whitespace()
                    .map(|i| i.parse::<usize>())
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|_| {
                        self.err(u, format!("dependencies `{s}` is not a list of indices"))
                    })?,
            ),
        };
        let dependencies_kind = u
            .attribute("dependenciesKind")
            .map(|s| s.split_whitespace().map(str::to_owned).collect());
        Ok(Unknown {
            index,
            dependencies,
            dependencies_kind,
            line: self.line(u),
        })
    }
}

/// Parses an `xs:double` that must be finite.
fn parse_real(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Parses a start value of a base type.
fn parse_value(ty: VarType, s: &str) -> Option<Value> {
    let s_trim = s.trim();
    Some(match ty {
        VarType::Real => Value::Real(parse_real(s_trim)?),
        VarType::Integer | VarType::Enumeration => Value::Integer(s_trim.parse().ok()?),
        VarType::Boolean => Value::Boolean(match s_trim {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return None,
        }),
        VarType::String => Value::String(s.to_owned()),
    })
}
