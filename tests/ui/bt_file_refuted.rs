// A refuted property in a file is a compile error at the path, quoting the property.
bt_runtime::bt_file!("../../../../tests/ui/trees/refuted.bt");

fn main() {}
