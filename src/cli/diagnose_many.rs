//! `ballpass diagnose --measured A B DIR…`: many records at once, diagnosed in parallel with the
//! same settings, one line a record; where the file names carry CWRU labels (`normal_…`, `…IR…`,
//! `…OR…`, `…B…`) a confusion table of label against verdict; `--json`: an array.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use super::args::{DiagnoseArgs, ScenarioArgs};
use super::diagnose::{checked, diagnosis_of, measured_source};
use super::{print_json, usage};
use crate::analysis::diagnose::{DiagnoseConfig, Diagnosis};
use crate::scenario::Scenario;

/// The fault a file's name says it holds, as the CWRU data names its records: `normal_0_97`
/// (none), `12k_Drive_End_IR007_0_105` (inner), `…_OR007@6_0_130` (outer), `…_B007_0_118`
/// (ball); None where the name carries no label.
pub(crate) fn cwru_label(path: &Path) -> Option<&'static str> {
    let stem = path.file_stem()?.to_str()?;
    if stem.to_ascii_lowercase().starts_with("normal") {
        return Some("none");
    }
    stem.split(['_', '-', ' ']).find_map(|part| {
        let digit_after = |prefix: &str| {
            part.strip_prefix(prefix)
                .and_then(|r| r.chars().next())
                .is_some_and(|c| c.is_ascii_digit())
        };
        if digit_after("IR") {
            Some("inner")
        } else if digit_after("OR") {
            Some("outer")
        } else if digit_after("B") {
            Some("ball")
        } else {
            None
        }
    })
}

/// The records of the arguments: files as given, folders as their `.mat`, `.wav` and `.csv`
/// files in name order.
fn records(args: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in args {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| anyhow::anyhow!("--measured {}: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.is_file()
                        && f.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                            ["mat", "wav", "csv"].contains(&e.to_ascii_lowercase().as_str())
                        })
                })
                .collect();
            files.sort();
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    if out.is_empty() {
        return usage("--measured: the folders given hold no .mat, .wav or .csv file");
    }
    Ok(out)
}

/// One record's outcome.
struct Outcome {
    path: PathBuf,
    label: Option<&'static str>,
    result: Result<(Diagnosis, super::diagnose::Source), String>,
}

pub(super) fn run(sargs: &ScenarioArgs, a: &DiagnoseArgs) -> Result<ExitCode> {
    let (s, cfg) = checked(sargs, a)?;
    let (s, cfg): (&Scenario, &DiagnoseConfig) = (&s, &cfg);
    if a.png.is_some() || a.out.is_some() {
        return usage("--png and --out are for one record; several were given");
    }
    let files = records(&a.measured)?;
    let threads = crate::analysis::sweep::default_threads().clamp(1, files.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let slots: Vec<std::sync::Mutex<Option<Outcome>>> =
        files.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(path) = files.get(k) else { break };
                    let result = measured_source(path, a.channel.as_deref(), a.fs, a.rpm, s)
                        .and_then(|src| Ok((diagnosis_of(s, &src, cfg)?, src)))
                        .map_err(|e| format!("{e:#}"));
                    if let Ok(mut slot) = slots[k].lock() {
                        *slot = Some(Outcome {
                            path: path.clone(),
                            label: cwru_label(path),
                            result,
                        });
                    }
                }
            });
        }
    });
    let outcomes: Vec<Outcome> = slots
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect();
    let failed = outcomes.iter().filter(|o| o.result.is_err()).count();
    if a.json {
        let mut all = Vec::new();
        for o in &outcomes {
            let mut v = match &o.result {
                Ok((d, src)) => crate::report::diagnosis(
                    d,
                    &crate::report::RecordLabel {
                        source: &src.label,
                        samples: src.samples.len(),
                        unit: &src.unit,
                        note: src.note.as_deref(),
                    },
                    &s.name,
                )?,
                Err(e) => json!({ "error": e }),
            };
            v["file"] = json!(o.path.display().to_string());
            v["label"] = json!(o.label);
            all.push(v);
        }
        print_json(&json!(all))?;
    } else {
        print_text(&outcomes, &s.name);
    }
    Ok(if failed > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}

const CLASSES: [&str; 4] = ["none", "inner", "outer", "ball"];

fn print_text(outcomes: &[Outcome], bearing: &str) {
    println!("{} records, bearing {bearing}:", outcomes.len());
    for o in outcomes {
        let name = o.path.display();
        match &o.result {
            Ok((d, _)) => {
                let also = if d.ambiguous_with.is_empty() {
                    String::new()
                } else {
                    format!(" (or {})", d.ambiguous_with.join(" or "))
                };
                let also = if d.fault().is_some() {
                    format!("{also}, confidence {:.1} dB", d.confidence_db)
                } else {
                    also
                };
                println!(
                    "  {name}: {}{also} — scores inner {:.1}, outer {:.1}, ball {:.1} dB; band \
                     {:.0}–{:.0} Hz; {:.0} rpm{}",
                    d.verdict,
                    d.scores.inner,
                    d.scores.outer,
                    d.scores.ball,
                    d.band.lo_hz,
                    d.band.hi_hz,
                    d.rpm,
                    o.label.map_or(String::new(), |l| format!("; label {l}"))
                );
            }
            Err(e) => println!("  {name}: error: {e}"),
        }
    }
    let labelled: Vec<(&str, &str)> = outcomes
        .iter()
        .filter_map(|o| {
            let l = o.label?;
            let v = match &o.result {
                Ok((d, _)) => d.verdict,
                Err(_) => "error",
            };
            Some((l, v))
        })
        .collect();
    if labelled.is_empty() {
        return;
    }
    println!("label \\ verdict   none  inner  outer   ball  error");
    for l in CLASSES {
        let row: Vec<usize> = CLASSES
            .iter()
            .chain(&["error"])
            .map(|v| labelled.iter().filter(|(a, b)| *a == l && b == v).count())
            .collect();
        if row.iter().sum::<usize>() == 0 {
            continue;
        }
        println!(
            "{l:<16} {:>5}  {:>5}  {:>5}  {:>5}  {:>5}",
            row[0], row[1], row[2], row[3], row[4]
        );
    }
    let right = labelled.iter().filter(|(l, v)| l == v).count();
    // A wrong label: a fault named that the record does not hold ("none" is not one).
    let wrong = labelled
        .iter()
        .filter(|(l, v)| l != v && !["none", "error"].contains(v))
        .count();
    println!(
        "named right: {right} of {}; wrong labels: {wrong}",
        labelled.len()
    );
}

#[cfg(test)]
mod tests {
    use super::cwru_label;
    use std::path::Path;

    /// The CWRU data's file names, as the yyxyz mirror and the shared folder spell them.
    #[test]
    fn cwru_names_give_their_labels() {
        for (name, label) in [
            ("normal_0_97.mat", Some("none")),
            ("Normal_3_100.mat", Some("none")),
            ("12k_Drive_End_IR007_0_105.mat", Some("inner")),
            ("12k_Drive_End_OR007@6_0_130.mat", Some("outer")),
            ("48k_Drive_End_B021_2_228.mat", Some("ball")),
            ("12k_Fan_End_IR014_1_279.mat", Some("inner")),
            ("record.csv", None),
            ("Bearing_test.mat", None),
        ] {
            assert_eq!(cwru_label(Path::new(name)), label, "{name}");
        }
    }
}
