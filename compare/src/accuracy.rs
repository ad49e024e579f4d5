//! The accuracy verdict (issue 12 §1b): at this dt and these settings, how close is the engine
//! to the model, judged per state component against the accuracy the user asks for.
//!
//! Each component `i` is judged on its own: its error `e_i = max_t |x_engine,i − x_ref,i|` over
//! the judged window (the trust horizon of [`crate::trust`] where it is shorter than the run,
//! else the whole run) is compared with `tolerance · s_i`, where `s_i` is the component's
//! **scale**, in its unit:
//!
//! - **declared**: the model's state description gives one ([`analytic::Var::scale`]), where
//!   the book gives a natural size;
//! - else the **reference range** `max_t x_ref,i − min_t x_ref,i` over the run (the initial state
//!   included): how much the component moves;
//! - a component the reference keeps constant (range at most [`CONSTANT`] × the reference's
//!   own uncertainty `max(atol, rtol·max_t |x_ref,i|)`) takes the **reference magnitude**
//!   `max_t |x_ref,i|` instead, and one that is also zero takes **1 unit**, so no error is ever
//!   divided by 0.
//!
//! The tolerance is a fraction of each scale: the scenario field `[tolerances] accuracy`, or
//! `--tol` on `run` and `report`; by default [`DEFAULT_TOLERANCE`] (1 %). It is what a user asks
//! for, never a multiple of a measurement (those are the regression bands of
//! [`crate::baseline`]).
//!
//! The verdict is `pass` when every component is within its tolerance, `fail` when one is not,
//! and `diverged` when a side diverged or any metric of the run is not finite
//! ([`non_finite`]): nothing non-finite passes (issue 12 §6).

use analytic::Var;
use serde::{Deserialize, Serialize};

use crate::metrics::Metrics;
use crate::verdict::Verdict;

/// The default accuracy tolerance: each component's error within 1 % of its scale inside the
/// trust horizon.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// A reference range at most this many times the reference's own uncertainty is a constant
/// component: the range says nothing about its size.
pub const CONSTANT: f64 = 1e3;

/// Where a component's scale comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScaleFrom {
    /// The model's state description declares it ([`analytic::Var::scale`]).
    Declared,
    /// `max − min` of the reference trajectory over the run.
    ReferenceRange,
    /// `max |x|` of the reference trajectory: the component stays constant.
    ReferenceMagnitude,
    /// 1 unit: the component stays at zero.
    Unit,
}

impl ScaleFrom {
    /// How the output says it.
    pub fn words(self) -> &'static str {
        match self {
            ScaleFrom::Declared => "declared",
            ScaleFrom::ReferenceRange => "reference range",
            ScaleFrom::ReferenceMagnitude => "reference magnitude",
            ScaleFrom::Unit => "1 unit",
        }
    }
}

/// The window the errors are judged over.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// `[0, end]`, s (ticks × dt for a discrete system).
    pub end: f64,
    /// True when the trust horizon ends the window before the run ends.
    pub trust_horizon: bool,
}

impl Window {
    /// `[0, 3.210] s (the trust horizon)` or `[0, 20.000] s (the whole run)`.
    pub fn words(&self) -> String {
        format!(
            "[0, {:.3}] s ({})",
            self.end,
            if self.trust_horizon {
                "the trust horizon"
            } else {
                "the whole run"
            }
        )
    }
}

/// The accuracy of one state component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComponentAccuracy {
    pub name: String,
    pub unit: String,
    /// Largest `|x_engine − x_ref|` over the judged window, in `unit`.
    pub error: f64,
    /// The component's scale, in `unit`.
    pub scale: f64,
    pub scale_from: ScaleFrom,
    /// The largest allowed error, in `unit`: the relative tolerance × `scale`.
    pub tolerance: f64,
    /// `error / scale`.
    pub relative: f64,
}

/// The accuracy verdict of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    pub verdict: Verdict,
    /// The tolerance asked for, as a fraction of each component's scale.
    pub relative_tolerance: f64,
    pub window: Window,
    pub components: Vec<ComponentAccuracy>,
    /// Why the run diverged (a side, or a non-finite metric), if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The components beyond their tolerance, in words.
    pub failures: Vec<String>,
}

