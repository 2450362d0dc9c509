//! The `dyngen` command line on bad and good input: every error exits non-zero with
//! `file:line:col`, a message and no panic; `eval` prints the model numerically as JSON and
//! agrees with the course's closed-form equations of the two-link planar arm.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

use crate::common;
use common::{dyngen, root};

/// Writes `text` to a fresh file `name` in a directory of its own for test `test`.
fn temp_file(test: &str, name: &str, text: &str) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(test);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("temp file");
    path.to_str().expect("UTF-8 path").to_string()
}

/// Asserts that the run failed cleanly (non-zero exit, no panic, nothing on stdout) and
/// returns its stderr.
#[track_caller]
fn fails(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "expected a failure, got {:?}\nstdout: {}\nstderr: {stderr}",
        out.status,
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(out.status.code().is_some(), "killed by a signal: {stderr}");
    assert!(!stderr.contains("panicked"), "dyngen panicked:\n{stderr}");
    assert!(
        !stderr.contains("RUST_BACKTRACE"),
        "dyngen panicked:\n{stderr}"
    );
    assert!(
        out.stdout.is_empty(),
        "stdout on failure: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    stderr
}

/// Asserts that the run succeeded and returns its stdout.
#[track_caller]
fn succeeds(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "dyngen failed ({:?}):\n{stderr}",
        out.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    String::from_utf8(out.stdout.clone()).expect("UTF-8 output")
}

#[track_caller]
fn has(stderr: &str, pieces: &[&str]) {
    for p in pieces {
        assert!(stderr.contains(p), "stderr lacks `{p}`:\n{stderr}");
    }
}

/// A valid two-link description (line numbers are relied on below).
const ARM: &str = "name: arm
dh: standard
gravity: [0, -g, 0]
params:
  g: 9.81
  a1: 1
  l1: 0.5
  m1: 1
  I1: 0.1
links:
  - joint: revolute
    a: a1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [l1 - a1, 0, 0]
    inertia: [0.1, 0.1, I1, 0, 0, 0]
  - joint: revolute
    a: 1
    alpha: 0
    d: 0
    theta: 0
    mass: 2
    com: [0.5, 0, 0]
    inertia: [0.1, 0.2, 0.25, 0, 0, 0]
";

#[track_caller]
fn arm_with(from: &str, to: &str) -> String {
    assert!(ARM.contains(from), "`{from}` is not in ARM");
    ARM.replacen(from, to, 1)
}

/// The planar2 parameters of the positive tests, as `--set` arguments.
const PLANAR2_SETS: &[(&str, f64)] = &[
    ("a1", 1.0),
    ("a2", 1.0),
    ("l1", 0.5),
    ("l2", 0.5),
    ("m1", 1.0),
    ("m2", 1.0),
    ("I1", 0.1),
    ("I2", 0.1),
    ("g", 9.81),
];

fn planar2_set_args() -> Vec<String> {
    PLANAR2_SETS
        .iter()
        .flat_map(|(n, v)| ["--set".to_string(), format!("{n}={v}")])
        .collect()
}

fn eval_planar2(extra: &[&str]) -> Output {
    let sets = planar2_set_args();
    let mut args = vec!["eval", "robots/planar2.yaml"];
    args.extend_from_slice(extra);
    args.extend(sets.iter().map(String::as_str));
    dyngen(&args)
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

#[test]
fn the_valid_arm_evaluates() {
    let path = temp_file("valid", "arm.yaml", ARM);
    succeeds(&dyngen(&["eval", &path, "--q", "0.1,0.2"]));
}

#[test]
fn yaml_syntax_error() {
    let path = temp_file(
        "syntax",
        "arm.yaml",
        &arm_with("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0, 0"),
    );
    for args in [vec!["print", &path], vec!["eval", &path, "--q", "0,0"]] {
        let err = fails(&dyngen(&args));
        has(
            &err,
            &[
                &format!("{path}:18:12: YAML syntax error"),
                "\n  help: ",
                "bracket",
            ],
        );
    }
}

#[test]
fn unknown_symbol() {
    let path = temp_file("symbol", "arm.yaml", &arm_with("mass: m1", "mass: 2*m3"));
    for args in [vec!["print", &path], vec!["eval", &path, "--q", "0,0"]] {
        let err = fails(&dyngen(&args));
        has(
            &err,
            &[
                &format!("{path}:16:13: unknown symbol `m3` in `mass` of link 1"),
                "help: declare it under `params:`",
            ],
        );
    }
    // In a quoted expression the column is the symbol's, not the quote's.
    let path = temp_file(
        "symbol",
        "quoted.yaml",
        &arm_with("com: [l1 - a1, 0, 0]", "com: [\"l1 - b1\", 0, 0]"),
    );
    let err = fails(&dyngen(&["print", &path]));
    has(
        &err,
        &[&format!("{path}:17:17: unknown symbol `b1`"), "help: "],
    );
}

#[test]
fn negative_mass() {
    let path = temp_file("mass", "arm.yaml", &arm_with("mass: 2", "mass: -2"));
    let err = fails(&dyngen(&["eval", &path, "--q", "0,0"]));
    has(
        &err,
        &[
            &format!("{path}:24:11: negative mass -2 of link 2"),
            "help: a mass must be zero or positive",
        ],
    );
}

#[test]
fn inertia_breaking_the_triangle_inequality_is_a_warning() {
    let bad = arm_with("[0.1, 0.2, 0.25, 0, 0, 0]", "[1, 1, 3, 0, 0, 0]");
    let path = temp_file("triangle", "arm.yaml", &bad);
    let out = dyngen(&["eval", &path, "--q", "0,0"]);
    succeeds(&out);
    has(
        &String::from_utf8_lossy(&out.stderr),
        &[
            &format!("warning: {path}:26:14: `inertia` of link 2 breaks the triangle inequality"),
            "inertia_check: false",
        ],
    );
    let ok = bad.replace(
        "[1, 1, 3, 0, 0, 0]",
        "[1, 1, 3, 0, 0, 0]\n    inertia_check: false",
    );
    let path = temp_file("triangle", "opt_out.yaml", &ok);
    let out = dyngen(&["eval", &path, "--q", "0,0"]);
    succeeds(&out);
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("triangle"),
        "inertia_check: false silences the warning"
    );
}

#[test]
fn wrong_length_q() {
    let err = fails(&eval_planar2(&["--q", "0.1"]));
    has(
        &err,
        &["`q` has 1 values but the robot has 2 joints", "give 2"],
    );
    let err = fails(&eval_planar2(&["--q", "0.1,0.2", "--qd", "1,2,3"]));
    has(&err, &["`qd` has 3 values but the robot has 2 joints"]);
    let err = fails(&eval_planar2(&[]));
    has(&err, &["--q", "--states"]);
    // Not a number: clap rejects it.
    let err = fails(&eval_planar2(&["--q", "0.1,x"]));
    has(&err, &["--q"]);
}

#[test]
fn non_finite_q() {
    let err = fails(&eval_planar2(&["--q", "0.1,NaN"]));
    has(&err, &["`q[2]` is NaN", "finite"]);
    let err = fails(&eval_planar2(&["--q", "0,0", "--qdd", "inf,0"]));
    has(&err, &["`qdd[1]` is inf", "finite"]);
}

#[test]
fn states_file_with_bad_states() {
    // JSON has no NaN or infinity: a number out of range is a JSON error at its position.
    let states = temp_file(
        "states",
        "huge.json",
        "[\n  {\"q\": [0.1, 0.2]},\n  {\"q\": [0.1, 1e999]}\n]\n",
    );
    let err = fails(&eval_planar2(&["--states", &states]));
    // serde_json places the error at the number's last digit.
    has(
        &err,
        &[
            &format!("{states}:3:19: number out of range"),
            "help: expected a JSON array",
        ],
    );

    let states = temp_file("states", "nan.json", "[{\"q\": [0.1, NaN]}]");
    let err = fails(&eval_planar2(&["--states", &states]));
    has(
        &err,
        &[
            &format!("{states}:1:14: expected value"),
            "help: expected a JSON array",
        ],
    );

    // A state of the wrong length is named by its number.
    let states = temp_file(
        "states",
        "short.json",
        "[{\"q\": [0.1, 0.2]}, {\"q\": [0.1, 0.2], \"qd\": [1]}]",
    );
    let err = fails(&eval_planar2(&["--states", &states]));
    has(
        &err,
        &[&format!(
            "{states}: state 2: `qd` has 1 values but the robot has 2 joints"
        )],
    );

    // An unknown field is rejected where it is.
    let states = temp_file(
        "states",
        "field.json",
        "[{\"q\": [0.1, 0.2], \"v\": [0, 0]}]",
    );
    let err = fails(&eval_planar2(&["--states", &states]));
    has(
        &err,
        &[&format!(
            "{states}:1:22: unknown field `v`, expected one of `q`, `qd`, `qdd`"
        )],
    );
}

#[test]
fn missing_file() {
    let missing = root().join("robots/no_such_robot.yaml");
    let missing = missing.to_str().unwrap();
    let err = fails(&dyngen(&["print", missing]));
    has(&err, &[&format!("{missing}: cannot read file")]);
    let err = fails(&dyngen(&["eval", missing, "--q", "0"]));
    has(&err, &[&format!("{missing}: cannot read file")]);
    let err = fails(&eval_planar2(&["--states", "no_such_states.json"]));
    has(&err, &["no_such_states.json: cannot read file"]);
}

#[test]
fn unset_free_symbol_in_eval() {
    let out = dyngen(&["eval", "robots/planar2.yaml", "--q", "0.1,0.2"]);
    let err = fails(&out);
    let names = ["a1", "a2", "l1", "l2", "m1", "m2", "I1", "I2", "g"];
    let named: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| err.contains(&format!("symbol `{n}` has no value")))
        .collect();
    assert_eq!(named.len(), 1, "exactly one free symbol is named:\n{err}");
    has(&err, &[&format!("--set {}=VALUE", named[0])]);

    // With all but `l2` set, the message names `l2`.
    let sets: Vec<String> = PLANAR2_SETS
        .iter()
        .filter(|(n, _)| *n != "l2")
        .flat_map(|(n, v)| ["--set".to_string(), format!("{n}={v}")])
        .collect();
    let mut args = vec!["eval", "robots/planar2.yaml", "--q", "0.1,0.2"];
    args.extend(sets.iter().map(String::as_str));
    let err = fails(&dyngen(&args));
    has(&err, &["symbol `l2` has no value", "--set l2=VALUE"]);
}

