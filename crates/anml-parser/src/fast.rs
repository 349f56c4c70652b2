//! A hand-written reader for the few shapes of item that fill the large
//! problem files (`slew_time(a, b) := 53;`, `[start] r.at := l;`,
//! `instance T a, b;`, grounded actions such as
//! `action m(plane a) { duration := 40; [all] at(a) == x :-> y; };`).
//!
//! It reads one top-level chunk of the pre-scan and builds the very nodes,
//! spans included, that pest and the builder build from it. On anything else
//! it gives up and the chunk goes to pest. It gives up rather than reports:
//! what it accepts is what the builder accepts without a diagnostic (no
//! keyword used as a name, no integer too large, no empty statement), so
//! every diagnostic still comes from the pest path. Its oracles are the
//! property tests below (random files read both ways, and the accepted
//! shapes accepted) and `tests/corpus.rs` (every corpus file read both
//! ways).
//!
//! Accepted, in the terms of `anml.pest`:
//! - items `instance T a (, b)*;` and `action a(T x, ...) { body };` whose
//!   body holds `duration := e;` and statements;
//! - statements `annotation? contains? e tail? ;`, the annotation `[all]`,
//!   `[e]` or `[e, e]` / `[e, e)`, the tail `:= e` or `:-> e`;
//! - expressions made of names (types, parameters, `true`, `false`, `start`,
//!   `end`, `duration`, `infinity`), calls, fields, numbers and infix
//!   operators: no prefix operator, no parentheses, no quantifier.
//!
//! Blanks are the five bytes the builder trims (space, tab, line feed,
//! carriage return, form feed). The reader takes no other byte pest could
//! take for white space, and no non-ASCII byte at all: where one is, it
//! gives up (so a name it reads never stops short of a non-ASCII letter
//! that pest would read as part of it). The text is the one pest reads,
//! with comments blanked out.

use std::ops::Range;

use crate::ast::*;
use crate::build::{Body, MAX_EXPR_DEPTH, untailed};
use crate::span::{FileId, Span};

/// Reads the item that `range` of `text` (a chunk of the pre-scan) holds
/// and pushes it onto `items`, if it has one of the accepted shapes and
/// nothing else is in the chunk; false (and `items` unchanged) otherwise.
pub(crate) fn read_item(
    file: FileId,
    text: &str,
    range: Range<usize>,
    items: &mut Vec<Item>,
) -> bool {
    let mut reader = Reader {
        file,
        text,
        bytes: text.as_bytes(),
        pos: range.start,
        end: range.end,
        nodes: 0,
    };
    reader.skip_blanks();
    reader.item(items).is_some()
}

/// Whether `range` of `text` holds only blanks.
pub(crate) fn is_blank(text: &str, range: Range<usize>) -> bool {
    text.as_bytes()[range].iter().all(|&b| is_blank_byte(b))
}

fn is_blank_byte(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0C)
}

/// The ASCII bytes of `XID_CONTINUE`: what may follow a name's first letter.
fn is_word_byte(b: u8) -> bool {
    WORD_BYTES[b as usize]
}

static WORD_BYTES: [bool; 256] = {
    let mut table = [false; 256];
    let mut b = 0;
    while b < 256 {
        table[b] = (b as u8).is_ascii_alphanumeric() || b == b'_' as usize;
        b += 1;
    }
    table
};

/// What follows a statement's first expression.
enum Tail {
    /// `:= value`
    Assign(Expr),
    /// `:-> to`
    Transition(Expr),
}

struct Reader<'t> {
    file: FileId,
    text: &'t str,
    bytes: &'t [u8],
    pos: usize,
    /// The end of the chunk: nothing at or after it is read.
    end: usize,
    /// Operators, calls and fields of the expression being read: a bound on
    /// its depth, kept at most [`MAX_EXPR_DEPTH`] as the builder requires.
    nodes: usize,
}

