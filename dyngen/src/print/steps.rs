//! The printout of a chain whose closed forms are not derived
//! ([`crate::model::graph_only`]: numeric chains of 7 joints or more, and numeric angles kept
//! by their residues) and are long ([`super::Printout::of`]). Their expanded closed forms run
//! to megabytes, so each part is printed as
//! the computation that evaluates it, the expression graph the generated code runs: the values
//! used more than once are named `x1`, `x2`, … in evaluation order, then each entry is written
//! over them. The Christoffel symbols are the graph's derivatives of B
//! (c_ijk = ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i)).
//!
//! One file: the computations of a long chain printed step by step, one walk over the lowered
//! graphs with its naming of intermediate quantities.

use super::regressor::{y_heading, Linear};
use super::{
    entry_name, grid, has_friction, heading, latex_document, latex_entry, latex_rows,
    text_document, text_entry, text_lines, upper, Format, Label, Part, Rendered,
};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input, Node};
use crate::ir::{Func, Function};
use crate::robot::{JointVar, Robot};
use expr_pieces::Writer;

/// Why the closed forms of `robot` are not expanded, for the printout's header.
fn reason(robot: &Robot) -> &'static str {
    if crate::model::recursive::has_residues(robot) {
        "its numeric angles are not multiples of pi/2"
    } else {
        "it has 7 joints or more with numeric geometry"
    }
}

/// One section: its heading and its entries, each a node of the section's graph (or, for the
/// contact term, a sum written over the Jacobian's entries).
struct Steps {
    graph: Graph,
    entries: Vec<(Label, Value)>,
}

impl Steps {
    /// The graph nodes of the entries (the contact term's sums have none).
    fn nodes(&self) -> Vec<Id> {
        self.entries
            .iter()
            .filter_map(|(_, v)| match v {
                Value::Node(id) => Some(*id),
                Value::Contact(_) => None,
            })
            .collect()
    }
}

enum Value {
    Node(Id),
    /// Σ_r J_ri h_r: the (row, name) of the non-zero Jacobian entries of the column.
    Contact(Vec<(usize, Label)>),
}

/// Renders `parts` of `robot` as computations (see the module documentation). The output is
/// deterministic.
///
/// # Errors
/// As [`crate::lower::lower_model`].
pub fn render_steps(robot: &Robot, parts: &[Part], format: Format) -> Result<String> {
    // The base regressor needs the whole lowering; the model's parts need less.
    let (functions, params, base_names) = if parts.contains(&Part::Y) {
        let l = crate::lower::lower(robot)?;
        (l.functions, l.params, l.base_names)
    } else {
        let (functions, params) = crate::lower::lower_model(robot)?;
        (functions, params, Vec::new())
    };
    let get = |func: Func| {
        functions
            .iter()
            .find(|f| f.func == func)
            .expect("the lowering has every function of the model")
    };
    let n = robot.dof();
    let linear = parts
        .iter()
        .any(|p| matches!(p, Part::Pi | Part::Base))
        .then(|| Linear::for_graphs(robot));
    // Each part: a computation with its heading, or (π, the base parameters) the closed-form
    // sections of the numeric recursion's base parameters.
    let pieces: Vec<Piece> = parts
        .iter()
        .map(|&part| match (part, &linear) {
            (Part::Pi | Part::Base, Some(l)) => Piece::Closed(l.sections(part)),
            _ => {
                let s = steps(robot, part, n, &get);
                let (title, note, empty) = match part {
                    Part::Y => {
                        let names: Vec<&str> = base_names.iter().map(String::as_str).collect();
                        y_heading(n, &names)
                    }
                    _ => heading(robot, n, part),
                };
                let note = with_ops(note.as_ref(), &s);
                Piece::Steps(Box::new((s, (title, note, empty))))
            }
        })
        .collect();
    let names = Names::new(robot, params);
    // The closed-form sections name the standard parameters from the regressor's symbols.
    let symbols = linear.as_ref().map_or(robot, |l| &l.reg.robot);
    let entry = match format {
        Format::Text => text_entry,
        Format::Latex => latex_entry,
    };
    let mut rendered: Vec<Rendered<'_>> = Vec::new();
    for piece in &pieces {
        match piece {
            Piece::Steps(b) => rendered.push({
                let (s, (title, note, empty)) = &**b;
                Rendered {
                    title,
                    note: note.as_ref(),
                    empty,
                    entries: section_lines(&names, s, format),
                }
            }),
            Piece::Closed(secs) => rendered.extend(super::rendered(symbols, secs, entry)),
        }
    }
    let why = reason(robot);
    let remark = Label::new(
        format!(
            "The closed forms are not expanded ({why}: they would run to megabytes).\nEach part \
             is the computation that evaluates it, as the generated code does: x1, x2, ... are \
             the values used more than once,\nin order; constants are the f64 values of the \
             model's exact coefficients."
        ),
        format!(
            "The closed forms are not expanded ({}: they would run to megabytes). Each part is \
             the computation that evaluates it, as the generated code does: $x_1, x_2, \\dots$ \
             are the values used more than once, in order; constants are the \\texttt{{f64}} \
             values of the model's exact coefficients.",
            why.replace("pi/2", "$\\pi/2$")
        ),
    );
    Ok(match format {
        Format::Text => text_document(robot, Some(&remark), &rendered),
        Format::Latex => latex_document(robot, Some(&remark), &rendered),
    })
}

