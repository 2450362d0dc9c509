//! The batched interpreter: a compiled function evaluated over many states, a block of
//! [`LANES`] states per instruction ([`Program::run_lanes`]), the blocks shared among threads.

use dyngen::ir::graph::{Graph, Id, Input};
use dyngen::ir::{Arg as Kind, Program};
use dyngen::Result;

/// States per block: each instruction is decoded once per block.
pub(crate) const LANES: usize = 32;

/// The sizes of a model's inputs: `nj` joint angles (cos θ, sin θ), q of `nq` values (joint i's
/// angle at `q[first + i]`, plus its offset), q̇, q̈, sgn q̇ and τ of `nv`, π of `p`, `params`
/// fields. A fixed base: nq = nv = nj = n, first 0; a free-flyer: nq = 7 + n, nv = 6 + n,
/// first 7 (Pinocchio's q = [position, quaternion x y z w, joints]).
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    pub(crate) nj: usize,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) first: usize,
    pub(crate) p: usize,
    pub(crate) params: usize,
    /// Each joint's angle offset.
    pub(crate) offsets: Vec<f64>,
    /// Is q[3..7] a unit quaternion to check?
    pub(crate) floating: bool,
}

impl Layout {
    fn q(&self) -> usize {
        2 * self.nj
    }
    fn qd(&self) -> usize {
        self.q() + self.nq
    }
    fn qdd(&self) -> usize {
        self.qd() + self.nv
    }
    fn sgn(&self) -> usize {
        self.qdd() + self.nv
    }
    fn tau(&self) -> usize {
        self.sgn() + self.nv
    }
    /// A slot that reads 0 (an input past its size, which lowering never makes).
    fn zero(&self) -> usize {
        self.tau() + self.nv
    }
    fn pi(&self) -> usize {
        self.zero() + 1
    }
    fn width(&self) -> usize {
        self.pi() + self.p + self.params
    }

    /// Where an input sits in a program's input vector: cos θ, sin θ (nj each), q, q̇, q̈,
    /// sgn q̇, τ, a zero, π, the `Params` fields.
    fn slot(&self, i: Input) -> usize {
        let at = |base: usize, k: u32, len: usize| {
            if (k as usize) < len {
                base + k as usize
            } else {
                self.zero()
            }
        };
        match i {
            Input::Cos(j) => at(0, j, self.nj),
            Input::Sin(j) => at(self.nj, j, self.nj),
            Input::Q(k) => at(self.q(), k, self.nq),
            Input::Qd(k) => at(self.qd(), k, self.nv),
            Input::Qdd(k) => at(self.qdd(), k, self.nv),
            Input::Sgn(k) => at(self.sgn(), k, self.nv),
            Input::Tau(k) => at(self.tau(), k, self.nv),
            Input::Pi(k) => at(self.pi(), k, self.p),
            Input::Param(k) => at(self.pi() + self.p, k, self.params),
        }
    }

    /// The width of an argument.
    pub(crate) fn width_of(&self, a: Kind) -> usize {
        match a {
            Kind::Q => self.nq,
            Kind::Pi => self.p,
            _ => self.nv,
        }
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
}

impl Compiled {
    /// Compiles `outputs` of `graph` (a function of a model laid out as `l`).
    pub(crate) fn new(l: &Layout, graph: &Graph, outputs: &[Id]) -> Result<Compiled> {
        let prog = Program::compile(graph, outputs, |i| Ok(l.slot(i)))?;
        let mut trig: Vec<usize> = prog
            .slots()
            .filter(|&s| s < 2 * l.nj)
            .map(|s| s % l.nj)
            .collect();
        trig.sort_unstable();
        trig.dedup();
        let sgn = prog.slots().any(|s| (l.sgn()..l.tau()).contains(&s));
        Ok(Compiled { prog, trig, sgn })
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

/// An input that cannot be evaluated.
#[derive(Debug)]
pub(crate) enum Bad {
    /// A value that is not finite: argument `arg`, state `state`, entry `index`.
    NotFinite {
        arg: usize,
        state: usize,
        index: usize,
        value: f64,
    },
    /// A free-flyer's base orientation (q[3..7]) that is not a unit quaternion.
    Quaternion { state: usize, norm: f64 },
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
    l: &Layout,
    args: &[Arg<'_>],
    states: usize,
    threads: Option<usize>,
) -> std::result::Result<Vec<f64>, Bad> {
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
    l: &Layout,
    args: &[Arg<'_>],
    first: usize,
    out: &mut [f64],
) -> std::result::Result<(), Bad> {
    let nout = c.outputs();
    let count = out.len().checked_div(nout).unwrap_or(1);
    let mut start = 0;
    // (Each block size's buffers are made only when used: one state allocates one lane's.)
    if count >= LANES {
        let mut big = Scratch::<LANES>::new(c, l);
        while count - start >= LANES {
            block(c, l, args, first, start, out, &mut big)?;
            start += LANES;
        }
    }
    if count - start >= 4 {
        let mut four = Scratch::<4>::new(c, l);
        while count - start >= 4 {
            block(c, l, args, first, start, out, &mut four)?;
            start += 4;
        }
    }
    if start < count {
        let mut one = Scratch::<1>::new(c, l);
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
    fn new(c: &Compiled, l: &Layout) -> Self {
        Scratch {
            inputs: vec![[0.0; L]; l.width().max(c.prog.inputs())],
            vals: Vec::new(),
            res: vec![[0.0; L]; c.outputs()],
        }
    }
}

/// States `first + start ..` (`L` of them) into their rows of `out` (whose row 0 is state
/// `first`).
fn block<const L: usize>(
    c: &Compiled,
    l: &Layout,
    args: &[Arg<'_>],
    first: usize,
    start: usize,
    out: &mut [f64],
    sc: &mut Scratch<L>,
) -> std::result::Result<(), Bad> {
    let nout = c.outputs();
    let inputs = &mut sc.inputs;
    for (ai, a) in args.iter().enumerate() {
        let base = match a.kind {
            Kind::Q => l.q(),
            Kind::Qd => l.qd(),
            Kind::Qdd => l.qdd(),
            Kind::Tau => l.tau(),
            Kind::Pi => l.pi(),
        };
        for lane in 0..L {
            let s = first + start + lane;
            let row = &a.data[s * a.width..(s + 1) * a.width];
            for (j, &x) in row.iter().enumerate() {
                if !x.is_finite() {
                    return Err(Bad::NotFinite {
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
                if l.floating {
                    for lane in 0..L {
                        let norm = (3..7)
                            .map(|k| inputs[base + k][lane].powi(2))
                            .sum::<f64>()
                            .sqrt();
                        if (norm - 1.0).abs() > 1e-6 {
                            return Err(Bad::Quaternion {
                                state: first + start + lane,
                                norm,
                            });
                        }
                    }
                }
                for &j in &c.trig {
                    let off = l.offsets[j];
                    let at = base + l.first + j;
                    let th: [f64; L] = std::array::from_fn(|lane| inputs[at][lane] + off);
                    let (sin, cos) = sin_cos(&th);
                    inputs[j] = cos;
                    inputs[l.nj + j] = sin;
                }
            }
            Kind::Qd if c.sgn => {
                for k in 0..l.nv {
                    for lane in 0..L {
                        let v = inputs[l.qd() + k][lane];
                        inputs[l.sgn() + k][lane] = if v > 0.0 {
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
