//! Static equilibrium and linearised natural frequencies.
//!
//! The equilibrium solves Σ Q_j n_j + k_s r = (M g + P_x, P_y) by Newton's method on the
//! contact forces and the support spring (defects ignored: nominal geometry), at a fixed cage
//! angle. The 2×2 tangent stiffness there, K_t = Σ Q'(δ_j) n_j n_jᵀ + k_s I, gives the undamped
//! natural frequencies f = √(λ(K_t)/M)/2π (nalgebra's symmetric eigen-solver) and the modes'
//! principal directions (its eigenvectors). Where the static load is along x (gravity, P_x) the
//! principal directions are x and y and the modes are labelled so; otherwise they are labelled
//! by the load: "along" the load (the mode closer to its direction) and "across" it. The fields
//! `natural_frequencies_hz.x/.y` are the modes whose eigenvectors lean towards x and y. Because
//! the balls move, K_t varies with the cage angle; the frequencies are given with a ball at the
//! bottom (cage angle 0, the position of the seed's figures) and as their range over one
//! ball-pass period.

use nalgebra::{Matrix2, SymmetricEigen, Vector2};
use serde::Serialize;

use super::PhysicsError;
use super::model::{BallContact, BearingModel};

/// A pair of values along x and y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize, Default)]
pub struct Xy {
    /// Along x (down, gravity).
    pub x: f64,
    /// Along y.
    pub y: f64,
}

/// One linearised mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Mode {
    /// Undamped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Principal direction (the eigenvector's angle from +x towards +y), rad, in (−π/2, π/2].
    pub direction_rad: f64,
    /// Damping ratio ζ = (c + c_s) / (2 √(k M)).
    pub damping_ratio: f64,
}

/// Tolerance on "the load is along x": 0.5°. A load within it keeps the x/y labels.
pub const ALONG_X_TOLERANCE_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Equilibrium and linearised dynamics at one cage angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalPoint {
    /// Cage angle, rad (0: ball 0 at the bottom).
    pub cage_angle_rad: f64,
    /// Static displacement of the shaft centre, m.
    pub static_deflection_m: Xy,
    /// Undamped natural frequencies, Hz.
    pub natural_frequencies_hz: Xy,
    /// Tangent stiffness matrix [[k_xx, k_xy], [k_yx, k_yy]], N/m.
    pub stiffness_n_per_m: [[f64; 2]; 2],
    /// Damping ratios ζ = c / (2 √(k M)) of the two modes.
    pub damping_ratio: Xy,
    /// The most loaded ball.
    pub most_loaded_ball: Option<BallContact>,
    /// Newton iterations used.
    pub iterations: usize,
    /// The two modes, lower frequency first.
    pub modes: [Mode; 2],
    /// Direction of the static load (M g + P_x, P_y) from +x, rad; None without one.
    pub load_direction_rad: Option<f64>,
}

impl ModalPoint {
    /// The modes' labels: "x"/"y" where the static load is along x (or absent), else "along
    /// the load"/"across the load". In the order of [`ModalPoint::modes`].
    pub fn mode_labels(&self) -> [&'static str; 2] {
        let [a, b] = self.modes;
        match self.load_direction_rad {
            Some(l) if l.sin().abs() > ALONG_X_TOLERANCE_RAD.sin() => {
                // The mode whose direction is closer to the load's (directions are lines).
                let off = |d: f64| (d - l).sin().abs();
                if off(a.direction_rad) <= off(b.direction_rad) {
                    ["along the load", "across the load"]
                } else {
                    ["across the load", "along the load"]
                }
            }
            _ => {
                if a.direction_rad.cos().abs() >= b.direction_rad.cos().abs() {
                    ["x", "y"]
                } else {
                    ["y", "x"]
                }
            }
        }
    }
}

/// The largest radial ball deflection at displacement (x, y) and cage angle `cage_rad`, m
/// (negative when no ball touches).
pub fn max_ball_deflection_m(model: &BearingModel, x_m: f64, y_m: f64, cage_rad: f64) -> f64 {
    max_ball_deflection_with(model, x_m, y_m, cage_rad, &[])
}

