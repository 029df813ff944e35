//! The `bt!` and `bt_file!` macros.
use proc_macro::TokenStream;

/// Compiles behavior trees written inline.
#[proc_macro]
pub fn bt(input: TokenStream) -> TokenStream {
    let _ = input;
    TokenStream::new()
}

/// Compiles behavior trees from a file relative to `CARGO_MANIFEST_DIR`.
#[proc_macro]
pub fn bt_file(input: TokenStream) -> TokenStream {
    let _ = input;
    TokenStream::new()
}
