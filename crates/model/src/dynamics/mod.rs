//! The lumped translational-rotational model of the whole gearbox, its stepping and outputs.
//!
//! API contract (used by `fmi`, the `gearbox` binary and the tests); the owner of this module
//! may add to it but keeps these signatures.
//!
//! Equations and choices: `docs/dynamics.md`. Where things are: `Model::initial_state` in
//! `initial.rs`, `Model::advance` and `Model::refresh` in `stepping.rs`, the springs, meshes,
//! mass matrix and rotating-frame data in `assembly.rs`, the right-hand side in `core.rs`, the
//! linearised matrices (modes, highest natural frequency) in `linear.rs`.

mod assembly;
mod bodies;
mod core;
mod hot;
mod initial;
mod layout;
pub mod linear;
mod meshes;
mod ports;
mod springs;
mod stepping;

pub use assembly::{default_carrier_pin, default_sun_hub_torsional};
pub use bodies::StageBodies;
pub use layout::{Layout, StageDofs};
pub use ports::{Exchange, LoadConvention, BRAKE_SMOOTHING_SPEED};

use crate::description::{CrackLevel, DescriptionError, GearboxDescription};
use crate::geometry::{stage_geometry, StageGeometry};
pub use crate::stiffness::Fidelity;
use crate::stiffness::{cracked_table, stage_tables};
use serde::{Deserialize, Serialize};

/// How the input shaft is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Drive {
    /// The drive end of the input shaft follows `Inputs::input_speed` (a stiff coupling), so
    /// the reaction torque is an output.
    Speed,
    /// The drive rotor is driven by `Inputs::input_torque`.
    Torque,
}

/// Fixed choices of a model instance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelOptions {
    pub fidelity: Fidelity,
    pub drive: Drive,
    /// How `Inputs::load_torque` acts on the load rotor.
    pub load: LoadConvention,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            fidelity: Fidelity::Flexible,
            drive: Drive::Speed,
            load: LoadConvention::Brake,
        }
    }
}

/// Inputs held constant over one communication step (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// rad/s, used in `Drive::Speed`.
    pub input_speed: f64,
    /// N.m, used in `Drive::Torque`.
    pub input_torque: f64,
    /// N.m, the load's torque against the rotation of the load rotor (`LoadConvention`).
    pub load_torque: f64,
    /// N.m.s/rad, d(input_torque)/dw of the drive at the drive rotor's speed, used in
    /// `Drive::Torque`: within a step the drive torque is input_torque + input_torque_slope
    /// (w - w_0), w_0 the speed at the start of the step (`ports`). 0: held.
    pub input_torque_slope: f64,
    /// N.m.s/rad, d(load_torque)/dw of the load at the load rotor's speed: within a step the
    /// load torque is load_torque + load_torque_slope (w - w_0). 0: held.
    pub load_torque_slope: f64,
}

/// Everything that evolves in time: plain data, so an FMU can copy and serialize it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub time: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    /// Angle of the prescribed drive end (Drive::Speed), rad.
    pub drive_angle: f64,
}

/// What the model reports after each step (SI).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Outputs {
    /// Angular acceleration of each stage's carrier at the end of the step, rad/s^2 (the
    /// paper's signals), a point sample: it holds the model's whole band, up to the highest
    /// natural frequency, so a spectrum of these samples at the step rate aliases what lies
    /// above half of it.
    pub carrier_angular_acceleration: Vec<f64>,
    /// Mean angular acceleration of each stage's carrier over the step, rad/s^2: the change of
    /// its speed divided by the step, exact for the integrated motion. A box filter of the
    /// step's length: it attenuates a line at frequency f by sinc(f h) (0.965 at 1500 Hz with
    /// h = 1/10240 s) and the model's modes above 20 kHz by a factor of 7 or more (its
    /// sidelobes stay below 1 / (pi f h); docs/dynamics.md).
    pub carrier_mean_angular_acceleration: Vec<f64>,
    pub input_shaft_speed: f64,
    pub output_shaft_speed: f64,
    pub input_shaft_torque: f64,
    pub output_shaft_torque: f64,
    /// Mesh forces in N: per stage, sun-planet meshes then ring-planet meshes.
    pub mesh_force: Vec<f64>,
    /// Current mesh stiffnesses in N/m, same order.
    pub mesh_stiffness: Vec<f64>,
}

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{0}")]
    Description(#[from] DescriptionError),
    #[error("{0}")]
    Other(String),
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error("the integration diverged at t = {time} s: {what}")]
    Diverged { time: f64, what: String },
    #[error("bad step: {0}")]
    BadStep(String),
}

