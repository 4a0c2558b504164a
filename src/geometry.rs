//! Involute spur gear pair: derived radii, contact ratio, and the mapping from the pinion
//! angle θ1 to the contact position on the pinion and the gear tooth.
//!
//! Conventions (gear-model.md §2.1–2.2, Chen & Shao / Liang): every tooth is described in its
//! own frame with the origin at the gear centre and x along the tooth centre line. A point of
//! the involute flank is labelled by its roll angle β = α2 − α, where α2 is the half tooth
//! angle on the base circle and α the angle of the potential-energy integrals; β = 0 is the
//! base-circle root point and β = φ (the roll angle of the contact) is the contact point, so the
//! current contact sits at α = −α1 with α1 = φ − α2. Heights ("contact height", pit centre
//! heights) are measured along the tooth centre line from the base-circle root point.
//!
//! θ1 = 0 when pinion tooth 0 enters contact, i.e. when the gear tip circle crosses the line of
//! action. The general form (any addendum coefficient) is used; with the standard centre
//! distance the working pressure angle equals α0.

use std::f64::consts::PI;
use thiserror::Error;

/// Inputs of a standard (unshifted, standard centre distance) involute spur gear pair, SI units.
///
/// [`Default`] is this project's *reconstruction* of the target paper's Table 1, which has not
/// been recovered (gear-model.md §0, §1.3): z1 = 18, z2 = 47, m = 3.5 mm, α0 = 20°, ha* = 1,
/// c* = 0.25, L = 20 mm, E = 206 GPa, ν = 0.3, bore radii 15 mm / 25 mm. m = 3.5 mm is inferred
/// (it puts the first pit layer, u = 1.9 mm, on the pitch line); L, E, ν and the bores are
/// placeholders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearPairParams {
    /// Teeth of the driving (pitted) pinion, z1.
    pub pinion_teeth: u32,
    /// Teeth of the driven gear, z2.
    pub gear_teeth: u32,
    /// Module m, m.
    pub module: f64,
    /// Pressure angle α0, rad.
    pub pressure_angle: f64,
    /// Addendum coefficient ha* (tip radius r + ha*·m).
    pub addendum_coefficient: f64,
    /// Clearance coefficient c* (root radius r − (ha* + c*)·m).
    pub clearance_coefficient: f64,
    /// Face width L, m.
    pub face_width: f64,
    /// Young's modulus E of both gears, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν of both gears.
    pub poisson_ratio: f64,
    /// Pinion hub bore radius, m (enters the fillet-foundation term).
    pub pinion_bore_radius: f64,
    /// Gear hub bore radius, m (enters the fillet-foundation term).
    pub gear_bore_radius: f64,
}

impl Default for GearPairParams {
    /// The reconstruction of the target paper's Table 1 (see the type's documentation).
    fn default() -> Self {
        Self {
            pinion_teeth: 18,
            gear_teeth: 47,
            module: 3.5e-3,
            pressure_angle: 20f64.to_radians(),
            addendum_coefficient: 1.0,
            clearance_coefficient: 0.25,
            face_width: 20e-3,
            youngs_modulus: 206e9,
            poisson_ratio: 0.3,
            pinion_bore_radius: 15e-3,
            gear_bore_radius: 25e-3,
        }
    }
}

/// Invalid gear geometry. Each variant names the offending parameter by the FMU's variable
/// name (`module`, `pinion.teeth`, `poisson_ratio`, ...).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GeometryError {
    /// A real parameter is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NotFinite {
        /// FMU variable name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("{name} = {value} is out of range: {requirement}")]
    OutOfRange {
        /// FMU variable name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        requirement: &'static str,
    },
    /// The contact ratio is below one: the mesh would lose contact between teeth.
    #[error(
        "contact ratio {contact_ratio:.6} < 1: the teeth lose contact \
         (raise addendum_coefficient or the tooth numbers)"
    )]
    ContactRatioBelowOne {
        /// The computed contact ratio.
        contact_ratio: f64,
    },
    /// The mating tip circle reaches below this gear's base circle (the path of contact starts
    /// before the interference point): the involute would be undercut.
    #[error(
        "{name}: the mating tip reaches below the base circle (interference/undercut); \
         use more teeth or a smaller addendum_coefficient"
    )]
    Undercut {
        /// FMU variable name of the tooth number of the undercut gear.
        name: &'static str,
    },
    /// The tooth comes to a point below the tip circle.
    #[error("{name}: the tooth is pointed below the tip circle (addendum_coefficient too large)")]
    PointedTooth {
        /// FMU variable name of the tooth number of the pointed gear.
        name: &'static str,
    },
}

