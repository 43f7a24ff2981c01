//! The metrics of one linear sweep case, streamed out of the recurrence: each sample's
//! accelerations, tyre loads and energy-meter step are computed once, as the state leaves the
//! integrator, and only the three histories the metrics read in full (driver acceleration for
//! the ISO 2631-1 filter and spectrum, the tyre loads for the percentile and the two-pass
//! spread) plus the axle accelerations are kept, in per-thread buffers reused from case to
//! case (they stay in cache and are never reallocated). The arithmetic is the same as
//! [`crate::run::simulate`] followed by [`RunMetrics::of_response`], so the numbers are
//! identical (tests/it/sweep_scale.rs checks them bit for bit).

use std::cell::RefCell;

use crate::assessment::{RunExtras, RunMetrics};
use crate::energy::EnergyMeter;
use crate::error::Result;
use crate::excitation::SampledInput;
use crate::model::{AccelerationMap, Model, NQ, NX, State, TyreLoadMap, dof};
use crate::run::RunConfig;
use crate::solver::{FohDiscretisation, SampleSink, SolverKind};

/// The histories a case's metrics read, reused across the cases a thread runs.
#[derive(Default)]
struct Buffers {
    driver: Vec<f64>,
    axle: [Vec<f64>; 2],
    load: [Vec<f64>; 2],
}

impl Buffers {
    fn clear(&mut self, n: usize) {
        let [a0, a1] = &mut self.axle;
        let [l0, l1] = &mut self.load;
        for v in [&mut self.driver, a0, a1, l0, l1] {
            v.clear();
            v.reserve(n);
        }
    }
}

thread_local! {
    // Boxed, so the thread-local itself is one pointer: a Python extension loaded with dlopen
    // has little static TLS room (glibc's surplus), and the import fails when it runs out.
    static BUFFERS: RefCell<Option<Box<Buffers>>> = const { RefCell::new(None) };
}

/// The per-sample work of a case: q̈ and the tyre loads from the state as it leaves the
/// integrator, the energy meter's step, and the five histories the metrics read.
struct Sampler<'a> {
    map: AccelerationMap,
    tyres: TyreLoadMap,
    input: &'a SampledInput,
    meter: &'a mut EnergyMeter,
    buffers: &'a mut Buffers,
    prev_rate: Option<[f64; 2]>,
}

impl SampleSink<NX> for Sampler<'_> {
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &State) {
        let map = &self.map;
        let x: &[f64; NX] = x.as_ref();
        let u: [f64; 2] = self.input.samples[k].into();
        let r: [f64; 2] = self.input.rate(k).into();
        let acc = map.accelerations(x, &u, &r);
        // The interval before the sample had the previous rate (tyre damping makes q̈ jump).
        let left = match self.prev_rate {
            Some(pr) => {
                let jump = map.rate_accelerations(&[pr[0] - r[0], pr[1] - r[1]]);
                std::array::from_fn(|i| acc[i] + jump[i])
            }
            None => acc,
        };
        self.record(k, x, &u, &r, &acc, &left);
    }
}

impl Sampler<'_> {
    /// Everything after q̈: the meter's step, the tyre loads and the histories of sample `k`
    /// (road `u`, rate after the sample `r`, accelerations with the rate after and before).
    #[inline(always)]
    fn record(
        &mut self,
        k: usize,
        x: &[f64; NX],
        u: &[f64; 2],
        r: &[f64; 2],
        acc: &[f64; NQ],
        left: &[f64; NQ],
    ) {
        self.prev_rate = Some(*r);
        let last = k + 1 == self.input.len();
        self.meter.push_sample_arrays(last, x, u, r, left, acc);
        let load = self.tyres.loads(x, u, r);
        let b = &mut *self.buffers;
        b.driver.push(acc[dof::DRIVER]);
        b.axle[0].push(acc[dof::FRONT_AXLE]);
        b.axle[1].push(acc[dof::REAR_AXLE]);
        b.load[0].push(load[0]);
        b.load[1].push(load[1]);
    }
}

/// The exact recurrence with the sampler inlined into it.
#[inline(always)]
fn run_exact(foh: &FohDiscretisation, x0: &State, s: &mut Sampler<'_>) {
    let samples = s.input.samples.as_slice();
    foh.run_into(samples, x0, s);
}

