//! The waterfall: spectra by speed, as a speed sweep or the visited speeds build it.

use crate::analysis::spectrum::SpeedSpectrum;

/// Spectra by speed on one frequency grid (the first row's).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Waterfall {
    /// Rows sorted by speed.
    pub rows: Vec<SpeedSpectrum>,
    /// Bumped on every change (for caching the drawn image).
    pub version: u64,
}

impl Waterfall {
    /// Bin spacing of the grid, Hz (0 when empty).
    pub fn resolution_hz(&self) -> f64 {
        self.rows.first().map_or(0.0, |r| r.resolution_hz)
    }

    /// Bins of the grid.
    pub fn bins(&self) -> usize {
        self.rows.first().map_or(0, |r| r.len())
    }

    /// The highest frequency of the grid, Hz.
    pub fn max_freq_hz(&self) -> f64 {
        self.rows.first().map_or(0.0, |r| r.max_freq_hz())
    }

    /// Adds or replaces the row at `row.rpm` (rows within 5 rpm are the same speed). A row on
    /// another frequency grid (the live spectrum's 0.4 s window against a sweep's 1 s record) is
    /// resampled onto the waterfall's grid, keeping its lines' amplitudes.
    pub fn insert(&mut self, row: SpeedSpectrum) {
        let row = match self.rows.first() {
            Some(first) if !first.same_grid(&row) => {
                row.resampled(first.resolution_hz, first.len())
            }
            _ => row,
        };
        match self.rows.iter_mut().find(|r| (r.rpm - row.rpm).abs() < 5.0) {
            Some(r) => *r = row,
            None => {
                self.rows.push(row);
                self.rows.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
            }
        }
        self.version += 1;
    }

    /// Whether a row within 5 rpm of `rpm` exists.
    pub fn has_speed(&self, rpm: f64) -> bool {
        self.rows.iter().any(|r| (r.rpm - rpm).abs() < 5.0)
    }

    /// Replaces everything (a finished full sweep).
    pub fn replace(&mut self, rows: Vec<SpeedSpectrum>) {
        self.rows = rows;
        self.version += 1;
    }

    /// Clears the waterfall.
    pub fn clear(&mut self) {
        self.rows.clear();
        self.version += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A live row (2.5 Hz bins) joins a sweep's waterfall (1 Hz bins) without clearing it, and
    /// its line keeps its amplitude on the finer grid.
    #[test]
    fn rows_on_another_grid_are_resampled() {
        let mut w = Waterfall::default();
        w.insert(SpeedSpectrum {
            rpm: 1000.0,
            resolution_hz: 1.0,
            x_m: vec![0.0; 101],
            y_m: vec![0.0; 101],
            ..Default::default()
        });
        let mut a = vec![0.0; 41];
        a[20] = 7.0; // 50 Hz
        w.insert(SpeedSpectrum {
            rpm: 2000.0,
            resolution_hz: 2.5,
            x_m: a.clone(),
            y_m: a,
            ..Default::default()
        });
        assert_eq!(w.rows.len(), 2);
        assert_eq!(w.bins(), 101);
        let r = &w.rows[1];
        assert_eq!(r.x_m.len(), 101);
        assert_eq!(r.x_m[50], 7.0);
        assert_eq!(r.x_m[45], 0.0);
    }
}
