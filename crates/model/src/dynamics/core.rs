//! The right-hand side of the equations of motion, evaluated in preallocated scratch space:
//! springs (meshes refreshed from the tables), rotating-frame terms, drive and brake torques,
//! then a = M^-1 F with the inverse precomputed once (sparse rows).

use super::assembly::Assembly;
use super::hot::HotMeshes;
use super::ports::{Exchange, LoadConvention};
use super::springs::byte;
use super::{Drive, Inputs};
use crate::stiffness::StageTables;
use nalgebra::DMatrix;

/// Capacity of the stepping buffers (coordinates and springs). Buffers of this fixed power-of-two
/// length indexed with `i & MASK` need no bounds checks in the hot loop (about a quarter of its
/// instructions otherwise), without unsafe code. `Model::new` refuses larger models.
pub const CAPACITY: usize = 256;
const MASK: usize = CAPACITY - 1;

/// A fixed-length buffer of the stepping loop.
pub type Buf = Box<[f64; CAPACITY]>;

pub fn buf() -> Buf {
    Box::new([0.0; CAPACITY])
}

/// `i` wrapped into the buffers (a no-op for valid indices; lets the compiler drop the checks).
#[inline(always)]
pub fn at(i: usize) -> usize {
    i & MASK
}

/// A sparse matrix by rows (the inverse mass matrix).
#[derive(Debug, Clone, PartialEq)]
pub struct SparseRows {
    /// The other rows, compressed: row number, then entries start[r]..start[r + 1].
    pub rows: Vec<usize>,
    pub start: Vec<usize>,
    pub index: Vec<usize>,
    pub value: Vec<f64>,
    /// Dense symmetric blocks (the carrier-planet couplings): indices, then values row by row.
    pub blocks: Vec<(Vec<usize>, Vec<f64>)>,
    /// Rows with a single diagonal entry (most of them: M is diagonal but for the carrier-planet
    /// couplings), laid out by row and 0 in every other row (an empty row is the prescribed
    /// drive), so that their product is one pass the compiler vectorises; the other rows are
    /// overwritten after it.
    diagonal: Buf,
    /// Number of rows.
    len: usize,
    /// The blocks of up to `SMALL` rows (a carrier with up to 7 planets), padded to fixed size.
    small: Vec<SmallBlock>,
}

/// Largest dense block handled without the compressed rows (carrier and 15 planets).
const MAX_BLOCK: usize = 16;

/// Size of the padded small blocks.
const SMALL: usize = 8;

/// A dense symmetric block of n <= SMALL rows padded with zeros to SMALL x SMALL, so that its
/// product is fixed-length column updates the compiler vectorises (about a third of the
/// instructions of the general block loop, callgrind).
#[derive(Debug, Clone, PartialEq)]
struct SmallBlock {
    n: usize,
    index: [u8; SMALL],
    /// Column j (= row j, the block is symmetric), zero past n.
    columns: [[f64; SMALL]; SMALL],
}

impl SparseRows {
    /// Keeps the entries of `m` that are not negligible against the row's largest one.
    pub fn from_dense(m: &DMatrix<f64>) -> Self {
        let mut s = SparseRows {
            rows: vec![],
            start: vec![0],
            index: vec![],
            value: vec![],
            blocks: vec![],
            diagonal: buf(),
            len: m.nrows(),
            small: vec![],
        };
        for r in 0..m.nrows() {
            let big = (0..m.ncols()).map(|c| m[(r, c)].abs()).fold(0.0, f64::max);
            let kept: Vec<(usize, f64)> = (0..m.ncols())
                .map(|c| (c, m[(r, c)]))
                .filter(|&(_, x)| x != 0.0 && x.abs() > 1e-14 * big)
                .collect();
            match kept.as_slice() {
                [] => {}
                [(c, x)] if *c == r => s.diagonal[r] = *x,
                _ => {
                    s.rows.push(r);
                    for (c, x) in kept {
                        s.index.push(c);
                        s.value.push(x);
                    }
                    s.start.push(s.index.len());
                }
            }
        }
        s.gather_blocks(m);
        let (small, large): (Vec<_>, Vec<_>) = std::mem::take(&mut s.blocks)
            .into_iter()
            .partition(|(index, _)| index.len() <= SMALL);
        s.blocks = large;
        s.small = small
            .into_iter()
            .map(|(index, values)| {
                let n = index.len();
                let mut b = SmallBlock {
                    n,
                    index: [byte(index[0]); SMALL],
                    columns: [[0.0; SMALL]; SMALL],
                };
                for (j, &c) in index.iter().enumerate() {
                    b.index[j] = byte(c);
                    for r in 0..n {
                        b.columns[j][r] = values[r * n + j];
                    }
                }
                b
            })
            .collect();
        s
    }