/// Renders `parts` (B, C, g, friction, τ, the base regressor Y_b) of the free-flyer `robot`
/// as computations, in
/// Pinocchio's conventions (rows and columns 1–6 the base: linear then angular, base frame;
/// then the joints), with gravity as the vector g_b = Rᵀ g0 in the base frame (`gb_x`,
/// `gb_y`, `gb_z`): B and C depend on the joint coordinates only (C also on v), g on them and
/// g_b. Deterministic.
///
/// # Errors
/// [`crate::Error::Request`] for a part not printed for a free-flyer (the Christoffel
/// symbols, the energies, the Jacobian, the contact term, π and the base parameters); as
/// [`crate::lower::floating::FloatingModel::printed`] and, for Y,
/// [`crate::lower::floating_regressor::FloatingRegressor::printed`].
pub fn render_floating(robot: &Robot, parts: &[Part], format: Format) -> Result<String> {
    let printed = [
        Part::B,
        Part::C,
        Part::G,
        Part::Friction,
        Part::Tau,
        Part::Y,
    ];
    if let Some(p) = parts.iter().find(|p| !printed.contains(p)) {
        let why = match p {
            Part::Pi | Part::Base => {
                "the columns of `Y` name the base parameters, a generated module holds PI and \
                 PIB"
            }
            _ => "its velocities are the base's twist, not coordinate rates",
        };
        return Err(crate::Error::Request(format!(
            "`{p}` is not printed for a free-flyer ({why}): print `--only \
             B,C,g,friction,tau,Y`, or `eval` it"
        )));
    }
    let values = robot.param_values(&[])?;
    let free: Vec<(String, crate::poly::Var)> = robot
        .params
        .iter()
        .filter(|p| !p.substituted && !values.contains_key(&p.var))
        .map(|p| (p.name.clone(), p.var))
        .collect();
    let vars: Vec<crate::poly::Var> = free.iter().map(|f| f.1).collect();
    let leaves = crate::lower::Leaves::new(robot, &values, &vars)?;
    let mut functions =
        crate::lower::floating::FloatingModel::printed(&leaves, robot, vars.len() as u32)?;
    // The base regressor, gravity as g_b too; the names of its columns.
    let base_names = if parts.contains(&Part::Y) {
        let (fr, yb) = crate::lower::floating_regressor::FloatingRegressor::printed(
            robot,
            &values,
            vars.len() as u32,
        )?;
        functions.push(yb);
        fr.base_names()
    } else {
        Vec::new()
    };
    let get = |func: Func| {
        functions
            .iter()
            .find(|f| f.func == func)
            .expect("the free-flyer's printed functions")
    };
    let nv = 6 + robot.dof();
    let mut names = Names::new(robot, free.into_iter().map(|f| f.0).collect());
    names.floating = true;
    for (t, l) in [("gb_x", "g^b_x"), ("gb_y", "g^b_y"), ("gb_z", "g^b_z")] {
        names.params.push((t.to_string(), l.to_string()));
    }
    let rendered: Vec<(Steps, Heading)> = parts
        .iter()
        .map(|&part| {
            let s = steps(robot, part, nv, &get);
            let (title, note, empty) = match part {
                Part::Y => {
                    let names: Vec<&str> = base_names.iter().map(String::as_str).collect();
                    y_heading(nv, &names)
                }
                _ => floating_heading(robot, nv, part),
            };
            let note = with_ops(note.as_ref(), &s);
            (s, (title, note, empty))
        })
        .collect();
    let rendered: Vec<Rendered<'_>> = rendered
        .iter()
        .map(|(s, (title, note, empty))| Rendered {
            title,
            note: note.as_ref(),
            empty,
            entries: section_lines(&names, s, format),
        })
        .collect();
    let remark = Label::new(
        "A floating base (Pinocchio's free-flyer): q = [x, y, z, qx, qy, qz, qw, joints], v = \
         [vx, vy, vz, wx, wy, wz, joint rates]\n(the base's twist in the base frame); index 1-6 \
         is the base (linear, then angular), 7... the joints. Gravity enters as\ngb = R^T g0, \
         the gravity vector in the base frame (R the base orientation). Each part is the \
         computation that evaluates it:\nx1, x2, ... are the values used more than once, in \
         order; constants are the f64 values of the model's exact coefficients.",
        "A floating base (Pinocchio's free-flyer): $q = [x, y, z, q_x, q_y, q_z, q_w, \
         q_{\\mathrm{joints}}]$, $v = [v_x, v_y, v_z, \\omega_x, \\omega_y, \\omega_z, \
         \\dot q_{\\mathrm{joints}}]$ (the base's twist in the base frame); indices 1--6 are \
         the base (linear, then angular), 7\\dots{} the joints. Gravity enters as $g^b = R^T \
         g_0$, the gravity vector in the base frame ($R$ the base orientation). Each part is \
         the computation that evaluates it: $x_1, x_2, \\dots$ are the values used more than \
         once, in order; constants are the \\texttt{f64} values of the model's exact \
         coefficients.",
    );
    Ok(match format {
        Format::Text => text_document(robot, Some(&remark), &rendered),
        Format::Latex => latex_document(robot, Some(&remark), &rendered),
    })
}

