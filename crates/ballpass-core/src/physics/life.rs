//! Load ratings, rating life and static safety of a ball bearing (docs/model.md §8).
//!
//! * The basic dynamic load rating C (ISO 281:2007 §6.1.1): C = b_m f_c (i cos α)^{0.7}
//!   Z^{2/3} D^{1.8} for D ≤ 25.4 mm, else 3.647 b_m f_c (i cos α)^{0.7} Z^{2/3} D^{1.4} (N, D in
//!   mm), with b_m = 1.3 for radial ball bearings (its Table 1) and f_c from its Table 2 (the
//!   column of single-row radial contact and angular contact groove ball bearings), linear
//!   between the tabulated values of D cos α / d_m.
//! * The basic static load rating C₀ (ISO 76:2006 §6.1.1): C₀ = f₀ i Z D² cos α, f₀ from its
//!   Table 1 for radial ball bearings. ISO 76 derives f₀ from a contact pressure of 4200 MPa at
//!   the most loaded ball (Q_max = 5 C₀ / (i Z cos α), conformities 0.52 and 0.53): the tests
//!   recompute f₀ from that definition with [`super::hertz`].
//! * The dynamic equivalent load P from the solved load distribution (Lundberg & Palmgren 1947;
//!   Harris & Kotzalas, 5th ed., vol. 2, ch. 8): each race's equivalent ball load,
//!   Q_e,i = (Σ Q_j³ / Z)^{1/3} for the inner race, which turns under the load, and
//!   Q_e,o = (Σ Q_j^{10/3} / Z)^{3/10} for the stationary outer race; each race's life
//!   L = (Q_c/Q_e)³ with the race capacities' ratio of Lundberg–Palmgren,
//!   Q_c ∝ (2f/(2f−1))^{0.41} (1 ∓ γ)^{1.39} / (1 ± γ)^{1/3}; the row's life
//!   (L_i^{−10/9} + L_o^{−10/9})^{−9/10} and the rows' likewise. P is the radial load whose
//!   reference distribution — the one ISO 281's rating assumes, Q_j = Q_max cos^{3/2} ψ_j over
//!   half the balls (zero clearance) — gives the same life. Under a pure radial load on a
//!   bearing without clearance P is that load exactly.
//! * L10 = (C/P)³ million revolutions (ISO 281 eq. 7), in hours at the shaft speed; the
//!   catalogue's P = X F_r + Y F_a (ISO 281 Table 3) beside it for comparison.
//! * The static safety factor s₀ = C₀ / P₀, P₀ = max(F_r, X₀ F_r + Y₀ F_a) (ISO 76 Table 4).
//!
//! ISO's ratings assume hardened bearing steel; for other materials they are the steel
//! bearing's, and the answer says so.

use std::f64::consts::TAU;

use serde::Serialize;

use super::PhysicsError;
use super::axial::{Mounting, StaticState};
use crate::bearing::{Arrangement, Assembly};

/// ISO 281:2007 Table 2, f_c of single-row radial contact and angular contact groove ball
/// bearings at D cos α / d_m = 0.01, 0.02, … 0.40.
const FC: [f64; 40] = [
    29.1, 35.8, 40.3, 43.8, 46.7, 49.1, 51.1, 52.8, 54.3, 55.5, 56.6, 57.5, 58.2, 58.8, 59.3, 59.6,
    59.8, 59.9, 60.0, 59.9, 59.8, 59.6, 59.3, 59.0, 58.6, 58.2, 57.7, 57.1, 56.6, 56.0, 55.3, 54.6,
    53.9, 53.2, 52.4, 51.7, 50.9, 50.0, 49.2, 48.4,
];

/// ISO 76:2006 Table 1, f₀ of radial ball bearings at D cos α / d_m = 0, 0.01, … 0.40.
const F0: [f64; 41] = [
    14.7, 14.9, 15.1, 15.3, 15.5, 15.7, 15.9, 16.1, 16.3, 16.5, 16.4, 16.1, 15.9, 15.6, 15.4, 15.2,
    14.9, 14.7, 14.4, 14.2, 14.0, 13.7, 13.5, 13.2, 13.0, 12.8, 12.5, 12.3, 12.1, 11.8, 11.6, 11.4,
    11.2, 10.9, 10.7, 10.5, 10.3, 10.0, 9.8, 9.6, 9.4,
];

