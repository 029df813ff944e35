//! What the commands share: reading and compiling sources, printing diagnostics in the
//! right colours, and exit codes.
//!
//! Exit codes are the same for every command: [`OK`], [`FOUND`] when the input has
//! errors (their diagnostics printed) or, for `fmt --check`, files would change, and
//! [`TROUBLE`] for everything else that stops a command: bad usage, a file that cannot
//! be read or written, a tree that does not exist, a script that does not fit.

use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bt_dsl::report::{self, Style};
use bt_dsl::sources::{FileSystem, MAX_FILE_BYTES, Sources};
use bt_dsl::{Compilation, Diagnostic};

/// Nothing is wrong.
pub const OK: u8 = 0;
/// The input has errors (or warnings, with `check --deny-warnings`), or `fmt --check`
/// found files that would change.
pub const FOUND: u8 = 1;
/// Bad usage, a file that cannot be read or written, a tree that does not exist, a
/// script that does not fit.
pub const TROUBLE: u8 = 2;

/// The exit code for `code`.
pub fn exit(code: u8) -> ExitCode {
    ExitCode::from(code)
}

/// One source to compile.
pub struct Source {
    /// The name in reports: the path as given, or `<stdin>`.
    pub name: String,
    /// The text.
    pub text: String,
}

/// Reads `path`, or standard input for `-`. The error is one line that names the file.
pub fn read(path: &Path) -> Result<Source, String> {
    read_up_to(path, u64::MAX)
}

/// Reads `path` as [`read`] does, refusing a file of more than `limit` bytes: from its
/// size, before it is read (standard input, whose size is not known, once that much has
/// been read).
fn read_up_to(path: &Path, limit: u64) -> Result<Source, String> {
    let name = name(path);
    let cannot = |error: &std::io::Error| format!("btc: cannot read `{name}`: {}", describe(error));
    let too_large = |bytes: Option<u64>| {
        let size = bytes.map_or(String::new(), |bytes| format!("it has {bytes} bytes, "));
        format!(
            "btc: cannot read `{name}`: {size}more than the {} MiB a file may have",
            limit >> 20
        )
    };
    let mut bytes = Vec::new();
    if is_stdin(path) {
        std::io::stdin()
            .take(limit.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(|error| cannot(&error))?;
        if bytes.len() as u64 > limit {
            return Err(too_large(None));
        }
    } else {
        let mut file = std::fs::File::open(path).map_err(|error| cannot(&error))?;
        if let Ok(metadata) = file.metadata()
            && metadata.is_file()
            && metadata.len() > limit
        {
            return Err(too_large(Some(metadata.len())));
        }
        file.read_to_end(&mut bytes)
            .map_err(|error| cannot(&error))?;
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source { name, text }),
        Err(error) => Err(format!(
            "btc: cannot read `{name}`: not UTF-8 text (invalid byte at offset {})",
            error.utf8_error().valid_up_to()
        )),
    }
}

/// Whether `path` is `-`, standard input (or output).
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// The name of `path` in reports: the path as given, or `<stdin>` for `-`.
pub fn name(path: &Path) -> String {
    if is_stdin(path) {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    }
}

/// `std::io::Error`'s message without the `(os error 2)` tail.
pub fn describe(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(at) => text[..at].to_owned(),
        None => text,
    }
}

/// A source read and compiled, whether or not it has errors.
pub struct Loaded {
    /// The source.
    pub source: Source,
    /// The source and the files it imports; the compilation's spans are offsets into
    /// their text.
    pub sources: Sources,
    /// What compiling it gave.
    pub compilation: Compilation,
    /// Its diagnostics in source order, each with the file it is about and offsets into
    /// that file. The diagnostics of one file share its text: a copy per diagnostic
    /// made 20,000 warnings on a 400 KB file copy 8 GB.
    pub reports: Vec<(Diagnostic, std::rc::Rc<Source>)>,
}

/// A source read and compiled without errors.
pub struct Compiled {
    /// The source, with the text of the files it imports after its own: the text the
    /// program's spans are offsets into.
    pub source: Source,
    /// The source and the files it imports.
    pub sources: Sources,
    /// The checked program.
    pub program: bt_dsl::ir::Program,
}

