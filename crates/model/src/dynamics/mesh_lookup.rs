//! The mesh curves laid out for the stepping loop (the mesh lookup): one flat sample array and a
//! small record per mesh with the coordinate map already in samples and the mesh's spring row,
//! so a mesh costs one interpolation of its tooth pairs' stiffnesses and separations and its
//! contact force (`springs::MeshRow::apply`), in one pass with the pairs kept in registers.
//!
//! No averaging over the substep is needed: each pair's force k max(0, d - e) is continuous
//! in the mesh position (the separation rises smoothly through the tip relief and beyond the
//! path, and a pair leaves its table only where it is out of reach), so reading the pairs at
//! the evaluation point is accurate to second order in the step, like the rest of the scheme.

use super::buffers::{byte, Slots, CAPACITY};
use super::meshes::{Mesh, MeshCurve, CURVE_SAMPLES_PER_CYCLE};
use super::springs::{MeshRow, Springs};
use std::ops::Range;
use std::sync::Arc;

/// One mesh of a group: u = scale (q[plus] - q[minus]) + offset in curve samples, wrapped into
/// [0, len) and interpolated between samples[base + i] and samples[base + i + 1].
#[derive(Debug, Clone, Copy, PartialEq)]
struct LookupMesh {
    /// Byte index into the stepping buffers (`buffers::byte`).
    spring: u8,
    /// The mesh's spring row (gradient, damping, rear flanks).
    row: MeshRow,
    /// Its pairs when every mesh keeps its mean stiffness (`RightHandSide::mean_mesh`).
    mean: Slots,
    /// The previous mesh of the group reads the same pairs (in other slots): an in-phase
    /// planet on a curve without the cracked tooth, its offset a whole number of mesh cycles
    /// away. Pair k + n sits where pair k sat n cycles earlier, so the set of pairs is the same
    /// and the contact force, a sum over the pairs, needs no second read.
    same_as_previous: bool,
    offset: f64,
    len: f64,
    inv_len: f64,
    base: usize,
    top: i64,
}

/// Meshes on the same coordinate difference (the sun meshes of a stage, its ring meshes):
/// the difference is computed once for them all.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LookupGroup {
    plus: u8,
    minus: u8,
    scale: f64,
    /// Its meshes: items[start..end].
    start: usize,
    end: usize,
}

/// A planet's sun mesh and ring mesh as the two lanes of one row (lane 0 the sun mesh, lane 1
/// the ring mesh): their gradients have the same shape, (x, y, theta) of the sun or the ring,
/// the carrier's theta, the planet's (zeta, eta, theta), so both deflections and both rates are
/// one two-lane sum each, about half the loads, products and sums of the meshes one by one.
/// Each lane sums its mesh's terms in its row's order (an entry its row lacks has the
/// coefficient 0 and adds an exact zero), so the deflections are bit-identical.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlanetMeshes {
    /// The two meshes (copies of their `items`, so that a run reads one record per planet).
    meshes: [LookupMesh; 2],
    /// First coordinate (x) of the sun's and of the ring's (x, y, theta).
    central: [u8; 2],
    carrier: u8,
    /// The planet's zeta (then eta, theta).
    planet: u8,
    /// Per entry (central x, y, theta; carrier theta; zeta, eta, theta) the two meshes'
    /// coefficients.
    grad: [[f64; 2]; 7],
    /// The same by coordinate pair, for the generalised forces: the sun mesh's (x, y), the
    /// ring mesh's (x, y), and each mesh's (zeta, eta).
    sun_xy: [f64; 2],
    ring_xy: [f64; 2],
    planet_xy: [[f64; 2]; 2],
}

/// Most planets the runs hold together (`lanes`: four values each).
const MAX_PLANETS: usize = CAPACITY / 4;

/// What the stepping loop runs, in the order of the groups: a group mesh by mesh, or a stage's
/// sun-mesh group `sun` and ring-mesh group `sun + 1` planet by planet (`planets[first..end]`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Run {
    Group(usize),
    Planets {
        sun: usize,
        first: usize,
        end: usize,
    },
}

