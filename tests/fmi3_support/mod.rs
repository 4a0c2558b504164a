//! A minimal FMI 3.0 host for the gear FMU's tests: the 75 functions as a table ([`Api3`]),
//! either this test binary's own `fmi3*` exports (the glue's generic bodies for `GearFmu`,
//! exactly what the FMI 3.0 binary exports) or, when `$PGP_CDYLIB_FMI3` names one, a built
//! `libpitted_gear_pair_fmi3.so` loaded with `dlopen` (a file that does not load fails the
//! test); a capturing `logMessage`, and helpers for the usual call sequences.
#![allow(dead_code)]

pub mod api;
#[path = "../shipped/library.rs"]
mod library;

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::{Mutex, OnceLock};

use fmi_glue::fmi3::{self, State3, instantiation_token};
use pitted_gear_pair::fmu::GearFmu;

pub use api::Api3;
use library::Library;

pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;

pub type M = GearFmu;

/// The functions the tests drive: `$PGP_CDYLIB_FMI3`'s, else this binary's own.
///
/// # Panics
/// If `$PGP_CDYLIB_FMI3` names a file that does not load or lacks an `fmi3*` function.
pub fn api3() -> Api3 {
    static SHIPPED: OnceLock<Option<(Library, Api3)>> = OnceLock::new();
    library::shipped(&SHIPPED, "PGP_CDYLIB_FMI3", |lib| {
        // SAFETY: an FMI 3.0 binary exports the functions with their standard signatures.
        unsafe { Api3::from_lookup(|name| lib.symbol(name)) }
            .unwrap_or_else(|missing| panic!("{missing} is not exported"))
    })
    .copied()
    .unwrap_or_else(Api3::in_process)
}

/// Whether the tests drive a shipped binary (its internals, such as a forced Fatal state, are
/// out of reach then).
pub fn driving_shipped_binary() -> bool {
    std::env::var_os("PGP_CDYLIB_FMI3").is_some()
}

/// Value reference in the FMI 3.0 view.
pub fn vr3(name: &str) -> u32 {
    fmi3::value_reference::<M>(name).unwrap_or_else(|| panic!("no FMI 3.0 variable `{name}`"))
}

/// One message the FMU sent to `logMessage`.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine3 {
    pub status: i32,
    pub category: String,
    pub message: String,
}

pub type Sink = Mutex<Vec<LogLine3>>;

pub unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: i32,
    category: *const c_char,
    msg: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let sink = unsafe { &*env.cast::<Sink>() };
    sink.lock().unwrap().push(LogLine3 {
        status,
        category: text(category),
        message: text(msg),
    });
}

/// One FMI 3.0 instance with its log.
pub struct Slave3 {
    pub api: Api3,
    pub c: *mut c_void,
    pub log: Box<Sink>,
}

impl Slave3 {
    pub fn new() -> Slave3 {
        Self::try_new(&instantiation_token::<M>()).expect("instantiate")
    }

    pub fn try_new(token: &str) -> Result<Slave3, Vec<String>> {
        Self::try_new_with(api3(), token, false)
            .map_err(|lines| lines.into_iter().map(|l| l.message).collect())
    }

    /// Instantiates through `api` with `loggingOn = logging_on`; the log lines on a refusal.
    pub fn try_new_with(api: Api3, token: &str, logging_on: bool) -> Result<Slave3, Vec<LogLine3>> {
        let log: Box<Sink> = Box::default();
        let token = CString::new(token).unwrap();
        let env = (&*log as *const Sink).cast_mut().cast::<c_void>();
        let c = unsafe {
            (api.fmi3InstantiateCoSimulation)(
                c"gear3".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                u8::from(logging_on),
                0,
                0,
                std::ptr::null(),
                0,
                env,
                Some(log_message),
                std::ptr::null_mut(),
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Slave3 { api, c, log })
    }

    /// The `instanceEnvironment` this instance's log lines go to.
    pub fn env(&self) -> *mut c_void {
        (&*self.log as *const Sink).cast_mut().cast::<c_void>()
    }

    pub fn take_lines(&self) -> Vec<LogLine3> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }

    pub fn take_log(&self) -> Vec<String> {
        self.take_lines().into_iter().map(|l| l.message).collect()
    }

    pub fn log_contains(&self, needle: &str) -> bool {
        self.log
            .lock()
            .unwrap()
            .iter()
            .any(|l| l.message.contains(needle))
    }

    pub fn enter_init(&self, start: f64) -> i32 {
        unsafe { (self.api.fmi3EnterInitializationMode)(self.c, 0, 0.0, start, 0, 0.0) }
    }

    pub fn initialize(&self) -> i32 {
        assert_eq!(self.enter_init(0.0), OK);
        unsafe { (self.api.fmi3ExitInitializationMode)(self.c) }
    }

