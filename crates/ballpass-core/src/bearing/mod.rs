//! Plain descriptions of a bearing case: geometry, materials, defects, the contact law, the
//! shaft it carries. SI units, angles in radians. The leaf of the crate: [`crate::scenario`]
//! (TOML, presets, validation) produces these, [`crate::physics`] consumes them, and neither
//! knows the other's types.

pub mod materials;

use serde::{Deserialize, Serialize};

pub use materials::{Material, MaterialProps, MaterialTable};

/// Bearing geometry, SI units (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Ball diameter D, m.
    pub ball_diameter_m: f64,
    /// Pitch diameter d_m, m.
    pub pitch_diameter_m: f64,
    /// Inner groove radius r_i, m.
    pub inner_groove_radius_m: f64,
    /// Outer groove radius r_o, m.
    pub outer_groove_radius_m: f64,
    /// Number of balls Z (≥ 3).
    pub ball_count: usize,
    /// Contact angle α, rad.
    pub contact_angle_rad: f64,
    /// Radial clearance c_r, m.
    pub radial_clearance_m: f64,
    /// Bore, m (drawing).
    pub bore_diameter_m: f64,
    /// Outside diameter, m (drawing).
    pub outside_diameter_m: f64,
    /// Width, m (drawing).
    pub width_m: f64,
    /// One bearing, or a preloaded pair (docs/model.md §7).
    pub arrangement: Arrangement,
    /// The axial distance between a pair's two rows of balls, m (0 for one bearing): the
    /// moment base of the tilting stiffness (docs/model.md §7).
    pub row_spacing_m: f64,
}

/// How the bearing is mounted (docs/model.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Arrangement {
    /// One bearing.
    #[default]
    Single,
    /// Two of it back to back (DB, the "O" arrangement), preloaded axially by
    /// `shaft.preload_n`: the rows carry axial load in opposite directions, their cages in
    /// step, and their lines of contact meet the axis outside the rows (a wide moment base).
    BackToBack,
    /// Two of it face to face (DF, the "X" arrangement): as back to back, but the lines of
    /// contact meet the axis between the rows (a narrow moment base, tolerant of misalignment).
    FaceToFace,
}

impl Arrangement {
    /// The TOML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Arrangement::Single => "single",
            Arrangement::BackToBack => "back-to-back",
            Arrangement::FaceToFace => "face-to-face",
        }
    }

    /// Whether this is a preloaded pair (back to back or face to face).
    pub fn is_pair(self) -> bool {
        self != Arrangement::Single
    }

    /// Whether this is the default, a single bearing.
    pub fn is_single(&self) -> bool {
        *self == Arrangement::Single
    }
}

impl Geometry {
    /// Inner raceway (groove bottom) diameter d_i = d_m − D − c_r, m (docs/model.md §2).
    pub fn inner_raceway_diameter_m(&self) -> f64 {
        self.pitch_diameter_m - self.ball_diameter_m - self.radial_clearance_m
    }

    /// Outer raceway diameter d_o = d_m + D + c_r, m.
    pub fn outer_raceway_diameter_m(&self) -> f64 {
        self.pitch_diameter_m + self.ball_diameter_m + self.radial_clearance_m
    }

    /// γ = (D / d_m) cos α (Eq. 8).
    pub fn gamma(&self) -> f64 {
        self.ball_diameter_m / self.pitch_diameter_m * self.contact_angle_rad.cos()
    }
}

/// The three materials of the bearing.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialSet {
    /// Inner ring.
    pub inner_race: Material,
    /// Outer ring.
    pub outer_race: Material,
    /// Balls.
    pub ball: Material,
}

/// The contact law used in the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModelKind {
    /// Harris' elliptical Hertz contact, Q = K δ^{3/2} (the paper's simulations).
    #[default]
    Hertz,
    /// Jackson & Green (2005) elasto-plastic loading law (docs/model.md §4).
    JacksonGreen,
    /// Kogut & Etsion (2002) elasto-plastic loading law (docs/model.md §4).
    KogutEtsion,
}

impl ContactModelKind {
    /// All variants, for menus.
    pub const ALL: [ContactModelKind; 3] = [
        ContactModelKind::Hertz,
        ContactModelKind::JacksonGreen,
        ContactModelKind::KogutEtsion,
    ];

