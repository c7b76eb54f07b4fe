//! The app's logic without a window: it owns the plain UI state, the running scenario and its
//! model, the animated simulation, the analysis (threaded or inline) and the background sweep;
//! it carries out the UI's actions and assembles what the panels show. The window (and the
//! egui_kittest tests) drive it.
//!
//! One source of truth per value: the edited scenario ([`UiState::scenario`]) holds every
//! bearing value, the target speed included; the last valid one runs ([`Running`]). An edit is
//! classified by [`changes::classify`]: a speed change retargets the simulations; shaft values
//! patch the model (no contact mechanics recomputed) and solve one equilibrium; anything else
//! builds the model once, shared by the animation, the analysis and sweeps.

use std::path::Path;
use std::sync::Arc;

use super::background::Task;
use super::changes;
use super::jobs::{Job, JobOutput, SweepRuns};
use super::platform;
use super::worker::{Analysis, Command, Models, Worker};
use crate::analysis::AnalysisError;
use crate::analysis::compare::Comparison;
use crate::analysis::jobs::RecordSource;
use crate::analysis::sweep::SweepConfig;
use crate::export::csv;
use crate::physics::BearingModel;
use crate::render::View;
use crate::scenario::params::{self, Change, Key};
use crate::scenario::{Checked, DEFAULT_PRESET, Scenario, ScenarioFile};
use crate::sim::{LiveSettings, LiveSim, ModalSummary, Published, Waterfall};
use crate::ui::{PanelData, UiAction, UiState};

/// Where the analysis runs.
pub enum AnalysisRunner {
    /// On its own thread in real time (the app).
    Threaded(Worker),
    /// Inline, advanced by [`Controller::tick`] (tests, and the browser, which has no
    /// threads); published at every frame, or paced as the worker publishes.
    Inline(Box<Analysis>, Arc<Waterfall>, Option<Box<Paced>>),
}

/// An inline analysis published at most every `every_s` of the time it is advanced by, as the
/// threaded worker publishes ([`super::worker::PUBLISH`]): the browser's panels then change at
/// the worker's rate, not at every frame, so the panels kept in the canvas are drawn again only
/// then ([`crate::frame::cache::InPlace`]).
pub struct Paced {
    every_s: f64,
    since_s: f64,
    last: Option<Published>,
}

impl Paced {
    /// Publishing every `every_s` seconds.
    pub fn new(every_s: f64) -> Self {
        Self {
            every_s,
            since_s: 0.0,
            last: None,
        }
    }
}

impl AnalysisRunner {
    fn send(&mut self, c: Command) {
        match self {
            AnalysisRunner::Threaded(w) => w.send(c),
            AnalysisRunner::Inline(a, _, paced) => {
                a.command(c);
                // What a command changes is published at the next frame.
                if let Some(p) = paced {
                    p.last = None;
                }
            }
        }
    }

    fn latest(&mut self) -> Published {
        match self {
            AnalysisRunner::Threaded(w) => w.latest(),
            AnalysisRunner::Inline(a, wf, None) => a.publish(wf),
            AnalysisRunner::Inline(a, wf, Some(p)) => match &p.last {
                Some(last) if p.since_s < p.every_s => last.clone(),
                _ => {
                    p.since_s = 0.0;
                    let new = a.publish(wf);
                    p.last = Some(new.clone());
                    new
                }
            },
        }
    }
}

/// The scenario that runs: its file (what Save writes), validated form, model and summary.
struct Running {
    file: ScenarioFile,
    scenario: Scenario,
    models: Models,
    summary: ModalSummary,
    /// What the preset selector shows.
    preset_label: String,
}

/// The app without its window.
pub struct Controller {
    /// What the user edits.
    pub state: UiState,
    running: Running,
    display: LiveSim,
    analysis: AnalysisRunner,
    sweep: Option<Task<SweepRuns>>,
    bifurcation_job: Option<Task<Vec<crate::analysis::lab::Branch>>>,
    /// The last full sweep's results (one, or up and down), for the resonance curves.
    sweep_curves: Option<Arc<SweepRuns>>,
    /// Which run of `sweep_curves` the waterfall shows.
    sweep_run_shown: usize,
    bifurcation: Option<Arc<Vec<crate::analysis::lab::Branch>>>,
    /// The key the bifurcation diagram (running or last) varies.
    bifurcation_param: Key,
    measured_job: Option<Task<Comparison>>,
    measured: Option<Arc<Comparison>>,
    diagnosis_job: Option<Task<crate::ui::SimulatedDiagnosis>>,
    simulated_diagnosis: Option<Arc<crate::ui::SimulatedDiagnosis>>,
    lesson: Option<(crate::scenario::lesson::Lesson, usize)>,
    listener: Option<platform::listen::Listener>,
    /// The model the listener plays.
    listen_model: Option<Arc<BearingModel>>,
    error: Option<String>,
    status: Option<String>,
    screenshot_requested: bool,
    last_published: Published,
}

