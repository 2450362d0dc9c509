//! A graph's live outputs compiled to straight-line code: the numeric faces that evaluate the
//! same graph many times (identification's Y_b at every sample, the `simulate` interpreter at
//! every step) compile it once and run it over a reused buffer, instead of walking the graph
//! at each call as [`Graph::eval`] does.
//!
//! The values of a run are laid out as constants, then leaves (each read from the caller's
//! flat input vector at the slot the leaf mapping gave it), then one value per operation in
//! graph order: [`Program::run`] computes exactly what [`Graph::eval`] computes, operation by
//! operation, so the results are bit-identical.

use super::graph::{Graph, Id, Input, Node};
use crate::error::{Error, Result};

/// One instruction: its value from earlier values.
#[derive(Clone, Copy, Debug)]
enum Op {
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Neg(u32),
    Div(u32, u32),
    Sqrt(u32),
}

/// c[0]·v[a]·v[b] + c[1]·v[a] + c[2]·v[b].
#[derive(Clone, Copy, Debug)]
struct Bilinear {
    a: u32,
    b: u32,
    c: [f64; 3],
}

/// The live part of a graph for a list of outputs, as straight-line code
/// ([`Program::compile`], [`Program::run`]).
#[derive(Clone, Debug)]
pub struct Program {
    /// Values 0..consts.len() are constants, then one per leaf, then one per op.
    consts: Vec<f64>,
    /// The input slot of each leaf.
    leaves: Vec<u32>,
    ops: Vec<Op>,
    /// `ops` as c0·a·b + c1·a + c2·b, when none is a division or a square root.
    bilinear: Option<Vec<Bilinear>>,
    /// The value of each output.
    outs: Vec<u32>,
    /// One more than the largest input slot read (0 when none is).
    inputs: usize,
}

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