/// Why [`open`], [`load_with`] or [`compile`] gave nothing back; what went wrong has been printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The file could not be read.
    Unreadable,
    /// A Rust file holds no `bt!` call, or several, where a command needs one.
    Ambiguous,
    /// The source has this many errors.
    Errors(usize),
}

impl Failure {
    /// The exit code: [`TROUBLE`] for an unreadable file, [`FOUND`] for errors.
    pub fn code(self) -> u8 {
        match self {
            Failure::Unreadable | Failure::Ambiguous => TROUBLE,
            Failure::Errors(_) => FOUND,
        }
    }
}

impl From<Failure> for ExitCode {
    fn from(failure: Failure) -> ExitCode {
        exit(failure.code())
    }
}

/// Reads `path` as [`read`] does; a file that cannot be read gets its one-line message
/// on stderr and [`Failure::Unreadable`].
pub fn open(path: &Path) -> Result<Source, Failure> {
    read(path).map_err(|message| {
        Sink::stderr().line(&message);
        Failure::Unreadable
    })
}

/// Opens a source as [`open`] does, one of at most [`MAX_FILE_BYTES`], as an import is
/// (scripts and traces, which a long run makes large, have no limit).
fn open_source(path: &Path) -> Result<Source, Failure> {
    read_up_to(path, MAX_FILE_BYTES).map_err(|message| {
        Sink::stderr().line(&message);
        Failure::Unreadable
    })
}

/// One source in the language that a path given to a command holds: a `.bt` file, or in
/// a Rust file the body of a `bt!` call, or the file a `bt_file!` call names.
pub struct Unit {
    /// The name in reports.
    pub name: String,
    /// The path that imports are relative to.
    pub path: PathBuf,
    /// The text to compile: for a `bt!` call, the Rust file with everything but the
    /// call's body blanked, so that offsets, lines and columns are the Rust file's.
    pub text: String,
    /// The text that reports show: the Rust file itself for a `bt!` call.
    pub shown: String,
    /// For a `bt!` call, the line of the call in the Rust file.
    pub line: Option<usize>,
}

/// Whether `path` names a Rust file, whose `bt!` and `bt_file!` calls commands work on.
pub fn is_rust(path: &Path) -> bool {
    path.extension().is_some_and(|ext| ext == "rs")
}

/// The sources a path holds, and how many of them could not be read.
pub struct Units {
    /// The sources read.
    pub units: Vec<Unit>,
    /// The `bt_file!` calls of a Rust file whose file could not be read, each reported on
    /// stderr: the other calls are still read, and the command ends with [`TROUBLE`].
    pub unreadable: usize,
}

/// The sources `path` holds (see [`Unit`]), read as [`open`] reads: a `.rs` file gives
/// one per `bt!` call and one per `bt_file!` call, whose path is relative to the
/// directory of the nearest `Cargo.toml` above the file, as the macro's is.
pub fn units(path: &Path) -> Result<Units, Failure> {
    let source = open_source(path)?;
    if !is_rust(path) {
        return Ok(Units {
            units: vec![Unit {
                name: source.name,
                path: path.to_owned(),
                shown: source.text.clone(),
                text: source.text,
                line: None,
            }],
            unreadable: 0,
        });
    }
    let manifest_dir = path
        .ancestors()
        .skip(1)
        .find(|dir| dir.join("Cargo.toml").is_file())
        .or_else(|| path.parent())
        .unwrap_or(Path::new(""))
        .to_owned();
    let mut units = Vec::new();
    let mut unreadable = 0;
    for call in bt_dsl::rust_file::calls(&source.text) {
        let (line, column) = bt_dsl::report::line_col(&source.text, call.path.start);
        match call.kind {
            bt_dsl::rust_file::Macro::Inline => units.push(Unit {
                name: source.name.clone(),
                path: manifest_dir.join("bt!"),
                text: bt_dsl::rust_file::masked(&source.text, call.body.clone()),
                shown: source.text.clone(),
                line: Some(line),
            }),
            bt_dsl::rust_file::Macro::File => {
                let Some(relative) = call.file_path(&source.text) else {
                    Sink::stderr().line(&format!(
                        "btc: `{}`:{line}:{column}: cannot read the path in this `bt_file!` \
                         (a string literal without escapes)",
                        source.name
                    ));
                    unreadable += 1;
                    continue;
                };
                let file = manifest_dir.join(relative);
                let Ok(read) = open_source(&file).inspect_err(|_| {
                    // Which call names it, since the path is not the one given.
                    Sink::stderr().line(&format!(
                        "btc: `{}`:{line}:{column}: the file of this `bt_file!` call, \
                         relative to `{}` (the directory of the nearest `Cargo.toml`)",
                        source.name,
                        match manifest_dir.as_os_str().is_empty() {
                            true => Path::new("."),
                            false => manifest_dir.as_path(),
                        }
                        .display()
                    ));
                }) else {
                    unreadable += 1;
                    continue;
                };
                units.push(Unit {
                    name: read.name,
                    path: file,
                    shown: read.text.clone(),
                    text: read.text,
                    line: None,
                });
            }
        }
    }
    Ok(Units { units, unreadable })
}

