//! The printer: walks the AST in source order, writing tokens in the canonical layout
//! and flushing the comments that come before each token it writes.

use super::WIDTH;
use super::comments::{Comment, comments};
use crate::ast::*;

/// Prints a parsed `file` of `source`.
pub(super) fn print(source: &str, file: &File) -> String {
    let mut printer = Printer {
        source,
        comments: comments(source),
        next: 0,
        out: String::with_capacity(source.len() + source.len() / 4),
        indent: 0,
        line_start: 0,
        must_break: false,
        after_comment: false,
    };
    printer.file(file);
    printer.out
}

/// Whether a blank line may go before the next thing written at a line break.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Blank {
    /// Never: the first thing in a block.
    No,
    /// Always: the first thing after an item.
    Force,
    /// When the source has one there.
    Keep,
}

/// What to restore when a one-line attempt does not fit.
struct Mark {
    len: usize,
    next: usize,
    indent: usize,
    line_start: usize,
    must_break: bool,
    after_comment: bool,
}

struct Printer<'s> {
    source: &'s str,
    comments: Vec<Comment>,
    /// The first comment not yet written.
    next: usize,
    out: String,
    indent: usize,
    /// Where the current output line begins.
    line_start: usize,
    /// A line comment was written: the next token goes on a new line.
    must_break: bool,
    /// A block comment was written in a line: the next token is spaced from it.
    after_comment: bool,
}

