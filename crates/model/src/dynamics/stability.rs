//! The stability limit of the internal step: the largest substep for which the stepping scheme
//! (leapfrog with the half-step damping force, `stepping.rs`) is stable on the stiffest
//! linearised model, from a modal estimate checked and shortened by the spectral radius of the
//! substep's amplification matrix (docs/dynamics.md).

use super::error::ModelError;
use super::linearised::{undamped_modes, Linearised};
use crate::cholesky::CholeskyFactor;
use nalgebra::DMatrix;

/// Fraction of the stability limit of the stepping scheme used as the internal step:
/// h_max = STEP_SAFETY x h_limit, h_limit the largest substep for which leapfrog with the
/// half-step damping force is stable on the linearised model at maximum mesh stiffness
/// (`Model::stability_limit`; velocity Verlet alone is stable for omega h < 2). The 5 %
/// margin covers what the linearisation leaves out: the gyroscopic and centrifugal terms at
/// speed (the carriers turn at 1/10 000 of omega_max in the paper's gearbox) and the brake's
/// smooth sign. Convergence at this step: `tests/dynamics_convergence.rs`.
pub const STEP_SAFETY: f64 = 0.95;

/// Largest spectral radius of one substep's amplification accepted as stable: undamped modes
/// sit on the unit circle, and a rigid-body mode's double eigenvalue 1 is resolved only to
/// about the square root of the rounding error.
const STABLE_RADIUS: f64 = 1.0 + 1e-6;

/// How often the modal estimate is shortened (by 10 % each time) before giving up: after 40
/// reductions the step is 1.5 % of the estimate (0.9^40), so the damping, not the stiffness,
/// limits it and explicit stepping is the wrong scheme for the model.
const MAX_REDUCTIONS: usize = 40;

/// The step figures of a model (`Model::highest_natural_frequency_hz`, `stability_limit`,
/// `internal_step`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimit {
    /// Highest natural frequency of the stiffest linearised model, rad/s.
    pub omega_max: f64,
    /// Stability limit of the internal step, s.
    pub h_limit: f64,
    /// The internal step, STEP_SAFETY x h_limit, s.
    pub h_max: f64,
}

/// omega_max, the stability limit and the internal step of the linearised model `lin` (the
/// stiffest: every mesh at its maximum stiffness): the modal estimate of the limit (each mode's
/// w h < 2 (sqrt(1 + z^2) - z)), then the step checked by the spectral radius of the substep's
/// amplification, which also sees the damping's coupling of the modes, and shortened until it
/// passes.
pub fn step_limit(lin: &Linearised) -> Result<StepLimit, ModelError> {
    let (w2, shapes) = undamped_modes(lin)?;
    let top = w2.iter().copied().fold(0.0, f64::max);
    if !(top.is_finite() && top > 0.0) {
        return Err(ModelError::NoHighestFrequency { omega_squared: top });
    }
    let mass = CholeskyFactor::new(&lin.mass, "mass matrix")?;
    let mut limit = modal_step_limit(lin, &w2, &shapes);
    let mut tried = f64::NAN;
    for _ in 0..MAX_REDUCTIONS {
        tried = STEP_SAFETY * limit;
        let radius = leapfrog_spectral_radius(lin, &mass, tried)?;
        if radius <= STABLE_RADIUS {
            return Ok(StepLimit {
                omega_max: top.sqrt(),
                h_limit: limit,
                h_max: STEP_SAFETY * limit,
            });
        }
        limit *= 0.9;
    }
    Err(ModelError::NoStableStep {
        tries: MAX_REDUCTIONS,
        smallest: tried,
    })
}

/// One leapfrog substep of length `h` on the linearised model at rest, as the stepping loop
/// takes it (`stepping.rs`: the damping force uses the half-step velocity):
/// v' = v - h M^-1 (K q + C v), q' = q + h v'. In the variables (q, u = h v), whose entries
/// are all of order one (so that the eigenvalues come out to rounding), (q, u) -> G (q, u) with
/// G = [[I - h^2 A, I - h B], [-h^2 A, I - h B]], A = M^-1 K, B = M^-1 C.
/// Returns the spectral radius of G: above 1, some mode grows from substep to substep.
pub fn leapfrog_spectral_radius(
    lin: &Linearised,
    mass: &CholeskyFactor,
    h: f64,
) -> Result<f64, ModelError> {
    let n = lin.mass.nrows();
    let a = mass.solve(&lin.stiffness);
    let b = mass.solve(&lin.damping);
    let id = DMatrix::<f64>::identity(n, n);
    let damped = &id - &b * h;
    let stiff = &a * (h * h);
    let mut g = DMatrix::<f64>::zeros(2 * n, 2 * n);
    g.view_mut((0, 0), (n, n)).copy_from(&(&id - &stiff));
    g.view_mut((0, n), (n, n)).copy_from(&damped);
    g.view_mut((n, 0), (n, n)).copy_from(&(-&stiff));
    g.view_mut((n, n), (n, n)).copy_from(&damped);
    let radius = g
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    if radius.is_finite() {
        Ok(radius)
    } else {
        Err(ModelError::NoSpectralRadius { step: h })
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
