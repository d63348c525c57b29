//! The mesh curves laid out for the stepping loop (the mesh lookup): one flat sample array and a
//! small record per mesh with the coordinate map already in samples, so a mesh costs one
//! interpolation (or, where the substep's window reaches a tooth-engagement jump, the exact
//! window mean from a running integral).

use super::buffers::{byte, CAPACITY};
use super::meshes::{Mesh, CURVE_SAMPLES_PER_CYCLE};

/// One mesh of a group: u = scale (q[plus] - q[minus]) + offset in curve samples, wrapped into
/// [0, len) and interpolated between samples[base + i] and samples[base + i + 1].
#[derive(Debug, Clone, Copy, PartialEq)]
struct LookupMesh {
    /// Byte index into the stepping buffers (`buffers::byte`).
    spring: u8,
    offset: f64,
    len: f64,
    inv_len: f64,
    base: usize,
    top: i64,
    /// Integral of the stiffness over one period, N/m x samples.
    total: f64,
}

/// Meshes on the same coordinate difference (the sun meshes of a stage, its ring meshes):
/// the difference, its rate and the averaging window are computed once for them all.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LookupGroup {
    plus: u8,
    minus: u8,
    scale: f64,
    /// Its meshes: items[start..end].
    start: usize,
    end: usize,
}

/// All mesh curves of a model. Meshes with the same curve (the planets of a stage, whose
/// phases are in their offsets) share one copy, which keeps the tables in cache.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshLookup {
    groups: Vec<LookupGroup>,
    items: Vec<LookupMesh>,
    /// Per sample: stiffness, integral of the piecewise-linear stiffness from the start of the
    /// curve to this sample (N/m x samples; the integral of a whole period is `total` of the
    /// mesh), and the distance in samples from the interval starting here to the nearest jump
    /// (`JUMP`), cyclically.
    samples: Vec<[f64; 3]>,
    /// Where each distinct curve starts in `samples` and its number of samples, for the
    /// sharing (the curve itself is the first column of `samples` there).
    curves: Vec<(usize, usize)>,
}

/// Half-width of the averaging window below which the point value is used, in samples (a
/// window this narrow changes nothing, and the division would lose digits).
const POINT_WINDOW: f64 = 1e-3;

/// A change between neighbouring samples of more than this fraction of the curve's largest
/// value is a jump (tooth engagement or release; the smooth parts of the stiffness change by
/// about 1e-3 of it per sample). Away from jumps the window mean of the curve equals its point
/// value to second order in the window, so only windows that reach a jump are integrated.
const JUMP: f64 = 0.01;

/// 1.5 x 2^52: adding and subtracting it rounds to the nearest integer for |y| < 2^51.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// Floor without a library call or a branch (baseline x86-64 has no rounding instruction):
/// round(y - 1/2), which is floor(y) but at an exact integer, where it may be y - 1. Callers
/// accept that: a value wrapped with it lands in [0, len] instead of [0, len), and the
/// closing sample equals the first.
#[inline(always)]
fn floor(y: f64) -> f64 {
    ((y - 0.5) + ROUND) - ROUND
}

/// For each interval [i, i + 1] of a periodic curve (`c` has the closing sample), the distance
/// in samples to the nearest jump interval, cyclically (infinite if there is none). Two passes
/// round the period twice, so a crack change stays cheap (`Model::set_crack`).
fn jump_distances(c: &[f64]) -> Vec<f64> {
    let n = c.len() - 1;
    let top = c.iter().fold(0.0f64, |a, &x| a.max(x.abs()));
    let jump = |i: usize| (c[i + 1] - c[i]).abs() > JUMP * top;
    let mut near = vec![f64::INFINITY; n];
    // Forward: samples since the last jump; backward: samples to the next one.
    let mut since = f64::INFINITY;
    for k in 0..2 * n {
        let i = k % n;
        since = if jump(i) { 0.0 } else { since + 1.0 };
        near[i] = near[i].min(since);
    }
    let mut until = f64::INFINITY;
    for k in (0..2 * n).rev() {
        let i = k % n;
        until = if jump(i) { 0.0 } else { until + 1.0 };
        near[i] = near[i].min(until);
    }
    near
}

impl MeshLookup {
    pub fn new(meshes: &[Mesh]) -> Self {
        let per = CURVE_SAMPLES_PER_CYCLE as f64;
        let mut lookup = MeshLookup::default();
        for m in meshes {
            let n = m.curve.samples.len() - 1;
            let c = &m.curve.samples;
            let same = |&&(b, len): &&(usize, usize)| {
                len == c.len()
                    && lookup.samples[b..b + len]
                        .iter()
                        .map(|s| s[0])
                        .eq(c.iter().copied())
            };
            let base = match lookup.curves.iter().find(same) {
                Some(&(b, _)) => b,
                None => {
                    let b = lookup.samples.len();
                    let near = jump_distances(c);
                    let mut integral = 0.0;
                    for (i, &k) in c.iter().enumerate() {
                        lookup.samples.push([k, integral, near[i % n]]);
                        if let Some(&next) = c.get(i + 1) {
                            integral += 0.5 * (k + next);
                        }
                    }
                    lookup.curves.push((b, c.len()));
                    b
                }
            };
            let (plus, minus, scale) = (byte(m.plus), byte(m.minus), m.scale * per);
            let index = lookup.items.len();
            match lookup.groups.last_mut() {
                Some(g) if (g.plus, g.minus, g.scale) == (plus, minus, scale) => g.end += 1,
                _ => lookup.groups.push(LookupGroup {
                    plus,
                    minus,
                    scale,
                    start: index,
                    end: index + 1,
                }),
            }
            lookup.items.push(LookupMesh {
                spring: byte(m.spring),
                offset: m.offset * per,
                len: n as f64,
                inv_len: 1.0 / n as f64,
                base,
                top: n as i64 - 1,
                total: lookup.samples[base + n][1],
            });
        }
        lookup
    }

