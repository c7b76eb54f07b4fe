//! Field-by-field validation of a [`ScenarioFile`] into a [`Scenario`].
//!
//! Each check names the key, the value and the allowed range, all read from the one parameter
//! table ([`super::params`]). All problems are collected so that a user fixes a file in one
//! pass. The physical feasibility checks need a model; [`feasibility_violations`] maps their
//! typed errors to the keys that set them.

use std::fmt;

use super::Scenario;
use super::file::{GeometryFile, MaterialSpec, ScenarioFile};
use super::params::{self, Key, Param, fmt_num};
use crate::bearing::{
    Assembly, Defect, DefectKind, Geometry, Material, MaterialSet, MaterialTable, Shaft,
};
use crate::physics::PhysicsError;

/// Tolerance for the consistency of optional raceway diameters with the pitch diameter, ball
/// diameter and clearance, m. One micrometre: an order finer than the 0.01 mm resolution of the
/// seed's Table 1, so only a real inconsistency trips it.
pub const RACEWAY_TOLERANCE_M: f64 = 1e-6;

/// One problem with one key.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Dotted key path, e.g. `geometry.ball_count` (empty for the whole file).
    pub key: String,
    /// The value as given (empty where there is none, e.g. an unknown key).
    pub value: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Violation {
    /// A violation.
    pub fn new(
        key: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.key.is_empty(), self.value.is_empty()) {
            (true, _) => write!(f, "{}", self.message),
            (false, true) => write!(f, "{}: {}", self.key, self.message),
            (false, false) => write!(f, "{} = {}: {}", self.key, self.value, self.message),
        }
    }
}

/// Why a validated file's model could not be built, at the key that explains it. Only the
/// axial model's static solution can fail there (docs/model.md §7): no balance under the loads is
/// an overload, named at the largest load; anything else at the key that asked for the axial
/// model.
pub(super) fn model_violation(file: &ScenarioFile, s: &Scenario, e: &PhysicsError) -> Violation {
    let message = format!("the bearing model cannot be built: {e}");
    if !crate::physics::axial::applies(&s.assembly) {
        return Violation::new("", "", message);
    }
    let sh = &file.shaft;
    let g = &file.geometry;
    let (key, value) = match e {
        PhysicsError::NoEquilibrium(m)
            if file.operation.speed_effects && m.contains("centrifugal") =>
        {
            (Key::ShaftSpeedRpm, file.operation.shaft_speed_rpm)
        }
        PhysicsError::NoEquilibrium(_) => [
            (Key::LoadXN, sh.load_x_n),
            (Key::LoadYN, sh.load_y_n),
            (Key::LoadZN, sh.load_z_n),
            (Key::PreloadN, sh.preload_n),
        ]
        .into_iter()
        .fold((Key::LoadXN, sh.load_x_n), |best, (k, v)| {
            if v.abs() > best.1.abs() { (k, v) } else { best }
        }),
        _ if g.contact_angle_deg != 0.0 => (Key::ContactAngleDeg, g.contact_angle_deg),
        _ if g.radial_clearance_m != 0.0 => (Key::RadialClearanceM, g.radial_clearance_m),
        _ => (Key::InnerGrooveRadiusM, g.inner_groove_radius_m),
    };
    Violation::new(key.name(), fmt_num(value), message)
}

