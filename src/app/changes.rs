//! What an edit of the scenario requires of the running app, decided from the parameter table's
//! change flags ([`Change`]), as a physics engine's change flags decide what to rebuild: a speed
//! change only retargets the running simulations; shaft values patch the model and redo the
//! equilibrium; anything else (geometry, materials, contact law, defects, step) rebuilds it.

use crate::scenario::ScenarioFile;
use crate::scenario::params::{self, Change};

/// The least work that takes `running` to `edited` (None: nothing changed).
pub fn classify(running: &ScenarioFile, edited: &ScenarioFile) -> Option<Change> {
    if running == edited {
        return None;
    }
    // With the speed effects on, the static state and the ball law are solved at the speed
    // (docs/model.md §7): another speed is another model.
    if edited.operation.speed_effects
        && edited.operation.shaft_speed_rpm != running.operation.shaft_speed_rpm
    {
        return Some(Change::Model);
    }
    // Copy the keys of each kind from the edit into the running file, cheapest first: when the
    // files then agree, that kind (and the cheaper ones before it) covers the edit.
    let mut probe = running.clone();
    for kind in [Change::Speed, Change::Shaft] {
        for p in params::SCENARIO.iter().filter(|p| p.change == kind) {
            if let Some(v) = (p.get)(edited) {
                (p.set)(&mut probe, v);
            }
        }
        if probe == *edited {
            return Some(kind);
        }
    }
    Some(Change::Model)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> ScenarioFile {
        ScenarioFile::default_preset().expect("preset")
    }

    #[test]
    fn edits_are_classified_by_kind() {
        let a = base();
        assert_eq!(classify(&a, &a), None);
        let mut b = a.clone();
        b.operation.shaft_speed_rpm = 2500.0;
        assert_eq!(classify(&a, &b), Some(Change::Speed));
        b.shaft.mass_kg = 0.7;
        assert_eq!(classify(&a, &b), Some(Change::Shaft), "speed and mass");
        let mut c = a.clone();
        c.shaft.load_y_n = 5.0;
        c.shaft.damping_n_s_per_m = 10.0;
        assert_eq!(classify(&a, &c), Some(Change::Shaft));
        let mut d = a.clone();
        d.geometry.radial_clearance_m = 1e-6;
        assert_eq!(classify(&a, &d), Some(Change::Model));
        let mut e = a.clone();
        e.materials.ball = crate::scenario::MaterialSpec::Named("Si3N4".into());
        assert_eq!(classify(&a, &e), Some(Change::Model));
        let mut f = a;
        f.defects.push(crate::scenario::DefectFile {
            kind: crate::bearing::DefectKind::Outer,
            angle_deg: 0.0,
            width_deg: 2.0,
            depth_m: 1e-5,
            profile: Default::default(),
            ball: None,
        });
        assert_eq!(classify(&base(), &f), Some(Change::Model));
    }

    /// The speed effects make the model depend on the speed; the axial freedom is a new model.
    #[test]
    fn a_speed_change_rebuilds_a_model_with_speed_effects() {
        let a = ScenarioFile::from_preset("7205-b-steel", &[]).expect("preset");
        let mut b = a.clone();
        b.operation.shaft_speed_rpm += 500.0;
        assert_eq!(classify(&a, &b), Some(Change::Speed));
        let mut fast = a.clone();
        fast.operation.speed_effects = true;
        let mut faster = fast.clone();
        faster.operation.shaft_speed_rpm += 500.0;
        assert_eq!(classify(&fast, &faster), Some(Change::Model));
        assert_eq!(classify(&a, &fast), Some(Change::Model));
        let mut free = a.clone();
        free.operation.axial_freedom = true;
        assert_eq!(classify(&a, &free), Some(Change::Model));
    }
}
