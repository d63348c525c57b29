//! `export_fmi2!(Model)`: the C names of the FMI 2.0 common and co-simulation functions, each a
//! one-line call into the generic `entry` functions. One invocation per shared library.

/// Exports every fmi2 common and co-simulation function for the model type given.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        use $crate::types::*;
        type M = $model;

        /// # Safety
        /// C ABI of FMI 2.0 (fmi2Functions.h); always callable.
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::entry::get_types_platform()
        }
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::entry::get_version()
        }
        /// # Safety
        /// C ABI of FMI 2.0: pointers NULL or valid as the standard says.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: fmi2String,
            fmu_type: fmi2Type,
            guid: fmi2String,
            resource_location: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            logging_on: fmi2Boolean,
        ) -> fmi2Component {
            unsafe {
                $crate::entry::instantiate::<M>(
                    instance_name,
                    fmu_type,
                    guid,
                    resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }
        /// # Safety
        /// `c` from fmi2Instantiate, not yet freed.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
            unsafe { $crate::entry::free_instance::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2Component,
            logging_on: fmi2Boolean,
            n: usize,
            categories: *const fmi2String,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_debug_logging::<M>(c, logging_on, n, categories) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2Component,
            tolerance_defined: fmi2Boolean,
            tolerance: fmi2Real,
            start_time: fmi2Real,
            stop_time_defined: fmi2Boolean,
            stop_time: fmi2Real,
        ) -> fmi2Status {
            unsafe {
                $crate::entry::setup_experiment::<M>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { $crate::entry::enter_initialization_mode::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { $crate::entry::exit_initialization_mode::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
            unsafe { $crate::entry::terminate::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
            unsafe { $crate::entry::reset::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_real::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_integer::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_boolean::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_string::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_real::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const fmi2Integer,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_integer::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const fmi2Boolean,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_boolean::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const fmi2String,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_string::<M>(c, vr, n, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: fmi2Component,
            state: *mut fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_fmu_state::<M>(c, state) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: fmi2Component,
            state: fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_fmu_state::<M>(c, state) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: fmi2Component,
            state: *mut fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { $crate::entry::free_fmu_state::<M>(c, state) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2Component,
            state: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status {
            unsafe { $crate::entry::serialized_fmu_state_size::<M>(c, state, size) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2Component,
            state: fmi2FMUstate,
            bytes: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status {
            unsafe { $crate::entry::serialize_fmu_state::<M>(c, state, bytes, size) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2Component,
            bytes: *const fmi2Byte,
            size: usize,
            state: *mut fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { $crate::entry::deserialize_fmu_state::<M>(c, bytes, size, state) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2Component,
            _unknown: *const fmi2ValueReference,
            _n_unknown: usize,
            _known: *const fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const fmi2Real,
            _dv_unknown: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_directional_derivative::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _n: usize,
            _order: *const fmi2Integer,
            _value: *const fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::set_real_input_derivatives::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _n: usize,
            _order: *const fmi2Integer,
            _value: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_real_output_derivatives::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2Component,
            current_communication_point: fmi2Real,
            communication_step_size: fmi2Real,
            no_set_fmu_state_prior_to_current_point: fmi2Boolean,
        ) -> fmi2Status {
            unsafe {
                $crate::entry::do_step::<M>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
            unsafe { $crate::entry::cancel_step::<M>(c) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut fmi2Status,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_status::<M>(c, kind, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_real_status::<M>(c, kind, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_integer_status::<M>(c, kind, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_boolean_status::<M>(c, kind, value) }
        }
        /// # Safety
        /// C ABI of FMI 2.0.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { $crate::entry::get_string_status::<M>(c, kind, value) }
        }
    };
}