/// b_m of radial ball bearings (ISO 281 Table 1).
pub const B_M: f64 = 1.3;

/// The contact pressure ISO 76 rates radial ball bearings' C₀ at, Pa.
pub const STATIC_RATING_PRESSURE_PA: f64 = 4.2e9;

/// Linear interpolation in a table of `xs0 + k·dx`; `None` outside.
fn interp(table: &[f64], x0: f64, dx: f64, x: f64) -> Option<f64> {
    let u = (x - x0) / dx;
    let last = (table.len() - 1) as f64;
    if !(-1e-9..=last + 1e-9).contains(&u) {
        return None;
    }
    let u = u.clamp(0.0, last);
    let i = (u.floor() as usize).min(table.len() - 2);
    let f = u - i as f64;
    Some(table[i] + f * (table[i + 1] - table[i]))
}

/// f_c of ISO 281 Table 2 at γ = D cos α / d_m (0.01 … 0.40).
pub fn fc(gamma: f64) -> Option<f64> {
    interp(&FC, 0.01, 0.01, gamma)
}

/// f₀ of ISO 76 Table 1 at γ = D cos α / d_m (0 … 0.40).
pub fn f0(gamma: f64) -> Option<f64> {
    interp(&F0, 0.0, 0.01, gamma)
}

/// The ratings of one bearing (`rows` = i, 1 or 2), N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ratings {
    /// γ = D cos α / d_m at the nominal angle.
    pub gamma: f64,
    /// f_c.
    pub fc: f64,
    /// f₀.
    pub f0: f64,
    /// C, N.
    pub dynamic_load_rating_n: f64,
    /// C₀, N.
    pub static_load_rating_n: f64,
}

/// ISO 281's C and ISO 76's C₀ for Z balls of diameter `ball_m` on pitch `pitch_m` at the
/// nominal contact angle `alpha_rad`, `rows` rows.
pub fn ratings(
    ball_count: usize,
    ball_m: f64,
    pitch_m: f64,
    alpha_rad: f64,
    rows: usize,
) -> Result<Ratings, PhysicsError> {
    let ca = alpha_rad.cos();
    let gamma = ball_m * ca / pitch_m;
    let (Some(fc), Some(f0)) = (fc(gamma), f0(gamma)) else {
        return Err(PhysicsError::Model(format!(
            "D cos α / d_m = {gamma:.4} is outside ISO 281's table (0.01 to 0.40): no load rating"
        )));
    };
    let d_mm = ball_m * 1e3;
    let z = ball_count as f64;
    let i = rows as f64;
    let c = if d_mm <= 25.4 {
        B_M * fc * (i * ca).powf(0.7) * z.powf(2.0 / 3.0) * d_mm.powf(1.8)
    } else {
        3.647 * B_M * fc * (i * ca).powf(0.7) * z.powf(2.0 / 3.0) * d_mm.powf(1.4)
    };
    let c0 = f0 * i * z * d_mm * d_mm * ca;
    Ok(Ratings {
        gamma,
        fc,
        f0,
        dynamic_load_rating_n: c,
        static_load_rating_n: c0,
    })
}

/// Lundberg–Palmgren's ratio of the inner to the outer race's basic capacity Q_c,i / Q_c,o for
/// conformities `f_i`, `f_o` at γ = D cos α / d_m (the common factors cancel).
pub fn race_capacity_ratio(f_i: f64, f_o: f64, gamma: f64) -> f64 {
    let conf = |f: f64| (2.0 * f / (2.0 * f - 1.0)).powf(0.41);
    let inner = conf(f_i) * (1.0 - gamma).powf(1.39) / (1.0 + gamma).cbrt();
    let outer = conf(f_o) * (1.0 + gamma).powf(1.39) / (1.0 - gamma).cbrt();
    inner / outer
}