/// All mesh curves of a model. Meshes with the same curve (the planets of a stage, whose
/// phases are in their offsets) share one copy, which keeps the tables in cache.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshLookup {
    groups: Vec<LookupGroup>,
    items: Vec<LookupMesh>,
    runs: Vec<Run>,
    planets: Vec<PlanetMeshes>,
    /// Per sample: the pairs there, then their change to the next sample (so that the
    /// interpolation reads one record and needs no subtraction).
    samples: Vec<[Slots; 2]>,
    /// Where each distinct curve starts in `samples` and its number of samples.
    curves: Vec<(usize, usize)>,
}

/// The record of sample `i` of curve `c`: its pairs and their change to the next sample (none
/// after the last).
fn record(c: &[Slots], i: usize) -> [Slots; 2] {
    let a = &c[i];
    let next = c.get(i + 1).unwrap_or(a);
    let mut delta = *a;
    for (d, (a, n)) in delta.iter_mut().zip(a.iter().zip(next)) {
        *d = n - a;
    }
    [*a, delta]
}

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

impl MeshLookup {
    pub fn new(meshes: &[Mesh], springs: &Springs) -> Self {
        let per = CURVE_SAMPLES_PER_CYCLE as f64;
        let mut lookup = MeshLookup::default();
        // Each distinct curve once (the planets of a stage share theirs, `Mesh::build_curves`).
        let mut shared: Vec<(Arc<MeshCurve>, usize)> = Vec::new();
        for m in meshes {
            let n = m.curve.samples.len() - 1;
            let c = &m.curve.samples;
            let same = |&&(b, len): &&(usize, usize)| {
                len == c.len()
                    && lookup.samples[b..b + len]
                        .iter()
                        .map(|s| &s[0])
                        .eq(c.iter())
            };
            let base = match lookup.curves.iter().find(same) {
                Some(&(b, _)) => b,
                None => {
                    let b = lookup.samples.len();
                    lookup.samples.extend((0..c.len()).map(|i| record(c, i)));
                    lookup.curves.push((b, c.len()));
                    shared.push((Arc::clone(&m.curve), b));
                    b
                }
            };
            let (plus, minus, scale) = (byte(m.plus), byte(m.minus), m.scale * per);
            let index = lookup.items.len();
            let row = *springs
                .mesh_rows()
                .iter()
                .find(|r| r.spring() == m.spring)
                .expect("every mesh is a contact spring");
            let mut mean = [0.0; 2 * crate::stiffness::contact::SLOTS];
            mean[0] = m.mean_stiffness;
            let offset = m.offset * per;
            let same_as_previous = m.cracked_tooth.is_none()
                && lookup.groups.last().is_some_and(|g| {
                    (g.plus, g.minus, g.scale) == (plus, minus, scale) && {
                        let prev = &lookup.items[lookup.items.len() - 1];
                        let cycles = (offset - prev.offset) / per;
                        prev.base == base && (cycles - cycles.round()).abs() < 1e-9
                    }
                });
            lookup.items.push(LookupMesh {
                spring: byte(m.spring),
                row,
                mean,
                same_as_previous,
                offset,
                len: n as f64,
                inv_len: 1.0 / n as f64,
                base,
                top: n as i64 - 1,
            });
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
        }
        lookup.plan_runs(springs);
        lookup
    }

    /// The runs of the stepping loop: each sun-mesh group followed by a ring-mesh group of as
    /// many meshes whose gradients have the shape of `PlanetMeshes` runs planet by planet, the
    /// rest group by group; kept only where every coordinate then receives its meshes' forces
    /// in the order the groups give them (so the sums round alike), else all group by group.
    fn plan_runs(&mut self, springs: &Springs) {
        self.runs.clear();
        self.planets.clear();
        let mut g = 0;
        while g < self.groups.len() {
            match self.planet_meshes(springs, g) {
                Some(planets) if self.planets.len() + planets.len() <= MAX_PLANETS => {
                    self.runs.push(Run::Planets {
                        sun: g,
                        first: self.planets.len(),
                        end: self.planets.len() + planets.len(),
                    });
                    self.planets.extend(planets);
                    g += 2;
                }
                _ => {
                    self.runs.push(Run::Group(g));
                    g += 1;
                }
            }
        }
        if self.order(springs, true) != self.order(springs, false) {
            self.runs = (0..self.groups.len()).map(Run::Group).collect();
            self.planets.clear();
        }
    }

