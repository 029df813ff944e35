//! Doc comments: the `///` and `/** */` comments of the source go on the items generated
//! for what they document (the leaves trait, a leaf's method, the clock's, a tree's
//! struct) as `#[doc]`, so that rustdoc and editors show them. The syntax tree keeps no
//! comments, so they are found in the text, as the formatter finds its own.

use proc_macro2::TokenStream;
use quote::quote;

use crate::parse::comments::{Comment, comments};

/// The comments of one source, to look doc comments up in.
pub(crate) struct Docs<'s> {
    source: &'s str,
    comments: Vec<Comment>,
}

impl<'s> Docs<'s> {
    /// The comments of `source`.
    pub(crate) fn new(source: &'s str) -> Self {
        Docs {
            source,
            comments: comments(source),
        }
    }

    /// `#[doc]` attributes, one per line of a `///` comment and one per `/** */`, for the
    /// doc comments written right before the item whose name begins at byte `name`: with
    /// only the item's keyword, a visibility, plain comments and whitespace between. Then
    /// an empty line, so that the description the generator writes stays a paragraph of
    /// its own. Nothing when there are none.
    pub(crate) fn before(&self, name: usize) -> TokenStream {
        let lines: Vec<&str> = self
            .comments_before(name)
            .into_iter()
            .filter_map(doc_text)
            .collect();
        if lines.is_empty() {
            return TokenStream::new();
        }
        quote! { #(#[doc = #lines])* #[doc = ""] }
    }

    /// The doc comments written right before the item whose name begins at byte `name`,
    /// each as written (`/// The door.`), in source order: what [`Docs::before`] makes
    /// its attributes from, and what an export keeps to write them back.
    pub(crate) fn comments_before(&self, name: usize) -> Vec<&'s str> {
        let mut lines: Vec<&str> = Vec::new();
        let mut end = name;
        let mut next = self.comments.partition_point(|c| c.span.end <= name);
        while let Some(comment) = next.checked_sub(1).map(|i| &self.comments[i]) {
            let between = &self.source[comment.span.end..end];
            let joins = if end == name {
                is_item_head(between)
            } else {
                between.trim().is_empty()
            };
            if !joins {
                break;
            }
            let text = &self.source[comment.span.clone()];
            if doc_text(text).is_some() {
                lines.push(text.strip_suffix('\r').unwrap_or(text));
            }
            end = comment.span.start;
            next -= 1;
        }
        lines.reverse();
        lines
    }
}

/// Whether `text`, between a comment and a name, is what comes before the name of an
/// item: its keyword, after a visibility for a tree or the leaves block.
fn is_item_head(text: &str) -> bool {
    let words: Vec<&str> = text.split_whitespace().collect();
    match words.split_last() {
        Some((keyword, visibility)) => {
            matches!(
                *keyword,
                "action" | "condition" | "clock" | "tree" | "leaves"
            ) && visibility
                .first()
                .is_none_or(|word| word.starts_with("pub"))
                && !visibility.concat().contains(['{', '}', ';'])
        }
        None => false,
    }
}

/// The text of a doc comment as Rust reads it (`/// a` is ` a`), or `None` for a plain
/// comment: `////`, `/***`, `/**/` and the inner `//!`, `/*!` are not outer docs.
pub(crate) fn doc_text(comment: &str) -> Option<&str> {
    if let Some(text) = comment.strip_prefix("///") {
        return (!text.starts_with('/')).then(|| text.strip_suffix('\r').unwrap_or(text));
    }
    let text = comment.strip_prefix("/**")?.strip_suffix("*/")?;
    (!text.starts_with('*') && comment != "/**/").then_some(text)
}

#[cfg(test)]
mod tests {
    use super::Docs;

    fn docs(source: &str, name: &str) -> String {
        let at = source.find(name).expect("the name is in the source");
        Docs::new(source).before(at).to_string()
    }

    #[test]
    fn doc_comments_before_an_item_are_its_docs() {
        let source = "/// The door.\n/** Opens. */\n// plain\npub(crate) leaves Door {\n    \
                      /// Whether it is open.\n    condition is_open\n    action push\n    \
                      //// not a doc\n    action pull\n}\ntree Enter { is_open }\n";
        assert_eq!(
            docs(source, "Door"),
            r#"# [doc = " The door."] # [doc = " Opens. "] # [doc = ""]"#
        );
        assert_eq!(
            docs(source, "is_open"),
            r#"# [doc = " Whether it is open."] # [doc = ""]"#
        );
        // Another leaf's line lies between: not this one's.
        assert_eq!(docs(source, "push"), "");
        assert_eq!(docs(source, "pull"), "");
        assert_eq!(docs(source, "Enter"), "");
    }

    #[test]
    fn plain_and_inner_comments_are_not_docs() {
        for source in [
            "//! inner\ntree T { a }",
            "/*! inner */ tree T { a }",
            "/**/ tree T { a }",
            "/*** stars */ tree T { a }",
            "// plain\ntree T { a }",
        ] {
            assert_eq!(docs(source, "T {"), "", "{source}");
        }
    }
}
