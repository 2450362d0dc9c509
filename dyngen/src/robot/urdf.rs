//! URDF input: a serial chain read from a URDF file into the same exact [`Robot`] as the YAML
//! description gives.
//!
//! - The chain runs from the root link (the tree's root, or [`LoadOptions::root`]: any
//!   ancestor of the tip, held fixed as the base) to the tip link ([`LoadOptions::tip`];
//!   without one the tree must not branch into two moving subtrees). Its `revolute`,
//!   `continuous` (both revolute here) and `prismatic` joints are the coordinates, each a link
//!   with a general placement ([`Placement::General`]): frame i−1 ← frame i =
//!   `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll) · Motion(axis, q)`, the child link's frame being
//!   frame i, as URDF defines it.
//! - Every other moving joint below the root is **locked**: beyond the tip, on side branches,
//!   mimic joints off the chain, and chain joints named in [`LoadOptions::lock`]. It is held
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
//!   [`LoadOptions::gravity`].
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

use super::{
    classify_angle, latex_name, rational_point, AngleTrig, JointVar, Keep, Limits, Link,
    LoadOptions, Param, Placement, Robot,
};
use crate::error::{Diagnostic, Pos};
use crate::expr;
use crate::poly::{Poly, Var, Q};
use crate::robot::JointKind;
use crate::settings::{Face, Setting};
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

/// The links and joints of a URDF file, checked to form one tree.
struct Tree<'a, 'i> {
    links: Vec<ULink<'a, 'i>>,
    joints: Vec<UJoint<'a, 'i>>,
    link_by_name: HashMap<String, usize>,
    joint_by_name: HashMap<String, usize>,
    /// The joint whose child each link is.
    parent_of: Vec<Option<usize>>,
    /// The joints whose parent each link is.
    children: Vec<Vec<usize>>,
    /// The one link without a parent joint.
    root: usize,
}

impl<'a, 'i> Tree<'a, 'i> {
    fn read(rd: &Reader<'i>, robot: Node<'a, 'i>) -> R<Tree<'a, 'i>> {
        let mut links: Vec<ULink> = Vec::new();
        let mut link_by_name: HashMap<String, usize> = HashMap::new();
        for n in elements(robot, "link") {
            let lname = rd.required(n, "name", "a <link>")?;
            if let Some(&first) = link_by_name.get(lname) {
                let line = rd.pos_of(links[first].node.range().start).line;
                return Err(rd
                    .attr_at(n, "name", 0, format!("duplicate link `{lname}`"))
                    .with_hint(format!("a link of this name is already declared at line {line}; link names must be unique")));
            }
            link_by_name.insert(lname.to_string(), links.len());
            links.push(ULink {
                name: lname.to_string(),
                node: n,
            });
        }
        if links.is_empty() {
            return Err(rd
                .at(robot, "the URDF has no <link>")
                .with_hint("describe the robot's links with <link name=\"…\"> elements and connect them with <joint> elements"));
        }
        let mut joints: Vec<UJoint> = Vec::new();
        let mut joint_by_name: HashMap<String, usize> = HashMap::new();
        let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
        for n in elements(robot, "joint") {
            let jname = rd.required(n, "name", "a <joint>")?.to_string();
            if let Some(&first) = joint_by_name.get(&jname) {
                let line = rd.pos_of(joints[first].node.range().start).line;
                return Err(rd
                    .attr_at(n, "name", 0, format!("duplicate joint `{jname}`"))
                    .with_hint(format!("a joint of this name is already declared at line {line}; joint names must be unique")));
            }
            let what = format!("joint `{jname}`");
            let ty = rd.required(n, "type", &what)?;
            let kind = match ty {
                "revolute" => Kind::Revolute,
                "continuous" => Kind::Continuous,
                "prismatic" => Kind::Prismatic,
                "fixed" => Kind::Fixed,
                "floating" | "planar" => Kind::Free,
                other => {
                    return Err(rd
                        .attr_at(n, "type", 0, format!("unknown joint type `{other}` of {what}"))
                        .with_hint("URDF joint types: `revolute`, `continuous`, `prismatic`, `fixed`, `floating`, `planar`"))
                }
            };
            let end = |tag: &str| -> R<usize> {
                let e = rd.child(n, tag).ok_or_else(|| {
                    rd.at(n, format!("{what} has no <{tag}>"))
                        .with_hint(format!(
                            "add `<{tag} link=\"…\"/>` naming the joint's {tag} link"
                        ))
                })?;
                let l = rd.required(e, "link", &format!("the <{tag}> of {what}"))?;
                link_by_name.get(l).copied().ok_or_else(|| {
                    rd.attr_at(
                        e,
                        "link",
                        0,
                        format!("{what} names the {tag} link `{l}`, which is not declared"),
                    )
                    .with_hint(format!("declare `<link name=\"{l}\">` or correct the name"))
                })
            };
            let parent = end("parent")?;
            let child = end("child")?;
            if let Some(other) = parent_of[child] {
                return Err(rd
                    .at(n, format!(
                        "link `{}` has two parent joints, `{}` and `{jname}`",
                        links[child].name, joints[other].name
                    ))
                    .with_hint("a URDF is a tree: each link is the child of at most one joint (closed chains are not supported)"));
            }
            let mimic = match rd.child(n, "mimic") {
                None => None,
                Some(m) => {
                    let w = format!("the <mimic> of {what}");
                    Some(Mimic {
                        node: m,
                        leader: rd.required(m, "joint", &w)?.to_string(),
                        multiplier: rd.number(m, "multiplier", &w)?.unwrap_or(Q::ONE),
                        offset: rd.number(m, "offset", &w)?.unwrap_or(Q::ZERO),
                    })
                }
            };
            parent_of[child] = Some(joints.len());
            joint_by_name.insert(jname.clone(), joints.len());
            joints.push(UJoint {
                name: jname,
                node: n,
                kind,
                parent,
                child,
                mimic,
            });
        }
        for j in &joints {
            if let Some(m) = &j.mimic {
                if !joint_by_name.contains_key(&m.leader) {
                    return Err(rd
                        .attr_at(
                            m.node,
                            "joint",
                            0,
                            format!(
                                "joint `{}` mimics `{}`, which is not a joint of the file",
                                j.name, m.leader
                            ),
                        )
                        .with_hint("name the leading joint in `<mimic joint=\"…\"/>`"));
                }
            }
        }
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (j, jt) in joints.iter().enumerate() {
            children[jt.parent].push(j);
        }
        let root = Self::single_root(rd, &links, &joints, &parent_of, &children)?;
        Ok(Tree {
            links,
            joints,
            link_by_name,
            joint_by_name,
            parent_of,
            children,
            root,
        })
    }

