//! C types of the FMI 2.0 API for the x86_64 "default" platform (`fmi2TypesPlatform.h`).

use core::ffi::{c_char, c_int, c_void};

/// `fmi2Component`: the opaque instance pointer handed to the host.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's opaque pointer passed back to its callbacks.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque snapshot pointer.
pub type FmuStatePtr = *mut c_void;
/// `fmi2Status` (a C enum, passed as `int`).
pub type RawStatus = c_int;

/// `fmi2Status` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// `fmi2OK`
    Ok = 0,
    /// `fmi2Warning`
    Warning = 1,
    /// `fmi2Discard`
    Discard = 2,
    /// `fmi2Error`
    Error = 3,
    /// `fmi2Fatal`
    Fatal = 4,
    /// `fmi2Pending` (never produced: this FMU does not step asynchronously)
    Pending = 5,
}

impl Status {
    /// The C value.
    pub const fn raw(self) -> RawStatus {
        self as RawStatus
    }

    /// Name as the FMI headers spell it, for log messages.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type`: `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type`: `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`: `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
/// `fmi2StatusKind`: `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: c_int = 1;
/// `fmi2StatusKind`: `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2StatusKind`: `fmi2Terminated`.
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2True` (`fmi2Boolean` is a C `int`, not a `bool`).
pub const FMI2_TRUE: c_int = 1;
/// `fmi2False`.
pub const FMI2_FALSE: c_int = 0;

/// `fmi2CallbackLogger`. It is C-variadic (printf-style); the glue always calls it with the
/// format `"%s"` and the message as the only vararg, so a `%` in a message is never
/// interpreted.
pub type Logger = unsafe extern "C" fn(
    ComponentEnvironment,
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    ...
);

/// `fmi2CallbackFunctions`, laid out as the C struct (`#pragma pack(8)` gives the natural
/// x86_64 layout). Copied by value at `fmi2Instantiate`: the spec only guarantees the struct
/// pointer for the duration of that call.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CallbackFunctions {
    /// Message sink; may be NULL (then nothing is logged).
    pub logger: Option<Logger>,
    /// Unused: the FMU declares `canNotUseMemoryManagementFunctions="true"`.
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Unused, see `allocate_memory`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Only meaningful for asynchronous steps, which this FMU never does.
    pub step_finished: Option<unsafe extern "C" fn(ComponentEnvironment, c_int)>,
    /// Passed back to `logger`.
    pub component_environment: ComponentEnvironment,
}
