//! Energy conservation, determinism, save/restore and divergence detection.

mod dynamics_common;
use dynamics_common::*;
use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{
    Body, Divergence, Drive, Inputs, Model, ModelError, ModelOptions, Motion, SpringName, State,
    StepError,
};

/// Damping off everywhere, brake off, torque drive with no torque: a free system, the meshes at
/// their mean stiffness; `backlash` (m) replaces the default backlash when given (0 makes each
/// mesh a linear spring: its rear flanks touch where its front flanks let go).
fn free_model_with(step_fraction: f64, backlash: Option<f64>) -> Model {
    let mut d = GearboxDescription::paper();
    if backlash.is_some() {
        for st in &mut d.stages {
            st.modification.backlash = backlash;
        }
    }
    d.damping.mesh_ratio = 0.0;
    d.damping.bearing_ratio = 0.0;
    d.shafts.damping_ratio = 0.0;
    d.damping.modal.floor_ratio = 0.0;
    d.damping.modal.flexible_body_ratio = 0.0;
    let options = ModelOptions {
        drive: Drive::Torque,
        ..Default::default()
    };
    let mut m = Model::new(&d, options, CrackLevel::HEALTHY).unwrap();
    m.set_mean_mesh_stiffness(true);
    let h = m.internal_step() * step_fraction;
    m.set_internal_step(h).unwrap();
    m
}

fn free_model(step_fraction: f64) -> Model {
    free_model_with(step_fraction, Some(0.0))
}

/// No drive torque, no brake: the released gearbox is a free system.
const FREE: Inputs = Inputs {
    input_speed: 0.0,
    input_torque: 0.0,
    load_torque: 0.0,
    input_torque_slope: 0.0,
    load_torque_slope: 0.0,
};

/// Largest relative departure of the total energy from its start over `duration`, and the
/// smallest and largest mesh force met.
fn energy_drift(m: &mut Model, s: State, duration: f64) -> (f64, f64) {
    let (e0, worst, _) = energy_drift_and_forces(m, s, duration);
    (e0, worst)
}

fn energy_drift_and_forces(m: &mut Model, mut s: State, duration: f64) -> (f64, f64, [f64; 2]) {
    let e = m.energy(&s);
    let e0 = e.kinetic + e.elastic;
    let mut out = m.new_outputs();
    let mut worst: f64 = 0.0;
    let mut forces = [f64::INFINITY, f64::NEG_INFINITY];
    for _ in 0..(duration / STEP) as usize {
        m.advance(&mut s, &FREE, STEP, &mut out).unwrap();
        let e = m.energy(&s);
        worst = worst.max(((e.kinetic + e.elastic) / e0 - 1.0).abs());
        for &f in &out.mesh_force {
            forces = [forces[0].min(f), forces[1].max(f)];
        }
    }
    (e0, worst, forces)
}

/// The stopped gearbox at the static deflection under 100 N.m of brake torque (every mesh,
/// bearing and shaft loaded), ready to be released.
fn released(m: &mut Model) -> State {
    let loaded = Inputs {
        input_speed: 0.0,
        input_torque: 0.0,
        load_torque: LOAD,
        input_torque_slope: 0.0,
        load_torque_slope: 0.0,
    };
    // The static deflection under load is that of the turning gearbox (the brake torque
    // needs motion); then everything is stopped and released.
    let mut s = m.initial_state(&Inputs {
        input_speed: inputs().input_speed,
        ..loaded
    });
    s.v.iter_mut().for_each(|v| *v = 0.0);
    m.refresh(&mut s, &loaded);
    s
}

#[test]
fn separating_contacts_keep_the_energy_within_a_thousandth() {
    // The released gearbox with the default backlash rattles: meshes let go (zero force) and
    // hit their rear flanks (negative force). The contact forces are those of a potential
    // (1/2 k max(0, d)^2 front, 1/2 k min(0, d + b)^2 rear); at the default step itself the
    // undamped rattle is not conserved (docs/validation.md): each change of contact switches
    // the linear system the step integrates, and near the stability limit that feeds energy
    // into the stiffest modes, which the default damping removes. Measured over 0.05 s at a
    // twentieth, a fortieth and an eightieth of the internal step: 3.8e-4, 2.6e-4, 1.1e-4. The
    // departure levels off near 1e-4 below a twentieth: that floor is the work of the
    // rotating-frame terms the equations leave out, not the scheme's error
    // (`the_rattles_energy_balance_closes_with_the_neglected_frame_work`).
    for fraction in [0.05, 0.025, 0.0125] {
        let mut m = free_model_with(fraction, None);
        let s = released(&mut m);
        let (e0, w, [fmin, fmax]) = energy_drift_and_forces(&mut m, s, 0.05);
        println!(
            "step x {fraction}: E0 = {e0:.4e} J, largest departure {w:.2e}, mesh forces \
             {fmin:.1} to {fmax:.1} N"
        );
        assert!(
            fmin < 0.0 && fmax > 0.0,
            "the contacts separated and hit the rear flanks"
        );
        assert!(w < 1e-3, "step x {fraction}: energy departs by {w:.3e}");
    }
}

