//! Published URDF files (../shared/urdf/, as robot makers and labs publish them) load with the
//! chains a user would pick — locked subtrees carrying their mass, a chosen root, mimic
//! joints off the chain — and the model agrees with an f64 reference that reads the file on
//! its own (`dyngen_tests::urdf_ref`: a tree Newton–Euler over every link, locked joints at
//! rest), at random states, to 1e-9 relative.

use dyngen::model::numeric::{Binding, Evaluator, State};
use dyngen::Kinematics;
use dyngen::Var;
use dyngen::{Config, Robot, SymbolicModel};
use dyngen_tests::urdf_ref::UrdfRef;
use dyngen_tests::{assert_close, rel_err, scale_of};
use rand::{Rng, SeedableRng};
use std::collections::HashMap;

fn urdf_dir() -> Option<std::path::PathBuf> {
    let d = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/urdf"));
    d.is_dir().then(|| d.to_path_buf())
}

/// A chain of a published file: its file, tip, root and locks.
struct Chain {
    file: &'static str,
    tip: &'static str,
    root: Option<&'static str>,
    lock: &'static [(&'static str, &'static str)],
}

/// The chains the fixture tests run (those whose exact model derives in seconds in a debug
/// build; the issue's note lists the others and their times).
const CHAINS: &[Chain] = &[
    Chain {
        file: "pr2.urdf",
        tip: "r_gripper_palm_link",
        root: None,
        lock: &[],
    },
    Chain {
        file: "pr2.urdf",
        tip: "l_gripper_palm_link",
        root: Some("torso_lift_link"),
        lock: &[],
    },
    // The gripper held open: the finger joints (a leader and its mimic followers) are locked
    // beyond the tip, and carried by the palm.
    Chain {
        file: "pr2.urdf",
        tip: "r_gripper_palm_link",
        root: Some("torso_lift_link"),
        lock: &[("r_gripper_l_finger_joint", "0.3")],
    },
    Chain {
        file: "allegro_right_hand.urdf",
        tip: "link_3.0_tip",
        root: None,
        lock: &[],
    },
    Chain {
        file: "allegro_right_hand.urdf",
        tip: "link_15.0_tip",
        root: None,
        lock: &[],
    },
    Chain {
        file: "solo12.urdf",
        tip: "FL_FOOT",
        root: None,
        lock: &[],
    },
    Chain {
        file: "solo12.urdf",
        tip: "HR_FOOT",
        root: None,
        lock: &[],
    },
    Chain {
        file: "ur5_gripper.urdf",
        tip: "tool0",
        root: None,
        lock: &[],
    },
    Chain {
        file: "romeo_small.urdf",
        tip: "r_sole",
        root: None,
        lock: &[],
    },
];

/// Chains whose closed forms are large (angles a hair off a quarter turn: see docs/urdf.md,
/// "Residues for long denominators"): 55 s for all of them in release, minutes in the test
/// profile; run with `DYNGEN_SLOW_URDF=1`, in release.
const SLOW_CHAINS: &[Chain] = &[
    Chain {
        file: "bluevolta_bravo7_gripper.urdf",
        tip: "bravo_finger_jaws_base_link",
        root: None,
        lock: &[],
    },
    Chain {
        file: "romeo_small.urdf",
        tip: "l_wrist",
        root: None,
        lock: &[],
    },
    Chain {
        file: "icub_reduced.urdf",
        tip: "r_sole",
        root: None,
        lock: &[],
    },
    Chain {
        file: "icub_reduced.urdf",
        tip: "l_hand",
        root: Some("chest"),
        lock: &[],
    },
    Chain {
        file: "tiago.urdf",
        tip: "arm_tool_link",
        root: Some("torso_lift_link"),
        lock: &[],
    },
    Chain {
        file: "tiago.urdf",
        tip: "arm_tool_link",
        root: None,
        lock: &[],
    },
];

fn load(dir: &std::path::Path, c: &Chain) -> Robot {
    let opts = {
        let mut conf = Config::new();
        conf.tip(c.tip);
        if let Some(x) = c.root {
            conf.root(x);
        }
        for (j, v) in c.lock {
            conf.lock(*j, *v);
        }
        conf
    };
    let r = Robot::from_file(dir.join(c.file), &opts)
        .unwrap_or_else(|e| panic!("{} --tip {}: {e}", c.file, c.tip));
    // The reference is rigid-body only.
    r.without_rotors()
}

fn reference(dir: &std::path::Path, c: &Chain) -> UrdfRef {
    let text = std::fs::read_to_string(dir.join(c.file)).expect("readable");
    let locks: Vec<(&str, f64)> = c
        .lock
        .iter()
        .map(|(j, v)| (*j, v.parse::<f64>().expect("a number")))
        .collect();
    UrdfRef::new(&text, c.root, c.tip, &locks, [0.0, 0.0, -9.81])
        .unwrap_or_else(|e| panic!("reference {} --tip {}: {e}", c.file, c.tip))
}

/// `file --tip TIP [--root ROOT]`, for messages.
fn label(c: &Chain) -> String {
    format!(
        "{} --tip {}{}",
        c.file,
        c.tip,
        c.root.map(|r| format!(" --root {r}")).unwrap_or_default()
    )
}