/// The heading of `part` of a free-flyer (see [`render_floating`]).
fn floating_heading(robot: &Robot, nv: usize, part: Part) -> Heading {
    let none = Label::new("(none)", "None.");
    match part {
        Part::C => (
            Label::new("C(q, v)", "Matrix $C(q, v)$"),
            Some(Label::new(
                "Pinocchio's computeCoriolisMatrix: C v + g = h, Bdot - 2C skew-symmetric",
                "Pinocchio's \\texttt{computeCoriolisMatrix}: $C v + g = h$, $\\dot B - 2C$ skew-symmetric.",
            )),
            none,
        ),
        Part::G => (
            Label::new("g(q, gb)", "Gravity vector $g(q, g^b)$"),
            Some(Label::new(
                "linear in gb = R^T g0",
                "Linear in $g^b = R^T g_0$.",
            )),
            none,
        ),
        Part::Tau => (
            Label::new("equations of motion", "Equations of motion"),
            Some(Label::new(
                "tau = B(q)*vd + C(q, v)*v + g(q, gb) + friction; rows 1-6: the wrench on the base (force, moment), base frame",
                "$\\tau = B(q)\\,\\dot v + C(q, v)\\,v + g(q, g^b)$ + friction; rows 1--6 are the wrench on the base (force, moment), in the base frame.",
            )),
            none,
        ),
        _ => heading(robot, nv, part),
    }
}

/// A section's title, note and what it says without entries.
type Heading = (Label, Option<Label>, Label);

/// A part of the printout: a computation with its heading, or closed-form sections.
enum Piece {
    Steps(Box<(Steps, Heading)>),
    Closed(Vec<super::Section>),
}

/// The section's note with its operation count appended.
fn with_ops(note: Option<&Label>, s: &Steps) -> Option<Label> {
    let outs = s.nodes();
    if outs.is_empty() {
        return note.cloned();
    }
    let ops = s.graph.count(&outs).arith();
    let (t, l) = (
        format!("{ops} + - * /"),
        format!("{ops} operations $+ - \\times \\div$."),
    );
    Some(match note {
        Some(n) => Label::new(format!("{}; {t}", n.text), format!("{} {l}", n.latex)),
        None => Label::new(t, l),
    })
}

