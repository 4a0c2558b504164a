//! The FMI 3.0 misuse table: every one of the 75 exported functions in every state of the
//! co-simulation state machine the FMU can be in (Instantiated, Configuration Mode,
//! Initialization Mode, Step Mode, Terminated, and Fatal where it can be reached), with the
//! status, the log message and the state afterwards that the standard asks for, and an
//! instance that is usable again afterwards (restored with fmi3SetFMUState, as the standard
//! offers after fmi3Error, and reset).
//!
//! The expectations come from the standard (v3.0.2), not from the code:
//! `docs/2_3_common_states.adoc` ("Allowed Function Calls" of FMU State Settable,
//! Instantiated, Initialization Mode, Initialized, Configuration Mode, Terminated; "If any
//! function called in super state FMU State Settable returns fmi3Error, the FMU enters state
//! Terminated") and `docs/4_2_co-simulation_api.adoc` (Step Mode), applied to what this FMU
//! declares: co-simulation only, `hasEventMode="false"`, no clocks, fixed (not tunable)
//! structural parameters, no derivatives, no per-element dependencies.
//!
//! Runs in-process under `cargo test`, and against a built binary when `$PGP_CDYLIB_FMI3`
//! names one (`scripts/test.sh` does so with the shipped linux64 binary); the Fatal column
//! needs the in-process test hook that forces the state, so it runs in-process only.

mod fmi3_support;

use std::ffi::{c_char, c_void};

use fmi_glue::fmi3::{FMI3_FUNCTIONS, State3, capi, instantiation_token};
use fmi3_support::{Api3, ERROR, OK, Slave3, driving_shipped_binary, log_message, vr3};
use pitted_gear_pair::fmu::{DEFAULT_BLOCK_LENGTH, GearFmu};

/// The states of the columns, in table order.
const COLUMNS: [State3; 5] = [
    State3::Instantiated,
    State3::ConfigurationMode,
    State3::InitializationMode,
    State3::StepMode,
    State3::Terminated,
];

/// What a call must give in one state:
/// `o` fmi3OK; `-` not allowed in this state by the state machine: fmi3Error, "illegal call
/// sequence"; `r` allowed in this state but refused for a reason of this FMU or variable
/// (the reason is logged); `u` a function this FMU does not support: fmi3Error,
/// "not supported". Every fmi3Error is logged with status fmi3Error in category
/// `logStatusError`, names the function, and leaves the instance in Terminated.
type Cells = &'static str;

/// One row: a label, the C function it calls, the cells for the five columns, and the state an
/// OK call moves to (`None`: stays).
struct Row {
    label: &'static str,
    function: &'static str,
    cells: Cells,
    to: Option<State3>,
    call: fn(&Fixture) -> i32,
}

/// What a call needs besides the instance: an FMU state taken in the column's state and its
/// serialized form.
struct Fixture {
    s: Slave3,
    state: *mut c_void,
    blob: Vec<u8>,
    /// The current communication point, s.
    time: f64,
}

impl Fixture {
    fn api(&self) -> &Api3 {
        &self.s.api
    }
}

const F64_SCALAR: &str = "pinion.w";

fn f64_value(f: &Fixture) -> f64 {
    let vr = vr3(F64_SCALAR);
    let mut x = f64::NAN;
    let st = unsafe { (f.api().fmi3GetFloat64)(f.s.c, &vr, 1, &mut x, 1) };
    assert_eq!(st, OK, "reading {F64_SCALAR} to check the instance");
    x
}

