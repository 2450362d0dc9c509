//! A hash-consed expression DAG: a flat vector of nodes whose children are earlier indices.
//! Inserting a node that already exists returns the existing index (structural sharing, so
//! common subexpressions are computed once), and every insertion folds zeros, ones,
//! constants and negations locally.
//!
//! One file: the hash-consing invariant (children at earlier indices, one node per structure)
//! is kept by the insertion code, the folding and the evaluation, which share the private node
//! table.

// The folding rules read best as guards on the constant values.
#![allow(clippy::redundant_guards)]

use rustc_hash::FxHashMap as HashMap;

mod depth;
mod signs;

/// A node of a [`Graph`]: its position in insertion order (a node's children have smaller
/// ids, so ids sort topologically).
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Id(u32);

impl Id {
    /// The node at position `i` of [`Graph::nodes`].
    pub fn from_index(i: usize) -> Id {
        Id(u32::try_from(i).expect("a graph has fewer than 2³² nodes"))
    }

    /// Not a node: the initial entry of a table of ids that is filled in afterwards (an
    /// entry left unset panics when used as an index).
    pub const UNSET: Id = Id(u32::MAX);

    /// Its position in [`Graph::nodes`] (for tables indexed by node).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A leaf that is read at run time.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Input {
    /// cos θ_i of joint `i` (from the trig table).
    Cos(u32),
    /// sin θ_i.
    Sin(u32),
    /// q_i (the raw joint coordinate).
    Q(u32),
    /// q̇_i.
    Qd(u32),
    /// q̈_i.
    Qdd(u32),
    /// sgn(q̇_i).
    Sgn(u32),
    /// τ_i (forward dynamics).
    Tau(u32),
    /// π_k, a standard parameter given as an argument (base_parameters).
    Pi(u32),
    /// Field `k` of the generated `Params` struct.
    Param(u32),
}

impl Input {
    /// A per-joint state input as (its kind in the order cos θ, sin θ, q, q̇, q̈, sgn q̇, τ =
    /// 0..7, the joint): the layout of a flat input vector of n values per kind. `None` for π
    /// and the `Params` fields.
    pub fn joint_slot(self) -> Option<(usize, u32)> {
        match self {
            Input::Cos(j) => Some((0, j)),
            Input::Sin(j) => Some((1, j)),
            Input::Q(j) => Some((2, j)),
            Input::Qd(j) => Some((3, j)),
            Input::Qdd(j) => Some((4, j)),
            Input::Sgn(j) => Some((5, j)),
            Input::Tau(j) => Some((6, j)),
            Input::Pi(_) | Input::Param(_) => None,
        }
    }
}

/// A node of the graph.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A constant (the bits of an f64; `-0.0` is stored as `0.0`).
    Const(u64),
    /// A run-time input.
    Input(Input),
    /// `a + b`.
    Add(Id, Id),
    /// `a − b`.
    Sub(Id, Id),
    /// `a · b`.
    Mul(Id, Id),
    /// `−a`.
    Neg(Id),
    /// `a / b`.
    Div(Id, Id),
    /// `√a`.
    Sqrt(Id),
}

impl Node {
    /// The children of the node: two for a binary operation, one for `−a` and `√a`, none for
    /// a constant or an input.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
            Node::Neg(a) | Node::Sqrt(a) => (Some(a), None),
            Node::Const(_) | Node::Input(_) => (None, None),
        };
        a.into_iter().chain(b)
    }

    /// The same operation on the children mapped by `f` (a leaf unchanged).
    pub fn map_children(self, mut f: impl FnMut(Id) -> Id) -> Node {
        match self {
            Node::Add(a, b) => Node::Add(f(a), f(b)),
            Node::Sub(a, b) => Node::Sub(f(a), f(b)),
            Node::Mul(a, b) => Node::Mul(f(a), f(b)),
            Node::Div(a, b) => Node::Div(f(a), f(b)),
            Node::Neg(a) => Node::Neg(f(a)),
            Node::Sqrt(a) => Node::Sqrt(f(a)),
            leaf @ (Node::Const(_) | Node::Input(_)) => leaf,
        }
    }
}

