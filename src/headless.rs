//! `ballpass render`: the frame the app would show at a given moment (3D view and panels),
//! rendered offscreen to PNG, alone or as a numbered sequence.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use egui_wgpu::wgpu;

use crate::analysis::sweep::{SweepConfig, default_threads, run_sweep};
use crate::cli::{ScenarioArgs, UsageError, check_range};
use crate::export::AtomicFile;
use crate::frame::FrameRenderer;
use crate::live::{BallColoring, Derived, LiveSettings, LiveSim, Waterfall, WaterfallRow};
use crate::render::readback::{Readback, target_texture};
use crate::render::renderer::{
    COLOR_FORMAT, COLOR_FORMAT_RAW, DrawTarget, Msaa, default_msaa_4x, supports_msaa_4x,
};
use crate::render::{Camera, Gpu, RenderError, SceneRenderer, View};
use crate::scenario::Scenario;
use crate::ui::{PanelData, UiState};

/// `ballpass render`.
#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// Shaft speed, rpm. Default: the scenario's.
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Simulated time of the (first) frame, s.
    #[arg(long, default_value_t = 1.0)]
    pub time: f64,
    /// Image size, WIDTHxHEIGHT pixels.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Output PNG (one frame).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Number of frames of a sequence (written as DIR/frame_0000.png …).
    #[arg(long)]
    pub frames: Option<usize>,
    /// Frames per second of simulated time in a sequence.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// Folder of a sequence.
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Camera.
    #[arg(long, value_enum, default_value_t = View::Front)]
    pub view: View,
    /// The 3D view alone, without the panels.
    #[arg(long)]
    pub no_panels: bool,
    /// Colour balls by "regime" or "force".
    #[arg(long, default_value = "regime")]
    pub color_by: String,
    /// Displacement magnification.
    #[arg(long, default_value_t = 40.0)]
    pub magnification: f32,
    /// Fill the waterfall panel first with a sweep 500–5000 rpm in steps of this many rpm
    /// (0.3 s settle, 0.5 s record each); 0: only the current speed.
    #[arg(long, default_value_t = 0.0)]
    pub waterfall_step: f64,
    /// UI scale (pixels per point), e.g. 1.5 for a projector.
    #[arg(long, default_value_t = 1.0)]
    pub ui_scale: f32,
    /// Multisampling of the 3D view: auto (4× on a GPU, off on a software rasteriser, where it
    /// halves the frame rate), off, or 4 (4× wherever the adapter supports it).
    #[arg(long, value_enum, default_value_t = Msaa::Auto)]
    pub msaa: Msaa,
}

/// Parses "WxH".
pub fn parse_size(s: &str) -> Result<[u32; 2]> {
    let bad = || {
        UsageError(format!(
            "--size = {s}: expected WIDTHxHEIGHT, each 16 to 8192 pixels, e.g. 1280x720"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(bad().into());
    }
    Ok([w, h])
}

/// An offscreen renderer of whole frames.
pub struct Headless {
    gpu: Gpu,
    size: [u32; 2],
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: Readback,
    frame: Option<FrameRenderer>,
    scene: Option<SceneRenderer>,
    msaa_4x: bool,
}

impl Headless {
    /// A renderer of `size` pixels, with the panels or the 3D view alone.
    pub fn new(size: [u32; 2], panels: bool, msaa: Msaa) -> Result<Self, RenderError> {
        let gpu = Gpu::headless()?;
        let msaa = match msaa {
            Msaa::Auto => default_msaa_4x(&gpu.adapter),
            Msaa::Off => false,
            Msaa::X4 => supports_msaa_4x(&gpu.adapter),
        };
        // egui draws into a gamma-space target; the 3D view alone into an sRGB one. Both read
        // back as sRGB-encoded RGBA8, what a PNG holds.
        let format = if panels {
            COLOR_FORMAT_RAW
        } else {
            COLOR_FORMAT
        };
        let texture = target_texture(&gpu.device, size, format);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let readback = Readback::new(&gpu.device, size);
        let (frame, scene) = if panels {
            (
                Some(FrameRenderer::new(&gpu.device, COLOR_FORMAT_RAW, msaa)),
                None,
            )
        } else {
            (None, Some(SceneRenderer::new(&gpu.device, msaa)))
        };
        Ok(Self {
            gpu,
            size,
            texture,
            view,
            readback,
            frame,
            scene,
            msaa_4x: msaa,
        })
    }

    /// The adapter in use.
    pub fn adapter_summary(&self) -> String {
        self.gpu.adapter_summary()
    }

    /// Renders `data` with `state` and returns the RGBA8 pixels (rows top to bottom).
    pub fn render(
        &mut self,
        state: &mut UiState,
        data: &PanelData,
    ) -> Result<Vec<u8>, RenderError> {
        let scope = self
            .gpu
            .device
            .push_error_scope(wgpu::ErrorFilter::Validation);
        let [w, h] = self.size;
        if let Some(frame) = &mut self.frame {
            let ppp = state.ui_scale.clamp(0.5, 3.0);
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(w as f32 / ppp, h as f32 / ppp),
                )),
                max_texture_side: Some(8192),
                time: Some(data.sim_time_s),
                ..Default::default()
            };
            let (out, _actions) = frame.layout(input, state, data);
            let readback = &self.readback;
            let texture = &self.texture;
            frame.paint(
                &self.gpu.device,
                &self.gpu.queue,
                &self.view,
                self.size,
                out,
                Some(&mut |enc: &mut wgpu::CommandEncoder| readback.copy(enc, texture)),
            );
        } else if let (Some(scene), Some(snapshot)) = (&mut self.scene, &data.scene) {
            let mut enc = self
                .gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("ballpass 3d"),
                });
            scene.render(
                &self.gpu.device,
                &self.gpu.queue,
                &mut enc,
                DrawTarget {
                    view: &self.view,
                    size: self.size,
                },
                snapshot,
                &state.camera,
            );
            self.readback.copy(&mut enc, &self.texture);
            self.gpu.queue.submit(std::iter::once(enc.finish()));
        } else {
            return Err(RenderError::Gpu("nothing to render".into()));
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        self.readback.read(&self.gpu.device)
    }

    /// Size, pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// MSAA samples of the 3D view.
    pub fn msaa_samples(&self) -> u32 {
        if self.msaa_4x { 4 } else { 1 }
    }
}

