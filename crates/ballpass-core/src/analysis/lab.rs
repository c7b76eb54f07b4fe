//! The nonlinear-dynamics lab: bifurcation diagrams against any numeric key, and parameter maps
//! over two keys, both by continuation on the batched integrator.
//!
//! * **Parameter values.** Every value is applied to the scenario as `--set KEY=VALUE` would
//!   and validated like any scenario (a refused value stops the run with the validator's message
//!   naming the key). The speed (`operation.shaft_speed_rpm`) changes no model: only the speed
//!   is set and its step checked. Any other key builds the model once per distinct value.
//! * **Continuation.** Along the swept parameter the state is carried from one value to the
//!   next (the model swapped under the running trajectory, the balls left where they are), so
//!   coexisting attractors show as up and down branches that differ. Each value runs a transient
//!   and then its Poincaré section ([`super::poincare`]).
//! * **Maps** run one continuation along x per row of y, eight rows at a time in the lanes of a
//!   batch, rows spread over the cores; each grid point reports the response amplitude at the
//!   BPF (a Hann-windowed DFT of the sampled run at that one frequency), the peak-to-peak
//!   displacement and the periodicity class of its section (λ₁ not computed: an aperiodic point
//!   is "aperiodic").

// Grid loops index the models, the lanes and the accumulators by the same index.
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use serde::Serialize;

use super::poincare::{
    Periodicity, SectionConfig, Strobe, classify, interpolate, section_from, strobe_period_s,
};
use super::sweep::Direction;
use super::{AnalysisError, check_cancel, steps_for};
use crate::physics::batch::{Batch, MAX_LANES};
use crate::physics::{BearingModel, Simulation};
use crate::scenario::params::ParamKey;
use crate::scenario::{Scenario, ScenarioFile};

/// The speed key: a speed changes no model.
pub const SPEED_KEY: ParamKey = ParamKey::SPEED;

/// The most values a bifurcation diagram takes, and the most grid points a map has.
pub const MAX_VALUES: usize = 10_000;
/// The most grid points of a map.
pub const MAX_GRID: usize = 250_000;

/// `n` values from `from` to `to`, both included (a bifurcation diagram's values, a map's
/// axes): `from + (to − from)·i/(n − 1)`, as the command line and the Python package make them.
pub fn grid_values(from: f64, to: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![from];
    }
    (0..n)
        .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Keys and the bits of their values (the speed left out).
type Assignment = Vec<(ParamKey, u64)>;

/// A scenario's models at parameter values, built once per distinct value.
pub struct ParamSpace {
    file: ScenarioFile,
    origin: String,
    cache: Mutex<HashMap<Assignment, Arc<BearingModel>>>,
    /// A space of one model over the speed only (the app's running model).
    fixed: Option<Arc<BearingModel>>,
}

impl ParamSpace {
    /// The space of `file` (validated as it is first).
    pub fn new(file: ScenarioFile, origin: &str) -> Result<Self, AnalysisError> {
        Scenario::from_file(file.clone(), origin)
            .map_err(|e| AnalysisError::Invalid(e.to_string()))?;
        Ok(Self {
            file,
            origin: origin.to_string(),
            cache: Mutex::new(HashMap::new()),
            fixed: None,
        })
    }

    /// The speeds of one built model (the app's running scenario): only
    /// [`SPEED_KEY`] may be set.
    pub fn speed_only(model: Arc<BearingModel>) -> Result<Self, AnalysisError> {
        Ok(Self {
            file: ScenarioFile::default_preset()
                .map_err(|e| AnalysisError::Invalid(e.to_string()))?,
            origin: "the running scenario".into(),
            cache: Mutex::new(HashMap::new()),
            fixed: Some(model),
        })
    }