    /// Writes every mesh's stiffness into `k`: at the angles `q` when `window` is 0, otherwise
    /// averaged over the stretch of the curve the mesh sweeps in `window` seconds at the speeds
    /// `v`, centred on `q`.
    ///
    /// Why the average: a substep's kick stands for the force over one substep around the
    /// evaluation, and the stiffness jumps where a tooth pair engages or leaves. Read at a
    /// point, the jump's timing within the substep is lost, an impulse error of first order in
    /// the step; the exact mean of the tabulated curve over the swept stretch keeps the
    /// impulse of the jump, and changes a smooth curve only at second order.
    #[inline]
    pub fn update(
        &self,
        q: &[f64; CAPACITY],
        v: &[f64; CAPACITY],
        window: f64,
        k: &mut [f64; CAPACITY],
    ) {
        for g in &self.groups {
            let (plus, minus) = (usize::from(g.plus), usize::from(g.minus));
            let x = g.scale * (q[plus] - q[minus]);
            let half = 0.5 * (g.scale * (v[plus] - v[minus]) * window).abs();
            let meshes = &self.items[g.start..g.end];
            if half < POINT_WINDOW {
                for m in meshes {
                    k[usize::from(m.spring)] = self.point(m, x + m.offset);
                }
            } else {
                let inv_width = 0.5 / half;
                for m in meshes {
                    let u = x + m.offset;
                    let (j, f) = Self::interval(m, Self::wrap(m, u));
                    // The window reaches at most half + 1 samples from this interval.
                    k[usize::from(m.spring)] = if self.samples[j][2] > half + 1.0 {
                        self.lerp(j, f)
                    } else {
                        self.mean(m, u, half) * inv_width
                    };
                }
            }
        }
    }

    /// `u` wrapped into [0, len] (see `floor`).
    #[inline(always)]
    fn wrap(m: &LookupMesh, u: f64) -> f64 {
        u - m.len * floor(u * m.inv_len)
    }

    /// Sample interval of `w` in [0, len]: (index into `samples`, fraction).
    #[inline(always)]
    fn interval(m: &LookupMesh, w: f64) -> (usize, f64) {
        // The integer part without `as`, whose saturating conversion costs a few branches:
        // adding 1.5 x 2^52 puts round(w - 0.5) = floor(w) (or floor(w) - 1 at an exact
        // integer, where the fraction 1 reads the same value) in the low mantissa bits, exact
        // for |w| < 2^51. Clamped into the curve (max/min rather than clamp, which checks its
        // bounds on every call) so that rounding never indexes outside it.
        let i = ((w - 0.5 + ROUND).to_bits() as i64 - ROUND.to_bits() as i64)
            .max(0)
            .min(m.top);
        (m.base + i as usize, w - i as f64)
    }

    /// The stiffness a fraction `f` into the sample interval starting at `j`.
    #[inline(always)]
    fn lerp(&self, j: usize, f: f64) -> f64 {
        let pair = &self.samples[j..j + 2];
        pair[0][0] + (pair[1][0] - pair[0][0]) * f
    }

    #[inline(always)]
    fn point(&self, m: &LookupMesh, u: f64) -> f64 {
        let (j, f) = Self::interval(m, Self::wrap(m, u));
        self.lerp(j, f)
    }

    /// Integral of the curve from the start of its period to `w` in [0, len].
    #[inline(always)]
    fn integral(&self, m: &LookupMesh, w: f64) -> f64 {
        let (j, f) = Self::interval(m, w);
        let pair = &self.samples[j..j + 2];
        let (k0, k1) = (pair[0][0], pair[1][0]);
        pair[0][1] + f * (k0 + 0.5 * (k1 - k0) * f)
    }

    /// Integral of the curve over [u - half, u + half].
    #[inline(always)]
    fn mean(&self, m: &LookupMesh, u: f64, half: f64) -> f64 {
        if half >= 0.5 * m.len {
            // A window of half a period or more (absurd speeds): whole periods plus the rest.
            let width = 2.0 * half;
            let whole = (width * m.inv_len).floor();
            let (a, b) = (Self::wrap(m, u - half), Self::wrap(m, u + half));
            let rest = self.integral(m, b) - self.integral(m, a);
            let rest = if rest < 0.0 || (rest == 0.0 && b < a) {
                rest + m.total
            } else {
                rest
            };
            return whole * m.total + rest;
        }
        // One wrap, then both ends within a period of it (usually the same one).
        let w = Self::wrap(m, u);
        let (a, b) = (w - half, w + half);
        let lower = if a < 0.0 {
            self.integral(m, a + m.len) - m.total
        } else {
            self.integral(m, a)
        };
        let upper = if b >= m.len {
            self.integral(m, b - m.len) + m.total
        } else {
            self.integral(m, b)
        };
        upper - lower
    }
}
