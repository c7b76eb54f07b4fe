//! The diagnosis plots: the squared envelope spectrum with its fault lines, the figure the
//! command line writes, and a measured record beside the simulation.

use super::*;

/// Where the diagnosis plot records its placed labels (for the layout tests).
pub const DIAGNOSIS_LABELS: &str = "ballpass.layout.labels.diagnosis";

/// A fault's colour in the diagnosis plot.
pub fn fault_color(f: crate::analysis::diagnose::Fault) -> Color32 {
    use crate::analysis::diagnose::Fault;
    match f {
        Fault::Inner => Color32::from_rgb(80, 200, 255),
        Fault::Outer => Color32::from_rgb(255, 150, 60),
        Fault::Ball => Color32::from_rgb(235, 90, 200),
        Fault::Cage => Color32::from_gray(170),
    }
}

/// The squared envelope spectrum of a diagnosis with its fault lines: each fault's harmonics
/// where the kinematics put them (dotted, in the fault's colour), the lines found (a dot, with
/// the harmonic's label when it stands `threshold` dB over its floor) and the sidebands (small
/// dots). `unit` is the record's (the spectrum is in its square).
pub fn diagnosis(
    ui: &mut egui::Ui,
    d: &crate::analysis::diagnose::Diagnosis,
    unit: &str,
    height: f32,
) -> Vec<String> {
    use crate::analysis::diagnose::Fault;
    let s = &d.envelope_spectrum;
    let fmax = s.freq_hz.last().copied().unwrap_or(1.0);
    let top = s.amplitude.iter().skip(2).copied().fold(1e-30, f64::max);
    let pts: PlotPoints<'static> = s
        .freq_hz
        .iter()
        .zip(&s.amplitude)
        .skip(1)
        .map(|(f, a)| [*f, *a])
        .collect::<Vec<_>>()
        .into();
    let resp = Plot::new("diagnosis")
        .show_background(false)
        .height(height)
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .default_x_bounds(0.0, fmax)
        .default_y_bounds(0.0, top * 1.25)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("frequency (Hz)")
        .y_axis_label(format!("squared envelope ({unit}²)"))
        .show(ui, |p| {
            let faults = [Fault::Inner, Fault::Outer, Fault::Ball, Fault::Cage];
            let rate = |f: Fault| {
                let c = &d.frequencies_hz;
                match f {
                    Fault::Inner => c.bpfi_hz,
                    Fault::Outer => c.bpfo_hz,
                    Fault::Ball => 2.0 * c.bsf_hz,
                    Fault::Cage => c.ftf_hz,
                }
            };
            for f in faults {
                let r = rate(f);
                let mut h = 1;
                while h as f64 * r < fmax && h <= 6 && r > 0.0 {
                    p.vline(
                        VLine::new(if h == 1 { f.rate_label() } else { "" }, h as f64 * r)
                            .color(fault_color(f).gamma_multiply(0.55))
                            .style(LineStyle::dotted_loose())
                            .width(1.0),
                    );
                    h += 1;
                }
            }
            p.line(
                Line::new("envelope", pts)
                    .color(Color32::from_gray(225))
                    .width(1.2),
            );
            let mut marks: Vec<(String, Color32, f64, usize)> = Vec::new();
            for l in &d.lines {
                let c = fault_color(l.fault);
                let strong = l.prominence_db >= d.threshold_db;
                let dot = egui_plot::Points::new("", vec![[l.freq_hz, l.amplitude]])
                    .color(if strong { c } else { c.gamma_multiply(0.5) })
                    .radius(if l.sideband == 0 { 3.5 } else { 2.0 });
                p.points(dot);
                if strong && l.sideband == 0 && l.fault != Fault::Cage {
                    let name = if l.harmonic == 1 {
                        l.fault.rate_label().to_string()
                    } else {
                        format!("{}×{}", l.harmonic, l.fault.rate_label())
                    };
                    let fault_rank = match Some(l.fault) == d.fault() {
                        true => 0,
                        false => 1,
                    };
                    marks.push((name, c, l.freq_hz, fault_rank));
                }
            }
            // The verdict's lines first (they get the best places).
            marks.sort_by_key(|m| m.3);
            let t = current_transform(p);
            let frame = *t.frame();
            let ctx = p.ctx().clone();
            let labels = line_labels(p, marks, "BPFO");
            let body = egui::TextStyle::Body.resolve(&ctx.global_style());
            let line_h = ctx.fonts_mut(|f| f.row_height(&body)) + 3.0;
            let legend = egui::Rect::from_min_max(
                egui::pos2(frame.right() - 110.0, frame.top()),
                egui::pos2(frame.right(), frame.top() + 5.0 * line_h + 16.0),
            );
            draw_labels(p, labels, &[legend], DIAGNOSIS_LABELS)
        });
    resp.response.on_hover_text(
        "Squared envelope spectrum of the band the kurtogram chose. Dotted: each fault's \
         frequency and harmonics from the kinematics (BPFI blue, BPFO orange, 2·BSF magenta, \
         FTF grey); dots: the highest line within the slip tolerance, labelled when it stands \
         out of the local floor by the verdict threshold; small dots: sidebands (BPFI ± f_s, \
         2·BSF ± FTF).",
    );
    resp.inner
}

