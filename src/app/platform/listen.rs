//! The app's "listen" toggle: the live vibration played through the sound card
//! (cpal; ALSA on Linux). A producer thread runs [`LiveAudio`] — its own simulation at real
//! time, following the app's target speed and ramp — about [`LEAD_S`] ahead of playback into a
//! lock-free single-producer ring; the sound card's callback only copies from the ring (a
//! missed deadline there would click, so it takes no lock and does no work). Without an output
//! device (a CI machine, a server) starting fails with a message and the app goes on silent.

use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};

use crate::analysis::audio::{AudioSignal, LiveAudio};
use crate::bearing::Sensor;
use crate::physics::BearingModel;

/// How far the sound is computed ahead of playback, s (the latency of a speed change).
pub const LEAD_S: f64 = 0.08;
/// Samples per block the producer computes.
const BLOCK: usize = 256;

/// A single-producer, single-consumer ring of f32 samples (bit patterns in atomics).
pub struct Ring {
    buf: Box<[AtomicU32]>,
    head: AtomicUsize,
    tail: AtomicUsize,
}

impl Ring {
    /// A ring of `capacity` samples (rounded up to a power of two).
    pub fn new(capacity: usize) -> Self {
        let n = capacity.next_power_of_two();
        Self {
            buf: (0..n).map(|_| AtomicU32::new(0)).collect(),
            head: AtomicUsize::new(0),
            tail: AtomicUsize::new(0),
        }
    }

    /// Samples waiting.
    pub fn len(&self) -> usize {
        self.head
            .load(Ordering::Acquire)
            .wrapping_sub(self.tail.load(Ordering::Acquire))
    }

    /// Whether nothing waits.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Room left.
    pub fn free(&self) -> usize {
        self.buf.len() - self.len()
    }

    /// Appends as many of `xs` as fit (producer only); returns how many.
    pub fn push(&self, xs: &[f32]) -> usize {
        let n = xs.len().min(self.free());
        let h = self.head.load(Ordering::Relaxed);
        let mask = self.buf.len() - 1;
        for (i, x) in xs[..n].iter().enumerate() {
            self.buf[(h + i) & mask].store(x.to_bits(), Ordering::Relaxed);
        }
        self.head.store(h.wrapping_add(n), Ordering::Release);
        n
    }

    /// The next sample (consumer only), or None when empty.
    pub fn pop(&self) -> Option<f32> {
        let t = self.tail.load(Ordering::Relaxed);
        if self.head.load(Ordering::Acquire) == t {
            return None;
        }
        let v = f32::from_bits(self.buf[t & (self.buf.len() - 1)].load(Ordering::Relaxed));
        self.tail.store(t.wrapping_add(1), Ordering::Release);
        Some(v)
    }
}

/// What the UI thread changes while the sound plays.
struct Controls {
    target_rpm: f64,
    ramp_rpm_per_s: f64,
    volume: f64,
    model: Option<(Arc<BearingModel>, Sensor)>,
}

/// The playing sound: the output stream and its producer.
pub struct Listener {
    // Kept for its lifetime: dropping it stops playback.
    _stream: cpal::Stream,
    controls: Arc<Mutex<Controls>>,
    stop: Arc<AtomicBool>,
    producer: Option<JoinHandle<()>>,
    /// Callbacks that found the ring empty (each a short silence).
    pub underruns: Arc<AtomicU64>,
    /// The device's rate, Hz.
    pub rate_hz: u32,
    /// The device's name.
    pub device: String,
}

