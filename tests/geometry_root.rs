//! The per-gear root: the dedendum coefficient h_fP* of each gear's basic rack profile (root
//! radius r − (h_fP* − x)·m, ha* + c* unless given) against the KHK worked example, its checks
//! naming the parameter, and what it changes in the mesh stiffness (the fillet-foundation term
//! only, for teeth cantilevered from the base circle).

use pitted_gear_pair::compliance::{Foundation, ToothBeam, Workspace};
use pitted_gear_pair::geometry::{GearPair, GearPairParams, GeometryError};
use pitted_gear_pair::pitting::PitLayout;
use pitted_gear_pair::quadrature::Rule;
use pitted_gear_pair::tvms::{MeshStiffness, MeshStiffnessTable, TvmsOptions};
use std::num::NonZeroUsize;

mod khk;

fn with(f: impl FnOnce(&mut GearPairParams)) -> GearPairParams {
    let mut p = GearPairParams::default();
    f(&mut p);
    p
}

/// The KHK example's root diameters are the rack's h_fP* = 1.25 (ha* + c*): given per gear, it
/// reproduces them to the bit of the shared rack; a changed h_fP* moves that gear's root by
/// 2 Δh_fP*·m in diameter and nothing else.
#[test]
fn khk_root_diameters_follow_from_the_per_gear_dedendum() {
    let shared = GearPair::new(khk::params()).unwrap();
    let given = GearPair::new(GearPairParams {
        pinion_dedendum_coefficient: Some(1.25),
        gear_dedendum_coefficient: Some(1.25),
        ..khk::params()
    })
    .unwrap();
    for (a, b, df) in [
        (shared.pinion(), given.pinion(), khk::ROOT_DIAMETERS_MM[0]),
        (shared.gear(), given.gear(), khk::ROOT_DIAMETERS_MM[1]),
    ] {
        assert_eq!(a, b);
        assert_eq!(b.dedendum_coefficient(), 1.25);
        assert!(
            (2e3 * b.root_radius() - df).abs() < 1e-9,
            "{}",
            b.root_radius()
        );
    }

    for (pinion, h) in [(true, 1.4), (false, 1.4), (true, 1.1)] {
        let params = GearPairParams {
            pinion_dedendum_coefficient: pinion.then_some(h),
            gear_dedendum_coefficient: (!pinion).then_some(h),
            ..khk::params()
        };
        let pair = GearPair::new(params).unwrap();
        let (changed, kept, base_changed, base_kept, df) = if pinion {
            let df = khk::ROOT_DIAMETERS_MM[0];
            (
                pair.pinion(),
                pair.gear(),
                shared.pinion(),
                shared.gear(),
                df,
            )
        } else {
            let df = khk::ROOT_DIAMETERS_MM[1];
            (
                pair.gear(),
                pair.pinion(),
                shared.gear(),
                shared.pinion(),
                df,
            )
        };
        let expected = df - 2.0 * (h - 1.25) * 3.0;
        assert!(
            (2e3 * changed.root_radius() - expected).abs() < 1e-9,
            "h_fP* = {h}: d_f = {} mm, expected {expected} mm",
            2e3 * changed.root_radius()
        );
        assert_eq!(kept, base_kept, "the other gear must not change");
        // Tip, base circle, tooth thickness, contact: untouched by the root.
        assert_eq!(changed.tip_radius(), base_changed.tip_radius());
        assert_eq!(changed.base_radius(), base_changed.base_radius());
        assert_eq!(
            changed.base_half_tooth_angle(),
            base_changed.base_half_tooth_angle()
        );
        assert_eq!(pair.contact_ratio(), shared.contact_ratio());
        assert_eq!(pair.start_roll_angle(), shared.start_roll_angle());
    }
}

/// Given as ha* + c*, the per-gear dedendum is the shared rack bit for bit, down to the mesh
/// stiffness table.
#[test]
fn a_dedendum_of_ha_plus_c_is_the_default_bit_for_bit() {
    let default = GearPair::new(GearPairParams::default()).unwrap();
    let given = GearPair::new(with(|p| {
        p.pinion_dedendum_coefficient = Some(1.25);
        p.gear_dedendum_coefficient = Some(1.25);
    }))
    .unwrap();
    assert_eq!(default.pinion(), given.pinion());
    assert_eq!(default.gear(), given.gear());
    let options = TvmsOptions::default();
    let a = MeshStiffnessTable::build(&default, &PitLayout::healthy(), &options).unwrap();
    let b = MeshStiffnessTable::build(&given, &PitLayout::healthy(), &options).unwrap();
    for i in 0..720 {
        let theta = f64::from(i) * 0.5f64.to_radians();
        assert_eq!(
            a.mesh_stiffness(theta).to_bits(),
            b.mesh_stiffness(theta).to_bits(),
            "{i}"
        );
    }
}

