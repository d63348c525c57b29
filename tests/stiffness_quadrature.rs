//! Convergence of the numerical integration of the potential-energy integrals: the
//! Gauss-Legendre rule between consecutive contact points (the straight root segment is
//! integrated exactly, piece by piece between the crack's steps), the number of samples of a
//! pair table and the number of slices across the width.

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::geometry::stage_geometry;
use gearbox_model::stiffness::{
    mean_mesh_stiffness, stage_tables_with, Fidelity, StageTables, TableOptions,
};

fn tables(opts: TableOptions, crack: CrackLevel) -> StageTables {
    let d = GearboxDescription::paper();
    let g = stage_geometry(&d, 0).unwrap();
    stage_tables_with(&d, 0, &g, Fidelity::Flexible, crack, &opts).unwrap()
}

/// Largest relative difference between the samples of all three tables.
fn max_rel(a: &StageTables, b: &StageTables) -> f64 {
    [
        (&a.sun_planet, &b.sun_planet),
        (&a.sun_planet_cracked, &b.sun_planet_cracked),
        (&a.ring_planet, &b.ring_planet),
    ]
    .iter()
    .flat_map(|(x, y)| x.samples.iter().zip(&y.samples))
    .map(|(x, y)| (x / y - 1.0).abs())
    .fold(0.0, f64::max)
}

const CRACK: CrackLevel = CrackLevel {
    depth_fraction: 0.5,
    width: 5e-3,
    through: false,
};

#[test]
fn gauss_legendre_between_contact_points_converges_geometrically() {
    let reference = tables(
        TableOptions {
            gauss_points: 24,
            ..TableOptions::default()
        },
        CRACK,
    );
    let errors: Vec<f64> = [1, 2, 3, 4, 8]
        .iter()
        .map(|&n| {
            let t = tables(
                TableOptions {
                    gauss_points: n,
                    ..TableOptions::default()
                },
                CRACK,
            );
            max_rel(&t, &reference)
        })
        .collect();
    eprintln!("GL points 1,2,3,4,8 vs 24: {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1] < w[0] || w[1] < 1e-13, "not converging: {errors:?}");
    }
    // The default (4 points) is converged far below any physical uncertainty.
    assert!(errors[3] < 1e-9, "{errors:?}");
}

#[test]
fn table_samples_and_width_slices_are_converged_in_the_mean() {
    let mean = |t: &StageTables| {
        (
            mean_mesh_stiffness(&t.sun_planet),
            mean_mesh_stiffness(&t.sun_planet_cracked),
            mean_mesh_stiffness(&t.ring_planet),
        )
    };
    let fine = mean(&tables(
        TableOptions {
            samples: 1025,
            slices: 160,
            ..TableOptions::default()
        },
        CRACK,
    ));
    let default = mean(&tables(TableOptions::default(), CRACK));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    eprintln!("default vs fine means: {default:?} {fine:?}");
    assert!(rel(default.0, fine.0) < 1e-4);
    assert!(rel(default.2, fine.2) < 1e-4);
    // The cracked pair: 40 slices against 160, both resolving the sqrt(1 - z/W_c) profile.
    assert!(rel(default.1, fine.1) < 2e-3);
}