/// Operation counts of the nodes that are evaluated for a set of outputs.
#[derive(Copy, Clone, Default, PartialEq, Eq, Debug)]
pub struct OpCount {
    /// Multiplications.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// Negations.
    pub neg: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
}

impl OpCount {
    /// `+ − × ÷` together (negations excluded).
    pub fn arith(&self) -> usize {
        self.mul + self.add + self.div
    }
}

/// The expression graph.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// Write `b − a` as `−(a − b)` when `a − b` is already a node (see
    /// [`Graph::sharing_negated_differences`]).
    share_negated: bool,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// An empty graph in which a difference whose reverse is already a node is that node
    /// negated (`b − a` as `−(a − b)`, a negation instead of a subtraction), so both signs of a
    /// difference share one subtraction. [`Graph::substitute`] keeps the setting.
    pub fn sharing_negated_differences() -> Graph {
        Graph {
            share_negated: true,
            ..Graph::default()
        }
    }

    /// The nodes in insertion (topological) order.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node at `id`.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    fn insert(&mut self, n: Node) -> Id {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = Id::from_index(self.nodes.len());
        self.nodes.push(n);
        self.index.insert(n, id);
        id
    }

    /// `n` inserted through the folding constructors ([`Graph::add`] for `a + b`, …), so
    /// folded as if built afresh.
    pub fn fold(&mut self, n: Node) -> Id {
        match n {
            Node::Const(b) => self.constant(f64::from_bits(b)),
            Node::Input(x) => self.input(x),
            Node::Add(a, b) => self.add(a, b),
            Node::Sub(a, b) => self.sub(a, b),
            Node::Mul(a, b) => self.mul(a, b),
            Node::Neg(a) => self.neg(a),
            Node::Div(a, b) => self.div(a, b),
            Node::Sqrt(a) => self.sqrt(a),
        }
    }

    /// The constant value of a node, if it is one.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }

    fn neg_of(&self, id: Id) -> Option<Id> {
        match self.node(id) {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    /// A constant.
    pub fn constant(&mut self, x: f64) -> Id {
        let x = if x == 0.0 { 0.0 } else { x };
        self.insert(Node::Const(x.to_bits()))
    }

    /// An input leaf.
    pub fn input(&mut self, i: Input) -> Id {
        self.insert(Node::Input(i))
    }

    /// `a + b`, folded.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(x), _) if x == 0.0 => return b,
            (_, Some(y)) if y == 0.0 => return a,
            (_, Some(y)) if y < 0.0 => {
                let c = self.constant(-y);
                return self.sub(a, c);
            }
            (Some(x), _) if x < 0.0 => {
                let c = self.constant(-x);
                return self.sub(b, c);
            }
            _ => {}
        }
        if let Some(y) = self.neg_of(b) {
            return self.sub(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            return self.sub(b, x);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.insert(Node::Add(a, b))
    }

    /// `a − b`, folded.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(0.0);
        }
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (_, Some(y)) if y == 0.0 => return a,
            (Some(x), _) if x == 0.0 => return self.neg(b),
            (_, Some(y)) if y < 0.0 => {
                let c = self.constant(-y);
                return self.add(a, c);
            }
            _ => {}
        }
        if let Some(y) = self.neg_of(b) {
            return self.add(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            let s = self.add(x, b);
            return self.neg(s);
        }
        if self.share_negated {
            if let Some(&r) = self.index.get(&Node::Sub(b, a)) {
                return self.insert(Node::Neg(r));
            }
        }
        self.insert(Node::Sub(a, b))
    }

    /// `a · b`, folded (negative constants and negations are pulled out as a `Neg`).
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) if x == 0.0 => return a,
            (_, Some(y)) if y == 0.0 => return b,
            (Some(x), _) if x == 1.0 => return b,
            (_, Some(y)) if y == 1.0 => return a,
            (Some(x), _) if x < 0.0 => {
                let c = self.constant(-x);
                let m = self.mul(c, b);
                return self.neg(m);
            }
            (_, Some(y)) if y < 0.0 => {
                let c = self.constant(-y);
                let m = self.mul(a, c);
                return self.neg(m);
            }
            _ => {}
        }
        if let Some(x) = self.neg_of(a) {
            let m = self.mul(x, b);
            return self.neg(m);
        }
        if let Some(y) = self.neg_of(b) {
            let m = self.mul(a, y);
            return self.neg(m);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.insert(Node::Mul(a, b))
    }

    /// `−a`, folded.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.insert(Node::Neg(a)),
        }
    }

    /// `a / b`, folded.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) if y != 0.0 => return self.constant(x / y),
            (Some(x), _) if x == 0.0 => return a,
            (_, Some(y)) if y == 1.0 => return a,
            (_, Some(y)) if y != 0.0 => {
                let c = self.constant(1.0 / y);
                return self.mul(a, c);
            }
            _ => {}
        }
        if let Some(y) = self.neg_of(b) {
            let d = self.div(a, y);
            return self.neg(d);
        }
        self.insert(Node::Div(a, b))
    }

    /// `√a`, folded for constants.
    pub fn sqrt(&mut self, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            if x >= 0.0 {
                return self.constant(x.sqrt());
            }
        }
        self.insert(Node::Sqrt(a))
    }

    /// A sum of many nodes (left fold).
    pub fn sum(&mut self, ids: impl IntoIterator<Item = Id>) -> Id {
        let mut acc = self.constant(0.0);
        for id in ids {
            acc = self.add(acc, id);
        }
        acc
    }

    /// A new graph with the nodes needed for `outputs` re-inserted in order (so folded again),
    /// inputs for which `subst` gives a value replaced by that constant; returns it with the
    /// new output ids.
    pub fn substitute(
        &self,
        outputs: &[Id],
        subst: impl Fn(Input) -> Option<f64>,
    ) -> (Graph, Vec<Id>) {
        let live = self.live(outputs);
        let mut g = Graph {
            share_negated: self.share_negated,
            ..Graph::default()
        };
        // A difference read only by a negation is rebuilt reversed, `−(a − b)` as `b − a`
        // (sharing both signs of a difference may have made that negation for a node that is
        // now read nowhere else).
        let uses = self.uses_of(outputs, &live);
        let mut reversed = vec![false; self.nodes.len()];
        for (n, _) in self.nodes.iter().zip(&live).filter(|(_, l)| **l) {
            if let Node::Neg(a) = *n {
                reversed[a.index()] =
                    uses[a.index()] == 1 && matches!(self.nodes[a.index()], Node::Sub(..));
            }
        }
        let mut map: Vec<Id> = vec![Id::UNSET; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            if !live[i] || reversed[i] {
                continue;
            }
            let m = |k: Id| map[k.index()];
            map[i] = match *n {
                Node::Neg(a) if reversed[a.index()] => {
                    let Node::Sub(x, y) = self.nodes[a.index()] else {
                        unreachable!("reversed nodes are differences")
                    };
                    let share = std::mem::replace(&mut g.share_negated, false);
                    let d = g.sub(m(y), m(x));
                    g.share_negated = share;
                    d
                }
                Node::Input(x) => match subst(x) {
                    Some(v) => g.constant(v),
                    None => g.input(x),
                },
                n => g.fold(n.map_children(m)),
            };
        }
        let outs = outputs.iter().map(|&o| map[o.index()]).collect();
        (g, outs)
    }

    /// Partial derivatives of `outputs` with respect to each input of `wrt` (forward mode,
    /// folded as they are built), in a new graph: returns it with `ids[k][o]` = ∂output_o/∂wrt_k.
    pub fn derivatives(&self, outputs: &[Id], wrt: &[Input]) -> (Graph, Vec<Vec<Id>>) {
        self.directional(outputs, wrt.len(), |g, x, k| {
            (x == wrt[k]).then(|| g.constant(1.0))
        })
    }

    /// Directional derivatives of `outputs` in `dirs` directions (forward mode on the DAG,
    /// folded as they are built), in a new graph: `seed(g, x, k)` gives the derivative of input
    /// `x` in direction `k` as a node of `g` (`None`: zero), which is how the chain rule enters
    /// through leaves that are functions of the variables (∂cos θ/∂θ = −sin θ). Returns the
    /// graph with `ids[k][o]` = the derivative of output `o` in direction `k`.
    pub fn directional(
        &self,
        outputs: &[Id],
        dirs: usize,
        mut seed: impl FnMut(&mut Graph, Input, usize) -> Option<Id>,
    ) -> (Graph, Vec<Vec<Id>>) {
        let live = self.live(outputs);
        let mut g = Graph::new();
        let val = g.import_live(self, &live, |g, x| g.input(x));
        let zero = g.constant(0.0);
        let mut all = Vec::with_capacity(dirs);
        for k in 0..dirs {
            let mut d: Vec<Id> = vec![zero; self.nodes.len()];
            for (i, n) in self.nodes.iter().enumerate() {
                if !live[i] {
                    continue;
                }
                let dd = |k: Id| d[k.index()];
                let v = |k: Id| val[k.index()];
                d[i] = match *n {
                    Node::Const(_) => zero,
                    Node::Input(x) => seed(&mut g, x, k).unwrap_or(zero),
                    Node::Add(a, b) => g.add(dd(a), dd(b)),
                    Node::Sub(a, b) => g.sub(dd(a), dd(b)),
                    Node::Mul(a, b) => {
                        let x = g.mul(dd(a), v(b));
                        let y = g.mul(v(a), dd(b));
                        g.add(x, y)
                    }
                    Node::Neg(a) => g.neg(dd(a)),
                    Node::Div(a, b) => {
                        // (a/b)' = a'/b − (a/b)·b'/b
                        let x = g.div(dd(a), v(b));
                        let y = g.div(dd(b), v(b));
                        let z = g.mul(val[i], y);
                        g.sub(x, z)
                    }
                    Node::Sqrt(a) => {
                        let two = g.constant(2.0);
                        let den = g.mul(two, val[i]);
                        g.div(dd(a), den)
                    }
                };
            }
            all.push(outputs.iter().map(|&o| d[o.index()]).collect());
        }
        (g, all)
    }

    /// Inserts the nodes of `other` that `outputs` need into this graph (folded again, shared
    /// with what is already here), each input `x` of `other` replaced by `leaf(self, x)`;
    /// returns the outputs' ids in this graph.
    pub fn import(
        &mut self,
        other: &Graph,
        outputs: &[Id],
        leaf: impl FnMut(&mut Graph, Input) -> Id,
    ) -> Vec<Id> {
        let live = other.live(outputs);
        let map = self.import_live(other, &live, leaf);
        outputs.iter().map(|&o| map[o.index()]).collect()
    }

    /// [`Graph::import`] of the `live` nodes of `other`: the map from its ids to ours
    /// ([`Id::UNSET`] for the others).
    fn import_live(
        &mut self,
        other: &Graph,
        live: &[bool],
        mut leaf: impl FnMut(&mut Graph, Input) -> Id,
    ) -> Vec<Id> {
        let mut map: Vec<Id> = vec![Id::UNSET; other.nodes.len()];
        for (i, n) in other.nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            let m = |k: Id| map[k.index()];
            map[i] = match *n {
                Node::Input(x) => leaf(self, x),
                n => self.fold(n.map_children(m)),
            };
        }
        map
    }

    /// The same outputs with each value's sign chosen to need as few negations as possible:
    /// every node may be stored as its value or as minus its value (a difference the other
    /// way round, a product with a negated constant or of one negated factor, …), which its
    /// users absorb for free (`a + (−b)` is `a − b`, `(−a)·(−b)` is `a·b`, a constant takes
    /// either sign), so a negation is left only where a product's sign, a sum of two negated
    /// terms, a square root's argument or an output cannot absorb it. The signs are chosen by
    /// a local search from "every node as it is", and the count of `+ − × ÷` is unchanged.
    pub fn with_chosen_signs(&self, outputs: &[Id]) -> (Graph, Vec<Id>) {
        let problem = signs::Problem::new(self, outputs);
        let p = problem.search();
        let (g, outs) = signs::rebuild(self, &problem, &p, outputs);
        // Two nodes that are each other's negation (u − v and v − u, both kept without
        // `share_negated`) become one node when one of them is stored negated, so a sum of
        // the two became `x − x` (rejected by clippy::eq_op downstream): fold such graphs
        // once more, through the folding constructors.
        let live = g.live(&outs);
        let degenerate = g
            .nodes
            .iter()
            .enumerate()
            .any(|(i, n)| live[i] && matches!(*n, Node::Sub(a, b) if a == b));
        if degenerate {
            return g.substitute(&outs, |_| None);
        }
        (g, outs)
    }

    /// How many live nodes read each node, an output counting as two readers (so a node read
    /// once is read by one node and is no output).
    pub(crate) fn uses_of(&self, outputs: &[Id], live: &[bool]) -> Vec<u32> {
        let mut uses = vec![0u32; self.nodes.len()];
        for &o in outputs {
            uses[o.index()] += 2;
        }
        for (n, _) in self.nodes.iter().zip(live).filter(|(_, l)| **l) {
            for c in n.children() {
                uses[c.index()] += 1;
            }
        }
        uses
    }

    /// Which nodes must be evaluated to produce `outputs`.
    pub fn live(&self, outputs: &[Id]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for &o in outputs {
            live[o.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if !live[i] {
                continue;
            }
            for c in self.nodes[i].children() {
                live[c.index()] = true;
            }
        }
        live
    }

    /// The operations evaluated for `outputs` (each shared node counted once).
    pub fn count(&self, outputs: &[Id]) -> OpCount {
        let live = self.live(outputs);
        let mut c = OpCount::default();
        for (n, l) in self.nodes.iter().zip(&live) {
            if !l {
                continue;
            }
            match n {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Neg(_) => c.neg += 1,
                Node::Div(..) => c.div += 1,
                Node::Sqrt(_) => c.sqrt += 1,
                Node::Const(_) | Node::Input(_) => {}
            }
        }
        c
    }

    /// Does any node needed for `outputs` read an input matching `pred`?
    pub fn uses(&self, outputs: &[Id], pred: impl Fn(Input) -> bool) -> bool {
        let live = self.live(outputs);
        self.nodes
            .iter()
            .zip(&live)
            .any(|(n, l)| *l && matches!(n, Node::Input(i) if pred(*i)))
    }

    /// Evaluates every node in f64 (straight from the graph, as the emitted code would) and
    /// returns the values of `outputs`.
    pub fn eval(&self, outputs: &[Id], input: &mut impl FnMut(Input) -> f64) -> Vec<f64> {
        let live = self.live(outputs);
        let mut v = vec![0.0f64; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            let g = |k: Id| v[k.index()];
            v[i] = match *n {
                Node::Const(b) => f64::from_bits(b),
                Node::Input(x) => input(x),
                Node::Add(a, b) => g(a) + g(b),
                Node::Sub(a, b) => g(a) - g(b),
                Node::Mul(a, b) => g(a) * g(b),
                Node::Neg(a) => -g(a),
                Node::Div(a, b) => g(a) / g(b),
                Node::Sqrt(a) => g(a).sqrt(),
            };
        }
        outputs.iter().map(|&o| v[o.index()]).collect()
    }
}

