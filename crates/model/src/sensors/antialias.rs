//! The anti-alias low-pass of the sensor outputs, designed for one communication step h cut
//! into n substeps: passband to 0.4 / h (ripple under 0.1 dB peak to peak), at least 80 dB of
//! attenuation from 0.5 / h up (of the whole chain, what folds onto the outputs included),
//! linear phase.
//!
//! A multistage decimator (Crochiere and Rabiner, "Optimum FIR digital filter implementations
//! for decimation, interpolation, and narrow-band filtering", IEEE Trans. ASSP 23(5), 1975;
//! Crochiere and Rabiner, Multirate Digital Signal Processing, 1983, ch. 5): where n factors as
//! r_1 r_2 ..., a chain of linear-phase FIR stages, stage j run at its input rate and evaluated
//! only once per r_j input samples (its output rate). A stage before the last needs to stop
//! only what would fold onto [0, 0.5 / h] at its output rate R: its stopband starts at
//! R - 0.5 (per h), so its transition band is wide and it is short; the last stage, at a few
//! samples per step, has the sharp transition [0.4, 0.5] / h. By the noble identity the chain
//! is one FIR at the substep rate (stage j's taps spread by the product of the earlier factors,
//! convolved) followed by the decimation to h, so its response is one amplitude function of
//! the substep frequency (`amplitude`), aliases included. The factors are the ordered
//! factorisation of n (at most `MAX_STAGES`) that costs the fewest multiplies per step by the
//! stages' estimated lengths; where n does not factor (a prime, as the rigid model's 17) the
//! chain is one stage at the substep rate.
//!
//! Each stage is a Kaiser-window design (`kaiser`): its length from Kaiser's rule for 80 dB plus
//! `MARGIN_DB`, checked on a dense grid (`stage_taps`: its stopband, and no gain anywhere above
//! its passband's peak) and lengthened while it misses. The window's passband error equals its
//! stopband error (1e-4: about 0.002 dB of ripple per stage), so the stages' ripples sum far
//! under 0.1 dB; and the chain's attenuation at any frequency from 0.5 / h is at least the one
//! stage's whose stopband holds it, less the others' gain there (at most their passband peak,
//! 1 + 1e-4). An optimal (Parks-McClellan) design would need a third fewer taps where the
//! passband tolerance is this loose; the `pm-remez` crate was tried and not kept (its eigenvalue
//! step did not return for n = 470: docs/sensors.md).
//!
//! The group delay is a whole number of communication steps (so a user shifts the filtered
//! output by whole samples): stage j delays by (L_j - 1) / 2 of its input samples, the earlier
//! stages' lengths are rounded up so that their delays are whole samples of the last stage's
//! input, and the last stage's length makes the sum a multiple of the step.
//!
//! Longer steps first pre-integrate: blocks of m substeps go through a box filter of order
//! `BOX_ORDER` (a CIC decimator: the box of m substeps convolved with itself, the exact
//! discrete B-spline kernel of 3 m - 2 taps) to about `PER_STEP` intermediate samples per
//! step, and the FIR chain runs on those. The box's nulls sit on every multiple of the
//! intermediate rate, so what folds onto the band below 0.5 / h is attenuated by
//! (0.5 / PER_STEP)^3 or more (about -95 dB at 31 samples per step); its droop at 0.4 / h is
//! under 0.01 dB. For the blocks to end on the communication points, n is rounded up to a
//! multiple of m (at most 1/31 more substeps, each shorter than h_max); steps needing more than
//! `MAX_SUBSTEPS` are refused.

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
/// Margin of a stage's check at its stopband edge over the asked attenuation, dB.
const EDGE_MARGIN_DB: f64 = 0.5;
/// Lengthenings of one stage before it is given up (the rule is within about 1 dB; the 53-tap
/// design of one substep per step needs one step more).
const MAX_TRIES: usize = 16;
/// Longest stage checked on a dense grid (`stage_taps`: at least 8 L points by an FFT, about 2 ms
/// at this length; 30 ms by the cosine sums before, which set the bound).
const GRID_CHECK_TAPS: usize = 2048;
/// Most FIR stages (a bound on the search of factorisations; more were not tried).
pub const MAX_STAGES: usize = 3;
/// Cost model of the factorisation, in folded taps of a stage evaluation (callgrind of the
/// default gearbox, 0.1 s: `dot_symmetric_lanes` takes 27 instructions per pair of folded taps
/// for a group of four channels and about 70 a call besides, about 5 folded taps' worth; a ring
/// write and its count in the substeps' path about 10, under one).
const EVALUATION_COST: f64 = 5.0;
const WRITE_COST: f64 = 1.0;
/// Substeps per communication step up to which the chain runs at the substep rate.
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
    #[error(
        "no anti-alias filter stage met its specification for {substeps} internal steps per \
         communication step"
    )]
    NoStage { substeps: usize },
}

