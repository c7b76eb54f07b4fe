// `!(x > 0.0)` is used on purpose, as in the core: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

//! `ballpass._ballpass`: the native half of the Python package. Each function takes a
//! [`Scenario`] (a scenario file being edited) and returns the JSON text that the command line's
//! `--json` prints for the same subcommand, built by the core's `report` module, so the two front
//! ends give the same keys and the same numbers; `ballpass/__init__.py` turns it into a dict of
//! NumPy arrays. Every computation runs with the GIL released, on a thread of its own while the
//! calling thread watches for Ctrl-C (which cancels it) and reports progress.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use ballpass_core::analysis::sweep::{SweepConfig, SweepResult, default_threads, run_sweep};
use ballpass_core::analysis::{AnalysisError as CoreAnalysisError, spectrum::SpeedSpectrum};
use ballpass_core::report::{self, ReportError};
use ballpass_core::scenario::params::{self, ParamKey};
use ballpass_core::scenario::{self as sc, ScenarioError as CoreScenarioError, ScenarioFile};
use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyKeyError, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

create_exception!(
    ballpass,
    BallpassError,
    PyValueError,
    "An input ballpass refuses: the message names the key or argument, its value and the \
     allowed range."
);
create_exception!(
    ballpass,
    ScenarioError,
    BallpassError,
    "A scenario that cannot be read or is invalid (every problem listed, each naming its key)."
);
create_exception!(
    ballpass,
    AnalysisError,
    BallpassError,
    "An analysis that cannot run with these arguments, or a model that diverged."
);

fn scenario_err(e: CoreScenarioError) -> PyErr {
    match &e {
        CoreScenarioError::Read { cause, .. } if cause.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        _ => ScenarioError::new_err(e.to_string()),
    }
}

fn report_err(e: ReportError) -> PyErr {
    match e {
        ReportError::Analysis(CoreAnalysisError::Cancelled) => {
            PyKeyboardInterrupt::new_err("cancelled")
        }
        e => AnalysisError::new_err(e.to_string()),
    }
}

fn analysis_err(e: CoreAnalysisError) -> PyErr {
    report_err(ReportError::Analysis(e))
}

fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| AnalysisError::new_err(e.to_string()))
}

/// A bearing case being edited: a scenario file's values, validated when an analysis uses
/// them. `Scenario()` is the default preset (the seed paper's 6203 polymer hybrid).
#[pyclass(module = "ballpass")]
#[derive(Clone)]
struct Scenario {
    file: ScenarioFile,
    origin: String,
}

impl Scenario {
    /// The validated scenario, or the validator's message naming every bad key.
    fn checked(&self) -> PyResult<sc::Scenario> {
        sc::Scenario::from_file(self.file.clone(), &self.origin).map_err(scenario_err)
    }

    /// The validated scenario with the model its feasibility check built.
    fn checked_model(&self) -> PyResult<sc::Checked> {
        sc::Scenario::check(&self.file, &self.origin).map_err(scenario_err)
    }
}

#[pymethods]
impl Scenario {
    #[new]
    fn new() -> PyResult<Self> {
        Self::preset(sc::DEFAULT_PRESET)
    }

