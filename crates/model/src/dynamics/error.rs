//! Why a model could not be built or changed (`ModelError`) and why a step failed
//! (`StepError`, with the divergence's cause in `Divergence`). Each variant carries the values
//! that went wrong and its message names the input, body or spring concerned.

use super::layout::{Coordinate, SpringName};
use crate::cholesky::CholeskyError;
use crate::description::DescriptionError;

/// Why a model could not be built or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{0}")]
    Description(#[from] DescriptionError),
    /// More coordinates or springs than the stepping buffers hold (`buffers::CAPACITY`).
    #[error(
        "the gearbox has {coordinates} coordinates and {springs} springs; at most {capacity} of \
         each are supported"
    )]
    TooLarge {
        coordinates: usize,
        springs: usize,
        capacity: usize,
    },
    /// A body's mass or inertia is not a positive number. `stage` counts from 0, as the
    /// description's `stage[i]` does.
    #[error(
        "stage[{stage}]: the {quantity} is {value} (from the lumped value or the geometry: is a \
         bore at or beyond the circle that bounds the body?)"
    )]
    BadBody {
        stage: usize,
        quantity: &'static str,
        value: f64,
    },
    /// The mass matrix over the free coordinates could not be factored.
    #[error("{0}")]
    MassMatrix(#[from] CholeskyError),
    /// The largest eigenvalue of the stiffest linearised model is not a positive number.
    #[error("the highest natural frequency is not a positive number ({omega_squared} rad^2/s^2)")]
    NoHighestFrequency { omega_squared: f64 },
    /// The eigenvalues of one substep's amplification matrix came out non-finite.
    #[error("the substep's amplification has no finite spectral radius at h = {step:e} s")]
    NoSpectralRadius { step: f64 },
    /// The Schur iteration for those eigenvalues did not converge within its cap (issue 14).
    #[error(
        "the eigenvalues of the substep's amplification did not converge in {iterations} \
         iterations at h = {step:e} s (stiffnesses and masses that span too many orders of \
         magnitude)"
    )]
    SpectralRadiusUnconverged { step: f64, iterations: usize },
    /// Shortening the internal step `tries` times never made the substep stable.
    #[error(
        "no stable internal step found down to {smallest:e} s after {tries} reductions (the \
         damping is too strong for explicit stepping)"
    )]
    NoStableStep { tries: usize, smallest: f64 },
    /// `Model::set_internal_step` got a step that is not positive and finite.
    #[error("the internal step must be positive and finite, got {step} s")]
    BadInternalStep { step: f64 },
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The state left the physics; it was put back as it was before the step.
    #[error("the integration diverged at t = {time} s: {cause}{}", undamped_hint(*.undamped))]
    Diverged {
        time: f64,
        cause: Divergence,
        /// Every element damper and every modal damper of the model is zero: with nothing to
        /// damp it, the explicit step's weak instability under the meshes' changing contact
        /// grows (docs/dynamics.md, "Without any damping"), and the message says so.
        undamped: bool,
    },
    /// The communication step is not positive and finite.
    #[error("the communication step must be positive and finite, got {step} s")]
    BadStep { step: f64 },
    /// The state's vectors do not have this model's length.
    #[error("the state has {got} coordinates, this model {expected}")]
    StateSize { got: usize, expected: usize },
    /// The communication step needs more than `MAX_SUBSTEPS` internal steps.
    #[error(
        "the step of {step} s needs {substeps:e} internal steps of at most {internal_step:e} s \
         (more than {max:e})"
    )]
    TooManySubsteps {
        step: f64,
        internal_step: f64,
        substeps: f64,
        max: f64,
    },
    /// No anti-alias filter for the sensor outputs can be designed for this step.
    #[error("the step of {step} s: {source}")]
    Filter {
        step: f64,
        source: crate::sensors::DesignError,
    },
}

/// What the divergence check found after a step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Divergence {
    /// A position or speed is NaN or infinite.
    #[error("the {quantity} of {coordinate} is not finite")]
    NotFinite {
        coordinate: Coordinate,
        /// "position" or "speed".
        quantity: &'static str,
    },
    /// A spring deflects beyond what the gears could carry.
    #[error(
        "{spring} deflects by {deflection:e} {unit} (more than the plausible {limit:e} {unit})",
        unit = .spring.deflection_unit()
    )]
    Deflection {
        spring: SpringName,
        deflection: f64,
        limit: f64,
    },
    /// A body moves faster than any plausible speed.
    #[error("{coordinate} moves at {speed:e} (more than {limit} rad/s or m/s)")]
    Speed {
        coordinate: Coordinate,
        speed: f64,
        limit: f64,
    },
}

/// What a divergence of a model without any damping adds to its message.
fn undamped_hint(undamped: bool) -> &'static str {
    if undamped {
        " (every damping ratio of this gearbox is 0: without damping the explicit step is only \
         marginally stable while the meshes' contacts change; a damping ratio of 0.001 for the \
         meshes, bearings and shafts was enough for the paper's gearbox, docs/dynamics.md \
         \"Without any damping\")"
    } else {
        ""
    }
}