/// The relative life (any common unit) of the rows whose balls carry `inner` loads at the inner
/// race and `outer` at the outer (equal without speed effects), with the inner race's capacity
/// `ratio` times the outer's (Lundberg–Palmgren, see the module's doc).
fn relative_life(inner: &[Vec<f64>], outer: &[Vec<f64>], ratio: f64) -> f64 {
    let e = 10.0 / 9.0;
    let mut sum = 0.0;
    for (q, p) in inner.iter().zip(outer) {
        let z = q.len() as f64;
        let qi = (q.iter().map(|v| v.powi(3)).sum::<f64>() / z).cbrt();
        let qo = (p.iter().map(|v| v.powf(10.0 / 3.0)).sum::<f64>() / z).powf(0.3);
        // L_i = (ratio / q_i)^3, L_o = (1 / q_o)^3 in units of the outer capacity.
        if qi > 0.0 {
            sum += (ratio / qi).powi(3).powf(-e);
        }
        if qo > 0.0 {
            sum += qo.powi(3).powf(e);
        }
    }
    if sum > 0.0 {
        sum.powf(-1.0 / e)
    } else {
        f64::INFINITY
    }
}

/// The dynamic equivalent load of the rows' solved ball loads at the inner (`rows`) and the
/// outer race (`outer`), N (see the module's doc): the radial load of ISO's reference
/// distribution with the same life.
pub fn equivalent_load_n(
    rows: &[Vec<f64>],
    outer: &[Vec<f64>],
    alpha_rad: f64,
    f_i: f64,
    f_o: f64,
    gamma: f64,
) -> f64 {
    let ratio = race_capacity_ratio(f_i, f_o, gamma);
    let life = relative_life(rows, outer, ratio);
    if !life.is_finite() {
        return 0.0;
    }
    // The reference: every row Q_j = cos^{3/2} ψ_j (Q_max = 1 N) for |ψ_j| < 90°.
    let z = rows.first().map_or(0, |r| r.len());
    let reference: Vec<f64> = (0..z)
        .map(|j| {
            let c = (TAU * j as f64 / z as f64).cos();
            if c > 0.0 { c.powf(1.5) } else { 0.0 }
        })
        .collect();
    let fr_ref = rows.len() as f64
        * alpha_rad.cos()
        * reference
            .iter()
            .enumerate()
            .map(|(j, q)| q * (TAU * j as f64 / z as f64).cos())
            .sum::<f64>();
    let ref_rows: Vec<Vec<f64>> = rows.iter().map(|_| reference.clone()).collect();
    let life_ref = relative_life(&ref_rows, &ref_rows, ratio);
    fr_ref * (life_ref / life).cbrt()
}

/// X, Y of the catalogue's P = X F_r + Y F_a (ISO 281 Table 3) and X₀, Y₀ of P₀ (ISO 76
/// Table 4) for a deep groove bearing (normal clearance) or a 40° angular-contact bearing,
/// single or paired back to back.
fn catalogue_factors(
    nominal_alpha_rad: f64,
    arrangement: Arrangement,
    fr: f64,
    fa: f64,
    f0: f64,
    c0: f64,
) -> (f64, f64, f64, f64) {
    // ISO 281 Table 3 gives pairs back to back and face to face the same factors.
    let paired = arrangement.is_pair();
    if nominal_alpha_rad == 0.0 {
        // Deep groove, normal clearance: e and Y at f₀ F_a / C₀ (ISO 281 Table 3).
        const R: [f64; 9] = [0.172, 0.345, 0.689, 1.03, 1.38, 2.07, 3.45, 5.17, 6.89];
        const E: [f64; 9] = [0.19, 0.22, 0.26, 0.28, 0.30, 0.34, 0.38, 0.42, 0.44];
        const Y: [f64; 9] = [2.30, 1.99, 1.71, 1.55, 1.45, 1.31, 1.15, 1.04, 1.00];
        let r = (f0 * fa / c0).clamp(R[0], R[8]);
        let k = R.iter().position(|&v| v >= r).unwrap_or(8).max(1);
        let t = (r - R[k - 1]) / (R[k] - R[k - 1]);
        let e = E[k - 1] + t * (E[k] - E[k - 1]);
        let y = Y[k - 1] + t * (Y[k] - Y[k - 1]);
        let (x, y) = if fr > 0.0 && fa / fr > e {
            (0.56, y)
        } else if fr > 0.0 {
            (1.0, 0.0)
        } else {
            (0.56, y)
        };
        (x, y, 0.6, 0.5)
    } else {
        // 40° angular contact (e = 1.14).
        let over = fr <= 0.0 || fa / fr > 1.14;
        match (paired, over) {
            (false, false) => (1.0, 0.0, 0.5, 0.26),
            (false, true) => (0.35, 0.57, 0.5, 0.26),
            (true, false) => (1.0, 0.55, 1.0, 0.52),
            (true, true) => (0.57, 0.93, 1.0, 0.52),
        }
    }
}

