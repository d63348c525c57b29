//! The anti-alias decimator at run time: each substep's samples of the filtered channels go
//! into ring buffers, through the box stage of long steps and the FIR chain (`antialias`):
//! each stage before the last is evaluated once per `factor` of its input samples (one dot
//! product per channel over its newest taps-length inputs), its output pushed into the next
//! stage's rings; the last stage is evaluated once per communication point (the one output
//! phase a decimator needs). Each ring is stored twice over (sample i at i and i + len), so the
//! newest samples are one contiguous slice, oldest first.
//!
//! The history is plain data (`DecimatorState`, in the model `State`), so an FMU state carries
//! it and a restored run continues bit-identically; the taps are the `Design`, rebuilt from the
//! substep count alone.

use super::antialias::{Design, DesignError};
use serde::{Deserialize, Serialize};

/// Why a filter history (from a saved state) does not fit the model's filter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HistoryError {
    #[error(
        "its anti-alias filter history does not fit the filter for {substeps} internal steps \
         per communication step and {channels} channels"
    )]
    Shape { substeps: usize, channels: usize },
    #[error("its anti-alias filter history holds a non-finite number")]
    NotFinite,
    #[error(
        "its anti-alias filter history is not a valid ring buffer: the two copies of its \
         samples differ"
    )]
    NotTwice,
    #[error(
        "its anti-alias filter history is for {substeps} internal steps per communication \
         step, which no step takes"
    )]
    NoSuchStep { substeps: usize },
    #[error("its anti-alias filter history: {0}")]
    Design(#[from] DesignError),
}

/// The filter's history for every channel.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DecimatorState {
    /// Substeps per communication step of the design this history belongs to (0: not started).
    pub substeps: usize,
    /// Channels the history holds.
    pub channels: usize,
    /// Substeps into the current box block.
    phase: usize,
    /// Box stage rings (kernel-length samples per channel, twice over); empty without a box.
    box_ring: Vec<f64>,
    box_pos: usize,
    /// The FIR stages' rings, stage after stage (each: taps-length input samples per channel,
    /// twice over).
    fir_ring: Vec<f64>,
    /// Per stage, the ring position the next input goes to.
    fir_pos: Vec<usize>,
    /// Per stage, the inputs since its last evaluation (0 at every communication point; the
    /// last stage's stays 0: it is evaluated at the communication points).
    fir_phase: Vec<usize>,
}

/// What `Decimator::save` keeps to undo one communication step's pushes.
#[derive(Debug, Clone, Default)]
pub struct Undo {
    whole: Option<DecimatorState>,
    phase: usize,
    box_pos: usize,
    fir_pos: Vec<usize>,
    fir_phase: Vec<usize>,
    box_ring: Vec<f64>,
    /// The ring entries the step will overwrite, stage by stage, channel by channel.
    fir_old: Vec<f64>,
}

/// Partial sums per dot product (fixed, so the result is the same on every run).
const W: usize = 8;

/// Eight partial sums folded into one, with the products of the remainder.
#[inline(always)]
fn total(a: &[f64; W], tail: f64) -> f64 {
    let half = [a[0] + a[4], a[1] + a[5], a[2] + a[6], a[3] + a[7]];
    (half[0] + half[2]) + (half[1] + half[3]) + tail
}

/// The products of the samples past the last whole chunk, summed.
#[inline(always)]
fn tail(taps: &[f64], x: &[f64]) -> f64 {
    x.iter().zip(taps).map(|(x, t)| x * t).sum()
}

/// Dot product of `taps` with `x` in eight interleaved partial sums over fixed-size chunks (so
/// the compiler keeps them in vector registers without bounds checks); a fixed order, so the
/// result is the same on every run.
fn dot(taps: &[f64], x: &[f64]) -> f64 {
    let (t, x) = (taps.chunks_exact(W), x.chunks_exact(W));
    let tail = tail(t.remainder(), x.remainder());
    let mut acc = [0.0; W];
    for (t, x) in t.zip(x) {
        let t: &[f64; W] = t.try_into().expect("chunks of W");
        let x: &[f64; W] = x.try_into().expect("chunks of W");
        for k in 0..W {
            acc[k] += x[k] * t[k];
        }
    }
    total(&acc, tail)
}

