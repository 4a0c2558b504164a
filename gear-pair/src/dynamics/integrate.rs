//! The driver: the integrator's mutable state and how a communication step advances it.
//! Whole grid steps are committed (most of them one Taylor step, summed in place from the
//! pending series), the communication point is reached from the last grid point by a partial
//! step that is not committed, and the work of one step is bounded.

use super::clock::{Cursor, Grid, grid_snap};
use super::error::{
    EVENTS_FLOOR, EVENTS_PER_GRID_STEP, MAX_BREAKPOINTS_PER_ADVANCE, MAX_STEPS_PER_ADVANCE,
    StepFailure, WORK_FLOOR, WORK_PER_GRID_STEP,
};
use super::model::{Model, Torques};
use super::rk_substep::Substep;
use super::snapshot::IntegratorStats;
use super::state::{OMEGA1, STATE_LEN, State, THETA1, all_finite, split_mut};
use super::taylor::Series;
use super::taylor_step::{PendingStep, ROUGH_STEP_ANGLE, Taylor, WholeStep};
use super::window::Window;
use crate::tvms::{ContactSegment, MeshStiffness};

/// Work counters of one `advance`, and its budget.
pub(super) struct Work {
    pub(super) stats: IntegratorStats,
    pub(super) before: IntegratorStats,
    pub(super) trials: u64,
    /// Most substeps plus root-search iterations this advance may take.
    pub(super) step_limit: u64,
    /// Most tooth entry/exit and pit-edge crossings this advance may take.
    pub(super) event_limit: u64,
}

impl Work {
    /// The counters from `stats` on, with the budget of an advance over `grid_steps` steps
    /// of the internal grid: [`WORK_PER_GRID_STEP`] and [`EVENTS_PER_GRID_STEP`] each (far
    /// above what a step needs at any speed a gear runs at), plus a floor for a short step,
    /// and never more than the absolute caps. A runaway state (restored from a forged
    /// snapshot, or driven by an absurd torque) is then refused after a few thousand
    /// substeps, not after the ~8 M of the absolute cap (0.5 s of CPU for one short step).
    pub(super) fn new(stats: IntegratorStats, grid_steps: u64) -> Self {
        Self {
            stats,
            before: stats,
            trials: 0,
            step_limit: WORK_PER_GRID_STEP
                .saturating_mul(grid_steps)
                .clamp(WORK_FLOOR, MAX_STEPS_PER_ADVANCE),
            event_limit: EVENTS_PER_GRID_STEP
                .saturating_mul(grid_steps)
                .clamp(EVENTS_FLOOR, MAX_BREAKPOINTS_PER_ADVANCE),
        }
    }

    /// Whether the work so far exceeds the budget.
    pub(super) fn exhausted(&self) -> bool {
        let (now, before) = (&self.stats, &self.before);
        self.trials + (now.event_iterations - before.event_iterations) > self.step_limit
            || now.events - before.events > self.event_limit
    }
}

/// The integrator's mutable state: everything a step changes. Apart from the pending series
/// (derived data) all of it is in the snapshot ([`super::DynamicsState`]).
#[derive(Clone, Debug)]
pub(super) struct IntegrationState {
    pub(super) torques: Torques,
    /// The committed internal step grid.
    pub(super) grid: Grid,
    /// The Taylor series of the first step from the grid point, once computed: a partial
    /// step to a communication point evaluates it, and the commit of the grid step sums it
    /// (every whole grid step is computed here, and is scratch for the rest), with the cell
    /// it started in. Derived data (a function of the grid state), so not part of the
    /// snapshot; boxed, as the series is about 1 kB.
    pub(super) pending: Box<PendingStep>,
    /// Communication time, s.
    pub(super) time: f64,
    /// Its rounding residual, s (compensated summation of the steps).
    pub(super) time_residual: f64,
    /// State at `time`, reached from the grid point by a partial step (not committed).
    pub(super) x: State,
    /// Segment of `x` (see `Model::locate`).
    pub(super) segment: ContactSegment,
    /// Smooth window of `x`: the part of `segment` between two kinks.
    pub(super) window: Window,
    pub(super) stats: IntegratorStats,
}

