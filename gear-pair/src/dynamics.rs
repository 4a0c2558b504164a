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
//!   [`ContactSegment`](crate::tvms::ContactSegment) ends exactly there, by Newton's method on the series' θ1 (Taylor) or
//!   by a bracketed secant iteration on the step length (Runge–Kutta), until θ1 lands on the
//!   breakpoint to max(10⁻¹³ rad, 4 ulp); θ1 is then set to it exactly and the step continues
//!   on the next segment. Inside every step the smooth branch of one segment is used.
//! * **Pit edges.** The pitted tooth's stiffness is continuous but has √-type edges where the
//!   contact crosses a pit edge (the pit width). The stiffness reports those angles
//!   ([`MeshStiffness::smoothness_breaks`]), and steps end there as at a breakpoint. The cells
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
//!
//! # Rooms
//! One file per concept: `state` (layout of the integrated state), `params` (geometry,
//! bodies, integrator settings), `error`, `snapshot` (the plain-number state, the outputs, the
//! work counters), `window` (smooth windows between breaks), `clock` (communication time and
//! step grid), `runge_kutta` (the methods), `model` (the immutable model: the right-hand
//! side's coefficients, cells, filter maps, breaks), `events` (the window of an angle and the
//! search that ends a step on a window end), `rk_substep` and `taylor_step` (the two kinds of
//! step), `integrate` (the integrator's mutable state and the driver of one communication
//! step), with the series recurrence in `taylor`, the stiffness cells in `cells` and the
//! two-lane arithmetic in `pair`. They import each other bottom-up in that order. A step is `Model::integrate_to(&model,
//! &mut state)`; [`GearDynamics`] holds the two and is the public face.

mod cells;
mod clock;
mod error;
mod events;
mod integrate;
mod model;
mod pair;
mod params;
mod rk_substep;
mod runge_kutta;
mod snapshot;
mod state;
mod taylor;
mod taylor_step;
#[cfg(test)]
mod test_support;
mod window;

pub use cells::StiffnessCells;
pub use error::{
    DynamicsError, EVENTS_FLOOR, EVENTS_PER_GRID_STEP, MAX_BREAKPOINTS_PER_ADVANCE,
    MAX_STEPS_PER_ADVANCE, WORK_FLOOR, WORK_PER_GRID_STEP,
};
pub use params::{
    DEFAULT_MAX_STEP, DEFAULT_RK_SUBSTEPS, DEFAULT_TAYLOR_H_OMEGA, DynamicsParams, Integrator,
    MAX_RK_SUBSTEPS, MeshGeometry, RungeKutta, STEEL_DENSITY, annulus_mass_inertia,
};
pub use snapshot::{DynamicsOutputs, DynamicsState, IntegratorStats};
pub use state::STATE_LEN;

use crate::sensor::{ButterworthLowPass, MAX_FILTER_ORDER};
use crate::tvms::MeshStiffness;
use clock::{compensated_sum, grid_snap};
use error::{StepFailure, finite, positive};
use integrate::IntegrationState;
use model::{Model, Torques};
use state::{MECH, OMEGA1, OMEGA2, THETA1, THETA2, V1, V2, Y1, Y2, split};
use std::sync::Arc;

/// Grid step counts below this are exact in the snapshot's f64 (2⁵³).
const MAX_EXACT_STEP_COUNT: u64 = 1 << 53;

/// The 4-DOF gear pair with its accelerometer, advanced by Taylor-series or Runge–Kutta steps
/// split at every tooth entry/exit and pit edge: the immutable model and the integrator's
/// state side by side.
#[derive(Clone, Debug)]
pub struct GearDynamics<S: MeshStiffness> {
    model: Model<S>,
    integration: IntegrationState,
}

impl<S: MeshStiffness> GearDynamics<S> {
    /// Builds the model. `healthy_mean_stiffness` (N/m) is k̄ of the healthy pair, used for the
    /// mesh damping. The steps also split where the stiffness has square-root edges
    /// ([`MeshStiffness::smoothness_breaks`]): between them the error of the methods keeps its
    /// order, across one it would not. The state starts at rest at θ1 = 0 with zero torque;
    /// call [`initialize`](Self::initialize).
    pub fn new(
        geometry: impl Into<MeshGeometry>,
        stiffness: S,
        healthy_mean_stiffness: f64,
        params: DynamicsParams,
    ) -> Result<Self, DynamicsError> {
        let geometry = geometry.into();
        Self::at_rest(Model::new(
            geometry,
            stiffness,
            healthy_mean_stiffness,
            params,
            None,
        )?)
    }

    /// [`new`](Self::new) with the stiffness cells of the Taylor integrator built before
    /// ([`StiffnessCells::new`]), so that models rebuilt on one stiffness (parameters changed,
    /// a state restored) do not build them again. An error if they are of another stiffness.
    pub fn with_cells(
        geometry: impl Into<MeshGeometry>,
        stiffness: S,
        cells: Arc<StiffnessCells>,
        healthy_mean_stiffness: f64,
        params: DynamicsParams,
    ) -> Result<Self, DynamicsError> {
        let geometry = geometry.into();
        let cells = Some(cells);
        Self::at_rest(Model::new(
            geometry,
            stiffness,
            healthy_mean_stiffness,
            params,
            cells,
        )?)
    }

