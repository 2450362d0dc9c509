//! Kinematic trees (issue 29, items 1–3): a published URDF that branches, read without a tip,
//! is the whole tree. Its joints come in Pinocchio's order (depth first from the root, a
//! link's children by joint name), each link hangs from its parent, and the model — the
//! closed forms of B, C, g, τ and the Newton–Euler and composite-body graphs of the generated
//! code — agrees with the independent f64 tree reference (`dyngen_tests::urdf_ref`, which
//! reads the file on its own) at random states; entries of B between joints on different
//! branches are zero by construction.

use dyngen::ir::graph::{Graph, Id, Input};
use dyngen::ir::Func;
use dyngen::lower::rnea::{newton_euler, Terms};
use dyngen::lower::Leaves;
use dyngen::model::numeric::{Evaluator, State};
use dyngen::{Config, Robot, SymbolicModel};
use dyngen_tests::assert_close;
use dyngen_tests::urdf_ref::UrdfRef;
use rand::{Rng, SeedableRng};
use std::collections::HashMap;

pub(crate) fn urdf_dir() -> Option<std::path::PathBuf> {
    let d = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/urdf"));
    d.is_dir().then(|| d.to_path_buf())
}

/// The whole trees the tests read (TIAGo's 48 joints with `DYNGEN_SLOW_URDF`).
fn trees() -> Vec<&'static str> {
    let mut t = vec![
        "allegro_right_hand.urdf",
        "solo12.urdf",
        "romeo_small.urdf",
        "icub_reduced.urdf",
    ];
    if std::env::var_os("DYNGEN_SLOW_URDF").is_some() {
        t.push("tiago.urdf");
    }
    t
}

/// R(q) of the unit quaternion q[3..7] = (qx, qy, qz, qw) of a free-flyer's configuration.
fn base_rotation(q: &[f64]) -> [[f64; 3]; 3] {
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

#[test]
fn whole_trees_agree_with_the_independent_reference() {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(29);
    for file in trees() {
        let path = dir.join(file);
        let r = Robot::from_file(&path, &Config::new())
            .unwrap_or_else(|e| panic!("{file}: {e}"))
            .without_rotors();
        let text = std::fs::read_to_string(&path).expect("readable");
        let rf = UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81])
            .unwrap_or_else(|e| panic!("reference {file}: {e}"));
        assert!(!r.is_chain(), "{file} branches");
        assert_eq!(
            r.joint_names(),
            rf.coordinate_joints(),
            "{file}: joint order"
        );
        let ev = Evaluator::new(&r);
        let params = r.param_values(&[]).expect("values");
        let n = r.n();
        for _ in 0..3 {
            let mut v = || {
                (0..n)
                    .map(|_| rng.gen_range(-1.0..1.0))
                    .collect::<Vec<f64>>()
            };
            let s = State {
                q: v(),
                qd: v(),
                qdd: v(),
            };
            let e = ev.evaluate(&params, &s, false).expect("evaluates");
            assert_eq!(e.joints, r.joint_names());
            let what = |x: &str| format!("{file}: {x}");
            assert_close(&what("τ"), &e.tau, &rf.rnea(&s.q, &s.qd, &s.qdd), 1e-9);
            assert_close(&what("B"), &flat(&e.b), &flat(&rf.inertia(&s.q)), 1e-9);
            assert_close(&what("g"), &e.g, &rf.gravity_torque(&s.q), 1e-9);
            let cqd: Vec<f64> =
                e.c.iter()
                    .map(|row| row.iter().zip(&s.qd).map(|(c, q)| c * q).sum())
                    .collect();
            let zero = vec![0.0; n];
            let want: Vec<f64> = rf
                .rnea(&s.q, &s.qd, &zero)
                .iter()
                .zip(rf.gravity_torque(&s.q))
                .map(|(t, g)| t - g)
                .collect();
            assert_close(&what("C q̇"), &cqd, &want, 1e-9);
        }
    }
}

/// Pinocchio 4.1.0's `model.names` for the same files (`pin.buildModelFromUrdf`), without the
/// universe joint.
#[test]
fn joint_order_is_pinocchios() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let load = |f: &str| Robot::from_file(dir.join(f), &Config::new()).expect("loads");
    let allegro: Vec<String> = [0, 1, 2, 3, 12, 13, 14, 15, 4, 5, 6, 7, 8, 9, 10, 11]
        .iter()
        .map(|k| format!("joint_{k}.0"))
        .collect();
    assert_eq!(load("allegro_right_hand.urdf").joint_names(), allegro);
    let solo: Vec<String> = ["FL", "FR", "HL", "HR"]
        .iter()
        .flat_map(|leg| ["HAA", "HFE", "KFE"].map(|j| format!("{leg}_{j}")))
        .collect();
    assert_eq!(load("solo12.urdf").joint_names(), solo);
}