/// A state with every entry uniform in (−1, 1).
fn random_state(rng: &mut impl Rng, n: usize) -> State {
    let mut v = || {
        (0..n)
            .map(|_| rng.gen_range(-1.0..1.0))
            .collect::<Vec<f64>>()
    };
    State {
        q: v(),
        qd: v(),
        qdd: v(),
    }
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Asserts agreement to 1e-9 relative (see [`assert_close`]) and returns the worst relative
/// error, for the report.
fn agree(what: &str, got: &[f64], want: &[f64]) -> f64 {
    assert_close(what, got, want, 1e-9);
    let s = scale_of(want);
    got.iter()
        .zip(want)
        .map(|(a, b)| rel_err(*a, *b, s))
        .fold(0.0, f64::max)
}

#[test]
fn published_chains_agree_with_the_independent_reference() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(13);
    let slow = std::env::var_os("DYNGEN_SLOW_URDF").is_some();
    for c in CHAINS.iter().chain(SLOW_CHAINS.iter().filter(|_| slow)) {
        let what = label(c);
        let r = load(&dir, c);
        let rf = reference(&dir, c);
        assert_eq!(r.n(), rf.n(), "{what}: joint count");
        assert!(
            r.const_angles().is_empty(),
            "{what}: numeric angles add no symbols"
        );
        let model = SymbolicModel::new(&r);
        let kin = Kinematics::new(&r);
        let params = r.param_values(&[]).expect("values");
        let n = r.n();
        let mut worst = 0.0f64;
        for _ in 0..3 {
            let s = random_state(&mut rng, n);
            let b = Binding::new(&r, &params, &s).expect("bound");
            let tau = b.eval_vec(&model.tau(&r, false)).expect("τ");
            assert_close(
                &format!("{what}: τ"),
                &tau,
                &rf.rnea(&s.q, &s.qd, &s.qdd),
                1e-9,
            );
            let bm = b.eval_mat(&model.b).expect("B");
            assert_close(
                &format!("{what}: B"),
                &flat(&bm),
                &flat(&rf.inertia(&s.q)),
                1e-9,
            );
            let g = b.eval_vec(&model.g).expect("g");
            worst = worst.max(agree(&format!("{what}: g"), &g, &rf.gravity_torque(&s.q)));
            let cqd = b.eval_vec(&model.c_qd(&r)).expect("C q̇");
            let zero = vec![0.0; n];
            let want: Vec<f64> = rf
                .rnea(&s.q, &s.qd, &zero)
                .iter()
                .zip(rf.gravity_torque(&s.q))
                .map(|(t, g)| t - g)
                .collect();
            worst = worst.max(agree(&format!("{what}: C q̇"), &cqd, &want));
            let j = b.eval_mat(&model.jacobian).expect("J");
            assert_close(
                &format!("{what}: J"),
                &flat(&j),
                &flat(&rf.jacobian(&s.q)),
                1e-9,
            );
            let pose: Vec<f64> = (0..3)
                .flat_map(|i| (0..4).map(move |k| (i, k)))
                .map(|(i, k)| {
                    let p = if k < 3 { &kin.ee.r[i][k] } else { &kin.ee.p[i] };
                    b.eval(p).expect("pose")
                })
                .collect();
            let want: Vec<f64> = rf.pose(&s.q)[..3].iter().flatten().copied().collect();
            worst = worst.max(agree(&format!("{what}: pose"), &pose, &want));
        }
        eprintln!("{what}: n = {n}, worst relative error {worst:.1e}");
    }
}

/// Every chain, the slow ones included, evaluated the way `dyngen eval` evaluates these files
/// (the Newton–Euler recursion in numbers, no closed forms): τ, B, g, C q̇, J and the pose
/// against the independent reference.
#[test]
fn every_chain_evaluates_recursively_as_the_reference() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    for c in CHAINS.iter().chain(SLOW_CHAINS) {
        let what = label(c);
        let r = load(&dir, c);
        let rf = reference(&dir, c);
        assert!(
            dyngen::model::numeric::evaluates_recursively(&r) || r.n() < 7,
            "{what}: long numeric chains evaluate recursively"
        );
        let ev = Evaluator::recursive(&r).expect("numeric");
        let params = r.param_values(&[]).expect("values");
        let n = r.n();
        let mut worst = 0.0f64;
        for _ in 0..3 {
            let s = random_state(&mut rng, n);
            let e = ev.evaluate(&params, &s, false).expect("evaluates");
            let zero = vec![0.0; n];
            let g = rf.gravity_torque(&s.q);
            let cqd: Vec<f64> = rf
                .rnea(&s.q, &s.qd, &zero)
                .iter()
                .zip(&g)
                .map(|(t, g)| t - g)
                .collect();
            let got_cqd: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| e.c[i][j] * s.qd[j]).sum())
                .collect();
            for (name, got, want) in [
                ("τ", e.tau.clone(), rf.rnea(&s.q, &s.qd, &s.qdd)),
                ("B", flat(&e.b), flat(&rf.inertia(&s.q))),
                ("g", e.g.clone(), g),
                ("C q̇", got_cqd, cqd),
                ("J", flat(&e.j), flat(&rf.jacobian(&s.q))),
                (
                    "pose",
                    flat(&e.pose[..3]),
                    rf.pose(&s.q)[..3].iter().flatten().copied().collect(),
                ),
            ] {
                worst = worst.max(agree(&format!("{what}: {name}"), &got, &want));
            }
        }
        eprintln!("{what}: n = {n}, recursive evaluation, worst relative error {worst:.1e}");
    }
}

/// The values of the printout's names at state `s` with contact wrench `h`: cos and sin of
/// each joint angle under the names the symbol table gives them, q, q̇, q̈, sgn(q̇) and h.
fn printed_inputs(r: &Robot, s: &State, h: &[f64; 6]) -> HashMap<String, f64> {
    let mut v = HashMap::new();
    for (i, &l) in r.coordinates().iter().enumerate() {
        let link = &r.links()[l];
        if let dyngen::JointVar::Revolute { angle } = link.q() {
            v.insert(r.symbols().name(Var::cos(angle)).to_string(), s.q[i].cos());
            v.insert(r.symbols().name(Var::sin(angle)).to_string(), s.q[i].sin());
        }
        v.insert(format!("q{}", i + 1), s.q[i]);
        v.insert(r.symbols().name(link.qd()).to_string(), s.qd[i]);
        v.insert(r.symbols().name(link.qdd()).to_string(), s.qdd[i]);
        v.insert(r.symbols().name(link.sgn()).to_string(), s.qd[i].signum());
    }
    for (k, x) in h.iter().enumerate() {
        v.insert(format!("h{}", k + 1), *x);
    }
    v
}

