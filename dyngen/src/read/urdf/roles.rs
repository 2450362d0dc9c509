//! Which joints are coordinates, which are locked (at what position) and which follow a
//! leader (`<mimic>`): the chain's locks from the settings, the mimic couplings, and every
//! other moving joint held.

use super::*;

/// What the walk over the tree below the root reads.
pub(super) struct Walk<'r, 'a, 'i> {
    pub(super) rd: &'r Reader<'a>,
    pub(super) tree: &'r Tree<'a, 'i>,
    pub(super) roles: &'r [JointUse],
    pub(super) labels: &'r [String],
    pub(super) qvars: &'r [JointVar],
    pub(super) motors: &'r HashMap<String, (Poly, Poly)>,
    pub(super) pi: Var,
}

/// Where a link is: its body (0 the fixed base, i + 1 coordinate i's link) and its pose in
/// that body's frame.
pub(super) type Place = Option<(usize, Frame)>;

impl Walk<'_, '_, '_> {
    /// Every link below the root placed in its body (parents first, in `order`), and each
    /// coordinate's link (its joint rates created in chain order).
    pub(super) fn place(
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
                        let mut link = coordinate_link(
                            rd,
                            jt,
                            &what,
                            at,
                            self.qvars[i],
                            (qd, qdd, sgn),
                            self.motors,
                            &links[jt.child].name,
                            pi,
                        )?;
                        // Placed in body b: the base (0) or coordinate b − 1's link.
                        link.parent = b.checked_sub(1);
                        out[i] = Some(link);
                        (i + 1, Frame::identity())
                    }
                });
            }
        }
        Ok((place, out))
    }

    /// The coordinates' links with the inertial data of every link they carry, placed in
    /// their bodies (a body without any is massless, with a warning).
    pub(super) fn carry_inertials(
        &self,
        order: &[usize],
        place: &[Place],
        out: Vec<Option<Link>>,
        coords: &[usize],
        floating: bool,
        warnings: &mut Vec<String>,
    ) -> R<(Vec<Link>, Option<Inertial>)> {
        let (links, joints) = (&self.tree.links, &self.tree.joints);
        let mut bodies: Vec<Body> = (0..=out.len()).map(|_| Body::default()).collect();
        for &l in order {
            let (b, t) = place[l].as_ref().expect("placed");
            // The fixed base's links do not enter the model; a free-flying base's do.
            if *b > 0 || floating {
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
        let base = floating.then(|| bodies[0].inertial.clone());
        Ok((out_links, base))
    }
}

/// The locked joints (`Config::lock`): joint index → exact value (a polynomial in π). A lock
/// outside the joint's `<limit>` is a warning (the joint is held there all the same).
pub(super) fn parse_locks(
    rd: &Reader,
    tree: &Tree,
    opts: &Config,
    pi: Var,
    warnings: &mut Vec<String>,
) -> R<HashMap<usize, Poly>> {
    let mut out = HashMap::new();
    let face = opts.face;
    for (name, text) in &opts.lock {
        let (origin, lock) = (
            face.origin(Spell::Lock(name, text)),
            face.spell(Spell::Lock(name, text)),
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
                        face.spell(Spell::Lock("finger_joint", "0.04")),
                        face.spell(Spell::Lock("wrist", "pi/2"))
                    ),
                )
            })?;
        if let Some(w) = outside_limits(rd, &tree.joints[j], &v, text, &lock) {
            warnings.push(w);
        }
        if out.insert(j, v).is_some() {
            return Err(
                Diagnostic::file(&origin, format!("joint `{name}` is locked twice"))
                    .with_hint("give each joint one position"),
            );
        }
    }
    Ok(out)
}

/// The warning for a lock at `v` outside the `<limit lower upper>` of a revolute or prismatic
/// joint (a continuous joint's limits are not read), if it is; a limit that is not a number
/// is left to the reader of the limits.
fn outside_limits(rd: &Reader, jt: &UJoint, v: &Poly, text: &str, lock: &str) -> Option<String> {
    if jt.kind == Kind::Continuous {
        return None;
    }
    let l = rd.child(jt.node, "limit")?;
    let bound = |a: &str| {
        let q = rd.number(l, a, "").ok().flatten()?;
        Some((q, l.attribute(a).unwrap_or("").trim().to_owned()))
    };
    let (lower, upper) = (bound("lower"), bound("upper"));
    let x = v.as_constant();
    let value = v.eval(&mut |_| std::f64::consts::PI);
    let below = |b: &Q| x.as_ref().map_or(value < b.to_f64(), |x| x < b);
    let above = |b: &Q| x.as_ref().map_or(value > b.to_f64(), |x| x > b);
    let out = lower.as_ref().is_some_and(|(b, _)| below(b))
        || upper.as_ref().is_some_and(|(b, _)| above(b));
    if !out {
        return None;
    }
    let limits = match (&lower, &upper) {
        (Some((_, lo)), Some((_, up))) => format!("the limits [{lo}, {up}]"),
        (Some((_, lo)), None) => format!("the lower limit {lo}"),
        (None, Some((_, up))) => format!("the upper limit {up}"),
        (None, None) => return None,
    };
    let line = rd.pos_of(l.range().start).line;
    Some(format!(
        "{lock} holds joint `{}` at {}, outside {limits} of its <limit> ({}:{line}); it is \
         held there all the same",
        jt.name,
        text.trim(),
        rd.file
    ))
}

/// How each joint enters the model: coordinates (chain joints that move and are not locked),
/// held joints (every other moving joint, at its lock value or its mimic value, default 0),
/// fixed joints.
pub(super) fn joint_roles(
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
pub(super) struct Follow {
    pub(super) leader: usize,
    pub(super) multiplier: Q,
    pub(super) offset: Q,
}

/// The free coordinate of the chain that mimic joint `j` (on the chain) follows, directly or
/// through other followers on the chain, with the composed coupling; `None` when the chain of
/// mimics leaves the chain's free coordinates (the joint is then held, see [`held_role`]).
/// A coupling whose follower would not stay polynomial in its leader's cos and sin (a
/// revolute joint following a prismatic one or the reverse, a revolute multiplier other than
/// ±1) is an error at its `<mimic>`.
pub(super) fn chain_leader(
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
                    rd.face.spell(Spell::Lock(&jt.name, "VALUE")),
                    rd.face.spell(Spell::Tip("LINK"))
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
pub(super) const MAX_MIMIC_DEPTH: usize = 64;

#[allow(clippy::too_many_arguments)]
pub(super) fn held_role(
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
                        .with_hint(format!("lock `{}` explicitly with {}", jt.name, rd.face.spell(Spell::Lock(&jt.name, "VALUE")))));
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
                        rd.face.spell(Spell::Lock(&jt.name, "VALUE")),
                        rd.face.spell(Spell::Tip("LINK"))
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

pub(super) fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Revolute => "revolute",
        Kind::Continuous => "continuous",
        Kind::Prismatic => "prismatic",
        Kind::Fixed => "fixed",
        Kind::Free => "floating",
    }
}
