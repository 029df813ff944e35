//! The macro's input as text, and the way back from byte ranges of that text to spans.

use proc_macro2::{Delimiter, Spacing, Span, TokenStream, TokenTree};

/// The text of a token stream, with the byte range and span of every token.
pub struct Rendered {
    /// The tokens rendered: a space between tokens, none after a joint punctuation.
    pub text: String,
    /// For every token in text order, its byte range and its span.
    tokens: Vec<(std::ops::Range<usize>, Span)>,
}

impl Rendered {
    /// Renders `input`.
    pub fn new(input: TokenStream) -> Self {
        let mut rendered = Rendered {
            text: String::new(),
            tokens: Vec::new(),
        };
        rendered.stream(input);
        rendered
    }

    fn push(&mut self, text: &str, span: Span, joint: bool) {
        let start = self.text.len();
        self.text.push_str(text);
        self.tokens.push((start..self.text.len(), span));
        if !joint {
            self.text.push(' ');
        }
    }

    fn stream(&mut self, input: TokenStream) {
        let mut tokens = input.into_iter().peekable();
        while let Some(token) = tokens.next() {
            // `///` and `/** */` reach a macro as `#[doc = "..."]`: written back as `///`
            // lines, they are the doc comments they were in the language's own syntax.
            if let TokenTree::Punct(hash) = &token
                && hash.as_char() == '#'
                && let Some(TokenTree::Group(group)) = tokens.peek()
                && let Some(text) = doc_text(group)
            {
                let span = hash.span();
                tokens.next();
                for line in text.split('\n') {
                    self.push(&format!("///{line}\n"), span, false);
                }
                continue;
            }
            match token {
                TokenTree::Group(group) => {
                    let (open, close) = match group.delimiter() {
                        Delimiter::Parenthesis => ("(", ")"),
                        Delimiter::Brace => ("{", "}"),
                        Delimiter::Bracket => ("[", "]"),
                        Delimiter::None => ("", ""),
                    };
                    if group.delimiter() == Delimiter::None {
                        self.stream(group.stream());
                        continue;
                    }
                    self.push(open, group.span_open(), false);
                    self.stream(group.stream());
                    self.push(close, group.span_close(), false);
                }
                TokenTree::Punct(punct) => {
                    let joint = punct.spacing() == Spacing::Joint;
                    self.push(&punct.as_char().to_string(), punct.span(), joint);
                }
                TokenTree::Ident(ident) => self.push(&ident.to_string(), ident.span(), false),
                TokenTree::Literal(literal) => {
                    self.push(&literal.to_string(), literal.span(), false)
                }
            }
        }
    }

    /// The index of the token that holds byte `offset`, or the next one when `offset`
    /// falls between tokens.
    fn token_at(&self, offset: usize) -> Option<usize> {
        if self.tokens.is_empty() {
            return None;
        }
        let after = self
            .tokens
            .partition_point(|(range, _)| range.start <= offset);
        let index = match after.checked_sub(1) {
            Some(i) if offset < self.tokens[i].0.end => i,
            Some(i) => (i + 1).min(self.tokens.len() - 1),
            None => 0,
        };
        Some(index)
    }

    /// The spans of the first and the last token of `range`.
    pub fn ends(&self, range: &std::ops::Range<usize>) -> (Span, Span) {
        let first = self.token_at(range.start);
        let last = self.token_at(range.end.saturating_sub(1).max(range.start));
        let span = |i: Option<usize>| i.map_or_else(Span::call_site, |i| self.tokens[i].1);
        (span(first), span(last))
    }
}

/// The text of the attribute `[doc = "text"]` (the group after `#`), or `None` for any
/// other group.
fn doc_text(group: &proc_macro2::Group) -> Option<String> {
    if group.delimiter() != Delimiter::Bracket {
        return None;
    }
    let tokens: Vec<TokenTree> = group.stream().into_iter().collect();
    match tokens.as_slice() {
        [
            TokenTree::Ident(doc),
            TokenTree::Punct(eq),
            TokenTree::Literal(text),
        ] if doc == "doc" && eq.as_char() == '=' => {
            syn::parse_str::<syn::LitStr>(&text.to_string())
                .ok()
                .map(|text| text.value())
        }
        _ => None,
    }
}

impl bt_dsl::codegen::SpanMap for Rendered {
    fn span(&self, range: &bt_dsl::ast::Span) -> Span {
        self.ends(range).0
    }

    /// Where the token at `offset` is in the user's file, as the compiler knows it.
    fn line_col(&self, _lines: &bt_dsl::codegen::LineIndex<'_>, offset: usize) -> (usize, usize) {
        let span = self.ends(&(offset..offset + 1)).0.unwrap();
        (span.line(), span.column())
    }
}

#[cfg(test)]
mod tests {
    use super::Rendered;

    #[test]
    fn doc_attributes_are_rendered_as_doc_comments() {
        // What rustc hands the macro for `/// ...` and `/** ... */`.
        let input: proc_macro2::TokenStream = "#[doc = \" The door.\"] leaves Door { \
             #[doc = \" Whether it is open.\"] condition open \
             #[doc = \"\\n Pushes,\\n hard.\\n\"] action push } tree Enter { open }"
            .parse()
            .unwrap();
        let rendered = Rendered::new(input);
        assert!(
            rendered
                .text
                .starts_with("/// The door.\n leaves Door { /// Whether"),
            "{}",
            rendered.text
        );
        assert!(
            rendered
                .text
                .contains("///\n /// Pushes,\n /// hard.\n ///\n action push"),
            "{}",
            rendered.text
        );
        // The same text compiles, and the generated items carry the docs.
        let compilation = bt_dsl::compile(&rendered.text);
        let program = compilation.program.expect("the rendered source compiles");
        let spans = bt_dsl::codegen::CallSite;
        let code = bt_dsl::codegen::generate(&program, &rendered.text, &spans).to_string();
        for doc in [" The door.", " Whether it is open.", " Pushes,"] {
            assert!(code.contains(&format!("doc = \"{doc}\"")), "{doc}: {code}");
        }
    }

    #[test]
    fn tokens_are_rendered_with_their_ranges() {
        let input: proc_macro2::TokenStream =
            "tree A { grasp(Hand::Left, -1) } x->y".parse().unwrap();
        let rendered = Rendered::new(input);
        assert_eq!(
            rendered.text,
            "tree A { grasp ( Hand :: Left , - 1 ) } x -> y "
        );
        let hand = rendered.text.find("Hand").unwrap();
        assert_eq!(rendered.token_at(hand), rendered.token_at(hand + 2));
        // Between two tokens: the next one.
        assert_eq!(rendered.token_at(4), rendered.token_at(5));
        assert_eq!(rendered.token_at(10_000), Some(rendered.tokens.len() - 1));
    }
}
