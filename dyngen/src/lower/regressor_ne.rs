//! The regressor Y(q, q̇, q̈) built directly on the expression graph from the Newton–Euler
//! forward recursion, by projecting each link's wrench onto the joint axes.
//!
//! Link j's wrench about its origin O_j is linear in its standard parameters π_j (frame j):
//! f_j = m p̈_j + U_j (m r), n_j = I_O ω̇_j + ω_j × (I_O ω_j) + (m r) × p̈_j with Khalil's
//! U = [ω̇]× + [ω]×². Each parameter therefore has a unit wrench (f_k, n_k) computed once per
//! link. Joint i ≤ j feels link j's wrench through its unit twist S_i = (u, v): in any frame F
//! of the chain between joint i's and link j's, Y_{i,k} = u·n_k + v·f_k with the twist taken
//! at O_F and the wrench carried back to O_F, both in frame F's axes. The twists are carried
//! forward link by link (u' = Rᵀu, v' = Rᵀ(v + u × p)), one 6-vector per pair i ≤ j, shared
//! by every parameter; the wrenches are carried backward (f' = R f, n' = R (n + Rᵀp × f)),
//! one per parameter. In the frame where joint i's axis is z through the origin the twist is
//! (e_z, 0) and the projection is free. Which frame each (parameter, link, joint) meets in is
//! chosen greedily by the operation count of the columns asked for.
//!
//! One file: the projections of unit wrenches are one recursion over private frame types.

use super::horner::Leaves;
use super::rnea::{
    add, cross, dot, euler, forward, lower_v, mtv, mv, scale, u_times, zero, Forward, V,
};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input, LiveOps};
use crate::model::regressor::{ParamKind, StdParam};
use crate::robot::{JointAxis, JointKind, Robot};

/// `n = E ω̇ + ω × (E ω)`, the moment of the inertia slot (a, b) (E = e_a e_bᵀ + e_b e_aᵀ, or
/// e_a e_aᵀ when a = b): [`euler`] with the unit tensor E, so every component folds to ±ω̇_k,
/// ±ω_p ω_q, ±U_pq or ±(ω_p² − ω_q²) on the nodes the first-moment columns (whose force is a
/// column of U) share.
fn slot_moment(g: &mut Graph, w: V, wd: V, a: usize, b: usize) -> V {
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    let mut e = [[z; 3]; 3];
    e[a][b] = one;
    e[b][a] = one;
    euler(g, w, wd, &e)
}

/// A force and a moment.
type Wrench = (V, V);
/// Columns (indices into the parameters) with their coefficients.
type Uses = Vec<(usize, Id)>;

/// When a parameter's slot wrenches (the wrenches of the inertial slots it enters) are
/// combined.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Combine {
    /// Into one wrench before the projections.
    SlotsFirst,
    /// Each slot projected, the projections combined (cheaper when slots are shared by several
    /// parameters).
    ProjectionsAfter,
}

/// One wrench to project: a parameter's (or an inertial slot's) unit wrench on link `link`,
/// carried back through the chain: `at[F]` is it at O_F in frame F (F = 0 the base frame,
/// F = j + 1 link j's frame), for F ≤ link + 1.
struct Item {
    link: usize,
    at: Vec<Wrench>,
    /// The columns it enters, with their coefficients.
    uses: Uses,
}

