//! URDF input: a serial chain read from a URDF file into the same exact [`Robot`] as the YAML
//! description gives.
//!
//! - The chain runs from the root link (the tree's root, or [`Config::root`]: any
//!   ancestor of the tip, held fixed as the base) to the tip link ([`Config::tip`];
//!   without one, a tree that branches into two moving subtrees is modelled whole, its
//!   joints depth first from the root with a link's children by joint name, Pinocchio's
//!   order, each coordinate's link hanging from the nearest moving link above it). Its `revolute`,
//!   `continuous` (both revolute here) and `prismatic` joints are the coordinates, each a link
//!   with a general placement ([`Placement::General`]): frame i−1 ← frame i =
//!   `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll) · Motion(axis, q)`, the child link's frame being
//!   frame i, as URDF defines it.
//! - Every other moving joint below the root is **locked**: beyond the tip, on side branches,
//!   mimic joints off the chain, and chain joints named in [`Config::lock`]. It is held
//!   at its `lock` value (default 0; a mimic joint at multiplier · leader + offset when its
//!   leader is held too). Fixed and locked joints are merged exactly: the child subtree is a
//!   rigid body added to the moving link it hangs from (masses added, first moments and
//!   inertias about the link frame's origin summed, inertias rotated and shifted with
//!   Steiner's theorem), and the frames after the last coordinate make the tool transform.
//!   What hangs from the root without a coordinate in between is the fixed base and does not
//!   enter the model; nor does anything above the root.
//! - A mimic joint on the chain whose leader is a coordinate of the chain (directly or through
//!   other followers) is a coupled joint ([`super::Coupled`]): a link of the chain whose
//!   coordinate is the leader's (see [`crate::model::coupling`]). Its symbols are named `cf1`,
//!   `qdf1`, …; the coordinates are numbered 1, 2, … in chain order. A coupling that would not
//!   stay polynomial in the leader's cos and sin (revolute with prismatic, a revolute
//!   multiplier other than ±1) is an error at its `<mimic>`.
//! - Gravity is `[0, 0, -g]` with the parameter `g = 9.81` (`--set g=…`), or
//!   [`Config::gravity`].
//! - Numbers are exact: a decimal is its rational; an rpy angle within 1e-12 of a multiple of
//!   π/2 is that multiple (exact 0/±1), any other angle an exact rational point of the unit
//!   circle (`rational_point`), so constant angles add no symbols. An axis of
//!   length exactly 1 or along a coordinate axis is exact; any other direction is normalised
//!   through two constant angles, so it is still exactly a unit vector.
//! - `<inertial>`: `<origin xyz rpy>` of the inertial frame in the link frame, `<mass value>`,
//!   `<inertia ixx ixy ixz iyy iyz izz>` (about the CoM, inertial-frame axes). A link without
//!   one is massless (a moving link with nothing carried gets a warning). Only links that
//!   enter the model are checked: negative mass is an error; a tensor whose smallest
//!   principal moment is negative by round-off (less than 1e-9 of the largest, or than the
//!   moment of its mass at 1 µm) is clamped with a warning, by more an error.
//! - `<limit lower upper velocity effort>` → [`Limits`]; `<dynamics damping friction>` →
//!   viscous and Coulomb friction; a `<transmission>` whose `<actuator>` has
//!   `<drake:rotor_inertia value>` (and `<drake:gear_ratio value>` or
//!   `<mechanicalReduction>`) → the joint's motor. Every other element (`<gazebo>`,
//!   `<sensor>`, `<safety_controller>`, `<calibration>`, meshes, namespaced tags) is ignored.
//! - Nothing read is dropped silently (`elements.rs`): an element URDF allows once given twice
//!   is an error, an attribute URDF does not define on an element read a warning (`quat` on an
//!   `<origin>` an error); a lock outside the joint's limits is a warning (`roles.rs`).

use super::{
    classify_angle, latex_name, rational_point, AngleTrig, JointVar, Keep, Limits, Link, Param,
    Placement, Robot,
};

mod elements;
mod links;
mod roles;
mod tree;