    /// The model at rest at θ1 = 0 with zero torque.
    fn at_rest(model: Model<S>) -> Result<Self, DynamicsError> {
        let max_step = model.params.max_step;
        let integration = IntegrationState::at_rest(model.stiffness.segment_at(0.0), max_step);
        let mut dynamics = Self { model, integration };
        dynamics.initialize(0.0, 0.0, 0.0, 0.0)?;
        Ok(dynamics)
    }

    /// Changes the mesh damping ratio ζ (a tunable parameter) in place: the state, the step
    /// grid and the stiffness cells stay, and the next steps use c_m = 2ζ·sqrt(k̄·m_e). The
    /// result is bit-identical to building the model anew with the new ratio and restoring
    /// the state with [`set_state`](Self::set_state), without that build's allocations and
    /// cells. The ratio must be finite and non-negative.
    pub fn set_mesh_damping_ratio(&mut self, ratio: f64) -> Result<(), DynamicsError> {
        self.model.set_mesh_damping_ratio(ratio)?;
        self.integration.pending.steps = None;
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
        finite("pinion.phi_start", pinion_phi_start)?;
        finite("pinion.w_start", pinion_w_start)?;
        self.set_torques(pinion_torque, gear_torque)?;
        let model = &self.model;
        let c = model.coef;
        let (t1, t2) = (pinion_torque, gear_torque);
        let force = ((t1 * c.rb1 * c.inv_i1 - t2 * c.rb2 * c.inv_i2)
            / (c.rb1 * c.rb1 * c.inv_i1 + c.rb2 * c.rb2 * c.inv_i2))
            .max(0.0);
        let w2 = pinion_w_start * f64::from(model.geometry.pinion_teeth)
            / f64::from(model.geometry.gear_teeth);
        let (segment, window) = model.locate(pinion_phi_start, pinion_w_start >= 0.0);
        let k = model
            .stiffness
            .stiffness_on_segment(&segment, pinion_phi_start);
        positive("mesh.stiffness at pinion.phi_start", k)?;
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
        let a1 = model.evaluate(split(&x).0, &segment).a1;
        x[MECH..].copy_from_slice(&model.filter.rest_state(a1));
        let st = &mut self.integration;
        st.x = x;
        st.time = 0.0;
        st.time_residual = 0.0;
        st.segment = segment;
        st.window = window;
        st.anchor_grid(model.params.max_step);
        Ok(())
    }

    /// Sets the accelerating torques T1 (pinion) and T2 (gear), N·m; they stay constant until
    /// the next call. A change restarts the internal step grid at the current time (setting
    /// the same values again changes nothing).
    pub fn set_torques(
        &mut self,
        pinion_torque: f64,
        gear_torque: f64,
    ) -> Result<(), DynamicsError> {
        finite("pinion.tau", pinion_torque)?;
        finite("gear.tau", gear_torque)?;
        let st = &mut self.integration;
        if pinion_torque.to_bits() != st.torques.pinion.to_bits()
            || gear_torque.to_bits() != st.torques.gear.to_bits()
        {
            st.torques = Torques {
                pinion: pinion_torque,
                gear: gear_torque,
            };
            st.anchor_grid(self.model.params.max_step);
        }
        Ok(())
    }

    /// The parameters in use.
    pub fn params(&self) -> &DynamicsParams {
        &self.model.params
    }

    /// The geometry in use.
    pub fn geometry(&self) -> &MeshGeometry {
        &self.model.geometry
    }

    /// The mesh stiffness in use.
    pub fn stiffness(&self) -> &S {
        &self.model.stiffness
    }

    /// The accelerometer filter.
    pub fn sensor(&self) -> &ButterworthLowPass {
        &self.model.filter
    }

    /// Mesh damping coefficient c_m, N·s/m.
    pub fn mesh_damping(&self) -> f64 {
        self.model.coef.mesh_damping
    }

    /// Model time, s.
    pub fn time(&self) -> f64 {
        self.integration.time
    }

    /// Work counters since construction.
    pub fn stats(&self) -> IntegratorStats {
        self.integration.stats
    }

    /// Snapshot of everything `advance` depends on.
    pub fn state(&self) -> DynamicsState {
        let st = &self.integration;
        let x = &st.x;
        let mut filter = [0.0; MAX_FILTER_ORDER];
        filter.copy_from_slice(&x[MECH..]);
        DynamicsState {
            time: st.time,
            time_residual: st.time_residual,
            pinion_phi: x[THETA1],
            pinion_w: x[OMEGA1],
            gear_phi: x[THETA2],
            gear_w: x[OMEGA2],
            pinion_y: x[Y1],
            pinion_v_y: x[V1],
            gear_y: x[Y2],
            gear_v_y: x[V2],
            filter,
            pinion_torque: st.torques.pinion,
            gear_torque: st.torques.gear,
            grid_anchor_time: st.grid.anchor_time,
            grid_steps: st.grid.steps as f64,
            grid_step: st.grid.step,
            grid_state: st.grid.x,
        }
    }