    /// The one root link; an error for a cycle or a second root.
    fn single_root(
        rd: &Reader,
        links: &[ULink],
        joints: &[UJoint],
        parent_of: &[Option<usize>],
        children: &[Vec<usize>],
    ) -> R<usize> {
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_of[l].is_none())
            .collect();
        if roots.len() > 1 {
            return Err(rd
                .at(
                    links[roots[1]].node,
                    format!(
                        "more than one root link: `{}` and `{}` have no parent joint",
                        links[roots[0]].name, links[roots[1]].name
                    ),
                )
                .with_hint(
                    "connect every link to the tree with a <joint> (a `fixed` one if it does not move)",
                ));
        }
        let mut reached = vec![false; links.len()];
        if let Some(&r) = roots.first() {
            let mut stack = vec![r];
            while let Some(l) = stack.pop() {
                reached[l] = true;
                stack.extend(children[l].iter().map(|&j| joints[j].child));
            }
        }
        let Some(l) = (0..links.len()).find(|&l| !reached[l]) else {
            return Ok(roots[0]);
        };
        // Every link has one parent and the unreached ones never lead to the root: walk up
        // from `l` until a link repeats; that link is on a cycle.
        let up = |x: usize| parent_of[x].map(|j| joints[j].parent);
        let mut seen = vec![false; links.len()];
        let mut x = l;
        while !seen[x] {
            seen[x] = true;
            x = up(x).unwrap_or(x);
        }
        let mut names = vec![links[x].name.clone()];
        let mut y = up(x).unwrap_or(x);
        while y != x {
            names.push(links[y].name.clone());
            y = up(y).unwrap_or(x);
        }
        names.reverse();
        let node = parent_of[x].map_or(links[x].node, |j| joints[j].node);
        Err(rd
            .at(
                node,
                format!(
                    "the joints form a cycle: links {} lead back to `{}`",
                    names
                        .iter()
                        .map(|s| format!("`{s}`"))
                        .collect::<Vec<_>>()
                        .join(" → "),
                    links[x].name
                ),
            )
            .with_hint(
                "a URDF is a tree with one root link; closed kinematic chains are not supported",
            ))
    }

    fn link(&self, file: &str, name: &str, what: &str) -> R<usize> {
        self.link_by_name.get(name).copied().ok_or_else(|| {
            let mut names: Vec<&str> = self.links.iter().map(|l| l.name.as_str()).collect();
            names.sort_unstable();
            Diagnostic::file(
                file,
                format!("{what} link `{name}` is not a link of {file}"),
            )
            .with_hint(format!("links: {}", names.join(", ")))
        })
    }

    /// Whether link `l`'s subtree holds a joint that moves.
    fn moving_below(&self) -> Vec<bool> {
        let mut m = vec![false; self.links.len()];
        for &l in self.preorder(self.root).iter().rev() {
            m[l] = self.children[l]
                .iter()
                .any(|&j| self.joints[j].kind != Kind::Fixed || m[self.joints[j].child]);
        }
        m
    }

    /// The links of the subtree below `l`, parents before children.
    fn preorder(&self, l: usize) -> Vec<usize> {
        let mut order = Vec::new();
        let mut stack = vec![l];
        while let Some(x) = stack.pop() {
            order.push(x);
            stack.extend(self.children[x].iter().rev().map(|&j| self.joints[j].child));
        }
        order
    }

    /// The joints from `root` down to `tip`.
    fn path(&self, file: &str, face: Face, root: usize, tip: usize) -> R<Vec<usize>> {
        let mut p = Vec::new();
        let mut x = tip;
        while x != root {
            let Some(j) = self.parent_of[x] else {
                return Err(Diagnostic::file(
                    file,
                    format!(
                        "tip link `{}` is not below the root link `{}`",
                        self.links[tip].name, self.links[root].name
                    ),
                )
                .with_hint(format!("the chain runs from {} down to {}: choose a root that is an ancestor of the tip", face.spell(Setting::Root("…")), face.spell(Setting::Tip("…")))));
            };
            p.push(j);
            x = self.joints[j].parent;
        }
        p.reverse();
        Ok(p)
    }

    /// Without a tip: the unique chain down from `root`, an error where it branches.
    fn unique_path(&self, rd: &Reader, root: usize) -> R<Vec<usize>> {
        let moving_below = self.moving_below();
        let moves =
            |j: usize| self.joints[j].kind != Kind::Fixed || moving_below[self.joints[j].child];
        let mut p = Vec::new();
        let mut x = root;
        loop {
            let movers: Vec<usize> = self.children[x]
                .iter()
                .copied()
                .filter(|&j| moves(j))
                .collect();
            let next = match movers.len() {
                0 if self.children[x].len() == 1 => self.children[x][0],
                0 => break,
                1 => movers[0],
                _ => {
                    let mut leaves = Vec::new();
                    for &j in &movers {
                        for l in self.preorder(self.joints[j].child) {
                            if self.children[l].is_empty() {
                                leaves.push(format!("`{}`", self.links[l].name));
                            }
                        }
                    }
                    return Err(rd
                        .at(self.links[x].node, format!(
                            "the robot branches at link `{}` (joints {})",
                            self.links[x].name,
                            movers.iter().map(|&j| format!("`{}`", self.joints[j].name)).collect::<Vec<_>>().join(", ")
                        ))
                        .with_hint(format!(
                            "dyngen models one serial chain: choose its last link with {}, e.g. one of {}; the joints off the chain are locked",
                            rd.face.spell(Setting::Tip("LINK")),
                            leaves.join(", ")
                        )));
                }
            };
            p.push(next);
            x = self.joints[next].child;
        }
        Ok(p)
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
pub(crate) fn build(file: &str, text: &str, opts: &LoadOptions) -> R<Robot> {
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
    let tree = Tree::read(&rd, robot_el)?;
    let (links, joints) = (&tree.links, &tree.joints);
    let (root, path, tip) = chain(&rd, &tree, opts)?;

    let mut order = super::SymbolOrder::new();
    let pi = order.pi;
    let locks = parse_locks(&rd, &tree, opts, pi)?;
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
            .with_hint(format!("a robot needs at least one `revolute`, `continuous` or `prismatic` joint on the chain (and not locked); choose the chain with {} and {}", rd.face.spell(Setting::Root("LINK")), rd.face.spell(Setting::Tip("LINK")))));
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
    let mut warnings = Vec::new();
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
    let out_links =
        walk.carry_inertials(&preorder, &place, coordinate_links, &coords, &mut warnings)?;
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
fn chain(rd: &Reader, tree: &Tree, opts: &LoadOptions) -> R<(usize, Vec<usize>, usize)> {
    let (file, links, joints) = (rd.file, &tree.links, &tree.joints);
    let root = match &opts.root {
        Some(r) => tree.link(file, r, "root")?,
        None => tree.root,
    };
    let path = match &opts.tip {
        Some(t) => {
            let tip = tree.link(file, t, "tip")?;
            tree.path(file, rd.face, root, tip)?
        }
        None => tree.unique_path(rd, root)?,
    };
    let tip = path.last().map_or(root, |&j| joints[j].child);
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
                "dyngen models fixed-base chains: start the chain after it with {}",
                rd.face.spell(Setting::Root(&links[jt.child].name))
            )));
    }
    Ok((root, path, tip))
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

