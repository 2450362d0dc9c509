//! Least-squares identification of the base dynamic parameters (course §21), and exciting
//! trajectories to identify them from.
//!
//! The model is linear in the base parameters, τ = Y_b(q, q̇, q̈) π_b. With N samples the
//! stacked system τ̄ = Ȳ_b π_b (nN equations, p_b unknowns) is solved by least squares. The
//! rows stream in ([`Accumulator`]): blocks of rows are folded into the triangular factor R of
//! a QR factorisation [Ȳ_b τ̄] = Q [R z; 0 ρ] by Householder reflections, so memory does not
//! grow with N; then R = U Σ Vᵀ (an SVD), π̂_b = V Σ⁺ Uᵀ z, and the residual is
//! √(‖R π̂_b − z‖² + ρ²). This is numerically sound where the normal equations
//! (Ȳᵀ Ȳ)⁻¹ Ȳᵀ τ̄ square the condition number; Ȳ_b and R have the same singular values. The
//! base parameters are exact ([`Regressor::base_params`]): only the numbers come from data.
//!
//! ```
//! use dyngen::identify::{excitation_samples, identify, Excitation};
//! use dyngen::{Config, Robot};
//! let yaml = r#"
//! name: pendulum
//! dh: standard
//! gravity: [0, -g, 0]
//! params: { g: 9.81 }
//! links:
//!   - { joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 2, com: [-0.5, 0, 0], inertia: [0, 0.1, 0.1, 0, 0, 0] }
//! "#;
//! let robot = Robot::from_yaml("pendulum.yaml", yaml, &Config::default()).unwrap();
//! let samples = excitation_samples(&robot, &Excitation::default(), 10.0, 10.0, 0.0).unwrap();
//! let id = identify(&robot, &samples).unwrap();
//! // Frame 1 is at the tip (a = 1), so M1 is regrouped: ZZR1 = ZZ1 − a²·M1 = 0.6 − 2 = −1.4,
//! // MXR1 = MX1 + a·M1 = −1 + 2 = 1 (the first moment about the joint), MY1 = 0.
//! assert_eq!(id.names, ["ZZR1", "MXR1", "MY1"]);
//! for (est, truth) in id.pib.iter().zip([-1.4, 1.0, 0.0]) {
//!     assert!((est - truth).abs() < 1e-9);
//! }
//! assert!(id.warnings.is_empty());
//! ```

use crate::error::{Diagnostic, Error, Pos, Result};
use crate::ir::graph::{Graph, Id, Input, Node};
use crate::lower::{self, regressor_ne};
use crate::model::lagrange::SymbolicModel;
use crate::model::numeric::{Binding, State};
use crate::model::regressor::{BaseParams, Regressor};
use crate::poly::Var;
use crate::robot::Robot;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use std::collections::HashMap;
use std::io::BufRead;

/// Condition number of Ȳ_b above which the data are reported as poorly exciting.
pub const COND_WARN: f64 = 1e8;

/// Relative singular-value threshold: σ ≤ `RANK_TOL`·σ_max counts as zero (rank deficiency).
pub const RANK_TOL: f64 = 1e-12;

/// Most samples [`excitation_samples`] generates in one call.
pub const MAX_SAMPLES: usize = 10_000_000;

/// One measurement: joint positions, velocities, accelerations and torques at one instant.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sample {
    /// Joint positions q.
    pub q: Vec<f64>,
    /// Joint velocities q̇.
    pub qd: Vec<f64>,
    /// Joint accelerations q̈.
    pub qdd: Vec<f64>,
    /// Joint torques (forces for prismatic joints) τ.
    pub tau: Vec<f64>,
}

/// The result of an identification.
///
/// It writes (serde) as an object with these field names.
#[derive(Clone, Debug, PartialEq)]
pub struct Identification {
    /// Names of the base parameters (`ZZR1`, `MX2`, …), as in [`Regressor::base_params`].
    pub names: Vec<String>,
    /// The estimate π̂_b.
    pub pib: Vec<f64>,
    /// Standard error of each estimate, √(σ̂² (Ȳ_bᵀ Ȳ_b)⁻¹_jj) with σ̂² = ‖r‖² / (nN − rank).
    /// Infinite (JSON `null`) for a parameter the data do not determine (rank deficiency).
    pub std_err: Vec<f64>,
    /// Condition number κ(Ȳ_b) = σ_max / σ_min (infinite, JSON `null`, when σ_min = 0).
    pub cond: f64,
    /// Residual ‖Ȳ_b π̂_b − τ̄‖₂.
    pub residual: f64,
    /// Problems with the data (poor excitation, rank deficiency); empty when all is well.
    pub warnings: Vec<String>,
}

impl serde::Serialize for Identification {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Identification", 6)?;
        st.serialize_field("names", &self.names)?;
        st.serialize_field("pib", &self.pib)?;
        st.serialize_field("std_err", &self.std_err)?;
        st.serialize_field("cond", &self.cond)?;
        st.serialize_field("residual", &self.residual)?;
        st.serialize_field("warnings", &self.warnings)?;
        st.end()
    }
}

/// Parameters of an exciting trajectory: per joint a finite Fourier series
/// q_i(t) = q0_i + Σ_{l=1}^{L} a_il/(ω_f l) sin(ω_f l t) − b_il/(ω_f l) cos(ω_f l t),
/// ω_f = 2π `base_freq_hz`, with q0 = 0 and seeded random a_il, b_il scaled so that
/// |q_i(t) − q0_i| ≤ `amplitude` at all times.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Number of harmonics L.
    pub harmonics: usize,
    /// Fundamental frequency f = ω_f / 2π in Hz; the trajectory is periodic with period 1/f.
    pub base_freq_hz: f64,
    /// Bound on |q_i − q0_i| (rad for revolute joints, m for prismatic ones).
    pub amplitude: f64,
    /// Seed of the random Fourier coefficients (and of the torque noise).
    pub seed: u64,
}

