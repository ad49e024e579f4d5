//! `xval check FILE`: a user's derivation against its Lagrangian (issue 14). The verdict must
//! change when the derivation is wrong: each teaching file, and a planted one-sided error in a
//! copy of a right file, must `disagree` and name the component.

use crate::support::xval;

fn check(file: &str) -> (Option<i32>, serde_json::Value) {
    let out = xval(&["check", file, "--json"]);
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "xval check {file}: {e}; stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code(), json)
}

#[test]
fn right_derivations_agree_with_their_lagrangians() {
    for name in [
        "pendulum",
        "cart-pole",
        "segway",
        "double-pendulum",
        "acrobot",
        "elastic-pendulum",
    ] {
        let (code, v) = check(&format!("examples/systems/{name}.toml"));
        assert_eq!(code, Some(0), "{name}: {v}");
        assert_eq!(v["verdict"], "agree", "{name}: {v}");
        assert_eq!(v["opinions"][0]["samples"], 1000, "{name}");
        // The files' f and L agree to rounding: 1e-14 measured (segway 1.2e-14), 1e-10 allowed.
        assert!(
            v["opinions"][0]["worst"].as_f64().unwrap() < 1e-12,
            "{name}: {v}"
        );
        // Nothing pretends an engine was run.
        assert_eq!(v["opinions"][1]["verdict"], "inconclusive", "{name}");
    }
}

#[test]
fn the_teaching_files_disagree_naming_the_component() {
    for name in ["double-pendulum-wrong", "acrobot-wrong"] {
        let (code, v) = check(&format!("examples/systems/{name}.toml"));
        assert_eq!(code, Some(1), "{name}: {v}");
        assert_eq!(v["verdict"], "disagree", "{name}");
        assert_eq!(v["opinions"][0]["component"], "q2dot", "{name}: {v}");
        let text = v["opinions"][0]["text"].as_str().unwrap();
        assert!(text.starts_with("q2dot: your f differs"), "{text}");
    }
}

/// A one-sided error planted in a right file: g 1 % high in the pendulum's f only (the
/// Lagrangian keeps the book's g) must flip the verdict and name qdot.
#[test]
fn a_planted_one_percent_error_in_f_flips_the_verdict() {
    let right = std::fs::read_to_string("examples/systems/pendulum.toml").unwrap();
    let wrong = right.replace(
        r#"f = ["qdot", "(u - l*m*g*sin(q)) / (m*l*l)"]"#,
        r#"f = ["qdot", "(u - l*m*1.01*g*sin(q)) / (m*l*l)"]"#,
    );
    assert_ne!(
        right, wrong,
        "the pendulum file's f changed: update this test"
    );
    let dir = std::env::temp_dir().join(format!("xval-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pendulum-wrong-g.toml");
    std::fs::write(&path, wrong).unwrap();
    let (code, v) = check(path.to_str().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, Some(1), "{v}");
    assert_eq!(v["verdict"], "disagree");
    assert_eq!(v["opinions"][0]["component"], "qdot");
}

#[test]
fn a_file_that_is_not_there_or_not_a_system_exits_2() {
    let out = xval(&["check", "examples/systems/no-such-file.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("error: examples/systems/no-such-file.toml:"),
        "{stderr}"
    );
    let out = xval(&["check", "examples/pendulum.toml"]);
    assert_eq!(out.status.code(), Some(2));
}
