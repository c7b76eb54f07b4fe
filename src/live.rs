//! The running simulation behind the app and the headless renderer: a bearing model stepped
//! forward in chunks, a decimated history of the shaft centre, the live spectrum over its last
//! window, the waterfall of visited speeds, and the plain snapshots the renderer and the panels
//! draw. Knows nothing of wgpu or egui.

use std::collections::VecDeque;
use std::sync::Arc;

use crate::analysis::spectrum::{SpectrumAnalyzer, Window, amplitude_at};
use crate::physics::kinematics::CharacteristicFrequencies;
use crate::physics::modal::{self, Xy};
use crate::physics::plastic::Regime;
use crate::physics::{BallContact, BearingModel, PhysicsError, Simulation};
use crate::render::scene::{BearingDims, DefectMark, SceneSnapshot};
use crate::scenario::{DefectKind, Scenario};

/// Settings of the live analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveSettings {
    /// Length of the record the live spectrum is computed over, s (default 0.4: 2.5 Hz bins,
    /// fine enough to separate the BPF harmonics and the natural frequencies, short enough that
    /// the spectrum follows a speed change within half a second).
    pub spectrum_window_s: f64,
    /// Interval of the kept samples, s (default 1e-4: every 10th RK4 step, Nyquist 5 kHz, well
    /// above the BPF harmonics shown).
    pub sample_interval_s: f64,
    /// Highest frequency in the live spectrum and waterfall, Hz (default 1200).
    pub max_freq_hz: f64,
    /// Length of the orbit trail, s (default 0.06: about 13 ball passes at 3050 rpm).
    pub trail_s: f64,
    /// Extra settling after a speed change before a speed's spectrum joins the waterfall, s.
    pub settle_s: f64,
}

impl Default for LiveSettings {
    fn default() -> Self {
        Self {
            spectrum_window_s: 0.4,
            sample_interval_s: 1e-4,
            max_freq_hz: 1200.0,
            trail_s: 0.06,
            settle_s: 0.3,
        }
    }
}

/// The live spectrum at one moment.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LiveSpectrum {
    /// Bin frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// Amplitude of x, m.
    pub amplitude_x_m: Vec<f64>,
    /// Amplitude of y, m.
    pub amplitude_y_m: Vec<f64>,
    /// Shaft speed at the end of the record, rpm.
    pub rpm: f64,
    /// Ball pass frequency at that speed, Hz.
    pub bpf_hz: f64,
    /// Amplitude at exactly the BPF, m.
    pub amplitude_at_bpf_m: Xy,
    /// Simulated time at the end of the record, s.
    pub sim_time_s: f64,
}

impl LiveSpectrum {
    /// Frequency of the strongest line of x above 5 Hz, Hz.
    pub fn strongest_x_hz(&self) -> Option<f64> {
        self.freq_hz
            .iter()
            .zip(&self.amplitude_x_m)
            .filter(|(f, _)| **f > 5.0)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(f, _)| *f)
    }
}

/// One speed of the waterfall.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallRow {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// x spectrum on the waterfall's grid, m.
    pub amplitude_x_m: Vec<f64>,
    /// y spectrum, m.
    pub amplitude_y_m: Vec<f64>,
}

/// The waterfall: spectra by speed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Waterfall {
    /// Frequency grid, Hz.
    pub freq_hz: Vec<f64>,
    /// Rows sorted by speed.
    pub rows: Vec<WaterfallRow>,
    /// Bumped on every change (for caching the drawn image).
    pub version: u64,
}

