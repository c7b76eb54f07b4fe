//! Lessons: a sequence of steps a teacher clicks through, each setting up the
//! simulation it talks about. A lesson is a TOML file, shipped in `assets/lessons/` (embedded
//! at compile time) or any user file:
//!
//! ```toml
//! title = "The ball pass frequency"
//! preset = "6203-polymer-hybrid"        # the bearing every step starts from
//! [[step]]
//! title = "The stiffness changes as the balls pass"
//! text = "…a few sentences, symbols as in the panels…"
//! rpm = 1500                            # the speed it sets (optional)
//! set = ["shaft.load_y_n=5"]            # scenario changes, as --set writes them (optional)
//! view = "front"                        # front | iso | section (default front)
//! slow_motion = 0.02                    # animation speed (optional)
//! open = ["Speed", "Derived quantities"] # the left panel's sections left open (optional)
//! highlight = ["bpf"]                   # spectrum lines to highlight: bpf, f_x, f_y, bpfo,
//!                                       # bpfi, 2bsf, ftf; or "contacts", the contact table
//!                                       # (each ball's δ, Q, δ/δc and regime)
//! diagnose = false                      # show the simulated sensor signal's diagnosis
//! verdict = "outer"                     # with diagnose: the verdict the text claims (tested)
//! ```
//!
//! Every step starts from the lesson's preset with the step's own changes (steps do not build
//! on each other, so any step can be shown first). `tests/lessons.rs` walks every shipped
//! lesson: each step validates, renders, its highlighted lines are in its spectrum and its
//! stated verdict is the diagnosis'.

use serde::Deserialize;

use super::{ScenarioError, ScenarioFile};

/// The lessons in `assets/lessons/`: (name, TOML text).
pub const LESSONS: &[(&str, &str)] = &[
    (
        "ball-pass",
        include_str!("../../../../assets/lessons/ball-pass.toml"),
    ),
    (
        "resonance",
        include_str!("../../../../assets/lessons/resonance.toml"),
    ),
    (
        "spalls",
        include_str!("../../../../assets/lessons/spalls.toml"),
    ),
];

/// The spectrum lines a step may highlight.
pub const HIGHLIGHTS: &[&str] = &[
    "bpf", "f_x", "f_y", "bpfo", "bpfi", "2bsf", "ftf", "contacts",
];

/// The left panel's sections a step may open.
pub const SECTIONS: &[&str] = &[
    "Speed",
    "Bearing",
    "Derived quantities",
    "View",
    "Measured record",
    "Dynamics",
];

/// A lesson.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Its name (the file's stem), filled in on load.
    #[serde(skip)]
    pub name: String,
    /// Title.
    pub title: String,
    /// One line on what it teaches (for `ballpass lessons`).
    #[serde(default)]
    pub summary: String,
    /// The preset every step starts from.
    pub preset: String,
    /// The steps.
    #[serde(rename = "step")]
    pub steps: Vec<Step>,
}

/// One step.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Title.
    pub title: String,
    /// What to see, a few sentences.
    pub text: String,
    /// Shaft speed, rpm.
    #[serde(default)]
    pub rpm: Option<f64>,
    /// Scenario changes (`KEY=VALUE`, as `--set`).
    #[serde(default)]
    pub set: Vec<String>,
    /// View: front, iso or section.
    #[serde(default = "default_view")]
    pub view: String,
    /// Animation speed, fraction of real time.
    #[serde(default)]
    pub slow_motion: Option<f64>,
    /// Left-panel sections open (the others closed); empty: as they are.
    #[serde(default)]
    pub open: Vec<String>,
    /// Spectrum lines highlighted, or the contact table ("contacts").
    #[serde(default)]
    pub highlight: Vec<String>,
    /// Show the diagnosis of the simulated sensor signal.
    #[serde(default)]
    pub diagnose: bool,
    /// The verdict that diagnosis gives (what the text claims).
    #[serde(default)]
    pub verdict: Option<String>,
}

fn default_view() -> String {
    "front".into()
}

/// What is wrong with a lesson.
#[derive(Debug, thiserror::Error)]
pub enum LessonError {
    /// No such lesson.
    #[error("no lesson {name}: the lessons are {available} (or give a lesson file)")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The shipped ones.
        available: String,
    },
    /// Unreadable or malformed.
    #[error("{origin}: {what}")]
    Bad {
        /// File or lesson name.
        origin: String,
        /// What.
        what: String,
    },
    /// A step's scenario is invalid.
    #[error("lesson {lesson}, step {step}: {source}")]
    Scenario {
        /// Lesson.
        lesson: String,
        /// Step number (1-based).
        step: usize,
        /// Why.
        source: ScenarioError,
    },
}

