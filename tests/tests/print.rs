//! The printing module: readable text and LaTeX printouts of a model.
//!
//! The correctness proof of the display pass (angle-sum folding, grouping, factoring) is the
//! round trip: every printed entry is parsed back with `Robot::formula` (which expands the
//! `c12`/`s123` shorthands) and compared with the model's polynomial in normal form.

use dyngen::print::{self, render, Atom, Format, Part, SumTrig};
use dyngen::{Config, Poly, Robot, Role, SymbolicModel};
use std::collections::HashMap;
use std::process::Command;

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).unwrap_or_else(|e| panic!("{name} loads: {e}"))
}

fn yaml_robot(yaml: &str) -> Robot {
    Robot::from_yaml("test.yaml", yaml, &Config::new()).expect("test robot loads")
}

/// A planar arm with `n` revolute joints and numeric data (symbolic g).
fn planar(n: usize) -> Robot {
    let mut y =
        format!("name: planar{n}\ndh: standard\ngravity: [0, -g, 0]\nparams: {{ g: ~ }}\nlinks:\n");
    for _ in 0..n {
        y.push_str(
            "  - { joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.5, 0, 0], inertia: [0.05, 0.05, 0.1, 0, 0, 0] }\n",
        );
    }
    yaml_robot(&y)
}

/// A symbolic planar 3R arm, for folding tests.
fn planar3() -> Robot {
    yaml_robot(
        "name: planar3\ndh: standard\ngravity: [0, -g, 0]\nparams: { g: ~, a1: ~, a2: ~, a3: ~, m1: ~, m2: ~, m3: ~ }\nlinks:\n\
         - { joint: revolute, a: a1, alpha: 0, d: 0, theta: 0, mass: m1, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0] }\n\
         - { joint: revolute, a: a2, alpha: 0, d: 0, theta: 0, mass: m2, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0] }\n\
         - { joint: revolute, a: a3, alpha: 0, d: 0, theta: 0, mass: m3, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0] }\n",
    )
}

fn f(r: &Robot, s: &str) -> Poly {
    r.formula(s)
        .unwrap_or_else(|e| panic!("`{s}` does not parse: {e:?}"))
}

/// Parses a printed expression back; `sgn(qdK)` (not a formula name) is resolved here.
fn parse_back(r: &Robot, text: &str) -> Poly {
    let mut t = text.to_string();
    for (k, l) in r.links().iter().enumerate() {
        t = t.replace(r.symbols().name(l.sgn()), &format!("SGN{}", k + 1));
    }
    let mut resolve = |name: &str| -> Option<Poly> {
        if let Some(k) = name.strip_prefix("SGN") {
            let k: usize = k.parse().ok()?;
            return Some(Poly::var(r.links()[k - 1].sgn()));
        }
        r.formula(name).ok()
    };
    dyngen::read::expr::parse(&t, &mut resolve)
        .unwrap_or_else(|e| panic!("printed `{text}` does not parse back: {e:?}"))
}

/// The `name = expression` entries of a text printout, by section title, continuation lines
/// joined.
fn entries(text: &str) -> Vec<(String, String, String)> {
    let mut out: Vec<(String, String, String)> = Vec::new();
    let mut section = String::new();
    let mut open = false;
    for line in text.lines() {
        if line.starts_with('#') || line.is_empty() {
            open = false;
            continue;
        }
        if !line.starts_with(' ') {
            section = line
                .split(" (")
                .next()
                .unwrap_or(line)
                .trim_end_matches(':')
                .to_string();
            open = false;
            continue;
        }
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if indent == 2 {
            match trimmed.split_once(" = ") {
                Some((name, rhs)) => {
                    out.push((section.clone(), name.to_string(), rhs.to_string()));
                    open = true;
                }
                None => open = false,
            }
        } else {
            assert!(
                open && (trimmed.starts_with("+ ") || trimmed.starts_with("- ")),
                "stray line `{line}`"
            );
            let last = out.last_mut().expect("an entry is open");
            last.2.push(' ');
            last.2.push_str(trimmed);
        }
    }
    out
}

fn has_friction(r: &Robot) -> bool {
    r.links()
        .iter()
        .any(|l| l.viscous().is_some() || l.coulomb().is_some())
}

