//! Linear springs with constant gradients: deflection d = g . q, force k d + c g . v, and the
//! generalised force -g (k d + c g . v). Because translations are expressed in the carrier frame
//! and rotations are absolute, every gradient is constant, so the whole stiffness evaluation is
//! a sparse dot product and a sparse scatter per spring (no matrix assembly in the loop).
//!
//! Mesh springs are contacts (`push_contact`): their force is the sum over the tooth pairs in
//! reach of k_i max(0, d - e_i) (`stiffness::contact`), plus the mesh damping while any pair
//! touches, and never negative.

use super::buffers::{byte, Slots, CAPACITY};
use super::layout::SpringName;

/// All springs of a model, gradients stored row-wise (compressed rows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Springs {
    /// Start of each spring's gradient entries; `start.len() == count + 1`.
    pub start: Vec<usize>,
    pub index: Vec<usize>,
    pub grad: Vec<f64>,
    /// Current stiffness (N/m or N.m/rad); mesh springs are refreshed every evaluation.
    pub k: Vec<f64>,
    /// Viscous damping coefficient.
    pub c: Vec<f64>,
    /// What each spring is (for messages).
    pub name: Vec<SpringName>,
    /// Whether each spring is a tooth contact (a mesh) rather than a linear spring.
    pub contact: Vec<bool>,
    /// For a mesh: the backlash b (m) and the stiffness (N/m) of its rear flanks, which touch
    /// when the deflection falls below -b (0 for other springs).
    pub backlash: Vec<f64>,
    pub rear_stiffness: Vec<f64>,
    /// The same springs grouped by gradient length (built by `finish`; the divergence check
    /// reads them in this order).
    ground: Vec<Ground>,
    short: Vec<Row<3>>,
    long: Vec<Row<7>>,
    meshes: Vec<MeshRow>,
    /// The linear springs as the stepping loop applies them (`finish`, `Lanes`).
    lanes: Lanes,
}

/// The linear springs in the stepping loop's groups: where two consecutive springs act on
/// adjacent coordinates (a body's x and y bearings; a planet's radial and tangential bearings,
/// on its zeta and eta and both on the carrier's x and y), the two as the lanes of one row,
/// which halves the loads, products and sums; the rest one by one. Each lane computes exactly
/// what its spring's own row computes, and every coordinate receives its springs' forces in the
/// order of the groups above (`finish` checks it), so the forces are bit-identical.
#[derive(Debug, Clone, Default, PartialEq)]
struct Lanes {
    ground_pairs: Vec<PairRow<0>>,
    ground: Vec<Ground>,
    pairs: Vec<PairRow<2>>,
    two: Vec<Row<2>>,
    short: Vec<Row<3>>,
    long: Vec<Row<7>>,
}

impl Lanes {
    /// For each coordinate, the springs that act on it in the order `add_forces` applies them.
    fn order(&self) -> Vec<Vec<u8>> {
        let mut order = vec![Vec::new(); CAPACITY];
        for p in &self.ground_pairs {
            p.record_order(&mut order);
        }
        for g in &self.ground {
            order[usize::from(g.index)].push(g.spring);
        }
        for p in &self.pairs {
            p.record_order(&mut order);
        }
        for r in &self.two {
            r.record_order(&mut order);
        }
        for r in &self.short {
            r.record_order(&mut order);
        }
        for r in &self.long {
            r.record_order(&mut order);
        }
        order
    }
}

/// Two linear springs, numbers `spring` and `spring + 1`, as the two lanes of one row: the
/// first entry on the coordinates `first` and `first + 1` (lane by lane), then M entries on
/// coordinates both share, with a coefficient per lane; their stiffness and damping per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairRow<const M: usize> {
    spring: u8,
    first: u8,
    grad0: [f64; 2],
    index: [u8; M],
    grad: [[f64; 2]; M],
    k: [f64; 2],
    c: [f64; 2],
}

impl<const M: usize> PairRow<M> {
    /// Appends each lane's spring to the coordinates it acts on, in the order of `apply`.
    fn record_order(&self, order: &mut [Vec<u8>]) {
        let i0 = usize::from(self.first);
        order[i0].push(self.spring);
        order[i0 + 1].push(self.spring + 1);
        for (&i, g) in self.index.iter().zip(&self.grad) {
            for (lane, &g) in g.iter().enumerate() {
                if g != 0.0 {
                    order[usize::from(i)].push(self.spring + lane as u8);
                }
            }
        }
    }

