//! The README's headline table is the engines table's headline
//! (`docs/engines-table.md`, which CI regenerates and checks): a README
//! that says what an engine gives cannot drift from what it gives.

use caster_tests::root;

/// The rows of the Markdown table that starts with `| subject | status |`
/// in `text`.
fn headline(text: &str) -> Vec<String> {
    text.lines()
        .skip_while(|l| !l.starts_with("| subject | status |"))
        .take_while(|l| l.starts_with('|'))
        .map(str::to_owned)
        .collect()
}

#[test]
fn the_readme_headline_is_the_engines_tables() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let table = std::fs::read_to_string(root().join("docs/engines-table.md")).unwrap();
    let ours = headline(&readme);
    assert!(ours.len() >= 3, "the README has no headline table");
    assert_eq!(
        ours,
        headline(&table),
        "README.md's headline differs from docs/engines-table.md's: copy the engines table's"
    );
}
