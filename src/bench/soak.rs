//! The soak run: the app's controller — threaded analysis, as in the app, and every
//! panel laid out by egui each frame, but no window — driven by random actions for a set time:
//! speeds, ramps, presets, materials, loads (valid and not), defects toggled, full sweeps
//! started and cancelled, waterfalls cleared and exported, scenarios saved and opened (and
//! files that are missing or not TOML), views, pauses, single steps. It reports the resident
//! memory over time and the slowest frames; a panic anywhere (UI thread, worker, sweep threads)
//! fails the run.
//!
//! `ballpass soak --duration-s 3600` is the hour-long run the README reports; `tests/soak.rs`
//! runs 30 s of it.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result};
use serde::Serialize;

use crate::app::controller::Controller;
use crate::render::View;
use crate::scenario::{MaterialSpec, PRESETS};
use crate::ui::{PlotCache, UiAction, UiState};

/// How the soak runs.
#[derive(Debug, Clone)]
pub struct SoakConfig {
    /// Wall time to run, s.
    pub duration_s: f64,
    /// Memory is compared with its value at this time, s (default 60: "after the first
    /// minute"; shorter runs use a third of their duration).
    pub baseline_s: f64,
    /// Mean wall time between random actions, s.
    pub action_every_s: f64,
    /// Frames per second to pace the UI thread at (as a display would).
    pub fps: f64,
    /// Random seed (a run is repeatable in its actions, not in the worker's timing).
    pub seed: u64,
    /// Folder for the scenarios and waterfalls it saves (removed at the end).
    pub scratch_dir: PathBuf,
    /// The analysis on its own thread, as in the app (default); false runs it inline in the
    /// UI thread's ticks, so that a run's state is a function of its seed alone (what a memory
    /// comparison over a short run needs).
    pub threaded: bool,
    /// Live heap bytes, where the caller counts them (a test binary's counting allocator):
    /// sampled beside the resident memory.
    pub heap_bytes: Option<fn() -> usize>,
}

impl SoakConfig {
    /// `duration_s` of soak with the defaults: baseline at 60 s (or a third of a shorter run),
    /// an action every 0.25 s on average, 60 frames per second, seed 1.
    pub fn new(duration_s: f64) -> Self {
        Self {
            duration_s,
            baseline_s: if duration_s >= 180.0 {
                60.0
            } else {
                duration_s / 3.0
            },
            action_every_s: 0.25,
            fps: 60.0,
            seed: 1,
            scratch_dir: std::env::temp_dir().join(format!("ballpass-soak-{}", std::process::id())),
            threaded: true,
            heap_bytes: None,
        }
    }
}

/// One memory sample.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct MemorySample {
    /// Wall time since the start, s.
    pub time_s: f64,
    /// Resident set size, MB (10^6 bytes).
    pub rss_mb: f64,
    /// Live heap, MB, where counted ([`SoakConfig::heap_bytes`]).
    pub heap_mb: Option<f64>,
    /// The anonymous part of the resident memory (heap, stacks, mappings: not the program's
    /// own code and libraries paged in from their files), MB (Linux: `RssAnon`).
    pub rss_anon_mb: Option<f64>,
    /// The allocator's account (glibc's `mallinfo2`), MB: bytes handed out and not freed
    /// (`uordblks + hblkhd`) and bytes free but kept in its heap (`fordblks`).
    pub malloc_in_use_free_mb: Option<(f64, f64)>,
}

