//! The model: built from a description (`Model::new`), then changed (crack, internal step),
//! queried (geometry, bodies, layout, step figures, energy, linearised matrices) and stepped
//! (`initial.rs`, `stepping.rs`).

use super::assembly::Assembly;
use super::bodies::StageBodies;
use super::buffers::CAPACITY;
use super::error::ModelError;
use super::interface::{Energy, MeshSpring, ModelOptions, Outputs, State};
use super::layout::Layout;
use super::linearised::{linearise, Linearised};
use super::mesh_lookup::MeshLookup;
use super::meshes::Mesh;
use super::modal_damping::{DampedMode, ModalDampers};
use super::right_hand_side::{RightHandSide, Scratch};
use super::stability::{self, StepLimit};
use crate::description::{CrackLevel, GearboxDescription};
use crate::geometry::{stage_geometry, StageGeometry};
use crate::sensors::{DecimatorState, Design, FilterBank, HistoryError, HousingSensor};
use crate::stiffness::contact::stage_contact;
use crate::stiffness::{cracked_table, mean_mesh_stiffness, stage_tables, Fidelity};

/// The linearised model at rest with every mesh at its maximum stiffness: the stiffest the
/// model gets, so its step limit holds at every mesh position. Its damping includes the modal
/// dampers.
fn stiffest(rhs: &RightHandSide) -> Linearised {
    let asm = &rhs.asm;
    let mut k = asm.springs.k.clone();
    for m in &asm.meshes {
        k[m.spring] = m.max_stiffness;
    }
    let mut lin = linearise(asm, &k, &vec![0.0; asm.layout.stages.len()]);
    rhs.modal.add_to_matrix(&lin.free, &mut lin.damping);
    lin
}

/// The sun's foundation (and body) share of the strain energy of each sun-planet mesh of a
/// flexible stage: 1 - k_flexible / k_rigid of the healthy mean mesh stiffnesses, the rigid
/// fidelity's tables being the flexible ones without the sun's compliances in series
/// (`stiffness/tables.rs`). Written into `asm.flexible_share`.
fn sun_foundation_shares(
    desc: &GearboxDescription,
    geometry: &[StageGeometry],
    asm: &mut Assembly,
) -> Result<(), ModelError> {
    for (i, g) in geometry.iter().enumerate() {
        if desc.stages[i].flexible.is_none() {
            continue;
        }
        let rigid = stage_tables(desc, i, g, Fidelity::Rigid, CrackLevel::HEALTHY)?;
        let k_rigid = mean_mesh_stiffness(&rigid.sun_planet);
        for m in asm.meshes.iter().filter(|m| m.stage == i && !m.ring) {
            asm.flexible_share[m.spring] = (1.0 - m.mean_stiffness / k_rigid).max(0.0);
        }
    }
    Ok(())
}

/// A built model: geometry, tables, matrices and scratch space.
#[derive(Debug, Clone)]
pub struct Model {
    desc: GearboxDescription,
    pub(super) options: ModelOptions,
    crack: CrackLevel,
    geometry: Vec<StageGeometry>,
    pub(super) rhs: RightHandSide,
    pub(super) scratch: Scratch,
    /// The state at the start of the step being taken: restored when the step diverges, and
    /// its speeds give the step-mean accelerations.
    pub(super) saved: SavedState,
    /// The step figures from the stiffest linearised model (`stability::step_limit`).
    limits: StepLimit,
    /// Largest internal step, s: `limits.h_max` unless overridden (`set_internal_step`).
    pub(super) h_max: f64,
    /// The anti-alias filter of the carrier accelerations and the housing sensor.
    pub(super) sensors: FilterBank,
}

/// A copy of the state's vectors (positions, speeds, accelerations), preallocated.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SavedState {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
}

