//! Signal analysis of simulated runs: spectra, steady-state records, speed sweeps (waterfalls),
//! free vibration, envelope spectra and run-ups. Knows nothing of rendering or UI.

pub mod audio;
pub mod compare;
pub mod decimate;
pub mod diagnose;
pub mod envelope;
pub mod jobs;
pub mod lab;
pub mod orbit;
pub mod poincare;
pub mod runup;
pub mod sensor;
pub mod spectrum;
pub mod sweep;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use thiserror::Error;

use crate::physics::modal::{self, Xy};
use crate::physics::{BearingModel, PhysicsError, Simulation};
use spectrum::{SpectrumAnalyzer, Window};

/// Errors of the analysis layer.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum AnalysisError {
    /// The simulation failed.
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// The caller cancelled the run.
    #[error("cancelled")]
    Cancelled,
    /// A requested quantity is out of range. Names the quantity in words (the callers, the
    /// command line and the app, check their own flags and fields first and name those).
    #[error("{quantity} = {value}: must be in {range}")]
    OutOfRange {
        /// What, in words ("settling time").
        quantity: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range with its unit ("[0, 1000] s").
        range: String,
    },
    /// A request that cannot be met, with the reason.
    #[error("{0}")]
    Invalid(String),
}

/// Checks a finite `value` within [lo, hi] (`unit` follows the range in the message).
pub(crate) fn check_range(
    quantity: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), AnalysisError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(AnalysisError::OutOfRange {
            quantity,
            value,
            range: format!("[{lo}, {hi}] {unit}"),
        })
    }
}

/// Steps between checks of the cancel flag: 10 000 steps are 0.1 s of simulated time at
/// dt = 1e-5 s and about 1.5 ms of computing, so a cancel is felt at once.
const CANCEL_CHECK_STEPS: usize = 10_000;

/// A recorded trajectory at constant speed, at the analysis bandwidth's rate
/// ([`decimate`]): what a record keeps follows what is analysed, not the number of steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// Sample interval (the RK4 step times the decimation factor), s.
    pub dt_s: f64,
    /// x(t), m (empty unless displacement was asked for).
    pub x_m: Vec<f64>,
    /// y(t), m.
    pub y_m: Vec<f64>,
    /// ẍ(t), m/s²: central differences of the velocity at the full rate, then decimated (what
    /// an accelerometer measures; empty unless asked for).
    pub ax_m_s2: Vec<f64>,
    /// ÿ(t), m/s².
    pub ay_m_s2: Vec<f64>,
}

impl Record {
    /// An empty record of `rpm` sampled every `dt_s`, with room for `n` samples of what `spec`
    /// keeps.
    fn empty(rpm: f64, dt_s: f64, n: usize, spec: RecordSpec) -> Self {
        let room = |keep: bool| Vec::with_capacity(if keep { n } else { 0 });
        Self {
            rpm,
            dt_s,
            x_m: room(spec.displacement),
            y_m: room(spec.displacement),
            ax_m_s2: room(spec.acceleration),
            ay_m_s2: room(spec.acceleration),
        }
    }
}

/// What a record keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSpec {
    /// The highest frequency the analysis reads, Hz: the record is decimated to a rate of at
    /// least four times it ([`decimate::factor_for`]); `f64::INFINITY` keeps the full rate.
    pub bandwidth_hz: f64,
    /// Keep x and y.
    pub displacement: bool,
    /// Keep ẍ and ÿ.
    pub acceleration: bool,
}

impl RecordSpec {
    /// Displacement up to `bandwidth_hz`.
    pub fn displacement(bandwidth_hz: f64) -> Self {
        Self {
            bandwidth_hz,
            displacement: true,
            acceleration: false,
        }
    }

    /// Acceleration up to `bandwidth_hz`.
    pub fn acceleration(bandwidth_hz: f64) -> Self {
        Self {
            bandwidth_hz,
            displacement: false,
            acceleration: true,
        }
    }

    /// Both, up to `bandwidth_hz`.
    pub fn both(bandwidth_hz: f64) -> Self {
        Self {
            bandwidth_hz,
            displacement: true,
            acceleration: true,
        }
    }

    /// Samples kept per second of record for a step of `dt_s`.
    pub fn rate_hz(&self, dt_s: f64) -> f64 {
        1.0 / (dt_s * decimate::factor_for(dt_s, self.bandwidth_hz) as f64)
    }