/// The long chains `print` writes as computations (their closed forms are not derived): every
/// entry, read back from the printed text by an independent evaluator, agrees with the
/// independent reference: B, g, τ (less the printed friction), C q̇, the Christoffel symbols
/// (Σ c_ijk q̇_j q̇_k = C q̇), J, Jᵀh, T = ½ q̇ᵀ B q̇, and ∂U/∂q = g (central differences).
#[test]
fn chains_printed_as_computations_evaluate_as_the_reference() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(19);
    let mut printed = 0;
    for c in CHAINS.iter().chain(SLOW_CHAINS) {
        let what = label(c);
        let r = load(&dir, c);
        let parts = dyngen::print::Part::MODEL;
        if !matches!(
            dyngen::print::Printout::of(&r, parts),
            dyngen::print::Printout::Steps
        ) {
            continue;
        }
        printed += 1;
        let rf = reference(&dir, c);
        let text =
            dyngen::print::render_steps(&r, parts, dyngen::print::Format::Text).expect("prints");
        let n = r.n();
        let idx = |i: usize, j: usize| dyngen::print::index_names(n, &[i + 1, j + 1]).0;
        let mut worst = 0.0f64;
        for _ in 0..3 {
            let s = random_state(&mut rng, n);
            let h: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
            let v = dyngen_tests::printed::evaluate(&text, &printed_inputs(&r, &s, &h));
            let at = |name: String| v[&name];
            let b: Vec<f64> = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i.min(j), i.max(j))))
                .map(|(i, j)| at(format!("b{}", idx(i, j))))
                .collect();
            let one =
                |p: &str, i: usize| at(format!("{p}{}", dyngen::print::index_names(n, &[i + 1]).0));
            let g: Vec<f64> = (0..n).map(|i| one("g", i)).collect();
            let tau: Vec<f64> = (0..n)
                .map(|i| one("tau", i) - v.get(&format!("f{}", i + 1)).copied().unwrap_or(0.0))
                .collect();
            let cqd: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| at(format!("c{}", idx(i, j))) * s.qd[j])
                        .sum()
                })
                .collect();
            let christoffel: Vec<f64> = (0..n)
                .map(|i| {
                    let mut sum = 0.0;
                    for j in 0..n {
                        for k in j..n {
                            let name = format!(
                                "c{}",
                                dyngen::print::index_names(n, &[i + 1, j + 1, k + 1]).0
                            );
                            let w = if j == k { 1.0 } else { 2.0 };
                            sum += w * v.get(&name).copied().unwrap_or(0.0) * s.qd[j] * s.qd[k];
                        }
                    }
                    sum
                })
                .collect();
            let jac: Vec<f64> = (0..6)
                .flat_map(|r| (0..n).map(move |j| (r, j)))
                .map(|(r, j)| at(format!("J{}", idx(r, j))))
                .collect();
            let jth: Vec<f64> = (0..n).map(|i| one("JTh", i)).collect();
            let rj = rf.jacobian(&s.q);
            let want_jth: Vec<f64> = (0..n)
                .map(|i| (0..6).map(|r| rj[r][i] * h[r]).sum())
                .collect();
            let rb = rf.inertia(&s.q);
            let want_t: f64 = 0.5
                * (0..n)
                    .map(|i| (0..n).map(|j| s.qd[i] * rb[i][j] * s.qd[j]).sum::<f64>())
                    .sum::<f64>();
            let zero = vec![0.0; n];
            let rg = rf.gravity_torque(&s.q);
            let want_cqd: Vec<f64> = rf
                .rnea(&s.q, &s.qd, &zero)
                .iter()
                .zip(&rg)
                .map(|(t, g)| t - g)
                .collect();
            for (name, got, want) in [
                ("B", b, flat(&rb)),
                ("g", g, rg.clone()),
                ("τ", tau, rf.rnea(&s.q, &s.qd, &s.qdd)),
                ("C q̇", cqd, want_cqd.clone()),
                ("Σ c_ijk q̇_j q̇_k", christoffel, want_cqd),
                ("J", jac, flat(&rj)),
                ("Jᵀh", jth, want_jth),
                ("T", vec![at("T".into())], vec![want_t]),
            ] {
                worst = worst.max(agree(&format!("{what}: printed {name}"), &got, &want));
            }
            // ∂U/∂q_i = g_i, by central differences of the printed U.
            let step = 1e-5;
            let du: Vec<f64> = (0..n)
                .map(|i| {
                    let mut u = [0.0; 2];
                    for (k, d) in [step, -step].iter().enumerate() {
                        let mut t = s.clone();
                        t.q[i] += d;
                        u[k] = dyngen_tests::printed::evaluate(&text, &printed_inputs(&r, &t, &h))
                            ["U"];
                    }
                    (u[0] - u[1]) / (2.0 * step)
                })
                .collect();
            assert_close(&format!("{what}: printed ∂U/∂q"), &du, &rg, 1e-6);
        }
        eprintln!("{what}: printed as computations, worst relative error {worst:.1e}");
    }
    assert!(
        printed >= 6,
        "the long chains print as computations ({printed})"
    );
}

/// The regressor parts of chains printed as computations: the standard parameters' values,
/// π_b = K π and the base parameters' values (from the numeric recursion), and Y_b as a
/// computation, all read back from the printed text: Y_b π_b equals the reference τ plus the
/// printed friction, and π_b = K π evaluated at the printed π equals the printed π_b values.
#[test]
fn regressor_parts_printed_with_computations_give_tau() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(23);
    for c in [&CHAINS[1], &SLOW_CHAINS[3]] {
        let what = label(c);
        let r = load(&dir, c);
        use dyngen::print::Part;
        let parts = [Part::Pi, Part::Base, Part::Friction, Part::Y];
        assert!(matches!(
            dyngen::print::Printout::of(&r, &parts),
            dyngen::print::Printout::Steps
        ));
        let text =
            dyngen::print::render_steps(&r, &parts, dyngen::print::Format::Text).expect("prints");
        let columns: Vec<&str> = text
            .split_once("columns: ")
            .and_then(|(_, rest)| rest.split_once("; zero entries omitted"))
            .map(|(cols, _)| cols.split(", ").collect())
            .expect("the base regressor names its columns");
        let rf = reference(&dir, c);
        let n = r.n();
        let mut worst = 0.0f64;
        for _ in 0..3 {
            let s = random_state(&mut rng, n);
            let v = dyngen_tests::printed::evaluate(&text, &printed_inputs(&r, &s, &[0.0; 6]));
            let width = n.max(columns.len());
            let tau: Vec<f64> = (0..n)
                .map(|i| {
                    columns
                        .iter()
                        .enumerate()
                        .map(|(j, name)| {
                            let y = dyngen::print::index_names(width, &[i + 1, j + 1]).0;
                            v.get(&format!("yb{y}")).copied().unwrap_or(0.0) * v[*name]
                        })
                        .sum()
                })
                .collect();
            let want: Vec<f64> = rf
                .rnea(&s.q, &s.qd, &s.qdd)
                .iter()
                .enumerate()
                .map(|(i, t)| t + v.get(&format!("f{}", i + 1)).copied().unwrap_or(0.0))
                .collect();
            worst = worst.max(agree(&format!("{what}: printed Y_b π_b"), &tau, &want));
            // π_b = K π at the printed π (the text before the values section) is π_b.
            let (combinations, _) = text
                .split_once("\nbase parameter values")
                .expect("a values section");
            let k_pi =
                dyngen_tests::printed::evaluate(combinations, &printed_inputs(&r, &s, &[0.0; 6]));
            let (got, want): (Vec<f64>, Vec<f64>) =
                columns.iter().map(|name| (k_pi[*name], v[*name])).unzip();
            worst = worst.max(agree(&format!("{what}: printed K π"), &got, &want));
        }
        eprintln!("{what}: printed Y_b π_b, worst relative error {worst:.1e}");
    }
}

/// A small arm: base → l1 (revolute z) → l2 (revolute y) → l3 (revolute z), l3 carrying a
/// gripper finger on a prismatic joint that mimics nothing.
fn arm(j3_type: &str, j3_rpy: &str) -> String {
    let inertial = |m: &str, x: &str| {
        format!("<inertial><origin xyz=\"{x} 0.01 0\" rpy=\"0.2 0 0\"/><mass value=\"{m}\"/><inertia ixx=\"0.03\" ixy=\"0.001\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.025\"/></inertial>")
    };
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="l1">{}</link>
  <link name="l2">{}</link>
  <link name="l3">{}</link>
  <link name="finger">{}</link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0" rpy="1.57 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="{j3_type}"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0" rpy="{j3_rpy}"/><axis xyz="0 0 1"/></joint>
  <joint name="f" type="prismatic"><parent link="l3"/><child link="finger"/><origin xyz="0.1 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.05" effort="10" velocity="1"/></joint>
</robot>"#,
        inertial("2", "0.2"),
        inertial("1.5", "0.15"),
        inertial("0.5", "0.05"),
        inertial("0.1", "0.01"),
    )
}

