//! Bad arguments and calls out of order, through the exported C functions: each gets fmi2Error
//! (or fmi2Discard) and a log message naming the problem, never a crash, and the instance stays
//! usable afterwards (docs/fmi.md, "Bad arguments").

mod fmi_common;

use fmi2::types::*;
use fmi_common::*;
use planetary_gearbox::c_api::*;
use std::ffi::CString;
use std::ptr::{null, null_mut};

fn instantiate_raw(name: Option<&str>, fmu_type: fmi2Type, guid: &str, log: &Log) -> fmi2Component {
    let cb = callbacks(log);
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = CString::new(guid).unwrap();
    unsafe {
        fmi2Instantiate(
            name.as_ref().map_or(null(), |n| n.as_ptr()),
            fmu_type,
            guid.as_ptr(),
            null(),
            &cb,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    }
}

fn last_error(log: &Log) -> String {
    log.entries
        .lock()
        .unwrap()
        .iter()
        .rev()
        .find(|e| e.status == ERROR)
        .map(|e| e.message.clone())
        .unwrap_or_default()
}

#[test]
fn instantiate_refuses_wrong_guid_empty_name_model_exchange_and_null_callbacks() {
    let log = Log::default();
    assert!(instantiate_raw(Some("x"), FMI2_CO_SIMULATION, "{not-the-guid}", &log).is_null());
    assert!(
        last_error(&log).contains("GUID {not-the-guid} does not match"),
        "{}",
        last_error(&log)
    );
    assert!(instantiate_raw(Some(""), FMI2_CO_SIMULATION, GUID, &log).is_null());
    assert!(last_error(&log).contains("instanceName is empty"));
    assert!(instantiate_raw(None, FMI2_CO_SIMULATION, GUID, &log).is_null());
    assert!(last_error(&log).contains("instanceName is NULL"));
    assert!(instantiate_raw(Some("x"), FMI2_MODEL_EXCHANGE, GUID, &log).is_null());
    assert!(last_error(&log).contains("co-simulation only"));
    // Every message went through "%s", never as the format itself.
    assert!(log.entries.lock().unwrap().iter().all(|e| e.format == "%s"));

    let name = CString::new("x").unwrap();
    let guid = CString::new(GUID).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    };
    assert!(c.is_null(), "NULL callback struct accepted");
    let mut cb = callbacks(&log);
    cb.logger = None;
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null(), "NULL logger accepted");
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            null(),
            null(),
            &callbacks(&log),
            0,
            0,
        )
    };
    assert!(c.is_null(), "NULL GUID accepted");
}

