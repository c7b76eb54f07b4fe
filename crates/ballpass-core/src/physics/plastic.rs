//! Elasto-plastic contact: critical interference, regimes, and the Jackson–Green and
//! Kogut–Etsion loading laws (the seed paper's Section 2; docs/model.md §4).
//!
//! **Critical interference** (Eq. 1–3, Jackson & Green 2005, J. Tribol. 127:343):
//! δ_c = (π C S_y / (2E'))² R, C = 1.295 exp(0.736 ν), with S_y and ν of the material that yields
//! first. For a sphere this is the interference at which the Hertz maximum pressure reaches C·S_y,
//! since p₀ = (2E'/π)√(δ/R).
//!
//! **Equivalent radius of an elliptical contact** (a modelling choice, stated here and in the
//! README): a ball in a groove is an elliptical contact, for which "R" is not defined. ballpass
//! keeps the criterion that defines δ_c — yield starts when the maximum Hertz pressure reaches
//! C·S_y — and applies it to the exact elliptical solution: P_c is the load at which
//! p₀ = 3P/(2πab) = C·S_y, δ_c the elliptical Hertz deflection at P_c. So P_c = K_p δ_c^{3/2}
//! holds exactly and every elasto-plastic law below coincides with the Harris contact in its
//! elastic range. The equivalent radius R_eq = δ_c / (π C S_y / (2E'))² is what Eq. 1 would need
//! to give the same δ_c; it is reported, not used.
//!
//! **Which body yields first** follows from the materials: the one with the lower critical
//! pressure C(ν)·S_y. When the race yields first (a hard ball in a softer race, e.g. steel in
//! POM), the contact is the *indentation* model; when the ball yields first, the *flattening*
//! model.

use serde::Serialize;

use super::hertz::HertzContact;
use crate::bearing::Material;

/// δ/δ_c up to which the contact is fully elastic (Kogut & Etsion 2002, as the seed states).
pub const ELASTIC_LIMIT: f64 = 1.0;
/// δ/δ_c up to which the plastic zone stays below the surface (seed: 1 < δ/δ_c ≤ 6).
pub const SUBSURFACE_PLASTIC_LIMIT: f64 = 6.0;
/// δ/δ_c above which the contact is fully plastic. The seed says 68; Kogut & Etsion's own fit
/// runs to 110 (DOI 10.1115/1.1490373). ballpass classifies with the seed's 68 and evaluates the
/// Kogut–Etsion *force law* over its published ranges (to 110).
pub const FULLY_PLASTIC_LIMIT: f64 = 68.0;
/// Jackson & Green treat δ/δ_c < 1.9 as elastic (their law is Hertz's below it).
pub const JACKSON_GREEN_ELASTIC_LIMIT: f64 = 1.9;

/// The contact regime by δ/δ_c (seed paper, Section 1, after Kogut & Etsion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    /// No load (δ ≤ 0).
    Unloaded,
    /// δ/δ_c ≤ 1: fully elastic, Hertzian.
    Elastic,
    /// 1 < δ/δ_c ≤ 6: a plastic zone below the surface, the contact area still elastic.
    SubsurfacePlastic,
    /// 6 < δ/δ_c ≤ 68: elastic-plastic contact area.
    ElasticPlastic,
    /// δ/δ_c > 68: fully plastic.
    FullyPlastic,
}

impl Regime {
    /// Classifies δ/δ_c.
    pub fn of_ratio(ratio: f64) -> Self {
        if !(ratio > 0.0) {
            Regime::Unloaded
        } else if ratio <= ELASTIC_LIMIT {
            Regime::Elastic
        } else if ratio <= SUBSURFACE_PLASTIC_LIMIT {
            Regime::SubsurfacePlastic
        } else if ratio <= FULLY_PLASTIC_LIMIT {
            Regime::ElasticPlastic
        } else {
            Regime::FullyPlastic
        }
    }

    /// Every regime, in order of increasing δ/δ_c.
    pub const ALL: [Regime; 5] = [
        Regime::Unloaded,
        Regime::Elastic,
        Regime::SubsurfacePlastic,
        Regime::ElasticPlastic,
        Regime::FullyPlastic,
    ];

    /// A short label for tables and legends.
    pub fn label(self) -> &'static str {
        match self {
            Regime::Unloaded => "unloaded",
            Regime::Elastic => "elastic (δ/δc ≤ 1)",
            Regime::SubsurfacePlastic => "subsurface plastic (1–6)",
            Regime::ElasticPlastic => "elastic-plastic (6–68)",
            Regime::FullyPlastic => "fully plastic (> 68)",
        }
    }
}

/// Which body of a ball–race contact yields first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum YieldingBody {
    /// The ball.
    Ball,
    /// The race.
    Race,
}

