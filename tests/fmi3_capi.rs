//! The gear FMU's FMI 3.0 interface in-process: sample blocks equal to an FMI 2.0 run stepped
//! at the sample rate bit for bit, the grid rule for other step lengths, the structural
//! parameters and their refusals, NULLs, wrong nValues and value references, FMU states, the
//! sampling warning (the misuse table of every function in every state is
//! `tests/fmi3_misuse.rs`). In-process, or on the binary `$PGP_CDYLIB_FMI3` names.

mod fmi3_support;
#[path = "../fmi-glue/tests/support/mod.rs"]
mod support;

use fmi_glue::fmi3::{FMI3_FUNCTIONS, State3};
use fmi_glue::guid;
use fmi3_support::{ERROR, OK, Slave3, WARNING, vr3};
use pitted_gear_pair::fmu::{DEFAULT_BLOCK_LENGTH, DEFAULT_SAMPLE_RATE, GearFmu, vr};
use support::host::Slave;

const ARRAYS: [(&str, &str); 5] = [
    ("block.sensor.a_y", "sensor.a_y"),
    ("block.mesh.force", "mesh.force"),
    ("block.mesh.stiffness", "mesh.stiffness"),
    ("block.mesh.dte", "mesh.dte"),
    ("block.pinion.w", "pinion.w"),
];

const SEVERE: i32 = 3;

/// A call that must be refused, naming a structural parameter.
type BadCall = Box<dyn Fn(&Slave3) -> i32>;

/// The FMI 2.0 FMU stepped `n` times at `h`: per array, the scalar after each step.
fn fmi2_samples(n: usize, h: f64) -> Vec<Vec<f64>> {
    let s = Slave::new(
        api_in_process!(pitted_gear_pair::fmu),
        &guid::<GearFmu>(),
        false,
    );
    assert_eq!(s.set_integer(vr("pitting.level"), SEVERE), OK);
    assert_eq!(s.initialize(), OK);
    let vrs: Vec<u32> = ARRAYS.iter().map(|(_, scalar)| vr(scalar)).collect();
    let mut out = vec![Vec::with_capacity(n); ARRAYS.len()];
    for i in 0..n {
        assert_eq!(s.step(i as f64 * h, h), OK);
        for (col, x) in out.iter_mut().zip(s.reals(&vrs)) {
            col.push(x);
        }
    }
    out
}

fn severe_slave() -> Slave3 {
    let s = Slave3::new();
    assert_eq!(s.set_int32(vr3("pitting.level"), SEVERE), OK);
    s
}

fn blocks(s: &Slave3, n: usize) -> Vec<Vec<f64>> {
    let vrs: Vec<u32> = ARRAYS.iter().map(|(a, _)| vr3(a)).collect();
    // All five arrays in one call: nValues is the sum of their sizes, row-major, concatenated.
    let all = s.get_float64(&vrs, ARRAYS.len() * n).unwrap();
    all.chunks(n).map(<[f64]>::to_vec).collect()
}

#[test]
fn each_block_sample_equals_the_fmi2_run_stepped_at_the_sample_rate_bit_for_bit() {
    let n = DEFAULT_BLOCK_LENGTH as usize;
    let blocks_count = 4;
    let h = 1.0 / DEFAULT_SAMPLE_RATE;
    let reference = fmi2_samples(n * blocks_count, h);
    let s = severe_slave();
    assert_eq!(s.initialize(), OK);
    let block = n as f64 / DEFAULT_SAMPLE_RATE;
    for b in 0..blocks_count {
        assert_eq!(s.step(b as f64 * block, block).0, OK);
        assert_eq!(s.int32("block.count"), n as i32);
        for ((name, scalar), (got, want)) in ARRAYS.iter().zip(blocks(&s, n).iter().zip(&reference))
        {
            for j in 0..n {
                let w = want[b * n + j];
                assert_eq!(
                    got[j].to_bits(),
                    w.to_bits(),
                    "{name}[{j}] of block {b} = {} but FMI 2.0 {scalar} = {w}",
                    got[j]
                );
            }
        }
        // The scalars are the last sample's.
        for ((_, scalar), want) in ARRAYS.iter().zip(&reference) {
            assert_eq!(
                s.real(scalar).to_bits(),
                want[(b + 1) * n - 1].to_bits(),
                "{scalar}"
            );
        }
    }
    assert_eq!(s.real("time"), blocks_count as f64 * block);
}

