//! The batched interpreter: a compiled function evaluated over many states, a block of
//! [`LANES`] states per instruction ([`Program::run_lanes`]), the blocks shared among threads.

use dyngen::ir::graph::{Graph, Id, Input};
use dyngen::ir::{Arg as Kind, Lowered, Program};
use dyngen::Result;

/// States per block: each instruction is decoded once per block.
pub(crate) const LANES: usize = 8;

/// Where the inputs sit in a program's input vector: kind k (cos θ, sin θ, q, q̇, q̈, sgn q̇,
/// τ) of joint j at `k·n + j`, a zero at `7n`, then π (p values), then the `Params` fields.
fn slot(i: Input, n: usize, p: usize) -> usize {
    match i {
        Input::Pi(k) if (k as usize) < p => 7 * n + 1 + k as usize,
        Input::Param(k) => 7 * n + 1 + p + k as usize,
        other => match other.joint_slot() {
            Some((kind, j)) if (j as usize) < n => kind * n + j as usize,
            _ => 7 * n,
        },
    }
}

/// A function of the model compiled, with what it reads.
#[derive(Clone, Debug)]
pub(crate) struct Compiled {
    prog: Program,
    /// The joints whose cos θ or sin θ is read.
    trig: Vec<usize>,
    /// Is sgn q̇ read?
    sgn: bool,
    /// The length of the input vector.
    width: usize,
}

impl Compiled {
    /// Compiles `outputs` of `graph` (a function of `l`).
    pub(crate) fn new(l: &Lowered, graph: &Graph, outputs: &[Id]) -> Result<Compiled> {
        let (n, p) = (l.n, l.p);
        let prog = Program::compile(graph, outputs, |i| Ok(slot(i, n, p)))?;
        let mut trig: Vec<usize> = prog.slots().filter(|&s| s < 2 * n).map(|s| s % n).collect();
        trig.sort_unstable();
        trig.dedup();
        let sgn = prog.slots().any(|s| (5 * n..6 * n).contains(&s));
        let width = (7 * n + 1 + p + l.params.len()).max(prog.inputs());
        Ok(Compiled {
            prog,
            trig,
            sgn,
            width,
        })
    }

    /// Number of outputs per state.
    pub(crate) fn outputs(&self) -> usize {
        self.prog.outputs()
    }
}

/// One argument of a batch: `width` values per state, states one after the other.
pub(crate) struct Arg<'a> {
    pub(crate) kind: Kind,
    pub(crate) data: &'a [f64],
    pub(crate) width: usize,
}

/// A value that is not finite: argument `arg`, state `state`, entry `index`.
#[derive(Debug)]
pub(crate) struct NotFinite {
    pub(crate) arg: usize,
    pub(crate) state: usize,
    pub(crate) index: usize,
    pub(crate) value: f64,
}

/// The number of threads: `threads`, else `DYNGEN_NUM_THREADS`, else every core.
fn threads_for(threads: Option<usize>, states: usize) -> usize {
    let t = threads
        .or_else(|| {
            std::env::var("DYNGEN_NUM_THREADS")
                .ok()
                .and_then(|s| s.trim().parse().ok())
        })
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    // A thread for fewer than a few blocks costs more than it saves.
    t.min(states.div_ceil(16 * LANES)).max(1)
}

/// `c` at `states` states of `args`: the outputs of each state one after the other.
pub(crate) fn eval(
    c: &Compiled,
    l: &Lowered,
    args: &[Arg<'_>],
    states: usize,
    threads: Option<usize>,
) -> std::result::Result<Vec<f64>, NotFinite> {
    let nout = c.outputs();
    let mut out = vec![0.0; states * nout];
    let t = threads_for(threads, states);
    if t <= 1 || states <= LANES {
        run(c, l, args, 0, &mut out)?;
        return Ok(out);
    }
    // Contiguous ranges of whole blocks, one per thread.
    let per = states.div_ceil(t).div_ceil(LANES) * LANES;
    std::thread::scope(|s| {
        let handles: Vec<_> = out
            .chunks_mut(per * nout)
            .enumerate()
            .map(|(k, chunk)| s.spawn(move || run(c, l, args, k * per, chunk)))
            .collect();
        for h in handles {
            match h.join() {
                Ok(r) => r?,
                Err(e) => std::panic::resume_unwind(e),
            }
        }
        Ok(())
    })?;
    Ok(out)
}

/// The states from `first` on, as many as `out` holds.
fn run(
    c: &Compiled,
    l: &Lowered,
    args: &[Arg<'_>],
    first: usize,
    out: &mut [f64],
) -> std::result::Result<(), NotFinite> {
    let n = l.n;
    let nout = c.outputs();
    let count = out.len().checked_div(nout).unwrap_or(0);
    let count = if nout == 0 { 1 } else { count };
    let mut inputs = vec![[0.0; LANES]; c.width];
    // The parameter slots: none is read by a bound model but π as an argument.
    let mut vals = Vec::new();
    let mut res = vec![[0.0; LANES]; nout];
    let mut start = 0;
    while start < count {
        let m = (count - start).min(LANES);
        for (ai, a) in args.iter().enumerate() {
            let base = match a.kind {
                Kind::Q => 2 * n,
                Kind::Qd => 3 * n,
                Kind::Qdd => 4 * n,
                Kind::Tau => 6 * n,
                Kind::Pi => 7 * n + 1,
            };
            for lane in 0..LANES {
                // A partial block repeats its last state.
                let s = first + start + lane.min(m - 1);
                let row = &a.data[s * a.width..(s + 1) * a.width];
                for (j, &x) in row.iter().enumerate() {
                    if !x.is_finite() {
                        return Err(NotFinite {
                            arg: ai,
                            state: s,
                            index: j,
                            value: x,
                        });
                    }
                    inputs[base + j][lane] = x;
                }
            }
            match a.kind {
                Kind::Q => {
                    for &j in &c.trig {
                        let off = l.offsets[j];
                        for lane in 0..LANES {
                            let th = inputs[2 * n + j][lane] + off;
                            inputs[j][lane] = th.cos();
                            inputs[n + j][lane] = th.sin();
                        }
                    }
                }
                Kind::Qd if c.sgn => {
                    for j in 0..n {
                        for lane in 0..LANES {
                            let v = inputs[3 * n + j][lane];
                            inputs[5 * n + j][lane] = if v > 0.0 {
                                1.0
                            } else if v < 0.0 {
                                -1.0
                            } else {
                                0.0
                            };
                        }
                    }
                }
                _ => {}
            }
        }
        c.prog.run_lanes(&inputs, &mut vals, &mut res);
        for lane in 0..m {
            let o = &mut out[(start + lane) * nout..(start + lane + 1) * nout];
            for (k, v) in o.iter_mut().enumerate() {
                *v = res[k][lane];
            }
        }
        start += m;
    }
    Ok(())
}
