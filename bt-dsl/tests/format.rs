//! The formatter's promises, over the fixtures and a few hundred generated trees:
//! idempotent, every comment kept, the same program before and after.

use std::path::{Path, PathBuf};

use bt_dsl::ast::Span;
use bt_dsl::format::{comments::comments, format};
use bt_dsl::ir::{Node, Program, PropertyKind};

// ---- comparing programs with spans ignored ----

fn zero(span: &mut Span) {
    *span = 0..0;
}

fn strip_node(node: &mut Node) {
    match node {
        Node::Sequence { children, span, .. }
        | Node::Fallback { children, span, .. }
        | Node::Parallel { children, span, .. } => {
            zero(span);
            children.iter_mut().for_each(strip_node);
        }
        Node::Decorator { child, span, .. } => {
            zero(span);
            strip_node(child);
        }
        Node::Leaf { args, span, .. } | Node::Subtree { args, span, .. } => {
            zero(span);
            args.iter_mut().for_each(|arg| zero(&mut arg.span));
        }
    }
}

fn strip(mut program: Program) -> Program {
    if let Some(leaves) = &mut program.leaves {
        leaves.vis.iter_mut().for_each(|vis| zero(&mut vis.span));
        zero(&mut leaves.name.span);
        for decl in &mut leaves.decls {
            zero(&mut decl.span);
            zero(&mut decl.name.span);
            for (name, ty) in &mut decl.params {
                zero(&mut name.span);
                zero(&mut ty.span);
            }
            decl.ensures.iter_mut().for_each(|e| zero(&mut e.span));
            decl.state.iter_mut().for_each(|ty| zero(&mut ty.span));
        }
    }
    for assert in &mut program.asserts {
        zero(&mut assert.span);
        for property in &mut assert.properties {
            zero(&mut property.span);
            for kind in std::iter::once(&mut property.kind).chain(&mut property.instances) {
                match kind {
                    PropertyKind::Requires { leaf, conditions } => {
                        zero(&mut leaf.span);
                        conditions.iter_mut().for_each(|(_, c)| zero(&mut c.span));
                    }
                    PropertyKind::Exclusive(uses) => {
                        uses.iter_mut().for_each(|u| zero(&mut u.span))
                    }
                    PropertyKind::Converges => {}
                }
            }
        }
    }
    for tree in &mut program.trees {
        tree.vis.iter_mut().for_each(|vis| zero(&mut vis.span));
        zero(&mut tree.name.span);
        zero(&mut tree.span);
        for (name, ty) in &mut tree.params {
            zero(&mut name.span);
            zero(&mut ty.span);
        }
        for var in &mut tree.vars {
            zero(&mut var.span);
            zero(&mut var.name.span);
            zero(&mut var.ty.span);
            var.value.iter_mut().for_each(|v| zero(&mut v.span));
        }
        strip_node(&mut tree.root);
    }
    program
}

fn comment_texts(source: &str) -> Vec<String> {
    comments(source)
        .into_iter()
        .map(|c| source[c.span].trim_end().to_owned())
        .collect()
}

/// Checks every promise for `source`, which must parse; returns the formatted text.
fn check(source: &str) -> String {
    let formatted = format(source).unwrap_or_else(|e| panic!("{e:?}\n--- source:\n{source}"));
    let again = format(&formatted)
        .unwrap_or_else(|e| panic!("output does not parse: {e:?}\n--- output:\n{formatted}"));
    assert_eq!(
        again, formatted,
        "not idempotent\n--- source:\n{source}\n--- once:\n{formatted}"
    );
    assert_eq!(
        comment_texts(source),
        comment_texts(&formatted),
        "comments changed\n--- source:\n{source}\n--- output:\n{formatted}"
    );
    let before = bt_dsl::compile(source);
    let after = bt_dsl::compile(&formatted);
    assert_eq!(
        before.program.clone().map(strip),
        after.program.clone().map(strip),
        "program changed\n--- source:\n{source}\n--- output:\n{formatted}"
    );
    let said = |c: &bt_dsl::Compilation| -> Vec<(bt_dsl::Code, String)> {
        c.diagnostics
            .iter()
            .map(|d| (d.code, d.message.clone()))
            .collect()
    };
    assert_eq!(
        said(&before),
        said(&after),
        "diagnostics changed\n{formatted}"
    );
    if !formatted.is_empty() {
        assert!(formatted.ends_with('\n') && !formatted.ends_with("\n\n"));
    }
    for line in formatted.lines() {
        assert_eq!(line, line.trim_end(), "trailing whitespace\n{formatted}");
    }
    formatted
}