impl Reader<'_> {
    // ------------------------------------------------------------ bytes

    fn peek(&self) -> Option<u8> {
        self.peek_at(0)
    }

    fn peek_at(&self, k: usize) -> Option<u8> {
        let at = self.pos + k;
        (at < self.end).then(|| self.bytes[at])
    }

    fn skip_blanks(&mut self) {
        while self.peek().is_some_and(is_blank_byte) {
            self.pos += 1;
        }
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    /// The blanks after the chunk lead to the end of the text or to an ASCII
    /// byte that is not white space. (The span of the chunk's item ends at
    /// its `;` only if pest's blanks after it are the ones the builder trims.)
    fn blanks_then_plain_byte(&self) -> bool {
        let rest = &self.bytes[self.end..];
        match rest.iter().find(|&&b| !is_blank_byte(b)) {
            None => true,
            Some(&b) => b.is_ascii() && b != 0x0B,
        }
    }

    /// Consumes byte `b` and the blanks after it, if `b` is next.
    fn eat(&mut self, b: u8) -> bool {
        if self.peek() == Some(b) {
            self.pos += 1;
            self.skip_blanks();
            true
        } else {
            false
        }
    }

    /// The `;` ending an item or a statement; gives the offset after it.
    fn semicolon(&mut self) -> Option<usize> {
        (self.peek() == Some(b';')).then(|| {
            self.pos += 1;
            let end = self.pos;
            self.skip_blanks();
            end
        })
    }

    /// Consumes `word` and the blanks after it, if it is next as a whole
    /// word (as `kw_*` rules read it: not followed by a name's letter).
    fn keyword(&mut self, word: &str) -> bool {
        let after = self.pos + word.len();
        let whole = after <= self.end
            && self.bytes[self.pos..after] == *word.as_bytes()
            && !self.peek_at(word.len()).is_some_and(is_word_byte);
        if whole {
            self.pos = after;
            self.skip_blanks();
        }
        whole
    }

    /// The bytes of a name (not the blanks after it).
    fn ident(&mut self) -> Option<Range<usize>> {
        let start = self.pos;
        let rest = &self.bytes[start..self.end];
        if !rest.first()?.is_ascii_alphabetic() && rest[0] != b'_' {
            return None;
        }
        self.pos += rest
            .iter()
            .position(|&b| !is_word_byte(b))
            .unwrap_or(rest.len());
        Some(start..self.pos)
    }

    /// A name that may be declared or referenced: not a keyword.
    fn name(&self, range: Range<usize>) -> Option<Ident> {
        let text = &self.text[range.clone()];
        (!is_keyword(text)).then(|| Ident::new(text, self.span(range.start, range.end)))
    }

    /// A name and the blanks after it.
    fn next_name(&mut self) -> Option<Ident> {
        let range = self.ident()?;
        let name = self.name(range)?;
        self.skip_blanks();
        Some(name)
    }

    /// A declared type used as a type (`boolean`, `integer`, `float` are
    /// keywords, refused by [`Reader::name`]).
    fn named_type(&mut self) -> Option<TypeRef> {
        let name = self.next_name()?;
        Some(TypeRef {
            span: name.span,
            kind: TypeRefKind::Named(name),
        })
    }

    // ------------------------------------------------------------ items

    /// Reads the chunk's item onto `items`: pushed, not returned, as each
    /// move of an item copies its 488 bytes.
    fn item(&mut self, items: &mut Vec<Item>) -> Option<()> {
        let start = self.pos;
        // Pest tries a statement first; `instance T a` and `action a(` are
        // none when `T` and `a` are not keywords, which `name` ensures.
        let item = if self.keyword("instance") {
            Item::Instance(self.instance(start)?)
        } else if self.keyword("action") {
            Item::Action(self.action(start)?)
        } else {
            Item::Statement(self.statement()?)
        };
        (self.pos == self.end && self.blanks_then_plain_byte()).then_some(())?;
        items.push(item);
        Some(())
    }

    fn instance(&mut self, start: usize) -> Option<InstanceDecl> {
        let ty = self.named_type()?;
        let mut names = vec![self.next_name()?];
        while self.eat(b',') {
            names.push(self.next_name()?);
        }
        let end = self.semicolon()?;
        Some(InstanceDecl {
            span: self.span(start, end),
            ty,
            names,
        })
    }

    fn action(&mut self, start: usize) -> Option<ActionDecl> {
        let name = self.next_name()?;
        if !self.eat(b'(') {
            return None;
        }
        let mut params = Vec::new();
        if !self.eat(b')') {
            loop {
                let ty = self.named_type()?;
                let name = self.next_name()?;
                params.push(Param {
                    span: ty.span.to(name.span),
                    ty,
                    name,
                });
                if self.eat(b')') {
                    break;
                }
                if !self.eat(b',') {
                    return None;
                }
            }
        }
        if !self.eat(b'{') {
            return None;
        }
        let mut body = Vec::new();
        while !self.eat(b'}') {
            body.push(self.action_item()?);
        }
        let end = self.semicolon()?;
        Some(ActionDecl {
            span: self.span(start, end),
            name,
            params,
            annotations: Vec::new(),
            body,
        })
    }

    /// `duration := e;` or a statement (the grammar's other action items
    /// start with keywords, which statements refuse).
    fn action_item(&mut self) -> Option<ActionItem> {
        let start = self.pos;
        if self.keyword("duration") {
            if !(self.peek() == Some(b':') && self.peek_at(1) == Some(b'=')) {
                return None;
            }
            self.pos += 2;
            self.skip_blanks();
            let value = self.expr()?;
            let end = self.semicolon()?;
            return Some(ActionItem::Duration(Duration {
                span: self.span(start, end),
                kind: DurationKind::Fixed(value),
            }));
        }
        self.statement().map(ActionItem::Statement)
    }

    // ------------------------------------------------------------ statements

    /// `annotation? contains? e tail? ;`. A first word that would make pest
    /// read another statement (`forall`, `when`, `goal`, `ordered` ...) is a
    /// keyword, refused as a name.
    fn statement(&mut self) -> Option<Statement> {
        let start = self.pos;
        let timing = if self.peek() == Some(b'[') {
            Some(self.timing()?)
        } else {
            None
        };
        let head = self.expr()?;
        // The statement is built once, at the end: it is large.
        let tail = match (self.peek()?, self.peek_at(1), self.peek_at(2)) {
            (b';', _, _) => None,
            (b':', Some(b'='), _) => {
                self.pos += 2;
                self.skip_blanks();
                Some(Tail::Assign(self.expr()?))
            }
            (b':', Some(b'-'), Some(b'>')) => {
                self.pos += 3;
                self.skip_blanks();
                Some(Tail::Transition(self.expr()?))
            }
            _ => return None,
        };
        let end = self.semicolon()?;
        let kind = match tail {
            None => match untailed(head, timing.is_some()) {
                Body::Assertion(kind) => StatementKind::Assertion(Assertion { timing, kind }),
                // A temporal constraint under an annotation is reported.
                Body::Other(kind) if timing.is_none() => kind,
                _ => return None,
            },
            // `duration := e` outside an action body is reported.
            Some(Tail::Assign(_)) if matches!(head.kind, ExprKind::Duration) => return None,
            Some(Tail::Assign(value)) => StatementKind::Assertion(Assertion {
                timing,
                kind: AssertionKind::Assign { lhs: head, value },
            }),
            Some(Tail::Transition(to)) => {
                // Anything but `lhs == from` before `:->` is reported.
                let ExprKind::Binary {
                    op: BinaryOp::Eq,
                    lhs,
                    rhs,
                } = head.kind
                else {
                    return None;
                };
                StatementKind::Assertion(Assertion {
                    timing,
                    kind: AssertionKind::Transition {
                        lhs: *lhs,
                        from: *rhs,
                        to,
                    },
                })
            }
        };
        Some(Statement {
            span: self.span(start, end),
            kind,
        })
    }

    /// `[all]`, `[e]`, `[e, e]` or `[e, e)`, then `contains` if written.
    fn timing(&mut self) -> Option<Timing> {
        let start = self.pos;
        self.pos += 1;
        self.skip_blanks();
        let kind = if self.keyword("all") {
            TemporalAnnotationKind::All
        } else {
            let first = self.expr()?;
            if self.peek() == Some(b',') {
                self.pos += 1;
                self.skip_blanks();
                let second = self.expr()?;
                TemporalAnnotationKind::Interval {
                    start: first,
                    end: second,
                    start_open: false,
                    end_open: self.peek() == Some(b')'),
                }
            } else {
                TemporalAnnotationKind::At(first)
            }
        };
        let closes = match kind {
            TemporalAnnotationKind::Interval { .. } => matches!(self.peek(), Some(b']' | b')')),
            _ => self.peek() == Some(b']'),
        };
        if !closes {
            return None;
        }
        self.pos += 1;
        let annotation = TemporalAnnotation {
            span: self.span(start, self.pos),
            kind,
        };
        self.skip_blanks();
        let contains = self.keyword("contains");
        Some(Timing {
            annotation,
            contains,
        })
    }

    // ------------------------------------------------------------ expressions

    /// An expression as a whole (a statement's, an annotation's, a value).
    fn expr(&mut self) -> Option<Expr> {
        self.nodes = 0;
        self.binary(0)
    }

    /// Counts one operator, call or field; `None` past the builder's limit.
    fn node(&mut self) -> Option<()> {
        self.nodes += 1;
        (self.nodes <= MAX_EXPR_DEPTH).then_some(())
    }

    /// Operands joined by infix operators binding at least as tight as
    /// `min`: precedence climbing, which builds the tree the builder's two
    /// stacks build (left associative but for `implies`).
    fn binary(&mut self, min: u8) -> Option<Expr> {
        let mut lhs = self.operand()?;
        while let Some((op, len)) = self.infix() {
            if op.precedence() < min {
                break;
            }
            self.pos += len;
            self.skip_blanks();
            let tighter = if op.is_right_associative() {
                op.precedence()
            } else {
                op.precedence() + 1
            };
            // Counted before reading on: a chain of `implies` (right
            // associative) recurses once per operator.
            self.node()?;
            let rhs = self.binary(tighter)?;
            lhs = Expr {
                span: lhs.span.to(rhs.span),
                kind: ExprKind::Binary {
                    op,
                    lhs: Box::new(lhs),
                    rhs: Box::new(rhs),
                },
            };
        }
        Some(lhs)
    }

    /// The infix operator next, and its length (the grammar's `infix`).
    fn infix(&self) -> Option<(BinaryOp, usize)> {
        let next = self.peek_at(1);
        Some(match self.peek()? {
            b'=' if next == Some(b'=') => (BinaryOp::Eq, 2),
            b'!' if next == Some(b'=') => (BinaryOp::Ne, 2),
            b'<' if next == Some(b'=') => (BinaryOp::Le, 2),
            b'>' if next == Some(b'=') => (BinaryOp::Ge, 2),
            b'<' => (BinaryOp::Lt, 1),
            b'>' => (BinaryOp::Gt, 1),
            b'+' => (BinaryOp::Add, 1),
            b'-' => (BinaryOp::Sub, 1),
            b'*' => (BinaryOp::Mul, 1),
            b'/' => (BinaryOp::Div, 1),
            b'a' | b'o' | b'x' | b'i' => {
                let rest = &self.bytes[self.pos..self.end];
                let word_len = rest.iter().take_while(|&&b| is_word_byte(b)).count();
                // `and`, `or`, `xor`, `iff` or `implies`, as a whole word.
                let op = BinaryOp::from_token(&self.text[self.pos..self.pos + word_len])?;
                (op, word_len)
            }
            _ => return None,
        })
    }

    /// A number or a name, maybe called, then fields (`a.b(c).d`).
    fn operand(&mut self) -> Option<Expr> {
        let mut operand = match self.peek()? {
            b'0'..=b'9' => self.number()?,
            _ => self.name_ref()?,
        };
        while self.eat(b'.') {
            let range = self.ident()?;
            let name = self.name(range.clone())?;
            self.skip_blanks();
            self.node()?;
            let (args, end) = if self.peek() == Some(b'(') {
                let (args, end) = self.args()?;
                (Some(args), end)
            } else {
                (None, range.end)
            };
            operand = Expr {
                span: self.span(operand.span.start as usize, end),
                kind: ExprKind::Ref(Ref {
                    receiver: Some(Box::new(operand)),
                    name,
                    args,
                }),
            };
        }
        Some(operand)
    }

    /// Digits, maybe a fraction, not followed by a name's letter.
    fn number(&mut self) -> Option<Expr> {
        let start = self.pos;
        let digits = |r: &mut Self| {
            while r.peek().is_some_and(|b| b.is_ascii_digit()) {
                r.pos += 1;
            }
        };
        digits(self);
        let decimal =
            self.peek() == Some(b'.') && self.peek_at(1).is_some_and(|b| b.is_ascii_digit());
        if decimal {
            self.pos += 1;
            digits(self);
        }
        if self.peek().is_some_and(is_word_byte) {
            return None;
        }
        let text = &self.text[start..self.pos];
        let kind = if decimal {
            ExprKind::Decimal(text.to_string())
        } else {
            // Too large an integer is reported.
            ExprKind::Integer(text.parse().ok()?)
        };
        let span = self.span(start, self.pos);
        self.skip_blanks();
        Some(Expr { span, kind })
    }

    /// A name, maybe applied; the names with a meaning of their own become
    /// their nodes (`start(label)` and `end(label)` are left to pest).
    fn name_ref(&mut self) -> Option<Expr> {
        let range = self.ident()?;
        let ident_span = self.span(range.start, range.end);
        self.skip_blanks();
        if self.peek() == Some(b'(') {
            let name = self.name(range)?;
            self.node()?;
            let (args, end) = self.args()?;
            return Some(Expr {
                span: self.span(ident_span.start as usize, end),
                kind: ExprKind::Ref(Ref {
                    receiver: None,
                    name,
                    args: Some(args),
                }),
            });
        }
        let kind = match &self.text[range.clone()] {
            "true" => ExprKind::Bool(true),
            "false" => ExprKind::Bool(false),
            "infinity" => ExprKind::Infinity,
            "duration" => ExprKind::Duration,
            "start" => ExprKind::Timepoint(Timepoint::Start),
            "end" => ExprKind::Timepoint(Timepoint::End),
            _ => ExprKind::Ref(Ref {
                receiver: None,
                name: self.name(range)?,
                args: None,
            }),
        };
        Some(Expr {
            span: ident_span,
            kind,
        })
    }

    /// `(e, ...)` from its `(`; gives the arguments and the offset after `)`.
    fn args(&mut self) -> Option<(Vec<Expr>, usize)> {
        self.pos += 1;
        self.skip_blanks();
        let mut args = Vec::new();
        if self.peek() != Some(b')') {
            loop {
                args.push(self.binary(0)?);
                if self.peek() == Some(b')') {
                    break;
                }
                if !self.eat(b',') {
                    return None;
                }
            }
        }
        self.pos += 1;
        let end = self.pos;
        self.skip_blanks();
        Some((args, end))
    }
}

