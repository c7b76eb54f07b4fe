//! The running simulation behind the app and the headless renderer: a bearing model stepped
//! forward in chunks, a decimated history of the shaft centre, the live spectrum over its last
//! window, the waterfall of visited speeds, and what the analysis publishes for the panels.
//! Knows nothing of wgpu or egui; [`crate::view`] turns it into the renderer's snapshot.

pub mod summary;
pub mod waterfall;

use std::collections::VecDeque;
use std::sync::Arc;

use crate::analysis::decimate::Decimator;
use crate::analysis::spectrum::{SpectrumAnalyzer, SpeedSpectrum};
use crate::physics::modal;
use crate::physics::{BallContact, BearingModel, PhysicsError, Simulation};

pub use summary::ModalSummary;
pub use waterfall::Waterfall;

/// Settings of the live analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveSettings {
    /// Length of the record the live spectrum is computed over, s (default 0.4: 2.5 Hz bins,
    /// fine enough to separate the BPF harmonics and the natural frequencies, short enough that
    /// the spectrum follows a speed change within half a second).
    pub spectrum_window_s: f64,
    /// Interval of the kept samples, s (default 1e-4: every 10th RK4 step after an
    /// anti-aliasing filter passing up to `max_freq_hz`, Nyquist 5 kHz, well above the BPF
    /// harmonics shown).
    pub sample_interval_s: f64,
    /// Highest frequency in the live spectrum and waterfall, Hz (default 1200).
    pub max_freq_hz: f64,
    /// Length of the orbit trail, s (default 0.06: about 13 ball passes at 3050 rpm).
    pub trail_s: f64,
    /// Extra settling after a speed change before a speed's spectrum joins the waterfall, s.
    pub settle_s: f64,
    /// Length of the time signal the panels show, s (default 0.1).
    pub signal_s: f64,
}

impl Default for LiveSettings {
    fn default() -> Self {
        Self {
            spectrum_window_s: 0.4,
            sample_interval_s: 1e-4,
            max_freq_hz: 1200.0,
            trail_s: 0.06,
            settle_s: 0.3,
            signal_s: 0.1,
        }
    }
}

/// What the analysis shows: the live spectrum, the waterfall, the recent signal.
#[derive(Debug, Clone, Default)]
pub struct Published {
    /// The live spectrum.
    pub spectrum: Option<SpeedSpectrum>,
    /// The healthy twin's (a bearing with defects, shown for comparison).
    pub healthy_spectrum: Option<SpeedSpectrum>,
    /// The waterfall.
    pub waterfall: Arc<Waterfall>,
    /// The last [`LiveSettings::signal_s`] of (t, x, y), s and m.
    pub signal: Vec<[f64; 3]>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Speed now, rpm.
    pub rpm_now: f64,
    /// A divergence, if the run stopped.
    pub error: Option<String>,
    /// The analysis runs slower than real time (a very fine step).
    pub lagging: bool,
    /// The live Poincaré section: the state once per ball pass at a fixed cage phase, the
    /// last [`SECTION_POINTS`] since the speed last settled, (x, y, ẋ, ẏ).
    pub section: Vec<[f64; 4]>,
    /// Its periodicity class ([`crate::analysis::poincare::classify`], no λ₁), once it has
    /// enough points.
    pub section_class: Option<String>,
}

/// Points of the live Poincaré section.
pub const SECTION_POINTS: usize = 96;

/// A simulation running forward with its history.
pub struct LiveSim {
    model: Arc<BearingModel>,
    sim: Simulation,
    settings: LiveSettings,
    decimation: usize,
    /// Anti-aliasing decimators of x and y (the kept samples are filtered, not picked).
    filters: [Decimator; 2],
    t: VecDeque<f64>,
    x: VecDeque<f64>,
    y: VecDeque<f64>,
    capacity: usize,
    analyzer: SpectrumAnalyzer,
    steady_since_s: Option<f64>,
    lagging: bool,
    /// The live section and the state and cage phase of the previous step.
    section: VecDeque<[f64; 4]>,
    prev_state: [f64; 4],
    prev_phase: f64,
}