/// Reads `path` (or standard input for `-`) as [`units`] does and compiles each source
/// with the files it imports; with them, how many `bt_file!` files could not be read.
/// With `tree` a use of a tree with its arguments (`--tree 'GoTo(Place::ShelfA)'`), each source is compiled with that use
/// added ([`bt_dsl::select::compile_with_use`]).
pub fn load_with(path: &Path, tree: Option<&str>) -> Result<(Vec<Loaded>, usize), Failure> {
    load_as(path, tree, false)
}

/// [`load_with`] without a use, each compilation with the proof that no variable is read before it is
/// written ([`bt_dsl::with_data_proofs`]): what `btc check` reports.
pub fn load_proved(path: &Path) -> Result<(Vec<Loaded>, usize), Failure> {
    load_as(path, None, true)
}

fn load_as(path: &Path, tree: Option<&str>, prove: bool) -> Result<(Vec<Loaded>, usize), Failure> {
    let mut loaded = Vec::new();
    let Units { units, unreadable } = units(path)?;
    let use_text = tree.filter(|tree| bt_dsl::select::is_use(tree));
    for unit in units {
        let (compilation, sources) = match use_text {
            Some(text) => bt_dsl::select::compile_with_use(
                &unit.name,
                &unit.path,
                &unit.text,
                &mut FileSystem,
                text,
            ),
            None => {
                bt_dsl::sources::compile_file(&unit.name, &unit.path, &unit.text, &mut FileSystem)
            }
        };
        let compilation = match prove {
            true => bt_dsl::with_data_proofs(compilation),
            false => compilation,
        };
        // One shared copy of each file's text, however many diagnostics point into it.
        let mut texts: std::collections::HashMap<usize, std::rc::Rc<Source>> =
            std::collections::HashMap::new();
        let reports = compilation
            .diagnostics
            .iter()
            .map(|diagnostic| {
                let (file, local) = sources.localize(diagnostic);
                let source = texts
                    .entry(file)
                    .or_insert_with(|| std::rc::Rc::new(file_source(&sources, file, &unit.shown)));
                (local, std::rc::Rc::clone(source))
            })
            .collect();
        // The text the program's spans are offsets into, with the file shown first.
        let text = format!("{}{}", unit.shown, &sources.text[unit.text.len()..]);
        loaded.push(Loaded {
            source: Source {
                name: unit.name,
                text,
            },
            sources,
            compilation,
            reports,
        });
    }
    Ok((loaded, unreadable))
}

/// File `file` of `sources` as reports show it: its name and text (`shown` for the root).
fn file_source(sources: &Sources, file: usize, shown: &str) -> Source {
    let text = match file {
        0 => shown.to_owned(),
        _ => sources.file_text(file).to_owned(),
    };
    let name = sources.files[file].name.clone();
    Source { name, text }
}

