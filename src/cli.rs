//! The command line: arguments parsed by clap, then validated into the program's own types;
//! each subcommand prints text or `--json`. Invalid input exits with code 2 and a message that
//! names the field and its limit; runtime failures exit with 1.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use serde_json::json;

use crate::analysis::envelope::{acceleration, envelope_spectrum};
use crate::analysis::runup::{RunupConfig, run_runup};
use crate::analysis::spectrum::{SpectrumAnalyzer, Window, amplitude_at};
use crate::analysis::sweep::{SweepConfig, SweepResult, default_threads, run_sweep};
use crate::analysis::{self, AnalysisError, steady_record};
use crate::export::write_atomic_with;
use crate::physics::hertz::HertzContact;
use crate::physics::modal::{self, Xy};
use crate::physics::plastic::{Regime, YieldOnset};
use crate::physics::{BearingModel, Simulation};
use crate::scenario::{DEFAULT_PRESET, MaterialTable, PRESETS, Scenario, ScenarioError};

/// The paper's headline numbers (seed, Section 4), printed beside the model's.
pub mod paper {
    /// Natural frequency along x, Hz.
    pub const FX_HZ: f64 = 212.40;
    /// Natural frequency along y, Hz.
    pub const FY_HZ: f64 = 179.95;
    /// Resonance speed in x, rpm.
    pub const RESONANCE_X_RPM: f64 = 3050.0;
    /// Resonance speed in y ("about"), rpm.
    pub const RESONANCE_Y_RPM: f64 = 2500.0;
}