#[test]
fn steps_of_other_lengths_take_the_grid_points_inside_them() {
    let s = Slave3::new();
    let (b, c, d) = s.configure(8, 1000.0);
    assert_eq!((b, c, d), (OK, OK, OK));
    assert_eq!(s.initialize(), OK);
    // Steps of 1.5 periods: grid points 1 | 2,3 | 4 | 5,6 …
    let h = 1.5e-3;
    let mut counts = Vec::new();
    for i in 0..6 {
        assert_eq!(s.step(i as f64 * h, h).0, OK);
        counts.push(s.int32("block.count"));
        let a = s.get_float64(&[vr3("block.pinion.w")], 8).unwrap();
        let valid = counts[i] as usize;
        assert!(a[..valid].iter().all(|x| x.is_finite()), "{a:?}");
        assert!(a[valid..].iter().all(|x| x.is_nan()), "{a:?}");
    }
    assert_eq!(counts, [1, 2, 1, 2, 1, 2]);
    // A step shorter than a period may hold none.
    let t = 6.0 * h;
    assert_eq!(s.step(t, 0.4e-3).0, OK);
    assert_eq!(s.int32("block.count"), 0);
    // A step of exactly N periods fills the block; N + 1 is refused, naming both parameters,
    // before the time moves.
    let t = t + 0.4e-3;
    assert_eq!(s.step(t, 8e-3).0, OK);
    assert_eq!(s.int32("block.count"), 8);
    s.take_log();
    let t = t + 8e-3;
    assert_eq!(s.step(t, 9e-3).0, ERROR);
    let log = s.take_log().join("\n");
    assert!(
        log.contains("block.length = 8") && log.contains("block.sample_rate = 1000"),
        "{log}"
    );
    assert_eq!(s.state(), State3::Terminated);
    assert_eq!(s.real("time"), t);
    // Usable again after a reset.
    assert_eq!(s.reset(), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01).0, OK);
    assert_eq!(s.int32("block.count"), DEFAULT_BLOCK_LENGTH as i32);
}

#[test]
fn structural_parameters_resize_the_arrays_and_bad_values_are_refused_by_name() {
    let s = Slave3::new();
    assert_eq!(s.configure(256, 25_600.0), (OK, OK, OK));
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01).0, OK);
    assert_eq!(s.int32("block.count"), 256);
    assert!(s.get_float64(&[vr3("block.sensor.a_y")], 256).is_ok());
    assert_eq!(s.get_float64(&[vr3("block.sensor.a_y")], 512), Err(ERROR));
    assert!(s.log_contains("nValues = 512"));

    let cases: [(&str, BadCall); 8] = [
        (
            "block.length",
            Box::new(|s| s.set_uint64(vr3("block.length"), 0)),
        ),
        (
            "block.length",
            Box::new(|s| s.set_uint64(vr3("block.length"), 65_537)),
        ),
        // Not an integer: block.length is UInt64, so a Float64 is refused by type.
        (
            "block.length",
            Box::new(|s| s.set_float64(&[vr3("block.length")], &[512.5])),
        ),
        (
            "block.sample_rate",
            Box::new(|s| s.set_float64(&[vr3("block.sample_rate")], &[0.0])),
        ),
        (
            "block.sample_rate",
            Box::new(|s| s.set_float64(&[vr3("block.sample_rate")], &[-5.0])),
        ),
        (
            "block.sample_rate",
            Box::new(|s| s.set_float64(&[vr3("block.sample_rate")], &[f64::NAN])),
        ),
        (
            "block.sample_rate",
            Box::new(|s| s.set_float64(&[vr3("block.sample_rate")], &[f64::INFINITY])),
        ),
        // Outside Configuration Mode.
        (
            "block.length",
            Box::new(|s| {
                s.exit_configuration();
                s.set_uint64(vr3("block.length"), 128)
            }),
        ),
    ];
    for (param, bad) in &cases {
        let s = Slave3::new();
        assert_eq!(s.enter_configuration(), OK);
        s.take_log();
        assert_eq!(bad(&s), ERROR, "{param}");
        let log = s.take_log().join("\n");
        assert!(log.contains(param), "{param} not named in: {log}");
        assert_eq!(s.state(), State3::Terminated);
        assert_eq!(s.reset(), OK);
        assert_eq!(s.initialize(), OK);
        assert_eq!(s.step(0.0, 0.01).0, OK, "usable after reset");
        assert_eq!(s.int32("block.count"), DEFAULT_BLOCK_LENGTH as i32);
    }
    // Reconfiguration in Step Mode is refused with the reason.
    let s = Slave3::new();
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.enter_configuration(), ERROR);
    assert!(s.log_contains("Reconfiguration Mode is not available"));
}

