//! Trust horizons of unstable and chaotic scenarios (the upright cart-pole of exercise 1.5, the
//! pendulum released near q = π of exercise 1.4, the segway).
//!
//! Along a trajectory of an unstable model, any difference between two computations — the
//! engine's discretisation error, the reference's own tolerance, round-off — grows like a
//! perturbation of the model: `δ(t) ≈ δ(0)·e^{G(t)}`, where `G(t) = ∫ λ(s) ds` is the
//! cumulative log-growth of the leading perturbation. The harness measures `G` by carrying a
//! perturbation `δ` along the reference and renormalising it (Benettin's method), the growth
//! factors summed. The finite-time Lyapunov exponent over `[0, t]` is `λ = G(t)/t`.
//!
//! For a continuous model `δ` obeys the variational equation `δ̇ = J(x_ref(t), u)·δ`
//! ([`TwinMethod::Variational`]): each tick takes one trapezoidal step with the Jacobians at
//! the reference's states at both ends of the tick, each a finite difference of `f` (relative
//! step [`TWIN_SEPARATION`]). That costs `n + 1` evaluations of `f` a tick and an `n × n`
//! solve: 0.3–3 µs a tick, 2–5 % of a run's cost (`xval bench`'s twin column); the earlier *full twin* ([`TwinMethod::FullTwin`]: a second
//! converged reference started a tiny distance away, pulled back whenever it had grown or shrunk
//! by [`RENORMALISE`]) cost a second DOP853, 10–18 % of a run (issue 17). Both give the same
//! horizons within 5 % on every registered system (`tests/it/trust.rs`). A discrete map's
//! perturbation is the full twin still: there a twin is one evaluation of the map a tick.
//!
//! The reference itself is uncertain by its tolerance, `δ0 = max(atol, rtol·‖x0‖∞)`; after
//! the **trust horizon** `t* = ln(tol/δ0)/λ` (λ over `[0, t*]`, i.e. the first `t` with
//! `δ0·e^{G(t)} ≥ tol`) even the reference is not known to the state tolerance, so a run judges
//! its state error only on `[0, t*]`.
//!
//! Whether a divergence is a model error is read from its shape: an error that grows *as
//! perturbations do* (slope ≈ 1 of `ln e(t)` against `G(t)` while `G` spans two decades) is an
//! amplified seed, whose size `δ_e = e(t)/e^{G(t)}` says what seeded it — round-off (within
//! [`ROUND_OFF_ULPS`] ulps of the state),
//! the time discretisation (≈ the seed of semi-implicit Euler at the engine's substep), or
//! something the engine adds beyond it. An error that does not grow like a perturbation of the
//! model is not explained by the instability.

use analytic::{DynModel, Stepper};
use serde::{Deserialize, Serialize};

use crate::stats::max_abs_diff;

/// Initial separation of the twin, relative to `max(1, ‖x0‖∞)`: far above the reference's
/// tolerance (1e-12), far below any nonlinearity.
pub const TWIN_SEPARATION: f64 = 1e-8;

/// The twin is pulled back to [`TWIN_SEPARATION`] when its separation has grown or shrunk by
/// this factor, so that it stays linear and above round-off.
pub const RENORMALISE: f64 = 1e3;

/// How a run carries the perturbation that measures `G(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TwinMethod {
    /// The variational equation along the reference (a continuous model; a discrete map
    /// uses the full twin, one evaluation of the map a tick).
    #[default]
    Variational,
    /// A second converged reference from a perturbed state (the method before issue 17, kept
    /// to check the variational one against).
    FullTwin,
}

/// A seed within this many ulps of the state is round-off.
pub const ROUND_OFF_ULPS: f64 = 1e3;

/// Amplification over which a growth phase can be classified: two decades.
const CLASSIFIABLE_GROWTH: f64 = 4.605_170_185_988_092; // ln 100

/// The growth phase starts once perturbations have grown tenfold (the twin's direction has
/// turned into the leading one).
const PHASE_START: f64 = std::f64::consts::LN_10;

/// Errors beyond this fraction of `max(1, ‖x0‖∞)` are no longer small: the growth phase ends.
const SATURATION: f64 = 1e-2;

