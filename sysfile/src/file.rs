//! Reading a system file: the TOML schema, with every field's position kept, so that each bad
//! file is refused in one line `file:line:column: message` naming the field and the value.

use std::ops::Range;

use analytic::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use analytic::{ModelError, Num, Params};
use serde::Deserialize;
use toml::Spanned;

use crate::error::{ErrorKind, FileError, line_col};
use crate::expr::{EvalIssue, Expr, ExprError, ExprErrorKind, FUNCTIONS, RESERVED, Span, Sym};
use crate::model::FileModel;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    system: Spanned<RawSystem>,
    #[serde(default)]
    params: RawParams,
    model: Spanned<RawModel>,
    lagrangian: Option<Spanned<RawLagrangian>>,
    body: Option<Spanned<toml::Value>>,
    joint: Option<Spanned<toml::Value>>,
    contact: Option<Spanned<toml::Value>>,
    actuator: Option<Spanned<toml::Value>>,
    state_map: Option<Spanned<toml::Value>>,
}

type Names = Spanned<Vec<Spanned<String>>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSystem {
    id: Spanned<String>,
    title: Option<String>,
    /// Where the system comes from (a book's exercise, a paper): shown where built-ins show
    /// their seed exercise.
    source: Option<String>,
    states: Names,
    units: Option<Names>,
    #[serde(default)]
    inputs: Option<Names>,
    input_units: Option<Names>,
    default_state: Spanned<Vec<Spanned<f64>>>,
    /// The states semi-implicit Euler updates last (positions); default: every state whose
    /// `f` is another state (`f = ["qdot", …]`), or the Lagrangian's coordinates.
    positions: Option<Names>,
    /// The box formula checks sample states from, `[lo, hi]` per state (default `[-2, 2]`).
    sample: Option<Spanned<Vec<[f64; 2]>>>,
}

/// `[params]` in the file's order.
#[derive(Default)]
struct RawParams(Vec<(String, Spanned<f64>)>);

impl<'de> Deserialize<'de> for RawParams {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = RawParams;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of parameter = number")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<RawParams, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, Spanned<f64>>()? {
                    out.push((k, v));
                }
                Ok(RawParams(out))
            }
        }
        d.deserialize_map(V)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModel {
    f: Names,
    energy: Option<Spanned<String>>,
    energy_scale: Option<Spanned<String>>,
    outputs: Option<Names>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)] // the file format's names: L and Q
struct RawLagrangian {
    L: Spanned<String>,
    Q: Names,
    coordinates: Option<Names>,
    velocities: Option<Names>,
}

/// An expression with where its text sits in the file.
#[derive(Debug, Clone)]
pub(crate) struct Located {
    pub expr: Expr,
    /// Byte offset of the expression's first character in the file; `exact` is false when the
    /// TOML string has escapes, and then `base` is the string's opening quote.
    base: usize,
    exact: bool,
    /// The expression as written (escapes resolved).
    text: String,
}

/// The Lagrangian section, parsed.
#[derive(Debug, Clone)]
pub(crate) struct LagrangianSrc {
    pub l: Located,
    pub q: Vec<Located>,
    /// State indices of the coordinates `q` and of their rates `q̇`.
    pub coords: Vec<usize>,
    pub vels: Vec<usize>,
}

/// A parsed, checked system file. [`SystemFile::build`] turns it into a model for any
/// parameter values.
#[derive(Debug, Clone)]
pub struct SystemFile {
    /// The file name as given.
    pub path: String,
    src: String,
    info: &'static ModelInfo,
    pub(crate) f: Vec<Located>,
    pub(crate) energy: Option<Located>,
    pub(crate) energy_scale: Option<Located>,
    pub(crate) outputs: Vec<Located>,
    pub(crate) lagrangian: Option<LagrangianSrc>,
    default_state: Vec<f64>,
    pub(crate) sample: Vec<(f64, f64)>,
}

/// The parse context: the file's name and text, for locating errors.
struct Ctx<'a> {
    path: &'a str,
    src: &'a str,
}