/// Sainsot's foundation term with u_f = X_c − h_c tan α1 − r_f, S_f = 2 r_f θ_f and
/// h_f = r_f/r_int: a deeper root (larger h_fP*) lengthens u_f by the added depth while S_f
/// changes far less (r_f falls, θ_f grows with the cutter's depth), so u_f/S_f grows, and the
/// quadratic and linear terms in it (L*, M* > 0) outweigh the slight fall of P* with h_f: the
/// foundation gets more compliant, at every contact. The beam terms start at the base circle
/// and do not see the root; the mating gear does not change at all.
#[test]
fn a_deeper_root_makes_the_foundation_more_compliant() {
    let rule = Rule::gauss_legendre(NonZeroUsize::new(24).unwrap());
    let mut work = Workspace::default();
    // The pinion's range ends where the mating tip reaches below its form circle (h_fP1* ≈
    // 1.13) and where the rack undercuts it (1.30); the gear's where the pinion tip reaches
    // below its form circle (1.02).
    let reference = GearPair::new(GearPairParams::default()).unwrap();
    for (pinion, range) in [
        (true, &[1.15, 1.2, 1.25, 1.3][..]),
        (false, &[1.05, 1.15, 1.25, 1.4, 1.6][..]),
    ] {
        let mut last: Option<[f64; 3]> = None;
        let mut last_mean = f64::INFINITY;
        for &h in range {
            let params = with(|p| {
                if pinion {
                    p.pinion_dedendum_coefficient = Some(h);
                } else {
                    p.gear_dedendum_coefficient = Some(h);
                }
            });
            let pair = GearPair::new(params).unwrap();
            let (g, other, g0, other0) = if pinion {
                (
                    pair.pinion(),
                    pair.gear(),
                    reference.pinion(),
                    reference.gear(),
                )
            } else {
                (
                    pair.gear(),
                    pair.pinion(),
                    reference.gear(),
                    reference.pinion(),
                )
            };
            let beam = ToothBeam::new(&pair, g, &PitLayout::healthy(), false);
            let beam0 = ToothBeam::new(&reference, g0, &PitLayout::healthy(), false);
            let other_beam = ToothBeam::new(&pair, other, &PitLayout::healthy(), false);
            let other_beam0 = ToothBeam::new(&reference, other0, &PitLayout::healthy(), false);
            let tip = g.tip_roll_angle();
            let rolls = [0.3, 0.4, tip];
            let mut foundation = [0.0; 3];
            for (slot, roll) in foundation.iter_mut().zip(rolls) {
                let c = beam.compliance(&rule, &g.contact_at_roll(roll), &mut work);
                let c0 = beam0.compliance(&rule, &g0.contact_at_roll(roll), &mut work);
                assert_eq!(
                    [c.bending, c.shear, c.axial],
                    [c0.bending, c0.shear, c0.axial],
                    "h_fP* = {h}: the base-circle cantilever must not see the root"
                );
                let o = other.contact_at_roll(0.35);
                assert_eq!(
                    other_beam.compliance(&rule, &o, &mut work),
                    other_beam0.compliance(&rule, &o, &mut work),
                    "h_fP* = {h}: the mating gear changed"
                );
                *slot = c.foundation;
            }
            if let Some(prev) = last {
                for i in 0..3 {
                    assert!(
                        foundation[i] > prev[i],
                        "pinion {pinion}, h_fP* = {h}, roll {}: {} <= {}",
                        rolls[i],
                        foundation[i],
                        prev[i]
                    );
                }
            }
            last = Some(foundation);
            let mean =
                MeshStiffnessTable::build(&pair, &PitLayout::healthy(), &TvmsOptions::default())
                    .unwrap()
                    .mean_stiffness();
            assert!(
                mean < last_mean,
                "pinion {pinion}, h_fP* = {h}: mean {mean}"
            );
            last_mean = mean;
        }
    }
}

/// θ_f (the fillet–root junction) moves with the depth at which the cutter's straight flank
/// ends, h_fP* − c*: a deeper cutter has a narrower tip, 2 tan α0 per unit depth over z.
#[test]
fn theta_f_follows_the_cutter_depth() {
    let base = GearPair::new(GearPairParams::default()).unwrap();
    let deeper = GearPair::new(with(|p| p.gear_dedendum_coefficient = Some(1.4))).unwrap();
    assert_eq!(deeper.gear().straight_flank_depth(), 1.4 - 0.25);
    let t0 = Foundation::new(&base, base.gear()).theta_f;
    let t1 = Foundation::new(&deeper, deeper.gear()).theta_f;
    let expected = 2.0 * 20f64.to_radians().tan() * (1.4 - 1.25) / 47.0;
    assert!(
        ((t1 - t0) - expected).abs() < 1e-15,
        "{} vs {expected}",
        t1 - t0
    );
    assert_eq!(
        Foundation::new(&deeper, deeper.pinion()),
        Foundation::new(&base, base.pinion())
    );
}

