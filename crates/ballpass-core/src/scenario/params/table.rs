//! The parameter tables themselves: one entry a key, in the order of its key enum (checked
//! when the crate compiles), so [`Key::param`] is an index.

use super::keys::{DefectKey, Key, MaterialKey};
use super::{
    Bound, Change, DEFAULT_DAMPING_N_S_PER_M, DEFAULT_DEFECT_DEPTH_M, DEFAULT_DEFECT_WIDTH_DEG,
    DEFAULT_GRAVITY_M_S2, DEFAULT_SHAFT_SPEED_RPM, DEFAULT_TIME_STEP_S, Editor, Param,
};
use crate::bearing::MaterialProps;
use crate::scenario::file::{DefectFile, ScenarioFile};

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
const SCENARIO_TABLE: [Param<ScenarioFile>; Key::COUNT] = [
    p(
        Key::BallDiameterM.name(),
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
            Key::PitchDiameterM.name(),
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
            Key::InnerGrooveRadiusM.name(),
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
            Key::OuterGrooveRadiusM.name(),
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
            Key::BallCount.name(),
            "",
            None,
            Closed(3.0),
            Closed(100.0),
            Change::Model,
            "Number of balls Z.",
            int_field!(geometry.ball_count),
        )
    },
    Param {
        editor: Some(Editor {
            label: "contact angle",
            lo: 5.0,
            hi: 44.0,
            speed: 0.1,
            scale: 1.0,
            unit: "°",
        }),
        ..p(
            Key::ContactAngleDeg.name(),
            "degrees",
            Some(0.0),
            Closed(0.0),
            Open(45.0),
            Change::Model,
            "Nominal contact angle α (0 for a deep groove bearing, Eq. 8; an angular-contact \
             bearing's free angle, docs/model.md §7).",
            field!(geometry.contact_angle_deg),
        )
    },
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
            Key::RadialClearanceM.name(),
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
            Key::BoreDiameterM.name(),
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
            Key::OutsideDiameterM.name(),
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
            Key::WidthM.name(),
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
        note: "(at least the ball diameter)",
        rule: "optional, default the ring width; only with a pair",
        editor: Some(Editor {
            label: "row spacing",
            lo: 10.0,
            hi: 200.0,
            speed: 0.1,
            scale: 1e3,
            unit: "mm",
        }),
        ..p(
            Key::RowSpacingM.name(),
            "m",
            None,
            ClosedD(1.0),
            Closed(10.0),
            Change::Model,
            "A pair's row spacing: the axial distance between its two rows of balls, the base \
             of its tilting stiffness (default the ring width: two bearings side by side; \
             docs/model.md §7).",
            opt_field!(geometry.row_spacing_m),
        )
    },
    Param {
        rule: "optional; d_m − D − c_r within 1 µm, and d_o − d_i = 2D + 2c_r",
        ..p(
            Key::InnerRacewayDiameterM.name(),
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
            Key::OuterRacewayDiameterM.name(),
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
            Key::ShaftMassKg.name(),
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
            Key::ShaftDampingNSPerM.name(),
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
            lo: -2000.0,
            hi: 2000.0,
            speed: 0.5,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            Key::LoadXN.name(),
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
            lo: -2000.0,
            hi: 2000.0,
            speed: 0.5,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            Key::LoadYN.name(),
            "N",
            Some(0.0),
            Closed(-1e6),
            Closed(1e6),
            Change::Shaft,
            "External force on the shaft along y (horizontal).",
            field!(shaft.load_y_n),
        )
    },
    Param {
        rule: "a single angular-contact bearing needs it > 0 (it seats the balls)",
        editor: Some(Editor {
            label: "axial load P_z",
            lo: -2000.0,
            hi: 2000.0,
            speed: 5.0,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            Key::LoadZN.name(),
            "N",
            Some(0.0),
            Closed(-1e6),
            Closed(1e6),
            Change::Model,
            "Axial force on the shaft along z: raises the contact angle, loads every ball, \
             shifts the ball pass frequencies (docs/model.md §7).",
            field!(shaft.load_z_n),
        )
    },
    Param {
        rule: "only with a pair: geometry.arrangement = \"back-to-back\" or \"face-to-face\"",
        editor: Some(Editor {
            label: "preload",
            lo: 0.0,
            hi: 2000.0,
            speed: 5.0,
            scale: 1.0,
            unit: "N",
        }),
        ..p(
            Key::PreloadN.name(),
            "N",
            Some(0.0),
            Closed(0.0),
            Closed(1e6),
            Change::Model,
            "Axial preload of a pair: every ball loaded at rest, the pair stiffer (radially, \
             axially and in tilt), its life shorter (docs/model.md §7).",
            field!(shaft.preload_n),
        )
    },
    p(
        Key::GravityMS2.name(),
        "m/s²",
        Some(DEFAULT_GRAVITY_M_S2),
        Closed(0.0),
        Closed(1000.0),
        Change::Shaft,
        "Gravitational acceleration along +x.",
        field!(shaft.gravity_m_s2),
    ),
    p(
        Key::SupportStiffnessNPerM.name(),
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
        Key::SupportDampingNSPerM.name(),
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
            Key::UnbalanceKgM.name(),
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
        Key::UnbalancePhaseDeg.name(),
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
            Key::ShaftSpeedRpm.name(),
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
        Key::OuterRaceSpeedRpm.name(),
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
            Key::TimeStepS.name(),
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
        Key::SlipFraction.name(),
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
            Key::Seed.name(),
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
        Key::HousingMassKg.name(),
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
            Key::HousingStiffnessNPerM.name(),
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
        Key::HousingDampingRatio.name(),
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
            Key::ResonanceHz.name(),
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
        Key::ResonanceDampingRatio.name(),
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
            Key::NoiseSnrDb.name(),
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
        Key::NoiseRmsMS2.name(),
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
            Key::SensorRateHz.name(),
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

/// Every numeric key of a scenario file, in file order: entry `i` is [`Key::ALL`]`[i]`.
pub static SCENARIO: &[Param<ScenarioFile>] = &SCENARIO_TABLE;
const _: () = assert!(in_key_order(&SCENARIO_TABLE, Key::ALL_NAMES));

/// The numeric keys of a `[[defect]]` table (`defect.N.` + key).
const DEFECT_TABLE: [Param<DefectFile>; DefectKey::COUNT] = [
    p(
        DefectKey::AngleDeg.name(),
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
        DefectKey::WidthDeg.name(),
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
            DefectKey::DepthM.name(),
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

/// The numeric keys of a `[[defect]]` table (`defect.N.` + key), in [`DefectKey`] order.
pub static DEFECT: &[Param<DefectFile>] = &DEFECT_TABLE;
const _: () = assert!(in_key_order(&DEFECT_TABLE, DefectKey::ALL_NAMES));

/// The keys of an inline material (`materials.ball.` + key).
const MATERIAL_TABLE: [Param<MaterialProps>; MaterialKey::COUNT] = [
    p(
        MaterialKey::YoungsModulusPa.name(),
        "Pa",
        None,
        Closed(1e6),
        Closed(1e13),
        Change::Model,
        "Young's modulus E.",
        field!(youngs_modulus_pa),
    ),
    p(
        MaterialKey::PoissonRatio.name(),
        "",
        None,
        Open(-1.0),
        Open(0.5),
        Change::Model,
        "Poisson ratio ν.",
        field!(poisson_ratio),
    ),
    p(
        MaterialKey::YieldStrengthPa.name(),
        "Pa",
        None,
        Closed(1e4),
        Closed(1e11),
        Change::Model,
        "Yield strength S_y (nominal compressive strength for brittle materials).",
        field!(yield_strength_pa),
    ),
    p(
        MaterialKey::DensityKgM3.name(),
        "kg/m³",
        None,
        Open(0.0),
        Closed(1e5),
        Change::Model,
        "Density (drawing and reports only: the balls are massless in the model).",
        field!(density_kg_m3),
    ),
];

/// The keys of an inline material (`materials.ball.` + key), in [`MaterialKey`] order.
pub static MATERIAL: &[Param<MaterialProps>] = &MATERIAL_TABLE;
const _: () = assert!(in_key_order(&MATERIAL_TABLE, MaterialKey::ALL_NAMES));

/// Whether entry `i` of `table` is the key named `names[i]`, for every `i` (a `const fn`, so a
/// table out of its enum's order does not compile).
const fn in_key_order<T>(table: &[Param<T>], names: &[&str]) -> bool {
    if table.len() != names.len() {
        return false;
    }
    let mut i = 0;
    while i < table.len() {
        let (a, b) = (table[i].key.as_bytes(), names[i].as_bytes());
        if a.len() != b.len() {
            return false;
        }
        let mut j = 0;
        while j < a.len() {
            if a[j] != b[j] {
                return false;
            }
            j += 1;
        }
        i += 1;
    }
    true
}

impl Key {
    /// This key's entry of [`SCENARIO`].
    pub fn param(self) -> &'static Param<ScenarioFile> {
        &SCENARIO_TABLE[self as usize]
    }
}

impl DefectKey {
    /// This key's entry of [`DEFECT`].
    pub fn param(self) -> &'static Param<DefectFile> {
        &DEFECT_TABLE[self as usize]
    }
}

impl MaterialKey {
    /// This key's entry of [`MATERIAL`].
    pub fn param(self) -> &'static Param<MaterialProps> {
        &MATERIAL_TABLE[self as usize]
    }
}
