//! Any `--set` arguments on the default preset (see `common::set_overrides`).

#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| common::set_overrides(data));
