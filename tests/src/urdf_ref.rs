//! An f64 reference for URDF trees that is independent of dyngen's URDF reader: it parses the
//! file itself (with `roxmltree`) and runs a tree recursive Newton–Euler over every link below
//! the chosen root, written straight from the textbook recursions (Featherstone, *Rigid Body
//! Dynamics Algorithms* §5.3; the course's §9–10 in link frames). Only the small vector helpers
//! of this crate are shared; nothing comes from the `dyngen` crate.
//!
//! The rules (which the URDF front-end under test follows):
//! * joint `<origin xyz rpy>`: parent link ← joint frame = Trans(xyz)·Rz(y)Ry(p)Rx(r); the child
//!   link frame is the joint frame moved by the joint (rotation by q about the normalised
//!   `<axis xyz>`, default 1 0 0, for revolute/continuous; translation q·axis for prismatic);
//! * `<inertial>`: `<origin>` of the CoM frame in the link frame, `<mass value>`, `<inertia>`
//!   about the CoM in CoM-frame axes; a link without it is massless; everything else is ignored;
//! * coordinates: the revolute/continuous/prismatic joints on the path root → tip, except those
//!   in `locks` and mimic followers; a follower on the path whose leader is a coordinate moves
//!   with q_F = k q_L + c and adds k·τ_F to τ_L; every other movable joint is held (its `locks`
//!   value; else, for a follower whose leader is held, k·(leader's `locks` value or 0) + c;
//!   else 0); floating/planar joints off the path are held at identity.

use super::{add, cross, dot, mm, mv, scale, sub, tr, M, V};
use std::collections::HashMap;

const I3: M = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Revolute,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

/// How a joint of the subtree moves.
#[derive(Clone, Copy, Debug)]
enum Motion {
    /// Coordinate number i.
    Coord(usize),
    /// Mimic follower of coordinate `coord`: q = k q_coord + c.
    Mimic { coord: usize, k: f64, c: f64 },
    /// Held at this value (ignored by fixed/floating/planar joints).
    Held(f64),
}

/// One link of the subtree below the root, with the joint that carries it.
#[derive(Clone, Debug)]
struct Node {
    /// Index of the parent node (the root node has none).
    parent: Option<usize>,
    /// Mass.
    m: f64,
    /// CoM in the link frame.
    com: V,
    /// Inertia about the CoM in link-frame axes.
    inertia: M,
    /// Joint type (Fixed for the root node).
    kind: Kind,
    /// Parent link ← joint frame.
    rot: M,
    pos: V,
    /// Unit axis (joint frame = child frame axes).
    axis: V,
    motion: Motion,
}

/// An f64 model of a URDF tree below a fixed root link, with a chain of coordinates to a tip.
#[derive(Clone, Debug)]
pub struct UrdfRef {
    /// Topological order: node 0 is the root link, every parent before its children.
    nodes: Vec<Node>,
    /// Nodes on the path root → tip (root excluded), in order.
    path: Vec<usize>,
    /// Joint names of the coordinates.
    coords: Vec<String>,
    /// Gravity in the root link frame.
    gravity: V,
}

struct RawLink {
    name: String,
    m: f64,
    com: V,
    inertia: M,
}

struct RawJoint {
    name: String,
    kind: Kind,
    parent: usize,
    child: usize,
    rot: M,
    pos: V,
    axis: V,
    /// (leader name, multiplier, offset).
    mimic: Option<(String, f64, f64)>,
}

fn numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let v: Vec<f64> = s
        .split_whitespace()
        .map(|t| t.parse::<f64>().map_err(|e| format!("{what}: '{t}': {e}")))
        .collect::<Result<_, _>>()?;
    v.try_into()
        .map_err(|v: Vec<f64>| format!("{what}: expected {N} numbers, found {}", v.len()))
}

fn number(s: Option<&str>, default: f64, what: &str) -> Result<f64, String> {
    match s {
        None => Ok(default),
        Some(s) => s.trim().parse().map_err(|e| format!("{what}: '{s}': {e}")),
    }
}

/// Rz(yaw) Ry(pitch) Rx(roll).
fn rpy_matrix(r: f64, p: f64, y: f64) -> M {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Rotation by q about the unit vector u (Rodrigues).
fn axis_angle(u: V, q: f64) -> M {
    let (s, c) = q.sin_cos();
    let k = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = c * I3[i][j] + s * k[i][j] + (1.0 - c) * u[i] * u[j];
        }
    }
    m
}

/// `<origin xyz rpy>` of element `e` (identity when absent).
fn origin_of(e: roxmltree::Node, what: &str) -> Result<(M, V), String> {
    match child(e, "origin") {
        None => Ok((I3, [0.0; 3])),
        Some(o) => {
            let xyz = numbers::<3>(
                o.attribute("xyz").unwrap_or("0 0 0"),
                &format!("{what} origin xyz"),
            )?;
            let rpy = numbers::<3>(
                o.attribute("rpy").unwrap_or("0 0 0"),
                &format!("{what} origin rpy"),
            )?;
            Ok((rpy_matrix(rpy[0], rpy[1], rpy[2]), xyz))
        }
    }
}

/// Is `e` a plain (un-namespaced, or in the document's default namespace) element named `name`?
fn is(e: roxmltree::Node, name: &str) -> bool {
    e.is_element()
        && e.tag_name().name() == name
        && e.tag_name().namespace() == e.lookup_namespace_uri(None)
}

fn child<'a, 'i>(e: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    e.children().find(|c| is(*c, name))
}

fn parse(text: &str) -> Result<(Vec<RawLink>, Vec<RawJoint>), String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("XML: {e}"))?;
    let robot = doc.root_element();
    if !is(robot, "robot") {
        return Err(format!(
            "the root element is <{}>, not <robot>",
            robot.tag_name().name()
        ));
    }
    let mut links = Vec::new();
    let mut index = HashMap::new();
    for l in robot.children().filter(|c| is(*c, "link")) {
        let name = l
            .attribute("name")
            .ok_or("a <link> without a name")?
            .to_string();
        let (mut m, mut com, mut inertia) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        if let Some(i) = child(l, "inertial") {
            let what = format!("link {name} inertial");
            let (r, p) = origin_of(i, &what)?;
            com = p;
            m = number(
                child(i, "mass").and_then(|e| e.attribute("value")),
                0.0,
                &what,
            )?;
            if let Some(t) = child(i, "inertia") {
                let a = |k: &str| number(t.attribute(k), 0.0, &format!("{what} {k}"));
                let (xx, xy, xz, yy, yz, zz) = (
                    a("ixx")?,
                    a("ixy")?,
                    a("ixz")?,
                    a("iyy")?,
                    a("iyz")?,
                    a("izz")?,
                );
                let ic = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
                inertia = mm(&mm(&r, &ic), &tr(&r));
            }
        }
        if index.insert(name.clone(), links.len()).is_some() {
            return Err(format!("link {name} is defined twice"));
        }
        links.push(RawLink {
            name,
            m,
            com,
            inertia,
        });
    }
    let mut joints = Vec::new();
    let mut names = HashMap::new();
    for j in robot.children().filter(|c| is(*c, "joint")) {
        let name = j
            .attribute("name")
            .ok_or("a <joint> without a name")?
            .to_string();
        let ty = j
            .attribute("type")
            .ok_or(format!("joint {name} has no type"))?;
        let kind = match ty {
            "revolute" | "continuous" => Kind::Revolute,
            "prismatic" => Kind::Prismatic,
            "fixed" => Kind::Fixed,
            "floating" => Kind::Floating,
            "planar" => Kind::Planar,
            _ => return Err(format!("joint {name}: unknown type '{ty}'")),
        };
        let link = |tag: &str| -> Result<usize, String> {
            let l = child(j, tag)
                .and_then(|e| e.attribute("link"))
                .ok_or(format!("joint {name} has no <{tag} link>"))?;
            index
                .get(l)
                .copied()
                .ok_or(format!("joint {name}: unknown {tag} link {l}"))
        };
        let (parent, child_link) = (link("parent")?, link("child")?);
        let (rot, pos) = origin_of(j, &format!("joint {name}"))?;
        let mut axis = match child(j, "axis") {
            Some(a) => numbers::<3>(
                a.attribute("xyz").unwrap_or("1 0 0"),
                &format!("joint {name} axis"),
            )?,
            None => [1.0, 0.0, 0.0],
        };
        let norm = dot(axis, axis).sqrt();
        if matches!(kind, Kind::Revolute | Kind::Prismatic) && !(norm > 0.0 && norm.is_finite()) {
            return Err(format!("joint {name}: axis {axis:?} has no direction"));
        }
        if norm > 0.0 {
            axis = scale(axis, 1.0 / norm);
        }
        let mimic = match child(j, "mimic") {
            None => None,
            Some(e) => Some((
                e.attribute("joint")
                    .ok_or(format!("joint {name}: <mimic> without a joint"))?
                    .to_string(),
                number(
                    e.attribute("multiplier"),
                    1.0,
                    &format!("joint {name} mimic multiplier"),
                )?,
                number(
                    e.attribute("offset"),
                    0.0,
                    &format!("joint {name} mimic offset"),
                )?,
            )),
        };
        if names.insert(name.clone(), joints.len()).is_some() {
            return Err(format!("joint {name} is defined twice"));
        }
        joints.push(RawJoint {
            name,
            kind,
            parent,
            child: child_link,
            rot,
            pos,
            axis,
            mimic,
        });
    }
    Ok((links, joints))
}