/// B (upper triangle), C, g and τ straight from the model, by section and entry name.
fn expected(r: &Robot, m: &SymbolicModel) -> HashMap<(String, String), Poly> {
    let n = r.n();
    let idx = |i: &[usize]| print::index_names(n, i).0;
    let mut e = HashMap::new();
    for i in 0..n {
        for j in 0..n {
            if j >= i {
                e.insert(
                    ("B(q)".to_string(), format!("b{}", idx(&[i + 1, j + 1]))),
                    m.b[i][j].clone(),
                );
            }
            e.insert(
                ("C(q, qd)".to_string(), format!("c{}", idx(&[i + 1, j + 1]))),
                m.c[i][j].clone(),
            );
        }
        e.insert(
            ("g(q)".to_string(), format!("g{}", idx(&[i + 1]))),
            m.g[i].clone(),
        );
    }
    for (i, t) in m.tau(r, has_friction(r)).into_iter().enumerate() {
        e.insert(
            (
                "equations of motion".to_string(),
                format!("tau{}", idx(&[i + 1])),
            ),
            t,
        );
    }
    e
}

/// Renders `parts` as text, parses every entry back and compares it with the model: B, C, g
/// and τ against the model directly, every part against `print::sections`.
fn round_trip(r: &Robot, parts: &[Part]) -> String {
    let m = SymbolicModel::new(r);
    // Regressor entries name the standard parameters, which the regressor's robot knows.
    let reg_robot = parts
        .iter()
        .any(|p| p.needs_regressor())
        .then(|| dyngen::model::regressor::Regressor::new(r).robot);
    let pr = reg_robot.as_ref().unwrap_or(r);
    let text = render(r, &m, parts, Format::Text).unwrap();
    let printed = entries(&text);
    let want = expected(r, &m);
    let mut checked = 0;
    for (sec, name, rhs) in &printed {
        if let Some(p) = want.get(&(sec.clone(), name.clone())) {
            assert_eq!(
                &parse_back(r, rhs),
                p,
                "{}: {sec}: {name} = {rhs}",
                r.name()
            );
            checked += 1;
        }
    }
    let direct = want
        .keys()
        .filter(|(s, _)| parts.iter().any(|p| section_title(*p) == s))
        .count();
    assert_eq!(
        checked,
        direct,
        "{}: every B, C, g, tau entry is printed once",
        r.name()
    );
    let secs = print::sections(r, &m, parts);
    let all: Vec<(String, Poly)> = secs
        .iter()
        .flat_map(|s| {
            s.entries
                .iter()
                .map(|e| (e.name.text.clone(), e.value.clone()))
        })
        .collect();
    assert_eq!(
        all.len(),
        printed.len(),
        "{}: one printed line per entry",
        r.name()
    );
    for ((name, value), (_, pname, rhs)) in all.iter().zip(&printed) {
        assert_eq!(name, pname);
        assert_eq!(&parse_back(pr, rhs), value, "{}: {name} = {rhs}", r.name());
    }
    // The Christoffel symbols listed are exactly the non-zero ones with j <= k.
    if parts.contains(&Part::Christoffel) {
        let n = r.n();
        let nonzero = (0..n)
            .flat_map(|i| (0..n).flat_map(move |j| (j..n).map(move |k| (i, j, k))))
            .filter(|&(i, j, k)| !m.christoffel[i][j][k].is_zero())
            .count();
        let listed = printed
            .iter()
            .filter(|(s, _, _)| s == "Christoffel symbols")
            .count();
        assert_eq!(listed, nonzero, "{}", r.name());
    }
    text
}

fn section_title(p: Part) -> &'static str {
    match p {
        Part::B => "B(q)",
        Part::C => "C(q, qd)",
        Part::G => "g(q)",
        Part::Tau => "equations of motion",
        _ => "",
    }
}

#[test]
fn round_trip_every_entry_of_the_course_and_industrial_robots() {
    for name in [
        "planar2",
        "cartesian2",
        "puma560",
        "stanford",
        "ur5",
        "scara",
    ] {
        let r = load(name);
        round_trip(&r, Part::ALL);
    }
}

#[test]
fn round_trip_modified_dh_robot() {
    round_trip(&load("rx90"), &[Part::B, Part::G, Part::Tau]);
}

