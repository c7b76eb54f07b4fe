//! Bearing cases: the TOML scenario format, presets, `--set` overrides and validation.
//!
//! A scenario goes through three forms, as ripgrep treats its arguments:
//! 1. a TOML table (from a preset or a file), edited in place by `--set KEY=VALUE` overrides;
//! 2. [`ScenarioFile`], the plain serde form with units in every key name (what the app edits and
//!    saves);
//! 3. [`Scenario`], validated, with materials resolved from the table: what the physics takes.
//!
//! Every invalid value is reported with its key, its value and the allowed range, all at once,
//! before anything runs ([`ScenarioError::Invalid`]).

pub mod materials;
mod validate;

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use materials::{Material, MaterialProps, MaterialTable};
pub use validate::Violation;

/// Name of the preset used when neither `--preset` nor `--scenario` is given.
pub const DEFAULT_PRESET: &str = "6203-polymer-hybrid";

/// The presets shipped in `assets/presets/`, embedded at compile time: (name, TOML text).
pub const PRESETS: &[(&str, &str)] = &[
    (
        "6203-polymer-hybrid",
        include_str!("../../assets/presets/6203-polymer-hybrid.toml"),
    ),
    (
        "6203-glass-balls",
        include_str!("../../assets/presets/6203-glass-balls.toml"),
    ),
    (
        "6203-all-polymer",
        include_str!("../../assets/presets/6203-all-polymer.toml"),
    ),
    (
        "6203-heavy-load",
        include_str!("../../assets/presets/6203-heavy-load.toml"),
    ),
    (
        "6203-outer-race-fault",
        include_str!("../../assets/presets/6203-outer-race-fault.toml"),
    ),
    (
        "6203-inner-race-fault",
        include_str!("../../assets/presets/6203-inner-race-fault.toml"),
    ),
    (
        "6203-ball-fault",
        include_str!("../../assets/presets/6203-ball-fault.toml"),
    ),
    (
        "6201-polymer-hybrid",
        include_str!("../../assets/presets/6201-polymer-hybrid.toml"),
    ),
    (
        "6205-polymer-hybrid",
        include_str!("../../assets/presets/6205-polymer-hybrid.toml"),
    ),
];

/// Errors in reading or validating a scenario. All of them are the user's input, so the binary
/// exits with code 2 for every variant.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// `--preset NAME` names no preset.
    #[error("unknown preset `{name}`; the presets are: {available}")]
    UnknownPreset {
        /// What was asked for.
        name: String,
        /// Comma-separated list of the shipped presets.
        available: String,
    },
    /// The scenario file could not be read.
    #[error("cannot read scenario file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not valid TOML.
    #[error("{origin} is not valid TOML: {message}")]
    Syntax {
        /// Which file or preset.
        origin: String,
        /// The TOML parser's message (with line and column).
        message: String,
    },
    /// A `--set KEY=VALUE` override that cannot be applied.
    #[error("--set {key}: {message}")]
    Override {
        /// The key as typed.
        key: String,
        /// Why it cannot be applied.
        message: String,
    },
    /// One or more values are out of range, of the wrong type, or unknown.
    #[error("{origin}: invalid scenario:\n{}", format_violations(.violations))]
    Invalid {
        /// Which file or preset.
        origin: String,
        /// Every problem found, each naming its key, value and allowed range.
        violations: Vec<Violation>,
    },
    /// The material table itself failed to parse (a build defect; tested).
    #[error("the built-in material table is invalid: {0}")]
    MaterialTable(String),
}

fn format_violations(v: &[Violation]) -> String {
    v.iter()
        .map(|v| format!("  - {v}"))
        .collect::<Vec<_>>()
        .join("\n")
}

// ---------------------------------------------------------------------------------------------
// The file form
// ---------------------------------------------------------------------------------------------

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
    /// Localised defects (`[[defect]]` tables). Default: none (a healthy bearing).
    #[serde(default, rename = "defect", skip_serializing_if = "Vec::is_empty")]
    pub defects: Vec<DefectFile>,
}

