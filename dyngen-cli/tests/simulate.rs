//! `dyngen simulate`: the CSV's header and rows, the plot, and bad input as clean errors.

use std::path::Path;
use std::process::Output;

use crate::common;
use common::dyngen;

fn out_path(test: &str, name: &str) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("simulate")
        .join(test);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name).to_str().expect("UTF-8").to_string()
}

#[track_caller]
fn fails(out: &Output, pieces: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "expected failure; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for p in pieces {
        assert!(stderr.contains(p), "missing `{p}` in:\n{stderr}");
    }
}

const PLANAR2_SET: [&str; 18] = [
    "--set", "a1=1", "--set", "a2=0.8", "--set", "l1=0.5", "--set", "l2=0.4", "--set", "m1=2",
    "--set", "m2=1.5", "--set", "I1=0.2", "--set", "I2=0.1", "--set", "g=9.81",
];

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect()
}

#[test]
fn planar2_passive_csv_and_plot() {
    let csv = out_path("planar2", "out.csv");
    let svg = out_path("planar2", "out.svg");
    let mut args = vec![
        "simulate",
        "robots/planar2.yaml",
        "--q0",
        "0.3,0.2",
        "--qd0",
        "0,-1",
        "--duration",
        "2",
        "--dt",
        "0.01",
        "--csv",
        &csv,
        "--plot",
        &svg,
    ];
    args.extend(PLANAR2_SET);
    let out = dyngen(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,q1,q2,qd1,qd2,tau1,tau2,T,U,E"
    );
    let r = rows(&text);
    assert_eq!(r.len(), 201);
    assert_eq!(r[0][..5], [0.0, 0.3, 0.2, 0.0, -1.0]);
    assert!((r[200][0] - 2.0).abs() < 1e-12);
    for row in &r {
        assert_eq!(row.len(), 10);
        assert_eq!(row[5..7], [0.0, 0.0]); // passive
        assert!((row[7] + row[8] - row[9]).abs() < 1e-12);
        assert!((row[9] - r[0][9]).abs() < 1e-5 * r[0][9].abs()); // no friction in planar2
    }
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg"), "{}", &plot[..50.min(plot.len())]);
    assert!(plot.contains("joint positions"));
}

#[test]
fn puma560_controllers() {
    let csv = out_path("puma", "out.csv");
    let q0 = "0,0.5,0.3,0,0.4,0";
    let out = dyngen(&[
        "simulate",
        "robots/puma560.yaml",
        "--q0",
        q0,
        "--duration",
        "0.5",
        "--controller",
        "computed-torque",
        "--csv",
        &csv,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("computed torque: max |q_d - q|"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let head = text.lines().next().unwrap();
    assert!(head.starts_with("t,q1,q2,q3,q4,q5,q6,qd1,") && head.ends_with("tau6,T,U,E"));
    let r = rows(&text);
    assert_eq!(r.len(), 501);
    // Tracks q0 + 0.2 (1 − cos πt): q1 at t = 0.5 is 0.2.
    assert!((r[500][1] - 0.2).abs() < 1e-6, "{}", r[500][1]);
    // Gravity compensation with Euler: the arm stays where it is (without friction: Coulomb
    // friction chatters around q̇ = 0 at a fixed step).
    let out = dyngen(&[
        "simulate",
        "robots/puma560.yaml",
        "--q0",
        q0,
        "--duration",
        "0.2",
        "--controller",
        "gravity-comp",
        "--integrator",
        "euler",
        "--no-friction",
        "--csv",
        &csv,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = rows(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!(r.len(), 201);
    assert!((r[200][2] - 0.5).abs() < 1e-9);
}

#[test]
fn bad_input() {
    let csv = out_path("bad", "out.csv");
    let p = "robots/puma560.yaml";
    fails(
        &dyngen(&["simulate", p, "--q0", "0,0", "--csv", &csv]),
        &["`--q0` has 2 values", "6 joints"],
    );
    fails(
        &dyngen(&["simulate", p, "--qd0", "1", "--csv", &csv]),
        &["`--qd0` has 1 values"],
    );
    fails(
        &dyngen(&["simulate", p, "--dt", "0", "--csv", &csv]),
        &["time step must be finite and > 0"],
    );
    fails(
        &dyngen(&["simulate", p, "--dt", "-0.001", "--csv", &csv]),
        &["time step"],
    );
    fails(
        &dyngen(&["simulate", p, "--duration", "-1", "--csv", &csv]),
        &["duration"],
    );
    fails(
        &dyngen(&["simulate", p, "--q0", "0,nan,0,0,0,0", "--csv", &csv]),
        &["non-finite state", "q2"],
    );
    fails(
        &dyngen(&["simulate", "robots/planar2.yaml", "--csv", &csv]),
        &["a1, a2", "--set NAME=VALUE"],
    );
    fails(
        &dyngen(&["simulate", p, "--integrator", "leapfrog", "--csv", &csv]),
        &["leapfrog"],
    );
    fails(&dyngen(&["simulate", p]), &["--csv"]);
    fails(
        &dyngen(&["simulate", p, "--csv", "/nonexistent-dir/x.csv"]),
        &["/nonexistent-dir/x.csv"],
    );
    // Zero duration: the initial row only.
    let out = dyngen(&["simulate", p, "--duration", "0", "--csv", &csv]);
    assert!(out.status.success());
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 2);
}
