//! 30 s of the soak run: the app's controller driven by random actions — speeds,
//! ramps, presets, materials, loads valid and refused, defects toggled, sweeps started and
//! cancelled, waterfalls cleared and exported, scenarios saved and opened, missing and broken
//! files — with no panic on any thread, and the live heap at the end within 10 % of its value
//! after 10 s, both taken in the same fixed state (default preset, waterfall cleared, no sweep;
//! see `settled` in src/bench/soak.rs).
//!
//! The heap is counted exactly by this test binary's allocator. The analysis runs inline
//! (stepped by the UI thread's ticks, as the app's tests do) so that the state at each sample is
//! a function of the seed: with the analysis on its own thread, two samples of the same state
//! differ by up to 0.2 MB of 2.2 MB by timing alone (measured), as much as the bound. What it
//! catches: a leak of 20 kB per speed change fails it (mutation-tested); slower leaks are the
//! hour-long run's job (`ballpass soak --duration-s 3600`, threaded as in the app, which checks
//! resident memory after its first minute; README).
//!
//! Resident memory is printed, not asserted, here: glibc gives each new thread (every sweep
//! starts two) an arena and keeps its freed pages (measured: RssAnon 4.3 → 6.6 MB while the live
//! heap went 2.12 → 1.93 MB; with one arena, GLIBC_TUNABLES=glibc.malloc.arena_max=1, it stayed
//! at 3.1 MB): bounded by the arena count, but over 30 s it lands in steps.
//!
//! In its own test binary: the process's memory is the soak's alone.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use ballpass::bench::soak::{SoakConfig, soak};

/// The system allocator, counting live bytes.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            LIVE.fetch_add(new_size, Ordering::Relaxed);
        }
        p
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

fn live_bytes() -> usize {
    LIVE.load(Ordering::Relaxed)
}

#[test]
fn thirty_seconds_of_random_use() {
    let duration_s = std::env::var("BALLPASS_SOAK_S")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30.0);
    let mut cfg = SoakConfig::new(duration_s);
    cfg.seed = std::env::var("BALLPASS_SOAK_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7);
    cfg.heap_bytes = Some(live_bytes);
    cfg.threaded = false;
    let r = soak(&cfg, |_| {}).expect("soak");
    eprintln!("{r:#?}");
    assert_eq!(r.panics, 0, "panics during the soak");
    // Every kind of action ran (the driver is not stuck on one).
    for kind in [
        "speed",
        "preset",
        "material",
        "load",
        "defects",
        "sweep start",
        "sweep cancel",
        "save",
        "open",
    ] {
        assert!(
            r.actions.get(kind).copied().unwrap_or(0) > 0,
            "no {kind} action: {:?}",
            r.actions
        );
    }
    // The UI thread kept drawing: paced at 60 fps, 30 s is 1800 frames; a frozen UI draws few.
    assert!(
        r.frames as f64 > 10.0 * duration_s,
        "{} frames in {duration_s} s",
        r.frames
    );
    // Refused edits and missing files were answered with messages (the driver provokes them).
    assert!(r.errors_shown > 0);
    let (h0, h1) = r.heap_baseline_final_mb.expect("counted");
    assert!(h0 > 0.5, "the heap count is implausible: {h0} MB");
    assert!(
        h1 <= 1.10 * h0,
        "the live heap grew from {h0:.2} MB to {h1:.2} MB"
    );
    eprintln!(
        "live heap {h0:.2} → {h1:.2} MB; resident {:.1} → {:.1} MB",
        r.baseline_rss_mb, r.final_rss_mb
    );
}