    /// The force of each lane's spring k d + c d' to `out`, their generalised forces added to
    /// `force` (lane 0's before lane 1's on a shared coordinate, as the single rows do). A
    /// ground pair (M = 0, unit coefficients) skips the products by 1, which are exact.
    #[inline(always)]
    fn apply(
        &self,
        q: &[f64; CAPACITY],
        v: &[f64; CAPACITY],
        force: &mut [f64; CAPACITY],
        out: &mut [f64; CAPACITY],
    ) {
        // `first + 1` and `spring + 1` are inside the buffers (`finish` pairs only such
        // springs); the bound lets the compiler drop the checks.
        let i0 = usize::from(self.first).min(CAPACITY - 2);
        let (mut d, mut dv) = if M == 0 {
            ([q[i0], q[i0 + 1]], [v[i0], v[i0 + 1]])
        } else {
            let g = self.grad0;
            (
                [g[0] * q[i0], g[1] * q[i0 + 1]],
                [g[0] * v[i0], g[1] * v[i0 + 1]],
            )
        };
        for j in 0..M {
            let i = usize::from(self.index[j]);
            let (x, y) = (q[i], v[i]);
            let g = self.grad[j];
            d = [d[0] + g[0] * x, d[1] + g[1] * x];
            dv = [dv[0] + g[0] * y, dv[1] + g[1] * y];
        }
        let f = [
            self.k[0] * d[0] + self.c[0] * dv[0],
            self.k[1] * d[1] + self.c[1] * dv[1],
        ];
        let s = usize::from(self.spring).min(CAPACITY - 2);
        out[s] = f[0];
        out[s + 1] = f[1];
        if M == 0 {
            force[i0] -= f[0];
            force[i0 + 1] -= f[1];
        } else {
            let g = self.grad0;
            force[i0] -= g[0] * f[0];
            force[i0 + 1] -= g[1] * f[1];
        }
        for j in 0..M {
            let i = usize::from(self.index[j]);
            let g = self.grad[j];
            force[i] -= g[0] * f[0];
            force[i] -= g[1] * f[1];
        }
    }
}

/// A mesh in the stepping loop: its gradient row and its rear flanks (`mesh_lookup` applies
/// it with the pairs it reads).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshRow {
    row: Row<7>,
    backlash: f64,
    rear_stiffness: f64,
}

/// A spring to ground on one coordinate with unit gradient (bearings, supports).
/// Indices are bytes into the stepping buffers (`buffers::byte`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ground {
    spring: u8,
    index: u8,
    c: f64,
}

/// A spring with at most N gradient entries (unused ones have coefficient 0), laid out as fixed
/// arrays so that the compiler unrolls the dot products.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row<const N: usize> {
    spring: u8,
    index: [u8; N],
    grad: [f64; N],
    c: f64,
}

impl<const N: usize> Row<N> {
    /// Appends the spring to the coordinates it acts on, in the order of `apply` (a padding
    /// entry, coefficient 0, included: it adds a zero there).
    fn record_order(&self, order: &mut [Vec<u8>]) {
        for (&i, &g) in self.index.iter().zip(&self.grad) {
            if g != 0.0 {
                order[usize::from(i)].push(self.spring);
            }
        }
    }

    #[inline(always)]
    fn deflection(&self, q: &[f64; CAPACITY]) -> f64 {
        let mut d = self.grad[0] * q[usize::from(self.index[0])];
        for j in 1..N {
            d += self.grad[j] * q[usize::from(self.index[j])];
        }
        d
    }

    #[inline(always)]
    fn apply(
        &self,
        k: &[f64; CAPACITY],
        q: &[f64; CAPACITY],
        v: &[f64; CAPACITY],
        force: &mut [f64; CAPACITY],
        out: &mut [f64; CAPACITY],
    ) {
        // Started from the first entry, not from 0.0: 0.0 + x must keep the sign of a zero, so
        // the compiler cannot drop that addition.
        let i0 = usize::from(self.index[0]);
        let mut d = self.grad[0] * q[i0];
        let mut dv = self.grad[0] * v[i0];
        for j in 1..N {
            let i = usize::from(self.index[j]);
            d += self.grad[j] * q[i];
            dv += self.grad[j] * v[i];
        }
        let s = usize::from(self.spring);
        let f = k[s] * d + self.c * dv;
        out[s] = f;
        for j in 0..N {
            force[usize::from(self.index[j])] -= self.grad[j] * f;
        }
    }
}

