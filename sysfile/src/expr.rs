//! The expression language of system files: parse once into a flat tree, fold the parameters
//! into constants, evaluate over `f64` or hyper-dual numbers without allocating.
//!
//! Grammar: numbers (`1`, `2.5`, `1e-3`), names (states, inputs, parameters, `t`, `pi`),
//! `+ - * / ^` (`^` binds tighter than unary minus and is right-associative: `-x^2 = -(x²)`),
//! parentheses, and the functions `sin cos tan exp ln sqrt abs sign atan2 min max pow`.
//!
//! # Why a small compiler of our own, and not `exmex`, `evalexpr` or `fasteval`
//! The issue's needs: maintained, parse once, no allocation per evaluation, the function list
//! above, exact derivatives for the Lagrangian, and `f` from a file at most 3× the compiled Rust
//! model. Measured on this machine (a scratch crate, release, 10⁷ evaluations):
//! - `exmex` 0.21 (maintained, differentiates symbolically, allocates nothing per `eval`):
//!   the pendulum's `q̈` took 378 ns with `m, ℓ, g` as variables and 256 ns with them written
//!   as literals, against 45 ns for the Rust expression: 6–8×, over the bound. It has no
//!   `sign` (only `signum`) and no two-argument `pow(a, b)` without a custom operator
//!   factory, and its derivatives are new expressions, not forward-mode numbers.
//! - `evalexpr` 13: licensed AGPL-3.0-only, which this MIT/Apache-2.0 workspace cannot ship;
//!   it evaluates over a dynamically typed `Value` with a `HashMap` context.
//! - `fasteval` 0.2.4: last released in 2020 (unmaintained), no derivatives.
//!
//! This module is ~400 lines: a Pratt parser with byte spans (so a bad name is reported at its
//! own column), constant folding of every parameter (a file's `f` then does the work the Rust
//! model does, and no more), and one evaluator generic over [`Scalar`], so the same tree gives
//! `f64` values and exact second derivatives (hyper-dual numbers) for the Lagrangian.

use crate::dual::Scalar;

/// The longest expression a file may hold, in bytes: far above any textbook model (the
/// acrobot's Lagrangian is ~250 bytes) and small enough that recursion depth stays bounded.
pub const MAX_EXPR_LEN: usize = 4000;

/// The deepest nesting of parentheses and operators allowed (the recursive parser's and
/// evaluator's depth).
pub const MAX_DEPTH: usize = 64;

/// A byte range inside the expression's text.
pub type Span = (usize, usize);

/// The functions of the file format, with their arity.
pub const FUNCTIONS: &[(&str, usize)] = &[
    ("sin", 1),
    ("cos", 1),
    ("tan", 1),
    ("exp", 1),
    ("ln", 1),
    ("sqrt", 1),
    ("abs", 1),
    ("sign", 1),
    ("atan2", 2),
    ("min", 2),
    ("max", 2),
    ("pow", 2),
];

/// Names an expression may use without declaring them.
pub const RESERVED: &[&str] = &["t", "pi"];

/// One-argument functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum F1 {
    Neg,
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Sign,
}

/// Two-argument operators and functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum F2 {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
}

/// What a name stands for, as the caller resolves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sym {
    /// State component `i`.
    State(usize),
    /// Input `i`.
    Input(usize),
    /// Time.
    Time,
    /// A constant (a parameter's value, `pi`).
    Const(f64),
}

/// A node of the parsed tree; children are indices into [`Expr::nodes`].
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    Num(f64),
    Name(String),
    Un(F1, usize),
    Bin(F2, usize, usize),
}

/// A parsed expression: nodes in post-order (children before parents), the root last.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub nodes: Vec<Node>,
    pub spans: Vec<Span>,
}

/// A parse or compile error at a byte range of the expression's text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExprError {
    pub span: Span,
    pub message: String,
    pub kind: ExprErrorKind,
}

/// What kind of [`ExprError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExprErrorKind {
    Syntax,
    UnknownSymbol,
    TooLong,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Op(char),
}