/// ballpass: a polymer hybrid ball bearing and its shaft, simulated and shown in 3D.
///
/// Without a subcommand, opens the interactive window on the default preset.
#[derive(Debug, Parser)]
#[command(name = "ballpass", version, about, long_about = None)]
pub struct Cli {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Which bearing case.
#[derive(Debug, Clone, Args, Default)]
pub struct ScenarioArgs {
    /// A shipped preset (see `ballpass presets`). Default: 6203-polymer-hybrid.
    #[arg(long, global = true, value_name = "NAME", conflicts_with = "scenario")]
    pub preset: Option<String>,
    /// A scenario TOML file.
    #[arg(long, global = true, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Override a key, e.g. --set geometry.radial_clearance_m=5e-6 --set materials.ball=Si3N4
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// Loads and validates the chosen scenario.
    pub fn load(&self) -> Result<Scenario, ScenarioError> {
        match (&self.scenario, &self.preset) {
            (Some(path), _) => Scenario::from_path(path, &self.set),
            (None, Some(name)) => Scenario::from_preset(name, &self.set),
            (None, None) => Scenario::from_preset(DEFAULT_PRESET, &self.set),
        }
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the interactive window (the default).
    App(AppArgs),
    /// List the shipped presets.
    Presets,
    /// List the material table with sources.
    Materials,
    /// Hertz contact of both raceways, critical interference and regime at a ball load.
    Contact {
        /// Ball load Q, N. Default: the most loaded ball at static equilibrium.
        #[arg(long)]
        load_n: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Cage speed, BPF, BPFO, BPFI, BSF and FTF at a speed.
    Kinematics {
        /// Shaft speed, rpm. Default: the scenario's.
        #[arg(long)]
        rpm: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Static equilibrium and natural frequencies (linearised, and from a free vibration).
    Modal {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The shaft mass that puts the x natural frequency at a target.
    Calibrate {
        /// Target x natural frequency, Hz (the paper: 212.40).
        #[arg(long, default_value_t = paper::FX_HZ)]
        fx_hz: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Vibration spectrum at one speed (settle, then record).
    Spectrum(SpectrumArgs),
    /// Time history to CSV: time, x, y and every ball's force.
    Simulate {
        /// Shaft speed, rpm. Default: the scenario's.
        #[arg(long)]
        rpm: Option<f64>,
        /// Simulated time, s.
        #[arg(long, default_value_t = 0.1)]
        duration: f64,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
        /// Write every N-th step.
        #[arg(long, default_value_t = 1)]
        every: usize,
        /// Start from the static equilibrium instead of the centre.
        #[arg(long)]
        from_equilibrium: bool,
    },
    /// Speed sweep: the waterfall and the resonance speeds.
    Sweep(SweepArgs),
    /// Run-up: one transient ramp from A to B rpm, as a spectrogram.
    Runup {
        /// Start speed, rpm.
        #[arg(long, default_value_t = 500.0)]
        from: f64,
        /// End speed, rpm.
        #[arg(long, default_value_t = 5000.0)]
        to: f64,
        /// Ramp duration, s.
        #[arg(long, default_value_t = 20.0)]
        duration: f64,
        /// Settling time at the start speed, s.
        #[arg(long, default_value_t = 0.5)]
        settle: f64,
        /// Short-time frame, s.
        #[arg(long, default_value_t = 0.1)]
        frame: f64,
        /// Highest frequency kept, Hz.
        #[arg(long, default_value_t = 1000.0)]
        max_freq_hz: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Spectrogram CSV (time_s, rpm, freq_hz, amplitude_x_m, amplitude_y_m).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Render the app's frame offscreen to PNG (3D view and panels).
    Render(crate::headless::RenderArgs),
    /// Benchmarks of the numeric core (steps per second, the paper sweep's time).
    Bench {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// A shorter run (for a smoke test).
        #[arg(long)]
        quick: bool,
        /// Time headless rendering instead of the numeric core.
        #[arg(long)]
        render: bool,
        /// Time the app's UI thread while a slider is dragged.
        #[arg(long)]
        ui: bool,
    },
}

/// `ballpass app`.
#[derive(Debug, Clone, Args, Default)]
pub struct AppArgs {
    /// Start at this shaft speed, rpm.
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Scripted run: after this many seconds, set the speed to --script-rpm, then write a
    /// screenshot to --screenshot and exit (for smoke tests).
    #[arg(long)]
    pub script_after_s: Option<f64>,
    /// Speed the scripted run changes to, rpm.
    #[arg(long)]
    pub script_rpm: Option<f64>,
    /// Screenshot file of the scripted run.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Do not restore or save the last session's settings.
    #[arg(long)]
    pub no_persist: bool,
}

/// `ballpass spectrum`.
#[derive(Debug, Clone, Args)]
pub struct SpectrumArgs {
    /// Shaft speed, rpm.
    #[arg(long)]
    pub rpm: f64,
    /// Settling time before recording, s.
    #[arg(long, default_value_t = 0.5)]
    pub settle: f64,
    /// Recorded time, s (resolution 1/record Hz).
    #[arg(long, default_value_t = 1.0)]
    pub record: f64,
    /// Highest frequency printed, Hz.
    #[arg(long, default_value_t = 1000.0)]
    pub max_freq_hz: f64,
    /// Envelope spectrum of the acceleration instead (band-pass, Hilbert envelope, spectrum).
    #[arg(long)]
    pub envelope: bool,
    /// Envelope band, lower edge, Hz.
    #[arg(long, default_value_t = 2000.0)]
    pub band_lo_hz: f64,
    /// Envelope band, upper edge, Hz.
    #[arg(long, default_value_t = 10000.0)]
    pub band_hi_hz: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Spectrum CSV (freq_hz, amplitude_x, amplitude_y).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `ballpass sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// First speed, rpm.
    #[arg(long, default_value_t = 500.0)]
    pub from: f64,
    /// Last speed, rpm.
    #[arg(long, default_value_t = 5000.0)]
    pub to: f64,
    /// Speed step, rpm.
    #[arg(long, default_value_t = 50.0)]
    pub step: f64,
    /// Settling time at each speed, s.
    #[arg(long, default_value_t = 0.5)]
    pub settle: f64,
    /// Recorded time at each speed, s.
    #[arg(long, default_value_t = 1.0)]
    pub record: f64,
    /// Highest frequency in the waterfall, Hz.
    #[arg(long, default_value_t = 1000.0)]
    pub max_freq_hz: f64,
    /// Worker threads. Default: all cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Waterfall CSV (rpm, freq_hz, amplitude_x_m, amplitude_y_m).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A second scenario file swept on the same speeds (healthy against faulty).
    #[arg(long, value_name = "FILE", conflicts_with = "compare_preset")]
    pub compare: Option<PathBuf>,
    /// A second preset swept on the same speeds.
    #[arg(long, value_name = "NAME")]
    pub compare_preset: Option<String>,
}

/// An invalid command-line value: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

fn usage<T>(msg: impl Into<String>) -> Result<T> {
    Err(UsageError(msg.into()).into())
}

/// Checks a finite value within [lo, hi], naming the flag.
pub fn check_range(flag: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        usage(format!("{flag} = {v}: must be in [{lo}, {hi}] {unit}"))
    }
}

/// The exit code for an error: 2 for the user's input, 1 otherwise.
pub fn exit_code_for(e: &anyhow::Error) -> u8 {
    for cause in e.chain() {
        if cause.downcast_ref::<ScenarioError>().is_some()
            || cause.downcast_ref::<UsageError>().is_some()
            || matches!(
                cause.downcast_ref::<AnalysisError>(),
                Some(AnalysisError::Invalid(_))
            )
        {
            return 2;
        }
    }
    1
}

/// Entry point after argument parsing.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        None => crate::app::run(&cli.scenario, &AppArgs::default()),
        Some(Command::App(a)) => crate::app::run(&cli.scenario, &a),
        Some(Command::Presets) => presets(),
        Some(Command::Materials) => materials(),
        Some(Command::Contact { load_n, json }) => contact(&cli.scenario.load()?, load_n, json),
        Some(Command::Kinematics { rpm, json }) => kinematics(&cli.scenario.load()?, rpm, json),
        Some(Command::Modal { json }) => modal_cmd(&cli.scenario.load()?, json),
        Some(Command::Calibrate { fx_hz, json }) => calibrate(&cli.scenario.load()?, fx_hz, json),
        Some(Command::Spectrum(a)) => spectrum(&cli.scenario.load()?, &a),
        Some(Command::Simulate {
            rpm,
            duration,
            out,
            every,
            from_equilibrium,
        }) => simulate(
            &cli.scenario.load()?,
            rpm,
            duration,
            &out,
            every,
            from_equilibrium,
        ),
        Some(Command::Sweep(a)) => sweep(&cli.scenario, &a),
        Some(Command::Runup {
            from,
            to,
            duration,
            settle,
            frame,
            max_freq_hz,
            json,
            out,
        }) => runup(
            &cli.scenario.load()?,
            RunupConfig {
                from_rpm: from,
                to_rpm: to,
                duration_s: duration,
                settle_s: settle,
                frame_s: frame,
                max_freq_hz,
            },
            json,
            out.as_deref(),
        ),
        Some(Command::Render(a)) => crate::headless::run(&cli.scenario, &a),
        Some(Command::Bench {
            json,
            quick,
            ui: true,
            ..
        }) => crate::bench::run_ui(json, quick),
        Some(Command::Bench {
            json,
            quick,
            render: false,
            ..
        }) => crate::bench::run(json, quick),
        Some(Command::Bench {
            json,
            quick,
            render: true,
            ..
        }) => crate::bench::run_render(json, quick),
    }
}

fn print_json(v: &serde_json::Value) -> Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, v)?;
    writeln!(out)?;
    Ok(ExitCode::SUCCESS)
}

fn presets() -> Result<ExitCode> {
    println!("{:<24} description", "preset");
    for (name, _) in PRESETS {
        let s = Scenario::from_preset(name, &[])?;
        let default = if *name == DEFAULT_PRESET {
            " (default)"
        } else {
            ""
        };
        println!("{name:<24} {}{default}", s.name);
        if !s.file.description.is_empty() {
            println!("{:<24}   {}", "", s.file.description);
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn materials() -> Result<ExitCode> {
    let t = MaterialTable::builtin().map_err(ScenarioError::MaterialTable)?;
    println!(
        "{:<16} {:>9} {:>6} {:>10} {:>8}  description / source",
        "name", "E (GPa)", "ν", "S_y (MPa)", "ρ kg/m³"
    );
    for m in t.all() {
        let p = &m.props;
        println!(
            "{:<16} {:>9.2} {:>6.2} {:>10.0} {:>8.0}  {}",
            m.name,
            p.youngs_modulus_pa / 1e9,
            p.poisson_ratio,
            p.yield_strength_pa / 1e6,
            p.density_kg_m3,
            m.description
        );
        println!("{:<55}  source: {}", "", m.source);
    }
    Ok(ExitCode::SUCCESS)
}

fn contact_json(c: &HertzContact, y: &YieldOnset, load_n: f64) -> serde_json::Value {
    let (a, b) = c.semi_axes_m(load_n);
    let d = c.deflection_m(load_n);
    let ratio = d / y.critical_interference_m;
    json!({
        "kappa": c.kappa,
        "delta_star": c.delta_star,
        "a_star": c.a_star,
        "b_star": c.b_star,
        "elliptic_k": c.elliptic_k,
        "elliptic_e": c.elliptic_e,
        "curvature_sum_per_m": c.curvature.sum_per_m(),
        "curvature_difference": c.curvature.difference(),
        "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
        "equivalent_modulus_pa": c.equivalent_modulus_pa(),
        "semi_major_axis_m": a,
        "semi_minor_axis_m": b,
        "max_pressure_pa": c.max_pressure_pa(load_n),
        "deflection_m": d,
        "critical_interference_m": y.critical_interference_m,
        "critical_load_n": y.critical_load_n,
        "critical_pressure_pa": y.critical_pressure_pa,
        "equivalent_radius_m": y.equivalent_radius_m,
        "yielding_body": y.yielding_body,
        "yielding_material": y.yielding_material,
        "plastic_model": y.model.as_str(),
        "delta_ratio": ratio,
        "regime": Regime::of_ratio(ratio),
        "kogut_etsion_critical_interference_m": y.kogut_etsion_critical_interference_m,
    })
}

fn contact(s: &Scenario, load_n: Option<f64>, json_out: bool) -> Result<ExitCode> {
    let model = BearingModel::new(s)?;
    let q = match load_n {
        Some(q) => {
            check_range("--load-n", q, 0.0, 1e6, "N")?;
            q
        }
        None => modal::analyse_at(&model, 0.0)?
            .most_loaded_ball
            .map(|b| b.load_n)
            .unwrap_or(0.0),
    };
    let c = &model.contacts;
    let (gov, gy) = c.governing();
    let gov_name = match gov {
        crate::physics::hertz::Race::Inner => "inner",
        crate::physics::hertz::Race::Outer => "outer",
    };
    if json_out {
        return print_json(&json!({
            "scenario": s.name,
            "load_n": q,
            "inner": contact_json(&c.inner, &c.inner_yield, q),
            "outer": contact_json(&c.outer, &c.outer_yield, q),
            "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
            "radial_stiffness_n_per_m1_5": model.law.radial_stiffness,
            "critical_interference_m": gy.critical_interference_m,
            "critical_load_n": gy.critical_load_n,
            "governing_contact": gov_name,
        }));
    }
    println!("{}", s.name);
    println!(
        "Ball load Q = {q:.3} N{}",
        if load_n.is_none() {
            " (the most loaded ball at static equilibrium)"
        } else {
            ""
        }
    );
    println!(
        "{:<34} {:>14} {:>14}",
        "Harris elliptical Hertz contact", "inner", "outer"
    );
    let row = |name: &str, f: &dyn Fn(&HertzContact, &YieldOnset) -> String| {
        println!(
            "{:<34} {:>14} {:>14}",
            name,
            f(&c.inner, &c.inner_yield),
            f(&c.outer, &c.outer_yield)
        );
    };
    row("Σρ (1/m)", &|h, _| {
        format!("{:.2}", h.curvature.sum_per_m())
    });
    row("F(ρ)", &|h, _| format!("{:.5}", h.curvature.difference()));
    row("κ = a/b", &|h, _| format!("{:.4}", h.kappa));
    row("a*", &|h, _| format!("{:.4}", h.a_star));
    row("b*", &|h, _| format!("{:.4}", h.b_star));
    row("δ*", &|h, _| format!("{:.4}", h.delta_star));
    row("K_p (N/m^1.5)", &|h, _| {
        format!("{:.4e}", h.stiffness_n_per_m1_5)
    });
    row("contact ellipse a × b (µm)", &|h, _| {
        let (a, b) = h.semi_axes_m(q);
        format!("{:.1} × {:.1}", a * 1e6, b * 1e6)
    });
    row("max pressure p0 (MPa)", &|h, _| {
        format!("{:.2}", h.max_pressure_pa(q) / 1e6)
    });
    row("deflection (µm)", &|h, _| {
        format!("{:.3}", h.deflection_m(q) * 1e6)
    });
    row("yields first", &|_, y| y.yielding_material.clone());
    row("model", &|_, y| y.model.as_str().to_string());
    row("critical pressure C·S_y (MPa)", &|_, y| {
        format!("{:.1}", y.critical_pressure_pa / 1e6)
    });
    row("critical load P_c (N)", &|_, y| {
        format!("{:.3}", y.critical_load_n)
    });
    row("critical interference δc (µm)", &|_, y| {
        format!("{:.3}", y.critical_interference_m * 1e6)
    });
    row("equivalent radius R_eq (mm)", &|_, y| {
        format!("{:.3}", y.equivalent_radius_m * 1e3)
    });
    row("δ/δc", &|h, y| {
        format!("{:.3}", h.deflection_m(q) / y.critical_interference_m)
    });
    row("regime", &|h, y| {
        Regime::of_ratio(h.deflection_m(q) / y.critical_interference_m)
            .label()
            .to_string()
    });
    println!(
        "Series stiffness K = {:.4e} N/m^1.5 (radial {:.4e}); the {gov_name} contact yields first, at a ball load of {:.3} N.",
        c.stiffness_n_per_m1_5, model.law.radial_stiffness, gy.critical_load_n
    );
    Ok(ExitCode::SUCCESS)
}

fn kinematics(s: &Scenario, rpm: Option<f64>, json_out: bool) -> Result<ExitCode> {
    let rpm = rpm.unwrap_or(s.shaft_speed_rpm);
    check_range("--rpm", rpm, 0.0, 100_000.0, "rpm")?;
    let k = crate::physics::kinematics::Kinematics::new(&s.geometry);
    let f = k.frequencies(rpm, s.outer_race_speed_rpm);
    if json_out {
        return print_json(&json!({
            "rpm": rpm,
            "outer_race_rpm": s.outer_race_speed_rpm,
            "gamma": k.gamma,
            "frequencies_hz": f,
        }));
    }
    println!(
        "{} at {rpm} rpm (outer race {} rpm), γ = D/d_m cos α = {:.5}",
        s.name, s.outer_race_speed_rpm, k.gamma
    );
    println!("  shaft       f_s  = {:9.3} Hz", f.shaft_hz);
    println!("  cage (FTF)  f_c  = {:9.3} Hz   (Eq. 7)", f.ftf_hz);
    println!("  ball pass   BPF  = {:9.3} Hz   (Eq. 6, Z f_c)", f.bpf_hz);
    println!("  outer race  BPFO = {:9.3} Hz", f.bpfo_hz);
    println!("  inner race  BPFI = {:9.3} Hz", f.bpfi_hz);
    println!(
        "  ball spin   BSF  = {:9.3} Hz   (a ball defect: 2·BSF = {:.3} Hz)",
        f.bsf_hz,
        2.0 * f.bsf_hz
    );
    Ok(ExitCode::SUCCESS)
}

/// Free-vibration record length used by `modal`, s (0.5 Hz resolution before refinement).
const FREE_VIBRATION_S: f64 = 2.0;

fn modal_cmd(s: &Scenario, json_out: bool) -> Result<ExitCode> {
    let model = BearingModel::new(s)?;
    let p = modal::analyse_at(&model, 0.0)?;
    let (lo, hi) = modal::range_over_ball_pass(&model, 72)?;
    let free = analysis::free_vibration_hz(&model, FREE_VIBRATION_S)?;
    let k = &model.kinematics;
    let f = p.natural_frequencies_hz;
    if json_out {
        return print_json(&json!({
            "scenario": s.name,
            "natural_frequencies_hz": f,
            "static_deflection_m": p.static_deflection_m,
            "stiffness_n_per_m": p.stiffness_n_per_m,
            "damping_ratio": p.damping_ratio,
            "natural_frequency_range_hz": {
                "x": [lo.x, hi.x],
                "y": [lo.y, hi.y],
            },
            "free_vibration_hz": free,
            "bpf_crossing_rpm": {"x": k.rpm_for_bpf(f.x), "y": k.rpm_for_bpf(f.y)},
            "most_loaded_ball": p.most_loaded_ball,
            "paper": {"natural_frequencies_hz": {"x": paper::FX_HZ, "y": paper::FY_HZ}},
        }));
    }
    println!("{}", s.name);
    println!(
        "Static equilibrium, ball 0 at the bottom (M g + P_x = {:.3} N, P_y = {:.3} N):",
        model.force_x_n, model.force_y_n
    );
    println!(
        "  deflection   x = {:.4} µm   y = {:.4} µm",
        p.static_deflection_m.x * 1e6,
        p.static_deflection_m.y * 1e6
    );
    if let Some(b) = p.most_loaded_ball {
        println!(
            "  most loaded ball: Q = {:.3} N, δ = {:.3} µm, δ/δc = {:.3} ({})",
            b.load_n,
            b.deflection_m * 1e6,
            b.ratio,
            b.regime.label()
        );
    }
    println!("Natural frequencies (linearised at that equilibrium, undamped):");
    println!(
        "  x {:8.2} Hz   ζ = {:.2} %   BPF crosses it at {:.0} rpm   (paper {:.2} Hz, {:.0} rpm)",
        f.x,
        100.0 * p.damping_ratio.x,
        k.rpm_for_bpf(f.x),
        paper::FX_HZ,
        paper::RESONANCE_X_RPM
    );
    println!(
        "  y {:8.2} Hz   ζ = {:.2} %   BPF crosses it at {:.0} rpm   (paper {:.2} Hz, about {:.0} rpm)",
        f.y,
        100.0 * p.damping_ratio.y,
        k.rpm_for_bpf(f.y),
        paper::FY_HZ,
        paper::RESONANCE_Y_RPM
    );
    println!(
        "  over one ball-pass period: x {:.2}–{:.2} Hz, y {:.2}–{:.2} Hz",
        lo.x, hi.x, lo.y, hi.y
    );
    println!(
        "Free vibration (the paper's way: {FREE_VIBRATION_S} s from a 1 % offset, spectrum peak): x {:.2} Hz, y {:.2} Hz",
        free.x, free.y
    );
    Ok(ExitCode::SUCCESS)
}

fn calibrate(s: &Scenario, fx_hz: f64, json_out: bool) -> Result<ExitCode> {
    check_range("--fx-hz", fx_hz, 1.0, 100_000.0, "Hz")?;
    let mass = analysis::calibrate_mass_kg(s, fx_hz)?;
    let mut s2 = s.clone();
    s2.mass_kg = mass;
    let model = BearingModel::new(&s2)?;
    let p = modal::analyse_at(&model, 0.0)?;
    if json_out {
        return print_json(&json!({
            "target_fx_hz": fx_hz,
            "mass_kg": mass,
            "natural_frequencies_hz": p.natural_frequencies_hz,
        }));
    }
    println!(
        "mass_kg = {mass:.6}  gives f_x = {:.4} Hz, f_y = {:.4} Hz (ball at the bottom)",
        p.natural_frequencies_hz.x, p.natural_frequencies_hz.y
    );
    println!("Use it with --set shaft.mass_kg={mass:.6}");
    Ok(ExitCode::SUCCESS)
}

fn spectrum(s: &Scenario, a: &SpectrumArgs) -> Result<ExitCode> {
    check_range("--rpm", a.rpm, 0.0, 100_000.0, "rpm")?;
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
    let model = Arc::new(BearingModel::new(s)?);
    let rec = steady_record(&model, a.rpm, a.settle, a.record, None)?;
    let freqs = model.kinematics.frequencies(a.rpm, s.outer_race_speed_rpm);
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
        write_atomic_with(out, |w| -> std::io::Result<()> {
            writeln!(w, "freq_hz,amplitude_x_{unit},amplitude_y_{unit}")?;
            for i in 0..sx.freq_hz.len() {
                writeln!(
                    w,
                    "{},{:e},{:e}",
                    sx.freq_hz[i], sx.amplitude[i], sy.amplitude[i]
                )?;
            }
            Ok(())
        })?;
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
    let show = |axis: &str, s: &crate::analysis::spectrum::Spectrum| {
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

fn simulate(
    s: &Scenario,
    rpm: Option<f64>,
    duration: f64,
    out: &Path,
    every: usize,
    from_equilibrium: bool,
) -> Result<ExitCode> {
    let rpm = rpm.unwrap_or(s.shaft_speed_rpm);
    check_range("--rpm", rpm, 0.0, 100_000.0, "rpm")?;
    check_range("--duration", duration, 0.0, 1000.0, "s")?;
    if every == 0 {
        return usage("--every = 0: must be at least 1");
    }
    let model = Arc::new(BearingModel::new(s)?);
    let mut sim = if from_equilibrium {
        analysis::start_at_equilibrium(&model, rpm)?
    } else {
        let mut sim = Simulation::new(Arc::clone(&model));
        sim.set_shaft_speed_rpm(rpm);
        sim
    };
    let n = analysis::steps_for(duration, model.time_step_s);
    let z = model.ball_count;
    let mut rows = 0usize;
    write_atomic_with(out, |w| -> Result<()> {
        write!(w, "time_s,x_m,y_m,cage_angle_rad")?;
        for j in 0..z {
            write!(w, ",force_{j}_n")?;
        }
        writeln!(w)?;
        let line = |sim: &Simulation, w: &mut dyn Write| -> std::io::Result<()> {
            let [x, y, _, _] = sim.state();
            write!(
                w,
                "{:.8e},{:.8e},{:.8e},{:.6}",
                sim.time_s(),
                x,
                y,
                sim.angles().cage_rad
            )?;
            for b in sim.ball_contacts() {
                write!(w, ",{:.6e}", b.load_n)?;
            }
            writeln!(w)
        };
        line(&sim, w)?;
        rows += 1;
        for i in 0..n {
            sim.step()?;
            if (i + 1) % every == 0 {
                line(&sim, w)?;
                rows += 1;
            }
        }
        Ok(())
    })?;
    println!(
        "{} at {rpm} rpm: {n} RK4 steps of {:e} s, {rows} rows written to {}",
        s.name,
        model.time_step_s,
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// A progress line on stderr when it is a terminal.
struct Progress {
    tty: bool,
    label: String,
}

impl Progress {
    fn new(label: &str) -> Self {
        Self {
            tty: std::io::stderr().is_terminal(),
            label: label.to_string(),
        }
    }
    fn update(&self, done: usize, total: usize) {
        if !self.tty {
            return;
        }
        let width = 30;
        let filled = done * width / total.max(1);
        eprint!(
            "\r{} [{}{}] {done}/{total}",
            self.label,
            "#".repeat(filled),
            " ".repeat(width - filled)
        );
        if done == total {
            eprintln!();
        }
    }
}

fn sweep_one(s: &Scenario, cfg: &SweepConfig, label: &str) -> Result<SweepResult> {
    let model = Arc::new(BearingModel::new(s)?);
    let progress = Progress::new(label);
    let cancel = AtomicBool::new(false);
    Ok(run_sweep(
        &model,
        cfg,
        &|d, t| progress.update(d, t),
        &cancel,
    )?)
}

fn sweep_json(r: &SweepResult) -> serde_json::Value {
    json!({
        "rpm": r.points.iter().map(|p| p.rpm).collect::<Vec<_>>(),
        "bpf_hz": r.points.iter().map(|p| p.bpf_hz).collect::<Vec<_>>(),
        "amplitude_at_bpf_m": {
            "x": r.points.iter().map(|p| p.amplitude_at_bpf_m.x).collect::<Vec<_>>(),
            "y": r.points.iter().map(|p| p.amplitude_at_bpf_m.y).collect::<Vec<_>>(),
        },
        "resonance_rpm": r.resonance_rpm,
        "peak_amplitude_m": r.peak_amplitude_m,
    })
}

fn write_waterfall(w: &mut dyn Write, r: &SweepResult, label: Option<&str>) -> std::io::Result<()> {
    for p in &r.points {
        for (i, f) in r.freq_hz.iter().enumerate() {
            match label {
                Some(l) => writeln!(
                    w,
                    "{l},{},{},{:e},{:e}",
                    p.rpm, f, p.spectrum_x_m[i], p.spectrum_y_m[i]
                )?,
                None => writeln!(
                    w,
                    "{},{},{:e},{:e}",
                    p.rpm, f, p.spectrum_x_m[i], p.spectrum_y_m[i]
                )?,
            }
        }
    }
    Ok(())
}

fn sweep(sargs: &ScenarioArgs, a: &SweepArgs) -> Result<ExitCode> {
    let s = sargs.load()?;
    let speeds = SweepConfig::speeds(a.from, a.to, a.step)?;
    check_range("--settle", a.settle, 0.0, 1000.0, "s")?;
    check_range("--record", a.record, 0.01, 1000.0, "s")?;
    check_range("--max-freq-hz", a.max_freq_hz, 1.0, 1e6, "Hz")?;
    let threads = a.threads.unwrap_or_else(default_threads);
    if threads == 0 || threads > 1024 {
        return usage(format!("--threads = {threads}: must be in [1, 1024]"));
    }
    let other = match (&a.compare, &a.compare_preset) {
        (Some(p), _) => Some(Scenario::from_path(p, &[])?),
        (None, Some(n)) => Some(Scenario::from_preset(n, &[])?),
        _ => None,
    };
    let cfg = SweepConfig {
        speeds_rpm: speeds,
        settle_s: a.settle,
        record_s: a.record,
        max_freq_hz: a.max_freq_hz,
        threads,
    };
    let t0 = std::time::Instant::now();
    let r = sweep_one(&s, &cfg, "sweep")?;
    let r2 = match &other {
        Some(o) => Some(sweep_one(o, &cfg, "compare")?),
        None => None,
    };
    let elapsed = t0.elapsed().as_secs_f64();
    if let Some(out) = &a.out {
        write_atomic_with(out, |w| -> std::io::Result<()> {
            match &r2 {
                None => {
                    writeln!(w, "rpm,freq_hz,amplitude_x_m,amplitude_y_m")?;
                    write_waterfall(w, &r, None)
                }
                Some(r2) => {
                    writeln!(w, "scenario,rpm,freq_hz,amplitude_x_m,amplitude_y_m")?;
                    write_waterfall(w, &r, Some("main"))?;
                    write_waterfall(w, r2, Some("compare"))
                }
            }
        })?;
    }
    if a.json {
        let mut v = sweep_json(&r);
        if let (Some(r2), Some(o)) = (&r2, &other) {
            v["compare"] = sweep_json(r2);
            v["compare"]["scenario"] = json!(o.name);
        }
        v["scenario"] = json!(s.name);
        v["elapsed_s"] = json!(elapsed);
        return print_json(&v);
    }
    let print_result = |name: &str, r: &SweepResult| {
        println!(
            "{name}: {} speeds {}–{} rpm, {} s settle + {} s record each",
            r.points.len(),
            a.from,
            a.to,
            a.settle,
            a.record
        );
        println!(
            "  resonance (peak amplitude at the BPF): x at {:.0} rpm ({:.3e} m), y at {:.0} rpm ({:.3e} m)",
            r.resonance_rpm.x, r.peak_amplitude_m.x, r.resonance_rpm.y, r.peak_amplitude_m.y
        );
    };
    print_result(&s.name, &r);
    println!(
        "  paper: x at {:.0} rpm, y at about {:.0} rpm",
        paper::RESONANCE_X_RPM,
        paper::RESONANCE_Y_RPM
    );
    if let (Some(r2), Some(o)) = (&r2, &other) {
        print_result(&o.name, r2);
    }
    println!("  computed in {elapsed:.2} s on {threads} threads");
    if let Some(out) = &a.out {
        println!("  wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn runup(s: &Scenario, cfg: RunupConfig, json_out: bool, out: Option<&Path>) -> Result<ExitCode> {
    check_range("--max-freq-hz", cfg.max_freq_hz, 1.0, 1e6, "Hz")?;
    let model = Arc::new(BearingModel::new(s)?);
    let t0 = std::time::Instant::now();
    let r = run_runup(&model, &cfg, None)?;
    let elapsed = t0.elapsed().as_secs_f64();
    if let Some(out) = out {
        write_atomic_with(out, |w| -> std::io::Result<()> {
            writeln!(w, "time_s,rpm,freq_hz,amplitude_x_m,amplitude_y_m")?;
            for fr in &r.frames {
                for (i, f) in r.freq_hz.iter().enumerate() {
                    writeln!(
                        w,
                        "{:.5},{:.3},{},{:e},{:e}",
                        fr.time_s, fr.rpm, f, fr.spectrum_x_m[i], fr.spectrum_y_m[i]
                    )?;
                }
            }
            Ok(())
        })?;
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
