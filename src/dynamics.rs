//! 4-DOF dynamics of the gear pair and its integrator.
//!
//! States (θ1, ω1, θ2, ω2, y1, v1, y2, v2): pinion and gear rotation (rad, rad/s) and each
//! body's translation on its bearings along the line of action (m, m/s; λ = 1, +y in the
//! direction of the mesh force on the gear), plus the accelerometer filter states
//! ([`crate::sensor`]).
//!
//! * dynamic transmission error δ = r_b1·θ1 − r_b2·θ2 + y1 − y2;
//! * mesh force F = k(θ1)·δ + c_m·δ̇ while the teeth touch. **When δ ≤ 0 the teeth separate
//!   and F = 0.** That switch is a kink in the right-hand side, not a jump; the integrator does
//!   not split at it (with the default load the teeth never separate: δ stays near its static
//!   value F/k̄ ≈ 2 µm). Only the stiffness jumps are split exactly;
//! * c_m = 2ζ·sqrt(k̄·m_e), k̄ the mean healthy TVMS, m_e = I1·I2/(I1·r_b2² + I2·r_b1²);
//! * m1·ÿ1 + c1·ẏ1 + k1·y1 = −F, m2·ÿ2 + c2·ẏ2 + k2·y2 = +F,
//!   I1·θ̈1 = T1 − r_b1·F, I2·θ̈2 = r_b2·F + T2 (T1, T2 accelerating torques; a load is a
//!   negative T2; balanced when T2 = −T1·r_b2/r_b1).
//!
//! # Integrator
//! The internal steps form a grid of fixed steps of [`DynamicsParams::max_step`] (1/51 200 s by
//! default). Each is integrated by [`Integrator::TaylorSeries`] (the default) or by explicit
//! Runge–Kutta ([`Integrator::RungeKutta`]: [`DynamicsParams::rk_substeps`] steps of Butcher's
//! sixth-order method, classic RK4 as an option).
//!
//! * **Taylor series.** Between tooth entry/exit angles and pit edges the stiffness is smooth,
//!   and the model is linear in the state except through k(θ1). `dynamics/cells.rs` tabulates k as
//!   polynomials of degree 7 on cells of at most 8·10⁻³ rad (fitted to the table to 10⁻⁸ over
//!   each cell's reach), so the Taylor coefficients of the solution (order 12, `dynamics/taylor.rs`)
//!   follow from a recurrence. The accelerometer filter, driven by ÿ1, follows from the
//!   mechanics' series; over a whole internal step it is a precomputed linear map. A step is as
//!   long as the internal step unless the fastest eigenvalue ([`DynamicsParams::taylor_h_omega`])
//!   or the cell's reach asks for equal shorter ones.
//! * **Breakpoints.** The stiffness jumps at every tooth entry/exit, and θ1 is a state, so each
//!   crossing is a state event: a step that would cross the end of the current
//!   [`ContactSegment`] ends exactly there, by Newton's method on the series' θ1 (Taylor) or
//!   by a bracketed secant iteration on the step length (Runge–Kutta), until θ1 lands on the
//!   breakpoint to max(10⁻¹³ rad, 4 ulp); θ1 is then set to it exactly and the step continues
//!   on the next segment. Inside every step the smooth branch of one segment is used.
//! * **Pit edges.** The pitted tooth's stiffness is continuous but has √-type edges where the
//!   contact crosses a pit edge (the pit width). [`GearDynamics::from_table`] passes those angles
//!   ([`pit_edge_angles`]) as smoothness breaks: steps end there as at a breakpoint. The cells
//!   shrink towards them, and in the last, rough one Runge–Kutta takes over with steps of
//!   2.5·10⁻⁶ rad of rotation; Runge–Kutta steps within two of them of an edge are 32 times
//!   shorter. Without this the largest error over a run stops converging (halving the step
//!   gains 2.7× instead of 64× with Butcher6).
//! * **Separation.** While a lower bound of δ over a Taylor step stays positive the teeth touch
//!   throughout; otherwise that step is taken by Runge–Kutta, whose stages apply F = 0 for
//!   δ ≤ 0 pointwise.
//! * **Filter in Runge–Kutta steps.** The accelerometer filter is output-only, so the stages
//!   carry the 8 mechanical states alone and record ÿ1; the filter then takes the same
//!   Runge–Kutta step driven by those stage values, which is the step of the coupled system
//!   (for the two usual step lengths a precomputed matrix–vector product).
//!
//! The grid is anchored at the start and at every change of the torques; grid times are
//! `anchor + n·step` from a counter.
//! Communication points do not cut that grid: `advance(h)` commits the grid steps that end
//! by `t + h` and reaches `t + h` itself by a partial step from the last grid point, which is
//! not committed. So with constant inputs the state at a time T does not depend on the
//! communication steps that got there (up to the rounding of T itself), and setting the same
//! torques again every step changes nothing. The communication time is summed with a
//! compensation term (n steps of h give n·h rounded once), and a communication point within
//! 4 ulp of a grid point is that grid point, so a master that steps by the grid step (or a
//! multiple) never needs a partial step. The system is autonomous within a
//! communication step, so time is only a label. Same state + same inputs → bit-identical
//! result; no allocation. θ1 and θ2 are unreduced, so δ = r_b1·θ1 − r_b2·θ2 + … loses
//! digits as the angles grow: after an hour at 30 Hz (θ1 ≈ 7·10⁵ rad) its rounding is
//! ≈ 4·10⁻¹² m, 2·10⁻⁶ of the static δ.

mod cells;
mod pair;
mod taylor;

use crate::geometry::GearPair;
use crate::sensor::{ButterworthLowPass, MAX_FILTER_ORDER, SensorError, SensorParams};
use crate::tvms::{ContactSegment, MeshStiffness, MeshStiffnessTable};
use cells::StiffnessCells;
use pair::Pair;
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::sync::Arc;
use taylor::{FilterSeries, FilterStepMap, Series};
use thiserror::Error;

/// Mechanical state count (θ1, ω1, θ2, ω2, y1, v1, y2, v2).
const MECH: usize = 8;
/// Full integrated state: mechanics followed by the filter states.
pub const STATE_LEN: usize = MECH + MAX_FILTER_ORDER;
type State = [f64; STATE_LEN];
/// The mechanical part of [`State`], the only part the Runge–Kutta stages need.
type Mech = [f64; MECH];
/// The accelerometer filter part of [`State`].
type FilterState = [f64; MAX_FILTER_ORDER];
/// Most stages of any [`RungeKutta`] method.
const MAX_STAGES: usize = 7;

fn split(x: &State) -> (&Mech, &FilterState) {
    let (m, f) = x.split_at(MECH);
    (
        m.try_into().expect("MECH states"),
        f.try_into().expect("filter states"),
    )
}

fn split_mut(x: &mut State) -> (&mut Mech, &mut FilterState) {
    let (m, f) = x.split_at_mut(MECH);
    (
        m.try_into().expect("MECH states"),
        f.try_into().expect("filter states"),
    )
}

const THETA1: usize = 0;
const OMEGA1: usize = 1;
const THETA2: usize = 2;
const OMEGA2: usize = 3;
const Y1: usize = 4;
const V1: usize = 5;
const Y2: usize = 6;
const V2: usize = 7;

/// Step refinement next to a smoothness break (see `GearDynamics::rk_step`).
const KINK_REFINEMENT: f64 = 32.0;

/// Default internal step, s: one sample of the paper's 51.2 kHz acquisition (see
/// [`DynamicsParams::max_step`]).
pub const DEFAULT_MAX_STEP: f64 = 1.0 / 51_200.0;

/// Default Runge–Kutta steps per internal step (see [`DynamicsParams::rk_substeps`]).
pub const DEFAULT_RK_SUBSTEPS: u32 = 4;
/// Default largest h·|λ| of a Taylor step (see [`DynamicsParams::taylor_h_omega`]).
pub const DEFAULT_TAYLOR_H_OMEGA: f64 = 1.35;

/// Most Runge–Kutta steps per internal step.
pub const MAX_RK_SUBSTEPS: u32 = 1024;

/// Most integrator steps (substeps, breakpoint trials and secant iterates) one
/// [`GearDynamics::advance`] may take, ≈ 160 s of simulated time with Taylor steps of
/// [`DEFAULT_MAX_STEP`] (≈ 40 s with the default Runge–Kutta substeps). Without
/// it a host passing `h = 1e10 s`, `max_step = 1e-300 s` or a torque of 1e12 N·m (the pinion
/// then crosses ~10⁸ breakpoints per step) would hang in a single call.
pub const MAX_STEPS_PER_ADVANCE: u64 = 1 << 23;

/// Most tooth entry/exit breakpoints one [`GearDynamics::advance`] may cross, ≈ 15 s of
/// simulated time at the default 30 Hz (two per mesh period); each costs a root search, so
/// this bounds the runaway-speed case much tighter than [`MAX_STEPS_PER_ADVANCE`] would.
pub const MAX_BREAKPOINTS_PER_ADVANCE: u64 = 1 << 14;

/// What the dynamics needs of the gear geometry: base radii and tooth numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshGeometry {
    /// Pinion base-circle radius r_b1, m.
    pub pinion_base_radius: f64,
    /// Gear base-circle radius r_b2, m.
    pub gear_base_radius: f64,
    /// Pinion tooth number z1.
    pub pinion_teeth: u32,
    /// Gear tooth number z2.
    pub gear_teeth: u32,
}

impl MeshGeometry {
    /// Validates the geometry (radii finite and positive, tooth numbers positive).
    pub fn validate(&self) -> Result<(), DynamicsError> {
        positive("pinion_base_radius", self.pinion_base_radius)?;
        positive("gear_base_radius", self.gear_base_radius)?;
        if self.pinion_teeth == 0 {
            return Err(DynamicsError::InvalidParameter {
                name: "pinion_teeth",
                value: 0.0,
                reason: "must be positive",
            });
        }
        if self.gear_teeth == 0 {
            return Err(DynamicsError::InvalidParameter {
                name: "gear_teeth",
                value: 0.0,
                reason: "must be positive",
            });
        }
        Ok(())
    }

    /// Equivalent mass of the torsional mesh mode, m_e = I1·I2/(I1·r_b2² + I2·r_b1²), kg.
    pub fn equivalent_mass(&self, pinion_inertia: f64, gear_inertia: f64) -> f64 {
        let (r1, r2) = (self.pinion_base_radius, self.gear_base_radius);
        pinion_inertia * gear_inertia / (pinion_inertia * r2 * r2 + gear_inertia * r1 * r1)
    }
}

impl From<&GearPair> for MeshGeometry {
    fn from(pair: &GearPair) -> Self {
        Self {
            pinion_base_radius: pair.pinion().base_radius(),
            gear_base_radius: pair.gear().base_radius(),
            pinion_teeth: pair.pinion().teeth(),
            gear_teeth: pair.gear().teeth(),
        }
    }
}

/// Mass (kg) and polar moment of inertia (kg·m²) of a solid steel-like annulus.
pub fn annulus_mass_inertia(
    outer_radius: f64,
    inner_radius: f64,
    face_width: f64,
    density: f64,
) -> (f64, f64) {
    let (ro2, ri2) = (outer_radius * outer_radius, inner_radius * inner_radius);
    let mass = density * std::f64::consts::PI * (ro2 - ri2) * face_width;
    (mass, 0.5 * mass * (ro2 + ri2))
}

