//! The least-squares solution: rows streamed into the triangular factor of a QR
//! factorisation ([`Accumulator`]), then the SVD of R; the checks of a sample.

use super::{Identification, Identifier, Sample};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Condition number of Ȳ_b above which the data are reported as poorly exciting.
pub const COND_WARN: f64 = 1e8;

/// Relative singular-value threshold: σ ≤ `RANK_TOL`·σ_max counts as zero (rank deficiency).
pub const RANK_TOL: f64 = 1e-12;

/// Rows per block of [`Accumulator`]'s QR updates.
const BLOCK_ROWS: usize = 512;

/// Column stride of the pending block: not a multiple of 4 KiB, so that the columns of one
/// row do not all fall into the same cache set.
const BLOCK_STRIDE: usize = BLOCK_ROWS + 8;

/// The buffers of one evaluation of the compiled Y_b, reused from sample to sample.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// The program's input vector (cos θ, sin θ, q, q̇, q̈, sgn q̇).
    pub(super) inputs: Vec<f64>,
    /// The program's values.
    pub(super) vals: Vec<f64>,
}

/// A least-squares problem τ̄ = Ȳ_b π_b fed one sample at a time ([`Identifier::accumulator`]).
///
/// It keeps the upper-triangular factor of [Ȳ_b τ̄] (size (p_b + 1)², no more) and a block of
/// up to 512 rows; each full block is folded in by Householder reflections of R stacked on
/// the block. Rows are ordered by their first non-zero column (Y_b is block-triangular: the
/// torque of joint i does not depend on the parameters of links before i), and a reflection
/// touches only the rows that are non-zero in its column.
#[derive(Clone, Debug)]
pub struct Accumulator<'a> {
    ident: &'a Identifier,
    samples: usize,
    rows: usize,
    /// (p_b + 1) × (p_b + 1), row-major, upper triangular: [R z; 0 ρ].
    r: Vec<f64>,
    /// Pending rows [Y_b row, τ_i], column-major with column stride `BLOCK_STRIDE`.
    block: Vec<f64>,
    /// First non-zero column of each pending row.
    lead: Vec<usize>,
    /// The pending rows, column-major, sorted by `lead`.
    cols: Vec<f64>,
    order: Vec<usize>,
    yb: Vec<f64>,
    scratch: Scratch,
}

