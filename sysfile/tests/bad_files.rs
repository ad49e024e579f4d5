//! Bad system files (issue 14, §5): each is refused in one line `file:line:column: message`
//! naming the field and the value, with its [`ErrorKind`]; the parser never panics.

use proptest::prelude::*;
use sysfile::{ErrorKind, SystemFile};

const GOOD: &str = r#"[system]
id = "p"
states = ["q", "qdot"]
units = ["rad", "rad/s"]
inputs = ["u"]
default_state = [0.5, 0.0]

[params]
m = 1.0
l = 1.0
g = 9.81

[model]
f = ["qdot", "(u - m*g*l*sin(q)) / (m*l^2)"]
"#;

/// `GOOD` with `from` replaced by `to` (which must occur once).
fn bad(from: &str, to: &str) -> String {
    assert_eq!(GOOD.matches(from).count(), 1, "{from}");
    GOOD.replace(from, to)
}

/// Parses `src`, expects the error `kind` at `line:column` with every piece of `says` in it.
fn refused(src: &str, kind: ErrorKind, line: usize, column: usize, says: &[&str]) {
    let e = SystemFile::parse("bad.toml", src).expect_err("must be refused");
    let text = e.to_string();
    assert_eq!((e.kind, e.line, e.column), (kind, line, column), "{text}");
    assert!(
        text.starts_with(&format!("bad.toml:{line}:{column}: ")),
        "{text}"
    );
    assert!(!text.contains('\n'), "one line: {text}");
    for s in says {
        assert!(text.contains(s), "'{s}' missing from: {text}");
    }
}

#[test]
fn the_good_file_loads() {
    SystemFile::parse("good.toml", GOOD).unwrap();
}

#[test]
fn unknown_symbol_is_named_at_its_column() {
    let src = bad("m*g*l*sin(q)", "m*g*L*sin(q)");
    // `f = ["qdot", "(u - m*g*L` : L is at column 24 of line 14.
    refused(
        &src,
        ErrorKind::UnknownSymbol,
        14,
        24,
        &["model.f[qdot]", "unknown symbol 'L'", "did you mean 'l'"],
    );
    let src = bad("sin(q)", "sine(q)");
    refused(
        &src,
        ErrorKind::UnknownSymbol,
        14,
        26,
        &["unknown function 'sine'"],
    );
}