/// Physical and numerical parameters of the 4-DOF model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsParams {
    /// Pinion mass m1, kg.
    pub pinion_mass: f64,
    /// Pinion polar moment of inertia I1, kg·m².
    pub pinion_inertia: f64,
    /// Gear mass m2, kg.
    pub gear_mass: f64,
    /// Gear polar moment of inertia I2, kg·m².
    pub gear_inertia: f64,
    /// Pinion bearing stiffness k1 along the line of action, N/m.
    pub pinion_bearing_stiffness: f64,
    /// Gear bearing stiffness k2, N/m.
    pub gear_bearing_stiffness: f64,
    /// Pinion bearing damping c1, N·s/m.
    pub pinion_bearing_damping: f64,
    /// Gear bearing damping c2, N·s/m.
    pub gear_bearing_damping: f64,
    /// Mesh damping ratio ζ (c_m = 2ζ·sqrt(k̄·m_e)), dimensionless.
    pub mesh_damping_ratio: f64,
    /// Internal step, s: the grid of committed states, independent of the communication
    /// points. The default, 1/51 200 s, is one Taylor step (order 12) within h·|λ| ≤ 1.35 for the
    /// fastest eigenvalue (the highest mode at the largest stiffness); the Taylor integrator
    /// splits a step into equal substeps when the model is faster or the pinion would rotate
    /// beyond its stiffness cell. Convergence figures: `examples/bench_dynamics.rs` and the
    /// README.
    pub max_step: f64,
    /// How the internal steps are integrated.
    pub integrator: Integrator,
    /// Runge–Kutta method of the Runge–Kutta steps (the [`Integrator::RungeKutta`]
    /// integrator, and the Taylor integrator's steps next to pit edges or when the teeth may
    /// separate).
    pub method: RungeKutta,
    /// Runge–Kutta steps per internal step (shortened 32-fold within two of them of a pit
    /// edge). The default 4 gives 4.9 µs steps, h·ω = 0.31 for the highest mode.
    pub rk_substeps: u32,
    /// Largest h·|λ| of a Taylor step for the fastest eigenvalue λ of the model (the highest
    /// mode at the largest stiffness, or the filter poles); longer internal steps are split
    /// into equal Taylor steps. The default 1.35 truncates the order-12 series at
    /// 1.35^13/13! ≈ 7·10⁻⁹ of that motion per step and lets one step span the default
    /// internal step.
    pub taylor_h_omega: f64,
    /// Accelerometer filter.
    pub sensor: SensorParams,
}

/// How the internal steps are integrated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Taylor series of order 12 on polynomial cells of the stiffness (the default): exact
    /// splits at tooth entry/exit by Newton's method on the series; Runge–Kutta next to pit
    /// edges (square-root edges that no polynomial follows), when the teeth may separate,
    /// and on a stiffness that does not repeat every revolution.
    #[default]
    TaylorSeries,
    /// [`DynamicsParams::rk_substeps`] steps of [`DynamicsParams::method`] per internal
    /// step everywhere: the reference the Taylor integrator is checked against.
    RungeKutta,
}

/// Explicit Runge–Kutta methods available for the substeps; both keep their order across
/// the stiffness jumps because the steps split there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RungeKutta {
    /// Classic fourth-order method, 4 stages.
    Classic4,
    /// Butcher's sixth-order method, 7 stages (the default): ~2× the cost of an RK4 step and
    /// ~100× more accurate at the default 4.9 µs Runge–Kutta step.
    #[default]
    Butcher6,
}

/// Density of steel used by [`DynamicsParams::default`], kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;

impl DynamicsParams {
    /// Bodies as solid annuli between pitch radius and bore radius of face width `face_width`
    /// (m) and `density` (kg/m³); bearings and damping at the defaults
    /// (k1 = k2 = 6.56·10⁸ N/m, c1 = c2 = 1.8·10³ N·s/m, ζ = 0.07, Meng et al. 2020).
    pub fn from_dimensions(
        pinion_pitch_radius: f64,
        pinion_bore_radius: f64,
        gear_pitch_radius: f64,
        gear_bore_radius: f64,
        face_width: f64,
        density: f64,
    ) -> Self {
        let (m1, i1) =
            annulus_mass_inertia(pinion_pitch_radius, pinion_bore_radius, face_width, density);
        let (m2, i2) =
            annulus_mass_inertia(gear_pitch_radius, gear_bore_radius, face_width, density);
        Self {
            pinion_mass: m1,
            pinion_inertia: i1,
            gear_mass: m2,
            gear_inertia: i2,
            pinion_bearing_stiffness: 6.56e8,
            gear_bearing_stiffness: 6.56e8,
            pinion_bearing_damping: 1.8e3,
            gear_bearing_damping: 1.8e3,
            mesh_damping_ratio: 0.07,
            max_step: DEFAULT_MAX_STEP,
            integrator: Integrator::default(),
            method: RungeKutta::default(),
            rk_substeps: DEFAULT_RK_SUBSTEPS,
            taylor_h_omega: DEFAULT_TAYLOR_H_OMEGA,
            sensor: SensorParams::default(),
        }
    }

    /// Bodies of `pair` as solid annuli between pitch and bore radius over the face width, of
    /// `density` (kg/m³); bearing and damping defaults as in
    /// [`from_dimensions`](Self::from_dimensions).
    pub fn from_geometry(pair: &GearPair, density: f64) -> Self {
        Self::from_dimensions(
            pair.pinion().pitch_radius(),
            pair.pinion().bore_radius(),
            pair.gear().pitch_radius(),
            pair.gear().bore_radius(),
            pair.params().face_width,
            density,
        )
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        positive("pinion_mass", self.pinion_mass)?;
        positive("pinion_inertia", self.pinion_inertia)?;
        positive("gear_mass", self.gear_mass)?;
        positive("gear_inertia", self.gear_inertia)?;
        positive("pinion_bearing_stiffness", self.pinion_bearing_stiffness)?;
        positive("gear_bearing_stiffness", self.gear_bearing_stiffness)?;
        non_negative("pinion_bearing_damping", self.pinion_bearing_damping)?;
        non_negative("gear_bearing_damping", self.gear_bearing_damping)?;
        non_negative("mesh_damping_ratio", self.mesh_damping_ratio)?;
        positive("max_step", self.max_step)?;
        if !(self.taylor_h_omega > 0.0 && self.taylor_h_omega <= 4.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "taylor_h_omega",
                value: self.taylor_h_omega,
                reason: "must be in (0, 4]",
            });
        }
        if !(1..=MAX_RK_SUBSTEPS).contains(&self.rk_substeps) {
            return Err(DynamicsError::InvalidParameter {
                name: "rk_substeps",
                value: f64::from(self.rk_substeps),
                reason: "must be between 1 and 1024",
            });
        }
        ButterworthLowPass::new(self.sensor)?;
        Ok(())
    }
}

impl Default for DynamicsParams {
    /// The reconstructed 18/47, m = 3.5 mm pair: pitch radii 31.5 / 82.25 mm, bores 15 / 25 mm,
    /// face width 20 mm, steel (m1 ≈ 0.3784 kg, I1 ≈ 2.3032·10⁻⁴ kg·m², m2 ≈ 3.0285 kg,
    /// I2 ≈ 1.1190·10⁻² kg·m²).
    fn default() -> Self {
        Self::from_dimensions(0.0315, 0.015, 0.08225, 0.025, 0.020, STEEL_DENSITY)
    }
}

/// Errors of the dynamics: bad parameters or inputs, bad step sizes, a diverged state.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    /// A parameter or input is out of range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name as in [`DynamicsParams`] / the method's arguments.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The accelerometer parameters are invalid.
    #[error("invalid sensor parameters: {0}")]
    Sensor(#[from] SensorError),
    /// The communication step is not finite and positive.
    #[error("invalid step size h = {0} s: must be finite and positive")]
    InvalidStep(f64),
    /// The state became NaN or infinite during the step; the state before the step is kept.
    #[error("state became non-finite during the step from t = {time} s (h = {step} s)")]
    NonFinite {
        /// Time at the start of the failed step, s.
        time: f64,
        /// Requested step, s.
        step: f64,
    },
    /// The step would take more than [`MAX_STEPS_PER_ADVANCE`] integrator steps (a huge `h`,
    /// a tiny `max_step`) or cross more than [`MAX_BREAKPOINTS_PER_ADVANCE`] breakpoints (a
    /// runaway speed); the state before the step is kept.
    #[error(
        "the step from t = {time} s (h = {step} s) needs more than {MAX_STEPS_PER_ADVANCE} \
         integrator steps (max_step = {max_step} s) or crosses more than \
         {MAX_BREAKPOINTS_PER_ADVANCE} tooth breakpoints; use shorter communication steps"
    )]
    TooManySteps {
        /// Time at the start of the refused step, s.
        time: f64,
        /// Requested step, s.
        step: f64,
        /// The largest internal step in effect, s.
        max_step: f64,
    },
    /// The time or the step grid of the state is not usable (non-finite, a grid step that is
    /// not positive, a grid point far behind the time): a corrupt snapshot was restored. The
    /// step is refused before any work.
    #[error(
        "the model's clock is corrupt (t = {time} s, residual {residual} s, grid point at \
         {grid_time} s, grid step {grid_step} s); restore a valid state or initialize"
    )]
    InvalidClock {
        /// Time, s.
        time: f64,
        /// Its rounding residual, s.
        residual: f64,
        /// Time of the committed grid point, s.
        grid_time: f64,
        /// Grid step, s.
        grid_step: f64,
    },
}

fn positive(name: &'static str, value: f64) -> Result<(), DynamicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::InvalidParameter {
            name,
            value,
            reason: "must be finite and positive",
        })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), DynamicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::InvalidParameter {
            name,
            value,
            reason: "must be finite and non-negative",
        })
    }
}

fn finite(name: &'static str, value: f64) -> Result<(), DynamicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// Everything `advance` depends on, as plain numbers: a snapshot for FMI get/set FMU state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsState {
    /// Model time, s.
    pub time: f64,
    /// Rounding residual of `time`, s: `time + time_residual` is the exact sum of the
    /// communication steps since the start (see [`GearDynamics::advance`]).
    pub time_residual: f64,
    /// Pinion angle θ1 (rad, unreduced), speed ω1 (rad/s).
    pub pinion_phi: f64,
    /// Pinion speed ω1, rad/s.
    pub pinion_w: f64,
    /// Gear angle θ2, rad.
    pub gear_phi: f64,
    /// Gear speed ω2, rad/s.
    pub gear_w: f64,
    /// Pinion translation y1, m.
    pub pinion_y: f64,
    /// Pinion translational velocity, m/s.
    pub pinion_v_y: f64,
    /// Gear translation y2, m.
    pub gear_y: f64,
    /// Gear translational velocity, m/s.
    pub gear_v_y: f64,
    /// Accelerometer filter states (unused tail entries are zero).
    pub filter: [f64; MAX_FILTER_ORDER],
    /// Accelerating torque on the pinion shaft T1, N·m.
    pub pinion_torque: f64,
    /// Accelerating torque on the gear shaft T2, N·m.
    pub gear_torque: f64,
    /// Time where the internal step grid was last anchored (start, input change, or tooth
    /// entry/exit), s.
    pub grid_anchor_time: f64,
    /// Internal steps taken since the anchor (an integer stored as f64); the grid point is
    /// at `grid_anchor_time + grid_steps·grid_step`.
    pub grid_steps: f64,
    /// Internal step length since the anchor, s.
    pub grid_step: f64,
    /// Integrated state (8 mechanical + filter states) at that grid point.
    pub grid_state: [f64; STATE_LEN],
}

const GRID_OFFSET: usize = 1 + MECH + MAX_FILTER_ORDER + 2;
/// Position of the time residual, after the grid state.
const RESIDUAL_OFFSET: usize = GRID_OFFSET + GRID_HEADER + STATE_LEN;
/// Grid fields before the grid state: anchor time, steps, step length.
const GRID_HEADER: usize = 3;

impl DynamicsState {
    /// Length of the [`to_array`](Self::to_array) form.
    pub const LEN: usize = RESIDUAL_OFFSET + 1;

    /// Flat form: time, the 8 mechanical states, the filter states, T1, T2, grid anchor time,
    /// grid steps, grid step, grid state, time residual.
    pub fn to_array(&self) -> [f64; Self::LEN] {
        let mut a = [0.0; Self::LEN];
        a[0] = self.time;
        a[1..1 + MECH].copy_from_slice(&self.mechanical());
        a[1 + MECH..1 + MECH + MAX_FILTER_ORDER].copy_from_slice(&self.filter);
        a[GRID_OFFSET - 2] = self.pinion_torque;
        a[GRID_OFFSET - 1] = self.gear_torque;
        a[GRID_OFFSET] = self.grid_anchor_time;
        a[GRID_OFFSET + 1] = self.grid_steps;
        a[GRID_OFFSET + 2] = self.grid_step;
        a[GRID_OFFSET + GRID_HEADER..RESIDUAL_OFFSET].copy_from_slice(&self.grid_state);
        a[RESIDUAL_OFFSET] = self.time_residual;
        a
    }