impl SavedState {
    fn new(n: usize) -> Self {
        SavedState {
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }

    /// Copies the state's vectors in.
    pub fn save(&mut self, state: &State) {
        self.q.copy_from_slice(&state.q);
        self.v.copy_from_slice(&state.v);
        self.a.copy_from_slice(&state.a);
    }

    /// Copies them back into `state`.
    pub fn restore(&self, state: &mut State) {
        state.q.copy_from_slice(&self.q);
        state.v.copy_from_slice(&self.v);
        state.a.copy_from_slice(&self.a);
    }
}

impl Model {
    /// Builds the model of `desc` with `options` and `crack`: geometry and stiffness tables per
    /// stage, the assembly, M^-1 and the mesh lookup, then the internal step from the stability
    /// limit. Refuses an invalid description or crack, a model larger than the stepping buffers,
    /// a body without positive mass or inertia, and a model with no stable explicit step.
    pub fn new(
        desc: &GearboxDescription,
        options: ModelOptions,
        crack: CrackLevel,
    ) -> Result<Self, ModelError> {
        desc.validate()?;
        crack.validate(desc.stages[desc.crack.stage].face_width)?;
        let geometry = (0..desc.stages.len())
            .map(|i| stage_geometry(desc, i))
            .collect::<Result<Vec<_>, _>>()?;
        let tables = geometry
            .iter()
            .enumerate()
            .map(|(i, g)| stage_tables(desc, i, g, options.fidelity, crack))
            .collect::<Result<Vec<_>, _>>()?;
        let contacts: Vec<_> = (0..desc.stages.len())
            .map(|i| stage_contact(desc, i, &geometry[i], &tables[i]))
            .collect();
        let mut asm = Assembly::new(desc, options, &geometry, (&tables, &contacts));
        if asm.layout.len > CAPACITY || asm.springs.len() > CAPACITY {
            return Err(ModelError::TooLarge {
                coordinates: asm.layout.len,
                springs: asm.springs.len(),
                capacity: CAPACITY,
            });
        }
        for (i, b) in asm.bodies.iter().enumerate() {
            b.check(i)?;
        }
        let flexible = options.fidelity == Fidelity::Flexible;
        if flexible {
            sun_foundation_shares(desc, &geometry, &mut asm)?;
        }
        let modal = ModalDampers::new(&asm, &desc.damping.modal, flexible)?;
        let rhs = RightHandSide::new(
            asm,
            (tables, contacts),
            (options.drive, options.load),
            modal,
        )?;
        let limits = stability::step_limit(&stiffest(&rhs))?;
        let scratch = rhs.new_scratch();
        let n = rhs.asm.layout.len;
        let asm = &rhs.asm;
        let carriers = asm.layout.stages.iter().map(|st| st.carrier()[2]);
        // A housing sensor on each stage's ring (every ring is supported by the housing), at
        // angle 0 until moved: each planet's ring mesh (assembled in planet order) and the
        // planet's place on its carrier.
        let housing = asm
            .layout
            .stages
            .iter()
            .enumerate()
            .map(|(s, st)| HousingSensor {
                carrier: st.carrier()[2],
                planets: asm
                    .meshes
                    .iter()
                    .filter(|m| m.stage == s && m.ring)
                    .zip(&geometry[s].planet_angles)
                    .map(|(m, psi)| (m.spring, 0.5 * psi.cos(), 0.5 * psi.sin()))
                    .collect(),
                angle: 0.0,
            })
            .collect();
        let sensors = FilterBank::new(carriers.collect(), housing);
        Ok(Model {
            desc: desc.clone(),
            options,
            crack,
            geometry,
            rhs,
            scratch,
            saved: SavedState::new(n),
            limits,
            h_max: limits.h_max,
            sensors,
        })
    }

    pub fn description(&self) -> &GearboxDescription {
        &self.desc
    }

    pub fn options(&self) -> ModelOptions {
        self.options
    }

    pub fn crack(&self) -> CrackLevel {
        self.crack
    }

