//! Everything ballpass writes: files written completely or not at all ([`atomic`]), and the
//! formats, each written once: waterfall, spectrum, run-up and time-history CSV ([`csv`]),
//! PNG frames ([`png`]). The writers take any `Write`, so the app and the command line share
//! them.

pub mod anim;
pub mod atomic;
pub mod csv;
pub mod interrupt;
pub mod png;
pub mod wav;

pub use atomic::{
    AtomicDir, AtomicFile, ExportError, check_output_dir, check_output_file, write_atomic,
    write_atomic_with,
};