    /// The shipped preset `name` (`ballpass.presets()` lists them).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Ok(Self {
            file: ScenarioFile::from_preset(name, &[]).map_err(scenario_err)?,
            origin: format!("preset {name}"),
        })
    }

    /// A scenario from a TOML file's path, or from TOML text (anything with a newline or `=`).
    #[staticmethod]
    fn from_toml(path_or_text: &str) -> PyResult<Self> {
        let text_given = path_or_text.contains('\n') || path_or_text.contains('=');
        let file = if text_given {
            ScenarioFile::from_toml_str(path_or_text, "the TOML text", &[])
        } else {
            ScenarioFile::from_path(Path::new(path_or_text), &[])
        }
        .map_err(scenario_err)?;
        Ok(Self {
            file,
            origin: if text_given {
                "the TOML text".into()
            } else {
                path_or_text.into()
            },
        })
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.file.name.clone()
    }

    /// The value of a numeric key (`"shaft.mass_kg"`, `"defect.0.depth_m"`); None for an
    /// optional key left out.
    fn __getitem__(&self, key: &str) -> PyResult<Option<f64>> {
        let k: ParamKey = key.parse().map_err(PyKeyError::new_err)?;
        Ok(k.get(&self.file))
    }

    /// Sets a numeric key; its range is checked when an analysis validates the scenario.
    fn __setitem__(&mut self, key: &str, value: f64) -> PyResult<()> {
        let k: ParamKey = key.parse().map_err(PyKeyError::new_err)?;
        k.set(&mut self.file, value)
            .map_err(BallpassError::new_err)?;
        self.origin = format!("{} (edited)", self.origin.trim_end_matches(" (edited)"));
        Ok(())
    }

    /// The numeric keys of a scenario, in file order.
    fn keys(&self) -> Vec<&'static str> {
        params::Key::ALL.iter().map(|k| k.name()).collect()
    }

    /// The scenario as TOML text (what `Scenario.from_toml` reads back).
    fn to_toml(&self) -> PyResult<String> {
        self.file
            .to_toml_string()
            .map_err(|e| BallpassError::new_err(e.to_string()))
    }

    /// Checks every key and the physics (loads, step) as an analysis would; raises
    /// `ScenarioError` naming each problem.
    fn validate(&self) -> PyResult<()> {
        self.checked().map(|_| ())
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.file.name)
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Pickling (Dask sends scenarios to its workers): the TOML text.
    fn __getstate__(&self) -> PyResult<(String, String)> {
        Ok((self.to_toml()?, self.origin.clone()))
    }

    fn __setstate__(&mut self, state: (String, String)) -> PyResult<()> {
        self.file = ScenarioFile::from_toml_str(&state.0, &state.1, &[]).map_err(scenario_err)?;
        self.origin = state.1;
        Ok(())
    }
}

