//! Documents as files: `file://` URIs to paths and back, and the reader through which
//! a document's imports are read, open documents first.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use bt_dsl::sources::{FileSystem, Reader, normalize};
use lsp_types as lsp;

/// The path of a `file://` URI (percent-decoded, without query or fragment); `None`
/// for another scheme, a remote host or a path that is not absolute.
pub fn path_of(uri: &lsp::Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    // `file:///p` and `file://localhost/p` are local; another host is not.
    let path = match rest.find('/') {
        Some(0) => rest,
        Some(at) if &rest[..at] == "localhost" => &rest[at..],
        _ => return None,
    };
    let decoded = decode(path)?;
    Some(normalize(Path::new(&decoded)))
}

/// The `file://` URI of an absolute path.
pub fn uri_of(path: &Path) -> Option<lsp::Uri> {
    let text = path.to_str()?;
    if !text.starts_with('/') {
        return None;
    }
    let mut uri = String::from("file://");
    for byte in text.bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                uri.push(char::from(byte));
            }
            _ => uri.push_str(&format!("%{byte:02X}")),
        }
    }
    uri.parse().ok()
}

/// `text` with every `%XX` replaced by its byte; `None` when that is not UTF-8.
fn decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(byte)) => {
                out.push(byte);
                i += 3;
            }
            (byte, _) => {
                out.push(byte);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// What one read of a file from the disk gave: its text, or why it could not be read.
pub type DiskRead = (PathBuf, Result<String, String>);

/// Reads an import from the open document at its path if there is one (what the
/// editor shows wins over what is saved), else from the disk, noting what the disk
/// gave.
pub struct Workspace<'a> {
    /// The texts of the open documents, by normalised path.
    pub open: HashMap<PathBuf, &'a str>,
    /// Every read from the disk, in order: the editor says when an open document
    /// changes, not when a file on the disk does, so this is what is read again to tell.
    pub disk: Vec<DiskRead>,
}

impl Reader for Workspace<'_> {
    fn read(&mut self, path: &Path) -> Result<String, String> {
        let path = normalize(path);
        if let Some(text) = self.open.get(&path) {
            return Ok((*text).to_owned());
        }
        let read = FileSystem.read(&path);
        self.disk.push((path, read.clone()));
        read
    }

    fn key(&mut self, path: &Path) -> PathBuf {
        FileSystem.key(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uri(text: &str) -> lsp::Uri {
        text.parse().unwrap()
    }

    #[test]
    fn file_uris_are_paths() {
        assert_eq!(
            path_of(&uri("file:///a/b%20c/d%C3%A9.bt")),
            Some(PathBuf::from("/a/b c/dé.bt"))
        );
        assert_eq!(
            path_of(&uri("file://localhost/a/./x/../b.bt")),
            Some(PathBuf::from("/a/b.bt"))
        );
        assert_eq!(path_of(&uri("untitled:Untitled-1")), None);
        assert_eq!(path_of(&uri("file://server/share/a.bt")), None);
        let path = Path::new("/tmp/é x/#1.bt");
        let back = uri_of(path).unwrap();
        assert_eq!(back.as_str(), "file:///tmp/%C3%A9%20x/%231.bt");
        assert_eq!(path_of(&back).as_deref(), Some(path));
        assert!(uri_of(Path::new("relative.bt")).is_none());
    }
}
