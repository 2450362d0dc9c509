//! `dyngen print`, `eval` and `generate` on URDF files: the same output as for the DH
//! description of the same robot, `--tip` for a chain inside a tree, and errors with
//! `file:line:col`.

use serde_json::Value;

use crate::common;
use common::dyngen;

fn stdout(args: &[&str]) -> String {
    let out = dyngen(args);
    assert!(
        out.status.success(),
        "dyngen {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// The printed equations without the header lines (`# …`), which name the convention.
fn body(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn print_urdf_is_print_yaml() {
    let parts = "B,g,friction,tau";
    let y = stdout(&["print", "robots/puma560.yaml", "--only", parts]);
    let u = stdout(&["print", "robots/puma560.urdf", "--only", parts]);
    assert!(
        u.starts_with("# puma560: 6 joints (RRRRRR), general joint placements\n"),
        "{u}"
    );
    assert_eq!(body(&y), body(&u));
}

#[test]
fn eval_urdf_is_eval_yaml() {
    let q = "0.1,-0.2,0.3,-0.4,0.5,-0.6";
    let args = |f: &'static str| ["eval", f, "--q", q, "--qd", "1,2,3,-1,-2,-3", "--friction"];
    let y: Value = serde_json::from_str(&stdout(&args("robots/rx90.yaml"))).expect("json");
    let u: Value = serde_json::from_str(&stdout(&args("robots/rx90.urdf"))).expect("json");
    for key in ["B", "C", "g", "tau"] {
        let (a, b) = (y[key].to_string(), u[key].to_string());
        let fa: Vec<f64> = a
            .split(|c| "[],".contains(c))
            .filter_map(|t| t.parse().ok())
            .collect();
        let fb: Vec<f64> = b
            .split(|c| "[],".contains(c))
            .filter_map(|t| t.parse().ok())
            .collect();
        assert_eq!(fa.len(), fb.len(), "{key}");
        for (x, z) in fa.iter().zip(&fb) {
            assert!(
                (x - z).abs() <= 1e-12 * (1.0 + x.abs()),
                "{key}: {x} vs {z}"
            );
        }
    }
    // The URDF's flange is 0.1 m along z6; `--tip link6` ends the chain before it.
    let pose = |v: &Value| v["pose"][2][3].as_f64().expect("pose");
    let t: Value = serde_json::from_str(&stdout(&[
        "eval",
        "robots/rx90.urdf",
        "--tip",
        "link6",
        "--q",
        q,
    ]))
    .expect("json");
    assert!((pose(&u) - pose(&t)).abs() > 0.01);
    assert!((pose(&y) - pose(&t)).abs() < 1e-12);
}

#[test]
fn generate_urdf_has_limit_constants() {
    let code = stdout(&["generate", "robots/puma560.urdf"]);
    assert!(code.contains("pub const Q_MIN: [f64; N]"), "{code}");
    assert!(
        code.contains("pub const TAU_MAX: [f64; N] = [97.6, 186.4"),
        "no TAU_MAX"
    );
    let yaml = stdout(&["generate", "robots/puma560.yaml"]);
    assert!(
        !yaml.contains("Q_MIN"),
        "a description without limits has no limit constants"
    );
}

#[test]
fn bad_urdf_and_bad_tip() {
    let out = dyngen(&["print", "robots/rx90.urdf", "--tip", "gripper"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tip link `gripper` is not a link of robots/rx90.urdf"),
        "{err}"
    );
    assert!(
        err.contains("help: links: base_link, flange, link1"),
        "{err}"
    );
}
