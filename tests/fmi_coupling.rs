//! Coupling with the user's own models (docs/coupling.md): the warnings a wiring mistake gets,
//! the limits of the slope ports, signed load torques (a tiny negative value from a fan model,
//! an overrunning load), and a start from rest in drive_mode 2.

mod fmi_common;

use fmi_common::*;

const WARNING: fmi2Status = fmi2Status::fmi2Warning;

fn warnings(f: &Fmu) -> Vec<String> {
    f.entries()
        .into_iter()
        .filter(|e| e.status == WARNING)
        .map(|e| e.message)
        .collect()
}

fn steps(f: &Fmu, t0: f64, n: usize) -> f64 {
    let mut t = t0;
    for _ in 0..n {
        assert_eq!(f.step(t, H), OK, "{:?}", f.entries());
        t += H;
    }
    t
}

#[test]
fn input_torque_in_drive_mode_1_is_ignored_with_one_warning() {
    let f = Fmu::new("torque in speed mode");
    f.init();
    let w0 = f.get_reals(&[vr::INPUT_SHAFT_SPEED])[0];
    assert_eq!(f.set_real(vr::INPUT_TORQUE, 50.0), OK);
    steps(&f, 0.0, 20);
    let w = warnings(&f);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("input_torque = 5e1 N.m") && w[0].contains("drive_mode = 2"),
        "{w:?}"
    );
    // Ignored indeed: the drive end still follows input_speed.
    let w1 = f.get_reals(&[vr::INPUT_SHAFT_SPEED])[0];
    assert!((w1 - w0).abs() < 1e-3 * w0, "{w0} {w1}");
}

#[test]
fn input_speed_after_initialization_in_drive_mode_2_gets_one_warning() {
    let f = Fmu::new("speed in torque mode");
    f.setup(None);
    f.enter();
    assert_eq!(f.set_integer(vr::DRIVE_MODE, 2), OK);
    assert_eq!(f.exit(), OK);
    steps(&f, 0.0, 5);
    assert!(warnings(&f).is_empty(), "{:?}", warnings(&f));
    assert_eq!(f.set_real(vr::INPUT_SPEED, 100.0), OK);
    steps(&f, 5.0 * H, 5);
    assert_eq!(f.set_real(vr::INPUT_SPEED, 120.0), OK);
    steps(&f, 10.0 * H, 5);
    let w = warnings(&f);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("input_speed = 1e2 rad/s") && w[0].contains("feed input_torque"),
        "{w:?}"
    );
}

#[test]
fn drive_mode_2_starts_from_rest_by_default_and_at_initial_input_speed_when_set() {
    let f = Fmu::new("from rest");
    f.setup(None);
    f.enter();
    assert_eq!(f.set_integer(vr::DRIVE_MODE, 2), OK);
    assert_eq!(f.set_real(vr::LOAD_TORQUE, 0.0), OK);
    assert_eq!(f.exit(), OK);
    let r = f.get_reals(&[
        vr::INPUT_SHAFT_SPEED,
        vr::OUTPUT_SHAFT_SPEED,
        vr::INPUT_SHAFT_TORQUE,
    ]);
    assert!(r.iter().all(|x| x.abs() < 1e-6), "{r:?}");
    let g = Fmu::new("at speed");
    g.setup(None);
    g.enter();
    assert_eq!(g.set_integer(vr::DRIVE_MODE, 2), OK);
    assert_eq!(g.set_real(vr::INITIAL_INPUT_SPEED, 100.0), OK);
    assert_eq!(g.exit(), OK);
    // The initial outputs are those one internal step (about 6 us) after the start, with the
    // default load braking and no drive torque yet.
    let w = g.get_reals(&[vr::INPUT_SHAFT_SPEED])[0];
    assert!((w - 100.0).abs() < 0.1, "{w}");
}

#[test]
fn a_tiny_negative_load_torque_works_and_a_signed_overrunning_load_drives_the_shaft() {
    for convention in [1, 2] {
        let f = Fmu::new("tiny negative");
        f.init();
        assert_eq!(f.set_real(vr::LOAD_TORQUE, -2.9e-30), OK);
        steps(&f, 0.0, 3);
        drop(f);
        // drive_mode 2 from rest, no drive torque, the load drives by 50 N.m.
        let g = Fmu::new("overrunning");
        g.setup(None);
        g.enter();
        assert_eq!(g.set_integer(vr::DRIVE_MODE, 2), OK);
        assert_eq!(g.set_integer(vr::LOAD_CONVENTION, convention), OK);
        assert_eq!(g.set_real(vr::LOAD_TORQUE, -50.0), OK);
        assert_eq!(g.exit(), OK);
        steps(&g, 0.0, 200);
        let w = g.get_reals(&[vr::OUTPUT_SHAFT_SPEED])[0];
        if convention == 2 {
            // Signed: -T on the load rotor, so it accelerates forwards from rest.
            assert!(w > 1e-3, "output speed {w} rad/s");
        } else {
            // A brake's torque fades to nothing at rest (tanh of the speed): nothing moves.
            assert!(w.abs() < 1e-6, "output speed {w} rad/s");
        }
    }
}

#[test]
fn a_slope_beyond_what_the_internal_step_takes_is_refused_naming_the_input() {
    let f = Fmu::new("slope limit");
    f.init();
    assert_eq!(f.set_real(vr::LOAD_TORQUE_SLOPE, 80.0), OK);
    steps(&f, 0.0, 3);
    assert_eq!(f.set_real(vr::LOAD_TORQUE_SLOPE, 1e5), OK);
    assert_eq!(f.step(3.0 * H, H), ERROR);
    f.assert_error_logged(&["load_torque_slope = 1e5 N.m.s/rad", "load_inertia"]);
    let g = Fmu::new("drive slope limit");
    g.setup(None);
    g.enter();
    assert_eq!(g.set_integer(vr::DRIVE_MODE, 2), OK);
    assert_eq!(g.exit(), OK);
    assert_eq!(g.set_real(vr::INPUT_TORQUE_SLOPE, -1e5), OK);
    assert_eq!(g.step(0.0, H), ERROR);
    g.assert_error_logged(&["input_torque_slope = -1e5 N.m.s/rad", "drive_inertia"]);
}

#[test]
fn without_a_slope_the_outputs_are_those_of_a_held_load_bit_for_bit() {
    // load_torque_slope = 0 is the held torque of every earlier version: the same numbers.
    let run = |slope: Option<f64>| {
        let f = Fmu::new("held");
        f.init();
        if let Some(s) = slope {
            assert_eq!(f.set_real(vr::LOAD_TORQUE_SLOPE, s), OK);
        }
        steps(&f, 0.0, 50);
        f.get_reals(&[vr::CARRIER1_ANGULAR_ACCELERATION, vr::OUTPUT_SHAFT_SPEED])
    };
    let held = run(None);
    assert_eq!(held, run(Some(0.0)));
    // And a slope changes the motion (the load follows the speed within the step).
    assert_ne!(held, run(Some(500.0)));
}