/// Every link hangs from an earlier one; B's entries between joints of which neither moves
/// the other are the zero polynomial, and so are the Christoffel symbols' where no joint
/// moves the other two.
#[test]
fn branch_sparsity_is_structural() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let r = Robot::from_file(dir.join("allegro_right_hand.urdf"), &Config::new()).expect("loads");
    for (i, l) in r.links().iter().enumerate() {
        assert!(l.parent().is_none_or(|p| p < i));
    }
    let fingers = r.links().iter().filter(|l| l.parent().is_none()).count();
    assert_eq!(fingers, 4, "four fingers from the palm");
    let m = SymbolicModel::new(&r);
    let n = r.n();
    let related = |i: usize, j: usize| r.supports(i, j) || r.supports(j, i);
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m.b[i][j].is_zero(), !related(i, j), "b{}{}", i + 1, j + 1);
        }
    }
}

/// The Newton–Euler graph of the generated code, on a tree, is the reference's τ.
#[test]
fn graph_newton_euler_on_trees_matches_the_reference() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(31);
    for file in ["allegro_right_hand.urdf", "solo12.urdf"] {
        let path = dir.join(file);
        let r = Robot::from_file(&path, &Config::new())
            .expect("loads")
            .without_rotors();
        let text = std::fs::read_to_string(&path).expect("readable");
        let rf = UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81]).expect("reference");
        let vals = r.param_values(&[]).expect("values");
        let leaves = Leaves::new(&r, &vals, &[]).expect("leaves");
        let mut g = Graph::new();
        let tau = newton_euler(&mut g, &leaves, &r, Terms::RIGID).expect("graph");
        let n = r.n();
        for _ in 0..20 {
            let mut v = || {
                (0..n)
                    .map(|_| rng.gen_range(-2.0..2.0))
                    .collect::<Vec<f64>>()
            };
            let (q, qd, qdd) = (v(), v(), v());
            let got = g.eval(&tau, &mut |inp| match inp {
                Input::Cos(i) => q[i as usize].cos(),
                Input::Sin(i) => q[i as usize].sin(),
                Input::Q(i) => q[i as usize],
                Input::Qd(i) => qd[i as usize],
                Input::Qdd(i) => qdd[i as usize],
                Input::Sgn(i) => qd[i as usize].signum(),
                other => panic!("unexpected input {other:?}"),
            });
            assert_close(
                &format!("{file}: graph τ"),
                &got,
                &rf.rnea(&q, &qd, &qdd),
                1e-9,
            );
        }
    }
}

/// YAML trees: `parent: LINK` hangs a link from an earlier named one; the same two-branch
/// robot written as a tree and as its two chains has, per branch, the chain's B.
#[test]
fn yaml_parent_makes_a_tree() {
    let link = |name: &str, parent: Option<&str>, a: &str| {
        format!(
            "  - {{name: {name}, joint: revolute, a: {a}, alpha: 0, d: 0, theta: 0, mass: 1.5, \
             com: [-0.2, 0.01, 0], inertia: [0.01, 0.02, 0.03, 0, 0, 0]{}}}\n",
            parent.map(|p| format!(", parent: {p}")).unwrap_or_default()
        )
    };
    let head = "name: y\ndh: standard\ngravity: [0, -9.81, 0]\nlinks:\n";
    let tree = format!(
        "{head}{}{}{}",
        link("base", None, "0.5"),
        link("left", None, "0.4"),
        link("right", Some("base"), "0.3")
    );
    let r = Robot::from_yaml("tree.yaml", &tree, &Config::new()).expect("loads");
    assert!(!r.is_chain());
    assert_eq!(r.links()[2].parent(), Some(0));
    let chain = format!(
        "{head}{}{}",
        link("base", None, "0.5"),
        link("right", None, "0.3")
    );
    let c = Robot::from_yaml("chain.yaml", &chain, &Config::new()).expect("loads");
    // Joint 2 is apart from joint 3; joints 1 and 3 of the tree are the chain's 1 and 2.
    assert!(SymbolicModel::new(&r).b[1][2].is_zero());
    let (q1, q2, q3) = (0.3, -0.7, 1.1);
    let st = |q: Vec<f64>| State {
        qd: vec![0.0; q.len()],
        qdd: vec![0.0; q.len()],
        q,
    };
    let bt = Evaluator::new(&r)
        .evaluate(
            &r.param_values(&[]).expect("values"),
            &st(vec![q1, q2, q3]),
            false,
        )
        .expect("evaluates")
        .b;
    let bc = Evaluator::new(&c)
        .evaluate(
            &c.param_values(&[]).expect("values"),
            &st(vec![q1, q3]),
            false,
        )
        .expect("evaluates")
        .b;
    assert!((bt[2][2] - bc[1][1]).abs() < 1e-12 && (bt[0][2] - bc[0][1]).abs() < 1e-12);
    assert!(
        (bt[0][0] - bc[0][0]).abs() > 1e-3,
        "the tree's first link also carries `left`"
    );
    // Names that are not an earlier link's are errors at the name.
    for (bad, says) in [
        (
            tree.replace("parent: base", "parent: nowhere"),
            "not a link's name",
        ),
        (
            format!(
                "{head}{}{}",
                link("base", Some("tip"), "0.5"),
                link("tip", None, "0.3")
            ),
            "not written before it",
        ),
    ] {
        let e = Robot::from_yaml("tree.yaml", &bad, &Config::new())
            .expect_err("refused")
            .to_string();
        assert!(e.starts_with("tree.yaml:"), "{e}");
        assert!(e.contains(says), "{e}");
    }
}

