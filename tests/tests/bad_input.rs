//! Bad input: every class of mistake in a robot description or an evaluation request is
//! reported with the exact `file:line:col`, a message that says what is wrong and a hint on
//! what to change; and mutated versions of every robot in `robots/` never make the loader or
//! the model derivation panic.

use dyngen::model::numeric::{evaluate, State};
use dyngen::Keep;
use dyngen::{Config, Diagnostic, Error, Pos, Robot, SymbolicModel};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::HashSet;
use std::panic::{catch_unwind, AssertUnwindSafe};

const FILE: &str = "arm.yaml";

/// A valid two-link description; the tests edit it and know its line numbers.
const VALID: &str = "name: arm
dh: standard
gravity: [0, -g, 0]
params:
  g: 9.81
  a1: 1
  l1: 0.5
  m1: ~
  I1: ~
links:
  - joint: revolute
    a: a1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [l1 - a1, 0, 0]
    inertia: [0, 0, I1, 0, 0, 0]
  - joint: revolute
    a: 1
    alpha: 0
    d: 0
    theta: 0
    mass: 2
    com: [0.5, 0, 0]
    inertia: [0.1, 0.2, 0.25, 0, 0, 0]
";

/// `VALID` with `from` (which must occur in it) replaced once by `to`.
#[track_caller]
fn edit(from: &str, to: &str) -> String {
    assert!(VALID.contains(from), "test edit `{from}` is not in VALID");
    VALID.replacen(from, to, 1)
}

fn load(text: &str) -> dyngen::Result<Robot> {
    Robot::from_yaml(FILE, text, &Config::new())
}

/// The diagnostic of a description that must be rejected.
#[track_caller]
fn diag(text: &str) -> Diagnostic {
    match load(text) {
        Ok(r) => panic!("expected an error, but `{}` loaded:\n{text}", r.name()),
        Err(Error::Input(d)) => *d,
        Err(e) => panic!("expected an input error with a position, got {e:?}"),
    }
}

/// Asserts the exact position, that the message contains every piece of `msg`, that there is
/// a hint containing every piece of `hint`, and that the rendering is
/// `arm.yaml:line:col: message` followed by `  help: hint`.
#[track_caller]
fn check(d: &Diagnostic, line: u32, col: u32, msg: &[&str], hint: &[&str]) {
    assert_eq!(d.file, FILE, "{d}");
    assert_eq!(d.pos, Some(Pos::new(line, col)), "wrong position for:\n{d}");
    for m in msg {
        assert!(d.message.contains(m), "message lacks `{m}`:\n{d}");
    }
    let h = d
        .hint
        .as_deref()
        .unwrap_or_else(|| panic!("no hint in:\n{d}"));
    assert!(!h.trim().is_empty(), "empty hint in:\n{d}");
    for m in hint {
        assert!(h.contains(m), "hint lacks `{m}`:\n{d}");
    }
    let shown = d.to_string();
    let head = format!("{FILE}:{line}:{col}: {}", d.message);
    assert!(shown.starts_with(&head), "{shown}");
    assert!(shown.contains("\n  help: "), "{shown}");
}

#[test]
fn the_valid_document_loads() {
    let r = load(VALID).expect("VALID loads");
    assert_eq!(r.n(), 2);
    let m = SymbolicModel::new(&r);
    assert_eq!(m.b.len(), 2);
}

