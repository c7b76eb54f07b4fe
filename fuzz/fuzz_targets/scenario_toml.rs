//! Any text as a scenario file (see `common::scenario_toml`).

#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| common::scenario_toml(data));