/// What a soak run saw.
#[derive(Debug, Clone, Serialize)]
pub struct SoakReport {
    /// Wall time run, s.
    pub duration_s: f64,
    /// Frames laid out.
    pub frames: u64,
    /// Random actions carried out, by kind.
    pub actions: std::collections::BTreeMap<String, u64>,
    /// Full sweeps that finished (not cancelled).
    pub sweeps_finished: u64,
    /// Messages the app showed (refused edits, missing files: expected, counted).
    pub errors_shown: u64,
    /// Panics on any thread (UI, analysis worker, sweep threads) during the run: must be 0.
    pub panics: u64,
    /// Resident memory at the baseline time, in the fixed state of [`settled`], MB.
    pub baseline_rss_mb: f64,
    /// Resident memory at the end, settled the same way, MB.
    pub final_rss_mb: f64,
    /// The largest resident memory seen, MB.
    pub peak_rss_mb: f64,
    /// final / baseline.
    pub growth: f64,
    /// Live heap at the baseline and at the end (settled the same way), MB, where counted.
    pub heap_baseline_final_mb: Option<(f64, f64)>,
    /// The slowest UI frame (handling the actions, advancing the animation, laying out every
    /// panel), ms.
    pub max_frame_ms: f64,
    /// The 99th percentile frame, ms.
    pub p99_frame_ms: f64,
    /// Memory over time as it is (one sample every 10 s, and at the baseline and the end).
    pub memory: Vec<MemorySample>,
    /// Memory in the fixed state of [`settled`] at the baseline and at the end (what
    /// `growth` compares).
    pub settled: Vec<MemorySample>,
}

/// Resident set size of this process, MB (Linux: /proc/self/statm; elsewhere None).
pub fn rss_mb() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: f64 = text.split_whitespace().nth(1)?.parse().ok()?;
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Some(pages * page.max(1) as f64 / 1e6)
}

/// The anonymous resident memory of this process, MB (Linux: `RssAnon` of /proc/self/status).
pub fn rss_anon_mb() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("RssAnon:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0 / 1e6)
}

/// glibc's own account of its heap, MB: (in use, free but kept). None elsewhere.
pub fn malloc_in_use_free_mb() -> Option<(f64, f64)> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallinfo2 has no preconditions; it reads the allocator's statistics.
        let m = unsafe { libc::mallinfo2() };
        Some((
            (m.uordblks + m.hblkhd) as f64 / 1e6,
            m.fordblks as f64 / 1e6,
        ))
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    None
}

