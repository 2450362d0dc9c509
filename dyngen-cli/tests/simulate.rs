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

/// A free-flying body with two legs (a hip and a knee each); `massless`: one leg under a trunk
/// without `<inertial>`, which turns about the hip with no kinetic energy (B singular).
fn hopper(massless: bool) -> String {
    let trunk = if massless {
        ""
    } else {
        r#"<inertial><origin xyz="0.02 0 0.01"/><mass value="3"/><inertia ixx="0.05" ixy="0.001" ixz="0" iyy="0.08" iyz="0" izz="0.1"/></inertial>"#
    };
    let mut s = format!("<robot name=\"hopper\">\n  <link name=\"trunk\">{trunk}</link>\n");
    let legs: &[(&str, f64)] = if massless {
        &[("l", 0.15)]
    } else {
        &[("l", 0.15), ("r", -0.15)]
    };
    for &(leg, y) in legs {
        for (part, parent, xyz, axis) in [
            ("thigh", "trunk".to_string(), format!("0 {y} 0"), "0 1 0"),
            (
                "shank",
                format!("{leg}_thigh"),
                "0 0 -0.3".to_string(),
                "1 0 0",
            ),
        ] {
            s += &format!(
                r#"  <link name="{leg}_{part}"><inertial><origin xyz="0 0.01 -0.15"/><mass value="0.7"/><inertia ixx="0.006" ixy="0" ixz="0.0005" iyy="0.005" iyz="0" izz="0.001"/></inertial></link>
  <joint name="{leg}_{part}_joint" type="revolute"><parent link="{parent}"/><child link="{leg}_{part}"/><origin xyz="{xyz}" rpy="0.1 0 0"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="10" velocity="10"/></joint>
"#
            );
        }
    }
    s + "</robot>\n"
}

/// `simulate --floating` (issue 29): a free-flyer in passive flight. Its energy is kept (RK4,
/// fourth order: 1e-9 over 1 s at 1 ms), the quaternion stays unit, and between the first and the last row (read back through `eval
/// --floating`) the centre of mass follows the parabola of its initial velocity and the angular
/// momentum about it is constant: both of Newton–Euler for the whole body under gravity alone.
/// Bad input: another controller, a q0 of the wrong length, a massless root link (B singular).
#[test]
fn floating_free_flight_keeps_energy_and_momentum() {
    let urdf = out_path("floating", "hopper.urdf");
    std::fs::write(&urdf, hopper(false)).expect("write");
    let csv = out_path("floating", "flight.csv");
    let q0 = "0,0,1,0.1,-0.2,0.3,0.9273618495495704,0.3,-0.5,-0.2,0.4";
    let v0 = "0.5,-0.2,1.5,1.2,-0.8,0.6,2,-1,1.5,-2";
    let out = dyngen(&[
        "simulate",
        &urdf,
        "--floating",
        "--q0",
        q0,
        "--qd0",
        v0,
        "--duration",
        "1",
        "--csv",
        &csv,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("csv");
    let header = text.lines().next().expect("header");
    assert_eq!(
        header,
        "t,x,y,z,qx,qy,qz,qw,q1,q2,q3,q4,vx,vy,vz,wx,wy,wz,qd1,qd2,qd3,qd4,T,U,E"
    );
    let rows = rows(&text);
    assert_eq!(rows.len(), 1001);
    let e: Vec<f64> = rows.iter().map(|r| r[24]).collect();
    let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max);
    assert!(
        drift <= 1e-6 * e[0].abs(),
        "energy drift {drift} of {}",
        e[0]
    );
    for r in &rows {
        let n: f64 = r[4..8].iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-12, "quaternion norm² {n}");
    }
    // The centroidal quantities at a row, from `eval`.
    let at = |r: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let list = |x: &[f64]| {
            x.iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let out = dyngen(&[
            "eval",
            &urdf,
            "--floating",
            &format!("--q={}", list(&r[1..12])),
            &format!("--qd={}", list(&r[12..22])),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let j: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        let num = |x: &serde_json::Value| x.as_f64().expect("number");
        let com: Vec<f64> = j["com"].as_array().expect("com").iter().map(num).collect();
        let ag: Vec<Vec<f64>> = j["Ag"]
            .as_array()
            .expect("Ag")
            .iter()
            .map(|row| row.as_array().expect("row").iter().map(num).collect())
            .collect();
        let h: Vec<f64> = ag
            .iter()
            .map(|row| row.iter().zip(&r[12..22]).map(|(a, v)| a * v).sum())
            .collect();
        (com, h)
    };
    let (c0, h0) = at(&rows[0]);
    let (c1, h1) = at(&rows[1000]);
    let mass = 3.0 + 4.0 * 0.7;
    for k in 0..3 {
        let g = if k == 2 { -9.81 } else { 0.0 };
        let want = c0[k] + h0[k] / mass + 0.5 * g;
        assert!((c1[k] - want).abs() < 1e-8, "com[{k}] {} vs {want}", c1[k]);
        assert!(
            (h1[3 + k] - h0[3 + k]).abs() < 1e-6,
            "L_G[{k}] {} vs {}",
            h1[3 + k],
            h0[3 + k]
        );
    }
    fails(
        &dyngen(&[
            "simulate",
            &urdf,
            "--floating",
            "--controller",
            "gravity-comp",
            "--csv",
            &csv,
        ]),
        &["a free-flyer is simulated passive"],
    );
    fails(
        &dyngen(&[
            "simulate",
            &urdf,
            "--floating",
            "--q0",
            "0,0,1",
            "--csv",
            &csv,
        ]),
        &["`--q0` has 3 values", "nq = 11"],
    );
    let light = out_path("floating", "massless.urdf");
    std::fs::write(&light, hopper(true)).expect("write");
    fails(
        &dyngen(&[
            "simulate",
            &light,
            "--floating",
            "--qd0",
            "0,0,0,1,0,0,1,1",
            "--csv",
            &csv,
        ]),
        &["B(q) is singular", "at t = 0 s", "`<inertial>`"],
    );
    // `eval` says the same of the forward dynamics there.
    fails(
        &dyngen(&[
            "eval",
            &light,
            "--floating",
            "--q=0,0,0,0,0,0,1,0.1,0.2",
            "--tau=0,0,0,0,0,0,0,0",
        ]),
        &["B(q) is singular", "`<inertial>`"],
    );
}
