//! Potential-energy compliances of one tooth pair at one contact position (docs/stiffness.md,
//! docs/pits.md).
//!
//! Each tooth is a cantilever from its base circle (the target paper's choice, the default);
//! with `base_root_mismatch` the pinion (r_f < r_b) gets a straight segment from the root to the
//! base circle and the gear (r_f > r_b) is integrated only down to its root circle. The
//! beam terms are the x-form integrals
//!
//! ```text
//! 1/k_b = ∫ M²/(E I(x)) dx,  1/k_s = ∫ 1.2 cos²α1/(G A(x)) dx,  1/k_a = ∫ sin²α1/(E A(x)) dx,
//! M = (X_c − X) cos α1 − h_c sin α1 (per unit load),
//! ```
//!
//! evaluated in the roll angle β of the flank (dx = r_b β cos α dβ, α = α2 − β), split at every
//! pit edge with end-clustered Gauss–Legendre pieces. A pitted section loses the union of its
//! pits' strips: A_p = A − ΔA, I_p = I − I_removed − S²/A_p (parallel-axis form about the shifted
//! centroid, S the first moment of the removed strips). The bending arm keeps the healthy
//! neutral axis, as the target paper's list of modified terms implies. The Hertz term uses the
//! effective width at the contact height; the Sainsot fillet-foundation term keeps the full
//! width (pits are far from the fillet) with the definitions of docs/decisions.md ("Fillet foundation").
//!
//! [`alpha_form`] gives the healthy closed-form α-integrands of Chen & Shao as an independent
//! check of the x-form.

use crate::geometry::{ContactPosition, Gear, GearPair, ToothContact};
use crate::pitting::PitLayout;
use crate::quadrature::Rule;
use std::f64::consts::PI;

/// Compliances (m/N) of one tooth under a unit load along the line of action.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ToothCompliance {
    /// Bending, 1/k_b.
    pub bending: f64,
    /// Shear, 1/k_s.
    pub shear: f64,
    /// Axial compression, 1/k_a.
    pub axial: f64,
    /// Fillet-foundation (gear body), 1/k_f (Sainsot et al. 2004).
    pub foundation: f64,
}

impl ToothCompliance {
    /// Sum of the four terms, m/N.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// Compliances (m/N) of one pinion–gear tooth pair: the terms act in series.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairCompliance {
    /// Hertzian contact, 1/k_h.
    pub hertz: f64,
    /// Pinion tooth terms.
    pub pinion: ToothCompliance,
    /// Gear tooth terms.
    pub gear: ToothCompliance,
}

impl PairCompliance {
    /// Total compliance 1/k_pair, m/N.
    pub fn total(&self) -> f64 {
        self.hertz + self.pinion.total() + self.gear.total()
    }
    /// Pair stiffness k_pair, N/m.
    pub fn stiffness(&self) -> f64 {
        1.0 / self.total()
    }
}

/// Hertzian contact compliance 4(1 − ν²)/(π E w) of a line contact of width `width` (m), both
/// bodies of the same material (E in Pa); infinite for zero width.
pub fn hertz_compliance(youngs_modulus: f64, poisson_ratio: f64, width: f64) -> f64 {
    4.0 * (1.0 - poisson_ratio * poisson_ratio) / (PI * youngs_modulus * width)
}

/// Sainsot, Velex & Duverger (2004) coefficients (A, B, C, D, E, F) for L*, M*, P*, Q*.
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The fillet-foundation model of one gear: Sainsot's polynomial coefficients evaluated at
/// h_f = r_f/r_int and θ_f (ROSS formula, ρ* = c*/(1 − sin α0), with the depth h_F of the
/// gear's cutter flank in place of ha*: the same for the shared rack), and S_f = 2 r_f θ_f.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foundation {
    /// [L*, M*, P*, Q*].
    pub coefficients: [f64; 4],
    /// θ_f, rad.
    pub theta_f: f64,
    /// h_f = r_f / r_int.
    pub h_f: f64,
    /// S_f = 2 r_f θ_f, m.
    pub s_f: f64,
    root_radius: f64,
}

