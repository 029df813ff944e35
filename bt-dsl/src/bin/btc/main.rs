//! `btc`, the behavior-tree compiler.
fn main() {}
