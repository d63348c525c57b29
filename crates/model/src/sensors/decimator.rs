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

/// `dot` for symmetric taps (t_k = t_{n-1-k}, as every design's: `kaiser::lowpass`), folded:
/// sum over the first half of t_k (x_k + x_{n-1-k}), plus the centre tap's product for odd n.
/// Half the multiplies and three quarters of the loads of `dot`; the same sum to rounding (the
/// folded pairs are rounded before their product).
fn dot_symmetric(taps: &[f64], x: &[f64]) -> f64 {
    let n = taps.len();
    let half = n / 2;
    let (t, low) = (taps[..half].chunks_exact(W), x[..half].chunks_exact(W));
    let (t_rest, low_rest) = (t.remainder(), low.remainder());
    // x_{n-1-k} for k in the first half: the upper half read backwards, chunk by chunk.
    let high = x[n - half..n].rchunks_exact(W);
    let high_rest = high.remainder();
    let mut acc = [0.0; W];
    for ((t, a), b) in t.zip(low).zip(high) {
        let t: &[f64; W] = t.try_into().expect("chunks of W");
        let a: &[f64; W] = a.try_into().expect("chunks of W");
        let b: &[f64; W] = b.try_into().expect("chunks of W");
        for k in 0..W {
            acc[k] += (a[k] + b[W - 1 - k]) * t[k];
        }
    }
    let mut tail: f64 = low_rest
        .iter()
        .zip(high_rest.iter().rev())
        .zip(t_rest)
        .map(|((a, b), t)| (a + b) * t)
        .sum();
    if n % 2 == 1 {
        tail += taps[half] * x[half];
    }
    total(&acc, tail)
}