    /// Changes the crack from the next step on: rebuilds the cracked-tooth table and re-tabulates
    /// the cracked stage's sun curves where a cracked pair reaches (`Mesh::retabulate_cracked`),
    /// which gives exactly the model built with that crack.
    pub fn set_crack(&mut self, crack: CrackLevel) -> Result<(), ModelError> {
        crack.validate(self.desc.stages[self.desc.crack.stage].face_width)?;
        let s = self.desc.crack.stage;
        let table = cracked_table(&self.desc, &self.geometry[s], self.options.fidelity, crack)?;
        let rhs = &mut self.rhs;
        let contact = &mut rhs.contacts[s];
        let was = (
            contact.sun_planet_cracked.start,
            contact.sun_planet_cracked.end(),
        );
        contact.set_cracked(&table, &self.geometry[s]);
        rhs.tables[s].sun_planet_cracked = table;
        let meshes = &mut rhs.asm.meshes;
        let changed = Mesh::retabulate_cracked(meshes, &rhs.contacts[s], s, was);
        // The lookup shares equal curves: refreshed in place only where no other mesh's curve
        // has the cracked curve's length (so none can share its records, before or after).
        let cracked = |m: &Mesh| m.stage == s && !m.ring;
        match meshes.iter().position(cracked) {
            Some(first)
                if !meshes.iter().any(|m| {
                    !cracked(m) && m.curve.samples.len() == meshes[first].curve.samples.len()
                }) =>
            {
                rhs.lookup
                    .refresh_curve(first, &meshes[first].curve, &changed)
            }
            _ => rhs.lookup = MeshLookup::new(meshes, &rhs.asm.springs),
        }
        self.crack = crack;
        Ok(())
    }

    /// Each stage's tooth pairs with their separations, as the meshes use them.
    pub fn contacts(&self) -> &[crate::stiffness::contact::StageContact] {
        &self.rhs.contacts
    }

    /// Geometry of each stage, as used by the model.
    pub fn geometry(&self) -> &[StageGeometry] {
        &self.geometry
    }

    /// Masses, inertias and radii of each stage's bodies, as used by the model.
    pub fn bodies(&self) -> &[StageBodies] {
        &self.rhs.asm.bodies
    }

    /// Where each coordinate sits in `State::q`.
    pub fn layout(&self) -> &Layout {
        &self.rhs.asm.layout
    }

    /// Highest natural frequency of the linearised model at maximum mesh stiffness, Hz.
    pub fn highest_natural_frequency_hz(&self) -> f64 {
        self.limits.omega_max / (2.0 * std::f64::consts::PI)
    }

    /// Stability limit of the internal step, s: the largest substep for which the stepping
    /// scheme is stable on the stiffest linearised model (`STEP_SAFETY`).
    pub fn stability_limit(&self) -> f64 {
        self.limits.h_limit
    }

    /// Largest internal step, s (each communication step is cut into equal substeps no longer
    /// than this).
    /// The anti-alias filter's design for the last step's substep count (None before the first
    /// step).
    pub fn antialias_design(&self) -> Option<&Design> {
        self.sensors.design()
    }

    /// Places the housing sensor on the ring of stage `stage` (0: stage 1) at `angle` rad (from
    /// the x axis the planet angles are measured from); a stage the model lacks is ignored. Its
    /// filtered history is kept: call before the first step.
    pub fn set_housing_sensor_angle(&mut self, stage: usize, angle: f64) {
        if let Some(h) = self.sensors.housing_mut(stage) {
            h.angle = angle;
        }
    }

    /// Checks that a filter history (from a saved state) is one this model's filter takes.
    pub fn check_sensor_state(&self, st: &DecimatorState) -> Result<(), HistoryError> {
        self.sensors.check(st)
    }

    pub fn internal_step(&self) -> f64 {
        self.h_max
    }

