//! What every emitter shares when it writes a function's graph as straight-line text: where
//! each node goes ([`Slots`]: inlined into its only user, or stored in a slot of the scratch
//! array `v`) and the expression of a node with the fewest parentheses ([`render`]), the
//! language's spelling of literals, inputs and square roots given by a [`Spelling`]. The Rust
//! emitter (`emit/`) and the C emitter (`emit_c/`) write the same operations in the same order
//! from it, so their outputs agree to the last bit where the compilers do not contract.

use super::graph::{Graph, Id, Input, Node};
use super::Function;

/// The largest number of shared values a generated function computes in one piece (see the
/// emitters' bodies: the Rust `Emitter::body`, the C `CEmitter::body`).
pub(crate) const PART_SLOTS: usize = 2048;

/// Functions with more shared values than this are cut into parts of [`SMALL_PART_SLOTS`]:
/// the optimiser's time grows faster than a part's length (Romeo's floating module, 31 joints:
/// 145 s of rustc CPU at parts of 2048, 63 s at 256), while in functions this long the values
/// go through memory anyway (Solo-12's, all below it, keep their parts).
pub(crate) const LARGE_SLOTS: usize = 8192;

/// The part length of functions above [`LARGE_SLOTS`].
pub(crate) const SMALL_PART_SLOTS: usize = 256;

/// The part length of a function with `slots` shared values.
pub(crate) fn part_slots(slots: usize) -> usize {
    if slots > LARGE_SLOTS {
        SMALL_PART_SLOTS
    } else {
        PART_SLOTS
    }
}

/// Where each node of a function's graph goes in the emitted body: inlined into its only user
/// (up to a small depth), or stored in slot `k` of the scratch array `v`.
pub(crate) struct Slots {
    /// The nodes the outputs need.
    pub(crate) live: Vec<bool>,
    pub(crate) inline: Vec<bool>,
    /// The slot of each stored node (`usize::MAX` for the others).
    pub(crate) slot: Vec<usize>,
    /// The number of slots.
    pub(crate) count: usize,
}

impl Slots {
    pub(crate) fn of(f: &Function) -> Slots {
        const MAX_DEPTH: usize = 6;
        let g = &f.graph;
        let live = g.live(&f.outputs);
        let nodes = g.nodes();
        let mut uses = vec![0usize; nodes.len()];
        for &o in &f.outputs {
            uses[o.index()] += 1;
        }
        for (i, n) in nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            for c in n.children() {
                uses[c.index()] += 1;
            }
        }
        // Which compound nodes are inlined, and the depth of the inlined expression.
        let mut inline = vec![false; nodes.len()];
        let mut depth = vec![0usize; nodes.len()];
        let mut slot = vec![usize::MAX; nodes.len()];
        let mut slots = 0usize;
        for (i, n) in nodes.iter().enumerate() {
            if !live[i] || matches!(n, Node::Const(_) | Node::Input(_)) {
                continue;
            }
            let d = |k: Id| {
                if inline[k.index()] {
                    depth[k.index()]
                } else {
                    0
                }
            };
            let dd = 1 + n.children().map(d).max().unwrap_or(0);
            depth[i] = dd;
            if uses[i] == 1 && dd <= MAX_DEPTH {
                inline[i] = true;
            } else {
                slot[i] = slots;
                slots += 1;
            }
        }
        Slots {
            live,
            inline,
            slot,
            count: slots,
        }
    }
}

/// How a language writes the leaves and calls of an expression (see [`render`]).
pub(crate) trait Spelling {
    /// A constant: its literal (a negative one with a separate `-` in front).
    fn lit(&self, x: f64) -> String;
    /// An input (a trig table entry, a joint rate, a parameter field, …).
    fn input(&self, i: Input) -> String;
    /// Whether a product used only by a sum is written `fma(x, y, c)`.
    fn fma(&self) -> bool {
        false
    }
    /// The square root of an argument, which `arg(min)` writes parenthesised where its
    /// precedence is below `min`.
    fn sqrt(&self, arg: &dyn Fn(u8) -> String) -> String;
    /// The stored value of slot `k` (`v[k]`, the scratch array's entry).
    fn slot(&self, k: usize) -> String {
        format!("v[{k}]")
    }
}

