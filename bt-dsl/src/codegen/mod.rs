//! Code generation: a checked program to Rust tokens.