    /// Inverse of [`to_array`](Self::to_array), bit-exact.
    pub fn from_array(a: &[f64; Self::LEN]) -> Self {
        let mut filter = [0.0; MAX_FILTER_ORDER];
        filter.copy_from_slice(&a[1 + MECH..1 + MECH + MAX_FILTER_ORDER]);
        let mut grid_state = [0.0; STATE_LEN];
        grid_state.copy_from_slice(&a[GRID_OFFSET + GRID_HEADER..RESIDUAL_OFFSET]);
        Self {
            time: a[0],
            time_residual: a[RESIDUAL_OFFSET],
            pinion_phi: a[1 + THETA1],
            pinion_w: a[1 + OMEGA1],
            gear_phi: a[1 + THETA2],
            gear_w: a[1 + OMEGA2],
            pinion_y: a[1 + Y1],
            pinion_v_y: a[1 + V1],
            gear_y: a[1 + Y2],
            gear_v_y: a[1 + V2],
            filter,
            pinion_torque: a[GRID_OFFSET - 2],
            gear_torque: a[GRID_OFFSET - 1],
            grid_anchor_time: a[GRID_OFFSET],
            grid_steps: a[GRID_OFFSET + 1],
            grid_step: a[GRID_OFFSET + 2],
            grid_state,
        }
    }

    fn mechanical(&self) -> [f64; MECH] {
        [
            self.pinion_phi,
            self.pinion_w,
            self.gear_phi,
            self.gear_w,
            self.pinion_y,
            self.pinion_v_y,
            self.gear_y,
            self.gear_v_y,
        ]
    }
}

/// Model outputs at the current state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsOutputs {
    /// Model time, s.
    pub time: f64,
    /// Pinion angle θ1, rad (unreduced).
    pub pinion_phi: f64,
    /// Pinion speed ω1, rad/s.
    pub pinion_w: f64,
    /// Gear angle θ2, rad.
    pub gear_phi: f64,
    /// Gear speed ω2, rad/s.
    pub gear_w: f64,
    /// Pinion translation y1, m.
    pub pinion_y: f64,
    /// Pinion translational velocity, m/s.
    pub pinion_v_y: f64,
    /// Pinion translational acceleration ÿ1 (point value), m/s².
    pub pinion_a_y: f64,
    /// Accelerometer signal: ÿ1 through the anti-aliasing low-pass, m/s².
    pub sensor_a_y: f64,
    /// Gear translation y2, m.
    pub gear_y: f64,
    /// Gear translational velocity, m/s.
    pub gear_v_y: f64,
    /// Gear translational acceleration ÿ2, m/s².
    pub gear_a_y: f64,
    /// Mesh force F (0 when the teeth separate), N.
    pub mesh_force: f64,
    /// Mesh stiffness k(θ1), N/m.
    pub mesh_stiffness: f64,
    /// Dynamic transmission error δ, m.
    pub mesh_dte: f64,
    /// Tooth pairs in contact at θ1.
    pub pairs_in_contact: u32,
}

/// How [`GearDynamics::integrate_to`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Integration {
    Done,
    NonFinite,
    OverBudget,
}

/// `time + residual + h` as a rounded sum and its new residual: the communication time is
/// kept by compensated (two-sum) summation, so n steps of h sum to n·h rounded once, not to
/// n roundings. A master that steps by a multiple of the internal step then lands on grid
/// points (to an ulp) however long it runs, where plain summation would drift by thousands
/// of ulp and leave a partial step at every communication point.
fn compensated_sum(time: f64, residual: f64, h: f64) -> (f64, f64) {
    let sum = time + h;
    let h_part = sum - time;
    let error = (time - (sum - h_part)) + (h - h_part);
    let low = residual + error;
    let rounded = sum + low;
    (rounded, low - (rounded - sum))
}

/// How far (s) a communication point may lie from a grid point and still be taken as that
/// grid point: a few ulp of the time, the rounding of the time label itself. The state moves
/// by ẋ·(that), about 10⁻¹⁰ of the fastest mode's amplitude at 10 s, far below the method's
/// error.
fn grid_snap(target: f64) -> f64 {
    4.0 * f64::EPSILON * target.abs()
}

/// Whether every entry of `x` is finite: x·0 is 0 for a finite x and NaN for ±∞ or NaN, and
/// a sum with a NaN is NaN. Summed in two lanes, this check of every grid step took 74
/// instructions per communication step fewer than testing the entries one by one (callgrind,
/// the default run).
#[inline(always)]
fn all_finite(x: &State) -> bool {
    let mut acc = Pair::ZERO;
    for c in x.chunks_exact(2) {
        acc = acc + Pair::new(c[0], c[1]) * 0.0;
    }
    acc.lo() + acc.hi() == 0.0
}

/// Whether the work since `before` (plus `trials` substeps) exceeds the per-advance budget.
fn over_budget(stats: &IntegratorStats, before: &IntegratorStats, trials: u64) -> bool {
    trials + (stats.event_iterations - before.event_iterations) > MAX_STEPS_PER_ADVANCE
        || stats.events - before.events > MAX_BREAKPOINTS_PER_ADVANCE
}

/// Counters of the integrator's work (not part of the state).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IntegratorStats {
    /// Accepted steps (Taylor and Runge–Kutta), including those ending on a breakpoint.
    pub substeps: u64,
    /// Of those, Taylor steps.
    pub taylor_steps: u64,
    /// Breakpoint crossings located.
    pub events: u64,
    /// Runge–Kutta steps spent locating them (trial steps and secant iterates; a Taylor
    /// step locates its crossing on its own series).
    pub event_iterations: u64,
}

/// Precomputed coefficients of the right-hand side.
#[derive(Clone, Copy, Debug)]
struct Coefficients {
    rb1: f64,
    rb2: f64,
    inv_i1: f64,
    inv_i2: f64,
    inv_m1: f64,
    inv_m2: f64,
    k1: f64,
    k2: f64,
    c1: f64,
    c2: f64,
    mesh_damping: f64,
}

/// The 4-DOF gear pair with its accelerometer, advanced by Taylor-series or Runge–Kutta steps
/// split at every tooth entry/exit and pit edge.
#[derive(Clone, Debug)]
pub struct GearDynamics<S: MeshStiffness> {
    stiffness: S,
    geometry: MeshGeometry,
    params: DynamicsParams,
    filter: ButterworthLowPass,
    /// The filter step as a linear map for the two Runge–Kutta step lengths (see `rk_step`).
    filter_maps: [FilterMap; 2],
    /// The stiffness as polynomial cells for the Taylor steps (`None`: Runge–Kutta only).
    cells: Option<Arc<StiffnessCells>>,
    /// Longest Taylor step, s: [`DynamicsParams::taylor_h_omega`] over the fastest
    /// eigenvalue (0: no Taylor steps, see `set_taylor_max_step`).
    taylor_max_step: f64,
    coef: Coefficients,
    /// The same, as the Taylor recurrence uses them.
    recurrence: taylor::Recurrence,
    /// The filter's Taylor step over one internal step ([`DynamicsParams::max_step`]).
    taylor_filter_map: FilterStepMap,
    /// sqrt(k̄·m_e), N·s/m: c_m = 2ζ times it.
    mesh_damping_scale: f64,
    pinion_torque: f64,
    gear_torque: f64,
    /// Pinion angles in [0, 2π) where the stiffness is continuous but not smooth (pit edges
    /// of tooth 0), sorted; steps split there as at the segment ends.
    kinks: Vec<f64>,
    /// The committed internal step grid.
    grid: Grid,
    /// The Taylor series of the first step from the grid point, once computed: a partial
    /// step to a communication point evaluates it, and the commit of the grid step sums it
    /// (every whole grid step is computed here, and is scratch for the rest), with the cell
    /// it started in. Derived data (a function of the grid state), so not part of the
    /// snapshot.
    pending: RefCell<Box<PendingStep>>,
    /// Communication time, s.
    time: f64,
    /// Its rounding residual, s (compensated summation of the steps).
    time_residual: f64,
    /// State at `time`, reached from the grid point by a partial step (not committed).
    x: State,
    /// Segment of `x` (see `locate`).
    segment: ContactSegment,
    /// Smooth window of `x`: the part of `segment` between two kinks.
    window: Window,
    stats: IntegratorStats,
}

/// A stretch of pinion angle [start, end) inside one segment and between two kinks, on which
/// the stiffness is smooth.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    start: f64,
    end: f64,
}

impl Window {
    fn contains(&self, theta: f64) -> bool {
        theta >= self.start && theta < self.end
    }
}

/// θ1 at the end of a Taylor step if the step is valid throughout: the teeth stay in contact
/// and θ1 stays where the stiffness polynomial holds. Inlined into every grid step (0.7 % of
/// the benchmark's time when it was a call).
#[inline]
fn series_fits(series: &Series, local: &cells::Local) -> Option<f64> {
    let theta_end = series.theta1_end();
    let fits = series.delta_lower_bound > 0.0
        && theta_end >= local.reach_lo
        && theta_end <= local.reach_hi;
    fits.then_some(theta_end)
}

/// What [`GearDynamics::whole_step_series`] left in its series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum WholeStep {
    /// The series of the whole step, and one Taylor step takes that step.
    Fits,
    /// The series of the whole step, which leaves its window or its cell's reach, or
    /// separates the teeth.
    Leaves,
    /// Nothing: no Taylor step can be planned from the grid point.
    NotComputed,
}

/// A Taylor step of a whole internal step from the grid point `steps` (boxed and filled in
/// place: the series is about 1 kB).
#[derive(Clone, Debug)]
struct PendingStep {
    steps: Option<u64>,
    series: Series,
    /// The cell of the last whole step's start (see [`StiffnessCells::local`]).
    cell_hint: usize,
}

/// The committed part of the integration: a state on the internal step grid.
#[derive(Clone, Copy, Debug)]
struct Grid {
    anchor_time: f64,
    steps: u64,
    /// Step length since the anchor (max_step).
    step: f64,
    x: State,
    /// Segment and window of `x`.
    segment: ContactSegment,
    window: Window,
}

impl Grid {
    /// Time of grid point `steps`, s.
    #[inline]
    fn time_of(&self, steps: u64) -> f64 {
        // Through i64: f64 from u64 has no single SSE2 instruction, from i64 it has (a count
        // of steps never reaches 2⁶³).
        self.anchor_time + steps as i64 as f64 * self.step
    }
}

/// A state being integrated, with its segment and smooth window.
#[derive(Clone, Copy, Debug)]
struct Cursor {
    x: State,
    segment: ContactSegment,
    window: Window,
}

impl Cursor {
    fn at(grid: &Grid) -> Self {
        Self {
            x: grid.x,
            segment: grid.segment,
            window: grid.window,
        }
    }
}

/// Work counters of one `advance`, for its budget.
struct Work {
    stats: IntegratorStats,
    before: IntegratorStats,
    trials: u64,
}

/// Result of an attempted Taylor step.
enum Taylor {
    /// Taken, of this length (s).
    Taken(f64),
    /// Not possible: the stiffness cell is rough (next to a pit edge).
    Rough,
    /// Not possible for another reason (no cells, the teeth may separate, the step would
    /// leave the cell's reach).
    NotHere,
}

/// Most Taylor steps one internal step may need for the model's fastest rate; beyond it the
/// Taylor integrator is not used.
const MAX_TAYLOR_STEPS_PER_STEP: f64 = 64.0;

/// Most Taylor steps the rest of an internal step may be split into: next to a pit edge,
/// where the cells are narrowest, about 800 at 30 Hz.
const MAX_TAYLOR_PIECES: f64 = 4096.0;

/// Share of a cell's remaining reach a Taylor step may plan to rotate through: the rest is
/// kept for the change of ω1 within the step.
const ROOM_SHARE: f64 = 0.9;

/// Rotation of a Runge–Kutta step in a rough cell, rad: half the narrowest cell. Against a
/// Butcher6 reference at a 64× shorter step (`examples/bench_dynamics.rs`) the largest error
/// of the default run is the same (1.9·10⁻⁸ of v1) as with steps of an eighth of a 4× wider
/// rough cell, at a quarter of the Runge–Kutta steps.
const ROUGH_STEP_ANGLE: f64 = cells::MIN_CELL_WIDTH / 2.0;

/// Result of one attempted substep.
enum Substep {
    /// The whole length was integrated inside the segment.
    Full,
    /// The step stopped on a breakpoint after this length (s); the segment has changed.
    Breakpoint(f64),
}

/// Forces and accelerations at one state.
#[derive(Clone, Copy, Debug)]
struct Eval {
    delta: f64,
    mesh_force: f64,
    stiffness: f64,
    a1: f64,
    a2: f64,
}

