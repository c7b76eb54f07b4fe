//! The CLI's `--json` answers do not drift: each case below runs the binary and compares its JSON
//! with the answer recorded in `tests/golden/NAME.json`, every number within 1e-9 relative (and
//! 1e-300 absolute, for zeros), every string, boolean, key and array length exactly.
//!
//! Why 1e-9: the model is deterministic (fixed-step RK4, a fixed seed for noise, chunked
//! parallel work merged in a fixed order), so a refactoring that keeps the arithmetic gives the
//! same bits; 1e-9 leaves room only for a reordering of a few floating-point sums, which changes
//! the last bits, not for a changed formula, which changes the sixth digit or earlier.
//!
//! `UPDATE_GOLDEN=1 cargo test --release --test golden` rewrites the files: do it only for a change
//! that is meant to change the numbers, and say why in the commit.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

const REL_TOL: f64 = 1e-9;
const ABS_TOL: f64 = 1e-300;

/// Keys that measure the run, not the model (wall-clock time): left out of the files and of the
/// comparison.
const TIMING_KEYS: &[&str] = &["elapsed_s"];

/// The answer without what depends on the run rather than the model: its timing keys, at any
/// depth, and the folder of the CWRU records in any text (written as `$CWRU`).
fn normalised(v: Value, cwru_dir: &str) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(k, _)| !TIMING_KEYS.contains(&k.as_str()))
                .map(|(k, v)| (k, normalised(v, cwru_dir)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(|v| normalised(v, cwru_dir)).collect()),
        Value::String(t) => Value::String(t.replace(cwru_dir, "$CWRU")),
        v => v,
    }
}

#[path = "support/cwru.rs"]
mod cwru;

/// Every case: a name (the golden file's) and the arguments after `ballpass`.
fn cases() -> Vec<(&'static str, Vec<String>)> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let mut out = vec![
        ("kinematics", s(&["kinematics", "--rpm", "1800", "--json"])),
        ("contact", s(&["contact", "--load-n", "50", "--json"])),
        ("modal", s(&["modal", "--json"])),
        (
            "modal_heavy_load_jackson_green",
            s(&["--preset", "6203-heavy-load", "modal", "--json"]),
        ),
        (
            "spectrum",
            s(&[
                "spectrum", "--rpm", "3050", "--settle", "0.2", "--record", "0.2", "--json",
            ]),
        ),
        (
            "spectrum_envelope",
            s(&[
                "--preset",
                "6203-outer-race-fault",
                "spectrum",
                "--rpm",
                "1800",
                "--settle",
                "0.2",
                "--record",
                "0.2",
                "--envelope",
                "--json",
            ]),
        ),
        (
            "spectrum_heavy_load_kogut_etsion",
            s(&[
                "--preset",
                "6203-heavy-load",
                "--set",
                "contact.model=kogut-etsion",
                "spectrum",
                "--rpm",
                "2500",
                "--settle",
                "0.1",
                "--record",
                "0.2",
                "--json",
            ]),
        ),
        (
            "sweep_inner_fault",
            s(&[
                "--preset",
                "6203-inner-race-fault",
                "sweep",
                "--from",
                "1000",
                "--to",
                "3000",
                "--step",
                "1000",
                "--settle",
                "0.1",
                "--record",
                "0.2",
                "--json",
            ]),
        ),
        (
            "runup",
            s(&[
                "runup",
                "--from",
                "2000",
                "--to",
                "3500",
                "--duration",
                "1",
                "--json",
            ]),
        ),
        (
            "sweep_up",
            s(&[
                "sweep", "--from", "2800", "--to", "3200", "--step", "100", "--settle", "0.1",
                "--record", "0.1", "--json",
            ]),
        ),
        (
            "sweep_down",
            s(&[
                "sweep",
                "--from",
                "2800",
                "--to",
                "3200",
                "--step",
                "100",
                "--settle",
                "0.1",
                "--record",
                "0.1",
                "--direction",
                "down",
                "--json",
            ]),
        ),
        (
            "poincare",
            s(&["poincare", "--rpm", "3000", "--periods", "40", "--json"]),
        ),
        ("orbit", s(&["orbit", "--rpm", "3050", "--json"])),
        (
            "continuation",
            s(&[
                "continuation",
                "--from",
                "2900",
                "--to",
                "3100",
                "--max-points",
                "12",
                "--json",
            ]),
        ),
        (
            "bifurcation",
            s(&[
                "bifurcation",
                "--from",
                "2900",
                "--to",
                "3100",
                "--steps",
                "3",
                "--periods",
                "16",
                "--json",
            ]),
        ),
        (
            "map",
            s(&[
                "map",
                "--x",
                "operation.shaft_speed_rpm",
                "--from",
                "2900",
                "--to",
                "3100",
                "--y",
                "shaft.load_x_n",
                "--from",
                "0",
                "--to",
                "20",
                "--nx",
                "2",
                "--ny",
                "2",
                "--settle",
                "0.1",
                "--record",
                "0.1",
                "--json",
            ]),
        ),
        (
            "diagnose_simulated",
            s(&[
                "--preset",
                "6205-2rs-steel",
                "diagnose",
                "--rpm",
                "1797",
                "--record",
                "1",
                "--json",
            ]),
        ),
    ];
    if let Some(p) = cwru::record("12k_Drive_End_IR007_0_105.mat") {
        out.push((
            "diagnose_measured",
            vec![
                "diagnose".into(),
                "--measured".into(),
                p.display().to_string(),
                "--fs".into(),
                "12000".into(),
                "--json".into(),
            ],
        ));
    }
    out
}

