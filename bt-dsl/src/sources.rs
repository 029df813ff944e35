//! A source and the files it imports: reading each once, and knowing which file every
//! byte offset belongs to.
//!
//! `import "nav.bt"` makes the trees (and the leaves block) of `nav.bt` usable as if
//! written in the importing file. The files are kept one after the other in one text,
//! [`Sources::text`], so that every span of the program is a plain offset into it, as
//! for a single file; [`Sources::localize`] turns a diagnostic back into one about the
//! file at fault, with offsets into that file, for the renderers of [`crate::report`].

use std::path::{Component, Path, PathBuf};

use crate::ast::{File, Import, Item, Span};
use crate::diagnostic::{Code, Diagnostic, Label};
use crate::{Compilation, MAX_DEPTH};

/// How imported files are read.
pub trait Reader {
    /// The text of the file at `path`.
    ///
    /// # Errors
    /// Why it cannot be read, in words (`No such file or directory`).
    fn read(&mut self, path: &Path) -> Result<String, String>;
}

/// Reads imported files from the file system.
#[derive(Debug, Clone, Copy, Default)]
pub struct FileSystem;

impl Reader for FileSystem {
    fn read(&mut self, path: &Path) -> Result<String, String> {
        let words = |error: std::io::Error| {
            let text = error.to_string();
            match text.find(" (os error") {
                Some(at) => text[..at].to_owned(),
                None => text,
            }
        };
        // Only a regular file: reading a device or a pipe (`/dev/stdin`, a FIFO) could
        // block forever or never end, and opening a FIFO blocks until it has a writer.
        if !std::fs::metadata(path).map_err(words)?.is_file() {
            return Err("not a regular file".to_owned());
        }
        std::fs::read_to_string(path).map_err(words)
    }
}

/// Files in memory, by path: texts not saved yet, or files made up by a test.
impl Reader for std::collections::HashMap<PathBuf, String> {
    fn read(&mut self, path: &Path) -> Result<String, String> {
        self.get(&normalize(path))
            .cloned()
            .ok_or_else(|| "No such file or directory".to_owned())
    }
}

/// Refuses every import: for a source given as text, with no file to be relative to.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFiles;

impl Reader for NoFiles {
    fn read(&mut self, _path: &Path) -> Result<String, String> {
        Err("a source given as text has no directory to import from".to_owned())
    }
}

/// One file of [`Sources`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceFile {
    /// The name in reports: the root's as given, an import's path as the import wrote it
    /// joined to its importer's directory.
    pub name: String,
    /// The file's path; imports in it are relative to its directory.
    pub path: PathBuf,
    /// Where the file's text is in [`Sources::text`].
    pub range: Span,
    /// The span of the import's path literal that brought the file in, for every file
    /// but the root.
    pub imported_at: Option<Span>,
}

/// A source and every file it imports, directly or not, in the order they were read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sources {
    /// The texts of the files one after the other, with a newline between two.
    pub text: String,
    /// The files; the first is the root.
    pub files: Vec<SourceFile>,
}

impl Sources {
    /// Just `text`, named `name`, at `path` (whose directory imports are relative to).
    pub fn new(name: &str, path: &Path, text: &str) -> Self {
        let mut sources = Sources {
            text: String::new(),
            files: Vec::new(),
        };
        sources.push(name.to_owned(), path.to_owned(), text, None);
        sources
    }

    fn push(
        &mut self,
        name: String,
        path: PathBuf,
        text: &str,
        imported_at: Option<Span>,
    ) -> usize {
        // A newline between files, so that no token runs from one into the next; none
        // after the last, so that a source without imports is its text exactly.
        if !self.files.is_empty() {
            self.text.push('\n');
        }
        let start = self.text.len();
        self.text.push_str(text);
        let range = start..self.text.len();
        self.files.push(SourceFile {
            name,
            path,
            range,
            imported_at,
        });
        self.files.len() - 1
    }

    /// Adds `text`, named `name` in reports, as a file that no import read (a use given
    /// on the command line); its index.
    pub fn push_text(&mut self, name: &str, text: &str) -> usize {
        let path = self.files[0].path.clone();
        self.push(name.to_owned(), path, text, None)
    }