/// Derived geometry of one gear of the pair. Radii in m, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gear {
    teeth: u32,
    pitch_radius: f64,
    base_radius: f64,
    tip_radius: f64,
    root_radius: f64,
    bore_radius: f64,
    base_half_tooth_angle: f64,
}

impl Gear {
    fn new(teeth: u32, p: &GearPairParams, bore_radius: f64) -> Self {
        let pitch_radius = p.module * f64::from(teeth) / 2.0;
        Self {
            teeth,
            pitch_radius,
            base_radius: pitch_radius * p.pressure_angle.cos(),
            tip_radius: pitch_radius + p.addendum_coefficient * p.module,
            root_radius: pitch_radius
                - (p.addendum_coefficient + p.clearance_coefficient) * p.module,
            bore_radius,
            base_half_tooth_angle: PI / (2.0 * f64::from(teeth)) + involute(p.pressure_angle),
        }
    }

    /// Number of teeth.
    pub fn teeth(&self) -> u32 {
        self.teeth
    }
    /// Pitch (reference) circle radius, m.
    pub fn pitch_radius(&self) -> f64 {
        self.pitch_radius
    }
    /// Base circle radius, m.
    pub fn base_radius(&self) -> f64 {
        self.base_radius
    }
    /// Tip (addendum) circle radius, m.
    pub fn tip_radius(&self) -> f64 {
        self.tip_radius
    }
    /// Root (dedendum) circle radius, m.
    pub fn root_radius(&self) -> f64 {
        self.root_radius
    }
    /// Hub bore radius, m.
    pub fn bore_radius(&self) -> f64 {
        self.bore_radius
    }
    /// Half tooth angle on the base circle, α2 = π/(2z) + inv α0, rad.
    pub fn base_half_tooth_angle(&self) -> f64 {
        self.base_half_tooth_angle
    }
    /// Roll angle of the tip circle, sqrt((r_a/r_b)² − 1), rad.
    pub fn tip_roll_angle(&self) -> f64 {
        ((self.tip_radius / self.base_radius).powi(2) - 1.0).sqrt()
    }

    /// Half tooth thickness h (m) at the flank point of roll angle `beta` (rad), measured
    /// perpendicular to the tooth centre line.
    pub fn half_thickness(&self, beta: f64) -> f64 {
        let alpha = self.base_half_tooth_angle - beta;
        self.base_radius * (beta * alpha.cos() + alpha.sin())
    }

    /// Distance X (m) from the gear centre, along the tooth centre line, of the flank point of
    /// roll angle `beta`.
    pub fn centre_line_position(&self, beta: f64) -> f64 {
        let alpha = self.base_half_tooth_angle - beta;
        self.base_radius * (alpha.cos() - beta * alpha.sin())
    }

    /// Height (m) of the flank point of roll angle `beta` above the base-circle root point,
    /// along the tooth centre line.
    pub fn height(&self, beta: f64) -> f64 {
        self.centre_line_position(beta) - self.base_radius * self.base_half_tooth_angle.cos()
    }

