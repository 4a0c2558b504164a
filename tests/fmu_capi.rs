//! The gear FMU's C API in-process: the full state table, a default life cycle against the
//! TVMS engine, parameter errors naming the parameter, snapshots, independence of instances.

#[path = "shipped/mod.rs"]
mod shipped;
#[path = "../fmi-glue/tests/support/mod.rs"]
mod support;

use fmi_glue::{Model, State, guid};
use pitted_gear_pair::fmu::{GearFmu, real_outputs, value_reference, vr};
use pitted_gear_pair::tvms::MeshStiffness;
use support::host::{self, Api, DISCARD, ERROR, OK, Slave};

fn api() -> Api {
    shipped::api_or_shipped(api_in_process!(pitted_gear_pair::fmu))
}

fn slave() -> Slave {
    Slave::new(api(), &guid::<GearFmu>(), false)
}

fn model(s: &Slave) -> &GearFmu {
    unsafe { fmi_glue::capi::model_of::<GearFmu>(s.c) }
}

const TWO_PI_30: f64 = 2.0 * std::f64::consts::PI * 30.0;

#[test]
fn every_function_in_every_state_follows_the_spec_table() {
    let force =
        |c: host::C, k: usize| unsafe { fmi_glue::capi::force_state::<GearFmu>(c, State::ALL[k]) };
    let fail_step = |s: &Slave| {
        // An absurd torque drives the state to infinity within the step: a real discard.
        assert_eq!(s.set_real(vr("pinion.tau"), 1e300), OK);
        assert_eq!(s.step(0.0, 1e-3), DISCARD);
    };
    host::check_state_machine(api(), &guid::<GearFmu>(), &force, Some(&fail_step));
}

#[test]
fn default_run_holds_30_hz_and_reports_the_engine_stiffness() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    let table = model(&s).stiffness_table().unwrap();
    let k0 = s.real(vr("mesh.stiffness"));
    assert_eq!(
        k0,
        table.mesh_stiffness(0.0),
        "k(pinion.phi_start) at the end of init"
    );
    assert_eq!(s.real(vr("pinion.w")), TWO_PI_30);
    let h = 1.0 / 51200.0;
    let n = 5120; // 0.1 s = 3 pinion revolutions
    let mut w_sum = 0.0;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        assert_eq!(s.step(i as f64 * h, h), OK);
        let [phi, w, k] = s.reals(&[vr("pinion.phi"), vr("pinion.w"), vr("mesh.stiffness")])[..]
        else {
            unreachable!()
        };
        w_sum += w;
        let engine = table.mesh_stiffness(phi);
        worst = worst.max(((k - engine) / engine).abs());
    }
    let mean_w = w_sum / n as f64;
    assert!(
        (mean_w / TWO_PI_30 - 1.0).abs() < 1e-4,
        "mean pinion.w {mean_w}"
    );
    assert!(worst <= 1e-12, "mesh.stiffness vs engine: {worst:e}");
    let pairs = s.integer(vr("mesh.pairs_in_contact"));
    assert!(pairs == 1 || pairs == 2);
    for v in [
        vr("pinion.a_y"),
        vr("sensor.a_y"),
        vr("mesh.force"),
        vr("mesh.dte"),
        vr("gear.w"),
    ] {
        assert!(s.real(v).is_finite());
    }
}

#[test]
fn bad_parameters_fail_initialization_naming_the_parameter() {
    type Setup = fn(&Slave) -> i32;
    let cases: [(Setup, &str); 7] = [
        (|s| s.set_real(vr("module"), 0.0), "module"),
        (|s| s.set_integer(vr("pinion.teeth"), 3), "pinion.teeth"),
        (|s| s.set_real(vr("pinion.mass"), 0.0), "`pinion.mass`"),
        (
            |s| s.set_real(vr("solver.max_step"), 0.0),
            "`solver.max_step`",
        ),
        (|s| s.set_integer(vr("sensor.order"), 3), "sensor.order"),
        (
            |s| s.set_string(vr("pitting.custom"), "1.9,5,0.3,0.2,0.4; 1.9,x,0.3"),
            "`pitting.custom`: pit layout entry 1",
        ),
        (
            |s| s.set_string(vr("pitting.custom"), "1.9,5,0.3,0.2,9"),
            "pitting.custom: pit 0",
        ),
    ];
    for (setup, needle) in cases {
        let s = slave();
        assert_eq!(setup(&s), OK, "{needle}");
        assert_eq!(s.initialize(), ERROR, "{needle}");
        assert!(
            s.log_contains(needle),
            "{needle} not in {:?}",
            s.sink.take()
        );
    }
    let s = slave();
    assert_eq!(s.set_real(vr("pinion.mass"), -1.0), ERROR);
    assert!(s.log_contains("`pinion.mass` (vr 29) is below its min 0"));
}

