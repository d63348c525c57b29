//! A DC motor as an FMU model: armature circuit, rotor, a flexible coupling to the driven shaft,
//! and an optional PI speed controller setting the armature voltage.
//!
//! Power-bond causality (docs/coupling.md): the motor receives the driven shaft's speed w_g and
//! returns the coupling torque. The coupling's twist is integrated here, so the rotor inertia is
//! in integral causality on both sides of the co-simulation interface and no algebraic loop
//! appears: the rotor (J, this model) and the gearbox's drive rotor (its `drive_inertia`) are two
//! inertias joined by the coupling spring; their sum is the input inertia the brake sees.

#![deny(unsafe_code)]

use fmi2::variables::{Values, Variable};
use fmi2::{FmuModel, ResourceDir};
use serde::{Deserialize, Serialize};

/// The tables build.rs generates from this crate's `modelDescription/DcMotor.xml`.
pub mod description {
    use fmi2::variables::*;
    include!(concat!(env!("OUT_DIR"), "/DcMotor.rs"));
}

use description::{vr, VARIABLES};

/// Why the motor refused a call: the parameter or the step at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotorError {
    #[error("control_mode must be 1 or 2, got {0}")]
    ControlMode(i32),
    #[error("step {h} s needs more than 1e9 internal steps of at most {h_max} s")]
    TooManySubsteps { h: f64, h_max: f64 },
    #[error(
        "the motor state is not finite after a step of {h} s (current {} A, speed {} rad/s, \
         twist {} rad, integral {} V): check the parameters and the shaft_speed input",
        state.current, state.speed, state.twist, state.integral
    )]
    NotFinite { h: f64, state: MotorState },
}

/// Where the armature voltage comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// The `voltage` input, applied as given.
    Voltage,
    /// A PI controller on the rotor speed, saturating at the supply voltage (conditional
    /// integration as anti-windup: the integrator holds while the output is saturated and the
    /// error would drive it further out).
    Speed,
}

/// Electrical, mechanical and controller parameters (SI units, see the model description for
/// each default's source).
#[derive(Debug, Clone, PartialEq)]
pub struct MotorParameters {
    pub control: Control,
    pub resistance: f64,
    pub inductance: f64,
    /// k_e = k_t (SI units make them one number).
    pub motor_constant: f64,
    pub rotor_inertia: f64,
    pub viscous_friction: f64,
    pub coupling_stiffness: f64,
    pub coupling_damping: f64,
    pub gain_p: f64,
    pub gain_i: f64,
    pub supply_voltage: f64,
}

/// What evolves in time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorState {
    /// Armature current, A.
    pub current: f64,
    /// Rotor speed, rad/s.
    pub speed: f64,
    /// Coupling twist (rotor angle minus driven shaft angle), rad.
    pub twist: f64,
    /// Integral part of the controller's voltage, V.
    pub integral: f64,
}

/// The inputs, held over a communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorInputs {
    pub voltage: f64,
    pub speed_setpoint: f64,
    pub shaft_speed: f64,
}

/// The DC motor model.
#[derive(Debug, Clone, PartialEq)]
pub struct DcMotor {
    pub p: MotorParameters,
    pub state: MotorState,
    /// Largest internal step (RK4), from the fastest rate of the linearised model.
    h_max: f64,
}

impl MotorParameters {
    fn from_values(values: &Values) -> Result<Self, MotorError> {
        let control = match values.integer(VARIABLES, vr::CONTROL_MODE) {
            1 => Control::Voltage,
            2 => Control::Speed,
            other => return Err(MotorError::ControlMode(other)),
        };
        let r = |v| values.real(VARIABLES, v);
        Ok(MotorParameters {
            control,
            resistance: r(vr::ARMATURE_RESISTANCE),
            inductance: r(vr::ARMATURE_INDUCTANCE),
            motor_constant: r(vr::MOTOR_CONSTANT),
            rotor_inertia: r(vr::ROTOR_INERTIA),
            viscous_friction: r(vr::VISCOUS_FRICTION),
            coupling_stiffness: r(vr::COUPLING_STIFFNESS),
            coupling_damping: r(vr::COUPLING_DAMPING),
            gain_p: r(vr::SPEED_GAIN_P),
            gain_i: r(vr::SPEED_GAIN_I),
            supply_voltage: r(vr::SUPPLY_VOLTAGE),
        })
    }

