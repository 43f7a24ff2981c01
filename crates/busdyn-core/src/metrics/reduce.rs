//! Reductions over long records with four interleaved partial results.
//!
//! A serial `Σ` waits for each addition before the next (about 4 cycles per sample); four
//! independent partial sums let the additions overlap, which makes the metric passes of a
//! sweep case several times faster. The rounding differs from a serial sum only in the last
//! bits (both are sums of the same terms in a fixed order), and every caller — single runs and
//! sweeps alike — uses the same order, so a sweep row still equals its single run bit for bit.

const LANES: usize = 4;

/// Σ f(x_k), with four partial sums combined as (s₀ + s₁) + (s₂ + s₃), then the tail.
#[inline]
pub(crate) fn sum_by(x: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let mut acc = [0.0; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail = chunks.remainder();
    for c in chunks {
        for k in 0..LANES {
            acc[k] += f(c[k]);
        }
    }
    let mut rest = 0.0;
    for &v in tail {
        rest += f(v);
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// [`sum_by`] fed one term at a time, in record order, for a loop that produces the record as
/// it goes: the same four partial sums and the same tail, so the same bits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StreamSum {
    acc: [f64; LANES],
    rest: f64,
    /// Terms that go to the four lanes (the record's length rounded down to a multiple of 4).
    body: usize,
    k: usize,
}

impl StreamSum {
    /// A sum over a record of `n` terms.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            acc: [0.0; LANES],
            rest: 0.0,
            body: n - n % LANES,
            k: 0,
        }
    }

    /// Add the next term.
    #[inline(always)]
    pub(crate) fn push(&mut self, v: f64) {
        if self.k < self.body {
            self.acc[self.k % LANES] += v;
        } else {
            self.rest += v;
        }
        self.k += 1;
    }

    /// The sum, combined as [`sum_by`] combines it.
    pub(crate) fn total(&self) -> f64 {
        (self.acc[0] + self.acc[1]) + (self.acc[2] + self.acc[3]) + self.rest
    }
}

/// Σ x_k.
#[inline]
pub(crate) fn sum(x: &[f64]) -> f64 {
    sum_by(x, |v| v)
}

/// max f(x_k), or `init` for an empty record (`f64::max` semantics: a NaN term is skipped).
#[inline]
pub(crate) fn max_by(x: &[f64], init: f64, f: impl Fn(f64) -> f64) -> f64 {
    let mut acc = [init; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail = chunks.remainder();
    for c in chunks {
        for k in 0..LANES {
            acc[k] = acc[k].max(f(c[k]));
        }
    }
    let mut m = acc[0].max(acc[1]).max(acc[2].max(acc[3]));
    for &v in tail {
        m = m.max(f(v));
    }
    m
}

/// Three running results folded over `x` in four interleaved lanes, each starting at `init`;
/// the lane results are combined as merge(merge(l₀, l₁), merge(l₂, l₃)), then the tail is
/// folded in.
#[inline]
pub(crate) fn lanes3(
    x: &[f64],
    init: [f64; 3],
    step: impl Fn([f64; 3], f64) -> [f64; 3],
    merge: impl Fn([f64; 3], [f64; 3]) -> [f64; 3],
) -> [f64; 3] {
    let mut acc = [init; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail = chunks.remainder();
    for c in chunks {
        for k in 0..LANES {
            acc[k] = step(acc[k], c[k]);
        }
    }
    let mut r = merge(merge(acc[0], acc[1]), merge(acc[2], acc[3]));
    for &v in tail {
        r = step(r, v);
    }
    r
}

/// Whether every sample is finite, checked branch-free in blocks (the check runs on every
/// history of every sweep case, so it must not cost a branch per sample).
#[inline]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    x.chunks(64)
        .all(|c| c.iter().fold(true, |ok, v| ok & v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    // The reference is the plain serial loop; the lane sums must equal it to rounding and
    // cover every tail length.
    #[test]
    fn lane_reductions_equal_the_serial_loops_for_every_tail_length() {
        for n in 0..23 {
            let x: Vec<f64> = (0..n)
                .map(|k| ((k * 7919) % 101) as f64 / 7.0 - 6.0)
                .collect();
            let serial: f64 = x.iter().map(|v| v * v).sum();
            assert!((sum_by(&x, |v| v * v) - serial).abs() <= 1e-12 * serial.max(1.0));
            let serial_max = x.iter().fold(-1.0f64, |m, v| m.max(v.abs()));
            assert_eq!(max_by(&x, -1.0, f64::abs), serial_max);
            assert!(all_finite(&x));
        }
    }

    #[test]
    fn a_streamed_sum_has_the_bits_of_sum_by_for_every_length() {
        for n in 0..23 {
            let x: Vec<f64> = (0..n).map(|k| (0.7 * k as f64).sin() * 1e3 + 0.1).collect();
            let mut s = StreamSum::new(n);
            x.iter().for_each(|&v| s.push(v * v));
            assert_eq!(
                s.total().to_bits(),
                sum_by(&x, |v| v * v).to_bits(),
                "{n} terms"
            );
        }
    }

    #[test]
    fn all_finite_finds_a_bad_sample_anywhere() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in [0, 63, 64, 65, 199] {
                let mut x = vec![1.0; 200];
                x[at] = bad;
                assert!(!all_finite(&x), "{bad} at {at}");
            }
        }
        assert!(all_finite(&[]));
    }

    #[test]
    fn integer_sums_are_exact() {
        let x: Vec<f64> = (1..=1001).map(f64::from).collect();
        assert_eq!(sum(&x), 1001.0 * 1002.0 / 2.0);
    }
}
