//! Structure-aware fuzzing of the library's faces (issue 16): random robot descriptions —
//! chains of 1–4 joints whose values are random expressions with deep nesting and huge or
//! tiny numbers, random garbage, random URDF — are fed to `Robot::from_text`, and whatever
//! loads to `SymbolicModel::new`, `codegen::generate` and the macro's `expand` (small robots only).
//! Every call must return (a result or an error) without panicking, within its budget.
//!
//! The case counts are kept small so that the suite runs in seconds in a debug build;
//! `PROPTEST_CASES=1000 cargo test -p dyngen-cli --test all fuzz::` fuzzes longer.

use dyngen::codegen::{self, expand};
use dyngen::{Robot, SymbolicModel};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Runs `f`; a panic fails the property with `what` and the input, and so does a call that
/// takes longer than `budget`.
fn guarded<T>(what: &str, input: &str, budget: Duration, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = catch_unwind(AssertUnwindSafe(f));
    let elapsed = t.elapsed();
    let shown: String = input.chars().take(2000).collect();
    match r {
        Ok(v) => {
            assert!(
                elapsed <= budget,
                "{what} took {elapsed:?} (budget {budget:?}) on:\n{shown}"
            );
            v
        }
        Err(p) => {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            panic!("{what} panicked (`{msg}`) on:\n{shown}")
        }
    }
}

/// Parameter names the generated descriptions declare (some free, some with values).
const PARAMS: [&str; 4] = ["a1", "m1", "l2", "k"];

/// A number: ordinary, huge, tiny, long, or malformed.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        40 => (0i32..1000).prop_map(|n| format!("{}", n as f64 / 100.0)),
        4 => (-1000i32..0).prop_map(|n| format!("{}", n as f64 / 100.0)),
        1 => Just("1e308".to_string()),
        1 => Just("1e-330".to_string()),
        1 => Just("1e4000".to_string()),
        1 => Just("-1e-300".to_string()),
        1 => Just("1.7976931348623157e308".to_string()),
        1 => (1usize..3000).prop_map(|n| "9".repeat(n)),
        1 => (1usize..3000).prop_map(|n| format!("0.{}1", "0".repeat(n))),
        1 => Just("90deg".to_string()),
        1 => Just("pi/2".to_string()),
        1 => Just("1.2.3".to_string()),
    ]
}

/// An expression over the declared parameters, `pi` and (rarely) a name that is not known.
fn expression() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        12 => number(),
        8 => prop::sample::select(PARAMS.to_vec()).prop_map(str::to_string),
        2 => Just("pi".to_string()),
        1 => Just("nope".to_string()),
        1 => Just("q1".to_string()),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            4 => (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a} + {b}")),
            4 => (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})*({b})")),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a}) - {b}")),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})/({b})")),
            2 => (inner.clone(), 0i32..80).prop_map(|(a, k)| format!("({a})^{k}")),
            1 => (inner.clone(), -5i32..5).prop_map(|(a, k)| format!("({a})^({k})")),
            1 => (inner.clone(), 0usize..400)
                .prop_map(|(a, n)| format!("{}{a}{}", "(".repeat(n), ")".repeat(n))),
            1 => (inner.clone(), 0usize..2000).prop_map(|(a, n)| format!("{}{a}", "-".repeat(n))),
            1 => (inner.clone(), 0usize..400).prop_map(|(a, n)| format!("{a}{}", "^1".repeat(n))),
            1 => inner.prop_map(|a| format!("sin({a})")),
        ]
    })
}

/// A plain expression: a number or a parameter, maybe times or plus another.
fn clean() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        3 => (0i32..300).prop_map(|n| format!("{}", n as f64 / 100.0)),
        2 => prop::sample::select(PARAMS.to_vec()).prop_map(str::to_string),
    ];
    (
        leaf.clone(),
        prop::option::of((prop::sample::select(vec!["+", "*"]), leaf)),
    )
        .prop_map(|(a, rest)| match rest {
            Some((op, b)) => format!("{a} {op} {b}"),
            None => a,
        })
}

/// A YAML scalar holding an expression (quoted, so that YAML leaves it alone): mostly plain,
/// sometimes hostile.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![30 => clean(), 1 => expression()].prop_map(|e| format!("\"{e}\""))
}

/// A YAML scalar holding a hostile expression.
fn hostile() -> impl Strategy<Value = String> {
    expression().prop_map(|e| format!("\"{e}\""))
}

