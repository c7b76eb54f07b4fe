//! `ballpass runup`: one transient ramp, analysed as a spectrogram.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::RunupArgs;
use super::cost::{self, Cost};
use super::{check_out, check_range, check_rpm, check_step_at, print_json, usage};
use crate::analysis::runup::{RunupConfig, run_runup};
use crate::export::{csv, write_atomic_with};
use crate::physics::BearingModel;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &RunupArgs, allow_large: bool) -> Result<ExitCode> {
    let cfg = RunupConfig {
        from_rpm: a.from,
        to_rpm: a.to,
        duration_s: a.duration,
        settle_s: a.settle,
        frame_s: a.frame,
        max_freq_hz: a.max_freq_hz,
    };
    let (json_out, out) = (a.json, a.out.as_deref());
    if let Some(out) = out {
        check_out("--out", out)?;
    }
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
    check_step_at(
        if cfg.to_rpm >= cfg.from_rpm {
            "--to"
        } else {
            "--from"
        },
        cfg.to_rpm.max(cfg.from_rpm),
        &model,
    )?;
    let dt = model.time_step_s;
    let rate = crate::analysis::RecordSpec::displacement(cfg.max_freq_hz).rate_hz(dt);
    let frames = 2.0 * cfg.duration_s / cfg.frame_s;
    let bins = cfg.max_freq_hz * cfg.frame_s + 1.0;
    cost::check(
        "--duration/--frame",
        Cost {
            steps: (cfg.settle_s + cfg.duration_s) / dt,
            bytes_written: if out.is_some() {
                frames * bins * 60.0
            } else {
                0.0
            },
            memory_bytes: cfg.duration_s * rate * 16.0 + frames * bins * 16.0,
        },
        allow_large,
        "use a shorter --duration, a longer --frame, a lower --max-freq-hz, or a coarser \
         solver.time_step_s",
    )?;
    let t0 = std::time::Instant::now();
    let r = run_runup(&model, &cfg, None)?;
    let elapsed = t0.elapsed().as_secs_f64();
    if let Some(out) = out {
        write_atomic_with(out, |w| csv::runup(w, &r.frames))?;
    }
    if json_out {
        let mut v = crate::report::runup(s, &r);
        v["elapsed_s"] = json!(elapsed);
        return print_json(&v);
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
