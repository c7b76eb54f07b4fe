// `!(x > 0.0)` is used on purpose, as in the core: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

//! `ballpass._ballpass`: the native half of the Python package. Each function takes a
//! [`Scenario`] (a scenario file being edited) and returns the JSON text that the command line's
//! `--json` prints for the same subcommand, built by the core's `report` module, so the two front
//! ends give the same keys and the same numbers; `ballpass/__init__.py` turns it into a dict of
//! NumPy arrays. Every computation runs with the GIL released, on a thread of its own while the
//! calling thread watches for Ctrl-C (which cancels it) and reports progress.

use std::path::Path;

use ballpass_core::analysis::AnalysisError as CoreAnalysisError;
use ballpass_core::report::ReportError;
use ballpass_core::scenario::params::{self, ParamKey};
use ballpass_core::scenario::{self as sc, ScenarioError as CoreScenarioError, ScenarioFile};
use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyKeyError, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

mod answers;
mod dataset;
mod lab;
mod signals;
mod watch;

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

pub(crate) fn scenario_err(e: CoreScenarioError) -> PyErr {
    match &e {
        CoreScenarioError::Read { cause, .. } if cause.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        _ => ScenarioError::new_err(e.to_string()),
    }
}

pub(crate) fn report_err(e: ReportError) -> PyErr {
    match e {
        ReportError::Analysis(CoreAnalysisError::Cancelled) => {
            PyKeyboardInterrupt::new_err("cancelled")
        }
        e => AnalysisError::new_err(e.to_string()),
    }
}

pub(crate) fn analysis_err(e: CoreAnalysisError) -> PyErr {
    report_err(ReportError::Analysis(e))
}

pub(crate) fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| AnalysisError::new_err(e.to_string()))
}

/// A bearing case being edited: a scenario file's values, validated when an analysis uses
/// them. `Scenario()` is the default preset (the seed paper's 6203 polymer hybrid).
#[pyclass(module = "ballpass")]
#[derive(Clone)]
pub(crate) struct Scenario {
    pub(crate) file: ScenarioFile,
    pub(crate) origin: String,
}

fn unknown_key(key: &str) -> PyErr {
    PyKeyError::new_err(format!(
        "{key}: not a key of a scenario (`ballpass.keys()` lists the numeric ones; the \
         switches and choices are in docs/scenario.md)"
    ))
}

impl Scenario {
    fn mark_edited(&mut self) {
        self.origin = format!("{} (edited)", self.origin.trim_end_matches(" (edited)"));
    }

    /// The validated scenario, or the validator's message naming every bad key.
    pub(crate) fn checked(&self) -> PyResult<sc::Scenario> {
        sc::Scenario::from_file(self.file.clone(), &self.origin).map_err(scenario_err)
    }

    /// The validated scenario with the model its feasibility check built.
    pub(crate) fn checked_model(&self) -> PyResult<sc::Checked> {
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

    /// The value of a key: a number for a numeric key (`"shaft.mass_kg"`, `"defect.0.depth_m"`;
    /// None for an optional one left out), a bool for a switch (`"operation.axial_freedom"`), a
    /// str for a choice (`"geometry.arrangement"`, `"defect.0.kind"`, `"materials.ball"`).
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(k) = key.parse::<ParamKey>() {
            return Ok(k.get(&self.file).into_pyobject(py)?.into_any());
        }
        match self.file.value_at(key) {
            Some(toml::Value::Boolean(b)) => Ok(b.into_pyobject(py)?.to_owned().into_any()),
            Some(toml::Value::String(t)) => Ok(t.into_pyobject(py)?.into_any()),
            Some(toml::Value::Integer(i)) => Ok(i.into_pyobject(py)?.into_any()),
            Some(toml::Value::Float(x)) => Ok(x.into_pyobject(py)?.into_any()),
            Some(other) => Ok(other.to_string().into_pyobject(py)?.into_any()),
            None => Err(unknown_key(key)),
        }
    }