    /// A bound on the fastest rate (1/s) of the linearised motor with the driven shaft held:
    /// the armature pole, the coupling's natural frequency, the damping rates and the
    /// controller's loop rate. RK4 is stable to |lambda dt| of about 2.8; 0.2 of that keeps it
    /// accurate too.
    fn fastest_rate(&self) -> f64 {
        let (l, j) = (self.inductance, self.rotor_inertia);
        self.resistance / l
            + (self.coupling_stiffness / j).sqrt()
            + (self.coupling_damping + self.viscous_friction) / j
            + (self.motor_constant * self.motor_constant / (l * j)).sqrt()
            + (self.gain_p * self.motor_constant / (l * j)).sqrt()
            + self.gain_i.sqrt()
    }
}

impl DcMotor {
    pub fn new(p: MotorParameters) -> DcMotor {
        let h_max = 0.2 / p.fastest_rate();
        DcMotor {
            p,
            state: MotorState {
                current: 0.0,
                speed: 0.0,
                twist: 0.0,
                integral: 0.0,
            },
            h_max,
        }
    }

    /// The start in equilibrium at rotor speed `speed` carrying coupling torque `torque`: the
    /// current supplies that torque and the friction, the controller's integral the voltage.
    pub fn start(&mut self, speed: f64, torque: f64, inputs: &MotorInputs) {
        let p = &self.p;
        let current = (torque + p.viscous_friction * speed) / p.motor_constant;
        let voltage = p.resistance * current + p.motor_constant * speed;
        let integral = (voltage - p.gain_p * (inputs.speed_setpoint - speed))
            .clamp(-p.supply_voltage, p.supply_voltage);
        self.state = MotorState {
            current,
            speed,
            twist: torque / p.coupling_stiffness,
            integral,
        };
    }

    /// Armature voltage and the integrator's rate at state `s`.
    fn voltage(&self, s: &MotorState, u: &MotorInputs) -> (f64, f64) {
        match self.p.control {
            Control::Voltage => (u.voltage, 0.0),
            Control::Speed => {
                let e = u.speed_setpoint - s.speed;
                let raw = self.p.gain_p * e + s.integral;
                let v_max = self.p.supply_voltage;
                let v = raw.clamp(-v_max, v_max);
                let winding_up = (raw > v_max && e > 0.0) || (raw < -v_max && e < 0.0);
                (v, if winding_up { 0.0 } else { self.p.gain_i * e })
            }
        }
    }

    /// Torque the coupling passes to the driven shaft.
    pub fn coupling_torque(&self, s: &MotorState, shaft_speed: f64) -> f64 {
        self.p.coupling_stiffness * s.twist + self.p.coupling_damping * (s.speed - shaft_speed)
    }

    /// d/dt of the state: L di/dt = V - R i - k w; J dw/dt = k i - T_c - b w; twist' = w - w_g.
    fn rate(&self, s: &MotorState, u: &MotorInputs) -> MotorState {
        let p = &self.p;
        let (v, integral_rate) = self.voltage(s, u);
        let t_c = self.coupling_torque(s, u.shaft_speed);
        MotorState {
            current: (v - p.resistance * s.current - p.motor_constant * s.speed) / p.inductance,
            speed: (p.motor_constant * s.current - t_c - p.viscous_friction * s.speed)
                / p.rotor_inertia,
            twist: s.speed - u.shaft_speed,
            integral: integral_rate,
        }
    }

