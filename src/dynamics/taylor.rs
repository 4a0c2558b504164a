//! One Taylor-series step of the mechanics and the accelerometer filter on a smooth stretch
//! of the mesh stiffness.
//!
//! Between tooth entries/exits and pit edges the model is linear in the state except through
//! k(θ1), and there k is a polynomial in θ1 ([`super::cells`]). The Taylor coefficients of
//! the solution then follow from a recurrence that costs a few dozen flops per order: each
//! state's coefficient n + 1 is its derivative's coefficient n over n + 1, the mesh force's
//! coefficients are the Cauchy product of k(θ1(t))'s and δ's, and k(θ1(t))'s come from
//! composing the stiffness polynomial with θ1's own series, order by order. The fastest
//! motion (the highest mode near 10 kHz, the filter poles) only sets how many orders are
//! needed, not the step: at h·ω = 1.35 the truncation is (hω)^13/13! ≈ 7·10⁻⁹ of that
//! mode, so one step can span a whole 51.2 kHz sample where Runge–Kutta needs four.
//!
//! Coefficients are scaled by the step: `X[n] = x⁽ⁿ⁾(0)·hⁿ/n!`, so the state at a fraction
//! s of the step is Σ X[n]·sⁿ and the end state is the plain sum.

use super::pair::Pair;
use super::{Coefficients, FilterState, Mech, OMEGA1, OMEGA2, THETA1, THETA2, V1, V2, Y1, Y2};
use crate::sensor::{ButterworthLowPass, MAX_FILTER_ORDER};

/// Highest power of the series.
pub(super) const ORDER: usize = 12;
/// Degree of the local stiffness polynomial ([`super::cells`]).
pub(super) const STIFFNESS_DEGREE: usize = 7;

/// The stiffness on the step as k(θ) = Σ a_m·ξᵐ, ξ = (θ − θ0)·inv_radius, θ0 the step start.
#[derive(Clone, Copy, Debug)]
pub(super) struct LocalStiffness {
    pub(super) coefficients: [f64; STIFFNESS_DEGREE + 1],
    pub(super) inv_radius: f64,
}

/// 1/(n + 1) for each order n: the recurrence's step factors h/(n + 1) without divisions.
const INV_ORDER: [f64; ORDER] = {
    let mut t = [0.0; ORDER];
    let mut n = 0;
    while n < ORDER {
        t[n] = 1.0 / (n + 1) as f64;
        n += 1;
    }
    t
};

/// One order of the series: the mechanics as (pinion, gear) pairs and the filter's four
/// second-order sections as pairs of sections.
type Row = [Pair; ROW];
const ROW: usize = 8;
/// Row entries: (θ1, θ2), (ω1, ω2), (y1, y2), (v1, v2), then the sections' outputs p and
/// rates ṗ, sections (0, 1) and (2, 3).
const THETA: usize = 0;
const OMEGA: usize = 1;
const Y: usize = 2;
const V: usize = 3;
const P: usize = 4;
const Q: usize = 6;

fn row_from(x: &Mech, z: &FilterState) -> Row {
    let section = |k: usize| (z[2 * k], z[2 * k + 1]);
    let ((p0, q0), (p1, q1), (p2, q2), (p3, q3)) = (section(0), section(1), section(2), section(3));
    [
        Pair::new(x[THETA1], x[THETA2]),
        Pair::new(x[OMEGA1], x[OMEGA2]),
        Pair::new(x[Y1], x[Y2]),
        Pair::new(x[V1], x[V2]),
        Pair::new(p0, p1),
        Pair::new(p2, p3),
        Pair::new(q0, q1),
        Pair::new(q2, q3),
    ]
}

fn row_into(row: &Row, x: &mut Mech, z: &mut FilterState) {
    for (i, pair) in [(THETA1, THETA), (OMEGA1, OMEGA), (Y1, Y), (V1, V)] {
        x[i] = row[pair].lo();
    }
    for (i, pair) in [(THETA2, THETA), (OMEGA2, OMEGA), (Y2, Y), (V2, V)] {
        x[i] = row[pair].hi();
    }
    for k in 0..MAX_FILTER_ORDER / 4 {
        z[4 * k] = row[P + k].lo();
        z[4 * k + 1] = row[Q + k].lo();
        z[4 * k + 2] = row[P + k].hi();
        z[4 * k + 3] = row[Q + k].hi();
    }
}

