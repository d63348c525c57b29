//! Speed of the stepping loop: 1 s of the paper's gearbox (flexible, crack 50 % deep through
//! the width, 30 Hz input, 100 N.m brake) at the FMU's communication step of 1/10240 s.
//! The real-time factor is 1 s divided by the time per iteration that criterion reports; the
//! internal step and the highest natural frequency are printed once.
//!
//! Run: `cargo bench --bench simulate` (about 30 s).

use criterion::{criterion_group, criterion_main, Criterion};
use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Fidelity, Inputs, Model, ModelOptions};
use std::hint::black_box;
use std::time::Duration;

const STEP: f64 = 1.0 / 10240.0;

fn one_second(model: &mut Model, inputs: &Inputs) -> f64 {
    let mut state = model.initial_state(inputs);
    let mut out = model.new_outputs();
    let mut sum = 0.0;
    for _ in 0..10240 {
        model.advance(&mut state, inputs, STEP, &mut out).unwrap();
        sum += out.carrier_angular_acceleration[0];
    }
    sum
}

fn bench(c: &mut Criterion) {
    let desc = GearboxDescription::paper();
    let crack = CrackLevel {
        depth_fraction: 0.5,
        width: 0.0,
        through: true,
    };
    let inputs = Inputs {
        input_speed: 2.0 * std::f64::consts::PI * 30.0,
        input_torque: 0.0,
        load_torque: 100.0,
        input_torque_slope: 0.0,
        load_torque_slope: 0.0,
    };
    for (name, fidelity) in [("flexible", Fidelity::Flexible), ("rigid", Fidelity::Rigid)] {
        let options = ModelOptions {
            fidelity,
            ..Default::default()
        };
        let mut model = Model::new(&desc, options, crack).unwrap();
        eprintln!(
            "{name}: highest natural frequency {:.1} Hz (omega_max {:.4e} rad/s), internal step \
             {:.4e} s, {} substeps per communication step",
            model.highest_natural_frequency_hz(),
            2.0 * std::f64::consts::PI * model.highest_natural_frequency_hz(),
            model.internal_step(),
            (STEP / model.internal_step()).ceil()
        );
        let start = std::time::Instant::now();
        black_box(one_second(&mut model, &inputs));
        eprintln!(
            "{name}: one untimed run took {:.3} s (real-time factor {:.1})",
            start.elapsed().as_secs_f64(),
            1.0 / start.elapsed().as_secs_f64()
        );
        c.bench_function(&format!("simulate 1 s {name}"), |b| {
            b.iter(|| black_box(one_second(&mut model, &inputs)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
