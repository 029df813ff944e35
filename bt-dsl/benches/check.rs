//! How long `compile` (parse, resolve, check) takes on a generated ~1 MB source:
//! a leaves block of 50 leaves and 3000 trees using every control node, decorators
//! and subtrees. Run with `cargo bench -p bt-dsl --bench check`.

use std::fmt::Write;

fn main() {
    divan::main();
}

/// The source: a fixed pattern, so every run measures the same text.
fn source() -> String {
    let mut out = String::from("pub leaves Robot {\n");
    for i in 0..25 {
        writeln!(out, "    condition ready_{i}").unwrap();
        writeln!(out, "    action work_{i}(speed: f32, tries: u8)").unwrap();
    }
    out.push_str("}\n\n");
    for t in 0..3000 {
        let (a, b, c) = (t % 25, (t * 7 + 3) % 25, (t * 13 + 5) % 25);
        writeln!(
            out,
            "// Tree {t}: the pattern repeats with other leaves and subtrees."
        )
        .unwrap();
        writeln!(out, "pub tree Task{t} {{").unwrap();
        writeln!(out, "    sequence {{").unwrap();
        writeln!(out, "        fallback {{ ready_{a} work_{a}(1.5, 3) }}").unwrap();
        writeln!(
            out,
            "        fallback* {{ invert ready_{b} retry(3) work_{b}(0.5, 1) }}"
        )
        .unwrap();
        writeln!(out, "        parallel(2) {{ ready_{c} force_success work_{c}(2.0, 2) repeat(2) work_{a}(1.0, 4) }}").unwrap();
        if t > 0 {
            writeln!(
                out,
                "        sequence* {{ Task{} force_failure ready_{c} }}",
                t / 2
            )
            .unwrap();
        } else {
            writeln!(
                out,
                "        sequence* {{ ready_{c} force_failure ready_{c} }}"
            )
            .unwrap();
        }
        writeln!(out, "    }}").unwrap();
        writeln!(out, "}}\n").unwrap();
    }
    out
}

#[divan::bench(sample_count = 20)]
fn check_one_megabyte(bencher: divan::Bencher) {
    let source = source();
    assert!(source.len() > 900_000, "{} bytes", source.len());
    let compilation = bt_dsl::compile(&source);
    assert!(
        !compilation.has_errors(),
        "{:#?}",
        &compilation.diagnostics[..1]
    );
    bencher
        .counter(divan::counter::BytesCount::new(source.len()))
        .bench(|| bt_dsl::compile(divan::black_box(&source)));
}
