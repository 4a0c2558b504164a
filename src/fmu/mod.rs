//! The gear pair as an FMI 2.0 co-simulation FMU: parameters, inputs and the dynamics behind
//! the generic [`fmi_glue`] C API. The variable table in [`variables`] is the only list of
//! FMU variables; `fmu-build` writes `modelDescription.xml` from it.
//!
//! Data path: parameters → [`GearPair`] + [`PitLayout`] → [`MeshStiffnessTable`] (built once,
//! in `fmi2ExitInitializationMode`, and again only if a fixed parameter changed) →
//! [`GearDynamics`] → `fmi2DoStep` → the cached [`DynamicsOutputs`] read by the getters.
//!
//! **Masses and inertias.** `pinion.mass`, `pinion.inertia`, `gear.mass`, `gear.inertia`
//! start at the solid-annulus values (between pitch and bore radius, face width, density) of
//! the default geometry. Until a user sets one of them, it *follows the geometry*: its value
//! is re-derived from the current tooth number, module, bore radius, face width and density
//! (so changing `module` alone gives consistent masses). Once set, the user's value is kept.

mod blocks;
mod dependencies;
mod variables;

use std::sync::Arc;

use fmi_glue::{
    Access, BaseUnit, Causality, DefaultExperiment, DisplayUnit, Fmi3Model, InitContext, Model,
    ModelError, StepError, UnitDefinition, Variable, Variable3,
};

use crate::dynamics::{
    DynamicsError, DynamicsOutputs, DynamicsParams, DynamicsState, GearDynamics, STEEL_DENSITY,
    StiffnessCells,
};
use crate::geometry::{GearPair, GearPairParams};
use crate::pitting::{PitError, PitLayout, PitQuantity, PitShape, PittingLevel};
use crate::tvms::{MeshStiffnessTable, TvmsError, TvmsOptions};

pub use blocks::{
    DEFAULT_BLOCK_LENGTH, DEFAULT_SAMPLE_RATE, MAX_BLOCK_LENGTH, SAMPLE_RATE_RANGE, SampleBlocks,
};
pub use variables::PITTING_LEVEL_DESCRIPTION;

/// Most pits a `pitting.custom` list may hold. The table build costs time proportional to the
/// pit count (300 pits took seconds in `fmi2ExitInitializationMode`, so a long list would hang
/// the host); the presets use at most 16.
pub const MAX_CUSTOM_PITS: usize = 64;

/// Tables built for one parameter set, kept until a fixed parameter changes: the dynamics is
/// rebuilt on them (a tunable parameter changed, a state restored) without copying or
/// rebuilding them.
#[derive(Clone, Debug)]
struct Tables {
    geometry: GearPairParams,
    layout: PitLayout,
    pair: GearPair,
    table: Arc<MeshStiffnessTable>,
    /// The table as polynomial cells for the Taylor steps.
    cells: Arc<StiffnessCells>,
    healthy_mean_stiffness: f64,
}

/// Index of each mass-like parameter in [`GearFmu::mass_set`].
#[derive(Clone, Copy)]
enum MassParam {
    PinionMass = 0,
    PinionInertia = 1,
    GearMass = 2,
    GearInertia = 3,
}

/// The gear FMU's model: everything one instance holds.
#[derive(Clone, Debug)]
pub struct GearFmu {
    /// Input: accelerating torque on the pinion shaft, N·m.
    pub pinion_tau: f64,
    /// Input: accelerating torque on the gear shaft, N·m.
    pub gear_tau: f64,
    /// Geometry and material.
    pub geometry: GearPairParams,
    /// Density of both bodies, kg/m³ (enters the derived masses).
    pub density: f64,
    /// User values of pinion.mass, pinion.inertia, gear.mass, gear.inertia (see module docs).
    mass_value: [f64; 4],
    /// Whether each of them was set by the user (otherwise derived from the geometry).
    mass_set: [bool; 4],
    /// Bearings, damping, solver and sensor (masses in here are ignored; see `mass_value`).
    pub dynamics: DynamicsParams,
    /// `pitting.level` item value (0 healthy … 3 severe).
    pub pitting_level: i32,
    /// Preset pit shape u, a, b, depth.
    pub pit_shape: PitShape,
    /// Custom pit list (mm text, overrides the preset when not blank).
    pub pitting_custom: String,
    /// Initial pinion angle, rad.
    pub pinion_phi_start: f64,
    /// Initial pinion speed, rad/s.
    pub pinion_w_start: f64,
    tables: Option<Tables>,
    model: Option<GearDynamics<Arc<MeshStiffnessTable>>>,
    /// `mesh.damping_ratio` changed since the dynamics last took it.
    damping_changed: bool,
    out: DynamicsOutputs,
    /// FMI 3.0 sample blocks (never configured, so empty, under FMI 2.0).
    blocks: SampleBlocks,
}

