//! The interactive window (stub until the renderer lands).
use crate::cli::{AppArgs, ScenarioArgs};
use anyhow::Result;
use std::process::ExitCode;
/// Opens the window.
pub fn run(_s: &ScenarioArgs, _a: &AppArgs) -> Result<ExitCode> {
    anyhow::bail!("the interactive window is not built yet")
}
