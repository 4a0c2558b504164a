//! The generic bodies of the 75 `fmi3*` exports that [`export_fmi3!`](crate::export_fmi3)
//! generates. Each one: catches panics (→ `fmi3Fatal`, or NULL for instantiate), returns
//! `fmi3Error` for a NULL instance, checks the state machine (an illegal call logs "illegal
//! call sequence" with the function's name and leaves the instance in Terminated), builds
//! slices only after NULL checks (`n == 0` never touches a pointer), checks `nValues`
//! against the value references, and logs every failure with the function's name.
//!
//! # Safety
//! All functions are `unsafe`: the host must pass an instance returned by
//! `instantiate_co_simulation::<M>` for the same `M` and not yet freed, and arrays valid for
//! the given lengths, as the FMI 3.0 standard requires.

use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use crate::ffi::{RawStatus, Status};
use crate::fmi3::instance::{Instance3, LogMessage, Type3, send_log3};
use crate::fmi3::state::{Function3, State3};
use crate::fmi3::variable::{Fmi3Model, instantiation_token};
use crate::instance::{Failure, Res, fail};
use crate::variable::validate_table;

/// `fmi3Instance`.
pub type Instance = *mut c_void;
/// `fmi3FMUState`.
pub type FmuStatePtr = *mut c_void;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Null instance check, panic guard, state-machine check, failure logging.
///
/// # Safety
/// `c` is NULL or a live `Instance3<M>`.
unsafe fn guard<M: Fmi3Model>(
    c: Instance,
    name: &str,
    function: Option<Function3>,
    body: impl FnOnce(&mut Instance3<M>) -> Res,
) -> RawStatus {
    if c.is_null() {
        return Status::Error.raw();
    }
    let ptr = c.cast::<Instance3<M>>();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: non-null and, by the caller's contract, a live instance of this model.
        let inst = unsafe { &mut *ptr };
        if inst.state == State3::Fatal {
            inst.log(
                Status::Error,
                &format!(
                    "{name}: the instance had a fatal error; only fmi3FreeInstance is allowed"
                ),
            );
            return Status::Error;
        }
        if let Some(f) = function
            && !f.allowed_in(inst.state)
        {
            inst.log(
                Status::Error,
                &format!(
                    "{name}: illegal call sequence (instance is in {})",
                    inst.state.name()
                ),
            );
            inst.after_failure(Status::Error);
            return Status::Error;
        }
        match body(inst) {
            Ok(status) => status,
            Err(failure) => {
                inst.log(failure.status, &format!("{name}: {}", failure.message));
                // Unsupported functions too: the standard sends every fmi3Error in FMU State
                // Settable to Terminated, and a master that goes on after one is at fault.
                inst.after_failure(failure.status);
                failure.status
            }
        }
    }));
    match outcome {
        Ok(status) => status.raw(),
        Err(payload) => {
            let msg = panic_message(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above; the panicking borrow has ended.
                let inst = unsafe { &mut *ptr };
                inst.state = State3::Fatal;
                inst.log(Status::Fatal, &format!("{name}: internal panic: {msg}"));
            }));
            Status::Fatal.raw()
        }
    }
}

/// `(&[u32], &mut [T])` from C arrays, NULL-checked; zero lengths give empty slices.
///
/// # Safety
/// Non-null pointers must be valid for their lengths.
unsafe fn slices<'a, T>(
    vr: *const u32,
    n_vr: usize,
    values: *mut T,
    n_values: usize,
) -> Result<(&'a [u32], &'a mut [T]), Failure> {
    let vrs: &[u32] = if n_vr == 0 {
        &[]
    } else if vr.is_null() {
        return Err(fail(format!(
            "valueReferences is NULL but nValueReferences = {n_vr}"
        )));
    } else {
        // SAFETY: non-null, valid for n_vr by contract.
        unsafe { std::slice::from_raw_parts(vr, n_vr) }
    };
    let vals: &mut [T] = if n_values == 0 {
        &mut []
    } else if values.is_null() {
        return Err(fail(format!("values is NULL but nValues = {n_values}")));
    } else {
        // SAFETY: non-null, valid for n_values by contract.
        unsafe { std::slice::from_raw_parts_mut(values, n_values) }
    };
    Ok((vrs, vals))
}

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// See the module docs; `categories` is NULL or valid for `n` C strings.
pub unsafe fn set_debug_logging<M: Fmi3Model>(
    c: Instance,
    logging_on: u8,
    n: usize,
    categories: *const *const c_char,
) -> RawStatus {
    unsafe {
        guard::<M>(
            c,
            "fmi3SetDebugLogging",
            Some(Function3::SetDebugLogging),
            |inst| {
                if n > 0 && categories.is_null() {
                    return Err(fail(format!("categories is NULL but nCategories = {n}")));
                }
                let mut names = Vec::with_capacity(n);
                for i in 0..n {
                    let p = *categories.add(i);
                    if p.is_null() {
                        return Err(fail(format!("categories[{i}] is NULL")));
                    }
                    names.push(CStr::from_ptr(p));
                }
                inst.set_debug_logging(logging_on != 0, &names)
            },
        )
    }
}