impl Default for GearFmu {
    fn default() -> Self {
        let geometry = GearPairParams::default();
        let dynamics = derived_dynamics(&geometry, STEEL_DENSITY);
        let pinion_tau = 20.0;
        // Balanced: the gear's torque holds the pinion's through the tooth ratio.
        let gear_tau =
            -pinion_tau * f64::from(geometry.gear_teeth) / f64::from(geometry.pinion_teeth);
        GearFmu {
            pinion_tau,
            gear_tau,
            geometry,
            density: STEEL_DENSITY,
            mass_value: [0.0; 4],
            mass_set: [false; 4],
            dynamics,
            pitting_level: 0,
            pit_shape: PitShape::default(),
            pitting_custom: String::new(),
            pinion_phi_start: 0.0,
            pinion_w_start: 2.0 * std::f64::consts::PI * 30.0,
            tables: None,
            model: None,
            damping_changed: false,
            out: zero_outputs(),
            blocks: SampleBlocks::default(),
        }
    }
}

/// "`sampled` at `rate` Hz, whose Nyquist frequency … lies below sensor.cutoff …" when
/// `nyquist` (Hz) lies below the accelerometer filter's cutoff `cutoff` (Hz): the part of the
/// sentence every sampling warning shares, FMI 2.0 and FMI 3.0 alike.
fn aliasing(sampled: &str, rate: f64, nyquist: f64, cutoff: f64) -> Option<String> {
    (nyquist < cutoff).then(|| {
        format!(
            "{sampled} at {rate} Hz, whose Nyquist frequency {nyquist} Hz lies below \
             sensor.cutoff = {cutoff} Hz: the signal between them aliases into the band below."
        )
    })
}

/// The warning for a communication step `step` (s) whose Nyquist frequency lies below the
/// accelerometer filter's cutoff `cutoff` (Hz), if it does.
fn sampling_warning(step: f64, cutoff: f64) -> Option<String> {
    aliasing(
        &format!("the communication step {step} s samples sensor.a_y"),
        1.0 / step,
        0.5 / step,
        cutoff,
    )
    .map(|w| {
        format!(
            "{w} Step at most {} s (e.g. 1/51200 s), or lower sensor.cutoff below half the \
             sampling rate.",
            0.5 / cutoff
        )
    })
}

/// The FMI 3.0 warning, if any: `block.sensor.a_y` sampled at `sample_rate` (Hz) and the
/// scalar `sensor.a_y` sampled at the communication step `step` (s), each judged against the
/// cutoff `cutoff` (Hz) as under FMI 2.0; both findings in one message.
fn sampling_warning_fmi3(step: f64, sample_rate: f64, cutoff: f64) -> Option<String> {
    let block = aliasing(
        "block.sample_rate samples block.sensor.a_y",
        sample_rate,
        0.5 * sample_rate,
        cutoff,
    )
    .map(|w| {
        format!(
            "{w} Set block.sample_rate to at least {} Hz (e.g. 51200 Hz) in Configuration Mode, \
             or lower sensor.cutoff below half of it.",
            2.0 * cutoff
        )
    });
    let scalar = aliasing(
        &format!("the communication step {step} s samples the scalar sensor.a_y"),
        1.0 / step,
        0.5 / step,
        cutoff,
    )
    .map(|w| {
        let remedy = if block.is_none() {
            format!(
                "Read block.sensor.a_y, which holds every sample at block.sample_rate = \
                 {sample_rate} Hz, or step at most {} s.",
                0.5 / cutoff
            )
        } else {
            format!("Step at most {} s.", 0.5 / cutoff)
        };
        format!("{w} {remedy}")
    });
    match (block, scalar) {
        (None, None) => None,
        (Some(w), None) | (None, Some(w)) => Some(w),
        (Some(b), Some(s)) => Some(format!("{b} Also, {s}")),
    }
}