/// A parameter's value: free (`~`) or a number.
fn param_value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => Just("~".to_string()),
        8 => (1i32..300).prop_map(|n| format!("{}", n as f64 / 100.0)),
        1 => number(),
    ]
}

/// One link of a chain.
fn link() -> impl Strategy<Value = String> {
    (
        prop::bool::ANY,
        [value(), value(), value(), value()],
        value(),
        [value(), value(), value()],
        [value(), value(), value()],
        prop::option::of((value(), value())),
    )
        .prop_map(|(revolute, [a, alpha, d, theta], mass, com, inertia, friction)| {
            let joint = if revolute { "revolute" } else { "prismatic" };
            let friction = friction
                .map(|(v, c)| format!("    friction: {{viscous: {v}, coulomb: {c}}}\n"))
                .unwrap_or_default();
            format!(
                "  - joint: {joint}\n    a: {a}\n    alpha: {alpha}\n    d: {d}\n    theta: {theta}\n    mass: {mass}\n    com: [{}, {}, {}]\n    inertia: [{}, {}, {}, 0, 0, 0]\n{friction}",
                com[0], com[1], com[2], inertia[0], inertia[1], inertia[2]
            )
        })
}

/// A whole description: parameters (free or valued), 1–4 links, maybe a base transform.
fn description() -> impl Strategy<Value = String> {
    (
        prop::collection::vec(param_value(), PARAMS.len()),
        prop::collection::vec(link(), 1..=4),
        prop::option::of([value(), value(), value(), value()]),
        prop::collection::vec((any::<prop::sample::Index>(), hostile()), 0..2),
    )
        .prop_map(|(params, mut links, base, hostile)| {
            // A hostile expression in place of a link's value (the text after `KEY: `).
            for (at, e) in hostile {
                let k = at.index(links.len());
                let lines: Vec<&str> = links[k].lines().collect();
                let i = at.index(lines.len());
                let line = match lines[i].split_once(": ") {
                    Some((key, _))
                        if !lines[i].contains('[')
                            && !lines[i].contains('{')
                            && !lines[i].contains("joint") =>
                    {
                        format!("{key}: {e}")
                    }
                    _ => lines[i].to_string(),
                };
                let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                out[i] = line;
                links[k] = out.join("\n") + "\n";
            }
            let mut s = String::from("name: fuzz\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n");
            for (name, v) in PARAMS.iter().zip(params) {
                s += &format!("  {name}: {v}\n");
            }
            s += "links:\n";
            for l in links {
                s += &l;
            }
            if let Some([c, n, x, y]) = base {
                let minus_n = format!("\"-({})\"", n.trim_matches('"'));
                s += &format!(
                    "base: [[{c}, {n}, 0, {x}], [{minus_n}, {c}, 0, {y}], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
                );
            }
            s
        })
}

/// A plain, valid two-link description whose values the mutations below replace.
const SIMPLE: &str = "name: two
dh: standard
gravity: [0, -9.81, 0]
params:
  m1: 1
links:
  - joint: revolute
    a: 1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [0.5, 0, 0]
    inertia: [0.1, 0.1, 0.1, 0, 0, 0]
  - joint: revolute
    a: 1
    alpha: 0
    d: 0
    theta: 0
    mass: 2
    com: [0.5, 0, 0]
    inertia: [0.1, 0.2, 0.25, 0, 0, 0]
";

/// `SIMPLE` with some of its values replaced by numbers (huge, tiny, …): these load more
/// often than random expressions and so reach the model and code generation.
fn numeric_edit() -> impl Strategy<Value = String> {
    prop::collection::vec((0usize..12, number()), 1..4).prop_map(|edits| {
        let keys = [
            "  m1: 1",
            "    a: 1",
            "    d: 0",
            "    mass: 2",
            "    com: [0.5",
            "    inertia: [0.1",
            "    theta: 0",
            "    alpha: 0",
        ];
        let mut s = SIMPLE.to_string();
        for (k, v) in edits {
            let key = keys[k % keys.len()];
            let head = key.split(':').next().unwrap_or("");
            let replacement = match key.split_once('[') {
                Some(_) => format!("{head}: [{v}"),
                None => format!("{head}: {v}"),
            };
            s = s.replacen(key, &replacement, 1);
        }
        s
    })
}