#[test]
fn masses_follow_the_geometry_until_set() {
    let s = slave();
    assert_eq!(s.setup(0.0, None), OK);
    assert_eq!(unsafe { (s.api.enter_initialization_mode)(s.c) }, OK);
    let m1 = s.real(vr("pinion.mass"));
    let pair = pitted_gear_pair::geometry::GearPair::new(Default::default()).unwrap();
    let physics = pitted_gear_pair::dynamics::DynamicsParams::from_geometry(&pair, 7850.0);
    assert_eq!(
        m1, physics.pinion_mass,
        "the dynamics' own annulus defaults"
    );
    assert_eq!(s.real(vr("gear.inertia")), physics.gear_inertia);
    assert!((m1 - 0.3784).abs() < 1e-4, "annulus mass {m1}");
    assert_eq!(s.set_real(vr("face_width"), 0.04), OK);
    assert!(
        (s.real(vr("pinion.mass")) / m1 - 2.0).abs() < 1e-12,
        "doubles with the face width"
    );
    assert_eq!(s.set_real(vr("gear.mass"), 5.0), OK);
    assert_eq!(s.set_real(vr("face_width"), 0.01), OK);
    assert_eq!(s.real(vr("gear.mass")), 5.0, "a set value is kept");
    assert_eq!(unsafe { (s.api.exit_initialization_mode)(s.c) }, OK);
    assert_eq!(model(&s).gear_dynamics().unwrap().params().gear_mass, 5.0);
}

/// A geometry initialization will refuse still has derived masses a host can read and a state
/// it can save: a bore beyond the pitch circle (8 teeth of 3.5 mm under the default 15 mm bore)
/// is an empty annulus, and a module of 1e200 m overflows every derived mass.
#[test]
fn derived_masses_of_a_refused_geometry_stay_in_range_and_restore() {
    let masses = ["pinion.mass", "pinion.inertia", "gear.mass", "gear.inertia"];
    for (name, x) in [("pinion.teeth", None), ("module", Some(1e200))] {
        let s = slave();
        let status = match x {
            None => s.set_integer(vr(name), 8),
            Some(x) => s.set_real(vr(name), x),
        };
        assert_eq!(status, OK);
        assert_eq!(s.setup(0.0, None), OK);
        assert_eq!(unsafe { (s.api.enter_initialization_mode)(s.c) }, OK);
        for m in masses {
            let value = s.real(vr(m));
            assert!(
                value.is_finite() && value >= 0.0,
                "{name}: {m} = {value}, outside its range [0, inf)"
            );
        }
        if x.is_none() {
            assert_eq!(s.real(vr("pinion.mass")), 0.0, "the annulus is empty");
            assert!(
                s.real(vr("gear.mass")) > 0.0,
                "the gear's bore is inside its pitch circle"
            );
        }
        let blob = s.serialize();
        assert_eq!(s.restore(&blob), OK, "{name}: {:?}", s.sink.take());
        assert_eq!(
            s.serialize(),
            blob,
            "{name}: restoring is not a fixed point"
        );
        assert_eq!(unsafe { (s.api.exit_initialization_mode)(s.c) }, ERROR);
        if x.is_none() {
            assert!(
                s.log_contains("pinion.bore_radius = 0.015 is out of range"),
                "the refusal names the bore: {:?}",
                s.sink.take()
            );
        }
    }
}