    /// The model and shaft speed (rpm) with these keys set, validated.
    pub fn at(
        &self,
        assign: &[(ParamKey, f64)],
    ) -> Result<(Arc<BearingModel>, f64), AnalysisError> {
        if let Some(m) = &self.fixed {
            let mut rpm = None;
            for (k, v) in assign {
                if *k != SPEED_KEY {
                    return Err(AnalysisError::Invalid(format!(
                        "{k}: only {SPEED_KEY} varies over the running scenario"
                    )));
                }
                rpm = Some(*v);
            }
            let rpm = rpm.unwrap_or(self.file.operation.shaft_speed_rpm);
            crate::physics::feasibility::check_speed(m, rpm)
                .map_err(|e| AnalysisError::Invalid(format!("{SPEED_KEY} = {rpm}: {e}")))?;
            return Ok((Arc::clone(m), rpm));
        }
        let key: Assignment = assign
            .iter()
            .filter(|(k, _)| *k != SPEED_KEY)
            .map(|(k, v)| (*k, v.to_bits()))
            .collect();
        let speed = assign
            .iter()
            .find(|(k, _)| *k == SPEED_KEY)
            .map(|(_, v)| *v);
        let cached = self.cache.lock().ok().and_then(|c| c.get(&key).cloned());
        let (model, base_rpm) = match cached {
            Some(m) => (m, None),
            None => {
                let mut f = self.file.clone();
                for (k, v) in assign {
                    k.set(&mut f, *v).map_err(AnalysisError::Invalid)?;
                }
                let checked = Scenario::check(&f, &self.origin)
                    .map_err(|e| AnalysisError::Invalid(e.to_string()))?;
                let m = Arc::new(checked.model);
                if let Ok(mut c) = self.cache.lock() {
                    c.insert(key, Arc::clone(&m));
                }
                (m, Some(checked.scenario.shaft_speed_rpm))
            }
        };
        let rpm = match (speed, base_rpm) {
            (Some(r), _) => r,
            (None, Some(r)) => r,
            (None, None) => self.file.operation.shaft_speed_rpm,
        };
        crate::physics::feasibility::check_speed(&model, rpm)
            .map_err(|e| AnalysisError::Invalid(format!("{SPEED_KEY} = {rpm}: {e}")))?;
        Ok((model, rpm))
    }
}

/// A bifurcation diagram's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationConfig {
    /// The key swept.
    pub param: ParamKey,
    /// Its values, in the up direction.
    pub values: Vec<f64>,
    /// Section points per value, transient per value (the first value also starts from the
    /// static equilibrium), strobe, λ₁.
    pub section: SectionConfig,
    /// Which directions.
    pub directions: Vec<Direction>,
}

/// One value of a bifurcation diagram.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct BifurcationPoint {
    /// The parameter's value.
    pub value: f64,
    /// The section's points, x and y, m.
    pub x_m: Vec<f64>,
    /// y, m.
    pub y_m: Vec<f64>,
    /// Peak-to-peak displacement over the section's run, x and y, m.
    pub peak_to_peak_m: [f64; 2],
    /// Its class.
    pub periodicity: Periodicity,
    /// λ₁ T, when computed.
    pub lyapunov_per_period: Option<f64>,
}

/// One direction of a bifurcation diagram, in ascending parameter order.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Branch {
    /// Which way it was computed.
    pub direction: Direction,
    /// The values.
    pub points: Vec<BifurcationPoint>,
}

