//! Interchange with BehaviorTree.CPP 4: [`export`](fn@export) writes its XML
//! (`BTCPP_format="4"`), which Groot2 also opens; [`import`](fn@import) reads it back
//! into the language.
//!
//! `docs/interop.md` has the mapping table and the semantic differences.

pub mod differences;
pub mod export;
pub mod import;

pub use differences::differences;
pub use export::{export, unwritable};
pub use import::{Import, import, import_as_recorded};

/// `text` with the five XML special characters escaped, fit for an attribute value
/// in double quotes or for element text.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Attribute-value normalisation would turn raw whitespace controls into spaces.
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escapes_specials_and_keeps_the_rest() {
        assert_eq!(
            escape("a<b>&\"c\"'d'\n"),
            "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;&#10;"
        );
        assert_eq!(escape("Hand::Left é"), "Hand::Left é");
    }
}
