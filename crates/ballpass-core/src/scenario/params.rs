//! The one table of a scenario's numeric keys: key, unit, default, validation range, the app's
//! editor range and step, and the tooltip. Validation ([`super::validate`]), the app's editors
//! and the README's validation table (a test compares them) all read it, so a limit is written
//! once.
//!
//! Ranges may depend on the ball diameter D (a clearance of at most D/10): such a bound is
//! written as a multiple of D and resolved against the scenario's own D when it is valid.

use super::file::{DefectFile, ScenarioFile};
use crate::bearing::MaterialProps;

/// Default viscous damping, N·s/m (the paper states none; ζ ≈ 1.8 % at 212 Hz on the seed's
/// shaft).
pub const DEFAULT_DAMPING_N_S_PER_M: f64 = 30.0;
/// Default gravitational acceleration, m/s².
pub const DEFAULT_GRAVITY_M_S2: f64 = 9.81;
/// Default shaft speed, rpm (the paper's x resonance).
pub const DEFAULT_SHAFT_SPEED_RPM: f64 = 3050.0;
/// Default RK4 step, s.
pub const DEFAULT_TIME_STEP_S: f64 = 1e-5;
/// Default angular width of a defect, degrees.
pub const DEFAULT_DEFECT_WIDTH_DEG: f64 = 2.0;
/// Default defect depth, m.
pub const DEFAULT_DEFECT_DEPTH_M: f64 = 20e-6;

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
            Bound::Open(x) => format!("({}", super::validate::fmt_num(x)),
            Bound::Closed(x) => format!("[{}", super::validate::fmt_num(x)),
            _ => "(-inf".to_string(),
        };
        let h = match hi {
            Bound::Open(x) => format!("{})", super::validate::fmt_num(x)),
            Bound::Closed(x) => format!("{}]", super::validate::fmt_num(x)),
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
            Bound::Open(x) | Bound::Closed(x) => super::validate::fmt_num(x),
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

/// "D/10", "D/2", "D", "10 D".
fn d_multiple(f: f64) -> String {
    if f == 1.0 {
        "D".into()
    } else if f < 1.0 && (1.0 / f - (1.0 / f).round()).abs() < 1e-9 {
        format!("D/{}", (1.0 / f).round())
    } else {
        format!("{} D", super::validate::fmt_num(f))
    }
}

macro_rules! field {
    ($($path:ident).+) => {
        (|f: &_| Some(f.$($path).+ as f64), |f: &mut _, v: f64| f.$($path).+ = v)
    };
}

macro_rules! int_field {
    ($($path:ident).+) => {
        (|f: &_| Some(f.$($path).+ as f64), |f: &mut _, v: f64| f.$($path).+ = v as i64)
    };
}

macro_rules! opt_field {
    ($($path:ident).+) => {
        (|f: &_| f.$($path).+, |f: &mut _, v: f64| f.$($path).+ = Some(v))
    };
}

/// A getter and a setter of one value in a `T`.
type Access<T> = (fn(&T) -> Option<f64>, fn(&mut T, f64));

/// A real-valued parameter with the common defaults filled in.
#[allow(clippy::too_many_arguments)]
const fn p<T>(
    key: &'static str,
    unit: &'static str,
    default: Option<f64>,
    lo: Bound,
    hi: Bound,
    change: Change,
    tip: &'static str,
    access: Access<T>,
) -> Param<T> {
    Param {
        key,
        unit,
        default,
        lo,
        hi,
        note: "",
        below: "",
        rule: "",
        integer: false,
        change,
        editor: None,
        tip,
        get: access.0,
        set: access.1,
    }
}

use Bound::{Closed, ClosedD, Open, OpenD, Unbounded};

const GROOVE_BELOW: &str = "the groove radius must be larger than the ball radius {bound} m (a \
     groove tighter than the ball cannot hold it; typical: 0.52 × ball diameter)";

/// Every numeric key of a scenario file, in file order.
pub static SCENARIO: &[Param<ScenarioFile>] = &[
    p(
        "geometry.ball_diameter_m",
        "m",
        None,
        Closed(1e-4),
        Closed(1.0),
        Change::Model,
        "Ball diameter D.",
        field!(geometry.ball_diameter_m),
    ),
    Param {
        rule: "> D + c_r; balls must not overlap: d_m sin(π/Z) > D",
        ..p(
            "geometry.pitch_diameter_m",
            "m",
            None,
            Open(0.0),
            Closed(10.0),
            Change::Model,
            "Pitch diameter d_m: the circle of the ball centres (for the seed's Table 1, \
             (23.58 + 28.41)/2 mm).",
            field!(geometry.pitch_diameter_m),
        )
    },
    Param {
        below: GROOVE_BELOW,
        ..p(
            "geometry.inner_groove_radius_m",
            "m",
            None,
            OpenD(0.5),
            ClosedD(10.0),
            Change::Model,
            "Inner race groove (cross-section) radius r_i.",
            field!(geometry.inner_groove_radius_m),
        )
    },
    Param {
        below: GROOVE_BELOW,
        ..p(
            "geometry.outer_groove_radius_m",
            "m",
            None,
            OpenD(0.5),
            ClosedD(10.0),
            Change::Model,
            "Outer race groove radius r_o.",
            field!(geometry.outer_groove_radius_m),
        )
    },
    Param {
        integer: true,
        rule: "as many as fit on the pitch circle",
        ..p(
            "geometry.ball_count",
            "",
            None,
            Closed(3.0),
            Closed(100.0),
            Change::Model,
            "Number of balls Z.",
            int_field!(geometry.ball_count),
        )
    },
    p(
        "geometry.contact_angle_deg",
        "degrees",
        Some(0.0),
        Closed(0.0),
        Open(45.0),
        Change::Model,
        "Nominal contact angle α (0 for a deep groove bearing, Eq. 8).",
        field!(geometry.contact_angle_deg),
    ),
    Param {
        note: "(at most a tenth of the ball diameter)",
        editor: Some(Editor {
            label: "clearance",
            lo: 0.0,
            hi: -0.1,
            speed: 0.1,
            scale: 1e6,
            unit: "µm",
        }),
        ..p(
            "geometry.radial_clearance_m",
            "m",
            Some(0.0),
            Closed(0.0),
            ClosedD(0.1),
            Change::Model,
            "Radial clearance c_r: a ball carries load only when \
             δ_j = x cos θ_j + y sin θ_j − c_r > 0.",
            field!(geometry.radial_clearance_m),
        )
    },
    Param {
        rule: "optional, default d_i − D; < d_i = d_m − D − c_r",
        ..p(
            "geometry.bore_diameter_m",
            "m",
            None,
            Open(0.0),
            Unbounded,
            Change::Model,
            "Inner ring bore (drawing only; default d_i − D, a ring section of D/2 under the \
             raceway).",
            opt_field!(geometry.bore_diameter_m),
        )
    },
    Param {
        rule: "optional, default d_o + 1.5 D; > d_o = d_m + D + c_r",
        ..p(
            "geometry.outside_diameter_m",
            "m",
            None,
            Open(0.0),
            Unbounded,
            Change::Model,
            "Outer ring outside diameter (drawing only; default d_o + 1.5 D).",
            opt_field!(geometry.outside_diameter_m),
        )
    },
    Param {
        note: "(at least the ball diameter)",
        rule: "optional, default 2.5 D",
        ..p(
            "geometry.width_m",
            "m",
            None,
            ClosedD(1.0),
            Closed(10.0),
            Change::Model,
            "Ring width (drawing only; default 2.5 D).",
            opt_field!(geometry.width_m),
        )
    },
    Param {
        rule: "optional; d_m − D − c_r within 1 µm, and d_o − d_i = 2D + 2c_r",
        ..p(
            "geometry.inner_raceway_diameter_m",
            "m",
            None,
            Open(0.0),
            Unbounded,
            Change::Model,
            "Inner raceway diameter d_i: normally derived; when given it must agree with the \
             other dimensions (this is how the literal Table 1 is caught).",
            opt_field!(geometry.inner_raceway_diameter_m),
        )
    },
    Param {
        rule: "optional; d_m + D + c_r within 1 µm",
        ..p(
            "geometry.outer_raceway_diameter_m",
            "m",
            None,
            Open(0.0),
            Unbounded,
            Change::Model,
            "Outer raceway diameter d_o: normally derived.",
            opt_field!(geometry.outer_raceway_diameter_m),
        )
    },
    Param {
        editor: Some(Editor {
            label: "mass",
            lo: 0.01,
            hi: 100.0,
            speed: 0.005,
            scale: 1.0,
            unit: "kg",
        }),
        ..p(
            "shaft.mass_kg",
            "kg",
            None,
            Closed(1e-6),
            Closed(1e4),
            Change::Shaft,
            "Shaft mass M carried by the bearing. The natural frequencies scale as \
             (K/M)^(1/3) under gravity alone.",
            field!(shaft.mass_kg),
        )
    },
    Param {
        editor: Some(Editor {
            label: "damping",
            lo: 0.0,
            hi: 1000.0,
            speed: 0.5,
            scale: 1.0,
            unit: "N·s/m",
        }),
        ..p(
            "shaft.damping_n_s_per_m",
            "N·s/m",
            Some(DEFAULT_DAMPING_N_S_PER_M),
            Closed(0.0),
            Closed(1e6),
            Change::Shaft,
            "Viscous damping c (the paper states none). It sets how high the resonance peaks.",
            field!(shaft.damping_n_s_per_m),
        )
    },
    Param {
        rule: "a static deflection within the contact limit (2 % of D)",
        editor: Some(Editor {
            label: "load P_x",
            lo: -150.0,
            hi: 150.0,
            speed: 0.5,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            "shaft.load_x_n",
            "N",
            Some(0.0),
            Closed(-1e6),
            Closed(1e6),
            Change::Shaft,
            "External force on the shaft along x (down, with gravity), added to M g.",
            field!(shaft.load_x_n),
        )
    },
    Param {
        rule: "a static deflection within the contact limit (2 % of D)",
        editor: Some(Editor {
            label: "load P_y",
            lo: -150.0,
            hi: 150.0,
            speed: 0.5,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            "shaft.load_y_n",
            "N",
            Some(0.0),
            Closed(-1e6),
            Closed(1e6),
            Change::Shaft,
            "External force on the shaft along y (horizontal).",
            field!(shaft.load_y_n),
        )
    },
    p(
        "shaft.gravity_m_s2",
        "m/s²",
        Some(DEFAULT_GRAVITY_M_S2),
        Closed(0.0),
        Closed(1000.0),
        Change::Shaft,
        "Gravitational acceleration along +x.",
        field!(shaft.gravity_m_s2),
    ),
    p(
        "shaft.support_stiffness_n_per_m",
        "N/m",
        Some(0.0),
        Closed(0.0),
        Closed(1e12),
        Change::Shaft,
        "Stiffness k_s of a linear support in parallel with the bearing (a housing or a second \
         bearing, isotropic): it carries part of the load and stiffens both modes.",
        field!(shaft.support_stiffness_n_per_m),
    ),
    p(
        "shaft.support_damping_n_s_per_m",
        "N·s/m",
        Some(0.0),
        Closed(0.0),
        Closed(1e6),
        Change::Shaft,
        "Damping c_s of that support, adding to c.",
        field!(shaft.support_damping_n_s_per_m),
    ),
    Param {
        rule: "the static load plus m e ω² at the run's speed within the contact limit",
        editor: Some(Editor {
            label: "unbalance m·e",
            lo: 0.0,
            hi: 100.0,
            speed: 0.1,
            scale: 1e6,
            unit: "g·mm",
        }),
        ..p(
            "shaft.unbalance_kg_m",
            "kg·m",
            Some(0.0),
            Closed(0.0),
            Closed(1e-2),
            Change::Shaft,
            "Unbalance m·e of the shaft: a force m e ω² rotating with it at the shaft speed              (1×), the excitation every real rotor has. ISO 21940-11 grade G 6.3 on the              default 0.61 kg shaft at 3050 rpm is about 1.2e-5 kg·m (1.2 N).",
            field!(shaft.unbalance_kg_m),
        )
    },
    p(
        "shaft.unbalance_phase_deg",
        "°",
        Some(0.0),
        Closed(-360.0),
        Closed(360.0),
        Change::Shaft,
        "Angle of the unbalance from +x (down) when the shaft angle is 0.",
        field!(shaft.unbalance_phase_deg),
    ),
    Param {
        editor: Some(Editor {
            label: "target speed",
            lo: 0.0,
            hi: 6000.0,
            speed: 10.0,
            scale: 1.0,
            unit: "rpm",
        }),
        ..p(
            "operation.shaft_speed_rpm",
            "rpm",
            Some(DEFAULT_SHAFT_SPEED_RPM),
            Closed(0.0),
            Closed(100_000.0),
            Change::Speed,
            "Target shaft speed. The shaft ramps to it smoothly; watch the BPF line in the \
             spectrum move and the amplitude grow as it crosses a natural frequency (x near \
             3050 rpm, y near 2500 rpm).",
            field!(operation.shaft_speed_rpm),
        )
    },
    p(
        "operation.outer_race_speed_rpm",
        "rpm",
        Some(0.0),
        Closed(-100_000.0),
        Closed(100_000.0),
        Change::Model,
        "Outer race speed (Eq. 7); 0: fixed, as in the paper.",
        field!(operation.outer_race_speed_rpm),
    ),
    Param {
        rule: "resolves the fastest linearised mode (20 steps a period, damping c·dt/M included), the stiffest contact state (10 steps) and, at the speed, the BPF and each defect (see below)",
        ..p(
            "solver.time_step_s",
            "s",
            Some(DEFAULT_TIME_STEP_S),
            Closed(1e-8),
            Closed(1e-3),
            Change::Model,
            "Fixed RK4 time step.",
            field!(solver.time_step_s),
        )
    },
    p(
        "signal.slip_fraction",
        "",
        Some(0.0),
        Closed(0.0),
        Closed(0.05),
        Change::Model,
        "Random slip of the rolling elements: the cage speed varies by up to ± this fraction, \
         drawn anew at every ball spacing (real bearings: 0.01–0.02); 0: none.",
        field!(signal.slip_fraction),
    ),
    Param {
        integer: true,
        ..p(
            "signal.seed",
            "",
            Some(1.0),
            Closed(0.0),
            Closed(9_007_199_254_740_992.0),
            Change::Model,
            "Seed of the slip and the noise: the same seed gives the same signal.",
            int_field!(signal.seed),
        )
    },
    p(
        "signal.housing_mass_kg",
        "kg",
        Some(0.0),
        Closed(0.0),
        Closed(10_000.0),
        Change::Model,
        "Outer ring and housing mass, driven by the bearing's force; 0: no housing (the shaft's \
         acceleration is measured).",
        field!(signal.housing_mass_kg),
    ),
    Param {
        rule: "> 0 when signal.housing_mass_kg > 0",
        ..p(
            "signal.housing_stiffness_n_per_m",
            "N/m",
            Some(0.0),
            Closed(0.0),
            Closed(1e12),
            Change::Model,
            "Stiffness of the housing's support.",
            field!(signal.housing_stiffness_n_per_m),
        )
    },
    p(
        "signal.housing_damping_ratio",
        "",
        Some(0.05),
        Closed(0.0),
        Closed(1.0),
        Change::Model,
        "Damping ratio of the housing on its support.",
        field!(signal.housing_damping_ratio),
    ),
    Param {
        rule: "below 0.4 × signal.sensor_rate_hz and 1/(20 dt)",
        ..p(
            "signal.resonance_hz",
            "Hz",
            Some(0.0),
            Closed(0.0),
            Closed(1e6),
            Change::Model,
            "The lightly damped structural resonance between the housing and the \
             accelerometer, which defect impacts ring (CWRU drive end: about 3 kHz); 0: none.",
            field!(signal.resonance_hz),
        )
    },
    p(
        "signal.resonance_damping_ratio",
        "",
        Some(0.02),
        Open(0.0),
        Closed(1.0),
        Change::Model,
        "Damping ratio of that resonance.",
        field!(signal.resonance_damping_ratio),
    ),
    Param {
        rule: "optional; absent: no noise",
        ..p(
            "signal.noise_snr_db",
            "dB",
            None,
            Closed(-20.0),
            Closed(200.0),
            Change::Model,
            "Signal-to-noise ratio of white Gaussian measurement noise added to the sensor \
             signal (RMS of the signal over RMS of the noise).",
            opt_field!(signal.noise_snr_db),
        )
    },
    p(
        "signal.noise_rms_m_s2",
        "m/s²",
        Some(0.0),
        Closed(0.0),
        Closed(1e6),
        Change::Model,
        "RMS of white Gaussian noise independent of the signal: the background of a real \
         measurement (other sources, sensor, amplifier), so a healthy bearing's spectrum has a \
         floor; added to the SNR's noise.",
        field!(signal.noise_rms_m_s2),
    ),
    Param {
        rule: "at most 1/(2 dt); the sensor rate used is 1/(r dt) for the whole r nearest",
        ..p(
            "signal.sensor_rate_hz",
            "Hz",
            Some(12_000.0),
            Closed(1000.0),
            Closed(1e7),
            Change::Model,
            "Sampling rate of the sensor signal that diagnose analyses and exports.",
            field!(signal.sensor_rate_hz),
        )
    },
];

/// The numeric keys of a `[[defect]]` table (`defect.N.` + key).
pub static DEFECT: &[Param<DefectFile>] = &[
    p(
        "angle_deg",
        "degrees",
        Some(0.0),
        Closed(-360.0),
        Closed(360.0),
        Change::Model,
        "Position at t = 0: outer and inner from +x (0 = bottom, the loaded zone); ball: the \
         spin angle of the defect on the ball, 0 = facing the outer race.",
        field!(angle_deg),
    ),
    p(
        "width_deg",
        "degrees",
        Some(DEFAULT_DEFECT_WIDTH_DEG),
        Open(0.0),
        Closed(90.0),
        Change::Model,
        "Angular extent on its raceway (about the bearing axis) or on the ball.",
        field!(width_deg),
    ),
    Param {
        note: "(at most a tenth of the ball diameter)",
        ..p(
            "depth_m",
            "m",
            Some(DEFAULT_DEFECT_DEPTH_M),
            Open(0.0),
            ClosedD(0.1),
            Change::Model,
            "Depth; the drop a ball actually makes is limited by the defect's length and the \
             ball's curvature.",
            field!(depth_m),
        )
    },
];

/// The keys of an inline material (`materials.ball.` + key).
pub static MATERIAL: &[Param<MaterialProps>] = &[
    p(
        "youngs_modulus_pa",
        "Pa",
        None,
        Closed(1e6),
        Closed(1e13),
        Change::Model,
        "Young's modulus E.",
        field!(youngs_modulus_pa),
    ),
    p(
        "poisson_ratio",
        "",
        None,
        Open(-1.0),
        Open(0.5),
        Change::Model,
        "Poisson ratio ν.",
        field!(poisson_ratio),
    ),
    p(
        "yield_strength_pa",
        "Pa",
        None,
        Closed(1e4),
        Closed(1e11),
        Change::Model,
        "Yield strength S_y (nominal compressive strength for brittle materials).",
        field!(yield_strength_pa),
    ),
    p(
        "density_kg_m3",
        "kg/m³",
        None,
        Open(0.0),
        Closed(1e5),
        Change::Model,
        "Density (drawing and reports only: the balls are massless in the model).",
        field!(density_kg_m3),
    ),
];

/// The scenario key `key`.
pub fn scenario_param(key: &str) -> Option<&'static Param<ScenarioFile>> {
    SCENARIO.iter().find(|p| p.key == key)
}

/// The app's editor range of the shaft speed, rpm (the slider, the sweep bounds, `app --rpm`).
pub fn speed_editor_range_rpm() -> (f64, f64) {
    scenario_param("operation.shaft_speed_rpm")
        .and_then(|p| p.editor)
        .map(|e| (e.lo, e.hi))
        .unwrap_or((0.0, 6000.0))
}

/// The validation range of shaft speeds, rpm (every `--rpm`, `--from`, `--to`).
pub fn speed_range_rpm() -> (f64, f64) {
    scenario_param("operation.shaft_speed_rpm")
        .map(|p| {
            (
                p.lo.value().unwrap_or(0.0),
                p.hi.value().unwrap_or(100_000.0),
            )
        })
        .unwrap_or((0.0, 100_000.0))
}

/// The validation range of the shaft mass, kg.
pub fn mass_range_kg() -> (f64, f64) {
    scenario_param("shaft.mass_kg")
        .map(|p| (p.lo.value().unwrap_or(1e-6), p.hi.value().unwrap_or(1e4)))
        .unwrap_or((1e-6, 1e4))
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
        (Some(v), _) => super::validate::fmt_num(v),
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
        let mass = scenario_param("shaft.mass_kg").expect("mass");
        assert_eq!(mass.range_text(None), "[1e-6, 10000] kg");
        let c = scenario_param("geometry.radial_clearance_m").expect("clearance");
        assert_eq!(
            c.range_text(Some(0.00426)),
            "[0, 4.26e-4] m (at most a tenth of the ball diameter)"
        );
        assert_eq!(c.range_text(None), "[0, inf) m");
        assert_eq!(c.range_doc(), "[0, D/10]");
    }
}
