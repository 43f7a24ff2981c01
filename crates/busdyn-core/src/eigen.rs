//! The one home of faer in busdyn: the dense eigen-decomposition `A = V Λ V⁻¹` of a real square
//! matrix (nalgebra 0.35 has no non-symmetric eigenvectors). Everything else in the frequency
//! domain works on the plain nalgebra results returned here.

use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};

use crate::error::{BusdynError, Result};

/// Eigenvalues and right eigenvectors of a real `N × N` matrix: `A v_i = λ_i v_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenDecomposition<const N: usize> {
    /// Eigenvalues λ_i, in the unit of A (1/s for a state matrix). Complex ones come in exact
    /// conjugate pairs.
    pub values: SVector<Complex<f64>, N>,
    /// Right eigenvectors, column i for λ_i, each of unit 2-norm.
    pub vectors: SMatrix<Complex<f64>, N, N>,
}

/// Eigen-decomposition of the real matrix `a` (faer's real Hessenberg–Schur EVD).
///
/// Errors if `a` holds a non-finite entry or the QR iteration does not converge.
pub fn decompose<const N: usize>(a: &SMatrix<f64, N, N>) -> Result<EigenDecomposition<N>> {
    let (values, vectors) = faer_eigen(N, a.as_slice())?;
    Ok(EigenDecomposition {
        values: SVector::from_column_slice(&values),
        vectors: SMatrix::from_column_slice(&vectors),
    })
}

/// Eigenvalues and right eigenvectors of a real matrix of any size (a vehicle from parts).
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicEigenDecomposition {
    /// Eigenvalues λ_i, in the unit of A (1/s for a state matrix).
    pub values: DVector<Complex<f64>>,
    /// Right eigenvectors, column i for λ_i, each of unit 2-norm.
    pub vectors: DMatrix<Complex<f64>>,
}

/// Eigenvalues and column-major unit eigenvectors, as faer gives them.
type FaerEigen = (Vec<Complex<f64>>, Vec<Complex<f64>>);

/// [`decompose`] for a square matrix of any size: the same faer computation.
pub fn decompose_dynamic(a: &DMatrix<f64>) -> Result<DynamicEigenDecomposition> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(BusdynError::invalid(
            "matrix for the eigen-decomposition",
            format!("{n} x {}", a.ncols()),
            "a square matrix",
        ));
    }
    let (values, vectors) = faer_eigen(n, a.as_slice())?;
    Ok(DynamicEigenDecomposition {
        values: DVector::from_vec(values),
        vectors: DMatrix::from_vec(n, n, vectors),
    })
}

/// faer's EVD of the column-major `n × n` matrix `a`: eigenvalues and unit eigenvectors
/// (column-major).
fn faer_eigen(n: usize, a: &[f64]) -> Result<FaerEigen> {
    if let Some(v) = a.iter().find(|v| !v.is_finite()) {
        return Err(BusdynError::invalid(
            "matrix entry for the eigen-decomposition",
            v,
            "finite numbers (check the vehicle parameters)",
        ));
    }
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[i + n * j]);
    let evd = m.eigen().map_err(|e| BusdynError::Numerical {
        what: "eigen-decomposition".into(),
        message: format!("{e:?}"),
    })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let values = (0..n).map(|i| s[i]).collect();
    let mut vectors = Vec::with_capacity(n * n);
    for j in 0..n {
        let col: Vec<Complex<f64>> = (0..n).map(|i| u[(i, j)]).collect();
        let norm = col.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        let scale = if norm > 0.0 {
            Complex::new(norm, 0.0)
        } else {
            Complex::new(1.0, 0.0)
        };
        vectors.extend(col.into_iter().map(|c| c / scale));
    }
    Ok((values, vectors))
}

/// Largest real part, relative to the Frobenius norm of the state matrix, that an eigenvalue of
/// a passive model may show from rounding alone (a QR eigen-solver's eigenvalues are exact for
/// a matrix within about 1e-16·‖A‖ of A).
pub const PASSIVE_RE_TOL: f64 = 1e-9;

/// The eigen-decomposition of the state matrix of `model`, refused when an eigenvalue has a
/// positive real part beyond rounding: springs and dampers only dissipate energy, so a
/// growing mode means the parameters are numerically meaningless (masses, stiffnesses or
/// dampings many orders of magnitude apart), not a property of the vehicle. Every route that
/// needs the model's eigenvalues (modes, frequency responses, the spectral route, the RK4 step
/// check) goes through here.
pub fn state_eigen(
    model: &crate::model::Model,
) -> Result<EigenDecomposition<{ crate::model::NX }>> {
    let eig = decompose(&model.a)?;
    let tol = PASSIVE_RE_TOL * model.a.norm();
    if let Some(l) = eig
        .values
        .iter()
        .filter(|l| l.re > tol)
        .max_by(|x, y| x.re.total_cmp(&y.re))
    {
        return Err(BusdynError::invalid(
            "vehicle parameters",
            format!("eigenvalue {:.4e} {:+.4e}j 1/s", l.re, l.im),
            "a model whose modes decay: a passive model (springs and dampers) has no eigenvalue              with a positive real part; this one is numerically meaningless (check the masses,              stiffnesses and dampings for values many orders of magnitude apart)",
        ));
    }
    Ok(eig)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decomposition_satisfies_a_v_equals_v_lambda() {
        // A rotation-plus-decay block and a real eigenvalue: λ = −1 ± 2j and −3.
        let a = SMatrix::<f64, 3, 3>::new(-1.0, 2.0, 0.0, -2.0, -1.0, 0.0, 0.5, 0.0, -3.0);
        let d = decompose(&a).unwrap();
        let ac = a.map(|v| Complex::new(v, 0.0));
        let res = ac * d.vectors - d.vectors * SMatrix::from_diagonal(&d.values);
        assert!(res.norm() < 1e-13, "residual {}", res.norm());
        let mut ev: Vec<Complex<f64>> = d.values.iter().copied().collect();
        ev.sort_by(|x, y| x.im.total_cmp(&y.im));
        assert!((ev[0] - Complex::new(-1.0, -2.0)).norm() < 1e-13);
        assert!((ev[1] - Complex::new(-3.0, 0.0)).norm() < 1e-13);
        assert!((ev[2] - Complex::new(-1.0, 2.0)).norm() < 1e-13);
    }

    #[test]
    fn non_finite_entries_are_refused() {
        let mut a = SMatrix::<f64, 2, 2>::identity();
        a[(0, 1)] = f64::NAN;
        let e = decompose(&a).unwrap_err().to_string();
        assert!(e.contains("NaN") && e.contains("finite"), "{e}");
    }
}
