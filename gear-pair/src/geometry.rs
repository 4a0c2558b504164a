//! Involute spur gear pair: derived radii, contact ratio, and the mapping from the pinion
//! angle θ1 to the contact position on the pinion and the gear tooth.
//!
//! Conventions (docs/geometry.md; Chen & Shao / Liang): every tooth is described in its
//! own frame with the origin at the gear centre and x along the tooth centre line. A point of
//! the involute flank is labelled by its roll angle β = α2 − α, where α2 is the half tooth
//! angle on the base circle and α the angle of the potential-energy integrals; β = 0 is the
//! base-circle root point and β = φ (the roll angle of the contact) is the contact point, so the
//! current contact sits at α = −α1 with α1 = φ − α2. Heights ("contact height", pit centre
//! heights) are measured along the tooth centre line from the base-circle root point.
//!
//! θ1 = 0 when pinion tooth 0 enters contact, i.e. when the gear tip circle crosses the line of
//! action. The general form is used throughout (ISO 21771 terms): profile shift coefficients
//! x1, x2 (the generating rack's datum line x·m outside the reference circle), tip alteration
//! coefficients k1, k2 (tip radius r + (ha* + x + k)·m), dedendum coefficients h_fP1*, h_fP2*
//! of the basic rack profile each gear was cut with (root radius r − (h_fP* − x)·m, ha* + c*
//! unless given), and the operating centre distance a_w
//! with its working pressure angle α_w, from inv α_w = inv α0 + 2 (x1 + x2) tan α0 / (z1 + z2)
//! for zero backlash or from a given a_w (cos α_w = a cos α0 / a_w). Without shift and at the
//! standard centre distance every quantity is evaluated exactly as the standard formulas do
//! (α_w is α0 itself, not a round trip through the involute), so the standard pair is
//! reproduced bit for bit.

use std::f64::consts::PI;
use thiserror::Error;

/// Inputs of an involute spur gear pair, SI units: the generating rack (α0, ha*, c*), the
/// profile shift, tip alteration and dedendum of each gear, and the operating centre distance.
///
/// [`Default`] is this project's *reconstruction* of the target paper's Table 1, which has not
/// been recovered (docs/parameters.md): z1 = 18, z2 = 47, m = 3.5 mm, α0 = 20°, ha* = 1,
/// c* = 0.25, L = 20 mm, E = 206 GPa, ν = 0.3, bore radii 15 mm / 25 mm, no profile shift, no
/// tip alteration, both roots at the rack's ha* + c*, zero-backlash (here: standard) centre
/// distance. m = 3.5 mm is inferred (it
/// puts the first pit layer, u = 1.9 mm, on the pitch line); L, E, ν and the bores are
/// placeholders. [`GearPairParams::paper_fitted`] is the calibration to the target paper's
/// angles (docs/geometry.md, "The paper-fitted set").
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
    /// Addendum coefficient ha* of the generating rack (tip radius r + (ha* + x + k)·m).
    pub addendum_coefficient: f64,
    /// Clearance coefficient c* of the generating rack: the cutter tip radius
    /// ρ* = c*/(1 − sin α0), and the root radius r − (ha* + c* − x)·m of a gear whose dedendum
    /// coefficient is not given.
    pub clearance_coefficient: f64,
    /// Profile shift coefficient x1 of the pinion (ISO 21771; positive away from the centre).
    pub pinion_profile_shift: f64,
    /// Profile shift coefficient x2 of the gear.
    pub gear_profile_shift: f64,
    /// Tip alteration coefficient k1 of the pinion (ISO 21771: d_a = d + 2(ha* + x + k)·m;
    /// negative shortens the tip).
    pub pinion_tip_alteration: f64,
    /// Tip alteration coefficient k2 of the gear.
    pub gear_tip_alteration: f64,
    /// Dedendum coefficient h_fP1* of the basic rack profile that cut the pinion (ISO 53 /
    /// ISO 21771: the rack's dedendum over m, i.e. the cutter's addendum): root radius
    /// r − (h_fP1* − x1)·m; `None` for the shared rack's ha* + c*. The cutter keeps the shared
    /// tip radius ρ* = c*/(1 − sin α0), so its straight flank ends (h_fP1* − c*)·m inside the
    /// datum line (docs/geometry.md).
    pub pinion_dedendum_coefficient: Option<f64>,
    /// Dedendum coefficient h_fP2* of the gear's basic rack profile; `None` for ha* + c*.
    pub gear_dedendum_coefficient: Option<f64>,
    /// Operating centre distance a_w, m; `None` for the zero-backlash distance of the shifts
    /// (the standard distance m (z1 + z2)/2 when x1 + x2 = 0).
    pub centre_distance: Option<f64>,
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
            pinion_profile_shift: 0.0,
            gear_profile_shift: 0.0,
            pinion_tip_alteration: 0.0,
            gear_tip_alteration: 0.0,
            pinion_dedendum_coefficient: None,
            gear_dedendum_coefficient: None,
            centre_distance: None,
            face_width: 20e-3,
            youngs_modulus: 206e9,
            poisson_ratio: 0.3,
            pinion_bore_radius: 15e-3,
            gear_bore_radius: 25e-3,
        }
    }
}