impl Ctx<'_> {
    fn at(&self, offset: usize, kind: ErrorKind, message: String) -> FileError {
        let (line, column) = line_col(self.src, offset);
        FileError {
            file: self.path.to_string(),
            line,
            column,
            kind,
            message,
        }
    }

    fn span<T>(&self, s: &Spanned<T>, kind: ErrorKind, message: String) -> FileError {
        self.at(s.span().start, kind, message)
    }

    fn expr(&self, field: &str, s: &Spanned<String>) -> Result<Located, FileError> {
        let r: Range<usize> = s.span();
        // A basic or literal string without escapes: its text sits between the quotes.
        let inner = self.src.get(r.start + 1..r.end.saturating_sub(1));
        let exact = inner == Some(s.get_ref().as_str());
        let base = if exact { r.start + 1 } else { r.start };
        let loc = |e: Expr| Located {
            expr: e,
            base,
            exact,
            text: s.get_ref().clone(),
        };
        Expr::parse(s.get_ref())
            .map(loc)
            .map_err(|e| self.expr_error(field, s.get_ref(), base, exact, &e))
    }

    fn expr_error(
        &self,
        field: &str,
        text: &str,
        base: usize,
        exact: bool,
        e: &ExprError,
    ) -> FileError {
        let kind = match e.kind {
            ExprErrorKind::Syntax => ErrorKind::Syntax,
            ExprErrorKind::UnknownSymbol => ErrorKind::UnknownSymbol,
            ExprErrorKind::TooLong => ErrorKind::TooLong,
        };
        let shown = if text.len() > 80 {
            format!("{}…", &text[..text.floor_char_boundary(77)])
        } else {
            text.to_string()
        };
        self.at(
            if exact { base + e.span.0 } else { base },
            kind,
            format!("{field} = \"{shown}\": {}", e.message),
        )
    }
}

/// Checks that `name` can be a symbol: an identifier, not a function or reserved name.
fn check_name(ctx: &Ctx, field: &str, s: &Spanned<String>) -> Result<(), FileError> {
    let n = s.get_ref();
    let ident = n
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ident {
        return Err(ctx.span(
            s,
            ErrorKind::BadName,
            format!("{field} '{n}': a name is letters, digits and '_', starting with a letter"),
        ));
    }
    if RESERVED.contains(&n.as_str()) || FUNCTIONS.iter().any(|f| f.0 == n) {
        return Err(ctx.span(
            s,
            ErrorKind::BadName,
            format!("{field} '{n}': reserved (t is time, pi is π, and the functions' names)"),
        ));
    }
    Ok(())
}

fn leak_str(s: &str) -> &'static str {
    Box::leak(s.to_string().into_boxed_str())
}

impl SystemFile {
    /// Reads and checks the file at `path`.
    pub fn load(path: &str) -> Result<SystemFile, FileError> {
        let src = std::fs::read_to_string(path).map_err(|e| FileError {
            file: path.to_string(),
            line: 1,
            column: 1,
            kind: ErrorKind::Io,
            message: format!("cannot read the system file: {e}"),
        })?;
        Self::parse(path, &src)
    }

