//! Mesh stiffness of the paper gearbox: against ISO 6336-1, the crack's effect, the single and
//! double contact pattern, the fidelity rule and the lumped overrides.

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::geometry::{stage_geometry, StageGeometry};
use gearbox_model::stiffness::{
    cracked_table, max_crack_depth, max_mesh_stiffness, mean_mesh_stiffness, min_mesh_stiffness,
    stage_tables, CrackParabola, Fidelity, FoundationFit, PairTable, StageTables,
};

fn paper(i: usize) -> (GearboxDescription, StageGeometry) {
    let d = GearboxDescription::paper();
    let g = stage_geometry(&d, i).unwrap();
    (d, g)
}

fn healthy(i: usize, fidelity: Fidelity) -> StageTables {
    let (d, g) = paper(i);
    stage_tables(&d, i, &g, fidelity, CrackLevel::HEALTHY).unwrap()
}

fn crack(depth_fraction: f64, width: f64, through: bool) -> CrackLevel {
    CrackLevel {
        depth_fraction,
        width,
        through,
    }
}

/// Mean stiffness of the cracked stage-1 pair, relative to the healthy pair.
fn cracked_ratio(level: CrackLevel, fidelity: Fidelity) -> f64 {
    let (d, g) = paper(0);
    let h = stage_tables(&d, 0, &g, fidelity, CrackLevel::HEALTHY).unwrap();
    let c = cracked_table(&d, &g, fidelity, level).unwrap();
    mean_mesh_stiffness(&c) / mean_mesh_stiffness(&h.sun_planet)
}

/// ISO 6336-1:2019, 9.3: theoretical single stiffness of solid spur gears without profile shift,
/// 1/q' with q' = C1 + C2/z_n1 + C3/z_n2 (mm um / N), C1 = 0.04723, C2 = 0.15551,
/// C3 = 0.25791; c' = c'_th C_M C_R C_B with C_M = 0.8, C_R = 1 (solid bodies) and
/// C_B = 1 + 0.5 (1.2 - h_fP/m) = 0.975 for the 1.25 m dedendum rack; mesh stiffness
/// c_gamma_alpha = c' (0.75 eps_alpha + 0.25). Returns (c', c_gamma_alpha) in N/m for the face
/// width `b` (ISO gives N/(mm um) per mm of face width).
fn iso_6336(z1: f64, z2: Option<f64>, eps: f64, b: f64) -> (f64, f64) {
    let q = 0.04723 + 0.15551 / z1 + z2.map_or(0.0, |z| 0.25791 / z);
    let c_single = (1.0 / q) * 0.8 * 1.0 * 0.975; // N/(mm um)
    let c_mesh = c_single * (0.75 * eps + 0.25);
    // N/(mm um) times b in mm = N/um = 1e6 N/m.
    let to_si = b * 1e3 * 1e6;
    (c_single * to_si, c_mesh * to_si)
}

#[test]
fn sun_planet_stiffness_agrees_with_iso_6336_1() {
    // 20/40 teeth, m = 1 mm, b = 10 mm: ISO gives c' = 1.27e8 N/m and c_gamma_alpha =
    // 1.87e8 N/m. The potential-energy method and ISO's empirical fit (which includes the
    // measured C_M = 0.8) agree to within some 10-20 % in the literature (e.g. the comparisons
    // of Liang, Zuo & Pandey 2014, Mech. Mach. Theory 76:20); 20 % is the tolerance here.
    let (_, g) = paper(0);
    let t = healthy(0, Fidelity::Flexible);
    let (c_single, c_mesh) = iso_6336(20.0, Some(40.0), g.sun_contact_ratio, 0.010);
    let mean = mean_mesh_stiffness(&t.sun_planet);
    let pair_max = t.sun_planet.samples.iter().copied().fold(0.0, f64::max);
    assert!(
        (mean / c_mesh - 1.0).abs() < 0.20,
        "mean {mean:.4e} vs ISO {c_mesh:.4e}"
    );
    assert!(
        (pair_max / c_single - 1.0).abs() < 0.20,
        "single pair max {pair_max:.4e} vs ISO c' {c_single:.4e}"
    );
}

