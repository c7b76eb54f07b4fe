//! The Derived quantities section: what the running model computes from the scenario
//! (frequencies, stiffness, loads, yield), with what each means.

use super::*;

/// The derived quantities of the running model and speed: first what the speed slider is for
/// (BPF against the natural frequencies, the critical speeds), then the contact. Each row wraps
/// its value under its name when the panel is narrow.
pub fn derived(ui: &mut egui::Ui, data: &PanelData) {
    let (Some(d), Some(f)) = (&data.summary, &data.frequencies) else {
        ui.label("—");
        return;
    };
    let row = |ui: &mut egui::Ui, k: &str, v: String, tip: &str| {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(format!("{k}:")).weak())
                .on_hover_text(tip);
            ui.label(RichText::new(v).strong()).on_hover_text(tip);
        });
    };
    row(
        ui,
        "BPF",
        format!("{:.2} Hz", f.bpf_hz),
        "Ball pass frequency at the target speed, Z·f_cage (Eq. 6–8).",
    );
    if d.axis_modes() {
        row(
            ui,
            "natural freq. f_x",
            format!("{:.2} Hz", d.natural_frequencies_hz.x),
            "Linearised at the static equilibrium with a ball at the bottom (the paper: 212.40 Hz).",
        );
        row(
            ui,
            "natural freq. f_y",
            format!("{:.2} Hz", d.natural_frequencies_hz.y),
            "The paper: 179.95 Hz. Lower than f_x: gravity loads the contacts along x, and Hertz contacts stiffen with load.",
        );
    } else {
        for (k, (m, label)) in d.modes.iter().zip(d.mode_labels).enumerate().rev() {
            let range = d.range.map_or_else(String::new, |r| {
                format!(
                    " ({:.0}–{:.0} over a ball pass)",
                    r.modes_hz[k].0, r.modes_hz[k].1
                )
            });
            row(
                ui,
                &format!("mode {label}"),
                format!(
                    "{:.1} Hz at {:.0}°{range}",
                    m.frequency_hz,
                    m.direction_rad.to_degrees()
                ),
                "The load is not along x: the modes lie along and across it (the tangent stiffness's principal directions, angle from x).",
            );
        }
    }
    row(
        ui,
        "critical speeds",
        format!("x {:.0}, y {:.0} rpm", d.critical_rpm.x, d.critical_rpm.y),
        "Speeds at which the BPF equals f_x and f_y.",
    );
    if d.axis_modes() {
        let range = match d.range {
            Some(r) => format!("{:.1}–{:.1} Hz", r.lo.y, r.hi.y),
            None => "…".into(),
        };
        row(
            ui,
            "f_y over a ball pass",
            range,
            "The stiffness varies as the balls move: the range over one ball-pass period.",
        );
    }
    row(
        ui,
        "contact stiffness K",
        format!("{:.3e} N/m^1.5", d.stiffness_n_per_m1_5),
        "Series Hertz stiffness of a ball's inner and outer contacts (Harris, exact elliptic integrals): Q = K δ^1.5.",
    );
    row(
        ui,
        "static deflection",
        format!("{:.3} µm", d.static_deflection_m.x * 1e6),
        "Shaft deflection under M g + P_x at static equilibrium.",
    );
    if let Some(b) = &d.most_loaded {
        row(
            ui,
            "most loaded ball",
            format!("{:.2} N, δ/δc = {:.2}", b.load_n, b.ratio),
            "Load and δ/δc of the most loaded ball at static equilibrium; δc is the critical interference (Eq. 1) where yield begins.",
        );
        row(
            ui,
            "its regime",
            b.regime.label().to_string(),
            "≤ 1 elastic; 1–6 a plastic zone below the surface; 6–68 elastic-plastic; > 68 fully plastic (Kogut & Etsion, as the paper states).",
        );
    }
    if let Some(b) = &d.bearing {
        if b.axial {
            row(
                ui,
                "contact angle",
                format!(
                    "{:.2}° ({:.1}–{:.1}°), nominal {:.0}°",
                    b.operating_contact_angle_deg,
                    b.contact_angle_range_deg.0,
                    b.contact_angle_range_deg.1,
                    b.nominal_contact_angle_deg
                ),
                "The loaded balls' mean contact angle under the static load, their range, and the nominal angle. An axial load or preload raises it; the BPF uses it, γ = (D/d_m) cos α (docs/model.md §7).",
            );
            row(
                ui,
                "loaded balls",
                format!("{} of {}", b.loaded_balls.0, b.loaded_balls.1),
                "Balls carrying load at rest. A preload or an axial load closes the unloaded zone.",
            );
            row(
                ui,
                "axial deflection z",
                format!("{:.3} µm", b.axial_deflection_m * 1e6),
                "The shaft's axial displacement under the axial load at the static state (a pair's from its preloaded position).",
            );
            row(
                ui,
                "axial stiffness k_z",
                format!(
                    "{:.3e} N/m, f_z {:.0} Hz",
                    b.axial_stiffness_n_per_m, b.axial_natural_frequency_hz
                ),
                "∂F_z/∂z at the static state and the axial natural frequency √(k_z/M)/2π (the dynamics hold the axial position unless axial freedom is on; then z rings near f_z).",
            );
            row(
                ui,
                "tilting stiffness k_θ",
                format!("{:.3e} N·m/rad", b.tilting_stiffness_n_m_per_rad),
                if b.pair {
                    "−∂M/∂θ about the pair's centre at the static state: the moment the pair resists per radian of shaft tilt. Back to back its lines of contact meet the axis outside the rows (a wide base), face to face between them; the preload raises it (docs/model.md §7)."
                } else {
                    "−∂M/∂θ of the one bearing about its centre at the static state: a single bearing resists little tilt, so the shaft's other support holds it (docs/model.md §7)."
                },
            );
        }
        let rpm = f.shaft_hz * 60.0;
        row(
            ui,
            "rating life L10",
            format!(
                "{:.3e} h at {rpm:.0} rpm{}",
                b.l10_hours(rpm),
                if b.steel { "" } else { " (as steel)" }
            ),
            "L10 = (C/P)³ million revolutions (ISO 281), C from the geometry, P from the solved load distribution; ISO rates hardened steel, so other materials get the steel bearing's life (docs/model.md §8).",
        );
        row(
            ui,
            "C, P, s₀",
            format!(
                "{:.2} kN, {:.1} N, {:.1}",
                b.dynamic_load_rating_n * 1e-3,
                b.equivalent_load_n,
                b.s0
            ),
            "Dynamic load rating C (ISO 281), equivalent load P, static safety factor s₀ = C₀/P₀ (ISO 76).",
        );
    }
    row(
        ui,
        "yield model",
        format!("inner {}, outer {}", d.plastic_model.0, d.plastic_model.1),
        "Indentation: a harder ball presses into a softer race (it yields first). Flattening: a softer ball flattens on a harder race.",
    );
    row(
        ui,
        "critical loads P_c",
        format!("{:.1} / {:.1} N", d.critical_load_n.x, d.critical_load_n.y),
        "Ball load at which the inner / outer contact starts to yield (maximum Hertz pressure = C·S_y).",
    );
}
