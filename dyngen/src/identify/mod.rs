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
//! let robot = Robot::from_yaml("pendulum.yaml", yaml, &Config::new()).unwrap();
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

mod excite;
mod excite_floating;
mod floating;
mod samples;
mod solve;

pub use excite::{
    check_excitation, excitation_samples, excitation_samples_named, excitation_samples_with,
    Excitation, ExciteSetting, MAX_SAMPLES,
};
pub use samples::{
    csv_header, csv_header_floating, read_samples_csv, write_samples_csv,
    write_samples_csv_floating, SampleReader,
};
pub use solve::{Accumulator, COND_WARN, RANK_TOL};

use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id};
use crate::ir::Program;
use crate::lower::{self, regressor_ne};
use crate::model::numeric::{Binding, State};
use crate::model::regressor::{BaseParams, Regressor};
use crate::poly::Var;
use crate::robot::Robot;
use nalgebra::{DMatrix, DVector};
use solve::{check_sample, in_sample, solve, Scratch};
use std::collections::HashMap;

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

/// Everything an identification needs, derived once from the robot: the exact base
/// parameters and the numeric values of the kinematic symbols. Reusable for many data sets.
#[derive(Clone, Debug)]
pub struct Identifier {
    reg: Regressor,
    base: BaseParams,
    params: HashMap<Var, f64>,
    robot_name: String,
    /// Y_b as a compiled expression graph (checked against the polynomials), if it lowers.
    fast: Option<CompiledYb>,
    /// A free-flyer's compiled Y_b (NV rows; then `reg` holds its standard parameters, the
    /// root's first, and no closed forms).
    floating: Option<floating::FloatingYb>,
}

/// The base regressor Y_b as straight-line code: the expression graph the code generator
/// builds for `base_regressor` (Newton–Euler projections, a few hundred operations for a
/// 6-joint arm instead of thousands of polynomial terms), compiled to a [`Program`] whose
/// inputs are cos θ, sin θ, q, q̇, q̈ and sgn q̇ (n values each, in this order).
#[derive(Clone, Debug)]
struct CompiledYb {
    /// Outputs row-major n × p_b.
    prog: Program,
    offsets: Vec<f64>,
}

impl CompiledYb {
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
                        .ok_or_else(|| Error::Internal("no column".into()))?;
                    outs.push(
                        *col.get(i)
                            .ok_or_else(|| Error::Internal("no entry".into()))?,
                    );
                }
            }
            let ops = g.count(&outs).arith();
            if best.as_ref().is_none_or(|b| ops < b.0) {
                best = Some((ops, g, outs));
            }
        }
        let (_, g, outs) = best.ok_or_else(|| Error::Internal("no graph".into()))?;
        let prog = Program::compile(&g, &outs, |inp| {
            // The regressor reads the state, never τ, π or `Params`.
            let (kind, j) = inp
                .joint_slot()
                .filter(|&(kind, _)| kind < 6)
                .ok_or_else(|| Error::Internal(format!("unexpected input {inp:?}")))?;
            if j as usize >= n {
                return Err(Error::Internal("input out of range".into()));
            }
            Ok(kind * n + j as usize)
        })?;
        let offsets = (0..n)
            .map(|i| lower::offset_value(robot, i, params))
            .collect::<Result<Vec<f64>>>()?;
        Ok(CompiledYb { prog, offsets })
    }

    /// Y_b at a state (vectors of length n) into `out` (n·p_b, row-major).
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
        let n = self.offsets.len();
        let x = &mut scratch.inputs;
        x.clear();
        x.resize(6 * n, 0.0);
        for (i, (q, o)) in q.iter().zip(&self.offsets).enumerate() {
            let (s, c) = (q + o).sin_cos();
            (x[i], x[n + i]) = (c, s);
        }
        x[2 * n..3 * n].copy_from_slice(q);
        x[3 * n..4 * n].copy_from_slice(qd);
        x[4 * n..5 * n].copy_from_slice(qdd);
        for (x, &v) in x[5 * n..].iter_mut().zip(qd) {
            *x = if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            };
        }
        self.prog.run_branchless(x, &mut scratch.vals, out);
    }
}

