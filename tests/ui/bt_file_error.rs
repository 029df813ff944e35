// trybuild builds this file in its own crate under `target/tests/trybuild/bt-tests`,
// whose manifest directory is four levels below the workspace.
bt_runtime::bt_file!("../../../../tests/ui/trees/unknown_keyword.bt");

fn main() {}