/// The regressor entries `cols[k][i]` = ∂τ_i/∂π_k for the standard parameters `params`
/// (of [`crate::model::regressor::Regressor`]), friction and rotor-inertia columns included.
/// `robot`'s inertial data must be linear in the parameters' symbols: the regressor's own
/// robot (each slot one symbol), or the same robot in other frames (each slot a constant
/// combination of one link's symbols). `combine` says whether a parameter's slot wrenches are
/// combined before or after the projections.
///
/// With `wanted` (indices into `params`), the frame each wrench meets each joint's twist in is
/// chosen greedily to minimise the operations of those columns (starting from link j's own
/// frame for every joint); without, every joint meets in the frame where its twist is
/// (e_z, 0) or its own frame (the full backward recursion).
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn regressor_columns(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    params: &[StdParam],
    combine: Combine,
    wanted: Option<&[usize]>,
) -> Result<Vec<Vec<Id>>> {
    if !robot.is_chain() {
        return Err(crate::Error::Request(format!(
            "`{}` is a tree: the regressor's unit-wrench projections follow one serial chain \
             (a tree's regressor is ∂τ/∂π of the Newton–Euler graph, or its exact polynomials)",
            robot.name()
        )));
    }
    let cols = Columns::new(g, leaves, robot, params, combine)?;
    let mut proj = cols.empty_cache();
    let choice = match wanted {
        Some(wanted) => cols.search(g, &mut proj, wanted),
        None => cols.start(false),
    };
    Ok(cols.assemble(g, &mut proj, &choice))
}

/// The unit wrench (f, n) at O_j of each of link j's ten inertial slots: the inertia tensor
/// about O_j (six entries), the first moment m r (three) and the mass.
const SLOTS: [(usize, usize); 10] = [
    (0, 0),
    (0, 1),
    (0, 2),
    (1, 1),
    (1, 2),
    (2, 2),
    (3, 0),
    (3, 1),
    (3, 2),
    (4, 0),
];

/// The projection of item `it` onto joint i's twist in frame F, built once: `proj[it][i][F]`.
type Cache = Vec<Vec<Vec<Option<Id>>>>;

/// A meeting frame for each (item, joint ≤ the item's link): `choice[it][i]`.
type Choice = Vec<Vec<usize>>;

/// The columns assembled item by item, with what each item changed, so that a trial of the
/// search re-assembles only from its first changed item on. Items before it would add the
/// same existing nodes again, so the graph grows exactly as with a full assembly.
struct Partial {
    cols: Vec<Vec<Id>>,
    /// `undo[it]`: (k, i, the value of `cols[k][i]` before item `it` added to it), in order.
    undo: Vec<Log>,
    /// Emptied logs, reused by the next trial.
    spare: Vec<Log>,
}

/// One item's changes to the columns: (k, i, the value of `cols[k][i]` before).
type Log = Vec<(usize, usize, Id)>;

/// What [`Partial::rewind`] took off: the logs of the items from its point on and the values
/// it overwrote (in the order it overwrote them).
type Kept = (Vec<Log>, Log);

impl Partial {
    /// Takes items `from..` off the columns; returns what [`Partial::restore`] needs to put
    /// them back. Their logs are left empty for the trial.
    fn rewind(&mut self, from: usize) -> Kept {
        let mut overwritten = self.spare.pop().unwrap_or_default();
        let mut logs = Vec::with_capacity(self.undo.len() - from);
        for it in (from..self.undo.len()).rev() {
            for &(k, i, before) in self.undo[it].iter().rev() {
                overwritten.push((k, i, self.cols[k][i]));
                self.cols[k][i] = before;
            }
        }
        for log in &mut self.undo[from..] {
            let empty = self.spare.pop().unwrap_or_default();
            logs.push(std::mem::replace(log, empty));
        }
        (logs, overwritten)
    }

    /// Undoes a trial applied after [`Partial::rewind`]`(from)` and puts back what it took off.
    fn restore(&mut self, from: usize, (logs, overwritten): Kept) {
        for it in (from..self.undo.len()).rev() {
            for &(k, i, before) in self.undo[it].iter().rev() {
                self.cols[k][i] = before;
            }
        }
        for &(k, i, after) in overwritten.iter().rev() {
            self.cols[k][i] = after;
        }
        for (it, log) in (from..).zip(logs) {
            let trial = std::mem::replace(&mut self.undo[it], log);
            self.recycle(trial);
        }
        self.recycle(overwritten);
    }

    /// Keeps a trial: what [`Partial::rewind`] took off is dropped (its logs reused).
    fn accept(&mut self, (logs, overwritten): Kept) {
        for log in logs {
            self.recycle(log);
        }
        self.recycle(overwritten);
    }