/// The expression of node `id` (of a stored node: its slot `v[k]`, unless `top`), with its
/// precedence: 1 = + −, 2 = × ÷, 3 = unary −, 4 = atom. Each operator stands apart from its
/// neighbours (`a - - b`, never `a--b`), which both languages read alike.
pub(crate) fn render(sp: &dyn Spelling, g: &Graph, s: &Slots, id: Id, top: bool) -> (String, u8) {
    let n = g.node(id);
    match n {
        Node::Const(b) => {
            let x = f64::from_bits(b);
            return (sp.lit(x), if x < 0.0 { 3 } else { 4 });
        }
        Node::Input(x) => return (sp.input(x), 4),
        _ => {}
    }
    if !top && !s.inline[id.index()] {
        return (sp.slot(s.slot[id.index()]), 4);
    }
    let child = |c: Id, min: u8| -> String {
        let (t, p) = render(sp, g, s, c, false);
        if p < min {
            format!("({t})")
        } else {
            t
        }
    };
    // A product used only here, as fma's factors.
    let product = |k: Id| match g.node(k) {
        Node::Mul(x, y) if sp.fma() && s.inline[k.index()] => Some((x, y)),
        _ => None,
    };
    match n {
        Node::Add(a, b) if product(b).or(product(a)).is_some() => {
            let ((x, y), c) = match product(b) {
                Some(xy) => (xy, a),
                None => (product(a).expect("checked"), b),
            };
            let (x, y, c) = (child(x, 0), child(y, 0), child(c, 0));
            (format!("fma({x}, {y}, {c})"), 4)
        }
        Node::Sub(a, b) if product(b).or(product(a)).is_some() => {
            // −k as an argument: a constant's literal of the other sign, a negation's operand
            // (never `- -x`, which rustfmt writes `--x`), else `- k`.
            let negated = |k: Id| match g.node(k) {
                Node::Const(bits) => sp.lit(-f64::from_bits(bits)),
                Node::Neg(x) if s.inline[k.index()] => child(x, 0),
                _ => format!("- {}", child(k, 3)),
            };
            // a − x·y = fma(−x, y, a); x·y − b = fma(x, y, −b).
            if let Some((x, y)) = product(b) {
                let (x, y, c) = (negated(x), child(y, 0), child(a, 0));
                (format!("fma({x}, {y}, {c})"), 4)
            } else {
                let (x, y) = product(a).expect("checked");
                let (x, y, c) = (child(x, 0), child(y, 0), negated(b));
                (format!("fma({x}, {y}, {c})"), 4)
            }
        }
        Node::Add(a, b) => {
            let (a, b) = (child(a, 1), child(b, 2));
            (format!("{a} + {b}"), 1)
        }
        Node::Sub(a, b) => {
            let (a, b) = (child(a, 1), child(b, 2));
            (format!("{a} - {b}"), 1)
        }
        Node::Mul(a, b) => {
            let (a, b) = if g.as_const(b).is_some() {
                (b, a)
            } else {
                (a, b)
            };
            let (a, b) = (child(a, 2), child(b, 3));
            (format!("{a} * {b}"), 2)
        }
        Node::Div(a, b) => {
            let (a, b) = (child(a, 2), child(b, 3));
            (format!("{a} / {b}"), 2)
        }
        Node::Neg(a) => {
            let a = child(a, 3);
            (format!("- {a}"), 3)
        }
        Node::Sqrt(a) => (sp.sqrt(&|min| child(a, min)), 4),
        Node::Const(_) | Node::Input(_) => unreachable!("handled above"),
    }
}

/// The slots that the expression of node `id` reads (as [`render`] writes it), pushed to `out`.
pub(crate) fn slots_read(g: &Graph, s: &Slots, id: Id, top: bool, out: &mut Vec<usize>) {
    let n = g.node(id);
    if matches!(n, Node::Const(_) | Node::Input(_)) {
        return;
    }
    if !top && !s.inline[id.index()] {
        out.push(s.slot[id.index()]);
        return;
    }
    for c in n.children() {
        slots_read(g, s, c, false, out);
    }
}
