//! The anti-alias low-pass of the sensor outputs, designed for one communication step h cut
//! into n substeps: passband to 0.4 / h (ripple under 0.1 dB), at least 80 dB of attenuation
//! from 0.5 / h up, linear phase.
//!
//! Up to `DIRECT_SUBSTEPS` substeps the filter is one Kaiser-window FIR at the substep rate
//! (`kaiser`), of length 2 k n + 1: its group delay is k n substeps, exactly k communication
//! steps. k is the smallest whole number of steps for which Kaiser's length rule gives the
//! asked attenuation plus `MARGIN_DB`, lengthened while the response at the stopband edge misses
//! it; with the transition band 0.1 / h that is k = 26 (52 n + 1 taps) for every n but 1,
//! where k = 27.
//!
//! Longer steps first pre-integrate: blocks of m substeps go through a box filter of order
//! `BOX_ORDER` (a CIC decimator: the box of m substeps convolved with itself, the exact
//! discrete B-spline kernel of 3 m - 2 taps) to about `PER_STEP` intermediate samples per
//! step, and the Kaiser FIR runs on those. The box's nulls sit on every multiple of the
//! intermediate rate, so what folds onto the band below 0.5 / h is attenuated by
//! (0.5 / PER_STEP)^3 or more (about -95 dB at 31 samples per step); its droop at 0.4 / h is
//! under 0.01 dB. For the blocks to end on the communication points, n is rounded up to a
//! multiple of m (at most 1/31 more substeps, each shorter than h_max). Memory then grows as
//! 3 n / 32 samples per channel instead of 52 n; steps needing more than `MAX_SUBSTEPS` are
//! refused.

use super::kaiser;
use std::f64::consts::PI;

/// Passband edge, in units of the communication rate 1 / h.
pub const PASSBAND_EDGE: f64 = 0.4;
/// Stopband edge, in units of the communication rate (its Nyquist frequency).
pub const STOPBAND_EDGE: f64 = 0.5;
/// Least attenuation over the stopband, dB.
pub const STOPBAND_ATTENUATION_DB: f64 = 80.0;
/// Largest peak-to-peak passband ripple, dB.
pub const PASSBAND_RIPPLE_DB: f64 = 0.1;
/// Margin over Kaiser's length rule, which is an estimate (within about 1 dB in Kaiser's own
/// comparison with optimal designs; Oppenheim & Schafer sec. 7.6.1).
const MARGIN_DB: f64 = 1.0;
/// Margin of the check at the stopband edge over the asked attenuation, dB.
const EDGE_MARGIN_DB: f64 = 0.5;
/// Bound of the lengthening loop (the rule gives 26 steps, the shortest filter needs 27).
const MAX_DELAY_STEPS: usize = 40;
/// Substeps per communication step up to which the FIR runs at the substep rate (52 n + 1 taps:
/// 53 000 taps, 0.4 MB, at the limit).
pub const DIRECT_SUBSTEPS: usize = 1024;
/// Intermediate samples per communication step aimed at beyond `DIRECT_SUBSTEPS`.
pub const PER_STEP: usize = 32;
/// Order of the box pre-integration (CIC stages).
pub const BOX_ORDER: usize = 3;
/// Most substeps per communication step the filter takes (about 27 s at the paper gearbox's
/// internal step; its box stage then holds 0.4 M samples per channel).
pub const MAX_SUBSTEPS: usize = 1 << 22;

/// Why no filter could be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    #[error(
        "a communication step of {substeps} internal steps is longer than the anti-alias filter \
         takes ({max} internal steps)"
    )]
    StepTooLong { substeps: usize, max: usize },
}

/// One design: the substep structure and both stages' taps.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Substeps per communication step the design is for (n, rounded to a multiple of `block`).
    pub substeps: usize,
    /// Substeps per intermediate sample (m; 1: no pre-integration).
    pub block: usize,
    /// Intermediate samples per communication step (n / m).
    pub per_step: usize,
    /// The box stage's kernel, symmetric, summing to 1 (`[1.0]` when `block` is 1).
    pub box_kernel: Vec<f64>,
    /// The FIR's taps at the intermediate rate, symmetric, summing to 1.
    pub taps: Vec<f64>,
    /// The FIR's group delay in communication steps.
    pub delay_steps: usize,
}

