//! Coherence between the left and right wheel tracks of a road (see docs/roads.md, Two
//! tracks): the isotropic-surface model of Dodds & Robson (1973). If the 2-D road surface is
//! isotropic and each track has the ISO 8608 PSD ∝ n^(−w), the normalised cross-spectrum of two
//! parallel tracks a distance B apart is
//! `γ(n) = (2^{1−ν}/Γ(ν))·z^ν·K_ν(z)`, ν = w/2, z = 2π·n·B,
//! with K_ν the modified Bessel function of the second kind; for w = 2, γ = z·K₁(z)
//! (not e^{−z}, which is sometimes quoted). γ → 1 for long wavelengths and → 0 for short ones.

use std::f64::consts::PI;

/// Default distance between the wheel tracks of a bus, m ([`crate::defaults::TRACK_WIDTH_M`]).
pub const DEFAULT_BUS_TRACK_WIDTH_M: f64 = crate::defaults::TRACK_WIDTH_M;

/// Coherence γ(n) of two tracks `track_width_m` apart on an isotropic road of waviness `w`
/// at spatial frequency `n` (cycles/m). 1 at n = 0; requires w > 0.
pub fn isotropic_coherence(n: f64, track_width_m: f64, waviness: f64) -> f64 {
    let z = 2.0 * PI * n.abs() * track_width_m;
    if z == 0.0 {
        return 1.0;
    }
    let nu = 0.5 * waviness;
    let g = (1.0 - nu) * std::f64::consts::LN_2 - libm::lgamma(nu) + nu * z.ln();
    (g.exp() * bessel_k(nu, z)).clamp(0.0, 1.0)
}

/// K_ν(z) for ν ≥ 0, z > 0 by the trapezoidal rule on K_ν(z) = ∫₀^∞ e^{−z·cosh t}·cosh(νt) dt:
/// the integrand is entire and decays double-exponentially, so a fixed step of 0.05 is accurate
/// to ~1e-13 relative; the sum stops once the terms fall below e^{−40} of the first.
pub(crate) fn bessel_k(nu: f64, z: f64) -> f64 {
    const H: f64 = 0.05;
    // Scale by e^{z} (K_ν(z)·e^z is O(z^{-1/2})) to avoid underflow for large z.
    let term = |t: f64| (-z * (t.cosh() - 1.0)).exp() * (nu * t).cosh();
    let first = term(0.0);
    let mut sum = 0.5 * first;
    let mut k = 1;
    loop {
        let v = term(k as f64 * H);
        sum += v;
        if v < first * 4e-18 || k > 100_000 {
            break;
        }
        k += 1;
    }
    H * sum * (-z).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_k_matches_closed_forms_and_tables() {
        // K_{1/2}(z) = sqrt(π/(2z))·e^{−z} (closed form).
        for z in [1e-3, 0.1, 1.0, 5.0, 30.0, 200.0] {
            let exact = (PI / (2.0 * z)).sqrt() * (-z).exp();
            let got = bessel_k(0.5, z);
            assert!((got / exact - 1.0).abs() < 1e-12, "z {z}: {got} vs {exact}");
        }
        // K_0(1) = 0.42102443824070834, K_1(1) = 0.60190723019723457 (Abramowitz & Stegun
        // Table 9.8).
        assert!((bessel_k(0.0, 1.0) - 0.421_024_438_240_708_3).abs() < 1e-13);
        assert!((bessel_k(1.0, 1.0) - 0.601_907_230_197_234_6).abs() < 1e-13);
        // K_{3/2}(z) = sqrt(π/(2z))·e^{−z}·(1 + 1/z).
        let z = 2.5;
        let exact = (PI / (2.0 * z)).sqrt() * (-z).exp() * (1.0 + 1.0 / z);
        assert!((bessel_k(1.5, z) / exact - 1.0).abs() < 1e-12);
    }

    #[test]
    fn coherence_of_the_isotropic_model() {
        // w = 2, B = 1.8 m: γ(0.1) = 0.54837 and γ(0.05) = 0.79780 (by numerical integration of
        // the isotropic 2-D spectrum); w = 1 gives γ = e^{−z} exactly.
        assert!((isotropic_coherence(0.1, 1.8, 2.0) - 0.54837).abs() < 1e-5);
        assert!((isotropic_coherence(0.05, 1.8, 2.0) - 0.79780).abs() < 1e-5);
        let z = 2.0 * PI * 0.3 * 2.0;
        assert!((isotropic_coherence(0.3, 2.0, 1.0) - (-z).exp()).abs() < 1e-12);
        assert_eq!(isotropic_coherence(0.0, 2.0, 2.0), 1.0);
        assert!(isotropic_coherence(1e-6, 2.0, 2.0) > 0.999_99);
        assert!(isotropic_coherence(5.0, 2.0, 2.0) < 1e-10);
    }
}
