//! The FMI 2.0 co-simulation functions, generic over the model. `export_fmi2!` gives each of
//! them its C name; every one goes through `boundary::with_instance` (state-machine mask, panic
//! boundary, logging) and the pointer helpers of `boundary.rs`.

use super::boundary::{c_str, guard, out, slice, slice_mut, with_instance};
use super::instance::{Fail, Instance, Snapshot};
use super::logger::Logger;
use super::mode;
use super::model::{FmuModel, ResourceDir, ResourceError};
use super::types::*;
use super::uri;
use super::variables::{Kind, Value};
use std::ffi::{c_char, c_void};

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

fn resource_dir(location: Option<&str>) -> ResourceDir {
    match location {
        None | Some("") => Ok(None),
        Some(s) if s.starts_with("file:") => Ok(Some(uri::file_uri_to_path(s)?)),
        // Some importers pass a plain absolute path.
        Some(s) if s.starts_with('/') => Ok(Some(s.into())),
        Some(s) => Err(ResourceError::NotFileUri {
            location: s.to_owned(),
        }),
    }
}

/// fmi2Instantiate: NULL (after a log message where a logger exists) for a NULL or empty
/// instance name, a model-exchange request, a wrong GUID or NULL callbacks.
///
/// # Safety
/// Pointers are NULL or valid C strings / a valid fmi2CallbackFunctions.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: NULL or a valid struct, by the contract.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let Some(callback) = functions.logger else {
        return std::ptr::null_mut();
    };
    // SAFETY: NULL or a C string, by the contract.
    let name = unsafe { c_str(instance_name, "instanceName") }.ok();
    let logger = Logger::new(
        Some(callback),
        functions.component_environment,
        name.unwrap_or(""),
        M::LOG_CATEGORIES,
        logging_on != FMI2_FALSE,
    );
    guard(Some(&logger), std::ptr::null_mut(), || {
        let refuse = |message: String| {
            logger.log(
                fmi2Status::fmi2Error,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        match name {
            None => return refuse("instanceName is NULL or not UTF-8".into()),
            Some("") => return refuse("instanceName is empty".into()),
            Some(_) => {}
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "{} supports co-simulation only (fmuType {fmu_type} requested)",
                M::MODEL_IDENTIFIER
            ));
        }
        // SAFETY: NULL or a C string, by the contract.
        match unsafe { c_str(guid, "GUID") } {
            Ok(g) if g == M::GUID => {}
            Ok(g) => {
                return refuse(format!(
                    "GUID {g} does not match this binary's {} (modelDescription.xml and binary from different builds?)",
                    M::GUID
                ))
            }
            Err(f) => return refuse(f.message),
        }
        // SAFETY: NULL or a C string, by the contract.
        let location = if resource_location.is_null() {
            None
        } else {
            match unsafe { c_str(resource_location, "fmuResourceLocation") } {
                Ok(s) => Some(s),
                Err(f) => return refuse(f.message),
            }
        };
        let resources = resource_dir(location);
        if let Err(e) = &resources {
            logger.log(fmi2Status::fmi2Warning, &format!("fmi2Instantiate: {e}"));
        }
        let inst: Instance<M> = Instance::new(logger.clone(), resources);
        Box::into_raw(Box::new(inst)).cast::<c_void>()
    })
}

/// # Safety
/// `c` is NULL or a live instance of this FMU; it is invalid afterwards.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    // Check the mask first (it logs); the instance is freed in any case but StepInProgress,
    // which never occurs.
    // SAFETY: forwarded contract.
    let status =
        unsafe { with_instance::<M>(c, "fmi2FreeInstance", mode::FREE_INSTANCE, |_| Ok(())) };
    if status == fmi2Status::fmi2OK {
        // SAFETY: from Box::into_raw in instantiate, freed once (the contract).
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }
}

/// # Safety
/// See `with_instance`; `categories` holds `n` C strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetDebugLogging", mode::SET_DEBUG_LOGGING, |inst| {
            let ptrs = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(n);
            for (k, p) in ptrs.iter().enumerate() {
                names.push(c_str(*p, &format!("categories[{k}]"))?);
            }
            inst.logger
                .set_debug_logging(logging_on != FMI2_FALSE, &names)
                .map_err(Fail::error)
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", mode::SETUP_EXPERIMENT, |inst| {
            let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
            inst.setup_experiment(start_time, stop)
        })
    }
}

