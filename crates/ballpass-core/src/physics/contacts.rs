//! A ball's two Hertz contacts (inner and outer race) and their yield data, derived from an
//! assembly's geometry and materials: what the bearing model and the defect models share.

use serde::Serialize;

use super::hertz::{Curvature, HertzContact, Race, series_stiffness};
use super::plastic::YieldOnset;
use crate::bearing::Assembly;

/// The two contacts of a ball and their yield data.
#[derive(Debug, Clone, Serialize)]
pub struct BearingContacts {
    /// Ball–inner race Hertz contact.
    #[serde(skip)]
    pub inner: HertzContact,
    /// Ball–outer race Hertz contact.
    #[serde(skip)]
    pub outer: HertzContact,
    /// Yield onset of the inner contact.
    pub inner_yield: YieldOnset,
    /// Yield onset of the outer contact.
    pub outer_yield: YieldOnset,
    /// Series stiffness K (normal direction), N/m^{3/2}.
    pub stiffness_n_per_m1_5: f64,
}

impl BearingContacts {
    /// Hertz contacts and yield onsets of an assembly's geometry and materials.
    pub fn new(s: &Assembly) -> Self {
        let g = &s.geometry;
        let m = &s.materials;
        let inner = HertzContact::new(
            Curvature::ball_on_race(
                g.ball_diameter_m,
                g.inner_raceway_diameter_m(),
                g.inner_groove_radius_m,
                Race::Inner,
            ),
            &m.ball,
            &m.inner_race,
        );
        let outer = HertzContact::new(
            Curvature::ball_on_race(
                g.ball_diameter_m,
                g.outer_raceway_diameter_m(),
                g.outer_groove_radius_m,
                Race::Outer,
            ),
            &m.ball,
            &m.outer_race,
        );
        let inner_yield = YieldOnset::new(&inner, &m.ball, &m.inner_race);
        let outer_yield = YieldOnset::new(&outer, &m.ball, &m.outer_race);
        Self {
            stiffness_n_per_m1_5: series_stiffness(
                inner.stiffness_n_per_m1_5,
                outer.stiffness_n_per_m1_5,
            ),
            inner,
            outer,
            inner_yield,
            outer_yield,
        }
    }

    /// The contact that yields first (the smaller critical load) and its yield data.
    pub fn governing(&self) -> (Race, &YieldOnset) {
        if self.inner_yield.critical_load_n <= self.outer_yield.critical_load_n {
            (Race::Inner, &self.inner_yield)
        } else {
            (Race::Outer, &self.outer_yield)
        }
    }
}
