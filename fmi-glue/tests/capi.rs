//! The glue's C API exercised in-process through the exported symbols of a test model.

mod oscillator;
mod support;

use std::ffi::{CString, c_char};

use fmi_glue::{Model, State, guid};
use oscillator::{Oscillator, vr};
use support::host::{self, Api, DISCARD, ERROR, FATAL, OK, Slave};

mod exports {
    fmi_glue::export_fmi2!(crate::oscillator::Oscillator);
}

fn api() -> Api {
    api_in_process!(exports)
}

fn slave() -> Slave {
    Slave::new(api(), &guid::<Oscillator>(), false)
}

fn force(c: host::C, k: usize) {
    unsafe { fmi_glue::capi::force_state::<Oscillator>(c, State::ALL[k]) }
}

#[test]
fn every_function_in_every_state_follows_the_spec_table() {
    let fail_step = |s: &Slave| {
        // A force of 1e300 N overflows the state within one step: a real discarded step.
        assert_eq!(s.set_real(vr::FORCE, 1e300), OK);
        assert_eq!(s.step(0.0, 1.0), DISCARD);
    };
    host::check_state_machine(api(), &guid::<Oscillator>(), &force, Some(&fail_step));
}

#[test]
fn glue_masks_match_the_transcribed_spec_table() {
    for (f, (name, row)) in fmi_glue::Function::ALL.iter().zip(host::SPEC_TABLE) {
        assert_eq!(f.name(), name);
        for (k, mark) in row.chars().enumerate() {
            assert_eq!(
                f.allowed_in(State::ALL[k]),
                mark == 'x',
                "{name} column {k}"
            );
        }
    }
}

#[test]
fn the_resource_location_is_decoded() {
    let s = slave();
    let inst = unsafe { fmi_glue::capi::instance_of::<Oscillator>(s.c) };
    assert_eq!(
        inst.resource_dir(),
        Some(std::path::Path::new("/tmp/some dir/resources"))
    );
}