/// The joints from `root` to `tip_link`, root first; an error when `root` is not an ancestor.
fn path_to(
    links: &[RawLink],
    joints: &[RawJoint],
    parent_joint: &[Option<usize>],
    root: usize,
    tip_link: usize,
) -> Result<Vec<usize>, String> {
    // Tip → root, then reversed.
    let mut path_joints = Vec::new();
    let mut at = tip_link;
    while at != root {
        match parent_joint[at] {
            Some(ji) => {
                path_joints.push(ji);
                at = joints[ji].parent;
            }
            None => {
                return Err(format!(
                    "root link {} is not an ancestor of tip link {}",
                    links[root].name, links[tip_link].name
                ))
            }
        }
        if path_joints.len() > joints.len() {
            return Err("the joints form a cycle".into());
        }
    }
    path_joints.reverse();
    Ok(path_joints)
}

/// The subtree below `root`, parents first, each joint moving as `motion_of` says; with the
/// node of each link.
fn subtree(
    links: &[RawLink],
    joints: &[RawJoint],
    child_joints: &[Vec<usize>],
    root: usize,
    motion_of: impl Fn(usize) -> Motion,
) -> Result<(Vec<Node>, HashMap<usize, usize>), String> {
    let mut nodes = vec![Node {
        parent: None,
        m: links[root].m,
        com: links[root].com,
        inertia: links[root].inertia,
        kind: Kind::Fixed,
        rot: I3,
        pos: [0.0; 3],
        axis: [1.0, 0.0, 0.0],
        motion: Motion::Held(0.0),
    }];
    let mut node_of_link = HashMap::from([(root, 0usize)]);
    let mut link_of_node = vec![root];
    let mut k = 0;
    while k < nodes.len() {
        let link = link_of_node[k];
        for &ji in &child_joints[link] {
            let j = &joints[ji];
            if node_of_link.contains_key(&j.child) {
                return Err("the joints form a cycle".into());
            }
            node_of_link.insert(j.child, nodes.len());
            link_of_node.push(j.child);
            let l = &links[j.child];
            nodes.push(Node {
                parent: Some(k),
                m: l.m,
                com: l.com,
                inertia: l.inertia,
                kind: j.kind,
                rot: j.rot,
                pos: j.pos,
                axis: j.axis,
                motion: motion_of(ji),
            });
        }
        k += 1;
    }
    Ok((nodes, node_of_link))
}

impl UrdfRef {
    /// Reads the URDF `text` and sets up the chain from `root` to `tip`.
    ///
    /// root: the fixed base link (None: the tree's root link); it must be an ancestor of tip (or
    /// equal). locks: joint name → position for joints that are locked. gravity in the root
    /// link's frame (e.g. `[0, 0, -9.81]`).
    ///
    /// Errors: malformed XML or numbers, unknown root/tip/joint names (in `locks` or a
    /// `<mimic joint>`), root not an ancestor of tip, a floating/planar joint on the path.
    pub fn new(
        text: &str,
        root: Option<&str>,
        tip: &str,
        locks: &[(&str, f64)],
        gravity: [f64; 3],
    ) -> Result<UrdfRef, String> {
        Self::build(text, root, Some(tip), locks, gravity)
    }

    /// As [`UrdfRef::new`] for the whole tree below `root`: its coordinates are every movable
    /// joint (not locked, not a mimic follower), depth first from the root, a link's child
    /// joints in the order of their names (Pinocchio's order for the same file).
    pub fn whole_tree(
        text: &str,
        root: Option<&str>,
        locks: &[(&str, f64)],
        gravity: [f64; 3],
    ) -> Result<UrdfRef, String> {
        Self::build(text, root, None, locks, gravity)
    }

    fn build(
        text: &str,
        root: Option<&str>,
        tip: Option<&str>,
        locks: &[(&str, f64)],
        gravity: [f64; 3],
    ) -> Result<UrdfRef, String> {
        let (links, joints) = parse(text)?;
        let link_index: HashMap<&str, usize> = links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let joint_index: HashMap<&str, usize> = joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        // The joint carrying each link, and each link's child joints.
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (ji, j) in joints.iter().enumerate() {
            if let Some(other) = parent_joint[j.child] {
                return Err(format!(
                    "link {} is the child of joints {} and {}",
                    links[j.child].name, joints[other].name, j.name
                ));
            }
            parent_joint[j.child] = Some(ji);
            child_joints[j.parent].push(ji);
        }
        let root = match root {
            Some(r) => *link_index.get(r).ok_or(format!("unknown root link {r}"))?,
            None => {
                let roots: Vec<usize> = (0..links.len())
                    .filter(|&i| parent_joint[i].is_none())
                    .collect();
                match roots.as_slice() {
                    [r] => *r,
                    [] => return Err("the joints form a cycle: no root link".into()),
                    _ => {
                        let names: Vec<&str> =
                            roots.iter().map(|&i| links[i].name.as_str()).collect();
                        return Err(format!("several root links: {}", names.join(", ")));
                    }
                }
            }
        };

        let mut locked: HashMap<&str, f64> = HashMap::new();
        for &(name, v) in locks {
            if !joint_index.contains_key(name) {
                return Err(format!("unknown joint {name} in locks"));
            }
            locked.insert(name, v);
        }
        for j in &joints {
            if let Some((leader, _, _)) = &j.mimic {
                if !joint_index.contains_key(leader.as_str()) {
                    return Err(format!("joint {} mimics unknown joint {leader}", j.name));
                }
            }
        }
        let path_joints = match tip {
            Some(tip) => {
                let tip_link = *link_index
                    .get(tip)
                    .ok_or(format!("unknown tip link {tip}"))?;
                path_to(&links, &joints, &parent_joint, root, tip_link)?
            }
            None => {
                // Depth first, children by joint name.
                let sorted = |l: usize| {
                    let mut kids = child_joints[l].clone();
                    kids.sort_by(|&a, &b| joints[a].name.cmp(&joints[b].name));
                    kids
                };
                let mut out = Vec::new();
                let mut stack: Vec<usize> = sorted(root).into_iter().rev().collect();
                while let Some(j) = stack.pop() {
                    out.push(j);
                    stack.extend(sorted(joints[j].child).into_iter().rev());
                }
                out
            }
        };
        let on_path: Vec<bool> = {
            let mut v = vec![false; joints.len()];
            for &ji in &path_joints {
                v[ji] = true;
            }
            v
        };
        for &ji in &path_joints {
            if matches!(joints[ji].kind, Kind::Floating | Kind::Planar) {
                return Err(format!(
                    "joint {} on the path is {:?}",
                    joints[ji].name, joints[ji].kind
                ));
            }
        }
        // Coordinates.
        let movable = |j: &RawJoint| matches!(j.kind, Kind::Revolute | Kind::Prismatic);
        let mut coord_of: HashMap<usize, usize> = HashMap::new();
        let mut coords = Vec::new();
        for &ji in &path_joints {
            let j = &joints[ji];
            if movable(j) && !locked.contains_key(j.name.as_str()) && j.mimic.is_none() {
                coord_of.insert(ji, coords.len());
                coords.push(j.name.clone());
            }
        }
        let motion_of = |ji: usize| -> Motion {
            let j = &joints[ji];
            if !movable(j) {
                return Motion::Held(0.0);
            }
            if let Some(&i) = coord_of.get(&ji) {
                return Motion::Coord(i);
            }
            if let Some(&v) = locked.get(j.name.as_str()) {
                return Motion::Held(v);
            }
            if let Some((leader, k, c)) = &j.mimic {
                let li = joint_index[leader.as_str()];
                return match coord_of.get(&li) {
                    Some(&coord) if on_path[ji] => Motion::Mimic {
                        coord,
                        k: *k,
                        c: *c,
                    },
                    Some(_) => Motion::Held(0.0),
                    None => {
                        Motion::Held(k * locked.get(leader.as_str()).copied().unwrap_or(0.0) + c)
                    }
                };
            }
            Motion::Held(0.0)
        };
        let (nodes, node_of_link) = subtree(&links, &joints, &child_joints, root, motion_of)?;
        let path = path_joints
            .iter()
            .map(|&ji| node_of_link[&joints[ji].child])
            .collect();
        Ok(UrdfRef {
            nodes,
            path,
            coords,
            gravity,
        })
    }

