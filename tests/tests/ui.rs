//! Compile-fail tests: each error lands on the token it is about; and pass cases
//! (`ui/pass`), sources the macros must accept.
//!
//! The `.stderr` files follow rustc's wording (pinned to the toolchain the project
//! builds with); regenerate them with `TRYBUILD=overwrite` and read the diff.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}
