//! Snapshots of the generated code: one small tree per node kind, and the example trees.
//!
//! Review a change to the code generator by reading the `.snap` diffs.

use std::path::Path;

fn emit(source: &str) -> String {
    let compilation = bt_dsl::compile(source);
    let program = compilation
        .program
        .unwrap_or_else(|| panic!("{:#?}", compilation.diagnostics));
    let code = bt_dsl::codegen::emit(&program, source);
    // Generated code must be valid Rust, not just tokens.
    syn::parse_file(&code).unwrap_or_else(|e| panic!("{e}\n{code}"));
    code
}

#[test]
fn fixtures() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/codegen");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    assert!(!paths.is_empty());
    for path in paths
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "bt"))
    {
        let name = path.file_stem().unwrap().to_str().unwrap();
        let source = std::fs::read_to_string(path).unwrap();
        insta::assert_snapshot!(name, emit(&source));
    }
}

#[test]
fn examples() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/trees");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    for path in paths
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "bt"))
    {
        let name = format!("example_{}", path.file_stem().unwrap().to_str().unwrap());
        let source = std::fs::read_to_string(path).unwrap();
        // With the files it imports, each node's line and column in its own file.
        let (compilation, sources) =
            bt_dsl::sources::compile_file(&name, path, &source, &mut bt_dsl::sources::FileSystem);
        let program = compilation
            .program
            .unwrap_or_else(|| panic!("{:#?}", compilation.diagnostics));
        let code = bt_dsl::codegen::emit_with(&program, &sources.text, &sources);
        syn::parse_file(&code).unwrap_or_else(|e| panic!("{e}\n{code}"));
        insta::assert_snapshot!(name, code);
    }
}
