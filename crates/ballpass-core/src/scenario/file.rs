//! The file form of a scenario: the plain serde structures of the TOML, with units in every key
//! name. This is what the app edits and saves; [`super::Scenario`] is its validated form.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::bearing::{Arrangement, ContactModelKind, DefectKind, DefectProfile, MaterialProps};

/// Default viscous damping, N·s/m (the paper states none; ζ ≈ 1.8 % at 212 Hz on the seed's
/// shaft).
pub const DEFAULT_DAMPING_N_S_PER_M: f64 = 30.0;
/// Default gravitational acceleration, m/s².
pub const DEFAULT_GRAVITY_M_S2: f64 = 9.81;
/// Default shaft speed, rpm (the paper's x resonance).
pub const DEFAULT_SHAFT_SPEED_RPM: f64 = 3050.0;
/// Default RK4 step, s.
pub const DEFAULT_TIME_STEP_S: f64 = 1e-5;
/// Default angular width of a defect, degrees.
pub const DEFAULT_DEFECT_WIDTH_DEG: f64 = 2.0;
/// Default defect depth, m.
pub const DEFAULT_DEFECT_DEPTH_M: f64 = 20e-6;

/// A scenario as written in TOML. Keys carry their units; omitted optional keys take the default
/// stated on each field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Display name.
    pub name: String,
    /// Free text shown in `ballpass presets` and the app. Default: empty.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// A published result this scenario reproduces: `"seed-paper"` for the seed paper's case
    /// (its figures are printed beside the model's). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reproduces: Option<Reproduces>,
    /// Bearing geometry.
    pub geometry: GeometryFile,
    /// Race and ball materials.
    pub materials: MaterialsFile,
    /// The rigid shaft carried by the bearing.
    pub shaft: ShaftFile,
    /// Speeds.
    #[serde(default)]
    pub operation: OperationFile,
    /// Contact law.
    #[serde(default)]
    pub contact: ContactFile,
    /// Integrator settings.
    #[serde(default)]
    pub solver: SolverFile,
    /// What the sensor sees: slip, housing, resonance, noise, sampling rate. Default: none of it
    /// (the paper's noiseless shaft signal).
    #[serde(default, skip_serializing_if = "SignalFile::is_default")]
    pub signal: SignalFile,
    /// Localised defects (`[[defect]]` tables). Default: none (a healthy bearing).
    #[serde(default, rename = "defect", skip_serializing_if = "Vec::is_empty")]
    pub defects: Vec<DefectFile>,
}

/// A published result a scenario sets out to reproduce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reproduces {
    /// The seed paper's 6203 polymer hybrid bearing (212.40 Hz, 3050 rpm, about 2500 rpm).
    SeedPaper,
}

/// `[geometry]`: sizes in metres, angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    /// Ball diameter D, m.
    pub ball_diameter_m: f64,
    /// Pitch diameter d_m, m (for Table 1, (23.58 + 28.41)/2 mm: docs/model.md §2).
    pub pitch_diameter_m: f64,
    /// Inner race groove (cross-section) radius r_i, m.
    pub inner_groove_radius_m: f64,
    /// Outer race groove radius r_o, m.
    pub outer_groove_radius_m: f64,
    /// Number of balls Z.
    pub ball_count: i64,
    /// Nominal contact angle α, degrees. Default 0 (deep groove, Eq. 8).
    #[serde(default)]
    pub contact_angle_deg: f64,
    /// Radial clearance c_r, m (half the diametral clearance). Default 0.
    #[serde(default)]
    pub radial_clearance_m: f64,
    /// Inner ring bore, m (drawing only). Default: d_i − D ([`GeometryFile::bore_or_default_m`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bore_diameter_m: Option<f64>,
    /// Outer ring outside diameter, m (drawing only). Default: d_o + 1.5 D.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outside_diameter_m: Option<f64>,
    /// Ring width, m (drawing only). Default: 2.5 D.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Optional inner raceway diameter d_i, m. Normally derived (d_m − D − c_r); when given it
    /// must agree with the other dimensions (this is how the literal Table 1 is caught).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_raceway_diameter_m: Option<f64>,
    /// Optional outer raceway diameter d_o, m; normally derived (d_m + D + c_r).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_raceway_diameter_m: Option<f64>,
    /// `"single"` (default), `"back-to-back"` or `"face-to-face"`: a preloaded pair
    /// (docs/model.md §7).
    #[serde(default, skip_serializing_if = "Arrangement::is_single")]
    pub arrangement: Arrangement,
    /// A pair's row spacing: the axial distance between its two rows of balls, m. Default: the
    /// ring width (two bearings side by side). Only with a pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub row_spacing_m: Option<f64>,
}

impl GeometryFile {
    /// d_i = d_m − D − c_r, m.
    pub fn inner_raceway_m(&self) -> f64 {
        self.pitch_diameter_m - self.ball_diameter_m - self.radial_clearance_m
    }

