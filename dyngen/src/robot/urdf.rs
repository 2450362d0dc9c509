//! URDF input: a serial chain read from a URDF file into the same exact [`Robot`] as the YAML
//! description gives.
//!
//! - Joints `revolute`, `continuous` (both revolute here), `prismatic` and `fixed`. Each
//!   moving joint becomes a link with a general placement ([`Placement::General`]):
//!   frame i−1 ← frame i = `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll) · Motion(axis, q)`, the
//!   child link's frame being frame i, as URDF defines it. A fixed joint is merged exactly:
//!   its transform is composed into the next moving joint's origin (or into the tool
//!   transform after the last one), and its child's inertial data into the moving link it
//!   hangs from (masses added, first moments and inertias about the link frame's origin
//!   summed, inertias rotated and shifted with Steiner's theorem).
//! - The root link is frame 0 (its own inertial data do not move and are ignored). Gravity is
//!   `[0, 0, -g]` with the parameter `g = 9.81` (`--set g=…` changes it).
//! - Numbers are exact: a decimal is its rational, an rpy angle within 1e-12 of a multiple of
//!   π/2 is that multiple (exact 0/±1), any other angle an exact constant (cos, sin) pair.
//!   An axis of length exactly 1 or along a coordinate axis is exact; any other direction is
//!   normalised through two constant angles (exact cos/sin pairs), as URDF normalises it.
//! - `<inertial>`: `<origin xyz rpy>` of the inertial frame in the link frame, `<mass value>`,
//!   `<inertia ixx ixy ixz iyy iyz izz>` (tensor entries about the CoM, inertial-frame axes).
//!   Every moving link needs one (on itself or on a link fixed to it).
//! - `<limit lower upper velocity effort>` → [`Limits`]; `<dynamics damping friction>` →
//!   viscous and Coulomb friction; a `<transmission>` whose `<actuator>` has
//!   `<drake:rotor_inertia value>` (and `<drake:gear_ratio value>` or
//!   `<mechanicalReduction>`) → the joint's motor.
//! - A tree that branches (two child subtrees with moving joints) is an error naming the link,
//!   unless [`LoadOptions::tip`] selects the chain from the root to that link. Subtrees off
//!   the chain that hang by fixed joints only are merged; moving subtrees off the chain (and
//!   beyond the tip) are left out.

use super::{
    classify_angle, latex_name, normalise_angle_key, ConstAngle, JointVar, Keep, Limits, Link,
    LoadOptions, Param, Placement, Robot, Trig,
};
use crate::error::{Diagnostic, Pos};
use crate::expr;
use crate::kinematics::{mat_mul, transpose, vadd, Frame, M3, V3};
use crate::poly::{Poly, Var, Q};
use crate::robot::JointKind;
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
}

struct UJoint<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
    kind: Kind,
    parent: usize,
    child: usize,
}

struct ULink<'a, 'i> {
    name: String,
    node: Node<'a, 'i>,
}

struct Reader<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
}