impl<'a> Accumulator<'a> {
    /// An empty problem for `ident`.
    pub(super) fn new(ident: &'a Identifier) -> Accumulator<'a> {
        let pb = ident.base.len();
        let p1 = pb + 1;
        Accumulator {
            ident,
            samples: 0,
            rows: 0,
            r: vec![0.0; p1 * p1],
            block: vec![0.0; BLOCK_STRIDE * p1],
            lead: Vec::with_capacity(BLOCK_ROWS),
            cols: Vec::new(),
            order: Vec::new(),
            yb: vec![0.0; ident.rows() * pb],
            scratch: Scratch::default(),
        }
    }

    /// Number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Adds one sample (n rows of Ȳ_b and τ̄).
    ///
    /// # Errors
    /// [`Error::Request`] (`sample k: …`) for vectors of the wrong length or non-finite
    /// values; [`Error::Numeric`] (`sample k: …`) for a regressor that overflows.
    pub fn push(&mut self, s: &Sample) -> Result<()> {
        let ident = self.ident;
        let n = ident.rows();
        let pb = ident.base.len();
        let k = self.samples;
        check_sample(k, s, ident.sizes())?;
        ident
            .yb_into(s, &mut self.scratch, &mut self.yb)
            .map_err(|e| in_sample(k, e))?;
        for i in 0..n {
            let row = &self.yb[i * pb..(i + 1) * pb];
            let lead = row
                .iter()
                .position(|x| *x != 0.0)
                .unwrap_or(if s.tau[i] != 0.0 { pb } else { pb + 1 });
            let r = self.lead.len();
            for (j, x) in row.iter().chain(std::iter::once(&s.tau[i])).enumerate() {
                self.block[j * BLOCK_STRIDE + r] = *x;
            }
            self.lead.push(lead);
            if self.lead.len() == BLOCK_ROWS {
                self.fold();
            }
        }
        self.samples += 1;
        self.rows += n;
        Ok(())
    }

    /// Folds the pending rows into R.
    fn fold(&mut self) {
        let p1 = self.ident.base.len() + 1;
        let m = self.lead.len();
        if m == 0 {
            return;
        }
        self.order.clear();
        self.order.extend(0..m);
        let lead = &self.lead;
        self.order.sort_by_key(|&i| lead[i]);
        self.cols.clear();
        self.cols.resize(m * p1, 0.0);
        for j in 0..p1 {
            let src = &self.block[j * BLOCK_STRIDE..j * BLOCK_STRIDE + BLOCK_ROWS];
            let dst = &mut self.cols[j * m..(j + 1) * m];
            for (d, &i) in dst.iter_mut().zip(&self.order) {
                *d = src[i];
            }
        }
        let rm = &mut self.r;
        let mut active = 0;
        for k in 0..p1 {
            while active < m && lead[self.order[active]] <= k {
                active += 1;
            }
            if active == 0 {
                continue;
            }
            let (head, tail) = self.cols.split_at_mut((k + 1) * m);
            let ck = &head[k * m..k * m + active];
            let s = dot(ck, ck);
            if s == 0.0 {
                continue;
            }
            let rkk = rm[k * p1 + k];
            let norm = (rkk * rkk + s).sqrt();
            let alpha = if rkk >= 0.0 { -norm } else { norm };
            let v0 = rkk - alpha;
            // ‖v‖² for v = (v0, ck): v0² + s = 2‖x‖(‖x‖ + |rkk|).
            let vtv = v0 * v0 + s;
            // The reflection applied to the columns right of k, four at a time (one pass
            // over ck for four dot products, one for four updates).
            let mut j = k + 1;
            while j < p1 {
                let w = (p1 - j).min(4);
                let off = (j - k - 1) * m;
                let group = &mut tail[off..off + w * m];
                if w == 4 {
                    let (c0, rest) = group.split_at_mut(m);
                    let (c1, rest) = rest.split_at_mut(m);
                    let (c2, c3) = rest.split_at_mut(m);
                    let (c0, c1, c2, c3) = (
                        &mut c0[..active],
                        &mut c1[..active],
                        &mut c2[..active],
                        &mut c3[..active],
                    );
                    let d = dot4(ck, [&*c0, &*c1, &*c2, &*c3]);
                    let mut f = [0.0f64; 4];
                    for t in 0..4 {
                        let r = &mut rm[k * p1 + j + t];
                        f[t] = 2.0 * (v0 * *r + d[t]) / vtv;
                        *r -= f[t] * v0;
                    }
                    for ((((c, x0), x1), x2), x3) in ck
                        .iter()
                        .zip(c0.iter_mut())
                        .zip(c1.iter_mut())
                        .zip(c2.iter_mut())
                        .zip(c3.iter_mut())
                    {
                        *x0 -= f[0] * c;
                        *x1 -= f[1] * c;
                        *x2 -= f[2] * c;
                        *x3 -= f[3] * c;
                    }
                } else {
                    for t in 0..w {
                        let cj = &mut group[t * m..t * m + active];
                        let r = &mut rm[k * p1 + j + t];
                        let f = 2.0 * (v0 * *r + dot(ck, cj)) / vtv;
                        *r -= f * v0;
                        for (x, c) in cj.iter_mut().zip(ck) {
                            *x -= f * c;
                        }
                    }
                }
                j += w;
            }
            rm[k * p1 + k] = alpha;
        }
        self.lead.clear();
    }

    /// Solves the least-squares problem of the samples pushed.
    ///
    /// # Errors
    /// [`Error::Identification`] when there are too few samples (n·N must exceed p_b; the
    /// message says how many are needed) or the SVD of R does not converge;
    /// [`Error::Numeric`] when the sums overflow f64.
    pub fn finish(mut self) -> Result<Identification> {
        let ident = self.ident;
        let n = ident.rows();
        let pb = ident.base.len();
        if self.rows <= pb {
            return Err(Error::Identification(format!(
                "too few samples: identifying the {pb} base parameters of {} needs more torque \
                 values than parameters, i.e. at least {} samples of its {n} joints; got {}",
                ident.robot_name,
                ident.min_samples(),
                self.samples
            )));
        }
        self.fold();
        let p1 = pb + 1;
        if self.r.iter().any(|x| !x.is_finite()) {
            return Err(Error::Numeric(
                "the least-squares sums overflow f64 (torques or regressor values too large)"
                    .to_string(),
            ));
        }
        let r = DMatrix::from_fn(pb, pb, |i, j| self.r[i * p1 + j]);
        let z = DVector::from_fn(pb, |i, _| self.r[i * p1 + pb]);
        let rho = self.r[pb * p1 + pb];
        let mut id = solve(&r, &z, rho * rho, self.rows)?;
        id.names = ident.names();
        Ok(id)
    }
}

/// The four dot products a·c_t (each slice as long as `a`), in one pass over `a`.
fn dot4(a: &[f64], c: [&[f64]; 4]) -> [f64; 4] {
    let mut acc = [[0.0f64; 4]; 4];
    let n4 = a.len() / 4 * 4;
    for ((((x, y0), y1), y2), y3) in a[..n4]
        .chunks_exact(4)
        .zip(c[0][..n4].chunks_exact(4))
        .zip(c[1][..n4].chunks_exact(4))
        .zip(c[2][..n4].chunks_exact(4))
        .zip(c[3][..n4].chunks_exact(4))
    {
        for l in 0..4 {
            acc[0][l] += x[l] * y0[l];
            acc[1][l] += x[l] * y1[l];
            acc[2][l] += x[l] * y2[l];
            acc[3][l] += x[l] * y3[l];
        }
    }
    let mut out = [0.0f64; 4];
    for t in 0..4 {
        let tail: f64 = (n4..a.len()).map(|i| a[i] * c[t][i]).sum();
        out[t] = (acc[t][0] + acc[t][1]) + (acc[t][2] + acc[t][3]) + tail;
    }
    out
}

/// Σ a_i b_i with eight partial sums (which the compiler vectorises into independent
/// chains of additions).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail
}

