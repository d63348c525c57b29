//! The torques at the two ends of the drivetrain, as a co-simulation master exchanges them: the
//! drive torque on the drive rotor (`Drive::Torque`) and the load torque on the load rotor.
//!
//! A master holds each exchanged torque over its communication step. Against a stiff load (a fan,
//! T = k w^2, on a light brake disc) that explicit coupling is unstable once the load's torque
//! slope c = dT/dw and the step h satisfy c h / J > 1 (J the load rotor's inertia): with the
//! one-step delay of a Jacobi master the speed obeys w_{k+1} = w_k - (c h / J) w_{k-1}, whose
//! roots z^2 - z + c h / J = 0 leave the unit circle at c h / J = 1. With the slope as an input,
//! the torque is linearised about the speed at the start of the step,
//!
//! ```text
//! T(w) = T_exchanged + slope (w - w_0),
//! ```
//!
//! and applied at the speed of each substep, so that the load is integrated implicitly in the
//! model's own substeps: the interface-Jacobian coupling of Sadjina, Kyllingstad, Rindarøy,
//! Skjong, Æsøy and Pedersen, "Distributed co-simulation of maritime systems and operations",
//! J. Offshore Mech. Arct. Eng. 141 (2019), and of Kübler and Schiehlen, "Two methods of simulator
//! coupling", Math. Comput. Model. Dyn. Syst. 6 (2000). For a load linear in the speed the
//! linearisation is exact and the coupling delay vanishes (docs/coupling.md, "Stiff loads").

use super::interface::{Inputs, LoadConvention};
use super::layout::Layout;

/// Angular speed, rad/s, below which a brake's torque fades out: the brake torque is
/// -T tanh(omega / BRAKE_SMOOTHING_SPEED), a smooth sign that keeps standstill and reversal
/// well posed. 0.1 rad/s is 1.5 % of the output speed at 30 Hz input, and keeps the brake's
/// equivalent damping T / omega_0 far below the stability limit of the internal step
/// (assumed; see docs/dynamics.md).
pub const BRAKE_SMOOTHING_SPEED: f64 = 0.1;

impl LoadConvention {
    /// The torque that the load puts on the load rotor turning at `w`, for a load torque `t`.
    #[inline]
    pub fn on_load_rotor(self, t: f64, w: f64) -> f64 {
        match self {
            LoadConvention::Brake => -t * (w / BRAKE_SMOOTHING_SPEED).tanh(),
            LoadConvention::Signed => -t,
        }
    }
}

/// The drive rotor's and the load rotor's speeds at the start of a communication step: the
/// speeds the master passed on to the drive and the load, about which their torques are
/// linearised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exchange {
    pub drive_speed: f64,
    pub load_speed: f64,
}

impl Exchange {
    /// The exchange speeds of a velocity vector.
    pub fn of(layout: &Layout, v: &[f64]) -> Exchange {
        Exchange {
            drive_speed: v[layout.drive],
            load_speed: v[layout.load],
        }
    }
}

impl Inputs {
    /// The drive torque at drive-rotor speed `w` within the step (`Drive::Torque`), N.m.
    #[inline]
    pub fn drive_torque_at(&self, w: f64, exchange: &Exchange) -> f64 {
        self.input_torque + self.input_torque_slope * (w - exchange.drive_speed)
    }

    /// The load torque at load-rotor speed `w` within the step, N.m (before the convention).
    #[inline]
    pub fn load_torque_at(&self, w: f64, exchange: &Exchange) -> f64 {
        self.load_torque + self.load_torque_slope * (w - exchange.load_speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(slope: f64) -> Inputs {
        Inputs {
            input_speed: 0.0,
            input_torque: 10.0,
            load_torque: 274.0,
            input_torque_slope: -slope,
            load_torque_slope: slope,
        }
    }

    #[test]
    fn without_a_slope_the_exchanged_torque_is_held_bit_for_bit() {
        let x = Exchange {
            drive_speed: 188.0,
            load_speed: 6.9,
        };
        for w in [-3.0, 0.0, 6.9, 1e4] {
            assert_eq!(
                inputs(0.0).load_torque_at(w, &x).to_bits(),
                274f64.to_bits()
            );
            assert_eq!(
                inputs(0.0).drive_torque_at(w, &x).to_bits(),
                10f64.to_bits()
            );
        }
    }

    #[test]
    fn with_a_slope_the_torque_follows_the_speed_from_the_exchange_point() {
        let x = Exchange {
            drive_speed: 188.0,
            load_speed: 6.9,
        };
        let i = inputs(80.0);
        assert_eq!(i.load_torque_at(6.9, &x), 274.0);
        assert!((i.load_torque_at(7.0, &x) - (274.0 + 8.0)).abs() < 1e-9);
        assert!((i.drive_torque_at(189.0, &x) - (10.0 - 80.0)).abs() < 1e-9);
    }

    #[test]
    fn a_brake_opposes_the_rotation_and_a_signed_load_acts_as_given() {
        let b = LoadConvention::Brake;
        assert!(b.on_load_rotor(100.0, 5.0) < -99.99);
        assert!(b.on_load_rotor(100.0, -5.0) > 99.99);
        assert_eq!(b.on_load_rotor(100.0, 0.0), 0.0);
        let s = LoadConvention::Signed;
        assert_eq!(s.on_load_rotor(100.0, -5.0), -100.0);
        // An overrunning load drives the shaft.
        assert_eq!(s.on_load_rotor(-20.0, 5.0), 20.0);
    }
}