/// The axial load, preload, arrangement and contact angle together (docs/model.md §7).
fn check_mounting(c: &mut Checker, file: &ScenarioFile) {
    let g = &file.geometry;
    let sh = &file.shaft;
    let pair = g.arrangement.is_pair();
    if sh.preload_n > 0.0 && !pair {
        c.push(
            Key::PreloadN,
            fmt_num(sh.preload_n),
            "preloads a pair: set geometry.arrangement = \"back-to-back\" or \"face-to-face\", \
             or 0 for a single bearing",
        );
    }
    if let Some(l) = g.row_spacing_m
        && !pair
    {
        c.push(
            Key::RowSpacingM,
            fmt_num(l),
            "spaces a pair's two rows: set geometry.arrangement = \"back-to-back\" or \
             \"face-to-face\", or leave it out for a single bearing",
        );
    }
    if g.contact_angle_deg > 0.0 && !pair && !(sh.load_z_n > 0.0) {
        c.push(
            Key::LoadZN,
            fmt_num(sh.load_z_n),
            format!(
                "must be positive: a single angular-contact bearing (geometry.contact_angle_deg \
                 = {}) carries axial load one way only and needs some to seat its balls; or \
                 mount a pair (geometry.arrangement = \"back-to-back\")",
                fmt_num(g.contact_angle_deg)
            ),
        );
    }
    let axial = sh.load_z_n != 0.0
        || sh.preload_n != 0.0
        || pair
        || g.contact_angle_deg != 0.0
        || file.operation.speed_effects;
    if file.operation.axial_freedom && !axial {
        c.push(
            "operation.axial_freedom",
            "true",
            "needs an axial model: an axial load (shaft.load_z_n), a preload, a pair or a \
             contact angle (a deep-groove bearing with none of them has no axial stiffness at \
             its static position, and the shaft would drift along its axis)",
        );
    }
    if axial && file.contact.model != crate::bearing::ContactModelKind::Hertz {
        // Named at the key that asks for the axial model (contact.model is not a numeric key).
        let (key, value) = if g.contact_angle_deg != 0.0 {
            (Key::ContactAngleDeg, g.contact_angle_deg)
        } else if file.operation.speed_effects {
            (Key::ShaftSpeedRpm, file.operation.shaft_speed_rpm)
        } else if sh.load_z_n != 0.0 {
            (Key::LoadZN, sh.load_z_n)
        } else {
            (Key::PreloadN, sh.preload_n)
        };
        c.push(
            key,
            fmt_num(value),
            format!(
                "needs contact.model = \"hertz\" (not \"{}\"): an axial load, a preload, a \
                 pair or a contact angle use the Hertz law, the elasto-plastic laws are radial only",
                file.contact.model.as_str()
            ),
        );
    }
}

/// The relations between the `[signal]` keys and the step (their ranges are checked already).
fn check_signal(c: &mut Checker, file: &ScenarioFile) {
    let sg = &file.signal;
    let dt = file.solver.time_step_s;
    if sg.housing_mass_kg > 0.0 && !(sg.housing_stiffness_n_per_m > 0.0) {
        c.push(
            Key::HousingStiffnessNPerM,
            fmt_num(sg.housing_stiffness_n_per_m),
            "must be positive when signal.housing_mass_kg > 0 (a housing needs a support)",
        );
    }
    if sg.housing_mass_kg > 0.0 && sg.housing_stiffness_n_per_m > 0.0 && dt > 0.0 {
        let f = (sg.housing_stiffness_n_per_m / sg.housing_mass_kg).sqrt() / std::f64::consts::TAU;
        if f * 20.0 * dt > 1.0 {
            c.push(
                Key::HousingStiffnessNPerM,
                fmt_num(sg.housing_stiffness_n_per_m),
                format!(
                    "puts the housing's natural frequency at {} Hz, which the step {} s does not \
                     resolve (20 steps a period: at most {} Hz); lower it, raise \
                     signal.housing_mass_kg or use a finer solver.time_step_s",
                    fmt_num(f),
                    fmt_num(dt),
                    fmt_num(1.0 / (20.0 * dt))
                ),
            );
        }
    }
    // A scenario that leaves `[signal]` as it is (the paper's presets at a coarse step) is not
    // refused for a sensor it does not use; `diagnose` checks the rate when it simulates one.
    if !sg.is_default()
        && let Some(v) = sensor_rate_violation(sg.sensor_rate_hz, dt)
    {
        c.out.push(v);
    }
    if sg.resonance_hz > 0.0 && sg.resonance_hz.is_finite() {
        if sg.resonance_hz > 0.4 * sg.sensor_rate_hz {
            c.push(
                Key::ResonanceHz,
                fmt_num(sg.resonance_hz),
                format!(
                    "must be below 0.4 × signal.sensor_rate_hz = {} Hz, or the sensor would \
                     not see it",
                    fmt_num(0.4 * sg.sensor_rate_hz)
                ),
            );
        }
        if dt > 0.0 && sg.resonance_hz * 20.0 * dt > 1.0 {
            c.push(
                Key::ResonanceHz,
                fmt_num(sg.resonance_hz),
                format!(
                    "is not resolved by the step {} s (20 steps a period: at most {} Hz); use a \
                     finer solver.time_step_s",
                    fmt_num(dt),
                    fmt_num(1.0 / (20.0 * dt))
                ),
            );
        }
    }
}

