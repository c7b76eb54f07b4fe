//! The analysis that feeds the spectrum: a [`LiveSim`] run at full rate (real time, whatever the
//! animation's slow motion), its spectrum, the waterfall of visited speeds and, for a bearing
//! with defects, a healthy twin for comparison. It runs on its own thread in the app
//! ([`Worker`]) or inline in tests ([`Analysis::advance`]). It is given models, built once by
//! the controller and shared with it (`Arc`), never scenarios to build itself.

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::analysis::spectrum::SpeedSpectrum;
use crate::physics::BearingModel;
use crate::sim::{LiveSettings, LiveSim, Published, Waterfall};

/// The models the analysis runs and where they start.
#[derive(Debug, Clone)]
pub struct Models {
    /// The bearing.
    pub model: Arc<BearingModel>,
    /// Its healthy twin, when it has defects.
    pub healthy: Option<Arc<BearingModel>>,
    /// The static equilibrium both start from, m.
    pub start_m: [f64; 2],
}

/// Commands to the analysis.
#[derive(Debug, Clone)]
pub enum Command {
    /// Run these models. `patched`: the same bearing with new shaft values (the simulations go
    /// on from the new equilibrium); otherwise a new bearing (they restart). Either way the
    /// waterfall, which belonged to the old values, is cleared.
    SetModels(Models, bool),
    /// Target speed, rpm.
    SetTargetRpm(f64),
    /// Ramp rate, rpm/s.
    SetRamp(f64),
    /// Restart from the static equilibrium.
    Reset,
    /// Replace the waterfall (a finished full sweep).
    ReplaceWaterfall(Vec<SpeedSpectrum>),
    /// Forget the waterfall.
    ClearWaterfall,
    /// Stop the thread.
    Quit,
}

/// The analysis state.
pub struct Analysis {
    live: Option<LiveSim>,
    healthy: Option<LiveSim>,
    waterfall: Waterfall,
    target_rpm: f64,
    ramp: f64,
    error: Option<String>,
    models: Models,
}

impl Analysis {
    /// Starts `models` at `rpm` (ramp `ramp_rpm_per_s`).
    pub fn new(models: Models, rpm: f64, ramp_rpm_per_s: f64) -> Self {
        let mut a = Self {
            live: None,
            healthy: None,
            waterfall: Waterfall::default(),
            target_rpm: rpm,
            ramp: ramp_rpm_per_s,
            error: None,
            models,
        };
        a.restart(rpm);
        a
    }

    fn start(&self, model: &Arc<BearingModel>, rpm: f64) -> LiveSim {
        let mut l = LiveSim::new(
            Arc::clone(model),
            self.models.start_m,
            rpm,
            LiveSettings::default(),
        );
        l.sim_mut().set_ramp_rpm_per_s(self.ramp);
        l.set_target_rpm(self.target_rpm);
        l
    }

    /// (Re)starts the simulations at `rpm` from the models' equilibrium.
    fn restart(&mut self, rpm: f64) {
        self.live = Some(self.start(&self.models.model, rpm));
        self.healthy = self.models.healthy.as_ref().map(|h| self.start(h, rpm));
        self.error = None;
    }

    /// The current speed (of the running simulation, else the target).
    fn rpm_now(&self) -> f64 {
        self.live
            .as_ref()
            .map(|l| l.sim().shaft_speed_rpm())
            .unwrap_or(self.target_rpm)
    }

    /// Carries out a command.
    pub fn command(&mut self, c: Command) {
        match c {
            Command::SetModels(models, patched) => {
                self.waterfall.clear();
                let rpm = self.rpm_now();
                self.models = models;
                match (&mut self.live, patched) {
                    (Some(l), true) => {
                        l.set_model(Arc::clone(&self.models.model), self.models.start_m);
                        match (&mut self.healthy, &self.models.healthy) {
                            (Some(h), Some(m)) => h.set_model(Arc::clone(m), self.models.start_m),
                            _ => {
                                self.healthy =
                                    self.models.healthy.as_ref().map(|h| self.start(h, rpm))
                            }
                        }
                    }
                    _ => self.restart(rpm),
                }
            }
            Command::SetTargetRpm(r) => {
                self.target_rpm = r;
                for l in self.live.iter_mut().chain(self.healthy.iter_mut()) {
                    l.set_target_rpm(r);
                }
            }
            Command::SetRamp(r) => {
                self.ramp = r;
                for l in self.live.iter_mut().chain(self.healthy.iter_mut()) {
                    l.sim_mut().set_ramp_rpm_per_s(r);
                }
            }
            Command::Reset => {
                let rpm = self.target_rpm;
                self.restart(rpm);
            }
            Command::ReplaceWaterfall(rows) => self.waterfall.replace(rows),
            Command::ClearWaterfall => self.waterfall.clear(),
            Command::Quit => {}
        }
    }