impl<S: MeshStiffness> GearDynamics<S> {
    /// Builds the model. `healthy_mean_stiffness` (N/m) is k̄ of the healthy pair, used for the
    /// mesh damping. The state starts at rest at θ1 = 0 with zero torque; call
    /// [`initialize`](Self::initialize).
    pub fn new(
        geometry: impl Into<MeshGeometry>,
        stiffness: S,
        healthy_mean_stiffness: f64,
        params: DynamicsParams,
    ) -> Result<Self, DynamicsError> {
        Self::new_with_smoothness_breaks(geometry, stiffness, healthy_mean_stiffness, params, &[])
    }

    /// [`new`](Self::new) with the steps also split where θ1 crosses any of `angles` (see
    /// [`with_smoothness_breaks`](Self::with_smoothness_breaks)), the stiffness cells built
    /// once for them.
    pub fn new_with_smoothness_breaks(
        geometry: impl Into<MeshGeometry>,
        stiffness: S,
        healthy_mean_stiffness: f64,
        params: DynamicsParams,
        angles: &[f64],
    ) -> Result<Self, DynamicsError> {
        let kinks = reduced_breaks(angles)?;
        let geometry = geometry.into();
        geometry.validate()?;
        params.validate()?;
        positive("healthy_mean_stiffness", healthy_mean_stiffness)?;
        let filter = ButterworthLowPass::new(params.sensor)?;
        let m_e = geometry.equivalent_mass(params.pinion_inertia, params.gear_inertia);
        let mesh_damping_scale = (healthy_mean_stiffness * m_e).sqrt();
        let coef = Coefficients {
            rb1: geometry.pinion_base_radius,
            rb2: geometry.gear_base_radius,
            inv_i1: 1.0 / params.pinion_inertia,
            inv_i2: 1.0 / params.gear_inertia,
            inv_m1: 1.0 / params.pinion_mass,
            inv_m2: 1.0 / params.gear_mass,
            k1: params.pinion_bearing_stiffness,
            k2: params.gear_bearing_stiffness,
            c1: params.pinion_bearing_damping,
            c2: params.gear_bearing_damping,
            mesh_damping: 2.0 * params.mesh_damping_ratio * mesh_damping_scale,
        };
        let segment = stiffness.segment_at(0.0);
        let window = Window {
            start: segment.start,
            end: segment.end,
        };
        let rk_step = params.max_step / f64::from(params.rk_substeps);
        let recurrence = taylor::Recurrence::new(&coef, &filter);
        let mut dynamics = Self {
            stiffness,
            geometry,
            params,
            filter,
            filter_maps: [rk_step, rk_step / KINK_REFINEMENT]
                .map(|step| FilterMap::new(&filter, params.method, step)),
            cells: None,
            taylor_max_step: 0.0,
            pending: RefCell::new(Box::new(PendingStep {
                steps: None,
                series: Series::zeroed(),
                cell_hint: 0,
            })),
            recurrence,
            taylor_filter_map: FilterStepMap::new(&recurrence, params.max_step),
            coef,
            mesh_damping_scale,
            pinion_torque: 0.0,
            gear_torque: 0.0,
            kinks,
            grid: Grid {
                anchor_time: 0.0,
                steps: 0,
                step: params.max_step,
                x: [0.0; STATE_LEN],
                segment,
                window,
            },
            time: 0.0,
            time_residual: 0.0,
            x: [0.0; STATE_LEN],
            segment,
            window,
            stats: IntegratorStats::default(),
        };
        dynamics.build_cells();
        dynamics.initialize(0.0, 0.0, 0.0, 0.0)?;
        Ok(dynamics)
    }

    /// Tabulates the stiffness as polynomial cells (between the segment ends and kinks) for
    /// the Taylor integrator, and the longest Taylor step the model's fastest eigenvalue
    /// allows.
    fn build_cells(&mut self) {
        self.pending.get_mut().steps = None;
        self.cells = (self.params.integrator == Integrator::TaylorSeries
            && self.stiffness.repeats_every_revolution())
        .then(|| Arc::new(StiffnessCells::build(&self.stiffness, &self.kinks)));
        self.set_taylor_max_step();
    }

    /// The longest Taylor step from the fastest rate of the model at its largest stiffness;
    /// 0 (no Taylor steps) without cells or for a model far faster than its grid: a
    /// near-massless body, say, would take thousands of Taylor steps per internal step, and
    /// Runge–Kutta is then the honest tool (it diverges at once, and the step is refused,
    /// instead of crawling).
    fn set_taylor_max_step(&mut self) {
        self.taylor_max_step = 0.0;
        if let Some(cells) = &self.cells {
            let rate =
                fastest_rate(&self.coef, cells.max_stiffness).max(self.filter.fastest_rate());
            let longest = self.params.taylor_h_omega / rate;
            if longest * MAX_TAYLOR_STEPS_PER_STEP >= self.params.max_step {
                self.taylor_max_step = longest;
            }
        }
    }

    /// Changes the mesh damping ratio ζ (a tunable parameter) in place: the state, the step
    /// grid and the stiffness cells stay, and the next steps use c_m = 2ζ·sqrt(k̄·m_e). The
    /// result is bit-identical to building the model anew with the new ratio and restoring
    /// the state with [`set_state`](Self::set_state), without that build's allocations and
    /// cells. The ratio must be finite and non-negative.
    pub fn set_mesh_damping_ratio(&mut self, ratio: f64) -> Result<(), DynamicsError> {
        non_negative("mesh_damping_ratio", ratio)?;
        self.params.mesh_damping_ratio = ratio;
        self.coef.mesh_damping = 2.0 * ratio * self.mesh_damping_scale;
        self.recurrence = taylor::Recurrence::new(&self.coef, &self.filter);
        self.set_taylor_max_step();
        self.pending.get_mut().steps = None;
        Ok(())
    }

    /// Starts a run at time 0: θ1 = `pinion_phi_start` (rad), ω1 = `pinion_w_start` (rad/s),
    /// ω2 = ω1·z1/z2, and y1, y2, δ at the (quasi-)static equilibrium under the torques for
    /// the stiffness at θ1: the mesh force that gives both bodies the same rigid-body
    /// acceleration along the line of action (F = T1/r_b1 when balanced), y1 = −F/k1,
    /// y2 = F/k2, δ = F/k(θ1) (teeth just touching if that force would pull). The filter is at
    /// rest at the resulting ÿ1 (zero), so the run starts without a filter transient.
    pub fn initialize(
        &mut self,
        pinion_phi_start: f64,
        pinion_w_start: f64,
        pinion_torque: f64,
        gear_torque: f64,
    ) -> Result<(), DynamicsError> {
        finite("pinion_phi_start", pinion_phi_start)?;
        finite("pinion_w_start", pinion_w_start)?;
        self.set_torques(pinion_torque, gear_torque)?;
        let c = self.coef;
        let (t1, t2) = (pinion_torque, gear_torque);
        let force = ((t1 * c.rb1 * c.inv_i1 - t2 * c.rb2 * c.inv_i2)
            / (c.rb1 * c.rb1 * c.inv_i1 + c.rb2 * c.rb2 * c.inv_i2))
            .max(0.0);
        let w2 = pinion_w_start * f64::from(self.geometry.pinion_teeth)
            / f64::from(self.geometry.gear_teeth);
        let (segment, window) = self.locate(pinion_phi_start, pinion_w_start >= 0.0);
        let k = self
            .stiffness
            .stiffness_on_segment(&segment, pinion_phi_start);
        positive("mesh_stiffness at pinion_phi_start", k)?;
        let y1 = -force / c.k1;
        let y2 = force / c.k2;
        let delta = force / k;
        let theta2 = (c.rb1 * pinion_phi_start + y1 - y2 - delta) / c.rb2;
        let mut x = [0.0; STATE_LEN];
        x[THETA1] = pinion_phi_start;
        x[OMEGA1] = pinion_w_start;
        x[THETA2] = theta2;
        x[OMEGA2] = w2;
        x[Y1] = y1;
        x[Y2] = y2;
        let a1 = self.evaluate(split(&x).0, &segment).a1;
        x[MECH..].copy_from_slice(&self.filter.rest_state(a1));
        self.x = x;
        self.time = 0.0;
        self.time_residual = 0.0;
        self.segment = segment;
        self.window = window;
        self.anchor_grid();
        Ok(())
    }

    /// Restarts the internal step grid at the current state.
    fn anchor_grid(&mut self) {
        self.pending.get_mut().steps = None;
        self.grid = Grid {
            anchor_time: self.time,
            steps: 0,
            step: self.params.max_step,
            x: self.x,
            segment: self.segment,
            window: self.window,
        };
    }

    /// Also splits the internal steps where θ1 crosses any of `angles` (rad, taken modulo
    /// 2π): angles where the stiffness is continuous but not smooth, such as the contact
    /// crossing a pit edge ([`pit_edge_angles`]). Between splits the error of the method keeps
    /// its order; across a √-type edge it would not.
    pub fn with_smoothness_breaks(mut self, angles: &[f64]) -> Result<Self, DynamicsError> {
        self.kinks = reduced_breaks(angles)?;
        self.build_cells();
        let state = self.state();
        self.set_state(&state);
        Ok(self)
    }

    /// The smoothness breaks in use, rad in [0, 2π).
    pub fn smoothness_breaks(&self) -> &[f64] {
        &self.kinks
    }

    /// Sets the accelerating torques T1 (pinion) and T2 (gear), N·m; they stay constant until
    /// the next call. A change restarts the internal step grid at the current time (setting
    /// the same values again changes nothing).
    pub fn set_torques(
        &mut self,
        pinion_torque: f64,
        gear_torque: f64,
    ) -> Result<(), DynamicsError> {
        finite("pinion_torque", pinion_torque)?;
        finite("gear_torque", gear_torque)?;
        if pinion_torque.to_bits() != self.pinion_torque.to_bits()
            || gear_torque.to_bits() != self.gear_torque.to_bits()
        {
            self.pinion_torque = pinion_torque;
            self.gear_torque = gear_torque;
            self.anchor_grid();
        }
        Ok(())
    }

    /// The parameters in use.
    pub fn params(&self) -> &DynamicsParams {
        &self.params
    }

    /// The geometry in use.
    pub fn geometry(&self) -> &MeshGeometry {
        &self.geometry
    }

    /// The mesh stiffness in use.
    pub fn stiffness(&self) -> &S {
        &self.stiffness
    }

    /// The accelerometer filter.
    pub fn sensor(&self) -> &ButterworthLowPass {
        &self.filter
    }

    /// Mesh damping coefficient c_m, N·s/m.
    pub fn mesh_damping(&self) -> f64 {
        self.coef.mesh_damping
    }

    /// Model time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Work counters since construction.
    pub fn stats(&self) -> IntegratorStats {
        self.stats
    }

    /// Snapshot of everything `advance` depends on.
    pub fn state(&self) -> DynamicsState {
        let x = &self.x;
        let mut filter = [0.0; MAX_FILTER_ORDER];
        filter.copy_from_slice(&x[MECH..]);
        DynamicsState {
            time: self.time,
            time_residual: self.time_residual,
            pinion_phi: x[THETA1],
            pinion_w: x[OMEGA1],
            gear_phi: x[THETA2],
            gear_w: x[OMEGA2],
            pinion_y: x[Y1],
            pinion_v_y: x[V1],
            gear_y: x[Y2],
            gear_v_y: x[V2],
            filter,
            pinion_torque: self.pinion_torque,
            gear_torque: self.gear_torque,
            grid_anchor_time: self.grid.anchor_time,
            grid_steps: self.grid.steps as f64,
            grid_step: self.grid.step,
            grid_state: self.grid.x,
        }
    }