/// An engine error more than this many times the same-class integrator's (over the growth
/// phase, or at its worst in the judged window) is beyond time discretisation.
const BEYOND: f64 = 10.0;

/// Slope of `ln e` against `G` within which an error grows as perturbations do.
const FOLLOWS: (f64, f64) = (0.7, 1.3);

/// What seeded an error that grows as perturbations of the model do, or that it does not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Growth {
    /// Perturbations of the model grew less than 100× while the error was small: there is no
    /// amplification to explain the error by; it is what the engine and the model differ by.
    NoAmplification,
    /// The error is round-off amplified (its seed within [`ROUND_OFF_ULPS`] ulps of the
    /// state): not a model error.
    RoundOff,
    /// The error is the time-discretisation error amplified: it stays within 10× that of
    /// semi-implicit Euler at the engine's substep. Not a model error; a
    /// smaller step moves it.
    Discretisation,
    /// The error grows as perturbations do but is more than 10× the same-class integrator's
    /// (over the growth phase, or at its worst in the judged window): the engine adds error
    /// beyond time discretisation (constraint softness, or
    /// a model mismatch; `xval local` compares the vector fields state by state).
    BeyondDiscretisation,
    /// The error grows more slowly than perturbations of the model (a symplectic step keeps
    /// the orbit's energy, so its error is not amplified across it): the instability does not
    /// explain it, and it is judged by its size.
    Slower,
    /// The error grows faster than perturbations of the model: the instability does not
    /// explain it — a model or engine error.
    Faster,
}

impl Growth {
    /// One sentence for the human table.
    pub fn words(self) -> &'static str {
        match self {
            Growth::NoAmplification => {
                "no amplification: the error is what engine and model differ by"
            }
            Growth::RoundOff => "round-off amplified at the Lyapunov rate: not a model error",
            Growth::Discretisation => {
                "discretisation error amplified at the Lyapunov rate: not a model error"
            }
            Growth::BeyondDiscretisation => {
                "amplified from a seed beyond discretisation: the engine adds error (or the model differs)"
            }
            Growth::Slower => {
                "grows more slowly than perturbations of the model: not amplification"
            }
            Growth::Faster => {
                "grows faster than perturbations of the model: not amplification — a model or engine error"
            }
        }
    }
}

/// How one side's error grew during the growth phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorGrowth {
    pub kind: Growth,
    /// Slope of `ln e(t)` against `G(t)` over the growth phase (1: grows as perturbations do).
    pub slope: Option<f64>,
    /// `δ_e = exp(mean(ln e − G))`: the size the error would have had at t = 0.
    pub seed: Option<f64>,
    /// Geometric mean over the growth phase of this error over the same-class integrator's
    /// (the engine's only; 1: the error is the time discretisation's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub over_same_class: Option<f64>,
    /// Amplification `e^{ΔG}` spanned by the growth phase.
    pub amplification: f64,
}

/// The trust horizon of a run and the reading of its divergence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrustHorizon {
    /// Finite-time Lyapunov exponent `G(t)/t` over the judged window, 1/s (or 1/tick for a
    /// discrete system, with t = k·dt). `None` when the twin could not be tracked.
    pub lambda: Option<f64>,
    /// The reference's uncertainty at t = 0, `max(atol, rtol·‖x0‖∞)`.
    pub delta0: f64,
    /// `ln(tol/δ0)/λ`, s: beyond it the reference is not known to the state tolerance. `None`
    /// when perturbations do not grow (λ ≤ 0) or the twin failed.
    pub horizon: Option<f64>,
    /// True when the horizon is shorter than the run: the state error is judged on
    /// `[0, horizon]` only.
    pub limits_run: bool,
    /// Perturbation growth `e^{G(T)}` over the whole run.
    pub amplification: f64,
    /// The engine's state error over the judged window (equal to the whole run's when the
    /// horizon does not limit it).
    pub judged_error_max: f64,
    pub judged_t_max: f64,
    /// The same-class integrator's state error over the judged window.
    pub judged_same_class_max: f64,
    /// First time the engine's error exceeded the state tolerance, if it did.
    pub exceeded_at: Option<f64>,
    pub engine_growth: ErrorGrowth,
    pub same_class_growth: ErrorGrowth,
    /// Why the twin could not be tracked (it left the model's domain, vanished, blew up).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unavailable: Option<String>,
}