/// A Get of a type the model has no variable of, with no value references (legal where Get
/// is) or with one of a Float64 (refused naming its type).
macro_rules! absent_type_rows {
    ($($get:ident, $set:ident, $t:ty, $zero:expr);* $(;)?) => {
        [$(
            Row { label: concat!(stringify!($get), " (no value references)"),
                  function: stringify!($get), cells: "o-ooo", to: None,
                  call: |f| unsafe {
                      (f.api().$get)(f.s.c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
                  } },
            Row { label: concat!(stringify!($get), " of a Float64"),
                  function: stringify!($get), cells: "r-rrr", to: None,
                  call: |f| unsafe {
                      let vr = vr3(F64_SCALAR);
                      let mut x: $t = $zero;
                      (f.api().$get)(f.s.c, &vr, 1, &mut x, 1)
                  } },
            Row { label: concat!(stringify!($set), " (no value references)"),
                  function: stringify!($set), cells: "oooo-", to: None,
                  call: |f| unsafe {
                      (f.api().$set)(f.s.c, std::ptr::null(), 0, std::ptr::null(), 0)
                  } },
            Row { label: concat!(stringify!($set), " of a Float64"),
                  function: stringify!($set), cells: "rrrr-", to: None,
                  call: |f| unsafe {
                      let vr = vr3(F64_SCALAR);
                      let x: $t = $zero;
                      (f.api().$set)(f.s.c, &vr, 1, &x, 1)
                  } },
        )*]
    };
}

/// A function this FMU does not support, called with valid arguments.
macro_rules! unsupported {
    ($name:ident, |$f:ident, $api:ident, $c:ident| $body:expr) => {
        Row {
            label: stringify!($name),
            function: stringify!($name),
            cells: "uuuuu",
            to: None,
            call: |$f| {
                let $api = $f.api();
                let $c = $f.s.c;
                unsafe { $body }
            },
        }
    };
}

fn rows() -> Vec<Row> {
    let mut rows = vec![
        Row {
            label: "fmi3SetDebugLogging (all categories)",
            function: "fmi3SetDebugLogging",
            cells: "ooooo",
            to: None,
            call: |f| unsafe { (f.api().fmi3SetDebugLogging)(f.s.c, 1, 0, std::ptr::null()) },
        },
        Row {
            label: "fmi3SetDebugLogging (logStatusWarning)",
            function: "fmi3SetDebugLogging",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let categories = [c"logStatusWarning".as_ptr()];
                (f.api().fmi3SetDebugLogging)(f.s.c, 1, 1, categories.as_ptr())
            },
        },
        Row {
            label: "fmi3SetDebugLogging (an undeclared category)",
            function: "fmi3SetDebugLogging",
            cells: "rrrrr",
            to: None,
            call: |f| unsafe {
                let categories = [c"logNoSuchThing".as_ptr()];
                (f.api().fmi3SetDebugLogging)(f.s.c, 1, 1, categories.as_ptr())
            },
        },
        // Instantiated → Configuration Mode; in Step Mode it would enter Reconfiguration Mode,
        // which "must not be entered if the FMU contains no tunable structural parameters".
        Row {
            label: "fmi3EnterConfigurationMode",
            function: "fmi3EnterConfigurationMode",
            cells: "o--r-",
            to: Some(State3::ConfigurationMode),
            call: |f| unsafe { (f.api().fmi3EnterConfigurationMode)(f.s.c) },
        },
        Row {
            label: "fmi3ExitConfigurationMode",
            function: "fmi3ExitConfigurationMode",
            cells: "-o---",
            to: Some(State3::Instantiated),
            call: |f| unsafe { (f.api().fmi3ExitConfigurationMode)(f.s.c) },
        },
        Row {
            label: "fmi3EnterInitializationMode",
            function: "fmi3EnterInitializationMode",
            cells: "o----",
            to: Some(State3::InitializationMode),
            call: |f| unsafe { (f.api().fmi3EnterInitializationMode)(f.s.c, 0, 0.0, 0.0, 0, 0.0) },
        },
        Row {
            label: "fmi3ExitInitializationMode",
            function: "fmi3ExitInitializationMode",
            cells: "--o--",
            to: Some(State3::StepMode),
            call: |f| unsafe { (f.api().fmi3ExitInitializationMode)(f.s.c) },
        },
        // Only with eventModeUsed = true, which instantiate refuses (hasEventMode="false").
        unsupported!(fmi3EnterEventMode, |f, a, c| (a.fmi3EnterEventMode)(c)),
        // Initialized = Step Mode here; Terminated is not in it.
        Row {
            label: "fmi3Terminate",
            function: "fmi3Terminate",
            cells: "---o-",
            to: Some(State3::Terminated),
            call: |f| unsafe { (f.api().fmi3Terminate)(f.s.c) },
        },
        Row {
            label: "fmi3Reset",
            function: "fmi3Reset",
            cells: "ooooo",
            to: Some(State3::Instantiated),
            call: |f| unsafe { (f.api().fmi3Reset)(f.s.c) },
        },
        // Get: start values in Instantiated, any variable in Initialization and Step Mode and
        // Terminated; Configuration Mode allows no Get.
        Row {
            label: "fmi3GetFloat64 (a scalar)",
            function: "fmi3GetFloat64",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                let vr = vr3(F64_SCALAR);
                let mut x = 0.0;
                (f.api().fmi3GetFloat64)(f.s.c, &vr, 1, &mut x, 1)
            },
        },
        Row {
            label: "fmi3GetFloat64 (an array of block.length)",
            function: "fmi3GetFloat64",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                let vr = vr3("block.sensor.a_y");
                let mut x = vec![0.0; DEFAULT_BLOCK_LENGTH as usize];
                (f.api().fmi3GetFloat64)(f.s.c, &vr, 1, x.as_mut_ptr(), x.len())
            },
        },
        // Set: exact/approx variables in Instantiated, exact ones in Initialization Mode,
        // inputs and tunable parameters in Step Mode, structural parameters only in
        // Configuration Mode (and only there), nothing in Terminated.
        Row {
            label: "fmi3SetFloat64 (input pinion.tau)",
            function: "fmi3SetFloat64",
            cells: "oroo-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("pinion.tau");
                (f.api().fmi3SetFloat64)(f.s.c, &vr, 1, &21.0, 1)
            },
        },
        Row {
            label: "fmi3SetFloat64 (tunable parameter mesh.damping_ratio)",
            function: "fmi3SetFloat64",
            cells: "oroo-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("mesh.damping_ratio");
                (f.api().fmi3SetFloat64)(f.s.c, &vr, 1, &0.05, 1)
            },
        },
        Row {
            label: "fmi3SetFloat64 (fixed parameter module)",
            function: "fmi3SetFloat64",
            cells: "oror-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("module");
                (f.api().fmi3SetFloat64)(f.s.c, &vr, 1, &3.5e-3, 1)
            },
        },
        Row {
            label: "fmi3SetFloat64 (structural parameter block.sample_rate)",
            function: "fmi3SetFloat64",
            cells: "rorr-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("block.sample_rate");
                (f.api().fmi3SetFloat64)(f.s.c, &vr, 1, &51_200.0, 1)
            },
        },
        Row {
            label: "fmi3SetFloat64 (independent variable time)",
            function: "fmi3SetFloat64",
            cells: "rrrr-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("time");
                (f.api().fmi3SetFloat64)(f.s.c, &vr, 1, &0.0, 1)
            },
        },
        Row {
            label: "fmi3GetInt32 (output block.count)",
            function: "fmi3GetInt32",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                let vr = vr3("block.count");
                let mut x = 0;
                (f.api().fmi3GetInt32)(f.s.c, &vr, 1, &mut x, 1)
            },
        },
        Row {
            label: "fmi3SetInt32 (fixed parameter pitting.level)",
            function: "fmi3SetInt32",
            cells: "oror-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("pitting.level");
                (f.api().fmi3SetInt32)(f.s.c, &vr, 1, &2, 1)
            },
        },
        Row {
            label: "fmi3GetUInt64 (structural parameter block.length)",
            function: "fmi3GetUInt64",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                let vr = vr3("block.length");
                let mut x = 0;
                (f.api().fmi3GetUInt64)(f.s.c, &vr, 1, &mut x, 1)
            },
        },
        Row {
            label: "fmi3SetUInt64 (structural parameter block.length)",
            function: "fmi3SetUInt64",
            cells: "rorr-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("block.length");
                (f.api().fmi3SetUInt64)(f.s.c, &vr, 1, &DEFAULT_BLOCK_LENGTH, 1)
            },
        },
        Row {
            label: "fmi3GetString (parameter pitting.custom)",
            function: "fmi3GetString",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                let vr = vr3("pitting.custom");
                let mut p: *const c_char = std::ptr::null();
                (f.api().fmi3GetString)(f.s.c, &vr, 1, &mut p, 1)
            },
        },
        Row {
            label: "fmi3SetString (fixed parameter pitting.custom)",
            function: "fmi3SetString",
            cells: "oror-",
            to: None,
            call: |f| unsafe {
                let vr = vr3("pitting.custom");
                let p = c"".as_ptr();
                (f.api().fmi3SetString)(f.s.c, &vr, 1, &p, 1)
            },
        },
        Row {
            label: "fmi3GetBinary (no value references)",
            function: "fmi3GetBinary",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                (f.api().fmi3GetBinary)(
                    f.s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                    0,
                )
            },
        },
        Row {
            label: "fmi3GetBinary of a Float64",
            function: "fmi3GetBinary",
            cells: "r-rrr",
            to: None,
            call: |f| unsafe {
                let vr = vr3(F64_SCALAR);
                let (mut size, mut p) = (0usize, std::ptr::null::<u8>());
                (f.api().fmi3GetBinary)(f.s.c, &vr, 1, &mut size, &mut p, 1)
            },
        },
        Row {
            label: "fmi3SetBinary (no value references)",
            function: "fmi3SetBinary",
            cells: "oooo-",
            to: None,
            call: |f| unsafe {
                (f.api().fmi3SetBinary)(
                    f.s.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null(),
                    0,
                )
            },
        },
        Row {
            label: "fmi3SetBinary of a Float64",
            function: "fmi3SetBinary",
            cells: "rrrr-",
            to: None,
            call: |f| unsafe {
                let vr = vr3(F64_SCALAR);
                let bytes = [1u8, 2, 3];
                let (size, p) = (bytes.len(), bytes.as_ptr());
                (f.api().fmi3SetBinary)(f.s.c, &vr, 1, &size, &p, 1)
            },
        },
        // Clocks are read and set in Event Mode only, which this FMU never enters.
        unsupported!(fmi3GetClock, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            let mut x = false;
            (a.fmi3GetClock)(c, &vr, 1, &mut x)
        }),
        unsupported!(fmi3SetClock, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            (a.fmi3SetClock)(c, &vr, 1, &1)
        }),
        unsupported!(fmi3GetNumberOfVariableDependencies, |f, a, c| {
            let mut n = 0;
            (a.fmi3GetNumberOfVariableDependencies)(c, vr3("mesh.force"), &mut n)
        }),
        unsupported!(fmi3GetVariableDependencies, |f, a, c| {
            let (mut e1, mut v, mut e2, mut k) = (0usize, 0u32, 0usize, 0);
            (a.fmi3GetVariableDependencies)(
                c,
                vr3("mesh.force"),
                &mut e1,
                &mut v,
                &mut e2,
                &mut k,
                1,
            )
        }),
        // The FMU-state functions belong to FMU State Settable: every column.
        Row {
            label: "fmi3GetFMUState (a new state)",
            function: "fmi3GetFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut h: *mut c_void = std::ptr::null_mut();
                let st = (f.api().fmi3GetFMUState)(f.s.c, &mut h);
                if !h.is_null() {
                    assert_eq!((f.api().fmi3FreeFMUState)(f.s.c, &mut h), OK);
                }
                st
            },
        },
        Row {
            label: "fmi3GetFMUState (overwriting a state)",
            function: "fmi3GetFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut h: *mut c_void = std::ptr::null_mut();
                let dup = f.blob.as_ptr();
                let st = (f.api().fmi3DeserializeFMUState)(f.s.c, dup, f.blob.len(), &mut h);
                if st != OK {
                    return st;
                }
                let before = h;
                let st = (f.api().fmi3GetFMUState)(f.s.c, &mut h);
                assert_eq!(h, before, "an existing state is overwritten in place");
                assert_eq!((f.api().fmi3FreeFMUState)(f.s.c, &mut h), OK);
                st
            },
        },
        Row {
            label: "fmi3SetFMUState (a state taken in this state)",
            function: "fmi3SetFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe { (f.api().fmi3SetFMUState)(f.s.c, f.state) },
        },
        Row {
            label: "fmi3FreeFMUState",
            function: "fmi3FreeFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut h: *mut c_void = std::ptr::null_mut();
                let st = (f.api().fmi3GetFMUState)(f.s.c, &mut h);
                if st != OK {
                    return st;
                }
                let st = (f.api().fmi3FreeFMUState)(f.s.c, &mut h);
                assert!(h.is_null(), "FreeFMUState writes NULL back");
                st
            },
        },
        Row {
            label: "fmi3FreeFMUState (NULL)",
            function: "fmi3FreeFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut h: *mut c_void = std::ptr::null_mut();
                (f.api().fmi3FreeFMUState)(f.s.c, &mut h)
            },
        },
        Row {
            label: "fmi3SerializedFMUStateSize",
            function: "fmi3SerializedFMUStateSize",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut size = 0;
                let st = (f.api().fmi3SerializedFMUStateSize)(f.s.c, f.state, &mut size);
                assert!(st != OK || size == f.blob.len());
                st
            },
        },
        Row {
            label: "fmi3SerializeFMUState",
            function: "fmi3SerializeFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut bytes = vec![0u8; f.blob.len()];
                let st = (f.api().fmi3SerializeFMUState)(
                    f.s.c,
                    f.state,
                    bytes.as_mut_ptr(),
                    bytes.len(),
                );
                assert!(st != OK || bytes == f.blob);
                st
            },
        },
        Row {
            label: "fmi3DeserializeFMUState",
            function: "fmi3DeserializeFMUState",
            cells: "ooooo",
            to: None,
            call: |f| unsafe {
                let mut h: *mut c_void = std::ptr::null_mut();
                let st =
                    (f.api().fmi3DeserializeFMUState)(f.s.c, f.blob.as_ptr(), f.blob.len(), &mut h);
                if !h.is_null() {
                    assert_eq!((f.api().fmi3FreeFMUState)(f.s.c, &mut h), OK);
                }
                st
            },
        },
        unsupported!(fmi3GetDirectionalDerivative, |f, a, c| {
            let (u, k) = (vr3("mesh.force"), vr3("pinion.tau"));
            let (seed, mut out) = (1.0, 0.0);
            (a.fmi3GetDirectionalDerivative)(c, &u, 1, &k, 1, &seed, 1, &mut out, 1)
        }),
        unsupported!(fmi3GetAdjointDerivative, |f, a, c| {
            let (u, k) = (vr3("mesh.force"), vr3("pinion.tau"));
            let (seed, mut out) = (1.0, 0.0);
            (a.fmi3GetAdjointDerivative)(c, &u, 1, &k, 1, &seed, 1, &mut out, 1)
        }),
        unsupported!(fmi3GetIntervalDecimal, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            let (mut x, mut q) = (0.0, 0);
            (a.fmi3GetIntervalDecimal)(c, &vr, 1, &mut x, &mut q)
        }),
        unsupported!(fmi3GetIntervalFraction, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            let (mut x, mut r, mut q) = (0, 0, 0);
            (a.fmi3GetIntervalFraction)(c, &vr, 1, &mut x, &mut r, &mut q)
        }),
        unsupported!(fmi3GetShiftDecimal, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            let mut x = 0.0;
            (a.fmi3GetShiftDecimal)(c, &vr, 1, &mut x)
        }),
        unsupported!(fmi3GetShiftFraction, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            let (mut x, mut r) = (0, 0);
            (a.fmi3GetShiftFraction)(c, &vr, 1, &mut x, &mut r)
        }),
        unsupported!(fmi3SetIntervalDecimal, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            (a.fmi3SetIntervalDecimal)(c, &vr, 1, &1.0)
        }),
        unsupported!(fmi3SetIntervalFraction, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            (a.fmi3SetIntervalFraction)(c, &vr, 1, &1, &1)
        }),
        unsupported!(fmi3SetShiftDecimal, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            (a.fmi3SetShiftDecimal)(c, &vr, 1, &1.0)
        }),
        unsupported!(fmi3SetShiftFraction, |f, a, c| {
            let vr = vr3(F64_SCALAR);
            (a.fmi3SetShiftFraction)(c, &vr, 1, &1, &1)
        }),
        unsupported!(fmi3EvaluateDiscreteStates, |f, a, c| (a
            .fmi3EvaluateDiscreteStates)(
            c
        )),
        unsupported!(fmi3UpdateDiscreteStates, |f, a, c| {
            let mut b = [false; 5];
            let mut t = 0.0;
            let [b0, b1, b2, b3, b4] = &mut b;
            (a.fmi3UpdateDiscreteStates)(c, b0, b1, b2, b3, b4, &mut t)
        }),
        // Model Exchange only ("not allowed in Co-Simulation").
        unsupported!(fmi3EnterContinuousTimeMode, |f, a, c| (a
            .fmi3EnterContinuousTimeMode)(
            c
        )),
        unsupported!(fmi3CompletedIntegratorStep, |f, a, c| {
            let (mut e, mut t) = (false, false);
            (a.fmi3CompletedIntegratorStep)(c, 1, &mut e, &mut t)
        }),
        unsupported!(fmi3SetTime, |f, a, c| (a.fmi3SetTime)(c, 0.0)),
        unsupported!(fmi3SetContinuousStates, |f, a, c| {
            let x = [0.0; 8];
            (a.fmi3SetContinuousStates)(c, x.as_ptr(), x.len())
        }),
        unsupported!(fmi3GetContinuousStateDerivatives, |f, a, c| {
            let mut x = [0.0; 8];
            (a.fmi3GetContinuousStateDerivatives)(c, x.as_mut_ptr(), x.len())
        }),
        unsupported!(fmi3GetEventIndicators, |f, a, c| {
            let mut x = [0.0; 1];
            (a.fmi3GetEventIndicators)(c, x.as_mut_ptr(), x.len())
        }),
        unsupported!(fmi3GetContinuousStates, |f, a, c| {
            let mut x = [0.0; 8];
            (a.fmi3GetContinuousStates)(c, x.as_mut_ptr(), x.len())
        }),
        unsupported!(fmi3GetNominalsOfContinuousStates, |f, a, c| {
            let mut x = [0.0; 8];
            (a.fmi3GetNominalsOfContinuousStates)(c, x.as_mut_ptr(), x.len())
        }),
        unsupported!(fmi3GetNumberOfEventIndicators, |f, a, c| {
            let mut n = 0;
            (a.fmi3GetNumberOfEventIndicators)(c, &mut n)
        }),
        unsupported!(fmi3GetNumberOfContinuousStates, |f, a, c| {
            let mut n = 0;
            (a.fmi3GetNumberOfContinuousStates)(c, &mut n)
        }),
        // Only from Event Mode.
        unsupported!(fmi3EnterStepMode, |f, a, c| (a.fmi3EnterStepMode)(c)),
        // maxOutputDerivativeOrder = 0.
        unsupported!(fmi3GetOutputDerivatives, |f, a, c| {
            let vr = vr3("mesh.force");
            let mut x = 0.0;
            (a.fmi3GetOutputDerivatives)(c, &vr, 1, &1, &mut x, 1)
        }),
        Row {
            label: "fmi3DoStep",
            function: "fmi3DoStep",
            cells: "---o-",
            to: None,
            call: |f| unsafe {
                let (mut e, mut t, mut early, mut last) = (true, true, true, f64::NAN);
                let st = (f.api().fmi3DoStep)(
                    f.s.c, f.time, 0.01, 0, &mut e, &mut t, &mut early, &mut last,
                );
                if st == OK {
                    assert!(!e && !t && !early && last == f.time + 0.01, "out-arguments");
                }
                st
            },
        },
        // Scheduled Execution only.
        unsupported!(fmi3ActivateModelPartition, |f, a, c| (a
            .fmi3ActivateModelPartition)(
            c, 0, 0.0
        )),
    ];
    rows.extend(absent_type_rows!(
        fmi3GetFloat32, fmi3SetFloat32, f32, 0.0;
        fmi3GetInt8, fmi3SetInt8, i8, 0;
        fmi3GetUInt8, fmi3SetUInt8, u8, 0;
        fmi3GetInt16, fmi3SetInt16, i16, 0;
        fmi3GetUInt16, fmi3SetUInt16, u16, 0;
        fmi3GetUInt32, fmi3SetUInt32, u32, 0;
        // The gear has no Enumeration (the glue's Int64 type) and no Boolean variable.
        fmi3GetInt64, fmi3SetInt64, i64, 0;
    ));
    rows.extend(absent_bool_rows());
    rows
}

