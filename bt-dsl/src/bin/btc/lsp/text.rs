//! A text and where its lines begin: LSP positions (UTF-16 code units, as LSP
//! requires) to byte offsets and back.

use bt_dsl::ast::Span;
use lsp_types as lsp;

/// A text with its line starts.
pub struct Text {
    /// The text.
    pub text: String,
    lines: Vec<usize>,
}

impl Text {
    pub fn new(text: String) -> Text {
        let lines = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Text { text, lines }
    }

    /// The byte offset of an LSP position, clamped to its line and to the text.
    pub fn offset(&self, position: lsp::Position) -> usize {
        let Some(&start) = self.lines.get(position.line as usize) else {
            return self.text.len();
        };
        let end = self
            .lines
            .get(position.line as usize + 1)
            .map_or(self.text.len(), |&next| next - 1);
        let mut units = 0;
        for (i, c) in self.text[start..end].char_indices() {
            if units >= position.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        end
    }

    /// The LSP position of a byte offset (which the `ide` functions always put on a
    /// character boundary).
    pub fn position(&self, offset: usize) -> lsp::Position {
        let offset = offset.min(self.text.len());
        let line = self.lines.partition_point(|&start| start <= offset) - 1;
        let start = self.lines[line];
        let character: usize = self.text[start..offset].chars().map(char::len_utf16).sum();
        lsp::Position::new(line as u32, character as u32)
    }

    pub fn range(&self, span: &Span) -> lsp::Range {
        lsp::Range::new(self.position(span.start), self.position(span.end))
    }

    /// The text after one change: a replaced range, or the whole new text.
    pub fn apply(&self, change: lsp::TextDocumentContentChangeEvent) -> Text {
        let Some(range) = change.range else {
            return Text::new(change.text);
        };
        let start = self.offset(range.start);
        let end = self.offset(range.end).max(start);
        let mut text = String::with_capacity(self.text.len() + change.text.len());
        text.push_str(&self.text[..start]);
        text.push_str(&change.text);
        text.push_str(&self.text[end..]);
        Text::new(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, character: u32) -> lsp::Position {
        lsp::Position::new(line, character)
    }

    #[test]
    fn positions_count_utf16_units() {
        // `é` is one UTF-16 unit and two bytes; `🦀` two units and four bytes.
        let doc = Text::new("é🦀x\r\nab\n".to_owned());
        assert_eq!(doc.offset(pos(0, 0)), 0);
        assert_eq!(doc.offset(pos(0, 1)), 2);
        assert_eq!(doc.offset(pos(0, 3)), 6);
        assert_eq!(doc.offset(pos(0, 4)), 7);
        assert_eq!(doc.offset(pos(1, 1)), 10);
        for offset in [0, 2, 6, 7, 9, 10, 12] {
            assert_eq!(doc.offset(doc.position(offset)), offset, "{offset}");
        }
        assert_eq!(doc.position(12), pos(2, 0));
    }

    #[test]
    fn positions_out_of_range_are_clamped() {
        let doc = Text::new("ab\ncd".to_owned());
        assert_eq!(doc.offset(pos(0, 99)), 2, "the end of its line");
        assert_eq!(doc.offset(pos(9, 0)), 5, "the end of the text");
        // Inside a surrogate pair: the character it belongs to.
        let doc = Text::new("🦀a".to_owned());
        assert_eq!(doc.offset(pos(0, 1)), 4);
    }

    #[test]
    fn changes_apply_to_ranges() {
        let doc = Text::new("tree A {\n    é\n}\n".to_owned());
        let change = lsp::TextDocumentContentChangeEvent {
            range: Some(lsp::Range::new(pos(1, 4), pos(1, 5))),
            range_length: None,
            text: "b c".to_owned(),
        };
        assert_eq!(doc.apply(change).text, "tree A {\n    b c\n}\n");
        let reversed = lsp::TextDocumentContentChangeEvent {
            range: Some(lsp::Range::new(pos(2, 0), pos(0, 0))),
            range_length: None,
            text: String::new(),
        };
        assert_eq!(doc.apply(reversed).text, doc.text);
    }
}