impl Default for Excitation {
    /// 5 harmonics of 0.1 Hz, amplitude 0.8, seed 1.
    fn default() -> Self {
        Excitation {
            harmonics: 5,
            base_freq_hz: 0.1,
            amplitude: 0.8,
            seed: 1,
        }
    }
}

/// Everything an identification needs, derived once from the robot: the exact base
/// parameters and the numeric values of the kinematic symbols. Reusable for many data sets.
#[derive(Clone, Debug)]
pub struct Identifier {
    reg: Regressor,
    base: BaseParams,
    params: HashMap<Var, f64>,
    robot_name: String,
    /// Y_b as a compiled expression graph (checked against the polynomials), if it lowers.
    fast: Option<YbProgram>,
}

/// A leaf of a [`YbProgram`]: a value read from the state.
#[derive(Clone, Copy, Debug)]
enum Leaf {
    Cos(u32),
    Sin(u32),
    Q(u32),
    Qd(u32),
    Qdd(u32),
    Sgn(u32),
}

/// c[0]·v[a]·v[b] + c[1]·v[a] + c[2]·v[b].
#[derive(Clone, Copy, Debug)]
struct Bilinear {
    a: u32,
    b: u32,
    c: [f64; 3],
}

/// One instruction of a [`YbProgram`]: its value from earlier values.
#[derive(Clone, Copy, Debug)]
enum Op {
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Neg(u32),
    Div(u32, u32),
    Sqrt(u32),
}

/// The base regressor Y_b as straight-line code: the expression graph the code generator
/// builds for `base_regressor` (Newton–Euler projections, a few hundred operations for a
/// 6-joint arm instead of thousands of polynomial terms), interpreted over a reused buffer.
#[derive(Clone, Debug)]
struct YbProgram {
    /// Values 0..consts.len() are constants, then one per leaf, then one per op.
    consts: Vec<f64>,
    leaves: Vec<Leaf>,
    ops: Vec<Op>,
    /// `ops` as c0·a·b + c1·a + c2·b, when none is a division or a square root.
    bilinear: Option<Vec<Bilinear>>,
    /// Output values, row-major n × p_b.
    outs: Vec<u32>,
    offsets: Vec<f64>,
}

