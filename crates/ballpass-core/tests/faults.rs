//! Faulty bearings and elasto-plastic contact in the dynamics.
//!
//! Envelope analysis of the acceleration (band 2–10 kHz, Hilbert envelope, spectrum) at
//! 3050 rpm, 2 s records (0.5 Hz bins): each fault's characteristic line is found within one
//! bin of its kinematic frequency, stands far above the envelope spectrum's median, and is
//! absent (at least 20× weaker) in the healthy bearing's envelope spectrum.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use ballpass_core::analysis::envelope::envelope_spectrum;
use ballpass_core::analysis::runup::{RunupConfig, run_runup};
use ballpass_core::analysis::spectrum::Spectrum;
use ballpass_core::analysis::sweep::{SweepConfig, run_sweep};
use ballpass_core::analysis::{RecordSpec, steady_record};
use ballpass_core::physics::BearingModel;
use ballpass_core::physics::kinematics::CharacteristicFrequencies;
use ballpass_core::physics::modal::analyse_at;
use ballpass_core::scenario::Scenario;

const RPM: f64 = 3050.0;

fn envelope_of(preset: &str, sets: &[&str]) -> (Spectrum, CharacteristicFrequencies) {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scenario::from_preset(preset, &o).expect("preset");
    let m = Arc::new(BearingModel::new(&s.assembly).expect("model"));
    let rec =
        steady_record(&m, RPM, 0.5, 2.0, RecordSpec::acceleration(10_000.0), None).expect("record");
    let a = &rec.ax_m_s2;
    let env = envelope_spectrum(a, rec.dt_s, 2000.0, 10_000.0, 800.0);
    (env, m.kinematics.frequencies(RPM, 0.0))
}

/// The largest bin within one bin of `f`: (frequency, amplitude).
fn line_near(s: &Spectrum, f: f64) -> (f64, f64) {
    let df = s.resolution_hz();
    s.freq_hz
        .iter()
        .zip(&s.amplitude)
        .filter(|(x, _)| (**x - f).abs() <= df)
        .map(|(x, a)| (*x, *a))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("bins near f")
}

