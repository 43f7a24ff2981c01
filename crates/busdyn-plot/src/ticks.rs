//! Where ticks go and how their labels read: round steps of 1, 2 or 5 × 10^k on linear axes,
//! decades (with 2…9 minor ticks) on log10 axes, numbers with just the decimals the step needs.

/// One tick: its value and, for a labelled (major) tick, its label.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tick {
    pub value: f64,
    pub label: Option<String>,
}

/// The smallest step of 1, 2 or 5 × 10^k (with `with_quarter`, also 2.5 × 10^k) that is at
/// least `raw` (which must be positive and finite).
pub(crate) fn nice_step(raw: f64, with_quarter: bool) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    let mantissas: &[f64] = if with_quarter {
        &[1.0, 2.0, 2.5, 5.0, 10.0]
    } else {
        &[1.0, 2.0, 5.0, 10.0]
    };
    let m = mantissas
        .iter()
        .copied()
        .find(|&m| m * mag >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0);
    m * mag
}

/// Step for about `target` intervals across [lo, hi] (lo < hi).
pub(crate) fn linear_step(lo: f64, hi: f64, target: usize) -> f64 {
    nice_step((hi - lo) / target.max(1) as f64, false)
}

/// [lo, hi] widened outwards to multiples of the step, so the end ticks sit on the frame.
pub(crate) fn expand_linear(lo: f64, hi: f64, target: usize) -> (f64, f64) {
    let step = linear_step(lo, hi, target);
    let eps = 1e-9;
    (
        (lo / step + eps).floor() * step,
        (hi / step - eps).ceil() * step,
    )
}

/// Labelled ticks at multiples of a round step inside [lo, hi].
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<Tick> {
    let step = linear_step(lo, hi, target);
    let tol = 1e-9 * step;
    let first = ((lo - tol) / step).ceil() as i64;
    let last = ((hi + tol) / step).floor() as i64;
    (first..=last)
        .map(|m| {
            let v = m as f64 * step;
            Tick {
                value: v,
                label: Some(format_tick(v, step)),
            }
        })
        .collect()
}

/// [lo, hi] (both positive) widened to whole decades.
pub(crate) fn expand_log(lo: f64, hi: f64) -> (f64, f64) {
    let eps = 1e-9;
    (
        10f64.powf((lo.log10() + eps).floor()),
        10f64.powf((hi.log10() - eps).ceil()),
    )
}

/// Ticks on a log10 axis over [lo, hi] (both positive): labelled decades, unlabelled 2…9
/// multiples between them. A range holding fewer than two decades also labels 2 and 5 × 10^k
/// (and, under one decade, every multiple), so there are always labels to read values by.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Vec<Tick> {
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let decades = (k0..=k1).filter(|&k| inside(10f64.powi(k))).count();
    let many = k1 - k0 > 8;
    let mut out = Vec::new();
    for k in k0..=k1 {
        let base = 10f64.powi(k);
        for m in 1..=9 {
            if many && m > 1 {
                break; // minor ticks would crowd a long axis
            }
            let v = m as f64 * base;
            if !inside(v) {
                continue;
            }
            let labelled = m == 1 || (decades < 2 && (m == 2 || m == 5)) || decades == 0;
            out.push(Tick {
                value: v,
                label: labelled.then(|| format_log_tick(m, k)),
            });
        }
    }
    if many {
        // Label every second (or third…) decade so labels do not collide.
        let stride = ((k1 - k0) as usize).div_ceil(8);
        for (i, t) in out.iter_mut().enumerate() {
            if i % stride != 0 {
                t.label = None;
            }
        }
    }
    out
}

/// Decimal places that show multiples of `step` exactly (0.25 → 2, 5 → 0).
pub(crate) fn decimals_for(step: f64) -> usize {
    (0..=8)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(8)
}

