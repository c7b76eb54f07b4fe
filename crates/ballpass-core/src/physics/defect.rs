//! Localised defects as extra clearance β_j (docs/model.md §5; Patil et al. 2010, Int. J. Mech.
//! Sci. 52:1193; Sassi et al. 2007, J. Vib. Control 13:1603):
//! δ_j = x cos θ_j + y sin θ_j − c_r − β_j.
//!
//! * outer race: fixed in space (or turning with the outer race), at φ_d + θ_outer(t);
//! * inner race: turns with the shaft, at φ_d + θ_shaft(t);
//! * ball: on one ball's surface, turning with its spin ψ(t); it meets the outer race when
//!   φ_d + ψ ≡ 0 and the inner race when φ_d + ψ ≡ π, so twice per spin (2·BSF).
//!
//! **Drop limit.** A ball cannot reach the bottom of a defect shorter than it: spanning a pit of
//! chord L in the rolling direction, the ball sinks below the surface's own curve by at most
//! h = L² / (8 R_x), with 1/R_x = 2/D ± 2/d_race the relative curvature in the rolling direction
//! (the sagitta of the ball minus that of the raceway; for a ball defect, the raceway sinking into
//! the ball's pit, the same relative curvature applies). The effective depth is min(depth, h).

use std::f64::consts::{PI, TAU};

use super::contacts::BearingContacts;
use crate::bearing::{Defect, DefectKind, DefectProfile, Geometry};

/// A defect ready for the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefectModel {
    /// Which surface.
    pub kind: DefectKind,
    /// Position at t = 0, rad.
    pub angle_rad: f64,
    /// Half of the angular width, rad.
    pub half_width_rad: f64,
    /// Nominal depth, m.
    pub depth_m: f64,
    /// Effective depth at the outer contact (outer-race and ball defects), m.
    pub outer_depth_m: f64,
    /// Effective depth at the inner contact (inner-race and ball defects), m.
    pub inner_depth_m: f64,
    /// Profile.
    pub profile: DefectProfile,
    /// Ball index (ball defects).
    pub ball: usize,
    /// Ball spacing 2π/Z, rad.
    spacing_rad: f64,
    /// How many neighbours of the nearest ball can also be inside the defect.
    reach: usize,
}

/// Sinking depth of a body spanning a chord `chord_m` with relative rolling radius `r_x_m`.
pub fn drop_limit_m(chord_m: f64, r_x_m: f64) -> f64 {
    chord_m * chord_m / (8.0 * r_x_m)
}

/// Wraps an angle into (−π, π]; a few comparisons for the angles of a step (within two turns),
/// rem_euclid beyond.
#[inline(always)]
pub fn wrap_pi(a: f64) -> f64 {
    let mut w = a;
    if !(w > -PI && w <= PI) {
        if w > -3.0 * PI && w <= 3.0 * PI {
            w = if w > PI { w - TAU } else { w + TAU };
        } else {
            w = (a + PI).rem_euclid(TAU) - PI;
            if w <= -PI {
                w += TAU;
            }
        }
    }
    w
}

impl DefectModel {
    /// From a validated defect.
    pub fn new(d: &Defect, contacts: &BearingContacts, g: &Geometry) -> Self {
        let rb = 0.5 * g.ball_diameter_m;
        let r_x_inner = contacts.inner.curvature.rolling_radius_m();
        let r_x_outer = contacts.outer.curvature.rolling_radius_m();
        let (outer_chord, inner_chord) = match d.kind {
            DefectKind::Outer => (d.width_rad * 0.5 * g.outer_raceway_diameter_m(), 0.0),
            DefectKind::Inner => (0.0, d.width_rad * 0.5 * g.inner_raceway_diameter_m()),
            DefectKind::Ball => (d.width_rad * rb, d.width_rad * rb),
        };
        let limit = |chord: f64, rx: f64| {
            if chord > 0.0 {
                d.depth_m.min(drop_limit_m(chord, rx))
            } else {
                0.0
            }
        };
        Self {
            kind: d.kind,
            angle_rad: d.angle_rad,
            half_width_rad: 0.5 * d.width_rad,
            depth_m: d.depth_m,
            outer_depth_m: limit(outer_chord, r_x_outer),
            inner_depth_m: limit(inner_chord, r_x_inner),
            profile: d.profile,
            ball: d.ball,
            spacing_rad: TAU / g.ball_count as f64,
            reach: ((0.5 * d.width_rad * g.ball_count as f64 / TAU) as usize + 1)
                .min(g.ball_count.saturating_sub(1) / 2),
        }
    }