/// Encodes RGBA8 pixels as PNG into `path`, written completely or not at all. Fast compression:
/// the frames are for CI artifacts and videos, where encoding time matters more than size.
pub fn write_png(path: &Path, size: [u32; 2], rgba: &[u8]) -> Result<()> {
    use image::ImageEncoder;
    let mut f = AtomicFile::create(path)?;
    {
        let enc = image::codecs::png::PngEncoder::new_with_quality(
            f.writer(),
            image::codecs::png::CompressionType::Fast,
            image::codecs::png::FilterType::Sub,
        );
        enc.write_image(rgba, size[0], size[1], image::ExtendedColorType::Rgba8)
            .with_context(|| format!("encoding {}", path.display()))?;
    }
    f.writer()
        .flush()
        .with_context(|| format!("writing {}", path.display()))?;
    f.commit()?;
    Ok(())
}

/// The UI state of a headless render: the scenario's defaults, the requested view and speed.
pub fn ui_state_for(
    scenario: &Scenario,
    view: View,
    coloring: BallColoring,
    magnification: f32,
) -> UiState {
    let mut state = UiState {
        scenario: scenario.file.clone(),
        target_rpm: scenario.shaft_speed_rpm,
        view,
        camera: Camera::for_view(view, (scenario.geometry.outside_diameter_m * 1e3) as f32),
        ..UiState::default()
    };
    state.view_options.coloring = coloring;
    state.view_options.section = view == View::Section;
    state.view_options.magnification = magnification;
    state
}

/// A waterfall from a quick sweep (for the panel of a rendered frame).
pub fn quick_waterfall(scenario: &Scenario, step_rpm: f64, max_freq_hz: f64) -> Result<Waterfall> {
    let model = Arc::new(crate::physics::BearingModel::new(scenario)?);
    let cfg = SweepConfig {
        speeds_rpm: SweepConfig::speeds(500.0, 5000.0, step_rpm)?,
        settle_s: 0.3,
        record_s: 0.5,
        max_freq_hz,
        threads: default_threads(),
    };
    let r = run_sweep(&model, &cfg, &|_, _| {}, &AtomicBool::new(false))?;
    let mut w = Waterfall::default();
    w.replace(
        r.freq_hz.clone(),
        r.points
            .into_iter()
            .map(|p| WaterfallRow {
                rpm: p.rpm,
                amplitude_x_m: p.spectrum_x_m,
                amplitude_y_m: p.spectrum_y_m,
            })
            .collect(),
    );
    Ok(w)
}

