//! The layers only look down: each top-level module of the two crates uses only the modules
//! listed before it in `LAYERS` (the order the two `lib.rs` document), so there is no import
//! cycle; and the core crate's dependency tree holds no GPU, window or sound library. Test
//! modules (`#[cfg(test)]` to the end of a file) may use anything.

use std::collections::BTreeSet;
use std::path::Path;

/// Bottom to top: the core crate's modules (`crates/ballpass-core/src`), then the app crate's
/// (`src`), which sees the core's through `pub use` as `crate::physics` and so on.
const LAYERS: &[&str] = &[
    "bearing", "measured", "physics", "scenario", "analysis", "sim", "export", "render", "view",
    "ui", "frame", "web", "app", "bench", "cli",
];

/// How many of `LAYERS` are the core crate's.
const CORE_LAYERS: usize = 7;

/// The `crate::X` (and `ballpass_core::X`) modules a file's non-test code names (comments,
/// where doc links may point anywhere, are not code).
fn uses(text: &str) -> BTreeSet<String> {
    let code = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    let code: String = code
        .lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = BTreeSet::new();
    for prefix in ["crate::", "ballpass_core::"] {
        for (i, _) in code.match_indices(prefix) {
            if prefix == "crate::" && code[..i].ends_with("ballpass_core::") {
                continue;
            }
            let rest = &code[i + prefix.len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("read src") {
        let p = e.expect("entry").path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The violations of the layer order among the files of one crate's `src`, whose top-level
/// modules must be `own` (a range of `LAYERS`); the modules seen are added to `seen`.
fn check_crate(
    src: &Path,
    own: std::ops::Range<usize>,
    seen: &mut BTreeSet<String>,
) -> Vec<String> {
    let mut all = Vec::new();
    files(src, &mut all);
    let mut violations = Vec::new();
    for path in all {
        let rel = path.strip_prefix(src).expect("inside src");
        let top = rel
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .map(|s| s.trim_end_matches(".rs").to_string())
            .expect("name");
        if top == "lib" || top == "main" {
            continue;
        }
        seen.insert(top.clone());
        let Some(level) = LAYERS.iter().position(|l| *l == top) else {
            violations.push(format!(
                "{}: module `{top}` is not in LAYERS",
                rel.display()
            ));
            continue;
        };
        if !own.contains(&level) {
            violations.push(format!(
                "{}: module `{top}` belongs to the other crate",
                rel.display()
            ));
        }
        let text = std::fs::read_to_string(&path).expect("read");
        for used in uses(&text) {
            if used == top {
                continue;
            }
            match LAYERS.iter().position(|l| *l == used) {
                Some(u) if u < level => {}
                Some(_) => violations.push(format!(
                    "{}: `{top}` uses `{used}`, which is not below it",
                    rel.display()
                )),
                None => violations.push(format!(
                    "{}: `{top}` uses unknown module `{used}`",
                    rel.display()
                )),
            }
        }
    }
    violations
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut seen = BTreeSet::new();
    let mut violations = check_crate(
        &root.join("crates/ballpass-core/src"),
        0..CORE_LAYERS,
        &mut seen,
    );
    violations.extend(check_crate(
        &root.join("src"),
        CORE_LAYERS..LAYERS.len(),
        &mut seen,
    ));
    assert!(violations.is_empty(), "{}", violations.join("\n"));
    // Every layer exists (the list is not stale).
    for l in LAYERS {
        assert!(seen.contains(*l), "no module {l}");
    }
}

/// Packages of the GPU, window and sound stack (and Python's) that the core must not pull in.
const NOT_IN_CORE: &[&str] = &[
    "wgpu", "egui", "epaint", "emath", "winit", "cpal", "alsa", "naga", "glow", "web-sys", "pyo3",
    "clap",
];

/// Each package of a `Cargo.lock` with the names of its dependencies (any version).
fn lock_graph(lock: &str) -> std::collections::BTreeMap<String, BTreeSet<String>> {
    let mut graph = std::collections::BTreeMap::<String, BTreeSet<String>>::new();
    for block in lock.split("[[package]]").skip(1) {
        let Some(name) = block
            .lines()
            .find_map(|l| l.strip_prefix("name = "))
            .map(|n| n.trim_matches('"').to_string())
        else {
            continue;
        };
        let deps = graph.entry(name).or_default();
        if let Some(i) = block.find("dependencies = [") {
            let list = &block[i..block[i..].find(']').map_or(block.len(), |j| i + j)];
            for d in list.lines().skip(1) {
                let d = d.trim().trim_end_matches(',').trim_matches('"');
                if let Some(n) = d.split_whitespace().next() {
                    deps.insert(n.to_string());
                }
            }
        }
    }
    graph
}

/// Every package `from` depends on, directly or not (all targets, all features: more than any
/// one build compiles, so the check errs on the safe side).
fn closure(
    graph: &std::collections::BTreeMap<String, BTreeSet<String>>,
    from: &str,
) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![from.to_string()];
    while let Some(p) = todo.pop() {
        for d in graph.get(&p).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

#[test]
fn the_core_crate_has_no_gpu_window_or_sound_stack() {
    let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.lock"))
        .expect("Cargo.lock");
    let graph = lock_graph(&lock);
    let core = closure(&graph, "ballpass-core");
    assert!(
        core.contains("rustfft") && core.contains("nalgebra"),
        "the core's tree was read: {core:?}"
    );
    let bad: Vec<_> = core
        .iter()
        .filter(|p| NOT_IN_CORE.iter().any(|n| p.starts_with(n)))
        .collect();
    assert!(bad.is_empty(), "ballpass-core depends on {bad:?}");
    // The check sees the stack where it is: the app crate has it.
    let app = closure(&graph, "ballpass");
    assert!(app.contains("wgpu") && app.contains("egui") && app.contains("ballpass-core"));
}

/// The check itself sees a use (so it cannot pass vacuously).
#[test]
fn the_check_sees_uses() {
    let u = uses(
        "use crate::physics::BearingModel;\n/// [`crate::app`]\nfn f() { crate::scenario::x(); }\n\
         #[cfg(test)]\nuse crate::cli;",
    );
    assert_eq!(
        u.into_iter().collect::<Vec<_>>(),
        vec!["physics".to_string(), "scenario".to_string()]
    );
}

/// The dependency check sees a GPU crate that enters the core's tree (so it cannot pass
/// vacuously): the real lock file with `egui-wgpu` added to the core's dependencies.
#[test]
fn the_dependency_check_sees_a_gpu_crate() {
    let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.lock"))
        .expect("Cargo.lock");
    let at = lock
        .find("name = \"ballpass-core\"")
        .expect("the core in Cargo.lock");
    let deps = at
        + lock[at..]
            .find("dependencies = [")
            .expect("its dependencies")
        + 16;
    let edited = format!("{}\n \"egui-wgpu\",{}", &lock[..deps], &lock[deps..]);
    let core = closure(&lock_graph(&edited), "ballpass-core");
    assert!(core.contains("wgpu") && core.contains("epaint"), "{core:?}");
}
