//! FMU states (get/set/free, serialize into a fresh instance: bit-identical continuation, mode and
//! time carried), Discard at the stop time with the status functions answering afterwards, and
//! fmi2Reset back to the instantiated state.

mod fmi_common;

use fmi2::types::*;
use fmi_common::*;
use planetary_gearbox::c_api::*;
use std::ptr::null_mut;

fn cracked(fmu: &Fmu) {
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 0.6), OK);
    assert_eq!(fmu.set_boolean(vr::CRACK_THROUGH, true), OK);
}

#[test]
fn get_set_fmu_state_continues_bit_identically() {
    let fmu = Fmu::new("state");
    cracked(&fmu);
    fmu.init();
    let _ = run(&fmu, 0.0, 200, H);
    let t1 = 200.0 * H;
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, OK);
    assert!(!state.is_null());
    let first = run(&fmu, t1, 300, H);
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, OK);
    let again = run(&fmu, t1, 300, H);
    assert_eq!(bits(&first), bits(&again));
    assert!(first.iter().any(|r| r[0] != 0.0), "the signal is all zeros");
    // Overwriting an existing state, then freeing it, leaves NULL.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, OK);
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
    assert!(state.is_null());
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
}

/// The serialized state, after checking that a buffer one byte short is refused with a message.
fn serialize(fmu: &Fmu) -> Vec<u8> {
    let bytes = serialized_state(fmu);
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, OK);
    let mut small = vec![0u8; bytes.len() - 1];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(fmu.c, state, small.as_mut_ptr().cast(), small.len()) },
        ERROR
    );
    fmu.assert_error_logged(&["smaller than the state"]);
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
    bytes
}

fn deserialize_into(fmu: &Fmu, bytes: &[u8]) -> fmi2Status {
    let mut state: fmi2FMUstate = null_mut();
    let s =
        unsafe { fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    if s != OK {
        return s;
    }
    let s = unsafe { fmi2SetFMUstate(fmu.c, state) };
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
    s
}

#[test]
fn serialized_state_restored_into_a_fresh_instance_continues_bit_identically() {
    let a = Fmu::new("a");
    cracked(&a);
    assert_eq!(a.set_real(vr::LOAD_TORQUE, 150.0), OK);
    a.init();
    let _ = run(&a, 0.0, 150, H);
    let bytes = serialize(&a);
    let t1 = 150.0 * H;
    let expected = run(&a, t1, 250, H);

    // The fresh instance is only instantiated: the state carries the mode (step mode), the time,
    // the parameters and the model state.
    let b = Fmu::new("b");
    assert_eq!(deserialize_into(&b, &bytes), OK, "{:?}", b.entries());
    assert_eq!(
        b.get_reals(&[vr::LOAD_TORQUE, vr::CRACK_DEPTH]),
        vec![150.0, 0.6]
    );
    let mut t = -1.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(b.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
        OK
    );
    // The FMU's clock is the master's last point plus the step it was given.
    assert_eq!(t.to_bits(), (149.0 * H + H).to_bits());
    let got = run(&b, t1, 250, H);
    assert_eq!(bits(&expected), bits(&got));
}

#[test]
fn corrupted_or_foreign_state_bytes_are_rejected() {
    let a = Fmu::new("a");
    a.init();
    let _ = run(&a, 0.0, 5, H);
    let bytes = serialize(&a);
    let b = Fmu::new("b");
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 1;
    assert_eq!(deserialize_into(&b, &flipped), ERROR);
    b.assert_error_logged(&["fmi2DeSerializeFMUstate", "checksum"]);
    assert_eq!(deserialize_into(&b, &bytes[..bytes.len() - 3]), ERROR);
    b.assert_error_logged(&["truncated"]);
    assert_eq!(deserialize_into(&b, b"garbage garbage garbage"), ERROR);
    b.assert_error_logged(&["not a serialized"]);
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(b.c, std::ptr::null(), 10, &mut state) },
        ERROR
    );
    b.assert_error_logged(&["serializedState is NULL"]);
    // b is untouched and still works.
    b.init();
    assert_eq!(b.step(0.0, H), OK);
}

#[test]
fn step_past_the_stop_time_is_discarded_and_the_status_functions_answer() {
    let fmu = Fmu::new("stop");
    assert_eq!(fmu.setup(Some(10.0 * H)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    let _ = run(&fmu, 0.0, 10, H);
    let t10 = 9.0 * H + H;
    assert_eq!(fmu.step(t10, H), DISCARD);
    assert!(fmu.last(DISCARD).unwrap().contains("would pass stopTime"));
    let mut t = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
        OK
    );
    assert_eq!(t, t10);
    let mut terminated = 0;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(fmu.c, FMI2_TERMINATED, &mut terminated) },
        OK
    );
    assert_eq!(terminated, FMI2_TRUE);
    let mut status = OK;
    assert_eq!(
        unsafe { fmi2GetStatus(fmu.c, FMI2_DO_STEP_STATUS, &mut status) },
        OK
    );
    assert_eq!(status, DISCARD);
    let mut s: fmi2String = std::ptr::null();
    assert_eq!(
        unsafe { fmi2GetStringStatus(fmu.c, FMI2_PENDING_STATUS, &mut s) },
        DISCARD
    );
    // Outputs readable; another step is out of sequence; terminate is allowed.
    assert!(fmu.get_reals(&OUTPUTS).iter().all(|x| x.is_finite()));
    assert_eq!(fmu.step(t10, H), ERROR);
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK);
}

#[test]
fn without_a_stop_time_stepping_goes_on() {
    // OMSimulator passes stopTimeDefined = false.
    let fmu = Fmu::new("nostop");
    fmu.init();
    let rows = run(&fmu, 0.0, 2000, H);
    assert!(rows.iter().flatten().all(|x| x.is_finite()));
    let mut terminated = 1;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(fmu.c, FMI2_TERMINATED, &mut terminated) },
        OK
    );
    assert_eq!(terminated, FMI2_FALSE);
}

#[test]
fn reset_returns_to_instantiated_and_a_second_run_repeats_the_first() {
    let fmu = Fmu::new("reset");
    cracked(&fmu);
    fmu.init();
    let first = run(&fmu, 0.0, 100, H);
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    // Instantiated again: outputs cannot be read, parameters are back at their start values.
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(fmu.c, &vr::CARRIER1_ANGULAR_ACCELERATION, 1, &mut x) },
        ERROR
    );
    fmu.assert_error_logged(&["illegal call sequence", "Instantiated"]);
    assert_eq!(fmu.set_boolean(vr::FLEXIBLE_BODIES, true), OK);
    fmu.init();
    assert_eq!(fmu.get_reals(&[vr::CRACK_DEPTH]), vec![0.0]);
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    cracked(&fmu);
    fmu.init();
    let second = run(&fmu, 0.0, 100, H);
    assert_eq!(bits(&first), bits(&second));
}

#[test]
fn outputs_during_initialization_mode_follow_the_inputs() {
    let fmu = Fmu::new("initial");
    assert_eq!(fmu.setup(None), OK);
    assert_eq!(fmu.enter(), OK);
    let w = fmu.get_reals(&[vr::INPUT_SHAFT_SPEED])[0];
    assert!(
        (w - 2.0 * std::f64::consts::PI * 30.0).abs() < 1e-6 * w,
        "{w}"
    );
    assert_eq!(fmu.set_real(vr::INPUT_SPEED, 100.0), OK);
    let w = fmu.get_reals(&[vr::INPUT_SHAFT_SPEED])[0];
    assert!((w - 100.0).abs() < 1e-4, "{w}");
    assert_eq!(fmu.exit(), OK);
}
