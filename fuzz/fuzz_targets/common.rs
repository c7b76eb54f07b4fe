//! The fuzz targets' checks, shared with the regression tests (`crates/ballpass-core/tests/fuzz_regressions.rs`
//! replays every input a fuzz run found through the same functions): what every message and
//! every refusal must satisfy (messages a person understands, and validation is
//! closed).

#![allow(dead_code)]

use ballpass::scenario::{DEFAULT_PRESET, Scenario, ScenarioError, ScenarioFile, params};

/// Any text as a scenario file: parsed, read into the file form and its fields validated. No
/// panic; every error's message is plain; a file whose fields validate survives the app's Save
/// (written and read back, it is the same file and still valid).
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = match ScenarioFile::from_toml_str(text, "fuzz.toml", &[]) {
        Ok(f) => f,
        Err(e) => {
            check_message(&e);
            return;
        }
    };
    match Scenario::check_fields(&file, "fuzz.toml") {
        Err(e) => check_refusal_names_keys(&e),
        Ok(_) => {
            let saved = file.to_toml_string().expect("a valid file serialises");
            let back = ScenarioFile::from_toml_str(&saved, "saved.toml", &[])
                .expect("the saved file parses");
            assert_eq!(back, file, "Save changed the file:\n{saved}");
            Scenario::check_fields(&back, "saved.toml").expect("the saved file validates");
        }
    }
}

/// Any `--set` arguments (one per line, at most 8) on the default preset: applied, read into
/// the file form and validated. No panic; every error's message is plain; an override that is
/// accepted sets what it names (a numeric key reads back as the number given).
pub fn set_overrides(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let overrides: Vec<String> = text.lines().take(8).map(str::to_string).collect();
    let file = match ScenarioFile::from_preset(DEFAULT_PRESET, &overrides) {
        Ok(f) => f,
        Err(e) => {
            check_message(&e);
            return;
        }
    };
    // The last override of each numeric scenario key is what the file holds.
    for p in params::SCENARIO {
        let Some(last) = overrides.iter().rev().find_map(|o| {
            let (k, v) = o.split_once('=')?;
            (k.trim() == p.key).then(|| v.trim().to_string())
        }) else {
            continue;
        };
        if let (Ok(given), Some(held)) = (last.parse::<f64>(), (p.get)(&file))
            && given.is_finite()
            && !last.contains(['_', 'x', 'o', 'b'])
        {
            assert!(
                held == given || (held - given).abs() <= 1e-12 * given.abs(),
                "--set {}={last}: the file holds {held}",
                p.key
            );
        }
    }
    if let Err(e) = Scenario::check_fields(&file, "fuzz") {
        check_refusal_names_keys(&e);
    }
}

/// Words that only a Rust programmer reads: no message may contain them.
const RUST_WORDS: &[&str] = &[
    "f64",
    "f32",
    "i64",
    "u64",
    "usize",
    "isize",
    "i32",
    "u32",
    "struct ",
    "enum ",
    "Option<",
    "Vec<",
    "String",
    "(os error",
    "unwrap",
    "panicked",
];

/// The message of `e` names no Rust types and repeats no OS error; the user's own text (the
/// keys and values they typed) is theirs and left out.
pub fn check_message(e: &ScenarioError) {
    match e {
        ScenarioError::Invalid { violations, .. } => {
            for v in violations {
                let mut m = v.message.clone();
                // serde's "unknown field `X`, expected …" and "invalid type: string "X",
                // expected …": X is the user's, quotes, escapes and all.
                for q in ['`', '"'] {
                    if let (Some(a), Some(b)) = (m.find(q), m.rfind(&format!("{q}, expected")))
                        && a < b
                    {
                        m.replace_range(a..=b, "");
                    }
                }
                let mut own: Vec<&str> = v.key.split('.').chain([v.value.as_str()]).collect();
                own.sort_by_key(|s| std::cmp::Reverse(s.len()));
                for o in own.into_iter().filter(|s| !s.is_empty()) {
                    m = m.replace(o, "");
                }
                check_text(&m);
            }
        }
        ScenarioError::Syntax { message, .. } => check_text(message),
        ScenarioError::Override { key, message } => {
            let mut m = message.clone();
            // Longest first: removing `0` first would break a longer segment that holds it.
            let mut own: Vec<&str> = key.split('.').filter(|s| !s.is_empty()).collect();
            own.sort_by_key(|s| std::cmp::Reverse(s.len()));
            for o in own {
                m = m.replace(o, "");
            }
            check_text(&m)
        }
        other => check_text(&other.to_string()),
    }
}

/// A message names no Rust types.
pub fn check_text(text: &str) {
    assert!(!text.trim().is_empty(), "an empty message");
    // The user's own text is theirs: the TOML parser's quoted source lines (`6 | …`) and
    // anything in quotes or backticks are left out of the check.
    let ours: String = text
        .lines()
        .filter(|l| {
            let t = l
                .trim_start()
                .trim_start_matches(|c: char| c.is_ascii_digit());
            !t.trim_start().starts_with('|')
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut outside = String::new();
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for c in ours.chars() {
        match quote {
            // serde prints strings with Rust's escapes: \" inside "…" does not end it.
            Some('"') if escaped => escaped = false,
            Some('"') if c == '\\' => escaped = true,
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '`' || c == '"' => quote = Some(c),
            None => outside.push(c),
        }
    }
    for w in RUST_WORDS {
        assert!(
            !outside.contains(w),
            "a message with the Rust word {w:?}: {text}"
        );
    }
}

/// Keys of the scenario format, as a refusal names them.
const KEY_PREFIXES: &[&str] = &[
    "geometry.",
    "materials.",
    "shaft.",
    "operation.",
    "solver.",
    "defect.",
    "contact.",
    "signal.",
];

/// A refusal of a well-formed scenario (every key known, every type right) names, in each of
/// its violations, a key of the scenario.
pub fn check_refusal_names_keys(e: &ScenarioError) {
    check_message(e);
    match e {
        ScenarioError::Invalid { violations, .. } => {
            assert!(!violations.is_empty(), "a refusal with no violation: {e}");
            for v in violations {
                assert!(
                    KEY_PREFIXES.iter().any(|k| v.key.starts_with(k)),
                    "a refusal that names no key: {v}"
                );
            }
        }
        other => panic!("not a validation refusal: {other}"),
    }
}