    /// d_o = d_m + D + c_r, m.
    pub fn outer_raceway_m(&self) -> f64 {
        self.pitch_diameter_m + self.ball_diameter_m + self.radial_clearance_m
    }

    /// The bore drawn: as given, else d_i − D (a ring section of D/2 under the raceway, about a
    /// deep groove bearing's proportion), m.
    pub fn bore_or_default_m(&self) -> f64 {
        self.bore_diameter_m
            .unwrap_or(self.inner_raceway_m() - self.ball_diameter_m)
    }

    /// The outside diameter drawn: as given, else d_o + 1.5 D, m.
    pub fn outside_or_default_m(&self) -> f64 {
        self.outside_diameter_m
            .unwrap_or(self.outer_raceway_m() + 1.5 * self.ball_diameter_m)
    }

    /// The ring width drawn: as given, else 2.5 D, m.
    pub fn width_or_default_m(&self) -> f64 {
        self.width_m.unwrap_or(2.5 * self.ball_diameter_m)
    }

    /// A pair's row spacing: as given, else the ring width, m.
    pub fn row_spacing_or_default_m(&self) -> f64 {
        self.row_spacing_m.unwrap_or(self.width_or_default_m())
    }
}

/// A material: a name from the table or inline properties.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MaterialSpec {
    /// A name from `assets/materials.toml` (case-insensitive).
    Named(String),
    /// Properties typed into the scenario.
    Inline(MaterialProps),
}

impl<'de> Deserialize<'de> for MaterialSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = MaterialSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a material name (see `ballpass materials`) or an inline table \
                     { youngs_modulus_pa, poisson_ratio, yield_strength_pa, density_kg_m3 }",
                )
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<MaterialSpec, E> {
                Ok(MaterialSpec::Named(s.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<MaterialSpec, A::Error> {
                MaterialProps::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(MaterialSpec::Inline)
            }
        }
        d.deserialize_any(V)
    }
}

impl fmt::Display for MaterialSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaterialSpec::Named(n) => f.write_str(n),
            MaterialSpec::Inline(p) => write!(
                f,
                "inline (E = {:.3e} Pa, ν = {}, S_y = {:.3e} Pa)",
                p.youngs_modulus_pa, p.poisson_ratio, p.yield_strength_pa
            ),
        }
    }
}

/// `[materials]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialsFile {
    /// Inner ring.
    pub inner_race: MaterialSpec,
    /// Outer ring.
    pub outer_race: MaterialSpec,
    /// Balls.
    pub ball: MaterialSpec,
}

/// `[shaft]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftFile {
    /// Shaft mass M carried by the bearing, kg.
    pub mass_kg: f64,
    /// Viscous damping c, N·s/m (the paper states none). Default 30.
    #[serde(default = "default_damping")]
    pub damping_n_s_per_m: f64,
    /// External force P_x on the shaft along +x (the gravity direction, down), N, added to M g.
    /// Default 0.
    #[serde(default)]
    pub load_x_n: f64,
    /// External force P_y on the shaft along +y, N. Default 0.
    #[serde(default)]
    pub load_y_n: f64,
    /// Axial force P_z on the shaft along +z, N (docs/model.md §7). Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub load_z_n: f64,
    /// Axial preload of a back-to-back pair, N. Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub preload_n: f64,
    /// Gravitational acceleration along +x, m/s². Default 9.81.
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// Stiffness of a linear support in parallel with the bearing, N/m. Default 0 (none).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub support_stiffness_n_per_m: f64,
    /// Damping of that support, N·s/m. Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub support_damping_n_s_per_m: f64,
    /// Unbalance m·e, kg·m: a force m e ω² rotating with the shaft. Default 0 (balanced).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unbalance_kg_m: f64,
    /// Angle of the unbalance from +x at shaft angle 0, degrees. Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unbalance_phase_deg: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn default_damping() -> f64 {
    DEFAULT_DAMPING_N_S_PER_M
}
fn default_gravity() -> f64 {
    DEFAULT_GRAVITY_M_S2
}

/// `[operation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperationFile {
    /// Shaft (inner race) speed, rpm. Default 3050 (the paper's x resonance).
    #[serde(default = "default_speed")]
    pub shaft_speed_rpm: f64,
    /// Outer race speed, rpm (Eq. 7). Default 0 (fixed outer race, as in the paper).
    #[serde(default)]
    pub outer_race_speed_rpm: f64,
    /// The balls' centrifugal force and gyroscopic moment at `shaft_speed_rpm` (docs/model.md
    /// §7). Default false: massless balls, as in the paper.
    #[serde(default, skip_serializing_if = "is_false")]
    pub speed_effects: bool,
    /// The shaft free to move along its axis in the dynamics (a third degree of freedom, z),
    /// for a bearing under axial load, preload, a pair or a contact angle (docs/model.md §7).
    /// Default false: the axial position held at its static value.
    #[serde(default, skip_serializing_if = "is_false")]
    pub axial_freedom: bool,
}