#[test]
fn yaml_syntax_error() {
    // The unclosed list runs on into the next line, where the parser notices the `:`.
    let d = diag(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0, 0"));
    check(
        &d,
        18,
        12,
        &["YAML syntax error"],
        &["every bracket and quote is closed"],
    );

    let d = diag(&edit("  a1: 1", "  a1: 'x"));
    check(
        &d,
        6,
        7,
        &["YAML syntax error", "unclosed quote"],
        &["quote"],
    );

    // The scanner notices the tab while reading `revolute` on the line before; the
    // diagnostic points at the tab itself.
    let d = diag(&edit("    a: a1", "\ta: a1"));
    check(
        &d,
        12,
        1,
        &["YAML syntax error", "tab"],
        &["tabs", "spaces"],
    );
    let d = diag(&edit("    a: a1", "  \t  a: a1"));
    check(&d, 12, 3, &["YAML syntax error", "tab"], &["tabs"]);

    let d = diag(&edit("  a1: 1", "  a1: *one"));
    check(
        &d,
        6,
        7,
        &["invalid YAML", "alias references unknown anchor"],
        &["anchors (`&name`) must come before their aliases"],
    );
}

#[test]
fn unknown_key_at_the_top_level() {
    let d = diag(&edit("gravity:", "gravty:"));
    check(
        &d,
        3,
        1,
        &["unknown key `gravty` at the top level"],
        &["did you mean `gravity`?", "`links`"],
    );

    let d = diag(&edit("links:", "joints:"));
    check(
        &d,
        10,
        1,
        &["unknown key `joints`"],
        &["did you mean `links`?"],
    );
}

#[test]
fn unknown_key_in_a_link() {
    let d = diag(&edit("    mass: m1", "    mas: m1"));
    check(
        &d,
        16,
        5,
        &["unknown key `mas` in link 1"],
        &["did you mean `mass`?", "`inertia`"],
    );

    let d = diag(&edit("    inertia: [0.1, 0.2", "    inertai: [0.1, 0.2"));
    check(
        &d,
        26,
        5,
        &["unknown key `inertai` in link 2"],
        &["did you mean `inertia`?"],
    );

    // Nothing close: the valid keys are listed, with no guess.
    let d = diag(&edit("    d: 0\n", "    offset: 0\n"));
    check(&d, 14, 5, &["unknown key `offset` in link 1"], &["`theta`"]);
    assert!(!d.hint.unwrap().contains("did you mean"));
}

#[test]
fn missing_key() {
    let d = diag(&edit("    a: a1\n", ""));
    check(&d, 11, 3, &["missing key `a` in link 1"], &["a: 0"]);

    let d = diag(&edit("    inertia: [0.1, 0.2, 0.25, 0, 0, 0]\n", ""));
    check(
        &d,
        19,
        3,
        &["missing key `inertia` in link 2"],
        &["inertia: [0, 0, I2, 0, 0, 0]"],
    );

    let d = diag(&edit("dh: standard\n", ""));
    check(
        &d,
        1,
        1,
        &["missing key `dh` at the top level"],
        &["dh: standard", "dh: modified"],
    );
}

#[test]
fn wrong_type() {
    let d = diag(&edit("    a: a1", "    a: [a1]"));
    check(
        &d,
        12,
        8,
        &["expected an expression (a number or a string) for `a` in link 1, found a list"],
        &["write a number"],
    );

    let d = diag(&edit("gravity: [0, -g, 0]", "gravity: 9.81"));
    check(
        &d,
        3,
        10,
        &["expected a list of 3 expressions for `gravity`, found the number `9.81`"],
        &["[0, 0, -g]"],
    );

    let d = diag(&edit(
        "    inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "    inertia: [0.1, 0.2, 0.25, 0, 0, 0]\n    inertia_check: no",
    ));
    check(
        &d,
        27,
        20,
        &["expected `true` or `false` for `inertia_check` in link 2"],
        &["inertia_check: false"],
    );

    let d = diag(&edit("  - joint: revolute\n    a: 1", "  - 5\n    a: 1"));
    assert!(d.message.starts_with("YAML syntax error"), "{d}");
    let d = diag(&edit("links:\n", "links: 3\n").replace("  - joint", "x_joint"));
    assert!(d.pos.is_some(), "{d}");
}

#[test]
fn unknown_symbol_in_an_expression() {
    let d = diag(&edit("mass: m1", "mass: m3"));
    check(
        &d,
        16,
        11,
        &["unknown symbol `m3` in `mass` of link 1"],
        &["params:", "m3: ~"],
    );

    // Inside a longer expression the column is that of the symbol.
    let d = diag(&edit("mass: m1", "mass: 2*m1 + m3"));
    check(&d, 16, 18, &["unknown symbol `m3`"], &["m3: ~"]);

    // In a quoted string the quote is skipped: `"` is column 11, `b1` column 17.
    let d = diag(&edit("com: [l1 - a1, 0, 0]", "com: [\"l1 - b1\", 0, 0]"));
    check(
        &d,
        17,
        17,
        &["unknown symbol `b1` in `com` of link 1"],
        &["b1: ~"],
    );
    let d = diag(&edit("com: [l1 - a1, 0, 0]", "com: ['l1 - b1', 0, 0]"));
    check(&d, 17, 17, &["unknown symbol `b1`"], &["b1: ~"]);

    // In gravity and in a parameter value.
    let d = diag(&edit("gravity: [0, -g, 0]", "gravity: [0, -gg, 0]"));
    check(&d, 3, 15, &["unknown symbol `gg` in `gravity`"], &["gg: ~"]);
    let d = diag(&edit("  l1: 0.5", "  l1: 0.5*b1"));
    check(
        &d,
        7,
        11,
        &["unknown symbol `b1` in the value of `l1`"],
        &["b1: ~"],
    );
}

#[test]
fn unknown_symbol_position_across_lines_and_escapes() {
    // An expression continued on the next line (plain and double-quoted).
    let d = diag(&edit("mass: m1", "mass: m1 +\n      m3"));
    check(&d, 17, 7, &["unknown symbol `m3`"], &["m3: ~"]);
    let d = diag(&edit("mass: m1", "mass: \"m1 +\n      m3\""));
    check(&d, 17, 7, &["unknown symbol `m3`"], &["m3: ~"]);
    // An escaped line break in a double-quoted string.
    let d = diag(&edit("mass: m1", "mass: \"m1 + \\\n      m3\""));
    check(&d, 17, 7, &["unknown symbol `m3`"], &["m3: ~"]);
    // A literal block scalar.
    let d = diag(&edit("mass: m1", "mass: |\n      m1 +\n        m3"));
    check(&d, 18, 9, &["unknown symbol `m3`"], &["m3: ~"]);
    // An escape sequence takes several columns for one character.
    let d = diag(&edit("mass: m1", "mass: \"m1 +\\tm3\""));
    check(&d, 16, 18, &["unknown symbol `m3`"], &["m3: ~"]);
    // A doubled quote in a single-quoted string is one `'` of the value, which is not allowed.
    let d = diag(&edit("mass: m1", "mass: 'm1 + m3 + '''"));
    check(
        &d,
        16,
        22,
        &["unexpected character `'` in `mass` of link 1"],
        &["+ - * / ^"],
    );
    let d = diag(&edit("mass: m1", "mass: 'm1 + '' + m3'"));
    check(&d, 16, 17, &["unexpected character `'`"], &["+ - * / ^"]);
    // Windows line ends and a byte order mark change nothing.
    let text = format!(
        "\u{feff}{}",
        edit("mass: m1", "mass: m1 + m3").replace('\n', "\r\n")
    );
    check(&diag(&text), 16, 16, &["unknown symbol `m3`"], &["m3: ~"]);
    // A lone carriage return ends a line, for YAML and for the diagnostics alike.
    let text =
        edit("name: arm", "name: arm\ndescription: \"two\rlinks\"").replace("mass: m1", "mass: m3");
    check(&diag(&text), 18, 11, &["unknown symbol `m3`"], &["m3: ~"]);
    let text =
        edit("name: arm", "name: arm\ndescription: \"two\rlinks\"").replace("    a: a1\n", "");
    check(
        &diag(&text),
        13,
        3,
        &["missing key `a` in link 1"],
        &["a: 0"],
    );
    // An alias is reported where it is used.
    let d = diag(
        &edit("name: arm", "name: arm\ndescription: &D \"m1 + m3\"")
            .replace("mass: m1", "mass: *D"),
    );
    check(&d, 17, 11, &["unknown symbol `m3`"], &["m3: ~"]);
}

#[test]
fn unknown_symbol_that_is_declared_later_or_reserved() {
    // A parameter's value may only use parameters declared before it.
    let d = diag(&edit("  a1: 1", "  a1: 2*l1"));
    check(
        &d,
        6,
        9,
        &["unknown symbol `l1` in the value of `a1`"],
        &["line 7", "before"],
    );
    // Joint variables are not written in the description.
    let d = diag(&edit(
        "    theta: 0\n    mass: m1",
        "    theta: q1\n    mass: m1",
    ));
    check(
        &d,
        15,
        12,
        &["unknown symbol `q1` in `theta` of link 1"],
        &["model variable"],
    );
}

#[test]
fn unsupported_joint_type() {
    let d = diag(&edit(
        "  - joint: revolute\n    a: 1",
        "  - joint: spherical\n    a: 1",
    ));
    check(
        &d,
        19,
        12,
        &["unsupported joint type `spherical` in link 2"],
        &["`revolute`, `prismatic`"],
    );
}

#[test]
fn wrong_vector_sizes() {
    let d = diag(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0]"));
    check(
        &d,
        17,
        10,
        &["`com` in link 1 has 2 entries, expected 3"],
        &["[x, y, z]"],
    );

    let d = diag(&edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [0.1, 0.2, 0.25, 0, 0]",
    ));
    check(
        &d,
        26,
        14,
        &["`inertia` in link 2 has 5 entries, expected 6"],
        &["[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]"],
    );

    let d = diag(&format!(
        "{VALID}base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]\n"
    ));
    check(
        &d,
        27,
        7,
        &["`base` has 3 rows, expected 4"],
        &["4 rows of 4"],
    );

    let d = diag(&format!(
        "{VALID}tool:\n  - [1, 0, 0, 0]\n  - [0, 1, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n"
    ));
    check(
        &d,
        29,
        5,
        &["row 2 of `tool` has 3 entries, expected 4"],
        &["4 rows of 4"],
    );

    let d = diag(&edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [[1, 0, 0], [0, 1, 0]]",
    ));
    check(
        &d,
        26,
        14,
        &["`inertia` in link 2 has 2 rows, expected 3"],
        &["3 rows of 3"],
    );
}