#[test]
fn set_of_an_unknown_parameter() {
    let err = fails(&eval_planar2(&["--q", "0,0", "--set", "zz=1"]));
    has(&err, &["`--set zz=…`", "has no parameter `zz`", "a1, a2"]);
    let err = fails(&eval_planar2(&["--q", "0,0", "--set", "g"]));
    has(&err, &["`--set g`", "NAME=VALUE"]);
    let err = fails(&eval_planar2(&["--q", "0,0", "--set", "g=fast"]));
    has(&err, &["`fast` is not a number"]);
}

#[test]
fn unknown_print_part() {
    let err = fails(&dyngen(&["print", "robots/planar2.yaml", "--only", "B,X"]));
    has(&err, &["unknown part `X`"]);
}

// ---------------------------------------------------------------------------------------------
// Good input
// ---------------------------------------------------------------------------------------------

fn matrix(v: &Value, key: &str, rows: usize, cols: usize) -> Vec<Vec<f64>> {
    let m = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array: {v}"));
    assert_eq!(m.len(), rows, "`{key}` has {} rows", m.len());
    m.iter()
        .map(|r| {
            let r = r
                .as_array()
                .unwrap_or_else(|| panic!("row of `{key}`: {r}"));
            assert_eq!(r.len(), cols, "a row of `{key}` has {} entries", r.len());
            r.iter().map(|x| x.as_f64().expect("number")).collect()
        })
        .collect()
}