    pub fn enter_configuration(&self) -> i32 {
        unsafe { (self.api.fmi3EnterConfigurationMode)(self.c) }
    }

    pub fn exit_configuration(&self) -> i32 {
        unsafe { (self.api.fmi3ExitConfigurationMode)(self.c) }
    }

    pub fn reset(&self) -> i32 {
        unsafe { (self.api.fmi3Reset)(self.c) }
    }

    pub fn terminate(&self) -> i32 {
        unsafe { (self.api.fmi3Terminate)(self.c) }
    }

    /// Sets block.length and block.sample_rate in Configuration Mode.
    pub fn configure(&self, length: u64, rate: f64) -> (i32, i32, i32) {
        let a = self.enter_configuration();
        let b = self.set_uint64(vr3("block.length"), length);
        let c = self.set_float64(&[vr3("block.sample_rate")], &[rate]);
        let d = self.exit_configuration();
        assert_eq!(a, OK);
        (b, c, d)
    }

    pub fn set_float64(&self, vrs: &[u32], x: &[f64]) -> i32 {
        unsafe { (self.api.fmi3SetFloat64)(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }

    pub fn set_uint64(&self, vr: u32, x: u64) -> i32 {
        unsafe { (self.api.fmi3SetUInt64)(self.c, &vr, 1, &x, 1) }
    }

    pub fn set_int32(&self, vr: u32, x: i32) -> i32 {
        unsafe { (self.api.fmi3SetInt32)(self.c, &vr, 1, &x, 1) }
    }

    pub fn get_float64(&self, vrs: &[u32], n_values: usize) -> Result<Vec<f64>, i32> {
        let mut out = vec![0.0; n_values];
        let status = unsafe {
            (self.api.fmi3GetFloat64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values)
        };
        if status == OK { Ok(out) } else { Err(status) }
    }

    pub fn real(&self, name: &str) -> f64 {
        self.get_float64(&[vr3(name)], 1).unwrap()[0]
    }

    pub fn int32(&self, name: &str) -> i32 {
        let vr = vr3(name);
        let mut x = 0;
        assert_eq!(
            unsafe { (self.api.fmi3GetInt32)(self.c, &vr, 1, &mut x, 1) },
            OK
        );
        x
    }

    /// doStep; the status and `terminateSimulation`, `lastSuccessfulTime`.
    pub fn step(&self, t: f64, h: f64) -> (i32, bool, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = unsafe {
            (self.api.fmi3DoStep)(
                self.c,
                t,
                h,
                0,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if status == OK {
            assert!(!event && !early, "no events, no early return");
        }
        (status, terminate, last)
    }

    /// The state-machine state, as the C API shows it: the state a serialized FMU state
    /// records, or Fatal when fmi3GetFMUState is refused (it is legal in every other state).
    /// Changes nothing.
    pub fn state(&self) -> State3 {
        match self.try_serialize() {
            Some(blob) => fmi3::recorded_state(&blob).expect("an FMI3SNAP blob"),
            None => {
                // The refusal's own message is not part of what the test looks at.
                self.log.lock().unwrap().pop();
                State3::Fatal
            }
        }
    }

    /// Serializes the current state (get, size, serialize, free).
    pub fn serialize(&self) -> Vec<u8> {
        self.try_serialize().expect("fmi3GetFMUState refused")
    }

    /// As `serialize`; `None` when fmi3GetFMUState is refused.
    fn try_serialize(&self) -> Option<Vec<u8>> {
        let mut handle: *mut c_void = std::ptr::null_mut();
        unsafe {
            if (self.api.fmi3GetFMUState)(self.c, &mut handle) != OK {
                return None;
            }
            let mut size = 0;
            assert_eq!(
                (self.api.fmi3SerializedFMUStateSize)(self.c, handle, &mut size),
                OK
            );
            let mut blob = vec![0u8; size];
            assert_eq!(
                (self.api.fmi3SerializeFMUState)(self.c, handle, blob.as_mut_ptr(), size),
                OK
            );
            assert_eq!((self.api.fmi3FreeFMUState)(self.c, &mut handle), OK);
            assert!(handle.is_null());
            Some(blob)
        }
    }

    pub fn restore(&self, blob: &[u8]) -> i32 {
        let mut handle: *mut c_void = std::ptr::null_mut();
        unsafe {
            let s =
                (self.api.fmi3DeserializeFMUState)(self.c, blob.as_ptr(), blob.len(), &mut handle);
            if s != OK {
                return s;
            }
            let s = (self.api.fmi3SetFMUState)(self.c, handle);
            assert_eq!((self.api.fmi3FreeFMUState)(self.c, &mut handle), OK);
            s
        }
    }
}

impl Drop for Slave3 {
    fn drop(&mut self) {
        unsafe { (self.api.fmi3FreeInstance)(self.c) }
    }
}