fn lex(src: &str) -> Result<Vec<(Tok, Span)>, ExprError> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text = &src[start..i];
            let v: f64 = text.parse().map_err(|_| ExprError {
                span: (start, i),
                message: format!("'{text}' is not a number"),
                kind: ExprErrorKind::Syntax,
            })?;
            out.push((Tok::Num(v), (start, i)));
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((Tok::Ident(src[start..i].to_string()), (start, i)));
        } else if b"+-*/^(),".contains(&c) {
            if c == b'*' && b.get(i + 1) == Some(&b'*') {
                out.push((Tok::Op('^'), (i, i + 2)));
                i += 2;
            } else {
                out.push((Tok::Op(c as char), (i, i + 1)));
                i += 1;
            }
        } else {
            let ch = src[i..].chars().next().unwrap_or('?');
            return Err(ExprError {
                span: (i, i + ch.len_utf8()),
                message: format!("unexpected character '{ch}'"),
                kind: ExprErrorKind::Syntax,
            });
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, Span)>,
    pos: usize,
    end: usize,
    nodes: Vec<Node>,
    spans: Vec<Span>,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    fn here(&self) -> Span {
        self.toks
            .get(self.pos)
            .map_or((self.end, self.end), |t| t.1)
    }

    fn err(&self, span: Span, message: String) -> ExprError {
        ExprError {
            span,
            message,
            kind: ExprErrorKind::Syntax,
        }
    }

    fn push(&mut self, node: Node, span: Span) -> usize {
        self.nodes.push(node);
        self.spans.push(span);
        self.nodes.len() - 1
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ExprError {
                span: self.here(),
                message: format!("expression nested deeper than {MAX_DEPTH} levels"),
                kind: ExprErrorKind::TooLong,
            });
        }
        Ok(())
    }

    fn expect(&mut self, c: char) -> Result<(), ExprError> {
        match self.peek() {
            Some(Tok::Op(o)) if *o == c => {
                self.pos += 1;
                Ok(())
            }
            _ => Err(self.err(self.here(), format!("expected '{c}'"))),
        }
    }

    /// Binary operators by precedence: `+ -` (1), `* /` (2).
    fn binary(&mut self, level: u8) -> Result<usize, ExprError> {
        self.enter()?;
        let mut lhs = if level == 1 {
            self.binary(2)?
        } else {
            self.unary()?
        };
        loop {
            let op = match (level, self.peek()) {
                (1, Some(Tok::Op('+'))) => F2::Add,
                (1, Some(Tok::Op('-'))) => F2::Sub,
                (2, Some(Tok::Op('*'))) => F2::Mul,
                (2, Some(Tok::Op('/'))) => F2::Div,
                _ => break,
            };
            self.pos += 1;
            let rhs = if level == 1 {
                self.binary(2)?
            } else {
                self.unary()?
            };
            let span = (self.spans[lhs].0, self.spans[rhs].1);
            lhs = self.push(Node::Bin(op, lhs, rhs), span);
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<usize, ExprError> {
        self.enter()?;
        let r = match self.peek() {
            Some(Tok::Op('-')) => {
                let start = self.here().0;
                self.pos += 1;
                let a = self.unary()?;
                let span = (start, self.spans[a].1);
                Ok(self.push(Node::Un(F1::Neg, a), span))
            }
            Some(Tok::Op('+')) => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        };
        self.depth -= 1;
        r
    }

    fn power(&mut self) -> Result<usize, ExprError> {
        let base = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.pos += 1;
            let exp = self.unary()?;
            let span = (self.spans[base].0, self.spans[exp].1);
            return Ok(self.push(Node::Bin(F2::Pow, base, exp), span));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<usize, ExprError> {
        let span = self.here();
        match self.toks.get(self.pos).map(|t| t.0.clone()) {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(self.push(Node::Num(v), span))
            }
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                if let Some(Tok::Op('(')) = self.peek() {
                    return self.call(name, span);
                }
                Ok(self.push(Node::Name(name), span))
            }
            Some(Tok::Op('(')) => {
                self.pos += 1;
                let inner = self.binary(1)?;
                let close = self.here();
                self.expect(')')?;
                // The parentheses belong to the subexpression: messages quote them.
                self.spans[inner] = (span.0, close.1);
                Ok(inner)
            }
            Some(Tok::Op(c)) => Err(self.err(span, format!("unexpected '{c}'"))),
            None => Err(self.err(span, "unexpected end of expression".into())),
        }
    }

    fn call(&mut self, name: String, name_span: Span) -> Result<usize, ExprError> {
        let Some(&(_, arity)) = FUNCTIONS.iter().find(|(f, _)| *f == name) else {
            let known: Vec<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
            return Err(ExprError {
                span: name_span,
                message: format!(
                    "unknown function '{name}' (functions: {})",
                    known.join(", ")
                ),
                kind: ExprErrorKind::UnknownSymbol,
            });
        };
        self.expect('(')?;
        let mut args = vec![self.binary(1)?];
        while let Some(Tok::Op(',')) = self.peek() {
            self.pos += 1;
            args.push(self.binary(1)?);
        }
        let close = self.here();
        self.expect(')')?;
        let span = (name_span.0, close.1);
        if args.len() != arity {
            return Err(self.err(
                span,
                format!(
                    "{name} takes {arity} argument{}, got {}",
                    if arity == 1 { "" } else { "s" },
                    args.len()
                ),
            ));
        }
        let node = match (name.as_str(), args.as_slice()) {
            ("sin", &[a]) => Node::Un(F1::Sin, a),
            ("cos", &[a]) => Node::Un(F1::Cos, a),
            ("tan", &[a]) => Node::Un(F1::Tan, a),
            ("exp", &[a]) => Node::Un(F1::Exp, a),
            ("ln", &[a]) => Node::Un(F1::Ln, a),
            ("sqrt", &[a]) => Node::Un(F1::Sqrt, a),
            ("abs", &[a]) => Node::Un(F1::Abs, a),
            ("sign", &[a]) => Node::Un(F1::Sign, a),
            ("atan2", &[a, b]) => Node::Bin(F2::Atan2, a, b),
            ("min", &[a, b]) => Node::Bin(F2::Min, a, b),
            ("max", &[a, b]) => Node::Bin(F2::Max, a, b),
            (_, &[a, b]) => Node::Bin(F2::Pow, a, b),
            _ => unreachable!("arity checked above"),
        };
        Ok(self.push(node, span))
    }
}