    /// Moves groups of rows whose columns are exactly the group's own rows (a dense symmetric
    /// block) out of the compressed rows: their product then needs no index per entry.
    fn gather_blocks(&mut self, m: &DMatrix<f64>) {
        let cols = |n: usize| self.index[self.start[n]..self.start[n + 1]].to_vec();
        let mut blocks = Vec::new();
        let mut done = vec![false; self.rows.len()];
        for n in 0..self.rows.len() {
            let set = cols(n);
            if done[n] || set.len() > MAX_BLOCK {
                continue;
            }
            let members: Vec<usize> = (0..self.rows.len()).filter(|&k| cols(k) == set).collect();
            let rows: Vec<usize> = members.iter().map(|&k| self.rows[k]).collect();
            if rows != set {
                continue;
            }
            let values = rows
                .iter()
                .flat_map(|&r| set.iter().map(move |&c| m[(r, c)]))
                .collect();
            members.iter().for_each(|&k| done[k] = true);
            blocks.push((set, values));
        }
        // Rebuild the compressed rows from what is left.
        let (mut rows, mut start, mut index, mut value) = (vec![], vec![0], vec![], vec![]);
        for n in (0..self.rows.len()).filter(|&n| !done[n]) {
            rows.push(self.rows[n]);
            index.extend_from_slice(&self.index[self.start[n]..self.start[n + 1]]);
            value.extend_from_slice(&self.value[self.start[n]..self.start[n + 1]]);
            start.push(index.len());
        }
        (self.rows, self.start, self.index, self.value) = (rows, start, index, value);
        self.blocks = blocks;
    }

    #[inline]
    pub fn mul(&self, x: &[f64; CAPACITY], y: &mut [f64; CAPACITY]) {
        // Diagonal rows (and 0 for the empty ones) in one pass over all rows.
        let n = self.len.min(CAPACITY);
        for ((yi, xi), di) in y[..n].iter_mut().zip(&x[..n]).zip(&self.diagonal[..n]) {
            *yi = di * xi;
        }
        for (n, &r) in self.rows.iter().enumerate() {
            let (lo, hi) = (self.start[n], self.start[n + 1]);
            y[at(r)] = self.index[lo..hi]
                .iter()
                .zip(&self.value[lo..hi])
                .map(|(&c, &v)| v * x[at(c)])
                .sum();
        }
        for b in &self.small {
            let mut acc = [0.0; SMALL];
            for (column, &c) in b.columns.iter().zip(&b.index).take(b.n) {
                let xc = x[usize::from(c)];
                for (a, v) in acc.iter_mut().zip(column) {
                    *a += v * xc;
                }
            }
            for (a, &r) in acc.iter().zip(&b.index).take(b.n) {
                y[usize::from(r)] = *a;
            }
        }
        for (index, values) in &self.blocks {
            let b = index.len();
            let mut local = [0.0; MAX_BLOCK];
            for (l, &c) in local.iter_mut().zip(index) {
                *l = x[at(c)];
            }
            for (row, &r) in values.chunks_exact(b).zip(index) {
                y[at(r)] = row.iter().zip(&local[..b]).map(|(v, l)| v * l).sum();
            }
        }
    }
}

/// Scratch of the stepping loop: the state being stepped and one evaluation's results, in
/// fixed-length buffers (entries past the model's size stay 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Scratch {
    pub q: Buf,
    pub v: Buf,
    pub a: Buf,
    /// Current spring stiffnesses (constants, and the meshes refreshed every evaluation).
    pub k: Buf,
    pub force: Buf,
    pub spring_force: Buf,
}

impl Scratch {
    /// Copies (q, v, a) in.
    pub fn load(&mut self, q: &[f64], v: &[f64], a: &[f64]) {
        self.q[..q.len()].copy_from_slice(q);
        self.v[..v.len()].copy_from_slice(v);
        self.a[..a.len()].copy_from_slice(a);
    }

    /// Copies (q, v, a) out.
    pub fn store(&self, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.q[..q.len()]);
        v.copy_from_slice(&self.v[..v.len()]);
        a.copy_from_slice(&self.a[..a.len()]);
    }
}

/// The state-independent part of a model.
#[derive(Debug, Clone)]
pub struct Core {
    pub asm: Assembly,
    pub tables: Vec<StageTables>,
    /// Inverse mass matrix; the prescribed drive's row is empty (it does not accelerate).
    pub minv: SparseRows,
    pub drive: Drive,
    pub load: LoadConvention,
    /// Use each mesh's cycle-mean stiffness instead of the tables (energy checks, modes).
    pub mean_mesh: bool,
    /// The mesh curves in the stepping loop's layout (rebuild after changing a curve).
    pub hot: HotMeshes,
}

