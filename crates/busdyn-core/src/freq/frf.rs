//! Frequency responses `H(jω) = c (jωI − A)⁻¹ (B0 + jω B1) + d0 + jω d1` from the road to any
//! [`Output`], per wheel and for one track driven over by both wheels (the rear wheel sees the
//! front wheel's road `τ = l/V` later: `H = H_f + H_r e^{−jωτ}`, exact).
//!
//! Evaluated through the modal decomposition `A = V Λ V⁻¹`: with `l = c V`, `r = V⁻¹ B`,
//! `H(jω) = Σ_i l_i (r0_i + jω r1_i)/(jω − λ_i) + d0 + jω d1`, i.e. O(n) per output and
//! frequency instead of a 12×12 complex solve. When V is ill-conditioned (a nearly defective A,
//! e.g. a critically damped mode) the evaluator falls back to the direct solve, which is exact
//! at every frequency but about ten times slower. See docs/frequency-domain.md.

use std::f64::consts::PI;

use nalgebra::{Complex, SMatrix};
use serde::Serialize;

use super::eigen::{EigenDecomposition, state_eigen};
use super::outputs::{Output, all_outputs};
use crate::error::{BusdynError, Result};
use crate::metrics::weighting::Weighting;
use crate::model::{Model, NU, NX};
use crate::params::BusParams;
use crate::run::validate_speed_kmh;

type C64 = Complex<f64>;
type CMat12 = SMatrix<C64, NX, NX>;

/// Largest condition number ‖V‖·‖V⁻¹‖ (Frobenius) of the eigenvector matrix for which the modal
/// route is used; above it the direct solve is used. At 1e8 the modal route loses at most about
/// eight of sixteen digits, far below any figure busdyn prints.
pub const MAX_EIGENVECTOR_CONDITION: f64 = 1e8;

/// Evaluates the frequency response of a set of outputs of one model.
#[derive(Debug, Clone)]
pub struct FrequencyResponse {
    outputs: Vec<Output>,
    backend: Backend,
}

#[derive(Debug, Clone)]
enum Backend {
    Modal(Box<Modal>),
    Direct(Box<Direct>),
}

#[derive(Debug, Clone)]
struct Modal {
    lambda: [C64; NX],
    /// Rows of V⁻¹ B0 and V⁻¹ B1, per mode.
    r0: [[C64; NU]; NX],
    r1: [[C64; NU]; NX],
    /// c V per output.
    l: Vec<[C64; NX]>,
}

#[derive(Debug, Clone)]
struct Direct {
    a: CMat12,
    b0: SMatrix<C64, NX, NU>,
    b1: SMatrix<C64, NX, NU>,
}

fn cx(v: f64) -> C64 {
    Complex::new(v, 0.0)
}

impl FrequencyResponse {
    /// The modal evaluator of `outputs` for `model` (falls back to the direct solve when the
    /// eigenvectors are ill-conditioned, see [`MAX_EIGENVECTOR_CONDITION`]).
    pub fn new(model: &Model, outputs: Vec<Output>) -> Result<Self> {
        let eig = state_eigen(model)?;
        Ok(Self::from_decomposition(model, &eig, outputs))
    }

    /// As [`FrequencyResponse::new`], reusing an eigen-decomposition of `model.a`.
    pub fn from_decomposition(
        model: &Model,
        eig: &EigenDecomposition<NX>,
        outputs: Vec<Output>,
    ) -> Self {
        let v = eig.vectors;
        let modal = v.try_inverse().and_then(|vi| {
            let cond = v.norm() * vi.norm();
            (cond.is_finite() && cond <= MAX_EIGENVECTOR_CONDITION).then_some(vi)
        });
        let backend = match modal {
            Some(vi) => {
                let r0m = vi * model.b0.map(cx);
                let r1m = vi * model.b1.map(cx);
                let r0 = std::array::from_fn(|i| std::array::from_fn(|k| r0m[(i, k)]));
                let r1 = std::array::from_fn(|i| std::array::from_fn(|k| r1m[(i, k)]));
                let l = outputs
                    .iter()
                    .map(|o| {
                        let row = o.c.transpose().map(cx) * v;
                        std::array::from_fn(|i| row[i])
                    })
                    .collect();
                Backend::Modal(Box::new(Modal {
                    lambda: std::array::from_fn(|i| eig.values[i]),
                    r0,
                    r1,
                    l,
                }))
            }
            None => Self::direct_backend(model),
        };
        Self { outputs, backend }
    }

    /// The direct evaluator: one complex LU solve of `(jωI − A) X = B0 + jω B1` per frequency.
    /// Slower; the reference the modal route is checked against.
    pub fn direct(model: &Model, outputs: Vec<Output>) -> Self {
        Self {
            outputs,
            backend: Self::direct_backend(model),
        }
    }