    /// The index of the file that holds byte `offset` of [`Sources::text`].
    pub fn file_at(&self, offset: usize) -> usize {
        self.files
            .partition_point(|file| file.range.start <= offset)
            .saturating_sub(1)
    }

    /// The text of file `index`.
    pub fn file_text(&self, index: usize) -> &str {
        &self.text[self.files[index].range.clone()]
    }

    /// The 1-based line and column (in characters) of byte `offset` in its own file.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let file = self.file_at(offset);
        let start = self.files[file].range.start;
        crate::report::line_col(self.file_text(file), offset.saturating_sub(start))
    }

    /// `name:line:column` of byte `offset`, in its own file, as reports name a place.
    pub fn place(&self, offset: usize) -> String {
        let (line, column) = self.line_col(offset);
        format!("{}:{line}:{column}", self.files[self.file_at(offset)].name)
    }

    /// The span in the root file that stands for `span`: itself when it is in the root,
    /// else the import, in the root, through which its file was read.
    pub fn root_span(&self, span: &Span) -> Span {
        let mut span = span.clone();
        loop {
            let file = &self.files[self.file_at(span.start)];
            match &file.imported_at {
                Some(at) => span = at.clone(),
                None => return span,
            }
        }
    }

    /// `diagnostic` as one about the file its first label is in: that file's index, and
    /// the diagnostic with offsets into that file's text. A label in another file
    /// becomes a line of the help, with its file, line and column.
    pub fn localize(&self, diagnostic: &Diagnostic) -> (usize, Diagnostic) {
        let file = self.file_at(diagnostic.span().start);
        let range = &self.files[file].range;
        let mut local = diagnostic.clone();
        let mut elsewhere = Vec::new();
        local.labels = Vec::new();
        for label in &diagnostic.labels {
            if self.file_at(label.span.start) == file {
                // An error at the end of a file may reach into the newline after it.
                let end = label.span.end.min(range.end);
                local.labels.push(Label {
                    span: label.span.start - range.start..end.max(label.span.start) - range.start,
                    message: label.message.clone(),
                });
            } else {
                let other = &self.files[self.file_at(label.span.start)];
                let (line, column) = self.line_col(label.span.start);
                elsewhere.push(format!("{}: {}:{line}:{column}", label.message, other.name));
            }
        }
        if !elsewhere.is_empty() {
            let mut help = local.help.take().map(|h| vec![h]).unwrap_or_default();
            help.extend(elsewhere);
            local.help = Some(help.join("\n"));
        }
        (file, local)
    }
}

/// Spans for code generated from several files: every token at the call site, and each
/// node's line and column in its own file.
impl crate::codegen::SpanMap for Sources {
    fn span(&self, _range: &Span) -> proc_macro2::Span {
        proc_macro2::Span::call_site()
    }

    fn line_col(&self, _lines: &crate::codegen::LineIndex<'_>, offset: usize) -> (usize, usize) {
        Sources::line_col(self, offset)
    }
}

/// Spans for code generated from a source whose own text `root` maps (the tokens of a
/// `bt!` call) and the files it imports: a span in an imported file becomes the span of
/// the root's import through which it was read, and its line and column are in its file.
pub struct Imported<'a> {
    /// The spans of the root source.
    pub root: &'a dyn crate::codegen::SpanMap,
    /// The root and the files it imports.
    pub sources: &'a Sources,
}

impl crate::codegen::SpanMap for Imported<'_> {
    fn span(&self, range: &Span) -> proc_macro2::Span {
        self.root.span(&self.sources.root_span(range))
    }

    fn line_col(&self, lines: &crate::codegen::LineIndex<'_>, offset: usize) -> (usize, usize) {
        match self.sources.file_at(offset) {
            0 => self.root.line_col(lines, offset),
            _ => self.sources.line_col(offset),
        }
    }

    /// A place in an imported file: its span is the root's `import`.
    fn elsewhere(&self, offset: usize) -> Option<String> {
        (self.sources.file_at(offset) != 0).then(|| self.sources.place(offset))
    }
}

