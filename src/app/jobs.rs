//! What the app's long jobs compute, as plain data: the full sweep, the bifurcation diagram,
//! the simulated diagnosis and the measured record's comparison ([`Job`]), their results
//! ([`JobOutput`]) and the one function that runs any of them ([`run_job`]), the same natively
//! and in the browser's Web Worker, which receives a [`JobSpec`] as JSON. Where a job runs is
//! [`super::background`]'s and [`super::platform`]'s.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

use crate::analysis::AnalysisError;
use crate::analysis::lab::Branch;
use crate::analysis::sweep::{SweepConfig, SweepResult};
use crate::physics::BearingModel;
use crate::scenario::Scenario;
use crate::scenario::params::{Key, ParamKey};
use crate::ui::SweepMode;

/// A full sweep's runs with their labels ("each from rest", "continued up", …).
pub type SweepRuns = Vec<(String, SweepResult)>;

/// What a background job computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Job {
    /// A full sweep over `speeds_rpm` (settle `settle_s`, record `record_s`, spectra up to
    /// `max_freq_hz`), started as `mode` says.
    Sweep {
        /// The speeds, rpm.
        speeds_rpm: Vec<f64>,
        /// Settling time per speed, s.
        settle_s: f64,
        /// Recorded time per speed, s.
        record_s: f64,
        /// The spectra's upper frequency, Hz.
        max_freq_hz: f64,
        /// Each from rest, continued up, down, or both.
        mode: SweepMode,
    },
    /// A measured record read and compared with the running scenario at its speed.
    Measured {
        /// The file, or its bytes.
        source: crate::analysis::jobs::RecordSource,
        /// The channel (empty: the file's default).
        channel: String,
        /// The sampling rate where the file has none, Hz.
        fs_hz: f64,
        /// The speed where the file has none, rpm.
        fallback_rpm: f64,
    },
    /// The diagnosis of the running scenario's simulated sensor signal at `rpm`.
    Diagnosis {
        /// Shaft speed, rpm.
        rpm: f64,
    },
    /// A bifurcation diagram against `param` from `from` to `to` in `steps` values, both
    /// directions.
    Bifurcation {
        /// The numeric scenario key varied ([`Key::ShaftSpeedRpm`]: the speed).
        param: Key,
        /// Lowest value, in the key's unit.
        from: f64,
        /// Highest value.
        to: f64,
        /// Number of values.
        steps: usize,
        /// For a key other than the speed: the running scenario as TOML, each value's model
        /// built from it with the key set, run at `rpm`.
        file_toml: Option<String>,
        /// The speed of a diagram against another key, rpm.
        rpm: f64,
    },
    /// The branch of period-`period` orbits followed through `param` from `from` to `to`
    /// (pseudo-arclength, [`CONTINUATION_POINTS`] at most), switched onto the period-doubled
    /// branch at each period doubling.
    Continuation {
        /// The numeric scenario key followed.
        param: Key,
        /// Where it starts, in the key's unit.
        from: f64,
        /// Where it stops.
        to: f64,
        /// Periods of the excitation in the period.
        period: usize,
        /// For a key other than the speed: the running scenario as TOML.
        file_toml: Option<String>,
        /// The speed of a branch through another key, rpm.
        rpm: f64,
    },
}

/// Points at most of a branch the app follows (and of each switched one).
pub const CONTINUATION_POINTS: usize = 200;

pub use crate::analysis::orbit::ContinuedBranches;

/// A job and the bearing it runs on, as sent to a Web Worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobSpec {
    /// The running scenario as TOML (the worker builds the same model from it).
    pub scenario_toml: String,
    /// The job.
    pub job: Job,
}

/// A job's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum JobOutput {
    /// A full sweep's runs.
    Sweep(SweepRuns),
    /// A bifurcation diagram's branches.
    Bifurcation(Vec<Branch>),
    /// A continued branch and its switched ones.
    Continuation(Box<ContinuedBranches>),
    /// A measured record's comparison, the two envelope spectra apart (measured, simulated).
    Measured {
        /// The comparison.
        comparison: Box<crate::analysis::compare::Comparison>,
        /// The envelope spectra its diagnoses' JSON leaves out.
        envelopes: [crate::analysis::spectrum::Spectrum; 2],
    },
    /// A simulated diagnosis, its envelope spectrum apart (the diagnosis' own JSON leaves it
    /// out).
    Diagnosis {
        /// The diagnosis.
        diagnosis: Box<crate::analysis::diagnose::Diagnosis>,
        /// Its squared envelope spectrum.
        envelope: crate::analysis::spectrum::Spectrum,
        /// What was diagnosed.
        label: String,
    },
}