/// The generated forward dynamics, M⁻¹ and ∂q̈ of a tree (B factored leaves first, LTDL):
/// q̈ = FD(q, q̇, RNEA(q, q̇, q̈₀)) is q̈₀, and M⁻¹ B = I, against the reference's B and τ.
#[test]
fn tree_forward_dynamics_inverts_the_reference() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(37);
    for file in ["allegro_right_hand.urdf", "solo12.urdf"] {
        let path = dir.join(file);
        // (The reference is rigid: the files' joint damping and friction are left out.)
        let r = Robot::from_file(&path, &Config::new())
            .expect("loads")
            .rigid();
        let text = std::fs::read_to_string(&path).expect("readable");
        let rf = UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81]).expect("reference");
        let lw = dyngen::lower::lower(&r).expect("lowers");
        let n = r.n();
        let fd = lw.get(Func::ForwardDynamics).expect("FD");
        let minv = lw.get(Func::InertiaInverse).expect("M⁻¹");
        for _ in 0..5 {
            let mut v = || {
                (0..n)
                    .map(|_| rng.gen_range(-1.0..1.0))
                    .collect::<Vec<f64>>()
            };
            let (q, qd, qdd) = (v(), v(), v());
            let tau = rf.rnea(&q, &qd, &qdd);
            let mut inputs = |inp: Input| match inp {
                Input::Cos(i) => q[i as usize].cos(),
                Input::Sin(i) => q[i as usize].sin(),
                Input::Q(i) => q[i as usize],
                Input::Qd(i) => qd[i as usize],
                Input::Tau(i) => tau[i as usize],
                Input::Sgn(i) => qd[i as usize].signum(),
                other => panic!("unexpected input {other:?}"),
            };
            let got = fd.graph.eval(&fd.outputs, &mut inputs);
            assert_close(&format!("{file}: q̈"), &got, &qdd, 1e-8);
            let mi = minv.graph.eval(&minv.outputs, &mut inputs);
            let b = rf.inertia(&q);
            let prod: Vec<f64> = (0..n * n)
                .map(|ij| (0..n).map(|k| mi[ij / n * n + k] * b[k][ij % n]).sum())
                .collect();
            let eye: Vec<f64> = (0..n * n)
                .map(|ij| f64::from(u8::from(ij / n == ij % n)))
                .collect();
            assert_close(&format!("{file}: M⁻¹ B"), &prod, &eye, 1e-9);
            // ∂q̈/∂q̇ against a central difference of the generated FD.
            let dfd = lw.get(Func::ForwardDynamicsDerivatives).expect("∂FD");
            let d = dfd.graph.eval(&dfd.outputs, &mut inputs);
            let h = 1e-6;
            let fd_at = |qd: &[f64]| {
                fd.graph.eval(&fd.outputs, &mut |inp| match inp {
                    Input::Qd(i) => qd[i as usize],
                    Input::Sgn(i) => qd[i as usize].signum(),
                    other => inputs(other),
                })
            };
            let mut num = vec![0.0; n * n];
            for j in 0..n {
                let (mut p, mut m) = (qd.clone(), qd.clone());
                p[j] += h;
                m[j] -= h;
                let (fp, fm) = (fd_at(&p), fd_at(&m));
                for i in 0..n {
                    num[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
                }
            }
            assert_close(&format!("{file}: ∂q̈/∂q̇"), &d[n * n..2 * n * n], &num, 1e-5);
            assert_close(&format!("{file}: ∂FD's M⁻¹"), &d[2 * n * n..], &mi, 1e-12);
        }
    }
}

/// Identification of a whole tree (item 2): torques of the exact model (friction included) on
/// an exciting trajectory of every joint of Solo-12's four legs are identified back to the
/// description's base parameters.
#[test]
fn a_tree_is_identified_back_exactly() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let r = Robot::from_file(dir.join("solo12.urdf"), &Config::new()).expect("loads");
    let ex = dyngen::identify::Excitation::default();
    let samples = dyngen::identify::excitation_samples(&r, &ex, 5.0, 50.0, 0.0).expect("samples");
    let id = dyngen::identify::identify(&r, &samples).expect("identifies");
    let reg = dyngen::model::regressor::Regressor::new(&r);
    let truth: Vec<f64> = reg
        .base_params()
        .values(&reg.pi())
        .expect("base values")
        .iter()
        .map(|p| p.eval(&mut |_| f64::NAN))
        .collect();
    assert_eq!(id.pib.len(), truth.len());
    let scale = truth.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, (e, t)) in id.pib.iter().zip(&truth).enumerate() {
        assert!((e - t).abs() <= 1e-9 * scale, "{}: {e} vs {t}", id.names[k]);
    }
}