    /// Restores a snapshot taken by [`state`](Self::state); the continuation is bit-identical.
    /// A non-finite snapshot is accepted here and reported by the next `advance`.
    pub fn set_state(&mut self, state: &DynamicsState) {
        self.pending.get_mut().steps = None;
        self.time = state.time;
        self.time_residual = state.time_residual;
        self.x[..MECH].copy_from_slice(&state.mechanical());
        self.x[MECH..].copy_from_slice(&state.filter);
        self.pinion_torque = state.pinion_torque;
        self.gear_torque = state.gear_torque;
        self.grid.anchor_time = state.grid_anchor_time;
        // Saturating float-to-int cast: a corrupt count cannot panic.
        self.grid.steps = state.grid_steps as u64;
        self.grid.step = state.grid_step;
        self.grid.x = state.grid_state;
        if self.x[THETA1].is_finite() {
            (self.segment, self.window) = self.locate(self.x[THETA1], self.x[OMEGA1] >= 0.0);
        }
        if self.grid.x[THETA1].is_finite() {
            (self.grid.segment, self.grid.window) =
                self.locate(self.grid.x[THETA1], self.grid.x[OMEGA1] >= 0.0);
        }
    }

    /// Restarts from the visible fields of `state` (time, mechanical and filter states,
    /// torques) with a new internal step grid anchored there; its grid fields are ignored.
    /// For starting from an edited or hand-made state; [`set_state`](Self::set_state) is the
    /// exact restore.
    pub fn restart_from(&mut self, state: &DynamicsState) {
        let mut s = *state;
        s.grid_anchor_time = state.time;
        s.grid_steps = 0.0;
        s.grid_step = self.params.max_step;
        s.grid_state[..MECH].copy_from_slice(&state.mechanical());
        s.grid_state[MECH..].copy_from_slice(&state.filter);
        self.set_state(&s);
    }