impl GearPairParams {
    /// The defaults with the tips shortened to reproduce the target paper's four angles (a
    /// stated calibration, not a default): tip alteration k1 = −0.0924 (pinion, ha* + k1 =
    /// 0.9076) and k2 = −0.0241 (gear, 0.9759), the least-squares fit of
    /// [`fit_to_paper_angles`] over the pit-window angles 15.64° / 17.99° / 20.05° (contact
    /// heights 1.7 / 2.1 / 2.5 mm) and the end of contact at 31.17°, module kept at 3.5 mm.
    /// docs/geometry.md ("The paper-fitted set") has the method and the residuals.
    pub fn paper_fitted() -> Self {
        Self {
            pinion_tip_alteration: PAPER_FITTED_TIP_ALTERATION[0],
            gear_tip_alteration: PAPER_FITTED_TIP_ALTERATION[1],
            ..Self::default()
        }
    }
}

/// One gear's inputs among [`GearPairParams`], with the FMU names of its parameters.
#[derive(Clone, Copy, Debug)]
struct GearInputs {
    teeth: u32,
    bore_radius: f64,
    shift: f64,
    tip: f64,
    dedendum: Option<f64>,
    names: GearNames,
}

/// FMU variable names of one gear's parameters.
#[derive(Clone, Copy, Debug)]
struct GearNames {
    teeth: &'static str,
    bore: &'static str,
    shift: &'static str,
    tip: &'static str,
    dedendum: &'static str,
}

const PINION_NAMES: GearNames = GearNames {
    teeth: "pinion.teeth",
    bore: "pinion.bore_radius",
    shift: "pinion.profile_shift",
    tip: "pinion.tip_alteration",
    dedendum: "pinion.dedendum_coefficient",
};

const GEAR_NAMES: GearNames = GearNames {
    teeth: "gear.teeth",
    bore: "gear.bore_radius",
    shift: "gear.profile_shift",
    tip: "gear.tip_alteration",
    dedendum: "gear.dedendum_coefficient",
};

impl GearPairParams {
    fn pinion_inputs(&self) -> GearInputs {
        GearInputs {
            teeth: self.pinion_teeth,
            bore_radius: self.pinion_bore_radius,
            shift: self.pinion_profile_shift,
            tip: self.pinion_tip_alteration,
            dedendum: self.pinion_dedendum_coefficient,
            names: PINION_NAMES,
        }
    }

    fn gear_inputs(&self) -> GearInputs {
        GearInputs {
            teeth: self.gear_teeth,
            bore_radius: self.gear_bore_radius,
            shift: self.gear_profile_shift,
            tip: self.gear_tip_alteration,
            dedendum: self.gear_dedendum_coefficient,
            names: GEAR_NAMES,
        }
    }

    /// The dedendum coefficient h_fP* in force for a gear given `dedendum`: ha* + c* unless set.
    fn dedendum_in_force(&self, dedendum: Option<f64>) -> f64 {
        dedendum.unwrap_or(self.addendum_coefficient + self.clearance_coefficient)
    }

    /// Root radius r − (h_fP* − x)·m of a gear of `teeth` with profile shift `shift`, m.
    fn root_radius(&self, teeth: u32, shift: f64, dedendum: Option<f64>) -> f64 {
        let depth = match dedendum {
            // Summed as ha* + c* − x, so that the default radii stay what they were bit for bit.
            None => self.addendum_coefficient + self.clearance_coefficient - shift,
            Some(h) => h - shift,
        };
        self.module * f64::from(teeth) / 2.0 - depth * self.module
    }

    /// Depth coefficient, from the datum line, where the cutter's straight flank ends: ha* for
    /// the shared rack (its tip rounding ρ* = c*/(1 − sin α0) spans exactly the clearance c*),
    /// h_fP* − c* for a given dedendum with that same tip rounding.
    fn straight_flank_depth(&self, dedendum: Option<f64>) -> f64 {
        match dedendum {
            None => self.addendum_coefficient,
            Some(h) => h - self.clearance_coefficient,
        }
    }
}

/// Tip alteration coefficients [k1, k2] of [`GearPairParams::paper_fitted`], rounded to 4
/// decimals from the fit (a test holds them to it).
pub const PAPER_FITTED_TIP_ALTERATION: [f64; 2] = [-0.0924, -0.0241];

