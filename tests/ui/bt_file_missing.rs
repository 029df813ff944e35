bt_runtime::bt_file!("ui/trees/no_such_file.bt");

fn main() {}
