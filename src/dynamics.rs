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
//! Classic RK4 with fixed substeps ≤ [`DynamicsParams::max_step`]. The stiffness is smooth
//! only between tooth entry/exit angles, and θ1 is a state, so each crossing is a state event:
//! a substep that would cross the end of the current [`ContactSegment`] is replaced by a step
//! to the crossing, whose length is found by secant iteration (bracketed, with bisection as
//! fallback) until θ1 lands on the breakpoint to max(10⁻¹³ rad, 4 ulp); θ1 is then set to the
//! breakpoint exactly, so the next segment follows from [`MeshStiffness::segment_at`] alone.
//! Inside every substep all four stages use the smooth branch of the segment the substep
//! started in. The remainder of the communication step is then covered by a fresh grid of
//! equal substeps. The system is autonomous (torques are constant within a communication
//! step), so time is only a label: the end time of `advance(h)` is `t + h` and no substep
//! length is accumulated. Same state + same inputs → bit-identical result; no allocation.

use crate::sensor::{ButterworthLowPass, MAX_FILTER_ORDER, SensorError, SensorParams};
use crate::tvms::{ContactSegment, MeshStiffness};
use thiserror::Error;

/// Mechanical state count (θ1, ω1, θ2, ω2, y1, v1, y2, v2).
const MECH: usize = 8;
/// Full integrated state: mechanics followed by the filter states.
const STATE_LEN: usize = MECH + MAX_FILTER_ORDER;
type State = [f64; STATE_LEN];

const THETA1: usize = 0;
const OMEGA1: usize = 1;
const THETA2: usize = 2;
const OMEGA2: usize = 3;
const Y1: usize = 4;
const V1: usize = 5;
const Y2: usize = 6;
const V2: usize = 7;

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
    /// Largest internal RK4 step, s. The default 5 µs is h·ω_max ≈ 0.30 for the highest
    /// natural frequency (≈ 9.7 kHz at the default parameters, [`crate::modal`]), about
    /// 20 substeps per period of the fastest mode and 370 per mesh period.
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
    /// Butcher's sixth-order method, 7 stages.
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
}

impl DynamicsState {
    /// Length of the [`to_array`](Self::to_array) form.
    pub const LEN: usize = 1 + MECH + MAX_FILTER_ORDER + 2;

    /// Flat form: time, the 8 mechanical states, the filter states, T1, T2.
    pub fn to_array(&self) -> [f64; Self::LEN] {
        let mut a = [0.0; Self::LEN];
        a[0] = self.time;
        a[1..1 + MECH].copy_from_slice(&self.mechanical());
        a[1 + MECH..1 + MECH + MAX_FILTER_ORDER].copy_from_slice(&self.filter);
        a[Self::LEN - 2] = self.pinion_torque;
        a[Self::LEN - 1] = self.gear_torque;
        a
    }

