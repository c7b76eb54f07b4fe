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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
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

/// Static equilibrium (x, y), m, at cage angle `cage_rad`, and the iterations taken.
pub fn static_equilibrium(
    model: &BearingModel,
    cage_rad: f64,
) -> Result<([f64; 2], usize), PhysicsError> {
    super::counters::EQUILIBRIA.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let target = Vector2::new(model.force_x_n, model.force_y_n);
    let f_norm = target.norm();
    if f_norm == 0.0 {
        return Ok(([0.0, 0.0], 0));
    }
    let u = target / f_norm;
    // Initial guess: the deflection along the load direction under a cos^{5/2} distribution.
    let (s, c) = cage_rad.sin_cos();
    let mut sum = 0.0;
    for j in 0..model.ball_count {
        let cj = c * model.ball_cos[j] - s * model.ball_sin[j];
        let sj = s * model.ball_cos[j] + c * model.ball_sin[j];
        let p = u.x * cj + u.y * sj;
        if p > 0.0 {
            sum += p.powf(2.5);
        }
    }
    let k = model.law.radial_stiffness;
    let r0 = model.clearance_m + (f_norm / (k * sum.max(1e-3))).powf(2.0 / 3.0);
    let mut p = u * r0;
    let residual = |p: &Vector2<f64>| {
        let (f, _) = model.restoring_force_and_stiffness(p.x, p.y, cage_rad);
        Vector2::new(f[0], f[1]) - target
    };
    let mut r = residual(&p);
    for it in 0..200 {
        if r.norm() <= 1e-11 * f_norm {
            return Ok(([p.x, p.y], it));
        }
        let (_, kt) = model.restoring_force_and_stiffness(p.x, p.y, cage_rad);
        let j = Matrix2::new(kt[0][0], kt[0][1], kt[1][0], kt[1][1]);
        let step = match j.try_inverse() {
            Some(inv) if j.determinant().abs() > 1e-30 => -(inv * r),
            // No ball in contact (inside the clearance), or one ball only: move along the load.
            _ => u * (0.5 * r0.max(1e-9)),
        };
        // Backtracking: halve the step until the residual decreases.
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let cand = p + step * t;
            let rc = residual(&cand);
            if rc.norm() < r.norm() {
                p = cand;
                r = rc;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
        if (step * t).norm() < 1e-16 {
            break;
        }
    }
    if r.norm() <= 1e-8 * f_norm {
        return Ok(([p.x, p.y], 200));
    }
    Err(PhysicsError::NoEquilibrium(format!(
        "Newton's method on the contact forces did not converge at cage angle {:.3} rad \
         (residual {:.3e} N of {:.3e} N)",
        cage_rad,
        r.norm(),
        f_norm
    )))
}

/// Equilibrium, stiffness and natural frequencies at cage angle `cage_rad`.
pub fn analyse_at(model: &BearingModel, cage_rad: f64) -> Result<ModalPoint, PhysicsError> {
    let ([x, y], iterations) = static_equilibrium(model, cage_rad)?;
    let limit = model.max_deflection_m + model.clearance_m;
    if (x * x + y * y).sqrt() > limit {
        let r = (x * x + y * y).sqrt();
        // Hertz scaling at zero clearance: F ∝ δ^{3/2}.
        let f = model.force_x_n.hypot(model.force_y_n);
        let f_max = f * ((limit - model.clearance_m) / (r - model.clearance_m)).powf(1.5);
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
            // A direction, not an arrow: fold into (−π/2, π/2].
            let mut a = v[1].atan2(v[0]);
            if a > std::f64::consts::FRAC_PI_2 {
                a -= std::f64::consts::PI;
            } else if a <= -std::f64::consts::FRAC_PI_2 {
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

/// The natural frequencies' range over one ball-pass period; see [`BallPassRange`].
pub fn ball_pass_range(
    model: &BearingModel,
    samples: usize,
) -> Result<BallPassRange, PhysicsError> {
    let period = std::f64::consts::TAU / model.ball_count as f64;
    let inf = f64::INFINITY;
    let mut r = BallPassRange {
        lo: Xy { x: inf, y: inf },
        hi: Xy { x: -inf, y: -inf },
        modes_hz: [(inf, -inf); 2],
    };
    for i in 0..samples.max(1) {
        let p = analyse_at(model, period * i as f64 / samples.max(1) as f64)?;
        let f = p.natural_frequencies_hz;
        r.lo.x = r.lo.x.min(f.x);
        r.lo.y = r.lo.y.min(f.y);
        r.hi.x = r.hi.x.max(f.x);
        r.hi.y = r.hi.y.max(f.y);
        for (k, m) in p.modes.iter().enumerate() {
            r.modes_hz[k].0 = r.modes_hz[k].0.min(m.frequency_hz);
            r.modes_hz[k].1 = r.modes_hz[k].1.max(m.frequency_hz);
        }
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
