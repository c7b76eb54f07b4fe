//! The one table of a scenario's numeric keys: key, unit, default, validation range, the app's
//! editor range and step, and the tooltip. Validation ([`super::validate`]), the app's editors
//! and the README's validation table (a test compares them) all read it, so a limit is written
//! once.
//!
//! Ranges may depend on the ball diameter D (a clearance of at most D/10): such a bound is
//! written as a multiple of D and resolved against the scenario's own D when it is valid.

mod keys;
mod table;

pub use keys::{DefectKey, Key, MaterialKey, ParamKey};
pub use table::{DEFECT, MATERIAL, SCENARIO};

pub use super::file::{
    DEFAULT_DAMPING_N_S_PER_M, DEFAULT_DEFECT_DEPTH_M, DEFAULT_DEFECT_WIDTH_DEG,
    DEFAULT_GRAVITY_M_S2, DEFAULT_SHAFT_SPEED_RPM, DEFAULT_TIME_STEP_S,
};

/// One end of an allowed interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Excluded value.
    Open(f64),
    /// Included value.
    Closed(f64),
    /// Excluded multiple of the ball diameter D.
    OpenD(f64),
    /// Included multiple of the ball diameter D.
    ClosedD(f64),
    /// No limit.
    Unbounded,
}

impl Bound {
    /// The bound for ball diameter `d_m`; a D-relative bound without a valid D is unbounded
    /// on the high side and 0 (open) on the low side.
    pub fn resolve(self, d_m: Option<f64>, low: bool) -> Bound {
        match (self, d_m) {
            (Bound::OpenD(f), Some(d)) => Bound::Open(f * d),
            (Bound::ClosedD(f), Some(d)) => Bound::Closed(f * d),
            (Bound::OpenD(_) | Bound::ClosedD(_), None) => {
                if low {
                    Bound::Open(0.0)
                } else {
                    Bound::Unbounded
                }
            }
            (b, _) => b,
        }
    }

    /// Whether `v` satisfies this bound as the low (`low`) or high end (`v` finite).
    pub fn admits(self, v: f64, low: bool) -> bool {
        match (self, low) {
            (Bound::Open(x), true) => v > x,
            (Bound::Closed(x), true) => v >= x,
            (Bound::Open(x), false) => v < x,
            (Bound::Closed(x), false) => v <= x,
            _ => true,
        }
    }

    /// The value of a resolved bound (None when unbounded or D-relative).
    pub fn value(self) -> Option<f64> {
        match self {
            Bound::Open(x) | Bound::Closed(x) => Some(x),
            _ => None,
        }
    }
}

/// What a change of a key requires of the running app (the change flags of the controller).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Change {
    /// Only the running simulation's target speed.
    Speed,
    /// The shaft's values: patch the model and redo the equilibrium.
    Shaft,
    /// Geometry, materials, contact law, defects, step: rebuild the model.
    Model,
}

/// How the app edits a key: a drag value over a comfortable range (inside the validation
/// range), shown in a display unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Editor {
    /// Label in the panel.
    pub label: &'static str,
    /// Lowest value the editor offers, in the display unit.
    pub lo: f64,
    /// Highest value, in the display unit; a negative value means "this multiple of D" (the
    /// clearance's D/10), resolved by [`Editor::range`].
    pub hi: f64,
    /// Drag speed (display units per pixel).
    pub speed: f64,
    /// Display value = SI value × scale (1e6 for µm).
    pub scale: f64,
    /// Display unit.
    pub unit: &'static str,
}

impl Editor {
    /// The editor's range in display units for ball diameter `d_m`.
    pub fn range(&self, d_m: f64) -> (f64, f64) {
        let hi = if self.hi < 0.0 {
            -self.hi * d_m * self.scale
        } else {
            self.hi
        };
        (self.lo, hi.max(self.lo))
    }
}