impl JobOutput {
    /// A full sweep's runs.
    pub fn into_sweep(self) -> Option<SweepRuns> {
        match self {
            JobOutput::Sweep(runs) => Some(runs),
            _ => None,
        }
    }

    /// A bifurcation diagram's branches.
    pub fn into_bifurcation(self) -> Option<Vec<Branch>> {
        match self {
            JobOutput::Bifurcation(b) => Some(b),
            _ => None,
        }
    }

    /// A continued branch.
    pub fn into_continuation(self) -> Option<ContinuedBranches> {
        match self {
            JobOutput::Continuation(b) => Some(*b),
            _ => None,
        }
    }

    /// The measured record's comparison, whole again.
    pub fn into_comparison(self) -> Option<crate::analysis::compare::Comparison> {
        match self {
            JobOutput::Measured {
                mut comparison,
                envelopes: [m, s],
            } => {
                comparison.measured.diagnosis.envelope_spectrum = m;
                comparison.simulated.diagnosis.envelope_spectrum = s;
                Some(*comparison)
            }
            _ => None,
        }
    }

    /// The simulated diagnosis, whole again.
    pub fn into_diagnosis(self) -> Option<crate::ui::SimulatedDiagnosis> {
        match self {
            JobOutput::Diagnosis {
                mut diagnosis,
                envelope,
                label,
            } => {
                diagnosis.envelope_spectrum = envelope;
                Some(crate::ui::SimulatedDiagnosis {
                    diagnosis: *diagnosis,
                    label,
                })
            }
            _ => None,
        }
    }
}

impl Job {
    /// How many units of progress the job reports in all (speeds over all runs).
    pub fn total(&self) -> usize {
        match self {
            Job::Sweep {
                speeds_rpm, mode, ..
            } => speeds_rpm.len() * if *mode == SweepMode::Both { 2 } else { 1 },
            Job::Bifurcation { steps, .. } => 2 * steps,
            Job::Continuation { .. } => CONTINUATION_POINTS,
            Job::Diagnosis { .. } | Job::Measured { .. } => 1,
        }
    }
}

/// A job's error message as an [`AnalysisError`]: `Cancelled` once `cancel` is set (the
/// functions that report by message stop with one when cancelled).
fn failed(cancel: &AtomicBool) -> impl Fn(String) -> AnalysisError + '_ {
    move |e| {
        if cancel.load(Ordering::Relaxed) {
            AnalysisError::Cancelled
        } else {
            AnalysisError::Invalid(e)
        }
    }
}