/// The graph and the entries of `part`.
fn steps<'a>(robot: &Robot, part: Part, n: usize, get: &impl Fn(Func) -> &'a Function) -> Steps {
    let mut graph = Graph::new();
    let name = |idx: &[usize]| entry_name(n, part, idx);
    let take = |g: &mut Graph, f: &Function, picks: &[usize]| -> Vec<Id> {
        let outs: Vec<Id> = picks.iter().map(|&k| f.outputs[k]).collect();
        g.import(&f.graph, &outs, |g, x| g.input(x))
    };
    let entries: Vec<(Label, Value)> = match part {
        Part::B | Part::C | Part::G | Part::Friction | Part::Tau | Part::Jacobian => {
            let (func, idx): (Func, Vec<Vec<usize>>) = match part {
                Part::B => (Func::Inertia, upper(n).map(|(i, j)| vec![i, j]).collect()),
                Part::C => (
                    Func::Coriolis,
                    grid(n, n).map(|(i, j)| vec![i, j]).collect(),
                ),
                Part::G => (Func::Gravity, (0..n).map(|i| vec![i]).collect()),
                Part::Friction if has_friction(robot) => {
                    (Func::Friction, (0..n).map(|i| vec![i]).collect())
                }
                Part::Friction => (Func::Friction, Vec::new()),
                Part::Tau => (Func::InverseDynamics, (0..n).map(|i| vec![i]).collect()),
                _ => (
                    Func::Jacobian,
                    grid(6, n).map(|(r, j)| vec![r, j]).collect(),
                ),
            };
            let cols = if idx.first().is_some_and(|i| i.len() == 2) {
                n
            } else {
                1
            };
            let picks: Vec<usize> = idx
                .iter()
                .map(|i| i.iter().fold(0, |acc, &k| acc * cols + k))
                .collect();
            let ids = take(&mut graph, get(func), &picks);
            idx.iter()
                .zip(ids)
                .map(|(i, id)| {
                    let one: Vec<usize> = i.iter().map(|k| k + 1).collect();
                    (name(&one), Value::Node(id))
                })
                .collect()
        }
        Part::Christoffel => christoffel(&mut graph, get(Func::Inertia), n),
        Part::Energy => {
            let t = take(&mut graph, get(Func::KineticEnergy), &[0]);
            let u = take(&mut graph, get(Func::PotentialEnergy), &[0]);
            vec![
                (Label::new("T", "T"), Value::Node(t[0])),
                (Label::new("U", "U"), Value::Node(u[0])),
            ]
        }
        Part::Contact => {
            let jac = get(Func::Jacobian);
            (0..n)
                .map(|i| {
                    let rows = (0..6)
                        .filter(|&r| jac.graph.as_const(jac.outputs[r * n + i]) != Some(0.0))
                        .map(|r| (r, entry_name(n, Part::Jacobian, &[r + 1, i + 1])))
                        .collect();
                    (name(&[i + 1]), Value::Contact(rows))
                })
                .collect()
        }
        Part::Y => {
            let f = get(Func::BaseRegressor);
            let pb = f.outputs.len() / n.max(1);
            let width = n.max(pb);
            let picks: Vec<(usize, usize)> = grid(n, pb)
                .filter(|&(i, j)| f.graph.as_const(f.outputs[i * pb + j]) != Some(0.0))
                .collect();
            let outs: Vec<usize> = picks.iter().map(|&(i, j)| i * pb + j).collect();
            let ids = take(&mut graph, f, &outs);
            picks
                .iter()
                .zip(ids)
                .map(|(&(i, j), id)| {
                    let (t, l) = super::index_names(width, &[i + 1, j + 1]);
                    (
                        Label::new(format!("yb{t}"), format!("y^{{b}}_{{{l}}}")),
                        Value::Node(id),
                    )
                })
                .collect()
        }
        Part::Pi | Part::Base => unreachable!("{part} is printed from the base parameters"),
    };
    Steps { graph, entries }
}