impl Program {
    /// Compiles the nodes of `g` that `outputs` need. `slot` maps each input leaf to its index
    /// in the input vector of [`Program::run`] (an error for an input the caller does not
    /// provide, returned as it is).
    ///
    /// # Errors
    /// The errors of `slot`; [`Error::Internal`] for a graph whose children do not precede
    /// their parents, or an output that is not a node.
    pub fn compile(
        g: &Graph,
        outputs: &[Id],
        mut slot: impl FnMut(Input) -> Result<usize>,
    ) -> Result<Program> {
        if outputs.iter().any(|o| o.index() >= g.nodes().len()) {
            return Err(Error::Internal("output not live".into()));
        }
        let live = g.live(outputs);
        let nodes = g.nodes();
        // Slots: constants first, then leaves, then the operations in graph order.
        let mut at = vec![u32::MAX; nodes.len()];
        let (mut consts, mut leaves) = (Vec::new(), Vec::new());
        for (i, node) in nodes.iter().enumerate() {
            if live[i] {
                if let Node::Const(b) = node {
                    at[i] = to_u32(consts.len());
                    consts.push(f64::from_bits(*b));
                }
            }
        }
        let mut inputs = 0;
        for (i, node) in nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            if let Node::Input(inp) = *node {
                let s = slot(inp)?;
                inputs = inputs.max(s + 1);
                at[i] = to_u32(consts.len() + leaves.len());
                leaves.push(to_u32(s));
            }
        }
        let base_slot = consts.len() + leaves.len();
        let mut ops = Vec::new();
        for (i, node) in nodes.iter().enumerate() {
            if !live[i] || matches!(node, Node::Const(_) | Node::Input(_)) {
                continue;
            }
            let a = |k: Id| -> Result<u32> {
                match at.get(k.index()) {
                    Some(&x) if x != u32::MAX => Ok(x),
                    _ => Err(Error::Internal("graph not in order".into())),
                }
            };
            let op = match *node {
                Node::Add(x, y) => Op::Add(a(x)?, a(y)?),
                Node::Sub(x, y) => Op::Sub(a(x)?, a(y)?),
                Node::Mul(x, y) => Op::Mul(a(x)?, a(y)?),
                Node::Neg(x) => Op::Neg(a(x)?),
                Node::Div(x, y) => Op::Div(a(x)?, a(y)?),
                Node::Sqrt(x) => Op::Sqrt(a(x)?),
                Node::Const(_) | Node::Input(_) => continue,
            };
            at[i] = to_u32(base_slot + ops.len());
            ops.push(op);
        }
        let outs = outputs
            .iter()
            .map(|&o| match at.get(o.index()) {
                Some(&x) if x != u32::MAX => Ok(x),
                _ => Err(Error::Internal("output not live".into())),
            })
            .collect::<Result<Vec<u32>>>()?;
        let bilinear = ops.iter().map(|op| bilinear(*op)).collect();
        Ok(Program {
            consts,
            leaves,
            ops,
            bilinear,
            outs,
            inputs,
        })
    }

    /// Number of outputs (the length of `out` in [`Program::run`]).
    pub fn outputs(&self) -> usize {
        self.outs.len()
    }

    /// Number of input slots read: the input vector of [`Program::run`] must be at least
    /// this long.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The input slots the program reads, once per leaf.
    pub fn slots(&self) -> impl Iterator<Item = usize> + '_ {
        self.leaves.iter().map(|&s| s as usize)
    }

    /// Number of operations (`+ − × ÷ √` and negations) evaluated per run.
    pub fn ops(&self) -> usize {
        self.ops.len()
    }

    /// Fills the buffer: constants and leaves; returns the index of the first operation.
    fn load(&self, inputs: &[f64], vals: &mut Vec<f64>) -> usize {
        let (nc, nl) = (self.consts.len(), self.leaves.len());
        let total = nc + nl + self.ops.len();
        if vals.len() != total {
            vals.clear();
            vals.resize(total, 0.0);
        }
        vals[..nc].copy_from_slice(&self.consts);
        for (v, &s) in vals[nc..nc + nl].iter_mut().zip(&self.leaves) {
            *v = inputs[s as usize];
        }
        nc + nl
    }

    /// Evaluates the outputs into `out` (as long as [`Program::outputs`]) from `inputs` (at
    /// least [`Program::inputs`] long); `vals` is scratch, reused between runs. The values
    /// are those of [`Graph::eval`], bit for bit.
    ///
    /// # Panics
    /// When `inputs` is shorter than [`Program::inputs`].
    pub fn run(&self, inputs: &[f64], vals: &mut Vec<f64>, out: &mut [f64]) {
        let first = self.load(inputs, vals);
        self.run_ops(vals, first);
        self.store(vals, out);
    }

    /// [`Program::run`] for a hot loop: when the program has no division and no square root,
    /// every operation is evaluated as c0·a·b + c1·a + c2·b, without a branch per operation
    /// (a mispredicted branch costs more than the arithmetic). The values are those of
    /// [`Program::run`] except that a zero may have the other sign, and an infinite operand
    /// gives NaN (inf·0) where a plain operation could give ±inf: an overflow still ends as a
    /// non-finite value.
    ///
    /// # Panics
    /// As [`Program::run`].
    pub fn run_branchless(&self, inputs: &[f64], vals: &mut Vec<f64>, out: &mut [f64]) {
        let first = self.load(inputs, vals);
        match &self.bilinear {
            Some(lin) => {
                for (k, op) in lin.iter().enumerate() {
                    let (a, b) = (vals[op.a as usize], vals[op.b as usize]);
                    vals[first + k] = op.c[0] * a * b + op.c[1] * a + op.c[2] * b;
                }
            }
            None => self.run_ops(vals, first),
        }
        self.store(vals, out);
    }

    /// [`Program::run`] for `L` states at once (structure of arrays: lane `l` of every value
    /// is state `l`): each instruction is applied to the `L` lanes before the next one, so the
    /// cost of decoding it is shared and the lanes' arithmetic vectorises. `inputs[s][l]` is
    /// input slot `s` of state `l` (at least [`Program::inputs`] slots), `out[o][l]` receives
    /// output `o` (as long as [`Program::outputs`]); `vals` is scratch, reused between runs.
    /// Every lane's values are those of [`Program::run`] on that state, bit for bit.
    ///
    /// # Panics
    /// When `inputs` is shorter than [`Program::inputs`].
    pub fn run_lanes<const L: usize>(
        &self,
        inputs: &[[f64; L]],
        vals: &mut Vec<[f64; L]>,
        out: &mut [[f64; L]],
    ) {
        let (nc, nl) = (self.consts.len(), self.leaves.len());
        let first = nc + nl;
        let total = first + self.ops.len();
        if vals.len() != total {
            vals.clear();
            vals.resize(total, [0.0; L]);
        }
        for (v, &c) in vals[..nc].iter_mut().zip(&self.consts) {
            *v = [c; L];
        }
        for (v, &s) in vals[nc..first].iter_mut().zip(&self.leaves) {
            *v = inputs[s as usize];
        }
        for (k, op) in self.ops.iter().enumerate() {
            // The operands precede the result: read them from `done`, write it in place.
            let (done, rest) = vals.split_at_mut(first + k);
            let x = &mut rest[0];
            let v = |j: u32| &done[j as usize];
            match *op {
                Op::Add(a, b) => {
                    let (a, b) = (v(a), v(b));
                    for l in 0..L {
                        x[l] = a[l] + b[l];
                    }
                }
                Op::Sub(a, b) => {
                    let (a, b) = (v(a), v(b));
                    for l in 0..L {
                        x[l] = a[l] - b[l];
                    }
                }
                Op::Mul(a, b) => {
                    let (a, b) = (v(a), v(b));
                    for l in 0..L {
                        x[l] = a[l] * b[l];
                    }
                }
                Op::Neg(a) => {
                    let a = v(a);
                    for l in 0..L {
                        x[l] = -a[l];
                    }
                }
                Op::Div(a, b) => {
                    let (a, b) = (v(a), v(b));
                    for l in 0..L {
                        x[l] = a[l] / b[l];
                    }
                }
                Op::Sqrt(a) => {
                    let a = v(a);
                    for l in 0..L {
                        x[l] = a[l].sqrt();
                    }
                }
            }
        }
        for (o, &k) in out.iter_mut().zip(&self.outs) {
            *o = vals[k as usize];
        }
    }

    fn run_ops(&self, vals: &mut [f64], first: usize) {
        for (k, op) in self.ops.iter().enumerate() {
            let v = |j: u32| vals[j as usize];
            let x = match *op {
                Op::Add(a, b) => v(a) + v(b),
                Op::Sub(a, b) => v(a) - v(b),
                Op::Mul(a, b) => v(a) * v(b),
                Op::Neg(a) => -v(a),
                Op::Div(a, b) => v(a) / v(b),
                Op::Sqrt(a) => v(a).sqrt(),
            };
            vals[first + k] = x;
        }
    }

    fn store(&self, vals: &[f64], out: &mut [f64]) {
        for (o, &k) in out.iter_mut().zip(&self.outs) {
            *o = vals[k as usize];
        }
    }
}