/// Streams what the accuracy verdict needs: the reference's extent per component over the run,
/// and the engine's error per component over the judged window.
#[derive(Debug, Clone)]
pub struct AccuracyTracker {
    min: Vec<f64>,
    max: Vec<f64>,
    magnitude: Vec<f64>,
    error: Vec<f64>,
    window_end: f64,
    in_window: bool,
}

impl AccuracyTracker {
    /// A tracker for a run from `x0` (part of the reference trajectory).
    pub fn new(x0: &[f64]) -> Self {
        AccuracyTracker {
            min: x0.to_vec(),
            max: x0.to_vec(),
            magnitude: x0.iter().map(|v| v.abs()).collect(),
            error: vec![0.0; x0.len()],
            window_end: 0.0,
            in_window: true,
        }
    }

    /// The reference at one tick (every tick of the run).
    pub fn observe_reference(&mut self, x_ref: &[f64]) {
        for (i, &v) in x_ref.iter().enumerate() {
            self.min[i] = self.min[i].min(v);
            self.max[i] = self.max[i].max(v);
            self.magnitude[i] = self.magnitude[i].max(v.abs());
        }
    }

    /// The engine's error at the tick ending at `t`, when that tick lies in the judged window
    /// (`inside`); the first tick outside closes the window.
    pub fn observe_error(&mut self, t: f64, inside: bool, engine: &[f64], x_ref: &[f64]) {
        if !(inside && self.in_window) {
            self.in_window = false;
            return;
        }
        for (i, e) in self.error.iter_mut().enumerate() {
            *e = e.max((engine[i] - x_ref[i]).abs());
        }
        self.window_end = t;
    }

    /// Each component's scale and where it came from; `reference` is the reference's
    /// tolerance (its uncertainty sets what counts as constant).
    pub fn scales(&self, states: &[Var], reference: analytic::Tolerance) -> Vec<(f64, ScaleFrom)> {
        states
            .iter()
            .enumerate()
            .map(|(i, var)| scale_of(var, self.max[i] - self.min[i], self.magnitude[i], reference))
            .collect()
    }

    /// The verdict for `states`, with the relative `tolerance`; `limited` says whether the
    /// trust horizon ended the window; `diverged` a side's divergence, in words.
    pub fn finish(
        &self,
        states: &[Var],
        tolerance: f64,
        reference: analytic::Tolerance,
        limited: bool,
        diverged: Option<String>,
        metrics: &Metrics,
    ) -> Accuracy {
        let components: Vec<ComponentAccuracy> = states
            .iter()
            .zip(self.scales(states, reference))
            .zip(&self.error)
            .map(|((var, (scale, from)), &error)| ComponentAccuracy {
                name: var.name.to_string(),
                unit: var.unit.to_string(),
                error,
                scale,
                scale_from: from,
                tolerance: tolerance * scale,
                relative: error / scale,
            })
            .collect();
        let reason = diverged.or_else(|| non_finite(metrics, &components));
        let failures: Vec<String> = components
            .iter()
            // A NaN error is a failure too (and the run diverged: see `non_finite`).
            .filter(|c| c.error.is_nan() || c.error > c.tolerance)
            .map(|c| {
                format!(
                    "{}: error {:.3e} {} > tolerance {:.3e} {} ({} × the {} {:.3e} {})",
                    c.name,
                    c.error,
                    c.unit,
                    c.tolerance,
                    c.unit,
                    tolerance,
                    c.scale_from.words(),
                    c.scale,
                    c.unit
                )
            })
            .collect();
        let verdict = match (&reason, failures.is_empty()) {
            (Some(_), _) => Verdict::Diverged,
            (None, true) => Verdict::Pass,
            (None, false) => Verdict::Fail,
        };
        Accuracy {
            verdict,
            relative_tolerance: tolerance,
            window: Window {
                end: self.window_end,
                trust_horizon: limited && !self.in_window,
            },
            components,
            reason,
            failures,
        }
    }
}

/// The scale of one component (see the module doc for the rule).
fn scale_of(
    var: &Var,
    range: f64,
    magnitude: f64,
    reference: analytic::Tolerance,
) -> (f64, ScaleFrom) {
    if let Some(s) = var.scale {
        return (s, ScaleFrom::Declared);
    }
    let resolved = CONSTANT * reference.atol.max(reference.rtol * magnitude);
    if range > resolved {
        (range, ScaleFrom::ReferenceRange)
    } else if magnitude > 0.0 && magnitude.is_finite() {
        (magnitude, ScaleFrom::ReferenceMagnitude)
    } else {
        (1.0, ScaleFrom::Unit)
    }
}