/// Outcome of the common case, one Taylor step over the next grid step
/// ([`Model::one_whole_step_to`]).
enum WholeGridStep {
    /// Taken and committed: the communication step is done.
    Taken,
    /// Not taken; what the attempt left in the pending slot for the next grid step (`None`:
    /// not attempted).
    NotTaken(Option<WholeStep>),
}

impl IntegrationState {
    /// At rest at θ1 = 0 with zero torque, on `segment`, with a grid of `max_step`.
    pub(super) fn at_rest(segment: ContactSegment, max_step: f64) -> Self {
        let window = Window {
            start: segment.start,
            end: segment.end,
        };
        Self {
            torques: Torques::default(),
            grid: Grid {
                anchor_time: 0.0,
                steps: 0,
                step: max_step,
                x: [0.0; STATE_LEN],
                segment,
                window,
            },
            pending: Box::new(PendingStep {
                steps: None,
                series: Series::zeroed(),
                cell_hint: 0,
            }),
            time: 0.0,
            time_residual: 0.0,
            x: [0.0; STATE_LEN],
            segment,
            window,
            stats: IntegratorStats::default(),
        }
    }

    /// Restarts the internal step grid at the current state, `step` long.
    pub(super) fn anchor_grid(&mut self, step: f64) {
        self.pending.steps = None;
        self.grid = Grid {
            anchor_time: self.time,
            steps: 0,
            step,
            x: self.x,
            segment: self.segment,
            window: self.window,
        };
    }
}

impl<S: MeshStiffness> Model<S> {
    /// Commits grid steps of `state` up to `target`, then sets its `x`, `segment` to the
    /// state at `target`. On a non-finite state or an exhausted work budget nothing is
    /// changed but the pending series, which is dropped: it may be of a grid point the
    /// failed call did not commit (recomputing it gives the same bits).
    pub(super) fn integrate_to(
        &self,
        state: &mut IntegrationState,
        target: f64,
    ) -> Result<(), StepFailure> {
        let result = self.try_integrate_to(state, target);
        if result.is_err() {
            state.pending.steps = None;
        }
        result
    }

