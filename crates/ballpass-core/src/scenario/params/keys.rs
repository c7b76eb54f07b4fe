//! Typed keys: every numeric key of a scenario file, a defect and an inline material is an enum
//! variant, so a key misspelt inside the program does not compile. Text becomes a key at the
//! edges only (TOML, `--set`, `--param`, links, the browser hook) through [`Key::parse`] and
//! [`ParamKey`]'s `FromStr`.

use std::fmt;
use std::str::FromStr;

use crate::scenario::ScenarioFile;

/// Defines a key enum: its variants, their dotted names, `ALL`, `COUNT` and `parse`.
macro_rules! keys {
    ($($(#[$doc:meta])* pub enum $name:ident { $($variant:ident = $key:literal,)* })*) => {$(
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $(#[doc = concat!("`", $key, "`")] $variant,)*
        }

        impl $name {
            /// Every key, in table (file) order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)*];
            /// How many keys there are.
            pub const COUNT: usize = Self::ALL.len();
            pub(super) const ALL_NAMES: &'static [&'static str] = &[$($key,)*];

            /// The key as files and messages write it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $key,)*
                }
            }

            /// The key named `text` (None: no such key).
            pub fn parse(text: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|k| k.name() == text)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = String::deserialize(d)?;
                Self::parse(&text).ok_or_else(|| {
                    serde::de::Error::custom(format!("{text}: not a {} key", stringify!($name)))
                })
            }
        }

        impl From<$name> for String {
            fn from(k: $name) -> String {
                k.name().to_string()
            }
        }
    )*};
}

keys! {
    /// A numeric key of a scenario file (`geometry.ball_diameter_m`).
    pub enum Key {
        BallDiameterM = "geometry.ball_diameter_m",
        PitchDiameterM = "geometry.pitch_diameter_m",
        InnerGrooveRadiusM = "geometry.inner_groove_radius_m",
        OuterGrooveRadiusM = "geometry.outer_groove_radius_m",
        BallCount = "geometry.ball_count",
        ContactAngleDeg = "geometry.contact_angle_deg",
        RadialClearanceM = "geometry.radial_clearance_m",
        BoreDiameterM = "geometry.bore_diameter_m",
        OutsideDiameterM = "geometry.outside_diameter_m",
        WidthM = "geometry.width_m",
        RowSpacingM = "geometry.row_spacing_m",
        InnerRacewayDiameterM = "geometry.inner_raceway_diameter_m",
        OuterRacewayDiameterM = "geometry.outer_raceway_diameter_m",
        ShaftMassKg = "shaft.mass_kg",
        ShaftDampingNSPerM = "shaft.damping_n_s_per_m",
        LoadXN = "shaft.load_x_n",
        LoadYN = "shaft.load_y_n",
        LoadZN = "shaft.load_z_n",
        PreloadN = "shaft.preload_n",
        GravityMS2 = "shaft.gravity_m_s2",
        SupportStiffnessNPerM = "shaft.support_stiffness_n_per_m",
        SupportDampingNSPerM = "shaft.support_damping_n_s_per_m",
        UnbalanceKgM = "shaft.unbalance_kg_m",
        UnbalancePhaseDeg = "shaft.unbalance_phase_deg",
        ShaftSpeedRpm = "operation.shaft_speed_rpm",
        OuterRaceSpeedRpm = "operation.outer_race_speed_rpm",
        TimeStepS = "solver.time_step_s",
        SlipFraction = "signal.slip_fraction",
        Seed = "signal.seed",
        HousingMassKg = "signal.housing_mass_kg",
        HousingStiffnessNPerM = "signal.housing_stiffness_n_per_m",
        HousingDampingRatio = "signal.housing_damping_ratio",
        ResonanceHz = "signal.resonance_hz",
        ResonanceDampingRatio = "signal.resonance_damping_ratio",
        NoiseSnrDb = "signal.noise_snr_db",
        NoiseRmsMS2 = "signal.noise_rms_m_s2",
        SensorRateHz = "signal.sensor_rate_hz",
    }
    /// A numeric key of a `[[defect]]` entry, relative to it (`depth_m`).
    pub enum DefectKey {
        AngleDeg = "angle_deg",
        WidthDeg = "width_deg",
        DepthM = "depth_m",
    }
    /// A numeric key of an inline material, relative to it (`poisson_ratio`).
    pub enum MaterialKey {
        YoungsModulusPa = "youngs_modulus_pa",
        PoissonRatio = "poisson_ratio",
        YieldStrengthPa = "yield_strength_pa",
        DensityKgM3 = "density_kg_m3",
    }
}

/// The shaft speed: what the lab varies unless told otherwise.
impl Default for Key {
    fn default() -> Self {
        Key::ShaftSpeedRpm
    }
}