#[test]
fn null_component_is_an_error_everywhere() {
    let r = vr::CRACK_DEPTH;
    let mut x = 0.0;
    unsafe {
        assert_eq!(fmi2GetReal(null_mut(), &r, 1, &mut x), ERROR);
        assert_eq!(fmi2SetReal(null_mut(), &r, 1, &x), ERROR);
        assert_eq!(fmi2DoStep(null_mut(), 0.0, H, 1), ERROR);
        assert_eq!(fmi2EnterInitializationMode(null_mut()), ERROR);
        assert_eq!(fmi2Reset(null_mut()), ERROR);
        assert_eq!(fmi2SetDebugLogging(null_mut(), 1, 0, null()), ERROR);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn null_arrays_and_unknown_value_references_and_wrong_types() {
    let fmu = Fmu::new("nulls");
    fmu.init();
    let mut x = [0.0f64; 2];
    let vrs = [vr::CRACK_DEPTH, vr::CARRIER1_ANGULAR_ACCELERATION];
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, null(), 2, x.as_mut_ptr()), ERROR);
        fmu.assert_error_logged(&["fmi2GetReal", "vr is NULL"]);
        assert_eq!(fmi2GetReal(fmu.c, vrs.as_ptr(), 2, null_mut()), ERROR);
        fmu.assert_error_logged(&["value is NULL"]);
        assert_eq!(fmi2SetReal(fmu.c, vrs.as_ptr(), 1, null()), ERROR);
        fmu.assert_error_logged(&["fmi2SetReal", "value is NULL"]);
        // n = 0 with NULL arrays is a valid empty call.
        assert_eq!(fmi2GetReal(fmu.c, null(), 0, null_mut()), OK);
        let bad = [vr::CRACK_DEPTH, 9999];
        assert_eq!(fmi2GetReal(fmu.c, bad.as_ptr(), 2, x.as_mut_ptr()), ERROR);
        fmu.assert_error_logged(&["unknown value reference 9999"]);
        let mut i = 0;
        assert_eq!(fmi2GetInteger(fmu.c, &vr::CRACK_DEPTH, 1, &mut i), ERROR);
        fmu.assert_error_logged(&["crack_depth", "Real", "not Integer"]);
        let mut s: fmi2String = null();
        assert_eq!(fmi2GetString(fmu.c, &vr::INPUT_SPEED, 1, &mut s), ERROR);
        fmu.assert_error_logged(&["input_speed"]);
        let mut size = 0usize;
        assert_eq!(
            fmi2SerializedFMUstateSize(fmu.c, null_mut(), &mut size),
            ERROR
        );
        fmu.assert_error_logged(&["FMUstate is NULL"]);
        assert_eq!(fmi2GetFMUstate(fmu.c, null_mut()), ERROR);
        fmu.assert_error_logged(&["FMUstate is NULL"]);
        assert_eq!(
            fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, null_mut()),
            ERROR
        );
        fmu.assert_error_logged(&["value is NULL"]);
        let cat: fmi2String = null();
        assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, &cat), ERROR);
        fmu.assert_error_logged(&["categories[0] is NULL"]);
    }
    // Still usable.
    assert_eq!(fmu.step(0.0, H), OK);
}

#[test]
fn bad_values_are_refused_and_nothing_is_stored() {
    let fmu = Fmu::new("values");
    assert_eq!(fmu.set_real(vr::INPUT_SPEED, f64::NAN), ERROR);
    fmu.assert_error_logged(&["input_speed must be finite", "NaN"]);
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, f64::INFINITY), ERROR);
    fmu.assert_error_logged(&["load_torque must be finite"]);
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 1.5), ERROR);
    fmu.assert_error_logged(&["crack_depth = 1.5", "above its maximum 1"]);
    assert_eq!(fmu.set_real(vr::CRACK_WIDTH, -0.001), ERROR);
    fmu.assert_error_logged(&["crack_width", "below its minimum 0 m"]);
    assert_eq!(fmu.set_integer(vr::DRIVE_MODE, 3), ERROR);
    fmu.assert_error_logged(&["drive_mode = 3", "maximum 2"]);
    assert_eq!(fmu.set_real(vr::CARRIER1_ANGULAR_ACCELERATION, 1.0), ERROR);
    fmu.assert_error_logged(&["carrier1_angular_acceleration", "Output", "cannot be set"]);
    // A batch with one bad value stores none of them.
    let vrs = [vr::CRACK_DEPTH, vr::INPUT_SPEED];
    let xs = [0.5, f64::NAN];
    assert_eq!(
        unsafe { fmi2SetReal(fmu.c, vrs.as_ptr(), 2, xs.as_ptr()) },
        ERROR
    );
    fmu.init();
    assert_eq!(fmu.get_reals(&[vr::CRACK_DEPTH]), vec![0.0]);
    assert_eq!(
        fmu.get_reals(&[vr::INPUT_SPEED]),
        vec![2.0 * std::f64::consts::PI * 30.0]
    );
}