// ---- fixtures ----

fn bt_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            bt_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "bt") {
            out.push(path);
        }
    }
}

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_fixture_that_parses() {
    let mut files = Vec::new();
    bt_files(&manifest().join("tests/format"), &mut files);
    let own = files.len();
    // The formatter's own fixtures must compile, or `check` would compare two failed
    // compilations (`None` with `None`) and prove nothing about the program.
    for path in &files {
        let source = std::fs::read_to_string(path).unwrap();
        let errors: Vec<_> = bt_dsl::compile(&source)
            .diagnostics
            .into_iter()
            .filter(bt_dsl::Diagnostic::is_error)
            .map(|d| format!("{:?}: {}", d.code, d.message))
            .collect();
        assert!(
            errors.is_empty(),
            "{} does not compile: {errors:?}",
            path.display()
        );
    }
    bt_files(&manifest().join("tests/fixtures"), &mut files);
    bt_files(&manifest().join("../examples/trees"), &mut files);
    assert!(own >= 3, "the formatter's own fixtures are missing");
    let mut formatted = 0;
    for path in &files {
        let source = std::fs::read_to_string(path).unwrap();
        if bt_dsl::parse::parse(&source, bt_dsl::MAX_DEPTH)
            .1
            .iter()
            .any(bt_dsl::Diagnostic::is_error)
        {
            continue;
        }
        check(&source);
        formatted += 1;
    }
    assert!(formatted >= own);
}

#[test]
fn snapshots_of_the_formatted_examples() {
    let mut files = Vec::new();
    bt_files(&manifest().join("tests/format"), &mut files);
    bt_files(&manifest().join("../examples/trees"), &mut files);
    for path in files {
        let source = std::fs::read_to_string(&path).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::assert_snapshot!(name, check(&source));
    }
}

#[test]
fn a_byte_order_mark_is_accepted_and_kept() {
    let source = "\u{FEFF}leaves M { action a }\ntree T { a }\n";
    assert!(!bt_dsl::compile(source).has_errors());
    let formatted = check(source);
    assert!(formatted.starts_with("\u{FEFF}leaves M {"), "{formatted}");
}

#[test]
fn crlf_line_endings_are_kept() {
    // A file checked out with CRLF endings (git's `core.autocrlf` on Windows) is
    // canonical when its LF form is, and formatting does not rewrite every line.
    let paper = std::fs::read_to_string(manifest().join("tests/format/paper.bt")).unwrap();
    let crlf = paper.replace('\n', "\r\n");
    assert_eq!(check(&crlf), crlf);
    let messy =
        "leaves M {\r\n  action a /* one\r\n two */\r\n}\r\ntree T { sequence { a a } }\r\n";
    let formatted = check(messy);
    assert_eq!(
        formatted,
        format(&messy.replace("\r\n", "\n"))
            .unwrap()
            .replace('\n', "\r\n")
    );
    assert!(!formatted.contains("\r\r"), "{formatted:?}");
    // A file with LF endings keeps them.
    assert!(!check(&paper).contains('\r'));
}

#[test]
fn the_paper_example_is_already_canonical() {
    let source = std::fs::read_to_string(manifest().join("tests/format/paper.bt")).unwrap();
    assert_eq!(check(&source), source);
}