    /// Restores a snapshot taken by [`state`](Self::state); the continuation is bit-identical.
    /// A non-finite snapshot is accepted here and reported by the next `advance`.
    pub fn set_state(&mut self, state: &DynamicsState) {
        let model = &self.model;
        let st = &mut self.integration;
        st.pending.steps = None;
        st.time = state.time;
        st.time_residual = state.time_residual;
        st.x[..MECH].copy_from_slice(&state.mechanical());
        st.x[MECH..].copy_from_slice(&state.filter);
        st.torques = Torques {
            pinion: state.pinion_torque,
            gear: state.gear_torque,
        };
        st.grid.anchor_time = state.grid_anchor_time;
        // Saturating float-to-int cast: a corrupt count cannot panic.
        st.grid.steps = state.grid_steps as u64;
        st.grid.step = state.grid_step;
        st.grid.x = state.grid_state;
        if st.x[THETA1].is_finite() {
            (st.segment, st.window) = model.locate(st.x[THETA1], st.x[OMEGA1] >= 0.0);
        }
        if st.grid.x[THETA1].is_finite() {
            (st.grid.segment, st.grid.window) =
                model.locate(st.grid.x[THETA1], st.grid.x[OMEGA1] >= 0.0);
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
        s.grid_step = self.model.params.max_step;
        s.grid_state[..MECH].copy_from_slice(&state.mechanical());
        s.grid_state[MECH..].copy_from_slice(&state.filter);
        self.set_state(&s);
    }

    /// The accelerometer signal at the current state, m/s²: `outputs().sensor_a_y` without
    /// the rest. For runs that record only the measured signal (spectra, sideband sweeps):
    /// [`outputs`](Self::outputs) also evaluates the TVMS table and the mesh force, a fair
    /// share of a 51.2 kHz run's cost (docs/benchmarks.md).
    pub fn sensor_a_y(&self) -> f64 {
        self.model.filter.output(&self.integration.x[MECH..])
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> DynamicsOutputs {
        let st = &self.integration;
        let x = &st.x;
        let e = self.model.evaluate(split(x).0, &st.segment);
        DynamicsOutputs {
            time: st.time,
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
            pairs_in_contact: st.segment.pairs_in_contact,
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
    /// is that grid point (`clock::grid_snap`), so a master stepping by the internal step (or a
    /// multiple) never needs a partial step.
    pub fn advance(&mut self, h: f64) -> Result<(), DynamicsError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DynamicsError::InvalidStep(h));
        }
        let max_step = self.model.params.max_step;
        let st = &mut self.integration;
        let too_many = DynamicsError::TooManySteps {
            time: st.time,
            step: h,
            max_step,
        };
        if h / max_step > MAX_STEPS_PER_ADVANCE as f64 {
            // Refused before any work: the full-length steps alone exceed the budget.
            return Err(too_many);
        }
        let (target, residual) = compensated_sum(st.time, st.time_residual, h);
        let grid_time = st.grid.time_of(st.grid.steps);
        let grid_step = st.grid.step;
        // A restored snapshot is accepted as it is, so its clock is checked here against what
        // `advance` itself leaves behind: the grid point at most one grid step behind the time
        // (never ahead but for rounding), on this model's grid step, with a step count that
        // f64 holds exactly. A forged grid far behind would otherwise spin through the whole
        // work budget, one of another step length would take that many more steps, and a
        // count at the integer limit would overflow on the next grid step.
        let behind = st.time - grid_time;
        let snap = grid_snap(st.time);
        let rounding = 2.0 * snap;
        // The residual is what the last rounding of the time lost, at most half an ulp of
        // the time; a forged one of any size would move the target arbitrarily far from
        // `time + h` (the whole steps up to it are not in the work budget).
        let residual_ok = st.time_residual.abs() <= f64::EPSILON * st.time.abs();
        // A grid step below a few ulp of the time (|t| beyond ~1e11 s at the default step)
        // no longer moves the grid: such a time is a forged one.
        let resolvable = grid_step > snap;
        let clock_ok = target.is_finite()
            && residual.is_finite()
            && residual_ok
            && resolvable
            && grid_time.is_finite()
            && grid_step == max_step
            && st.grid.steps < MAX_EXACT_STEP_COUNT
            && behind >= -rounding
            && behind <= grid_step + rounding;
        if !clock_ok {
            return Err(DynamicsError::InvalidClock {
                time: st.time,
                residual: st.time_residual,
                grid_time,
                grid_step,
            });
        }
        match self.model.integrate_to(st, target) {
            Ok(()) => {
                (st.time, st.time_residual) = (target, residual);
                Ok(())
            }
            Err(StepFailure::NonFinite) => Err(DynamicsError::NonFinite {
                time: st.time,
                step: h,
            }),
            Err(StepFailure::OverBudget) => Err(too_many),
        }
    }
}
