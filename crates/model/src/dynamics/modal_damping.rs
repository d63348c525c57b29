//! Modal damping: a damping ratio per elastic mode of the linearised gearbox at rest, every mesh
//! at its cycle-mean stiffness and the drive end held (the modes `gearbox modes` lists), added
//! to the element dampers of the springs as the constant matrix
//! C_modal = sum over the damped modes i of c_i w_i w_i^T, c_i = 2 zeta_i omega_i,
//! w_i = T^T M phi_i (phi_i mass-normalised). T maps the velocities to their deformation part,
//! v - r v_drive, r the rigid rotation at unit drive speed (kinematic speeds, ring held), so a
//! gearbox turning rigidly feels no drag (C_modal r = 0) at any drive and the undamped
//! frequencies do not move (it is a damping matrix only). Equations: docs/dynamics.md.
//!
//! Which ratio each mode gets (`description::ModalDamping`): for the modes below `band_hz`,
//! - the flexible bodies' own damping carried into the mode by its modal strain energy
//!   (Johnson & Kienholz 1982, AIAA J. 20(9)): zeta_body x the share of the mode's strain energy
//!   stored in the elastic-body compliances (`Assembly::flexible_share`);
//! - then a floor: where the element dampers and the bodies give less than `floor_ratio`, the
//!   difference.
//!
//! In the loop: one gather (w_i . v for every damped mode) and one scatter per evaluation, in
//! blocks of eight modes laid out coordinate by coordinate so that both run two lanes at a time
//! (1850 instructions per evaluation for the default gearbox's 8 damped modes), on every
//! substep with the half-step velocity like the element dampers. Evaluating them on fewer
//! substeps (weighted impulses) was measured and dropped: any schedule of impulses mixes with
//! the mesh-stiffness variation into spurious lines in the band (docs/performance.md).

use super::assembly::Assembly;
use super::buffers::{byte, CAPACITY};
use super::linearised::{linearise, undamped_modes, Linearised};
use crate::cholesky::CholeskyError;
use crate::description::ModalDamping;
use nalgebra::DMatrix;
use std::f64::consts::TAU;

/// Modes per block of the gather and scatter.
const BLOCK: usize = 8;

/// One elastic mode of the held gearbox below the band, and the damping it gets.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DampedMode {
    /// Undamped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio from the element dampers alone (phi^T C phi / 2 omega).
    pub element_ratio: f64,
    /// Share of the mode's strain energy stored in the elastic-body compliances.
    pub flexible_share: f64,
    /// Damping ratio the modal damping adds.
    pub added_ratio: f64,
}

/// Eight damped modes: their w entries coordinate by coordinate (only the coordinates where one
/// of them is not zero), and their coefficients c_i (0 for a padding slot).
#[derive(Debug, Clone, PartialEq)]
struct Block {
    index: Vec<u8>,
    w: Vec<[f64; BLOCK]>,
    c: [f64; BLOCK],
}

/// The modal dampers of a model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModalDampers {
    /// Every elastic mode below the band, damped or not (for reports).
    pub modes: Vec<DampedMode>,
    blocks: Vec<Block>,
    /// The w_i of the damped modes over all coordinates, and c_i (for the matrices).
    vectors: Vec<(f64, Vec<f64>)>,
}

/// Entries of w below this fraction of its largest are the rounding of an exact zero (a
/// rotational mode's central translations): left out of the loop.
const ZERO: f64 = 1e-13;

impl ModalDampers {
    /// The modal dampers of `asm` with the `rules` (`flexible` false: no elastic bodies).
    pub fn new(
        asm: &Assembly,
        rules: &ModalDamping,
        flexible: bool,
    ) -> Result<Self, CholeskyError> {
        let held = held_linearisation(asm);
        if held.mass.nrows() == 0 {
            return Ok(Self::default());
        }
        let (w2, phi) = undamped_modes(&held)?;
        let top = w2.iter().copied().fold(0.0, f64::max);
        let rigid = rigid_rotation(asm);
        let n = asm.layout.len;
        let mut modes = Vec::new();
        let mut vectors = Vec::new();
        for (i, &x) in w2.iter().enumerate() {
            let omega = x.max(0.0).sqrt();
            let frequency_hz = omega / TAU;
            // Rigid-body modes (a free member of a published system) are not elastic.
            if x <= 1e-12 * top || x.is_nan() || frequency_hz >= rules.band_hz {
                continue;
            }
            let shape = phi.column(i);
            let element_ratio = (shape.transpose() * &held.damping * shape)[(0, 0)] / (2.0 * omega);
            let mut full = vec![0.0; n];
            for (&g, &x) in held.free.iter().zip(shape.iter()) {
                full[g] = x;
            }
            let flexible_share = if flexible {
                strain_share(asm, &full) / x
            } else {
                0.0
            };
            let body = rules.flexible_body_ratio * flexible_share;
            let added_ratio = body + (rules.floor_ratio - element_ratio - body).max(0.0);
            modes.push(DampedMode {
                frequency_hz,
                element_ratio,
                flexible_share,
                added_ratio,
            });
            if added_ratio > 0.0 {
                // w = T^T M phi: M phi on the held coordinates, and the drive's entry
                // -r . (M phi) (the modal velocity of v - r v_drive).
                let mphi = &held.mass * shape;
                let mut w = vec![0.0; n];
                for (&g, &x) in held.free.iter().zip(mphi.iter()) {
                    w[g] = x;
                }
                let drive = asm.layout.drive;
                w[drive] = -held
                    .free
                    .iter()
                    .zip(mphi.iter())
                    .map(|(&g, &x)| rigid[g] * x)
                    .sum::<f64>();
                vectors.push((2.0 * added_ratio * omega, w));
            }
        }
        let blocks = vectors
            .chunks(BLOCK)
            .map(|chunk| {
                let big = chunk
                    .iter()
                    .flat_map(|(_, w)| w.iter())
                    .fold(0.0f64, |a, x| a.max(x.abs()));
                let index: Vec<usize> = (0..n)
                    .filter(|&j| chunk.iter().any(|(_, w)| w[j].abs() > ZERO * big))
                    .collect();
                let w = index
                    .iter()
                    .map(|&j| std::array::from_fn(|k| chunk.get(k).map_or(0.0, |(_, w)| w[j])))
                    .collect();
                Block {
                    index: index.into_iter().map(byte).collect(),
                    w,
                    c: std::array::from_fn(|k| chunk.get(k).map_or(0.0, |(c, _)| *c)),
                }
            })
            .collect();
        Ok(ModalDampers {
            modes,
            blocks,
            vectors,
        })
    }