/// The most RK4 steps one [`LiveSim::advance`] takes (about 25 ms here): a frame or an analysis
/// tick never waits longer on the physics.
pub const MAX_STEPS_PER_ADVANCE: usize = 250_000;

impl LiveSim {
    /// Starts at rest at displacement `start_m` (normally the static equilibrium with a ball at
    /// the bottom, which the caller has solved), at shaft speed `rpm`.
    pub fn new(
        model: Arc<BearingModel>,
        start_m: [f64; 2],
        rpm: f64,
        settings: LiveSettings,
    ) -> Self {
        let mut sim = Simulation::with_displacement(Arc::clone(&model), start_m[0], start_m[1]);
        sim.set_shaft_speed_rpm(rpm);
        let decimation = ((settings.sample_interval_s / model.time_step_s).round() as usize).max(1);
        let filter = Decimator::with_factor(decimation, model.time_step_s, settings.max_freq_hz);
        let kept_dt = decimation as f64 * model.time_step_s;
        let capacity =
            ((settings.spectrum_window_s.max(settings.trail_s) / kept_dt).ceil() as usize).max(8);
        Self {
            model,
            sim,
            settings,
            decimation,
            filters: [filter.fresh(), filter],
            t: VecDeque::with_capacity(capacity),
            x: VecDeque::with_capacity(capacity),
            y: VecDeque::with_capacity(capacity),
            capacity,
            analyzer: SpectrumAnalyzer::new(),
            steady_since_s: Some(0.0),
            lagging: false,
            section: VecDeque::with_capacity(SECTION_POINTS),
            prev_state: [start_m[0], start_m[1], 0.0, 0.0],
            prev_phase: f64::NAN,
        }
    }

    /// Starts at the static equilibrium (a ball at the bottom, solved here) at speed `rpm`.
    pub fn at_equilibrium(
        model: Arc<BearingModel>,
        rpm: f64,
        settings: LiveSettings,
    ) -> Result<Self, PhysicsError> {
        let (start, _) = modal::static_equilibrium(&model, 0.0)?;
        Ok(Self::new(model, start, rpm, settings))
    }

    /// Goes on with a patched model of the same bearing (new shaft values), restarted at rest at
    /// `start_m` (its static equilibrium); the time, angles, speeds and history are kept.
    pub fn set_model(&mut self, model: Arc<BearingModel>, start_m: [f64; 2]) {
        self.sim.set_model(Arc::clone(&model));
        self.sim.set_state([start_m[0], start_m[1], 0.0, 0.0]);
        self.model = model;
        self.section.clear();
        self.prev_phase = f64::NAN;
    }