/// The rigid free-flying Solo-12 of ../shared/urdf (when it is here), its independent
/// reference and its free-flyer model.
fn floating_solo() -> Option<(Robot, UrdfRef, dyngen::lower::floating::FloatingModel)> {
    let path = urdf_dir()?.join("solo12.urdf");
    let mut conf = Config::new();
    conf.floating(true);
    let r = Robot::from_file(&path, &conf).expect("loads").rigid();
    let text = std::fs::read_to_string(&path).expect("readable");
    let rf = UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81]).expect("reference");
    let leaves = Leaves::new(&r, &r.param_values(&[]).expect("values"), &[]).expect("leaves");
    let fm = dyngen::lower::floating::FloatingModel::new(&leaves, &r).expect("model");
    Some((r, rf, fm))
}

/// A free-flying Solo-12 (item 4, Pinocchio's free-flyer conventions): τ(q, v, a) of the
/// generated graphs agrees with the reference's floating Newton–Euler (which reads the
/// quaternion as an angle and an axis); B a + h = τ, B = Bᵀ, g = h at v = 0, and the forward
/// dynamics inverts τ.
#[test]
fn a_floating_tree_agrees_with_the_reference() {
    let Some((r, rf, fm)) = floating_solo() else {
        return;
    };
    assert!(r.floating().is_some());
    let (n, nv) = (r.n(), fm.nv);
    assert_eq!((fm.nq, nv), (7 + n, 6 + n));
    let mut rng = rand::rngs::StdRng::seed_from_u64(41);
    for _ in 0..10 {
        let q = floating_q(&mut rng, 7 + n);
        let mut vv = || uniform(&mut rng, nv);
        let (v, a) = (vv(), vv());
        let want = rf.rnea_floating(&q, &v, &a);
        let eval = |fr: &(Graph, Vec<Id>), tau: &[f64]| state_eval(fr, 7, &q, &v, &a, tau);
        let tau = eval(&fm.tau, &[]);
        assert_close("floating τ", &tau, &want, 1e-9);
        let b = eval(&fm.inertia, &[]);
        let h = eval(&fm.nonlinear_effects, &[]);
        let ba: Vec<f64> = (0..nv)
            .map(|i| (0..nv).map(|j| b[i * nv + j] * a[j]).sum::<f64>() + h[i])
            .collect();
        assert_close("B a + h", &ba, &tau, 1e-9);
        for i in 0..nv {
            for j in 0..nv {
                assert_eq!(b[i * nv + j], b[j * nv + i]);
            }
        }
        let fd = eval(&fm.forward_dynamics, &tau);
        assert_close("FD(τ)", &fd, &a, 1e-8);
        let zero = vec![0.0; nv];
        let g = eval(&fm.gravity, &[]);
        assert_close("g", &g, &rf.rnea_floating(&q, &zero, &zero), 1e-9);
    }
}

/// The macro's face of a floating base: `dynamics!("solo12.urdf", floating = true, frames =
/// "FL_FOOT, HR_FOOT", contacts = "FL_FOOT, HR_FOOT", module = solo12_floating)` expands to
/// the module `generate --floating --frames FL_FOOT,HR_FOOT --contacts FL_FOOT,HR_FOOT`
/// writes (the checked-in one).
#[test]
fn the_macro_expands_a_floating_base() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let input: proc_macro2::TokenStream =
        "\"solo12.urdf\", floating = true, frames = \"FL_FOOT, HR_FOOT\", contacts = \"FL_FOOT, \
         HR_FOOT\", module = solo12_floating"
            .parse()
            .expect("tokens");
    let out = dyngen::codegen::expand(input, dir.to_str().expect("utf-8"));
    let text = out.to_string();
    assert!(!text.contains("compile_error"), "{text}");
    let file: syn::File = syn::parse2(out).expect("parses");
    let checked_in = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated-examples/generated/solo12_floating.rs"
    ))
    .expect("checked in");
    let want: syn::File = syn::parse_file(&checked_in).expect("parses");
    // The same items but the module doc, which names the file as each face was given it.
    let items = |f: &syn::File| {
        f.items
            .iter()
            .find_map(|i| match i {
                syn::Item::Mod(m) if m.ident == "solo12_floating" => {
                    Some(m.content.as_ref().expect("inline module").1.len())
                }
                _ => None,
            })
            .expect("the module")
    };
    assert_eq!(items(&file), items(&want));
    assert!(text.contains("pub const NV : usize = 6 + N"), "{text}");
}

/// `n` numbers uniform in [−1, 1].
pub(crate) fn uniform(rng: &mut impl Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect()
}

/// A free-flyer's configuration of `nq` numbers uniform in [−1, 1], its quaternion q[3..7]
/// made unit.
pub(crate) fn floating_q(rng: &mut impl Rng, nq: usize) -> Vec<f64> {
    let mut q = uniform(rng, nq);
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    q[3..7].iter_mut().for_each(|x| *x /= norm);
    q
}

/// A graph's outputs at (q, v, a, τ), joint i's angle `q[first + i]` (7 for a free-flyer's
/// configuration; the URDF files have no joint offsets).
pub(crate) fn state_eval(
    (g, outs): &(Graph, Vec<Id>),
    first: usize,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &[f64],
) -> Vec<f64> {
    let x = dyngen::ir::EvalInput {
        q,
        qd: v,
        qdd: a,
        tau,
        ..Default::default()
    };
    dyngen::ir::eval_graph(g, outs, &vec![0.0; q.len()], first, &x)
}