impl Foundation {
    /// The foundation of `gear` in `pair`.
    pub fn new(pair: &GearPair, gear: &Gear) -> Self {
        let p = pair.params();
        let rho = p.clearance_coefficient / (1.0 - p.pressure_angle.sin());
        // A deeper cutter with the same tip rounding has a narrower tip, so the fillet–root
        // junction lies further from the space's middle: 2 tan α0 per unit of depth.
        let theta_f = (PI / 2.0
            + 2.0 * p.pressure_angle.tan() * (gear.straight_flank_depth() - rho)
            + 2.0 * rho / p.pressure_angle.cos())
            / f64::from(gear.teeth());
        let h_f = gear.root_radius() / gear.bore_radius();
        let coefficients = SAINSOT.map(|[a, b, c, d, e, f]| {
            a / (theta_f * theta_f) + b * h_f * h_f + c * h_f / theta_f + d / theta_f + e * h_f + f
        });
        Self {
            coefficients,
            theta_f,
            h_f,
            s_f: 2.0 * gear.root_radius() * theta_f,
            root_radius: gear.root_radius(),
        }
    }

    /// 1/k_f (m/N) for the contact at `x_c`, `h_c` (centre-line position and half thickness of
    /// the contact point, m) and load angle α1, for Young's modulus E (Pa) and face width L (m).
    /// u_f = X_c − h_c tan α1 − r_f.
    pub fn compliance(&self, x_c: f64, h_c: f64, load_angle: f64, e: f64, width: f64) -> f64 {
        let [l, m, p, q] = self.coefficients;
        let uf = (x_c - h_c * load_angle.tan() - self.root_radius) / self.s_f;
        let tan = load_angle.tan();
        load_angle.cos().powi(2) / (e * width) * (l * uf * uf + m * uf + p * (1.0 + q * tan * tan))
    }
}

/// Beam and foundation model of one tooth (pinion with its pits, or gear).
#[derive(Clone, Debug)]
pub struct ToothBeam {
    gear: Gear,
    foundation: Foundation,
    youngs_modulus: f64,
    shear_modulus: f64,
    face_width: f64,
    /// Root roll angle of the integration (0 = base circle; > 0 when the gear is integrated
    /// only from its root circle).
    lower_roll: f64,
    /// Straight root segment below the base circle: (bottom X, length), if modelled.
    straight_root: Option<(f64, f64)>,
    pits: PitLayout,
    /// Roll angles of the pits' breakpoint heights, sorted.
    pit_breaks: Vec<f64>,
}

