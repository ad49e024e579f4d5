//! The co-simulated systems (exercises 1.14 and 1.17): Rapier scenes exchanging with the
//! harness once per engine step, against the same exchange with semi-implicit Euler.

use analytic::cosim::{CoSimulated, Lockstep};
use analytic::systems::dc_motor::{DcMotor, DcMotorFan};
use analytic::systems::pneumatic_cylinder::PneumaticCylinder;
use analytic::{Model, Params, Stepper};
use compare::stats::fit_loglog;
use compare::{RunOptions, Scenario, Verdict, run};

use crate::support::xval_json;

/// Steps `a` and `b` side by side over the default scenario of `id` at `(dt, substeps)`;
/// returns `max_t max_c |a − b|_c / max_t |a_c|`.
fn apart(id: &str, dt: f64, substeps: usize, a: &mut dyn Stepper, b: &mut dyn Stepper) -> f64 {
    let mut s = Scenario::default_for(id).unwrap();
    s.engine.dt = dt;
    s.engine.substeps = substeps;
    let r = s.resolve().unwrap();
    a.reset(0.0, &r.initial_state).unwrap();
    b.reset(0.0, &r.initial_state).unwrap();
    let n = r.initial_state.len();
    let (mut xa, mut xb) = (vec![0.0; n], vec![0.0; n]);
    let (mut diff, mut scale) = (vec![0.0f64; n], vec![0.0f64; n]);
    let mut u = vec![0.0; r.model.info().m()];
    for k in 0..r.ticks {
        r.sample_input(k as f64 * dt, &mut u);
        a.step(&u).unwrap();
        b.step(&u).unwrap();
        a.state(&mut xa);
        b.state(&mut xb);
        for c in 0..n {
            diff[c] = diff[c].max((xa[c] - xb[c]).abs());
            scale[c] = scale[c].max(xa[c].abs());
        }
    }
    diff.iter()
        .zip(&scale)
        .map(|(d, s)| d / s)
        .fold(0.0, f64::max)
}

fn check_scene_is_lockstep<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    id: &str,
    settings: &[(f64, usize)],
) {
    let system = compare::registry::find(id).unwrap();
    let params = Params::defaults(system.model.info);
    for &(dt, substeps) in settings {
        // Rapier's: the Box2D lockstep scenes hold to f32 (box2d-scenes' lockstep tests).
        for flavour in system
            .flavours
            .iter()
            .filter(|f| f.engine == analytic::Engine::Rapier)
        {
            let settings = rapier_scenes::EngineSettings {
                dt,
                substeps,
                ..Default::default()
            };
            let mut scene = (flavour.build)(&params, &settings).unwrap();
            let mut twin = Lockstep::new(T::new(&params, 0).unwrap(), dt, substeps);
            // Measured ≤ 3.3e-14 (relative) for every system, flavour and setting here.
            let d = apart(id, dt, substeps, scene.as_mut(), &mut twin);
            assert!(
                d < 1e-12,
                "{id}/{} dt {dt} × {substeps}: {d:e}",
                flavour.name
            );
        }
    }
}

#[test]
fn rapier_scenes_are_the_lockstep_exchange_to_round_off() {
    // A finding, and a guard: a Rapier body on a 1-DoF joint under a held force steps exactly
    // as semi-implicit Euler at the substep, so the co-simulation's error is the exchange's.
    let motor = [(1.0 / 60.0, 4), (1.0 / 240.0, 1), (0.01, 8)];
    check_scene_is_lockstep::<DcMotor, 2, 2>("dc-motor", &motor);
    check_scene_is_lockstep::<DcMotorFan, 2, 1>("dc-motor-fan", &motor);
    // Settings at which the cylinder stays in its domain (4 substeps at 60 Hz do not).
    let cylinder = [(1.0 / 240.0, 1), (1.0 / 480.0, 4), (0.002, 2)];
    check_scene_is_lockstep::<PneumaticCylinder, 3, 1>("pneumatic-cylinder", &cylinder);
}

#[test]
fn the_coupling_error_is_first_order_and_vanishes_with_one_substep() {
    let params = Params::defaults(&DcMotor::INFO);
    let motor = DcMotor::from_params(&params);
    let dts = [1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0, 1.0 / 480.0];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let mut once = Lockstep::new(motor, dt, 4);
            let mut every = Lockstep::every_substep(motor, dt, 4);
            apart("dc-motor", dt, 4, &mut once, &mut every)
        })
        .collect();
    let fit = fit_loglog(&dts, &errors).unwrap();
    // Measured slope 1.20 (r² 0.998); a held torque is a first-order exchange.
    assert!((0.9..1.4).contains(&fit.slope), "order {:.3}", fit.slope);
    // With one substep, exchanging per step is exchanging per substep: identical bits.
    let mut once = Lockstep::new(motor, 1.0 / 60.0, 1);
    let mut every = Lockstep::every_substep(motor, 1.0 / 60.0, 1);
    assert_eq!(apart("dc-motor", 1.0 / 60.0, 1, &mut once, &mut every), 0.0);
}

fn lockstep_order<T: CoSimulated<N, M>, const N: usize, const M: usize>(id: &str) -> f64 {
    let spec = compare::registry::model(id).unwrap();
    let params = Params::defaults(spec.info);
    let model = spec.build(&params, 0).unwrap();
    let dts = [1.0 / 240.0, 1.0 / 480.0, 1.0 / 960.0, 1.0 / 1920.0];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let mut lockstep = Lockstep::new(T::new(&params, 0).unwrap(), dt, 1);
            let mut reference = model.reference(dt, analytic::Tolerance::TIGHT);
            apart(id, dt, 1, reference.as_mut(), &mut lockstep)
        })
        .collect();
    let fit = fit_loglog(&dts, &errors).unwrap();
    assert!(fit.r2 > 0.99, "{id}: r² {}", fit.r2);
    fit.slope
}