/// The model's constants in the form the recurrence uses, per (pinion, gear) pair.
#[derive(Clone, Copy, Debug)]
pub(super) struct Recurrence {
    rb1: f64,
    rb2: f64,
    mesh_damping: f64,
    inv_i1: f64,
    /// δ̈ per unit mesh force: r_b1²/I1 + r_b2²/I2 + 1/m1 + 1/m2.
    inertance: f64,
    /// (1/I1, 1/I2).
    inv_inertia: Pair,
    /// Angular acceleration per unit mesh force: (−r_b1/I1, r_b2/I2).
    omega_per_force: Pair,
    /// Translational acceleration per unit mesh force: (−1/m1, 1/m2).
    accel_per_force: Pair,
    /// (c1/m1, c2/m2) and (k1/m1, k2/m2).
    damping_rate: Pair,
    stiffness_rate: Pair,
    /// Per pair of filter sections: ω² and 2ζω (zero for unused sections, whose states then
    /// stay zero).
    filter_omega_sq: [Pair; 2],
    filter_two_zeta_omega: [Pair; 2],
}

impl Recurrence {
    pub(super) fn new(c: &Coefficients, filter: &ButterworthLowPass) -> Self {
        let sections = filter.section_coefficients();
        let pair = |f: fn((f64, f64)) -> f64, k: usize| {
            Pair::new(f(sections[2 * k]), f(sections[2 * k + 1]))
        };
        Self {
            rb1: c.rb1,
            rb2: c.rb2,
            mesh_damping: c.mesh_damping,
            inv_i1: c.inv_i1,
            inertance: c.rb1 * c.rb1 * c.inv_i1 + c.rb2 * c.rb2 * c.inv_i2 + c.inv_m1 + c.inv_m2,
            inv_inertia: Pair::new(c.inv_i1, c.inv_i2),
            omega_per_force: Pair::new(-c.rb1 * c.inv_i1, c.rb2 * c.inv_i2),
            accel_per_force: Pair::new(-c.inv_m1, c.inv_m2),
            damping_rate: Pair::new(c.c1 * c.inv_m1, c.c2 * c.inv_m2),
            stiffness_rate: Pair::new(c.k1 * c.inv_m1, c.k2 * c.inv_m2),
            filter_omega_sq: [pair(|s| s.0, 0), pair(|s| s.0, 1)],
            filter_two_zeta_omega: [pair(|s| s.1, 0), pair(|s| s.1, 1)],
        }
    }
}

/// Scaled Taylor coefficients of one step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Series {
    rows: [Row; ORDER + 1],
    /// A lower bound of δ over the step: while it is positive the teeth stay in contact and
    /// the force law F = k·δ + c·δ̇ the series used holds throughout.
    pub(super) delta_lower_bound: f64,
}

impl Series {
    /// An all-zero series, storage to [`compute`](Self::compute) into.
    pub(super) fn zeroed() -> Self {
        Self {
            rows: [[Pair::ZERO; ROW]; ORDER + 1],
            delta_lower_bound: 0.0,
        }
    }

    /// The series of the step of length `h` from `x` (mechanics) and `z` (filter) under the
    /// torques `(t1, t2)`, in place (every entry is overwritten).
    #[inline(always)]
    pub(super) fn compute(
        &mut self,
        rec: &Recurrence,
        torques: (f64, f64),
        (x, z): (&Mech, &FilterState),
        h: f64,
        k: &LocalStiffness,
    ) {
        self.delta_lower_bound = series(rec, torques, (x, z), h, k, self);
    }

    /// Mechanical and filter state at the end of the step.
    #[inline(always)]
    pub(super) fn end(&self, x: &mut Mech, z: &mut FilterState) {
        // Highest orders first: the small terms are added before the large ones.
        let mut acc = self.rows[ORDER];
        for row in self.rows[..ORDER].iter().rev() {
            for (a, r) in acc.iter_mut().zip(row) {
                *a = *a + *r;
            }
        }
        row_into(&acc, x, z);
    }

    /// Mechanical and filter state at fraction `s` ∈ [0, 1] of the step.
    #[inline]
    pub(super) fn at(&self, s: f64, x: &mut Mech, z: &mut FilterState) {
        let mut acc = self.rows[ORDER];
        for row in self.rows[..ORDER].iter().rev() {
            for (a, r) in acc.iter_mut().zip(row) {
                *a = *a * s + *r;
            }
        }
        row_into(&acc, x, z);
    }

