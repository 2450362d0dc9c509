//! Human-readable printouts of a model, as text or as a standalone LaTeX document.
//!
//! Every polynomial goes through a display pass ([`expr`]): sums of revolute joint angles are
//! folded (`c1*c2 - s1*s2` → `c12`, iterated to `c123`, …; [`fold_angles`]), terms are grouped by
//! their state part (joint cosines/sines, displacements, q̇, q̈, sgn(q̇), h) with the
//! parameter coefficients in parentheses, and factors are ordered: number, parameters
//! (alphabetically), trig, d, qd, qdd, sgn, h. The printed text parses back with
//! [`Robot::formula`] into the same polynomial.
//!
//! ```
//! use dyngen::print::{render, Format, Part};
//! use dyngen::{Config, SymbolicModel, Robot};
//! let yaml = r#"
//! name: pendulum
//! dh: standard
//! gravity: [0, -g, 0]
//! params: { g: ~, m: ~, l: ~, I: ~ }
//! links:
//!   - { joint: revolute, a: l, alpha: 0, d: 0, theta: 0, mass: m, com: [0, 0, 0], inertia: [0, 0, I, 0, 0, 0] }
//! "#;
//! let robot = Robot::from_yaml("pendulum.yaml", yaml, &Config::new()).unwrap();
//! let model = SymbolicModel::new(&robot);
//! let parts = Part::parse_list("B,tau").unwrap();
//! let text = render(&robot, &model, &parts, Format::Text).unwrap();
//! assert!(text.contains("  b11 = I + l^2*m\n"));
//! assert!(text.contains("  tau1 = (I + l^2*m)*qdd1 + g*l*m*c1\n"));
//! ```
//!
//! One file: the printout's sections (text and LaTeX) share one renderer and its name tables;
//! the expression tree, the folding, the layout, the steps and the regressor are their own
//! files.

mod expr;
mod fold;
mod layout;
mod regressor;
mod steps;

pub use expr::{atom_name, expr, expr_with, folds, number, Expr};
pub use fold::{expand, fold_angles, Atom, FoldedTerm, Folds, SumTrig};
pub use steps::{render_floating, render_steps};

use crate::poly::Poly;
use crate::robot::{Convention, JointKind, Robot};
use crate::SymbolicModel;
use expr::Piece;
use std::fmt;
use std::str::FromStr;

/// Output format.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Format {
    /// Plain text, one `name = expression` per entry (long ones continued on indented lines).
    Text,
    /// A standalone LaTeX document (`pdflatex`-ready, amsmath `align*`).
    Latex,
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Format, String> {
        match s {
            "text" => Ok(Format::Text),
            "latex" => Ok(Format::Latex),
            _ => Err(format!("unknown format `{s}`; valid formats: text, latex")),
        }
    }
}

/// A part of the model to print.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
#[non_exhaustive]
pub enum Part {
    /// The inertia matrix B(q) (`B`).
    B,
    /// The Christoffel symbols c_ijk (`c`).
    Christoffel,
    /// The matrix C(q, q̇) (`C`).
    C,
    /// The gravity vector g(q) (`g`).
    G,
    /// The friction torques F_v q̇ + F_s sgn(q̇) (`friction`).
    Friction,
    /// The equations of motion τ = B q̈ + C q̇ + g (+ friction) (`tau`).
    Tau,
    /// The kinetic and potential energies T and U (`energy`).
    Energy,
    /// The geometric Jacobian J(q) of the end effector (`J`).
    Jacobian,
    /// The contact term Jᵀh (`contact`).
    Contact,
    /// The base regressor Y_b (and, for symbolic dynamic parameters, the course's Y) (`Y`).
    Y,
    /// The standard parameters π (and the course's π by inspection) (`pi`).
    Pi,
    /// The base parameters π_b = K π, their values, and the unidentifiable ones (`base`).
    Base,
}

