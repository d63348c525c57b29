//! The flexible-body fidelity only adds compliance (the sun hub in series with its shaft, each
//! planet pin in series with its bearing, and the sun body in the mesh tables), so by the
//! Courant-Fischer min-max principle no natural frequency can rise: with the same mass matrix and
//! K_flexible <= K_rigid, the k-th frequency of the flexible model is at most the rigid one's.

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Fidelity, Model, ModelOptions};
use gearbox_model::modes::natural_modes;

fn frequencies(fidelity: Fidelity) -> Vec<f64> {
    let options = ModelOptions {
        fidelity,
        ..Default::default()
    };
    let m = Model::new(&GearboxDescription::paper(), options, CrackLevel::HEALTHY).unwrap();
    natural_modes(&m, 0.0)
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

#[test]
fn flexible_bodies_lower_every_natural_frequency() {
    let (flex, rigid) = (
        frequencies(Fidelity::Flexible),
        frequencies(Fidelity::Rigid),
    );
    assert_eq!(flex.len(), rigid.len());
    let mut lowered = 0;
    for (k, (f, r)) in flex.iter().zip(&rigid).enumerate() {
        assert!(
            *f <= r * (1.0 + 1e-9),
            "mode {k}: flexible {f} Hz above rigid {r} Hz"
        );
        if *f < r * (1.0 - 1e-3) {
            lowered += 1;
        }
    }
    // And the compliance matters: a good share of the modes move by more than 0.1 %.
    println!(
        "{lowered} of {} modes lowered by more than 0.1 %",
        flex.len()
    );
    assert!(lowered >= flex.len() / 4, "only {lowered} modes moved");
}