#[test]
fn negative_mass() {
    let d = diag(&edit("mass: 2", "mass: -2"));
    check(
        &d,
        24,
        11,
        &["negative mass -2 of link 2"],
        &["zero or positive"],
    );
    // Through a parameter, or an expression: still at the mass.
    let d = diag(&edit("  m1: ~", "  m1: -1.5"));
    check(
        &d,
        16,
        11,
        &["negative mass -1.5 of link 1"],
        &["zero or positive"],
    );
    let d = diag(&edit("mass: 2", "mass: \"1 - 3\""));
    check(
        &d,
        24,
        12,
        &["negative mass -2 of link 2"],
        &["zero or positive"],
    );
    // Zero is allowed.
    assert!(load(&edit("mass: 2", "mass: 0")).is_ok());
}

#[test]
fn numeric_inertia_not_positive_semi_definite() {
    // [[1, 2, 0], [2, 1, 0], [0, 0, 1]] has the eigenvalue −1.
    let d = diag(&edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [1, 1, 1, 2, 0, 0]",
    ));
    check(
        &d,
        26,
        14,
        &["`inertia` of link 2 is not positive semi-definite", "-1.0"],
        &["products of inertia", "inertia_check: false"],
    );
    let d = diag(&edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia:\n      - [1, 0, 0]\n      - [0, -1, 0]\n      - [0, 0, 1]",
    ));
    check(
        &d,
        27,
        7,
        &["`inertia` of link 2 is not positive semi-definite"],
        &["inertia_check: false"],
    );
}

/// The same tolerance as URDF's: a principal moment negative by round-off (here −1e-12, within
/// 1e-9 of the largest) is clamped to 0 with one warning, as the URDF reader does; beyond it,
/// an error.
#[test]
fn numeric_inertia_with_a_round_off_negative_moment_is_clamped() {
    let text = edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [0.3, 0.3, -1e-12, 0, 0, 0]",
    );
    let r = load(&text).expect("a round-off negative moment is accepted");
    let clamped: Vec<&String> = r
        .warnings()
        .iter()
        .filter(|w| w.contains("clamped"))
        .collect();
    assert_eq!(clamped.len(), 1, "{:?}", r.warnings());
    assert!(clamped[0].starts_with("arm.yaml:26:14:"), "{}", clamped[0]);
    assert!(clamped[0].contains("-1.000e-12"), "{}", clamped[0]);
    let ic = r.links()[1].inertia_com().expect("numeric mass");
    let num = |p: &dyngen::Poly| p.as_constant().expect("numeric").to_f64();
    assert!(
        num(&ic[2][2]).abs() < 1e-24,
        "I_zz raised to 0: {}",
        num(&ic[2][2])
    );
    assert!(
        (num(&ic[0][0]) - (0.3 + 1e-12)).abs() < 1e-16,
        "{}",
        num(&ic[0][0])
    );
    let beyond = edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [0.3, 0.3, -1e-6, 0, 0, 0]",
    );
    let e = load(&beyond).expect_err("beyond round-off");
    assert!(e.to_string().contains("not positive semi-definite"), "{e}");
}