fn from_text(text: &str, opts: &Config) -> Robot {
    Robot::from_urdf("arm.urdf", text, opts).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn locking_a_joint_equals_fixing_it_at_that_value() {
    // j3 turns about z with origin rpy 0: locked at 0.3 it is the fixed joint with yaw 0.3,
    // the same exact rational point, so the models are canonically equal.
    let to_l3 = |lock: Vec<(String, String)>| {
        let mut conf = Config::new();
        conf.tip("l3");
        for (j, v) in lock {
            conf.lock(j, v);
        }
        conf
    };
    let locked = from_text(
        &arm("revolute", "0 0 0"),
        &to_l3(vec![("j3".into(), "0.3".into())]),
    );
    let fixed = from_text(&arm("fixed", "0 0 0.3"), &to_l3(Vec::new()));
    assert_eq!(locked.n(), 2, "a chain joint locked leaves the chain");
    assert_eq!(fixed.n(), 2);
    let (ml, mf) = (SymbolicModel::new(&locked), SymbolicModel::new(&fixed));
    assert!(ml.b == mf.b, "B of the locked arm equals the fixed one");
    assert!(ml.g == mf.g, "g of the locked arm equals the fixed one");
    assert!(ml.c == mf.c, "C of the locked arm equals the fixed one");
    // And the finger beyond the tip: locked at 0 by default, at 0.04 when asked, its mass
    // carried by l3 either way (the first moment moves by m·0.04 along x of l3's frame).
    let open = from_text(&arm("revolute", "0 0 0"), &{
        let mut conf = Config::new();
        conf.tip("l3");
        conf.lock("f", "0.04");

        conf
    });
    let shut = from_text(&arm("revolute", "0 0 0"), &{
        let mut conf = Config::new();
        conf.tip("l3");
        conf
    });
    let l3 = |r: &Robot| {
        (
            r.links()[2].mass().clone(),
            r.links()[2].first_moment().clone(),
        )
    };
    let ((mo, ho), (ms, hs)) = (l3(&open), l3(&shut));
    assert_eq!(mo, ms, "the finger's mass is carried in both");
    assert_eq!(
        mo,
        open.formula("0.6").unwrap(),
        "l3 and the finger: 0.5 + 0.1 kg"
    );
    assert_eq!(&ho[0] - &hs[0], open.formula("0.1*0.04").unwrap());
}

#[test]
fn gravity_can_be_replaced() {
    let text = arm("revolute", "0 0 0");
    let earth = from_text(&text, &Config::new());
    let moon = from_text(&text, &{
        let mut conf = Config::new();
        conf.gravity(Config::parse_gravity("[0, 0, -1.62]").unwrap());
        conf
    });
    let (me, mm) = (SymbolicModel::new(&earth), SymbolicModel::new(&moon));
    let ratio = earth.formula("1.62/9.81").unwrap();
    for (ge, gm) in me.g.iter().zip(&mm.g) {
        assert!(&(ge * &ratio) == gm, "g scales with |g0|");
    }
    assert!(me.b == mm.b);
}

#[test]
fn round_off_inertias_and_massless_links_are_warnings() {
    // iCub writes near-zero tensors as ±5e-20: clamped with a warning. A moving link
    // without <inertial> is massless, with a warning.
    let text = arm("revolute", "0 0 0")
        .replacen(
            "ixx=\"0.03\" ixy=\"0.001\"",
            "ixx=\"-5.42101e-20\" ixy=\"0\"",
            1,
        )
        .replacen("iyy=\"0.02\"", "iyy=\"-5.42101e-20\"", 1)
        .replacen("izz=\"0.025\"", "izz=\"0\"", 1);
    let text = text.replacen(
        &text[text.find("<link name=\"l2\">").unwrap()..text.find("<link name=\"l3\">").unwrap()],
        "<link name=\"l2\"/>\n  ",
        1,
    );
    let r = from_text(&text, &Config::new());
    assert_eq!(r.warnings().len(), 2, "{:#?}", r.warnings());
    assert!(r.warnings()[0].contains("arm.urdf:3:") && r.warnings()[0].contains("clamped"));
    assert!(r.warnings()[1].contains("link `l2`") && r.warnings()[1].contains("massless"));
    assert!(r.links()[1].mass().is_zero());
    // A tensor negative beyond round-off stays an error.
    let bad = arm("revolute", "0 0 0").replacen("ixy=\"0.001\"", "ixy=\"0.5\"", 1);
    let e = Robot::from_urdf("arm.urdf", &bad, &Config::new())
        .expect_err("an indefinite tensor is an error")
        .to_string();
    assert!(e.contains("not positive semi-definite"), "{e}");
}

#[test]
fn locks_and_roots_that_cannot_be_are_errors() {
    let text = arm("revolute", "0 0 0");
    let err = |opts: Config| {
        Robot::from_urdf("arm.urdf", &text, &opts)
            .expect_err("an error")
            .to_string()
    };
    let e = err({
        let mut conf = Config::new();
        conf.lock("j9", "0");

        conf
    });
    assert!(
        e.contains("has no joint `j9`") && e.contains("j1, j2, j3"),
        "{e}"
    );
    let e = err({
        let mut conf = Config::new();
        conf.lock("j1", "up");

        conf
    });
    assert!(e.contains("`up` is not a number"), "{e}");
    let e = err({
        let mut conf = Config::new();
        conf.root("l2");
        conf.tip("l1");
        conf
    });
    assert!(
        e.contains("tip link `l1` is not below the root link `l2`"),
        "{e}"
    );
    // A mimic joint on the chain whose leader is a coordinate: a coupling (j3 follows j2), so
    // three coordinates j1, j2 and the finger f (see
    // `mimic_coupling_on_the_chain_is_the_free_model_coupled` for its model).
    let mimic = text.replace(
        "<axis xyz=\"0 0 1\"/></joint>\n  <joint name=\"f\"",
        "<axis xyz=\"0 0 1\"/><mimic joint=\"j2\" multiplier=\"-1\"/></joint>\n  <joint name=\"f\"",
    );
    let r = from_text(&mimic, &Config::new());
    assert_eq!((r.n(), r.dof(), r.coupled().len()), (4, 3, 1));
    assert_eq!((r.coupled()[0].follower, r.coupled()[0].leader), (2, 1));
    // The same follower locked: loads, with j1, j2 and the finger f as coordinates.
    let r = from_text(&mimic, &{
        let mut conf = Config::new();
        conf.lock("j3", "0");

        conf
    });
    assert_eq!(r.n(), 3);
}

/// Issue 16 (2, 3, 10): URDF input that used to panic or load silently.
#[test]
fn hostile_urdf_is_an_error_at_the_element() {
    let err = |text: &str| {
        Robot::from_urdf("r.urdf", text, &Config::new())
            .err()
            .unwrap_or_else(|| panic!("must fail:\n{text}"))
            .to_string()
    };
    // A second root with a child panicked ("in a cycle").
    let e = err(
        r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#,
    );
    assert!(e.contains("more than one root link: `a` and `b`"), "{e}");
    // A cycle is still named as one.
    let e = err(
        r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/></joint>
<joint name="j2" type="revolute"><parent link="c"/><child link="c"/></joint></robot>"#,
    );
    assert!(e.contains("cycle"), "{e}");
    let text = arm("revolute", "0 0 0");
    // Numbers beyond f64 (YAML rejected 1e4000; URDF took 1e400).
    let e = err(&text.replace("xyz=\"0.4 0 0\"", "xyz=\"1e400 0 0\""));
    assert!(
        e.contains("r.urdf:") && e.contains("`1e400`") && e.contains("out of range"),
        "{e}"
    );
    // Two joints of one name.
    let e = err(&text.replace("joint name=\"j3\"", "joint name=\"j2\""));
    assert!(
        e.contains("duplicate joint `j2`") && e.contains("line 8"),
        "{e}"
    );
    // Negative damping or friction.
    for attr in ["damping", "friction"] {
        let e = err(&text.replace(
            "<axis xyz=\"0 1 0\"/></joint>",
            &format!("<axis xyz=\"0 1 0\"/><dynamics {attr}=\"-0.5\"/></joint>"),
        ));
        assert!(e.contains(&format!("negative `{attr}` -0.5")), "{e}");
    }
}

/// `print`'s size estimate (from B alone) errs long but not by much on published chains: at
/// least the printed size and at most 4 times it, whether from B's term count (the first
/// bound) or from B's entries formatted.
#[test]
fn print_size_estimate_bounds_the_output() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    for (file, tip) in [
        ("ur5_gripper.urdf", "tool0"),
        ("romeo_small.urdf", "r_sole"),
    ] {
        let o = {
            let mut conf = Config::new();
            conf.tip(tip);
            conf
        };
        let r = Robot::from_file(dir.join(file).to_str().expect("utf-8"), &o).expect("loads");
        let b = dyngen::model::inertia_matrix(&r);
        let parts = dyngen::print::Part::MODEL;
        let estimate = dyngen::print::size_estimate(&r, &b, parts);
        // The same from B's formatted entries.
        let formatted: usize = (0..b.len())
            .flat_map(|i| &b[i][i..])
            .map(|p| dyngen::print::format_poly(&r, p, dyngen::print::Format::Text).len())
            .sum::<usize>()
            // B, energy; c, C, τ; g, J, contact (friction prints nothing to speak of).
            * (20 + (13 + 21 + 15) * b.len() + 3)
            / 10;
        let model = SymbolicModel::with_inertia(&r, b);
        let printed = dyngen::print::render(&r, &model, parts, dyngen::print::Format::Text)
            .unwrap()
            .len();
        for e in [estimate, formatted] {
            assert!(
                e >= printed && e <= 4 * printed,
                "{file}: estimate {e} B for {printed} B printed"
            );
        }
    }
}