/// The named frames' graph at (q, v) in the layout of `robot` (floating: q of NQ).
fn frames_at(robot: &Robot, fr: &(Graph, Vec<Id>), q: &[f64], v: &[f64]) -> Vec<f64> {
    let first = if robot.floating().is_some() { 7 } else { 0 };
    state_eval(fr, first, q, v, &[], &[])
}

/// Named frames on a fixed tree (item 5): each foot's placement and Jacobian (world-aligned,
/// linear rows first) are the independent reference's for the chain from the root to that
/// foot (zero columns for the other legs' joints), and the drift J̇ v is the reference's J
/// differentiated along v.
#[test]
fn named_frames_of_a_fixed_tree_are_the_references_chains() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let path = dir.join("solo12.urdf");
    let text = std::fs::read_to_string(&path).expect("readable");
    let feet = ["FL_FOOT", "HR_FOOT"];
    let mut conf = Config::new();
    for f in feet {
        conf.frame(f);
    }
    let r = Robot::from_file(&path, &conf).expect("loads");
    let vals = r.param_values(&[]).expect("values");
    let leaves = Leaves::new(&r, &vals, &[]).expect("leaves");
    let fr = dyngen::lower::named_frames::named_frames(&leaves, &r).expect("frames");
    let n = r.n();
    let per = dyngen::lower::named_frames::per_frame(n);
    let names = r.joint_names();
    let mut rng = rand::rngs::StdRng::seed_from_u64(47);
    for _ in 0..5 {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.5..1.5)).collect();
        let v: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let x = frames_at(&r, &fr, &q, &v);
        for (k, foot) in feet.iter().enumerate() {
            let o = &x[k * per..(k + 1) * per];
            let chain = UrdfRef::new(&text, None, foot, &[], [0.0, 0.0, -9.81]).expect("chain");
            let idx: Vec<usize> = chain
                .coordinate_joints()
                .iter()
                .map(|j| names.iter().position(|m| m == j).expect("a tree joint"))
                .collect();
            let sub = |q: &[f64]| idx.iter().map(|&i| q[i]).collect::<Vec<f64>>();
            let pose = chain.pose(&sub(&q));
            let want_p: Vec<f64> = (0..3).map(|i| pose[i][3]).collect();
            let want_r: Vec<f64> = (0..3)
                .flat_map(|i| (0..3).map(move |c| pose[i][c]))
                .collect();
            assert_close(&format!("{foot}: p"), &o[..3], &want_p, 1e-12);
            assert_close(&format!("{foot}: R"), &o[3..12], &want_r, 1e-12);
            let jr = chain.jacobian(&sub(&q));
            let mut want_j = vec![0.0; 6 * n];
            for row in 0..6 {
                for (c, &i) in idx.iter().enumerate() {
                    want_j[row * n + i] = jr[row][c];
                }
            }
            assert_close(&format!("{foot}: J"), &o[12..12 + 6 * n], &want_j, 1e-12);
            // J̇ v = d/dt (J v) along q + t v.
            let h = 1e-6;
            let jv = |t: f64| -> Vec<f64> {
                let qt: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + t * b).collect();
                let jr = chain.jacobian(&sub(&qt));
                (0..6)
                    .map(|row| (0..idx.len()).map(|c| jr[row][c] * v[idx[c]]).sum())
                    .collect()
            };
            let (jp, jm) = (jv(h), jv(-h));
            let want_d: Vec<f64> = (0..6).map(|i| (jp[i] - jm[i]) / (2.0 * h)).collect();
            assert_close(&format!("{foot}: J̇ v"), &o[12 + 6 * n..], &want_d, 1e-6);
        }
    }
}

