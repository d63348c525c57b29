//! The right-hand side of the equations of motion, evaluated in preallocated scratch space:
//! springs (meshes refreshed from the tables), rotating-frame terms, drive and brake torques,
//! then a = M^-1 F with the inverse precomputed once (sparse rows).

use super::assembly::Assembly;
use super::buffers::{at, buf, slot_buf, Buf, SlotBuf, Slots, CAPACITY};
use super::error::ModelError;
use super::interface::{Drive, Inputs, LoadConvention};
use super::mesh_lookup::MeshLookup;
use super::modal_damping::ModalDampers;
use super::ports::Exchange;
use super::sparse_rows::SparseRows;
use crate::cholesky::CholeskyFactor;
use crate::stiffness::contact::StageContact;
use crate::stiffness::StageTables;
use nalgebra::DMatrix;

/// Scratch of the stepping loop: the state being stepped and one evaluation's results, in
/// fixed-length buffers (entries past the model's size stay 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Scratch {
    pub q: Buf,
    pub v: Buf,
    pub a: Buf,
    /// Current spring stiffnesses (constants, and each mesh's touching pairs, refreshed every
    /// evaluation).
    pub k: Buf,
    pub force: Buf,
    pub spring_force: Buf,
    /// Each planet run's mesh deflections and rates (`MeshLookup::add_forces`).
    pub lanes: Buf,
    /// Each mesh's tooth pairs at the evaluated positions.
    pub pairs: SlotBuf,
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

    /// The buffers borrowed one by one (`Buffers`).
    pub fn buffers(&mut self) -> Buffers<'_> {
        Buffers {
            q: &mut self.q,
            v: &mut self.v,
            a: &mut self.a,
            k: &mut self.k,
            force: &mut self.force,
            spring_force: &mut self.spring_force,
            lanes: &mut self.lanes,
            pairs: &mut self.pairs,
        }
    }
}

/// The scratch's buffers as separate references, passed by value to an evaluation (and on to
/// `forces` one by one): the stepping loop then keeps each buffer's address across the
/// evaluations, and the compiler knows the buffers are distinct. Through `&mut Scratch` it
/// reloaded the addresses after every evaluation and re-checked their overlap before the
/// substep's Verlet pass, 28 instructions per substep (callgrind, docs/performance.md).
#[derive(Debug)]
pub struct Buffers<'a> {
    pub q: &'a mut [f64; CAPACITY],
    pub v: &'a mut [f64; CAPACITY],
    pub a: &'a mut [f64; CAPACITY],
    pub k: &'a mut [f64; CAPACITY],
    pub force: &'a mut [f64; CAPACITY],
    pub spring_force: &'a mut [f64; CAPACITY],
    pub lanes: &'a mut [f64; CAPACITY],
    pub pairs: &'a mut [Slots; CAPACITY],
}

impl Buffers<'_> {
    /// The same buffers for one more call.
    #[inline(always)]
    pub fn reborrow(&mut self) -> Buffers<'_> {
        Buffers {
            q: self.q,
            v: self.v,
            a: self.a,
            k: self.k,
            force: self.force,
            spring_force: self.spring_force,
            lanes: self.lanes,
            pairs: self.pairs,
        }
    }
}

/// The state-independent part of a model and the evaluation of its right-hand side.
#[derive(Debug, Clone)]
pub struct RightHandSide {
    pub asm: Assembly,
    pub tables: Vec<StageTables>,
    /// Each stage's tooth pairs with their separations (the mesh curves are built from them).
    pub contacts: Vec<StageContact>,
    /// Inverse mass matrix; the prescribed drive's row is empty (it does not accelerate).
    pub minv: SparseRows,
    pub drive: Drive,
    pub load: LoadConvention,
    /// Use each mesh's cycle-mean stiffness instead of the tables (energy checks, modes).
    pub mean_mesh: bool,
    /// The mesh curves in the stepping loop's layout (rebuild after changing a curve).
    pub lookup: MeshLookup,
    /// The modal damping of the elastic modes (`modal_damping`).
    pub modal: ModalDampers,
}

