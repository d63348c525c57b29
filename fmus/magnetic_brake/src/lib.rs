//! An eddy-current (magnetic) brake as an FMU model: a static torque-speed characteristic scaled
//! by a command. It has no state: the brake rotor's inertia belongs to the shaft it brakes (the
//! gearbox's `load_inertia`), so the brake only turns the speed it receives into a torque.

#![deny(unsafe_code)]

use fmi2::variables::{Values, Variable};
use fmi2::{FmuModel, ResourceDir};

/// The tables build.rs generates from this crate's `modelDescription/MagneticBrake.xml`.
pub mod description {
    use fmi2::variables::*;
    include!(concat!(env!("OUT_DIR"), "/MagneticBrake.rs"));
}

use description::{vr, VARIABLES};

/// Why the brake refused to build: the parameter at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BrakeError {
    #[error("characteristic must be 1 or 2, got {0}")]
    Characteristic(i32),
}

/// How the torque depends on the speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Characteristic {
    /// Wouterse (1991), "Critical torque and speed of eddy current brake with widely separated
    /// soft iron poles", IEE Proc. B 138(4): below the critical speed w_c the torque grows
    /// linearly with speed (the eddy currents' own field is weak), above it the armature reaction
    /// weakens the field and the torque falls: T = T_c * 2 x / (1 + x^2), x = w / w_c, the
    /// largest torque T_c at x = 1.
    EddyCurrent { critical_speed: f64 },
    /// A constant torque (a powder or hysteresis brake, or a test load), smoothed through zero
    /// speed with tanh(|w| / smoothing_speed) so that a brake at rest holds no torque.
    Constant { smoothing_speed: f64 },
}

/// The brake: its characteristic at full command.
#[derive(Debug, Clone, PartialEq)]
pub struct MagneticBrake {
    pub critical_torque: f64,
    pub characteristic: Characteristic,
}

impl MagneticBrake {
    /// Magnitude of the torque opposing the rotation at shaft speed `w` and command `c` (0..1).
    /// Even in `w`: the gearbox's load_torque input applies it against the rotation.
    pub fn torque(&self, w: f64, c: f64) -> f64 {
        let shape = match self.characteristic {
            Characteristic::EddyCurrent { critical_speed } => {
                let x = w.abs() / critical_speed;
                2.0 * x / (1.0 + x * x)
            }
            Characteristic::Constant { smoothing_speed } => (w.abs() / smoothing_speed).tanh(),
        };
        c * self.critical_torque * shape
    }

    fn write_outputs(&self, values: &mut Values) {
        let w = values.real(VARIABLES, vr::SHAFT_SPEED);
        let t = self.torque(w, values.real(VARIABLES, vr::COMMAND));
        values.set_real(VARIABLES, vr::BRAKE_TORQUE, t);
        values.set_real(VARIABLES, vr::BRAKE_POWER, t * w.abs());
    }
}

impl FmuModel for MagneticBrake {
    const MODEL_IDENTIFIER: &'static str = description::MODEL_IDENTIFIER;
    const GUID: &'static str = description::GUID;
    const VARIABLES: &'static [Variable] = description::VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = description::LOG_CATEGORIES;
    type State = ();
    type Error = BrakeError;

    fn build(values: &Values, _resources: &ResourceDir) -> Result<Self, BrakeError> {
        // min/max of every parameter are checked by the FMI layer before build; these are the
        // relations between them.
        let characteristic = match values.integer(VARIABLES, vr::CHARACTERISTIC) {
            1 => Characteristic::EddyCurrent {
                critical_speed: values.real(VARIABLES, vr::CRITICAL_SPEED),
            },
            2 => Characteristic::Constant {
                smoothing_speed: values.real(VARIABLES, vr::SMOOTHING_SPEED),
            },
            other => return Err(BrakeError::Characteristic(other)),
        };
        Ok(MagneticBrake {
            critical_torque: values.real(VARIABLES, vr::CRITICAL_TORQUE),
            characteristic,
        })
    }

    fn update_parameters(&mut self, _values: &Values) -> Result<(), BrakeError> {
        // Every parameter is fixed.
        Ok(())
    }

    fn initialize(&mut self, values: &mut Values, _start_time: f64) -> Result<(), BrakeError> {
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, _h: f64) -> Result<(), BrakeError> {
        // Static: the torque at the inputs held over the step (direct feedthrough, declared in
        // the model description's ModelStructure).
        self.write_outputs(values);
        Ok(())
    }

    fn state(&self) {}

    fn restore(&mut self, _state: &()) {}
}

/// The FMI 2.0 functions of MagneticBrake.fmu (`fmi2Instantiate`, `fmi2DoStep`, ...).
pub mod c_api {
    fmi2::export_fmi2!(crate::MagneticBrake);
}
