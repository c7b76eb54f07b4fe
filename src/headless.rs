//! Offscreen rendering (stub until the renderer lands).
use crate::cli::ScenarioArgs;
use anyhow::Result;
use clap::Args;
use std::process::ExitCode;
/// `ballpass render`.
#[derive(Debug, Clone, Args)]
pub struct RenderArgs {}
/// Renders.
pub fn run(_s: &ScenarioArgs, _a: &RenderArgs) -> Result<ExitCode> {
    anyhow::bail!("rendering is not built yet")
}