impl Part {
    /// Every part, in the default printing order.
    pub const ALL: &'static [Part] = &[
        Part::B,
        Part::Christoffel,
        Part::C,
        Part::G,
        Part::Friction,
        Part::Tau,
        Part::Energy,
        Part::Jacobian,
        Part::Contact,
        Part::Y,
        Part::Pi,
        Part::Base,
    ];

    /// The parts printed when none are asked for: the model (the regressor parts are printed
    /// on request, `--only Y,pi,base`).
    pub const MODEL: &'static [Part] = &[
        Part::B,
        Part::Christoffel,
        Part::C,
        Part::G,
        Part::Friction,
        Part::Tau,
        Part::Energy,
        Part::Jacobian,
        Part::Contact,
    ];

    /// Does this part need the regressor?
    pub fn needs_regressor(self) -> bool {
        matches!(self, Part::Y | Part::Pi | Part::Base)
    }

    /// The name used on the command line (case-sensitive).
    pub fn name(self) -> &'static str {
        match self {
            Part::B => "B",
            Part::Christoffel => "c",
            Part::C => "C",
            Part::G => "g",
            Part::Friction => "friction",
            Part::Tau => "tau",
            Part::Energy => "energy",
            Part::Jacobian => "J",
            Part::Contact => "contact",
            Part::Y => "Y",
            Part::Pi => "pi",
            Part::Base => "base",
        }
    }

    /// A short description.
    pub fn description(self) -> &'static str {
        match self {
            Part::B => "inertia matrix B(q)",
            Part::Christoffel => "Christoffel symbols c_ijk",
            Part::C => "matrix C(q, qd)",
            Part::G => "gravity vector g(q)",
            Part::Friction => "friction Fv*qd + Fs*sgn(qd)",
            Part::Tau => "equations of motion tau",
            Part::Energy => "kinetic and potential energy T, U",
            Part::Jacobian => "geometric Jacobian J(q)",
            Part::Contact => "contact term J^T h",
            Part::Y => "base regressor Y_b (and the course's Y by inspection)",
            Part::Pi => "standard parameters pi (and the course's pi by inspection)",
            Part::Base => "base parameters pi_b = K pi",
        }
    }

    /// The valid names with descriptions, for messages: `B (inertia matrix B(q)), c (…), …`.
    pub fn valid_names() -> String {
        Part::ALL
            .iter()
            .map(|p| format!("{} ({})", p.name(), p.description()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Parses a comma-separated list such as `B,C,g` (spaces around names allowed, repeats
    /// dropped).
    ///
    /// # Errors
    /// A message naming the unknown part and listing the valid ones.
    pub fn parse_list(s: &str) -> Result<Vec<Part>, String> {
        let mut out = Vec::new();
        for item in s.split(',') {
            let item = item.trim();
            if item.is_empty() {
                continue;
            }
            let p: Part = item.parse()?;
            if !out.contains(&p) {
                out.push(p);
            }
        }
        if out.is_empty() {
            return Err(format!(
                "no part given; valid parts: {}",
                Part::valid_names()
            ));
        }
        Ok(out)
    }
}

impl FromStr for Part {
    type Err = String;
    fn from_str(s: &str) -> Result<Part, String> {
        if let Some(p) = Part::ALL.iter().find(|p| p.name() == s) {
            return Ok(*p);
        }
        let hint = match Part::ALL.iter().find(|p| p.name().eq_ignore_ascii_case(s)) {
            Some(p) if s.len() > 1 => {
                format!(" (names are case-sensitive: did you mean `{}`?)", p.name())
            }
            _ => String::new(),
        };
        Err(format!(
            "unknown part `{s}`{hint}; valid parts: {}",
            Part::valid_names()
        ))
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Printed bytes per term of B(q), measured on the published arms (7 to 23; the angle folding
/// shortens some chains more than others): the upper end, so the first estimate errs long.
const BYTES_PER_B_TERM: usize = 23;

/// Above this estimate `print` warns before it expands (folding runs at about 1 s per MB).
pub const LONG_OUTPUT_BYTES: usize = 10_000_000;

/// An estimate of the bytes `render` writes for `parts`, from the inertia matrix `b` alone
/// (cheap next to the rest): each part's size relative to B's printed size, as measured on the
/// PR2, Romeo and UR5 arms (c about 1.3n·B, C about 2.1n·B, τ about 1.5n·B; g, J and the
/// contact term small). B's size is its term count times the largest bytes per term seen,
/// or, when that bound alone would pass [`LONG_OUTPUT_BYTES`], B's entries formatted.
pub fn size_estimate(robot: &Robot, b: &[Vec<Poly>], parts: &[Part]) -> usize {
    let (bound, tenths) = size_bound(b, parts);
    if bound <= LONG_OUTPUT_BYTES {
        return bound;
    }
    let n = b.len();
    let b_bytes: usize = (0..n)
        .flat_map(|i| &b[i][i..])
        .map(|p| format_poly(robot, p, Format::Text).len())
        .sum();
    b_bytes * tenths / 10
}

/// The first, cheap bound of [`size_estimate`] (B's term count times the most bytes per term
/// seen), with the parts' size relative to B's, in tenths.
fn size_bound(b: &[Vec<Poly>], parts: &[Part]) -> (usize, usize) {
    let n = b.len();
    let tenths: usize = parts
        .iter()
        .map(|p| match p {
            Part::B | Part::Energy => 10,
            Part::Christoffel | Part::Y => 13 * n,
            Part::C => 21 * n,
            Part::Tau => 15 * n,
            Part::G | Part::Jacobian | Part::Contact | Part::Base | Part::Pi => 1,
            Part::Friction => 0,
        })
        .sum();
    let terms: usize = (0..n).flat_map(|i| &b[i][i..]).map(|p| p.len()).sum();
    (terms * BYTES_PER_B_TERM * tenths / 10, tenths)
}

/// Closed forms whose printout would pass this bound (`size_bound`) are printed as
/// computations instead, where the model has them ([`Printout::of`]).
pub const STEPS_ABOVE_BYTES: usize = 1_000_000;

/// How `print` writes a model.
pub enum Printout {
    /// As the computation of each part ([`render_steps`]).
    Steps,
    /// As closed forms, with the inertia matrix already derived (for [`SymbolicModel::with_inertia`]).
    Closed(Vec<Vec<Poly>>),
}

impl Printout {
    /// The printout of `parts` of `robot`: its computations where its closed forms are not
    /// derived ([`crate::model::graph_only`]) and, on chains of fewer than 7 joints, their
    /// printout would pass [`STEPS_ABOVE_BYTES`]; the closed forms otherwise. (With
    /// computations, `pi` and `base` are the closed-form sections of the base parameters of
    /// the numeric recursion, and `Y` is the base regressor's computation.)
    pub fn of(robot: &Robot, parts: &[Part]) -> Printout {
        if crate::model::graph_only(robot) {
            if robot.n() >= 7 {
                return Printout::Steps;
            }
            let b = crate::model::lagrange::inertia_matrix(robot);
            if size_bound(&b, parts).0 > STEPS_ABOVE_BYTES {
                return Printout::Steps;
            }
            return Printout::Closed(b);
        }
        Printout::Closed(crate::model::lagrange::inertia_matrix(robot))
    }
}

/// A warning for a print whose closed forms are long: the estimate (see [`size_estimate`])
/// and the term count of B (the caller says what to do instead). `None` below
/// [`LONG_OUTPUT_BYTES`].
pub fn size_warning(robot: &Robot, b: &[Vec<Poly>], parts: &[Part]) -> Option<String> {
    let bytes = size_estimate(robot, b, parts);
    if bytes <= LONG_OUTPUT_BYTES {
        return None;
    }
    let terms: usize = b.iter().flatten().map(|p| p.len()).sum();
    Some(format!(
        "the closed forms of `{}` are long (B(q) has {terms} terms): the parts asked for would \
         print about {} MB, which takes tens of seconds or more",
        robot.name,
        bytes.div_ceil(1_000_000)
    ))
}

/// A text with its LaTeX counterpart.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Label {
    /// Plain text.
    pub text: String,
    /// LaTeX (text mode; math in `$…$`, or math mode for entry names).
    pub latex: String,
}

impl Label {
    fn new(text: impl Into<String>, latex: impl Into<String>) -> Label {
        Label {
            text: text.into(),
            latex: latex.into(),
        }
    }
}

/// One `name = value` line of a section.
#[derive(Clone, PartialEq, Debug)]
pub struct Entry {
    /// The entry's name (`b11`; LaTeX in math mode: `b_{11}`).
    pub name: Label,
    /// Its value.
    pub value: Poly,
}

/// A section of the printout: a title, an optional note and the entries.
#[derive(Clone, PartialEq, Debug)]
pub struct Section {
    /// Which part this is.
    pub part: Part,
    /// Title (`B(q)`; LaTeX: `Inertia matrix $B(q)$`).
    pub title: Label,
    /// A remark printed with the title (symmetry, definitions).
    pub note: Option<Label>,
    /// The entries.
    pub entries: Vec<Entry>,
    /// Printed instead of the entries when there are none.
    pub empty: Label,
}

/// One polynomial as a single line of text or LaTeX math, after the display pass ([`expr`]).
pub fn format_poly(robot: &Robot, p: &Poly, format: Format) -> String {
    expr(robot, p).render(robot, format)
}

/// Index names: `12` / `12` for n < 10, `1_10` / `1,10` otherwise (so that `c12` is never
/// ambiguous with joint 12).
pub fn index_names(n: usize, idx: &[usize]) -> (String, String) {
    let parts: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    if n >= 10 {
        (parts.join("_"), parts.join(","))
    } else {
        (parts.concat(), parts.concat())
    }
}

fn has_friction(robot: &Robot) -> bool {
    robot
        .links
        .iter()
        .any(|l| l.viscous.is_some() || l.coulomb.is_some())
}

/// The sections for `parts`, in the order given.
pub fn sections(robot: &Robot, model: &SymbolicModel, parts: &[Part]) -> Vec<Section> {
    sections_with(robot, model, parts).0
}

/// The sections, and the regressor's robot (whose symbol table names the standard
/// parameters) when a regressor part was asked for.
fn sections_with(
    robot: &Robot,
    model: &SymbolicModel,
    parts: &[Part],
) -> (Vec<Section>, Option<Robot>) {
    let lin = parts
        .iter()
        .any(|p| p.needs_regressor())
        .then(|| regressor::Linear::new(robot, model));
    let secs = parts
        .iter()
        .flat_map(|&p| match (&lin, p.needs_regressor()) {
            (Some(lin), true) => lin.sections(p),
            _ => vec![section(robot, model, p)],
        })
        .collect();
    (secs, lin.map(|l| l.reg.robot))
}

/// The name of entry `idx` (1-based) of `part` for `n` joints: `b12`, `c123`, `c12`, `g1`,
/// `f1`, `tau1`, `J12`, `JTh1` (LaTeX `b_{12}`, …; the energies are `T` and `U`).
fn entry_name(n: usize, part: Part, idx: &[usize]) -> Label {
    let (t, l) = index_names(n, idx);
    let (text, latex) = match part {
        Part::B => ("b", "b"),
        Part::Christoffel | Part::C => ("c", "c"),
        Part::G => ("g", "g"),
        Part::Friction => ("f", "f"),
        Part::Tau => ("tau", "\\tau"),
        Part::Jacobian => ("J", "J"),
        Part::Contact => return Label::new(format!("JTh{t}"), format!("(J^{{T}} h)_{{{l}}}")),
        Part::Energy | Part::Y | Part::Pi | Part::Base => {
            unreachable!("no indexed entries of {part}")
        }
    };
    Label::new(format!("{text}{t}"), format!("{latex}_{{{l}}}"))
}

/// The (i, j) of B's upper triangle, row by row.
fn upper(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).flat_map(move |i| (i..n).map(move |j| (i, j)))
}

/// The (i, j) of an r × c matrix, row by row.
fn grid(r: usize, c: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..r).flat_map(move |i| (0..c).map(move |j| (i, j)))
}

/// A section's title, its note and what it says when it has no entries.
fn heading(robot: &Robot, n: usize, part: Part) -> (Label, Option<Label>, Label) {
    let none = Label::new("(none)", "None.");
    match part {
        Part::B => {
            let note = match n {
                0 | 1 => None,
                2 => Some(Label::new("symmetric: b21 = b12", "Symmetric: $b_{21} = b_{12}$.")),
                _ => Some(Label::new(
                    "symmetric: b21 = b12, b31 = b13, ...; upper triangle listed",
                    "Symmetric: $b_{21} = b_{12}$, $b_{31} = b_{13}$, \\dots; the upper triangle is listed.",
                )),
            };
            (Label::new("B(q)", "Inertia matrix $B(q)$"), note, none)
        }
        Part::Christoffel => (
            Label::new("Christoffel symbols", "Christoffel symbols"),
            Some(Label::new(
                "c_ijk = c_ikj; listed for j <= k, zero symbols omitted",
                "$c_{ijk} = \\frac{1}{2}\\bigl(\\frac{\\partial b_{ij}}{\\partial q_k} + \\frac{\\partial b_{ik}}{\\partial q_j} - \\frac{\\partial b_{jk}}{\\partial q_i}\\bigr) = c_{ikj}$; listed for $j \\le k$, zero symbols omitted.",
            )),
            Label::new("(all zero)", "All Christoffel symbols are zero."),
        ),
        Part::C => (
            Label::new("C(q, qd)", "Matrix $C(q, \\dot q)$"),
            Some(Label::new(
                "c_ij = sum_k c_ijk qd_k",
                "$c_{ij} = \\sum_k c_{ijk} \\dot q_k$.",
            )),
            none,
        ),
        Part::G => (Label::new("g(q)", "Gravity vector $g(q)$"), None, none),
        Part::Friction => (
            Label::new("friction", "Friction"),
            Some(Label::new(
                "f = Fv*qd + Fs*sgn(qd)",
                "$f = F_v \\dot q + F_s \\operatorname{sgn}(\\dot q)$.",
            )),
            Label::new("(no friction declared)", "No friction is declared."),
        ),
        Part::Tau => {
            let (ft, fl) = if has_friction(robot) {
                (
                    " + Fv*qd + Fs*sgn(qd)",
                    " + F_v \\dot q + F_s \\operatorname{sgn}(\\dot q)",
                )
            } else {
                ("", "")
            };
            (
                Label::new("equations of motion", "Equations of motion"),
                Some(Label::new(
                    format!("tau = B(q)*qdd + C(q, qd)*qd{ft} + g(q); with contact, tau + J^T h"),
                    format!(
                        "$\\tau = B(q)\\,\\ddot q + C(q, \\dot q)\\,\\dot q{fl} + g(q)$; with a contact wrench $h$, the joints must supply $\\tau + J^T(q)\\,h$."
                    ),
                )),
                none,
            )
        }
        Part::Energy => (
            Label::new("energy", "Energy"),
            Some(Label::new(
                "T = 1/2*qd^T*B(q)*qd, U = -sum_i m_i*g0^T*p_li",
                "$T = \\frac{1}{2}\\dot q^T B(q)\\,\\dot q$, $U = -\\sum_i m_i\\, g_0^T p_{l_i}$.",
            )),
            none,
        ),
        Part::Jacobian => (
            Label::new("geometric Jacobian J(q)", "Geometric Jacobian $J(q)$"),
            Some(Label::new(
                "rows vx, vy, vz, wx, wy, wz of the end effector in the base frame; columns: joints",
                "Rows $v_x, v_y, v_z, \\omega_x, \\omega_y, \\omega_z$ of the end effector in the base frame; columns: joints.",
            )),
            none,
        ),
        Part::Contact => (
            Label::new("contact term J(q)^T h", "Contact term $J^T(q)\\,h$"),
            Some(Label::new(
                "h = [h1..h6] = [fx, fy, fz, mux, muy, muz], the wrench the end effector exerts on the environment",
                "$h = [h_1 \\dots h_6] = [f_x, f_y, f_z, \\mu_x, \\mu_y, \\mu_z]$, the wrench the end effector exerts on the environment; the model reads $B\\ddot q + C\\dot q + g = \\tau - J^T h$.",
            )),
            none,
        ),
        Part::Y | Part::Pi | Part::Base => {
            unreachable!("regressor parts are built by regressor::Linear")
        }
    }
}

fn section(robot: &Robot, model: &SymbolicModel, part: Part) -> Section {
    let n = model.n;
    let name = |idx: &[usize]| entry_name(n, part, idx);
    let entry = |name: Label, value: &Poly| Entry {
        name,
        value: value.clone(),
    };
    let entries = match part {
        Part::B => upper(n)
            .map(|(i, j)| entry(name(&[i + 1, j + 1]), &model.b[i][j]))
            .collect(),
        Part::Christoffel => grid(n, n)
            .flat_map(|(i, j)| (j..n).map(move |k| (i, j, k)))
            .filter(|&(i, j, k)| !model.christoffel[i][j][k].is_zero())
            .map(|(i, j, k)| entry(name(&[i + 1, j + 1, k + 1]), &model.christoffel[i][j][k]))
            .collect(),
        Part::C => grid(n, n)
            .map(|(i, j)| entry(name(&[i + 1, j + 1]), &model.c[i][j]))
            .collect(),
        Part::G => (0..n).map(|i| entry(name(&[i + 1]), &model.g[i])).collect(),
        Part::Friction if has_friction(robot) => (0..n)
            .map(|i| entry(name(&[i + 1]), &model.friction[i]))
            .collect(),
        Part::Friction => Vec::new(),
        Part::Tau => {
            let tau = model.tau(robot, has_friction(robot));
            (0..n).map(|i| entry(name(&[i + 1]), &tau[i])).collect()
        }
        Part::Energy => vec![
            entry(Label::new("T", "T"), &model.kinetic),
            entry(Label::new("U", "U"), &model.potential),
        ],
        Part::Jacobian => grid(model.jacobian.len(), n)
            .map(|(r, j)| entry(name(&[r + 1, j + 1]), &model.jacobian[r][j]))
            .collect(),
        Part::Contact => (0..n)
            .map(|i| entry(name(&[i + 1]), &model.contact[i]))
            .collect(),
        Part::Y | Part::Pi | Part::Base => {
            unreachable!("regressor parts are built by regressor::Linear")
        }
    };
    let (title, note, empty) = heading(robot, n, part);
    Section {
        part,
        title,
        note,
        entries,
        empty,
    }
}

/// `# planar2: 2 joints (RR), standard DH`.
fn summary(robot: &Robot) -> String {
    let kinds: String = robot
        .links
        .iter()
        .map(|l| {
            if l.joint == JointKind::Revolute {
                'R'
            } else {
                'P'
            }
        })
        .collect();
    let general = robot
        .links
        .iter()
        .filter(|l| matches!(l.placement, crate::robot::Placement::General { .. }))
        .count();
    let conv = match robot.convention {
        Convention::Standard => "standard",
        Convention::Modified => "modified",
    };
    let conv = match general {
        0 => format!("{conv} DH"),
        g if g == robot.n() => "general joint placements".to_string(),
        _ => format!("{conv} DH and general joint placements"),
    };
    let joints = if robot.n() == 1 { "joint" } else { "joints" };
    let coupled = match robot.coupled.len() {
        0 => String::new(),
        c => {
            let pairs: Vec<String> = robot
                .coupled
                .iter()
                .map(|c| {
                    format!(
                        "the joint of {} follows {}",
                        link_joint(robot, c.follower),
                        link_joint(robot, c.leader)
                    )
                })
                .collect();
            format!(
                "; {c} coupled, so {} coordinates ({})",
                robot.dof(),
                pairs.join(", ")
            )
        }
    };
    format!(
        "{}: {} {joints} ({kinds}), {conv}{coupled}",
        robot.name,
        robot.n()
    )
}

/// The name of link `i`'s joint coordinate (`q2`) or, for a follower, its link's name.
fn link_joint(robot: &Robot, i: usize) -> String {
    match robot.coordinates().iter().position(|&c| c == i) {
        Some(r) => format!("q{}", r + 1),
        None => robot.links[i]
            .name
            .clone()
            .unwrap_or_else(|| format!("link {}", i + 1)),
    }
}

/// Width of a text line.
const TEXT_WIDTH: usize = 100;
/// Width of a LaTeX line, in average glyphs (A4, 2 cm margins, 10 pt).
const LATEX_WIDTH: f64 = 76.0;

/// Renders `parts` of the model of `robot` in `format`.
///
/// Text: a `# name: n joints (RR), standard DH` header (with description and source), then
/// one section per part (`B(q):`, `  b11 = …`). LaTeX: a standalone document with one
/// `align*` per section. Zero entries of B, C, g, J, … are printed (`= 0`); zero Christoffel
/// symbols are omitted. The output is deterministic.
///
/// A coefficient known only by its `f64` value (the products of a numeric angle's cosine
/// and sine, see [`crate::Residue`]) that has overflowed is an [`Numeric`](crate::Error::Numeric) error naming the
/// entry: its digits are lost, and `inf` is not a coefficient.
pub fn render(
    robot: &Robot,
    model: &SymbolicModel,
    parts: &[Part],
    format: Format,
) -> crate::Result<String> {
    // Regressor sections name the standard parameters, which live in the regressor's copy of
    // the symbol table (a superset of the robot's).
    let (secs, reg_robot) = sections_with(robot, model, parts);
    let names = reg_robot.as_ref().unwrap_or(robot);
    for e in secs.iter().flat_map(|s| &s.entries) {
        let lost = |q: &crate::Q| q.is_residue() && !q.to_f64().is_finite();
        if e.value.terms().iter().any(|(_, q)| lost(q)) {
            return Err(crate::Error::Numeric(format!(
                "`{}`: a coefficient is beyond f64's range (about 1.8e308): with a numeric \
                 angle, whose cosine and sine are carried in f64, the model's products of \
                 the description's values overflow; give the values in SI units, with \
                 magnitudes well inside the range of f64",
                e.name.text
            )));
        }
    }
    Ok(match format {
        Format::Text => render_text(names, &secs),
        Format::Latex => render_latex(names, &secs),
    })
}

/// One entry as text lines `  name = …` (continuations indented, starting with `+ `/`- `).
fn text_entry(robot: &Robot, e: &Entry, folds: &Folds, out: &mut String) {
    let pieces = expr_with(robot, &e.value, folds).pieces(robot, Format::Text);
    text_lines(&e.name.text, &pieces, out);
}

/// `  name = pieces` as text lines, broken before a `+`/`-` where a line would pass
/// [`TEXT_WIDTH`].
fn text_lines(name: &str, pieces: &[Piece], out: &mut String) {
    let prefix = format!("  {name} = ");
    let measure = |p: &Piece| match p {
        Piece::Text(s) | Piece::Open(s) | Piece::Close(s) => s.chars().count() as f64,
        Piece::Op(_) => 3.0,
    };
    let w = prefix.chars().count();
    let br = layout::breaks(pieces, TEXT_WIDTH as f64, w as f64, w as f64, 2.0, &measure);
    out.push_str(&prefix);
    let mut next = br.iter().peekable();
    for (i, p) in pieces.iter().enumerate() {
        match p {
            Piece::Text(s) | Piece::Open(s) | Piece::Close(s) => out.push_str(s),
            Piece::Op(minus) => {
                let op = if *minus { '-' } else { '+' };
                if next.peek() == Some(&&i) {
                    next.next();
                    out.push('\n');
                    out.push_str(&" ".repeat(w));
                    out.push(op);
                    out.push(' ');
                } else {
                    out.push(' ');
                    out.push(op);
                    out.push(' ');
                }
            }
        }
    }
    out.push('\n');
}

/// Every entry of `secs` rendered by `entry`, in order, on all cores.
fn rendered_entries(
    robot: &Robot,
    secs: &[Section],
    entry: fn(&Robot, &Entry, &Folds, &mut String),
) -> Vec<String> {
    let entries: Vec<&Entry> = secs.iter().flat_map(|s| &s.entries).collect();
    let folds = folds(robot, entries.iter().map(|e| &e.value));
    crate::par::map(&entries, |e| {
        let mut out = String::new();
        entry(robot, e, &folds, &mut out);
        out
    })
}

/// A section with its entries rendered (each one's lines or rows).
struct Rendered<'a> {
    title: &'a Label,
    note: Option<&'a Label>,
    empty: &'a Label,
    entries: Vec<String>,
}

/// The sections of `secs` with their entries rendered by `entry` (on all cores).
fn rendered<'a>(
    robot: &Robot,
    secs: &'a [Section],
    entry: fn(&Robot, &Entry, &Folds, &mut String),
) -> Vec<Rendered<'a>> {
    let mut entries = rendered_entries(robot, secs, entry).into_iter();
    secs.iter()
        .map(|s| Rendered {
            title: &s.title,
            note: s.note.as_ref(),
            empty: &s.empty,
            entries: entries.by_ref().take(s.entries.len()).collect(),
        })
        .collect()
}