/// The non-zero c_ijk (j ≤ k) from the derivatives of B's graph with respect to each q_k
/// (the chain rule at the trig-table leaves, as for ∂τ/∂q).
fn christoffel(graph: &mut Graph, inertia: &Function, n: usize) -> Vec<(Label, Value)> {
    let (mut d, db) = inertia
        .graph
        .directional(&inertia.outputs, n, crate::lower::d_dq);
    let half = d.constant(0.5);
    let mut found = Vec::new();
    for (i, j) in grid(n, n) {
        for k in j..n {
            let a = d.add(db[k][i * n + j], db[j][i * n + k]);
            let b = d.sub(a, db[i][j * n + k]);
            let c = d.mul(half, b);
            if d.as_const(c) != Some(0.0) {
                found.push((i, j, k, c));
            }
        }
    }
    let outs: Vec<Id> = found.iter().map(|f| f.3).collect();
    let ids = graph.import(&d, &outs, |g, x| g.input(x));
    found
        .iter()
        .zip(ids)
        .map(|(&(i, j, k, _), id)| {
            (
                entry_name(n, Part::Christoffel, &[i + 1, j + 1, k + 1]),
                Value::Node(id),
            )
        })
        .collect()
}

/// The names of the graph's inputs, as the closed forms write them.
struct Names {
    /// (text, LaTeX) of cos θ_i, sin θ_i, q_i, q̇_i, q̈_i, sgn(q̇_i) for each coordinate.
    joints: Vec<[(String, String); 6]>,
    /// The `Params` fields.
    params: Vec<(String, String)>,
    /// A free-flyer's layout: q = [base 7, joints], v = [base 6, joints] (the joints' cos,
    /// sin by joint).
    floating: bool,
}

impl Names {
    fn new(robot: &Robot, params: Vec<String>) -> Names {
        let sym = |v| {
            (
                robot.symbols.name(v).to_string(),
                robot.symbols.latex(v).to_string(),
            )
        };
        let joints = robot
            .coordinates()
            .iter()
            .enumerate()
            .map(|(i, &l)| {
                let link = &robot.links[l];
                let (c, s) = match link.q {
                    JointVar::Revolute { angle } => (
                        sym(crate::poly::Var::cos(angle)),
                        sym(crate::poly::Var::sin(angle)),
                    ),
                    JointVar::Prismatic { .. } => (
                        (format!("cos(q{})", i + 1), format!("\\cos q_{{{}}}", i + 1)),
                        (format!("sin(q{})", i + 1), format!("\\sin q_{{{}}}", i + 1)),
                    ),
                };
                let q = (format!("q{}", i + 1), format!("q_{{{}}}", i + 1));
                [c, s, q, sym(link.qd), sym(link.qdd), sym(link.sgn)]
            })
            .collect();
        let params = params
            .into_iter()
            .map(|p| {
                let latex = robot
                    .params
                    .iter()
                    .find(|q| q.name == p)
                    .map(|q| robot.symbols.latex(q.var).to_string())
                    .unwrap_or_else(|| p.clone());
                (p, latex)
            })
            .collect();
        Names {
            joints,
            params,
            floating: false,
        }
    }

    fn input(&self, x: Input, format: Format) -> String {
        let pick = |(t, l): &(String, String)| match format {
            Format::Text => t.clone(),
            Format::Latex => l.clone(),
        };
        let joint = |i: u32, k: usize| pick(&self.joints[i as usize][k]);
        if self.floating {
            // The base's coordinates: position, quaternion; twist and its rate (base frame).
            const Q: [(&str, &str); 7] = [
                ("x", "x"),
                ("y", "y"),
                ("z", "z"),
                ("qx", "q_x"),
                ("qy", "q_y"),
                ("qz", "q_z"),
                ("qw", "q_w"),
            ];
            const V: [(&str, &str); 6] = [
                ("vx", "v_x"),
                ("vy", "v_y"),
                ("vz", "v_z"),
                ("wx", "\\omega_x"),
                ("wy", "\\omega_y"),
                ("wz", "\\omega_z"),
            ];
            let base = |(t, l): (&str, &str)| pick(&(t.to_string(), l.to_string()));
            let dot = |(t, l): (&str, &str)| pick(&(format!("{t}d"), format!("\\dot {l}")));
            match x {
                Input::Q(k) if k < 7 => return base(Q[k as usize]),
                Input::Q(k) => return joint(k - 7, 2),
                Input::Qd(k) if k < 6 => return base(V[k as usize]),
                Input::Qdd(k) if k < 6 => return dot(V[k as usize]),
                Input::Qd(k) => return joint(k - 6, 3),
                Input::Qdd(k) => return joint(k - 6, 4),
                Input::Sgn(k) => return joint(k - 6, 5),
                _ => {}
            }
        }
        match x {
            Input::Cos(i) => joint(i, 0),
            Input::Sin(i) => joint(i, 1),
            Input::Q(i) => joint(i, 2),
            Input::Qd(i) => joint(i, 3),
            Input::Qdd(i) => joint(i, 4),
            Input::Sgn(i) => joint(i, 5),
            Input::Param(k) => pick(&self.params[k as usize]),
            Input::Tau(i) => pick(&(format!("tau{}", i + 1), format!("\\tau_{{{}}}", i + 1))),
            Input::Pi(k) => pick(&(format!("pi{}", k + 1), format!("\\pi_{{{}}}", k + 1))),
        }
    }
}

