bt_runtime::bt! {
    leaves Door { condition open  action push }
    tree Enter { fallback { open push } }
}

struct Robot;

fn main() {
    let mut tree = Enter::new();
    tree.tick(&mut Robot);
}