    /// Parses and checks the text `src` of a file named `path` (the name is for messages).
    ///
    /// Every refusal is one [`FileError`]: an unknown symbol, a list of the wrong length, a
    /// duplicate name, a non-finite `f` or a division by zero at `x₀`, an expression too long.
    pub fn parse(path: &str, src: &str) -> Result<SystemFile, FileError> {
        let ctx = Ctx { path, src };
        let raw: RawFile = toml::from_str(src).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            ctx.at(
                offset,
                ErrorKind::Toml,
                e.message().trim().replace('\n', " "),
            )
        })?;
        for (name, section) in [
            ("[[body]]", &raw.body),
            ("[[joint]]", &raw.joint),
            ("[[contact]]", &raw.contact),
            ("[[actuator]]", &raw.actuator),
            ("[state_map]", &raw.state_map),
        ] {
            if let Some(s) = section {
                return Err(ctx.span(
                    s,
                    ErrorKind::Unsupported,
                    format!(
                        "{name}: the mechanism builder is not in this version yet; remove the \
                         mechanism sections to check f (and the Lagrangian) on their own"
                    ),
                ));
            }
        }
        let sys = raw.system.get_ref();
        let id = sys.id.get_ref();
        let id_ok = !id.is_empty()
            && id
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
        if !id_ok {
            return Err(ctx.span(
                &sys.id,
                ErrorKind::BadName,
                format!("system.id = \"{id}\": an id is kebab-case (a-z, 0-9, '-')"),
            ));
        }
        let states = sys.states.get_ref();
        if states.is_empty() {
            return Err(ctx.span(
                &sys.states,
                ErrorKind::WrongCount,
                "system.states is empty".into(),
            ));
        }
        if states.len() > crate::integrate::MAX_STATES {
            return Err(ctx.span(
                &sys.states,
                ErrorKind::WrongCount,
                format!(
                    "system.states has {} entries; at most {} are supported",
                    states.len(),
                    crate::integrate::MAX_STATES
                ),
            ));
        }
        let empty = Spanned::new(0..0, Vec::new());
        let inputs = sys.inputs.as_ref().unwrap_or(&empty).get_ref();
        if inputs.len() > crate::integrate::MAX_INPUTS {
            return Err(ctx.span(
                sys.inputs.as_ref().unwrap_or(&empty),
                ErrorKind::WrongCount,
                format!(
                    "system.inputs has {} entries; at most {} are supported",
                    inputs.len(),
                    crate::integrate::MAX_INPUTS
                ),
            ));
        }
        // In the file's order (a TOML table's keys come sorted).
        let mut params: Vec<&(String, Spanned<f64>)> = raw.params.0.iter().collect();
        params.sort_by_key(|(_, v)| v.span().start);
        // Names: identifiers, not reserved, each declared once among states, inputs, params.
        let mut seen: Vec<(String, &'static str)> = Vec::new();
        let mut declare = |field: &'static str, s: &Spanned<String>| -> Result<(), FileError> {
            check_name(&ctx, field, s)?;
            if let Some((_, first)) = seen.iter().find(|(n, _)| n == s.get_ref()) {
                return Err(ctx.span(
                    s,
                    ErrorKind::Duplicate,
                    format!(
                        "{field} '{}': the name is already declared as a {first}",
                        s.get_ref()
                    ),
                ));
            }
            seen.push((s.get_ref().clone(), field));
            Ok(())
        };
        for s in states {
            declare("state", s)?;
        }
        for s in inputs {
            declare("input", s)?;
        }
        for &(name, value) in &params {
            declare("parameter", &Spanned::new(value.span(), name.clone()))?;
            if !value.get_ref().is_finite() {
                return Err(ctx.span(
                    value,
                    ErrorKind::NonFinite,
                    format!(
                        "params.{name} = {}: must be a finite number",
                        Num(*value.get_ref())
                    ),
                ));
            }
        }
        let count = |field: &str, list: &Spanned<Vec<Spanned<String>>>, want: usize, of: &str| {
            let got = list.get_ref().len();
            if got == want {
                Ok(())
            } else {
                Err(ctx.span(
                    list,
                    ErrorKind::WrongCount,
                    format!(
                        "{field} has {got} entr{}; expected {want}, one per {of}",
                        if got == 1 { "y" } else { "ies" }
                    ),
                ))
            }
        };
        let state_names: Vec<&str> = states.iter().map(|s| s.get_ref().as_str()).collect();
        let input_names: Vec<&str> = inputs.iter().map(|s| s.get_ref().as_str()).collect();
        if let Some(u) = &sys.units {
            count("system.units", u, states.len(), "state")?;
        }
        if let Some(u) = &sys.input_units {
            count("system.input_units", u, inputs.len(), "input")?;
        }
        let x0 = sys.default_state.get_ref();
        if x0.len() != states.len() {
            return Err(ctx.span(
                &sys.default_state,
                ErrorKind::WrongCount,
                format!(
                    "system.default_state has {} entries; expected {} ({})",
                    x0.len(),
                    states.len(),
                    state_names.join(", ")
                ),
            ));
        }
        for (v, name) in x0.iter().zip(&state_names) {
            if !v.get_ref().is_finite() {
                return Err(ctx.span(
                    v,
                    ErrorKind::NonFinite,
                    format!(
                        "system.default_state {name} = {}: must be a finite number",
                        Num(*v.get_ref())
                    ),
                ));
            }
        }
        let sample = match &sys.sample {
            None => vec![(-2.0, 2.0); states.len()],
            Some(b) => {
                if b.get_ref().len() != states.len() {
                    return Err(ctx.span(
                        b,
                        ErrorKind::WrongCount,
                        format!(
                            "system.sample has {} entries; expected {}, one [lo, hi] per state",
                            b.get_ref().len(),
                            states.len()
                        ),
                    ));
                }
                if let Some([lo, hi]) = b
                    .get_ref()
                    .iter()
                    .find(|[lo, hi]| !(lo.is_finite() && hi.is_finite() && lo < hi))
                {
                    return Err(ctx.span(
                        b,
                        ErrorKind::NonFinite,
                        format!(
                            "system.sample [{}, {}]: each box is [lo, hi] with finite lo < hi",
                            Num(*lo),
                            Num(*hi)
                        ),
                    ));
                }
                b.get_ref().iter().map(|&[lo, hi]| (lo, hi)).collect()
            }
        };
        let model = raw.model.get_ref();
        count("model.f", &model.f, states.len(), "state")?;
        let f = model
            .f
            .get_ref()
            .iter()
            .zip(&state_names)
            .map(|(s, name)| ctx.expr(&format!("model.f[{name}]"), s))
            .collect::<Result<Vec<_>, _>>()?;
        let energy = model
            .energy
            .as_ref()
            .map(|s| ctx.expr("model.energy", s))
            .transpose()?;
        let energy_scale = model
            .energy_scale
            .as_ref()
            .map(|s| ctx.expr("model.energy_scale", s))
            .transpose()?;
        let outputs = model
            .outputs
            .as_ref()
            .map(|o| {
                o.get_ref()
                    .iter()
                    .enumerate()
                    .map(|(i, s)| ctx.expr(&format!("model.outputs[{i}]"), s))
                    .collect::<Result<Vec<_>, _>>()
            })
            .transpose()?
            .unwrap_or_default();
        let state_index = |field: &str, s: &Spanned<String>| {
            state_names
                .iter()
                .position(|n| n == s.get_ref())
                .ok_or_else(|| {
                    ctx.span(
                        s,
                        ErrorKind::UnknownSymbol,
                        format!(
                            "{field} '{}' is not a state (states: {})",
                            s.get_ref(),
                            state_names.join(", ")
                        ),
                    )
                })
        };
        let lagrangian = match &raw.lagrangian {
            None => None,
            Some(lag) => {
                let lag = lag.get_ref();
                let n = states.len();
                let (coords, vels) = match (&lag.coordinates, &lag.velocities) {
                    (Some(c), Some(v)) => {
                        count("lagrangian.velocities", v, c.get_ref().len(), "coordinate")?;
                        let c = c
                            .get_ref()
                            .iter()
                            .map(|s| state_index("lagrangian.coordinates", s))
                            .collect::<Result<Vec<_>, _>>()?;
                        let v = v
                            .get_ref()
                            .iter()
                            .map(|s| state_index("lagrangian.velocities", s))
                            .collect::<Result<Vec<_>, _>>()?;
                        (c, v)
                    }
                    (None, None) if n.is_multiple_of(2) => {
                        ((0..n / 2).collect(), (n / 2..n).collect())
                    }
                    _ => {
                        return Err(ctx.span(
                            &lag.Q,
                            ErrorKind::WrongCount,
                            format!(
                                "lagrangian: give both coordinates and velocities (the default, the first half of the \
                                 states then their rates, needs an even number of states; there are {n})"
                            ),
                        ));
                    }
                };
                if coords.len() + vels.len() != n || {
                    let mut all: Vec<usize> = coords.iter().chain(&vels).copied().collect();
                    all.sort_unstable();
                    all.dedup();
                    all.len() != n
                } {
                    return Err(ctx.span(
                        &lag.Q,
                        ErrorKind::WrongCount,
                        "lagrangian: coordinates and velocities must together name every state once".into(),
                    ));
                }
                count("lagrangian.Q", &lag.Q, coords.len(), "coordinate")?;
                let l = ctx.expr("lagrangian.L", &lag.L)?;
                let q = lag
                    .Q
                    .get_ref()
                    .iter()
                    .enumerate()
                    .map(|(i, s)| ctx.expr(&format!("lagrangian.Q[{}]", state_names[coords[i]]), s))
                    .collect::<Result<Vec<_>, _>>()?;
                Some(LagrangianSrc { l, q, coords, vels })
            }
        };
        // The static description, leaked once per loaded file.
        let units = |list: &Option<Names>, i: usize| {
            list.as_ref()
                .map_or("1", |u| leak_str(u.get_ref()[i].get_ref()))
        };
        let state_vars: Vec<Var> = state_names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let n = leak_str(n);
                Var::new(n, n, units(&sys.units, i))
            })
            .collect();
        let input_vars: Vec<Var> = input_names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let n = leak_str(n);
                Var::new(n, n, units(&sys.input_units, i))
            })
            .collect();
        let output_vars: Vec<Var> = (0..outputs.len())
            .map(|i| {
                let n = leak_str(&format!("y{}", i + 1));
                Var::new(n, n, "1")
            })
            .collect();
        let param_specs: Vec<ParamSpec> = params
            .iter()
            .map(|(name, v)| ParamSpec {
                name: leak_str(name),
                symbol: leak_str(name),
                unit: "",
                default: *v.get_ref(),
                domain: Domain::Any,
                doc: "from the system file",
            })
            .collect();
        let positions: Vec<usize> = match (&sys.positions, &lagrangian) {
            (Some(p), _) => p
                .get_ref()
                .iter()
                .map(|s| state_index("system.positions", s))
                .collect::<Result<_, _>>()?,
            (None, Some(l)) => l.coords.clone(),
            (None, None) => f
                .iter()
                .enumerate()
                .filter(|(i, e)| {
                    matches!(e.expr.nodes.as_slice(), [crate::expr::Node::Name(n)] if state_names.iter().position(|s| s == n).is_some_and(|j| j != *i))
                })
                .map(|(i, _)| i)
                .collect(),
        };
        let mut variants = vec![VariantSpec {
            name: "file",
            doc: "f as written in the file's [model]",
        }];
        if lagrangian.is_some() {
            variants.push(VariantSpec {
                name: "lagrangian",
                doc: "the equations of motion of the file's [lagrangian], derived by exact differentiation",
            });
        }
        let info: &'static ModelInfo = Box::leak(Box::new(ModelInfo {
            id: leak_str(id),
            exercise: leak_str(sys.source.as_deref().unwrap_or("system file")),
            title: leak_str(sys.title.as_deref().unwrap_or(id)),
            kind: Kind::Continuous,
            states: Box::leak(state_vars.into_boxed_slice()),
            inputs: Box::leak(input_vars.into_boxed_slice()),
            outputs: Box::leak(output_vars.into_boxed_slice()),
            params: Box::leak(param_specs.into_boxed_slice()),
            variants: Box::leak(variants.into_boxed_slice()),
            positions: Box::leak(positions.into_boxed_slice()),
            separable: false,
            energy: energy.as_ref().map(|_| "E"),
            linear_per_book: None,
        }));
        let file = SystemFile {
            path: path.to_string(),
            src: src.to_string(),
            info,
            f,
            energy,
            energy_scale,
            outputs,
            lagrangian,
            default_state: x0.iter().map(|v| *v.get_ref()).collect(),
            sample,
        };
        // Every name resolves, and every f is finite at x₀ (u = 0, t = 0), with the defaults.
        let defaults = Params::defaults(info);
        file.compile_all(&defaults)?;
        file.check_at_x0(&defaults)?;
        Ok(file)
    }

    /// The static description (names, units, parameter defaults from the file).
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// `x₀` from `[system] default_state`.
    pub fn default_state(&self) -> &[f64] {
        &self.default_state
    }

    /// The symbol table for `params`: states, inputs, `t`, `pi`, parameters folded to values.
    pub(crate) fn resolver<'a>(&'a self, params: &'a Params) -> impl Fn(&str) -> Option<Sym> + 'a {
        move |name: &str| {
            let info = self.info;
            if let Some(i) = info.states.iter().position(|v| v.name == name) {
                return Some(Sym::State(i));
            }
            if let Some(i) = info.inputs.iter().position(|v| v.name == name) {
                return Some(Sym::Input(i));
            }
            if let Some((_, v)) = params.iter().find(|(n, _)| *n == name) {
                return Some(Sym::Const(v));
            }
            match name {
                "t" => Some(Sym::Time),
                "pi" => Some(Sym::Const(std::f64::consts::PI)),
                _ => None,
            }
        }
    }

    /// Every declared name, for "did you mean" and "known:" in messages.
    pub(crate) fn known(&self) -> Vec<&'static str> {
        let info = self.info;
        info.states
            .iter()
            .chain(info.inputs)
            .map(|v| v.name)
            .chain(info.params.iter().map(|p| p.name))
            .chain(RESERVED.iter().copied())
            .collect()
    }

    /// Compiles every expression for `params`; the first unresolved name is the error.
    fn compile_all(&self, params: &Params) -> Result<FileModel, FileError> {
        FileModel::compile(self, params).map_err(|(field, loc, e)| {
            let ctx = Ctx {
                path: &self.path,
                src: &self.src,
            };
            ctx.expr_error(&field, &self.text_of(loc), loc.base, loc.exact, &e)
        })
    }

    fn text_of(&self, loc: &Located) -> String {
        loc.text.clone()
    }

    /// `f` (and the Lagrangian's generalised forces) at `x₀`, `u = 0`, `t = 0`: no division by
    /// zero, nothing non-finite.
    fn check_at_x0(&self, params: &Params) -> Result<(), FileError> {
        let model = self.compile_all(params)?;
        let x0 = &self.default_state;
        let u0 = vec![0.0; self.info.m()];
        let ctx = Ctx {
            path: &self.path,
            src: &self.src,
        };
        let exprs = self
            .f
            .iter()
            .zip(model.f_compiled())
            .enumerate()
            .map(|(i, (loc, c))| (format!("model.f[{}]", self.info.states[i].name), loc, c));
        for (field, loc, c) in exprs {
            if let Err(issue) = c.eval_checked(x0, &u0, 0.0) {
                let text = self.text_of(loc);
                let at = |s: Span| if loc.exact { loc.base + s.0 } else { loc.base };
                let piece = |s: Span| text.get(s.0..s.1).map(str::to_string).unwrap_or_default();
                let state = self
                    .info
                    .states
                    .iter()
                    .zip(x0)
                    .map(|(v, x)| format!("{} = {}", v.name, Num(*x)))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(match issue {
                    EvalIssue::DivisionByZero { span, denominator } => ctx.at(
                        at(denominator),
                        ErrorKind::DivisionByZero,
                        format!(
                            "{field}: division by zero at the initial state ({state}, u = 0): '{}' is 0 in '{}'",
                            piece(denominator),
                            piece(span)
                        ),
                    ),
                    EvalIssue::NonFinite { span, value } => ctx.at(
                        at(span),
                        ErrorKind::NonFinite,
                        format!(
                            "{field}: '{}' = {} at the initial state ({state}, u = 0): f must be finite there",
                            piece(span),
                            Num(value)
                        ),
                    ),
                });
            }
        }
        if let Some(lag) = &model.lagrangian
            && let Err(e) = lag.field_checked(x0, &u0)
        {
            let l = &self.lagrangian.as_ref().expect("compiled from it").l;
            return Err(ctx.at(l.base, ErrorKind::Singular, format!("lagrangian.L: {e}")));
        }
        Ok(())
    }

    /// The model for validated `params` (see [`Params::resolve`] with [`SystemFile::info`]):
    /// variant 0 is the file's `f`, variant 1 (when the file has a `[lagrangian]`) the
    /// Lagrangian's equations of motion.
    pub fn build(&self, params: &Params, variant: usize) -> Result<FileModel, ModelError> {
        if variant >= self.info.variants.len() {
            return Err(ModelError::UnknownVariant {
                system: self.info.id,
                name: variant.to_string(),
                allowed: self
                    .info
                    .variants
                    .iter()
                    .map(|v| v.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let mut model = self
            .compile_all(params)
            .map_err(|e| ModelError::OutOfDomain {
                field: "system file".into(),
                value: f64::NAN,
                allowed: e.to_string(),
            })?;
        if variant == 1 {
            model.use_lagrangian();
        }
        Ok(model)
    }

    /// [`SystemFile::build`] with the file's own parameter values.
    pub fn build_default(&self, variant: usize) -> Result<FileModel, ModelError> {
        self.build(&Params::defaults(self.info), variant)
    }
}
