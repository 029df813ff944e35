bt_runtime::bt! {
    leaves L { action a }
    tree T { sequence { a : } }
}

fn main() {}
