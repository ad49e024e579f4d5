//! State → scene → state round trips, for every system and flavour.

use analytic::Stepper;
use compare::SYSTEMS;

use crate::support::max_diff;

/// States to round-trip: the default, and awkward ones (past ±π, fast, negative).
fn states(default: &[f64]) -> Vec<Vec<f64>> {
    let n = default.len();
    let mut out = vec![default.to_vec()];
    out.push((0..n).map(|i| 0.3 + 0.7 * i as f64).collect());
    out.push((0..n).map(|i| -4.0 + 1.3 * i as f64).collect());
    out.push(
        (0..n)
            .map(|i| if i % 2 == 0 { 7.5 } else { -12.0 })
            .collect(),
    );
    out
}

#[test]
fn state_scene_state_round_trips_to_1e_12() {
    for system in SYSTEMS {
        let scenario = (system.default_scenario)();
        let resolved = scenario.resolve().unwrap();
        // Box2D's state is f32: its own bound is box2d_scenes::world::ROUND_TRIP, tested there.
        for flavour in system
            .flavours
            .iter()
            .filter(|f| f.engine != analytic::Engine::Box2d)
        {
            // The default scenario's settings: a discrete system's tick is one event (dt = 1).
            let mut scene: Box<dyn Stepper> =
                (flavour.build)(&resolved.params, &resolved.engine).unwrap();
            for x in states(&scenario.initial_state) {
                if resolved.model.check_state(&x).is_err() {
                    continue;
                }
                scene.reset(0.0, &x).unwrap();
                let mut back = vec![0.0; x.len()];
                scene.state(&mut back);
                assert!(
                    max_diff(&x, &back) <= 1e-12,
                    "{} / {}: {x:?} came back as {back:?}",
                    system.id(),
                    flavour.name
                );
            }
        }
    }
}
