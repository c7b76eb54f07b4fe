//! `--set KEY=VALUE` overrides applied to a scenario's TOML table before it is read: dotted keys
//! name tables (`geometry.radial_clearance_m`), a number names an element of an array of tables
//! (`defect.0.depth_m`; index = length appends a new defect).

use super::ScenarioError;

/// Parses the value of `--set KEY=VALUE`: a TOML value if it parses as one (number, boolean,
/// quoted string, inline table), else the bare text as a string (`materials.ball=Si3N4`).
fn parse_override_value(text: &str) -> Result<toml::Value, String> {
    let text = text.trim();
    // A whole number too large for TOML's 64-bit integers is a number, not a string.
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    if !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && text.parse::<i64>().is_err()
    {
        return Err(format!(
            "{text} is too large for a whole number (at most {})",
            i64::MAX
        ));
    }
    Ok(match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    })
}

/// Applies one `KEY=VALUE` override to a scenario table. Dotted keys name tables
/// (`geometry.radial_clearance_m`); a number names an element of an array of tables
/// (`defect.0.depth_m`, where index = length appends a new defect).
pub fn apply_override(table: &mut toml::Table, spec: &str) -> Result<(), ScenarioError> {
    let Some((key, value)) = spec.split_once('=') else {
        return Err(ScenarioError::Override {
            key: spec.to_string(),
            message: "expected KEY=VALUE, e.g. --set geometry.radial_clearance_m=5e-6".into(),
        });
    };
    let key = key.trim();
    let err = |message: String| ScenarioError::Override {
        key: key.to_string(),
        message,
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err("empty key segment".into()));
    }
    let value = parse_override_value(value).map_err(err)?;
    set_path(table, &parts, value).map_err(err)
}

fn set_path(table: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let (head, rest) = match parts.split_first() {
        Some(x) => x,
        None => return Err("empty key".into()),
    };
    if rest.is_empty() {
        table.insert((*head).to_string(), value);
        return Ok(());
    }
    let next_is_index = rest[0].parse::<usize>().is_ok();
    let child = table.entry((*head).to_string()).or_insert_with(|| {
        if next_is_index {
            toml::Value::Array(Vec::new())
        } else {
            toml::Value::Table(toml::Table::new())
        }
    });
    set_in_value(child, head, rest, value)
}

fn set_in_value(
    node: &mut toml::Value,
    name: &str,
    parts: &[&str],
    value: toml::Value,
) -> Result<(), String> {
    match node {
        toml::Value::Table(t) => set_path(t, parts, value),
        toml::Value::Array(a) => {
            let idx: usize = parts[0].parse().map_err(|_| {
                format!(
                    "`{name}` is an array: the next segment must be an index, not `{}`",
                    parts[0]
                )
            })?;
            if idx > a.len() {
                return Err(format!(
                    "index {idx} is past the end of `{name}` ({} entries; use {} to add one)",
                    a.len(),
                    a.len()
                ));
            }
            if idx == a.len() {
                a.push(toml::Value::Table(toml::Table::new()));
            }
            if parts.len() == 1 {
                a[idx] = value;
                return Ok(());
            }
            set_in_value(&mut a[idx], parts[0], &parts[1..], value)
        }
        other => Err(format!("`{name}` is a {}, not a table", other.type_str())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> toml::Table {
        super::super::preset_text(super::super::DEFAULT_PRESET)
            .expect("preset")
            .1
            .parse()
            .expect("toml")
    }

    #[test]
    fn dotted_keys_set_values_with_their_types() {
        let mut t = table();
        apply_override(&mut t, "geometry.radial_clearance_m=5e-6").expect("set");
        apply_override(&mut t, "materials.ball=Si3N4").expect("set");
        apply_override(&mut t, "geometry.ball_count = 9").expect("set");
        assert_eq!(t["geometry"]["radial_clearance_m"].as_float(), Some(5e-6));
        assert_eq!(t["materials"]["ball"].as_str(), Some("Si3N4"));
        assert_eq!(t["geometry"]["ball_count"].as_integer(), Some(9));
        // An inline table is a value too.
        apply_override(
            &mut t,
            "materials.ball={ youngs_modulus_pa = 2e11, poisson_ratio = 0.3, yield_strength_pa = 2e9, density_kg_m3 = 7800 }",
        )
        .expect("inline");
        assert!(t["materials"]["ball"].is_table());
    }

    /// `defect.N.key` with N = the number of defects appends one; N past it is refused with the
    /// index to use.
    #[test]
    fn defect_indices_append_and_address() {
        let mut t = table();
        apply_override(&mut t, "defect.0.kind=outer").expect("append");
        apply_override(&mut t, "defect.0.depth_m=1e-5").expect("address");
        apply_override(&mut t, "defect.1.kind=ball").expect("append");
        let d = t["defect"].as_array().expect("array");
        assert_eq!(d.len(), 2);
        assert_eq!(d[0]["kind"].as_str(), Some("outer"));
        assert_eq!(d[0]["depth_m"].as_float(), Some(1e-5));
        let e = apply_override(&mut t, "defect.5.kind=inner").expect_err("past the end");
        let msg = e.to_string();
        assert!(msg.contains("index 5") && msg.contains("use 2"), "{msg}");
    }

    #[test]
    fn malformed_overrides_are_refused_with_the_key() {
        let mut t = table();
        for (spec, want) in [
            ("geometry.ball_count", "expected KEY=VALUE"),
            ("geometry..x=1", "empty key segment"),
            ("name.x=1", "is a string, not a table"),
            ("defect.x.kind=outer", "must be an index"),
        ] {
            if spec.starts_with("defect.x") {
                apply_override(&mut t, "defect.0.kind=outer").expect("append");
            }
            let e = apply_override(&mut t, spec).expect_err(spec);
            assert!(e.to_string().contains(want), "{spec}: {e}");
        }
    }
}
