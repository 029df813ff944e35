//! What an editor asks about a source, answered as plain functions of the text and a
//! byte offset: [`hover()`], [`definition`], [`references`], [`rename()`],
//! [`symbols()`], [`completions`], [`formatting`], [`range_formatting`] and
//! [`diagnostics`]. Each parses the text; an [`Analysis`] parses one version once and
//! answers several questions about it.
//!
//! They read the same parse, resolution and formatter as `btc`, and need no protocol:
//! `btc lsp` only maps LSP positions (UTF-16) to byte offsets and back. Every function
//! takes any source and any offset: a source with syntax errors answers from the items
//! that parse, and an offset past the end or inside a character answers nothing rather
//! than panicking.

mod complete;
mod format;
mod hover;
mod index;
mod keywords;
mod navigate;
mod symbols;

pub use complete::{Completion, CompletionKind};
pub use format::{formatting, range_formatting};
pub use hover::Hover;
pub use index::SymbolKind;
pub use keywords::{KEYWORDS, Keyword, Place, keyword};
pub use navigate::RenameError;
pub use symbols::{OutlineKind, Symbol};

use std::cell::OnceCell;
use std::path::Path;

use crate::ast::Span;
use crate::diagnostic::Diagnostic;
use crate::sources::{self, Reader, Sources};
use index::Index;

/// One version of a source, parsed once with the files it imports: the names and
/// keywords they write, for any number of questions about them.
///
/// Offsets given to it are in the source; spans it answers are offsets into
/// [`Sources::text`], the source followed by its imports (the source's own offsets
/// when it imports nothing): [`Sources::file_at`] tells the file of one.
#[derive(Debug, Clone)]
pub struct Analysis {
    index: Index,
    diagnostics: OnceCell<Vec<Diagnostic>>,
}

impl Analysis {
    /// Parses `source`, given as text and so importing nothing; the items with syntax
    /// errors are left out of the answers.
    pub fn new(source: &str) -> Analysis {
        Analysis::file("<source>", Path::new(""), source, &mut sources::NoFiles)
    }

    /// Parses the source `text` (named `name` in reports, at `path`) and every file it
    /// imports, read through `reader`, as `btc` compiles a file.
    pub fn file(name: &str, path: &Path, text: &str, reader: &mut dyn Reader) -> Analysis {
        Analysis {
            index: Index::new(sources::load(name, path, text, reader)),
            diagnostics: OnceCell::new(),
        }
    }

    /// The source analysed, without its imports.
    pub fn source(&self) -> &str {
        self.index.root()
    }

    /// The source and the files it imports.
    pub fn sources(&self) -> &Sources {
        self.index.sources()
    }

    /// Every error and warning of the source and its imports, as `btc check` reports
    /// them, with spans into [`Sources::text`]; resolved and checked once, from the
    /// same parse as the other answers.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        self.diagnostics
            .get_or_init(|| self.index.loaded.compile().diagnostics)
    }

    /// The hover text for byte `offset`: for a leaf (its kind, parameters and doc
    /// comment), a tree (its parameters, root and doc comment), a tree parameter, the
    /// leaves trait, or a keyword (one line of the reference). `None` anywhere else.
    pub fn hover(&self, offset: usize) -> Option<Hover> {
        hover::hover(&self.index, offset)
    }

    /// Where the leaf, tree, tree parameter or leaves trait named at byte `offset` is
    /// declared (its name in the declaration; the first one when it is declared twice).
    pub fn definition(&self, offset: usize) -> Option<Span> {
        navigate::definition(&self.index, offset)
    }

    /// Every place the symbol named at byte `offset` is written, in source order; its
    /// declarations only when `include_declaration`. Empty when no name is there.
    pub fn references(&self, offset: usize, include_declaration: bool) -> Vec<Span> {
        navigate::references(&self.index, offset, include_declaration)
    }

    /// The name at byte `offset` that [`Analysis::rename`] would rename, if there is one.
    pub fn rename_target(&self, offset: usize) -> Option<Span> {
        navigate::rename_target(&self.index, offset)
    }

    /// The edits that rename the symbol named at byte `offset` to `new_name` everywhere
    /// in the source (a tree parameter: in its tree), or why that would break the
    /// source: a name that is not an identifier, a Rust keyword, a keyword of the
    /// language, or one that another leaf, tree or the leaves trait already has (an
    /// action's `halt_` hook included; for a parameter, another of its tree).
    pub fn rename(&self, offset: usize, new_name: &str) -> Result<Vec<Edit>, RenameError> {
        navigate::rename(&self.index, offset, new_name)
    }

    /// The outline: the items in source order, each leaves block with its declarations
    /// inside.
    pub fn symbols(&self) -> Vec<Symbol> {
        symbols::symbols(&self.index)
    }

    /// The completions valid at byte `offset`: item keywords at the top level,
    /// `condition` and `action` in the leaves block, and in a tree the control nodes and
    /// decorators, the declared leaves and the other trees (with their parameters as
    /// snippet stops); in an argument list, the parameters of the tree it is in.
    /// Nothing inside comments and literals.
    pub fn completions(&self, offset: usize) -> Vec<Completion> {
        complete::completions(&self.index, offset)
    }
}

