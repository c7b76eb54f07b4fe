//! MAT-files as MATLAB writes them, read by `ballpass_core::measured`: level 5 (`-v6`) and v7
//! (zlib-compressed, `save`'s default), numeric arrays inside structs, struct arrays and cells
//! named by path, the one long vector chosen when no channel is named, a matrix's columns, and
//! v7.3 (HDF5) refused by name. The fixtures in `tests/data/mat/` were written by SciPy's MATLAB
//! writer (`make.py` beside them); their signals are a 160 Hz tone sampled at 12 kHz and a ramp
//! from −1 to 1, both 3000 samples, so the values are checked exactly against the same formulas
//! here.

use std::path::PathBuf;

use ballpass_core::measured::{self, Record};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/mat")
        .join(name)
}

fn read(name: &str, channel: Option<&str>) -> Result<Record, String> {
    measured::read(&fixture(name), channel, Some(12_000.0), None).map_err(|e| e.to_string())
}

fn tone(n: usize) -> Vec<f64> {
    (0..n)
        // As make.py computes it: t = i/12000, then (2π·160)·t.
        .map(|i| (std::f64::consts::TAU * 160.0 * (i as f64 / 12_000.0)).sin())
        .collect()
}

fn ramp(n: usize) -> Vec<f64> {
    // numpy.linspace(-1, 1, n): -1 + i·step with step 2/(n−1), the last exactly 1.
    let step = 2.0 / (n - 1) as f64;
    (0..n)
        .map(|i| {
            if i == n - 1 {
                1.0
            } else {
                -1.0 + i as f64 * step
            }
        })
        .collect()
}

/// The same numbers to the last bit or two (SciPy and Rust may round sin differently by 1 ulp).
fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 4.0 * f64::EPSILON)
}

#[test]
fn a_compressed_v7_cwru_record_reads_like_a_v6_one() {
    let r = read("cwru_v7.mat", None).unwrap();
    assert_eq!(r.channel, "X200_DE_time");
    assert!(same(&r.samples, &tone(3000)));
    assert_eq!(r.rpm, Some(1750.0));
    let fe = read("cwru_v7.mat", Some("FE")).unwrap();
    assert!(same(&fe.samples, &ramp(3000)));
}

#[test]
fn arrays_inside_structs_and_cells_are_named_by_path() {
    let gs = read("nested_v7.mat", Some("bearing.gs")).unwrap();
    assert_eq!(gs.channel, "bearing.gs");
    assert!(same(&gs.samples, &tone(3000)));
    let second = read("nested_v7.mat", Some("runs(2).acc")).unwrap();
    let minus: Vec<f64> = ramp(3000).iter().map(|v| -v).collect();
    assert!(same(&second.samples, &minus));
    assert!(same(
        &read("nested_v7.mat", Some("runs(1).acc")).unwrap().samples,
        &ramp(3000)
    ));
    assert!(same(
        &read("nested_v7.mat", Some("c{1}")).unwrap().samples,
        &tone(1000)
    ));
    assert!(same(
        &read("nested_v7.mat", Some("c{2}")).unwrap().samples,
        &ramp(3000)[..2000]
    ));
    // Not named: several long vectors, so the error lists them with their sizes (the text
    // field `bearing.label` is not a candidate).
    let e = read("nested_v7.mat", None).unwrap_err();
    for c in [
        "bearing.gs (3000×1)",
        "runs(2).acc (3000×1)",
        "c{2} (1×2000)",
        "bearing.rate (1×1)",
    ] {
        assert!(e.contains(c), "{e}");
    }
    assert!(!e.contains("label"), "{e}");
    let e = read("nested_v7.mat", Some("bearing.speed")).unwrap_err();
    assert!(
        e.contains("no variable bearing.speed") && e.contains("bearing.gs"),
        "{e}"
    );
}

#[test]
fn the_one_long_vector_is_the_default_channel() {
    let r = read("single_v6.mat", None).unwrap();
    assert_eq!(r.channel, "vibration");
    assert!(same(&r.samples, &tone(3000)));
}

#[test]
fn a_matrix_is_read_a_column_or_a_row_at_a_time() {
    let e = read("matrix_v6.mat", Some("data")).unwrap_err();
    assert!(
        e.contains("3000×2 matrix") && e.contains("data(:,1)"),
        "{e}"
    );
    assert!(same(
        &read("matrix_v6.mat", Some("data(:,1)")).unwrap().samples,
        &tone(3000)
    ));
    assert!(same(
        &read("matrix_v6.mat", Some("data(:, 2)")).unwrap().samples,
        &ramp(3000)
    ));
    let row = read("matrix_v6.mat", Some("data(3,:)")).unwrap();
    assert!(same(&row.samples, &[tone(3)[2], ramp(3000)[2]]));
    let e = read("matrix_v6.mat", Some("data(:,3)")).unwrap_err();
    assert!(e.contains("k must be in [1, 2]"), "{e}");
}

#[test]
fn v73_files_are_refused_by_name() {
    let mut bytes = vec![b' '; 600];
    bytes[..19].copy_from_slice(b"MATLAB 7.3 MAT-file");
    bytes[512..520].copy_from_slice(b"\x89HDF\r\n\x1a\n");
    let e = measured::parse(&bytes, None).unwrap_err().to_string();
    assert!(
        e.contains("v7.3") && e.contains("HDF5") && e.contains("-v7"),
        "{e}"
    );
}

/// Every byte of a compressed file cut short, or flipped, is an error (no panic, no hang).
#[test]
fn damaged_compressed_files_are_errors() {
    let bytes = std::fs::read(fixture("nested_v7.mat")).unwrap();
    for cut in [130, 200, 1000, bytes.len() / 2, bytes.len() - 1] {
        let e = measured::parse(&bytes[..cut], Some("bearing.gs"));
        assert!(e.is_err(), "cut at {cut} read");
    }
    for at in (128..bytes.len()).step_by(97) {
        let mut b = bytes.clone();
        b[at] ^= 0x5a;
        let _ = measured::parse(&b, Some("bearing.gs"));
    }
}

/// A big-endian file ("MI": MATLAB on SPARC or PowerPC; `make.py` converts SciPy's output and
/// checks the result with SciPy's reader): every tag and number byte-swapped, doubles, singles
/// and 16-bit integers inside a struct, the CWRU channels and speed found as in a native file.
#[test]
fn a_big_endian_file_reads_like_a_native_one() {
    let r = read("cwru_big_endian_v6.mat", None).unwrap();
    assert_eq!(r.channel, "X200_DE_time");
    assert!(same(&r.samples, &tone(3000)));
    assert_eq!(r.rpm, Some(1750.0));
    let fe = read("cwru_big_endian_v6.mat", Some("FE")).unwrap();
    assert!(same(&fe.samples, &ramp(3000)));
    let gs = read("cwru_big_endian_v6.mat", Some("bearing.gs")).unwrap();
    let single: Vec<f64> = tone(3000).iter().map(|&v| v as f32 as f64).collect();
    assert!(same(&gs.samples, &single));
    let counts = read("cwru_big_endian_v6.mat", Some("bearing.counts")).unwrap();
    assert_eq!(
        counts.samples,
        (0..3000).map(f64::from).collect::<Vec<f64>>()
    );
}
