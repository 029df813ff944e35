//! The README's table of the paper's §V is what `cargo run -p bt-tests --example
//! fsm_table` prints, so it cannot drift from the explorer.

#[test]
fn the_readme_table_is_generated() {
    let readme = include_str!("../../README.md");
    let start = readme
        .find("<!-- fsm-table: cargo run -p bt-tests --example fsm_table -->\n")
        .expect("the table's opening marker");
    let body = &readme[start..];
    let body = &body[body.find('\n').unwrap() + 1..];
    let end = body
        .find("<!-- /fsm-table -->")
        .expect("the closing marker");
    assert_eq!(&body[..end], bt_tests::fsm_table::markdown(10));
}

#[test]
fn the_paper_tree_is_the_third_row() {
    let row = bt_tests::fsm_table::row(3);
    assert_eq!((row.nodes, row.lines, row.states), (10, 7, 4));
    assert_eq!(row.paths, "88");
}