/// The target paper's angles that the fit reproduces: (contact height on the pitted pinion
/// tooth along its centre line, m, pinion angle θ1 from the start of contact, degrees) for the
/// pit window, and the end of contact (degrees).
pub const PAPER_PIT_WINDOW: [(f64, f64); 3] = [(1.7e-3, 15.64), (2.1e-3, 17.99), (2.5e-3, 20.05)];
/// The target paper's end of contact of one tooth, θ1 in degrees.
pub const PAPER_END_OF_CONTACT_DEG: f64 = 31.17;

/// Result of [`fit_to_paper_angles`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperFit {
    /// The fitted parameters (the base set with k1, k2 and, if freed, the module replaced).
    pub params: GearPairParams,
    /// Model minus paper, degrees: the three pit-window angles, then the end of contact.
    pub residuals_deg: [f64; 4],
}

impl PaperFit {
    /// Root mean square of the four residuals, degrees.
    pub fn rms_deg(&self) -> f64 {
        (self.residuals_deg.iter().map(|r| r * r).sum::<f64>() / 4.0).sqrt()
    }
    /// Largest absolute residual, degrees.
    pub fn max_abs_deg(&self) -> f64 {
        self.residuals_deg.iter().fold(0.0, |a, r| a.max(r.abs()))
    }
}

/// The four angles of `params` minus the paper's, degrees.
pub fn paper_angle_residuals(params: &GearPairParams) -> Result<[f64; 4], GeometryError> {
    let pair = GearPair::new(*params)?;
    let mut r = [0.0; 4];
    for (slot, (height, deg)) in r.iter_mut().zip(PAPER_PIT_WINDOW) {
        let theta =
            pair.pinion_angle_at_contact_height(height)
                .ok_or(GeometryError::OutOfRange {
                    name: "pinion.tip_alteration",
                    value: params.pinion_tip_alteration,
                    requirement: "the pinion flank must reach the paper's pit heights",
                })?;
        *slot = theta.to_degrees() - deg;
    }
    r[3] = pair.engagement_angle().to_degrees() - PAPER_END_OF_CONTACT_DEG;
    Ok(r)
}

/// Least-squares fit of the tip alterations k1, k2 (and the module, if `free_module`) of
/// `base` to the target paper's four angles (Gauss–Newton with Levenberg damping on central
/// differences, from `base`). The pit heights stay at the paper's millimetres, measured as the
/// project measures them (along the tooth centre line from the base-circle root point).
pub fn fit_to_paper_angles(
    base: &GearPairParams,
    free_module: bool,
) -> Result<PaperFit, GeometryError> {
    let n = if free_module { 3 } else { 2 };
    // Unknowns scaled to order one: k1, k2, module in mm.
    let apply = |v: &[f64; 3]| GearPairParams {
        pinion_tip_alteration: v[0],
        gear_tip_alteration: v[1],
        module: if free_module {
            v[2] * 1e-3
        } else {
            base.module
        },
        ..*base
    };
    let cost = |r: &[f64; 4]| r.iter().map(|x| x * x).sum::<f64>();
    let mut v = [
        base.pinion_tip_alteration,
        base.gear_tip_alteration,
        base.module * 1e3,
    ];
    let mut r = paper_angle_residuals(&apply(&v))?;
    let mut lambda = 1e-3;
    for _ in 0..100 {
        let h = 1e-6;
        let mut jac = [[0.0; 3]; 4];
        for j in 0..n {
            let (mut up, mut down) = (v, v);
            up[j] += h;
            down[j] -= h;
            let (ru, rd) = (
                paper_angle_residuals(&apply(&up))?,
                paper_angle_residuals(&apply(&down))?,
            );
            for i in 0..4 {
                jac[i][j] = (ru[i] - rd[i]) / (2.0 * h);
            }
        }
        // Normal equations (JᵀJ + λ diag) δ = −Jᵀr, solved by Gaussian elimination.
        let mut a = [[0.0; 4]; 3];
        for p in 0..n {
            for q in 0..n {
                a[p][q] = (0..4).map(|i| jac[i][p] * jac[i][q]).sum();
            }
            a[p][p] *= 1.0 + lambda;
            a[p][3] = -(0..4).map(|i| jac[i][p] * r[i]).sum::<f64>();
        }
        let Some(step) = solve(&mut a, n) else { break };
        let mut trial = v;
        for j in 0..n {
            trial[j] += step[j];
        }
        match paper_angle_residuals(&apply(&trial)) {
            Ok(rt) if cost(&rt) < cost(&r) => {
                let converged = step.iter().take(n).all(|s| s.abs() < 1e-12);
                (v, r) = (trial, rt);
                lambda = (lambda * 0.3).max(1e-12);
                if converged {
                    break;
                }
            }
            _ => {
                lambda *= 10.0;
                if lambda > 1e8 {
                    break;
                }
            }
        }
    }
    Ok(PaperFit {
        params: apply(&v),
        residuals_deg: r,
    })
}