/// Whether every output the host reads as a Real is finite (the states always are, once
/// checked; the accelerations and the mesh force can still overflow).
fn outputs_finite(out: &DynamicsOutputs) -> bool {
    [
        out.pinion_a_y,
        out.sensor_a_y,
        out.gear_a_y,
        out.mesh_force,
        out.mesh_stiffness,
        out.mesh_dte,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// Advances the dynamics by `h` and returns its outputs; a non-finite state or output is a
/// discarded step (the state stays as it was).
fn advance_model(
    model: &mut GearDynamics<Arc<MeshStiffnessTable>>,
    h: f64,
) -> Result<DynamicsOutputs, StepError> {
    match model.advance(h) {
        Ok(()) => {}
        Err(e @ DynamicsError::NonFinite { .. }) => {
            return Err(StepError::Discard(e.to_string()));
        }
        Err(e) => return Err(StepError::Error(e.to_string())),
    }
    let out = model.outputs();
    if !outputs_finite(&out) {
        return Err(StepError::Discard("an output became non-finite".into()));
    }
    Ok(out)
}

fn zero_outputs() -> DynamicsOutputs {
    DynamicsOutputs {
        time: 0.0,
        pinion_phi: 0.0,
        pinion_w: 0.0,
        gear_phi: 0.0,
        gear_w: 0.0,
        pinion_y: 0.0,
        pinion_v_y: 0.0,
        pinion_a_y: 0.0,
        sensor_a_y: 0.0,
        gear_y: 0.0,
        gear_v_y: 0.0,
        gear_a_y: 0.0,
        mesh_force: 0.0,
        mesh_stiffness: 0.0,
        mesh_dte: 0.0,
        pairs_in_contact: 0,
    }
}

/// Default dynamics parameters for a geometry: annulus bodies between pitch and bore radius.
fn derived_dynamics(g: &GearPairParams, density: f64) -> DynamicsParams {
    let pitch = |z: u32| f64::from(z) * g.module / 2.0;
    DynamicsParams::from_dimensions(
        pitch(g.pinion_teeth),
        g.pinion_bore_radius,
        pitch(g.gear_teeth),
        g.gear_bore_radius,
        g.face_width,
        density,
    )
}

/// The preset parameter a pit error of a preset layout points at (the preset places z itself,
/// so a pit crossing the face edge is too wide: `pitting.a`).
fn preset_pit_parameter(e: &PitError) -> &'static str {
    let quantity = match e {
        PitError::Invalid { quantity, .. }
        | PitError::OutsideActiveFlank { quantity, .. }
        | PitError::CrossesFaceEdge { quantity, .. } => *quantity,
        PitError::TooDeep { .. } => PitQuantity::Depth,
    };
    match quantity {
        PitQuantity::CenterHeight => "pitting.u",
        PitQuantity::CenterWidthPosition | PitQuantity::SemiAxisWidth => "pitting.a",
        PitQuantity::SemiAxisHeight => "pitting.b",
        PitQuantity::Depth => "pitting.depth",
    }
}

fn dynamics_error(e: DynamicsError) -> ModelError {
    ModelError::new(match e {
        // The physics names a parameter by the FMU variable that sets it.
        DynamicsError::InvalidParameter {
            name,
            value,
            reason,
        } if value_reference(name).is_some() => format!("parameter `{name}` = {value}: {reason}"),
        // A quantity no FMU variable sets (the mean stiffness, the base radii) is derived
        // from the parameters; say so rather than present it as one.
        e @ DynamicsError::InvalidParameter { .. } => {
            format!("{e} (derived from the FMU's parameters, not one of them)")
        }
        DynamicsError::Sensor(s) => format!("parameter `sensor.cutoff`/`sensor.order`: {s}"),
        other => other.to_string(),
    })
}

/// Value reference of the FMU variable `name`: its position in the variable table
/// (`variables::VARIABLES`), the one list of the FMU's variables. For tests and hosts written in Rust.
pub fn value_reference(name: &str) -> Option<u32> {
    let position = variables::VARIABLES.iter().position(|v| v.name == name)?;
    u32::try_from(position).ok()
}

/// [`value_reference`] of a name the caller knows, for tests and hosts written in Rust.
///
/// # Panics
/// If no variable has that name: a misspelt name is a bug of the caller, found on its first run.
pub fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("the gear FMU has no variable `{name}`"))
}

