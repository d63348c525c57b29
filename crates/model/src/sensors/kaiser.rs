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
/// k = 0 ..= points, cycles per sample: the DFT of length 2 points of the taps placed around
/// index 0 (the centre tap at 0, tap c + j at j and at -j modulo the length; taps beyond the
/// length fold onto it, which is what sampling the spectrum at these frequencies does), whose
/// result is the real zero-phase amplitude A(w) = t_c + 2 sum_j t_{c+j} cos(j w). By the
/// `rustfft` crate: O(points log points) instead of points x len / 2 products of a cosine sum
/// (Clenshaw's recurrence before), 3.5 M instructions instead of 34.6 M for the check of the
/// 885-tap design of 17 substeps per step (docs/performance.md, "The filter design").
pub fn amplitude_grid(taps: &[f64], points: usize) -> Vec<f64> {
    use rustfft::{num_complex::Complex, FftPlanner};
    let size = 2 * points.max(1);
    let c = taps.len() / 2;
    let mut buf = vec![Complex::new(0.0, 0.0); size];
    for (i, t) in taps.iter().enumerate() {
        // (i - c) modulo size, without a negative intermediate.
        let j = (i % size + size - c % size) % size;
        buf[j].re += t;
    }
    FftPlanner::new().plan_fft_forward(size).process(&mut buf);
    buf.truncate(points + 1);
    buf.into_iter().map(|z| z.re).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_amplitude_is_the_cosine_sum() {
        // A short filter on a fine grid, a long design on its own grid (8 L points, as the
        // checks use it), and taps longer than the grid (folded in time).
        let short = [0.1, -0.2, 0.35, 0.5, 0.35, -0.2, 0.1];
        let long = lowpass(885, 0.5 / 17.0, beta_for(80.5));
        for (taps, points) in [(&short[..], 40), (&long[..], 8 * 885), (&short[..], 2)] {
            let grid = amplitude_grid(taps, points);
            assert_eq!(grid.len(), points + 1);
            for (k, a) in grid.iter().enumerate() {
                let f = 0.5 * k as f64 / points as f64;
                let exact = amplitude(taps, f);
                assert!(
                    (a - exact).abs() < 1e-13,
                    "{} taps, k = {k}: {a} against {exact}",
                    taps.len()
                );
            }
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