/// Get/SetBoolean: a 1-byte C99 `bool` in and out.
fn absent_bool_rows() -> [Row; 4] {
    [
        Row {
            label: "fmi3GetBoolean (no value references)",
            function: "fmi3GetBoolean",
            cells: "o-ooo",
            to: None,
            call: |f| unsafe {
                (f.api().fmi3GetBoolean)(f.s.c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
            },
        },
        Row {
            label: "fmi3GetBoolean of a Float64",
            function: "fmi3GetBoolean",
            cells: "r-rrr",
            to: None,
            call: |f| unsafe {
                let vr = vr3(F64_SCALAR);
                let mut x = false;
                (f.api().fmi3GetBoolean)(f.s.c, &vr, 1, &mut x, 1)
            },
        },
        Row {
            label: "fmi3SetBoolean (no value references)",
            function: "fmi3SetBoolean",
            cells: "oooo-",
            to: None,
            call: |f| unsafe {
                (f.api().fmi3SetBoolean)(f.s.c, std::ptr::null(), 0, std::ptr::null(), 0)
            },
        },
        Row {
            label: "fmi3SetBoolean of a Float64",
            function: "fmi3SetBoolean",
            cells: "rrrr-",
            to: None,
            call: |f| unsafe {
                let vr = vr3(F64_SCALAR);
                (f.api().fmi3SetBoolean)(f.s.c, &vr, 1, &1, 1)
            },
        },
    ]
}

/// A fresh instance brought into `state` by the calls a master makes, with a state taken
/// there.
fn fixture(state: State3) -> Fixture {
    let s = Slave3::new();
    match state {
        State3::Instantiated => {}
        State3::ConfigurationMode => assert_eq!(s.enter_configuration(), OK),
        State3::InitializationMode => assert_eq!(s.enter_init(0.0), OK),
        State3::StepMode => {
            assert_eq!(s.initialize(), OK);
            assert_eq!(s.step(0.0, 0.01).0, OK);
        }
        State3::Terminated => {
            assert_eq!(s.initialize(), OK);
            assert_eq!(s.step(0.0, 0.01).0, OK);
            assert_eq!(s.terminate(), OK);
        }
        State3::Fatal => unreachable!(),
    }
    assert_eq!(s.state(), state);
    let blob = s.serialize();
    let mut handle: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { (s.api.fmi3GetFMUState)(s.c, &mut handle) }, OK);
    s.take_lines();
    let time = if matches!(state, State3::StepMode | State3::Terminated) {
        0.01
    } else {
        0.0
    };
    Fixture {
        s,
        state: handle,
        blob,
        time,
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        unsafe { (self.s.api.fmi3FreeFMUState)(self.s.c, &mut self.state) };
    }
}

