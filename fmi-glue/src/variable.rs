//! The variable table: the single description of every FMU variable. The C API dispatches
//! get/set through it and the packager turns the same table into `modelDescription.xml`.
//!
//! A variable's value reference is its position in the table (so lookup is an index and no
//! second numbering can drift); its start value, where the FMI rules require one, is read
//! through its getter from the model's default instance.

/// `causality` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before initialization (or at communication points if tunable).
    Parameter,
    /// Computed from parameters at initialization.
    CalculatedParameter,
    /// Set by the master at communication points.
    Input,
    /// Computed by the FMU.
    Output,
    /// Internal, exposed for inspection.
    Local,
}

impl Causality {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// `variability` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May change at communication points (parameters only).
    Tunable,
    /// Changes only at communication points or events.
    Discrete,
    /// Changes continuously in time (Real only).
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess for an iteration.
    Approx,
    /// Computed at initialization; no start value.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One item of an enumeration type (`<Item name value description/>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumItem {
    /// Item name.
    pub name: &'static str,
    /// Integer value.
    pub value: i32,
    /// Description.
    pub description: &'static str,
}

/// An enumeration type (`<SimpleType><Enumeration>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumerationType {
    /// Type name (must differ from every variable name).
    pub name: &'static str,
    /// Type description.
    pub description: &'static str,
    /// The items.
    pub items: &'static [EnumItem],
}

impl EnumerationType {
    /// Whether `value` names an item.
    pub fn contains(&self, value: i32) -> bool {
        self.items.iter().any(|i| i.value == value)
    }
}

/// Base type of a variable plus its getter and (if settable) setter.
pub enum Access<M> {
    /// `<Real>`.
    Real {
        /// Reads the value.
        get: fn(&M) -> f64,
        /// Writes the value (the glue has already rejected NaN and ±inf).
        set: Option<fn(&mut M, f64)>,
    },
    /// `<Integer>`.
    Integer {
        /// Reads the value.
        get: fn(&M) -> i32,
        /// Writes the value (the glue has already checked min/max).
        set: Option<fn(&mut M, i32)>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Reads the value.
        get: fn(&M) -> bool,
        /// Writes the value.
        set: Option<fn(&mut M, bool)>,
    },
    /// `<String>`.
    String {
        /// Reads the value.
        get: fn(&M) -> &str,
        /// Writes the value (the glue copies the C string first).
        set: Option<fn(&mut M, &str)>,
    },
    /// `<Enumeration declaredType=…>`, read and written through `fmi2Get/SetInteger`.
    Enumeration {
        /// The declared type.
        ty: &'static EnumerationType,
        /// Reads the item value.
        get: fn(&M) -> i32,
        /// Writes the item value (the glue has already checked it names an item).
        set: Option<fn(&mut M, i32)>,
    },
}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Access<M> {}

/// FMI base type, as seen by `fmi2Get/Set<Type>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real
    Real,
    /// fmi2Integer (also Enumeration)
    Integer,
    /// fmi2Boolean
    Boolean,
    /// fmi2String
    String,
}

impl BaseType {
    /// Name used in log messages.
    pub const fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl<M> Access<M> {
    /// The C-API base type through which the variable is accessed.
    pub const fn base_type(&self) -> BaseType {
        match self {
            Access::Real { .. } => BaseType::Real,
            Access::Integer { .. } | Access::Enumeration { .. } => BaseType::Integer,
            Access::Boolean { .. } => BaseType::Boolean,
            Access::String { .. } => BaseType::String,
        }
    }

    /// The XML element name of the type.
    pub const fn element_name(&self) -> &'static str {
        match self {
            Access::Real { .. } => "Real",
            Access::Integer { .. } => "Integer",
            Access::Enumeration { .. } => "Enumeration",
            Access::Boolean { .. } => "Boolean",
            Access::String { .. } => "String",
        }
    }

    /// Whether a setter exists.
    pub const fn is_settable(&self) -> bool {
        match self {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } | Access::Enumeration { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::String { set, .. } => set.is_some(),
        }
    }
}

/// A variable's current value, in the form it is written to XML and to snapshots.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// Real.
    Real(f64),
    /// Integer or enumeration item value.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
}

/// One row of the variable table.
pub struct Variable<M> {
    /// Structured name, e.g. `pinion.tau`.
    pub name: &'static str,
    /// Description shown by tools.
    pub description: &'static str,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Explicit `initial`; `None` means the spec's default for the causality/variability.
    pub initial: Option<Initial>,
    /// Unit (must be declared by the model's unit definitions).
    pub unit: Option<&'static str>,
    /// Display unit (must be declared under `unit`).
    pub display_unit: Option<&'static str>,
    /// Lower bound (Real, Integer).
    pub min: Option<f64>,
    /// Upper bound (Real, Integer).
    pub max: Option<f64>,
    /// Type, getter, setter.
    pub access: Access<M>,
}

impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Variable<M> {}