    fn recycle(&mut self, mut log: Log) {
        log.clear();
        self.spare.push(log);
    }
}

/// What the columns are assembled from: the twists of the joints, the wrenches of the
/// parameters carried back through the chain, and the columns that need no projection.
struct Columns {
    n: usize,
    zero_v: V,
    ez: V,
    /// `twist[i][j − i]`: joint i's unit twist (axis u, velocity v of O_j) at O_j in frame j,
    /// j ≥ i.
    twist: Vec<Vec<(V, V)>>,
    /// The first chain frame F joint i's twist reaches: its axis is z through O_F there
    /// (standard DH: F = i, frame i − 1), else its own frame.
    first: Vec<usize>,
    revolute: Vec<bool>,
    /// The rotor-inertia and friction columns, zeros elsewhere.
    fixed: Vec<Vec<Id>>,
    items: Vec<Item>,
}

impl Columns {
    fn new(
        g: &mut Graph,
        leaves: &Leaves,
        robot: &Robot,
        params: &[StdParam],
        combine: Combine,
    ) -> Result<Columns> {
        let n = robot.n();
        let fw = forward(g, leaves, robot, true)?;
        // O_f − O_{f−1} in frame f (exact), to carry twists forward and moments back without
        // rotating p.
        let mut rel = Vec::with_capacity(n);
        for f in 0..n {
            let a = crate::model::kinematics::dh_transform(robot, f);
            let back = a.inverse().p.map(|x| -&x);
            rel.push(lower_v(g, leaves, &back)?);
        }
        let zero_v = zero(g);
        let (z, one) = (g.constant(0.0), g.constant(1.0));
        let twist = twists(g, robot, &fw, &rel, zero_v);
        let first = (0..n)
            .map(|i| match robot.links[i].axis() {
                JointAxis::Previous => i,
                JointAxis::Own(_) => i + 1,
            })
            .collect();
        let fixed = params
            .iter()
            .map(|sp| {
                let local = match sp.kind {
                    ParamKind::IA => Some(Input::Qdd(sp.link as u32)),
                    ParamKind::FV => Some(Input::Qd(sp.link as u32)),
                    ParamKind::FS => Some(Input::Sgn(sp.link as u32)),
                    _ => None,
                };
                match local {
                    Some(input) => {
                        let x = g.input(input);
                        (0..n).map(|i| if i == sp.link { x } else { z }).collect()
                    }
                    None => vec![z; n],
                }
            })
            .collect();
        let items = items(g, leaves, robot, params, combine, &fw, &rel, zero_v)?;
        Ok(Columns {
            n,
            zero_v,
            ez: [z, z, one],
            twist,
            first,
            revolute: robot
                .links
                .iter()
                .map(|l| l.joint == JointKind::Revolute)
                .collect(),
            fixed,
            items,
        })
    }

    /// Joint i's unit twist at O_f in frame f (chain frame f: (e_z, 0) or (0, e_z) where the
    /// axis is z through the origin).
    fn twist_at(&self, i: usize, f: usize) -> (V, V) {
        if f == i {
            if self.revolute[i] {
                (self.ez, self.zero_v)
            } else {
                (self.zero_v, self.ez)
            }
        } else {
            self.twist[i][f - 1 - i]
        }
    }

    fn empty_cache(&self) -> Cache {
        self.items
            .iter()
            .map(|it| vec![vec![None; it.link + 2]; it.link + 1])
            .collect()
    }

    /// The columns with each item meeting each joint in the frame `choice` gives.
    fn assemble(&self, g: &mut Graph, proj: &mut Cache, choice: &[Vec<usize>]) -> Vec<Vec<Id>> {
        let mut cols = self.fixed.clone();
        for ((it, ch), pr) in self.items.iter().zip(choice).zip(proj.iter_mut()) {
            for (i, &f) in ch.iter().enumerate() {
                let t = *pr[i][f].get_or_insert_with(|| {
                    let (u, v) = self.twist_at(i, f);
                    let (fo, mo) = it.at[f];
                    let a = dot(g, u, mo);
                    let b = dot(g, v, fo);
                    g.add(a, b)
                });
                for &(k, c) in &it.uses {
                    let x = g.mul(c, t);
                    cols[k][i] = g.add(cols[k][i], x);
                }
            }
        }
        cols
    }