impl Waterfall {
    /// Adds or replaces the row at `row.rpm` (rows within 5 rpm are the same speed). A row on
    /// another frequency grid (the live spectrum's 0.4 s window against a sweep's 1 s record) is
    /// resampled onto the waterfall's grid, taking the largest source bin within each target
    /// bin, so that lines keep their amplitude.
    pub fn insert(&mut self, freq_hz: &[f64], mut row: WaterfallRow) {
        if self.rows.is_empty() || self.freq_hz.is_empty() {
            self.freq_hz = freq_hz.to_vec();
        } else if self.freq_hz.len() != freq_hz.len() {
            row.amplitude_x_m = resample_max(freq_hz, &row.amplitude_x_m, &self.freq_hz);
            row.amplitude_y_m = resample_max(freq_hz, &row.amplitude_y_m, &self.freq_hz);
        }
        match self.rows.iter_mut().find(|r| (r.rpm - row.rpm).abs() < 5.0) {
            Some(r) => *r = row,
            None => {
                self.rows.push(row);
                self.rows.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
            }
        }
        self.version += 1;
    }

    /// Replaces everything (a finished full sweep).
    pub fn replace(&mut self, freq_hz: Vec<f64>, rows: Vec<WaterfallRow>) {
        self.freq_hz = freq_hz;
        self.rows = rows;
        self.version += 1;
    }

    /// Clears the waterfall.
    pub fn clear(&mut self) {
        self.rows.clear();
        self.version += 1;
    }
}

/// Resamples a spectrum from the grid `from` onto the grid `to` (both uniform from 0 Hz): each
/// target bin takes the largest source value within half a target bin of it (or the nearest
/// source bin when the source is coarser).
pub fn resample_max(from: &[f64], values: &[f64], to: &[f64]) -> Vec<f64> {
    let df_from = if from.len() > 1 {
        from[1] - from[0]
    } else {
        1.0
    };
    let df_to = if to.len() > 1 { to[1] - to[0] } else { 1.0 };
    to.iter()
        .map(|&f| {
            let lo = ((f - 0.5 * df_to) / df_from).ceil().max(0.0) as usize;
            let hi = ((f + 0.5 * df_to) / df_from).floor().max(0.0) as usize;
            let hi = hi.min(values.len().saturating_sub(1));
            if lo <= hi {
                values[lo..=hi].iter().copied().fold(0.0, f64::max)
            } else {
                let i =
                    ((f / df_from).round().max(0.0) as usize).min(values.len().saturating_sub(1));
                values.get(i).copied().unwrap_or(0.0)
            }
        })
        .collect()
}

/// Quantities derived from the scenario, shown in the app and updated at once on every change.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// Series contact stiffness K, N/m^1.5.
    pub stiffness_n_per_m1_5: f64,
    /// Natural frequencies with a ball at the bottom, Hz.
    pub natural_frequencies_hz: Xy,
    /// Their ranges over one ball-pass period, Hz.
    pub range_hz: (Xy, Xy),
    /// Static deflection, m.
    pub static_deflection_m: Xy,
    /// Most loaded ball at static equilibrium.
    pub most_loaded: Option<BallContact>,
    /// Characteristic frequencies at the target speed.
    pub frequencies: CharacteristicFrequencies,
    /// Speeds at which the BPF crosses the natural frequencies, rpm.
    pub critical_rpm: Xy,
    /// BPF per rpm of shaft speed with the outer race fixed, Hz/rpm.
    pub bpf_hz_per_rpm: f64,
    /// Critical loads of the inner and outer contacts, N.
    pub critical_load_n: Xy,
    /// "indentation" or "flattening" per contact.
    pub plastic_model: (String, String),
}