impl Listener {
    /// Starts playing `model`'s vibration (the sensor chain's acceleration) at `rpm` on the
    /// default output device.
    pub fn start(
        model: Arc<BearingModel>,
        sensor: Sensor,
        rpm: f64,
        ramp_rpm_per_s: f64,
        volume: f64,
    ) -> Result<Self, String> {
        let host = cpal::default_host();
        let device = host
            .default_output_device()
            .ok_or("no audio output device (listen needs a sound card; ALSA on Linux)")?;
        let name = device
            .description()
            .map(|d| d.to_string())
            .unwrap_or_else(|_| "the default output".into());
        let supported = device
            .default_output_config()
            .map_err(|e| format!("audio output {name}: {e}"))?;
        let format = supported.sample_format();
        let config = supported.config();
        let rate = config.sample_rate;
        let channels = usize::from(config.channels.max(1));
        let ring = Arc::new(Ring::new((f64::from(rate) * LEAD_S * 4.0) as usize + 4096));
        let underruns = Arc::new(AtomicU64::new(0));
        let stream = {
            let (ring, under) = (Arc::clone(&ring), Arc::clone(&underruns));
            let err = |e: cpal::Error| eprintln!("audio: {e}");
            macro_rules! build {
                ($t:ty) => {
                    device.build_output_stream::<$t, _, _>(
                        config,
                        move |data: &mut [$t], _| {
                            let mut short = false;
                            for frame in data.chunks_mut(channels) {
                                let v = ring.pop().unwrap_or_else(|| {
                                    short = true;
                                    0.0
                                });
                                let s = <$t as cpal::FromSample<f32>>::from_sample_(v);
                                frame.iter_mut().for_each(|c| *c = s);
                            }
                            if short {
                                under.fetch_add(1, Ordering::Relaxed);
                            }
                        },
                        err,
                        None,
                    )
                };
            }
            match format {
                cpal::SampleFormat::F32 => build!(f32),
                cpal::SampleFormat::I16 => build!(i16),
                cpal::SampleFormat::U16 => build!(u16),
                cpal::SampleFormat::I32 => build!(i32),
                other => {
                    return Err(format!(
                        "audio output {name}: sample format {other} unsupported"
                    ));
                }
            }
            .map_err(|e| format!("audio output {name}: {e}"))?
        };
        let controls = Arc::new(Mutex::new(Controls {
            target_rpm: rpm,
            ramp_rpm_per_s,
            volume,
            model: None,
        }));
        let stop = Arc::new(AtomicBool::new(false));
        let mut live = LiveAudio::new(
            &model,
            &sensor,
            rpm,
            f64::from(rate),
            AudioSignal::Acceleration,
        )
        .map_err(|e| format!("listen: {e}"))?;
        live.set_ramp_rpm_per_s(ramp_rpm_per_s);
        live.set_volume(volume);
        let (c2, s2, r2) = (Arc::clone(&controls), Arc::clone(&stop), Arc::clone(&ring));
        let lead = (f64::from(rate) * LEAD_S) as usize;
        let producer = std::thread::Builder::new()
            .name("ballpass-listen".into())
            .spawn(move || {
                while !s2.load(Ordering::Relaxed) {
                    if let Ok(mut c) = c2.lock() {
                        if let Some((m, sn)) = c.model.take() {
                            // A new bearing: start it at its equilibrium at the current speed.
                            if let Ok(l) = LiveAudio::new(
                                &m,
                                &sn,
                                live.rpm(),
                                f64::from(rate),
                                AudioSignal::Acceleration,
                            ) {
                                live = l;
                            }
                        }
                        live.set_target_rpm(c.target_rpm);
                        live.set_ramp_rpm_per_s(c.ramp_rpm_per_s);
                        live.set_volume(c.volume);
                    }
                    if r2.len() < lead {
                        match live.render(BLOCK) {
                            Ok(b) => {
                                r2.push(&b);
                            }
                            Err(_) => {
                                // A divergence: silence until the bearing changes.
                                std::thread::sleep(std::time::Duration::from_millis(20));
                            }
                        }
                    } else {
                        std::thread::sleep(std::time::Duration::from_millis(2));
                    }
                }
            })
            .map_err(|e| format!("listen: {e}"))?;
        stream
            .play()
            .map_err(|e| format!("audio output {name}: {e}"))?;
        Ok(Self {
            _stream: stream,
            controls,
            stop,
            producer: Some(producer),
            underruns,
            rate_hz: rate,
            device: name,
        })
    }

    /// Follows the app: target speed, ramp and volume (0–1).
    pub fn update(&self, target_rpm: f64, ramp_rpm_per_s: f64, volume: f64) {
        if let Ok(mut c) = self.controls.lock() {
            c.target_rpm = target_rpm;
            c.ramp_rpm_per_s = ramp_rpm_per_s;
            c.volume = volume;
        }
    }

    /// Plays another bearing from now on.
    pub fn set_model(&self, model: Arc<BearingModel>, sensor: Sensor) {
        if let Ok(mut c) = self.controls.lock() {
            c.model = Some((model, sensor));
        }
    }
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(p) = self.producer.take() {
            let _ = p.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ring hands back what went in, in order, across its wrap-around, and refuses what does
    /// not fit.
    #[test]
    fn ring_is_fifo_and_bounded() {
        let r = Ring::new(8);
        assert_eq!(r.push(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]), 6);
        assert_eq!(
            (r.pop(), r.pop(), r.pop()),
            (Some(1.0), Some(2.0), Some(3.0))
        );
        assert_eq!(r.push(&[7.0, 8.0, 9.0, 10.0, 11.0, 12.0]), 5);
        let all: Vec<f32> = std::iter::from_fn(|| r.pop()).collect();
        assert_eq!(all, vec![4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0]);
        assert!(r.is_empty());
    }

    /// A producer and a consumer on two threads: every sample arrives, once, in order.
    #[test]
    fn ring_across_threads() {
        let r = Arc::new(Ring::new(64));
        let p = Arc::clone(&r);
        let t = std::thread::spawn(move || {
            let mut next = 0u32;
            while next < 100_000 {
                let chunk: Vec<f32> = (next..(next + 16).min(100_000)).map(|v| v as f32).collect();
                let n = p.push(&chunk);
                next += n as u32;
            }
        });
        let mut want = 0u32;
        while want < 100_000 {
            if let Some(v) = r.pop() {
                assert_eq!(v, want as f32);
                want += 1;
            }
        }
        t.join().unwrap();
    }
}