/// The tangent perturbation along the reference (see [`TwinMethod::Variational`]).
struct Tangent {
    model: Box<dyn DynModel>,
    /// `δ`, renormalised to `‖δ‖∞ = 1` after every tick.
    delta: Vec<f64>,
    /// Finite-difference step of each state, `TWIN_SEPARATION·max(1, |x0_i|)` (at least; see
    /// [`Tangent::jacobian`]).
    eps: Vec<f64>,
    /// The reference at the start of the tick, and the Jacobian there (row-major).
    x_prev: Vec<f64>,
    j_prev: Vec<f64>,
    /// The first tick's input (`None` before it).
    u_prev: Option<Vec<f64>>,
    t_prev: f64,
    log_growth: f64,
    failed: Option<String>,
    /// Scratch: `f` at the base point and a probe, the probe state, the Jacobian at the end of
    /// the tick, and the right-hand side.
    fx: Vec<f64>,
    fp: Vec<f64>,
    probe: Vec<f64>,
    j_next: Vec<f64>,
    a: Vec<f64>,
    rhs: Vec<f64>,
}

impl Tangent {
    fn new(model: &dyn DynModel, x0: &[f64]) -> Self {
        let n = x0.len();
        let failed = model
            .check_state(x0)
            .err()
            .map(|e| format!("the initial state leaves the model's domain: {e}"));
        Tangent {
            model: model.clone_box(),
            delta: vec![1.0; n],
            eps: x0
                .iter()
                .map(|v| TWIN_SEPARATION * v.abs().max(1.0))
                .collect(),
            x_prev: x0.to_vec(),
            j_prev: vec![0.0; n * n],
            u_prev: None,
            t_prev: 0.0,
            log_growth: 0.0,
            failed,
            fx: vec![0.0; n],
            fp: vec![0.0; n],
            probe: vec![0.0; n],
            j_next: vec![0.0; n * n],
            a: vec![0.0; n * n],
            rhs: vec![0.0; n],
        }
    }

    /// The Jacobian `∂f/∂x` at `(t, x, u)` into `out` (row-major), column by column: a forward
    /// difference of step `max(eps_i, TWIN_SEPARATION·|x_i|)`, or a backward one where the
    /// forward point leaves the model's domain (a non-finite `f`). Returns false when neither
    /// is finite.
    fn jacobian(&mut self, t: f64, x: &[f64], u: &[f64], which: Which) -> bool {
        let n = x.len();
        self.model.f(t, x, u, &mut self.fx);
        let out = match which {
            Which::Prev => &mut self.j_prev,
            Which::Next => &mut self.j_next,
        };
        for c in 0..n {
            let h = self.eps[c].max(TWIN_SEPARATION * x[c].abs());
            let mut done = false;
            for sign in [1.0, -1.0] {
                self.probe.copy_from_slice(x);
                self.probe[c] += sign * h;
                self.model.f(t, &self.probe, u, &mut self.fp);
                if self.fp.iter().all(|v| v.is_finite()) {
                    for r in 0..n {
                        out[r * n + c] = sign * (self.fp[r] - self.fx[r]) / h;
                    }
                    done = true;
                    break;
                }
            }
            if !done {
                return false;
            }
        }
        true
    }

