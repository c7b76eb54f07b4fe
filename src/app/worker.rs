//! The analysis that feeds the spectrum: a [`LiveSim`] run at full rate (real time, whatever
//! the animation's slow motion), its spectrum, the waterfall of visited speeds and, for a bearing
//! with defects, a healthy twin for comparison. It runs on its own thread in the app
//! ([`Worker`]) or inline in tests ([`Analysis::advance`]).

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::live::{LiveSettings, LiveSim, LiveSpectrum, Waterfall, WaterfallRow};
use crate::scenario::Scenario;

/// Commands to the analysis.
#[derive(Debug, Clone)]
pub enum Command {
    /// Run this scenario (and, when it has defects, this healthy twin).
    SetScenario(Box<Scenario>, Option<Box<Scenario>>),
    /// Target speed, rpm.
    SetTargetRpm(f64),
    /// Ramp rate, rpm/s.
    SetRamp(f64),
    /// Restart from the static equilibrium.
    Reset,
    /// Replace the waterfall (a finished full sweep).
    ReplaceWaterfall(Vec<f64>, Vec<WaterfallRow>),
    /// Forget the waterfall.
    ClearWaterfall,
    /// Stop the thread.
    Quit,
}

/// What the analysis shows.
#[derive(Debug, Clone, Default)]
pub struct Published {
    /// The live spectrum.
    pub spectrum: Option<LiveSpectrum>,
    /// The healthy twin's.
    pub healthy_spectrum: Option<LiveSpectrum>,
    /// The waterfall.
    pub waterfall: Arc<Waterfall>,
    /// The last 0.1 s of (t, x, y).
    pub signal: Vec<[f64; 3]>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Speed now, rpm.
    pub rpm_now: f64,
    /// A divergence, if the run stopped.
    pub error: Option<String>,
}

/// The analysis state.
pub struct Analysis {
    live: Option<LiveSim>,
    healthy: Option<LiveSim>,
    waterfall: Waterfall,
    target_rpm: f64,
    ramp: f64,
    error: Option<String>,
    scenario: Option<(Scenario, Option<Scenario>)>,
}

impl Analysis {
    /// Starts with a scenario.
    pub fn new(scenario: &Scenario, healthy: Option<&Scenario>) -> Self {
        let mut a = Self {
            live: None,
            healthy: None,
            waterfall: Waterfall::default(),
            target_rpm: scenario.shaft_speed_rpm,
            ramp: crate::physics::dynamics::DEFAULT_RAMP_RPM_PER_S,
            error: None,
            scenario: None,
        };
        a.set_scenario(scenario.clone(), healthy.cloned());
        a
    }

    fn set_scenario(&mut self, s: Scenario, healthy: Option<Scenario>) {
        let start = |sc: &Scenario, rpm: f64, ramp: f64| -> Result<LiveSim, String> {
            let mut sc = sc.clone();
            sc.shaft_speed_rpm = rpm;
            let mut l = LiveSim::new(sc, LiveSettings::default()).map_err(|e| e.to_string())?;
            l.sim_mut().set_ramp_rpm_per_s(ramp);
            Ok(l)
        };
        // Keep the current speed across scenario changes.
        let rpm = self
            .live
            .as_ref()
            .map(|l| l.sim().shaft_speed_rpm())
            .unwrap_or(self.target_rpm);
        match start(&s, rpm, self.ramp) {
            Ok(mut l) => {
                l.set_target_rpm(self.target_rpm);
                self.live = Some(l);
                self.error = None;
            }
            Err(e) => {
                self.live = None;
                self.error = Some(e);
            }
        }
        self.healthy = healthy.as_ref().and_then(|h| {
            start(h, rpm, self.ramp).ok().map(|mut l| {
                l.set_target_rpm(self.target_rpm);
                l
            })
        });
        self.scenario = Some((s, healthy));
    }

    /// Carries out a command.
    pub fn command(&mut self, c: Command) {
        match c {
            Command::SetScenario(s, h) => {
                // A new bearing makes the old waterfall meaningless.
                self.waterfall.clear();
                self.set_scenario(*s, h.map(|b| *b));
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
                if let Some((s, h)) = self.scenario.take() {
                    self.live = None;
                    self.set_scenario(s, h);
                }
            }
            Command::ReplaceWaterfall(f, rows) => self.waterfall.replace(f, rows),
            Command::ClearWaterfall => self.waterfall.clear(),
            Command::Quit => {}
        }
    }

    /// Advances by `sim_s` of simulated time; adds the current speed to the waterfall once it is
    /// steady. A divergence stops the run (shown as an error) until the next scenario or reset.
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
        let known = self
            .waterfall
            .rows
            .iter()
            .any(|r| (r.rpm - rpm).abs() < 5.0);
        if !known && let Some((f, row)) = l.waterfall_row() {
            self.waterfall.insert(&f, row);
        }
    }

    /// What to show now.
    pub fn publish(&mut self, waterfall: &mut Arc<Waterfall>) -> Published {
        if waterfall.version != self.waterfall.version
            || waterfall.rows.len() != self.waterfall.rows.len()
        {
            *waterfall = Arc::new(self.waterfall.clone());
        }
        match &mut self.live {
            Some(l) => Published {
                spectrum: Some(l.spectrum()),
                healthy_spectrum: self.healthy.as_mut().map(|h| h.spectrum()),
                waterfall: Arc::clone(waterfall),
                signal: l.recent(0.1),
                sim_time_s: l.sim().time_s(),
                rpm_now: l.sim().shaft_speed_rpm(),
                error: self.error.clone(),
            },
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
const PUBLISH: Duration = Duration::from_millis(40);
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