impl Expr {
    /// Parses `src` (at most [`MAX_EXPR_LEN`] bytes).
    pub fn parse(src: &str) -> Result<Expr, ExprError> {
        if src.len() > MAX_EXPR_LEN {
            return Err(ExprError {
                span: (0, src.len()),
                message: format!(
                    "expression is {} bytes long; the limit is {MAX_EXPR_LEN}",
                    src.len()
                ),
                kind: ExprErrorKind::TooLong,
            });
        }
        let toks = lex(src)?;
        let mut p = Parser {
            toks,
            pos: 0,
            end: src.len(),
            nodes: Vec::new(),
            spans: Vec::new(),
            depth: 0,
        };
        if p.toks.is_empty() {
            return Err(p.err((0, src.len()), "empty expression".into()));
        }
        p.binary(1)?;
        if p.pos < p.toks.len() {
            let span = p.here();
            return Err(p.err(span, "unexpected text after the expression".into()));
        }
        Ok(Expr {
            nodes: p.nodes,
            spans: p.spans,
        })
    }

    /// The names the expression uses (with their spans), functions excluded.
    pub fn names(&self) -> impl Iterator<Item = (&str, Span)> {
        self.nodes
            .iter()
            .zip(&self.spans)
            .filter_map(|(n, &s)| match n {
                Node::Name(name) => Some((name.as_str(), s)),
                _ => None,
            })
    }