#[test]
fn numeric_inertia_breaking_the_triangle_inequality_is_a_warning() {
    let bad = edit(
        "inertia: [0.1, 0.2, 0.25, 0, 0, 0]",
        "inertia: [1, 1, 3, 0, 0, 0]",
    );
    // Positive semi-definite, but no rigid body has these moments: accepted with a warning
    // that names the place and the opt-out (the course's planar links are such tensors).
    let r = load(&bad).expect("a triangle-inequality violation is only a warning");
    assert_eq!(r.warnings().len(), 1, "{:?}", r.warnings());
    let w = &r.warnings()[0];
    for piece in [
        "arm.yaml:26:14:",
        "`inertia` of link 2 breaks the triangle inequality",
        "< 3.0",
        "inertia_check: false",
    ] {
        assert!(w.contains(piece), "warning lacks `{piece}`: {w}");
    }
    let ok = bad.replace(
        "inertia: [1, 1, 3, 0, 0, 0]",
        "inertia: [1, 1, 3, 0, 0, 0]\n    inertia_check: false",
    );
    let r = load(&ok).expect("inertia_check: false accepts the tensor");
    assert!(r.warnings().is_empty(), "{:?}", r.warnings());
    assert_eq!(
        r.links()[1].inertia_com().unwrap()[2][2],
        r.formula("3").unwrap()
    );
    let _ = SymbolicModel::new(&r);
}

#[test]
fn reserved_parameter_name() {
    for (name, col) in [("c1", 3), ("q2", 3), ("qd1", 3), ("pi", 3), ("sgn", 3)] {
        let d = diag(&edit("  a1: 1", &format!("  {name}: 1")));
        check(
            &d,
            6,
            col,
            &[&format!("parameter name `{name}` is reserved")],
            &["rename the parameter"],
        );
    }
    // The displacement of a prismatic joint is a model variable too.
    let d = diag(&edit("  I1: ~", "  I1: ~\n  d2: 0.3").replace(
        "  - joint: revolute\n    a: 1",
        "  - joint: prismatic\n    a: 1",
    ));
    check(
        &d,
        10,
        3,
        &["parameter `d2` clashes with the variable of prismatic joint 2"],
        &["rename the parameter"],
    );
}

#[test]
fn division_by_a_symbol() {
    let d = diag(&edit("mass: m1", "mass: 1/m1"));
    check(
        &d,
        16,
        13,
        &["division by an expression that is not a number in `mass` of link 1"],
        &["division by constants"],
    );
    // Inside quotes, after other terms.
    let d = diag(&edit(
        "com: [l1 - a1, 0, 0]",
        "com: [\"l1 + 2/(m1 + 1)\", 0, 0]",
    ));
    check(
        &d,
        17,
        19,
        &["division by an expression that is not a number"],
        &["multiply"],
    );
    // Division by a parameter with a value is division by a number; by zero it is not.
    assert!(load(&edit("mass: m1", "mass: m1/a1")).is_ok());
    let d = diag(&edit("mass: m1", "mass: m1/(a1 - 1)"));
    check(&d, 16, 14, &["division by zero"], &[]);
}

#[test]
fn duplicate_key() {
    let d = diag(&edit("    d: 0\n", "    d: 0\n    d: 1\n"));
    check(
        &d,
        15,
        5,
        &["duplicate key `d` in link 1"],
        &["line 14", "keep only one"],
    );
    let d = diag(&format!("{VALID}dh: modified\n"));
    check(
        &d,
        27,
        1,
        &["duplicate key `dh` at the top level"],
        &["line 2"],
    );
    let d = diag(&edit("  l1: 0.5", "  l1: 0.5\n  a1: 2"));
    check(
        &d,
        8,
        3,
        &["duplicate parameter `a1`"],
        &["line 6", "keep only one"],
    );
}

// ---------------------------------------------------------------------------------------------
// Evaluation requests
// ---------------------------------------------------------------------------------------------

/// `VALID` with every parameter given a value.
fn numeric_robot() -> Robot {
    load(
        &edit("  m1: ~\n  I1: ~", "  m1: 1\n  I1: 0.1")
            .replace("[0, 0, I1, 0, 0, 0]", "[0.1, 0.1, I1, 0, 0, 0]"),
    )
    .expect("numeric robot loads")
}

#[track_caller]
fn invalid(e: dyngen::Result<impl std::fmt::Debug>) -> String {
    match e {
        Err(Error::Request(m)) => m,
        other => panic!("expected Error::Request, got {other:?}"),
    }
}

#[test]
fn eval_states_of_the_wrong_length() {
    let r = numeric_robot();
    let m = SymbolicModel::new(&r);
    let p = r.param_values(&[]).unwrap();
    let st = |q: &[f64], qd: &[f64], qdd: &[f64]| State {
        q: q.to_vec(),
        qd: qd.to_vec(),
        qdd: qdd.to_vec(),
    };
    let msg = invalid(evaluate(&r, &m, &p, &st(&[0.1], &[], &[]), false));
    assert!(
        msg.contains("`q` has 1 values but the robot has 2 joints") && msg.contains("give 2"),
        "{msg}"
    );
    let msg = invalid(evaluate(&r, &m, &p, &st(&[], &[], &[]), false));
    assert!(msg.contains("`q` has 0 values"), "{msg}");
    let msg = invalid(evaluate(
        &r,
        &m,
        &p,
        &st(&[0.0, 0.0], &[1.0, 2.0, 3.0], &[]),
        false,
    ));
    assert!(
        msg.contains("`qd` has 3 values but the robot has 2 joints"),
        "{msg}"
    );
    let msg = invalid(st(&[0.0, 0.0], &[], &[1.0]).validated(2));
    assert!(msg.contains("`qdd` has 1 values"), "{msg}");
    // Missing velocities and accelerations are zero.
    let ok = st(&[0.1, 0.2], &[], &[]).validated(2).unwrap();
    assert_eq!((ok.qd, ok.qdd), (vec![0.0; 2], vec![0.0; 2]));
    assert!(evaluate(&r, &m, &p, &st(&[0.1, 0.2], &[], &[]), false).is_ok());
}

