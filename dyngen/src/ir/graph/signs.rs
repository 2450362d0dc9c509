//! The sign choice of [`Graph::with_chosen_signs`]: every node may be stored as its value or as
//! minus its value, and the search picks the signs that leave the fewest negations.
//!
//! Three steps: [`Problem::new`] reads the graph once (each reference through its negations,
//! each node's users and operands), [`Problem::search`] chooses the signs (a descent, an
//! annealing that keeps the best assignment seen, a last descent), and [`rebuild`] writes the
//! graph with them.

use super::{Graph, Id, Node};

/// An operand as the search sees it: the node behind its negations, the sign they give, and,
/// for a constant, its sign (`1`, `-1`; `2` for zero; `0`: not a constant).
#[derive(Copy, Clone)]
struct Ref {
    base: u32,
    sign: i8,
    konst: i8,
}

/// A node as the search sees it: what kind of negation it may need, and its operands.
enum Op {
    /// `a + b` (or `a − b`, the second operand's sign flipped).
    Sum(Ref, Ref),
    /// `a · b` or `a / b`.
    Product(Ref, Ref),
    /// `√a`.
    Sqrt(Ref),
    /// A leaf or a negation: never needs one.
    Leaf,
}

/// What the search reads, computed once.
pub(super) struct Problem {
    /// Every reference through negations: (base node, sign).
    pub(super) base: Vec<(Id, i8)>,
    pub(super) live: Vec<bool>,
    ops: Vec<Op>,
    /// The users of node v are `user_list[user_start[v]..user_start[v + 1]]` (a negation is no
    /// user: its sign travels to its own users, through `base`).
    user_start: Vec<usize>,
    user_list: Vec<u32>,
    /// The signs with which each node is an output: bit 0 for +, bit 1 for −.
    out_signs: Vec<u8>,
    /// The nodes whose sign may flip: the live sums, differences, products and quotients.
    flippable: Vec<usize>,
}

