//! Prints the README's table of the paper's §V: tree size against FSM size for
//! `sequence { fallback { c1 a1 } ... fallback { cN aN } }`, N = 1..10.
//!
//! `cargo run -p bt-tests --example fsm_table`

fn main() {
    print!("{}", bt_tests::fsm_table::markdown(10));
}