    /// Resolves every name through `resolve` and folds constant subtrees.
    pub fn compile(
        &self,
        resolve: impl Fn(&str) -> Option<Sym>,
        known: &[&str],
    ) -> Result<Compiled, ExprError> {
        let mut out = Compiled {
            ops: Vec::with_capacity(self.nodes.len()),
            spans: Vec::with_capacity(self.nodes.len()),
        };
        // Map from parse node to compiled node.
        let mut map = Vec::with_capacity(self.nodes.len());
        for (node, &span) in self.nodes.iter().zip(&self.spans) {
            let op = match node {
                Node::Num(v) => Op::Const(*v),
                Node::Name(name) => match resolve(name) {
                    Some(Sym::State(i)) => Op::State(i),
                    Some(Sym::Input(i)) => Op::Input(i),
                    Some(Sym::Time) => Op::Time,
                    Some(Sym::Const(v)) => Op::Const(v),
                    None => {
                        let hint = analytic::error::closest(name, known.iter().copied())
                            .map(|k| format!(" — did you mean '{k}'?"))
                            .unwrap_or_default();
                        return Err(ExprError {
                            span,
                            message: format!(
                                "unknown symbol '{name}'{hint} (known: {})",
                                known.join(", ")
                            ),
                            kind: ExprErrorKind::UnknownSymbol,
                        });
                    }
                },
                Node::Un(f, a) => {
                    let a = map[*a];
                    match out.ops[a] {
                        Op::Const(v) => Op::Const(apply1(*f, v)),
                        _ => Op::Un(*f, a),
                    }
                }
                Node::Bin(f, a, b) => {
                    let (a, b) = (map[*a], map[*b]);
                    match (out.ops[a], out.ops[b], f) {
                        (Op::Const(x), Op::Const(y), _) => Op::Const(apply2(*f, x, y)),
                        (_, Op::Const(y), F2::Pow) if y == y.trunc() && y.abs() <= 64.0 => {
                            Op::PowI(a, y as i32)
                        }
                        (_, Op::Const(y), F2::Pow) => Op::PowC(a, y),
                        // x / c = x · (1/c): one multiplication instead of a division, but
                        // only where 1/c is exact (a power of two), so the bits are those
                        // of the written formula.
                        (_, Op::Const(y), F2::Div) if is_power_of_two(y) => {
                            let c = out.push(Op::Const(1.0 / y), span);
                            Op::Bin(F2::Mul, a, c)
                        }
                        _ => Op::Bin(*f, a, b),
                    }
                }
            };
            map.push(out.push(op, span));
        }
        Ok(out)
    }
}

fn is_power_of_two(y: f64) -> bool {
    y != 0.0 && y.is_finite() && {
        let (m, _) = frexp(y.abs());
        m == 0.5
    }
}

fn frexp(x: f64) -> (f64, i32) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    if exp == 0 {
        return (x, 0); // subnormal: never treated as a power of two
    }
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, exp - 1022)
}

/// A compiled node: children are indices of earlier nodes; the root is last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    Const(f64),
    State(usize),
    Input(usize),
    Time,
    Un(F1, usize),
    Bin(F2, usize, usize),
    PowI(usize, i32),
    PowC(usize, f64),
}

/// A compiled expression: constants folded, names resolved. Evaluation allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    ops: Vec<Op>,
    spans: Vec<Span>,
}

/// Why a checked evaluation failed, at the span of the offending subexpression.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalIssue {
    /// A division whose denominator is exactly zero.
    DivisionByZero { span: Span, denominator: Span },
    /// A subexpression that evaluated to NaN or ±∞ from finite operands.
    NonFinite { span: Span, value: f64 },
}

#[inline(always)]
pub(crate) fn apply1<T: Scalar>(f: F1, a: T) -> T {
    let v = a.re();
    match f {
        F1::Neg => a.neg(),
        F1::Sin => {
            let (s, c) = v.sin_cos();
            a.chain(s, c, -s)
        }
        F1::Cos => {
            let (s, c) = v.sin_cos();
            a.chain(c, -s, -c)
        }
        F1::Tan => {
            let t = v.tan();
            let d = 1.0 + t * t;
            a.chain(t, d, 2.0 * t * d)
        }
        F1::Exp => {
            let e = v.exp();
            a.chain(e, e, e)
        }
        F1::Ln => a.chain(v.ln(), 1.0 / v, -1.0 / (v * v)),
        F1::Sqrt => {
            let s = v.sqrt();
            a.chain(s, 0.5 / s, -0.25 / (s * v))
        }
        F1::Abs => {
            let sg = sign(v);
            a.chain(v.abs(), sg, 0.0)
        }
        F1::Sign => a.chain(sign(v), 0.0, 0.0),
    }
}

