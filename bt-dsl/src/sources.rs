//! A source and the files it imports: reading each once, and knowing which file every
//! byte offset belongs to.
//!
//! `import "nav.bt"` makes the trees (and the leaves block) of `nav.bt` usable as if
//! written in the importing file. The files are kept one after the other in one text,
//! [`Sources::text`], so that every span of the program is a plain offset into it, as
//! for a single file; [`Sources::localize`] turns a diagnostic back into one about the
//! file at fault, with offsets into that file, for the renderers of [`crate::report`].

use std::collections::HashMap;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

use crate::ast::{File, Import, Item, Span};
use crate::diagnostic::{Code, Diagnostic, Label};
use crate::{Compilation, MAX_DEPTH};

/// The most bytes a file read through [`FileSystem`] may have: 16 MiB, some hundred
/// times the largest tree written by hand, and little enough to read at once. A larger
/// import is [`Code::ImportMissing`], told from its size before a byte of it is read.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// How imported files are read.
pub trait Reader {
    /// The text of the file at `path`.
    ///
    /// # Errors
    /// Why it cannot be read, in words (`No such file or directory`).
    fn read(&mut self, path: &Path) -> Result<String, String>;

    /// What tells the file at `path` from every other: two paths with one key are one
    /// file, read once. By default the path [`normalize`]d.
    fn key(&mut self, path: &Path) -> PathBuf {
        normalize(path)
    }
}

/// Reads imported files from the file system: regular files of at most
/// [`MAX_FILE_BYTES`], one file however its path is spelled.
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
        let metadata = std::fs::metadata(path).map_err(words)?;
        if !metadata.is_file() {
            return Err("not a regular file".to_owned());
        }
        let too_large = |bytes: u64| {
            format!(
                "it has {bytes} bytes, more than the {} MiB a file may have",
                MAX_FILE_BYTES >> 20
            )
        };
        if metadata.len() > MAX_FILE_BYTES {
            return Err(too_large(metadata.len()));
        }
        // A file that grows after its size was read still stops at the limit.
        let mut text = String::new();
        std::fs::File::open(path)
            .map_err(words)?
            .take(MAX_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(words)?;
        match text.len() as u64 > MAX_FILE_BYTES {
            true => Err(too_large(text.len() as u64)),
            false => Ok(text),
        }
    }

    /// The canonical path (links resolved, absolute), so that `leaves.bt`,
    /// `/abs/dir/leaves.bt` and a link to it are one file; the path [`normalize`]d when
    /// it has none (it does not exist: reading it says so).
    fn key(&mut self, path: &Path) -> PathBuf {
        std::fs::canonicalize(path).unwrap_or_else(|_| normalize(path))
    }
}

/// Files in memory, by path: texts not saved yet, or files made up by a test.
impl Reader for HashMap<PathBuf, String> {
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
    let loaded = load(name, path, text, reader);
    let program = loaded.is_program();
    let Loaded {
        sources,
        file,
        diagnostics,
        ..
    } = loaded;
    (compile_loaded(&file, diagnostics, program), sources)
}

/// Resolves and checks `file`, keeping the warnings about unused leaves only for a
/// whole `program` (see [`Loaded::is_program`]).
fn compile_loaded(file: &File, diagnostics: Vec<Diagnostic>, program: bool) -> Compilation {
    let mut compilation = crate::compile_parsed(file, diagnostics);
    if !program {
        compilation
            .diagnostics
            .retain(|diagnostic| diagnostic.code != Code::UnusedLeaf);
    }
    compilation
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
        compile_loaded(&self.file, self.diagnostics.clone(), self.is_program())
    }

    /// Whether the root file is a whole program, whose leaves no tree uses are worth a
    /// warning ([`Code::UnusedLeaf`]): it has a tree, and it either declares the leaves
    /// block itself or has a `pub` tree, an entry point. A file of leaves alone, or a
    /// part of a program that imports the leaves, cannot know which leaves the files
    /// that import it use.
    pub fn is_program(&self) -> bool {
        let in_root = |span: &Span| self.sources.file_at(span.start) == 0;
        let (mut trees, mut entry, mut own_leaves) = (false, false, false);
        for item in &self.file.items {
            match item {
                Item::Tree(tree) => {
                    trees = true;
                    entry |= tree.vis.is_some() && in_root(&tree.span);
                }
                Item::Leaves(leaves) => own_leaves |= in_root(&leaves.span),
                _ => {}
            }
        }
        trees && (entry || own_leaves)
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
    let root_key = reader.key(path);
    let mut loader = Loader {
        sources: Sources::new(name, path, text),
        keys: HashMap::from([(root_key, 0)]),
        reading: vec![true],
        reader,
        file: File::default(),
        imports: Vec::new(),
        diagnostics: Vec::new(),
    };
    loader.run();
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
    /// The index of each file read, by its [`Reader::key`]: a file is read once.
    keys: HashMap<PathBuf, usize>,
    /// By index, whether the file is being read: its imports are not all read yet, so
    /// an import of it closes a cycle.
    reading: Vec<bool>,
    reader: &'r mut dyn Reader,
    /// The items of every file, each import replaced by the items of the file it reads.
    file: File,
    imports: Vec<ImportLink>,
    diagnostics: Vec<Diagnostic>,
}