    /// Carries `δ` over the tick ending at `t`, with input `u`, to the reference state `x_ref`:
    /// one trapezoidal step `(I − h/2·J₁)·δ₁ = (I + h/2·J₀)·δ₀` with the Jacobians at the
    /// reference's states at both ends of the tick. The trapezoidal rule is A-stable (a stiff
    /// stable mode — an RLC circuit's or a motor's electrical one — decays at any tick, where
    /// an explicit step would need substeps) and second order: for the chapter's ticks,
    /// `h·|λ| ≤ 0.05`, its growth rate is the exact one to `(hλ)²/12 ≤ 2e-4`.
    fn step(&mut self, t: f64, u: &[f64], x_ref: &[f64]) {
        if self.failed.is_some() {
            return;
        }
        let n = x_ref.len();
        let (t0, h) = (self.t_prev, t - self.t_prev);
        // The Jacobian at the start of the tick is the one computed at the end of the last
        // (under the last tick's input: for the chapter's models u enters f additively or
        // smoothly, and a change of u changes ∂f/∂x by O(Δu), once a tick), except on the first.
        if self.u_prev.is_none() {
            let x_prev = std::mem::take(&mut self.x_prev);
            let ok = self.jacobian(t0, &x_prev, u, Which::Prev);
            self.x_prev = x_prev;
            if !ok {
                self.failed = Some(format!(
                    "f is not finite on either side of the reference at t = {} s",
                    analytic::Num(t0)
                ));
                return;
            }
            self.u_prev = Some(u.to_vec());
        }
        if !self.jacobian(t, x_ref, u, Which::Next) {
            self.failed = Some(format!(
                "f is not finite on either side of the reference at t = {} s",
                analytic::Num(t)
            ));
            return;
        }
        // rhs = (I + h/2·J₀)·δ₀; j_next becomes I − h/2·J₁.
        for r in 0..n {
            let row = &self.j_prev[r * n..(r + 1) * n];
            let jd: f64 = row.iter().zip(&self.delta).map(|(a, d)| a * d).sum();
            self.rhs[r] = self.delta[r] + 0.5 * h * jd;
        }
        self.a.copy_from_slice(&self.j_next);
        for (i, v) in self.a.iter_mut().enumerate() {
            *v = if i / n == i % n { 1.0 } else { 0.0 } - 0.5 * h * *v;
        }
        if !solve(&mut self.a, &mut self.rhs, n) {
            self.failed = Some(format!(
                "I − h/2·J is singular at t = {} s",
                analytic::Num(t)
            ));
            return;
        }
        let size = norm(&self.rhs);
        if !size.is_finite() {
            self.failed = Some(format!(
                "the perturbation became {} at t = {} s",
                analytic::Num(size),
                analytic::Num(t)
            ));
            return;
        }
        if size == 0.0 {
            self.failed = Some(format!(
                "the perturbation vanished at t = {} s",
                analytic::Num(t)
            ));
            return;
        }
        self.log_growth += size.ln();
        for (d, v) in self.delta.iter_mut().zip(&self.rhs) {
            *d = v / size;
        }
        self.t_prev = t;
        self.x_prev.copy_from_slice(x_ref);
        std::mem::swap(&mut self.j_prev, &mut self.j_next);
    }
}

/// Which Jacobian of a [`Tangent`] to fill.
#[derive(Clone, Copy)]
enum Which {
    Prev,
    Next,
}

/// Solves `a·x = b` in place (`b` becomes `x`; `a`, row-major `n × n`, is overwritten) by
/// Gaussian elimination with partial pivoting. False when `a` is singular.
fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if a[p * n + k] == 0.0 || !a[p * n + k].is_finite() {
            return false;
        }
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
        }
        for i in k + 1..n {
            let l = a[i * n + k] / a[k * n + k];
            for c in k..n {
                a[i * n + c] -= l * a[k * n + c];
            }
            b[i] -= l * b[k];
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|c| a[k * n + c] * b[c]).sum();
        b[k] = (b[k] - s) / a[k * n + k];
    }
    true
}

/// The perturbation a tracker carries.
enum Perturbation {
    Full(Twin),
    Tangent(Box<Tangent>),
}

impl Perturbation {
    fn step(&mut self, t: f64, u: &[f64], x_ref: &[f64]) {
        match self {
            Perturbation::Full(twin) => twin.step(t, u, x_ref),
            Perturbation::Tangent(tangent) => tangent.step(t, u, x_ref),
        }
    }

    fn log_growth(&self) -> f64 {
        match self {
            Perturbation::Full(twin) => twin.log_growth,
            Perturbation::Tangent(tangent) => tangent.log_growth,
        }
    }

    fn failed(&self) -> Option<&String> {
        match self {
            Perturbation::Full(twin) => twin.failed.as_ref(),
            Perturbation::Tangent(tangent) => tangent.failed.as_ref(),
        }
    }
}

