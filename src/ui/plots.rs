//! The plots (egui_plot): live spectrum, waterfall with its Campbell lines, time signal, orbit.

use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use egui_plot::{
    HLine, Legend, Line, LineStyle, Plot, PlotImage, PlotPoint, PlotPoints, Points, Text, VLine,
};

use super::{Axis, PanelData, UiState};
use crate::analysis::spectrum::SpeedSpectrum;
use crate::sim::Waterfall;

/// Colour of x data.
pub const X_COLOR: Color32 = Color32::from_rgb(80, 170, 255);
/// Colour of y data.
pub const Y_COLOR: Color32 = Color32::from_rgb(255, 150, 60);
/// Colour of BPF lines.
pub const BPF_COLOR: Color32 = Color32::from_rgb(120, 230, 120);
/// Colour of natural-frequency lines.
pub const NATURAL_COLOR: Color32 = Color32::from_rgb(235, 90, 200);
/// Colour of fault-frequency lines.
pub const FAULT_COLOR: Color32 = Color32::from_rgb(240, 220, 80);

/// Textures kept between frames.
#[derive(Default)]
pub struct PlotCache {
    waterfall: Option<(u64, Axis, TextureHandle)>,
}

impl std::fmt::Debug for PlotCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("PlotCache")
    }
}

/// log10 of an amplitude in metres, floored at 1e-13 m.
fn log_amp(a: f64) -> f64 {
    a.max(1e-13).log10()
}

fn log_axis(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let v = mark.value;
    if (v - v.round()).abs() < 1e-6 {
        format!("1e{}", v.round() as i64)
    } else {
        String::new()
    }
}

/// The live spectrum: x and y amplitude (log scale), BPF and its harmonics, the natural
/// frequencies and, with defects, the fault frequencies, each labelled.
pub fn spectrum(ui: &mut egui::Ui, data: &PanelData, height: f32) {
    let Some(s) = &data.spectrum else {
        ui.label("The spectrum appears after the first half second.");
        return;
    };
    let fmax = if s.is_empty() {
        1000.0
    } else {
        s.max_freq_hz()
    };
    let top = s.x_m.iter().chain(&s.y_m).copied().fold(1e-12, f64::max);
    let ymax = log_amp(top) + 0.6;
    let ymin = ymax - 5.5;
    let series = |sp: &SpeedSpectrum, amp: &[f64]| -> PlotPoints<'static> {
        amp.iter()
            .enumerate()
            .map(|(k, a)| [sp.freq_hz(k), log_amp(*a).max(ymin)])
            .collect::<Vec<_>>()
            .into()
    };
    let resp = Plot::new("spectrum")
        .show_background(false)
        .height(height)
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .default_x_bounds(0.0, fmax)
        .default_y_bounds(ymin, ymax)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("frequency (Hz)")
        .y_axis_label("amplitude (m)")
        .y_axis_formatter(log_axis)
        .show(ui, |p| {
            if let Some(h) = &data.healthy_spectrum {
                p.line(
                    Line::new("x healthy", series(h, &h.x_m))
                        .color(Color32::from_gray(150))
                        .style(LineStyle::dotted_dense()),
                );
            }
            // y first, so that x (the gravity axis, the paper's Fig. 6) is drawn on top.
            p.line(Line::new("y", series(s, &s.y_m)).color(Y_COLOR).width(1.5));
            p.line(Line::new("x", series(s, &s.x_m)).color(X_COLOR).width(1.5));
            marker_lines(p, s, data, fmax, ymax);
        });
    resp.response.on_hover_text(
        "Vibration spectrum of the shaft centre over the last half second (Hann window, \
         calibrated so that a sine of amplitude A reads A). Green: the ball pass frequency \
         BPF = Z·f_cage and its harmonics, the varying-compliance excitation every healthy \
         bearing has. Magenta: the natural frequencies f_x, f_y. Resonance: when a BPF line \
         sits on a natural frequency its amplitude peaks.",
    );
}

