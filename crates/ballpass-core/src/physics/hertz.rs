//! Hertz point contact of a ball on a raceway, after Harris (Rolling Bearing Analysis, ch. 6),
//! the seed paper's Eq. 5, with exact complete elliptic integrals (docs/model.md §3).
//!
//! Curvatures (1/m), ball diameter D: ρ_I1 = ρ_I2 = 2/D; inner raceway ρ_II1 = +2/d_i (convex),
//! outer raceway ρ_II1 = −2/d_o (concave); groove ρ_II2 = −1/r. Index 1 is the rolling
//! direction, 2 the transverse (groove) direction.
//!
//! Σρ = ρ_I1 + ρ_I2 + ρ_II1 + ρ_II2,  F(ρ) = [(ρ_I1 − ρ_I2) + (ρ_II1 − ρ_II2)] / Σρ.
//! κ = a/b solves F(ρ) = [(κ² + 1) E(e) − 2 K(e)] / [(κ² − 1) E(e)], e² = 1 − 1/κ².
//! a* = (2κ²E/π)^{1/3}, b* = (2E/(πκ))^{1/3}, δ* = (2K/π)(π/(2κ²E))^{1/3}.
//! With η = Σ(1−ν²)/E (the paper's 1/E', Eq. 2): a = a* (3Qη/(2Σρ))^{1/3}, b likewise,
//! δ = δ* (3Qη/(2Σρ))^{2/3} Σρ/2, hence Q = K δ^{3/2} with K = (2/(δ*Σρ))^{3/2} · 2Σρ/(3η).

use std::f64::consts::PI;

use super::elliptic::complete_elliptic_integrals;
use crate::bearing::Material;

/// Which raceway a contact is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Race {
    /// Inner raceway (convex in the rolling direction).
    Inner,
    /// Outer raceway (concave in the rolling direction).
    Outer,
}

/// The principal curvatures of a ball–raceway contact, 1/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curvature {
    /// ρ_I1 (ball, rolling direction), 1/m.
    pub rho_i1_per_m: f64,
    /// ρ_I2 (ball, transverse), 1/m.
    pub rho_i2_per_m: f64,
    /// ρ_II1 (raceway, rolling direction; negative when concave), 1/m.
    pub rho_ii1_per_m: f64,
    /// ρ_II2 (groove, transverse; negative, concave), 1/m.
    pub rho_ii2_per_m: f64,
}

impl Curvature {
    /// A ball of diameter `ball_diameter_m` in a groove of radius `groove_radius_m` on a raceway
    /// of (groove-bottom) diameter `raceway_diameter_m`.
    pub fn ball_on_race(
        ball_diameter_m: f64,
        raceway_diameter_m: f64,
        groove_radius_m: f64,
        race: Race,
    ) -> Self {
        let rho_ball = 2.0 / ball_diameter_m;
        let rho_race = 2.0 / raceway_diameter_m;
        Self {
            rho_i1_per_m: rho_ball,
            rho_i2_per_m: rho_ball,
            rho_ii1_per_m: match race {
                Race::Inner => rho_race,
                Race::Outer => -rho_race,
            },
            rho_ii2_per_m: -1.0 / groove_radius_m,
        }
    }

    /// Σρ, 1/m.
    pub fn sum_per_m(&self) -> f64 {
        self.rho_i1_per_m + self.rho_i2_per_m + self.rho_ii1_per_m + self.rho_ii2_per_m
    }

    /// The curvature difference F(ρ), dimensionless, in [0, 1).
    pub fn difference(&self) -> f64 {
        ((self.rho_i1_per_m - self.rho_i2_per_m) + (self.rho_ii1_per_m - self.rho_ii2_per_m))
            / self.sum_per_m()
    }

    /// Effective radius of the contact in the rolling direction, R_x = 1/(ρ_I1 + ρ_II1), m.
    pub fn rolling_radius_m(&self) -> f64 {
        1.0 / (self.rho_i1_per_m + self.rho_ii1_per_m)
    }

    /// Effective radius across the groove, R_y = 1/(ρ_I2 + ρ_II2), m.
    pub fn transverse_radius_m(&self) -> f64 {
        1.0 / (self.rho_i2_per_m + self.rho_ii2_per_m)
    }
}