#[test]
fn folding_expands_back_exactly() {
    for name in ["planar2", "puma560", "stanford", "ur5"] {
        let r = load(name);
        let m = SymbolicModel::new(&r);
        let tau = m.tau(&r, true);
        let polys =
            m.b.iter()
                .flatten()
                .chain(m.c.iter().flatten())
                .chain(&m.g)
                .chain(&tau);
        for p in polys {
            let folded = print::fold_angles(&r, p);
            assert_eq!(&print::expand(&r, &folded), p, "{name}");
        }
    }
}

/// The printout folds each polynomial once, up to a rational factor, and in parallel
/// (`print::Folds`): its fold of λ·p is the direct fold of λ·p, term for term, for every
/// entry the printout meets (B, the Christoffel symbols, C q̇'s coefficients, g, τ's).
#[test]
fn shared_folds_are_the_direct_folds() {
    for name in ["puma560", "stanford", "ur5"] {
        let r = load(name);
        let m = SymbolicModel::new(&r);
        let tau = m.tau(&r, true);
        let polys: Vec<&Poly> =
            m.b.iter()
                .flatten()
                .chain(m.c.iter().flatten())
                .chain(&m.g)
                .chain(&tau)
                .collect();
        let folds = print::folds(&r, polys.iter().copied());
        let scale = dyngen::Q::frac(-3, 7);
        let motion = |v: dyngen::Var| {
            v.kind() == dyngen::VarKind::Plain
                && matches!(
                    r.symbols().role(v),
                    Role::Qd(_) | Role::Qdd(_) | Role::SgnQd(_) | Role::Wrench(_)
                )
        };
        for (_, p) in polys.iter().flat_map(|p| p.group_by(motion)) {
            assert_eq!(folds.fold(&r, &p), print::fold_angles(&r, &p), "{name}");
            let q = p.scale(&scale);
            assert_eq!(folds.fold(&r, &q), print::fold_angles(&r, &q), "{name}");
        }
    }
}

#[test]
fn ten_joints_use_underscored_names() {
    let r = planar(10);
    let text = round_trip(&r, &[Part::B, Part::G, Part::Tau]);
    assert!(text.contains("  b1_1 = "), "{text}");
    assert!(text.contains("  b9_10 = "), "{text}");
    assert!(text.contains("  tau10 = "), "{text}");
    // g10 = 0.5 g c(θ1 + … + θ10), folded completely.
    assert!(
        text.contains("  g10 = 1/2*g*c1_2_3_4_5_6_7_8_9_10\n"),
        "{text}"
    );
    // c12 would be cos θ12 here: the sum of joints 1 and 2 is written c1_2.
    let g = dyngen::print::expr(&r, &f(&r, "c1_2 + s9_10"));
    assert_eq!(g.render(&r, Format::Text), "c1_2 + s9_10");
    assert_eq!(g.render(&r, Format::Latex), "c_{1,2} + s_{9,10}");
}

#[test]
fn folds_angle_sums_greedily() {
    let r = planar3();
    let show = |s: &str| print::expr(&r, &f(&r, s)).render(&r, Format::Text);
    assert_eq!(show("c1*c2 - s1*s2"), "c12");
    assert_eq!(show("s1*c2 + c1*s2"), "s12");
    assert_eq!(show("-c1*c2 + s1*s2"), "-c12");
    assert_eq!(show("c123"), "c123");
    assert_eq!(show("s123"), "s123");
    assert_eq!(show("a1*c1 + a2*c12 + a3*c123"), "a1*c1 + a2*c12 + a3*c123");
    assert_eq!(show("c13"), "c13");
    // Partial folds leave the rest.
    assert_eq!(show("3*c1*c2 - 2*s1*s2"), "2*c12 + c1*c2");
    // Squares of sums are found by rewriting over angle sums.
    assert_eq!(show("c23^2"), "c23^2");
    assert_eq!(show("a1*c2*c23 + a2*s2*s23"), "a1*c2*c23 + a2*s2*s23");
    // The atoms of the folded form.
    let folded = print::fold_angles(&r, &f(&r, "2*c123"));
    assert_eq!(folded.len(), 1);
    assert_eq!(
        folded[0].factors,
        vec![(
            Atom::Trig(SumTrig {
                joints: vec![0, 1, 2],
                sin: false
            }),
            1
        )]
    );
}