/// One FIR stage of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Input samples per output sample (the last stage: its input samples per step).
    pub factor: usize,
    /// The taps at the stage's input rate, symmetric to the bit, summing to 1.
    pub taps: Vec<f64>,
}

/// One design: the substep structure, the box stage and the FIR chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Substeps per communication step the design is for (n, rounded to a multiple of `block`).
    pub substeps: usize,
    /// Substeps per intermediate sample (m; 1: no pre-integration).
    pub block: usize,
    /// Intermediate samples per communication step (n / m): the chain's input per step.
    pub per_step: usize,
    /// The box stage's kernel, symmetric, summing to 1 (`[1.0]` when `block` is 1).
    pub box_kernel: Vec<f64>,
    /// The FIR stages, first to last (the product of their factors is `per_step`).
    pub stages: Vec<Stage>,
    /// The FIR chain's group delay in communication steps.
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

/// A stage's band edges in cycles per input sample (its stopband runs to 0.5).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bands {
    pass: f64,
    stop: f64,
}

/// Stage `j` of the chain `factors` for `per_step` input samples per step: its bands in cycles
/// per input sample.
fn stage_bands(per_step: usize, factors: &[usize], j: usize) -> Bands {
    let rate = per_step / factors[..j].iter().product::<usize>();
    let out = rate / factors[j];
    let stop = if j + 1 == factors.len() {
        STOPBAND_EDGE
    } else {
        out as f64 - STOPBAND_EDGE
    };
    Bands {
        pass: PASSBAND_EDGE / rate as f64,
        stop: stop / rate as f64,
    }
}

/// Kaiser's length rule for the bands (with `MARGIN_DB`), as a half length.
fn kaiser_half(bands: &Bands) -> usize {
    let dw = 2.0 * PI * (bands.stop - bands.pass);
    let len = (STOPBAND_ATTENUATION_DB + MARGIN_DB - 8.0) / (2.285 * dw) + 1.0;
    ((len - 1.0) / 2.0).ceil() as usize
}

/// The Kaiser-window taps of `len` for the bands, if they meet them. Checked on a grid of 8 L
/// points over [0, 0.5] (16 per sidelobe) up to `GRID_CHECK_TAPS`: the stopband at most the
/// floor, and no gain anywhere above the passband's peak (so a stage's transition band never
/// lifts what a later stage stops); longer ones (single stages of primes n from 41 up) at their
/// stopband edge alone, where the window method's error peaks for long windows. Short windows
/// fall short of Kaiser's rule (one substep per step: 53 taps, 78.4 dB at the edge) and get
/// longer.
fn stage_taps(len: usize, bands: &Bands) -> Option<Vec<f64>> {
    let dw = 2.0 * PI * (bands.stop - bands.pass);
    let beta = kaiser::beta_for(kaiser::attenuation_for(len, dw));
    let taps = kaiser::lowpass(len, 0.5 * (bands.pass + bands.stop), beta);
    let floor = 10f64.powf(-(STOPBAND_ATTENUATION_DB + EDGE_MARGIN_DB) / 20.0);
    if kaiser::amplitude(&taps, bands.stop).abs() > floor {
        return None;
    }
    if len <= GRID_CHECK_TAPS {
        // At least 8 L points, a power of two so that the FFT of the grid is radix-2.
        let points = (8 * len).next_power_of_two();
        let a = kaiser::amplitude_grid(&taps, points);
        let f = |k: usize| 0.5 * k as f64 / points as f64;
        let (mut pass, mut stop, mut all) = (0.0f64, 0.0f64, 0.0f64);
        for (k, a) in a.iter().enumerate() {
            if f(k) <= bands.pass {
                pass = pass.max(*a);
            } else if f(k) >= bands.stop {
                stop = stop.max(a.abs());
            }
            all = all.max(a.abs());
        }
        if stop > floor || all > pass {
            return None;
        }
    }
    Some(taps)
}

