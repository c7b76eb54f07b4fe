//! Rolling kinematics: cage speed (Eq. 7), ball pass frequency (Eq. 6) and the defect
//! frequencies BPFO, BPFI, BSF and FTF (docs/model.md §5). Pure rolling, no slip.

use serde::{Deserialize, Serialize};

use crate::bearing::Geometry;

/// rpm → rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::TAU / 60.0
}

/// rad/s → Hz.
pub fn rad_s_to_hz(w: f64) -> f64 {
    w / std::f64::consts::TAU
}

/// The bearing's kinematic constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// γ = (D/d_m) cos α (Eq. 8).
    pub gamma: f64,
    /// Z.
    pub ball_count: usize,
    /// d_m / D.
    pub pitch_over_ball: f64,
}

/// Characteristic frequencies at one operating point, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CharacteristicFrequencies {
    /// Shaft rotation frequency f_s.
    pub shaft_hz: f64,
    /// Cage frequency (fundamental train frequency), f_c = ω_c/2π, Eq. 7.
    pub ftf_hz: f64,
    /// Ball pass (varying-compliance) frequency, Z·f_c (Eq. 6): the rate at which balls pass a
    /// point fixed in space.
    pub bpf_hz: f64,
    /// Ball pass frequency of the outer race, Z |f_c − f_o|.
    pub bpfo_hz: f64,
    /// Ball pass frequency of the inner race, Z |f_s − f_c|.
    pub bpfi_hz: f64,
    /// Ball spin frequency, (d_m/2D)(1 − γ²)|f_s − f_o|.
    pub bsf_hz: f64,
}

impl Kinematics {
    /// From a validated geometry.
    pub fn new(g: &Geometry) -> Self {
        Self {
            gamma: g.gamma(),
            ball_count: g.ball_count,
            pitch_over_ball: g.pitch_diameter_m / g.ball_diameter_m,
        }
    }

    /// ω_c = ½[ω_i(1 − γ) + ω_o(1 + γ)] (Eq. 7), any consistent unit.
    pub fn cage_speed(&self, inner_speed: f64, outer_speed: f64) -> f64 {
        0.5 * (inner_speed * (1.0 - self.gamma) + outer_speed * (1.0 + self.gamma))
    }

    /// Ball spin speed about its own axis relative to the cage, same unit as the inputs:
    /// (d_m/2D)(1 − γ²)(ω_i − ω_o).
    pub fn ball_spin_speed(&self, inner_speed: f64, outer_speed: f64) -> f64 {
        0.5 * self.pitch_over_ball * (1.0 - self.gamma * self.gamma) * (inner_speed - outer_speed)
    }

    /// All characteristic frequencies at the given speeds (rpm).
    pub fn frequencies(&self, shaft_rpm: f64, outer_rpm: f64) -> CharacteristicFrequencies {
        let fs = shaft_rpm / 60.0;
        let fo = outer_rpm / 60.0;
        let fc = self.cage_speed(fs, fo);
        let z = self.ball_count as f64;
        CharacteristicFrequencies {
            shaft_hz: fs,
            ftf_hz: fc,
            bpf_hz: z * fc.abs(),
            bpfo_hz: z * (fc - fo).abs(),
            bpfi_hz: z * (fs - fc).abs(),
            bsf_hz: self.ball_spin_speed(fs, fo).abs(),
        }
    }

    /// The shaft speed (rpm) at which the BPF equals `freq_hz`, with the outer race fixed.
    pub fn rpm_for_bpf(&self, freq_hz: f64) -> f64 {
        freq_hz / (self.ball_count as f64 * 0.5 * (1.0 - self.gamma)) * 60.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k6203() -> Kinematics {
        Kinematics {
            gamma: 4.26 / 25.995,
            ball_count: 10,
            pitch_over_ball: 25.995 / 4.26,
        }
    }

    /// docs/model.md §1: with d_m = 25.995 mm the BPF at 3050 rpm is 212.5 Hz. Closed form:
    /// 10 · (3050/60) · (1 − 4.26/25.995)/2 = 212.5144 Hz; exact arithmetic, 1e-9 tolerance.
    #[test]
    fn bpf_of_the_paper() {
        let f = k6203().frequencies(3050.0, 0.0);
        let want = 10.0 * 3050.0 / 60.0 * (1.0 - 4.26 / 25.995) / 2.0;
        assert!((f.bpf_hz - want).abs() < 1e-9);
        assert!((f.bpf_hz - 212.5).abs() < 0.05);
        assert_eq!(f.bpf_hz, f.bpfo_hz);
        // BPFO + BPFI = Z f_s for a fixed outer race.
        assert!((f.bpfo_hz + f.bpfi_hz - 10.0 * f.shaft_hz).abs() < 1e-9);
        assert!((k6203().rpm_for_bpf(f.bpf_hz) - 3050.0).abs() < 1e-9);
    }

    /// A rotating outer race with the inner fixed: the cage turns at ω_o (1 + γ)/2.
    #[test]
    fn outer_race_rotation() {
        let k = k6203();
        let wc = k.cage_speed(0.0, 100.0);
        assert!((wc - 50.0 * (1.0 + k.gamma)).abs() < 1e-12);
        // Both races at the same speed: the bearing turns as a rigid body.
        assert!((k.cage_speed(100.0, 100.0) - 100.0).abs() < 1e-12);
        assert_eq!(k.ball_spin_speed(100.0, 100.0), 0.0);
    }
}
