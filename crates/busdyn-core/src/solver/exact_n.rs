//! The exact (first-order-hold) discretisation of [`super::Foh`] for a state of any size: a
//! vehicle from parts ([`crate::parts::Assembly`]) with 2nq states and one input per tyre.
//! The same Van Loan block exponential and the same recurrence, in the same order of
//! arithmetic, so for the IK-301 it gives the 12-state solver's states bit for bit.

use nalgebra::{DMatrix, DVector};

use crate::error::{BusdynError, Result};
use crate::parts::Assembly;

/// `x̃_{k+1} = Φ x̃_k + (Γ0 − Γ1) u_k + Γ1 u_{k+1}` with `x = x̃ + B1 u` (docs/solvers.md,
/// "Exact discretisation (first-order hold)"), exact at the samples for inputs linear between
/// them, for N states and M inputs chosen at run time.
#[derive(Debug, Clone, PartialEq)]
pub struct FohDynamic {
    /// Step h, s.
    pub step_s: f64,
    /// State transition Φ = e^{Ah} (N × N).
    pub phi: DMatrix<f64>,
    /// Γ0 − Γ1 (N × M), multiplies u_k.
    pub gamma_now: DMatrix<f64>,
    /// Γ1 (N × M), multiplies u_{k+1}.
    pub gamma_next: DMatrix<f64>,
    /// B1 (N × M), the map between the physical and the shifted state.
    pub b1: DMatrix<f64>,
}

/// Van Loan's block exponential `exp([A h, B̃ h, 0; 0, 0, I; 0, 0, 0])` of size n + 2m for
/// `A` (n × n) and `B̃ = B0 + A B1` (n × m) given entry by entry: Φ, Γ0 and Γ1 are its
/// top blocks. The one home of the exact discretisation's exponential ([`super::Foh`] and
/// [`FohDynamic`]).
pub(super) fn block_exponential(
    n: usize,
    m: usize,
    step_s: f64,
    a: &dyn Fn(usize, usize) -> f64,
    b_shift: &dyn Fn(usize, usize) -> f64,
) -> Result<DMatrix<f64>> {
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(BusdynError::invalid(
            "time step (s)",
            step_s,
            "a positive finite step",
        ));
    }
    let mut blk = DMatrix::<f64>::zeros(n + 2 * m, n + 2 * m);
    for j in 0..n {
        for i in 0..n {
            blk[(i, j)] = a(i, j) * step_s;
        }
    }
    for j in 0..m {
        for i in 0..n {
            blk[(i, n + j)] = b_shift(i, j) * step_s;
        }
        blk[(n + j, n + m + j)] = 1.0;
    }
    let e = blk.exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(BusdynError::Numerical {
            what: "matrix exponential".into(),
            message: format!("non-finite result for step {step_s} s"),
        });
    }
    Ok(e)
}

impl FohDynamic {
    /// Discretise `ẋ = A x + B0 u + B1 u̇` at step `h` (one matrix exponential of size N + 2M).
    pub fn new(
        a: &DMatrix<f64>,
        b0: &DMatrix<f64>,
        b1: &DMatrix<f64>,
        step_s: f64,
    ) -> Result<Self> {
        let (n, m) = (a.nrows(), b0.ncols());
        if a.ncols() != n || b0.nrows() != n || b1.shape() != (n, m) {
            return Err(BusdynError::invalid(
                "state-space shapes",
                format!(
                    "A {:?}, B0 {:?}, B1 {:?}",
                    a.shape(),
                    b0.shape(),
                    b1.shape()
                ),
                "A square (N x N), B0 and B1 both N x M",
            ));
        }
        let b_shift = b0 + a * b1;
        let e = block_exponential(n, m, step_s, &|i, j| a[(i, j)], &|i, j| b_shift[(i, j)])?;
        let gamma0 = e.view((0, n), (n, m)).into_owned();
        let gamma1 = e.view((0, n + m), (n, m)).into_owned();
        Ok(Self {
            step_s,
            phi: e.view((0, 0), (n, n)).into_owned(),
            gamma_now: gamma0 - &gamma1,
            gamma_next: gamma1,
            b1: b1.clone(),
        })
    }

    /// Discretise a vehicle from parts at step `h`.
    pub fn from_assembly(model: &Assembly, step_s: f64) -> Result<Self> {
        Self::new(&model.a, &model.b0, &model.b1, step_s)
    }

    /// Number of states N.
    pub fn states(&self) -> usize {
        self.phi.nrows()
    }

    /// Number of inputs M.
    pub fn inputs(&self) -> usize {
        self.b1.ncols()
    }

    /// Run the recurrence over inputs `u` (sample-major: M values per sample, at this step,
    /// e.g. [`Assembly::road_inputs`]) from the physical state `x0`, calling `out(k, x_k)` with
    /// the physical state at each sample. Errors if `u` is not a whole number of samples or
    /// `x0` has the wrong size.
    pub fn run(
        &self,
        u: &[f64],
        x0: &DVector<f64>,
        out: &mut dyn FnMut(usize, &[f64]),
    ) -> Result<()> {
        let (n, m) = (self.states(), self.inputs());
        if x0.len() != n || m == 0 || !u.len().is_multiple_of(m) {
            return Err(BusdynError::invalid(
                "exact run sizes",
                format!("{} states, {} input values", x0.len(), u.len()),
                format!("{n} states and a multiple of {m} input values (one per input and sample)"),
            ));
        }
        let samples = u.len() / m;
        if samples == 0 {
            return Ok(());
        }
        // The transformed state x̃_0 = x_0 − B1 u_0.
        let u0 = DVector::from_column_slice(&u[..m]);
        let mut xs: Vec<f64> = (x0 - &self.b1 * u0).iter().copied().collect();
        out(0, x0.as_slice());
        let (phi, g_now, g_next, b1) = (
            self.phi.as_slice(),
            self.gamma_now.as_slice(),
            self.gamma_next.as_slice(),
            self.b1.as_slice(),
        );
        let (mut y, mut x) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..samples - 1 {
            if k.is_multiple_of(crate::cancel::CHECK_EVERY) && crate::cancel::requested() {
                break;
            }
            // The products and sums of `Foh::run_into`, in its order.
            y.fill(0.0);
            for (col, &xj) in phi.chunks_exact(n).zip(&xs) {
                for i in 0..n {
                    y[i] += col[i] * xj;
                }
            }
            x.fill(0.0);
            let (now, next) = (&u[k * m..(k + 1) * m], &u[(k + 1) * m..(k + 2) * m]);
            for j in 0..m {
                let (a, b) = (now[j], next[j]);
                let (gn, gx, bj) = (
                    &g_now[j * n..(j + 1) * n],
                    &g_next[j * n..(j + 1) * n],
                    &b1[j * n..(j + 1) * n],
                );
                for i in 0..n {
                    y[i] += gn[i] * a + gx[i] * b;
                    x[i] += bj[i] * b;
                }
            }
            xs.copy_from_slice(&y);
            for i in 0..n {
                x[i] += xs[i];
            }
            out(k + 1, &x);
        }
        crate::cancel::check("exact integration")
    }
}