/// `ballpass render`.
pub fn run(sargs: &ScenarioArgs, a: &RenderArgs) -> Result<ExitCode> {
    let size = parse_size(&a.size)?;
    check_range("--time", a.time, 0.0, 1000.0, "s")?;
    check_range("--fps", a.fps, 0.1, 1000.0, "frames/s")?;
    check_range("--magnification", f64::from(a.magnification), 1.0, 1e5, "")?;
    check_range("--ui-scale", f64::from(a.ui_scale), 0.5, 3.0, "")?;
    if a.waterfall_step != 0.0 {
        check_range("--waterfall-step", a.waterfall_step, 10.0, 4500.0, "rpm")?;
    }
    let coloring = match a.color_by.as_str() {
        "regime" => BallColoring::Regime,
        "force" => BallColoring::Force,
        other => bail!(UsageError(format!(
            "--color-by = {other}: must be regime or force"
        ))),
    };
    let sequence = match (a.frames, &a.out_dir, &a.out) {
        (Some(n), Some(dir), None) => {
            if n == 0 || n > 100_000 {
                bail!(UsageError(format!(
                    "--frames = {n}: must be in [1, 100000]"
                )));
            }
            Some((n, dir.clone()))
        }
        (None, None, Some(_)) => None,
        (Some(_), None, _) | (None, Some(_), _) => {
            bail!(UsageError(
                "--frames and --out-dir go together (a sequence)".into()
            ))
        }
        (Some(_), Some(_), Some(_)) => {
            bail!(UsageError(
                "give either --out (one frame) or --frames with --out-dir".into()
            ))
        }
        (None, None, None) => bail!(UsageError(
            "--out FILE.png (or --frames N --out-dir DIR) is required".into()
        )),
    };
    let mut scenario = sargs.load()?;
    if let Some(rpm) = a.rpm {
        check_range("--rpm", rpm, 0.0, 100_000.0, "rpm")?;
        scenario.shaft_speed_rpm = rpm;
        scenario.file.operation.shaft_speed_rpm = rpm;
    }
    let settings = LiveSettings::default();
    let waterfall = if a.waterfall_step > 0.0 {
        quick_waterfall(&scenario, a.waterfall_step, settings.max_freq_hz)?
    } else {
        Waterfall::default()
    };
    let mut live = LiveSim::new(scenario.clone(), settings)?;
    live.advance(a.time)?;
    let mut waterfall = waterfall;
    if waterfall.rows.is_empty()
        && let Some((f, row)) = live.waterfall_row()
    {
        waterfall.insert(&f, row);
    }
    let waterfall = Arc::new(waterfall);
    let derived = Derived::compute(
        live.model(),
        scenario.shaft_speed_rpm,
        scenario.outer_race_speed_rpm,
    )
    .ok();
    let mut state = ui_state_for(&scenario, a.view, coloring, a.magnification);
    state.ui_scale = a.ui_scale;
    let t_gpu = Instant::now();
    let mut hl = Headless::new(size, !a.no_panels, a.msaa)?;
    match sequence {
        None => {
            let out = a.out.as_deref().unwrap_or(Path::new("frame.png"));
            let data = PanelData::from_live(&mut live, &state, derived, &waterfall);
            let px = hl.render(&mut state, &data)?;
            write_png(out, size, &px)?;
            println!(
                "{} at {:.0} rpm, t = {} s: wrote {} ({}x{}, {} view{}, MSAA {}×) in {:.0} ms on {}",
                scenario.name,
                live.sim().shaft_speed_rpm(),
                a.time,
                out.display(),
                size[0],
                size[1],
                a.view.label(),
                if a.no_panels {
                    ", 3D only"
                } else {
                    ", with panels"
                },
                hl.msaa_samples(),
                t_gpu.elapsed().as_secs_f64() * 1e3,
                hl.adapter_summary()
            );
        }
        Some((n, dir)) => {
            if !dir.is_dir() {
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("cannot create --out-dir {}", dir.display()))?;
            }
            // Encode PNGs on a second thread while the next frame renders.
            let (tx, rx) = std::sync::mpsc::sync_channel::<(PathBuf, Vec<u8>)>(2);
            let writer = std::thread::spawn(move || -> Result<()> {
                for (path, px) in rx {
                    write_png(&path, size, &px)?;
                }
                Ok(())
            });
            let t0 = Instant::now();
            let mut first_ms = 0.0;
            for i in 0..n {
                if i > 0 {
                    live.advance(1.0 / a.fps)?;
                }
                let data = PanelData::from_live(&mut live, &state, derived.clone(), &waterfall);
                let t = Instant::now();
                let px = hl.render(&mut state, &data)?;
                if i == 0 {
                    first_ms = t.elapsed().as_secs_f64() * 1e3;
                }
                if tx
                    .send((dir.join(format!("frame_{i:04}.png")), px))
                    .is_err()
                {
                    break;
                }
            }
            drop(tx);
            writer
                .join()
                .map_err(|_| anyhow::anyhow!("the PNG writer thread panicked"))??;
            let total = t0.elapsed().as_secs_f64();
            println!(
                "{}: wrote {n} frames ({}x{}, MSAA {}×) to {} in {:.2} s: {:.1} frames/s (first frame {:.0} ms) on {}",
                scenario.name,
                size[0],
                size[1],
                hl.msaa_samples(),
                dir.display(),
                total,
                n as f64 / total,
                first_ms,
                hl.adapter_summary()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