impl YbProgram {
    fn build(reg: &Regressor, base: &BaseParams, params: &HashMap<Var, f64>) -> Result<Self> {
        let robot = &reg.robot;
        let n = robot.dof();
        let leaves = lower::Leaves::new(robot, params, &[])?;
        let idx: Vec<usize> = base.params.iter().map(|b| b.std).collect();
        let mut best: Option<(usize, Graph, Vec<Id>)> = None;
        for combine in [
            regressor_ne::Combine::SlotsFirst,
            regressor_ne::Combine::ProjectionsAfter,
        ] {
            let mut g = Graph::sharing_negated_differences();
            let cols = regressor_ne::regressor_columns(
                &mut g,
                &leaves,
                robot,
                &reg.params,
                combine,
                Some(&idx),
            )?;
            let mut outs = Vec::with_capacity(n * idx.len());
            for i in 0..n {
                for &k in &idx {
                    let col = cols
                        .get(k)
                        .ok_or_else(|| Error::Invalid("no column".into()))?;
                    outs.push(
                        *col.get(i)
                            .ok_or_else(|| Error::Invalid("no entry".into()))?,
                    );
                }
            }
            let ops = g.count(&outs).arith();
            if best.as_ref().is_none_or(|b| ops < b.0) {
                best = Some((ops, g, outs));
            }
        }
        let (_, g, outs) = best.ok_or_else(|| Error::Invalid("no graph".into()))?;
        let live = g.live(&outs);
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
        for (i, node) in nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            if let Node::Input(inp) = *node {
                let leaf = match inp {
                    Input::Cos(j) => Leaf::Cos(j),
                    Input::Sin(j) => Leaf::Sin(j),
                    Input::Q(j) => Leaf::Q(j),
                    Input::Qd(j) => Leaf::Qd(j),
                    Input::Qdd(j) => Leaf::Qdd(j),
                    Input::Sgn(j) => Leaf::Sgn(j),
                    other => return Err(Error::Invalid(format!("unexpected input {other:?}"))),
                };
                let (Leaf::Cos(j)
                | Leaf::Sin(j)
                | Leaf::Q(j)
                | Leaf::Qd(j)
                | Leaf::Qdd(j)
                | Leaf::Sgn(j)) = leaf;
                if j as usize >= n {
                    return Err(Error::Invalid("input out of range".into()));
                }
                at[i] = to_u32(consts.len() + leaves.len());
                leaves.push(leaf);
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
                    _ => Err(Error::Invalid("graph not in order".into())),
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
        let outs = outs
            .iter()
            .map(|&o| match at.get(o.index()) {
                Some(&x) if x != u32::MAX => Ok(x),
                _ => Err(Error::Invalid("output not live".into())),
            })
            .collect::<Result<Vec<u32>>>()?;
        let offsets = (0..n)
            .map(|i| lower::offset_value(robot, i, params))
            .collect::<Result<Vec<f64>>>()?;
        let bilinear = ops
            .iter()
            .map(|op| match *op {
                Op::Add(a, b) => Some(Bilinear {
                    a,
                    b,
                    c: [0.0, 1.0, 1.0],
                }),
                Op::Sub(a, b) => Some(Bilinear {
                    a,
                    b,
                    c: [0.0, 1.0, -1.0],
                }),
                Op::Mul(a, b) => Some(Bilinear {
                    a,
                    b,
                    c: [1.0, 0.0, 0.0],
                }),
                Op::Neg(a) => Some(Bilinear {
                    a,
                    b: a,
                    c: [0.0, -1.0, 0.0],
                }),
                Op::Div(..) | Op::Sqrt(_) => None,
            })
            .collect();
        Ok(YbProgram {
            consts,
            leaves,
            ops,
            bilinear,
            outs,
            offsets,
        })
    }

    /// Y_b at a state (vectors of length n) into `out` (n·p_b, row-major); `vals` and `trig`
    /// are scratch.
    fn eval(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        vals: &mut Vec<f64>,
        trig: &mut Vec<(f64, f64)>,
        out: &mut [f64],
    ) {
        trig.clear();
        trig.extend(q.iter().zip(&self.offsets).map(|(q, o)| (q + o).sin_cos()));
        let (nc, nl) = (self.consts.len(), self.leaves.len());
        let total = nc + nl + self.ops.len();
        if vals.len() != total {
            vals.clear();
            vals.resize(total, 0.0);
            vals[..nc].copy_from_slice(&self.consts);
        }
        for (v, leaf) in vals[nc..nc + nl].iter_mut().zip(&self.leaves) {
            *v = match *leaf {
                Leaf::Cos(j) => trig[j as usize].1,
                Leaf::Sin(j) => trig[j as usize].0,
                Leaf::Q(j) => q[j as usize],
                Leaf::Qd(j) => qd[j as usize],
                Leaf::Qdd(j) => qdd[j as usize],
                Leaf::Sgn(j) => {
                    let x = qd[j as usize];
                    if x > 0.0 {
                        1.0
                    } else if x < 0.0 {
                        -1.0
                    } else {
                        0.0
                    }
                }
            };
        }
        if let Some(lin) = &self.bilinear {
            // No division or root: every operation is c0·a·b + c1·a + c2·b, evaluated
            // without a branch per operation (a mispredicted branch costs more than the
            // arithmetic). An overflow still ends as a non-finite value (inf·0 is NaN).
            for (k, op) in lin.iter().enumerate() {
                let (a, b) = (vals[op.a as usize], vals[op.b as usize]);
                vals[nc + nl + k] = op.c[0] * a * b + op.c[1] * a + op.c[2] * b;
            }
        } else {
            self.eval_ops(vals, nc + nl);
        }
        for (o, &k) in out.iter_mut().zip(&self.outs) {
            *o = vals[k as usize];
        }
    }

    fn eval_ops(&self, vals: &mut [f64], first: usize) {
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
}

impl Identifier {
    /// Derives the regressor and the exact base parameters of `robot`; `overrides` give values
    /// (`name → value`) to parameters as in [`Robot::param_values`] (such parameters must
    /// have been kept symbolic when loading for the value to take effect).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an override naming no parameter or a robot without identifiable
    /// parameters; [`Error::Unbound`] naming a kinematic symbol (one that occurs in Y_b)
    /// without a value.
    pub fn new(robot: &Robot, overrides: &[(String, f64)]) -> Result<Identifier> {
        let params = robot.param_values(overrides)?;
        let reg = Regressor::new(robot);
        let base = reg.base_params();
        let n = robot.dof();
        if base.is_empty() {
            return Err(Error::Invalid(format!(
                "{} has no identifiable dynamic parameters (its regressor is zero)",
                robot.name
            )));
        }
        // Any free symbol makes its polynomial NaN at any state (NaN·0 is NaN), so one
        // evaluation at q = q̇ = q̈ = 0 names every kinematic symbol without a value.
        let zero = State {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        };
        Binding::new(&reg.robot, &params, &zero)?.eval_mat(&base.yb)?;
        let mut id = Identifier {
            reg,
            base,
            params,
            robot_name: robot.name.clone(),
            fast: None,
        };
        // The compiled graph is used only where it agrees with the exact polynomials.
        if let Ok(prog) = YbProgram::build(&id.reg, &id.base, &id.params) {
            if id.agrees(&prog) {
                id.fast = Some(prog);
            }
        }
        Ok(id)
    }

    /// Does `prog` give Y_b at a few generic states (to rounding)?
    fn agrees(&self, prog: &YbProgram) -> bool {
        let n = self.reg.robot.dof();
        let pb = self.base.len();
        let (mut vals, mut trig, mut out) = (Vec::new(), Vec::new(), vec![0.0; n * pb]);
        (1..=3).all(|k| {
            let at = |c: f64| -> Vec<f64> {
                (0..n).map(|i| (c * (k * 7 + i + 1) as f64).sin()).collect()
            };
            let (q, qd, qdd) = (at(0.731), at(1.377), at(2.093));
            let Ok(exact) = self.yb_at(&q, &qd, &qdd) else {
                return false;
            };
            prog.eval(&q, &qd, &qdd, &mut vals, &mut trig, &mut out);
            let scale = exact.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
            exact
                .iter()
                .flatten()
                .zip(&out)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * scale)
        })
    }

    /// Y_b at a sample into `out` (n·p_b, row-major), through the compiled graph when there
    /// is one.
    fn yb_into(&self, s: &Sample, scratch: &mut Scratch, out: &mut [f64]) -> Result<()> {
        match &self.fast {
            Some(prog) => {
                prog.eval(
                    &s.q,
                    &s.qd,
                    &s.qdd,
                    &mut scratch.vals,
                    &mut scratch.trig,
                    out,
                );
                if out.iter().any(|x| !x.is_finite()) {
                    return Err(Error::Invalid(
                        "the regressor overflows at this state (values too large for f64)"
                            .to_string(),
                    ));
                }
            }
            None => {
                let yb = self.yb_at(&s.q, &s.qd, &s.qdd)?;
                for (o, x) in out.iter_mut().zip(yb.iter().flatten()) {
                    *o = *x;
                }
            }
        }
        Ok(())
    }

    /// A streaming least-squares problem for this robot: push samples one by one
    /// ([`Accumulator::push`]), then [`Accumulator::finish`]. Memory is independent of the
    /// number of samples.
    pub fn accumulator(&self) -> Accumulator<'_> {
        let pb = self.base.len();
        let p1 = pb + 1;
        Accumulator {
            ident: self,
            samples: 0,
            rows: 0,
            r: vec![0.0; p1 * p1],
            block: vec![0.0; BLOCK_STRIDE * p1],
            lead: Vec::with_capacity(BLOCK_ROWS),
            cols: Vec::new(),
            order: Vec::new(),
            yb: vec![0.0; self.reg.robot.dof() * pb],
            scratch: Scratch::default(),
        }
    }