/// Channels filtered together: the FIR rings interleave groups of `LANES` channels (sample i of
/// channel c at i LANES + c within its group), so one pass over a stage's taps filters a whole
/// group, in two-lane vector operations (the plain x86-64 build's SSE2) without shuffles. The
/// paper gearbox's four channels (two carriers, two housing sensors) are one group; channels
/// past the last are held at 0.
pub const LANES: usize = 4;

/// `dot` for symmetric taps (t_k = t_{n-1-k}, as every design's: `kaiser::lowpass`),
/// folded, for `LANES` interleaved channels at once (`x` holds
/// taps.len() samples of each, oldest first): sum over the first half of
/// t_k (x_k + x_{n-1-k}), plus the centre tap's product for odd n. Half the multiplies of `dot`;
/// the same sum to rounding (the folded pairs are rounded before their product). Two partial
/// sums per channel (even and odd taps), in a fixed order, so the result is the same on every
/// run.
#[inline]
fn dot_symmetric_lanes(taps: &[f64], x: &[f64]) -> [f64; LANES] {
    let n = taps.len();
    let half = n / 2;
    let (low, rest) = x[..n * LANES].split_at(half * LANES);
    let (centre, high) = rest.split_at((n - 2 * half) * LANES);
    let t = taps[..half].chunks_exact(2);
    let a = low.chunks_exact(2 * LANES);
    // x_{n-1-k} for k in the first half: the upper half read backwards, two samples a chunk.
    let b = high.rchunks_exact(2 * LANES);
    let (t_rest, a_rest, b_rest) = (t.remainder(), a.remainder(), b.remainder());
    let mut even = [0.0; LANES];
    let mut odd = [0.0; LANES];
    for ((t, a), b) in t.zip(a).zip(b) {
        let a: &[f64; 2 * LANES] = a.try_into().expect("chunks of 2 LANES");
        let b: &[f64; 2 * LANES] = b.try_into().expect("chunks of 2 LANES");
        for c in 0..LANES {
            even[c] += (a[c] + b[LANES + c]) * t[0];
            odd[c] += (a[LANES + c] + b[c]) * t[1];
        }
    }
    let mut out = [0.0; LANES];
    for c in 0..LANES {
        out[c] = even[c] + odd[c];
    }
    if let [t] = t_rest {
        for c in 0..LANES {
            out[c] += (a_rest[c] + b_rest[c]) * t;
        }
    }
    if let Some(&t) = taps.get(half).filter(|_| n % 2 == 1) {
        for c in 0..LANES {
            out[c] += centre[c] * t;
        }
    }
    out
}

/// The design and the channels it filters, with each stage's ring layout.
#[derive(Debug, Clone)]
pub struct Decimator {
    pub design: Design,
    pub channels: usize,
    /// Channel groups of `LANES`.
    groups: usize,
    /// The first stage's ring and factor (0: the first stage is the last), kept apart for the
    /// substeps' path.
    first: Ring,
    first_factor: usize,
    /// Per stage: where its rings start in `fir_ring`, its taps count, and how many ring
    /// entries a step overwrites (its inputs per step, at most the ring).
    rings: Vec<Ring>,
}

#[derive(Debug, Clone, Copy)]
struct Ring {
    start: usize,
    len: usize,
    written: usize,
}

impl Ring {
    /// Values of one group's doubled ring.
    fn group_size(&self) -> usize {
        2 * self.len * LANES
    }
}

impl Decimator {
    pub fn new(design: Design, channels: usize) -> Decimator {
        let groups = channels.div_ceil(LANES);
        let mut start = 0;
        let mut per_step = design.per_step;
        let rings = design
            .stages
            .iter()
            .map(|s| {
                let len = s.taps.len();
                let ring = Ring {
                    start,
                    len,
                    written: per_step.min(len),
                };
                start += ring.group_size() * groups;
                per_step /= s.factor;
                ring
            })
            .collect::<Vec<Ring>>();
        let first = rings[0];
        let first_factor = if design.stages.len() > 1 {
            design.stages[0].factor
        } else {
            0
        };
        Decimator {
            design,
            channels,
            groups,
            first,
            first_factor,
            rings,
        }
    }

