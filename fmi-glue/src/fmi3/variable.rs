//! The FMI 3.0 view of a model's variables: the FMI 2.0 table unchanged (same names, value
//! references, units, start values), followed by the variables only FMI 3.0 can express: the
//! independent variable, structural parameters and array outputs sized by them.
//!
//! Value references: the FMI 2.0 table's positions `0..n`, then the FMI 3.0 extras at
//! `n..n + m` in [`Fmi3Model::fmi3_variables`] order.

use crate::hash::fnv1a_128;
use crate::model::{Model, ModelError, StepError};
use crate::variable::Variable;

/// What an FMI 3.0-only variable is and how the glue reaches its value.
pub enum Kind3<M> {
    /// `causality="independent"` Float64: the glue serves the instance's time.
    Independent,
    /// A `structuralParameter` of type UInt64 (fixed): set only in Configuration Mode.
    StructuralUInt64 {
        /// Reads the value.
        get: fn(&M) -> u64,
        /// Writes the value (the glue has checked min/max; [`Fmi3Model::configure`] checks the rest).
        set: fn(&mut M, u64),
    },
    /// A `structuralParameter` of type Float64 (fixed): set only in Configuration Mode.
    StructuralFloat64 {
        /// Reads the value.
        get: fn(&M) -> f64,
        /// Writes the value (the glue has checked it is finite and within min/max).
        set: fn(&mut M, f64),
    },
    /// A Float64 output array of one dimension whose size is the UInt64 structural parameter
    /// named `dimension`.
    Float64ArrayOutput {
        /// The current elements (as many as the structural parameter says).
        get: fn(&M) -> &[f64],
        /// Name of the UInt64 structural parameter giving the size.
        dimension: &'static str,
    },
    /// A discrete Int32 output.
    Int32Output {
        /// Reads the value.
        get: fn(&M) -> i32,
    },
}

impl<M> Clone for Kind3<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Kind3<M> {}

/// One FMI 3.0-only variable.
pub struct Variable3<M> {
    /// Name, e.g. `block.length`.
    pub name: &'static str,
    /// Description shown by tools.
    pub description: &'static str,
    /// Unit (declared by the model's unit definitions).
    pub unit: Option<&'static str>,
    /// Lower bound (structural parameters).
    pub min: Option<f64>,
    /// Upper bound (structural parameters).
    pub max: Option<f64>,
    /// Type and access.
    pub kind: Kind3<M>,
}

impl<M> Clone for Variable3<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Variable3<M> {}

impl<M> Variable3<M> {
    /// A variable without unit or bounds.
    pub const fn new(name: &'static str, description: &'static str, kind: Kind3<M>) -> Self {
        Variable3 {
            name,
            description,
            unit: None,
            min: None,
            max: None,
            kind,
        }
    }

    /// Unit.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// Bounds (both inclusive).
    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// The XML element name of the type.
    pub const fn element_name(&self) -> &'static str {
        match self.kind {
            Kind3::Independent | Kind3::StructuralFloat64 { .. } => "Float64",
            Kind3::Float64ArrayOutput { .. } => "Float64",
            Kind3::StructuralUInt64 { .. } => "UInt64",
            Kind3::Int32Output { .. } => "Int32",
        }
    }

    /// Whether it is a structural parameter.
    pub const fn is_structural(&self) -> bool {
        matches!(
            self.kind,
            Kind3::StructuralUInt64 { .. } | Kind3::StructuralFloat64 { .. }
        )
    }

    /// Whether it is an output.
    pub const fn is_output(&self) -> bool {
        matches!(
            self.kind,
            Kind3::Float64ArrayOutput { .. } | Kind3::Int32Output { .. }
        )
    }
}

/// A model that also runs as an FMI 3.0 co-simulation FMU. Everything [`Model`] declares
/// carries over; this adds the FMI 3.0-only variables and the hooks they need.
pub trait Fmi3Model: Model {
    /// Variables beyond the FMI 2.0 table (exactly one [`Kind3::Independent`]).
    fn fmi3_variables() -> &'static [Variable3<Self>];

