// An error in an imported file: `bt_file!` quotes that file at its path literal, `bt!`
// at the import that read it. trybuild's crate is four levels below the workspace.
mod from_file {
    bt_runtime::bt_file!("../../../../tests/ui/trees/imports_misspelt.bt");
}

mod inline {
    bt_runtime::bt! {
        import "../../../../tests/ui/trees/misspelt_import.bt"
        tree Main { GoHome }
    }
}

fn main() {}