/// The design and the channels it filters, with each stage's ring layout.
#[derive(Debug, Clone)]
pub struct Decimator {
    pub design: Design,
    pub channels: usize,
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

impl Decimator {
    pub fn new(design: Design, channels: usize) -> Decimator {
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
                start += 2 * len * channels;
                per_step /= s.factor;
                ring
            })
            .collect();
        Decimator {
            design,
            channels,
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
        self.rings.iter().map(|r| 2 * r.len * self.channels).sum()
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
        for ring in &self.rings {
            for &x in values.iter().take(self.channels) {
                st.fir_ring.extend(std::iter::repeat_n(x, 2 * ring.len));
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
        let twice = |ring: &[f64], len: usize| {
            len == 0 || ring.chunks_exact(2 * len).all(|r| r[..len] == r[len..])
        };
        let fir_twice = self.rings.iter().all(|r| {
            twice(
                &st.fir_ring[r.start..r.start + 2 * r.len * self.channels],
                r.len,
            )
        });
        if !twice(&st.box_ring, b) || !fir_twice {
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
        // (p < len, written <= len).
        undo.fir_old.clear();
        for (ring, &p) in self.rings.iter().zip(&st.fir_pos) {
            let rings = &st.fir_ring[ring.start..ring.start + 2 * ring.len * self.channels];
            for r in rings.chunks_exact(2 * ring.len) {
                undo.fir_old.extend_from_slice(&r[p..p + ring.written]);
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
            let (len, w) = (ring.len, ring.written);
            // Positions p .. p + w of the doubled ring, and their copies: + len for those
            // below len, - len for those at len and above.
            let low = w.min(len - p);
            let rings = &mut st.fir_ring[ring.start..ring.start + 2 * len * self.channels];
            for r in rings.chunks_exact_mut(2 * len) {
                let (saved, rest) = old.split_at(w);
                r[p..p + w].copy_from_slice(saved);
                r[p + len..p + len + low].copy_from_slice(&saved[..low]);
                r[..w - low].copy_from_slice(&saved[low..]);
                old = rest;
            }
        }
    }

    /// One substep's samples, `samples[c]` for channel c (as many as the channels).
    #[inline]
    pub fn push(&self, st: &mut DecimatorState, samples: &[f64]) {
        let b = self.box_len();
        if b == 0 {
            self.feed(st, samples);
            return;
        }
        let p = st.box_pos;
        for (c, &x) in samples[..self.channels].iter().enumerate() {
            let i = 2 * b * c + p;
            st.box_ring[i] = x;
            st.box_ring[i + b] = x;
        }
        st.box_pos = if p + 1 == b { 0 } else { p + 1 };
        st.phase += 1;
        if st.phase == self.design.block {
            st.phase = 0;
            let (ring, q, r) = (self.rings[0], st.box_pos, st.fir_pos[0]);
            let kernel = &self.design.box_kernel;
            let (f, start) = (ring.len, ring.start);
            let fir = &mut st.fir_ring[start..start + 2 * f * self.channels];
            for (boxed, fir) in st
                .box_ring
                .chunks_exact(2 * b)
                .zip(fir.chunks_exact_mut(2 * f))
            {
                let y = dot(kernel, &boxed[q..q + b]);
                fir[r] = y;
                fir[r + f] = y;
            }
            st.fir_pos[0] = if r + 1 == f { 0 } else { r + 1 };
            self.cascade(st);
        }
    }

    /// The first stage's inputs (one per channel).
    #[inline]
    fn feed(&self, st: &mut DecimatorState, samples: &[f64]) {
        let ring = self.rings[0];
        let (f, p) = (ring.len, st.fir_pos[0]);
        // Indexed rather than through `chunks_exact_mut`, whose count is an integer division
        // on every substep.
        for (c, &x) in samples[..self.channels].iter().enumerate() {
            let i = ring.start + 2 * f * c + p;
            st.fir_ring[i] = x;
            st.fir_ring[i + f] = x;
        }
        st.fir_pos[0] = if p + 1 == f { 0 } else { p + 1 };
        if self.rings.len() > 1 {
            self.cascade(st);
        }
    }

    /// After the first stage took an input: each stage before the last that has taken its
    /// `factor` of inputs is evaluated per channel into the next stage's rings.
    fn cascade(&self, st: &mut DecimatorState) {
        let stages = &self.design.stages;
        for j in 0..stages.len() - 1 {
            st.fir_phase[j] += 1;
            if st.fir_phase[j] < stages[j].factor {
                return;
            }
            st.fir_phase[j] = 0;
            let (from, to) = (self.rings[j], self.rings[j + 1]);
            let (p, q) = (st.fir_pos[j], st.fir_pos[j + 1]);
            let taps = &stages[j].taps;
            // Stage j + 1's rings follow stage j's.
            let (src, dst) = st.fir_ring.split_at_mut(to.start);
            for c in 0..self.channels {
                let i = from.start + 2 * from.len * c + p;
                let y = dot_symmetric(taps, &src[i..i + from.len]);
                let o = 2 * to.len * c + q;
                dst[o] = y;
                dst[o + to.len] = y;
            }
            st.fir_pos[j + 1] = if q + 1 == to.len { 0 } else { q + 1 };
        }
    }

    /// The filtered value of channel `c` at the last communication point.
    pub fn output(&self, st: &DecimatorState, c: usize) -> f64 {
        let last = self.rings.len() - 1;
        let (ring, p) = (self.rings[last], st.fir_pos[last]);
        let i = ring.start + 2 * ring.len * c + p;
        dot_symmetric(
            &self.design.stages[last].taps,
            &st.fir_ring[i..i + ring.len],
        )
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

    /// The folded product of every stage's taps gives the plain one's value to rounding, and
    /// the taps are symmetric to the last bit (which the fold assumes).
    #[test]
    fn the_folded_dot_product_equals_the_plain_one() {
        for n in [1, 15, 17, 30, 1100] {
            for stage in Design::for_substeps(n).unwrap().stages {
                let taps = stage.taps;
                assert!(
                    taps.iter().eq(taps.iter().rev()),
                    "n = {n}: taps not symmetric"
                );
                let x: Vec<f64> = (0..taps.len())
                    .map(|i| 1.0 + (0.37 * i as f64).sin() + 1e-3 * i as f64)
                    .collect();
                let (plain, folded) = (dot(&taps, &x), dot_symmetric(&taps, &x));
                assert!(
                    (plain - folded).abs() <= 1e-14 * plain.abs(),
                    "n = {n}: {plain} against {folded}"
                );
            }
        }
    }

    /// After any number of substeps (a step's count or not), a step's pushes are undone
    /// exactly, for single-stage, multistage and pre-integrated designs.
    #[test]
    fn undo_restores_the_history_exactly() {
        for n in [15, 17, 30, 1024, 1100] {
            let dec = Decimator::new(Design::for_substeps(n).unwrap(), 2);
            let mut st = DecimatorState::default();
            dec.start(&mut st, &[1.0, -2.0]);
            for k in 0..3 * dec.design.substeps {
                dec.push(&mut st, &[k as f64, (2 * k) as f64]);
            }
            let before = st.clone();
            let mut undo = Undo::default();
            dec.save(&st, &mut undo);
            for k in 0..dec.design.substeps {
                dec.push(&mut st, &[k as f64 * 0.5, (k + 1) as f64 * 0.5]);
            }
            assert_ne!(st, before);
            assert!(dec.check(&st).is_ok());
            dec.restore(&mut st, &undo);
            assert_eq!(st, before, "n = {n}");
            assert!(dec.check(&st).is_ok());
        }
    }
}