/// A tick label at a multiple of `step`: as many decimals as the step needs ("0.25", "−40"),
/// scientific ("1.5e−7") when the numbers are tiny or huge; rounding noise next to zero
/// (5.6e−17 for 0) prints as zero. Negative numbers take the typographic minus sign.
pub(crate) fn format_tick(v: f64, step: f64) -> String {
    let v = if v.abs() <= 1e-9 * step.abs() { 0.0 } else { v };
    let mag = v.abs().max(step.abs());
    let s = if (1e-4..1e6).contains(&mag) && decimals_for(step) <= 6 {
        format!("{v:.*}", decimals_for(step))
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exp}")
    };
    s.replace('-', "\u{2212}")
}

/// Label of m × 10^k on a log axis: plain ("0.02", "500") within 10^−3 … 10^4, else "m×10ᵏ" with
/// a superscript exponent.
fn format_log_tick(m: u32, k: i32) -> String {
    if (-3..=4).contains(&k) {
        let v = f64::from(m) * 10f64.powi(k);
        format!("{v:.*}", (-k).max(0) as usize)
    } else {
        let sup: String = k
            .to_string()
            .chars()
            .map(|c| match c {
                '-' => '\u{207b}',
                d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
            })
            .collect();
        if m == 1 {
            format!("10{sup}")
        } else {
            format!("{m}×10{sup}")
        }
    }
}

/// A value printed for a reader (contour labels, bar values), with `decimals` places, or in
/// scientific notation when that would be unreadable.
pub(crate) fn format_value(v: f64, decimals: usize) -> String {
    let s = if v == 0.0 || ((1e-4..1e6).contains(&v.abs()) && decimals <= 6) {
        format!("{v:.decimals$}")
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exp}")
    };
    s.replace('-', "\u{2212}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &[Tick]) -> Vec<&str> {
        t.iter().filter_map(|t| t.label.as_deref()).collect()
    }

    #[test]
    fn linear_ticks_are_round_and_cover_the_range() {
        assert_eq!(nice_step(0.08, true), 0.1);
        assert_eq!(nice_step(0.021, true), 0.025);
        assert_eq!(nice_step(0.021, false), 0.05);
        assert_eq!(expand_linear(-3.0, 7.0, 5), (-4.0, 8.0));
        let t = linear_ticks(-4.0, 8.0, 6);
        assert_eq!(labels(&t), ["−4", "−2", "0", "2", "4", "6", "8"]);
        let t = linear_ticks(0.0, 1.0, 5);
        assert_eq!(labels(&t), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = linear_ticks(-50.0, 50.0, 5);
        assert_eq!(labels(&t), ["−40", "−20", "0", "20", "40"]);
    }

    #[test]
    fn tick_labels_of_tiny_huge_and_noisy_values() {
        assert_eq!(format_tick(-0.0, 1.0), "0");
        assert_eq!(format_tick(5.6e-17, 0.1), "0.0");
        assert_eq!(format_tick(0.35, 0.05), "0.35");
        assert_eq!(format_tick(1.5e-7, 5e-8), "1.5e\u{2212}7");
        assert_eq!(format_tick(-2.0e7, 1e7), "\u{2212}2e7");
        assert_eq!(decimals_for(0.25), 2);
        assert_eq!(decimals_for(5.0), 0);
    }

    #[test]
    fn log_ticks_label_decades() {
        let t = log_ticks(0.1, 100.0);
        assert_eq!(labels(&t), ["0.1", "1", "10", "100"]);
        assert_eq!(
            t.len(),
            3 * 9 + 1,
            "2…9 minor ticks in each of three decades"
        );
        assert_eq!(expand_log(0.5, 50.0), (0.1, 100.0));
        assert_eq!(expand_log(1.0, 100.0), (1.0, 100.0));
        let t = log_ticks(1e-9, 1e-3);
        assert_eq!(labels(&t)[0], "10\u{207b}\u{2079}");
        let t = log_ticks(2.0, 30.0);
        assert_eq!(labels(&t), ["2", "5", "10", "20"]);
        let t = log_ticks(1e-12, 1e2);
        let l = labels(&t);
        assert!(l.len() <= 9 && l.len() >= 5, "{l:?}");
    }
}