/// What the walk over the tree below the root reads.
struct Walk<'r, 'a, 'i> {
    rd: &'r Reader<'a>,
    tree: &'r Tree<'a, 'i>,
    roles: &'r [JointUse],
    labels: &'r [String],
    qvars: &'r [JointVar],
    motors: &'r HashMap<String, (Poly, Poly)>,
    pi: Var,
}

/// Where a link is: its body (0 the fixed base, i + 1 coordinate i's link) and its pose in
/// that body's frame.
type Place = Option<(usize, Frame)>;

impl Walk<'_, '_, '_> {
    /// Every link below the root placed in its body (parents first, in `order`), and each
    /// coordinate's link (its joint rates created in chain order).
    fn place(
        &self,
        root: usize,
        order: &[usize],
        symbols: &mut Symbols,
        warnings: &mut Vec<String>,
    ) -> R<(Vec<Place>, Vec<Option<Link>>)> {
        let (rd, tree, pi) = (self.rd, self.tree, self.pi);
        let (links, joints) = (&tree.links, &tree.joints);
        let mut place: Vec<Place> = vec![None; links.len()];
        place[root] = Some((0, Frame::identity()));
        let mut out: Vec<Option<Link>> = (0..self.labels.len()).map(|_| None).collect();
        for &l in order {
            let (b, t) = place[l].clone().expect("parents first");
            for &j in &tree.children[l] {
                let jt = &joints[j];
                let what = format!("joint `{}`", jt.name);
                let o = origin_frame(rd, rd.child(jt.node, "origin"), &what, pi)?;
                let at = t.compose(&o);
                place[jt.child] = Some(match &self.roles[j] {
                    JointUse::Fixed => (b, at),
                    JointUse::Held(v) => {
                        if b != 0 && jt.kind == Kind::Free {
                            warnings.push(format!("{}: floating joint `{}` is held at its origin: its subtree is carried rigidly by link `{}`", rd.file, jt.name, links[l].name));
                        }
                        let m = motion(rd, jt, &what, v, pi)?;
                        (b, at.compose(&m))
                    }
                    JointUse::Coordinate(i) => {
                        let i = *i;
                        let (qd, qdd, sgn) = symbols.add_joint_rates_labelled(
                            i,
                            &self.labels[i],
                            jt.kind == Kind::Prismatic,
                        );
                        out[i] = Some(coordinate_link(
                            rd,
                            jt,
                            &what,
                            at,
                            self.qvars[i],
                            (qd, qdd, sgn),
                            self.motors,
                            &links[jt.child].name,
                            pi,
                        )?);
                        (i + 1, Frame::identity())
                    }
                });
            }
        }
        Ok((place, out))
    }

    /// The coordinates' links with the inertial data of every link they carry, placed in
    /// their bodies (a body without any is massless, with a warning).
    fn carry_inertials(
        &self,
        order: &[usize],
        place: &[Place],
        out: Vec<Option<Link>>,
        coords: &[usize],
        warnings: &mut Vec<String>,
    ) -> R<Vec<Link>> {
        let (links, joints) = (&self.tree.links, &self.tree.joints);
        let mut bodies: Vec<Body> = (0..=out.len()).map(|_| Body::default()).collect();
        for &l in order {
            let (b, t) = place[l].as_ref().expect("placed");
            if *b > 0 {
                add_inertial(self.rd, &links[l], t, &mut bodies[*b], self.pi, warnings)?;
            }
        }
        let mut out_links: Vec<Link> = out
            .into_iter()
            .map(|l| l.expect("every coordinate placed"))
            .collect();
        for (i, l) in out_links.iter_mut().enumerate() {
            let body = &bodies[i + 1];
            if body.inertials == 0 {
                warnings.push(format!(
                    "{}: link `{}` (moved by joint `{}`) and the links fixed to it have no <inertial>: it is taken as massless",
                    self.rd.file, links[joints[coords[i]].child].name, joints[coords[i]].name
                ));
            }
            l.inertial = body.inertial.clone();
        }
        Ok(out_links)
    }
}

