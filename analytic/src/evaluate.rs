//! One evaluation of a model at a state and input — `f`, the output, the energy — with every
//! argument checked and every result finite, or a [`ModelError`] saying which is not.

use crate::erased::DynModel;
use crate::error::ModelError;

/// `f(t, x, u)`, `y = g(x, u)` and the energy, all finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `ẋ`, or `x(k+1)` for a discrete model.
    pub f: Vec<f64>,
    pub y: Vec<f64>,
    pub energy: Option<f64>,
}

/// Evaluates `model` at `(t, x, u)`.
///
/// Refuses a state or input of the wrong length, non-finite or outside the model's domain, and
/// a non-finite result (naming the component: the model is not defined there).
pub fn evaluate(
    model: &dyn DynModel,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> Result<Evaluation, ModelError> {
    let info = model.info();
    if !t.is_finite() {
        return Err(ModelError::NonFinite {
            field: "t".to_string(),
            value: t,
        });
    }
    model.check_state(x)?;
    info.check_input_vector(u)?;
    let mut f = vec![0.0; info.n()];
    model.f(t, x, u, &mut f);
    let mut y = vec![0.0; info.outputs.len()];
    model.output(x, u, &mut y);
    let energy = model.energy(x);
    let undefined = |field: String, value: f64| ModelError::OutOfDomain {
        field,
        value,
        allowed: "the model is not defined at this state and input".to_string(),
    };
    if let Some(i) = f.iter().position(|v| !v.is_finite()) {
        return Err(undefined(format!("f {}", info.states[i].name), f[i]));
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(undefined(format!("output {}", info.outputs[i].name), y[i]));
    }
    if let Some(e) = energy.filter(|e| !e.is_finite()) {
        return Err(undefined(
            format!("energy {}", info.energy.unwrap_or("E")),
            e,
        ));
    }
    Ok(Evaluation { f, y, energy })
}
