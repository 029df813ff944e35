bt_runtime::bt! {
    leaves L { action a }
    tree T { retry(0) a }
}

fn main() {}
