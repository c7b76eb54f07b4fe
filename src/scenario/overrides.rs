//! `--set KEY=VALUE` overrides applied to a scenario's TOML table before it is read: dotted keys
//! name tables (`geometry.radial_clearance_m`), a number names an element of an array of tables
//! (`defect.0.depth_m`; index = length appends a new defect).

use super::ScenarioError;

/// Parses the value of `--set KEY=VALUE`: a TOML value if it parses as one (number, boolean,
/// quoted string, inline table), else the bare text as a string (`materials.ball=Si3N4`).
fn parse_override_value(text: &str) -> toml::Value {
    let text = text.trim();
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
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
    let value = parse_override_value(value);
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