impl MeshRow {
    /// Spring number.
    pub fn spring(&self) -> usize {
        usize::from(self.row.spring)
    }

    #[inline(always)]
    fn deflection_and_rate(&self, q: &[f64; CAPACITY], v: &[f64; CAPACITY]) -> (f64, f64) {
        let r = &self.row;
        let i0 = usize::from(r.index[0]);
        let mut d = r.grad[0] * q[i0];
        let mut dv = r.grad[0] * v[i0];
        for j in 1..7 {
            let i = usize::from(r.index[j]);
            d += r.grad[j] * q[i];
            dv += r.grad[j] * v[i];
        }
        (d, dv)
    }

    /// The contact force of the mesh: with d, d' its deflection and rate and `pairs` its pairs
    /// in reach, F = sum max(0, k_i d - k_i e_i) + c d' while that sum is positive, never below
    /// 0 (the front flanks); F = k_r min(0, d + b) + c d' while that is negative, never above 0
    /// (the rear flanks beyond the backlash b); 0 in between. Written to `out`, its generalised
    /// force added to `force`.
    /// With `RECORD`, the stiffness of what touches (`touching`) goes to `k` too.
    #[inline(always)]
    pub fn apply<const RECORD: bool>(
        &self,
        pairs: &Slots,
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        (force, k): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
        out: &mut [f64; CAPACITY],
    ) {
        let (d, dv) = self.deflection_and_rate(q, v);
        if RECORD {
            k[usize::from(self.row.spring)] = self.touching_at(pairs, d);
        }
        let f = self.force(pairs, d, dv);
        let r = &self.row;
        out[usize::from(r.spring)] = f;
        for j in 0..7 {
            force[usize::from(r.index[j])] -= r.grad[j] * f;
        }
    }

    /// The contact force at the deflection `d` and its rate `dv` with the pairs `pairs` (the
    /// law of `apply`).
    #[inline(always)]
    pub fn force(&self, pairs: &Slots, d: f64, dv: f64) -> f64 {
        let mut front = 0.0;
        for p in pairs.chunks_exact(2) {
            front += (p[0] * d - p[1]).max(0.0);
        }
        let damping = self.row.c * dv;
        // Front flanks nearly always; the rear flanks only beyond the backlash.
        if front > 0.0 {
            (front + damping).max(0.0)
        } else {
            let rear = self.rear_stiffness * (d + self.backlash);
            if rear < 0.0 {
                (rear + damping).min(0.0)
            } else {
                0.0
            }
        }
    }

    /// Stiffness of what touches at `q`: the front pairs whose separation is closed, or the
    /// rear flanks, N/m (the mesh-stiffness output).
    pub fn touching(&self, pairs: &Slots, q: &[f64; CAPACITY]) -> f64 {
        self.touching_at(pairs, self.row.deflection(q))
    }

    /// Stiffness of what touches at the deflection `d` (`touching`).
    #[inline(always)]
    pub fn touching_at(&self, pairs: &Slots, d: f64) -> f64 {
        let mut front = 0.0;
        for p in pairs.chunks_exact(2) {
            front += if p[0] * d > p[1] { p[0] } else { 0.0 };
        }
        if front > 0.0 {
            front
        } else if d < -self.backlash {
            self.rear_stiffness
        } else {
            0.0
        }
    }
}

impl Springs {
    pub fn new() -> Self {
        Springs {
            start: vec![0],
            ..Default::default()
        }
    }

    /// Adds the spring `name` with gradient entries (index, coefficient), stiffness `k` and
    /// damping `c`; returns its number.
    pub fn push(&mut self, name: SpringName, entries: &[(usize, f64)], k: f64, c: f64) -> usize {
        for &(i, g) in entries {
            if g != 0.0 {
                self.index.push(i);
                self.grad.push(g);
            }
        }
        self.start.push(self.index.len());
        self.k.push(k);
        self.c.push(c);
        self.name.push(name);
        self.contact.push(false);
        self.backlash.push(0.0);
        self.rear_stiffness.push(0.0);
        self.k.len() - 1
    }