    /// Inverse of [`to_array`](Self::to_array), bit-exact.
    pub fn from_array(a: &[f64; Self::LEN]) -> Self {
        let mut filter = [0.0; MAX_FILTER_ORDER];
        filter.copy_from_slice(&a[1 + MECH..1 + MECH + MAX_FILTER_ORDER]);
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
            pinion_torque: a[Self::LEN - 2],
            gear_torque: a[Self::LEN - 1],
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
    time: f64,
    x: State,
    pinion_torque: f64,
    gear_torque: f64,
    /// Cache of `active_segment(θ1, ω1)`; a pure function of the state.
    segment: ContactSegment,
    stats: IntegratorStats,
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
        let mut dynamics = Self {
            stiffness,
            geometry,
            params,
            filter,
            coef,
            time: 0.0,
            x: [0.0; STATE_LEN],
            pinion_torque: 0.0,
            gear_torque: 0.0,
            segment,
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
        let segment = self.active_segment(pinion_phi_start, pinion_w_start);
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
        Ok(())
    }

    /// Sets the accelerating torques T1 (pinion) and T2 (gear), N·m; they stay constant until
    /// the next call.
    pub fn set_torques(
        &mut self,
        pinion_torque: f64,
        gear_torque: f64,
    ) -> Result<(), DynamicsError> {
        finite("pinion_torque", pinion_torque)?;
        finite("gear_torque", gear_torque)?;
        self.pinion_torque = pinion_torque;
        self.gear_torque = gear_torque;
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
        if state.pinion_phi.is_finite() {
            self.segment = self.active_segment(state.pinion_phi, state.pinion_w);
        }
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
    pub fn advance(&mut self, h: f64) -> Result<(), DynamicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DynamicsError::InvalidStep(h));
        }
        let start_time = self.time;
        let saved = (self.x, self.segment, self.stats);
        if self.integrate(h) {
            self.time = start_time + h;
            Ok(())
        } else {
            (self.x, self.segment, self.stats) = saved;
            Err(DynamicsError::NonFinite {
                time: start_time,
                step: h,
            })
        }
    }

    /// Integrates the state over `h`; false if it became non-finite.
    fn integrate(&mut self, h: f64) -> bool {
        let max_step = self.params.max_step;
        let mut remaining = h;
        // Zero-length segment switches in a row: only possible if θ1 dithers on a breakpoint
        // (ω1 ≈ 0 there); after a few the substep is taken as is rather than looping.
        let mut switches = 0;
        // Each pass covers what is left with equal substeps until a breakpoint interrupts.
        'pass: while remaining > 0.0 {
            let n = (remaining / max_step).ceil().max(1.0);
            let hs = remaining / n;
            let n = n as u64;
            let mut done = 0;
            while done < n {
                let mut trial = [0.0; STATE_LEN];
                self.step(&self.x, hs, &self.segment, &mut trial);
                let theta = trial[THETA1];
                if !theta.is_finite() {
                    return false;
                }
                let inside = theta < self.segment.end && theta >= self.segment.start;
                if inside || switches >= 4 {
                    self.x = trial;
                    if !inside {
                        self.segment = self.active_segment(theta, trial[OMEGA1]);
                    }
                    self.stats.substeps += 1;
                    done += 1;
                    switches = 0;
                    continue;
                }
                // The substep leaves the segment: stop on the breakpoint instead.
                let tau = self.step_to_breakpoint(hs, &trial);
                if tau > 0.0 {
                    self.stats.substeps += 1;
                    self.stats.events += 1;
                    switches = 0;
                } else {
                    switches += 1;
                }
                if !self.x.iter().all(|v| v.is_finite()) {
                    return false;
                }
                remaining -= done as f64 * hs + tau;
                continue 'pass;
            }
            break;
        }
        self.x.iter().all(|v| v.is_finite())
    }

    /// Replaces the substep `hs` (whose end state `trial` left the current segment) by a step
    /// of length τ ∈ [0, hs] that ends with θ1 on the crossed breakpoint; updates the state
    /// and the segment and returns τ.
    fn step_to_breakpoint(&mut self, hs: f64, trial: &State) -> f64 {
        let forward = trial[THETA1] >= self.segment.end;
        let target = if forward {
            self.segment.end
        } else {
            self.segment.start
        };
        let tol = breakpoint_tolerance(target);
        let g0 = self.x[THETA1] - target;
        let mut tau = 0.0;
        if g0.abs() > tol {
            // θ1(τ) is nearly linear (ω1 changes little within a substep), so the secant
            // converges in a few iterations; the bracket [lo, hi] guards it, bisection if a
            // secant guess leaves the bracket.
            let (mut lo, mut hi) = (0.0, hs);
            let (mut t_prev, mut g_prev) = (0.0, g0);
            let (mut t_cur, mut g_cur) = (hs, trial[THETA1] - target);
            let mut end_state = *trial;
            for _ in 0..60 {
                let mut guess = t_cur - g_cur * (t_cur - t_prev) / (g_cur - g_prev);
                if !(guess > lo && guess < hi) {
                    guess = 0.5 * (lo + hi);
                }
                self.step(&self.x, guess, &self.segment, &mut end_state);
                self.stats.event_iterations += 1;
                let g = end_state[THETA1] - target;
                (t_prev, g_prev) = (t_cur, g_cur);
                (t_cur, g_cur) = (guess, g);
                if g.abs() <= tol || !g.is_finite() || hi - lo <= f64::EPSILON * hs {
                    break;
                }
                if (g > 0.0) == (g0 > 0.0) {
                    lo = guess;
                } else {
                    hi = guess;
                }
            }
            tau = t_cur;
            self.x = end_state;
        }
        self.x[THETA1] = target;
        self.segment = self.next_segment(forward);
        tau
    }

    /// The segment entered when θ1 leaves the current one forward or backward.
    fn next_segment(&self, forward: bool) -> ContactSegment {
        if forward {
            self.stiffness.segment_at(self.segment.end)
        } else {
            self.stiffness.segment_at(self.segment.start.next_down())
        }
    }

    /// The segment that governs motion from θ1 with speed ω1: on a breakpoint, the one ahead.
    fn active_segment(&self, theta1: f64, omega1: f64) -> ContactSegment {
        let segment = self.stiffness.segment_at(theta1);
        if omega1 < 0.0 && theta1 == segment.start {
            self.stiffness.segment_at(theta1.next_down())
        } else {
            segment
        }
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
    fn step(&self, x: &State, h: f64, segment: &ContactSegment, out: &mut State) {
        let f = |y: &State, dy: &mut State| self.derivative(y, segment, dy);
        match self.params.method {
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