use crate::config::Config;
use crate::error::{Diagnostic, Pos};
use elements::{check_joint, check_link};
pub(crate) use links::unit_axis;
use links::{add_inertial, coordinate_link, motion, origin_frame, transmissions, Body};
use roles::{joint_roles, parse_locks, Follow, Walk};
use tree::Tree;

use crate::read::expr;

use crate::poly::{Poly, Var, Q};

use crate::robot::JointKind;

use crate::config::{Face, Spell};

use crate::spatial::Inertial;

use crate::spatial::{axis_rotation, mat_mul, rpy_rotation, transpose, Frame, M3, V3};

use crate::symbols::{Role, Symbols};

use roxmltree::{Document, Node};

use std::collections::HashMap;

type R<T> = std::result::Result<T, Diagnostic>;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    /// `floating` or `planar`: allowed off the chain (held at its origin), not on it.
    Free,
}

impl Kind {
    fn revolute(self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous)
    }
    fn coordinate(self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous | Kind::Prismatic)
    }
}

/// `<mimic joint multiplier offset>`: q = multiplier · q_leader + offset.
struct Mimic<'a, 'i> {
    node: Node<'a, 'i>,
    leader: String,
    multiplier: Q,
    offset: Q,
}

struct UJoint<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
    kind: Kind,
    parent: usize,
    child: usize,
    mimic: Option<Mimic<'a, 'i>>,
}

struct ULink<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
}

struct Reader<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
    /// How the hints spell the settings (`--tip` or `tip = "…"`).
    face: Face,
}

impl<'a> Reader<'a> {
    fn pos_of(&self, byte: usize) -> Pos {
        let p = self.doc.text_pos_at(byte);
        Pos::new(p.row, p.col)
    }

    /// `file:line:col` of a node, for warnings.
    fn pos_label(&self, node: Node) -> String {
        let p = self.pos_of(node.range().start);
        format!("{}:{}:{}", self.file, p.line, p.col)
    }

    fn at(&self, node: Node, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, self.pos_of(node.range().start), msg)
    }

    fn attr_at(&self, node: Node, attr: &str, offset: usize, msg: impl Into<String>) -> Diagnostic {
        let pos = node
            .attribute_node(attr)
            .map(|a| self.pos_of(a.range_value().start + offset))
            .unwrap_or_else(|| self.pos_of(node.range().start));
        Diagnostic::at(self.file, pos, msg)
    }

    fn required<'n>(&self, node: Node<'n, 'a>, attr: &str, what: &str) -> R<&'n str> {
        node.attribute(attr).ok_or_else(|| {
            self.at(node, format!("{what} has no `{attr}` attribute"))
                .with_hint(format!(
                    "add `{attr}=\"…\"` to the <{}> element",
                    node.tag_name().name()
                ))
        })
    }

    /// The numbers of a whitespace-separated attribute, exactly (each within f64's range).
    fn numbers(&self, node: Node, attr: &str, n: usize, what: &str) -> R<Option<Vec<Q>>> {
        let Some(text) = node.attribute(attr) else {
            return Ok(None);
        };
        let mut out = Vec::with_capacity(n);
        let base = text.as_ptr() as usize;
        for tok in text.split_whitespace() {
            let off = tok.as_ptr() as usize - base;
            let q = Q::parse_decimal(tok).ok_or_else(|| {
                self.attr_at(
                    node,
                    attr,
                    off,
                    format!("`{tok}` in `{attr}` of {what} is not a number"),
                )
                .with_hint(
                    "URDF numbers are decimals such as `0.4318`, `-1.5707963267948966` or `1e-3`",
                )
            })?;
            if !q.to_f64().is_finite() {
                return Err(self
                    .attr_at(
                        node,
                        attr,
                        off,
                        format!("`{tok}` in `{attr}` of {what} is out of range"),
                    )
                    .with_hint("numbers must lie within ±1.8e308 (f64)"));
            }
            out.push(q);
        }
        if out.len() != n {
            return Err(self
                .attr_at(
                    node,
                    attr,
                    0,
                    format!("`{attr}` of {what} has {} numbers, expected {n}", out.len()),
                )
                .with_hint(format!("write {n} numbers separated by spaces")));
        }
        Ok(Some(out))
    }

    fn number(&self, node: Node, attr: &str, what: &str) -> R<Option<Q>> {
        Ok(self.numbers(node, attr, 1, what)?.map(|v| v[0].clone()))
    }

    fn child<'n>(&self, node: Node<'n, 'a>, tag: &str) -> Option<Node<'n, 'a>> {
        node.children()
            .find(|c| c.is_element() && c.tag_name().name() == tag)
    }
}