/// The number of `+ − × ÷` nodes reachable from a list of roots, kept up to date as the roots
/// change: each node holds the count of its live parents and roots, so a change walks only the
/// nodes that become live or dead. [`LiveOps::set_roots`] gives what a fresh walk from the new
/// roots would count.
#[derive(Debug, Default)]
pub(crate) struct LiveOps {
    refs: Vec<u32>,
    roots: Vec<Id>,
    ops: usize,
    /// The walk's stack, kept between walks.
    stack: Vec<Id>,
}

impl LiveOps {
    /// Makes `roots` the roots (position by position) and returns the live operation count.
    pub(crate) fn set_roots(&mut self, g: &Graph, roots: &[Id]) -> usize {
        self.refs.resize(g.nodes.len(), 0);
        if self.roots.len() != roots.len() {
            for r in std::mem::take(&mut self.roots) {
                self.release(g, r);
            }
            self.roots = vec![Id::UNSET; roots.len()];
        }
        for (p, &new) in roots.iter().enumerate() {
            let old = self.roots[p];
            if old != new {
                // The new root first, so that shared nodes never die and come back.
                self.acquire(g, new);
                if old != Id::UNSET {
                    self.release(g, old);
                }
                self.roots[p] = new;
            }
        }
        self.ops
    }