    /// The model.
    pub fn model(&self) -> &Arc<BearingModel> {
        &self.model
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// Mutable simulation (speed changes).
    pub fn sim_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// The settings.
    pub fn settings(&self) -> &LiveSettings {
        &self.settings
    }

    /// Sample interval of the history, s.
    pub fn sample_dt_s(&self) -> f64 {
        self.decimation as f64 * self.model.time_step_s
    }

    /// Advances by `duration_s` of simulated time (rounded to whole steps), at most
    /// [`MAX_STEPS_PER_ADVANCE`] steps a call: with a very fine step the simulation then runs
    /// slower than real time ([`LiveSim::lagging`]) rather than freezing its caller.
    pub fn advance(&mut self, duration_s: f64) -> Result<(), PhysicsError> {
        let wanted = crate::analysis::steps_for(duration_s, self.model.time_step_s);
        let n = wanted.min(MAX_STEPS_PER_ADVANCE);
        self.lagging = wanted > n;
        let target = self.sim.target_shaft_speed_rpm();
        let t_start = self.sim.time_s();
        let was_steady = (self.sim.shaft_speed_rpm() - target).abs() < 0.5;
        let Self {
            sim,
            filters,
            t,
            x,
            y,
            capacity,
            section,
            prev_state,
            prev_phase,
            ..
        } = self;
        let spacing = std::f64::consts::TAU / sim.model().ball_count as f64;
        let dt = sim.model().time_step_s;
        // The section is taken only at a steady speed (a ramp is no stroboscope).
        let steady = was_steady;
        if !steady {
            section.clear();
        }
        // A kept sample is the filter's output centred (len − 1)/2 steps back.
        let delay_s = (filters[0].len() - 1) as f64 * 0.5 * sim.model().time_step_s;
        sim.run(n, |s| {
            let st = s.state();
            let [sx, sy, _, _] = st;
            if steady {
                // A ball-pass period ends when the cage, relative to the outer race, passes a
                // whole ball spacing: the sample is interpolated to that instant.
                let a = s.angles();
                let phase = (a.cage_rad - a.outer_rad).rem_euclid(spacing);
                if phase < *prev_phase {
                    let adv = phase + spacing - *prev_phase;
                    let theta = if adv > 0.0 {
                        (spacing - *prev_phase) / adv
                    } else {
                        1.0
                    };
                    if section.len() == SECTION_POINTS {
                        section.pop_front();
                    }
                    section.push_back(crate::analysis::poincare::interpolate(
                        prev_state, &st, theta, dt,
                    ));
                }
                *prev_phase = phase;
                *prev_state = st;
            }
            let [fx, fy] = filters;
            if let (Some(ox), Some(oy)) = (fx.push(sx), fy.push(sy)) {
                if t.len() == *capacity {
                    t.pop_front();
                    x.pop_front();
                    y.pop_front();
                }
                t.push_back(s.time_s() - delay_s);
                x.push_back(ox);
                y.push_back(oy);
            }
        })?;
        // Track how long the speed has been at its target.
        if (self.sim.shaft_speed_rpm() - target).abs() < 0.5 {
            if self.steady_since_s.is_none() {
                self.steady_since_s = Some(if was_steady {
                    t_start
                } else {
                    self.sim.time_s()
                });
            }
        } else {
            self.steady_since_s = None;
        }
        Ok(())
    }

    /// Whether the last advance was cut short (the simulation runs slower than real time).
    pub fn lagging(&self) -> bool {
        self.lagging
    }

    /// Sets the target speed, reached at the ramp rate.
    pub fn set_target_rpm(&mut self, rpm: f64) {
        if (rpm - self.sim.target_shaft_speed_rpm()).abs() > 1e-9 {
            self.sim.set_target_shaft_speed_rpm(rpm);
            self.steady_since_s = None;
            self.section.clear();
            self.prev_phase = f64::NAN;
        }
    }

    /// Seconds the speed has been steady at its target (0 while ramping).
    pub fn steady_for_s(&self) -> f64 {
        self.steady_since_s
            .map(|t0| self.sim.time_s() - t0)
            .unwrap_or(0.0)
    }

    /// The spectrum of the last window (shorter at the start of a run).
    pub fn spectrum(&mut self) -> SpeedSpectrum {
        let dt = self.sample_dt_s();
        let want = ((self.settings.spectrum_window_s / dt).round() as usize).min(self.x.len());
        let start = self.x.len() - want;
        let xs: Vec<f64> = self.x.range(start..).copied().collect();
        let ys: Vec<f64> = self.y.range(start..).copied().collect();
        let rpm = self.sim.shaft_speed_rpm();
        let bpf = self
            .model
            .kinematics
            .frequencies(rpm, self.model.outer_rpm())
            .bpf_hz;
        SpeedSpectrum::analyse(
            &mut self.analyzer,
            &xs,
            &ys,
            dt,
            rpm,
            bpf,
            self.sim.time_s(),
            self.settings.max_freq_hz,
        )
    }

    /// The current spectrum as a waterfall row, once the speed has been steady for the settling
    /// time plus a full window (so the row is a steady-state spectrum).
    pub fn waterfall_row(&mut self) -> Option<SpeedSpectrum> {
        if self.steady_for_s() < self.settings.settle_s + self.settings.spectrum_window_s {
            return None;
        }
        Some(self.spectrum())
    }

    /// The last `duration_s` of (t, x, y), s and m.
    pub fn recent(&self, duration_s: f64) -> Vec<[f64; 3]> {
        let n = ((duration_s / self.sample_dt_s()).round() as usize).min(self.x.len());
        let start = self.x.len() - n;
        (start..self.x.len())
            .map(|i| [self.t[i], self.x[i], self.y[i]])
            .collect()
    }

    /// Mean of (x, y) over the kept history, m.
    pub fn mean_displacement_m(&self) -> [f64; 2] {
        let n = self.x.len().max(1) as f64;
        [
            self.x.iter().sum::<f64>() / n,
            self.y.iter().sum::<f64>() / n,
        ]
    }

    /// Per-ball contact state now.
    pub fn contacts(&self) -> Vec<BallContact> {
        self.sim.ball_contacts()
    }

    /// The live section's points and, with at least 24, their class (the scale is the
    /// recent displacement's peak-to-peak; no λ₁, so motion without a period is
    /// "aperiodic").
    pub fn section(&self) -> (Vec<[f64; 4]>, Option<String>) {
        let pts: Vec<[f64; 4]> = self.section.iter().copied().collect();
        let class = (pts.len() >= 24).then(|| {
            let ptp = |v: &VecDeque<f64>| {
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &q| {
                        (a.min(q), b.max(q))
                    });
                (hi - lo).max(0.0)
            };
            let period = crate::analysis::poincare::strobe_period_s(
                &self.model,
                self.sim.shaft_speed_rpm(),
                crate::analysis::poincare::Strobe::BallPass,
            )
            .unwrap_or(1.0);
            crate::analysis::poincare::classify(&pts, [ptp(&self.x), ptp(&self.y)], period, None)
                .label()
        });
        (pts, class)
    }

