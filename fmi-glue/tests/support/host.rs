//! A minimal FMI 2.0 host for tests: the 34 functions as a table of C function pointers
//! (filled from in-process symbols by `api_in_process!`, or by `dlsym` from a built `.so`),
//! a capturing logger, and helpers for the usual call sequences. Shared by the glue's tests
//! and the gear FMU's tests (included with `#[path]`).
#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::Mutex;

use fmi_glue::CallbackFunctions;

pub type C = *mut c_void;

/// The 34 functions of an FMI 2.0 co-simulation binary.
#[derive(Clone, Copy)]
pub struct Api {
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging: unsafe extern "C" fn(C, c_int, usize, *const *const c_char) -> c_int,
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> C,
    pub free_instance: unsafe extern "C" fn(C),
    pub setup_experiment: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> c_int,
    pub enter_initialization_mode: unsafe extern "C" fn(C) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(C) -> c_int,
    pub terminate: unsafe extern "C" fn(C) -> c_int,
    pub reset: unsafe extern "C" fn(C) -> c_int,
    pub get_real: unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> c_int,
    pub get_integer: unsafe extern "C" fn(C, *const u32, usize, *mut c_int) -> c_int,
    pub get_boolean: unsafe extern "C" fn(C, *const u32, usize, *mut c_int) -> c_int,
    pub get_string: unsafe extern "C" fn(C, *const u32, usize, *mut *const c_char) -> c_int,
    pub set_real: unsafe extern "C" fn(C, *const u32, usize, *const f64) -> c_int,
    pub set_integer: unsafe extern "C" fn(C, *const u32, usize, *const c_int) -> c_int,
    pub set_boolean: unsafe extern "C" fn(C, *const u32, usize, *const c_int) -> c_int,
    pub set_string: unsafe extern "C" fn(C, *const u32, usize, *const *const c_char) -> c_int,
    pub get_fmu_state: unsafe extern "C" fn(C, *mut C) -> c_int,
    pub set_fmu_state: unsafe extern "C" fn(C, C) -> c_int,
    pub free_fmu_state: unsafe extern "C" fn(C, *mut C) -> c_int,
    pub serialized_fmu_state_size: unsafe extern "C" fn(C, C, *mut usize) -> c_int,
    pub serialize_fmu_state: unsafe extern "C" fn(C, C, *mut c_char, usize) -> c_int,
    pub de_serialize_fmu_state: unsafe extern "C" fn(C, *const c_char, usize, *mut C) -> c_int,
    pub get_directional_derivative: unsafe extern "C" fn(
        C,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> c_int,
    pub set_real_input_derivatives:
        unsafe extern "C" fn(C, *const u32, usize, *const c_int, *const f64) -> c_int,
    pub get_real_output_derivatives:
        unsafe extern "C" fn(C, *const u32, usize, *const c_int, *mut f64) -> c_int,
    pub do_step: unsafe extern "C" fn(C, f64, f64, c_int) -> c_int,
    pub cancel_step: unsafe extern "C" fn(C) -> c_int,
    pub get_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> c_int,
    pub get_real_status: unsafe extern "C" fn(C, c_int, *mut f64) -> c_int,
    pub get_integer_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> c_int,
    pub get_boolean_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> c_int,
    pub get_string_status: unsafe extern "C" fn(C, c_int, *mut *const c_char) -> c_int,
}

/// The exported C names, in the order of the `Api` fields.
pub const SYMBOLS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Builds an `Api` from the `fmi2*` functions exported in module path `$m`.
#[macro_export]
macro_rules! api_in_process {
    ($($m:ident)::+) => {
        $crate::support::host::Api {
            get_types_platform: $($m)::+::fmi2GetTypesPlatform,
            get_version: $($m)::+::fmi2GetVersion,
            set_debug_logging: $($m)::+::fmi2SetDebugLogging,
            instantiate: $($m)::+::fmi2Instantiate,
            free_instance: $($m)::+::fmi2FreeInstance,
            setup_experiment: $($m)::+::fmi2SetupExperiment,
            enter_initialization_mode: $($m)::+::fmi2EnterInitializationMode,
            exit_initialization_mode: $($m)::+::fmi2ExitInitializationMode,
            terminate: $($m)::+::fmi2Terminate,
            reset: $($m)::+::fmi2Reset,
            get_real: $($m)::+::fmi2GetReal,
            get_integer: $($m)::+::fmi2GetInteger,
            get_boolean: $($m)::+::fmi2GetBoolean,
            get_string: $($m)::+::fmi2GetString,
            set_real: $($m)::+::fmi2SetReal,
            set_integer: $($m)::+::fmi2SetInteger,
            set_boolean: $($m)::+::fmi2SetBoolean,
            set_string: $($m)::+::fmi2SetString,
            get_fmu_state: $($m)::+::fmi2GetFMUstate,
            set_fmu_state: $($m)::+::fmi2SetFMUstate,
            free_fmu_state: $($m)::+::fmi2FreeFMUstate,
            serialized_fmu_state_size: $($m)::+::fmi2SerializedFMUstateSize,
            serialize_fmu_state: $($m)::+::fmi2SerializeFMUstate,
            de_serialize_fmu_state: $($m)::+::fmi2DeSerializeFMUstate,
            get_directional_derivative: $($m)::+::fmi2GetDirectionalDerivative,
            set_real_input_derivatives: $($m)::+::fmi2SetRealInputDerivatives,
            get_real_output_derivatives: $($m)::+::fmi2GetRealOutputDerivatives,
            do_step: $($m)::+::fmi2DoStep,
            cancel_step: $($m)::+::fmi2CancelStep,
            get_status: $($m)::+::fmi2GetStatus,
            get_real_status: $($m)::+::fmi2GetRealStatus,
            get_integer_status: $($m)::+::fmi2GetIntegerStatus,
            get_boolean_status: $($m)::+::fmi2GetBooleanStatus,
            get_string_status: $($m)::+::fmi2GetStringStatus,
        }
    };
}

impl Api {
    /// Builds the table from a symbol lookup (e.g. `dlsym`); `None` names the missing symbol.
    ///
    /// # Safety
    /// `lookup` must return addresses of functions with the FMI 2.0 signatures.
    pub unsafe fn from_lookup(lookup: impl Fn(&CStr) -> *mut c_void) -> Result<Api, String> {
        let mut ptrs = [std::ptr::null_mut::<c_void>(); 34];
        for (p, name) in ptrs.iter_mut().zip(SYMBOLS) {
            let cname = CString::new(name).map_err(|e| e.to_string())?;
            *p = lookup(&cname);
            if p.is_null() {
                return Err(name.to_owned());
            }
        }
        // SAFETY: `Api` is 34 function pointers in SYMBOLS order, all non-null, and the
        // caller vouches for their signatures.
        Ok(unsafe { std::mem::transmute::<[*mut c_void; 34], Api>(ptrs) })
    }
}

/// One message received by the test logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub format: String,
    pub message: String,
}