/// Value references of the Real outputs, in table order.
pub fn real_outputs() -> impl Iterator<Item = u32> {
    (0u32..)
        .zip(&variables::VARIABLES)
        .filter(|(_, v)| {
            v.causality == Causality::Output && matches!(v.access, Access::Real { .. })
        })
        .map(|(vr, _)| vr)
}

impl GearFmu {
    /// Current value of a mass-like parameter: the user's, or derived from the geometry.
    ///
    /// A derived value beyond the f64 range (a module of 1e200 m) reads as `f64::MAX`: the
    /// value of a settable variable goes into a saved FMU state and back through its setter,
    /// which refuses infinities, so an infinity would make the instance's own state
    /// unrestorable. Initialization refuses such a geometry anyway.
    fn mass(&self, p: MassParam) -> f64 {
        let i = p as usize;
        if self.mass_set[i] {
            return self.mass_value[i];
        }
        let d = derived_dynamics(&self.geometry, self.density);
        let derived = match p {
            MassParam::PinionMass => d.pinion_mass,
            MassParam::PinionInertia => d.pinion_inertia,
            MassParam::GearMass => d.gear_mass,
            MassParam::GearInertia => d.gear_inertia,
        };
        derived.min(f64::MAX)
    }

    fn set_mass(&mut self, p: MassParam, value: f64) {
        self.mass_value[p as usize] = value;
        self.mass_set[p as usize] = true;
    }

    /// The dynamics parameters in effect (masses resolved).
    pub fn effective_dynamics(&self) -> DynamicsParams {
        DynamicsParams {
            pinion_mass: self.mass(MassParam::PinionMass),
            pinion_inertia: self.mass(MassParam::PinionInertia),
            gear_mass: self.mass(MassParam::GearMass),
            gear_inertia: self.mass(MassParam::GearInertia),
            ..self.dynamics
        }
    }

    /// The pit layout the parameters describe (custom list if given, else the preset).
    pub fn layout(&self) -> Result<PitLayout, ModelError> {
        if !self.pitting_custom.trim().is_empty() {
            let layout = self
                .pitting_custom
                .parse::<PitLayout>()
                .map_err(|e| ModelError::new(format!("parameter `pitting.custom`: {e}")))?;
            if layout.pits().len() > MAX_CUSTOM_PITS {
                return Err(ModelError::new(format!(
                    "parameter `pitting.custom`: {} pits, at most {MAX_CUSTOM_PITS} are accepted",
                    layout.pits().len()
                )));
            }
            return Ok(layout);
        }
        let level = PittingLevel::ALL
            .get(usize::try_from(self.pitting_level).unwrap_or(usize::MAX))
            .copied()
            .ok_or_else(|| {
                ModelError::new(format!(
                    "parameter `pitting.level` = {} must be 0 to {}",
                    self.pitting_level,
                    PittingLevel::ALL.len() - 1
                ))
            })?;
        Ok(PitLayout::preset(
            level,
            &self.pit_shape,
            self.geometry.face_width,
        ))
    }

