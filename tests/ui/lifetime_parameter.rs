// A lifetime other than `'static` in a leaf parameter type is the checker's E0116 at the
// type, once: the generated code declares no lifetime, and rustc must not add an
// "undeclared lifetime" error for each place the type is written.
bt_runtime::bt! {
    leaves L { action say(text: &'a str) }
    pub tree T { say("hello") }
}

fn main() {
    let _ = T::new();
}
