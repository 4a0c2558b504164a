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

use super::{
    Coefficients, FilterState, MECH, Mech, OMEGA1, OMEGA2, THETA1, THETA2, V1, V2, Y1, Y2,
};
use crate::sensor::ButterworthLowPass;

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

/// Scaled Taylor coefficients of one step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Series {
    pub(super) mech: [Mech; ORDER + 1],
    pub(super) filter: [FilterState; ORDER + 1],
    /// A lower bound of δ over the step: while it is positive the teeth stay in contact and
    /// the force law F = k·δ + c·δ̇ the series used holds throughout.
    pub(super) delta_lower_bound: f64,
}

impl Series {
    /// An all-zero series, storage to [`compute`](Self::compute) into.
    pub(super) fn zeroed() -> Self {
        Self {
            mech: [[0.0; MECH]; ORDER + 1],
            filter: [[0.0; crate::sensor::MAX_FILTER_ORDER]; ORDER + 1],
            delta_lower_bound: 0.0,
        }
    }

    /// The series of the step of length `h` from `x` (mechanics) and `z` (filter) under the
    /// torques `(t1, t2)`, in place (every entry the filter uses is overwritten; the unused
    /// filter states stay zero).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn compute(
        &mut self,
        c: &Coefficients,
        (t1, t2): (f64, f64),
        filter: &ButterworthLowPass,
        x: &Mech,
        z: &FilterState,
        h: f64,
        k: &LocalStiffness,
    ) {
        self.delta_lower_bound = series(c, (t1, t2), filter, (x, z), h, k, self);
    }

    /// Mechanical and filter state at the end of the step.
    #[inline(always)]
    pub(super) fn end(&self, x: &mut Mech, z: &mut FilterState) {
        *x = sum(&self.mech);
        *z = sum(&self.filter);
    }

    /// Mechanical and filter state at fraction `s` ∈ [0, 1] of the step.
    #[inline]
    pub(super) fn at(&self, s: f64, x: &mut Mech, z: &mut FilterState) {
        *x = horner(&self.mech, s);
        *z = horner(&self.filter, s);
    }

    /// θ1 at fraction `s`, and dθ1/ds.
    #[inline]
    pub(super) fn theta1_at(&self, s: f64) -> (f64, f64) {
        let (mut value, mut slope) = (self.mech[ORDER][THETA1], 0.0);
        for n in (0..ORDER).rev() {
            slope = slope * s + value;
            value = value * s + self.mech[n][THETA1];
        }
        (value, slope)
    }
}

fn sum<const N: usize>(c: &[[f64; N]; ORDER + 1]) -> [f64; N] {
    // Highest orders first: the small terms are added before the large ones.
    let mut acc = c[ORDER];
    for row in c[..ORDER].iter().rev() {
        for (a, r) in acc.iter_mut().zip(row) {
            *a += r;
        }
    }
    acc
}

fn horner<const N: usize>(c: &[[f64; N]; ORDER + 1], s: f64) -> [f64; N] {
    let mut acc = c[ORDER];
    for row in c[..ORDER].iter().rev() {
        for (a, r) in acc.iter_mut().zip(row) {
            *a = *a * s + r;
        }
    }
    acc
}