    /// The accelerometer signal at the current state, m/s²: `outputs().sensor_a_y` without
    /// the rest. For runs that record only the measured signal (spectra, sideband sweeps):
    /// [`outputs`](Self::outputs) evaluates the TVMS table and the mesh force, about an eighth
    /// of the cost of a 51.2 kHz run (`examples/bench_dynamics.rs`).
    pub fn sensor_a_y(&self) -> f64 {
        self.filter.output(&self.x[MECH..])
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> DynamicsOutputs {
        let x = &self.x;
        let e = self.evaluate(split(x).0, &self.segment);
        DynamicsOutputs {
            time: self.time,
            pinion_phi: x[THETA1],
            pinion_w: x[OMEGA1],
            gear_phi: x[THETA2],
            gear_w: x[OMEGA2],
            pinion_y: x[Y1],
            pinion_v_y: x[V1],
            pinion_a_y: e.a1,
            sensor_a_y: self.sensor_a_y(),
            gear_y: x[Y2],
            gear_v_y: x[V2],
            gear_a_y: e.a2,
            mesh_force: e.mesh_force,
            mesh_stiffness: e.stiffness,
            mesh_dte: e.delta,
            pairs_in_contact: self.segment.pairs_in_contact,
        }
    }

    /// Advances the model by `h` seconds (a communication step). Allocation-free and
    /// deterministic. On error the state is left as it was before the call.
    ///
    /// The internal steps live on their own grid (anchored at the start and at input
    /// changes), untouched by communication points: the grid is advanced over every full
    /// internal step that ends by `t + h`, and the state at `t + h` is reached from the last
    /// grid point by a partial step that is not committed. With constant inputs the result at
    /// a time T is therefore the same whatever communication steps led there. The time is
    /// summed with compensation, and a communication point within a few ulp of a grid point
    /// is that grid point ([`grid_snap`]), so a master stepping by the internal step (or a
    /// multiple) never needs a partial step.
    pub fn advance(&mut self, h: f64) -> Result<(), DynamicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DynamicsError::InvalidStep(h));
        }
        let max_step = self.params.max_step;
        let too_many = DynamicsError::TooManySteps {
            time: self.time,
            step: h,
            max_step,
        };
        if h / max_step > MAX_STEPS_PER_ADVANCE as f64 {
            // Refused before any work: the full-length steps alone exceed the budget.
            return Err(too_many);
        }
        let (target, residual) = compensated_sum(self.time, self.time_residual, h);
        let grid_time = self.grid.time_of(self.grid.steps);
        let grid_step = self.grid.step;
        // A restored snapshot is accepted as it is, so its clock is checked here: a NaN time
        // or a grid far behind would otherwise spin through the whole step budget.
        let clock_ok = target.is_finite()
            && residual.is_finite()
            && grid_time.is_finite()
            && grid_step.is_finite()
            && grid_step > 0.0
            && (target - grid_time) / grid_step <= MAX_STEPS_PER_ADVANCE as f64;
        if !clock_ok {
            return Err(DynamicsError::InvalidClock {
                time: self.time,
                residual: self.time_residual,
                grid_time,
                grid_step,
            });
        }
        match self.integrate_to(target) {
            Integration::Done => {
                (self.time, self.time_residual) = (target, residual);
                Ok(())
            }
            Integration::NonFinite => Err(DynamicsError::NonFinite {
                time: self.time,
                step: h,
            }),
            Integration::OverBudget => Err(too_many),
        }
    }

    /// Commits grid steps up to `target`, then sets `x`, `segment` to the state at `target`.
    /// On a non-finite state or an exhausted work budget nothing is changed.
    fn integrate_to(&mut self, target: f64) -> Integration {
        let mut tried = match self.one_whole_step_to(target) {
            Ok(done) => return done,
            Err(tried) => tried,
        };
        let mut grid = self.grid;
        let mut work = Work {
            stats: self.stats,
            before: self.stats,
            trials: 0,
        };
        let step = grid.step;
        let pending = self.pending.get_mut();
        // Where the pending series was computed is only changed by this function, which
        // recomputes it from the same grid state (deterministic), so even one left by a failed
        // call is valid.
        let mut pending_steps = pending.steps;
        let snap = grid_snap(target);
        loop {
            let t_next = grid.time_of(grid.steps + 1);
            if t_next - target > snap {
                break;
            }
            // Most grid steps are one Taylor step: its series goes to the pending slot (where
            // a partial step may have put it already) and is summed there, in place.
            // What `one_whole_step_to` found holds for the first grid step only.
            let known = tried.take();
            let mut whole = WholeStep::Fits;
            if pending_steps != Some(grid.steps) {
                let slot = &mut *self.pending.borrow_mut();
                whole = known.unwrap_or_else(|| {
                    self.whole_step_series(&grid, (&mut slot.series, &mut slot.cell_hint))
                });
                pending_steps = (whole == WholeStep::Fits).then_some(grid.steps);
            }
            if pending_steps == Some(grid.steps) {
                let (xm, xf) = split_mut(&mut grid.x);
                let slot = self.pending.borrow();
                slot.series.end(xm);
                self.filter_end(&slot.series, xf);
                drop(slot);
                work.stats.substeps += 1;
                work.stats.taylor_steps += 1;
                if !all_finite(&grid.x) {
                    return Integration::NonFinite;
                }
                grid.steps += 1;
                continue;
            }
            let mut cursor = Cursor::at(&grid);
            // A step that leaves its window (a tooth entry or exit) starts with the series
            // just computed: the first substep is that same step, cut at the crossing.
            let ready = whole == WholeStep::Leaves;
            let result = self.integrate_interval_in_slot(&mut cursor, step, &mut work, ready);
            if result != Integration::Done {
                return result;
            }
            if !all_finite(&cursor.x) {
                return Integration::NonFinite;
            }
            (grid.x, grid.segment, grid.window) = (cursor.x, cursor.segment, cursor.window);
            grid.steps += 1;
        }
        // The partial step from the grid point to the target (not committed).
        let t_grid = grid.time_of(grid.steps);
        let mut partial = None;
        if target - t_grid > snap {
            let mut cursor = Cursor::at(&grid);
            let fraction = (target - t_grid) / step;
            let reuse = pending_steps == Some(grid.steps) || {
                let slot = &mut *self.pending.borrow_mut();
                let found = self.whole_step_series(&grid, (&mut slot.series, &mut slot.cell_hint))
                    == WholeStep::Fits;
                pending_steps = found.then_some(grid.steps);
                found
            };
            let evaluated = reuse && {
                let slot = self.pending.borrow();
                // The pending step ends inside the window; θ1 is monotonic over a step unless
                // ω1 ≈ 0, so the fraction's θ1 inside too suffices.
                let inside = grid.window.contains(slot.series.theta1_at(fraction).0);
                if inside {
                    let (xm, xf) = split_mut(&mut cursor.x);
                    slot.series.at(fraction, xm);
                    self.filter_at(&slot.series, fraction, xf);
                }
                inside
            };
            if !evaluated {
                pending_steps = None;
                let result =
                    self.integrate_interval_in_slot(&mut cursor, target - t_grid, &mut work, false);
                if result != Integration::Done {
                    self.pending.get_mut().steps = pending_steps;
                    return result;
                }
            }
            partial = Some(cursor);
        }
        self.pending.get_mut().steps = pending_steps;
        // Without a partial step the state is the grid point's: no copy through a cursor.
        let (x, segment, window) = match &partial {
            Some(cursor) => (&cursor.x, cursor.segment, cursor.window),
            None => (&grid.x, grid.segment, grid.window),
        };
        if !all_finite(x) {
            return Integration::NonFinite;
        }
        (self.x, self.segment, self.window) = (*x, segment, window);
        self.grid = grid;
        self.stats = work.stats;
        Integration::Done
    }

    /// The common case of [`integrate_to`](Self::integrate_to), in place: `target` is the next
    /// grid point and one Taylor step takes the grid step. The end state is checked before it
    /// is committed and nothing can fail after that, so the grid needs no copy to restore on
    /// an error. Otherwise nothing is changed, and the error says what the attempt left in
    /// the pending slot for the next grid step (`None`: not attempted).
    #[inline]
    fn one_whole_step_to(&mut self, target: f64) -> Result<Integration, Option<WholeStep>> {
        let grid = &self.grid;
        if (grid.time_of(grid.steps + 1) - target).abs() > grid_snap(target) {
            return Err(None);
        }
        let mut x = grid.x;
        {
            let slot = &mut *self.pending.borrow_mut();
            if slot.steps != Some(grid.steps) {
                let whole = self.whole_step_series(grid, (&mut slot.series, &mut slot.cell_hint));
                slot.steps = (whole == WholeStep::Fits).then_some(grid.steps);
                if whole != WholeStep::Fits {
                    return Err(Some(whole));
                }
            }
            let (xm, xf) = split_mut(&mut x);
            slot.series.end(xm);
            self.filter_end(&slot.series, xf);
        }
        if !all_finite(&x) {
            return Ok(Integration::NonFinite);
        }
        let grid = &mut self.grid;
        grid.x = x;
        grid.steps += 1;
        (self.x, self.segment, self.window) = (x, grid.segment, grid.window);
        self.stats.substeps += 1;
        self.stats.taylor_steps += 1;
        Ok(Integration::Done)
    }

    /// [`integrate_interval`](Self::integrate_interval) with the pending slot as the scratch
    /// for its series (the caller has given up the pending series); `ready`: the slot holds
    /// the series of one Taylor step of `len` from the cursor.
    fn integrate_interval_in_slot(
        &self,
        cursor: &mut Cursor,
        len: f64,
        work: &mut Work,
        ready: bool,
    ) -> Integration {
        let mut slot = self.pending.borrow_mut();
        self.integrate_interval(cursor, len, work, (&mut slot.series, ready))
    }

    /// Computes into `series` the Taylor series over the whole internal step from the grid
    /// point if one Taylor step may be planned there (a smooth cell with room), and says
    /// whether that step holds throughout (no separation, within the cell's reach and the
    /// window).
    fn whole_step_series(
        &self,
        grid: &Grid,
        (series, hint): (&mut Series, &mut usize),
    ) -> WholeStep {
        let Ok((local, room)) = self.taylor_local(&grid.x, &grid.window, hint) else {
            return WholeStep::NotComputed;
        };
        if !self.one_taylor_step_takes(grid.step, grid.x[OMEGA1], room) {
            return WholeStep::NotComputed;
        }
        self.series_into(series, &grid.x, grid.step, &local.stiffness);
        match series_fits(series, &local) {
            Some(theta_end) if grid.window.contains(theta_end) => WholeStep::Fits,
            _ => WholeStep::Leaves,
        }
    }

    #[inline(always)]
    fn series_into(&self, series: &mut Series, x: &State, h: f64, k: &taylor::LocalStiffness) {
        series.compute(
            &self.recurrence,
            (self.pinion_torque, self.gear_torque),
            split(x).0,
            h,
            k,
        )
    }

    /// Whether one Taylor step may take `h` seconds from a pinion speed `omega` (rad/s) with
    /// `room` (rad) left of its cell's reach: within the longest step and the share of the
    /// room it may plan on. Whole grid steps and pieces of one decide by this one test.
    #[inline(always)]
    fn one_taylor_step_takes(&self, h: f64, omega: f64, room: f64) -> bool {
        h <= self.taylor_max_step && h * omega.abs() <= ROOM_SHARE * room
    }

    /// The filter state at the end of `series`' step from `z`, in place: by the precomputed
    /// map of a whole internal step if the series is of that length, by the filter's own
    /// series otherwise.
    #[inline(always)]
    fn filter_end(&self, series: &Series, z: &mut FilterState) {
        let map = &self.taylor_filter_map;
        if map.is_for(series.step()) {
            map.apply(z, series.accel());
        } else {
            FilterSeries::new(&self.recurrence, series.accel(), z, series.step()).end(z);
        }
    }

    /// The filter state at fraction `s` of `series`' step from `z`, in place.
    fn filter_at(&self, series: &Series, s: f64, z: &mut FilterState) {
        FilterSeries::new(&self.recurrence, series.accel(), z, series.step()).at(s, z);
    }

    /// The local stiffness polynomial for a Taylor step from `x` in `window` (the cell
    /// looked up from `hint`, see [`StiffnessCells::local`]), and the room (rad) its reach
    /// leaves in the direction of rotation; the reason if a Taylor step is not possible there
    /// (Runge–Kutta integrator, no cells, a rough cell, no room).
    #[inline]
    fn taylor_local(
        &self,
        x: &State,
        window: &Window,
        hint: &mut usize,
    ) -> Result<(cells::Local, f64), Taylor> {
        let cells = self.cells.as_ref().ok_or(Taylor::NotHere)?;
        if self.taylor_max_step <= 0.0 {
            return Err(Taylor::NotHere);
        }
        let (theta, omega) = (x[THETA1], x[OMEGA1]);
        let local = cells.local(theta, window, hint).ok_or(Taylor::Rough)?;
        let room = if omega >= 0.0 {
            local.reach_hi - theta
        } else {
            theta - local.reach_lo
        };
        if room > 0.0 {
            Ok((local, room))
        } else {
            Err(Taylor::NotHere)
        }
    }

    /// Integrates `cursor` over `len` seconds: Taylor steps where possible, Runge–Kutta
    /// steps elsewhere, every step that would cross a segment end or kink split there.
    fn integrate_interval(
        &self,
        cursor: &mut Cursor,
        len: f64,
        work: &mut Work,
        (scratch, mut ready): (&mut Series, bool),
    ) -> Integration {
        let mut remaining = len;
        let mut switches = 0;
        while remaining > 0.0 {
            if over_budget(&work.stats, &work.before, work.trials) {
                return Integration::OverBudget;
            }
            work.trials += 1;
            // Only the first substep can be the step whose series is ready.
            let step = (&mut *scratch, std::mem::take(&mut ready));
            let rough = match self.taylor_substep(cursor, remaining, &mut work.stats, step) {
                Taylor::Taken(taken) => {
                    remaining = if taken >= remaining {
                        0.0
                    } else {
                        remaining - taken
                    };
                    continue;
                }
                // The stiffness has a √-type edge in the cell: Runge–Kutta steps so short
                // that several cross the cell keep the error of that edge below the Taylor
                // steps' (the cells there are narrower than a refined step).
                Taylor::Rough => true,
                Taylor::NotHere => false,
            };
            let mut h = self.rk_step(cursor);
            if rough {
                h = h.min(ROUGH_STEP_ANGLE / cursor.x[OMEGA1].abs());
            }
            let h = h.min(remaining);
            match self.substep(
                self.params.method,
                &mut cursor.x,
                (&mut cursor.segment, &mut cursor.window),
                h,
                &mut switches,
                &mut work.stats,
            ) {
                Substep::Full => remaining = if h >= remaining { 0.0 } else { remaining - h },
                Substep::Breakpoint(tau) => remaining -= tau,
            }
            if !cursor.x[THETA1].is_finite() {
                return Integration::NonFinite;
            }
        }
        Integration::Done
    }

    /// One Taylor step of at most `remaining` seconds (the remaining time split into equal
    /// steps no longer than allowed), ending early on a segment end or kink that it crosses;
    /// returns the time taken, or why not (nothing changed but `series`, the scratch for the
    /// step's series) where a Runge–Kutta step must be taken instead.
    fn taylor_substep(
        &self,
        cursor: &mut Cursor,
        remaining: f64,
        stats: &mut IntegratorStats,
        (series, ready): (&mut Series, bool),
    ) -> Taylor {
        let (local, room) = match self.taylor_local(&cursor.x, &cursor.window, &mut 0) {
            Ok(found) => found,
            Err(why) => return why,
        };
        let omega = cursor.x[OMEGA1];
        let h = if self.one_taylor_step_takes(remaining, omega, room) {
            remaining
        } else {
            let longest = (ROOM_SHARE * room / omega.abs()).min(self.taylor_max_step);
            let pieces = (remaining / longest).ceil();
            if pieces > MAX_TAYLOR_PIECES {
                // A pinion far faster than the cells allow (a runaway speed): Runge–Kutta,
                // whose breakpoint budget ends such a step quickly.
                return Taylor::NotHere;
            }
            remaining / pieces
        };
        // A ready series is of this very step: the same start, length and cell (any hint
        // finds the same cell), so computing it again would give the same bits.
        if !(ready && h == remaining) {
            self.series_into(series, &cursor.x, h, &local.stiffness);
        }
        let theta0 = cursor.x[THETA1];
        let Some(theta_end) = series_fits(series, &local) else {
            return Taylor::NotHere;
        };
        let window = cursor.window;
        let (xm, xf) = split_mut(&mut cursor.x);
        if window.contains(theta_end) {
            series.end(xm);
            self.filter_end(series, xf);
            stats.substeps += 1;
            stats.taylor_steps += 1;
            return Taylor::Taken(h);
        }
        // The step leaves the window: Newton's method on θ1(s) for the crossing.
        let forward = theta_end >= window.end;
        let target = if forward { window.end } else { window.start };
        let tol = breakpoint_tolerance(target);
        let mut s = ((target - theta0) / (theta_end - theta0)).clamp(0.0, 1.0);
        let mut converged = false;
        for _ in 0..16 {
            let (value, slope) = series.theta1_at(s);
            let g = value - target;
            if g.abs() <= tol {
                converged = true;
                break;
            }
            s = (s - g / slope).clamp(0.0, 1.0);
        }
        if !converged || s <= 0.0 {
            // Only a θ1 that hardly moves does this (ω1 ≈ 0 at the edge); Runge–Kutta copes.
            return Taylor::NotHere;
        }
        series.at(s, xm);
        self.filter_at(series, s, xf);
        cursor.x[THETA1] = target;
        (cursor.segment, cursor.window) = self.locate(target, forward);
        stats.substeps += 1;
        stats.taylor_steps += 1;
        stats.events += 1;
        Taylor::Taken(s * h)
    }

    /// Runge–Kutta step length from `cursor`: `max_step/rk_substeps`, or 1/32 of it within
    /// two steps' rotation of a kink. The TVMS has √-type edges at the kinks, and a step next
    /// to one has an error ~h^2.5 whatever the method's order; short steps there keep that
    /// error below the method's own.
    fn rk_step(&self, cursor: &Cursor) -> f64 {
        let step = self.params.max_step / f64::from(self.params.rk_substeps);
        if self.kinks.is_empty() {
            return step;
        }
        let (theta, zone) = (cursor.x[THETA1], 2.0 * cursor.x[OMEGA1].abs() * step);
        let (w, s) = (&cursor.window, &cursor.segment);
        let near_end = w.end < s.end && w.end - theta < zone;
        let near_start = w.start > s.start && theta - w.start < zone;
        if near_end || near_start {
            step / KINK_REFINEMENT
        } else {
            step
        }
    }

    /// One Runge–Kutta step: integrates `x` over `len` on `segment`, or only up to the
    /// window's end if θ1 would leave the window. `switches` counts zero-length window
    /// switches in a row: only a θ1 that dithers on a breakpoint (ω1 ≈ 0 there) produces
    /// them, and after a few the step is taken as is rather than looping.
    fn substep(
        &self,
        method: RungeKutta,
        x: &mut State,
        (segment, window): (&mut ContactSegment, &mut Window),
        len: f64,
        switches: &mut u32,
        stats: &mut IntegratorStats,
    ) -> Substep {
        let mut trial = [0.0; STATE_LEN];
        self.step(method, x, len, segment, &mut trial);
        let theta = trial[THETA1];
        let inside = window.contains(theta);
        // NaN lands here too: it is accepted and reported by the caller's finiteness check.
        if inside || !theta.is_finite() || *switches >= 4 {
            *x = trial;
            if !inside && theta.is_finite() {
                (*segment, *window) = self.locate(theta, trial[OMEGA1] >= 0.0);
            }
            stats.substeps += 1;
            *switches = 0;
            return Substep::Full;
        }
        let tau = self.step_to_breakpoint(method, x, (segment, window), len, &trial, stats);
        if tau > 0.0 {
            stats.substeps += 1;
            stats.events += 1;
            *switches = 0;
        } else {
            *switches += 1;
        }
        Substep::Breakpoint(tau)
    }

    /// Replaces the step of length `len` from `x` (whose end state `trial` left `window`) by
    /// a step of length τ ∈ [0, len] that ends with θ1 on the crossed window end; updates `x`,
    /// `segment` and `window` and returns τ.
    fn step_to_breakpoint(
        &self,
        method: RungeKutta,
        x: &mut State,
        (segment, window): (&mut ContactSegment, &mut Window),
        len: f64,
        trial: &State,
        stats: &mut IntegratorStats,
    ) -> f64 {
        let forward = trial[THETA1] >= window.end;
        let target = if forward { window.end } else { window.start };
        let tol = breakpoint_tolerance(target);
        let g0 = x[THETA1] - target;
        let mut tau = 0.0;
        if g0.abs() > tol {
            // θ1(τ) is nearly linear (ω1 changes little within a substep), so the secant
            // converges in a few iterations; the bracket [lo, hi] guards it, bisection if a
            // secant guess leaves the bracket.
            let (mut lo, mut hi) = (0.0, len);
            let (mut t_prev, mut g_prev) = (0.0, g0);
            let (mut t_cur, mut g_cur) = (len, trial[THETA1] - target);
            let mut end_state = *trial;
            let mut inputs = [0.0; MAX_STAGES];
            for _ in 0..60 {
                let mut guess = t_cur - g_cur * (t_cur - t_prev) / (g_cur - g_prev);
                if !(guess > lo && guess < hi) {
                    guess = 0.5 * (lo + hi);
                }
                inputs = self.mech_step(
                    method,
                    split(x).0,
                    guess,
                    segment,
                    split_mut(&mut end_state).0,
                );
                stats.event_iterations += 1;
                let g = end_state[THETA1] - target;
                (t_prev, g_prev) = (t_cur, g_cur);
                (t_cur, g_cur) = (guess, g);
                if g.abs() <= tol || !g.is_finite() || hi - lo <= f64::EPSILON * len {
                    break;
                }
                if (g > 0.0) == (g0 > 0.0) {
                    lo = guess;
                } else {
                    hi = guess;
                }
            }
            tau = t_cur;
            // The search needs θ1 only; the filter follows the accepted iterate (the last).
            self.filter_step(
                method,
                split(x).1,
                tau,
                &inputs,
                split_mut(&mut end_state).1,
            );
            *x = end_state;
        }
        x[THETA1] = target;
        (*segment, *window) = self.locate(target, forward);
        tau
    }

    /// Segment and smooth window that govern motion from θ1 in the given direction: on a
    /// boundary, the one ahead.
    fn locate(&self, theta1: f64, forward: bool) -> (ContactSegment, Window) {
        let mut segment = self.stiffness.segment_at(theta1);
        if !forward && theta1 == segment.start {
            segment = self.stiffness.segment_at(theta1.next_down());
        }
        let mut window = Window {
            start: segment.start,
            end: segment.end,
        };
        if let (Some(&first), Some(&last)) = (self.kinks.first(), self.kinks.last()) {
            let rev = (theta1 / TAU).floor();
            // Kinks of this revolution and the nearest of its neighbours, in increasing order.
            let below = (rev - 1.0) * TAU + last;
            let above = (rev + 1.0) * TAU + first;
            let kinks = self.kinks.iter().map(|&k| rev * TAU + k);
            let all = std::iter::once(below)
                .chain(kinks)
                .chain(std::iter::once(above));
            let (mut before, mut prev) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
            let mut next = f64::INFINITY;
            for k in all {
                if k <= theta1 {
                    (before, prev) = (prev, k);
                } else {
                    next = k;
                    break;
                }
            }
            // Moving backward from a kink: the window is the one below it.
            if !forward && prev == theta1 {
                (prev, next) = (before, theta1);
            }
            window.start = window.start.max(prev);
            window.end = window.end.min(next);
        }
        (segment, window)
    }

    #[inline(always)]
    fn evaluate(&self, x: &Mech, segment: &ContactSegment) -> Eval {
        let c = &self.coef;
        let stiffness = self.stiffness.stiffness_on_segment(segment, x[THETA1]);
        let delta = c.rb1 * x[THETA1] - c.rb2 * x[THETA2] + x[Y1] - x[Y2];
        let delta_dot = c.rb1 * x[OMEGA1] - c.rb2 * x[OMEGA2] + x[V1] - x[V2];
        let mesh_force = if delta > 0.0 {
            stiffness * delta + c.mesh_damping * delta_dot
        } else {
            0.0
        };
        Eval {
            delta,
            mesh_force,
            stiffness,
            a1: (-mesh_force - c.c1 * x[V1] - c.k1 * x[Y1]) * c.inv_m1,
            a2: (mesh_force - c.c2 * x[V2] - c.k2 * x[Y2]) * c.inv_m2,
        }
    }

    /// Time derivative of the mechanical states; returns ÿ1, the accelerometer's input.
    #[inline(always)]
    fn mech_derivative(&self, x: &Mech, segment: &ContactSegment, dx: &mut Mech) -> f64 {
        let c = &self.coef;
        let e = self.evaluate(x, segment);
        dx[THETA1] = x[OMEGA1];
        dx[OMEGA1] = (self.pinion_torque - c.rb1 * e.mesh_force) * c.inv_i1;
        dx[THETA2] = x[OMEGA2];
        dx[OMEGA2] = (c.rb2 * e.mesh_force + self.gear_torque) * c.inv_i2;
        dx[Y1] = x[V1];
        dx[V1] = e.a1;
        dx[Y2] = x[V2];
        dx[V2] = e.a2;
        e.a1
    }

    /// One step of the configured Runge–Kutta method on the smooth branch of `segment`, of
    /// the mechanics and the filter.
    #[inline(always)]
    fn step(
        &self,
        method: RungeKutta,
        x: &State,
        h: f64,
        segment: &ContactSegment,
        out: &mut State,
    ) {
        let (xm, xf) = split(x);
        let (om, of) = split_mut(out);
        let inputs = self.mech_step(method, xm, h, segment, om);
        self.filter_step(method, xf, h, &inputs, of);
    }

    /// The mechanical part of [`step`](Self::step). Returns ÿ1 at every stage: nothing feeds
    /// back from the filter, so [`filter_step`](Self::filter_step) with these inputs completes
    /// the step of the coupled system, and a step whose end state is only probed (the secant
    /// search for a breakpoint) can skip it.
    #[inline(always)]
    fn mech_step(
        &self,
        method: RungeKutta,
        x: &Mech,
        h: f64,
        segment: &ContactSegment,
        out: &mut Mech,
    ) -> [f64; MAX_STAGES] {
        let mut inputs = [0.0; MAX_STAGES];
        let mut stage = 0;
        let f = |y: &Mech, dy: &mut Mech| {
            inputs[stage] = self.mech_derivative(y, segment, dy);
            stage += 1;
        };
        match method {
            RungeKutta::Classic4 => rk4_step(x, h, f, out),
            RungeKutta::Butcher6 => butcher6_step(x, h, f, out),
        }
        inputs
    }

    /// The filter part of a step of length `h` whose stages had inputs `inputs` (ÿ1, m/s²):
    /// the same Runge–Kutta formula as the mechanics. The filter is linear, so for the grid's
    /// step lengths that formula is a precomputed matrix–vector product ([`FilterMap`]).
    #[inline(always)]
    fn filter_step(
        &self,
        method: RungeKutta,
        z: &FilterState,
        h: f64,
        inputs: &[f64; MAX_STAGES],
        out: &mut FilterState,
    ) {
        match self
            .filter_maps
            .iter()
            .find(|m| m.step.to_bits() == h.to_bits())
        {
            Some(map) => map.apply(z, inputs, out),
            None => filter_rk_step(&self.filter, method, z, h, inputs, out),
        }
    }
}