    /// Advances by `sim_s` of simulated time; adds the current speed to the waterfall once it is
    /// steady. A divergence stops the run (shown as an error) until the next model or reset.
    pub fn advance(&mut self, sim_s: f64) {
        let Some(l) = &mut self.live else { return };
        if let Err(e) = l.advance(sim_s) {
            self.error = Some(format!("{e} (change the settings or press reset)"));
            self.live = None;
            return;
        }
        if let Some(h) = &mut self.healthy
            && h.advance(sim_s).is_err()
        {
            self.healthy = None;
        }
        // Each visited speed joins the waterfall once, when it has been steady long enough.
        let rpm = l.sim().shaft_speed_rpm();
        if !self.waterfall.has_speed(rpm)
            && let Some(row) = l.waterfall_row()
        {
            self.waterfall.insert(row);
        }
    }

    /// What to show now; `waterfall` is the last published copy, replaced when it changed.
    pub fn publish(&mut self, waterfall: &mut Arc<Waterfall>) -> Published {
        if waterfall.version != self.waterfall.version
            || waterfall.rows.len() != self.waterfall.rows.len()
        {
            *waterfall = Arc::new(self.waterfall.clone());
        }
        match &mut self.live {
            Some(l) => {
                let mut p = l.publish(Arc::clone(waterfall));
                p.healthy_spectrum = self.healthy.as_mut().map(|h| h.spectrum());
                p.error = self.error.clone();
                p
            }
            None => Published {
                waterfall: Arc::clone(waterfall),
                error: self.error.clone(),
                ..Default::default()
            },
        }
    }
}

/// The analysis on its own thread, stepped in real time.
pub struct Worker {
    tx: Sender<Command>,
    shared: Arc<Mutex<Published>>,
    handle: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread.
    pub fn spawn(analysis: Analysis) -> Self {
        let (tx, rx) = channel();
        let shared = Arc::new(Mutex::new(Published::default()));
        let out = Arc::clone(&shared);
        let handle = std::thread::Builder::new()
            .name("ballpass-analysis".into())
            .spawn(move || worker_loop(analysis, rx, out))
            .ok();
        Self { tx, shared, handle }
    }

    /// Sends a command.
    pub fn send(&self, c: Command) {
        let _ = self.tx.send(c);
    }

    /// The latest published data.
    pub fn latest(&self) -> Published {
        self.shared.lock().map(|p| p.clone()).unwrap_or_default()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.tx.send(Command::Quit);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Publishing interval: the spectrum shown is at most this old (plus its window).
pub const PUBLISH: Duration = Duration::from_millis(40);
/// Simulation tick: the thread sleeps between ticks.
const TICK: Duration = Duration::from_millis(8);

fn worker_loop(mut a: Analysis, rx: Receiver<Command>, out: Arc<Mutex<Published>>) {
    let mut last = Instant::now();
    let mut last_publish = Instant::now() - PUBLISH;
    let mut waterfall = Arc::new(Waterfall::default());
    loop {
        loop {
            match rx.try_recv() {
                Ok(Command::Quit) | Err(TryRecvError::Disconnected) => return,
                Ok(c) => a.command(c),
                Err(TryRecvError::Empty) => break,
            }
        }
        let now = Instant::now();
        // Real time, but never more than 0.1 s at once (after a stall the analysis skips ahead
        // rather than racing to catch up).
        let dt = (now - last).as_secs_f64().min(0.1);
        last = now;
        a.advance(dt);
        if now - last_publish >= PUBLISH {
            let p = a.publish(&mut waterfall);
            if let Ok(mut o) = out.lock() {
                *o = p;
            }
            last_publish = now;
        }
        let spent = now.elapsed();
        if spent < TICK {
            std::thread::sleep(TICK - spent);
        }
    }
}
