//! The examples of `examples/systems/` against the built-in models: the file's `f` and its
//! Lagrangian reproduce the book's `f` (issue 14, §3), and the file's integrators and reference
//! reproduce the built-in ones.

use analytic::{DynModel, Method, Params, Tolerance};
use sysfile::{SystemFile, compare_fields};

/// The built-in model of `id` (the three the example files reproduce).
fn spec(id: &str) -> &'static analytic::ModelSpec {
    match id {
        "pendulum" => &analytic::systems::pendulum::SPEC,
        "cart-pole" => &analytic::systems::cart_pole::SPEC,
        "segway" => &analytic::systems::segway::SPEC,
        other => panic!("no built-in model '{other}' in these tests"),
    }
}

fn example(name: &str) -> SystemFile {
    let path = format!(
        "{}/../examples/systems/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    SystemFile::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The built-in model `id` (variant `variant`) at the file's parameter values.
fn builtin(file: &SystemFile, id: &str, variant: &str) -> Box<dyn DynModel> {
    let spec = spec(id);
    let values: Vec<(String, f64)> = file
        .info()
        .params
        .iter()
        .map(|p| (p.name.to_string(), p.default))
        .collect();
    let params = Params::resolve(spec.info, &values).unwrap();
    // The file names every parameter of the built-in one, with its default.
    for p in spec.info.params {
        assert_eq!(
            params.get(p.name),
            p.default,
            "{id}: parameter {} differs from the built-in default",
            p.name
        );
    }
    spec.build(&params, spec.info.variant(variant).unwrap())
        .unwrap()
}

/// Tolerance of the field comparisons: the 1e-10. Measured worst `|a − b|/(1 + |b|)`
/// over 1000 samples: printed by the tests (`--nocapture`), at the 1e-15 … 1e-14 of rounding.
const FIELD_TOL: f64 = 1e-10;
const SAMPLES: usize = 1000;

fn check_fields(name: &str, id: &str) {
    let file = example(name);
    let book = builtin(&file, id, file_default_variant(id));
    let bounds = book.sampling_box();
    for variant in [0, 1] {
        let model = file.build_default(variant).unwrap();
        let r = compare_fields(&model, book.as_ref(), &bounds, SAMPLES, 14, FIELD_TOL)
            .unwrap_or_else(|e| {
                panic!("{name} variant {}: {e}", file.info().variants[variant].name)
            });
        println!(
            "{name} {} vs built-in {id}: worst {:e} over {} samples",
            file.info().variants[variant].name,
            r.worst,
            r.samples
        );
    }
}

fn file_default_variant(id: &str) -> &'static str {
    spec(id).info.variants[0].name
}

#[test]
fn pendulum_file_and_its_lagrangian_reproduce_the_book() {
    check_fields("pendulum", "pendulum");
}

#[test]
fn cart_pole_file_and_its_lagrangian_reproduce_the_book() {
    check_fields("cart-pole", "cart-pole");
}

#[test]
fn segway_file_and_its_lagrangian_reproduce_the_corrected_book_form() {
    check_fields("segway", "segway");
    // Newton–Euler (the 5 × 5 solve) agrees with the Lagrangian too: two derivations, one field.
    let file = example("segway");
    let lag = file.build_default(1).unwrap();
    let ne = builtin(&file, "segway", "newton-euler");
    compare_fields(
        &lag,
        ne.as_ref(),
        &ne.sampling_box(),
        SAMPLES,
        15,
        FIELD_TOL,
    )
    .unwrap();
}

#[test]
fn segway_lagrangian_refutes_the_x_notation_as_printed() {
    // The book's second printing (x₁…x₄) has μ₂²x₄ for μ₂x₄²: the Lagrangian disagrees in
    // α̈ and names it.
    let file = example("segway");
    let lag = file.build_default(1).unwrap();
    let printed = builtin(&file, "segway", "as-printed-x");
    let e = compare_fields(
        &lag,
        printed.as_ref(),
        &printed.sampling_box(),
        SAMPLES,
        14,
        FIELD_TOL,
    )
    .unwrap_err();
    assert_eq!(e.component, "alphadot");
    println!("segway as printed in x1..x4: {e}");
}

/// Trajectories of the file model's integrators and reference against the built-in's, same
/// method, dt and horizon (the pendulum and the cart-pole's defaults).
fn check_trajectories(name: &str, id: &str, dt: f64, ticks: usize) {
    let file = example(name);
    let book = builtin(&file, id, file_default_variant(id));
    let model = file.build_default(0).unwrap();
    let x0 = file.default_state().to_vec();
    let n = x0.len();
    let u = vec![0.1; model.info().m()];
    let mut a = [
        model.integrator(Method::ExplicitEuler, dt, 1),
        model.integrator(Method::SemiImplicitEuler, dt, 4),
        model.integrator(Method::StormerVerlet, dt, 1),
        model.integrator(Method::Rk4, dt, 2),
        model.reference(dt, Tolerance::TIGHT),
    ];
    let mut b = [
        book.integrator(Method::ExplicitEuler, dt, 1),
        book.integrator(Method::SemiImplicitEuler, dt, 4),
        book.integrator(Method::StormerVerlet, dt, 1),
        book.integrator(Method::Rk4, dt, 2),
        book.reference(dt, Tolerance::TIGHT),
    ];
    let (mut xa, mut xb) = (vec![0.0; n], vec![0.0; n]);
    for (k, (sa, sb)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
        sa.reset(0.0, &x0).unwrap();
        sb.reset(0.0, &x0).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..ticks {
            sa.step(&u).unwrap();
            sb.step(&u).unwrap();
            sa.state(&mut xa);
            sb.state(&mut xb);
            for i in 0..n {
                worst = worst.max((xa[i] - xb[i]).abs() / (1.0 + xb[i].abs()));
            }
        }
        println!("{name} stepper {k}: worst relative difference {worst:e} over {ticks} ticks");
        // The 1e-9 relative for the built-ins' numbers.
        assert!(worst <= 1e-9, "{name} stepper {k}: {worst:e}");
    }
}

#[test]
fn pendulum_file_steps_like_the_built_in() {
    check_trajectories("pendulum", "pendulum", 0.01, 2000);
}

#[test]
fn cart_pole_file_steps_like_the_built_in() {
    check_trajectories("cart-pole", "cart-pole", 0.01, 2000);
}

#[test]
fn tape_lengths_for_the_record() {
    for name in ["pendulum", "cart-pole", "segway"] {
        let m = example(name).build_default(0).unwrap();
        println!("{name}: {} instructions", m.tape_len());
    }
}

/// The file's `f` against its own Lagrangian: `Ok(worst)` or the mismatch.
fn f_vs_lagrangian(name: &str) -> Result<f64, sysfile::FieldMismatch> {
    let file = example(name);
    file.check_lagrangian(16)
        .expect("the file has a Lagrangian")
        .map(|r| r.worst)
}

#[test]
fn systems_not_in_the_book_agree_with_their_lagrangians() {
    for name in [
        "double-pendulum",
        "acrobot",
        "elastic-pendulum",
        "pendulum",
        "cart-pole",
        "segway",
    ] {
        let worst = f_vs_lagrangian(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        println!("{name}: f vs its Lagrangian, worst {worst:e} over {SAMPLES} samples");
    }
}

#[test]
fn the_teaching_files_disagree_and_name_the_component() {
    let e = f_vs_lagrangian("double-pendulum-wrong").unwrap_err();
    assert_eq!(e.component, "q2dot", "{e}");
    println!("double-pendulum-wrong: {e}");
    assert_eq!(e.failing, SAMPLES, "the slip shows at every state: {e}");
    let e = f_vs_lagrangian("acrobot-wrong").unwrap_err();
    // q1'' is computed from q2'', so the slip shows in both; named: the larger.
    assert!(["q1dot", "q2dot"].contains(&e.component), "{e}");
    println!("acrobot-wrong: {e}");
}