    /// Bytes the record keeps for `record_s` at step `dt_s`.
    pub fn bytes(&self, record_s: f64, dt_s: f64) -> f64 {
        let channels = 2.0 * (u8::from(self.displacement) + u8::from(self.acceleration)) as f64;
        record_s * self.rate_hz(dt_s) * channels * 8.0
    }
}

fn check_cancel(cancel: Option<&AtomicBool>) -> Result<(), AnalysisError> {
    match cancel {
        Some(c) if c.load(Ordering::Relaxed) => Err(AnalysisError::Cancelled),
        _ => Ok(()),
    }
}

/// Runs `sim` for `duration_s` without recording, checking `cancel` every 0.1 s of simulated
/// time.
pub fn settle(
    sim: &mut Simulation,
    duration_s: f64,
    cancel: Option<&AtomicBool>,
) -> Result<(), AnalysisError> {
    let mut left = steps_for(duration_s, sim.model().time_step_s);
    while left > 0 {
        check_cancel(cancel)?;
        let n = left.min(CANCEL_CHECK_STEPS);
        sim.run(n, |_| {})?;
        left -= n;
    }
    Ok(())
}

/// Number of RK4 steps covering `duration_s`.
pub fn steps_for(duration_s: f64, dt_s: f64) -> usize {
    (duration_s / dt_s).round().max(0.0) as usize
}

/// A simulation started at the static equilibrium with a ball at the bottom (so that the
/// settling transient is only the ball-pass excitation's), at `rpm`.
pub fn start_at_equilibrium(
    model: &Arc<BearingModel>,
    rpm: f64,
) -> Result<Simulation, AnalysisError> {
    let ([x, y], _) = modal::static_equilibrium(model, 0.0)?;
    let mut sim = Simulation::with_displacement(Arc::clone(model), x, y);
    sim.set_shaft_speed_rpm(rpm);
    Ok(sim)
}

/// Settles for `settle_s` at `rpm` from the static equilibrium, then records `record_s` of what
/// `spec` asks for, decimated to its bandwidth. The filter's delay line fills during the last
/// steps of the settling time, so every kept sample is a fully filtered one.
pub fn steady_record(
    model: &Arc<BearingModel>,
    rpm: f64,
    settle_s: f64,
    record_s: f64,
    spec: RecordSpec,
    cancel: Option<&AtomicBool>,
) -> Result<Record, AnalysisError> {
    let mut sim = start_at_equilibrium(model, rpm)?;
    let dt = model.time_step_s;
    let dec = decimate::Decimator::for_bandwidth(dt, spec.bandwidth_hz);
    let r = dec.factor();
    let warm = if dec.is_identity() { 2 } else { dec.len() + 2 };
    let settle_steps = steps_for(settle_s, dt).saturating_sub(warm);
    settle(&mut sim, settle_steps as f64 * dt, cancel)?;
    let n = steps_for(record_s, dt * r as f64);
    let mut rec = Record::empty(rpm, dt * r as f64, n, spec);
    let mut ch = [dec.fresh(), dec.fresh(), dec.fresh(), dec.fresh()];
    // Sample i is kept when step i + 1 is known (the central difference of the velocity).
    let mut prev = sim.state();
    sim.step()?;
    let mut cur = sim.state();
    let mut kept = 0;
    let mut since_check = 0;
    while kept < n {
        since_check += 1;
        if since_check >= CANCEL_CHECK_STEPS {
            since_check = 0;
            check_cancel(cancel)?;
        }
        sim.step()?;
        let next = sim.state();
        let inv = 0.5 / dt;
        let a = [(next[2] - prev[2]) * inv, (next[3] - prev[3]) * inv];
        let outs = [
            spec.displacement.then(|| ch[0].push(cur[0])).flatten(),
            spec.displacement.then(|| ch[1].push(cur[1])).flatten(),
            spec.acceleration.then(|| ch[2].push(a[0])).flatten(),
            spec.acceleration.then(|| ch[3].push(a[1])).flatten(),
        ];
        if outs.iter().any(Option::is_some) {
            if let (Some(x), Some(y)) = (outs[0], outs[1]) {
                rec.x_m.push(x);
                rec.y_m.push(y);
            }
            if let (Some(x), Some(y)) = (outs[2], outs[3]) {
                rec.ax_m_s2.push(x);
                rec.ay_m_s2.push(y);
            }
            kept += 1;
        }
        prev = cur;
        cur = next;
    }
    Ok(rec)
}