impl Derived {
    /// Computes everything at speed `rpm` (a few milliseconds).
    pub fn compute(model: &BearingModel, rpm: f64, outer_rpm: f64) -> Result<Self, PhysicsError> {
        let p = modal::analyse_at(model, 0.0)?;
        let range = modal::range_over_ball_pass(model, 24)?;
        let k = &model.kinematics;
        let f = p.natural_frequencies_hz;
        Ok(Self {
            stiffness_n_per_m1_5: model.contacts.stiffness_n_per_m1_5,
            natural_frequencies_hz: f,
            range_hz: range,
            static_deflection_m: p.static_deflection_m,
            most_loaded: p.most_loaded_ball,
            frequencies: k.frequencies(rpm, outer_rpm),
            critical_rpm: Xy {
                x: k.rpm_for_bpf(f.x),
                y: k.rpm_for_bpf(f.y),
            },
            bpf_hz_per_rpm: k.frequencies(1.0, 0.0).bpf_hz,
            critical_load_n: Xy {
                x: model.contacts.inner_yield.critical_load_n,
                y: model.contacts.outer_yield.critical_load_n,
            },
            plastic_model: (
                model.contacts.inner_yield.model.as_str().to_string(),
                model.contacts.outer_yield.model.as_str().to_string(),
            ),
        })
    }
}

/// How balls are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BallColoring {
    /// By contact regime (δ/δc).
    #[default]
    Regime,
    /// By contact force.
    Force,
}

/// What the 3D view shows besides the state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ViewOptions {
    /// Magnification of the shaft's displacement (the motion is micrometres).
    pub magnification: f32,
    /// Magnification of the orbit trail about its mean.
    pub orbit_magnification: f32,
    /// Ball colouring.
    pub coloring: BallColoring,
    /// Cut the rings open.
    pub section: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            magnification: 40.0,
            orbit_magnification: 3000.0,
            coloring: BallColoring::Regime,
            section: false,
        }
    }
}

/// sRGB colour of a regime (also the legend's).
pub fn regime_color(r: Regime) -> [f32; 4] {
    match r {
        Regime::Unloaded => [0.55, 0.57, 0.62, 1.0],
        Regime::Elastic => [0.20, 0.78, 0.32, 1.0],
        Regime::SubsurfacePlastic => [0.98, 0.85, 0.15, 1.0],
        Regime::ElasticPlastic => [0.98, 0.52, 0.10, 1.0],
        Regime::FullyPlastic => [0.92, 0.15, 0.15, 1.0],
    }
}

/// sRGB colour for a force as a fraction of the scale (0–1): dark blue → cyan → yellow → red.
pub fn force_color(fraction: f64) -> [f32; 4] {
    let [r, g, b] = color_ramp(
        &[
            (0.0, [0.12, 0.14, 0.45]),
            (0.35, [0.10, 0.65, 0.85]),
            (0.7, [0.95, 0.90, 0.20]),
            (1.0, [0.95, 0.20, 0.10]),
        ],
        fraction as f32,
    );
    [r, g, b, 1.0]
}

/// Piecewise-linear colour map through `stops` (position in [0, 1], sRGB), at `t` (clamped).
pub fn color_ramp(stops: &[(f32, [f32; 3])], t: f32) -> [f32; 3] {
    let t = t.clamp(0.0, 1.0);
    for w in stops.windows(2) {
        let (t0, a) = w[0];
        let (t1, b) = w[1];
        if t <= t1 {
            let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
            return std::array::from_fn(|k| a[k] + u * (b[k] - a[k]));
        }
    }
    stops.last().map_or([1.0; 3], |s| s.1)
}

/// A simulation running forward with its history.
pub struct LiveSim {
    scenario: Scenario,
    model: Arc<BearingModel>,
    sim: Simulation,
    settings: LiveSettings,
    decimation: usize,
    counter: usize,
    t: VecDeque<f64>,
    x: VecDeque<f64>,
    y: VecDeque<f64>,
    capacity: usize,
    analyzer: SpectrumAnalyzer,
    steady_since_s: Option<f64>,
    /// Force scale for colouring: twice the static most loaded ball's load, N.
    force_scale_n: f64,
}

