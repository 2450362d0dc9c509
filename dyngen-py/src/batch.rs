//! The batched interpreter: a compiled function evaluated over many states, a block of
//! [`LANES`] states per instruction ([`Program::run_lanes`]), the blocks shared among threads.

use dyngen::ir::graph::{Graph, Id, Input};
use dyngen::ir::{Arg as Kind, Lowered, Program};
use dyngen::Result;

/// States per block: each instruction is decoded once per block.
pub(crate) const LANES: usize = 32;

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
    // (Read once: `available_parallelism` reads the cgroup files at every call.)
    static DEFAULT: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    let t = threads
        .unwrap_or_else(|| {
            *DEFAULT.get_or_init(|| {
                std::env::var("DYNGEN_NUM_THREADS")
                    .ok()
                    .and_then(|s| s.trim().parse().ok())
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            })
        })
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
    if states <= 16 * LANES {
        run(c, l, args, 0, &mut out)?;
        return Ok(out);
    }
    let t = threads_for(threads, states);
    if t <= 1 {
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

/// The states from `first` on, as many as `out` holds: blocks of [`LANES`] states, the rest
/// in blocks of 4 and 1 (a single state costs one lane, not a block).
fn run(
    c: &Compiled,
    l: &Lowered,
    args: &[Arg<'_>],
    first: usize,
    out: &mut [f64],
) -> std::result::Result<(), NotFinite> {
    let nout = c.outputs();
    let count = out.len().checked_div(nout).unwrap_or(1);
    let mut start = 0;
    // (Each block size's buffers are made only when used: one state allocates one lane's.)
    if count >= LANES {
        let mut big = Scratch::<LANES>::new(c);
        while count - start >= LANES {
            block(c, l, args, first, start, out, &mut big)?;
            start += LANES;
        }
    }
    if count - start >= 4 {
        let mut four = Scratch::<4>::new(c);
        while count - start >= 4 {
            block(c, l, args, first, start, out, &mut four)?;
            start += 4;
        }
    }
    if start < count {
        let mut one = Scratch::<1>::new(c);
        while start < count {
            block(c, l, args, first, start, out, &mut one)?;
            start += 1;
        }
    }
    Ok(())
}

/// The buffers of a block of `L` states.
struct Scratch<const L: usize> {
    inputs: Vec<[f64; L]>,
    vals: Vec<[f64; L]>,
    res: Vec<[f64; L]>,
}

impl<const L: usize> Scratch<L> {
    fn new(c: &Compiled) -> Self {
        Scratch {
            inputs: vec![[0.0; L]; c.width],
            vals: Vec::new(),
            res: vec![[0.0; L]; c.outputs()],
        }
    }
}

/// States `first + start ..` (`L` of them) into their rows of `out` (whose row 0 is state
/// `first`).
fn block<const L: usize>(
    c: &Compiled,
    l: &Lowered,
    args: &[Arg<'_>],
    first: usize,
    start: usize,
    out: &mut [f64],
    sc: &mut Scratch<L>,
) -> std::result::Result<(), NotFinite> {
    let n = l.n;
    let nout = c.outputs();
    let inputs = &mut sc.inputs;
    for (ai, a) in args.iter().enumerate() {
        let base = match a.kind {
            Kind::Q => 2 * n,
            Kind::Qd => 3 * n,
            Kind::Qdd => 4 * n,
            Kind::Tau => 6 * n,
            Kind::Pi => 7 * n + 1,
        };
        for lane in 0..L {
            let s = first + start + lane;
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
                    let th: [f64; L] = std::array::from_fn(|lane| inputs[2 * n + j][lane] + off);
                    let (sin, cos) = sin_cos(&th);
                    inputs[j] = cos;
                    inputs[n + j] = sin;
                }
            }
            Kind::Qd if c.sgn => {
                for j in 0..n {
                    for lane in 0..L {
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
    c.prog.run_lanes(inputs, &mut sc.vals, &mut sc.res);
    for lane in 0..L {
        let o = &mut out[(start + lane) * nout..(start + lane + 1) * nout];
        for (k, v) in o.iter_mut().enumerate() {
            *v = sc.res[k][lane];
        }
    }
    Ok(())
}

/// sin and cos of each lane, branch-free so that the lanes vectorise: the argument reduced by
/// multiples of π/2 (Cody–Waite, three parts of π/2), then musl's kernels on [−π/4, π/4];
/// within about an ulp of the platform's `sin`/`cos`. A block with an angle beyond 10⁵ rad
/// (where the reduction would lose digits) takes the platform's functions. (The constants are
/// musl's, digits as published.)
#[allow(clippy::excessive_precision)]
pub(crate) fn sin_cos<const L: usize>(x: &[f64; L]) -> ([f64; L], [f64; L]) {
    if x.iter().any(|v| v.abs() > 1e5 || v.is_nan()) {
        return (x.map(f64::sin), x.map(f64::cos));
    }
    // 1.5·2⁵²: adding it rounds to an integer, kept in the low bits of the mantissa.
    const MAGIC: f64 = 6755399441055744.0;
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
    const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
    const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_243_48e-1,
        8.333_333_333_322_489_461_24e-3,
        -1.984_126_982_985_794_931_34e-4,
        2.755_731_370_707_006_767_89e-6,
        -2.505_076_025_340_686_341_95e-8,
        1.589_690_995_211_550_102_21e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_660_190_37e-2,
        -1.388_888_888_887_410_957_49e-3,
        2.480_158_728_947_672_941_78e-5,
        -2.755_731_435_139_066_330_35e-7,
        2.087_572_321_298_174_827_90e-9,
        -1.135_964_755_778_819_482_65e-11,
    ];
    let mut sin = [0.0; L];
    let mut cos = [0.0; L];
    for l in 0..L {
        let v = x[l];
        let r = v * std::f64::consts::FRAC_2_PI + MAGIC;
        let quadrant = r.to_bits();
        let k = r - MAGIC;
        let y = ((v - k * PIO2_1) - k * PIO2_2) - k * PIO2_2T;
        let z = y * y;
        let w = z * z;
        let rs = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
        let sk = y + z * y * (S[0] + z * rs);
        let rc = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
        let hz = 0.5 * z;
        let one_minus = 1.0 - hz;
        let ck = one_minus + (((1.0 - one_minus) - hz) + z * rc);
        // Quadrant q: sin x = (sin y, cos y, −sin y, −cos y)[q], cos x = (cos y, −sin y,
        // −cos y, sin y)[q].
        let odd = 0u64.wrapping_sub(quadrant & 1);
        let (sb, cb) = (sk.to_bits(), ck.to_bits());
        let s_bits = (sb & !odd) | (cb & odd);
        let c_bits = (cb & !odd) | (sb & odd);
        sin[l] = f64::from_bits(s_bits ^ ((quadrant & 2) << 62));
        cos[l] = f64::from_bits(c_bits ^ ((quadrant.wrapping_add(1) & 2) << 62));
    }
    (sin, cos)
}