/// Fraction of the stability limit of the stepping scheme used as the internal step:
/// h_max = STEP_SAFETY x h_limit, h_limit the largest substep for which leapfrog with the
/// half-step damping force is stable on the linearised model at maximum mesh stiffness
/// (`Model::stability_limit`; velocity Verlet alone is stable for omega h < 2). The 5 %
/// margin covers what the linearisation leaves out: the gyroscopic and centrifugal terms at
/// speed (the carriers turn at 1/10 000 of omega_max in the paper's gearbox) and the brake's
/// smooth sign. Convergence at this step: `tests/dynamics_convergence.rs`.
pub const STEP_SAFETY: f64 = 0.95;

/// Largest spectral radius of one substep's amplification accepted as stable: undamped modes
/// sit on the unit circle, and a rigid-body mode's double eigenvalue 1 is resolved only to
/// about the square root of the rounding error.
const STABLE_RADIUS: f64 = 1.0 + 1e-6;

/// Kinetic and elastic energy of a state, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    pub kinetic: f64,
    pub elastic: f64,
}

/// A built model: geometry, tables, matrices and scratch space.
#[derive(Debug, Clone)]
pub struct Model {
    desc: GearboxDescription,
    options: ModelOptions,
    crack: CrackLevel,
    geometry: Vec<StageGeometry>,
    core: core::Core,
    scratch: core::Scratch,
    /// Saved state, restored when a step diverges.
    saved: (Vec<f64>, Vec<f64>, Vec<f64>),
    omega_max: f64,
    /// Stability limit of the internal step, s (see `STEP_SAFETY`).
    h_limit: f64,
    h_max: f64,
}