#[test]
fn eval_states_with_non_finite_values() {
    let r = numeric_robot();
    let m = SymbolicModel::new(&r);
    let p = r.param_values(&[]).unwrap();
    let cases: [(State, &str); 4] = [
        (
            State {
                q: vec![0.0, f64::NAN],
                ..State::default()
            },
            "`q[2]` is NaN",
        ),
        (
            State {
                q: vec![0.0, 0.0],
                qd: vec![f64::INFINITY, 0.0],
                ..State::default()
            },
            "`qd[1]` is inf",
        ),
        (
            State {
                q: vec![0.0, 0.0],
                qdd: vec![0.0, f64::NEG_INFINITY],
                ..State::default()
            },
            "`qdd[2]` is -inf",
        ),
        (
            State {
                q: vec![f64::NAN, f64::NAN],
                qd: vec![f64::NAN, 0.0],
                ..State::default()
            },
            "`q[1]` is NaN",
        ),
    ];
    for (s, want) in cases {
        let msg = invalid(evaluate(&r, &m, &p, &s, true));
        assert!(msg.contains(want), "`{msg}` lacks `{want}`");
        assert!(msg.contains("every value must be a finite number"), "{msg}");
        assert_eq!(invalid(s.validated(2)), msg);
    }
}

#[test]
fn set_of_an_unknown_parameter() {
    let r = numeric_robot();
    let msg = invalid(r.param_values(&[("zz".to_string(), 1.0)]));
    assert!(msg.contains("a value for `zz`"), "{msg}");
    assert!(
        !msg.contains("--"),
        "library errors name no command-line flag: {msg}"
    );
    assert!(msg.contains("has no parameter `zz`"), "{msg}");
    assert!(msg.contains("arm.yaml"), "{msg}");
    assert!(msg.contains("g, a1, l1, m1, I1"), "{msg}");
    // A known one is fine and overrides the file's value.
    let p = r.param_values(&[("g".to_string(), 1.0)]).unwrap();
    let g = r.params().iter().find(|p| p.name == "g").unwrap();
    assert_eq!(p[&g.var], 1.0);
}

fn planar2() -> (Robot, SymbolicModel) {
    let path = format!("{}/../robots/planar2.yaml", env!("CARGO_MANIFEST_DIR"));
    let r = Robot::from_file(path, &Config::new()).expect("planar2 loads");
    let m = SymbolicModel::new(&r);
    (r, m)
}

#[test]
fn free_symbol_left_unset_in_eval() {
    let (r, m) = planar2();
    let s = State {
        q: vec![0.1, 0.2],
        qd: vec![0.0, 1.0],
        qdd: vec![1.0, 0.0],
    };
    let names: Vec<String> = r.params().iter().map(|p| p.name.clone()).collect();
    let p = r.param_values(&[]).unwrap();
    match evaluate(&r, &m, &p, &s, false) {
        Err(Error::Unbound(name)) => {
            assert!(names.contains(&name), "`{name}` is not a parameter");
            let shown = Error::Unbound(name.clone()).to_string();
            // The library names the description; the CLI adds `--set` (dyngen-cli's tests).
            assert!(
                shown.contains("`params:`") && !shown.contains("--set"),
                "{shown}"
            );
        }
        other => panic!("expected Error::Unbound, got {other:?}"),
    }
    // With every parameter but one set, the error names that one.
    for missing in &names {
        let set: Vec<(String, String)> = names
            .iter()
            .filter(|n| *n != missing)
            .map(|n| (n.clone(), "0.5".to_string()))
            .collect();
        let path = format!("{}/../robots/planar2.yaml", env!("CARGO_MANIFEST_DIR"));
        let r = Robot::from_file(path, &{
            let mut conf = Config::new();
            conf.keep(Keep::None);
            for (n, v) in set {
                conf.value(n, v);
            }
            conf
        })
        .unwrap();
        let m = SymbolicModel::new(&r);
        let p = r.param_values(&[]).unwrap();
        match evaluate(&r, &m, &p, &s, false) {
            Err(Error::Unbound(name)) => assert_eq!(&name, missing),
            other => panic!("`{missing}` unset: expected Error::Unbound, got {other:?}"),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Mutation fuzzing of every robot in robots/
// ---------------------------------------------------------------------------------------------

/// Keys of the robot format, used when renaming keys.
const KEYS: &[&str] = &[
    "name",
    "description",
    "source",
    "dh",
    "gravity",
    "params",
    "links",
    "base",
    "tool",
    "joint",
    "a",
    "alpha",
    "d",
    "theta",
    "mass",
    "com",
    "inertia",
    "friction",
    "motor",
    "inertia_check",
    "viscous",
    "coulomb",
    "gear_ratio",
];

/// Characters inserted at random.
const INSERTS: &[char] = &[
    ':', '-', '[', ']', '{', '}', ',', '#', '&', '*', '!', '|', '>', '\'', '"', '\t', '\n', ' ',
    '~', '?', '%', '@', '`', '\\', '/', '^', '(', ')', '+', 'é', '\u{feff}', '\r', '0', '1', '.',
    'e', 'x', '_',
];

/// Replacement numbers (as text).
const NUMBERS: &[&str] = &[
    "0", "1", "-1", "0.5", "-0.25", "1e-3", "2.5e+2", "-1e-12", "1e300", "1e999", "1e-999", "100",
    "3.14159", ".5", "1_000", "0x1F", "-0", "1.", "1e400", "1e5000", "-.inf", ".nan", "90deg",
    "-90deg", "pi/2", "2*pi", "1/3",
];

/// Replacement identifiers that are model variables or constants.
const SPECIAL_NAMES: &[&str] = &[
    "pi", "q1", "c1", "s12", "qd1", "qdd2", "h1", "sgn", "deg", "true", "null", "~", "d1", "d2",
];

fn robot_files() -> Vec<(String, String)> {
    let paths = dyngen_tests::robot_paths();
    assert!(paths.len() >= 8, "robots/ holds the example robots");
    paths
        .iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(p).expect("readable"))
        })
        .collect()
}