impl Identifier {
    /// Derives the regressor and the exact base parameters of `robot`; `overrides` give values
    /// (`name → value`) to parameters as in [`Robot::param_values`] (such parameters must
    /// have been kept symbolic when loading for the value to take effect).
    ///
    /// # Errors
    /// The error of [`Robot::param_values`] for an override naming no parameter;
    /// [`Error::Identification`] for a robot without identifiable parameters;
    /// [`Error::Unbound`] naming a kinematic symbol (one that occurs in Y_b) without a value.
    pub fn new(robot: &Robot, overrides: &[(String, f64)]) -> Result<Identifier> {
        let params = robot.param_values(overrides)?;
        if robot.floating().is_some() {
            let fy = floating::FloatingYb::new(robot, &params)?;
            return Ok(Identifier {
                reg: Regressor {
                    robot: robot.clone(),
                    params: fy.fr.params.clone(),
                    y: Vec::new(),
                },
                base: fy.fr.base.clone(),
                params,
                robot_name: robot.name.clone(),
                fast: None,
                floating: Some(fy),
            });
        }
        let reg = Regressor::new(robot);
        let base = reg.base_params();
        let n = robot.dof();
        if base.is_empty() {
            return Err(Error::Identification(format!(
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
            floating: None,
        };
        // The compiled graph is used only where it agrees with the exact polynomials.
        if let Ok(prog) = CompiledYb::build(&id.reg, &id.base, &id.params) {
            if id.agrees(&prog) {
                id.fast = Some(prog);
            }
        }
        Ok(id)
    }

    /// Does `prog` give Y_b at a few generic states (to rounding)?
    fn agrees(&self, prog: &CompiledYb) -> bool {
        let n = self.reg.robot.dof();
        let pb = self.base.len();
        let (mut scratch, mut out) = (Scratch::default(), vec![0.0; n * pb]);
        (1..=3).all(|k| {
            let at = |c: f64| -> Vec<f64> {
                (0..n).map(|i| (c * (k * 7 + i + 1) as f64).sin()).collect()
            };
            let (q, qd, qdd) = (at(0.731), at(1.377), at(2.093));
            let Ok(exact) = self.yb_at(&q, &qd, &qdd) else {
                return false;
            };
            prog.eval(&q, &qd, &qdd, &mut scratch, &mut out);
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
        if let Some(fy) = &self.floating {
            return fy.eval(&s.q, &s.qd, &s.qdd, scratch, out);
        }
        match &self.fast {
            Some(prog) => {
                prog.eval(&s.q, &s.qd, &s.qdd, scratch, out);
                if out.iter().any(|x| !x.is_finite()) {
                    return Err(Error::Numeric(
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
        Accumulator::new(self)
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

    /// The fewest samples an identification accepts: n·N must exceed p_b (NV·N for a
    /// free-flyer).
    pub fn min_samples(&self) -> usize {
        self.base.len() / self.rows().max(1) + 1
    }

    /// The torque rows of one sample: n, or NV = 6 + n for a free-flyer.
    pub fn rows(&self) -> usize {
        self.sizes().1
    }

    /// The sizes (of q, of q̇, q̈ and τ) of a sample: (n, n), or (NQ, NV) = (7 + n, 6 + n)
    /// for a free-flyer.
    pub fn sizes(&self) -> (usize, usize) {
        let n = self.reg.robot.dof();
        match self.floating {
            Some(_) => (7 + n, 6 + n),
            None => (n, n),
        }
    }

    /// Y_b evaluated at one state, n × p_b (row-major).
    ///
    /// # Errors
    /// [`Error::Request`] for a malformed state (from [`State::validated`]);
    /// [`Error::Numeric`] for a regressor that overflows f64.
    pub fn yb_at(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<Vec<f64>>> {
        if let Some(fy) = &self.floating {
            let (nq, nv) = self.sizes();
            let s = Sample {
                q: q.to_vec(),
                qd: qd.to_vec(),
                qdd: qdd.to_vec(),
                tau: vec![0.0; nv],
            };
            check_sample(0, &s, (nq, nv)).map_err(|e| match e {
                Error::Request(m) => Error::Request(m.replacen("sample 1: ", "", 1)),
                e => e,
            })?;
            let pb = self.base.len();
            let mut out = vec![0.0; nv * pb];
            fy.eval(q, qd, qdd, &mut Scratch::default(), &mut out)?;
            return Ok(out.chunks(pb.max(1)).map(<[f64]>::to_vec).collect());
        }
        let state = State {
            q: q.to_vec(),
            qd: qd.to_vec(),
            qdd: qdd.to_vec(),
        }
        .validated(self.reg.robot.dof())?;
        let yb = Binding::new(&self.reg.robot, &self.params, &state)?.eval_mat(&self.base.yb)?;
        if yb.iter().flatten().any(|x| !x.is_finite()) {
            return Err(Error::Numeric(
                "the regressor overflows at this state (values too large for f64)".to_string(),
            ));
        }
        Ok(yb)
    }

    /// Identifies the base parameters from `samples` by least squares (the rows streamed
    /// through an [`Accumulator`]: QR updates, then an SVD of R).
    ///
    /// # Errors
    /// [`Error::Identification`] when there are too few samples (n·N must exceed p_b; the
    /// message says how many are needed); [`Error::Request`] (`sample k: …`) when a sample has
    /// vectors of the wrong length or non-finite values; [`Error::Numeric`] when the
    /// regressor or the least-squares sums overflow f64.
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
        let n = self.rows();
        let pb = self.base.len();
        let rows = n * samples.len();
        if rows <= pb {
            return Err(Error::Identification(format!(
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
            check_sample(k, s, self.sizes())?;
            let yb = self
                .yb_at(&s.q, &s.qd, &s.qdd)
                .map_err(|e| in_sample(k, e))?;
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
