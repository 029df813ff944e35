// Each mistake is one error: the skeleton must not add E0428 (a name defined twice),
// E0415 (a parameter bound twice) or errors from a trait and a struct of one name.
mod same_name {
    bt_runtime::bt! {
        leaves Foo { action a }
        tree Foo { a }
    }
}

mod hook_name {
    bt_runtime::bt! {
        leaves L { action foo  action halt_foo }
        pub tree T { sequence { foo halt_foo } }
    }
}

mod two_params {
    bt_runtime::bt! {
        leaves L { action go(x: u8, x: u8) }
        pub tree T { go(1, 2) }
    }
}

fn main() {
    let _ = hook_name::T::new();
    let _ = two_params::T::new();
}