/// The locked joints (`LoadOptions::lock`): joint index → exact value (a polynomial in π).
fn parse_locks(rd: &Reader, tree: &Tree, opts: &LoadOptions, pi: Var) -> R<HashMap<usize, Poly>> {
    let mut out = HashMap::new();
    let face = opts.face;
    for (name, text) in &opts.lock {
        let (origin, lock) = (
            face.origin(Setting::Lock(name, text)),
            face.spell(Setting::Lock(name, text)),
        );
        let Some(&j) = tree.joint_by_name.get(name) else {
            let mut names: Vec<&str> = tree
                .joints
                .iter()
                .filter(|j| j.kind.coordinate())
                .map(|j| j.name.as_str())
                .collect();
            names.sort_unstable();
            return Err(Diagnostic::file(
                &origin,
                format!("{lock}: {} has no joint `{name}`", rd.file),
            )
            .with_hint(format!("moving joints: {}", names.join(", "))));
        };
        if !tree.joints[j].kind.coordinate() {
            return Err(Diagnostic::file(
                &origin,
                format!(
                    "{lock}: joint `{name}` of {} is not revolute, continuous or prismatic",
                    rd.file
                ),
            )
            .with_hint(
                "only a revolute, continuous or prismatic joint can be locked at a position",
            ));
        }
        let mut resolve = |id: &str| (id == "pi").then(|| Poly::var(pi));
        let v = expr::parse(text, &mut resolve)
            .ok()
            .filter(|v| {
                v.vars().iter().all(|&x| x == pi)
                    && v.eval(&mut |_| std::f64::consts::PI).is_finite()
            })
            .ok_or_else(|| {
                Diagnostic::file(&origin, format!("{lock}: `{text}` is not a number")).with_hint(
                    format!(
                        "give the joint position in rad or m, e.g. {} or {}",
                        face.spell(Setting::Lock("finger_joint", "0.04")),
                        face.spell(Setting::Lock("wrist", "pi/2"))
                    ),
                )
            })?;
        if out.insert(j, v).is_some() {
            return Err(
                Diagnostic::file(&origin, format!("joint `{name}` is locked twice"))
                    .with_hint("give each joint one position"),
            );
        }
    }
    Ok(out)
}

/// How each joint enters the model: coordinates (chain joints that move and are not locked),
/// held joints (every other moving joint, at its lock value or its mimic value, default 0),
/// fixed joints.
fn joint_roles(
    rd: &Reader,
    tree: &Tree,
    on_path: &[bool],
    path: &[usize],
    locks: &HashMap<usize, Poly>,
) -> R<(Vec<JointUse>, HashMap<usize, Follow>)> {
    let joints = &tree.joints;
    let mut roles: Vec<Option<JointUse>> = vec![None; joints.len()];
    let movable = |j: usize| joints[j].kind.coordinate() && !locks.contains_key(&j);
    let free: Vec<bool> = (0..joints.len())
        .map(|j| on_path[j] && movable(j) && joints[j].mimic.is_none())
        .collect();
    // Followers on the chain: a mimic joint whose leader (through other followers on the
    // chain) is a free coordinate of the chain.
    let mut follow = HashMap::new();
    for &j in path {
        if movable(j) && joints[j].mimic.is_some() {
            if let Some(f) = chain_leader(rd, tree, j, on_path, &free, locks)? {
                follow.insert(j, f);
            }
        }
    }
    let mut next = 0;
    for &j in path {
        if joints[j].kind == Kind::Fixed {
            roles[j] = Some(JointUse::Fixed);
        } else if free[j] || follow.contains_key(&j) {
            roles[j] = Some(JointUse::Coordinate(next));
            next += 1;
        }
    }
    // Held values; a mimic joint follows its leader when the leader is held too.
    for j in 0..joints.len() {
        let mut seen = Vec::new();
        held_role(rd, tree, j, on_path, locks, &mut roles, &mut seen)?;
    }
    let roles = roles
        .into_iter()
        .map(|r| r.expect("every joint classified"))
        .collect();
    Ok((roles, follow))
}