impl<M> Variable<M> {
    const fn base(name: &'static str, description: &'static str, access: Access<M>) -> Self {
        Variable {
            name,
            description,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            access,
        }
    }

    /// A Real variable (defaults: local, continuous).
    pub const fn real(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    ) -> Self {
        Self::base(name, description, Access::Real { get, set })
    }

    /// An Integer variable (defaults: local, discrete).
    pub const fn integer(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    ) -> Self {
        Self::base(name, description, Access::Integer { get, set }).discrete()
    }

    /// A Boolean variable (defaults: local, discrete).
    pub const fn boolean(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    ) -> Self {
        Self::base(name, description, Access::Boolean { get, set }).discrete()
    }

    /// A String variable (defaults: local, discrete).
    pub const fn string(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> &str,
        set: Option<fn(&mut M, &str)>,
    ) -> Self {
        Self::base(name, description, Access::String { get, set }).discrete()
    }

    /// An Enumeration variable (defaults: local, discrete).
    pub const fn enumeration(
        name: &'static str,
        description: &'static str,
        ty: &'static EnumerationType,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    ) -> Self {
        Self::base(name, description, Access::Enumeration { ty, get, set }).discrete()
    }

    /// Causality `input` (keeps the variability).
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self
    }

    /// Causality `output` (keeps the variability; `initial` defaults to calculated).
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self
    }

    /// Causality `parameter`, variability `fixed`.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self
    }

    /// Causality `parameter`, variability `tunable`.
    pub const fn tunable_parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self
    }

    /// Causality `calculatedParameter`, variability `fixed`.
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self
    }

    /// Variability `discrete`.
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// Explicit `initial`.
    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// Unit.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// Display unit.
    pub const fn display_unit(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// Lower bound.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// Upper bound.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// The `initial` in effect: the explicit one or the spec's default (`None` for inputs,
    /// which must not carry the attribute).
    pub const fn effective_initial(&self) -> Option<Initial> {
        if let Some(i) = self.initial {
            return Some(i);
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) => None,
            (Causality::Parameter, _) | (_, Variability::Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// Whether the model description carries a start value (inputs and exact/approx).
    pub const fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Input)
            || matches!(
                self.effective_initial(),
                Some(Initial::Exact) | Some(Initial::Approx)
            )
    }

    /// Current value read through the getter.
    pub fn value(&self, model: &M) -> Value {
        match self.access {
            Access::Real { get, .. } => Value::Real(get(model)),
            Access::Integer { get, .. } | Access::Enumeration { get, .. } => {
                Value::Integer(get(model))
            }
            Access::Boolean { get, .. } => Value::Boolean(get(model)),
            Access::String { get, .. } => Value::String(get(model).to_owned()),
        }
    }
}

/// Problems a variable table can have; checked by [`validate_table`] (and by tests of every
/// model) so a malformed table never reaches a host.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TableError {
    /// Two variables share a name.
    #[error("duplicate variable name `{0}`")]
    DuplicateName(String),
    /// A combination the FMI 2.0 causality/variability/initial table forbids.
    #[error("variable `{name}`: {reason}")]
    IllegalCombination {
        /// Variable name.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
}

/// Checks the FMI 2.0 rules the table itself can violate (§2.2.7 of the spec).
pub fn validate_table<M>(table: &[Variable<M>]) -> Result<(), TableError> {
    for (i, v) in table.iter().enumerate() {
        if table[..i].iter().any(|w| w.name == v.name) {
            return Err(TableError::DuplicateName(v.name.to_owned()));
        }
        let bad = |reason| {
            Err(TableError::IllegalCombination {
                name: v.name.to_owned(),
                reason,
            })
        };
        use Causality as C;
        use Variability as V;
        let allowed = match v.variability {
            V::Constant => matches!(v.causality, C::Output | C::Local),
            V::Fixed | V::Tunable => {
                matches!(
                    v.causality,
                    C::Parameter | C::CalculatedParameter | C::Local
                )
            }
            V::Discrete | V::Continuous => matches!(v.causality, C::Input | C::Output | C::Local),
        };
        if !allowed {
            return bad("causality and variability do not combine");
        }
        if v.variability == V::Continuous && v.access.base_type() != BaseType::Real {
            return bad("only Real variables may be continuous");
        }
        if v.causality == C::Input && v.initial.is_some() {
            return bad("an input must not declare `initial`");
        }
        if v.causality == C::Parameter && !matches!(v.effective_initial(), Some(Initial::Exact)) {
            return bad("a parameter must have initial=exact");
        }
        if v.access.is_settable() && !(v.has_start() || v.causality == C::Input) {
            return bad("a settable variable needs a start value (initial exact or approx)");
        }
        if v.causality == C::Input && !v.access.is_settable() {
            return bad("an input must have a setter");
        }
        if v.display_unit.is_some() && v.unit.is_none() {
            return bad("a display unit needs a unit");
        }
    }
    Ok(())
}