fn marker_lines(
    p: &mut egui_plot::PlotUi,
    s: &SpeedSpectrum,
    data: &PanelData,
    fmax: f64,
    ymax: f64,
) {
    let label_y = ymax - 0.25;
    for k in 1..=5 {
        let f = k as f64 * s.bpf_hz;
        if f > fmax || f <= 0.0 {
            break;
        }
        let name = if k == 1 {
            "BPF".to_string()
        } else {
            format!("{k}×")
        };
        // Marker lines carry no legend name: the labels on the plot name them.
        p.vline(
            VLine::new("", f)
                .color(BPF_COLOR.gamma_multiply(0.7))
                .width(1.0),
        );
        p.text(
            Text::new("", PlotPoint::new(f, label_y), name)
                .color(BPF_COLOR)
                .anchor(egui::Align2::LEFT_CENTER),
        );
    }
    if let (Some(d), Some(c)) = (&data.summary, &data.frequencies) {
        for (name, f) in [
            ("f_x", d.natural_frequencies_hz.x),
            ("f_y", d.natural_frequencies_hz.y),
        ] {
            if f > 0.0 && f < fmax {
                p.vline(
                    VLine::new("", f)
                        .color(NATURAL_COLOR)
                        .style(LineStyle::dashed_loose())
                        .width(1.0),
                );
                let dy = if name == "f_x" { 0.45 } else { 0.85 };
                p.text(
                    Text::new("", PlotPoint::new(f, label_y - dy), name)
                        .color(NATURAL_COLOR)
                        .anchor(egui::Align2::RIGHT_CENTER),
                );
            }
        }
        if data.has_defects {
            for (name, f) in [
                ("BPFO", c.bpfo_hz),
                ("BPFI", c.bpfi_hz),
                ("2·BSF", 2.0 * c.bsf_hz),
                ("FTF", c.ftf_hz),
            ] {
                if f > 0.0 && f < fmax {
                    p.vline(
                        VLine::new("", f)
                            .color(FAULT_COLOR.gamma_multiply(0.6))
                            .style(LineStyle::dotted_loose()),
                    );
                    p.text(
                        Text::new("", PlotPoint::new(f, label_y - 1.3), name)
                            .color(FAULT_COLOR)
                            .anchor(egui::Align2::LEFT_CENTER),
                    );
                }
            }
            // Shaft-speed sidebands of BPFI (an inner-race defect turning through the load
            // zone modulates its impacts at f_s) and cage sidebands of 2·BSF.
            for f in [
                c.bpfi_hz - c.shaft_hz,
                c.bpfi_hz + c.shaft_hz,
                2.0 * c.bsf_hz - c.ftf_hz,
                2.0 * c.bsf_hz + c.ftf_hz,
            ] {
                if f > 0.0 && f < fmax {
                    p.vline(
                        VLine::new("", f)
                            .color(FAULT_COLOR.gamma_multiply(0.3))
                            .style(LineStyle::dotted_dense()),
                    );
                }
            }
        }
    }
}

/// Colour map for the waterfall ([`crate::view::heat_color`]).
fn heat(t: f32) -> Color32 {
    let c = crate::view::heat_color(t);
    let b = |k: usize| (c[k] * 255.0) as u8;
    Color32::from_rgb(b(0), b(1), b(2))
}

/// The waterfall as an image: columns are speeds (uniform bins over the covered range; empty
/// bins stay dark), rows are frequencies from the top (highest) down; colour is log amplitude
/// over 4.5 decades below the maximum. Returns the image and its (rpm, Hz) extent.
pub fn waterfall_image(w: &Waterfall, axis: Axis) -> Option<(ColorImage, [f64; 4])> {
    let (first, last) = (w.rows.first()?, w.rows.last()?);
    let nf = w.bins();
    if nf < 2 {
        return None;
    }
    let (r0, r1) = (first.rpm, last.rpm.max(first.rpm + 1.0));
    let spacing = if w.rows.len() > 1 {
        w.rows
            .windows(2)
            .map(|p| p[1].rpm - p[0].rpm)
            .fold(f64::INFINITY, f64::min)
            .max(1.0)
    } else {
        50.0
    };
    let cols = (((r1 - r0) / spacing).round() as usize + 1).clamp(1, 400);
    let rows = nf.min(300);
    let stride = nf.div_ceil(rows);
    let amp = |r: &SpeedSpectrum, i: usize| match axis {
        Axis::X => r.x_m.get(i).copied().unwrap_or(0.0),
        Axis::Y => r.y_m.get(i).copied().unwrap_or(0.0),
    };
    let top = w
        .rows
        .iter()
        .flat_map(|r| (1..nf).map(move |i| amp(r, i)))
        .fold(1e-15, f64::max);
    let lo = log_amp(top) - 4.5;
    let mut pixels = vec![heat(0.0); cols * rows];
    let col_width = (r1 - r0) / (cols.max(2) - 1) as f64;
    for r in &w.rows {
        let c = if cols == 1 {
            0
        } else {
            (((r.rpm - r0) / col_width).round() as usize).min(cols - 1)
        };
        for row in 0..rows {
            // Max-pool the bins that fall into this pixel row and its neighbours, so that a
            // line one bin wide stays visible.
            let i0 = (row * stride).saturating_sub(stride);
            let a = (i0..((row + 2) * stride).min(nf))
                .map(|i| amp(r, i))
                .fold(0.0, f64::max);
            let t = ((log_amp(a) - lo) / 4.5) as f32;
            pixels[(rows - 1 - row) * cols + c] = heat(t);
        }
    }
    let half = if cols > 1 { 0.5 * col_width } else { 25.0 };
    let f_top = first.freq_hz((rows * stride).min(nf) - 1);
    Some((
        ColorImage::new([cols, rows], pixels),
        [r0 - half, r1 + half, 0.0, f_top],
    ))
}

