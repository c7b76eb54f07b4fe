//! The CSV formats. Numbers are written with Rust's shortest round-trip formatting (`{}`) or in
//! scientific notation (`{:e}`), so a file read back gives the same values.

use std::io::{self, Write};

use crate::analysis::spectrum::{Spectrum, SpeedSpectrum};
use crate::physics::Simulation;

/// The waterfall header, `rpm,freq_hz,amplitude_x_m,amplitude_y_m`, with a leading `scenario`
/// column when `labelled`.
pub fn waterfall_header(w: &mut dyn Write, labelled: bool) -> io::Result<()> {
    if labelled {
        write!(w, "scenario,")?;
    }
    writeln!(w, "rpm,freq_hz,amplitude_x_m,amplitude_y_m")
}

/// As [`waterfall_header`] with a leading label column of this name (`direction`).
pub fn waterfall_header_named(w: &mut dyn Write, column: &str) -> io::Result<()> {
    writeln!(w, "{column},rpm,freq_hz,amplitude_x_m,amplitude_y_m")
}

/// One row per speed and bin of `rows` (with `label` in a leading column, if given).
pub fn waterfall_rows(
    w: &mut dyn Write,
    rows: &[SpeedSpectrum],
    label: Option<&str>,
) -> io::Result<()> {
    for r in rows {
        for i in 0..r.len() {
            if let Some(l) = label {
                write!(w, "{l},")?;
            }
            writeln!(
                w,
                "{},{},{:e},{:e}",
                r.rpm,
                r.freq_hz(i),
                r.x_m[i],
                r.y_m[i]
            )?;
        }
    }
    Ok(())
}

/// `freq_hz,amplitude_x_{unit},amplitude_y_{unit}` for two spectra on one grid.
pub fn spectrum(w: &mut dyn Write, x: &Spectrum, y: &Spectrum, unit: &str) -> io::Result<()> {
    writeln!(w, "freq_hz,amplitude_x_{unit},amplitude_y_{unit}")?;
    for i in 0..x.freq_hz.len() {
        writeln!(
            w,
            "{},{:e},{:e}",
            x.freq_hz[i],
            x.amplitude[i],
            y.amplitude.get(i).copied().unwrap_or(0.0)
        )?;
    }
    Ok(())
}

/// The run-up spectrogram: `time_s,rpm,freq_hz,amplitude_x_m,amplitude_y_m`.
pub fn runup(w: &mut dyn Write, frames: &[SpeedSpectrum]) -> io::Result<()> {
    writeln!(w, "time_s,rpm,freq_hz,amplitude_x_m,amplitude_y_m")?;
    for fr in frames {
        for i in 0..fr.len() {
            writeln!(
                w,
                "{:.5},{:.3},{},{:e},{:e}",
                fr.time_s,
                fr.rpm,
                fr.freq_hz(i),
                fr.x_m[i],
                fr.y_m[i]
            )?;
        }
    }
    Ok(())
}

/// The time-history header: `time_s,x_m,y_m,cage_angle_rad,force_0_n,…` for `balls` balls.
pub fn history_header(w: &mut dyn Write, balls: usize, axial: bool) -> io::Result<()> {
    write!(w, "time_s,x_m,y_m,cage_angle_rad")?;
    for j in 0..balls {
        write!(w, ",force_{j}_n")?;
    }
    if axial {
        // The axial position, last: a model with axial freedom moves it.
        write!(w, ",z_m")?;
    }
    writeln!(w)
}

/// One time-history row of `sim` now.
pub fn history_row(w: &mut dyn Write, sim: &Simulation) -> io::Result<()> {
    let [x, y, _, _] = sim.state();
    write!(
        w,
        "{:.8e},{:.8e},{:.8e},{:.6}",
        sim.time_s(),
        x,
        y,
        sim.angles().cage_rad
    )?;
    for b in sim.ball_contacts() {
        write!(w, ",{:.6e}", b.load_n)?;
    }
    if sim.model().axial_freedom {
        write!(w, ",{:.8e}", sim.axial_state()[0])?;
    }
    writeln!(w)
}