fn render_text(robot: &Robot, secs: &[Section]) -> String {
    text_document(robot, None, &rendered(robot, secs, text_entry))
}

/// The text printout: the header (with `remark` as comment lines), then each section.
fn text_document(robot: &Robot, remark: Option<&Label>, secs: &[Rendered<'_>]) -> String {
    let mut out = format!("# {}\n", summary(robot));
    if let Some(d) = &robot.description {
        out.push_str(&format!("# {d}\n"));
    }
    if let Some(s) = &robot.source {
        out.push_str(&format!("# source: {s}\n"));
    }
    if let Some(r) = remark {
        for line in r.text.lines() {
            out.push_str(&format!("# {line}\n"));
        }
    }
    for s in secs {
        out.push('\n');
        match &s.note {
            Some(n) => out.push_str(&format!("{} ({}):\n", s.title.text, n.text)),
            None => out.push_str(&format!("{}:\n", s.title.text)),
        }
        if s.entries.is_empty() {
            out.push_str(&format!("  {}\n", s.empty.text));
        }
        for text in &s.entries {
            out.push_str(text);
        }
    }
    out
}

/// Escapes text for LaTeX text mode (non-ASCII characters without a LaTeX equivalent here
/// become `?`).
fn latex_escape(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '|' => out.push_str("\\textbar{}"),
            '–' => out.push_str("--"),
            '—' => out.push_str("---"),
            '‘' | '’' => out.push('\''),
            '“' => out.push_str("``"),
            '”' => out.push_str("''"),
            '×' => out.push_str("$\\times$"),
            'ä' | 'ö' | 'ü' | 'Ä' | 'Ö' | 'Ü' => {
                let base = match c {
                    'ä' => 'a',
                    'ö' => 'o',
                    'ü' => 'u',
                    'Ä' => 'A',
                    'Ö' => 'O',
                    _ => 'U',
                };
                out.push_str(&format!("\\\"{{{base}}}"));
            }
            'é' => out.push_str("\\'{e}"),
            'è' => out.push_str("\\`{e}"),
            c if c.is_ascii() => out.push(c),
            _ => out.push('?'),
        }
    }
    out
}