/// What `ballpass life` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Life {
    /// The ratings of the bearing as mounted (a pair rated as one bearing of two rows).
    pub ratings: Ratings,
    /// C, N.
    pub dynamic_load_rating_n: f64,
    /// C₀, N.
    pub static_load_rating_n: f64,
    /// The radial load F_r on the bearing, N.
    pub radial_load_n: f64,
    /// The axial load F_a on the bearing, N (the external one; a preload is internal).
    pub axial_load_n: f64,
    /// P from the solved load distribution, N.
    pub equivalent_load_n: f64,
    /// The catalogue's P = X F_r + Y F_a, N.
    pub catalogue_equivalent_load_n: f64,
    /// L10 = (C/P)³, millions of revolutions.
    pub l10_million_rev: f64,
    /// L10 in hours at the shaft speed.
    pub l10_hours: f64,
    /// L10 from the catalogue's P, millions of revolutions.
    pub catalogue_l10_million_rev: f64,
    /// P₀ = max(F_r, X₀ F_r + Y₀ F_a), N.
    pub static_equivalent_load_n: f64,
    /// s₀ = C₀ / P₀.
    pub s0: f64,
    /// The largest Hertz pressure of the solved distribution, Pa.
    pub max_contact_pressure_pa: f64,
    /// The shaft speed the hours are at, rpm.
    pub shaft_speed_rpm: f64,
    /// The loaded balls' mean contact angle, rad.
    pub operating_contact_angle_rad: f64,
    /// Caveats (materials other than bearing steel).
    pub notes: Vec<String>,
}

