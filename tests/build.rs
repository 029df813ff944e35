//! Writes the differential test's trees into `bt!` calls: `$OUT_DIR/differential.rs`
//! holds a module per group of cases, each with one `bt!` call and the leaves impl that
//! the scripts drive, and `CASES`, one `bt_tests::diff::Case` per tree.

use std::fmt::Write as _;

#[path = "src/random_trees.rs"]
#[allow(dead_code)]
mod random_trees;

fn main() {
    println!("cargo::rerun-if-changed=src/random_trees.rs");
    println!("cargo::rerun-if-changed=build.rs");
    let cases = random_trees::cases();
    let mut out = String::from("// Written by build.rs from src/random_trees.rs.\n\n");
    let mut table = String::from(
        "/// Every case, in order.\npub static CASES: &[::bt_tests::diff::Case] = &[\n",
    );
    for (group, chunk) in cases.chunks(random_trees::CASES_PER_CALL).enumerate() {
        let trees: String = chunk.iter().map(|case| case.trees.as_str()).collect();
        let _ = writeln!(
            out,
            "// Random trees have dead children and unused leaves and parameters: the\n// checker's warnings, which `bt!` gives as rustc's `deprecated` warnings.\n#[allow(deprecated)]\nmod g{group} {{\n    use ::bt_tests::diff::Scripted;\n\n    ::bt_runtime::bt! {{\n{}\n{trees}    }}\n\n{}\n}}\n",
            random_trees::leaves_block(),
            random_trees::leaves_impl("Scripted"),
        );
        for case in chunk {
            let _ = writeln!(table, "    ::bt_tests::diff::Case {{");
            let _ = writeln!(table, "        tree: {:?},", case.tree);
            let _ = writeln!(table, "        source: {:?},", case.source());
            let _ = writeln!(table, "        scripts: &[");
            for script in &case.scripts {
                let lists: Vec<String> = script
                    .entries
                    .iter()
                    .map(|(key, _, letters)| format!("({key:?}, {letters:?})"))
                    .collect();
                let clock = match &script.clock {
                    Some(times) => format!("Some(&{times:?})"),
                    None => "None".to_owned(),
                };
                let _ = writeln!(
                    table,
                    "            ::bt_tests::diff::Script {{ json: {:?}, lists: &[{}], halt_after: {:?}, clock: {clock} }},",
                    script.to_json(),
                    lists.join(", "),
                    script.halt_after,
                );
            }
            let _ = writeln!(table, "        ],");
            let _ = writeln!(
                table,
                "        run: ::bt_tests::diff::run_generated::<g{group}::{}>,",
                case.tree
            );
            let _ = writeln!(table, "    }},");
        }
    }
    table.push_str("];\n");
    out.push_str(&table);
    let dir = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
    let path = std::path::Path::new(&dir).join("differential.rs");
    std::fs::write(&path, out).expect("OUT_DIR is writable");
}
