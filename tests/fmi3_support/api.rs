//! The 75 FMI 3.0 functions as a table of C function pointers, filled from this test binary's
//! own `fmi3*` exports (`export_fmi3!(GearFmu)`, exactly what the FMI 3.0 cdylib exports) or
//! by `dlsym` from a built binary. Field names are the C names; the signatures are those of
//! `fmi3FunctionTypes.h` (`fmi3Boolean` as a byte where the host passes it in).
#![allow(dead_code, non_snake_case, clippy::type_complexity)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};

use fmi_glue::fmi3::instance::LogMessage;

/// This binary's own exports, the in-process side of [`Api3`].
pub mod exports {
    fmi_glue::export_fmi3!(pitted_gear_pair::fmu::GearFmu);
}

/// A looked-up symbol as the function pointer type `F`.
///
/// # Safety
/// `p` is a function of type `F`.
unsafe fn cast<F: Copy>(p: *mut c_void) -> F {
    assert_eq!(
        size_of::<F>(),
        size_of::<*mut c_void>(),
        "F is a function pointer"
    );
    // SAFETY: same size, and by contract `p` is an `F`.
    unsafe { std::mem::transmute_copy(&p) }
}

/// The 75 functions of an FMI 3.0 binary.
#[derive(Clone, Copy)]
pub struct Api3 {
    pub fmi3GetVersion: unsafe extern "C" fn() -> *const c_char,
    pub fmi3SetDebugLogging:
        unsafe extern "C" fn(*mut c_void, u8, usize, *const *const c_char) -> c_int,
    pub fmi3InstantiateModelExchange: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        *mut c_void,
        Option<LogMessage>,
    ) -> *mut c_void,
    pub fmi3InstantiateCoSimulation: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        u8,
        u8,
        *const u32,
        usize,
        *mut c_void,
        Option<LogMessage>,
        *mut c_void,
    ) -> *mut c_void,
    pub fmi3InstantiateScheduledExecution: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        *mut c_void,
        Option<LogMessage>,
        *mut c_void,
        *mut c_void,
        *mut c_void,
    ) -> *mut c_void,
    pub fmi3FreeInstance: unsafe extern "C" fn(*mut c_void),
    pub fmi3EnterInitializationMode:
        unsafe extern "C" fn(*mut c_void, u8, f64, f64, u8, f64) -> c_int,
    pub fmi3ExitInitializationMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3Terminate: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3Reset: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3EnterConfigurationMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3ExitConfigurationMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3EnterEventMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3GetFloat32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f32, usize) -> c_int,
    pub fmi3SetFloat32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f32, usize) -> c_int,
    pub fmi3GetFloat64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int,
    pub fmi3SetFloat64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int,
    pub fmi3GetInt8: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i8, usize) -> c_int,
    pub fmi3SetInt8:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i8, usize) -> c_int,
    pub fmi3GetUInt8: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut u8, usize) -> c_int,
    pub fmi3SetUInt8:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u8, usize) -> c_int,
    pub fmi3GetInt16:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i16, usize) -> c_int,
    pub fmi3SetInt16:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i16, usize) -> c_int,
    pub fmi3GetUInt16:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut u16, usize) -> c_int,
    pub fmi3SetUInt16:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u16, usize) -> c_int,
    pub fmi3GetInt32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i32, usize) -> c_int,
    pub fmi3SetInt32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i32, usize) -> c_int,
    pub fmi3GetUInt32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut u32, usize) -> c_int,
    pub fmi3SetUInt32:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u32, usize) -> c_int,
    pub fmi3GetInt64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut i64, usize) -> c_int,
    pub fmi3SetInt64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i64, usize) -> c_int,
    pub fmi3GetUInt64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut u64, usize) -> c_int,
    pub fmi3SetUInt64:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u64, usize) -> c_int,
    pub fmi3GetBoolean:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut bool, usize) -> c_int,
    pub fmi3SetBoolean:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u8, usize) -> c_int,
    pub fmi3GetString:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut *const c_char, usize) -> c_int,
    pub fmi3SetString:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const *const c_char, usize) -> c_int,
    pub fmi3GetBinary: unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *mut usize,
        *mut *const u8,
        usize,
    ) -> c_int,
    pub fmi3SetBinary: unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *const usize,
        *const *const u8,
        usize,
    ) -> c_int,
    pub fmi3GetClock: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut bool) -> c_int,
    pub fmi3SetClock: unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u8) -> c_int,
    pub fmi3GetNumberOfVariableDependencies:
        unsafe extern "C" fn(*mut c_void, u32, *mut usize) -> c_int,
    pub fmi3GetVariableDependencies: unsafe extern "C" fn(
        *mut c_void,
        u32,
        *mut usize,
        *mut u32,
        *mut usize,
        *mut c_int,
        usize,
    ) -> c_int,
    pub fmi3GetFMUState: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int,
    pub fmi3SetFMUState: unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int,
    pub fmi3FreeFMUState: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int,
    pub fmi3SerializedFMUStateSize:
        unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int,
    pub fmi3SerializeFMUState:
        unsafe extern "C" fn(*mut c_void, *mut c_void, *mut u8, usize) -> c_int,
    pub fmi3DeserializeFMUState:
        unsafe extern "C" fn(*mut c_void, *const u8, usize, *mut *mut c_void) -> c_int,
    pub fmi3GetDirectionalDerivative: unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> c_int,
    pub fmi3GetAdjointDerivative: unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> c_int,
    pub fmi3GetIntervalDecimal:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, *mut c_int) -> c_int,
    pub fmi3GetIntervalFraction: unsafe extern "C" fn(
        *mut c_void,
        *const u32,
        usize,
        *mut u64,
        *mut u64,
        *mut c_int,
    ) -> c_int,
    pub fmi3GetShiftDecimal:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int,
    pub fmi3GetShiftFraction:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut u64, *mut u64) -> c_int,
    pub fmi3SetIntervalDecimal:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int,
    pub fmi3SetIntervalFraction:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u64, *const u64) -> c_int,
    pub fmi3SetShiftDecimal:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int,
    pub fmi3SetShiftFraction:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const u64, *const u64) -> c_int,
    pub fmi3EvaluateDiscreteStates: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3UpdateDiscreteStates: unsafe extern "C" fn(
        *mut c_void,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int,
    pub fmi3EnterContinuousTimeMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3CompletedIntegratorStep:
        unsafe extern "C" fn(*mut c_void, u8, *mut bool, *mut bool) -> c_int,
    pub fmi3SetTime: unsafe extern "C" fn(*mut c_void, f64) -> c_int,
    pub fmi3SetContinuousStates: unsafe extern "C" fn(*mut c_void, *const f64, usize) -> c_int,
    pub fmi3GetContinuousStateDerivatives:
        unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int,
    pub fmi3GetEventIndicators: unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int,
    pub fmi3GetContinuousStates: unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int,
    pub fmi3GetNominalsOfContinuousStates:
        unsafe extern "C" fn(*mut c_void, *mut f64, usize) -> c_int,
    pub fmi3GetNumberOfEventIndicators: unsafe extern "C" fn(*mut c_void, *mut usize) -> c_int,
    pub fmi3GetNumberOfContinuousStates: unsafe extern "C" fn(*mut c_void, *mut usize) -> c_int,
    pub fmi3EnterStepMode: unsafe extern "C" fn(*mut c_void) -> c_int,
    pub fmi3GetOutputDerivatives:
        unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i32, *mut f64, usize) -> c_int,
    pub fmi3DoStep: unsafe extern "C" fn(
        *mut c_void,
        f64,
        f64,
        u8,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int,
    pub fmi3ActivateModelPartition: unsafe extern "C" fn(*mut c_void, u32, f64) -> c_int,
}

