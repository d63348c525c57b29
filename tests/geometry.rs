//! Stage geometry: contact ratios against the paper, the mesh phasing offset against an
//! independent construction through the pitch points, the assembly condition, and every
//! rejection rule of `geometry` broken once.

use gearbox_model::description::GearboxDescription;
use gearbox_model::geometry::{involute::inv, stage_geometry};
use std::f64::consts::PI;

#[test]
fn stage1_sun_planet_contact_ratio_is_the_papers_1_635() {
    // Paper (DOI 10.3233/JIFS-169558), section 2.1: 20 teeth, module 1 mm, 20 deg, contact
    // ratio 1.635 for the stage-1 sun.
    let d = GearboxDescription::paper();
    let g = stage_geometry(&d, 0).unwrap();
    assert!(
        (g.sun_contact_ratio - 1.635).abs() < 5e-4,
        "sun-planet contact ratio {}",
        g.sun_contact_ratio
    );
}

#[test]
fn ring_contact_ratios_are_those_of_standard_internal_meshes() {
    // A standard 20-deg internal mesh has a longer path of contact than the external one
    // (concave ring flank); for 40/100 teeth the textbook length formula gives 1.94. It must lie
    // between the external value and 2 (no triple contact for full-depth 20-deg teeth).
    let d = GearboxDescription::paper();
    for i in 0..2 {
        let g = stage_geometry(&d, i).unwrap();
        assert!(
            g.ring_contact_ratio > g.sun_contact_ratio && g.ring_contact_ratio < 2.0,
            "stage {i}: ring {} sun {}",
            g.ring_contact_ratio,
            g.sun_contact_ratio
        );
    }
    let g = stage_geometry(&d, 0).unwrap();
    assert!(
        (g.ring_contact_ratio - 1.939).abs() < 2e-3,
        "{}",
        g.ring_contact_ratio
    );
}

#[test]
fn standard_centre_distance_gives_the_standard_pressure_angle_and_radii() {
    let d = GearboxDescription::paper();
    let g = stage_geometry(&d, 0).unwrap();
    let a0 = 20f64.to_radians();
    assert!((g.sun_pressure_angle - a0).abs() < 1e-9);
    assert!((g.ring_pressure_angle - a0).abs() < 1e-9);
    assert!((g.carrier_radius - 0.030).abs() < 1e-12);
    assert!((g.sun.base_radius - 0.010 * a0.cos()).abs() < 1e-12);
    assert!((g.sun.root_radius - 0.00875).abs() < 1e-12);
    assert!((g.ring.root_radius - 0.05125).abs() < 1e-12);
    assert!((g.ring.tip_radius - 0.049).abs() < 1e-12);
    assert_eq!(g.planet_angles.len(), 3);
    assert!((g.planet_angles[1] - 2.0 * PI / 3.0).abs() < 1e-12);
}

/// Independent construction of the ring-sun offset: follow a planet tooth from the instant its
/// counter-clockwise flank passes the sun-mesh pitch point (angle pi) to the instant its
/// clockwise flank passes the ring-mesh pitch point (angle 0), using the tooth thickness on the
/// two operating pitch circles and where each pitch point lies on its path of contact.
fn offset_through_pitch_points(d: &GearboxDescription, i: usize) -> f64 {
    let g = stage_geometry(d, i).unwrap();
    let zp = f64::from(g.planet.teeth);
    let rbp = g.planet.base_radius;
    let a0 = g.standard_pressure_angle;
    let half = |alpha: f64| PI / (2.0 * zp) + inv(a0) - inv(alpha);
    // Mesh coordinate of the pitch points: the planet roll distance there is r_bp tan(alpha').
    let sigma_pitch_sun =
        (g.sun_path.planet_start - rbp * g.sun_pressure_angle.tan()) / g.base_pitch;
    let sigma_pitch_ring =
        (rbp * g.ring_pressure_angle.tan() - g.ring_path.planet_start) / g.base_pitch;
    // At the sun pitch passage a tooth centreline is at pi - half(alpha_s); it reaches
    // half(alpha_r) after a clockwise turn delta, during which both meshes advance by
    // delta Z_p / (2 pi).
    let delta = PI - half(g.sun_pressure_angle) - half(g.ring_pressure_angle);
    (sigma_pitch_ring - delta * zp / (2.0 * PI) - sigma_pitch_sun).rem_euclid(1.0)
}

fn cyclic_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

#[test]
fn ring_phase_offset_matches_a_construction_through_the_pitch_points() {
    let d = GearboxDescription::paper();
    for i in 0..2 {
        let g = stage_geometry(&d, i).unwrap();
        let other = offset_through_pitch_points(&d, i);
        assert!(
            cyclic_distance(g.ring_phase_offset, other) < 1e-9,
            "stage {i}: {} vs {}",
            g.ring_phase_offset,
            other
        );
        assert!((0.0..1.0).contains(&g.ring_phase_offset));
    }
    // The offset moves with the operating pressure angle (a lumped override), by the same
    // amount in both constructions.
    let mut d2 = d.clone();
    d2.stages[0].lumped.ring_pressure_angle_deg = Some(21.0);
    let g2 = stage_geometry(&d2, 0).unwrap();
    let g = stage_geometry(&d, 0).unwrap();
    assert!(cyclic_distance(g2.ring_phase_offset, g.ring_phase_offset) > 1e-3);
    assert!(cyclic_distance(g2.ring_phase_offset, offset_through_pitch_points(&d2, 0)) < 1e-9);
}

