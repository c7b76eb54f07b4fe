//! The CWRU records the tests read, from `../shared/data/cwru/` beside the repository or from
//! `$BALLPASS_CWRU_DIR`, never copied into it. Shared by the tests of both crates (each includes
//! this file with `#[path]`): where the records are absent a test says so and checks nothing,
//! and under `CI=true` it fails, naming the folder.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The folder of the records (whether or not they are there).
pub fn dir() -> PathBuf {
    if let Some(d) = std::env::var_os("BALLPASS_CWRU_DIR") {
        return PathBuf::from(d);
    }
    // The workspace's root is the folder above the including crate that holds Cargo.lock.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|p| p.join("Cargo.lock").is_file())
        .unwrap_or(Path::new(env!("CARGO_MANIFEST_DIR")));
    root.join("../shared/data/cwru")
}

/// The path of one record, if it is there (absent: `None`, or a failure under `CI=true`).
pub fn record(name: &str) -> Option<PathBuf> {
    let p = dir().join(name);
    if p.is_file() {
        return Some(p);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI: {} is absent (set BALLPASS_CWRU_DIR)",
        p.display()
    );
    eprintln!("{} is absent: nothing checked", p.display());
    None
}

/// The folder, if the records are there (judged by the healthy record 97).
pub fn records() -> Option<PathBuf> {
    record("normal_0_97.mat").map(|_| dir())
}
