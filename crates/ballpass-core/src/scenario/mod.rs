//! Bearing cases: the TOML scenario format, presets, `--set` overrides and validation.
//!
//! A scenario goes through three forms, as ripgrep treats its arguments:
//! 1. a TOML table (from a preset or a file), edited in place by `--set KEY=VALUE` overrides
//!    ([`overrides`]);
//! 2. [`ScenarioFile`], the plain serde form with units in every key name (what the app edits and
//!    saves);
//! 3. [`Scenario`], validated, with materials resolved: an [`Assembly`] the physics takes and the
//!    operating speed.
//!
//! Every invalid value is reported with its key, its value and the allowed range, all at once,
//! before anything runs ([`ScenarioError::Invalid`]). The ranges live in one table
//! ([`params`]); the physical feasibility checks (static overload, time step) live in
//! [`crate::physics::feasibility`] and are mapped to the keys that set them here.

pub mod file;
pub mod lesson;
pub mod overrides;
pub mod params;
pub mod presets;
mod validate;

use std::path::Path;

use thiserror::Error;

pub use file::{
    ContactFile, DefectFile, GeometryFile, MaterialSpec, MaterialsFile, OperationFile, Reproduces,
    ScenarioFile, ShaftFile, SignalFile, SolverFile,
};
pub use overrides::apply_override;
pub use params::fmt_num;
pub use presets::{DEFAULT_PRESET, PRESETS, preset_text};
pub use validate::{Violation, sensor_rate_violation};

use crate::bearing::{Assembly, MaterialTable};
use crate::physics::BearingModel;
use crate::physics::modal::{BallPassRange, ModalPoint};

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
    #[error("cannot read scenario file {path}: {cause}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        cause: std::io::Error,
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

/// A validated scenario: what the physics, the renderer and the app take.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Display name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The bearing, its shaft and the integration step, SI.
    pub assembly: Assembly,
    /// The operating shaft speed (the app's target speed), rpm.
    pub shaft_speed_rpm: f64,
    /// The published result it reproduces, if it says so (its figures are printed beside the
    /// model's).
    pub reproduces: Option<Reproduces>,
    /// What the sensor sees beyond the shaft (none of it by default).
    pub sensor: crate::bearing::Sensor,
}

/// A scenario validated together with the model its feasibility check built or patched, and that
/// model's static equilibrium with a ball at the bottom: reuse both rather than build again.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The scenario.
    pub scenario: Scenario,
    /// Its model.
    pub model: BearingModel,
    /// The static equilibrium (ball 0 at the bottom) and linearised dynamics there.
    pub equilibrium: ModalPoint,
    /// The natural frequencies' ranges over a ball pass (the feasibility check's scan).
    pub range: BallPassRange,
}

impl Scenario {
    /// Loads a preset by name (case-insensitive), applies overrides, validates.
    pub fn from_preset(name: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let (pname, _) = preset_text(name)?;
        Self::from_file(
            ScenarioFile::from_preset(name, overrides)?,
            &format!("preset {pname}"),
        )
    }

    /// Loads a scenario file, applies overrides, validates.
    pub fn from_path(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        Self::from_file(
            ScenarioFile::from_path(path, overrides)?,
            &path.display().to_string(),
        )
    }

    /// Parses TOML text (`origin` names it in messages), applies overrides, validates.
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        Self::from_file(
            ScenarioFile::from_toml_str(text, origin, overrides)?,
            origin,
        )
    }

    /// Validates the file form (building its model once for the feasibility check).
    pub fn from_file(file: ScenarioFile, origin: &str) -> Result<Self, ScenarioError> {
        Ok(Self::check(&file, origin)?.scenario)
    }

    /// Validates the file form and builds its model; the model and its equilibrium come back
    /// for reuse.
    pub fn check(file: &ScenarioFile, origin: &str) -> Result<Checked, ScenarioError> {
        let scenario = Self::check_fields(file, origin)?;
        let model = BearingModel::new(&scenario.assembly).map_err(|e| ScenarioError::Invalid {
            origin: origin.to_string(),
            violations: vec![validate::model_violation(file, &scenario, &e)],
        })?;
        Self::check_model(scenario, model, origin)
    }

    /// Validates a file that differs from the one `base` was built from only in its shaft values
    /// (mass, damping, loads, gravity) or speed: `base` is patched, nothing is rebuilt.
    pub fn check_shaft_patch(
        file: &ScenarioFile,
        origin: &str,
        base: &BearingModel,
    ) -> Result<Checked, ScenarioError> {
        let scenario = Self::check_fields(file, origin)?;
        let model = base.with_shaft(&scenario.assembly.shaft);
        Self::check_model(scenario, model, origin)
    }

    /// Every field's range and the relations between fields; no physics.
    pub fn check_fields(file: &ScenarioFile, origin: &str) -> Result<Self, ScenarioError> {
        let table = MaterialTable::builtin().map_err(ScenarioError::MaterialTable)?;
        validate::validate_fields(file, &table).map_err(|violations| ScenarioError::Invalid {
            origin: origin.to_string(),
            violations,
        })
    }

    /// The feasibility check of a scenario whose fields are valid, on its model (built from it,
    /// or patched); its errors name the keys that set them.
    pub fn check_model(
        scenario: Scenario,
        model: BearingModel,
        origin: &str,
    ) -> Result<Checked, ScenarioError> {
        let checked = crate::physics::feasibility::check(&model).and_then(|f| {
            crate::physics::feasibility::check_speed(&model, scenario.shaft_speed_rpm).map(|()| f)
        });
        match checked {
            Ok(f) => Ok(Checked {
                scenario,
                model,
                equilibrium: f.equilibrium,
                range: f.range,
            }),
            Err(e) => Err(ScenarioError::Invalid {
                origin: origin.to_string(),
                violations: validate::feasibility_violations(&e, &scenario),
            }),
        }
    }
}