    /// Overrides the largest internal step (convergence studies; a step beyond the stability
    /// limit 2 / omega_max makes the integration diverge, which `advance` reports).
    pub fn set_internal_step(&mut self, h: f64) -> Result<(), ModelError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(ModelError::BadInternalStep { step: h });
        }
        self.h_max = h;
        Ok(())
    }

    /// With `true`, every mesh keeps its cycle-mean stiffness (a time-invariant model: energy
    /// checks and comparison with the modal analysis).
    pub fn set_mean_mesh_stiffness(&mut self, on: bool) {
        self.rhs.mean_mesh = on;
    }

    /// The linearised model at the given input speed (rad/s), meshes at their mean stiffness;
    /// its damping is the element dampers' plus the modal dampers'.
    pub fn linearised(&self, input_speed: f64) -> Linearised {
        let mut k = self.rhs.asm.springs.k.clone();
        for m in &self.rhs.asm.meshes {
            k[m.spring] = m.mean_stiffness;
        }
        let mut lin = linearise(&self.rhs.asm, &k, &self.carrier_speeds(input_speed));
        self.rhs.modal.add_to_matrix(&lin.free, &mut lin.damping);
        lin
    }

    /// Every mesh as the linearised model sees it (stage, kind, phase offset, mean stiffness,
    /// gradient), in the order of the springs.
    pub fn mesh_springs(&self) -> Vec<MeshSpring> {
        let s = &self.rhs.asm.springs;
        self.rhs
            .asm
            .meshes
            .iter()
            .map(|m| {
                let (lo, hi) = (s.start[m.spring], s.start[m.spring + 1]);
                MeshSpring {
                    stage: m.stage,
                    ring: m.ring,
                    offset: m.offset,
                    mean_stiffness: m.mean_stiffness,
                    gradient: s.index[lo..hi]
                        .iter()
                        .copied()
                        .zip(s.grad[lo..hi].iter().copied())
                        .collect(),
                }
            })
            .collect()
    }

    /// The elastic modes of the held gearbox below the modal-damping band, with the damping
    /// ratio of the element dampers, the elastic bodies' strain-energy share and the ratio the
    /// modal damping adds (`damping.modal`).
    pub fn modal_damping(&self) -> &[DampedMode] {
        &self.rhs.modal.modes
    }

    /// Carrier speed of each stage for the given input speed (rigid kinematics), rad/s.
    pub fn carrier_speeds(&self, input_speed: f64) -> Vec<f64> {
        let mut w = input_speed;
        self.rhs
            .asm
            .bodies
            .iter()
            .map(|b| {
                w *= b.carrier_over_sun();
                w
            })
            .collect()
    }

    /// Overall speed ratio output / input (rigid kinematics).
    pub fn speed_ratio(&self) -> f64 {
        self.carrier_speeds(1.0).last().copied().unwrap_or(1.0)
    }

    /// Kinetic energy (the exact rotating-frame expression, docs/dynamics.md) and elastic energy
    /// at the current mesh stiffnesses.
    pub fn energy(&self, state: &State) -> Energy {
        let (q, v) = (&state.q, &state.v);
        let asm = &self.rhs.asm;
        let mut kinetic = 0.0;
        for (i, row) in asm.mass.row_iter().enumerate() {
            // Rotations and the carrier-planet couplings; translations are done below.
            if asm
                .frames
                .iter()
                .any(|f| f.bodies.iter().any(|b| b.x == i || b.y == i))
            {
                continue;
            }
            if Some(i) == asm.prescribed {
                continue;
            }
            kinetic += 0.5 * row[i] * v[i] * v[i];
        }
        for fr in &asm.frames {
            let w = v[fr.carrier];
            for b in &fr.bodies {
                let vx = v[b.x] - w * q[b.y];
                let vy = v[b.y] + w * (b.radius + q[b.x]);
                // The constant part m w^2 r_c^2 / 2 is already in M[theta_c, theta_c].
                kinetic += 0.5 * b.mass * (vx * vx + vy * vy - (w * b.radius).powi(2));
            }
        }
        let (k, pairs) = self.rhs.pairs(q);
        Energy {
            kinetic,
            elastic: asm.springs.energy(&k, &pairs, q),
        }
    }

    /// Power, W, that the rotating-frame terms the equations of motion leave out feed into the
    /// exact energy of `energy` (docs/dynamics.md, "Kinetic energy and mass matrix"): for a
    /// body of mass m translating by (x, y) in the frame of a carrier turning at w, pin radius R
    /// (0 for a central member), the exact Lagrange equations minus the model's leave
    /// N_x = -m w' y, N_y = m w' x and, on the carrier,
    /// N_c = m [x y'' - y x'' + w' (x^2 + y^2 + 2 R x) + 2 w (x x' + y y')],
    /// so along the model's motion dE/dt = sum (x' N_x + y' N_y + w N_c) with no damping and no
    /// external torque. Read from the state's q, v and a (the accelerations of its last step):
    /// the energy tests integrate it to separate this modelling choice from the scheme's error.
    pub fn neglected_frame_power(&self, state: &State) -> f64 {
        let (q, v, a) = (&state.q, &state.v, &state.a);
        let mut power = 0.0;
        for fr in &self.rhs.asm.frames {
            let (w, dw) = (v[fr.carrier], a[fr.carrier]);
            for b in &fr.bodies {
                let (x, y) = (q[b.x], q[b.y]);
                let (vx, vy) = (v[b.x], v[b.y]);
                let (ax, ay) = (a[b.x], a[b.y]);
                let on_carrier = x * ay - y * ax
                    + dw * (x * x + y * y + 2.0 * b.radius * x)
                    + 2.0 * w * (x * vx + y * vy);
                power += b.mass * (dw * (x * vy - y * vx) + w * on_carrier);
            }
        }
        power
    }

    /// Outputs sized for this model.
    pub fn new_outputs(&self) -> Outputs {
        let meshes = self.rhs.asm.meshes.len();
        Outputs {
            carrier_angular_acceleration: vec![0.0; self.desc.stages.len()],
            carrier_mean_angular_acceleration: vec![0.0; self.desc.stages.len()],
            carrier_antialiased_angular_acceleration: vec![0.0; self.desc.stages.len()],
            carrier_angle: vec![0.0; self.desc.stages.len()],
            housing_vibration: vec![0.0; self.desc.stages.len()],
            housing_vibration_instantaneous: vec![0.0; self.desc.stages.len()],
            mesh_force: vec![0.0; meshes],
            mesh_stiffness: vec![0.0; meshes],
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::meshes::MeshCurve;
    use super::*;

    /// Every number of a curve, as bits.
    fn bits(c: &MeshCurve) -> Vec<u64> {
        let values = c.samples.iter().flatten().chain(std::iter::once(&c.cycles));
        values.map(|v| v.to_bits()).collect()
    }

    /// A crack changed up and down leaves the tables, the contact, every mesh curve and the
    /// stepping loop's lookup exactly as a model built with the last crack has them, also
    /// where the cracked pair is out of reach and touches nothing (which the outputs of a run
    /// cannot show): the paper's gearbox, and rigid with the crack on a stage-2 sun tooth
    /// (4 planets, Zs = 28: a curve of 84 mesh cycles).
    #[test]
    fn set_crack_gives_the_tables_and_curves_of_the_built_model() {
        let paper = GearboxDescription::paper();
        let mut second = paper.clone();
        second.crack.stage = 1;
        second.crack.tooth = 5;
        let rigid = ModelOptions {
            fidelity: Fidelity::Rigid,
            ..ModelOptions::default()
        };
        check_crack_changes(&paper, ModelOptions::default());
        check_crack_changes(&second, rigid);
    }

    fn check_crack_changes(d: &GearboxDescription, options: ModelOptions) {
        let partial = CrackLevel {
            depth_fraction: 0.5,
            width: 5e-3,
            through: false,
        };
        let through = CrackLevel {
            depth_fraction: 0.8,
            width: 0.0,
            through: true,
        };
        let mut grown = Model::new(d, options, CrackLevel::HEALTHY).unwrap();
        for crack in [partial, through, CrackLevel::HEALTHY, through, partial] {
            grown.set_crack(crack).unwrap();
            let built = Model::new(d, options, crack).unwrap();
            let (g, b) = (&grown.rhs, &built.rhs);
            assert_eq!(g.tables, b.tables);
            assert_eq!(g.contacts, b.contacts);
            assert_eq!(g.asm.meshes.len(), b.asm.meshes.len());
            for (mg, mb) in g.asm.meshes.iter().zip(&b.asm.meshes) {
                assert!(bits(&mg.curve) == bits(&mb.curve), "mesh {}", mg.spring);
                assert_eq!(mg.max_stiffness.to_bits(), mb.max_stiffness.to_bits());
            }
            assert!(g.lookup == b.lookup, "the lookup after {crack:?}");
        }
        // The cracked stage's sun curves span lcm(Zs, 3) cycles (60 or 84), the others 3.
        let zs = f64::from(d.stages[d.crack.stage].sun_teeth);
        for m in &grown.rhs.asm.meshes {
            let cracked = m.stage == d.crack.stage && !m.ring;
            let lcm = if zs % 3.0 == 0.0 { zs } else { 3.0 * zs };
            let cycles = if cracked { lcm } else { 3.0 };
            assert_eq!(m.curve.cycles, cycles, "mesh {}", m.spring);
        }
    }
}