/// The waterfall (Campbell diagram): spectra against speed for one axis, the BPF harmonics'
/// lines k·BPF(rpm), the natural frequencies, and their crossings labelled as critical speeds.
pub fn waterfall(
    ui: &mut egui::Ui,
    state: &UiState,
    data: &PanelData,
    cache: &mut PlotCache,
    height: f32,
) {
    let w = &data.waterfall;
    let axis = state.waterfall_axis;
    let tex = match (&cache.waterfall, waterfall_image(w, axis)) {
        (Some((v, a, t)), Some((_, ext))) if *v == w.version && *a == axis => {
            Some((t.clone(), ext))
        }
        (_, Some((img, ext))) => {
            let t = ui
                .ctx()
                .load_texture("waterfall", img, TextureOptions::NEAREST);
            cache.waterfall = Some((w.version, axis, t.clone()));
            Some((t, ext))
        }
        (_, None) => None,
    };
    let (rpm_lo, rpm_hi) = (
        state.sweep_from_rpm,
        state.sweep_to_rpm.max(state.sweep_from_rpm + 1.0),
    );
    let fmax = if w.rows.is_empty() {
        1200.0
    } else {
        w.max_freq_hz()
    }
    .max(100.0);
    let derived = data.summary.clone();
    let bpf_per_rpm = derived.as_ref().map(|d| d.bpf_hz_per_rpm).unwrap_or(0.0);
    let resp = Plot::new(("waterfall", axis == Axis::X))
        .show_background(false)
        .height(height)
        .default_x_bounds(rpm_lo, rpm_hi)
        .default_y_bounds(0.0, fmax)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("shaft speed (rpm)")
        .y_axis_label("frequency (Hz)")
        .show(ui, |p| {
            if let Some((t, ext)) = &tex {
                p.add(PlotImage::new(
                    "waterfall",
                    t.id(),
                    PlotPoint::new(0.5 * (ext[0] + ext[1]), 0.5 * (ext[2] + ext[3])),
                    egui::vec2((ext[1] - ext[0]) as f32, (ext[3] - ext[2]) as f32),
                ));
            }
            let Some(d) = &derived else { return };
            // BPF per rpm is constant for a fixed outer race: f = k · rpm · bpf_per_rpm.
            let k_rate = bpf_per_rpm.max(0.0);
            for k in 1..=3 {
                let pts: PlotPoints = vec![
                    [rpm_lo, k as f64 * k_rate * rpm_lo],
                    [rpm_hi, k as f64 * k_rate * rpm_hi],
                ]
                .into();
                p.line(Line::new("", pts).color(BPF_COLOR).width(1.0));
                // Label each line at its right end (inside the plot).
                let (x_end, y_end) = if k as f64 * k_rate * rpm_hi > 0.95 * fmax {
                    (0.95 * fmax / (k as f64 * k_rate), 0.95 * fmax)
                } else {
                    (rpm_hi, k as f64 * k_rate * rpm_hi)
                };
                let name = if k == 1 {
                    "BPF".to_string()
                } else {
                    format!("{k}×BPF")
                };
                p.text(
                    Text::new("", PlotPoint::new(x_end, y_end), name)
                        .color(BPF_COLOR)
                        .anchor(egui::Align2::RIGHT_BOTTOM),
                );
            }
            let fnat = match axis {
                Axis::X => ("f_x", d.natural_frequencies_hz.x),
                Axis::Y => ("f_y", d.natural_frequencies_hz.y),
            };
            p.hline(
                HLine::new("", fnat.1)
                    .color(NATURAL_COLOR)
                    .style(LineStyle::dashed_loose()),
            );
            p.text(
                Text::new(
                    "",
                    PlotPoint::new(rpm_lo, fnat.1),
                    format!("{} = {:.1} Hz", fnat.0, fnat.1),
                )
                .color(NATURAL_COLOR)
                .anchor(egui::Align2::LEFT_BOTTOM),
            );
            if k_rate > 0.0 {
                for k in 1..=3 {
                    let rpm = fnat.1 / (k as f64 * k_rate);
                    if rpm >= rpm_lo && rpm <= rpm_hi {
                        p.points(
                            Points::new("", vec![[rpm, fnat.1]])
                                .radius(if k == 1 { 4.5 } else { 3.0 })
                                .color(Color32::WHITE),
                        );
                        if k == 1 {
                            p.text(
                                Text::new(
                                    "",
                                    PlotPoint::new(rpm, fnat.1),
                                    format!("critical speed {rpm:.0} rpm"),
                                )
                                .color(Color32::WHITE)
                                .anchor(egui::Align2::LEFT_TOP),
                            );
                        }
                    }
                }
            }
            if data.rpm_now > 0.0 {
                p.vline(
                    VLine::new("", data.rpm_now)
                        .color(Color32::from_gray(200))
                        .width(0.5),
                );
            }
        });
    resp.response.on_hover_text(
        "Waterfall (Campbell diagram): the spectrum of each visited speed, colour = amplitude \
         (log scale). Green lines: BPF and its harmonics against speed. Dashed: the natural \
         frequency. Where a BPF line crosses it the bearing resonates: the critical speed \
         (the paper: 3050 rpm in x, about 2500 rpm in y).",
    );
}

