//! Cost of rebuilding the cracked sun tooth's pair table of the paper gearbox (a crack level
//! changed during a run): the brief asks for < 10 ms. Also the full stage-1 tables, and
//! `Model::set_crack`, all a crack change costs a running model (the table, the cracked stage's
//! sun-mesh curves and the stepping loop's copy of them).
//!
//! `cargo bench --bench crack_rebuild`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Model, ModelOptions};
use gearbox_model::geometry::stage_geometry;
use gearbox_model::stiffness::{cracked_table, stage_tables, Fidelity};

fn rebuild(c: &mut Criterion) {
    let d = GearboxDescription::paper();
    let g = stage_geometry(&d, 0).unwrap();
    let partial = CrackLevel {
        depth_fraction: 0.5,
        width: 5e-3,
        through: false,
    };
    let through = CrackLevel {
        depth_fraction: 0.8,
        width: 0.0,
        through: true,
    };
    c.bench_function("cracked_table 50 % x 5 mm", |b| {
        b.iter(|| cracked_table(&d, &g, Fidelity::Flexible, black_box(partial)).unwrap())
    });
    c.bench_function("cracked_table 80 % through", |b| {
        b.iter(|| cracked_table(&d, &g, Fidelity::Flexible, black_box(through)).unwrap())
    });
    c.bench_function("stage_tables stage 1, 80 % through", |b| {
        b.iter(|| stage_tables(&d, 0, &g, Fidelity::Flexible, black_box(through)).unwrap())
    });
    let mut model = Model::new(&d, ModelOptions::default(), partial).unwrap();
    let mut deeper = false;
    c.bench_function("Model::set_crack, 50 % x 5 mm <-> 80 % through", |b| {
        b.iter(|| {
            deeper = !deeper;
            let next = if deeper { through } else { partial };
            model.set_crack(black_box(next)).unwrap()
        })
    });
}

criterion_group!(benches, rebuild);
criterion_main!(benches);