    /// What this simulation shows as the analysis: its spectrum, `waterfall`, its recent signal
    /// (the headless renderer's analysis and animation are this one simulation; the app's
    /// worker publishes its own this way).
    pub fn publish(&mut self, waterfall: Arc<Waterfall>) -> Published {
        let (section, section_class) = self.section();
        Published {
            spectrum: Some(self.spectrum()),
            healthy_spectrum: None,
            waterfall,
            signal: self.recent(self.settings.signal_s),
            sim_time_s: self.sim.time_s(),
            rpm_now: self.sim.shaft_speed_rpm(),
            error: None,
            lagging: self.lagging,
            section,
            section_class,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn live() -> LiveSim {
        let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("preset");
        let m = Arc::new(BearingModel::new(&s.assembly).expect("model"));
        LiveSim::at_equilibrium(m, s.shaft_speed_rpm, LiveSettings::default()).expect("live")
    }

    /// After a speed change the live spectrum's strongest line moves to the new BPF within the
    /// ramp time plus one window (the target: within about a second): 3050 → 2000 rpm at
    /// 4000 rpm/s is 0.26 s of ramp, then 0.5 s of window.
    #[test]
    fn spectrum_follows_a_speed_change() {
        let mut live = live();
        live.advance(0.6).expect("run");
        let before = live.spectrum();
        let f0 = before.strongest_x_hz().expect("line");
        assert!(
            (f0 - before.bpf_hz).abs() <= 2.0,
            "{f0} vs {}",
            before.bpf_hz
        );
        live.set_target_rpm(2000.0);
        live.advance(0.27 + 0.55).expect("run");
        let after = live.spectrum();
        assert!((after.rpm - 2000.0).abs() < 1e-6);
        let f1 = after.strongest_x_hz().expect("line");
        assert!((f1 - after.bpf_hz).abs() <= 2.0, "{f1} vs {}", after.bpf_hz);
        assert!((after.bpf_hz - 139.35).abs() < 0.01, "{}", after.bpf_hz);
    }

    /// A waterfall row appears only once the speed has been steady for settle + window (0.8 s),
    /// and not while the speed ramps.
    #[test]
    fn waterfall_rows_wait_for_steady_state() {
        let mut live = live();
        live.advance(0.5).expect("run");
        assert!(live.waterfall_row().is_none(), "0.5 s < settle + window");
        live.advance(0.4).expect("run");
        let row = live.waterfall_row().expect("row");
        assert_eq!(row.x_m.len(), row.y_m.len());
        assert!((row.rpm - 3050.0).abs() < 1e-9);
        live.set_target_rpm(2500.0);
        live.advance(0.1).expect("run");
        assert!(live.waterfall_row().is_none(), "ramping");
    }
}
