//! The colours that carry meaning, shared by the 3D view and the panels: contact regimes, the
//! force scale, the waterfall's amplitude map. sRGB, 0–1.

use crate::physics::plastic::Regime;

/// Colour of a contact regime (the balls and the legend).
pub fn regime_color(r: Regime) -> [f32; 4] {
    match r {
        Regime::Unloaded => [0.55, 0.57, 0.62, 1.0],
        Regime::Elastic => [0.20, 0.78, 0.32, 1.0],
        Regime::SubsurfacePlastic => [0.98, 0.85, 0.15, 1.0],
        Regime::ElasticPlastic => [0.98, 0.52, 0.10, 1.0],
        Regime::FullyPlastic => [0.92, 0.15, 0.15, 1.0],
    }
}

/// Colour for a force as a fraction of the scale (0–1): dark blue → cyan → yellow → red.
pub fn force_color(fraction: f64) -> [f32; 4] {
    let [r, g, b] = color_ramp(
        &[
            (0.0, [0.12, 0.14, 0.45]),
            (0.35, [0.10, 0.65, 0.85]),
            (0.7, [0.95, 0.90, 0.20]),
            (1.0, [0.95, 0.20, 0.10]),
        ],
        fraction as f32,
    );
    [r, g, b, 1.0]
}

/// The waterfall's amplitude map (log amplitude, 0–1): black → blue → magenta → orange → white.
pub fn heat_color(t: f32) -> [f32; 3] {
    color_ramp(
        &[
            (0.0, [0.02, 0.02, 0.06]),
            (0.3, [0.10, 0.15, 0.55]),
            (0.55, [0.65, 0.15, 0.60]),
            (0.8, [0.98, 0.55, 0.15]),
            (1.0, [1.0, 0.98, 0.85]),
        ],
        t,
    )
}

/// Piecewise-linear colour map through `stops` (position in [0, 1], sRGB), at `t` (clamped).
pub fn color_ramp(stops: &[(f32, [f32; 3])], t: f32) -> [f32; 3] {
    let t = t.clamp(0.0, 1.0);
    for w in stops.windows(2) {
        let (t0, a) = w[0];
        let (t1, b) = w[1];
        if t <= t1 {
            let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
            return std::array::from_fn(|k| a[k] + u * (b[k] - a[k]));
        }
    }
    stops.last().map_or([1.0; 3], |s| s.1)
}
