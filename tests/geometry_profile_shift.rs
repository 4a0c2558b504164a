//! Profile-shifted and tip-altered pairs: the operating geometry against a worked textbook
//! example, the shifted tooth thickness against the textbook formula, the checks that name
//! their parameter, and the monotonic physics of shift and tip shortening.

use pitted_gear_pair::compliance::{ToothBeam, Workspace};
use pitted_gear_pair::geometry::{GearPair, GearPairParams, GeometryError, involute};
use pitted_gear_pair::pitting::{Pit, PitError, PitLayout};
use pitted_gear_pair::quadrature::Rule;
use std::f64::consts::PI;
use std::num::NonZeroUsize;

mod khk;

fn with(f: impl FnOnce(&mut GearPairParams)) -> GearPairParams {
    let mut p = GearPairParams::default();
    f(&mut p);
    p
}

/// The KHK worked example (tests/khk/mod.rs): its tabulated results are inv α_w = 0.034316,
/// α_w = 26.0886°, y = 0.83329, a = 56.4999 mm, d_w = 37.6670 / 75.3340 mm,
/// d_a = 44.840 / 79.400 mm, d_f = 32.100 / 66.660 mm; the transverse contact ratio of the same
/// pair, ε = 1.202, follows from those diameters by
/// ε = [√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a sin α_w]/(π m cos α0) (1.20210 by hand).
#[test]
fn khk_profile_shifted_example() {
    let y = khk::WORKING_CENTRE_DISTANCE_FACTOR;
    let params = khk::params();
    let pair = GearPair::new(params).unwrap();
    let aw = pair.working_pressure_angle();
    assert!((involute(aw) - 0.034316).abs() < 5e-7, "{}", involute(aw));
    assert!(
        (aw.to_degrees() - 26.0886).abs() < 5e-5,
        "{}",
        aw.to_degrees()
    );
    assert!((pair.centre_distance() * 1e3 - 56.4999).abs() < 5e-5);
    let y_model = (pair.centre_distance() - pair.reference_centre_distance()) / 3e-3;
    assert!((y_model - y).abs() < 5e-6, "{y_model}");
    assert_eq!(pair.backlash(), 0.0);
    let [df1, df2] = khk::ROOT_DIAMETERS_MM;
    for (gear, dw, da, df) in [
        (pair.pinion(), 37.6670, 44.840, df1),
        (pair.gear(), 75.3340, 79.400, df2),
    ] {
        let rw = gear.base_radius() / aw.cos();
        assert!((2e3 * rw - dw).abs() < 1e-3, "d_w {}", 2e3 * rw);
        assert!((2e3 * gear.tip_radius() - da).abs() < 1e-3);
        assert!((2e3 * gear.root_radius() - df).abs() < 1e-9);
    }
    assert!(
        (pair.contact_ratio() - 1.202).abs() < 5e-4,
        "{}",
        pair.contact_ratio()
    );
    // The same pair at the standard clearance is also its own zero-backlash pair.
    assert_eq!(pair.zero_backlash_centre_distance(), pair.centre_distance());
}