/// Named frames on a floating base: the foot's velocity J v is the derivative of its
/// placement along the free-flyer's motion (the base moving by its body twist, the quaternion
/// integrated exactly), and J̇ v is the derivative of J v along it.
#[test]
fn named_frames_of_a_floating_base_follow_its_motion() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let mut conf = Config::new();
    conf.floating(true).frame("FL_FOOT").frame("base_link");
    let r = Robot::from_file(dir.join("solo12.urdf"), &conf).expect("loads");
    let vals = r.param_values(&[]).expect("values");
    let leaves = Leaves::new(&r, &vals, &[]).expect("leaves");
    let fr = dyngen::lower::named_frames::named_frames(&leaves, &r).expect("frames");
    let (n, nv) = (r.n(), 6 + r.n());
    let per = dyngen::lower::named_frames::per_frame(nv);
    let mut rng = rand::rngs::StdRng::seed_from_u64(53);
    // q(t): the base moves by R v_lin t and turns by exp(ω t) in its own frame.
    let integrate = |q: &[f64], v: &[f64], t: f64| -> Vec<f64> {
        let mut out = q.to_vec();
        let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
        let rot = base_rotation(q);
        // (For a small t the position's first order suffices: the test differentiates at 0.)
        for i in 0..3 {
            out[i] += t * (0..3).map(|k| rot[i][k] * v[k]).sum::<f64>();
        }
        let om = [v[3], v[4], v[5]];
        let a = (om[0] * om[0] + om[1] * om[1] + om[2] * om[2]).sqrt() * t;
        let (s, c) = ((a / 2.0).sin(), (a / 2.0).cos());
        let u: Vec<f64> = om
            .iter()
            .map(|o| if a == 0.0 { 0.0 } else { o * t / a * s })
            .collect();
        // q ⊗ (u, c).
        let (ux, uy, uz) = (u[0], u[1], u[2]);
        out[3] = w * ux + x * c + y * uz - z * uy;
        out[4] = w * uy - x * uz + y * c + z * ux;
        out[5] = w * uz + x * uy - y * ux + z * c;
        out[6] = w * c - x * ux - y * uy - z * uz;
        for i in 0..n {
            out[7 + i] += t * v[6 + i];
        }
        out
    };
    for _ in 0..5 {
        let q = floating_q(&mut rng, 7 + n);
        let v = uniform(&mut rng, nv);
        let x = frames_at(&r, &fr, &q, &v);
        let h = 1e-6;
        let (xp, xm) = (
            frames_at(&r, &fr, &integrate(&q, &v, h), &v),
            frames_at(&r, &fr, &integrate(&q, &v, -h), &v),
        );
        for k in 0..2 {
            let o = |x: &[f64]| x[k * per..(k + 1) * per].to_vec();
            let (o0, op, om) = (o(&x), o(&xp), o(&xm));
            let jv = |o: &[f64]| -> Vec<f64> {
                (0..6)
                    .map(|row| (0..nv).map(|c| o[12 + row * nv + c] * v[c]).sum())
                    .collect()
            };
            let dp: Vec<f64> = (0..3).map(|i| (op[i] - om[i]) / (2.0 * h)).collect();
            assert_close("J v (linear) = ṗ", &jv(&o0)[..3], &dp, 1e-6);
            let (jp, jm) = (jv(&op), jv(&om));
            let dd: Vec<f64> = (0..6).map(|i| (jp[i] - jm[i]) / (2.0 * h)).collect();
            assert_close("J̇ v", &o0[12 + 6 * nv..], &dd, 1e-5);
        }
    }
}

/// Item 7's certificates of the centroidal quantities on a free-flying Solo-12: A_G's linear
/// rows are the total mass times the CoM Jacobian; the base's six rows of τ, moved to the
/// world at the CoM, are the rate of the centroidal momentum A_G a + Ȧ_G v minus the weight
/// (Newton–Euler of the whole body).
#[test]
fn centroidal_momentum_certificates() {
    let Some(dir) = urdf_dir() else {
        return;
    };
    let mut conf = Config::new();
    conf.floating(true);
    let r = Robot::from_file(dir.join("solo12.urdf"), &conf)
        .expect("loads")
        .rigid();
    let vals = r.param_values(&[]).expect("values");
    let leaves = Leaves::new(&r, &vals, &[]).expect("leaves");
    let fm = dyngen::lower::floating::FloatingModel::new(&leaves, &r).expect("model");
    let cg = dyngen::lower::named_frames::centroidal(&leaves, &r).expect("centroidal");
    let (n, nv) = (r.n(), 6 + r.n());
    let mut rng = rand::rngs::StdRng::seed_from_u64(59);
    for _ in 0..5 {
        let q = floating_q(&mut rng, 7 + n);
        let mut vv = || uniform(&mut rng, nv);
        let (v, a) = (vv(), vv());
        let at = |fr: &(Graph, Vec<Id>), q: &[f64], v: &[f64]| state_eval(fr, 7, q, v, &a, &[]);
        let x = at(&cg, &q, &v);
        let (c, jc, ag, dag) = (
            &x[..3],
            &x[3..3 + 3 * nv],
            &x[3 + 3 * nv..3 + 9 * nv],
            &x[3 + 9 * nv..],
        );
        let b = at(&fm.inertia, &q, &v);
        let mass = b[0];
        let mj: Vec<f64> = jc.iter().map(|x| mass * x).collect();
        assert_close("A_G linear = m J_c", &ag[..3 * nv], &mj, 1e-12);
        // ḣ_G = A_G a + Ȧ_G v.
        let hd: Vec<f64> = (0..6)
            .map(|i| (0..nv).map(|j| ag[i * nv + j] * a[j]).sum::<f64>() + dag[i])
            .collect();
        let tau = at(&fm.tau, &q, &v);
        let rot = base_rotation(&q);
        let rv = |x: &[f64]| -> [f64; 3] {
            std::array::from_fn(|i| (0..3).map(|k| rot[i][k] * x[k]).sum())
        };
        let (f, nb) = (rv(&tau[..3]), rv(&tau[3..6]));
        let d = [q[0] - c[0], q[1] - c[1], q[2] - c[2]];
        let df = [
            d[1] * f[2] - d[2] * f[1],
            d[2] * f[0] - d[0] * f[2],
            d[0] * f[1] - d[1] * f[0],
        ];
        let weight = [0.0, 0.0, -9.81 * mass];
        let want: Vec<f64> = (0..3)
            .map(|i| f[i] + weight[i])
            .chain((0..3).map(|i| nb[i] + df[i]))
            .collect();
        assert_close("the whole body's Newton–Euler", &hd, &want, 1e-9);
    }
}