impl<'a> Reader<'a> {
    fn pos_of(&self, byte: usize) -> Pos {
        let p = self.doc.text_pos_at(byte);
        Pos::new(p.row, p.col)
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

    /// The numbers of a whitespace-separated attribute, exactly.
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

/// Constant angles met while reading, with their (cos, sin) symbol pairs.
struct Angles {
    keys: HashMap<Poly, u32>,
    list: Vec<ConstAngle>,
    pi: Var,
}

impl Angles {
    fn trig(&mut self, v: &Q, symbols: &mut Symbols) -> (Poly, Poly) {
        match classify_angle(&Poly::constant(v.clone()), self.pi) {
            Trig::Exact(c, s) => (Poly::int(c), Poly::int(s)),
            Trig::Pair(key) => {
                let (key, flip) = normalise_angle_key(key);
                let idx = match self.keys.get(&key) {
                    Some(&i) => i,
                    None => {
                        let k = self.list.len() + 1;
                        let idx = symbols.add_angle(
                            (&format!("cphi{k}"), &format!("\\cos\\varphi_{{{k}}}")),
                            (&format!("sphi{k}"), &format!("\\sin\\varphi_{{{k}}}")),
                            Role::ConstAngle,
                        );
                        self.keys.insert(key.clone(), idx);
                        self.list.push(ConstAngle {
                            index: idx,
                            value: key,
                        });
                        idx
                    }
                };
                let s = Poly::var(Var::sin(idx));
                (Poly::var(Var::cos(idx)), if flip { -s } else { s })
            }
        }
    }

    /// Rz(yaw) Ry(pitch) Rx(roll), exactly.
    fn rpy(&mut self, rpy: &[Q], symbols: &mut Symbols) -> M3 {
        let (cr, sr) = self.trig(&rpy[0], symbols);
        let (cp, sp) = self.trig(&rpy[1], symbols);
        let (cy, sy) = self.trig(&rpy[2], symbols);
        let (o, z) = (Poly::one, Poly::zero);
        let rx = [[o(), z(), z()], [z(), cr.clone(), -&sr], [z(), sr, cr]];
        let ry = [
            [cp.clone(), z(), sp.clone()],
            [z(), o(), z()],
            [-&sp, z(), cp],
        ];
        let rz = [[cy.clone(), -&sy, z()], [sy, cy, z()], [z(), z(), o()]];
        mat_mul(&rz, &mat_mul(&ry, &rx))
    }
}

/// One moving link being assembled.
struct Body {
    mass: Poly,
    h: V3,
    io: M3,
    inertials: usize,
}

impl Body {
    fn new() -> Body {
        Body {
            mass: Poly::zero(),
            h: Default::default(),
            io: Default::default(),
            inertials: 0,
        }
    }
}

/// Reads a URDF file into a [`Robot`]; see the module docs.
pub(crate) fn build(file: &str, text: &str, opts: &LoadOptions) -> R<Robot> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        let msg = e.to_string();
        let suffix = format!(" at {}:{}", p.row, p.col);
        let msg = msg.strip_suffix(&suffix).unwrap_or(&msg);
        Diagnostic::at(file, Pos::new(p.row, p.col), format!("XML error: {msg}"))
            .with_hint("the file must be well-formed XML (a URDF `<robot>` document)")
    })?;
    let rd = Reader { file, doc: &doc };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(rd
            .at(
                root,
                format!(
                    "the root element is <{}>, expected <robot>",
                    root.tag_name().name()
                ),
            )
            .with_hint(
                "a URDF file is a `<robot name=\"…\">` element with <link> and <joint> elements",
            ));
    }
    let name = sanitize(root.attribute("name").unwrap_or("robot"));

    // Links and joints.
    let mut links: Vec<ULink> = Vec::new();
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for n in root
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "link")
    {
        let lname = rd.required(n, "name", "a <link>")?;
        if let Some(&first) = by_name.get(lname) {
            let line = rd.pos_of(links[first].node.range().start).line;
            return Err(rd
                .attr_at(n, "name", 0, format!("duplicate link `{lname}`"))
                .with_hint(format!("a link of this name is already declared at line {line}; link names must be unique")));
        }
        by_name.insert(lname, links.len());
        links.push(ULink {
            name: lname.to_string(),
            node: n,
        });
    }
    if links.is_empty() {
        return Err(rd
            .at(root, "the URDF has no <link>")
            .with_hint("describe the robot's links with <link name=\"…\"> elements and connect them with <joint> elements"));
    }
    let mut joints: Vec<UJoint> = Vec::new();
    let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
    for n in root
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "joint")
    {
        let jname = rd.required(n, "name", "a <joint>")?.to_string();
        let what = format!("joint `{jname}`");
        let ty = rd.required(n, "type", &what)?;
        let kind = match ty {
            "revolute" => Kind::Revolute,
            "continuous" => Kind::Continuous,
            "prismatic" => Kind::Prismatic,
            "fixed" => Kind::Fixed,
            "floating" | "planar" => {
                return Err(rd
                    .attr_at(n, "type", 0, format!("unsupported joint type `{ty}` of {what}"))
                    .with_hint("dyngen models fixed-base serial chains: the joint types are `revolute`, `continuous`, `prismatic` and `fixed`"))
            }
            other => {
                return Err(rd
                    .attr_at(n, "type", 0, format!("unknown joint type `{other}` of {what}"))
                    .with_hint("URDF joint types: `revolute`, `continuous`, `prismatic`, `fixed` (and `floating`, `planar`, which dyngen does not support)"))
            }
        };
        if let Some(m) = rd.child(n, "mimic") {
            return Err(rd
                .at(m, format!("{what} mimics another joint"))
                .with_hint("mimic joints (coupled joint variables) are not supported; remove the <mimic> element or make the joint fixed"));
        }
        let end = |tag: &str| -> R<usize> {
            let e = rd.child(n, tag).ok_or_else(|| {
                rd.at(n, format!("{what} has no <{tag}>"))
                    .with_hint(format!(
                        "add `<{tag} link=\"…\"/>` naming the joint's {tag} link"
                    ))
            })?;
            let l = rd.required(e, "link", &format!("the <{tag}> of {what}"))?;
            by_name.get(l).copied().ok_or_else(|| {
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
            let o: &UJoint = &joints[other];
            return Err(rd
                .at(n, format!(
                    "link `{}` has two parent joints, `{}` and `{jname}`",
                    links[child].name, o.name
                ))
                .with_hint("a URDF is a tree: each link is the child of at most one joint (closed chains are not supported)"));
        }
        parent_of[child] = Some(joints.len());
        joints.push(UJoint {
            name: jname,
            node: n,
            kind,
            parent,
            child,
        });
    }

    // The root, and no cycles.
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_of[l].is_none())
        .collect();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (j, jt) in joints.iter().enumerate() {
        children[jt.parent].push(j);
    }
    let mut reached = vec![false; links.len()];
    if let Some(&r) = roots.first() {
        let mut stack = vec![r];
        while let Some(l) = stack.pop() {
            reached[l] = true;
            stack.extend(children[l].iter().map(|&j| joints[j].child));
        }
    }
    if let Some(l) = (0..links.len()).find(|&l| !reached[l] && parent_of[l].is_some()) {
        // Walk up to find the cycle.
        let mut seen = vec![false; links.len()];
        let mut x = l;
        while !seen[x] {
            seen[x] = true;
            x = joints[parent_of[x].expect("in a cycle")].parent;
        }
        let j = &joints[parent_of[x].expect("in a cycle")];
        let mut names = vec![links[x].name.clone()];
        let mut y = j.parent;
        while y != x {
            names.push(links[y].name.clone());
            y = joints[parent_of[y].expect("in a cycle")].parent;
        }
        names.reverse();
        return Err(rd
            .at(
                j.node,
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
            ));
    }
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
    let root_link = roots[0];

    // Which subtrees contain moving joints.
    let moving_below = {
        let mut m = vec![false; links.len()];
        // Post-order: children first (the tree has no cycles now).
        let mut order = Vec::new();
        let mut stack = vec![root_link];
        while let Some(l) = stack.pop() {
            order.push(l);
            stack.extend(children[l].iter().map(|&j| joints[j].child));
        }
        for &l in order.iter().rev() {
            m[l] = children[l]
                .iter()
                .any(|&j| joints[j].kind != Kind::Fixed || m[joints[j].child]);
        }
        m
    };
    let moves = |j: usize| joints[j].kind != Kind::Fixed || moving_below[joints[j].child];

    // The chain: joints from the root to the tip.
    let path: Vec<usize> = match &opts.tip {
        Some(tip) => {
            let Some(&t) = by_name.get(tip.as_str()) else {
                let mut names: Vec<&str> = links.iter().map(|l| l.name.as_str()).collect();
                names.sort_unstable();
                return Err(Diagnostic::file(
                    file,
                    format!("tip link `{tip}` is not a link of {file}"),
                )
                .with_hint(format!("links: {}", names.join(", "))));
            };
            let mut p = Vec::new();
            let mut x = t;
            while let Some(j) = parent_of[x] {
                p.push(j);
                x = joints[j].parent;
            }
            p.reverse();
            p
        }
        None => {
            let mut p = Vec::new();
            let mut x = root_link;
            loop {
                let movers: Vec<usize> =
                    children[x].iter().copied().filter(|&j| moves(j)).collect();
                let next = match movers.len() {
                    0 if children[x].len() == 1 => children[x][0],
                    0 => break,
                    1 => movers[0],
                    _ => {
                        let mut leaves = Vec::new();
                        for &j in &movers {
                            leaf_names(&links, &joints, &children, joints[j].child, &mut leaves);
                        }
                        return Err(rd
                            .at(links[x].node, format!(
                                "the robot branches at link `{}` (joints {})",
                                links[x].name,
                                movers.iter().map(|&j| format!("`{}`", joints[j].name)).collect::<Vec<_>>().join(", ")
                            ))
                            .with_hint(format!(
                                "dyngen models one serial chain: choose its last link with `--tip LINK` (macro: `tip = \"LINK\"`), e.g. one of {}",
                                leaves.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
                            )));
                    }
                };
                p.push(next);
                x = joints[next].child;
            }
            p
        }
    };
    let on_path: Vec<bool> = {
        let mut v = vec![false; joints.len()];
        for &j in &path {
            v[j] = true;
        }
        v
    };
    let movers: Vec<usize> = path
        .iter()
        .copied()
        .filter(|&j| joints[j].kind != Kind::Fixed)
        .collect();
    if movers.is_empty() {
        return Err(rd
            .at(root, "the chain has no moving joint")
            .with_hint("a robot needs at least one `revolute`, `continuous` or `prismatic` joint on the chain from the root link"));
    }

    // Symbols, in the order the YAML reader creates them: π, parameters, joint variables, then
    // per link q̇, q̈, sgn q̇ (and constant angles as they are met), then the wrench.
    let mut symbols = Symbols::new();
    let pi = symbols.add_plain("pi", "\\pi", Role::Param);
    let params = gravity_param(file, opts, pi, &mut symbols)?;
    let g = if params[0].substituted {
        params[0].value.clone().expect("substituted")
    } else {
        Poly::var(params[0].var)
    };
    let n = movers.len();
    let mut qvars = Vec::with_capacity(n);
    for (i, &j) in movers.iter().enumerate() {
        let k = i + 1;
        qvars.push(match joints[j].kind {
            Kind::Prismatic => JointVar::Prismatic {
                d: symbols.add_plain(&format!("d{k}"), &format!("d_{{{k}}}"), Role::JointDisp(i)),
            },
            _ => JointVar::Revolute {
                angle: symbols.add_angle(
                    (&format!("c{k}"), &format!("c_{{{k}}}")),
                    (&format!("s{k}"), &format!("s_{{{k}}}")),
                    Role::JointAngle(i),
                ),
            },
        });
    }
    let mut angles = Angles {
        keys: HashMap::new(),
        list: Vec::new(),
        pi,
    };

    // Transmissions: joint name → (rotor inertia, gear ratio).
    let mut motors: HashMap<String, (Poly, Poly)> = HashMap::new();
    for t in root
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "transmission")
    {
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

    // Assign every link to a body: −1 the root body (frame 0), k the k-th moving link; and
    // its pose in that body's frame.
    let mut out_links: Vec<Link> = Vec::with_capacity(n);
    let mut body_frame_of: Vec<Option<(usize, Frame)>> = vec![None; links.len()];
    // body index 0 = frame 0 (root), i+1 = moving link i.
    body_frame_of[root_link] = Some((0, Frame::identity()));
    let mut bodies: Vec<Body> = (0..=n).map(|_| Body::new()).collect();
    let mut body_link: Vec<usize> = vec![root_link];
    let mut tool: Option<Frame> = None;
    let mut mover_index = 0;
    for &j in &path {
        let jt = &joints[j];
        let what = format!("joint `{}`", jt.name);
        let (b, t_parent) = body_frame_of[jt.parent].clone().expect("parent placed");
        let origin = rd.child(jt.node, "origin");
        let is_mover = jt.kind != Kind::Fixed;
        if is_mover {
            let i = mover_index;
            let k = i + 1;
            // q̇, q̈, sgn first, as the YAML reader does.
            let (qd, qdd, sgn) = symbols.add_joint_rates(i, jt.kind == Kind::Prismatic);
            let o = origin_frame(&rd, origin, &what, &mut angles, &mut symbols)?;
            let placed = t_parent.compose(&o);
            let axis = joint_axis(&rd, jt.node, &what, &mut angles, &mut symbols)?;
            let limits = limits(&rd, jt, &what)?;
            let (viscous, coulomb) = match rd.child(jt.node, "dynamics") {
                None => (None, None),
                Some(d) => (
                    rd.number(d, "damping", &what)?.map(Poly::constant),
                    rd.number(d, "friction", &what)?.map(Poly::constant),
                ),
            };
            let (cos_theta, sin_theta, d) = match qvars[i] {
                JointVar::Revolute { angle } => (
                    Poly::var(Var::cos(angle)),
                    Poly::var(Var::sin(angle)),
                    Poly::zero(),
                ),
                JointVar::Prismatic { d } => (Poly::one(), Poly::zero(), Poly::var(d)),
            };
            out_links.push(Link {
                name: Some(links[jt.child].name.clone()),
                joint: if jt.kind == Kind::Prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                q: qvars[i],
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
                mass: Poly::zero(),
                com: Default::default(),
                inertia: Default::default(),
                first_moment: Default::default(),
                inertia_origin: Default::default(),
                viscous,
                coulomb,
                motor: motors.get(&jt.name).cloned(),
                placement: Placement::General {
                    rot: placed.r,
                    pos: placed.p,
                    axis,
                },
                limits,
            });
            body_frame_of[jt.child] = Some((k, Frame::identity()));
            body_link.push(jt.child);
            mover_index += 1;
        } else {
            let o = origin_frame(&rd, origin, &what, &mut angles, &mut symbols)?;
            body_frame_of[jt.child] = Some((b, t_parent.compose(&o)));
        }
        // Merge the inertial data of the child and of everything fixed to it off the chain.
        let (cb, ct) = body_frame_of[jt.child].clone().expect("placed");
        merge_fixed(
            &rd,
            &links,
            &joints,
            &children,
            &on_path,
            jt.child,
            cb,
            &ct,
            &mut bodies,
            &mut angles,
            &mut symbols,
        )?;
    }
    // The root's fixed subtrees (off the chain) belong to frame 0 and do not move; nothing to do.
    if let Some(&last) = path.last() {
        let (b, t) = body_frame_of[joints[last].child].clone().expect("placed");
        if b == n && t != Frame::identity() {
            tool = Some(t);
        }
    }

    // Inertial data per moving link.
    for (i, l) in out_links.iter_mut().enumerate() {
        let body = &bodies[i + 1];
        if body.inertials == 0 {
            let child = body_link[i + 1];
            return Err(rd
                .at(links[child].node, format!(
                    "link `{}` (moved by joint `{}`) has no <inertial>",
                    links[child].name, joints[movers[i]].name
                ))
                .with_hint("add `<inertial><origin xyz=\"…\" rpy=\"…\"/><mass value=\"…\"/><inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/></inertial>` (mass 0 for a massless link)"));
        }
        l.mass = body.mass.clone();
        l.first_moment = body.h.clone();
        l.inertia_origin = body.io.clone();
        // CoM and inertia about it, where the mass is a non-zero number.
        match body.mass.as_constant() {
            Some(m) if !m.is_zero() => {
                let inv = m.recip().expect("non-zero");
                let c: V3 = std::array::from_fn(|k| body.h[k].scale(&inv));
                let cc: Poly = c.iter().map(|x| x * x).sum();
                l.inertia = std::array::from_fn(|a| {
                    std::array::from_fn(|b| {
                        let shift = if a == b {
                            &cc - &(&c[a] * &c[b])
                        } else {
                            -&(&c[a] * &c[b])
                        };
                        &body.io[a][b] - &(&body.mass * &shift)
                    })
                });
                l.com = c;
            }
            _ => {
                l.com = Default::default();
                l.inertia = body.io.clone();
            }
        }
    }

    let wrench = std::array::from_fn(|k| {
        symbols.add_plain(
            &format!("h{}", k + 1),
            &format!("h_{{{}}}", k + 1),
            Role::Wrench(k),
        )
    });
    Ok(Robot {
        name,
        file: file.to_string(),
        description: None,
        source: None,
        convention: super::Convention::Modified,
        symbols,
        params,
        links: out_links,
        gravity: [Poly::zero(), Poly::zero(), -&g],
        base: None,
        tool: tool.map(|t| t.to_mat4()),
        const_angles: angles.list,
        pi,
        wrench,
    })
}