impl RightHandSide {
    /// Precomputes M^-1 over the free coordinates (the prescribed drive's row and column stay
    /// empty) and the mesh lookup.
    pub fn new(
        asm: Assembly,
        (tables, contacts): (Vec<StageTables>, Vec<StageContact>),
        (drive, load): (Drive, LoadConvention),
        modal: ModalDampers,
    ) -> Result<Self, ModelError> {
        let free = asm.free();
        let mf = asm.mass.select_rows(&free).select_columns(&free);
        let inv = CholeskyFactor::new(&mf, "mass matrix")?.inverse();
        let n = asm.layout.len;
        let mut full = DMatrix::<f64>::zeros(n, n);
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                full[(i, j)] = inv[(a, b)];
            }
        }
        Ok(RightHandSide {
            minv: SparseRows::from_dense(&full),
            lookup: MeshLookup::new(&asm.meshes, &asm.springs),
            asm,
            tables,
            contacts,
            drive,
            load,
            mean_mesh: false,
            modal,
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
            lanes: buf(),
            pairs: slot_buf(),
        }
    }

    /// Each spring's stiffness constant and each mesh's pairs at the angles `q`.
    pub fn pairs(&self, q: &[f64]) -> (Vec<f64>, Vec<Slots>) {
        let mut s = self.new_scratch();
        s.q[..q.len()].copy_from_slice(q);
        self.update_meshes(&s.q, &mut s.pairs);
        let n = self.asm.springs.len();
        (s.k[..n].to_vec(), s.pairs[..n].to_vec())
    }

    /// Refreshes the meshes' pairs in `pairs` for the angles in `q` (`MeshLookup::update`);
    /// with `mean_mesh`, one pair of the mean stiffness without separation.
    pub fn update_meshes(&self, q: &[f64; CAPACITY], pairs: &mut [Slots; CAPACITY]) {
        self.lookup.update(q, self.mean_mesh, pairs);
    }

    /// Generalised forces at (q, v) into `force` (springs, meshes, rotating frame, the drive and
    /// load torques of `inputs` about the step's `exchange` speeds, `ports`), each spring's
    /// force into `spring_force`; with `RECORD` each mesh's stiffness of what touches into `k`
    /// (the outputs read it after the step's last evaluation); `lanes` is the meshes' scratch.
    #[inline]
    pub fn forces<const RECORD: bool>(
        &self,
        (inputs, exchange): (&Inputs, &Exchange),
        (q, v): (&[f64; CAPACITY], &[f64; CAPACITY]),
        k: &mut [f64; CAPACITY],
        force: &mut [f64; CAPACITY],
        (spring_force, lanes): (&mut [f64; CAPACITY], &mut [f64; CAPACITY]),
    ) {
        force[..self.asm.layout.len].fill(0.0);
        self.lookup
            .add_forces::<RECORD>((q, v), self.mean_mesh, (force, k), (spring_force, lanes));
        self.asm.springs.add_forces(k, q, v, force, spring_force);
        self.modal.add_forces(v, force);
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

    /// Accelerations at (b.q, b.v) into `b.a` (`RECORD` as in `forces`).
    #[inline]
    pub fn accelerations<const RECORD: bool>(
        &self,
        inputs: &Inputs,
        exchange: &Exchange,
        b: Buffers<'_>,
    ) {
        self.forces::<RECORD>(
            (inputs, exchange),
            (b.q, b.v),
            b.k,
            b.force,
            (b.spring_force, b.lanes),
        );
        self.minv.mul(b.force, b.a);
    }

    /// Accelerations at (q, v) into `a`, through a fresh scratch (not for the stepping loop).
    pub fn accelerations_of(&self, inputs: &Inputs, q: &[f64], v: &[f64], a: &mut [f64]) {
        let mut s = self.new_scratch();
        s.load(q, v, a);
        let exchange = Exchange::of(&self.asm.layout, v);
        self.accelerations::<true>(inputs, &exchange, s.buffers());
        a.copy_from_slice(&s.a[..a.len()]);
    }
}
