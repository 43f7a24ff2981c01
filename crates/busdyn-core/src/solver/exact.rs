use nalgebra::{DMatrix, SMatrix, SVector};

use super::{Integrator, SolverStats};
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Model, NU, NX, State};

/// Receives the state at each sample of a run, in order: `sample(k, &x_k)`. Every closure
/// `FnMut(usize, &x)` is one; a type of its own lets a per-sample loop mark its work
/// `#[inline(always)]`, which a closure cannot.
pub trait SampleSink<const N: usize> {
    /// The state `x` (physical coordinates) at sample `k`.
    fn sample(&mut self, k: usize, x: &SVector<f64, N>);
}

impl<const N: usize, F: FnMut(usize, &SVector<f64, N>) + ?Sized> SampleSink<N> for F {
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &SVector<f64, N>) {
        self(k, x)
    }
}

/// The exact discretisation of the bus model: [`Foh`] with 12 states and 2 inputs.
pub type FohDiscretisation = Foh<NX, NU>;

/// The exact discretisation of `ẋ = A x + B0 u + B1 u̇` for piecewise-linear u with kinks on
/// the sample grid (docs/solvers.md, "Exact discretisation (first-order hold)"), for any N
/// states and M inputs.
///
/// The rate term is removed by the change of state `x̃ = x − B1 u`, which gives
/// `ẋ̃ = A x̃ + (B0 + A B1) u`; its first-order-hold recurrence
/// `x̃_{k+1} = Φ x̃_k + (Γ0 − Γ1) u_k + Γ1 u_{k+1}` is exact at the samples. Φ, Γ0 and Γ1 come
/// from one (N+2M)² matrix exponential (Van Loan's block method), which also covers a singular A.
#[derive(Debug, Clone, Copy)]
pub struct Foh<const N: usize, const M: usize> {
    /// Step h, s.
    pub step_s: f64,
    /// State transition Φ = e^{Ah}.
    pub phi: SMatrix<f64, N, N>,
    /// Γ0 − Γ1, multiplies u_k.
    pub gamma_now: SMatrix<f64, N, M>,
    /// Γ1, multiplies u_{k+1}.
    pub gamma_next: SMatrix<f64, N, M>,
    /// B1, the map between the physical and the shifted state.
    pub b1: SMatrix<f64, N, M>,
}

