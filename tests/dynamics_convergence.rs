//! Order of the split integrator on the real pitted TVMS, and independence of the result from
//! the communication steps.
mod dynamics_common;

use dynamics_common::*;
use pitted_gear_pair::dynamics::{DynamicsParams, GearDynamics, Integrator, RungeKutta};
use pitted_gear_pair::pitting::PittingLevel;
use pitted_gear_pair::tvms::MeshStiffnessTable;

const FS: f64 = 51_200.0;
const LEVEL: PittingLevel = PittingLevel::Severe;

type Model = GearDynamics<MeshStiffnessTable>;

fn model(params: DynamicsParams) -> Model {
    let healthy_mean = table(PittingLevel::Healthy).mean_stiffness();
    paper_scenario(LEVEL, healthy_mean, params)
}

/// The compared quantities: the 8 mechanical states and the accelerometer signal.
fn observed(d: &Model) -> [f64; 9] {
    let s = d.state();
    [
        s.pinion_phi,
        s.pinion_w,
        s.gear_phi,
        s.gear_w,
        s.pinion_y,
        s.pinion_v_y,
        s.gear_y,
        s.gear_v_y,
        d.outputs().sensor_a_y,
    ]
}

/// Runs to `t_end` with communication steps drawn cyclically from `pattern` (the last one
/// shortened to land on `t_end`); returns the final observation and each quantity's largest
/// magnitude over the run.
fn run(
    params: DynamicsParams,
    pattern: &[f64],
    t_end: f64,
    fixed_inputs: bool,
) -> ([f64; 9], [f64; 9]) {
    let mut d = model(params);
    let (t1, t2) = (PINION_TORQUE, balanced_gear_torque(PINION_TORQUE));
    let mut scale = [0.0f64; 9];
    let mut i = 0;
    while d.time() < t_end {
        let h = pattern[i % pattern.len()].min(t_end - d.time());
        if fixed_inputs {
            // What an FMU master does: set the (unchanged) inputs before every step.
            d.set_torques(t1, t2).unwrap();
        }
        d.advance(h).unwrap();
        for (s, v) in scale.iter_mut().zip(observed(&d)) {
            *s = s.max(v.abs());
        }
        i += 1;
    }
    assert_eq!(d.time(), t_end);
    (observed(&d), scale)
}

fn worst_relative(a: &[f64; 9], b: &[f64; 9], scale: &[f64; 9]) -> f64 {
    (0..9)
        .map(|k| (a[k] - b[k]).abs() / scale[k])
        .fold(0.0, f64::max)
}

/// Largest difference over a run sampled at FS, per quantity relative to its largest
/// magnitude, between models at internal steps `h` and `h/2` and a reference at `h/8`.
fn errors_over_run(config: DynamicsParams, t_end: f64) -> (f64, f64) {
    let h = config.max_step;
    let with = |max_step| model(DynamicsParams { max_step, ..config });
    let (mut reference, mut coarse, mut half) = (with(h / 8.0), with(h), with(h / 2.0));
    let mut scale = [0.0f64; 9];
    let (mut e1, mut e2) = ([0.0f64; 9], [0.0f64; 9]);
    for _ in 0..(t_end * FS).round() as usize {
        for m in [&mut reference, &mut coarse, &mut half] {
            m.advance(1.0 / FS).unwrap();
        }
        let (r, c, hh) = (observed(&reference), observed(&coarse), observed(&half));
        for k in 0..9 {
            scale[k] = scale[k].max(r[k].abs());
            e1[k] = e1[k].max((c[k] - r[k]).abs());
            e2[k] = e2[k].max((hh[k] - r[k]).abs());
        }
    }
    let worst = |e: [f64; 9]| (0..9).map(|k| e[k] / scale[k]).fold(0.0, f64::max);
    (worst(e1), worst(e2))
}

#[test]
fn halving_the_internal_step_cuts_the_error_at_least_tenfold_on_the_pitted_tvms() {
    // At the defaults the Taylor error (1.5e-8) is within a few times of the rounding floor
    // of the unreduced angles (~3e-9 over this run), where no halving can show an order; so
    // its order is shown at twice the internal step with Taylor steps as long (h·|λ| = 2.7,
    // error ~8e-5), and its default error must stay far below the Runge–Kutta methods'.
    let defaults = DynamicsParams::default();
    let configs = [
        DynamicsParams {
            max_step: 2.0 * defaults.max_step,
            taylor_h_omega: 2.0 * defaults.taylor_h_omega,
            ..defaults
        },
        DynamicsParams {
            integrator: Integrator::RungeKutta,
            method: RungeKutta::Classic4,
            ..defaults
        },
        DynamicsParams {
            integrator: Integrator::RungeKutta,
            method: RungeKutta::Butcher6,
            ..defaults
        },
    ];
    for config in configs {
        // 0.04 s: the pitted tooth (and its pit edges) meshes twice, 44 entries/exits.
        let (e1, e2) = errors_over_run(config, 0.04);
        let (integrator, method, h) = (config.integrator, config.method, config.max_step);
        println!(
            "{integrator:?}/{method:?}: error at h = {h:e}: {e1:.2e}, at h/2: {e2:.2e}, \
             ratio {:.1}",
            e1 / e2
        );
        assert!(
            e1 / e2 >= 10.0,
            "{integrator:?}/{method:?}: {e1:e} / {e2:e}"
        );
    }
    let (taylor, _) = errors_over_run(defaults, 0.04);
    println!("TaylorSeries at the defaults: error {taylor:.2e}");
    assert!(taylor < 1e-7, "Taylor error {taylor:e}");
}

#[test]
fn the_state_at_a_time_does_not_depend_on_the_communication_steps() {
    let params = DynamicsParams::default();
    let t_end = 0.1;
    // Irregular steps between 1 µs and 2 ms from a fixed linear congruential sequence.
    let mut seed: u64 = 12345;
    let irregular: Vec<f64> = (0..97)
        .map(|_| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            1e-6 + 2e-3 * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect();
    let (a, scale) = run(params, &[1e-3], t_end, false);
    let (b, _) = run(params, &[1.0 / FS], t_end, true);
    let (c, _) = run(params, &irregular, t_end, false);
    let fine = DynamicsParams {
        max_step: params.max_step / 4.0,
        ..params
    };
    let (b_fine, _) = run(fine, &[1.0 / FS], t_end, false);
    let method_error = worst_relative(&b, &b_fine, &scale);
    let differences = [
        worst_relative(&a, &b, &scale),
        worst_relative(&a, &c, &scale),
        worst_relative(&b, &c, &scale),
    ];
    println!("method error {method_error:.2e}, pattern differences {differences:?}");
    assert!(method_error > 0.0 && method_error < 1e-4);
    for d in differences {
        assert!(d < method_error && d < 1e-7, "{d:e} vs {method_error:e}");
    }
}