/// Runs `job` on `model` (of `scenario`): the one function behind the app's thread and the
/// browser's worker. `threads` bounds the sweep's worker threads (1 in the browser).
pub fn run_job(
    model: &Arc<BearingModel>,
    scenario: &Scenario,
    job: &Job,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<JobOutput, AnalysisError> {
    use crate::analysis::sweep::{Direction, run_both_directions, run_continuation, run_sweep};
    match job {
        Job::Sweep {
            speeds_rpm,
            settle_s,
            record_s,
            max_freq_hz,
            mode,
        } => {
            let cfg = SweepConfig {
                speeds_rpm: speeds_rpm.clone(),
                settle_s: *settle_s,
                record_s: *record_s,
                max_freq_hz: *max_freq_hz,
                threads,
            };
            let label = mode.label().to_string();
            let p = |d: usize, _: usize| progress(d, job.total());
            Ok(JobOutput::Sweep(match mode {
                SweepMode::Independent => vec![(label, run_sweep(model, &cfg, &p, cancel)?)],
                SweepMode::Up => vec![(
                    label,
                    run_continuation(model, &cfg, Direction::Up, &p, cancel)?,
                )],
                SweepMode::Down => vec![(
                    label,
                    run_continuation(model, &cfg, Direction::Down, &p, cancel)?,
                )],
                SweepMode::Both => {
                    let (up, down) = run_both_directions(model, &cfg, &p, cancel)?;
                    vec![
                        (SweepMode::Up.label().to_string(), up),
                        (SweepMode::Down.label().to_string(), down),
                    ]
                }
            }))
        }
        Job::Measured {
            source,
            channel,
            fs_hz,
            fallback_rpm,
        } => {
            let mut c = crate::analysis::jobs::compare_record(
                source,
                channel,
                *fs_hz,
                *fallback_rpm,
                model,
                &scenario.sensor,
                cancel,
            )
            .map_err(failed(cancel))?;
            let envelopes = [
                std::mem::take(&mut c.measured.diagnosis.envelope_spectrum),
                std::mem::take(&mut c.simulated.diagnosis.envelope_spectrum),
            ];
            Ok(JobOutput::Measured {
                comparison: Box::new(c),
                envelopes,
            })
        }
        Job::Diagnosis { rpm } => {
            let d = crate::analysis::jobs::diagnose_simulation(model, scenario, *rpm, Some(cancel))
                .map_err(failed(cancel))?;
            let mut diagnosis = d.diagnosis;
            let envelope = std::mem::take(&mut diagnosis.envelope_spectrum);
            Ok(JobOutput::Diagnosis {
                diagnosis: Box::new(diagnosis),
                envelope,
                label: d.label,
            })
        }
        Job::Bifurcation {
            param,
            from,
            to,
            steps,
            file_toml,
            rpm,
        } => {
            use crate::analysis::{lab, poincare, sweep};
            let (lo, hi) = (*from, *to);
            let n = (*steps).max(2);
            let space = space_for(model, *param, file_toml.as_deref(), *rpm)?;
            let cfg = lab::BifurcationConfig {
                param: ParamKey::Scenario(*param),
                values: (0..n)
                    .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                    .collect(),
                section: poincare::SectionConfig {
                    periods: 48,
                    transient_s: poincare::default_transient_s(model),
                    strobe: poincare::Strobe::BallPass,
                    lyapunov: false,
                },
                directions: vec![sweep::Direction::Up, sweep::Direction::Down],
            };
            Ok(JobOutput::Bifurcation(lab::run_bifurcation(
                &space, &cfg, progress, cancel,
            )?))
        }
        Job::Continuation {
            param,
            from,
            to,
            period,
            file_toml,
            rpm,
        } => {
            use crate::analysis::orbit::{ContinuationConfig, continue_and_switch};
            let space = space_for(model, *param, file_toml.as_deref(), *rpm)?;
            let key = ParamKey::Scenario(*param);
            let at = |v: f64| space.at(&[(key, v)]);
            let (m_from, _) = at(*from)?;
            let cfg = ContinuationConfig {
                period: *period,
                from: *from,
                to: *to,
                max_points: CONTINUATION_POINTS,
                first_step: 0.01,
                max_step: 0.02,
                transient_s: crate::analysis::poincare::default_transient_s(&m_from),
            };
            let report = |d: usize, t: usize| progress(d, t);
            let (branch, switched) =
                continue_and_switch(&at, param.name(), &cfg, true, &report, cancel)?;
            // A doubling whose new branch is not found is left out.
            Ok(JobOutput::Continuation(Box::new(ContinuedBranches {
                branch,
                switched: switched.into_iter().flatten().collect(),
            })))
        }
    }
}

/// The values a lab job varies: the speed of the running model, or any key of the running
/// scenario (its TOML) at `rpm`.
fn space_for(
    model: &Arc<BearingModel>,
    param: Key,
    file_toml: Option<&str>,
    rpm: f64,
) -> Result<crate::analysis::lab::ParamSpace, AnalysisError> {
    match file_toml {
        Some(toml) if param != Key::ShaftSpeedRpm => {
            let mut file =
                crate::scenario::ScenarioFile::from_toml_str(toml, "the running scenario", &[])
                    .map_err(|e| AnalysisError::Invalid(e.to_string()))?;
            file.operation.shaft_speed_rpm = rpm;
            crate::analysis::lab::ParamSpace::new(file, "the running scenario")
        }
        _ => crate::analysis::lab::ParamSpace::speed_only(Arc::clone(model)),
    }
}

/// The shared CWRU records, found as every test finds them.
#[cfg(test)]
#[path = "../../tests/support/cwru.rs"]
mod cwru;

#[cfg(test)]
mod tests {
    use super::cwru;
    use super::*;

    fn preset(name: &str) -> (Arc<BearingModel>, Scenario) {
        let file = crate::scenario::ScenarioFile::from_preset(name, &[]).unwrap();
        let c = Scenario::check(&file, name).unwrap();
        (Arc::new(c.model), c.scenario)
    }

    /// What a Web Worker sends back is what the thread returns: every job's output survives
    /// its JSON bit for bit (serde_json's `float_roundtrip`; without it the last digit of
    /// some floats moved), the diagnosis with its envelope spectrum, which its own JSON leaves
    /// out.
    #[test]
    fn job_outputs_cross_the_worker_boundary_unchanged() {
        let (model, scenario) = preset("6203-outer-race-fault");
        let cancel = AtomicBool::new(false);
        let run = |job: &Job| run_job(&model, &scenario, job, 1, &|_, _| {}, &cancel).unwrap();
        let back = |o: &JobOutput| -> JobOutput {
            serde_json::from_str(&serde_json::to_string(o).unwrap()).unwrap()
        };
        let sweep = run(&Job::Sweep {
            speeds_rpm: vec![2000.0, 3000.0],
            settle_s: 0.1,
            record_s: 0.2,
            max_freq_hz: 1000.0,
            mode: SweepMode::Up,
        });
        assert!(back(&sweep) == sweep, "the sweep changed through JSON");
        let d = run(&Job::Diagnosis { rpm: 3050.0 });
        let direct =
            crate::analysis::jobs::diagnose_simulation(&model, &scenario, 3050.0, None).unwrap();
        let through = back(&d).into_diagnosis().unwrap();
        assert!(through == direct, "the diagnosis changed through JSON");
        assert_eq!(through.diagnosis.verdict, "outer");
        assert!(!through.diagnosis.envelope_spectrum.amplitude.is_empty());
        // "outer" tells the fault from health: the healthy preset's job says "none".
        let (mh, sh) = preset("6203-polymer-hybrid");
        let healthy = run_job(
            &mh,
            &sh,
            &Job::Diagnosis { rpm: 3050.0 },
            1,
            &|_, _| {},
            &cancel,
        )
        .unwrap()
        .into_diagnosis()
        .unwrap();
        assert_eq!(
            healthy.diagnosis.verdict, "none",
            "{:?}",
            healthy.diagnosis.scores
        );
        // The shared record (or $BALLPASS_CWRU_DIR's); absent, nothing is checked, and CI fails.
        let record = cwru::record("12k_Drive_End_IR007_0_105.mat");
        let bytes = record.as_deref().map(std::fs::read).transpose().unwrap();
        if let (Some(record), Some(bytes)) = (record, bytes) {
            let (m6205, s6205) = preset("6205-2rs-steel");
            let measured = |source| {
                let job = Job::Measured {
                    source,
                    channel: "DE".into(),
                    fs_hz: 12_000.0,
                    fallback_rpm: 1797.0,
                };
                run_job(&m6205, &s6205, &job, 1, &|_, _| {}, &cancel).unwrap()
            };
            let by_path = measured(crate::analysis::jobs::RecordSource::Path(
                record.display().to_string(),
            ));
            let by_bytes = measured(crate::analysis::jobs::RecordSource::Bytes(
                "IR007.mat".into(),
                bytes,
            ));
            let c = back(&by_bytes).into_comparison().unwrap();
            let p = by_path.into_comparison().unwrap();
            // The same record by path (native) and by its bytes (the browser), through JSON.
            assert!(
                c.measured.diagnosis == p.measured.diagnosis,
                "measured diagnoses differ"
            );
            assert!(c.simulated == p.simulated, "simulated sides differ");
            assert_eq!(c.measured.diagnosis.verdict, "inner");
            assert!(!c.measured.diagnosis.envelope_spectrum.amplitude.is_empty());
        }
        let b = run(&Job::Bifurcation {
            param: Key::ShaftSpeedRpm,
            from: 2000.0,
            to: 2100.0,
            steps: 2,
            file_toml: None,
            rpm: 0.0,
        });
        assert!(
            back(&b) == b,
            "the bifurcation diagram changed through JSON"
        );
        // Against another key: each value's model built from the scenario's TOML.
        let toml = crate::scenario::ScenarioFile::from_preset("6203-polymer-hybrid", &[])
            .unwrap()
            .to_toml_string()
            .unwrap();
        let b = run(&Job::Bifurcation {
            param: Key::RadialClearanceM,
            from: 0.0,
            to: 10e-6,
            steps: 2,
            file_toml: Some(toml),
            rpm: 3050.0,
        });
        let JobOutput::Bifurcation(branches) = &b else {
            panic!("not a bifurcation diagram")
        };
        let values: Vec<f64> = branches[0].points.iter().map(|p| p.value).collect();
        assert_eq!(values, [0.0, 10e-6]);
        assert!(back(&b) == b);
        // A continued branch (on the healthy bearing: a defect's excitation is refused).
        let c = run_job(
            &mh,
            &sh,
            &Job::Continuation {
                param: Key::ShaftSpeedRpm,
                from: 2950.0,
                to: 3050.0,
                period: 1,
                file_toml: None,
                rpm: 0.0,
            },
            1,
            &|_, _| {},
            &cancel,
        )
        .unwrap();
        assert!(back(&c) == c, "the branch changed through JSON");
        let cb = c.into_continuation().unwrap();
        assert!(cb.branch.points.len() > 3 && cb.switched.is_empty());
    }
}