/// Random bytes, or the simple description with random bytes spliced in.
fn garbage() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::collection::vec(any::<u8>(), 0..400)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        8 => (0usize..SIMPLE.len(), "[\\[\\]{}:,&*!|>\\-# \n\t'\"a-z0-9]{0,40}").prop_map(|(at, junk)| {
            let at = (0..=at).rev().find(|&i| SIMPLE.is_char_boundary(i)).unwrap_or(0);
            format!("{}{junk}{}", &SIMPLE[..at], &SIMPLE[at..])
        }),
        1 => Just(format!("name: {}{}", "[".repeat(100_000), "]".repeat(100_000))),
        1 => Just(SIMPLE.replace("  m1: 1", "  m1: !python/object 1.5")),
    ]
}

/// A random URDF: a chain of links `l0`, `l1`, … joined by joints, whose parents and
/// children are sometimes other links (trees, cycles, second roots, unknown links), with
/// random types and numbers (huge, tiny, not a number, empty).
fn urdf() -> impl Strategy<Value = String> {
    let num = prop_oneof![
        120 => (1i32..300).prop_map(|n| format!("{}", n as f64 / 100.0)),
        4 => (-300i32..1).prop_map(|n| format!("{}", n as f64 / 100.0)),
        1 => Just("1e400".to_string()),
        1 => Just("1e-400".to_string()),
        1 => Just("nan".to_string()),
        1 => Just("-0".to_string()),
        1 => Just("".to_string()),
    ];
    let joint = (
        prop::option::weighted(0.1, (0usize..6, 0usize..6)),
        prop_oneof![
            6 => Just("revolute"),
            2 => Just("continuous"),
            3 => Just("prismatic"),
            2 => Just("fixed"),
            1 => Just("floating"),
        ],
        [num.clone(), num.clone(), num.clone()],
        [num.clone(), num.clone(), num.clone()],
        prop::option::of((num.clone(), num.clone())),
    );
    let link = (num.clone(), [num.clone(), num.clone(), num]);
    (1usize..5, prop::collection::vec(link, 6), prop::collection::vec(joint, 6), 0usize..4)
        .prop_map(|(n, links, joints, extra)| {
            // n links joined by n − 1 joints, sometimes one more or one fewer of each.
            let links = &links[..(n + usize::from(extra == 1)).min(6)];
            let joints = joints
                .into_iter()
                .take((n - 1 + usize::from(extra == 2)).saturating_sub(usize::from(extra == 3)))
                .collect::<Vec<_>>();
            let mut s = String::from("<robot name=\"r\">");
            for (k, (m, i)) in links.iter().enumerate() {
                s += &format!(
                    "<link name=\"l{k}\"><inertial><mass value=\"{m}\"/><origin xyz=\"0 0 0\"/><inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>",
                    i[0], i[1], i[2]
                );
            }
            for (k, (rewire, ty, xyz, axis, limit)) in joints.into_iter().enumerate() {
                let (parent, child) = rewire.unwrap_or((k, k + 1));
                let limit = limit
                    .map(|(lo, hi)| format!("<limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1\" velocity=\"1\"/>"))
                    .unwrap_or_default();
                s += &format!(
                    "<joint name=\"j{k}\" type=\"{ty}\"><parent link=\"l{parent}\"/><child link=\"l{child}\"/><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><axis xyz=\"{} {} {}\"/>{limit}</joint>",
                    xyz[0], xyz[1], xyz[2], axis[0], axis[1], axis[2]
                );
            }
            s + "</robot>"
        })
}

/// Loads `text` as `file`; for what loads, derives the model and generates code when the
/// robot is small, and expands the macro on it from a scratch directory.
fn drive(file: &str, text: &str, deep: bool) {
    let opts = dyngen::Config::new();
    let r = guarded("Robot::from_text", text, Duration::from_secs(10), || {
        Robot::from_text(file, text, &opts)
    });
    if std::env::var_os("DYNGEN_FUZZ_STATS").is_some() {
        eprintln!(
            "{file}: {}",
            r.as_ref().map_or_else(
                |e| e
                    .to_string()
                    .lines()
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(150)
                    .collect::<String>(),
                |r| format!("LOADED n={}", r.n())
            )
        );
    }
    let Ok(robot) = r else { return };
    let _ = guarded(
        "unchecked_conditions",
        text,
        Duration::from_secs(10),
        || dyngen::print::unchecked_conditions(&robot),
    );
    if !deep || robot.n() > 2 {
        return;
    }
    let small = robot
        .params()
        .iter()
        .all(|p| p.value.as_ref().is_none_or(|v| v.len() <= 4));
    if !small {
        return;
    }
    guarded("SymbolicModel::new", text, Duration::from_secs(30), || {
        SymbolicModel::new(&robot);
    });
    let _ = guarded("codegen::generate", text, Duration::from_secs(60), || {
        codegen::generate(&robot, &dyngen::Config::new())
    });
}

