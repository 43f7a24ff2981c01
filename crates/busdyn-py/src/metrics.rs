//! The core's metrics (ISO 2631-1 weighting and comfort, signal statistics, Welch PSD, road
//! load and damage) as functions on plain numpy arrays, and the per-run bundle behind
//! `Simulation.metrics()`.
//!
//! Structured results are converted through their serde form, so the dict keys are exactly the
//! field names the core serialises (the names the CLI's JSON output uses).

use busdyn_core::metrics::comfort::{self as core_comfort, DEFAULT_TAU_S};
use busdyn_core::metrics::{
    AxleLoadMetrics, ComfortMetrics, Detrend, SignalStats, Weighting, WelchConfig, Window,
    comfort_label as core_label, freq_domain, road_load, stats, weight, welch as core_welch,
};
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use serde::Serialize;

use crate::convert::{CoreResult, core_err, invalid, matrix, vec_f64};

/// Any serialisable core value as plain Python objects (dict, list, float, int, str, bool,
/// None for a missing value), keys in the struct's field order, converted directly by
/// `pythonize` (every float arrives with its exact bits).
pub fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| {
        core_err(busdyn_core::BusdynError::Numerical {
            what: "conversion to Python".into(),
            message: e.to_string(),
        })
    })
}

// The running r.m.s. defaults below are written as the literal 1.0 so Python sees the value in
// the signature; this keeps them equal to the core's recommended integration time.
const _: () = assert!(DEFAULT_TAU_S == 1.0);

/// A weighting by name ("Wk", case-insensitive).
fn weighting_of(name: &str) -> PyResult<Weighting> {
    name.parse().py()
}

/// Names of the ISO 2631-1 frequency weightings.
pub fn weighting_names() -> Vec<&'static str> {
    Weighting::ALL.iter().map(|w| w.name()).collect()
}

/// Frequency-weight `signal` (sampled at `fs` Hz) with an ISO 2631-1 weighting: `"Wk"`
/// (vertical seat), `"Wd"`, `"Wc"`, `"We"`, `"Wf"`, `"Wj"` or `"Wb"`. `method="filter"` runs the
/// causal digital filter, starting in the steady state of the record's mean (the same as removing the mean: every weighting blocks DC) (fs must be at least 2.5 times the weighting's band-limiting
/// frequency, 250 Hz for Wk); `method="fft"` applies the exact analog response on the record's
/// FFT grid (circular). Same unit as the input. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (signal, fs, weighting = "Wk", *, method = "filter"))]
pub fn weighting<'py>(
    py: Python<'py>,
    signal: &Bound<'py, PyAny>,
    fs: f64,
    weighting: &str,
    method: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = vec_f64(signal, "signal")?;
    let w = weighting_of(weighting)?;
    let out = match method {
        "filter" => crate::convert::detach(py, move || weight(&x, fs, w)),
        "fft" => crate::convert::detach(py, move || freq_domain::weight_freq(&x, fs, w)),
        other => return Err(invalid("weighting method", other, "\"filter\" or \"fft\"")),
    }
    .py()?;
    Ok(PyArray1::from_vec(py, out))
}

/// Weighting factor |W(f)| of the analog ISO 2631-1 weighting at `freq_hz` (a number or a 1-D
/// array; the ISO tables list it times 1000).
#[pyfunction]
#[pyo3(signature = (freq_hz, weighting = "Wk"))]
pub fn weighting_factor<'py>(
    py: Python<'py>,
    freq_hz: &Bound<'py, PyAny>,
    weighting: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let w = weighting_of(weighting)?;
    if let Ok(f) = freq_hz.extract::<f64>() {
        return Ok(PyFloat::new(py, w.response_at(f).py()?.norm()).into_any());
    }
    let f = vec_f64(freq_hz, "freq_hz")?;
    let m: Vec<f64> = f.iter().map(|&x| w.magnitude(x)).collect();
    Ok(PyArray1::from_vec(py, m).into_any())
}