/// Longest chain of inlined operations before a value is named anyway (keeps the printer's
/// recursion shallow and the lines readable).
const MAX_INLINE_DEPTH: usize = 24;

/// The rendered intermediates and entries of a section.
fn section_lines(names: &Names, s: &Steps, format: Format) -> Vec<String> {
    let outs = s.nodes();
    let g = &s.graph;
    let nodes = g.nodes();
    let live = g.live(&outs);
    // References to each node: by live users (through negations, which are never named) and
    // by the entries.
    let mut uses = vec![0usize; nodes.len()];
    for (i, node) in nodes.iter().enumerate() {
        if live[i] {
            for c in node.children() {
                uses[c.index()] += 1;
            }
        }
    }
    for o in &outs {
        uses[o.index()] += 1;
    }
    let mut named = vec![false; nodes.len()];
    let mut depth = vec![0usize; nodes.len()];
    for (i, node) in nodes.iter().enumerate() {
        if !live[i] || matches!(node, Node::Const(_) | Node::Input(_)) {
            continue;
        }
        let d = 1 + node
            .children()
            .map(|c| {
                if named[c.index()] {
                    0
                } else {
                    depth[c.index()]
                }
            })
            .max()
            .unwrap_or(0);
        let operation = !matches!(node, Node::Neg(_));
        named[i] = operation && (uses[i] > 1 || d > MAX_INLINE_DEPTH);
        depth[i] = if named[i] { 0 } else { d };
    }
    let mut label: Vec<Option<(String, String)>> = vec![None; nodes.len()];
    let mut lines = Vec::new();
    let mut count = 0;
    for i in 0..nodes.len() {
        if !named[i] {
            continue;
        }
        count += 1;
        let w = Writer {
            graph: g,
            names,
            label: &label,
            format,
        };
        let pieces = w.pieces(Id::from_index(i));
        let name = (format!("x{count}"), format!("x_{{{count}}}"));
        lines.push(line(&name, &pieces, format));
        label[i] = Some(name);
    }
    let w = Writer {
        graph: g,
        names,
        label: &label,
        format,
    };
    for (name, v) in &s.entries {
        let pieces = match v {
            Value::Node(id) => match &label[id.index()] {
                Some(l) => vec![expr_pieces::text(match format {
                    Format::Text => &l.0,
                    Format::Latex => &l.1,
                })],
                None => w.pieces(*id),
            },
            Value::Contact(rows) => expr_pieces::contact(rows, format),
        };
        lines.push(line(
            &(name.text.clone(), name.latex.clone()),
            &pieces,
            format,
        ));
    }
    lines
}

/// One `name = …` as text lines or `align*` rows (the rows joined by the document).
fn line(name: &(String, String), pieces: &[super::Piece], format: Format) -> String {
    let mut out = String::new();
    match format {
        Format::Text => text_lines(&name.0, pieces, &mut out),
        Format::Latex => latex_rows(&name.1, pieces, &mut out),
    }
    out
}

/// Graph nodes as pieces of text or LaTeX: sums and products flattened through inlined
/// nodes, signs pulled to the front, constants first in products.
mod expr_pieces {
    use super::super::Piece;
    use super::{Format, Label, Names};
    use crate::ir::graph::{Graph, Id, Node};

    pub(super) fn text(s: &str) -> Piece {
        Piece::Text(s.to_string())
    }