#[test]
fn every_planet_sees_the_same_ring_sun_offset_when_planets_can_be_assembled() {
    // Parker & Lin (2004): with x_sn = Zs (th_s - th_c - psi_n)/2pi and x_rn = Zr (th_c - th_r +
    // psi_n)/2pi + offset, x_rn - x_sn - offset = (Zs + Zr) psi_n / 2pi (at th = 0), which must be
    // an integer for planet n to be the same body as planet 0 turned by psi_n. The sun-mesh
    // phases gamma_sn = frac(Zs psi_n / 2pi) for stage 1 are 0, 2/3, 1/3 (20 teeth, 3 planets),
    // and for stage 2 0, 0, 0, 0 (28 teeth, 4 planets: in-phase meshes).
    let d = GearboxDescription::paper();
    let expected = [vec![0.0, 2.0 / 3.0, 1.0 / 3.0], vec![0.0, 0.0, 0.0, 0.0]];
    for (i, gammas) in expected.iter().enumerate() {
        let g = stage_geometry(&d, i).unwrap();
        let (zs, zr) = (f64::from(g.sun.teeth), f64::from(g.ring.teeth));
        for (n, psi) in g.planet_angles.iter().enumerate() {
            let x_s = zs * (-psi) / (2.0 * PI);
            let x_r = zr * psi / (2.0 * PI) + g.ring_phase_offset;
            assert!(
                cyclic_distance(x_r - x_s, g.ring_phase_offset) < 1e-9,
                "stage {i} planet {n}"
            );
            let gamma = (zs * psi / (2.0 * PI)).rem_euclid(1.0);
            assert!(
                cyclic_distance(gamma, gammas[n]) < 1e-9,
                "stage {i} planet {n}: {gamma}"
            );
        }
    }
}

#[test]
fn lumped_base_radii_and_pressure_angles_are_honoured() {
    let mut d = GearboxDescription::paper();
    let l = &mut d.stages[0].lumped;
    l.sun_base_radius = Some(0.0094);
    l.planet_base_radius = Some(0.0188);
    l.ring_base_radius = Some(0.047);
    l.sun_pressure_angle_deg = Some(21.0);
    l.ring_pressure_angle_deg = Some(19.0);
    let g = stage_geometry(&d, 0).unwrap();
    assert_eq!(g.sun.base_radius, 0.0094);
    assert_eq!(g.ring.base_radius, 0.047);
    assert!((g.sun_pressure_angle - 21f64.to_radians()).abs() < 1e-12);
    assert!((g.ring_pressure_angle - 19f64.to_radians()).abs() < 1e-12);
    // A larger operating angle lengthens the sun path between the tangency points.
    let g0 = stage_geometry(&GearboxDescription::paper(), 0).unwrap();
    assert!(g.sun_contact_ratio != g0.sun_contact_ratio);
}

fn rejects(field: &str, edit: impl FnOnce(&mut GearboxDescription)) {
    let mut d = GearboxDescription::paper();
    edit(&mut d);
    // The description rules alone accept these: the geometry is what makes no sense.
    d.validate()
        .expect("the description rules accept this edit");
    let e = stage_geometry(&d, 0).expect_err(&format!("expected {field} to be rejected"));
    assert_eq!(e.field(), field, "wrong field for: {e}");
    assert!(
        matches!(&e, gearbox_model::description::DescriptionError::Invalid { reason, .. } if !reason.is_empty()),
        "{e:?}"
    );
}

#[test]
fn geometry_that_cannot_mesh_is_rejected_with_its_field() {
    // Stubby teeth: sun-planet contact ratio 0.89 < 1.
    rejects("stage[0].addendum_coefficient", |d| {
        d.stages[0].addendum_coefficient = 0.5;
        d.stages[0].dedendum_coefficient = 0.75;
    });
    // Tall planet teeth reach past the sun's base tangency point (interference).
    rejects("stage[0].addendum_coefficient", |d| {
        d.stages[0].addendum_coefficient = 1.5;
        d.stages[0].dedendum_coefficient = 1.75;
    });
    // The ring tip circle (49 mm) inside an overridden ring base circle.
    rejects("stage[0].lumped.ring_base_radius", |d| {
        d.stages[0].lumped.ring_base_radius = Some(0.0495);
    });
    // Base pitches that differ: the gears cannot mesh.
    rejects("stage[0].lumped.planet_base_radius", |d| {
        d.stages[0].lumped.planet_base_radius = Some(0.0190);
    });
    // A centre distance below r_bs + r_bp.
    rejects("stage[0].lumped.carrier_radius", |d| {
        d.stages[0].lumped.carrier_radius = Some(0.0250);
    });
    // A ring operating angle so large that the ring tip passes the planet base tangency.
    rejects("stage[0].lumped.ring_pressure_angle_deg", |d| {
        d.stages[0].lumped.ring_pressure_angle_deg = Some(30.0);
    });
}

#[test]
fn a_missing_stage_is_rejected() {
    let d = GearboxDescription::paper();
    assert_eq!(stage_geometry(&d, 2).unwrap_err().field(), "stage");
}