#[test]
fn platform_and_version() {
    let a = api();
    let s = |p: *const c_char| {
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_str()
            .unwrap()
            .to_owned()
    };
    assert_eq!(s(unsafe { (a.get_types_platform)() }), "default");
    assert_eq!(s(unsafe { (a.get_version)() }), "2.0");
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_reason() {
    let a = api();
    let g = guid::<Oscillator>();
    let refused = |name: &str, guid: &str| Slave::try_new(a, name, guid, false).err().unwrap();
    let log = refused("x", "{00000000-0000-0000-0000-000000000000}");
    assert!(log[0].message.contains("does not match"), "{log:?}");
    assert_eq!(log[0].status, ERROR);
    assert_eq!(log[0].format, "%s");
    let log = refused("", &g);
    assert!(log[0].message.contains("instanceName"));
    // Model exchange requested.
    let sink = host::LogSink::default();
    let cb = host::callbacks(&sink);
    let cg = CString::new(g.clone()).unwrap();
    let c = unsafe { (a.instantiate)(c"me".as_ptr(), 0, cg.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(c.is_null());
    assert!(sink.contains("fmuType = 0"));
    // NULL callbacks, NULL GUID.
    let c = unsafe {
        (a.instantiate)(
            c"x".as_ptr(),
            1,
            cg.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    let c = unsafe {
        (a.instantiate)(
            c"x".as_ptr(),
            1,
            std::ptr::null(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(sink.contains("fmuGUID is NULL"));
}

#[test]
fn null_component_gives_error_everywhere() {
    let a = api();
    let n = std::ptr::null_mut();
    unsafe {
        assert_eq!((a.do_step)(n, 0.0, 1.0, 0), ERROR);
        assert_eq!(
            (a.get_real)(n, std::ptr::null(), 0, std::ptr::null_mut()),
            ERROR
        );
        assert_eq!(
            (a.set_real)(n, std::ptr::null(), 0, std::ptr::null()),
            ERROR
        );
        assert_eq!((a.exit_initialization_mode)(n), ERROR);
        assert_eq!((a.reset)(n), ERROR);
        assert_eq!((a.set_debug_logging)(n, 1, 0, std::ptr::null()), ERROR);
        assert_eq!((a.get_fmu_state)(n, std::ptr::null_mut()), ERROR);
        assert_eq!((a.get_status)(n, 0, std::ptr::null_mut()), ERROR);
        (a.free_instance)(n); // no-op
    }
}

#[test]
fn bad_arguments_name_the_culprit() {
    let s = slave();
    let a = s.api;
    assert_eq!(s.initialize(), OK);
    // NULL arrays with n > 0.
    let mut x = 0.0;
    assert_eq!(
        unsafe { (a.get_real)(s.c, std::ptr::null(), 1, &mut x) },
        ERROR
    );
    assert!(s.log_contains("vr is NULL but nvr = 1"));
    let s = slave();
    assert_eq!(
        unsafe { (a.set_real)(s.c, &vr::FORCE, 1, std::ptr::null()) },
        ERROR
    );
    assert!(s.log_contains("value is NULL"));
    // Unknown vr, wrong type, not settable, non-finite, out of bounds, bad enum item.
    type Case<'a> = (&'a dyn Fn(&Slave) -> i32, &'a str);
    let cases: [Case; 8] = [
        (&|s| s.set_real(999, 1.0), "unknown value reference 999"),
        (
            &|s| s.set_real(vr::SUBSTEPS, 1.0),
            "`substeps` (vr 7) is Integer, not Real",
        ),
        (&|s| s.set_real(vr::X, 1.0), "`x` (vr 1) is not settable"),
        (
            &|s| s.set_real(vr::FORCE, f64::NAN),
            "NaN for `F` (vr 0) is not finite",
        ),
        (
            &|s| s.set_real(vr::MASS, f64::INFINITY),
            "inf for `m` (vr 3) is not finite",
        ),
        (&|s| s.set_real(vr::MASS, -1.0), "below its min 0"),
        (&|s| s.set_integer(vr::SUBSTEPS, 5000), "above its max 1000"),
        (&|s| s.set_integer(vr::MODE, 7), "not an item of Mode"),
    ];
    for (f, needle) in cases {
        let s = slave();
        assert_eq!(f(&s), ERROR, "{needle}");
        assert!(s.log_contains(needle), "{needle}: {:?}", s.sink.take());
        // An error puts the instance in the error state: only a reset gets it going again.
        assert_eq!(s.setup(0.0, None), ERROR);
        assert_eq!(unsafe { (a.reset)(s.c) }, OK);
        assert_eq!(s.initialize(), OK);
    }
    // A rejected multi-element call changes nothing.
    let s = slave();
    let vrs = [vr::FORCE, vr::X];
    let xs = [5.0, 1.0];
    assert_eq!(
        unsafe { (a.set_real)(s.c, vrs.as_ptr(), 2, xs.as_ptr()) },
        ERROR
    );
    assert_eq!(
        unsafe { fmi_glue::capi::model_of::<Oscillator>(s.c) }.force,
        1.0
    );
}

#[test]
fn set_rules_follow_the_state() {
    let s = slave();
    // Instantiated: parameters and inputs.
    assert_eq!(s.set_real(vr::MASS, 3.0), OK);
    assert_eq!(s.set_real(vr::FORCE, 2.0), OK);
    assert_eq!(s.initialize(), OK);
    // stepComplete: inputs and tunable parameters only.
    assert_eq!(s.set_real(vr::FORCE, 3.0), OK);
    assert_eq!(s.set_real(vr::STIFFNESS, 60.0), OK);
    assert_eq!(s.set_real(vr::MASS, 4.0), ERROR);
    assert!(s.log_contains("`m` (vr 3, fixed parameter) cannot be set in state stepComplete"));
}

#[test]
fn exit_initialization_reports_the_bad_parameter() {
    let s = slave();
    assert_eq!(s.set_real(vr::MASS, 0.0), OK);
    assert_eq!(s.initialize(), ERROR);
    assert!(s.log_contains("fmi2ExitInitializationMode: parameter `m` = 0 must be > 0"));
}

#[test]
fn strings_enums_booleans_round_trip() {
    let s = slave();
    assert_eq!(s.setup(0.0, None), OK);
    assert_eq!(unsafe { (s.api.enter_initialization_mode)(s.c) }, OK);
    assert_eq!(s.string(vr::LABEL), "osc 100%");
    assert_eq!(s.set_string(vr::LABEL, "pits: 1,2;3"), OK);
    assert_eq!(s.string(vr::LABEL), "pits: 1,2;3");
    assert_eq!(s.set_integer(vr::MODE, 2), OK);
    assert_eq!(s.integer(vr::MODE), 2);
    assert_eq!(s.set_boolean(vr::PANIC, false), OK);
}

#[test]
fn do_step_checks_time_step_and_stop_time() {
    let s = slave();
    assert_eq!(s.setup(0.0, Some(0.01)), OK);
    assert_eq!(unsafe { (s.api.enter_initialization_mode)(s.c) }, OK);
    assert_eq!(unsafe { (s.api.exit_initialization_mode)(s.c) }, OK);
    assert_eq!(s.step(0.0, 0.004), OK);
    // fmpy-style grid time that differs from ours by an ulp is accepted.
    assert_eq!(s.step(0.004 * (1.0 + 1e-15), 0.004), OK);
    assert_eq!(s.last_successful_time(), 0.004 * (1.0 + 1e-15) + 0.004);
    for (t, h, needle) in [
        (0.008, 0.0, "must be finite and > 0"),
        (0.008, -1.0, "must be finite and > 0"),
        (0.0081, 0.001, "differs from the instance time"),
        (0.008, 0.01, "would pass the stop time"),
    ] {
        let t = if t == 0.008 {
            s.last_successful_time()
        } else {
            t
        };
        let blob = s.serialize();
        assert_eq!(s.step(t, h), ERROR, "{needle}");
        assert!(s.log_contains(needle), "{needle}");
        assert_eq!(s.restore(&blob), OK);
    }
    let t = s.last_successful_time();
    assert_eq!(s.step(t, 0.01 - t), OK);
}

#[test]
fn a_non_finite_state_discards_the_step() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01), OK);
    assert_eq!(s.set_real(vr::FORCE, 1e300), OK);
    assert_eq!(s.step(0.01, 1.0), DISCARD);
    assert!(s.log_contains("discarded"));
    assert_eq!(s.last_successful_time(), 0.01);
    assert!(s.terminated_flag());
    let mut st = -1;
    assert_eq!(unsafe { (s.api.get_status)(s.c, 0, &mut st) }, OK);
    assert_eq!(st, DISCARD);
    assert_eq!(s.step(1.01, 1.0), ERROR);
    assert_eq!(unsafe { (s.api.terminate)(s.c) }, ERROR); // error state now
}

#[test]
fn a_panic_becomes_fatal_and_the_host_survives() {
    let s = slave();
    assert_eq!(s.set_boolean(vr::PANIC, true), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01), FATAL);
    assert!(
        s.log_contains("fmi2DoStep: internal panic: deliberate test panic with 100% certainty")
    );
    // Nothing is allowed after fatal, not even a reset.
    assert_eq!(unsafe { (s.api.reset)(s.c) }, ERROR);
    let mut x = 0.0;
    assert_eq!(unsafe { (s.api.get_real)(s.c, &vr::X, 1, &mut x) }, ERROR);
    // Other instances are unaffected.
    let t = slave();
    assert_eq!(t.initialize(), OK);
    assert_eq!(t.step(0.0, 0.01), OK);
}

#[test]
fn logging_honours_categories_and_passes_text_verbatim() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    assert!(s.sink.take().is_empty(), "logging off: no event messages");
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(
        unsafe { (s.api.set_debug_logging)(s.c, 1, 1, cats.as_ptr()) },
        OK
    );
    assert_eq!(unsafe { (s.api.terminate)(s.c) }, OK);
    let lines = s.sink.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].category, "logEvents");
    assert_eq!(lines[0].instance, "slave");
    assert_eq!(lines[0].format, "%s");
    // Unknown category.
    let bad = [c"logNothing".as_ptr()];
    assert_eq!(
        unsafe { (s.api.set_debug_logging)(s.c, 1, 1, bad.as_ptr()) },
        ERROR
    );
    assert!(s.log_contains("unknown log category `logNothing`"));
    // Errors are logged with logging off; a '%' in a message arrives intact.
    let s = Slave::new(api(), &guid::<Oscillator>(), false);
    assert_eq!(s.set_boolean(vr::PANIC, true), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.01), FATAL);
    let lines = s.sink.take();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].category, "logStatusFatal");
    assert!(lines[0].message.ends_with("100% certainty"));
    // logAll with loggingOn at instantiate.
    let s = Slave::new(api(), &guid::<Oscillator>(), true);
    assert_eq!(s.initialize(), OK);
    assert!(s.log_contains("initialized at t = 0 s"));
}