/// The elasto-plastic contact model that applies (Ghaednia et al. 2017, Appl. Mech. Rev. 69).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlasticModel {
    /// A harder sphere presses into a softer flat: deformation in the race.
    Indentation,
    /// A softer sphere against a harder flat: deformation in the ball.
    Flattening,
}

impl PlasticModel {
    /// Name as printed.
    pub fn as_str(self) -> &'static str {
        match self {
            PlasticModel::Indentation => "indentation",
            PlasticModel::Flattening => "flattening",
        }
    }
}

/// C = 1.295 exp(0.736 ν) (Eq. 3).
pub fn jackson_green_c(poisson_ratio: f64) -> f64 {
    1.295 * (0.736 * poisson_ratio).exp()
}

/// Kogut–Etsion's K = 0.454 + 0.41 ν (their critical interference uses K·H, H = 2.8 Y).
pub fn kogut_etsion_k(poisson_ratio: f64) -> f64 {
    0.454 + 0.41 * poisson_ratio
}

/// Kogut–Etsion's hardness H = 2.8 Y.
pub const KOGUT_ETSION_HARDNESS_FACTOR: f64 = 2.8;

/// The onset of yield in one ball–race contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YieldOnset {
    /// Which body yields first.
    pub yielding_body: YieldingBody,
    /// Its material's name.
    pub yielding_material: String,
    /// Indentation or flattening.
    pub model: PlasticModel,
    /// S_y of the yielding body, Pa.
    pub yield_strength_pa: f64,
    /// ν of the yielding body.
    pub poisson_ratio: f64,
    /// Jackson–Green's C (Eq. 3).
    pub c_factor: f64,
    /// The critical maximum pressure C·S_y, Pa.
    pub critical_pressure_pa: f64,
    /// P_c: the load at which the elliptical Hertz p₀ reaches C·S_y, N.
    pub critical_load_n: f64,
    /// δ_c: the Hertz deflection of this contact at P_c, m.
    pub critical_interference_m: f64,
    /// The sphere radius that Eq. 1 would need to give this δ_c, m (reported, not used).
    pub equivalent_radius_m: f64,
    /// E' = 1/Σ((1−ν²)/E), Pa.
    pub equivalent_modulus_pa: f64,
    /// e_y = S_y / E' (Jackson–Green's yield strain).
    pub yield_strain: f64,
    /// Kogut–Etsion's critical interference (p₀ = K·H criterion), m.
    pub kogut_etsion_critical_interference_m: f64,
    /// Kogut–Etsion's critical load, N.
    pub kogut_etsion_critical_load_n: f64,
}

impl YieldOnset {
    /// The yield onset of a contact between `ball` and `race` with Hertz solution `contact`.
    pub fn new(contact: &HertzContact, ball: &Material, race: &Material) -> Self {
        let crit =
            |m: &Material| jackson_green_c(m.props.poisson_ratio) * m.props.yield_strength_pa;
        let (body, m) = if crit(race) <= crit(ball) {
            (YieldingBody::Race, race)
        } else {
            (YieldingBody::Ball, ball)
        };
        let model = match body {
            YieldingBody::Race => PlasticModel::Indentation,
            YieldingBody::Ball => PlasticModel::Flattening,
        };
        let nu = m.props.poisson_ratio;
        let sy = m.props.yield_strength_pa;
        let c = jackson_green_c(nu);
        let p_crit = c * sy;
        let critical_load_n = contact.load_at_max_pressure_n(p_crit);
        let critical_interference_m = contact.deflection_m(critical_load_n);
        let e_prime = contact.equivalent_modulus_pa();
        let factor = std::f64::consts::PI * c * sy / (2.0 * e_prime);
        let ke_p = kogut_etsion_k(nu) * KOGUT_ETSION_HARDNESS_FACTOR * sy;
        let ke_load = contact.load_at_max_pressure_n(ke_p);
        Self {
            yielding_body: body,
            yielding_material: m.name.clone(),
            model,
            yield_strength_pa: sy,
            poisson_ratio: nu,
            c_factor: c,
            critical_pressure_pa: p_crit,
            critical_load_n,
            critical_interference_m,
            equivalent_radius_m: critical_interference_m / (factor * factor),
            equivalent_modulus_pa: e_prime,
            yield_strain: sy / e_prime,
            kogut_etsion_critical_interference_m: contact.deflection_m(ke_load),
            kogut_etsion_critical_load_n: ke_load,
        }
    }
}