/// A numeric value anywhere in a scenario: a scenario key or a key of the `index`-th defect
/// (`defect.0.depth_m`). What the lab varies, parsed once from text at the edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ParamKey {
    /// A key of the scenario's own tables.
    Scenario(Key),
    /// A key of one defect.
    Defect {
        /// The defect's index in the file's `[[defect]]` list.
        index: usize,
        /// Which of its keys.
        key: DefectKey,
    },
}

impl ParamKey {
    /// The shaft speed: the one key that changes no model.
    pub const SPEED: ParamKey = ParamKey::Scenario(Key::ShaftSpeedRpm);

    /// The value in `file` (None: an optional key left out, or no such defect).
    pub fn get(self, file: &ScenarioFile) -> Option<f64> {
        match self {
            ParamKey::Scenario(k) => (k.param().get)(file),
            ParamKey::Defect { index, key } => file.defects.get(index).and_then(key.param().get),
        }
    }

    /// Sets the value in `file` through the table's typed setter. Refused, with a message: a
    /// fractional value for a whole-number key, a defect the file does not have.
    pub fn set(self, file: &mut ScenarioFile, value: f64) -> Result<(), String> {
        let integer = match self {
            ParamKey::Scenario(k) => k.param().integer,
            ParamKey::Defect { key, .. } => key.param().integer,
        };
        if integer && (value.fract() != 0.0 || !value.is_finite()) {
            return Err(format!("{self} = {value}: must be a whole number"));
        }
        match self {
            ParamKey::Scenario(k) => (k.param().set)(file, value),
            ParamKey::Defect { index, key } => {
                let n = file.defects.len();
                let d = file.defects.get_mut(index).ok_or_else(|| {
                    format!(
                        "{self}: the scenario has {n} defect(s) (defect.0 to defect.{}); add \
                         one with --set defect.{n}.kind=outer",
                        n.max(1) - 1
                    )
                })?;
                (key.param().set)(d, value);
            }
        }
        Ok(())
    }
}

impl fmt::Display for ParamKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamKey::Scenario(k) => f.write_str(k.name()),
            ParamKey::Defect { index, key } => write!(f, "defect.{index}.{key}"),
        }
    }
}

impl FromStr for ParamKey {
    type Err = String;

    /// A scenario key or `defect.N.key`; the message lists where to find the keys.
    fn from_str(text: &str) -> Result<Self, String> {
        if let Some(k) = Key::parse(text) {
            return Ok(ParamKey::Scenario(k));
        }
        let defect = text
            .strip_prefix("defect.")
            .and_then(|r| r.split_once('.'))
            .and_then(|(n, k)| Some((n.parse::<usize>().ok()?, DefectKey::parse(k)?)));
        match defect {
            Some((index, key)) => Ok(ParamKey::Defect { index, key }),
            None => Err(format!(
                "{text}: not a numeric scenario key (`ballpass keys` lists them; e.g. {}, {}, {})",
                Key::ShaftSpeedRpm,
                Key::RadialClearanceM,
                Key::LoadXN
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_back_from_their_names() {
        for &k in Key::ALL {
            assert_eq!(Key::parse(k.name()), Some(k));
            assert_eq!(k.param().key, k.name());
            assert_eq!(k.name().parse::<ParamKey>(), Ok(ParamKey::Scenario(k)));
        }
        for &k in DefectKey::ALL {
            assert_eq!(k.param().key, k.name());
            let p: ParamKey = format!("defect.3.{k}").parse().expect("defect key");
            assert_eq!(p, ParamKey::Defect { index: 3, key: k });
            assert_eq!(p.to_string(), format!("defect.3.{k}"));
        }
        for &k in MaterialKey::ALL {
            assert_eq!(k.param().key, k.name());
        }
        for bad in [
            "geometry.ball_diameter",
            "defect.x.depth_m",
            "defect.0.kind",
            "",
            "shaft",
        ] {
            let e = bad.parse::<ParamKey>().expect_err(bad);
            assert!(e.contains("not a numeric scenario key"), "{e}");
        }
    }

    #[test]
    fn typed_setters_refuse_fractions_and_missing_defects() {
        let mut f = ScenarioFile::default_preset().expect("preset");
        let z = ParamKey::Scenario(Key::BallCount);
        assert!(
            z.set(&mut f, 8.5)
                .expect_err("fraction")
                .contains("whole number")
        );
        z.set(&mut f, 9.0).expect("whole");
        assert_eq!(f.geometry.ball_count, 9);
        let d = ParamKey::Defect {
            index: f.defects.len(),
            key: DefectKey::DepthM,
        };
        assert!(
            d.set(&mut f, 1e-5)
                .expect_err("no such defect")
                .contains("add one")
        );
        assert_eq!(d.get(&f), None);
    }
}