impl ToothBeam {
    /// The beam of `gear` in `pair`, carrying `pits` (use [`PitLayout::healthy`] for a healthy
    /// tooth). Pits must have been validated against the tooth (their heights lie on the flank).
    pub fn new(pair: &GearPair, gear: &Gear, pits: &PitLayout, base_root_mismatch: bool) -> Self {
        let p = pair.params();
        let (rb, rf, a2) = (
            gear.base_radius(),
            gear.root_radius(),
            gear.base_half_tooth_angle(),
        );
        let (lower_roll, straight_root) = match (base_root_mismatch, rf < rb) {
            (false, _) => (0.0, None),
            (true, true) => {
                let a3 = (rb * a2.sin() / rf).asin();
                let bottom = rf * a3.cos();
                (0.0, Some((bottom, rb * a2.cos() - bottom)))
            }
            (true, false) => (((rf / rb).powi(2) - 1.0).sqrt(), None),
        };
        let pits = if pits.is_healthy() {
            PitLayout::healthy()
        } else {
            pits.clone()
        };
        let pit_breaks = pits
            .breakpoint_heights()
            .into_iter()
            .filter_map(|h| gear.roll_angle_at_height(h))
            .collect();
        Self {
            gear: *gear,
            foundation: Foundation::new(pair, gear),
            youngs_modulus: p.youngs_modulus,
            shear_modulus: p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio)),
            face_width: p.face_width,
            lower_roll,
            straight_root,
            pits,
            pit_breaks,
        }
    }

    /// The pits this tooth carries.
    pub fn pits(&self) -> &PitLayout {
        &self.pits
    }

    /// Face width in contact at `height` (m): L minus the union of the pit widths there.
    pub fn effective_width(&self, height: f64, scratch: &mut Vec<(f64, f64, f64)>) -> f64 {
        self.face_width - self.pits.removed_at(height, scratch).width
    }

    /// Roll angles (rad) where the integrand is not smooth, between the root of the integration
    /// and `roll`, with both ends: the pieces for the quadrature.
    fn pieces(&self, roll: f64, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.lower_roll);
        out.extend(
            self.pit_breaks
                .iter()
                .copied()
                .filter(|&b| b > self.lower_roll && b < roll),
        );
        out.push(roll);
    }

    /// Bending, shear, axial and foundation compliance for the contact `c` on this tooth.
    pub fn compliance(
        &self,
        rule: &Rule,
        c: &ToothContact,
        work: &mut Workspace,
    ) -> ToothCompliance {
        let g = &self.gear;
        let (rb, a2) = (g.base_radius(), g.base_half_tooth_angle());
        let (sin1, cos1) = c.load_angle.sin_cos();
        let x_c = g.centre_line_position(c.roll_angle);
        let h_c = g.half_thickness(c.roll_angle);
        let (e, gm, l) = (self.youngs_modulus, self.shear_modulus, self.face_width);
        let arm = |x: f64| (x_c - x) * cos1 - h_c * sin1;
        let x_base = rb * a2.cos();

        self.pieces(c.roll_angle, &mut work.breaks);
        let healthy = self.pits.pits().is_empty();
        let pits = &self.pits;
        let scratch = &mut work.strips;
        // [∫ M²/I dx, ∫ dx/A] over the flank, in the roll angle β.
        let mut sums = [0.0; 2];
        for w in work.breaks.windows(2) {
            let piece = rule.integrate_clustered_many(w[0], w[1], |beta| {
                let alpha = a2 - beta;
                let (sa, ca) = alpha.sin_cos();
                let h = rb * (beta * ca + sa);
                let x = rb * (ca - beta * sa);
                let dx = rb * beta * ca;
                let area0 = 2.0 * h * l;
                let inertia0 = 2.0 / 3.0 * h * h * h * l;
                let (area, inertia) = if healthy {
                    (area0, inertia0)
                } else {
                    let r = pits.removed_at(x - x_base, scratch);
                    let area = area0 - r.area;
                    // Removed strips about the healthy neutral axis y = 0 (flank at y = h).
                    let first = h * r.area - 0.5 * r.depth_moment1;
                    let own = h * h * r.area - h * r.depth_moment1 + r.depth_moment2 / 3.0;
                    (area, inertia0 - own - first * first / area)
                };
                let m = arm(x);
                [m * m / inertia * dx, dx / area]
            });
            sums[0] += piece[0];
            sums[1] += piece[1];
        }
        if let Some((bottom, len)) = self.straight_root {
            // Constant section h = r_b sin α2; M is linear in X, so ∫M² dX is exact.
            let h = rb * a2.sin();
            let inertia = 2.0 / 3.0 * h * h * h * l;
            let (m_bottom, m_top) = (arm(bottom), arm(x_base));
            sums[0] += (m_bottom.powi(3) - m_top.powi(3)) / (3.0 * cos1) / inertia;
            sums[1] += len / (2.0 * h * l);
        }
        ToothCompliance {
            bending: sums[0] / e,
            shear: 1.2 * cos1 * cos1 * sums[1] / gm,
            axial: sin1 * sin1 * sums[1] / e,
            foundation: self.foundation.compliance(x_c, h_c, c.load_angle, e, l),
        }
    }
}