/// A diagnosis as a figure: the verdict, the record, the band and scores, and the envelope
/// spectrum ([`diagnosis`]). For `ballpass diagnose --png` and the app's measured panel.
pub fn diagnosis_figure(
    ui: &mut egui::Ui,
    d: &crate::analysis::diagnose::Diagnosis,
    title: &str,
    unit: &str,
) {
    let name = |v: &str| match v {
        "inner" => "inner race fault",
        "outer" => "outer race fault",
        "ball" => "ball fault",
        _ => "no fault found",
    };
    let mut verdict = name(d.verdict).to_string();
    for other in &d.ambiguous_with {
        verdict.push_str(" or ");
        verdict.push_str(name(other));
    }
    let vc = d
        .fault()
        .map_or(Color32::from_rgb(120, 230, 120), fault_color);
    ui.horizontal(|ui| {
        ui.heading("Verdict:");
        ui.heading(egui::RichText::new(verdict).color(vc).strong());
        ui.label(format!(
            "   scores: inner {:.1} dB, outer {:.1} dB, ball {:.1} dB (a verdict needs {:.0} dB)",
            d.scores.inner, d.scores.outer, d.scores.ball, d.threshold_db
        ));
    });
    if !d.ambiguous_with.is_empty() {
        ui.label(
            "Their lines lie within the slip tolerance of each other: the envelope spectrum \
             cannot tell these faults apart.",
        );
    }
    ui.label(
        "Every bearing, healthy or not, vibrates at the ball pass frequency (BPF = BPFO when the \
         outer race stands still): the stiffness varies as the balls pass. A spall adds impacts, \
         which make the demodulation band impulsive (spectral kurtosis) and its envelope show \
         the fault's lines; the verdict needs both.",
    );
    ui.label(title);
    let f = &d.frequencies_hz;
    ui.label(format!(
        "{:.0} rpm (f_s {:.2} Hz): BPFO {:.2} Hz, BPFI {:.2} Hz, 2·BSF {:.2} Hz, FTF {:.2} Hz · \
         band {:.0}–{:.0} Hz ({}spectral kurtosis {:.2}) · {:.0} Hz sampling, {:.1} s",
        d.rpm,
        f.shaft_hz,
        f.bpfo_hz,
        f.bpfi_hz,
        2.0 * f.bsf_hz,
        f.ftf_hz,
        d.band.lo_hz,
        d.band.hi_hz,
        d.route.words(&d.band),
        d.band.kurtosis,
        d.fs_hz,
        d.duration_s
    ));
    let h = ui.available_height().max(120.0);
    diagnosis(ui, d, unit, h);
}

/// Colour of the measured trace beside the simulated one.
pub const MEASURED_COLOR: Color32 = Color32::from_rgb(240, 240, 240);

/// Colour of the simulated trace beside the measured one.
pub const SIMULATED_COLOR: Color32 = Color32::from_rgb(120, 230, 120);

