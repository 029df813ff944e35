bt_runtime::bt! {
    leaves L { action approach_object }
    tree T { sequence { aproach_object } }
}

fn main() {
    // The skeleton keeps this compiling: the only error is the one above.
    let _ = T::new();
}
