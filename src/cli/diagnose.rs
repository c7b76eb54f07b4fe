//! `ballpass diagnose`: the fault diagnosis of a measured record or of the simulated scenario
//! ([`crate::analysis::diagnose`]).

use std::path::Path;
use std::process::ExitCode;

use anyhow::Result;

use super::args::{DiagnoseArgs, ScenarioArgs};
use super::{check_out, check_range, check_rpm, print_json, usage};
use crate::analysis::diagnose::{DiagnoseConfig, Diagnosis, diagnose};
use crate::export::write_atomic_with;
use crate::physics::kinematics::Kinematics;
use crate::scenario::Scenario;

pub use crate::report::DIAGNOSE_PRESET;

/// What was diagnosed.
pub(crate) struct Source {
    /// "file, channel" or "simulated …".
    pub label: String,
    /// The samples.
    pub samples: Vec<f64>,
    /// Their unit ("g", "m/s²").
    pub unit: String,
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// What the diagnosis added to a simulated record (the default noise floor), if anything.
    pub note: Option<String>,
}

/// The checked flags of `diagnose`: its scenario (the CWRU bearing by default) and settings.
pub(super) fn checked(
    sargs: &ScenarioArgs,
    a: &DiagnoseArgs,
) -> Result<(Scenario, DiagnoseConfig)> {
    for (flag, p) in [("--png", &a.png), ("--out", &a.out)] {
        if let Some(p) = p {
            check_out(flag, p)?;
        }
    }
    if let Some(f) = a.fs {
        check_range("--fs", f, 100.0, 10e6, "Hz")?;
    }
    if let Some(r) = a.rpm {
        check_rpm("--rpm", r)?;
    }
    check_range("--threshold-db", a.threshold_db, 0.0, 100.0, "dB")?;
    check_range("--slip-tolerance", a.slip_tolerance, 0.0, 0.1, "")?;
    check_range("--min-kurtosis", a.min_kurtosis, -2.0, 1000.0, "")?;
    let s = scenario_for_measured(sargs)?;
    let cfg = DiagnoseConfig {
        band_hz: a.band_lo_hz.zip(a.band_hi_hz),
        threshold_db: a.threshold_db,
        slip_tolerance: a.slip_tolerance,
        min_kurtosis: a.min_kurtosis,
        ..Default::default()
    };
    Ok((s, cfg))
}

/// Whether `diagnose` is given several records (files, or a folder).
pub(super) fn many(a: &DiagnoseArgs) -> bool {
    a.measured.len() > 1 || a.measured.first().is_some_and(|p| p.is_dir())
}

/// `diagnose` of one record, or of the simulated scenario.
pub(super) fn run(sargs: &ScenarioArgs, a: &DiagnoseArgs) -> Result<ExitCode> {
    let (s, cfg) = checked(sargs, a)?;
    let source = match a.measured.first() {
        Some(path) => measured_source(path, a.channel.as_deref(), a.fs, a.rpm, &s)?,
        None => simulated_source(&s, a)?,
    };
    let d = diagnosis_of(&s, &source, &cfg)?;
    if let Some(out) = &a.out {
        write_atomic_with(out, |w| {
            writeln!(
                w,
                "freq_hz,envelope_amplitude_{}2",
                source.unit.replace('/', "_")
            )?;
            let e = &d.envelope_spectrum;
            for (f, v) in e.freq_hz.iter().zip(&e.amplitude) {
                writeln!(w, "{f},{v:e}")?;
            }
            Ok::<(), std::io::Error>(())
        })?;
    }
    if let Some(png) = &a.png {
        super::render::diagnosis_png(png, &d, &source.label, &source.unit, &s.name)?;
    }
    if a.json {
        let record = crate::report::RecordLabel {
            source: &source.label,
            samples: source.samples.len(),
            unit: &source.unit,
            note: source.note.as_deref(),
        };
        return print_json(&crate::report::diagnosis(&d, &record, &s.name)?);
    }
    print_text(&d, &source, &s.name);
    Ok(ExitCode::SUCCESS)
}

