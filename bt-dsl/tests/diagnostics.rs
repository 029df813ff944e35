//! Every fixture in `tests/fixtures/diagnostics`, rendered as a user sees it
//! (colour-free), one snapshot per fixture; and every diagnostic code has a fixture.
//!
//! A fixture is a `.bt` source, compiled with its properties proved, or a BehaviorTree.CPP `.xml` document,
//! imported; a `.bt` fixture whose name has `-export-` in it is exported too, and
//! shows the errors and warnings of `btc export`. Its first line names the codes it must produce: `// expect: E0101`,
//! `// expect: E0101 W0201`, or in XML `<!-- expect: E0301 -->` (then a second line
//! `<!-- leaves: NAME -->` imports it as `btc import --leaves NAME` does). Review a wording change by reading the `.snap` diff
//! (`cargo insta review`).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use bt_dsl::Code;
use bt_dsl::report::{self, Style};
use bt_dsl::sources::{self, Sources};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/diagnostics");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| {
            path.extension()
                .is_some_and(|ext| ext == "bt" || ext == "xml")
        })
        .collect();
    paths.sort();
    paths
}

fn name(path: &Path) -> String {
    path.file_stem()
        .expect("a file name")
        .to_string_lossy()
        .into_owned()
}

fn is_xml(path: &Path) -> bool {
    path.extension().is_some_and(|ext| ext == "xml")
}

/// The codes on the fixture's `expect:` line.
fn expected(path: &Path, source: &str) -> Vec<String> {
    let first = source.lines().next().unwrap_or_default();
    let codes = if is_xml(path) {
        first
            .strip_prefix("<!-- expect:")
            .and_then(|rest| rest.strip_suffix("-->"))
    } else {
        first.strip_prefix("// expect:")
    };
    let codes = codes.unwrap_or_else(|| {
        panic!(
            "{} must begin with an `expect: CODE` comment",
            path.display()
        )
    });
    codes
        .split([' ', ','])
        .filter(|code| !code.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The leaves trait name an XML fixture is imported with: `Leaves`, or what a second
/// line `<!-- leaves: NAME -->` says (as `btc import --leaves NAME`).
fn leaves_name(source: &str) -> &str {
    source
        .lines()
        .nth(1)
        .and_then(|line| line.strip_prefix("<!-- leaves: "))
        .and_then(|rest| rest.strip_suffix(" -->"))
        .unwrap_or("Leaves")
}

#[test]
fn fixtures_render_as_in_their_snapshots() {
    let paths = fixtures();
    assert!(!paths.is_empty());
    for path in paths {
        let source = std::fs::read_to_string(&path).expect("a readable fixture");
        let name = name(&path);
        let file_name = path.file_name().expect("a file name").to_string_lossy();
        // A fixture may import files beside it; each diagnostic is shown in its file.
        let (diagnostics, sources) = if is_xml(&path) {
            let diagnostics = bt_dsl::xml::import(&source, leaves_name(&source)).diagnostics;
            (diagnostics, Sources::new(&file_name, &path, &source))
        } else {
            let (compilation, sources) =
                sources::compile_file(&file_name, &path, &source, &mut sources::FileSystem);
            let mut compilation = bt_dsl::with_proofs(compilation);
            if name.contains("-export-")
                && let Some(program) = &compilation.program
            {
                compilation
                    .diagnostics
                    .extend(bt_dsl::xml::unwritable(program));
                compilation
                    .diagnostics
                    .extend(bt_dsl::xml::differences(program));
            }
            (compilation.diagnostics, sources)
        };
        let produced: BTreeSet<&str> = diagnostics.iter().map(|d| d.code.as_str()).collect();
        for code in expected(&path, &source) {
            assert!(
                produced.contains(code.as_str()),
                "{name}: expected {code}, got {produced:?}"
            );
        }
        let rendered: Vec<String> = diagnostics
            .iter()
            .map(|d| {
                let (file, local) = sources.localize(d);
                let name = &sources.files[file].name;
                report::render(&local, name, sources.file_text(file), Style::Plain)
            })
            .collect();
        insta::assert_snapshot!(name, rendered.join("\n"));
    }
}

/// Fails, listing them, while any code has no fixture: each code in the language
/// reference gets an example that shows it.
#[test]
fn every_code_has_a_fixture() {
    let mut covered = BTreeSet::new();
    for path in fixtures() {
        let source = std::fs::read_to_string(&path).expect("a readable fixture");
        covered.extend(expected(&path, &source));
    }
    for code in &covered {
        assert!(
            Code::ALL.iter().any(|c| c.as_str() == code),
            "`// expect: {code}` is not a code"
        );
    }
    let missing: Vec<String> = Code::ALL
        .iter()
        .filter(|code| !covered.contains(code.as_str()))
        .map(|code| format!("  {} {}", code.as_str(), code.title()))
        .collect();
    assert!(
        missing.is_empty(),
        "MISSING FIXTURES: {} codes have no fixture in tests/fixtures/diagnostics:\n{}",
        missing.len(),
        missing.join("\n")
    );
}