    /// For a race defect: ball 0's angle from the defect's centre, wrapped into (−π, π]
    /// (θ_cage − φ_d, the defect turning with its race), and how fast it changes at `speeds`
    /// (the cage's speed relative to that race), rad and rad/s.
    #[inline(always)]
    fn race_offset(&self, angles: &Angles, speeds: &Angles) -> (f64, f64) {
        let (frame, frame_speed) = if self.kind == DefectKind::Outer {
            (angles.outer_rad, speeds.outer_rad)
        } else {
            (angles.shaft_rad, speeds.shaft_rad)
        };
        (
            wrap_pi(angles.cage_rad - self.angle_rad - frame),
            speeds.cage_rad - frame_speed,
        )
    }

    /// Whether any ball can be inside this defect during the step that starts at `angles` and
    /// lasts `dt_s` with the given angular speeds: a few operations that let the step skip the
    /// defect (and use the healthy equations) for the ~95 % of steps when no ball is near it.
    #[inline(always)]
    pub fn may_touch(&self, angles: &Angles, speeds: &Angles, dt_s: f64) -> bool {
        match self.kind {
            DefectKind::Outer | DefectKind::Inner => {
                let (base, rate) = self.race_offset(angles, speeds);
                let z = TAU / self.spacing_rad;
                let r = -base / self.spacing_rad;
                let nearest = ((r + z + 0.5) as usize) as f64 - z;
                let dist = (r - nearest).abs() * self.spacing_rad;
                dist <= self.half_width_rad + (rate * dt_s).abs()
            }
            DefectKind::Ball => {
                let psi = angles.spin_rad + self.angle_rad;
                let dist = wrap_pi(psi).abs().min(wrap_pi(psi - PI).abs());
                dist <= self.half_width_rad + (speeds.spin_rad * dt_s).abs()
            }
        }
    }

    /// Pushes onto `out` the times τ ∈ (0, `dt_s`) at which a ball crosses an edge of this
    /// defect during the step that starts at `angles` with constant `speeds` (the clearance
    /// jumps there for a rectangular profile). Angles advance linearly within a step.
    pub fn edge_crossings(&self, angles: &Angles, speeds: &Angles, dt_s: f64, out: &mut Vec<f64>) {
        let mut push = |s0: f64, rate: f64, edge: f64| {
            if rate == 0.0 {
                return;
            }
            // The nearest τ at which s0 + rate τ ≡ edge (mod 2π).
            let d = wrap_pi(edge - s0);
            for k in [-1.0, 0.0, 1.0] {
                let tau = (d + k * TAU) / rate;
                if tau > 0.0 && tau < dt_s {
                    out.push(tau);
                }
            }
        };
        match self.kind {
            DefectKind::Outer | DefectKind::Inner => {
                let (base, rate) = self.race_offset(angles, speeds);
                let z = (TAU / self.spacing_rad).round() as usize;
                for j in 0..z {
                    let s_j = base + j as f64 * self.spacing_rad;
                    push(s_j, rate, self.half_width_rad);
                    push(s_j, rate, -self.half_width_rad);
                }
            }
            DefectKind::Ball => {
                let psi = angles.spin_rad + self.angle_rad;
                for centre in [0.0, PI] {
                    push(psi - centre, speeds.spin_rad, self.half_width_rad);
                    push(psi - centre, speeds.spin_rad, -self.half_width_rad);
                }
            }
        }
    }

    /// Depth at offset `s` (rad, wrapped) from the defect's centre, for effective depth `h`.
    #[inline(always)]
    fn depth_at(&self, s: f64, h: f64) -> f64 {
        if s.abs() >= self.half_width_rad {
            return 0.0;
        }
        match self.profile {
            DefectProfile::Rectangular => h,
            DefectProfile::HalfSine => h * (0.5 * PI * s / self.half_width_rad).cos(),
        }
    }

    /// Adds this defect's extra clearance to `beta` (one entry per ball, ball j at
    /// θ_j = θ_cage + 2πj/Z) for the bearing's angles at one instant.
    ///
    /// Only the balls that can be inside a race defect are visited: the one nearest its centre
    /// and as many neighbours as the width requires, so the cost does not grow with Z.
    #[inline]
    pub fn add_clearance(&self, angles: &Angles, beta: &mut [f64]) {
        let z = beta.len();
        if z == 0 {
            return;
        }
        match self.kind {
            DefectKind::Outer | DefectKind::Inner => {
                let h = if self.kind == DefectKind::Outer {
                    self.outer_depth_m
                } else {
                    self.inner_depth_m
                };
                // s_j = θ_j − φ_d = base + j·spacing, base = θ_cage − φ_d(t) ∈ (−π, π].
                // The nearest ball is j0 = round(−base/spacing) mod Z (float-to-int
                // truncation of a positive number: no libm rounding in the step).
                let (base, _) = self.race_offset(angles, angles);
                let u = -base / self.spacing_rad + z as f64 + 0.5;
                let mut j0 = u as usize;
                while j0 >= z {
                    j0 -= z;
                }
                for k in 0..=2 * self.reach {
                    let mut j = j0 + z + k - self.reach;
                    while j >= z {
                        j -= z;
                    }
                    let mut s = base + j as f64 * self.spacing_rad;
                    if s > PI {
                        s -= TAU;
                    }
                    beta[j] += self.depth_at(s, h);
                }
            }
            DefectKind::Ball => {
                let psi = angles.spin_rad + self.angle_rad;
                let beta_ball = self.depth_at(wrap_pi(psi), self.outer_depth_m)
                    + self.depth_at(wrap_pi(psi - PI), self.inner_depth_m);
                if let Some(b) = beta.get_mut(self.ball) {
                    *b += beta_ball;
                }
            }
        }
    }
}