    /// Is Y_b evaluated through the compiled Newton–Euler graph (fast), rather than term by
    /// term from the polynomials (the fallback where the graph cannot be built or disagrees)?
    pub fn uses_compiled_regressor(&self) -> bool {
        self.fast.is_some()
    }

    /// The regressor (standard parameters and Y) the identification is built on.
    pub fn regressor(&self) -> &Regressor {
        &self.reg
    }

    /// The exact base parameters being identified.
    pub fn base(&self) -> &BaseParams {
        &self.base
    }

    /// Names of the base parameters.
    pub fn names(&self) -> Vec<String> {
        self.base.params.iter().map(|b| b.name.clone()).collect()
    }

    /// The fewest samples an identification accepts: n·N must exceed p_b.
    pub fn min_samples(&self) -> usize {
        self.base.len() / self.reg.robot.dof().max(1) + 1
    }

    /// Y_b evaluated at one state, n × p_b (row-major).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a malformed state or a regressor that overflows f64.
    pub fn yb_at(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<Vec<f64>>> {
        let state = State {
            q: q.to_vec(),
            qd: qd.to_vec(),
            qdd: qdd.to_vec(),
        }
        .validated(self.reg.robot.dof())?;
        let yb = Binding::new(&self.reg.robot, &self.params, &state)?.eval_mat(&self.base.yb)?;
        if yb.iter().flatten().any(|x| !x.is_finite()) {
            return Err(Error::Invalid(
                "the regressor overflows at this state (values too large for f64)".to_string(),
            ));
        }
        Ok(yb)
    }

    /// Identifies the base parameters from `samples` by least squares (the rows streamed
    /// through an [`Accumulator`]: QR updates, then an SVD of R).
    ///
    /// # Errors
    /// [`Error::Invalid`] when there are too few samples (n·N must exceed p_b; the message
    /// says how many are needed), a sample has vectors of the wrong length or non-finite
    /// values, or the regressor overflows.
    pub fn identify(&self, samples: &[Sample]) -> Result<Identification> {
        let mut acc = self.accumulator();
        for s in samples {
            acc.push(s)?;
        }
        acc.finish()
    }

    /// [`Identifier::identify`] the direct way, as a reference: the whole stacked Ȳ_b
    /// (memory nN × p_b) and its SVD. Same results to rounding.
    ///
    /// # Errors
    /// As [`Identifier::identify`].
    pub fn identify_dense(&self, samples: &[Sample]) -> Result<Identification> {
        let n = self.reg.robot.dof();
        let pb = self.base.len();
        let rows = n * samples.len();
        if rows <= pb {
            return Err(Error::Invalid(format!(
                "too few samples: identifying the {pb} base parameters of {} needs more torque \
                 values than parameters, i.e. at least {} samples of its {n} joints; got {}",
                self.robot_name,
                self.min_samples(),
                samples.len()
            )));
        }
        let mut ybar = DMatrix::<f64>::zeros(rows, pb);
        let mut tau = DVector::<f64>::zeros(rows);
        for (k, s) in samples.iter().enumerate() {
            check_sample(k, s, n)?;
            let yb = self
                .yb_at(&s.q, &s.qd, &s.qdd)
                .map_err(|e| Error::Invalid(format!("sample {}: {e}", k + 1)))?;
            for (i, row) in yb.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    ybar[(k * n + i, j)] = *x;
                }
                tau[k * n + i] = s.tau[i];
            }
        }
        let mut id = solve(&ybar, &tau, 0.0, rows)?;
        id.names = self.names();
        Ok(id)
    }
}

/// Rows per block of [`Accumulator`]'s QR updates.
const BLOCK_ROWS: usize = 512;

/// Column stride of the pending block: not a multiple of 4 KiB, so that the columns of one
/// row do not all fall into the same cache set.
const BLOCK_STRIDE: usize = BLOCK_ROWS + 8;

