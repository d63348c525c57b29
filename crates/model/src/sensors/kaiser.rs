//! Linear-phase low-pass FIR by the window method with a Kaiser window: the ideal low-pass
//! impulse response (a sinc) cut to `len` taps and weighted by
//! w[i] = I0(beta sqrt(1 - (2 i / (len - 1) - 1)^2)) / I0(beta), then scaled to unit gain at
//! DC (the same construction as SciPy's `firwin` with `window=("kaiser", beta)`, scale=True).
//!
//! Kaiser's design rules (J. F. Kaiser, "Nonrecursive digital filter design using the
//! I0-sinh window function", Proc. IEEE ISCAS 1974; Oppenheim & Schafer, Discrete-Time Signal
//! Processing, 3rd ed., 2010, eqs. 7.62-7.63): for a peak approximation error of A dB
//! (A = -20 log10 delta, the same delta in pass- and stopband),
//! beta = 0.1102 (A - 8.7) for A > 50, and the length needed for a transition band of
//! `dw` rad/sample is len - 1 = (A - 8) / (2.285 dw).
//!
//! The modified Bessel function I0 comes from the `puruspe` crate. The window method is written
//! out here because no maintained Rust crate offers a Kaiser-window FIR design (sci-rs 0.4
//! designs IIR filters only).

use std::f64::consts::PI;

/// Kaiser's beta for a peak error of `atten_db` dB (his rule for attenuations above 50 dB).
pub fn beta_for(atten_db: f64) -> f64 {
    0.1102 * (atten_db - 8.7)
}

/// The attenuation, dB, that Kaiser's length rule gives for `len` taps and a transition band of
/// `dw` rad/sample.
pub fn attenuation_for(len: usize, dw: f64) -> f64 {
    8.0 + 2.285 * dw * (len as f64 - 1.0)
}

/// The taps of a low-pass with cutoff `cutoff` (cycles per sample, 0 < cutoff < 0.5: the
/// middle of the transition band), `len` taps, Kaiser window of parameter `beta`; symmetric,
/// summing to 1.
pub fn lowpass(len: usize, cutoff: f64, beta: f64) -> Vec<f64> {
    let centre = (len as f64 - 1.0) / 2.0;
    let i0_beta = puruspe::In(0, beta);
    let mut taps: Vec<f64> = (0..len)
        .map(|i| {
            let t = i as f64 - centre;
            let x = 2.0 * PI * cutoff * t;
            let sinc = if t == 0.0 { 1.0 } else { x.sin() / x };
            let r = if centre > 0.0 { t / centre } else { 0.0 };
            let window = puruspe::In(0, beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta;
            2.0 * cutoff * sinc * window
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    taps.iter_mut().for_each(|t| *t /= sum);
    taps
}

/// The amplitude response of symmetric taps at `f` cycles per sample: the real zero-phase
/// part of the DTFT (the linear phase removed), so its sign shows in the stopband.
pub fn amplitude(taps: &[f64], f: f64) -> f64 {
    let centre = (taps.len() as f64 - 1.0) / 2.0;
    taps.iter()
        .enumerate()
        .map(|(i, t)| t * (2.0 * PI * f * (i as f64 - centre)).cos())
        .sum()
}

/// The amplitude of symmetric taps of odd length at `points` + 1 frequencies k / (2 points),
/// k = 0 ..= points, cycles per sample: A(w) = t_c + 2 sum_k t_{c+k} cos(k w) by Clenshaw's
/// recurrence (one cosine per frequency, not per tap).
pub fn amplitude_grid(taps: &[f64], points: usize) -> Vec<f64> {
    let c = taps.len() / 2;
    (0..=points)
        .map(|k| {
            let w = PI * k as f64 / points as f64;
            let x2 = 2.0 * w.cos();
            // A = sum_k a_k cos(k w), a_0 = t_c, a_k = 2 t_{c+k}: b_k = a_k + x2 b_{k+1} - b_{k+2}
            // from k = M down to 1, then A = a_0 + b_1 cos w - b_2.
            let (mut b1, mut b2) = (0.0, 0.0);
            for t in taps[c + 1..].iter().rev() {
                let b0 = 2.0 * t + x2 * b1 - b2;
                b2 = b1;
                b1 = b0;
            }
            taps[c] + 0.5 * x2 * b1 - b2
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_amplitude_is_the_cosine_sum() {
        let taps = [0.1, -0.2, 0.35, 0.5, 0.35, -0.2, 0.1];
        for (k, a) in amplitude_grid(&taps, 40).iter().enumerate() {
            let f = 0.5 * k as f64 / 40.0;
            assert!((a - amplitude(&taps, f)).abs() < 1e-14, "k = {k}");
        }
    }

    #[test]
    fn taps_are_symmetric_with_unit_dc_gain() {
        let taps = lowpass(101, 0.1, beta_for(80.0));
        for (a, b) in taps.iter().zip(taps.iter().rev()) {
            assert_eq!(a, b);
        }
        assert!((amplitude(&taps, 0.0) - 1.0).abs() < 1e-14);
    }

    /// Kaiser's rules hold for a plain design: 80 dB asked, the length from his rule, the
    /// stopband peak within 1.5 dB of 80 dB (the rule is an estimate: this is why the
    /// anti-alias design adds a margin) and the passband error of the same order, 1e-4.
    #[test]
    fn kaiser_rules_meet_the_asked_attenuation() {
        let (fp, fs) = (0.1, 0.15);
        let dw = 2.0 * PI * (fs - fp);
        let len = ((80.0 - 8.0) / (2.285 * dw)).ceil() as usize + 1;
        let taps = lowpass(len, 0.5 * (fp + fs), beta_for(80.0));
        let grid = |a: f64, b: f64| (0..=2000).map(move |k| a + (b - a) * k as f64 / 2000.0);
        let pass = grid(0.0, fp).map(|f| (amplitude(&taps, f) - 1.0).abs());
        let stop = grid(fs, 0.5).map(|f| amplitude(&taps, f).abs());
        let pass = pass.fold(0.0, f64::max);
        let stop = stop.fold(0.0, f64::max);
        let stop_db = 20.0 * stop.log10();
        assert!(pass < 1.5e-4, "passband error {pass}");
        assert!((stop_db + 80.0).abs() < 1.5, "stopband peak {stop_db} dB");
    }
}