/// Compiles the source `text` (named `name` in reports, at `path`) with every file it
/// imports, read through `reader`; what was read comes back with the compilation, whose
/// spans are offsets into [`Sources::text`].
pub fn compile_file(
    name: &str,
    path: &Path,
    text: &str,
    reader: &mut dyn Reader,
) -> (Compilation, Sources) {
    let Loaded {
        sources,
        file,
        diagnostics,
        ..
    } = load(name, path, text, reader);
    (crate::compile_parsed(&file, diagnostics), sources)
}

/// A source and the files it imports, read and parsed but not yet resolved: what
/// [`compile_file`] compiles, and what an editor looks names up in.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The files read.
    pub sources: Sources,
    /// The items of every file, each import replaced by the items of the file it reads;
    /// spans are offsets into [`Sources::text`].
    pub file: File,
    /// Every import of every file, in the order read.
    pub imports: Vec<ImportLink>,
    /// The syntax errors and the errors of imports.
    pub diagnostics: Vec<Diagnostic>,
}

impl Loaded {
    /// Resolves and checks what was loaded, as [`compile_file`] does.
    pub fn compile(&self) -> Compilation {
        crate::compile_parsed(&self.file, self.diagnostics.clone())
    }
}

/// An `import` item and the file it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportLink {
    /// The item, with spans into [`Sources::text`].
    pub import: Import,
    /// The index in [`Sources::files`] of the file it reads (also when an earlier import
    /// read it, or the import closes a cycle); `None` when it could not be read.
    pub file: Option<usize>,
}

/// Reads and parses the source `text` (named `name` in reports, at `path`) and every
/// file it imports, through `reader`.
pub fn load(name: &str, path: &Path, text: &str, reader: &mut dyn Reader) -> Loaded {
    let mut loader = Loader {
        sources: Sources::new(name, path, text),
        keys: vec![normalize(path)],
        reader,
        file: File::default(),
        imports: Vec::new(),
        diagnostics: Vec::new(),
    };
    loader.load(0, &mut vec![0]);
    let Loader {
        sources,
        file,
        imports,
        diagnostics,
        ..
    } = loader;
    Loaded {
        sources,
        file,
        imports,
        diagnostics,
    }
}

struct Loader<'r> {
    sources: Sources,
    /// The normalised path of each file read, by index: a file is read once.
    keys: Vec<PathBuf>,
    reader: &'r mut dyn Reader,
    /// The items of every file, each import replaced by the items of the file it reads.
    file: File,
    imports: Vec<ImportLink>,
    diagnostics: Vec<Diagnostic>,
}

impl Loader<'_> {
    /// Parses file `index` into the items, reading its imports on the way; `stack`
    /// holds the files being read, the root first, to tell a cycle.
    fn load(&mut self, index: usize, stack: &mut Vec<usize>) {
        let range = self.sources.files[index].range.clone();
        let (parsed, diagnostics) = crate::parse::parse_range(&self.sources.text, range, MAX_DEPTH);
        self.diagnostics.extend(diagnostics);
        self.file.unparsed_names.extend(parsed.unparsed_names);
        for item in parsed.items {
            let Item::Import(import) = item else {
                self.file.items.push(item);
                continue;
            };
            let link = self.imports.len();
            self.imports.push(ImportLink {
                import: import.clone(),
                file: None,
            });
            let Some(relative) = &import.path else {
                self.diagnostics.push(Diagnostic::new(
                    Code::Syntax,
                    "the path of an import is a plain string literal",
                    import.path_span.clone(),
                    "not a valid string literal",
                ));
                continue;
            };
            let dir = self.sources.files[index]
                .path
                .parent()
                .unwrap_or(Path::new(""));
            let path = dir.join(relative);
            let key = normalize(&path);
            if let Some(read) = self.keys.iter().position(|k| *k == key) {
                self.imports[link].file = Some(read);
                if let Some(at) = stack.iter().position(|&f| f == read) {
                    self.diagnostics
                        .push(self.cycle(&stack[at..], import.path_span.clone()));
                }
                continue;
            }
            // Named in reports as the importer is, with the import's path after its directory.
            let name = Path::new(&self.sources.files[index].name)
                .parent()
                .unwrap_or(Path::new(""))
                .join(relative)
                .display()
                .to_string();
            match self.reader.read(&path) {
                Ok(text) => {
                    let file = self
                        .sources
                        .push(name, path, &text, Some(import.path_span.clone()));
                    self.keys.push(key);
                    self.imports[link].file = Some(file);
                    stack.push(file);
                    self.load(file, stack);
                    stack.pop();
                }
                Err(error) => self.diagnostics.push(
                    Diagnostic::new(
                        Code::ImportMissing,
                        format!("cannot read `{name}`: {error}"),
                        import.path_span.clone(),
                        "imported here",
                    )
                    .with_help(
                        "an import's path is relative to the directory of the file that imports it",
                    ),
                ),
            }
        }
    }

    /// [`Code::ImportCycle`] for the files of `cycle`, the first of which the import at
    /// `span` (in the last) reads again.
    fn cycle(&self, cycle: &[usize], span: Span) -> Diagnostic {
        let names: Vec<&str> = cycle
            .iter()
            .chain(std::iter::once(&cycle[0]))
            .map(|&f| self.sources.files[f].name.as_str())
            .collect();
        Diagnostic::new(
            Code::ImportCycle,
            format!("`{}` imports itself", names[0]),
            span,
            "this import closes the cycle",
        )
        .with_help(format!(
            "the cycle is {}: move what the files share into a file that imports none of them",
            names.join(" → ")
        ))
    }
}

