//! Torque drive: Newton's second law for the whole drivetrain. With the input torque exceeding
//! the brake's by dT (referred to the input), the gearbox accelerates as one rigid body of
//! inertia J = u^T M u, u the rigid-body velocity pattern per unit input speed (every body at
//! its kinematic speed): d omega_in / dt = dT / J. Balanced, the speed holds.

mod dynamics_common;
use dynamics_common::*;
use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Drive, Inputs, Model, ModelOptions};

fn torque_model() -> Model {
    let options = ModelOptions {
        drive: Drive::Torque,
        ..Default::default()
    };
    Model::new(&GearboxDescription::paper(), options, CrackLevel::HEALTHY).unwrap()
}

/// Mean drive speed over the first and the last 0.05 s of `duration`.
fn speeds(m: &mut Model, inputs: &Inputs, duration: f64) -> (f64, f64) {
    let mut s = m.initial_state(inputs);
    let mut out = m.new_outputs();
    let n = (duration / STEP).round() as usize;
    let w = (0.05 / STEP).round() as usize;
    let (mut first, mut last) = (0.0, 0.0);
    for i in 0..n {
        m.advance(&mut s, inputs, STEP, &mut out).unwrap();
        if i < w {
            first += out.input_shaft_speed;
        }
        if i >= n - w {
            last += out.input_shaft_speed;
        }
    }
    (first / w as f64, last / w as f64)
}

#[test]
fn balanced_torque_holds_the_speed() {
    let mut m = torque_model();
    let inputs = Inputs {
        input_torque: LOAD * m.speed_ratio(),
        ..inputs()
    };
    let (a, b) = speeds(&mut m, &inputs, 0.3);
    println!("drive speed {a} -> {b} rad/s");
    // Measured: 1.4e-7 relative.
    assert!((b / a - 1.0).abs() < 1e-5, "{a} -> {b}");
}

#[test]
fn extra_torque_accelerates_the_drivetrain_as_newton_says() {
    let mut m = torque_model();
    // Rigid-body pattern per unit input speed, from the kinematic start.
    let u = m
        .initial_state(&Inputs {
            input_speed: 1.0,
            input_torque: 0.0,
            load_torque: 0.0,
            input_torque_slope: 0.0,
            load_torque_slope: 0.0,
        })
        .v;
    let lin = m.linearised(0.0);
    let uf: Vec<f64> = lin.free.iter().map(|&i| u[i]).collect();
    let mut j = 0.0;
    for (a, ua) in uf.iter().enumerate() {
        for (b, ub) in uf.iter().enumerate() {
            j += ua * lin.mass[(a, b)] * ub;
        }
    }
    let extra = 0.5; // N.m at the input
    let inputs = Inputs {
        input_torque: LOAD * m.speed_ratio() + extra,
        ..inputs()
    };
    let duration = 0.3;
    let (a, b) = speeds(&mut m, &inputs, duration);
    // The two windows' centres are (duration - 0.05) s apart.
    let measured = (b - a) / (duration - 0.05);
    let expected = extra / j;
    println!("J = {j:.4e} kg m^2: {measured:.4} rad/s^2 measured, {expected:.4} expected");
    // Measured: agreement to 1e-6 (the torsional vibration averages out over 0.05 s).
    assert!((measured / expected - 1.0).abs() < 1e-3);
}
