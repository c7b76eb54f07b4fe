//! The app's logic without a window: it owns the plain UI state, the animated simulation, the
//! analysis (threaded or inline) and the background sweep, carries out the UI's actions and
//! assembles what the panels show. The window (and the egui_kittest tests) drive it.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use super::worker::{Analysis, Command, Published, Worker};
use crate::analysis::AnalysisError;
use crate::analysis::sweep::{SweepConfig, SweepResult, default_threads, run_sweep};
use crate::export::write_atomic_with;
use crate::live::{Derived, LiveSettings, LiveSim, WaterfallRow};
use crate::render::Camera;
use crate::scenario::{MaterialTable, PRESETS, Scenario, ScenarioFile};
use crate::ui::{PanelData, UiAction, UiState};

/// Where the analysis runs.
pub enum AnalysisRunner {
    /// On its own thread in real time (the app).
    Threaded(Worker),
    /// Inline, advanced by [`Controller::tick`] (tests).
    Inline(Box<Analysis>, Arc<crate::live::Waterfall>),
}

impl AnalysisRunner {
    fn send(&mut self, c: Command) {
        match self {
            AnalysisRunner::Threaded(w) => w.send(c),
            AnalysisRunner::Inline(a, _) => a.command(c),
        }
    }

    fn latest(&mut self) -> Published {
        match self {
            AnalysisRunner::Threaded(w) => w.latest(),
            AnalysisRunner::Inline(a, wf) => a.publish(wf),
        }
    }
}

/// A full sweep running in the background.
struct SweepJob {
    cancel: Arc<AtomicBool>,
    done: Arc<AtomicUsize>,
    total: usize,
    handle: Option<JoinHandle<Result<SweepResult, AnalysisError>>>,
}

/// The app without its window.
pub struct Controller {
    /// What the user edits.
    pub state: UiState,
    scenario: Scenario,
    display: LiveSim,
    derived: Option<Derived>,
    analysis: AnalysisRunner,
    sweep: Option<SweepJob>,
    error: Option<String>,
    status: Option<String>,
    screenshot_requested: bool,
    materials: Vec<String>,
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

/// The healthy twin of a scenario with defects.
fn healthy_twin(s: &Scenario) -> Option<Scenario> {
    if s.defects.is_empty() {
        return None;
    }
    let mut f = s.file.clone();
    f.defects.clear();
    Scenario::from_file(f, "healthy twin").ok()
}

impl Controller {
    /// Starts from `state`. An invalid scenario in it is reported in the UI and the default
    /// preset runs instead.
    pub fn new(mut state: UiState, threaded: bool) -> Self {
        let mut error = None;
        let scenario = match Scenario::from_file(effective_file(&state), "the saved scenario") {
            Ok(s) => s,
            Err(e) => {
                error = Some(format!("{e}\nRunning the default preset instead."));
                let s = Scenario::from_preset(crate::scenario::DEFAULT_PRESET, &[])
                    .unwrap_or_else(|_| unreachable!("the default preset is valid (tested)"));
                state.scenario = s.file.clone();
                s
            }
        };
        let analysis = Analysis::new(
            &with_rpm(&scenario, state.target_rpm),
            healthy_twin(&scenario).as_ref(),
        );
        let analysis = if threaded {
            AnalysisRunner::Threaded(Worker::spawn(analysis))
        } else {
            AnalysisRunner::Inline(Box::new(analysis), Arc::default())
        };
        let display = Self::display_sim(&scenario, state.target_rpm, state.ramp_rpm_per_s)
            .unwrap_or_else(|_| {
                unreachable!("a validated scenario builds (its static load was checked)")
            });
        let mut c = Self {
            derived: None,
            state,
            scenario,
            display,
            analysis,
            sweep: None,
            error,
            status: None,
            screenshot_requested: false,
            materials: MaterialTable::builtin()
                .map(|t| t.all().iter().map(|m| m.name.clone()).collect())
                .unwrap_or_default(),
            last_published: Published::default(),
        };
        c.analysis.send(Command::SetRamp(c.state.ramp_rpm_per_s));
        c.update_derived();
        c
    }

    fn display_sim(
        s: &Scenario,
        rpm: f64,
        ramp: f64,
    ) -> Result<LiveSim, crate::physics::PhysicsError> {
        let mut l = LiveSim::new(with_rpm(s, rpm), LiveSettings::default())?;
        l.sim_mut().set_ramp_rpm_per_s(ramp);
        Ok(l)
    }

    fn update_derived(&mut self) {
        // The animated simulation runs the same scenario: its model serves (no rebuild).
        self.derived = Derived::compute(
            self.display.model(),
            self.state.target_rpm,
            self.scenario.outer_race_speed_rpm,
        )
        .ok();
    }

    /// The running (validated) scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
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

