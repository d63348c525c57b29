//! Linear-phase low-pass FIR by the Parks-McClellan algorithm (Remez exchange: the optimal
//! equiripple design; T. W. Parks and J. H. McClellan, IEEE Trans. Circuit Theory 19(2), 1972;
//! Oppenheim & Schafer, Discrete-Time Signal Processing, 3rd ed., 2010, sec. 7.7). It minimises
//! the largest weighted error, so with a weight delta_p / delta_s on the stopband the passband
//! error is delta_p and the stopband error delta_s: where the passband tolerance (0.1 dB) is far
//! looser than the stopband's (80 dB), it needs fewer taps than the Kaiser window, whose error is
//! the same in both bands (Kaiser's estimates: O&S eqs. 7.63 and 7.117).
//!
//! The exchange is the `pm-remez` crate's (a maintained implementation, robust by the Chebyshev
//! proxy root finding of S. I. Filip, ACM TOMS 43(1), 2016). This module sets the bands and the
//! weight, makes the taps sum to 1 and exactly symmetric, and checks the result on a dense grid
//! (`meets`), which the caller uses to lengthen a design that misses.

use std::f64::consts::PI;

/// What one stage must meet, in cycles per input sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bands {
    /// Passband edge.
    pub pass: f64,
    /// Stopband edge (the stopband runs to 0.5).
    pub stop: f64,
    /// Largest passband error (the amplitude within 1 +- delta_p, before the sum is made 1).
    pub delta_pass: f64,
    /// Largest stopband amplitude.
    pub delta_stop: f64,
}

impl Bands {
    /// Kaiser's estimate of the length an optimal design needs (O&S eq. 7.117:
    /// M = (-10 log10(delta_p delta_s) - 13) / (2.324 dw), M + 1 taps).
    pub fn estimated_taps(&self) -> usize {
        let dw = 2.0 * PI * (self.stop - self.pass);
        let m = (-10.0 * (self.delta_pass * self.delta_stop).log10() - 13.0) / (2.324 * dw);
        m.ceil().max(2.0) as usize + 1
    }
}

/// The optimal design of `len` taps (odd) for `bands`: symmetric, summing to 1; `None` where the
/// exchange fails (the caller then falls back to the Kaiser window).
pub fn lowpass(len: usize, bands: &Bands) -> Option<Vec<f64>> {
    use pm_remez::{constant, pm_parameters, pm_remez, BandSetting};
    let weight = bands.delta_pass / bands.delta_stop;
    let settings = [
        BandSetting::new(0.0, bands.pass, constant(1.0)).ok()?,
        BandSetting::with_weight(bands.stop, 0.5, constant(0.0), constant(weight)).ok()?,
    ];
    let parameters = pm_parameters(len, &settings).ok()?;
    let design = pm_remez(&parameters).ok()?;
    let mut taps = design.impulse_response;
    if taps.len() != len || taps.iter().any(|t| !t.is_finite()) {
        return None;
    }
    // Exactly symmetric (the folded dot product assumes it) and unit gain at DC, as the Kaiser
    // designs: scaling leaves the peak-to-peak ripple in dB and the attenuation's shape alone.
    for i in 0..len / 2 {
        taps[len - 1 - i] = taps[i];
    }
    let sum: f64 = taps.iter().sum();
    if !(sum.is_finite() && sum > 0.0) {
        return None;
    }
    taps.iter_mut().for_each(|t| *t /= sum);
    Some(taps)
}

/// The zero-phase amplitude of symmetric taps of odd length at `points` + 1 frequencies
/// k / (2 points), k = 0 ..= points, cycles per sample: A(w) = t_c + 2 sum_k t_{c+k} cos(k w) by
/// Clenshaw's recurrence (no cosine per tap).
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

/// Whether symmetric taps of odd length meet `bands` on a grid of about 16 points per sidelobe
/// (8 L points over [0, 0.5]): the passband within a peak-to-peak ratio of
/// (1 + delta_p) / (1 - delta_p), the stopband at most delta_s (relative to the passband's
/// mean gain), and nowhere, the transition band included, above the passband's peak (so that a
/// later stage's stopband is not lifted).
pub fn meets(taps: &[f64], bands: &Bands) -> bool {
    let points = 8 * taps.len();
    let a = amplitude_grid(taps, points);
    let f = |k: usize| 0.5 * k as f64 / points as f64;
    let (mut hi, mut lo, mut stop, mut all) = (0.0f64, f64::INFINITY, 0.0f64, 0.0f64);
    for (k, a) in a.iter().enumerate() {
        if f(k) <= bands.pass {
            hi = hi.max(*a);
            lo = lo.min(*a);
        } else if f(k) >= bands.stop {
            stop = stop.max(a.abs());
        }
        all = all.max(a.abs());
    }
    let ratio = (1.0 + bands.delta_pass) / (1.0 - bands.delta_pass);
    lo > 0.0 && hi / lo <= ratio && stop <= bands.delta_stop * 0.5 * (hi + lo) && all <= hi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_amplitude_is_the_cosine_sum() {
        let taps = [0.1, -0.2, 0.35, 0.5, 0.35, -0.2, 0.1];
        let grid = amplitude_grid(&taps, 40);
        for (k, a) in grid.iter().enumerate() {
            let f = 0.5 * k as f64 / 40.0;
            let direct: f64 = taps
                .iter()
                .enumerate()
                .map(|(i, t)| t * (2.0 * PI * f * (i as f64 - 3.0)).cos())
                .sum();
            assert!((a - direct).abs() < 1e-14, "k = {k}: {a} against {direct}");
        }
    }

    /// The optimal design of the estimated length (plus a few taps) meets its bands, needs fewer
    /// taps than the Kaiser window for the same attenuation, and its passband error is near
    /// delta_p, not delta_s.
    #[test]
    fn an_optimal_design_meets_its_bands_with_fewer_taps_than_kaiser() {
        let bands = Bands {
            pass: 0.4 / 3.0,
            stop: 0.5 / 3.0,
            delta_pass: 0.0015,
            delta_stop: 10f64.powf(-81.0 / 20.0),
        };
        let est = bands.estimated_taps() | 1;
        let len = (est..est + 40)
            .step_by(2)
            .find(|&len| lowpass(len, &bands).is_some_and(|t| meets(&t, &bands)))
            .expect("a length near the estimate meets the bands");
        let kaiser = (81.0 - 8.0) / (2.285 * 2.0 * PI * (bands.stop - bands.pass)) + 1.0;
        assert!(
            (len as f64) < 0.8 * kaiser,
            "{len} taps against Kaiser's {kaiser}"
        );
        let taps = lowpass(len, &bands).unwrap();
        assert!(taps.iter().eq(taps.iter().rev()));
        assert!((taps.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    }
}
