//! The waterfall: one spectrum a speed as a heat map, with the BPF and natural-frequency lines
//! over it.

use super::*;

/// Colour map for the waterfall ([`crate::view::heat_color`]).
pub(super) fn heat(t: f32) -> Color32 {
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
    // The image is rebuilt only when the waterfall or the axis changed (a sweep's 90 rows of
    // 480 bins are 43 000 log10s and a texture upload).
    let tex = match &cache.waterfall {
        Some((v, a, t, ext)) if *v == w.version && *a == axis => Some((t.clone(), *ext)),
        _ => waterfall_image(w, axis).map(|(img, ext)| {
            let t = ui
                .ctx()
                .load_texture("waterfall", img, TextureOptions::NEAREST);
            cache.waterfall = Some((w.version, axis, t.clone(), ext));
            (t, ext)
        }),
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
            let mut note = None;
            if let Some((t, ext)) = &tex {
                p.add(PlotImage::new(
                    "waterfall",
                    t.id(),
                    PlotPoint::new(0.5 * (ext[0] + ext[1]), 0.5 * (ext[2] + ext[3])),
                    egui::vec2((ext[1] - ext[0]) as f32, (ext[3] - ext[2]) as f32),
                ));
            }
            let Some(d) = &derived else {
                return (Vec::new(), None);
            };
            let k_rate = bpf_per_rpm.max(0.0);
            let t = current_transform(p);
            let ctx = p.ctx().clone();
            let mut labels = Vec::new();
            let mut obstacles = Vec::new();
            let fnat = match axis {
                Axis::X => ("f_x", d.natural_frequencies_hz.x),
                Axis::Y => ("f_y", d.natural_frequencies_hz.y),
            };
            // The crossing first: it is what the diagram is for.
            if k_rate > 0.0 {
                for k in 1..=3 {
                    let rpm = fnat.1 / (k as f64 * k_rate);
                    if rpm >= rpm_lo && rpm <= rpm_hi {
                        obstacles.push(egui::Rect::from_center_size(
                            t.position_from_point(&PlotPoint::new(rpm, fnat.1)),
                            egui::vec2(9.0, 9.0),
                        ));
                        p.points(
                            Points::new("", vec![[rpm, fnat.1]])
                                .radius(if k == 1 { 4.5 } else { 3.0 })
                                .color(Color32::WHITE),
                        );
                        if k == 1 {
                            let text = format!("critical speed {rpm:.0} rpm");
                            let at = t.position_from_point(&PlotPoint::new(rpm, fnat.1));
                            let size = label_size(&ctx, &text);
                            // Below the crossing first (the BPF line rises to the right).
                            let mut c = crate::ui::labels::around_point(at, size);
                            c.swap(0, 1);
                            labels.push(PlotLabel {
                                text,
                                color: Color32::WHITE,
                                candidates: c,
                            });
                        }
                    }
                }
            }
            // BPF per rpm is constant for a fixed outer race: f = k · rpm · bpf_per_rpm.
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
                let text = if k == 1 {
                    "BPF".to_string()
                } else {
                    format!("{k}×BPF")
                };
                let at = t.position_from_point(&PlotPoint::new(x_end, y_end));
                let size = label_size(&ctx, &text);
                // Left of the end, above the line, then below it, then further down the line.
                let mut c = vec![
                    egui::Rect::from_min_size(at - size - egui::vec2(2.0, 0.0), size),
                    egui::Rect::from_min_size(at + egui::vec2(-size.x - 2.0, 2.0), size),
                ];
                for back in 1..=4 {
                    let x = rpm_hi - (rpm_hi - rpm_lo) * 0.12 * back as f64;
                    let q = t.position_from_point(&PlotPoint::new(x, k as f64 * k_rate * x));
                    c.push(egui::Rect::from_min_size(q - size - egui::vec2(2.0, 0.0), size));
                    c.push(egui::Rect::from_min_size(q + egui::vec2(2.0, 2.0), size));
                }
                labels.push(PlotLabel {
                    text,
                    color: BPF_COLOR,
                    candidates: c,
                });
            }
            p.hline(
                HLine::new("", fnat.1)
                    .color(NATURAL_COLOR)
                    .style(LineStyle::dashed_loose()),
            );
            let text = format!("{} = {:.1} Hz", fnat.0, fnat.1);
            let at = t.position_from_point(&PlotPoint::new(rpm_lo, fnat.1));
            let size = label_size(&ctx, &text);
            labels.push(PlotLabel {
                text,
                color: NATURAL_COLOR,
                candidates: (0..6)
                    .flat_map(|k| {
                        let x = at.x + 3.0 + k as f32 * 0.5 * size.x;
                        [
                            egui::Rect::from_min_size(egui::pos2(x, at.y - size.y - 1.0), size),
                            egui::Rect::from_min_size(egui::pos2(x, at.y + 1.0), size),
                        ]
                    })
                    .collect(),
            });
            if data.rpm_now > 0.0 {
                p.vline(
                    VLine::new("", data.rpm_now)
                        .color(Color32::from_gray(200))
                        .width(0.5),
                );
            }
            if w.rows.len() <= 1 {
                let live = crate::sim::LiveSettings::default();
                let steady_s = live.settle_s + live.spectrum_window_s;
                let text = match w.rows.first() {
                    Some(r) => format!(
                        "One speed so far ({:.0} rpm): each speed held steady for {:.1} s adds \
                         a column. Move the speed slider, or press \u{201c}full sweep\u{201d} to fill \
                         {:.0}–{:.0} rpm in the background.",
                        r.rpm, steady_s, rpm_lo, rpm_hi
                    ),
                    None => format!(
                        "No speeds yet: each speed held steady for {:.1} s adds a column. Wait, \
                         move the speed slider, or press \u{201c}full sweep\u{201d} to fill \
                         {:.0}–{:.0} rpm in the background.",
                        steady_s, rpm_lo, rpm_hi
                    ),
                };
                note = Some(text);
            }
            if let Some(text) = &note {
                obstacles.push(note_band(&ctx, t.frame(), text).0);
            }
            (draw_labels(p, labels, &obstacles, WATERFALL_LABELS), note)
        });
    let (left_out, note) = resp.inner;
    if let Some(text) = note {
        empty_note(ui, resp.transform.frame(), &text);
    }
    let mut tip = String::from(
        "Waterfall (Campbell diagram): the spectrum of each visited speed, colour = amplitude \
         (log scale). Green lines: BPF and its harmonics against speed. Dashed: the natural \
         frequency. Where a BPF line crosses it the bearing resonates: the critical speed \
         (the paper: 3050 rpm in x, about 2500 rpm in y).",
    );
    if !left_out.is_empty() {
        tip.push_str(&format!(
            " Labels left out for lack of room: {}.",
            left_out.join(", ")
        ));
    }
    resp.response.on_hover_text(tip);
}

/// The band of a note across the top of a plot frame and its laid-out text.
pub(super) fn note_band(
    ctx: &egui::Context,
    plot_frame: &egui::Rect,
    text: &str,
) -> (egui::Rect, std::sync::Arc<egui::Galley>) {
    let frame = plot_frame.shrink(6.0);
    let font = egui::TextStyle::Small.resolve(&ctx.global_style());
    let galley = ctx.fonts_mut(|f| {
        f.layout(
            text.to_owned(),
            font,
            Color32::from_gray(230),
            frame.width(),
        )
    });
    (
        egui::Rect::from_min_size(frame.left_top(), galley.size()).expand(3.0),
        galley,
    )
}