    /// Builds (or reuses) the stiffness tables for the current fixed parameters.
    fn ensure_tables(&mut self) -> Result<(), ModelError> {
        let layout = self.layout()?;
        if let Some(t) = &self.tables
            && t.geometry == self.geometry
            && t.layout == layout
        {
            return Ok(());
        }
        let pair = GearPair::new(self.geometry)
            .map_err(|e| ModelError::new(format!("gear geometry: {e}")))?;
        let options = TvmsOptions::default();
        let pitting_source = if self.pitting_custom.trim().is_empty() {
            "pitting.level with pitting.u/a/b/depth"
        } else {
            "pitting.custom"
        };
        let table = MeshStiffnessTable::build(&pair, &layout, &options).map_err(|e| {
            match (&e, self.pitting_custom.trim().is_empty()) {
                (TvmsError::Pit(pit), true) => ModelError::new(format!(
                    "parameter `{}` (preset pitting.level = {}): {e}",
                    preset_pit_parameter(pit),
                    self.pitting_level
                )),
                _ => ModelError::new(format!("{pitting_source}: {e}")),
            }
        })?;
        let healthy_mean_stiffness = if layout.is_healthy() {
            table.mean_stiffness()
        } else {
            MeshStiffnessTable::build(&pair, &PitLayout::healthy(), &options)
                .map_err(|e| ModelError::new(format!("gear geometry: {e}")))?
                .mean_stiffness()
        };
        let cells = StiffnessCells::new(&table)
            .map_err(|e| ModelError::new(format!("{pitting_source}: {e}")))?;
        self.tables = Some(Tables {
            geometry: self.geometry,
            layout,
            pair,
            table: Arc::new(table),
            cells: Arc::new(cells),
            healthy_mean_stiffness,
        });
        Ok(())
    }

    /// A dynamics model on the current tables and parameters (state at its initial rest).
    fn new_dynamics(&self) -> Result<GearDynamics<Arc<MeshStiffnessTable>>, ModelError> {
        let Some(t) = &self.tables else {
            return Err(ModelError::new("stiffness tables are not built"));
        };
        if self.mass_set.contains(&false) && !(self.density.is_finite() && self.density > 0.0) {
            // Otherwise the error would name the derived pinion.mass, which the user never set.
            return Err(ModelError::new(format!(
                "parameter `density` = {}: must be finite and positive (it gives the masses and \
                 inertias that are not set)",
                self.density
            )));
        }
        GearDynamics::with_cells(
            &t.pair,
            Arc::clone(&t.table),
            Arc::clone(&t.cells),
            t.healthy_mean_stiffness,
            self.effective_dynamics(),
        )
        .map_err(dynamics_error)
    }

    /// Hands the inputs and a changed tunable parameter to the dynamics before a step.
    fn prepare_step(&mut self) -> Result<&mut GearDynamics<Arc<MeshStiffnessTable>>, StepError> {
        if self.damping_changed {
            // The tunable parameter changed: the same model and state, a new mesh damping.
            if let Some(model) = self.model.as_mut() {
                model
                    .set_mesh_damping_ratio(self.dynamics.mesh_damping_ratio)
                    .map_err(|e| StepError::Error(dynamics_error(e).message))?;
            }
            self.damping_changed = false;
        }
        let Some(model) = self.model.as_mut() else {
            return Err(StepError::Error("the model is not initialized".into()));
        };
        model
            .set_torques(self.pinion_tau, self.gear_tau)
            .map_err(|e| StepError::Error(dynamics_error(e).message))?;
        Ok(model)
    }

    /// The stiffness table in use (after initialization).
    pub fn stiffness_table(&self) -> Option<&MeshStiffnessTable> {
        self.tables.as_ref().map(|t| &*t.table)
    }

    /// The dynamics in use (after initialization).
    pub fn gear_dynamics(&self) -> Option<&GearDynamics<Arc<MeshStiffnessTable>>> {
        self.model.as_ref()
    }