fn median(s: &Spectrum) -> f64 {
    let mut v: Vec<f64> = s.amplitude.iter().skip(4).copied().collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// A line at `f` in `faulty`: a local peak within one bin, 10× above the median, 20× above the
/// healthy bearing at the same frequency.
fn assert_line(name: &str, faulty: &Spectrum, healthy: &Spectrum, f: f64) {
    let (fx, a) = line_near(faulty, f);
    let i = faulty.freq_hz.iter().position(|x| *x == fx).expect("bin");
    assert!(
        a >= faulty.amplitude[i - 1] && a >= faulty.amplitude[i + 1],
        "{name}: no local peak near {f:.2} Hz"
    );
    assert!(
        (fx - f).abs() <= faulty.resolution_hz(),
        "{name}: line at {fx} Hz, expected {f:.2}"
    );
    let floor = median(faulty);
    assert!(
        a > 10.0 * floor,
        "{name} at {f:.2} Hz: {a:e} vs median {floor:e}"
    );
    let (_, h) = line_near(healthy, f);
    assert!(
        a > 20.0 * h,
        "{name} at {f:.2} Hz: faulty {a:e}, healthy {h:e}"
    );
}

#[test]
fn inner_race_defect_shows_bpfi_with_shaft_sidebands() {
    let (healthy, f) = envelope_of("6203-polymer-hybrid", &[]);
    let (faulty, _) = envelope_of("6203-inner-race-fault", &[]);
    assert_line("BPFI", &faulty, &healthy, f.bpfi_hz);
    assert_line("BPFI - f_s", &faulty, &healthy, f.bpfi_hz - f.shaft_hz);
    assert_line("BPFI + f_s", &faulty, &healthy, f.bpfi_hz + f.shaft_hz);
}

#[test]
fn outer_race_defect_raises_the_bpfo_harmonics() {
    let (healthy, f) = envelope_of("6203-polymer-hybrid", &[]);
    let (faulty, _) = envelope_of("6203-outer-race-fault", &[]);
    for k in 1..=3 {
        assert_line(
            &format!("{k}×BPFO"),
            &faulty,
            &healthy,
            k as f64 * f.bpfo_hz,
        );
    }
}

#[test]
fn ball_defect_shows_twice_bsf_with_cage_sidebands() {
    let (healthy, f) = envelope_of("6203-polymer-hybrid", &[]);
    let (faulty, _) = envelope_of("6203-ball-fault", &[]);
    assert_line("2·BSF", &faulty, &healthy, 2.0 * f.bsf_hz);
    assert_line("2·BSF - FTF", &faulty, &healthy, 2.0 * f.bsf_hz - f.ftf_hz);
    assert_line("2·BSF + FTF", &faulty, &healthy, 2.0 * f.bsf_hz + f.ftf_hz);
}

/// Under 100 N the most loaded balls pass Jackson–Green's elastic limit (δ/δc ≈ 2.8 > 1.9):
/// their elasto-plastic contacts are softer than Hertz's, so the static deflection is larger
/// and the natural frequency lower; in the elastic range the laws coincide exactly.
#[test]
fn elasto_plastic_laws_soften_the_loaded_contacts() {
    let modal = |sets: &[&str]| {
        let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_preset("6203-polymer-hybrid", &o).expect("preset");
        analyse_at(&BearingModel::new(&s.assembly).expect("model"), 0.0).expect("modal")
    };
    let hertz = modal(&["shaft.load_x_n=100"]);
    let jg = modal(&["shaft.load_x_n=100", "contact.model=jackson-green"]);
    let ke = modal(&["shaft.load_x_n=100", "contact.model=kogut-etsion"]);
    assert!(jg.static_deflection_m.x > hertz.static_deflection_m.x);
    assert!(jg.natural_frequencies_hz.x < hertz.natural_frequencies_hz.x);
    assert!(ke.natural_frequencies_hz.x < hertz.natural_frequencies_hz.x);
    let b = jg.most_loaded_ball.expect("ball");
    assert!(b.ratio > 1.9, "most loaded ball δ/δc = {}", b.ratio);
    // Gravity alone keeps every ball elastic: the three laws give the same frequencies.
    let h0 = modal(&[]).natural_frequencies_hz;
    let j0 = modal(&["contact.model=jackson-green"]).natural_frequencies_hz;
    assert!((h0.x - j0.x).abs() < 1e-9 && (h0.y - j0.y).abs() < 1e-9);
}

/// The run-up's ridge of maximum x amplitude at the BPF lies at the stepped sweep's x
/// resonance within the ramp's resolution: 2600 → 3500 rpm in 6 s (150 rpm/s) with 0.1 s frames
/// half overlapped is 7.5 rpm between frames; the sweep's grid is 10 rpm; and the build-up time
/// of the resonance, about 2/(ζω) = 0.16 s, delays the ridge by up to 25 rpm. So: within
/// 10 + 7.5 + 25 ≈ 45 rpm.
#[test]
fn run_up_ridge_matches_the_stepped_resonance() {
    let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("preset");
    let m = Arc::new(BearingModel::new(&s.assembly).expect("model"));
    let cfg = RunupConfig {
        from_rpm: 2600.0,
        to_rpm: 3500.0,
        duration_s: 6.0,
        settle_s: 0.5,
        frame_s: 0.1,
        max_freq_hz: 1000.0,
    };
    let r = run_runup(&m, &cfg, None).expect("run-up");
    let sweep = run_sweep(
        &m,
        &SweepConfig {
            speeds_rpm: SweepConfig::speeds(2900.0, 3200.0, 10.0).expect("speeds"),
            settle_s: 0.5,
            record_s: 1.0,
            max_freq_hz: 1000.0,
            threads: 2,
        },
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .expect("sweep");
    let d = r.ridge_rpm.x - sweep.resonance_rpm.x;
    assert!(
        d.abs() <= 10.0 + r.resolution_rpm + 25.0,
        "run-up ridge {} rpm, stepped resonance {} rpm (resolution {} rpm)",
        r.ridge_rpm.x,
        sweep.resonance_rpm.x,
        r.resolution_rpm
    );
}

/// The CWRU bearings' fault frequencies as the data centre publishes them (multiples of the
/// shaft speed): 6205-2RS JEM (drive end) BPFI 5.4152, BPFO 3.5848, FTF 0.39828, rolling
/// element (2·BSF) 4.7135; 6203-2RS JEM (fan end) 4.9469, 3.0530, 0.3817, 3.9874. The presets'
/// kinematics give them within 5·10⁻⁴ (the published ratios come from four-figure inch
/// dimensions; measured: at most 3.4·10⁻⁴, the fan end's 2·BSF).
#[test]
fn cwru_presets_give_the_published_fault_frequencies() {
    for (preset, [bpfi, bpfo, ftf, two_bsf]) in [
        ("6205-2rs-steel", [5.4152, 3.5848, 0.39828, 4.7135]),
        ("6203-2rs-steel", [4.9469, 3.0530, 0.3817, 3.9874]),
    ] {
        let s = Scenario::from_preset(preset, &[]).expect("preset");
        let k = ballpass_core::physics::kinematics::Kinematics::new(&s.assembly.geometry);
        let f = k.frequencies(60.0, 0.0); // 1 Hz shaft: the ratios themselves
        for (name, got, published) in [
            ("BPFI", f.bpfi_hz, bpfi),
            ("BPFO", f.bpfo_hz, bpfo),
            ("FTF", f.ftf_hz, ftf),
            ("2·BSF", 2.0 * f.bsf_hz, two_bsf),
        ] {
            assert!(
                (got - published).abs() < 5e-4,
                "{preset} {name}: {got} against the published {published}"
            );
        }
    }
}
