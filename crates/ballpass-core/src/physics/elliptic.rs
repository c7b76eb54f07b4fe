//! Complete elliptic integrals of the first and second kind by the arithmetic–geometric mean.
//!
//! K(m) = π / (2 AGM(1, √(1 − m))),  E(m) = K(m) · (1 − Σ_{n≥0} 2^{n−1} c_n²), c_0² = m,
//! with m = k² the parameter (Abramowitz & Stegun 17.6). The AGM converges quadratically: five or
//! six iterations reach machine precision for m < 1 − 1e−12.

use std::f64::consts::PI;

/// K(m) and E(m) for the parameter m = k² in [0, 1). Returns `(K, E)`.
///
/// At m = 1, K diverges; values of m ≥ 1 or NaN return `(inf, 1)`, the limit, so callers can
/// detect it without a panic.
pub fn complete_elliptic_integrals(m: f64) -> (f64, f64) {
    if !(m < 1.0) {
        return (f64::INFINITY, 1.0);
    }
    let m = m.max(0.0);
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut sum = 0.5 * m; // 2^{-1} c_0²
    let mut pow2 = 0.5_f64;
    for _ in 0..64 {
        let c = 0.5 * (a - b);
        if c.abs() <= f64::EPSILON * a {
            break;
        }
        let a_next = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = a_next;
        pow2 *= 2.0;
        sum += pow2 * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// Reference values from mpmath 1.3 (`ellipk`, `ellipe`, 20 digits); K(1/2) is also
    /// Γ(1/4)²/(4√π). The AGM is exact to rounding, so the tolerance is a few ulps of the value
    /// (1e-14 relative), tighter than any use in the contact model needs.
    #[test]
    fn matches_reference_values() {
        let cases = [
            (0.0, FRAC_PI_2, FRAC_PI_2),
            (0.1, 1.612_441_348_720_219_4, 1.530_757_636_897_763_2),
            (0.5, 1.854_074_677_301_371_9, 1.350_643_881_047_675_5),
            (0.9, 2.578_092_113_348_173_3, 1.104_774_732_704_073_3),
            (0.99, 3.695_637_362_989_874, 1.015_993_545_025_224),
            (0.999_999, 8.294_051_463_601_062, 1.000_003_897_026_172_2),
        ];
        for (m, k_ref, e_ref) in cases {
            let (k, e) = complete_elliptic_integrals(m);
            assert!(
                (k - k_ref).abs() < 1e-14 * k_ref,
                "K({m}) = {k}, want {k_ref}"
            );
            assert!(
                (e - e_ref).abs() < 1e-14 * e_ref,
                "E({m}) = {e}, want {e_ref}"
            );
        }
    }

    /// Legendre's relation E K' + E' K − K K' = π/2 holds for every m (A&S 17.3.13): an identity
    /// that catches a wrong sum term in E independently of tabulated values.
    #[test]
    fn legendre_relation() {
        for m in [0.05, 0.3, 0.5, 0.7, 0.95] {
            let (k, e) = complete_elliptic_integrals(m);
            let (kp, ep) = complete_elliptic_integrals(1.0 - m);
            let lhs = e * kp + ep * k - k * kp;
            assert!((lhs - PI / 2.0).abs() < 1e-13, "m = {m}: {lhs}");
        }
    }

    #[test]
    fn singular_parameter_is_reported_not_panicked() {
        assert_eq!(complete_elliptic_integrals(1.0).0, f64::INFINITY);
        assert_eq!(complete_elliptic_integrals(f64::NAN).0, f64::INFINITY);
    }
}