fn elements<'a, 'i>(node: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

/// How a joint below the root enters the model.
#[derive(Clone, Debug)]
enum JointUse {
    /// Coordinate i (0-based) of the chain.
    Coordinate(usize),
    /// Held at this position (radians as a polynomial in π, or metres).
    Held(Poly),
    /// Does not move.
    Fixed,
}

/// The exact (cos, sin) of a constant angle over π.
fn angle_trig(v: &Poly, pi: Var) -> (Poly, Poly) {
    match classify_angle(v, pi) {
        AngleTrig::Exact(c, s) => (Poly::int(c), Poly::int(s)),
        AngleTrig::Rational(c, s) => (Poly::constant(c), Poly::constant(s)),
        // Only non-finite values get here; the reader rejects them before.
        AngleTrig::Pair(v) => {
            let (c, s) = rational_point(v.eval(&mut |_| std::f64::consts::PI));
            (Poly::constant(c), Poly::constant(s))
        }
    }
}

/// Reads a URDF file into a [`Robot`]; see the module docs.
pub(crate) fn build(file: &str, text: &str, opts: &Config) -> R<Robot> {
    let doc = parse_document(file, text)?;
    let rd = Reader {
        file,
        doc: &doc,
        face: opts.face,
    };
    let robot_el = doc.root_element();
    if robot_el.tag_name().name() != "robot" {
        return Err(rd
            .at(
                robot_el,
                format!(
                    "the root element is <{}>, expected <robot>",
                    robot_el.tag_name().name()
                ),
            )
            .with_hint(
                "a URDF file is a `<robot name=\"…\">` element with <link> and <joint> elements",
            ));
    }
    let name = sanitize(robot_el.attribute("name").unwrap_or("robot"));
    let mut warnings = Vec::new();
    let tree = Tree::read(&rd, robot_el, &mut warnings)?;
    let (links, joints) = (&tree.links, &tree.joints);
    let (root, path, tip, floating) = chain(&rd, &tree, opts)?;

    let mut order = super::SymbolOrder::new();
    let pi = order.pi;
    let locks = parse_locks(&rd, &tree, opts, pi, &mut warnings)?;
    let mut on_path = vec![false; joints.len()];
    for &j in &path {
        on_path[j] = true;
    }
    let (roles, follow) = joint_roles(&rd, &tree, &on_path, &path, &locks)?;
    let coords: Vec<usize> = path
        .iter()
        .copied()
        .filter(|&j| matches!(roles[j], JointUse::Coordinate(_)))
        .collect();
    if coords.is_empty() {
        return Err(rd
            .at(robot_el, format!(
                "the chain from `{}` to `{}` has no moving joint",
                links[root].name, links[tip].name
            ))
            .with_hint(format!("a robot needs at least one `revolute`, `continuous` or `prismatic` joint on the chain (and not locked); choose the chain with {} and {}", rd.face.spell(Spell::Root("LINK")), rd.face.spell(Spell::Tip("LINK")))));
    }
    let params = gravity_param(file, opts, pi, &mut order.symbols)?;
    let g = if params[0].substituted {
        params[0].value.clone().expect("substituted")
    } else {
        Poly::var(params[0].var)
    };
    let labels = coordinate_labels(&coords, &follow);
    let coupled = couplings(&tree, &coords, &follow, pi);
    let kinds: Vec<(JointKind, String)> = coords
        .iter()
        .zip(&labels)
        .map(|(&j, k)| {
            let kind = if joints[j].kind == Kind::Prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            (kind, k.clone())
        })
        .collect();
    let qvars = order.joint_variables(&kinds);
    let motors = transmissions(&rd, robot_el)?;
    let walk = Walk {
        rd: &rd,
        tree: &tree,
        roles: &roles,
        labels: &labels,
        qvars: &qvars,
        motors: &motors,
        pi,
    };
    let preorder = tree.preorder(root);
    let (place, coordinate_links) =
        walk.place(root, &preorder, &mut order.symbols, &mut warnings)?;
    let (out_links, base_body) = walk.carry_inertials(
        &preorder,
        &place,
        coordinate_links,
        &coords,
        floating,
        &mut warnings,
    )?;
    let mut frames = Vec::new();
    // The contacts' links are frames too (after the named ones, each once).
    let mut names: Vec<&String> = opts.frames.iter().collect();
    for c in &opts.contacts {
        if !names.contains(&c) {
            names.push(c);
        }
    }
    let contacts: Vec<usize> = opts
        .contacts
        .iter()
        .map(|c| names.iter().position(|n| *n == c).expect("listed above"))
        .collect();
    for name in names {
        let l = tree.link(file, name, "frame")?;
        let Some((b, pose)) = place[l].clone() else {
            return Err(Diagnostic::file(
                file,
                format!(
                    "frame link `{}` is not below the root link `{}`",
                    crate::error::truncate_text(name),
                    links[root].name
                ),
            )
            .with_hint("name links of the modelled tree (below the root)"));
        };
        frames.push(crate::robot::NamedFrame {
            name: name.clone(),
            body: b.checked_sub(1),
            pose,
        });
    }
    let (_, t_tip) = place[tip].clone().expect("placed");
    let tool = (t_tip != Frame::identity()).then(|| t_tip.to_mat4());
    let gravity = match &opts.gravity {
        Some(gv) => gravity_override(gv, opts.face, pi, &g)?,
        None => [Poly::zero(), Poly::zero(), -&g],
    };

    let (symbols, wrench) = order.finish();
    Ok(Robot {
        name,
        file: file.to_string(),
        description: None,
        source: None,
        convention: super::Convention::Modified,
        symbols,
        params,
        links: out_links,
        gravity,
        warnings,
        base: None,
        tool,
        const_angles: Vec::new(),
        pi,
        wrench,
        coupled,
        floating: base_body,
        frames,
        contacts,
    })
}

/// The XML document, or its parse error at its line and column.
fn parse_document<'i>(file: &str, text: &'i str) -> R<Document<'i>> {
    Document::parse(text).map_err(|e| {
        let p = e.pos();
        let msg = e.to_string();
        let suffix = format!(" at {}:{}", p.row, p.col);
        let msg = msg.strip_suffix(&suffix).unwrap_or(&msg);
        Diagnostic::at(file, Pos::new(p.row, p.col), format!("XML error: {msg}"))
            .with_hint("the file must be well-formed XML (a URDF `<robot>` document)")
    })
}