fn vector(v: &Value, key: &str, n: usize) -> Vec<f64> {
    let x = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array: {v}"));
    assert_eq!(x.len(), n, "`{key}` has {} entries", x.len());
    x.iter().map(|x| x.as_f64().expect("number")).collect()
}

/// The course's equations of motion of the two-link planar arm (dynamics.md §20.7), with
/// a1 = a2 = 1, l1 = l2 = 0.5, m1 = m2 = 1, I1 = I2 = 0.1, g = 9.81.
fn planar2_tau(q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
    let (a1, l1, l2, m1, m2, i1, i2, g) = (1.0, 0.5, 0.5, 1.0, 1.0, 0.1, 0.1, 9.81);
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let [t1d, t2d] = qd;
    let [t1dd, t2dd] = qdd;
    let l2f = l2 * l2;
    let tau1 = (m1 * l1 * l1 + i1 + m2 * (a1 * a1 + l2f + 2.0 * a1 * l2 * c2) + i2) * t1dd
        + (m2 * (l2f + a1 * l2 * c2) + i2) * t2dd
        - 2.0 * m2 * a1 * l2 * s2 * t1d * t2d
        - m2 * a1 * l2 * s2 * t2d * t2d
        + (m1 * l1 + m2 * a1) * g * c1
        + m2 * g * l2 * c12;
    let tau2 = (m2 * (l2f + a1 * l2 * c2) + i2) * t1dd
        + (m2 * l2f + i2) * t2dd
        + m2 * a1 * l2 * s2 * t1d * t1d
        + m2 * l2 * g * c12;
    [tau1, tau2]
}

#[track_caller]
fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12,
        "{what}: {a} vs {b} (diff {:e})",
        a - b
    );
}

