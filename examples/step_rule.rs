//! Prints the internal-step rule's figures for the paper's gearbox (both fidelities): the
//! highest natural frequency, the stability limit of the stepping scheme, the internal step and
//! the substeps per 1/10240 s communication step (docs/dynamics.md, docs/performance.md).
//!
//! Run: `cargo run --release --example step_rule`.

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Fidelity, Model, ModelOptions};

fn main() {
    let desc = GearboxDescription::paper();
    for fidelity in [Fidelity::Flexible, Fidelity::Rigid] {
        let options = ModelOptions {
            fidelity,
            ..Default::default()
        };
        let start = std::time::Instant::now();
        let model = Model::new(&desc, options, CrackLevel::HEALTHY).expect("paper gearbox");
        let built = start.elapsed().as_secs_f64();
        let omega = 2.0 * std::f64::consts::PI * model.highest_natural_frequency_hz();
        println!(
            "{fidelity:?}: f_max {:.1} Hz, stability limit {:.4e} s (omega_max h = {:.4}), \
             internal step {:.4e} s (omega_max h = {:.4}), {} substeps per 1/10240 s; \
             model built in {:.3} s",
            model.highest_natural_frequency_hz(),
            model.stability_limit(),
            omega * model.stability_limit(),
            model.internal_step(),
            omega * model.internal_step(),
            (1.0 / 10240.0 / model.internal_step()).ceil(),
            built
        );
    }
}