/// The bearing's rotation angles at one instant, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Angles {
    /// Cage angle (ball 0 is at θ = cage angle; 0 = bottom).
    pub cage_rad: f64,
    /// Shaft (inner race) angle.
    pub shaft_rad: f64,
    /// Outer race angle.
    pub outer_rad: f64,
    /// Ball spin angle relative to the cage.
    pub spin_rad: f64,
}

impl Angles {
    /// The angles `tau` seconds later at constant `speeds` (rad/s, as [`Angles`]), unwrapped.
    #[inline(always)]
    pub fn advanced(&self, speeds: &Angles, tau: f64) -> Angles {
        Angles {
            cage_rad: self.cage_rad + speeds.cage_rad * tau,
            shaft_rad: self.shaft_rad + speeds.shaft_rad * tau,
            outer_rad: self.outer_rad + speeds.outer_rad * tau,
            spin_rad: self.spin_rad + speeds.spin_rad * tau,
        }
    }

    /// Every angle wrapped into [0, 2π).
    #[inline(always)]
    pub fn wrapped(&self) -> Angles {
        Angles {
            cage_rad: wrap_tau(self.cage_rad),
            shaft_rad: wrap_tau(self.shaft_rad),
            outer_rad: wrap_tau(self.outer_rad),
            spin_rad: wrap_tau(self.spin_rad),
        }
    }
}

/// Wraps an angle that has just left [0, 2π) by less than a turn back into it (the step's
/// angles advance by a small fraction of a turn); anything else goes through rem_euclid.
#[inline(always)]
pub(crate) fn wrap_tau(a: f64) -> f64 {
    if (0.0..TAU).contains(&a) {
        a
    } else if (TAU..2.0 * TAU).contains(&a) {
        a - TAU
    } else if (-TAU..0.0).contains(&a) {
        a + TAU
    } else {
        a.rem_euclid(TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball crossing an edge within a step is found at the time its angle reaches the edge.
    #[test]
    fn edge_crossings_are_found_where_the_angle_reaches_the_edge() {
        let geometry = crate::bearing::Geometry {
            ball_diameter_m: 0.00426,
            pitch_diameter_m: 0.025995,
            inner_groove_radius_m: 0.00248,
            outer_groove_radius_m: 0.00334,
            ball_count: 10,
            contact_angle_rad: 0.0,
            radial_clearance_m: 0.0,
            bore_diameter_m: 0.017,
            outside_diameter_m: 0.04,
            width_m: 0.012,
            arrangement: crate::bearing::Arrangement::Single,
            row_spacing_m: 0.0,
        };
        let d = DefectModel {
            kind: DefectKind::Outer,
            angle_rad: 0.0,
            half_width_rad: 0.01,
            depth_m: 1e-5,
            outer_depth_m: 1e-5,
            inner_depth_m: 0.0,
            profile: DefectProfile::Rectangular,
            ball: 0,
            spacing_rad: TAU / geometry.ball_count as f64,
            reach: 1,
        };
        // Ball 0 at −0.012 rad, the cage turning at 100 rad/s: the edge at −0.01 rad is
        // 0.002 rad away, reached after 20 µs.
        let angles = Angles {
            cage_rad: -0.012,
            ..Default::default()
        };
        let speeds = Angles {
            cage_rad: 100.0,
            ..Default::default()
        };
        let mut out = Vec::new();
        d.edge_crossings(&angles, &speeds, 30e-6, &mut out);
        assert_eq!(out.len(), 1, "{out:?}");
        assert!((out[0] - 20e-6).abs() < 1e-12, "{out:?}");
        out.clear();
        d.edge_crossings(&angles, &speeds, 10e-6, &mut out);
        assert!(out.is_empty(), "not within the step: {out:?}");
    }

    #[test]
    fn wrap_pi_range() {
        for a in [-10.0, -PI, -1.0, 0.0, 1.0, PI, 3.5, 10.0, 100.0] {
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
        }
    }

    /// The drop limit is the sagitta L²/(8R): a 4.26 mm ball over a 0.2 mm flat-bottomed slot on
    /// a flat race sinks (0.2e-3)²/(8 · 2.13e-3) = 2.347 µm (exact arithmetic).
    #[test]
    fn drop_limit_is_the_sagitta() {
        let h = drop_limit_m(0.2e-3, 2.13e-3);
        assert!((h - 2.347_417_8e-6).abs() < 1e-12);
    }
}