/// Checks one evaluation of planar2 (parameters as in `planar2_tau`) at a state.
#[track_caller]
fn check_planar2(v: &Value, q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) {
    let b = matrix(v, "B", 2, 2);
    let c = matrix(v, "C", 2, 2);
    let g = vector(v, "g", 2);
    let tau = vector(v, "tau", 2);
    let j = matrix(v, "J", 6, 2);
    let pose = matrix(v, "pose", 4, 4);
    let want = planar2_tau(q, qd, qdd);
    close(tau[0], want[0], "tau1");
    close(tau[1], want[1], "tau2");
    // B and g on their own, and tau = B qdd + C qd + g.
    let (c1, s1) = (q[0].cos(), q[0].sin());
    let c2 = q[1].cos();
    let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
    close(b[0][0], 0.25 + 0.1 + (1.0 + 0.25 + c2) + 0.1, "b11");
    close(b[0][1], 0.25 + 0.5 * c2 + 0.1, "b12");
    close(b[1][0], b[0][1], "b21");
    close(b[1][1], 0.25 + 0.1, "b22");
    close(g[0], 1.5 * 9.81 * c1 + 0.5 * 9.81 * c12, "g1");
    close(g[1], 0.5 * 9.81 * c12, "g2");
    for i in 0..2 {
        let sum = b[i][0] * qdd[0] + b[i][1] * qdd[1] + c[i][0] * qd[0] + c[i][1] * qd[1] + g[i];
        close(tau[i], sum, "tau = B qdd + C qd + g");
    }
    // End effector at (c1 + c12, s1 + s12), rotated by q1 + q2 about z.
    close(pose[0][3], c1 + c12, "x");
    close(pose[1][3], s1 + s12, "y");
    close(pose[2][3], 0.0, "z");
    close(pose[0][0], c12, "R11");
    close(pose[1][0], s12, "R21");
    assert_eq!(pose[3], [0.0, 0.0, 0.0, 1.0]);
    let want_j = [
        [-s1 - s12, -s12],
        [c1 + c12, c12],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [1.0, 1.0],
    ];
    for (r, row) in want_j.iter().enumerate() {
        for (k, x) in row.iter().enumerate() {
            close(j[r][k], *x, &format!("J[{r}][{k}]"));
        }
    }
}

#[test]
fn eval_planar2_matches_the_course_equations() {
    let out = eval_planar2(&["--q", "0.1,0.2", "--qd", "0,1", "--qdd", "1,0"]);
    let v: Value = serde_json::from_str(&succeeds(&out)).expect("JSON output");
    let keys: Vec<&String> = v.as_object().expect("an object").keys().collect();
    for k in ["B", "C", "g", "tau", "J", "pose"] {
        assert!(v.get(k).is_some(), "missing key `{k}` in {keys:?}");
    }
    check_planar2(&v, [0.1, 0.2], [0.0, 1.0], [1.0, 0.0]);
    // Negative values are accepted as such.
    let out = eval_planar2(&["--q", "-0.3,1.2", "--qd", "-1,0.5", "--qdd", "0.2,-2"]);
    let v: Value = serde_json::from_str(&succeeds(&out)).expect("JSON output");
    check_planar2(&v, [-0.3, 1.2], [-1.0, 0.5], [0.2, -2.0]);
}

#[test]
fn eval_states_file_gives_one_object_per_state() {
    let states = temp_file(
        "states_ok",
        "two.json",
        r#"[
  {"q": [0.1, 0.2], "qd": [0, 1], "qdd": [1, 0]},
  {"q": [-0.3, 1.2], "qd": [-1, 0.5], "qdd": [0.2, -2]}
]"#,
    );
    let out = eval_planar2(&["--states", &states]);
    let v: Value = serde_json::from_str(&succeeds(&out)).expect("JSON output");
    let list = v.as_array().expect("an array");
    assert_eq!(list.len(), 2);
    check_planar2(&list[0], [0.1, 0.2], [0.0, 1.0], [1.0, 0.0]);
    check_planar2(&list[1], [-0.3, 1.2], [-1.0, 0.5], [0.2, -2.0]);
    // Velocities and accelerations may be left out (zero).
    let states = temp_file("states_ok", "q_only.json", r#"[{"q": [0.1, 0.2]}]"#);
    let out = eval_planar2(&["--states", &states]);
    let v: Value = serde_json::from_str(&succeeds(&out)).expect("JSON output");
    check_planar2(&v[0], [0.1, 0.2], [0.0, 0.0], [0.0, 0.0]);
}

/// The value of a friction coefficient as written: a number or a product of numbers and
/// whole powers of numbers (`"1.48e-3 * 62.6111^2"`), optionally quoted.
fn coefficient(text: &str) -> f64 {
    text.trim()
        .trim_matches('"')
        .split('*')
        .map(|factor| match factor.split_once('^') {
            Some((b, e)) => {
                let b: f64 = b.trim().parse().expect("a number");
                b.powi(e.trim().parse().expect("a whole exponent"))
            }
            None => factor.trim().parse::<f64>().expect("a number"),
        })
        .product()
}