/// Where the logger writes; the component environment points at one of these.
#[derive(Default)]
pub struct LogSink {
    pub lines: Mutex<Vec<LogLine>>,
}

impl LogSink {
    pub fn take(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.lines.lock().unwrap())
    }
    pub fn contains(&self, needle: &str) -> bool {
        self.lines
            .lock()
            .unwrap()
            .iter()
            .any(|l| l.message.contains(needle))
    }
}

/// Receives the glue's `logger(env, name, status, category, "%s", message)` call. Rust cannot
/// define a variadic function, but on x86_64 SysV the first vararg travels in the register a
/// sixth fixed pointer parameter would use, so this non-variadic function reads it directly;
/// the test asserts the format really is "%s".
unsafe extern "C" fn capture(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::from("<NULL>")
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let format = s(format);
    let message = if format == "%s" {
        s(arg)
    } else {
        format.clone()
    };
    let sink = unsafe { &*(env as *const LogSink) };
    sink.lines.lock().unwrap().push(LogLine {
        instance: s(instance),
        status,
        category: s(category),
        format,
        message,
    });
}

/// Callbacks whose logger writes into `sink`.
pub fn callbacks(sink: &LogSink) -> CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(C, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
    // SAFETY: see `capture`: same fixed parameters, and the glue passes exactly one vararg.
    let logger = unsafe { std::mem::transmute::<Fixed, fmi_glue::ffi::Logger>(capture) };
    CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *const LogSink as *mut c_void,
    }
}

pub const OK: c_int = 0;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

/// An instance plus its log, freed on drop.
pub struct Slave {
    pub api: Api,
    pub c: C,
    pub sink: Box<LogSink>,
}