/// Leaf links below `l` (for the branching hint).
fn leaf_names(
    links: &[ULink],
    joints: &[UJoint],
    children: &[Vec<usize>],
    l: usize,
    out: &mut Vec<String>,
) {
    if children[l].is_empty() {
        out.push(links[l].name.clone());
    }
    for &j in &children[l] {
        leaf_names(links, joints, children, joints[j].child, out);
    }
}

/// Adds the inertial data of link `l` (pose `t` in body `b`) and of every link fixed to it
/// off the chain.
#[allow(clippy::too_many_arguments)]
fn merge_fixed(
    rd: &Reader,
    links: &[ULink],
    joints: &[UJoint],
    children: &[Vec<usize>],
    on_path: &[bool],
    l: usize,
    b: usize,
    t: &Frame,
    bodies: &mut [Body],
    angles: &mut Angles,
    symbols: &mut Symbols,
) -> R<()> {
    add_inertial(rd, &links[l], t, &mut bodies[b], angles, symbols)?;
    for &j in &children[l] {
        let jt = &joints[j];
        if on_path[j] || jt.kind != Kind::Fixed {
            continue;
        }
        let what = format!("joint `{}`", jt.name);
        let o = origin_frame(rd, rd.child(jt.node, "origin"), &what, angles, symbols)?;
        let tc = t.compose(&o);
        merge_fixed(
            rd, links, joints, children, on_path, jt.child, b, &tc, bodies, angles, symbols,
        )?;
    }
    Ok(())
}