impl Model {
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
        let asm = assembly::Assembly::new(desc, options, &geometry, &tables);
        if asm.layout.len > core::CAPACITY || asm.springs.len() > core::CAPACITY {
            return Err(ModelError::Other(format!(
                "the gearbox has {} coordinates and {} springs; at most {} of each are supported",
                asm.layout.len,
                asm.springs.len(),
                core::CAPACITY
            )));
        }
        for (i, b) in asm.bodies.iter().enumerate() {
            b.check(i).map_err(ModelError::Other)?;
        }
        let core =
            core::Core::new(asm, tables, options.drive, options.load).map_err(ModelError::Other)?;
        let scratch = core.new_scratch();
        let n = core.asm.layout.len;
        let mut model = Model {
            desc: desc.clone(),
            options,
            crack,
            geometry,
            core,
            scratch,
            saved: (vec![0.0; n], vec![0.0; n], vec![0.0; n]),
            omega_max: 0.0,
            h_limit: 0.0,
            h_max: 0.0,
        };
        model.set_step_from_stability()?;
        Ok(model)
    }

    /// The linearised model at rest with every mesh at its maximum stiffness: the stiffest the
    /// model gets, so its step limit holds at every mesh position.
    fn stiffest(&self) -> linear::Linearised {
        let mut k = self.core.asm.springs.k.clone();
        for m in &self.core.asm.meshes {
            k[m.spring] = m.max_stiffness;
        }
        linear::linearise(&self.core, &k, &vec![0.0; self.desc.stages.len()])
    }

    /// omega_max, the stability limit and the internal step: the modal estimate of the limit
    /// (each mode's w h < 2 (sqrt(1 + z^2) - z)), then the step checked by the spectral radius
    /// of the substep's amplification, which also sees the damping's coupling of the modes,
    /// and shortened until it passes.
    fn set_step_from_stability(&mut self) -> Result<(), ModelError> {
        let lin = self.stiffest();
        let (w2, shapes) = linear::undamped_modes(&lin).map_err(ModelError::Other)?;
        let top = w2.iter().copied().fold(0.0, f64::max);
        if !(top.is_finite() && top > 0.0) {
            return Err(ModelError::Other(format!(
                "the highest natural frequency is not a positive number ({top} rad^2/s^2)"
            )));
        }
        self.omega_max = top.sqrt();
        let mut limit = linear::modal_step_limit(&lin, &w2, &shapes);
        for _ in 0..40 {
            let radius = linear::leapfrog_spectral_radius(&lin, STEP_SAFETY * limit)
                .map_err(ModelError::Other)?;
            if radius <= STABLE_RADIUS {
                self.h_limit = limit;
                self.h_max = STEP_SAFETY * limit;
                return Ok(());
            }
            limit *= 0.9;
        }
        Err(ModelError::Other(
            "no stable internal step found (the damping is too strong for explicit stepping)"
                .into(),
        ))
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

    /// Changes the crack from the next step on (rebuilds the cracked-tooth table only).
    pub fn set_crack(&mut self, crack: CrackLevel) -> Result<(), ModelError> {
        crack.validate(self.desc.stages[self.desc.crack.stage].face_width)?;
        let s = self.desc.crack.stage;
        let table = cracked_table(&self.desc, &self.geometry[s], self.options.fidelity, crack)?;
        self.core.tables[s].sun_planet_cracked = table;
        let core = &mut self.core;
        for m in core
            .asm
            .meshes
            .iter_mut()
            .filter(|m| m.stage == s && !m.ring)
        {
            m.build_curve(&core.tables[s]);
        }
        core.hot = hot::HotMeshes::new(&core.asm.meshes);
        self.crack = crack;
        Ok(())
    }

    /// Geometry of each stage, as used by the model.
    pub fn geometry(&self) -> &[StageGeometry] {
        &self.geometry
    }

    /// Masses, inertias and radii of each stage's bodies, as used by the model.
    pub fn bodies(&self) -> &[StageBodies] {
        &self.core.asm.bodies
    }

    /// Where each coordinate sits in `State::q`.
    pub fn layout(&self) -> &Layout {
        &self.core.asm.layout
    }

    /// Highest natural frequency of the linearised model at maximum mesh stiffness, Hz.
    pub fn highest_natural_frequency_hz(&self) -> f64 {
        self.omega_max / (2.0 * std::f64::consts::PI)
    }

    /// Stability limit of the internal step, s: the largest substep for which the stepping
    /// scheme is stable on the stiffest linearised model (`STEP_SAFETY`).
    pub fn stability_limit(&self) -> f64 {
        self.h_limit
    }

    /// Largest internal step, s (each communication step is cut into equal substeps no longer
    /// than this).
    pub fn internal_step(&self) -> f64 {
        self.h_max
    }

    /// Overrides the largest internal step (convergence studies; a step beyond the stability
    /// limit 2 / omega_max makes the integration diverge, which `advance` reports).
    pub fn set_internal_step(&mut self, h: f64) -> Result<(), ModelError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(ModelError::Other(format!(
                "the internal step must be positive and finite, got {h}"
            )));
        }
        self.h_max = h;
        Ok(())
    }

    /// With `true`, every mesh keeps its cycle-mean stiffness (a time-invariant model: energy
    /// checks and comparison with the modal analysis).
    pub fn set_mean_mesh_stiffness(&mut self, on: bool) {
        self.core.mean_mesh = on;
    }

    /// The linearised model at the given input speed (rad/s), meshes at their mean stiffness.
    pub fn linearised(&self, input_speed: f64) -> linear::Linearised {
        let mut k = self.core.asm.springs.k.clone();
        for m in &self.core.asm.meshes {
            k[m.spring] = m.mean_stiffness;
        }
        linear::linearise(&self.core, &k, &self.carrier_speeds(input_speed))
    }

    /// Carrier speed of each stage for the given input speed (rigid kinematics), rad/s.
    pub fn carrier_speeds(&self, input_speed: f64) -> Vec<f64> {
        let mut w = input_speed;
        self.core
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
        let asm = &self.core.asm;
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
        let k = self.core.stiffnesses(q);
        Energy {
            kinetic,
            elastic: asm.springs.energy(&k, q),
        }
    }

    /// Outputs sized for this model.
    pub fn new_outputs(&self) -> Outputs {
        let meshes = self.core.asm.meshes.len();
        Outputs {
            carrier_angular_acceleration: vec![0.0; self.desc.stages.len()],
            carrier_mean_angular_acceleration: vec![0.0; self.desc.stages.len()],
            mesh_force: vec![0.0; meshes],
            mesh_stiffness: vec![0.0; meshes],
            ..Default::default()
        }
    }
}