/// The sensor-rate rule, the one place it is written: the sensor samples the integrated
/// signal, so its rate `rate_hz` may be at most half the integration rate 1/`time_step_s`
/// (a finite rate over a positive step; anything else is the range checks' business).
pub fn sensor_rate_violation(rate_hz: f64, time_step_s: f64) -> Option<Violation> {
    (rate_hz.is_finite() && time_step_s > 0.0 && rate_hz * 2.0 * time_step_s > 1.0 + 1e-9).then(
        || {
            Violation::new(
                Key::SensorRateHz,
                fmt_num(rate_hz),
                format!(
                    "must be at most half the integration rate, 1/(2 dt) = {} Hz; use a finer \
                     {} or a lower {}",
                    fmt_num(0.5 / time_step_s),
                    Key::TimeStepS,
                    Key::SensorRateHz
                ),
            )
        },
    )
}

#[derive(Default)]
struct Checker {
    out: Vec<Violation>,
}

impl Checker {
    fn push(
        &mut self,
        key: impl Into<String>,
        value: impl fmt::Display,
        message: impl Into<String>,
    ) {
        self.out
            .push(Violation::new(key, value.to_string(), message.into()));
    }

    /// Checks one table parameter of `t` (key `prefix` + its key) against its range for ball
    /// diameter `d_m`; an absent optional key passes. Returns whether it passed.
    fn param<T>(&mut self, prefix: &str, p: &Param<T>, t: &T, d_m: Option<f64>) -> bool {
        let Some(v) = (p.get)(t) else { return true };
        let key = format!("{prefix}{}", p.key);
        let range = p.range_text(d_m);
        if !v.is_finite() {
            self.push(
                &key,
                fmt_num(v),
                format!("must be a finite number in {range}"),
            );
            return false;
        }
        let lo = p.lo.resolve(d_m, true);
        let hi = p.hi.resolve(d_m, false);
        if !lo.admits(v, true) && !p.below.is_empty() {
            let bound = lo.value().map(fmt_num).unwrap_or_default();
            self.push(&key, fmt_num(v), p.below.replace("{bound}", &bound));
            return false;
        }
        if !(lo.admits(v, true) && hi.admits(v, false)) {
            self.push(&key, fmt_num(v), format!("must be in {range}"));
            return false;
        }
        true
    }

    /// Checks the table parameter `key` of the scenario.
    fn key(&mut self, file: &ScenarioFile, key: Key, d_m: Option<f64>) -> bool {
        self.param("", key.param(), file, d_m)
    }
}

fn resolve_material(
    c: &mut Checker,
    key: &str,
    spec: &MaterialSpec,
    table: &MaterialTable,
) -> Option<Material> {
    let m = match spec {
        MaterialSpec::Named(name) => match table.get(name) {
            Some(m) => m.clone(),
            None => {
                c.push(
                    key,
                    format!("\"{name}\""),
                    format!(
                        "unknown material; the table has: {} (or give an inline table)",
                        table.names()
                    ),
                );
                return None;
            }
        },
        MaterialSpec::Inline(p) => Material {
            name: "inline".into(),
            props: p.clone(),
            description: "typed into the scenario".into(),
            source: "scenario file".into(),
        },
    };
    let prefix = format!("{key}.");
    let mut ok = true;
    for p in params::MATERIAL {
        ok &= c.param(&prefix, p, &m.props, None);
    }
    ok.then_some(m)
}