    fn box_len(&self) -> usize {
        if self.design.block == 1 {
            0
        } else {
            self.design.box_kernel.len()
        }
    }

    fn fir_size(&self) -> usize {
        self.rings
            .iter()
            .map(|r| r.group_size() * self.groups)
            .sum()
    }

    /// A history of this design in which every channel has held `values` forever (a filter
    /// started in its steady state for a constant signal: every stage's taps sum to 1).
    pub fn start(&self, st: &mut DecimatorState, values: &[f64]) {
        let b = self.box_len();
        st.substeps = self.design.substeps;
        st.channels = self.channels;
        st.phase = 0;
        st.box_pos = 0;
        st.box_ring.clear();
        st.fir_ring.clear();
        for &x in values.iter().take(self.channels) {
            st.box_ring.extend(std::iter::repeat_n(x, 2 * b));
        }
        let held = |c: usize| values.get(c).copied().filter(|_| c < self.channels);
        for ring in &self.rings {
            for g in 0..self.groups {
                for _ in 0..2 * ring.len {
                    st.fir_ring
                        .extend((0..LANES).map(|l| held(g * LANES + l).unwrap_or(0.0)));
                }
            }
        }
        st.fir_pos.clear();
        st.fir_pos.resize(self.rings.len(), 0);
        st.fir_phase.clear();
        st.fir_phase.resize(self.rings.len(), 0);
    }

    /// Whether `st` is a history of this design (its dimensions and finite values).
    pub fn check(&self, st: &DecimatorState) -> Result<(), HistoryError> {
        if st.substeps == 0 {
            return Ok(());
        }
        let b = self.box_len();
        let stages = &self.design.stages;
        let fits = st.channels == self.channels
            && st.box_ring.len() == 2 * b * self.channels
            && st.fir_ring.len() == self.fir_size()
            && st.fir_pos.len() == stages.len()
            && st.fir_phase.len() == stages.len()
            && self
                .rings
                .iter()
                .zip(stages)
                .zip(st.fir_pos.iter().zip(&st.fir_phase))
                .all(|((ring, stage), (&pos, &phase))| pos < ring.len && phase < stage.factor)
            && (st.box_pos < b || b == 0)
            && st.phase < self.design.block;
        if !fits {
            return Err(HistoryError::Shape {
                substeps: st.substeps,
                channels: self.channels,
            });
        }
        if st
            .box_ring
            .iter()
            .chain(&st.fir_ring)
            .any(|x| !x.is_finite())
        {
            return Err(HistoryError::NotFinite);
        }
        // Each ring holds its samples twice over (`save` and the dot products read either copy).
        let twice = |ring: &[f64], size: usize| {
            size == 0
                || ring
                    .chunks_exact(size)
                    .all(|r| r[..size / 2] == r[size / 2..])
        };
        let fir_twice = self.rings.iter().all(|r| {
            let size = r.group_size();
            twice(&st.fir_ring[r.start..r.start + size * self.groups], size)
        });
        if !twice(&st.box_ring, 2 * b) || !fir_twice {
            return Err(HistoryError::NotTwice);
        }
        Ok(())
    }

    /// Keeps what one communication step of pushes will change, for `restore`.
    pub fn save(&self, st: &DecimatorState, undo: &mut Undo) {
        if st.substeps != self.design.substeps || st.channels != self.channels {
            undo.whole = Some(st.clone());
            return;
        }
        undo.whole = None;
        undo.phase = st.phase;
        undo.box_pos = st.box_pos;
        undo.fir_pos.clone_from(&st.fir_pos);
        undo.fir_phase.clone_from(&st.fir_phase);
        undo.box_ring.clone_from(&st.box_ring);
        // A step overwrites ring positions p .. p + written (mod len) of each stage; each ring
        // holds its samples twice over, so they are the contiguous p .. p + written
        // (p < len, written <= len), LANES values each.
        undo.fir_old.clear();
        for (ring, &p) in self.rings.iter().zip(&st.fir_pos) {
            let size = ring.group_size();
            let rings = &st.fir_ring[ring.start..ring.start + size * self.groups];
            for r in rings.chunks_exact(size) {
                undo.fir_old
                    .extend_from_slice(&r[p * LANES..(p + ring.written) * LANES]);
            }
        }
    }

