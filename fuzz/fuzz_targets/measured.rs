//! Any bytes as a measured record (a MAT-file or WAV when they start like one, else CSV), with
//! each way of choosing a channel: no panic, and a record that is read has finite samples, at
//! least one of them.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for channel in [
        None,
        Some("DE"),
        Some("FE"),
        Some("BA"),
        Some("X1RPM"),
        Some("csv"),
        Some("1"),
        Some("bearing.gs"),
        Some("c{2}"),
        Some("data(:,2)"),
        Some("data(1,:)"),
    ] {
        if let Ok(r) = ballpass::measured::parse(data, channel) {
            assert!(!r.samples.is_empty());
            assert!(r.samples.iter().all(|v| v.is_finite()), "non-finite sample accepted");
        }
    }
});