#[test]
fn ring_planet_stiffness_agrees_with_iso_6336_1_in_its_rack_limit() {
    // Assumed: the internal gear taken in q' as z_n2 -> infinity (the C3/z_n2 term vanishes, the
    // flat-rack limit of a concave mate); planet z_n1 = 40. Same 20 % tolerance.
    let (_, g) = paper(0);
    let t = healthy(0, Fidelity::Flexible);
    let (_, c_mesh) = iso_6336(40.0, None, g.ring_contact_ratio, 0.010);
    let mean = mean_mesh_stiffness(&t.ring_planet);
    assert!(
        (mean / c_mesh - 1.0).abs() < 0.20,
        "mean {mean:.4e} vs ISO {c_mesh:.4e}"
    );
}

#[test]
fn the_crack_softens_the_tooth_monotonically_with_depth_and_width() {
    // The paper's levels: depths 10/20/50/80 % of the maximal depth, widths 2.5/5/7.5/10 mm.
    for fidelity in [Fidelity::Flexible, Fidelity::Rigid] {
        for &w in &[2.5e-3, 5e-3, 7.5e-3, 10e-3] {
            let mut last = 1.0;
            for &f in &[0.1, 0.2, 0.5, 0.8] {
                let r = cracked_ratio(crack(f, w, false), fidelity);
                assert!(r < last, "{fidelity:?} width {w} depth {f}: {r} !< {last}");
                last = r;
            }
        }
        for &f in &[0.1, 0.2, 0.5, 0.8] {
            let mut last = 1.0;
            for &w in &[2.5e-3, 5e-3, 7.5e-3, 10e-3] {
                let r = cracked_ratio(crack(f, w, false), fidelity);
                assert!(r < last, "{fidelity:?} depth {f} width {w}: {r} !< {last}");
                last = r;
            }
            // Through the width (q2 = q0/2 at the far face) is deeper everywhere than a
            // full-width partial crack (q -> 0 at the far face).
            let through = cracked_ratio(crack(f, 0.0, true), fidelity);
            assert!(
                through <= last,
                "{fidelity:?} depth {f}: through {through} vs {last}"
            );
        }
    }
}