/// A file being read: its index, and the items after the import being read.
struct Frame {
    file: usize,
    items: std::vec::IntoIter<Item>,
}

impl Loader<'_> {
    /// Reads the root and every file it imports, each import's items in its place.
    ///
    /// The files being read are a stack on the heap, not the call stack: a chain of
    /// thousands of files, each importing the next, would overflow the call stack (and
    /// the parser, then short of stack, would take every file for too deep).
    fn run(&mut self) {
        let mut stack = vec![self.parse(0)];
        while let Some(frame) = stack.last_mut() {
            let Some(item) = frame.items.next() else {
                self.reading[frame.file] = false;
                stack.pop();
                continue;
            };
            let index = frame.file;
            match item {
                Item::Import(import) => {
                    if let Some(file) = self.import(index, import, &stack) {
                        stack.push(self.parse(file));
                    }
                }
                item => self.file.items.push(item),
            }
        }
    }

    /// Parses file `index`, keeping its syntax errors, for [`Loader::run`] to go through.
    fn parse(&mut self, index: usize) -> Frame {
        let range = self.sources.files[index].range.clone();
        let (parsed, diagnostics) = crate::parse::parse_range(&self.sources.text, range, MAX_DEPTH);
        self.diagnostics.extend(diagnostics);
        self.file.unparsed_names.extend(parsed.unparsed_names);
        Frame {
            file: index,
            items: parsed.items.into_iter(),
        }
    }

    /// Links `import`, an item of file `index`, to the file it reads; the index of that
    /// file when it is read now for the first time (so its items come next).
    fn import(&mut self, index: usize, import: Import, stack: &[Frame]) -> Option<usize> {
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
            return None;
        };
        let dir = self.sources.files[index]
            .path
            .parent()
            .unwrap_or(Path::new(""));
        let path = dir.join(relative);
        let key = self.reader.key(&path);
        if let Some(&read) = self.keys.get(&key) {
            self.imports[link].file = Some(read);
            if self.reading[read] {
                let at = stack.iter().position(|frame| frame.file == read);
                let cycle: Vec<usize> = stack[at.unwrap_or(0)..]
                    .iter()
                    .map(|frame| frame.file)
                    .collect();
                self.diagnostics
                    .push(self.cycle(&cycle, import.path_span.clone()));
            }
            return None;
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
                self.keys.insert(key, file);
                self.reading.push(true);
                self.imports[link].file = Some(file);
                Some(file)
            }
            Err(error) => {
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::ImportMissing,
                        format!("cannot read `{name}`: {error}"),
                        import.path_span.clone(),
                        "imported here",
                    )
                    .with_help(
                        "an import's path is relative to the directory of the file that imports it",
                    ),
                );
                None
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
    use std::path::{Component, Path, PathBuf};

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
    fn only_a_whole_program_warns_about_unused_leaves() {
        let files = [
            (
                "leaves.bt",
                "leaves L {\n    action a\n    action b\n    action unused\n}",
            ),
            ("part.bt", "import \"leaves.bt\"\ntree Part { a }"),
            (
                "main.bt",
                "import \"part.bt\"\npub tree Main { sequence { Part b } }",
            ),
            (
                "private.bt",
                "import \"part.bt\"\ntree Main { sequence { Part b } }",
            ),
            (
                "alone.bt",
                "leaves L { action a action unused } tree A { a }",
            ),
        ];
        let unused = |root: &str| {
            let mut memory = Memory::with(&files);
            let text = files.iter().find(|(name, _)| *name == root).unwrap().1;
            let (compilation, sources) = compile_file(root, Path::new(root), text, &mut memory);
            let warned: Vec<String> = compilation
                .diagnostics
                .iter()
                .filter(|d| d.code == Code::UnusedLeaf)
                .map(|d| {
                    let (file, local) = sources.localize(d);
                    format!(
                        "{}: {}",
                        sources.files[file].name,
                        &sources.file_text(file)[local.span()]
                    )
                })
                .collect();
            warned
        };
        // Parts of a program: the files that import them may use every leaf.
        assert_eq!(unused("leaves.bt"), Vec::<String>::new());
        assert_eq!(unused("part.bt"), Vec::<String>::new());
        assert_eq!(unused("private.bt"), Vec::<String>::new());
        // Programs: one with an entry point, one that declares its own leaves.
        assert_eq!(unused("main.bt"), ["leaves.bt: unused"]);
        assert_eq!(unused("alone.bt"), ["alone.bt: unused"]);
    }

    /// A fresh directory for one test's files.
    fn scratch(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bt-sources-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        dir
    }

    #[test]
    fn one_file_is_read_once_however_its_path_is_spelled() {
        let dir = scratch("spellings");
        std::fs::write(dir.join("leaves.bt"), LEAVES).unwrap();
        std::os::unix::fs::symlink(dir.join("leaves.bt"), dir.join("link.bt")).unwrap();
        let root = format!(
            "import \"leaves.bt\" import \"{}\" import \"link.bt\"\ntree Main {{ navigate(1) }}",
            dir.join("leaves.bt").display()
        );
        // The root by an absolute path, and by one relative to the working directory
        // (the directory's path from `/`, so the test needs no change of directory).
        let relative = dir.strip_prefix("/").unwrap().join("main.bt");
        let from_root: PathBuf = std::iter::repeat_n(Component::ParentDir, 64)
            .map(|c| c.as_os_str().to_owned())
            .collect::<PathBuf>()
            .join(&relative);
        let cwd_depth = std::env::current_dir().unwrap().components().count();
        assert!(
            cwd_depth < 64,
            "the working directory is too deep for this test"
        );
        for main in [dir.join("main.bt"), from_root] {
            let (compilation, sources) =
                compile_file("main.bt", &main, &root, &mut super::FileSystem);
            assert!(
                compilation.diagnostics.iter().all(|d| !d.is_error()),
                "{main:?}: {:?}",
                compilation.diagnostics
            );
            assert_eq!(sources.files.len(), 2, "{main:?}: {:?}", sources.files);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_larger_than_the_limit_is_refused_before_it_is_read() {
        let dir = scratch("large");
        // Sparse: the size of a huge file without its bytes on the disk.
        let huge = std::fs::File::create(dir.join("huge.bt")).unwrap();
        huge.set_len(4 << 30).unwrap();
        let just_over = std::fs::File::create(dir.join("just_over.bt")).unwrap();
        just_over.set_len(super::MAX_FILE_BYTES + 1).unwrap();
        let root =
            "import \"huge.bt\"\nimport \"just_over.bt\"\nleaves L { action a } tree A { a }";
        let (compilation, sources) = compile_file(
            "main.bt",
            &dir.join("main.bt"),
            root,
            &mut super::FileSystem,
        );
        let refused: Vec<&str> = compilation
            .diagnostics
            .iter()
            .filter(|d| d.code == Code::ImportMissing)
            .map(|d| &root[d.span()])
            .collect();
        assert_eq!(
            refused,
            ["\"huge.bt\"", "\"just_over.bt\""],
            "{:?}",
            compilation.diagnostics
        );
        assert!(
            compilation.diagnostics[0]
                .message
                .ends_with("it has 4294967296 bytes, more than the 16 MiB a file may have"),
            "{:?}",
            compilation.diagnostics[0]
        );
        assert_eq!(sources.files.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_chain_of_thousands_of_imports_is_read_without_running_out_of_stack() {
        // Each file imports the next; read recursively, this overflowed the stack well
        // before the end (a test thread has 2 MiB of it).
        const FILES: usize = 3000;
        let dir = scratch("chain");
        for i in 0..FILES {
            let text = match i + 1 < FILES {
                true => format!("import \"f{}.bt\"\ntree T{i} {{ a }}\n", i + 1),
                false => format!("leaves L {{ action a }}\ntree T{i} {{ a }}\n"),
            };
            std::fs::write(dir.join(format!("f{i}.bt")), text).unwrap();
        }
        let root = std::fs::read_to_string(dir.join("f0.bt")).unwrap();
        let (compilation, sources) =
            compile_file("f0.bt", &dir.join("f0.bt"), &root, &mut super::FileSystem);
        assert!(
            compilation.diagnostics.is_empty(),
            "{} diagnostics, the first {:?}",
            compilation.diagnostics.len(),
            compilation.diagnostics.first()
        );
        assert_eq!(sources.files.len(), FILES);
        let program = compilation.program.expect("compiles");
        assert_eq!(program.trees.len(), FILES);
        // Items in the order of a depth-first read, as before: each file's imports in place.
        assert_eq!(program.trees[0].name.name, format!("T{}", FILES - 1));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_source_given_as_text_cannot_import() {
        let compilation = crate::compile("import \"x.bt\" tree A { a }");
        assert_eq!(compilation.diagnostics[0].code, Code::ImportMissing);
    }
}