/// The scenario to run for a UI state: its file, without defects when they are switched off.
fn effective_file(state: &UiState) -> ScenarioFile {
    let mut f = state.scenario.clone();
    if !state.defects_enabled {
        f.defects.clear();
    }
    f
}

/// The models of a checked scenario: the model, its healthy twin (when it has defects), and the
/// equilibrium they start from.
fn models_of(checked: &Checked) -> Models {
    let model = Arc::new(checked.model.clone());
    let healthy = (!model.defects.is_empty()).then(|| Arc::new(model.without_defects()));
    let s = checked.equilibrium.static_deflection_m;
    Models {
        model,
        healthy,
        start_m: [s.x, s.y],
    }
}

/// The preset selector's text ([`ScenarioFile::selector_label`]).
fn preset_label(preset: &str, file: &ScenarioFile) -> String {
    file.selector_label(Some(preset))
}

impl Controller {
    /// Starts from `state`. An invalid scenario in it is reported in the UI and the default
    /// preset runs instead.
    pub fn new(mut state: UiState, threaded: bool) -> Self {
        let mut error = None;
        let checked = match Scenario::check(&effective_file(&state), "the saved scenario") {
            Ok(c) => c,
            Err(e) => {
                error = Some(format!("{e}\nRunning the default preset instead."));
                let file = ScenarioFile::default_preset()
                    .unwrap_or_else(|_| unreachable!("the default preset parses (tested)"));
                state.scenario = file.clone();
                state.preset = DEFAULT_PRESET.into();
                Scenario::check(&file, "the default preset")
                    .unwrap_or_else(|_| unreachable!("the default preset is valid (tested)"))
            }
        };
        let models = models_of(&checked);
        let rpm = state.target_rpm();
        let analysis = Analysis::new(models.clone(), rpm, state.ramp_rpm_per_s);
        let analysis = if threaded {
            AnalysisRunner::Threaded(Worker::spawn(analysis))
        } else {
            // The browser paces its inline analysis as the worker publishes.
            let paced = platform::PACED_ANALYSIS
                .then(|| Box::new(Paced::new(super::worker::PUBLISH.as_secs_f64())));
            AnalysisRunner::Inline(Box::new(analysis), Arc::default(), paced)
        };
        let display = Self::display_sim(&models, rpm, state.ramp_rpm_per_s);
        let file = effective_file(&state);
        let running = Running {
            preset_label: preset_label(&state.preset, &file),
            summary: ModalSummary::from_analysis(
                &checked.model,
                &checked.equilibrium,
                checked.range,
            ),
            file,
            scenario: checked.scenario,
            models,
        };
        Self {
            state,
            running,
            display,
            analysis,
            sweep: None,
            bifurcation_job: None,
            sweep_curves: None,
            sweep_run_shown: 0,
            bifurcation: None,
            bifurcation_param: Key::ShaftSpeedRpm,
            measured_job: None,
            measured: None,
            diagnosis_job: None,
            simulated_diagnosis: None,
            lesson: None,
            listener: None,
            listen_model: None,
            error,
            status: None,
            screenshot_requested: false,
            last_published: Published::default(),
        }
    }

    fn display_sim(models: &Models, rpm: f64, ramp: f64) -> LiveSim {
        let mut l = LiveSim::new(
            Arc::clone(&models.model),
            models.start_m,
            rpm,
            LiveSettings::default(),
        );
        l.sim_mut().set_ramp_rpm_per_s(ramp);
        l
    }