/// An arm with two coupled pairs on the chain: j3 (revolute) mimics j2 with multiplier −1
/// and offset 0.3; j5 (prismatic) mimics j4 with multiplier 0.5 and offset 0.01. Without
/// `mimic`, the same arm with all five joints free. j4 and j5 have viscous and Coulomb friction.
fn coupled_arm(mimic: bool, j3_multiplier: &str, j5_type: &str) -> String {
    let inertial = |m: &str, x: &str, r: &str| {
        format!("<inertial><origin xyz=\"{x} 0.01 -0.02\" rpy=\"{r} 0.1 0\"/><mass value=\"{m}\"/><inertia ixx=\"0.03\" ixy=\"0.001\" ixz=\"0.002\" iyy=\"0.02\" iyz=\"0\" izz=\"0.025\"/></inertial>")
    };
    let m3 = if mimic {
        format!("<mimic joint=\"j2\" multiplier=\"{j3_multiplier}\" offset=\"0.3\"/>")
    } else {
        String::new()
    };
    let m5 = if mimic {
        "<mimic joint=\"j4\" multiplier=\"0.5\" offset=\"0.01\"/>"
    } else {
        ""
    };
    format!(
        r#"<robot name="coupled">
  <link name="base"/>
  <link name="l1">{}</link>
  <link name="l2">{}</link>
  <link name="l3">{}</link>
  <link name="l4">{}</link>
  <link name="l5">{}</link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.1 0 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.25 0 0"/><axis xyz="0 1 0"/>{m3}</joint>
  <joint name="j4" type="prismatic"><parent link="l3"/><child link="l4"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><dynamics damping="0.5" friction="0.1"/></joint>
  <joint name="j5" type="{j5_type}"><parent link="l4"/><child link="l5"/><origin xyz="0.05 0 0" rpy="0 0 0.7"/><axis xyz="0 1 0"/>{m5}<dynamics damping="0.2" friction="0.05"/></joint>
</robot>"#,
        inertial("2", "0.2", "0.2"),
        inertial("1.5", "0.15", "0"),
        inertial("0.8", "0.1", "0.4"),
        inertial("0.4", "0.05", "0"),
        inertial("0.2", "0.02", "0.1"),
    )
}

/// A coordinate's limits are its leader's narrowed by its followers': j3 = −q2 + 0.3 within
/// [−1, 0.8] bounds q2 to [−0.5, 1.3], and j5 = 0.5 q4 + 0.01 within [0, 0.05] bounds q4 to
/// [−0.02, 0.08]; velocities |k q̇| ≤ v_f. Effort stays the leader's.
#[test]
fn coupled_coordinates_have_the_intersection_of_the_joint_limits() {
    let limit = |lo: f64, hi: f64, v: f64, e: f64| {
        format!("<limit lower=\"{lo}\" upper=\"{hi}\" velocity=\"{v}\" effort=\"{e}\"/>")
    };
    let text = coupled_arm(true, "-1", "prismatic")
        .replace(
            "<axis xyz=\"0 1 0\"/></joint>\n  <joint name=\"j3\"",
            &format!(
                "<axis xyz=\"0 1 0\"/>{}</joint>\n  <joint name=\"j3\"",
                limit(-2.0, 2.0, 3.0, 50.0)
            ),
        )
        .replace(
            "<mimic joint=\"j2\"",
            &format!("{}<mimic joint=\"j2\"", limit(-1.0, 0.8, 2.0, 10.0)),
        )
        .replace(
            "<axis xyz=\"1 0 0\"/><dynamics",
            &format!(
                "<axis xyz=\"1 0 0\"/>{}<dynamics",
                limit(-0.1, 0.1, 0.5, 80.0)
            ),
        )
        .replace(
            "<mimic joint=\"j4\"",
            &format!("{}<mimic joint=\"j4\"", limit(0.0, 0.05, 0.2, 5.0)),
        );
    let opts = {
        let mut conf = Config::new();
        conf.tip("l5");
        conf
    };
    let r = from_text(&text, &opts);
    assert_eq!(r.dof(), 3);
    let code = dyngen::codegen::generate(&r, &Default::default()).expect("generates");
    let row = |name: &str| -> Vec<f64> {
        let head = format!("pub const {name}: [f64; N] = [");
        let start = code.find(&head).expect(name) + head.len();
        let body = &code[start..];
        let body = &body[..body.find(']').expect("closing bracket")];
        body.split(',')
            .map(|x| match x.trim() {
                "f64::INFINITY" => f64::INFINITY,
                "f64::NEG_INFINITY" => f64::NEG_INFINITY,
                x => x.parse().unwrap_or_else(|_| panic!("{name}: {x}")),
            })
            .collect()
    };
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x == y || (x - y).abs() < 1e-12)
    };
    let inf = f64::INFINITY;
    for (name, want) in [
        ("Q_MIN", [-inf, -0.5, -0.02]),
        ("Q_MAX", [inf, 1.3, 0.08]),
        ("QD_MAX", [inf, 2.0, 0.4]),
        ("TAU_MAX", [inf, 50.0, 80.0]),
    ] {
        let got = row(name);
        assert!(close(&got, &want), "{name}: {got:?}, expected {want:?}");
    }
}