fn run(s: &Slave, t0: f64, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for i in 0..n {
        assert_eq!(s.set_real(vr::FORCE, (i as f64 * 0.37).sin()), OK);
        assert_eq!(s.step(t0 + i as f64 * 1e-3, 1e-3), OK);
        out.extend(s.reals(&[vr::X, vr::V]).iter().map(|x| x.to_bits()));
    }
    out
}

#[test]
fn serialized_state_continues_bit_exactly_in_a_fresh_instance() {
    let s = slave();
    assert_eq!(s.set_real(vr::STIFFNESS, 80.0), OK);
    assert_eq!(s.initialize(), OK);
    run(&s, 0.0, 100);
    let blob = s.serialize();
    let reference = run(&s, 0.1, 100);
    let fresh = slave();
    assert_eq!(fresh.restore(&blob), OK);
    assert_eq!(run(&fresh, 0.1, 100), reference);
    assert_eq!(fresh.real(vr::STIFFNESS), 80.0);
    // The same blob set back into the first instance after it terminated (fmpy's pattern).
    assert_eq!(unsafe { (s.api.terminate)(s.c) }, OK);
    assert_eq!(s.restore(&blob), OK);
    assert_eq!(run(&s, 0.1, 100), reference);
}

#[test]
fn get_fmu_state_reuses_the_handle_and_set_restores_the_state_machine() {
    let s = slave();
    let a = s.api;
    let mut st: host::C = std::ptr::null_mut();
    assert_eq!(unsafe { (a.get_fmu_state)(s.c, &mut st) }, OK);
    let first = st;
    assert_eq!(s.initialize(), OK);
    assert_eq!(unsafe { (a.get_fmu_state)(s.c, &mut st) }, OK);
    assert_eq!(st, first, "an existing handle is overwritten, not replaced");
    assert_eq!(s.step(0.0, 0.1), OK);
    assert_eq!(unsafe { (a.set_fmu_state)(s.c, st) }, OK);
    assert_eq!(s.step(0.0, 0.1), OK, "back at t = 0 in stepComplete");
    assert_eq!(
        unsafe { (a.set_fmu_state)(s.c, std::ptr::null_mut()) },
        ERROR
    );
    let s = slave();
    let mut size = 0;
    assert_eq!(
        unsafe { (a.serialized_fmu_state_size)(s.c, st, &mut size) },
        OK
    );
    let mut small = vec![0u8; size - 1];
    assert_eq!(
        unsafe { (a.serialize_fmu_state)(s.c, st, small.as_mut_ptr().cast(), size - 1) },
        ERROR
    );
    assert_eq!(unsafe { (a.free_fmu_state)(s.c, &mut st) }, OK);
    assert!(st.is_null());
    assert_eq!(
        unsafe { (a.free_fmu_state)(s.c, &mut st) },
        OK,
        "NULL is ignored"
    );
}