/// A follower on the chain: its leading joint (a free coordinate of the chain) and
/// q = multiplier · q_leader + offset.
#[derive(Clone, Debug)]
struct Follow {
    leader: usize,
    multiplier: Q,
    offset: Q,
}

/// The free coordinate of the chain that mimic joint `j` (on the chain) follows, directly or
/// through other followers on the chain, with the composed coupling; `None` when the chain of
/// mimics leaves the chain's free coordinates (the joint is then held, see [`held_role`]).
/// A coupling whose follower would not stay polynomial in its leader's cos and sin (a
/// revolute joint following a prismatic one or the reverse, a revolute multiplier other than
/// ±1) is an error at its `<mimic>`.
fn chain_leader(
    rd: &Reader,
    tree: &Tree,
    j: usize,
    on_path: &[bool],
    free: &[bool],
    locks: &HashMap<usize, Poly>,
) -> R<Option<Follow>> {
    let joints = &tree.joints;
    let jt = &joints[j];
    let (mut k, mut c) = (Q::int(1), Q::int(0));
    let mut cur = j;
    let mut seen = vec![j];
    loop {
        let m = joints[cur].mimic.as_ref().expect("a mimic joint");
        // q_j = k q_cur + c and q_cur = m q_leader + o, so q_j = k m q_leader + (k o + c).
        c = &(&k * &m.offset) + &c;
        k = &k * &m.multiplier;
        let leader = tree.joint_by_name[&m.leader];
        let lt = &joints[leader];
        if free[leader] {
            let bad = if lt.kind.revolute() != jt.kind.revolute() {
                Some((
                    "joint",
                    format!(
                        "joint `{}` ({}) on the chain mimics `{}` ({}): a coupling between a revolute and a prismatic joint is not polynomial in the leader's cos and sin",
                        jt.name, kind_name(jt.kind), lt.name, kind_name(lt.kind)
                    ),
                ))
            } else if jt.kind.revolute() && k != Q::int(1) && k != Q::int(-1) {
                Some((
                    "multiplier",
                    format!(
                        "joint `{}` on the chain mimics `{}` with multiplier {k}: a revolute follower on the chain must have multiplier 1 or -1 (cos k·q is not polynomial in cos q and sin q otherwise)",
                        jt.name, lt.name
                    ),
                ))
            } else {
                None
            };
            if let Some((attr, msg)) = bad {
                let node = jt.mimic.as_ref().expect("a mimic joint").node;
                return Err(rd.attr_at(node, attr, 0, msg).with_hint(format!(
                    "lock the follower with {}, or end the chain before it with {}",
                    rd.face.spell(Setting::Lock(&jt.name, "VALUE")),
                    rd.face.spell(Setting::Tip("LINK"))
                )));
            }
            return Ok(Some(Follow {
                leader,
                multiplier: k,
                offset: c,
            }));
        }
        let follows_on = on_path[leader]
            && lt.kind.coordinate()
            && !locks.contains_key(&leader)
            && lt.mimic.is_some();
        if !follows_on {
            return Ok(None);
        }
        if seen.contains(&leader) {
            let node = jt.mimic.as_ref().expect("a mimic joint").node;
            return Err(rd
                .at(node, format!("the <mimic> elements of joint `{}` form a cycle", jt.name))
                .with_hint("a mimic joint follows a joint that does not (directly or indirectly) follow it"));
        }
        if seen.len() >= MAX_MIMIC_DEPTH {
            let node = jt.mimic.as_ref().expect("a mimic joint").node;
            return Err(rd
                .at(
                    node,
                    format!(
                        "joint `{}` ends a chain of more than {MAX_MIMIC_DEPTH} mimic joints",
                        jt.name
                    ),
                )
                .with_hint("let the followers mimic the leading joint directly"));
        }
        seen.push(leader);
        cur = leader;
    }
}

/// The longest chain of mimic joints followed (each following the next), a bound on the
/// recursion over user-controlled depth.
const MAX_MIMIC_DEPTH: usize = 64;

