//! Step-size convergence: the paper's signal (stage-1 carrier acceleration) at the lines it
//! follows, 3 f_m1 = 1500 Hz and 3 f_m1 + f_g = 1575 Hz, changes by less than 1 % when the
//! internal step is halved (crack 50 % deep, through the width), and so do the weaker
//! sidebands 3 f_m1 +- 2 f_g (2 % for the weakest), in the step-mean acceleration (`carrier_mean_angular_acceleration`,
//! anti-aliased by the step's box filter). The point samples (`carrier_angular_acceleration`)
//! also carry the aliases of the modes above 20 kHz, whose ringing after each tooth engagement
//! the step renders less exactly near its stability limit; they converge more slowly.

mod dynamics_common;
use dynamics_common::*;

/// Amplitudes at `freqs` of the mean and the point signal with the internal step divided by
/// each of `divide`.
fn amplitudes(freqs: &[f64], divide: &[f64]) -> Vec<(Vec<f64>, Vec<f64>)> {
    divide
        .iter()
        .map(|d| {
            let mut m = model(crack_half_through());
            let h = m.internal_step() / d;
            m.set_internal_step(h).unwrap();
            let both = record(&mut m, 0.2, 0.8, |o| {
                (
                    o.carrier_mean_angular_acceleration[0],
                    o.carrier_angular_acceleration[0],
                )
            });
            let (mean, point): (Vec<f64>, Vec<f64>) = both.into_iter().unzip();
            let at = |x: &[f64]| {
                let (df, a) = amplitude_spectrum(x, STEP);
                freqs.iter().map(|&f| line(df, &a, f, df).1).collect()
            };
            (at(&mean), at(&point))
        })
        .collect()
}

#[test]
fn carrier_lines_converge_when_the_internal_step_is_halved() {
    let desc = gearbox_model::description::GearboxDescription::paper();
    let s1 = &desc.stages[0];
    let f_r = INPUT_HZ;
    let f_c = f_r * f64::from(s1.sun_teeth) / f64::from(s1.sun_teeth + s1.ring_teeth);
    let f_m = f64::from(s1.ring_teeth) * f_c;
    let f_g = f64::from(s1.planets) * (f_r - f_c);
    let freqs = [
        3.0 * f_m,
        3.0 * f_m + f_g,
        3.0 * f_m - 2.0 * f_g,
        3.0 * f_m + 2.0 * f_g,
    ];
    let amps = amplitudes(&freqs, &[1.0, 2.0, 4.0]);
    for (j, f) in freqs.iter().enumerate() {
        let change = |k: usize, point: bool| {
            let pick = |i: usize| if point { amps[i].1[j] } else { amps[i].0[j] };
            (pick(k) / pick(0) - 1.0).abs()
        };
        println!(
            "{f} Hz, mean: {:.4} -> {:.4} -> {:.4} rad/s^2 (halved {:.3} %, quartered {:.3} %); \
             point: {:.4} -> {:.4} -> {:.4} (halved {:.3} %, quartered {:.3} %)",
            amps[0].0[j],
            amps[1].0[j],
            amps[2].0[j],
            100.0 * change(1, false),
            100.0 * change(2, false),
            amps[0].1[j],
            amps[1].1[j],
            amps[2].1[j],
            100.0 * change(1, true),
            100.0 * change(2, true)
        );
        // 1 %; 2 % for 3 f_m1 - 2 f_g, the weakest line (measured 0.8 % and 0.9 %).
        let limit = if j == 2 { 0.02 } else { 0.01 };
        assert!(
            change(1, false) < limit && change(2, false) < limit,
            "{f} Hz line of the mean signal changes by {:.2} % (h/2), {:.2} % (h/4)",
            100.0 * change(1, false),
            100.0 * change(2, false)
        );
    }
    // The mean over a step is a box filter of the step's length: at 1500 Hz, far below the
    // aliased band, it scales the point signal's line by sinc(f h) (0.965), measured at h/4.
    let x = 3.0 * f_m * STEP;
    let sinc = (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x);
    let ratio = amps[2].0[0] / (amps[2].1[0] * sinc);
    assert!(
        (ratio - 1.0).abs() < 0.005,
        "1500 Hz: mean / (point x sinc) = {ratio}"
    );
    // The point samples at the paper's two lines: within 3 % of the quarter step.
    for (j, f) in freqs.iter().enumerate().take(2) {
        let off = (amps[2].1[j] / amps[0].1[j] - 1.0).abs();
        assert!(
            off < 0.03,
            "{f} Hz line of the point signal off by {:.2} % at h/4",
            100.0 * off
        );
    }
}