/// The renormalised twin of the reference.
struct Twin {
    stepper: Box<dyn Stepper>,
    x: Vec<f64>,
    separation: f64,
    /// `G` at the last renormalisation.
    banked: f64,
    /// `G(t)` now.
    log_growth: f64,
    failed: Option<String>,
}

impl Twin {
    /// A twin at `x0 + s·(1, …, 1)`, or `x0 − s·(1, …, 1)` if that leaves the domain.
    fn new(model: &dyn DynModel, mut stepper: Box<dyn Stepper>, x0: &[f64]) -> Self {
        let separation = TWIN_SEPARATION * norm(x0).max(1.0);
        let shifted = |sign: f64| x0.iter().map(|v| v + sign * separation).collect::<Vec<_>>();
        let start = [shifted(1.0), shifted(-1.0)]
            .into_iter()
            .find(|x| model.check_state(x).is_ok());
        let failed = match &start {
            None => Some("both twins x0 ± δ leave the model's domain".to_string()),
            Some(x) => stepper.reset(0.0, x).err().map(|e| e.to_string()),
        };
        Twin {
            stepper,
            x: start.unwrap_or_else(|| x0.to_vec()),
            separation,
            banked: 0.0,
            log_growth: 0.0,
            failed,
        }
    }

    /// Steps with the reference's input and measures the separation from `x_ref` (at `t`).
    fn step(&mut self, t: f64, u: &[f64], x_ref: &[f64]) {
        if self.failed.is_some() {
            return;
        }
        if let Err(e) = self.stepper.step(u) {
            self.failed = Some(format!("twin: {e}"));
            return;
        }
        self.stepper.state(&mut self.x);
        let d = max_abs_diff(&self.x, x_ref);
        if !d.is_finite() {
            self.failed = Some(format!(
                "twin separation became {} at t = {} s",
                analytic::Num(d),
                analytic::Num(t)
            ));
            return;
        }
        if d == 0.0 {
            self.failed = Some(format!(
                "the perturbation vanished at t = {} s (a contracting or quantised map)",
                analytic::Num(t)
            ));
            return;
        }
        self.log_growth = self.banked + (d / self.separation).ln();
        if !(self.separation / RENORMALISE..=self.separation * RENORMALISE).contains(&d) {
            let pulled: Vec<f64> = self
                .x
                .iter()
                .zip(x_ref)
                .map(|(a, b)| b + (a - b) * (self.separation / d))
                .collect();
            if let Err(e) = self.stepper.reset(t, &pulled) {
                self.failed = Some(format!("twin: {e}"));
                return;
            }
            self.x = pulled;
            self.banked = self.log_growth;
        }
    }
}

/// Streaming least squares of `ln e` against `G` over a side's growth phase, with the paired
/// log-ratio to another side's error at the same ticks.
#[derive(Debug, Clone, Copy, Default)]
struct GrowthFit {
    n: f64,
    sg: f64,
    se: f64,
    sgg: f64,
    sge: f64,
    g_min: f64,
    g_max: f64,
    /// Ticks and sum of `ln(e/e_other)` where the other side's error is positive.
    n_ratio: f64,
    s_ratio: f64,
    /// The error saturated: the growth phase is over for good.
    ended: bool,
}

/// What a growth phase gave: slope, seed, amplification spanned, ratio to the other side.
struct Fitted {
    slope: Option<f64>,
    seed: Option<f64>,
    amplification: f64,
    over_other: Option<f64>,
}

impl GrowthFit {
    /// Adds a tick: `g = G(t)`, this side's error `e` and the other side's `other`. Errors
    /// below `floor` (the reference's resolution) or above `saturation` are outside the phase.
    fn observe(&mut self, g: f64, e: f64, other: Option<f64>, floor: f64, saturation: f64) {
        if self.ended || g < PHASE_START || e <= floor {
            return;
        }
        if e > saturation {
            self.ended = true;
            return;
        }
        let le = e.ln();
        if self.n == 0.0 {
            (self.g_min, self.g_max) = (g, g);
        }
        self.n += 1.0;
        self.sg += g;
        self.se += le;
        self.sgg += g * g;
        self.sge += g * le;
        self.g_min = self.g_min.min(g);
        self.g_max = self.g_max.max(g);
        if let Some(o) = other.filter(|&o| o > 0.0) {
            self.n_ratio += 1.0;
            self.s_ratio += le - o.ln();
        }
    }