/// Solves the n×n system in the first n columns of `a` (right-hand side in column 3) by
/// Gaussian elimination with partial pivoting; `None` if it is singular.
fn solve(a: &mut [[f64; 4]; 3], n: usize) -> Option<[f64; 3]> {
    for c in 0..n {
        let pivot = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[pivot][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, pivot);
        let top = a[c];
        for row in a.iter_mut().take(n).skip(c + 1) {
            let f = row[c] / top[c];
            for (x, t) in row.iter_mut().zip(top).skip(c) {
                *x -= f * t;
            }
        }
    }
    let mut x = [0.0; 3];
    for c in (0..n).rev() {
        let tail: f64 = (c + 1..n).map(|k| a[c][k] * x[k]).sum();
        x[c] = (a[c][3] - tail) / a[c][c];
    }
    Some(x)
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
         (raise addendum_coefficient, pinion.tip_alteration/gear.tip_alteration or the tooth \
         numbers, or lower centre_distance)"
    )]
    ContactRatioBelowOne {
        /// The computed contact ratio.
        contact_ratio: f64,
    },
    /// The gear is undercut when generated by the rack: z < 2 (h_F − x)/sin² α0, h_F the depth
    /// of the cutter's straight flank (ha*, or h_fP* − c* for a given dedendum).
    #[error(
        "{name} = {teeth}: the tooth is undercut by the generating rack (z < 2 (h_F - x)/sin² \
         alpha0, h_F = addendum_coefficient, or {dedendum_name} - clearance_coefficient when \
         {dedendum_name} is set: at least {minimum} teeth for these, {shift_name} and \
         pressure_angle, or {shift_name} >= {minimum_shift:.4})"
    )]
    Undercut {
        /// FMU variable name of the tooth number of the undercut gear.
        name: &'static str,
        /// The tooth number given.
        teeth: u32,
        /// The smallest tooth number free of undercut with these inputs.
        minimum: u32,
        /// FMU variable name of that gear's profile shift.
        shift_name: &'static str,
        /// FMU variable name of that gear's dedendum coefficient.
        dedendum_name: &'static str,
        /// The smallest profile shift free of undercut for this tooth number.
        minimum_shift: f64,
    },
    /// The mating tip reaches below the start of this gear's involute (its form circle, where
    /// the generating rack's straight flank ends): the tip would dig into the fillet.
    #[error(
        "{name}: the mating gear's tip reaches below the form circle of this gear's involute \
         (interference: contact would start {depth:.4e} m of roll too low); shorten the mating \
         tip ({mating_tip}), raise {shift_name} or {dedendum_name} (a deeper cutter generates \
         the involute further down), or use more teeth"
    )]
    Interference {
        /// FMU variable name of the tooth number of the gear interfered with.
        name: &'static str,
        /// FMU variable name of that gear's profile shift.
        shift_name: &'static str,
        /// FMU variable name of that gear's dedendum coefficient.
        dedendum_name: &'static str,
        /// FMU variable name of the mating gear's tip alteration.
        mating_tip: &'static str,
        /// How far (m, along the line of action) the contact would start below the form circle.
        depth: f64,
    },
    /// The tooth is (nearly) pointed: its tip thickness is below [`MIN_TIP_THICKNESS`]·m.
    #[error(
        "{name}: tip thickness {tip_thickness:.4e} m is below {MIN_TIP_THICKNESS}·module (pointed \
         tooth); lower addendum_coefficient, {name} or the profile shift"
    )]
    PointedTooth {
        /// FMU variable name of the pointed gear's tip alteration.
        name: &'static str,
        /// The tip thickness (arc on the tip circle), m.
        tip_thickness: f64,
    },
    /// The tip of one gear reaches the root circle of the other at the operating centre distance.
    #[error(
        "{name}, {root_name}: the tip circle reaches the mating root circle at the operating \
         centre distance (tip clearance {clearance:.4e} m); shorten the tip ({name}), deepen the \
         mating root (raise {root_name}) or raise centre_distance"
    )]
    TipRootClash {
        /// FMU variable name of the tip alteration of the gear whose tip clashes.
        name: &'static str,
        /// FMU variable name of the dedendum coefficient of the mating gear, whose root it
        /// touches.
        root_name: &'static str,
        /// a_w − r_a − r_f of the mating gear, m (negative).
        clearance: f64,
    },
    /// A given centre distance is below the zero-backlash distance of the profile shifts: the
    /// teeth would have to interpenetrate.
    #[error(
        "centre_distance = {value} m is below the zero-backlash centre distance {zero_backlash} m \
         of these profile shifts (the teeth would jam); use 0 for the zero-backlash distance"
    )]
    CentreDistanceTooSmall {
        /// The value given, m.
        value: f64,
        /// The zero-backlash centre distance, m.
        zero_backlash: f64,
    },
}