    /// Groups `g` and `g + 1` as planet pairs, where their meshes have that shape.
    fn planet_meshes(&self, springs: &Springs, g: usize) -> Option<Vec<PlanetMeshes>> {
        let (sun, ring) = (self.groups[g], *self.groups.get(g + 1)?);
        if sun.end - sun.start != ring.end - ring.start {
            return None;
        }
        let entries = |m: &LookupMesh| {
            let s = m.row.spring();
            let (lo, hi) = (springs.start[s], springs.start[s + 1]);
            (&springs.index[lo..hi], &springs.grad[lo..hi])
        };
        let mut planets = Vec::new();
        for k in 0..sun.end - sun.start {
            let (ms, mr) = (&self.items[sun.start + k], &self.items[ring.start + k]);
            let (is, gs) = entries(ms);
            let (ir, gr) = entries(mr);
            // The sun's x and the planet's zeta from the sun mesh's row, the carrier from its
            // fourth slot's coordinate: the shape is then checked entry by entry.
            let (&c0, &p0) = (is.first()?, is.last()?);
            let (&r0, &p0r) = (ir.first()?, ir.last()?);
            let (central_s, central_r, planet) = (c0, r0, p0.checked_sub(2)?);
            if p0r != p0 || central_s + 2 >= CAPACITY || central_r + 2 >= CAPACITY {
                return None;
            }
            let carrier = *is.get(3)?;
            let slots = |central: usize| {
                [
                    central,
                    central + 1,
                    central + 2,
                    carrier,
                    planet,
                    planet + 1,
                    planet + 2,
                ]
            };
            // Each row's entries, in order, on the slots of its shape: their coefficients.
            let place = |index: &[usize], grad: &[f64], slots: [usize; 7]| {
                let mut out = [0.0; 7];
                let mut j = 0;
                for (&i, &c) in index.iter().zip(grad) {
                    while j < 7 && slots[j] != i {
                        j += 1;
                    }
                    if j == 7 {
                        return None;
                    }
                    out[j] = c;
                    j += 1;
                }
                Some(out)
            };
            let (ss, sr) = (slots(central_s), slots(central_r));
            let distinct = |a: &[usize; 7]| (0..7).all(|x| (0..x).all(|y| a[x] != a[y]));
            if !distinct(&ss) || !distinct(&sr) {
                return None;
            }
            let a = place(is, gs, ss)?;
            let b = place(ir, gr, sr)?;
            planets.push(PlanetMeshes {
                meshes: [*ms, *mr],
                central: [byte(central_s), byte(central_r)],
                carrier: byte(carrier),
                planet: byte(planet),
                grad: std::array::from_fn(|j| [a[j], b[j]]),
                sun_xy: [a[0], a[1]],
                ring_xy: [b[0], b[1]],
                planet_xy: [[a[4], a[5]], [b[4], b[5]]],
            });
        }
        Some(planets)
    }

    /// For each coordinate, the meshes (springs) whose forces it receives, in the order the
    /// groups one by one (`runs` false) or the runs (true) apply them.
    fn order(&self, springs: &Springs, runs: bool) -> Vec<Vec<usize>> {
        let mut order = vec![Vec::new(); CAPACITY];
        let add = |order: &mut Vec<Vec<usize>>, m: &LookupMesh, skip: Option<usize>| {
            let s = m.row.spring();
            let (lo, hi) = (springs.start[s], springs.start[s + 1]);
            for &i in &springs.index[lo..hi] {
                if Some(i) != skip {
                    order[i].push(s);
                }
            }
        };
        let whole: Vec<Run> = (0..self.groups.len()).map(Run::Group).collect();
        for run in if runs { &self.runs } else { &whole } {
            match *run {
                Run::Group(g) => {
                    for m in &self.items[self.groups[g].start..self.groups[g].end] {
                        add(&mut order, m, None);
                    }
                }
                Run::Planets { sun, first, .. } => {
                    let (gs, gr) = (self.groups[sun], self.groups[sun + 1]);
                    let n = gs.end - gs.start;
                    let carrier = |k: usize| usize::from(self.planets[first + k].carrier);
                    for k in 0..n {
                        add(&mut order, &self.items[gs.start + k], Some(carrier(k)));
                        add(&mut order, &self.items[gr.start + k], Some(carrier(k)));
                    }
                    // The carrier's terms last, sun meshes then ring meshes (`add_forces`).
                    for m in (gs.start..gs.end).chain(gr.start..gr.end) {
                        let k = if m < gr.start {
                            m - gs.start
                        } else {
                            m - gr.start
                        };
                        order[carrier(k)].push(self.items[m].row.spring());
                    }
                }
            }
        }
        order
    }

