//! `xval eval`: the model's right-hand side, outputs and energy at one state, as a table or
//! one JSON object.

use analytic::{Evaluation, Kind, ModelInfo};
use serde::Serialize;

use crate::report::table;

/// One evaluation of a system's model, ready to print.
///
/// The fields are in alphabetical order: the JSON object keeps the key order `xval eval --json`
/// always had.
#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    /// The energy at the state, when the model has one.
    pub energy: Option<f64>,
    /// `ẋ`, or `x(k+1)` for a discrete model.
    pub f: Vec<f64>,
    pub kind: Kind,
    /// The state names, in `f`'s order.
    pub states: Vec<&'static str>,
    pub system: &'static str,
    pub variant: &'static str,
    /// The outputs `y = g(x, u)`; `null` for a model without outputs.
    pub y: Option<Vec<f64>>,
    #[serde(skip)]
    info: &'static ModelInfo,
}

impl EvalReport {
    /// The report of `evaluation`, made by variant number `variant` of the model `info`.
    pub fn new(info: &'static ModelInfo, variant: usize, evaluation: Evaluation) -> Self {
        let Evaluation { f, y, energy } = evaluation;
        EvalReport {
            energy,
            f,
            kind: info.kind,
            states: info.states.iter().map(|v| v.name).collect(),
            system: info.id,
            variant: info.variants[variant].name,
            y: (!info.outputs.is_empty()).then_some(y),
            info,
        }
    }

    /// One row per quantity: its name (`dq/dt`, `x(k+1)`), the value to 17 digits, its unit.
    pub fn text(&self) -> String {
        let info = self.info;
        let lhs = |name: &str| match info.kind {
            Kind::Continuous => format!("d{name}/dt"),
            Kind::Discrete => format!("{name}(k+1)"),
        };
        let mut rows: Vec<Vec<String>> = info
            .states
            .iter()
            .zip(&self.f)
            .map(|(v, value)| {
                let unit = match info.kind {
                    Kind::Continuous => per_second(v.unit),
                    Kind::Discrete => v.unit.to_string(),
                };
                vec![lhs(v.name), format!("{value:.17e}"), unit]
            })
            .collect();
        for (v, value) in info.outputs.iter().zip(self.y.iter().flatten()) {
            rows.push(vec![
                v.name.to_string(),
                format!("{value:.17e}"),
                v.unit.to_string(),
            ]);
        }
        if let (Some(name), Some(e)) = (info.energy, self.energy) {
            rows.push(vec![name.to_string(), format!("{e:.17e}"), String::new()]);
        }
        table(&["quantity", "value", "unit"], &rows)
    }
}

/// The unit of a time derivative, in the spelling of the models' units (`m` → `m/s`, `m/s` →
/// `m/s^2`, `1` → `1/s`).
fn per_second(unit: &str) -> String {
    if unit == "1" {
        return "1/s".to_string();
    }
    match unit.strip_suffix("/s") {
        Some(base) => format!("{base}/s^2"),
        None => match unit.strip_suffix("/s^2") {
            Some(base) => format!("{base}/s^3"),
            None => format!("{unit}/s"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::per_second;

    #[test]
    fn a_time_derivative_divides_the_unit_by_seconds() {
        assert_eq!(per_second("1"), "1/s");
        assert_eq!(per_second("m"), "m/s");
        assert_eq!(per_second("m/s"), "m/s^2");
        assert_eq!(per_second("rad/s^2"), "rad/s^3");
    }
}