/// Resident memory (and the live heap, where counted) in one fixed state, so that two samples
/// differ by what was retained, not by where the random walk went: any sweep cancelled and
/// finished, the default preset at its speed with defects on, restarted, the waterfall cleared
/// (it holds one row per 5 rpm visited), and freed heap pages returned to the system (glibc's
/// `malloc_trim`). MB.
fn settled(
    c: &mut Controller,
    heap: Option<fn() -> usize>,
    frame: &mut dyn FnMut(&mut Controller),
) -> MemorySample {
    c.handle(UiAction::CancelSweep);
    c.handle(UiAction::EndLesson);
    c.handle(UiAction::CloseDiagnosis);
    c.handle(UiAction::CloseMeasured);
    for _ in 0..500 {
        c.tick(0.0);
        if !c.sweep_running() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    c.handle(UiAction::LoadPreset(
        crate::scenario::DEFAULT_PRESET.to_string(),
    ));
    c.handle(UiAction::SetTargetRpm(
        crate::scenario::params::DEFAULT_SHAFT_SPEED_RPM,
    ));
    c.state.defects_enabled = true;
    c.state.paused = false;
    c.handle(UiAction::ScenarioEdited);
    c.handle(UiAction::Reset);
    c.handle(UiAction::ClearWaterfall);
    // 2 s of frames: the analysis windows and the spectrum's history fill to their capacity,
    // the panels' caches show this state, and the controller holds the cleared waterfall. The
    // heap is the least over the last second: the analysis thread's transient buffers (a
    // spectrum being computed, a record being decimated) come and go every 40 ms, and a single
    // sample lands on them at random (measured: ±0.3 MB on a 2.7 MB heap).
    let t0 = Instant::now();
    let mut least: Option<usize> = None;
    while t0.elapsed() < Duration::from_secs(2) {
        frame(c);
        std::thread::sleep(Duration::from_millis(7));
        if t0.elapsed() > Duration::from_secs(1)
            && let Some(f) = heap
        {
            least = Some(least.map_or(f(), |l| l.min(f())));
        }
    }
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim has no preconditions.
    unsafe {
        libc::malloc_trim(0);
    }
    MemorySample {
        time_s: 0.0,
        rss_mb: rss_mb().unwrap_or(0.0),
        heap_mb: least.map(|b| b as f64 / 1e6),
        rss_anon_mb: rss_anon_mb(),
        malloc_in_use_free_mb: malloc_in_use_free_mb(),
    }
}

/// SplitMix64: a small, good generator (no dependency for a test driver).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

const MATERIALS: &[&str] = &[
    "POM",
    "PA66",
    "PEEK",
    "AISI52100",
    "soda-lime-glass",
    "Si3N4",
    "PTFE",
];

/// Kinds of action [`act`] knows.
const ACTION_KINDS: usize = 23;

/// Carries out action `choice` (of [`ACTION_KINDS`]) with random values; returns its kind.
fn act(
    c: &mut Controller,
    choice: usize,
    rng: &mut Rng,
    scratch: &std::path::Path,
) -> &'static str {
    let saved = scratch.join("scenario.toml");
    match choice {
        0..=3 => {
            c.handle(UiAction::SetTargetRpm(rng.range(0.0, 6000.0)));
            "speed"
        }
        4 => {
            c.handle(UiAction::SetRamp(rng.range(100.0, 20_000.0)));
            "ramp"
        }
        5 => {
            let (name, _) = PRESETS[rng.below(PRESETS.len())];
            c.handle(UiAction::LoadPreset(name.to_string()));
            "preset"
        }
        6 => {
            let m = MATERIALS[rng.below(MATERIALS.len())];
            let which = rng.below(3);
            let s = &mut c.state.scenario.materials;
            let slot = match which {
                0 => &mut s.ball,
                1 => &mut s.inner_race,
                _ => &mut s.outer_race,
            };
            *slot = MaterialSpec::Named(m.to_string());
            c.handle(UiAction::ScenarioEdited);
            "material"
        }
        7 => {
            // Loads from none to past the contact limit (refused with a message), and the mass.
            let s = &mut c.state.scenario.shaft;
            match rng.below(3) {
                0 => s.load_x_n = rng.range(-50.0, 50.0) * 10f64.powf(rng.range(0.0, 3.0)),
                1 => s.load_y_n = rng.range(-50.0, 50.0) * 10f64.powf(rng.range(0.0, 3.0)),
                _ => s.mass_kg = 0.61458 * 10f64.powf(rng.range(-1.0, 1.0)),
            }
            c.handle(UiAction::ScenarioEdited);
            "load"
        }
        8 => {
            c.state.defects_enabled = !c.state.defects_enabled;
            c.handle(UiAction::ScenarioEdited);
            "defects"
        }
        9 => {
            // Short sweeps finish; long ones are cancelled by a later action.
            let from = rng.range(500.0, 4000.0);
            let step = if rng.below(2) == 0 { 500.0 } else { 50.0 };
            c.handle(UiAction::StartSweep {
                from_rpm: from,
                to_rpm: from + rng.range(0.0, 2000.0),
                step_rpm: step,
                mode: [
                    crate::ui::SweepMode::Independent,
                    crate::ui::SweepMode::Up,
                    crate::ui::SweepMode::Down,
                    crate::ui::SweepMode::Both,
                ][rng.below(4)],
            });
            "sweep start"
        }
        10 => {
            c.handle(UiAction::CancelSweep);
            "sweep cancel"
        }
        11 => {
            if rng.below(4) == 0 {
                c.handle(UiAction::ClearWaterfall);
                "waterfall clear"
            } else {
                let p = scratch.join("waterfall.csv");
                c.handle(UiAction::ExportWaterfall(p.display().to_string()));
                "waterfall export"
            }
        }
        12 => {
            c.handle(UiAction::SaveScenario(saved.display().to_string()));
            "save"
        }
        13 => {
            let p = match rng.below(4) {
                0 => scratch.join("missing.toml"),
                1 => {
                    let bad = scratch.join("bad.toml");
                    let _ = std::fs::write(&bad, b"[geometry\nball_count = 'x'");
                    bad
                }
                _ => saved.clone(),
            };
            c.handle(UiAction::OpenScenario(p.display().to_string()));
            "open"
        }
        14 => {
            c.handle(UiAction::Reset);
            "reset"
        }
        15 => {
            c.state.paused = !c.state.paused;
            "pause"
        }
        16 => {
            c.handle(UiAction::Step);
            "step"
        }
        17 => {
            let v = View::ALL[rng.below(View::ALL.len())];
            c.state.set_view(v);
            "view"
        }
        18 => {
            c.state.slow_motion = [0.005, 0.02, 0.1, 1.0][rng.below(4)];
            "slow motion"
        }
        19 => {
            // Lessons: start one, step back and forth, end.
            match rng.below(4) {
                0 => {
                    let (name, _) = crate::scenario::lesson::LESSONS
                        [rng.below(crate::scenario::lesson::LESSONS.len())];
                    c.handle(UiAction::StartLesson(name.to_string()));
                }
                1 => c.handle(UiAction::EndLesson),
                _ => c.handle(UiAction::LessonStep(if rng.below(2) == 0 { 1 } else { -1 })),
            }
            "lesson"
        }
        20 => {
            if rng.below(3) == 0 {
                c.handle(UiAction::CloseDiagnosis);
            } else {
                c.handle(UiAction::DiagnoseSimulation);
            }
            "diagnose"
        }
        21 => {
            // A measured record: a 3 s CSV written here (time and value), a missing file, or
            // closing it.
            let rec = scratch.join("record.csv");
            if !rec.exists() {
                let mut text = String::from("time_s,value\n");
                for i in 0..36_000 {
                    let t = i as f64 / 12_000.0;
                    let v = (std::f64::consts::TAU * 3000.0 * t).sin()
                        * (1.0 + (std::f64::consts::TAU * 105.0 * t).cos());
                    text.push_str(&format!("{t},{v}\n"));
                }
                let _ = std::fs::write(&rec, text);
            }
            match rng.below(3) {
                0 => c.handle(UiAction::CloseMeasured),
                1 => {
                    c.state.measured_path = scratch.join("missing.mat").display().to_string();
                    c.handle(UiAction::OpenMeasured);
                }
                _ => {
                    c.state.measured_path = rec.display().to_string();
                    c.handle(UiAction::OpenMeasured);
                }
            }
            "measured"
        }
        _ => {
            c.handle(UiAction::Screenshot);
            let _ = c.take_screenshot_request();
            "screenshot"
        }
    }
}