/// Σ a_i·b_(n−i) for a and b of equal length n + 1 (b reversed), with four accumulators:
/// the sums sit on the recurrence's critical path, and one accumulator would serialise them.
#[inline(always)]
fn convolution(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let mut chunks_a = a.chunks_exact(4);
    let mut chunks_b = b.rchunks_exact(4);
    for (ca, cb) in (&mut chunks_a).zip(&mut chunks_b) {
        for j in 0..4 {
            acc[j] += ca[j] * cb[3 - j];
        }
    }
    let rest: f64 = chunks_a
        .remainder()
        .iter()
        .zip(chunks_b.remainder().iter().rev())
        .map(|(x, y)| x * y)
        .sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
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
/// on that chain waits for, are computed alongside.
#[inline(always)]
fn series(
    c: &Coefficients,
    (t1, t2): (f64, f64),
    filter: &ButterworthLowPass,
    (x, z): (&Mech, &FilterState),
    h: f64,
    k: &LocalStiffness,
    out: &mut Series,
) -> f64 {
    const D: usize = STIFFNESS_DEGREE;
    let a = &k.coefficients;
    let delta_at = |x: &Mech| c.rb1 * x[THETA1] - c.rb2 * x[THETA2] + x[Y1] - x[Y2];
    let delta_dot_at = |x: &Mech| c.rb1 * x[OMEGA1] - c.rb2 * x[OMEGA2] + x[V1] - x[V2];
    // θ1's start speed and acceleration, scaled.
    let force0 = a[0] * delta_at(x) + c.mesh_damping * delta_dot_at(x);
    let q1 = h * x[OMEGA1] * k.inv_radius;
    let q2 = 0.5 * h * h * (t1 - c.rb1 * force0) * c.inv_i1 * k.inv_radius;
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
    // δ̈ = g − M·F − (c1·ẏ1 + k1·y1)/m1 + (c2·ẏ2 + k2·y2)/m2.
    let inertance = c.rb1 * c.rb1 * c.inv_i1 + c.rb2 * c.rb2 * c.inv_i2 + c.inv_m1 + c.inv_m2;
    let drive = c.rb1 * t1 * c.inv_i1 - c.rb2 * t2 * c.inv_i2;
    let mut epsilon = [0.0; ORDER];
    let mut delta = [0.0; ORDER + 1];
    let mut delta_dot = [0.0; ORDER + 1];
    delta[0] = delta_at(x);
    delta_dot[0] = delta_dot_at(x);
    out.mech[0] = *x;
    out.filter[0] = *z;
    for n in 0..ORDER {
        let xn = out.mech[n];
        if n >= 3 {
            let e = xn[THETA1] * k.inv_radius;
            epsilon[n] = e;
            // (a1 + 2·a2·q)·ε at order n; ε starts at order 3.
            let mut correction = a[1] * e;
            if n >= 4 {
                correction += 2.0 * a[2] * q1 * epsilon[n - 1];
            }
            if n >= 5 {
                correction += 2.0 * a[2] * q2 * epsilon[n - 2];
            }
            kappa[n] += correction;
        }
        let force = c.mesh_damping * delta_dot[n] + convolution(&kappa[..=n], &delta[..=n]);
        let (tq1, tq2, g) = if n == 0 {
            (t1, t2, drive)
        } else {
            (0.0, 0.0, 0.0)
        };
        let r = h / (n + 1) as f64;
        let bearings =
            (c.c2 * xn[V2] + c.k2 * xn[Y2]) * c.inv_m2 - (c.c1 * xn[V1] + c.k1 * xn[Y1]) * c.inv_m1;
        delta[n + 1] = r * delta_dot[n];
        delta_dot[n + 1] = r * (g + bearings - inertance * force);
        let a1 = (-force - c.c1 * xn[V1] - c.k1 * xn[Y1]) * c.inv_m1;
        let next = &mut out.mech[n + 1];
        next[THETA1] = r * xn[OMEGA1];
        next[OMEGA1] = r * (tq1 - c.rb1 * force) * c.inv_i1;
        next[THETA2] = r * xn[OMEGA2];
        next[OMEGA2] = r * (c.rb2 * force + tq2) * c.inv_i2;
        next[Y1] = r * xn[V1];
        next[V1] = r * a1;
        next[Y2] = r * xn[V2];
        next[V2] = r * (force - c.c2 * xn[V2] - c.k2 * xn[Y2]) * c.inv_m2;
        out.filter[n + 1] = filter.taylor_next(&out.filter[n], a1, r);
    }
    let bound: f64 = delta[1..].iter().map(|d| d.abs()).sum();
    delta[0] - bound
}