impl Api3 {
    /// This test binary's own exports.
    pub fn in_process() -> Api3 {
        Api3 {
            fmi3GetVersion: exports::fmi3GetVersion,
            fmi3SetDebugLogging: exports::fmi3SetDebugLogging,
            fmi3InstantiateModelExchange: exports::fmi3InstantiateModelExchange,
            fmi3InstantiateCoSimulation: exports::fmi3InstantiateCoSimulation,
            fmi3InstantiateScheduledExecution: exports::fmi3InstantiateScheduledExecution,
            fmi3FreeInstance: exports::fmi3FreeInstance,
            fmi3EnterInitializationMode: exports::fmi3EnterInitializationMode,
            fmi3ExitInitializationMode: exports::fmi3ExitInitializationMode,
            fmi3Terminate: exports::fmi3Terminate,
            fmi3Reset: exports::fmi3Reset,
            fmi3EnterConfigurationMode: exports::fmi3EnterConfigurationMode,
            fmi3ExitConfigurationMode: exports::fmi3ExitConfigurationMode,
            fmi3EnterEventMode: exports::fmi3EnterEventMode,
            fmi3GetFloat32: exports::fmi3GetFloat32,
            fmi3SetFloat32: exports::fmi3SetFloat32,
            fmi3GetFloat64: exports::fmi3GetFloat64,
            fmi3SetFloat64: exports::fmi3SetFloat64,
            fmi3GetInt8: exports::fmi3GetInt8,
            fmi3SetInt8: exports::fmi3SetInt8,
            fmi3GetUInt8: exports::fmi3GetUInt8,
            fmi3SetUInt8: exports::fmi3SetUInt8,
            fmi3GetInt16: exports::fmi3GetInt16,
            fmi3SetInt16: exports::fmi3SetInt16,
            fmi3GetUInt16: exports::fmi3GetUInt16,
            fmi3SetUInt16: exports::fmi3SetUInt16,
            fmi3GetInt32: exports::fmi3GetInt32,
            fmi3SetInt32: exports::fmi3SetInt32,
            fmi3GetUInt32: exports::fmi3GetUInt32,
            fmi3SetUInt32: exports::fmi3SetUInt32,
            fmi3GetInt64: exports::fmi3GetInt64,
            fmi3SetInt64: exports::fmi3SetInt64,
            fmi3GetUInt64: exports::fmi3GetUInt64,
            fmi3SetUInt64: exports::fmi3SetUInt64,
            fmi3GetBoolean: exports::fmi3GetBoolean,
            fmi3SetBoolean: exports::fmi3SetBoolean,
            fmi3GetString: exports::fmi3GetString,
            fmi3SetString: exports::fmi3SetString,
            fmi3GetBinary: exports::fmi3GetBinary,
            fmi3SetBinary: exports::fmi3SetBinary,
            fmi3GetClock: exports::fmi3GetClock,
            fmi3SetClock: exports::fmi3SetClock,
            fmi3GetNumberOfVariableDependencies: exports::fmi3GetNumberOfVariableDependencies,
            fmi3GetVariableDependencies: exports::fmi3GetVariableDependencies,
            fmi3GetFMUState: exports::fmi3GetFMUState,
            fmi3SetFMUState: exports::fmi3SetFMUState,
            fmi3FreeFMUState: exports::fmi3FreeFMUState,
            fmi3SerializedFMUStateSize: exports::fmi3SerializedFMUStateSize,
            fmi3SerializeFMUState: exports::fmi3SerializeFMUState,
            fmi3DeserializeFMUState: exports::fmi3DeserializeFMUState,
            fmi3GetDirectionalDerivative: exports::fmi3GetDirectionalDerivative,
            fmi3GetAdjointDerivative: exports::fmi3GetAdjointDerivative,
            fmi3GetIntervalDecimal: exports::fmi3GetIntervalDecimal,
            fmi3GetIntervalFraction: exports::fmi3GetIntervalFraction,
            fmi3GetShiftDecimal: exports::fmi3GetShiftDecimal,
            fmi3GetShiftFraction: exports::fmi3GetShiftFraction,
            fmi3SetIntervalDecimal: exports::fmi3SetIntervalDecimal,
            fmi3SetIntervalFraction: exports::fmi3SetIntervalFraction,
            fmi3SetShiftDecimal: exports::fmi3SetShiftDecimal,
            fmi3SetShiftFraction: exports::fmi3SetShiftFraction,
            fmi3EvaluateDiscreteStates: exports::fmi3EvaluateDiscreteStates,
            fmi3UpdateDiscreteStates: exports::fmi3UpdateDiscreteStates,
            fmi3EnterContinuousTimeMode: exports::fmi3EnterContinuousTimeMode,
            fmi3CompletedIntegratorStep: exports::fmi3CompletedIntegratorStep,
            fmi3SetTime: exports::fmi3SetTime,
            fmi3SetContinuousStates: exports::fmi3SetContinuousStates,
            fmi3GetContinuousStateDerivatives: exports::fmi3GetContinuousStateDerivatives,
            fmi3GetEventIndicators: exports::fmi3GetEventIndicators,
            fmi3GetContinuousStates: exports::fmi3GetContinuousStates,
            fmi3GetNominalsOfContinuousStates: exports::fmi3GetNominalsOfContinuousStates,
            fmi3GetNumberOfEventIndicators: exports::fmi3GetNumberOfEventIndicators,
            fmi3GetNumberOfContinuousStates: exports::fmi3GetNumberOfContinuousStates,
            fmi3EnterStepMode: exports::fmi3EnterStepMode,
            fmi3GetOutputDerivatives: exports::fmi3GetOutputDerivatives,
            fmi3DoStep: exports::fmi3DoStep,
            fmi3ActivateModelPartition: exports::fmi3ActivateModelPartition,
        }
    }

