//! The one error of a bad system file: `file:line:column: message`, with its kind.

use std::fmt;

/// What is wrong with a system file (the list of bad files, §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// Not TOML, or a field of the wrong type, or an unknown field.
    Toml,
    /// An expression that does not parse.
    Syntax,
    /// A name no state, input or parameter declares.
    UnknownSymbol,
    /// A list with the wrong number of entries (`f`, `units`, `default_state`, `Q`).
    WrongCount,
    /// The same name declared twice (two states, a parameter named like a state …).
    Duplicate,
    /// A name that is not an identifier, or a reserved one.
    BadName,
    /// `f` (or a parameter, or `x₀`) is NaN or infinite.
    NonFinite,
    /// A division by zero at the initial state.
    DivisionByZero,
    /// An expression longer than [`crate::expr::MAX_EXPR_LEN`] or nested deeper than
    /// [`crate::expr::MAX_DEPTH`].
    TooLong,
    /// The Lagrangian's mass matrix `∂²L/∂q̇²` is singular at the initial state.
    Singular,
    /// A section the file format names that this version does not build yet.
    Unsupported,
}

/// A bad system file, located: prints as `file:line:column: message`. Front ends exit 2.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// Which of the bad-file cases.
    pub kind: ErrorKind,
    /// Names the field and the value.
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for FileError {}

/// `(line, column)`, 1-based, of byte `offset` of `src` (columns in characters).
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(src.len());
    while !src.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}
