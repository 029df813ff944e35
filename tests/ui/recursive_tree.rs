bt_runtime::bt! {
    leaves L { action a }
    tree A { sequence { a B } }
    tree B { fallback { a A } }
}

fn main() {}
