//! What a command will cost, estimated from its flags before any work: RK4 steps (time), bytes
//! written, memory kept. Past the stated limits it is refused (exit 2) with the estimate and
//! what to change, unless `--allow-large` says the user means it.

use anyhow::Result;

use super::usage;

/// RK4 steps a command may take: about five minutes at 7 M steps/s on one core of this
/// project's 2-core machine (the sweep spreads them over the cores).
pub const MAX_STEPS: f64 = 2e9;
/// Bytes a command may write: 1 GB.
pub const MAX_BYTES_WRITTEN: f64 = 1e9;
/// Memory a command may keep (records, spectra, transforms): 2 GB.
pub const MAX_MEMORY_BYTES: f64 = 2e9;

/// A job's estimated cost.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Cost {
    /// RK4 steps.
    pub steps: f64,
    /// Bytes written to files.
    pub bytes_written: f64,
    /// Bytes kept in memory at the peak (beyond the program itself).
    pub memory_bytes: f64,
}

/// "1.2 GB", "340 MB", "12 kB".
pub fn bytes_text(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", (b / 1e3).max(1.0))
    }
}

/// Refuses `cost` past the limits (unless `allow_large`), naming `what` (the flags that set
/// it) and the way out (`hint`).
pub fn check(what: &str, cost: Cost, allow_large: bool, hint: &str) -> Result<()> {
    if allow_large {
        return Ok(());
    }
    let mut over = Vec::new();
    if !(cost.steps <= MAX_STEPS) {
        over.push(format!(
            "{:.2e} RK4 steps (about {:.0} s here; the limit is {:.0e})",
            cost.steps,
            cost.steps / 7e6,
            MAX_STEPS
        ));
    }
    if !(cost.bytes_written <= MAX_BYTES_WRITTEN) {
        over.push(format!(
            "{} written (the limit is {})",
            bytes_text(cost.bytes_written),
            bytes_text(MAX_BYTES_WRITTEN)
        ));
    }
    if !(cost.memory_bytes <= MAX_MEMORY_BYTES) {
        over.push(format!(
            "{} of memory (the limit is {})",
            bytes_text(cost.memory_bytes),
            bytes_text(MAX_MEMORY_BYTES)
        ));
    }
    if over.is_empty() {
        return Ok(());
    }
    usage(format!(
        "{what}: this run would take {}; {hint}, or pass --allow-large to run it anyway",
        over.join(" and ")
    ))
}

/// Bytes a transform of `n` samples works in (the complex buffer, its scratch, the window and
/// the spectrum it returns).
pub fn transform_bytes(n: f64) -> f64 {
    n * (16.0 + 16.0 + 8.0 + 8.0)
}