/// `[geometry]`: sizes in metres, angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    /// Ball diameter D, m.
    pub ball_diameter_m: f64,
    /// Pitch diameter d_m, m (for Table 1, (23.58 + 28.41)/2 mm: physics.md §2).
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
    /// Inner ring bore, m (drawing only).
    pub bore_diameter_m: f64,
    /// Outer ring outside diameter, m (drawing only).
    pub outside_diameter_m: f64,
    /// Ring width, m (drawing only).
    pub width_m: f64,
    /// Optional inner raceway diameter d_i, m. Normally derived (d_m − D − c_r); when given it
    /// must agree with the other dimensions (this is how the literal Table 1 is caught).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_raceway_diameter_m: Option<f64>,
    /// Optional outer raceway diameter d_o, m; normally derived (d_m + D + c_r).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_raceway_diameter_m: Option<f64>,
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
    /// Gravitational acceleration along +x, m/s². Default 9.81.
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
}

fn default_damping() -> f64 {
    30.0
}
fn default_gravity() -> f64 {
    9.81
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
}

fn default_speed() -> f64 {
    3050.0
}

impl Default for OperationFile {
    fn default() -> Self {
        Self {
            shaft_speed_rpm: default_speed(),
            outer_race_speed_rpm: 0.0,
        }
    }
}

/// The contact law used in the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModelKind {
    /// Harris' elliptical Hertz contact, Q = K δ^{3/2} (the paper's simulations).
    #[default]
    Hertz,
    /// Jackson & Green (2005) elasto-plastic loading law (physics.md §4).
    JacksonGreen,
    /// Kogut & Etsion (2002) elasto-plastic loading law (physics.md §4).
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
    1e-5
}

impl Default for SolverFile {
    fn default() -> Self {
        Self {
            time_step_s: default_dt(),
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
    2.0
}
fn default_defect_depth() -> f64 {
    20e-6
}

// ---------------------------------------------------------------------------------------------
// The validated form
// ---------------------------------------------------------------------------------------------

/// Validated geometry, SI units (angles in radians).
#[derive(Debug, Clone, PartialEq)]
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
}

impl Geometry {
    /// Inner raceway (groove bottom) diameter d_i = d_m − D − c_r, m (physics.md §2).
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

/// A validated localised defect, SI units.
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

/// A validated scenario: what the physics, the renderer and the app take.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Display name.
    pub name: String,
    /// Geometry, SI.
    pub geometry: Geometry,
    /// Materials, resolved.
    pub materials: MaterialSet,
    /// Shaft mass, kg.
    pub mass_kg: f64,
    /// Viscous damping, N·s/m.
    pub damping_n_s_per_m: f64,
    /// P_x, N (+x = down, the gravity direction).
    pub load_x_n: f64,
    /// P_y, N.
    pub load_y_n: f64,
    /// Gravity along +x, m/s².
    pub gravity_m_s2: f64,
    /// Shaft speed, rpm.
    pub shaft_speed_rpm: f64,
    /// Outer race speed, rpm.
    pub outer_race_speed_rpm: f64,
    /// Contact law.
    pub contact_model: ContactModelKind,
    /// RK4 step, s.
    pub time_step_s: f64,
    /// Localised defects.
    pub defects: Vec<Defect>,
    /// The file form this was validated from (what the app saves).
    pub file: ScenarioFile,
}

impl Scenario {
    /// Total static force along +x on the shaft, M g + P_x, N.
    pub fn force_x_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2 + self.load_x_n
    }

    /// Loads a preset by name (case-insensitive), applies overrides, validates.
    pub fn from_preset(name: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let (pname, text) = preset_text(name)?;
        Self::from_toml_str(text, &format!("preset {pname}"), overrides)
    }

    /// Loads a scenario file, applies overrides, validates.
    pub fn from_path(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string(), overrides)
    }

    /// Parses TOML text (`origin` names it in messages), applies overrides, validates.
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let mut table: toml::Table =
            text.parse::<toml::Table>()
                .map_err(|e| ScenarioError::Syntax {
                    origin: origin.to_string(),
                    message: e.to_string(),
                })?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        let file = ScenarioFile::from_table(table, origin)?;
        Self::from_file(file, origin)
    }

    /// Validates the file form.
    pub fn from_file(file: ScenarioFile, origin: &str) -> Result<Self, ScenarioError> {
        let table = MaterialTable::builtin().map_err(ScenarioError::MaterialTable)?;
        validate::validate(file, &table).map_err(|violations| ScenarioError::Invalid {
            origin: origin.to_string(),
            violations,
        })
    }
}