/// `path` with `.` and `a/..` taken out, so that two spellings of one file are one key.
pub fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;
    use std::path::{Path, PathBuf};

    use super::{Reader, compile_file};
    use crate::Code;

    /// Files in memory, counting how often each is read.
    #[derive(Default)]
    struct Memory {
        files: HashMap<PathBuf, String>,
        reads: Vec<PathBuf>,
    }

    impl Memory {
        fn with(files: &[(&str, &str)]) -> Self {
            Memory {
                files: files
                    .iter()
                    .map(|(path, text)| (PathBuf::from(path), (*text).to_owned()))
                    .collect(),
                reads: Vec::new(),
            }
        }
    }

    impl Reader for Memory {
        fn read(&mut self, path: &Path) -> Result<String, String> {
            self.reads.push(path.to_owned());
            self.files
                .get(path)
                .cloned()
                .ok_or_else(|| "No such file or directory".to_owned())
        }
    }

    const LEAVES: &str = "leaves Robot { action navigate(goal: u8) condition at(goal: u8) }";

    #[test]
    fn imported_trees_and_leaves_are_usable_and_each_file_is_read_once() {
        let mut memory = Memory::with(&[
            ("trees/leaves.bt", LEAVES),
            (
                "trees/nav/go.bt",
                "import \"../leaves.bt\" tree GoTo(p: u8) { fallback { at(p) navigate(p) } }",
            ),
        ]);
        let root =
            "import \"leaves.bt\" import \"nav/go.bt\"\ntree Main { sequence { GoTo(1) GoTo(2) } }";
        let (compilation, sources) = compile_file(
            "trees/main.bt",
            Path::new("trees/main.bt"),
            root,
            &mut memory,
        );
        assert!(!compilation.has_errors(), "{:?}", compilation.diagnostics);
        let program = compilation.program.expect("compiles");
        assert!(program.tree("GoTo").is_some() && program.tree("Main").is_some());
        assert_eq!(
            memory.reads,
            [
                PathBuf::from("trees/leaves.bt"),
                PathBuf::from("trees/nav/go.bt")
            ]
        );
        let names: Vec<&str> = sources.files.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            ["trees/main.bt", "trees/leaves.bt", "trees/nav/go.bt"]
        );
    }

    #[test]
    fn a_diagnostic_points_into_the_file_at_fault() {
        let mut memory = Memory::with(&[
            ("leaves.bt", LEAVES),
            ("go.bt", "tree GoTo(p: u8) {\n    navigte(p)\n}"),
        ]);
        let root = "import \"leaves.bt\"\nimport \"go.bt\"\ntree Main { GoTo(1) }";
        let (compilation, sources) =
            compile_file("main.bt", Path::new("main.bt"), root, &mut memory);
        let [diagnostic] = compilation.diagnostics.as_slice() else {
            panic!("{:?}", compilation.diagnostics)
        };
        assert_eq!(diagnostic.code, Code::UnknownName);
        let (file, local) = sources.localize(diagnostic);
        assert_eq!(sources.files[file].name, "go.bt");
        let text = sources.file_text(file);
        assert_eq!(&text[local.span()], "navigte");
        assert_eq!(sources.line_col(diagnostic.span().start), (2, 5));
        // The root file's import stands for it, where only the root can be pointed at.
        let at = sources.root_span(&diagnostic.span());
        assert_eq!(&root[at], "\"go.bt\"");
    }

    #[test]
    fn missing_and_cyclic_imports_are_errors_at_the_import() {
        let mut memory = Memory::with(&[
            ("a.bt", "import \"b.bt\" tree A { B }"),
            ("b.bt", "import \"./a.bt\" tree B { x }"),
        ]);
        let root = "import \"a.bt\" import \"gone.bt\" import \"main.bt\" leaves L { action x } tree Main { A }";
        let (compilation, sources) =
            compile_file("main.bt", Path::new("main.bt"), root, &mut memory);
        let codes: Vec<Code> = compilation.diagnostics.iter().map(|d| d.code).collect();
        // `main.bt` importing itself is the cycle main → main; `b.bt` importing `a.bt`
        // closes a → b → a.
        assert_eq!(
            codes,
            [Code::ImportMissing, Code::ImportCycle, Code::ImportCycle],
            "{:?}",
            compilation.diagnostics
        );
        assert!(
            compilation.diagnostics[1]
                .help
                .as_deref()
                .unwrap_or("")
                .contains("main.bt → main.bt")
        );
        let cycle = &compilation.diagnostics[2];
        let (file, local) = sources.localize(cycle);
        assert_eq!(sources.files[file].name, "b.bt");
        assert_eq!(&sources.file_text(file)[local.span()], "\"./a.bt\"");
        assert!(
            cycle
                .help
                .as_deref()
                .unwrap_or("")
                .contains("a.bt → b.bt → a.bt")
        );
    }

    #[test]
    fn two_leaves_blocks_across_imports_are_an_error_with_both_places() {
        let mut memory = Memory::with(&[("leaves.bt", LEAVES)]);
        let root = "import \"leaves.bt\"\nleaves Other { action x }\ntree Main { x }";
        let (compilation, sources) =
            compile_file("main.bt", Path::new("main.bt"), root, &mut memory);
        let second = compilation
            .diagnostics
            .iter()
            .find(|d| d.code == Code::SecondLeavesBlock)
            .expect("E0105");
        let (file, local) = sources.localize(second);
        assert_eq!(sources.files[file].name, "main.bt");
        assert_eq!(local.labels.len(), 1);
        assert!(
            local
                .help
                .as_deref()
                .unwrap_or("")
                .contains("leaves.bt:1:1"),
            "{local:?}"
        );
    }

    #[test]
    fn only_regular_files_are_read() {
        let dir = std::env::temp_dir();
        let (compilation, _) = compile_file(
            "main.bt",
            &dir.join("main.bt"),
            "import \"/dev/null\" import \".\" import \"no-such-file.bt\" tree A { a }",
            &mut super::FileSystem,
        );
        let messages: Vec<&str> = compilation
            .diagnostics
            .iter()
            .filter(|d| d.code == Code::ImportMissing)
            .map(|d| d.message.as_str())
            .collect();
        assert_eq!(messages.len(), 3, "{messages:?}");
        assert!(messages[0].ends_with("not a regular file"), "{messages:?}");
        assert!(messages[1].ends_with("not a regular file"), "{messages:?}");
        assert!(
            messages[2].ends_with("No such file or directory"),
            "{messages:?}"
        );
    }

    #[test]
    fn a_source_given_as_text_cannot_import() {
        let compilation = crate::compile("import \"x.bt\" tree A { a }");
        assert_eq!(compilation.diagnostics[0].code, Code::ImportMissing);
    }
}