/// Complex response H(j 2 pi f) of the analog ISO 2631-1 weighting at `freq_hz` (a number or a
/// 1-D array).
#[pyfunction]
#[pyo3(signature = (freq_hz, weighting = "Wk"))]
pub fn weighting_response<'py>(
    py: Python<'py>,
    freq_hz: &Bound<'py, PyAny>,
    weighting: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let w = weighting_of(weighting)?;
    if let Ok(f) = freq_hz.extract::<f64>() {
        let h = w.response_at(f).py()?;
        return Ok(pyo3::types::PyComplex::from_doubles(py, h.re, h.im).into_any());
    }
    let f = vec_f64(freq_hz, "freq_hz")?;
    let h: Vec<Complex64> = f
        .iter()
        .map(|&x| {
            let c = w.response(x);
            Complex64::new(c.re, c.im)
        })
        .collect();
    Ok(PyArray1::from_vec(py, h).into_any())
}

/// The digital weighting filter that `weighting(..., method="filter")` runs at sample rate
/// `fs`, as second-order sections in SciPy's layout: rows `[b0, b1, b2, 1, a1, a2]` (usable with
/// `scipy.signal.sosfilt`).
#[pyfunction]
#[pyo3(signature = (fs, weighting = "Wk"))]
pub fn weighting_sos<'py>(
    py: Python<'py>,
    fs: f64,
    weighting: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let w = weighting_of(weighting)?;
    let f = w.design(fs).py()?;
    let s = f.sections();
    let m = nalgebra::DMatrix::from_fn(s.len(), 6, |i, j| match j {
        0..=2 => s[i].b[j],
        3 => 1.0,
        _ => s[i].a[j - 4],
    });
    Ok(matrix(py, &m))
}

/// Everything ISO 2631-1 clause 6 and Annex C say about one unweighted acceleration record
/// `signal` sampled at `fs` Hz, weighted with `weighting`: a_w, the frequency-domain a_w, MTVV
/// (linear and exponential, tau = 1 s), VDV, eVDV, crest factor, the 6.2/6.3 ratios and checks,
/// and the comfort label(s). Returns a dict. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (signal, fs, weighting = "Wk"))]
pub fn comfort<'py>(
    py: Python<'py>,
    signal: &Bound<'py, PyAny>,
    fs: f64,
    weighting: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let x = vec_f64(signal, "signal")?;
    let w = weighting_of(weighting)?;
    let m = crate::convert::detach(py, move || ComfortMetrics::compute(&x, fs, w)).py()?;
    to_py(py, &m)
}

/// Weighted r.m.s. a_w of an already weighted signal (ISO 2631-1 Eq. 1).
#[pyfunction]
pub fn weighted_rms(aw: &Bound<'_, PyAny>) -> PyResult<f64> {
    core_comfort::weighted_rms(&vec_f64(aw, "aw")?).py()
}

/// Frequency-domain a_w of an unweighted signal: the exact analog |W|^2 on the record's FFT
/// grid (no start-up transient).
#[pyfunction]
#[pyo3(signature = (signal, fs, weighting = "Wk"))]
pub fn weighted_rms_fft(signal: &Bound<'_, PyAny>, fs: f64, weighting: &str) -> PyResult<f64> {
    let x = vec_f64(signal, "signal")?;
    freq_domain::weighted_rms_freq(&x, fs, weighting_of(weighting)?).py()
}

/// Running r.m.s. of a weighted signal with integration time `tau` s (ISO 2631-1 Eq. 2,
/// `method="linear"`, or Eq. 3, `method="exponential"`), one value per sample.
#[pyfunction]
#[pyo3(signature = (aw, fs, tau = 1.0, method = "linear"))]
pub fn running_rms<'py>(
    py: Python<'py>,
    aw: &Bound<'py, PyAny>,
    fs: f64,
    tau: f64,
    method: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = vec_f64(aw, "aw")?;
    let out = match method {
        "linear" => core_comfort::running_rms_linear(&x, fs, tau),
        "exponential" => core_comfort::running_rms_exponential(&x, fs, tau),
        other => {
            return Err(invalid(
                "running r.m.s. method",
                other,
                "\"linear\" or \"exponential\"",
            ));
        }
    }
    .py()?;
    Ok(PyArray1::from_vec(py, out))
}