    /// The TOML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactModelKind::Hertz => "hertz",
            ContactModelKind::JacksonGreen => "jackson-green",
            ContactModelKind::KogutEtsion => "kogut-etsion",
        }
    }
}

/// Where a localised defect sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DefectKind {
    /// On the outer raceway (fixed, or turning with the outer race).
    Outer,
    /// On the inner raceway (turns with the shaft).
    Inner,
    /// On one ball (turns with the ball's spin).
    Ball,
}

/// Depth profile of a defect across its width.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DefectProfile {
    /// Full depth across the width.
    #[default]
    Rectangular,
    /// β = depth · sin(π s / width), s across the defect.
    HalfSine,
}

/// A localised defect, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Defect {
    /// Which surface.
    pub kind: DefectKind,
    /// Position at t = 0, rad.
    pub angle_rad: f64,
    /// Angular extent, rad.
    pub width_rad: f64,
    /// Nominal depth, m.
    pub depth_m: f64,
    /// Profile.
    pub profile: DefectProfile,
    /// Ball index for ball defects (0 otherwise).
    pub ball: usize,
}

/// The rigid shaft the bearing carries and the static loads on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaft {
    /// Mass M, kg.
    pub mass_kg: f64,
    /// Viscous damping c, N·s/m.
    pub damping_n_s_per_m: f64,
    /// P_x, N (+x = down, the gravity direction).
    pub load_x_n: f64,
    /// P_y, N.
    pub load_y_n: f64,
    /// Axial load P_z on the shaft, N (0: none; docs/model.md §7).
    pub load_z_n: f64,
    /// Axial preload of a back-to-back pair, N (0: none).
    pub preload_n: f64,
    /// Gravity along +x, m/s².
    pub gravity_m_s2: f64,
    /// Stiffness k_s of a linear support in parallel with the bearing (isotropic), N/m; 0: none.
    pub support_stiffness_n_per_m: f64,
    /// Damping c_s of that support, N·s/m.
    pub support_damping_n_s_per_m: f64,
    /// Unbalance m·e of the shaft, kg·m (0: balanced): a force m e ω_s² rotating with the shaft
    /// (the excitation every real rotor has; ISO 21940-11 grades it by e ω_s).
    pub unbalance_kg_m: f64,
    /// Angle of the unbalance from +x when the shaft angle is 0, rad.
    pub unbalance_phase_rad: f64,
}

impl Shaft {
    /// Total static force along +x on the shaft, M g + P_x, N.
    pub fn force_x_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2 + self.load_x_n
    }

    /// Amplitude of the unbalance force at a shaft speed, m e ω², N.
    pub fn unbalance_force_n(&self, shaft_speed_rad_s: f64) -> f64 {
        self.unbalance_kg_m * shaft_speed_rad_s * shaft_speed_rad_s
    }
}

/// Everything the physics needs to build a model: the bearing, its contact law and defects, the
/// shaft it carries, how the outer race is driven, and the integration step.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// Geometry, SI.
    pub geometry: Geometry,
    /// Materials, resolved.
    pub materials: MaterialSet,
    /// Contact law.
    pub contact_model: ContactModelKind,
    /// Localised defects (none: a healthy bearing).
    pub defects: Vec<Defect>,
    /// The shaft.
    pub shaft: Shaft,
    /// Outer race speed, rpm (0: fixed, as in the paper).
    pub outer_race_speed_rpm: f64,
    /// Fixed RK4 step, s.
    pub time_step_s: f64,
    /// Random slip of the rolling elements: the cage speed varies by a uniform ±fraction,
    /// drawn anew at every ball spacing (0: none, the default; [`Slip`]).
    pub slip: Slip,
    /// The shaft speed the balls' centrifugal force and gyroscopic moment are taken at, rpm
    /// (None: massless balls, the default; docs/model.md §7).
    pub speed_effects_rpm: Option<f64>,
    /// Whether the shaft's axial position z is a degree of freedom of the dynamics (false: held
    /// at its static value; docs/model.md §7).
    pub axial_freedom: bool,
}

