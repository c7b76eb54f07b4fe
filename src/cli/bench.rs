//! `ballpass bench`: prints the benchmarks' figures ([`crate::bench`]).

use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use crate::bench;

/// `ballpass bench [--render | --ui]`.
pub(super) fn run(json: bool, quick: bool, render_frames: bool, ui_drag: bool) -> Result<ExitCode> {
    if ui_drag {
        ui(json, quick)
    } else if render_frames {
        render(json, quick)
    } else {
        core(json, quick)
    }
}

/// `ballpass bench --window`: the real app under Xvfb at 1280×720, at the app's default 3D
/// resolution and at full resolution.
pub(super) fn window(json_out: bool, quick: bool) -> Result<ExitCode> {
    let exe = std::env::current_exe()?;
    let then_s = if quick { 2.0 } else { 8.0 };
    let mut runs = Vec::new();
    for (case, extra) in [
        ("1280x720, every panel, app default", &[][..]),
        (
            "1280x720, every panel, 3D full res.",
            &["--scene-scale", "1"][..],
        ),
    ] {
        runs.push(bench::window::run(&exe, case, [1280, 720], extra, then_s)?);
    }
    if json_out {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "window": runs }))?
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "The app in a 1280x720 window under Xvfb (a speed change after 1 s, then {then_s} s; frames after the first 5):"
    );
    for r in &runs {
        println!(
            "  {:<40} {:>5} frames, mean {:>5.1} ms ({:.1} frames/s)\n  {:<40} ms: {}",
            r.case, r.frames, r.mean_frame_ms, r.frames_per_s, "", r.stages
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `ballpass bench --render`: headless frame times.
fn render(json_out: bool, quick: bool) -> Result<ExitCode> {
    let n = if quick { 5 } else { 40 };
    let t = bench::render::frames(n)?;
    let latency = bench::render::spectrum_latency_s()?;
    if json_out {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "frames": t, "spectrum_latency_s": latency }))?
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Speed change 3050 → 2500 rpm (default ramp, {:.0} rpm/s): the live spectrum's strongest line is at \
         the new BPF {:.2} s after the change, {:.2} s after the ramp ends (simulated time, which \
         the app's analysis thread runs in real time; the app adds at most one 40 ms publishing \
         interval and one frame)",
        crate::physics::dynamics::DEFAULT_RAMP_RPM_PER_S,
        latency.0,
        latency.1
    );
    println!(
        "Headless frames of the default preset, read back to the CPU (no PNG encoding), {n} frames each:"
    );
    for f in &t {
        println!(
            "  {:<40} first {:>6.1} ms   steady {:>6.1} ms ({:.1} frames/s)\n  {:<40} layout {:.1}, tessellate {:.1}, encode and submit {:.1}, GPU and read back {:.1} ms; {:.2} panel regions drawn a frame",
            f.case,
            f.first_ms,
            f.steady_ms,
            1e3 / f.steady_ms,
            "",
            f.stages.layout_ms,
            f.stages.tessellate_ms,
            f.stages.encode_ms,
            f.gpu_ms,
            f.panel_redraws_per_frame
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `ballpass bench`.
fn core(json_out: bool, quick: bool) -> Result<ExitCode> {
    let r = bench::core(quick)?;
    let (rates, steps, repeats, threads) = (&r.step, r.steps, r.repeats, r.threads);
    let (sweep_s, sweep_steps, res) = (r.sweep_s, r.sweep_steps, r.resonance_rpm);
    let Some(base) = rates.first().map(|r| r.steps_per_s) else {
        anyhow::bail!("no benchmark cases")
    };
    if json_out {
        let v = json!({
            "step": rates,
            "slowdown_vs_healthy_hertz": rates.iter().map(|r| base / r.steps_per_s - 1.0).collect::<Vec<_>>(),
            "ratio_to_c_reference": base / bench::reference::C_STEPS_PER_S,
            "paper_sweep": {
                "seconds": sweep_s,
                "threads": threads,
                "rk4_steps": sweep_steps,
                "steps_per_s": sweep_steps as f64 / sweep_s,
                "resonance_rpm": res,
                "quick": quick,
            },
            "reference_steps_per_s": {
                "c_scalar_one_core": bench::reference::C_STEPS_PER_S,
                "numpy_vectorised": bench::reference::NUMPY_STEPS_PER_S,
                "scipy_solve_ivp": bench::reference::SCIPY_STEPS_PER_S,
            },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("RK4 step, one trajectory, one thread (best of {repeats} × {steps} steps):");
    for r in rates {
        println!(
            "  {:<40} {:>7.2} M steps/s  {:>6.1} ns/step  {:+.1} % vs healthy Hertz",
            r.case,
            r.steps_per_s / 1e6,
            r.ns_per_step,
            100.0 * (base / r.steps_per_s - 1.0)
        );
    }
    println!(
        "  reference points (stated): scalar C {:.1} M/s, NumPy {:.2} M/s, SciPy {:.2} M/s; healthy Hertz here = {:.2} × the C figure",
        bench::reference::C_STEPS_PER_S / 1e6,
        bench::reference::NUMPY_STEPS_PER_S / 1e6,
        bench::reference::SCIPY_STEPS_PER_S / 1e6,
        base / bench::reference::C_STEPS_PER_S
    );
    println!(
        "  (`cargo bench --bench core` builds the C reference step and times it in the same run)"
    );
    println!(
        "Paper sweep{}: {} RK4 steps in {sweep_s:.2} s on {threads} threads ({:.2} M steps/s); resonance x {:.0} rpm, y {:.0} rpm",
        if quick {
            " (quick: 450 rpm steps)"
        } else {
            " (500–5000 rpm, 50 rpm steps, 0.5 + 1 s)"
        },
        sweep_steps,
        sweep_steps as f64 / sweep_s / 1e6,
        res.x,
        res.y
    );
    Ok(ExitCode::SUCCESS)
}

/// `ballpass bench --ui`.
fn ui(json_out: bool, quick: bool) -> Result<ExitCode> {
    let r = bench::ui::ui_drag(if quick { 20 } else { 120 })?;
    if json_out {
        println!("{}", serde_json::to_string_pretty(&json!({ "drag": r }))?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Dragging a slider in the app (controller with its analysis thread, egui layout, no GPU):"
    );
    for d in &r {
        println!(
            "  {:<14} {:>6.2} ms/frame (max {:>6.2})  {:.2} model builds and {:.2} equilibria per frame",
            d.case, d.mean_ms, d.max_ms, d.model_builds_per_frame, d.equilibria_per_frame
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// One memory sample as the soak prints it: resident memory, its anonymous part, and glibc's
/// account of its heap where there is one.
fn memory_line(s: &bench::soak::MemorySample) -> String {
    let mut line = format!("RSS {:>6.1} MB", s.rss_mb);
    if let Some(a) = s.rss_anon_mb {
        line += &format!(" (anonymous {a:>5.1})");
    }
    if let Some((used, free)) = s.malloc_in_use_free_mb {
        line += &format!("  heap: in use {used:>5.1} MB, free but kept {free:>5.1} MB");
    }
    line
}

/// `ballpass soak`: random use of the app's controller for `duration_s`, memory and frames
/// reported; exit 1 on a panic or on memory growth past 10 % of the baseline.
pub(super) fn soak(duration_s: f64, seed: u64, json_out: bool) -> Result<ExitCode> {
    super::check_range("--duration-s", duration_s, 1.0, 86_400.0, "s")?;
    let mut cfg = bench::soak::SoakConfig::new(duration_s);
    cfg.seed = seed;
    if !json_out {
        println!(
            "soak: {duration_s:.0} s of random actions (seed {seed}), memory baseline at {:.0} s",
            cfg.baseline_s
        );
    }
    let r = bench::soak::soak(&cfg, |s| {
        if !json_out {
            println!("  {:>7.1} s  {}", s.time_s, memory_line(s));
        }
    })?;
    let ok = r.panics == 0 && r.growth <= 1.10;
    if json_out {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        let actions: u64 = r.actions.values().sum();
        println!(
            "{} frames, {actions} actions ({}), {} full sweeps finished, {} messages shown, {} panics",
            r.frames,
            r.actions
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            r.sweeps_finished,
            r.errors_shown,
            r.panics
        );
        println!(
            "memory: {:.1} MB at {:.0} s, {:.1} MB at the end ({:+.1} %), peak {:.1} MB",
            r.baseline_rss_mb,
            cfg.baseline_s,
            r.final_rss_mb,
            (r.growth - 1.0) * 100.0,
            r.peak_rss_mb
        );
        for (what, m) in ["at the baseline", "at the end"].iter().zip(&r.settled) {
            println!("settled {what} ({:.0} s): {}", m.time_s, memory_line(m));
        }
        println!(
            "UI frames: slowest {:.1} ms, 99th percentile {:.1} ms",
            r.max_frame_ms, r.p99_frame_ms
        );
        println!("{}", if ok { "soak passed" } else { "soak FAILED" });
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
