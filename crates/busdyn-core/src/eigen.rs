//! The one home of faer in busdyn: the dense eigen-decomposition `A = V Λ V⁻¹` of a real square
//! matrix (nalgebra 0.35 has no non-symmetric eigenvectors). Everything else in the frequency
//! domain works on the plain nalgebra results returned here.

use nalgebra::{Complex, SMatrix, SVector};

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
    if let Some(v) = a.iter().find(|v| !v.is_finite()) {
        return Err(BusdynError::invalid(
            "matrix entry for the eigen-decomposition",
            v,
            "finite numbers (check the vehicle parameters)",
        ));
    }
    let m = faer::Mat::<f64>::from_fn(N, N, |i, j| a[(i, j)]);
    let evd = m.eigen().map_err(|e| BusdynError::Numerical {
        what: "eigen-decomposition".into(),
        message: format!("{e:?}"),
    })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let values = SVector::<Complex<f64>, N>::from_fn(|i, _| s[i]);
    let mut vectors = SMatrix::<Complex<f64>, N, N>::from_fn(|i, j| u[(i, j)]);
    for mut col in vectors.column_iter_mut() {
        let norm = col.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 {
            col /= Complex::new(norm, 0.0);
        }
    }
    Ok(EigenDecomposition { values, vectors })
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