impl Problem {
    pub(super) fn new(graph: &Graph, outputs: &[Id]) -> Problem {
        let nodes = &graph.nodes;
        let n = nodes.len();
        let live = graph.live(outputs);
        let mut base: Vec<(Id, i8)> = (0..n).map(|i| (Id::from_index(i), 1)).collect();
        for i in 0..n {
            if let Node::Neg(a) = nodes[i] {
                let (b, s) = base[a.index()];
                base[i] = (b, -s);
            }
        }
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); n];
        for i in (0..n).filter(|&i| live[i] && !matches!(nodes[i], Node::Neg(_))) {
            for c in nodes[i].children() {
                let b = base[c.index()].0.index();
                if !users[b].contains(&i) {
                    users[b].push(i);
                }
            }
        }
        let mut user_start: Vec<usize> = Vec::with_capacity(n + 1);
        user_start.push(0);
        let mut user_list: Vec<u32> = Vec::new();
        for us in &users {
            user_list.extend(us.iter().map(|&u| u as u32));
            user_start.push(user_list.len());
        }
        let mut out_signs: Vec<u8> = vec![0; n];
        for &o in outputs {
            let (b, s) = base[o.index()];
            out_signs[b.index()] |= if s > 0 { 1 } else { 2 };
        }
        let reference = |c: Id, neg: bool| {
            let (b, s) = base[c.index()];
            let konst = match graph.as_const(b) {
                None => 0,
                Some(x) if x == 0.0 => 2,
                Some(x) if x < 0.0 => -1,
                Some(_) => 1,
            };
            Ref {
                base: b.index() as u32,
                sign: if neg { -s } else { s },
                konst,
            }
        };
        let ops = nodes
            .iter()
            .map(|node| match *node {
                Node::Add(a, b) => Op::Sum(reference(a, false), reference(b, false)),
                Node::Sub(a, b) => Op::Sum(reference(a, false), reference(b, true)),
                Node::Mul(a, b) | Node::Div(a, b) => {
                    Op::Product(reference(a, false), reference(b, false))
                }
                Node::Sqrt(a) => Op::Sqrt(reference(a, false)),
                Node::Neg(_) | Node::Const(_) | Node::Input(_) => Op::Leaf,
            })
            .collect();
        let flippable = (0..n)
            .filter(|&i| {
                live[i]
                    && matches!(
                        nodes[i],
                        Node::Add(..) | Node::Sub(..) | Node::Mul(..) | Node::Div(..)
                    )
            })
            .collect();
        Problem {
            base,
            live,
            ops,
            user_start,
            user_list,
            out_signs,
            flippable,
        }
    }

    /// The sign with which reference `r` enters node `u`'s stored value, for a sum's term: a
    /// constant's own sign, else the stored node's.
    fn term(p: &[i8], u: usize, r: &Ref) -> i8 {
        match r.konst {
            0 => p[u] * r.sign * p[r.base as usize],
            2 => 1,
            k if p[u] * r.sign * k < 0 => -1,
            _ => 1,
        }
    }

    /// Whether node `u` stored with the signs `p` needs a negation of its own.
    fn need(&self, p: &[i8], u: usize) -> usize {
        let stored = |r: &Ref| r.sign * p[r.base as usize];
        usize::from(match &self.ops[u] {
            Op::Sum(a, b) => Self::term(p, u, a) < 0 && Self::term(p, u, b) < 0,
            Op::Product(a, b) => a.konst == 0 && b.konst == 0 && p[u] * stored(a) * stored(b) < 0,
            Op::Sqrt(a) => a.konst == 0 && stored(a) < 0,
            Op::Leaf => false,
        })
    }

    /// Whether node `b` stored with sign `p[b]` needs a negation as an output of the other sign.
    fn out_cost(&self, p: &[i8], b: usize) -> usize {
        let other = if p[b] > 0 { 2 } else { 1 };
        usize::from(self.out_signs[b] & other != 0)
    }

    fn total(&self, p: &[i8]) -> usize {
        (0..p.len())
            .filter(|&i| self.live[i])
            .map(|i| self.need(p, i) + self.out_cost(p, i))
            .sum()
    }

    /// Single flips that lower the count, in passes, until none does (at most 50 passes).
    fn descend(&self, p: &mut [i8]) {
        let mut needs = self.needs(p);
        let mut fresh = Vec::new();
        for _pass in 0..50 {
            let mut improved = false;
            for &v in &self.flippable {
                let before = self.cached_local(&needs, p, v);
                p[v] = -p[v];
                if self.flipped_local(p, v, &mut fresh) < before {
                    improved = true;
                    self.commit(&mut needs, v, &fresh);
                } else {
                    p[v] = -p[v];
                }
            }
            if !improved {
                break;
            }
        }
    }

    /// The users of node `v`.
    fn users(&self, v: usize) -> &[u32] {
        &self.user_list[self.user_start[v]..self.user_start[v + 1]]
    }

    /// [`Problem::need`] of every node.
    fn needs(&self, p: &[i8]) -> Vec<u8> {
        (0..p.len()).map(|u| self.need(p, u) as u8).collect()
    }

    /// The negations that the sign of `v` affects (its own, its users' and as an output), from
    /// the cached needs.
    fn cached_local(&self, needs: &[u8], p: &[i8], v: usize) -> usize {
        let users = self.users(v);
        usize::from(needs[v])
            + users
                .iter()
                .map(|&u| usize::from(needs[u as usize]))
                .sum::<usize>()
            + self.out_cost(p, v)
    }

    /// The negations that the sign of `v` affects after a flip of `v` (`p` holds the flip): its
    /// own need and its users', computed into `fresh`.
    fn flipped_local(&self, p: &[i8], v: usize, fresh: &mut Vec<u8>) -> usize {
        let users = self.users(v);
        fresh.clear();
        fresh.push(self.need(p, v) as u8);
        fresh.extend(users.iter().map(|&u| self.need(p, u as usize) as u8));
        fresh.iter().map(|&x| usize::from(x)).sum::<usize>() + self.out_cost(p, v)
    }

    /// Keeps a flip of `v`: the needs [`Problem::flipped_local`] computed go into the cache.
    fn commit(&self, needs: &mut [u8], v: usize, fresh: &[u8]) {
        let users = self.users(v);
        needs[v] = fresh[0];
        for (&u, &x) in users.iter().zip(&fresh[1..]) {
            needs[u as usize] = x;
        }
    }

    /// The signs: `p_i = ±1` for each node (the stored value is p_i times the node's value).
    ///
    /// Annealing over single flips (a sign usually has to travel along a chain of users before
    /// it is absorbed, through moves that cost nothing or a little on the way), between two
    /// descents; the best assignment seen is kept. Deterministic (a fixed xorshift seed).
    pub(super) fn search(&self) -> Vec<i8> {
        let mut p: Vec<i8> = vec![1; self.base.len()];
        self.descend(&mut p);
        let mut cost = self.total(&p);
        let mut best = (cost, p.clone());
        let mut state = 0x2545_f491_4f6c_dd1du64;
        // Nothing to anneal once the descent has left no negation.
        let passes = if cost == 0 { 0 } else { 200 };
        let mut needs = self.needs(&p);
        let mut fresh = Vec::new();
        for pass in 0..passes {
            if best.0 == 0 {
                break;
            }
            let temp = 0.6 * (1.0 - f64::from(pass) / f64::from(passes)) + 0.02;
            // The acceptance probabilities of small increases, computed once a pass (the same
            // expression, so the same bits).
            let odds: [f64; 8] = std::array::from_fn(|d| (-(d as f64) / temp).exp());
            for &v in &self.flippable {
                let before = self.cached_local(&needs, &p, v);
                p[v] = -p[v];
                let after = self.flipped_local(&p, v, &mut fresh);
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let r = (state >> 11) as f64 / (1u64 << 53) as f64;
                let accept = after <= before || {
                    let d = after - before;
                    r < match odds.get(d) {
                        Some(&o) => o,
                        None => (-(d as f64) / temp).exp(),
                    }
                };
                if accept {
                    self.commit(&mut needs, v, &fresh);
                    cost = cost + after - before;
                    if cost < best.0 {
                        best.0 = cost;
                        best.1.copy_from_slice(&p);
                    }
                } else {
                    p[v] = -p[v];
                }
            }
        }
        let mut p = best.1;
        self.descend(&mut p);
        p
    }
}