impl Lesson {
    /// Parses a lesson's TOML (`origin` names it in messages) and checks its fields.
    pub fn parse(text: &str, name: &str, origin: &str) -> Result<Self, LessonError> {
        let bad = |what: String| LessonError::Bad {
            origin: origin.to_string(),
            what,
        };
        let mut l: Lesson = toml::from_str(text).map_err(|e| bad(e.message().to_string()))?;
        l.name = name.to_string();
        if l.steps.is_empty() {
            return Err(bad("a lesson needs at least one [[step]]".into()));
        }
        super::preset_text(&l.preset).map_err(|e| bad(format!("preset: {e}")))?;
        for (i, s) in l.steps.iter().enumerate() {
            let at = |w: String| bad(format!("step {}: {w}", i + 1));
            if !["front", "iso", "section"].contains(&s.view.as_str()) {
                return Err(at(format!(
                    "view = {}: must be front, iso or section",
                    s.view
                )));
            }
            for h in &s.highlight {
                if !HIGHLIGHTS.contains(&h.as_str()) {
                    return Err(at(format!(
                        "highlight {h}: must be one of {}",
                        HIGHLIGHTS.join(", ")
                    )));
                }
            }
            for o in &s.open {
                if !SECTIONS.contains(&o.as_str()) {
                    return Err(at(format!(
                        "open {o}: must be one of {}",
                        SECTIONS.join(", ")
                    )));
                }
            }
            if let Some(v) = &s.verdict
                && !["inner", "outer", "ball", "none"].contains(&v.as_str())
            {
                return Err(at(format!(
                    "verdict {v}: must be inner, outer, ball or none"
                )));
            }
            if let Some(m) = s.slow_motion
                && !(m > 0.0 && m <= 1.0)
            {
                return Err(at(format!("slow_motion = {m}: must be in (0, 1]")));
            }
        }
        Ok(l)
    }

    /// A shipped lesson by name, or a lesson file by path.
    pub fn load(name_or_path: &str) -> Result<Self, LessonError> {
        if let Some((n, text)) = LESSONS
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name_or_path.trim()))
        {
            return Self::parse(text, n, &format!("lesson {n}"));
        }
        let path = std::path::Path::new(name_or_path);
        if path.is_file() {
            let text = std::fs::read_to_string(path).map_err(|e| LessonError::Bad {
                origin: path.display().to_string(),
                what: e.to_string(),
            })?;
            let name = path
                .file_stem()
                .map_or_else(|| "lesson".into(), |s| s.to_string_lossy().into_owned());
            return Self::parse(&text, &name, &path.display().to_string());
        }
        Err(LessonError::Unknown {
            name: name_or_path.to_string(),
            available: LESSONS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    /// The scenario file of step `i` (0-based): the preset with the step's changes and speed.
    pub fn step_file(&self, i: usize) -> Result<ScenarioFile, LessonError> {
        let s = &self.steps[i.min(self.steps.len() - 1)];
        let mut set = s.set.clone();
        if let Some(r) = s.rpm {
            set.push(format!("operation.shaft_speed_rpm={r}"));
        }
        ScenarioFile::from_preset(&self.preset, &set).map_err(|source| LessonError::Scenario {
            lesson: self.name.clone(),
            step: i + 1,
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_lessons_parse() {
        for (n, _) in LESSONS {
            let l = Lesson::load(n).unwrap();
            assert!(l.steps.len() >= 3, "{n}");
        }
    }

    #[test]
    fn bad_lessons_are_refused_with_the_field() {
        let base = "title = \"t\"\npreset = \"6203-polymer-hybrid\"\n[[step]]\ntitle = \"a\"\ntext = \"b\"\n";
        assert!(Lesson::parse(base, "x", "x").is_ok());
        let e = Lesson::parse(&format!("{base}highlight = [\"bfp\"]\n"), "x", "x").unwrap_err();
        assert!(e.to_string().contains("highlight bfp"), "{e}");
        let e = Lesson::parse(&format!("{base}view = \"top\"\n"), "x", "x").unwrap_err();
        assert!(e.to_string().contains("view = top"), "{e}");
        let e = Lesson::parse(
            "title = \"t\"\npreset = \"nope\"\n[[step]]\ntitle=\"a\"\ntext=\"b\"\n",
            "x",
            "x",
        )
        .unwrap_err();
        assert!(e.to_string().contains("preset"), "{e}");
        assert!(matches!(
            Lesson::load("no-such-lesson"),
            Err(LessonError::Unknown { .. })
        ));
    }
}