    /// θ1 at the end of the step (the sum [`end`](Self::end) gives, without the rest).
    #[inline]
    pub(super) fn theta1_end(&self) -> f64 {
        self.rows[..ORDER]
            .iter()
            .rev()
            .fold(self.rows[ORDER][THETA].lo(), |sum, row| {
                sum + row[THETA].lo()
            })
    }

    /// θ1 at fraction `s`, and dθ1/ds.
    #[inline]
    pub(super) fn theta1_at(&self, s: f64) -> (f64, f64) {
        let (mut value, mut slope) = (self.rows[ORDER][THETA].lo(), 0.0);
        for n in (0..ORDER).rev() {
            slope = slope * s + value;
            value = value * s + self.rows[n][THETA].lo();
        }
        (value, slope)
    }
}

/// Σ a_i·b_i over equal lengths, in two lanes: the sums feed the recurrence's critical path,
/// and one accumulator would serialise them.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = Pair::ZERO;
    let mut chunks_a = a.chunks_exact(2);
    let mut chunks_b = b.chunks_exact(2);
    for (ca, cb) in (&mut chunks_a).zip(&mut chunks_b) {
        acc = acc + Pair::new(ca[0], ca[1]) * Pair::new(cb[0], cb[1]);
    }
    let rest = match (chunks_a.remainder(), chunks_b.remainder()) {
        ([x], [y]) => x * y,
        _ => 0.0,
    };
    (acc.lo() + acc.hi()) + rest
}

/// The working set of the recurrence, order by order.
struct Orders<'a> {
    rec: &'a Recurrence,
    h: f64,
    /// θ1's scaled quadratic (ξ1, ξ2).
    q: (f64, f64),
    /// The stiffness polynomial at the step start.
    a: &'a [f64; STIFFNESS_DEGREE + 1],
    inv_radius: f64,
    torque_rate: Pair,
    drive: f64,
    /// k(θ1(t))'s coefficients.
    kappa: [f64; ORDER + 1],
    /// ε = ξ − q's coefficients.
    epsilon: [f64; ORDER],
    /// δ's coefficients in reverse (δ_j at ORDER − j), so that the Cauchy product with κ
    /// reads both forwards.
    delta_reversed: [f64; ORDER + 1],
    delta_dot: [f64; ORDER + 1],
}

impl Orders<'_> {
    /// Coefficients N + 1 of every state from coefficients N.
    #[inline(always)]
    fn order<const N: usize>(&mut self, rows: &mut [Row; ORDER + 1]) {
        let (rec, a) = (self.rec, self.a);
        let (q1, q2) = self.q;
        let row = rows[N];
        if N >= 3 {
            let e = row[THETA].lo() * self.inv_radius;
            self.epsilon[N] = e;
            // (a1 + 2·a2·q)·ε at order N; ε starts at order 3.
            let mut correction = a[1] * e;
            if N >= 4 {
                correction += 2.0 * a[2] * q1 * self.epsilon[N - 1];
            }
            if N >= 5 {
                correction += 2.0 * a[2] * q2 * self.epsilon[N - 2];
            }
            self.kappa[N] += correction;
        }
        // The newest coefficients (δ_N, δ̇_N) come in last: the older terms' sum is ready by
        // then, so the chain from one order's force to the next stays a few operations long.
        let older = dot(&self.kappa[1..=N], &self.delta_reversed[ORDER + 1 - N..]);
        let force = (older + self.kappa[0] * self.delta_reversed[ORDER - N])
            + rec.mesh_damping * self.delta_dot[N];
        let r = self.h * INV_ORDER[N];
        // (c1·ẏ1 + k1·y1)/m1, (c2·ẏ2 + k2·y2)/m2.
        let bearings = rec.damping_rate * row[V] + rec.stiffness_rate * row[Y];
        let g = if N == 0 { self.drive } else { 0.0 };
        self.delta_reversed[ORDER - N - 1] = r * self.delta_dot[N];
        self.delta_dot[N + 1] = r * (g + (bearings.hi() - bearings.lo()) - rec.inertance * force);
        let accel = rec.accel_per_force * force - bearings;
        let angular = if N == 0 {
            rec.omega_per_force * force + self.torque_rate
        } else {
            rec.omega_per_force * force
        };
        // The sections' inputs: ÿ1 into the first, each section's output into the next.
        let input = [
            Pair::new(accel.lo(), row[P].lo()),
            Pair::new(row[P].hi(), row[P + 1].lo()),
        ];
        let rp = Pair::splat(r);
        let next = &mut rows[N + 1];
        next[THETA] = rp * row[OMEGA];
        next[OMEGA] = rp * angular;
        next[Y] = rp * row[V];
        next[V] = rp * accel;
        for s in 0..2 {
            let (p, q) = (row[P + s], row[Q + s]);
            next[P + s] = rp * q;
            next[Q + s] =
                rp * (rec.filter_omega_sq[s] * (input[s] - p) - rec.filter_two_zeta_omega[s] * q);
        }
    }
}