/// F(ρ) as a function of the ellipticity κ ≥ 1 (the inverse of what [`solve_ellipticity`]
/// solves).
pub fn curvature_difference_of_ellipticity(kappa: f64) -> f64 {
    if kappa <= 1.0 {
        return 0.0;
    }
    let m = 1.0 - 1.0 / (kappa * kappa);
    let (k, e) = complete_elliptic_integrals(m);
    ((kappa * kappa + 1.0) * e - 2.0 * k) / ((kappa * kappa - 1.0) * e)
}

/// Solves F(ρ) = [(κ² + 1)E − 2K]/[(κ² − 1)E] for κ by bisection on ln κ (F is monotonic in κ).
/// F = 0 (a sphere on a flat, or equal curvatures) gives κ = 1; F is clamped below 1 − 1e−12.
pub fn solve_ellipticity(f_rho: f64) -> f64 {
    if !(f_rho > 1e-12) {
        return 1.0;
    }
    let f = f_rho.min(1.0 - 1e-12);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while curvature_difference_of_ellipticity(hi.exp()) < f && hi < 60.0 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if curvature_difference_of_ellipticity(mid.exp()) < f {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// One ball–raceway Hertz contact: its dimensionless coefficients and load–deflection law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// The curvatures.
    pub curvature: Curvature,
    /// Ellipticity κ = a/b.
    pub kappa: f64,
    /// Complete elliptic integral of the first kind at e² = 1 − 1/κ².
    pub elliptic_k: f64,
    /// Complete elliptic integral of the second kind.
    pub elliptic_e: f64,
    /// a* (semi-major axis coefficient).
    pub a_star: f64,
    /// b* (semi-minor axis coefficient).
    pub b_star: f64,
    /// δ* (deflection coefficient).
    pub delta_star: f64,
    /// η = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ = 1/E', 1/Pa (Eq. 2).
    pub compliance_per_pa: f64,
    /// K_p in Q = K_p δ^{3/2}, N/m^{3/2}.
    pub stiffness_n_per_m1_5: f64,
}

impl HertzContact {
    /// The contact of two materials with the given curvatures.
    pub fn new(curvature: Curvature, body1: &Material, body2: &Material) -> Self {
        Self::with_compliance(
            curvature,
            body1.compliance_per_pa() + body2.compliance_per_pa(),
        )
    }

    /// The contact given η = Σ(1−ν²)/E directly, 1/Pa.
    pub fn with_compliance(curvature: Curvature, compliance_per_pa: f64) -> Self {
        let kappa = solve_ellipticity(curvature.difference());
        let m = 1.0 - 1.0 / (kappa * kappa);
        let (k, e) = complete_elliptic_integrals(m);
        let a_star = (2.0 * kappa * kappa * e / PI).cbrt();
        let b_star = (2.0 * e / (PI * kappa)).cbrt();
        let delta_star = (2.0 * k / PI) * (PI / (2.0 * kappa * kappa * e)).cbrt();
        let sum_rho = curvature.sum_per_m();
        let stiffness =
            (2.0 / (delta_star * sum_rho)).powf(1.5) * 2.0 * sum_rho / (3.0 * compliance_per_pa);
        Self {
            curvature,
            kappa,
            elliptic_k: k,
            elliptic_e: e,
            a_star,
            b_star,
            delta_star,
            compliance_per_pa,
            stiffness_n_per_m1_5: stiffness,
        }
    }

    /// E' = 1/η, Pa.
    pub fn equivalent_modulus_pa(&self) -> f64 {
        1.0 / self.compliance_per_pa
    }

    /// (3 Q η / (2 Σρ))^{1/3}, m: the length scale of the contact at load Q.
    fn scale_m(&self, load_n: f64) -> f64 {
        (3.0 * load_n.max(0.0) * self.compliance_per_pa / (2.0 * self.curvature.sum_per_m())).cbrt()
    }

    /// Contact ellipse semi-axes (a, b) at load Q, m; a lies across the groove.
    pub fn semi_axes_m(&self, load_n: f64) -> (f64, f64) {
        let s = self.scale_m(load_n);
        (self.a_star * s, self.b_star * s)
    }

    /// Maximum Hertz pressure p₀ = 3Q/(2πab) at load Q, Pa.
    pub fn max_pressure_pa(&self, load_n: f64) -> f64 {
        let (a, b) = self.semi_axes_m(load_n);
        if a * b == 0.0 {
            return 0.0;
        }
        3.0 * load_n / (2.0 * PI * a * b)
    }

    /// The load at which the maximum pressure reaches `pressure_pa`, N (p₀ ∝ Q^{1/3}).
    pub fn load_at_max_pressure_n(&self, pressure_pa: f64) -> f64 {
        // p0 = 3Q / (2π a* b* s1² Q^{2/3}) with s1 = scale at Q = 1 N.
        let s1 = self.scale_m(1.0);
        let q_third = pressure_pa * 2.0 * PI * self.a_star * self.b_star * s1 * s1 / 3.0;
        q_third.powi(3)
    }

    /// Elastic deflection (approach of the two bodies) at load Q, m (Eq. 5).
    pub fn deflection_m(&self, load_n: f64) -> f64 {
        let s = self.scale_m(load_n);
        self.delta_star * s * s * self.curvature.sum_per_m() / 2.0
    }

    /// Elastic load at deflection δ, N: Q = K_p δ^{3/2} (zero for δ ≤ 0).
    pub fn load_n(&self, deflection_m: f64) -> f64 {
        let d = deflection_m.max(0.0);
        self.stiffness_n_per_m1_5 * d * d.sqrt()
    }
}

/// Stiffness of two contacts in series (inner and outer), N/m^{3/2}:
/// K = [(1/K_i)^{2/3} + (1/K_o)^{2/3}]^{−3/2}, since δ = δ_i + δ_o at a common load.
pub fn series_stiffness(k_inner: f64, k_outer: f64) -> f64 {
    ((1.0 / k_inner).powf(2.0 / 3.0) + (1.0 / k_outer).powf(2.0 / 3.0)).powf(-1.5)
}

/// Hamrock–Brewe closed-form approximations (κ̄, Ē, F̄) for α = R_y/R_x, used only as a
/// cross-check of the exact solution (Hamrock & Brewe 1983, J. Tribol. 105:171).
pub fn hamrock_brewe(alpha: f64) -> (f64, f64, f64) {
    (
        1.0339 * alpha.powf(0.6360),
        1.0003 + 0.5968 / alpha,
        1.5277 + 0.6023 * alpha.ln(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel_compliance() -> f64 {
        2.0 * (1.0 - 0.3 * 0.3) / 2.1e11
    }

    /// Published worked example (docs/model.md §3; Tiwari, NPTEL 112103024, module 3 lecture 1):
    /// D = 6 mm, r_i = r_o = 3.09 mm, d_i = 14 mm, d_o = 26 mm. The text reads F(ρ_i) = 0.96,
    /// δ*_i = 0.545 and δ*_o = 0.63 off Harris' charts. F(ρ) is printed to two decimals, so
    /// ±0.005; δ* is read off a chart to two or three figures, so ±1 % (0.0055, 0.0063).
    #[test]
    fn published_worked_example() {
        let inner = HertzContact::with_compliance(
            Curvature::ball_on_race(6e-3, 14e-3, 3.09e-3, Race::Inner),
            steel_compliance(),
        );
        let outer = HertzContact::with_compliance(
            Curvature::ball_on_race(6e-3, 26e-3, 3.09e-3, Race::Outer),
            steel_compliance(),
        );
        let f_i = inner.curvature.difference();
        assert!((f_i - 0.96).abs() < 0.005, "F(rho_i) = {f_i}");
        assert!(
            (inner.delta_star - 0.545).abs() < 0.01 * 0.545,
            "delta*_i = {}",
            inner.delta_star
        );
        assert!(
            (outer.delta_star - 0.63).abs() < 0.01 * 0.63,
            "delta*_o = {}",
            outer.delta_star
        );
    }

    /// A sphere on a flat: F(ρ) = 0, κ = 1, a* = b* = δ* = 1, and the stiffness is the classical
    /// Hertz (4/3) E' √R (Johnson, Contact Mechanics, Eq. 4.23). The formulas are exact, so the
    /// tolerance is rounding (1e-12 relative).
    #[test]
    fn sphere_on_flat_is_classical_hertz() {
        let d = 0.01;
        let c = Curvature {
            rho_i1_per_m: 2.0 / d,
            rho_i2_per_m: 2.0 / d,
            rho_ii1_per_m: 0.0,
            rho_ii2_per_m: 0.0,
        };
        let eta = steel_compliance();
        let h = HertzContact::with_compliance(c, eta);
        assert_eq!(h.kappa, 1.0);
        for v in [h.a_star, h.b_star, h.delta_star] {
            assert!((v - 1.0).abs() < 1e-12, "{v}");
        }
        let classical = 4.0 / 3.0 / eta * (d / 2.0_f64).sqrt();
        assert!((h.stiffness_n_per_m1_5 / classical - 1.0).abs() < 1e-12);
        // Classical contact radius a = (3QR/(4E'))^{1/3}.
        let (a, b) = h.semi_axes_m(10.0);
        let a_ref = (3.0 * 10.0 * (d / 2.0) * eta / 4.0).cbrt();
        assert!((a / a_ref - 1.0).abs() < 1e-12 && (b / a_ref - 1.0).abs() < 1e-12);
    }

    /// κ → 1 continuously as the two curvature differences vanish.
    #[test]
    fn ellipticity_tends_to_one() {
        let mut last = f64::INFINITY;
        for f in [0.5, 0.1, 0.01, 1e-4, 1e-8] {
            let k = solve_ellipticity(f);
            assert!(k < last && k >= 1.0);
            last = k;
        }
        assert!(last - 1.0 < 1e-3, "kappa(1e-8) = {last}");
    }

    /// The solved κ reproduces F(ρ) to 1e-12: the bisection converged.
    #[test]
    fn ellipticity_round_trip() {
        for f in [0.05, 0.4, 0.79, 0.96, 0.999] {
            let k = solve_ellipticity(f);
            assert!((curvature_difference_of_ellipticity(k) - f).abs() < 1e-12);
        }
    }

    /// Hamrock–Brewe's fits agree with the exact κ to within their published accuracy (a few
    /// per cent for 1 < α ≤ 10; docs/model.md §3), over ball-in-groove geometries.
    #[test]
    fn hamrock_brewe_cross_check() {
        for (dr, r, race) in [
            (21.735e-3, 2.48e-3, Race::Inner),
            (30.255e-3, 3.34e-3, Race::Outer),
            (14e-3, 3.09e-3, Race::Inner),
        ] {
            let c = Curvature::ball_on_race(4.26e-3, dr, r, race);
            let alpha = c.transverse_radius_m() / c.rolling_radius_m();
            let (kappa_hb, _, _) = hamrock_brewe(alpha);
            let h = HertzContact::with_compliance(c, steel_compliance());
            assert!(
                (h.kappa / kappa_hb - 1.0).abs() < 0.04,
                "alpha {alpha}: exact {} vs HB {kappa_hb}",
                h.kappa
            );
        }
    }

    /// Deflection and load are inverse; p₀ = 3Q/(2πab) inverts through load_at_max_pressure.
    #[test]
    fn load_deflection_pressure_consistency() {
        let c = Curvature::ball_on_race(4.26e-3, 21.735e-3, 2.48e-3, Race::Inner);
        let h = HertzContact::with_compliance(c, 3.0e-10);
        for q in [0.1, 1.0, 10.0, 100.0] {
            let d = h.deflection_m(q);
            assert!((h.load_n(d) / q - 1.0).abs() < 1e-12);
            let p = h.max_pressure_pa(q);
            assert!((h.load_at_max_pressure_n(p) / q - 1.0).abs() < 1e-10);
        }
    }

    /// Two identical contacts in series are 2^{−3/2} as stiff (each carries the load at half
    /// the deflection).
    #[test]
    fn series_of_equal_contacts() {
        assert!((series_stiffness(1e9, 1e9) / (1e9 * 2f64.powf(-1.5)) - 1.0).abs() < 1e-14);
    }
}