/// The value of a non-numeric key that a file leaves out while it holds its default (so that
/// files written before the key read and save as they did); None for any other key.
pub(crate) fn left_out_default(key: &str) -> Option<toml::Value> {
    match key {
        "operation.speed_effects" | "operation.axial_freedom" => Some(toml::Value::Boolean(false)),
        "geometry.arrangement" => Some(toml::Value::String("single".into())),
        "description" => Some(toml::Value::String(String::new())),
        _ => None,
    }
}

fn is_false(v: &bool) -> bool {
    !*v
}

fn default_speed() -> f64 {
    DEFAULT_SHAFT_SPEED_RPM
}

impl Default for OperationFile {
    fn default() -> Self {
        Self {
            shaft_speed_rpm: default_speed(),
            outer_race_speed_rpm: 0.0,
            speed_effects: false,
            axial_freedom: false,
        }
    }
}

/// `[contact]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactFile {
    /// Default `"hertz"`.
    #[serde(default)]
    pub model: ContactModelKind,
}

/// `[solver]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverFile {
    /// Fixed RK4 time step, s. Default 1e-5. Must be at most 1/20 of the linearised natural
    /// period.
    #[serde(default = "default_dt")]
    pub time_step_s: f64,
}

fn default_dt() -> f64 {
    DEFAULT_TIME_STEP_S
}

impl Default for SolverFile {
    fn default() -> Self {
        Self {
            time_step_s: default_dt(),
        }
    }
}

/// `[signal]`: the realism of the simulated signal. Every default leaves it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalFile {
    /// Random slip of the rolling elements: largest relative deviation of the cage speed,
    /// drawn anew every ball spacing. Default 0 (none).
    #[serde(default)]
    pub slip_fraction: f64,
    /// Seed of the slip and the noise. Default 1.
    #[serde(default = "default_seed")]
    pub seed: i64,
    /// Outer ring and housing mass, kg. Default 0 (no housing degree of freedom).
    #[serde(default)]
    pub housing_mass_kg: f64,
    /// Stiffness of the housing's support, N/m. Default 0.
    #[serde(default)]
    pub housing_stiffness_n_per_m: f64,
    /// Damping ratio of the housing. Default 0.05.
    #[serde(default = "default_housing_zeta")]
    pub housing_damping_ratio: f64,
    /// Natural frequency of the structural resonance seen by the accelerometer, Hz. Default 0
    /// (none).
    #[serde(default)]
    pub resonance_hz: f64,
    /// Its damping ratio. Default 0.02.
    #[serde(default = "default_resonance_zeta")]
    pub resonance_damping_ratio: f64,
    /// Signal-to-noise ratio of white measurement noise, dB. Default: no noise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_snr_db: Option<f64>,
    /// RMS of a noise floor independent of the signal, m/s². Default 0 (none).
    #[serde(default)]
    pub noise_rms_m_s2: f64,
    /// Sensor sampling rate, Hz. Default 12000 (the CWRU records').
    #[serde(default = "default_sensor_rate")]
    pub sensor_rate_hz: f64,
}

fn default_seed() -> i64 {
    1
}
fn default_housing_zeta() -> f64 {
    0.05
}
fn default_resonance_zeta() -> f64 {
    0.02
}
fn default_sensor_rate() -> f64 {
    12_000.0
}

impl Default for SignalFile {
    fn default() -> Self {
        Self {
            slip_fraction: 0.0,
            seed: default_seed(),
            housing_mass_kg: 0.0,
            housing_stiffness_n_per_m: 0.0,
            housing_damping_ratio: default_housing_zeta(),
            resonance_hz: 0.0,
            resonance_damping_ratio: default_resonance_zeta(),
            noise_snr_db: None,
            noise_rms_m_s2: 0.0,
            sensor_rate_hz: default_sensor_rate(),
        }
    }
}

impl SignalFile {
    /// Whether every value is its default (the table is then not written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// One `[[defect]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefectFile {
    /// Which surface carries the defect.
    pub kind: DefectKind,
    /// Angular position at t = 0, degrees. Outer and inner: from +x (0 = bottom, the loaded
    /// zone). Ball: the spin angle of the defect on the ball, 0 = facing the outer race.
    /// Default 0.
    #[serde(default)]
    pub angle_deg: f64,
    /// Angular extent on its raceway (about the bearing axis) or on the ball (about the ball's
    /// centre), degrees. Default 2.
    #[serde(default = "default_defect_width")]
    pub width_deg: f64,
    /// Depth, m. The drop a ball actually makes is limited by the defect's length and the ball's
    /// curvature. Default 20e-6.
    #[serde(default = "default_defect_depth")]
    pub depth_m: f64,
    /// Default `"rectangular"`.
    #[serde(default)]
    pub profile: DefectProfile,
    /// For `kind = "ball"`: the ball's index, 0-based (ball 0 starts at the bottom).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball: Option<i64>,
}

fn default_defect_width() -> f64 {
    DEFAULT_DEFECT_WIDTH_DEG
}
fn default_defect_depth() -> f64 {
    DEFAULT_DEFECT_DEPTH_M
}