    /// Link j's own frame for every joint (the twists carried all the way, `own`), or the
    /// full backward recursion.
    fn start(&self, own: bool) -> Choice {
        self.items
            .iter()
            .map(|it| {
                (0..=it.link)
                    .map(|i| if own { it.link + 1 } else { self.first[i] })
                    .collect()
            })
            .collect()
    }

    /// The meeting frames chosen greedily for the operations of the `wanted` columns.
    fn search(&self, g: &mut Graph, proj: &mut Cache, wanted: &[usize]) -> Choice {
        // `Graph::count` scans every node, and the trials leave many dead ones: count the live
        // `+ − × ÷` of the wanted columns instead, updated by what each trial changes.
        let mut live = LiveOps::default();
        let mut roots: Vec<Id> = Vec::new();
        let mut cost = |g: &mut Graph, cols: &[Vec<Id>]| -> usize {
            roots.clear();
            for &k in wanted {
                roots.extend_from_slice(&cols[k]);
            }
            live.set_roots(g, &roots)
        };
        let groups = self.groups(wanted);
        // Greedy descent from both starts; the cheaper result is kept (the first on ties).
        let mut found: Option<(usize, Choice)> = None;
        for own in [true, false] {
            let mut choice = self.start(own);
            let mut acc = Partial {
                cols: self.fixed.clone(),
                undo: vec![Vec::new(); self.items.len()],
                spare: Vec::new(),
            };
            self.apply(g, proj, &choice, &mut acc, 0);
            let mut best = cost(g, &acc.cols);
            for _pass in 0..4 {
                let mut improved = false;
                for group in &groups {
                    // A trial re-assembles from the group's first item on.
                    let from = group.iter().copied().min().unwrap_or(0);
                    for (lo, hi, f, exact) in self.moves(group) {
                        let old: Vec<Vec<usize>> =
                            group.iter().map(|&it| choice[it].clone()).collect();
                        for &it in group {
                            for i in lo..=hi {
                                choice[it][i] = if exact { f } else { f.max(self.first[i]) };
                            }
                        }
                        if group.iter().zip(&old).all(|(&it, o)| choice[it] == *o) {
                            continue;
                        }
                        let kept = acc.rewind(from);
                        self.apply(g, proj, &choice, &mut acc, from);
                        let c = cost(g, &acc.cols);
                        if c < best {
                            best = c;
                            improved = true;
                            acc.accept(kept);
                        } else {
                            acc.restore(from, kept);
                            for (&it, o) in group.iter().zip(old) {
                                choice[it] = o;
                            }
                        }
                    }
                }
                if !improved {
                    break;
                }
            }
            if found.as_ref().is_none_or(|f| best < f.0) {
                found = Some((best, choice));
            }
        }
        found.map_or_else(|| self.start(true), |(_, c)| c)
    }

    /// Adds items `from..` to `p.cols` as [`Columns::assemble`] does (the same graph operations
    /// in the same order), logging each entry's value before it.
    fn apply(
        &self,
        g: &mut Graph,
        proj: &mut Cache,
        choice: &[Vec<usize>],
        p: &mut Partial,
        from: usize,
    ) {
        for it in from..self.items.len() {
            let item = &self.items[it];
            let mut log = std::mem::take(&mut p.undo[it]);
            log.clear();
            for (i, &f) in choice[it].iter().enumerate() {
                let t = *proj[it][i][f].get_or_insert_with(|| {
                    let (u, v) = self.twist_at(i, f);
                    let (fo, mo) = item.at[f];
                    let a = dot(g, u, mo);
                    let b = dot(g, v, fo);
                    g.add(a, b)
                });
                for &(k, c) in &item.uses {
                    let x = g.mul(c, t);
                    log.push((k, i, p.cols[k][i]));
                    p.cols[k][i] = g.add(p.cols[k][i], x);
                }
            }
            p.undo[it] = log;
        }
    }

