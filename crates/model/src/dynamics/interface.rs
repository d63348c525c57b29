//! The plain data at the model's interface: the fixed options, the inputs of a step, the state
//! and the outputs (serializable, so an FMU can copy and store them), and the energy.

use crate::sensors::DecimatorState;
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
    /// How `Inputs::load_torque` acts on the load rotor.
    pub load: LoadConvention,
}

/// One mesh as the linearised model sees it, for forced-response analyses
/// (`crate::modes::excitation`).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSpring {
    /// Stage, from 0.
    pub stage: usize,
    /// A ring-planet mesh (else sun-planet).
    pub ring: bool,
    /// Offset of the mesh coordinate, base pitches: from the zero angles of `State::q`, in
    /// steady rotation x = f_m t + offset (`meshes.rs`), so a harmonic k of the mesh's
    /// excitation has the phase 2 pi k offset.
    pub offset: f64,
    /// Mean mesh stiffness of the linearised model, N/m.
    pub mean_stiffness: f64,
    /// The deflection's gradient over the coordinates of `State::q`: (index, coefficient).
    pub gradient: Vec<(usize, f64)>,
}

/// How `Inputs::load_torque` acts on the load rotor (the torque laws: `ports.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LoadConvention {
    /// A brake commanded by its torque: it opposes the rotation whatever the direction,
    /// -T tanh(w / BRAKE_SMOOTHING_SPEED) on the load rotor. A negative T drives along the
    /// rotation.
    #[default]
    Brake,
    /// A power bond, for a load model that computes its torque from the speed it receives (a
    /// fan, a generator, a vehicle): -T on the load rotor as given. Positive T opposes positive
    /// rotation; a negative T drives the shaft (an overrunning load).
    Signed,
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
    /// History of the sensor outputs' anti-alias filter (`crate::sensors`).
    pub sensors: DecimatorState,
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
    /// Angular acceleration of each stage's carrier through the anti-alias low-pass designed
    /// for the step (passband to 0.4 / h, 80 dB from 0.5 / h up; `crate::sensors`), rad/s^2:
    /// the value `antialias_delay` before the end of the step.
    pub carrier_antialiased_angular_acceleration: Vec<f64>,
    /// Group delay of the anti-alias low-pass, s (26-29 steps of h up to 1024 substeps; 27 at
    /// 1/10240 s for the paper gearbox: docs/sensors.md).
    pub antialias_delay: f64,
    /// Each stage's housing sensor signal through the anti-alias low-pass (`sensors::housing`:
    /// the stage's ring-planet mesh forces weighted by the planet-pass window), N.
    pub housing_vibration: Vec<f64>,
    /// The same signals at the end of the step (point values), N.
    pub housing_vibration_instantaneous: Vec<f64>,
    /// Angle of the drive end of the input shaft, wrapped to [0, 2 pi), rad (tachometer).
    pub input_shaft_angle: f64,
    /// Angle of each stage's carrier, wrapped to [0, 2 pi), rad (tachometer).
    pub carrier_angle: Vec<f64>,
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