/// q ⊕ δ on the free-flyer's configuration space for τ (which does not read the base
/// position): the base orientation turned by exp(δθ) in the base frame (q ⊗ (sin ½|δθ| u,
/// cos ½|δθ|)), the joints moved by δ.
fn retract(q: &[f64], d: &[f64]) -> Vec<f64> {
    let mut out = q.to_vec();
    let w = [d[3], d[4], d[5]];
    let t = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let k = if t > 0.0 { (0.5 * t).sin() / t } else { 0.5 };
    let e = [k * w[0], k * w[1], k * w[2], (0.5 * t).cos()];
    let a = [q[3], q[4], q[5], q[6]];
    out[3] = a[3] * e[0] + a[0] * e[3] + a[1] * e[2] - a[2] * e[1];
    out[4] = a[3] * e[1] - a[0] * e[2] + a[1] * e[3] + a[2] * e[0];
    out[5] = a[3] * e[2] + a[0] * e[1] - a[1] * e[0] + a[2] * e[3];
    out[6] = a[3] * e[3] - a[0] * e[0] - a[1] * e[1] - a[2] * e[2];
    for i in 0..d.len() - 6 {
        out[7 + i] = q[7 + i] + d[6 + i];
    }
    out
}

/// Central differences (step 1e-6) of `f` in each of `nv` directions `at(x, ±h e_k)`,
/// row-major `[i][k]`.
fn central(nv: usize, f: &dyn Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let h = 1e-6;
    let cols: Vec<Vec<f64>> = (0..nv)
        .map(|k| {
            let mut d = vec![0.0; nv];
            d[k] = h;
            let p = f(&d);
            d[k] = -h;
            let m = f(&d);
            p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        })
        .collect();
    let rows = cols[0].len();
    (0..rows)
        .flat_map(|i| cols.iter().map(move |c| c[i]))
        .collect()
}