/// Over `duration`, one internal step per call: the largest relative departure of the energy
/// from its start, and the largest once the work of the neglected rotating-frame terms
/// (`Model::neglected_frame_power`, trapezoidal rule on every step) is taken off.
fn energy_balance(m: &mut Model, mut s: State, duration: f64) -> (f64, f64) {
    // Just under the internal step, so that each call takes exactly one substep.
    let h = m.internal_step() * (1.0 - 1e-9);
    let e = m.energy(&s);
    let e0 = e.kinetic + e.elastic;
    let mut out = m.new_outputs();
    let (mut work, mut departure, mut residual) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut p0 = m.neglected_frame_power(&s);
    for _ in 0..(duration / h) as usize {
        m.advance(&mut s, &FREE, h, &mut out).unwrap();
        let p1 = m.neglected_frame_power(&s);
        work += 0.5 * h * (p0 + p1);
        p0 = p1;
        let e = m.energy(&s);
        let change = e.kinetic + e.elastic - e0;
        departure = departure.max((change / e0).abs());
        residual = residual.max(((change - work) / e0).abs());
    }
    (departure, residual)
}

#[test]
fn the_rattles_energy_balance_closes_with_the_neglected_frame_work() {
    // The equations neglect the products of small translations with the carrier's angular
    // acceleration (docs/dynamics.md), while `Model::energy` is the exact rotating-frame energy.
    // In the free rattle the carriers swing through the backlash, and the work of those terms
    // is the floor of about 1e-4 that the departure keeps at any step. With that work taken
    // off, what is left is the scheme's error, and it falls with the step. Measured over
    // 0.05 s, residual (departure) at a tenth, twentieth, fortieth, eightieth, 160th, 320th and
    // 640th of the internal step: 1.6e-3 (1.7e-3), 4.0e-4 (3.3e-4), 1.7e-4 (7.8e-5), 3.2e-5
    // (1.0e-4), 5.2e-6 (1.2e-4), 2.7e-6 (1.1e-4), 4.8e-7 (1.6e-4): every fourfold shorter step
    // cut the residual 10-32 times (second order, through the contact changes), while the
    // departure stayed near 1e-4. A heavier carrier confirms the cause: with 100 times the
    // plate thickness the departure itself is 3.5e-5, 3.7e-6 and 1.4e-6 at a twentieth, an
    // eightieth and a 320th. Bounds: the 320th's residual below a quarter of the 80th's (faster
    // than first order; measured 0.083), below 1e-5 (measured 2.7e-6), and the departure there
    // more than 10 times its residual (measured 40: the floor is the neglected work).
    let balance = |fraction: f64| {
        let mut m = free_model_with(fraction, None);
        let s = released(&mut m);
        energy_balance(&mut m, s, 0.05)
    };
    let (departure_80, residual_80) = balance(0.0125);
    let (departure_320, residual_320) = balance(0.003125);
    println!(
        "step / 80: departure {departure_80:.3e}, residual {residual_80:.3e}; step / 320: \
         departure {departure_320:.3e}, residual {residual_320:.3e}"
    );
    assert!(
        residual_320 < 0.25 * residual_80,
        "the residual does not fall with the step: {residual_80:.3e} -> {residual_320:.3e}"
    );
    assert!(
        residual_320 < 1e-5,
        "residual {residual_320:.3e} at a 320th of the step"
    );
    assert!(
        departure_320 > 10.0 * residual_320,
        "the departure {departure_320:.3e} is not the neglected work (residual {residual_320:.3e})"
    );
}

#[test]
fn free_vibration_conserves_energy() {
    // Released from the static deflection under 100 N.m of brake torque (every mesh, bearing and
    // shaft loaded), at rest, for 0.1 s: 50 stage-1 mesh periods at 30 Hz input, thousands of
    // periods of the highest modes. Velocity Verlet conserves a nearby energy; the measured one
    // oscillates by O((w h)^2) of the share in the modes w near the stability limit. Measured:
    // 3.8e-5 at the default internal step (w_max h = 1.5), 4.2e-7 at a tenth of it (the
    // h^2 scaling of the scheme, no drift; 2.6e-5 and 2.6e-7 before the carriers carried their
    // pins): the equations conserve energy (no sign error in the springs, the mass coupling or
    // the rotating-frame terms). Tolerances: 2.4-2.6x the measured.
    // With no backlash each mesh is a linear spring through zero (its rear flanks take over
    // where the front flanks let go), as the model's meshes were before the contact model.
    for (fraction, tol) in [(1.0, 1e-4), (0.1, 1e-6)] {
        let mut m = free_model(fraction);
        let s = released(&mut m);
        let (e0, worst) = energy_drift(&mut m, s, 0.1);
        println!("step x {fraction}: E0 = {e0:.4e} J, largest departure {worst:.2e}");
        assert!(e0 > 0.0);
        assert!(
            worst < tol,
            "step x {fraction}: energy departs by {worst:.3e}"
        );
    }
}

