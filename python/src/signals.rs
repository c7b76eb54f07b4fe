//! Signals as NumPy arrays: `simulate` (the time history, or the sensor signal), `diagnose`
//! (of an array, a file or the simulated sensor) and `audio` (the sound, and its WAV file).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use ballpass_core::analysis::audio::{AudioConfig, AudioSignal, render_audio};
use ballpass_core::analysis::diagnose::{DiagnoseConfig, diagnose as core_diagnose};
use ballpass_core::analysis::sensor::{sensor_signal, simulated_label};
use ballpass_core::analysis::{self as core_analysis, AnalysisError as CoreAnalysisError};
use ballpass_core::measured::{self, MeasuredError};
use ballpass_core::physics::{BearingModel, Simulation};
use ballpass_core::report::{self, DIAGNOSE_PRESET, RecordLabel};
use ballpass_core::scenario::sensor_rate_violation;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::watch::run_watched;
use crate::{
    AnalysisError, BallpassError, Scenario, analysis_err, check_count, check_range, check_rpm,
    check_step, json_text,
};

/// The most numbers `simulate` returns (8 bytes each: 800 MB).
pub const MAX_VALUES: f64 = 1e8;

fn sensor_rate_ok(s: &ballpass_core::scenario::Scenario) -> PyResult<()> {
    match sensor_rate_violation(s.sensor.sample_rate_hz, s.assembly.time_step_s) {
        Some(v) => Err(BallpassError::new_err(v.to_string())),
        None => Ok(()),
    }
}

/// A time history as arrays: time, x, y, ẋ, ẏ, cage angle and the balls' loads.
struct History {
    time_s: Vec<f64>,
    xy: [Vec<f64>; 4],
    cage_rad: Vec<f64>,
    loads_n: Vec<f64>,
}

impl History {
    fn push(&mut self, sim: &Simulation) {
        let st = sim.state();
        self.time_s.push(sim.time_s());
        for (v, x) in self.xy.iter_mut().zip(st) {
            v.push(x);
        }
        self.cage_rad.push(sim.angles().cage_rad);
        self.loads_n
            .extend(sim.ball_contacts().iter().map(|b| b.load_n));
    }
}

