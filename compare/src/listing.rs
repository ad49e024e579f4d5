//! `xval list`: every system with its states, inputs, parameters and flavours, as a table or
//! one JSON object.

use analytic::Var;
use serde_json::{Value, json};

use crate::registry::{SYSTEMS, System};
use crate::text::table;

fn names(vars: &[Var]) -> Vec<&'static str> {
    vars.iter().map(|v| v.name).collect()
}

/// `{"systems": [...]}`: each system's id, exercise, variables, parameters (default, unit,
/// range), default state, variants and flavours.
pub fn json() -> Value {
    let systems: Vec<Value> = SYSTEMS.iter().map(system_json).collect();
    json!({ "systems": systems })
}

fn system_json(s: &System) -> Value {
    let info = s.model.info;
    let scenario = (s.default_scenario)();
    let params: serde_json::Map<String, Value> = info
        .params
        .iter()
        .map(|p| (p.name.to_string(), json!(p.default)))
        .collect();
    json!({
        "id": info.id,
        "exercise": info.exercise,
        "title": info.title,
        "kind": info.kind,
        "states": names(info.states),
        "inputs": names(info.inputs),
        "outputs": names(info.outputs),
        "params": params,
        "param_order": info.params.iter().map(|p| p.name).collect::<Vec<_>>(),
        "parameters": info.params.iter().map(|p| json!({
            "name": p.name, "symbol": p.symbol, "unit": p.unit,
            "default": p.default, "doc": p.doc,
            "range": [p.range().0, p.range().1],
        })).collect::<Vec<_>>(),
        "default_state": scenario.initial_state,
        "variants": info.variants.iter().map(|v| v.name).collect::<Vec<_>>(),
        "flavours": s.flavours.iter().map(|f| f.name).collect::<Vec<_>>(),
        "engines": s.flavours.iter()
            .map(|f| (f.name.to_string(), json!(f.engine.name())))
            .collect::<serde_json::Map<String, Value>>(),
        "energy": info.energy,
        "path": s.model.path.map(|p| [info.states[p.x].name, info.states[p.y].name]),
    })
}

/// The flavours' names grouped by engine, in registry order: `impulse, multibody (rapier);
/// box2d (box2d)`.
fn by_engine(flavours: &[analytic::Flavour]) -> String {
    let mut groups: Vec<(analytic::Engine, Vec<&str>)> = Vec::new();
    for f in flavours {
        match groups.iter_mut().find(|(e, _)| *e == f.engine) {
            Some((_, names)) => names.push(f.name),
            None => groups.push((f.engine, vec![f.name])),
        }
    }
    groups
        .iter()
        .map(|(e, names)| format!("{} ({})", names.join(", "), e.name()))
        .collect::<Vec<_>>()
        .join("; ")
}

/// One row per system, then a line on the parameters' admitted ranges.
pub fn text() -> String {
    let rows: Vec<Vec<String>> = SYSTEMS
        .iter()
        .map(|s| {
            let info = s.model.info;
            vec![
                info.id.to_string(),
                info.exercise.to_string(),
                format!("({})", names(info.states).join(", ")),
                format!("({})", names(info.inputs).join(", ")),
                info.params
                    .iter()
                    .map(|p| format!("{}={}", p.name, p.default))
                    .collect::<Vec<_>>()
                    .join(" "),
                by_engine(s.flavours),
            ]
        })
        .collect();
    format!(
        "{}\nparameters: each within 10^±{} × its default in magnitude (×1 for a default of 0; 0 \
         where the domain admits it); `xval list --json` gives each one's range\n",
        table(
            &["id", "ex.", "state", "input", "parameters", "flavours"],
            &rows
        ),
        analytic::PARAM_SPAN.log10()
    )
}
