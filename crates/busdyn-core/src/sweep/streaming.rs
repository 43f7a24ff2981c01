//! The metrics of one linear sweep case, streamed out of the recurrence: the states leave the
//! integrator into a block of [`BLOCK`] samples in columns; each full block gets its road
//! rates, accelerations, tyre loads and energy-meter step in loops that run across the samples
//! (vectorised, see [`crate::block`]), and only the three histories the metrics read in full
//! (driver acceleration for the ISO 2631-1 filter and spectrum, the tyre loads for the
//! percentile and the two-pass spread) plus the axle accelerations are kept, in per-thread
//! buffers reused from case to case (they stay in cache and are never reallocated). Each
//! sample gets the arithmetic of [`crate::run::simulate`] followed by
//! [`RunMetrics::of_response`], so the numbers are identical (tests/it/sweep_scale.rs checks
//! them bit for bit).

use std::cell::RefCell;

use crate::block::{BLOCK, SampleBlock};
use crate::energy::EnergyMeter;
use crate::error::Result;
use crate::excitation::SampledInput;
use crate::model::{AccelerationMap, Model, NX, State, TyreLoadMap, dof};
use crate::run::RunConfig;
use crate::run_metrics::{RunExtras, RunMetrics};
use crate::solver::{FohDiscretisation, SampleSink, SolverKind};

/// The histories a case's metrics read and the block in flight, reused across the cases a
/// thread runs.
#[derive(Default)]
struct Buffers {
    driver: Vec<f64>,
    axle: [Vec<f64>; 2],
    load: [Vec<f64>; 2],
    block: SampleBlock,
}

impl Buffers {
    fn clear(&mut self, n: usize) {
        let [a0, a1] = &mut self.axle;
        let [l0, l1] = &mut self.load;
        for v in [&mut self.driver, a0, a1, l0, l1] {
            v.clear();
            v.reserve(n);
        }
        self.block.reset();
    }
}

thread_local! {
    // Boxed, so the thread-local itself is one pointer: a Python extension loaded with dlopen
    // has little static TLS room (glibc's surplus), and the import fails when it runs out.
    static BUFFERS: RefCell<Option<Box<Buffers>>> = const { RefCell::new(None) };
}

/// The per-sample work of a case, a block at a time: the states as they leave the
/// integrator, then for each full block q̈ at both limits, the tyre loads, the energy meter's
/// step and the five histories the metrics read.
struct Stage<'a> {
    map: AccelerationMap,
    tyres: TyreLoadMap,
    input: &'a SampledInput,
    meter: &'a mut EnergyMeter,
    buffers: &'a mut Buffers,
    /// The CPU has AVX2: blocks are processed by a build of [`Self::process`] for it.
    avx2: bool,
}

impl SampleSink<NX> for Stage<'_> {
    #[inline(always)]
    fn sample(&mut self, k: usize, x: &State) {
        let b = &mut self.buffers.block;
        debug_assert_eq!(k, b.k0 + b.n, "samples arrive in order");
        if b.push_state(x.as_ref()) {
            self.flush();
        }
    }
}

impl Stage<'_> {
    /// Process the block in flight (full, or the run's last samples).
    #[inline(never)]
    fn flush(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU was found to have AVX2.
            unsafe { process_avx2(self) };
            return;
        }
        self.process();
    }

    /// Everything after the states, for the samples of the block in flight; the block is
    /// emptied.
    #[inline(always)]
    fn process(&mut self) {
        let b = &mut self.buffers.block;
        let n = b.n.min(BLOCK);
        if n == 0 {
            return;
        }
        b.derive(self.input, &self.map, &self.tyres);
        let bf = &mut *self.buffers;
        let last = bf.block.k0 + n == self.input.len();
        self.meter.push_block(&bf.block, last);
        let b = &bf.block;
        bf.driver.extend_from_slice(&b.acc_right[dof::DRIVER][..n]);
        bf.axle[0].extend_from_slice(&b.acc_right[dof::FRONT_AXLE][..n]);
        bf.axle[1].extend_from_slice(&b.acc_right[dof::REAR_AXLE][..n]);
        bf.load[0].extend_from_slice(&b.load[0][..n]);
        bf.load[1].extend_from_slice(&b.load[1][..n]);
        bf.block.advance();
    }
}

/// [`Stage::process`] compiled for AVX2: the same arithmetic, four samples per instruction.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn process_avx2(s: &mut Stage<'_>) {
    s.process();
}