    /// Adds a tooth contact (a mesh; at most 7 gradient entries) with damping `c`, backlash
    /// `backlash` (m) and rear-flank stiffness `rear` (N/m); returns its number.
    pub fn push_contact(
        &mut self,
        name: SpringName,
        entries: &[(usize, f64)],
        c: f64,
        (backlash, rear): (f64, f64),
    ) -> usize {
        let s = self.push(name, entries, 0.0, c);
        self.contact[s] = true;
        self.backlash[s] = backlash;
        self.rear_stiffness[s] = rear;
        s
    }

    /// Sorts the springs into the groups the stepping loop uses; call after the last `push`.
    pub fn finish(&mut self) {
        self.ground.clear();
        self.short.clear();
        self.long.clear();
        self.meshes.clear();
        for s in 0..self.len() {
            let (lo, hi) = (self.start[s], self.start[s + 1]);
            let (idx, grad) = (&self.index[lo..hi], &self.grad[lo..hi]);
            if self.contact[s] {
                assert!(hi - lo <= 7, "a mesh couples at most 7 coordinates");
                self.meshes.push(MeshRow {
                    row: row(s, idx, grad, self.c[s]),
                    backlash: self.backlash[s],
                    rear_stiffness: self.rear_stiffness[s],
                });
            } else if hi - lo == 1 && grad[0] == 1.0 {
                self.ground.push(Ground {
                    spring: byte(s),
                    index: byte(idx[0]),
                    c: self.c[s],
                });
            } else if hi - lo <= 3 {
                self.short.push(row(s, idx, grad, self.c[s]));
            } else {
                assert!(hi - lo <= 7, "a spring couples at most 7 coordinates");
                self.long.push(row(s, idx, grad, self.c[s]));
            }
        }
        self.lanes = self.paired();
        if self.lanes.order() != self.order() {
            // Pairing would change the order in which some coordinate sums its springs'
            // forces (and so their rounding): the springs one by one, as grouped above.
            self.lanes = Lanes {
                ground: self.ground.clone(),
                short: self.short.clone(),
                long: self.long.clone(),
                ..Lanes::default()
            };
        }
    }

    /// The linear springs in the stepping loop's groups (`Lanes`): consecutive ground springs
    /// on adjacent coordinates, and consecutive 3-entry rows whose first entries sit on
    /// adjacent coordinates and whose other two share theirs, as pairs.
    fn paired(&self) -> Lanes {
        let mut lanes = Lanes::default();
        let adjacent = |a: u8, b: u8| usize::from(a) + 1 == usize::from(b);
        let mut i = 0;
        while i < self.ground.len() {
            let g = self.ground[i];
            match self.ground.get(i + 1) {
                Some(h) if adjacent(g.spring, h.spring) && adjacent(g.index, h.index) => {
                    lanes.ground_pairs.push(PairRow {
                        spring: g.spring,
                        first: g.index,
                        grad0: [1.0, 1.0],
                        index: [],
                        grad: [],
                        k: [self.k[usize::from(g.spring)], self.k[usize::from(h.spring)]],
                        c: [g.c, h.c],
                    });
                    i += 2;
                }
                _ => {
                    lanes.ground.push(g);
                    i += 1;
                }
            }
        }
        let mut i = 0;
        while i < self.short.len() {
            let r = self.short[i];
            match self.short.get(i + 1).and_then(|n| self.pair_of(&r, n)) {
                Some(pair) => {
                    lanes.pairs.push(pair);
                    i += 2;
                }
                None => {
                    let a = usize::from(r.spring);
                    let (lo, hi) = (self.start[a], self.start[a + 1]);
                    if hi - lo <= 2 {
                        lanes
                            .two
                            .push(row(a, &self.index[lo..hi], &self.grad[lo..hi], r.c));
                    } else {
                        lanes.short.push(r);
                    }
                    i += 1;
                }
            }
        }
        lanes.long = self.long.clone();
        lanes
    }