#[test]
fn grouping_factor_order_and_signs() {
    let r = load("planar2");
    let show = |s: &str| print::expr(&r, &f(&r, s)).render(&r, Format::Text);
    // Parameter coefficients in parentheses; numbers first; ` - ` for minus; 1 omitted.
    assert_eq!(
        show("qdd1*(I1 + m2*a1^2) + qd2*qd1*s2*m2*a1*l2*(-2)"),
        "(I1 + a1^2*m2)*qdd1 - 2*a1*l2*m2*s2*qd1*qd2"
    );
    assert_eq!(show("-m2*qdd2"), "-m2*qdd2");
    assert_eq!(show("-qdd2 - qd1"), "-qdd2 - qd1");
    // Common factors and signs come out in front.
    assert_eq!(show("-g*m1*c1 - g*m2*c1"), "-g*(m1 + m2)*c1");
    assert_eq!(show("m1/2*qd1^2 + m2/2*qd1^2"), "1/2*(m1 + m2)*qd1^2");
    assert_eq!(show("m1/3"), "1/3*m1");
    // Equal coefficients of several velocities are merged.
    assert_eq!(show("-m2*a1*l2*s2*(qd1 + qd2)"), "-a1*l2*m2*s2*(qd1 + qd2)");
    assert_eq!(show("0"), "0");
    assert_eq!(show("1"), "1");
    // LaTeX names, products, powers and fractions.
    let latex = |s: &str| print::expr(&r, &f(&r, s)).render(&r, Format::Latex);
    assert_eq!(
        latex("m2*l2^2*qd1^2/2 - a1*c12*qdd2"),
        "-a_{1} c_{12} \\ddot{\\vartheta}_{2} + \\frac{1}{2}\\,l_{2}^{2} m_{2} \\dot{\\vartheta}_{1}^{2}"
    );
    assert_eq!(
        latex("(I1 + I2)*qdd1"),
        "\\left(I_{1} + I_{2}\\right) \\ddot{\\vartheta}_{1}"
    );
}

#[test]
fn planar2_reads_like_the_course() {
    let r = load("planar2");
    let m = SymbolicModel::new(&r);
    let text = render(&r, &m, Part::ALL, Format::Text).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let has = |l: &str| assert!(lines.contains(&l), "missing `{l}` in\n{text}");
    has("# planar2: 2 joints (RR), standard DH");
    // §20.2
    has("  b11 = I1 + I2 + a1^2*m2 + l1^2*m1 + l2^2*m2 + 2*a1*l2*m2*c2");
    has("  b12 = I2 + l2^2*m2 + a1*l2*m2*c2");
    has("  b22 = I2 + l2^2*m2");
    // §20.3: c112 = c121 = c122 = h, c211 = -h, h = -m2 a1 l2 s2.
    has("  c112 = -a1*l2*m2*s2");
    has("  c122 = -a1*l2*m2*s2");
    has("  c211 = a1*l2*m2*s2");
    assert_eq!(
        entries(&text)
            .iter()
            .filter(|(s, _, _)| s == "Christoffel symbols")
            .count(),
        3
    );
    // §20.4
    has("  c11 = -a1*l2*m2*s2*qd2");
    has("  c12 = -a1*l2*m2*s2*(qd1 + qd2)");
    has("  c21 = a1*l2*m2*s2*qd1");
    has("  c22 = 0");
    // §20.6
    has("  g1 = g*(a1*m2 + l1*m1)*c1 + g*l2*m2*c12");
    has("  g2 = g*l2*m2*c12");
    // §20.7
    let tau: HashMap<String, String> = entries(&text)
        .into_iter()
        .filter(|(s, _, _)| s == "equations of motion")
        .map(|(_, n, e)| (n, e))
        .collect();
    assert_eq!(
        tau["tau1"],
        "(I1 + I2 + a1^2*m2 + l1^2*m1 + l2^2*m2 + 2*a1*l2*m2*c2)*qdd1 + (I2 + l2^2*m2 + a1*l2*m2*c2)*qdd2 \
         - 2*a1*l2*m2*s2*qd1*qd2 - a1*l2*m2*s2*qd2^2 + g*(a1*m2 + l1*m1)*c1 + g*l2*m2*c12"
    );
    assert_eq!(
        tau["tau2"],
        "(I2 + l2^2*m2 + a1*l2*m2*c2)*qdd1 + (I2 + l2^2*m2)*qdd2 + a1*l2*m2*s2*qd1^2 + g*l2*m2*c12"
    );
    // Lines stay readable.
    assert!(
        lines
            .iter()
            .filter(|l| l.starts_with("  "))
            .all(|l| l.len() <= 100),
        "{text}"
    );
}