impl Compiled {
    /// Prints `diagnostics` of the program (about its trees, with offsets into
    /// [`Compiled::source`]'s text) on stderr in `style`, each in the file it points
    /// into, as [`compile`] prints those of compiling it.
    pub fn print_diagnostics(&self, diagnostics: &[Diagnostic], style: Style) {
        let shown = &self.source.text[..self.sources.files[0].range.end];
        let mut texts = std::collections::HashMap::new();
        let localized: Vec<(Diagnostic, usize)> = diagnostics
            .iter()
            .map(|diagnostic| {
                let (file, local) = self.sources.localize(diagnostic);
                texts
                    .entry(file)
                    .or_insert_with(|| file_source(&self.sources, file, shown));
                (local, file)
            })
            .collect();
        let mut err = Sink::stderr();
        let mut reporters = Reporters::default();
        for (local, file) in &localized {
            err.text(&reporters.human(local, &texts[file], style));
        }
    }
}

/// Reads and compiles `path` as [`load_with`] does, printing every diagnostic on stderr in
/// `style`; the checked program, or [`Failure::Errors`] when the source has errors.
pub fn compile(path: &Path, style: Style) -> Result<Compiled, Failure> {
    compile_tree(path, style, None)
}

/// Compiles `path` as [`compile`] does: its only source, or of the sources of a Rust
/// file the one that defines `tree` ([`Failure::Ambiguous`] when there are several, or
/// none).
pub fn compile_tree(path: &Path, style: Style, tree: Option<&str>) -> Result<Compiled, Failure> {
    let mut err = Sink::stderr();
    let (loaded, unreadable) = load_with(path, tree)?;
    let tree = tree.map(bt_dsl::select::requested_name);
    // Without a tree named, any of the calls may be the one meant, the unreadable too.
    if unreadable > 0 && tree.is_none() {
        return Err(Failure::Unreadable);
    }
    let defines = |loaded: &Loaded| {
        tree.is_none_or(|tree| {
            let tree_named = |t: &bt_dsl::ir::Tree| t.name.name == tree;
            match &loaded.compilation.program {
                Some(program) => program.trees.iter().any(tree_named),
                // A source with errors: whether it seems to declare the tree (in its
                // files, not in the use given to `--tree`).
                None => loaded
                    .sources
                    .files
                    .iter()
                    .enumerate()
                    .filter(|(_, file)| file.name != bt_dsl::select::USE_FILE)
                    .any(|(index, _)| loaded.sources.file_text(index).contains(tree)),
            }
        })
    };
    // With one source, the command itself says when it has no such tree.
    let mut candidates: Vec<Loaded> = match loaded.len() {
        1 if unreadable == 0 => loaded,
        _ => loaded.into_iter().filter(defines).collect(),
    };
    if candidates.len() != 1 {
        let file = name(path);
        err.line(&match (candidates.len(), tree) {
            (0, Some(tree)) => {
                format!("btc: no `bt!` or `bt_file!` call in `{file}` defines the tree `{tree}`")
            }
            (0, None) => format!("btc: `{file}` has no `bt!` or `bt_file!` call"),
            (n, _) => format!(
                "btc: `{file}` has {n} `bt!` or `bt_file!` calls: choose one with --tree NAME"
            ),
        });
        return Err(Failure::Ambiguous);
    }
    let mut reporters = Reporters::default();
    for (diagnostic, source) in &candidates[0].reports {
        err.text(&reporters.human(diagnostic, source, style));
    }
    let Loaded {
        source,
        sources,
        compilation,
        ..
    } = candidates.remove(0);
    match compilation.program {
        Some(program) => Ok(Compiled {
            source,
            sources,
            program,
        }),
        None => Err(Failure::Errors(
            compilation
                .diagnostics
                .iter()
                .filter(|diagnostic| diagnostic.is_error())
                .count(),
        )),
    }
}

/// Writes a command's `output` on stdout and gives [`OK`] ([`TROUBLE`] when it cannot be
/// written); or, when there is none, its error on stderr and [`TROUBLE`] (as for a tree
/// that does not exist).
pub fn finish(output: Result<String, impl std::fmt::Display>) -> ExitCode {
    match output {
        Ok(text) => {
            let mut out = Sink::stdout();
            out.text(&text);
            out.close(OK)
        }
        Err(error) => {
            Sink::stderr().line(&format!("error: {error}"));
            exit(TROUBLE)
        }
    }
}

/// Prints `diagnostics` of `source` on stderr in `style`, as [`compile`] does; for those
/// of a compiled program, whose source may have imports, [`Compiled::print_diagnostics`].
pub fn print_diagnostics(diagnostics: &[Diagnostic], source: &Source, style: Style) {
    let mut err = Sink::stderr();
    let reporter = report::Reporter::new(&source.name, &source.text);
    for diagnostic in diagnostics {
        err.text(&ended(reporter.render(diagnostic, style)));
    }
}