/// The series of the mechanics and the filter into `out`; returns a lower bound of δ over
/// the step.
///
/// k(θ1(t)) is composed in two parts. θ1's rotation over the step is, to 10⁻⁷ of it, the
/// quadratic q(s) = ξ1·s + ξ2·s² of its start speed and acceleration (ξ = angle·inv_radius);
/// k(q(s)) is a polynomial in s, composed once by Horner's rule. The rest ε = ξ − q (the
/// vibration's share of θ1, from order 3 on) enters through k'(q) ≈ a1 + 2·a2·q; the terms
/// dropped, 3·a3·q²·ε and a2·ε², are below 10⁻¹¹ of k on the default pair.
///
/// The mesh force needs δ and δ̇, which have a recurrence of their own (δ̈ is a combination
/// of F and the bearing terms): carrying them keeps the chain from one order's force to the
/// next at three operations, and the states' coefficients and the filter's, which nothing
/// on that chain waits for, are computed alongside, pinion and gear (and pairs of filter
/// sections) in the two lanes of one instruction.
#[inline(always)]
fn series(
    rec: &Recurrence,
    (t1, t2): (f64, f64),
    (x, z): (&Mech, &FilterState),
    h: f64,
    k: &LocalStiffness,
    out: &mut Series,
) -> f64 {
    const D: usize = STIFFNESS_DEGREE;
    let a = &k.coefficients;
    let delta_at = |x: &Mech| rec.rb1 * x[THETA1] - rec.rb2 * x[THETA2] + x[Y1] - x[Y2];
    let delta_dot_at = |x: &Mech| rec.rb1 * x[OMEGA1] - rec.rb2 * x[OMEGA2] + x[V1] - x[V2];
    // θ1's start speed and acceleration, scaled.
    let force0 = a[0] * delta_at(x) + rec.mesh_damping * delta_dot_at(x);
    let q1 = h * x[OMEGA1] * k.inv_radius;
    let q2 = 0.5 * h * h * (t1 - rec.rb1 * force0) * rec.inv_i1 * k.inv_radius;
    // k(q(s)) by Horner's rule on polynomials in s, truncated at ORDER.
    let mut kappa = [0.0; ORDER + 1];
    kappa[0] = a[D];
    let mut degree = 0;
    for m in (0..D).rev() {
        degree = (degree + 2).min(ORDER);
        for j in (1..=degree).rev() {
            kappa[j] = kappa[j - 1] * q1 + if j >= 2 { kappa[j - 2] * q2 } else { 0.0 };
        }
        kappa[0] = a[m];
    }
    // δ̈ = drive − inertance·F − (c1·ẏ1 + k1·y1)/m1 + (c2·ẏ2 + k2·y2)/m2.
    let torque_rate = rec.inv_inertia * Pair::new(t1, t2);
    let drive = rec.rb1 * torque_rate.lo() - rec.rb2 * torque_rate.hi();
    let mut w = Orders {
        rec,
        h,
        q: (q1, q2),
        a,
        inv_radius: k.inv_radius,
        torque_rate,
        drive,
        kappa,
        epsilon: [0.0; ORDER],
        delta_reversed: [0.0; ORDER + 1],
        delta_dot: [0.0; ORDER + 1],
    };
    w.delta_reversed[ORDER] = delta_at(x);
    w.delta_dot[0] = delta_dot_at(x);
    out.rows[0] = row_from(x, z);
    // One copy of the order step per order: the Cauchy products get fixed lengths and the
    // special cases of the low orders are resolved at compile time.
    macro_rules! orders {
        ($($n:literal)*) => { $( w.order::<$n>(&mut out.rows); )* };
    }
    orders!(0 1 2 3 4 5 6 7 8 9 10 11);
    const _: () = assert!(ORDER == 12, "the orders! list above must count to ORDER");
    let delta_reversed = w.delta_reversed;
    let bound: f64 = delta_reversed[..ORDER].iter().map(|d| d.abs()).sum();
    delta_reversed[ORDER] - bound
}