/// The `friction: {viscous: Fv, coulomb: Fs}` coefficients of each link, read from the YAML
/// text.
fn friction_numbers(yaml: &str) -> Vec<(f64, f64)> {
    yaml.lines()
        .filter_map(|l| {
            let rest = l.trim().strip_prefix("friction: {")?;
            let inner = &rest[..rest.find('}').expect("closing brace")];
            let mut fv = None;
            let mut fs = None;
            for item in inner.split(',') {
                let (k, v) = item.split_once(':').expect("key: value");
                match k.trim() {
                    "viscous" => fv = Some(coefficient(v)),
                    "coulomb" => fs = Some(coefficient(v)),
                    other => panic!("unexpected friction key `{other}`"),
                }
            }
            Some((fv.unwrap_or(0.0), fs.unwrap_or(0.0)))
        })
        .collect()
}

#[test]
fn friction_adds_viscous_and_coulomb_terms() {
    let yaml = std::fs::read_to_string(root().join("robots/puma560.yaml")).expect("puma560");
    let f = friction_numbers(&yaml);
    assert_eq!(f.len(), 6, "puma560 declares friction on its six joints");
    let q = "0.1,-0.4,0.3,0.2,-0.5,0.6";
    let qd = [0.5, -0.3, 0.0, 2.0, -1.5, 0.25];
    let qd_arg = qd.map(|x| x.to_string()).join(",");
    let base = [
        "eval",
        "robots/puma560.yaml",
        "--q",
        q,
        "--qd",
        &qd_arg,
        "--qdd",
        "1,0,-1,0,1,0",
    ];
    let without: Value = serde_json::from_str(&succeeds(&dyngen(&base))).expect("JSON");
    let mut args = base.to_vec();
    args.push("--friction");
    let with: Value = serde_json::from_str(&succeeds(&dyngen(&args))).expect("JSON");
    let (t0, t1) = (vector(&without, "tau", 6), vector(&with, "tau", 6));
    for i in 0..6 {
        let (fv, fs) = f[i];
        let sgn = if qd[i] > 0.0 {
            1.0
        } else if qd[i] < 0.0 {
            -1.0
        } else {
            0.0
        };
        let want = fv * qd[i] + fs * sgn;
        let got = t1[i] - t0[i];
        assert!(
            (got - want).abs() <= 1e-12 * (1.0 + t0[i].abs()),
            "joint {}: friction {got} vs F_v qd + F_s sgn(qd) = {want}",
            i + 1
        );
    }
    // Friction changes nothing else.
    for k in ["B", "C", "g", "J", "pose"] {
        assert_eq!(with[k], without[k], "`{k}` changed with --friction");
    }
}

#[test]
fn print_planar2() {
    let out = succeeds(&dyngen(&["print", "robots/planar2.yaml"]));
    assert!(out.contains("b11"), "{out}");
    assert!(out.contains("c12"), "{out}");
}

// ---------------------------------------------------------------------------------------------
// Output handling: closed pipes, full disks, overflowing values, outputs that would clobber
// an input, the simulation step cap
// ---------------------------------------------------------------------------------------------

/// A closed pipe (`dyngen … | head -1`) ends the program quietly with status 141, as `cat`
/// killed by SIGPIPE; it used to panic ("failed printing to stdout", status 101).
///
/// The RX90's printed model (about 290 kB) is larger than a pipe's buffer (64 kB on Linux), so
/// the write blocks until the reading end is closed and then fails, however late this thread
/// closes it; planar2's 2 kB fitted in the buffer and the run succeeded when dyngen was quicker.
#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(["print", "robots/rx90.yaml"])
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("dyngen runs");
    // Close the reading end: the write that does not fit in the buffer gets EPIPE.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("dyngen ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "stderr: {stderr}");
    assert!(stderr.is_empty(), "a closed pipe is not an error: {stderr}");
}

/// A full disk on stdout is an error message and status 1, not a panic; a full stderr does
/// not turn an error into a panic either.
#[test]
fn a_full_disk_is_an_error() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full")
    };
    let out = Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(["print", "robots/planar2.yaml"])
        .current_dir(root())
        .stdout(full())
        .output()
        .expect("dyngen runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    has(
        &stderr,
        &["error: cannot write to standard output", "No space left"],
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // The error message itself cannot be written: still status 1, no panic (status 101).
    let out = Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(["print", "no-such-robot.yaml"])
        .current_dir(root())
        .stderr(full())
        .output()
        .expect("dyngen runs");
    assert_eq!(out.status.code(), Some(1));
    // And an output file on a full disk is a write error with its path.
    let out = dyngen(&["generate", "robots/planar2.yaml", "-o", "/dev/full"]);
    has(&fails(&out), &["/dev/full: cannot write file"]);
}