/// Jackson–Green (2005) loading law, P/P_c as a function of δ* = δ/δ_c (docs/model.md §4):
/// δ* ≤ 1.9: δ*^{3/2};
/// δ* > 1.9: exp(−0.25 δ*^{5/12}) δ*^{3/2} + (4 H_G/(C S_y)) [1 − exp(−δ*^{5/9}/25)] δ*,
/// H_G/S_y = 2.84 {1 − exp[−0.82 (π C e_y/2 · √δ* · (δ*/1.9)^{B/2})^{−0.7}]}, B = 0.14 exp(23 e_y).
/// (The published fit jumps by about −0.7 % at δ* = 1.9; this is kept, as published.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JacksonGreen {
    /// C of the yielding material.
    pub c_factor: f64,
    /// e_y = S_y / E'.
    pub yield_strain: f64,
}

impl JacksonGreen {
    /// P/P_c at δ* = δ/δ_c.
    pub fn load_ratio(&self, delta_ratio: f64) -> f64 {
        let d = delta_ratio.max(0.0);
        if d <= JACKSON_GREEN_ELASTIC_LIMIT {
            return d * d.sqrt();
        }
        let c = self.c_factor;
        let ey = self.yield_strain;
        let b = 0.14 * (23.0 * ey).exp();
        let a_over_r = std::f64::consts::PI * c * ey / 2.0
            * d.sqrt()
            * (d / JACKSON_GREEN_ELASTIC_LIMIT).powf(b / 2.0);
        let hg_over_sy = 2.84 * (1.0 - (-0.82 * a_over_r.powf(-0.7)).exp());
        (-0.25 * d.powf(5.0 / 12.0)).exp() * d.powf(1.5)
            + 4.0 * hg_over_sy / c * (1.0 - (-d.powf(5.0 / 9.0) / 25.0).exp()) * d
    }
}

/// Kogut–Etsion (2002) loading law, P/P_c at δ* = δ/δ_c with their own normalisation (p₀ = K·H,
/// K = 0.454 + 0.41ν, H = 2.8 Y): δ*^{1.5} (≤ 1), 1.03 δ*^{1.425} (1–6), 1.40 δ*^{1.263} (6–110),
/// fully plastic P = 2πRδH, i.e. P/P_c = 3δ*/K (> 110).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KogutEtsion {
    /// K = 0.454 + 0.41 ν of the yielding material.
    pub k_factor: f64,
}

impl KogutEtsion {
    /// Upper end of Kogut–Etsion's elastic-plastic fit.
    pub const FIT_LIMIT: f64 = 110.0;