    fn acquire(&mut self, g: &Graph, id: Id) {
        self.walk(g, id, true);
    }

    fn release(&mut self, g: &Graph, id: Id) {
        self.walk(g, id, false);
    }

    /// One more (`live`) or one fewer reference to `id`: the nodes that become live (or dead)
    /// have their operation counted (or not) and their children followed.
    fn walk(&mut self, g: &Graph, id: Id, live: bool) {
        let mut stack = std::mem::take(&mut self.stack);
        stack.push(id);
        while let Some(id) = stack.pop() {
            let r = &mut self.refs[id.index()];
            let changed = if live {
                *r += 1;
                *r == 1
            } else {
                *r -= 1;
                *r == 0
            };
            if changed {
                match g.node(id) {
                    Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                        if live {
                            self.ops += 1;
                        } else {
                            self.ops -= 1;
                        }
                        stack.push(a);
                        stack.push(b);
                    }
                    Node::Neg(a) | Node::Sqrt(a) => stack.push(a),
                    Node::Const(_) | Node::Input(_) => {}
                }
            }
        }
        self.stack = stack;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The incremental count equals a fresh count after every change of roots, on a random
    /// graph with shared subexpressions.
    #[test]
    fn live_ops_follow_the_roots() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = |k: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % k as u64) as usize
        };
        let mut g = Graph::new();
        let mut ids: Vec<Id> = (0..4).map(|k| g.input(Input::Q(k))).collect();
        for _ in 0..300 {
            let (a, b) = (ids[next(ids.len())], ids[next(ids.len())]);
            let id = match next(6) {
                0 => g.add(a, b),
                1 => g.sub(a, b),
                2 => g.mul(a, b),
                3 => g.div(a, b),
                4 => g.neg(a),
                _ => g.sqrt(a),
            };
            ids.push(id);
        }
        let mut live = LiveOps::default();
        let mut roots: Vec<Id> = (0..6).map(|_| ids[next(ids.len())]).collect();
        for step in 0..200 {
            if step == 100 {
                // A change of length starts afresh.
                roots.push(ids[next(ids.len())]);
            }
            let p = next(roots.len());
            roots[p] = ids[next(ids.len())];
            assert_eq!(
                live.set_roots(&g, &roots),
                g.count(&roots).arith(),
                "step {step}"
            );
        }
    }

    /// Chosen signs keep every output's value and the `+ − × ÷` count, and take the
    /// negations a sign can travel away from: here `−(x·y)` and `−(x·y − z)` as outputs
    /// cost two negations as built, none once `y` is stored as `−y`.
    #[test]
    fn chosen_signs_keep_values_and_drop_negations() {
        let mut g = Graph::new();
        let (a, b, c, d) = (
            g.input(Input::Q(0)),
            g.input(Input::Q(1)),
            g.input(Input::Q(2)),
            g.input(Input::Q(3)),
        );
        let y = g.sub(b, c);
        let xy = g.mul(a, y);
        let o1 = g.neg(xy);
        let s = g.sub(xy, d);
        let o2 = g.neg(s);
        let sq = g.mul(y, y);
        let k = g.constant(2.5);
        let o3 = g.mul(k, o1);
        let o4 = g.add(sq, o3);
        let outs = [o1, o2, o4];
        let before = g.count(&outs);
        let (h, houts) = g.with_chosen_signs(&outs);
        let after = h.count(&houts);
        assert_eq!(after.arith(), before.arith());
        assert!(after.neg < before.neg, "{before:?} → {after:?}");
        assert_eq!(after.neg, 0);
        for x in [[0.3, -1.2, 2.0, 0.7], [-2.0, 0.5, 0.25, -1.5]] {
            let mut input = |i: Input| match i {
                Input::Q(k) => x[k as usize],
                _ => 0.0,
            };
            let want = g.eval(&outs, &mut input);
            let got = h.eval(&houts, &mut input);
            assert_eq!(want, got);
        }
    }

    /// `u − v` and `v − u` are two nodes without `share_negated`; storing the second negated
    /// makes them one, and their sum `x − x` (clippy::eq_op in the generated code): it folds
    /// to zero instead.
    #[test]
    fn chosen_signs_leave_no_difference_of_a_node_with_itself() {
        let mut g = Graph::new();
        let (a, b, c) = (
            g.input(Input::Q(0)),
            g.input(Input::Q(1)),
            g.input(Input::Q(2)),
        );
        let (d1, d2) = (g.sub(a, b), g.sub(b, a));
        assert_ne!(d1, d2);
        let s = g.add(d1, d2);
        let o1 = g.mul(c, s);
        // −(v − u)·u: stored as (u − v)·u, without a negation, once v − u is stored negated.
        let p = g.mul(d2, a);
        let o2 = g.neg(p);
        let outs = [o1, o2, d1];
        let before = g.count(&outs);
        let (h, houts) = g.with_chosen_signs(&outs);
        let live = h.live(&houts);
        for (i, n) in h.nodes().iter().enumerate() {
            assert!(
                !(live[i] && matches!(*n, Node::Sub(x, y) if x == y)),
                "x − x at node {i}"
            );
        }
        assert_eq!(h.as_const(houts[0]), Some(0.0));
        assert!(h.count(&houts).arith() < before.arith());
        let mut input = |i: Input| match i {
            Input::Q(k) => [0.3, -1.2, 2.0][k as usize],
            _ => 0.0,
        };
        assert_eq!(h.eval(&houts, &mut input), g.eval(&outs, &mut input));
    }

    /// With both signs of a difference shared, `b − a` is `−(a − b)` while `a − b` exists; once
    /// `a − b` is read by nothing else, `substitute` writes the difference the other way round
    /// instead of a negation.
    #[test]
    fn a_negated_difference_read_once_is_reversed() {
        let mut g = Graph::sharing_negated_differences();
        let (a, b, c) = (
            g.input(Input::Qd(0)),
            g.input(Input::Qd(1)),
            g.input(Input::Qd(2)),
        );
        let ab = g.sub(a, b);
        let ba = g.sub(b, a);
        assert_eq!(g.node(ba), Node::Neg(ab));
        // Both signs read: one subtraction and one negation stay.
        let (h, outs) = g.substitute(&[ab, ba], |_| None);
        let n = h.count(&outs);
        assert_eq!((n.add, n.neg), (1, 1));
        // Only b − a read: a subtraction, no negation.
        let y = g.mul(c, c);
        let (h, outs) = g.substitute(&[ba, y], |_| None);
        let n = h.count(&outs);
        assert_eq!((n.add, n.mul, n.neg), (1, 1, 0));
        let x = h.eval(&outs, &mut |i| match i {
            Input::Qd(k) => [2.0, 5.0, 3.0][k as usize],
            _ => 0.0,
        });
        assert_eq!(x, vec![3.0, 9.0]);
    }

    #[test]
    fn folding_and_sharing() {
        let mut g = Graph::new();
        let x = g.input(Input::Qd(0));
        let y = g.input(Input::Qd(1));
        let one = g.constant(1.0);
        let zero = g.constant(0.0);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.add(x, zero), x);
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b);
        let m = g.constant(-2.0);
        let t = g.mul(m, x); // −(2x)
        let s = g.add(y, t); // y − 2x
        assert!(matches!(g.node(s), Node::Sub(..)));
        let ops = g.count(&[s]);
        assert_eq!((ops.mul, ops.add, ops.neg), (1, 1, 0));
        let v = g.eval(&[s], &mut |i| if i == Input::Qd(0) { 3.0 } else { 5.0 });
        assert_eq!(v, vec![-1.0]);
    }
}