/// Reusable scratch storage for [`ToothBeam::compliance`] (avoids allocation per call).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    breaks: Vec<f64>,
    strips: Vec<(f64, f64, f64)>,
}
/// One pinion–gear tooth pair: the pinion beam (with the pits of tooth 0 when it is the
/// pitted tooth), the gear beam and the Hertz term.
#[derive(Clone, Debug)]
pub struct PairModel {
    pinion: ToothBeam,
    gear: ToothBeam,
    rule: Rule,
    youngs_modulus: f64,
    poisson_ratio: f64,
}

impl PairModel {
    /// The pair model of `pair` with the pinion tooth carrying `pits`, integrated with `rule`
    /// on every piece.
    pub fn new(pair: &GearPair, pits: &PitLayout, base_root_mismatch: bool, rule: Rule) -> Self {
        let p = pair.params();
        Self {
            pinion: ToothBeam::new(pair, pair.pinion(), pits, base_root_mismatch),
            gear: ToothBeam::new(pair, pair.gear(), &PitLayout::healthy(), base_root_mismatch),
            rule,
            youngs_modulus: p.youngs_modulus,
            poisson_ratio: p.poisson_ratio,
        }
    }

    /// The pinion tooth's beam.
    pub fn pinion(&self) -> &ToothBeam {
        &self.pinion
    }

    /// Compliances of the pair at the contact position `c`.
    pub fn compliance(&self, c: &ContactPosition, work: &mut Workspace) -> PairCompliance {
        let width = self
            .pinion
            .effective_width(c.pinion.height, &mut work.strips);
        PairCompliance {
            hertz: hertz_compliance(self.youngs_modulus, self.poisson_ratio, width),
            pinion: self.pinion.compliance(&self.rule, &c.pinion, work),
            gear: self.gear.compliance(&self.rule, &c.gear, work),
        }
    }
}

