//! `presets`, `materials` and `keys`: what a scenario can be made of.

use std::process::ExitCode;

use anyhow::Result;

use crate::bearing::MaterialTable;
use crate::scenario::params;
use crate::scenario::{DEFAULT_PRESET, PRESETS, Scenario, ScenarioError};

pub(super) fn lessons() -> Result<ExitCode> {
    println!("{:<12} {:>5}  title — summary", "lesson", "steps");
    for (name, _) in crate::scenario::lesson::LESSONS {
        let l = crate::scenario::lesson::Lesson::load(name)?;
        println!(
            "{name:<12} {:>5}  {} — {}",
            l.steps.len(),
            l.title,
            l.summary
        );
    }
    println!("(open one with `ballpass app --lesson NAME`, or give a lesson file)");
    Ok(ExitCode::SUCCESS)
}

pub(super) fn presets() -> Result<ExitCode> {
    println!("{:<24} description", "preset");
    for (name, _) in PRESETS {
        let s = Scenario::from_preset(name, &[])?;
        let default = if *name == DEFAULT_PRESET {
            " (default)"
        } else {
            ""
        };
        println!("{name:<24} {}{default}", s.name);
        if !s.description.is_empty() {
            println!("{:<24}   {}", "", s.description);
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub(super) fn materials() -> Result<ExitCode> {
    let t = MaterialTable::builtin().map_err(ScenarioError::MaterialTable)?;
    println!(
        "{:<16} {:>9} {:>6} {:>10} {:>8}  description / source",
        "name", "E (GPa)", "ν", "S_y (MPa)", "ρ kg/m³"
    );
    for m in t.all() {
        let p = &m.props;
        println!(
            "{:<16} {:>9.2} {:>6.2} {:>10.0} {:>8.0}  {}",
            m.name,
            p.youngs_modulus_pa / 1e9,
            p.poisson_ratio,
            p.yield_strength_pa / 1e6,
            p.density_kg_m3,
            m.description
        );
        println!("{:<55}  source: {}", "", m.source);
    }
    Ok(ExitCode::SUCCESS)
}

/// `ballpass keys [--markdown]`.
pub(super) fn keys(markdown: bool) -> Result<ExitCode> {
    if markdown {
        print!("{}", params::markdown_table());
        return Ok(ExitCode::SUCCESS);
    }
    let line =
        |key: &str, unit: &str, default: Option<f64>, range: String, rule: &str, tip: &str| {
            let default = default.map_or_else(|| "-".to_string(), crate::scenario::fmt_num);
            println!(
                "{key:<36} {unit:<8} default {default:<8} {range}{}",
                if rule.is_empty() {
                    String::new()
                } else {
                    format!("; {rule}")
                }
            );
            println!("{:<36} {tip}", "");
        };
    for p in params::SCENARIO {
        line(p.key, p.unit, p.default, p.range_doc(), p.rule, p.tip);
    }
    for p in params::DEFECT {
        line(
            &format!("defect.N.{}", p.key),
            p.unit,
            p.default,
            p.range_doc(),
            p.rule,
            p.tip,
        );
    }
    for p in params::MATERIAL {
        line(
            &format!("materials.*.{}", p.key),
            p.unit,
            p.default,
            p.range_doc(),
            p.rule,
            p.tip,
        );
    }
    println!("(D is the ball diameter; `ballpass materials` lists the named materials)");
    Ok(ExitCode::SUCCESS)
}