/// Runs `job` off the GIL on a thread of its own; meanwhile this thread checks for Ctrl-C
/// every 50 ms and calls `progress(done, total)` when the count moves (and once at the end).
/// Ctrl-C, or an exception from `progress`, sets the job's cancel flag and is raised once the
/// job has stopped.
fn run_watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    job: impl FnOnce(&(dyn Fn(usize, usize) + Sync), &AtomicBool) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let total = AtomicUsize::new(0);
    let report = |d: usize, t: usize| {
        done.store(d, Ordering::Relaxed);
        total.store(t, Ordering::Relaxed);
    };
    let ended = (std::sync::Mutex::new(false), std::sync::Condvar::new());
    std::thread::scope(|scope| {
        let handle = scope.spawn(|| {
            let r = job(&report, &cancel);
            if let Ok(mut e) = ended.0.lock() {
                *e = true;
            }
            ended.1.notify_all();
            r
        });
        // Stops the job (its cancel flag) and waits for it with the GIL released.
        let stop = |e: PyErr| {
            cancel.store(true, Ordering::Relaxed);
            py.detach(|| {
                while !handle.is_finished() {
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
            Err(e)
        };
        let mut shown = (usize::MAX, 0);
        let show = |shown: &mut (usize, usize)| -> PyResult<()> {
            let now = (done.load(Ordering::Relaxed), total.load(Ordering::Relaxed));
            match progress {
                Some(cb) if now != *shown && now.1 > 0 => {
                    *shown = now;
                    cb.call1(now).map(|_| ())
                }
                _ => Ok(()),
            }
        };
        loop {
            // Woken at once when the job ends, else every 50 ms for Ctrl-C and progress.
            let over = py.detach(|| match ended.0.lock() {
                Ok(g) => ended
                    .1
                    .wait_timeout_while(g, Duration::from_millis(50), |e| !*e)
                    .map_or(true, |(g, _)| *g),
                Err(_) => true,
            });
            if over || handle.is_finished() {
                break;
            }
            if let Err(e) = py.check_signals().and_then(|()| show(&mut shown)) {
                return stop(e);
            }
        }
        show(&mut shown)?;
        handle
            .join()
            .map_err(|_| AnalysisError::new_err("the computation stopped unexpectedly"))
    })
}

/// `ballpass kinematics --json`: the shaft, cage, ball-pass and defect frequencies at `rpm`
/// (the scenario's speed when None).
#[pyfunction]
#[pyo3(signature = (s, rpm=None))]
fn kinematics(s: &Scenario, rpm: Option<f64>) -> PyResult<String> {
    let checked = s.checked()?;
    let rpm = rpm.unwrap_or(checked.shaft_speed_rpm);
    check_rpm("rpm", rpm)?;
    json_text(&report::kinematics(&checked, rpm))
}

/// `ballpass contact --json`: both Hertz contacts at ball load `load_n` (the most loaded
/// ball's at static equilibrium when None).
#[pyfunction]
#[pyo3(signature = (s, load_n=None))]
fn contact(py: Python<'_>, s: &Scenario, load_n: Option<f64>) -> PyResult<String> {
    if let Some(q) = load_n
        && !(q.is_finite() && (0.0..=1e6).contains(&q))
    {
        return Err(BallpassError::new_err(format!(
            "load_n = {}: must be in [0, 1e6] N",
            sc::fmt_num(q)
        )));
    }
    let c = s.checked_model()?;
    let v = py.detach(|| -> Result<_, ReportError> {
        let q = report::contact_load_n(&c.model, load_n)?;
        Ok(report::contact(&c.scenario, &c.model, q))
    });
    json_text(&v.map_err(report_err)?)
}

/// `ballpass modal --json`: the static equilibrium, natural frequencies and modes, their range
/// over a ball pass and the free vibration.
#[pyfunction]
fn modal(py: Python<'_>, s: &Scenario) -> PyResult<String> {
    let checked = s.checked()?;
    let v = run_watched(py, None, |_, _| {
        report::Modal::of(&checked).map(|m| report::modal(&checked, &m))
    })?;
    json_text(&v.map_err(report_err)?)
}

/// A shaft speed in the parameter table's range, rpm.
fn check_rpm(name: &str, rpm: f64) -> PyResult<()> {
    let (lo, hi) = params::speed_range_rpm();
    check_range(name, rpm, lo, hi, "rpm")
}

/// `v` finite and in [`lo`, `hi`] `unit`, or the message naming `name`, the value and the range.
fn check_range(name: &str, v: f64, lo: f64, hi: f64, unit: &str) -> PyResult<()> {
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(BallpassError::new_err(format!(
            "{name} = {}: must be in [{}, {}] {unit}",
            sc::fmt_num(v),
            sc::fmt_num(lo),
            sc::fmt_num(hi)
        )));
    }
    Ok(())
}

/// The speeds of a sweep from `start` to `stop` every `step` rpm (both ends included), as the
/// command line's `--from/--to/--step` make them.
#[pyfunction]
fn sweep_speeds(start: f64, stop: f64, step: f64) -> PyResult<Vec<f64>> {
    check_rpm("start", start)?;
    check_rpm("stop", stop)?;
    SweepConfig::speeds(start, stop, step).map_err(|e| BallpassError::new_err(e.to_string()))
}

/// The points of a sweep's `speeds_rpm`, each from rest (settle `settle` s, record `record`
/// s, spectra up to `max_freq_hz`, on `threads` threads), as JSON: the speeds, BPFs and
/// amplitudes at the BPF that `sweep_report` turns into the answer, the spectra left out. The
/// arguments are checked as the command line checks its flags. All of a sweep here, or one
/// chunk on a Dask worker: the points do not depend on how the speeds are chunked.
#[pyfunction]
#[pyo3(signature = (s, speeds_rpm, settle, record, max_freq_hz, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn sweep_points(
    py: Python<'_>,
    s: &Scenario,
    speeds_rpm: Vec<f64>,
    settle: f64,
    record: f64,
    max_freq_hz: f64,
    threads: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    check_range("settle", settle, 0.0, 1000.0, "s")?;
    check_range("record", record, 0.01, 1000.0, "s")?;
    check_range("max_freq_hz", max_freq_hz, 1.0, 1e6, "Hz")?;
    let threads = threads.unwrap_or_else(default_threads);
    if threads == 0 || threads > 1024 {
        return Err(BallpassError::new_err(format!(
            "threads = {threads}: must be in [1, 1024]"
        )));
    }
    for &rpm in &speeds_rpm {
        check_rpm("speeds_rpm", rpm)?;
    }
    let model = std::sync::Arc::new(s.checked_model()?.model);
    let top = speeds_rpm.iter().copied().fold(0.0, f64::max);
    ballpass_core::physics::feasibility::check_speed(&model, top)
        .map_err(|e| BallpassError::new_err(format!("stop = {}: {e}", sc::fmt_num(top))))?;
    let cfg = SweepConfig {
        speeds_rpm,
        settle_s: settle,
        record_s: record,
        max_freq_hz,
        threads,
    };
    let mut r = run_watched(py, progress.as_ref(), |p, c| run_sweep(&model, &cfg, p, c))?
        .map_err(analysis_err)?;
    // What the answer is made of travels back; the spectra themselves (two thousand numbers
    // a speed, which the answer does not hold) are dropped here, on the worker.
    for p in &mut r.points {
        p.x_m = Vec::new();
        p.y_m = Vec::new();
    }
    serde_json::to_string(&r.points).map_err(|e| AnalysisError::new_err(e.to_string()))
}