#[test]
fn the_exchange_converges_to_the_book_model() {
    // The exchange is a consistent integrator of the model: its error falls like dt (measured
    // orders 1.04 for the motor, 1.19 for the cylinder, 1 substep, dt 1/240 … 1/1920 s).
    let motor = lockstep_order::<DcMotor, 2, 2>("dc-motor");
    assert!((0.9..1.6).contains(&motor), "dc-motor order {motor:.3}");
    let cylinder = lockstep_order::<PneumaticCylinder, 3, 1>("pneumatic-cylinder");
    assert!(
        (0.9..1.6).contains(&cylinder),
        "pneumatic-cylinder order {cylinder:.3}"
    );
}

#[test]
fn coupling_and_invariant_studies_pass() {
    for id in ["dc-motor", "dc-motor-fan", "pneumatic-cylinder"] {
        for study in compare::registry::find(id).unwrap().studies {
            let r = (study.run)(true).unwrap();
            assert_eq!(r.pass, Some(true), "{id}/{}: {:#?}", study.name, r.findings);
        }
    }
}

#[test]
fn the_rotor_spins_past_rapiers_rotation_cap_unclamped() {
    // 196 rad/s at 60 Hz is 3.3 rad a step, four times the π/4 cap of a body without fast
    // rotation; the scene allows it, so the audit has no angular clamp and the speed is right.
    let s = Scenario::default_for("dc-motor").unwrap();
    let r = run(&s.resolve().unwrap(), RunOptions { samples: 60 }).unwrap();
    let tr = r.trajectory.unwrap();
    let top = tr.engine[1].iter().cloned().fold(0.0, f64::max);
    assert!(
        top * s.engine.dt > std::f64::consts::FRAC_PI_4 * 3.0,
        "ω max {top}"
    );
    assert!(
        r.audit.iter().all(|f| f.code != "angular-clamp"),
        "{:?}",
        r.audit
    );
    // The held current is an explicit exchange over 4 substeps: the audit says so.
    assert!(r.audit.iter().any(|f| f.code == "explicit-force-substeps"));
}

#[test]
fn the_cylinder_keeps_p_z_without_flow() {
    let s = Scenario::default_for("pneumatic-cylinder").unwrap();
    let resolved = s.resolve().unwrap();
    for flavour in resolved.system.flavours {
        let mut scene = (flavour.build)(&resolved.params, &s.engine).unwrap();
        scene.reset(0.0, &s.initial_state).unwrap();
        let pz0 = s.initial_state[0] * s.initial_state[2];
        let mut x = [0.0; 3];
        let mut worst = 0.0f64;
        for _ in 0..resolved.ticks {
            scene.step(&[0.0]).unwrap();
            scene.state(&mut x);
            worst = worst.max((x[0] * x[2] / pz0 - 1.0).abs());
        }
        // Measured 8.9e-16 over 5 s (the pressure follows the piston exactly).
        assert!(worst < 1e-13, "{}: {worst:e}", flavour.name);
    }
}

#[test]
fn a_piston_reaching_z_0_leaves_the_domain() {
    // No gas: the spring pulls the piston through z = 0 a quarter period in,
    // π/2·√(m/k) = 0.157 s.
    let v = xval_json(&[
        "run",
        "pneumatic-cylinder",
        "--state",
        "0.1,0,0",
        "--json",
        "--no-timings",
    ]);
    assert_eq!(v["verdict"], "diverged");
    let t = v["divergence"]["t"].as_f64().unwrap();
    assert!((t - 0.157).abs() < 0.005, "t = {t}");
    let reason = v["divergence"]["reason"].as_str().unwrap();
    assert!(
        reason.contains("left the model's domain") && reason.contains("z must be > 0"),
        "{reason}"
    );
}

#[test]
fn rapiers_four_substeps_pump_the_cylinder_out_of_its_domain() {
    // The documented trap: spring and gas forces held over 4 substeps at 60 Hz gain energy
    // until the piston hits z = 0 (measured at t = 2.467 s); 1 substep does not.
    let mut s = Scenario::default_for("pneumatic-cylinder").unwrap();
    s.engine.dt = 1.0 / 60.0;
    s.engine.substeps = 4;
    let r = run(&s.resolve().unwrap(), RunOptions::default()).unwrap();
    assert_eq!(r.verdict, Verdict::Diverged);
    let d = r.divergence.unwrap();
    assert_eq!(d.side, "engine");
    assert!((d.t - 2.467).abs() < 0.02, "t = {}", d.t);
    s.engine.substeps = 1;
    let r = run(&s.resolve().unwrap(), RunOptions::default()).unwrap();
    assert!(r.divergence.is_none() || r.divergence.unwrap().side != "engine");
}

#[test]
fn linearity_as_the_book_says() {
    // 1.14 part 1 linear, part 2 "nonlinear"; 1.15 "is this linear?" — yes.
    for (id, linear) in [("dc-motor", true), ("dc-motor-fan", false), ("rlc", true)] {
        let spec = compare::registry::model(id).unwrap();
        let model = spec.build(&Params::defaults(spec.info), 0).unwrap();
        let l = analytic::checks::superposition(model.as_ref(), 500, 7);
        assert_eq!(l.book_says, Some(linear), "{id}");
        assert_eq!(l.linear, linear, "{id}: residual {:e}", l.worst_residual);
        assert!(l.samples == 500, "{id}");
    }
}
