//! Trees of any size, for measuring what the language costs at scale.
//!
//! [`source`] writes one program with a given number of leaf uses: nested sequences and
//! fallbacks of `fallback { c(i) a(i) }` pairs, split across a few subtrees that a main
//! tree uses. The leaves take the pair's number as a parameter, so the leaves block stays
//! two lines and only the trees grow.

use std::fmt::Write;

/// How many subtrees the leaf uses are split across.
pub const PARTS: usize = 4;

/// A program whose tree `Main` uses `leaves` leaves (rounded down to an even number),
/// through [`PARTS`] subtrees.
pub fn source(leaves: usize) -> String {
    let pairs = leaves / 2;
    let mut out =
        String::from("pub leaves Scale {\n    condition c(i: u32)\n    action a(i: u32)\n}\n\n");
    let mut next = 0;
    for part in 0..PARTS {
        let _ = writeln!(out, "pub tree Part{part} {{");
        let share = pairs / PARTS + usize::from(part < pairs % PARTS);
        node(&mut out, share * 2, 1, &mut next);
        out.push_str("}\n\n");
    }
    out.push_str("pub tree Main {\n    sequence {");
    for part in 0..PARTS {
        let _ = write!(out, " Part{part}");
    }
    out.push_str(" }\n}\n");
    out
}

/// Writes a node holding `leaves` leaf uses (an even number) at nesting `depth`: up to
/// ten pairs under a sequence, else up to ten such nodes under a sequence or a
/// fallback, alternating with depth.
fn node(out: &mut String, leaves: usize, depth: usize, next: &mut usize) {
    let indent = "    ".repeat(depth);
    let pairs = leaves / 2;
    if pairs <= 10 {
        let _ = writeln!(out, "{indent}sequence {{");
        for _ in 0..pairs {
            let i = *next;
            *next += 1;
            let _ = writeln!(out, "{indent}    fallback {{ c({i}) a({i}) }}");
        }
        let _ = writeln!(out, "{indent}}}");
        return;
    }
    let children = pairs.div_ceil(10).min(10);
    let keyword = if depth % 2 == 1 {
        "sequence"
    } else {
        "fallback"
    };
    let _ = writeln!(out, "{indent}{keyword} {{");
    for child in 0..children {
        // Spread the pairs evenly; the first children take the remainder.
        let share = pairs / children + usize::from(child < pairs % children);
        node(out, share * 2, depth + 1, next);
    }
    let _ = writeln!(out, "{indent}}}");
}

/// A program whose tree `Main` is one root `sequence` of `pairs` `fallback { c(i) a(i) }`
/// children: as wide as a tree gets, where [`source`] nests.
pub fn flat_source(pairs: usize) -> String {
    let mut out = String::from(
        "pub leaves Scale {\n    condition c(i: u32)\n    action a(i: u32)\n}\n\npub tree Main {\n    sequence {\n",
    );
    for i in 0..pairs {
        let _ = writeln!(out, "        fallback {{ c({i}) a({i}) }}");
    }
    out.push_str("    }\n}\n");
    out
}

/// How many leaf uses `source` has: `c(` and `a(` inside the trees.
pub fn leaf_uses(source: &str) -> usize {
    source.matches(" c(").count() + source.matches(" a(").count() - 2
}