    /// The springs of the rows `a` and `b` as one pair, where they can be: consecutive springs
    /// whose first entries sit on adjacent coordinates and whose other entries, taken in each
    /// row's order, fall on at most two coordinates together. A lane without an entry on one
    /// of them gets the coefficient 0 there (its product adds an exact zero: a planet at
    /// angle 0, whose radial bearing has no entry on the carrier's y, pairs too).
    fn pair_of(&self, a: &Row<3>, b: &Row<3>) -> Option<PairRow<2>> {
        let (sa, sb) = (usize::from(a.spring), usize::from(b.spring));
        let first = usize::from(a.index[0]);
        if sb != sa + 1 || usize::from(b.index[0]) != first + 1 {
            return None;
        }
        // Each row's entries past the first, as (coordinate, coefficient), padding left out.
        let rest = |s: usize| {
            let (lo, hi) = (self.start[s] + 1, self.start[s + 1]);
            self.index[lo..hi]
                .iter()
                .map(|&i| byte(i))
                .zip(self.grad[lo..hi].iter().copied())
                .collect::<Vec<_>>()
        };
        let (ra, rb) = (rest(sa), rest(sb));
        let mut shared: Vec<u8> = ra.iter().map(|e| e.0).collect();
        for e in &rb {
            if !shared.contains(&e.0) {
                shared.push(e.0);
            }
        }
        // Each lane must meet its entries in its own row's order (the sums' order).
        let in_order = |r: &[(u8, f64)]| {
            let at: Vec<usize> = r
                .iter()
                .filter_map(|e| shared.iter().position(|&c| c == e.0))
                .collect();
            at.windows(2).all(|w| w[0] < w[1])
        };
        if shared.len() > 2 || shared.is_empty() || !in_order(&ra) || !in_order(&rb) {
            return None;
        }
        let mut index = [shared[0]; 2];
        let mut grad = [[0.0; 2]; 2];
        for (j, &c) in shared.iter().enumerate() {
            index[j] = c;
            for (lane, r) in [&ra, &rb].into_iter().enumerate() {
                grad[j][lane] = r.iter().find(|e| e.0 == c).map_or(0.0, |e| e.1);
            }
        }
        Some(PairRow {
            spring: a.spring,
            first: a.index[0],
            grad0: [a.grad[0], b.grad[0]],
            index,
            grad,
            k: [self.k[sa], self.k[sb]],
            c: [a.c, b.c],
        })
    }

    /// For each coordinate, the linear springs that act on it in the order `add_forces` of
    /// the groups `ground`, `short`, `long` applies them.
    fn order(&self) -> Vec<Vec<u8>> {
        let mut order = vec![Vec::new(); CAPACITY];
        for g in &self.ground {
            order[usize::from(g.index)].push(g.spring);
        }
        for r in &self.short {
            r.record_order(&mut order);
        }
        for r in &self.long {
            r.record_order(&mut order);
        }
        order
    }

    pub fn len(&self) -> usize {
        self.k.len()
    }

    pub fn is_empty(&self) -> bool {
        self.k.is_empty()
    }

    /// Deflection of spring `s` at `q`.
    #[inline]
    pub fn deflection(&self, s: usize, q: &[f64]) -> f64 {
        let (lo, hi) = (self.start[s], self.start[s + 1]);
        self.index[lo..hi]
            .iter()
            .zip(&self.grad[lo..hi])
            .map(|(&i, &g)| g * q[i])
            .sum()
    }

    /// The meshes' rows (`mesh_lookup` applies them).
    pub fn mesh_rows(&self) -> &[MeshRow] {
        &self.meshes
    }

    /// Adds every linear spring's generalised force to `force` and writes its force k d + c d'
    /// to `spring_force` (the meshes are applied by `mesh_lookup`). `finish` must have been
    /// called (the damping is read from the groups, and so is the stiffness of the paired
    /// springs: a linear spring's stiffness is the constant of `k` that `finish` saw).
    #[inline]
    pub fn add_forces(
        &self,
        k: &[f64; CAPACITY],
        q: &[f64; CAPACITY],
        v: &[f64; CAPACITY],
        force: &mut [f64; CAPACITY],
        spring_force: &mut [f64; CAPACITY],
    ) {
        let lanes = &self.lanes;
        for p in &lanes.ground_pairs {
            p.apply(q, v, force, spring_force);
        }
        for g in &lanes.ground {
            let (i, s) = (usize::from(g.index), usize::from(g.spring));
            let f = k[s] * q[i] + g.c * v[i];
            spring_force[s] = f;
            force[i] -= f;
        }
        for p in &lanes.pairs {
            p.apply(q, v, force, spring_force);
        }
        for r in &lanes.two {
            r.apply(k, q, v, force, spring_force);
        }
        for r in &lanes.short {
            r.apply(k, q, v, force, spring_force);
        }
        for r in &lanes.long {
            r.apply(k, q, v, force, spring_force);
        }
    }

