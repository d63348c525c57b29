//! Published natural frequencies reproduced: the example planetary gear of
//!
//! - [LP99] J. Lin and R. G. Parker, "Analytical characterization of the unique properties of
//!   planetary gear free vibration", J. Vib. Acoust. 121(3) 316-321, 1999,
//!   DOI 10.1115/1.2893982: parameters in Table 1, natural frequencies (N = 4) in Table 2;
//! - [Lin00] J. Lin, "Analytical investigation of planetary gear dynamics", PhD thesis, Ohio
//!   State University, 2000: the same system in Table C.1, its natural frequencies for N = 3, 4
//!   and 5 planets in Table 3.1.
//!
//! We could not reach the paper or the thesis themselves (so no page number for the tables); the frequencies below are the tables
//! as transcribed, with those two citations, into the reference data of the `test_01` check of
//! `Lin_Parker_99.m` in the public repository gfsReboucas/Drivetrain (commit 2124174b). Each
//! value is in Hz, to the one decimal transcribed.
//!
//! The system enters through our gearbox description (`tests/data/lin_parker_1999.toml`, which
//! explains the conversion of the printed I/r^2 and k_u to our angles) and goes through the
//! path of `gearbox modes`: `Model::new` with the default options, the drive end held, then
//! `natural_modes` at rest. Every published frequency must come out within 1 %, with the
//! published type and multiplicity: rotational single, translational pairs, planet modes
//! N - 3 times repeated (Lin & Parker's theorem).

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Model, ModelOptions};
use gearbox_model::geometry::stage_geometry;
use gearbox_model::modes::{natural_modes, Mode, ModeKind};
use std::path::Path;

/// The published frequencies of one planet count, Hz, by type (each distinct frequency once).
struct Published {
    /// Rotational modes, the rigid-body rotation at 0 Hz first.
    rotational: [f64; 6],
    /// Translational modes (each a pair).
    translational: [f64; 6],
    /// Planet modes (each N - 3 times); none for N = 3.
    planet: &'static [f64],
}

/// [Lin00] Table 3.1 (N = 3, 5) and [LP99] Table 2 (N = 4), as cited in the module comment.
fn published(planets: u32) -> Published {
    match planets {
        3 => Published {
            rotational: [0.0, 1475.7, 1930.3, 2658.3, 7462.8, 11775.3],
            translational: [743.2, 1102.4, 1896.0, 2276.4, 6986.3, 9647.9],
            planet: &[],
        },
        4 => Published {
            rotational: [0.0, 1536.6, 1970.6, 2625.7, 7773.6, 13071.1],
            translational: [727.0, 1091.0, 1892.8, 2342.5, 7189.9, 10437.6],
            planet: &[1808.2, 5963.8, 6981.7],
        },
        5 => Published {
            rotational: [0.0, 1567.4, 2006.1, 2614.8, 8065.4, 14253.1],
            translational: [710.0, 1072.0, 1888.1, 2425.3, 7382.4, 11172.3],
            planet: &[1808.2, 5963.8, 6981.7],
        },
        _ => unreachable!("the sources tabulate N = 3, 4 and 5"),
    }
}

/// Relative tolerance of the comparison (the 1 %).
const TOLERANCE: f64 = 0.01;

/// Below this a frequency is a rigid-body mode (0 Hz up to round-off; the lowest elastic one is
/// 710 Hz).
const RIGID_HZ: f64 = 1.0;

fn example() -> GearboxDescription {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lin_parker_1999.toml");
    GearboxDescription::from_file(&path).unwrap()
}

fn with_planets(planets: u32) -> GearboxDescription {
    let mut d = example();
    d.stages[0].planets = planets;
    d.validate().unwrap();
    d
}

/// The modes the way `gearbox modes` computes them (default options: drive end held).
fn modes(desc: &GearboxDescription) -> Vec<Mode> {
    let model = Model::new(desc, ModelOptions::default(), CrackLevel::HEALTHY).unwrap();
    natural_modes(&model, 0.0).unwrap()
}

/// Distinct elastic frequencies of one kind with their multiplicities, ascending.
fn groups(modes: &[Mode], kind: ModeKind) -> Vec<(f64, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < modes.len() {
        let m = &modes[i];
        if m.frequency_hz >= RIGID_HZ && m.kind == kind {
            out.push((m.frequency_hz, m.multiplicity));
        }
        i += m.multiplicity.max(1);
    }
    out
}

#[test]
fn the_example_file_holds_the_printed_values() {
    // The file gives inertias and the ring's torsional support in our units; they must be the
    // printed I/r^2 and k_u times the squared radius of each body (within the 7 digits written).
    let d = example();
    let g = stage_geometry(&d, 0).unwrap();
    let l = &d.stages[0].lumped;
    let close = |ours: f64, printed: f64, r: f64, what: &str| {
        let want = printed * r * r;
        assert!(
            ((ours - want) / want).abs() < 1e-6,
            "{what}: file {ours}, printed value x r^2 = {want}"
        );
    };
    close(l.sun_inertia.unwrap(), 0.39, g.sun.base_radius, "sun");
    close(
        l.planet_inertia.unwrap(),
        0.61,
        g.planet.base_radius,
        "planet",
    );
    close(l.ring_inertia.unwrap(), 3.00, g.ring.base_radius, "ring");
    close(
        l.carrier_inertia.unwrap(),
        6.29,
        g.carrier_radius,
        "carrier",
    );
    let ring_torsional = d.stages[0].supports.ring_torsional;
    close(ring_torsional, 1.0e9, g.ring.base_radius, "ring torsional");
    // The operating pressure angles are the printed 24.6 deg, and the carrier's rotation enters
    // the meshes as in Lin & Parker: r_c cos(alpha) = r_bs + r_bp = r_br - r_bp.
    for a in [g.sun_pressure_angle, g.ring_pressure_angle] {
        assert!((a.to_degrees() - 24.6).abs() < 1e-9, "pressure angle {a}");
    }
    let rc_cos = g.carrier_radius * g.sun_pressure_angle.cos();
    assert!((rc_cos - (g.sun.base_radius + g.planet.base_radius)).abs() < 1e-12);
    assert!((rc_cos - (g.ring.base_radius - g.planet.base_radius)).abs() < 1e-12);
}