/// `sign(0) = 0`, as in mathematics (Rust's `signum(0.0)` is 1).
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        v // 0 (or NaN)
    }
}

#[inline(always)]
pub(crate) fn apply2<T: Scalar>(f: F2, a: T, b: T) -> T {
    match f {
        F2::Add => a.add(b),
        F2::Sub => a.sub(b),
        F2::Mul => a.mul(b),
        F2::Div => a.div(b),
        F2::Pow => a.pow(b),
        F2::Atan2 => a.atan2(b),
        F2::Min => {
            if b.re() < a.re() {
                b
            } else {
                a
            }
        }
        F2::Max => {
            if b.re() > a.re() {
                b
            } else {
                a
            }
        }
    }
}

impl Compiled {
    fn push(&mut self, op: Op, span: Span) -> usize {
        self.ops.push(op);
        self.spans.push(span);
        self.ops.len() - 1
    }

    /// The nodes, root last.
    pub(crate) fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The expression is one state component (`f = ["qdot", …]`): its index.
    pub fn as_state(&self) -> Option<usize> {
        match self.ops.last() {
            Some(Op::State(i)) => Some(*i),
            _ => None,
        }
    }

    /// The value, when the expression folded to a constant.
    pub fn as_const(&self) -> Option<f64> {
        match self.ops.last() {
            Some(Op::Const(v)) => Some(*v),
            _ => None,
        }
    }

    /// Uses any input (`u`)?
    pub fn uses_inputs(&self) -> bool {
        self.ops.iter().any(|o| matches!(o, Op::Input(_)))
    }

    /// Evaluates at states `x`, inputs `u` and time `t`. Allocates nothing.
    ///
    /// # Panics
    /// When `x` or `u` is shorter than the largest index the expression was compiled with.
    #[inline]
    pub fn eval<T: Scalar>(&self, x: &[T], u: &[T], t: T) -> T {
        self.node(self.ops.len() - 1, x, u, t)
    }

    #[inline]
    fn node<T: Scalar>(&self, i: usize, x: &[T], u: &[T], t: T) -> T {
        match self.ops[i] {
            Op::Const(v) => T::constant(v),
            Op::State(k) => x[k],
            Op::Input(k) => u[k],
            Op::Time => t,
            Op::Un(f, a) => apply1(f, self.node(a, x, u, t)),
            Op::Bin(f, a, b) => apply2(f, self.node(a, x, u, t), self.node(b, x, u, t)),
            Op::PowI(a, n) => self.node(a, x, u, t).powi(n),
            Op::PowC(a, c) => self.node(a, x, u, t).powc(c),
        }
    }