    /// The first spring (in the groups' order) whose deflection at `q` exceeds its entry of
    /// `limit` in magnitude: (spring, deflection). The same rows as `add_forces`, so the check
    /// after each communication step costs a fraction of one force evaluation.
    pub fn first_over(&self, q: &[f64; CAPACITY], limit: &[f64]) -> Option<(usize, f64)> {
        let over = |s: u8, d: f64| {
            let s = usize::from(s);
            (d.abs() > limit.get(s).copied().unwrap_or(f64::INFINITY)).then_some((s, d))
        };
        self.ground
            .iter()
            .find_map(|g| over(g.spring, q[usize::from(g.index)]))
            .or_else(|| {
                self.short
                    .iter()
                    .find_map(|r| over(r.spring, r.deflection(q)))
            })
            .or_else(|| {
                self.long
                    .iter()
                    .find_map(|r| over(r.spring, r.deflection(q)))
            })
            .or_else(|| {
                // A mesh: from its front flanks on one side, its rear flanks (beyond the
                // backlash) on the other.
                self.meshes.iter().find_map(|m| {
                    let d = m.row.deflection(q);
                    over(
                        m.row.spring,
                        if d < 0.0 {
                            (d + m.backlash).min(0.0)
                        } else {
                            d
                        },
                    )
                    .map(|(s, _)| (s, d))
                })
            })
    }

    /// Adds k g g^T (or c g g^T with `damping`), k the given stiffnesses, of every spring to the dense matrix `m`.
    pub fn add_to_matrix(&self, k: &[f64], m: &mut nalgebra::DMatrix<f64>, damping: bool) {
        for (s, (&ks, &cs)) in k.iter().zip(&self.c).enumerate() {
            let (lo, hi) = (self.start[s], self.start[s + 1]);
            let w = if damping { cs } else { ks };
            for a in lo..hi {
                for b in lo..hi {
                    m[(self.index[a], self.index[b])] += w * self.grad[a] * self.grad[b];
                }
            }
        }
    }

    /// Elastic energy summed over the springs: 1/2 k d^2 for a linear spring (k the given
    /// stiffnesses), sum over its pairs of 1/2 k_i max(0, d - e_i)^2 plus 1/2 k_r min(0, d + b)^2
    /// of its rear flanks for a mesh (`pairs`).
    pub fn energy(&self, k: &[f64], pairs: &[Slots], q: &[f64]) -> f64 {
        (0..self.len())
            .map(|s| {
                let d = self.deflection(s, q);
                if self.contact[s] {
                    let rear =
                        0.5 * self.rear_stiffness[s] * (d + self.backlash[s]).min(0.0).powi(2);
                    pairs[s]
                        .chunks_exact(2)
                        .filter(|p| p[0] > 0.0)
                        .map(|p| 0.5 * (p[0] * d - p[1]).max(0.0).powi(2) / p[0])
                        .sum::<f64>()
                        + rear
                } else {
                    0.5 * k[s] * d * d
                }
            })
            .sum()
    }
}

fn row<const N: usize>(spring: usize, idx: &[usize], grad: &[f64], c: f64) -> Row<N> {
    let mut r = Row {
        spring: byte(spring),
        index: [byte(idx[0]); N],
        grad: [0.0; N],
        c,
    };
    for (slot, &i) in r.index.iter_mut().zip(idx) {
        *slot = byte(i);
    }
    r.grad[..grad.len()].copy_from_slice(grad);
    r
}

#[cfg(test)]
mod tests {
    use super::super::buffers::{buf, Buf};
    use super::super::interface::{Inputs, ModelOptions};
    use super::super::model::Model;
    use super::*;
    use crate::description::{CrackLevel, GearboxDescription};
    use crate::stiffness::Fidelity;

    /// The linear springs one by one in the groups' order: what `add_forces` computes without
    /// the pairs.
    fn one_by_one(
        s: &Springs,
        (k, q, v): (&[f64; CAPACITY], &[f64; CAPACITY], &[f64; CAPACITY]),
        force: &mut [f64; CAPACITY],
        out: &mut [f64; CAPACITY],
    ) {
        for g in &s.ground {
            let (i, n) = (usize::from(g.index), usize::from(g.spring));
            let f = k[n] * q[i] + g.c * v[i];
            out[n] = f;
            force[i] -= f;
        }
        for r in &s.short {
            r.apply(k, q, v, force, out);
        }
        for r in &s.long {
            r.apply(k, q, v, force, out);
        }
    }