/// [`steady_record`] for many simulations at once on the batched integrator
/// ([`crate::physics::batch`]), from their current states (the static equilibrium, or the end
/// of a previous speed when a sweep carries the state on): settles each for `settle_s`, then
/// records `record_s` of what `spec` asks for. The simulations must share the time step and
/// ball count. A record is what `steady_record` gives for the same simulation — to the bit on
/// the AVX2 and baseline kernels; on AVX-512 the eight-lane kernel's fast square root
/// ([`crate::physics::batch::Batch::set_fast`]) leaves differences of about 10⁻¹⁴ relative.
/// Returns the records and the simulations where they ended.
pub fn record_lanes(
    sims: Vec<Simulation>,
    settle_s: f64,
    record_s: f64,
    spec: RecordSpec,
    cancel: Option<&AtomicBool>,
) -> Result<(Vec<Record>, Vec<Simulation>), AnalysisError> {
    use crate::physics::batch::{Batch, MAX_LANES};
    let count = sims.len();
    if count == 0 {
        return Ok((Vec::new(), Vec::new()));
    }
    if count > MAX_LANES {
        return Err(AnalysisError::Invalid(format!(
            "{count} simulations in one batch: at most {MAX_LANES}"
        )));
    }
    let rpms: Vec<f64> = sims.iter().map(Simulation::shaft_speed_rpm).collect();
    let dt = sims[0].model().time_step_s;
    let dec = decimate::Decimator::for_bandwidth(dt, spec.bandwidth_hz);
    let r = dec.factor();
    let warm = if dec.is_identity() { 2 } else { dec.len() + 2 };
    let settle_steps = steps_for(settle_s, dt).saturating_sub(warm);
    // One lane runs alone in the one-lane kernel; more fill a full register width.
    let width = if count == 1 { 1 } else { MAX_LANES };
    let mut batch = Batch::new(sims, width).map_err(AnalysisError::Physics)?;
    batch.set_fast(true);
    let lane_err = |e: crate::physics::batch::LaneError| AnalysisError::Physics(e.error);
    let mut left = steps_for(settle_steps as f64 * dt, dt);
    while left > 0 {
        check_cancel(cancel)?;
        let n = left.min(CANCEL_CHECK_STEPS);
        batch.run(n, |_| true).map_err(lane_err)?;
        left -= n;
    }
    let n = steps_for(record_s, dt * r as f64);
    let mut recs: Vec<Record> = rpms
        .iter()
        .map(|&rpm| Record::empty(rpm, dt * r as f64, n, spec))
        .collect();
    const W: usize = crate::physics::batch::MAX_LANES;
    let mut ch: [decimate::LaneDecimator<W>; 4] =
        std::array::from_fn(|_| decimate::LaneDecimator::like(&dec));
    // Sample i is kept when step i + 1 is known (the central difference of the velocity).
    let mut prev: Vec<[f64; 4]> = batch.lanes().iter().map(Simulation::state).collect();
    batch.run(1, |_| true).map_err(lane_err)?;
    let mut cur: Vec<[f64; 4]> = batch.lanes().iter().map(Simulation::state).collect();
    let mut kept = 0;
    let inv = 0.5 / dt;
    while kept < n {
        check_cancel(cancel)?;
        let mut steps = 0;
        batch
            .run(CANCEL_CHECK_STEPS, |next| {
                steps += 1;
                let mut lanes = [[0.0f64; W]; 4];
                for l in 0..count {
                    let (p, c, nx) = (prev[l], cur[l], next[l]);
                    lanes[0][l] = c[0];
                    lanes[1][l] = c[1];
                    lanes[2][l] = (nx[2] - p[2]) * inv;
                    lanes[3][l] = (nx[3] - p[3]) * inv;
                    prev[l] = c;
                    cur[l] = nx;
                }
                let outs = [
                    spec.displacement.then(|| ch[0].push(&lanes[0])).flatten(),
                    spec.displacement.then(|| ch[1].push(&lanes[1])).flatten(),
                    spec.acceleration.then(|| ch[2].push(&lanes[2])).flatten(),
                    spec.acceleration.then(|| ch[3].push(&lanes[3])).flatten(),
                ];
                if outs.iter().any(Option::is_some) {
                    for (l, rec) in recs.iter_mut().enumerate() {
                        if let (Some(x), Some(y)) = (&outs[0], &outs[1]) {
                            rec.x_m.push(x[l]);
                            rec.y_m.push(y[l]);
                        }
                        if let (Some(x), Some(y)) = (&outs[2], &outs[3]) {
                            rec.ax_m_s2.push(x[l]);
                            rec.ay_m_s2.push(y[l]);
                        }
                    }
                    kept += 1;
                }
                kept < n
            })
            .map_err(lane_err)?;
        if steps == 0 {
            break;
        }
    }
    let sims = batch.lanes().to_vec();
    Ok((recs, sims))
}

