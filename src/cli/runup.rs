//! `ballpass runup`: one transient ramp, analysed as a spectrogram.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::RunupArgs;
use super::{check_range, check_rpm, print_json, usage};
use crate::analysis::runup::{RunupConfig, run_runup};
use crate::export::{csv, write_atomic_with};
use crate::physics::BearingModel;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &RunupArgs) -> Result<ExitCode> {
    let cfg = RunupConfig {
        from_rpm: a.from,
        to_rpm: a.to,
        duration_s: a.duration,
        settle_s: a.settle,
        frame_s: a.frame,
        max_freq_hz: a.max_freq_hz,
    };
    let (json_out, out) = (a.json, a.out.as_deref());
    check_rpm("--from", cfg.from_rpm)?;
    check_rpm("--to", cfg.to_rpm)?;
    if !(cfg.duration_s > 0.0 && cfg.duration_s <= 1000.0) {
        return usage(format!(
            "--duration = {}: must be in (0, 1000] s",
            cfg.duration_s
        ));
    }
    check_range(
        "--frame",
        cfg.frame_s,
        0.01,
        cfg.duration_s,
        "s (at most --duration)",
    )?;
    check_range("--settle", cfg.settle_s, 0.0, 1000.0, "s")?;
    check_range("--max-freq-hz", cfg.max_freq_hz, 1.0, 1e6, "Hz")?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let t0 = std::time::Instant::now();
    let r = run_runup(&model, &cfg, None)?;
    let elapsed = t0.elapsed().as_secs_f64();
    if let Some(out) = out {
        write_atomic_with(out, |w| csv::runup(w, &r.frames))?;
    }
    if json_out {
        return print_json(&json!({
            "scenario": s.name,
            "time_s": r.frames.iter().map(|f| f.time_s).collect::<Vec<_>>(),
            "rpm": r.frames.iter().map(|f| f.rpm).collect::<Vec<_>>(),
            "bpf_hz": r.frames.iter().map(|f| f.bpf_hz).collect::<Vec<_>>(),
            "amplitude_at_bpf_m": {
                "x": r.frames.iter().map(|f| f.amplitude_at_bpf_m.x).collect::<Vec<_>>(),
                "y": r.frames.iter().map(|f| f.amplitude_at_bpf_m.y).collect::<Vec<_>>(),
            },
            "ridge_rpm": r.ridge_rpm,
            "ridge_amplitude_m": r.ridge_amplitude_m,
            "resolution_rpm": r.resolution_rpm,
            "elapsed_s": elapsed,
        }));
    }
    println!(
        "{}: run-up {}–{} rpm in {} s ({} frames of {} s, {:.1} rpm apart)",
        s.name,
        cfg.from_rpm,
        cfg.to_rpm,
        cfg.duration_s,
        r.frames.len(),
        cfg.frame_s,
        r.resolution_rpm
    );
    println!(
        "  ridge maximum at the BPF: x at {:.0} rpm ({:.3e} m), y at {:.0} rpm ({:.3e} m)",
        r.ridge_rpm.x, r.ridge_amplitude_m.x, r.ridge_rpm.y, r.ridge_amplitude_m.y
    );
    println!("  computed in {elapsed:.2} s");
    if let Some(out) = out {
        println!("  wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}
