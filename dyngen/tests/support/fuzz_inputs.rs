//! The inputs of the fuzz tests (issue 16), shared by the library's (`dyngen/tests/fuzz.rs`)
//! and the command line's (`dyngen-cli/tests/fuzz.rs`): random robot descriptions — chains of
//! 1–4 joints whose values are random expressions with deep nesting and huge or tiny numbers,
//! numeric edits of a valid description, random garbage, random URDF — and the runner.

// Each of the two test crates that include this file uses some of its inputs.
#![allow(dead_code)]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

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
pub fn description() -> impl Strategy<Value = String> {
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
pub fn numeric_edit() -> impl Strategy<Value = String> {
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
pub fn garbage() -> impl Strategy<Value = String> {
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
pub fn urdf() -> impl Strategy<Value = String> {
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

/// A runner with `cases` cases (or `PROPTEST_CASES`), deterministic unless
/// `DYNGEN_FUZZ_RANDOM` is set, so that CI runs the same cases every time.
pub fn runner(cases: u32) -> TestRunner {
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

/// A name as hostile as names get: plain ones mostly, then keywords and the words generated
/// code uses (`self`, `crate`, `core`, `Params`, `N`), the model's own symbols (`c1`, `qd1`,
/// `pi`), text that would end a comment or open an attribute, quotes, backslashes, control
/// and bidirectional characters, other scripts, the empty name and very long ones.
pub fn name() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => "[a-z][a-z0-9_]{0,8}",
        3 => prop::sample::select(vec![
            "self", "Self", "super", "crate", "_", "fn", "mod", "type", "r#fn", "pi", "c1",
            "s1", "qd1", "q1", "qdd2", "sgn", "core", "std", "alloc", "dyngen_rt", "libm", "T",
            "Params", "Trig", "N", "P", "PB", "PI", "PIB", "Robot", "inertia", "main",
        ])
        .prop_map(str::to_string),
        2 => prop::sample::select(vec![
            "a\nb", "a\rb", "*/", "/*", "#[x]", "#![no_std]", "\"q\"", "back\\slash", "é",
            "名前", "\u{202e}x", "a b", "1x", "", "a\u{0}b", "x*/ pub fn evil() {} /*",
            "\n#[cfg(any())]\n", "}", "{",
        ])
        .prop_map(str::to_string),
        1 => (1usize..5000).prop_map(|n| "x".repeat(n)),
    ]
}

/// `s` as a YAML double-quoted scalar.
pub fn yaml_quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\0' => out.push_str("\\0"),
            c => out.push(c),
        }
    }
    out + "\""
}

/// `s` as XML attribute text.
pub fn xml_text(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '&' => "&amp;".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '"' => "&quot;".to_string(),
            c if (c as u32) < 0x20 => format!("&#{};", c as u32),
            c => c.to_string(),
        })
        .collect()
}

/// A valid two-link description whose robot, link and parameter names are hostile
/// ([`name`]); the parameter is the first link's mass.
pub fn named_description() -> impl Strategy<Value = String> {
    (name(), name(), name(), name()).prop_map(|(robot, l1, l2, p)| {
        format!(
            "name: {robot}\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n  {pk}: 1.5\nlinks:\n  \
             - {{name: {l1}, joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: {pv}, com: \
             [0.5, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}}\n  - {{name: {l2}, joint: \
             revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 2, com: [0.5, 0, 0], inertia: \
             [0.1, 0.2, 0.25, 0, 0, 0]}}\n",
            robot = yaml_quoted(&robot),
            l1 = yaml_quoted(&l1),
            l2 = yaml_quoted(&l2),
            pk = yaml_quoted(&p),
            pv = yaml_quoted(&p),
        )
    })
}

/// A valid two-joint URDF whose robot, link and joint names are hostile ([`name`]).
pub fn named_urdf() -> impl Strategy<Value = String> {
    (name(), [name(), name(), name()], [name(), name()]).prop_map(|(robot, links, joints)| {
        let link = |n: &str| {
            format!(
                "<link name=\"{}\"><inertial><mass value=\"1\"/><origin xyz=\"0.1 0 0\"/>\
                 <inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\
                 </inertial></link>",
                xml_text(n)
            )
        };
        let joint = |n: &str, p: &str, c: &str| {
            format!(
                "<joint name=\"{}\" type=\"revolute\"><parent link=\"{}\"/><child link=\"{}\"/>\
                 <origin xyz=\"0.5 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/></joint>",
                xml_text(n),
                xml_text(p),
                xml_text(c)
            )
        };
        format!(
            "<robot name=\"{}\">{}{}{}{}{}</robot>",
            xml_text(&robot),
            link(&links[0]),
            link(&links[1]),
            link(&links[2]),
            joint(&joints[0], &links[0], &links[1]),
            joint(&joints[1], &links[1], &links[2]),
        )
    })
}

/// A value for a numeric command-line option: ordinary, zero, negative, huge, tiny, not a
/// number, not finite, or not a number at all.
pub fn option_number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (1i32..200).prop_map(|n| format!("{}", n as f64 / 100.0)),
        1 => prop::sample::select(vec![
            "0", "-1", "-0", "1e300", "1e-300", "1e308", "1e400", "nan", "inf", "-inf", "abc",
            "", "1,2", "0x10", "1e", "4294967296", "18446744073709551616",
        ])
        .prop_map(str::to_string),
    ]
}

/// A file name as hostile as a file system allows: a [`name`] without `/` and NUL, never
/// empty, never `.` or `..`.
pub fn file_name() -> impl Strategy<Value = String> {
    (name(), prop::sample::select(vec![".yaml", ".urdf", ""])).prop_map(|(n, ext)| {
        let n: String = n.replace(['/', '\0'], "_").chars().take(200).collect();
        let n = if n.is_empty() || n == "." || n == ".." {
            format!("f{n}")
        } else {
            n
        };
        format!("{n}{ext}")
    })
}