#[test]
fn coasting_conserves_energy() {
    // The same free system turning at 30 Hz input: now the Coriolis and centrifugal terms of
    // the rotating carrier frames work. The kinetic energy is the exact rotating-frame one; the
    // equations neglect the products of small translations with the carrier's angular
    // acceleration, so a small residue is allowed. Measured 2.2e-6; tolerance 1e-5.
    let mut m = free_model(0.1);
    let turning = Inputs {
        load_torque: LOAD,
        ..inputs()
    };
    let s = m.initial_state(&turning);
    let (e0, worst) = energy_drift(&mut m, s, 0.05);
    println!("coasting: E0 = {e0:.4e} J, largest departure {worst:.2e}");
    assert!(worst < 1e-5, "energy departs by {worst:.3e}");
}

fn run(m: &mut Model, s: &mut State, duration: f64) -> Vec<f64> {
    let mut out = m.new_outputs();
    let mut trace = Vec::new();
    for _ in 0..(duration / STEP).round() as usize {
        m.advance(s, &inputs(), STEP, &mut out).unwrap();
        trace.push(out.carrier_angular_acceleration[0]);
        trace.push(out.output_shaft_torque);
    }
    trace
}

#[test]
fn identical_runs_are_bit_identical() {
    let mut a = model(crack_half_through());
    let mut b = model(crack_half_through());
    let (mut sa, mut sb) = (a.initial_state(&inputs()), b.initial_state(&inputs()));
    let (ta, tb) = (run(&mut a, &mut sa, 0.05), run(&mut b, &mut sb, 0.05));
    assert!(ta.iter().zip(&tb).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(sa, sb);
}

#[test]
fn saved_state_continues_bit_identically() {
    let mut m = model(crack_half_through());
    let mut s = m.initial_state(&inputs());
    run(&mut m, &mut s, 0.02);
    // Serialize (bincode, as an FMU's serialized state) and restore into a fresh model.
    let saved = bincode::serialize(&s).unwrap();
    let straight = run(&mut m, &mut s, 0.02);
    let mut fresh = model(crack_half_through());
    let mut restored: State = bincode::deserialize(&saved).unwrap();
    let resumed = run(&mut fresh, &mut restored, 0.02);
    assert!(straight
        .iter()
        .zip(&resumed)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(s, restored);
}

#[test]
fn an_unstable_step_is_reported_as_divergence() {
    // Beyond the Verlet stability limit w_max h = 2 the highest mode grows without bound.
    let mut m = model(CrackLevel::HEALTHY);
    let h = 2.5 / (2.0 * std::f64::consts::PI * m.highest_natural_frequency_hz());
    m.set_internal_step(h).unwrap();
    let mut s = m.initial_state(&inputs());
    let before = s.clone();
    let mut out = m.new_outputs();
    let mut result = Ok(());
    let mut last_good = before.clone();
    for _ in 0..2000 {
        last_good = s.clone();
        result = m.advance(&mut s, &inputs(), STEP, &mut out);
        if result.is_err() {
            break;
        }
    }
    match result {
        Err(StepError::Diverged { time, cause, .. }) => {
            println!("diverged at {time} s: {cause}");
            assert!(time > 0.0);
            // The message names the body or spring, never a coordinate number (issue 16).
            let text = cause.to_string();
            assert!(!text.contains("coordinate"), "{text}");
            assert!(
                ["sun", "ring", "carrier", "planet", "rotor", "shaft"]
                    .iter()
                    .any(|body| text.contains(body)),
                "{text}"
            );
            // The state is left as it was before the failed step.
            assert_eq!(s, last_good);
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn absurd_load_is_reported_as_divergence() {
    // 1e7 N.m on a gearbox of 1 mm module: the static deflection alone is far beyond any
    // plausible tooth deflection, so the first step refuses to produce numbers.
    let mut m = model(CrackLevel::HEALTHY);
    let absurd = Inputs {
        load_torque: 1e7,
        ..inputs()
    };
    let mut s = m.initial_state(&absurd);
    let mut out = m.new_outputs();
    let r = m.advance(&mut s, &absurd, STEP, &mut out);
    // The static deflection puts the springs far beyond 0.1 mm; the check names the first it
    // finds (the stage-1 sun's bearing, deflected by the sun's mesh forces).
    match r {
        Err(StepError::Diverged {
            cause:
                Divergence::Deflection {
                    spring,
                    deflection,
                    limit,
                },
            ..
        }) => {
            println!("{spring} deflects by {deflection:e} > {limit:e}");
            assert!(deflection.abs() > limit);
            assert_eq!(
                spring,
                SpringName::Bearing {
                    body: Body::Sun { stage: 0 },
                    motion: Motion::X
                }
            );
            assert_eq!(spring.to_string(), "the x bearing of the stage-1 sun");
        }
        other => panic!("expected a spring deflecting too far, got {other:?}"),
    }
}

#[test]
fn bad_steps_are_refused() {
    let mut m = model(CrackLevel::HEALTHY);
    let mut s = m.initial_state(&inputs());
    let mut out = m.new_outputs();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        match m.advance(&mut s, &inputs(), h, &mut out) {
            Err(e @ StepError::BadStep { step }) => {
                assert!(step.to_bits() == h.to_bits());
                assert!(e.to_string().contains("communication step"), "{e}");
            }
            other => panic!("{h}: expected a bad step, got {other:?}"),
        }
    }
    let n = s.q.len();
    let mut short = s.clone();
    short.q.pop();
    assert_eq!(
        m.advance(&mut short, &inputs(), STEP, &mut out),
        Err(StepError::StateSize {
            got: n - 1,
            expected: n
        })
    );
    for h in [0.0, -1e-6, f64::NAN] {
        match m.set_internal_step(h) {
            Err(ModelError::BadInternalStep { step }) => assert!(step.to_bits() == h.to_bits()),
            other => panic!("{h}: expected a bad internal step, got {other:?}"),
        }
    }
}

/// Runs `duration` s and records every output of every step (JSON writes each number as the
/// shortest text that reads back to the same bits).
fn run_all_outputs(m: &mut Model, s: &mut State, duration: f64) -> Vec<String> {
    let mut out = m.new_outputs();
    (0..(duration / STEP).round() as usize)
        .map(|_| {
            m.advance(s, &inputs(), STEP, &mut out).unwrap();
            serde_json::to_string(&out).unwrap()
        })
        .collect()
}

#[test]
fn crack_changes_up_and_down_end_as_the_model_built_with_the_last() {
    // A run-to-failure scenario changes the crack many times (study/scenario.py), deeper and
    // back (a healthy reset): after any sequence the model is the one built with the last
    // crack, bit for bit, in every output of the steps that follow.
    let partial = |depth_fraction, width| CrackLevel {
        depth_fraction,
        width,
        through: false,
    };
    let through = |depth_fraction| CrackLevel {
        depth_fraction,
        width: 0.0,
        through: true,
    };
    let sequence = [
        partial(0.5, 5e-3),
        through(0.8),
        CrackLevel::HEALTHY,
        partial(0.25, 2.5e-3),
        through(0.8),
        partial(0.5, 5e-3),
        through(0.5),
    ];
    let mut grown = model(CrackLevel::HEALTHY);
    let mut s = grown.initial_state(&inputs());
    for crack in sequence {
        run(&mut grown, &mut s, 0.002);
        grown.set_crack(crack).unwrap();
    }
    let last = sequence[sequence.len() - 1];
    let mut built = model(last);
    assert_eq!(grown.crack(), last);
    assert_eq!(grown.contacts(), built.contacts());
    assert_eq!(
        grown.stability_limit().to_bits(),
        built.stability_limit().to_bits()
    );
    let mut s2 = s.clone();
    // More than one sun turn relative to the carrier (0.04 s at 30 Hz input, f_m1 = 500 Hz):
    // the cracked tooth meets each of the three planets.
    let a = run_all_outputs(&mut grown, &mut s, 0.045);
    let b = run_all_outputs(&mut built, &mut s2, 0.045);
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x, y, "step {i} after the crack changes");
    }
    assert_eq!(s, s2);
}

#[test]
fn a_crack_set_mid_run_acts_as_if_built_in() {
    // The FMU's crack parameters are tunable: set_crack must give exactly the model that was
    // built with that crack, from the next step on.
    let mut grown = model(CrackLevel::HEALTHY);
    let mut s = grown.initial_state(&inputs());
    run(&mut grown, &mut s, 0.02);
    grown.set_crack(crack_half_through()).unwrap();
    assert_eq!(grown.crack(), crack_half_through());
    let mut built = model(crack_half_through());
    let mut s2 = s.clone();
    let a = run(&mut grown, &mut s, 0.02);
    let b = run(&mut built, &mut s2, 0.02);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    // And a bad crack is refused with the field named, the model unchanged.
    let bad = CrackLevel {
        depth_fraction: 1.5,
        ..crack_half_through()
    };
    let err = grown.set_crack(bad).unwrap_err().to_string();
    assert!(err.contains("depth"), "{err}");
    assert_eq!(grown.crack(), crack_half_through());
}
