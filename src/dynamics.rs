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
//! Explicit Runge–Kutta ([`RungeKutta`]: Butcher's sixth-order method by default, classic RK4
//! as an option) with fixed internal steps of exactly [`DynamicsParams::max_step`]. The
//! stiffness is smooth only between tooth entry/exit angles, and θ1 is a state, so each
//! crossing is a state event: a step that would cross the end of the current
//! [`ContactSegment`] is replaced by a step to the crossing, whose length is found by secant
//! iteration (bracketed, bisection as fallback) until θ1 lands on the breakpoint to
//! max(10⁻¹³ rad, 4 ulp); θ1 is then set to the breakpoint exactly, so the next segment
//! follows from [`MeshStiffness::segment_at`] alone. Inside every step all stages use the
//! smooth branch of the segment the step started in.
//!
//! The pitted tooth's stiffness is continuous but has √-type edges where the contact crosses
//! a pit edge (the pit width). [`GearDynamics::from_table`] passes those angles
//! ([`pit_edge_angles`]) as smoothness breaks: steps end there as at a breakpoint, and
//! within two steps' rotation of one the step is max_step/32. Without this the largest
//! error over a run stops converging (halving the step gains 2.7× instead of 64×).
//!
//! The internal steps form a grid of their own, anchored at the start, at every breakpoint
//! and at every change of the torques or of the step length; grid times are
//! `anchor + n·step` from a counter.
//! Communication points do not cut that grid: `advance(h)` commits the grid steps that end
//! by `t + h` and reaches `t + h` itself by a partial step from the last grid point, which is
//! not committed. So with constant inputs the state at a time T does not depend on the
//! communication steps that got there (up to the rounding of T itself), and setting the same
//! torques again every step changes nothing. The system is autonomous within a
//! communication step, so time is only a label. Same state + same inputs → bit-identical
//! result; no allocation. θ1 and θ2 are unreduced, so δ = r_b1·θ1 − r_b2·θ2 + … loses
//! digits as the angles grow: after an hour at 30 Hz (θ1 ≈ 7·10⁵ rad) its rounding is
//! ≈ 4·10⁻¹² m, 2·10⁻⁶ of the static δ.

use crate::geometry::GearPair;
use crate::sensor::{ButterworthLowPass, MAX_FILTER_ORDER, SensorError, SensorParams};
use crate::tvms::{ContactSegment, MeshStiffness, MeshStiffnessTable};
use std::f64::consts::TAU;
use thiserror::Error;

/// Mechanical state count (θ1, ω1, θ2, ω2, y1, v1, y2, v2).
const MECH: usize = 8;
/// Full integrated state: mechanics followed by the filter states.
pub const STATE_LEN: usize = MECH + MAX_FILTER_ORDER;
type State = [f64; STATE_LEN];

const THETA1: usize = 0;
const OMEGA1: usize = 1;
const THETA2: usize = 2;
const OMEGA2: usize = 3;
const Y1: usize = 4;
const V1: usize = 5;
const Y2: usize = 6;
const V2: usize = 7;

/// Step refinement next to a smoothness break (see `GearDynamics::grid_step_at`).
const KINK_REFINEMENT: f64 = 32.0;

/// Default maximum internal step, s (see [`DynamicsParams::max_step`]).
pub const DEFAULT_MAX_STEP: f64 = 5.0e-6;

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
    /// Internal step, s (shortened to 1/32 of it next to pit edges). The default 5 µs is
    /// h·ω_max ≈ 0.32 for the highest natural frequency (10.03 kHz at the default parameters
    /// and k̄ = 4.237·10⁸ N/m, [`crate::modal`]), 20 steps per period of the fastest mode and
    /// 370 per mesh period. Convergence study (severe pitting, first second at 51.2 kHz,
    /// largest error over the run against a 4× finer step, relative to each quantity's
    /// largest value, `examples/bench_dynamics.rs`): Butcher6 at 10 / 7.5 / 5 µs gives
    /// 2.4·10⁻⁴ / 4.3·10⁻⁵ / 3.7·10⁻⁶ on ẏ1 (the most sensitive state), 2.2·10⁻⁵ / 1.9·10⁻⁶
    /// on the accelerometer at 7.5 / 5 µs; RK4 at 5 / 2.5 µs 4.2·10⁻⁴ / 2.6·10⁻⁵ on ẏ1. The sideband
    /// test (510/570 Hz within 5 % of the exact Fourier amplitudes, lines 10⁻⁴ of the signal)
    /// passes from Butcher6 at 5 µs or RK4 at 2.5 µs on; coarser steps leave numerical lines
    /// of 10⁻³ of the mesh line at 480/600 Hz.
    pub max_step: f64,
    /// Accelerometer filter.
    pub sensor: SensorParams,
    /// Runge–Kutta method of the substeps.
    pub method: RungeKutta,
}