/// Computes a bifurcation diagram: each direction one continuation (directions on their own
/// threads). `progress(done, total)` counts values over all directions.
pub fn run_bifurcation(
    space: &ParamSpace,
    cfg: &BifurcationConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<Branch>, AnalysisError> {
    if cfg.values.is_empty() || cfg.values.len() > MAX_VALUES {
        return Err(AnalysisError::Invalid(format!(
            "{} values: 1 to {MAX_VALUES}",
            cfg.values.len()
        )));
    }
    let total = cfg.values.len() * cfg.directions.len();
    let done = AtomicUsize::new(0);
    let tick = || {
        let d = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(d, total);
    };
    let one = |dir: Direction| -> Result<Branch, AnalysisError> {
        let mut order: Vec<f64> = cfg.values.clone();
        if dir == Direction::Down {
            order.reverse();
        }
        let mut sim: Option<Simulation> = None;
        let mut points = Vec::with_capacity(order.len());
        for &v in &order {
            check_cancel(Some(cancel))?;
            let (model, rpm) = space.at(&[(cfg.param, v)])?;
            let s = match sim.take() {
                None => super::start_at_equilibrium(&model, rpm)?,
                Some(mut s) => {
                    if !Arc::ptr_eq(s.model(), &model) {
                        s.set_model(Arc::clone(&model));
                    }
                    s.set_shaft_speed_rpm(rpm);
                    s
                }
            };
            let (sec, end) = section_from(s, &cfg.section, Some(cancel))?;
            sim = Some(end);
            points.push(BifurcationPoint {
                value: v,
                x_m: sec.points.iter().map(|p| p[0]).collect(),
                y_m: sec.points.iter().map(|p| p[1]).collect(),
                peak_to_peak_m: sec.peak_to_peak_m,
                periodicity: sec.periodicity,
                lyapunov_per_period: sec.lyapunov.as_ref().map(|l| l.per_period),
            });
            tick();
        }
        if dir == Direction::Down {
            points.reverse();
        }
        Ok(Branch {
            direction: dir,
            points,
        })
    };
    if cfg!(target_arch = "wasm32") {
        // No threads there: one direction after the other.
        return cfg.directions.iter().map(|&d| one(d)).collect();
    }
    std::thread::scope(|scope| {
        let handles: Vec<_> = cfg
            .directions
            .iter()
            .skip(1)
            .map(|&d| scope.spawn(move || one(d)))
            .collect();
        let mut out = Vec::new();
        if let Some(&d) = cfg.directions.first() {
            out.push(one(d)?);
        }
        for h in handles {
            out.push(
                h.join()
                    .unwrap_or_else(|_| Err(AnalysisError::Invalid("a worker panicked".into())))?,
            );
        }
        Ok(out)
    })
}

/// A parameter map's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MapConfig {
    /// The key along x and its values (the continuation runs along x).
    pub x_key: ParamKey,
    /// x values.
    pub x_values: Vec<f64>,
    /// The key along y and its values.
    pub y_key: ParamKey,
    /// y values.
    pub y_values: Vec<f64>,
    /// Transient per point, s (the first point of a row also starts from the static
    /// equilibrium).
    pub settle_s: f64,
    /// Sampled time per point, s.
    pub record_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// λ₁ for every point its section leaves aperiodic (Benettin's two trajectories,
    /// continued from the point's own state for as many periods as its section had, at
    /// least 32): splits those into quasi-periodic, chaotic and converging. About twice a
    /// point's sampled time for each such point.
    pub lyapunov: bool,
}

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct MapPoint {
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Amplitude at the BPF, x and y directions, m.
    pub amplitude_at_bpf_m: [f64; 2],
    /// Peak-to-peak displacement, x and y, m.
    pub peak_to_peak_m: [f64; 2],
    /// Class of the section (without [`MapConfig::lyapunov`], aperiodic rather than
    /// quasi-periodic, chaotic or converging).
    pub periodicity: Periodicity,
    /// λ₁ T per excitation period, where computed (aperiodic points with
    /// [`MapConfig::lyapunov`]).
    pub lyapunov_per_period: Option<f64>,
}

/// A finished map: `points[j * nx + i]` is (x_i, y_j).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapResult {
    /// x key.
    pub x_key: String,
    /// y key.
    pub y_key: String,
    /// x values.
    pub x_values: Vec<f64>,
    /// y values.
    pub y_values: Vec<f64>,
    /// The grid, row by row.
    pub points: Vec<MapPoint>,
    /// RK4 steps taken (all lanes).
    pub steps: u64,
}

/// Per-lane accumulators of one grid point's sampled run.
#[derive(Debug, Clone)]
struct PointAcc {
    period_steps: f64,
    bpf_rad_per_step: f64,
    /// Hann-windowed DFT sums at the BPF, x and y (re, im), and the window's sum.
    dft: [[f64; 2]; 2],
    wsum: f64,
    lo: [f64; 2],
    hi: [f64; 2],
    section: Vec<[f64; 4]>,
    next_k: u64,
}