/// [`Analysis::hover`] of `source`.
pub fn hover(source: &str, offset: usize) -> Option<Hover> {
    Analysis::new(source).hover(offset)
}

/// [`Analysis::definition`] of `source`.
pub fn definition(source: &str, offset: usize) -> Option<Span> {
    Analysis::new(source).definition(offset)
}

/// [`Analysis::references`] of `source`.
pub fn references(source: &str, offset: usize, include_declaration: bool) -> Vec<Span> {
    Analysis::new(source).references(offset, include_declaration)
}

/// [`Analysis::rename_target`] of `source`.
pub fn rename_target(source: &str, offset: usize) -> Option<Span> {
    Analysis::new(source).rename_target(offset)
}

/// [`Analysis::rename`] of `source`.
pub fn rename(source: &str, offset: usize, new_name: &str) -> Result<Vec<Edit>, RenameError> {
    Analysis::new(source).rename(offset, new_name)
}

/// [`Analysis::symbols`] of `source`.
pub fn symbols(source: &str) -> Vec<Symbol> {
    Analysis::new(source).symbols()
}

/// [`Analysis::completions`] of `source`.
pub fn completions(source: &str, offset: usize) -> Vec<Completion> {
    Analysis::new(source).completions(offset)
}

/// A replacement of one span of the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// The bytes replaced.
    pub span: Span,
    /// What replaces them.
    pub text: String,
}

/// Every error and warning of `source`, as `btc check` reports them.
pub fn diagnostics(source: &str) -> Vec<Diagnostic> {
    crate::compile(source).diagnostics
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_takes_any_offset() {
        let source = "leaves L { condition é }\ntree T { sequence { é T(1) } }\ntree {";
        for offset in 0..source.len() + 3 {
            let _ = hover(source, offset);
            let _ = definition(source, offset);
            let _ = references(source, offset, true);
            let _ = rename(source, offset, "x");
            let _ = completions(source, offset);
        }
        assert_eq!(symbols(source).len(), 2);
        assert!(!diagnostics(source).is_empty());
    }
}

/// A source with imports: every question answered across the files read.
#[cfg(test)]
mod import_tests {
    use std::collections::HashMap;
    use std::path::{Path, PathBuf};

    use super::{Analysis, RenameError};
    use crate::ast::Span;

    const LEAVES: &str = "leaves Robot {\n    /// Whether it is there.\n    condition at(p: u8)\n    action go(p: u8) state Nav ensures at(p), !busy\n    condition busy\n}\n";
    const NAV: &str = "import \"../leaves.bt\"\n\n/// Goes there.\ntree GoTo(p: u8) { fallback { at(p) go(p) } }\n";
    const MAIN: &str = "import \"leaves.bt\"\nimport \"nav/go.bt\"\ntree Main { sequence { GoTo(1) GoTo(2) busy } }\n";