/// One numeric key of a table `T` (the scenario, a defect, an inline material).
pub struct Param<T: 'static> {
    /// Dotted key (for defects and materials: relative to the entry, e.g. `depth_m`).
    pub key: &'static str,
    /// SI unit, as messages print it.
    pub unit: &'static str,
    /// Default, when the key may be left out (None: required).
    pub default: Option<f64>,
    /// Low end of the allowed range.
    pub lo: Bound,
    /// High end.
    pub hi: Bound,
    /// Appended to the range in messages, e.g. "(at most a tenth of the ball diameter)".
    pub note: &'static str,
    /// Message when the value is finite but below `lo`, with `{bound}` for the bound (empty: the
    /// range message).
    pub below: &'static str,
    /// Conditions that involve other keys, as the README lists them (checked in
    /// [`super::validate`]).
    pub rule: &'static str,
    /// Whole numbers only.
    pub integer: bool,
    /// What changing it requires of the app.
    pub change: Change,
    /// The app's editor, if it has one.
    pub editor: Option<Editor>,
    /// What it means (tooltips, `ballpass keys`).
    pub tip: &'static str,
    /// The value in `T` (None when an optional key is absent).
    pub get: fn(&T) -> Option<f64>,
    /// Sets the value in `T`.
    pub set: fn(&mut T, f64),
}

impl<T> Param<T> {
    /// "[1e-6, 10000] kg"-style text of the range for ball diameter `d_m` (None: unknown or
    /// invalid), with the unit and note.
    pub fn range_text(&self, d_m: Option<f64>) -> String {
        let lo = self.lo.resolve(d_m, true);
        let hi = self.hi.resolve(d_m, false);
        let l = match lo {
            Bound::Open(x) => format!("({}", fmt_num(x)),
            Bound::Closed(x) => format!("[{}", fmt_num(x)),
            _ => "(-inf".to_string(),
        };
        let h = match hi {
            Bound::Open(x) => format!("{})", fmt_num(x)),
            Bound::Closed(x) => format!("{}]", fmt_num(x)),
            _ => "inf)".to_string(),
        };
        let mut unit = String::new();
        if !self.unit.is_empty() {
            unit.push(' ');
            unit.push_str(self.unit);
        }
        // The note explains a D-relative bound: only when that bound is in force.
        let d_relative = matches!(self.lo, Bound::OpenD(_) | Bound::ClosedD(_))
            || matches!(self.hi, Bound::OpenD(_) | Bound::ClosedD(_));
        if !self.note.is_empty() && (!d_relative || d_m.is_some()) {
            unit.push(' ');
            unit.push_str(self.note);
        }
        format!("{l}, {h}{unit}")
    }

    /// The range as the README writes it, D-relative bounds symbolically.
    pub fn range_doc(&self) -> String {
        let sym = |b: Bound| match b {
            Bound::Open(x) | Bound::Closed(x) => fmt_num(x),
            Bound::OpenD(f) | Bound::ClosedD(f) => d_multiple(f),
            Bound::Unbounded => "inf".into(),
        };
        let l = match self.lo {
            Bound::Open(_) | Bound::OpenD(_) => format!("({}", sym(self.lo)),
            Bound::Closed(_) | Bound::ClosedD(_) => format!("[{}", sym(self.lo)),
            Bound::Unbounded => "(-inf".into(),
        };
        let h = match self.hi {
            Bound::Open(_) | Bound::OpenD(_) => format!("{})", sym(self.hi)),
            Bound::Closed(_) | Bound::ClosedD(_) => format!("{}]", sym(self.hi)),
            Bound::Unbounded => "inf)".into(),
        };
        format!("{l}, {h}")
    }
}

/// Formats a number compactly for messages (`0.00426`, `5e-6`, `inf`).
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&a) {
        // Six significant figures in scientific notation, trailing zeros trimmed.
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{e}");
    }
    let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// "D/10", "D/2", "D", "10 D".
fn d_multiple(f: f64) -> String {
    if f == 1.0 {
        "D".into()
    } else if f < 1.0 && (1.0 / f - (1.0 / f).round()).abs() < 1e-9 {
        format!("D/{}", (1.0 / f).round())
    } else {
        format!("{} D", fmt_num(f))
    }
}

/// The app's editor range of the shaft speed, rpm (the slider, the sweep bounds, `app --rpm`).
pub fn speed_editor_range_rpm() -> (f64, f64) {
    Key::ShaftSpeedRpm
        .param()
        .editor
        .map_or((0.0, 6000.0), |e| (e.lo, e.hi))
}

/// The validation range of shaft speeds, rpm (every `--rpm`, `--from`, `--to`).
pub fn speed_range_rpm() -> (f64, f64) {
    let p = Key::ShaftSpeedRpm.param();
    (
        p.lo.value().unwrap_or(0.0),
        p.hi.value().unwrap_or(100_000.0),
    )
}

