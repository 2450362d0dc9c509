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

/// The matrix `j[k]` (an array of rows of numbers).
fn rows_of(j: &Value, k: &str) -> Vec<Vec<f64>> {
    j[k].as_array()
        .unwrap_or_else(|| panic!("{k}"))
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// `f(0), …, f(n − 1)`, comma-separated, as `--q=…` takes them.
fn numbers(n: usize, f: &dyn Fn(usize) -> f64) -> String {
    (0..n)
        .map(|i| format!("{:e}", f(i)))
        .collect::<Vec<_>>()
        .join(",")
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

/// `eval --floating` (issue 29 items 4 and 6): Solo-12 on a free-flyer in Pinocchio's
/// conventions. The keys and sizes of the JSON contract; B a + h = τ; the forward dynamics of
/// that τ is a; with the base turned about the vertical, g's base force is the whole robot's
/// weight along the base's z (m from B's first entry); unit quaternions and sizes are
/// checked; the commands not done for a free-flyer say so.
#[test]
fn eval_floating_follows_the_free_flyer_contract() {
    let solo = "../shared/urdf/solo12.urdf";
    if !common::root().join(solo).exists() {
        return;
    }
    let (n, nq, nv) = (12usize, 19usize, 18usize);
    let list = |k: usize, f: &dyn Fn(usize) -> f64| {
        (0..k)
            .map(|i| format!("{}", f(i)))
            .collect::<Vec<_>>()
            .join(",")
    };
    let half = std::f64::consts::FRAC_1_SQRT_2;
    // Base at (0.1, 0.2, 0.3), turned 90° about z: (qx, qy, qz, qw) = (0, 0, sin 45°, cos 45°).
    let q = list(nq, &|i| match i {
        0..=2 => 0.1 * (i + 1) as f64,
        3 | 4 => 0.0,
        5 | 6 => half,
        _ => 0.05 * (i as f64 - 10.0),
    });
    let v = list(nv, &|i| 0.1 * (i as f64) - 0.7);
    let a = list(nv, &|i| 0.3 - 0.04 * (i as f64));
    let out = stdout(&[
        "eval",
        solo,
        "--floating",
        &format!("--q={q}"),
        &format!("--qd={v}"),
        &format!("--qdd={a}"),
    ]);
    let j: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(j["nq"], nq);
    assert_eq!(j["nv"], nv);
    let joints = j["joints"].as_array().expect("joints");
    assert_eq!(joints.len(), n + 1);
    assert_eq!(joints[1], "FL_HAA");
    let vec = |k: &str| -> Vec<f64> {
        j[k].as_array()
            .unwrap_or_else(|| panic!("{k}"))
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect()
    };
    let (tau, g, h) = (vec("tau"), vec("g"), vec("h"));
    assert_eq!((tau.len(), g.len(), h.len()), (nv, nv, nv));
    assert_eq!((vec("com").len(), vec("dAg_v").len()), (3, 6));
    assert_eq!(j["Jcom"].as_array().map(Vec::len), Some(3));
    assert_eq!(j["Ag"].as_array().map(Vec::len), Some(6));
    assert_eq!(j["Ag"][0].as_array().map(Vec::len), Some(nv));
    let b = rows_of(&j, "B");
    assert_eq!(b.len(), nv);
    let av: Vec<f64> = a.split(',').map(|x| x.parse().expect("number")).collect();
    for i in 0..nv {
        let ba: f64 = (0..nv).map(|k| b[i][k] * av[k]).sum();
        assert!(
            (ba + h[i] - tau[i]).abs() < 1e-9 * (1.0 + tau[i].abs()),
            "row {i}"
        );
    }
    // Gravity in the base frame: the base turned about z leaves it along −z, so g's first
    // three rows are (0, 0, m g) with m the whole robot's mass (B's first entry).
    let m = b[0][0];
    assert!(m > 1.0 && m < 5.0, "Solo-12 weighs about 2.5 kg: {m}");
    assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12, "{g:?}");
    assert!(
        (g[2] - m * 9.81).abs() < 1e-9 * m,
        "{} vs {}",
        g[2],
        m * 9.81
    );
    // FD of that τ is a.
    let tau_s = tau
        .iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(",");
    let out = stdout(&[
        "eval",
        solo,
        "--floating",
        &format!("--q={q}"),
        &format!("--qd={v}"),
        &format!("--tau={tau_s}"),
    ]);
    let j: Value = serde_json::from_str(&out).expect("JSON");
    let qdd: Vec<f64> = j["qdd"]
        .as_array()
        .expect("qdd")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    for (x, y) in qdd.iter().zip(&av) {
        assert!((x - y).abs() < 1e-7, "{x} vs {y}");
    }
    // "C" (C v = h − g) and, with --derivatives, the four NV × NV derivatives: ∂v̇/∂x =
    // −B⁻¹ ∂τ/∂x at v̇ = FD(τ) = a, so B ∂v̇/∂x + ∂τ/∂x = 0.
    let out = stdout(&[
        "eval",
        solo,
        "--floating",
        &format!("--q={q}"),
        &format!("--qd={v}"),
        &format!("--qdd={a}"),
        &format!("--tau={tau_s}"),
        "--derivatives",
    ]);
    let j: Value = serde_json::from_str(&out).expect("JSON");
    let mat = |k: &str| -> Vec<Vec<f64>> {
        let m = rows_of(&j, k);
        assert!(
            m.len() == nv && m.iter().all(|r| r.len() == nv),
            "{k}: NV × NV"
        );
        m
    };
    let vv: Vec<f64> = v.split(',').map(|x| x.parse().expect("number")).collect();
    let c = mat("C");
    for i in 0..nv {
        let cv: f64 = (0..nv).map(|k| c[i][k] * vv[k]).sum();
        assert!(
            (cv + g[i] - h[i]).abs() < 1e-9 * (1.0 + h[i].abs()),
            "C v row {i}"
        );
    }
    for (dq, dt) in [("dqdd_dq", "dtau_dq"), ("dqdd_dqd", "dtau_dqd")] {
        let (f, d) = (mat(dq), mat(dt));
        for i in 0..nv {
            for k in 0..nv {
                let bf: f64 = (0..nv).map(|m| b[i][m] * f[m][k]).sum();
                assert!(
                    (bf + d[i][k]).abs() < 1e-8 * (1.0 + d[i][k].abs()),
                    "{dq} [{i}][{k}]"
                );
            }
        }
    }
    // The base position does not enter τ: its three columns of ∂τ/∂q are zero.
    let dtq = mat("dtau_dq");
    assert!(dtq.iter().all(|r| r[..3].iter().all(|x| *x == 0.0)));
    // --states: one object per state, the same as the state given alone.
    let dir = std::env::temp_dir().join(format!("dyngen-floating-states-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("states.json");
    std::fs::write(
        &file,
        format!("[{{\"q\": [{q}], \"qd\": [{v}], \"qdd\": [{a}]}}, {{\"q\": [{q}]}}]"),
    )
    .expect("writes");
    let many: Value = serde_json::from_str(&stdout(&[
        "eval",
        solo,
        "--floating",
        "--states",
        file.to_str().expect("utf-8"),
    ]))
    .expect("JSON");
    let many = many.as_array().expect("an array");
    assert_eq!(many.len(), 2);
    assert_eq!(many[0]["tau"], j["tau"]);
    assert_eq!(many[1]["g"], j["g"]);
    std::fs::remove_dir_all(&dir).ok();
    // The generated module's constants and signatures.
    let squeeze = |t: &str| t.split_whitespace().collect::<String>().replace(",)", ")");
    let code = squeeze(&stdout(&["generate", solo, "--floating"]));
    for item in [
        "pub const NQ: usize = 7 + N;",
        "pub const NV: usize = 6 + N;",
        "pub fn inverse_dynamics(q: &[f64; NQ], qd: &[f64; NV], qdd: &[f64; NV]) -> [f64; NV]",
        "pub fn inertia(q: &[f64; NQ]) -> [[f64; NV]; NV]",
        "pub fn nonlinear_effects(q: &[f64; NQ], qd: &[f64; NV]) -> [f64; NV]",
        "pub fn inertia_inverse(q: &[f64; NQ]) -> [[f64; NV]; NV]",
        "pub fn inverse_dynamics_derivatives(q: &[f64; NQ], qd: &[f64; NV], qdd: &[f64; NV]) \
         -> ([[f64; NV]; NV], [[f64; NV]; NV])",
        "pub fn forward_dynamics_derivatives(q: &[f64; NQ], qd: &[f64; NV], tau: &[f64; NV]) \
         -> ([[f64; NV]; NV], [[f64; NV]; NV], [[f64; NV]; NV])",
    ] {
        assert!(code.contains(&squeeze(item)), "{item}");
    }
    // Bad states and commands not done yet.
    for (args, says) in [
        (
            vec!["eval", solo, "--floating", "--q=0,0,0"],
            "has 3 values but the floating robot has 19",
        ),
        (
            vec![
                "eval",
                solo,
                "--floating",
                &format!("--q={}", list(nq, &|_| 0.6)),
            ],
            "not 1: give a unit quaternion",
        ),
        (
            vec![
                "simulate",
                solo,
                "--floating",
                "--controller",
                "computed-torque",
                "--csv",
                "/dev/null",
            ],
            "a free-flyer is simulated passive",
        ),
        (
            vec!["print", solo, "--floating", "--only", "B,J"],
            "`J` is not printed for a free-flyer",
        ),
        (
            vec!["eval", "robots/planar2.yaml", "--floating", "--q=0,0"],
            "applies to URDF files only",
        ),
    ] {
        let out = dyngen(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// A fixed tree's `eval --tau --derivatives` (issue 29, item 6): FD of τ(q, q̇, q̈) is q̈, and
/// B ∂q̈/∂x + ∂τ/∂x = 0 at that q̈; on a robot with coupled joints the recursions agree
/// with the reduced closed forms.
#[test]
fn eval_fixed_tree_forward_dynamics_and_derivatives() {
    let hand = "../shared/urdf/allegro_right_hand.urdf";
    if !common::root().join(hand).exists() {
        return;
    }
    let n = 16;
    let list = |f: &dyn Fn(usize) -> f64| numbers(n, f);
    let (q, v, a) = (
        list(&|i| 0.05 * i as f64 - 0.3),
        list(&|i| 0.2 - 0.03 * i as f64),
        list(&|i| 0.1 * (i % 5) as f64),
    );
    let base = ["eval", hand];
    let first = stdout(
        &[
            &base[..],
            &[
                &format!("--q={q}"),
                &format!("--qd={v}"),
                &format!("--qdd={a}"),
            ],
        ]
        .concat(),
    );
    let j: Value = serde_json::from_str(&first).expect("JSON");
    let tau: Vec<f64> = j["tau"]
        .as_array()
        .expect("tau")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    let b = j["B"].clone();
    let tau_s = tau
        .iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(",");
    let out = stdout(
        &[
            &base[..],
            &[
                &format!("--q={q}"),
                &format!("--qd={v}"),
                &format!("--qdd={a}"),
                &format!("--tau={tau_s}"),
                "--derivatives",
            ],
        ]
        .concat(),
    );
    let j: Value = serde_json::from_str(&out).expect("JSON");
    let av: Vec<f64> = a.split(',').map(|x| x.parse().expect("number")).collect();
    for (x, y) in j["qdd"].as_array().expect("qdd").iter().zip(&av) {
        assert!((x.as_f64().expect("number") - y).abs() < 1e-7, "{x} vs {y}");
    }
    let at = |m: &Value, i: usize, k: usize| m[i][k].as_f64().expect("number");
    for (f, d) in [("dqdd_dq", "dtau_dq"), ("dqdd_dqd", "dtau_dqd")] {
        for i in 0..n {
            for k in 0..n {
                let bf: f64 = (0..n).map(|m| at(&b, i, m) * at(&j[f], m, k)).sum();
                let dd = at(&j[d], i, k);
                assert!((bf + dd).abs() < 1e-8 * (1.0 + dd.abs()), "{f} [{i}][{k}]");
            }
        }
    }
    // A robot with coupled (mimic) joints: the recursions restricted to its coordinates
    // (lower::reduce) against its reduced closed forms (model::coupling), two routes: the
    // closed forms' τ at q̈ fed to the graphs' forward dynamics gives q̈ back.
    let pr2 = "../shared/urdf/pr2.urdf";
    if common::root().join(pr2).exists() {
        let arm = [
            pr2,
            "--root",
            "torso_lift_link",
            "--tip",
            "r_gripper_l_finger_tip_link",
        ];
        let n = 8;
        let list = |f: &dyn Fn(usize) -> f64| numbers(n, f);
        let (q, v, a) = (
            list(&|i| 0.1 * i as f64 - 0.3),
            list(&|i| 0.2 - 0.05 * i as f64),
            list(&|i| 0.3 * (i % 3) as f64 - 0.2),
        );
        let (qa, va, aa) = (
            format!("--q={q}"),
            format!("--qd={v}"),
            format!("--qdd={a}"),
        );
        let mut args = vec!["eval"];
        args.extend(arm);
        args.extend([qa.as_str(), va.as_str(), aa.as_str()]);
        let first = stdout(&args);
        let j: Value = serde_json::from_str(&first).expect("JSON");
        let tau = j["tau"].as_array().expect("tau").clone();
        assert_eq!(tau.len(), n, "the coordinates of the arm and its gripper");
        let tau_s = tau
            .iter()
            .map(|x| format!("{:e}", x.as_f64().expect("number")))
            .collect::<Vec<_>>()
            .join(",");
        let ta = format!("--tau={tau_s}");
        let mut args = vec!["eval"];
        args.extend(arm);
        args.extend([qa.as_str(), va.as_str(), ta.as_str(), "--derivatives"]);
        let k: Value = serde_json::from_str(&stdout(&args)).expect("JSON");
        let av: Vec<f64> = a.split(',').map(|x| x.parse().expect("number")).collect();
        for (x, y) in k["qdd"].as_array().expect("qdd").iter().zip(&av) {
            assert!((x.as_f64().expect("number") - y).abs() < 1e-7, "{x} vs {y}");
        }
        assert_eq!(k["dtau_dq"].as_array().map(Vec::len), Some(n));
    }
}

/// `print --floating` (issue 29, item 4): a free-flyer is printed as computations in
/// Pinocchio's layout, gravity through the base frame's vector g_b (the base orientation
/// never printed), text and LaTeX; the parts a free-flyer does not have are refused. (The
/// printed values are checked against the reference in `tests/tests/trees.rs`.)
#[test]
fn print_floating_writes_the_free_flyer() {
    let text = stdout(&["print", "robots/puma560.urdf", "--floating"]);
    for section in [
        "\nB(q) (",
        "\nC(q, v) (",
        "\ng(q, gb) (",
        "\nfriction (",
        "\nequations of motion (",
    ] {
        assert!(text.contains(section), "{section}");
    }
    let body = body(&text);
    assert!(
        body.contains("gb_x") && body.contains("gb_z"),
        "gravity in the base frame"
    );
    for base in ["qw", "qx"] {
        assert!(!body
            .split(|c: char| !c.is_alphanumeric())
            .any(|w| w == base));
    }
    // 12 velocity coordinates: B's upper triangle has 78 entries, τ 12.
    assert_eq!(body.lines().filter(|l| l.starts_with("  b")).count(), 78);
    assert!(body.contains("\n  tau12 = "), "τ has 12 rows");
    let tex = stdout(&[
        "print",
        "robots/puma560.urdf",
        "--floating",
        "--format",
        "latex",
        "--only",
        "g",
    ]);
    assert!(tex.contains("g^b_x"), "LaTeX names g_b");
    assert_eq!(
        stdout(&["print", "robots/puma560.urdf", "--floating"]),
        text,
        "deterministic"
    );
}

/// A free-flyer's regressor and identification on the command line: `print --floating --only
/// Y` writes the base regressor (NV rows), `excite --floating` writes the floating samples
/// CSV and `identify --floating` recovers the base parameters from them (noiseless: the total
/// mass `MR0` of the hopper fixture, 3 + 4 × 0.7 kg, to 1e-9).
#[test]
fn floating_regressor_and_identification() {
    let hopper = "generated-examples/fixtures/hopper.urdf";
    let printed = stdout(&["print", hopper, "--floating", "--only", "Y"]);
    assert!(
        printed.contains("base regressor Y_b (10 x 38)"),
        "{}",
        &printed[..printed.len().min(2000)]
    );
    let dir = std::env::temp_dir().join(format!("dyngen-floating-id-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv = dir.join("samples.csv");
    let csv = csv.to_str().expect("utf-8");
    let args = [
        "excite",
        hopper,
        "--floating",
        "--duration",
        "5",
        "--rate",
        "50",
        "-o",
        csv,
    ];
    stdout(&args);
    let text = std::fs::read_to_string(csv).expect("written");
    assert!(
        text.starts_with("x,y,z,qx,qy,qz,qw,q1,q2,q3,q4,vx,vy,vz,wx,wy,wz,qd1,"),
        "{}",
        &text[..200]
    );
    let id: Value =
        serde_json::from_str(&stdout(&["identify", hopper, "--floating", "--data", csv]))
            .expect("JSON");
    let _ = std::fs::remove_dir_all(&dir);
    let names: Vec<&str> = id["names"]
        .as_array()
        .expect("names")
        .iter()
        .map(|x| x.as_str().expect("a name"))
        .collect();
    assert_eq!(names.len(), 38);
    let k = names.iter().position(|&n| n == "MR0").expect("MR0");
    let mass = id["pib"][k].as_f64().expect("a number");
    assert!((mass - 5.8).abs() < 1e-9, "MR0 = {mass}");
    assert!(
        id["warnings"].as_array().expect("warnings").is_empty(),
        "{id}"
    );
}
