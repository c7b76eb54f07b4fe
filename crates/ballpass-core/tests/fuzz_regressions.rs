//! Every input a fuzz run found (fuzz/run.sh) replayed through the fuzz targets' own
//! checks: `tests/fuzz/scenario_toml/*` as scenario files, `tests/fuzz/set_overrides/*` as
//! `--set` lines. Each was a failure when found; what it found is named in its file name:
//! - `u64-too-large.toml`: a whole number past 2^64 got TOML's "u64 value was too large" (now a
//!   plain message with the limit);
//! - the others caught the checks themselves taking the user's own text (keys with backticks,
//!   quoted values with escapes, keys made of digits) for ballpass's words; kept so that the
//!   checks stay right.

// The fuzz targets name the core `ballpass` (fuzz/Cargo.toml); so does this test.
extern crate ballpass_core as ballpass;

#[path = "../../../fuzz/fuzz_targets/common.rs"]
mod common;

fn replay(folder: &str, run: fn(&[u8])) -> usize {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz")
        .join(folder);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("regression folder") {
        let path = entry.expect("entry").path();
        let data = std::fs::read(&path).expect("input");
        eprintln!("{}", path.display());
        run(&data);
        n += 1;
    }
    n
}

#[test]
fn scenario_files_found_by_fuzzing() {
    assert!(replay("scenario_toml", common::scenario_toml) >= 3);
}

#[test]
fn set_lines_found_by_fuzzing() {
    assert!(replay("set_overrides", common::set_overrides) >= 4);
}

/// The finding itself, spelled out: the message says what to do, in words a user reads.
#[test]
fn a_huge_whole_number_is_answered_plainly() {
    let e = ballpass::scenario::ScenarioFile::from_toml_str(
        "[shaft]\nload_y_n = 15101912594050682423\n",
        "big.toml",
        &[],
    )
    .expect_err("too large");
    let m = e.to_string();
    assert!(!m.contains("u64"), "{m}");
    assert!(
        m.contains("9223372036854775807") && m.contains("1.5e19"),
        "{m}"
    );
}