#[test]
fn wrong_value_references_types_counts_and_nulls_are_errors() {
    let s = Slave3::new();
    assert_eq!(s.initialize(), OK);
    let check = |status: i32, needle: &str| {
        assert_eq!(status, ERROR, "{needle}");
        assert!(
            s.log_contains(needle),
            "`{needle}` not logged: {:?}",
            s.take_log()
        );
        assert_eq!(s.reset(), OK);
        assert_eq!(s.initialize(), OK);
    };
    check(
        s.get_float64(&[9999], 1).unwrap_err(),
        "unknown value reference 9999",
    );
    check(
        s.get_float64(&[vr3("block.count")], 1).unwrap_err(),
        "is Int32, not Float64",
    );
    check(
        s.get_float64(&[vr3("pinion.w")], 2).unwrap_err(),
        "nValues = 2",
    );
    check(
        s.get_float64(&[vr3("block.mesh.dte")], 1).unwrap_err(),
        "hold 512 value",
    );
    check(
        s.set_float64(&[vr3("time")], &[1.0]),
        "independent variable",
    );
    check(s.set_float64(&[vr3("pinion.w")], &[1.0]), "not settable");
    let mut x = 0.0;
    check(
        unsafe { (s.api.fmi3GetFloat64)(s.c, std::ptr::null(), 1, &mut x, 1) },
        "valueReferences is NULL",
    );
    let v = vr3("pinion.w");
    check(
        unsafe { (s.api.fmi3GetFloat64)(s.c, &v, 1, std::ptr::null_mut(), 1) },
        "values is NULL",
    );
    check(
        unsafe {
            (s.api.fmi3DoStep)(
                s.c,
                0.0,
                0.01,
                0,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            )
        },
        "eventHandlingNeeded is NULL",
    );
    // n == 0 touches no pointer.
    assert_eq!(
        unsafe { (s.api.fmi3GetFloat64)(s.c, std::ptr::null(), 0, std::ptr::null_mut(), 0) },
        OK
    );
    assert_eq!(
        unsafe { (s.api.fmi3GetFloat64)(std::ptr::null_mut(), &v, 1, &mut x, 1) },
        ERROR
    );
    // A type the model has no variable of.
    let mut x32 = 0.0f32;
    let status = unsafe { (s.api.fmi3GetFloat32)(s.c, &v, 1, &mut x32, 1) };
    check(status, "is Float64, not Float32");
    // A wrong instantiation token is refused with the reason.
    let log = Slave3::try_new("{not-the-token}").err().unwrap().join("\n");
    assert!(log.contains("does not match"), "{log}");
}

#[test]
fn the_75_function_names_are_distinct() {
    assert_eq!(FMI3_FUNCTIONS.len(), 75);
    let mut unique = FMI3_FUNCTIONS.to_vec();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), 75);
}

#[test]
fn an_fmu_state_restores_blocks_grid_and_dynamics_even_after_an_error() {
    let s = severe_slave();
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01).0, OK);
    let blob = s.serialize();
    assert_eq!(s.step(0.01, 0.01).0, OK);
    let first = blocks(&s, 512);
    // An error (a step from the wrong time) ends in Terminated; the state brings Step Mode back.
    assert_eq!(s.step(5.0, 0.01).0, ERROR);
    assert_eq!(s.state(), State3::Terminated);
    assert_eq!(s.restore(&blob), OK);
    assert_eq!(s.state(), State3::StepMode);
    assert_eq!(s.real("time"), 0.01);
    assert_eq!(s.step(0.01, 0.01).0, OK);
    let again = blocks(&s, 512);
    for (a, b) in first.iter().flatten().zip(again.iter().flatten()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    // A corrupted blob is refused and names the reason.
    let mut bad = blob.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 1;
    assert_eq!(s.restore(&bad), ERROR);
    assert!(s.log_contains("checksum"));
}

#[test]
fn a_state_taken_in_configuration_mode_with_a_new_length_restores() {
    let s = Slave3::new();
    assert_eq!(s.enter_configuration(), OK);
    assert_eq!(s.set_uint64(vr3("block.length"), 64), OK);
    let blob = s.serialize();
    assert_eq!(s.exit_configuration(), OK);
    assert_eq!(s.restore(&blob), OK);
    assert_eq!(s.state(), State3::ConfigurationMode);
    assert_eq!(s.exit_configuration(), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 64.0 / DEFAULT_SAMPLE_RATE).0, OK);
    assert_eq!(s.int32("block.count"), 64);
    assert!(s.get_float64(&[vr3("block.mesh.force")], 64).is_ok());
}

/// The warnings of one instance's log, as (status, category, message).
fn warnings(s: &Slave3) -> Vec<(i32, String, String)> {
    s.take_lines()
        .into_iter()
        .filter(|l| l.status == WARNING)
        .map(|l| (l.status, l.category, l.message))
        .collect()
}

