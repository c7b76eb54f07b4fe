//! `ballpass audio`: the sound of the bearing ([`crate::analysis::audio`]) as a WAV file.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, Result};

use super::args::{AudioArgs, AudioSignalArg};
use super::cost::{self, Cost};
use super::{Progress, check_out, check_range, check_rpm, check_step_at};
use crate::analysis::audio::{AudioConfig, AudioSignal, HEADROOM_DB, render_audio};
use crate::physics::BearingModel;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &AudioArgs, allow_large: bool) -> Result<ExitCode> {
    check_out("--out", &a.out)?;
    check_range("--rate", a.rate, 8000.0, 192_000.0, "Hz")?;
    check_range("--duration", a.duration, 0.05, 600.0, "s")?;
    let (from, to) = match (a.from, a.to) {
        (Some(f), Some(t)) => {
            check_rpm("--from", f)?;
            check_rpm("--to", t)?;
            (f, t)
        }
        _ => {
            let r = a.rpm.unwrap_or(s.shaft_speed_rpm);
            check_rpm("--rpm", r)?;
            (r, r)
        }
    };
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let flag = if a.from.is_some() {
        "--from/--to"
    } else {
        "--rpm"
    };
    check_step_at(flag, from.max(to), &model)?;
    let steps = (a.duration + crate::analysis::audio::SETTLE_S) / model.time_step_s;
    let samples = a.duration * a.rate;
    cost::check(
        "--duration",
        Cost {
            steps,
            bytes_written: 2.0 * samples,
            memory_bytes: 16.0 * samples + 8.0 * a.duration / model.time_step_s.max(1e-9),
        },
        allow_large,
        "use a shorter --duration or a coarser solver.time_step_s",
    )?;
    let signal = match a.signal {
        AudioSignalArg::Acceleration => AudioSignal::Acceleration,
        AudioSignalArg::Velocity => AudioSignal::Velocity,
        AudioSignalArg::Displacement => AudioSignal::Displacement,
    };
    let cfg = AudioConfig {
        from_rpm: from,
        to_rpm: to,
        duration_s: a.duration,
        rate_hz: a.rate.round(),
        signal,
        y_axis: a.y,
    };
    let progress = Progress::new("audio");
    let audio = render_audio(
        &model,
        &s.sensor,
        &cfg,
        &|f| progress.update((f * 100.0).round() as usize, 100),
        None,
    )?;
    let bytes =
        crate::export::wav::encode_i16(cfg.rate_hz, &audio.samples).context("encoding the WAV")?;
    crate::export::write_atomic(&a.out, &bytes)?;
    let what = if from == to {
        format!("{from} rpm")
    } else {
        format!("run-up {from}–{to} rpm")
    };
    let f = model.kinematics.frequencies(from, model.outer_rpm());
    println!(
        "{} at {what}: {} s of {} along {} at {} Hz, 16-bit, peak {HEADROOM_DB} dB below full \
         scale (full scale = {:.3e} {}); BPF {:.1} Hz{} — wrote {}",
        s.name,
        a.duration,
        signal.name(),
        if a.y { "y" } else { "x" },
        cfg.rate_hz,
        audio.full_scale,
        signal.unit(),
        f.bpf_hz,
        if from == to {
            String::new()
        } else {
            format!(
                " → {:.1} Hz",
                model.kinematics.frequencies(to, model.outer_rpm()).bpf_hz
            )
        },
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