/// As [`max_ball_deflection_m`] with extra clearance `beta_m[j]` on ball j.
fn max_ball_deflection_with(
    model: &BearingModel,
    x_m: f64,
    y_m: f64,
    cage_rad: f64,
    beta_m: &[f64],
) -> f64 {
    let (s, c) = cage_rad.sin_cos();
    (0..model.ball_count)
        .map(|j| {
            let cj = c * model.ball_cos[j] - s * model.ball_sin[j];
            let sj = s * model.ball_cos[j] + c * model.ball_sin[j];
            x_m * cj + y_m * sj - model.clearance_m - beta_m.get(j).copied().unwrap_or(0.0)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Static equilibrium (x, y), m, at cage angle `cage_rad`, and the iterations taken.
///
/// The equilibrium is the minimum of the potential V(r) = Σ U(δ_j(r)) + ½ k_s |r|² − F·r, a
/// convex function (each contact's energy U is convex in δ_j, which is affine in r), whose
/// gradient is the residual F_restoring(r) − F and whose Hessian is the tangent stiffness K_t.
/// So: Newton directions d = −(K_t + λI)⁻¹ g (λ = 1e-9 tr K_t keeps d defined where one ball
/// carries the load and K_t is singular; d then points across that ball, where the next ball
/// engages), each followed by an exact line search — V is convex along d, so its slope g·d
/// rises monotonically and its zero is bisected. Globally convergent, and quadratic near the
/// solution. The first direction is the load's own. A load no displacement within a hundred
/// times the clearance plus the deflection limit balances is an overload.
pub fn static_equilibrium(
    model: &BearingModel,
    cage_rad: f64,
) -> Result<([f64; 2], usize), PhysicsError> {
    static_equilibrium_with(model, cage_rad, &[], None)
}

/// As [`static_equilibrium`] with extra clearance `beta_m[j]` on ball j (balls in defects),
/// starting from `start` (a nearby equilibrium) when given.
pub fn static_equilibrium_with(
    model: &BearingModel,
    cage_rad: f64,
    beta_m: &[f64],
    start: Option<[f64; 2]>,
) -> Result<([f64; 2], usize), PhysicsError> {
    super::counters::EQUILIBRIA.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let target = Vector2::new(model.force_x_n, model.force_y_n);
    let f_norm = target.norm();
    if f_norm == 0.0 {
        return Ok(([0.0, 0.0], 0));
    }
    if !f_norm.is_finite() {
        return Err(PhysicsError::NoEquilibrium(format!(
            "the static load is not finite ({:e} N, {:e} N)",
            target.x, target.y
        )));
    }
    let residual = |p: &Vector2<f64>| {
        let (f, _) = model.restoring_force_and_stiffness_with(p.x, p.y, cage_rad, beta_m);
        Vector2::new(f[0], f[1]) - target
    };
    let overload = |p: &Vector2<f64>| PhysicsError::Overload {
        force_x_n: model.force_x_n,
        force_y_n: model.force_y_n,
        displacement_m: p.norm(),
        max_deflection_m: model.max_deflection_m,
        max_load_n: f_norm
            * (model.max_deflection_m
                / max_ball_deflection_with(model, p.x, p.y, cage_rad, beta_m).max(1e-300))
            .powf(1.5),
    };
    // A line search that must go further than this finds no balance: an overload (the load
    // outgrows what the contacts carry; the elasto-plastic tables end at 1.25 times the limit,
    // beyond which their load stays constant). The overload check proper is on the solution's
    // ball deflections ([`analyse_at`]): along the load's direction one ball may carry more than
    // it does in the equilibrium, where its neighbours share the load.
    let scale = model.clearance_m + model.max_deflection_m.max(1e-12);
    let too_far = |p: &Vector2<f64>| p.norm() > 100.0 * scale;
    let newton = |p: &Vector2<f64>, g: &Vector2<f64>| -> Vector2<f64> {
        let (_, kt) = model.restoring_force_and_stiffness_with(p.x, p.y, cage_rad, beta_m);
        let trace = kt[0][0] + kt[1][1];
        let lambda = (1e-9 * trace).max(f64::MIN_POSITIVE);
        let j = Matrix2::new(kt[0][0] + lambda, kt[0][1], kt[1][0], kt[1][1] + lambda);
        match j.try_inverse() {
            Some(inv) if trace > 0.0 => -(inv * g),
            // No ball in contact: follow the unbalanced force.
            _ => -g / g.norm() * scale,
        }
    };
    let (mut p, mut g, mut d) = match start {
        Some([x, y]) if x.is_finite() && y.is_finite() => {
            let p = Vector2::new(x, y);
            let g = residual(&p);
            if g.norm() <= 1e-11 * f_norm {
                return Ok(([x, y], 0));
            }
            let d = newton(&p, &g);
            (p, g, d)
        }
        _ => (Vector2::zeros(), -target, target / f_norm * scale),
    };
    for it in 0..100 {
        // Near the solution the full Newton step is taken when it halves the residual.
        if it > 0 || start.is_some() {
            let full = p + d;
            let gf = residual(&full);
            if gf.norm() <= 0.5 * g.norm() {
                p = full;
                g = gf;
                if g.norm() <= 1e-11 * f_norm {
                    return Ok(([p.x, p.y], it));
                }
                d = newton(&p, &g);
                if !(d.norm() > 0.0 && d.norm().is_finite()) {
                    break;
                }
                continue;
            }
        }
        // Exact line search along d: the slope φ'(t) = g(p + t d)·d rises from φ'(0) < 0.
        let slope = |t: f64| residual(&(p + d * t)).dot(&d);
        let mut hi = 1.0;
        let mut lo = 0.0;
        while slope(hi) < 0.0 {
            lo = hi;
            hi *= 2.0;
            if too_far(&(p + d * hi)) || hi > 1e12 {
                return Err(overload(&(p + d * hi)));
            }
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if slope(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-14 * hi {
                break;
            }
        }
        p += d * (0.5 * (lo + hi));
        g = residual(&p);
        if g.norm() <= 1e-11 * f_norm {
            return Ok(([p.x, p.y], it));
        }
        d = newton(&p, &g);
        if !(d.norm() > 0.0 && d.norm().is_finite()) {
            break;
        }
    }
    if g.norm() <= 1e-8 * f_norm {
        return Ok(([p.x, p.y], 100));
    }
    Err(PhysicsError::NoEquilibrium(format!(
        "the static equilibrium was not found at cage angle {:.3} rad (residual {:.3e} N of \
         {:.3e} N)",
        cage_rad,
        g.norm(),
        f_norm
    )))
}

/// The largest ball deflection of the static equilibrium at `cage_rad` with extra clearance
/// `beta_m` on the balls in defects, m.
pub fn loaded_deflection_with(
    model: &BearingModel,
    cage_rad: f64,
    beta_m: &[f64],
) -> Result<f64, PhysicsError> {
    let ([x, y], _) = static_equilibrium_with(model, cage_rad, beta_m, None)?;
    Ok(max_ball_deflection_with(model, x, y, cage_rad, beta_m))
}

/// Equilibrium, stiffness and natural frequencies at cage angle `cage_rad`.
pub fn analyse_at(model: &BearingModel, cage_rad: f64) -> Result<ModalPoint, PhysicsError> {
    analyse_from(model, cage_rad, None)
}

/// As [`analyse_at`], the equilibrium started from `start` (a nearby one) when given.
pub fn analyse_from(
    model: &BearingModel,
    cage_rad: f64,
    start: Option<[f64; 2]>,
) -> Result<ModalPoint, PhysicsError> {
    let ([x, y], iterations) = static_equilibrium_with(model, cage_rad, &[], start)?;
    let delta_max = max_ball_deflection_m(model, x, y, cage_rad);
    if delta_max > model.max_deflection_m {
        let r = (x * x + y * y).sqrt();
        // Hertz scaling: F ∝ δ^{3/2}.
        let f = model.force_x_n.hypot(model.force_y_n);
        let f_max = f * (model.max_deflection_m / delta_max).powf(1.5);
        return Err(PhysicsError::Overload {
            force_x_n: model.force_x_n,
            force_y_n: model.force_y_n,
            displacement_m: r,
            max_deflection_m: model.max_deflection_m,
            max_load_n: f_max,
        });
    }
    let (_, kt) = model.restoring_force_and_stiffness(x, y, cage_rad);
    let k = Matrix2::new(kt[0][0], kt[0][1], kt[1][0], kt[1][1]);
    let eig = SymmetricEigen::new(k);
    let (mut fx, mut fy) = (0.0, 0.0);
    let (mut kx, mut ky) = (0.0, 0.0);
    let mut modes = [Mode::default(); 2];
    let v0 = eig.eigenvectors.column(0);
    let (ix, iy) = if v0[0].abs() >= v0[1].abs() {
        (0, 1)
    } else {
        (1, 0)
    };
    let to_hz = |lam: f64| (lam.max(0.0) / model.mass_kg).sqrt() / std::f64::consts::TAU;
    if eig.eigenvalues.len() == 2 {
        kx = eig.eigenvalues[ix];
        ky = eig.eigenvalues[iy];
        fx = to_hz(kx);
        fy = to_hz(ky);
    }
    let zeta = |k: f64| {
        if k > 0.0 {
            model.total_damping_n_s_per_m / (2.0 * (k * model.mass_kg).sqrt())
        } else {
            0.0
        }
    };
    if eig.eigenvalues.len() == 2 {
        let lo = usize::from(eig.eigenvalues[1] < eig.eigenvalues[0]);
        for (slot, i) in [lo, 1 - lo].into_iter().enumerate() {
            let v = eig.eigenvectors.column(i);
            // A direction, not an arrow: fold into (−π/2, π/2]; within 1e-9 rad of −π/2 counts
            // as +π/2, so that rounding in k_xy does not flip a vertical mode's sign.
            let mut a = v[1].atan2(v[0]);
            if a > std::f64::consts::FRAC_PI_2 {
                a -= std::f64::consts::PI;
            }
            if a <= -std::f64::consts::FRAC_PI_2 + 1e-9 {
                a += std::f64::consts::PI;
            }
            modes[slot] = Mode {
                frequency_hz: to_hz(eig.eigenvalues[i]),
                direction_rad: a,
                damping_ratio: zeta(eig.eigenvalues[i]),
            };
        }
    }
    let load = model.force_x_n.hypot(model.force_y_n);
    let load_direction_rad = (load > 0.0).then(|| model.force_y_n.atan2(model.force_x_n));
    // Most loaded ball at the equilibrium.
    let (s, c) = cage_rad.sin_cos();
    let mut most: Option<BallContact> = None;
    for j in 0..model.ball_count {
        let cj = c * model.ball_cos[j] - s * model.ball_sin[j];
        let sj = s * model.ball_cos[j] + c * model.ball_sin[j];
        let d = x * cj + y * sj - model.clearance_m;
        let b = model.ball_contact(sj.atan2(cj), d, 0.0);
        if most.is_none_or(|m| b.load_n > m.load_n) {
            most = Some(b);
        }
    }
    Ok(ModalPoint {
        cage_angle_rad: cage_rad,
        static_deflection_m: Xy { x, y },
        natural_frequencies_hz: Xy { x: fx, y: fy },
        stiffness_n_per_m: kt,
        damping_ratio: Xy {
            x: zeta(kx),
            y: zeta(ky),
        },
        most_loaded_ball: most,
        iterations,
        modes,
        load_direction_rad,
    })
}

/// The natural frequencies' ranges over one ball-pass period (cage angle 0 to 2π/Z), sampled at
/// `samples` cage angles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallPassRange {
    /// Lowest of the modes leaning towards x and towards y, Hz.
    pub lo: Xy,
    /// Highest, Hz.
    pub hi: Xy,
    /// (lowest, highest) of the lower and of the higher mode, Hz (the ranges by frequency order,
    /// which name the modes where the load is not along an axis).
    pub modes_hz: [(f64, f64); 2],
}

impl BallPassRange {
    /// The range of no point: every low end +∞, every high end −∞.
    pub const EMPTY: BallPassRange = BallPassRange {
        lo: Xy {
            x: f64::INFINITY,
            y: f64::INFINITY,
        },
        hi: Xy {
            x: f64::NEG_INFINITY,
            y: f64::NEG_INFINITY,
        },
        modes_hz: [(f64::INFINITY, f64::NEG_INFINITY); 2],
    };

    /// Widens the ranges to include `p`'s natural frequencies.
    pub fn include(&mut self, p: &ModalPoint) {
        let f = p.natural_frequencies_hz;
        self.lo.x = self.lo.x.min(f.x);
        self.lo.y = self.lo.y.min(f.y);
        self.hi.x = self.hi.x.max(f.x);
        self.hi.y = self.hi.y.max(f.y);
        for (k, m) in p.modes.iter().enumerate() {
            self.modes_hz[k].0 = self.modes_hz[k].0.min(m.frequency_hz);
            self.modes_hz[k].1 = self.modes_hz[k].1.max(m.frequency_hz);
        }
    }
}

/// Cage positions of [`scan_ball_pass`]: relative to the load, half a ball-pass period (the
/// other half mirrors it) in this many intervals (13 positions; the 24 of a full period).
pub const SCAN_INTERVALS: usize = 12;

/// The static equilibrium and linearised modes at [`SCAN_INTERVALS`] + 1 positions of the balls
/// relative to the static load, from a ball right under it to the load midway between two
/// balls (by symmetry the other half of a ball-pass period mirrors these), each started from
/// its neighbour's solution: the natural frequencies' range over a ball pass, and an
/// [`PhysicsError::Overload`] wherever the balls are. `at_zero` is the analysis at cage angle 0
/// (its solution starts the scan).
pub fn scan_ball_pass(
    model: &BearingModel,
    at_zero: &ModalPoint,
) -> Result<BallPassRange, PhysicsError> {
    let spacing = std::f64::consts::TAU / model.ball_count as f64;
    let load = at_zero.load_direction_rad.unwrap_or(0.0);
    let mut r = BallPassRange::EMPTY;
    r.include(at_zero);
    // The ball nearest the load at cage 0 is under it at cage `first`.
    let first = load - (load / spacing).round() * spacing;
    let mut start = Some([at_zero.static_deflection_m.x, at_zero.static_deflection_m.y]);
    for k in 0..=SCAN_INTERVALS {
        let cage = first + 0.5 * spacing * k as f64 / SCAN_INTERVALS as f64;
        let p = analyse_from(model, cage, start)?;
        start = Some([p.static_deflection_m.x, p.static_deflection_m.y]);
        r.include(&p);
    }
    Ok(r)
}

/// The natural frequencies' range over one ball-pass period; see [`BallPassRange`].
pub fn ball_pass_range(
    model: &BearingModel,
    samples: usize,
) -> Result<BallPassRange, PhysicsError> {
    let period = std::f64::consts::TAU / model.ball_count as f64;
    let mut r = BallPassRange::EMPTY;
    for i in 0..samples.max(1) {
        let p = analyse_at(model, period * i as f64 / samples.max(1) as f64)?;
        r.include(&p);
    }
    Ok(r)
}

/// The natural frequencies' range over one ball-pass period (cage angle 0 to 2π/Z), sampled at
/// `samples` cage angles: (min, max) per axis, Hz.
pub fn range_over_ball_pass(
    model: &BearingModel,
    samples: usize,
) -> Result<(Xy, Xy), PhysicsError> {
    ball_pass_range(model, samples).map(|r| (r.lo, r.hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// A shaft that only the support spring holds (the load's deflection F/k_s stays inside the
    /// clearance, so no ball touches) is a linear oscillator: f = √(k_s/M)/2π for both modes,
    /// and the equilibrium is F/k_s. Exact arithmetic up to the eigen-solver: 1e-9.
    #[test]
    fn support_spring_alone_is_a_linear_oscillator() {
        let s = Scenario::from_preset(
            "6203-polymer-hybrid",
            &[
                "geometry.radial_clearance_m=4e-4".into(),
                "shaft.support_stiffness_n_per_m=1e7".into(),
            ],
        )
        .expect("valid");
        let m = BearingModel::new(&s.assembly).expect("model");
        let p = analyse_at(&m, 0.0).expect("equilibrium");
        let f = m.force_x_n;
        assert!((p.static_deflection_m.x - f / 1e7).abs() < 1e-9 * f / 1e7);
        let want = (1e7 / m.mass_kg).sqrt() / std::f64::consts::TAU;
        for md in p.modes {
            assert!(
                (md.frequency_hz / want - 1.0).abs() < 1e-9,
                "{md:?} vs {want}"
            );
        }
        assert!(p.most_loaded_ball.is_none_or(|b| b.load_n == 0.0));
    }

    /// The seed's load is along x: its modes keep the x/y names and lie along the axes.
    #[test]
    fn a_load_along_x_keeps_the_axis_names() {
        let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("valid");
        let m = BearingModel::new(&s.assembly).expect("model");
        let p = analyse_at(&m, 0.0).expect("equilibrium");
        assert_eq!(p.mode_labels(), ["y", "x"]);
        assert!(p.modes[1].direction_rad.abs() < 1e-6);
        assert!((p.modes[0].direction_rad.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        assert_eq!(p.modes[1].frequency_hz, p.natural_frequencies_hz.x);
    }
}
