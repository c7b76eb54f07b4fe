//! The shared CWRU records read by `ballpass_core::measured`: each record's
//! drive-end channel has the sample count of the data set's README, its first and last samples
//! and RMS as an independent reader (Python's `struct`, reading the element tags by hand) gave
//! them, and its speed from the file's RPM variable; a channel a record lacks is an error that
//! lists what the file has.
//!
//! The records are read from `../shared/data/cwru/` beside the repository (or
//! `$BALLPASS_CWRU_DIR`), never copied into it; where they are absent the test says so and
//! checks nothing.

use std::path::PathBuf;

use ballpass_core::measured;

#[path = "../../../tests/support/cwru.rs"]
mod cwru;

fn dir() -> Option<PathBuf> {
    cwru::records()
}

/// A record as published: (file, channel variable, samples, first, last, RMS, rpm, has a base
/// channel).
type Published = (&'static str, &'static str, usize, f64, f64, f64, f64, bool);

const RECORDS: [Published; 4] = [
    (
        "normal_0_97.mat",
        "X097_DE_time",
        243_938,
        0.05319692307692307,
        0.04693846153846153,
        0.073764,
        1796.0,
        false,
    ),
    (
        "12k_Drive_End_IR007_0_105.mat",
        "X105_DE_time",
        121_265,
        -0.08300435129740519,
        0.26736822355289425,
        0.291526,
        1797.0,
        true,
    ),
    (
        "12k_Drive_End_B007_0_118.mat",
        "X118_DE_time",
        122_571,
        -0.0027613972055888225,
        0.021116566866267464,
        0.139234,
        1796.0,
        true,
    ),
    (
        "12k_Drive_End_OR007@6_0_130.mat",
        "X130_DE_time",
        121_991,
        0.008527844311377245,
        -0.10274021956087824,
        0.669506,
        1796.0,
        true,
    ),
];

#[test]
fn the_cwru_records_read_as_published() {
    let Some(d) = dir() else { return };
    for (file, var, n, first, last, rms, rpm, has_ba) in RECORDS {
        let r = measured::read(&d.join(file), None, Some(12_000.0), None).expect(file);
        assert_eq!(r.channel, var, "{file}");
        assert_eq!(r.samples.len(), n, "{file}");
        // Bit-exact: both readers decode the same little-endian doubles.
        assert_eq!(r.samples[0], first, "{file}");
        assert_eq!(r.samples[n - 1], last, "{file}");
        let got = (r.samples.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        // The reference is printed to 6 decimals.
        assert!((got - rms).abs() < 1e-6, "{file}: RMS {got} against {rms}");
        assert_eq!(r.rpm, Some(rpm), "{file}");
        assert_eq!(r.fs_hz, Some(12_000.0));
        let fe = measured::read(&d.join(file), Some("FE"), None, None).expect("FE");
        assert!(fe.channel.ends_with("_FE_time") && fe.samples.len() == n);
        let ba = measured::read(&d.join(file), Some("BA"), None, None);
        match (has_ba, ba) {
            (true, Ok(b)) => assert_eq!(b.samples.len(), n),
            (false, Err(e)) => {
                let m = e.to_string();
                assert!(
                    m.contains(file) && m.contains("no channel BA") && m.contains("X097_FE_time"),
                    "{m}"
                );
            }
            (want, got) => panic!("{file}: base channel expected {want}, got {got:?}"),
        }
    }
}

#[test]
fn a_speed_and_a_rate_given_override_the_file() {
    let Some(d) = dir() else { return };
    let r = measured::read(
        &d.join("normal_0_97.mat"),
        Some("DE"),
        Some(48_000.0),
        Some(1750.0),
    )
    .expect("read");
    assert_eq!((r.fs_hz, r.rpm), (Some(48_000.0), Some(1750.0)));
    let e = measured::read(&d.join("normal_0_97.mat"), None, Some(-1.0), None).unwrap_err();
    assert!(e.to_string().contains("sampling rate"), "{e}");
}

#[test]
fn a_missing_file_is_named() {
    let e = measured::read(std::path::Path::new("/nonexistent/x.mat"), None, None, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/x.mat"), "{e}");
}