/// Maximum transient vibration value of a weighted signal: the largest running r.m.s. with
/// integration time `tau` s (ISO 2631-1 Eq. 4; `method="linear"` or `"exponential"`).
#[pyfunction]
#[pyo3(signature = (aw, fs, tau = 1.0, method = "linear"))]
pub fn mtvv(aw: &Bound<'_, PyAny>, fs: f64, tau: f64, method: &str) -> PyResult<f64> {
    let x = vec_f64(aw, "aw")?;
    match method {
        "linear" => core_comfort::mtvv(&x, fs, tau),
        "exponential" => core_comfort::mtvv_exponential(&x, fs, tau),
        other => {
            return Err(invalid(
                "MTVV method",
                other,
                "\"linear\" or \"exponential\"",
            ));
        }
    }
    .py()
}

/// Vibration dose value (integral of aw^4 dt)^(1/4) of a weighted signal, m/s^1.75
/// (ISO 2631-1 Eq. 5).
#[pyfunction]
pub fn vdv(aw: &Bound<'_, PyAny>, fs: f64) -> PyResult<f64> {
    core_comfort::vdv(&vec_f64(aw, "aw")?, fs).py()
}

/// Crest factor max|aw| / a_w of a weighted signal (ISO 2631-1 6.2.1).
#[pyfunction]
pub fn crest_factor(aw: &Bound<'_, PyAny>) -> PyResult<f64> {
    core_comfort::crest_factor(&vec_f64(aw, "aw")?).py()
}

/// The primary ISO 2631-1 Annex C comfort reaction for an overall weighted acceleration
/// (m/s^2): the most severe range that contains it (as the paper reports).
#[pyfunction]
pub fn comfort_label(aw: f64) -> PyResult<&'static str> {
    Ok(core_label::comfort_label(aw).py()?.as_str())
}

/// Every ISO 2631-1 Annex C reaction whose range contains `aw` (m/s^2), mildest first.
#[pyfunction]
pub fn comfort_labels(aw: f64) -> PyResult<Vec<&'static str>> {
    Ok(core_label::comfort_labels(aw)
        .py()?
        .into_iter()
        .map(|l| l.as_str())
        .collect())
}

/// The paper's Table 3 statistics of a signal: max, min, mean, dispersion (population
/// variance), std, rms. Returns a dict.
#[pyfunction]
pub fn signal_stats<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let s = SignalStats::of(&vec_f64(x, "x")?).py()?;
    to_py(py, &s)
}

/// The `q`-th percentile (0-100) with numpy's default linear interpolation.
#[pyfunction]
pub fn percentile(x: &Bound<'_, PyAny>, q: f64) -> PyResult<f64> {
    stats::percentile(&vec_f64(x, "x")?, q).py()
}

/// Bin frequencies (Hz) and densities of a one-sided PSD.
pub type Spectrum<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Welch power spectral density of `x` sampled at `fs` Hz, one-sided, (unit)^2/Hz, with SciPy's
/// conventions: `window` "hann" (periodic), "hamming" (symmetric) or "rectangular"; `nperseg`
/// (default min(256, len(x))), `noverlap` (default nperseg // 2), `nfft` (default nperseg),
/// `detrend` "constant", "linear" or "none". Returns `(freq_hz, density)`.
#[pyfunction]
#[pyo3(signature = (x, fs, window = "hann", nperseg = None, noverlap = None, nfft = None, detrend = "constant"))]
#[allow(clippy::too_many_arguments)]
pub fn welch<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    window: &str,
    nperseg: Option<i64>,
    noverlap: Option<i64>,
    nfft: Option<i64>,
    detrend: &str,
) -> PyResult<Spectrum<'py>> {
    let v = vec_f64(x, "x")?;
    let count = |name: &str, n: i64| {
        usize::try_from(n)
            .map_err(|_| invalid(&format!("Welch {name}"), n, "a non-negative integer"))
    };
    let l = match nperseg {
        Some(n) => count("nperseg", n)?,
        None => v.len().min(256),
    };
    let cfg = WelchConfig {
        window: window.parse::<Window>().py()?,
        segment_len: l,
        overlap: match noverlap {
            Some(n) => count("noverlap", n)?,
            None => l / 2,
        },
        nfft: match nfft {
            Some(n) => count("nfft", n)?,
            None => l,
        },
        detrend: detrend.parse::<Detrend>().py()?,
    };
    let psd = crate::convert::detach(py, move || core_welch(&v, fs, &cfg)).py()?;
    Ok((
        PyArray1::from_vec(py, psd.freq_hz),
        PyArray1::from_vec(py, psd.density),
    ))
}