/// One entry as `align*` rows: `name &= … \\`, continued with `&\quad` rows; parentheses open
/// across a break are closed with `\right.` and reopened with `\left.`.
fn latex_entry(robot: &Robot, e: &Entry, folds: &Folds, out: &mut String) {
    let pieces = expr_with(robot, &e.value, folds).pieces(robot, Format::Latex);
    latex_rows(&e.name.latex, &pieces, out);
}

/// `name &= pieces` as `align*` rows (without the final `\\`), broken before a `+`/`-`
/// where a row would pass [`LATEX_WIDTH`].
fn latex_rows(name: &str, pieces: &[Piece], out: &mut String) {
    let measure = |p: &Piece| match p {
        Piece::Text(s) | Piece::Open(s) | Piece::Close(s) => layout::latex_width(s),
        Piece::Op(_) => 2.0,
    };
    let first = layout::latex_width(name) + 2.0;
    let br = layout::breaks(pieces, LATEX_WIDTH, first, first + 1.5, 2.0, &measure);
    out.push_str(&format!("{name} &= "));
    let mut depth = 0usize;
    let mut next = br.iter().peekable();
    for (i, p) in pieces.iter().enumerate() {
        match p {
            Piece::Text(s) => out.push_str(s),
            Piece::Open(s) => {
                depth += 1;
                out.push_str(s);
            }
            Piece::Close(s) => {
                depth = depth.saturating_sub(1);
                out.push_str(s);
            }
            Piece::Op(minus) => {
                let op = if *minus { '-' } else { '+' };
                if next.peek() == Some(&&i) {
                    next.next();
                    out.push_str(&"\\right.".repeat(depth));
                    out.push_str(" \\\\\n  &\\quad ");
                    out.push_str(&"\\left.".repeat(depth));
                    out.push_str(&format!("{{}} {op} "));
                } else {
                    out.push_str(&format!(" {op} "));
                }
            }
        }
    }
}

