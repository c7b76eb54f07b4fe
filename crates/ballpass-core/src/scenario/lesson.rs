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
    (
        "why-preload",
        include_str!("../../../../assets/lessons/why-preload.toml"),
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

    /// "Why preload?" states the model's numbers: each step's loaded balls, natural frequencies
    /// (x, y linearised; z = √(k_zz/M)/2π), tilting stiffness k_θ (about θ_y, written with the
    /// text's own digits) and, where it quotes them, L10 at 3000 rpm and P, recomputed here from
    /// the step's own scenario and formatted as the text writes them. Changing one figure of the
    /// text (k_θ 1.4e4 → 1.5e4 in the last step) fails it.
    #[test]
    fn why_preload_states_the_models_numbers() {
        use crate::physics::{axial, life};
        let l = Lesson::load("why-preload").expect("lesson");
        struct N {
            loaded: usize,
            balls: usize,
            fx: f64,
            fy: f64,
            fz: f64,
            hours: f64,
            p: f64,
            k_theta: f64,
        }
        let numbers: Vec<N> = (0..l.steps.len())
            .map(|i| {
                let f = l.step_file(i).expect("step");
                let c = crate::scenario::Scenario::check(&f, "lesson").expect("valid");
                let a = c.model.axial.as_ref().expect("the axial model");
                let fr = c.equilibrium.natural_frequencies_hz;
                let (m, st) = axial::static_state(&c.scenario.assembly).expect("state");
                let lf = life::life(&c.scenario.assembly, &m, &st, 3000.0).expect("life");
                N {
                    loaded: a.state.loaded_balls(),
                    balls: a.state.rows.iter().map(Vec::len).sum(),
                    fx: fr.x,
                    fy: fr.y,
                    fz: (a.state.stiffness_n_per_m[2][2] / c.model.mass_kg).sqrt()
                        / std::f64::consts::TAU,
                    hours: lf.l10_hours,
                    p: lf.equivalent_load_n,
                    k_theta: st.tilting_stiffness_n_m_per_rad[1][1],
                }
            })
            .collect();
        let text = |i: usize| l.steps[i].text.replace('\n', " ");
        let has = |i: usize, s: String| assert!(text(i).contains(&s), "step {i} lacks {s:?}");
        for (i, n) in numbers.iter().enumerate() {
            let of = format!("{} of the {} balls", n.loaded, n.balls);
            let all = format!("all {} balls", n.balls);
            assert!(
                text(i).contains(&of) || (n.loaded == n.balls && text(i).contains(&all)),
                "step {i} lacks {of:?}"
            );
            has(i, format!("f_x = {:.0} Hz", n.fx));
            has(i, format!("f_y = {:.0} Hz", n.fy));
            has(i, format!("f_z = {:.0} Hz", n.fz));
            // "k_θ = 9.3e4 N·m/rad": the figure as written, the model's in as many digits.
            let t = text(i).replace('\\', "");
            let after = t.split_once("k_θ = ").map(|(_, r)| r).expect("k_θ stated");
            let stated = after.split_whitespace().next().unwrap_or("");
            let digits = stated
                .split_once('e')
                .and_then(|(m, _)| m.split_once('.'))
                .map_or(0, |(_, d)| d.len());
            assert_eq!(
                format!("{:.digits$e}", n.k_theta),
                stated,
                "step {i}: k_θ = {stated} in the text, {} in the model",
                n.k_theta
            );
        }
        has(1, format!("L10 = {:.1e} h", numbers[1].hours));
        has(1, format!("against {:.1e} h", numbers[0].hours));
        has(2, format!("L10 = {:.1e} h", numbers[2].hours));
        has(2, format!("P grows to {:.0} N", numbers[2].p));
        // What the lesson teaches, as inequalities.
        assert!(numbers[0].loaded < numbers[0].balls && numbers[1].loaded == numbers[1].balls);
        assert!(numbers[2].fz > numbers[1].fz && numbers[1].fz > numbers[0].fz);
        assert!(numbers[2].hours < 0.2 * numbers[0].hours);
        assert!(numbers[2].k_theta > numbers[1].k_theta && numbers[1].k_theta > numbers[0].k_theta);
        // Face to face (the last step) against back to back at the same preload (the second):
        // the same radially and axially, about a seventh in tilt.
        let (db, df) = (&numbers[1], &numbers[3]);
        assert!((df.fx - db.fx).abs() < 1e-6 * db.fx && (df.fz - db.fz).abs() < 1e-6 * db.fz);
        let r = db.k_theta / df.k_theta;
        assert!(
            (6.0..8.0).contains(&r),
            "back to back / face to face in tilt: {r}"
        );
    }
}