/// Runs the soak. A panic on the UI thread propagates; panics on any thread are counted in the
/// report (`panics`, which must be 0). The hook that counts them stays installed (it chains to
/// the one before it).
pub fn soak(cfg: &SoakConfig, mut progress: impl FnMut(&MemorySample)) -> Result<SoakReport> {
    // Panics on every thread are counted (the previous hook still prints them).
    static PANICS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        PANICS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        previous(info);
    }));
    let panics_before = PANICS.load(std::sync::atomic::Ordering::Relaxed);
    std::fs::create_dir_all(&cfg.scratch_dir)
        .with_context(|| format!("cannot make {}", cfg.scratch_dir.display()))?;
    let mut c = Controller::new(UiState::default(), cfg.threaded);
    let ctx = egui::Context::default();
    let mut cache = PlotCache::default();
    let input = super::window_input;
    let mut rng = Rng(cfg.seed);
    let frame = Duration::from_secs_f64(1.0 / cfg.fps.max(1.0));
    // Warm-up, before the clock: every kind of action, every preset, material and view once,
    // each with a frame laid out, so that what is built once (glyphs, the material table,
    // caches) is built before the baseline.
    for choice in 0..ACTION_KINDS {
        for _ in 0..PRESETS.len().max(MATERIALS.len()) {
            act(&mut c, choice, &mut rng, &cfg.scratch_dir);
            c.tick(frame.as_secs_f64());
            let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
        }
    }
    c.handle(UiAction::CancelSweep);
    let start = Instant::now();
    let mut report = SoakReport {
        duration_s: 0.0,
        frames: 0,
        actions: Default::default(),
        sweeps_finished: 0,
        errors_shown: 0,
        panics: 0,
        baseline_rss_mb: 0.0,
        final_rss_mb: 0.0,
        peak_rss_mb: 0.0,
        growth: 0.0,
        heap_baseline_final_mb: None,
        max_frame_ms: 0.0,
        p99_frame_ms: 0.0,
        memory: Vec::new(),
        settled: Vec::new(),
    };
    let mut times_ms: Vec<f32> = Vec::new();
    let mut next_action_s = 0.0;
    let mut next_sample_s = 0.0;
    let mut baseline_taken = false;
    let heap = || cfg.heap_bytes.map(|f| f() as f64 / 1e6);
    let mut heap_baseline = None;
    let mut last_error: Option<String> = None;
    let mut last_status: Option<String> = None;
    loop {
        let t = start.elapsed().as_secs_f64();
        if t >= cfg.duration_s {
            break;
        }
        let t0 = Instant::now();
        while t >= next_action_s {
            let choice = rng.below(ACTION_KINDS);
            let kind = act(&mut c, choice, &mut rng, &cfg.scratch_dir);
            *report.actions.entry(kind.to_string()).or_default() += 1;
            next_action_s += cfg.action_every_s * 2.0 * rng.unit();
        }
        c.tick(frame.as_secs_f64());
        let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
        times_ms.push((t0.elapsed().as_secs_f64() * 1e3) as f32);
        report.frames += 1;
        // Count messages as they change (a refused edit, a missing file, a finished sweep).
        let error = c.error().map(str::to_string);
        if error.is_some() && error != last_error {
            report.errors_shown += 1;
        }
        last_error = error;
        let data_status = c.panel_data(None).status;
        if data_status != last_status
            && data_status
                .as_deref()
                .is_some_and(|s| s.starts_with("full sweep done"))
        {
            report.sweeps_finished += 1;
        }
        last_status = data_status;
        if t >= next_sample_s || (!baseline_taken && t >= cfg.baseline_s) {
            let rss = rss_mb().unwrap_or(0.0);
            let s = MemorySample {
                time_s: t,
                rss_mb: rss,
                heap_mb: heap(),
                rss_anon_mb: rss_anon_mb(),
                malloc_in_use_free_mb: malloc_in_use_free_mb(),
            };
            if !baseline_taken && t >= cfg.baseline_s {
                let mut b = settled(&mut c, cfg.heap_bytes, &mut |c| {
                    c.tick(frame.as_secs_f64());
                    let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
                });
                b.time_s = t;
                report.baseline_rss_mb = b.rss_mb;
                heap_baseline = b.heap_mb;
                report.settled.push(b);
                baseline_taken = true;
            }
            report.peak_rss_mb = report.peak_rss_mb.max(rss);
            report.memory.push(s);
            progress(&s);
            if t >= next_sample_s {
                next_sample_s += 10.0;
            }
        }
        if let Some(rest) = frame.checked_sub(t0.elapsed()) {
            std::thread::sleep(rest);
        }
    }
    let rss = rss_mb().unwrap_or(0.0);
    report.duration_s = start.elapsed().as_secs_f64();
    let mut f = settled(&mut c, cfg.heap_bytes, &mut |c| {
        c.tick(frame.as_secs_f64());
        let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
    });
    f.time_s = report.duration_s;
    report.final_rss_mb = f.rss_mb;
    report.heap_baseline_final_mb = heap_baseline.zip(f.heap_mb);
    report.settled.push(f);
    report.peak_rss_mb = report.peak_rss_mb.max(rss);
    report.memory.push(MemorySample {
        time_s: report.duration_s,
        rss_mb: rss,
        heap_mb: heap(),
        rss_anon_mb: rss_anon_mb(),
        malloc_in_use_free_mb: malloc_in_use_free_mb(),
    });
    if !baseline_taken {
        report.baseline_rss_mb = rss;
    }
    report.growth = report.final_rss_mb / report.baseline_rss_mb.max(1e-9);
    times_ms.sort_by(f32::total_cmp);
    report.max_frame_ms = f64::from(times_ms.last().copied().unwrap_or(0.0));
    report.p99_frame_ms = f64::from(
        times_ms
            .get(times_ms.len().saturating_sub(1) * 99 / 100)
            .copied()
            .unwrap_or(0.0),
    );
    drop(c);
    report.panics = PANICS.load(std::sync::atomic::Ordering::Relaxed) - panics_before;
    let _ = std::fs::remove_dir_all(&cfg.scratch_dir);
    Ok(report)
}