fn render_latex(robot: &Robot, secs: &[Section]) -> String {
    latex_document(robot, None, &rendered(robot, secs, latex_entry))
}

/// The LaTeX document: the header (with `remark` as a paragraph), then each section.
fn latex_document(robot: &Robot, remark: Option<&Label>, secs: &[Rendered<'_>]) -> String {
    let mut out = String::new();
    out.push_str("\\documentclass[10pt,a4paper]{article}\n");
    out.push_str("\\usepackage[margin=2cm]{geometry}\n");
    out.push_str("\\usepackage{amsmath}\n");
    out.push_str("\\allowdisplaybreaks\n");
    out.push_str("\\setlength{\\parindent}{0pt}\n");
    out.push_str("\\sloppy\n");
    out.push_str("\\begin{document}\n");
    out.push_str(&format!(
        "\\section*{{{}}}\n",
        latex_escape(&summary(robot))
    ));
    if let Some(d) = &robot.description {
        out.push_str(&format!("{}\n\n", latex_escape(d)));
    }
    if let Some(s) = &robot.source {
        out.push_str(&format!("Source: {}\n\n", latex_escape(s)));
    }
    out.push_str("Notation: $c_{i} = \\cos\\vartheta_{i}$, $s_{i} = \\sin\\vartheta_{i}$, $c_{ij\\dots} = \\cos(\\vartheta_{i} + \\vartheta_{j} + \\dots)$, $s_{ij\\dots} = \\sin(\\vartheta_{i} + \\vartheta_{j} + \\dots)$.\n");
    if let Some(r) = remark {
        out.push_str(&format!("\n{}\n", r.latex));
    }
    for s in secs {
        out.push_str(&format!("\n\\subsection*{{{}}}\n", s.title.latex));
        if let Some(n) = &s.note {
            out.push_str(&format!("{}\n", n.latex));
        }
        if s.entries.is_empty() {
            out.push_str(&format!("\n{}\n", s.empty.latex));
            continue;
        }
        out.push_str("\\begin{align*}\n");
        for (i, text) in s.entries.iter().enumerate() {
            out.push_str(text);
            out.push_str(if i + 1 < s.entries.len() {
                " \\\\\n"
            } else {
                "\n"
            });
        }
        out.push_str("\\end{align*}\n");
    }
    out.push_str("\\end{document}\n");
    out
}

/// What `robot`'s description assumes but could not be checked when it was read: for a
/// `base` or `tool` transform with symbolic entries, each condition of R Rᵀ = I and
/// det R = 1 that holds only for some values of the symbols (e.g. `c^2 + s^2 = 1` for a
/// rotation written with free symbols `c`, `s`), as a sentence to show the user. A
/// condition that fails for every value is an error when the description is read; an
/// empty list means everything was checked.
pub fn unchecked_conditions(robot: &Robot) -> Vec<String> {
    let mut out = Vec::new();
    for (name, m) in [("base", &robot.base), ("tool", &robot.tool)] {
        let Some(m) = m else { continue };
        for c in crate::read::rotation_conditions(m) {
            let v = &c.value + &Poly::constant(c.want.clone());
            let shown = if c.what.contains("not checked") {
                String::new()
            } else {
                format!(
                    ": {} = {}",
                    crate::read::expr::truncate_text(&format_poly(robot, &v, Format::Text)),
                    c.want
                )
            };
            out.push(format!(
                "`{name}`: the rotation part has symbolic entries, so {} could not be checked{shown} is assumed",
                c.what
            ));
        }
    }
    out
}
