//! Kinematics and torque balance from the simulation of the paper's gearbox: the mean speeds
//! follow the tooth-count ratios, and at steady state the output torque is the input torque
//! times the speed-reduction ratio (no friction in the model: power in = power out on average).

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Inputs, Model, ModelOptions};
use std::f64::consts::PI;

/// 30 Hz input, as in the paper.
const INPUT_HZ: f64 = 30.0;
const STEP: f64 = 1.0 / 10240.0;

struct Means {
    carrier: Vec<f64>,
    output_speed: f64,
    input_torque: f64,
    output_torque: f64,
}

/// Runs `settle` s, then averages over `span` s.
fn run(desc: &GearboxDescription, settle: f64, span: f64, load: f64) -> Means {
    let mut model = Model::new(desc, ModelOptions::default(), CrackLevel::HEALTHY).unwrap();
    let inputs = Inputs {
        input_speed: 2.0 * PI * INPUT_HZ,
        input_torque: 0.0,
        load_torque: load,
        input_torque_slope: 0.0,
        load_torque_slope: 0.0,
    };
    let mut state = model.initial_state(&inputs);
    let mut out = model.new_outputs();
    let stages = desc.stages.len();
    let (n0, n1) = ((settle / STEP) as usize, (span / STEP) as usize);
    let carriers: Vec<usize> = (0..stages)
        .map(|i| model.layout().stages[i].carrier()[2])
        .collect();
    let mut start_angle = vec![0.0; stages];
    let (mut ws, mut ti, mut to) = (0.0, 0.0, 0.0);
    for i in 0..n0 + n1 {
        if i == n0 {
            for (a, &c) in start_angle.iter_mut().zip(&carriers) {
                *a = state.q[c];
            }
        }
        model.advance(&mut state, &inputs, STEP, &mut out).unwrap();
        if i >= n0 {
            ws += out.output_shaft_speed;
            ti += out.input_shaft_torque;
            to += out.output_shaft_torque;
        }
    }
    let t = n1 as f64 * STEP;
    Means {
        // Mean speed from the angle turned: exact, whatever the vibration.
        carrier: carriers
            .iter()
            .zip(&start_angle)
            .map(|(&c, a)| (state.q[c] - a) / t)
            .collect(),
        output_speed: ws / n1 as f64,
        input_torque: ti / n1 as f64,
        output_torque: to / n1 as f64,
    }
}

#[test]
fn mean_speeds_follow_the_tooth_count_ratios() {
    let desc = GearboxDescription::paper();
    let m = run(&desc, 0.1, 0.2, 100.0);
    let w_in = 2.0 * PI * INPUT_HZ;
    // Carrier / sun with the ring held: Zs / (Zs + Zr) per stage, from the tooth counts.
    let mut expected = w_in;
    for (s, &w) in desc.stages.iter().zip(&m.carrier) {
        expected *= f64::from(s.sun_teeth) / f64::from(s.sun_teeth + s.ring_teeth);
        assert!(
            (w / expected - 1.0).abs() < 1e-4,
            "carrier speed {w} rad/s, kinematics {expected}"
        );
    }
    // 1/6 and 1/6 * 28/128 for the paper's gearbox.
    assert!((m.carrier[0] / w_in - 1.0 / 6.0).abs() < 1e-5);
    assert!((m.output_speed / w_in - 28.0 / 128.0 / 6.0).abs() < 1e-4 / 6.0);
}

#[test]
fn output_torque_is_input_torque_times_ratio() {
    let desc = GearboxDescription::paper();
    let load = 100.0;
    let m = run(&desc, 0.1, 0.2, load);
    println!(
        "input {} N.m, output {} N.m",
        m.input_torque, m.output_torque
    );
    let ratio: f64 = desc
        .stages
        .iter()
        .map(|s| f64::from(s.sun_teeth + s.ring_teeth) / f64::from(s.sun_teeth))
        .product();
    // Mean output shaft torque carries the brake torque; the input torque the same times the
    // speed ratio. Measured: 3e-6 and 8e-5 relative; tolerance 1e-3, because the averages over
    // 0.2 s still hold a residue of the lightly damped lowest torsional modes.
    assert!(
        (m.output_torque / load - 1.0).abs() < 1e-3,
        "output torque {} N.m against the brake's {load}",
        m.output_torque
    );
    assert!(
        (m.output_torque / (m.input_torque * ratio) - 1.0).abs() < 1e-3,
        "output {} N.m, input {} N.m x ratio {ratio}",
        m.output_torque,
        m.input_torque
    );
}
