//! The DC motor through the same `FmuModel` calls the FMI layer makes, at its model
//! description's defaults: the steady states against the DC machine's equations (stall torque
//! k V / R, no-load speed k V / (k^2 + R b)), the speed controller holding its set-point under
//! load, the state round trip, and a refused control mode.

use dc_motor::DcMotor;
use fmi2::variables::{Value, Values};
use fmi2::FmuModel;

/// The motor driving a free inertia `j_load` braked by `t_load` (a two-body co-simulation with a
/// 1/10240 s step, the gearbox's): returns the motor and the load's speed.
fn drive_inertia(motor: &mut DcMotor, v: &mut Values, j_load: f64, t_load: f64, t_end: f64) -> f64 {
    use dc_motor::description::{vr, VARIABLES};
    let h = 1.0 / 10240.0;
    let mut w = v.real(VARIABLES, vr::INITIAL_SPEED);
    v.set_real(VARIABLES, vr::SHAFT_SPEED, w);
    motor.initialize(v, 0.0).expect("initializes");
    let steps = (t_end / h).round() as usize;
    for k in 0..steps {
        let torque = v.real(VARIABLES, vr::SHAFT_TORQUE);
        motor.do_step(v, k as f64 * h, h).expect("steps");
        w += h * (torque - t_load) / j_load;
        v.set_real(VARIABLES, vr::SHAFT_SPEED, w);
    }
    w
}

fn motor(changes: &[(u32, Value)]) -> (DcMotor, Values) {
    let v = Values::start_with(DcMotor::VARIABLES, changes).expect("value references of the motor");
    let m = DcMotor::build(&v, &Ok(None)).expect("builds");
    (m, v)
}

#[test]
fn stalled_motor_gives_k_v_over_r() {
    use dc_motor::description::{vr, VARIABLES};
    let (mut m, mut v) = motor(&[
        (vr::CONTROL_MODE, Value::Integer(1)),
        (vr::VOLTAGE, Value::Real(20.0)),
    ]);
    // The driven shaft held (speed 0): after the armature and coupling transients the current is
    // V / R and the coupling carries k V / R.
    m.initialize(&mut v, 0.0).expect("initializes");
    let h = 1.0 / 10240.0;
    for k in 0..(2.0 / h) as usize {
        m.do_step(&mut v, k as f64 * h, h).expect("steps");
    }
    let (r, k) = (
        v.real(VARIABLES, vr::ARMATURE_RESISTANCE),
        v.real(VARIABLES, vr::MOTOR_CONSTANT),
    );
    let expected = k * 20.0 / r;
    let got = v.real(VARIABLES, vr::SHAFT_TORQUE);
    assert!(
        (got - expected).abs() <= 1e-6 * expected,
        "{got} vs {expected}"
    );
    assert!((v.real(VARIABLES, vr::ARMATURE_CURRENT) - 20.0 / r).abs() <= 1e-6 * 20.0 / r);
    assert!(v.real(VARIABLES, vr::ROTOR_SPEED).abs() < 1e-6);
}

#[test]
fn unloaded_motor_runs_at_its_no_load_speed() {
    use dc_motor::description::{vr, VARIABLES};
    let (mut m, mut v) = motor(&[
        (vr::CONTROL_MODE, Value::Integer(1)),
        (vr::VOLTAGE, Value::Real(100.0)),
    ]);
    let w = drive_inertia(&mut m, &mut v, 0.005, 0.0, 3.0);
    // Steady state: k i = b w and V = R i + k w, so w = k V / (k^2 + R b).
    let (r, k, b) = (
        v.real(VARIABLES, vr::ARMATURE_RESISTANCE),
        v.real(VARIABLES, vr::MOTOR_CONSTANT),
        v.real(VARIABLES, vr::VISCOUS_FRICTION),
    );
    let expected = k * 100.0 / (k * k + r * b);
    assert!((w - expected).abs() <= 1e-5 * expected, "{w} vs {expected}");
    assert!((v.real(VARIABLES, vr::ROTOR_SPEED) - expected).abs() <= 1e-5 * expected);
}

