//! Helpers shared by the dynamics tests: running the model and amplitude spectra.
#![allow(dead_code)]

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Inputs, Model, ModelOptions, Outputs};
use rustfft::{num_complex::Complex, FftPlanner};
use std::f64::consts::PI;

/// The paper samples at 10240 Hz; the FMU's communication step.
pub const STEP: f64 = 1.0 / 10240.0;
/// 30 Hz input (paper).
pub const INPUT_HZ: f64 = 30.0;
/// Load torque used by the tests, N.m (lighter than the FMU's default 274.29 N.m; every mesh
/// stays loaded).
pub const LOAD: f64 = 100.0;

pub fn inputs() -> Inputs {
    Inputs {
        input_speed: 2.0 * PI * INPUT_HZ,
        input_torque: 0.0,
        load_torque: LOAD,
        input_torque_slope: 0.0,
        load_torque_slope: 0.0,
    }
}

pub fn crack_half_through() -> CrackLevel {
    CrackLevel {
        depth_fraction: 0.5,
        width: 0.0,
        through: true,
    }
}

pub fn model(crack: CrackLevel) -> Model {
    Model::new(&GearboxDescription::paper(), ModelOptions::default(), crack).unwrap()
}

/// Runs `settle` s, then records `pick(outputs)` for `span` s at the communication step.
pub fn record<T>(
    model: &mut Model,
    settle: f64,
    span: f64,
    pick: impl Fn(&Outputs) -> T,
) -> Vec<T> {
    let inputs = inputs();
    let mut state = model.initial_state(&inputs);
    let mut out = model.new_outputs();
    let (n0, n1) = (
        (settle / STEP).round() as usize,
        (span / STEP).round() as usize,
    );
    let mut x = Vec::with_capacity(n1);
    for i in 0..n0 + n1 {
        model.advance(&mut state, &inputs, STEP, &mut out).unwrap();
        if i >= n0 {
            x.push(pick(&out));
        }
    }
    x
}

/// Single-sided amplitude spectrum with a Hann window (amplitude of a sine on a bin is exact);
/// returns (bin spacing in Hz, amplitudes).
pub fn amplitude_spectrum(x: &[f64], dt: f64) -> (f64, Vec<f64>) {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect();
    let gain: f64 = w.iter().sum();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&w)
        .map(|(&v, &wi)| Complex::new((v - mean) * wi, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let amp = buf[..n / 2].iter().map(|c| 2.0 * c.norm() / gain).collect();
    (1.0 / (n as f64 * dt), amp)
}

/// Largest amplitude within +-`tol` Hz of `f`: (frequency of that bin, amplitude).
pub fn line(df: f64, amp: &[f64], f: f64, tol: f64) -> (f64, f64) {
    let lo = ((f - tol) / df).floor().max(0.0) as usize;
    let hi = (((f + tol) / df).ceil() as usize).min(amp.len() - 1);
    (lo..=hi)
        .map(|i| (i as f64 * df, amp[i]))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

/// Median amplitude over a band: the noise floor the lines are compared with.
pub fn floor_between(df: f64, amp: &[f64], lo: f64, hi: f64) -> f64 {
    let mut v: Vec<f64> = amp[(lo / df) as usize..(hi / df) as usize].to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