impl ScenarioFile {
    /// A preset's file form (case-insensitive name) with overrides applied, not validated.
    pub fn from_preset(name: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let (pname, text) = preset_text(name)?;
        Self::from_toml_str(text, &format!("preset {pname}"), overrides)
    }

    /// A scenario file's form with overrides applied, not validated.
    pub fn from_path(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|cause| ScenarioError::Read {
            path: path.display().to_string(),
            cause,
        })?;
        Self::from_toml_str(&text, &path.display().to_string(), overrides)
    }

    /// Parses TOML text and applies overrides (`origin` names the text in messages).
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let mut table: toml::Table =
            text.parse::<toml::Table>()
                .map_err(|e| ScenarioError::Syntax {
                    origin: origin.to_string(),
                    message: plain_syntax_message(&e.to_string()),
                })?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        Self::from_table(table, origin)
    }

    /// Deserialises a TOML table, naming the key of any type error or unknown key.
    pub fn from_table(table: toml::Table, origin: &str) -> Result<Self, ScenarioError> {
        let value = toml::Value::Table(table);
        serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." {
                String::new()
            } else {
                dotted_key(&path)
            };
            ScenarioError::Invalid {
                origin: origin.to_string(),
                violations: vec![Violation::new(
                    key,
                    "",
                    plain_type_message(e.inner().message()),
                )],
            }
        })
    }

    /// TOML text of this scenario (what `Save` writes).
    pub fn to_toml_string(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Applies one `KEY=VALUE` override in place, as `--set` does: any key, numbers, booleans
    /// (`operation.axial_freedom=true`) and strings (`geometry.arrangement="back-to-back"`,
    /// `defect.0.kind=inner`). Refused with the key's message (a type error, an unknown key)
    /// and the file left as it was. Ranges are checked when the file is validated.
    pub fn apply(&mut self, spec: &str) -> Result<(), ScenarioError> {
        let mut table = toml::Table::try_from(&*self).map_err(|e| ScenarioError::Override {
            key: spec.split_once('=').map_or(spec, |(k, _)| k).trim().into(),
            message: e.to_string(),
        })?;
        apply_override(&mut table, spec)?;
        *self = Self::from_table(table, "the scenario")?;
        Ok(())
    }

    /// The value at a dotted key (`geometry.arrangement`, `defect.0.kind`, `materials.ball`)
    /// as the file would write it, or the default of a switch the file leaves out
    /// (`operation.axial_freedom`); None for an optional value left out or no such key.
    pub fn value_at(&self, key: &str) -> Option<toml::Value> {
        self.written_at(key).or_else(|| file::left_out_default(key))
    }

    fn written_at(&self, key: &str) -> Option<toml::Value> {
        let mut node = toml::Value::Table(toml::Table::try_from(self).ok()?);
        for part in key.split('.') {
            node = match node {
                toml::Value::Table(mut t) => t.remove(part)?,
                toml::Value::Array(mut a) => {
                    let i: usize = part.parse().ok()?;
                    if i >= a.len() {
                        return None;
                    }
                    a.swap_remove(i)
                }
                _ => return None,
            };
        }
        Some(node)
    }

    /// The default preset's file form.
    pub fn default_preset() -> Result<Self, ScenarioError> {
        Self::from_preset(DEFAULT_PRESET, &[])
    }

    /// What the preset selector shows for this file started from `preset` (the app and
    /// `ballpass render` alike): the preset's name while the file is that preset in every key
    /// but the speed, else "custom" (also for a file not started from a preset).
    pub fn selector_label(&self, preset: Option<&str>) -> String {
        match preset {
            Some(p) if self.matches_preset(p) => p.to_string(),
            _ => "custom".into(),
        }
    }

    /// Whether this file is the preset `name` in every key but the speed.
    pub fn matches_preset(&self, name: &str) -> bool {
        Self::from_preset(name, &[]).is_ok_and(|mut p| {
            p.operation.shaft_speed_rpm = self.operation.shaft_speed_rpm;
            p == *self
        })
    }
}

