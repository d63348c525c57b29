//! Involute geometry of one planetary stage: radii, operating pressure angles, contact ratios,
//! planet positions and mesh phasing (Parker & Lin 2004).
//!
//! Used by `stiffness` and `dynamics`.
//!
//! Defaults: base radii r_b = r cos(alpha_0) and the standard centre distance r_s + r_p; the
//! operating pressure angles then follow from cos(alpha') = (r_bs + r_bp) / c (sun mesh) and
//! (r_br - r_bp) / c (ring mesh). `Stage.lumped` may override the base radii, the carrier radius
//! and the two operating pressure angles; overrides are honoured as given, tip and root circles
//! always follow the module and the addendum/dedendum coefficients.

mod contact;
pub mod involute;
mod phasing;

pub use contact::{tangent_length, MeshPath};
pub use phasing::ring_phase_offset;

use crate::description::{DescriptionError, GearboxDescription};

/// One gear's circles, in m.
#[derive(Debug, Clone, PartialEq)]
pub struct GearGeometry {
    pub teeth: u32,
    pub module: f64,
    pub face_width: f64,
    pub pitch_radius: f64,
    pub base_radius: f64,
    /// Root circle radius (for the internal ring: the larger dedendum circle).
    pub root_radius: f64,
    /// Tip circle radius (for the internal ring: the smaller addendum circle).
    pub tip_radius: f64,
    pub bore_radius: f64,
    pub internal: bool,
}

/// The geometry of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageGeometry {
    pub sun: GearGeometry,
    pub planet: GearGeometry,
    pub ring: GearGeometry,
    /// Planet centre radius r_c (centre distance), m.
    pub carrier_radius: f64,
    /// Operating pressure angles of the sun-planet and ring-planet meshes, rad.
    pub sun_pressure_angle: f64,
    pub ring_pressure_angle: f64,
    /// Contact ratios of the two meshes.
    pub sun_contact_ratio: f64,
    pub ring_contact_ratio: f64,
    /// Planet angles psi_n = 2 pi n / N, rad.
    pub planet_angles: Vec<f64>,
    /// Offset, in ring-mesh cycles, of the ring-planet mesh coordinate relative to the
    /// sun-planet mesh coordinate of the same planet (derived from the contact geometry, see
    /// [`ring_phase_offset`] for the derivation and the sign convention).
    pub ring_phase_offset: f64,
    /// Standard (generating rack) pressure angle alpha_0, rad: sets the tooth thickness.
    pub standard_pressure_angle: f64,
    /// Base pitch p_b = 2 pi r_bs / Z_s, m (the same for the three gears).
    pub base_pitch: f64,
    /// Path of contact of the sun-planet mesh.
    pub sun_path: MeshPath,
    /// Path of contact of the ring-planet mesh.
    pub ring_path: MeshPath,
}