/// `fmi3InstantiateCoSimulation`: checks the name, token, flags and table; NULL on any
/// failure, after telling `logMessage` why.
///
/// # Safety
/// String pointers are NULL or valid C strings; `required` valid for `n_required` entries.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    _early_return_allowed: u8,
    _required: *const u32,
    n_required: usize,
    environment: *mut c_void,
    log_message: Option<LogMessage>,
    _intermediate_update: *mut c_void,
) -> Instance {
    let made = catch_unwind(AssertUnwindSafe(|| unsafe {
        let name = if instance_name.is_null() {
            CString::default()
        } else {
            CStr::from_ptr(instance_name).to_owned()
        };
        let refuse = |msg: String| {
            send_log3(
                log_message,
                environment,
                Status::Error,
                c"logStatusError",
                &format!("fmi3InstantiateCoSimulation: {msg}"),
            );
            std::ptr::null_mut::<c_void>()
        };
        if name.as_bytes().is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let expected = instantiation_token::<M>();
        if token.is_null() {
            return refuse("instantiationToken is NULL".into());
        }
        let given = CStr::from_ptr(token).to_string_lossy();
        if given != expected.as_str() {
            return refuse(format!(
                "instantiationToken {given} does not match this binary's {expected} \
                 (model description and binary come from different builds)"
            ));
        }
        if event_mode_used != 0 {
            return refuse(
                "eventModeUsed = true, but the FMU declares hasEventMode=\"false\"".into(),
            );
        }
        if n_required != 0 {
            return refuse(format!(
                "{n_required} requiredIntermediateVariables given, but the FMU declares \
                 providesIntermediateUpdate=\"false\""
            ));
        }
        if let Err(e) = validate_table(M::variables()) {
            return refuse(format!("internal variable table is invalid: {e}"));
        }
        // A plain path with a trailing separator in FMI 3.0 (no file: URI).
        let resource_dir = (!resource_path.is_null())
            .then(|| PathBuf::from(CStr::from_ptr(resource_path).to_string_lossy().as_ref()))
            .filter(|p| p.is_dir());
        match Instance3::<M>::new(
            name,
            environment,
            log_message,
            logging_on != 0,
            resource_dir,
        ) {
            Ok(inst) => Box::into_raw(Box::new(inst)).cast::<c_void>(),
            Err(f) => refuse(f.message),
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: this FMU is
/// co-simulation only; logs why and returns NULL.
///
/// # Safety
/// `log_message` is NULL or a valid callback.
pub unsafe fn instantiate_other<M: Fmi3Model>(
    function: &str,
    interface: &str,
    environment: *mut c_void,
    log_message: Option<LogMessage>,
) -> Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        send_log3(
            log_message,
            environment,
            Status::Error,
            c"logStatusError",
            &format!(
                "{function}: {} implements only Co-Simulation, not {interface}",
                M::MODEL_IDENTIFIER
            ),
        );
    }));
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: NULL is a no-op; allowed in every state.
///
/// # Safety
/// `c` is NULL or a live instance of `M`; it is invalid afterwards.
pub unsafe fn free_instance<M: Fmi3Model>(c: Instance) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: created by Box::into_raw in `instantiate_co_simulation::<M>`, freed only here.
        drop(unsafe { Box::from_raw(c.cast::<Instance3<M>>()) });
    }));
}