/// The scenario of the arguments, the CWRU bearing ([`DIAGNOSE_PRESET`]) when none is named.
pub(super) fn scenario_for_measured(sargs: &ScenarioArgs) -> Result<Scenario> {
    let sargs = if sargs.preset.is_none() && sargs.scenario.is_none() {
        ScenarioArgs {
            preset: Some(DIAGNOSE_PRESET.into()),
            ..sargs.clone()
        }
    } else {
        sargs.clone()
    };
    Ok(sargs.load()?)
}

/// The sensor rate must be at most half the integration rate.
pub(super) fn check_sensor_rate(s: &Scenario) -> Result<()> {
    if let Some(v) =
        crate::scenario::sensor_rate_violation(s.sensor.sample_rate_hz, s.assembly.time_step_s)
    {
        return usage(v.to_string());
    }
    Ok(())
}

/// Reads the measured record at `path` (channel, rate and speed given or from the file) for
/// scenario `s` (whose speed serves when neither gives one).
pub(super) fn measured_source(
    path: &Path,
    channel: Option<&str>,
    fs: Option<f64>,
    rpm: Option<f64>,
    s: &Scenario,
) -> Result<Source> {
    if let Some(f) = fs {
        check_range("--fs", f, 100.0, 10e6, "Hz")?;
    }
    if let Some(r) = rpm {
        check_rpm("--rpm", r)?;
    }
    let r = crate::measured::read(path, channel, fs, rpm)
        .map_err(|e| super::UsageError(e.to_string()))?;
    let Some(fs_hz) = r.fs_hz else {
        return usage(format!(
            "--measured {}: the file does not hold its sampling rate: give --fs (the CWRU \
             records: --fs 12000)",
            path.display()
        ));
    };
    let rpm = r.rpm.unwrap_or(s.shaft_speed_rpm);
    check_rpm("the record's speed (--rpm)", rpm)?;
    let unit = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"))
    {
        "g"
    } else {
        "unit"
    };
    Ok(Source {
        label: format!("{}, {}", path.display(), r.channel),
        samples: r.samples,
        unit: unit.into(),
        fs_hz,
        rpm,
        note: None,
    })
}

/// The simulated sensor signal of scenario `s` at `a`'s speed.
fn simulated_source(s: &Scenario, a: &DiagnoseArgs) -> Result<Source> {
    if a.channel.is_some() || a.fs.is_some() {
        return usage("--channel and --fs are for a --measured record");
    }
    check_range("--record", a.record, 0.5, 100.0, "s")?;
    check_range("--settle", a.settle, 0.0, 100.0, "s")?;
    let rpm = a.rpm.unwrap_or(s.shaft_speed_rpm);
    check_sensor_rate(s)?;
    let model = std::sync::Arc::new(crate::physics::BearingModel::new(&s.assembly)?);
    super::check_step_at("--rpm", rpm, &model)?;
    let (sensor, note) = s.sensor.for_diagnosis();
    let sig =
        crate::analysis::sensor::sensor_signal(&model, &sensor, rpm, a.settle, a.record, None)?;
    Ok(Source {
        label: crate::analysis::sensor::simulated_label(
            &s.name,
            rpm,
            &sig.describe(),
            note.as_deref(),
            "",
        ),
        note,
        fs_hz: sig.fs_hz,
        samples: sig.samples_m_s2,
        unit: "m/s²".into(),
        rpm,
    })
}

/// The diagnosis of `source` with `s`'s fault frequencies at the source's speed.
pub(crate) fn diagnosis_of(
    s: &Scenario,
    source: &Source,
    cfg: &DiagnoseConfig,
) -> Result<Diagnosis> {
    let freqs = Kinematics::new(&s.assembly.geometry)
        .frequencies(source.rpm, s.assembly.outer_race_speed_rpm);
    Ok(diagnose(
        &source.samples,
        source.fs_hz,
        source.rpm,
        &freqs,
        cfg,
    )?)
}

