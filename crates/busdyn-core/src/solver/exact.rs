use nalgebra::{SMatrix, SVector};

use super::{Integrator, SolverStats};
use crate::error::{BusdynError, Result};
use crate::excitation::SampledInput;
use crate::model::{Input, Model, NU, NX, State};

/// Receives the state at each sample of a run, in order: `sample(k, &x_k)`. Every closure
/// `FnMut(usize, &x)` is one; a type of its own lets a per-sample loop mark its work
/// `#[inline(always)]`, which a closure cannot.
pub trait SampleSink<const N: usize> {
    /// The state `x` (physical coordinates) at sample `k`.
    fn sample(&mut self, k: usize, x: &SVector<f64, N>);

    /// Whether the run should end before step `k` (a stop was requested, see
    /// [`crate::cancel`]); the run then reports no further samples. Never, unless the sink
    /// says otherwise.
    #[inline(always)]
    fn stop(&mut self, _k: usize) -> bool {
        false
    }
}

/// A sink that ends the run when a stop is requested (checked every
/// [`crate::cancel::CHECK_EVERY`] samples).
struct Cancellable<'a, F: ?Sized>(&'a mut F);

impl<const N: usize, F: FnMut(usize, &SVector<f64, N>) + ?Sized> SampleSink<N>
    for Cancellable<'_, F>
{
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &SVector<f64, N>) {
        (self.0)(k, x)
    }

    #[inline(always)]
    fn stop(&mut self, k: usize) -> bool {
        k.is_multiple_of(crate::cancel::CHECK_EVERY) && crate::cancel::requested()
    }
}

impl<const N: usize, F: FnMut(usize, &SVector<f64, N>) + ?Sized> SampleSink<N> for F {
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &SVector<f64, N>) {
        self(k, x)
    }
}

/// Whether this CPU runs the AVX2 builds of the exact recurrence and the sweep's per-sample
/// stage (checked at run time; false off x86-64).
pub(crate) fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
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
        let b_shift = b0 + a * b1;
        let e = super::exact_n::block_exponential(N, M, step_s, &|i, j| a[(i, j)], &|i, j| {
            b_shift[(i, j)]
        })?;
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

    /// The start of a run over `u` from `x0`: reports sample 0 to `out` and returns the
    /// transformed state x̃_0 = x_0 − B1 u_0 the recurrence advances (`None` for no sample).
    #[inline(always)]
    fn start<S: SampleSink<N> + ?Sized>(
        &self,
        u: &[SVector<f64, M>],
        x0: &SVector<f64, N>,
        out: &mut S,
    ) -> Option<[f64; N]> {
        let u0 = u.first()?;
        let x_init = x0 - self.b1 * u0;
        out.sample(0, x0);
        Some(std::array::from_fn(|i| x_init[i]))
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
        let Some(mut xs) = self.start(u, x0, out) else {
            return; // no sample, nothing to report
        };
        for k in 0..u.len().saturating_sub(1) {
            if out.stop(k) {
                return;
            }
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

    /// [`Self::run_into`] compiled for AVX2 and written with its intrinsics: the 12 rows of
    /// each column in three 4-lane blocks (left to the auto-vectoriser, the rows came out as
    /// a mix of scalar and vector lanes and the column loop stayed rolled; this runs about
    /// 1.5x faster). No FMA, and per element the same products and sums in the same order as
    /// [`Self::run_into`], so the states are bit-identical (tests/it/solvers.rs checks it).
    ///
    /// # Safety
    /// The CPU must have AVX2 (`is_x86_feature_detected!("avx2")`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub unsafe fn run_into_avx2<S: SampleSink<NX> + ?Sized>(
        &self,
        u: &[Input],
        x0: &State,
        out: &mut S,
    ) {
        use std::arch::x86_64::{__m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd};
        use std::arch::x86_64::{_mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd};
        /// A 12-vector as three 4-lane blocks.
        type V12 = [__m256d; 3];
        let column = |m: &[f64], j: usize| -> V12 {
            // SAFETY: column j of a column-major 12-row matrix is m[12 j .. 12 j + 12]; each
            // load reads 4 of its f64.
            std::array::from_fn(|b| unsafe { _mm256_loadu_pd(m[NX * j + 4 * b..].as_ptr()) })
        };
        let phi: [V12; NX] = std::array::from_fn(|j| column(self.phi.as_slice(), j));
        let g_now: [V12; NU] = std::array::from_fn(|j| column(self.gamma_now.as_slice(), j));
        let g_next: [V12; NU] = std::array::from_fn(|j| column(self.gamma_next.as_slice(), j));
        let b1: [V12; NU] = std::array::from_fn(|j| column(self.b1.as_slice(), j));
        let Some(mut xs) = self.start(u, x0, out) else {
            return; // no sample, nothing to report
        };
        for k in 0..u.len().saturating_sub(1) {
            if out.stop(k) {
                return;
            }
            let mut y: V12 = [_mm256_setzero_pd(); 3];
            for (col, &xj) in phi.iter().zip(&xs) {
                let a = _mm256_set1_pd(xj);
                for b in 0..3 {
                    y[b] = _mm256_add_pd(y[b], _mm256_mul_pd(col[b], a));
                }
            }
            let mut x: V12 = [_mm256_setzero_pd(); 3];
            for m in 0..NU {
                let (a, bn) = (_mm256_set1_pd(u[k][m]), _mm256_set1_pd(u[k + 1][m]));
                for b in 0..3 {
                    let w = _mm256_add_pd(
                        _mm256_mul_pd(g_now[m][b], a),
                        _mm256_mul_pd(g_next[m][b], bn),
                    );
                    y[b] = _mm256_add_pd(y[b], w);
                    x[b] = _mm256_add_pd(x[b], _mm256_mul_pd(b1[m][b], bn));
                }
            }
            let mut state = [0.0; NX];
            for b in 0..3 {
                x[b] = _mm256_add_pd(x[b], y[b]);
                // SAFETY: each store writes 4 of the 12 f64 of the arrays (offsets 0, 4, 8).
                unsafe {
                    _mm256_storeu_pd(xs.as_mut_ptr().add(4 * b), y[b]);
                    _mm256_storeu_pd(state.as_mut_ptr().add(4 * b), x[b]);
                }
            }
            out.sample(k + 1, &State::from(state));
        }
    }

    /// [`Self::run_into`] on the fastest build this CPU runs (AVX2 where it has it); the
    /// same states either way.
    #[inline(always)]
    pub fn run_best<S: SampleSink<NX> + ?Sized>(&self, u: &[Input], x0: &State, out: &mut S) {
        #[cfg(target_arch = "x86_64")]
        if avx2_available() {
            // SAFETY: the CPU has AVX2, checked on the line above.
            unsafe { self.run_into_avx2(u, x0, out) };
            return;
        }
        self.run_into(u, x0, out);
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
        self.run_best(&input.samples, x0, &mut Cancellable(out));
        crate::cancel::check("exact integration")?;
        let steps = input.len().saturating_sub(1) as u64;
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