/// The exact recurrence feeding `s`, on the fastest build this CPU runs (the same figures).
fn run_exact(foh: &FohDiscretisation, x0: &State, s: &mut Stage<'_>) {
    let samples = s.input.samples.as_slice();
    foh.run_best(samples, x0, s);
    s.flush();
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
        let mut s = Stage::new(model, input, &mut meter, b, crate::solver::avx2_available());
        match run.solver.kind.resolve(false) {
            SolverKind::Exact | SolverKind::Auto => {
                run.solver.check_run(input)?;
                let foh = FohDiscretisation::from_model(model, input.step_s)?;
                run_exact(&foh, x0, &mut s);
            }
            _ => {
                run.solver
                    .integrate(model, input, x0, &mut |k, x| s.sample(k, x))?;
                s.flush();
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
                road: Some(input.reference),
                ..RunExtras::default()
            },
        )
    })
}

impl<'a> Stage<'a> {
    fn new(
        model: &Model,
        input: &'a SampledInput,
        meter: &'a mut EnergyMeter,
        buffers: &'a mut Buffers,
        avx2: bool,
    ) -> Self {
        Self {
            map: *model.acceleration_map(),
            tyres: model.tyre_load_map(),
            input,
            meter,
            buffers,
            avx2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Input;
    use crate::params::BusParams;

    /// The histories and the energy figures of one case, through the block stage (`avx2`
    /// chooses its build) or, with `None`, sample by sample through `Model` and
    /// `EnergyMeter::push` as `simulate` computes them.
    fn through(avx2: Option<bool>) -> Vec<u64> {
        let model = Model::new(&BusParams::ik301()).unwrap();
        // Two wheel tracks of a few sines, the rear one delayed: rates jump at every sample.
        // 3001 samples: 46 full blocks and a partial one.
        let input = SampledInput {
            step_s: 1e-3,
            samples: (0..3001)
                .map(|k| {
                    let t = k as f64 * 1e-3;
                    let z = |t: f64| 0.01 * (7.0 * t).sin() + 0.002 * (61.0 * t).sin();
                    Input::new(z(t), z(t - 0.25))
                })
                .collect(),
            reference: Default::default(),
        };
        let laws = crate::nonlinear::linear_laws(&model.params);
        let mut meter = EnergyMeter::new(&model.params, &laws, input.step_s);
        let foh = FohDiscretisation::from_model(&model, input.step_s).unwrap();
        let mut b = Buffers::default();
        b.clear(input.len());
        match avx2 {
            Some(avx2) => {
                let mut s = Stage::new(&model, &input, &mut meter, &mut b, avx2);
                foh.run_into(&input.samples, &State::zeros(), &mut s);
                s.flush();
            }
            None => {
                let mut states = Vec::new();
                foh.run_into(&input.samples, &State::zeros(), &mut |_, x: &State| {
                    states.push(*x)
                });
                for (k, x) in states.iter().enumerate() {
                    let (u, r) = (input.samples[k], input.rate(k));
                    let a = model.accelerations(x, &u, &r);
                    let left = if k > 0 {
                        a + model.rate_accelerations(&(input.rate(k - 1) - r))
                    } else {
                        a
                    };
                    meter.push(k, x, &input, &left, &a);
                    b.driver.push(a[dof::DRIVER]);
                    b.axle[0].push(a[dof::FRONT_AXLE]);
                    b.axle[1].push(a[dof::REAR_AXLE]);
                    let z = model.tyre_loads(x, &u, &r);
                    b.load[0].push(z[0]);
                    b.load[1].push(z[1]);
                }
            }
        }
        let d = meter.finish(10.0);
        let mut bits: Vec<u64> = [&b.driver, &b.axle[0], &b.axle[1], &b.load[0], &b.load[1]]
            .into_iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect();
        bits.extend(d.energy_j.to_array().map(f64::to_bits));
        bits.push(d.balance.road_work_j.to_bits());
        bits.push(d.balance.residual_j.to_bits());
        bits
    }

    #[test]
    fn the_block_stage_gives_the_per_sample_bits() {
        let reference = through(None);
        assert_eq!(reference.len(), 5 * 3001 + 8);
        assert!(
            through(Some(false)) == reference,
            "portable block build differs"
        );
        if crate::solver::avx2_available() {
            assert!(through(Some(true)) == reference, "AVX2 block build differs");
        }
    }
}