/// Bending, shear and axial compliance (m/N) of a healthy tooth of `gear` cantilevered from the
/// base circle, by the closed-form α-integrands of Chen & Shao (docs/stiffness.md), for the
/// contact `c`, Young's modulus E (Pa), Poisson's ratio ν and face width L (m). One plain
/// Gauss–Legendre rule over α ∈ [−α1, α2]: the integrands are smooth. An independent check of
/// the x-form of [`ToothBeam`].
pub fn alpha_form(
    gear: &Gear,
    c: &ToothContact,
    youngs_modulus: f64,
    poisson_ratio: f64,
    face_width: f64,
    rule: &Rule,
) -> [f64; 3] {
    let a2 = gear.base_half_tooth_angle();
    let a1 = c.load_angle;
    let (s1, c1) = a1.sin_cos();
    let el = youngs_modulus * face_width;
    let bending = rule.integrate(-a1, a2, |a| {
        let (sa, ca) = a.sin_cos();
        let beta = a2 - a;
        let num = 1.0 + c1 * (beta * sa - ca);
        3.0 * num * num * beta * ca / (2.0 * el * (sa + beta * ca).powi(3))
    });
    let shear = rule.integrate(-a1, a2, |a| {
        let (sa, ca) = a.sin_cos();
        let beta = a2 - a;
        1.2 * (1.0 + poisson_ratio) * beta * ca * c1 * c1 / (el * (sa + beta * ca))
    });
    let axial = rule.integrate(-a1, a2, |a| {
        let (sa, ca) = a.sin_cos();
        let beta = a2 - a;
        beta * ca * s1 * s1 / (2.0 * el * (sa + beta * ca))
    });
    [bending, shear, axial]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::GearPairParams;
    use crate::pitting::{PitShape, PittingLevel};
    use std::num::NonZeroUsize;

    fn rule(n: usize) -> Rule {
        Rule::gauss_legendre(NonZeroUsize::new(n).unwrap())
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn alpha_form_equals_x_form_for_healthy_teeth() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let p = *pair.params();
        let model = PairModel::new(&pair, &PitLayout::healthy(), false, rule(24));
        let reference = rule(48);
        let mut work = Workspace::default();
        let end = pair.engagement_angle();
        for theta in [0.0, 0.2 * end, 0.5 * end, 0.8 * end, end] {
            let c = pair.contact(theta);
            let got = model.compliance(&c, &mut work);
            for (tooth, contact, x) in [
                (pair.pinion(), c.pinion, got.pinion),
                (pair.gear(), c.gear, got.gear),
            ] {
                let [b, s, a] = alpha_form(
                    tooth,
                    &contact,
                    p.youngs_modulus,
                    p.poisson_ratio,
                    p.face_width,
                    &reference,
                );
                assert!(
                    rel(x.bending, b) < 1e-8,
                    "bending at {theta}: {} vs {b}",
                    x.bending
                );
                assert!(rel(x.shear, s) < 1e-8, "shear at {theta}");
                if a > 1e-20 {
                    assert!(rel(x.axial, a) < 1e-8, "axial at {theta}");
                }
            }
        }
    }

    #[test]
    fn hertz_is_pi_e_l_over_4_1_minus_nu2() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let p = pair.params();
        let model = PairModel::new(&pair, &PitLayout::healthy(), false, rule(16));
        let c = model.compliance(&pair.contact(0.1), &mut Workspace::default());
        let k_h = PI * p.youngs_modulus * p.face_width / (4.0 * (1.0 - p.poisson_ratio.powi(2)));
        assert!(rel(1.0 / c.hertz, k_h) < 1e-15);
    }

    #[test]
    fn foundation_parameters_match_the_reconstructed_pair() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let f1 = Foundation::new(&pair, pair.pinion());
        let f2 = Foundation::new(&pair, pair.gear());
        assert!((f1.theta_f - 0.157268).abs() < 1e-6);
        assert!((f2.theta_f - 0.060230).abs() < 1e-6);
        assert!((f1.h_f - 1.8083).abs() < 1e-4 && (f2.h_f - 3.1150).abs() < 1e-4);
        assert!((f1.s_f - 8.5318e-3).abs() < 1e-7 && (f2.s_f - 9.3809e-3).abs() < 1e-7);
    }

    #[test]
    fn mismatch_option_softens_the_pinion_and_stiffens_the_gear() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let base = PairModel::new(&pair, &PitLayout::healthy(), false, rule(24));
        let mism = PairModel::new(&pair, &PitLayout::healthy(), true, rule(24));
        let mut w = Workspace::default();
        let c = pair.contact(0.3);
        let (a, b) = (base.compliance(&c, &mut w), mism.compliance(&c, &mut w));
        assert!(b.pinion.bending > a.pinion.bending && b.pinion.shear > a.pinion.shear);
        assert!(b.gear.bending < a.gear.bending && b.gear.shear < a.gear.shear);
        assert_eq!(a.pinion.foundation, b.pinion.foundation);
    }

    #[test]
    fn pits_in_contact_reduce_hertz_width_and_section() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let shape = PitShape::default();
        let pits = PitLayout::preset(PittingLevel::Slight, &shape, 20e-3);
        let healthy = PairModel::new(&pair, &PitLayout::healthy(), false, rule(24));
        let pitted = PairModel::new(&pair, &pits, false, rule(24));
        let mut w = Workspace::default();
        let theta = pair.pinion_angle_at_contact_height(shape.u).unwrap();
        let c = pair.contact(theta);
        let (a, b) = (
            healthy.compliance(&c, &mut w),
            pitted.compliance(&c, &mut w),
        );
        // 4 pits of full width 0.6 mm at their centre height: L_eff = 20 − 2.4 mm.
        assert!(rel(a.hertz / b.hertz, 17.6 / 20.0) < 1e-12);
        assert!(b.pinion.bending > a.pinion.bending);
        assert!(b.pinion.shear > a.pinion.shear);
        assert_eq!(a.gear, b.gear);
    }
}