/// Validates every field and the relations between fields (no physics).
pub(super) fn validate_fields(
    file: &ScenarioFile,
    table: &MaterialTable,
) -> Result<Scenario, Vec<Violation>> {
    let mut c = Checker::default();
    let g = &file.geometry;

    // --- geometry ---
    let d_ok = c.key(file, Key::BallDiameterM, None);
    let d = d_ok.then_some(g.ball_diameter_m);
    let dm_ok = c.key(file, Key::PitchDiameterM, d);
    let cr_ok = c.key(file, Key::RadialClearanceM, d);
    if d_ok && dm_ok && cr_ok {
        let min_dm = g.ball_diameter_m + g.radial_clearance_m;
        if g.pitch_diameter_m <= min_dm {
            c.push(
                Key::PitchDiameterM,
                fmt_num(g.pitch_diameter_m),
                format!(
                    "must exceed ball_diameter_m + radial_clearance_m = {} m so that the inner \
                     raceway diameter d_m − D − c_r is positive",
                    fmt_num(min_dm)
                ),
            );
        }
    }
    c.key(file, Key::InnerGrooveRadiusM, d);
    c.key(file, Key::OuterGrooveRadiusM, d);
    let z_ok = if g.ball_count < 3 {
        c.push(
            Key::BallCount,
            g.ball_count,
            "must be at least 3 (fewer balls cannot centre the shaft)",
        );
        false
    } else if g.ball_count > 100 {
        c.push(Key::BallCount, g.ball_count, "must be at most 100");
        false
    } else {
        true
    };
    if z_ok && d_ok && dm_ok {
        let z = g.ball_count as f64;
        let spacing = g.pitch_diameter_m * (std::f64::consts::PI / z).sin();
        if spacing <= g.ball_diameter_m {
            let max_z = (std::f64::consts::PI
                / (g.ball_diameter_m / g.pitch_diameter_m).min(1.0).asin())
            .ceil() as i64
                - 1;
            c.push(
                Key::BallCount,
                g.ball_count,
                format!(
                    "{} balls of {} m overlap on a pitch circle of {} m (centre spacing {} m); \
                     at most {} fit",
                    g.ball_count,
                    fmt_num(g.ball_diameter_m),
                    fmt_num(g.pitch_diameter_m),
                    fmt_num(spacing),
                    max_z.max(0)
                ),
            );
        }
    }
    c.key(file, Key::ContactAngleDeg, d);
    let bore_ok = c.key(file, Key::BoreDiameterM, d);
    let od_ok = c.key(file, Key::OutsideDiameterM, d);
    c.key(file, Key::WidthM, d);
    c.key(file, Key::InnerRacewayDiameterM, d);
    c.key(file, Key::OuterRacewayDiameterM, d);
    let geometry_ok = c.out.is_empty();
    if geometry_ok {
        let di = g.pitch_diameter_m - g.ball_diameter_m - g.radial_clearance_m;
        let do_ = g.pitch_diameter_m + g.ball_diameter_m + g.radial_clearance_m;
        if let (true, Some(bore)) = (bore_ok, g.bore_diameter_m)
            && bore >= di
        {
            c.push(
                Key::BoreDiameterM,
                fmt_num(bore),
                format!(
                    "must be smaller than the inner raceway diameter d_m − D − c_r = {} m",
                    fmt_num(di)
                ),
            );
        }
        if let (true, Some(od)) = (od_ok, g.outside_diameter_m)
            && od <= do_
        {
            c.push(
                Key::OutsideDiameterM,
                fmt_num(od),
                format!(
                    "must be larger than the outer raceway diameter d_m + D + c_r = {} m",
                    fmt_num(do_)
                ),
            );
        }
        check_raceways(&mut c, g);
    }

    // --- materials ---
    let inner = resolve_material(
        &mut c,
        "materials.inner_race",
        &file.materials.inner_race,
        table,
    );
    let outer = resolve_material(
        &mut c,
        "materials.outer_race",
        &file.materials.outer_race,
        table,
    );
    let ball = resolve_material(&mut c, "materials.ball", &file.materials.ball, table);

    // --- shaft, operation, solver ---
    for &key in Key::ALL
        .iter()
        .filter(|k| !k.name().starts_with("geometry."))
    {
        c.key(file, key, d);
    }
    check_signal(&mut c, file);
    check_mounting(&mut c, file);

    // --- defects ---
    let mut defects = Vec::new();
    for (i, df) in file.defects.iter().enumerate() {
        let prefix = format!("defect.{i}.");
        let mut ok = true;
        for p in params::DEFECT {
            ok &= c.param(&prefix, p, df, d);
        }
        let ball = match (df.kind, df.ball) {
            (DefectKind::Ball, Some(b)) => {
                if b < 0 || (z_ok && b >= g.ball_count) {
                    c.push(
                        format!("{prefix}ball"),
                        b,
                        format!("must be a ball index in [0, {}]", g.ball_count.max(1) - 1),
                    );
                    ok = false;
                    0
                } else {
                    b as usize
                }
            }
            (DefectKind::Ball, None) => 0,
            (_, Some(b)) => {
                c.push(
                    format!("{prefix}ball"),
                    b,
                    "applies only to kind = \"ball\"; remove it for a race defect",
                );
                ok = false;
                0
            }
            (_, None) => 0,
        };
        if ok {
            defects.push(Defect {
                kind: df.kind,
                angle_rad: df.angle_deg.to_radians(),
                width_rad: df.width_deg.to_radians(),
                depth_m: df.depth_m,
                profile: df.profile,
                ball,
            });
        }
    }

    let (Some(inner), Some(outer), Some(ball)) = (inner, outer, ball) else {
        return Err(c.out);
    };
    if !c.out.is_empty() {
        return Err(c.out);
    }
    let s = &file.shaft;
    let o = &file.operation;
    Ok(Scenario {
        name: file.name.clone(),
        description: file.description.clone(),
        assembly: Assembly {
            geometry: Geometry {
                ball_diameter_m: g.ball_diameter_m,
                pitch_diameter_m: g.pitch_diameter_m,
                inner_groove_radius_m: g.inner_groove_radius_m,
                outer_groove_radius_m: g.outer_groove_radius_m,
                ball_count: g.ball_count as usize,
                contact_angle_rad: g.contact_angle_deg.to_radians(),
                radial_clearance_m: g.radial_clearance_m,
                bore_diameter_m: g.bore_or_default_m(),
                outside_diameter_m: g.outside_or_default_m(),
                width_m: g.width_or_default_m(),
                arrangement: g.arrangement,
                row_spacing_m: if g.arrangement.is_pair() {
                    g.row_spacing_or_default_m()
                } else {
                    0.0
                },
            },
            materials: MaterialSet {
                inner_race: inner,
                outer_race: outer,
                ball,
            },
            contact_model: file.contact.model,
            defects,
            shaft: Shaft {
                mass_kg: s.mass_kg,
                damping_n_s_per_m: s.damping_n_s_per_m,
                load_x_n: s.load_x_n,
                load_y_n: s.load_y_n,
                load_z_n: s.load_z_n,
                preload_n: s.preload_n,
                gravity_m_s2: s.gravity_m_s2,
                support_stiffness_n_per_m: s.support_stiffness_n_per_m,
                support_damping_n_s_per_m: s.support_damping_n_s_per_m,
                unbalance_kg_m: s.unbalance_kg_m,
                unbalance_phase_rad: s.unbalance_phase_deg.to_radians(),
            },
            outer_race_speed_rpm: o.outer_race_speed_rpm,
            time_step_s: file.solver.time_step_s,
            slip: crate::bearing::Slip {
                fraction: file.signal.slip_fraction,
                seed: file.signal.seed as u64,
            },
            speed_effects_rpm: o.speed_effects.then_some(o.shaft_speed_rpm),
            axial_freedom: o.axial_freedom,
        },
        shaft_speed_rpm: o.shaft_speed_rpm,
        reproduces: file.reproduces,
        sensor: crate::bearing::Sensor {
            housing_mass_kg: file.signal.housing_mass_kg,
            housing_stiffness_n_per_m: file.signal.housing_stiffness_n_per_m,
            housing_damping_ratio: file.signal.housing_damping_ratio,
            resonance_hz: file.signal.resonance_hz,
            resonance_damping_ratio: file.signal.resonance_damping_ratio,
            noise_snr_db: file.signal.noise_snr_db,
            noise_rms_m_s2: file.signal.noise_rms_m_s2,
            sample_rate_hz: file.signal.sensor_rate_hz,
            seed: file.signal.seed as u64,
        },
    })
}

