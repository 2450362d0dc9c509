//! The URDF tree: links and joints by name, each link's parent joint, the path from the
//! root to the tip.

use super::*;

/// The links and joints of a URDF file, checked to form one tree.
pub(super) struct Tree<'a, 'i> {
    pub(super) links: Vec<ULink<'a, 'i>>,
    pub(super) joints: Vec<UJoint<'a, 'i>>,
    pub(super) link_by_name: HashMap<String, usize>,
    pub(super) joint_by_name: HashMap<String, usize>,
    /// The joint whose child each link is.
    pub(super) parent_of: Vec<Option<usize>>,
    /// The joints whose parent each link is.
    pub(super) children: Vec<Vec<usize>>,
    /// The one link without a parent joint.
    pub(super) root: usize,
}

impl<'a, 'i> Tree<'a, 'i> {
    pub(super) fn read(
        rd: &Reader<'i>,
        robot: Node<'a, 'i>,
        warnings: &mut Vec<String>,
    ) -> R<Tree<'a, 'i>> {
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
            check_link(rd, n, lname, warnings)?;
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
            check_joint(rd, n, &jname, warnings)?;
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
    pub(super) fn single_root(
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

    pub(super) fn link(&self, file: &str, name: &str, what: &str) -> R<usize> {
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
    pub(super) fn moving_below(&self) -> Vec<bool> {
        let mut m = vec![false; self.links.len()];
        for &l in self.preorder(self.root).iter().rev() {
            m[l] = self.children[l]
                .iter()
                .any(|&j| self.joints[j].kind != Kind::Fixed || m[self.joints[j].child]);
        }
        m
    }

    /// The links of the subtree below `l`, parents before children.
    pub(super) fn preorder(&self, l: usize) -> Vec<usize> {
        let mut order = Vec::new();
        let mut stack = vec![l];
        while let Some(x) = stack.pop() {
            order.push(x);
            stack.extend(self.children[x].iter().rev().map(|&j| self.joints[j].child));
        }
        order
    }

    /// The joints from `root` down to `tip`.
    pub(super) fn path(&self, file: &str, face: Face, root: usize, tip: usize) -> R<Vec<usize>> {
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
                .with_hint(format!("the chain runs from {} down to {}: choose a root that is an ancestor of the tip", face.spell(Spell::Root("…")), face.spell(Spell::Tip("…")))));
            };
            p.push(j);
            x = self.joints[j].parent;
        }
        p.reverse();
        Ok(p)
    }

    /// Whether two moving subtrees hang from one link below `root` (the robot is a tree, not
    /// one chain).
    pub(super) fn branches(&self, root: usize) -> bool {
        let moving_below = self.moving_below();
        let moves =
            |j: usize| self.joints[j].kind != Kind::Fixed || moving_below[self.joints[j].child];
        self.preorder(root)
            .into_iter()
            .any(|l| self.children[l].iter().filter(|&&j| moves(j)).count() > 1)
    }

    /// Every joint below `root`, depth first, a link's children in the order of their
    /// joints' names (as urdfdom keeps them, so as Pinocchio numbers a tree's joints).
    pub(super) fn depth_first(&self, root: usize) -> Vec<usize> {
        let sorted = |l: usize| {
            let mut kids = self.children[l].clone();
            kids.sort_by(|&a, &b| self.joints[a].name.cmp(&self.joints[b].name));
            kids
        };
        let mut out = Vec::new();
        let mut stack: Vec<usize> = sorted(root).into_iter().rev().collect();
        while let Some(j) = stack.pop() {
            out.push(j);
            stack.extend(sorted(self.joints[j].child).into_iter().rev());
        }
        out
    }

    /// Without a tip: the unique chain down from `root`, an error where it branches.
    pub(super) fn unique_path(&self, rd: &Reader, root: usize) -> R<Vec<usize>> {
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
                            rd.face.spell(Spell::Tip("LINK")),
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