/// A mimic coupling on the chain is the model in which both joints are free (the independent
/// reference, on the arm without `<mimic>`) with the coupling imposed afterwards:
/// q = A q_r + c, τ_r = Aᵀ τ, B_r = Aᵀ B A, g_r = Aᵀ g, C_r q̇_r = Aᵀ C q̇, J_r = J A. Checked
/// through `eval` (the closed forms) and through every generated function.
#[test]
fn mimic_coupling_on_the_chain_is_the_free_model_coupled() {
    let opts = {
        let mut conf = Config::new();
        conf.tip("l5");
        conf
    };
    let r = from_text(&coupled_arm(true, "-1", "prismatic"), &opts);
    assert_eq!((r.n(), r.dof()), (5, 3), "j3 and j5 follow j2 and j4");
    // The reduced model's structure, exactly: B = Bᵀ and Ḃ − 2C skew-symmetric.
    let m = SymbolicModel::new(&r);
    let nm = m.n_matrix(&r);
    for i in 0..3 {
        for j in 0..3 {
            assert!(m.b[i][j] == m.b[j][i], "B is symmetric ({i}, {j})");
            assert!(
                (&nm[i][j] + &nm[j][i]).is_zero(),
                "Ḃ − 2C is skew ({i}, {j})"
            );
        }
    }
    let rf = UrdfRef::new(
        &coupled_arm(false, "-1", "prismatic"),
        None,
        "l5",
        &[],
        [0.0, 0.0, -9.81],
    )
    .expect("the free arm");
    // Rows of A (the coordinate and factor of each joint) and the offsets c.
    let a: [(usize, f64); 5] = [(0, 1.0), (1, 1.0), (1, -1.0), (2, 1.0), (2, 0.5)];
    let c = [0.0, 0.0, 0.3, 0.0, 0.01];
    let full = |x: &[f64], off: bool| -> Vec<f64> {
        (0..5)
            .map(|j| a[j].1 * x[a[j].0] + if off { c[j] } else { 0.0 })
            .collect()
    };
    let reduce = |v: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; 3];
        for j in 0..5 {
            out[a[j].0] += a[j].1 * v[j];
        }
        out
    };
    let ev = Evaluator::new(&r);
    let params = r.param_values(&[]).expect("values");
    let lw = dyngen::lower::lower(&r).expect("lowers");
    assert_eq!(lw.n, 3);
    let pi = lw.pi.eval(&lw, &Default::default());
    let pib = lw.pib.eval(&lw, &Default::default());
    let mut rng = rand::rngs::StdRng::seed_from_u64(23);
    let mut worst = 0.0f64;
    for _ in 0..5 {
        let s = random_state(&mut rng, 3);
        let (q, qd, qdd) = (full(&s.q, true), full(&s.qd, false), full(&s.qdd, false));
        let zero = vec![0.0; 5];
        let tau = reduce(&rf.rnea(&q, &qd, &qdd));
        let g_full = rf.gravity_torque(&q);
        let g = reduce(&g_full);
        let cqd_full: Vec<f64> = rf
            .rnea(&q, &qd, &zero)
            .iter()
            .zip(&g_full)
            .map(|(t, g)| t - g)
            .collect();
        let cqd = reduce(&cqd_full);
        let bf = rf.inertia(&q);
        let b: Vec<f64> = (0..3)
            .flat_map(|r| (0..3).map(move |s| (r, s)))
            .map(|(r, s)| {
                let mut x = 0.0;
                for i in 0..5 {
                    for j in 0..5 {
                        if a[i].0 == r && a[j].0 == s {
                            x += a[i].1 * bf[i][j] * a[j].1;
                        }
                    }
                }
                x
            })
            .collect();
        let jf = rf.jacobian(&q);
        let jac: Vec<f64> = (0..6)
            .flat_map(|row| {
                let jf = &jf;
                (0..3).map(move |s| {
                    (0..5)
                        .filter(|&j| a[j].0 == s)
                        .map(|j| jf[row][j] * a[j].1)
                        .sum::<f64>()
                })
            })
            .collect();
        let pose: Vec<f64> = rf.pose(&q).iter().flatten().copied().collect();
        // Friction of the free joints (the reference has none), coupled: Aᵀ f(A q̇).
        let sgn = dyngen_tests::sgn;
        let mut f_full = vec![0.0; 5];
        f_full[3] = 0.5 * qd[3] + 0.1 * sgn(qd[3]);
        f_full[4] = 0.2 * qd[4] + 0.05 * sgn(qd[4]);
        let friction = reduce(&f_full);
        let tau_f: Vec<f64> = tau.iter().zip(&friction).map(|(a, b)| a + b).collect();

        let e = ev.evaluate(&params, &s, false).expect("evaluates");
        let got_cqd: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| e.c[i][j] * s.qd[j]).sum())
            .collect();
        let ypi: Vec<f64> =
            e.y.iter()
                .map(|row| row.iter().zip(&e.pi).map(|(y, p)| y * p).sum())
                .collect();
        let ybpib: Vec<f64> =
            e.yb.iter()
                .map(|row| row.iter().zip(&e.pib).map(|(y, p)| y * p).sum())
                .collect();
        for (name, got, want) in [
            ("eval τ", e.tau.clone(), tau.clone()),
            (
                "eval τ with friction",
                ev.evaluate(&params, &s, true).expect("evaluates").tau,
                tau_f.clone(),
            ),
            ("eval B", flat(&e.b), b.clone()),
            ("eval g", e.g.clone(), g.clone()),
            ("eval C q̇", got_cqd, cqd.clone()),
            ("eval J", flat(&e.j), jac.clone()),
            ("eval pose", flat(&e.pose), pose.clone()),
            ("eval Y π", ypi, tau_f.clone()),
            ("eval Y_b π_b", ybpib, tau_f.clone()),
        ] {
            worst = worst.max(agree(&format!("coupled arm: {name}"), &got, &want));
        }

        let x = dyngen::ir::EvalInput {
            q: &s.q,
            qd: &s.qd,
            qdd: &s.qdd,
            tau: &tau_f,
            pi: &pi,
            params: &[],
        };
        let f = |name: &str| {
            lw.functions
                .iter()
                .find(|f| f.name() == name)
                .unwrap_or_else(|| panic!("no {name}"))
                .eval(&lw, &x)
        };
        let times = |y: &[f64], p: &[f64]| -> Vec<f64> {
            y.chunks(p.len())
                .map(|row| row.iter().zip(p).map(|(a, b)| a * b).sum())
                .collect()
        };
        let cq = f("coriolis");
        let gen_cqd: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| cq[i * 3 + j] * s.qd[j]).sum())
            .collect();
        for (name, got, want) in [
            ("inverse_dynamics", f("inverse_dynamics"), tau_f.clone()),
            ("friction", f("friction"), friction.clone()),
            ("inertia", f("inertia"), b.clone()),
            ("gravity", f("gravity"), g.clone()),
            ("coriolis q̇", gen_cqd, cqd.clone()),
            ("jacobian", f("jacobian"), jac.clone()),
            ("forward_kinematics", f("forward_kinematics"), pose.clone()),
            ("forward_dynamics", f("forward_dynamics"), s.qdd.clone()),
            ("regressor π", times(&f("regressor"), &pi), tau_f.clone()),
            (
                "base_regressor π_b",
                times(&f("base_regressor"), &pib),
                tau_f.clone(),
            ),
        ] {
            worst = worst.max(agree(
                &format!("coupled arm, generated: {name}"),
                &got,
                &want,
            ));
        }
    }
    eprintln!("coupled arm: worst relative error {worst:.1e}");
}

