//! The linearised model about steady rotation, M q'' + (C + G) q' + K q = f, over the free
//! coordinates, and its undamped modes at rest: for the modal analysis (`crate::modes`) and for
//! the stability limit of the internal step (`stability`).

use super::assembly::Assembly;
use crate::cholesky::{CholeskyError, CholeskyFactor};
use nalgebra::{DMatrix, SymmetricEigen};

/// Matrices over the free coordinates (the prescribed drive removed).
#[derive(Debug, Clone)]
pub struct Linearised {
    /// Global index of each row/column.
    pub free: Vec<usize>,
    pub mass: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    /// Gyroscopic matrix (skew-symmetric) at the given carrier speeds.
    pub gyroscopic: DMatrix<f64>,
}

/// Linearises with spring stiffnesses `k` (e.g. the meshes at their mean or maximum) and the
/// carriers turning at `carrier_speeds` (rad/s, one per stage).
pub fn linearise(asm: &Assembly, k: &[f64], carrier_speeds: &[f64]) -> Linearised {
    let n = asm.layout.len;
    let mut kf = DMatrix::<f64>::zeros(n, n);
    let mut cf = DMatrix::<f64>::zeros(n, n);
    let mut gf = DMatrix::<f64>::zeros(n, n);
    asm.springs.add_to_matrix(k, &mut kf, false);
    asm.springs.add_to_matrix(k, &mut cf, true);
    for (fr, &w) in asm.frames.iter().zip(carrier_speeds) {
        for b in &fr.bodies {
            // Centrifugal softening m w^2 (K_Omega of Lin & Parker).
            kf[(b.x, b.x)] -= b.mass * w * w;
            kf[(b.y, b.y)] -= b.mass * w * w;
            // Coriolis: force 2 m w (v_y, -v_x) is -G v.
            gf[(b.x, b.y)] -= 2.0 * b.mass * w;
            gf[(b.y, b.x)] += 2.0 * b.mass * w;
            // Planet on its pin: the centrifugal load m (w + dw)^2 r_c couples the radial motion
            // to the carrier's speed, and the carrier feels -2 m r_c w zeta'.
            gf[(b.x, fr.carrier)] -= 2.0 * b.mass * b.radius * w;
            gf[(fr.carrier, b.x)] += 2.0 * b.mass * b.radius * w;
        }
    }
    let free = asm.free();
    let pick = |m: &DMatrix<f64>| m.select_rows(&free).select_columns(&free);
    Linearised {
        mass: pick(&asm.mass),
        stiffness: pick(&kf),
        damping: pick(&cf),
        gyroscopic: pick(&gf),
        free,
    }
}

/// Undamped, non-rotating eigenproblem K phi = w^2 M phi: (w^2 ascending, mass-normalised shapes
/// as columns).
pub fn undamped_modes(lin: &Linearised) -> Result<(Vec<f64>, DMatrix<f64>), CholeskyError> {
    // In the mass-normalised coordinates y = L^T q the problem is the symmetric A y = w^2 y,
    // A = L^-1 K L^-T (symmetrised against rounding), and phi = L^-T y.
    let mass = CholeskyFactor::new(&lin.mass, "mass matrix")?.normalisation()?;
    let a = mass.normalise(&lin.stiffness);
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let shapes_all = mass.denormalise(&eig.eigenvectors);
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let shapes = DMatrix::from_fn(shapes_all.nrows(), order.len(), |r, c| {
        shapes_all[(r, order[c])]
    });
    Ok((values, shapes))
}