    /// Roll angle (rad) of the flank point at `height` (m) above the base-circle root point,
    /// or `None` if that height is not on the involute between base and tip circle.
    pub fn roll_angle_at_height(&self, height: f64) -> Option<f64> {
        let tip = self.tip_roll_angle();
        if !(0.0..=self.height(tip)).contains(&height) {
            return None;
        }
        // height(β) is increasing on [0, tip] (dX/dβ = r_b β cos α > 0): bisection is safe;
        // a few Newton steps then polish it to machine precision.
        let (mut lo, mut hi) = (0.0, tip);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.height(mid) < height {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut beta = 0.5 * (lo + hi);
        for _ in 0..3 {
            let alpha = self.base_half_tooth_angle - beta;
            let slope = self.base_radius * beta * alpha.cos();
            if slope <= 0.0 {
                break;
            }
            beta -= (self.height(beta) - height) / slope;
        }
        Some(beta)
    }
}

/// The contact point on one tooth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToothContact {
    /// Roll angle φ of the contact point, rad (β = φ at the contact).
    pub roll_angle: f64,
    /// α1 = φ − α2: angle between the line of action and the normal to the tooth centre line.
    pub load_angle: f64,
    /// Contact height above the base-circle root point along the tooth centre line, m.
    pub height: f64,
}

/// Contact positions on the pinion and on the gear tooth of one tooth pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPosition {
    /// Contact on the pinion tooth.
    pub pinion: ToothContact,
    /// Contact on the gear tooth.
    pub gear: ToothContact,
}

/// A validated involute spur gear pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearPair {
    params: GearPairParams,
    pinion: Gear,
    gear: Gear,
    centre_distance: f64,
    contact_ratio: f64,
    start_roll_angle: f64,
}

impl GearPair {
    /// Validates `params` and derives the pair. Errors name the offending parameter.
    pub fn new(params: GearPairParams) -> Result<Self, GeometryError> {
        validate(&params)?;
        let pinion = Gear::new(params.pinion_teeth, &params, params.pinion_bore_radius);
        let gear = Gear::new(params.gear_teeth, &params, params.gear_bore_radius);
        let centre_distance = pinion.pitch_radius + gear.pitch_radius;
        let line_of_action = centre_distance * params.pressure_angle.sin();
        let gear_tip_span = gear.base_radius * gear.tip_roll_angle();
        let pinion_tip_span = pinion.base_radius * pinion.tip_roll_angle();
        // Distances along the line of action from the pinion's tangent point N1.
        let s_start = line_of_action - gear_tip_span;
        let s_end = pinion_tip_span;
        if s_start <= 0.0 {
            return Err(GeometryError::Undercut {
                name: "pinion.teeth",
            });
        }
        if line_of_action - s_end <= 0.0 {
            return Err(GeometryError::Undercut { name: "gear.teeth" });
        }
        for (g, name) in [(&pinion, "pinion.teeth"), (&gear, "gear.teeth")] {
            let tip_beta = g.tip_roll_angle();
            if g.half_thickness(tip_beta) <= 0.0 {
                return Err(GeometryError::PointedTooth { name });
            }
        }
        let base_pitch = PI * params.module * params.pressure_angle.cos();
        let contact_ratio = (s_end - s_start) / base_pitch;
        if contact_ratio < 1.0 || contact_ratio.is_nan() {
            return Err(GeometryError::ContactRatioBelowOne { contact_ratio });
        }
        Ok(Self {
            params,
            pinion,
            gear,
            centre_distance,
            contact_ratio,
            start_roll_angle: s_start / pinion.base_radius,
        })
    }

    /// The parameters this pair was built from.
    pub fn params(&self) -> &GearPairParams {
        &self.params
    }
    /// The driving pinion.
    pub fn pinion(&self) -> &Gear {
        &self.pinion
    }
    /// The driven gear.
    pub fn gear(&self) -> &Gear {
        &self.gear
    }
    /// Centre distance (standard), m.
    pub fn centre_distance(&self) -> f64 {
        self.centre_distance
    }
    /// Transverse contact ratio ε.
    pub fn contact_ratio(&self) -> f64 {
        self.contact_ratio
    }
    /// Pinion angle of one mesh period, 2π/z1, rad.
    pub fn mesh_pitch_angle(&self) -> f64 {
        2.0 * PI / f64::from(self.params.pinion_teeth)
    }
    /// Pinion angle over which one tooth stays in contact, ε·2π/z1, rad (the end of contact
    /// of tooth 0 in θ1).
    pub fn engagement_angle(&self) -> f64 {
        self.contact_ratio * self.mesh_pitch_angle()
    }
    /// Double-contact duration per mesh period, θ_d = (ε − ⌊ε⌋)·2π/z1, rad (for 1 ≤ ε < 2, the
    /// span after each tooth entry during which two pairs are in contact).
    pub fn double_contact_angle(&self) -> f64 {
        self.contact_ratio.fract() * self.mesh_pitch_angle()
    }
    /// Pinion roll angle at the start of contact, rad.
    pub fn start_roll_angle(&self) -> f64 {
        self.start_roll_angle
    }
    /// θ1 (rad) at which tooth 0's contact passes the pitch point.
    pub fn pitch_point_angle(&self) -> f64 {
        self.params.pressure_angle.tan() - self.start_roll_angle
    }

