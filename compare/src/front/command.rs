//! Code generation for a chosen setting: the `xval run` command line that reproduces it and
//! the Rust `EngineSettings` / joints of the scene.

use rapier_scenes::{Flavour, Joints};

use crate::scenario::Scenario;

use super::points::FrontPoint;

/// How a flavour's joints are made, as Rust, with its one-line description.
pub(super) fn joints_as_rust(flavour: &Flavour) -> String {
    let how = match flavour.joints {
        Some(Joints::Impulse) => {
            "world.insert_impulse_joint(parent, child, joint); // Joints::Impulse".to_string()
        }
        Some(Joints::Multibody) => {
            "let h = world.insert_multibody_joint(parent, child, joint).unwrap(); \
             // Joints::Multibody; then multibody.damping_mut().fill(0.0) (Rapier's default DoF \
             damping is 0.1)"
                .to_string()
        }
        None => "// no joints: an independent formulation".to_string(),
    };
    format!("// flavour {}: {}\n{how}", flavour.name, flavour.doc)
}

/// The `xval run` arguments that reproduce `point` on `base`.
pub(super) fn run_args(base: &Scenario, flavour: &Flavour, point: &FrontPoint) -> Vec<String> {
    let mut args = vec!["run".to_string(), base.system.clone()];
    let mut push = |flag: &str, value: String| {
        args.push(flag.to_string());
        args.push(value);
    };
    if let Some(v) = &base.variant {
        push("--variant", v.clone());
    }
    for (name, value) in &base.params {
        push("--param", format!("{name}={}", analytic::Num(*value)));
    }
    let state: Vec<String> = base
        .initial_state
        .iter()
        .map(|v| analytic::Num(*v).to_string())
        .collect();
    push("--state", state.join(","));
    for signal in &base.input {
        push("--input-signal", signal.to_string());
    }
    push("--t-end", base.horizon.to_string());
    push("--flavour", flavour.name.to_string());
    push("--dt", point.dt.to_string());
    push("--substeps", point.substeps.to_string());
    push(
        "--stabilization-iterations",
        point.stabilization_iterations.to_string(),
    );
    push("--pgs-iterations", point.pgs_iterations.to_string());
    push("--state-tol", base.tolerances.state.to_string());
    args
}

/// `xval a b …`, quoting what a shell would split.
pub(super) fn shell_command(args: &[String]) -> String {
    let quote = |a: &String| {
        if a.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,=:/+".contains(c))
        {
            a.clone()
        } else {
            format!("'{}'", a.replace('\'', r"'\''"))
        }
    };
    std::iter::once("xval".to_string())
        .chain(args.iter().map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_command_quotes_what_needs_it() {
        let args = vec![
            "run".to_string(),
            "a b".to_string(),
            "sine:amplitude=1".to_string(),
        ];
        assert_eq!(shell_command(&args), "xval run 'a b' sine:amplitude=1");
    }
}
