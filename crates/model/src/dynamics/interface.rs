//! The plain data at the model's interface: the fixed options, the inputs of a step, the state
//! and the outputs (serializable, so an FMU can copy and store them), and the energy.

use crate::stiffness::Fidelity;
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
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            fidelity: Fidelity::Flexible,
            drive: Drive::Speed,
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
    /// N.m, brake torque on the load, opposing its rotation.
    pub load_torque: f64,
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

/// Kinetic and elastic energy of a state, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    pub kinetic: f64,
    pub elastic: f64,
}