/// A function this FMU does not provide: logs `reason` and returns `fmi3Error`, which (as
/// every fmi3Error) leaves the instance in Terminated; nothing else changes.
///
/// # Safety
/// `c` is NULL or a live instance of `M`.
pub unsafe fn unsupported<M: Fmi3Model>(c: Instance, name: &str, reason: &str) -> RawStatus {
    unsafe {
        guard::<M>(c, name, None, |_| {
            Err(fail(format!("not supported: {reason}")))
        })
    }
}

macro_rules! simple {
    ($(#[$doc:meta])* $fn:ident, $name:literal, $function:ident, |$i:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module docs.
        pub unsafe fn $fn<M: Fmi3Model>(c: Instance) -> RawStatus {
            unsafe { guard::<M>(c, $name, Some(Function3::$function), |$i| $body) }
        }
    };
}

simple!(
    /// `fmi3EnterConfigurationMode` (Instantiated → Configuration Mode).
    enter_configuration_mode, "fmi3EnterConfigurationMode", EnterConfigurationMode,
    |i| i.enter_configuration_mode()
);
simple!(
    /// `fmi3ExitConfigurationMode`: the model checks the structural parameters and resizes.
    exit_configuration_mode, "fmi3ExitConfigurationMode", ExitConfigurationMode,
    |i| i.exit_configuration_mode()
);
simple!(
    /// `fmi3ExitInitializationMode` (→ Step Mode).
    exit_initialization_mode, "fmi3ExitInitializationMode", ExitInitializationMode,
    |i| i.exit_initialization_mode()
);
simple!(
    /// `fmi3Terminate`.
    terminate, "fmi3Terminate", Terminate, |i| i.terminate()
);
simple!(
    /// `fmi3Reset`: back to Instantiated with every start value.
    reset, "fmi3Reset", Reset, |i| i.reset()
);

/// `fmi3EnterInitializationMode`: the experiment's start and stop time.
///
/// # Safety
/// See the module docs.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: Instance,
    _tolerance_defined: u8,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: u8,
    stop_time: f64,
) -> RawStatus {
    unsafe {
        guard::<M>(
            c,
            "fmi3EnterInitializationMode",
            Some(Function3::EnterInitializationMode),
            |i| {
                i.enter_initialization_mode(
                    start_time,
                    (stop_time_defined != 0).then_some(stop_time),
                )
            },
        )
    }
}

