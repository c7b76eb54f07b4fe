//! The README tells the truth about the code it documents: its validation table is the one
//! generated from the parameter table (issue #9), so a changed range or default fails here
//! until the README says so (`ballpass keys --markdown` prints the table).

#[test]
fn readme_validation_table_matches_the_parameter_table() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let begin = "<!-- keys:begin -->\n";
    let end = "<!-- keys:end -->";
    let a = readme
        .find(begin)
        .expect("README has the keys:begin marker")
        + begin.len();
    let b = readme[a..]
        .find(end)
        .expect("README has the keys:end marker")
        + a;
    let table = ballpass::scenario::params::markdown_table();
    assert_eq!(
        &readme[a..b],
        table,
        "README's validation table differs from the code: paste `ballpass keys --markdown`"
    );
}