    /// Looks every function up with `lookup` (e.g. `dlsym`); `Err` names the first missing.
    ///
    /// # Safety
    /// `lookup` must return addresses of functions with the FMI 3.0 signatures.
    pub unsafe fn from_lookup(lookup: impl Fn(&CStr) -> *mut c_void) -> Result<Api3, String> {
        macro_rules! get {
            ($name:ident) => {{
                let name = CString::new(stringify!($name)).unwrap();
                let p = lookup(&name);
                if p.is_null() {
                    return Err(stringify!($name).to_owned());
                }
                // SAFETY: non-null, and the caller vouches for the signature.
                unsafe { cast(p) }
            }};
        }
        Ok(Api3 {
            fmi3GetVersion: get!(fmi3GetVersion),
            fmi3SetDebugLogging: get!(fmi3SetDebugLogging),
            fmi3InstantiateModelExchange: get!(fmi3InstantiateModelExchange),
            fmi3InstantiateCoSimulation: get!(fmi3InstantiateCoSimulation),
            fmi3InstantiateScheduledExecution: get!(fmi3InstantiateScheduledExecution),
            fmi3FreeInstance: get!(fmi3FreeInstance),
            fmi3EnterInitializationMode: get!(fmi3EnterInitializationMode),
            fmi3ExitInitializationMode: get!(fmi3ExitInitializationMode),
            fmi3Terminate: get!(fmi3Terminate),
            fmi3Reset: get!(fmi3Reset),
            fmi3EnterConfigurationMode: get!(fmi3EnterConfigurationMode),
            fmi3ExitConfigurationMode: get!(fmi3ExitConfigurationMode),
            fmi3EnterEventMode: get!(fmi3EnterEventMode),
            fmi3GetFloat32: get!(fmi3GetFloat32),
            fmi3SetFloat32: get!(fmi3SetFloat32),
            fmi3GetFloat64: get!(fmi3GetFloat64),
            fmi3SetFloat64: get!(fmi3SetFloat64),
            fmi3GetInt8: get!(fmi3GetInt8),
            fmi3SetInt8: get!(fmi3SetInt8),
            fmi3GetUInt8: get!(fmi3GetUInt8),
            fmi3SetUInt8: get!(fmi3SetUInt8),
            fmi3GetInt16: get!(fmi3GetInt16),
            fmi3SetInt16: get!(fmi3SetInt16),
            fmi3GetUInt16: get!(fmi3GetUInt16),
            fmi3SetUInt16: get!(fmi3SetUInt16),
            fmi3GetInt32: get!(fmi3GetInt32),
            fmi3SetInt32: get!(fmi3SetInt32),
            fmi3GetUInt32: get!(fmi3GetUInt32),
            fmi3SetUInt32: get!(fmi3SetUInt32),
            fmi3GetInt64: get!(fmi3GetInt64),
            fmi3SetInt64: get!(fmi3SetInt64),
            fmi3GetUInt64: get!(fmi3GetUInt64),
            fmi3SetUInt64: get!(fmi3SetUInt64),
            fmi3GetBoolean: get!(fmi3GetBoolean),
            fmi3SetBoolean: get!(fmi3SetBoolean),
            fmi3GetString: get!(fmi3GetString),
            fmi3SetString: get!(fmi3SetString),
            fmi3GetBinary: get!(fmi3GetBinary),
            fmi3SetBinary: get!(fmi3SetBinary),
            fmi3GetClock: get!(fmi3GetClock),
            fmi3SetClock: get!(fmi3SetClock),
            fmi3GetNumberOfVariableDependencies: get!(fmi3GetNumberOfVariableDependencies),
            fmi3GetVariableDependencies: get!(fmi3GetVariableDependencies),
            fmi3GetFMUState: get!(fmi3GetFMUState),
            fmi3SetFMUState: get!(fmi3SetFMUState),
            fmi3FreeFMUState: get!(fmi3FreeFMUState),
            fmi3SerializedFMUStateSize: get!(fmi3SerializedFMUStateSize),
            fmi3SerializeFMUState: get!(fmi3SerializeFMUState),
            fmi3DeserializeFMUState: get!(fmi3DeserializeFMUState),
            fmi3GetDirectionalDerivative: get!(fmi3GetDirectionalDerivative),
            fmi3GetAdjointDerivative: get!(fmi3GetAdjointDerivative),
            fmi3GetIntervalDecimal: get!(fmi3GetIntervalDecimal),
            fmi3GetIntervalFraction: get!(fmi3GetIntervalFraction),
            fmi3GetShiftDecimal: get!(fmi3GetShiftDecimal),
            fmi3GetShiftFraction: get!(fmi3GetShiftFraction),
            fmi3SetIntervalDecimal: get!(fmi3SetIntervalDecimal),
            fmi3SetIntervalFraction: get!(fmi3SetIntervalFraction),
            fmi3SetShiftDecimal: get!(fmi3SetShiftDecimal),
            fmi3SetShiftFraction: get!(fmi3SetShiftFraction),
            fmi3EvaluateDiscreteStates: get!(fmi3EvaluateDiscreteStates),
            fmi3UpdateDiscreteStates: get!(fmi3UpdateDiscreteStates),
            fmi3EnterContinuousTimeMode: get!(fmi3EnterContinuousTimeMode),
            fmi3CompletedIntegratorStep: get!(fmi3CompletedIntegratorStep),
            fmi3SetTime: get!(fmi3SetTime),
            fmi3SetContinuousStates: get!(fmi3SetContinuousStates),
            fmi3GetContinuousStateDerivatives: get!(fmi3GetContinuousStateDerivatives),
            fmi3GetEventIndicators: get!(fmi3GetEventIndicators),
            fmi3GetContinuousStates: get!(fmi3GetContinuousStates),
            fmi3GetNominalsOfContinuousStates: get!(fmi3GetNominalsOfContinuousStates),
            fmi3GetNumberOfEventIndicators: get!(fmi3GetNumberOfEventIndicators),
            fmi3GetNumberOfContinuousStates: get!(fmi3GetNumberOfContinuousStates),
            fmi3EnterStepMode: get!(fmi3EnterStepMode),
            fmi3GetOutputDerivatives: get!(fmi3GetOutputDerivatives),
            fmi3DoStep: get!(fmi3DoStep),
            fmi3ActivateModelPartition: get!(fmi3ActivateModelPartition),
        })
    }
}