/// The graph `old` with node i stored as `p_i` times its value, and the outputs.
pub(super) fn rebuild(old: &Graph, pr: &Problem, p: &[i8], outputs: &[Id]) -> (Graph, Vec<Id>) {
    let base = &pr.base;
    let konst = |i: Id| old.as_const(i);
    let mut g = Graph {
        share_negated: old.share_negated,
        ..Graph::default()
    };
    let mut stored: Vec<Id> = vec![Id::UNSET; old.nodes.len()];
    // A reference entering with sign k: (|k|-normalised node, its sign).
    let operand = |g: &mut Graph, stored: &[Id], c: Id, k: i8| -> (Id, i8) {
        let (b, s) = base[c.index()];
        match konst(b) {
            Some(x) => {
                let v = f64::from(k * s) * x;
                (g.constant(v.abs()), if v < 0.0 { -1 } else { 1 })
            }
            None => (stored[b.index()], k * s * p[b.index()]),
        }
    };
    for (i, node) in old.nodes.iter().enumerate() {
        if !pr.live[i] {
            continue;
        }
        let pi = p[i];
        stored[i] = match *node {
            Node::Const(b) => g.insert(Node::Const(b)),
            Node::Input(x) => g.insert(Node::Input(x)),
            Node::Neg(_) => continue,
            Node::Add(a, b) | Node::Sub(a, b) => {
                let kb = if matches!(node, Node::Sub(..)) {
                    -pi
                } else {
                    pi
                };
                let (x, sx) = operand(&mut g, &stored, a, pi);
                let (y, sy) = operand(&mut g, &stored, b, kb);
                match (sx > 0, sy > 0) {
                    (true, true) => g.insert(Node::Add(x.min(y), x.max(y))),
                    (true, false) => g.insert(Node::Sub(x, y)),
                    (false, true) => g.insert(Node::Sub(y, x)),
                    (false, false) => {
                        let s = g.insert(Node::Add(x.min(y), x.max(y)));
                        g.insert(Node::Neg(s))
                    }
                }
            }
            Node::Mul(a, b) | Node::Div(a, b) => {
                let (ba, sa) = base[a.index()];
                let (bb, sb) = base[b.index()];
                let (x, sx) = operand(&mut g, &stored, a, 1);
                let (y, sy) = operand(&mut g, &stored, b, 1);
                // A constant factor takes the whole sign.
                let (x, y, sign) = match (konst(ba), konst(bb)) {
                    (Some(c), _) => (g.constant(f64::from(pi * sy * sa) * c), y, 1),
                    (_, Some(c)) => (x, g.constant(f64::from(pi * sx * sb) * c), 1),
                    _ => (x, y, pi * sx * sy),
                };
                let m = if matches!(node, Node::Div(..)) {
                    g.insert(Node::Div(x, y))
                } else {
                    g.insert(Node::Mul(x.min(y), x.max(y)))
                };
                if sign < 0 {
                    g.insert(Node::Neg(m))
                } else {
                    m
                }
            }
            Node::Sqrt(a) => {
                let (x, sx) = operand(&mut g, &stored, a, 1);
                let x = if sx < 0 { g.insert(Node::Neg(x)) } else { x };
                g.insert(Node::Sqrt(x))
            }
        };
    }
    let outs: Vec<Id> = outputs
        .iter()
        .map(|&o| {
            let (b, s) = base[o.index()];
            match konst(b) {
                Some(x) => g.constant(f64::from(s) * x),
                None if s * p[b.index()] > 0 => stored[b.index()],
                None => {
                    let x = stored[b.index()];
                    g.insert(Node::Neg(x))
                }
            }
        })
        .collect();
    (g, outs)
}