    fn direct_backend(model: &Model) -> Backend {
        Backend::Direct(Box::new(Direct {
            a: model.a.map(cx),
            b0: model.b0.map(cx),
            b1: model.b1.map(cx),
        }))
    }

    /// True when the modal route is in use (false: the direct-solve fallback).
    pub fn is_modal(&self) -> bool {
        matches!(self.backend, Backend::Modal(_))
    }

    /// The outputs, in the order results are written.
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    /// Response of every output to each wheel's road input at `f_hz`: `out[y] = [H_f, H_r]` in
    /// the output's unit per metre of road under that wheel (`out` is overwritten, one entry per
    /// output).
    pub fn wheels(&self, f_hz: f64, out: &mut Vec<[C64; NU]>) {
        let jw = Complex::new(0.0, 2.0 * PI * f_hz);
        out.clear();
        out.resize(self.outputs.len(), [C64::default(); NU]);
        match &self.backend {
            Backend::Modal(md) => {
                let Modal { lambda, r0, r1, l } = md.as_ref();
                let mut m = [[C64::default(); NU]; NX];
                for i in 0..NX {
                    let g = (jw - lambda[i]).inv();
                    for k in 0..NU {
                        m[i][k] = (r0[i][k] + jw * r1[i][k]) * g;
                    }
                }
                for ((o, li), h) in self.outputs.iter().zip(l).zip(out.iter_mut()) {
                    for k in 0..NU {
                        let mut s = cx(o.d0[k]) + jw * o.d1[k];
                        for i in 0..NX {
                            s += li[i] * m[i][k];
                        }
                        h[k] = s;
                    }
                }
            }
            Backend::Direct(d) => {
                let x = Self::solve(&d.a, &d.b0, &d.b1, jw);
                for (o, h) in self.outputs.iter().zip(out.iter_mut()) {
                    for k in 0..NU {
                        let mut s = cx(o.d0[k]) + jw * o.d1[k];
                        for r in 0..NX {
                            s += x[(r, k)] * o.c[r];
                        }
                        h[k] = s;
                    }
                }
            }
        }
    }

    /// Response of every output to one road track under both wheels, the rear wheel `delay_s`
    /// later: `out[y] = H_f + H_r e^{−jω·delay}`, per metre of road elevation (`out` is
    /// overwritten, one entry per output).
    pub fn track(&self, f_hz: f64, delay_s: f64, out: &mut Vec<C64>) {
        let w = 2.0 * PI * f_hz;
        let jw = Complex::new(0.0, w);
        let rear = Complex::from_polar(1.0, -w * delay_s);
        out.clear();
        out.resize(self.outputs.len(), C64::default());
        match &self.backend {
            Backend::Modal(md) => {
                let Modal { lambda, r0, r1, l } = md.as_ref();
                let mut m = [C64::default(); NX];
                for i in 0..NX {
                    let b = (r0[i][0] + jw * r1[i][0]) + (r0[i][1] + jw * r1[i][1]) * rear;
                    m[i] = b / (jw - lambda[i]);
                }
                for ((o, li), h) in self.outputs.iter().zip(l).zip(out.iter_mut()) {
                    let mut s = (cx(o.d0[0]) + jw * o.d1[0]) + (cx(o.d0[1]) + jw * o.d1[1]) * rear;
                    for i in 0..NX {
                        s += li[i] * m[i];
                    }
                    *h = s;
                }
            }
            Backend::Direct(_) => {
                let mut per = Vec::new();
                self.wheels(f_hz, &mut per);
                for (h, p) in out.iter_mut().zip(&per) {
                    *h = p[0] + p[1] * rear;
                }
            }
        }
    }

    fn solve(
        a: &CMat12,
        b0: &SMatrix<C64, NX, NU>,
        b1: &SMatrix<C64, NX, NU>,
        jw: C64,
    ) -> SMatrix<C64, NX, NU> {
        let m = CMat12::from_diagonal_element(jw) - a;
        let rhs = b0 + b1 * jw;
        // jωI − A is singular only at an eigenvalue on the imaginary axis (an undamped mode hit
        // exactly); the response is then infinite.
        m.lu()
            .solve(&rhs)
            .unwrap_or_else(|| SMatrix::from_element(cx(f64::INFINITY)))
    }
}

/// Highest frequency of a frequency response, Hz (far above the wheel hop near 10 Hz and the
/// 80 Hz top of ISO 2631-1's weightings; beyond it `2πf` overflows nothing but means nothing).
pub const MAX_FRF_HZ: f64 = 1e4;