#[test]
fn wrong_number_of_f_entries() {
    let src = bad(r#"f = ["qdot", "#, r#"f = ["#);
    refused(
        &src,
        ErrorKind::WrongCount,
        14,
        5,
        &["model.f has 1 entry; expected 2, one per state"],
    );
}

#[test]
fn duplicate_names() {
    let src = bad("inputs = [\"u\"]", "inputs = [\"qdot\"]");
    refused(
        &src,
        ErrorKind::Duplicate,
        5,
        11,
        &["input 'qdot'", "already declared as a state"],
    );
    let src = bad("g = 9.81", "q = 9.81");
    refused(
        &src,
        ErrorKind::Duplicate,
        11,
        5,
        &["parameter 'q'", "already declared as a state"],
    );
    // Two parameters with one name: TOML itself refuses the duplicate key.
    let src = bad("g = 9.81", "g = 9.81\ng = 1.0");
    refused(&src, ErrorKind::Toml, 12, 1, &["duplicate key"]);
}

#[test]
fn non_finite_f_at_the_initial_state() {
    let src = bad("(u - m*g*l*sin(q))", "(u - m*g*l*ln(q - 0.5))");
    refused(
        &src,
        ErrorKind::NonFinite,
        14,
        26,
        &["model.f[qdot]", "'ln(q - 0.5)' = -inf", "q = 0.5"],
    );
    let src = bad("default_state = [0.5, 0.0]", "default_state = [0.5, nan]");
    refused(
        &src,
        ErrorKind::NonFinite,
        6,
        23,
        &["default_state qdot = NaN"],
    );
}

#[test]
fn division_by_zero_at_the_initial_state() {
    let src = bad("(m*l^2)", "(m*l^2*qdot)");
    refused(
        &src,
        ErrorKind::DivisionByZero,
        14,
        36,
        &["division by zero", "'(m*l^2*qdot)' is 0", "qdot = 0"],
    );
}

#[test]
fn expression_too_long_or_too_deep() {
    let first = "\"qdot\", ";
    let long = "q + ".repeat(1100) + "q";
    let src = bad(first, &format!("\"{long}\", "));
    refused(
        &src,
        ErrorKind::TooLong,
        14,
        7,
        &["4401 bytes long; the limit is 4000"],
    );
    let deep = format!("{}q{}", "(".repeat(40), ")".repeat(40));
    let src = bad(first, &format!("\"{deep}\", "));
    refused(
        &src,
        ErrorKind::TooLong,
        14,
        7 + 21,
        &["nested deeper than 64"],
    );
}

#[test]
fn syntax_errors_and_bad_names() {
    let src = bad("sin(q)", "sin(q");
    // The missing ")" is found at the end of the expression.
    refused(&src, ErrorKind::Syntax, 14, 42, &["expected ')'"]);
    let src = bad("states = [\"q\", \"qdot\"]", "states = [\"q\", \"sin\"]");
    refused(
        &src,
        ErrorKind::BadName,
        3,
        16,
        &["state 'sin'", "reserved"],
    );
    let src = bad("id = \"p\"", "id = \"My Pendulum\"");
    refused(
        &src,
        ErrorKind::BadName,
        2,
        6,
        &["system.id = \"My Pendulum\"", "kebab-case"],
    );
    let src = bad("[params]", "[parameters]");
    refused(&src, ErrorKind::Toml, 8, 2, &["unknown field `parameters`"]);
}

#[test]
fn list_lengths_are_checked() {
    let src = bad("units = [\"rad\", \"rad/s\"]", "units = [\"rad\"]");
    refused(
        &src,
        ErrorKind::WrongCount,
        4,
        9,
        &["system.units has 1 entry; expected 2"],
    );
    let src = bad("default_state = [0.5, 0.0]", "default_state = [0.5]");
    refused(
        &src,
        ErrorKind::WrongCount,
        6,
        17,
        &["default_state has 1 entries; expected 2 (q, qdot)"],
    );
    let src = format!(
        "{GOOD}\n[lagrangian]\nL = \"0.5*m*l^2*qdot^2 + m*g*l*cos(q)\"\nQ = [\"u\", \"0\"]\n"
    );
    refused(
        &src,
        ErrorKind::WrongCount,
        18,
        5,
        &["lagrangian.Q has 2 entries; expected 1, one per coordinate"],
    );
}

#[test]
fn a_lagrangian_without_kinetic_energy_is_singular() {
    let src = format!("{GOOD}\n[lagrangian]\nL = \"m*g*l*cos(q)\"\nQ = [\"u\"]\n");
    refused(
        &src,
        ErrorKind::Singular,
        17,
        6,
        &["mass matrix", "singular"],
    );
}

#[test]
fn the_mechanism_sections_are_refused_until_the_builder_exists() {
    let src = format!("{GOOD}\n[[body]]\nname = \"bob\"\nmass = 1.0\n");
    refused(
        &src,
        ErrorKind::Unsupported,
        16,
        1,
        &["[[body]]", "not in this version"],
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Any text: an error or a file, never a panic.
    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,300}") {
        let _ = SystemFile::parse("fuzz.toml", &src);
    }

    /// The good file with one expression replaced by arbitrary expression-like text.
    #[test]
    fn arbitrary_expressions_never_panic(e in "[-+*/^(),. 0-9a-z_]{0,60}") {
        let src = GOOD.replace("(u - m*g*l*sin(q)) / (m*l^2)", &e);
        if let Ok(file) = SystemFile::parse("fuzz.toml", &src) {
            use analytic::DynModel;
            let model = file.build_default(0).unwrap();
            let mut dx = [0.0; 2];
            model.f(0.0, &[0.3, -0.2], &[0.1], &mut dx);
        }
    }

    /// The good file with a few bytes changed.
    #[test]
    fn mutated_files_never_panic(pos in 0usize..300, byte in any::<u8>()) {
        let mut bytes = GOOD.as_bytes().to_vec();
        let i = pos % bytes.len();
        bytes[i] = byte;
        if let Ok(src) = String::from_utf8(bytes) {
            let _ = SystemFile::parse("fuzz.toml", &src);
        }
    }
}
