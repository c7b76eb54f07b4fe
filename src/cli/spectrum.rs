//! `ballpass spectrum`: the vibration spectrum (or envelope spectrum) at one speed.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::{ScenarioArgs, SpectrumArgs};
use super::cost::{self, Cost};
use super::{check_out, check_range, check_rpm, check_step_at, print_json, usage};
use crate::analysis::spectrum::Spectrum;
use crate::export::{csv, write_atomic_with};
use crate::physics::BearingModel;
use crate::report;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &SpectrumArgs, allow_large: bool) -> Result<ExitCode> {
    if let Some(out) = &a.out {
        check_out("--out", out)?;
    }
    let Some(rpm) = a.rpm else {
        return usage("--rpm is required (or --measured FILE, whose speed is used)");
    };
    let a = &SpectrumArgs {
        rpm: Some(rpm),
        ..a.clone()
    };
    let a_rpm = rpm;
    check_rpm("--rpm", a_rpm)?;
    check_range("--settle", a.settle, 0.0, 1000.0, "s")?;
    check_range("--record", a.record, 0.01, 1000.0, "s")?;
    check_range("--max-freq-hz", a.max_freq_hz, 1.0, 1e6, "Hz")?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    check_step_at("--rpm", a_rpm, &model)?;
    if a.envelope {
        check_envelope_band(a.band_lo_hz, a.band_hi_hz, model.time_step_s)?;
    }
    let spec = report::Spectrum::record_spec(a.max_freq_hz, a.envelope.then_some(a.band_hi_hz));
    let dt = model.time_step_s;
    let kept = a.record * spec.rate_hz(dt);
    let transforms = if a.envelope { 3.0 } else { 1.0 };
    cost::check(
        "--settle/--record",
        Cost {
            steps: (a.settle + a.record) / dt,
            bytes_written: if a.out.is_some() {
                a.max_freq_hz * a.record * 45.0
            } else {
                0.0
            },
            memory_bytes: spec.bytes(a.record, dt) + transforms * cost::transform_bytes(kept),
        },
        allow_large,
        "use a shorter --record or --settle, or a coarser solver.time_step_s",
    )?;
    let band = a.envelope.then_some((a.band_lo_hz, a.band_hi_hz));
    let sp = report::Spectrum::of(
        &model,
        s.assembly.outer_race_speed_rpm,
        a_rpm,
        (a.settle, a.record),
        a.max_freq_hz,
        band,
    )?;
    let (freqs, sx, sy, unit, line_values) = (&sp.frequencies, &sp.x, &sp.y, sp.unit, &sp.lines);
    if let Some(out) = &a.out {
        let unit = if a.envelope { "m_s2" } else { "m" };
        write_atomic_with(out, |w| csv::spectrum(w, sx, sy, unit))?;
    }
    if a.json {
        return print_json(&report::spectrum(&sp));
    }
    println!(
        "{} at {} rpm: settled {} s, recorded {} s ({:.2} Hz bins){}",
        s.name,
        a_rpm,
        a.settle,
        a.record,
        sx.resolution_hz(),
        if a.envelope {
            format!(
                ", envelope of the acceleration in {}–{} Hz",
                a.band_lo_hz, a.band_hi_hz
            )
        } else {
            String::new()
        }
    );
    println!(
        "  BPF {:.2} Hz  BPFO {:.2}  BPFI {:.2}  2·BSF {:.2}  FTF {:.2}  f_s {:.2}",
        freqs.bpf_hz,
        freqs.bpfo_hz,
        freqs.bpfi_hz,
        2.0 * freqs.bsf_hz,
        freqs.ftf_hz,
        freqs.shaft_hz
    );
    if let Some(note) = super::no_preload_note(&model) {
        println!("  {note}");
    }
    if a.envelope {
        println!("  envelope amplitude at the fault frequencies (exact-frequency DFT), m/s²:");
        for (n, f, xy) in line_values {
            println!("    {n:<7} {f:8.2} Hz   x {:.4e}   y {:.4e}", xy.x, xy.y);
        }
    } else {
        let xy = line_values[0].2;
        println!("  amplitude at the BPF: x {:.4e} m, y {:.4e} m", xy.x, xy.y);
    }
    let show = |axis: &str, s: &Spectrum| {
        let mut idx: Vec<usize> = (1..s.amplitude.len().saturating_sub(1))
            .filter(|&i| {
                s.amplitude[i] >= s.amplitude[i - 1] && s.amplitude[i] > s.amplitude[i + 1]
            })
            .collect();
        idx.sort_by(|&a, &b| s.amplitude[b].total_cmp(&s.amplitude[a]));
        let lines: Vec<String> = idx
            .iter()
            .take(5)
            .map(|&i| format!("{:.1} Hz: {:.3e}", s.freq_hz[i], s.amplitude[i]))
            .collect();
        println!("  strongest lines in {axis} ({unit}): {}", lines.join(", "));
    };
    show("x", sx);
    show("y", sy);
    if let Some(out) = &a.out {
        println!("  wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The envelope band must be a band (lo < hi) below the Nyquist frequency of the step.
fn check_envelope_band(lo_hz: f64, hi_hz: f64, dt_s: f64) -> Result<()> {
    let nyquist = 0.5 / dt_s;
    check_range(
        "--band-lo-hz",
        lo_hz,
        0.0,
        nyquist,
        "Hz (below the Nyquist frequency 1/(2 dt))",
    )?;
    check_range(
        "--band-hi-hz",
        hi_hz,
        lo_hz,
        nyquist,
        "Hz (between --band-lo-hz and the Nyquist frequency 1/(2 dt))",
    )?;
    if !(hi_hz > lo_hz) {
        return usage(format!(
            "--band-hi-hz = {hi_hz}: must be above --band-lo-hz = {lo_hz} (a band of zero width holds no signal)"
        ));
    }
    Ok(())
}

/// `ballpass spectrum --measured FILE`: the record beside the scenario's simulated sensor signal
/// at the record's speed ([`crate::analysis::compare`]).
pub(super) fn run_measured(sargs: &ScenarioArgs, a: &SpectrumArgs) -> Result<ExitCode> {
    for (flag, p) in [("--out", &a.out), ("--png", &a.png)] {
        if let Some(p) = p {
            check_out(flag, p)?;
        }
    }
    check_range("--max-freq-hz", a.max_freq_hz, 1.0, 1e6, "Hz")?;
    check_range("--record", a.record, 0.5, 100.0, "s")?;
    let s = super::diagnose::scenario_for_measured(sargs)?;
    let Some(path) = &a.measured else {
        return usage("--measured FILE is required here");
    };
    let src = super::diagnose::measured_source(path, a.channel.as_deref(), a.fs, a.rpm, &s)?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    check_step_at("the record's speed", src.rpm, &model)?;
    super::diagnose::check_sensor_rate(&s)?;
    let freqs = model
        .kinematics
        .frequencies(src.rpm, s.assembly.outer_race_speed_rpm);
    let unit_m_s2 = if src.unit == "g" {
        crate::analysis::compare::STANDARD_GRAVITY_M_S2
    } else {
        1.0
    };
    let c = crate::analysis::compare::compare(
        crate::analysis::compare::MeasuredInput {
            samples: &src.samples,
            fs_hz: src.fs_hz,
            rpm: src.rpm,
            unit_m_s2,
            unit: &src.unit,
            label: &src.label,
        },
        &model,
        &s.sensor,
        &freqs,
        &crate::analysis::diagnose::DiagnoseConfig::default(),
        a.record
            .max(src.samples.len() as f64 / src.fs_hz)
            .min(100.0),
        None,
    )?;
    let pick = |side: &crate::analysis::compare::Side| {
        if a.envelope {
            side.diagnosis.envelope_spectrum.clone()
        } else {
            side.spectrum.clone()
        }
    };
    let (m, sim) = (pick(&c.measured), pick(&c.simulated));
    let fmax = a.max_freq_hz.min(m.freq_hz.last().copied().unwrap_or(0.0));
    let grid: Vec<f64> = m
        .freq_hz
        .iter()
        .copied()
        .take_while(|f| *f <= fmax)
        .collect();
    let sim_on_grid: Vec<f64> = grid
        .iter()
        .map(|f| crate::analysis::compare::value_at(&sim, *f))
        .collect();
    let unit = if a.envelope {
        format!("{}2", src.unit)
    } else {
        src.unit.clone()
    };
    if let Some(out) = &a.out {
        write_atomic_with(out, |w| -> std::io::Result<()> {
            writeln!(w, "freq_hz,measured_{unit},simulated_{unit}")?;
            for (i, f) in grid.iter().enumerate() {
                writeln!(w, "{f},{:e},{:e}", m.amplitude[i], sim_on_grid[i])?;
            }
            Ok(())
        })?;
    }
    if let Some(png) = &a.png {
        super::render::comparison_png(png, &c, a.envelope, fmax, &s.name)?;
    }
    let lines = |d: &crate::analysis::diagnose::Diagnosis| {
        json!({
            "verdict": d.verdict,
            "scores": d.scores,
            "band_hz": [d.band.lo_hz, d.band.hi_hz],
            "measured_rates_hz": d.measured_rates_hz,
            "fs_hz": d.fs_hz,
        })
    };
    if a.json {
        return print_json(&json!({
            "rpm": c.rpm,
            "envelope": a.envelope,
            "unit": unit,
            "frequencies_hz": freqs,
            "freq_hz": grid,
            "measured": {"label": c.measured.label, "amplitude": &m.amplitude[..grid.len()],
                         "diagnosis": lines(&c.measured.diagnosis)},
            "simulated": {"label": c.simulated.label, "amplitude": sim_on_grid,
                          "diagnosis": lines(&c.simulated.diagnosis)},
        }));
    }
    println!("measured:  {} at {} rpm", c.measured.label, c.rpm);
    println!("simulated: {} — {}", s.name, c.simulated.label);
    println!(
        "  BPFO {:.2} Hz  BPFI {:.2}  2·BSF {:.2}  FTF {:.2}  f_s {:.2}",
        freqs.bpfo_hz,
        freqs.bpfi_hz,
        2.0 * freqs.bsf_hz,
        freqs.ftf_hz,
        freqs.shaft_hz
    );
    println!("  {:<34} {:>18} {:>18}", "", "measured", "simulated");
    let (dm, ds) = (&c.measured.diagnosis, &c.simulated.diagnosis);
    println!("  {:<34} {:>18} {:>18}", "verdict", dm.verdict, ds.verdict);
    println!(
        "  {:<34} {:>18} {:>18}",
        "envelope band (Hz)",
        format!("{:.0}–{:.0}", dm.band.lo_hz, dm.band.hi_hz),
        format!("{:.0}–{:.0}", ds.band.lo_hz, ds.band.hi_hz)
    );
    for (name, fm, fs_) in [
        (
            "BPFI from its harmonics (Hz)",
            dm.measured_rates_hz.inner,
            ds.measured_rates_hz.inner,
        ),
        (
            "BPFO from its harmonics (Hz)",
            dm.measured_rates_hz.outer,
            ds.measured_rates_hz.outer,
        ),
        (
            "2·BSF from its harmonics (Hz)",
            dm.measured_rates_hz.ball,
            ds.measured_rates_hz.ball,
        ),
    ] {
        println!("  {name:<34} {fm:>18.2} {fs_:>18.2}");
    }
    println!(
        "  {:<34} {:>18} {:>18}",
        "scores inner/outer/ball (dB)",
        format!(
            "{:.0}/{:.0}/{:.0}",
            dm.scores.inner, dm.scores.outer, dm.scores.ball
        ),
        format!(
            "{:.0}/{:.0}/{:.0}",
            ds.scores.inner, ds.scores.outer, ds.scores.ball
        )
    );
    println!(
        "  {} spectrum ({unit}) at the fault frequencies: {}",
        if a.envelope {
            "squared envelope"
        } else {
            "amplitude"
        },
        [
            ("BPFO", freqs.bpfo_hz),
            ("BPFI", freqs.bpfi_hz),
            ("2·BSF", 2.0 * freqs.bsf_hz)
        ]
        .iter()
        .map(|(n, f)| format!(
            "{n} {:.3e} / {:.3e}",
            crate::analysis::compare::value_at(&m, *f),
            crate::analysis::compare::value_at(&sim, *f)
        ))
        .collect::<Vec<_>>()
        .join(", ")
    );
    if let Some(out) = &a.out {
        println!("  wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}