macro_rules! simple {
    ($fn:ident, $name:literal, $mask:expr, $method:ident) => {
        /// # Safety
        /// See `with_instance`.
        pub unsafe fn $fn<M: FmuModel>(c: fmi2Component) -> fmi2Status {
            unsafe { with_instance::<M>(c, $name, $mask, |inst| inst.$method()) }
        }
    };
}

simple!(
    enter_initialization_mode,
    "fmi2EnterInitializationMode",
    mode::ENTER_INITIALIZATION_MODE,
    enter_initialization_mode
);
simple!(
    exit_initialization_mode,
    "fmi2ExitInitializationMode",
    mode::EXIT_INITIALIZATION_MODE,
    exit_initialization_mode
);
simple!(terminate, "fmi2Terminate", mode::TERMINATE, terminate);
simple!(reset, "fmi2Reset", mode::RESET, reset);

macro_rules! getter {
    ($fn:ident, $name:literal, $t:ty, $kind:expr, $pat:pat => $conv:expr) => {
        /// # Safety
        /// See `with_instance`; `vr` and `value` hold `n` elements.
        pub unsafe fn $fn<M: FmuModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> fmi2Status {
            unsafe {
                with_instance::<M>(c, $name, mode::GET, |inst| {
                    let vrs = slice(vr, n, "vr")?;
                    let values = slice_mut(value, n, "value")?;
                    inst.get(vrs, $kind, |k, x| {
                        if let $pat = x {
                            values[k] = $conv;
                        }
                    })
                })
            }
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, Kind::Real, Value::Real(x) => *x);
getter!(get_integer, "fmi2GetInteger", fmi2Integer, Kind::Integer, Value::Integer(x) => *x);
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, Kind::Boolean, Value::Boolean(x) => fmi2Boolean::from(*x));

/// # Safety
/// See `with_instance`; `vr` and `value` hold `n` elements.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetString", mode::GET, |inst| {
            let vrs = slice(vr, n, "vr")?;
            let values = slice_mut(value, n, "value")?;
            let strings = inst.get_strings(vrs)?;
            for (slot, s) in values.iter_mut().zip(strings) {
                *slot = s.as_ptr();
            }
            Ok(())
        })
    }
}

macro_rules! setter {
    ($fn:ident, $name:literal, $t:ty, $kind:expr, |$x:ident| $conv:expr) => {
        /// # Safety
        /// See `with_instance`; `vr` and `value` hold `n` elements.
        pub unsafe fn $fn<M: FmuModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $t,
        ) -> fmi2Status {
            unsafe {
                with_instance::<M>(c, $name, mode::SET, |inst| {
                    let vrs = slice(vr, n, "vr")?;
                    let values = slice(value, n, "value")?;
                    inst.set(vrs, $kind, |k| {
                        let $x = values[k];
                        $conv
                    })
                })
            }
        }
    };
}

setter!(set_real, "fmi2SetReal", fmi2Real, Kind::Real, |x| {
    Value::Real(x)
});
setter!(
    set_integer,
    "fmi2SetInteger",
    fmi2Integer,
    Kind::Integer,
    |x| Value::Integer(x)
);
setter!(
    set_boolean,
    "fmi2SetBoolean",
    fmi2Boolean,
    Kind::Boolean,
    |x| Value::Boolean(x != FMI2_FALSE)
);

/// # Safety
/// See `with_instance`; `vr` and `value` hold `n` elements, each a C string.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetString", mode::SET, |inst| {
            let vrs = slice(vr, n, "vr")?;
            let ptrs = slice(value, n, "value")?;
            let mut texts = Vec::with_capacity(n);
            for (k, p) in ptrs.iter().enumerate() {
                texts.push(c_str(*p, &format!("value[{k}]"))?.to_owned());
            }
            inst.set(vrs, Kind::String, |k| Value::String(texts[k].clone()))
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", mode::DO_STEP, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2CancelStep", mode::CANCEL_STEP, |_| {
            Err(Fail::error(
                "no step is in progress (fmi2DoStep is synchronous)",
            ))
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStatus", mode::GET_STATUS, |inst| {
            let value = out(value, "value")?;
            match kind {
                // The status of the last fmi2DoStep (never fmi2Pending here).
                FMI2_DO_STEP_STATUS => {
                    *value = if inst.last_step_status() == fmi2Status::fmi2Discard as i32 {
                        fmi2Status::fmi2Discard
                    } else {
                        fmi2Status::fmi2OK
                    };
                    Ok(())
                }
                other => Err(Fail::discard(format!(
                    "status kind {other} has no fmi2Status value"
                ))),
            }
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetRealStatus", mode::GET_STATUS, |inst| {
            let value = out(value, "value")?;
            match kind {
                FMI2_LAST_SUCCESSFUL_TIME => {
                    *value = inst.last_successful_time();
                    Ok(())
                }
                other => Err(Fail::discard(format!(
                    "status kind {other} has no Real value"
                ))),
            }
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetIntegerStatus", mode::GET_STATUS, |_| {
            out(value, "value")?;
            Err(Fail::discard(format!(
                "status kind {kind} has no Integer value"
            )))
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetBooleanStatus", mode::GET_STATUS, |inst| {
            let value = out(value, "value")?;
            match kind {
                FMI2_TERMINATED => {
                    *value = fmi2Boolean::from(inst.terminated());
                    Ok(())
                }
                other => Err(Fail::discard(format!(
                    "status kind {other} has no Boolean value"
                ))),
            }
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStringStatus", mode::GET_STATUS, |_| {
            out(value, "value")?;
            Err(Fail::discard(format!(
                "status kind {kind} has no String value (no step is ever pending)"
            )))
        })
    }
}