    /// Brings the records of mesh `mesh`'s curve up to date after the samples in `changed` of
    /// `curve` (its new curve, of the same length) changed: the records of those samples and
    /// of the ones before them (their change to the next sample), as `new` would lay them out.
    /// The caller makes sure that no other curve shares these records (`new` shares equal
    /// curves), e.g. by no other mesh having a curve of this length.
    pub fn refresh_curve(&mut self, mesh: usize, curve: &MeshCurve, changed: &[Range<usize>]) {
        let c = &curve.samples;
        let base = self.items[mesh].base;
        for r in changed {
            for i in r.start.saturating_sub(1)..r.end.min(c.len()) {
                self.samples[base + i] = record(c, i);
            }
        }
    }

    /// The pairs of mesh `m` at group coordinate `x` (curve samples).
    #[inline(always)]
    fn pairs_of(&self, m: &LookupMesh, x: f64) -> Slots {
        let (j, f) = Self::interval(m, Self::wrap(m, x + m.offset));
        let [a, delta] = &self.samples[j];
        let mut out = [0.0; 2 * crate::stiffness::contact::SLOTS];
        for i in 0..out.len() {
            out[i] = a[i] + delta[i] * f;
        }
        out
    }

    /// Each mesh's pairs at the angles `q` (`mean`: the mean stiffness without separation), in
    /// the order of the meshes, to `each(mesh number, row, pairs)`.
    pub fn each_mesh(
        &self,
        q: &[f64; CAPACITY],
        mean: bool,
        mut each: impl FnMut(usize, &MeshRow, &Slots),
    ) {
        for g in &self.groups {
            let x = g.scale * (q[usize::from(g.plus)] - q[usize::from(g.minus)]);
            for (i, m) in self.items[g.start..g.end].iter().enumerate() {
                let p = if mean { m.mean } else { self.pairs_of(m, x) };
                each(g.start + i, &m.row, &p);
            }
        }
    }

    /// Writes every mesh's pairs at the angles `q` into `slots` (indexed by spring).
    pub fn update(&self, q: &[f64; CAPACITY], mean: bool, slots: &mut [Slots; CAPACITY]) {
        self.each_mesh(q, mean, |_, row, p| {
            slots[row.spring() & (CAPACITY - 1)] = *p
        });
    }

    /// Adds every mesh's contact force at (q, v) to `force` and writes it to `spring_force`
    /// (`mean`: each mesh at its mean stiffness without separation); with `RECORD` each mesh's
    /// stiffness of what touches to `k` (the last evaluation of a step, for the outputs). The
    /// planet runs write each planet's two deflections and rates to `lanes` (`planets_forces`).
    #[inline]
    pub fn add_forces<const RECORD: bool>(
        &self,
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        mean: bool,
        (force, k): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
        (spring_force, lanes): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
    ) {
        for run in &self.runs {
            match *run {
                Run::Group(g) => {
                    self.group_forces::<RECORD>(g, (q, v), mean, (force, k), spring_force)
                }
                Run::Planets { sun, first, end } => self.planets_forces::<RECORD>(
                    (sun, first, end),
                    (q, v),
                    mean,
                    (force, k),
                    (spring_force, lanes),
                ),
            }
        }
    }

    /// `add_forces` of group `g`, mesh by mesh.
    #[inline(always)]
    fn group_forces<const RECORD: bool>(
        &self,
        g: usize,
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        mean: bool,
        (force, k): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
        spring_force: &mut [f64; CAPACITY],
    ) {
        let g = &self.groups[g];
        let x = g.scale * (q[usize::from(g.plus)] - q[usize::from(g.minus)]);
        let mut p = [0.0; 2 * crate::stiffness::contact::SLOTS];
        for m in &self.items[g.start..g.end] {
            if mean {
                p = m.mean;
            } else if !m.same_as_previous {
                p = self.pairs_of(m, x);
            }
            m.row.apply::<RECORD>(&p, (q, v), (force, k), spring_force);
        }
    }