/// Optional raceway diameters must agree with d_m, D and c_r (docs/model.md §2: the literal Table 1
/// has d_o − d_i = 4.83 mm where two balls need 8.52 mm).
fn check_raceways(c: &mut Checker, g: &GeometryFile) {
    let di_expected = g.pitch_diameter_m - g.ball_diameter_m - g.radial_clearance_m;
    let do_expected = g.pitch_diameter_m + g.ball_diameter_m + g.radial_clearance_m;
    let finite = [g.inner_raceway_diameter_m, g.outer_raceway_diameter_m]
        .iter()
        .all(|v| v.is_none_or(|v| v.is_finite() && v > 0.0));
    if !finite {
        return;
    }
    if let (Some(di), Some(do_)) = (g.inner_raceway_diameter_m, g.outer_raceway_diameter_m) {
        let gap = do_ - di;
        let need = 2.0 * g.ball_diameter_m + 2.0 * g.radial_clearance_m;
        if (gap - need).abs() > RACEWAY_TOLERANCE_M {
            c.push(
                Key::OuterRacewayDiameterM,
                fmt_num(do_),
                format!(
                    "inconsistent with geometry.inner_raceway_diameter_m = {}: d_o − d_i = {:.3} mm \
                     but two balls plus clearance need 2 D + 2 c_r = {:.3} mm. (The seed paper's \
                     Table 1 lists 23.58 and 28.41 mm, which do not fit its 4.26 mm balls; ballpass \
                     keeps D, Z, the groove radii and d_m = (23.58 + 28.41)/2 mm = 25.995 mm and \
                     derives the raceways: remove both raceway keys and give pitch_diameter_m, \
                     see the README, 'Table 1'.)",
                    fmt_num(di),
                    gap * 1e3,
                    need * 1e3
                ),
            );
            return;
        }
    }
    if let Some(di) = g.inner_raceway_diameter_m
        && (di - di_expected).abs() > RACEWAY_TOLERANCE_M
    {
        c.push(
            Key::InnerRacewayDiameterM,
            fmt_num(di),
            format!(
                "must equal pitch_diameter_m − ball_diameter_m − radial_clearance_m = {} m \
                 (within 1 µm), or be omitted",
                fmt_num(di_expected)
            ),
        );
    }
    if let Some(do_) = g.outer_raceway_diameter_m
        && (do_ - do_expected).abs() > RACEWAY_TOLERANCE_M
    {
        c.push(
            Key::OuterRacewayDiameterM,
            fmt_num(do_),
            format!(
                "must equal pitch_diameter_m + ball_diameter_m + radial_clearance_m = {} m \
                 (within 1 µm), or be omitted",
                fmt_num(do_expected)
            ),
        );
    }
}