/// Runge–Kutta step of the accelerometer filter alone, its input at stage i being
/// `inputs[i]`.
#[inline(always)]
fn filter_rk_step(
    filter: &ButterworthLowPass,
    method: RungeKutta,
    z: &FilterState,
    h: f64,
    inputs: &[f64; MAX_STAGES],
    out: &mut FilterState,
) {
    let mut stage = 0;
    let f = |y: &FilterState, dy: &mut FilterState| {
        filter.derivative(y, inputs[stage], dy);
        stage += 1;
    };
    match method {
        RungeKutta::Classic4 => rk4_step(z, h, f, out),
        RungeKutta::Butcher6 => butcher6_step(z, h, f, out),
    }
}

/// A Runge–Kutta step of fixed length of the (linear) filter as a linear map:
/// z ↦ T·z + Σ_i g_i·u_i, with u_i the input at stage i. Built by stepping unit vectors, so it
/// is the same formula as [`filter_rk_step`] (up to rounding) at ~1/3 of its cost.
#[derive(Clone, Copy, Debug)]
struct FilterMap {
    /// Step length, s; matched bitwise.
    step: f64,
    /// Columns of T.
    transition: [FilterState; MAX_FILTER_ORDER],
    /// g_i per stage (zero beyond the method's stages).
    input_gain: [FilterState; MAX_STAGES],
}

impl FilterMap {
    fn new(filter: &ButterworthLowPass, method: RungeKutta, step: f64) -> Self {
        let zero_z = [0.0; MAX_FILTER_ORDER];
        let zero_u = [0.0; MAX_STAGES];
        let mut map = Self {
            step,
            transition: [zero_z; MAX_FILTER_ORDER],
            input_gain: [zero_z; MAX_STAGES],
        };
        for (j, column) in map.transition.iter_mut().enumerate() {
            let mut unit = zero_z;
            unit[j] = 1.0;
            filter_rk_step(filter, method, &unit, step, &zero_u, column);
        }
        for (i, gain) in map.input_gain.iter_mut().enumerate() {
            let mut unit = zero_u;
            unit[i] = 1.0;
            filter_rk_step(filter, method, &zero_z, step, &unit, gain);
        }
        map
    }

    #[inline(always)]
    fn apply(&self, z: &FilterState, inputs: &[f64; MAX_STAGES], out: &mut FilterState) {
        let mut acc = [0.0; MAX_FILTER_ORDER];
        for (column, &zj) in self.transition.iter().zip(z) {
            for r in 0..MAX_FILTER_ORDER {
                acc[r] += column[r] * zj;
            }
        }
        for (gain, &u) in self.input_gain.iter().zip(inputs) {
            for r in 0..MAX_FILTER_ORDER {
                acc[r] += gain[r] * u;
            }
        }
        *out = acc;
    }
}