    /// The groups of items the search moves together: each item of the wanted columns, all of
    /// a link's items, those of them with a force (which alone need the twists' v parts), and
    /// the items of two neighbouring links, or of link j and all after it.
    fn groups(&self, wanted: &[usize]) -> Vec<Vec<usize>> {
        let (items, n) = (&self.items, self.n);
        let relevant: Vec<usize> = (0..items.len())
            .filter(|&it| items[it].uses.iter().any(|(k, _)| wanted.contains(k)))
            .collect();
        let mut groups: Vec<Vec<usize>> = relevant.iter().map(|&it| vec![it]).collect();
        for j in 0..n {
            let all: Vec<usize> = relevant
                .iter()
                .copied()
                .filter(|&it| items[it].link == j)
                .collect();
            let forced: Vec<usize> = all
                .iter()
                .copied()
                .filter(|&it| items[it].at[j + 1].0 != self.zero_v)
                .collect();
            if forced.len() > 1 && forced.len() < all.len() {
                groups.push(forced);
            }
            if all.len() > 1 {
                groups.push(all);
            }
        }
        for j in 0..n {
            for last in [j + 1, n - 1] {
                let span: Vec<usize> = relevant
                    .iter()
                    .copied()
                    .filter(|&it| items[it].link >= j && items[it].link <= last)
                    .collect();
                if last > j && last < n && !span.is_empty() && !groups.contains(&span) {
                    groups.push(span);
                }
            }
        }
        groups
    }

    /// A group's moves, over the joints and frames of its lowest link j: (joints lo..=hi,
    /// frame F, exactly F or as far back as F): every joint as far back as F (down to its
    /// first frame), or one joint in F.
    fn moves(&self, group: &[usize]) -> Vec<(usize, usize, usize, bool)> {
        let j = group
            .iter()
            .map(|&it| self.items[it].link)
            .min()
            .unwrap_or(0);
        let mut moves: Vec<(usize, usize, usize, bool)> =
            (0..=j + 1).map(|f| (0, j, f, false)).collect();
        for i in 0..=j {
            for f in self.first[i]..=j + 1 {
                moves.push((i, i, f, true));
            }
        }
        moves
    }
}

/// `twist[i][j − i]`: joint i's unit twist at O_j in frame j, for j ≥ i, carried forward link
/// by link.
fn twists(g: &mut Graph, robot: &Robot, fw: &Forward, rel: &[V], zero_v: V) -> Vec<Vec<(V, V)>> {
    let n = robot.n();
    let mut twist: Vec<Vec<(V, V)>> = vec![Vec::new(); n];
    for (i, tw) in twist.iter_mut().enumerate() {
        let k = &fw.links[i];
        let own = match robot.links[i].joint {
            JointKind::Revolute => {
                let v = match k.r_ao {
                    Some(rao) => cross(g, k.axis, rao),
                    None => zero_v,
                };
                (k.axis, v)
            }
            JointKind::Prismatic => (zero_v, k.axis),
        };
        tw.push(own);
        for j in i + 1..n {
            let (u, v) = tw[j - i - 1];
            let r = &fw.rot[j];
            let p = fw.pos[j];
            let u2 = mtv(g, r, u);
            // v' = Rᵀ (v + u × p), or Rᵀ v + u' × Rᵀp when p varies and Rᵀp does not.
            let v2 = if p.iter().all(|&x| g.as_const(x).is_some()) {
                let arm = cross(g, u, p);
                let vp = add(g, v, arm);
                mtv(g, r, vp)
            } else {
                let rv = mtv(g, r, v);
                let arm = cross(g, u2, rel[j]);
                add(g, rv, arm)
            };
            tw.push((u2, v2));
        }
    }
    twist
}