/// A graphical report ending in a blank line, so that reports stand apart.
fn ended(mut text: String) -> String {
    while text.ends_with('\n') {
        text.pop();
    }
    text.push_str("\n\n");
    text
}

/// The reporter of the source of the diagnostics being printed, made again only when
/// the source changes: indexing a source per diagnostic made a long list of them
/// quadratic in the source's size.
#[derive(Default)]
pub struct Reporters<'a> {
    last: Option<(&'a Source, report::Reporter<'a>)>,
}

impl<'a> Reporters<'a> {
    /// The reporter of `source`.
    pub fn of(&mut self, source: &'a Source) -> &report::Reporter<'a> {
        if !self
            .last
            .as_ref()
            .is_some_and(|(last, _)| std::ptr::eq(*last, source))
        {
            self.last = Some((source, report::Reporter::new(&source.name, &source.text)));
        }
        &self.last.as_ref().expect("just set").1
    }

    /// One graphical report of a diagnostic of `source`, ending in a blank line.
    pub fn human(&mut self, diagnostic: &Diagnostic, source: &'a Source, style: Style) -> String {
        ended(self.of(source).render(diagnostic, style))
    }
}

/// The `--color` option of every command that prints diagnostics.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct Color {
    /// When to colour diagnostics.
    #[arg(
        long = "color",
        value_enum,
        default_value_t = ColorChoice::Auto,
        value_name = "WHEN"
    )]
    pub when: ColorChoice,
}

impl Color {
    /// The style of reports written to stderr.
    pub fn style(self) -> Style {
        self.when.style()
    }
}

/// When to colour reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    /// Colour when stderr is a terminal and `NO_COLOR` is unset or empty.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

impl ColorChoice {
    /// The style of reports written to stderr.
    pub fn style(self) -> Style {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|value| !value.is_empty());
        match self {
            ColorChoice::Always => Style::Color,
            ColorChoice::Never => Style::Plain,
            ColorChoice::Auto if !no_color && std::io::stderr().is_terminal() => Style::Color,
            ColorChoice::Auto => Style::Plain,
        }
    }
}

/// `n` and the noun, plural when `n` is not 1.
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// A writer that stops writing after the first failure (a full disk, a closed pipe as
/// in `btc check --format json | head -1`) instead of panicking as `println!` would, and
/// keeps that failure for [`Sink::close`].
pub struct Sink<W: Write> {
    writer: W,
    failure: Option<std::io::Error>,
}

impl Sink<std::io::Stderr> {
    /// A sink for standard error, whose failures nobody can be told about.
    pub fn stderr() -> Self {
        Sink::new(std::io::stderr())
    }
}

impl Sink<std::io::Stdout> {
    /// A sink for standard output: the one path a command's results take.
    pub fn stdout() -> Self {
        Sink::new(std::io::stdout())
    }

    /// The exit code `code`, unless a write failed: then the failure, in one line on
    /// stderr, and [`TROUBLE`], since the output is lost.
    pub fn close(self, code: u8) -> ExitCode {
        match self.failure {
            None => exit(code),
            Some(error) => {
                Sink::stderr().line(&format!(
                    "btc: cannot write `<stdout>`: {}",
                    describe(&error)
                ));
                exit(TROUBLE)
            }
        }
    }
}

impl<W: Write> Sink<W> {
    /// Wraps `writer`.
    pub fn new(writer: W) -> Self {
        Sink {
            writer,
            failure: None,
        }
    }

    /// Writes `text` as it is.
    pub fn text(&mut self, text: &str) {
        if self.failure.is_none() {
            self.failure = self
                .writer
                .write_all(text.as_bytes())
                .and_then(|()| self.writer.flush())
                .err();
        }
    }

    /// Writes `text` and a newline.
    pub fn line(&mut self, text: &str) {
        self.text(&format!("{text}\n"))
    }

    /// Whether a write has failed, so that writing more is pointless.
    pub fn failed(&self) -> bool {
        self.failure.is_some()
    }
}