/// s = m (π/2 + 2 x tan α0) on the reference circle and s_y = 2 r_y (s/(2r) + inv α0 − inv α_y)
/// on any other (e.g. Niemann/Winter, Maschinenelemente II; ISO 21771 §5.4): the flank point
/// of roll angle β lies on r_y = r_b √(1 + β²), at half the angle s_y/r_y from the centre line.
#[test]
fn shifted_tooth_thickness_follows_the_textbook_formula() {
    for x in [-0.3, 0.0, 0.25, 0.6] {
        let p = with(|p| {
            p.pinion_teeth = 30;
            p.pinion_profile_shift = x;
            p.gear_profile_shift = -x.min(0.3);
        });
        let pair = GearPair::new(p).unwrap();
        let g = pair.pinion();
        let (m, a0) = (p.module, p.pressure_angle);
        let r = g.pitch_radius();
        let s = m * (PI / 2.0 + 2.0 * x * a0.tan());
        for beta in [0.05, a0.tan(), 0.5, g.tip_roll_angle()] {
            let ry = g.base_radius() * (1.0 + beta * beta).sqrt();
            let alpha_y = (g.base_radius() / ry).acos();
            let sy = 2.0 * ry * (s / (2.0 * r) + involute(a0) - involute(alpha_y));
            let half_chord = ry * (sy / (2.0 * ry)).sin();
            assert!(
                (g.half_thickness(beta) - half_chord).abs() < 1e-15,
                "x = {x}, β = {beta}: {} vs {half_chord}",
                g.half_thickness(beta)
            );
            if beta == g.tip_roll_angle() {
                assert!((g.tip_thickness() - sy).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn a_given_centre_distance_opens_backlash_and_the_working_angle() {
    let shifted = with(|p| {
        p.pinion_profile_shift = 0.3;
        p.gear_profile_shift = -0.1;
    });
    let zero = GearPair::new(shifted).unwrap();
    let a0 = zero.zero_backlash_centre_distance();
    assert!(a0 > zero.reference_centre_distance());
    let same = GearPair::new(GearPairParams {
        centre_distance: Some(a0),
        ..shifted
    })
    .unwrap();
    assert_eq!(same.contact_ratio(), zero.contact_ratio());
    assert_eq!(same.working_pressure_angle(), zero.working_pressure_angle());
    let wider = GearPair::new(GearPairParams {
        centre_distance: Some(a0 + 0.2e-3),
        ..shifted
    })
    .unwrap();
    let p = &shifted;
    let cos_w = zero.reference_centre_distance() * p.pressure_angle.cos() / (a0 + 0.2e-3);
    assert!((wider.working_pressure_angle() - cos_w.acos()).abs() < 1e-15);
    assert!(wider.backlash() > 0.0 && wider.contact_ratio() < zero.contact_ratio());
    // To first order in Δa, Δinv α_w = tan α_w Δa / a_w, so the circumferential backlash
    // 2 r_w1 (z1 + z2)/z1 Δinv = 2 a_w Δinv is 2 Δa tan α_w.
    let estimate = 2.0 * 0.2e-3 * zero.working_pressure_angle().tan();
    assert!(((wider.backlash() - estimate) / estimate).abs() < 0.01);
    let err = GearPair::new(GearPairParams {
        centre_distance: Some(a0 - 0.1e-3),
        ..shifted
    })
    .unwrap_err();
    assert!(
        matches!(err, GeometryError::CentreDistanceTooSmall { .. }),
        "{err}"
    );
    assert!(err.to_string().starts_with("centre_distance"));
}

#[test]
fn undercut_with_shift_names_the_profile_shift() {
    // 2 (1 − x)/sin² 20° ≤ 14 for x ≥ 1 − 7 sin² 20° = 0.1812.
    let p = |x| {
        with(|p| {
            p.pinion_teeth = 14;
            p.pinion_profile_shift = x;
        })
    };
    let err = GearPair::new(p(0.15)).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, GeometryError::Undercut { .. }), "{msg}");
    assert!(msg.contains("pinion.profile_shift >= 0.1812"), "{msg}");
    assert!(GearPair::new(p(0.19)).is_ok());
}

/// x1 = 0.9: the 18-tooth pinion's tip thickness drops to 0.18 m (0.25 m at x1 = 0.8).
fn pointed() -> GearPairParams {
    with(|p| {
        p.pinion_profile_shift = 0.9;
        p.gear_profile_shift = -0.9;
    })
}

#[test]
fn pointed_tip_interference_and_tip_clash_name_their_parameter() {
    let cases: [(GearPairParams, &str); 4] = [
        // A large shift thins the tip below 0.2 m.
        (pointed(), "pinion.tip_alteration"),
        // A longer gear tip reaches below the pinion's form circle.
        (with(|p| p.gear_tip_alteration = 0.3), "gear.tip_alteration"),
        // A longer pinion tip digs into the gear's root circle (clearance 0.25 m − 0.3 m).
        (
            with(|p| p.pinion_tip_alteration = 0.3),
            "pinion.tip_alteration",
        ),
        // A tip below the base circle has no flank.
        (
            with(|p| p.pinion_tip_alteration = -1.1),
            "pinion.tip_alteration",
        ),
    ];
    for (params, name) in cases {
        let err = GearPair::new(params).unwrap_err();
        assert!(err.to_string().contains(name), "{err} should name {name}");
    }
    let err = GearPair::new(pointed()).unwrap_err();
    assert!(matches!(err, GeometryError::PointedTooth { .. }), "{err}");
    let err = GearPair::new(with(|p| p.gear_tip_alteration = 0.3)).unwrap_err();
    assert!(matches!(err, GeometryError::Interference { .. }), "{err}");
    let err = GearPair::new(with(|p| p.pinion_tip_alteration = 0.3)).unwrap_err();
    assert!(matches!(err, GeometryError::TipRootClash { .. }), "{err}");
    let err = GearPair::new(with(|p| {
        p.pinion_tip_alteration = -0.45;
        p.gear_tip_alteration = -0.45;
    }))
    .unwrap_err();
    assert!(
        matches!(err, GeometryError::ContactRatioBelowOne { .. }),
        "{err}"
    );
}

#[test]
fn a_pit_outside_the_shifted_flank_is_refused() {
    let standard = GearPair::new(GearPairParams::default()).unwrap();
    let shifted = GearPair::new(with(|p| {
        p.pinion_profile_shift = 0.5;
        p.gear_profile_shift = -0.5;
    }))
    .unwrap();
    let top = |pair: &GearPair| pair.contact(pair.engagement_angle()).pinion.height;
    // The positive shift moves the pinion's flank outwards: its top is higher above the base
    // circle; a pit just under the shifted top fits the shifted tooth only.
    assert!(top(&shifted) > top(&standard) + 0.3e-3);
    let pit = Pit {
        center_height: top(&standard) - 0.05e-3,
        center_width_position: 10e-3,
        semi_axis_width: 0.3e-3,
        semi_axis_height: 0.1e-3,
        depth: 0.1e-3,
    };
    let layout = PitLayout::new(vec![pit]);
    layout.validate(&shifted).unwrap();
    let err = layout.validate(&standard).unwrap_err();
    assert!(matches!(err, PitError::OutsideActiveFlank { .. }), "{err}");
}

#[test]
fn positive_pinion_shift_stiffens_the_pinion_tooth_in_bending() {
    let rule = Rule::gauss_legendre(NonZeroUsize::new(24).unwrap());
    let mut work = Workspace::default();
    let mut last = [f64::INFINITY; 3];
    for x in [-0.05, 0.0, 0.2, 0.4, 0.6] {
        let pair = GearPair::new(with(|p| {
            p.pinion_profile_shift = x;
            p.gear_profile_shift = -x;
        }))
        .unwrap();
        let g = pair.pinion();
        let beam = ToothBeam::new(&pair, g, &PitLayout::healthy(), false);
        // The same load point in space: the same flank radius (roll angle), the same load.
        for (i, roll) in [0.25, 0.364, 0.5].into_iter().enumerate() {
            let c = beam.compliance(&rule, &g.contact_at_roll(roll), &mut work);
            assert!(c.bending < last[i], "x1 = {x}, roll {roll}: {c:?}");
            last[i] = c.bending;
        }
    }
}

#[test]
fn shortening_the_gear_tip_delays_the_start_of_contact() {
    let mut last: Option<GearPair> = None;
    for k2 in [0.0, -0.03, -0.06, -0.1, -0.15] {
        let pair = GearPair::new(with(|p| p.gear_tip_alteration = k2)).unwrap();
        if let Some(prev) = last {
            // Contact starts higher on the pinion flank, i.e. later in the pinion's rotation:
            // fewer degrees from the start to the (fixed) pitch point and to any pit height.
            assert!(
                pair.start_roll_angle() > prev.start_roll_angle(),
                "k2 = {k2}"
            );
            assert!(pair.pitch_point_angle() < prev.pitch_point_angle());
            let h = 1.9e-3;
            assert!(
                pair.pinion_angle_at_contact_height(h).unwrap()
                    < prev.pinion_angle_at_contact_height(h).unwrap()
            );
            assert!(pair.contact_ratio() < prev.contact_ratio());
        }
        last = Some(pair);
    }
}
