//! Scripts: which statuses the leaves of a dry run return, read from JSON.

use std::borrow::Cow;
use std::fmt;
use std::time::Duration;

use serde::Deserializer;
use serde::de::{self, Deserialize, MapAccess, SeqAccess, Visitor};

use super::Status;
use super::uses::canonical;
use crate::report::LineIndex;

/// A script: for each leaf key, the statuses its uses return on their 1st, 2nd, ... tick.
///
/// Read from a JSON object such as
/// `{"object_close": ["F", "F", "S"], "grasp(Hand::Left)": ["R", "S"], "pick_object": "S"}`:
///
/// - A status is `S`, `F`, `R`, `success`, `failure` or `running`, in any case. A single
///   status may stand for a list of one.
/// - When a list runs out, its last status repeats. Halting a leaf does not move its list.
/// - A bare name (`grasp`) covers every use of that leaf; a name with arguments
///   (`grasp(Hand::Left)`) covers the uses written with exactly those arguments, and takes
///   precedence. Whitespace in keys is ignored outside string and character literals.
/// - `"*"` covers every use that no other key covers (`{"door_open": "F", "*": "S"}`).
/// - All the uses one key covers share one position in its list.
/// - The clock of the leaves block, when the tree has timing nodes, is given under its
///   name as a step (`"now": "100ms"`: tick k sees (k-1) x 100 ms) or a list of per-tick
///   times (`"now": ["0s", "0.5s", "3s"]`, the last repeating).
///
/// [`Script::parse`] checks what can be checked without a tree; [`super::ScriptedLeaves::new`]
/// checks the script against the tree it drives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Script {
    pub(super) entries: Vec<Entry>,
}

/// One key of a script and its statuses.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Entry {
    /// The key as written.
    pub(super) key: String,
    /// The key without whitespace outside literals and without an empty `()`.
    pub(super) canonical: String,
    /// The leaf name part of the key.
    pub(super) name: String,
    /// Line and column of the key.
    pub(super) at: Option<(usize, usize)>,
    /// The statuses, with the line and column of each.
    pub(super) statuses: Vec<(Status, Option<(usize, usize)>)>,
    /// The times, when every value is a duration: the entry of a clock.
    pub(super) times: Option<Times>,
}

/// The times a script gives a clock.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Times {
    /// `"now": "100ms"`: tick k sees (k-1) times this.
    Step(Duration),
    /// `"now": ["0s", "0.5s"]`: tick k sees item k, or the last one.
    List(Vec<Duration>),
}

impl Times {
    /// The time of tick `tick`, counted from 1.
    pub(super) fn at(&self, tick: usize) -> Duration {
        match self {
            Times::Step(step) => {
                step.saturating_mul(u32::try_from(tick.saturating_sub(1)).unwrap_or(u32::MAX))
            }
            Times::List(list) => list[tick.saturating_sub(1).min(list.len() - 1)],
        }
    }
}

/// The key whose statuses every leaf use without a key of its own returns.
pub(super) const DEFAULT_KEY: &str = "*";

impl Entry {
    /// Whether this is the default, `"*"`.
    pub(super) fn is_default(&self) -> bool {
        self.name == DEFAULT_KEY
    }

    /// Whether the key names one use (`grasp(Hand::Left)`) rather than a leaf.
    pub(super) fn has_args(&self) -> bool {
        self.canonical != self.name
    }
}

/// What is wrong with a script.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScriptErrorKind {
    /// The text is not JSON, or not an object of statuses and lists of statuses.
    Json,
    /// A key that is not a leaf name with optional arguments.
    BadKey,
    /// A key written twice (ignoring whitespace).
    DuplicateKey,
    /// A list with no status in it.
    EmptyList,
    /// A string that is not a status.
    UnknownStatus,
    /// `R` for a condition, which cannot be Running.
    RunningCondition,
    /// A leaf the tree uses with no key covering it.
    UncoveredLeaf,
    /// A key naming a leaf the tree does not use.
    UnknownLeaf,
    /// A key with arguments that match no use of the leaf in the tree.
    UnknownUse,
    /// A tree name that is not in the program.
    UnknownTree,
    /// A tree with timing nodes, and no key giving the clock's times.
    MissingClock,
    /// Times for a key that is not the clock, or statuses for the clock.
    BadClock,
    /// A time longer than a `Duration` holds: the script's E0141.
    TooLong,
}