/// The chain: its root link (the tree's, or `root`), its joints from the root to the tip
/// (`tip`, needed where the tree branches) and the tip link; a floating or planar joint on it
/// is an error naming `root`.
fn chain(rd: &Reader, tree: &Tree, opts: &Config) -> R<(usize, Vec<usize>, usize, bool)> {
    let (file, links, joints) = (rd.file, &tree.links, &tree.joints);
    let mut root = match &opts.root {
        Some(r) => tree.link(file, r, "root")?,
        None => tree.root,
    };
    // A root joint `type="floating"` (world → base) makes the base free: the chain starts
    // below it.
    let mut floating = opts.floating;
    if opts.root.is_none() {
        if let [j] = tree.children[root][..] {
            if joints[j].node.attribute("type") == Some("floating") {
                root = joints[j].child;
                floating = true;
            }
        }
    }
    // A tree without a tip is modelled whole (no tool frame); a chain as far as it goes.
    let whole = opts.tip.is_none() && tree.branches(root);
    let path = match &opts.tip {
        Some(t) => {
            let tip = tree.link(file, t, "tip")?;
            tree.path(file, rd.face, root, tip)?
        }
        None if whole => tree.depth_first(root),
        None => tree.unique_path(rd, root)?,
    };
    let tip = match whole {
        true => root,
        false => path.last().map_or(root, |&j| joints[j].child),
    };
    if let Some(&j) = path.iter().find(|&&j| joints[j].kind == Kind::Free) {
        let jt = &joints[j];
        return Err(rd
            .attr_at(
                jt.node,
                "type",
                0,
                format!(
                    "joint `{}` on the chain from `{}` to `{}` is floating or planar",
                    jt.name, links[root].name, links[tip].name
                ),
            )
            .with_hint(format!(
                "start the chain after it with {} ({} makes that link a free-flying base)",
                rd.face.spell(Spell::Root(&links[jt.child].name)),
                rd.face.spell(Spell::Floating)
            )));
    }
    Ok((root, path, tip, floating))
}

