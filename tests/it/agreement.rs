//! The agreement verdict (issue 12 §1a, §2): the book's printed variants and one-sided
//! parameter mutations of 1 % must come out `disagree`, naming the component; the defaults
//! `agree`.

use compare::Scenario;
use compare::agreement::{Verdict, assess};

/// The agreement of `system`'s default scenario with `edit` applied, on its scenario's
/// flavour.
fn agreement(system: &str, edit: impl FnOnce(&mut Scenario)) -> compare::agreement::Agreement {
    let mut s = Scenario::default_for(system).unwrap();
    edit(&mut s);
    let r = s.resolve().unwrap();
    assess(&r, r.flavour)
}

fn one(name: &str, value: f64) -> Vec<(String, f64)> {
    vec![(name.to_string(), value)]
}

/// Default flavours that agree at default settings (`xval run <id> --json`, `agreement`).
/// Not listed, because they disagree today with an unexplained floor (see the findings with
/// `xval run <id> --flavour F`): car/rail and car-trailer/rail (v field 1.0e-4 m/s², v
/// trajectory 4.0e-5 m/s), cart-pole-high-gain/impulse (ẋ field 1.7e-4 m/s²); and the
/// sampled-data flavours by design. car/impulse, car-trailer/impulse (the steering servo's
/// lag) and sailboat/rail (the rig's inertia) agree through a component fact.
const AGREE: &[(&str, &str)] = &[
    ("integrator", "kinematic"),
    ("integrator", "velocity-motor"),
    ("second-order", "explicit-forces"),
    ("mass-spring", "explicit-forces"),
    ("servo-position", "motor"),
    ("servo-velocity", "motor"),
    ("servo-acceleration", "motor"),
    ("pendulum", "impulse"),
    ("pendulum", "multibody"),
    ("cart-pole", "impulse"),
    ("cart-pole", "multibody"),
    ("cart-pole-kinematic", "kinematic-carriage"),
    ("cart-pole-high-gain", "multibody"),
    ("segway", "contact"),
    ("segway", "coupled"),
    ("hamilton-pendulum", "impulse"),
    ("omni-robot", "impulse"),
    ("omni-robot", "rail"),
    ("omni-tank", "impulse"),
    ("omni-tank", "rail"),
    ("tank", "impulse"),
    ("car", "impulse"),
    ("car-trailer", "impulse"),
    ("sailboat", "impulse"),
    ("sailboat", "rail"),
    ("dc-motor", "impulse"),
    ("dc-motor-fan", "impulse"),
    ("rlc", "kirchhoff"),
    ("three-tanks", "container-network"),
    ("pneumatic-cylinder", "impulse"),
    ("fibonacci", "rabbit-farm"),
    ("bus-network", "petri-net"),
];