impl LiveSim {
    /// Starts at the static equilibrium (a ball at the bottom) at the scenario's speed.
    pub fn new(scenario: Scenario, settings: LiveSettings) -> Result<Self, PhysicsError> {
        let model = Arc::new(BearingModel::new(&scenario)?);
        let ([x0, y0], _) = modal::static_equilibrium(&model, 0.0)?;
        let mut sim = Simulation::with_displacement(Arc::clone(&model), x0, y0);
        sim.set_shaft_speed_rpm(scenario.shaft_speed_rpm);
        let decimation = ((settings.sample_interval_s / model.time_step_s).round() as usize).max(1);
        let kept_dt = decimation as f64 * model.time_step_s;
        let capacity =
            ((settings.spectrum_window_s.max(settings.trail_s) / kept_dt).ceil() as usize).max(8);
        let force_scale_n = modal::analyse_at(&model, 0.0)
            .ok()
            .and_then(|p| p.most_loaded_ball)
            .map(|b| 2.0 * b.load_n)
            .filter(|f| *f > 0.0)
            .unwrap_or(1.0);
        Ok(Self {
            scenario,
            model,
            sim,
            settings,
            decimation,
            counter: 0,
            t: VecDeque::with_capacity(capacity),
            x: VecDeque::with_capacity(capacity),
            y: VecDeque::with_capacity(capacity),
            capacity,
            analyzer: SpectrumAnalyzer::new(),
            steady_since_s: Some(0.0),
            force_scale_n,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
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

    /// Sample interval of the history, s.
    pub fn sample_dt_s(&self) -> f64 {
        self.decimation as f64 * self.model.time_step_s
    }

    /// Advances by `duration_s` of simulated time (rounded to whole steps).
    pub fn advance(&mut self, duration_s: f64) -> Result<(), PhysicsError> {
        let n = crate::analysis::steps_for(duration_s, self.model.time_step_s);
        let target = self.sim.target_shaft_speed_rpm();
        let t_start = self.sim.time_s();
        let was_steady = (self.sim.shaft_speed_rpm() - target).abs() < 0.5;
        let Self {
            sim,
            decimation,
            counter,
            t,
            x,
            y,
            capacity,
            ..
        } = self;
        sim.run(n, |s| {
            *counter += 1;
            if *counter >= *decimation {
                *counter = 0;
                if t.len() == *capacity {
                    t.pop_front();
                    x.pop_front();
                    y.pop_front();
                }
                let [sx, sy, _, _] = s.state();
                t.push_back(s.time_s());
                x.push_back(sx);
                y.push_back(sy);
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

    /// Sets the target speed, reached at the ramp rate.
    pub fn set_target_rpm(&mut self, rpm: f64) {
        if (rpm - self.sim.target_shaft_speed_rpm()).abs() > 1e-9 {
            self.sim.set_target_shaft_speed_rpm(rpm);
            self.steady_since_s = None;
        }
    }

    /// Seconds the speed has been steady at its target (0 while ramping).
    pub fn steady_for_s(&self) -> f64 {
        self.steady_since_s
            .map(|t0| self.sim.time_s() - t0)
            .unwrap_or(0.0)
    }

    /// The spectrum of the last window (shorter at the start of a run).
    pub fn spectrum(&mut self) -> LiveSpectrum {
        let dt = self.sample_dt_s();
        let want = ((self.settings.spectrum_window_s / dt).round() as usize).min(self.x.len());
        let start = self.x.len() - want;
        let xs: Vec<f64> = self.x.range(start..).copied().collect();
        let ys: Vec<f64> = self.y.range(start..).copied().collect();
        let rpm = self.sim.shaft_speed_rpm();
        let outer = self.scenario.outer_race_speed_rpm;
        let bpf = self.model.kinematics.frequencies(rpm, outer).bpf_hz;
        let fmax = self.settings.max_freq_hz;
        let sx = self
            .analyzer
            .amplitude_spectrum(&xs, dt, Window::Hann, true, Some(fmax));
        let sy = self
            .analyzer
            .amplitude_spectrum(&ys, dt, Window::Hann, true, Some(fmax));
        LiveSpectrum {
            freq_hz: sx.freq_hz,
            amplitude_x_m: sx.amplitude,
            amplitude_y_m: sy.amplitude,
            rpm,
            bpf_hz: bpf,
            amplitude_at_bpf_m: Xy {
                x: amplitude_at(&xs, dt, bpf, Window::Hann),
                y: amplitude_at(&ys, dt, bpf, Window::Hann),
            },
            sim_time_s: self.sim.time_s(),
        }
    }

    /// The current spectrum as a waterfall row, once the speed has been steady for the settling
    /// time plus a full window (so the row is a steady-state spectrum).
    pub fn waterfall_row(&mut self) -> Option<(Vec<f64>, WaterfallRow)> {
        if self.steady_for_s() < self.settings.settle_s + self.settings.spectrum_window_s {
            return None;
        }
        let s = self.spectrum();
        Some((
            s.freq_hz,
            WaterfallRow {
                rpm: s.rpm,
                amplitude_x_m: s.amplitude_x_m,
                amplitude_y_m: s.amplitude_y_m,
            },
        ))
    }

    /// The last `duration_s` of (t, x, y), s and m.
    pub fn recent(&self, duration_s: f64) -> Vec<[f64; 3]> {
        let n = ((duration_s / self.sample_dt_s()).round() as usize).min(self.x.len());
        let start = self.x.len() - n;
        (start..self.x.len())
            .map(|i| [self.t[i], self.x[i], self.y[i]])
            .collect()
    }

    /// Mean of (x, y) over the spectrum window, m.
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

    /// The renderer's snapshot of the state now; `contacts` are [`Self::contacts`] (computed
    /// once per frame by the caller, who shows them in the contact table too).
    pub fn scene_snapshot(&self, view: &ViewOptions, contacts: &[BallContact]) -> SceneSnapshot {
        let g = &self.scenario.geometry;
        let mm = |m: f64| (m * 1e3) as f32;
        let ball_colors = contacts
            .iter()
            .map(|b| match view.coloring {
                BallColoring::Regime => regime_color(b.regime),
                BallColoring::Force => force_color(b.load_n / self.force_scale_n),
            })
            .collect();
        // Model (x down, y right) → world (x = y, y = −x), mm, magnified.
        let to_world = |x: f64, y: f64, mag: f32| [mm(y) * mag, -mm(x) * mag];
        let [x, y, _, _] = self.sim.state();
        let mean = self.mean_displacement_m();
        let centre = to_world(mean[0], mean[1], view.magnification);
        let recent = self.recent(self.settings.trail_s);
        let orbit_mag = self.orbit_magnification_used(view.orbit_magnification, &recent, mean);
        let trail = recent
            .iter()
            .map(|p| {
                let d = to_world(p[1] - mean[0], p[2] - mean[1], orbit_mag);
                [centre[0] + d[0], centre[1] + d[1]]
            })
            .collect();
        let angles = self.sim.angles();
        let defects = self
            .scenario
            .defects
            .iter()
            .map(|d| match d.kind {
                DefectKind::Outer => DefectMark::Outer {
                    angle_rad: d.angle_rad as f32,
                    width_rad: d.width_rad as f32,
                },
                DefectKind::Inner => DefectMark::Inner {
                    angle_rad: d.angle_rad as f32,
                    width_rad: d.width_rad as f32,
                },
                DefectKind::Ball => DefectMark::Ball {
                    ball: d.ball,
                    angle_rad: d.angle_rad as f32,
                },
            })
            .collect();
        SceneSnapshot {
            dims: BearingDims {
                ball_diameter: mm(g.ball_diameter_m),
                pitch_diameter: mm(g.pitch_diameter_m),
                inner_raceway_diameter: mm(g.inner_raceway_diameter_m()),
                outer_raceway_diameter: mm(g.outer_raceway_diameter_m()),
                inner_groove_radius: mm(g.inner_groove_radius_m),
                outer_groove_radius: mm(g.outer_groove_radius_m),
                bore_diameter: mm(g.bore_diameter_m),
                outside_diameter: mm(g.outside_diameter_m),
                width: mm(g.width_m),
                ball_count: g.ball_count,
            },
            cage_angle_rad: angles.cage_rad as f32,
            shaft_angle_rad: angles.shaft_rad as f32,
            outer_angle_rad: angles.outer_rad as f32,
            spin_angle_rad: angles.spin_rad as f32,
            ball_colors,
            shaft_offset_mm: to_world(x, y, view.magnification),
            trail_mm: trail,
            orbit_magnification: orbit_mag,
            defects,
            section: view.section,
        }
    }

    /// The orbit magnification actually drawn: the requested one, reduced when the orbit would
    /// leave the shaft's end face (80 % of its radius), so a faulty bearing's large vibration
    /// stays on screen; the overlay shows the factor used.
    fn orbit_magnification_used(&self, requested: f32, recent: &[[f64; 3]], mean: [f64; 2]) -> f32 {
        let max_dev_m = recent
            .iter()
            .map(|p| (p[1] - mean[0]).hypot(p[2] - mean[1]))
            .fold(0.0, f64::max);
        let room_m = 0.8 * 0.5 * self.scenario.geometry.bore_diameter_m;
        if max_dev_m * f64::from(requested) > room_m && max_dev_m > 0.0 {
            (room_m / max_dev_m) as f32
        } else {
            requested
        }
    }

    /// The force that maps to the top of the force colour scale, N.
    pub fn force_scale_n(&self) -> f64 {
        self.force_scale_n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After a speed change the live spectrum's strongest line moves to the new BPF within the
    /// ramp time plus one window (the "within about a second"): 3050 → 2000 rpm at
    /// 4000 rpm/s is 0.26 s of ramp, then 0.5 s of window.
    #[test]
    fn spectrum_follows_a_speed_change() {
        let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("preset");
        let mut live = LiveSim::new(s, LiveSettings::default()).expect("live");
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
        let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("preset");
        let mut live = LiveSim::new(s, LiveSettings::default()).expect("live");
        live.advance(0.5).expect("run");
        assert!(live.waterfall_row().is_none(), "0.5 s < settle + window");
        live.advance(0.4).expect("run");
        let (f, row) = live.waterfall_row().expect("row");
        assert_eq!(f.len(), row.amplitude_x_m.len());
        assert!((row.rpm - 3050.0).abs() < 1e-9);
        live.set_target_rpm(2500.0);
        live.advance(0.1).expect("run");
        assert!(live.waterfall_row().is_none(), "ramping");
    }
}

#[cfg(test)]
mod waterfall_tests {
    use super::*;

    /// A live row (2.5 Hz bins) joins a sweep's waterfall (1 Hz bins) without clearing it, and
    /// its line keeps its amplitude on the finer grid.
    #[test]
    fn rows_on_another_grid_are_resampled() {
        let fine: Vec<f64> = (0..=100).map(f64::from).collect();
        let coarse: Vec<f64> = (0..=40).map(|k| 2.5 * f64::from(k)).collect();
        let mut w = Waterfall::default();
        w.insert(
            &fine,
            WaterfallRow {
                rpm: 1000.0,
                amplitude_x_m: vec![0.0; 101],
                amplitude_y_m: vec![0.0; 101],
            },
        );
        let mut a = vec![0.0; 41];
        a[20] = 7.0; // 50 Hz
        w.insert(
            &coarse,
            WaterfallRow {
                rpm: 2000.0,
                amplitude_x_m: a.clone(),
                amplitude_y_m: a,
            },
        );
        assert_eq!(w.rows.len(), 2);
        assert_eq!(w.freq_hz.len(), 101);
        let r = &w.rows[1];
        assert_eq!(r.amplitude_x_m.len(), 101);
        assert_eq!(r.amplitude_x_m[50], 7.0);
        assert_eq!(r.amplitude_x_m[45], 0.0);
    }
}