#[test]
fn parts_parse_case_sensitively_with_helpful_errors() {
    assert_eq!(
        Part::parse_list("B,C,g").unwrap(),
        vec![Part::B, Part::C, Part::G]
    );
    assert_eq!(
        Part::parse_list("c, tau,energy,J,contact,friction,B").unwrap(),
        vec![
            Part::Christoffel,
            Part::Tau,
            Part::Energy,
            Part::Jacobian,
            Part::Contact,
            Part::Friction,
            Part::B
        ]
    );
    assert_eq!(Part::parse_list("B,B").unwrap(), vec![Part::B]);
    let e = Part::parse_list("B,x").unwrap_err();
    assert!(e.contains("unknown part `x`"), "{e}");
    for name in [
        "B", "c", "C", "g", "friction", "tau", "energy", "J", "contact",
    ] {
        assert!(e.contains(&format!("{name} (")), "{e}");
    }
    let e = Part::parse_list("Tau").unwrap_err();
    assert!(e.contains("did you mean `tau`"), "{e}");
    assert!(Part::parse_list("").is_err());
    for p in Part::ALL {
        assert_eq!(p.name().parse::<Part>().unwrap(), *p);
        assert_eq!(p.to_string(), p.name());
    }
    assert_eq!("latex".parse::<Format>().unwrap(), Format::Latex);
    assert_eq!("text".parse::<Format>().unwrap(), Format::Text);
    assert!("pdf".parse::<Format>().unwrap_err().contains("text, latex"));
}

#[test]
fn sections_follow_the_requested_order_and_output_is_deterministic() {
    let r = load("ur5");
    let m = SymbolicModel::new(&r);
    let a = render(&r, &m, &[Part::G, Part::B], Format::Text).unwrap();
    assert!(a.find("g(q):").unwrap() < a.find("B(q) (").unwrap());
    assert_eq!(
        a,
        render(&r, &m, &[Part::G, Part::B], Format::Text).unwrap()
    );
    let r2 = load("ur5");
    assert_eq!(
        a,
        render(
            &r2,
            &SymbolicModel::new(&r2),
            &[Part::G, Part::B],
            Format::Text
        )
        .unwrap()
    );
    // No friction declared: the section says so.
    let p = load("planar2");
    let t = render(&p, &SymbolicModel::new(&p), &[Part::Friction], Format::Text).unwrap();
    assert!(
        t.contains("friction (f = Fv*qd + Fs*sgn(qd)):\n  (no friction declared)\n"),
        "{t}"
    );
}

#[test]
fn snapshot_planar2_text() {
    let r = load("planar2");
    insta::assert_snapshot!(
        "planar2_text",
        render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Text).unwrap()
    );
}

#[test]
fn snapshot_cartesian2_text() {
    let r = load("cartesian2");
    insta::assert_snapshot!(
        "cartesian2_text",
        render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Text).unwrap()
    );
}

#[test]
fn snapshot_puma560_text() {
    let r = load("puma560");
    insta::assert_snapshot!(
        "puma560_text",
        render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Text).unwrap()
    );
}

#[test]
fn snapshot_planar2_latex() {
    let r = load("planar2");
    insta::assert_snapshot!(
        "planar2_latex",
        render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Latex).unwrap()
    );
}

/// The regressor parts: the course's π and Y by inspection, the standard parameters, the base
/// parameters with their values, and the minimal set of the course's π (4 of 5).
#[test]
fn snapshot_planar2_regressor_text() {
    let r = load("planar2");
    let text = render(
        &r,
        &SymbolicModel::new(&r),
        &[Part::Pi, Part::Base, Part::Y],
        Format::Text,
    )
    .unwrap();
    assert!(
        text.contains("minimal set of pi by inspection (4 of 5)"),
        "{text}"
    );
    assert!(text.contains("  pib1 = a1*m2 + l1*m1\n  pib2 = I1 + a1^2*m2 + l1^2*m1\n  pib3 = l2*m2\n  pib4 = I2 + l2^2*m2\n"), "{text}");
    insta::assert_snapshot!("planar2_regressor_text", text);
}

#[test]
fn snapshot_puma560_base_parameters() {
    let r = load("puma560");
    let text = render(&r, &SymbolicModel::new(&r), &[Part::Base], Format::Text).unwrap();
    assert!(text.contains("minimal: 52 of 78"), "{text}");
    insta::assert_snapshot!("puma560_base_text", text);
}