#[test]
fn the_defaults_agree() {
    let mut wrong = Vec::new();
    for (system, flavour) in AGREE {
        let a = agreement(system, |s| s.flavour = Some(flavour.to_string()));
        if a.verdict != Verdict::Agree {
            wrong.push(format!("{system} / {flavour}: {}", a.lines()));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Every component fact (`compare::agreement::facts::COMPONENT_FACTS`) still holds: each
/// component it names is still a floor on the default scenario's ladders (the field's slope
/// between the two finest steps at most `FIELD_SLOPE`, the trajectory's at most
/// `TRAJECTORY_SLOPE`), of its stated size within `FLOOR_MARGIN`; a fact whose floor vanished
/// or moved fails here.
#[test]
fn the_component_facts_hold() {
    use compare::agreement::TRAJECTORY_SLOPE;
    use compare::agreement::facts::{COMPONENT_FACTS, FLOOR_MARGIN};
    use compare::local::FIELD_SLOPE;
    let mut stale = Vec::new();
    for fact in COMPONENT_FACTS {
        let a = agreement(fact.system, |s| s.flavour = Some(fact.flavour.to_string()));
        let ladder = a
            .trajectory
            .as_ref()
            .expect("a continuous system has a ladder");
        let r = Scenario::default_for(fact.system)
            .unwrap()
            .resolve()
            .unwrap();
        let states = r.model.info().states;
        let index = |c: &str| states.iter().position(|v| v.name == c).unwrap();
        // (which, component, stated floor, measured at the finest step, still a floor)
        let mut checks = Vec::new();
        for &(c, floor) in fact.field {
            let m = &a.field_medians[index(c)];
            let (fine, finest) = (m[m.len() - 2], m[m.len() - 1]);
            let d = &a.field_dts;
            let slope = (fine / finest).ln() / (d[d.len() - 2] / d[d.len() - 1]).ln();
            checks.push(("field", c, floor, finest, slope <= FIELD_SLOPE));
        }
        for &(c, floor) in fact.trajectory {
            let i = index(c);
            let e = ladder.errors[i][ladder.errors[i].len() - 1];
            let still = ladder.slopes[i].is_some_and(|s| s <= TRAJECTORY_SLOPE);
            checks.push(("trajectory", c, floor, e, still));
        }
        for (which, c, floor, e, still) in checks {
            if !still || e > floor * FLOOR_MARGIN || e < floor / FLOOR_MARGIN {
                stale.push(format!(
                    "{} / {} {which} {c}: {e:.3e} at the finest step (still a floor: {still}), \
                     the fact says {floor:.3e} (±{FLOOR_MARGIN}×): measure it again ({})",
                    fact.system, fact.flavour, fact.why
                ));
            }
        }
    }
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

/// One-sided mutations of 1 % (scene or model side), at default settings: (system, side,
/// parameter, factor, a component the finding must name).
const MUTATIONS: &[(&str, Side, &str, f64, &str)] = &[
    ("pendulum", Side::Scene, "g", 1.01, "qdot"),
    ("pendulum", Side::Model, "l", 1.01, "qdot"),
    ("cart-pole", Side::Scene, "M", 1.01, "xdot"),
    ("cart-pole", Side::Model, "m", 1.01, "xdot"),
    ("hamilton-pendulum", Side::Scene, "m", 1.01, "p"),
    ("segway", Side::Scene, "J_p", 1.01, "thetadot"),
    ("segway", Side::Model, "a", 1.01, "alphadot"),
    ("second-order", Side::Scene, "a0", 1.01, "ydot"),
    ("mass-spring", Side::Scene, "k1", 1.01, "q1dot"),
    ("mass-spring", Side::Model, "m2", 1.01, "q2dot"),
    ("servo-position", Side::Scene, "J", 1.01, "xdot"),
    ("servo-velocity", Side::Model, "k", 1.01, "x"),
    ("dc-motor", Side::Scene, "K_phi", 1.01, "omega"),
    ("dc-motor", Side::Model, "R", 1.01, "i"),
    ("dc-motor-fan", Side::Scene, "J", 1.01, "omega"),
    ("rlc", Side::Scene, "R1", 1.01, "v"),
    ("rlc", Side::Model, "C", 1.01, "v"),
    ("three-tanks", Side::Scene, "a", 1.01, "h1"),
    ("three-tanks", Side::Model, "g", 1.01, "h1"),
    ("tank", Side::Model, "l", 1.01, "theta"),
    ("omni-robot", Side::Scene, "r", 1.01, "x"),
    ("pneumatic-cylinder", Side::Scene, "k", 1.01, "zdot"),
    ("pneumatic-cylinder", Side::Model, "m", 1.01, "zdot"),
    ("sailboat", Side::Scene, "m", 1.01, "v"),
];

#[derive(Clone, Copy, Debug)]
enum Side {
    Model,
    Scene,
}

#[test]
fn every_one_sided_mutation_of_one_percent_disagrees() {
    let systems: std::collections::BTreeSet<_> = MUTATIONS.iter().map(|m| m.0).collect();
    assert!(MUTATIONS.len() >= 20 && systems.len() >= 12);
    let mut missed = Vec::new();
    for &(system, side, name, factor, component) in MUTATIONS {
        let a = agreement(system, |s| {
            let r = s.resolve().unwrap();
            let value = factor * r.params.get(name);
            match side {
                Side::Model => s.model_params = one(name, value),
                Side::Scene => s.scene_params = one(name, value),
            }
        });
        if a.verdict != Verdict::Disagree || !a.findings.iter().any(|f| f.component == component) {
            missed.push(format!(
                "{system} {side:?} {name} × {factor}: {} (expected {component} named)",
                a.lines()
            ));
        }
    }
    assert!(missed.is_empty(), "{}", missed.join("\n"));
}

#[test]
fn the_printed_variants_disagree_naming_the_component() {
    let cases: &[(&str, Option<&str>, Option<&str>, &str)] = &[
        ("segway", Some("as-printed-x"), None, "alphadot"),
        ("servo-position", Some("as-printed"), None, "xdot"),
        ("servo-velocity", Some("as-printed"), None, "xdot"),
        ("servo-acceleration", Some("as-printed"), None, "xdot"),
        ("omni-robot", Some("as-printed"), None, "x"),
        ("omni-tank", Some("loop-as-printed"), None, "x"),
        ("cart-pole-high-gain", None, Some("sampled"), "xdot"),
    ];
    let mut missed = Vec::new();
    for &(system, variant, flavour, component) in cases {
        let a = agreement(system, |s| {
            s.variant = variant.map(str::to_string);
            if let Some(f) = flavour {
                s.flavour = Some(f.to_string());
            }
        });
        if a.verdict != Verdict::Disagree || !a.findings.iter().any(|f| f.component == component) {
            missed.push(format!("{system} {variant:?} {flavour:?}: {}", a.lines()));
        }
    }
    assert!(missed.is_empty(), "{}", missed.join("\n"));
}

#[test]
fn a_one_sided_parameter_reaches_only_its_side() {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.scene_params = one("g", 10.0);
    s.model_params = one("l", 2.0);
    let r = s.resolve().unwrap();
    assert_eq!(r.scene_params.get("g"), 10.0);
    assert_eq!(r.params.get("g"), 9.81);
    assert_eq!(r.params.get("l"), 2.0);
    assert_eq!(r.scene_params.get("l"), 1.0);
    s.scene_params = one("nope", 1.0);
    let e = s.resolve().err().unwrap().to_string();
    assert!(e.starts_with("scene_params = nope=1"), "{e}");
}
