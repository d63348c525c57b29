//! The linearised model about steady rotation, M q'' + (C + G) q' + K q = f, over the free
//! coordinates: for the modal analysis and for the highest natural frequency that sets the
//! internal step.

use super::core::Core;
use nalgebra::{DMatrix, Schur, SymmetricEigen};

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
pub fn linearise(core: &Core, k: &[f64], carrier_speeds: &[f64]) -> Linearised {
    let asm = &core.asm;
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
pub fn undamped_modes(lin: &Linearised) -> Result<(Vec<f64>, DMatrix<f64>), String> {
    let chol = lin
        .mass
        .clone()
        .cholesky()
        .ok_or("the mass matrix is not positive definite")?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or("the Cholesky factor of the mass matrix is singular")?;
    let a = &linv * &lin.stiffness * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let shapes_all = linv.transpose() * &eig.eigenvectors;
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let shapes = DMatrix::from_fn(shapes_all.nrows(), order.len(), |r, c| {
        shapes_all[(r, order[c])]
    });
    Ok((values, shapes))
}

/// One leapfrog substep of length `h` on the linearised model at rest, as the stepping loop
/// takes it (`stepping.rs`: the damping force uses the half-step velocity):
/// v' = v - h M^-1 (K q + C v), q' = q + h v'. In the variables (q, u = h v), whose entries
/// are all of order one (so that the eigenvalues come out to rounding), (q, u) -> G (q, u) with
/// G = [[I - h^2 A, I - h B], [-h^2 A, I - h B]], A = M^-1 K, B = M^-1 C.
/// Returns the spectral radius of G: above 1, some mode grows from substep to substep.
pub fn leapfrog_spectral_radius(lin: &Linearised, h: f64) -> Result<f64, String> {
    let n = lin.mass.nrows();
    let chol = lin
        .mass
        .clone()
        .cholesky()
        .ok_or("the mass matrix is not positive definite")?;
    let a = chol.solve(&lin.stiffness);
    let b = chol.solve(&lin.damping);
    let id = DMatrix::<f64>::identity(n, n);
    let damped = &id - &b * h;
    let stiff = &a * (h * h);
    let mut g = DMatrix::<f64>::zeros(2 * n, 2 * n);
    g.view_mut((0, 0), (n, n)).copy_from(&(&id - &stiff));
    g.view_mut((0, n), (n, n)).copy_from(&damped);
    g.view_mut((n, 0), (n, n)).copy_from(&(-&stiff));
    g.view_mut((n, n), (n, n)).copy_from(&damped);
    // Bounded QR iteration: nalgebra's `complex_eigenvalues` iterates without a cap and never
    // returns on matrices it cannot deflate (entries spanning too many orders of magnitude,
    // issue 14 finding 2). LAPACK's rule for the Hessenberg QR (dhseqr: 30 iterations per
    // eigenvalue, at least 10 eigenvalues' worth) caps it; the iterations are the same as
    // before, so a converging case gives the same eigenvalues.
    let dim = 2 * n;
    let max_iterations = 30 * dim.max(10);
    let schur = Schur::try_new(g, f64::EPSILON, max_iterations).ok_or_else(|| {
        format!(
            "the eigenvalues of the substep's amplification did not converge in \
             {max_iterations} iterations at h = {h:e} s (stiffnesses and masses that span \
             too many orders of magnitude)"
        )
    })?;
    let radius = schur
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    if radius.is_finite() {
        Ok(radius)
    } else {
        Err(format!(
            "the substep's amplification has no finite spectral radius at h = {h:e} s"
        ))
    }
}

/// Modal estimate of the leapfrog stability limit: a mode of frequency w and damping ratio z
/// (from the diagonal of the modal damping matrix Phi^T C Phi) is stable for
/// w h < 2 (sqrt(1 + z^2) - z); the smallest such h over the modes. `values`, `shapes`: the
/// undamped modes (`undamped_modes`). Coupling through the off-diagonal modal damping is left
/// to the spectral-radius check (`leapfrog_spectral_radius`).
pub fn modal_step_limit(lin: &Linearised, values: &[f64], shapes: &DMatrix<f64>) -> f64 {
    let top = values.iter().copied().fold(0.0, f64::max);
    let modal_damping = shapes.transpose() * &lin.damping * shapes;
    values
        .iter()
        .enumerate()
        // Rigid-body modes (w ~ 0) set no limit.
        .filter(|&(_, &w2)| w2 > 1e-12 * top)
        .map(|(i, &w2)| {
            let w = w2.sqrt();
            let z = modal_damping[(i, i)].max(0.0) / (2.0 * w);
            2.0 * ((1.0 + z * z).sqrt() - z) / w
        })
        .fold(f64::INFINITY, f64::min)
}