macro_rules! getter {
    ($fn:ident, $name:literal, $t:ty, $method:ident) => {
        #[doc = concat!("`", $name, "`.")]
        ///
        /// # Safety
        /// See the module docs.
        pub unsafe fn $fn<M: Fmi3Model>(
            c: Instance,
            vr: *const u32,
            n_vr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> RawStatus {
            unsafe {
                guard::<M>(c, $name, Some(Function3::Get), |i| {
                    let (vr, out) = slices(vr, n_vr, values, n_values)?;
                    i.$method(vr, out)
                })
            }
        }
    };
}

macro_rules! setter {
    ($fn:ident, $name:literal, $t:ty, $method:ident) => {
        #[doc = concat!("`", $name, "`: every value is checked before any is applied.")]
        ///
        /// # Safety
        /// See the module docs.
        pub unsafe fn $fn<M: Fmi3Model>(
            c: Instance,
            vr: *const u32,
            n_vr: usize,
            values: *const $t,
            n_values: usize,
        ) -> RawStatus {
            unsafe {
                guard::<M>(c, $name, Some(Function3::Set), |i| {
                    let (vr, x) = slices(vr, n_vr, values.cast_mut(), n_values)?;
                    i.$method(vr, x)
                })
            }
        }
    };
}

getter!(get_float64, "fmi3GetFloat64", f64, get_float64);
getter!(get_int32, "fmi3GetInt32", i32, get_int32);
getter!(get_int64, "fmi3GetInt64", i64, get_int64);
getter!(get_uint64, "fmi3GetUInt64", u64, get_uint64);
getter!(get_boolean, "fmi3GetBoolean", bool, get_boolean);
getter!(get_string, "fmi3GetString", *const c_char, get_string);
setter!(set_float64, "fmi3SetFloat64", f64, set_float64);
setter!(set_int32, "fmi3SetInt32", i32, set_int32);
setter!(set_int64, "fmi3SetInt64", i64, set_int64);
setter!(set_uint64, "fmi3SetUInt64", u64, set_uint64);
// C99 `bool` arrays from the host are read as bytes: a Rust `bool` must hold 0 or 1.
setter!(set_boolean, "fmi3SetBoolean", u8, set_boolean);

/// `fmi3SetString`: the strings are copied before returning.
///
/// # Safety
/// See the module docs.
pub unsafe fn set_string<M: Fmi3Model>(
    c: Instance,
    vr: *const u32,
    n_vr: usize,
    values: *const *const c_char,
    n_values: usize,
) -> RawStatus {
    unsafe {
        guard::<M>(c, "fmi3SetString", Some(Function3::Set), |i| {
            let (vr, x) = slices(vr, n_vr, values.cast_mut(), n_values)?;
            let mut strings = Vec::with_capacity(x.len());
            for (k, p) in x.iter().enumerate() {
                if p.is_null() {
                    return Err(fail(format!("values[{k}] is NULL")));
                }
                let s = CStr::from_ptr(*p)
                    .to_str()
                    .map_err(|_| fail(format!("values[{k}] is not UTF-8")))?;
                strings.push(s);
            }
            i.set_string(vr, &strings)
        })
    }
}

/// Get/Set of a type no variable of this model has (Float32, Int8, …, Binary):
/// `n == 0` is a no-op; otherwise the value reference's real type is named.
///
/// # Safety
/// See the module docs.
pub unsafe fn no_such_type<M: Fmi3Model>(
    c: Instance,
    name: &str,
    get: bool,
    ty: Type3,
    vr: *const u32,
    n_vr: usize,
    n_values: usize,
) -> RawStatus {
    let function = if get { Function3::Get } else { Function3::Set };
    unsafe {
        guard::<M>(c, name, Some(function), |i| {
            let (vr, _) = slices::<u8>(vr, n_vr, std::ptr::null_mut(), 0)?;
            i.no_such_type(vr, ty, n_values)
        })
    }
}

/// `fmi3DoStep`: writes all four out-arguments (no events, no early return;
/// `terminateSimulation` after a discarded step).
///
/// # Safety
/// See the module docs; the out-pointers are NULL or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Fmi3Model>(
    c: Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: u8,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> RawStatus {
    unsafe {
        guard::<M>(c, "fmi3DoStep", Some(Function3::DoStep), |i| {
            for (p, what) in [
                (event_handling_needed.is_null(), "eventHandlingNeeded"),
                (terminate_simulation.is_null(), "terminateSimulation"),
                (early_return.is_null(), "earlyReturn"),
                (last_successful_time.is_null(), "lastSuccessfulTime"),
            ] {
                if p {
                    return Err(fail(format!("{what} is NULL")));
                }
            }
            *event_handling_needed = false;
            *early_return = false;
            *terminate_simulation = false;
            *last_successful_time = i.time();
            let (status, terminate, last) =
                i.do_step(current_communication_point, communication_step_size)?;
            *terminate_simulation = terminate;
            *last_successful_time = last;
            Ok(status)
        })
    }
}

/// The object behind an `fmi3FMUState` pointer.
struct FmuState {
    /// Catches stale or foreign handles (a weak check: a foreign pointer cannot be validated).
    tag: u64,
    bytes: Vec<u8>,
}

const FMU_STATE_TAG: u64 = 0x4649_4d33_5354_4154; // "FIM3STAT"

/// Borrows a state handle after NULL and tag checks.
///
/// # Safety
/// `state` is NULL or a live state from this FMU.
unsafe fn borrow_state<'a>(state: FmuStatePtr) -> Result<&'a mut FmuState, Failure> {
    if state.is_null() {
        return Err(fail("FMUState is NULL"));
    }
    // SAFETY: per contract.
    let s = unsafe { &mut *state.cast::<FmuState>() };
    if s.tag != FMU_STATE_TAG {
        return Err(fail("FMUState does not point to a state of this FMU"));
    }
    Ok(s)
}

/// `fmi3GetFMUState`: allocates when `*state` is NULL, otherwise overwrites it.
///
/// # Safety
/// `state` is NULL or valid; `*state` is NULL or a state from this FMU not yet freed.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: Instance, state: *mut FmuStatePtr) -> RawStatus {
    unsafe {
        guard::<M>(c, "fmi3GetFMUState", Some(Function3::GetFmuState), |i| {
            if state.is_null() {
                return Err(fail("FMUState is NULL"));
            }
            let bytes = i.snapshot();
            if (*state).is_null() {
                let s = FmuState {
                    tag: FMU_STATE_TAG,
                    bytes,
                };
                *state = Box::into_raw(Box::new(s)).cast();
            } else {
                borrow_state(*state)?.bytes = bytes;
            }
            Ok(Status::Ok)
        })
    }
}

