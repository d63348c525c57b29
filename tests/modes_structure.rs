//! Lin & Parker (1999, J. Vib. Acoust. 121:316, DOI 10.1115/1.2893982) prove that a planetary
//! stage with N identical, equally spaced planets has only three kinds of modes: rotational
//! (single), translational (pairs) and planet modes (multiplicity N - 3, N >= 4; none for N = 3).
//! The modal analysis must find exactly that structure, for N = 3, 4 and 5, on a stage whose
//! tooth counts assemble for all three (sun 40, planet 20, ring 80: 120 is divisible by 3, 4, 5).

use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Model, ModelOptions};
use gearbox_model::modes::{natural_modes, ModeKind};

fn single_stage(planets: u32) -> GearboxDescription {
    let mut d = GearboxDescription::paper();
    d.stages.truncate(1);
    let s = &mut d.stages[0];
    s.sun_teeth = 40;
    s.planet_teeth = 20;
    s.ring_teeth = 80;
    s.planets = planets;
    s.bores.planet = 5.0e-3;
    d.validate().unwrap();
    d
}

/// (kind, multiplicity) of each distinct frequency.
fn groups(model: &Model, speed: f64) -> Vec<(ModeKind, usize, f64)> {
    let modes = natural_modes(model, speed).unwrap();
    let mut out = Vec::new();
    let mut i = 0;
    while i < modes.len() {
        let m = &modes[i];
        out.push((m.kind, m.multiplicity, m.frequency_hz));
        // Every mode of a repeated frequency must be of the same kind.
        for other in &modes[i..i + m.multiplicity] {
            assert_eq!(other.kind, m.kind, "mixed kinds at {} Hz", m.frequency_hz);
        }
        i += m.multiplicity;
    }
    out
}

#[test]
fn rotational_single_translational_pairs_planet_n_minus_3() {
    for n in [3u32, 4, 5] {
        let desc = single_stage(n);
        let model = Model::new(&desc, ModelOptions::default(), CrackLevel::HEALTHY).unwrap();
        let g = groups(&model, 0.0);
        let count = |k: ModeKind| g.iter().filter(|x| x.0 == k).count();
        for &(kind, mult, f) in &g {
            let expected = match kind {
                ModeKind::Rotational => 1,
                ModeKind::Translational => 2,
                ModeKind::Planet => n as usize - 3,
                ModeKind::Mixed => panic!("N = {n}: a mode at {f} Hz is of no Lin-Parker type"),
            };
            assert_eq!(
                mult, expected,
                "N = {n}: {kind} mode at {f} Hz has multiplicity {mult}"
            );
        }
        // Lin & Parker's counts for one stage (3 central members, N planets, 3 coordinates
        // each): 6 rotational, 6 translational pairs, 3 planet frequencies. The load rotor at
        // the end of the output shaft adds one rotational mode (the drive end is held).
        assert_eq!(count(ModeKind::Rotational), 7, "N = {n}");
        assert_eq!(count(ModeKind::Translational), 6, "N = {n}");
        assert_eq!(
            count(ModeKind::Planet),
            if n > 3 { 3 } else { 0 },
            "N = {n}"
        );
    }
}

#[test]
fn mode_types_survive_rotation() {
    // Turning at 1800 rpm the gyroscopic terms split the translational pairs but keep every
    // mode of one of the three types (Cooley & Parker 2012 find the same structure at speed).
    let desc = single_stage(4);
    let model = Model::new(&desc, ModelOptions::default(), CrackLevel::HEALTHY).unwrap();
    let modes = natural_modes(&model, 2.0 * std::f64::consts::PI * 30.0).unwrap();
    let kinds = |k: ModeKind| modes.iter().filter(|m| m.kind == k).count();
    assert_eq!(kinds(ModeKind::Mixed), 0);
    assert_eq!(kinds(ModeKind::Rotational), 7);
    assert_eq!(kinds(ModeKind::Translational), 12);
    assert_eq!(kinds(ModeKind::Planet), 3);
}

#[test]
fn paper_gearbox_modes_and_the_step_limit() {
    // The internal step is set by the highest natural frequency at maximum mesh stiffness: it
    // must lie above the highest one at mean stiffness found by the modal analysis.
    let model = Model::new(
        &GearboxDescription::paper(),
        ModelOptions::default(),
        CrackLevel::HEALTHY,
    )
    .unwrap();
    let modes = natural_modes(&model, 0.0).unwrap();
    let top = modes.last().unwrap().frequency_hz;
    assert!(modes.iter().all(|m| m.kind != ModeKind::Mixed));
    assert!(model.highest_natural_frequency_hz() >= top);
    assert!(model.highest_natural_frequency_hz() < 2.0 * top);
}