impl ScenarioFile {
    /// Deserialises a TOML table, naming the key of any type error or unknown key.
    pub fn from_table(table: toml::Table, origin: &str) -> Result<Self, ScenarioError> {
        let value = toml::Value::Table(table);
        serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." { String::new() } else { path };
            ScenarioError::Invalid {
                origin: origin.to_string(),
                violations: vec![Violation::new(key, "", e.inner().message().to_string())],
            }
        })
    }

    /// TOML text of this scenario (what `Save` writes).
    pub fn to_toml_string(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// The default preset's file form.
    pub fn default_preset() -> Result<Self, ScenarioError> {
        Ok(Scenario::from_preset(DEFAULT_PRESET, &[])?.file)
    }
}

/// Looks up a preset's TOML text by name (case-insensitive).
pub fn preset_text(name: &str) -> Result<(&'static str, &'static str), ScenarioError> {
    PRESETS
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name.trim()))
        .copied()
        .ok_or_else(|| ScenarioError::UnknownPreset {
            name: name.to_string(),
            available: PRESETS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Parses the value of `--set KEY=VALUE`: a TOML value if it parses as one (number, boolean,
/// quoted string, inline table), else the bare text as a string (`materials.ball=Si3N4`).
fn parse_override_value(text: &str) -> toml::Value {
    let text = text.trim();
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// Applies one `KEY=VALUE` override to a scenario table. Dotted keys name tables
/// (`geometry.radial_clearance_m`); a number names an element of an array of tables
/// (`defect.0.depth_m`, where index = length appends a new defect).
pub fn apply_override(table: &mut toml::Table, spec: &str) -> Result<(), ScenarioError> {
    let Some((key, value)) = spec.split_once('=') else {
        return Err(ScenarioError::Override {
            key: spec.to_string(),
            message: "expected KEY=VALUE, e.g. --set geometry.radial_clearance_m=5e-6".into(),
        });
    };
    let key = key.trim();
    let err = |message: String| ScenarioError::Override {
        key: key.to_string(),
        message,
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err("empty key segment".into()));
    }
    let value = parse_override_value(value);
    set_path(table, &parts, value).map_err(err)
}

fn set_path(table: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let (head, rest) = match parts.split_first() {
        Some(x) => x,
        None => return Err("empty key".into()),
    };
    if rest.is_empty() {
        table.insert((*head).to_string(), value);
        return Ok(());
    }
    let next_is_index = rest[0].parse::<usize>().is_ok();
    let child = table.entry((*head).to_string()).or_insert_with(|| {
        if next_is_index {
            toml::Value::Array(Vec::new())
        } else {
            toml::Value::Table(toml::Table::new())
        }
    });
    set_in_value(child, head, rest, value)
}

fn set_in_value(
    node: &mut toml::Value,
    name: &str,
    parts: &[&str],
    value: toml::Value,
) -> Result<(), String> {
    match node {
        toml::Value::Table(t) => set_path(t, parts, value),
        toml::Value::Array(a) => {
            let idx: usize = parts[0].parse().map_err(|_| {
                format!(
                    "`{name}` is an array: the next segment must be an index, not `{}`",
                    parts[0]
                )
            })?;
            if idx > a.len() {
                return Err(format!(
                    "index {idx} is past the end of `{name}` ({} entries; use {} to add one)",
                    a.len(),
                    a.len()
                ));
            }
            if idx == a.len() {
                a.push(toml::Value::Table(toml::Table::new()));
            }
            if parts.len() == 1 {
                a[idx] = value;
                return Ok(());
            }
            set_in_value(&mut a[idx], parts[0], &parts[1..], value)
        }
        other => Err(format!("`{name}` is a {}, not a table", other.type_str())),
    }
}