    /// Undoes the pushes since `save`.
    pub fn restore(&self, st: &mut DecimatorState, undo: &Undo) {
        if let Some(whole) = &undo.whole {
            st.clone_from(whole);
            return;
        }
        st.phase = undo.phase;
        st.box_pos = undo.box_pos;
        st.fir_pos.clone_from(&undo.fir_pos);
        st.fir_phase.clone_from(&undo.fir_phase);
        st.box_ring.clone_from(&undo.box_ring);
        let mut old = &undo.fir_old[..];
        for (ring, &p) in self.rings.iter().zip(&undo.fir_pos) {
            // Positions p .. p + w of the doubled ring, and their copies: + len for those
            // below len, - len for those at len and above (in units of LANES values).
            let (len, w, size) = (ring.len * LANES, ring.written * LANES, ring.group_size());
            let p = p * LANES;
            let low = w.min(len - p);
            let rings = &mut st.fir_ring[ring.start..ring.start + size * self.groups];
            for r in rings.chunks_exact_mut(size) {
                let (saved, rest) = old.split_at(w);
                r[p..p + w].copy_from_slice(saved);
                r[p + len..p + len + low].copy_from_slice(&saved[..low]);
                r[..w - low].copy_from_slice(&saved[low..]);
                old = rest;
            }
        }
    }

    /// Writes channel c's input `x(c)` at the first stage's ring position `pos`, both copies,
    /// and moves the position on.
    #[inline(always)]
    fn write_first(&self, fir_ring: &mut [f64], pos: &mut usize, x: impl Fn(usize) -> f64) {
        let ring = self.first;
        let p = *pos;
        let half = ring.len * LANES;
        for c in 0..self.channels {
            let i = ring.start + (c / LANES) * ring.group_size() + p * LANES + c % LANES;
            let y = x(c);
            fir_ring[i] = y;
            fir_ring[i + half] = y;
        }
        *pos = if p + 1 == ring.len { 0 } else { p + 1 };
    }

    /// One substep's samples, `samples[c]` for channel c (as many as the channels, or padded
    /// with zeros to whole groups of `LANES`, which writes them faster).
    #[inline]
    pub fn push(&self, st: &mut DecimatorState, samples: &[f64]) {
        let padded = samples;
        let samples = &samples[..self.channels];
        let b = self.box_len();
        if b == 0 {
            if padded.len() >= self.groups * LANES {
                // Whole groups (the padding lanes 0): one fixed-size write per copy and group.
                let ring = self.first;
                let p = st.fir_pos[0];
                let half = ring.len * LANES;
                for (g, x) in padded.chunks_exact(LANES).take(self.groups).enumerate() {
                    let x: &[f64; LANES] = x.try_into().expect("chunks of LANES");
                    let i = ring.start + g * ring.group_size() + p * LANES;
                    let r = &mut st.fir_ring[i..i + half + LANES];
                    r[..LANES].copy_from_slice(x);
                    r[half..].copy_from_slice(x);
                }
                st.fir_pos[0] = if p + 1 == ring.len { 0 } else { p + 1 };
            } else {
                self.write_first(&mut st.fir_ring, &mut st.fir_pos[0], |c| samples[c]);
            }
            self.cascade(st);
            return;
        }
        let p = st.box_pos;
        for (c, &x) in samples.iter().enumerate() {
            let i = 2 * b * c + p;
            st.box_ring[i] = x;
            st.box_ring[i + b] = x;
        }
        st.box_pos = if p + 1 == b { 0 } else { p + 1 };
        st.phase += 1;
        if st.phase == self.design.block {
            st.phase = 0;
            let q = st.box_pos;
            let kernel = &self.design.box_kernel;
            let boxed = &st.box_ring;
            self.write_first(&mut st.fir_ring, &mut st.fir_pos[0], |c| {
                dot(kernel, &boxed[2 * b * c + q..2 * b * c + q + b])
            });
            self.cascade(st);
        }
    }

