//! Latency: the critical path of a graph (the longest chain of dependent operations), and sums
//! re-associated to shorten it ([`Graph::balanced`]).
//!
//! The recursions build their sums in the order of the algorithm (the child's force first, then
//! this link's terms), so a value that waits for the whole chain of links above it is often
//! added first and every shallow term after it waits too. A sum read once by another sum is
//! one n-ary sum; rebuilt by always adding the two shallowest terms first (Huffman's rule, which
//! minimises the depth of the result), the deepest term is added last, one step after it is
//! ready. The operation count does not change (n terms take n − 1 additions or subtractions
//! either way, and the rebuilt sum ends in a negation only where every term is subtracted,
//! where the original has one too).

use super::{Graph, Id, Node};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The steps a node adds to the critical path: one per `+ − × ÷ √`; a negation none (the
/// emitted code absorbs most of them into a subtraction), inputs and constants none.
fn step(n: Node) -> usize {
    match n {
        Node::Add(..) | Node::Sub(..) | Node::Mul(..) | Node::Div(..) | Node::Sqrt(_) => 1,
        Node::Neg(_) | Node::Const(_) | Node::Input(_) => 0,
    }
}

impl Graph {
    /// The depth of every node: the longest chain of dependent `+ − × ÷ √` from the inputs to
    /// it (negations free).
    fn depths(&self) -> Vec<usize> {
        let mut d = vec![0usize; self.nodes.len()];
        for (i, &n) in self.nodes.iter().enumerate() {
            d[i] = n.children().map(|c| d[c.index()]).max().unwrap_or(0) + step(n);
        }
        d
    }

    /// The critical path of `outputs`: the longest chain of dependent `+ − × ÷ √` from an
    /// input to an output (negations counted free). With unbounded parallel units it is the
    /// time of the evaluation in operations; on a CPU it bounds the latency from below.
    pub fn critical_path(&self, outputs: &[Id]) -> usize {
        let d = self.depths();
        outputs.iter().map(|o| d[o.index()]).max().unwrap_or(0)
    }

    /// The same outputs with every sum re-associated for the shortest critical path: each sum
    /// of sums read only by it (through `+`, `−` and negations) flattened into signed terms and
    /// rebuilt by adding the two shallowest first. Values change by rounding only; the
    /// operation count does not grow.
    pub fn balanced(&self, outputs: &[Id]) -> (Graph, Vec<Id>) {
        let live = self.live(outputs);
        let uses = self.uses_of(outputs, &live);
        let is_sum = |n: Node| matches!(n, Node::Add(..) | Node::Sub(..) | Node::Neg(_));
        // A sum node read once, by a sum: part of its reader's n-ary sum.
        let mut absorbed = vec![false; self.nodes.len()];
        for (n, _) in self.nodes.iter().zip(&live).filter(|(_, l)| **l) {
            if is_sum(*n) {
                for c in n.children() {
                    absorbed[c.index()] = uses[c.index()] == 1 && is_sum(self.node(c));
                }
            }
        }
        let mut g = Graph {
            share_negated: self.share_negated,
            ..Graph::default()
        };
        let mut depth: Vec<usize> = Vec::new();
        let mut map = vec![Id::UNSET; self.nodes.len()];
        let mut terms = Vec::new();
        for (i, &n) in self.nodes.iter().enumerate() {
            if !live[i] || absorbed[i] {
                continue;
            }
            let id = if is_sum(n) {
                terms.clear();
                self.flatten(Id::from_index(i), &absorbed, &mut terms);
                g.huffman(&terms, &map, &mut depth)
            } else {
                g.fold_tracked(n.map_children(|k| map[k.index()]), &mut depth)
            };
            map[i] = id;
        }
        let outs = outputs.iter().map(|&o| map[o.index()]).collect();
        (g, outs)
    }

    /// The signed terms of the n-ary sum rooted at `id` (`true`: subtracted).
    fn flatten(&self, id: Id, absorbed: &[bool], out: &mut Vec<(Id, bool)>) {
        // An explicit stack: a sum may have thousands of terms.
        let mut stack = vec![(id, false)];
        while let Some((id, neg)) = stack.pop() {
            let parts = match self.node(id) {
                Node::Add(a, b) => [Some((a, neg)), Some((b, neg))],
                Node::Sub(a, b) => [Some((a, neg)), Some((b, !neg))],
                Node::Neg(a) => [Some((a, !neg)), None],
                _ => unreachable!("flatten expands sums"),
            };
            for (c, s) in parts.into_iter().flatten() {
                if absorbed[c.index()] {
                    stack.push((c, s));
                } else {
                    out.push((c, s));
                }
            }
        }
    }

    /// The signed terms (ids of `self`'s source graph mapped by `map`) summed two shallowest
    /// first; ties are taken in the terms' order, so the result is deterministic.
    fn huffman(&mut self, terms: &[(Id, bool)], map: &[Id], depth: &mut Vec<usize>) -> Id {
        let mut heap: BinaryHeap<Reverse<(usize, usize, Id, bool)>> = terms
            .iter()
            .enumerate()
            .map(|(k, &(t, neg))| {
                let id = map[t.index()];
                Reverse((depth[id.index()], k, id, neg))
            })
            .collect();
        let mut seq = terms.len();
        loop {
            let Reverse((da, _, a, na)) = heap.pop().expect("a sum has terms");
            let Some(Reverse((db, _, b, nb))) = heap.pop() else {
                return if na {
                    self.fold_tracked(Node::Neg(a), depth)
                } else {
                    a
                };
            };
            // b is the deeper (or as deep) term.
            let (node, neg) = match (na, nb) {
                (false, false) => (Node::Add(b, a), false),
                (true, true) => (Node::Add(b, a), true),
                (false, true) => (Node::Sub(a, b), false),
                (true, false) => (Node::Sub(b, a), false),
            };
            let id = self.fold_tracked(node, depth);
            heap.push(Reverse((da.max(db) + 1, seq, id, neg)));
            seq += 1;
        }
    }

    /// [`Graph::fold`], keeping `depth` (indexed by node) up to date.
    fn fold_tracked(&mut self, n: Node, depth: &mut Vec<usize>) -> Id {
        let id = self.fold(n);
        for k in depth.len()..self.nodes.len() {
            let m = self.nodes[k];
            let d = m.children().map(|c| depth[c.index()]).max().unwrap_or(0) + step(m);
            depth.push(d);
        }
        id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Input;

    fn q(g: &mut Graph, i: u32) -> Id {
        g.input(Input::Qd(i))
    }

    /// A deep term added first is added last after balancing: ((((d + a) + b) + c) + e) with
    /// d four steps deep has depth 8; balanced, 5 (d ready at 4, the shallow sum at 3).
    #[test]
    fn the_deep_term_is_added_last() {
        let mut g = Graph::new();
        let x = q(&mut g, 0);
        let mut d = x;
        for _ in 0..4 {
            d = g.mul(d, x);
        }
        let (a, b, c, e) = (q(&mut g, 1), q(&mut g, 2), q(&mut g, 3), q(&mut g, 4));
        let s1 = g.add(d, a);
        let s2 = g.sub(s1, b);
        let s3 = g.add(s2, c);
        let s4 = g.sub(s3, e);
        assert_eq!(g.critical_path(&[s4]), 8);
        let (h, outs) = g.balanced(&[s4]);
        assert_eq!(h.critical_path(&outs), 5);
        assert_eq!(h.count(&outs), g.count(&[s4]));
        let val = |g: &Graph, o: Id| {
            g.eval(&[o], &mut |i| match i {
                Input::Qd(k) => [1.1, 0.3, -0.7, 2.5, 0.9][k as usize],
                _ => 0.0,
            })[0]
        };
        assert!((val(&h, outs[0]) - val(&g, s4)).abs() < 1e-12);
    }

    /// A shared sum is a term, not flattened (it is computed once), and the signs survive:
    /// −(a − b) − (c + d) with both parts read once.
    #[test]
    fn shared_sums_stay_and_signs_survive() {
        let mut g = Graph::new();
        let (a, b, c, d) = (q(&mut g, 0), q(&mut g, 1), q(&mut g, 2), q(&mut g, 3));
        let shared = g.add(a, b);
        let ab = g.sub(a, b);
        let n = g.neg(ab);
        let cd = g.add(c, d);
        let s = g.sub(n, cd);
        let t = g.mul(shared, c);
        let u = g.add(shared, d);
        let outs = [s, t, u];
        let (h, ho) = g.balanced(&outs);
        let input = |i: Input| match i {
            Input::Qd(k) => [0.5, -1.25, 3.0, 0.125][k as usize],
            _ => 0.0,
        };
        assert_eq!(h.eval(&ho, &mut { input }), g.eval(&outs, &mut { input }));
        assert!(h.count(&ho).arith() <= g.count(&outs).arith());
        assert!(h.count(&ho).neg <= g.count(&outs).neg);
    }
}