#[cfg(test)]
mod tests {
    use super::super::taylor_tests::severe_table;
    use super::super::{DynamicsParams, GearDynamics, STEEL_DENSITY, pit_edge_angles, split};
    use super::*;
    use crate::geometry::{GearPair, GearPairParams};
    use crate::sensor::SensorParams;
    use crate::tvms::{ConstantStiffness, MeshStiffness};

    fn model<S: MeshStiffness + Clone>(
        pair: &GearPair,
        stiffness: S,
        breaks: &[f64],
        sensor: SensorParams,
    ) -> GearDynamics<S> {
        let params = DynamicsParams {
            sensor,
            ..DynamicsParams::from_geometry(pair, STEEL_DENSITY)
        };
        let mut d =
            GearDynamics::new_with_smoothness_breaks(pair, stiffness, 4.2e8, params, breaks)
                .unwrap();
        let t1 = 20.0;
        let t2 = -t1 * pair.gear().base_radius() / pair.pinion().base_radius();
        d.initialize(0.3, 2.0 * std::f64::consts::PI * 30.0, t1, t2)
            .unwrap();
        d
    }

    /// The first-order coefficients are the step times the right-hand side: this pins the
    /// packing of states into (pinion, gear) and section pairs, and each update's formula.
    #[test]
    fn first_coefficients_are_the_step_times_the_right_hand_side() {
        // A constant stiffness, so that the series' polynomial and the right-hand side's
        // table agree exactly (the table's cells agree only to 10⁻⁹, which the near-balance
        // of torque and mesh force in ω̇1 would amplify).
        let k = ConstantStiffness {
            stiffness: 3.7e8,
            pairs_in_contact: 1,
        };
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let mut d = model(&pair, k, &[], SensorParams::default());
        let mut st = d.state();
        st.pinion_v_y += 1e-3;
        st.gear_v_y -= 2e-4;
        for (i, f) in st.filter.iter_mut().enumerate() {
            *f = 3.0 - i as f64;
        }
        d.restart_from(&st);
        let x = d.x;
        let (local, _) = d.taylor_local(&x, &d.window).ok().unwrap();
        let h = 1e-5;
        let mut series = Series::zeroed();
        d.series_into(&mut series, &x, h, &local.stiffness);
        let mut dx = [0.0; super::super::MECH];
        let a1 = d.mech_derivative(split(&x).0, &d.segment, &mut dx);
        let mut dz = [0.0; MAX_FILTER_ORDER];
        d.filter.derivative(split(&x).1, a1, &mut dz);
        let (mut m, mut f) = ([0.0; super::super::MECH], [0.0; MAX_FILTER_ORDER]);
        row_into(&series.rows[1], &mut m, &mut f);
        for (i, (&got, &want)) in m.iter().zip(&dx).enumerate() {
            let want = h * want;
            assert!(
                (got - want).abs() <= 1e-11 * want.abs(),
                "state {i}: {got:e} vs {want:e}"
            );
        }
        for (i, (&got, &want)) in f.iter().zip(&dz).enumerate() {
            let want = h * want;
            assert!(
                (got - want).abs() <= 1e-11 * want.abs(),
                "filter state {i}: {got:e} vs {want:e}"
            );
        }
        // Order 0 is the state itself.
        let (mut m0, mut f0) = ([0.0; super::super::MECH], [0.0; MAX_FILTER_ORDER]);
        row_into(&series.rows[0], &mut m0, &mut f0);
        assert_eq!((m0, f0), (*split(&x).0, *split(&x).1));
    }

    /// A lower-order filter leaves its unused sections exactly at rest through Taylor steps.
    #[test]
    fn unused_filter_sections_stay_at_rest() {
        let (pair, table) = severe_table();
        let breaks = pit_edge_angles(&table);
        let mut d = model(
            &pair,
            table,
            &breaks,
            SensorParams {
                order: 4,
                ..SensorParams::default()
            },
        );
        for _ in 0..2000 {
            d.advance(1.0 / 51_200.0).unwrap();
        }
        assert!(d.stats().taylor_steps > 1000);
        let z = d.state().filter;
        assert!(z[..4].iter().any(|&v| v != 0.0), "{z:?}");
        assert!(z[4..].iter().all(|&v| v == 0.0), "{z:?}");
    }
}