#[test]
fn the_crack_only_lowers_the_pair_and_vanishes_continuously() {
    let (d, g) = paper(0);
    let h = stage_tables(&d, 0, &g, Fidelity::Flexible, CrackLevel::HEALTHY).unwrap();
    // Zero depth is the healthy table, bit for bit.
    let zero = cracked_table(&d, &g, Fidelity::Flexible, crack(0.0, 5e-3, true)).unwrap();
    assert_eq!(zero, h.sun_planet);
    // A vanishing crack approaches it (no jump at the onset of cracking).
    let tiny = cracked_table(&d, &g, Fidelity::Flexible, crack(1e-6, 5e-3, true)).unwrap();
    for (a, b) in tiny.samples.iter().zip(&h.sun_planet.samples) {
        assert!(a <= b && (a / b - 1.0).abs() < 1e-4, "{a} {b}");
    }
    // Every sample of a real crack is below the healthy one.
    let c = cracked_table(&d, &g, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    for (a, b) in c.samples.iter().zip(&h.sun_planet.samples) {
        assert!(a < b);
    }
    // stage_tables and the cheap rebuild give the same cracked table.
    let full = stage_tables(&d, 0, &g, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    assert_eq!(full.sun_planet_cracked, c);
    assert_eq!(full.sun_planet, h.sun_planet);
    // The crack is on stage 0: stage 1's cracked table is its healthy table.
    let (d1, g1) = (d.clone(), stage_geometry(&d, 1).unwrap());
    let t1 = stage_tables(&d1, 1, &g1, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    assert_eq!(t1.sun_planet_cracked, t1.sun_planet);
}

#[test]
fn the_maximal_crack_reaches_the_centreline_along_the_parabola() {
    // Crack path geometry (crack.rs): Q on the root chord at half thickness h, vertex P on the
    // centreline on the chord at nu = 75 deg from Q; the vertex tangent at beta = 30 deg.
    let h = 0.8765e-3;
    let (beta, nu) = (30f64.to_radians(), 75f64.to_radians());
    let path = CrackParabola::new(h, beta, nu);
    let q = path.point(path.v_q);
    assert!(q.0.abs() < 1e-15 && (q.1 - h).abs() < 1e-15, "Q = {q:?}");
    let tip = path.point(path.tip_parameter(path.max_depth));
    assert!(
        tip.1.abs() < 1e-12,
        "max crack tip {tip:?} off the centreline"
    );
    // The arc is longer than the chord |PQ| = h / sin(nu), but not by much (a gentle curve).
    let chord = h / nu.sin();
    assert!(path.max_depth > chord && path.max_depth < 1.1 * chord);
    // Chord direction from Q: nu to the centreline.
    let p = path.point(0.0);
    let angle = ((q.1 - p.1) / (q.0 - p.0)).atan();
    assert!((angle - nu).abs() < 1e-12);
    // The model's q_max for the stage-1 sun is that arc.
    let (d, g) = paper(0);
    let qmax = max_crack_depth(&g, &d);
    assert!((qmax / 0.95e-3 - 1.0).abs() < 0.02, "q_max {qmax}");
}

#[test]
fn mesh_stiffness_alternates_between_single_and_double_contact() {
    // Over one mesh cycle two pairs are in contact for eps - 1 of it and one pair for 2 - eps
    // (eps = 1.635 for the stage-1 sun-planet mesh: 63.5 % double, 36.5 % single).
    for i in 0..2 {
        let t = healthy(i, Fidelity::Flexible);
        let table = &t.sun_planet;
        let eps = table.contact_ratio;
        let single_max = (0..=1000)
            .map(|j| (eps - 1.0) + (2.0 - eps) * j as f64 / 1000.0)
            .map(|x| table.mesh(x.min(1.0 - 1e-12), table, |_| false))
            .fold(0.0, f64::max);
        let double_min = (0..=1000)
            .map(|j| (eps - 1.0) * j as f64 / 1000.0)
            .map(|x| table.mesh(x.min(eps - 1.0 - 1e-12), table, |_| false))
            .fold(f64::INFINITY, f64::min);
        assert!(
            double_min > single_max,
            "stage {i}: {double_min} vs {single_max}"
        );
        let threshold = 0.5 * (single_max + double_min);
        let n = 20000;
        let double = (0..n)
            .filter(|j| table.mesh(*j as f64 / n as f64, table, |_| false) > threshold)
            .count() as f64
            / n as f64;
        assert!((double - (eps - 1.0)).abs() < 1e-3, "stage {i}: {double}");
        // The mesh statistics are consistent.
        let (lo, mean, hi) = (
            min_mesh_stiffness(table),
            mean_mesh_stiffness(table),
            max_mesh_stiffness(table),
        );
        assert!(lo < mean && mean < hi);
        assert!(
            lo <= single_max && hi >= double_min,
            "{lo} {single_max} {hi} {double_min}"
        );
        // Mean over a cycle from mesh() itself agrees with the trapezoid integral.
        let m = 200000;
        let sampled: f64 = (0..m)
            .map(|j| table.mesh((j as f64 + 0.5) / m as f64, table, |_| false))
            .sum::<f64>()
            / m as f64;
        assert!((sampled / mean - 1.0).abs() < 1e-5, "{sampled} vs {mean}");
    }
}

fn check_pair_shape(table: &PairTable, what: &str) {
    let s = &table.samples;
    let n = s.len() - 1;
    // Continuous: neighbouring samples within 2 %.
    for w in s.windows(2) {
        assert!(
            (w[1] / w[0] - 1.0).abs() < 0.02,
            "{what}: jump {} -> {}",
            w[0],
            w[1]
        );
    }
    // Softer at both ends of the contact (tip loading of one tooth or the other) than in the
    // middle, and roughly symmetric: the two ends within 30 % of each other.
    let mid = s[n / 2];
    assert!(
        s[0] < 0.8 * mid && s[n] < 0.8 * mid,
        "{what}: {} {} {}",
        s[0],
        mid,
        s[n]
    );
    assert!(
        (s[0] / s[n] - 1.0).abs() < 0.3,
        "{what}: ends {} {}",
        s[0],
        s[n]
    );
}

#[test]
fn healthy_pair_curves_are_continuous_and_peak_inside_the_contact() {
    for i in 0..2 {
        let t = healthy(i, Fidelity::Flexible);
        check_pair_shape(&t.sun_planet, "sun-planet");
        check_pair_shape(&t.ring_planet, "ring-planet");
    }
}

#[test]
fn rigid_fidelity_stiffens_only_the_flexible_stages_sun() {
    let (f0, r0) = (healthy(0, Fidelity::Flexible), healthy(0, Fidelity::Rigid));
    for (a, b) in f0.sun_planet.samples.iter().zip(&r0.sun_planet.samples) {
        assert!(b > a, "rigid sun must be stiffer");
    }
    assert_eq!(f0.ring_planet, r0.ring_planet);
    // Stage 2 has no flexible bodies: both fidelities agree.
    assert_eq!(healthy(1, Fidelity::Flexible), healthy(1, Fidelity::Rigid));
    // The crack's section reduction stays in the rigid model.
    assert!(cracked_ratio(crack(0.5, 5e-3, false), Fidelity::Rigid) < 0.99);
}

#[test]
fn sun_body_stiffness_adds_in_series_in_the_flexible_model_only() {
    let (mut d, g) = paper(0);
    let base = stage_tables(&d, 0, &g, Fidelity::Flexible, CrackLevel::HEALTHY).unwrap();
    let kb = 5e8;
    d.stages[0].flexible.as_mut().unwrap().sun_body = Some(kb);
    let with = stage_tables(&d, 0, &g, Fidelity::Flexible, CrackLevel::HEALTHY).unwrap();
    for (a, b) in base.sun_planet.samples.iter().zip(&with.sun_planet.samples) {
        let expect = 1.0 / (1.0 / a + g.sun_contact_ratio / kb);
        assert!((b / expect - 1.0).abs() < 1e-12);
    }
    let rigid = stage_tables(&d, 0, &g, Fidelity::Rigid, CrackLevel::HEALTHY).unwrap();
    let rigid0 = healthy(0, Fidelity::Rigid);
    assert_eq!(rigid, rigid0);
}

#[test]
fn lumped_mean_mesh_stiffness_overrides_keep_the_shape() {
    let (mut d, g) = paper(0);
    let base = stage_tables(&d, 0, &g, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    d.stages[0].lumped.sun_planet_mesh_stiffness = Some(3.0e8);
    d.stages[0].lumped.ring_planet_mesh_stiffness = Some(4.0e8);
    let t = stage_tables(&d, 0, &g, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    assert!((mean_mesh_stiffness(&t.sun_planet) / 3.0e8 - 1.0).abs() < 1e-12);
    assert!((mean_mesh_stiffness(&t.ring_planet) / 4.0e8 - 1.0).abs() < 1e-12);
    let f = t.sun_planet.samples[0] / base.sun_planet.samples[0];
    for (pairs, what) in [
        ((&t.sun_planet, &base.sun_planet), "healthy"),
        ((&t.sun_planet_cracked, &base.sun_planet_cracked), "cracked"),
    ] {
        for (a, b) in pairs.0.samples.iter().zip(&pairs.1.samples) {
            assert!((a / b / f - 1.0).abs() < 1e-12, "{what}");
        }
    }
    // The rebuild is scaled the same way.
    let c = cracked_table(&d, &g, Fidelity::Flexible, crack(0.5, 5e-3, false)).unwrap();
    assert_eq!(c, t.sun_planet_cracked);
}

#[test]
fn foundation_fit_range_is_respected_for_the_sun_and_flagged_outside() {
    // Stage-1 sun: r_f = 8.75 mm, bore 5 mm: h_f = 1.75; theta_f = asin(0.8765/8.75) = 0.100.
    let fit = FoundationFit::new(8.75e-3, 0.1003, 1.75);
    assert!(!fit.clamped);
    // The thin ring rim (h_f = 60 / 51.25 = 1.17) is outside and clamped.
    let ring = FoundationFit::new(51.25e-3, 0.0253, 60.0 / 51.25);
    assert!(ring.clamped);
    let edge = FoundationFit::new(51.25e-3, 0.0253, 1.4);
    assert_eq!(
        (ring.l, ring.m, ring.p, ring.q),
        (edge.l, edge.m, edge.p, edge.q)
    );
}

#[test]
fn bad_crack_levels_are_rejected_with_their_field() {
    let (d, g) = paper(0);
    let e = cracked_table(&d, &g, Fidelity::Flexible, crack(1.5, 5e-3, false)).unwrap_err();
    assert_eq!(e.field(), "crack_depth");
    let e = stage_tables(&d, 0, &g, Fidelity::Flexible, crack(0.5, 0.02, false)).unwrap_err();
    assert_eq!(e.field(), "crack_width");
    let e = stage_tables(&d, 5, &g, Fidelity::Flexible, CrackLevel::HEALTHY).unwrap_err();
    assert_eq!(e.field(), "stage");
}

#[test]
fn other_gear_sets_give_finite_tables_with_the_same_pattern() {
    // Teeth above 41 put the root circle above the base circle (no straight root segment);
    // 25 deg teeth are thicker at the root. Each variant must give positive, finite pair tables
    // whose mesh lies between one and two pairs' worth, and a crack that still softens.
    let variants: [(u32, u32, u32, f64, f64); 3] = [
        (44, 46, 136, 20.0, 2.5e-3),
        (20, 40, 100, 25.0, 1.0e-3),
        (31, 26, 83, 20.0, 1.5e-3),
    ];
    for (zs, zp, zr, alpha, module) in variants {
        let mut d = GearboxDescription::paper();
        d.stages.truncate(1);
        let s = &mut d.stages[0];
        s.sun_teeth = zs;
        s.planet_teeth = zp;
        s.ring_teeth = zr;
        s.planets = 3;
        s.pressure_angle_deg = alpha;
        s.module = module;
        let m = module / 1e-3;
        s.bores.sun = 5e-3 * m;
        s.bores.planet = 6e-3 * m;
        s.bores.ring_outer = (0.5 * f64::from(zr) + 10.0) * module;
        s.bores.carrier_radius = (0.5 * f64::from(zs + zp) + 15.0) * module;
        if let Err(e) = d.validate() {
            panic!("variant {zs}/{zp}/{zr}: {e}");
        }
        let g = stage_geometry(&d, 0).unwrap();
        let t = stage_tables(&d, 0, &g, Fidelity::Flexible, crack(0.5, 0.0, true)).unwrap();
        for table in [&t.sun_planet, &t.sun_planet_cracked, &t.ring_planet] {
            assert!(table.samples.iter().all(|k| k.is_finite() && *k > 0.0));
            let (lo, hi) = (min_mesh_stiffness(table), max_mesh_stiffness(table));
            let pair_max = table.samples.iter().copied().fold(0.0, f64::max);
            assert!(lo > 0.0 && hi <= 2.0 * pair_max && lo < hi);
        }
        assert!(mean_mesh_stiffness(&t.sun_planet_cracked) < mean_mesh_stiffness(&t.sun_planet));
    }
}