/// Half lengths that give the chain a whole number of steps of delay, from the least each stage
/// needs (`least`): each stage before the last rounded up to a multiple of the last stage's
/// input samples; the last one completing k steps. Returns them and k.
fn aligned(per_step: usize, factors: &[usize], least: &[usize]) -> (Vec<usize>, usize) {
    let k_last = factors.len() - 1;
    // Input samples of the first stage per input sample of the last.
    let q = per_step / factors[k_last];
    let mut halves = Vec::with_capacity(factors.len());
    // The earlier stages' delay in the last stage's input samples.
    let mut earlier = 0;
    let mut p = 1;
    for (&r, &least) in factors[..k_last].iter().zip(least) {
        let unit = q / p;
        let half = least.div_ceil(unit) * unit;
        earlier += half * p / q;
        halves.push(half);
        p *= r;
    }
    let r = factors[k_last];
    let k = (earlier + least[k_last]).div_ceil(r);
    halves.push(k * r - earlier);
    (halves, k)
}

/// Multiplies per step of a chain (per channel), by the cost model.
fn cost(per_step: usize, factors: &[usize]) -> f64 {
    let least: Vec<usize> = (0..factors.len())
        .map(|j| kaiser_half(&stage_bands(per_step, factors, j)))
        .collect();
    let (halves, _) = aligned(per_step, factors, &least);
    let mut inputs = per_step;
    let mut total = 0.0;
    for (&r, half) in factors.iter().zip(halves) {
        let evaluations = inputs / r;
        total += evaluations as f64 * ((half + 1) as f64 + EVALUATION_COST);
        total += inputs as f64 * WRITE_COST;
        inputs = evaluations;
    }
    total
}

/// Every ordered factorisation of `n` into at most `stages` factors of 2 or more.
fn factorisations(n: usize, stages: usize, head: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    if n == 1 {
        if !head.is_empty() {
            out.push(head.clone());
        }
        return;
    }
    if stages == 0 {
        return;
    }
    for r in 2..=n {
        if n % r == 0 {
            head.push(r);
            factorisations(n / r, stages - 1, head, out);
            head.pop();
        }
    }
}

/// The chain's factors for `per_step` input samples per step: the cheapest factorisation
/// (fewer stages on a tie; the direct filter where nothing factors).
pub fn plan(per_step: usize) -> Vec<usize> {
    if per_step == 1 {
        return vec![1];
    }
    let mut all = Vec::new();
    factorisations(per_step, MAX_STAGES, &mut Vec::new(), &mut all);
    let mut best = vec![per_step];
    let mut best_cost = cost(per_step, &best);
    for f in all {
        let c = cost(per_step, &f);
        if c < best_cost || (c == best_cost && f.len() < best.len()) {
            best_cost = c;
            best = f;
        }
    }
    best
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
        let factors = plan(per_step);
        let (stages, delay_steps) = chain(per_step, &factors).ok_or(DesignError::NoStage {
            substeps: block * per_step,
        })?;
        Ok(Design {
            substeps: block * per_step,
            block,
            per_step,
            box_kernel: if block == 1 {
                vec![1.0]
            } else {
                box_kernel(block)
            },
            stages,
            delay_steps,
        })
    }

    /// Group delay of the whole filter in substeps: the chain's k n plus the box stage's
    /// (3 m - 3) / 2.
    pub fn delay_substeps(&self) -> f64 {
        (self.delay_steps * self.substeps) as f64 + 0.5 * (self.box_kernel.len() - 1) as f64
    }

    /// Group delay in seconds for the communication step `h`.
    pub fn delay(&self, h: f64) -> f64 {
        self.delay_substeps() * h / self.substeps as f64
    }

    /// Amplitude response from the substep samples to the outputs at frequency `f` in units of
    /// the communication rate (0 <= f <= n / 2): the box stage times each FIR stage at its
    /// own rate, all zero-phase.
    pub fn amplitude(&self, f: f64) -> f64 {
        let per_substep = f / self.substeps as f64;
        let boxed = if self.block == 1 {
            1.0
        } else {
            kaiser::amplitude(&self.box_kernel, per_substep)
        };
        let mut period = self.block;
        let mut a = boxed;
        for stage in &self.stages {
            a *= kaiser::amplitude(&stage.taps, per_substep * period as f64);
            period *= stage.factor;
        }
        a
    }

    /// Multiplies per step and channel of the folded dot products (the stages' half lengths
    /// plus their centres, times their evaluations per step).
    pub fn multiplies_per_step(&self) -> usize {
        let mut outputs = self.per_step;
        self.stages
            .iter()
            .map(|s| {
                outputs /= s.factor;
                outputs * s.taps.len().div_ceil(2)
            })
            .sum()
    }

    /// The chain in words, for the log: "41 taps / 5, 155 taps / 3" (each stage's taps and
    /// decimation factor).
    pub fn describe(&self) -> String {
        let stages: Vec<String> = self
            .stages
            .iter()
            .map(|s| format!("{} taps / {}", s.taps.len(), s.factor))
            .collect();
        stages.join(", ")
    }
}