#[test]
fn syntax_errors_are_reported_not_formatted() {
    let errors = format("tree A { sequence { a ) }\ntree B { b }").unwrap_err();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].code, bt_dsl::Code::Syntax);
    let deep = format!("tree A {{ {} a }}", "invert ".repeat(1000));
    assert_eq!(format(&deep).unwrap_err()[0].code, bt_dsl::Code::TooDeep);
}

#[test]
fn sources_that_do_not_compile_are_still_formatted() {
    let out = check("tree a{selector{x(1,)} invert sequence(2){}retry}");
    assert_eq!(
        out,
        "tree a {\n    selector {\n        x(1)\n    }\n    invert sequence(2) {}\n    retry\n}\n"
    );
}

#[test]
fn layout_details() {
    let cases = [
        ("", ""),
        ("// only\n", "// only\n"),
        (
            "pub ( crate )tree T{sequence *{a(- 5,Hand :: Left)b}}",
            "pub(crate) tree T {\n    sequence* {\n        a(-5, Hand::Left)\n        b\n    }\n}\n",
        ),
        (
            "leaves L{action a(x:Vec < u8 >,y:& 'a  str,z:( u8 , Hand ))}",
            "leaves L {\n    action a(x: Vec<u8>, y: &'a str, z: (u8, Hand))\n}\n",
        ),
        (
            "tree T{parallel ( 2 ){retry(3)a fallback{b c}}}",
            "tree T {\n    parallel(2) {\n        retry(3) a\n        fallback { b c }\n    }\n}\n",
        ),
        (
            "tree T{sequence{a(/* x */1) b // y\n}}",
            "tree T {\n    sequence {\n        a(/* x */ 1)\n        b // y\n    }\n}\n",
        ),
        (
            "tree T { a(1, // one\n 2) }",
            "tree T {\n    a(\n        1, // one\n        2,\n    )\n}\n",
        ),
        (
            "leaves L { action a(x: Vec</* inner */u8>) }",
            "leaves L {\n    action a(x: Vec</* inner */u8>)\n}\n",
        ),
    ];
    for (source, expected) in cases {
        assert_eq!(check(source), expected, "{source}");
    }
}

/// Modes, variables and their values are printed as written: a formatter that dropped
/// one would change the program, which `check` compares.
#[test]
fn modes_and_variables_are_kept() {
    let source = "leaves Nav{action compute_path(goal:in Pose,path:out Path)action smooth(p:inout Path)state Nav action follow(path : in Path , speed:f32)}\n\
        tree GoTo(goal:in Pose){var path:Path var tries : u32=0 // count\n\
        sequence{compute_path(goal,path)smooth(path)follow(path,0.5)}}\n\
        pub tree Fetch{var target:Pose=Pose::ORIGIN GoTo(target)}";
    let expected = "leaves Nav {
    action compute_path(goal: in Pose, path: out Path)
    action smooth(p: inout Path) state Nav
    action follow(path: in Path, speed: f32)
}

tree GoTo(goal: in Pose) {
    var path: Path
    var tries: u32 = 0 // count
    sequence {
        compute_path(goal, path)
        smooth(path)
        follow(path, 0.5)
    }
}

pub tree Fetch {
    var target: Pose = Pose::ORIGIN
    GoTo(target)
}
";
    assert_eq!(check(source), expected);
    // Misplaced modes and a late `var` are errors, but the source still formats, as
    // written, so that fixing it in an editor loses nothing.
    let wrong =
        "leaves L{action a(x:out T)action b state out S}tree T{var v: in T a(out v) var w:T}";
    assert_eq!(
        check(wrong),
        "leaves L {\n    action a(x: out T)\n    action b state out S\n}\n\ntree T {\n    var v: in T\n    a(out v)\n    var w: T\n}\n"
    );
    // A type called `out` is still a type.
    assert_eq!(
        check("leaves L{action a(x:out)}"),
        "leaves L {\n    action a(x: out)\n}\n"
    );
}