/// `op` as c0·a·b + c1·a + c2·b, if it is one.
fn bilinear(op: Op) -> Option<Bilinear> {
    let (a, b, c) = match op {
        Op::Add(a, b) => (a, b, [0.0, 1.0, 1.0]),
        Op::Sub(a, b) => (a, b, [0.0, 1.0, -1.0]),
        Op::Mul(a, b) => (a, b, [1.0, 0.0, 0.0]),
        Op::Neg(a) => (a, a, [0.0, -1.0, 0.0]),
        Op::Div(..) | Op::Sqrt(_) => return None,
    };
    Some(Bilinear { a, b, c })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_as_the_graph_evaluates() {
        let mut g = Graph::new();
        let (x, y) = (g.input(Input::Q(0)), g.input(Input::Qd(1)));
        let c = g.constant(2.5);
        let s = g.add(x, c);
        let p = g.mul(s, y);
        let d = g.sub(p, x);
        let r = g.sqrt(d);
        let q = g.div(r, y);
        let n = g.neg(q);
        let outs = [n, p, c];
        let prog = Program::compile(&g, &outs, |i| match i {
            Input::Q(0) => Ok(1),
            Input::Qd(1) => Ok(0),
            other => Err(Error::Internal(format!("unexpected input {other:?}"))),
        })
        .unwrap();
        assert_eq!((prog.outputs(), prog.inputs()), (3, 2));
        let (mut vals, mut out) = (Vec::new(), [0.0; 3]);
        for (xv, yv) in [(0.3, 1.7), (-2.0, 0.1), (4.0, -3.0)] {
            let want = g.eval(&outs, &mut |i| if i == Input::Q(0) { xv } else { yv });
            prog.run(&[yv, xv], &mut vals, &mut out);
            assert_eq!(
                want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                out.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
        }
        assert!(Program::compile(&g, &outs, |_| Err(Error::Internal("no".into()))).is_err());
    }

    /// Each lane of `run_lanes` is `run` on that lane's state, bit for bit (a division and a
    /// square root included, and a lane whose value is not finite).
    #[test]
    fn lanes_run_as_single_states() {
        let mut g = Graph::new();
        let (x, y) = (g.input(Input::Q(0)), g.input(Input::Qd(0)));
        let c = g.constant(0.7);
        let p = g.mul(x, y);
        let s = g.sub(p, c);
        let r = g.sqrt(s);
        let d = g.div(r, x);
        let n = g.neg(d);
        let a = g.add(n, y);
        let outs = [a, p, c];
        let prog = Program::compile(&g, &outs, |i| match i {
            Input::Q(0) => Ok(0),
            _ => Ok(1),
        })
        .unwrap();
        let states = [(1.5, 2.0), (3.0, 4.0), (-2.0, -1.0), (0.5, 1.0)];
        let inputs = [states.map(|s| s.0), states.map(|s| s.1)];
        let (mut vals, mut out) = (Vec::new(), [[0.0; 4]; 3]);
        prog.run_lanes(&inputs, &mut vals, &mut out);
        let mut one = [0.0; 3];
        for (l, s) in states.iter().enumerate() {
            prog.run(&[s.0, s.1], &mut Vec::new(), &mut one);
            for o in 0..3 {
                if l < 3 {
                    assert_eq!(one[o].to_bits(), out[o][l].to_bits(), "lane {l} output {o}");
                }
            }
        }
        assert!(out[0][3].is_nan());
    }
}
