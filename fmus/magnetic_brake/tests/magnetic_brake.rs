//! The eddy-current brake through the same `FmuModel` calls the FMI layer makes, at its model
//! description's defaults: its characteristic against the closed form (Wouterse 1991), the
//! constant-torque variant, and a refused characteristic.

use fmi2::variables::{Value, Values};
use fmi2::FmuModel;
use magnetic_brake::MagneticBrake;

fn brake(changes: &[(u32, Value)]) -> (MagneticBrake, Values) {
    let mut v = Values::start_with(MagneticBrake::VARIABLES, changes)
        .expect("value references of the brake");
    let mut b = MagneticBrake::build(&v, &Ok(None)).expect("builds");
    b.initialize(&mut v, 0.0).expect("initializes");
    (b, v)
}

fn brake_torque(b: &mut MagneticBrake, v: &mut Values, w: f64, c: f64) -> f64 {
    use magnetic_brake::description::{vr, VARIABLES};
    v.set_real(VARIABLES, vr::SHAFT_SPEED, w);
    v.set_real(VARIABLES, vr::COMMAND, c);
    b.do_step(v, 0.0, 1e-4).expect("steps");
    let t = v.real(VARIABLES, vr::BRAKE_TORQUE);
    assert!((v.real(VARIABLES, vr::BRAKE_POWER) - t * w.abs()).abs() <= 1e-12 * t * w.abs());
    t
}

#[test]
fn eddy_current_brake_peaks_at_the_critical_speed_with_the_critical_torque() {
    use magnetic_brake::description::{vr, VARIABLES};
    let (mut b, mut v) = brake(&[]);
    let t_c = v.real(VARIABLES, vr::CRITICAL_TORQUE);
    let w_c = v.real(VARIABLES, vr::CRITICAL_SPEED);
    // Sweep 0..10 w_c: the largest torque is at w_c and equals T_c (full command).
    let (mut best_w, mut best_t) = (0.0, 0.0);
    for k in 0..=10_000 {
        let w = 10.0 * w_c * k as f64 / 10_000.0;
        let t = brake_torque(&mut b, &mut v, w, 1.0);
        if t > best_t {
            (best_w, best_t) = (w, t);
        }
    }
    assert!(
        (best_w - w_c).abs() <= 1e-3 * w_c,
        "peak at {best_w}, w_c {w_c}"
    );
    assert!((best_t - t_c).abs() <= 1e-9 * t_c);
    // Low speed: linear, slope 2 T_c / w_c (the eddy currents' field negligible).
    let w = 1e-4 * w_c;
    let slope = brake_torque(&mut b, &mut v, w, 1.0) / w;
    assert!((slope - 2.0 * t_c / w_c).abs() <= 1e-6 * slope);
    // High speed: falls as 2 T_c w_c / w.
    let w = 1e3 * w_c;
    let t = brake_torque(&mut b, &mut v, w, 1.0);
    assert!((t - 2.0 * t_c * w_c / w).abs() <= 1e-5 * t);
    // Opposes rotation either way (a magnitude, even in speed), proportional to the command.
    let t = brake_torque(&mut b, &mut v, 0.3 * w_c, 0.5);
    assert_eq!(t, brake_torque(&mut b, &mut v, -0.3 * w_c, 0.5));
    assert!((t - 0.5 * brake_torque(&mut b, &mut v, 0.3 * w_c, 1.0)).abs() <= 1e-12 * t);
    assert_eq!(brake_torque(&mut b, &mut v, 0.3 * w_c, 0.0), 0.0);
}

#[test]
fn constant_torque_brake_holds_its_torque_and_nothing_at_rest() {
    use magnetic_brake::description::{vr, VARIABLES};
    let (mut b, mut v) = brake(&[(vr::CHARACTERISTIC, Value::Integer(2))]);
    let t_c = v.real(VARIABLES, vr::CRITICAL_TORQUE);
    let eps = v.real(VARIABLES, vr::SMOOTHING_SPEED);
    assert_eq!(brake_torque(&mut b, &mut v, 0.0, 1.0), 0.0);
    for w in [100.0 * eps, 1.0, 6.872, 100.0] {
        let t = brake_torque(&mut b, &mut v, w, 0.7);
        assert!((t - 0.7 * t_c).abs() <= 1e-9 * t_c, "at {w} rad/s: {t}");
    }
    // tanh(1) of the full torque one smoothing speed from rest.
    let t = brake_torque(&mut b, &mut v, eps, 1.0);
    assert!((t - t_c * 1f64.tanh()).abs() <= 1e-12 * t_c);
}

#[test]
fn brake_rejects_an_unknown_characteristic() {
    use magnetic_brake::description::vr;
    let v = Values::start_with(
        MagneticBrake::VARIABLES,
        &[(vr::CHARACTERISTIC, Value::Integer(3))],
    )
    .expect("value references of the brake");
    let err = MagneticBrake::build(&v, &Ok(None)).expect_err("refused");
    assert_eq!(err, magnetic_brake::BrakeError::Characteristic(3));
    assert!(err.to_string().contains("characteristic"), "{err}");
}
