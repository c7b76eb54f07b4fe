//! The material table (`assets/materials.toml`) and material properties.
//!
//! The table is compiled into the binary so that `ballpass` runs from any directory. Every entry
//! carries the source of its numbers (see the file's header for how the values were chosen).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The table as shipped, embedded at compile time.
pub const MATERIALS_TOML: &str = include_str!("../../../../assets/materials.toml");

/// Elastic and strength properties of one material, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialProps {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio ν, dimensionless, in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Yield strength S_y, Pa (nominal compressive strength for brittle materials).
    pub yield_strength_pa: f64,
    /// Density, kg/m³ (used for drawing and reporting only: the balls are massless in the model).
    pub density_kg_m3: f64,
}

/// A named material: its properties and where they come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name as given in the table, or `"inline"` for a material typed into a scenario.
    pub name: String,
    /// Properties, SI.
    pub props: MaterialProps,
    /// One-line description.
    pub description: String,
    /// Where the numbers come from.
    pub source: String,
}

impl Material {
    /// Plane-strain compliance (1 − ν²)/E, 1/Pa: one term of the paper's Eq. 2.
    pub fn compliance_per_pa(&self) -> f64 {
        let p = &self.props;
        (1.0 - p.poisson_ratio * p.poisson_ratio) / p.youngs_modulus_pa
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    description: String,
    youngs_modulus_pa: f64,
    poisson_ratio: f64,
    yield_strength_pa: f64,
    density_kg_m3: f64,
    source: String,
}

/// The parsed material table.
#[derive(Debug, Clone)]
pub struct MaterialTable {
    entries: Vec<Material>,
}

impl MaterialTable {
    /// The table shipped in `assets/materials.toml`.
    ///
    /// The file is part of the build, and the tests parse it, so a failure here is a build
    /// defect; it is still reported as an error (the parser's message) rather than a panic.
    pub fn builtin() -> Result<Self, String> {
        // Parsed once: validation and every frame's panel data ask for it.
        static TABLE: std::sync::OnceLock<Result<MaterialTable, String>> =
            std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| Self::parse(MATERIALS_TOML).map_err(|e| e.to_string()))
            .clone()
    }

    /// Parses a table in the format of `assets/materials.toml`.
    pub fn parse(text: &str) -> Result<Self, toml::de::Error> {
        let raw: BTreeMap<String, Entry> = toml::from_str(text)?;
        let mut entries: Vec<Material> = raw
            .into_iter()
            .map(|(name, e)| Material {
                name,
                props: MaterialProps {
                    youngs_modulus_pa: e.youngs_modulus_pa,
                    poisson_ratio: e.poisson_ratio,
                    yield_strength_pa: e.yield_strength_pa,
                    density_kg_m3: e.density_kg_m3,
                },
                description: e.description,
                source: e.source,
            })
            .collect();
        entries.sort_by_key(|m| m.name.to_ascii_lowercase());
        Ok(Self { entries })
    }

    /// Looks a material up by name, ignoring case.
    pub fn get(&self, name: &str) -> Option<&Material> {
        self.entries
            .iter()
            .find(|m| m.name.eq_ignore_ascii_case(name.trim()))
    }

    /// All materials, sorted by name.
    pub fn all(&self) -> &[Material] {
        &self.entries
    }

    /// The names, comma-separated, for error messages.
    pub fn names(&self) -> String {
        self.entries
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}
