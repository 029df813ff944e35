//! The README shows the pick-and-place run as `cargo run --example pick_and_place` prints
//! it: the block under "What the pick-and-place run shows" is the example's output.

/// The example's binary, which `cargo test` builds before it runs the tests.
fn example(name: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(|deps| deps.parent()).unwrap();
    let path = profile
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.is_file(),
        "{} is not built: run `cargo test -p bt-examples` (which builds the examples)",
        path.display()
    );
    path
}

#[test]
fn the_readme_shows_what_the_pick_and_place_example_prints() {
    let output = std::process::Command::new(example("pick_and_place"))
        .output()
        .unwrap();
    assert!(output.status.success());
    // The notes and the ticks go to stdout, the closing lines to stderr, after them.
    let printed =
        String::from_utf8(output.stdout).unwrap() + &String::from_utf8(output.stderr).unwrap();
    let readme = include_str!("../../README.md");
    let section = &readme[readme.find("## What the pick-and-place run shows").unwrap()..];
    let block = &section[section.find("```text\n").unwrap() + "```text\n".len()..];
    let block = &block[..block.find("```").unwrap()];
    assert_eq!(
        block, printed,
        "the README's run differs from the example's output: paste \
         `cargo run --example pick_and_place 2>&1` into it"
    );
    // One close command per attempt: three attempts, three starts.
    assert_eq!(
        printed
            .matches("start pick_object (gripper: close)")
            .count(),
        3
    );
}