/// `ballpass simulate` as arrays: the shaft's motion at `rpm` (the scenario's speed when
/// None) over `duration` s, every `every`-th step, from the centre or the static
/// equilibrium; with `sensor`, the sensor signal (the scenario's `[signal]` chain at
/// signal.sensor_rate_hz, after 0.5 s of settling from the static equilibrium).
#[pyfunction]
#[pyo3(signature = (s, rpm, duration, every, from_equilibrium, sensor))]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    s: &Scenario,
    rpm: Option<f64>,
    duration: f64,
    every: usize,
    from_equilibrium: bool,
    sensor: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let c = s.checked_model()?;
    let rpm = rpm.unwrap_or(c.scenario.shaft_speed_rpm);
    check_rpm("rpm", rpm)?;
    check_range("duration", duration, 0.0, 1000.0, "s")?;
    check_count("every", every, 1, usize::MAX)?;
    let model = Arc::new(c.model);
    check_step("rpm", rpm, &model)?;
    let out = PyDict::new(py);
    if sensor {
        sensor_rate_ok(&c.scenario)?;
        if every != 1 || from_equilibrium {
            return Err(BallpassError::new_err(
                "every and from_equilibrium do not apply to sensor=True (it is sampled at \
                 signal.sensor_rate_hz, from the static equilibrium)",
            ));
        }
        let n = duration * c.scenario.sensor.sample_rate_hz;
        if n > MAX_VALUES {
            return Err(BallpassError::new_err(format!(
                "duration = {duration}: {n:.3e} samples, more than the {MAX_VALUES:.0e} \
                 simulate returns: take a shorter duration"
            )));
        }
        let sig = run_watched(py, None, |_, cancel| {
            sensor_signal(&model, &c.scenario.sensor, rpm, 0.5, duration, Some(cancel))
        })?
        .map_err(analysis_err)?;
        let fs = sig.fs_hz;
        let t: Vec<f64> = (0..sig.samples_m_s2.len()).map(|i| i as f64 / fs).collect();
        out.set_item("rpm", rpm)?;
        out.set_item("fs_hz", fs)?;
        out.set_item("signal", sig.describe())?;
        out.set_item("time_s", t.into_pyarray(py))?;
        out.set_item("acceleration_m_s2", sig.samples_m_s2.into_pyarray(py))?;
        return Ok(out);
    }
    let n = core_analysis::steps_for(duration, model.time_step_s);
    let rows = n / every + 1;
    let z = model.ball_count;
    let values = rows as f64 * (6 + z) as f64;
    if values > MAX_VALUES {
        let every_min = (n as f64 * (6 + z) as f64 / MAX_VALUES).ceil();
        return Err(BallpassError::new_err(format!(
            "duration = {duration}, every = {every}: {values:.3e} numbers, more than the \
             {MAX_VALUES:.0e} simulate returns: take every ≥ {every_min:.0} or a shorter \
             duration"
        )));
    }
    let h = run_watched(py, None, |_, cancel: &AtomicBool| {
        let mut sim = if from_equilibrium {
            core_analysis::start_at_equilibrium(&model, rpm)?
        } else {
            let mut sim = Simulation::new(Arc::clone(&model));
            sim.set_shaft_speed_rpm(rpm);
            sim
        };
        let mut h = History {
            time_s: Vec::with_capacity(rows),
            xy: std::array::from_fn(|_| Vec::with_capacity(rows)),
            cage_rad: Vec::with_capacity(rows),
            loads_n: Vec::with_capacity(rows * z),
        };
        h.push(&sim);
        for i in 0..n {
            if i % 4096 == 0 && cancel.load(Ordering::Relaxed) {
                return Err(CoreAnalysisError::Cancelled);
            }
            sim.step().map_err(CoreAnalysisError::Physics)?;
            if (i + 1) % every == 0 {
                h.push(&sim);
            }
        }
        Ok(h)
    })?
    .map_err(analysis_err)?;
    let rows = h.time_s.len();
    let loads = Array2::from_shape_vec((rows, z), h.loads_n)
        .map_err(|e| AnalysisError::new_err(e.to_string()))?;
    let [x, y, vx, vy] = h.xy;
    out.set_item("rpm", rpm)?;
    out.set_item("time_step_s", model.time_step_s)?;
    out.set_item("time_s", h.time_s.into_pyarray(py))?;
    out.set_item("x_m", x.into_pyarray(py))?;
    out.set_item("y_m", y.into_pyarray(py))?;
    out.set_item("vx_m_s", vx.into_pyarray(py))?;
    out.set_item("vy_m_s", vy.into_pyarray(py))?;
    out.set_item("cage_angle_rad", h.cage_rad.into_pyarray(py))?;
    out.set_item("ball_load_n", loads.into_pyarray(py))?;
    Ok(out)
}

/// What a diagnosis reads.
struct Source {
    label: String,
    samples: Vec<f64>,
    unit: &'static str,
    fs_hz: f64,
    rpm: f64,
    note: Option<String>,
}

fn measured_err(e: MeasuredError) -> PyErr {
    match &e {
        MeasuredError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        _ => BallpassError::new_err(e.to_string()),
    }
}

/// The record at `path` as the command line's `--measured` reads it.
fn file_source(
    path: &str,
    channel: Option<&str>,
    fs: Option<f64>,
    rpm: Option<f64>,
    s: &ballpass_core::scenario::Scenario,
) -> PyResult<Source> {
    let r = measured::read(Path::new(path), channel, fs, rpm).map_err(measured_err)?;
    let Some(fs_hz) = r.fs_hz else {
        return Err(BallpassError::new_err(format!(
            "{path}: the file does not hold its sampling rate: give fs (the CWRU records: \
             fs=12000)"
        )));
    };
    let rpm = r.rpm.unwrap_or(s.shaft_speed_rpm);
    check_rpm("the record's speed (rpm)", rpm)?;
    let mat = Path::new(path)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"));
    Ok(Source {
        label: format!("{path}, {}", r.channel),
        samples: r.samples,
        unit: if mat { "g" } else { "unit" },
        fs_hz,
        rpm,
        note: None,
    })
}

