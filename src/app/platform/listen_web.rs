//! The browser build's "listen" toggle: the live vibration played through Web Audio. The same
//! [`LiveAudio`] as the native build (`listen.rs`: its own simulation at real time, following
//! the app's target speed and ramp, automatic gain, smoothed volume) renders blocks of
//! [`CHUNK`] samples in the frame loop, each scheduled as an `AudioBufferSourceNode` at the
//! exact sample time where the previous one ends, [`LEAD_S`] ahead of playback (a frame on a
//! CPU-only machine is up to ~100 ms: the lead covers two of them). A frame late past the lead
//! is an underrun: a short silence, counted, and the schedule restarts [`RESTART_S`] ahead.
//!
//! Browsers start an `AudioContext` only after the user has interacted with the page: the
//! "listen" checkbox is such an interaction; where the context is still held ("suspended"),
//! each frame asks it to resume and `web/index.html` resumes it on the next click or key
//! (`window.__ballpass_audio`), and nothing is scheduled meanwhile.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use wasm_bindgen::JsValue;
use web_sys::{AudioContext, AudioContextState};

use crate::analysis::audio::{AudioSignal, LiveAudio};
use crate::bearing::Sensor;
use crate::physics::BearingModel;

/// How far ahead of playback the sound is scheduled, s.
pub const LEAD_S: f64 = 0.25;
/// Where the schedule restarts after an underrun, s after the context's clock.
pub const RESTART_S: f64 = 0.05;
/// Samples per scheduled buffer (43 ms at 48 kHz).
pub const CHUNK: usize = 2048;

/// The window property that holds the context, for the page's resume-on-gesture listener.
const WINDOW_KEY: &str = "__ballpass_audio";

/// The playing sound.
pub struct Listener {
    /// Frames that found the schedule run out (each a short silence).
    pub underruns: Arc<AtomicU64>,
    /// The context's rate, Hz.
    pub rate_hz: u32,
    /// What plays it.
    pub device: String,
    inner: RefCell<Inner>,
}

struct Inner {
    ctx: AudioContext,
    /// None after the simulation diverged (silence until the bearing changes).
    live: Option<LiveAudio>,
    /// Context time of the first sample of the current run of buffers, s.
    run_start_s: f64,
    /// Samples scheduled in the current run.
    run_samples: u64,
    /// Samples scheduled since the start.
    total_samples: u64,
    /// RMS of the last block, 0–1.
    last_rms: f64,
    target_rpm: f64,
    ramp_rpm_per_s: f64,
    volume: f64,
}

impl Inner {
    /// Context time where the current run of buffers ends (the next block's start), s.
    fn run_end_s(&self, rate_hz: f64) -> f64 {
        self.run_start_s + self.run_samples as f64 / rate_hz
    }
}

fn js_err(what: &str, e: JsValue) -> String {
    format!(
        "sound: {what}: {}",
        e.as_string()
            .or_else(|| js_sys::JSON::stringify(&e).ok().and_then(|s| s.as_string()))
            .unwrap_or_else(|| "the browser refused".into())
    )
}

fn state_name(s: AudioContextState) -> &'static str {
    match s {
        AudioContextState::Running => "running",
        AudioContextState::Suspended => "suspended",
        AudioContextState::Closed => "closed",
        _ => "unknown",
    }
}

impl Listener {
    /// Starts playing `model`'s vibration (the sensor chain's acceleration) at `rpm` through
    /// the browser's default output.
    pub fn start(
        model: Arc<BearingModel>,
        sensor: Sensor,
        rpm: f64,
        ramp_rpm_per_s: f64,
        volume: f64,
    ) -> Result<Self, String> {
        let ctx = AudioContext::new().map_err(|e| js_err("no Web Audio in this browser", e))?;
        let rate = f64::from(ctx.sample_rate());
        if !(8000.0..=384_000.0).contains(&rate) {
            let _ = ctx.close();
            return Err(format!(
                "sound: the browser's audio rate {rate} Hz is outside [8000, 384000]"
            ));
        }
        let mut live = LiveAudio::new(&model, &sensor, rpm, rate, AudioSignal::Acceleration)
            .map_err(|e| format!("listen: {e}"))?;
        live.set_ramp_rpm_per_s(ramp_rpm_per_s);
        live.set_volume(volume);
        if let Some(w) = web_sys::window() {
            let _ = js_sys::Reflect::set(&w, &WINDOW_KEY.into(), &ctx);
        }
        if ctx.state() != AudioContextState::Running {
            let _ = ctx.resume();
        }
        Ok(Self {
            underruns: Arc::new(AtomicU64::new(0)),
            rate_hz: rate as u32,
            device: "Web Audio (the browser's output)".into(),
            inner: RefCell::new(Inner {
                ctx,
                live: Some(live),
                run_start_s: 0.0,
                run_samples: 0,
                total_samples: 0,
                last_rms: 0.0,
                target_rpm: rpm,
                ramp_rpm_per_s,
                volume,
            }),
        })
    }