    #[inline(always)]
    fn try_integrate_to(
        &self,
        state: &mut IntegrationState,
        target: f64,
    ) -> Result<(), StepFailure> {
        let mut tried = match self.one_whole_step_to(state, target)? {
            WholeGridStep::Taken => return Ok(()),
            WholeGridStep::NotTaken(tried) => tried,
        };
        let mut grid = state.grid;
        let step = grid.step;
        // Finite and at most MAX_STEPS_PER_ADVANCE grid steps: `advance` checked the clock.
        let grid_steps = ((target - grid.time_of(grid.steps)) / step).ceil().max(1.0) as u64;
        let mut work = Work::new(state.stats, grid_steps);
        let torques = state.torques;
        let pending = &mut *state.pending;
        let mut pending_steps = pending.steps;
        let snap = grid_snap(target);
        // The whole grid steps up to the target are `grid_steps` at most (one more for the
        // snap); more means grid points that no longer advance in time (a time so large that
        // the step is below its ulp), which would otherwise loop without end.
        let last_step = grid.steps.saturating_add(grid_steps).saturating_add(1);
        loop {
            let t_next = grid.time_of(grid.steps + 1);
            if t_next - target > snap {
                break;
            }
            if grid.steps >= last_step {
                return Err(StepFailure::OverBudget);
            }
            // Most grid steps are one Taylor step: its series goes to the pending slot (where
            // a partial step may have put it already) and is summed there, in place.
            // What `one_whole_step_to` found holds for the first grid step only.
            let known = tried.take();
            let mut whole = WholeStep::Fits;
            if pending_steps != Some(grid.steps) {
                whole = known.unwrap_or_else(|| {
                    self.whole_step_series(
                        &grid,
                        torques,
                        (&mut pending.series, &mut pending.cell_hint),
                    )
                });
                pending_steps = (whole == WholeStep::Fits).then_some(grid.steps);
            }
            if pending_steps == Some(grid.steps) {
                let (xm, xf) = split_mut(&mut grid.x);
                pending.series.end(xm);
                self.filter_end(&pending.series, xf);
                work.stats.substeps += 1;
                work.stats.taylor_steps += 1;
                if !all_finite(&grid.x) {
                    return Err(StepFailure::NonFinite);
                }
                grid.steps += 1;
                continue;
            }
            let mut cursor = Cursor::at(&grid);
            // A step that leaves its window (a tooth entry or exit) starts with the series
            // just computed: the first substep is that same step, cut at the crossing.
            let ready = whole == WholeStep::Leaves;
            self.integrate_interval(
                &mut cursor,
                step,
                torques,
                &mut work,
                (&mut pending.series, ready),
            )?;
            if !all_finite(&cursor.x) {
                return Err(StepFailure::NonFinite);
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
                let found = self.whole_step_series(
                    &grid,
                    torques,
                    (&mut pending.series, &mut pending.cell_hint),
                ) == WholeStep::Fits;
                pending_steps = found.then_some(grid.steps);
                found
            };
            let evaluated = reuse && {
                let series = &pending.series;
                // The pending step ends inside the window; θ1 is monotonic over a step unless
                // ω1 ≈ 0, so the fraction's θ1 inside too suffices.
                let inside = grid.window.contains(series.theta1_at(fraction).0);
                if inside {
                    let (xm, xf) = split_mut(&mut cursor.x);
                    series.at(fraction, xm);
                    self.filter_at(series, fraction, xf);
                }
                inside
            };
            if !evaluated {
                pending_steps = None;
                self.integrate_interval(
                    &mut cursor,
                    target - t_grid,
                    torques,
                    &mut work,
                    (&mut pending.series, false),
                )?;
            }
            partial = Some(cursor);
        }
        pending.steps = pending_steps;
        // Without a partial step the state is the grid point's: no copy through a cursor.
        let (x, segment, window) = match &partial {
            Some(cursor) => (&cursor.x, cursor.segment, cursor.window),
            None => (&grid.x, grid.segment, grid.window),
        };
        if !all_finite(x) {
            return Err(StepFailure::NonFinite);
        }
        (state.x, state.segment, state.window) = (*x, segment, window);
        state.grid = grid;
        state.stats = work.stats;
        Ok(())
    }

    /// The common case of [`integrate_to`](Self::integrate_to), in place: `target` is the next
    /// grid point and one Taylor step takes the grid step. The end state is checked before it
    /// is committed and nothing can fail after that, so the grid needs no copy to restore on
    /// an error. Otherwise nothing is changed, and the outcome says what the attempt left in
    /// the pending slot for the next grid step.
    #[inline]
    fn one_whole_step_to(
        &self,
        state: &mut IntegrationState,
        target: f64,
    ) -> Result<WholeGridStep, StepFailure> {
        let grid = &state.grid;
        if (grid.time_of(grid.steps + 1) - target).abs() > grid_snap(target) {
            return Ok(WholeGridStep::NotTaken(None));
        }
        let mut x = grid.x;
        let slot = &mut *state.pending;
        if slot.steps != Some(grid.steps) {
            let whole = self.whole_step_series(
                grid,
                state.torques,
                (&mut slot.series, &mut slot.cell_hint),
            );
            slot.steps = (whole == WholeStep::Fits).then_some(grid.steps);
            if whole != WholeStep::Fits {
                return Ok(WholeGridStep::NotTaken(Some(whole)));
            }
        }
        let (xm, xf) = split_mut(&mut x);
        slot.series.end(xm);
        self.filter_end(&slot.series, xf);
        if !all_finite(&x) {
            return Err(StepFailure::NonFinite);
        }
        let grid = &mut state.grid;
        grid.x = x;
        grid.steps += 1;
        (state.x, state.segment, state.window) = (x, grid.segment, grid.window);
        state.stats.substeps += 1;
        state.stats.taylor_steps += 1;
        Ok(WholeGridStep::Taken)
    }

