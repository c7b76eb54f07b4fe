//! The "Why preload?" lesson (assets/lessons/why-preload.toml) states the model's numbers: for
//! each step, every `NAME = NUMBER UNIT` the text gives for the quantities below is recomputed
//! from the step's scenario (the lesson's preset with the step's `set`) and compared in the
//! text's own precision, so a change to the model or to the text that parts them fails here.
//! Every step must state at least f_x and k_θ, so the check cannot pass by saying nothing.

use ballpass_core::physics::BearingModel;
use ballpass_core::physics::modal::analyse_at;
use ballpass_core::scenario::Scenario;
use ballpass_core::scenario::lesson::Lesson;
use ballpass_core::sim::summary::BearingSummary;

/// The numbers after `label = ` in `text` (each up to the next space).
fn stated(text: &str, label: &str) -> Vec<String> {
    let key = format!("{label} = ");
    text.match_indices(&key)
        .map(|(i, _)| {
            text[i + key.len()..]
                .split(|c: char| c.is_whitespace() || c == ',')
                .next()
                .unwrap_or("")
                .to_string()
        })
        .collect()
}

/// `value` written as `like` is (its decimals, or its mantissa's in e-notation).
fn as_written(value: f64, like: &str) -> String {
    if let Some((m, _)) = like.split_once('e') {
        let decimals = m.split_once('.').map_or(0, |(_, d)| d.len());
        format!("{value:.decimals$e}")
    } else {
        let decimals = like.split_once('.').map_or(0, |(_, d)| d.len());
        format!("{value:.decimals$}")
    }
}

#[test]
fn the_preload_lesson_states_the_models_numbers() {
    let lesson = Lesson::load("why-preload").expect("lesson");
    for (i, step) in lesson.steps.iter().enumerate() {
        let s = Scenario::from_preset(&lesson.preset, &step.set).expect("step scenario");
        let a = &s.assembly;
        let rpm = step.rpm.expect("the step's speed");
        let b = BearingSummary::of(a).expect("static state");
        let m = BearingModel::new(a).expect("model");
        let f = analyse_at(&m, 0.0).expect("modal").natural_frequencies_hz;
        let text = step.text.replace('\\', "");
        let (loaded, balls) = b.loaded_balls;
        eprintln!(
            "step {}: f_x {:.0} f_y {:.0} f_z {:.0} k_θ {:.3e} L10 {:.1e} P {:.0} loaded {loaded}/{balls}",
            i + 1,
            f.x,
            f.y,
            b.axial_natural_frequency_hz,
            b.tilting_stiffness_n_m_per_rad,
            b.l10_hours(rpm),
            b.equivalent_load_n
        );

        let quantities = [
            ("f_x", f.x),
            ("f_y", f.y),
            ("f_z", b.axial_natural_frequency_hz),
            ("k_θ", b.tilting_stiffness_n_m_per_rad),
            ("L10", b.l10_hours(rpm)),
            ("P", b.equivalent_load_n),
        ];
        for (label, value) in quantities {
            for n in stated(&text, label) {
                assert_eq!(
                    as_written(value, &n),
                    n,
                    "step {} ({}): {label} = {n} in the text, {value} in the model",
                    i + 1,
                    step.title
                );
            }
        }
        for must in ["f_x", "k_θ"] {
            assert!(
                !stated(&text, must).is_empty(),
                "step {} states no {must}",
                i + 1
            );
        }
        // "N of the M balls" is the static state's count.
        let count = format!("{loaded} of the {balls} balls");
        let all = format!("all {balls} balls");
        assert!(
            text.contains(&count)
                || (loaded == balls && text.contains(&all))
                || !text.contains(" balls"),
            "step {}: the text's ball count, the model has {loaded} of {balls}",
            i + 1
        );
    }
}