    /// Advances by `h` with the inputs held (classical RK4 in equal substeps of at most h_max).
    pub fn advance(&mut self, u: &MotorInputs, h: f64) -> Result<(), MotorError> {
        let subs = (h / self.h_max).ceil().max(1.0);
        if subs > 1e9 {
            return Err(MotorError::TooManySubsteps {
                h,
                h_max: self.h_max,
            });
        }
        let dt = h / subs;
        let axpy = |s: &MotorState, k: &MotorState, a: f64| MotorState {
            current: s.current + a * k.current,
            speed: s.speed + a * k.speed,
            twist: s.twist + a * k.twist,
            integral: s.integral + a * k.integral,
        };
        let mut s = self.state;
        for _ in 0..subs as u64 {
            let k1 = self.rate(&s, u);
            let k2 = self.rate(&axpy(&s, &k1, 0.5 * dt), u);
            let k3 = self.rate(&axpy(&s, &k2, 0.5 * dt), u);
            let k4 = self.rate(&axpy(&s, &k3, dt), u);
            s = MotorState {
                current: s.current
                    + dt / 6.0 * (k1.current + 2.0 * k2.current + 2.0 * k3.current + k4.current),
                speed: s.speed + dt / 6.0 * (k1.speed + 2.0 * k2.speed + 2.0 * k3.speed + k4.speed),
                twist: s.twist + dt / 6.0 * (k1.twist + 2.0 * k2.twist + 2.0 * k3.twist + k4.twist),
                integral: s.integral
                    + dt / 6.0
                        * (k1.integral + 2.0 * k2.integral + 2.0 * k3.integral + k4.integral),
            };
        }
        if ![s.current, s.speed, s.twist, s.integral]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(MotorError::NotFinite { h, state: s });
        }
        self.state = s;
        Ok(())
    }

    fn write_outputs(&self, u: &MotorInputs, values: &mut Values) {
        let s = &self.state;
        let set = |values: &mut Values, r, x| values.set_real(VARIABLES, r, x);
        set(
            values,
            vr::SHAFT_TORQUE,
            self.coupling_torque(s, u.shaft_speed),
        );
        set(values, vr::ROTOR_SPEED, s.speed);
        set(values, vr::ARMATURE_CURRENT, s.current);
        set(values, vr::ARMATURE_VOLTAGE, self.voltage(s, u).0);
        set(
            values,
            vr::ELECTROMAGNETIC_TORQUE,
            self.p.motor_constant * s.current,
        );
    }
}

fn inputs(values: &Values) -> MotorInputs {
    MotorInputs {
        voltage: values.real(VARIABLES, vr::VOLTAGE),
        speed_setpoint: values.real(VARIABLES, vr::SPEED_SETPOINT),
        shaft_speed: values.real(VARIABLES, vr::SHAFT_SPEED),
    }
}

impl FmuModel for DcMotor {
    const MODEL_IDENTIFIER: &'static str = description::MODEL_IDENTIFIER;
    const GUID: &'static str = description::GUID;
    const VARIABLES: &'static [Variable] = description::VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = description::LOG_CATEGORIES;
    type State = MotorState;
    type Error = MotorError;

    fn build(values: &Values, _resources: &ResourceDir) -> Result<Self, MotorError> {
        Ok(DcMotor::new(MotorParameters::from_values(values)?))
    }

    fn update_parameters(&mut self, values: &Values) -> Result<(), MotorError> {
        // The controller gains are tunable; the internal step follows them.
        *self = DcMotor {
            state: self.state,
            ..DcMotor::new(MotorParameters::from_values(values)?)
        };
        Ok(())
    }

    fn initialize(&mut self, values: &mut Values, _start_time: f64) -> Result<(), MotorError> {
        let u = inputs(values);
        self.start(
            values.real(VARIABLES, vr::INITIAL_SPEED),
            values.real(VARIABLES, vr::INITIAL_TORQUE),
            &u,
        );
        self.write_outputs(&u, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, h: f64) -> Result<(), MotorError> {
        let u = inputs(values);
        self.advance(&u, h)?;
        self.write_outputs(&u, values);
        Ok(())
    }

    fn state(&self) -> MotorState {
        self.state
    }

    fn restore(&mut self, state: &MotorState) {
        self.state = *state;
    }
}

/// The FMI 2.0 functions of DcMotor.fmu (`fmi2Instantiate`, `fmi2DoStep`, ...).
pub mod c_api {
    fmi2::export_fmi2!(crate::DcMotor);
}