/// A value that overflows f64 is an error naming the entry and the state, for `--q` and for
/// each state of `--states`; it used to print `null` and exit 0.
#[test]
fn eval_overflow_is_an_error_naming_entry_and_state() {
    let err = fails(&eval_planar2(&["--q", "0.1,0.2", "--qd", "1e300,1e300"]));
    has(
        &err,
        &[
            "`tau[0]` is -inf",
            "q = [0.1, 0.2], qd = [1e300, 1e300]",
            "indices from 0",
        ],
    );
    let states = temp_file(
        "eval_overflow",
        "states.json",
        r#"[{"q": [0.1, 0.2]}, {"q": [0.1, 0.2], "qd": [1e300, 1e300]}]"#,
    );
    let err = fails(&eval_planar2(&["--states", &states]));
    has(
        &err,
        &[
            "states.json: state 2: `tau[0]` is -inf",
            "qd = [1e300, 1e300]",
        ],
    );
}

/// The planar2 `--set` arguments as `&str`s appended to `args`.
fn with_planar2_sets<'a>(args: &[&'a str], sets: &'a [String]) -> Vec<&'a str> {
    let mut v = args.to_vec();
    v.extend(sets.iter().map(String::as_str));
    v
}

/// An output path that is the input (by name, through another spelling, a hard link or a
/// symbolic link) or another output is refused and the input is left as it was.
#[test]
fn outputs_never_overwrite_an_input_or_each_other() {
    let src = std::fs::read_to_string(root().join("robots/planar2.yaml")).expect("planar2");
    let robot = temp_file("clobber", "robot.yaml", &src);
    let dir = Path::new(&robot).parent().expect("dir").to_path_buf();
    let other_spelling = dir.join(".").join("robot.yaml");
    let other_spelling = other_spelling.to_str().expect("UTF-8");
    let sets = planar2_set_args();
    for args in [
        vec!["generate", robot.as_str(), "-o", robot.as_str()],
        vec!["generate", robot.as_str(), "-o", other_spelling],
        with_planar2_sets(&["excite", &robot, "-o", &robot], &sets),
        with_planar2_sets(&["simulate", &robot, "--csv", &robot], &sets),
        with_planar2_sets(
            &["simulate", &robot, "--csv", "x.csv", "--plot", &robot],
            &sets,
        ),
    ] {
        let err = fails(&dyngen(&args));
        has(&err, &["is the input file", "refusing to overwrite"]);
        assert_eq!(std::fs::read_to_string(&robot).unwrap(), src, "{args:?}");
    }
    #[cfg(unix)]
    {
        type Link = fn(&Path, &Path) -> std::io::Result<()>;
        let links: [(&str, Link); 2] = [
            ("hard.rs", |a, b| std::fs::hard_link(a, b)),
            ("soft.rs", |a, b| std::os::unix::fs::symlink(a, b)),
        ];
        for (name, link) in links {
            let target = dir.join(name);
            let _ = std::fs::remove_file(&target);
            link(Path::new(&robot), &target).expect("link");
            let err = fails(&dyngen(&[
                "generate",
                &robot,
                "-o",
                target.to_str().unwrap(),
            ]));
            has(&err, &["is the input file"]);
            assert_eq!(std::fs::read_to_string(&robot).unwrap(), src);
        }
    }
    // The same file for two outputs.
    let csv = dir.join("out.csv");
    let csv = csv.to_str().expect("UTF-8");
    let err = fails(&dyngen(&with_planar2_sets(
        &["simulate", &robot, "--csv", csv, "--plot", csv],
        &sets,
    )));
    has(&err, &["`--csv` and `--plot` name the same file"]);
}

/// A run that fails leaves an existing output untouched (outputs are written to a temporary
/// file renamed at the end); a successful one replaces it, with no temporary file left.
#[test]
fn a_failed_run_leaves_existing_outputs_untouched() {
    let csv = temp_file("untouched", "out.csv", "keep me\n");
    let svg = temp_file("untouched", "out.svg", "keep me too\n");
    let sets = planar2_set_args();
    // The first step already overflows.
    let err = fails(&dyngen(&with_planar2_sets(
        &[
            "simulate",
            "robots/planar2.yaml",
            "--qd0",
            "1e200,1e200",
            "--csv",
            &csv,
            "--plot",
            &svg,
        ],
        &sets,
    )));
    has(&err, &["simulation stopped", "non-finite"]);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "keep me\n");
    assert_eq!(std::fs::read_to_string(&svg).unwrap(), "keep me too\n");
    let out = dyngen(&with_planar2_sets(
        &[
            "simulate",
            "robots/planar2.yaml",
            "--duration",
            "0.01",
            "--csv",
            &csv,
            "--plot",
            &svg,
        ],
        &sets,
    ));
    succeeds(&out);
    assert!(std::fs::read_to_string(&csv)
        .unwrap()
        .starts_with("t,q1,q2,"));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let dir = Path::new(&csv).parent().unwrap();
    let names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    // Write failures say so, with the path.
    for bad in ["/nonexistent-dir/x.csv", "/dev/full"] {
        if bad == "/dev/full" && !Path::new(bad).exists() {
            continue;
        }
        let err = fails(&dyngen(&with_planar2_sets(
            &[
                "simulate",
                "robots/planar2.yaml",
                "--duration",
                "0.01",
                "--csv",
                bad,
            ],
            &sets,
        )));
        let want = format!("{bad}: cannot write file");
        has(&err, &[want.as_str()]);
        assert!(!err.contains("cannot read"), "{err}");
    }
}