/// One classic RK4 step of `ẏ = f(y)`; `f` is called once per stage, in stage order.
#[inline(always)]
fn rk4_step<const N: usize>(
    x: &[f64; N],
    h: f64,
    mut f: impl FnMut(&[f64; N], &mut [f64; N]),
    out: &mut [f64; N],
) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut stage = [0.0; N];
    let half = 0.5 * h;
    f(x, &mut k1);
    for i in 0..N {
        stage[i] = x[i] + half * k1[i];
    }
    f(&stage, &mut k2);
    for i in 0..N {
        stage[i] = x[i] + half * k2[i];
    }
    f(&stage, &mut k3);
    for i in 0..N {
        stage[i] = x[i] + h * k3[i];
    }
    f(&stage, &mut k4);
    let sixth = h / 6.0;
    for i in 0..N {
        out[i] = x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// One step of Butcher's 7-stage sixth-order method for `ẏ = f(y)`; `f` is called once per
/// stage, in stage order.
#[inline(always)]
fn butcher6_step<const N: usize>(
    x: &[f64; N],
    h: f64,
    mut f: impl FnMut(&[f64; N], &mut [f64; N]),
    out: &mut [f64; N],
) {
    let mut k = [[0.0; N]; 7];
    let mut stage = [0.0; N];
    f(x, &mut k[0]);
    for s in 1..7 {
        let a = &BUTCHER6_A[s];
        for i in 0..N {
            let mut acc = 0.0;
            for j in 0..s {
                acc += a[j] * k[j][i];
            }
            stage[i] = x[i] + h * acc;
        }
        f(&stage, &mut k[s]);
    }
    for i in 0..N {
        let mut acc = 0.0;
        for j in 0..7 {
            acc += BUTCHER6_B[j] * k[j][i];
        }
        out[i] = x[i] + h * acc;
    }
}

/// Smoothness break angles reduced to [0, 2π), sorted, without repeats.
fn reduced_breaks(angles: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    let mut kinks = Vec::with_capacity(angles.len());
    for &a in angles {
        finite("smoothness break angle", a)?;
        kinks.push(a.rem_euclid(TAU));
    }
    kinks.sort_by(f64::total_cmp);
    kinks.dedup();
    Ok(kinks)
}

/// Largest modulus of the eigenvalues of the linearised mechanics at mesh stiffness `k`
/// (N/m), rad/s: the rate that limits a Taylor step (infinite if it cannot be computed).
fn fastest_rate(c: &Coefficients, k: f64) -> f64 {
    // ∂F/∂x for F = k·δ + c_m·δ̇ over (θ1, ω1, θ2, ω2, y1, v1, y2, v2).
    let mut grad = [0.0; MECH];
    for (i, g) in [(THETA1, c.rb1), (THETA2, -c.rb2), (Y1, 1.0), (Y2, -1.0)] {
        grad[i] = k * g;
    }
    for (i, g) in [(OMEGA1, c.rb1), (OMEGA2, -c.rb2), (V1, 1.0), (V2, -1.0)] {
        grad[i] = c.mesh_damping * g;
    }
    let mut a = nalgebra::SMatrix::<f64, MECH, MECH>::zeros();
    for (position, velocity) in [(THETA1, OMEGA1), (THETA2, OMEGA2), (Y1, V1), (Y2, V2)] {
        a[(position, velocity)] = 1.0;
    }
    for j in 0..MECH {
        a[(OMEGA1, j)] = -c.rb1 * grad[j] * c.inv_i1;
        a[(OMEGA2, j)] = c.rb2 * grad[j] * c.inv_i2;
        a[(V1, j)] = -grad[j] * c.inv_m1;
        a[(V2, j)] = grad[j] * c.inv_m2;
    }
    a[(V1, Y1)] -= c.k1 * c.inv_m1;
    a[(V1, V1)] -= c.c1 * c.inv_m1;
    a[(V2, Y2)] -= c.k2 * c.inv_m2;
    a[(V2, V2)] -= c.c2 * c.inv_m2;
    if !a.iter().all(|v| v.is_finite()) {
        return f64::INFINITY;
    }
    // A bounded Schur iteration: an unbounded one never ends on a degenerate matrix.
    match nalgebra::Schur::try_new(a, f64::EPSILON, 10_000) {
        Some(schur) => {
            schur
                .complex_eigenvalues()
                .iter()
                .map(|l| l.norm())
                .fold(
                    0.0,
                    |m: f64, v| if v.is_nan() { f64::INFINITY } else { m.max(v) },
                )
        }
        None => f64::INFINITY,
    }
}

/// Pinion angles (rad, in [0, 2π)) where the contact on the pitted tooth 0 crosses a pit
/// edge height: there the TVMS is continuous but has √-type edges (the pit width), so the
/// integrator should split its steps there too ([`GearDynamics::with_smoothness_breaks`]).
pub fn pit_edge_angles(table: &MeshStiffnessTable) -> Vec<f64> {
    let pair = table.pair();
    let engagement = pair.engagement_angle();
    table
        .layout()
        .breakpoint_heights()
        .into_iter()
        .filter_map(|h| pair.pinion_angle_at_contact_height(h))
        .filter(|&t| t > 0.0 && t < engagement)
        .collect()
}

impl GearDynamics<MeshStiffnessTable> {
    /// [`GearDynamics::new`] on a TVMS table, with the steps also split at its pit edges
    /// ([`pit_edge_angles`]). This is the constructor to use with a pitted table.
    pub fn from_table(
        pair: &GearPair,
        table: MeshStiffnessTable,
        healthy_mean_stiffness: f64,
        params: DynamicsParams,
    ) -> Result<Self, DynamicsError> {
        let breaks = pit_edge_angles(&table);
        Self::new_with_smoothness_breaks(pair, table, healthy_mean_stiffness, params, &breaks)
    }
}

/// Coefficients a_ij of Butcher's 7-stage sixth-order method (Butcher 1964; J. C. Butcher,
/// Numerical Methods for Ordinary Differential Equations, §32), nodes 0, 1/3, 2/3, 1/3, 1/2,
/// 1/2, 1. The order conditions are checked in the unit tests.
const BUTCHER6_A: [[f64; 7]; 7] = [
    [0.0; 7],
    [1.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 2.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 12.0, 1.0 / 3.0, -1.0 / 12.0, 0.0, 0.0, 0.0, 0.0],
    [
        -1.0 / 16.0,
        9.0 / 8.0,
        -3.0 / 16.0,
        -3.0 / 8.0,
        0.0,
        0.0,
        0.0,
    ],
    [0.0, 9.0 / 8.0, -3.0 / 8.0, -3.0 / 4.0, 1.0 / 2.0, 0.0, 0.0],
    [
        9.0 / 44.0,
        -9.0 / 11.0,
        63.0 / 44.0,
        18.0 / 11.0,
        0.0,
        -16.0 / 11.0,
        0.0,
    ],
];
/// Weights b_j of Butcher's sixth-order method.
const BUTCHER6_B: [f64; 7] = [
    11.0 / 120.0,
    0.0,
    27.0 / 40.0,
    27.0 / 40.0,
    -4.0 / 15.0,
    -4.0 / 15.0,
    11.0 / 120.0,
];

/// How close θ1 must land to a breakpoint: 10⁻¹³ rad, or 4 ulp where θ1 is large.
fn breakpoint_tolerance(target: f64) -> f64 {
    let a = target.abs();
    (4.0 * (a.next_up() - a)).max(1e-13)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::GearPairParams;

    #[test]
    fn compensated_time_lands_on_multiples_of_the_step() {
        let h = 1.0 / 51_200.0;
        let (mut time, mut residual) = (0.0, 0.0);
        let mut plain = 0.0;
        for n in 1..=1_000_000u32 {
            (time, residual) = compensated_sum(time, residual, h);
            plain += h;
            if n % 1000 == 0 {
                // n·h rounded once: the grid's own formula for its n-th point.
                assert_eq!(time, f64::from(n) * h, "step {n}");
            }
        }
        // Plain summation drifts by far more than the snap tolerance.
        let drift = (plain - 1e6 * h).abs();
        assert!(drift > 100.0 * grid_snap(time), "{drift:e}");
    }

    /// Every non-finite entry, anywhere, is caught; finite states pass, signed zeros and
    /// the largest values included.
    #[test]
    fn all_finite_catches_every_non_finite_entry() {
        let finite: State = std::array::from_fn(|i| match i {
            0 => -0.0,
            1 => f64::MAX,
            2 => -f64::MAX,
            3 => f64::MIN_POSITIVE,
            _ => i as f64 - 7.5,
        });
        assert!(all_finite(&finite));
        for i in 0..STATE_LEN {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut x = finite;
                x[i] = bad;
                assert!(!all_finite(&x), "entry {i} = {bad}");
            }
        }
    }

    #[test]
    fn defaults_are_the_annuli_of_the_default_pair() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let from_pair = DynamicsParams::from_geometry(&pair, STEEL_DENSITY);
        let d = DynamicsParams::default();
        for (a, b) in [
            (from_pair.pinion_mass, d.pinion_mass),
            (from_pair.pinion_inertia, d.pinion_inertia),
            (from_pair.gear_mass, d.gear_mass),
            (from_pair.gear_inertia, d.gear_inertia),
        ] {
            assert!((a - b).abs() < 1e-12 * b);
        }
        // The figures, to their printed digits.
        assert!((d.pinion_mass - 0.3784).abs() < 5e-5);
        assert!((d.pinion_inertia - 2.3032e-4).abs() < 5e-9);
        assert!((d.gear_mass - 3.0285).abs() < 5e-5);
        assert!((d.gear_inertia - 1.1190e-2).abs() < 5e-7);
        let g = MeshGeometry::from(&pair);
        assert_eq!((g.pinion_teeth, g.gear_teeth), (18, 47));
        assert!((g.equivalent_mass(d.pinion_inertia, d.gear_inertia) - 0.2305).abs() < 5e-5);
    }

    /// Kepler orbit (eccentricity 0.5) over one period: a nonlinear system, so the error
    /// ratio on halving the step shows the true order (scalar tests miss some conditions).
    fn kepler_error(method: RungeKutta, steps: usize) -> f64 {
        let e: f64 = 0.5;
        let mut x = [0.0; STATE_LEN];
        x[0] = 1.0 - e;
        x[3] = ((1.0 + e) / (1.0 - e)).sqrt();
        let f = |y: &State, dy: &mut State| {
            let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
            dy[0] = y[2];
            dy[1] = y[3];
            dy[2] = -y[0] / r3;
            dy[3] = -y[1] / r3;
        };
        let h = 2.0 * std::f64::consts::PI / steps as f64;
        for _ in 0..steps {
            let mut out = [0.0; STATE_LEN];
            match method {
                RungeKutta::Classic4 => rk4_step(&x, h, f, &mut out),
                RungeKutta::Butcher6 => butcher6_step(&x, h, f, &mut out),
            }
            x = out;
        }
        // After one period the orbit is back at its start.
        (x[0] - (1.0 - e)).hypot(x[1])
    }

    #[test]
    fn runge_kutta_methods_have_their_order_on_a_nonlinear_system() {
        for (method, order) in [(RungeKutta::Classic4, 4), (RungeKutta::Butcher6, 6)] {
            let (e1, e2) = (kepler_error(method, 400), kepler_error(method, 800));
            let observed = (e1 / e2).log2();
            assert!(
                (observed - order as f64).abs() < 0.3,
                "{method:?}: errors {e1:e}, {e2:e}, observed order {observed}"
            );
        }
    }

    #[test]
    fn butcher6_tableau_is_consistent() {
        let c: Vec<f64> = BUTCHER6_A.iter().map(|row| row.iter().sum()).collect();
        let expected = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0, 0.5, 0.5, 1.0];
        for (ci, ei) in c.iter().zip(expected) {
            assert!((ci - ei).abs() < 1e-15);
        }
        // Quadrature conditions Σ b c^(q−1) = 1/q up to q = 6.
        for q in 1..=6 {
            let sum: f64 = (0..7).map(|j| BUTCHER6_B[j] * c[j].powi(q - 1)).sum();
            assert!((sum - 1.0 / q as f64).abs() < 1e-14, "q = {q}");
        }
    }
}

#[cfg(test)]
mod taylor_tests {
    use super::*;
    use crate::geometry::GearPairParams;
    use crate::pitting::{PitLayout, PitShape, PittingLevel};
    use crate::tvms::{ConstantStiffness, TvmsOptions};

    fn run<S: MeshStiffness + Clone>(
        pair: &GearPair,
        s: S,
        integrator: Integrator,
        breaks: &[f64],
        t_end: f64,
        max_step: f64,
    ) -> DynamicsState {
        let params = DynamicsParams {
            integrator,
            max_step,
            rk_substeps: 16,
            ..DynamicsParams::default()
        };
        let mut d =
            GearDynamics::new_with_smoothness_breaks(pair, s, 4.2e8, params, breaks).unwrap();
        let t1 = 20.0;
        let t2 = -t1 * pair.gear().base_radius() / pair.pinion().base_radius();
        d.initialize(0.1, 2.0 * std::f64::consts::PI * 30.0, t1, t2)
            .unwrap();
        // Kick the translations off equilibrium so every mode rings.
        let mut st = d.state();
        st.pinion_v_y += 1e-3;
        st.gear_v_y -= 1e-4;
        d.restart_from(&st);
        while d.time() < t_end {
            d.advance(1.0 / 51_200.0).unwrap();
        }
        d.state()
    }

    fn compare(a: &DynamicsState, b: &DynamicsState) -> f64 {
        let (a, b) = (a.to_array(), b.to_array());
        println!("{:?}\n{:?}", &a[1..1 + MECH], &b[1..1 + MECH]);
        (1..1 + MECH)
            .map(|i| (a[i] - b[i]).abs() / b[i].abs().max(if i > 4 { 1e-3 } else { 1e-6 }))
            .fold(0.0, f64::max)
    }

    #[test]
    fn taylor_matches_runge_kutta_on_constant_stiffness() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let k = ConstantStiffness {
            stiffness: 4e8,
            pairs_in_contact: 1,
        };
        let h = DEFAULT_MAX_STEP;
        let a = run(&pair, k, Integrator::TaylorSeries, &[], 2e-3, h);
        let b = run(&pair, k, Integrator::RungeKutta, &[], 2e-3, h);
        let e = compare(&a, &b);
        assert!(e < 1e-9, "{e:e}");
    }

    /// The default pair and its severely pitted TVMS table (shared by the unit tests).
    pub(crate) fn severe_table() -> (GearPair, MeshStiffnessTable) {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let width = pair.params().face_width;
        let layout = PitLayout::preset(PittingLevel::Severe, &PitShape::default(), width);
        let table = MeshStiffnessTable::build(&pair, &layout, &TvmsOptions::default()).unwrap();
        (pair, table)
    }

    /// A grid step across a tooth entry or exit starts its general path from the series the
    /// whole-step attempt left behind instead of computing it again: the result must be the
    /// same bits as with the series recomputed.
    #[test]
    fn a_crossing_step_reuses_the_whole_steps_series_bit_for_bit() {
        let (pair, table) = severe_table();
        let params = DynamicsParams::from_geometry(&pair, STEEL_DENSITY);
        let mut d = GearDynamics::from_table(&pair, table, 4.2e8, params).unwrap();
        let t2 = -20.0 * pair.gear().base_radius() / pair.pinion().base_radius();
        d.initialize(0.0, 2.0 * std::f64::consts::PI * 30.0, 20.0, t2)
            .unwrap();
        let work = |d: &GearDynamics<MeshStiffnessTable>| Work {
            stats: d.stats,
            before: d.stats,
            trials: 0,
        };
        let mut crossings = 0;
        for _ in 0..2000 {
            let grid = d.grid;
            let mut ready = Series::zeroed();
            let whole = d.whole_step_series(&grid, (&mut ready, &mut 0));
            if whole == WholeStep::Leaves {
                let mut recomputed = Series::zeroed();
                let (mut a, mut b) = (Cursor::at(&grid), Cursor::at(&grid));
                let ra = d.integrate_interval(&mut a, grid.step, &mut work(&d), (&mut ready, true));
                let rb = d.integrate_interval(
                    &mut b,
                    grid.step,
                    &mut work(&d),
                    (&mut recomputed, false),
                );
                assert!(ra == Integration::Done && rb == Integration::Done);
                let bits = |x: &State| x.map(f64::to_bits);
                assert_eq!(bits(&a.x), bits(&b.x), "crossing {crossings}");
                crossings += 1;
            }
            d.advance(grid.step).unwrap();
        }
        // 2000 steps of 1/51 200 s span 21 mesh periods, each with an entry and an exit.
        assert!(crossings >= 40, "{crossings} crossings");
    }

    #[test]
    fn taylor_matches_runge_kutta_on_the_table() {
        let (pair, table) = severe_table();
        let breaks = pit_edge_angles(&table);
        for h in [DEFAULT_MAX_STEP, DEFAULT_MAX_STEP / 4.0] {
            let a = run(
                &pair,
                table.clone(),
                Integrator::TaylorSeries,
                &breaks,
                4e-2,
                h,
            );
            let b = run(
                &pair,
                table.clone(),
                Integrator::RungeKutta,
                &breaks,
                4e-2,
                h,
            );
            let e = compare(&a, &b);
            assert!(e < 1e-8, "{e:e}");
        }
    }
}