/// Checks sample `k`'s sizes ((of q, of the others): (n, n) for a fixed base, (NQ, NV) for a
/// free-flyer) and values.
pub(super) fn check_sample(k: usize, s: &Sample, (nq, nv): (usize, usize)) -> Result<()> {
    for (name, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("tau", &s.tau)] {
        let want = if name == "q" { nq } else { nv };
        if v.len() != want {
            let has = if nq == nv {
                format!("the robot has {nv} joints")
            } else {
                format!("the free-flyer has NQ = {nq}, NV = {nv}")
            };
            return Err(Error::Request(format!(
                "sample {}: `{name}` has {} values but {has}",
                k + 1,
                v.len()
            )));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::Request(format!(
                "sample {}: `{name}{}` is {}; every value must be a finite number",
                k + 1,
                i + 1,
                v[i]
            )));
        }
    }
    Ok(())
}

/// `e` about sample `k` (0-based): `sample k + 1: …`, in the same variant where it carries a
/// message (any other as it is).
pub(super) fn in_sample(k: usize, e: Error) -> Error {
    let at = |m: String| format!("sample {}: {m}", k + 1);
    match e {
        Error::Request(m) => Error::Request(at(m)),
        Error::Numeric(m) => Error::Numeric(at(m)),
        Error::Identification(m) => Error::Identification(at(m)),
        Error::Internal(m) => Error::Internal(at(m)),
        other => other,
    }
}