/// One error in a script, with the line and column in the JSON text where it has one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptError {
    /// What kind of error.
    pub kind: ScriptErrorKind,
    /// The message, one line, without the position.
    pub message: String,
    /// The 1-based line and column (in characters) in the script.
    pub at: Option<(usize, usize)>,
}

impl ScriptError {
    pub(super) fn new(
        kind: ScriptErrorKind,
        message: impl Into<String>,
        at: Option<(usize, usize)>,
    ) -> Self {
        ScriptError {
            kind,
            message: message.into(),
            at,
        }
    }
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some((line, column)) => write!(f, "{line}:{column}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for ScriptError {}

impl Script {
    /// Reads a script from JSON text, reporting every error it can find without a tree.
    pub fn parse(json: &str) -> Result<Script, Vec<ScriptError>> {
        match Script::parse_all(json) {
            (Some(script), errors) if errors.is_empty() => Ok(script),
            (_, errors) => Err(errors),
        }
    }

    /// Reads what can be read of a script: the entries without errors, so that the
    /// tree can still check them, and every error found. `None` when the text is not a
    /// JSON object of statuses.
    pub(super) fn parse_all(json: &str) -> (Option<Script>, Vec<ScriptError>) {
        let mut deserializer = serde_json::Deserializer::from_str(json);
        let raw = deserializer
            .deserialize_map(RawVisitor)
            .and_then(|raw| deserializer.end().map(|()| raw))
            .map_err(|error| vec![json_error(&error)]);
        let raw = match raw {
            Ok(raw) => raw,
            Err(errors) => return (None, errors),
        };
        let mut errors = Vec::new();
        let mut entries: Vec<Entry> = Vec::new();
        // One index of the lines and one of the keys, so that reading stays linear in
        // the size of the script.
        let lines = LineIndex::new(json);
        let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        for (key, (statuses, is_list)) in raw {
            let at = position(json, &lines, &key);
            let Some((name, canonical)) = parse_key(&key) else {
                errors.push(ScriptError::new(
                    ScriptErrorKind::BadKey,
                    format!(
                        "`{key}` is not a leaf name, or a leaf name with arguments in parentheses"
                    ),
                    at,
                ));
                continue;
            };
            if let Some(first) = seen.get(&canonical).map(|&i| &entries[i]) {
                let first_at = first
                    .at
                    .map(|(l, c)| format!(" (first at {l}:{c})"))
                    .unwrap_or_default();
                errors.push(ScriptError::new(
                    ScriptErrorKind::DuplicateKey,
                    format!("`{key}` is given twice{first_at}"),
                    at,
                ));
                continue;
            }
            if statuses.is_empty() {
                errors.push(ScriptError::new(
                    ScriptErrorKind::EmptyList,
                    format!("`{key}` has no statuses: give at least one of S, F, R"),
                    at,
                ));
            }
            let mut too_long = false;
            let times: Option<Vec<Duration>> = statuses
                .iter()
                .map(|text| match crate::resolve::duration::parse_text(text) {
                    Ok(time) => Some(time),
                    Err(crate::resolve::duration::DurationError::TooLarge) => {
                        too_long = true;
                        errors.push(ScriptError::new(
                            ScriptErrorKind::TooLong,
                            format!(
                                "`{text}` is too long for a `Duration` (E0141): at most 18446744073709551615s"
                            ),
                            position(json, &lines, text),
                        ));
                        Some(Duration::ZERO)
                    }
                    Err(_) => None,
                })
                .collect();
            if too_long {
                continue;
            }
            if let Some(times) = times.filter(|times| !times.is_empty()) {
                seen.insert(canonical.clone(), entries.len());
                entries.push(Entry {
                    key: key.to_string(),
                    canonical,
                    name,
                    at,
                    statuses: Vec::new(),
                    times: Some(match is_list {
                        false => Times::Step(times[0]),
                        true => Times::List(times),
                    }),
                });
                continue;
            }
            let mut parsed = Vec::new();
            for text in &statuses {
                let status_at = position(json, &lines, text);
                match parse_status(text) {
                    Some(status) => parsed.push((status, status_at)),
                    None => errors.push(ScriptError::new(
                        ScriptErrorKind::UnknownStatus,
                        format!(
                            "`{text}` is not a status: use S, F, R (or success, failure, running)"
                        ),
                        status_at,
                    )),
                }
            }
            seen.insert(canonical.clone(), entries.len());
            entries.push(Entry {
                key: key.to_string(),
                canonical,
                name,
                at,
                statuses: parsed,
                times: None,
            });
        }
        (Some(Script { entries }), errors)
    }

    /// The keys, in the order written.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|entry| entry.key.as_str())
    }
}

/// A status word, in any case.
fn parse_status(text: &str) -> Option<Status> {
    match text.to_ascii_lowercase().as_str() {
        "s" | "success" => Some(Status::Success),
        "f" | "failure" => Some(Status::Failure),
        "r" | "running" => Some(Status::Running),
        _ => None,
    }
}

/// `name` or `name(args)`: the name, the canonical key and whether it has arguments;
/// `*`, the default, is its own name and key.
fn parse_key(key: &str) -> Option<(String, String)> {
    if key.trim() == DEFAULT_KEY {
        return Some((DEFAULT_KEY.to_owned(), DEFAULT_KEY.to_owned()));
    }
    let (name, args) = match key.split_once('(') {
        Some((name, rest)) => (
            name.trim(),
            Some(canonical(rest.trim_end().strip_suffix(')')?)),
        ),
        None => (key.trim(), None),
    };
    let identifier = name
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_alphanumeric() || c == '_');
    if !identifier {
        return None;
    }
    Some(match args.filter(|args| !args.is_empty()) {
        Some(args) => (name.to_owned(), format!("{name}({args})")),
        None => (name.to_owned(), name.to_owned()),
    })
}