#[allow(clippy::too_many_arguments)]
fn held_role(
    rd: &Reader,
    tree: &Tree,
    j: usize,
    on_path: &[bool],
    locks: &HashMap<usize, Poly>,
    roles: &mut Vec<Option<JointUse>>,
    seen: &mut Vec<usize>,
) -> R<()> {
    if roles[j].is_some() {
        return Ok(());
    }
    let jt = &tree.joints[j];
    let role = if jt.kind == Kind::Fixed {
        JointUse::Fixed
    } else if let Some(v) = locks.get(&j) {
        JointUse::Held(v.clone())
    } else if let Some(m) = &jt.mimic {
        if seen.contains(&j) {
            return Err(rd
                .at(m.node, format!("the <mimic> elements of joint `{}` form a cycle", jt.name))
                .with_hint("a mimic joint follows a joint that does not (directly or indirectly) follow it"));
        }
        if seen.len() >= MAX_MIMIC_DEPTH {
            return Err(rd
                .at(
                    m.node,
                    format!(
                        "joint `{}` ends a chain of more than {MAX_MIMIC_DEPTH} mimic joints",
                        jt.name
                    ),
                )
                .with_hint("let the followers mimic the leading joint directly"));
        }
        seen.push(j);
        let leader = tree.joint_by_name[&m.leader];
        held_role(rd, tree, leader, on_path, locks, roles, seen)?;
        match roles[leader].as_ref().expect("classified") {
            JointUse::Held(v) => {
                let lk = tree.joints[leader].kind;
                if lk.revolute() != jt.kind.revolute() && !v.is_zero() {
                    return Err(rd
                        .at(m.node, format!("joint `{}` ({}) mimics `{}` ({}), which is held at a non-zero position", jt.name, kind_name(jt.kind), m.leader, kind_name(lk)))
                        .with_hint(format!("lock `{}` explicitly with {}", jt.name, rd.face.spell(Setting::Lock(&jt.name, "VALUE")))));
                }
                JointUse::Held(&v.scale(&m.multiplier) + &Poly::constant(m.offset.clone()))
            }
            JointUse::Fixed => JointUse::Held(Poly::constant(m.offset.clone())),
            JointUse::Coordinate(_) if on_path[j] => {
                return Err(rd
                    .at(m.node, format!(
                        "joint `{}` on the chain mimics `{}`, which is a coordinate of the chain",
                        jt.name, m.leader
                    ))
                    .with_hint(format!(
                        "coupled joints on the chain are not supported yet: lock the follower with {}, or end the chain before it with {}",
                        rd.face.spell(Setting::Lock(&jt.name, "VALUE")),
                        rd.face.spell(Setting::Tip("LINK"))
                    )));
            }
            // Off the chain, following a coordinate: the branch cannot move with it in a serial
            // model; held at 0 like every joint off the chain.
            JointUse::Coordinate(_) => JointUse::Held(Poly::zero()),
        }
    } else {
        JointUse::Held(Poly::zero())
    };
    roles[j] = Some(role);
    Ok(())
}

fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Revolute => "revolute",
        Kind::Continuous => "continuous",
        Kind::Prismatic => "prismatic",
        Kind::Fixed => "fixed",
        Kind::Free => "floating",
    }
}

/// The motion of a held joint at position `v`: a rotation about its axis, a translation along
/// it, or nothing for a floating or planar joint.
fn motion(rd: &Reader, jt: &UJoint, what: &str, v: &Poly, pi: Var) -> R<Frame> {
    if jt.kind == Kind::Free || v.is_zero() {
        return Ok(Frame::identity());
    }
    let axis = joint_axis(rd, jt.node, what, pi)?;
    Ok(if jt.kind.revolute() {
        let (c, s) = angle_trig(v, pi);
        Frame {
            r: axis_rotation(&axis, &c, &s),
            p: Default::default(),
        }
    } else {
        let x = match v.as_constant() {
            Some(x) => Poly::constant(x),
            // A displacement written with π: its f64 value, exactly.
            None => Poly::constant(Q::from_f64(v.eval(&mut |_| std::f64::consts::PI))),
        };
        Frame {
            r: Frame::identity().r,
            p: std::array::from_fn(|k| &axis[k] * &x),
        }
    })
}

/// The link of chain coordinate `i`, moved by joint `jt` whose joint frame sits at `at` in the
/// previous link's frame.
#[allow(clippy::too_many_arguments)]
fn coordinate_link(
    rd: &Reader,
    jt: &UJoint,
    what: &str,
    at: Frame,
    q: JointVar,
    (qd, qdd, sgn): (Var, Var, Var),
    motors: &HashMap<String, (Poly, Poly)>,
    link_name: &str,
    pi: Var,
) -> R<Link> {
    let axis = joint_axis(rd, jt.node, what, pi)?;
    let limits = limits(rd, jt, what)?;
    let (viscous, coulomb) = match rd.child(jt.node, "dynamics") {
        None => (None, None),
        Some(d) => {
            let coefficient = |attr: &str| -> R<Option<Poly>> {
                let v = rd.number(d, attr, what)?;
                if let Some(x) = v.as_ref().filter(|x| x.is_negative()) {
                    return Err(rd
                        .attr_at(
                            d,
                            attr,
                            0,
                            format!("negative `{attr}` {x} in the <dynamics> of {what}"),
                        )
                        .with_hint(
                            "friction coefficients are zero or positive (they dissipate energy)",
                        ));
                }
                Ok(v.map(Poly::constant))
            };
            (coefficient("damping")?, coefficient("friction")?)
        }
    };
    let (cos_theta, sin_theta, d) = match q {
        JointVar::Revolute { angle } => (
            Poly::var(Var::cos(angle)),
            Poly::var(Var::sin(angle)),
            Poly::zero(),
        ),
        JointVar::Prismatic { d } => (Poly::one(), Poly::zero(), Poly::var(d)),
    };
    Ok(Link {
        name: Some(link_name.to_string()),
        joint: if jt.kind == Kind::Prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        },
        q,
        qd,
        qdd,
        sgn,
        offset: Poly::zero(),
        a: Poly::zero(),
        d,
        cos_theta,
        sin_theta,
        cos_alpha: Poly::one(),
        sin_alpha: Poly::zero(),
        inertial: Inertial::default(),
        viscous,
        coulomb,
        motor: motors.get(&jt.name).cloned(),
        placement: Placement::General {
            rot: at.r,
            pos: at.p,
            axis,
        },
        limits,
    })
}