/// The substeps a step that needs `n` of them takes: n itself up to `DIRECT_SUBSTEPS`, else n
/// rounded up to a multiple of the box block.
pub fn substeps_for(n: usize) -> usize {
    let (block, per_step) = structure(n.max(1));
    block * per_step
}

fn structure(n: usize) -> (usize, usize) {
    if n <= DIRECT_SUBSTEPS {
        (1, n)
    } else {
        let block = n.div_ceil(PER_STEP);
        (block, n.div_ceil(block))
    }
}

/// The box filter of `block` samples convolved `BOX_ORDER` times, by running sums.
fn box_kernel(block: usize) -> Vec<f64> {
    let mut kernel = vec![1.0 / block as f64; block];
    for _ in 1..BOX_ORDER {
        let mut next = vec![0.0; kernel.len() + block - 1];
        let mut run = 0.0;
        for (i, out) in next.iter_mut().enumerate() {
            if i < kernel.len() {
                run += kernel[i];
            }
            if i >= block {
                run -= kernel[i - block];
            }
            *out = run / block as f64;
        }
        kernel = next;
    }
    kernel
}

impl Design {
    /// The filter for a communication step cut into `n` substeps (n >= 1).
    pub fn for_substeps(n: usize) -> Result<Design, DesignError> {
        let n = n.max(1);
        if n > MAX_SUBSTEPS {
            return Err(DesignError::StepTooLong {
                substeps: n,
                max: MAX_SUBSTEPS,
            });
        }
        let (block, per_step) = structure(n);
        // Transition band in rad per intermediate sample.
        let dw = 2.0 * PI * (STOPBAND_EDGE - PASSBAND_EDGE) / per_step as f64;
        let asked = STOPBAND_ATTENUATION_DB + MARGIN_DB;
        let len = (asked - 8.0) / (2.285 * dw) + 1.0;
        let mut delay_steps = ((len - 1.0) / (2.0 * per_step as f64)).ceil() as usize;
        let cutoff = 0.5 * (PASSBAND_EDGE + STOPBAND_EDGE) / per_step as f64;
        let edge = STOPBAND_EDGE / per_step as f64;
        let floor = 10f64.powf(-(STOPBAND_ATTENUATION_DB + EDGE_MARGIN_DB) / 20.0);
        // The rule's estimate checked where the window method's error peaks, at the stopband
        // edge (the first sidelobe): short filters (one substep per step: 53 taps, 78.4 dB)
        // fall short of it and get longer.
        let taps = loop {
            let len = 2 * delay_steps * per_step + 1;
            let beta = kaiser::beta_for(kaiser::attenuation_for(len, dw));
            let taps = kaiser::lowpass(len, cutoff, beta);
            if kaiser::amplitude(&taps, edge).abs() <= floor || delay_steps >= MAX_DELAY_STEPS {
                break taps;
            }
            delay_steps += 1;
        };
        Ok(Design {
            substeps: block * per_step,
            block,
            per_step,
            box_kernel: if block == 1 {
                vec![1.0]
            } else {
                box_kernel(block)
            },
            taps,
            delay_steps,
        })
    }

    /// Group delay of the whole filter in substeps: the FIR's k n plus the box stage's
    /// (3 m - 3) / 2.
    pub fn delay_substeps(&self) -> f64 {
        (self.delay_steps * self.substeps) as f64 + 0.5 * (self.box_kernel.len() - 1) as f64
    }

    /// Group delay in seconds for the communication step `h`.
    pub fn delay(&self, h: f64) -> f64 {
        self.delay_substeps() * h / self.substeps as f64
    }