/// The stages of the chain `factors` and its delay in steps; `None` where a stage meets its
/// bands at no length tried.
fn chain(per_step: usize, factors: &[usize]) -> Option<(Vec<Stage>, usize)> {
    let bands: Vec<Bands> = (0..factors.len())
        .map(|j| stage_bands(per_step, factors, j))
        .collect();
    let mut least: Vec<usize> = bands.iter().map(kaiser_half).collect();
    let mut taps: Vec<Vec<f64>> = Vec::with_capacity(factors.len());
    // Stage by stage, the earlier ones first (the last one's length completes the delay):
    // lengthened while it misses, to its next aligned length.
    for (j, bands) in bands.iter().enumerate() {
        let mut designed = None;
        for _ in 0..MAX_TRIES {
            let (halves, _) = aligned(per_step, factors, &least);
            designed = stage_taps(2 * halves[j] + 1, bands);
            if designed.is_some() {
                break;
            }
            least[j] = halves[j] + 1;
        }
        taps.push(designed?);
    }
    let (_, k) = aligned(per_step, factors, &least);
    let stages = factors
        .iter()
        .zip(taps)
        .map(|(&factor, taps)| Stage { factor, taps })
        .collect();
    Some((stages, k))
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

    fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            if *x != 0.0 {
                for (j, y) in b.iter().enumerate() {
                    out[i + j] += x * y;
                }
            }
        }
        out
    }

    /// The whole decimator as one FIR at the substep rate (the noble identity): the box kernel
    /// convolved with each stage's taps spread by its input period in substeps.
    fn impulse_response(d: &Design) -> Vec<f64> {
        let mut h = d.box_kernel.clone();
        let mut period = d.block;
        for stage in &d.stages {
            let mut spread = vec![0.0; (stage.taps.len() - 1) * period + 1];
            for (i, t) in stage.taps.iter().enumerate() {
                spread[i * period] = *t;
            }
            h = convolve(&h, &spread);
            period *= stage.factor;
        }
        h
    }

    /// The response of the whole decimator (box stage and FIR chain, computed from the taps as
    /// one FIR at the substep rate) meets the specification: peak-to-peak ripple over
    /// [0, 0.4 / h] under 0.1 dB, attenuation of 80 dB or more over [0.5 / h, substep Nyquist],
    /// which holds every band that folds onto the outputs. Substep counts: 1, 2 (the shortest
    /// steps), 8 and 15 (h = 1/20480 and 1/10240 s in the paper gearbox), 16, 17 (a prime: the
    /// rigid model at 1/10240 s), 30, 150, the largest direct count 1024 and pre-integrated
    /// ones. Grid: eight or more points per sidelobe of the whole response.
    #[test]
    fn response_meets_the_specification_for_several_substep_counts() {
        for n in [1, 2, 8, 15, 16, 17, 30, 150, 1024, 1025, 2000, 5000] {
            let d = Design::for_substeps(n).unwrap();
            assert!(d.substeps >= n && d.substeps % d.block == 0);
            assert_eq!(
                d.stages.iter().map(|s| s.factor).product::<usize>(),
                d.per_step
            );
            let kernel = impulse_response(&d);
            let size = (8 * kernel.len()).next_power_of_two();
            let h = magnitude(&kernel, size);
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
            // The closed-form response (the stages' product) agrees with the FFT at the band
            // edges.
            for f in [PASSBAND_EDGE, STOPBAND_EDGE] {
                let k = at(f).round() as usize;
                let f = k as f64 / size as f64 * d.substeps as f64;
                assert!(
                    (d.amplitude(f).abs() - h[k]).abs() < 1e-9,
                    "n = {n}, f = {f}"
                );
            }
            assert!((d.amplitude(0.0) - 1.0).abs() < 1e-12);
            // Linear phase with the stated delay: the whole response is symmetric about it.
            let centre = 0.5 * (kernel.len() - 1) as f64;
            assert_eq!(centre, d.delay_substeps(), "n = {n}");
            let asym = kernel
                .iter()
                .zip(kernel.iter().rev())
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(asym < 1e-15, "n = {n}: asymmetry {asym}");
            println!(
                "n = {n}: {} ({} multiplies a step), delay {} steps, ripple {ripple:.4} dB, \
                 attenuation {atten:.1} dB",
                d.describe(),
                d.multiplies_per_step(),
                d.delay_substeps() / d.substeps as f64
            );
        }
    }

    /// The outputs' aliases directly: for each output frequency g on a dense grid of
    /// [0, 0.5 / h] and each substep frequency that folds onto it (k / h +- g, k >= 1, up to the
    /// substep Nyquist), the chain's closed-form amplitude is 80 dB or more down; the
    /// passband's peak-to-peak ripple on the same grid is under 0.1 dB. For n = 1, 2, 15, 17,
    /// 30, 1024 and 2000.
    #[test]
    fn no_alias_folds_onto_the_outputs() {
        for n in [1, 2, 15, 17, 30, 1024, 2000] {
            let d = Design::for_substeps(n).unwrap();
            let nyquist = 0.5 * d.substeps as f64;
            // Points on [0, 0.5 / h]: eight per sidelobe of the last stage (its lobes, at the
            // output rate, are the widest-spaced the chain's response folds there).
            let last = d.stages.last().unwrap();
            let points = 8 * last.taps.len().max(64);
            let (mut hi, mut lo, mut worst) = (0.0f64, f64::INFINITY, 0.0f64);
            for i in 0..=points {
                let g = 0.5 * i as f64 / points as f64;
                if g <= PASSBAND_EDGE {
                    let a = d.amplitude(g);
                    hi = hi.max(a);
                    lo = lo.min(a);
                } else if g >= STOPBAND_EDGE {
                    worst = worst.max(d.amplitude(g).abs());
                }
                // The aliases of g (a sample of them for long steps: every k up to 64, then
                // every k near the intermediate rates' multiples where the stages' stopbands
                // start, and a stride).
                let kmax = nyquist.floor() as usize;
                for k in (1..=kmax).filter(|&k| k <= 64 || k % 31 == 0 || k % 32 <= 1) {
                    for f in [k as f64 - g, k as f64 + g] {
                        if f >= STOPBAND_EDGE && f <= nyquist {
                            worst = worst.max(d.amplitude(f).abs());
                        }
                    }
                }
            }
            let ripple = 20.0 * (hi / lo).log10();
            let atten = -20.0 * worst.log10();
            assert!(ripple < PASSBAND_RIPPLE_DB, "n = {n}: ripple {ripple} dB");
            assert!(
                atten >= STOPBAND_ATTENUATION_DB,
                "n = {n}: alias attenuation {atten} dB"
            );
        }
    }

    /// The default gearbox's step (15 substeps) factors into two stages; primes run one stage
    /// at the substep rate; the delay is whole steps without pre-integration.
    #[test]
    fn the_chain_factors_where_it_pays() {
        let d = Design::for_substeps(15).unwrap();
        assert_eq!(d.stages.len(), 2, "{}", d.describe());
        // Against the single Kaiser FIR of 781 taps, 391 multiplies a step.
        assert!(d.multiplies_per_step() < 391 / 2, "{}", d.describe());
        assert_eq!(d.delay(1.0 / 10240.0), d.delay_steps as f64 / 10240.0);
        for p in [17, 1021] {
            assert_eq!(plan(p), vec![p]);
        }
        assert_eq!(plan(1), vec![1]);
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
