// rustc's own type errors for arguments read from a file (`bt_file!`, or a file
// imported into `bt!`) name the argument's file, line and column, the one place of the
// message not tied to the `.rs` span: "influences the return type of
// `.._swapped_arguments_bt_10_15`". trybuild's crate is four levels below the workspace.
#[derive(Debug, Clone, Copy)]
pub enum Item {
    Box,
    Crate,
}

#[derive(Debug, Clone, Copy)]
pub enum Place {
    ShelfA,
    ShelfB,
    Dock,
}

mod from_file {
    use super::{Item, Place};
    bt_runtime::bt_file!("../../../../tests/ui/trees/swapped_arguments.bt");
}

mod imported {
    use super::{Item, Place};
    bt_runtime::bt! {
        import "../../../../tests/ui/trees/swapped_part.bt"
        tree Main { Part }
    }
}

fn main() {}