/// A measured record's spectrum beside the simulated one (log amplitude): the amplitude spectra
/// or, with `envelope`, the squared envelope spectra, with the fault frequencies and their first
/// harmonics dotted in each fault's colour, up to `max_freq_hz`.
pub fn comparison(
    ui: &mut egui::Ui,
    c: &crate::analysis::compare::Comparison,
    envelope: bool,
    max_freq_hz: f64,
    height: f32,
) {
    use crate::analysis::diagnose::Fault;
    let pick = |side: &crate::analysis::compare::Side| {
        if envelope {
            side.diagnosis.envelope_spectrum.clone()
        } else {
            side.spectrum.clone()
        }
    };
    let (m, sim) = (pick(&c.measured), pick(&c.simulated));
    let fmax = max_freq_hz
        .min(m.freq_hz.last().copied().unwrap_or(1.0))
        .max(1.0);
    let series = |s: &crate::analysis::spectrum::Spectrum, ymin: f64| -> PlotPoints<'static> {
        s.freq_hz
            .iter()
            .zip(&s.amplitude)
            .skip(1)
            .take_while(|(f, _)| **f <= fmax)
            .map(|(f, a)| [*f, log_amp(*a).max(ymin)])
            .collect::<Vec<_>>()
            .into()
    };
    let top = m
        .amplitude
        .iter()
        .chain(&sim.amplitude)
        .skip(1)
        .copied()
        .fold(1e-13, f64::max);
    let ymax = log_amp(top) + 0.4;
    // Low enough for both floors (a healthy simulation's envelope may lie decades under a
    // measured record's): a decade under the lower median, at most ten decades in all.
    let median = |s: &crate::analysis::spectrum::Spectrum| {
        let mut v: Vec<f64> = s.amplitude.iter().skip(1).copied().collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(1e-13)
    };
    let ymin = (log_amp(median(&m).min(median(&sim))) - 1.0).clamp(ymax - 10.0, ymax - 3.0);
    let unit = if envelope {
        format!("{}²", c.unit)
    } else {
        c.unit.clone()
    };
    let f = &c.measured.diagnosis.frequencies_hz;
    frequency_plot(("comparison", envelope), height, fmax, (ymin, ymax))
        .y_axis_label(if envelope {
            format!("squared envelope ({unit})")
        } else {
            format!("amplitude ({unit})")
        })
        .y_axis_formatter(log_axis)
        .show(ui, |p| {
            for (fault, rate) in [
                (Fault::Inner, f.bpfi_hz),
                (Fault::Outer, f.bpfo_hz),
                (Fault::Ball, 2.0 * f.bsf_hz),
            ] {
                for h in 1..=3 {
                    let x = h as f64 * rate;
                    if x > 0.0 && x < fmax {
                        p.vline(
                            VLine::new(if h == 1 { fault.rate_label() } else { "" }, x)
                                .color(fault_color(fault).gamma_multiply(0.7))
                                .style(LineStyle::dotted_loose()),
                        );
                    }
                }
            }
            p.line(
                Line::new("simulated", series(&sim, ymin))
                    .color(SIMULATED_COLOR)
                    .width(1.2),
            );
            p.line(
                Line::new("measured", series(&m, ymin))
                    .color(MEASURED_COLOR)
                    .width(1.2),
            );
        });
}

/// The heading of a comparison: both sources, their verdicts and bands.
pub fn comparison_header(
    ui: &mut egui::Ui,
    c: &crate::analysis::compare::Comparison,
    bearing: &str,
) {
    let verdict = |d: &crate::analysis::diagnose::Diagnosis| {
        let col = d
            .fault()
            .map_or(Color32::from_rgb(120, 230, 120), fault_color);
        egui::RichText::new(d.verdict).color(col).strong()
    };
    ui.horizontal(|ui| {
        ui.label(
            egui::RichText::new("measured")
                .color(MEASURED_COLOR)
                .strong(),
        );
        ui.label(format!("{} ·", c.measured.label));
        ui.label("verdict");
        ui.label(verdict(&c.measured.diagnosis));
        ui.label(format!(
            "· band {:.0}–{:.0} Hz",
            c.measured.diagnosis.band.lo_hz, c.measured.diagnosis.band.hi_hz
        ));
    });
    ui.horizontal(|ui| {
        ui.label(
            egui::RichText::new("simulated")
                .color(SIMULATED_COLOR)
                .strong(),
        );
        ui.label(format!("{bearing}, {} ·", c.simulated.label));
        ui.label("verdict");
        ui.label(verdict(&c.simulated.diagnosis));
        ui.label(format!(
            "· band {:.0}–{:.0} Hz",
            c.simulated.diagnosis.band.lo_hz, c.simulated.diagnosis.band.hi_hz
        ));
    });
    let f = &c.measured.diagnosis.frequencies_hz;
    ui.label(format!(
        "{:.0} rpm: BPFO {:.2} Hz, BPFI {:.2} Hz, 2·BSF {:.2} Hz (dotted: 1×–3×)",
        c.rpm,
        f.bpfo_hz,
        f.bpfi_hz,
        2.0 * f.bsf_hz
    ));
}