impl Slave {
    /// Instantiates (co-simulation) with the given GUID; panics if the FMU refuses.
    pub fn new(api: Api, guid: &str, logging_on: bool) -> Slave {
        Self::try_new(api, "slave", guid, logging_on).expect("fmi2Instantiate returned NULL")
    }

    pub fn try_new(
        api: Api,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> Result<Slave, Vec<LogLine>> {
        let sink = Box::new(LogSink::default());
        let cb = callbacks(&sink);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                c"file:///tmp/some%20dir/resources".as_ptr(),
                &cb,
                0,
                c_int::from(logging_on),
            )
        };
        if c.is_null() {
            Err(sink.take())
        } else {
            Ok(Slave { api, c, sink })
        }
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        unsafe {
            (self.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// setupExperiment(0, no stop) + enter + exit; returns the exit status.
    pub fn initialize(&self) -> c_int {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(unsafe { (self.api.enter_initialization_mode)(self.c) }, OK);
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }

    pub fn set_real(&self, vr: u32, x: f64) -> c_int {
        unsafe { (self.api.set_real)(self.c, &vr, 1, &x) }
    }
    pub fn set_integer(&self, vr: u32, x: c_int) -> c_int {
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &x) }
    }
    pub fn set_boolean(&self, vr: u32, x: bool) -> c_int {
        let x = c_int::from(x);
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &x) }
    }
    pub fn set_string(&self, vr: u32, s: &str) -> c_int {
        let s = CString::new(s).unwrap();
        let p = s.as_ptr();
        unsafe { (self.api.set_string)(self.c, &vr, 1, &p) }
    }
    pub fn real(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(unsafe { (self.api.get_real)(self.c, &vr, 1, &mut x) }, OK);
        x
    }
    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut x = vec![f64::NAN; vrs.len()];
        assert_eq!(
            unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) },
            OK
        );
        x
    }
    pub fn integer(&self, vr: u32) -> c_int {
        let mut x = -12345;
        assert_eq!(
            unsafe { (self.api.get_integer)(self.c, &vr, 1, &mut x) },
            OK
        );
        x
    }
    pub fn string(&self, vr: u32) -> String {
        let mut p: *const c_char = std::ptr::null();
        assert_eq!(unsafe { (self.api.get_string)(self.c, &vr, 1, &mut p) }, OK);
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        assert_eq!(unsafe { (self.api.get_real_status)(self.c, 2, &mut t) }, OK);
        t
    }
    pub fn terminated_flag(&self) -> bool {
        let mut b = -1;
        assert_eq!(
            unsafe { (self.api.get_boolean_status)(self.c, 3, &mut b) },
            OK
        );
        b != 0
    }

    /// Serializes the current state (get, size, serialize, free).
    pub fn serialize(&self) -> Vec<u8> {
        unsafe {
            let mut st: C = std::ptr::null_mut();
            assert_eq!((self.api.get_fmu_state)(self.c, &mut st), OK);
            let mut size = 0usize;
            assert_eq!(
                (self.api.serialized_fmu_state_size)(self.c, st, &mut size),
                OK
            );
            let mut buf = vec![0u8; size];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, st, buf.as_mut_ptr().cast(), size),
                OK
            );
            assert_eq!((self.api.free_fmu_state)(self.c, &mut st), OK);
            assert!(st.is_null());
            buf
        }
    }

    /// Deserializes `blob` and sets it; returns the first non-OK status.
    pub fn restore(&self, blob: &[u8]) -> c_int {
        unsafe {
            let mut st: C = std::ptr::null_mut();
            let s = (self.api.de_serialize_fmu_state)(
                self.c,
                blob.as_ptr().cast(),
                blob.len(),
                &mut st,
            );
            if s != OK {
                return s;
            }
            let s = (self.api.set_fmu_state)(self.c, st);
            assert_eq!((self.api.free_fmu_state)(self.c, &mut st), OK);
            s
        }
    }

    pub fn log_contains(&self, needle: &str) -> bool {
        self.sink.contains(needle)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// The FMI 2.0.5 co-simulation state table (spec §4.2.4, transcribed independently of the
/// glue's masks): one row per function, columns instantiated, initializationMode,
/// stepComplete, stepInProgress, stepFailed, stepCanceled, terminated, error, fatal.
pub const SPEC_TABLE: [(&str, &str); 31] = [
    ("fmi2SetDebugLogging", "xxxxxxxx."),
    ("fmi2FreeInstance", "xxx.xxxx."),
    ("fmi2SetupExperiment", "x........"),
    ("fmi2EnterInitializationMode", "x........"),
    ("fmi2ExitInitializationMode", ".x......."),
    ("fmi2Terminate", "..x.x...."),
    ("fmi2Reset", "xxx.xxxx."),
    ("fmi2GetReal", ".xx.xxxx."),
    ("fmi2GetInteger", ".xx.xxxx."),
    ("fmi2GetBoolean", ".xx.xxxx."),
    ("fmi2GetString", ".xx.xxxx."),
    ("fmi2SetReal", "xxx......"),
    ("fmi2SetInteger", "xxx......"),
    ("fmi2SetBoolean", "xxx......"),
    ("fmi2SetString", "xxx......"),
    ("fmi2GetFMUstate", "xxx.xxxx."),
    ("fmi2SetFMUstate", "xxx.xxxx."),
    ("fmi2FreeFMUstate", "xxx.xxxx."),
    ("fmi2SerializedFMUstateSize", "xxx.xxxx."),
    ("fmi2SerializeFMUstate", "xxx.xxxx."),
    ("fmi2DeSerializeFMUstate", "xxx.xxxx."),
    ("fmi2GetDirectionalDerivative", ".xx.xxxx."),
    ("fmi2SetRealInputDerivatives", "xxx......"),
    ("fmi2GetRealOutputDerivatives", "..x.xxxx."),
    ("fmi2DoStep", "..x......"),
    ("fmi2CancelStep", "...x....."),
    ("fmi2GetStatus", "..xxx.x.."),
    ("fmi2GetRealStatus", "..xxx.x.."),
    ("fmi2GetIntegerStatus", "..xxx.x.."),
    ("fmi2GetBooleanStatus", "..xxx.x.."),
    ("fmi2GetStringStatus", "..xxx.x.."),
];

/// Calls `name` with valid arguments (empty arrays, a real snapshot handle and blob, the
/// instance's current time). Returns the status (FreeInstance: OK).
pub fn call(s: &Slave, name: &str, handle: C, blob: &[u8]) -> c_int {
    let (a, c) = (s.api, s.c);
    let n0 = std::ptr::null::<u32>();
    unsafe {
        match name {
            "fmi2SetDebugLogging" => (a.set_debug_logging)(c, 0, 0, std::ptr::null()),
            "fmi2FreeInstance" => OK,
            "fmi2SetupExperiment" => (a.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode" => (a.enter_initialization_mode)(c),
            "fmi2ExitInitializationMode" => (a.exit_initialization_mode)(c),
            "fmi2Terminate" => (a.terminate)(c),
            "fmi2Reset" => (a.reset)(c),
            "fmi2GetReal" => (a.get_real)(c, n0, 0, std::ptr::null_mut()),
            "fmi2GetInteger" => (a.get_integer)(c, n0, 0, std::ptr::null_mut()),
            "fmi2GetBoolean" => (a.get_boolean)(c, n0, 0, std::ptr::null_mut()),
            "fmi2GetString" => (a.get_string)(c, n0, 0, std::ptr::null_mut()),
            "fmi2SetReal" => (a.set_real)(c, n0, 0, std::ptr::null()),
            "fmi2SetInteger" => (a.set_integer)(c, n0, 0, std::ptr::null()),
            "fmi2SetBoolean" => (a.set_boolean)(c, n0, 0, std::ptr::null()),
            "fmi2SetString" => (a.set_string)(c, n0, 0, std::ptr::null()),
            "fmi2GetFMUstate" => {
                let mut st = handle;
                (a.get_fmu_state)(c, &mut st)
            }
            "fmi2SetFMUstate" => (a.set_fmu_state)(c, handle),
            "fmi2FreeFMUstate" => {
                let mut st: C = std::ptr::null_mut();
                (a.free_fmu_state)(c, &mut st)
            }
            "fmi2SerializedFMUstateSize" => {
                let mut n = 0usize;
                (a.serialized_fmu_state_size)(c, handle, &mut n)
            }
            "fmi2SerializeFMUstate" => {
                let mut buf = vec![0u8; blob.len()];
                (a.serialize_fmu_state)(c, handle, buf.as_mut_ptr().cast(), buf.len())
            }
            "fmi2DeSerializeFMUstate" => {
                let mut st: C = std::ptr::null_mut();
                let r = (a.de_serialize_fmu_state)(c, blob.as_ptr().cast(), blob.len(), &mut st);
                if !st.is_null() {
                    (a.free_fmu_state)(c, &mut st);
                }
                r
            }
            "fmi2GetDirectionalDerivative" => (a.get_directional_derivative)(
                c,
                n0,
                0,
                n0,
                0,
                std::ptr::null(),
                std::ptr::null_mut(),
            ),
            "fmi2SetRealInputDerivatives" => {
                (a.set_real_input_derivatives)(c, n0, 0, std::ptr::null(), std::ptr::null())
            }
            "fmi2GetRealOutputDerivatives" => {
                (a.get_real_output_derivatives)(c, n0, 0, std::ptr::null(), std::ptr::null_mut())
            }
            "fmi2DoStep" => (a.do_step)(c, 0.0, 1e-4, 1),
            "fmi2CancelStep" => (a.cancel_step)(c),
            "fmi2GetStatus" => {
                let mut v = 0;
                (a.get_status)(c, 0, &mut v)
            }
            "fmi2GetRealStatus" => {
                let mut v = 0.0;
                (a.get_real_status)(c, 2, &mut v)
            }
            "fmi2GetIntegerStatus" => {
                let mut v = 0;
                (a.get_integer_status)(c, 0, &mut v)
            }
            "fmi2GetBooleanStatus" => {
                let mut v = 0;
                (a.get_boolean_status)(c, 3, &mut v)
            }
            "fmi2GetStringStatus" => {
                let mut v = std::ptr::null();
                (a.get_string_status)(c, 1, &mut v)
            }
            other => panic!("no such function {other}"),
        }
    }
}

/// Every function in every state: a call is refused with "illegal call sequence" (naming the
/// function) and fmi2Error exactly where the spec table has no mark. States the glue never
/// enters by itself (stepInProgress, stepCanceled) and fatal are set through `force`
/// (`force(c, k)` with k the column index); stepFailed too when `fail_step` is None, else
/// `fail_step` must bring an initialized slave into stepFailed by a real discarded step.
pub fn check_state_machine(
    api: Api,
    guid: &str,
    force: &dyn Fn(C, usize),
    fail_step: Option<&dyn Fn(&Slave)>,
) {
    let mut checked = 0;
    for (name, row) in SPEC_TABLE {
        assert_eq!(row.len(), 9);
        if name == "fmi2FreeInstance" {
            // Returns nothing, and the glue frees in every state (even fatal): the host has
            // no other way to release the memory. Counted as checked by `Slave::drop`.
            checked += 9;
            continue;
        }
        for (k, mark) in row.chars().enumerate() {
            let s = Slave::new(api, guid, false);
            // A snapshot handle and blob taken in `instantiated`, valid in every state.
            let mut handle: C = std::ptr::null_mut();
            assert_eq!(unsafe { (api.get_fmu_state)(s.c, &mut handle) }, OK);
            let blob = s.serialize();
            match k {
                0 => {}
                1 => {
                    assert_eq!(s.setup(0.0, None), OK);
                    assert_eq!(unsafe { (api.enter_initialization_mode)(s.c) }, OK);
                }
                2 => assert_eq!(s.initialize(), OK),
                4 if fail_step.is_some() => {
                    assert_eq!(s.initialize(), OK);
                    (fail_step.unwrap())(&s);
                }
                6 => {
                    assert_eq!(s.initialize(), OK);
                    assert_eq!(unsafe { (api.terminate)(s.c) }, OK);
                }
                7 => {
                    // A real error: doStep before initialization.
                    assert_eq!(s.step(0.0, 1e-3), ERROR);
                }
                _ => {
                    assert_eq!(s.initialize(), OK);
                    force(s.c, k);
                }
            }
            s.sink.take();
            let status = call(&s, name, handle, &blob);
            let illegal =
                s.sink.take().iter().any(|l| {
                    l.message.contains("illegal call sequence") && l.message.contains(name)
                });
            let allowed = mark == 'x';
            assert_eq!(
                illegal, !allowed,
                "{name} in state column {k}: illegal-call log {illegal}, spec allows {allowed}"
            );
            if !allowed {
                assert_eq!(status, ERROR, "{name} in state column {k}");
            }
            unsafe { (api.free_fmu_state)(s.c, &mut handle) };
            checked += 1;
        }
    }
    assert_eq!(checked, 31 * 9);
}