/// The life of an assembly's bearing at `shaft_speed_rpm` under its static load.
pub fn life(
    s: &Assembly,
    mounting: &Mounting,
    st: &StaticState,
    shaft_speed_rpm: f64,
) -> Result<Life, PhysicsError> {
    let race = &mounting.race;
    let rows = mounting.rows.len();
    let alpha = race.nominal_contact_angle_rad;
    let ratings = ratings(
        race.ball_count,
        race.ball_diameter_m,
        race.pitch_diameter_m,
        alpha,
        rows,
    )?;
    let c = ratings.dynamic_load_rating_n;
    let c0 = ratings.static_load_rating_n;
    let loads: Vec<Vec<f64>> = st
        .rows
        .iter()
        .map(|r| r.iter().map(|b| b.load_n).collect())
        .collect();
    let gamma =
        race.ball_diameter_m * st.operating_contact_angle_rad().cos() / race.pitch_diameter_m;
    let outer_loads: Vec<Vec<f64>> = st
        .rows
        .iter()
        .map(|r| r.iter().map(|b| b.outer_load_n).collect())
        .collect();
    let p = equivalent_load_n(
        &loads,
        &outer_loads,
        alpha,
        race.inner_conformity,
        race.outer_conformity,
        gamma,
    );
    let fr = s.shaft.force_x_n().hypot(s.shaft.load_y_n);
    let fa = s.shaft.load_z_n.abs();
    let (x, y, x0, y0) = catalogue_factors(alpha, s.geometry.arrangement, fr, fa, ratings.f0, c0);
    let p_cat = x * fr + y * fa;
    let p0 = fr.max(x0 * fr + y0 * fa);
    let l10 = |p: f64| {
        if p > 0.0 {
            (c / p).powi(3)
        } else {
            f64::INFINITY
        }
    };
    let l10_mrev = l10(p);
    let hours = if shaft_speed_rpm > 0.0 {
        l10_mrev * 1e6 / (60.0 * shaft_speed_rpm)
    } else {
        f64::INFINITY
    };
    let mut notes = Vec::new();
    let m = &s.materials;
    for (what, mat) in [
        ("inner race", &m.inner_race),
        ("outer race", &m.outer_race),
        ("balls", &m.ball),
    ] {
        if !mat.name.to_ascii_uppercase().contains("52100") {
            notes.push(format!(
                "the {what} are {}: ISO 281 and ISO 76 rate hardened bearing steel, so C, C₀, L10 \
                 and s₀ are those of the same bearing in steel",
                mat.name
            ));
        }
    }
    if rows == 2 {
        notes.push(format!(
            "a pair rated as one bearing of two rows (i = 2); the preload of {:.0} N is inside \
             the pair, in P but not in F_a",
            mounting.preload_n
        ));
    }
    Ok(Life {
        ratings,
        dynamic_load_rating_n: c,
        static_load_rating_n: c0,
        radial_load_n: fr,
        axial_load_n: fa,
        equivalent_load_n: p,
        catalogue_equivalent_load_n: p_cat,
        l10_million_rev: l10_mrev,
        l10_hours: hours,
        catalogue_l10_million_rev: l10(p_cat),
        static_equivalent_load_n: p0,
        s0: if p0 > 0.0 { c0 / p0 } else { f64::INFINITY },
        max_contact_pressure_pa: st
            .rows
            .iter()
            .flatten()
            .map(|b| {
                race.inner
                    .max_pressure_pa(b.load_n)
                    .max(race.outer.max_pressure_pa(b.outer_load_n))
            })
            .fold(0.0, f64::max),
        shaft_speed_rpm,
        operating_contact_angle_rad: st.operating_contact_angle_rad(),
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::MaterialProps;
    use crate::physics::axial::static_state;
    use crate::physics::hertz::{Curvature, HertzContact, Race};
    use crate::scenario::Scenario;

    fn assembly(preset: &str, sets: &[&str]) -> Assembly {
        let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_preset(preset, &o).expect("preset").assembly
    }

    /// C of the CWRU drive-end 6205 (Z = 9, D = 7.94 mm, d_m = 39.04 mm, α = 0) by hand:
    /// γ = 0.20338, f_c between 59.9 (0.20) and 59.8 (0.21), C = 1.3 f_c Z^{2/3} D^{1.8}.
    /// The same formula: 1e-12. C₀ = f₀ Z D² with f₀ between 14.0 and 13.7.
    #[test]
    fn ratings_by_hand() {
        let r = ratings(9, 0.00794, 0.0390398, 0.0, 1).expect("ratings");
        let gamma = 7.94 / 39.0398;
        let fc = 59.9 + (gamma - 0.20) / 0.01 * (59.8 - 59.9);
        let c = 1.3 * fc * 9f64.powf(2.0 / 3.0) * 7.94f64.powf(1.8);
        assert!((r.dynamic_load_rating_n - c).abs() < 1e-9 * c);
        let f0 = 14.0 + (gamma - 0.20) / 0.01 * (13.7 - 14.0);
        let c0 = f0 * 9.0 * 7.94 * 7.94;
        assert!((r.static_load_rating_n - c0).abs() < 1e-9 * c0);
        // About 14.0 kN and 7.9 kN.
        assert!((r.dynamic_load_rating_n - 14_000.0).abs() < 150.0);
        // A 40° bearing of 13 balls as two rows: (i cos α)^{0.7} and i cos α.
        let one = ratings(13, 0.0079375, 0.0385, 40f64.to_radians(), 1).expect("one");
        let two = ratings(13, 0.0079375, 0.0385, 40f64.to_radians(), 2).expect("two");
        assert!(
            (two.dynamic_load_rating_n / one.dynamic_load_rating_n - 2f64.powf(0.7)).abs() < 1e-12
        );
        assert!((two.static_load_rating_n / one.static_load_rating_n - 2.0).abs() < 1e-12);
        assert!(
            ratings(9, 0.02, 0.039, 0.0, 1).is_err(),
            "γ beyond the table"
        );
    }

    /// ISO 76's f₀ from its definition: the load at which the more loaded contact's pressure
    /// reaches 4200 MPa with conformities 0.52 and 0.53 in steel (E = 207 GPa, ν = 0.3),
    /// Q_max = 5 C₀/Z, so f₀ = Q(4200 MPa) / (5 D²), at every γ of the table. The table is
    /// rounded to 0.1, so half a step plus 0.01 (measured: within 0.05 everywhere).
    #[test]
    fn static_rating_factor_from_its_definition() {
        let steel = crate::bearing::Material {
            name: "steel".into(),
            props: MaterialProps {
                youngs_modulus_pa: 207e9,
                poisson_ratio: 0.3,
                yield_strength_pa: 1.5e9,
                density_kg_m3: 7800.0,
            },
            description: String::new(),
            source: String::new(),
        };
        let d = 1e-3;
        for k in 0..=40 {
            let gamma = (k as f64 * 0.01).max(1e-6);
            let dm = d / gamma;
            let inner = HertzContact::new(
                Curvature::ball_on_race(d, dm - d, 0.52 * d, Race::Inner),
                &steel,
                &steel,
            );
            let outer = HertzContact::new(
                Curvature::ball_on_race(d, dm + d, 0.53 * d, Race::Outer),
                &steel,
                &steel,
            );
            let q = inner
                .load_at_max_pressure_n(STATIC_RATING_PRESSURE_PA)
                .min(outer.load_at_max_pressure_n(STATIC_RATING_PRESSURE_PA));
            let f0_def = q / 5.0; // D = 1 mm
            let f0_tab = f0(k as f64 * 0.01).expect("table");
            assert!(
                (f0_def - f0_tab).abs() < 0.06,
                "γ {gamma}: {f0_def:.3} vs the table's {f0_tab}"
            );
        }
    }

    /// Under a pure radial load on a bearing without clearance the solved distribution is the
    /// reference one, so P = F_r (1e-6: the solver's tolerance) and L10 = (C/F_r)³ by hand.
    #[test]
    fn pure_radial_life_by_hand() {
        let s = assembly(
            "6205-2rs-steel",
            &["shaft.load_x_n=2000", "shaft.gravity_m_s2=0"],
        );
        let (m, st) = static_state(&s).expect("state");
        let l = life(&s, &m, &st, 1800.0).expect("life");
        assert!(
            (l.equivalent_load_n / 2000.0 - 1.0).abs() < 1e-6,
            "{}",
            l.equivalent_load_n
        );
        assert!((l.catalogue_equivalent_load_n - 2000.0).abs() < 1e-9);
        let by_hand = (l.dynamic_load_rating_n / 2000.0).powi(3);
        assert!((l.l10_million_rev / by_hand - 1.0).abs() < 3e-6);
        assert!(
            (l.l10_hours - l.l10_million_rev * 1e6 / (60.0 * 1800.0)).abs() < 1e-6 * l.l10_hours
        );
        assert!((l.s0 - l.static_load_rating_n / 2000.0).abs() < 1e-9);
        // Clearance narrows the load zone: the same load wears the bearing faster.
        let s = assembly(
            "6205-2rs-steel",
            &[
                "shaft.load_x_n=2000",
                "shaft.gravity_m_s2=0",
                "geometry.radial_clearance_m=15e-6",
            ],
        );
        let (m, st) = static_state(&s).expect("state");
        let lc = life(&s, &m, &st, 1800.0).expect("life");
        assert!(lc.equivalent_load_n > 1.05 * 2000.0);
        // A polymer bearing is rated as steel, and says so.
        let s = assembly("6203-polymer-hybrid", &[]);
        let (m, st) = static_state(&s).expect("state");
        let lp = life(&s, &m, &st, 3000.0).expect("life");
        assert!(lp.notes.iter().any(|n| n.contains("steel")));
    }

    /// The preload is in P (it loads every ball) and so shortens the life of a lightly loaded
    /// pair.
    #[test]
    fn preload_shortens_life() {
        let l = |p: &str| {
            let set = format!("shaft.preload_n={p}");
            let s = assembly("7205-b-pair", &[&set, "shaft.load_x_n=1000"]);
            let (m, st) = static_state(&s).expect("state");
            life(&s, &m, &st, 3000.0).expect("life")
        };
        let lo = l("100");
        let hi = l("2000");
        assert!(hi.equivalent_load_n > lo.equivalent_load_n);
        assert!(hi.l10_million_rev < lo.l10_million_rev);
    }
}