/// Random slip of the rolling elements (Sawalhi & Randall 2008, MSSP 22:1924; Antoni & Randall
/// 2003): real balls slip by 1–2 %, so the impacts of a defect are not exactly periodic and the
/// fault lines of the envelope spectrum smear at the higher harmonics. Modelled as a cage speed
/// ω_c (1 + ε_k), ε_k uniform in [−fraction, fraction] and drawn anew each time the cage turns
/// by one ball spacing 2π/Z (mean zero: the kinematic frequencies stay the mean rates; the
/// spacing of successive impacts varies with a standard deviation of fraction/√3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slip {
    /// Largest relative deviation of the cage speed (0: none).
    pub fraction: f64,
    /// Seed of the deviations (runs with the same seed are identical).
    pub seed: u64,
}

/// What the sensor sees beyond the shaft: an outer ring/housing degree of freedom
/// driven by the bearing's force, a lightly damped structural resonance between it and the
/// accelerometer, measurement noise and the sensor's sampling rate ([`crate::bearing`] plain
/// data; the signal chain is `analysis::sensor`). Off by default (no housing, no resonance, no
/// noise): the shaft's own acceleration is what is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// Mass of the outer ring and housing, kg (0: no housing degree of freedom).
    pub housing_mass_kg: f64,
    /// Stiffness of the housing's support, N/m.
    pub housing_stiffness_n_per_m: f64,
    /// Damping ratio of the housing on its support.
    pub housing_damping_ratio: f64,
    /// Natural frequency of the structural resonance the accelerometer is seen through, Hz
    /// (0: none).
    pub resonance_hz: f64,
    /// Its damping ratio.
    pub resonance_damping_ratio: f64,
    /// Signal-to-noise ratio of the measurement noise (white, Gaussian), dB (None: no noise).
    pub noise_snr_db: Option<f64>,
    /// A noise floor of its own, RMS, m/s² (0: none): the background every measurement has
    /// (the machine's other sources, the sensor, the amplifier), independent of the bearing's
    /// signal, so a healthy bearing's spectrum has a floor as a measured one does.
    pub noise_rms_m_s2: f64,
    /// The sensor's sampling rate, Hz.
    pub sample_rate_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// The background floor a diagnosis of a simulated signal adds where the scenario's sensor
/// chain states no noise, RMS, m/s²: 0.005 g, the floor of the CWRU normal-baseline record 97
/// above 2 kHz (4–6e-5 g in a 0.5 Hz line), the same value the 6205-2rs-steel preset models.
/// Every measured signal has such a floor (the machine's other sources, the sensor, the
/// amplifier); without one, a simulated healthy bearing's envelope is its varying-compliance
/// lines over numerical noise alone, and every line looks prominent and the band impulsive.
pub const DIAGNOSIS_NOISE_FLOOR_M_S2: f64 = 0.05;

impl Sensor {
    /// Whether the chain adds any measurement noise (relative or absolute).
    pub fn has_noise(&self) -> bool {
        self.noise_snr_db.is_some() || self.noise_rms_m_s2 > 0.0
    }

    /// The chain a diagnosis of a simulated signal goes through: this one where it adds noise,
    /// else this one with the floor [`DIAGNOSIS_NOISE_FLOOR_M_S2`]; then also a note that says
    /// so, for the output.
    pub fn for_diagnosis(&self) -> (Sensor, Option<String>) {
        if self.has_noise() {
            (*self, None)
        } else {
            let s = Sensor {
                noise_rms_m_s2: DIAGNOSIS_NOISE_FLOOR_M_S2,
                ..*self
            };
            let note = format!(
                "the scenario's [signal] adds no noise: a measurement floor of \
                 {DIAGNOSIS_NOISE_FLOOR_M_S2} m/s² RMS (CWRU record 97's) is added for the diagnosis"
            );
            (s, Some(note))
        }
    }
}

impl Default for Sensor {
    fn default() -> Self {
        Self {
            housing_mass_kg: 0.0,
            housing_stiffness_n_per_m: 0.0,
            housing_damping_ratio: 0.05,
            resonance_hz: 0.0,
            resonance_damping_ratio: 0.02,
            noise_snr_db: None,
            noise_rms_m_s2: 0.0,
            sample_rate_hz: 12_000.0,
            seed: 1,
        }
    }
}
