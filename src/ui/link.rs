//! Links that set a bearing case up, as the browser build reads them from its address:
//! `?preset=6203-outer-race-fault&rpm=3050&view=section&set=shaft.load_x_n=20` (`set` repeats,
//! each a `--set KEY=VALUE`; `backend=webgl2` keeps the page off WebGPU). [`parse_query`]
//! reports each invalid parameter with the validator's message and applies the rest;
//! [`state_query`] writes a running state back as such a link (the "copy link" button).
//! Plain Rust (no browser), so that native tests check both directions.

use crate::render::View;
use crate::scenario::ScenarioFile;
use crate::scenario::params::Key;

/// What a link asks for.
#[derive(Debug, Clone, Default)]
pub struct LinkParams {
    /// The scenario (a preset with `set` overrides) and the preset's name, or why it could not
    /// be read.
    pub scenario: Option<Result<(ScenarioFile, Option<String>), String>>,
    /// The target speed, rpm (within the speed slider's range).
    pub rpm: Option<f64>,
    /// The 3D view.
    pub view: Option<View>,
    /// `backend`: "webgl2" or "webgpu" (default: WebGPU where the browser has it).
    pub backend: Option<String>,
    /// `scene_scale`: the 3D view's internal resolution scale, 0.25–1 (default: 1 on a GPU,
    /// 0.75 on a software rasteriser), as the native `--scene-scale`.
    pub scene_scale: Option<f32>,
    /// `present`: "canvas" (draw into WebGL's default framebuffer directly, the default on
    /// WebGL2) or "copy" (draw into wgpu's surface texture, which wgpu copies into the canvas:
    /// the way WebGPU always goes), for comparing the two.
    pub present: Option<String>,
    /// Messages about parameters that were not applied.
    pub errors: Vec<String>,
}

/// Decodes `%XX` escapes and `+` (a space) of a query component.
pub fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'+' => out.push(b' '),
            b'%' if i + 2 < b.len() => match (hex(b[i + 1]), hex(b[i + 2])) {
                (Some(h), Some(l)) => {
                    out.push(h * 16 + l);
                    i += 2;
                }
                _ => out.push(b'%'),
            },
            c => out.push(c),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn hex(c: u8) -> Option<u8> {
    (c as char).to_digit(16).map(|d| d as u8)
}

/// Escapes everything but unreserved characters (RFC 3986), as `encodeURIComponent` does.
pub fn percent_encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for &c in s.as_bytes() {
        if c.is_ascii_alphanumeric() || b"-_.~".contains(&c) {
            out.push(c as char);
        } else {
            out.push_str(&format!("%{c:02X}"));
        }
    }
    out
}

/// The `(name, value)` pairs of a query string (`?a=b&c=d`, the `?` optional), decoded.
pub fn pairs(query: &str) -> Vec<(String, String)> {
    query
        .trim_start_matches('?')
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| match p.split_once('=') {
            Some((k, v)) => (percent_decode(k), percent_decode(v)),
            None => (percent_decode(p), String::new()),
        })
        .collect()
}

/// Reads a link's query string.
pub fn parse_query(query: &str) -> LinkParams {
    let mut out = LinkParams::default();
    let pairs = pairs(query);
    let get = |k: &str| {
        pairs
            .iter()
            .rev()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.clone())
    };
    let sets: Vec<String> = pairs
        .iter()
        .filter(|(n, _)| n == "set")
        .map(|(_, v)| v.clone())
        .collect();
    let known = [
        "preset",
        "rpm",
        "view",
        "set",
        "backend",
        "scene_scale",
        "present",
    ];
    for (n, _) in &pairs {
        if !known.contains(&n.as_str()) {
            out.errors.push(format!(
                "link: unknown parameter {n:?} (known: {})",
                known.join(", ")
            ));
        }
    }
    let preset = get("preset");
    if preset.is_some() || !sets.is_empty() {
        let name = preset.unwrap_or_else(|| crate::scenario::DEFAULT_PRESET.to_string());
        out.scenario = Some(
            ScenarioFile::from_preset(&name, &sets)
                .and_then(|f| {
                    // Every field's range now, for the message; the physics when it runs.
                    crate::scenario::Scenario::check_fields(&f, "the link").map(|_| f)
                })
                .map(|f| (f, Some(name.clone())))
                .map_err(|e| format!("link: {e}")),
        );
    }
    if let Some(r) = get("rpm") {
        let (lo, hi) = crate::scenario::params::speed_editor_range_rpm();
        match r.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v >= lo && v <= hi => out.rpm = Some(v),
            _ => out.errors.push(format!(
                "link: rpm = {r:?}: must be a number in [{lo}, {hi}] rpm"
            )),
        }
    }
    if let Some(v) = get("view") {
        match View::ALL
            .into_iter()
            .find(|x| x.label().eq_ignore_ascii_case(v.trim()))
        {
            Some(x) => out.view = Some(x),
            None => out.errors.push(format!(
                "link: view = {v:?}: must be one of {}",
                View::ALL.map(View::label).join(", ")
            )),
        }
    }
    if let Some(v) = get("scene_scale") {
        match v.trim().parse::<f32>() {
            Ok(x) if (0.25..=1.0).contains(&x) => out.scene_scale = Some(x),
            _ => out.errors.push(format!(
                "link: scene_scale = {v:?}: must be a number in [0.25, 1]"
            )),
        }
    }
    out.present =
        get("present").and_then(|v| choice("present", v, ["canvas", "copy"], &mut out.errors));
    out.backend =
        get("backend").and_then(|v| choice("backend", v, ["webgl2", "webgpu"], &mut out.errors));
    out
}