    /// Number of coordinates.
    pub fn n(&self) -> usize {
        self.coords.len()
    }

    /// The coordinates' joint names, root to tip.
    pub fn coordinate_joints(&self) -> Vec<String> {
        self.coords.clone()
    }

    /// (q, q̇, q̈) of a node's joint.
    fn joint_state(&self, k: usize, q: &[f64], qd: &[f64], qdd: &[f64]) -> (f64, f64, f64) {
        match self.nodes[k].motion {
            Motion::Coord(i) => (q[i], qd[i], qdd[i]),
            Motion::Mimic { coord, k, c } => (k * q[coord] + c, k * qd[coord], k * qdd[coord]),
            Motion::Held(v) => (v, 0.0, 0.0),
        }
    }

    /// Parent link ← node k's link at joint position qj.
    fn joint_tf(&self, k: usize, qj: f64) -> (M, V) {
        let nd = &self.nodes[k];
        match nd.kind {
            Kind::Revolute => (mm(&nd.rot, &axis_angle(nd.axis, qj)), nd.pos),
            Kind::Prismatic => (nd.rot, add(nd.pos, mv(&nd.rot, scale(nd.axis, qj)))),
            Kind::Fixed | Kind::Floating | Kind::Planar => (nd.rot, nd.pos),
        }
    }

    fn check_len(&self, v: &[f64], what: &str) {
        assert_eq!(
            v.len(),
            self.n(),
            "UrdfRef: {what} has length {}, not {}",
            v.len(),
            self.n()
        );
    }

    /// Tree RNEA in link frames; `grav` switches the base acceleration −g on.
    fn rnea_impl(&self, q: &[f64], qd: &[f64], qdd: &[f64], grav: bool) -> Vec<f64> {
        let a0 = if grav {
            scale(self.gravity, -1.0)
        } else {
            [0.0; 3]
        };
        self.rnea_from(q, qd, qdd, ([0.0; 3], [0.0; 3], a0)).0
    }

    /// The free-flyer's inverse dynamics in Pinocchio's conventions: q = [x, y, z, qx, qy,
    /// qz, qw, coordinates], v = [base linear velocity, angular velocity (base frame), rates],
    /// a likewise; returns [the wrench on the root link (force, moment about its origin, its
    /// frame), joint torques]. The quaternion is read as an angle and an axis.
    pub fn rnea_floating(&self, q: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
        // The rotation of angle 2 atan2(|u|, w) about u/|u| (Rodrigues), u = (qx, qy, qz).
        let u = [q[3], q[4], q[5]];
        let s = dot(u, u).sqrt();
        let r = if s == 0.0 {
            I3
        } else {
            axis_angle(scale(u, 1.0 / s), 2.0 * s.atan2(q[6]))
        };
        let gb = mv(&tr(&r), self.gravity);
        let (lin, ang) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
        // The classical acceleration of the base origin, minus gravity, in the base frame.
        let acc = sub(
            add([a[0], a[1], a[2]], cross(ang, lin)),
            [gb[0], gb[1], gb[2]],
        );
        let (tau, f0, n0) =
            self.rnea_from(&q[7..], &v[6..], &a[6..], (ang, [a[3], a[4], a[5]], acc));
        f0.into_iter().chain(n0).chain(tau).collect()
    }

    /// The tree's Newton–Euler from the root moving with (ω, ω̇, p̈ − g) in its frame: the
    /// joint torques and the root's total wrench (force, moment about its origin).
    fn rnea_from(&self, q: &[f64], qd: &[f64], qdd: &[f64], root: (V, V, V)) -> (Vec<f64>, V, V) {
        self.check_len(q, "q");
        self.check_len(qd, "q̇");
        self.check_len(qdd, "q̈");
        let nn = self.nodes.len();
        let mut tf = vec![(I3, [0.0; 3]); nn];
        // Angular velocity and acceleration, acceleration of the origin, in link frames.
        let mut w = vec![[0.0; 3]; nn];
        let mut wd = vec![[0.0; 3]; nn];
        let mut a = vec![[0.0; 3]; nn];
        (w[0], wd[0], a[0]) = root;
        // Force and moment (about the link origin) that the parent exerts on the link.
        let mut f = vec![[0.0; 3]; nn];
        let mut n = vec![[0.0; 3]; nn];
        for k in 0..nn {
            let nd = &self.nodes[k];
            if let Some(p) = nd.parent {
                let (qj, qdj, qddj) = self.joint_state(k, q, qd, qdd);
                let (r, pv) = self.joint_tf(k, qj);
                let rt = tr(&r);
                let z = nd.axis;
                let w_in = mv(&rt, w[p]);
                let wd_in = mv(&rt, wd[p]);
                let a_in = mv(
                    &rt,
                    add(add(a[p], cross(wd[p], pv)), cross(w[p], cross(w[p], pv))),
                );
                match nd.kind {
                    Kind::Revolute => {
                        w[k] = add(w_in, scale(z, qdj));
                        wd[k] = add(add(wd_in, scale(z, qddj)), scale(cross(w_in, z), qdj));
                        a[k] = a_in;
                    }
                    Kind::Prismatic => {
                        w[k] = w_in;
                        wd[k] = wd_in;
                        a[k] = add(add(a_in, scale(z, qddj)), scale(cross(w_in, z), 2.0 * qdj));
                    }
                    _ => {
                        w[k] = w_in;
                        wd[k] = wd_in;
                        a[k] = a_in;
                    }
                }
                tf[k] = (r, pv);
            }
            // Newton–Euler of the body alone.
            let c = nd.com;
            let ac = add(add(a[k], cross(wd[k], c)), cross(w[k], cross(w[k], c)));
            let fk = scale(ac, nd.m);
            let iw = mv(&nd.inertia, w[k]);
            let nc = add(mv(&nd.inertia, wd[k]), cross(w[k], iw));
            f[k] = fk;
            n[k] = add(nc, cross(c, fk));
        }
        let mut tau = vec![0.0; self.n()];
        for k in (1..nn).rev() {
            let nd = &self.nodes[k];
            let tj = match nd.kind {
                Kind::Revolute => dot(nd.axis, n[k]),
                Kind::Prismatic => dot(nd.axis, f[k]),
                _ => 0.0,
            };
            match nd.motion {
                Motion::Coord(i) => tau[i] += tj,
                Motion::Mimic { coord, k: mult, .. } => tau[coord] += mult * tj,
                Motion::Held(_) => {}
            }
            let p = nd.parent.expect("non-root node");
            let (r, pv) = tf[k];
            let fp = mv(&r, f[k]);
            f[p] = add(f[p], fp);
            n[p] = add(n[p], add(mv(&r, n[k]), cross(pv, fp)));
        }
        (tau, f[0], n[0])
    }

    /// Inverse dynamics τ(q, q̇, q̈) = B q̈ + C q̇ + g of the rigid bodies (no friction, no
    /// rotors): a tree RNEA over every link below the root, held joints at rest, gravity as the
    /// root's acceleration −g; a mimic follower's joint force times k is added to its leader's.
    pub fn rnea(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        self.rnea_impl(q, qd, qdd, true)
    }

    /// The inertia matrix B(q): column i is τ with g = 0, q̇ = 0, q̈ = e_i.
    pub fn inertia(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let zero = vec![0.0; n];
        let mut b = vec![vec![0.0; n]; n];
        for i in 0..n {
            let mut e = zero.clone();
            e[i] = 1.0;
            let col = self.rnea_impl(q, &zero, &e, false);
            for r in 0..n {
                b[r][i] = col[r];
            }
        }
        b
    }

    /// The gravity torque g(q) = τ(q, 0, 0).
    pub fn gravity_torque(&self, q: &[f64]) -> Vec<f64> {
        let zero = vec![0.0; self.n()];
        self.rnea_impl(q, &zero, &zero, true)
    }

    /// Root link ← link frame of each path node, in path order.
    fn path_frames(&self, q: &[f64]) -> Vec<(M, V)> {
        self.check_len(q, "q");
        let zero = vec![0.0; self.n()];
        let (mut r0, mut p0) = (I3, [0.0; 3]);
        let mut out = Vec::with_capacity(self.path.len());
        for &k in &self.path {
            let (qj, _, _) = self.joint_state(k, q, &zero, &zero);
            let (r, p) = self.joint_tf(k, qj);
            p0 = add(p0, mv(&r0, p));
            r0 = mm(&r0, &r);
            out.push((r0, p0));
        }
        out
    }

