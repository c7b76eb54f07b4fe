//! The documentation tells the truth about the code and stays navigable: the key table in
//! `docs/scenario.md` is the one generated from the parameter table (`ballpass keys --markdown`
//! prints it), the README stays a front door of at most 300 lines, every relative link of the
//! README and `docs/` points at a file of the repository, and every `docs/model.md §N` that a
//! comment cites names a section that page has.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn scenario_key_table_matches_the_parameter_table() {
    let doc = read("docs/scenario.md");
    let begin = "<!-- keys:begin -->\n";
    let end = "<!-- keys:end -->";
    let a = doc
        .find(begin)
        .expect("docs/scenario.md has the keys:begin marker")
        + begin.len();
    let b = doc[a..]
        .find(end)
        .expect("docs/scenario.md has the keys:end marker")
        + a;
    let table = ballpass::scenario::params::markdown_table();
    assert_eq!(
        &doc[a..b],
        table,
        "docs/scenario.md's key table differs from the code: paste `ballpass keys --markdown`"
    );
}

#[test]
fn readme_is_a_front_door() {
    let n = read("README.md").lines().count();
    assert!(
        n <= 300,
        "README.md has {n} lines; reference belongs in docs/"
    );
}

/// The Markdown files whose links are checked: the README, CHANGELOG and everything under
/// `docs/` and `bench/runs/`.
fn markdown_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut out = vec![root().join("README.md"), root().join("CHANGELOG.md")];
    walk(&root().join("docs"), &mut out);
    walk(&root().join("bench/runs"), &mut out);
    out
}

/// The targets of `](…)` links in a Markdown text, without their `#fragment`.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(j) = rest.find(')') else { break };
        let target = &rest[..j];
        let target = target.split('#').next().unwrap_or("");
        if !target.is_empty() && !target.contains("://") && !target.starts_with("mailto:") {
            out.push(target.to_string());
        }
        rest = &rest[j..];
    }
    out
}

#[test]
fn every_relative_link_resolves() {
    let files = markdown_files();
    assert!(files.len() >= 10, "docs/ is there: {files:?}");
    let mut broken = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let dir = f.parent().expect("a folder");
        for t in link_targets(&text) {
            if !dir.join(&t).exists() {
                broken.push(format!(
                    "{}: {t}",
                    f.strip_prefix(root()).unwrap_or(f).display()
                ));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "links to nothing:\n{}",
        broken.join("\n")
    );
}

#[test]
fn the_link_check_sees_a_broken_link() {
    let t = link_targets("see [a](docs/a.md#x), [b](https://x.org/y) and ![c](assets/c.png)");
    assert_eq!(t, vec!["docs/a.md".to_string(), "assets/c.png".to_string()]);
}

#[test]
fn model_sections_cited_in_code_exist() {
    let model = read("docs/model.md");
    let have: BTreeSet<String> = model
        .lines()
        .filter_map(|l| l.strip_prefix("## §"))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    assert!(
        have.len() >= 6,
        "docs/model.md's numbered sections: {have:?}"
    );
    let mut cited = Vec::new();
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("read dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    for d in ["src", "crates", "tests"] {
        walk(&root().join(d), &mut files);
    }
    let needle = "docs/model.md §";
    for f in files {
        let text = std::fs::read_to_string(&f).expect("source");
        for (i, _) in text.match_indices(needle) {
            let n: String = text[i + needle.len()..]
                .chars()
                .take_while(|c| c.is_ascii_digit())
                .collect();
            if !n.is_empty() {
                cited.push((f.clone(), n));
            }
        }
    }
    assert!(cited.len() >= 10, "the code cites the model page");
    let missing: Vec<_> = cited
        .iter()
        .filter(|(_, n)| !have.contains(n))
        .map(|(f, n)| format!("{}: §{n}", f.display()))
        .collect();
    assert!(
        missing.is_empty(),
        "sections not in docs/model.md: {missing:?}"
    );
}
