//! Invalid parameter sets through the C API: each is accepted by fmi2SetXXX (it lies inside
//! the declared min/max) but makes fmi2ExitInitializationMode return fmi2Error with a message
//! naming the parameter; the outputs stay finite, and after fmi2Reset the same instance
//! initializes with the defaults. Non-finite values are refused already when set, naming the
//! variable.

#[path = "shipped/mod.rs"]
mod shipped;
#[path = "../fmi-glue/tests/support/mod.rs"]
mod support;

use fmi_glue::{Access, Model, guid};
use pitted_gear_pair::fmu::{GearFmu, real_outputs, vr};
use support::host::{Api, DISCARD, ERROR, OK, Slave};

fn api() -> Api {
    shipped::api_or_shipped(api_in_process!(pitted_gear_pair::fmu))
}

fn slave() -> Slave {
    Slave::new(api(), &guid::<GearFmu>(), false)
}

/// One setting: a real, an integer or a string parameter.
#[derive(Clone, Copy)]
enum Set {
    R(&'static str, f64),
    I(&'static str, i32),
    S(&'static str, &'static str),
}

fn apply(s: &Slave, set: Set) -> i32 {
    match set {
        Set::R(name, x) => s.set_real(vr(name), x),
        Set::I(name, x) => s.set_integer(vr(name), x),
        Set::S(name, x) => s.set_string(vr(name), x),
    }
}

use Set::{I, R, S};

/// (parameter settings, the name the error must contain), one case per kind of bad
/// parameter; the values are chosen against the default 18/47, m = 3.5 mm pair
/// (pitch radii 31.5/82.25 mm, root radius of the pinion 27.1 mm, face width 20 mm, active
/// pinion flank roughly 0.5 to 4.5 mm above the base circle along the centre line).
const CASES: &[(&[Set], &str)] = &[
    // Geometry that does not mesh, undercuts or is out of range.
    (&[I("pinion.teeth", 4)], "pinion.teeth"),
    (&[I("gear.teeth", 10_001)], "gear.teeth"),
    (&[I("pinion.teeth", 12)], "pinion.teeth"), // undercut by the rack (z < 17.1)
    (
        &[R("gear.bore_radius", 0.005), I("gear.teeth", 9)],
        "gear.teeth",
    ),
    (&[R("module", 0.0)], "module"),
    (&[R("pressure_angle", 0.0)], "pressure_angle"),
    (&[R("pressure_angle", 1.0)], "pressure_angle"),
    (&[R("addendum_coefficient", 0.0)], "addendum_coefficient"),
    (&[R("addendum_coefficient", 0.3)], "addendum_coefficient"), // contact ratio < 1
    (&[R("addendum_coefficient", 3.0)], "addendum_coefficient"),
    (&[R("face_width", 0.0)], "face_width"),
    (&[R("youngs_modulus", 0.0)], "youngs_modulus"),
    (&[R("poisson_ratio", 0.5)], "poisson_ratio"),
    (&[R("poisson_ratio", 0.0)], "poisson_ratio"),
    (&[R("pinion.bore_radius", 0.0)], "pinion.bore_radius"),
    (&[R("pinion.bore_radius", 0.03)], "pinion.bore_radius"), // beyond the root circle
    (&[R("gear.bore_radius", 0.1)], "gear.bore_radius"),
    // A dedendum within the cutter's tip rounding, a root circle at the centre, a root the
    // standard mating tip touches (with a small clearance coefficient, so that the flank
    // still reaches below the mating tip).
    (
        &[R("pinion.dedendum_coefficient", 0.2)],
        "pinion.dedendum_coefficient",
    ),
    (
        &[R("gear.dedendum_coefficient", 24.0)],
        "gear.dedendum_coefficient",
    ),
    (
        &[
            R("clearance_coefficient", 0.05),
            R("gear.dedendum_coefficient", 0.9),
        ],
        "gear.dedendum_coefficient",
    ),
    // Non-positive masses and stiffnesses, bad numerics and sensor.
    (&[R("pinion.mass", 0.0)], "pinion.mass"),
    (&[R("pinion.inertia", 0.0)], "pinion.inertia"),
    (&[R("gear.mass", 0.0)], "gear.mass"),
    (&[R("gear.inertia", 0.0)], "gear.inertia"),
    (&[R("density", 0.0)], "density"),
    (
        &[R("pinion.bearing_stiffness", 0.0)],
        "pinion.bearing_stiffness",
    ),
    (
        &[R("gear.bearing_stiffness", 0.0)],
        "gear.bearing_stiffness",
    ),
    (&[R("solver.max_step", 0.0)], "solver.max_step"),
    (&[R("sensor.cutoff", 0.0)], "sensor.cutoff"),
    (&[I("sensor.order", 3)], "sensor.order"),
    // Preset pits outside the flank, deeper than the tooth, wider than the face.
    (&[I("pitting.level", 1), R("pitting.u", 0.0)], "pitting.u"),
    (&[I("pitting.level", 1), R("pitting.u", 0.02)], "pitting.u"),
    (
        &[I("pitting.level", 3), R("pitting.depth", 0.01)],
        "pitting.depth",
    ),
    (&[I("pitting.level", 1), R("pitting.a", 0.011)], "pitting.a"),
    (&[I("pitting.level", 2), R("pitting.b", 0.01)], "pitting.b"),
    // Custom pit lists: malformed, outside, too deep, too wide, over the edge, too many.
    (&[S("pitting.custom", "1.9,5,0.3")], "pitting.custom"),
    (&[S("pitting.custom", "abc")], "pitting.custom"),
    (
        &[S("pitting.custom", "1.9,5,0.3,0.2,nan")],
        "pitting.custom",
    ),
    (&[S("pitting.custom", "-1,5,0.3,0.2,0.1")], "pitting.custom"),
    (
        &[S("pitting.custom", "1.9,5,0.3,0.2,0.4;;")],
        "pitting.custom",
    ),
    (&[S("pitting.custom", "30,5,0.3,0.2,0.1")], "pitting.custom"),
    (&[S("pitting.custom", "1.9,5,0.3,0.2,9")], "pitting.custom"),
    (
        &[S("pitting.custom", "1.9,10,15,0.2,0.1")],
        "pitting.custom",
    ),
    (
        &[S("pitting.custom", "1.9,0.1,0.3,0.2,0.1")],
        "pitting.custom",
    ),
    // Several parameters at once: the first bad one is named.
    (
        &[R("module", 1e-4), R("pinion.mass", 1.0)],
        "pinion.bore_radius",
    ),
];

/// Reads every output (allowed in the error state, for debugging) and checks it is finite.
fn outputs_are_finite(s: &Slave) -> Result<(), String> {
    let vrs: Vec<u32> = real_outputs().collect();
    let mut x = vec![f64::NAN; vrs.len()];
    let st = unsafe { (s.api.get_real)(s.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
    if st != OK {
        return Err(format!("fmi2GetReal of the outputs returned {st}"));
    }
    match vrs.iter().zip(&x).find(|(_, x)| !x.is_finite()) {
        Some((v, x)) => Err(format!("output vr {v} = {x}")),
        None => Ok(()),
    }
}

#[test]
fn invalid_parameter_sets_fail_initialization_naming_the_parameter() {
    let many_pits = "2.0,5,0.3,0.2,0.3; ".repeat(65);
    let many: &'static str = Box::leak(many_pits.into_boxed_str());
    let extra: [(&[Set], &str); 1] = [(
        Box::leak(Box::new([S("pitting.custom", many)])),
        "at most 64",
    )];
    let mut distinct = 0;
    for (sets, needle) in CASES.iter().chain(&extra) {
        let s = slave();
        for set in *sets {
            assert_eq!(apply(&s, *set), OK, "{needle}: set before initialization");
        }
        assert_eq!(s.setup(0.0, None), OK);
        assert_eq!(unsafe { (s.api.enter_initialization_mode)(s.c) }, OK);
        let status = unsafe { (s.api.exit_initialization_mode)(s.c) };
        let log = s.sink.take();
        assert_eq!(status, ERROR, "{needle}: initialization must fail");
        let named = log
            .iter()
            .any(|l| l.status == ERROR && l.message.contains(needle));
        assert!(named, "{needle} not named in {log:#?}");
        outputs_are_finite(&s).unwrap_or_else(|e| panic!("{needle}: {e}"));
        // The host can recover the instance with the defaults.
        assert_eq!(unsafe { (s.api.reset)(s.c) }, OK, "{needle}");
        assert_eq!(s.initialize(), OK, "{needle}: defaults after reset");
        assert_eq!(s.step(0.0, 1e-3), OK, "{needle}");
        outputs_are_finite(&s).unwrap_or_else(|e| panic!("{needle} after reset: {e}"));
        distinct += 1;
    }
    println!("params: {distinct} invalid parameter sets refused at initialization");
    assert!(distinct >= 30);
}

#[test]
fn non_finite_values_are_refused_when_set_naming_the_variable() {
    let mut refused = 0;
    let mut settable_reals = 0;
    for (r, v) in GearFmu::variables().iter().enumerate() {
        let Access::Real { set: Some(_), .. } = v.access else {
            continue;
        };
        settable_reals += 1;
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let s = slave();
            assert_eq!(s.set_real(r as u32, x), ERROR, "{} = {x}", v.name);
            assert!(
                s.log_contains(&format!("`{}`", v.name)),
                "{} = {x}: {:?}",
                v.name,
                s.sink.take()
            );
            assert_eq!(unsafe { (s.api.reset)(s.c) }, OK);
            assert_eq!(s.initialize(), OK);
            refused += 1;
        }
    }
    println!("params: {refused} non-finite settings refused at set time");
    assert!(settable_reals >= 25 && refused == 3 * settable_reals);
}

/// The parameter set in force is the one initialization used: a rejected set leaves no trace
/// in a second instance (no global state), and a valid non-default set initializes.
#[test]
fn a_valid_non_default_set_still_initializes_after_rejected_ones() {
    let bad = slave();
    assert_eq!(bad.set_real(vr("module"), 0.0), OK);
    assert_eq!(bad.initialize(), ERROR);
    let good = slave();
    for set in [
        I("pinion.teeth", 21),
        I("gear.teeth", 50),
        R("module", 0.003),
        R("poisson_ratio", 0.28),
        I("pitting.level", 2),
    ] {
        assert_eq!(apply(&good, set), OK);
    }
    assert_eq!(good.initialize(), OK);
    for i in 0..100 {
        assert_eq!(good.step(f64::from(i) * 1e-4, 1e-4), OK);
    }
    outputs_are_finite(&good).unwrap();
}

/// Extreme values that pass the declared bounds (0, denormals, 1e300, f64::MAX, ×10⁶, ×10⁻⁶,
/// negated) for every real parameter and input: initialization either fails or the next steps
/// end OK, Discard (state overflowed) or Error (too much integrator work, see
/// `MAX_STEPS_PER_ADVANCE`); no panic, no hang, and every output read after an OK step is
/// finite.
#[test]
fn extreme_admissible_values_never_give_nan_outputs_or_hang() {
    let defaults = GearFmu::default();
    let outputs: Vec<u32> = real_outputs().collect();
    let (mut cases, mut initialized, mut stopped) = (0, 0, 0);
    for (r, v) in GearFmu::variables().iter().enumerate() {
        let Access::Real { get, set: Some(_) } = v.access else {
            continue;
        };
        let typical = get(&defaults);
        for x in [
            0.0,
            5e-324,
            1e-300,
            1e300,
            f64::MAX,
            -1.0,
            typical * 1e6,
            typical * 1e-6,
            -typical,
        ] {
            let s = slave();
            if s.set_real(r as u32, x) != OK {
                assert!(s.log_contains(&format!("`{}`", v.name)));
                continue;
            }
            cases += 1;
            if s.initialize() != OK {
                outputs_are_finite(&s).unwrap_or_else(|e| panic!("{} = {x:e}: {e}", v.name));
                continue;
            }
            initialized += 1;
            for i in 0..20 {
                let status = s.step(f64::from(i) * 1e-3, 1e-3);
                assert!(
                    [OK, DISCARD, ERROR].contains(&status),
                    "{} = {x:e}: step status {status}",
                    v.name
                );
                if status != OK {
                    assert!(!s.sink.take().is_empty(), "{} = {x:e}: unlogged", v.name);
                    stopped += 1;
                    break;
                }
                let y = s.reals(&outputs);
                assert!(
                    y.iter().all(|y| y.is_finite()),
                    "{} = {x:e}: outputs {y:?}",
                    v.name
                );
            }
        }
    }
    println!(
        "params: {cases} extreme admissible settings: {initialized} initialized, {stopped} of \
         those stopped by Discard/Error, none gave a non-finite output"
    );
    assert!(cases > 150 && stopped > 30);
}