    /// The pose root link frame ← tip link frame (4×4 homogeneous).
    pub fn pose(&self, q: &[f64]) -> [[f64; 4]; 4] {
        let (r, p) = self
            .path_frames(q)
            .last()
            .copied()
            .unwrap_or((I3, [0.0; 3]));
        let mut t = [[0.0; 4]; 4];
        for i in 0..3 {
            t[i][..3].copy_from_slice(&r[i]);
            t[i][3] = p[i];
        }
        t[3][3] = 1.0;
        t
    }

    /// The 6×n geometric Jacobian in the root frame: rows v (of the tip link's origin) then ω;
    /// a mimic follower's column, times its multiplier, is added to its leader's.
    pub fn jacobian(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let frames = self.path_frames(q);
        let pe = frames.last().map(|f| f.1).unwrap_or([0.0; 3]);
        let mut j = vec![vec![0.0; self.n()]; 6];
        for (&k, &(r, o)) in self.path.iter().zip(&frames) {
            let nd = &self.nodes[k];
            let (col, mult) = match nd.motion {
                Motion::Coord(i) => (i, 1.0),
                Motion::Mimic { coord, k, .. } => (coord, k),
                Motion::Held(_) => continue,
            };
            let z = mv(&r, nd.axis);
            let (v, w) = match nd.kind {
                Kind::Revolute => (cross(z, sub(pe, o)), z),
                Kind::Prismatic => (z, [0.0; 3]),
                _ => continue,
            };
            for i in 0..3 {
                j[i][col] += mult * v[i];
                j[i + 3][col] += mult * w[i];
            }
        }
        j
    }

