//! `ballpass simulate`: a time history to CSV.

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;

use super::args::SimulateArgs;
use super::cost::{self, Cost};
use super::{check_out, check_range, check_rpm, check_step_at, usage};
use crate::analysis;
use crate::export::{csv, write_atomic_with};
use crate::physics::{BearingModel, Simulation};
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &SimulateArgs, allow_large: bool) -> Result<ExitCode> {
    check_out("--out", &a.out)?;
    let rpm = a.rpm.unwrap_or(s.shaft_speed_rpm);
    check_rpm("--rpm", rpm)?;
    check_range("--duration", a.duration, 0.0, 1000.0, "s")?;
    if a.every == 0 {
        return usage("--every = 0: must be at least 1");
    }
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    check_step_at("--rpm", rpm, &model)?;
    if a.sensor {
        return sensor(s, a, &model, rpm, allow_large);
    }
    let steps = a.duration / model.time_step_s;
    let row_bytes = 4.0 * 16.0 + 13.0 * model.ball_count as f64;
    let bytes = (steps / a.every as f64 + 1.0) * row_bytes;
    let every_for_100mb = (steps * row_bytes / 1e8).ceil().max(1.0);
    cost::check(
        "--duration/--every",
        Cost {
            steps,
            bytes_written: bytes,
            memory_bytes: 0.0,
        },
        allow_large,
        &format!(
            "write fewer rows (--every {every_for_100mb:.0} writes about 100 MB), a shorter \
             --duration, or use a coarser solver.time_step_s"
        ),
    )?;
    let mut sim = if a.from_equilibrium {
        analysis::start_at_equilibrium(&model, rpm)?
    } else {
        let mut sim = Simulation::new(Arc::clone(&model));
        sim.set_shaft_speed_rpm(rpm);
        sim
    };
    let n = analysis::steps_for(a.duration, model.time_step_s);
    let mut rows = 0usize;
    write_atomic_with(&a.out, |w| -> Result<()> {
        csv::history_header(w, model.ball_count, model.axial_freedom)?;
        csv::history_row(w, &sim)?;
        rows += 1;
        for i in 0..n {
            sim.step()?;
            if (i + 1) % a.every == 0 {
                csv::history_row(w, &sim)?;
                rows += 1;
            }
        }
        Ok(())
    })?;
    println!(
        "{} at {rpm} rpm: {n} RK4 steps of {:e} s, {rows} rows written to {}",
        s.name,
        model.time_step_s,
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// `simulate --sensor`: the sensor signal ([`crate::analysis::sensor`]) to CSV or WAV.
fn sensor(
    s: &Scenario,
    a: &SimulateArgs,
    model: &Arc<BearingModel>,
    rpm: f64,
    allow_large: bool,
) -> Result<ExitCode> {
    super::diagnose::check_sensor_rate(s)?;
    if a.every != 1 || a.from_equilibrium {
        return usage(
            "--every and --from-equilibrium do not apply to --sensor (it is sampled at \
             signal.sensor_rate_hz, from the static equilibrium)",
        );
    }
    let settle = 0.5;
    let fs = s.sensor.sample_rate_hz;
    let samples = a.duration * fs;
    cost::check(
        "--duration",
        Cost {
            steps: (a.duration + settle) / model.time_step_s,
            bytes_written: samples * 32.0,
            memory_bytes: samples * 8.0,
        },
        allow_large,
        "use a shorter --duration",
    )?;
    let sig = analysis::sensor::sensor_signal(model, &s.sensor, rpm, settle, a.duration, None)?;
    let wav = a
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("wav"));
    if wav {
        crate::export::wav::write_f32(&a.out, sig.fs_hz, &sig.samples_m_s2)?;
    } else {
        write_atomic_with(&a.out, |w| -> std::io::Result<()> {
            writeln!(w, "time_s,acceleration_m_s2")?;
            for (i, v) in sig.samples_m_s2.iter().enumerate() {
                writeln!(w, "{},{v:e}", i as f64 / sig.fs_hz)?;
            }
            Ok(())
        })?;
    }
    println!(
        "{} at {rpm} rpm: sensor signal ({}), {} samples at {} Hz written to {}",
        s.name,
        sig.describe(),
        sig.samples_m_s2.len(),
        sig.fs_hz,
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