#[test]
fn fixed_parameters_are_refused_after_initialization_tunable_ones_accepted() {
    let fmu = Fmu::new("fixed");
    assert_eq!(fmu.set_boolean(vr::FLEXIBLE_BODIES, false), OK);
    assert_eq!(fmu.set_integer(vr::DRIVE_MODE, 1), OK);
    fmu.init();
    assert_eq!(fmu.set_boolean(vr::FLEXIBLE_BODIES, true), ERROR);
    fmu.assert_error_logged(&[
        "flexible_bodies is a fixed parameter",
        "after initialization",
    ]);
    assert_eq!(fmu.set_integer(vr::DRIVE_MODE, 2), ERROR);
    fmu.assert_error_logged(&["drive_mode is a fixed parameter"]);
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, "/tmp/x.toml"), ERROR);
    fmu.assert_error_logged(&["gearbox_file is a fixed parameter"]);
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 0.4), OK);
    assert_eq!(fmu.set_boolean(vr::CRACK_THROUGH, true), OK);
    assert_eq!(fmu.set_real(vr::INPUT_SPEED, 100.0), OK);
    assert_eq!(fmu.step(0.0, H), OK);
}

#[test]
fn do_step_refuses_wrong_time_and_bad_step_sizes_and_stays_usable() {
    let fmu = Fmu::new("clock");
    fmu.init();
    assert_eq!(fmu.step(0.0, 0.0), ERROR);
    fmu.assert_error_logged(&["communicationStepSize must be positive", "0"]);
    assert_eq!(fmu.step(0.0, -H), ERROR);
    fmu.assert_error_logged(&["communicationStepSize"]);
    assert_eq!(fmu.step(0.0, f64::NAN), ERROR);
    fmu.assert_error_logged(&["communicationStepSize"]);
    assert_eq!(fmu.step(H, H), ERROR);
    fmu.assert_error_logged(&["currentCommunicationPoint", "not the FMU's time 0 s"]);
    assert_eq!(fmu.step(f64::NAN, H), ERROR);
    fmu.assert_error_logged(&["currentCommunicationPoint"]);
    assert_eq!(fmu.step(0.0, H), OK);
    assert_eq!(fmu.step(H, H), OK);
}

#[test]
fn master_clock_in_integer_nanoseconds_is_accepted() {
    // libcosim: 1/10240 s becomes 97656 ns; its communication points are n * 97656 ns.
    let fmu = Fmu::new("libcosim");
    fmu.init();
    let h_ns: i64 = 97_656;
    for n in 0..2000i64 {
        let t = (n * h_ns) as f64 * 1e-9;
        assert_eq!(
            fmu.step(t, h_ns as f64 * 1e-9),
            OK,
            "step {n}: {:?}",
            fmu.entries()
        );
    }
    let mut t = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
        OK
    );
    assert!((t - 2000.0 * 97_656e-9).abs() < 1e-12, "{t}");
    // One whole step off is a wrong time.
    assert_eq!(fmu.step(t + 97_656e-9, 97_656e-9), ERROR);
}

#[test]
fn calls_out_of_order_are_illegal_call_sequences() {
    let fmu = Fmu::new("order");
    let r = vr::CARRIER1_ANGULAR_ACCELERATION;
    let mut x = 0.0;
    assert_eq!(fmu.step(0.0, H), ERROR);
    fmu.assert_error_logged(&["fmi2DoStep", "illegal call sequence", "Instantiated"]);
    assert_eq!(unsafe { fmi2GetReal(fmu.c, &r, 1, &mut x) }, ERROR);
    fmu.assert_error_logged(&["fmi2GetReal", "illegal call sequence"]);
    assert_eq!(fmu.exit(), ERROR);
    fmu.assert_error_logged(&["fmi2ExitInitializationMode", "illegal call sequence"]);
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, ERROR);
    fmu.init();
    assert_eq!(fmu.setup(None), ERROR);
    fmu.assert_error_logged(&[
        "fmi2SetupExperiment",
        "illegal call sequence",
        "StepComplete",
    ]);
    assert_eq!(fmu.enter(), ERROR);
    assert_eq!(unsafe { fmi2CancelStep(fmu.c) }, ERROR);
    fmu.assert_error_logged(&["fmi2CancelStep", "illegal call sequence"]);
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK);
    assert_eq!(fmu.step(0.0, H), ERROR);
    fmu.assert_error_logged(&["fmi2DoStep", "illegal call sequence", "Terminated"]);
    assert_eq!(fmu.set_real(vr::INPUT_SPEED, 1.0), ERROR);
    // Outputs can still be read after terminate.
    assert_eq!(unsafe { fmi2GetReal(fmu.c, &r, 1, &mut x) }, OK);
}