    /// Σ_r J_ri h_r over the given rows.
    pub(super) fn contact(rows: &[(usize, Label)], format: Format) -> Vec<Piece> {
        if rows.is_empty() {
            return vec![text("0")];
        }
        let mut out = Vec::new();
        for (k, (r, name)) in rows.iter().enumerate() {
            if k > 0 {
                out.push(Piece::Op(false));
            }
            out.push(Piece::Text(match format {
                Format::Text => format!("{}*h{}", name.text, r + 1),
                Format::Latex => format!("{}\\, h_{{{}}}", name.latex, r + 1),
            }));
        }
        out
    }

    /// What a node is written inside of.
    #[derive(Copy, Clone, PartialEq)]
    enum Ctx {
        /// An entry, or a parenthesised or fraction part: a sum needs no parentheses.
        Top,
        /// A factor of a product or a divisor: sums (and, as divisors, products) get
        /// parentheses.
        Factor,
        /// A divisor in text: products get parentheses too.
        Divisor,
    }

    pub(super) struct Writer<'a> {
        pub graph: &'a Graph,
        pub names: &'a Names,
        /// The names of the values written before (text, LaTeX).
        pub label: &'a [Option<(String, String)>],
        pub format: Format,
    }

    impl Writer<'_> {
        /// The pieces of node `id` written out (its own name is not used).
        pub(super) fn pieces(&self, id: Id) -> Vec<Piece> {
            let mut out = Vec::new();
            self.node(id, Ctx::Top, &mut out);
            out
        }

        fn name(&self, id: Id) -> Option<&str> {
            self.label[id.index()].as_ref().map(|l| match self.format {
                Format::Text => l.0.as_str(),
                Format::Latex => l.1.as_str(),
            })
        }

        fn at(&self, id: Id) -> Node {
            self.graph.nodes()[id.index()]
        }

        /// `(negated, id)` with negations and a negative constant's sign taken off.
        fn unsigned(&self, id: Id) -> (bool, Id, Option<f64>) {
            let mut neg = false;
            let mut id = id;
            loop {
                if self.name(id).is_some() {
                    return (neg, id, None);
                }
                match self.at(id) {
                    Node::Neg(a) => {
                        neg = !neg;
                        id = a;
                    }
                    Node::Const(b) => {
                        let x = f64::from_bits(b);
                        return (neg ^ (x < 0.0), id, Some(x.abs()));
                    }
                    _ => return (neg, id, None),
                }
            }
        }

        /// The terms of an inlined sum: (minus, term).
        fn terms(&self, id: Id, minus: bool, out: &mut Vec<(bool, Id)>) {
            let (neg, id, _) = self.unsigned(id);
            let minus = minus ^ neg;
            if self.name(id).is_none() {
                match self.at(id) {
                    Node::Add(a, b) => {
                        self.terms(a, minus, out);
                        self.terms(b, minus, out);
                        return;
                    }
                    Node::Sub(a, b) => {
                        self.terms(a, minus, out);
                        self.terms(b, !minus, out);
                        return;
                    }
                    _ => {}
                }
            }
            out.push((minus, id));
        }

        /// The factors of an inlined product, with its sign.
        fn factors(&self, id: Id, neg: &mut bool, out: &mut Vec<Id>) {
            let (n, id, _) = self.unsigned(id);
            *neg ^= n;
            if self.name(id).is_none() {
                if let Node::Mul(a, b) = self.at(id) {
                    self.factors(a, neg, out);
                    self.factors(b, neg, out);
                    return;
                }
            }
            out.push(id);
        }

        fn node(&self, id: Id, ctx: Ctx, out: &mut Vec<Piece>) {
            let (mut neg, core, _) = self.unsigned(id);
            let inlined = self.name(core).is_none();
            match self.at(core) {
                Node::Add(..) | Node::Sub(..) if inlined => {
                    // −(a + b) is written −a − b.
                    let mut ts = Vec::new();
                    self.terms(core, neg, &mut ts);
                    let wrap = ctx != Ctx::Top;
                    if wrap {
                        self.open(out);
                    }
                    for (k, &(minus, t)) in ts.iter().enumerate() {
                        let (n, fs) = self.product(t);
                        let minus = minus ^ n;
                        if k == 0 {
                            if minus {
                                out.push(text("-"));
                            }
                        } else {
                            out.push(Piece::Op(minus));
                        }
                        self.factors_out(&fs, Ctx::Top, out);
                    }
                    if wrap {
                        self.close(out);
                    }
                }
                _ => {
                    let fs = if inlined && matches!(self.at(core), Node::Mul(..)) {
                        let (n, fs) = self.product(core);
                        neg ^= n;
                        fs
                    } else {
                        vec![core]
                    };
                    let wrap = (neg && ctx != Ctx::Top) || (fs.len() > 1 && ctx == Ctx::Divisor);
                    if wrap {
                        self.open(out);
                    }
                    if neg {
                        out.push(text("-"));
                    }
                    self.factors_out(&fs, if wrap { Ctx::Top } else { ctx }, out);
                    if wrap {
                        self.close(out);
                    }
                }
            }
        }

        /// The factors of a product (through inlined products and signs): its sign and the
        /// factors, constants first, the rest in graph order.
        fn product(&self, id: Id) -> (bool, Vec<Id>) {
            let mut neg = false;
            let mut fs = Vec::new();
            self.factors(id, &mut neg, &mut fs);
            let konst = |f: Id| self.name(f).is_none() && matches!(self.at(f), Node::Const(_));
            fs.sort_by_key(|&f| (!konst(f), f));
            (neg, fs)
        }

        /// Factors written side by side (`*` in text; a space, or `\cdot` before a number, in
        /// LaTeX).
        fn factors_out(&self, fs: &[Id], ctx: Ctx, out: &mut Vec<Piece>) {
            for (k, &f) in fs.iter().enumerate() {
                if k > 0 {
                    let konst = self.name(f).is_none() && matches!(self.at(f), Node::Const(_));
                    out.push(text(match (self.format, konst) {
                        (Format::Text, _) => "*",
                        (Format::Latex, true) => " \\cdot ",
                        (Format::Latex, false) => " ",
                    }));
                }
                self.atom(f, if fs.len() > 1 { Ctx::Factor } else { ctx }, out);
            }
        }

        /// A node that is not a sum, product or negation written inline: its name, a
        /// number, an input, a quotient or a square root (a sum or product inside, in
        /// parentheses where `ctx` needs them).
        fn atom(&self, id: Id, ctx: Ctx, out: &mut Vec<Piece>) {
            let latex = self.format == Format::Latex;
            if let Some(n) = self.name(id) {
                out.push(text(n));
                return;
            }
            match self.at(id) {
                Node::Const(b) => out.push(Piece::Text(number(f64::from_bits(b).abs()))),
                Node::Input(x) => out.push(Piece::Text(self.names.input(x, self.format))),
                Node::Div(a, b) if latex => {
                    out.push(text("\\frac{"));
                    self.node(a, Ctx::Top, out);
                    out.push(text("}{"));
                    self.node(b, Ctx::Top, out);
                    out.push(text("}"));
                }
                Node::Div(a, b) => {
                    let wrap = ctx == Ctx::Divisor;
                    if wrap {
                        self.open(out);
                    }
                    self.node(a, Ctx::Factor, out);
                    out.push(text("/"));
                    self.node(b, Ctx::Divisor, out);
                    if wrap {
                        self.close(out);
                    }
                }
                Node::Sqrt(a) => {
                    out.push(text(if latex { "\\sqrt{" } else { "sqrt(" }));
                    self.node(a, Ctx::Top, out);
                    out.push(text(if latex { "}" } else { ")" }));
                }
                Node::Add(..) | Node::Sub(..) | Node::Mul(..) | Node::Neg(_) => {
                    self.node(id, ctx, out)
                }
            }
        }

        fn open(&self, out: &mut Vec<Piece>) {
            out.push(Piece::open(self.format));
        }

        fn close(&self, out: &mut Vec<Piece>) {
            out.push(Piece::close(self.format));
        }
    }

    /// The shortest decimal that reads back as `x` (`0.25`, `3.377e-9`).
    fn number(x: f64) -> String {
        let e = format!("{x:e}");
        let exp: i32 = e
            .split_once('e')
            .and_then(|(_, k)| k.parse().ok())
            .unwrap_or(0);
        if (-4..15).contains(&exp) {
            format!("{x}")
        } else {
            e
        }
    }
}
