//! The Cholesky factor M = L L^T of a symmetric positive-definite matrix (the mass matrix over
//! the free coordinates) and what the model computes from it: M^-1 and M^-1 B by triangular
//! solves (the stepping loop's M^-1, the stability check's M^-1 K and M^-1 C), and the
//! mass normalisation L^-1 A L^-T and L^-T y of the modal analysis and the step limit.
//!
//! The normalisation forms L^-1 once, explicitly, as the modal code always has: substituting
//! two triangular solves for it was measured to move the natural frequencies by up to 6.6e-13
//! (relative) and to flip the arbitrary sign of some mode shapes in `gearbox modes`, a change of
//! output this module does not make (docs/model.md). For the model's 40-60 coordinates the
//! explicit inverse costs nothing that matters.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

/// Why a matrix could not be factored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CholeskyError {
    /// A pivot of the factorisation was not positive: the matrix (named by `matrix`) has a
    /// zero or negative mass or inertia, or a singular coupling.
    #[error("the {matrix} ({size} x {size}) is not positive definite")]
    NotPositiveDefinite { matrix: &'static str, size: usize },
    /// The factor L could not be inverted (a pivot underflowed).
    #[error("the Cholesky factor of the {matrix} ({size} x {size}) is singular")]
    SingularFactor { matrix: &'static str, size: usize },
}

/// M = L L^T, L lower triangular with a positive diagonal.
#[derive(Debug, Clone)]
pub struct CholeskyFactor {
    factor: Cholesky<f64, Dyn>,
    /// What the matrix is, for messages.
    matrix: &'static str,
}

/// The mass normalisation y = L^T q, in which the mass matrix is the identity.
#[derive(Debug, Clone)]
pub struct Normalisation {
    /// L^-1.
    l_inverse: DMatrix<f64>,
}

impl CholeskyFactor {
    /// Factors the symmetric matrix `m` (its lower triangle is read); `matrix` names it in the
    /// error.
    pub fn new(m: &DMatrix<f64>, matrix: &'static str) -> Result<Self, CholeskyError> {
        m.clone()
            .cholesky()
            .map(|factor| CholeskyFactor { factor, matrix })
            .ok_or(CholeskyError::NotPositiveDefinite {
                matrix,
                size: m.nrows(),
            })
    }

    /// Number of rows of M.
    pub fn size(&self) -> usize {
        self.factor.l_dirty().nrows()
    }

    /// M^-1 B (two triangular solves per column of `b`).
    pub fn solve(&self, b: &DMatrix<f64>) -> DMatrix<f64> {
        self.factor.solve(b)
    }

    /// M^-1, dense (the solve of the identity).
    pub fn inverse(&self) -> DMatrix<f64> {
        self.factor.inverse()
    }

    /// L^-1, for the mass normalisation (see the module docs for why it is explicit).
    pub fn normalisation(&self) -> Result<Normalisation, CholeskyError> {
        self.factor
            .l()
            .try_inverse()
            .map(|l_inverse| Normalisation { l_inverse })
            .ok_or(CholeskyError::SingularFactor {
                matrix: self.matrix,
                size: self.size(),
            })
    }
}

impl Normalisation {
    /// L^-1 A L^-T: the matrix of `a` (stiffness, gyroscopic) in the mass-normalised
    /// coordinates.
    pub fn normalise(&self, a: &DMatrix<f64>) -> DMatrix<f64> {
        &self.l_inverse * a * self.l_inverse.transpose()
    }

    /// q = L^-T y for the columns of `y` (shapes back to the physical coordinates).
    pub fn denormalise(&self, y: &DMatrix<f64>) -> DMatrix<f64> {
        self.l_inverse.transpose() * y
    }

    /// q = L^-T y for one vector.
    pub fn denormalise_vector(&self, y: &DVector<f64>) -> DVector<f64> {
        self.l_inverse.transpose() * y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mass matrix of the model's shape: a diagonal with one carrier row coupled to two
    /// planets (M[c, e] = m r_c, M[c, c] = I_c + 2 m r_c^2), values of the paper's size.
    fn mass() -> DMatrix<f64> {
        let (m, rc, ic) = (0.3, 0.05, 0.02);
        let mut a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            1.2,
            ic + 2.0 * m * rc * rc,
            m,
            m,
            4e-4,
        ]));
        for e in [2, 3] {
            a[(1, e)] = m * rc;
            a[(e, 1)] = m * rc;
        }
        a
    }

    fn close(a: &DMatrix<f64>, b: &DMatrix<f64>) -> bool {
        (a - b).amax() <= 1e-12 * b.amax()
    }

    #[test]
    fn the_solves_match_the_dense_inverse() {
        let m = mass();
        let f = CholeskyFactor::new(&m, "mass matrix").unwrap();
        let inv = m.clone().try_inverse().unwrap();
        assert_eq!(f.size(), 5);
        assert!(close(&f.inverse(), &inv));
        let b = DMatrix::from_fn(5, 3, |r, c| (r as f64 + 1.0) * (c as f64 - 1.5));
        assert!(close(&f.solve(&b), &(&inv * &b)));
        let l = m.clone().cholesky().unwrap().l();
        let linv = l.clone().try_inverse().unwrap();
        let norm = f.normalisation().unwrap();
        assert!(close(&norm.l_inverse, &linv));
        // Normalised, M itself is the identity, and L^-T (L^T q) = q.
        assert!(close(&norm.normalise(&m), &DMatrix::identity(5, 5)));
        let y = l.transpose() * &b;
        assert!(close(&norm.denormalise(&y), &b));
        let y0 = y.column(0).into_owned();
        assert!(close(
            &DMatrix::from_column_slice(5, 1, norm.denormalise_vector(&y0).as_slice()),
            &DMatrix::from_column_slice(5, 1, b.column(0).as_slice())
        ));
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_named() {
        let mut m = mass();
        m[(4, 4)] = -1.0;
        let e = CholeskyFactor::new(&m, "mass matrix").unwrap_err();
        assert_eq!(
            e,
            CholeskyError::NotPositiveDefinite {
                matrix: "mass matrix",
                size: 5
            }
        );
        assert_eq!(
            e.to_string(),
            "the mass matrix (5 x 5) is not positive definite"
        );
    }
}