/// Checks one cell; returns a description of what went wrong, if anything.
fn check_cell(f: &Fixture, row: &Row, column: State3, cell: char) -> Result<(), String> {
    let before = if column == State3::ConfigurationMode {
        None
    } else {
        Some(f64_value(f))
    };
    f.s.take_lines();
    let status = (row.call)(f);
    let lines = f.s.take_lines();
    let after = f.s.state();
    let want_status = if cell == 'o' { OK } else { ERROR };
    if status != want_status {
        return Err(format!(
            "status {status}, expected {want_status}; log {lines:?}"
        ));
    }
    if cell == 'o' {
        if let Some(l) = lines.iter().find(|l| l.status >= ERROR) {
            return Err(format!("an OK call logged an error: {l:?}"));
        }
        let want = row.to.unwrap_or(column);
        if after != want {
            return Err(format!(
                "state {after:?} after an OK call, expected {want:?}"
            ));
        }
    } else {
        let reason = lines.iter().find(|l| {
            l.status == ERROR
                && l.category == "logStatusError"
                && l.message.starts_with(&format!("{}: ", row.function))
        });
        let Some(reason) = reason else {
            return Err(format!(
                "no fmi3Error line in logStatusError naming {}: {lines:?}",
                row.function
            ));
        };
        let illegal = reason.message.contains("illegal call sequence");
        let unsupported = reason.message.contains("not supported");
        let kind_ok = match cell {
            '-' => illegal,
            'u' => unsupported,
            'r' => !illegal && !unsupported && reason.message.len() > row.function.len() + 10,
            _ => unreachable!("cell {cell}"),
        };
        if !kind_ok {
            return Err(format!(
                "cell `{cell}` but the reason is: {}",
                reason.message
            ));
        }
        if after != State3::Terminated {
            return Err(format!(
                "state {after:?} after fmi3Error, expected Terminated"
            ));
        }
    }
    // Usable again: the state taken before the call restores everything.
    let restored = unsafe { (f.api().fmi3SetFMUState)(f.s.c, f.state) };
    if restored != OK || f.s.state() != column {
        return Err(format!(
            "fmi3SetFMUState after the call: status {restored}, state {:?}; log {:?}",
            f.s.state(),
            f.s.take_lines()
        ));
    }
    if let Some(x) = before
        && f64_value(f).to_bits() != x.to_bits()
    {
        return Err(format!("{F64_SCALAR} not restored"));
    }
    Ok(())
}