/// Adds one link's `<inertial>` (if any), placed at `t` in the body frame.
fn add_inertial(
    rd: &Reader,
    link: &ULink,
    t: &Frame,
    body: &mut Body,
    angles: &mut Angles,
    symbols: &mut Symbols,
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
    let mut e = [
        Q::int(0),
        Q::int(0),
        Q::int(0),
        Q::int(0),
        Q::int(0),
        Q::int(0),
    ];
    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .iter()
        .enumerate()
    {
        e[k] = rd.number(in_el, a, &what)?.ok_or_else(|| {
            rd.at(in_el, format!("the <inertia> in {what} has no `{a}`"))
                .with_hint("give all six: ixx, ixy, ixz, iyy, iyz, izz")
        })?;
    }
    let [xx, xy, xz, yy, yz, zz] = e.map(Poly::constant);
    let ic: M3 = [
        [xx, xy.clone(), xz.clone()],
        [xy, yy, yz.clone()],
        [xz, yz, zz],
    ];
    // Positive semi-definite (a published tensor may fail the triangle inequality; URDF has
    // no way to say so knowingly, so that is not checked).
    {
        let v: Vec<f64> = ic
            .iter()
            .flatten()
            .map(|p| p.as_constant().map(|q| q.to_f64()).unwrap_or(0.0))
            .collect();
        let mat = nalgebra::Matrix3::from_row_slice(&v);
        let ev = mat.symmetric_eigenvalues();
        let scale = ev.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-300);
        if ev.min() < -1e-9 * scale {
            return Err(rd
                .at(in_el, format!("the inertia tensor in {what} is not positive semi-definite (smallest principal moment {:.6e})", ev.min()))
                .with_hint("the entries are the tensor's (ixy = −∫xy dm); check their signs and values"));
        }
    }
    let o = origin_frame(rd, rd.child(inl, "origin"), &what, angles, symbols)?;
    let f = t.compose(&o);
    let mp = Poly::constant(m);
    // Rotate into body axes and shift to the body origin: I_O += R I Rᵀ + m (rᵀr 1 − r rᵀ).
    let rot = mat_mul(&mat_mul(&f.r, &ic), &transpose(&f.r));
    let (h, io) = super::steiner(&mp, &f.p, &rot);
    body.mass += &mp;
    body.h = vadd(&body.h, &h);
    body.io = std::array::from_fn(|a| std::array::from_fn(|c| &body.io[a][c] + &io[a][c]));
    body.inertials += 1;
    Ok(())
}