fn run(s: &Slave, t0: f64, n: usize) -> Vec<u64> {
    let h = 1.0 / 51200.0;
    let outs = [
        vr("pinion.phi"),
        vr("pinion.w"),
        vr("sensor.a_y"),
        vr("mesh.force"),
        vr("gear.y"),
    ];
    let mut bits = Vec::new();
    for i in 0..n {
        assert_eq!(
            s.set_real(vr("pinion.tau"), 20.0 + (i as f64 * 0.01).sin()),
            OK
        );
        assert_eq!(s.step(t0 + i as f64 * h, h), OK);
        bits.extend(s.reals(&outs).iter().map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn a_serialized_state_continues_bit_exactly_in_a_fresh_instance() {
    let s = slave();
    assert_eq!(s.set_integer(vr("pitting.level"), 3), OK);
    assert_eq!(s.initialize(), OK);
    run(&s, 0.0, 300);
    let blob = s.serialize();
    let t = 300.0 / 51200.0;
    let reference = run(&s, t, 300);
    let fresh = slave();
    assert_eq!(fresh.restore(&blob), OK);
    assert_eq!(run(&fresh, t, 300), reference);
    // Corruption anywhere is rejected.
    for i in (0..blob.len()).step_by(7) {
        let mut b = blob.clone();
        b[i] ^= 0x01;
        assert_eq!(slave().restore(&b), ERROR, "flip at {i}");
    }
    assert_eq!(slave().restore(&blob[..blob.len() / 2]), ERROR);
}

#[test]
fn tables_are_built_once_and_reused_when_the_parameters_are_unchanged() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    let before = model(&s).stiffness_table().unwrap() as *const _;
    let blob = s.serialize();
    run(&s, 0.0, 10);
    assert_eq!(s.restore(&blob), OK);
    let after = model(&s).stiffness_table().unwrap() as *const _;
    assert_eq!(before, after, "same parameters: the table is not rebuilt");
    // A snapshot with other fixed parameters rebuilds.
    let other = slave();
    assert_eq!(other.set_integer(vr("pitting.level"), 1), OK);
    assert_eq!(other.initialize(), OK);
    assert_eq!(s.restore(&other.serialize()), OK);
    assert_eq!(model(&s).layout().unwrap().pits().len(), 4);
    assert_ne!(model(&s).stiffness_table().unwrap() as *const _, before);
}

#[test]
fn two_instances_are_independent() {
    let healthy = slave();
    let severe = slave();
    assert_eq!(severe.set_integer(vr("pitting.level"), 3), OK);
    assert_eq!(healthy.initialize(), OK);
    assert_eq!(severe.initialize(), OK);
    let a = run(&healthy, 0.0, 200);
    let b = run(&severe, 0.0, 200);
    assert_ne!(a, b);
    let again = slave();
    assert_eq!(again.initialize(), OK);
    assert_eq!(run(&again, 0.0, 200), a);
}

#[test]
fn the_damping_ratio_is_tunable_between_steps() {
    let base = slave();
    let tuned = slave();
    for s in [&base, &tuned] {
        assert_eq!(s.initialize(), OK);
        run(s, 0.0, 50);
    }
    assert_eq!(tuned.set_real(vr("mesh.damping_ratio"), 0.2), OK);
    let t = 50.0 / 51200.0;
    assert_ne!(run(&base, t, 50), run(&tuned, t, 50));
    assert_eq!(
        tuned.set_real(vr("module"), 0.004),
        ERROR,
        "fixed parameters are not"
    );
}

#[test]
fn the_table_is_valid_and_names_look_up_their_value_references() {
    fmi_glue::validate_table(GearFmu::variables()).unwrap();
    // Every name finds its own row (so names are unique and the lookup is the position).
    for (i, v) in GearFmu::variables().iter().enumerate() {
        assert_eq!(value_reference(v.name), Some(i as u32), "{}", v.name);
    }
    assert_eq!(value_reference("pinion_mass"), None);
    assert_eq!(value_reference(""), None);
    // The Real outputs are the outputs with a Real value, and include the measured signal.
    let outputs: Vec<u32> = real_outputs().collect();
    assert!(outputs.contains(&vr("sensor.a_y")) && outputs.contains(&vr("mesh.dte")));
    assert!(!outputs.contains(&vr("mesh.pairs_in_contact")));
    assert!(!outputs.contains(&vr("pinion.tau")));
    assert_eq!(outputs.len(), 14);
}
