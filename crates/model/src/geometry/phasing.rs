//! Mesh phasing (Parker & Lin 2004, "Mesh phasing relationships in planetary and epicyclic
//! gears", J. Mech. Des. 126:365, DOI 10.1115/1.1667892): the offset between the ring-planet and
//! the sun-planet mesh of the same planet, derived here from the contact geometry.
//!
//! # Derivation and sign convention
//! Carrier frame, planet centre at the origin, the sun/ring axis on the -x side, so the
//! sun-planet pitch point is at angle pi and the ring-planet pitch point at angle 0 of the
//! planet. The sun drives counter-clockwise; the planet then turns clockwise relative to the
//! carrier (angle phi decreasing), and both mesh coordinates grow. The sun pushes the planet
//! flank on the counter-clockwise side of a planet tooth, the ring loads the clockwise-side
//! flank (the two meshes use opposite flanks, as Parker & Lin note). The lines of action touch
//! the planet base circle (radius r_bp) at angles pi - alpha_s (sun mesh) and alpha_r (ring
//! mesh). A flank generated from the base circle point at angle phi_0 meets the tangent at angle
//! phi_T at the roll distance r_bp |phi_T - phi_0|. With planet tooth 0 centred on angle phi and
//! beta_p = pi/(2 Z_p) + inv(alpha_0) its half tooth angle on the base circle:
//! - sun mesh: planet roll distance  r_bp (phi + beta_p - pi + alpha_s), which falls from
//!   a_p = sqrt(r_ap^2 - r_bp^2) at the start of contact, so x_s = [a_p - r_bp (phi + beta_p -
//!   pi + alpha_s)] / p_b (mod 1);
//! - ring mesh: planet roll distance r_bp (alpha_r - phi + beta_p), which grows from
//!   d_r = sqrt(r_ar^2 - r_br^2) - c sin(alpha_r) at the start of contact, so x_r = [r_bp
//!   (alpha_r - phi + beta_p) - d_r] / p_b (mod 1).
//!
//! Their difference does not depend on phi: with r_bp / p_b = Z_p / (2 pi),
//!
//! ring_phase_offset = frac( Z_p (alpha_s + alpha_r) / (2 pi) + 1/2 + Z_p inv(alpha_0) / pi
//!                           - Z_p / 2 - (a_p + d_r) / p_b ).
//!
//! It is the ring-planet mesh coordinate (in ring-mesh cycles, the same base pitch) at the
//! instant the sun-planet coordinate of the same planet is an integer, i.e. when a sun-planet
//! tooth pair starts contact. The dynamics uses x_sn = Z_s (theta_s - theta_c - psi_n) / (2 pi)
//! and x_rn = Z_r (theta_c - theta_r + psi_n) / (2 pi) + ring_phase_offset; planet n then lags
//! planet 0 by gamma_sn = frac(Z_s psi_n / 2 pi) on the sun mesh and the ring mesh by
//! frac(-Z_r psi_n / 2 pi) in the same sense, and x_rn - x_sn is the same offset for every planet
//! exactly when (Z_s + Z_r) psi_n / (2 pi) is an integer: the equal-spacing assembly condition.

/// The offset (in [0, 1)) of the ring-planet mesh coordinate relative to the sun-planet one of
/// the same planet; see the module documentation for the derivation.
pub fn ring_phase_offset(
    planet_teeth: u32,
    alpha0: f64,
    sun_pressure_angle: f64,
    ring_pressure_angle: f64,
    planet_sun_start: f64,
    planet_ring_start: f64,
    base_pitch: f64,
) -> f64 {
    let zp = f64::from(planet_teeth);
    let pi = std::f64::consts::PI;
    let x = zp * (sun_pressure_angle + ring_pressure_angle) / (2.0 * pi)
        + 0.5
        + zp * super::involute::inv(alpha0) / pi
        - 0.5 * zp
        - (planet_sun_start + planet_ring_start) / base_pitch;
    x.rem_euclid(1.0)
}
