//! Involute functions and the circles of one gear (ISO 21771 / ISO 53 basic rack, no profile
//! shift).

use super::GearGeometry;

/// The involute function inv(a) = tan a - a.
pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// Pressure angle of the involute at radius `r` of a gear with base radius `rb` (r >= rb).
pub fn pressure_angle_at(rb: f64, r: f64) -> f64 {
    (rb / r).clamp(-1.0, 1.0).acos()
}

/// Half tooth angle (angle between the tooth centreline and a flank) of an external gear at
/// radius `r`: pi/(2Z) + inv(alpha0) - inv(alpha_r) (standard tooth thickness, half the pitch
/// on the reference circle). For the internal ring this is the half angle of the tooth *space*.
pub fn half_angle_external(teeth: u32, alpha0: f64, rb: f64, r: f64) -> f64 {
    std::f64::consts::PI / (2.0 * f64::from(teeth)) + inv(alpha0) - inv(pressure_angle_at(rb, r))
}

/// Half tooth angle of an internal (ring) gear at radius `r` (r >= rb): the pitch angle pi/Z
/// less the half angle of the tooth space, which is bounded by involutes like an external tooth.
pub fn half_angle_internal(teeth: u32, alpha0: f64, rb: f64, r: f64) -> f64 {
    std::f64::consts::PI / f64::from(teeth) - half_angle_external(teeth, alpha0, rb, r)
}

/// The circles of one gear. `base_radius` is passed in so that a lumped override of it is
/// honoured; tip and root follow the module and the addendum/dedendum coefficients.
#[allow(clippy::too_many_arguments)]
pub fn gear(
    teeth: u32,
    module: f64,
    face_width: f64,
    base_radius: f64,
    addendum: f64,
    dedendum: f64,
    bore_radius: f64,
    internal: bool,
) -> GearGeometry {
    let rp = 0.5 * module * f64::from(teeth);
    let (ha, hf) = (addendum * module, dedendum * module);
    GearGeometry {
        teeth,
        module,
        face_width,
        pitch_radius: rp,
        base_radius,
        root_radius: if internal { rp + hf } else { rp - hf },
        tip_radius: if internal { rp - ha } else { rp + ha },
        bore_radius,
        internal,
    }
}