fn print_text(d: &Diagnosis, src: &Source, bearing: &str) {
    let f = &d.frequencies_hz;
    println!(
        "record: {} — {} samples at {} Hz ({:.2} s), {} rpm",
        src.label,
        src.samples.len(),
        d.fs_hz,
        d.duration_s,
        d.rpm
    );
    println!(
        "bearing: {bearing}: f_s {:.2} Hz, BPFO {:.2} Hz, BPFI {:.2} Hz, 2·BSF {:.2} Hz, FTF {:.2} Hz",
        f.shaft_hz,
        f.bpfo_hz,
        f.bpfi_hz,
        2.0 * f.bsf_hz,
        f.ftf_hz
    );
    let how = d.route.words(&d.band);
    println!(
        "band: {:.0}–{:.0} Hz ({how}spectral kurtosis {:.2})",
        d.band.lo_hz, d.band.hi_hz, d.band.kurtosis
    );
    println!(
        "lines of the squared envelope spectrum ({}², dB over the local median):",
        src.unit
    );
    for l in &d.lines {
        let name = match l.sideband {
            0 => format!("{}×{}", l.harmonic, l.fault.rate_label()),
            s => format!(
                "{}×{} {}{}",
                l.harmonic,
                l.fault.rate_label(),
                if s < 0 { "−" } else { "+" },
                if l.fault == crate::analysis::diagnose::Fault::Inner {
                    "f_s"
                } else {
                    "FTF"
                }
            ),
        };
        println!(
            "  {:<6} {:<16} expected {:>8.2} Hz   found {:>8.2} Hz   {:>10.3e}   {:>+6.1} dB",
            l.fault.name(),
            name,
            l.expected_hz,
            l.freq_hz,
            l.amplitude,
            l.prominence_db
        );
    }
    println!(
        "scores (dB): inner {:.1}   outer {:.1}   ball {:.1}   (a verdict needs {:.0} dB and a \
         band kurtosis of {})",
        d.scores.inner, d.scores.outer, d.scores.ball, d.threshold_db, d.min_kurtosis
    );
    let m = &d.measured_rates_hz;
    println!(
        "rates from the harmonics found (× f_s; kinematic in brackets): BPFI {:.3} ({:.3}), \
         BPFO {:.3} ({:.3}), 2·BSF {:.3} ({:.3})",
        m.inner / f.shaft_hz,
        f.bpfi_hz / f.shaft_hz,
        m.outer / f.shaft_hz,
        f.bpfo_hz / f.shaft_hz,
        m.ball / f.shaft_hz,
        2.0 * f.bsf_hz / f.shaft_hz
    );
    let sp = &d.speed;
    if sp.prominence_db != 0.0 {
        println!(
            "speed: {:.0} rpm given (shaft-harmonic comb {:.1} dB there); the comb is strongest at \
             {:.1} rpm ({:.1} dB){}",
            sp.given_rpm,
            sp.given_prominence_db,
            sp.from_signal_rpm,
            sp.prominence_db,
            if sp.used {
                ": the speed given has no comb, the fault frequencies follow the record's"
            } else {
                ""
            }
        );
    }
    if d.trials.len() > 1 {
        println!("bands tried (each fault's score is its best over the impulsive ones):");
        for t in &d.trials {
            println!(
                "  {:>5.0}–{:<5.0} Hz  {:<44} kurtosis {:>7.2}   inner {:>5.1}  outer {:>5.1}  ball {:>5.1} dB",
                t.band.lo_hz,
                t.band.hi_hz,
                t.route.words(&t.band).trim_end_matches(", "),
                t.band.kurtosis,
                t.scores.inner,
                t.scores.outer,
                t.scores.ball
            );
        }
    }
    for e in &d.explained_away {
        println!(
            "set aside: {e} (its fundamental is a line of the {} fault's harmonics or sidebands)",
            d.verdict
        );
    }
    let confidence = if d.fault().is_some() {
        format!(
            " (confidence {:.1} dB: its score's margin over the next fault)",
            d.confidence_db
        )
    } else {
        String::new()
    };
    match d.ambiguous_with.as_slice() {
        [] => println!("verdict: {}{confidence}", d.verdict),
        others => println!(
            "verdict: {} or {} (their lines lie within the slip tolerance of each other: the \
             envelope spectrum cannot tell them apart)",
            d.verdict,
            others.join(" or ")
        ),
    }
}