impl Core {
    pub fn new(
        asm: Assembly,
        tables: Vec<StageTables>,
        drive: Drive,
        load: LoadConvention,
    ) -> Result<Self, String> {
        let free = asm.free();
        let mf = asm.mass.select_rows(&free).select_columns(&free);
        let inv = mf
            .cholesky()
            .ok_or("the mass matrix is not positive definite")?
            .inverse();
        let n = asm.layout.len;
        let mut full = DMatrix::<f64>::zeros(n, n);
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                full[(i, j)] = inv[(a, b)];
            }
        }
        Ok(Core {
            minv: SparseRows::from_dense(&full),
            hot: HotMeshes::new(&asm.meshes),
            asm,
            tables,
            drive,
            load,
            mean_mesh: false,
        })
    }

    /// Scratch for this model (the constant stiffnesses filled in).
    pub fn new_scratch(&self) -> Scratch {
        let mut k = buf();
        k[..self.asm.springs.len()].copy_from_slice(&self.asm.springs.k);
        Scratch {
            q: buf(),
            v: buf(),
            a: buf(),
            k,
            force: buf(),
            spring_force: buf(),
        }
    }

    /// Stiffness of every spring at the angles `q` (constants, meshes from their curves).
    pub fn stiffnesses(&self, q: &[f64]) -> Vec<f64> {
        let mut s = self.new_scratch();
        s.q[..q.len()].copy_from_slice(q);
        self.update_meshes(&s.q, &s.v, 0.0, &mut s.k);
        s.k[..self.asm.springs.len()].to_vec()
    }

    /// Refreshes the mesh stiffnesses in `k` for the angles in `q` (averaged over `window`
    /// seconds at the speeds `v`, see `HotMeshes::update`).
    #[inline]
    pub fn update_meshes(
        &self,
        q: &[f64; CAPACITY],
        v: &[f64; CAPACITY],
        window: f64,
        k: &mut [f64; CAPACITY],
    ) {
        if self.mean_mesh {
            for m in &self.asm.meshes {
                k[at(m.spring)] = m.mean_stiffness;
            }
        } else {
            self.hot.update(q, v, window, k);
        }
    }

    /// Generalised forces at (s.q, s.v) into `s.force` (springs, rotating frame, torques), the
    /// mesh stiffnesses averaged over the substep of `window` seconds the evaluation stands for
    /// (0: read at the point; `HotMeshes::update`).
    #[inline]
    pub fn forces(&self, inputs: &Inputs, exchange: &Exchange, window: f64, s: &mut Scratch) {
        let Scratch {
            q,
            v,
            k,
            force,
            spring_force,
            ..
        } = s;
        let (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]) = (q, v);
        self.update_meshes(q, v, window, k);
        force[..self.asm.layout.len].fill(0.0);
        self.asm.springs.add_forces(k, q, v, force, spring_force);
        let f = force;
        // Rotating carrier frame at the actual carrier speed w (docs/dynamics.md): Coriolis
        // 2 m w (v_y, -v_x), centrifugal m w^2 (x + r, y); for a planet the carrier feels the
        // reaction -2 m r_c w zeta' of the Coriolis force on its radial motion.
        for fr in &self.asm.frames {
            let w = v[at(fr.carrier)];
            let w2 = w * w;
            let mut carrier_torque = 0.0;
            for b in &fr.bodies {
                let (x, y) = (at(b.x), at(b.y));
                let (vx, vy) = (v[x], v[y]);
                f[x] += b.mass * (2.0 * w * vy + w2 * (q[x] + b.radius));
                f[y] += b.mass * (-2.0 * w * vx + w2 * q[y]);
                carrier_torque -= 2.0 * b.mass * b.radius * w * vx;
            }
            f[at(fr.carrier)] += carrier_torque;
        }
        let l = &self.asm.layout;
        if self.drive == Drive::Torque {
            let w = v[at(l.drive)];
            f[at(l.drive)] += inputs.drive_torque_at(w, exchange);
        }
        let w = v[at(l.load)];
        f[at(l.load)] += self
            .load
            .on_load_rotor(inputs.load_torque_at(w, exchange), w);
    }

    /// Accelerations at (s.q, s.v) into `s.a` (`window` as in `forces`).
    #[inline]
    pub fn accelerations(
        &self,
        inputs: &Inputs,
        exchange: &Exchange,
        window: f64,
        s: &mut Scratch,
    ) {
        self.forces(inputs, exchange, window, s);
        self.minv.mul(&s.force, &mut s.a);
    }

    /// Accelerations at (q, v) into `a`, stiffnesses at the point, through a fresh scratch (not
    /// for the stepping loop).
    pub fn accelerations_of(&self, inputs: &Inputs, q: &[f64], v: &[f64], a: &mut [f64]) {
        let mut s = self.new_scratch();
        s.load(q, v, a);
        let exchange = Exchange::of(&self.asm.layout, v);
        self.accelerations(inputs, &exchange, 0.0, &mut s);
        a.copy_from_slice(&s.a[..a.len()]);
    }
}