    fn finish(&self) -> Fitted {
        let span = if self.n > 0.0 {
            self.g_max - self.g_min
        } else {
            0.0
        };
        let enough = self.n >= 8.0;
        let var = self.sgg - self.sg * self.sg / self.n;
        Fitted {
            slope: (enough && var > 0.0).then(|| (self.sge - self.sg * self.se / self.n) / var),
            seed: enough.then(|| ((self.se - self.sg) / self.n).exp()),
            amplification: span.exp(),
            over_other: (enough && self.n_ratio > 0.0).then(|| (self.s_ratio / self.n_ratio).exp()),
        }
    }
}

/// Streams the twin, the judged window and the growth of the engine's and the same-class
/// integrator's errors through a run.
pub struct TrustTracker {
    twin: Perturbation,
    delta0: f64,
    /// `ROUND_OFF_ULPS·ε·max(1, ‖x0‖∞)`.
    round_off: f64,
    tolerance: f64,
    saturation: f64,
    /// `(t*, G(t*))`: the first tick with `δ0·e^G ≥ tol`.
    horizon: Option<(f64, f64)>,
    judged_max: f64,
    judged_t: f64,
    judged_same_class: f64,
    exceeded_at: Option<f64>,
    engine: GrowthFit,
    same_class: GrowthFit,
    t: f64,
}

impl TrustTracker {
    /// A tracker for a run of `model` from `x0` at tick `dt`, judged against the state
    /// `tolerance`, with the reference at `rtol`, `atol` ([`TwinMethod::Variational`]).
    pub fn new(
        model: &dyn DynModel,
        dt: f64,
        x0: &[f64],
        tolerance: f64,
        reference: analytic::Tolerance,
    ) -> Self {
        Self::with_method(model, dt, x0, tolerance, reference, TwinMethod::default())
    }

    /// [`TrustTracker::new`] with the perturbation carried by `method`.
    pub fn with_method(
        model: &dyn DynModel,
        dt: f64,
        x0: &[f64],
        tolerance: f64,
        reference: analytic::Tolerance,
        method: TwinMethod,
    ) -> Self {
        let scale = norm(x0);
        let full = method == TwinMethod::FullTwin || model.info().kind == analytic::Kind::Discrete;
        let twin = if full {
            Perturbation::Full(Twin::new(model, model.reference(dt, reference), x0))
        } else {
            Perturbation::Tangent(Box::new(Tangent::new(model, x0)))
        };
        TrustTracker {
            twin,
            delta0: reference.atol.max(reference.rtol * scale),
            round_off: ROUND_OFF_ULPS * f64::EPSILON * scale.max(1.0),
            tolerance,
            saturation: SATURATION * scale.max(1.0),
            horizon: None,
            judged_max: 0.0,
            judged_t: 0.0,
            judged_same_class: 0.0,
            exceeded_at: None,
            engine: GrowthFit::default(),
            same_class: GrowthFit::default(),
            t: 0.0,
        }
    }

    /// After a tick ending at `t` with input `u`: steps the twin beside the reference state
    /// `x_ref` and records the engine's and the same-class side's errors (max norm).
    pub fn observe(&mut self, t: f64, u: &[f64], x_ref: &[f64], engine: f64, same_class: f64) {
        self.twin.step(t, u, x_ref);
        self.t = t;
        let g = self.twin.log_growth();
        if self.horizon.is_none() {
            if engine > self.judged_max {
                self.judged_max = engine;
                self.judged_t = t;
            }
            self.judged_same_class = self.judged_same_class.max(same_class);
            if self.twin.failed().is_none() && self.delta0 * g.exp() >= self.tolerance {
                self.horizon = Some((t, g));
            }
        }
        if engine > self.tolerance && self.exceeded_at.is_none() {
            self.exceeded_at = Some(t);
        }
        if self.twin.failed().is_none() {
            let (floor, sat) = (self.delta0, self.saturation);
            self.engine.observe(g, engine, Some(same_class), floor, sat);
            self.same_class.observe(g, same_class, None, floor, sat);
        }
    }