    /// The outputs as last computed.
    pub fn outputs(&self) -> &DynamicsOutputs {
        &self.out
    }
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> UnitDefinition {
    UnitDefinition {
        name,
        base: BaseUnit {
            kg,
            m,
            s,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad,
        },
        display_units: &[],
    }
}

impl Model for GearFmu {
    const MODEL_NAME: &'static str = "PittedGearPair";
    const MODEL_IDENTIFIER: &'static str = "PittedGearPair";
    const DESCRIPTION: &'static str = "18/47 spur gear pair whose driving pinion has one pitted \
        tooth: time-varying mesh stiffness by the potential energy method, 4-DOF \
        (2 torsional + 2 translational) dynamics, torques in, angles, speeds and vibration out";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const AUTHOR: &'static str = "PittedGearPair contributors";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 1.0 / 51200.0,
    };
    const UNITS: &'static [UnitDefinition] = &[
        UnitDefinition {
            display_units: &[DisplayUnit {
                name: "deg",
                factor: 180.0 / std::f64::consts::PI,
                offset: 0.0,
            }],
            ..unit("rad", 0, 0, 0, 1)
        },
        UnitDefinition {
            display_units: &[DisplayUnit {
                name: "rpm",
                factor: 30.0 / std::f64::consts::PI,
                offset: 0.0,
            }],
            ..unit("rad/s", 0, 0, -1, 1)
        },
        UnitDefinition {
            display_units: &[DisplayUnit {
                name: "mm",
                factor: 1e3,
                offset: 0.0,
            }],
            ..unit("m", 0, 1, 0, 0)
        },
        unit("m/s", 0, 1, -1, 0),
        unit("m/s2", 0, 1, -2, 0),
        unit("N", 1, 1, -2, 0),
        unit("N.m", 1, 2, -2, 0),
        unit("N/m", 1, 0, -2, 0),
        unit("N.s/m", 1, 0, -1, 0),
        unit("kg", 1, 0, 0, 0),
        unit("kg.m2", 1, 2, 0, 0),
        unit("kg/m3", 1, -3, 0, 0),
        unit("Pa", 1, -1, -2, 0),
        unit("s", 0, 0, 1, 0),
        unit("Hz", 0, 0, -1, 0),
    ];
    const DOCUMENTATION_HTML: &'static str = include_str!("documentation.html");

    fn variables() -> &'static [Variable<Self>] {
        &variables::VARIABLES
    }

    fn initial_unknown_dependencies(unknown: &str) -> Option<Vec<&'static str>> {
        dependencies::initial_unknown_dependencies(unknown)
    }

    fn exit_initialization(&mut self, ctx: &InitContext<'_>) -> Result<(), ModelError> {
        self.ensure_tables()?;
        let mut model = self.new_dynamics()?;
        model
            .initialize(
                self.pinion_phi_start,
                self.pinion_w_start,
                self.pinion_tau,
                self.gear_tau,
            )
            .map_err(dynamics_error)?;
        self.out = model.outputs();
        self.model = Some(model);
        self.damping_changed = false;
        // The grid starts here (a no-op under FMI 2.0, where the blocks hold no buffers).
        self.blocks.restart(ctx.start_time);
        Ok(())
    }

    /// Sampled at the communication step, `sensor.a_y` aliases everything between the
    /// Nyquist frequency and the filter's cutoff into the band below.
    fn communication_step_warning(&self, step: f64) -> Option<String> {
        sampling_warning(step, self.dynamics.sensor.cutoff)
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), StepError> {
        let model = self.prepare_step()?;
        self.out = advance_model(model, step)?;
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend(self.mass_set.map(|b| f64::from(u8::from(b))));
        match &self.model {
            Some(m) => {
                out.push(1.0);
                out.extend(m.state().to_array());
            }
            None => out.push(0.0),
        }
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        let bad = || ModelError::new("gear model state has the wrong length");
        let (flags, rest) = state.split_first_chunk::<4>().ok_or_else(bad)?;
        self.mass_set = flags.map(|f| f != 0.0);
        let (initialized, rest) = rest.split_first().ok_or_else(bad)?;
        if *initialized == 0.0 {
            if !rest.is_empty() {
                return Err(bad());
            }
            self.model = None;
            self.out = zero_outputs();
            return Ok(());
        }
        let array: &[f64; DynamicsState::LEN] = rest.try_into().map_err(|_| bad())?;
        if !array.iter().all(|x| x.is_finite()) {
            // The dynamics never keeps a non-finite state, so only a forged blob has one; its
            // outputs would reach the host as NaN.
            return Err(ModelError::new("gear model state is not finite"));
        }
        self.ensure_tables()?;
        let mut model = self.new_dynamics()?;
        model.set_state(&DynamicsState::from_array(array));
        let out = model.outputs();
        if !outputs_finite(&out) {
            // Finite but absurd (a forged blob): the accelerations overflow.
            return Err(ModelError::new("gear model state gives non-finite outputs"));
        }
        self.out = out;
        self.model = Some(model);
        self.damping_changed = false;
        Ok(())
    }
}