#[test]
fn every_function_in_every_state_gives_what_the_state_table_asks_for() {
    let rows = rows();
    // Every exported function has a row, and every row calls an exported function (the
    // rest: version, instantiate and free take no instance and are checked below).
    let mut covered: Vec<&str> = rows.iter().map(|r| r.function).collect();
    covered.extend([
        "fmi3GetVersion",
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateCoSimulation",
        "fmi3InstantiateScheduledExecution",
        "fmi3FreeInstance",
    ]);
    for name in FMI3_FUNCTIONS {
        assert!(covered.contains(&name), "no row calls {name}");
    }
    for r in &rows {
        assert!(FMI3_FUNCTIONS.contains(&r.function), "{}", r.function);
        assert_eq!(r.cells.len(), COLUMNS.len(), "{}", r.label);
    }
    let mut failures = Vec::new();
    let mut cells = 0;
    for (k, &column) in COLUMNS.iter().enumerate() {
        let f = fixture(column);
        for row in &rows {
            let cell = row.cells.as_bytes()[k] as char;
            cells += 1;
            if let Err(why) = check_cell(&f, row, column, cell) {
                failures.push(format!("{} in {}: {why}", row.label, column.name()));
            }
        }
        // The instance is still usable for a whole run: reset, initialize, step.
        assert_eq!(f.s.reset(), OK, "{}", column.name());
        assert_eq!(f.s.initialize(), OK);
        assert_eq!(f.s.step(0.0, 0.01).0, OK);
        assert_eq!(f.s.int32("block.count"), DEFAULT_BLOCK_LENGTH as i32);
    }
    assert!(
        failures.is_empty(),
        "{} of {cells} cells disagree with the state table:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn after_a_fatal_error_every_function_is_refused_and_only_free_instance_remains() {
    // Loads $PGP_CDYLIB_FMI3 if set, so a file that does not load fails here too.
    let _ = fmi3_support::api3();
    if driving_shipped_binary() {
        // Fatal comes only from a panic inside the FMU, which its C API cannot provoke; the
        // in-process run forces the state through the glue's test hook.
        eprintln!("Fatal column: in-process only");
        return;
    }
    let rows = rows();
    let f = fixture(State3::Instantiated);
    unsafe { capi::force_state::<GearFmu>(f.s.c, State3::Fatal) };
    for row in &rows {
        f.s.take_lines();
        let status = (row.call)(&f);
        let lines = f.s.take_lines();
        assert_eq!(status, ERROR, "{} after a fatal error", row.label);
        assert!(
            lines.iter().any(|l| l.status == ERROR
                && l.category == "logStatusError"
                && l.message.contains("only fmi3FreeInstance is allowed")),
            "{}: {lines:?}",
            row.label
        );
        assert_eq!(f.s.state(), State3::Fatal, "{}", row.label);
    }
    // fmi3FreeInstance runs when the fixture drops (its FMU state is freed first and refused).
}

/// Instantiate another instance of each kind with `api`: co-simulation gives a live instance,
/// Model Exchange and Scheduled Execution give NULL with the reason.
fn instantiate_each_kind(api: &Api3, log: &fmi3_support::Sink) {
    let env = (log as *const fmi3_support::Sink)
        .cast_mut()
        .cast::<c_void>();
    let token = std::ffi::CString::new(instantiation_token::<GearFmu>()).unwrap();
    unsafe {
        let me = (api.fmi3InstantiateModelExchange)(
            c"me".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            env,
            Some(log_message),
        );
        assert!(me.is_null());
        let se = (api.fmi3InstantiateScheduledExecution)(
            c"se".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            env,
            Some(log_message),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        );
        assert!(se.is_null());
        let lines = std::mem::take(&mut *log.lock().unwrap());
        for (function, interface) in [
            ("fmi3InstantiateModelExchange", "Model Exchange"),
            ("fmi3InstantiateScheduledExecution", "Scheduled Execution"),
        ] {
            assert!(
                lines.iter().any(|l| l.status == ERROR
                    && l.category == "logStatusError"
                    && l.message.starts_with(function)
                    && l.message.contains(interface)),
                "{function}: {lines:?}"
            );
        }
        let other = (api.fmi3InstantiateCoSimulation)(
            c"other".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            env,
            Some(log_message),
            std::ptr::null_mut(),
        );
        assert!(!other.is_null());
        (api.fmi3FreeInstance)(other);
    }
}

#[test]
fn version_instantiate_and_free_need_no_instance_and_leave_others_alone() {
    let version = unsafe { std::ffi::CStr::from_ptr((fmi3_support::api3().fmi3GetVersion)()) };
    assert_eq!(version.to_str(), Ok("3.0"));
    for column in COLUMNS {
        let f = fixture(column);
        let x = (column != State3::ConfigurationMode).then(|| f64_value(&f));
        let log = fmi3_support::Sink::default();
        instantiate_each_kind(f.api(), &log);
        assert_eq!(f.s.state(), column, "another instance changed this one");
        if let Some(x) = x {
            assert_eq!(f64_value(&f).to_bits(), x.to_bits());
        }
        assert!(
            f.s.take_lines().is_empty(),
            "messages went to the wrong instance"
        );
        // fmi3FreeInstance in this state: the fixture's drop frees its FMU state, then the
        // instance (Slave3's drop); NULL is ignored.
        unsafe { (f.api().fmi3FreeInstance)(std::ptr::null_mut()) };
    }
    // A refused instantiation names its reason: event mode, intermediate variables.
    let api = fmi3_support::api3();
    let log = fmi3_support::Sink::default();
    let env = (&log as *const fmi3_support::Sink)
        .cast_mut()
        .cast::<c_void>();
    let token = std::ffi::CString::new(instantiation_token::<GearFmu>()).unwrap();
    let required = [vr3("pinion.tau")];
    for (event_mode, n_required, needle) in
        [(1, 0, "hasEventMode"), (0, 1, "providesIntermediateUpdate")]
    {
        let c = unsafe {
            (api.fmi3InstantiateCoSimulation)(
                c"refused".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                0,
                event_mode,
                0,
                required.as_ptr(),
                n_required,
                env,
                Some(log_message),
                std::ptr::null_mut(),
            )
        };
        assert!(c.is_null(), "{needle}");
        let lines = std::mem::take(&mut *log.lock().unwrap());
        assert!(
            lines
                .iter()
                .any(|l| l.status == ERROR && l.message.contains(needle)),
            "{needle}: {lines:?}"
        );
    }
}