/// Computes the geometry of stage `index` (lumped overrides of base radii and pressure angles
/// honoured). Geometry that cannot mesh is refused with the field that causes it.
pub fn stage_geometry(
    desc: &GearboxDescription,
    index: usize,
) -> Result<StageGeometry, DescriptionError> {
    let s = desc.stage(index)?;
    let at = |name: &str| format!("stage[{index}].{name}");
    let lumped = &s.lumped;
    let alpha0 = s.pressure_angle_deg.to_radians();
    let base =
        |z: u32, over: Option<f64>| over.unwrap_or(0.5 * s.module * f64::from(z) * alpha0.cos());
    let (ha, hf) = (s.addendum_coefficient, s.dedendum_coefficient);
    let gear = |z: u32, base_over: Option<f64>, bore: f64, internal: bool| {
        involute::gear(
            z,
            s.module,
            s.face_width,
            base(z, base_over),
            ha,
            hf,
            bore,
            internal,
        )
    };
    let sun = gear(s.sun_teeth, lumped.sun_base_radius, s.bores.sun, false);
    let planet = gear(
        s.planet_teeth,
        lumped.planet_base_radius,
        s.bores.planet,
        false,
    );
    let ring = gear(
        s.ring_teeth,
        lumped.ring_base_radius,
        s.bores.ring_outer,
        true,
    );
    // Which field is to blame for a circle or a path of contact: the override when there is
    // one, else the tooth height (addendum coefficient).
    let blame = |over: Option<f64>, name: &str| {
        if over.is_some() {
            at(&format!("lumped.{name}"))
        } else {
            at("addendum_coefficient")
        }
    };
    for (g, over, name, what) in [
        (&sun, lumped.sun_base_radius, "sun_base_radius", "sun"),
        (
            &planet,
            lumped.planet_base_radius,
            "planet_base_radius",
            "planet",
        ),
        (&ring, lumped.ring_base_radius, "ring_base_radius", "ring"),
    ] {
        if g.tip_radius <= g.base_radius {
            return Err(DescriptionError::new(
                blame(over, name),
                format!(
                    "the {what} tip circle (radius {:.6} m) lies inside its base circle ({:.6} m): \
                     no involute flank is left to carry contact",
                    g.tip_radius, g.base_radius
                ),
            ));
        }
    }
    // The three gears mesh only with equal base pitches.
    let base_pitch = 2.0 * std::f64::consts::PI * sun.base_radius / f64::from(sun.teeth);
    for (g, over, name) in [
        (&planet, lumped.planet_base_radius, "planet_base_radius"),
        (&ring, lumped.ring_base_radius, "ring_base_radius"),
    ] {
        let pb = 2.0 * std::f64::consts::PI * g.base_radius / f64::from(g.teeth);
        if ((pb - base_pitch) / base_pitch).abs() > 1e-6 {
            let field = if over.is_some() {
                at(&format!("lumped.{name}"))
            } else {
                at("lumped.sun_base_radius")
            };
            return Err(DescriptionError::new(
                field,
                format!(
                    "base pitches differ ({pb:.6e} m against the sun's {base_pitch:.6e} m): the \
                     gears cannot mesh"
                ),
            ));
        }
    }
    let carrier_radius = lumped
        .carrier_radius
        .unwrap_or(sun.pitch_radius + planet.pitch_radius);
    let operating = |over: Option<f64>, cos: f64, name: &str| match over {
        Some(deg) => Ok(deg.to_radians()),
        None if cos <= 1.0 => Ok(cos.acos()),
        None => Err(DescriptionError::new(
            at("lumped.carrier_radius"),
            format!(
                "the centre distance {carrier_radius:.6} m is shorter than the sum of the base \
                 radii of the {name} mesh"
            ),
        )),
    };
    let sun_pressure_angle = operating(
        lumped.sun_pressure_angle_deg,
        (sun.base_radius + planet.base_radius) / carrier_radius,
        "sun-planet",
    )?;
    let ring_pressure_angle = operating(
        lumped.ring_pressure_angle_deg,
        (ring.base_radius - planet.base_radius) / carrier_radius,
        "ring-planet",
    )?;
    let sun_path = contact::sun_planet_path(
        sun.base_radius,
        sun.tip_radius,
        planet.base_radius,
        planet.tip_radius,
        carrier_radius,
        sun_pressure_angle,
        base_pitch,
    );
    let ring_path = contact::ring_planet_path(
        ring.base_radius,
        ring.tip_radius,
        planet.base_radius,
        planet.tip_radius,
        carrier_radius,
        ring_pressure_angle,
        base_pitch,
    );
    check_paths(
        &blame(lumped.sun_pressure_angle_deg, "sun_pressure_angle_deg"),
        &blame(lumped.ring_pressure_angle_deg, "ring_pressure_angle_deg"),
        &sun_path,
        &ring_path,
    )?;
    let n = s.planets as usize;
    let ring_phase_offset = phasing::ring_phase_offset(
        planet.teeth,
        alpha0,
        sun_pressure_angle,
        ring_pressure_angle,
        sun_path.planet_start,
        ring_path.planet_start,
        base_pitch,
    );
    Ok(StageGeometry {
        sun_contact_ratio: sun_path.contact_ratio,
        ring_contact_ratio: ring_path.contact_ratio,
        sun,
        planet,
        ring,
        carrier_radius,
        sun_pressure_angle,
        ring_pressure_angle,
        planet_angles: (0..n)
            .map(|i| 2.0 * std::f64::consts::PI * i as f64 / n as f64)
            .collect(),
        ring_phase_offset,
        standard_pressure_angle: alpha0,
        base_pitch,
        sun_path,
        ring_path,
    })
}

/// Interference and contact-ratio rules of the two paths of contact.
/// `sun_field` / `ring_field`: the field blamed for each mesh (its pressure-angle override when
/// there is one, else the tooth height).
fn check_paths(
    sun_field: &str,
    ring_field: &str,
    sun_path: &MeshPath,
    ring_path: &MeshPath,
) -> Result<(), DescriptionError> {
    if sun_path.other_start < 0.0 {
        return Err(DescriptionError::new(
            sun_field,
            format!(
                "the planet tip reaches {:.3e} m past the sun's base tangency point on the line \
                 of action: involute interference with the sun root",
                -sun_path.other_start
            ),
        ));
    }
    if ring_path.planet_start < 0.0 {
        return Err(DescriptionError::new(
            ring_field,
            format!(
                "the ring tip reaches {:.3e} m past the planet's base tangency point on the line \
                 of action: involute interference with the planet root",
                -ring_path.planet_start
            ),
        ));
    }
    for (path, mesh, field) in [
        (sun_path, "sun-planet", sun_field),
        (ring_path, "ring-planet", ring_field),
    ] {
        if path.contact_ratio.is_nan() || path.contact_ratio < 1.0 {
            return Err(DescriptionError::new(
                field,
                format!(
                    "the {mesh} contact ratio is {:.4}, below 1: contact would be lost between \
                     tooth pairs",
                    path.contact_ratio
                ),
            ));
        }
    }
    Ok(())
}