#[test]
fn latex_document_structure() {
    let r = load("puma560");
    let tex = render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Latex).unwrap();
    assert!(tex.starts_with("\\documentclass"));
    assert!(tex.contains("\\usepackage{amsmath}") && tex.contains("\\allowdisplaybreaks"));
    assert!(tex.trim_end().ends_with("\\end{document}"));
    assert_eq!(
        tex.matches("\\begin{align*}").count(),
        tex.matches("\\end{align*}").count()
    );
    // Long entries are broken over several rows.
    assert!(tex.contains(" \\\\\n  &\\quad "));
    // Every row has balanced \left / \right.
    for row in tex.split("\\\\\n") {
        assert_eq!(
            row.matches("\\left").count(),
            row.matches("\\right").count(),
            "{row}"
        );
    }
}

/// Compiles LaTeX printouts with pdflatex. Without pdflatex on PATH the test passes with a
/// loud note, unless DYNGEN_REQUIRE_PDFLATEX is set (CI sets it and installs
/// texlive-latex-base).
#[test]
fn latex_compiles_with_pdflatex() {
    let required = std::env::var_os("DYNGEN_REQUIRE_PDFLATEX").is_some();
    if Command::new("pdflatex").arg("--version").output().is_err() {
        assert!(!required, "DYNGEN_REQUIRE_PDFLATEX is set but pdflatex is not on PATH (apt-get install texlive-latex-base)");
        eprintln!(
            "\n*** NOTE: pdflatex not found on PATH: the LaTeX printouts were NOT compiled. ***"
        );
        eprintln!("*** Install it (apt-get install texlive-latex-base) or set DYNGEN_REQUIRE_PDFLATEX to make this a failure. ***\n");
        return;
    }
    let dir = std::env::temp_dir().join(format!("dyngen-print-latex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // Panda (7 joints, numeric) is printed as computations, and so is a free-flyer.
    let panda = load("panda");
    let panda_steps =
        dyngen::print::render_steps(&panda, Part::MODEL, Format::Latex).expect("prints");
    let floating = {
        let mut c = dyngen::Config::new();
        c.floating(true);
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.urdf");
        let r = dyngen::Robot::from_file(std::path::Path::new(path), &c).expect("loads");
        let parts = [Part::B, Part::C, Part::G, Part::Friction, Part::Tau];
        dyngen::print::render_floating(&r, &parts, Format::Latex).expect("prints")
    };
    for (name, tex) in ["planar2", "puma560"]
        .iter()
        .map(|&name| {
            let r = load(name);
            (
                name,
                render(&r, &SymbolicModel::new(&r), Part::MODEL, Format::Latex).unwrap(),
            )
        })
        .chain([("panda_steps", panda_steps), ("puma560_floating", floating)])
    {
        let file = dir.join(format!("{name}.tex"));
        std::fs::write(&file, tex).expect("write .tex");
        let out = Command::new("pdflatex")
            .args([
                "-interaction=nonstopmode",
                "-halt-on-error",
                "-no-shell-escape",
            ])
            .arg(format!("-output-directory={}", dir.display()))
            .arg(&file)
            .output()
            .expect("run pdflatex");
        let log = std::fs::read_to_string(dir.join(format!("{name}.log"))).unwrap_or_default();
        assert!(
            out.status.success(),
            "pdflatex failed on {name}:\n{}\n{log}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(dir.join(format!("{name}.pdf")).exists(), "{name}.pdf");
        let overfull: Vec<&str> = log
            .lines()
            .filter(|l| l.starts_with("Overfull \\hbox"))
            .collect();
        assert!(
            overfull.is_empty(),
            "{name}: lines run off the page: {overfull:?}"
        );
    }
    // The regressor parts compile too.
    let r = load("planar2");
    let tex = render(&r, &SymbolicModel::new(&r), Part::ALL, Format::Latex).unwrap();
    let file = dir.join("planar2_all.tex");
    std::fs::write(&file, tex).expect("write .tex");
    let out = Command::new("pdflatex")
        .args([
            "-interaction=nonstopmode",
            "-halt-on-error",
            "-no-shell-escape",
        ])
        .arg(format!("-output-directory={}", dir.display()))
        .arg(&file)
        .output()
        .expect("run pdflatex");
    assert!(
        out.status.success(),
        "pdflatex failed on planar2 with the regressor parts:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
