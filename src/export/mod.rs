//! Everything ballpass writes: files written completely or not at all ([`atomic`]), and the
//! formats, each written once: waterfall, spectrum, run-up and time-history CSV ([`csv`]),
//! PNG frames ([`png`]). The writers take any `Write`, so the app and the command line share
//! them.

pub mod atomic;
pub mod csv;
pub mod png;

pub use atomic::{AtomicFile, ExportError, write_atomic, write_atomic_with};