/// `fmi3SetFMUState`: restores everything, including the state-machine state.
///
/// # Safety
/// `state` is NULL or a live state from this FMU.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: Instance, state: FmuStatePtr) -> RawStatus {
    unsafe {
        guard::<M>(c, "fmi3SetFMUState", Some(Function3::SetFmuState), |i| {
            let bytes = borrow_state(state)?.bytes.clone();
            i.restore(&bytes)
        })
    }
}

/// `fmi3FreeFMUState`: frees and writes NULL back; NULL is ignored.
///
/// # Safety
/// `state` is NULL or valid; `*state` is NULL or a live state from this FMU.
pub unsafe fn free_fmu_state<M: Fmi3Model>(c: Instance, state: *mut FmuStatePtr) -> RawStatus {
    unsafe {
        guard::<M>(c, "fmi3FreeFMUState", Some(Function3::FreeFmuState), |_| {
            if state.is_null() || (*state).is_null() {
                return Ok(Status::Ok);
            }
            borrow_state(*state)?;
            drop(Box::from_raw((*state).cast::<FmuState>()));
            *state = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `state` is a live state from this FMU; `size` is NULL or valid.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: Instance,
    state: FmuStatePtr,
    size: *mut usize,
) -> RawStatus {
    unsafe {
        guard::<M>(
            c,
            "fmi3SerializedFMUStateSize",
            Some(Function3::SerializedFmuStateSize),
            |_| {
                if size.is_null() {
                    return Err(fail("size is NULL"));
                }
                *size = borrow_state(state)?.bytes.len();
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3SerializeFMUState`: `size` must equal `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `state` is a live state; `buffer` is NULL or valid for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: Instance,
    state: FmuStatePtr,
    buffer: *mut u8,
    size: usize,
) -> RawStatus {
    unsafe {
        guard::<M>(
            c,
            "fmi3SerializeFMUState",
            Some(Function3::SerializeFmuState),
            |_| {
                let s = borrow_state(state)?;
                if buffer.is_null() {
                    return Err(fail("serializedState is NULL"));
                }
                if size != s.bytes.len() {
                    return Err(fail(format!(
                        "size = {size} but the state needs {} bytes",
                        s.bytes.len()
                    )));
                }
                std::ptr::copy_nonoverlapping(s.bytes.as_ptr(), buffer, size);
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3DeserializeFMUState`: validates the blob completely before creating a handle.
///
/// # Safety
/// `buffer` is NULL or valid for `size` bytes; `state` is NULL or valid.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: Instance,
    buffer: *const u8,
    size: usize,
    state: *mut FmuStatePtr,
) -> RawStatus {
    unsafe {
        guard::<M>(
            c,
            "fmi3DeserializeFMUState",
            Some(Function3::DeserializeFmuState),
            |i| {
                if state.is_null() {
                    return Err(fail("FMUState is NULL"));
                }
                let bytes: &[u8] = if size == 0 {
                    &[]
                } else if buffer.is_null() {
                    return Err(fail(format!("serializedState is NULL but size = {size}")));
                } else {
                    std::slice::from_raw_parts(buffer, size)
                };
                i.decode(bytes)?;
                let s = FmuState {
                    tag: FMU_STATE_TAG,
                    bytes: bytes.to_vec(),
                };
                *state = Box::into_raw(Box::new(s)).cast();
                Ok(Status::Ok)
            },
        )
    }
}

/// Test hook: puts an instance into `state` directly.
///
/// # Safety
/// `c` is a live instance of `M`.
#[doc(hidden)]
pub unsafe fn force_state<M: Fmi3Model>(c: Instance, state: State3) {
    // SAFETY: per contract.
    unsafe { (*c.cast::<Instance3<M>>()).state = state }
}

/// In-process access to an instance (tests, benchmarks).
///
/// # Safety
/// `c` is a live instance of `M` and no FMI call runs concurrently.
pub unsafe fn instance_of<'a, M: Fmi3Model>(c: Instance) -> &'a Instance3<M> {
    // SAFETY: per contract.
    unsafe { &*c.cast::<Instance3<M>>() }
}