impl Printer<'_> {
    // ---- output ----

    fn at_line_start(&self) -> bool {
        self.out.len() == self.line_start
    }

    fn column(&self) -> usize {
        self.out[self.line_start..].chars().count()
    }

    fn newline(&mut self) {
        self.out.push('\n');
        self.line_start = self.out.len();
        self.must_break = false;
        self.after_comment = false;
    }

    fn end_line(&mut self) {
        if !self.at_line_start() {
            self.newline();
        }
    }

    fn blank_line(&mut self) {
        self.end_line();
        if !self.out.is_empty() && !self.out.ends_with("\n\n") {
            self.newline();
        }
    }

    /// Writes `text`, indenting first at the start of a line.
    fn write(&mut self, text: &str) {
        if self.at_line_start() {
            for _ in 0..self.indent {
                self.out.push_str("    ");
            }
        }
        self.out.push_str(text);
        if let Some(at) = text.rfind('\n') {
            self.line_start = self.out.len() - (text.len() - at - 1);
        }
    }

    /// Writes the token at source offset `pos`, after the comments before it.
    fn token(&mut self, pos: usize, text: &str, space: bool) {
        self.flush_inline(pos);
        if self.must_break {
            self.newline();
        }
        let spaced = space || (self.after_comment && !text.starts_with([')', ',']));
        if spaced && !self.at_line_start() {
            self.out.push(' ');
        }
        self.write(text);
        self.after_comment = false;
    }

    /// Writes text that has no place of its own in the source (`,`, `:`).
    fn glue(&mut self, text: &str) {
        self.write(text);
        self.after_comment = false;
    }

    fn mark(&self) -> Mark {
        Mark {
            len: self.out.len(),
            next: self.next,
            indent: self.indent,
            line_start: self.line_start,
            must_break: self.must_break,
            after_comment: self.after_comment,
        }
    }

    fn reset(&mut self, mark: Mark) {
        self.out.truncate(mark.len);
        self.next = mark.next;
        self.indent = mark.indent;
        self.line_start = mark.line_start;
        self.must_break = mark.must_break;
        self.after_comment = mark.after_comment;
    }

    /// Whether what was written since `mark` is on one line that fits.
    fn fits(&self, mark: &Mark) -> bool {
        !self.out[mark.len..].contains('\n') && !self.must_break && self.column() <= WIDTH
    }

    // ---- comments ----

    fn comment_text(&self, comment: &Comment) -> &str {
        let text = &self.source[comment.span.clone()];
        if comment.line { text.trim_end() } else { text }
    }

    /// Writes the comments before `pos` inside a line (between two tokens of a line).
    fn flush_inline(&mut self, pos: usize) {
        while let Some(comment) = self.comments.get(self.next).cloned() {
            if comment.span.start >= pos {
                break;
            }
            self.next += 1;
            if self.must_break {
                self.newline();
            }
            if !self.at_line_start() && !self.out.ends_with('(') {
                self.out.push(' ');
            }
            let text = self.comment_text(&comment).to_owned();
            self.write(&text);
            self.must_break = comment.line;
            self.after_comment = !comment.line;
        }
    }

    /// Ends the current line before the element at `pos`, writing the comments before
    /// it: those that trailed a token on its line stay on the current output line, the
    /// others go on lines of their own. A blank line is put before the element when
    /// `element_blank` and `blank` allow it.
    fn break_before(&mut self, pos: usize, mut blank: Blank, element_blank: bool) {
        while let Some(comment) = self.comments.get(self.next).cloned() {
            if comment.span.start >= pos {
                break;
            }
            self.next += 1;
            let text = self.comment_text(&comment).to_owned();
            if self.trails(comment.span.start) && !self.at_line_start() && !self.must_break {
                self.out.push(' ');
                self.write(&text);
                self.must_break = comment.line;
            } else {
                self.end_line();
                if self.wants_blank(blank, comment.span.start) {
                    self.blank_line();
                }
                self.write(&text);
                self.newline();
                blank = Blank::Keep;
            }
        }
        self.end_line();
        if element_blank && pos <= self.source.len() && self.wants_blank(blank, pos) {
            self.blank_line();
        }
    }

    fn wants_blank(&self, blank: Blank, pos: usize) -> bool {
        match blank {
            Blank::No => false,
            Blank::Force => true,
            Blank::Keep => self.newlines_before(pos) >= 2,
        }
    }

    /// How many line breaks the whitespace just before `pos` holds.
    fn newlines_before(&self, pos: usize) -> usize {
        self.source[..pos]
            .bytes()
            .rev()
            .take_while(|b| b.is_ascii_whitespace())
            .filter(|&b| b == b'\n')
            .count()
    }

    /// Whether the source has a token before `pos` on the same line.
    fn trails(&self, pos: usize) -> bool {
        self.source[..pos]
            .bytes()
            .rev()
            .find(|b| !matches!(b, b' ' | b'\t' | b'\r'))
            .is_some_and(|b| b != b'\n')
    }

    /// Where `span` really ends: pest's spans of some rules take in the whitespace and
    /// comments that follow them.
    fn real_end(&self, span: &Span) -> usize {
        let mut end = span.end.min(self.source.len());
        loop {
            let trimmed = self.source[span.start..end].trim_end().len() + span.start;
            end = trimmed;
            let ends_here = self
                .comments
                .binary_search_by_key(&end, |c| c.span.end)
                .ok()
                .filter(|&i| self.comments[i].span.start >= span.start);
            match ends_here {
                Some(i) => end = self.comments[i].span.start,
                None => return end,
            }
        }
    }

    /// The offset of the first token at or after `pos`.
    fn next_token(&self, mut pos: usize) -> usize {
        loop {
            let rest = &self.source[pos..];
            pos += rest.len() - rest.trim_start().len();
            match self
                .comments
                .binary_search_by_key(&pos, |c| c.span.start)
                .ok()
            {
                Some(i) => pos = self.comments[i].span.end,
                None => return pos,
            }
        }
    }

    /// Writes an atom (a type, visibility or argument) at `span`: its normalised
    /// `text`, or the source as written when a comment sits inside it.
    fn atom(&mut self, span: &Span, text: &str, space: bool) {
        let end = self.real_end(span);
        self.token(span.start, "", space);
        let inside = self.comments[self.next..]
            .iter()
            .take_while(|c| c.span.end <= end)
            .count();
        if inside == 0 {
            self.write(text);
        } else {
            self.next += inside;
            let verbatim = &self.source[span.start..end];
            self.write(verbatim);
        }
    }

    // ---- items ----

    fn file(&mut self, file: &File) {
        let mut blank = Blank::No;
        for (index, item) in file.items.iter().enumerate() {
            let next = file.items.get(index + 1);
            let (vis, keyword) = match item {
                Item::Leaves(leaves) => (&leaves.vis, &leaves.keyword),
                Item::Tree(tree) => (&tree.vis, &tree.keyword),
                Item::Assert(assert) => (&None, &assert.keyword),
                Item::Import(import) => (&None, &import.keyword),
            };
            let start = vis.as_ref().map_or(keyword.start, |vis| vis.span.start);
            self.break_before(start, blank, true);
            if let Some(vis) = vis {
                self.atom(&vis.span, &vis.text, false);
            }
            match item {
                Item::Leaves(leaves) => self.leaves(leaves),
                Item::Tree(tree) => self.tree(tree),
                Item::Assert(assert) => self.assert(assert),
                Item::Import(import) => {
                    self.token(import.keyword.start, "import", false);
                    let path = self.source[import.path_span.clone()].to_owned();
                    self.atom(&import.path_span, &path, true);
                }
            }
            // Imports stand together, one per line.
            blank = match (item, next) {
                (Item::Import(_), Some(Item::Import(_))) => Blank::Keep,
                _ => Blank::Force,
            };
        }
        self.break_before(usize::MAX, blank, false);
    }

    fn leaves(&mut self, leaves: &LeavesBlock) {
        self.token(leaves.keyword.start, "leaves", true);
        self.token(leaves.name.span.start, &leaves.name.name, true);
        let open = self.next_token(leaves.name.span.end);
        let close = self.real_end(&leaves.span) - 1;
        self.token(open, "{", true);
        if leaves.decls.is_empty() && leaves.clocks.is_empty() && self.no_comments_before(close) {
            self.token(close, "}", false);
            return;
        }
        self.indent += 1;
        let mut blank = Blank::No;
        // Declarations and clocks, in source order.
        let mut decls = leaves.decls.iter().peekable();
        let mut clocks = leaves.clocks.iter().peekable();
        loop {
            let clock_first = match (decls.peek(), clocks.peek()) {
                (Some(decl), Some(clock)) => clock.span.start < decl.span.start,
                (None, Some(_)) => true,
                (Some(_), None) => false,
                (None, None) => break,
            };
            if clock_first {
                let clock = clocks.next().expect("peeked");
                self.break_before(clock.span.start, blank, true);
                self.token(clock.span.start, "clock", false);
                self.token(clock.name.span.start, &clock.name.name, true);
            } else {
                let decl = decls.next().expect("peeked");
                self.break_before(decl.span.start, blank, true);
                self.decl(decl);
            }
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, "}", false);
    }

    fn no_comments_before(&self, pos: usize) -> bool {
        self.comments
            .get(self.next)
            .is_none_or(|c| c.span.start >= pos)
    }

    fn decl(&mut self, decl: &LeafDecl) {
        self.decl_head(decl);
        if let Some(first) = decl.ensures.first() {
            self.token(first.span.start, "ensures", true);
            self.literals(&decl.ensures);
        }
    }

    /// `l1, !l2`, after a keyword.
    fn literals(&mut self, literals: &[Literal]) {
        for (i, literal) in literals.iter().enumerate() {
            if i > 0 {
                self.glue(",");
            }
            if literal.negated {
                self.token(literal.span.start, "!", true);
                self.use_(&literal.use_, false);
            } else {
                self.use_(&literal.use_, true);
            }
        }
    }

    fn use_(&mut self, use_: &Use, space: bool) {
        self.token(use_.name.span.start, &use_.name.name, space);
        if let Some(args) = &use_.args {
            self.args(args);
        }
    }

    fn assert(&mut self, assert: &AssertDef) {
        self.token(assert.keyword.start, "assert", true);
        self.token(assert.tree.span.start, &assert.tree.name, true);
        let open = self.next_token(assert.tree.span.end);
        let close = self.real_end(&assert.span) - 1;
        self.token(open, "{", true);
        if assert.properties.is_empty() && self.no_comments_before(close) {
            self.token(close, "}", false);
            return;
        }
        self.indent += 1;
        let mut blank = Blank::No;
        for property in &assert.properties {
            self.break_before(property.span.start, blank, true);
            match &property.kind {
                PropertyKind::Converges => self.token(property.span.start, "converges", false),
                PropertyKind::Exclusive { uses } => {
                    self.token(property.span.start, "exclusive", false);
                    for (i, use_) in uses.iter().enumerate() {
                        if i > 0 {
                            self.glue(",");
                        }
                        self.use_(use_, true);
                    }
                }
                PropertyKind::Requires { leaf, conditions } => {
                    self.use_(leaf, false);
                    let at = conditions
                        .first()
                        .map_or(property.span.end, |c| c.span.start);
                    self.token(at, "requires", true);
                    self.literals(conditions);
                }
            }
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, "}", false);
    }

    fn decl_head(&mut self, decl: &LeafDecl) {
        let kind = match decl.kind {
            LeafKind::Condition => "condition",
            LeafKind::Action => "action",
        };
        self.token(decl.span.start, kind, false);
        self.token(decl.name.span.start, &decl.name.name, true);
        if !decl.params.is_empty() {
            let open = self.next_token(decl.name.span.end);
            self.params(&decl.params, open, self.params_end(decl) - 1);
        }
        if let Some(state) = &decl.state {
            self.token(self.next_token(self.params_end(decl)), "state", true);
            self.mode(decl.state_mode.as_ref());
            self.atom(&state.span, &state.text, true);
        }
    }

    /// Where the name and parameters of `decl` end.
    fn params_end(&self, decl: &LeafDecl) -> usize {
        decl.params.last().map_or(decl.name.span.end, |param| {
            let mut close = self.next_token(param.span.end);
            if self.source[close..].starts_with(',') {
                close = self.next_token(close + 1);
            }
            close + 1
        })
    }

    /// A parameter list, of a leaf or a tree, whose parentheses are at `open` and `close`:
    /// on one line when it fits, else one parameter per line.
    fn params(&mut self, params: &[Param], open: usize, close: usize) {
        let mark = self.mark();
        self.token(open, "(", false);
        for (i, param) in params.iter().enumerate() {
            if i > 0 {
                self.glue(",");
            }
            self.param(param, i > 0);
        }
        self.token(close, ")", false);
        if self.fits(&mark) {
            return;
        }
        self.reset(mark);
        self.token(open, "(", false);
        self.indent += 1;
        let mut blank = Blank::No;
        for param in params {
            self.break_before(param.span.start, blank, true);
            self.param(param, false);
            self.glue(",");
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, ")", false);
    }

    fn param(&mut self, param: &Param, space: bool) {
        self.token(param.name.span.start, &param.name.name, space);
        self.glue(":");
        self.mode(param.mode.as_ref());
        self.atom(&param.ty.span, &param.ty.text, true);
    }

    /// `in`, `out` or `inout` before a type or an argument, spaced from what precedes.
    fn mode(&mut self, mode: Option<&ModeSpec>) {
        if let Some(mode) = mode {
            self.token(mode.span.start, mode.mode.keyword(), true);
        }
    }

    /// `var name: Type = value`.
    fn var(&mut self, var: &VarDecl) {
        self.token(var.keyword.start, "var", false);
        self.token(var.name.span.start, &var.name.name, true);
        self.glue(":");
        self.mode(var.mode.as_ref());
        self.atom(&var.ty.span, &var.ty.text, true);
        if let Some(value) = &var.value {
            self.token(self.next_token(var.ty.span.end), "=", true);
            self.atom(&value.span, &value.text, true);
        }
    }

    fn tree(&mut self, tree: &TreeDef) {
        self.token(tree.keyword.start, "tree", true);
        self.token(tree.name.span.start, &tree.name.name, true);
        if !tree.params.is_empty() {
            let open = self.next_token(tree.name.span.end);
            let close = self.real_end(&(tree.name.span.end..tree.body_span.start)) - 1;
            self.params(&tree.params, open, close);
        }
        let open = tree.body_span.start;
        let close = self.real_end(&tree.body_span) - 1;
        self.token(open, "{", true);
        if tree.body.is_empty() && tree.vars.is_empty() && self.no_comments_before(close) {
            self.token(close, "}", false);
            return;
        }
        self.indent += 1;
        let mut blank = Blank::No;
        // Variables and nodes in source order: a `var` after the root is an error, and
        // printing it where it was keeps the comments around it in their places.
        let mut vars = tree.vars.iter().peekable();
        let mut nodes = tree.body.iter().peekable();
        loop {
            let var_first = match (vars.peek(), nodes.peek()) {
                (Some(var), Some(node)) => var.span.start < node.span.start,
                (Some(_), None) => true,
                (None, Some(_)) => false,
                (None, None) => break,
            };
            if var_first {
                let var = vars.next().expect("peeked");
                self.break_before(var.span.start, blank, true);
                self.var(var);
            } else {
                let node = nodes.next().expect("peeked");
                self.break_before(node.span.start, blank, true);
                self.node(node, true, false);
            }
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, "}", false);
    }

    // ---- nodes ----

    /// Writes `node`; `root` when it is a tree's root, through decorators.
    fn node(&mut self, node: &Node, root: bool, space: bool) {
        match &node.kind {
            NodeKind::Use(use_) => self.use_(use_, space),
            NodeKind::Decorator(decorator) => {
                self.token(decorator.keyword.start, decorator.kind.keyword(), space);
                if let Some(args) = &decorator.args {
                    self.args(args);
                }
                if let Some(child) = &decorator.child {
                    // A line comment before the child breaks the line: indent the
                    // child under its decorator so that it does not read as a sibling.
                    self.flush_inline(child.span.start);
                    let hang = usize::from(self.must_break);
                    self.indent += hang;
                    self.node(child, root, true);
                    self.indent -= hang;
                }
            }
            NodeKind::Control(control) => self.control(control, root, space),
        }
    }

    fn control(&mut self, control: &Control, root: bool, space: bool) {
        self.token(control.keyword.span.start, &control.keyword.name, space);
        if let Some(star) = &control.star {
            self.token(star.start, "*", false);
        }
        if let Some(args) = &control.args {
            self.args(args);
        }
        let open = control.body.start;
        let close = self.real_end(&control.body) - 1;
        self.token(open, "{", true);
        if control.children.is_empty() && self.no_comments_before(close) {
            self.token(close, "}", false);
            return;
        }
        let uses_only = control
            .children
            .iter()
            .all(|child| matches!(child.kind, NodeKind::Use(_)));
        if !root && uses_only && !control.children.is_empty() {
            let mark = self.mark();
            for child in &control.children {
                self.node(child, false, true);
            }
            self.token(close, "}", true);
            if self.fits(&mark) {
                return;
            }
            self.reset(mark);
        }
        self.indent += 1;
        let mut blank = Blank::No;
        for child in &control.children {
            self.break_before(child.span.start, blank, true);
            self.node(child, false, false);
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, "}", false);
    }

    fn args(&mut self, args: &Args) {
        let open = args.span.start;
        let close = self.real_end(&args.span) - 1;
        let mark = self.mark();
        self.token(open, "(", false);
        let mode = |i: usize| args.modes.iter().find(|(at, _)| *at == i).map(|(_, m)| m);
        for (i, arg) in args.items.iter().enumerate() {
            if i > 0 {
                self.glue(",");
            }
            if let Some(mode) = mode(i) {
                self.token(mode.span.start, mode.mode.keyword(), i > 0);
                self.atom(&arg.span, &arg.text, true);
            } else {
                self.atom(&arg.span, &arg.text, i > 0);
            }
        }
        self.token(close, ")", false);
        if self.fits(&mark) || args.items.is_empty() {
            return;
        }
        self.reset(mark);
        self.token(open, "(", false);
        self.indent += 1;
        let mut blank = Blank::No;
        for (i, arg) in args.items.iter().enumerate() {
            match mode(i) {
                Some(mode) => {
                    self.break_before(mode.span.start, blank, true);
                    self.token(mode.span.start, mode.mode.keyword(), false);
                    self.atom(&arg.span, &arg.text, true);
                }
                None => {
                    self.break_before(arg.span.start, blank, true);
                    self.atom(&arg.span, &arg.text, false);
                }
            }
            self.glue(",");
            blank = Blank::Keep;
        }
        self.break_before(close, blank, false);
        self.indent -= 1;
        self.token(close, ")", false);
    }
}
