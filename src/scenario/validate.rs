//! Field-by-field validation of a [`ScenarioFile`] into a [`Scenario`].
//!
//! Each check names the key, the value and the allowed range. All problems are collected so that
//! a user fixes a file in one pass. The time-step check needs the contact stiffness, so it runs
//! last, only when every field is valid.

use std::fmt;

use super::{
    Defect, DefectKind, Geometry, MaterialSet, MaterialSpec, MaterialTable, Scenario, ScenarioFile,
};
use crate::scenario::materials::Material;

/// Tolerance for the consistency of optional raceway diameters with the pitch diameter, ball
/// diameter and clearance, m. One micrometre: an order finer than the 0.01 mm resolution of the
/// seed's Table 1, so only a real inconsistency trips it.
pub const RACEWAY_TOLERANCE_M: f64 = 1e-6;

/// The largest time step allowed, as a fraction of the shortest linearised natural period.
/// RK4 is stable for ω·dt < 2.8 (period/dt > 2.2); 20 steps a period keeps its amplitude error
/// per period below about 0.05 % (the error of RK4 per period scales as (ω dt)^4 / 120 · 2π).
pub const STEPS_PER_PERIOD_MIN: f64 = 20.0;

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

#[derive(Default)]
struct Checker {
    out: Vec<Violation>,
}

/// An interval end.
#[derive(Clone, Copy)]
enum End {
    Open(f64),
    Closed(f64),
    Unbounded,
}

impl Checker {
    fn push(&mut self, key: &str, value: impl fmt::Display, message: impl Into<String>) {
        self.out
            .push(Violation::new(key, value.to_string(), message.into()));
    }

    /// Checks that `v` is finite and within `[lo, hi]` (ends open or closed); `unit` follows the
    /// range in the message.
    fn range(&mut self, key: &str, v: f64, lo: End, hi: End, unit: &str) -> bool {
        let range_text = {
            let l = match lo {
                End::Open(x) => format!("({}", fmt_num(x)),
                End::Closed(x) => format!("[{}", fmt_num(x)),
                End::Unbounded => "(-inf".to_string(),
            };
            let h = match hi {
                End::Open(x) => format!("{})", fmt_num(x)),
                End::Closed(x) => format!("{}]", fmt_num(x)),
                End::Unbounded => "inf)".to_string(),
            };
            format!("{l}, {h}")
        };
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        if !v.is_finite() {
            self.push(
                key,
                fmt_num(v),
                format!("must be a finite number in {range_text}{unit}"),
            );
            return false;
        }
        let lo_ok = match lo {
            End::Open(x) => v > x,
            End::Closed(x) => v >= x,
            End::Unbounded => true,
        };
        let hi_ok = match hi {
            End::Open(x) => v < x,
            End::Closed(x) => v <= x,
            End::Unbounded => true,
        };
        if !(lo_ok && hi_ok) {
            self.push(key, fmt_num(v), format!("must be in {range_text}{unit}"));
            return false;
        }
        true
    }
}

/// Formats a number compactly for messages (`0.00426`, `5e-6`, `inf`).
pub(crate) fn fmt_num(v: f64) -> String {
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
    let p = &m.props;
    let mut ok = c.range(
        &format!("{key}.youngs_modulus_pa"),
        p.youngs_modulus_pa,
        End::Open(0.0),
        End::Closed(1e13),
        "Pa",
    );
    ok &= c.range(
        &format!("{key}.poisson_ratio"),
        p.poisson_ratio,
        End::Open(-1.0),
        End::Open(0.5),
        "",
    );
    ok &= c.range(
        &format!("{key}.yield_strength_pa"),
        p.yield_strength_pa,
        End::Open(0.0),
        End::Closed(1e11),
        "Pa",
    );
    ok &= c.range(
        &format!("{key}.density_kg_m3"),
        p.density_kg_m3,
        End::Open(0.0),
        End::Closed(1e5),
        "kg/m³",
    );
    ok.then_some(m)
}

