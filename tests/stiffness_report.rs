//! Prints the key stiffness figures of the paper gearbox (docs/stiffness.md quotes them):
//! `cargo test --release --test stiffness_report -- --nocapture`. The checks are only that the
//! figures are ordered as physics demands; the quantitative checks are in tests/stiffness.rs.

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::geometry::stage_geometry;
use gearbox_model::stiffness::{
    cracked_table, max_crack_depth, max_mesh_stiffness, mean_mesh_stiffness, min_mesh_stiffness,
    stage_tables, Fidelity,
};

#[test]
fn report_the_key_figures() {
    let d = GearboxDescription::paper();
    for i in 0..d.stages.len() {
        let g = stage_geometry(&d, i).unwrap();
        eprintln!(
            "stage {}: contact ratios sun-planet {:.4}, ring-planet {:.4}; ring phase offset {:.4}; q_max {:.4} mm",
            i + 1,
            g.sun_contact_ratio,
            g.ring_contact_ratio,
            g.ring_phase_offset,
            max_crack_depth(&g, &d) * 1e3
        );
        for fidelity in [Fidelity::Flexible, Fidelity::Rigid] {
            let t = stage_tables(&d, i, &g, fidelity, CrackLevel::HEALTHY).unwrap();
            for (name, table) in [
                ("sun-planet", &t.sun_planet),
                ("ring-planet", &t.ring_planet),
            ] {
                let (lo, mean, hi) = (
                    min_mesh_stiffness(table),
                    mean_mesh_stiffness(table),
                    max_mesh_stiffness(table),
                );
                eprintln!(
                    "  {fidelity:?} {name}: mesh mean {mean:.4e} min {lo:.4e} max {hi:.4e} N/m"
                );
                assert!(lo < mean && mean < hi);
            }
        }
    }
    let g = stage_geometry(&d, 0).unwrap();
    for fidelity in [Fidelity::Flexible, Fidelity::Rigid] {
        let h = stage_tables(&d, 0, &g, fidelity, CrackLevel::HEALTHY).unwrap();
        let healthy_mean = mean_mesh_stiffness(&h.sun_planet);
        let healthy_peak = h.sun_planet.samples.iter().copied().fold(0.0, f64::max);
        for (label, width, through) in [
            ("2.5 mm", 2.5e-3, false),
            ("5 mm", 5e-3, false),
            ("7.5 mm", 7.5e-3, false),
            ("10 mm", 10e-3, false),
            ("through", 0.0, true),
        ] {
            let mut line = format!("  {fidelity:?} cracked pair, {label}: mean (peak) reduction");
            let mut last = 0.0;
            for depth_fraction in [0.1, 0.2, 0.5, 0.8] {
                let level = CrackLevel {
                    depth_fraction,
                    width,
                    through,
                };
                let c = cracked_table(&d, &g, fidelity, level).unwrap();
                let r = 1.0 - mean_mesh_stiffness(&c) / healthy_mean;
                let peak = 1.0 - c.samples.iter().copied().fold(0.0, f64::max) / healthy_peak;
                line += &format!(
                    " {:.0}%: {:.2}% ({:.2}%)",
                    depth_fraction * 100.0,
                    100.0 * r,
                    100.0 * peak
                );
                assert!(r > last && r < 1.0);
                last = r;
            }
            eprintln!("{line}");
        }
    }
}