/// `ballpass diagnose --json`: the envelope diagnosis of `samples` (an array sampled at `fs`
/// Hz, the shaft at `rpm`), of the record at `path` (`channel`; rate and speed from the file
/// where it holds them), or else of the scenario's simulated sensor signal (`settle` s, then
/// `record` s). Scenario None: the CWRU bearing (6205-2rs-steel).
#[pyfunction]
#[pyo3(signature = (s, samples, path, channel, fs, rpm, record, settle, band_lo_hz, band_hi_hz, threshold_db, min_kurtosis, slip_tolerance))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn diagnose(
    py: Python<'_>,
    s: Option<&Scenario>,
    samples: Option<PyReadonlyArray1<'_, f64>>,
    path: Option<PathBuf>,
    channel: Option<String>,
    fs: Option<f64>,
    rpm: Option<f64>,
    record: f64,
    settle: f64,
    band_lo_hz: Option<f64>,
    band_hi_hz: Option<f64>,
    threshold_db: f64,
    min_kurtosis: f64,
    slip_tolerance: f64,
) -> PyResult<String> {
    if let Some(f) = fs {
        check_range("fs", f, 100.0, 10e6, "Hz")?;
    }
    if let Some(r) = rpm {
        check_rpm("rpm", r)?;
    }
    check_range("threshold_db", threshold_db, 0.0, 100.0, "dB")?;
    check_range("slip_tolerance", slip_tolerance, 0.0, 0.1, "")?;
    check_range("min_kurtosis", min_kurtosis, -2.0, 1000.0, "")?;
    let band_hz = match (band_lo_hz, band_hi_hz) {
        (Some(lo), Some(hi)) => Some((lo, hi)),
        (None, None) => None,
        _ => {
            return Err(BallpassError::new_err(
                "band_lo_hz and band_hi_hz: give both or neither",
            ));
        }
    };
    let default;
    let s = match s {
        Some(s) => s,
        None => {
            default = Scenario::preset(DIAGNOSE_PRESET)?;
            &default
        }
    };
    let c = s.checked_model()?;
    let sc = &c.scenario;
    let source = match (samples, path) {
        (Some(_), Some(_)) => {
            return Err(BallpassError::new_err(
                "give the signal as an array or as a file's path, not both",
            ));
        }
        (None, Some(p)) => {
            let p = p.to_string_lossy().into_owned();
            file_source(&p, channel.as_deref(), fs, rpm, sc)?
        }
        (Some(a), None) => {
            if channel.is_some() {
                return Err(BallpassError::new_err("channel is for a file's record"));
            }
            let Some(fs_hz) = fs else {
                return Err(BallpassError::new_err(
                    "fs: an array's sampling rate must be given (Hz)",
                ));
            };
            let samples = a.as_array().to_vec();
            Source {
                label: format!("an array of {} samples", samples.len()),
                samples,
                unit: "unit",
                fs_hz,
                rpm: rpm.unwrap_or(sc.shaft_speed_rpm),
                note: None,
            }
        }
        (None, None) => {
            if channel.is_some() || fs.is_some() {
                return Err(BallpassError::new_err(
                    "channel and fs are for a measured record",
                ));
            }
            check_range("record", record, 0.5, 100.0, "s")?;
            check_range("settle", settle, 0.0, 100.0, "s")?;
            let rpm = rpm.unwrap_or(sc.shaft_speed_rpm);
            sensor_rate_ok(sc)?;
            let model = Arc::new(c.model.clone());
            check_step("rpm", rpm, &model)?;
            let (sensor, note) = sc.sensor.for_diagnosis();
            let sig = run_watched(py, None, |_, cancel| {
                sensor_signal(&model, &sensor, rpm, settle, record, Some(cancel))
            })?
            .map_err(analysis_err)?;
            Source {
                label: simulated_label(&sc.name, rpm, &sig.describe(), note.as_deref(), ""),
                note,
                fs_hz: sig.fs_hz,
                samples: sig.samples_m_s2,
                unit: "m/s²",
                rpm,
            }
        }
    };
    let cfg = DiagnoseConfig {
        band_hz,
        threshold_db,
        slip_tolerance,
        min_kurtosis,
        ..Default::default()
    };
    let freqs = c
        .model
        .kinematics
        .frequencies(source.rpm, sc.assembly.outer_race_speed_rpm);
    let d = run_watched(py, None, |_, _| {
        core_diagnose(&source.samples, source.fs_hz, source.rpm, &freqs, &cfg)
    })?
    .map_err(analysis_err)?;
    let label = RecordLabel {
        source: &source.label,
        samples: source.samples.len(),
        unit: source.unit,
        note: source.note.as_deref(),
    };
    let v = report::diagnosis(&d, &label, &sc.name)
        .map_err(|e| AnalysisError::new_err(e.to_string()))?;
    json_text(&v)
}