/// The most RK4 steps a free vibration takes (a finer scenario step is coarsened to it).
pub const FREE_VIBRATION_MAX_STEPS: usize = 4_000_000;

/// Natural frequencies read off a free vibration, per linearised mode (None: no clear line was
/// found; never reported as a number).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FreeVibration {
    /// Along each mode's principal direction, in the order of [`modal::ModalPoint::modes`],
    /// Hz.
    pub modes_hz: [Option<f64>; 2],
    /// The mode leaning towards x (as `natural_frequencies_hz.x`), Hz.
    pub x_hz: Option<f64>,
    /// The mode leaning towards y, Hz.
    pub y_hz: Option<f64>,
    /// The band searched, Hz: from two bins to twice the highest linearised frequency (below
    /// 0.8 of the Nyquist frequency of the step).
    pub search_hz: (f64, f64),
}

/// Natural frequencies "the paper's way" (Section 3.2: "the system was solved with only the
/// initial conditions"): a free, undamped vibration at zero speed (a ball at the bottom) from the
/// static equilibrium offset by 1 % of the static deflection along both linearised modes'
/// principal directions, recorded for `record_s`. The record is projected onto each mode's
/// direction (the modes are orthogonal, so each projection holds one mode) and its frequency
/// read off the strongest line of the Hann spectrum (refined between bins) within
/// [`FreeVibration::search_hz`]; a strongest line at the edge of the band is no line (None).
/// For a load along x the directions are x and y, the paper's axes.
pub fn free_vibration(model: &BearingModel, record_s: f64) -> Result<FreeVibration, AnalysisError> {
    let mut m = model.clone();
    m.damping_n_s_per_m = 0.0;
    m.support_damping_n_s_per_m = 0.0;
    m.total_damping_n_s_per_m = 0.0;
    m.outer_speed_rad_s = 0.0;
    // A step so fine that the record would take more than FREE_VIBRATION_MAX_STEPS is
    // coarsened to that many (it stays far finer than validation's 20 steps a period).
    let coarsest = record_s / FREE_VIBRATION_MAX_STEPS as f64;
    if m.time_step_s < coarsest {
        m.time_step_s = coarsest;
    }
    let m = Arc::new(m);
    let lin = modal::analyse_at(&m, 0.0)?;
    let Xy { x: x0, y: y0 } = lin.static_deflection_m;
    let r = (x0 * x0 + y0 * y0).sqrt().max(1e-9);
    let dirs = lin.modes.map(|md| md.direction_rad.sin_cos());
    let (ox, oy) = dirs
        .iter()
        .fold((0.0, 0.0), |(ax, ay), (s, c)| (ax + c, ay + s));
    let mut sim =
        Simulation::with_displacement(Arc::clone(&m), x0 + 0.01 * r * ox, y0 + 0.01 * r * oy);
    let f_lin = lin.modes[0].frequency_hz.max(lin.modes[1].frequency_hz);
    // Recorded at the search band's rate (anti-aliased), not at every step.
    let dec = decimate::Decimator::for_bandwidth(m.time_step_s, 2.0 * f_lin);
    let (mut dx, mut dy) = (dec.fresh(), dec.fresh());
    let dt_out = m.time_step_s * dec.factor() as f64;
    let n = steps_for(record_s, m.time_step_s);
    let mut xs = Vec::with_capacity(n / dec.factor() + 1);
    let mut ys = Vec::with_capacity(n / dec.factor() + 1);
    sim.run(n, |s| {
        let [x, y, _, _] = s.state();
        if let (Some(a), Some(b)) = (dx.push(x), dy.push(y)) {
            xs.push(a);
            ys.push(b);
        }
    })?;
    let nyquist = 0.5 / dt_out;
    let mut an = SpectrumAnalyzer::new();
    let mut modes_hz = [None; 2];
    let mut search = (0.0, 0.0);
    if f_lin > 0.0 {
        let hi = (2.0 * f_lin).min(0.8 * nyquist);
        for (k, (s, c)) in dirs.iter().enumerate() {
            let proj: Vec<f64> = xs.iter().zip(&ys).map(|(x, y)| x * c + y * s).collect();
            let sp = an.amplitude_spectrum(&proj, dt_out, Window::Hann, true, Some(hi));
            let df = sp.resolution_hz();
            let lo = 2.0 * df;
            search = (lo, hi);
            modes_hz[k] = sp
                .peak_in(lo, hi)
                .filter(|&(f, a)| a > 0.0 && f > lo + df && f < hi - df)
                .map(|p| p.0);
        }
    }
    // The x/y labels of `natural_frequencies_hz`: the mode whose direction leans towards x.
    let x_first = lin.modes[0].direction_rad.cos().abs() >= lin.modes[1].direction_rad.cos().abs();
    let (x_hz, y_hz) = if x_first {
        (modes_hz[0], modes_hz[1])
    } else {
        (modes_hz[1], modes_hz[0])
    };
    Ok(FreeVibration {
        modes_hz,
        x_hz,
        y_hz,
        search_hz: search,
    })
}