    /// Sets a key: a number for a numeric key, a bool for a switch, a str for a choice (the
    /// values `--set` takes). Ranges are checked when an analysis validates the scenario; a
    /// value of the wrong type is refused here, naming the key.
    fn __setitem__(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let literal = if value.is_instance_of::<pyo3::types::PyBool>() {
            value.extract::<bool>()?.to_string()
        } else if let Ok(text) = value.extract::<String>() {
            toml::Value::String(text).to_string()
        } else if let Ok(x) = value.extract::<f64>() {
            if let Ok(k) = key.parse::<ParamKey>() {
                k.set(&mut self.file, x).map_err(BallpassError::new_err)?;
                self.mark_edited();
                return Ok(());
            }
            if x.fract() == 0.0 && x.abs() < 9.0e15 {
                format!("{}", x as i64)
            } else {
                format!("{x:?}")
            }
        } else {
            return Err(BallpassError::new_err(format!(
                "{key}: a scenario value is a number, a bool or a str, not {}",
                value.get_type().name()?
            )));
        };
        self.file
            .apply(&format!("{key}={literal}"))
            .map_err(|e| match e.to_string() {
                m if m.contains("unknown field") => unknown_key(key),
                m => BallpassError::new_err(m),
            })?;
        self.mark_edited();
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

/// A shaft speed in the parameter table's range, rpm.
pub(crate) fn check_rpm(name: &str, rpm: f64) -> PyResult<()> {
    let (lo, hi) = params::speed_range_rpm();
    check_range(name, rpm, lo, hi, "rpm")
}

/// `v` finite and in [`lo`, `hi`] `unit`, or the message naming `name`, the value and the range.
pub(crate) fn check_range(name: &str, v: f64, lo: f64, hi: f64, unit: &str) -> PyResult<()> {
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

/// A speed the model's time step resolves (the step checked as the command line checks it),
/// or the message naming `name`.
pub(crate) fn check_step(
    name: &str,
    rpm: f64,
    model: &ballpass_core::physics::BearingModel,
) -> PyResult<()> {
    ballpass_core::physics::feasibility::check_speed(model, rpm).map_err(|e| {
        BallpassError::new_err(format!(
            "{name} = {}: {e} (solver.time_step_s)",
            sc::fmt_num(rpm)
        ))
    })
}

/// A whole number in [`lo`, `hi`], or the message naming `name`.
pub(crate) fn check_count(name: &str, n: usize, lo: usize, hi: usize) -> PyResult<()> {
    if !(lo..=hi).contains(&n) {
        return Err(BallpassError::new_err(format!(
            "{name} = {n}: must be in [{lo}, {hi}]"
        )));
    }
    Ok(())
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
    m.add_function(wrap_pyfunction!(answers::kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(answers::life, m)?)?;
    m.add_function(wrap_pyfunction!(answers::contact, m)?)?;
    m.add_function(wrap_pyfunction!(answers::modal, m)?)?;
    m.add_function(wrap_pyfunction!(answers::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(answers::sweep_speeds, m)?)?;
    m.add_function(wrap_pyfunction!(answers::sweep_points, m)?)?;
    m.add_function(wrap_pyfunction!(answers::sweep_report, m)?)?;
    m.add_function(wrap_pyfunction!(lab::runup, m)?)?;
    m.add_function(wrap_pyfunction!(lab::poincare, m)?)?;
    m.add_function(wrap_pyfunction!(lab::orbit, m)?)?;
    m.add_function(wrap_pyfunction!(lab::continuation, m)?)?;
    m.add_function(wrap_pyfunction!(lab::bifurcation_branches, m)?)?;
    m.add_function(wrap_pyfunction!(lab::map_points, m)?)?;
    m.add_function(wrap_pyfunction!(lab::map_report, m)?)?;
    m.add_function(wrap_pyfunction!(lab::grid_values, m)?)?;
    m.add_function(wrap_pyfunction!(lab::bifurcation_check, m)?)?;
    m.add_function(wrap_pyfunction!(lab::map_check, m)?)?;
    m.add_function(wrap_pyfunction!(signals::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::dataset_prepare, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::dataset_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::dataset_finish, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::dataset_generate, m)?)?;
    m.add_function(wrap_pyfunction!(signals::diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(signals::audio, m)?)?;
    m.add_function(wrap_pyfunction!(key_table, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    Ok(())
}