/// Road-load figures of one axle's load history `load` (N) against its static load (N):
/// DLC, crest factor, Eisenmann's factor, the mean (Z/Z_st)^n damage factor with exponent `n`,
/// the zero-load (lift-off) fraction and the load statistics. Returns a dict.
#[pyfunction]
#[pyo3(signature = (load, static_load, n = 4.0))]
pub fn axle_load_metrics<'py>(
    py: Python<'py>,
    load: &Bound<'py, PyAny>,
    static_load: f64,
    n: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let z = vec_f64(load, "load")?;
    to_py(py, &AxleLoadMetrics::compute(&z, static_load, n).py()?)
}

/// Eisenmann's dynamic road stress factor 1 + 6 DLC^2 + 3 DLC^4 (the mean of (Z/Z_st)^4 for a
/// Gaussian load); a negative or non-finite DLC is an error.
#[pyfunction]
pub fn eisenmann_factor(dlc: f64) -> PyResult<f64> {
    road_load::gaussian_eisenmann_n(dlc, 4).py()
}

/// The `q`-th percentile over road locations of the normalised aggregate force
/// (P_f^n + P_r^n)/(P_f,st^n + P_r,st^n) of two axles (Cebon's spatial damage criterion); both
/// histories sampled from t = 0 at `dt` s, the rear axle reaching each location `delay` s
/// (wheelbase / speed) after the front.
#[pyfunction]
#[pyo3(signature = (front, front_static, rear, rear_static, dt, delay, n = 4.0, q = 95.0))]
#[allow(clippy::too_many_arguments)]
pub fn spatial_damage(
    py: Python<'_>,
    front: &Bound<'_, PyAny>,
    front_static: f64,
    rear: &Bound<'_, PyAny>,
    rear_static: f64,
    dt: f64,
    delay: f64,
    n: f64,
    q: f64,
) -> PyResult<f64> {
    let f = vec_f64(front, "front")?;
    let r = vec_f64(rear, "rear")?;
    crate::convert::detach(py, move || {
        road_load::spatial_damage_percentile(&f, front_static, &r, rear_static, dt, delay, n, q)
    })
    .py()
}

/// Register every metric function in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("WEIGHTINGS", weighting_names())?;
    m.add_function(wrap_pyfunction!(weighting, m)?)?;
    m.add_function(wrap_pyfunction!(weighting_factor, m)?)?;
    m.add_function(wrap_pyfunction!(weighting_response, m)?)?;
    m.add_function(wrap_pyfunction!(weighting_sos, m)?)?;
    m.add_function(wrap_pyfunction!(comfort, m)?)?;
    m.add_function(wrap_pyfunction!(weighted_rms, m)?)?;
    m.add_function(wrap_pyfunction!(weighted_rms_fft, m)?)?;
    m.add_function(wrap_pyfunction!(running_rms, m)?)?;
    m.add_function(wrap_pyfunction!(mtvv, m)?)?;
    m.add_function(wrap_pyfunction!(vdv, m)?)?;
    m.add_function(wrap_pyfunction!(crest_factor, m)?)?;
    m.add_function(wrap_pyfunction!(comfort_label, m)?)?;
    m.add_function(wrap_pyfunction!(comfort_labels, m)?)?;
    m.add_function(wrap_pyfunction!(signal_stats, m)?)?;
    m.add_function(wrap_pyfunction!(percentile, m)?)?;
    m.add_function(wrap_pyfunction!(welch, m)?)?;
    m.add_function(wrap_pyfunction!(axle_load_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(eisenmann_factor, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_damage, m)?)?;
    Ok(())
}