    /// Contact position of the tooth pair whose pinion tooth entered contact at θ1 = 0, at
    /// pinion angle `theta1` (rad, not reduced; meaningful on [0, engagement_angle] and smoothly
    /// extended a little beyond).
    pub fn contact(&self, theta1: f64) -> ContactPosition {
        let pinion_roll = self.start_roll_angle + theta1;
        let ratio = f64::from(self.params.pinion_teeth) / f64::from(self.params.gear_teeth);
        let gear_roll = self.gear.tip_roll_angle() - ratio * theta1;
        ContactPosition {
            pinion: tooth_contact(&self.pinion, pinion_roll),
            gear: tooth_contact(&self.gear, gear_roll),
        }
    }

    /// θ1 (rad) at which the contact on pinion tooth 0 is `height` (m) above its base-circle
    /// root point, or `None` if no point of the pinion flank has that height.
    pub fn pinion_angle_at_contact_height(&self, height: f64) -> Option<f64> {
        self.pinion
            .roll_angle_at_height(height)
            .map(|beta| beta - self.start_roll_angle)
    }
}

fn tooth_contact(gear: &Gear, roll_angle: f64) -> ToothContact {
    ToothContact {
        roll_angle,
        load_angle: roll_angle - gear.base_half_tooth_angle,
        height: gear.height(roll_angle),
    }
}