/// Computes a parameter map.
pub fn run_map(
    space: &ParamSpace,
    cfg: &MapConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<MapResult, AnalysisError> {
    let (nx, ny) = (cfg.x_values.len(), cfg.y_values.len());
    if nx == 0 || ny == 0 || nx * ny > MAX_GRID {
        return Err(AnalysisError::Invalid(format!(
            "a {nx} × {ny} grid: 1 to {MAX_GRID} points"
        )));
    }
    // Every model is built (and validated) before any runs: a refused value stops the map at
    // once, naming the key.
    let mut models: Vec<Vec<(Arc<BearingModel>, f64)>> = Vec::with_capacity(ny);
    for &y in &cfg.y_values {
        let mut row = Vec::with_capacity(nx);
        for &x in &cfg.x_values {
            check_cancel(Some(cancel))?;
            row.push(space.at(&[(cfg.x_key, x), (cfg.y_key, y)])?);
        }
        models.push(row);
    }
    let z = models[0][0].0.ball_count;
    let dt = models[0][0].0.time_step_s;
    if models
        .iter()
        .flatten()
        .any(|(m, _)| m.ball_count != z || m.time_step_s != dt)
    {
        return Err(AnalysisError::Invalid(
            "a map's keys must not change the ball count or the time step".into(),
        ));
    }
    let groups: Vec<Vec<usize>> = (0..ny)
        .collect::<Vec<_>>()
        .chunks(MAX_LANES)
        .map(<[usize]>::to_vec)
        .collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let steps = AtomicUsize::new(0);
    let grid: Mutex<Vec<Option<MapPoint>>> = Mutex::new(vec![None; nx * ny]);
    let first_error: Mutex<Option<AnalysisError>> = Mutex::new(None);
    let threads = cfg.threads.clamp(1, groups.len());
    super::on_workers(threads, || {
        loop {
            let g = next.fetch_add(1, Ordering::Relaxed);
            if g >= groups.len()
                || cancel.load(Ordering::Relaxed)
                || first_error.lock().map(|e| e.is_some()).unwrap_or(true)
            {
                break;
            }
            let rows = &groups[g];
            let r = map_rows(cfg, &models, rows, cancel, &|i, pts: Vec<MapPoint>| {
                if let Ok(mut grid) = grid.lock() {
                    for (k, p) in pts.into_iter().enumerate() {
                        grid[rows[k] * nx + i] = Some(p);
                    }
                }
                let d = done.fetch_add(rows.len(), Ordering::Relaxed) + rows.len();
                progress(d, nx * ny);
            });
            match r {
                Ok(n) => {
                    steps.fetch_add(n, Ordering::Relaxed);
                }
                Err(e) => {
                    if let Ok(mut fe) = first_error.lock()
                        && fe.is_none()
                    {
                        *fe = Some(e);
                    }
                    break;
                }
            }
        }
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    if cancel.load(Ordering::Relaxed) {
        return Err(AnalysisError::Cancelled);
    }
    let points = grid
        .into_inner()
        .map_err(|_| AnalysisError::Invalid("a map worker panicked".into()))?
        .into_iter()
        .map(|p| p.ok_or(AnalysisError::Cancelled))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MapResult {
        x_key: cfg.x_key.to_string(),
        y_key: cfg.y_key.to_string(),
        x_values: cfg.x_values.clone(),
        y_values: cfg.y_values.clone(),
        points,
        steps: steps.into_inner() as u64,
    })
}

/// Continuations along x of up to eight rows together, one lane per row. Returns the steps
/// taken per lane × lanes.
fn map_rows(
    cfg: &MapConfig,
    models: &[Vec<(Arc<BearingModel>, f64)>],
    rows: &[usize],
    cancel: &AtomicBool,
    emit: &dyn Fn(usize, Vec<MapPoint>),
) -> Result<usize, AnalysisError> {
    let nx = cfg.x_values.len();
    let dt = models[rows[0]][0].0.time_step_s;
    let mut sims = rows
        .iter()
        .map(|&j| {
            let (m, rpm) = &models[j][0];
            super::start_at_equilibrium(m, *rpm)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut steps_total = 0usize;
    for i in 0..nx {
        check_cancel(Some(cancel))?;
        for (k, &j) in rows.iter().enumerate() {
            let (m, rpm) = &models[j][i];
            if !Arc::ptr_eq(sims[k].model(), m) {
                sims[k].set_model(Arc::clone(m));
            }
            sims[k].set_shaft_speed_rpm(*rpm);
        }
        let width = if rows.len() == 1 { 1 } else { MAX_LANES };
        let mut batch = Batch::new(sims, width).map_err(AnalysisError::Physics)?;
        batch.set_fast(true);
        let settle = steps_for(cfg.settle_s, dt);
        let mut left = settle;
        while left > 0 {
            check_cancel(Some(cancel))?;
            let n = left.min(20_000);
            batch
                .run(n, |_| true)
                .map_err(|e| AnalysisError::Physics(e.error))?;
            left -= n;
        }
        let record = steps_for(cfg.record_s, dt).max(2);
        let mut acc: Vec<PointAcc> = rows
            .iter()
            .map(|&j| {
                let (m, rpm) = &models[j][i];
                let period = strobe_period_s(m, *rpm, Strobe::BallPass).unwrap_or(f64::INFINITY);
                PointAcc {
                    period_steps: period / dt,
                    bpf_rad_per_step: TAU * dt / period,
                    dft: [[0.0; 2]; 2],
                    wsum: 0.0,
                    lo: [f64::INFINITY; 2],
                    hi: [f64::NEG_INFINITY; 2],
                    section: Vec::new(),
                    next_k: 1,
                }
            })
            .collect();
        let mut prev: Vec<[f64; 4]> = batch.lanes().iter().map(Simulation::state).collect();
        let mut n_step: u64 = 0;
        let mut left = record;
        while left > 0 {
            check_cancel(Some(cancel))?;
            let n = left.min(20_000);
            batch
                .run(n, |states| {
                    n_step += 1;
                    let w_phase = TAU * n_step as f64 / record as f64;
                    let w = 0.5 - 0.5 * w_phase.cos();
                    for (l, a) in acc.iter_mut().enumerate() {
                        let s = states[l];
                        let ph = a.bpf_rad_per_step * n_step as f64;
                        let (sn, cs) = ph.sin_cos();
                        for c in 0..2 {
                            a.dft[c][0] += w * s[c] * cs;
                            a.dft[c][1] -= w * s[c] * sn;
                            a.lo[c] = a.lo[c].min(s[c]);
                            a.hi[c] = a.hi[c].max(s[c]);
                        }
                        a.wsum += w;
                        let tk = a.next_k as f64 * a.period_steps;
                        if n_step as f64 >= tk {
                            let theta = 1.0 - (n_step as f64 - tk);
                            a.section.push(interpolate(&prev[l], &s, theta, dt));
                            a.next_k += 1;
                        }
                        prev[l] = s;
                    }
                    true
                })
                .map_err(|e| AnalysisError::Physics(e.error))?;
            left -= n;
        }
        steps_total += (settle + record) * rows.len();
        let mut pts: Vec<MapPoint> = acc
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let amp = |c: usize| {
                    let [re, im] = a.dft[c];
                    // Hann: coherent gain 1/2 → amplitude = 2|X| / Σw.
                    2.0 * (re * re + im * im).sqrt() / a.wsum.max(1e-300)
                };
                let ptp = [a.hi[0] - a.lo[0], a.hi[1] - a.lo[1]];
                let period_s = a.period_steps * dt;
                let class = if a.section.len() >= 8 {
                    classify(&a.section, ptp, period_s, None)
                } else {
                    Periodicity::Aperiodic
                };
                MapPoint {
                    x: cfg.x_values[i],
                    y: cfg.y_values[rows[k]],
                    amplitude_at_bpf_m: [amp(0), amp(1)],
                    peak_to_peak_m: ptp,
                    periodicity: class,
                    lyapunov_per_period: None,
                }
            })
            .collect();
        if cfg.lyapunov {
            for (k, p) in pts.iter_mut().enumerate() {
                if p.periodicity != Periodicity::Aperiodic {
                    continue;
                }
                let Some(lane) = batch.lanes().get(k) else {
                    continue;
                };
                let sec_cfg = SectionConfig {
                    periods: acc[k].section.len().max(32),
                    transient_s: 0.0,
                    strobe: Strobe::BallPass,
                    lyapunov: true,
                };
                let (sec, _) = section_from(lane.clone(), &sec_cfg, Some(cancel))?;
                steps_total += 2 * (sec_cfg.periods as f64 * sec.period_s / dt).ceil() as usize;
                p.periodicity = sec.periodicity;
                p.lyapunov_per_period = sec.lyapunov.map(|l| l.per_period);
            }
        }
        emit(i, pts);
        sims = batch.lanes().to_vec();
    }
    Ok(steps_total)
}