/// Transmissions: joint name → (rotor inertia, gear ratio).
fn transmissions(rd: &Reader, robot: Node) -> R<HashMap<String, (Poly, Poly)>> {
    let mut motors = HashMap::new();
    for t in elements(robot, "transmission") {
        let Some(jn) = rd.child(t, "joint").and_then(|j| j.attribute("name")) else {
            continue;
        };
        let what = format!("the transmission of joint `{jn}`");
        let mut inertia = None;
        let mut ratio = None;
        for e in t.descendants().filter(|e| e.is_element()) {
            match e.tag_name().name() {
                "rotor_inertia" => inertia = rd.number(e, "value", &what)?,
                "gear_ratio" => ratio = rd.number(e, "value", &what)?,
                "mechanicalReduction" if ratio.is_none() => {
                    if let Some(txt) = e.text() {
                        ratio = Some(Q::parse_decimal(txt).ok_or_else(|| {
                            rd.at(
                                e,
                                format!(
                                    "`{}` in <mechanicalReduction> of {what} is not a number",
                                    txt.trim()
                                ),
                            )
                        })?);
                    }
                }
                _ => {}
            }
        }
        if let Some(im) = inertia {
            let kr = ratio.map(Poly::constant).unwrap_or_else(Poly::one);
            motors.insert(jn.to_string(), (Poly::constant(im), kr));
        }
    }
    Ok(motors)
}

/// One moving link being assembled: the sum of the inertials merged into it, about its frame
/// origin, and how many there were.
#[derive(Default)]
struct Body {
    inertial: Inertial,
    inertials: usize,
}

/// Adds one link's `<inertial>` (if any), placed at `t` in the body frame.
fn add_inertial(
    rd: &Reader,
    link: &ULink,
    t: &Frame,
    body: &mut Body,
    pi: Var,
    warnings: &mut Vec<String>,
) -> R<()> {
    let Some(inl) = rd.child(link.node, "inertial") else {
        return Ok(());
    };
    let what = format!("the <inertial> of link `{}`", link.name);
    let mass_el = rd.child(inl, "mass").ok_or_else(|| {
        rd.at(inl, format!("{what} has no <mass>"))
            .with_hint("add `<mass value=\"…\"/>` (kg)")
    })?;
    let m = rd.number(mass_el, "value", &what)?.ok_or_else(|| {
        rd.at(mass_el, format!("the <mass> in {what} has no `value`"))
            .with_hint("write `<mass value=\"1.5\"/>`")
    })?;
    if m.is_negative() {
        return Err(rd
            .attr_at(mass_el, "value", 0, format!("negative mass {m} in {what}"))
            .with_hint("a mass must be zero or positive"));
    }
    let in_el = rd.child(inl, "inertia").ok_or_else(|| {
        rd.at(inl, format!("{what} has no <inertia>"))
            .with_hint("add `<inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/>` (about the centre of mass)")
    })?;
    let mut e: [Q; 6] = Default::default();
    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .iter()
        .enumerate()
    {
        e[k] = rd.number(in_el, a, &what)?.ok_or_else(|| {
            rd.at(in_el, format!("the <inertia> in {what} has no `{a}`"))
                .with_hint("give all six: ixx, ixy, ixz, iyy, iyz, izz")
        })?;
    }
    let [xx, xy, xz, yy, yz, zz] = e;
    let mut ic: [[Q; 3]; 3] = [
        [xx, xy.clone(), xz.clone()],
        [xy, yy, yz.clone()],
        [xz, yz, zz],
    ];
    // Positive semi-definite up to round-off, which is clamped (a published tensor may fail
    // the triangle inequality; URDF has no way to say so knowingly, so that is not checked).
    let f: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| ic[a][b].to_f64()));
    let checked = super::TensorCheck::of(&f, m.to_f64()).map_err(|ev| {
        rd.at(in_el, format!("the inertia tensor in {what} is not positive semi-definite (smallest principal moment {:.6e})", ev[0]))
            .with_hint("the entries are the tensor's (ixy = −∫xy dm); check their signs and values")
    })?;
    if checked.clamp > 0.0 {
        let shift = Q::from_f64(checked.clamp);
        for (k, row) in ic.iter_mut().enumerate() {
            row[k] = &row[k] + &shift;
        }
        warnings.push(checked.clamp_warning(&rd.pos_label(in_el), &what));
    }
    let ic: M3 = std::array::from_fn(|a| std::array::from_fn(|b| Poly::constant(ic[a][b].clone())));
    let o = origin_frame(rd, rd.child(inl, "origin"), &what, pi)?;
    let f = t.compose(&o);
    let mp = Poly::constant(m);
    // Rotate into body axes and shift to the body origin: I_O += R I Rᵀ + m (rᵀr 1 − r rᵀ).
    let rot = mat_mul(&mat_mul(&f.r, &ic), &transpose(&f.r));
    body.inertial = body.inertial.plus(&Inertial::from_com(mp, &f.p, &rot));
    body.inertials += 1;
    Ok(())
}