    /// P/P_c at δ* = δ/δ_c.
    pub fn load_ratio(&self, delta_ratio: f64) -> f64 {
        let d = delta_ratio.max(0.0);
        if d <= 1.0 {
            d * d.sqrt()
        } else if d <= 6.0 {
            1.03 * d.powf(1.425)
        } else if d <= Self::FIT_LIMIT {
            1.40 * d.powf(1.263)
        } else {
            3.0 * d / self.k_factor
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Below δ* = 1.9 the Jackson–Green law is Hertz's: P/P_c = δ*^{3/2} exactly.
    #[test]
    fn jackson_green_is_hertz_below_1_9() {
        let jg = JacksonGreen {
            c_factor: jackson_green_c(0.35),
            yield_strain: 70e6 / 3.37e9,
        };
        for d in [0.0, 0.1, 0.5, 1.0, 1.5, 1.89, 1.9] {
            assert_eq!(jg.load_ratio(d), d * d.sqrt());
        }
    }

    /// Values computed by hand from the published formula (Jackson & Green 2005, as written in
    /// docs/model.md §4), step by step in Python's `math` module, for steel-like ν = 0.3
    /// (C = 1.295 e^{0.2208} = 1.614961) and e_y = 0.01 (B = 0.14 e^{0.23} = 0.176204):
    ///
    /// | δ*  | a/R term  | H_G/S_y  | P/P_c      |
    /// |-----|-----------|----------|------------|
    /// | 2   | 0.0360379 | 2.839359 | 2.8289456  |
    /// | 10  | 0.0928592 | 2.802548 | 25.761147  |
    /// | 50  | 0.2392714 | 2.535067 | 191.74225  |
    /// | 100 | 0.3596890 | 2.309378 | 412.87559  |
    ///
    /// Both sides evaluate the same closed form in double precision, so the only difference is
    /// the eight printed digits of the table: 1e-6 relative.
    #[test]
    fn jackson_green_against_hand_values() {
        let jg = JacksonGreen {
            c_factor: jackson_green_c(0.3),
            yield_strain: 0.01,
        };
        for (d, want) in [
            (2.0, 2.828_945_6),
            (10.0, 25.761_147),
            (50.0, 191.742_25),
            (100.0, 412.875_59),
        ] {
            let got = jg.load_ratio(d);
            assert!(
                (got / want - 1.0).abs() < 1e-6,
                "delta* {d}: {got} vs {want}"
            );
        }
    }

    /// The published fit's jump at δ* = 1.9 (docs/model.md §4: about −0.7 %) for POM on steel
    /// (ν = 0.35, e_y = 70 MPa / 3.37 GPa = 0.0208): −0.733 % by the same hand calculation,
    /// checked to ±0.01 % (the e_y above is rounded to three figures).
    #[test]
    fn jackson_green_jump_at_1_9_is_as_published() {
        let jg = JacksonGreen {
            c_factor: jackson_green_c(0.35),
            yield_strain: 0.0208,
        };
        let below = jg.load_ratio(1.9);
        let above = jg.load_ratio(1.9 + 1e-12);
        let jump = above / below - 1.0;
        assert!((jump + 0.007_33).abs() < 1e-4, "jump {jump}");
    }

    /// Kogut–Etsion's pieces at their stated breakpoints.
    #[test]
    fn kogut_etsion_pieces() {
        let ke = KogutEtsion {
            k_factor: kogut_etsion_k(0.3),
        };
        assert_eq!(ke.load_ratio(1.0), 1.0);
        assert!((ke.load_ratio(4.0) - 1.03 * 4f64.powf(1.425)).abs() < 1e-12);
        assert!((ke.load_ratio(50.0) - 1.40 * 50f64.powf(1.263)).abs() < 1e-12);
        assert!((ke.load_ratio(200.0) - 600.0 / 0.577).abs() < 1e-9);
    }

    /// The regime boundaries are the seed's thresholds (1, 6, 68), inclusive at the top.
    #[test]
    fn regime_boundaries_match_the_paper() {
        assert_eq!(Regime::of_ratio(0.0), Regime::Unloaded);
        assert_eq!(Regime::of_ratio(-1.0), Regime::Unloaded);
        assert_eq!(Regime::of_ratio(1e-9), Regime::Elastic);
        assert_eq!(Regime::of_ratio(1.0), Regime::Elastic);
        assert_eq!(Regime::of_ratio(1.0 + 1e-12), Regime::SubsurfacePlastic);
        assert_eq!(Regime::of_ratio(6.0), Regime::SubsurfacePlastic);
        assert_eq!(Regime::of_ratio(6.0 + 1e-12), Regime::ElasticPlastic);
        assert_eq!(Regime::of_ratio(68.0), Regime::ElasticPlastic);
        assert_eq!(Regime::of_ratio(68.0 + 1e-12), Regime::FullyPlastic);
    }

    /// For a sphere the pressure criterion gives exactly Eq. 1: δ_c = (πCS_y/(2E'))² R.
    #[test]
    fn pressure_criterion_reduces_to_eq_1_for_a_sphere() {
        use crate::bearing::{Material, MaterialProps};
        use crate::physics::hertz::{Curvature, HertzContact};
        let mat = |e: f64, nu: f64, sy: f64| Material {
            name: "m".into(),
            props: MaterialProps {
                youngs_modulus_pa: e,
                poisson_ratio: nu,
                yield_strength_pa: sy,
                density_kg_m3: 1000.0,
            },
            description: String::new(),
            source: String::new(),
        };
        let ball = mat(2.1e11, 0.3, 2e9);
        let race = mat(3e9, 0.35, 70e6);
        let r = 2.13e-3;
        let c = Curvature {
            rho_i1_per_m: 1.0 / r,
            rho_i2_per_m: 1.0 / r,
            rho_ii1_per_m: 0.0,
            rho_ii2_per_m: 0.0,
        };
        let h = HertzContact::new(c, &ball, &race);
        let y = YieldOnset::new(&h, &ball, &race);
        assert_eq!(y.model, PlasticModel::Indentation);
        let e_prime = h.equivalent_modulus_pa();
        let eq1 = (std::f64::consts::PI * y.c_factor * 70e6 / (2.0 * e_prime)).powi(2) * r;
        assert!((y.critical_interference_m / eq1 - 1.0).abs() < 1e-9);
        assert!((y.equivalent_radius_m / r - 1.0).abs() < 1e-9);
        // Eq. of the critical load, P_c = (4/3)(R/E')²(CπS_y/2)³ (docs/model.md §4).
        let pc = 4.0 / 3.0
            * (r / e_prime).powi(2)
            * (y.c_factor * std::f64::consts::PI * 70e6 / 2.0).powi(3);
        assert!((y.critical_load_n / pc - 1.0).abs() < 1e-9);
        // A polymer ball on a steel race flattens.
        let y2 = YieldOnset::new(&h, &race, &ball);
        assert_eq!(y2.model, PlasticModel::Flattening);
    }
}