#[cfg(test)]
mod tests {
    //! The oracle of the fast reader is pest: random files read both ways
    //! must give the same nodes, spans and diagnostics. Files of the shapes
    //! the reader accepts must moreover be read by it, chunk by chunk (else
    //! the comparison would be pest against pest).

    use proptest::prelude::*;

    use super::*;
    use crate::{ParseOptions, Parsed, parse_with, prescan};

    fn both_ways(text: &str) -> (Parsed, Parsed) {
        let fast = parse_with(FileId(3), text, ParseOptions { fast_path: true });
        let pest = parse_with(FileId(3), text, ParseOptions { fast_path: false });
        (fast, pest)
    }

    fn assert_same_both_ways(text: &str) -> Result<(), TestCaseError> {
        let (fast, pest) = both_ways(text);
        prop_assert_eq!(&fast.document, &pest.document, "{:?}", text);
        prop_assert_eq!(&fast.diagnostics, &pest.diagnostics, "{:?}", text);
        Ok(())
    }

    /// The chunks of `text` that hold something and that the reader refuses.
    fn refused(text: &str) -> Vec<String> {
        let scan = prescan::scan(FileId(3), text);
        let blanked = prescan::blank_comments(text, &scan.comments);
        scan.chunks
            .iter()
            .filter(|c| !is_blank(&blanked, (*c).clone()))
            .filter(|c| !read_item(FileId(3), &blanked, (*c).clone(), &mut Vec::new()))
            .map(|c| text[c.clone()].to_string())
            .collect()
    }

