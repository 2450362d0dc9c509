//! Identification of a free-flyer ([`crate::Config::floating`]): the base regressor Y_b of
//! [`crate::lower::floating_regressor`] (NV rows per sample: the base wrench in the base
//! frame, then the joint torques) compiled to a [`Program`], and the samples in Pinocchio's
//! conventions: q of NQ = 7 + n (base position, unit quaternion qx, qy, qz, qw, joints), v,
//! v̇ and τ of NV = 6 + n.

use super::solve::Scratch;
use crate::error::{Error, Result};
use crate::ir::graph::Input;
use crate::ir::Program;
use crate::lower::floating_regressor::FloatingRegressor;
use crate::poly::Var;
use crate::robot::Robot;
use std::collections::HashMap;

/// A free-flyer's Y_b as straight-line code, from the inputs cos θ, sin θ (n each), q (NQ),
/// v, v̇ and sgn v (NV each), in this order.
#[derive(Clone, Debug)]
pub(super) struct FloatingYb {
    prog: Program,
    offsets: Vec<f64>,
    /// The joints n.
    n: usize,
    /// The regressor it is built from (its base parameters are identified).
    pub(super) fr: FloatingRegressor,
}

impl FloatingYb {
    /// The compiled base regressor of the free-flyer `robot` with the values `params`.
    ///
    /// # Errors
    /// As [`FloatingRegressor::new`].
    pub(super) fn new(robot: &Robot, params: &HashMap<Var, f64>) -> Result<FloatingYb> {
        let fr = FloatingRegressor::new(robot, params)?;
        let n = robot.n();
        let (nq, nv) = (7 + n, 6 + n);
        let (g, outs) = &fr.base_regressor;
        let prog = Program::compile(g, outs, |inp| {
            let (k, at, len) = match inp {
                Input::Cos(i) => (i, 0, n),
                Input::Sin(i) => (i, n, n),
                Input::Q(i) => (i, 2 * n, nq),
                Input::Qd(i) => (i, 2 * n + nq, nv),
                Input::Qdd(i) => (i, 2 * n + nq + nv, nv),
                Input::Sgn(i) => (i, 2 * n + nq + 2 * nv, nv),
                other => return Err(Error::Internal(format!("unexpected input {other:?}"))),
            };
            if k as usize >= len {
                return Err(Error::Internal("input out of range".into()));
            }
            Ok(at + k as usize)
        })?;
        let offsets = robot
            .coordinates()
            .iter()
            .map(|&i| crate::lower::offset_value(robot, i, params))
            .collect::<Result<Vec<f64>>>()?;
        Ok(FloatingYb {
            prog,
            offsets,
            n,
            fr,
        })
    }

    /// Y_b at (q, v, v̇) (NQ, NV, NV values) into `out` (NV·P_b, row-major).
    pub(super) fn eval(
        &self,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        scratch: &mut Scratch,
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.n;
        let (nq, nv) = (7 + n, 6 + n);
        let x = &mut scratch.inputs;
        x.clear();
        x.resize(2 * n + nq + 3 * nv, 0.0);
        for (i, o) in self.offsets.iter().enumerate() {
            let (s, c) = (q[7 + i] + o).sin_cos();
            (x[i], x[n + i]) = (c, s);
        }
        let mut at = 2 * n;
        for part in [q, v, a] {
            x[at..at + part.len()].copy_from_slice(part);
            at += part.len();
        }
        for (x, &v) in x[at..].iter_mut().zip(v) {
            *x = if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            };
        }
        self.prog.run_branchless(x, &mut scratch.vals, out);
        if out.iter().any(|x| !x.is_finite()) {
            return Err(Error::Numeric(
                "the regressor overflows at this state (values too large for f64)".to_string(),
            ));
        }
        Ok(())
    }
}