    /// After the first stage took an input: counts it, and where the first stage has taken its
    /// `factor` of inputs, runs the stages due (`evaluate`). The count alone is inline (it is
    /// all that most substeps do); the evaluation, a few times a step, is not, so its setup
    /// stays out of the substeps' path.
    #[inline(always)]
    fn cascade(&self, st: &mut DecimatorState) {
        if self.first_factor == 0 {
            return;
        }
        let phase = &mut st.fir_phase[0];
        *phase += 1;
        if *phase == self.first_factor {
            *phase = 0;
            self.evaluate(st);
        }
    }

    /// Stage 0 has taken its `factor` of inputs: it is evaluated, a group of channels at a
    /// time, into stage 1's rings; and so on down the chain while a stage completes its count.
    #[inline(never)]
    fn evaluate(&self, st: &mut DecimatorState) {
        let stages = &self.design.stages;
        for (j, stage) in stages[..stages.len() - 1].iter().enumerate() {
            if j > 0 {
                st.fir_phase[j] += 1;
                if st.fir_phase[j] < stage.factor {
                    return;
                }
                st.fir_phase[j] = 0;
            }
            let (from, to) = (self.rings[j], self.rings[j + 1]);
            let (p, q) = (st.fir_pos[j], st.fir_pos[j + 1]);
            let taps = &stage.taps;
            // Stage j + 1's rings follow stage j's.
            let (src, dst) = st.fir_ring.split_at_mut(to.start);
            for g in 0..self.groups {
                let i = from.start + g * from.group_size() + p * LANES;
                let y = dot_symmetric_lanes(taps, &src[i..i + from.len * LANES]);
                let o = g * to.group_size() + q * LANES;
                dst[o..o + LANES].copy_from_slice(&y);
                dst[o + to.len * LANES..o + (to.len + 1) * LANES].copy_from_slice(&y);
            }
            st.fir_pos[j + 1] = if q + 1 == to.len { 0 } else { q + 1 };
        }
    }

    /// The filtered values of the channels of group `g` (channels g LANES .. g LANES + LANES)
    /// at the last communication point.
    pub fn output_group(&self, st: &DecimatorState, g: usize) -> [f64; LANES] {
        let last = self.rings.len() - 1;
        let (ring, p) = (self.rings[last], st.fir_pos[last]);
        let i = ring.start + g * ring.group_size() + p * LANES;
        dot_symmetric_lanes(
            &self.design.stages[last].taps,
            &st.fir_ring[i..i + ring.len * LANES],
        )
    }