/// Explicit Runge–Kutta methods available for the substeps; both keep their order across
/// the stiffness jumps because the steps split there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RungeKutta {
    /// Classic fourth-order method, 4 stages.
    Classic4,
    /// Butcher's sixth-order method, 7 stages (the default): ~2× the cost of an RK4 step and
    /// ~100× more accurate at the default 5 µs.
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
            sensor: SensorParams::default(),
            method: RungeKutta::default(),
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
/// Grid fields before the grid state: anchor time, steps, step length.
const GRID_HEADER: usize = 3;

impl DynamicsState {
    /// Length of the [`to_array`](Self::to_array) form.
    pub const LEN: usize = GRID_OFFSET + GRID_HEADER + STATE_LEN;

    /// Flat form: time, the 8 mechanical states, the filter states, T1, T2, grid anchor time,
    /// grid steps, grid step, grid state.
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
        a[GRID_OFFSET + GRID_HEADER..].copy_from_slice(&self.grid_state);
        a
    }

    /// Inverse of [`to_array`](Self::to_array), bit-exact.
    pub fn from_array(a: &[f64; Self::LEN]) -> Self {
        let mut filter = [0.0; MAX_FILTER_ORDER];
        filter.copy_from_slice(&a[1 + MECH..1 + MECH + MAX_FILTER_ORDER]);
        let mut grid_state = [0.0; STATE_LEN];
        grid_state.copy_from_slice(&a[GRID_OFFSET + GRID_HEADER..]);
        Self {
            time: a[0],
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

/// Counters of the integrator's work (not part of the state).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IntegratorStats {
    /// Accepted RK4 substeps, including those ending on a breakpoint.
    pub substeps: u64,
    /// Breakpoint crossings located.
    pub events: u64,
    /// RK4 steps spent locating them (trial steps and secant iterates).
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

/// The 4-DOF gear pair with its accelerometer, advanced by split RK4.
#[derive(Clone, Debug)]
pub struct GearDynamics<S: MeshStiffness> {
    stiffness: S,
    geometry: MeshGeometry,
    params: DynamicsParams,
    filter: ButterworthLowPass,
    coef: Coefficients,
    pinion_torque: f64,
    gear_torque: f64,
    /// Pinion angles in [0, 2π) where the stiffness is continuous but not smooth (pit edges
    /// of tooth 0), sorted; steps split there as at the segment ends.
    kinks: Vec<f64>,
    /// The committed internal step grid.
    grid: Grid,
    /// Communication time, s.
    time: f64,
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

/// The committed part of the integration: a state on the internal step grid.
#[derive(Clone, Copy, Debug)]
struct Grid {
    anchor_time: f64,
    steps: u64,
    /// Step length since the anchor: max_step, or max_step/KINK_REFINEMENT near a kink.
    step: f64,
    x: State,
    /// Segment and window of `x`.
    segment: ContactSegment,
    window: Window,
}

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
        let geometry = geometry.into();
        geometry.validate()?;
        params.validate()?;
        positive("healthy_mean_stiffness", healthy_mean_stiffness)?;
        let filter = ButterworthLowPass::new(params.sensor)?;
        let m_e = geometry.equivalent_mass(params.pinion_inertia, params.gear_inertia);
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
            mesh_damping: 2.0 * params.mesh_damping_ratio * (healthy_mean_stiffness * m_e).sqrt(),
        };
        let segment = stiffness.segment_at(0.0);
        let window = Window {
            start: segment.start,
            end: segment.end,
        };
        let mut dynamics = Self {
            stiffness,
            geometry,
            params,
            filter,
            coef,
            pinion_torque: 0.0,
            gear_torque: 0.0,
            kinks: Vec::new(),
            grid: Grid {
                anchor_time: 0.0,
                steps: 0,
                step: params.max_step,
                x: [0.0; STATE_LEN],
                segment,
                window,
            },
            time: 0.0,
            x: [0.0; STATE_LEN],
            segment,
            window,
            stats: IntegratorStats::default(),
        };
        dynamics.initialize(0.0, 0.0, 0.0, 0.0)?;
        Ok(dynamics)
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
        let a1 = self.evaluate(&x, &segment).a1;
        x[MECH..].copy_from_slice(&self.filter.rest_state(a1));
        self.x = x;
        self.time = 0.0;
        self.segment = segment;
        self.window = window;
        self.anchor_grid();
        Ok(())
    }

    /// Restarts the internal step grid at the current state.
    fn anchor_grid(&mut self) {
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
        let mut kinks = Vec::with_capacity(angles.len());
        for &a in angles {
            finite("smoothness break angle", a)?;
            kinks.push(a.rem_euclid(TAU));
        }
        kinks.sort_by(f64::total_cmp);
        kinks.dedup();
        self.kinks = kinks;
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
        self.time = state.time;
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

    /// Outputs at the current state.
    pub fn outputs(&self) -> DynamicsOutputs {
        let x = &self.x;
        let e = self.evaluate(x, &self.segment);
        DynamicsOutputs {
            time: self.time,
            pinion_phi: x[THETA1],
            pinion_w: x[OMEGA1],
            gear_phi: x[THETA2],
            gear_w: x[OMEGA2],
            pinion_y: x[Y1],
            pinion_v_y: x[V1],
            pinion_a_y: e.a1,
            sensor_a_y: self.filter.output(&x[MECH..]),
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
    /// The internal steps live on their own grid (anchored at the start, at input changes
    /// and at tooth entries/exits), untouched by communication points: the grid is advanced
    /// over every full internal step that ends by `t + h`, and the state at `t + h` is reached
    /// from the last grid point by a partial step that is not committed. With constant inputs
    /// the result at a time T is therefore the same whatever communication steps led there.
    pub fn advance(&mut self, h: f64) -> Result<(), DynamicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DynamicsError::InvalidStep(h));
        }
        let target = self.time + h;
        if self.integrate_to(target) {
            self.time = target;
            Ok(())
        } else {
            Err(DynamicsError::NonFinite {
                time: self.time,
                step: h,
            })
        }
    }

    /// Commits grid steps up to `target`, then sets `x`, `segment` to the state at `target`.
    /// False if the state became non-finite; then nothing is changed.
    fn integrate_to(&mut self, target: f64) -> bool {
        let mut grid = self.grid;
        let mut stats = self.stats;
        let mut switches = 0;
        loop {
            let step = self.grid_step_at(&grid);
            if step != grid.step {
                grid.anchor_time += grid.steps as f64 * grid.step;
                grid.steps = 0;
                grid.step = step;
            }
            let t_grid = grid.anchor_time + grid.steps as f64 * step;
            let t_next = grid.anchor_time + (grid.steps + 1) as f64 * step;
            if t_next > target {
                break;
            }
            match self.substep(
                self.params.method,
                &mut grid.x,
                (&mut grid.segment, &mut grid.window),
                step,
                &mut switches,
                &mut stats,
            ) {
                Substep::Full => grid.steps += 1,
                Substep::Breakpoint(tau) => {
                    grid.anchor_time = t_grid + tau;
                    grid.steps = 0;
                }
            }
            if !grid.x.iter().all(|v| v.is_finite()) {
                return false;
            }
        }
        // The partial step from the grid point to the target, possibly split at a breakpoint.
        let (mut x, mut segment, mut window) = (grid.x, grid.segment, grid.window);
        let mut t = grid.anchor_time + grid.steps as f64 * grid.step;
        while target > t {
            match self.substep(
                self.params.method,
                &mut x,
                (&mut segment, &mut window),
                target - t,
                &mut switches,
                &mut stats,
            ) {
                Substep::Full => break,
                Substep::Breakpoint(tau) => t += tau,
            }
        }
        if !x.iter().all(|v| v.is_finite()) {
            return false;
        }
        self.grid = grid;
        self.stats = stats;
        self.x = x;
        self.segment = segment;
        self.window = window;
        true
    }

    /// Internal step length from a grid point: `max_step`, or `max_step/KINK_REFINEMENT`
    /// within two steps' rotation of a kink. The TVMS has √-type edges at the kinks, and a
    /// step next to one has an error ~h^2.5 whatever the method's order; short steps there
    /// keep that error below the method's own.
    fn grid_step_at(&self, grid: &Grid) -> f64 {
        let max_step = self.params.max_step;
        if self.kinks.is_empty() {
            return max_step;
        }
        let (theta, zone) = (grid.x[THETA1], 2.0 * grid.x[OMEGA1].abs() * max_step);
        let (w, s) = (&grid.window, &grid.segment);
        let near_end = w.end < s.end && w.end - theta < zone;
        let near_start = w.start > s.start && theta - w.start < zone;
        if near_end || near_start {
            max_step / KINK_REFINEMENT
        } else {
            max_step
        }
    }

    /// Integrates `x` over `len` (≤ max_step) on `segment`, or only up to the window's end
    /// if θ1 would leave the window. `switches` counts zero-length window switches in a row:
    /// only a θ1 that dithers on a breakpoint (ω1 ≈ 0 there) produces them, and after a few
    /// the step is taken as is rather than looping.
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
        let inside = theta < window.end && theta >= window.start;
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
            for _ in 0..60 {
                let mut guess = t_cur - g_cur * (t_cur - t_prev) / (g_cur - g_prev);
                if !(guess > lo && guess < hi) {
                    guess = 0.5 * (lo + hi);
                }
                self.step(method, x, guess, segment, &mut end_state);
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
    fn evaluate(&self, x: &State, segment: &ContactSegment) -> Eval {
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

    #[inline(always)]
    fn derivative(&self, x: &State, segment: &ContactSegment, dx: &mut State) {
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
        let (z, dz) = (&x[MECH..], &mut dx[MECH..]);
        self.filter.derivative(z, e.a1, dz);
    }

    /// One step of the configured Runge–Kutta method on the smooth branch of `segment`.
    #[inline(always)]
    fn step(
        &self,
        method: RungeKutta,
        x: &State,
        h: f64,
        segment: &ContactSegment,
        out: &mut State,
    ) {
        let f = |y: &State, dy: &mut State| self.derivative(y, segment, dy);
        match method {
            RungeKutta::Classic4 => rk4_step(x, h, f, out),
            RungeKutta::Butcher6 => butcher6_step(x, h, f, out),
        }
    }
}

/// One classic RK4 step of `ẏ = f(y)`.
#[inline(always)]
fn rk4_step(x: &State, h: f64, f: impl Fn(&State, &mut State), out: &mut State) {
    let mut k1 = [0.0; STATE_LEN];
    let mut k2 = [0.0; STATE_LEN];
    let mut k3 = [0.0; STATE_LEN];
    let mut k4 = [0.0; STATE_LEN];
    let mut stage = [0.0; STATE_LEN];
    let half = 0.5 * h;
    f(x, &mut k1);
    for i in 0..STATE_LEN {
        stage[i] = x[i] + half * k1[i];
    }
    f(&stage, &mut k2);
    for i in 0..STATE_LEN {
        stage[i] = x[i] + half * k2[i];
    }
    f(&stage, &mut k3);
    for i in 0..STATE_LEN {
        stage[i] = x[i] + h * k3[i];
    }
    f(&stage, &mut k4);
    let sixth = h / 6.0;
    for i in 0..STATE_LEN {
        out[i] = x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// One step of Butcher's 7-stage sixth-order method for `ẏ = f(y)`.
#[inline(always)]
fn butcher6_step(x: &State, h: f64, f: impl Fn(&State, &mut State), out: &mut State) {
    let mut k = [[0.0; STATE_LEN]; 7];
    let mut stage = [0.0; STATE_LEN];
    f(x, &mut k[0]);
    for s in 1..7 {
        let a = &BUTCHER6_A[s];
        for i in 0..STATE_LEN {
            let mut acc = 0.0;
            for j in 0..s {
                acc += a[j] * k[j][i];
            }
            stage[i] = x[i] + h * acc;
        }
        f(&stage, &mut k[s]);
    }
    for i in 0..STATE_LEN {
        let mut acc = 0.0;
        for j in 0..7 {
            acc += BUTCHER6_B[j] * k[j][i];
        }
        out[i] = x[i] + h * acc;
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
        Self::new(pair, table, healthy_mean_stiffness, params)?.with_smoothness_breaks(&breaks)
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
