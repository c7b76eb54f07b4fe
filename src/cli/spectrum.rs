//! `ballpass spectrum`: the vibration spectrum (or envelope spectrum) at one speed.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::SpectrumArgs;
use super::{check_range, check_rpm, print_json};
use crate::analysis::envelope::{acceleration, envelope_spectrum};
use crate::analysis::spectrum::{Spectrum, SpectrumAnalyzer, Window, amplitude_at};
use crate::analysis::steady_record;
use crate::export::{csv, write_atomic_with};
use crate::physics::BearingModel;
use crate::physics::modal::Xy;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &SpectrumArgs) -> Result<ExitCode> {
    check_rpm("--rpm", a.rpm)?;
    check_range("--settle", a.settle, 0.0, 1000.0, "s")?;
    check_range("--record", a.record, 0.01, 1000.0, "s")?;
    check_range("--max-freq-hz", a.max_freq_hz, 1.0, 1e6, "Hz")?;
    if a.envelope {
        check_range("--band-lo-hz", a.band_lo_hz, 0.0, 1e6, "Hz")?;
        check_range(
            "--band-hi-hz",
            a.band_hi_hz,
            a.band_lo_hz,
            1e6,
            "Hz (above --band-lo-hz)",
        )?;
    }
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let rec = steady_record(&model, a.rpm, a.settle, a.record, None)?;
    let freqs = model
        .kinematics
        .frequencies(a.rpm, s.assembly.outer_race_speed_rpm);
    let (sx, sy, unit) = if a.envelope {
        let ax = acceleration(&rec.vx_m_s, rec.dt_s);
        let ay = acceleration(&rec.vy_m_s, rec.dt_s);
        (
            envelope_spectrum(&ax, rec.dt_s, a.band_lo_hz, a.band_hi_hz, a.max_freq_hz),
            envelope_spectrum(&ay, rec.dt_s, a.band_lo_hz, a.band_hi_hz, a.max_freq_hz),
            "m/s²",
        )
    } else {
        let mut an = SpectrumAnalyzer::new();
        (
            an.amplitude_spectrum(&rec.x_m, rec.dt_s, Window::Hann, true, Some(a.max_freq_hz)),
            an.amplitude_spectrum(&rec.y_m, rec.dt_s, Window::Hann, true, Some(a.max_freq_hz)),
            "m",
        )
    };
    let at_bpf = Xy {
        x: amplitude_at(&rec.x_m, rec.dt_s, freqs.bpf_hz, Window::Hann),
        y: amplitude_at(&rec.y_m, rec.dt_s, freqs.bpf_hz, Window::Hann),
    };
    if let Some(out) = &a.out {
        write_atomic_with(out, |w| csv::spectrum(w, &sx, &sy, unit))?;
    }
    let lo = 2.0 * sx.resolution_hz();
    let px = sx.peak_in(lo, a.max_freq_hz);
    let py = sy.peak_in(lo, a.max_freq_hz);
    if a.json {
        return print_json(&json!({
            "rpm": a.rpm,
            "envelope": a.envelope,
            "unit": unit,
            "freq_hz": sx.freq_hz,
            "amplitude_m": {"x": sx.amplitude, "y": sy.amplitude},
            "bpf_hz": freqs.bpf_hz,
            "frequencies_hz": freqs,
            "amplitude_at_bpf_m": at_bpf,
            "peak": {
                "x": px.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
                "y": py.map(|p| json!({"freq_hz": p.0, "amplitude": p.1})),
            },
        }));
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
    println!(
        "  amplitude at the BPF: x {:.4e} m, y {:.4e} m",
        at_bpf.x, at_bpf.y
    );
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