/// Where `a` (the run) and `b` (the recorded answer) differ, as paths with what differs.
fn diff(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let tol = REL_TOL * x.abs().max(y.abs()) + ABS_TOL;
            if (x - y).abs() > tol || x.is_nan() || y.is_nan() {
                out.push(format!("{path}: {x:e} against {y:e}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                out.push(format!("{path}: {} values against {}", x.len(), y.len()));
                return;
            }
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                diff(&format!("{path}[{i}]"), p, q, out);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            for (k, p) in x {
                match y.get(k) {
                    Some(q) => diff(&format!("{path}.{k}"), p, q, out),
                    None => out.push(format!("{path}.{k}: new key")),
                }
            }
            for k in y.keys().filter(|k| !x.contains_key(*k)) {
                out.push(format!("{path}.{k}: key missing"));
            }
        }
        _ if a == b => {}
        _ => out.push(format!("{path}: {a} against {b}")),
    }
}

#[test]
fn cli_json_answers_match_the_recorded_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    for (name, args) in cases() {
        let out = Command::new(env!("CARGO_BIN_EXE_ballpass"))
            .args(&args)
            .output()
            .expect("run ballpass");
        assert!(
            out.status.success(),
            "{name}: exit {:?}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        let got: Value = serde_json::from_slice(&out.stdout)
            .map(|v| normalised(v, &cwru::dir().display().to_string()))
            .unwrap_or_else(|e| panic!("{name}: not JSON ({e})"));
        let file = dir.join(format!("{name}.json"));
        if update {
            std::fs::create_dir_all(&dir).expect("golden dir");
            let text = serde_json::to_string_pretty(&got).expect("json");
            std::fs::write(&file, text + "\n").expect("write golden");
            continue;
        }
        let text = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{}: {e} (UPDATE_GOLDEN=1 records it)", file.display()));
        let want: Value = serde_json::from_str(&text).expect("golden JSON");
        let mut d = Vec::new();
        diff(name, &got, &want, &mut d);
        if !d.is_empty() {
            d.truncate(20);
            failures.push(d.join("\n"));
        }
    }
    assert!(
        failures.is_empty(),
        "answers differ from tests/golden:\n{}",
        failures.join("\n")
    );
}

/// The comparison itself fails on a changed number, a missing key and a changed length: a golden
/// test that could not fail would be worthless.
#[test]
fn the_comparison_sees_a_change() {
    let a: Value = serde_json::json!({"f_hz": 212.4, "v": [1.0, 2.0], "k": "x"});
    let mut d = Vec::new();
    diff("a", &a, &a.clone(), &mut d);
    assert!(d.is_empty(), "{d:?}");
    for b in [
        serde_json::json!({"f_hz": 212.4 * (1.0 + 1e-8), "v": [1.0, 2.0], "k": "x"}),
        serde_json::json!({"f_hz": 212.4, "v": [1.0], "k": "x"}),
        serde_json::json!({"f_hz": 212.4, "v": [1.0, 2.0]}),
        serde_json::json!({"f_hz": 212.4, "v": [1.0, 2.0], "k": "y"}),
    ] {
        let mut d = Vec::new();
        diff("a", &a, &b, &mut d);
        assert!(!d.is_empty(), "{b} not told apart from {a}");
    }
    let mut d = Vec::new();
    diff(
        "a",
        &serde_json::json!({"f_hz": 212.4 * (1.0 + 1e-11)}),
        &serde_json::json!({"f_hz": 212.4}),
        &mut d,
    );
    assert!(d.is_empty(), "within tolerance: {d:?}");
}