/// Rz(yaw) Ry(pitch) Rx(roll), exactly.
fn rpy(rpy: &[Q], pi: Var) -> M3 {
    rpy_rotation([0, 1, 2].map(|k| angle_trig(&Poly::constant(rpy[k].clone()), pi)))
}

/// The transform of an `<origin xyz rpy>` (identity when absent).
fn origin_frame(rd: &Reader, origin: Option<Node>, what: &str, pi: Var) -> R<Frame> {
    let Some(o) = origin else {
        return Ok(Frame::identity());
    };
    let w = format!("the <origin> of {what}");
    let xyz = rd
        .numbers(o, "xyz", 3, &w)?
        .unwrap_or_else(|| vec![Q::ZERO; 3]);
    let angles = rd
        .numbers(o, "rpy", 3, &w)?
        .unwrap_or_else(|| vec![Q::ZERO; 3]);
    Ok(Frame {
        r: rpy(&angles, pi),
        p: std::array::from_fn(|k| Poly::constant(xyz[k].clone())),
    })
}

/// The joint's unit axis (URDF's default is `1 0 0`). An axis of length exactly 1, or a
/// multiple of a coordinate axis, is taken exactly; any other (URDF normalises it) becomes
/// (sin ϑ cos φ, sin ϑ sin φ, cos ϑ) with constant angles ϑ, φ of its direction, each an exact
/// rational point of the unit circle, so the axis is still exactly a unit vector.
fn joint_axis(rd: &Reader, joint: Node, what: &str, pi: Var) -> R<V3> {
    let Some(a) = rd.child(joint, "axis") else {
        return Ok([Poly::one(), Poly::zero(), Poly::zero()]);
    };
    let u = rd
        .numbers(a, "xyz", 3, &format!("the <axis> of {what}"))?
        .unwrap_or_else(|| vec![Q::int(1), Q::int(0), Q::int(0)]);
    if let Some(v) = unit_axis(&u) {
        return Ok(v);
    }
    let f: Vec<f64> = u.iter().map(Q::to_f64).collect();
    let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(rd
            .attr_at(
                a,
                "xyz",
                0,
                format!("the axis of {what} is the zero vector"),
            )
            .with_hint("give the direction of the joint axis, e.g. `0 0 1`"));
    }
    let angle = |x: f64| angle_trig(&Poly::constant(Q::from_f64(x)), pi);
    let (ct, st) = angle((f[2] / norm).clamp(-1.0, 1.0).acos());
    let (cp, sp) = angle(f[1].atan2(f[0]));
    Ok([&st * &cp, &st * &sp, ct])
}

/// The exact unit vector of `u`: itself if uᵀu = 1, ±e_k for a non-zero multiple of e_k.
pub(crate) fn unit_axis(u: &[Q]) -> Option<V3> {
    let nz: Vec<usize> = (0..3).filter(|&k| !u[k].is_zero()).collect();
    if nz.len() == 1 {
        let k = nz[0];
        let mut v: V3 = Default::default();
        v[k] = Poly::int(if u[k].is_negative() { -1 } else { 1 });
        return Some(v);
    }
    let n2 = &(&(&u[0] * &u[0]) + &(&u[1] * &u[1])) + &(&u[2] * &u[2]);
    n2.is_one()
        .then(|| std::array::from_fn(|k| Poly::constant(u[k].clone())))
}

fn limits(rd: &Reader, jt: &UJoint, what: &str) -> R<Limits> {
    let Some(l) = rd.child(jt.node, "limit") else {
        return Ok(Limits::default());
    };
    let w = format!("the <limit> of {what}");
    let num = |a: &str| rd.number(l, a, &w);
    let (mut lower, mut upper) = (num("lower")?, num("upper")?);
    if jt.kind == Kind::Continuous {
        lower = None;
        upper = None;
    }
    if let (Some(lo), Some(up)) = (&lower, &upper) {
        if up < lo {
            return Err(rd
                .attr_at(l, "upper", 0, format!("upper {up} is below lower {lo} in {w}"))
                .with_hint("`lower` is the smallest allowed joint position and `upper` the largest; swap them"));
        }
    }
    let magnitude = |a: &str| -> R<Option<Poly>> {
        let v = num(a)?;
        if let Some(x) = v.as_ref().filter(|x| x.is_negative()) {
            return Err(rd
                .attr_at(l, a, 0, format!("negative `{a}` {x} in {w}"))
                .with_hint(format!(
                "a `{a}` limit is a magnitude (|q̇| or |τ| at most this): write it without the sign"
            )));
        }
        Ok(v.map(Poly::constant))
    };
    Ok(Limits {
        lower: lower.map(Poly::constant),
        upper: upper.map(Poly::constant),
        velocity: magnitude("velocity")?,
        effort: magnitude("effort")?,
    })
}

/// The parameter `g` (9.81, or given in `LoadOptions::set`), the only parameter of a URDF
/// robot.
fn gravity_param(file: &str, opts: &LoadOptions, pi: Var, symbols: &mut Symbols) -> R<Vec<Param>> {
    if let Some((name, _)) = opts.set.iter().find(|(n, _)| n != "g") {
        return Err(Diagnostic::file(
            file,
            format!(
                "{}: {file} has no parameter `{name}`",
                opts.face.spell(Setting::Set(name, "…"))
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