/// With the base/root mismatch modelled, the beam does see the root: a deeper pinion root
/// lengthens its straight segment below the base circle (more compliant in bending), and a
/// gear root above its base circle shortens the integrated flank (stiffer).
#[test]
fn with_the_mismatch_option_a_deeper_root_lengthens_the_beam() {
    let rule = Rule::gauss_legendre(NonZeroUsize::new(24).unwrap());
    let bending = |params: GearPairParams, pinion: bool| {
        let pair = GearPair::new(params).unwrap();
        let g = if pinion { pair.pinion() } else { pair.gear() };
        let beam = ToothBeam::new(&pair, g, &PitLayout::healthy(), true);
        beam.compliance(&rule, &g.contact_at_roll(0.4), &mut Workspace::default())
            .bending
    };
    let pinion =
        [1.15, 1.25, 1.3].map(|h| bending(with(|p| p.pinion_dedendum_coefficient = Some(h)), true));
    assert!(pinion[0] < pinion[1] && pinion[1] < pinion[2], "{pinion:?}");
    // The gear's root (77.875 mm at 1.25) is above its base circle (77.29 mm) down to
    // h_fP* = 1.25 + 0.585/3.5 = 1.417; below that the integration starts at the root.
    let gear =
        [1.1, 1.25, 1.4].map(|h| bending(with(|p| p.gear_dedendum_coefficient = Some(h)), false));
    assert!(gear[0] < gear[1] && gear[1] < gear[2], "{gear:?}");
}

/// The root checks name the dedendum: within the cutter's tip rounding (h_fP* ≤ c*), a root
/// circle at or below the centre, and a root the mating tip reaches (no tip clearance). A root
/// above the base circle is accepted (the default gear's already is).
#[test]
fn root_checks_name_the_dedendum_coefficient() {
    let named = |params: GearPairParams, name: &str| {
        let err = GearPair::new(params).unwrap_err();
        assert!(err.to_string().contains(name), "{err} should name {name}");
        err
    };
    named(
        with(|p| p.pinion_dedendum_coefficient = Some(0.25)),
        "pinion.dedendum_coefficient",
    );
    named(
        with(|p| p.gear_dedendum_coefficient = Some(f64::NAN)),
        "gear.dedendum_coefficient",
    );
    // r = 9 m on the 18-tooth pinion.
    let err = named(
        with(|p| p.pinion_dedendum_coefficient = Some(9.0)),
        "pinion.dedendum_coefficient",
    );
    assert!(err.to_string().contains("must be positive"), "{err}");

    // A shallow gear root (0.9 < ha* = 1) meets the standard pinion tip; with c* = 0.05 the
    // cutter's straight flank still reaches below the pinion tip's contact (no interference),
    // so it is the clearance that fails, naming the tip and this root.
    let shallow = with(|p| {
        p.clearance_coefficient = 0.05;
        p.gear_dedendum_coefficient = Some(0.9);
    });
    let err = named(shallow, "gear.dedendum_coefficient");
    assert!(
        matches!(
            err,
            GeometryError::TipRootClash {
                name: "pinion.tip_alteration",
                root_name: "gear.dedendum_coefficient",
                clearance,
            } if (clearance + 0.1 * 3.5e-3).abs() < 1e-12
        ),
        "{err}"
    );
    assert!(
        GearPair::new(GearPairParams {
            gear_dedendum_coefficient: Some(1.01),
            ..shallow
        })
        .is_ok()
    );
    // A longer pinion tip clashes with the standard gear root; a deeper gear root clears it.
    let long_tip = with(|p| p.pinion_tip_alteration = 0.3);
    named(long_tip, "gear.dedendum_coefficient");
    let cleared = GearPair::new(GearPairParams {
        gear_dedendum_coefficient: Some(1.6),
        ..long_tip
    })
    .unwrap();
    let clearance =
        cleared.centre_distance() - cleared.pinion().tip_radius() - cleared.gear().root_radius();
    assert!((clearance - 0.3 * 3.5e-3).abs() < 1e-12, "{clearance}");

    // A root above the base circle (the pinion with x1 = 0.5 and h_fP1* = 1.02: r_f = 29.68 mm
    // > r_b = 29.60 mm; c* = 0.02 keeps its involute reaching below the gear tip's contact) is
    // handled: the beam starts at the base circle, or with the mismatch option at the root.
    let high = with(|p| {
        p.pinion_profile_shift = 0.5;
        p.gear_profile_shift = -0.5;
        p.clearance_coefficient = 0.02;
        p.pinion_dedendum_coefficient = Some(1.02);
    });
    let pair = GearPair::new(high).unwrap();
    assert!(pair.pinion().root_radius() > pair.pinion().base_radius());
    for mismatch in [false, true] {
        let options = TvmsOptions {
            base_root_mismatch: mismatch,
            ..TvmsOptions::default()
        };
        let table = MeshStiffnessTable::build(&pair, &PitLayout::healthy(), &options).unwrap();
        assert!(table.mean_stiffness() > 1e8, "{}", table.mean_stiffness());
    }
}
