//! The answers of the command line's `--json`, built in one place so that the command line
//! and the Python package give the same keys and the same numbers: each function takes the
//! validated scenario (and what was computed from it) and returns the JSON value that
//! `ballpass <subcommand> --json` prints.

use serde_json::{Value, json};

use crate::analysis::envelope::envelope;
use crate::analysis::spectrum::{
    Spectrum as AmplitudeSpectrum, SpectrumAnalyzer, Window, amplitude_at,
};
use crate::analysis::sweep::SweepResult;
use crate::analysis::{AnalysisError, FreeVibration};
use crate::analysis::{RecordSpec, steady_record};
use crate::physics::hertz::{HertzContact, Race};
use crate::physics::kinematics::CharacteristicFrequencies;
use crate::physics::kinematics::Kinematics;
use crate::physics::modal::Xy;
use crate::physics::modal::{BallPassRange, ModalPoint};
use crate::physics::plastic::{Regime, YieldOnset};
use crate::physics::{BearingModel, PhysicsError, modal as modal_analysis};
use crate::scenario::{Reproduces, Scenario};

/// Why an answer could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The model could not be built or analysed.
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// An analysis failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// Free-vibration record length of `modal`, s (0.5 Hz resolution before refinement).
pub const FREE_VIBRATION_S: f64 = 2.0;
/// Cage positions over a ball pass at which `modal` samples the natural frequencies' range.
pub const RANGE_SAMPLES: usize = 72;

/// What `modal` computes: the model, its static equilibrium and modes at cage angle 0, their
/// range over a ball pass and the free vibration.
pub struct Modal {
    /// The model of the scenario.
    pub model: BearingModel,
    /// Equilibrium and modes at cage angle 0.
    pub point: ModalPoint,
    /// The natural frequencies' range over a ball pass.
    pub range: BallPassRange,
    /// The free vibration's frequencies.
    pub free: FreeVibration,
}

impl Modal {
    /// The modal analysis of `s`.
    pub fn of(s: &Scenario) -> Result<Self, ReportError> {
        let model = BearingModel::new(&s.assembly)?;
        let point = modal_analysis::analyse_at(&model, 0.0)?;
        let range = modal_analysis::ball_pass_range(&model, RANGE_SAMPLES)?;
        let free = crate::analysis::free_vibration(&model, FREE_VIBRATION_S)?;
        Ok(Self {
            model,
            point,
            range,
            free,
        })
    }
}

/// The ball load `contact` reports, N: `load_n`, else the most loaded ball's at the static
/// equilibrium (0 without a load).
pub fn contact_load_n(model: &BearingModel, load_n: Option<f64>) -> Result<f64, ReportError> {
    Ok(match load_n {
        Some(q) => q,
        None => modal_analysis::analyse_at(model, 0.0)?
            .most_loaded_ball
            .map_or(0.0, |b| b.load_n),
    })
}

/// The seed paper's headline numbers (Table 3 and its speed sweeps).
pub mod paper {
    /// Natural frequency along x, Hz.
    pub const FX_HZ: f64 = 212.40;
    /// Natural frequency along y, Hz.
    pub const FY_HZ: f64 = 179.95;
    /// Resonance speed in x, rpm.
    pub const RESONANCE_X_RPM: f64 = 3050.0;
    /// Resonance speed in y ("about"), rpm.
    pub const RESONANCE_Y_RPM: f64 = 2500.0;
}

/// `kinematics`: the shaft, cage, ball-pass and defect frequencies of `s` at `rpm`.
pub fn kinematics(s: &Scenario, rpm: f64) -> Result<Value, ReportError> {
    let (k, angles) = kinematics_of(s)?;
    let outer = s.assembly.outer_race_speed_rpm;
    let mut v = json!({
        "rpm": rpm,
        "outer_race_rpm": outer,
        "gamma": k.gamma,
        "frequencies_hz": k.frequencies(rpm, outer),
    });
    if let Some(a) = angles {
        v["contact_angles"] = a;
    }
    Ok(v)
}

