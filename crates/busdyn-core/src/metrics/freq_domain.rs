//! Frequency weighting in the frequency domain: the exact analog response applied on the FFT
//! grid of the whole record. No bilinear warping, no sample-rate limit, no start-up transient —
//! the reference against which the time-domain filter is checked (docs/metrics.md,
//! "Frequency-domain a_w").

use std::cell::RefCell;
use std::rc::Rc;

use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

use super::input_checks;
use super::weighting::Weighting;
use crate::error::{BusdynError, Result};

/// Frequency-domain weighted r.m.s. of `signal` (sampled at `fs_hz`) with weighting `w`, in the
/// signal's unit: by Parseval, a_w² = (1/N) Σ_k c_k·|W(f_k)|²·|X_k|²/M over the one-sided bins
/// f_k = k·fs/M of the mean-removed record zero-padded to M ≥ N points (c_k = 1 at DC and at
/// Nyquist for even M, 2 otherwise).
///
/// The mean is removed first: every weighting has |W(0)| = 0, and removing it keeps the padding
/// from turning a constant offset (e.g. gravity in an accelerometer record) into a step. The
/// padding to a length with only factors 2, 3, 5 keeps the FFT fast for any N (a prime N would
/// need Bluestein's algorithm) and treats the record as zero outside rather than periodic, which
/// is what the causal time-domain filter sees too. Errors for fewer than 2 samples, a non-finite
/// sample or fs ≤ 0.
pub fn weighted_rms_freq(signal: &[f64], fs_hz: f64, w: Weighting) -> Result<f64> {
    check(&format!("{w} frequency-domain a_w"), signal, fs_hz)?;
    weighted_rms_freq_checked(signal, fs_hz, w)
}

/// [`weighted_rms_freq`] of a signal its caller has already checked (at least two finite
/// samples, a valid fs).
pub(crate) fn weighted_rms_freq_checked(signal: &[f64], fs_hz: f64, w: Weighting) -> Result<f64> {
    let what = format!("{w} frequency-domain a_w");
    let n = signal.len();
    let m = fast_len(n);
    let mean = super::reduce::sum(signal) / n as f64;
    let mut padded = Vec::with_capacity(m);
    padded.extend(signal.iter().map(|v| v - mean));
    padded.resize(m, 0.0);
    let spectrum = forward(&what, &padded)?;
    let w2 = squared_magnitudes(w, fs_hz, m);
    let sum: f64 = spectrum
        .iter()
        .zip(w2.iter())
        .enumerate()
        .map(|(k, (x, w2))| one_sided_factor(k, m) * w2 * x.norm_sqr())
        .sum();
    Ok((sum / (m as f64 * n as f64)).sqrt())
}

