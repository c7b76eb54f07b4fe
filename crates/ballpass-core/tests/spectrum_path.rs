//! A linear spring read back at its analytic frequency through the same RK4 and spectrum path
//! the bearing uses.

use ballpass_core::analysis::spectrum::{SpectrumAnalyzer, Window};
use ballpass_core::physics::dynamics::rk4_step;

/// m ẍ + k x = 0 with k/m = (2π · 187.3 Hz)², lightly damped, sampled at every RK4 step of
/// 1e-5 s for 2 s (0.5 Hz bins). The interpolated peak lies within 0.05 Hz (a tenth of a bin)
/// of the analytic damped frequency f_n √(1 − ζ²).
#[test]
fn linear_spring_read_back_at_its_frequency() {
    let f_n = 187.3;
    let zeta = 0.01;
    let w = std::f64::consts::TAU * f_n;
    let dt = 1e-5;
    let mut y = [1e-6, 0.0];
    let mut xs = Vec::with_capacity(200_000);
    for _ in 0..200_000 {
        y = rk4_step(&y, dt, |_, s| [s[1], -w * w * s[0] - 2.0 * zeta * w * s[1]]);
        xs.push(y[0]);
    }
    let spec =
        SpectrumAnalyzer::new().amplitude_spectrum(&xs, dt, Window::Hann, true, Some(1000.0));
    let (f, _) = spec.peak_in(10.0, 1000.0).expect("peak");
    let f_d = f_n * (1.0 - zeta * zeta).sqrt();
    assert!((f - f_d).abs() < 0.05, "peak {f} Hz, analytic {f_d} Hz");
}