/// The kinematic constants a scenario runs with: at the nominal contact angle, or where the
/// bearing carries axial load or preload ([`crate::physics::axial`]) at the loaded balls'
/// operating angle, with the angles as JSON (None for the seed paper's radial model).
pub fn kinematics_of(s: &Scenario) -> Result<(Kinematics, Option<Value>), ReportError> {
    let a = &s.assembly;
    if !crate::physics::axial::applies(a) {
        return Ok((Kinematics::new(&a.geometry), None));
    }
    let (m, st) = crate::physics::axial::static_state(a)?;
    // The frequencies the simulation shows: its massless balls' angle (docs/model.md §7).
    let massless = m.massless().solve(
        [a.shaft.force_x_n(), a.shaft.load_y_n, a.shaft.load_z_n],
        0.0,
    )?;
    let op = massless.operating_contact_angle_rad();
    let g = crate::bearing::Geometry {
        contact_angle_rad: op,
        ..a.geometry
    };
    Ok((Kinematics::new(&g), Some(contact_angles_json(&m, &st))))
}

/// The contact angles and axial state of a mounting's static solution.
pub fn contact_angles_json(
    m: &crate::physics::axial::Mounting,
    st: &crate::physics::axial::StaticState,
) -> Value {
    let rows: Vec<Value> = st
        .rows
        .iter()
        .map(|r| {
            json!({
                "contact_angle_deg": r.iter().map(|b| b.contact_angle_rad.to_degrees()).collect::<Vec<_>>(),
                "load_n": r.iter().map(|b| b.load_n).collect::<Vec<_>>(),
                "outer_contact_angle_deg": r.iter().map(|b| b.outer_contact_angle_rad.to_degrees()).collect::<Vec<_>>(),
                "outer_load_n": r.iter().map(|b| b.outer_load_n).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "nominal_deg": m.race.nominal_contact_angle_rad.to_degrees(),
        "free_deg": m.race.free_contact_angle_rad.to_degrees(),
        "operating_deg": st.operating_contact_angle_rad().to_degrees(),
        "rows": rows,
        "displacement_m": st.displacement_m,
        "axial_stiffness_n_per_m": st.stiffness_n_per_m[2][2],
        "radial_stiffness_n_per_m": st.stiffness_n_per_m[0][0],
        "tilting_stiffness_n_m_per_rad": st.tilting_stiffness_n_m_per_rad,
        "moment_n_m": st.moment_n_m,
        "row_stations_m": m.rows.iter().map(|r| r.station_m).collect::<Vec<_>>(),
        "preload_n": m.preload_n,
        "loaded_balls": st.loaded_balls(),
        "speed_effects": m.speed,
    })
}

/// `ballpass life --json`: load ratings, rating life and static safety at `rpm`.
pub fn life(s: &Scenario, rpm: f64) -> Result<Value, ReportError> {
    let a = &s.assembly;
    let (m, st) = crate::physics::axial::static_state(a)?;
    let l = crate::physics::life::life(a, &m, &st, rpm)?;
    let mut v = serde_json::to_value(&l).unwrap_or(Value::Null);
    v["scenario"] = json!(s.name);
    v["operating_contact_angle_deg"] = json!(l.operating_contact_angle_rad.to_degrees());
    v["contact_angles"] = contact_angles_json(&m, &st);
    Ok(v)
}

/// One Hertz contact at ball load `load_n`, N, with its yield onset.
fn contact_json(c: &HertzContact, y: &YieldOnset, load_n: f64) -> serde_json::Value {
    let (a, b) = c.semi_axes_m(load_n);
    let d = c.deflection_m(load_n);
    let ratio = d / y.critical_interference_m;
    json!({
        "kappa": c.kappa,
        "delta_star": c.delta_star,
        "a_star": c.a_star,
        "b_star": c.b_star,
        "elliptic_k": c.elliptic_k,
        "elliptic_e": c.elliptic_e,
        "curvature_sum_per_m": c.curvature.sum_per_m(),
        "curvature_difference": c.curvature.difference(),
        "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
        "equivalent_modulus_pa": c.equivalent_modulus_pa(),
        "semi_major_axis_m": a,
        "semi_minor_axis_m": b,
        "max_pressure_pa": c.max_pressure_pa(load_n),
        "deflection_m": d,
        "critical_interference_m": y.critical_interference_m,
        "critical_load_n": y.critical_load_n,
        "critical_pressure_pa": y.critical_pressure_pa,
        "equivalent_radius_m": y.equivalent_radius_m,
        "yielding_body": y.yielding_body,
        "yielding_material": y.yielding_material,
        "plastic_model": y.model.as_str(),
        "delta_ratio": ratio,
        "regime": Regime::of_ratio(ratio),
        "kogut_etsion_critical_interference_m": y.kogut_etsion_critical_interference_m,
    })
}

/// `contact`: both contacts of `model` (of `s`) at ball load `load_n`, N.
pub fn contact(s: &Scenario, model: &BearingModel, load_n: f64) -> Value {
    let c = &model.contacts;
    let (gov, gy) = c.governing();
    json!({
        "scenario": s.name,
        "load_n": load_n,
        "inner": contact_json(&c.inner, &c.inner_yield, load_n),
        "outer": contact_json(&c.outer, &c.outer_yield, load_n),
        "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
        "radial_stiffness_n_per_m1_5": model.law.radial_stiffness,
        "critical_interference_m": gy.critical_interference_m,
        "critical_load_n": gy.critical_load_n,
        "governing_contact": match gov {
            Race::Inner => "inner",
            Race::Outer => "outer",
        },
    })
}

/// `modal`: the static equilibrium and modes of `s` at cage angle 0, their range over a ball
/// pass and the free vibration's frequencies, as [`Modal::of`] computed them.
pub fn modal(s: &Scenario, m: &Modal) -> Value {
    let (model, p, range, free) = (&m.model, &m.point, &m.range, &m.free);
    let (lo, hi) = (range.lo, range.hi);
    let k = &model.kinematics;
    let f = p.natural_frequencies_hz;
    let labels = p.mode_labels();
    let paper_case = s.reproduces == Some(Reproduces::SeedPaper);
    let modes: Vec<_> = p
        .modes
        .iter()
        .zip(labels)
        .zip(free.modes_hz)
        .map(|((m, label), fv)| {
            json!({
                "label": label,
                "frequency_hz": m.frequency_hz,
                "direction_deg": m.direction_rad.to_degrees(),
                "damping_ratio": m.damping_ratio,
                "bpf_crossing_rpm": k.rpm_for_bpf(m.frequency_hz),
                "free_vibration_hz": fv,
            })
        })
        .collect();
    let mut modes = modes;
    for (m, r) in modes.iter_mut().zip(range.modes_hz) {
        m["range_hz"] = json!([r.0, r.1]);
    }
    let mut v = json!({
        "scenario": s.name,
        "natural_frequencies_hz": f,
        "modes": modes,
        "load_direction_deg": p.load_direction_rad.map(f64::to_degrees),
        "static_deflection_m": p.static_deflection_m,
        "stiffness_n_per_m": p.stiffness_n_per_m,
        "damping_ratio": p.damping_ratio,
        "natural_frequency_range_hz": {
            "x": [lo.x, hi.x],
            "y": [lo.y, hi.y],
        },
        "free_vibration_hz": {"x": free.x_hz, "y": free.y_hz},
        "free_vibration_search_hz": [free.search_hz.0, free.search_hz.1],
        "bpf_crossing_rpm": {"x": k.rpm_for_bpf(f.x), "y": k.rpm_for_bpf(f.y)},
        "most_loaded_ball": p.most_loaded_ball,
    });
    if paper_case {
        v["paper"] = json!({"natural_frequencies_hz": {"x": paper::FX_HZ, "y": paper::FY_HZ}});
    }
    if let Some(a) = &model.axial {
        v["contact_angles"] = contact_angles_json(&a.mounting, &a.state);
        v["axial_natural_frequency_hz"] =
            json!((a.state.stiffness_n_per_m[2][2] / model.mass_kg).sqrt() / std::f64::consts::TAU);
    }
    v
}

/// A sweep's speeds, BPFs, amplitudes at the BPF and resonance speeds (`sweep --json`, and
/// each direction of a continuation).
pub fn sweep(r: &SweepResult) -> Value {
    json!({
        "rpm": r.points.iter().map(|p| p.rpm).collect::<Vec<_>>(),
        "bpf_hz": r.points.iter().map(|p| p.bpf_hz).collect::<Vec<_>>(),
        "amplitude_at_bpf_m": {
            "x": r.points.iter().map(|p| p.amplitude_at_bpf_m.x).collect::<Vec<_>>(),
            "y": r.points.iter().map(|p| p.amplitude_at_bpf_m.y).collect::<Vec<_>>(),
        },
        "resonance_rpm": r.resonance_rpm,
        "peak_amplitude_m": r.peak_amplitude_m,
    })
}

/// What `spectrum` computes at one speed: the x and y amplitude spectra of the displacement, or
/// of the acceleration's envelope in a band, and the amplitudes at the lines that matter (the
/// BPF; for an envelope the fault frequencies), read by an exact-frequency DFT.
pub struct Spectrum {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// The envelope band, Hz (None: the displacement's spectrum).
    pub band_hz: Option<(f64, f64)>,
    /// Spectra up to this frequency, Hz.
    pub max_freq_hz: f64,
    /// `"m"` or `"m/s²"`.
    pub unit: &'static str,
    /// The characteristic frequencies at `rpm`.
    pub frequencies: CharacteristicFrequencies,
    /// The x spectrum.
    pub x: AmplitudeSpectrum,
    /// The y spectrum.
    pub y: AmplitudeSpectrum,
    /// Each line's name, frequency (Hz) and amplitude in x and y.
    pub lines: Vec<(&'static str, f64, Xy)>,
}

impl Spectrum {
    /// The record `spectrum` keeps: the displacement up to `max_freq_hz`, or the acceleration
    /// up to the envelope band's top `band_hi_hz`.
    pub fn record_spec(max_freq_hz: f64, band_hi_hz: Option<f64>) -> RecordSpec {
        match band_hi_hz {
            Some(hi) => RecordSpec::acceleration(hi),
            None => RecordSpec::displacement(max_freq_hz),
        }
    }

    /// The spectra of `model` at `rpm` (outer race at `outer_rpm`) after `times.0` s of
    /// settling, over `times.1` s, up to `max_freq_hz`; of the envelope in `band` when given.
    pub fn of(
        model: &std::sync::Arc<BearingModel>,
        outer_rpm: f64,
        rpm: f64,
        times: (f64, f64),
        max_freq_hz: f64,
        band: Option<(f64, f64)>,
    ) -> Result<Self, ReportError> {
        let spec = Self::record_spec(max_freq_hz, band.map(|b| b.1));
        let rec = steady_record(model, rpm, times.0, times.1, spec, None)?;
        let freqs = model.kinematics.frequencies(rpm, outer_rpm);
        let mut an = SpectrumAnalyzer::new();
        // The envelope signals (envelope mode) or the displacements, and the lines read at
        // their exact frequencies (no scalloping loss): the fault frequencies of the envelope,
        // the BPF of the displacement.
        let (sig_x, sig_y, unit) = match band {
            Some((lo, hi)) => (
                envelope(&rec.ax_m_s2, rec.dt_s, lo, hi),
                envelope(&rec.ay_m_s2, rec.dt_s, lo, hi),
                "m/s²",
            ),
            None => (rec.x_m.clone(), rec.y_m.clone(), "m"),
        };
        let x = an.amplitude_spectrum(&sig_x, rec.dt_s, Window::Hann, true, Some(max_freq_hz));
        let y = an.amplitude_spectrum(&sig_y, rec.dt_s, Window::Hann, true, Some(max_freq_hz));
        let at = |f: f64| Xy {
            x: amplitude_at(&sig_x, rec.dt_s, f, Window::Hann),
            y: amplitude_at(&sig_y, rec.dt_s, f, Window::Hann),
        };
        let names: Vec<(&'static str, f64)> = if band.is_some() {
            vec![
                ("BPFO", freqs.bpfo_hz),
                ("2×BPFO", 2.0 * freqs.bpfo_hz),
                ("BPFI", freqs.bpfi_hz),
                ("2×BPFI", 2.0 * freqs.bpfi_hz),
                ("2·BSF", 2.0 * freqs.bsf_hz),
                ("FTF", freqs.ftf_hz),
                ("f_s", freqs.shaft_hz),
            ]
        } else {
            vec![("BPF", freqs.bpf_hz)]
        };
        let lines = names.iter().map(|&(n, f)| (n, f, at(f))).collect();
        Ok(Self {
            rpm,
            band_hz: band,
            max_freq_hz,
            unit,
            frequencies: freqs,
            x,
            y,
            lines,
        })
    }
}

/// `spectrum --json`: the spectra, their strongest peaks above two bins and the lines.
pub fn spectrum(sp: &Spectrum) -> Value {
    let (sx, sy) = (&sp.x, &sp.y);
    let lo = 2.0 * sx.resolution_hz();
    let px = sx.peak_in(lo, sp.max_freq_hz);
    let py = sy.peak_in(lo, sp.max_freq_hz);
    let mut v = json!({
        "rpm": sp.rpm,
        "envelope": sp.band_hz.is_some(),
        "unit": sp.unit,
        "freq_hz": sx.freq_hz,
        "bpf_hz": sp.frequencies.bpf_hz,
        "frequencies_hz": sp.frequencies,
        "peak": {
            "x": px.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
            "y": py.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
        },
    });
    match sp.band_hz {
        Some((lo, hi)) => {
            v["amplitude_m_s2"] = json!({"x": sx.amplitude, "y": sy.amplitude});
            v["band_hz"] = json!([lo, hi]);
            v["envelope_at_m_s2"] = sp
                .lines
                .iter()
                .map(|(n, f, xy)| json!({"line": n, "freq_hz": f, "x": xy.x, "y": xy.y}))
                .collect();
        }
        None => {
            v["amplitude_m"] = json!({"x": sx.amplitude, "y": sy.amplitude});
            v["amplitude_at_bpf_m"] = json!(sp.lines[0].2);
        }
    }
    v
}

/// `runup --json`: the ramp's frames (time, speed, BPF and amplitude at the BPF) and the
/// ridge's maximum.
pub fn runup(s: &Scenario, r: &crate::analysis::runup::RunupResult) -> Value {
    let f = &r.frames;
    json!({
        "scenario": s.name,
        "time_s": f.iter().map(|f| f.time_s).collect::<Vec<_>>(),
        "rpm": f.iter().map(|f| f.rpm).collect::<Vec<_>>(),
        "bpf_hz": f.iter().map(|f| f.bpf_hz).collect::<Vec<_>>(),
        "amplitude_at_bpf_m": {
            "x": f.iter().map(|f| f.amplitude_at_bpf_m.x).collect::<Vec<_>>(),
            "y": f.iter().map(|f| f.amplitude_at_bpf_m.y).collect::<Vec<_>>(),
        },
        "ridge_rpm": r.ridge_rpm,
        "ridge_amplitude_m": r.ridge_amplitude_m,
        "resolution_rpm": r.resolution_rpm,
    })
}

/// `poincare --json`: the section at `rpm`, its class, peak-to-peak and λ₁.
pub fn poincare(s: &Scenario, rpm: f64, sec: &crate::analysis::poincare::Section) -> Value {
    use crate::analysis::poincare::Periodicity;
    json!({
        "scenario": s.name,
        "rpm": rpm,
        "strobe": sec.strobe,
        "period_s": sec.period_s,
        "periodicity": sec.periodicity.label(),
        "period": match sec.periodicity {
            Periodicity::Period(n) => Some(n),
            _ => None,
        },
        "peak_to_peak_m": sec.peak_to_peak_m,
        "lyapunov": sec.lyapunov.as_ref().map(|l| json!({
            "exponent_per_s": l.exponent_per_s,
            "per_period": l.per_period,
            "second_half_per_s": l.second_half_per_s,
            "running_per_s": l.running_per_s,
        })),
        "points": sec.points,
    })
}

/// `bifurcation --json`: the key swept and its branches (each direction's points in ascending
/// order of the value).
pub fn bifurcation(param: &str, branches: &[crate::analysis::lab::Branch]) -> Value {
    json!({
        "param": param,
        "branches": branches,
    })
}

/// `map --json`: the grid's keys, values and points (`points[j * nx + i]` is (x_i, y_j)) and
/// the RK4 steps taken.
pub fn map(r: &crate::analysis::lab::MapResult) -> Value {
    json!({
        "x_key": r.x_key,
        "y_key": r.y_key,
        "x_values": r.x_values,
        "y_values": r.y_values,
        "points": r.points.iter().map(|p| json!({
            "x": p.x,
            "y": p.y,
            "amplitude_at_bpf_m": p.amplitude_at_bpf_m,
            "peak_to_peak_m": p.peak_to_peak_m,
            "periodicity": p.periodicity.label(),
            "lyapunov_per_period": p.lyapunov_per_period,
        })).collect::<Vec<_>>(),
        "steps": r.steps,
    })
}

/// The preset `diagnose` uses when none is named: the CWRU records' bearing.
pub const DIAGNOSE_PRESET: &str = "6205-2rs-steel";

/// What a diagnosis read: its label ("file, channel" or "simulated …"), sample count, unit
/// and what the diagnosis added to a simulated record.
pub struct RecordLabel<'a> {
    /// "file, channel" or "simulated …".
    pub source: &'a str,
    /// Samples read.
    pub samples: usize,
    /// Their unit.
    pub unit: &'a str,
    /// The default noise floor added to a noiseless simulated record, if any.
    pub note: Option<&'a str>,
}

/// `diagnose --json`: the diagnosis, its band, the record and the bearing's name.
pub fn diagnosis(
    d: &crate::analysis::diagnose::Diagnosis,
    record: &RecordLabel<'_>,
    bearing: &str,
) -> Result<Value, serde_json::Error> {
    let mut v = serde_json::to_value(d)?;
    v["band_hz"] = json!([d.band.lo_hz, d.band.hi_hz]);
    v["record"] = json!({
        "source": record.source,
        "samples": record.samples,
        "unit": record.unit,
        "note": record.note,
    });
    v["bearing"] = json!(bearing);
    Ok(v)
}

/// `ballpass orbit --json`: the orbit, its scenario and λ₁ = ln|μ₁|/T.
pub fn orbit(s: &Scenario, o: &crate::analysis::orbit::Orbit) -> Result<Value, serde_json::Error> {
    let mut v = serde_json::to_value(o)?;
    v["scenario"] = json!(s.name);
    v["lyapunov_per_s"] = json!(o.largest_multiplier().ln() / o.period_s);
    Ok(v)
}

/// `ballpass continuation --json` without its timing: the branch as followed.
pub fn continuation(b: &crate::analysis::orbit::Branch) -> Result<Value, serde_json::Error> {
    serde_json::to_value(b)
}

/// The branch of [`continuation`] with `switched`: the branches switched onto at its period
/// doublings (each as [`crate::analysis::orbit::SwitchedBranch`], or `{at, error}` where none
/// was found).
pub fn continuation_switched(
    b: &crate::analysis::orbit::Branch,
    switched: &[crate::analysis::orbit::Switched],
) -> Result<Value, serde_json::Error> {
    let mut v = continuation(b)?;
    v["switched"] = Value::Array(
        switched
            .iter()
            .map(|r| match r {
                Ok(sw) => serde_json::to_value(sw),
                Err((at, e)) => Ok(serde_json::json!({ "at": at, "error": e })),
            })
            .collect::<Result<_, _>>()?,
    );
    Ok(v)
}
