//! The generated code grows linearly with the tree: ten times the leaves may give at
//! most twelve times the lines of `emit` output. A code generator that repeats a
//! subtree's code in its ancestors, or writes a halt table per node, fails here.

use bt_tests::scale;

/// The lines that `codegen::emit` prints for a scale tree of `leaves` leaves.
fn emit_lines(leaves: usize) -> usize {
    let source = scale::source(leaves);
    assert_eq!(scale::leaf_uses(&source), leaves);
    let program = bt_dsl::compile(&source)
        .program
        .expect("the scale trees compile");
    bt_dsl::codegen::emit(&program, &source).lines().count()
}

#[test]
fn code_grows_linearly_from_100_to_1000_leaves() {
    let (small, large) = (emit_lines(100), emit_lines(1_000));
    assert!(
        large <= 12 * small,
        "100 leaves: {small} lines; 1,000 leaves: {large} lines"
    );
}

#[test]
fn code_grows_linearly_from_1000_to_10000_leaves() {
    let (small, large) = (emit_lines(1_000), emit_lines(10_000));
    assert!(
        large <= 12 * small,
        "1,000 leaves: {small} lines; 10,000 leaves: {large} lines"
    );
}
