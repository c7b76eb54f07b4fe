//! What a [`Simulation`] reports of its balls: deflections, defect clearances, contact loads
//! and the bearing's total force.

use super::*;

impl Simulation {
    /// The largest radial ball deflection now (after clearance and defects), m.
    pub fn max_ball_deflection_m(&self) -> f64 {
        let m = &*self.model;
        let beta = self.defect_clearance_m();
        let [x, y, _, _] = self.state;
        self.ball_offsets
            .iter()
            .zip(&beta)
            .map(|(&phi, &b)| {
                let (s, c) = (self.angles.cage_rad + phi).sin_cos();
                x * c + y * s - m.clearance_m - b
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Extra clearance per ball now, m.
    pub fn defect_clearance_m(&self) -> Vec<f64> {
        let mut beta = vec![0.0; self.model.ball_count];
        for d in &self.model.defects {
            d.add_clearance(&self.angles, &mut beta);
        }
        beta
    }

    /// Contact state of every ball now.
    pub fn ball_contacts(&self) -> Vec<BallContact> {
        let m = &*self.model;
        let beta = self.defect_clearance_m();
        let [x, y, _, _] = self.state;
        if m.axial_freedom
            && let Some(a) = &m.axial
        {
            return self.axial_ball_contacts(a, x, y);
        }
        (0..m.ball_count)
            .map(|j| {
                let th = self.angles.cage_rad + self.ball_offsets[j];
                let (s, c) = th.sin_cos();
                let d = x * c + y * s - m.clearance_m - beta[j];
                m.ball_contact(th, d, beta[j])
            })
            .collect()
    }

    /// With axial freedom: each ball's contact at the current z (the held law's table is the
    /// static z's): its radial load Σ_rows Q cos α and the first row's angle, from the mounting.
    fn axial_ball_contacts(
        &self,
        a: &crate::physics::model::AxialModel,
        x: f64,
        y: f64,
    ) -> Vec<BallContact> {
        let m = &*self.model;
        let z = m.ball_count;
        let mut load = vec![0.0; z];
        let mut angle = vec![0.0; z];
        let beta = self.defect_clearance_m();
        a.mounting.force_visit_cleared(
            [x, y, self.axial[0]],
            self.angles.cage_rad,
            Some(&beta),
            |r, j, b| {
                load[j] += b.load_n * b.contact_angle_rad.cos();
                if r == 0 {
                    angle[j] = b.contact_angle_rad;
                }
            },
        );
        (0..z)
            .map(|j| {
                let th = self.angles.cage_rad + self.ball_offsets[j];
                let (s, c) = th.sin_cos();
                let d = x * c + y * s - m.clearance_m - beta[j];
                BallContact {
                    load_n: load[j],
                    contact_angle_rad: angle[j],
                    ..m.ball_contact(th, d, beta[j])
                }
            })
            .collect()
    }

    /// The net contact force on the shaft now, (F_x, F_y), N.
    pub fn contact_force_n(&self) -> [f64; 2] {
        let m = &*self.model;
        if m.axial_freedom
            && let Some(a) = &m.axial
        {
            let [x, y, _, _] = self.state;
            let beta = self.defect_clearance_m();
            let f = a.mounting.force_visit_cleared(
                [x, y, self.axial[0]],
                self.angles.cage_rad,
                Some(&beta),
                |_, _, _| {},
            );
            return [-f[0], -f[1]];
        }
        let beta = self.defect_clearance_m();
        let [x, y, _, _] = self.state;
        let mut f = [0.0; 2];
        for (&phi, &b) in self.ball_offsets.iter().zip(&beta) {
            let (s, c) = (self.angles.cage_rad + phi).sin_cos();
            let q = m.law.load_n(x * c + y * s - m.clearance_m - b);
            f[0] += q * c;
            f[1] += q * s;
        }
        f
    }
}
