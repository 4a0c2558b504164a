/// Emits all 75 `fmi3*` functions of FMI 3.0 for one model type, each a one-line call into
/// [`fmi3::capi`](crate::fmi3::capi): the co-simulation ones implemented, every other one
/// logging why it is not supported and returning `fmi3Error` (the standard requires every
/// function to exist). Invoke once per cdylib, never in the same cdylib as
/// [`export_fmi2!`](crate::export_fmi2).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        /// `fmi3GetVersion`: returns `"3.0"`.
        ///
        /// # Safety
        /// Always safe; `unsafe` only because it is a C entry point.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetVersion() -> *const ::core::ffi::c_char {
            $crate::fmi3::capi::get_version()
        }

        /// `fmi3SetDebugLogging`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            instance: *mut ::core::ffi::c_void,
            logging_on: u8,
            n_categories: usize,
            categories: *const *const ::core::ffi::c_char,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::set_debug_logging::<$model>(
                    instance,
                    logging_on,
                    n_categories,
                    categories,
                )
            }
        }

        /// `fmi3InstantiateModelExchange`: co-simulation only, returns NULL.
        ///
        /// # Safety
        /// `log_message` is NULL or a valid callback.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            _instance_name: *const ::core::ffi::c_char,
            _token: *const ::core::ffi::c_char,
            _resource_path: *const ::core::ffi::c_char,
            _visible: u8,
            _logging_on: u8,
            environment: *mut ::core::ffi::c_void,
            log_message: Option<$crate::fmi3::instance::LogMessage>,
        ) -> *mut ::core::ffi::c_void {
            unsafe {
                $crate::fmi3::capi::instantiate_other::<$model>(
                    "fmi3InstantiateModelExchange",
                    "Model Exchange",
                    environment,
                    log_message,
                )
            }
        }

        /// `fmi3InstantiateCoSimulation`: NULL on failure (reason sent to `logMessage`).
        ///
        /// # Safety
        /// Strings NULL or valid C strings; `log_message` NULL or a valid callback.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instance_name: *const ::core::ffi::c_char,
            token: *const ::core::ffi::c_char,
            resource_path: *const ::core::ffi::c_char,
            visible: u8,
            logging_on: u8,
            event_mode_used: u8,
            early_return_allowed: u8,
            required: *const u32,
            n_required: usize,
            environment: *mut ::core::ffi::c_void,
            log_message: Option<$crate::fmi3::instance::LogMessage>,
            intermediate_update: *mut ::core::ffi::c_void,
        ) -> *mut ::core::ffi::c_void {
            unsafe {
                $crate::fmi3::capi::instantiate_co_simulation::<$model>(
                    instance_name,
                    token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required,
                    n_required,
                    environment,
                    log_message,
                    intermediate_update,
                )
            }
        }

        /// `fmi3InstantiateScheduledExecution`: co-simulation only, returns NULL.
        ///
        /// # Safety
        /// `log_message` is NULL or a valid callback.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            _instance_name: *const ::core::ffi::c_char,
            _token: *const ::core::ffi::c_char,
            _resource_path: *const ::core::ffi::c_char,
            _visible: u8,
            _logging_on: u8,
            environment: *mut ::core::ffi::c_void,
            log_message: Option<$crate::fmi3::instance::LogMessage>,
            _clock_update: *mut ::core::ffi::c_void,
            _lock_preemption: *mut ::core::ffi::c_void,
            _unlock_preemption: *mut ::core::ffi::c_void,
        ) -> *mut ::core::ffi::c_void {
            unsafe {
                $crate::fmi3::capi::instantiate_other::<$model>(
                    "fmi3InstantiateScheduledExecution",
                    "Scheduled Execution",
                    environment,
                    log_message,
                )
            }
        }

        /// `fmi3FreeInstance`: NULL is a no-op.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; it is invalid afterwards.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut ::core::ffi::c_void) {
            unsafe { $crate::fmi3::capi::free_instance::<$model>(instance) }
        }

        /// `fmi3EnterInitializationMode`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            instance: *mut ::core::ffi::c_void,
            tolerance_defined: u8,
            tolerance: f64,
            start_time: f64,
            stop_time_defined: u8,
            stop_time: f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::enter_initialization_mode::<$model>(
                    instance,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }

        /// `fmi3ExitInitializationMode`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::exit_initialization_mode::<$model>(instance) }
        }

        /// `fmi3Terminate`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3Terminate(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::terminate::<$model>(instance) }
        }

        /// `fmi3Reset`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3Reset(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::reset::<$model>(instance) }
        }

        /// `fmi3EnterConfigurationMode`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::enter_configuration_mode::<$model>(instance) }
        }

        /// `fmi3ExitConfigurationMode`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::exit_configuration_mode::<$model>(instance) }
        }

        /// `fmi3EnterEventMode`: not supported (the FMU declares hasEventMode=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterEventMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3EnterEventMode",
                    "the FMU declares hasEventMode=false",
                )
            }
        }

        /// `fmi3GetFloat32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFloat32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut f32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetFloat32",
                    true,
                    $crate::fmi3::Type3::Float32,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetFloat32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFloat32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const f32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetFloat32",
                    false,
                    $crate::fmi3::Type3::Float32,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetFloat64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFloat64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut f64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::get_float64::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3SetFloat64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFloat64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const f64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::set_float64::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3GetInt8`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt8(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut i8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetInt8",
                    true,
                    $crate::fmi3::Type3::Int8,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetInt8`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt8(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const i8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetInt8",
                    false,
                    $crate::fmi3::Type3::Int8,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetUInt8`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt8(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut u8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetUInt8",
                    true,
                    $crate::fmi3::Type3::UInt8,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetUInt8`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt8(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const u8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetUInt8",
                    false,
                    $crate::fmi3::Type3::UInt8,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetInt16`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt16(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut i16,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetInt16",
                    true,
                    $crate::fmi3::Type3::Int16,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetInt16`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt16(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const i16,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetInt16",
                    false,
                    $crate::fmi3::Type3::Int16,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetUInt16`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt16(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut u16,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetUInt16",
                    true,
                    $crate::fmi3::Type3::UInt16,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetUInt16`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt16(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const u16,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetUInt16",
                    false,
                    $crate::fmi3::Type3::UInt16,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetInt32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut i32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::get_int32::<$model>(instance, vr, n_vr, values, n_values) }
        }

        /// `fmi3SetInt32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const i32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::set_int32::<$model>(instance, vr, n_vr, values, n_values) }
        }

        /// `fmi3GetUInt32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *mut u32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetUInt32",
                    true,
                    $crate::fmi3::Type3::UInt32,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetUInt32`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt32(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _values: *const u32,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetUInt32",
                    false,
                    $crate::fmi3::Type3::UInt32,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetInt64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut i64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::get_int64::<$model>(instance, vr, n_vr, values, n_values) }
        }

        /// `fmi3SetInt64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const i64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::set_int64::<$model>(instance, vr, n_vr, values, n_values) }
        }

        /// `fmi3GetUInt64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut u64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::get_uint64::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3SetUInt64`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt64(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const u64,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::set_uint64::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3GetBoolean`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetBoolean(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut bool,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::get_boolean::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3SetBoolean`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetBoolean(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const u8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::set_boolean::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3GetString`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetString(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *mut *const ::core::ffi::c_char,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::get_string::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3SetString`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetString(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            values: *const *const ::core::ffi::c_char,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::set_string::<$model>(instance, vr, n_vr, values, n_values)
            }
        }

        /// `fmi3GetBinary`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetBinary(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _sizes: *mut usize,
            _values: *mut *const u8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3GetBinary",
                    true,
                    $crate::fmi3::Type3::Binary,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3SetBinary`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetBinary(
            instance: *mut ::core::ffi::c_void,
            vr: *const u32,
            n_vr: usize,
            _sizes: *const usize,
            _values: *const *const u8,
            n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::no_such_type::<$model>(
                    instance,
                    "fmi3SetBinary",
                    false,
                    $crate::fmi3::Type3::Binary,
                    vr,
                    n_vr,
                    n_values,
                )
            }
        }

        /// `fmi3GetClock`: not supported (the FMU has no clocks, and clocks are read and
        /// set only in Event Mode, which it never enters); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetClock(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _values: *mut bool,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetClock",
                    "the FMU has no clocks (fmi3GetClock belongs to Event Mode, and the FMU \
                     declares hasEventMode=false)",
                )
            }
        }

        /// `fmi3SetClock`: not supported (the FMU has no clocks, and clocks are read and
        /// set only in Event Mode, which it never enters); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetClock(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _values: *const u8,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetClock",
                    "the FMU has no clocks (fmi3SetClock belongs to Event Mode, and the FMU \
                     declares hasEventMode=false)",
                )
            }
        }

        /// `fmi3GetNumberOfVariableDependencies`: not supported (providesPerElementDependencies=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
            instance: *mut ::core::ffi::c_void,
            _vr: u32,
            _n: *mut usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetNumberOfVariableDependencies",
                    "providesPerElementDependencies=false",
                )
            }
        }

        /// `fmi3GetVariableDependencies`: not supported (providesPerElementDependencies=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetVariableDependencies(
            instance: *mut ::core::ffi::c_void,
            _dependent: u32,
            _element_indices_of_dependent: *mut usize,
            _independents: *mut u32,
            _element_indices_of_independents: *mut usize,
            _kinds: *mut ::core::ffi::c_int,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetVariableDependencies",
                    "providesPerElementDependencies=false",
                )
            }
        }

        /// `fmi3GetFMUState`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFMUState(
            instance: *mut ::core::ffi::c_void,
            state: *mut *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::get_fmu_state::<$model>(instance, state) }
        }

        /// `fmi3SetFMUState`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFMUState(
            instance: *mut ::core::ffi::c_void,
            state: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::set_fmu_state::<$model>(instance, state) }
        }

        /// `fmi3FreeFMUState`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            instance: *mut ::core::ffi::c_void,
            state: *mut *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe { $crate::fmi3::capi::free_fmu_state::<$model>(instance, state) }
        }

        /// `fmi3SerializedFMUStateSize`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            instance: *mut ::core::ffi::c_void,
            state: *mut ::core::ffi::c_void,
            size: *mut usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::serialized_fmu_state_size::<$model>(instance, state, size)
            }
        }

        /// `fmi3SerializeFMUState`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            instance: *mut ::core::ffi::c_void,
            state: *mut ::core::ffi::c_void,
            buffer: *mut u8,
            size: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::serialize_fmu_state::<$model>(instance, state, buffer, size)
            }
        }

        /// `fmi3DeserializeFMUState`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            instance: *mut ::core::ffi::c_void,
            buffer: *const u8,
            size: usize,
            state: *mut *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::deserialize_fmu_state::<$model>(instance, buffer, size, state)
            }
        }

        /// `fmi3GetDirectionalDerivative`: not supported (providesDirectionalDerivatives=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
            instance: *mut ::core::ffi::c_void,
            _unknowns: *const u32,
            _n_unknowns: usize,
            _knowns: *const u32,
            _n_knowns: usize,
            _seed: *const f64,
            _n_seed: usize,
            _sensitivity: *mut f64,
            _n_sensitivity: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetDirectionalDerivative",
                    "providesDirectionalDerivatives=false",
                )
            }
        }

        /// `fmi3GetAdjointDerivative`: not supported (providesAdjointDerivatives=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(
            instance: *mut ::core::ffi::c_void,
            _unknowns: *const u32,
            _n_unknowns: usize,
            _knowns: *const u32,
            _n_knowns: usize,
            _seed: *const f64,
            _n_seed: usize,
            _sensitivity: *mut f64,
            _n_sensitivity: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetAdjointDerivative",
                    "providesAdjointDerivatives=false",
                )
            }
        }

        /// `fmi3GetIntervalDecimal`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _intervals: *mut f64,
            _qualifiers: *mut ::core::ffi::c_int,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetIntervalDecimal",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3GetIntervalFraction`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetIntervalFraction(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _counters: *mut u64,
            _resolutions: *mut u64,
            _qualifiers: *mut ::core::ffi::c_int,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetIntervalFraction",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3GetShiftDecimal`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetShiftDecimal(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _shifts: *mut f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetShiftDecimal",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3GetShiftFraction`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetShiftFraction(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _counters: *mut u64,
            _resolutions: *mut u64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetShiftFraction",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3SetIntervalDecimal`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _intervals: *const f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetIntervalDecimal",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3SetIntervalFraction`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetIntervalFraction(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _counters: *const u64,
            _resolutions: *const u64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetIntervalFraction",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3SetShiftDecimal`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetShiftDecimal(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _shifts: *const f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetShiftDecimal",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3SetShiftFraction`: not supported (the FMU has no clocks); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetShiftFraction(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _counters: *const u64,
            _resolutions: *const u64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetShiftFraction",
                    "the FMU has no clocks",
                )
            }
        }

        /// `fmi3EvaluateDiscreteStates`: not supported (providesEvaluateDiscreteStates=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3EvaluateDiscreteStates",
                    "providesEvaluateDiscreteStates=false",
                )
            }
        }

        /// `fmi3UpdateDiscreteStates`: not supported (the FMU declares hasEventMode=false); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            instance: *mut ::core::ffi::c_void,
            _discrete_states_need_update: *mut bool,
            _terminate_simulation: *mut bool,
            _nominals_changed: *mut bool,
            _values_changed: *mut bool,
            _next_event_time_defined: *mut bool,
            _next_event_time: *mut f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3UpdateDiscreteStates",
                    "the FMU declares hasEventMode=false",
                )
            }
        }

        /// `fmi3EnterContinuousTimeMode`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3EnterContinuousTimeMode",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3CompletedIntegratorStep`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            instance: *mut ::core::ffi::c_void,
            _no_set_prior: u8,
            _enter_event_mode: *mut bool,
            _terminate_simulation: *mut bool,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3CompletedIntegratorStep",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3SetTime`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetTime(
            instance: *mut ::core::ffi::c_void,
            _time: f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetTime",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3SetContinuousStates`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            instance: *mut ::core::ffi::c_void,
            _states: *const f64,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3SetContinuousStates",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetContinuousStateDerivatives`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            instance: *mut ::core::ffi::c_void,
            _derivatives: *mut f64,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetContinuousStateDerivatives",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetEventIndicators`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            instance: *mut ::core::ffi::c_void,
            _indicators: *mut f64,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetEventIndicators",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetContinuousStates`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            instance: *mut ::core::ffi::c_void,
            _states: *mut f64,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetContinuousStates",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetNominalsOfContinuousStates`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            instance: *mut ::core::ffi::c_void,
            _nominals: *mut f64,
            _n: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetNominalsOfContinuousStates",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetNumberOfEventIndicators`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            instance: *mut ::core::ffi::c_void,
            _n: *mut usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetNumberOfEventIndicators",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3GetNumberOfContinuousStates`: not supported (a Model Exchange function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            instance: *mut ::core::ffi::c_void,
            _n: *mut usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetNumberOfContinuousStates",
                    "a Model Exchange function, not available in Co-Simulation",
                )
            }
        }

        /// `fmi3EnterStepMode`: not supported (the FMU declares hasEventMode=false, so it never leaves Step Mode); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterStepMode(
            instance: *mut ::core::ffi::c_void,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3EnterStepMode",
                    "the FMU declares hasEventMode=false, so it never leaves Step Mode",
                )
            }
        }

        /// `fmi3GetOutputDerivatives`: not supported (maxOutputDerivativeOrder=0); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(
            instance: *mut ::core::ffi::c_void,
            _vr: *const u32,
            _n_vr: usize,
            _orders: *const i32,
            _values: *mut f64,
            _n_values: usize,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3GetOutputDerivatives",
                    "maxOutputDerivativeOrder=0",
                )
            }
        }

        /// `fmi3DoStep`.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3DoStep(
            instance: *mut ::core::ffi::c_void,
            current_communication_point: f64,
            communication_step_size: f64,
            no_set_fmu_state_prior: u8,
            event_handling_needed: *mut bool,
            terminate_simulation: *mut bool,
            early_return: *mut bool,
            last_successful_time: *mut f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::do_step::<$model>(
                    instance,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
            }
        }

        /// `fmi3ActivateModelPartition`: not supported (a Scheduled Execution function, not available in Co-Simulation); returns fmi3Error.
        ///
        /// # Safety
        /// `instance` is NULL or a live instance; pointers NULL or valid for their lengths.
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(
            instance: *mut ::core::ffi::c_void,
            _clock_reference: u32,
            _activation_time: f64,
        ) -> ::core::ffi::c_int {
            unsafe {
                $crate::fmi3::capi::unsupported::<$model>(
                    instance,
                    "fmi3ActivateModelPartition",
                    "a Scheduled Execution function, not available in Co-Simulation",
                )
            }
        }
    };
}

/// The names of the 75 functions [`export_fmi3!`] emits, in `fmi3Functions.h` order of groups.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3EnterEventMode",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetString",
    "fmi3SetString",
    "fmi3GetBinary",
    "fmi3SetBinary",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