/// Means of x and y over a (t, x, y) record, m.
fn signal_means(signal: &[[f64; 3]]) -> (f64, f64) {
    let n = signal.len().max(1) as f64;
    (
        signal.iter().map(|p| p[1]).sum::<f64>() / n,
        signal.iter().map(|p| p[2]).sum::<f64>() / n,
    )
}

/// The last tenth of a second of x and y about their means, µm.
pub fn time_signal(ui: &mut egui::Ui, data: &PanelData, height: f32) {
    if data.signal.is_empty() {
        return;
    }
    let (mx, my) = signal_means(&data.signal);
    let t0 = data.signal[0][0];
    let pts = |k: usize, m: f64| -> PlotPoints<'static> {
        data.signal
            .iter()
            .map(|p| [(p[0] - t0) * 1e3, (p[k] - m) * 1e6])
            .collect::<Vec<_>>()
            .into()
    };
    let resp = Plot::new("signal")
        .show_background(false)
        .height(height)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("time (ms)")
        .y_axis_label("µm about the mean")
        .show(ui, |p| {
            p.line(Line::new("x", pts(1, mx)).color(X_COLOR));
            p.line(Line::new("y", pts(2, my)).color(Y_COLOR));
        });
    resp.response.on_hover_text(
        "Time signal: the shaft centre's displacement about its static position (gravity \
         deflects it along x), over the last 0.1 s.",
    );
}

/// The shaft centre's orbit about its mean, µm, with x (gravity) pointing down.
pub fn orbit(ui: &mut egui::Ui, data: &PanelData, height: f32) {
    if data.signal.is_empty() {
        return;
    }
    let (mx, my) = signal_means(&data.signal);
    let pts: PlotPoints = data
        .signal
        .iter()
        .map(|p| [(p[2] - my) * 1e6, -(p[1] - mx) * 1e6])
        .collect::<Vec<_>>()
        .into();
    let resp = Plot::new("orbit")
        .show_background(false)
        .height(height)
        .data_aspect(1.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("y (µm)")
        .y_axis_label("−x (µm)")
        .show(ui, |p| {
            p.line(Line::new("orbit", pts).color(Color32::from_rgb(60, 220, 255)));
        });
    resp.response.on_hover_text(
        "Orbit of the shaft centre about its mean over the last 0.1 s, seen along the shaft \
         (down is the gravity direction x). Near a resonance it opens up along that axis.",
    );
}
