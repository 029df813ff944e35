//! Build cost at scale: for trees of 100, 1,000 and 10,000 leaves, how long the macro's
//! work takes, how much code it writes, and how long a crate holding the tree builds.
//!
//! `cargo run -p bt-tests --bin gen_scale` prints the first two; with `--build` it also
//! writes one throwaway crate per size under `/tmp/bt-scale` (depending on `bt-runtime`
//! by path, all sharing one target directory so the dependencies build once) and times
//! `cargo build` and `cargo build --release` of each, after `cargo clean -p` of it.
//! Sizes can be given after the flags: `gen_scale --build 100 1000`. With `--flat`, the
//! tree is one root `sequence` of `fallback { c(i) a(i) }` pairs (`scale::flat_source`)
//! instead of nested groups; run it under `/usr/bin/time -v` for the peak memory of the
//! builds. With `--write`, the crates are written and not built (`tests/flat_vs_nested.sh`
//! builds them side by side).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use bt_tests::scale;

fn main() {
    let mut build = false;
    let mut write = false;
    let mut flat = false;
    let mut sizes = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--build" => build = true,
            "--write" => write = true,
            "--flat" => flat = true,
            n => sizes.push(n.parse::<usize>().expect("sizes are numbers of leaves")),
        }
    }
    if sizes.is_empty() {
        sizes = vec![100, 1_000, 10_000];
    }
    let runtime = Path::new(env!("CARGO_MANIFEST_DIR")).join("../bt-runtime");
    let runtime = runtime.canonicalize().expect("bt-runtime is beside tests/");
    let root = PathBuf::from(if flat {
        "/tmp/bt-scale-flat"
    } else {
        "/tmp/bt-scale"
    });

    println!(
        "| leaves | compile + generate | emit lines | lines per leaf | cargo build (debug) | cargo build --release |"
    );
    println!("|---:|---:|---:|---:|---:|---:|");
    for &n in &sizes {
        let source = if flat {
            scale::flat_source(n / 2)
        } else {
            scale::source(n)
        };
        let leaves = scale::leaf_uses(&source);
        let (expand, lines) = expansion(&source);
        if write {
            println!("{}", write_crate(&root, n, &source, &runtime).display());
            continue;
        }
        let (debug, release) = if build {
            let dir = write_crate(&root, n, &source, &runtime);
            (
                format!("{:.2} s", cargo_build(&root, &dir, n, false).as_secs_f64()),
                format!("{:.2} s", cargo_build(&root, &dir, n, true).as_secs_f64()),
            )
        } else {
            ("-".to_owned(), "-".to_owned())
        };
        println!(
            "| {leaves} | {:.1} ms | {lines} | {:.1} | {debug} | {release} |",
            expand.as_secs_f64() * 1e3,
            lines as f64 / leaves as f64,
        );
    }
}

/// The best of three runs of `compile` + `codegen::generate` (the macro's work), and
/// the number of lines `codegen::emit` prints.
fn expansion(source: &str) -> (Duration, usize) {
    let mut best = Duration::MAX;
    for _ in 0..3 {
        let start = Instant::now();
        let compilation = bt_dsl::compile(source);
        let program = compilation.program.expect("the scale trees compile");
        let tokens = bt_dsl::codegen::generate(&program, source, &bt_dsl::codegen::CallSite);
        std::hint::black_box(tokens);
        best = best.min(start.elapsed());
    }
    let program = bt_dsl::compile(source)
        .program
        .expect("the scale trees compile");
    let lines = bt_dsl::codegen::emit(&program, source).lines().count();
    (best, lines)
}

/// Writes the crate `scale_<n>` under `root`: the tree file and a `main` that ticks it,
/// so that the tree's code is instantiated and compiled.
fn write_crate(root: &Path, n: usize, source: &str, runtime: &Path) -> PathBuf {
    let dir = root.join(format!("scale_{n}"));
    std::fs::create_dir_all(dir.join("src")).expect("create the crate's folder");
    let manifest = format!(
        "[package]\nname = \"scale_{n}\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
         [dependencies]\nbt-runtime = {{ path = {:?} }}\n\n[workspace]\n",
        runtime.display().to_string()
    );
    std::fs::write(dir.join("Cargo.toml"), manifest).expect("write Cargo.toml");
    std::fs::write(dir.join("tree.bt"), source).expect("write tree.bt");
    let main = r#"bt_runtime::bt_file!("tree.bt");

struct World(u64);

impl Scale for World {
    fn c(&mut self, i: u32) -> bool {
        (self.0 + u64::from(i)) % 3 == 0
    }
    fn a(&mut self, i: u32) -> bt_runtime::Status {
        self.0 = self.0.wrapping_mul(31).wrapping_add(u64::from(i));
        match self.0 % 3 {
            0 => bt_runtime::Status::Success,
            1 => bt_runtime::Status::Failure,
            _ => bt_runtime::Status::Running,
        }
    }
}

fn main() {
    let mut tree = Main::new();
    let mut world = World(1);
    let mut successes = 0;
    for _ in 0..1000 {
        if tree.tick(&mut world) == bt_runtime::Status::Success {
            successes += 1;
        }
    }
    println!("{successes}");
}
"#;
    std::fs::write(dir.join("src/main.rs"), main).expect("write main.rs");
    dir
}

/// Builds the dependencies, then times a clean build of the crate alone.
fn cargo_build(root: &Path, dir: &Path, n: usize, release: bool) -> Duration {
    let cargo = |args: &[&str]| {
        let mut command = Command::new(env!("CARGO"));
        command
            .args(args)
            .current_dir(dir)
            .env("CARGO_TARGET_DIR", root.join("target"));
        if release {
            command.arg("--release");
        }
        let status = command.status().expect("run cargo");
        assert!(status.success(), "cargo {args:?} failed for {n} leaves");
    };
    cargo(&["build", "-q"]);
    cargo(&["clean", "-q", "-p", &format!("scale_{n}")]);
    let start = Instant::now();
    cargo(&["build", "-q"]);
    start.elapsed()
}