    /// `add_forces` of the run `Run::Planets { sun, first }`: each planet's sun and ring mesh
    /// as the lanes of one row (`PlanetMeshes`), then the carrier's terms of every mesh, the
    /// sun meshes' then the ring meshes' in planet order, as the groups one by one add them.
    /// Each planet's two deflections and rates are also written to `lanes` (at `4 (first + k)`,
    /// k its place in the run: d of the sun mesh, of the ring mesh, then their rates): without
    /// that store of the lanes side by side, the compiler keeps the two sums apart (callgrind,
    /// docs/performance.md).
    #[inline(always)]
    fn planets_forces<const RECORD: bool>(
        &self,
        (sun, first, end): (usize, usize, usize),
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        mean: bool,
        (force, k): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
        (spring_force, lanes): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
    ) {
        let (gs, gr) = (&self.groups[sun], &self.groups[sun + 1]);
        let x = [
            gs.scale * (q[usize::from(gs.plus)] - q[usize::from(gs.minus)]),
            gr.scale * (q[usize::from(gr.plus)] - q[usize::from(gr.minus)]),
        ];
        let planets = &self.planets[first..end];
        let mut ps = [0.0; 2 * crate::stiffness::contact::SLOTS];
        let mut pr = ps;
        for (i, pm) in (first..).zip(planets) {
            let [ms, mr] = &pm.meshes;
            if mean {
                (ps, pr) = (ms.mean, mr.mean);
            } else {
                if !ms.same_as_previous {
                    ps = self.pairs_of(ms, x[0]);
                }
                if !mr.same_as_previous {
                    pr = self.pairs_of(mr, x[1]);
                }
            }
            // In the buffers: `plan_runs` placed the triples below CAPACITY.
            let cs = usize::from(pm.central[0]).min(CAPACITY - 3);
            let cr = usize::from(pm.central[1]).min(CAPACITY - 3);
            let pz = usize::from(pm.planet).min(CAPACITY - 3);
            let ct = usize::from(pm.carrier);
            let g = &pm.grad;
            let mut d = [g[0][0] * q[cs], g[0][1] * q[cr]];
            let mut dv = [g[0][0] * v[cs], g[0][1] * v[cr]];
            for j in 1..3 {
                d = [d[0] + g[j][0] * q[cs + j], d[1] + g[j][1] * q[cr + j]];
                dv = [dv[0] + g[j][0] * v[cs + j], dv[1] + g[j][1] * v[cr + j]];
            }
            let (xq, xv) = (q[ct], v[ct]);
            d = [d[0] + g[3][0] * xq, d[1] + g[3][1] * xq];
            dv = [dv[0] + g[3][0] * xv, dv[1] + g[3][1] * xv];
            for j in 0..3 {
                let (xq, xv) = (q[pz + j], v[pz + j]);
                d = [d[0] + g[4 + j][0] * xq, d[1] + g[4 + j][1] * xq];
                dv = [dv[0] + g[4 + j][0] * xv, dv[1] + g[4 + j][1] * xv];
            }
            // Inside `lanes`: `plan_runs` holds at most MAX_PLANETS planets in all.
            let at = (4 * i) & (CAPACITY - 4);
            lanes[at..at + 4].copy_from_slice(&[d[0], d[1], dv[0], dv[1]]);
            if RECORD {
                k[usize::from(ms.spring)] = ms.row.touching_at(&ps, d[0]);
                k[usize::from(mr.spring)] = mr.row.touching_at(&pr, d[1]);
            }
            let fs = ms.row.force(&ps, d[0], dv[0]);
            let fr = mr.row.force(&pr, d[1], dv[1]);
            spring_force[usize::from(ms.spring)] = fs;
            spring_force[usize::from(mr.spring)] = fr;
            force[cs] -= pm.sun_xy[0] * fs;
            force[cs + 1] -= pm.sun_xy[1] * fs;
            force[cs + 2] -= g[2][0] * fs;
            force[cr] -= pm.ring_xy[0] * fr;
            force[cr + 1] -= pm.ring_xy[1] * fr;
            force[cr + 2] -= g[2][1] * fr;
            let [zs, zr] = pm.planet_xy;
            force[pz] = force[pz] - zs[0] * fs - zr[0] * fr;
            force[pz + 1] = force[pz + 1] - zs[1] * fs - zr[1] * fr;
            force[pz + 2] = force[pz + 2] - g[6][0] * fs - g[6][1] * fr;
        }
        for lane in 0..2 {
            for pm in planets {
                let f = spring_force[usize::from(pm.meshes[lane].spring)];
                force[usize::from(pm.carrier)] -= pm.grad[3][lane] * f;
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
}

#[cfg(test)]
mod tests {
    use super::super::buffers::{buf, Buf};
    use super::super::interface::{Inputs, ModelOptions};
    use super::super::model::Model;
    use super::*;
    use crate::description::{CrackLevel, GearboxDescription};
    use crate::stiffness::Fidelity;

    /// The meshes group by group, one by one: what `add_forces` computes without the runs.
    fn one_by_one<const RECORD: bool>(
        l: &MeshLookup,
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        mean: bool,
        (force, k): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
        out: &mut [f64; CAPACITY],
    ) {
        for g in 0..l.groups.len() {
            l.group_forces::<RECORD>(g, (q, v), mean, (force, k), out);
        }
    }

    fn bits(b: &Buf) -> Vec<u64> {
        b.iter().map(|x| x.to_bits()).collect()
    }

    /// `add_forces` against the meshes one by one at (q, v), bit for bit.
    fn check_bits<const RECORD: bool>(l: &MeshLookup, q: &Buf, v: &Buf, mean: bool) {
        let (mut f1, mut k1, mut o1, mut lanes) = (buf(), buf(), buf(), buf());
        let (mut f2, mut k2, mut o2) = (buf(), buf(), buf());
        l.add_forces::<RECORD>((q, v), mean, (&mut f1, &mut k1), (&mut o1, &mut lanes));
        one_by_one::<RECORD>(l, (q, v), mean, (&mut f2, &mut k2), &mut o2);
        assert_eq!(bits(&f1), bits(&f2), "generalised forces (mean {mean})");
        assert_eq!(bits(&k1), bits(&k2), "touching stiffness (mean {mean})");
        assert_eq!(bits(&o1), bits(&o2), "mesh forces (mean {mean})");
    }

    /// The paper's gearbox runs each stage planet by planet (a sun mesh and a ring mesh as
    /// the lanes of one row) and gets the forces, the touching stiffnesses and the generalised
    /// forces of the meshes one by one bit for bit: loaded, unloaded and driven backwards
    /// through the backlash onto the rear flanks, with and without the mean stiffness, in
    /// both fidelities and with a crack.
    #[test]
    fn the_planet_runs_give_the_forces_of_the_meshes_one_by_one() {
        let through = CrackLevel {
            depth_fraction: 0.5,
            width: 0.0,
            through: true,
        };
        for (fidelity, crack) in [
            (Fidelity::Flexible, through),
            (Fidelity::Rigid, CrackLevel::HEALTHY),
        ] {
            let options = ModelOptions {
                fidelity,
                ..ModelOptions::default()
            };
            let m = Model::new(&GearboxDescription::paper(), options, crack).unwrap();
            let l = &m.rhs.lookup;
            let planet_runs = l
                .runs
                .iter()
                .filter(|r| matches!(r, Run::Planets { .. }))
                .count();
            assert_eq!(planet_runs, 2, "both stages planet by planet");
            assert_eq!(l.runs.len(), 2);
            let inputs = Inputs {
                input_speed: 60.0 * std::f64::consts::PI,
                input_torque: 0.0,
                load_torque: 100.0,
                input_torque_slope: 0.0,
                load_torque_slope: 0.0,
            };
            let q0 = m.initial_state(&inputs).q;
            for scale in [1.0, 0.0, -3.0] {
                let (mut q, mut v) = (buf(), buf());
                for (i, &x) in q0.iter().enumerate() {
                    q[i] = scale * x + 1e-7 * (0.7 * i as f64).sin();
                    v[i] = 1e-2 * (1.3 * i as f64).cos();
                }
                for mean in [false, true] {
                    check_bits::<true>(l, &q, &v, mean);
                    check_bits::<false>(l, &q, &v, mean);
                }
            }
        }
    }
}
