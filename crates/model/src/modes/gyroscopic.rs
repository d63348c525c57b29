//! Turning gearbox: M q'' + G q' + K q = 0 (damping left out: natural frequencies), written as
//! the first-order system z' = A z, z = (q, q'), A = [[0, I], [-M^-1 K, -M^-1 G]], solved with
//! faer's general eigendecomposition. Eigenvalues come as +-i w pairs; the one with w > 0 is kept.
//! faer rather than nalgebra here: the shapes need the eigenvectors of a general (non-symmetric)
//! real matrix, and nalgebra 0.33 gives only its eigenvalues (`complex_eigenvalues`, from the
//! Schur form; its general `Eigen` is not compiled in). The mass normalisation is
//! `crate::cholesky`, as in the rest of the model.

use super::ModesError;
use crate::cholesky::CholeskyFactor;
use crate::dynamics::linearised::Linearised;

/// (frequencies in Hz, real shapes over the free coordinates) of `lin`, linearised at
/// `input_speed` (rad/s, for the error message).
pub fn modes(lin: &Linearised, input_speed: f64) -> Result<(Vec<f64>, Vec<Vec<f64>>), ModesError> {
    let n = lin.mass.nrows();
    // Mass-normalised coordinates y = L^T q (M = L L^T) and velocities scaled by a reference
    // frequency, so that every block of A is of order one (the solver's accuracy depends on it).
    let mass = CholeskyFactor::new(&lin.mass, "mass matrix")?.normalisation()?;
    let kt = mass.normalise(&lin.stiffness);
    let gt = mass.normalise(&lin.gyroscopic);
    let w_ref = (kt.trace() / n as f64).abs().sqrt().max(1.0);
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |r, c| match (r < n, c < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(c - n == r)) * w_ref,
        (false, true) => -kt[(r - n, c)] / w_ref,
        (false, false) => -gt[(r - n, c - n)],
    });
    // faer's only failure is the QR iteration not converging (`EvdError::NoConvergence`).
    let eig = a.eigen().map_err(|_| ModesError::NoConvergence {
        size: 2 * n,
        input_speed,
    })?;
    let s = eig.S().column_vector();
    let u = eig.U();
    let mut found = Vec::new();
    for k in 0..2 * n {
        let lambda = s[k];
        // Keep one of each conjugate pair; rigid-body (zero) modes come as repeated zeros, keep
        // them once per pair as well by taking im >= 0 and every second zero.
        if lambda.im < 0.0 {
            continue;
        }
        // Turn the complex shape so that its largest entry is real, then keep the real part
        // (exact for the standing part of the mode; the classification uses the moduli anyway).
        // Largest entry of the velocity-free half (the y part).
        let big = (0..n)
            .max_by(|&a, &b| u[(a, k)].norm().total_cmp(&u[(b, k)].norm()))
            .unwrap_or(0);
        let z0 = u[(big, k)];
        let turn = z0.conj() / z0.norm().max(f64::MIN_POSITIVE);
        // Back to q = L^-T y, real and imaginary parts separately.
        let re = nalgebra::DVector::from_fn(n, |r, _| (u[(r, k)] * turn).re);
        let im = nalgebra::DVector::from_fn(n, |r, _| (u[(r, k)] * turn).im);
        let (qr, qi) = (mass.denormalise_vector(&re), mass.denormalise_vector(&im));
        let shape: Vec<f64> = (0..n)
            .map(|r| qr[r].hypot(qi[r]) * if qr[r] < 0.0 { -1.0 } else { 1.0 })
            .collect();
        found.push((lambda.im / (2.0 * std::f64::consts::PI), shape));
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Zero eigenvalues (rigid-body rotation) appear twice with im = 0: keep n modes in all.
    found.truncate(n);
    Ok(found.into_iter().unzip())
}
