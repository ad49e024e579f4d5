//! The discrete systems (exercises 1.18 and 1.19): the book's tables, exact integers and
//! where they end, the token game and the max-plus eigenvalue.

use compare::{RunOptions, Scenario, run};

use crate::support::xval_json;

/// The engine's and the reference's trajectories of a default scenario, every tick.
fn trajectories(id: &str, flavour: &str, events: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut s = Scenario::default_for(id).unwrap();
    s.flavour = Some(flavour.to_string());
    s.horizon = events;
    let r = run(
        &s.resolve().unwrap(),
        RunOptions {
            samples: events as usize,
        },
    )
    .unwrap();
    let tr = r.trajectory.unwrap();
    let by_tick = |side: &Vec<Vec<f64>>| {
        (0..tr.t.len())
            .map(|k| side.iter().map(|c| c[k]).collect())
            .collect()
    };
    (by_tick(&tr.engine), by_tick(&tr.reference))
}

#[test]
fn table_1_2_from_the_token_game_and_the_model() {
    // k = 1 … 5 of the book: x1 = 0, 5, 8, 13, 16; x2 = 0, 3, 8, 11, 16.
    let (engine, reference) = trajectories("bus-network", "petri-net", 4.0);
    for side in [engine, reference] {
        let x1: Vec<f64> = side.iter().map(|x| x[0]).collect();
        let x2: Vec<f64> = side.iter().map(|x| x[1]).collect();
        assert_eq!(x1, [0.0, 5.0, 8.0, 13.0, 16.0]);
        assert_eq!(x2, [0.0, 3.0, 8.0, 11.0, 16.0]);
    }
}

#[test]
fn table_1_1_counts_from_the_farm_the_recurrence_and_the_model() {
    // Table 1.1: y = 1, 1, 2, 3, 5 couples at k = 0 … 4; (newborn, adult) at k = 4: (2, 3).
    for flavour in ["rabbit-farm", "recurrence"] {
        let (engine, reference) = trajectories("fibonacci", flavour, 4.0);
        for side in [&engine, &reference] {
            let y: Vec<f64> = side.iter().map(|x| x[0] + x[1]).collect();
            assert_eq!(y, [1.0, 1.0, 2.0, 3.0, 5.0], "{flavour}");
            assert_eq!(side[4], [2.0, 3.0]);
        }
    }
}

#[test]
fn the_farm_is_full_at_k_33_and_f64_stops_at_k_79() {
    // Reported, never wrapped: the farm's register at y(33) = 5 702 887 > 2^22 couples …
    let v = xval_json(&[
        "run",
        "fibonacci",
        "--t-end",
        "40",
        "--json",
        "--no-timings",
    ]);
    assert_eq!(v["verdict"], "diverged");
    assert_eq!(v["divergence"]["side"], "engine");
    assert_eq!(v["divergence"]["t"], 33.0);
    assert_eq!(v["divergence"]["k"], 33);
    let reason = v["divergence"]["reason"].as_str().unwrap();
    assert!(
        reason.starts_with("exact integers out of range"),
        "{reason}"
    );
    // … and the f64 model at x2(79) = F(79) > 2^53, before u64 overflows at k = 92.
    let v = xval_json(&[
        "run",
        "fibonacci",
        "--flavour",
        "recurrence",
        "--t-end",
        "100",
        "--json",
        "--no-timings",
    ]);
    assert_eq!(v["divergence"]["side"], "reference");
    assert_eq!(v["divergence"]["t"], 79.0);
    assert!(v["divergence"]["reason"].as_str().unwrap().contains("2^53"));
}

#[test]
fn exactness_and_eigenvalue_studies_pass() {
    for id in ["fibonacci", "bus-network"] {
        for study in compare::registry::find(id).unwrap().studies {
            let r = (study.run)(false).unwrap();
            assert_eq!(r.pass, Some(true), "{id}/{}: {:#?}", study.name, r.rows);
        }
    }
}

#[test]
fn the_books_cycle_time_is_4_with_period_2() {
    let v = xval_json(&["list", "--json"]);
    let bus = v["systems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["id"] == "bus-network")
        .unwrap();
    assert_eq!(bus["kind"], "discrete");
    let a = analytic::maxplus::Matrix::new(&[&[2.0, 5.0], &[3.0, 3.0]]).unwrap();
    assert_eq!(a.max_cycle_mean(), Some(4.0));
    assert_eq!(a.cyclicity(), Some(2));
    // 100 events of the token game: x(k + 2) = x(k) + 8 throughout.
    let (engine, _) = trajectories("bus-network", "petri-net", 100.0);
    for (k, pair) in engine.windows(3).enumerate() {
        for (later, now) in pair[2].iter().zip(&pair[0]) {
            assert_eq!(later - now, 8.0, "k = {k}");
        }
    }
}

#[test]
fn superposition_says_what_it_can() {
    // The max-plus system is not linear in ordinary algebra; the counting system is sampled in
    // whole numbers, combined with whole positive weights, and is linear: x(k+1) = [[0, 1],
    // [1, 1]]·x(k).
    let report = |id: &str| {
        let spec = compare::registry::model(id).unwrap();
        let m = spec
            .build(&analytic::Params::defaults(spec.info), 0)
            .unwrap();
        analytic::checks::superposition(m.as_ref(), 200, 3)
    };
    let bus = report("bus-network");
    assert!(!bus.linear && bus.samples == 200);
    let fib = report("fibonacci");
    assert_eq!((fib.linear, fib.samples), (true, 200));
    assert_eq!(fib.worst_residual, 0.0);
}
