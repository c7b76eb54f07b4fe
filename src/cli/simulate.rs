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
        csv::history_header(w, model.ball_count)?;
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