impl<const N: usize, const M: usize> Foh<N, M> {
    /// Discretise `ẋ = A x + B0 u + B1 u̇` at step `h` (one matrix exponential).
    pub fn new(
        a: &SMatrix<f64, N, N>,
        b0: &SMatrix<f64, N, M>,
        b1: &SMatrix<f64, N, M>,
        step_s: f64,
    ) -> Result<Self> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(BusdynError::invalid(
                "time step (s)",
                step_s,
                "a positive finite step",
            ));
        }
        let b_shift = b0 + a * b1;
        // The block is built once per parameter set, so a heap matrix costs nothing here.
        let nb = N + 2 * M;
        let mut blk = DMatrix::<f64>::zeros(nb, nb);
        blk.view_mut((0, 0), (N, N)).copy_from(&(a * step_s));
        blk.view_mut((0, N), (N, M)).copy_from(&(b_shift * step_s));
        blk.view_mut((N, N + M), (M, M))
            .copy_from(&DMatrix::<f64>::identity(M, M));
        let e = blk.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(BusdynError::Numerical {
                what: "matrix exponential".into(),
                message: format!("non-finite result for step {step_s} s"),
            });
        }
        let phi = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, j)]);
        let gamma0 = SMatrix::<f64, N, M>::from_fn(|i, j| e[(i, N + j)]);
        let gamma1 = SMatrix::<f64, N, M>::from_fn(|i, j| e[(i, N + M + j)]);
        Ok(Self {
            step_s,
            phi,
            gamma_now: gamma0 - gamma1,
            gamma_next: gamma1,
            b1: *b1,
        })
    }

    /// Run the recurrence over inputs `u` (sampled at this step), from the physical state `x0`,
    /// calling `out(k, &x_k)` with the physical state at each sample.
    #[inline]
    pub fn run_samples<F: FnMut(usize, &SVector<f64, N>) + ?Sized>(
        &self,
        u: &[SVector<f64, M>],
        x0: &SVector<f64, N>,
        out: &mut F,
    ) {
        self.run_into(u, x0, out);
    }

    /// [`Self::run_samples`] into any [`SampleSink`]: generic and always inlined, so a sweep's
    /// per-sample work compiles into the recurrence loop.
    #[inline(always)]
    pub fn run_into<S: SampleSink<N> + ?Sized>(
        &self,
        u: &[SVector<f64, M>],
        x0: &SVector<f64, N>,
        out: &mut S,
    ) {
        // Column-major plain arrays: the fixed-size loops below unroll and vectorise, about
        // 1.5x faster than nalgebra's generic matrix-vector product for this 12 x 12 case.
        let phi: [[f64; N]; N] = std::array::from_fn(|j| std::array::from_fn(|i| self.phi[(i, j)]));
        let g_now: [[f64; N]; M] =
            std::array::from_fn(|j| std::array::from_fn(|i| self.gamma_now[(i, j)]));
        let g_next: [[f64; N]; M] =
            std::array::from_fn(|j| std::array::from_fn(|i| self.gamma_next[(i, j)]));
        let b1: [[f64; N]; M] = std::array::from_fn(|j| std::array::from_fn(|i| self.b1[(i, j)]));
        let x_init = x0 - self.b1 * u[0];
        let mut xs: [f64; N] = std::array::from_fn(|i| x_init[i]);
        out.sample(0, x0);
        for k in 0..u.len().saturating_sub(1) {
            let mut y = [0.0; N];
            for (col, &xj) in phi.iter().zip(&xs) {
                for i in 0..N {
                    y[i] += col[i] * xj;
                }
            }
            let mut x = [0.0; N];
            for m in 0..M {
                let (a, b) = (u[k][m], u[k + 1][m]);
                for i in 0..N {
                    y[i] += g_now[m][i] * a + g_next[m][i] * b;
                    x[i] += b1[m][i] * b;
                }
            }
            xs = y;
            for i in 0..N {
                x[i] += xs[i];
            }
            out.sample(k + 1, &SVector::<f64, N>::from(x));
        }
    }
}

impl Foh<NX, NU> {
    /// Discretise the bus `model` at step `h` (compute once per parameter set and step).
    pub fn from_model(model: &Model, step_s: f64) -> Result<Self> {
        Self::new(&model.a, &model.b0, &model.b1, step_s)
    }

    /// Run over `input` (whose step must equal this discretisation's).
    pub fn run<F: FnMut(usize, &State) + ?Sized>(
        &self,
        input: &SampledInput,
        x0: &State,
        out: &mut F,
    ) -> Result<SolverStats> {
        let rel = (input.step_s - self.step_s).abs() / self.step_s;
        if rel > 1e-12 {
            return Err(BusdynError::invalid(
                "input step (s)",
                input.step_s,
                format!("equal to the discretisation step {} s", self.step_s),
            ));
        }
        self.run_samples(&input.samples, x0, out);
        let steps = (input.len() - 1) as u64;
        Ok(SolverStats {
            rhs_evaluations: 0,
            accepted_steps: steps,
            rejected_steps: 0,
            located_events: 0,
        })
    }
}

/// The exact (first-order-hold) integrator.
#[derive(Debug, Clone, Copy)]
pub struct Exact;

impl Integrator for Exact {
    fn integrate(
        &self,
        model: &Model,
        input: &SampledInput,
        x0: &State,
        out: &mut dyn FnMut(usize, &State),
    ) -> Result<SolverStats> {
        FohDiscretisation::from_model(model, input.step_s)?.run(input, x0, out)
    }
}
