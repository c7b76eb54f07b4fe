//! The app's two diagnosis jobs as plain functions, so that the app's thread, the browser's
//! worker and the tests run the same code: a measured record read and compared with the model
//! at its speed, and the model's own sensor signal diagnosed.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

use super::compare::{Comparison, MeasuredInput, STANDARD_GRAVITY_M_S2, compare};
use crate::physics::BearingModel;
use crate::scenario::{Scenario, sensor_rate_violation};

/// A simulated signal's diagnosis and what was diagnosed.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedDiagnosis {
    /// The diagnosis.
    pub diagnosis: super::diagnose::Diagnosis,
    /// What was diagnosed ("6205-2RS steel at 1797 rpm, housing …").
    pub label: String,
}

/// Where a measured record comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RecordSource {
    /// A file on this machine.
    Path(String),
    /// A file's contents (the browser's file dialog): its name and bytes.
    Bytes(String, Vec<u8>),
}

/// Reads the record of `source` and compares it with `model`/`sensor` at the record's speed
/// (`fallback_rpm` when the file has none): what the app's measured-record job runs.
pub fn compare_record(
    source: &RecordSource,
    channel: &str,
    fs_hz: f64,
    fallback_rpm: f64,
    model: &Arc<BearingModel>,
    sensor: &crate::bearing::Sensor,
    cancel: &AtomicBool,
) -> Result<Comparison, String> {
    let channel = (!channel.trim().is_empty()).then_some(channel.trim());
    let (path, mut r, mat) = match source {
        RecordSource::Path(path) => (
            path.as_str(),
            crate::measured::read(Path::new(path), channel, None, None)
                .map_err(|e| e.to_string())?,
            Path::new(path)
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("mat")),
        ),
        RecordSource::Bytes(name, bytes) => (
            name.as_str(),
            crate::measured::parse(bytes, channel).map_err(|e| format!("{name}: {e}"))?,
            bytes.starts_with(b"MATLAB"),
        ),
    };
    let fs = *r.fs_hz.get_or_insert(fs_hz);
    let rpm = r.rpm.unwrap_or(fallback_rpm);
    let (lo, hi) = crate::scenario::params::speed_range_rpm();
    if !(rpm > 0.0 && rpm >= lo && rpm <= hi) {
        return Err(format!(
            "{path}: speed {rpm} rpm: must be in ({lo}, {hi}] rpm"
        ));
    }
    crate::physics::feasibility::check_speed(model, rpm)
        .map_err(|e| format!("{path} at {rpm} rpm: {e} (solver.time_step_s)"))?;
    if let Some(v) = sensor_rate_violation(sensor.sample_rate_hz, model.time_step_s) {
        return Err(v.to_string());
    }
    let freqs = model.kinematics.frequencies(rpm, model.outer_rpm());
    let label = format!("{path}, {}", r.channel);
    compare(
        MeasuredInput {
            samples: &r.samples,
            fs_hz: fs,
            rpm,
            unit_m_s2: if mat { STANDARD_GRAVITY_M_S2 } else { 1.0 },
            unit: if mat { "g" } else { "unit" },
            label: &label,
        },
        model,
        sensor,
        &freqs,
        &super::diagnose::DiagnoseConfig::default(),
        10.0,
        Some(cancel),
    )
    .map_err(|e| format!("{path}: {e}"))
}

/// Length of the simulated record the app diagnoses, s.
pub const SIMULATED_DIAGNOSIS_S: f64 = 5.0;

/// The sensor signal of `scenario` (whose model is `model`) at `rpm`, diagnosed through
/// [`crate::bearing::Sensor::for_diagnosis`]'s chain: what the app's diagnosis job runs and the
/// lessons' test checks.
pub fn diagnose_simulation(
    model: &Arc<BearingModel>,
    scenario: &Scenario,
    rpm: f64,
    cancel: Option<&AtomicBool>,
) -> Result<SimulatedDiagnosis, String> {
    let sensor = &scenario.sensor;
    if let Some(v) = sensor_rate_violation(sensor.sample_rate_hz, model.time_step_s) {
        return Err(v.to_string());
    }
    let (sensor, note) = sensor.for_diagnosis();
    let sig = super::sensor::sensor_signal(model, &sensor, rpm, 0.5, SIMULATED_DIAGNOSIS_S, cancel)
        .map_err(|e| e.to_string())?;
    let freqs = model.kinematics.frequencies(rpm, model.outer_rpm());
    let diagnosis = super::diagnose::diagnose(
        &sig.samples_m_s2,
        sig.fs_hz,
        rpm,
        &freqs,
        &super::diagnose::DiagnoseConfig::default(),
    )
    .map_err(|e| e.to_string())?;
    Ok(SimulatedDiagnosis {
        diagnosis,
        label: super::sensor::simulated_label(
            &scenario.name,
            rpm,
            &sig.describe(),
            note.as_deref(),
            &format!(", {SIMULATED_DIAGNOSIS_S} s"),
        ),
    })
}