#[test]
fn long_lines_are_broken() {
    let long = "tree T { sequence { fallback { a_rather_long_condition_name an_even_longer_action_name_here } } }";
    let out = check(long);
    assert!(out.lines().all(|l| l.chars().count() <= 80), "{out}");
    let args = format!("tree T {{ act(\"{}\", 2) }}", "x".repeat(90));
    assert!(
        check(&args).contains("act(\n        \""),
        "{}",
        check(&args)
    );
}

// ---- generated trees ----

/// SplitMix64: a fixed seed gives the same trees on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Parameter types as tokens, with argument token lists that fit them.
const TYPES: &[(&[&str], &[&[&str]])] = &[
    (&["u8"], &[&["3"], &["0x1F"], &["200u8"]]),
    (&["i32"], &[&["-", "5"], &["1_000"]]),
    (&["f32"], &[&["-", "1.5e3"], &["2.0"]]),
    (
        &["&", "'static", "str"],
        &[&["\"a /* not */ b\""], &["\"// nor\""]],
    ),
    (&["char"], &[&["'/'"], &["'\\''"]]),
    (&["bool"], &[&["true"], &["false"]]),
    (
        &["Hand"],
        &[&["Hand", "::", "Left"], &["::", "hands", "::", "RIGHT"]],
    ),
    (&["Vec", "<", "u8", ">"], &[&["EMPTY"]]),
    (&["(", "u8", ",", "Hand", ")"], &[&["PAIR"]]),
    (&["[", "u8", ";", "4", "]"], &[&["ZEROS"]]),
    (
        &[
            "std", "::", "option", "::", "Option", "<", "&", "'static", "str", ">",
        ],
        &[&["NONE"]],
    ),
];

struct Leaf {
    name: String,
    params: Vec<usize>,
}

struct Generator {
    rng: Rng,
    tokens: Vec<String>,
    leaves: Vec<Leaf>,
    trees: usize,
    /// Whether to write things the checker rejects (still parseable).
    wrong: bool,
}

impl Generator {
    fn push(&mut self, token: &str) {
        self.tokens.push(token.to_owned());
    }

    fn program(&mut self) {
        let count = 1 + self.rng.below(7);
        self.leaves = (0..count)
            .map(|i| Leaf {
                name: format!("leaf_{i}"),
                params: (0..self.rng.below(3))
                    .map(|_| self.rng.below(TYPES.len()))
                    .collect(),
            })
            .collect();
        self.trees = 1 + self.rng.below(3);
        if self.rng.chance(50) {
            self.push("pub");
        }
        self.push("leaves");
        self.push("Robot");
        self.push("{");
        for i in 0..self.leaves.len() {
            self.push(if i % 2 == 0 { "condition" } else { "action" });
            let name = self.leaves[i].name.clone();
            self.push(&name);
            let params = self.leaves[i].params.clone();
            if !params.is_empty() {
                self.push("(");
                for (j, &ty) in params.iter().enumerate() {
                    if j > 0 {
                        self.push(",");
                    }
                    self.push(&format!("p{j}"));
                    self.push(":");
                    for token in TYPES[ty].0 {
                        self.push(token);
                    }
                }
                if self.rng.chance(20) {
                    self.push(",");
                }
                self.push(")");
            }
        }
        self.push("}");
        for tree in 0..self.trees {
            match self.rng.below(4) {
                0 => self.push("pub"),
                1 => {
                    for t in ["pub", "(", "crate", ")"] {
                        self.push(t);
                    }
                }
                _ => {}
            }
            self.push("tree");
            self.push(&format!("Tree{tree}"));
            self.push("{");
            let depth = 2 + self.rng.below(4);
            self.node(tree, depth);
            self.push("}");
        }
    }