    /// Evaluates over `f64`, stopping at the first division by zero or the first subexpression
    /// that turns finite operands into a non-finite value (`ln(0)`, `sqrt(-1)`, an overflow).
    pub fn eval_checked(&self, x: &[f64], u: &[f64], t: f64) -> Result<f64, EvalIssue> {
        let mut vals = Vec::with_capacity(self.ops.len());
        for (i, op) in self.ops.iter().enumerate() {
            let v = match *op {
                Op::Const(v) => v,
                Op::State(k) => x[k],
                Op::Input(k) => u[k],
                Op::Time => t,
                Op::Un(f, a) => apply1(f, vals[a]),
                Op::Bin(f, a, b) => {
                    if f == F2::Div && vals[b] == 0.0 {
                        return Err(EvalIssue::DivisionByZero {
                            span: self.spans[i],
                            denominator: self.spans[b],
                        });
                    }
                    apply2(f, vals[a], vals[b])
                }
                Op::PowI(a, n) => {
                    if n < 0 && vals[a] == 0.0 {
                        return Err(EvalIssue::DivisionByZero {
                            span: self.spans[i],
                            denominator: self.spans[a],
                        });
                    }
                    Scalar::powi(vals[a], n)
                }
                Op::PowC(a, c) => vals[a].powf(c),
            };
            let inputs_finite = match *op {
                Op::Un(_, a) | Op::PowI(a, _) | Op::PowC(a, _) => vals[a].is_finite(),
                Op::Bin(_, a, b) => vals[a].is_finite() && vals[b].is_finite(),
                _ => true,
            };
            if !v.is_finite() && inputs_finite {
                return Err(EvalIssue::NonFinite {
                    span: self.spans[i],
                    value: v,
                });
            }
            vals.push(v);
        }
        Ok(vals[vals.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(src: &str, x: &[f64]) -> f64 {
        let e = Expr::parse(src).unwrap();
        let c = e
            .compile(
                |n| match n {
                    "a" => Some(Sym::State(0)),
                    "b" => Some(Sym::State(1)),
                    "k" => Some(Sym::Const(3.0)),
                    "pi" => Some(Sym::Const(std::f64::consts::PI)),
                    _ => None,
                },
                &["a", "b", "k"],
            )
            .unwrap();
        c.eval(x, &[], 0.0)
    }

    #[test]
    fn precedence_and_functions_follow_the_usual_rules() {
        let x = [0.7, -1.3];
        assert_eq!(eval("1 + 2 * 3", &x), 7.0);
        assert_eq!(eval("-a^2", &x), -(0.7f64 * 0.7));
        assert_eq!(eval("2^3^2", &x), 512.0);
        assert_eq!(eval("(a - b) / k", &x), (0.7 - -1.3) / 3.0);
        assert_eq!(eval("atan2(b, a)", &x), (-1.3f64).atan2(0.7));
        assert_eq!(eval("min(a, b) + max(a, b)", &x), 0.7 - 1.3);
        assert_eq!(eval("pow(a, 2.5)", &x), 0.7f64.powf(2.5));
        assert_eq!(eval("sign(b) * abs(b)", &x), -1.3);
        assert_eq!(eval("sign(0)", &x), 0.0);
        assert_eq!(eval("ln(exp(a))", &x), 0.7f64.exp().ln());
        assert_eq!(
            eval("sqrt(k) * tan(a) + sin(a)*cos(b)", &x),
            3f64.sqrt() * 0.7f64.tan() + 0.7f64.sin() * (-1.3f64).cos()
        );
        assert_eq!(eval("1e-3 * 2.5E2 + .5", &x), 1e-3 * 2.5e2 + 0.5);
        assert_eq!(eval("a**2", &x), 0.7 * 0.7);
    }

    #[test]
    fn errors_point_at_the_offending_text() {
        let e = Expr::parse("a + sinn(b)").unwrap_err();
        assert_eq!((e.span, e.kind), ((4, 8), ExprErrorKind::UnknownSymbol));
        let e = Expr::parse("a +").unwrap_err();
        assert_eq!(e.kind, ExprErrorKind::Syntax);
        let e = Expr::parse("atan2(a)").unwrap_err();
        assert!(e.message.contains("takes 2 arguments"), "{}", e.message);
        let parsed = Expr::parse("a * bb").unwrap();
        let e = parsed
            .compile(|n| (n == "a").then_some(Sym::State(0)), &["a", "b"])
            .unwrap_err();
        assert_eq!(e.span, (4, 6));
        assert!(e.message.contains("did you mean 'b'"), "{}", e.message);
        let deep = format!("{}a{}", "(".repeat(100), ")".repeat(100));
        assert_eq!(Expr::parse(&deep).unwrap_err().kind, ExprErrorKind::TooLong);
        let long = "a + ".repeat(MAX_EXPR_LEN / 4 + 1) + "a";
        assert_eq!(Expr::parse(&long).unwrap_err().kind, ExprErrorKind::TooLong);
    }

    #[test]
    fn parameters_fold_into_constants() {
        let e = Expr::parse("k * k / 2 + a").unwrap();
        let c = e
            .compile(
                |n| match n {
                    "a" => Some(Sym::State(0)),
                    "k" => Some(Sym::Const(3.0)),
                    _ => None,
                },
                &[],
            )
            .unwrap();
        // k·k/2 folds to one constant: Const, State, Add (+ the dead folded nodes before).
        assert!(matches!(c.ops.last(), Some(Op::Bin(F2::Add, _, _))));
        assert_eq!(c.eval(&[1.0], &[], 0.0), 5.5);
    }
}