    fn analysis() -> Analysis {
        let mut files: HashMap<PathBuf, String> = HashMap::from([
            (PathBuf::from("/w/leaves.bt"), LEAVES.to_owned()),
            (PathBuf::from("/w/nav/go.bt"), NAV.to_owned()),
        ]);
        Analysis::file("main.bt", Path::new("/w/main.bt"), MAIN, &mut files)
    }

    /// The file a span is in, and the text it covers there.
    fn place(analysis: &Analysis, span: &Span) -> (String, String) {
        let sources = analysis.sources();
        let file = &sources.files[sources.file_at(span.start)];
        (
            file.path.display().to_string(),
            sources.text[span.clone()].to_owned(),
        )
    }

    fn at(word: &str) -> usize {
        MAIN.find(word).unwrap() + 1
    }

    #[test]
    fn definition_and_references_go_into_the_imported_files() {
        let analysis = analysis();
        assert!(
            analysis.diagnostics().is_empty(),
            "{:?}",
            analysis.diagnostics()
        );
        let goto = analysis.definition(at("GoTo")).unwrap();
        assert_eq!(
            place(&analysis, &goto),
            ("/w/nav/go.bt".into(), "GoTo".into())
        );
        let busy = analysis.definition(at("busy")).unwrap();
        assert_eq!(
            place(&analysis, &busy),
            ("/w/leaves.bt".into(), "busy".into())
        );
        // `busy` is declared, named in `go`'s effects and used in `Main`.
        let files: Vec<String> = analysis
            .references(at("busy"), true)
            .iter()
            .map(|s| place(&analysis, s).0)
            .collect();
        assert_eq!(files, ["/w/main.bt", "/w/leaves.bt", "/w/leaves.bt"]);
        // `at` is used in `go.bt` and in the effects of `go`: both found from `leaves.bt`.
        let at_decl = analysis.sources().files[1].range.start + LEAVES.find("at(").unwrap();
        let uses: Vec<(String, String)> = analysis
            .references(at_decl, false)
            .iter()
            .map(|s| place(&analysis, s))
            .collect();
        assert_eq!(
            uses,
            [
                ("/w/leaves.bt".into(), "at".into()),
                ("/w/nav/go.bt".into(), "at".into())
            ]
        );
    }

    #[test]
    fn definition_on_an_import_opens_the_file() {
        let analysis = analysis();
        let file = analysis.definition(at("\"nav")).unwrap();
        assert!(file.is_empty());
        assert_eq!(place(&analysis, &file).0, "/w/nav/go.bt");
        assert_eq!(file.start, analysis.sources().files[2].range.start);
        // Both imports of `leaves.bt`: the one here and the one in `go.bt`.
        let imports: Vec<(String, String)> = analysis
            .references(at("\"leaves"), true)
            .iter()
            .map(|s| place(&analysis, s))
            .collect();
        assert_eq!(
            imports,
            [
                ("/w/main.bt".into(), "\"leaves.bt\"".into()),
                ("/w/nav/go.bt".into(), "\"../leaves.bt\"".into())
            ]
        );
        let hover = analysis.hover(at("\"nav")).unwrap();
        assert!(
            hover
                .markdown
                .contains("Reads `nav/go.bt`, which declares tree `GoTo`."),
            "{}",
            hover.markdown
        );
        let hover = analysis.hover(at("\"leaves")).unwrap();
        assert!(
            hover.markdown.contains("the leaves block `Robot`"),
            "{}",
            hover.markdown
        );
        assert_eq!(analysis.rename_target(at("\"nav")), None);
    }

    #[test]
    fn rename_edits_every_file_and_checks_them_all() {
        let analysis = analysis();
        let edits = analysis.rename(at("GoTo"), "Visit").unwrap();
        let mut by_file: Vec<(String, String)> =
            edits.iter().map(|e| place(&analysis, &e.span)).collect();
        by_file.sort();
        assert_eq!(
            by_file,
            [
                ("/w/main.bt".into(), "GoTo".into()),
                ("/w/main.bt".into(), "GoTo".into()),
                ("/w/nav/go.bt".into(), "GoTo".into())
            ]
        );
        assert!(edits.iter().all(|e| e.text == "Visit"));
        // A clash with a name declared in an imported file, and with a start hook.
        assert!(matches!(
            analysis.rename(at("GoTo"), "busy"),
            Err(RenameError::Clash { .. })
        ));
        assert!(matches!(
            analysis.rename(at("busy"), "start_go"),
            Err(RenameError::Clash { .. })
        ));
        assert_eq!(
            analysis.rename(at("busy"), "loop"),
            Err(RenameError::RustKeyword("loop".into()))
        );
    }