fn snapshot_ref<'a, M: FmuModel>(state: fmi2FMUstate) -> Result<&'a Snapshot<M::State>, Fail> {
    if state.is_null() {
        return Err(Fail::error("argument FMUstate is NULL"));
    }
    // SAFETY: a non-NULL FMUstate is one this FMU returned (the standard's contract).
    Ok(unsafe { &*state.cast::<Snapshot<M::State>>() })
}

/// # Safety
/// See `with_instance`; `*state` is NULL or an FMU state of this FMU.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetFMUstate", mode::FMU_STATE, |inst| {
            let slot = out(state, "FMUstate")?;
            let snap = inst.snapshot();
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snap)).cast::<c_void>();
            } else {
                // The standard lets the importer pass a state to overwrite.
                *slot.cast::<Snapshot<M::State>>() = snap;
            }
            Ok(())
        })
    }
}

/// # Safety
/// See `with_instance`; `state` is an FMU state of this FMU.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetFMUstate", mode::FMU_STATE, |inst| {
            let snap = snapshot_ref::<M>(state)?;
            inst.restore(snap)
        })
    }
}

/// # Safety
/// See `with_instance`; `*state` is NULL or an FMU state of this FMU; it is NULL afterwards.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2FreeFMUstate", mode::FMU_STATE, |_| {
            let slot = out(state, "FMUstate")?;
            if !slot.is_null() {
                drop(Box::from_raw(slot.cast::<Snapshot<M::State>>()));
                *slot = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializedFMUstateSize", mode::FMU_STATE, |_| {
            let size = out(size, "size")?;
            *size = Instance::<M>::serialize(snapshot_ref::<M>(state)?)?.len();
            Ok(())
        })
    }
}

/// # Safety
/// See `with_instance`; `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializeFMUstate", mode::FMU_STATE, |_| {
            let data = Instance::<M>::serialize(snapshot_ref::<M>(state)?)?;
            if size < data.len() {
                return Err(Fail::error(format!(
                    "buffer of {size} bytes is smaller than the state's {} bytes (see fmi2SerializedFMUstateSize)",
                    data.len()
                )));
            }
            let buffer = slice_mut(bytes.cast::<u8>(), size, "serializedState")?;
            buffer[..data.len()].copy_from_slice(&data);
            Ok(())
        })
    }
}

/// # Safety
/// See `with_instance`; `bytes` holds `size` readable bytes.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2DeSerializeFMUstate", mode::FMU_STATE, |_| {
            let slot = out(state, "FMUstate")?;
            let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
            let snap = Instance::<M>::deserialize(data)?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snap)).cast::<c_void>();
            } else {
                *slot.cast::<Snapshot<M::State>>() = snap;
            }
            Ok(())
        })
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_directional_derivative<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            "fmi2GetDirectionalDerivative",
            mode::GET_DIRECTIONAL_DERIVATIVE,
            |_| {
                Err(Fail::error(
                "directional derivatives are not provided (providesDirectionalDerivative=false)",
            ))
            },
        )
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SetRealInputDerivatives",
            mode::SET_REAL_INPUT_DERIVATIVES,
            |_| {
                Err(Fail::error(
                    "input derivatives are not used (canInterpolateInputs=false)",
                ))
            },
        )
    }
}

/// # Safety
/// See `with_instance`.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            "fmi2GetRealOutputDerivatives",
            mode::GET_REAL_OUTPUT_DERIVATIVES,
            |_| {
                Err(Fail::error(
                    "output derivatives are not provided (maxOutputDerivativeOrder=0)",
                ))
            },
        )
    }
}