/// The keys behind a failed feasibility check, with the check's numbers.
pub(super) fn feasibility_violations(e: &PhysicsError, s: &Scenario) -> Vec<Violation> {
    let shaft = &s.assembly.shaft;
    match e {
        PhysicsError::Overload { .. } => {
            let (key, v) = if shaft.load_y_n.abs() > shaft.force_x_n().abs() {
                (Key::LoadYN, shaft.load_y_n)
            } else {
                (Key::LoadXN, shaft.load_x_n)
            };
            let text = e.to_string();
            let detail = text.strip_prefix("overload: ").unwrap_or(&text);
            vec![Violation::new(
                key,
                fmt_num(v),
                format!(
                    "{detail} (the load is set by shaft.mass_kg × shaft.gravity_m_s2, \
                     shaft.load_x_n and shaft.load_y_n; the stiffness by materials.* and the \
                     geometry; shaft.support_stiffness_n_per_m shares the load)"
                ),
            )]
        }
        PhysicsError::TimeStepTooCoarse {
            time_step_s,
            max_s,
            period_s,
            natural_frequency_hz,
            steps_per_period,
            damping_limited: false,
        } => vec![Violation::new(
            Key::TimeStepS,
            fmt_num(*time_step_s),
            format!(
                "too coarse: {} is {} s ({natural_frequency_hz:.1} Hz); RK4 needs at least \
                 {steps_per_period} steps per period, so the step must be at most {} s",
                if *steps_per_period < crate::physics::feasibility::STEPS_PER_PERIOD_MIN {
                    "the period of the stiffest contact state (half the balls at the contact \
                     model's deflection limit, as impacts reach)"
                } else {
                    "the linearised natural period at static equilibrium"
                },
                fmt_num(*period_s),
                fmt_num(*max_s)
            ),
        )],
        PhysicsError::TimeStepTooCoarse {
            time_step_s,
            max_s,
            natural_frequency_hz,
            steps_per_period,
            damping_limited: true,
            ..
        } => vec![Violation::new(
            Key::TimeStepS,
            fmt_num(*time_step_s),
            format!(
                "too coarse for the damping: with c + c_s = {} N·s/m on M = {} kg the fastest \
                 mode is overdamped and decays at {} 1/s; RK4 needs at least {steps_per_period} \
                 steps per 2π of that rate, so the step must be at most {} s (or lower \
                 shaft.damping_n_s_per_m / shaft.support_damping_n_s_per_m)",
                fmt_num(
                    s.assembly.shaft.damping_n_s_per_m + s.assembly.shaft.support_damping_n_s_per_m
                ),
                fmt_num(s.assembly.shaft.mass_kg),
                fmt_num(natural_frequency_hz * std::f64::consts::TAU),
                fmt_num(*max_s)
            ),
        )],
        PhysicsError::DefectOverload {
            defect,
            depth_m,
            deflection_m,
            max_deflection_m,
        } => {
            let given = s
                .assembly
                .defects
                .get(*defect)
                .map_or(*depth_m, |d| d.depth_m);
            vec![Violation::new(
                format!("defect.{defect}.depth_m"),
                fmt_num(given),
                format!(
                    "a ball in this defect (an effective drop of {} µm, the depth limited by \
                     the defect's length) leaves the other balls deflecting {} µm under the \
                     static load, beyond the contact model's limit of {} µm (2 % of the ball \
                     diameter): make it shallower or shorter (defect.{defect}.width_deg), or \
                     lower the load",
                    fmt_num(depth_m * 1e6),
                    if deflection_m.is_finite() {
                        fmt_num(deflection_m * 1e6)
                    } else {
                        "unbounded".into()
                    },
                    fmt_num(max_deflection_m * 1e6)
                ),
            )]
        }
        PhysicsError::StepTooCoarseForSpeed { max_s, .. } => vec![Violation::new(
            Key::TimeStepS,
            fmt_num(s.assembly.time_step_s),
            format!(
                "{e}; use solver.time_step_s ≤ {} s or a lower operation.shaft_speed_rpm",
                fmt_num(*max_s)
            ),
        )],
        PhysicsError::UnbalanceOverload { .. } => vec![Violation::new(
            Key::UnbalanceKgM,
            fmt_num(shaft.unbalance_kg_m),
            format!(
                "{e}: lower shaft.unbalance_kg_m or operation.shaft_speed_rpm, or carry less \
                 static load (shaft.mass_kg, shaft.load_x_n, shaft.load_y_n)"
            ),
        )],
        PhysicsError::Model(msg) => vec![Violation::new(
            Key::ShaftMassKg,
            fmt_num(s.assembly.shaft.mass_kg),
            format!("{msg}; choose a mass and stiffness whose natural frequencies are finite"),
        )],
        PhysicsError::NoEquilibrium(msg) => vec![Violation::new(
            Key::LoadXN,
            fmt_num(shaft.load_x_n),
            format!(
                "{msg}: the static load (shaft.mass_kg, shaft.gravity_m_s2, shaft.load_x_n, \
                 shaft.load_y_n) cannot be balanced by this bearing (materials.*, geometry)"
            ),
        )],
        other => vec![Violation::new(Key::ShaftMassKg, "", other.to_string())],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file() -> ScenarioFile {
        ScenarioFile::default_preset().expect("preset")
    }

    fn violations(f: &ScenarioFile) -> Vec<Violation> {
        let table = MaterialTable::builtin().expect("table");
        validate_fields(f, &table).err().unwrap_or_default()
    }

    /// The shipped default preset is valid and maps to SI.
    #[test]
    fn the_default_preset_validates() {
        let table = MaterialTable::builtin().expect("table");
        let s = validate_fields(&file(), &table).expect("valid");
        assert_eq!(s.assembly.geometry.ball_count, 10);
        assert_eq!(s.assembly.geometry.contact_angle_rad, 0.0);
        assert_eq!(s.shaft_speed_rpm, 3050.0);
        assert_eq!(s.assembly.materials.ball.name, "AISI52100");
    }

    /// Each violation names its key, its value and the table's range.
    #[test]
    fn out_of_range_values_name_key_value_and_range() {
        let mut f = file();
        f.shaft.mass_kg = -1.0;
        f.geometry.radial_clearance_m = 1e-3;
        f.solver.time_step_s = f64::NAN;
        let v = violations(&f);
        let text: Vec<String> = v.iter().map(|v| v.to_string()).collect();
        assert!(
            text.contains(&"shaft.mass_kg = -1: must be in [1e-6, 10000] kg".to_string()),
            "{text:?}"
        );
        assert!(
            text.contains(
                &"geometry.radial_clearance_m = 0.001: must be in [0, 4.26e-4] m (at most a \
                  tenth of the ball diameter)"
                    .to_string()
            ),
            "{text:?}"
        );
        assert!(
            text.contains(
                &"solver.time_step_s = nan: must be a finite number in [1e-8, 0.001] s".to_string()
            ),
            "{text:?}"
        );
        assert_eq!(v.len(), 3, "{text:?}");
    }

    /// A D-relative bound falls back when D itself is invalid, and is not reported twice.
    #[test]
    fn bounds_relative_to_an_invalid_ball_diameter() {
        let mut f = file();
        f.geometry.ball_diameter_m = 0.0;
        let v = violations(&f);
        assert!(v.iter().any(|v| v.key == "geometry.ball_diameter_m"));
        // With D unknown, the grooves and clearance are only checked for sign: no violation.
        assert!(
            !v.iter()
                .any(|v| v.key.contains("groove") || v.key.contains("clearance"))
        );
    }

    #[test]
    fn groove_tighter_than_the_ball_has_its_own_message() {
        let mut f = file();
        f.geometry.inner_groove_radius_m = 0.002;
        let v = violations(&f);
        assert_eq!(v.len(), 1);
        assert!(
            v[0].message
                .contains("larger than the ball radius 0.00213 m"),
            "{}",
            v[0]
        );
    }

    #[test]
    fn defect_fields_are_checked_with_their_index() {
        let mut f = file();
        f.defects.push(crate::scenario::DefectFile {
            kind: DefectKind::Outer,
            angle_deg: 0.0,
            width_deg: 200.0,
            depth_m: 1e-5,
            profile: Default::default(),
            ball: Some(3),
        });
        let text: Vec<String> = violations(&f).iter().map(|v| v.to_string()).collect();
        assert!(
            text.iter()
                .any(|t| t.starts_with("defect.0.width_deg = 200: must be in (0, 90]")),
            "{text:?}"
        );
        assert!(
            text.iter()
                .any(|t| t.starts_with("defect.0.ball = 3: applies only to kind")),
            "{text:?}"
        );
    }

    #[test]
    fn numbers_format_compactly() {
        for (v, s) in [
            (0.00426, "0.00426"),
            (5e-6, "5e-6"),
            (10000.0, "10000"),
            (2.35405e-4, "2.35405e-4"),
            (1e7, "1e7"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(fmt_num(v), s);
        }
    }
}