    // ------------------------------------------------------------ accepted shapes

    /// Blanks, maybe none, comments included.
    fn gap() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![
            "",
            "",
            " ",
            " ",
            "  ",
            "\n",
            "\t",
            "\r\n",
            "\x0C",
            " /* c */ ",
            " // c\n",
        ])
    }

    /// Blanks between two words: at least one.
    fn sep() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![" ", " ", "\n  ", "\t", " /* c */ ", " // c\n"])
    }

    fn plain_name() -> impl Strategy<Value = String> {
        prop_oneof![
            prop::sample::select(vec![
                "a",
                "r1",
                "loc",
                "Robot",
                "_t",
                "x_2",
                "starting",
                "endpoint",
                "goal_x",
                "durationMax",
                "in",
                "use",
                "instances",
                "actionx",
                "allx",
                "orx",
                "contains_",
                "not_x",
                "ordered_list",
                "trueish",
                "end_",
            ])
            .prop_map(str::to_string),
            "[a-zA-Z_][a-zA-Z0-9_]{0,8}".prop_filter("not a keyword", |s| !is_keyword(s)),
        ]
    }

    fn literal() -> impl Strategy<Value = String> {
        prop_oneof![
            (0u32..100_000).prop_map(|n| n.to_string()),
            Just("007".to_string()),
            (0u32..100, 0u32..1000).prop_map(|(a, b)| format!("{a}.{b}")),
            prop::sample::select(vec![
                "true", "false", "start", "end", "infinity", "duration"
            ])
            .prop_map(str::to_string),
        ]
    }

    fn infix() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![
            "==", "!=", "<", "<=", ">", ">=", "+", "-", "*", "/", "and", "or", "xor", "iff",
            "implies",
        ])
    }

    /// `e, e, ...` inside parentheses.
    fn args(inner: BoxedStrategy<String>) -> impl Strategy<Value = String> {
        (prop::collection::vec((gap(), inner, gap()), 0..4)).prop_map(|args| {
            let parts: Vec<String> = args
                .into_iter()
                .map(|(a, e, b)| format!("{a}{e}{b}"))
                .collect();
            format!("({})", parts.join(","))
        })
    }

    /// Names, calls, fields and literals.
    fn operand() -> BoxedStrategy<String> {
        let leaf = prop_oneof![3 => plain_name(), 1 => literal()];
        leaf.prop_recursive(3, 12, 3, |inner| {
            prop_oneof![
                (plain_name(), gap(), args(inner.clone().boxed()))
                    .prop_map(|(n, g, a)| format!("{n}{g}{a}")),
                (
                    inner.clone(),
                    gap(),
                    gap(),
                    plain_name(),
                    prop::option::of((gap(), args(inner.boxed())))
                )
                    .prop_map(|(r, g1, g2, n, call)| match call {
                        Some((g3, a)) => format!("{r}{g1}.{g2}{n}{g3}{a}"),
                        None => format!("{r}{g1}.{g2}{n}"),
                    }),
            ]
        })
        .boxed()
    }

    /// Operands joined by infix operators.
    fn expr() -> BoxedStrategy<String> {
        (
            operand(),
            prop::collection::vec((sep(), infix(), sep(), operand()), 0..4),
        )
            .prop_map(|(first, rest)| {
                rest.into_iter()
                    .fold(first, |e, (a, op, b, x)| format!("{e}{a}{op}{b}{x}"))
            })
            .boxed()
    }

    /// `[all]`, `[e]`, `[e, e]`, `[e, e)`, maybe followed by `contains`.
    fn timing() -> impl Strategy<Value = String> {
        let annotation = prop_oneof![
            (gap(), gap()).prop_map(|(a, b)| format!("[{a}all{b}]")),
            (gap(), expr(), gap()).prop_map(|(a, e, b)| format!("[{a}{e}{b}]")),
            (
                gap(),
                expr(),
                gap(),
                gap(),
                expr(),
                gap(),
                prop::sample::select(vec!["]", ")"])
            )
                .prop_map(|(a, s, b, c, e, d, close)| format!("[{a}{s}{b},{c}{e}{d}{close}")),
        ];
        (annotation, gap(), prop::option::of(sep())).prop_map(|(a, g, contains)| match contains {
            Some(s) => format!("{a}{g}contains{s}"),
            None => format!("{a}{g}"),
        })
    }

    /// A statement the reader accepts: no diagnostic can come of it.
    fn simple_statement() -> impl Strategy<Value = String> {
        let body = prop_oneof![
            expr(),
            (operand(), gap(), gap(), expr()).prop_map(|(l, a, b, v)| format!("{l}{a}:={b}{v}")),
            (operand(), gap(), gap(), operand(), gap(), gap(), expr())
                .prop_map(|(l, a, b, f, c, d, t)| format!("{l}{a}=={b}{f}{c}:->{d}{t}")),
        ];
        (prop::option::of(timing()), body, gap()).prop_filter_map(
            "`duration :=` is an action's",
            |(timing, body, g)| {
                let timing = timing.unwrap_or_default();
                (!body.starts_with("duration")).then(|| format!("{timing}{body}{g};"))
            },
        )
    }

    fn instance_decl() -> impl Strategy<Value = String> {
        (
            sep(),
            plain_name(),
            sep(),
            prop::collection::vec((plain_name(), gap(), gap()), 1..4),
            gap(),
        )
            .prop_map(|(s1, ty, s2, names, g)| {
                let names: Vec<String> = names
                    .into_iter()
                    .map(|(n, a, b)| format!("{a}{n}{b}"))
                    .collect();
                format!("instance{s1}{ty}{s2}{}{g};", names.join(","))
            })
    }

    fn action_decl() -> impl Strategy<Value = String> {
        let param = (gap(), plain_name(), sep(), plain_name(), gap())
            .prop_map(|(a, t, s, n, b)| format!("{a}{t}{s}{n}{b}"));
        let item = prop_oneof![
            1 => (gap(), gap(), expr(), gap()).prop_map(|(a, b, e, c)| format!("duration{a}:={b}{e}{c};")),
            3 => simple_statement(),
        ];
        (
            sep(),
            plain_name(),
            gap(),
            prop::collection::vec(param, 0..3),
            gap(),
            prop::collection::vec((gap(), item), 0..5),
            gap(),
        )
            .prop_map(|(s, name, g1, params, g2, body, g3)| {
                let body: String = body.into_iter().map(|(g, i)| format!("{g}{i}")).collect();
                format!(
                    "action{s}{name}{g1}({}){g2}{{{body}{g3}}};",
                    params.join(",")
                )
            })
    }

    fn simple_item() -> impl Strategy<Value = String> {
        prop_oneof![4 => simple_statement(), 1 => instance_decl(), 1 => action_decl()]
    }

    fn file(item: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
        prop::collection::vec((gap(), item), 0..8).prop_map(|items| {
            items
                .into_iter()
                .map(|(g, i)| format!("{g}{i}"))
                .collect::<String>()
        })
    }

    // ------------------------------------------------------------ everything else

    /// Items the reader leaves to pest (other constructs, keywords as names,
    /// errors, white space it does not know), and pieces of items.
    fn other_item() -> impl Strategy<Value = String> {
        let fixed = prop::sample::select(vec![
            "type T < U with { variable X x; };",
            "fluent Loc at(Robot r);",
            "constant integer k := 3;",
            "predicate clear(Block b) := true;",
            "forall(T x) { x.a := b; };",
            "when [start] c { d := e; };",
            "when c { d := e; }",
            "[all] { a; b == c; };",
            "[all] contains s1 : task(a, b);",
            "[all] ordered(a(), b(x));",
            "goal [end] x == y;",
            "::(dispatchable(end))",
            "::(dispatchable(end));",
            ";",
            "x;;",
            "t :in start + [3, 5];",
            "end = start + 5;",
            "[start] end = start;",
            "f(x) :increase 3;",
            "x in {a, b};",
            "x == a and b :-> c;",
            "duration := 5;",
            "[start] x := 99999999999999999999;",
            "[all] forall(T x) { e } and b;",
            "when exists(T x) { e } { a := b; };",
            "(start, end] x == y;",
            "[start] not x;",
            "x := -3;",
            "x := (a + b) * c;",
            "end(s1) < start(s2);",
            "instance T start;",
            "instance (A or B) a;",
            "instance in {a};",
            "instance in a;",
            "action in(T x) { };",
            "action a() { motivated; constant L l; :decomposition { b(); }; };",
            "action a(integer n) { };",
            "action a() :: (x) { };",
            "action a() { duration :in [1, 2]; };",
            "action a() { duration == 3; };",
            "x := 3 y;",
            "x := 3x;",
            "x :== 3;",
            "f(a b);",
            "a.start := b;",
            "x\u{a0}:= 3;",
            "x := 3;\u{a0}",
            "x := 3;\u{b}",
            "x := yé;",
            "x := 3é;",
            "[all] f(x) == v :-> w",
            "action a() { x := 1; ",
            "}",
            "/* open",
        ]);
        prop_oneof![
            2 => fixed.prop_map(str::to_string),
            1 => (simple_statement(), 0usize..40).prop_map(|(s, cut)| {
                // A statement cut short, at a character boundary.
                let cut = (0..=cut.min(s.len())).rev().find(|&c| s.is_char_boundary(c)).unwrap_or(0);
                s[..cut].to_string()
            }),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        #[test]
        fn simple_files_are_read_fast_and_as_pest_reads_them(text in file(simple_item())) {
            prop_assert_eq!(refused(&text), Vec::<String>::new(), "{:?}", text);
            assert_same_both_ways(&text)?;
            prop_assert!(!both_ways(&text).0.has_errors(), "{:?}", text);
        }

        #[test]
        fn mixed_files_read_as_pest_reads_them(
            text in file(prop_oneof![2 => simple_item(), 1 => other_item()])
        ) {
            assert_same_both_ways(&text)?;
        }
    }

    #[test]
    fn long_operator_chains_are_left_to_pest_past_the_depth_limit() {
        for op in ["+", "implies"] {
            let chain = |n: usize| format!("x := a{};", format!(" {op} a").repeat(n));
            let at_limit = chain(MAX_EXPR_DEPTH);
            assert!(refused(&at_limit).is_empty());
            assert_same_both_ways(&at_limit).unwrap();
            let past = chain(MAX_EXPR_DEPTH + 1);
            assert_eq!(refused(&past).len(), 1);
            assert_same_both_ways(&past).unwrap();
            // Far past it, without exhausting the stack.
            let (fast, pest) = both_ways(&chain(100_000));
            assert!(fast.has_errors());
            assert_eq!(fast.diagnostics, pest.diagnostics);
        }
    }

    #[test]
    fn what_the_reader_leaves_to_pest_still_reads_the_same() {
        // Each of these, alone and between simple statements.
        let others = [
            "instance T start;",
            "instance in {a};",
            "instance in a;",
            "action in(T x) { };",
            "x := 3;\u{a0}",
            "x := 3;\u{b}",
            "[all] forall(T x) { e } and b;",
            "when exists(T x) { e } { a := b; };",
            "duration := 5;",
        ];
        for other in others {
            for text in [other.to_string(), format!("a := b;\n{other}\nc(d) == e;\n")] {
                assert_same_both_ways(&text).unwrap();
            }
        }
    }
}
