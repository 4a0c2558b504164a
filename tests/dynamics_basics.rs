//! Equilibria, invariants, snapshots and error handling of the 4-DOF model.
mod dynamics_common;

use dynamics_common::*;
use pitted_gear_pair::dynamics::{DynamicsError, DynamicsParams, DynamicsState, GearDynamics};
use pitted_gear_pair::tvms::ConstantStiffness;

const FS: f64 = 51_200.0;

#[test]
fn constant_stiffness_settles_to_the_static_mesh_force_and_bearing_deflections() {
    let g = geometry();
    let p = DynamicsParams::default();
    let k = ConstantStiffness {
        stiffness: 3.5e8,
        pairs_in_contact: 1,
    };
    let mut d = GearDynamics::new(g, k, 3.5e8, p).unwrap();
    // Start unloaded, then apply the load: the model has to find the equilibrium itself.
    d.initialize(0.0, PINION_SPEED, 0.0, 0.0).unwrap();
    d.set_torques(PINION_TORQUE, balanced_gear_torque(PINION_TORQUE))
        .unwrap();
    let steps = (0.3 * FS) as usize;
    let mut mean_force = 0.0;
    let tail = steps / 3;
    for i in 0..steps {
        d.advance(1.0 / FS).unwrap();
        if i >= steps - tail {
            mean_force += d.outputs().mesh_force / tail as f64;
        }
    }
    let f_static = PINION_TORQUE / g.pinion_base_radius;
    let o = d.outputs();
    assert!(
        (mean_force - f_static).abs() < 1e-6 * f_static,
        "{mean_force} vs {f_static}"
    );
    assert!((o.pinion_y + f_static / p.pinion_bearing_stiffness).abs() < 1e-6 * o.pinion_y.abs());
    assert!((o.gear_y - f_static / p.gear_bearing_stiffness).abs() < 1e-6 * o.gear_y.abs());
    assert!((o.mesh_dte - f_static / 3.5e8).abs() < 1e-6 * o.mesh_dte);
}

#[test]
fn initialisation_is_at_static_equilibrium() {
    let p = DynamicsParams::default();
    let phi0 = 0.1;
    let d = scenario(SyntheticStiffness::pitted(0.3), p, phi0);
    let o = d.outputs();
    let f_static = PINION_TORQUE / geometry().pinion_base_radius;
    assert!((o.mesh_force - f_static).abs() < 1e-9 * f_static);
    assert_eq!(
        o.mesh_stiffness,
        SyntheticStiffness::pitted(0.3).mesh_stiffness_at(phi0)
    );
    assert!(o.pinion_a_y.abs() < 1e-6 && o.sensor_a_y.abs() < 1e-6);
    assert!((o.gear_w - PINION_SPEED * 18.0 / 47.0).abs() < 1e-12);
}

#[test]
fn balanced_torques_conserve_angular_momentum_and_mean_speed() {
    let g = geometry();
    let p = DynamicsParams::default();
    let mut d = scenario(SyntheticStiffness::pitted(0.3), p, 0.0);
    let momentum = |o: &pitted_gear_pair::dynamics::DynamicsOutputs| {
        p.pinion_inertia * o.pinion_w * g.gear_base_radius
            + p.gear_inertia * o.gear_w * g.pinion_base_radius
    };
    let l0 = momentum(&d.outputs());
    let phi0 = d.outputs().pinion_phi;
    let mut worst: f64 = 0.0;
    let steps = (0.2 * FS) as usize;
    for _ in 0..steps {
        d.advance(1.0 / FS).unwrap();
        worst = worst.max((momentum(&d.outputs()) - l0).abs() / l0);
    }
    assert!(worst < 1e-9, "momentum drift {worst:e}");
    let mean_speed = (d.outputs().pinion_phi - phi0) / d.time() / (2.0 * std::f64::consts::PI);
    assert!((mean_speed - 30.0).abs() < 1e-6 * 30.0, "{mean_speed}");
    assert!(d.stats().events > 200, "breakpoints must have been crossed");
}

#[test]
fn changing_the_mesh_damping_in_place_equals_a_rebuilt_model() {
    let params = DynamicsParams::default();
    let mut a = scenario(SyntheticStiffness::pitted(0.3), params, 0.0);
    for _ in 0..777 {
        a.advance(1.0 / FS).unwrap();
    }
    let (before, stats) = (a.state(), a.stats());
    a.set_mesh_damping_ratio(0.15).unwrap();
    // The reference: a model built with the new ratio, restored to the same state.
    let mut b = scenario(
        SyntheticStiffness::pitted(0.3),
        DynamicsParams {
            mesh_damping_ratio: 0.15,
            ..params
        },
        1.0,
    );
    b.set_state(&before);
    assert_eq!(a.mesh_damping(), b.mesh_damping());
    assert!(
        a.mesh_damping()
            > 2.0 * scenario(SyntheticStiffness::pitted(0.3), params, 0.0).mesh_damping()
    );
    for _ in 0..2000 {
        a.advance(1.0 / FS).unwrap();
        b.advance(1.0 / FS).unwrap();
    }
    assert!(a.stats().taylor_steps > stats.taylor_steps + 1000);
    assert_eq!(state_bits(&a.state()), state_bits(&b.state()));
    // Bad ratios are refused and change nothing.
    let kept = a.state();
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            a.set_mesh_damping_ratio(bad),
            Err(DynamicsError::InvalidParameter {
                name: "mesh.damping_ratio",
                ..
            })
        ));
    }
    assert_eq!(a.state(), kept);
    assert_eq!(a.mesh_damping(), b.mesh_damping());
}