    /// Kinetic and potential energy (T, U) of the whole subtree, from world-frame (root frame)
    /// velocities: an independent path to B (T = ½ q̇ᵀ B q̇) and g (g = ∂U/∂q).
    #[cfg(test)]
    fn energies(&self, q: &[f64], qd: &[f64]) -> (f64, f64) {
        let nn = self.nodes.len();
        let zero = vec![0.0; self.n()];
        let mut fr = vec![(I3, [0.0; 3]); nn];
        let mut w = vec![[0.0; 3]; nn];
        let mut v = vec![[0.0; 3]; nn]; // velocity of the link origin
        let (mut t, mut u) = (0.0, 0.0);
        for k in 0..nn {
            let nd = &self.nodes[k];
            if let Some(p) = nd.parent {
                let (qj, qdj, _) = self.joint_state(k, q, qd, &zero);
                let (r, pv) = self.joint_tf(k, qj);
                let (rp, op) = fr[p];
                let o = add(op, mv(&rp, pv));
                let rk = mm(&rp, &r);
                let z = mv(&rk, nd.axis);
                let mut vk = add(v[p], cross(w[p], sub(o, op)));
                let mut wk = w[p];
                match nd.kind {
                    Kind::Revolute => wk = add(wk, scale(z, qdj)),
                    Kind::Prismatic => vk = add(vk, scale(z, qdj)),
                    _ => {}
                }
                fr[k] = (rk, o);
                w[k] = wk;
                v[k] = vk;
            }
            let (rk, o) = fr[k];
            let rc = mv(&rk, nd.com);
            let vc = add(v[k], cross(w[k], rc));
            let iw = mm(&mm(&rk, &nd.inertia), &tr(&rk));
            t += 0.5 * nd.m * dot(vc, vc) + 0.5 * dot(w[k], mv(&iw, w[k]));
            u -= nd.m * dot(self.gravity, add(o, rc));
        }
        (t, u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A link: name and optional (mass, com xyz, inertial rpy, [ixx ixy ixz iyy iyz izz]).
    struct L {
        name: &'static str,
        inertial: Option<(f64, V, V, [f64; 6])>,
    }

    /// A joint's fields.
    #[derive(Clone)]
    struct J {
        name: &'static str,
        ty: &'static str,
        parent: &'static str,
        child: &'static str,
        xyz: V,
        rpy: V,
        axis: Option<V>,
        mimic: Option<(&'static str, f64, f64)>,
    }

    fn j(
        name: &'static str,
        ty: &'static str,
        parent: &'static str,
        child: &'static str,
        xyz: V,
        rpy: V,
        axis: Option<V>,
    ) -> J {
        J {
            name,
            ty,
            parent,
            child,
            xyz,
            rpy,
            axis,
            mimic: None,
        }
    }

    /// The URDF text, with some elements the reader must ignore.
    fn urdf(links: &[L], joints: &[J]) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"t\" xmlns:xacro=\"http://ros.org/wiki/xacro\">\n");
        for l in links {
            s += &format!("  <link name=\"{}\">\n    <visual><origin xyz=\"9 9 9\"/><geometry><box size=\"1 1 1\"/></geometry></visual>\n", l.name);
            if let Some((m, c, r, i)) = l.inertial {
                s += &format!(
                    "    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n      <mass value=\"{m}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n",
                    c[0], c[1], c[2], r[0], r[1], r[2], i[0], i[1], i[2], i[3], i[4], i[5]
                );
            }
            s += "    <collision><origin xyz=\"5 5 5\"/></collision>\n  </link>\n";
        }
        for jt in joints {
            s += &format!(
                "  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n",
                jt.name, jt.ty, jt.parent, jt.child, jt.xyz[0], jt.xyz[1], jt.xyz[2], jt.rpy[0], jt.rpy[1], jt.rpy[2]
            );
            if let Some(a) = jt.axis {
                s += &format!("    <axis xyz=\"{} {} {}\"/>\n", a[0], a[1], a[2]);
            }
            if let Some((l, k, c)) = jt.mimic {
                s += &format!("    <mimic joint=\"{l}\" multiplier=\"{k}\" offset=\"{c}\"/>\n");
            }
            s += "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n    <dynamics damping=\"0.7\" friction=\"0.3\"/>\n  </joint>\n";
        }
        if let Some(jt) = joints.first() {
            s += &format!(
                "  <transmission name=\"tr\"><joint name=\"{}\"><hardwareInterface>x</hardwareInterface></joint></transmission>\n  <gazebo reference=\"{}\"><joint name=\"zz\" type=\"fixed\"/></gazebo>\n  <xacro:property name=\"p\" value=\"1\"/>\n",
                jt.name, jt.child
            );
        }
        s + "</robot>\n"
    }

    fn cholesky_ok(b: &[Vec<f64>]) -> Result<(), String> {
        let n = b.len();
        let mut l = vec![vec![0.0; n]; n];
        for i in 0..n {
            for k in 0..=i {
                let s: f64 = (0..k).map(|m| l[i][m] * l[k][m]).sum();
                if i == k {
                    let d = b[i][i] - s;
                    if d.is_nan() || d <= 0.0 {
                        return Err(format!("pivot {i} = {d}"));
                    }
                    l[i][i] = d.sqrt();
                } else {
                    l[i][k] = (b[i][k] - s) / l[k][k];
                }
            }
        }
        Ok(())
    }

    fn close(what: &str, a: f64, b: f64, scale: f64, tol: f64) {
        assert!(
            (a - b).abs() <= tol * scale.max(a.abs()).max(b.abs()),
            "{what}: {a} vs {b} (scale {scale})"
        );
    }

    fn close_vec(what: &str, a: &[f64], b: &[f64], tol: f64) {
        assert_eq!(a.len(), b.len(), "{what}: lengths");
        let s = b.iter().chain(a).fold(1e-9, |m: f64, x| m.max(x.abs()));
        for i in 0..a.len() {
            close(&format!("{what}[{i}]"), a[i], b[i], s, tol);
        }
    }

    fn close_mat(what: &str, a: &[Vec<f64>], b: &[Vec<f64>], tol: f64) {
        assert_eq!(a.len(), b.len(), "{what}: rows");
        let flat = |m: &[Vec<f64>]| m.iter().flatten().copied().collect::<Vec<_>>();
        close_vec(what, &flat(a), &flat(b), tol);
    }

    /// τ, B, g, pose, J.
    type Everything = (
        Vec<f64>,
        Vec<Vec<f64>>,
        Vec<f64>,
        Vec<Vec<f64>>,
        Vec<Vec<f64>>,
    );

    /// Joint name → value.
    type Locks = Vec<(&'static str, f64)>;

    /// Everything the API gives at one state.
    fn all(r: &UrdfRef, q: &[f64], qd: &[f64], qdd: &[f64]) -> Everything {
        let pose = r.pose(q).iter().map(|row| row.to_vec()).collect();
        (
            r.rnea(q, qd, qdd),
            r.inertia(q),
            r.gravity_torque(q),
            pose,
            r.jacobian(q),
        )
    }

    fn assert_same(what: &str, a: &UrdfRef, b: &UrdfRef, q: &[f64], qd: &[f64], qdd: &[f64]) {
        assert_eq!(
            a.coordinate_joints(),
            b.coordinate_joints(),
            "{what}: coordinates"
        );
        let (x, y) = (all(a, q, qd, qdd), all(b, q, qd, qdd));
        close_vec(&format!("{what}: τ"), &x.0, &y.0, 1e-12);
        close_mat(&format!("{what}: B"), &x.1, &y.1, 1e-12);
        close_vec(&format!("{what}: g"), &x.2, &y.2, 1e-12);
        close_mat(&format!("{what}: pose"), &x.3, &y.3, 1e-12);
        close_mat(&format!("{what}: J"), &x.4, &y.4, 1e-12);
    }

    /// Deterministic pseudo-random numbers in (−1, 1).
    fn vals(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    const PLANAR: (f64, f64, f64, f64, f64, f64, f64, f64, f64) =
        // m1, m2, a1, a2, l1, l2, I1, I2, g
        (2.3, 1.7, 0.9, 0.7, 0.4, 0.3, 0.11, 0.07, 9.81);

    fn planar() -> String {
        let (m1, m2, a1, a2, l1, l2, i1, i2, _) = PLANAR;
        let links = [
            L {
                name: "world",
                inertial: Some((
                    5.0,
                    [0.1, 0.2, 0.3],
                    [0.0; 3],
                    [1.0, 0.0, 0.0, 1.0, 0.0, 1.0],
                )),
            },
            // Rotated inertial frames about z with ixx ≠ iyy: only izz matters in the plane.
            L {
                name: "l1",
                inertial: Some((
                    m1,
                    [l1, 0.0, 0.0],
                    [0.0, 0.0, 0.3],
                    [0.05, 0.0, 0.0, 0.02, 0.0, i1],
                )),
            },
            L {
                name: "l2",
                inertial: Some((
                    m2,
                    [l2, 0.0, 0.0],
                    [0.0, 0.0, -1.1],
                    [0.03, 0.0, 0.0, 0.01, 0.0, i2],
                )),
            },
            L {
                name: "tool",
                inertial: None,
            },
        ];
        let joints = [
            j(
                "j1",
                "revolute",
                "world",
                "l1",
                [0.0; 3],
                [0.0; 3],
                Some([0.0, 0.0, 1.0]),
            ),
            j(
                "j2",
                "continuous",
                "l1",
                "l2",
                [a1, 0.0, 0.0],
                [0.0; 3],
                Some([0.0, 0.0, 2.0]),
            ),
            j(
                "tool_joint",
                "fixed",
                "l2",
                "tool",
                [a2, 0.0, 0.0],
                [0.0; 3],
                None,
            ),
        ];
        urdf(&links, &joints)
    }

    #[test]
    fn planar_two_link_matches_the_closed_form() {
        let (m1, m2, a1, a2, l1, l2, i1, i2, g) = PLANAR;
        let text = planar();
        let r = UrdfRef::new(&text, None, "tool", &[], [0.0, -g, 0.0]).unwrap();
        assert_eq!(r.n(), 2);
        assert_eq!(r.coordinate_joints(), ["j1", "j2"]);
        let r2 = UrdfRef::new(&text, Some("world"), "tool", &[], [0.0, -g, 0.0]).unwrap();
        for s in 0..5 {
            let v = vals(6, s);
            let (q, qd, qdd) = (&v[0..2], &v[2..4], &v[4..6]);
            let (c1, s1, c2, s2) = (q[0].cos(), q[0].sin(), q[1].cos(), q[1].sin());
            let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
            let b11 = i1 + i2 + m1 * l1 * l1 + m2 * (a1 * a1 + l2 * l2 + 2.0 * a1 * l2 * c2);
            let b12 = i2 + m2 * (l2 * l2 + a1 * l2 * c2);
            let b22 = i2 + m2 * l2 * l2;
            let b = vec![vec![b11, b12], vec![b12, b22]];
            let gv = vec![
                (m1 * l1 + m2 * a1) * g * c1 + m2 * l2 * g * c12,
                m2 * l2 * g * c12,
            ];
            let h = -m2 * a1 * l2 * s2;
            let tau = vec![
                b11 * qdd[0] + b12 * qdd[1] + h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + gv[0],
                b12 * qdd[0] + b22 * qdd[1] - h * qd[0] * qd[0] + gv[1],
            ];
            close_mat("B", &r.inertia(q), &b, 1e-13);
            close_vec("g", &r.gravity_torque(q), &gv, 1e-13);
            close_vec("τ", &r.rnea(q, qd, qdd), &tau, 1e-13);
            let pose = r.pose(q);
            let want = [
                [c12, -s12, 0.0, a1 * c1 + a2 * c12],
                [s12, c12, 0.0, a1 * s1 + a2 * s12],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ];
            for i in 0..4 {
                close_vec("pose", &pose[i], &want[i], 1e-14);
            }
            let jw = vec![
                vec![-a1 * s1 - a2 * s12, -a2 * s12],
                vec![a1 * c1 + a2 * c12, a2 * c12],
                vec![0.0, 0.0],
                vec![0.0, 0.0],
                vec![0.0, 0.0],
                vec![1.0, 1.0],
            ];
            close_mat("J", &r.jacobian(q), &jw, 1e-14);
            assert_same("root given", &r, &r2, q, qd, qdd);
        }
        // Tip l1: one coordinate, j2 and l2 beyond the tip are carried at j2 = 0 (locked).
        let r1 = UrdfRef::new(&text, None, "l1", &[], [0.0, -g, 0.0]).unwrap();
        assert_eq!(r1.coordinate_joints(), ["j1"]);
        let q = [0.4];
        let b11 = i1 + i2 + m1 * l1 * l1 + m2 * (a1 + l2) * (a1 + l2);
        close_mat("B beyond the tip", &r1.inertia(&q), &[vec![b11]], 1e-13);
        // Root l1: only j2 moves; l1 and world do not contribute.
        let rr = UrdfRef::new(&text, Some("l1"), "tool", &[], [0.0, -g, 0.0]).unwrap();
        assert_eq!(rr.coordinate_joints(), ["j2"]);
        close_mat(
            "B from l1",
            &rr.inertia(&[0.3]),
            &[vec![i2 + m2 * l2 * l2]],
            1e-13,
        );
        close_vec(
            "g from l1",
            &rr.gravity_torque(&[0.3]),
            &[m2 * l2 * g * 0.3f64.cos()],
            1e-13,
        );
        // Root = tip: no coordinates, identity pose.
        let rt = UrdfRef::new(&text, Some("l2"), "l2", &[], [0.0, -g, 0.0]).unwrap();
        assert_eq!(rt.n(), 0);
        assert_eq!(rt.pose(&[])[0], [1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn errors() {
        let text = planar();
        let g = [0.0, 0.0, -9.81];
        let err = |root: Option<&str>, tip: &str, locks: &[(&str, f64)]| {
            UrdfRef::new(&text, root, tip, locks, g).unwrap_err()
        };
        assert!(err(None, "nope", &[]).contains("unknown tip"));
        assert!(err(Some("nope"), "tool", &[]).contains("unknown root"));
        assert!(err(None, "tool", &[("jx", 0.0)]).contains("unknown joint"));
        assert!(err(Some("l2"), "l1", &[]).contains("not an ancestor"));
        assert!(err(Some("tool"), "world", &[]).contains("not an ancestor"));
        for ty in ["floating", "planar"] {
            let t = text.replace(
                "name=\"j2\" type=\"continuous\"",
                &format!("name=\"j2\" type=\"{ty}\""),
            );
            let e = UrdfRef::new(&t, None, "tool", &[], g).unwrap_err();
            assert!(e.contains("on the path"), "{e}");
            // Off the path it is held at identity: the same as a fixed joint.
            let a = UrdfRef::new(&t, None, "l1", &[], g).unwrap();
            let f = text.replace(
                "name=\"j2\" type=\"continuous\"",
                "name=\"j2\" type=\"fixed\"",
            );
            let b = UrdfRef::new(&f, None, "l1", &[], g).unwrap();
            assert_same(ty, &a, &b, &[0.3], &[0.2], &[-0.5]);
        }
        let t = text.replace("<axis xyz=\"0 0 2\"/>", "<mimic joint=\"ghost\"/>");
        assert!(UrdfRef::new(&t, None, "tool", &[], g)
            .unwrap_err()
            .contains("unknown joint ghost"));
    }

    /// A branching 3D tree: base → a → b → c → d → e (tip) with a side branch off a and a link
    /// beyond the tip; generic origins, unnormalised axes, one prismatic joint, a massless link.
    fn tree_links() -> Vec<L> {
        let ine = |m: f64, c: V, r: V, i: [f64; 6]| Some((m, c, r, i));
        vec![
            L {
                name: "base",
                inertial: ine(
                    3.0,
                    [0.1, 0.0, 0.05],
                    [0.0; 3],
                    [0.2, 0.0, 0.0, 0.2, 0.0, 0.2],
                ),
            },
            L {
                name: "a",
                inertial: ine(
                    1.3,
                    [0.02, -0.03, 0.15],
                    [0.2, -0.4, 0.9],
                    [0.031, 0.002, -0.001, 0.027, 0.003, 0.012],
                ),
            },
            L {
                name: "b",
                inertial: None,
            },
            L {
                name: "c",
                inertial: ine(
                    0.9,
                    [0.12, 0.01, -0.02],
                    [1.0, 0.3, -0.2],
                    [0.011, -0.001, 0.0005, 0.014, 0.001, 0.009],
                ),
            },
            L {
                name: "d",
                inertial: ine(
                    0.6,
                    [0.0, 0.08, 0.03],
                    [-0.5, 0.1, 2.0],
                    [0.005, 0.0002, 0.0001, 0.006, -0.0003, 0.004],
                ),
            },
            L {
                name: "e",
                inertial: ine(
                    0.25,
                    [0.01, 0.02, 0.04],
                    [0.0; 3],
                    [0.001, 0.0, 0.0, 0.0012, 0.0, 0.0009],
                ),
            },
            L {
                name: "f",
                inertial: ine(
                    0.4,
                    [0.05, 0.0, 0.0],
                    [0.3, 0.0, 0.0],
                    [0.002, 0.0, 0.0, 0.003, 0.0, 0.0025],
                ),
            },
            L {
                name: "s1",
                inertial: ine(
                    0.7,
                    [0.0, 0.1, 0.0],
                    [0.0, 0.7, 0.0],
                    [0.004, 0.0, 0.0, 0.005, 0.0, 0.006],
                ),
            },
            L {
                name: "s2",
                inertial: ine(
                    0.35,
                    [0.06, 0.0, 0.02],
                    [0.0; 3],
                    [0.002, 0.0001, 0.0, 0.002, 0.0, 0.001],
                ),
            },
        ]
    }

    fn tree_joints() -> Vec<J> {
        vec![
            j(
                "j1",
                "revolute",
                "base",
                "a",
                [0.05, -0.02, 0.3],
                [0.1, -0.2, 0.3],
                Some([0.3, 0.2, 1.0]),
            ),
            j(
                "j2",
                "prismatic",
                "a",
                "b",
                [0.0, 0.1, 0.25],
                [-0.4, 0.25, 1.2],
                Some([1.0, 0.5, 0.2]),
            ),
            j(
                "j3",
                "continuous",
                "b",
                "c",
                [0.2, 0.0, -0.05],
                [std::f64::consts::FRAC_PI_2, 0.0, 0.4],
                Some([0.0, 1.0, 0.3]),
            ),
            j(
                "j4",
                "revolute",
                "c",
                "d",
                [0.3, 0.05, 0.0],
                [0.0, 0.6, -0.7],
                None,
            ),
            j(
                "j5",
                "fixed",
                "d",
                "e",
                [0.0, 0.0, 0.12],
                [0.2, 0.3, -0.1],
                None,
            ),
            j(
                "jx",
                "revolute",
                "e",
                "f",
                [0.05, 0.0, 0.0],
                [0.0, 0.2, 0.0],
                Some([0.0, 1.0, 1.0]),
            ),
            j(
                "jb",
                "revolute",
                "a",
                "s1",
                [-0.1, 0.05, 0.2],
                [0.3, 0.0, -0.6],
                Some([1.0, 1.0, 0.0]),
            ),
            j(
                "jb2",
                "prismatic",
                "s1",
                "s2",
                [0.0, 0.2, 0.0],
                [0.0, 0.0, 0.5],
                Some([0.0, 0.0, 1.0]),
            ),
        ]
    }

    const G: [f64; 3] = [0.3, -1.2, -9.7];

    fn set(joints: &mut [J], name: &str, f: impl Fn(&mut J)) {
        f(joints.iter_mut().find(|j| j.name == name).expect("joint"));
    }

    /// roll, pitch, yaw of R = Rz(y) Ry(p) Rx(r).
    fn rpy_of(r: &M) -> V {
        [
            r[2][1].atan2(r[2][2]),
            (-r[2][0]).atan2(r[2][1].hypot(r[2][2])),
            r[1][0].atan2(r[0][0]),
        ]
    }

    /// The same joint made fixed at position v.
    fn freeze(jt: &mut J, v: f64) {
        let axis = jt.axis.unwrap_or([1.0, 0.0, 0.0]);
        let u = scale(axis, 1.0 / dot(axis, axis).sqrt());
        let r0 = rpy_matrix(jt.rpy[0], jt.rpy[1], jt.rpy[2]);
        match jt.ty {
            "prismatic" => jt.xyz = add(jt.xyz, mv(&r0, scale(u, v))),
            _ => jt.rpy = rpy_of(&mm(&r0, &axis_angle(u, v))),
        }
        jt.ty = "fixed";
        jt.mimic = None;
    }

    #[test]
    fn rpy_and_inertial_frames() {
        let (r, p, y) = (0.3, -1.1, 2.5);
        let m = rpy_matrix(r, p, y);
        close_vec("rpy round trip", &rpy_of(&m), &[r, p, y], 1e-14);
        // Rz(y) Ry(p) Rx(r) from the elementary rotations.
        let rx = [
            [1.0, 0.0, 0.0],
            [0.0, r.cos(), -r.sin()],
            [0.0, r.sin(), r.cos()],
        ];
        let ry = [
            [p.cos(), 0.0, p.sin()],
            [0.0, 1.0, 0.0],
            [-p.sin(), 0.0, p.cos()],
        ];
        let rz = [
            [y.cos(), -y.sin(), 0.0],
            [y.sin(), y.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ];
        let want = mm(&rz, &mm(&ry, &rx));
        for i in 0..3 {
            close_vec("Rz Ry Rx", &m[i], &want[i], 1e-15);
        }
        // An inertial frame with rpy equals its tensor rotated into link axes, written out.
        let mut links = tree_links();
        let (mass, com, rpy, t) = links[3].inertial.expect("c has an inertial");
        let ic = [[t[0], t[1], t[2]], [t[1], t[3], t[4]], [t[2], t[4], t[5]]];
        let ri = mm(
            &[
                [rpy[2].cos(), -rpy[2].sin(), 0.0],
                [rpy[2].sin(), rpy[2].cos(), 0.0],
                [0.0, 0.0, 1.0],
            ],
            &mm(
                &[
                    [rpy[1].cos(), 0.0, rpy[1].sin()],
                    [0.0, 1.0, 0.0],
                    [-rpy[1].sin(), 0.0, rpy[1].cos()],
                ],
                &[
                    [1.0, 0.0, 0.0],
                    [0.0, rpy[0].cos(), -rpy[0].sin()],
                    [0.0, rpy[0].sin(), rpy[0].cos()],
                ],
            ),
        );
        let il = mm(&mm(&ri, &ic), &tr(&ri));
        let a = UrdfRef::new(&urdf(&links, &tree_joints()), None, "e", &[], G).unwrap();
        links[3].inertial = Some((
            mass,
            com,
            [0.0; 3],
            [il[0][0], il[0][1], il[0][2], il[1][1], il[1][2], il[2][2]],
        ));
        let b = UrdfRef::new(&urdf(&links, &tree_joints()), None, "e", &[], G).unwrap();
        let v = vals(12, 5);
        assert_same("inertial rpy", &a, &b, &v[..4], &v[4..8], &v[8..]);
    }

    #[test]
    fn locked_joints_equal_fixed_joints() {
        let text = urdf(&tree_links(), &tree_joints());
        let free = UrdfRef::new(&text, None, "e", &[], G).unwrap();
        assert_eq!(free.coordinate_joints(), ["j1", "j2", "j3", "j4"]);
        // (lock list, expected coordinates)
        let cases: Vec<(Locks, Vec<&str>)> = vec![
            (vec![("j3", 0.77)], vec!["j1", "j2", "j4"]),
            (vec![("j2", -0.13)], vec!["j1", "j3", "j4"]),
            (vec![("j1", 1.9), ("j4", -2.2)], vec!["j2", "j3"]),
            (
                vec![("jb", 0.9), ("jb2", 0.21), ("jx", -0.6)],
                vec!["j1", "j2", "j3", "j4"],
            ),
            (
                vec![("j3", 0.4), ("jb", -1.3), ("j5", 5.0)],
                vec!["j1", "j2", "j4"],
            ),
        ];
        for (locks, coords) in &cases {
            let r = UrdfRef::new(&text, None, "e", locks, G).unwrap();
            assert_eq!(r.coordinate_joints(), *coords, "{locks:?}");
            let mut joints = tree_joints();
            for &(name, v) in locks {
                set(&mut joints, name, |jt| {
                    if jt.ty != "fixed" {
                        freeze(jt, v)
                    }
                });
            }
            // Off-path movable joints not in the list are held at 0: the same as fixed at 0.
            for name in ["jb", "jb2", "jx"] {
                set(&mut joints, name, |jt| {
                    if jt.ty != "fixed" {
                        freeze(jt, 0.0)
                    }
                });
            }
            let fixed = UrdfRef::new(&urdf(&tree_links(), &joints), None, "e", &[], G).unwrap();
            for s in 0..4 {
                let v = vals(3 * coords.len(), 10 + s);
                let n = coords.len();
                assert_same(
                    &format!("{locks:?}"),
                    &r,
                    &fixed,
                    &v[..n],
                    &v[n..2 * n],
                    &v[2 * n..],
                );
            }
        }
        // An off-path lock does change τ (the side branch is carried).
        let (q, qd, qdd) = (
            [0.1, 0.05, -0.3, 0.7],
            [0.4, -0.2, 0.3, 0.1],
            [0.0, 0.5, -0.2, 0.3],
        );
        let side = UrdfRef::new(&text, None, "e", &[("jb", 0.9)], G).unwrap();
        let d = side.rnea(&q, &qd, &qdd)[0] - free.rnea(&q, &qd, &qdd)[0];
        assert!(d.abs() > 1e-3, "{d}");
        // From root a, the joints above a and the base do not count; jb stays off the path.
        let ra = UrdfRef::new(&text, Some("a"), "e", &[("jb", 0.9)], G).unwrap();
        assert_eq!(ra.coordinate_joints(), ["j2", "j3", "j4"]);
    }

    /// B SPD and symmetric, T = ½ q̇ᵀ B q̇ from independent world-frame velocities, and
    /// Lagrange's equations τ = B q̈ + Ḃ q̇ − ∂T/∂q + ∂U/∂q by central differences.
    fn check_energy(what: &str, r: &UrdfRef, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = r.n();
        let b = r.inertia(q);
        let bs = b.iter().flatten().fold(1e-12, |m: f64, x| m.max(x.abs()));
        for i in 0..n {
            for k in 0..n {
                close(
                    &format!("{what}: B symmetric [{i}][{k}]"),
                    b[i][k],
                    b[k][i],
                    bs,
                    1e-12,
                );
            }
        }
        if let Err(e) = cholesky_ok(&b) {
            panic!("{what}: B is not positive definite: {e}\nB = {b:?}");
        }
        let quad = |b: &[Vec<f64>], x: &[f64]| -> f64 {
            (0..n)
                .map(|i| (0..n).map(|k| x[i] * b[i][k] * x[k]).sum::<f64>())
                .sum()
        };
        let (t, _) = r.energies(q, qd);
        close(&format!("{what}: T"), t, 0.5 * quad(&b, qd), 1e-12, 1e-10);
        let h = 1e-6;
        let shifted = |i: usize, d: f64| -> Vec<f64> {
            let mut x = q.to_vec();
            x[i] += d;
            x
        };
        let along = |d: f64| -> Vec<f64> { q.iter().zip(qd).map(|(a, b)| a + d * b).collect() };
        let (bp, bm) = (r.inertia(&along(h)), r.inertia(&along(-h)));
        let mut lag = vec![0.0; n];
        for i in 0..n {
            let (tp, up) = r.energies(&shifted(i, h), qd);
            let (tm, um) = r.energies(&shifted(i, -h), qd);
            let bdot_qd: f64 = (0..n)
                .map(|k| (bp[i][k] - bm[i][k]) / (2.0 * h) * qd[k])
                .sum();
            let bqdd: f64 = (0..n).map(|k| b[i][k] * qdd[k]).sum();
            lag[i] = bqdd + bdot_qd - (tp - tm) / (2.0 * h) + (up - um) / (2.0 * h);
        }
        close_vec(
            &format!("{what}: Lagrange"),
            &r.rnea(q, qd, qdd),
            &lag,
            1e-6,
        );
        // g = ∂U/∂q alone.
        let grad_u: Vec<f64> = (0..n)
            .map(|i| {
                (r.energies(&shifted(i, h), qd).1 - r.energies(&shifted(i, -h), qd).1) / (2.0 * h)
            })
            .collect();
        close_vec(
            &format!("{what}: g = ∂U/∂q"),
            &r.gravity_torque(q),
            &grad_u,
            1e-6,
        );
    }

    #[test]
    fn mimic_followers_are_projections() {
        let links = tree_links();
        let lock_side = [("jb", 0.0), ("jb2", 0.0), ("jx", 0.0)];
        for (k, c) in [(-1.0, 0.0), (-1.0, 0.15), (0.7, -0.3)] {
            let mut joints = tree_joints();
            set(&mut joints, "j4", |jt| jt.mimic = Some(("j1", k, c)));
            let text = urdf(&links, &joints);
            let red = UrdfRef::new(&text, None, "e", &[], G).unwrap();
            assert_eq!(red.coordinate_joints(), ["j1", "j2", "j3"]);
            let full =
                UrdfRef::new(&urdf(&links, &tree_joints()), None, "e", &lock_side, G).unwrap();
            assert_eq!(full.coordinate_joints(), ["j1", "j2", "j3", "j4"]);
            // q_full = A q + (0, 0, 0, c).
            let a = [
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [k, 0.0, 0.0],
            ];
            let lift = |x: &[f64], off: f64| -> Vec<f64> {
                (0..4)
                    .map(|i| {
                        (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + if i == 3 { off } else { 0.0 }
                    })
                    .collect()
            };
            let project = |t: &[f64]| -> Vec<f64> {
                (0..3)
                    .map(|j| (0..4).map(|i| a[i][j] * t[i]).sum())
                    .collect()
            };
            for s in 0..4 {
                let v = vals(9, 30 + s);
                let (q, qd, qdd) = (&v[0..3], &v[3..6], &v[6..9]);
                let (fq, fqd, fqdd) = (lift(q, c), lift(qd, 0.0), lift(qdd, 0.0));
                let tf = full.rnea(&fq, &fqd, &fqdd);
                if k == -1.0 {
                    let tr_ = red.rnea(q, qd, qdd);
                    close("τ_L = τ_L − τ_F", tr_[0], tf[0] - tf[3], 1.0, 1e-12);
                }
                close_vec("τ", &red.rnea(q, qd, qdd), &project(&tf), 1e-12);
                close_vec(
                    "g",
                    &red.gravity_torque(q),
                    &project(&full.gravity_torque(&fq)),
                    1e-12,
                );
                let bf = full.inertia(&fq);
                let bred: Vec<Vec<f64>> = (0..3)
                    .map(|i| {
                        (0..3)
                            .map(|j| {
                                (0..4)
                                    .map(|r| {
                                        (0..4).map(|s| a[r][i] * bf[r][s] * a[s][j]).sum::<f64>()
                                    })
                                    .sum()
                            })
                            .collect()
                    })
                    .collect();
                close_mat("B = Aᵀ B A", &red.inertia(q), &bred, 1e-12);
                let jf = full.jacobian(&fq);
                let jred: Vec<Vec<f64>> = (0..6)
                    .map(|r| {
                        (0..3)
                            .map(|j| (0..4).map(|i| jf[r][i] * a[i][j]).sum())
                            .collect()
                    })
                    .collect();
                close_mat("J A", &red.jacobian(q), &jred, 1e-12);
                close_mat(
                    "pose",
                    &all(&red, q, qd, qdd).3,
                    &all(&full, &fq, &fqd, &fqdd).3,
                    1e-12,
                );
                check_energy("mimic", &red, q, qd, qdd);
            }
        }
        // Followers that are held: (mimic on joint, leader, locks, the equivalent explicit locks).
        let held: Vec<(&str, &str, Locks, Locks)> = vec![
            // Off the path, leader held by locks: k·0.9 + c.
            (
                "jb2",
                "jb",
                vec![("jb", 0.9)],
                vec![("jb", 0.9), ("jb2", -0.5 * 0.9 + 0.1)],
            ),
            // Off the path, leader held at its default 0: c.
            ("jb2", "jb", vec![], vec![("jb2", 0.1)]),
            // Off the path, leader a coordinate: 0.
            ("jb2", "j1", vec![], vec![("jb2", 0.0)]),
            // Off the path, named in locks.
            ("jb2", "j1", vec![("jb2", 0.33)], vec![("jb2", 0.33)]),
            // On the path, leader off the path (held): k·(−1.3) + c, and not a coordinate.
            (
                "j4",
                "jb",
                vec![("jb", -1.3)],
                vec![("jb", -1.3), ("j4", -0.5 * -1.3 + 0.1)],
            ),
            // On the path, leader locked on the path.
            (
                "j4",
                "j2",
                vec![("j2", 0.2)],
                vec![("j2", 0.2), ("j4", -0.5 * 0.2 + 0.1)],
            ),
            // On the path, the follower itself in locks.
            ("j4", "j1", vec![("j4", 0.8)], vec![("j4", 0.8)]),
            // Beyond the tip.
            (
                "jx",
                "j2",
                vec![("j2", 0.2)],
                vec![("j2", 0.2), ("jx", 0.0)],
            ),
            ("jx", "jb", vec![], vec![("jx", 0.1)]),
        ];
        for (follower, leader, locks, explicit) in &held {
            let mut joints = tree_joints();
            set(&mut joints, follower, |jt| {
                jt.mimic = Some((leader, -0.5, 0.1))
            });
            let a = UrdfRef::new(&urdf(&links, &joints), None, "e", locks, G).unwrap();
            let b = UrdfRef::new(&urdf(&links, &tree_joints()), None, "e", explicit, G).unwrap();
            let n = a.n();
            let v = vals(3 * n, 50);
            assert_same(
                &format!("{follower} mimics {leader}, {locks:?}"),
                &a,
                &b,
                &v[..n],
                &v[n..2 * n],
                &v[2 * n..],
            );
        }
    }

    #[test]
    fn tree_energy_and_lagrange() {
        let text = urdf(&tree_links(), &tree_joints());
        for (root, tip, locks) in [
            (None, "e", vec![]),
            (Some("a"), "f", vec![("jb", 0.4)]),
            (None, "s2", vec![("j1", 0.3)]),
        ] {
            let r = UrdfRef::new(&text, root, tip, &locks, G).unwrap();
            let n = r.n();
            for s in 0..3 {
                let v = vals(3 * n, 70 + s);
                check_energy(
                    &format!("{root:?} → {tip}"),
                    &r,
                    &v[..n],
                    &v[n..2 * n],
                    &v[2 * n..],
                );
            }
        }
    }

    /// The chains a user would pick in the published files (as in shared/urdf/try-all.sh).
    const CHAINS: &[(&str, &str, Option<&str>)] = &[
        ("pr2.urdf", "r_gripper_palm_link", None),
        ("pr2.urdf", "r_gripper_palm_link", Some("torso_lift_link")),
        ("pr2.urdf", "l_gripper_palm_link", Some("torso_lift_link")),
        (
            "pr2.urdf",
            "r_gripper_r_finger_tip_link",
            Some("torso_lift_link"),
        ),
        (
            "pr2.urdf",
            "r_gripper_l_finger_tip_link",
            Some("torso_lift_link"),
        ),
        ("tiago.urdf", "arm_tool_link", None),
        ("tiago.urdf", "arm_tool_link", Some("torso_lift_link")),
        ("romeo_small.urdf", "l_wrist", None),
        ("romeo_small.urdf", "r_sole", None),
        ("icub_reduced.urdf", "l_hand", Some("chest")),
        ("icub_reduced.urdf", "r_sole", None),
        ("allegro_right_hand.urdf", "link_3.0_tip", None),
        ("allegro_right_hand.urdf", "link_15.0_tip", None),
        ("solo12.urdf", "FL_FOOT", None),
        ("solo12.urdf", "HR_FOOT", None),
        ("ur5_gripper.urdf", "tool0", None),
        (
            "bluevolta_bravo7_gripper.urdf",
            "bravo_finger_jaws_base_link",
            None,
        ),
    ];

    #[test]
    fn published_files() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/urdf");
        if !dir.is_dir() {
            eprintln!("skipping: {} does not exist", dir.display());
            return;
        }
        for &(file, tip, root) in CHAINS {
            let text =
                std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
            let r = UrdfRef::new(&text, root, tip, &[], [0.0, 0.0, -9.81])
                .unwrap_or_else(|e| panic!("{file} {tip}: {e}"));
            let n = r.n();
            let mimics: Vec<String> = r
                .path
                .iter()
                .filter_map(|&k| match r.nodes[k].motion {
                    Motion::Mimic { coord, k, c } => {
                        Some(format!("(mimic of {} ×{k} +{c})", r.coords[coord]))
                    }
                    _ => None,
                })
                .collect();
            let massless_path = r.path.iter().filter(|&&k| r.nodes[k].m == 0.0).count();
            let held_moving = r
                .nodes
                .iter()
                .filter(|nd| {
                    matches!(nd.kind, Kind::Revolute | Kind::Prismatic)
                        && matches!(nd.motion, Motion::Held(_))
                })
                .count();
            println!(
                "{file} {tip} root {root:?}: n = {n} {:?} {}; {} links below the root ({} massless on the path), {held_moving} held movable joints",
                r.coordinate_joints(),
                mimics.join(" "),
                r.nodes.len(),
                massless_path,
            );
            for s in 0..3 {
                let v = vals(3 * n, 90 + s);
                check_energy(
                    &format!("{file} {tip}"),
                    &r,
                    &v[..n],
                    &v[n..2 * n],
                    &v[2 * n..],
                );
            }
            let t = r.pose(&vals(n, 99));
            let rot: M = std::array::from_fn(|i| std::array::from_fn(|k| t[i][k]));
            let rrt = mm(&rot, &tr(&rot));
            for i in 0..3 {
                close_vec("R Rᵀ = 1", &rrt[i], &I3[i], 1e-12);
            }
        }
    }

    /// PR2's r_gripper_l_finger_tip_joint mimics r_gripper_l_finger_joint (k = 1) and both are on
    /// the path torso_lift_link → r_gripper_l_finger_tip_link: the reduced model is the
    /// projection of the file without that <mimic>.
    #[test]
    fn pr2_mimic_on_the_path() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/urdf/pr2.urdf");
        let Ok(text) = std::fs::read_to_string(&path) else {
            eprintln!("skipping: {} not readable", path.display());
            return;
        };
        let (root, tip, g) = (
            Some("torso_lift_link"),
            "r_gripper_l_finger_tip_link",
            [0.0, 0.0, -9.81],
        );
        let red = UrdfRef::new(&text, root, tip, &[], g).unwrap();
        let at = text
            .find("<joint name=\"r_gripper_l_finger_tip_joint\"")
            .expect("joint");
        let m0 = at + text[at..].find("<mimic").expect("mimic");
        let m1 = m0 + text[m0..].find("/>").expect("end") + 2;
        let unmimicked = format!("{}{}", &text[..m0], &text[m1..]);
        let full = UrdfRef::new(&unmimicked, root, tip, &[], g).unwrap();
        assert_eq!(red.n(), 8);
        assert_eq!(full.n(), 9);
        assert_eq!(red.coordinate_joints()[..], full.coordinate_joints()[..8]);
        let lift = |x: &[f64]| -> Vec<f64> { x.iter().copied().chain([x[7]]).collect() };
        let project = |t: &[f64]| -> Vec<f64> {
            (0..8)
                .map(|i| t[i] + if i == 7 { t[8] } else { 0.0 })
                .collect()
        };
        for s in 0..3 {
            let v = vals(24, 200 + s);
            let (q, qd, qdd) = (&v[0..8], &v[8..16], &v[16..24]);
            close_vec(
                "τ",
                &red.rnea(q, qd, qdd),
                &project(&full.rnea(&lift(q), &lift(qd), &lift(qdd))),
                1e-12,
            );
            let bf = full.inertia(&lift(q));
            let bp: Vec<Vec<f64>> = (0..8)
                .map(|i| project(&(0..9).map(|k| project(&bf[k])[i]).collect::<Vec<_>>()))
                .collect();
            close_mat("B = Aᵀ B A", &red.inertia(q), &bp, 1e-12);
            let jf = full.jacobian(&lift(q));
            let jp: Vec<Vec<f64>> = jf.iter().map(|row| project(row)).collect();
            close_mat("J A", &red.jacobian(q), &jp, 1e-12);
            check_energy("pr2 mimic", &red, q, qd, qdd);
        }
    }
}