/// Smallest tip thickness (arc on the tip circle) accepted, as a multiple of the module: below
/// about 0.2·m a tip is too thin to carry load (a common design limit for through-hardened
/// gears; case-hardened gears want 0.4·m, which the user may check against
/// [`Gear::tip_thickness`]).
pub const MIN_TIP_THICKNESS: f64 = 0.2;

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
    profile_shift: f64,
    dedendum_coefficient: f64,
    straight_flank_depth: f64,
    form_roll_distance: f64,
}

impl Gear {
    fn new(p: &GearPairParams, g: &GearInputs) -> Self {
        let (teeth, shift, tip) = (g.teeth, g.shift, g.tip);
        let z = f64::from(teeth);
        let pitch_radius = p.module * z / 2.0;
        let (sin0, cos0) = (p.pressure_angle.sin(), p.pressure_angle.cos());
        Self {
            teeth,
            pitch_radius,
            base_radius: pitch_radius * cos0,
            // With x = k = 0 the sums are ha* and ha* + c* exactly: the standard radii.
            tip_radius: pitch_radius + (p.addendum_coefficient + shift + tip) * p.module,
            root_radius: p.root_radius(teeth, shift, g.dedendum),
            bore_radius: g.bore_radius,
            // Tooth thickness on the reference circle s = m (π/2 + 2 x tan α0), so
            // α2 = s/(2r) + inv α0.
            base_half_tooth_angle: PI / (2.0 * z)
                + 2.0 * shift * p.pressure_angle.tan() / z
                + involute(p.pressure_angle),
            profile_shift: shift,
            dedendum_coefficient: p.dedendum_in_force(g.dedendum),
            straight_flank_depth: p.straight_flank_depth(g.dedendum),
            // The cutter's straight flank ends (ρ* = c*/(1 − sin α0)) (h_F − x)·m inside the
            // reference circle; it generates the involute down to this roll distance.
            form_roll_distance: pitch_radius * sin0
                - (p.straight_flank_depth(g.dedendum) - shift) * p.module / sin0,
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
    /// Root (dedendum) circle radius r − (h_fP* − x)·m, m.
    pub fn root_radius(&self) -> f64 {
        self.root_radius
    }
    /// Dedendum coefficient h_fP* of the basic rack profile this gear was cut with (ha* + c*
    /// unless given).
    pub fn dedendum_coefficient(&self) -> f64 {
        self.dedendum_coefficient
    }
    /// Depth coefficient h_F, from the cutter's datum line, where its straight flank ends and
    /// its tip rounding begins: ha* for the shared rack, h_fP* − c* for a given dedendum.
    pub fn straight_flank_depth(&self) -> f64 {
        self.straight_flank_depth
    }
    /// Hub bore radius, m.
    pub fn bore_radius(&self) -> f64 {
        self.bore_radius
    }
    /// Half tooth angle on the base circle, α2 = π/(2z) + 2 x tan α0 / z + inv α0, rad.
    pub fn base_half_tooth_angle(&self) -> f64 {
        self.base_half_tooth_angle
    }
    /// Profile shift coefficient x.
    pub fn profile_shift(&self) -> f64 {
        self.profile_shift
    }
    /// Distance along the line of action from the base-circle tangent point to the lowest
    /// point of the generated involute (the form circle), m: r sin α0 − (h_F − x) m / sin α0,
    /// with h_F = ha* for the shared rack and h_fP* − c* for a given dedendum.
    pub fn form_roll_distance(&self) -> f64 {
        self.form_roll_distance
    }
    /// Tooth thickness on the tip circle (arc), s_a = 2 r_a (α2 − inv α_a), m.
    pub fn tip_thickness(&self) -> f64 {
        let roll = self.tip_roll_angle();
        2.0 * self.tip_radius * (self.base_half_tooth_angle - (roll - roll.atan()))
    }
    /// The contact on this tooth at the flank point of roll angle `roll_angle` (rad).
    pub fn contact_at_roll(&self, roll_angle: f64) -> ToothContact {
        tooth_contact(self, roll_angle)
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
    working_pressure_angle: f64,
    zero_backlash_centre_distance: f64,
    contact_ratio: f64,
    start_roll_angle: f64,
}

impl GearPair {
    /// Validates `params` and derives the pair. Errors name the offending parameter.
    pub fn new(params: GearPairParams) -> Result<Self, GeometryError> {
        validate(&params)?;
        let p = &params;
        let (pinion_inputs, gear_inputs) = (p.pinion_inputs(), p.gear_inputs());
        let pinion = Gear::new(p, &pinion_inputs);
        let gear = Gear::new(p, &gear_inputs);
        let alpha0 = p.pressure_angle;
        let reference_distance = pinion.pitch_radius + gear.pitch_radius;
        let shift_sum = p.pinion_profile_shift + p.gear_profile_shift;
        let (zero_backlash_angle, zero_backlash_distance) = if shift_sum == 0.0 {
            (alpha0, reference_distance)
        } else {
            let teeth = f64::from(p.pinion_teeth) + f64::from(p.gear_teeth);
            let inv_w = involute(alpha0) + 2.0 * shift_sum * alpha0.tan() / teeth;
            let angle = inverse_involute(inv_w).ok_or(GeometryError::OutOfRange {
                name: "pinion.profile_shift",
                value: p.pinion_profile_shift,
                requirement: "x1 + x2 must leave a working pressure angle in (0, 90°)",
            })?;
            (angle, reference_distance * alpha0.cos() / angle.cos())
        };
        let (centre_distance, working_pressure_angle) = match p.centre_distance {
            None => (zero_backlash_distance, zero_backlash_angle),
            Some(a) if a == zero_backlash_distance => (a, zero_backlash_angle),
            Some(a) if a < zero_backlash_distance => {
                return Err(GeometryError::CentreDistanceTooSmall {
                    value: a,
                    zero_backlash: zero_backlash_distance,
                });
            }
            Some(a) => (a, (reference_distance * alpha0.cos() / a).acos()),
        };
        let line_of_action = centre_distance * working_pressure_angle.sin();
        let gear_tip_span = gear.base_radius * gear.tip_roll_angle();
        let pinion_tip_span = pinion.base_radius * pinion.tip_roll_angle();
        // Distances along the line of action from the pinion's tangent point N1.
        let s_start = line_of_action - gear_tip_span;
        let s_end = pinion_tip_span;
        let sin2 = alpha0.sin().powi(2);
        for (g, inputs, mating, start) in [
            (&pinion, &pinion_inputs, &gear_inputs, s_start),
            (&gear, &gear_inputs, &pinion_inputs, line_of_action - s_end),
        ] {
            let names = &inputs.names;
            // Rack generation undercuts below z = 2 (h_F − x)/sin² α0, h_F the depth where the
            // cutter's straight flank ends.
            let flank_depth = p.straight_flank_depth(inputs.dedendum);
            let rack_minimum = 2.0 * (flank_depth - g.profile_shift) / sin2;
            if f64::from(g.teeth) < rack_minimum {
                return Err(GeometryError::Undercut {
                    name: names.teeth,
                    teeth: g.teeth,
                    minimum: rack_minimum.ceil() as u32,
                    shift_name: names.shift,
                    dedendum_name: names.dedendum,
                    minimum_shift: flank_depth - f64::from(g.teeth) * sin2 / 2.0,
                });
            }
            if start < g.form_roll_distance || start.is_nan() {
                return Err(GeometryError::Interference {
                    name: names.teeth,
                    shift_name: names.shift,
                    dedendum_name: names.dedendum,
                    mating_tip: mating.names.tip,
                    depth: g.form_roll_distance - start,
                });
            }
        }
        for (g, inputs) in [(&pinion, &pinion_inputs), (&gear, &gear_inputs)] {
            let tip_thickness = g.tip_thickness();
            // NaN (a degenerate tip) is refused too.
            if tip_thickness.is_nan() || tip_thickness < MIN_TIP_THICKNESS * p.module {
                return Err(GeometryError::PointedTooth {
                    name: inputs.names.tip,
                    tip_thickness,
                });
            }
        }
        for (tip, root, tip_inputs, root_inputs) in [
            (&pinion, &gear, &pinion_inputs, &gear_inputs),
            (&gear, &pinion, &gear_inputs, &pinion_inputs),
        ] {
            let clearance = centre_distance - tip.tip_radius - root.root_radius;
            if clearance < 0.0 {
                return Err(GeometryError::TipRootClash {
                    name: tip_inputs.names.tip,
                    root_name: root_inputs.names.dedendum,
                    clearance,
                });
            }
        }
        let base_pitch = PI * p.module * alpha0.cos();
        let contact_ratio = (s_end - s_start) / base_pitch;
        if contact_ratio < 1.0 || contact_ratio.is_nan() {
            return Err(GeometryError::ContactRatioBelowOne { contact_ratio });
        }
        Ok(Self {
            params,
            pinion,
            gear,
            centre_distance,
            working_pressure_angle,
            zero_backlash_centre_distance: zero_backlash_distance,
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
    /// Operating centre distance a_w, m.
    pub fn centre_distance(&self) -> f64 {
        self.centre_distance
    }
    /// Reference (standard) centre distance a = m (z1 + z2)/2, m.
    pub fn reference_centre_distance(&self) -> f64 {
        self.pinion.pitch_radius + self.gear.pitch_radius
    }
    /// Centre distance at which these profile shifts mesh without backlash, m.
    pub fn zero_backlash_centre_distance(&self) -> f64 {
        self.zero_backlash_centre_distance
    }
    /// Working (operating) pressure angle α_w, rad: cos α_w = a cos α0 / a_w.
    pub fn working_pressure_angle(&self) -> f64 {
        self.working_pressure_angle
    }
    /// Circumferential backlash on the operating pitch circle of the pinion, m: zero at the
    /// zero-backlash centre distance, 2 r_w1 (z1 + z2)/z1 (inv α_w − inv α_w0) beyond it (the
    /// circular pitch on r_w1 less both operating tooth thicknesses).
    pub fn backlash(&self) -> f64 {
        if self.centre_distance == self.zero_backlash_centre_distance {
            return 0.0;
        }
        let p = &self.params;
        let teeth = f64::from(p.pinion_teeth) + f64::from(p.gear_teeth);
        let shift_sum = p.pinion_profile_shift + p.gear_profile_shift;
        let inv_w0 = involute(p.pressure_angle) + 2.0 * shift_sum * p.pressure_angle.tan() / teeth;
        let rw1 = self.pinion.base_radius / self.working_pressure_angle.cos();
        2.0 * rw1 * teeth / f64::from(p.pinion_teeth)
            * (involute(self.working_pressure_angle) - inv_w0)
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
    /// θ1 (rad) at which tooth 0's contact passes the (operating) pitch point.
    pub fn pitch_point_angle(&self) -> f64 {
        self.working_pressure_angle.tan() - self.start_roll_angle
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

/// The angle α ∈ (0, π/2) with inv α = `value`, or `None` for a value that is not positive
/// and finite.
pub fn inverse_involute(value: f64) -> Option<f64> {
    if !(value > 0.0 && value.is_finite()) {
        return None;
    }
    // inv is increasing on (0, π/2) with inv α ≈ α³/3 near 0: bisection on the bracket, then
    // Newton (d inv/dα = tan² α) to machine precision.
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if involute(mid) < value {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut alpha = 0.5 * (lo + hi);
    for _ in 0..3 {
        let slope = alpha.tan().powi(2);
        if slope <= 0.0 {
            break;
        }
        alpha -= (involute(alpha) - value) / slope;
    }
    Some(alpha)
}

fn validate(p: &GearPairParams) -> Result<(), GeometryError> {
    let reals = [
        ("module", p.module),
        ("pressure_angle", p.pressure_angle),
        ("addendum_coefficient", p.addendum_coefficient),
        ("clearance_coefficient", p.clearance_coefficient),
        ("pinion.profile_shift", p.pinion_profile_shift),
        ("gear.profile_shift", p.gear_profile_shift),
        ("pinion.tip_alteration", p.pinion_tip_alteration),
        ("gear.tip_alteration", p.gear_tip_alteration),
        (
            "pinion.dedendum_coefficient",
            p.pinion_dedendum_coefficient.unwrap_or(0.0),
        ),
        (
            "gear.dedendum_coefficient",
            p.gear_dedendum_coefficient.unwrap_or(0.0),
        ),
        ("centre_distance", p.centre_distance.unwrap_or(0.0)),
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
    // (0, 0.5): gear steels and every engineering alloy have a positive ratio, and the
    // project's parameter bounds treat 0 as outside the physical range.
    if !(p.poisson_ratio > 0.0 && p.poisson_ratio < 0.5) {
        return Err(out("poisson_ratio", p.poisson_ratio, "must be in (0, 0.5)"));
    }
    if let Some(a) = p.centre_distance
        && a <= 0.0
    {
        return Err(out(
            "centre_distance",
            a,
            "must be positive (or unset for the zero-backlash distance)",
        ));
    }
    for g in [p.pinion_inputs(), p.gear_inputs()] {
        // The cutter's tip rounding ρ* = c*/(1 − sin α0) takes c*·m of its addendum.
        if let Some(h) = g.dedendum
            && h <= p.clearance_coefficient
        {
            return Err(out(
                g.names.dedendum,
                h,
                "must exceed clearance_coefficient: the cutter's tip rounding \
                 c*/(1 - sin alpha0) spans c*·m of its addendum (0 = addendum_coefficient + \
                 clearance_coefficient)",
            ));
        }
        let root = p.root_radius(g.teeth, g.shift, g.dedendum);
        if root <= 0.0 {
            return Err(out(
                g.names.dedendum,
                p.dedendum_in_force(g.dedendum),
                "the root circle radius r - (h_fP* - x)·m must be positive",
            ));
        }
        if !(g.bore_radius > 0.0 && g.bore_radius < root) {
            return Err(out(
                g.names.bore,
                g.bore_radius,
                "must be positive and below the root circle radius",
            ));
        }
    }
    // A tip at or below the base circle has no involute flank (and the root must lie below
    // the tip): the addendum ha* + x + k must stay above the base circle's depth.
    for g in [p.pinion_inputs(), p.gear_inputs()] {
        let pitch = p.module * f64::from(g.teeth) / 2.0;
        let tip_radius = pitch + (p.addendum_coefficient + g.shift + g.tip) * p.module;
        if tip_radius <= pitch * p.pressure_angle.cos() {
            return Err(out(
                g.names.tip,
                g.tip,
                "the tip circle must lie above the base circle",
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
    fn pit_boundary_angles_match_the_centre_line_reconstruction() {
        // docs/parameters.md, "Inferred": heights 1.7 / 2.1 / 2.5 mm along the centre line at
        // 16.11° / 18.33° / 20.37° (the target paper reads 15.64° / 17.99° / 20.05°).
        let g = default_pair();
        for (height, deg) in [(1.7e-3, 16.11), (2.1e-3, 18.33), (2.5e-3, 20.37)] {
            let theta = g
                .pinion_angle_at_contact_height(height)
                .unwrap()
                .to_degrees();
            assert!((theta - deg).abs() < 0.005, "{height}: {theta}");
        }
        assert!((g.engagement_angle().to_degrees() - 32.73514).abs() < 1e-4);
        assert!(g.pinion_angle_at_contact_height(6e-3).is_none());
    }

    #[test]
    fn contact_starts_at_gear_tip_and_ends_at_pinion_tip() {
        let g = default_pair();
        let start = g.contact(0.0);
        assert!((start.gear.roll_angle - g.gear().tip_roll_angle()).abs() < 1e-15);
        let end = g.contact(g.engagement_angle());
        assert!((end.pinion.roll_angle - g.pinion().tip_roll_angle()).abs() < 1e-12);
        // α1 of the pinion is negative at the start of contact for 18 teeth (docs/geometry.md).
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
        let cases: [(GearPairParams, &str); 7] = [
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
                    poisson_ratio: 0.0,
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
    fn rack_undercut_limit_is_17_teeth_at_20_degrees() {
        // 2/sin²20° = 17.1: 17 teeth are undercut, 18 are not.
        let p = |pinion_teeth| GearPairParams {
            pinion_teeth,
            ..GearPairParams::default()
        };
        assert!(GearPair::new(p(18)).is_ok());
        let err = GearPair::new(p(17)).unwrap_err();
        assert!(
            matches!(err, GeometryError::Undercut { minimum: 18, .. }),
            "{err}"
        );
        assert!(err.to_string().starts_with("pinion.teeth = 17"));
    }

    #[test]
    fn paper_fitted_set_is_the_least_squares_fit_of_the_four_angles() {
        let fit = fit_to_paper_angles(&GearPairParams::default(), false).unwrap();
        let [k1, k2] = PAPER_FITTED_TIP_ALTERATION;
        assert!(
            (fit.params.pinion_tip_alteration - k1).abs() <= 5e-5,
            "{fit:?}"
        );
        assert!(
            (fit.params.gear_tip_alteration - k2).abs() <= 5e-5,
            "{fit:?}"
        );
        assert!(fit.max_abs_deg() < 0.1, "{fit:?}");
        // The standard pair misses by 0.3–1.6°; the fitted constants as good as the fit.
        let standard = paper_angle_residuals(&GearPairParams::default()).unwrap();
        assert!(standard.iter().all(|r| *r > 0.3) && standard[3] > 1.5);
        let fitted = paper_angle_residuals(&GearPairParams::paper_fitted()).unwrap();
        let rms = |r: [f64; 4]| (r.iter().map(|x| x * x).sum::<f64>() / 4.0).sqrt();
        assert!(rms(fitted) < fit.rms_deg() + 1e-3);
        // Freeing the module fits closer still.
        let free = fit_to_paper_angles(&GearPairParams::default(), true).unwrap();
        assert!(free.rms_deg() < fit.rms_deg(), "{free:?}");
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