/// Couplings that would not stay polynomial in the leader's cos and sin are errors at the
/// `<mimic>` element, with the hint to lock the follower.
#[test]
fn unsupported_mimic_couplings_on_the_chain_are_errors() {
    let opts = {
        let mut conf = Config::new();
        conf.tip("l5");
        conf
    };
    for (text, want) in [
        (coupled_arm(true, "2", "prismatic"), "multiplier 2"),
        (
            coupled_arm(true, "-1", "revolute"),
            "revolute and a prismatic",
        ),
    ] {
        let e = Robot::from_urdf("arm.urdf", &text, &opts)
            .expect_err("unsupported coupling")
            .to_string();
        assert!(e.contains(want), "{e}");
        assert!(e.contains("arm.urdf:"), "{e}");
        assert!(
            e.contains("`Config::lock(\"j") && e.contains("\", \"VALUE\")`"),
            "{e}"
        );
        // The command line's reader is told its flag.
        let cli = {
            let mut conf = opts.clone();
            conf.face(dyngen::Face::Cli);
            conf
        };
        let e = Robot::from_urdf("arm.urdf", &text, &cli)
            .expect_err("unsupported coupling")
            .to_string();
        assert!(e.contains("`--lock j") && e.contains("=VALUE`"), "{e}");
    }
}

/// A one-joint arm written one element a line, so that positions are easy to read: line 5
/// the inertial's `<origin>`, 6 `<mass>`, 7 `<inertia>`, 11 `<parent>`, 12 `<child>`,
/// 13 the joint's `<origin>`, 14 `<axis>`, 15 `<limit>`, 16 `<dynamics>`.
const ONE_JOINT: &str = r#"<robot name="one">
  <link name="base"/>
  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <dynamics damping="0.1"/>
  </joint>
</robot>
"#;

/// `ONE_JOINT` with `add` inserted as the new line after line `after`.
fn one_joint_with(after: usize, add: &str) -> String {
    let mut lines: Vec<&str> = ONE_JOINT.lines().collect();
    lines.insert(after, add);
    lines.join("\n")
}

/// `ONE_JOINT` with line `line` replaced by `with`.
fn one_joint_replacing(line: usize, with: &str) -> String {
    let mut lines: Vec<&str> = ONE_JOINT.lines().collect();
    lines[line - 1] = with;
    lines.join("\n")
}

// Issue 28 item 8 (b): a second <parent>, <axis>, <mass>, … was ignored silently (the first
// kept) while a YAML duplicate is an error: each is an error at the second, naming the element
// and the first one's line.
#[test]
fn elements_urdf_allows_once_are_errors_when_repeated() {
    Robot::from_urdf("one.urdf", ONE_JOINT, &Config::new()).expect("the plain file loads");
    let cases: [(usize, &str, &str); 11] = [
        (
            11,
            r#"    <parent link="l1"/>"#,
            "12:5: joint `j1` has a second <parent>; the first is at line 11",
        ),
        (
            12,
            r#"    <child link="base"/>"#,
            "13:5: joint `j1` has a second <child>; the first is at line 12",
        ),
        (
            13,
            r#"    <origin xyz="0 0 1"/>"#,
            "14:5: joint `j1` has a second <origin>; the first is at line 13",
        ),
        (
            14,
            r#"    <axis xyz="1 0 0"/>"#,
            "15:5: joint `j1` has a second <axis>; the first is at line 14",
        ),
        (
            15,
            r#"    <limit lower="-2" upper="2"/>"#,
            "16:5: joint `j1` has a second <limit>; the first is at line 15",
        ),
        (
            16,
            r#"    <dynamics damping="0.2"/>"#,
            "17:5: joint `j1` has a second <dynamics>; the first is at line 16",
        ),
        (
            16,
            r#"    <mimic joint="j1"/><mimic joint="j1" multiplier="2"/>"#,
            "17:24: joint `j1` has a second <mimic>; the first is at line 17",
        ),
        (
            8,
            r#"    <inertial><mass value="2"/></inertial>"#,
            "9:5: link `l1` has a second <inertial>; the first is at line 4",
        ),
        (
            5,
            r#"      <origin xyz="0 0 0.2"/>"#,
            "6:7: the <inertial> of link `l1` has a second <origin>; the first is at line 5",
        ),
        (
            6,
            r#"      <mass value="2"/>"#,
            "7:7: the <inertial> of link `l1` has a second <mass>; the first is at line 6",
        ),
        (
            7,
            r#"      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>"#,
            "8:7: the <inertial> of link `l1` has a second <inertia>; the first is at line 7",
        ),
    ];
    for (after, add, want) in cases {
        let e = Robot::from_urdf("one.urdf", &one_joint_with(after, add), &Config::new())
            .expect_err("a repeated element")
            .to_string();
        assert!(
            e.contains(&format!("one.urdf:{want}")),
            "`{want}` not in: {e}"
        );
        assert!(e.contains("which one is meant is ambiguous"), "{e}");
    }
}