#[test]
fn unsupported_functions_return_error_with_a_message() {
    let fmu = Fmu::new("unsupported");
    fmu.init();
    let mut x = 0.0;
    let order = 1;
    unsafe {
        assert_eq!(
            fmi2GetDirectionalDerivative(
                fmu.c,
                &vr::CARRIER1_ANGULAR_ACCELERATION,
                1,
                &vr::INPUT_SPEED,
                1,
                &1.0,
                &mut x
            ),
            ERROR
        );
        fmu.assert_error_logged(&["fmi2GetDirectionalDerivative", "not provided"]);
        assert_eq!(
            fmi2SetRealInputDerivatives(fmu.c, &vr::INPUT_SPEED, 1, &order, &1.0),
            ERROR
        );
        fmu.assert_error_logged(&["canInterpolateInputs=false"]);
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &vr::INPUT_SHAFT_SPEED, 1, &order, &mut x),
            ERROR
        );
        fmu.assert_error_logged(&["maxOutputDerivativeOrder=0"]);
    }
}

#[test]
fn debug_logging_honours_the_declared_categories_and_rejects_unknown_ones() {
    let fmu = Fmu::new("logging");
    let cat = |s: &str| CString::new(s).unwrap();
    let bogus = cat("logBogus");
    let p = bogus.as_ptr();
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, 1, 1, &p) }, ERROR);
    fmu.assert_error_logged(&["unknown log category \"logBogus\"", "logEvents"]);
    // With logging off (as instantiated), events are silent, errors are not.
    fmu.init();
    assert!(fmu.entries().iter().all(|e| e.category != "logEvents"));
    let events = cat("logEvents");
    let p = events.as_ptr();
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, 1, 1, &p) }, OK);
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 0.2), OK);
    let e = fmu.entries();
    assert!(
        e.iter()
            .any(|e| e.category == "logEvents" && e.message.contains("crack_depth")),
        "{e:?}"
    );
    // Switching the error category off silences errors.
    let errors = cat("logStatusError");
    let p = errors.as_ptr();
    assert_eq!(unsafe { fmi2SetDebugLogging(fmu.c, 0, 1, &p) }, OK);
    fmu.clear_log();
    assert_eq!(fmu.step(1.0, H), ERROR);
    assert!(fmu.entries().is_empty(), "{:?}", fmu.entries());
}

#[test]
fn percent_signs_in_messages_are_data_not_format() {
    let fmu = Fmu::new("percent");
    assert_eq!(
        fmu.set_string(vr::GEARBOX_FILE, "/nonexistent/%s%n%d.toml"),
        OK
    );
    assert_eq!(fmu.setup(None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), ERROR);
    fmu.assert_error_logged(&["gearbox_file", "/nonexistent/%s%n%d.toml"]);
    assert!(fmu.entries().iter().all(|e| e.format == "%s"));
}

#[test]
fn get_string_stays_valid_until_the_next_get_string() {
    let fmu = Fmu::new("strings");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, ""), OK);
    assert_eq!(fmu.setup(None), OK);
    assert_eq!(fmu.enter(), OK);
    let p = fmu.get_string(vr::GEARBOX_FILE);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, H), OK);
    let _ = fmu.get_reals(&OUTPUTS);
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap(), "");
}