    fn apply_file(&mut self, file: ScenarioFile, origin: &str) -> bool {
        let mut st = self.state.clone();
        st.scenario = file.clone();
        match Scenario::from_file(effective_file(&st), origin) {
            Ok(s) => {
                let od_changed =
                    s.geometry.outside_diameter_m != self.scenario.geometry.outside_diameter_m;
                match Self::display_sim(
                    &s,
                    self.display.sim().shaft_speed_rpm(),
                    self.state.ramp_rpm_per_s,
                ) {
                    Ok(mut d) => {
                        d.set_target_rpm(self.state.target_rpm);
                        self.display = d;
                    }
                    Err(e) => {
                        self.error = Some(e.to_string());
                        return false;
                    }
                }
                let h = healthy_twin(&s).map(Box::new);
                self.analysis.send(Command::SetScenario(
                    Box::new(with_rpm(&s, self.state.target_rpm)),
                    h,
                ));
                self.scenario = s;
                self.state.scenario = file;
                if od_changed {
                    self.state.camera = Camera::for_view(
                        self.state.view,
                        (self.scenario.geometry.outside_diameter_m * 1e3) as f32,
                    );
                }
                self.error = None;
                self.update_derived();
                true
            }
            Err(e) => {
                // Refused: the running scenario stays, the editor shows the message.
                self.error = Some(e.to_string());
                self.state.scenario = file;
                false
            }
        }
    }

    /// Carries out one action.
    pub fn handle(&mut self, action: UiAction) {
        match action {
            UiAction::SetTargetRpm(rpm) => {
                let rpm = rpm.clamp(0.0, 6000.0);
                self.state.target_rpm = rpm;
                self.display.set_target_rpm(rpm);
                self.analysis.send(Command::SetTargetRpm(rpm));
                self.update_derived();
            }
            UiAction::SetRamp(r) => {
                self.state.ramp_rpm_per_s = r;
                self.display.sim_mut().set_ramp_rpm_per_s(r);
                self.analysis.send(Command::SetRamp(r));
            }
            UiAction::ApplyScenario(file) => {
                self.apply_file(*file, "the edited scenario");
            }
            UiAction::LoadPreset(name) => match Scenario::from_preset(&name, &[]) {
                Ok(s) => {
                    self.state.preset = name;
                    self.apply_file(s.file, "preset");
                }
                Err(e) => self.error = Some(e.to_string()),
            },
            UiAction::Reset => {
                if let Ok(d) = Self::display_sim(
                    &self.scenario,
                    self.state.target_rpm,
                    self.state.ramp_rpm_per_s,
                ) {
                    self.display = d;
                }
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
            } => self.start_sweep(from_rpm, to_rpm, step_rpm),
            UiAction::CancelSweep => {
                if let Some(j) = &self.sweep {
                    j.cancel.store(true, Ordering::Relaxed);
                }
            }
            UiAction::ClearWaterfall => self.analysis.send(Command::ClearWaterfall),
            UiAction::ExportWaterfall(path) => self.export_waterfall(Path::new(&path)),
            UiAction::Screenshot => self.screenshot_requested = true,
            UiAction::OpenScenario(path) => match std::fs::read_to_string(&path) {
                Ok(text) => match text
                    .parse::<toml::Table>()
                    .map_err(|e| e.to_string())
                    .and_then(|t| ScenarioFile::from_table(t, &path).map_err(|e| e.to_string()))
                {
                    Ok(file) => {
                        if self.apply_file(file, &path) {
                            self.status = Some(format!("opened {path}"));
                        }
                    }
                    Err(e) => self.error = Some(format!("{path}: {e}")),
                },
                Err(e) => self.error = Some(format!("cannot read {path}: {e}")),
            },
            UiAction::SaveScenario(path) => match self.state.scenario.to_toml_string() {
                Ok(text) => match crate::export::write_atomic(Path::new(&path), text.as_bytes()) {
                    Ok(()) => self.status = Some(format!("saved {path}")),
                    Err(e) => self.error = Some(e.to_string()),
                },
                Err(e) => self.error = Some(format!("cannot write the scenario as TOML: {e}")),
            },
        }
    }

