//! Internal (ring) tooth as a cantilever clamped on the ring's root circle (the larger circle),
//! its sections taken from its own concave flank. The tooth *space* of an internal gear is bounded
//! by involutes of the base circle like an external tooth, so the ring tooth's half angle at
//! radius r is
//!   theta_t(r) = pi/Z - [pi/(2Z) + inv(alpha_0) - inv(alpha_r)] = pi/(2Z) - inv(alpha_0) + inv(alpha_r),
//! growing towards the root (the internal tooth is thicker at its root). Section at radius r:
//! x = r cos theta_t (from the ring centre), h = r sin theta_t; d = x_root - x from the root
//! section. The force is normal to the flank (tangent to the base circle) and, in the tooth's
//! frame, makes gamma = alpha_r + theta_t with the normal to the centreline, its centreline
//! component towards the root. This follows the approach of Chen & Shao (2013, Mech. Mach.
//! Theory 69:1, "Mesh stiffness of an internal spur gear pair with ring gear rim deformation")
//! of integrating the internal tooth with its own involute geometry rather than the external
//! formulas; the expressions above are derived here.

use super::cantilever::{Load, Profile};
use crate::geometry::{involute, GearGeometry};

/// The profile of one ring tooth.
#[derive(Debug, Clone, PartialEq)]
pub struct InternalTooth {
    pub teeth: u32,
    pub base_radius: f64,
    pub root_radius: f64,
    pub alpha0: f64,
    /// Centreline coordinate (from the ring centre) of the root section.
    pub x_root: f64,
}

impl InternalTooth {
    pub fn new(ring: &GearGeometry, alpha0: f64) -> Self {
        let mut t = InternalTooth {
            teeth: ring.teeth,
            base_radius: ring.base_radius,
            root_radius: ring.root_radius,
            alpha0,
            x_root: 0.0,
        };
        t.x_root = ring.root_radius * t.half_angle(ring.root_radius).cos();
        t
    }

    pub fn half_angle(&self, r: f64) -> f64 {
        involute::half_angle_internal(self.teeth, self.alpha0, self.base_radius, r)
    }

    /// Profile parameter (the radius) of a contact at roll distance `roll` on the ring.
    pub fn parameter(&self, roll: f64) -> f64 {
        (self.base_radius * self.base_radius + roll * roll).sqrt()
    }

    pub fn load(&self, roll: f64) -> Load {
        let r = self.parameter(roll);
        let th = self.half_angle(r);
        Load {
            d: self.x_root - r * th.cos(),
            y: r * th.sin(),
            gamma: involute::pressure_angle_at(self.base_radius, r) + th,
        }
    }

    /// See `ExternalTooth::root_circle_offset`: the root circle crosses the centreline beyond the
    /// root chord, away from the tip.
    pub fn root_circle_offset(&self) -> f64 {
        self.root_radius - self.x_root
    }

    pub fn root_half_angle(&self) -> f64 {
        self.half_angle(self.root_radius)
    }
}

impl Profile for InternalTooth {
    fn section(&self, r: f64) -> (f64, f64, f64) {
        let th = self.half_angle(r);
        let (s, c) = th.sin_cos();
        let rb = self.base_radius;
        let dth = (r * r - rb * rb).max(0.0).sqrt() / (rb * r);
        let jac = (c - r * s * dth).abs();
        (self.x_root - r * c, r * s, jac)
    }
    fn p_root(&self) -> f64 {
        self.root_radius
    }
    fn straight(&self) -> Option<(f64, f64)> {
        None
    }
}