/// `simulate` refuses more steps than `--max-steps` (default 10 million) before any work,
/// naming the count and the flag; a tiny dt is reported as such, not as a bad duration.
#[test]
fn simulate_caps_its_steps() {
    let csv = temp_file("cap", "out.csv", "");
    let sets = planar2_set_args();
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "robots/planar2.yaml", "--csv", csv.as_str()];
        args.extend_from_slice(extra);
        dyngen(&with_planar2_sets(&args, &sets))
    };
    let err = fails(&run(&["--dt", "1e-9"]));
    has(&err, &["is 1e9 steps", "at most 10000000", "--max-steps"]);
    let err = fails(&run(&["--duration", "1e9"]));
    has(&err, &["is 1e12 steps", "--max-steps"]);
    let err = fails(&run(&["--dt", "1e-300"]));
    has(&err, &["--dt 1e-300 s", "steps", "--max-steps"]);
    assert!(!err.contains("duration must be"), "{err}");
    let err = fails(&run(&["--duration", "0.01", "--max-steps", "5"]));
    has(&err, &["is 1e1 steps", "at most 5"]);
    succeeds(&run(&["--duration", "0.01", "--max-steps", "10"]));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 12);
}

/// `identify` streams the samples file: a long file is read row by row into the QR
/// factorisation, and errors keep their `file:line:col`, including a line that is not UTF-8.
#[test]
fn identify_streams_and_locates_errors() {
    let samples = temp_file("identify", "s.csv", "");
    let sets = planar2_set_args();
    let mut args = vec![
        "excite",
        "robots/planar2.yaml",
        "--duration",
        "30",
        "-o",
        &samples,
    ];
    args.extend(sets.iter().map(String::as_str));
    succeeds(&dyngen(&args));
    let mut args = vec!["identify", "robots/planar2.yaml", "--data", &samples];
    args.extend(sets.iter().map(String::as_str));
    let v: Value = serde_json::from_str(&succeeds(&dyngen(&args))).expect("JSON");
    assert_eq!(
        v["names"].as_array().unwrap().len(),
        v["pib"].as_array().unwrap().len()
    );
    assert!(v["residual"].as_f64().unwrap() < 1e-8, "{v}");
    let mut bytes = std::fs::read(&samples).unwrap();
    bytes.extend_from_slice(b"0,0,0,0,0,0,\xff,0\n");
    let bad = temp_file("identify", "bad.csv", "");
    std::fs::write(&bad, bytes).unwrap();
    let mut args = vec!["identify", "robots/planar2.yaml", "--data", &bad];
    args.extend(sets.iter().map(String::as_str));
    let err = fails(&dyngen(&args));
    has(&err, &["bad.csv:3002:1", "not valid UTF-8"]);
}

