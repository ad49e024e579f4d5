//! `cargo run --release -p compare --example agreement -- detect`: per system and main
//! parameter, the smallest relative one-sided change (scene side) that the agreement verdict
//! detects at the default settings, by bisection on the change (in log scale, between 1e-10
//! and 2e-2: the verdict is assumed to disagree for every change above the one found).

use compare::Scenario;
use compare::agreement::{Verdict, assess};

/// (system, parameter) pairs: the main parameter of each system the mutation test covers.
const PAIRS: &[(&str, &str)] = &[
    ("pendulum", "g"),
    ("pendulum", "l"),
    ("cart-pole", "M"),
    ("hamilton-pendulum", "m"),
    ("segway", "J_p"),
    ("second-order", "a0"),
    ("mass-spring", "k1"),
    ("servo-position", "J"),
    ("dc-motor", "K_phi"),
    ("dc-motor-fan", "J"),
    ("rlc", "R1"),
    ("three-tanks", "a"),
    ("tank", "l"),
    ("omni-robot", "r"),
    ("pneumatic-cylinder", "k"),
    ("sailboat", "m"),
];

/// Bisection steps on log(change): 16 narrow the interval [1e-10, 2e-2] to a factor 1.0003.
const STEPS: usize = 16;

fn disagrees(system: &str, name: &str, change: f64) -> bool {
    let mut s = Scenario::default_for(system).expect("a registered system");
    let r = s.resolve().expect("the default resolves");
    s.scene_params = vec![(name.to_string(), r.params.get(name) * (1.0 + change))];
    let r = s.resolve().expect("a 2 % change stays in the domain");
    assess(&r, r.flavour).verdict == Verdict::Disagree
}

fn main() {
    let command = std::env::args().nth(1).unwrap_or_default();
    if command != "detect" {
        eprintln!("usage: agreement detect");
        std::process::exit(2);
    }
    println!("system               param  smallest detected change (scene side, default settings)");
    for &(system, name) in PAIRS {
        let (mut lo, mut hi) = (1e-10f64, 2e-2f64);
        let found = if disagrees(system, name, lo) {
            format!("≤ {lo:.1e}")
        } else if !disagrees(system, name, hi) {
            format!("> {hi:.1e}")
        } else {
            for _ in 0..STEPS {
                let mid = (lo * hi).sqrt();
                if disagrees(system, name, mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            format!("{:.1e} ({:.4} %)", hi, 100.0 * hi)
        };
        println!("{system:20} {name:6} {found}");
    }
}
