//! Paths of contact of the sun-planet (external) and ring-planet (internal) meshes.
//!
//! Both meshes are measured along their line of action from the point where a tooth pair starts
//! contact, in base pitches (the mesh coordinate sigma of `stiffness`). With the sun driving and
//! the ring reacting (stage 1 of the paper: sun in, ring fixed, carrier out):
//! - sun-planet: contact starts where the planet tip circle cuts the line of action (near the sun
//!   root) and ends on the sun tip circle;
//! - ring-planet: contact starts where the ring tip circle cuts the line of action (near the
//!   planet root) and ends on the planet tip circle.
//!
//! Lengths follow the classical construction (e.g. Litvin & Fuentes, "Gear Geometry and Applied
//! Theory", ch. 10-11): a = sqrt(r_a^2 - r_b^2) is the distance from a base-circle tangency point
//! to where the tip circle cuts the line, and the two tangency points of a mesh are c sin(alpha')
//! apart (c the centre distance, alpha' the operating pressure angle).

/// Where, along one mesh's line of action, a pair in contact at mesh coordinate `sigma` touches
/// each of its two gears: the roll distances (m) from each gear's base-circle tangency point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPath {
    /// Roll distance on the planet at the start of contact (sigma = 0), m.
    pub planet_start: f64,
    /// Roll distance on the sun or ring at the start of contact, m.
    pub other_start: f64,
    /// +1 when the planet roll distance grows with sigma (ring mesh), -1 when it shrinks (sun).
    pub planet_direction: f64,
    /// Base pitch p_b = 2 pi r_b / Z, m.
    pub base_pitch: f64,
    /// Contact ratio (length of the path of contact / base pitch).
    pub contact_ratio: f64,
}

impl MeshPath {
    /// Roll distance on the planet (from its base tangency) of the pair at `sigma`.
    pub fn planet_roll(&self, sigma: f64) -> f64 {
        self.planet_start + self.planet_direction * sigma * self.base_pitch
    }

    /// Roll distance on the sun or ring (from its base tangency) of the pair at `sigma`. On the
    /// sun it grows with sigma (contact moves from the sun root to its tip); on the ring it also
    /// grows (from the ring tip towards its root).
    pub fn other_roll(&self, sigma: f64) -> f64 {
        self.other_start + sigma * self.base_pitch
    }
}

/// Distance from the base tangency point to where the circle of radius `r` cuts the line.
pub fn tangent_length(rb: f64, r: f64) -> f64 {
    (r * r - rb * rb).max(0.0).sqrt()
}

/// Path of the external sun-planet mesh. Returns the lengths before any sanity check.
pub fn sun_planet_path(
    rb_sun: f64,
    ra_sun: f64,
    rb_planet: f64,
    ra_planet: f64,
    centre: f64,
    alpha: f64,
    base_pitch: f64,
) -> MeshPath {
    let between = centre * alpha.sin(); // T_sun to T_planet along the line of action
    let planet_start = tangent_length(rb_planet, ra_planet);
    let other_start = between - planet_start;
    let length = tangent_length(rb_sun, ra_sun) + planet_start - between;
    MeshPath {
        planet_start,
        other_start,
        planet_direction: -1.0,
        base_pitch,
        contact_ratio: length / base_pitch,
    }
}

/// Path of the internal ring-planet mesh. Both tangency points lie on the same side of the pitch
/// point, the ring's a distance c sin(alpha') beyond the planet's.
pub fn ring_planet_path(
    rb_ring: f64,
    ra_ring: f64,
    rb_planet: f64,
    ra_planet: f64,
    centre: f64,
    alpha: f64,
    base_pitch: f64,
) -> MeshPath {
    let between = centre * alpha.sin();
    let other_start = tangent_length(rb_ring, ra_ring);
    let planet_start = other_start - between;
    let length = tangent_length(rb_planet, ra_planet) - planet_start;
    MeshPath {
        planet_start,
        other_start,
        planet_direction: 1.0,
        base_pitch,
        contact_ratio: length / base_pitch,
    }
}