/// Byte spans of the numbers in `text` (digits not part of an identifier).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !ident(b[i - 1])) {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
                let mut k = j + 1;
                if k < b.len() && (b[k] == b'-' || b[k] == b'+') {
                    k += 1;
                }
                if k < b.len() && b[k].is_ascii_digit() {
                    while k < b.len() && b[k].is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            if j == b.len() || !(b[j].is_ascii_alphabetic() || b[j] == b'_') {
                out.push((start, j));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte spans of the mapping keys in `text` (`key:` at the start of a line, after `- `, or
/// after `{` / `, ` in a flow mapping).
fn key_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if (b[i].is_ascii_alphabetic() || b[i] == b'_')
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric())
        {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            let before = text[..i].trim_end_matches(' ');
            let starts = before.is_empty()
                || before.ends_with('\n')
                || before.ends_with('-')
                || before.ends_with('{')
                || before.ends_with(',');
            if starts && text[j..].starts_with(':') {
                out.push((i, j));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The parameter names declared in `text` (lines `  name:` under `params:`).
fn declared_params(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if line.starts_with("params:") {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with(' ') && !line.trim().is_empty() && !line.starts_with('#') {
                break;
            }
            if let Some((k, _)) = line.trim().split_once(':') {
                if !k.starts_with('#') {
                    out.push(k.to_string());
                }
            }
        }
    }
    out
}

fn random_identifier(rng: &mut StdRng, params: &[String]) -> String {
    match rng.gen_range(0..3) {
        0 if !params.is_empty() => params[rng.gen_range(0..params.len())].clone(),
        1 => SPECIAL_NAMES[rng.gen_range(0..SPECIAL_NAMES.len())].to_string(),
        _ => {
            let len = rng.gen_range(1..6);
            (0..len)
                .map(|k| {
                    let set: &[u8] = if k == 0 {
                        b"abcdefghijklmnopqrstuvwxyzIFm_"
                    } else {
                        b"abcxyz0123456789_"
                    };
                    set[rng.gen_range(0..set.len())] as char
                })
                .collect()
        }
    }
}

fn replace_span(text: &str, (a, b): (usize, usize), with: &str) -> String {
    format!("{}{with}{}", &text[..a], &text[b..])
}

/// One random mutation of `text`. Positions are mostly taken outside comment lines, where a
/// change means something.
fn mutate(rng: &mut StdRng, text: &str, params: &[String]) -> String {
    let chars: Vec<char> = text.chars().collect();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let is_content = |l: &str| !l.trim_start().starts_with('#') && !l.trim().is_empty();
    let content_lines: Vec<usize> = (0..lines.len()).filter(|&i| is_content(lines[i])).collect();
    let content_chars: Vec<usize> = {
        let mut out = Vec::new();
        let mut at = 0;
        for l in &lines {
            let n = l.chars().count();
            if is_content(l) {
                out.extend(at..at + n);
            }
            at += n;
        }
        out
    };
    let pick = |rng: &mut StdRng, n: usize| if n == 0 { 0 } else { rng.gen_range(0..n) };
    let spot = |rng: &mut StdRng, all: usize, content: &[usize]| {
        if content.is_empty() || rng.gen_bool(0.15) {
            pick(rng, all)
        } else {
            content[pick(rng, content.len())]
        }
    };
    match rng.gen_range(0..10) {
        // Delete a character.
        0 => {
            let i = spot(rng, chars.len(), &content_chars);
            chars
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, c)| c)
                .collect()
        }
        // Duplicate a character.
        1 => {
            let i = spot(rng, chars.len(), &content_chars);
            let mut out = chars.clone();
            if let Some(&c) = chars.get(i) {
                out.insert(i, c);
            }
            out.into_iter().collect()
        }
        // Insert a character.
        2 => {
            let i = spot(rng, chars.len() + 1, &content_chars);
            let mut out = chars.clone();
            out.insert(i.min(out.len()), INSERTS[pick(rng, INSERTS.len())]);
            out.into_iter().collect()
        }
        // Delete a line.
        3 => {
            let i = spot(rng, lines.len(), &content_lines);
            lines
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, l)| *l)
                .collect()
        }
        // Duplicate a line.
        4 => {
            let i = spot(rng, lines.len(), &content_lines);
            let mut out = lines.clone();
            if let Some(&l) = lines.get(i) {
                out.insert(i, l);
            }
            out.concat()
        }
        // Swap two lines.
        5 => {
            let i = spot(rng, lines.len(), &content_lines);
            let j = spot(rng, lines.len(), &content_lines);
            let mut out = lines.clone();
            if i < out.len() && j < out.len() {
                out.swap(i, j);
            }
            out.concat()
        }
        // Replace a number with another number.
        6 => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let s = spans[pick(rng, spans.len())];
            let with = if rng.gen_bool(0.5) {
                NUMBERS[pick(rng, NUMBERS.len())].to_string()
            } else {
                format!("{}", rng.gen_range(-10.0..10.0f64))
            };
            replace_span(text, s, &with)
        }
        // Replace a number with an identifier.
        7 => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let s = spans[pick(rng, spans.len())];
            replace_span(text, s, &random_identifier(rng, params))
        }
        // Change a key name.
        8 => {
            let spans = key_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (a, b) = spans[pick(rng, spans.len())];
            let key = &text[a..b];
            let with = match rng.gen_range(0..4) {
                0 => KEYS[pick(rng, KEYS.len())].to_string(),
                1 => key.to_uppercase(),
                2 if key.len() > 1 => {
                    let mut k: Vec<char> = key.chars().collect();
                    let i = pick(rng, k.len() - 1);
                    k.swap(i, i + 1);
                    k.into_iter().collect()
                }
                _ => random_identifier(rng, params),
            };
            replace_span(text, (a, b), &with)
        }
        // Truncate.
        _ => {
            let i = spot(rng, chars.len() + 1, &content_chars);
            chars[..i.min(chars.len())].iter().collect()
        }
    }
}