/// `ballpass sweep --json` of the points of one or more chunks (JSON lists, in speed order):
/// the speeds, BPFs, amplitudes at the BPF and the resonance speeds.
#[pyfunction]
fn sweep_report(s: &Scenario, chunks: Vec<String>) -> PyResult<String> {
    let mut points: Vec<SpeedSpectrum> = Vec::new();
    for c in &chunks {
        let part: Vec<SpeedSpectrum> =
            serde_json::from_str(c).map_err(|e| AnalysisError::new_err(e.to_string()))?;
        points.extend(part);
    }
    let mut v = report::sweep(&SweepResult::from_points(points));
    v["scenario"] = serde_json::json!(s.file.name);
    json_text(&v)
}

/// `ballpass spectrum --json` at `rpm`: the x and y amplitude spectra of the displacement
/// after `settle` s, over `record` s, up to `max_freq_hz`, with the amplitude at the BPF; with
/// `envelope`, the spectra of the acceleration's envelope in [`band_lo_hz`, `band_hi_hz`] and
/// its amplitudes at the fault frequencies.
#[pyfunction]
#[pyo3(signature = (s, rpm, settle, record, max_freq_hz, envelope, band_lo_hz, band_hi_hz))]
#[allow(clippy::too_many_arguments)]
fn spectrum(
    py: Python<'_>,
    s: &Scenario,
    rpm: f64,
    settle: f64,
    record: f64,
    max_freq_hz: f64,
    envelope: bool,
    band_lo_hz: f64,
    band_hi_hz: f64,
) -> PyResult<String> {
    check_rpm("rpm", rpm)?;
    check_range("settle", settle, 0.0, 1000.0, "s")?;
    check_range("record", record, 0.01, 1000.0, "s")?;
    check_range("max_freq_hz", max_freq_hz, 1.0, 1e6, "Hz")?;
    let c = s.checked_model()?;
    let model = std::sync::Arc::new(c.model);
    ballpass_core::physics::feasibility::check_speed(&model, rpm)
        .map_err(|e| BallpassError::new_err(format!("rpm = {}: {e}", sc::fmt_num(rpm))))?;
    let band = if envelope {
        let nyquist = 0.5 / model.time_step_s;
        check_range(
            "band_lo_hz",
            band_lo_hz,
            0.0,
            nyquist,
            "Hz (below the Nyquist frequency 1/(2 dt))",
        )?;
        check_range(
            "band_hi_hz",
            band_hi_hz,
            band_lo_hz,
            nyquist,
            "Hz (between band_lo_hz and the Nyquist frequency 1/(2 dt))",
        )?;
        if !(band_hi_hz > band_lo_hz) {
            return Err(BallpassError::new_err(format!(
                "band_hi_hz = {}: must be above band_lo_hz = {} (a band of zero width holds no \
                 signal)",
                sc::fmt_num(band_hi_hz),
                sc::fmt_num(band_lo_hz)
            )));
        }
        Some((band_lo_hz, band_hi_hz))
    } else {
        None
    };
    let outer = c.scenario.assembly.outer_race_speed_rpm;
    let v = run_watched(py, None, |_, _| {
        report::Spectrum::of(&model, outer, rpm, (settle, record), max_freq_hz, band)
            .map(|sp| report::spectrum(&sp))
    })?;
    json_text(&v.map_err(report_err)?)
}

/// The numeric keys of a scenario, a defect and an inline material: key, unit, default (None:
/// required or optional), allowed range and what it means.
#[pyfunction]
fn key_table() -> Vec<(String, &'static str, Option<f64>, String, &'static str)> {
    let mut out = Vec::new();
    for p in params::SCENARIO {
        out.push((p.key.to_string(), p.unit, p.default, p.range_doc(), p.tip));
    }
    for p in params::DEFECT {
        out.push((
            format!("defect.N.{}", p.key),
            p.unit,
            p.default,
            p.range_doc(),
            p.tip,
        ));
    }
    out
}

/// The shipped presets' names.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    sc::PRESETS.iter().map(|(name, _)| *name).collect()
}

/// The native module.
#[pymodule]
fn _ballpass(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BallpassError", m.py().get_type::<BallpassError>())?;
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("AnalysisError", m.py().get_type::<AnalysisError>())?;
    m.add_class::<Scenario>()?;
    m.add_function(wrap_pyfunction!(kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(contact, m)?)?;
    m.add_function(wrap_pyfunction!(modal, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_speeds, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_points, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_report, m)?)?;
    m.add_function(wrap_pyfunction!(key_table, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    Ok(())
}