/// Validates every field; on success runs the stiffness-dependent time-step check.
pub(super) fn validate(
    file: ScenarioFile,
    table: &MaterialTable,
) -> Result<Scenario, Vec<Violation>> {
    let mut c = Checker::default();
    let g = &file.geometry;

    // --- geometry ---
    let d_ok = c.range(
        "geometry.ball_diameter_m",
        g.ball_diameter_m,
        End::Open(0.0),
        End::Closed(1.0),
        "m",
    );
    let dm_ok = c.range(
        "geometry.pitch_diameter_m",
        g.pitch_diameter_m,
        End::Open(0.0),
        End::Closed(10.0),
        "m",
    );
    let cr_ok = if d_ok {
        c.range(
            "geometry.radial_clearance_m",
            g.radial_clearance_m,
            End::Closed(0.0),
            End::Closed(0.1 * g.ball_diameter_m),
            "m (at most a tenth of the ball diameter)",
        )
    } else {
        c.range(
            "geometry.radial_clearance_m",
            g.radial_clearance_m,
            End::Closed(0.0),
            End::Unbounded,
            "m",
        )
    };
    if d_ok && dm_ok && cr_ok {
        let min_dm = g.ball_diameter_m + g.radial_clearance_m;
        if g.pitch_diameter_m <= min_dm {
            c.push(
                "geometry.pitch_diameter_m",
                fmt_num(g.pitch_diameter_m),
                format!(
                    "must exceed ball_diameter_m + radial_clearance_m = {} m so that the inner \
                     raceway diameter d_m − D − c_r is positive",
                    fmt_num(min_dm)
                ),
            );
        }
    }
    for (key, r) in [
        ("geometry.inner_groove_radius_m", g.inner_groove_radius_m),
        ("geometry.outer_groove_radius_m", g.outer_groove_radius_m),
    ] {
        if d_ok {
            let rb = 0.5 * g.ball_diameter_m;
            if r.is_finite() && r <= rb {
                c.push(
                    key,
                    fmt_num(r),
                    format!(
                        "the groove radius must be larger than the ball radius {} m (a groove \
                         tighter than the ball cannot hold it; typical: 0.52 × ball diameter)",
                        fmt_num(rb)
                    ),
                );
            } else {
                c.range(
                    key,
                    r,
                    End::Open(rb),
                    End::Closed(10.0 * g.ball_diameter_m),
                    "m",
                );
            }
        } else {
            c.range(key, r, End::Open(0.0), End::Unbounded, "m");
        }
    }
    let z_ok = if g.ball_count < 3 {
        c.push(
            "geometry.ball_count",
            g.ball_count,
            "must be at least 3 (fewer balls cannot centre the shaft)",
        );
        false
    } else if g.ball_count > 100 {
        c.push("geometry.ball_count", g.ball_count, "must be at most 100");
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
                "geometry.ball_count",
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
    c.range(
        "geometry.contact_angle_deg",
        g.contact_angle_deg,
        End::Closed(0.0),
        End::Open(45.0),
        "degrees",
    );
    let bore_ok = c.range(
        "geometry.bore_diameter_m",
        g.bore_diameter_m,
        End::Open(0.0),
        End::Unbounded,
        "m",
    );
    let od_ok = c.range(
        "geometry.outside_diameter_m",
        g.outside_diameter_m,
        End::Open(0.0),
        End::Unbounded,
        "m",
    );
    if d_ok {
        c.range(
            "geometry.width_m",
            g.width_m,
            End::Closed(g.ball_diameter_m),
            End::Closed(10.0),
            "m (at least the ball diameter)",
        );
    } else {
        c.range(
            "geometry.width_m",
            g.width_m,
            End::Open(0.0),
            End::Unbounded,
            "m",
        );
    }
    let geometry_ok = c.out.is_empty();
    if geometry_ok {
        let di = g.pitch_diameter_m - g.ball_diameter_m - g.radial_clearance_m;
        let do_ = g.pitch_diameter_m + g.ball_diameter_m + g.radial_clearance_m;
        if bore_ok && g.bore_diameter_m >= di {
            c.push(
                "geometry.bore_diameter_m",
                fmt_num(g.bore_diameter_m),
                format!(
                    "must be smaller than the inner raceway diameter d_m − D − c_r = {} m",
                    fmt_num(di)
                ),
            );
        }
        if od_ok && g.outside_diameter_m <= do_ {
            c.push(
                "geometry.outside_diameter_m",
                fmt_num(g.outside_diameter_m),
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

    // --- shaft ---
    let s = &file.shaft;
    c.range(
        "shaft.mass_kg",
        s.mass_kg,
        End::Open(0.0),
        End::Closed(1e4),
        "kg",
    );
    c.range(
        "shaft.damping_n_s_per_m",
        s.damping_n_s_per_m,
        End::Closed(0.0),
        End::Closed(1e6),
        "N·s/m",
    );
    c.range(
        "shaft.load_x_n",
        s.load_x_n,
        End::Closed(-1e6),
        End::Closed(1e6),
        "N",
    );
    c.range(
        "shaft.load_y_n",
        s.load_y_n,
        End::Closed(-1e6),
        End::Closed(1e6),
        "N",
    );
    c.range(
        "shaft.gravity_m_s2",
        s.gravity_m_s2,
        End::Closed(0.0),
        End::Closed(1000.0),
        "m/s²",
    );

    // --- operation ---
    let o = &file.operation;
    c.range(
        "operation.shaft_speed_rpm",
        o.shaft_speed_rpm,
        End::Closed(0.0),
        End::Closed(100_000.0),
        "rpm",
    );
    c.range(
        "operation.outer_race_speed_rpm",
        o.outer_race_speed_rpm,
        End::Closed(-100_000.0),
        End::Closed(100_000.0),
        "rpm",
    );

    // --- solver ---
    let dt_ok = c.range(
        "solver.time_step_s",
        file.solver.time_step_s,
        End::Open(0.0),
        End::Closed(1e-3),
        "s",
    );

    // --- defects ---
    let mut defects = Vec::new();
    for (i, d) in file.defects.iter().enumerate() {
        let k = |f: &str| format!("defect.{i}.{f}");
        let mut ok = c.range(
            &k("angle_deg"),
            d.angle_deg,
            End::Closed(-360.0),
            End::Closed(360.0),
            "degrees",
        );
        ok &= c.range(
            &k("width_deg"),
            d.width_deg,
            End::Open(0.0),
            End::Closed(90.0),
            "degrees",
        );
        if d_ok {
            ok &= c.range(
                &k("depth_m"),
                d.depth_m,
                End::Open(0.0),
                End::Closed(0.1 * g.ball_diameter_m),
                "m (at most a tenth of the ball diameter)",
            );
        } else {
            ok &= c.range(
                &k("depth_m"),
                d.depth_m,
                End::Open(0.0),
                End::Unbounded,
                "m",
            );
        }
        let ball = match (d.kind, d.ball) {
            (DefectKind::Ball, Some(b)) => {
                if b < 0 || (z_ok && b >= g.ball_count) {
                    c.push(
                        &k("ball"),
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
                    &k("ball"),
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
                kind: d.kind,
                angle_rad: d.angle_deg.to_radians(),
                width_rad: d.width_deg.to_radians(),
                depth_m: d.depth_m,
                profile: d.profile,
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

    let scenario = Scenario {
        name: file.name.clone(),
        geometry: Geometry {
            ball_diameter_m: g.ball_diameter_m,
            pitch_diameter_m: g.pitch_diameter_m,
            inner_groove_radius_m: g.inner_groove_radius_m,
            outer_groove_radius_m: g.outer_groove_radius_m,
            ball_count: g.ball_count as usize,
            contact_angle_rad: g.contact_angle_deg.to_radians(),
            radial_clearance_m: g.radial_clearance_m,
            bore_diameter_m: g.bore_diameter_m,
            outside_diameter_m: g.outside_diameter_m,
            width_m: g.width_m,
        },
        materials: MaterialSet {
            inner_race: inner,
            outer_race: outer,
            ball,
        },
        mass_kg: s.mass_kg,
        damping_n_s_per_m: s.damping_n_s_per_m,
        load_x_n: s.load_x_n,
        load_y_n: s.load_y_n,
        gravity_m_s2: s.gravity_m_s2,
        shaft_speed_rpm: o.shaft_speed_rpm,
        outer_race_speed_rpm: o.outer_race_speed_rpm,
        contact_model: file.contact.model,
        time_step_s: file.solver.time_step_s,
        defects,
        file,
    };

    if dt_ok {
        check_time_step(&mut c, &scenario);
    }
    if c.out.is_empty() {
        Ok(scenario)
    } else {
        Err(c.out)
    }
}

/// Optional raceway diameters must agree with d_m, D and c_r (physics.md §2: the literal Table 1
/// has d_o − d_i = 4.83 mm where two balls need 8.52 mm).
fn check_raceways(c: &mut Checker, g: &super::GeometryFile) {
    let di_expected = g.pitch_diameter_m - g.ball_diameter_m - g.radial_clearance_m;
    let do_expected = g.pitch_diameter_m + g.ball_diameter_m + g.radial_clearance_m;
    let mut finite = true;
    for (key, v) in [
        (
            "geometry.inner_raceway_diameter_m",
            g.inner_raceway_diameter_m,
        ),
        (
            "geometry.outer_raceway_diameter_m",
            g.outer_raceway_diameter_m,
        ),
    ] {
        if let Some(v) = v {
            finite &= c.range(key, v, End::Open(0.0), End::Unbounded, "m");
        }
    }
    if !finite {
        return;
    }
    if let (Some(di), Some(do_)) = (g.inner_raceway_diameter_m, g.outer_raceway_diameter_m) {
        let gap = do_ - di;
        let need = 2.0 * g.ball_diameter_m + 2.0 * g.radial_clearance_m;
        if (gap - need).abs() > RACEWAY_TOLERANCE_M {
            c.push(
                "geometry.outer_raceway_diameter_m",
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
            "geometry.inner_raceway_diameter_m",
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
            "geometry.outer_raceway_diameter_m",
            fmt_num(do_),
            format!(
                "must equal pitch_diameter_m + ball_diameter_m + radial_clearance_m = {} m \
                 (within 1 µm), or be omitted",
                fmt_num(do_expected)
            ),
        );
    }
}

/// The RK4 step must resolve the linearised natural period at static equilibrium.
fn check_time_step(c: &mut Checker, scenario: &Scenario) {
    let model = match crate::physics::BearingModel::new(scenario) {
        Ok(m) => m,
        Err(e) => {
            c.push("", "", format!("the bearing model cannot be built: {e}"));
            return;
        }
    };
    let f_max_hz = match crate::physics::modal::analyse_at(&model, 0.0) {
        Ok(m) => m.natural_frequencies_hz.x.max(m.natural_frequencies_hz.y),
        Err(crate::physics::PhysicsError::Overload(msg)) => {
            let (key, v) = if scenario.load_y_n.abs() > scenario.force_x_n().abs() {
                ("shaft.load_y_n", scenario.load_y_n)
            } else {
                ("shaft.load_x_n", scenario.load_x_n)
            };
            c.push(key, fmt_num(v), msg);
            return;
        }
        Err(e) => {
            c.push("", "", format!("{e}"));
            return;
        }
    };
    if f_max_hz > 0.0 {
        let period_s = 1.0 / f_max_hz;
        let dt_max = period_s / STEPS_PER_PERIOD_MIN;
        if scenario.time_step_s > dt_max {
            c.push(
                "solver.time_step_s",
                fmt_num(scenario.time_step_s),
                format!(
                    "too coarse: the linearised natural period at static equilibrium is {} s \
                     ({:.1} Hz); RK4 needs at least {STEPS_PER_PERIOD_MIN} steps per period, so \
                     the step must be at most {} s",
                    fmt_num(period_s),
                    f_max_hz,
                    fmt_num(dt_max)
                ),
            );
        }
    }
}