/// A key identifying what `SymbolicModel::new` depends on, to derive each distinct model only once.
fn model_key(r: &Robot) -> String {
    format!(
        "{:?}",
        (
            r.convention(),
            &r.links(),
            &r.gravity(),
            &r.base(),
            &r.tool(),
            &r.const_angles(),
            r.params().len()
        )
    )
}

/// Mutates `file` `cases` times (one to three mutations each) and checks that loading never
/// panics, that every error is positioned inside the text, and that deriving the model of
/// whatever loads never panics.
fn fuzz_file(name: &str, original: &str, cases: usize, seed: u64) -> (usize, usize) {
    let mut rng = StdRng::seed_from_u64(seed);
    let params = declared_params(original);
    let mut seen = HashSet::new();
    let (mut ok, mut err) = (0, 0);
    for case in 0..cases {
        let mut text = original.to_string();
        for _ in 0..[1, 1, 1, 2, 2, 3][rng.gen_range(0..6)] {
            text = mutate(&mut rng, &text, &params);
        }
        let label = format!("fuzz/{name}");
        let loaded = catch_unwind(AssertUnwindSafe(|| {
            Robot::from_yaml(&label, &text, &Config::new())
        }))
        .unwrap_or_else(|_| {
            panic!("{name} case {case}: Robot::from_yaml panicked on this input:\n{text}")
        });
        match loaded {
            Ok(r) => {
                ok += 1;
                if r.n() <= 8 && seen.insert(model_key(&r)) {
                    catch_unwind(AssertUnwindSafe(|| SymbolicModel::new(&r))).unwrap_or_else(|_| {
                        panic!("{name} case {case}: SymbolicModel::new panicked on this input:\n{text}")
                    });
                }
            }
            Err(Error::Input(d)) => {
                err += 1;
                let ctx = || format!("{name} case {case}:\n{text}\n--> {d}");
                assert_eq!(d.file, label, "{}", ctx());
                assert!(!d.message.trim().is_empty(), "empty message: {}", ctx());
                assert!(
                    d.hint.as_deref().is_some_and(|h| !h.trim().is_empty()),
                    "no hint: {}",
                    ctx()
                );
                let p = d.pos.unwrap_or_else(|| panic!("no position: {}", ctx()));
                // Lines as YAML counts them: `\r\n`, `\n` and a lone `\r` end a line.
                let yaml_lines = text.replace("\r\n", "\n").replace('\r', "\n");
                let lines: Vec<&str> = yaml_lines.split('\n').collect();
                assert!(
                    p.line >= 1 && p.line as usize <= lines.len() + 1 && p.col >= 1,
                    "position {p:?} outside the text: {}",
                    ctx()
                );
                if let Some(line) = lines.get(p.line as usize - 1) {
                    let width = line.trim_start_matches('\u{feff}').chars().count();
                    assert!(
                        p.col as usize <= width + 1,
                        "column {} past the end of line {}: {}",
                        p.col,
                        p.line,
                        ctx()
                    );
                }
            }
            Err(e) => panic!("{name} case {case}: expected an input error, got {e}:\n{text}"),
        }
    }
    (ok, err)
}

/// Cases per robot file: fewer for the robots whose model takes long to derive.
fn cases_for(name: &str) -> usize {
    match name {
        "panda.yaml" => 120,
        "puma560.yaml" | "rx90.yaml" | "ur5.yaml" => 300,
        _ => 400,
    }
}

fn fuzz(select: impl Fn(&str) -> bool) -> usize {
    let mut total = 0;
    for (k, (name, text)) in robot_files().into_iter().enumerate() {
        if !select(&name) {
            continue;
        }
        let cases = cases_for(&name);
        let (ok, err) = fuzz_file(&name, &text, cases, 0x5eed_0000 + k as u64);
        assert!(ok > 0 && err > 0, "{name}: {ok} loaded, {err} rejected");
        total += cases;
    }
    total
}

/// Robots whose models are cheap; the others run in a second test, in parallel.
fn is_small(name: &str) -> bool {
    !matches!(
        name,
        "panda.yaml" | "puma560.yaml" | "rx90.yaml" | "ur5.yaml"
    )
}