/// `generate --fma` writes the products that feed one sum as `fma(x, y, c)` calls of a helper
/// that uses `mul_add` only where the target has FMA; with `--libm` it is refused (core has no
/// stable multiply-add).
#[test]
fn generate_fma() {
    let gen = |extra: &[&str]| {
        let mut args = vec!["generate", "robots/planar2.yaml"];
        args.extend_from_slice(extra);
        let out = dyngen(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    // By default: fused where the compiled target has FMA, chosen inside the code.
    let auto = gen(&[]);
    assert!(auto.contains("fn fma(") && auto.contains("if cfg!(target_feature = \"fma\")"));
    assert!(
        auto.matches("fma(").count() > 10,
        "few fused products:\n{auto}"
    );
    // --fma: mul_add on every target, the same products.
    let always = gen(&["--fma"]);
    assert!(always.contains("fn fma(") && !always.contains("cfg!(target_feature"));
    assert_eq!(always.matches("fma(").count(), auto.matches("fma(").count());
    // --no-fma: plain products and sums; the f32 module and libm have none by default either.
    assert!(!gen(&["--no-fma"]).contains("fma("));
    assert!(!gen(&["--libm"]).contains("fma("));
    assert!(gen(&["--scalar", "f32"]).contains("fn fma(a: f32"));
    let out = dyngen(&["generate", "robots/planar2.yaml", "--fma", "--libm"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--libm"));
    let out = dyngen(&["generate", "robots/planar2.yaml", "--fma", "--no-fma"]);
    assert!(!out.status.success());
}

/// `--scalar generic`: every function generic over `T: dyngen_rt::Real`, constants in f64,
/// and the settings that only mean something for f64/f32 refused.
#[test]
fn generate_generic() {
    let out = dyngen(&[
        "generate",
        "robots/rx90.urdf",
        "--scalar",
        "generic",
        "--runtime",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let src = String::from_utf8_lossy(&out.stdout);
    for want in [
        "pub struct Trig<T = f64>",
        "impl<T: ::dyngen_rt::Real> Trig<T>",
        "pub fn inverse_dynamics<T: ::dyngen_rt::Real>(",
        "pub fn inertia_with<T: ::dyngen_rt::Real>(t: &Trig<T>) -> [[T; N]; N]",
        "pub const Q_MAX: [f64; N]",
        "pub const PI: [f64; P]",
        "T::from_f64(",
        "impl ::dyngen_rt::Model<N> for Robot",
    ] {
        assert!(src.contains(want), "lacks `{want}`");
    }
    assert!(!src.contains("libm") && !src.contains(": f64 ="));
    // Coulomb friction without comparisons (SIMD lanes have none).
    let out = dyngen(&["generate", "robots/puma560.yaml", "--scalar", "generic"]);
    let src = String::from_utf8_lossy(&out.stdout);
    assert!(src.contains("let sgn0: T = qd[0].sgn();") && !src.contains(" > "));
    for (flag, why) in [("--fma", "`--fma`"), ("--libm", "`--libm`")] {
        let out = dyngen(&[
            "generate",
            "robots/planar2.yaml",
            "--scalar",
            "generic",
            flag,
        ]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(why) && err.contains("`--scalar generic`") && !err.contains(" = "),
            "{err}"
        );
    }
}

/// A 7-joint numeric arm prints as computations (a note on stderr says so and names
/// `--expand`); `--expand` prints its closed forms instead.
#[test]
fn long_numeric_chains_print_as_computations_unless_expanded() {
    let path = root().join("robots/panda.yaml");
    let path = path.to_str().expect("utf-8");
    let out = dyngen(&["print", path, "--only", "B,g"]);
    let text = succeeds(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    has(&stderr, &["computation of each part", "`--expand`"]);
    assert!(text.contains("\n  x1 = "), "intermediate values:\n{text}");
    assert!(
        text.contains("\n  b77 = ") && text.contains("\n  g7 = "),
        "{text}"
    );
    let out = dyngen(&["print", path, "--only", "g", "--expand"]);
    let closed = succeeds(&out);
    assert!(!closed.contains("x1 ="), "closed forms:\n{closed}");
    assert!(closed.contains("\n  g7 = "), "{closed}");
    assert!(!String::from_utf8_lossy(&out.stderr).contains("computation of each part"));
}

/// `generate --lang c -o DIR` writes NAME.h and NAME.c (`--lang cpp` NAME.hpp too) with the
/// library's bytes; without `-o`, and with settings C does not take, it says what to change.
#[test]
fn generate_c() {
    let dir = std::env::temp_dir().join(format!("dyngen-cli-c-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().expect("utf-8 temp dir");
    let out = dyngen(&["generate", "robots/puma560.yaml", "--lang", "cpp", "-o", d]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = |f: &str| std::fs::read_to_string(dir.join(f)).expect("written");
    assert!(text("puma560.h").contains("void puma560_inverse_dynamics(const double q[6]"));
    assert!(text("puma560.c").starts_with(
        "/* @generated by dyngen from robots/puma560.yaml — do not edit */\n#include \"puma560.h\""
    ));
    assert!(text("puma560.hpp").contains("namespace puma560 {"));
    let mut conf = dyngen::Config::new();
    conf.lang(dyngen::codegen::Lang::Cpp)
        .source("robots/puma560.yaml");
    let r =
        dyngen::Robot::from_file(common::root().join("robots/puma560.yaml"), &conf).expect("loads");
    let files = dyngen::codegen::generate_c(&r, &conf).expect("C");
    for f in &files {
        assert_eq!(text(&f.name), f.text, "{}", f.name);
    }
    let _ = std::fs::remove_dir_all(&dir);
    let out = dyngen(&["generate", "robots/puma560.yaml", "--lang", "c"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("-o DIR"));
    let out = dyngen(&[
        "generate",
        "robots/puma560.yaml",
        "--lang",
        "c",
        "--scalar",
        "generic",
        "-o",
        d,
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`--scalar generic` does not apply to `--lang c`"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing written on an error");
}
