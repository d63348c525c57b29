//! Planet mesh phasing (Parker & Lin 2004, J. Mech. Des. 126): the sun-planet mesh of planet n
//! lags that of planet 0 by gamma_sn = frac(Zs psi_n / 2 pi) of a mesh cycle, the ring-planet
//! mesh by gamma_rn = frac(-Zr psi_n / 2 pi). Nothing in the model types these in: they follow
//! from the mesh coordinates of each planet. Read from the simulated mesh stiffnesses.

mod dynamics_common;
use dynamics_common::*;
use gearbox_model::description::{CrackLevel, GearboxDescription};
use std::f64::consts::PI;

/// Samples per mesh cycle of stage 1.
const PER_CYCLE: usize = 128;

/// Lag (fraction of a cycle) that best maps `k0` onto `kn`: kn(t) = k0(t - lag).
fn lag(k0: &[f64], kn: &[f64], per_cycle: usize) -> f64 {
    let span = k0.len() - per_cycle;
    let best = (0..per_cycle)
        .map(|d| {
            let err: f64 = (per_cycle..span).map(|i| (kn[i] - k0[i - d]).powi(2)).sum();
            (d, err)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    best.0 as f64 / per_cycle as f64
}

fn circular_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

#[test]
fn planet_meshes_follow_the_parker_lin_phases() {
    let desc = GearboxDescription::paper();
    let mut m = model(CrackLevel::HEALTHY);
    let inputs = inputs();
    let mut state = m.initial_state(&inputs);
    let mut out = m.new_outputs();
    let s1 = &desc.stages[0];
    let f_c1 = INPUT_HZ * f64::from(s1.sun_teeth) / f64::from(s1.sun_teeth + s1.ring_teeth);
    let f_m1 = f64::from(s1.ring_teeth) * f_c1;
    let h = 1.0 / (f_m1 * PER_CYCLE as f64);
    // Stage 2's mesh is 500 / 109.375 times slower: its cycle holds this many samples.
    let cycles = 12;
    let mut trace: Vec<Vec<f64>> = vec![Vec::new(); out.mesh_stiffness.len()];
    let f_m2 = {
        let s2 = &desc.stages[1];
        f_c1 * f64::from(s2.sun_teeth) / f64::from(s2.sun_teeth + s2.ring_teeth)
            * f64::from(s2.ring_teeth)
    };
    let per_cycle2 = (f_m1 / f_m2 * PER_CYCLE as f64).round() as usize;
    let n_samples = cycles * per_cycle2;
    for _ in 0..n_samples {
        m.advance(&mut state, &inputs, h, &mut out).unwrap();
        for (t, &k) in trace.iter_mut().zip(&out.mesh_stiffness) {
            t.push(k);
        }
    }
    // Mesh order: per stage, sun-planet meshes then ring-planet meshes.
    let mut first = 0;
    for (si, s) in desc.stages.iter().enumerate() {
        let n = s.planets as usize;
        let per = if si == 0 { PER_CYCLE } else { per_cycle2 };
        // Stage 2's mesh frequency is not a whole multiple of the sampling: allow a sample of
        // its own cycle on top of one of ours.
        let tol = 1.5 / per as f64;
        for p in 1..n {
            let psi = 2.0 * PI * p as f64 / n as f64;
            let gs = (f64::from(s.sun_teeth) * psi / (2.0 * PI)).rem_euclid(1.0);
            let gr = (-f64::from(s.ring_teeth) * psi / (2.0 * PI)).rem_euclid(1.0);
            let ls = lag(&trace[first], &trace[first + p], per);
            let lr = lag(&trace[first + n], &trace[first + n + p], per);
            println!("stage {} planet {p}: sun lag {ls:.4} (gamma {gs:.4}), ring lag {lr:.4} (gamma {gr:.4})", si + 1);
            assert!(
                circular_gap(ls, gs) <= tol,
                "stage {} planet {p} sun mesh",
                si + 1
            );
            assert!(
                circular_gap(lr, gr) <= tol,
                "stage {} planet {p} ring mesh",
                si + 1
            );
        }
        first += 2 * n;
    }
}
