//! Every command-line argument, in one place: clap parses them into these raw forms; each
//! subcommand's module validates them into the program's own types (ranges named by their
//! flags) before any work.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::render::View;
use crate::render::renderer::Msaa;

/// The paper's headline numbers (seed, Section 4), printed beside the model's.
pub use crate::report::paper;

/// ballpass: a polymer hybrid ball bearing and its shaft, simulated and shown in 3D.
///
/// Without a subcommand, opens the interactive window on the default preset.
#[derive(Debug, Parser)]
#[command(name = "ballpass", version, about, long_about = None)]
pub struct Cli {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Run jobs past the stated limits (2e9 RK4 steps, 1 GB written, 2 GB of memory), which
    /// are otherwise refused before any work with the estimate and what to change.
    #[arg(long, global = true)]
    pub allow_large: bool,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Which bearing case.
#[derive(Debug, Clone, Args, Default)]
pub struct ScenarioArgs {
    /// A shipped preset (see `ballpass presets`). Default: 6203-polymer-hybrid; for `diagnose`
    /// and `spectrum --measured`, 6205-2rs-steel (the CWRU records' bearing).
    #[arg(long, global = true, value_name = "NAME", conflicts_with = "scenario")]
    pub preset: Option<String>,
    /// A scenario TOML file.
    #[arg(long, global = true, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Override a key, e.g. --set geometry.radial_clearance_m=5e-6 --set materials.ball=Si3N4
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the interactive window (the default).
    App(AppArgs),
    /// List the shipped presets.
    Presets,
    /// List the shipped lessons (`ballpass app --lesson NAME`).
    Lessons,
    /// List the material table with sources.
    Materials,
    /// List every scenario key with its unit, default and allowed range.
    Keys {
        /// Print the README's validation table (Markdown).
        #[arg(long)]
        markdown: bool,
    },
    /// Hertz contact of both raceways, critical interference and regime at a ball load.
    Contact {
        /// Ball load Q, N. Default: the most loaded ball at static equilibrium.
        #[arg(long, allow_negative_numbers = true)]
        load_n: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Cage speed, BPF, BPFO, BPFI, BSF and FTF at a speed.
    Kinematics {
        /// Shaft speed, rpm. Default: the scenario's.
        #[arg(long, allow_negative_numbers = true)]
        rpm: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Load ratings (ISO 281, ISO 76), the equivalent load from the solved load distribution,
    /// L10 life and static safety.
    Life {
        /// Shaft speed, rpm, for the life in hours. Default: the scenario's.
        #[arg(long, allow_negative_numbers = true)]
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
        #[arg(long, allow_negative_numbers = true, default_value_t = paper::FX_HZ)]
        fx_hz: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Vibration spectrum at one speed (settle, then record).
    Spectrum(SpectrumArgs),
    /// Bearing fault diagnosis of a measured record (or of the simulated scenario): kurtogram
    /// band, squared envelope spectrum, fault lines, scores and a verdict.
    Diagnose(DiagnoseArgs),
    /// Time history to CSV: time, x, y and every ball's force.
    Simulate(SimulateArgs),
    /// Speed sweep: the waterfall and the resonance speeds.
    Sweep(SweepArgs),
    /// Run-up: one transient ramp from A to B rpm, as a spectrogram.
    Runup(RunupArgs),
    /// Poincaré section at one speed: its points, periodicity and largest Lyapunov exponent.
    Poincare(PoincareArgs),
    /// Periodic orbit at one speed, solved for by shooting: its Floquet multipliers and stability.
    Orbit(OrbitArgs),
    /// A branch of periodic orbits followed through any numeric key (pseudo-arclength), with
    /// its stability, folds, period doublings and Neimark–Sacker points.
    Continuation(ContinuationArgs),
    /// A labelled simulated dataset (a spec's records of every class) as a Zarr v3 store.
    Dataset(DatasetArgs),
    /// Bifurcation diagram: section points against any numeric key, continued up and down.
    Bifurcation(BifurcationArgs),
    /// Parameter map over two keys: amplitude at the BPF, peak-to-peak and periodicity.
    Map(MapArgs),
    /// The sound of the bearing: the simulated vibration as a 16-bit WAV at an audio rate.
    Audio(AudioArgs),
    /// Render the app's frame offscreen to PNG (3D view and panels).
    Render(RenderArgs),
    /// Benchmarks of the numeric core (steps per second, the paper sweep's time).
    Bench {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// A shorter run (for a smoke test).
        #[arg(long)]
        quick: bool,
        /// Time headless rendering instead of the numeric core.
        #[arg(long, conflicts_with = "ui")]
        render: bool,
        /// Time the app's UI thread while a slider is dragged.
        #[arg(long, conflicts_with = "window")]
        ui: bool,
        /// Time the real app in a window under Xvfb (1280×720, every panel, a scripted speed
        /// change), at the app's default 3D resolution and at full resolution.
        #[arg(long, conflicts_with = "render")]
        window: bool,
    },
    /// Drive the app's controller (no window) with random actions for a while and report its
    /// memory over time, its slowest frames and any panic (exit 1 on a panic or growth past
    /// 10 %).
    Soak {
        /// How long, s (at most 86400).
        #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
        duration_s: f64,
        /// Random seed of the actions.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// `ballpass app`.
#[derive(Debug, Clone, Args, Default)]
pub struct AppArgs {
    /// Start with a lesson: a shipped one (`ballpass lessons`) or a lesson file.
    #[arg(long, value_name = "NAME|FILE")]
    pub lesson: Option<String>,
    /// Start at this shaft speed, rpm.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Scripted run: after this many seconds, set the speed to --script-rpm, then write a
    /// screenshot to --screenshot and exit (for smoke tests).
    #[arg(long, allow_negative_numbers = true)]
    pub script_after_s: Option<f64>,
    /// Speed the scripted run changes to, rpm.
    #[arg(long, allow_negative_numbers = true)]
    pub script_rpm: Option<f64>,
    /// Seconds the scripted run goes on after the speed change before its screenshot.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.5)]
    pub script_then_s: f64,
    /// Screenshot file of the scripted run.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Do not restore or save the last session's settings.
    #[arg(long)]
    pub no_persist: bool,
    /// UI scale (pixels per point over the display's own), e.g. 1.5 for a projector; default:
    /// the last session's (1 at first).
    #[arg(long, allow_negative_numbers = true)]
    pub ui_scale: Option<f32>,
    /// Internal resolution of the 3D view as a fraction of its panel (0.25–1), upscaled into
    /// it; default: 1 on a GPU, 0.75 on a software rasteriser (lavapipe), where the 3D view's
    /// pixels are most of a frame's cost.
    #[arg(long, allow_negative_numbers = true)]
    pub scene_scale: Option<f32>,
}

/// `ballpass spectrum`.
#[derive(Debug, Clone, Args)]
pub struct SpectrumArgs {
    /// Shaft speed, rpm (with --measured: default the record's RPM variable).
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// A measured record (MAT, WAV or CSV) to show beside the simulated sensor signal at the
    /// same speed (default preset then: 6205-2rs-steel, the CWRU bearing).
    #[arg(long, value_name = "FILE")]
    pub measured: Option<PathBuf>,
    /// Channel of the measured record: DE, FE, BA, a variable's name or path (rec.acc, c{1}, data(:,2)), or a WAV channel.
    #[arg(long, requires = "measured")]
    pub channel: Option<String>,
    /// Sampling rate of the measured record, Hz (where the file does not hold it).
    #[arg(long, allow_negative_numbers = true, requires = "measured")]
    pub fs: Option<f64>,
    /// With --measured: the overlay figure as a PNG.
    #[arg(long, value_name = "FILE", requires = "measured")]
    pub png: Option<PathBuf>,
    /// Settling time before recording, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub settle: f64,
    /// Recorded time, s (resolution 1/record Hz).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub record: f64,
    /// Highest frequency printed, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub max_freq_hz: f64,
    /// Envelope spectrum of the acceleration instead (band-pass, Hilbert envelope, spectrum).
    #[arg(long)]
    pub envelope: bool,
    /// Envelope band, lower edge, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 2000.0)]
    pub band_lo_hz: f64,
    /// Envelope band, upper edge, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 10000.0)]
    pub band_hi_hz: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Spectrum CSV (freq_hz, amplitude_x, amplitude_y).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `ballpass diagnose`.
#[derive(Debug, Clone, Args)]
pub struct DiagnoseArgs {
    /// A measured record: a MATLAB `.mat` (v6 or v7, as `save` writes it), WAV or CSV; or
    /// several, and folders (their .mat, .wav and .csv files): each diagnosed, in parallel, one
    /// line a record, with a confusion table where the file names carry CWRU labels (normal,
    /// IR, OR, B). Without it the scenario is simulated at --rpm and its sensor signal
    /// diagnosed.
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub measured: Vec<PathBuf>,
    /// Channel of the record: DE, FE or BA (a CWRU file's drive end, fan end, base), a
    /// variable's name or path (rec.acc, runs(2).acc, c{1}, data(:,2)), or a WAV channel
    /// number. Default: DE, else the file's one long vector (MAT); 0 (WAV).
    #[arg(long)]
    pub channel: Option<String>,
    /// Sampling rate, Hz (needed where the file does not hold it; CWRU: 12000).
    #[arg(long, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// Shaft speed, rpm. Default: the file's RPM variable, else the scenario's speed.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Simulated record length, s (without --measured).
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    pub record: f64,
    /// Settling time before the simulated record, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub settle: f64,
    /// Demodulation band, lower edge, Hz (with --band-hi-hz; default: the kurtogram's choice).
    #[arg(long, allow_negative_numbers = true, requires = "band_hi_hz")]
    pub band_lo_hz: Option<f64>,
    /// Demodulation band, upper edge, Hz.
    #[arg(long, allow_negative_numbers = true, requires = "band_lo_hz")]
    pub band_hi_hz: Option<f64>,
    /// Score (and fundamental prominence) needed for a verdict, dB.
    #[arg(long, allow_negative_numbers = true, default_value_t = 15.0)]
    pub threshold_db: f64,
    /// Spectral kurtosis the band needs for a verdict (0 for Gaussian noise).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub min_kurtosis: f64,
    /// Relative search tolerance of the fault frequencies, for slip.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.02)]
    pub slip_tolerance: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// The envelope spectrum with the fault lines and the verdict, as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// The envelope spectrum as CSV (freq_hz, amplitude).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `ballpass simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Shaft speed, rpm. Default: the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Simulated time, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub duration: f64,
    /// Output CSV file.
    #[arg(long)]
    pub out: PathBuf,
    /// Write every N-th step.
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Start from the static equilibrium instead of the centre.
    #[arg(long)]
    pub from_equilibrium: bool,
    /// Write the sensor signal instead (the scenario's `[signal]`: housing, resonance, noise,
    /// at signal.sensor_rate_hz, after 0.5 s of settling from the static equilibrium):
    /// `time_s,acceleration_m_s2`, or a 32-bit float WAV in m/s² when --out ends in .wav.
    #[arg(long)]
    pub sensor: bool,
}

/// `ballpass sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// First speed, rpm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 500.0)]
    pub from: f64,
    /// Last speed, rpm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 5000.0)]
    pub to: f64,
    /// Speed step, rpm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 50.0)]
    pub step: f64,
    /// Settling time at each speed, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub settle: f64,
    /// Recorded time at each speed, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub record: f64,
    /// Highest frequency in the waterfall, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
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
    /// The resonance curves as a 1280×720 PNG: the amplitude at the BPF against the speed, x
    /// and y, a line per run (up and down with --direction both; main and compare).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// A second scenario file swept on the same speeds (healthy against faulty).
    #[arg(long, value_name = "FILE", conflicts_with = "compare_preset")]
    pub compare: Option<PathBuf>,
    /// A second preset swept on the same speeds.
    #[arg(long, value_name = "NAME")]
    pub compare_preset: Option<String>,
    /// Continuation: carry the state from one speed to the next, going up, down or both ways
    /// (jumps and hysteresis show), instead of starting every speed at the static equilibrium.
    #[arg(long, value_enum, conflicts_with_all = ["compare", "compare_preset"])]
    pub direction: Option<SweepDirectionArg>,
}

/// `poincare --strobe`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum StrobeArg {
    /// Once per ball pass (1/BPF, the varying-compliance period).
    #[default]
    BallPass,
    /// Once per shaft revolution (the unbalance's period).
    Shaft,
}

/// `ballpass poincare`.
#[derive(Debug, Clone, Args)]
pub struct PoincareArgs {
    /// Shaft speed, rpm. Default: the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Section points (periods sampled after the transient).
    #[arg(long, default_value_t = 200)]
    pub periods: usize,
    /// Transient before the first point, s. Default: eight decay times 2M/c (at least 0.5 s, at
    /// most 20 s).
    #[arg(long, allow_negative_numbers = true)]
    pub transient: Option<f64>,
    /// What one sample per period is taken of.
    #[arg(long, value_enum, default_value_t = StrobeArg::BallPass)]
    pub strobe: StrobeArg,
    /// Skip the largest Lyapunov exponent (half the work; aperiodic motion is then not told
    /// apart as quasi-periodic or chaotic).
    #[arg(long)]
    pub no_lyapunov: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// The points as CSV (k, t_s, x_m, y_m, vx_m_s, vy_m_s).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The section and λ₁'s convergence as a 1280×720 PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// `ballpass dataset`.
#[derive(Debug, Clone, Args)]
pub struct DatasetArgs {
    /// The dataset's spec, TOML (docs/dataset.md): the bearing, records, duration, seed,
    /// classes, the keys drawn per record ([vary]) and the defects' draws ([defect]).
    #[arg(long)]
    pub spec: PathBuf,
    /// The Zarr v3 store to write, a directory; the store of an interrupted run of the same spec
    /// is resumed.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads. Default: the machine's cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `ballpass orbit`.
#[derive(Debug, Clone, Args)]
pub struct OrbitArgs {
    /// Shaft speed, rpm. Default: the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Periods of the excitation in the orbit's (1: the excitation's own, one ball pass for a
    /// healthy bearing; 2: a period-2 orbit …).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub period: i64,
    /// Transient from the static equilibrium before shooting, s (its end is the first guess).
    /// Default: eight decay times 2M/c (at least 0.5 s, at most 20 s).
    #[arg(long, allow_negative_numbers = true)]
    pub transient: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// `ballpass continuation`.
#[derive(Debug, Clone, Args)]
pub struct ContinuationArgs {
    /// The key followed (any numeric scenario key; `ballpass keys` lists them).
    #[arg(long, default_value = "operation.shaft_speed_rpm")]
    pub param: String,
    /// Where the branch starts (its first orbit is shot for there, after the transient).
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Where it stops.
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Periods of the excitation in the period (one ball pass each for a healthy bearing).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub period: i64,
    /// Points at most (a budget).
    #[arg(long, default_value_t = 400)]
    pub max_points: usize,
    /// The largest step along the branch, as a fraction of the range (scaled arclength).
    #[arg(long, default_value_t = 0.02)]
    pub max_step: f64,
    /// Transient before the first orbit, s. Default: eight decay times 2M/c (at least 0.5 s,
    /// at most 20 s).
    #[arg(long, allow_negative_numbers = true)]
    pub transient: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// The branch (and the switched ones) as a figure, PNG: peak-to-peak in x and y against the
    /// key, stable solid, unstable dashed, bifurcations marked.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// At each period doubling found, switch onto the period-2k branch born there and follow
    /// it to the end of the range (in the JSON's `switched`).
    #[arg(long)]
    pub switch: bool,
    /// Points as CSV (value, x and y amplitude at the BPF, peak-to-peak, stable, |μ₁|).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `bifurcation --direction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum BranchArg {
    /// Increasing values.
    Up,
    /// Decreasing values.
    Down,
    /// Both, on two threads.
    #[default]
    Both,
}

/// `ballpass bifurcation`.
#[derive(Debug, Clone, Args)]
pub struct BifurcationArgs {
    /// The key swept (any numeric scenario key; `ballpass keys` lists them).
    #[arg(long, default_value = "operation.shaft_speed_rpm")]
    pub param: String,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value.
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Number of values (from and to included).
    #[arg(long, default_value_t = 100)]
    pub steps: usize,
    /// Section points per value.
    #[arg(long, default_value_t = 64)]
    pub periods: usize,
    /// Transient per value, s. Default: eight decay times 2M/c (at least 0.5 s, at most 20 s).
    #[arg(long, allow_negative_numbers = true)]
    pub transient: Option<f64>,
    /// Directions of the continuation.
    #[arg(long, value_enum, default_value_t = BranchArg::Both)]
    pub direction: BranchArg,
    /// Also compute λ₁ at every value (twice the work).
    #[arg(long)]
    pub lyapunov: bool,
    /// What one sample per period is taken of.
    #[arg(long, value_enum, default_value_t = StrobeArg::BallPass)]
    pub strobe: StrobeArg,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Points as CSV (direction, value, k, x_m, y_m, class).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The diagram (x and y) as a 1280×720 PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// `ballpass map`.
#[derive(Debug, Clone, Args)]
pub struct MapArgs {
    /// The key along x (the continuation runs along it).
    #[arg(long = "x")]
    pub x_key: String,
    /// The key along y.
    #[arg(long = "y")]
    pub y_key: String,
    /// First value of x, then of y (give --from twice: after --x and after --y).
    #[arg(long, allow_negative_numbers = true, num_args = 1, action = clap::ArgAction::Append)]
    pub from: Vec<f64>,
    /// Last value of x, then of y.
    #[arg(long, allow_negative_numbers = true, num_args = 1, action = clap::ArgAction::Append)]
    pub to: Vec<f64>,
    /// Values along x.
    #[arg(long, default_value_t = 20)]
    pub nx: usize,
    /// Values along y.
    #[arg(long, default_value_t = 20)]
    pub ny: usize,
    /// Transient per point, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub settle: f64,
    /// Sampled time per point, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub record: f64,
    /// Worker threads. Default: all cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// The grid as CSV (x, y, amplitude_at_bpf_x_m, …, class).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Heat maps (amplitude at the BPF, periodicity) with axes and colour bars, 1280×720 PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// λ₁ for the points whose section is not periodic (Benettin), splitting them into
    /// quasi-periodic, chaotic and converging (about twice a point's record for each).
    #[arg(long)]
    pub lyapunov: bool,
}

/// `sweep --direction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepDirectionArg {
    /// Lowest speed to highest.
    Up,
    /// Highest speed to lowest.
    Down,
    /// Both, on two threads.
    Both,
}

/// Which quantity `ballpass audio` plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum AudioSignalArg {
    /// The acceleration (the scenario's sensor chain; impacts knock).
    #[default]
    Acceleration,
    /// The shaft's velocity.
    Velocity,
    /// The shaft's displacement (the ball-pass hum).
    Displacement,
}

/// `ballpass audio`.
#[derive(Debug, Clone, Args)]
pub struct AudioArgs {
    /// Shaft speed, rpm (a steady hum). Default: the scenario's.
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["from", "to"])]
    pub rpm: Option<f64>,
    /// Run-up: first speed, rpm (with --to; the speed ramps linearly over --duration).
    #[arg(long, allow_negative_numbers = true, requires = "to")]
    pub from: Option<f64>,
    /// Run-up: last speed, rpm.
    #[arg(long, allow_negative_numbers = true, requires = "from")]
    pub to: Option<f64>,
    /// Length, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    pub duration: f64,
    /// Output WAV file.
    #[arg(long)]
    pub out: PathBuf,
    /// What is heard.
    #[arg(long, value_enum, default_value_t = AudioSignalArg::Acceleration)]
    pub signal: AudioSignalArg,
    /// Audio sampling rate, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 48_000.0)]
    pub rate: f64,
    /// The horizontal axis (y) instead of the vertical (x).
    #[arg(long)]
    pub y: bool,
}

/// `ballpass runup`.
#[derive(Debug, Clone, Args)]
pub struct RunupArgs {
    /// Start speed, rpm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 500.0)]
    pub from: f64,
    /// End speed, rpm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 5000.0)]
    pub to: f64,
    /// Ramp duration, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 20.0)]
    pub duration: f64,
    /// Settling time at the start speed, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub settle: f64,
    /// Short-time frame, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub frame: f64,
    /// Highest frequency kept, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub max_freq_hz: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Spectrogram CSV (time_s, rpm, freq_hz, amplitude_x_m, amplitude_y_m).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The camera of `render --view`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ViewArg {
    /// Along the shaft axis.
    #[default]
    Front,
    /// Isometric.
    Iso,
    /// Oblique, the rings cut open.
    Section,
}

impl From<ViewArg> for View {
    fn from(v: ViewArg) -> Self {
        match v {
            ViewArg::Front => View::Front,
            ViewArg::Iso => View::Iso,
            ViewArg::Section => View::Section,
        }
    }
}

/// `render --msaa`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum MsaaArg {
    /// 4× on a hardware GPU, off on a software rasteriser.
    #[default]
    Auto,
    /// No multisampling.
    #[value(name = "off", alias = "1")]
    Off,
    /// 4× where the adapter supports it.
    #[value(name = "4")]
    X4,
}

impl From<MsaaArg> for Msaa {
    fn from(m: MsaaArg) -> Self {
        match m {
            MsaaArg::Auto => Msaa::Auto,
            MsaaArg::Off => Msaa::Off,
            MsaaArg::X4 => Msaa::X4,
        }
    }
}

/// `ballpass render`.
#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// Shaft speed, rpm. Default: the scenario's.
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Simulated time of the (first) frame, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub time: f64,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Output PNG (one frame); with --frames an animation: FILE.gif (looping GIF), FILE.png
    /// (looping animated PNG) or FILE.mp4 (through ffmpeg, where installed).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Number of frames of a sequence (DIR/frame_0000.png … with --out-dir, or an animation
    /// with --out).
    #[arg(long)]
    pub frames: Option<usize>,
    /// Frames per second of a sequence (of an animation's playback).
    #[arg(long, allow_negative_numbers = true, default_value_t = 30.0)]
    pub fps: f64,
    /// Slow motion: simulated seconds per second of playback (0.02 as in the app shows the
    /// balls roll; 1: real time, where a fast cage strobes).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub slow_motion: f64,
    /// Folder of a sequence.
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Camera.
    #[arg(long, value_enum, default_value_t = ViewArg::Front)]
    pub view: ViewArg,
    /// The 3D view alone, without the panels.
    #[arg(long)]
    pub no_panels: bool,
    /// Colour balls by "regime" or "force".
    #[arg(long, default_value = "regime")]
    pub color_by: String,
    /// Displacement magnification.
    #[arg(long, allow_negative_numbers = true, default_value_t = 40.0)]
    pub magnification: f32,
    /// Fill the waterfall panel first with a sweep 500–5000 rpm in steps of this many rpm
    /// (0.3 s settle, 0.5 s record each); 0: only the current speed.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub waterfall_step: f64,
    /// UI scale (pixels per point), e.g. 1.5 for a projector.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub ui_scale: f32,
    /// Internal resolution of the 3D view with panels, as a fraction of its panel (0.25–1);
    /// default 1 (full resolution; the app uses 0.75 on a software rasteriser, which this
    /// reproduces).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub scene_scale: f32,
    /// Multisampling of the 3D view: auto (4× on a GPU, off on a software rasteriser, where it
    /// halves the frame rate), off, or 4 (4× wherever the adapter supports it).
    #[arg(long, value_enum, default_value_t = MsaaArg::Auto)]
    pub msaa: MsaaArg,
}