/// The validation range of the shaft mass, kg.
pub fn mass_range_kg() -> (f64, f64) {
    let p = Key::ShaftMassKg.param();
    (p.lo.value().unwrap_or(1e-6), p.hi.value().unwrap_or(1e4))
}

/// The README's validation table (Markdown), generated from the tables above. A test checks
/// that the README holds exactly this between its `params` markers.
pub fn markdown_table() -> String {
    let mut out =
        String::from("| key | unit | default | allowed | also |\n|---|---|---|---|---|\n");
    let mut row = |key: String, unit: &str, default: String, range: String, rule: &str| {
        out.push_str(&format!(
            "| `{key}` | {unit} | {default} | {range} | {rule} |\n"
        ));
    };
    let default = |p: Option<f64>, optional: bool| match (p, optional) {
        (_, true) => "optional".to_string(),
        (Some(v), _) => fmt_num(v),
        (None, _) => "required".to_string(),
    };
    for p in SCENARIO {
        let optional = p.rule.starts_with("optional");
        row(
            p.key.to_string(),
            p.unit,
            default(p.default, optional),
            p.range_doc(),
            p.rule,
        );
    }
    for p in DEFECT {
        row(
            format!("defect.N.{}", p.key),
            p.unit,
            default(p.default, false),
            p.range_doc(),
            p.rule,
        );
    }
    row(
        "defect.N.ball".into(),
        "",
        "0".into(),
        "[0, Z − 1]".into(),
        "ball defects only",
    );
    for p in MATERIAL {
        row(
            format!("materials.*.{}", p.key),
            p.unit,
            default(p.default, false),
            p.range_doc(),
            "inline materials; or a name from `ballpass materials`",
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every editor's range lies inside its key's validation range, so the app never offers a
    /// value that validation refuses.
    #[test]
    fn editor_ranges_are_inside_the_validation_ranges() {
        let d = 0.00426;
        for p in SCENARIO {
            let Some(e) = p.editor else { continue };
            let (lo, hi) = e.range(d);
            let (lo, hi) = (lo / e.scale, hi / e.scale);
            let l = p.lo.resolve(Some(d), true);
            let h = p.hi.resolve(Some(d), false);
            // A closed editor end may touch an open bound only if it is strictly inside.
            assert!(
                l.admits(lo, true) || lo > l.value().unwrap_or(f64::NEG_INFINITY),
                "{}: editor low {lo} outside {l:?}",
                p.key
            );
            assert!(
                h.admits(hi, false),
                "{}: editor high {hi} outside {h:?}",
                p.key
            );
        }
    }

    /// The getters and setters address the key they are listed under: setting a distinct value
    /// through each reads back through it and changes only that key.
    #[test]
    fn accessors_match_their_keys() {
        let base = super::super::ScenarioFile::default_preset().expect("preset");
        for (i, p) in SCENARIO.iter().enumerate() {
            let mut f = base.clone();
            (p.set)(&mut f, 123.0);
            assert_eq!((p.get)(&f), Some(123.0), "{}", p.key);
            for (j, q) in SCENARIO.iter().enumerate() {
                if i != j {
                    assert_eq!((q.get)(&f), (q.get)(&base), "{} changed {}", p.key, q.key);
                }
            }
            // The TOML key path names the same field.
            let text = toml::to_string(&f).expect("toml");
            let table: toml::Table = text.parse().expect("parse");
            let (section, name) = p.key.split_once('.').expect("dotted");
            let v = &table[section][name];
            assert_eq!(
                v.as_float().or(v.as_integer().map(|i| i as f64)),
                Some(123.0)
            );
        }
    }

    #[test]
    fn range_texts() {
        let mass = Key::ShaftMassKg.param();
        assert_eq!(mass.range_text(None), "[1e-6, 10000] kg");
        let c = Key::RadialClearanceM.param();
        assert_eq!(
            c.range_text(Some(0.00426)),
            "[0, 4.26e-4] m (at most a tenth of the ball diameter)"
        );
        assert_eq!(c.range_text(None), "[0, inf) m");
        assert_eq!(c.range_doc(), "[0, D/10]");
    }
}
