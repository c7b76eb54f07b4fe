//! Scenario files opened and saved, the waterfall exported, the link and the clip: what
//! goes through [`crate::app::platform`].

use super::*;

impl Controller {
    /// Opens a scenario file; it runs at its own speed (a saved scenario round-trips). In the
    /// browser the path is ignored: the file dialog opens and the file arrives later
    /// ([`Controller::open_text`]).
    pub(super) fn open(&mut self, path: &str) {
        match platform::open_scenario(path) {
            Ok(Some(file)) => self.open_file(file, path),
            Ok(None) => {}
            Err(e) => self.error = Some(e),
        }
    }

    /// Opens scenario TOML `text` read from `name` (the browser's file dialog).
    pub fn open_text(&mut self, name: &str, text: &str) {
        match ScenarioFile::from_toml_str(text, name, &[]) {
            Ok(file) => self.open_file(file, name),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    pub(super) fn open_file(&mut self, file: ScenarioFile, origin: &str) {
        // A refused file stays in the editor with its message, as a typed value does, while
        // the last valid scenario runs.
        self.state.scenario = file;
        if self.apply_edit(origin) {
            self.status = Some(format!("opened {origin}"));
        }
    }

    /// Writes the running scenario, its target speed included.
    pub(super) fn save(&mut self, path: &str) {
        match self.running.file.to_toml_string() {
            Ok(text) => {
                match platform::deliver(Path::new(path), "application/toml", text.as_bytes()) {
                    Ok(m) => self.status = Some(format!("saved {m}")),
                    Err(e) => self.error = Some(e),
                }
            }
            Err(e) => self.error = Some(format!("cannot write the scenario as TOML: {e}")),
        }
    }

    /// The link that sets up the running state (`?preset=…&rpm=…&view=…&set=…`).
    pub fn state_query(&self) -> String {
        crate::ui::link::state_query(
            &self.state.preset,
            &self.running.file,
            self.state.target_rpm(),
            self.state.view,
        )
    }

    pub(super) fn export_waterfall(&mut self, path: &Path) {
        let w = Arc::clone(&self.last_published.waterfall);
        if w.rows.is_empty() {
            self.error =
                Some("the waterfall is empty: visit some speeds or run a full sweep".into());
            return;
        }
        let mut bytes = Vec::new();
        let r = csv::waterfall_header(&mut bytes, false)
            .and_then(|()| csv::waterfall_rows(&mut bytes, &w.rows, None));
        if let Err(e) = r {
            self.error = Some(format!("cannot write the waterfall as CSV: {e}"));
            return;
        }
        match platform::deliver(path, "text/csv", &bytes) {
            Ok(m) => self.status = Some(format!("wrote {m} ({} speeds)", w.rows.len())),
            Err(e) => self.error = Some(e),
        }
    }

    /// "record clip": starts or stops recording the page's canvas (the browser build; the
    /// native app records with `ballpass render --gif/--mp4`).
    pub(super) fn record_clip(&mut self) {
        match platform::toggle_clip() {
            Ok(s) => self.status = Some(s),
            Err(e) => self.error = Some(e),
        }
    }
}