/// Symbol labels: the coordinates numbered 1, 2, … in chain order, the followers of coupled
/// joints `f1`, `f2`, … (they never appear in the model: it is written in the leaders').
fn coordinate_labels(coords: &[usize], follow: &HashMap<usize, Follow>) -> Vec<String> {
    let (mut r, mut f) = (0, 0);
    coords
        .iter()
        .map(|j| {
            if follow.contains_key(j) {
                f += 1;
                format!("f{f}")
            } else {
                r += 1;
                r.to_string()
            }
        })
        .collect()
}

/// The couplings q_f = k q_l + c of the followers among the coordinates.
fn couplings(
    tree: &Tree,
    coords: &[usize],
    follow: &HashMap<usize, Follow>,
    pi: Var,
) -> Vec<super::Coupled> {
    let link_of = |j: usize| coords.iter().position(|&c| c == j).expect("a coordinate");
    coords
        .iter()
        .filter_map(|&j| {
            let f = follow.get(&j)?;
            let offset_trig = if tree.joints[j].kind.revolute() {
                let (c, s) = angle_trig(&Poly::constant(f.offset.clone()), pi);
                (
                    c.as_constant().expect("constant"),
                    s.as_constant().expect("constant"),
                )
            } else {
                (Q::int(1), Q::int(0))
            };
            Some(super::Coupled {
                follower: link_of(j),
                leader: link_of(f.leader),
                multiplier: f.multiplier.clone(),
                offset: f.offset.clone(),
                offset_trig,
            })
        })
        .collect()
}

/// The parameter `g` (9.81, or given in `Config::set`), the only parameter of a URDF
/// robot.
fn gravity_param(file: &str, opts: &Config, pi: Var, symbols: &mut Symbols) -> R<Vec<Param>> {
    if let Some((name, _)) = opts.set.iter().find(|(n, _)| n != "g") {
        return Err(Diagnostic::file(
            file,
            format!(
                "{}: {file} has no parameter `{name}`",
                opts.face.spell(Spell::Set(name, "…"))
            ),
        )
        .with_hint("a URDF robot has one parameter, `g` (gravity, 9.81 by default)"));
    }
    let mut value = Poly::constant(Q::parse_decimal("9.81").expect("decimal"));
    for (name, text) in opts.set.iter().filter(|(n, _)| n == "g") {
        let mut resolve = |id: &str| (id == "pi").then(|| Poly::var(pi));
        value = expr::parse(text, &mut resolve).map_err(|e| {
            opts.face
                .unparsed_value(name, text, &e.message, "give a number")
        })?;
    }
    let keep = match &opts.keep {
        Keep::None => false,
        Keep::All => true,
        Keep::Names(n) => n.contains("g"),
    };
    let var = symbols.add_plain("g", &latex_name("g"), Role::Param);
    Ok(vec![Param {
        name: "g".to_string(),
        var,
        value: Some(value),
        substituted: !keep,
    }])
}

/// `--gravity gx,gy,gz` over π and the parameter `g`.
fn gravity_override(gv: &[String; 3], face: Face, pi: Var, g: &Poly) -> R<[Poly; 3]> {
    super::parse_gravity_override(gv, face, &mut |id: &str| match id {
        "pi" => Some(Poly::var(pi)),
        "g" => Some(g.clone()),
        _ => None,
    })
}

/// A Rust identifier from a URDF robot name.
fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}