    /// Positions and speeds with every coordinate moved and moving, about `q0`.
    fn moved(q0: &[f64]) -> (Buf, Buf) {
        let (mut q, mut v) = (buf(), buf());
        for (i, &x) in q0.iter().enumerate() {
            q[i] = x + 1e-6 * (0.7 * i as f64).sin();
            v[i] = 1e-3 * (1.3 * i as f64).cos();
        }
        (q, v)
    }

    /// Both force buffers of `s` at (q, v), from `add_forces` and one by one, bit for bit.
    fn check_bits(s: &Springs, q: &[f64; CAPACITY], v: &[f64; CAPACITY]) {
        let mut k = buf();
        k[..s.len()].copy_from_slice(&s.k);
        let (mut f1, mut o1, mut f2, mut o2) = (buf(), buf(), buf(), buf());
        s.add_forces(&k, q, v, &mut f1, &mut o1);
        one_by_one(s, (&k, q, v), &mut f2, &mut o2);
        let bits = |b: &Buf| b.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&f1), bits(&f2), "generalised forces");
        assert_eq!(bits(&o1), bits(&o2), "spring forces");
    }

    /// The paper's gearbox runs its bearings as pairs (the x and y bearings of each stage's
    /// sun, ring and carrier; each planet's radial and tangential bearing, the first planet's
    /// at angle 0 with a zero on the carrier's other axis) and gets the forces of the springs
    /// one by one bit for bit, in both fidelities.
    #[test]
    fn the_paired_springs_give_the_forces_of_the_springs_one_by_one() {
        for fidelity in [Fidelity::Flexible, Fidelity::Rigid] {
            let options = ModelOptions {
                fidelity,
                ..ModelOptions::default()
            };
            let d = GearboxDescription::paper();
            let m = Model::new(&d, options, CrackLevel::HEALTHY).unwrap();
            let s = &m.rhs.asm.springs;
            assert_eq!(s.lanes.ground_pairs.len(), 6);
            assert_eq!(s.lanes.ground.len(), 2, "the rings' torsional supports");
            assert_eq!(s.lanes.pairs.len(), 7, "3 + 4 planets");
            assert_eq!(s.lanes.two.len(), 3, "the shafts");
            assert!(s.lanes.short.is_empty() && s.lanes.long.is_empty());
            let inputs = Inputs {
                input_speed: 60.0 * std::f64::consts::PI,
                input_torque: 0.0,
                load_torque: 100.0,
                input_torque_slope: 0.0,
                load_torque_slope: 0.0,
            };
            let (q, v) = moved(&m.initial_state(&inputs).q);
            check_bits(s, &q, &v);
        }
    }

    /// Where pairing would change the order in which a coordinate sums its springs' forces,
    /// the springs stay one by one.
    #[test]
    fn pairs_that_would_reorder_a_sum_are_not_made() {
        let name = SpringName::InputShaft;
        let mut s = Springs::new();
        // Spring 0 acts on coordinate 5 before springs 1 and 2, which would pair (first
        // entries on 0 and 1, both on 5 and 6) but then act on 5 before it.
        s.push(name, &[(3, 1.0), (5, 0.5), (6, -0.25)], 1e6, 10.0);
        s.push(name, &[(0, 1.0), (5, -0.3), (6, 0.7)], 2e6, 20.0);
        s.push(name, &[(1, 1.0), (5, 0.9), (6, -0.1)], 3e6, 30.0);
        s.finish();
        assert!(s.lanes.pairs.is_empty());
        assert_eq!(s.lanes.short.len(), 3);
        let (q, v) = moved(&[0.0; 8]);
        check_bits(&s, &q, &v);
        // Without spring 0 they pair.
        let mut t = Springs::new();
        t.push(name, &[(0, 1.0), (5, -0.3), (6, 0.7)], 2e6, 20.0);
        t.push(name, &[(1, 1.0), (5, 0.9), (6, -0.1)], 3e6, 30.0);
        t.finish();
        assert_eq!(t.lanes.pairs.len(), 1);
        check_bits(&t, &q, &v);
    }
}