    fn node(&mut self, tree: usize, depth: usize) {
        let choice = if depth == 0 { 6 } else { self.rng.below(9) };
        match choice {
            0..=2 => {
                let word = *self
                    .rng
                    .pick(&["sequence", "fallback", "sequence", "fallback"]);
                let word = if self.wrong && self.rng.chance(10) {
                    "selector"
                } else {
                    word
                };
                self.push(word);
                if self.rng.chance(30) {
                    self.push("*");
                }
                self.block(tree, depth);
            }
            3 => {
                self.push("parallel");
                let n = 1 + self.rng.below(4);
                let m = if self.wrong && self.rng.chance(20) {
                    n + 1
                } else {
                    1 + self.rng.below(n)
                };
                self.push("(");
                self.push(&m.to_string());
                self.push(")");
                self.push("{");
                for _ in 0..n {
                    self.node(tree, depth - 1);
                }
                self.push("}");
            }
            4 | 5 => {
                let word = *self.rng.pick(&[
                    "invert",
                    "force_success",
                    "force_failure",
                    "retry",
                    "repeat",
                ]);
                self.push(word);
                if word == "retry" || word == "repeat" {
                    self.push("(");
                    let n = if self.wrong && self.rng.chance(20) {
                        0
                    } else {
                        1 + self.rng.below(5)
                    };
                    self.push(&n.to_string());
                    self.push(")");
                }
                self.node(tree, depth - 1);
            }
            _ => self.use_(tree),
        }
    }

    fn block(&mut self, tree: usize, depth: usize) {
        self.push("{");
        let n = if self.wrong && self.rng.chance(10) {
            0
        } else {
            1 + self.rng.below(4)
        };
        for _ in 0..n {
            self.node(tree, depth - 1);
        }
        self.push("}");
    }

    fn use_(&mut self, tree: usize) {
        if tree + 1 < self.trees && self.rng.chance(15) {
            let other = tree + 1 + self.rng.below(self.trees - tree - 1);
            self.push(&format!("Tree{other}"));
            return;
        }
        let leaf = self.rng.below(self.leaves.len());
        if self.wrong && self.rng.chance(10) {
            let name = format!("{}x", self.leaves[leaf].name);
            self.push(&name);
            return;
        }
        let name = self.leaves[leaf].name.clone();
        self.push(&name);
        let params = self.leaves[leaf].params.clone();
        if params.is_empty() {
            if self.rng.chance(10) && !self.wrong {
                return;
            }
            return;
        }
        self.push("(");
        for (j, &ty) in params.iter().enumerate() {
            if j > 0 {
                self.push(",");
            }
            let arg = *self.rng.pick(TYPES[ty].1);
            for token in arg {
                self.push(token);
            }
        }
        if self.rng.chance(20) {
            self.push(",");
        }
        self.push(")");
    }

    /// Joins the tokens with random whitespace and comments.
    fn render(&mut self) -> String {
        let mut out = String::new();
        let tokens = std::mem::take(&mut self.tokens);
        for (i, token) in tokens.iter().enumerate() {
            if i > 0 || self.rng.chance(30) {
                let separator = match self.rng.below(40) {
                    0 => format!(" /* c{i} */ "),
                    1 => format!(" // c{i}\n"),
                    2 => format!("\n// c{i}\n"),
                    3 => format!("/*c{i} /* nested */*/"),
                    4 => format!("\n\n  /* c{i}\n  spans lines */\n"),
                    5 | 6 => "\n\n".to_owned(),
                    7..=16 => "\n    ".to_owned(),
                    _ => " ".to_owned(),
                };
                out.push_str(&separator);
            }
            out.push_str(token);
        }
        if self.rng.chance(30) {
            out.push_str(" // the end");
        }
        out
    }
}

#[test]
fn generated_trees_keep_their_meaning_and_comments() {
    let mut rng = Rng(0x5EED_0B7F);
    let mut compiled = 0;
    for case in 0..400 {
        let wrong = case % 5 == 4;
        let mut generator = Generator {
            rng: Rng(rng.next()),
            tokens: Vec::new(),
            leaves: Vec::new(),
            trees: 0,
            wrong,
        };
        generator.program();
        let source = generator.render();
        check(&source);
        let compilation = bt_dsl::compile(&source);
        if !wrong {
            assert!(
                compilation.program.is_some(),
                "{:?}\n{source}",
                compilation.diagnostics
            );
            compiled += 1;
        }
    }
    assert_eq!(compiled, 320);
}