    #[test]
    fn hover_shows_effects_state_and_doc_comments_from_their_file() {
        let analysis = analysis();
        let go = analysis.sources().files[2].range.start + NAV.find("go(p)").unwrap();
        let hover = analysis.hover(go).unwrap();
        assert!(
            hover
                .markdown
                .starts_with("```bt\naction go(p: u8) state Nav ensures at(p), !busy\n```"),
            "{}",
            hover.markdown
        );
        for said in [
            "`start_go` is called first at each start of a use",
            "Each use keeps a `Nav`, set to `Nav::default()` at each start",
            "Its success makes `at(p)` true and `busy` false",
            "Used once in this file and its imports.",
        ] {
            assert!(hover.markdown.contains(said), "{said}: {}", hover.markdown);
        }
        let at_use = analysis.sources().files[2].range.start + NAV.find("at(p)").unwrap();
        let hover = analysis.hover(at_use).unwrap();
        assert!(
            hover.markdown.ends_with("\n\nWhether it is there."),
            "{}",
            hover.markdown
        );
        let hover = analysis.hover(at("GoTo")).unwrap();
        assert!(
            hover.markdown.contains("tree GoTo(p: u8)"),
            "{}",
            hover.markdown
        );
        assert!(
            hover.markdown.ends_with("\n\nGoes there."),
            "{}",
            hover.markdown
        );
        // The keywords of effects and state are explained too.
        let ensures = analysis.sources().files[1].range.start + LEAVES.find("ensures").unwrap();
        assert!(
            analysis
                .hover(ensures)
                .unwrap()
                .markdown
                .contains("success makes true")
        );
        let state = analysis.sources().files[1].range.start + LEAVES.find("state").unwrap();
        assert!(
            analysis
                .hover(state)
                .unwrap()
                .markdown
                .contains("Type::default()")
        );
        assert!(
            analysis
                .hover(1)
                .unwrap()
                .markdown
                .contains("relative to this file")
        );
    }

    #[test]
    fn the_outline_and_completion_of_a_file_with_imports() {
        let analysis = analysis();
        let names: Vec<String> = analysis.symbols().into_iter().map(|s| s.name).collect();
        assert_eq!(names, ["Main"], "imported items are in their own outline");
        let labels: Vec<String> = analysis
            .completions(MAIN.find(" busy").unwrap())
            .into_iter()
            .map(|c| c.label)
            .collect();
        for expected in ["at", "go", "busy", "GoTo", "sequence"] {
            assert!(
                labels.contains(&expected.to_owned()),
                "{expected}: {labels:?}"
            );
        }
    }

    #[test]
    fn diagnostics_are_those_of_the_files_together() {
        let mut files: HashMap<PathBuf, String> = HashMap::from([(
            PathBuf::from("/w/nav/go.bt"),
            NAV.replace("go(p)", "gone(p)"),
        )]);
        let analysis = Analysis::file("main.bt", Path::new("/w/main.bt"), MAIN, &mut files);
        let codes: Vec<(&str, String)> = analysis
            .diagnostics()
            .iter()
            .map(|d| (d.code.as_str(), place(&analysis, &d.span()).0))
            .collect();
        // `leaves.bt` is missing (from both importers); `gone` and `busy` are unknown.
        assert!(codes.contains(&("E0151", "/w/main.bt".into())), "{codes:?}");
        assert!(
            codes.contains(&("E0151", "/w/nav/go.bt".into())),
            "{codes:?}"
        );
        assert!(
            codes.contains(&("E0101", "/w/nav/go.bt".into())),
            "{codes:?}"
        );
    }
}