    /// `<DefaultExperiment>` of the FMI 3.0 model description.
    const DEFAULT_EXPERIMENT_FMI3: crate::model::DefaultExperiment = Self::DEFAULT_EXPERIMENT;

    /// Checks the structural parameters (the error names the parameter) and sizes the arrays
    /// for them. Called when an instance is created or reset and at
    /// `fmi3ExitConfigurationMode`; on an error the glue keeps the instance in Configuration
    /// Mode's caller state (Terminated) and a reset restores the defaults.
    fn configure(&mut self) -> Result<(), ModelError>;

    /// A warning about sampling under FMI 3.0 with communication step `step` (s), asked once
    /// per initialization, at the first `fmi3DoStep`; `Some` is logged with status
    /// `fmi3Warning` in category `logStatusWarning` whatever the debug-logging setting, and the
    /// step goes on. The default is the FMI 2.0 advice,
    /// [`Model::communication_step_warning`]; a model with array outputs sampled on a grid of
    /// its own judges that grid too.
    fn communication_step_warning_fmi3(&self, step: f64) -> Option<String> {
        self.communication_step_warning(step)
    }

    /// Advances by `step` from `time` under FMI 3.0 (the default: as under FMI 2.0).
    fn do_step_fmi3(&mut self, time: f64, step: f64) -> Result<(), StepError> {
        self.do_step(time, step)
    }

    /// Appends the FMI 3.0-only state (structural parameters, array contents) to a snapshot.
    fn save_state_fmi3(&self, _out: &mut Vec<f64>) {}

    /// Restores what [`Fmi3Model::save_state_fmi3`] wrote (after [`Model::load_state`]).
    fn load_state_fmi3(&mut self, _state: &[f64]) -> Result<(), ModelError> {
        Ok(())
    }
}

/// The FMI 3.0 `instantiationToken`: a GUID-shaped hash of the FMI 2.0 GUID source and every
/// FMI 3.0-only variable, so the two archives' identities differ and either changes with the table.
pub fn instantiation_token<M: Fmi3Model>() -> String {
    let mut source = crate::hash::guid_source::<M>();
    source.push_str("\nfmi3");
    for v in M::fmi3_variables() {
        source.push_str(&format!(
            "\n{}|{}|{:?}|{:?}|{:?}",
            v.name,
            v.element_name(),
            v.unit,
            v.min,
            v.max
        ));
        if let Kind3::Float64ArrayOutput { dimension, .. } = v.kind {
            source.push_str(dimension);
        }
    }
    let h = fnv1a_128(source.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (h >> 96) as u32,
        (h >> 80) as u16,
        (h >> 64) as u16,
        (h >> 48) as u16,
        (h & 0xffff_ffff_ffff) as u64
    )
}

/// A variable of the FMI 3.0 view, by value reference.
pub enum Var3<M: 'static> {
    /// One of the FMI 2.0 table.
    Common(&'static Variable<M>),
    /// One of the FMI 3.0-only variables.
    Extra(&'static Variable3<M>),
}

impl<M: Fmi3Model> Var3<M> {
    /// Its name.
    pub fn name(&self) -> &'static str {
        match self {
            Var3::Common(v) => v.name,
            Var3::Extra(v) => v.name,
        }
    }
}

/// The variable with value reference `vr` in the FMI 3.0 view, if any.
pub fn lookup<M: Fmi3Model>(vr: u32) -> Option<Var3<M>> {
    let common = M::variables();
    let i = vr as usize;
    if let Some(v) = common.get(i) {
        return Some(Var3::Common(v));
    }
    M::fmi3_variables()
        .get(i.checked_sub(common.len())?)
        .map(Var3::Extra)
}

/// Value reference of the FMI 3.0 view's variable `name`.
pub fn value_reference<M: Fmi3Model>(name: &str) -> Option<u32> {
    let common = M::variables();
    let i = common.iter().position(|v| v.name == name).or_else(|| {
        M::fmi3_variables()
            .iter()
            .position(|v| v.name == name)
            .map(|j| j + common.len())
    })?;
    u32::try_from(i).ok()
}