/// Least squares min ‖A π − b‖ through the SVD of A, for the stacked problem (A = Ȳ_b, b = τ̄,
/// `extra_res2` = 0) or its QR-reduced form (A = R, b = z, `extra_res2` = ρ²); `rows` is the
/// number of equations nN. `names` left empty.
pub(super) fn solve(
    ybar: &DMatrix<f64>,
    tau: &DVector<f64>,
    extra_res2: f64,
    rows: usize,
) -> Result<Identification> {
    let pb = ybar.ncols();
    let max_niter = 1000 + 200 * pb;
    let svd = ybar
        .clone()
        .try_svd_unordered(true, true, f64::EPSILON * 5.0, max_niter)
        .ok_or_else(|| {
            Error::Identification(
                "the singular value decomposition of Ȳ_b did not converge".to_string(),
            )
        })?;
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return Err(Error::Identification(
            "the singular value decomposition of Ȳ_b is incomplete".to_string(),
        ));
    };
    let sigma = &svd.singular_values;
    let smax = sigma.iter().copied().fold(0.0, f64::max);
    let smin = sigma.iter().copied().fold(f64::INFINITY, f64::min);
    let cond = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    let kept: Vec<bool> = sigma
        .iter()
        .map(|s| *s > RANK_TOL * smax && *s > 0.0)
        .collect();
    let rank = kept.iter().filter(|k| **k).count();

    // π̂ = V Σ⁺ Uᵀ τ̄ (u is rows × k, v_t is k × pb with k = min(rows, pb) = pb).
    let mut pib = DVector::<f64>::zeros(pb);
    for (k, s) in sigma.iter().enumerate() {
        if kept[k] {
            let c = u.column(k).dot(tau) / s;
            pib.axpy(c, &v_t.row(k).transpose(), 1.0);
        }
    }
    let r = ybar * &pib - tau;
    let residual = (r.norm_squared() + extra_res2).sqrt();
    let dof = rows - rank; // > 0: rows > pb ≥ rank
    let s2 = residual * residual / dof as f64;
    // (ȲᵀȲ)⁻¹_jj = Σ_k V_jk² / σ_k²; infinite where a null direction touches parameter j.
    let std_err: Vec<f64> = (0..pb)
        .map(|j| {
            let mut acc = 0.0;
            let mut null = 0.0;
            for (k, s) in sigma.iter().enumerate() {
                let v = v_t[(k, j)];
                if kept[k] {
                    acc += v * v / (s * s);
                } else {
                    null += v * v;
                }
            }
            if null > 1e-12 {
                f64::INFINITY
            } else {
                (s2 * acc).sqrt()
            }
        })
        .collect();
    let mut warnings = Vec::new();
    if rank < pb {
        warnings.push(format!(
            "rank-deficient data: Ȳ_b has numerical rank {rank} of {pb} (condition number {}); \
             the trajectory does not excite every base parameter, so the estimate is the \
             minimum-norm least-squares solution and parameters with infinite std_err are not \
             determined by these data; use a richer trajectory (all joints moving, more \
             harmonics, larger amplitude)",
            fmt_cond(cond)
        ));
    } else if cond > COND_WARN {
        warnings.push(format!(
            "poorly exciting data: the condition number of Ȳ_b is {} (> {COND_WARN:e}); the \
             estimate is unreliable; use a richer trajectory (all joints moving, more \
             harmonics, larger amplitude)",
            fmt_cond(cond)
        ));
    }
    Ok(Identification {
        names: Vec::new(),
        pib: pib.iter().copied().collect(),
        std_err,
        cond,
        residual,
        warnings,
    })
}

fn fmt_cond(c: f64) -> String {
    if c.is_finite() {
        format!("{c:.3e}")
    } else {
        "infinite".to_string()
    }
}
