//! The internal step is set by the stability limit of the stepping scheme itself: leapfrog with
//! the damping force at the half-step velocity, on the linearised model at maximum mesh
//! stiffness. Heavy damping shortens it (w h < 2 (sqrt(1 + z^2) - z) per mode), and a step
//! beyond the limit is unstable, so the limit is a real one: the stiffest mode grows until the
//! integration diverges or the meshes, which carry no tension, let go.

mod dynamics_common;

use dynamics_common::{inputs, STEP};
use gearbox_model::description::{CrackLevel, GearboxDescription, ToothModification};
use gearbox_model::dynamics::{Inputs, Model, ModelOptions, StepError, STEP_SAFETY};

fn damped(z: f64) -> Model {
    damped_with(z, ToothModification::default())
}

/// `damped`, with `modification` on every stage.
fn damped_with(z: f64, modification: ToothModification) -> Model {
    let mut d = GearboxDescription::paper();
    for st in &mut d.stages {
        st.modification = modification.clone();
    }
    d.damping.mesh_ratio = z;
    d.damping.bearing_ratio = z;
    d.shafts.damping_ratio = z;
    d.damping.modal.floor_ratio = z;
    Model::new(&d, ModelOptions::default(), CrackLevel::HEALTHY).unwrap()
}

fn omega_max(m: &Model) -> f64 {
    2.0 * std::f64::consts::PI * m.highest_natural_frequency_hz()
}

/// Runs `steps` communication steps; the first error, if any, else the smallest mesh force met.
fn run(m: &mut Model, steps: usize) -> Result<f64, StepError> {
    run_with(m, &inputs(), steps)
}

/// `run` with `inputs` held.
fn run_with(m: &mut Model, inputs: &Inputs, steps: usize) -> Result<f64, StepError> {
    let mut state = m.initial_state(inputs);
    let mut out = m.new_outputs();
    let mut least = f64::INFINITY;
    for _ in 0..steps {
        m.advance(&mut state, inputs, STEP, &mut out)?;
        least = out.mesh_force.iter().fold(least, |a, &f| a.min(f));
    }
    assert!(out
        .carrier_angular_acceleration
        .iter()
        .all(|a| a.is_finite()));
    Ok(least)
}

#[test]
fn the_step_is_the_safety_fraction_of_a_limit_below_the_undamped_one() {
    for z in [0.0, 0.05, 0.3, 1.0] {
        let m = damped(z);
        let w = omega_max(&m);
        let limit = m.stability_limit();
        assert!(
            (m.internal_step() - STEP_SAFETY * limit).abs() < 1e-15,
            "z = {z}"
        );
        // Verlet's undamped limit w h < 2 bounds it; damping only lowers it.
        assert!(
            w * limit <= 2.0 + 1e-9,
            "z = {z}: w h_limit = {}",
            w * limit
        );
        if z == 0.0 {
            assert!(w * limit > 1.99, "undamped: w h_limit = {}", w * limit);
        }
        if z >= 0.3 {
            // The stiffest mode's own ratio is at least about z: 2 (sqrt(1 + z^2) - z).
            let bound = 2.0 * ((1.0 + 0.09f64).sqrt() - 0.3) * 1.05;
            assert!(w * limit < bound, "z = {z}: w h_limit = {}", w * limit);
        }
    }
}

#[test]
fn damping_ratios_up_to_one_run_without_diverging() {
    for z in [0.0, 0.05, 0.3, 1.0] {
        let mut m = damped(z);
        let least = run(&mut m, 1024).unwrap_or_else(|e| panic!("damping ratio {z}: {e}"));
        // Under the test load every mesh stays loaded (100 N.m: about 130 N per stage-1 mesh).
        assert!(least > 0.0, "damping ratio {z}: a mesh let go ({least} N)");
    }
}

#[test]
fn a_step_beyond_the_stability_limit_is_unstable() {
    // 20 % past the limit the stiffest mode grows by a large factor per substep: until the
    // model reports the divergence, or until the meshes let go (zero force) and the contacts'
    // loss of stiffness bounds the growth. At 0.95 x the limit no mesh lets go under this load
    // (`damping_ratios_up_to_one_run_without_diverging`). Unmodified teeth: under this light
    // load the tip reliefs keep the second pair of a double contact off (its separation exceeds
    // the approach), so the stiffest state the limit is computed for would not be reached.
    for z in [0.0, 0.3] {
        let mut m = damped_with(z, ToothModification::none());
        let h = 1.2 * m.stability_limit();
        m.set_internal_step(h).unwrap();
        match run(&mut m, 1024) {
            Err(StepError::Diverged { .. }) => {}
            Ok(0.0) => {}
            other => panic!(
                "damping ratio {z}, h = 1.2 h_limit: expected divergence or meshes letting go, \
                 got {other:?}"
            ),
        }
    }
}

#[test]
fn without_any_damping_the_step_diverges_and_the_error_says_why() {
    // Every damping ratio 0 (meshes, bearings, shafts, modal), the FMU's default brake torque
    // at 30 Hz input. Leapfrog is marginally stable on each linear system the contacts switch
    // between, and with nothing to damp it the error of the switching grows: measured, the
    // flexible model diverges at 0.44 s at its internal step, 0.48, 0.90, 1.63 and 2.98 s at
    // 0.9, 0.8, 0.7 and 0.6 of it, and runs 5 s at half of it (the rigid one at 0.20 s, and
    // 4.7 s at half the step): a weak numerical instability, later the shorter the step, not
    // the gearbox's physics. A damping ratio of 0.001 (or 0.003, 0.01, 0.03) on the meshes,
    // bearings and shafts runs 2 s at the internal step.
    let load = Inputs {
        load_torque: 274.2857142857143,
        ..inputs()
    };
    let run_for = |z: f64, step_fraction: f64, seconds: f64| -> Result<(), StepError> {
        let mut m = damped(z);
        let h = m.internal_step() * step_fraction;
        m.set_internal_step(h).unwrap();
        run_with(&mut m, &load, (seconds / STEP).round() as usize).map(|_| ())
    };
    match run_for(0.0, 1.0, 1.0) {
        Err(e @ StepError::Diverged { undamped: true, .. }) => {
            let text = e.to_string();
            println!("{text}");
            assert!(
                text.contains("every damping ratio of this gearbox is 0"),
                "{text}"
            );
        }
        other => panic!("undamped at the internal step: expected a divergence, got {other:?}"),
    }
    run_for(0.0, 0.5, 1.0).expect("undamped at half the internal step");
    run_for(0.001, 1.0, 1.0).expect("damping ratio 0.001 at the internal step");
    // A damped model that diverges (an absurd load) does not blame the damping.
    let mut m = damped(0.05);
    let absurd = Inputs {
        load_torque: 1e7,
        ..inputs()
    };
    let mut state = m.initial_state(&absurd);
    let mut out = m.new_outputs();
    match m.advance(&mut state, &absurd, STEP, &mut out) {
        Err(
            e @ StepError::Diverged {
                undamped: false, ..
            },
        ) => {
            assert!(!e.to_string().contains("damping ratio"), "{e}");
        }
        other => panic!("absurd load: expected a divergence, got {other:?}"),
    }
}
