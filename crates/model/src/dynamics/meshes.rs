//! The time-varying mesh springs: where each mesh coordinate comes from and how its stiffness
//! is read from the pair tables (convention in `stiffness/mod.rs`).

use crate::stiffness::{PairTable, StageTables};
use std::f64::consts::PI;

/// One sun-planet or ring-planet mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Spring number in `Springs`.
    pub spring: usize,
    pub stage: usize,
    pub ring: bool,
    /// Mesh coordinate x = scale (q[plus] - q[minus]) + offset, in base pitches.
    pub plus: usize,
    pub minus: usize,
    pub scale: f64,
    pub offset: f64,
    /// Sun tooth count and cracked tooth, for the cracked stage's sun meshes.
    pub cracked_tooth: Option<(i64, i64)>,
    /// Mean and maximum stiffness over a mesh cycle (healthy table), N/m.
    pub mean_stiffness: f64,
    pub max_stiffness: f64,
    /// The mesh stiffness tabulated over its period (see `MeshCurve`).
    pub curve: MeshCurve,
}

/// Samples per mesh cycle of the tabulated mesh stiffness. The pair tables are piecewise linear
/// with about 40 samples per cycle, so 1024 reproduces them except within 1/1024 of a cycle of
/// the engagement jumps (2 microseconds at the 500 Hz stage-1 mesh frequency, about one
/// internal step).
pub const CURVE_SAMPLES_PER_CYCLE: usize = 1024;

/// Mesh stiffness over one period of the mesh coordinate (one cycle when healthy; Zs cycles for
/// a sun mesh of the cracked stage, the cracked tooth coming round once per sun turn relative
/// to the carrier), read by linear interpolation (`mesh_lookup::MeshLookup`): the stepping loop pays
/// one table read per mesh instead of summing the pairs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshCurve {
    /// cycles x CURVE_SAMPLES_PER_CYCLE samples, then the first one again (periodic closure).
    pub samples: Vec<f64>,
    pub cycles: f64,
}

impl MeshCurve {
    fn build(cycles: usize, k: impl Fn(f64) -> f64) -> Self {
        let n = cycles * CURVE_SAMPLES_PER_CYCLE;
        let mut samples: Vec<f64> = (0..n)
            .map(|i| k(i as f64 / CURVE_SAMPLES_PER_CYCLE as f64))
            .collect();
        // Closing sample equals the first (periodic), so interpolation never wraps.
        samples.push(samples[0]);
        MeshCurve {
            samples,
            cycles: cycles as f64,
        }
    }
}

impl Mesh {
    /// Sun-planet mesh of planet at `psi`: x = Zs (theta_s - theta_c - psi) / 2 pi.
    pub fn sun(stage: usize, spring: usize, sun: usize, carrier: usize, zs: u32, psi: f64) -> Self {
        let z = f64::from(zs);
        Mesh {
            spring,
            stage,
            ring: false,
            plus: sun,
            minus: carrier,
            scale: z / (2.0 * PI),
            offset: -z * psi / (2.0 * PI),
            cracked_tooth: None,
            mean_stiffness: 0.0,
            max_stiffness: 0.0,
            curve: MeshCurve::default(),
        }
    }

    /// Ring-planet mesh: x = Zr (theta_c - theta_r + psi) / 2 pi + ring_phase_offset.
    pub fn ring(
        stage: usize,
        spring: usize,
        carrier: usize,
        ring: usize,
        zr: u32,
        psi: f64,
        phase_offset: f64,
    ) -> Self {
        let z = f64::from(zr);
        Mesh {
            spring,
            stage,
            ring: true,
            plus: carrier,
            minus: ring,
            scale: z / (2.0 * PI),
            offset: z * psi / (2.0 * PI) + phase_offset,
            cracked_tooth: None,
            mean_stiffness: 0.0,
            max_stiffness: 0.0,
            curve: MeshCurve::default(),
        }
    }

    #[inline]
    pub fn coordinate(&self, q: &[f64]) -> f64 {
        self.scale * (q[self.plus] - q[self.minus]) + self.offset
    }

    /// Stiffness at the coordinate `x`.
    #[inline]
    pub fn stiffness_at(&self, x: f64, tables: &StageTables) -> f64 {
        if self.ring {
            let t = &tables.ring_planet;
            return t.mesh(x, t, |_| false);
        }
        match self.cracked_tooth {
            // Pair k engages sun tooth (-k) mod Zs (stiffness/mod.rs).
            Some((zs, tooth)) => tables.sun_planet.mesh(x, &tables.sun_planet_cracked, |k| {
                (-k).rem_euclid(zs) == tooth
            }),
            None => {
                let t = &tables.sun_planet;
                t.mesh(x, t, |_| false)
            }
        }
    }

    /// Tabulates the mesh stiffness over its period from the pair tables.
    pub fn build_curve(&mut self, tables: &StageTables) {
        let cycles = match self.cracked_tooth {
            Some((zs, _)) => zs as usize,
            None => 1,
        };
        self.curve = MeshCurve::build(cycles, |x| self.stiffness_at(x, tables));
    }

    /// Fills the mean and maximum over one mesh cycle of the healthy table (the maximum also
    /// over the cracked table, which is never stiffer but is checked anyway).
    pub fn set_cycle_statistics(&mut self, tables: &StageTables) {
        const SAMPLES: usize = 512;
        let healthy: &PairTable = if self.ring {
            &tables.ring_planet
        } else {
            &tables.sun_planet
        };
        let mut sum = 0.0;
        let mut max: f64 = 0.0;
        for i in 0..SAMPLES {
            let x = i as f64 / SAMPLES as f64;
            let k = healthy.mesh(x, healthy, |_| false);
            sum += k;
            max = max.max(k);
            if !self.ring {
                let c = &tables.sun_planet_cracked;
                max = max.max(c.mesh(x, c, |_| false));
            }
        }
        self.mean_stiffness = sum / SAMPLES as f64;
        self.max_stiffness = max;
    }
}