/// The shaft mass (kg) that puts the linearised x natural frequency (ball at the bottom) at
/// `target_hz`, all else as in `scenario`. For zero clearance and a gravity-only load,
/// f ∝ (K/M)^{1/3} (docs/model.md §1), so M ← M (f/f_target)³ converges in one step; loads and
/// clearance break the exact scaling, and the iteration continues until f is within 1e-9. A
/// target that needs a mass outside `shaft.mass_kg`'s range, or one that would overload the
/// bearing, is refused with what can be reached.
pub fn calibrate_mass_kg(
    scenario: &crate::scenario::Scenario,
    target_hz: f64,
) -> Result<f64, AnalysisError> {
    if !(target_hz > 0.0 && target_hz.is_finite()) {
        return Err(AnalysisError::OutOfRange {
            quantity: "target x natural frequency",
            value: target_hz,
            range: "(0, inf) Hz".into(),
        });
    }
    let (lo, hi) = crate::scenario::params::mass_range_kg();
    let base = BearingModel::new(&scenario.assembly)?;
    let fx_at = |mass: f64| -> Result<f64, PhysicsError> {
        let mut shaft = scenario.assembly.shaft;
        shaft.mass_kg = mass;
        Ok(modal::analyse_at(&base.with_shaft(&shaft), 0.0)?
            .natural_frequencies_hz
            .x)
    };
    let mut mass = scenario.assembly.shaft.mass_kg.clamp(lo, hi);
    for _ in 0..100 {
        let f = match fx_at(mass) {
            Ok(f) => f,
            Err(PhysicsError::Overload { .. }) => {
                return Err(AnalysisError::Invalid(format!(
                    "f_x = {target_hz} Hz needs a shaft of about {} kg, whose weight overloads \
                     the bearing (the static deflection passes the contact model's limit); the \
                     lowest f_x this bearing reaches under its own limit is above the target",
                    crate::scenario::fmt_num(mass)
                )));
            }
            Err(e) => return Err(e.into()),
        };
        if !(f > 0.0) {
            return Err(AnalysisError::Invalid(
                "the x natural frequency is zero (no static load along x): a mass cannot set it"
                    .into(),
            ));
        }
        if (f / target_hz - 1.0).abs() < 1e-9 {
            return Ok(mass);
        }
        let next = mass * (f / target_hz).powi(3);
        if next > hi || next < lo {
            let edge = if next > hi { hi } else { lo };
            let f_edge = fx_at(edge)
                .map_or_else(|_| "overloaded".to_string(), |f| format!("f_x = {f:.2} Hz"));
            return Err(AnalysisError::Invalid(format!(
                "f_x = {target_hz} Hz needs a shaft mass of about {} kg, outside shaft.mass_kg's \
                 range [{}, {}] kg (at {} kg: {f_edge})",
                crate::scenario::fmt_num(next),
                crate::scenario::fmt_num(lo),
                crate::scenario::fmt_num(hi),
                crate::scenario::fmt_num(edge),
            )));
        }
        mass = next;
    }
    Err(AnalysisError::Invalid(format!(
        "the mass iteration for f_x = {target_hz} Hz did not converge"
    )))
}

/// Runs `work` once on each of `threads` workers: scoped threads, or inline when there is one
/// (always inline on wasm32, which has no threads: the browser runs long jobs in a Web Worker).
pub(crate) fn on_workers(threads: usize, work: impl Fn() + Sync) {
    if threads <= 1 || cfg!(target_arch = "wasm32") {
        work();
        return;
    }
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(&work);
        }
    });
}