#[test]
fn speed_controller_holds_the_setpoint_under_load() {
    use dc_motor::description::{vr, VARIABLES};
    let (mut m, mut v) = motor(&[(vr::INITIAL_SPEED, Value::Real(188.49555921538757))]);
    let set = v.real(VARIABLES, vr::SPEED_SETPOINT);
    // 10 N.m appears at t = 0 with the motor carrying none (the gearbox's default load seen at
    // its input): the PI controller's integral action brings the speed back.
    let w = drive_inertia(&mut m, &mut v, 0.005, 10.0, 2.0);
    assert!((w - set).abs() <= 1e-4 * set, "{w} vs {set}");
    let (k, b) = (
        v.real(VARIABLES, vr::MOTOR_CONSTANT),
        v.real(VARIABLES, vr::VISCOUS_FRICTION),
    );
    // Torque balance at steady state: the coupling carries the load, the current also the
    // friction.
    let t = v.real(VARIABLES, vr::SHAFT_TORQUE);
    assert!((t - 10.0).abs() <= 1e-4 * 10.0, "{t}");
    let i = v.real(VARIABLES, vr::ARMATURE_CURRENT);
    assert!((k * i - (10.0 + b * set)).abs() <= 1e-4 * k * i);
    // Armature voltage below the supply: the controller is not saturated.
    assert!(v.real(VARIABLES, vr::ARMATURE_VOLTAGE) < v.real(VARIABLES, vr::SUPPLY_VOLTAGE));
}

#[test]
fn motor_state_restores_to_the_same_continuation() {
    use dc_motor::description::{vr, VARIABLES};
    let (mut m, mut v) = motor(&[]);
    v.set_real(VARIABLES, vr::SHAFT_SPEED, 50.0);
    m.initialize(&mut v, 0.0).expect("initializes");
    let h = 1e-4;
    for k in 0..100 {
        m.do_step(&mut v, k as f64 * h, h).expect("steps");
    }
    let saved = m.state();
    let mut first = Vec::new();
    for k in 100..200 {
        m.do_step(&mut v, k as f64 * h, h).expect("steps");
        first.push(v.real(VARIABLES, vr::SHAFT_TORQUE));
    }
    m.restore(&saved);
    for (k, t) in (100..200).zip(&first) {
        m.do_step(&mut v, k as f64 * h, h).expect("steps");
        assert_eq!(v.real(VARIABLES, vr::SHAFT_TORQUE), *t);
    }
}

#[test]
fn motor_rejects_an_unknown_control_mode() {
    use dc_motor::description::vr;
    let v = Values::start_with(DcMotor::VARIABLES, &[(vr::CONTROL_MODE, Value::Integer(0))])
        .expect("value references of the motor");
    let err = DcMotor::build(&v, &Ok(None)).expect_err("refused");
    assert_eq!(err, dc_motor::MotorError::ControlMode(0));
    assert!(err.to_string().contains("control_mode"), "{err}");
}

#[test]
fn a_step_that_overflows_is_refused_and_keeps_the_state() {
    // A shaft speed near f64::MAX makes the coupling twist overflow to infinity in one RK4 stage:
    // the step is refused, names its size, and the motor keeps the state from before it.
    use dc_motor::description::{vr, VARIABLES};
    let (mut m, mut v) = motor(&[]);
    m.initialize(&mut v, 0.0).expect("initializes");
    let before = m.state();
    v.set_real(VARIABLES, vr::SHAFT_SPEED, f64::MAX);
    let h = 1.0 / 10240.0;
    let err = m.do_step(&mut v, 0.0, h).expect_err("refused");
    assert!(
        matches!(err, dc_motor::MotorError::NotFinite { h: step, .. } if step == h),
        "{err:?}"
    );
    assert!(err.to_string().contains("not finite"), "{err}");
    assert_eq!(m.state(), before);
}