#[derive(Clone, Debug, Default)]
struct Scratch {
    vals: Vec<f64>,
    trig: Vec<(f64, f64)>,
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

impl Accumulator<'_> {
    /// Number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Adds one sample (n rows of Ȳ_b and τ̄).
    ///
    /// # Errors
    /// [`Error::Invalid`] (`sample k: …`) for vectors of the wrong length, non-finite values
    /// or a regressor that overflows.
    pub fn push(&mut self, s: &Sample) -> Result<()> {
        let ident = self.ident;
        let n = ident.reg.robot.dof();
        let pb = ident.base.len();
        let k = self.samples;
        check_sample(k, s, n)?;
        ident
            .yb_into(s, &mut self.scratch, &mut self.yb)
            .map_err(|e| Error::Invalid(format!("sample {}: {e}", k + 1)))?;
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
    /// [`Error::Invalid`] when there are too few samples (n·N must exceed p_b; the message
    /// says how many are needed) or the sums overflow f64.
    pub fn finish(mut self) -> Result<Identification> {
        let ident = self.ident;
        let n = ident.reg.robot.dof();
        let pb = ident.base.len();
        if self.rows <= pb {
            return Err(Error::Invalid(format!(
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
            return Err(Error::Invalid(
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

/// Identifies the base parameters of `robot` from `samples`: builds the exact base
/// parameters, evaluates Y_b at each sample (kinematic values from
/// [`Robot::param_values`]), and solves τ̄ = Ȳ_b π_b by least squares (the rows folded into
/// a QR factorisation as they come, then the SVD of R: see [`Accumulator`]).
/// Poorly exciting data (κ(Ȳ_b) > [`COND_WARN`], or rank deficiency σ_min ≤
/// [`RANK_TOL`]·σ_max) still give an estimate (the minimum-norm one), with a warning stating
/// the condition number in [`Identification::warnings`].
///
/// # Errors
/// As [`Identifier::new`] and [`Identifier::identify`].
pub fn identify(robot: &Robot, samples: &[Sample]) -> Result<Identification> {
    identify_with(robot, samples, &[])
}

/// [`identify`] with parameter values `overrides` (`--set NAME=VALUE`).
///
/// # Errors
/// As [`Identifier::new`] and [`Identifier::identify`].
pub fn identify_with(
    robot: &Robot,
    samples: &[Sample],
    overrides: &[(String, f64)],
) -> Result<Identification> {
    Identifier::new(robot, overrides)?.identify(samples)
}

fn check_sample(k: usize, s: &Sample, n: usize) -> Result<()> {
    for (name, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("tau", &s.tau)] {
        if v.len() != n {
            return Err(Error::Invalid(format!(
                "sample {}: `{name}` has {} values but the robot has {n} joints",
                k + 1,
                v.len()
            )));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::Invalid(format!(
                "sample {}: `{name}{}` is {}; every value must be a finite number",
                k + 1,
                i + 1,
                v[i]
            )));
        }
    }
    Ok(())
}

/// Least squares min ‖A π − b‖ through the SVD of A, for the stacked problem (A = Ȳ_b, b = τ̄,
/// `extra_res2` = 0) or its QR-reduced form (A = R, b = z, `extra_res2` = ρ²); `rows` is the
/// number of equations nN. `names` left empty.
fn solve(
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
            Error::Invalid("the singular value decomposition of Ȳ_b did not converge".to_string())
        })?;
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return Err(Error::Invalid(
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

/// The expected CSV header for an `n`-joint robot: `q1..qn,qd1..qdn,qdd1..qddn,tau1..taun`.
pub fn csv_header(n: usize) -> Vec<String> {
    ["q", "qd", "qdd", "tau"]
        .iter()
        .flat_map(|p| (1..=n).map(move |i| format!("{p}{i}")))
        .collect()
}

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

/// Splits a line on `,`, giving each cell trimmed with its 1-based column (in characters).
fn cells(line: &str) -> Vec<(u32, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for cell in line.split(',') {
        let lead = cell.len() - cell.trim_start().len();
        let col = line[..start + lead].chars().count() + 1;
        out.push((to_u32(col), cell.trim()));
        start += cell.len() + 1;
    }
    out
}

/// Reads samples from CSV text (`file_label` names it in messages). The first line must be
/// exactly the header `q1..qn,qd1..qdn,qdd1..qddn,tau1..taun` (whitespace around names is
/// allowed); every other non-blank line holds 4n finite numbers separated by `,`.
///
/// # Errors
/// [`Error::Input`] with file:line:col for a wrong header (the message shows the expected
/// one), a row with the wrong number of cells, or a cell that is not a finite number;
/// [`Error::Invalid`] for `n = 0`.
pub fn read_samples_csv(file_label: &str, text: &str, n: usize) -> Result<Vec<Sample>, Error> {
    SampleReader::new(file_label, text.as_bytes(), n)?.collect()
}

/// The samples of a CSV file as they are read, one line at a time (the format and errors of
/// [`read_samples_csv`]): an iterator of `Result<Sample>` that ends after the first error.
#[derive(Debug)]
pub struct SampleReader<R> {
    label: String,
    input: R,
    n: usize,
    expected: Vec<String>,
    expected_line: String,
    buf: String,
    lno: usize,
    done: bool,
}

impl<R: BufRead> SampleReader<R> {
    /// Reads and checks the header line.
    ///
    /// # Errors
    /// As [`read_samples_csv`] for the header; [`Error::Input`] for a file that cannot be
    /// read or is not UTF-8 text.
    pub fn new(file_label: &str, input: R, n: usize) -> Result<SampleReader<R>> {
        if n == 0 {
            return Err(Error::Invalid(
                "a robot without joints has no samples".to_string(),
            ));
        }
        let expected = csv_header(n);
        let expected_line = expected.join(",");
        let mut rd = SampleReader {
            label: file_label.to_string(),
            input,
            n,
            expected,
            expected_line,
            buf: String::new(),
            lno: 0,
            done: false,
        };
        if !rd.next_line()? {
            return Err(
                Diagnostic::file(file_label, "the file is empty; expected a CSV header")
                    .with_hint(format!("the first line must be `{}`", rd.expected_line))
                    .into(),
            );
        }
        rd.check_header()?;
        Ok(rd)
    }

    /// Reads the next line into `buf` without its line ending; false at the end.
    fn next_line(&mut self) -> Result<bool> {
        self.buf.clear();
        self.lno += 1;
        match self.input.read_line(&mut self.buf) {
            Ok(0) => Ok(false),
            Ok(_) => {
                if self.buf.ends_with('\n') {
                    self.buf.pop();
                    if self.buf.ends_with('\r') {
                        self.buf.pop();
                    }
                }
                if self.lno == 1 && self.buf.starts_with('\u{feff}') {
                    self.buf.drain(..'\u{feff}'.len_utf8());
                }
                Ok(true)
            }
            Err(e) => {
                let msg = if e.kind() == std::io::ErrorKind::InvalidData {
                    "this line is not valid UTF-8 text".to_string()
                } else {
                    format!("cannot read this line: {e}")
                };
                Err(
                    Diagnostic::at(&self.label, Pos::new(to_u32(self.lno), 1), msg)
                        .with_hint("the samples file must be CSV text")
                        .into(),
                )
            }
        }
    }

    fn check_header(&self) -> Result<()> {
        let (header, expected, n) = (&self.buf, &self.expected, self.n);
        let head = cells(header);
        let mismatch = (0..expected.len().max(head.len()))
            .find(|&i| head.get(i).map(|c| c.1) != expected.get(i).map(String::as_str));
        let Some(i) = mismatch else {
            return Ok(());
        };
        let col = match head.get(i) {
            Some((c, _)) => *c,
            None => to_u32(header.chars().count() + 1),
        };
        let what = match (head.get(i), expected.get(i)) {
            (Some((_, got)), Some(want)) => format!("column {} is `{got}`, not `{want}`", i + 1),
            (None, Some(want)) => format!("column {} (`{want}`) is missing", i + 1),
            (Some((_, got)), None) => format!("unexpected extra column `{got}`"),
            (None, None) => String::new(),
        };
        Err(Diagnostic::at(
            &self.label,
            Pos::new(1, col),
            format!(
                "wrong CSV header for a {n}-joint robot: {what}; expected header `{}`",
                self.expected_line
            ),
        )
        .with_hint("the first line names the columns, separated by commas, in exactly this order")
        .into())
    }

    /// The sample on the current line (not blank).
    fn parse_row(&self) -> Result<Sample> {
        let (line, n) = (self.buf.as_str(), self.n);
        let lno = to_u32(self.lno);
        let mut vals = Vec::with_capacity(4 * n);
        let mut count = 0;
        let mut bad = None;
        for cell in line.split(',') {
            if count < 4 * n && bad.is_none() {
                match cell.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => vals.push(x),
                    _ => bad = Some(count),
                }
            }
            count += 1;
        }
        if count != 4 * n {
            // Positions are worked out only for an error (they cost a pass over the line).
            let row = cells(line);
            let col = match row.get(4 * n) {
                Some((c, _)) => *c,
                None => to_u32(line.trim_end().chars().count() + 1),
            };
            return Err(Diagnostic::at(
                &self.label,
                Pos::new(lno, col),
                format!("this row has {count} cells but the header has {}", 4 * n),
            )
            .with_hint(format!(
                "each row holds the values of `{}`",
                self.expected_line
            ))
            .into());
        }
        if let Some(j) = bad {
            let (col, cell) = cells(line)[j];
            let what = if cell.parse::<f64>().is_ok() {
                "is not a finite number"
            } else {
                "is not a number"
            };
            return Err(Diagnostic::at(
                &self.label,
                Pos::new(lno, col),
                format!("`{cell}` (column `{}`) {what}", self.expected[j]),
            )
            .with_hint("every value must be a finite decimal number such as -0.25 or 1.5e-3")
            .into());
        }
        Ok(Sample {
            q: vals[..n].to_vec(),
            qd: vals[n..2 * n].to_vec(),
            qdd: vals[2 * n..3 * n].to_vec(),
            tau: vals[3 * n..].to_vec(),
        })
    }
}

impl<R: BufRead> Iterator for SampleReader<R> {
    type Item = Result<Sample>;

    fn next(&mut self) -> Option<Result<Sample>> {
        if self.done {
            return None;
        }
        loop {
            match self.next_line() {
                Ok(false) => {
                    self.done = true;
                    return None;
                }
                Ok(true) if self.buf.trim().is_empty() => continue,
                Ok(true) => {
                    let s = self.parse_row();
                    self.done = s.is_err();
                    return Some(s);
                }
                Err(e) => {
                    self.done = true;
                    return Some(Err(e));
                }
            }
        }
    }
}

/// Writes samples as CSV with the header of [`read_samples_csv`]; numbers are written with
/// f64 `Display`, which reads back to the same value. A vector shorter than `n` is padded
/// with `NaN` (which [`read_samples_csv`] rejects); extra entries are dropped.
pub fn write_samples_csv(samples: &[Sample], n: usize) -> String {
    let mut s = csv_header(n).join(",");
    s.push('\n');
    for smp in samples {
        let mut first = true;
        for v in [&smp.q, &smp.qd, &smp.qdd, &smp.tau] {
            for i in 0..n {
                if !first {
                    s.push(',');
                }
                first = false;
                let x = v.get(i).copied().unwrap_or(f64::NAN);
                s.push_str(&x.to_string());
            }
        }
        s.push('\n');
    }
    s
}

/// A standard normal number (Box–Muller).
fn normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.gen::<f64>(); // (0, 1]
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A setting of an exciting trajectory ([`excitation_samples`]), as its errors name it: the
/// library says "the base frequency", the command line says `` `--freq` ``
/// ([`excitation_samples_named`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum ExciteSetting {
    /// The duration (s).
    Duration,
    /// The sampling rate (Hz).
    Rate,
    /// The number of harmonics ([`Excitation::harmonics`]).
    Harmonics,
    /// The base frequency (Hz, [`Excitation::base_freq_hz`]).
    Freq,
    /// The amplitude ([`Excitation::amplitude`]).
    Amplitude,
    /// The relative torque noise.
    Noise,
}

impl ExciteSetting {
    /// The library's name of the setting: `the duration`, `the sampling rate`, `the number of
    /// harmonics`, `the base frequency`, `the amplitude`, `the noise level`.
    pub fn describe(self) -> &'static str {
        match self {
            ExciteSetting::Duration => "the duration",
            ExciteSetting::Rate => "the sampling rate",
            ExciteSetting::Harmonics => "the number of harmonics",
            ExciteSetting::Freq => "the base frequency",
            ExciteSetting::Amplitude => "the amplitude",
            ExciteSetting::Noise => "the noise level",
        }
    }
}

/// A number for a message: the shortest text that reads back to `x`, in exponent form when
/// small or large (`1e300`, `1.2e12`, never 300 digits).
fn short(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e7).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Samples of an exciting trajectory ([`Excitation`]) at `rate_hz` for `duration` seconds
/// (t_k = k / `rate_hz`, k = 0 … round(`duration`·`rate_hz`) − 1), with analytic q̇, q̈ and
/// τ from the exact model ([`SymbolicModel::new`], friction included) plus Gaussian noise of
/// standard deviation `noise` × (RMS of that joint's noiseless τ), e.g. 0.01 for 1 %.
/// The trajectory depends only on `ex`; the noise is drawn after the coefficients from the
/// same seed. Every value returned is finite: each is checked after its last operation.
///
/// # Errors
/// [`Error::Invalid`] for non-positive or non-finite settings, no samples or more than
/// [`MAX_SAMPLES`], settings whose trajectory overflows f64 (amplitude × (2π × frequency ×
/// harmonics)², the bound on |q̈|, must be finite), or a torque that is not finite (naming the
/// column, the sample and its time); [`Error::Unbound`] naming a symbol without a value.
pub fn excitation_samples(
    robot: &Robot,
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
) -> Result<Vec<Sample>, Error> {
    excitation_samples_with(robot, &[], ex, duration, rate_hz, noise)
}

/// [`excitation_samples`] with parameter values `overrides` (`--set NAME=VALUE`).
///
/// # Errors
/// As [`excitation_samples`], and [`Error::Invalid`] for an override naming no parameter.
pub fn excitation_samples_with(
    robot: &Robot,
    overrides: &[(String, f64)],
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
) -> Result<Vec<Sample>, Error> {
    let names = |s: ExciteSetting| s.describe().to_string();
    excitation_samples_named(robot, overrides, ex, duration, rate_hz, noise, &names)
}

/// Checks the settings of [`excitation_samples`] before any work, and returns the number of
/// samples. `name` names each setting in the messages (see [`excitation_samples_named`]).
///
/// # Errors
/// [`Error::Invalid`] as [`excitation_samples`] for the settings alone.
pub fn check_excitation(
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
    name: &dyn Fn(ExciteSetting) -> String,
) -> Result<usize, Error> {
    use ExciteSetting as S;
    let positive = |s: ExciteSetting, x: f64| -> Result<()> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(Error::Invalid(format!(
                "{} must be a positive finite number, not {}",
                name(s),
                short(x)
            )))
        }
    };
    positive(S::Duration, duration)?;
    positive(S::Rate, rate_hz)?;
    positive(S::Freq, ex.base_freq_hz)?;
    for (s, x) in [(S::Amplitude, ex.amplitude), (S::Noise, noise)] {
        if !(x.is_finite() && x >= 0.0) {
            return Err(Error::Invalid(format!(
                "{} must be a finite number ≥ 0, not {}",
                name(s),
                short(x)
            )));
        }
    }
    if ex.harmonics == 0 || ex.harmonics > 1000 {
        return Err(Error::Invalid(format!(
            "{} must be between 1 and 1000, not {}",
            name(S::Harmonics),
            ex.harmonics
        )));
    }
    let count = (duration * rate_hz).round();
    if count < 1.0 {
        return Err(Error::Invalid(format!(
            "{} {} s at {} {} Hz gives no samples",
            name(S::Duration),
            short(duration),
            name(S::Rate),
            short(rate_hz)
        )));
    }
    if count > MAX_SAMPLES as f64 {
        return Err(Error::Invalid(format!(
            "{} {} s at {} {} Hz gives {} samples; at most {MAX_SAMPLES} are supported",
            name(S::Duration),
            short(duration),
            name(S::Rate),
            short(rate_hz),
            short(count)
        )));
    }
    // |q_i| ≤ A, |q̇_i| ≤ A ω_f L and |q̈_i| ≤ A (ω_f L)² (the coefficients' scaling), and
    // ω_f L t stays below ω_f L × duration: all must be finite for the trajectory to be.
    let w_top = std::f64::consts::TAU * ex.base_freq_hz * ex.harmonics as f64;
    let qdd_top = ex.amplitude * w_top * w_top;
    let settings = format!(
        "{} {} Hz with {} {} and {} {}",
        name(S::Freq),
        short(ex.base_freq_hz),
        name(S::Harmonics),
        ex.harmonics,
        name(S::Amplitude),
        short(ex.amplitude)
    );
    if !(qdd_top.is_finite() && (w_top * w_top).is_finite()) {
        return Err(Error::Invalid(format!(
            "{settings} makes accelerations beyond the range of f64 (amplitude × (2π × \
             frequency × harmonics)² is {}; f64 ends at about 1.8e308): lower {}, {} or {}",
            short(ex.amplitude * w_top * w_top),
            name(S::Freq),
            name(S::Amplitude),
            name(S::Harmonics)
        )));
    }
    if !(w_top * duration).is_finite() {
        return Err(Error::Invalid(format!(
            "{settings} over {} {} s makes phases beyond the range of f64 (2π × frequency × \
             harmonics × duration is {}): lower {} or {}",
            name(S::Duration),
            short(duration),
            short(w_top * duration),
            name(S::Freq),
            name(S::Duration)
        )));
    }
    Ok(count as usize)
}

/// [`excitation_samples_with`], its messages naming each setting as `name` says (the
/// command line's `` `--freq` ``, the library's "the base frequency").
///
/// # Errors
/// As [`excitation_samples_with`].
pub fn excitation_samples_named(
    robot: &Robot,
    overrides: &[(String, f64)],
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
    name: &dyn Fn(ExciteSetting) -> String,
) -> Result<Vec<Sample>, Error> {
    use ExciteSetting as S;
    let count = check_excitation(ex, duration, rate_hz, noise, name)?;
    let n = robot.dof();
    let params = robot.param_values(overrides)?;
    let model = SymbolicModel::new(robot);
    let tau_polys = model.tau(robot, true);

    let mut rng = rand::rngs::StdRng::seed_from_u64(ex.seed);
    let wf = std::f64::consts::TAU * ex.base_freq_hz;
    let harm = ex.harmonics;
    // coef[i][l] = (a_il, b_il), scaled so that Σ_l (|a| + |b|)/(ω_f l) = amplitude.
    let coef: Vec<Vec<(f64, f64)>> = (0..n)
        .map(|_| {
            let raw: Vec<(f64, f64)> = (0..harm)
                .map(|_| (rng.gen_range(-1.0..=1.0), rng.gen_range(-1.0..=1.0)))
                .collect();
            let bound: f64 = raw
                .iter()
                .enumerate()
                .map(|(l, (a, b))| (a.abs() + b.abs()) / (wf * (l + 1) as f64))
                .sum();
            let k = if bound > 0.0 {
                ex.amplitude / bound
            } else {
                0.0
            };
            raw.into_iter().map(|(a, b)| (a * k, b * k)).collect()
        })
        .collect();

    // The sample, its time and the column of a value that is not finite.
    let at = |step: usize, column: String, x: f64| {
        format!(
            "`{column}` is {} at sample {} (t = {} s)",
            short(x),
            step + 1,
            short(step as f64 / rate_hz)
        )
    };
    let lower_trajectory = format!(
        "lower {}, {} or {}",
        name(S::Freq),
        name(S::Amplitude),
        name(S::Harmonics)
    );
    let mut samples = Vec::with_capacity(count);
    for step in 0..count {
        let t = step as f64 / rate_hz;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            for (l, (a, b)) in coef[i].iter().enumerate() {
                let w = wf * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                q[i] += a / w * s - b / w * c;
                qd[i] += a * c + b * s;
                qdd[i] += w * (b * c - a * s);
            }
        }
        // The state's last operation is above: checked before the model sees it (a NaN
        // would read as a variable without a value).
        for (kind, v) in [("q", &q), ("qd", &qd), ("qdd", &qdd)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::Invalid(format!(
                    "{}: the trajectory does not fit in f64; {lower_trajectory}",
                    at(step, format!("{kind}{}", i + 1), v[i])
                )));
            }
        }
        let state = State { q, qd, qdd };
        let tau = Binding::new(robot, &params, &state)?.eval_vec(&tau_polys)?;
        if let Some(i) = tau.iter().position(|x| !x.is_finite()) {
            return Err(Error::Invalid(format!(
                "{}: the torques overflow along the trajectory (values too large for f64); \
                 {lower_trajectory}, or give the description's values in SI units",
                at(step, format!("tau{}", i + 1), tau[i])
            )));
        }
        let State { q, qd, qdd } = state;
        samples.push(Sample { q, qd, qdd, tau });
    }
    if noise > 0.0 {
        let rms: Vec<f64> = (0..n)
            .map(|i| {
                let ss: f64 = samples.iter().map(|s| s.tau[i] * s.tau[i]).sum();
                let rms = (ss / count as f64).sqrt();
                if rms.is_finite() {
                    return rms;
                }
                // The squares overflow: the same RMS, scaled by the largest |τ_i|.
                let top = samples.iter().map(|s| s.tau[i].abs()).fold(0.0, f64::max);
                let ss: f64 = samples.iter().map(|s| (s.tau[i] / top).powi(2)).sum();
                top * (ss / count as f64).sqrt()
            })
            .collect();
        for s in &mut samples {
            for (i, t) in s.tau.iter_mut().enumerate() {
                *t += noise * rms[i] * normal(&mut rng);
            }
        }
        // The torques' last operation is the noise: checked after it.
        for (step, s) in samples.iter().enumerate() {
            if let Some(i) = s.tau.iter().position(|x| !x.is_finite()) {
                return Err(Error::Invalid(format!(
                    "{} once the noise is added ({} {} × the RMS {} of joint {}'s torques): \
                     the value does not fit in f64 (about 1.8e308); lower {}",
                    at(step, format!("tau{}", i + 1), s.tau[i]),
                    name(S::Noise),
                    short(noise),
                    short(rms[i]),
                    i + 1,
                    name(S::Noise)
                )));
            }
        }
    }
    Ok(samples)
}
