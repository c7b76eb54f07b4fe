//! The browser build's "listen" toggle: sound is not played in the browser yet (the native
//! build plays through cpal, see `listen.rs`); [`Listener::start`] says so and the toggle
//! switches itself off, as it does on a machine without a sound card.

use std::sync::Arc;
use std::sync::atomic::AtomicU64;

use crate::bearing::Sensor;
use crate::physics::BearingModel;

/// Never constructed in the browser build.
pub struct Listener {
    /// Callbacks that found the ring empty.
    pub underruns: Arc<AtomicU64>,
    /// The device's rate, Hz.
    pub rate_hz: u32,
    /// The device's name.
    pub device: String,
}

impl Listener {
    /// Refuses: no sound in the browser build.
    pub fn start(
        _model: Arc<BearingModel>,
        _sensor: Sensor,
        _rpm: f64,
        _ramp_rpm_per_s: f64,
        _volume: f64,
    ) -> Result<Self, String> {
        Err(
            "sound: not available in the browser build yet (the native app plays it; \
             `ballpass audio` writes a WAV file)"
                .into(),
        )
    }

    /// Nothing to follow.
    pub fn update(&self, _target_rpm: f64, _ramp_rpm_per_s: f64, _volume: f64) {}

    /// Nothing to play.
    pub fn set_model(&self, _model: Arc<BearingModel>, _sensor: Sensor) {}
}