    /// True until the trust horizon is reached: the next tick still lies in the judged window.
    pub fn in_window(&self) -> bool {
        self.horizon.is_none()
    }

    /// The engine's error over the judged window and the time it was reached.
    pub fn judged(&self) -> (f64, f64) {
        (self.judged_max, self.judged_t)
    }

    /// The trust horizon of the run so far.
    pub fn finish(&self) -> TrustHorizon {
        let failed = self.twin.failed().cloned();
        let (window, g_window) = self.horizon.unwrap_or((self.t, self.twin.log_growth()));
        let lambda = (failed.is_none() && window > 0.0).then(|| g_window / window);
        let horizon = lambda
            .filter(|&l| l > 0.0)
            .map(|l| (self.tolerance / self.delta0).ln() / l);
        let same_class = self.classify(&self.same_class, None);
        let window_ratio =
            (self.judged_same_class > 0.0).then(|| self.judged_max / self.judged_same_class);
        let engine = self.classify(&self.engine, window_ratio);
        TrustHorizon {
            lambda,
            delta0: self.delta0,
            horizon,
            limits_run: self.horizon.is_some(),
            amplification: if failed.is_none() {
                self.twin.log_growth().exp().min(f64::MAX)
            } else {
                1.0
            },
            judged_error_max: self.judged_max,
            judged_t_max: self.judged_t,
            judged_same_class_max: self.judged_same_class,
            exceeded_at: self.exceeded_at,
            engine_growth: engine,
            same_class_growth: same_class,
            unavailable: failed,
        }
    }

    /// Reads a growth phase; `window_ratio` is the engine's judged error over the same-class
    /// integrator's (an engine that leaves the time discretisation behind after its growth
    /// phase, once the error is large, still adds error beyond it).
    fn classify(&self, fit: &GrowthFit, window_ratio: Option<f64>) -> ErrorGrowth {
        let f = fit.finish();
        let beyond = |r: Option<f64>| r.is_some_and(|r| r > BEYOND);
        let kind = match f.slope {
            _ if f.amplification < CLASSIFIABLE_GROWTH.exp() => Growth::NoAmplification,
            None => Growth::NoAmplification,
            Some(b) if b < FOLLOWS.0 => Growth::Slower,
            Some(b) if b > FOLLOWS.1 => Growth::Faster,
            Some(_) if f.seed.is_some_and(|s| s <= self.round_off) => Growth::RoundOff,
            Some(_) if beyond(f.over_other) || beyond(window_ratio) => Growth::BeyondDiscretisation,
            Some(_) => Growth::Discretisation,
        };
        ErrorGrowth {
            kind,
            slope: f.slope,
            seed: f.seed,
            over_same_class: f.over_other,
            amplification: f.amplification,
        }
    }
}

/// `‖x‖∞`.
fn norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn growth_fit_recovers_slope_and_seed() {
        let mut fit = GrowthFit::default();
        for k in 0..100 {
            let g = 3.0 + 0.1 * k as f64;
            fit.observe(g, 1e-9 * g.exp(), Some(1e-10 * g.exp()), 1e-12, 1.0);
        }
        let f = fit.finish();
        assert!((f.slope.unwrap() - 1.0).abs() < 1e-9);
        assert!((f.seed.unwrap() / 1e-9 - 1.0).abs() < 1e-9);
        assert!((f.amplification.ln() - 9.9).abs() < 1e-9);
        assert!((f.over_other.unwrap() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn growth_phase_ends_at_saturation() {
        let mut fit = GrowthFit::default();
        for k in 0..100 {
            let g = 3.0 + 0.1 * k as f64;
            // Grows until g = 9, saturates above 1e-2, then falls back: the fall is ignored.
            let e = match g {
                g if g < 9.0 => 1e-6 * g.exp(),
                g if g < 9.5 => 0.5,
                _ => 1e-3,
            };
            fit.observe(g, e, None, 1e-12, 1e-2);
        }
        assert!((fit.finish().slope.unwrap() - 1.0).abs() < 1e-9);
    }
}