    /// Whether any mode is damped (a block with a coefficient).
    pub fn damps_any(&self) -> bool {
        self.blocks.iter().any(|b| b.c.iter().any(|&c| c != 0.0))
    }

    /// Adds the modal damping forces -C_modal v to `force`.
    #[inline]
    pub fn add_forces(&self, v: &[f64; CAPACITY], force: &mut [f64; CAPACITY]) {
        for b in &self.blocks {
            let mut eta = [0.0; BLOCK];
            for (&j, w) in b.index.iter().zip(&b.w) {
                let vj = v[usize::from(j)];
                for k in 0..BLOCK {
                    eta[k] += w[k] * vj;
                }
            }
            let s: [f64; BLOCK] = std::array::from_fn(|k| b.c[k] * eta[k]);
            for (&j, w) in b.index.iter().zip(&b.w) {
                // Summed as a tree of lane-wise halves (not left to right), so that the
                // products and the first additions run two lanes at a time.
                let mut p: [f64; BLOCK] = std::array::from_fn(|k| w[k] * s[k]);
                let mut half = BLOCK / 2;
                while half > 0 {
                    for k in 0..half {
                        p[k] += p[k + half];
                    }
                    half /= 2;
                }
                force[usize::from(j)] -= p[0];
            }
        }
    }

    /// Adds C_modal over the coordinates `free` (rows and columns in that order) to `m`.
    pub fn add_to_matrix(&self, free: &[usize], m: &mut DMatrix<f64>) {
        for (c, w) in &self.vectors {
            for (a, &i) in free.iter().enumerate() {
                if w[i] == 0.0 {
                    continue;
                }
                for (b, &j) in free.iter().enumerate() {
                    m[(a, b)] += c * w[i] * w[j];
                }
            }
        }
    }
}

/// The linearised model at rest, meshes at their mean stiffness, over the free coordinates less
/// the drive: the gearbox with its drive end held.
fn held_linearisation(asm: &Assembly) -> Linearised {
    let mut k = asm.springs.k.clone();
    for m in &asm.meshes {
        k[m.spring] = m.mean_stiffness;
    }
    let lin = linearise(asm, &k, &vec![0.0; asm.layout.stages.len()]);
    let keep: Vec<usize> = (0..lin.free.len())
        .filter(|&a| lin.free[a] != asm.layout.drive)
        .collect();
    let pick = |m: &DMatrix<f64>| m.select_rows(&keep).select_columns(&keep);
    Linearised {
        free: keep.iter().map(|&a| lin.free[a]).collect(),
        mass: pick(&lin.mass),
        stiffness: pick(&lin.stiffness),
        damping: pick(&lin.damping),
        gyroscopic: pick(&lin.gyroscopic),
    }
}

/// Speeds of the rigid rotation at unit drive speed (ring held, no deflection): the drive and
/// the stage-1 sun at 1, each carrier at its kinematic ratio, each planet at its absolute
/// speed, each next sun and the load at the speed of the carrier driving it.
pub(super) fn rigid_rotation(asm: &Assembly) -> Vec<f64> {
    let l = &asm.layout;
    let mut r = vec![0.0; l.len];
    r[l.drive] = 1.0;
    let mut sun = 1.0;
    for (st, b) in l.stages.iter().zip(&asm.bodies) {
        let carrier = sun * b.carrier_over_sun();
        r[st.sun()[2]] = sun;
        r[st.carrier()[2]] = carrier;
        for p in 0..st.planets {
            r[st.planet(p)[2]] = b.planet_speed(sun, carrier);
        }
        sun = carrier;
    }
    r[l.load] = sun;
    r
}

/// Strain energy 2 U = sum over the springs of share x k (g . q)^2 stored in the elastic-body
/// compliances at the deflection `q` (meshes at their mean stiffness).
fn strain_share(asm: &Assembly, q: &[f64]) -> f64 {
    let mut k = asm.springs.k.clone();
    for m in &asm.meshes {
        k[m.spring] = m.mean_stiffness;
    }
    asm.flexible_share
        .iter()
        .enumerate()
        .filter(|(_, &share)| share > 0.0)
        .map(|(s, &share)| share * k[s] * asm.springs.deflection(s, q).powi(2))
        .sum()
}