    /// The filtered value of channel `c` at the last communication point.
    pub fn output(&self, st: &DecimatorState, c: usize) -> f64 {
        self.output_group(st, c / LANES)[c % LANES]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Run a sine through the decimator sample by sample and compare with the design's
    /// amplitude and delay: in the passband the output is the input delayed by the group delay,
    /// scaled by the amplitude response; above 0.5 / h it is 80 dB down.
    fn sine_through(n: usize, f: f64) -> (f64, f64) {
        let design = Design::for_substeps(n).unwrap();
        let n = design.substeps;
        let dec = Decimator::new(design.clone(), 1);
        let mut st = DecimatorState::default();
        dec.start(&mut st, &[0.0]);
        let x = |k: usize| (2.0 * PI * f * k as f64 / n as f64).sin();
        let steps = 4 * design.delay_steps + 40;
        let mut worst: f64 = 0.0;
        let delay = design.delay_substeps();
        for j in 1..=steps {
            for s in 1..=n {
                dec.push(&mut st, &[x((j - 1) * n + s)]);
            }
            if j > 2 * design.delay_steps + 4 {
                let t = (j * n) as f64 - delay;
                let expected = design.amplitude(f) * (2.0 * PI * f * t / n as f64).sin();
                worst = worst.max((dec.output(&st, 0) - expected).abs());
            }
        }
        (worst, design.amplitude(f))
    }

    #[test]
    fn passband_sines_come_out_delayed_and_stopband_sines_vanish() {
        for n in [1, 15, 17, 30, 1100] {
            let (err, _) = sine_through(n, 0.1465);
            assert!(err < 1e-10, "n = {n}: passband error {err}");
            if n > 1 {
                let (err, gain) = sine_through(n, 0.73);
                assert!(
                    gain.abs() < 1e-4 && err < 1e-10,
                    "n = {n}: stopband {gain} {err}"
                );
            }
        }
    }

    /// The folded product of every stage's taps gives the plain one's value to rounding on each
    /// lane, and the taps are symmetric to the last bit (which the fold assumes).
    #[test]
    fn the_folded_dot_product_equals_the_plain_one() {
        for n in [1, 15, 17, 30, 1100] {
            for stage in Design::for_substeps(n).unwrap().stages {
                let taps = stage.taps;
                assert!(
                    taps.iter().eq(taps.iter().rev()),
                    "n = {n}: taps not symmetric"
                );
                let x = |i: usize, c: usize| {
                    1.0 + (0.37 * i as f64 + c as f64).sin() + 1e-3 * (i * (c + 1)) as f64
                };
                let lanes: Vec<f64> = (0..taps.len())
                    .flat_map(|i| (0..LANES).map(move |c| x(i, c)))
                    .collect();
                let folded = dot_symmetric_lanes(&taps, &lanes);
                for (c, folded) in folded.iter().enumerate() {
                    let one: Vec<f64> = (0..taps.len()).map(|i| x(i, c)).collect();
                    let plain = dot(&taps, &one);
                    assert!(
                        (plain - folded).abs() <= 1e-14 * plain.abs(),
                        "n = {n}, lane {c}: {plain} against {folded}"
                    );
                }
            }
        }
    }

    /// A push of whole groups (padded with zeros) and one of the channels alone write the same
    /// history; each channel of a group is filtered as it would be alone.
    #[test]
    fn grouped_channels_filter_as_single_ones() {
        let design = Design::for_substeps(15).unwrap();
        let (five, one) = (
            Decimator::new(design.clone(), 5),
            Decimator::new(design.clone(), 1),
        );
        let (mut a, mut b) = (DecimatorState::default(), DecimatorState::default());
        let mut alone: Vec<DecimatorState> = vec![DecimatorState::default(); 5];
        five.start(&mut a, &[0.0; 5]);
        five.start(&mut b, &[0.0; 5]);
        for st in &mut alone {
            one.start(st, &[0.0]);
        }
        for k in 0..40 * design.substeps {
            let x: Vec<f64> = (0..5)
                .map(|c| (0.01 * (k * (c + 1)) as f64).sin())
                .collect();
            let mut padded = x.clone();
            padded.resize(2 * LANES, 0.0);
            five.push(&mut a, &padded);
            five.push(&mut b, &x);
            for (st, x) in alone.iter_mut().zip(&x) {
                one.push(st, &[*x]);
            }
        }
        assert_eq!(a, b);
        for (c, st) in alone.iter().enumerate() {
            assert_eq!(five.output(&a, c).to_bits(), one.output(st, 0).to_bits());
        }
    }

    /// After three steps' substeps, a step's pushes are undone exactly, for single-stage,
    /// multistage and pre-integrated designs.
    #[test]
    fn undo_restores_the_history_exactly() {
        for (n, channels) in [(15, 2), (15, 5), (17, 2), (30, 4), (1024, 2), (1100, 5)] {
            let dec = Decimator::new(Design::for_substeps(n).unwrap(), channels);
            let mut st = DecimatorState::default();
            let held: Vec<f64> = (0..channels).map(|c| 1.0 - c as f64).collect();
            dec.start(&mut st, &held);
            for k in 0..3 * dec.design.substeps {
                let x: Vec<f64> = (0..channels).map(|c| ((c + 1) * k) as f64).collect();
                dec.push(&mut st, &x);
            }
            let before = st.clone();
            let mut undo = Undo::default();
            dec.save(&st, &mut undo);
            for k in 0..dec.design.substeps {
                let x: Vec<f64> = (0..channels).map(|c| (k + c) as f64 * 0.5).collect();
                dec.push(&mut st, &x);
            }
            assert_ne!(st, before);
            assert!(dec.check(&st).is_ok());
            dec.restore(&mut st, &undo);
            assert_eq!(st, before, "n = {n}");
            assert!(dec.check(&st).is_ok());
        }
    }
}