/// `ballpass audio`: the sound of the bearing, `duration` s at `rate` Hz, of `signal`
/// ("acceleration", "velocity", "displacement") along x (y with `y`), at `rpm` or ramping
/// from `start` to `stop`; samples in [−1, 1], written to `out` as 16-bit WAV when given.
#[pyfunction]
#[pyo3(signature = (s, rpm, start, stop, duration, rate, signal, y, out, progress=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn audio<'py>(
    py: Python<'py>,
    s: &Scenario,
    rpm: Option<f64>,
    start: Option<f64>,
    stop: Option<f64>,
    duration: f64,
    rate: f64,
    signal: &str,
    y: bool,
    out: Option<PathBuf>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    check_range("rate", rate, 8000.0, 192_000.0, "Hz")?;
    check_range("duration", duration, 0.05, 600.0, "s")?;
    let c = s.checked_model()?;
    let (from, to, name) = match (start, stop, rpm) {
        (Some(f), Some(t), None) => {
            check_rpm("start", f)?;
            check_rpm("stop", t)?;
            (f, t, "start/stop")
        }
        (None, None, r) => {
            let r = r.unwrap_or(c.scenario.shaft_speed_rpm);
            check_rpm("rpm", r)?;
            (r, r, "rpm")
        }
        _ => {
            return Err(BallpassError::new_err(
                "give rpm (a steady hum) or start and stop (a run-up), not both",
            ));
        }
    };
    let signal = match signal {
        "acceleration" => AudioSignal::Acceleration,
        "velocity" => AudioSignal::Velocity,
        "displacement" => AudioSignal::Displacement,
        other => {
            return Err(BallpassError::new_err(format!(
                "signal = {other:?}: must be \"acceleration\", \"velocity\" or \"displacement\""
            )));
        }
    };
    let model: Arc<BearingModel> = Arc::new(c.model);
    check_step(name, from.max(to), &model)?;
    let cfg = AudioConfig {
        from_rpm: from,
        to_rpm: to,
        duration_s: duration,
        rate_hz: rate.round(),
        signal,
        y_axis: y,
    };
    let sound = run_watched(py, progress.as_ref(), |p, cancel| {
        render_audio(
            &model,
            &c.scenario.sensor,
            &cfg,
            &|f| p((f * 100.0).round() as usize, 100),
            Some(cancel),
        )
    })?
    .map_err(analysis_err)?;
    if let Some(path) = &out {
        let bytes = ballpass_core::export::wav::encode_i16(cfg.rate_hz, &sound.samples)
            .map_err(|e| AnalysisError::new_err(format!("encoding the WAV: {e}")))?;
        ballpass_core::export::write_atomic(path, &bytes)
            .map_err(|e| PyOSError::new_err(e.to_string()))?;
    }
    let d = PyDict::new(py);
    d.set_item("rate_hz", sound.rate_hz)?;
    d.set_item("full_scale", sound.full_scale)?;
    d.set_item("unit", signal.unit())?;
    d.set_item("signal", signal.name())?;
    d.set_item("axis", if y { "y" } else { "x" })?;
    d.set_item("samples", sound.samples.into_pyarray(py))?;
    Ok(d)
}