    /// Amplitude response from the substep samples to the outputs at frequency `f` in units of
    /// the communication rate (0 <= f <= n / 2): the box stage times the FIR, both zero-phase.
    pub fn amplitude(&self, f: f64) -> f64 {
        let per_substep = f / self.substeps as f64;
        let boxed = if self.block == 1 {
            1.0
        } else {
            kaiser::amplitude(&self.box_kernel, per_substep)
        };
        boxed * kaiser::amplitude(&self.taps, per_substep * self.block as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use rustfft::{num_complex::Complex, FftPlanner};

    /// |H| on the grid k / size cycles per substep, k <= size / 2, of the impulse response
    /// `kernel` (at the substep rate), by a zero-padded FFT.
    fn magnitude(kernel: &[f64], size: usize) -> Vec<f64> {
        let mut buf: Vec<Complex<f64>> = (0..size)
            .map(|i| Complex::new(kernel.get(i).copied().unwrap_or(0.0), 0.0))
            .collect();
        FftPlanner::new().plan_fft_forward(size).process(&mut buf);
        buf[..=size / 2].iter().map(|c| c.norm()).collect()
    }

    /// The response of the whole decimator (box stage and FIR, the FIR's taps spread to the
    /// substep rate) meets the specification for direct designs (1, 8 and 15 substeps:
    /// h = 1/20480 and 1/10240 s in the paper gearbox), the largest direct one and
    /// pre-integrated ones: peak-to-peak ripple over [0, 0.4 / h] under 0.1 dB, attenuation of
    /// 80 dB or more over [0.5 / h, substep Nyquist]. Grid: eight or more points per stopband
    /// lobe of the longer stage.
    #[test]
    fn response_meets_the_specification_for_several_substep_counts() {
        for n in [1, 2, 8, 15, 16, 150, 1024, 1025, 5000] {
            let d = Design::for_substeps(n).unwrap();
            assert!(d.substeps >= n && d.substeps % d.block == 0);
            let mut spread = vec![0.0; (d.taps.len() - 1) * d.block + 1];
            for (i, t) in d.taps.iter().enumerate() {
                spread[i * d.block] = *t;
            }
            let size = (8 * spread.len().max(d.box_kernel.len())).next_power_of_two();
            let fir = magnitude(&spread, size);
            let boxed = magnitude(&d.box_kernel, size);
            let h: Vec<f64> = fir.iter().zip(&boxed).map(|(a, b)| a * b).collect();
            // Grid index of a frequency in units of the communication rate.
            let at = |f: f64| f / d.substeps as f64 * size as f64;
            let pass = &h[..=at(PASSBAND_EDGE).floor() as usize];
            assert!(pass.len() > 100, "n = {n}: {} passband points", pass.len());
            let hi = pass.iter().copied().fold(0.0, f64::max);
            let lo = pass.iter().copied().fold(f64::INFINITY, f64::min);
            let ripple = 20.0 * (hi / lo).log10();
            assert!(ripple < PASSBAND_RIPPLE_DB, "n = {n}: ripple {ripple} dB");
            let stop = &h[at(STOPBAND_EDGE).ceil() as usize..];
            let worst = stop.iter().copied().fold(0.0, f64::max);
            let atten = -20.0 * worst.log10();
            assert!(
                atten >= STOPBAND_ATTENUATION_DB,
                "n = {n}: stopband attenuation {atten} dB"
            );
            // The closed-form response agrees with the FFT at the band edges.
            for f in [PASSBAND_EDGE, STOPBAND_EDGE] {
                let k = at(f).round() as usize;
                let f = k as f64 / size as f64 * d.substeps as f64;
                assert!(
                    (d.amplitude(f).abs() - h[k]).abs() < 1e-9,
                    "n = {n}, f = {f}"
                );
            }
            assert!((d.amplitude(0.0) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn delay_is_whole_steps_without_pre_integration() {
        let d = Design::for_substeps(15).unwrap();
        assert_eq!(d.delay_steps, 26);
        assert_eq!(d.taps.len(), 52 * 15 + 1);
        assert_eq!(d.delay(1.0 / 10240.0), 26.0 / 10240.0);
    }

    #[test]
    fn box_kernel_is_the_threefold_box() {
        let k = box_kernel(3);
        let expected = [1.0, 3.0, 6.0, 7.0, 6.0, 3.0, 1.0].map(|x| x / 27.0);
        for (a, b) in k.iter().zip(expected) {
            assert!((a - b).abs() < 1e-15);
        }
        assert_eq!(k.len(), 7);
    }

    #[test]
    fn steps_beyond_the_limit_are_refused() {
        assert_eq!(
            Design::for_substeps(MAX_SUBSTEPS + 1),
            Err(DesignError::StepTooLong {
                substeps: MAX_SUBSTEPS + 1,
                max: MAX_SUBSTEPS
            })
        );
    }
}