/// The smallest length ≥ n whose only prime factors are 2, 3 and 5.
fn fast_len(n: usize) -> usize {
    let mut m = n.max(2);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// Weighted time history by FFT: the DFT of `signal` times the exact complex analog response
/// H(j2πf_k), inverted. Same length and unit as the input; magnitude *and* phase of the ISO
/// cascade (unlike a zero-phase |W| multiplication, which gives different crest factor, MTVV
/// and VDV).
///
/// The weighting is circular: the end of the record wraps into its beginning through the
/// filter's memory (the 0.4 Hz high-pass decays with a 0.56 s time constant, Wf's with 2.8 s).
/// Pad the record with zeros yourself, or discard its first seconds, if it does not start and
/// end at rest. At Nyquist (even N) the real gain |H(fs/2)| is used, so that
/// `rms(weight_freq(x))` equals [`weighted_rms_freq`]`(x)`. Errors as [`weighted_rms_freq`].
pub fn weight_freq(signal: &[f64], fs_hz: f64, w: Weighting) -> Result<Vec<f64>> {
    let what = format!("{w} frequency-domain weighting");
    check(&what, signal, fs_hz)?;
    let n = signal.len();
    let mut spectrum = forward(&what, signal)?;
    let last = spectrum.len() - 1;
    for (k, x) in spectrum.iter_mut().enumerate() {
        let f = k as f64 * fs_hz / n as f64;
        *x = if k == 0 {
            Complex::new(0.0, 0.0) // H(0) = 0 for every weighting
        } else if n.is_multiple_of(2) && k == last {
            Complex::new(x.re * w.magnitude(f), 0.0)
        } else {
            *x * w.response(f)
        };
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let inverse = planner.plan_fft_inverse(n);
    let mut out = inverse.make_output_vec();
    inverse
        .process(&mut spectrum, &mut out)
        .map_err(|e| fft_error(&what, e))?;
    let scale = 1.0 / n as f64; // realfft does not normalise
    out.iter_mut().for_each(|v| *v *= scale);
    Ok(out)
}

fn check(what: &str, signal: &[f64], fs_hz: f64) -> Result<()> {
    input_checks::sample_rate(what, fs_hz)?;
    input_checks::signal(what, signal, 2, "two samples make the shortest spectrum")
}

fn forward(what: &str, signal: &[f64]) -> Result<Vec<Complex<f64>>> {
    // Sweeps evaluate thousands of records of one length: keep the plans per thread.
    thread_local! {
        static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
    }
    let fft = PLANNER.with(|p| p.borrow_mut().plan_fft_forward(signal.len()));
    let mut input = signal.to_vec(); // realfft uses its input as scratch
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut input, &mut spectrum)
        .map_err(|e| fft_error(what, e))?;
    Ok(spectrum)
}

/// |W(k·fs/m)|² for k = 0..=m/2, cached per thread for the last few (weighting, fs, m).
fn squared_magnitudes(w: Weighting, fs_hz: f64, m: usize) -> Rc<Vec<f64>> {
    type Key = (Weighting, u64, usize);
    thread_local! {
        static CACHE: RefCell<Vec<(Key, Rc<Vec<f64>>)>> = const { RefCell::new(Vec::new()) };
    }
    let key = (w, fs_hz.to_bits(), m);
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if let Some((_, v)) = c.iter().find(|(k, _)| *k == key) {
            return v.clone();
        }
        let table = Rc::new(
            (0..=m / 2)
                .map(|k| w.magnitude(k as f64 * fs_hz / m as f64).powi(2))
                .collect::<Vec<f64>>(),
        );
        if c.len() >= 8 {
            c.remove(0);
        }
        c.push((key, table.clone()));
        table
    })
}

/// Weight of bin `k` of an `n`-point real DFT in a one-sided power sum.
pub(crate) fn one_sided_factor(k: usize, n: usize) -> f64 {
    if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
        1.0
    } else {
        2.0
    }
}

fn fft_error(what: &str, e: realfft::FftError) -> BusdynError {
    BusdynError::Numerical {
        what: what.to_string(),
        message: format!("FFT failed: {e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_len_is_the_next_number_with_prime_factors_2_3_5() {
        // Independent route: every 2^a 3^b 5^c up to 2·10⁶, sorted; the answer for n is the first
        // of them ≥ max(n, 2).
        let top = 2_000_000usize;
        let mut smooth = Vec::new();
        let mut p2 = 1;
        while p2 <= top {
            let mut p3 = p2;
            while p3 <= top {
                let mut p5 = p3;
                while p5 <= top {
                    smooth.push(p5);
                    p5 *= 5;
                }
                p3 *= 3;
            }
            p2 *= 2;
        }
        smooth.sort_unstable();
        let next = |n: usize| smooth[smooth.partition_point(|&m| m < n.max(2))];
        for n in (0..=20_000).chain([1_000_001, 1_048_577, 1_999_999]) {
            assert_eq!(fast_len(n), next(n), "n = {n}");
        }
        // The nominal run's 7 001 samples pad to 7 200 = 2⁵·3²·5²; 1 001 to 1 024.
        assert_eq!(fast_len(7001), 7200);
        assert_eq!(fast_len(1001), 1024);
        assert_eq!(fast_len(0), 2);
    }
}