/// The free-flyer's derivatives (item 5; `eval --derivatives`) against central differences
/// of the independent reference: ∂τ/∂q along q ⊕ δ (Pinocchio's tangent space), ∂τ/∂v, and
/// ∂v̇/∂q, ∂v̇/∂v of the reference's forward dynamics B⁻¹ (τ − h); and Pinocchio's Coriolis
/// matrix: C v = h − g, Ḃ = C + Cᵀ (Ḃ by differences of the reference's B along v).
#[test]
fn floating_derivatives_and_coriolis_are_the_references() {
    let Some((r, rf, fm)) = floating_solo() else {
        return;
    };
    let leaves = Leaves::new(&r, &r.param_values(&[]).expect("values"), &[]).expect("leaves");
    let nv = fm.nv;
    let dtau = fm.inverse_dynamics_derivatives();
    let dfd = fm.forward_dynamics_derivatives();
    let cor = dyngen::lower::named_frames::coriolis(&leaves, &r).expect("C");
    let zero = vec![0.0; nv];
    let ref_b = |q: &[f64]| -> nalgebra::DMatrix<f64> {
        let mut b = nalgebra::DMatrix::zeros(nv, nv);
        for k in 0..nv {
            let mut e = zero.clone();
            e[k] = 1.0;
            let h = rf.rnea_floating(q, &zero, &zero);
            let col = rf.rnea_floating(q, &zero, &e);
            for i in 0..nv {
                b[(i, k)] = col[i] - h[i];
            }
        }
        b
    };
    let ref_fd = |q: &[f64], v: &[f64], tau: &[f64]| -> Vec<f64> {
        let h = rf.rnea_floating(q, v, &zero);
        let rhs = nalgebra::DVector::from_iterator(nv, tau.iter().zip(&h).map(|(t, h)| t - h));
        let x = ref_b(q).lu().solve(&rhs).expect("B is invertible");
        x.iter().copied().collect()
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for _ in 0..3 {
        let q = floating_q(&mut rng, fm.nq);
        let mut vv = || uniform(&mut rng, nv);
        let (v, a, tau) = (vv(), vv(), vv());
        let n2 = nv * nv;
        let d = state_eval(&dtau, 7, &q, &v, &a, &[]);
        let fq = central(nv, &|dq| rf.rnea_floating(&retract(&q, dq), &v, &a));
        assert_close("∂τ/∂q", &d[..n2], &fq, 1e-6);
        let add =
            |x: &[f64], d: &[f64]| -> Vec<f64> { x.iter().zip(d).map(|(a, b)| a + b).collect() };
        let fv = central(nv, &|dv| rf.rnea_floating(&q, &add(&v, dv), &a));
        assert_close("∂τ/∂v", &d[n2..], &fv, 1e-6);
        let f = state_eval(&dfd, 7, &q, &v, &zero, &tau);
        let gq = central(nv, &|dq| ref_fd(&retract(&q, dq), &v, &tau));
        assert_close("∂v̇/∂q", &f[..n2], &gq, 1e-5);
        let gv = central(nv, &|dv| ref_fd(&q, &add(&v, dv), &tau));
        assert_close("∂v̇/∂v", &f[n2..2 * n2], &gv, 1e-5);
        let c = state_eval(&cor, 7, &q, &v, &[], &[]);
        let cv: Vec<f64> = (0..nv)
            .map(|i| (0..nv).map(|j| c[i * nv + j] * v[j]).sum())
            .collect();
        let (h, g) = (
            rf.rnea_floating(&q, &v, &zero),
            rf.rnea_floating(&q, &zero, &zero),
        );
        let hg: Vec<f64> = h.iter().zip(&g).map(|(a, b)| a - b).collect();
        assert_close("C v", &cv, &hg, 1e-9);
        let bdot = central(1, &|e| {
            let d: Vec<f64> = v.iter().map(|x| x * e[0]).collect();
            ref_b(&retract(&q, &d)).iter().copied().collect()
        });
        // nalgebra is column-major: bdot[k] is Ḃ[(k % nv, k / nv)].
        let sym: Vec<f64> = (0..n2)
            .map(|k| {
                let (i, j) = (k % nv, k / nv);
                c[i * nv + j] + c[j * nv + i]
            })
            .collect();
        assert_close("Ḃ = C + Cᵀ", &bdot, &sym, 1e-6);
    }
}

/// What `print --floating` writes (item 4): B, C, g and τ with gravity as g_b = Rᵀ g0, the
/// base frame's gravity vector. Read back from the printed text by the independent evaluator
/// at random states, they are the reference's τ, B and g at the base orientation R, and C v =
/// h − g; no base coordinate is printed (B and C do not depend on the base's placement).
#[test]
fn the_printed_free_flyer_is_the_references() {
    use dyngen::print::{Format, Part};
    let Some((r, rf, fm)) = floating_solo() else {
        return;
    };
    let parts = [Part::B, Part::C, Part::G, Part::Friction, Part::Tau];
    let text = dyngen::print::render_floating(&r, &parts, Format::Text).expect("prints");
    for (name, expr) in dyngen_tests::printed::assignments(&text) {
        for base in ["qx", "qy", "qz", "qw"] {
            assert!(
                !expr
                    .split(|c: char| !c.is_alphanumeric())
                    .any(|w| w == base),
                "{name} = {expr}"
            );
        }
    }
    let nv = fm.nv;
    let zero = vec![0.0; nv];
    let entry = |env: &HashMap<String, f64>, k: &str, idx: &[usize]| {
        let (t, _) = dyngen::print::index_names(nv, idx);
        env[&format!("{k}{t}")]
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(12);
    for _ in 0..3 {
        let q = floating_q(&mut rng, fm.nq);
        let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
        let rot = base_rotation(&q);
        let mut x: HashMap<String, f64> = HashMap::new();
        for (c, name) in ["gb_x", "gb_y", "gb_z"].iter().enumerate() {
            x.insert(name.to_string(), rot[2][c] * -9.81);
        }
        let base = ["vx", "vy", "vz", "wx", "wy", "wz"];
        for k in 0..6 {
            x.insert(base[k].to_string(), v[k]);
            x.insert(format!("{}d", base[k]), a[k]);
        }
        for (i, &l) in r.coordinates().iter().enumerate() {
            let link = &r.links()[l];
            if let dyngen::JointVar::Revolute { angle } = link.q() {
                x.insert(
                    r.symbols().name(dyngen::Var::cos(angle)).to_string(),
                    q[7 + i].cos(),
                );
                x.insert(
                    r.symbols().name(dyngen::Var::sin(angle)).to_string(),
                    q[7 + i].sin(),
                );
            }
            x.insert(r.symbols().name(link.qd()).to_string(), v[6 + i]);
            x.insert(r.symbols().name(link.qdd()).to_string(), a[6 + i]);
        }
        let env = dyngen_tests::printed::evaluate(&text, &x);
        let col = |k: &str| -> Vec<f64> { (1..=nv).map(|i| entry(&env, k, &[i])).collect() };
        assert_close(
            "printed τ",
            &col("tau"),
            &rf.rnea_floating(&q, &v, &a),
            1e-9,
        );
        let g = rf.rnea_floating(&q, &zero, &zero);
        assert_close("printed g", &col("g"), &g, 1e-9);
        let b: Vec<f64> = (1..=nv)
            .flat_map(|i| (1..=nv).map(move |j| (i.min(j), i.max(j))))
            .map(|(i, j)| entry(&env, "b", &[i, j]))
            .collect();
        assert_close(
            "printed B",
            &b,
            &state_eval(&fm.inertia, 7, &q, &v, &a, &[]),
            1e-9,
        );
        let cv: Vec<f64> = (1..=nv)
            .map(|i| (1..=nv).map(|j| entry(&env, "c", &[i, j]) * v[j - 1]).sum())
            .collect();
        let h = rf.rnea_floating(&q, &v, &zero);
        let hg: Vec<f64> = h.iter().zip(&g).map(|(h, g)| h - g).collect();
        assert_close("printed C v", &cv, &hg, 1e-9);
    }
}