#[test]
fn a_coarse_scalar_step_warns_once_per_initialization_pointing_at_the_blocks() {
    // Logging off: the warning is about the set-up and goes out anyway.
    let s = Slave3::new();
    assert_eq!(s.initialize(), OK);
    let block = DEFAULT_BLOCK_LENGTH as f64 / DEFAULT_SAMPLE_RATE;
    s.take_lines();
    assert_eq!(s.step(0.0, block).0, OK, "a warning does not fail the step");
    let w = warnings(&s);
    assert_eq!(w.len(), 1, "{w:?}");
    let (status, category, message) = &w[0];
    assert_eq!((*status, category.as_str()), (WARNING, "logStatusWarning"));
    for part in [
        "fmi3DoStep: the communication step 0.01 s samples the scalar sensor.a_y at 100 Hz",
        "Nyquist frequency 50 Hz lies below sensor.cutoff = 8000 Hz",
        "Read block.sensor.a_y, which holds every sample at block.sample_rate = 51200 Hz",
        "step at most 0.0000625 s",
    ] {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
    assert!(!message.contains("block.sample_rate samples"), "{message}");
    // Once: the next steps say nothing.
    for k in 1..4 {
        assert_eq!(s.step(k as f64 * block, block).0, OK);
    }
    assert_eq!(warnings(&s), []);
    // A new initialization asks again.
    assert_eq!(s.reset(), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, block).0, OK);
    assert_eq!(warnings(&s).len(), 1);
}

#[test]
fn a_block_rate_below_twice_the_cutoff_warns_naming_the_structural_parameter() {
    let fine = 1.0 / 51_200.0;
    // Default blocks at a fine step: no warning at all.
    let s = Slave3::new();
    assert_eq!(s.initialize(), OK);
    s.take_lines();
    for k in 0..3 {
        assert_eq!(s.step(k as f64 * fine, fine).0, OK);
    }
    assert_eq!(warnings(&s), []);
    // 10 kHz blocks (Nyquist 5 kHz < 8 kHz) at the same fine step: only the blocks alias.
    let s = Slave3::new();
    assert_eq!(s.configure(64, 10_000.0), (OK, OK, OK));
    assert_eq!(s.initialize(), OK);
    s.take_lines();
    for k in 0..3 {
        assert_eq!(s.step(k as f64 * fine, fine).0, OK);
    }
    let w = warnings(&s);
    assert_eq!(w.len(), 1, "{w:?}");
    let (_, category, message) = &w[0];
    assert_eq!(category, "logStatusWarning");
    for part in [
        "fmi3DoStep: block.sample_rate samples block.sensor.a_y at 10000 Hz",
        "Nyquist frequency 5000 Hz lies below sensor.cutoff = 8000 Hz",
        "Set block.sample_rate to at least 16000 Hz",
    ] {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
    assert!(!message.contains("scalar"), "{message}");
    // Both coarse: one message naming both.
    let s = Slave3::new();
    assert_eq!(s.configure(64, 10_000.0), (OK, OK, OK));
    assert_eq!(s.initialize(), OK);
    s.take_lines();
    assert_eq!(s.step(0.0, 64.0 / 10_000.0).0, OK);
    let w = warnings(&s);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].2.contains("block.sample_rate samples")
            && w[0]
                .2
                .contains("Also, the communication step 0.0064 s samples the scalar"),
        "{}",
        w[0].2
    );
    // A cutoff below half the block rate and the step's rate silences it.
    let s = Slave3::new();
    assert_eq!(s.configure(64, 10_000.0), (OK, OK, OK));
    assert_eq!(s.set_float64(&[vr3("sensor.cutoff")], &[4000.0]), OK);
    assert_eq!(s.initialize(), OK);
    s.take_lines();
    assert_eq!(s.step(0.0, 1e-4).0, OK);
    assert_eq!(warnings(&s), []);
}

#[test]
fn the_functions_driven_are_the_named_binarys_when_pgp_cdylib_fmi3_is_set() {
    let api = fmi3_support::api3();
    let own = fmi3_support::Api3::in_process();
    let shipped = fmi3_support::driving_shipped_binary();
    // Every function pointer, from the library or from this test binary, never a mixture.
    assert_eq!(
        api.fmi3DoStep as usize != own.fmi3DoStep as usize,
        shipped,
        "fmi3DoStep"
    );
    assert_eq!(
        api.fmi3GetVersion as usize != own.fmi3GetVersion as usize,
        shipped,
        "fmi3GetVersion"
    );
}
