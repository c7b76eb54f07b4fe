//! Validation is closed, coverage-guided: edits of the default preset — any numeric
//! key set to any number (raw bits, in range, at and just past the range's ends), any material,
//! contact law and defects — are validated with the full feasibility check. A refusal names the
//! keys; an accepted case builds its model and runs 2 000 steps from its static equilibrium at
//! its speed; a divergence that vanishes at a quarter of the step is a validation bug (the
//! time-step check let it through). A physical stop (a ball past the contact limit in the
//! dynamics) must name the keys.

#![no_main]

use std::sync::Arc;

use arbitrary::Arbitrary;
use ballpass::bearing::{ContactModelKind, DefectKind, DefectProfile};
use ballpass::physics::{BearingModel, Simulation};
use ballpass::scenario::params::{self, Bound, Param};
use ballpass::scenario::{DefectFile, MaterialSpec, Scenario, ScenarioFile};
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

const MATERIALS: &[&str] = &[
    "POM",
    "PA66",
    "PEEK",
    "PP",
    "PTFE",
    "PVDF",
    "UHMWPE",
    "AISI52100",
    "AISI316",
    "soda-lime-glass",
    "Si3N4",
    "alumina",
];

/// How a number is drawn.
#[derive(Arbitrary, Debug)]
enum Value {
    /// Any f64 bit pattern: NaN, infinities, subnormals, negatives.
    Raw(f64),
    /// Log-uniform (or uniform where the range touches zero) inside the range, u in [0, 1].
    Inside(u16),
    /// The low end, the high end, or just past either (relative 1e-9).
    Edge(u8),
}

#[derive(Arbitrary, Debug)]
struct Edit {
    param: u8,
    value: Value,
}

#[derive(Arbitrary, Debug)]
struct Defect {
    kind: u8,
    angle: Value,
    width: Value,
    depth: Value,
    half_sine: bool,
    ball: u8,
}

#[derive(Arbitrary, Debug)]
struct Case {
    edits: Vec<Edit>,
    materials: [u8; 3],
    law: u8,
    defects: Vec<Defect>,
}

fn bounds<T>(p: &Param<T>, d_m: f64) -> (f64, f64) {
    let v = |b: Bound, low: bool| b.resolve(Some(d_m), low).value();
    let lo = v(p.lo, true).unwrap_or(-1e6);
    let hi = v(p.hi, false).unwrap_or(1e6);
    (lo, hi)
}

fn draw<T>(p: &Param<T>, d_m: f64, value: &Value) -> f64 {
    let (lo, hi) = bounds(p, d_m);
    match *value {
        Value::Raw(v) => v,
        Value::Inside(u) => {
            let u = f64::from(u) / f64::from(u16::MAX);
            if lo > 0.0 && hi > 0.0 {
                (lo.ln() + u * (hi.ln() - lo.ln())).exp()
            } else {
                lo + u * (hi - lo)
            }
        }
        Value::Edge(e) => {
            let past = |b: f64, s: f64| b + s * 1e-9 * b.abs().max(1e-300);
            match e % 4 {
                0 => lo,
                1 => hi,
                2 => past(lo, -1.0),
                _ => past(hi, 1.0),
            }
        }
    }
}

/// Outcome counts, printed every 1 000 cases when BALLPASS_FUZZ_STATS is set (to see that the
/// accepted share is not negligible).
static COUNTS: [std::sync::atomic::AtomicU64; 3] =
    [const { std::sync::atomic::AtomicU64::new(0) }; 3];

fn count(i: usize) {
    use std::sync::atomic::Ordering::Relaxed;
    COUNTS[i].fetch_add(1, Relaxed);
    let total: u64 = COUNTS.iter().map(|c| c.load(Relaxed)).sum();
    if total % 1000 == 0 && std::env::var_os("BALLPASS_FUZZ_STATS").is_some() {
        let [r, a, s] = [0, 1, 2].map(|k| COUNTS[k].load(Relaxed));
        eprintln!("cases {total}: refused {r}, accepted and ran {a}, physical stops {s}");
    }
}

fn runs(model: Arc<BearingModel>, start: [f64; 2], rpm: f64, steps: usize) -> Result<(), String> {
    let mut sim = Simulation::with_displacement(model, start[0], start[1]);
    sim.set_shaft_speed_rpm(rpm);
    sim.run(steps, |_| {}).map_err(|e| e.to_string())
}

fuzz_target!(|case: Case| {
    let Ok(mut f) = ScenarioFile::default_preset() else {
        return;
    };
    f.reproduces = None;
    for e in case.edits.iter().take(12) {
        let p = &params::SCENARIO[usize::from(e.param) % params::SCENARIO.len()];
        let d = f.geometry.ball_diameter_m;
        (p.set)(&mut f, draw(p, d, &e.value));
    }
    let m = |i: usize| {
        MaterialSpec::Named(MATERIALS[usize::from(case.materials[i]) % MATERIALS.len()].into())
    };
    f.materials.inner_race = m(0);
    f.materials.outer_race = m(1);
    f.materials.ball = m(2);
    f.contact.model = ContactModelKind::ALL[usize::from(case.law) % ContactModelKind::ALL.len()];
    let d = f.geometry.ball_diameter_m;
    let param = |key: &str| params::DEFECT.iter().find(|p| p.key == key);
    f.defects = case
        .defects
        .iter()
        .take(3)
        .map(|x| {
            let kind =
                [DefectKind::Outer, DefectKind::Inner, DefectKind::Ball][usize::from(x.kind) % 3];
            let pick =
                |key: &str, v: &Value, default: f64| param(key).map_or(default, |p| draw(p, d, v));
            DefectFile {
                kind,
                angle_deg: pick("angle_deg", &x.angle, 0.0),
                width_deg: pick("width_deg", &x.width, 2.0),
                depth_m: pick("depth_m", &x.depth, 20e-6),
                profile: if x.half_sine {
                    DefectProfile::HalfSine
                } else {
                    DefectProfile::Rectangular
                },
                ball: (kind == DefectKind::Ball).then_some(i64::from(x.ball)),
            }
        })
        .collect();
    let checked = match Scenario::check(&f, "fuzz") {
        Err(e) => {
            common::check_refusal_names_keys(&e);
            count(0);
            return;
        }
        Ok(c) => c,
    };
    let model = Arc::new(checked.model);
    let eq = checked.equilibrium.static_deflection_m;
    let rpm = checked.scenario.shaft_speed_rpm;
    if let Err(e) = runs(Arc::clone(&model), [eq.x, eq.y], rpm, 2_000) {
        let quarter = Arc::new(model.with_time_step_s(model.time_step_s / 4.0));
        match runs(quarter, [eq.x, eq.y], rpm, 8_000) {
            Ok(()) => {
                panic!("accepted but diverged numerically (it vanishes at dt/4): {e}\n{f:#?}")
            }
            Err(_) => {
                assert!(
                    e.contains("limit") && e.contains("shaft.load_x_n"),
                    "a physical stop that names no key: {e}"
                );
                count(2);
            }
        }
    } else {
        count(1);
    }
});