/// The wrenches to project: for each link, one per parameter (`Combine::SlotsFirst`) or one
/// per inertial slot, each carried back to every frame of the chain below it.
#[allow(clippy::too_many_arguments)]
fn items(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    params: &[StdParam],
    combine: Combine,
    fw: &Forward,
    rel: &[V],
    zero_v: V,
) -> Result<Vec<Item>> {
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    // A wrench at O_{f+1} in link f's frame, carried to O_f in frame f − 1 (chain frame f).
    let carry = |g: &mut Graph, f: usize, (fo, mo): (V, V)| -> (V, V) {
        let r = &fw.rot[f];
        let p = fw.pos[f];
        let f2 = mv(g, r, fo);
        if p.iter().all(|&x| g.as_const(x).is_some()) {
            let rm = mv(g, r, mo);
            let pf = cross(g, p, f2);
            (f2, add(g, rm, pf))
        } else {
            let c = cross(g, rel[f], fo);
            let s = add(g, mo, c);
            (f2, mv(g, r, s))
        }
    };
    let unit = |a: usize| -> V {
        let mut e = [z; 3];
        e[a] = one;
        e
    };
    let slot_poly = |j: usize, s: (usize, usize)| -> &crate::poly::Poly {
        let l = &robot.links[j];
        match s {
            (3, a) => &l.first_moment()[a],
            (4, _) => l.mass(),
            (a, b) => &l.inertia_origin()[a][b],
        }
    };
    let slot_wrench = |g: &mut Graph, j: usize, s: (usize, usize)| -> (V, V) {
        let k = &fw.links[j];
        match s {
            (3, a) => {
                let e = unit(a);
                (u_times(g, k.w, k.wd, e), cross(g, e, k.acc))
            }
            (4, _) => (k.acc, zero_v),
            (a, b) => (zero_v, slot_moment(g, k.w, k.wd, a, b)),
        }
    };
    let inertial =
        |sp: &StdParam| !matches!(sp.kind, ParamKind::IA | ParamKind::FV | ParamKind::FS);
    let mut items: Vec<Item> = Vec::new();
    for j in 0..robot.n() {
        // Each slot's coefficient in each parameter (linear: a constant combination).
        let mut coef: Vec<Vec<(usize, Id)>> = Vec::with_capacity(SLOTS.len());
        for s in SLOTS {
            let mut cs = Vec::new();
            for (k, sp) in params.iter().enumerate() {
                if !inertial(sp) {
                    continue;
                }
                let c = slot_poly(j, s).diff_var(sp.var);
                if !c.is_zero() {
                    cs.push((k, leaves.lower(g, &c)?));
                }
            }
            coef.push(cs);
        }
        let mut wrenches: Vec<(Wrench, Uses)> = Vec::new();
        if combine == Combine::SlotsFirst {
            // One wrench per parameter and link.
            for k in 0..params.len() {
                let mut terms = Vec::new();
                for (s, cs) in SLOTS.iter().zip(&coef) {
                    if let Some(&(_, c)) = cs.iter().find(|(kk, _)| *kk == k) {
                        terms.push((c, *s));
                    }
                }
                if terms.is_empty() {
                    continue;
                }
                let (mut f, mut m) = (zero_v, zero_v);
                for (c, s) in terms {
                    let (fs, ms) = slot_wrench(g, j, s);
                    let fs = scale(g, fs, c);
                    let ms = scale(g, ms, c);
                    f = add(g, f, fs);
                    m = add(g, m, ms);
                }
                wrenches.push(((f, m), vec![(k, one)]));
            }
        } else {
            // Each slot's wrench projected (shared by every parameter in that slot), then
            // combined.
            for (s, cs) in SLOTS.iter().zip(coef) {
                if !cs.is_empty() {
                    wrenches.push((slot_wrench(g, j, *s), cs));
                }
            }
        }
        for (w, uses) in wrenches {
            let mut at = vec![w; j + 2];
            for f in (0..=j).rev() {
                at[f] = carry(g, f, at[f + 1]);
            }
            items.push(Item { link: j, at, uses });
        }
    }
    Ok(items)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::regressor::Regressor;
    use crate::Config;

    /// Every projection variant (description frames or the equivalent modified-DH frames;
    /// wrenches combined first or not) gives the derivatives ∂τ/∂π of the Newton–Euler graph.
    #[test]
    fn projections_equal_newton_euler_derivatives() {
        for name in [
            "puma560",
            "stanford",
            "ur5",
            "planar2",
            "scara",
            "cartesian2",
            "panda",
        ] {
            let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
            let robot = Robot::from_file(&path, &Config::new()).unwrap();
            let values = robot.param_values(&[]).unwrap();
            let free: Vec<_> = robot
                .params
                .iter()
                .filter(|p| !p.substituted && !values.contains_key(&p.var))
                .map(|p| p.var)
                .collect();
            let reg = Regressor::new(&robot);
            let n = robot.n();
            let leaves = Leaves::new(&reg.robot, &values, &free).unwrap();
            let mut vars = free.clone();
            vars.extend(reg.params.iter().map(|p| p.var));
            let std_leaves = Leaves::new(&reg.robot, &values, &vars).unwrap();
            let mut ng = Graph::new();
            let tau = super::super::rnea::newton_euler(
                &mut ng,
                &std_leaves,
                &reg.robot,
                super::super::rnea::Terms::ALL,
            )
            .unwrap();
            let wrt: Vec<Input> = (0..reg.p())
                .map(|k| Input::Param((free.len() + k) as u32))
                .collect();
            let (dg, dcols) = ng.derivatives(&tau, &wrt);
            let flat = |c: &[Vec<Id>]| c.iter().flatten().copied().collect::<Vec<Id>>();
            let mut state = 0x9e37_79b9_7f4a_7c15u64;
            let mut rnd = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
            };
            let equiv = reg.robot.modified_equivalent();
            // Both frames, combined first or not, the full backward recursion or the
            // meeting frames chosen for all columns and for the base columns.
            let all: Vec<usize> = (0..reg.p()).collect();
            let base: Vec<usize> = reg.base_params().params.iter().map(|b| b.std).collect();
            let mut variants = Vec::new();
            for (e, r) in std::iter::once(&reg.robot)
                .chain(equiv.as_ref())
                .enumerate()
            {
                for combine in [Combine::SlotsFirst, Combine::ProjectionsAfter] {
                    for wanted in [None, Some(all.as_slice()), Some(base.as_slice())] {
                        let mut g = Graph::new();
                        let cols =
                            regressor_columns(&mut g, &leaves, r, &reg.params, combine, wanted)
                                .unwrap();
                        let label = format!("frames {e}, {combine:?}, {wanted:?}");
                        variants.push((label, g, flat(&cols)));
                    }
                }
            }
            for _ in 0..5 {
                let x: Vec<f64> = (0..4 * n + free.len()).map(|_| rnd()).collect();
                let mut input = |i: Input| match i {
                    Input::Cos(k) => x[k as usize].cos(),
                    Input::Sin(k) => x[k as usize].sin(),
                    Input::Q(k) => x[k as usize],
                    Input::Qd(k) => x[n + k as usize],
                    Input::Qdd(k) => x[2 * n + k as usize],
                    Input::Sgn(k) => x[3 * n + k as usize].signum(),
                    Input::Param(k) if (k as usize) < free.len() => x[4 * n + k as usize],
                    _ => 0.0,
                };
                let want = dg.eval(&flat(&dcols), &mut input);
                let scale = want.iter().fold(1.0f64, |a, b| a.max(b.abs()));
                for (label, g, outs) in &variants {
                    let got = g.eval(outs, &mut input);
                    for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                        assert!(
                            (a - b).abs() <= 1e-12 * scale,
                            "{name} ({label}): column {} row {}: {a} vs {b}",
                            k / n,
                            k % n
                        );
                    }
                }
            }
        }
    }
}
