//! The crate's layers only look down: each top-level module of `src/` uses only the
//! modules listed before it in `LAYERS` (the order `src/lib.rs` documents), so there is no
//! import cycle. Test modules (`#[cfg(test)]` to the end of a file) may use anything.

use std::collections::BTreeSet;
use std::path::Path;

/// Bottom to top.
const LAYERS: &[&str] = &[
    "bearing", "measured", "physics", "scenario", "analysis", "sim", "export", "render", "view",
    "ui", "frame", "web", "app", "bench", "cli",
];

/// The `crate::X` modules a file's non-test code names (comments, where doc links may point
/// anywhere, are not code).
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
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            out.insert(name);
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

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut seen_modules = BTreeSet::new();
    let mut violations = Vec::new();
    for path in all {
        let rel = path.strip_prefix(&src).expect("inside src");
        let top = rel
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .map(|s| s.trim_end_matches(".rs").to_string())
            .expect("name");
        if top == "lib" || top == "main" {
            continue;
        }
        seen_modules.insert(top.clone());
        let Some(level) = LAYERS.iter().position(|l| *l == top) else {
            violations.push(format!(
                "{}: module `{top}` is not in LAYERS",
                rel.display()
            ));
            continue;
        };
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
    assert!(violations.is_empty(), "{}", violations.join("\n"));
    // Every layer exists (the list is not stale).
    for l in LAYERS {
        assert!(seen_modules.contains(*l), "no module {l}");
    }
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