#[test]
fn lin_parker_natural_frequencies_within_one_percent() {
    for n in [3u32, 4, 5] {
        let p = published(n);
        let modes = modes(&with_planets(n));
        // Lin & Parker's 3 (N + 3) coordinates, plus the detached load rotor.
        assert_eq!(modes.len(), 3 * (n as usize + 3) + 1, "N = {n}");
        // Rigid-body modes: the published one (the gear set turning, ring held) and the load's.
        let rigid: Vec<&Mode> = modes.iter().filter(|m| m.frequency_hz < RIGID_HZ).collect();
        assert_eq!(rigid.len(), 2, "N = {n}: rigid-body modes {rigid:?}");
        assert!(rigid.iter().all(|m| m.kind == ModeKind::Rotational));

        let expected: [(ModeKind, &[f64], usize); 3] = [
            (ModeKind::Rotational, &p.rotational[1..], 1),
            (ModeKind::Translational, &p.translational, 2),
            (ModeKind::Planet, p.planet, n as usize - 3),
        ];
        println!("N = {n}: published [LP99 Table 2 / Lin00 Table 3.1] vs ours");
        let mut worst = 0.0f64;
        for (kind, freqs, multiplicity) in expected {
            let ours = groups(&modes, kind);
            assert_eq!(
                ours.len(),
                freqs.len(),
                "N = {n}: {kind} frequencies {ours:?}, published {freqs:?}"
            );
            for (&f_pub, &(f_ours, mult)) in freqs.iter().zip(&ours) {
                let err = (f_ours - f_pub) / f_pub;
                println!(
                    "  {:<13} {f_pub:>9.1} Hz  ours {f_ours:>9.2} Hz  x{mult}  {:+.3} %",
                    kind.to_string(),
                    100.0 * err
                );
                assert!(
                    err.abs() <= TOLERANCE,
                    "N = {n}: {kind} mode published at {f_pub} Hz, ours {f_ours} Hz ({:+.2} %)",
                    100.0 * err
                );
                assert_eq!(
                    mult, multiplicity,
                    "N = {n}: {kind} mode at {f_ours} Hz has multiplicity {mult}"
                );
                worst = worst.max(err.abs());
            }
        }
        println!("  largest deviation {:.3} %", 100.0 * worst);
        // No mode of another type sneaked in.
        assert!(modes.iter().all(|m| m.kind != ModeKind::Mixed), "N = {n}");
    }
}

#[test]
fn the_radii_drop_out_as_in_lin_and_parker() {
    // Lin & Parker's frequencies depend on I/r^2 and k_u/r^2 only. Scaling the module by 1.5
    // (every radius by 1.5) while keeping I/r^2 and k_u (inertias and ring torsional support
    // times 1.5^2) must leave every frequency where it was.
    let base = with_planets(4);
    let mut scaled = base.clone();
    let s = &mut scaled.stages[0];
    let f = 1.5f64;
    s.module *= f;
    s.face_width *= f;
    s.bores.sun *= f;
    s.bores.planet *= f;
    s.bores.ring_outer *= f;
    s.bores.carrier_radius *= f;
    s.supports.ring_torsional *= f * f;
    let l = &mut s.lumped;
    for x in [
        &mut l.sun_inertia,
        &mut l.planet_inertia,
        &mut l.ring_inertia,
        &mut l.carrier_inertia,
    ] {
        *x = x.map(|v| v * f * f);
    }
    let (a, b) = (modes(&base), modes(&scaled));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        if x.frequency_hz >= RIGID_HZ {
            let rel = (x.frequency_hz - y.frequency_hz).abs() / x.frequency_hz;
            assert!(
                rel < 1e-9,
                "{} Hz became {} Hz",
                x.frequency_hz,
                y.frequency_hz
            );
        }
    }
}

#[test]
fn a_missing_shaft_is_zero_stiffness_and_a_negative_one_is_refused() {
    // The example needs shafts of zero stiffness (sun and carrier free); below zero is refused
    // with the field named.
    let d = example();
    assert_eq!(d.shafts.input_stiffness, 0.0);
    assert_eq!(d.shafts.output_stiffness, 0.0);
    for (field, edit) in [
        (
            "shafts.input_stiffness",
            (|d: &mut GearboxDescription| d.shafts.input_stiffness = -1.0)
                as fn(&mut GearboxDescription),
        ),
        ("shafts.output_stiffness", |d| {
            d.shafts.output_stiffness = -1e-9
        }),
        ("shafts.output_stiffness", |d| {
            d.shafts.output_stiffness = f64::INFINITY
        }),
        ("shafts.interstage_stiffness", |d| {
            d.shafts.interstage_stiffness = 0.0
        }),
    ] {
        let mut bad = example();
        edit(&mut bad);
        let e = bad.validate().expect_err(field);
        assert_eq!(e.field(), field, "{e}");
    }
}