#[test]
fn mutated_robots_never_panic_small() {
    let n = fuzz(is_small);
    assert!(n >= 1200, "{n} cases");
}

#[test]
fn mutated_robots_never_panic_large() {
    let n = fuzz(|f| !is_small(f));
    assert!(n >= 900, "{n} cases");
}

#[test]
fn inverted_or_negative_limits() {
    // lower > upper loaded silently and was emitted as Q_MIN = [2.0], Q_MAX = [1.0].
    let d = diag(&edit(
        "    mass: 2\n",
        "    mass: 2\n    limits: {lower: 2, upper: 1}\n",
    ));
    check(
        &d,
        25,
        31,
        &["upper 1 is below lower 2", "link 2"],
        &["swap"],
    );
    let d = diag(&edit(
        "    mass: 2\n",
        "    mass: 2\n    limits: {velocity: 3, effort: -40}\n",
    ));
    check(
        &d,
        25,
        35,
        &["negative `effort` limit -40", "link 2"],
        &["magnitude"],
    );
    // Equal limits (a locked joint) and symbolic ones stay accepted.
    load(&edit(
        "    mass: 2\n",
        "    mass: 2\n    limits: {lower: 1, upper: 1}\n",
    ))
    .expect("loads");
}

#[test]
fn a_number_too_large_for_f64() {
    // An exact 1e400 became inf/null in `dyngen eval` and panicked the code generator
    // (proc-macro2: "assertion failed: f.is_finite()").
    let d = diag(&edit("    mass: 2\n", "    mass: \"1e400\"\n"));
    check(
        &d,
        24,
        12,
        &["`mass` of link 2", "`1e400`", "too large"],
        &["1.8e308"],
    );
    let d = diag(&edit("  l1: 0.5\n", "  l1: 0.5e309\n"));
    check(&d, 7, 7, &["`0.5e309`", "too large"], &["SI units"]);
}

#[test]
fn a_zero_gear_ratio() {
    // k_r = 0 loaded silently and removed the rotor's k_r² I_m from B without a word.
    let d = diag(&edit(
        "    mass: 2\n",
        "    mass: 2\n    motor: {inertia: 0.01, gear_ratio: 0}\n",
    ));
    check(&d, 25, 40, &["gear ratio 0", "link 2"], &["remove `motor`"]);
    // A symbolic ratio and a non-zero one stay accepted.
    load(&edit(
        "    mass: 2\n",
        "    mass: 2\n    motor: {inertia: 0.01, gear_ratio: -62.6}\n",
    ))
    .expect("loads");
}

/// Issue 16 (7): exact multiples of π and of 360° are reduced modulo the full turn in
/// rationals before any float is formed, and a numeric angle that is not a quarter turn is an
/// exact rational point of the unit circle, not a symbol.
#[test]
fn large_exact_angles_stay_exact() {
    let alpha = |text: &str| {
        let r = load(&edit("alpha: 0", &format!("alpha: \"{text}\"")))
            .unwrap_or_else(|e| panic!("`{text}` loads: {e}"));
        assert!(r.const_angles().is_empty(), "`{text}` adds no symbol");
        let l = &r.links()[0];
        (
            l.cos_alpha().as_constant().expect("a number"),
            l.sin_alpha().as_constant().expect("a number"),
        )
    };
    let (c, s) = alpha("1e19*pi");
    assert!(
        c.is_one() && s.is_zero(),
        "cos(1e19 π) = 1 exactly, got {c}, {s}"
    );
    let (c, s) = alpha("7200000000000000000090deg");
    assert!(
        c.is_zero() && s.is_one(),
        "7.2e21° + 90° is a quarter turn, got {c}, {s}"
    );
    let (c, s) = alpha("1e20deg");
    let want = 280f64.to_radians();
    assert!(
        (&(&c * &c) + &(&s * &s)).is_one(),
        "an exact point of the unit circle"
    );
    assert!(
        (c.to_f64() - want.cos()).abs() < 1e-15,
        "cos(1e20°) = cos 280°, got {c}"
    );
    assert!(
        (s.to_f64() - want.sin()).abs() < 1e-15,
        "sin(1e20°) = sin 280°, got {s}"
    );
}

/// Issue 16 (9): URDF-only options on a YAML description are errors, not ignored; each
/// face names the setting its own way.
#[test]
fn urdf_options_on_yaml_are_errors() {
    use dyngen::Face;
    for (opts, spelled) in [
        (
            {
                let mut conf = Config::new();
                conf.tip("l2");
                conf
            },
            ["--tip LINK", "tip = \"LINK\"", "Config::tip(\"LINK\")"],
        ),
        (
            {
                let mut conf = Config::new();
                conf.root("l1");
                conf
            },
            ["--root LINK", "root = \"LINK\"", "Config::root(\"LINK\")"],
        ),
        (
            {
                let mut conf = Config::new();
                conf.lock("j1", "0");

                conf
            },
            [
                "--lock JOINT=VALUE",
                "lock = \"JOINT=VALUE\"",
                "Config::lock(\"JOINT\", \"VALUE\")",
            ],
        ),
    ] {
        for (face, flag) in [Face::Cli, Face::Macro, Face::Library]
            .into_iter()
            .zip(spelled)
        {
            let opts = {
                let mut conf = opts.clone();
                conf.face(face);
                conf
            };
            let e = Robot::from_yaml(FILE, VALID, &opts)
                .err()
                .unwrap_or_else(|| panic!("{flag} on YAML must fail"))
                .to_string();
            assert!(
                e.contains(&format!("`{flag}` applies to URDF files only")),
                "{e}"
            );
            assert_eq!(e.contains("--"), face == Face::Cli, "{e}");
        }
    }
}