/// serde's path `defect[0].depth_m` in the one spelling ballpass uses: `defect.0.depth_m`.
fn dotted_key(path: &str) -> String {
    path.replace('[', ".").replace(']', "")
}

/// The TOML parser's message in words a user knows (found by fuzzing: a whole number past
/// 2^64 is reported as "u64 value was too large").
fn plain_syntax_message(msg: &str) -> String {
    msg.replace(
        "u64 value was too large",
        &format!(
            "a whole number too large (at most {}); write a large value as a decimal number, \
             e.g. 1.5e19",
            i64::MAX
        ),
    )
}

/// serde's type-error message in words a user knows: no Rust type names (`f64`, `i64`,
/// `struct GeometryFile`).
fn plain_type_message(msg: &str) -> String {
    let mut m = msg.to_string();
    for (rust, plain) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected i64", "expected a whole number"),
        ("expected u64", "expected a whole number"),
        ("expected usize", "expected a whole number"),
        ("floating point", "number"),
    ] {
        m = m.replace(rust, plain);
    }
    // "expected struct GeometryFile" / "expected struct MaterialProps".
    if let Some(i) = m.find("expected struct ") {
        m.truncate(i);
        m.push_str("expected a table of keys (see `ballpass keys`)");
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The selector (`render --preset 6203-inner-race-fault` showed the default
    /// preset's name): a preset's own file, at any speed, shows its name; an edited key, another
    /// preset's name or a file not from a preset shows "custom".
    #[test]
    fn the_selector_names_the_running_preset() {
        let mut f = ScenarioFile::from_preset("6203-inner-race-fault", &[]).expect("preset");
        assert_eq!(
            f.selector_label(Some("6203-inner-race-fault")),
            "6203-inner-race-fault"
        );
        f.operation.shaft_speed_rpm = 1234.0;
        assert_eq!(
            f.selector_label(Some("6203-inner-race-fault")),
            "6203-inner-race-fault"
        );
        assert_eq!(f.selector_label(Some(DEFAULT_PRESET)), "custom");
        assert_eq!(f.selector_label(None), "custom");
        f.shaft.damping_n_s_per_m += 1.0;
        assert_eq!(f.selector_label(Some("6203-inner-race-fault")), "custom");
    }

    /// `apply` edits any key as `--set` does, and leaves the file as it was when refused;
    /// `value_at` reads back what it wrote.
    #[test]
    fn apply_sets_booleans_and_strings_and_refuses_by_key() {
        let mut f = ScenarioFile::from_preset("7205-b-steel", &[]).expect("preset");
        assert_eq!(
            f.value_at("operation.axial_freedom"),
            Some(toml::Value::Boolean(false))
        );
        assert_eq!(
            f.value_at("geometry.arrangement"),
            Some(toml::Value::String("single".into()))
        );
        f.apply("operation.axial_freedom=true").expect("bool");
        assert!(f.operation.axial_freedom);
        f.apply("geometry.arrangement=\"back-to-back\"")
            .expect("string");
        assert_eq!(
            f.geometry.arrangement,
            crate::bearing::Arrangement::BackToBack
        );
        assert_eq!(
            f.value_at("geometry.arrangement"),
            Some(toml::Value::String("back-to-back".into()))
        );
        f.apply("defect.0.kind=inner").expect("a new defect");
        assert_eq!(
            f.value_at("defect.0.kind"),
            Some(toml::Value::String("inner".into()))
        );
        let before = f.clone();
        let e = f.apply("operation.axial_freedom=3").expect_err("type");
        assert!(e.to_string().contains("operation.axial_freedom"), "{e}");
        let e = f.apply("shaft.no_such_key=1").expect_err("unknown");
        assert!(e.to_string().contains("no_such_key"), "{e}");
        assert_eq!(f, before);
        assert_eq!(f.value_at("shaft.no_such_key"), None);
        assert_eq!(f.value_at("defect.5.kind"), None);
    }

    #[test]
    fn type_errors_name_no_rust_types() {
        assert_eq!(
            plain_type_message("invalid type: string \"abc\", expected f64"),
            "invalid type: string \"abc\", expected a number"
        );
        assert_eq!(
            plain_type_message("invalid type: integer `3`, expected struct GeometryFile"),
            "invalid type: integer `3`, expected a table of keys (see `ballpass keys`)"
        );
        assert_eq!(dotted_key("defect[0].depth_m"), "defect.0.depth_m");
        assert!(!plain_syntax_message("u64 value was too large").contains("u64"));
    }
}