    /// The running (validated) scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.running.scenario
    }

    /// The running scenario's file form (what Save writes).
    pub fn running_file(&self) -> &ScenarioFile {
        &self.running.file
    }

    /// The running model (shared by the animation, the analysis and sweeps).
    pub fn model(&self) -> &Arc<BearingModel> {
        &self.running.models.model
    }

    /// The animated simulation.
    pub fn display(&self) -> &LiveSim {
        &self.display
    }

    /// The current error message, if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Whether a full sweep is running.
    pub fn sweep_running(&self) -> bool {
        self.sweep.is_some()
    }

    /// Takes a pending screenshot request.
    pub fn take_screenshot_request(&mut self) -> bool {
        std::mem::take(&mut self.screenshot_requested)
    }

    /// Reports a status line (e.g. where a screenshot went).
    pub fn set_status(&mut self, s: String) {
        self.status = Some(s);
    }

    /// Reports an error.
    pub fn set_error(&mut self, s: String) {
        self.error = Some(s);
    }

    /// Applies the edited scenario with the least work its change needs. Returns whether it now
    /// runs (false: refused, the message is shown and the last valid scenario keeps running).
    fn apply_edit(&mut self, origin: &str) -> bool {
        let edited = effective_file(&self.state);
        let Some(change) = changes::classify(&self.running.file, &edited) else {
            self.error = None;
            return true;
        };
        if change == Change::Speed {
            let rpm = edited.operation.shaft_speed_rpm;
            let (lo, hi) = params::speed_range_rpm();
            if !(rpm >= lo && rpm <= hi) {
                self.error = Some(format!(
                    "operation.shaft_speed_rpm = {rpm}: must be in [{lo}, {hi}] rpm"
                ));
                return false;
            }
            if let Err(e) =
                crate::physics::feasibility::check_speed(&self.running.models.model, rpm)
            {
                self.error = Some(format!(
                    "operation.shaft_speed_rpm = {rpm}: {e} (lower the speed, or a finer \
                     solver.time_step_s)"
                ));
                return false;
            }
            self.display.set_target_rpm(rpm);
            self.analysis.send(Command::SetTargetRpm(rpm));
            self.running.file = edited;
            self.running.scenario.shaft_speed_rpm = rpm;
            self.error = None;
            return true;
        }
        let checked = if change == Change::Shaft {
            Scenario::check_shaft_patch(&edited, origin, &self.running.models.model)
        } else {
            Scenario::check(&edited, origin)
        };
        match checked {
            Ok(c) => {
                self.install(c, edited, change == Change::Shaft);
                true
            }
            Err(e) => {
                // Refused: the running scenario stays, the editor shows the message.
                self.error = Some(e.to_string());
                false
            }
        }
    }

    /// Runs a checked scenario: the animation and the analysis take its model (patched: they go
    /// on from its equilibrium; otherwise they restart there).
    fn install(&mut self, checked: Checked, file: ScenarioFile, patched: bool) {
        let models = models_of(&checked);
        let od_changed = checked.scenario.assembly.geometry.outside_diameter_m
            != self.running.scenario.assembly.geometry.outside_diameter_m;
        let rpm = checked.scenario.shaft_speed_rpm;
        if patched {
            self.display
                .set_model(Arc::clone(&models.model), models.start_m);
        } else {
            let mut d = Self::display_sim(
                &models,
                self.display.sim().shaft_speed_rpm(),
                self.state.ramp_rpm_per_s,
            );
            d.set_target_rpm(rpm);
            self.display = d;
        }
        self.display.set_target_rpm(rpm);
        self.analysis
            .send(Command::SetModels(models.clone(), patched));
        self.analysis.send(Command::SetTargetRpm(rpm));
        // A bifurcation diagram belongs to the model it was computed on.
        if !Arc::ptr_eq(&self.running.models.model, &models.model) {
            self.bifurcation = None;
            self.sweep_curves = None;
        }
        self.running = Running {
            preset_label: preset_label(&self.state.preset, &file),
            summary: ModalSummary::from_analysis(
                &checked.model,
                &checked.equilibrium,
                checked.range,
            ),
            file,
            scenario: checked.scenario,
            models,
        };
        if od_changed {
            let view = self.state.view;
            self.state.set_view(view);
        }
        self.error = None;
    }

    /// Carries out one action.
    pub fn handle(&mut self, action: UiAction) {
        match action {
            UiAction::SetTargetRpm(rpm) => {
                let (lo, hi) = params::speed_editor_range_rpm();
                self.state.scenario.operation.shaft_speed_rpm = rpm.clamp(lo, hi);
                self.apply_edit("the target speed");
            }
            UiAction::SetRamp(r) => {
                self.state.ramp_rpm_per_s = r;
                self.display.sim_mut().set_ramp_rpm_per_s(r);
                self.analysis.send(Command::SetRamp(r));
            }
            UiAction::ScenarioEdited => {
                self.apply_edit("the edited scenario");
            }
            UiAction::LoadPreset(name) => match ScenarioFile::from_preset(&name, &[]) {
                Ok(mut file) => {
                    // A preset changes the bearing, not the speed being run.
                    file.operation.shaft_speed_rpm = self.state.target_rpm();
                    self.state.preset = name;
                    self.state.scenario = file;
                    self.apply_edit("preset");
                }
                Err(e) => self.error = Some(e.to_string()),
            },
            UiAction::Reset => {
                let d = Self::display_sim(
                    &self.running.models,
                    self.state.target_rpm(),
                    self.state.ramp_rpm_per_s,
                );
                self.display = d;
                self.analysis.send(Command::Reset);
                self.error = None;
            }
            UiAction::Step => {
                let _ = self.display.advance(self.state.slow_motion / 60.0);
            }
            UiAction::StartSweep {
                from_rpm,
                to_rpm,
                step_rpm,
                mode,
            } => self.start_sweep(from_rpm, to_rpm, step_rpm, mode),
            UiAction::StartBifurcation {
                param,
                from,
                to,
                steps,
            } => self.start_bifurcation(param, from, to, steps),
            UiAction::CancelBifurcation => {
                if let Some(j) = &mut self.bifurcation_job {
                    j.cancel();
                }
            }
            UiAction::CancelSweep => {
                if let Some(j) = &mut self.sweep {
                    j.cancel();
                }
            }
            UiAction::ShowSweepRun(n) => {
                if let Some((label, r)) = self.sweep_curves.as_ref().and_then(|c| c.get(n)) {
                    self.analysis
                        .send(Command::ReplaceWaterfall(r.points.clone()));
                    self.status = Some(format!("waterfall: the full sweep's {label} run"));
                    self.sweep_run_shown = n;
                }
            }
            UiAction::ClearWaterfall => {
                self.sweep_curves = None;
                self.analysis.send(Command::ClearWaterfall);
            }
            UiAction::ExportWaterfall(path) => self.export_waterfall(Path::new(&path)),
            UiAction::Screenshot => self.screenshot_requested = true,
            UiAction::OpenScenario(path) => self.open(&path),
            UiAction::RecordClip => self.record_clip(),
            UiAction::CopyLink => {
                let q = platform::share_link(self.state_query());
                self.status = Some(format!("link: {q}"));
            }
            UiAction::SaveScenario(path) => self.save(&path),
            UiAction::StartLesson(name) => match crate::scenario::lesson::Lesson::load(&name) {
                Ok(l) => {
                    self.lesson = Some((l, 0));
                    self.apply_lesson_step();
                }
                Err(e) => self.error = Some(e.to_string()),
            },
            UiAction::LessonStep(d) => {
                if let Some((l, i)) = &mut self.lesson {
                    let n = l.steps.len() as i64;
                    *i = (*i as i64 + i64::from(d)).clamp(0, n - 1) as usize;
                    self.apply_lesson_step();
                }
            }
            UiAction::EndLesson => {
                self.lesson = None;
                self.state.highlights.clear();
            }
            UiAction::DiagnoseSimulation => self.start_diagnosis(),
            UiAction::CloseDiagnosis => {
                self.diagnosis_job = None; // dropping a job cancels it
                self.simulated_diagnosis = None;
            }
            UiAction::OpenMeasured => self.open_measured(),
            UiAction::CloseMeasured => {
                // Dropping a job cancels it.
                self.measured_job = None;
                self.measured = None;
            }
        }
    }

    /// Opens a scenario file; it runs at its own speed (a saved scenario round-trips). In the
    /// browser the path is ignored: the file dialog opens and the file arrives later
    /// ([`Controller::open_text`]).
    fn open(&mut self, path: &str) {
        match platform::open_scenario(path) {
            Ok(Some(file)) => self.open_file(file, path),
            Ok(None) => {}
            Err(e) => self.error = Some(e),
        }
    }

    /// Opens scenario TOML `text` read from `name` (the browser's file dialog).
    pub fn open_text(&mut self, name: &str, text: &str) {
        match ScenarioFile::from_toml_str(text, name, &[]) {
            Ok(file) => self.open_file(file, name),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn open_file(&mut self, file: ScenarioFile, origin: &str) {
        // A refused file stays in the editor with its message, as a typed value does, while
        // the last valid scenario runs.
        self.state.scenario = file;
        if self.apply_edit(origin) {
            self.status = Some(format!("opened {origin}"));
        }
    }

    /// Writes the running scenario, its target speed included.
    fn save(&mut self, path: &str) {
        match self.running.file.to_toml_string() {
            Ok(text) => {
                match platform::deliver(Path::new(path), "application/toml", text.as_bytes()) {
                    Ok(m) => self.status = Some(format!("saved {m}")),
                    Err(e) => self.error = Some(e),
                }
            }
            Err(e) => self.error = Some(format!("cannot write the scenario as TOML: {e}")),
        }
    }

    /// The link that sets up the running state (`?preset=…&rpm=…&view=…&set=…`).
    pub fn state_query(&self) -> String {
        crate::ui::link::state_query(
            &self.state.preset,
            &self.running.file,
            self.state.target_rpm(),
            self.state.view,
        )
    }

    /// Starts a bifurcation diagram of the running model against the speed, both directions,
    /// 48 section points per speed after the default transient.
    fn start_bifurcation(&mut self, param: Key, from: f64, to: f64, steps: usize) {
        if self.bifurcation_job.is_some() {
            return;
        }
        let spec = param.param();
        let (lo, hi) = (from.min(to), from.max(to));
        if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
            self.error = Some(format!(
                "bifurcation diagram: {param} from {from} to {to} {}: give two different values",
                spec.unit
            ));
            return;
        }
        let steps = steps.clamp(2, 400);
        let speed = param == Key::ShaftSpeedRpm;
        let file_toml = if speed {
            None
        } else {
            match self.running.file.to_toml_string() {
                Ok(t) => Some(t),
                Err(e) => {
                    self.error = Some(format!("bifurcation diagram: {e}"));
                    return;
                }
            }
        };
        let job = Job::Bifurcation {
            param,
            from: lo,
            to: hi,
            steps,
            file_toml,
            rpm: self.state.target_rpm(),
        };
        match self.start_job(job, JobOutput::into_bifurcation) {
            Ok(j) => {
                self.status = Some(if speed {
                    format!("bifurcation diagram of {steps} speeds started")
                } else {
                    format!(
                        "bifurcation diagram of {steps} values of {param} started (at {:.0} rpm)",
                        self.state.target_rpm()
                    )
                });
                self.bifurcation_job = Some(j);
                self.bifurcation_param = param;
            }
            Err(e) => self.error = Some(format!("bifurcation diagram: {e}")),
        }
    }

    /// Starts `job` on the running model in the background; `unpack` takes its result.
    fn start_job<T>(
        &self,
        job: Job,
        unpack: fn(JobOutput) -> Option<T>,
    ) -> Result<Task<T>, String> {
        let toml = self
            .running
            .file
            .to_toml_string()
            .map_err(|e| format!("cannot write the scenario as TOML: {e}"))?;
        Task::start(
            &self.running.models.model,
            &self.running.scenario,
            &toml,
            job,
            unpack,
        )
    }

    /// Collects every background job that has ended.
    fn poll_jobs(&mut self) {
        if let Some(r) = Task::finished(&mut self.sweep) {
            self.sweep_done(r);
        }
        match Task::finished(&mut self.bifurcation_job) {
            Some(Ok(b)) => {
                self.status = Some("bifurcation diagram done".into());
                self.bifurcation = Some(Arc::new(b));
            }
            Some(Err(AnalysisError::Cancelled)) => {
                self.status = Some("bifurcation diagram cancelled".into());
            }
            Some(Err(e)) => self.error = Some(format!("bifurcation diagram failed: {e}")),
            None => {}
        }
        match Task::finished(&mut self.diagnosis_job) {
            Some(Ok(d)) => {
                self.status = Some(format!("simulated diagnosis: {}", d.diagnosis.verdict));
                self.simulated_diagnosis = Some(Arc::new(d));
            }
            Some(Err(AnalysisError::Cancelled)) | None => {}
            Some(Err(e)) => self.error = Some(format!("diagnosis: {e}")),
        }
        match Task::finished(&mut self.measured_job) {
            Some(Ok(c)) => {
                self.status = Some(format!(
                    "measured record: verdict {} (simulated: {})",
                    c.measured.diagnosis.verdict, c.simulated.diagnosis.verdict
                ));
                self.measured = Some(Arc::new(c));
                self.error = None;
            }
            Some(Err(AnalysisError::Cancelled)) | None => {}
            Some(Err(AnalysisError::Invalid(e))) => self.error = Some(e),
            Some(Err(e)) => self.error = Some(e.to_string()),
        }
    }

    /// Whether a bifurcation diagram is being computed.
    pub fn bifurcation_running(&self) -> bool {
        self.bifurcation_job.is_some()
    }

    fn start_sweep(&mut self, from: f64, to: f64, step: f64, mode: crate::ui::SweepMode) {
        if self.sweep.is_some() {
            return;
        }
        let speeds = match SweepConfig::speeds(from, to, step) {
            Ok(s) => s,
            Err(e) => {
                self.error = Some(format!("full sweep: {e}"));
                return;
            }
        };
        // Each sweep speed sets its own shaft speed: the running model serves.
        let job = Job::Sweep {
            speeds_rpm: speeds,
            settle_s: 0.5,
            record_s: 1.0,
            max_freq_hz: LiveSettings::default().max_freq_hz,
            mode,
        };
        let total = job.total();
        match self.start_job(job, JobOutput::into_sweep) {
            Ok(j) => {
                self.status = Some(format!("full sweep of {total} speeds started"));
                self.sweep = Some(j);
            }
            Err(e) => self.error = Some(format!("full sweep: {e}")),
        }
    }

    /// Sets up the running lesson's current step: its scenario, speed, view, slow motion,
    /// highlighted lines and open sections, and its diagnosis when it asks for one.
    fn apply_lesson_step(&mut self) {
        let Some((lesson, i)) = &self.lesson else {
            return;
        };
        let step = lesson.steps[*i].clone();
        let preset = lesson.preset.clone();
        let file = match lesson.step_file(*i) {
            Ok(f) => f,
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        self.state.scenario = file;
        self.state.preset = preset;
        self.state.defects_enabled = true;
        self.apply_edit("the lesson step");
        let view = View::ALL
            .into_iter()
            .find(|v| v.label().eq_ignore_ascii_case(&step.view))
            .unwrap_or_default();
        self.state.set_view(view);
        if let Some(m) = step.slow_motion {
            self.state.slow_motion = m;
        }
        self.state.highlights = step.highlight.clone();
        if !step.open.is_empty() {
            self.state.sections_request = Some(step.open.clone());
        }
        self.diagnosis_job = None; // dropping a job cancels it
        self.simulated_diagnosis = None;
        if step.diagnose {
            self.state.diagnosis_open = true;
            self.start_diagnosis();
        }
    }

    /// The lesson running and its step (0-based).
    pub fn lesson(&self) -> Option<(&crate::scenario::lesson::Lesson, usize)> {
        self.lesson.as_ref().map(|(l, i)| (l, *i))
    }

    fn start_diagnosis(&mut self) {
        if self.diagnosis_job.is_some() {
            return;
        }
        let rpm = self.state.target_rpm();
        match self.start_job(Job::Diagnosis { rpm }, JobOutput::into_diagnosis) {
            Ok(j) => self.diagnosis_job = Some(j),
            Err(e) => self.error = Some(format!("diagnosis: {e}")),
        }
    }

    /// Whether the simulated diagnosis is being computed.
    pub fn diagnosis_running(&self) -> bool {
        self.diagnosis_job.is_some()
    }

    /// The simulated diagnosis, when there is one.
    pub fn simulated_diagnosis(&self) -> Option<&Arc<crate::ui::SimulatedDiagnosis>> {
        self.simulated_diagnosis.as_ref()
    }

    /// Reads and compares the record of the measured panel's path; in the browser, opens the
    /// file dialog (the bytes arrive later: [`Controller::open_measured_bytes`]).
    fn open_measured(&mut self) {
        if self.measured_job.is_some() {
            return;
        }
        match platform::open_record(&self.state.measured_path) {
            Ok(Some(source)) => self.start_measured(source),
            Ok(None) => {}
            Err(e) => self.error = Some(e),
        }
    }

    /// Compares the record `bytes` read from `name` (the browser's file dialog).
    pub fn open_measured_bytes(&mut self, name: &str, bytes: Vec<u8>) {
        if self.measured_job.is_none() {
            self.start_measured(RecordSource::Bytes(name.to_string(), bytes));
        }
    }

    fn start_measured(&mut self, source: RecordSource) {
        let job = Job::Measured {
            source,
            channel: self.state.measured_channel.clone(),
            fs_hz: self.state.measured_fs_hz,
            fallback_rpm: self.state.target_rpm(),
        };
        match self.start_job(job, JobOutput::into_comparison) {
            Ok(j) => {
                self.status = Some("reading and comparing the measured record…".into());
                self.measured_job = Some(j);
            }
            Err(e) => self.error = Some(format!("measured record: {e}")),
        }
    }

    /// Whether a measured record is being compared.
    pub fn measured_running(&self) -> bool {
        self.measured_job.is_some()
    }

    /// The measured record's comparison, when one is open.
    pub fn measured(&self) -> Option<&Arc<Comparison>> {
        self.measured.as_ref()
    }

    /// A full sweep's end: its runs, the first shown in the waterfall.
    fn sweep_done(&mut self, result: Result<SweepRuns, AnalysisError>) {
        match result {
            Ok(runs) => {
                if let Some((label, r)) = runs.first() {
                    let mut status = format!(
                        "full sweep done ({label}): resonance x {:.0} rpm, y {:.0} rpm",
                        r.resonance_rpm.x, r.resonance_rpm.y
                    );
                    for (label, r) in &runs[1..] {
                        status += &format!(
                            "; {label}: x {:.0} rpm, y {:.0} rpm",
                            r.resonance_rpm.x, r.resonance_rpm.y
                        );
                    }
                    if runs.len() > 1 {
                        status += " (the waterfall shows the first: pick a run under it)";
                    }
                    self.status = Some(status);
                    self.analysis
                        .send(Command::ReplaceWaterfall(r.points.clone()));
                }
                self.sweep_run_shown = 0;
                self.sweep_curves = Some(Arc::new(runs));
            }
            Err(AnalysisError::Cancelled) => {
                self.status = Some("full sweep cancelled".into());
            }
            Err(e) => self.error = Some(format!("full sweep failed: {e}")),
        }
    }

    fn export_waterfall(&mut self, path: &Path) {
        let w = Arc::clone(&self.last_published.waterfall);
        if w.rows.is_empty() {
            self.error =
                Some("the waterfall is empty: visit some speeds or run a full sweep".into());
            return;
        }
        let mut bytes = Vec::new();
        let r = csv::waterfall_header(&mut bytes, false)
            .and_then(|()| csv::waterfall_rows(&mut bytes, &w.rows, None));
        if let Err(e) = r {
            self.error = Some(format!("cannot write the waterfall as CSV: {e}"));
            return;
        }
        match platform::deliver(path, "text/csv", &bytes) {
            Ok(m) => self.status = Some(format!("wrote {m} ({} speeds)", w.rows.len())),
            Err(e) => self.error = Some(e),
        }
    }

    /// Advances the animation by `wall_dt_s` of wall time (times the slow-motion factor unless
    /// paused), the inline analysis by `wall_dt_s`, and collects a finished sweep.
    pub fn tick(&mut self, wall_dt_s: f64) {
        let dt = wall_dt_s.clamp(0.0, 0.1);
        if !self.state.paused
            && let Err(e) = self.display.advance(dt * self.state.slow_motion)
        {
            self.error = Some(format!("{e} (press reset)"));
            self.state.paused = true;
        }
        if let AnalysisRunner::Inline(a, _, paced) = &mut self.analysis {
            a.advance(dt);
            if let Some(p) = paced {
                p.since_s += dt;
            }
        }
        self.poll_jobs();
        self.sync_listener();
    }

    /// Starts, follows or stops the sound as the "listen" toggle says.
    fn sync_listener(&mut self) {
        match (self.state.listen, self.listener.is_some()) {
            (true, false) => {
                let model = Arc::clone(&self.running.models.model);
                match platform::listen::Listener::start(
                    Arc::clone(&model),
                    self.running.scenario.sensor,
                    self.state.target_rpm(),
                    self.state.ramp_rpm_per_s,
                    f64::from(self.state.volume),
                ) {
                    Ok(l) => {
                        self.status = Some(format!("listening: {} at {} Hz", l.device, l.rate_hz));
                        self.listener = Some(l);
                        self.listen_model = Some(model);
                    }
                    Err(e) => {
                        self.error = Some(e);
                        self.state.listen = false;
                    }
                }
            }
            (false, true) => {
                self.listener = None;
                self.listen_model = None;
            }
            _ => {}
        }
        if let Some(l) = &self.listener {
            l.update(
                self.state.target_rpm(),
                self.state.ramp_rpm_per_s,
                f64::from(self.state.volume),
            );
            let model = &self.running.models.model;
            if !self
                .listen_model
                .as_ref()
                .is_some_and(|m| Arc::ptr_eq(m, model))
            {
                l.set_model(Arc::clone(model), self.running.scenario.sensor);
                self.listen_model = Some(Arc::clone(model));
            }
        }
    }

    /// "record clip": starts or stops recording the page's canvas (the browser build; the
    /// native app records with `ballpass render --gif/--mp4`).
    fn record_clip(&mut self) {
        match platform::toggle_clip() {
            Ok(s) => self.status = Some(s),
            Err(e) => self.error = Some(e),
        }
    }

    /// Whether the sound plays.
    pub fn listening(&self) -> bool {
        self.listener.is_some()
    }

    /// Sound-card callbacks that found no sample ready (each a short silence), while listening.
    pub fn listen_underruns(&self) -> Option<u64> {
        self.listener
            .as_ref()
            .map(|l| l.underruns.load(std::sync::atomic::Ordering::Relaxed))
    }

    /// What the panels show now.
    pub fn panel_data(&mut self, fps: Option<f32>) -> PanelData {
        let p = self.analysis.latest();
        self.last_published = p.clone();
        let mut data = PanelData::assemble(
            &self.display,
            p,
            Some(&self.running.summary),
            &self.state,
            &self.running.scenario.name,
            &self.running.preset_label,
        );
        let (recording_s, clip) = platform::clip_news();
        data.recording_s = recording_s;
        match clip {
            Some(Ok(s)) => self.status = Some(s),
            Some(Err(e)) => self.error = Some(e),
            None => {}
        }
        data.error = self.error.clone().or(data.error);
        data.status = self.status.clone();
        data.fps = fps;
        data.sweep_progress = self.sweep.as_ref().map(Task::progress);
        data.measured = self.measured.clone();
        data.measured_busy = self.measured_job.is_some();
        data.simulated_diagnosis = self.simulated_diagnosis.clone();
        data.bifurcation = self.bifurcation.clone();
        data.bifurcation_param = self.bifurcation_param;
        data.bifurcation_mark = if self.bifurcation_param == Key::ShaftSpeedRpm {
            Some(data.rpm_now)
        } else {
            (self.bifurcation_param.param().get)(&self.running.file)
        };
        data.sweep_curves = self.sweep_curves.clone();
        data.sweep_run_shown = self.sweep_run_shown;
        data.bifurcation_progress = self.bifurcation_job.as_ref().map(Task::progress);
        data.diagnosis_busy = self.diagnosis_job.is_some();
        data.lesson = self.lesson.as_ref().map(|(l, i)| crate::ui::LessonView {
            title: l.title.clone(),
            step: i + 1,
            steps: l.steps.len(),
            step_title: l.steps[*i].title.clone(),
            text: l.steps[*i].text.trim().to_string(),
        });
        data
    }

    /// Lays out and handles one frame of UI in `ui` (what the window and the tests call).
    pub fn ui(&mut self, ui: &mut egui::Ui, cache: &mut crate::ui::PlotCache, fps: Option<f32>) {
        let data = self.panel_data(fps);
        let actions = crate::ui::draw(ui, &mut self.state, &data, cache);
        for a in actions {
            self.handle(a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The browser's paced inline analysis publishes at most every 40 ms of the time it is
    /// advanced by, as the worker thread does, and at once after a command.
    #[test]
    fn a_paced_analysis_publishes_at_the_workers_rate() {
        let mut c = Controller::new(UiState::default(), false);
        if let AnalysisRunner::Inline(_, _, paced) = &mut c.analysis {
            *paced = Some(Box::new(Paced::new(0.04)));
        } else {
            panic!("an inline analysis");
        }
        let t = |c: &mut Controller| c.analysis.latest().sim_time_s;
        c.tick(0.01);
        let t0 = t(&mut c);
        assert!(t0 > 0.0, "published first at once: {t0}");
        for _ in 0..3 {
            c.tick(0.01);
            assert_eq!(t(&mut c), t0, "within 40 ms: the same publication");
        }
        c.tick(0.01);
        let t1 = t(&mut c);
        assert!(
            (t1 - t0 - 0.04).abs() < 1e-9,
            "40 ms later, a new one 40 ms on: {t0} → {t1}"
        );
        c.tick(0.01);
        c.analysis.send(Command::SetTargetRpm(2500.0));
        assert!(t(&mut c) > t1, "a command's effect is published at once");
    }
}
