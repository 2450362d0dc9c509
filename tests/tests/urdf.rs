//! URDF input: the URDF versions of robots in robots/ give the same exact model as their DH
//! descriptions, agree with the independent f64 reference, and bad files are reported with
//! file:line:col.

use dyngen::model::numeric::{Binding, State};
use dyngen::model::regressor::Regressor;
use dyngen::{Config, Poly, Robot, SymbolicModel};
use dyngen_tests::{rel_err, urdf_paths, RefRobot};
use rand::{Rng, SeedableRng};

fn robots_dir() -> std::path::PathBuf {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots")).to_path_buf()
}

fn load(name: &str) -> Robot {
    Robot::from_file(robots_dir().join(name), &Config::new())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `p` (a polynomial of `from`'s symbols) in the symbols of `to`, matched by name — the two
/// descriptions number their symbols differently (the YAML's parameters come first).
fn rename(p: &Poly, from: &Robot, to: &Robot) -> Poly {
    p.map_terms(|mono, q| {
        let mut t = Poly::constant(q.clone());
        for (v, e) in mono.factors() {
            let name = from.symbols().name(v);
            let w = to.symbols().lookup(name).unwrap_or_else(|| {
                panic!("symbol `{name}` of {} is not in {}", from.file(), to.file())
            });
            t = &t * &Poly::var(w).pow(e);
        }
        t
    })
}

/// B, C, g, friction and τ (and Y π) of the URDF are canonically equal to the DH description's.
fn same_model(yaml: &str, urdf: &str) {
    let (ry, ru) = (load(yaml), load(urdf));
    assert_eq!(ry.n(), ru.n());
    let (my, mut mu) = (SymbolicModel::new(&ry), SymbolicModel::new(&ru));
    let map = |p: &Poly| rename(p, &ru, &ry);
    let mapv = |v: &[Poly]| v.iter().map(map).collect::<Vec<_>>();
    mu.b = mu.b.iter().map(|r| mapv(r)).collect();
    mu.c = mu.c.iter().map(|r| mapv(r)).collect();
    mu.g = mapv(&mu.g);
    mu.friction = mapv(&mu.friction);
    mu.kinetic = map(&mu.kinetic);
    for i in 0..ry.n() {
        for j in 0..ry.n() {
            assert!(
                my.b[i][j] == mu.b[i][j],
                "{urdf}: b{}{} differs",
                i + 1,
                j + 1
            );
            assert!(
                my.c[i][j] == mu.c[i][j],
                "{urdf}: C{}{} differs",
                i + 1,
                j + 1
            );
        }
        assert!(my.g[i] == mu.g[i], "{urdf}: g{} differs", i + 1);
        assert!(
            my.friction[i] == mu.friction[i],
            "{urdf}: friction{} differs",
            i + 1
        );
    }
    assert_eq!(my.kinetic, mu.kinetic, "{urdf}: T differs");
    // The regressor of the URDF (standard parameters in its own link frames) gives the same τ.
    let yu = Regressor::new(&ru);
    assert_eq!(
        mapv(&yu.y_times(&yu.pi())),
        my.tau(&ry, true),
        "{urdf}: Y π ≠ τ"
    );
    let (by, bu) = (Regressor::new(&ry).base_params(), yu.base_params());
    assert_eq!(by.len(), bu.len(), "{urdf}: number of base parameters");
}

#[test]
fn puma560_urdf_is_the_dh_model() {
    same_model("puma560.yaml", "puma560.urdf");
}

#[test]
fn rx90_urdf_is_the_modified_dh_model() {
    same_model("rx90.yaml", "rx90.urdf");
}

/// τ (friction and rotors included), B, C q̇ and g of every URDF in robots/ agree with the
/// independent f64 reference (which places the joints with its own f64 code), and so do the
/// pose and the Jacobian (tool frame included).
#[test]
fn urdf_models_agree_with_the_reference() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(6);
    let paths = urdf_paths();
    assert!(paths.len() >= 2, "{paths:?}");
    for path in paths {
        let r = Robot::from_file(&path, &Config::new()).expect("loads");
        let vals = r.param_values(&[]).expect("values");
        let reference = RefRobot::new(&r, &vals);
        let m = SymbolicModel::new(&r);
        let tau_sym = m.tau(&r, true);
        let cqd_sym = m.c_qd(&r);
        let n = r.n();
        for _ in 0..50 {
            let mut v = |s: f64| (0..n).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
            let st = State {
                q: v(3.0),
                qd: v(2.0),
                qdd: v(2.0),
            };
            let bind = Binding::new(&r, &vals, &st).expect("bind");
            let check = |what: &str, got: &[f64], want: &[f64]| {
                let scale = want.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
                for i in 0..got.len() {
                    assert!(
                        rel_err(got[i], want[i], scale) < 1e-9,
                        "{}: {what}[{i}] {} vs reference {}",
                        r.name(),
                        got[i],
                        want[i]
                    );
                }
            };
            let zero = vec![0.0; n];
            check(
                "tau",
                &bind.eval_vec(&tau_sym).expect("tau"),
                &reference.rnea(&st.q, &st.qd, &st.qdd, true, true),
            );
            check(
                "g",
                &bind.eval_vec(&m.g).expect("g"),
                &reference.rnea(&st.q, &zero, &zero, true, false),
            );
            check(
                "C qd",
                &bind.eval_vec(&cqd_sym).expect("cqd"),
                &reference.rnea(&st.q, &st.qd, &zero, false, false),
            );
            let b_ref = reference.inertia(&st.q);
            for i in 0..n {
                check("B row", &bind.eval_vec(&m.b[i]).expect("B"), &b_ref[i]);
            }
            let pose = reference.pose(&st.q);
            let ee = m.kin.ee.to_mat4();
            for i in 0..3 {
                let got: Vec<f64> = (0..4)
                    .map(|j| bind.eval(&ee[i][j]).expect("pose"))
                    .collect();
                check("pose row", &got, &pose[i]);
            }
            let jr = reference.jacobian(&st.q);
            for i in 0..6 {
                check("J row", &bind.eval_vec(&m.jacobian[i]).expect("J"), &jr[i]);
            }
        }
    }
}

const FILE: &str = "arm.urdf";

fn err(text: &str, tip: Option<&str>) -> String {
    let opts = {
        let mut conf = Config::new();
        if let Some(x) = tip.map(str::to_string) {
            conf.tip(x);
        }
        conf
    };
    match Robot::from_urdf(FILE, text, &opts) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A two-joint arm; `{J2}` is replaced by the second joint's text.
fn arm(j2: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  </joint>
{j2}
</robot>
"#
    )
}

const J2: &str = r#"  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="1 0 0" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
  </joint>"#;

#[test]
fn a_small_urdf_loads() {
    let r = Robot::from_urdf(FILE, &arm(J2), &Config::new()).expect("loads");
    assert_eq!(r.n(), 2);
    assert_eq!(r.name(), "arm");
    // rpy 0.3 is not a multiple of π/2: an exact rational point of the unit circle, no
    // symbol, within 1e-15 of the angle.
    assert!(r.const_angles().is_empty());
    let dyngen::Placement::General { rot, .. } = &r.links()[1].placement() else {
        panic!("a URDF joint has a general placement")
    };
    let (c, s) = (
        rot[1][1].as_constant().expect("a number"),
        rot[2][1].as_constant().expect("a number"),
    );
    assert!((&(&c * &c) + &(&s * &s)).is_one(), "c² + s² = 1 exactly");
    assert!((c.to_f64() - 0.3f64.cos()).abs() < 1e-15);
    assert!((s.to_f64() - 0.3f64.sin()).abs() < 1e-15);
}

#[test]
fn malformed_urdf_is_reported_with_line_and_column() {
    let cases: Vec<(String, Option<&str>, &str)> = vec![
        // XML syntax error: the unclosed <robot>.
        (
            "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n".into(),
            None,
            "arm.urdf:3:1: XML error: expected 'link' tag, not 'robot'\n",
        ),
        (
            arm(&J2.replace("<parent link=\"l1\"/>", "")),
            None,
            "arm.urdf:12:3: joint `j2` has no <parent>",
        ),
        (
            arm(&J2.replace("<child link=\"l2\"/>", "")),
            None,
            "arm.urdf:12:3: joint `j2` has no <child>",
        ),
        (
            arm(&J2.replace("child link=\"l2\"", "child link=\"l9\"")),
            None,
            "arm.urdf:13:37: joint `j2` names the child link `l9`, which is not declared",
        ),
        (
            arm(&J2.replace("type=\"revolute\"", "type=\"screw\"")),
            None,
            "arm.urdf:12:26: unknown joint type `screw`",
        ),
        (
            arm(&J2.replace("type=\"revolute\"", "type=\"floating\"")),
            Some("l2"),
            "arm.urdf:12:26: joint `j2` on the chain from `base` to `l2` is floating or planar",
        ),
        // A cycle: l1's parent becomes l2, whose parent is l1.
        (
            arm(J2).replace(
                "<parent link=\"base\"/><child link=\"l1\"/>",
                "<parent link=\"l2\"/><child link=\"l1\"/>",
            ),
            None,
            "the joints form a cycle",
        ),
        (
            arm(&J2.replace("xyz=\"1 0 0\"", "xyz=\"1 0x 0\"")),
            None,
            "arm.urdf:13:57: `0x` in `xyz` of the <origin> of joint `j2` is not a number",
        ),
        (
            arm(&J2.replace("axis xyz=\"0 1 0\"", "axis xyz=\"0 0 0\"")),
            None,
            "the axis of joint `j2` is the zero vector",
        ),
        (
            arm(J2).replacen("<mass value=\"1\"/>", "<mass value=\"-1\"/>", 1),
            None,
            "arm.urdf:4:28: negative mass -1 in the <inertial> of link `l1`",
        ),
        // (A tree that branches is no longer an error: it is modelled whole, tests/trees.rs.)
        (arm(J2), Some("nope"), "tip link `nope` is not a link"),
        // Inverted and signed limits loaded silently (Q_MIN above Q_MAX in the generated code).
        (
            arm(&J2.replace(
                "<axis xyz=\"0 1 0\"/>",
                "<axis xyz=\"0 1 0\"/><limit lower=\"1\" upper=\"-1\"/>",
            )),
            None,
            "arm.urdf:13:120: upper -1 is below lower 1 in the <limit> of joint `j2`",
        ),
        (
            arm(&J2.replace(
                "<axis xyz=\"0 1 0\"/>",
                "<axis xyz=\"0 1 0\"/><limit velocity=\"2\" effort=\"-10\"/>",
            )),
            None,
            "arm.urdf:13:124: negative `effort` -10 in the <limit> of joint `j2`",
        ),
    ];
    let mut bad = Vec::new();
    for (text, tip, want) in cases {
        let e = err(&text, tip);
        if !e.contains(want) || !e.contains("help:") {
            bad.push(format!("expected `{want}` and a hint, got:\n{e}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n\n"));
}

#[test]
fn tip_selects_a_branch() {
    let text = arm(&format!("{J2}\n  <link name=\"l3\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n  <joint name=\"j3\" type=\"prismatic\"><parent link=\"l1\"/><child link=\"l3\"/></joint>"));
    for (tip, kinds) in [("l2", "RR"), ("l3", "RP")] {
        let opts = {
            let mut conf = Config::new();
            conf.tip(tip);
            conf
        };
        let r = Robot::from_urdf(FILE, &text, &opts).expect("loads with a tip");
        let k: String = r
            .links()
            .iter()
            .map(|l| {
                if l.joint() == dyngen::JointKind::Revolute {
                    'R'
                } else {
                    'P'
                }
            })
            .collect();
        assert_eq!(k, kinds);
    }
}

/// The same two-joint arm as a YAML description with general placements (`origin`, `axis`,
/// `limits`) instead of DH rows.
const ARM_YAML: &str = r#"name: arm
gravity: [0, 0, -g]
params:
  g: 9.81
links:
  - joint: revolute
    axis: [0, 0, 1]
    mass: 1
    com: [0, 0, 0]
    inertia: [0.1, 0.1, 0.1, 0, 0, 0]
  - joint: revolute
    origin: {xyz: [1, 0, 0], rpy: [0.3, 0, 0]}
    axis: [0, 1, 0]
    mass: 1
    com: [0.5, 0, 0]
    inertia: [0.1, 0.1, 0.1, 0, 0, 0]
    limits: {lower: -1.5, upper: 1.5, velocity: 2, effort: 10}
"#;

#[test]
fn yaml_general_placements_match_the_urdf() {
    let ry = Robot::from_yaml("arm.yaml", ARM_YAML, &Config::new()).expect("yaml loads");
    let ru = Robot::from_urdf(FILE, &arm(J2), &Config::new()).expect("urdf loads");
    assert_eq!(ry.links()[1].limits().effort, Some(Poly::int(10)));
    let (my, mu) = (SymbolicModel::new(&ry), SymbolicModel::new(&ru));
    let vy = ry.param_values(&[]).expect("values");
    let vu = ru.param_values(&[]).expect("values");
    let reference = RefRobot::new(&ry, &vy);
    let mut rng = rand::rngs::StdRng::seed_from_u64(2);
    for _ in 0..20 {
        let mut v = |s: f64| (0..2).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
        let st = State {
            q: v(3.0),
            qd: v(2.0),
            qdd: v(2.0),
        };
        let ty = Binding::new(&ry, &vy, &st)
            .expect("bind")
            .eval_vec(&my.tau(&ry, false))
            .expect("tau");
        let tu = Binding::new(&ru, &vu, &st)
            .expect("bind")
            .eval_vec(&mu.tau(&ru, false))
            .expect("tau");
        let tr = reference.rnea(&st.q, &st.qd, &st.qdd, true, false);
        for i in 0..2 {
            assert!(rel_err(ty[i], tu[i], 1.0) < 1e-12, "{ty:?} vs {tu:?}");
            assert!(
                rel_err(ty[i], tr[i], 1.0) < 1e-9,
                "{ty:?} vs reference {tr:?}"
            );
        }
    }
    // With quarter-turn angles only the two are canonically equal (same symbols).
    let y2 = ARM_YAML.replace("rpy: [0.3, 0, 0]", "rpy: [1.5707963267948966, 0, 0]");
    let u2 = arm(&J2.replace("rpy=\"0.3 0 0\"", "rpy=\"1.5707963267948966 0 0\""));
    let ry = Robot::from_yaml("arm.yaml", &y2, &Config::new()).expect("yaml loads");
    let ru = Robot::from_urdf(FILE, &u2, &Config::new()).expect("urdf loads");
    let (my, mu) = (SymbolicModel::new(&ry), SymbolicModel::new(&ru));
    assert_eq!(my.b, mu.b);
    assert_eq!(my.g, mu.g);
    assert_eq!(my.c, mu.c);
}

#[test]
fn yaml_placement_errors() {
    let cases = [
        (
            ARM_YAML.replace(
                "    axis: [0, 1, 0]\n",
                "    axis: [0, 1, 0]\n    alpha: 0\n",
            ),
            "arm.yaml:14:12: link 2 has both a DH row (`alpha`) and a general placement",
        ),
        (
            ARM_YAML.replace("axis: [0, 1, 0]", "axis: [0, 1, 1]"),
            "arm.yaml:13:11: the `axis` of link 2 is not a unit vector",
        ),
        (
            ARM_YAML.replace("rpy: [0.3, 0, 0]", "rpy: [0.3, 0]"),
            "`rpy` in `origin` of link 2 has 2 entries, expected 3",
        ),
        (
            ARM_YAML.replace(
                "    axis: [0, 0, 1]\n",
                "    a: 0\n    alpha: 0\n    d: 0\n    theta: 0\n",
            ),
            "missing key `dh`",
        ),
    ];
    let mut bad = Vec::new();
    for (text, want) in cases {
        match Robot::from_yaml("arm.yaml", &text, &Config::new()) {
            Ok(_) => bad.push(format!("no error, expected `{want}`")),
            Err(e) => {
                let e = e.to_string();
                if !e.contains(want) || !e.contains("help:") {
                    bad.push(format!("expected `{want}` and a hint, got:\n{e}"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n\n"));
}

/// An oblique axis of any length is normalised, as URDF does, through two constant angles
/// whose (cos, sin) pairs keep it exactly a unit vector; the model agrees with the reference.
#[test]
fn oblique_axes_are_normalised_exactly() {
    for xyz in ["0 0.7071 0.7071", "0.3 -0.5 0.7", "-2 1 0.5"] {
        let text = arm(&J2.replace("axis xyz=\"0 1 0\"", &format!("axis xyz=\"{xyz}\"")));
        let r = Robot::from_urdf(FILE, &text, &Config::new()).expect("loads");
        let dyngen::Placement::General { axis, .. } = &r.links()[1].placement() else {
            panic!("general placement expected");
        };
        let norm2: Poly = axis.iter().map(|a| a * a).sum();
        assert_eq!(norm2, Poly::one(), "{xyz}: uᵀu = 1 exactly");
        let vals = r.param_values(&[]).expect("values");
        let st = State {
            q: vec![0.4, -1.1],
            qd: vec![0.7, 0.3],
            qdd: vec![-0.2, 0.9],
        };
        let bind = Binding::new(&r, &vals, &st).expect("bind");
        let given: Vec<f64> = xyz.split(' ').map(|x| x.parse().unwrap()).collect();
        let n = given.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..3 {
            let got = bind.eval(&axis[k]).expect("axis");
            assert!((got - given[k] / n).abs() < 1e-14, "{xyz}: axis[{k}] {got}");
        }
        let m = SymbolicModel::new(&r);
        let tau = bind.eval_vec(&m.tau(&r, true)).expect("tau");
        let want = RefRobot::new(&r, &vals).rnea(&st.q, &st.qd, &st.qdd, true, true);
        for i in 0..2 {
            assert!(
                rel_err(tau[i], want[i], 1.0) < 1e-9,
                "{xyz}: τ{i} {} vs {}",
                tau[i],
                want[i]
            );
        }
    }
}