/// `value` of parameter `key` when it is one of `allowed`; otherwise None and a message naming
/// the two.
fn choice(
    key: &str,
    value: String,
    allowed: [&str; 2],
    errors: &mut Vec<String>,
) -> Option<String> {
    if allowed.contains(&value.as_str()) {
        Some(value)
    } else {
        errors.push(format!(
            "link: {key} = {value:?}: must be {}",
            allowed.join(" or ")
        ));
        None
    }
}

/// The dotted keys and values of `table`'s leaves (numbers, strings, booleans; arrays such as
/// the defects are left out: a link carries the preset's).
fn leaves(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => leaves(&key, t, out),
            toml::Value::Array(_) => {}
            other => out.push((key, other.clone())),
        }
    }
}

fn table_of(f: &ScenarioFile) -> toml::Table {
    f.to_toml_string()
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .unwrap_or_default()
}

/// The query (`?…`) that sets up `file`, run as `preset`, at `rpm` in `view`: each value that
/// differs from the preset's is one `set`.
pub fn state_query(preset: &str, file: &ScenarioFile, rpm: f64, view: View) -> String {
    let mut parts = vec![
        format!("preset={}", percent_encode(preset)),
        format!("rpm={}", (rpm * 10.0).round() / 10.0),
        format!("view={}", view.label()),
    ];
    if let Ok(base) = ScenarioFile::from_preset(preset, &[]) {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        leaves("", &table_of(&base), &mut a);
        leaves("", &table_of(file), &mut b);
        for (k, v) in b {
            if k == Key::ShaftSpeedRpm.name() {
                continue;
            }
            if a.iter().find(|(ka, _)| *ka == k).map(|(_, va)| va) != Some(&v) {
                let text = match &v {
                    toml::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                parts.push(format!("set={}", percent_encode(&format!("{k}={text}"))));
            }
        }
    }
    format!("?{}", parts.join("&"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_coding_round_trips() {
        for s in ["shaft.load_x_n=20", "a b&c=d/é%", ""] {
            assert_eq!(percent_decode(&percent_encode(s)), s);
        }
        assert_eq!(percent_decode("a+b%3D1%"), "a b=1%");
        // A `%` before a multi-byte character is kept, not sliced through.
        assert_eq!(percent_decode("%é1"), "%é1");
    }

    #[test]
    fn a_link_sets_preset_speed_view_and_keys() {
        let p = parse_query(
            "?preset=6203-outer-race-fault&rpm=2500&view=section&set=shaft.load_x_n%3D20",
        );
        assert!(p.errors.is_empty(), "{:?}", p.errors);
        let (file, name) = p.scenario.unwrap().unwrap();
        assert_eq!(name.as_deref(), Some("6203-outer-race-fault"));
        assert_eq!(file.shaft.load_x_n, 20.0);
        assert_eq!(p.rpm, Some(2500.0));
        assert_eq!(p.view, Some(View::Section));
    }

    #[test]
    fn bad_parameters_are_named_with_their_limits() {
        let p = parse_query("rpm=99999&view=top&backend=metal&colour=red");
        let all = p.errors.join("\n");
        assert!(
            all.contains("rpm = \"99999\": must be a number in"),
            "{all}"
        );
        assert!(
            all.contains("view = \"top\": must be one of front"),
            "{all}"
        );
        assert!(all.contains("backend = \"metal\""), "{all}");
        assert!(all.contains("unknown parameter \"colour\""), "{all}");
        let p = parse_query("present=blit");
        assert_eq!(p.present, None);
        assert!(
            p.errors
                .join("\n")
                .contains("present = \"blit\": must be canvas or copy"),
            "{:?}",
            p.errors
        );
        for v in ["canvas", "copy"] {
            let p = parse_query(&format!("present={v}"));
            assert_eq!(p.present.as_deref(), Some(v));
            assert!(p.errors.is_empty(), "{:?}", p.errors);
        }
        let p = parse_query("set=shaft.mass_kg=-1");
        let e = p.scenario.unwrap().unwrap_err();
        assert!(e.contains("shaft.mass_kg"), "{e}");
    }

    #[test]
    fn the_state_link_round_trips() {
        let mut file = ScenarioFile::from_preset("6203-polymer-hybrid", &[]).unwrap();
        file.shaft.load_x_n = 35.0;
        let q = state_query("6203-polymer-hybrid", &file, 2500.0, View::Iso);
        assert!(q.contains("&set=shaft.load_x_n%3D35"), "{q}");
        let p = parse_query(&q);
        assert!(p.errors.is_empty(), "{:?}", p.errors);
        let (back, _) = p.scenario.unwrap().unwrap();
        assert_eq!(back.shaft.load_x_n, 35.0);
        assert_eq!(p.rpm, Some(2500.0));
        assert_eq!(p.view, Some(View::Iso));
        // Nothing changed: no `set` at all.
        let plain = ScenarioFile::from_preset("6203-polymer-hybrid", &[]).unwrap();
        let q = state_query("6203-polymer-hybrid", &plain, 3050.0, View::Front);
        assert!(!q.contains("&set="), "{q}");
    }
}