#[test]
fn a_corrupt_clock_in_a_snapshot_is_refused_before_any_work() {
    let mut d = scenario(
        SyntheticStiffness::pitted(0.3),
        DynamicsParams::default(),
        0.0,
    );
    for _ in 0..100 {
        d.advance(1.0 / FS).unwrap();
    }
    let good = d.state();
    type Corruption = fn(&mut DynamicsState);
    let corrupt: [(&str, Corruption); 14] = [
        ("time NaN", |s| s.time = f64::NAN),
        ("residual NaN", |s| s.time_residual = f64::INFINITY),
        // A residual is below half an ulp of the time; a huge one puts the target anywhere.
        ("residual huge", |s| s.time_residual = 1.18e195),
        ("residual over an ulp", |s| {
            s.time_residual = 4.0 * f64::EPSILON * s.time
        }),
        // The step no longer moves a time this large: the grid would stand still.
        ("time beyond the step's resolution", |s| {
            s.time = -4.16e160;
            s.grid_anchor_time = s.time - s.grid_steps * s.grid_step;
        }),
        ("anchor NaN", |s| s.grid_anchor_time = f64::NAN),
        ("grid step zero", |s| s.grid_step = 0.0),
        ("grid step negative", |s| s.grid_step = -1e-5),
        ("grid step NaN", |s| s.grid_step = f64::NAN),
        ("grid far behind", |s| s.grid_anchor_time = -1e6),
        ("grid two steps behind", |s| s.grid_steps -= 2.0),
        ("grid a step ahead", |s| s.grid_steps += 1.0),
        ("grid step of another model", |s| {
            s.grid_steps *= 2.0;
            s.grid_step /= 2.0;
        }),
        ("step count at the integer limit", |s| {
            // 2⁶⁰: held exactly by both the f64 and the model's count.
            s.grid_steps = (1u64 << 60) as f64;
            s.grid_anchor_time = s.time - s.grid_steps * s.grid_step;
        }),
    ];
    for (what, corrupt) in corrupt {
        let mut s = good;
        corrupt(&mut s);
        d.set_state(&s);
        let stats = d.stats();
        let err = d.advance(1.0 / FS).unwrap_err();
        assert!(
            matches!(err, DynamicsError::InvalidClock { .. }),
            "{what}: {err}"
        );
        assert!(!err.to_string().contains("  "), "{err}");
        // Refused before any work, and nothing changed.
        assert_eq!(d.stats(), stats, "{what}");
        assert_eq!(state_bits(&d.state()), state_bits(&s));
    }
    d.set_state(&good);
    d.advance(1.0 / FS).unwrap();
}

#[test]
fn snapshot_round_trip_continues_bit_identically() {
    let mut a = scenario(
        SyntheticStiffness::pitted(0.3),
        DynamicsParams::default(),
        0.0,
    );
    for _ in 0..777 {
        a.advance(1.0 / FS).unwrap();
    }
    let snap = DynamicsState::from_array(&a.state().to_array());
    assert_eq!(snap, a.state());
    // A model initialised elsewhere must forget all of that when the snapshot is restored.
    let mut c = scenario(
        SyntheticStiffness::pitted(0.3),
        DynamicsParams::default(),
        2.0,
    );
    c.set_state(&snap);
    for _ in 0..1000 {
        a.advance(1.0 / FS).unwrap();
        c.advance(1.0 / FS).unwrap();
    }
    assert_eq!(state_bits(&a.state()), state_bits(&c.state()));
    assert_eq!(a.outputs(), c.outputs());
}

#[test]
fn bad_steps_and_parameters_are_typed_errors() {
    let mut d = scenario(
        SyntheticStiffness::healthy(),
        DynamicsParams::default(),
        0.0,
    );
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(d.advance(h), Err(DynamicsError::InvalidStep(_))));
    }
    let bad = DynamicsParams {
        pinion_mass: -1.0,
        ..DynamicsParams::default()
    };
    let err = GearDynamics::new(geometry(), SyntheticStiffness::healthy(), 3e8, bad).unwrap_err();
    assert!(matches!(
        err,
        DynamicsError::InvalidParameter {
            name: "pinion.mass",
            ..
        }
    ));
    let bad = DynamicsParams {
        max_step: f64::NAN,
        ..DynamicsParams::default()
    };
    let err = GearDynamics::new(geometry(), SyntheticStiffness::healthy(), 3e8, bad).unwrap_err();
    assert!(matches!(
        err,
        DynamicsError::InvalidParameter {
            name: "solver.max_step",
            ..
        }
    ));
    let err = GearDynamics::new(
        geometry(),
        SyntheticStiffness::healthy(),
        0.0,
        DynamicsParams::default(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        DynamicsError::InvalidParameter {
            name: "healthy_mean_stiffness",
            ..
        }
    ));
    assert!(matches!(
        d.set_torques(f64::NAN, 0.0),
        Err(DynamicsError::InvalidParameter {
            name: "pinion.tau",
            ..
        })
    ));
}

#[test]
fn a_diverging_step_is_reported_and_leaves_the_state_untouched() {
    let mut d = scenario(
        SyntheticStiffness::healthy(),
        DynamicsParams::default(),
        0.0,
    );
    d.advance(1.0 / FS).unwrap();
    d.set_torques(1e308, -1e308).unwrap();
    let before = d.state();
    assert!(matches!(
        d.advance(1e-3),
        Err(DynamicsError::NonFinite { .. })
    ));
    assert_eq!(d.state(), before);
}
