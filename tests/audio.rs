//! The sound of the bearing: `ballpass audio` writes a WAV of the requested rate
//! and length whose spectrum peaks at the BPF, a run-up's BPF rises, and a faulty bearing knocks
//! (its sound is impulsive where the healthy one's is a hum).

use std::path::Path;
use std::process::Command;

use ballpass::analysis::spectrum::{SpectrumAnalyzer, Window};

fn ballpass(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_ballpass"))
        .args(args)
        .output()
        .expect("run ballpass");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The WAV's samples (±1 full scale) and rate, through ballpass's reader.
fn read(path: &Path) -> (Vec<f64>, f64) {
    let r = ballpass::measured::read(path, None, None, None).expect("a WAV");
    let spec = hound::WavReader::open(path).unwrap().spec();
    assert_eq!(spec.bits_per_sample, 16);
    assert_eq!(spec.channels, 1);
    (r.samples, r.fs_hz.unwrap())
}

/// The strongest line of `x` between 5 Hz and `max_hz` (Hann), and the bin width.
fn peak(x: &[f64], fs: f64, max_hz: f64) -> (f64, f64) {
    let s =
        SpectrumAnalyzer::new().amplitude_spectrum(x, 1.0 / fs, Window::Hann, true, Some(max_hz));
    (s.peak_in(5.0, max_hz).unwrap().0, s.resolution_hz())
}

fn kurtosis(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / n;
    x.iter().map(|a| (a - m).powi(4)).sum::<f64>() / n / (v * v)
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("ballpass-audio-{}-{name}", std::process::id()))
}

/// The default preset at 3050 rpm: 48 kHz, 2 s (96 000 samples), the spectrum's peak at the BPF
/// (212.51 Hz) within one bin (0.5 Hz), the peak 1 dB under full scale.
#[test]
fn hum_at_3050_rpm_peaks_at_the_bpf() {
    let out = tmp("hum.wav");
    ballpass(&[
        "audio",
        "--rpm",
        "3050",
        "--duration",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (x, fs) = read(&out);
    let _ = std::fs::remove_file(&out);
    assert_eq!(fs, 48_000.0);
    assert_eq!(x.len(), 96_000);
    let (f, bin) = peak(&x, fs, 2000.0);
    assert!((f - 212.514).abs() <= bin, "peak at {f} Hz");
    let top = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        (top - 10f64.powf(-1.0 / 20.0)).abs() < 1e-3,
        "peak level {top}"
    );
    // A hum: a sine's kurtosis is 1.5.
    assert!(
        (kurtosis(&x) - 1.5).abs() < 0.2,
        "kurtosis {}",
        kurtosis(&x)
    );
}

/// A run-up 500 → 5000 rpm in 6 s (displacement, where the BPF line dominates): the strongest
/// line of the first second lies at the BPF of 500–1250 rpm (35–87 Hz), of the last second at
/// that of 4250–5000 rpm (296–348 Hz).
#[test]
fn runup_has_a_rising_bpf() {
    let out = tmp("runup.wav");
    ballpass(&[
        "audio",
        "--from",
        "500",
        "--to",
        "5000",
        "--duration",
        "6",
        "--signal",
        "displacement",
        "--rate",
        "24000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (x, fs) = read(&out);
    let _ = std::fs::remove_file(&out);
    assert_eq!(x.len(), 144_000);
    let sec = fs as usize;
    let (f_first, _) = peak(&x[..sec], fs, 1000.0);
    let (f_last, _) = peak(&x[x.len() - sec..], fs, 1000.0);
    assert!(
        (30.0..=92.0).contains(&f_first),
        "first second {f_first} Hz"
    );
    assert!((290.0..=353.0).contains(&f_last), "last second {f_last} Hz");
}

/// The inner-race fault knocks: its sound's kurtosis is far above the healthy hum's (over 5:
/// impacts; the healthy one is 1.5, a sine).
#[test]
fn a_faulty_bearing_knocks() {
    let out = tmp("inner.wav");
    ballpass(&[
        "--preset",
        "6203-inner-race-fault",
        "audio",
        "--rpm",
        "3050",
        "--duration",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (x, _) = read(&out);
    let _ = std::fs::remove_file(&out);
    assert!(kurtosis(&x) > 5.0, "kurtosis {}", kurtosis(&x));
}

/// The "listen" toggle without a sound card (`tests/support/alsa-none.conf`: no PCM at all,
/// set before anything in this process opens ALSA): it says so in the app's error line, switches
/// itself off and the app goes on — no panic, no frozen frame. (With one: `tests/app.rs`.)
#[test]
fn listen_without_a_sound_card_says_why() {
    use ballpass::app::controller::Controller;
    use ballpass::ui::UiState;
    let conf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/support/alsa-none.conf");
    // SAFETY: no other test of this binary reads the environment or opens ALSA.
    unsafe { std::env::set_var("ALSA_CONFIG_PATH", &conf) };
    let mut c = Controller::new(UiState::default(), false);
    c.state.listen = true;
    let t0 = std::time::Instant::now();
    c.tick(0.01);
    assert!(
        t0.elapsed() < std::time::Duration::from_secs(2),
        "the toggle blocks"
    );
    assert!(!c.listening(), "playing with no PCM configured");
    let e = c.error().unwrap_or_default().to_string();
    assert!(e.contains("audio"), "{e}");
    assert!(!c.state.listen, "the toggle switched itself off");
    c.tick(0.01);
}
