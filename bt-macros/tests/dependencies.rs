//! The macro compiles only what it uses: a crate that depends on `bt-runtime` must not
//! build the command line tool's dependencies.

use std::process::Command;

/// The packages `bt-macros` builds (itself included), as `cargo tree` lists them.
fn packages() -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let output = Command::new(cargo)
        .args([
            "tree",
            "-p",
            "bt-macros",
            "-e",
            "normal,build",
            "--prefix",
            "none",
        ])
        .args(["--offline", "--locked"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        output.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut names: Vec<String> = String::from_utf8(output.stdout)
        .expect("cargo tree prints UTF-8")
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .map(str::to_owned)
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn the_macro_leaves_the_command_line_dependencies_out() {
    let packages = packages();
    assert!(packages.iter().any(|p| p == "bt-dsl"), "{packages:?}");
    for cli_only in [
        "clap",
        "serde",
        "serde_json",
        "roxmltree",
        "prettyplease",
        "miette",
        "lsp-server",
        "lsp-types",
    ] {
        assert!(
            !packages.iter().any(|p| p == cli_only),
            "bt-macros builds `{cli_only}`: {packages:?}"
        );
    }
    // With bt-runtime and the user's crate, a user's build stays within 35 crates.
    assert!(
        packages.len() + 2 <= 35,
        "{} packages: {packages:?}",
        packages.len()
    );
}
