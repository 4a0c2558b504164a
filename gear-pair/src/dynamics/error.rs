//! Errors of the dynamics and the checks that raise them.

use crate::sensor::SensorError;
use thiserror::Error;

/// Most integrator steps (substeps, breakpoint trials and secant iterates) one
/// [`super::GearDynamics::advance`] may take, ≈ 160 s of simulated time with Taylor steps of
/// [`DEFAULT_MAX_STEP`](super::DEFAULT_MAX_STEP) (≈ 40 s with the default Runge–Kutta substeps). Without
/// it a host passing `h = 1e10 s`, `max_step = 1e-300 s` or a torque of 1e12 N·m (the pinion
/// then crosses ~10⁸ breakpoints per step) would hang in a single call.
pub const MAX_STEPS_PER_ADVANCE: u64 = 1 << 23;

/// Most tooth entry/exit breakpoints one [`super::GearDynamics::advance`] may cross, ≈ 15 s of
/// simulated time at the default 30 Hz (two per mesh period); each costs a root search, so
/// this bounds the runaway-speed case much tighter than [`MAX_STEPS_PER_ADVANCE`] would.
pub const MAX_BREAKPOINTS_PER_ADVANCE: u64 = 1 << 14;

/// Below the absolute caps, an advance over n steps of the internal grid may take
/// `WORK_PER_GRID_STEP · n` integrator steps (at least [`WORK_FLOOR`]). A grid step takes one
/// Taylor step in most cells and at most a few hundred Runge–Kutta substeps next to a pit
/// edge (`max_step / rk_substeps`, refined 32-fold there), so this is a wide margin that a
/// runaway still exhausts within microseconds of work per grid step.
pub const WORK_PER_GRID_STEP: u64 = 4096;
/// The integrator steps any advance may take, however short.
pub const WORK_FLOOR: u64 = 16_384;
/// Breakpoints per grid step an advance may cross (below [`MAX_BREAKPOINTS_PER_ADVANCE`]):
/// at 10 000 rpm an 18-tooth pinion crosses about 0.12 per default grid step.
pub const EVENTS_PER_GRID_STEP: u64 = 16;
/// The breakpoints any advance may cross, however short.
pub const EVENTS_FLOOR: u64 = 256;

/// Errors of the dynamics: bad parameters or inputs, bad step sizes, a diverged state.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    /// A parameter or input is out of range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter, named as everywhere in the physics modules: by the FMU variable
        /// that sets it (`pinion.mass`, `solver.max_step`, `pinion.tau`), or, for a quantity
        /// no FMU variable sets, by its field or argument (`rk_substeps`,
        /// `healthy_mean_stiffness`).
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
    /// The step would take more integrator steps than its budget ([`WORK_PER_GRID_STEP`] per
    /// internal grid step, at most [`MAX_STEPS_PER_ADVANCE`]: a huge `h`, a tiny `max_step`,
    /// a stiff runaway) or cross more breakpoints than its budget ([`EVENTS_PER_GRID_STEP`]
    /// per grid step, at most [`MAX_BREAKPOINTS_PER_ADVANCE`]: a runaway speed); the state
    /// before the step is kept.
    #[error(
        "the step from t = {time} s (h = {step} s) needs more integrator steps than its budget \
         ({WORK_PER_GRID_STEP} per internal step of max_step = {max_step} s, at most \
         {MAX_STEPS_PER_ADVANCE}) or crosses more tooth breakpoints than its budget \
         ({EVENTS_PER_GRID_STEP} per internal step, at most {MAX_BREAKPOINTS_PER_ADVANCE}): \
         a runaway speed, or a step too long for one call: use shorter communication steps"
    )]
    TooManySteps {
        /// Time at the start of the refused step, s.
        time: f64,
        /// Requested step, s.
        step: f64,
        /// The largest internal step in effect, s.
        max_step: f64,
    },
    /// The stiffness cells given to the model were built from another stiffness.
    #[error("the stiffness cells were built from another mesh stiffness")]
    ForeignCells,
    /// The time or the step grid of the state is not usable (non-finite, a time residual over
    /// half an ulp of the time, a grid step other
    /// than the model's `max_step`, a grid point ahead of the time or more than one grid step
    /// behind it, a step count beyond 2⁵³): a corrupt snapshot, or one of a model with another
    /// `max_step`, was restored. The step is refused before any work.
    #[error(
        "the model's clock is corrupt (t = {time} s, residual {residual:e} s, grid point at \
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

/// Why the integration of a communication step stopped; [`super::GearDynamics::advance`]
/// turns it into a [`DynamicsError`] with the step's time and length. Either way nothing of
/// the committed state has changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum StepFailure {
    /// The state became NaN or infinite.
    NonFinite,
    /// The work budget of one `advance` ran out.
    OverBudget,
}
pub(super) fn positive(name: &'static str, value: f64) -> Result<(), DynamicsError> {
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

pub(super) fn non_negative(name: &'static str, value: f64) -> Result<(), DynamicsError> {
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

pub(super) fn finite(name: &'static str, value: f64) -> Result<(), DynamicsError> {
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