/// The first metric of the run that is not finite, named by its JSON path with its value
/// (`metrics.engine.energy_drift.final = NaN`), or a component's scale or error.
pub fn non_finite(metrics: &Metrics, components: &[ComponentAccuracy]) -> Option<String> {
    let mut values: Vec<(String, f64)> = Vec::new();
    for (side, m) in [
        ("engine", &metrics.engine),
        ("same_class", &metrics.same_class),
    ] {
        let e = &m.error;
        values.push((format!("metrics.{side}.error.max"), e.max));
        values.push((format!("metrics.{side}.error.rms"), e.rms));
        values.push((format!("metrics.{side}.error.final"), e.last));
        for c in &e.components {
            values.push((format!("metrics.{side}.error.{}.max", c.name), c.max));
            values.push((format!("metrics.{side}.error.{}.rms", c.name), c.rms));
            values.push((format!("metrics.{side}.error.{}.final", c.name), c.last));
        }
        if let Some(d) = m.energy_drift {
            values.push((format!("metrics.{side}.energy_drift.max"), d.max));
            values.push((format!("metrics.{side}.energy_drift.final"), d.signed_final));
        }
        if let Some(r) = m.constraint_residual_max {
            values.push((format!("metrics.{side}.constraint_residual_max"), r));
        }
    }
    values.push((
        "metrics.engine_vs_same_class".to_string(),
        metrics.engine_vs_same_class,
    ));
    if let Some(d) = metrics.reference_energy_drift {
        values.push(("metrics.reference_energy_drift.max".to_string(), d.max));
        values.push((
            "metrics.reference_energy_drift.final".to_string(),
            d.signed_final,
        ));
    }
    if let Some(s) = metrics.energy_scale {
        values.push(("metrics.energy_scale".to_string(), s));
    }
    values.push((
        "metrics.trust.judged_error_max".to_string(),
        metrics.trust.judged_error_max,
    ));
    for c in components {
        values.push((format!("accuracy.{}.scale", c.name), c.scale));
        values.push((format!("accuracy.{}.error", c.name), c.error));
    }
    values
        .into_iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, v)| {
            format!(
                "{name} = {}: a non-finite metric never passes",
                analytic::Num(v)
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: analytic::Tolerance = analytic::Tolerance::TIGHT;

    #[test]
    fn scale_prefers_declared_then_range_then_magnitude_then_unit() {
        let free = Var::new("x", "x", "m");
        let declared = free.with_scale(2.0);
        assert_eq!(
            scale_of(&declared, 5.0, 7.0, TIGHT),
            (2.0, ScaleFrom::Declared)
        );
        assert_eq!(
            scale_of(&free, 5.0, 7.0, TIGHT),
            (5.0, ScaleFrom::ReferenceRange)
        );
        // A pressure that the reference keeps at 1e5 Pa to round-off is constant.
        assert_eq!(
            scale_of(&free, 1e-8, 1e5, TIGHT),
            (1e5, ScaleFrom::ReferenceMagnitude)
        );
        assert_eq!(scale_of(&free, 0.0, 0.0, TIGHT), (1.0, ScaleFrom::Unit));
    }

    #[test]
    fn the_window_closes_at_the_first_tick_outside() {
        let mut acc = AccuracyTracker::new(&[0.0, 1.0]);
        acc.observe_reference(&[2.0, 1.0]);
        acc.observe_error(0.1, true, &[0.5, 1.0], &[0.0, 1.0]);
        acc.observe_error(0.2, false, &[9.0, 1.0], &[0.0, 1.0]);
        acc.observe_error(0.3, true, &[9.0, 1.0], &[0.0, 1.0]);
        assert_eq!(acc.error, vec![0.5, 0.0]);
        assert_eq!(acc.window_end, 0.1);
        let scales = acc.scales(&[Var::new("a", "a", "m"), Var::new("b", "b", "m")], TIGHT);
        assert_eq!(
            scales,
            vec![
                (2.0, ScaleFrom::ReferenceRange),
                (1.0, ScaleFrom::ReferenceMagnitude)
            ]
        );
    }
}