/// The sampler with q̈ in AVX registers, for [`FohDiscretisation::run_into_avx2`]: the state,
/// input and rate maps as 8-row columns (rows 6 and 7 zero), products and sums in the order
/// of [`AccelerationMap`], so the figures are the baseline's bit for bit.
#[cfg(target_arch = "x86_64")]
struct AvxSampler<'s, 'a> {
    s: &'s mut Sampler<'a>,
    state: [[std::arch::x86_64::__m256d; 2]; NX],
    input: [[std::arch::x86_64::__m256d; 2]; 2],
    rate: [[std::arch::x86_64::__m256d; 2]; 2],
}

#[cfg(target_arch = "x86_64")]
impl<'s, 'a> AvxSampler<'s, 'a> {
    /// # Safety
    /// The CPU must have AVX2: the sampler runs AVX instructions.
    unsafe fn new(s: &'s mut Sampler<'a>) -> Self {
        use std::arch::x86_64::{__m256d, _mm256_loadu_pd};
        let pad = |c: &[f64; NQ]| -> [__m256d; 2] {
            let v: [f64; 8] = std::array::from_fn(|i| if i < NQ { c[i] } else { 0.0 });
            // SAFETY: AVX2 is the caller's promise; the loads read 4 of the 8 f64 of `v`.
            unsafe {
                [
                    _mm256_loadu_pd(v.as_ptr()),
                    _mm256_loadu_pd(v.as_ptr().add(4)),
                ]
            }
        };
        let (st, inp, rate) = s.map.columns();
        Self {
            state: std::array::from_fn(|j| pad(&st[j])),
            input: std::array::from_fn(|j| pad(&inp[j])),
            rate: std::array::from_fn(|j| pad(&rate[j])),
            s,
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl SampleSink<NX> for AvxSampler<'_, '_> {
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &State) {
        use std::arch::x86_64::_mm256_storeu_pd;
        use std::arch::x86_64::{__m256d, _mm256_add_pd, _mm256_mul_pd, _mm256_set1_pd};
        // SAFETY: an AvxSampler exists only where AVX2 was detected (`new` is unsafe), and
        // this inlines into `run_into_avx2`, compiled for AVX2.
        unsafe {
            let x: &[f64; NX] = x.as_ref();
            let u: [f64; 2] = self.s.input.samples[k].into();
            let r: [f64; 2] = self.s.input.rate(k).into();
            // A macro, not a closure: a closure is a function of its own, which may be compiled
            // without AVX and get its vectors through memory.
            macro_rules! product {
                ($cols:expr, $v:expr) => {{
                    let (cols, v) = ($cols, $v);
                    let a = _mm256_set1_pd(v[0]);
                    let mut p = [_mm256_mul_pd(cols[0][0], a), _mm256_mul_pd(cols[0][1], a)];
                    for j in 1..v.len() {
                        let a = _mm256_set1_pd(v[j]);
                        for h in 0..2 {
                            p[h] = _mm256_add_pd(p[h], _mm256_mul_pd(cols[j][h], a));
                        }
                    }
                    p
                }};
            }
            let (ax, bu, br) = (
                product!(&self.state, x),
                product!(&self.input, &u),
                product!(&self.rate, &r),
            );
            let mut acc8: [__m256d; 2] = ax;
            let mut left8 = ax;
            for h in 0..2 {
                acc8[h] = _mm256_add_pd(_mm256_add_pd(ax[h], bu[h]), br[h]);
                left8[h] = acc8[h];
            }
            if let Some(pr) = self.s.prev_rate {
                // The interval before the sample had the previous rate.
                let jump = product!(&self.rate, &[pr[0] - r[0], pr[1] - r[1]]);
                for h in 0..2 {
                    left8[h] = _mm256_add_pd(acc8[h], jump[h]);
                }
            }
            let (mut acc, mut left) = ([0.0; 8], [0.0; 8]);
            for h in 0..2 {
                _mm256_storeu_pd(acc.as_mut_ptr().add(4 * h), acc8[h]);
                _mm256_storeu_pd(left.as_mut_ptr().add(4 * h), left8[h]);
            }
            let acc: [f64; NQ] = std::array::from_fn(|i| acc[i]);
            let left: [f64; NQ] = std::array::from_fn(|i| left[i]);
            self.s.record(k, x, &u, &r, &acc, &left);
        }
    }
}

/// [`run_exact`] with the AVX2 recurrence and sampler (bit-identical figures, see
/// [`FohDiscretisation::run_into_avx2`]).
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
unsafe fn run_exact_avx2(foh: &FohDiscretisation, x0: &State, s: &mut Sampler<'_>) {
    let samples = s.input.samples.as_slice();
    // SAFETY: AVX2 is the caller's promise.
    unsafe {
        let mut avx = AvxSampler::new(s);
        foh.run_into_avx2(samples, x0, &mut avx);
    }
}

/// The fastest of [`run_exact`] and [`run_exact_avx2`] this CPU runs (the same figures).
fn run_exact_best(foh: &FohDiscretisation, x0: &State, s: &mut Sampler<'_>) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked on the line above.
        unsafe { run_exact_avx2(foh, x0, s) };
        return;
    }
    run_exact(foh, x0, s);
}

/// [`RunMetrics`] of the linear `model` driven by `input` under `run`, from the initial state
/// `x0`, without building a [`crate::run::Response`].
pub(super) fn linear_case_metrics(
    model: &Model,
    run: &RunConfig,
    input: &SampledInput,
    x0: &State,
) -> Result<RunMetrics> {
    BUFFERS.with(|cell| {
        let mut slot = cell.borrow_mut();
        let b: &mut Buffers = slot.get_or_insert_with(Box::default);
        b.clear(input.len());
        let laws = crate::nonlinear::linear_laws(&model.params);
        let mut meter = EnergyMeter::new(&model.params, &laws, input.step_s);
        let mut s = Sampler {
            map: *model.acceleration_map(),
            tyres: model.tyre_load_map(),
            input,
            meter: &mut meter,
            buffers: b,
            prev_rate: None,
        };
        match run.solver.kind.resolve(false) {
            SolverKind::Exact | SolverKind::Auto => {
                run.solver.check_run(input)?;
                let foh = FohDiscretisation::from_model(model, input.step_s)?;
                run_exact_best(&foh, x0, &mut s);
            }
            _ => {
                run.solver
                    .integrate(model, input, x0, &mut |k, x| s.sample(k, x))?;
            }
        }
        RunMetrics::compute(
            model,
            run,
            &b.driver,
            [&b.axle[0], &b.axle[1]],
            [&b.load[0], &b.load[1]],
            RunExtras {
                dissipation: meter.finish(run.speed_m_s()),
                ..RunExtras::default()
            },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Input;
    use crate::params::BusParams;

    /// The histories and the energy figures of one case through `run`.
    fn through(run: impl FnOnce(&FohDiscretisation, &State, &mut Sampler<'_>)) -> Vec<u64> {
        let model = Model::new(&BusParams::ik301()).unwrap();
        // Two wheel tracks of a few sines, the rear one delayed: rates jump at every sample.
        let input = SampledInput {
            step_s: 1e-3,
            samples: (0..3001)
                .map(|k| {
                    let t = k as f64 * 1e-3;
                    let z = |t: f64| 0.01 * (7.0 * t).sin() + 0.002 * (61.0 * t).sin();
                    Input::new(z(t), z(t - 0.25))
                })
                .collect(),
        };
        let laws = crate::nonlinear::linear_laws(&model.params);
        let mut meter = EnergyMeter::new(&model.params, &laws, input.step_s);
        let mut b = Buffers::default();
        b.clear(input.len());
        let mut s = Sampler {
            map: *model.acceleration_map(),
            tyres: model.tyre_load_map(),
            input: &input,
            meter: &mut meter,
            buffers: &mut b,
            prev_rate: None,
        };
        let foh = FohDiscretisation::from_model(&model, input.step_s).unwrap();
        run(&foh, &State::zeros(), &mut s);
        let d = meter.finish(10.0);
        let mut bits: Vec<u64> = [&b.driver, &b.axle[0], &b.axle[1], &b.load[0], &b.load[1]]
            .into_iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect();
        bits.extend(d.energy_j.to_array().map(f64::to_bits));
        bits.push(d.balance.road_work_j.to_bits());
        bits
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_avx2_build_of_a_case_gives_the_baseline_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let base = through(run_exact);
        // SAFETY: AVX2 was detected above.
        let avx2 = through(|f, x, s| unsafe { run_exact_avx2(f, x, s) });
        assert_eq!(base.len(), 5 * 3001 + 7);
        assert!(base == avx2, "AVX2 and baseline kernels differ");
    }
}
