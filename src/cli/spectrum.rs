//! `ballpass spectrum`: the vibration spectrum (or envelope spectrum) at one speed.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::SpectrumArgs;
use super::cost::{self, Cost};
use super::{check_out, check_range, check_rpm, check_step_at, print_json, usage};
use crate::analysis::envelope::envelope;
use crate::analysis::spectrum::{Spectrum, SpectrumAnalyzer, Window, amplitude_at};
use crate::analysis::{RecordSpec, steady_record};
use crate::export::{csv, write_atomic_with};
use crate::physics::BearingModel;
use crate::physics::modal::Xy;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &SpectrumArgs, allow_large: bool) -> Result<ExitCode> {
    if let Some(out) = &a.out {
        check_out("--out", out)?;
    }
    check_rpm("--rpm", a.rpm)?;
    check_range("--settle", a.settle, 0.0, 1000.0, "s")?;
    check_range("--record", a.record, 0.01, 1000.0, "s")?;
    check_range("--max-freq-hz", a.max_freq_hz, 1.0, 1e6, "Hz")?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    check_step_at("--rpm", a.rpm, &model)?;
    if a.envelope {
        check_envelope_band(a.band_lo_hz, a.band_hi_hz, model.time_step_s)?;
    }
    let spec = if a.envelope {
        RecordSpec::acceleration(a.band_hi_hz)
    } else {
        RecordSpec::displacement(a.max_freq_hz)
    };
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
    let rec = steady_record(&model, a.rpm, a.settle, a.record, spec, None)?;
    let freqs = model
        .kinematics
        .frequencies(a.rpm, s.assembly.outer_race_speed_rpm);
    let mut an = SpectrumAnalyzer::new();
    // The envelope signals (envelope mode) or the displacements, and the lines read at their
    // exact frequencies (no scalloping loss): the fault frequencies of the envelope, the BPF of
    // the displacement.
    let (sig_x, sig_y, unit) = if a.envelope {
        (
            envelope(&rec.ax_m_s2, rec.dt_s, a.band_lo_hz, a.band_hi_hz),
            envelope(&rec.ay_m_s2, rec.dt_s, a.band_lo_hz, a.band_hi_hz),
            "m/s²",
        )
    } else {
        (rec.x_m.clone(), rec.y_m.clone(), "m")
    };
    let sx = an.amplitude_spectrum(&sig_x, rec.dt_s, Window::Hann, true, Some(a.max_freq_hz));
    let sy = an.amplitude_spectrum(&sig_y, rec.dt_s, Window::Hann, true, Some(a.max_freq_hz));
    let at = |f: f64| Xy {
        x: amplitude_at(&sig_x, rec.dt_s, f, Window::Hann),
        y: amplitude_at(&sig_y, rec.dt_s, f, Window::Hann),
    };
    let lines: Vec<(&str, f64)> = if a.envelope {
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
    let line_values: Vec<(&str, f64, Xy)> = lines.iter().map(|&(n, f)| (n, f, at(f))).collect();
    if let Some(out) = &a.out {
        let unit = if a.envelope { "m_s2" } else { "m" };
        write_atomic_with(out, |w| csv::spectrum(w, &sx, &sy, unit))?;
    }
    let lo = 2.0 * sx.resolution_hz();
    let px = sx.peak_in(lo, a.max_freq_hz);
    let py = sy.peak_in(lo, a.max_freq_hz);
    if a.json {
        let mut v = json!({
            "rpm": a.rpm,
            "envelope": a.envelope,
            "unit": unit,
            "freq_hz": sx.freq_hz,
            "bpf_hz": freqs.bpf_hz,
            "frequencies_hz": freqs,
            "peak": {
                "x": px.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
                "y": py.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
            },
        });
        if a.envelope {
            v["amplitude_m_s2"] = json!({"x": sx.amplitude, "y": sy.amplitude});
            v["band_hz"] = json!([a.band_lo_hz, a.band_hi_hz]);
            v["envelope_at_m_s2"] = line_values
                .iter()
                .map(|(n, f, xy)| json!({"line": n, "freq_hz": f, "x": xy.x, "y": xy.y}))
                .collect();
        } else {
            v["amplitude_m"] = json!({"x": sx.amplitude, "y": sy.amplitude});
            v["amplitude_at_bpf_m"] = json!(line_values[0].2);
        }
        return print_json(&v);
    }
    println!(
        "{} at {} rpm: settled {} s, recorded {} s ({:.2} Hz bins){}",
        s.name,
        a.rpm,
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
        for (n, f, xy) in &line_values {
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
    show("x", &sx);
    show("y", &sy);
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