impl Fmi3Model for GearFmu {
    /// One block per step: N/f_s with the default block parameters.
    const DEFAULT_EXPERIMENT_FMI3: DefaultExperiment = DefaultExperiment {
        step_size: DEFAULT_BLOCK_LENGTH as f64 / DEFAULT_SAMPLE_RATE,
        ..Self::DEFAULT_EXPERIMENT
    };

    fn fmi3_variables() -> &'static [Variable3<Self>] {
        &blocks::FMI3_VARIABLES
    }

    fn configure(&mut self) -> Result<(), ModelError> {
        self.blocks.configure()
    }

    /// The blocks sample `sensor.a_y` at `block.sample_rate`, the scalar at the step: either
    /// aliases what lies between its Nyquist frequency and the filter's cutoff.
    fn communication_step_warning_fmi3(&self, step: f64) -> Option<String> {
        sampling_warning_fmi3(step, self.blocks.sample_rate, self.dynamics.sensor.cutoff)
    }

    fn do_step_fmi3(&mut self, time: f64, step: f64) -> Result<(), StepError> {
        self.step_blocks(time, step)
    }

    fn save_state_fmi3(&self, out: &mut Vec<f64>) {
        self.blocks.save(out);
    }

    fn load_state_fmi3(&mut self, state: &[f64]) -> Result<(), ModelError> {
        self.blocks.load(state)
    }
}

impl GearFmu {
    /// The sample blocks (FMI 3.0).
    pub fn sample_blocks(&self) -> &SampleBlocks {
        &self.blocks
    }
}

// The FMI 2.0 binary is this crate's cdylib; the FMI 3.0 binary is the `fmi3/` crate, which
// links this crate without the feature (a cdylib exports every `#[no_mangle]` symbol of the
// crates it links, so the two symbol sets can only be kept apart this way).
#[cfg(feature = "fmi2-exports")]
fmi_glue::export_fmi2!(crate::fmu::GearFmu);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_warning_only_when_the_nyquist_frequency_is_below_the_cutoff() {
        let warning = sampling_warning(1e-3, 8000.0).expect("1 kHz sampling aliases");
        for part in [
            "1000 Hz",
            "500 Hz",
            "sensor.cutoff = 8000 Hz",
            "0.0000625 s",
        ] {
            assert!(warning.contains(part), "`{part}` missing from: {warning}");
        }
        assert_eq!(sampling_warning(1.0 / 51_200.0, 8000.0), None);
        // Exactly at the limit the band is still whole.
        assert_eq!(sampling_warning(1.0 / 16_000.0, 8000.0), None);
        assert!(sampling_warning(1.0 / 15_999.0, 8000.0).is_some());
    }

    #[test]
    fn fmi3_sampling_warning_judges_the_block_rate_and_the_scalar_step_apart() {
        let block_step = 512.0 / 51_200.0;
        // Fine blocks, fine step: nothing.
        assert_eq!(
            sampling_warning_fmi3(1.0 / 51_200.0, 51_200.0, 8000.0),
            None
        );
        // Fine blocks, one block per step: only the scalar, pointing at the blocks.
        let w = sampling_warning_fmi3(block_step, 51_200.0, 8000.0).expect("scalar aliases");
        assert!(
            w.contains("scalar sensor.a_y") && w.contains("Read block.sensor.a_y"),
            "{w}"
        );
        assert!(!w.contains("block.sample_rate samples"), "{w}");
        // Coarse blocks, fine step: only the blocks.
        let w = sampling_warning_fmi3(1.0 / 51_200.0, 10_000.0, 8000.0).expect("blocks alias");
        for part in [
            "block.sample_rate samples",
            "10000 Hz",
            "5000 Hz",
            "16000 Hz",
        ] {
            assert!(w.contains(part), "`{part}` missing from: {w}");
        }
        assert!(!w.contains("scalar"), "{w}");
        // Both: one message naming both.
        let w = sampling_warning_fmi3(1e-3, 1000.0, 8000.0).expect("both alias");
        assert!(
            w.contains("block.sample_rate samples") && w.contains("Also, the communication step")
        );
        // Exactly at the limit the band is whole.
        assert_eq!(
            sampling_warning_fmi3(1.0 / 16_000.0, 16_000.0, 8000.0),
            None
        );
    }
}