/// A runner with `cases` cases (or `PROPTEST_CASES`), deterministic unless
/// `DYNGEN_FUZZ_RANDOM` is set, so that CI runs the same cases every time.
fn runner(cases: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(cases);
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    if std::env::var_os("DYNGEN_FUZZ_RANDOM").is_some() {
        TestRunner::new(config)
    } else {
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
    }
}

#[test]
fn random_descriptions_never_panic() {
    runner(128)
        .run(&description(), |text| {
            drive("fuzz.yaml", &text, false);
            Ok(())
        })
        .unwrap();
}

#[test]
fn numeric_edits_reach_the_model_and_codegen_without_panics() {
    runner(24)
        .run(&numeric_edit(), |text| {
            drive("two.yaml", &text, true);
            Ok(())
        })
        .unwrap();
}

#[test]
fn garbage_never_panics() {
    runner(128)
        .run(&garbage(), |text| {
            drive("junk.yaml", &text, false);
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_urdf_never_panics() {
    runner(128)
        .run(&urdf(), |text| {
            drive("fuzz.urdf", &text, false);
            Ok(())
        })
        .unwrap();
}

/// The macro's expansion on random descriptions written to a scratch directory: always
/// tokens (a module, or a `compile_error!`), never a panic.
#[test]
fn macro_expansion_never_panics() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let d = dir.to_str().expect("utf-8 path").to_string();
    let strategy = prop_oneof![numeric_edit(), description(), garbage()];
    runner(12)
        .run(&strategy, |text| {
            std::fs::write(dir.join("r.yaml"), &text).expect("write");
            let lit = proc_macro2::TokenTree::Literal(proc_macro2::Literal::string("r.yaml"));
            let out = guarded("expand", &text, Duration::from_secs(60), || {
                expand(lit.into(), &d).to_string()
            });
            prop_assert!(
                out.contains("pub mod") || out.contains("compile_error"),
                "{out}"
            );
            Ok(())
        })
        .unwrap();
}

/// The CLI's subcommands on random descriptions (YAML and URDF) written to a scratch
/// directory: each ends with status 0 or 1 and a message, never a panic (status 101) or a
/// signal.
#[test]
fn cli_subcommands_never_panic() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let strategy = prop_oneof![
        numeric_edit().prop_map(|t| ("r.yaml", t)),
        description().prop_map(|t| ("r.yaml", t)),
        garbage().prop_map(|t| ("r.yaml", t)),
        urdf().prop_map(|t| ("r.urdf", t)),
    ];
    runner(12)
        .run(&strategy, |(name, text)| {
            let path = dir.join(name);
            std::fs::write(&path, &text).expect("write");
            let path = path.to_str().expect("utf-8 path").to_string();
            let out_rs = dir.join("out.rs").to_str().expect("utf-8 path").to_string();
            let runs: [&[&str]; 4] = [
                &["print", &path],
                &["eval", &path, "--q", "0.1,0.2", "--qd", "1,-1"],
                &["generate", &path, "-o", &out_rs],
                &[
                    "print",
                    &path,
                    "--tip",
                    "l1",
                    "--lock",
                    "j0=0.1",
                    "--gravity",
                    "0,0,-1",
                ],
            ];
            for args in runs {
                let out = std::process::Command::new(env!("CARGO_BIN_EXE_dyngen"))
                    .args(args)
                    .output()
                    .expect("dyngen runs");
                let stderr = String::from_utf8_lossy(&out.stderr);
                prop_assert!(
                    matches!(out.status.code(), Some(0 | 1)) && !stderr.contains("panicked"),
                    "dyngen {args:?} ended with {:?}:\n{stderr}\non:\n{text}",
                    out.status
                );
            }
            Ok(())
        })
        .unwrap();
}