    /// Follows the app (target speed, ramp, volume 0–1) and schedules what the next
    /// [`LEAD_S`] needs; called every frame.
    pub fn update(&self, target_rpm: f64, ramp_rpm_per_s: f64, volume: f64) {
        let Ok(mut g) = self.inner.try_borrow_mut() else {
            return;
        };
        let inner = &mut *g;
        inner.target_rpm = target_rpm;
        inner.ramp_rpm_per_s = ramp_rpm_per_s;
        inner.volume = volume;
        if let Some(live) = &mut inner.live {
            live.set_target_rpm(target_rpm);
            live.set_ramp_rpm_per_s(ramp_rpm_per_s);
            live.set_volume(volume);
        }
        let state = inner.ctx.state();
        if state == AudioContextState::Running {
            self.schedule(inner);
        } else if state == AudioContextState::Suspended {
            let _ = inner.ctx.resume();
        }
        let now = inner.ctx.current_time();
        let rate = f64::from(self.rate_hz);
        let ahead = (inner.run_end_s(rate) - now).max(0.0);
        let hook = crate::web::hook::AudioHook {
            context_state: state_name(state).into(),
            rate_hz: self.rate_hz,
            scheduled_s: inner.total_samples as f64 / rate,
            context_time_s: now,
            ahead_s: if inner.run_samples > 0 { ahead } else { 0.0 },
            underruns: self.underruns.load(Ordering::Relaxed),
            last_rms: inner.last_rms,
            diverged: inner.live.is_none(),
        };
        crate::web::hook::update(|h| h.audio = Some(hook));
    }

    fn schedule(&self, inner: &mut Inner) {
        let rate = f64::from(self.rate_hz);
        let now = inner.ctx.current_time();
        let mut next = inner.run_end_s(rate);
        if next < now + 0.005 {
            if inner.total_samples > 0 {
                self.underruns.fetch_add(1, Ordering::Relaxed);
            }
            inner.run_start_s = now + RESTART_S;
            inner.run_samples = 0;
            next = inner.run_start_s;
        }
        while next < now + LEAD_S {
            let Some(live) = &mut inner.live else {
                return;
            };
            let block = match live.render(CHUNK) {
                Ok(b) => b,
                Err(_) => {
                    inner.live = None;
                    return;
                }
            };
            if self.play(&inner.ctx, &block, next).is_err() {
                return;
            }
            inner.last_rms = (block.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>()
                / block.len().max(1) as f64)
                .sqrt();
            inner.run_samples += block.len() as u64;
            inner.total_samples += block.len() as u64;
            next = inner.run_end_s(rate);
        }
    }

    fn play(&self, ctx: &AudioContext, block: &[f32], at_s: f64) -> Result<(), JsValue> {
        let buf = ctx.create_buffer(1, block.len() as u32, self.rate_hz as f32)?;
        buf.copy_to_channel(block, 0)?;
        let src = ctx.create_buffer_source()?;
        src.set_buffer(Some(&buf));
        src.connect_with_audio_node(&ctx.destination())?;
        src.start_with_when(at_s)
    }

    /// Plays another bearing from now on, from its equilibrium at the current speed.
    pub fn set_model(&self, model: Arc<BearingModel>, sensor: Sensor) {
        let Ok(mut g) = self.inner.try_borrow_mut() else {
            return;
        };
        let rpm = g.live.as_ref().map_or(g.target_rpm, LiveAudio::rpm);
        g.live = LiveAudio::new(
            &model,
            &sensor,
            rpm,
            f64::from(self.rate_hz),
            AudioSignal::Acceleration,
        )
        .ok()
        .map(|mut l| {
            l.set_target_rpm(g.target_rpm);
            l.set_ramp_rpm_per_s(g.ramp_rpm_per_s);
            l.set_volume(g.volume);
            l
        });
    }
}

impl Drop for Listener {
    fn drop(&mut self) {
        let g = self.inner.borrow();
        let _ = g.ctx.close();
        if let Some(w) = web_sys::window() {
            let _ = js_sys::Reflect::delete_property(&w, &WINDOW_KEY.into());
        }
        crate::web::hook::update(|h| h.audio = None);
    }
}
