// Names that cannot be Rust identifiers get one error each, and the macro does not
// panic: the skeleton leaves out what it cannot write.
mod underscore {
    bt_runtime::bt! {
        leaves L { action a(_: u8) }
        pub tree T { a(1) }
    }
}

mod keywords {
    bt_runtime::bt! {
        leaves Self { action self  action super(self: u8) }
        tree crate { self }
    }
}

fn main() {
    let _ = underscore::T::new();
}