/// inv α = tan α − α.
pub fn involute(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

fn validate(p: &GearPairParams) -> Result<(), GeometryError> {
    let reals = [
        ("module", p.module),
        ("pressure_angle", p.pressure_angle),
        ("addendum_coefficient", p.addendum_coefficient),
        ("clearance_coefficient", p.clearance_coefficient),
        ("face_width", p.face_width),
        ("youngs_modulus", p.youngs_modulus),
        ("poisson_ratio", p.poisson_ratio),
        ("pinion.bore_radius", p.pinion_bore_radius),
        ("gear.bore_radius", p.gear_bore_radius),
    ];
    for (name, value) in reals {
        if !value.is_finite() {
            return Err(GeometryError::NotFinite { name, value });
        }
    }
    let out = |name, value, requirement| GeometryError::OutOfRange {
        name,
        value,
        requirement,
    };
    for (name, teeth) in [
        ("pinion.teeth", p.pinion_teeth),
        ("gear.teeth", p.gear_teeth),
    ] {
        if !(5..=10_000).contains(&teeth) {
            return Err(out(name, f64::from(teeth), "must be in 5..=10000"));
        }
    }
    for (name, value) in [
        ("module", p.module),
        ("face_width", p.face_width),
        ("youngs_modulus", p.youngs_modulus),
        ("addendum_coefficient", p.addendum_coefficient),
    ] {
        if value <= 0.0 {
            return Err(out(name, value, "must be positive"));
        }
    }
    if !(p.pressure_angle > 0.0 && p.pressure_angle < 45f64.to_radians()) {
        return Err(out(
            "pressure_angle",
            p.pressure_angle,
            "must be in (0, 45°) (radians)",
        ));
    }
    if p.clearance_coefficient < 0.0 {
        return Err(out(
            "clearance_coefficient",
            p.clearance_coefficient,
            "must be non-negative",
        ));
    }
    if !(p.poisson_ratio > -1.0 && p.poisson_ratio < 0.5) {
        return Err(out(
            "poisson_ratio",
            p.poisson_ratio,
            "must be in (-1, 0.5)",
        ));
    }
    for (name, bore, teeth) in [
        ("pinion.bore_radius", p.pinion_bore_radius, p.pinion_teeth),
        ("gear.bore_radius", p.gear_bore_radius, p.gear_teeth),
    ] {
        let root = p.module * f64::from(teeth) / 2.0
            - (p.addendum_coefficient + p.clearance_coefficient) * p.module;
        if !(bore > 0.0 && bore < root) {
            return Err(out(
                name,
                bore,
                "must be positive and below the root circle radius",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_pair() -> GearPair {
        GearPair::new(GearPairParams::default()).unwrap()
    }

    #[test]
    fn default_pair_matches_the_notes_closed_form_values() {
        let g = default_pair();
        assert!((g.contact_ratio() - 1.636757).abs() < 1e-6);
        assert!((g.double_contact_angle().to_degrees() - 12.73514).abs() < 1e-4);
        assert!((g.pitch_point_angle().to_degrees() - 17.43749).abs() < 1e-4);
        assert!((g.start_roll_angle().to_degrees() - 3.41647).abs() < 1e-4);
        assert!((g.pinion().base_radius() - 29.6003e-3).abs() < 1e-7);
        assert!((g.gear().base_radius() - 77.2897e-3).abs() < 1e-7);
    }

    #[test]
    fn contact_starts_at_gear_tip_and_ends_at_pinion_tip() {
        let g = default_pair();
        let start = g.contact(0.0);
        assert!((start.gear.roll_angle - g.gear().tip_roll_angle()).abs() < 1e-15);
        let end = g.contact(g.engagement_angle());
        assert!((end.pinion.roll_angle - g.pinion().tip_roll_angle()).abs() < 1e-12);
        // α1 of the pinion is negative at the start of contact for 18 teeth (notes §2.1).
        assert!((start.pinion.load_angle - (-0.04254)).abs() < 1e-4);
    }

    #[test]
    fn flank_points_lie_on_the_involute_radius() {
        let g = default_pair();
        for gear in [g.pinion(), g.gear()] {
            for beta in [0.0, 0.1, 0.3, gear.tip_roll_angle()] {
                let x = gear.centre_line_position(beta);
                let h = gear.half_thickness(beta);
                let r = gear.base_radius() * (1.0 + beta * beta).sqrt();
                assert!(((x * x + h * h).sqrt() - r).abs() < 1e-14);
            }
            let tip = gear.tip_roll_angle();
            let h = gear.height(tip * 0.6);
            let beta = gear.roll_angle_at_height(h).unwrap();
            assert!((beta - tip * 0.6).abs() < 1e-13);
        }
    }

    #[test]
    fn invalid_parameters_are_named() {
        let base = GearPairParams::default();
        let cases: [(GearPairParams, &str); 6] = [
            (
                GearPairParams {
                    module: -1.0,
                    ..base
                },
                "module",
            ),
            (
                GearPairParams {
                    module: f64::NAN,
                    ..base
                },
                "module",
            ),
            (
                GearPairParams {
                    poisson_ratio: 0.6,
                    ..base
                },
                "poisson_ratio",
            ),
            (
                GearPairParams {
                    pinion_teeth: 2,
                    ..base
                },
                "pinion.teeth",
            ),
            (
                GearPairParams {
                    pinion_teeth: 12,
                    ..base
                },
                "pinion.teeth",
            ),
            (
                GearPairParams {
                    gear_bore_radius: 0.5,
                    ..base
                },
                "gear.bore_radius",
            ),
        ];
        for (params, name) in cases {
            let err = GearPair::new(params).unwrap_err();
            assert!(err.to_string().contains(name), "{err} should name {name}");
        }
    }

    #[test]
    fn short_addendum_gives_contact_ratio_error() {
        let p = GearPairParams {
            addendum_coefficient: 0.4,
            ..GearPairParams::default()
        };
        assert!(matches!(
            GearPair::new(p),
            Err(GeometryError::ContactRatioBelowOne { .. })
        ));
    }
}