/// Where a string read from `json` starts (its opening quote), when it was read
/// without escapes and so borrows from the text; an unescaped copy lies elsewhere.
fn position(json: &str, lines: &LineIndex<'_>, text: &str) -> Option<(usize, usize)> {
    let offset = (text.as_ptr() as usize).checked_sub(json.as_ptr() as usize)?;
    (offset > 0 && offset + text.len() <= json.len()).then(|| lines.line_col(offset - 1))
}

fn json_error(error: &serde_json::Error) -> ScriptError {
    let message = error.to_string();
    let suffix = format!(" at line {} column {}", error.line(), error.column());
    let message = message.strip_suffix(&suffix).unwrap_or(&message).to_owned();
    // serde_json gives column 0 at the end of a line (the newline); columns here start at 1.
    let at = (error.line() > 0).then(|| (error.line(), error.column().max(1)));
    ScriptError::new(
        ScriptErrorKind::Json,
        format!("invalid script: {message}"),
        at,
    )
}

/// The script as read: keys and their status strings (and whether they were a list), in
/// order, duplicates kept.
type Raw<'de> = Vec<(Cow<'de, str>, (Vec<Cow<'de, str>>, bool))>;

struct RawVisitor;

impl<'de> Visitor<'de> for RawVisitor {
    type Value = Raw<'de>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an object mapping leaf names to lists of statuses")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut raw = Vec::new();
        while let Some(Text(key)) = map.next_key()? {
            let Statuses(statuses, is_list) = map.next_value()?;
            raw.push((key, (statuses, is_list)));
        }
        Ok(raw)
    }
}

/// A string that borrows from the JSON text when it can, so that its position is known.
struct Text<'de>(Cow<'de, str>);

impl<'de> Deserialize<'de> for Text<'de> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TextVisitor;
        impl<'de> Visitor<'de> for TextVisitor {
            type Value = Text<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a status: S, F or R")
            }
            fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> Result<Self::Value, E> {
                Ok(Text(Cow::Borrowed(v)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(Text(Cow::Owned(v.to_owned())))
            }
        }
        deserializer.deserialize_str(TextVisitor)
    }
}

/// A status or a list of statuses, and whether it was a list.
struct Statuses<'de>(Vec<Cow<'de, str>>, bool);

impl<'de> Deserialize<'de> for Statuses<'de> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct StatusesVisitor;
        impl<'de> Visitor<'de> for StatusesVisitor {
            type Value = Statuses<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a status or a list of statuses")
            }
            fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> Result<Self::Value, E> {
                Ok(Statuses(vec![Cow::Borrowed(v)], false))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(Statuses(vec![Cow::Owned(v.to_owned())], false))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(Text(text)) = seq.next_element()? {
                    out.push(text);
                }
                Ok(Statuses(out, true))
            }
        }
        deserializer.deserialize_any(StatusesVisitor)
    }
}