/// The transform of an `<origin xyz rpy>` (identity when absent).
fn origin_frame(
    rd: &Reader,
    origin: Option<Node>,
    what: &str,
    angles: &mut Angles,
    symbols: &mut Symbols,
) -> R<Frame> {
    let Some(o) = origin else {
        return Ok(Frame::identity());
    };
    let w = format!("the <origin> of {what}");
    let xyz = rd
        .numbers(o, "xyz", 3, &w)?
        .unwrap_or_else(|| vec![Q::int(0), Q::int(0), Q::int(0)]);
    let rpy = rd
        .numbers(o, "rpy", 3, &w)?
        .unwrap_or_else(|| vec![Q::int(0), Q::int(0), Q::int(0)]);
    Ok(Frame {
        r: angles.rpy(&rpy, symbols),
        p: std::array::from_fn(|k| Poly::constant(xyz[k].clone())),
    })
}

/// The joint's unit axis (URDF's default is `1 0 0`). An axis of length exactly 1, or a
/// multiple of a coordinate axis, is taken exactly; any other (URDF normalises it) becomes
/// (sin ϑ cos φ, sin ϑ sin φ, cos ϑ) with constant angles ϑ, φ of its direction, each an exact
/// (cos, sin) pair, so the axis is still exactly a unit vector.
fn joint_axis(
    rd: &Reader,
    joint: Node,
    what: &str,
    angles: &mut Angles,
    symbols: &mut Symbols,
) -> R<V3> {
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
    let angle = |x: f64| Q::parse_decimal(&format!("{x}")).unwrap_or_else(|| Q::int(0));
    let theta = angle((f[2] / norm).clamp(-1.0, 1.0).acos());
    let phi = angle(f[1].atan2(f[0]));
    let (ct, st) = angles.trig(&theta, symbols);
    let (cp, sp) = angles.trig(&phi, symbols);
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

/// The parameter `g` (9.81, or `--set g=…`), the only parameter of a URDF robot.
fn gravity_param(file: &str, opts: &LoadOptions, pi: Var, symbols: &mut Symbols) -> R<Vec<Param>> {
    if let Some((name, _)) = opts.set.iter().find(|(n, _)| n != "g") {
        return Err(Diagnostic::file(
            file,
            format!("`--set {name}=…`: {file} has no parameter `{name}`"),
        )
        .with_hint("a URDF robot has one parameter, `g` (gravity, 9.81 by default)"));
    }
    let mut value = Poly::constant(Q::parse_decimal("9.81").expect("decimal"));
    for (name, text) in opts.set.iter().filter(|(n, _)| n == "g") {
        let mut resolve = |id: &str| (id == "pi").then(|| Poly::var(pi));
        value = expr::parse(text, &mut resolve).map_err(|e| {
            Diagnostic::file(
                "--set",
                format!(
                    "`--set {name}={text}`: `{text}` is not a number ({})",
                    e.message
                ),
            )
            .with_hint("give a number, e.g. `--set g=9.81`")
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