    fn start_sweep(&mut self, from: f64, to: f64, step: f64) {
        if self.sweep.is_some() {
            return;
        }
        let speeds = match SweepConfig::speeds(from, to, step) {
            Ok(s) => s,
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        // Each sweep speed sets its own shaft speed: the animated run's model serves.
        let model = Arc::clone(self.display.model());
        let cfg = SweepConfig {
            speeds_rpm: speeds,
            settle_s: 0.5,
            record_s: 1.0,
            max_freq_hz: LiveSettings::default().max_freq_hz,
            threads: default_threads(),
        };
        let total = cfg.speeds_rpm.len();
        let cancel = Arc::new(AtomicBool::new(false));
        let done = Arc::new(AtomicUsize::new(0));
        let (c2, d2) = (Arc::clone(&cancel), Arc::clone(&done));
        let handle = std::thread::Builder::new()
            .name("ballpass-sweep".into())
            .spawn(move || {
                run_sweep(
                    &model,
                    &cfg,
                    &|d, _| {
                        d2.store(d, Ordering::Relaxed);
                    },
                    &c2,
                )
            })
            .ok();
        self.status = Some(format!("full sweep of {total} speeds started"));
        self.sweep = Some(SweepJob {
            cancel,
            done,
            total,
            handle,
        });
    }

    fn poll_sweep(&mut self) {
        let finished = self
            .sweep
            .as_ref()
            .is_some_and(|j| j.handle.as_ref().is_none_or(|h| h.is_finished()));
        if !finished {
            return;
        }
        let Some(mut job) = self.sweep.take() else {
            return;
        };
        match job.handle.take().map(|h| h.join()) {
            Some(Ok(Ok(r))) => {
                let rows = r
                    .points
                    .into_iter()
                    .map(|p| WaterfallRow {
                        rpm: p.rpm,
                        amplitude_x_m: p.spectrum_x_m,
                        amplitude_y_m: p.spectrum_y_m,
                    })
                    .collect();
                self.status = Some(format!(
                    "full sweep done: resonance x {:.0} rpm, y {:.0} rpm",
                    r.resonance_rpm.x, r.resonance_rpm.y
                ));
                self.analysis
                    .send(Command::ReplaceWaterfall(r.freq_hz, rows));
            }
            Some(Ok(Err(AnalysisError::Cancelled))) => {
                self.status = Some("full sweep cancelled".into());
            }
            Some(Ok(Err(e))) => self.error = Some(format!("full sweep failed: {e}")),
            Some(Err(_)) | None => self.error = Some("the sweep thread stopped".into()),
        }
    }

    fn export_waterfall(&mut self, path: &Path) {
        let w = Arc::clone(&self.last_published.waterfall);
        if w.rows.is_empty() {
            self.error =
                Some("the waterfall is empty: visit some speeds or run a full sweep".into());
            return;
        }
        let r = write_atomic_with(path, |out| -> std::io::Result<()> {
            writeln!(out, "rpm,freq_hz,amplitude_x_m,amplitude_y_m")?;
            for row in &w.rows {
                for (i, f) in w.freq_hz.iter().enumerate() {
                    writeln!(
                        out,
                        "{},{},{:e},{:e}",
                        row.rpm,
                        f,
                        row.amplitude_x_m.get(i).copied().unwrap_or(0.0),
                        row.amplitude_y_m.get(i).copied().unwrap_or(0.0)
                    )?;
                }
            }
            Ok(())
        });
        match r {
            Ok(()) => {
                self.status = Some(format!(
                    "wrote {} ({} speeds)",
                    path.display(),
                    w.rows.len()
                ))
            }
            Err(e) => self.error = Some(format!("{e:#}")),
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
        if let AnalysisRunner::Inline(a, _) = &mut self.analysis {
            a.advance(dt);
        }
        self.poll_sweep();
    }

    /// What the panels show now.
    pub fn panel_data(&mut self, fps: Option<f32>) -> PanelData {
        let p = self.analysis.latest();
        self.last_published = p.clone();
        let error = self.error.clone().or(p.error.clone());
        let contacts = self.display.contacts();
        PanelData {
            scenario_name: self.scenario.name.clone(),
            spectrum: p.spectrum,
            healthy_spectrum: p.healthy_spectrum,
            waterfall: p.waterfall,
            signal: p.signal,
            contacts: contacts.clone(),
            derived: self.derived.clone(),
            scene: Some(
                self.display
                    .scene_snapshot(&self.state.view_options, &contacts),
            ),
            sim_time_s: p.sim_time_s,
            rpm_now: p.rpm_now,
            sweep_progress: self
                .sweep
                .as_ref()
                .map(|j| (j.done.load(Ordering::Relaxed), j.total)),
            fps,
            force_scale_n: self.display.force_scale_n(),
            materials: self.materials.clone(),
            presets: PRESETS.iter().map(|(n, _)| (*n).to_string()).collect(),
            has_defects: !self.state.scenario.defects.is_empty(),
            contact_model: self.scenario.contact_model.as_str().to_string(),
            error,
            status: self.status.clone(),
        }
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

impl Drop for Controller {
    fn drop(&mut self) {
        if let Some(j) = &self.sweep {
            j.cancel.store(true, Ordering::Relaxed);
        }
    }
}

fn with_rpm(s: &Scenario, rpm: f64) -> Scenario {
    let mut s = s.clone();
    s.shaft_speed_rpm = rpm;
    s
}
