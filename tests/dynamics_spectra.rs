//! Spectra of the simulated carrier accelerations (the paper's signals) at 30 Hz input, all
//! characteristic frequencies computed here from the tooth counts:
//! - stage 1 carries the stage-1 mesh frequency f_m1 = Zr1 f_c1 and its harmonics;
//! - stage 2 carries the stage-2 mesh frequency f_m2 = Zr2 f_c2;
//! - a crack on a stage-1 sun tooth adds sidebands k f_m1 + h f_g, f_g = N1 (f_r1 - f_c1) the
//!   rate at which the cracked tooth meets a planet, absent (far weaker) when healthy.
//!
//! Records last 1.6 s (16384 samples at 10240 Hz): a whole number of periods of every line of
//! both stages (the sun turns relative to carrier 1 at 25 Hz, f_m2 = 875/8 Hz; 1.6 s = 40 and
//! 175 periods), so each line sits on a bin and nothing leaks. Frequencies are checked within
//! one FFT bin (0.625 Hz). The first 0.2 s (7 time constants of the lowest, 280 Hz, mode) are
//! discarded as start-up transient.

mod dynamics_common;
use dynamics_common::*;
use gearbox_model::description::{CrackLevel, GearboxDescription};

struct Freqs {
    f_m1: f64,
    f_g: f64,
    f_m2: f64,
}

fn freqs() -> Freqs {
    let d = GearboxDescription::paper();
    let (s1, s2) = (&d.stages[0], &d.stages[1]);
    let ratio = |s: &gearbox_model::description::Stage| {
        f64::from(s.sun_teeth) / f64::from(s.sun_teeth + s.ring_teeth)
    };
    let f_c1 = INPUT_HZ * ratio(s1);
    let f_c2 = f_c1 * ratio(s2);
    Freqs {
        f_m1: f64::from(s1.ring_teeth) * f_c1,
        f_g: f64::from(s1.planets) * (INPUT_HZ - f_c1),
        f_m2: f64::from(s2.ring_teeth) * f_c2,
    }
}

const SETTLE: f64 = 0.2;
const SPAN: f64 = 1.6;

fn spectrum(crack: CrackLevel, stage: usize) -> (f64, Vec<f64>) {
    let mut m = model(crack);
    let x = record(&mut m, SETTLE, SPAN, |o| {
        o.carrier_angular_acceleration[stage]
    });
    amplitude_spectrum(&x, STEP)
}

#[test]
fn stage_one_carries_the_mesh_harmonics_its_phasing_selects() {
    // Parker & Lin (2004, J. Mech. Des. 126): with equally spaced planets the sun-planet mesh
    // forces add up in the torsional (rotational-mode) direction only at the harmonics k where
    // k Zs / N is an integer; for Zs = 20, N = 3 that is k = 3, 6, 9 -- the lines the paper
    // finds strongest in the simulated carrier acceleration.
    let f = freqs();
    assert_eq!(f.f_m1, 500.0, "the paper's stage-1 mesh frequency");
    let d = GearboxDescription::paper();
    let (zs, n) = (d.stages[0].sun_teeth, d.stages[0].planets);
    let (df, a) = spectrum(CrackLevel::HEALTHY, 0);
    let floor = floor_between(df, &a, 50.0, 4000.0);
    let amp: Vec<f64> = (1..=9)
        .map(|k| {
            let (at, amp) = line(df, &a, k as f64 * f.f_m1, df);
            println!("{k} f_m1: {at} Hz, {amp:.3e} rad/s^2 (floor {floor:.3e})");
            assert!((at - k as f64 * f.f_m1).abs() <= df);
            amp
        })
        .collect();
    let in_phase = |k: u32| (k * zs) % n == 0;
    let strongest = (1..=9u32)
        .max_by(|&i, &j| amp[i as usize - 1].total_cmp(&amp[j as usize - 1]))
        .unwrap();
    assert!(in_phase(strongest), "strongest harmonic {strongest} f_m1");
    for k in (1..=9u32).filter(|&k| in_phase(k)) {
        assert!(
            amp[k as usize - 1] > 100.0 * floor,
            "{k} f_m1: {}",
            amp[k as usize - 1]
        );
    }
    // The first harmonics out of phase are cancelled by the phasing (below a tenth of 3 f_m1).
    for k in [1usize, 2] {
        assert!(
            amp[k - 1] < 0.1 * amp[2],
            "{k} f_m1 {} vs 3 f_m1 {}",
            amp[k - 1],
            amp[2]
        );
    }
}

#[test]
fn stage_two_carries_its_mesh_frequency() {
    let f = freqs();
    assert_eq!(f.f_m2, 109.375, "the paper's stage-2 mesh frequency");
    let (df, a) = spectrum(CrackLevel::HEALTHY, 1);
    let floor = floor_between(df, &a, 20.0, 1000.0);
    let (at, amp) = line(df, &a, f.f_m2, df);
    println!("f_m2: {at} Hz, {amp:.3e} rad/s^2 (floor {floor:.3e})");
    assert!((at - f.f_m2).abs() <= df);
    assert!(amp > 10.0 * floor, "f_m2 line {amp} against floor {floor}");
}

#[test]
fn a_cracked_sun_tooth_adds_sidebands_spaced_by_the_fault_frequency() {
    // Around 3 f_m1 (the harmonic the paper follows, 1500 Hz): 3 f_m1 + h f_g for h = -2..2
    // rise well above the healthy spectrum, 1575 Hz (the paper's line) the most.
    let f = freqs();
    assert_eq!(f.f_g, 75.0, "the paper's local fault frequency");
    let (df, healthy) = spectrum(CrackLevel::HEALTHY, 0);
    let (_, cracked) = spectrum(crack_half_through(), 0);
    let floor = floor_between(df, &cracked, 50.0, 4000.0);
    println!("median floor of the cracked spectrum, 50-4000 Hz: {floor:.3e}");
    for h in [-2i32, -1, 1, 2] {
        let fs = 3.0 * f.f_m1 + f64::from(h) * f.f_g;
        let (at, amp) = line(df, &cracked, fs, df);
        let (_, before) = line(df, &healthy, fs, df);
        println!("3 f_m1 {h:+} f_g = {fs} Hz: cracked {amp:.3e}, healthy {before:.3e}");
        assert!((at - fs).abs() <= df);
        assert!(amp > 5.0 * floor, "{fs} Hz: {amp} against floor {floor}");
        assert!(
            amp > 2.0 * before,
            "{fs} Hz: cracked {amp}, healthy {before}"
        );
    }
    let fs = 3.0 * f.f_m1 + f.f_g;
    let ratio = line(df, &cracked, fs, df).1 / line(df, &healthy, fs, df).1;
    assert!(
        ratio > 5.0,
        "{fs} Hz rises only {ratio} times with the crack"
    );
}