    /// Integrates `cursor` over `len` seconds: Taylor steps where possible, Runge–Kutta
    /// steps elsewhere, every step that would cross a segment end or kink split there.
    pub(super) fn integrate_interval(
        &self,
        cursor: &mut Cursor,
        len: f64,
        torques: Torques,
        work: &mut Work,
        (scratch, mut ready): (&mut Series, bool),
    ) -> Result<(), StepFailure> {
        let mut remaining = len;
        let mut switches = 0;
        while remaining > 0.0 {
            if work.exhausted() {
                return Err(StepFailure::OverBudget);
            }
            work.trials += 1;
            // Only the first substep can be the step whose series is ready.
            let step = (&mut *scratch, std::mem::take(&mut ready));
            let rough = match self.taylor_substep(cursor, remaining, torques, &mut work.stats, step)
            {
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
                &mut cursor.x,
                (&mut cursor.segment, &mut cursor.window),
                h,
                torques,
                &mut switches,
                &mut work.stats,
            ) {
                Substep::Full => remaining = if h >= remaining { 0.0 } else { remaining - h },
                Substep::Breakpoint(tau) => remaining -= tau,
            }
            if !cursor.x[THETA1].is_finite() {
                return Err(StepFailure::NonFinite);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::severe_table;
    use super::super::{
        DEFAULT_MAX_STEP, DynamicsParams, DynamicsState, GearDynamics, Integrator, STEEL_DENSITY,
    };
    use super::*;
    use crate::dynamics::state::MECH;
    use crate::geometry::{GearPair, GearPairParams};
    use crate::tvms::{ConstantStiffness, MeshStiffnessTable};

    fn run<S: MeshStiffness + Clone>(
        pair: &GearPair,
        s: S,
        integrator: Integrator,
        t_end: f64,
        max_step: f64,
    ) -> DynamicsState {
        let params = DynamicsParams {
            integrator,
            max_step,
            rk_substeps: 16,
            ..DynamicsParams::default()
        };
        let mut d = GearDynamics::new(pair, s, 4.2e8, params).unwrap();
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
        let a = run(&pair, k, Integrator::TaylorSeries, 2e-3, h);
        let b = run(&pair, k, Integrator::RungeKutta, 2e-3, h);
        let e = compare(&a, &b);
        assert!(e < 1e-9, "{e:e}");
    }

    /// A grid step across a tooth entry or exit starts its general path from the series the
    /// whole-step attempt left behind instead of computing it again: the result must be the
    /// same bits as with the series recomputed.
    #[test]
    fn a_crossing_step_reuses_the_whole_steps_series_bit_for_bit() {
        let (pair, table) = severe_table();
        let params = DynamicsParams::from_geometry(&pair, STEEL_DENSITY);
        let mut d = GearDynamics::new(&pair, table, 4.2e8, params).unwrap();
        let t2 = -20.0 * pair.gear().base_radius() / pair.pinion().base_radius();
        d.initialize(0.0, 2.0 * std::f64::consts::PI * 30.0, 20.0, t2)
            .unwrap();
        let work = |d: &GearDynamics<MeshStiffnessTable>| Work::new(d.integration.stats, 1);
        let mut crossings = 0;
        for _ in 0..2000 {
            let grid = d.integration.grid;
            let torques = d.integration.torques;
            let mut ready = Series::zeroed();
            let whole = d
                .model
                .whole_step_series(&grid, torques, (&mut ready, &mut 0));
            if whole == WholeStep::Leaves {
                let mut recomputed = Series::zeroed();
                let (mut a, mut b) = (Cursor::at(&grid), Cursor::at(&grid));
                let ra = d.model.integrate_interval(
                    &mut a,
                    grid.step,
                    torques,
                    &mut work(&d),
                    (&mut ready, true),
                );
                let rb = d.model.integrate_interval(
                    &mut b,
                    grid.step,
                    torques,
                    &mut work(&d),
                    (&mut recomputed, false),
                );
                assert_eq!((ra, rb), (Ok(()), Ok(())));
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
        for h in [DEFAULT_MAX_STEP, DEFAULT_MAX_STEP / 4.0] {
            let a = run(&pair, table.clone(), Integrator::TaylorSeries, 4e-2, h);
            let b = run(&pair, table.clone(), Integrator::RungeKutta, 4e-2, h);
            let e = compare(&a, &b);
            assert!(e < 1e-8, "{e:e}");
        }
    }
}