/// `n` log-spaced frequencies from `f_min_hz` to `f_max_hz` inclusive, Hz.
pub fn log_frequencies(f_min_hz: f64, f_max_hz: f64, n: usize) -> Result<Vec<f64>> {
    if !(f_min_hz.is_finite() && f_min_hz > 0.0) {
        return Err(BusdynError::invalid(
            "lowest frequency (Hz)",
            f_min_hz,
            "a positive frequency",
        ));
    }
    if !(f_max_hz.is_finite() && f_max_hz > f_min_hz && f_max_hz <= MAX_FRF_HZ) {
        return Err(BusdynError::invalid(
            "highest frequency (Hz)",
            f_max_hz,
            format!("a frequency above the lowest, {f_min_hz} Hz, and at most {MAX_FRF_HZ} Hz"),
        ));
    }
    if !(2..=1_000_000).contains(&n) {
        return Err(BusdynError::invalid(
            "number of frequencies",
            n,
            "2 to 10^6",
        ));
    }
    let r = (f_max_hz / f_min_hz).ln();
    Ok((0..n)
        .map(|k| f_min_hz * (r * k as f64 / (n - 1) as f64).exp())
        .collect())
}

/// Default FRF band of [`frf`] callers: 0.1–100 Hz, 400 log-spaced points (the ISO 2631-1 band
/// 0.5–80 Hz with margin).
pub const DEFAULT_FRF_BAND_HZ: (f64, f64, usize) = (0.1, 100.0, 400);

/// One output's frequency response to one road track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfCurve {
    /// Output name (`acc_driver_m_s2`, `disp_body_m`, `load_front_tyre_n`, …).
    pub name: String,
    /// Unit of the response per metre of road (`1/s2`, `m/m`, `N/m`).
    pub unit: String,
    /// |H| at each frequency, in `unit`.
    pub magnitude: Vec<f64>,
    /// arg H at each frequency, degrees in (−180, 180].
    pub phase_deg: Vec<f64>,
}

/// Frequency responses of every output to one road track (both wheels, exact delay).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfResult {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Wheelbase delay τ = l/V of the rear wheel, s.
    pub wheelbase_delay_s: f64,
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// |Wk(f)| of ISO 2631-1 at each frequency (to overlay on the driver's curve).
    pub wk_magnitude: Vec<f64>,
    /// One curve per output.
    pub outputs: Vec<FrfCurve>,
    /// True when evaluated through the modal decomposition (false: direct solve fallback).
    pub modal: bool,
}

/// Frequency responses of every output of [`super::outputs::all_outputs`] for `params` at
/// `speed_kmh`, at the frequencies `frequency_hz` (each positive and finite).
pub fn frf(params: &BusParams, speed_kmh: f64, frequency_hz: &[f64]) -> Result<FrfResult> {
    validate_speed_kmh(speed_kmh)?;
    if frequency_hz.is_empty() {
        return Err(BusdynError::invalid(
            "FRF frequencies",
            "none",
            "at least one frequency",
        ));
    }
    if let Some(f) = frequency_hz
        .iter()
        .find(|f| !(f.is_finite() && **f > 0.0 && **f <= MAX_FRF_HZ))
    {
        return Err(BusdynError::invalid(
            "FRF frequency (Hz)",
            f,
            format!("positive frequencies of at most {MAX_FRF_HZ} Hz"),
        ));
    }
    let model = Model::new(params)?;
    let fr = FrequencyResponse::new(&model, all_outputs(&model))?;
    let delay = params.wheelbase() / (speed_kmh / 3.6);
    let n_out = fr.outputs().len();
    let mut mag = vec![Vec::with_capacity(frequency_hz.len()); n_out];
    let mut ph = vec![Vec::with_capacity(frequency_hz.len()); n_out];
    let mut h = Vec::with_capacity(n_out);
    for &f in frequency_hz {
        fr.track(f, delay, &mut h);
        for (y, v) in h.iter().enumerate() {
            mag[y].push(v.norm());
            ph[y].push(v.arg().to_degrees());
        }
    }
    let outputs = fr
        .outputs()
        .iter()
        .zip(mag.into_iter().zip(ph))
        .map(|(o, (magnitude, phase_deg))| FrfCurve {
            name: o.name.clone(),
            unit: o.frf_unit.to_string(),
            magnitude,
            phase_deg,
        })
        .collect();
    Ok(FrfResult {
        speed_kmh,
        wheelbase_delay_s: delay,
        frequency_hz: frequency_hz.to_vec(),
        wk_magnitude: frequency_hz
            .iter()
            .map(|&f| Weighting::Wk.magnitude(f))
            .collect(),
        outputs,
        modal: fr.is_modal(),
    })
}
