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
use crate::model::{Model, NQ, NX, State, dof};
use crate::run::RunConfig;
use crate::solver::{FohDiscretisation, SolverKind};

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
        let map = model.acceleration_map();
        let p = &model.params;
        let static_loads = model.static_loads;
        let n = input.len();
        let mut prev_rate: Option<[f64; 2]> = None;
        let mut sample = |k: usize, x: &State| {
            let x: &[f64; NX] = x.as_ref();
            let u: [f64; 2] = input.samples[k].into();
            let r: [f64; 2] = input.rate(k).into();
            let acc = map.accelerations(x, &u, &r);
            // The interval before the sample had the previous rate (tyre damping makes q̈ jump).
            let left = match prev_rate {
                Some(pr) => {
                    let jump = map.rate_accelerations(&[pr[0] - r[0], pr[1] - r[1]]);
                    std::array::from_fn(|i| acc[i] + jump[i])
                }
                None => acc,
            };
            prev_rate = Some(r);
            meter.push_sample_arrays(k + 1 == n, x, &u, &r, &left, &acc);
            // Model::tyre_loads, term for term.
            let (zf, zr) = (x[dof::FRONT_AXLE], x[dof::REAR_AXLE]);
            let (vf, vr) = (x[NQ + dof::FRONT_AXLE], x[NQ + dof::REAR_AXLE]);
            b.driver.push(acc[dof::DRIVER]);
            b.axle[0].push(acc[dof::FRONT_AXLE]);
            b.axle[1].push(acc[dof::REAR_AXLE]);
            b.load[0].push(static_loads[0] + p.c_ft * (u[0] - zf) + p.b_ft * (r[0] - vf));
            b.load[1].push(static_loads[1] + p.c_rt * (u[1] - zr) + p.b_rt * (r[1] - vr));
        };
        match run.solver.kind.resolve(false) {
            // The exact recurrence, generic in its output, inlines the sample above.
            SolverKind::Exact | SolverKind::Auto => {
                run.solver.check_run(input)?;
                FohDiscretisation::from_model(model, input.step_s)?.run(input, x0, &mut sample)?;
            }
            _ => {
                run.solver.integrate(model, input, x0, &mut sample)?;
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