// Issue 28 item 8 (c): an attribute URDF does not define (`<origin quat=…>`, a typo such as
// `rpi`) was ignored silently: a warning naming the element, the attribute and its place, and
// `quat` on an origin an error (it would change the rotation).
#[test]
fn attributes_urdf_does_not_define_are_warnings_and_quat_an_error() {
    let warned: [(usize, &str, &str); 9] = [
        (14, r#"    <axis xyz="0 0 1" foo="1"/>"#, "one.urdf:14:23: unknown attribute `foo` of the <axis> of joint `j1` is ignored (URDF's <axis> takes `xyz`)"),
        (13, r#"    <origin xyz="0 0 0" rpi="0 0 1"/>"#, "one.urdf:13:25: unknown attribute `rpi` of the <origin> of joint `j1` is ignored (URDF's <origin> takes `xyz`, `rpy`)"),
        (6, r#"      <mass value="1" unit="kg"/>"#, "one.urdf:6:23: unknown attribute `unit` of the <mass> of the <inertial> of link `l1` is ignored (URDF's <mass> takes `value`)"),
        (7, r#"      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1" frame="com"/>"#, "one.urdf:7:70: unknown attribute `frame` of the <inertia> of the <inertial> of link `l1` is ignored (URDF's <inertia> takes `ixx`, `ixy`, `ixz`, `iyy`, `iyz`, `izz`)"),
        (15, r#"    <limit lower="-1" upper="1" effort="1" velocity="1" acceleration="3"/>"#, "one.urdf:15:57: unknown attribute `acceleration` of the <limit> of joint `j1` is ignored (URDF's <limit> takes `lower`, `upper`, `velocity`, `effort`)"),
        (16, r#"    <dynamics damping="0.1" stiction="0.2"/>"#, "one.urdf:16:29: unknown attribute `stiction` of the <dynamics> of joint `j1` is ignored (URDF's <dynamics> takes `damping`, `friction`)"),
        (11, r#"    <parent link="base" joint="j0"/>"#, "one.urdf:11:25: unknown attribute `joint` of the <parent> of joint `j1` is ignored (URDF's <parent> takes `link`)"),
        (12, r#"    <child link="l1" name="x"/>"#, "one.urdf:12:22: unknown attribute `name` of the <child> of joint `j1` is ignored (URDF's <child> takes `link`)"),
        (5, r#"      <origin xyz="0 0 0.1" rpy="0 0 0" scale="2"/>"#, "one.urdf:5:41: unknown attribute `scale` of the <origin> of the <inertial> of link `l1` is ignored (URDF's <origin> takes `xyz`, `rpy`)"),
    ];
    for (line, with, want) in warned {
        let r = Robot::from_urdf("one.urdf", &one_joint_replacing(line, with), &Config::new())
            .unwrap_or_else(|e| panic!("{with}: {e}"));
        assert_eq!(r.warnings(), [want.to_owned()], "{with}");
    }
    // Namespaced attributes are extensions by construction; elements the reader ignores
    // (<visual>, <gazebo>) are not looked into.
    let text = one_joint_replacing(
        14,
        r#"    <axis xmlns:x="urn:x" xyz="0 0 1" x:spring="2"/>"#,
    )
    .replacen(
        "</link>",
        r#"<visual><origin quat="1 0 0 0" foo="1"/></visual></link>
  <gazebo reference="l1"><origin quat="1 0 0 0"/></gazebo>"#,
        1,
    );
    let r = Robot::from_urdf("one.urdf", &text, &Config::new()).expect("loads");
    assert!(r.warnings().is_empty(), "{:?}", r.warnings());
    // `quat` changes the rotation: an error, on a joint's origin or an inertial's.
    for (line, with, want) in [
        (13, r#"    <origin xyz="0 0 0" quat="0 0 0.7071068 0.7071068"/>"#, "one.urdf:13:25: the <origin> of joint `j1` has a `quat` attribute: URDF origins take `rpy`"),
        (5, r#"      <origin xyz="0 0 0.1" quat="1 0 0 0"/>"#, "one.urdf:5:29: the <origin> of the <inertial> of link `l1` has a `quat` attribute: URDF origins take `rpy`"),
    ] {
        let e = Robot::from_urdf("one.urdf", &one_joint_replacing(line, with), &Config::new())
            .expect_err("quat")
            .to_string();
        assert!(e.contains(want), "`{want}` not in: {e}");
        assert!(e.contains("rpy=\"roll pitch yaw\""), "{e}");
    }
}

// Issue 28 item 8 (a): `lock j1=5` on a joint with limits [-1, 1] was accepted without a word:
// a lock outside the joint's limits is a warning naming the joint, the value and the limits.
#[test]
fn locks_outside_the_limits_are_warnings() {
    let text = arm("revolute", "0 0 0");
    let with_lock = |text: &str, j: &str, v: &str| {
        let mut conf = Config::new();
        conf.tip("l3");
        conf.lock(j, v);
        from_text(text, &conf)
    };
    let r = with_lock(&text, "f", "0.1");
    assert_eq!(
        r.warnings(),
        ["`Config::lock(\"f\", \"0.1\")` holds joint `f` at 0.1, outside the limits [0, 0.05] of its <limit> (arm.urdf:10); it is held there all the same".to_owned()]
    );
    let r = with_lock(&text, "f", "-1e-3");
    assert!(
        r.warnings()[0].contains("at -1e-3, outside the limits [0, 0.05]"),
        "{:?}",
        r.warnings()
    );
    // Within the limits, at a bound, or on a joint without limits: nothing to say.
    for (j, v) in [("f", "0.04"), ("f", "0"), ("f", "0.05"), ("j3", "5")] {
        assert!(with_lock(&text, j, v).warnings().is_empty(), "{j}={v}");
    }
    // A bound alone, and a value written with π, compared as a number.
    let limited = text.replacen(
        r#"<axis xyz="0 1 0"/>"#,
        r#"<axis xyz="0 1 0"/><limit upper="1.5" effort="1" velocity="1"/>"#,
        1,
    );
    let r = with_lock(&limited, "j2", "pi/2");
    assert_eq!(
        r.warnings(),
        ["`Config::lock(\"j2\", \"pi/2\")` holds joint `j2` at pi/2, outside the upper limit 1.5 of its <limit> (arm.urdf:8); it is held there all the same".to_owned()]
    );
    assert!(with_lock(&limited, "j2", "pi/4").warnings().is_empty());
    // A continuous joint's limits are not read.
    let continuous = limited.replacen(
        r#"name="j2" type="revolute""#,
        r#"name="j2" type="continuous""#,
        1,
    );
    assert!(with_lock(&continuous, "j2", "pi").warnings().is_empty());
}