#[test]
fn garbage_truncated_and_flipped_blobs_are_rejected() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    run(&s, 0.0, 3);
    let blob = s.serialize();
    let check = |b: &[u8]| {
        let t = slave();
        assert_eq!(t.restore(b), ERROR);
        assert!(t.log_contains("fmi2DeSerializeFMUstate: serialized state"));
    };
    check(&[]);
    check(b"definitely not a snapshot");
    check(&blob[..blob.len() - 1]);
    check(&blob[..40]);
    for i in (0..blob.len()).step_by(3) {
        let mut b = blob.clone();
        b[i] ^= 0x10;
        check(&b);
    }
    let mut longer = blob.clone();
    longer.extend([0u8; 8]);
    check(&longer);
}

#[test]
fn two_instances_are_independent() {
    let a = slave();
    let b = slave();
    assert_eq!(b.set_real(vr::STIFFNESS, 10.0), OK);
    assert_eq!(a.initialize(), OK);
    assert_eq!(b.initialize(), OK);
    let ra = run(&a, 0.0, 50);
    let rb = run(&b, 0.0, 50);
    assert_ne!(ra, rb);
    let c = slave();
    assert_eq!(c.initialize(), OK);
    assert_eq!(
        run(&c, 0.0, 50),
        ra,
        "b's parameters did not leak into other instances"
    );
}

#[test]
fn reset_returns_to_defaults() {
    let s = slave();
    assert_eq!(s.set_real(vr::MASS, 7.0), OK);
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.1), OK);
    assert_eq!(unsafe { (s.api.reset)(s.c) }, OK);
    assert_eq!(
        unsafe { fmi_glue::capi::model_of::<Oscillator>(s.c) }.mass,
        2.0
    );
    assert_eq!(s.initialize(), OK);
    assert_eq!(s.step(0.0, 0.1), OK, "time restarts at 0");
}

#[test]
fn unsupported_functions_say_so() {
    let s = slave();
    assert_eq!(s.initialize(), OK);
    assert_eq!(
        host::call(
            &s,
            "fmi2GetDirectionalDerivative",
            std::ptr::null_mut(),
            &[]
        ),
        ERROR
    );
    assert!(s.log_contains("providesDirectionalDerivative=false"));
    let s = slave();
    assert_eq!(
        host::call(&s, "fmi2SetRealInputDerivatives", std::ptr::null_mut(), &[]),
        ERROR
    );
    assert!(s.log_contains("not supported"));
}

#[test]
fn the_table_is_valid_and_the_guid_is_stable() {
    fmi_glue::validate_table(Oscillator::variables()).unwrap();
    let g = guid::<Oscillator>();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_eq!(g, guid::<Oscillator>());
    assert!(
        fmi_glue::hash::guid_source::<Oscillator>()
            .contains("3|m|Real|parameter|fixed|Some(\"exact\")")
    );
}
