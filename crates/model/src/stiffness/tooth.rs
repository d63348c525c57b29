//! External involute tooth (sun, planet) as a cantilever on its root circle (Tian 2004; Wu, Zuo &
//! Parey 2008; the straight segment from the root to the base circle when r_f < r_b is that of
//! Chen & Shao 2011). Centreline along x; the involute point generated from the base-circle
//! point at angle alpha (from the centreline, on the opposite side) is
//!   x = r_b [cos a - (a_2 - a) sin a],   h = r_b [sin a + (a_2 - a) cos a],
//! with a_2 = pi/(2Z) + inv(alpha_0) the half tooth angle on the base circle and
//! |dx/da| = r_b (a_2 - a) cos a. A contact at roll distance l (from the base tangency point)
//! has roll angle l / r_b = a_1 + a_2 and sits at a = -a_1, the force at a_1 to the normal of the
//! centreline.

use super::cantilever::{Load, Profile};
use crate::geometry::{involute::inv, GearGeometry};

/// The profile of one external tooth.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalTooth {
    pub base_radius: f64,
    pub root_radius: f64,
    /// Half tooth angle on the base circle, rad.
    pub alpha2: f64,
    /// Centreline coordinate of the root section (chord of the root circle), m.
    pub x_root: f64,
    /// Half thickness of the root section, m.
    pub h_root: f64,
    /// Involute parameter at the root end of the involute (alpha_2 when r_f <= r_b).
    pub alpha_start: f64,
    /// Length of the straight segment between the root section and the base circle, m.
    pub straight_length: f64,
}

impl ExternalTooth {
    pub fn new(gear: &GearGeometry, alpha0: f64) -> Self {
        let rb = gear.base_radius;
        let rf = gear.root_radius;
        let alpha2 = std::f64::consts::PI / (2.0 * f64::from(gear.teeth)) + inv(alpha0);
        let point = |a: f64| {
            (
                rb * (a.cos() - (alpha2 - a) * a.sin()),
                rb * (a.sin() + (alpha2 - a) * a.cos()),
            )
        };
        if rf < rb {
            // Radial straight flank from the base circle down to the root circle.
            let h = rb * alpha2.sin();
            let x_root = (rf * rf - h * h).max(0.0).sqrt();
            ExternalTooth {
                base_radius: rb,
                root_radius: rf,
                alpha2,
                x_root,
                h_root: h,
                alpha_start: alpha2,
                straight_length: rb * alpha2.cos() - x_root,
            }
        } else {
            // The involute starts on the root circle: roll angle sqrt((r_f/r_b)^2 - 1).
            let a = alpha2 - ((rf / rb).powi(2) - 1.0).sqrt();
            let (x, h) = point(a);
            ExternalTooth {
                base_radius: rb,
                root_radius: rf,
                alpha2,
                x_root: x,
                h_root: h,
                alpha_start: a,
                straight_length: 0.0,
            }
        }
    }

    fn point(&self, a: f64) -> (f64, f64) {
        let rb = self.base_radius;
        (
            rb * (a.cos() - (self.alpha2 - a) * a.sin()),
            rb * (a.sin() + (self.alpha2 - a) * a.cos()),
        )
    }

    /// Profile parameter of a contact at roll distance `roll` from the base tangency point.
    pub fn parameter(&self, roll: f64) -> f64 {
        self.alpha2 - roll / self.base_radius
    }

    /// The load at roll distance `roll`.
    pub fn load(&self, roll: f64) -> Load {
        let a = self.parameter(roll);
        let (x, y) = self.point(a);
        Load {
            d: x - self.x_root,
            y,
            gamma: -a,
        }
    }

    /// Offset added to the centreline intercept (from the root section) of the load line to get
    /// u_f, measured from the root circle on the centreline (Sainsot et al. 2004).
    pub fn root_circle_offset(&self) -> f64 {
        -(self.root_radius - self.x_root)
    }

    /// Half tooth angle at the root circle theta_f (Sainsot et al. 2004).
    pub fn root_half_angle(&self) -> f64 {
        (self.h_root / self.root_radius).asin()
    }
}

impl Profile for ExternalTooth {
    fn section(&self, a: f64) -> (f64, f64, f64) {
        let (x, h) = self.point(a);
        let jac = self.base_radius * (self.alpha2 - a) * a.cos();
        (x - self.x_root, h, jac.abs())
    }
    fn p_root(&self) -> f64 {
        self.alpha_start
    }
    fn straight(&self) -> Option<(f64, f64)> {
        (self.straight_length > 0.0).then_some((self.straight_length, self.h_root))
    }
}
