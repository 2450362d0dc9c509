//! Numeric evaluation of the exact model at a joint state.

use crate::error::{Error, Result};
use crate::model::lagrange::SymbolicModel;
use crate::model::recursive;
use crate::model::regressor::{BaseParams, Regressor, StdParam};
use crate::poly::{Poly, Var, VarKind};
use crate::robot::{JointVar, Robot};
use crate::symbols::Role;
use std::collections::HashMap;

/// A joint state: positions, velocities, accelerations.
///
/// With the feature `serialize` it reads from `{"q": […], "qd": […], "qdd": […]}` (`qd` and
/// `qdd` may be left out; any other key is an error).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct State {
    /// Joint positions q.
    pub q: Vec<f64>,
    /// Joint velocities q̇ (zero if absent).
    pub qd: Vec<f64>,
    /// Joint accelerations q̈ (zero if absent).
    pub qdd: Vec<f64>,
}

// Written out rather than derived, so that no build needs serde's derive macro (and syn for
// the host) for three small types.
#[cfg(feature = "serialize")]
impl<'de> serde::Deserialize<'de> for State {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<State, D::Error> {
        use serde::de::{Error as _, MapAccess, Visitor};
        const FIELDS: &[&str] = &["q", "qd", "qdd"];
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = State;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("struct State")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<State, A::Error> {
                let mut v: [Option<Vec<f64>>; 3] = [None, None, None];
                while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
                    let Some(k) = FIELDS.iter().position(|f| *f == key) else {
                        return Err(A::Error::unknown_field(&key, FIELDS));
                    };
                    if v[k].is_some() {
                        return Err(A::Error::duplicate_field(FIELDS[k]));
                    }
                    v[k] = Some(map.next_value()?);
                }
                let [q, qd, qdd] = v;
                Ok(State {
                    q: q.ok_or_else(|| A::Error::missing_field("q"))?,
                    qd: qd.unwrap_or_default(),
                    qdd: qdd.unwrap_or_default(),
                })
            }
        }
        d.deserialize_struct("State", FIELDS, V)
    }
}

impl State {
    /// Checks lengths (empty `qd`/`qdd` mean zero) and finiteness against an `n`-joint robot,
    /// and fills missing vectors with zeros.
    ///
    /// # Errors
    /// [`Error::Request`] naming the offending vector.
    pub fn validated(&self, n: usize) -> Result<State> {
        let mut s = self.clone();
        for (name, v) in [("q", &mut s.q), ("qd", &mut s.qd), ("qdd", &mut s.qdd)] {
            if v.is_empty() && name != "q" {
                *v = vec![0.0; n];
            }
            if v.len() != n {
                return Err(Error::Request(format!(
                    "`{name}` has {} values but the robot has {n} joints; give {n} comma-separated numbers",
                    v.len()
                )));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::Request(format!(
                    "`{name}[{}]` is {}; every value must be a finite number",
                    i + 1,
                    v[i]
                )));
            }
        }
        Ok(s)
    }
}

/// Numeric values for every variable of a robot at one state (a dense table indexed by the
/// variable, so evaluation does no hashing).
pub struct Binding<'a> {
    robot: &'a Robot,
    values: Vec<f64>,
}

fn slot(v: Var) -> usize {
    v.index() as usize * 3
        + match v.kind() {
            VarKind::Plain => 0,
            VarKind::Cos => 1,
            VarKind::Sin => 2,
        }
}

impl<'a> Binding<'a> {
    /// Binds parameters (`params` from [`Robot::param_values`]) and the state (already
    /// validated). The contact wrench is bound to zero.
    ///
    /// # Errors
    /// [`Error::Unbound`] when a joint offset depends on a free symbol without a value.
    pub fn new(robot: &'a Robot, params: &HashMap<Var, f64>, state: &State) -> Result<Binding<'a>> {
        let mut values = params.clone();
        // The state is over the coordinates; a follower of a coupled joint moves with its
        // leader (q = A q_r + c).
        let (q, qd, qdd) = match crate::model::coupling::Reduction::of(robot) {
            Some(red) if state.q.len() == red.dof() => (
                red.positions(&state.q),
                red.rates(&state.qd),
                red.rates(&state.qdd),
            ),
            _ => (state.q.clone(), state.qd.clone(), state.qdd.clone()),
        };
        for (i, l) in robot.links.iter().enumerate() {
            let off = eval_checked(robot, &l.offset, &values)?;
            match l.q {
                JointVar::Revolute { angle } => {
                    let th = q[i] + off;
                    values.insert(Var::cos(angle), th.cos());
                    values.insert(Var::sin(angle), th.sin());
                }
                JointVar::Prismatic { d } => {
                    values.insert(d, q[i] + off);
                }
            }
            values.insert(l.qd, qd[i]);
            values.insert(l.qdd, qdd[i]);
            let sg = if qd[i] > 0.0 {
                1.0
            } else if qd[i] < 0.0 {
                -1.0
            } else {
                0.0
            };
            values.insert(l.sgn, sg);
        }
        for w in robot.wrench {
            values.insert(w, 0.0);
        }
        let mut dense = vec![f64::NAN; robot.symbols.len() * 3];
        for (v, x) in values {
            if let Some(d) = dense.get_mut(slot(v)) {
                *d = x;
            }
        }
        Ok(Binding {
            robot,
            values: dense,
        })
    }

    /// Sets one variable (e.g. a wrench component).
    pub fn set(&mut self, v: Var, x: f64) {
        if let Some(d) = self.values.get_mut(slot(v)) {
            *d = x;
        }
    }

    /// Evaluates a polynomial.
    ///
    /// # Errors
    /// [`Error::Unbound`] naming the first free symbol without a value.
    pub fn eval(&self, p: &Poly) -> Result<f64> {
        let x = p.eval(&mut |v| self.values.get(slot(v)).copied().unwrap_or(f64::NAN));
        if x.is_nan() {
            // Find the culprit (NaN only arises from an unbound variable: inputs are finite).
            if let Some(v) = p
                .vars()
                .into_iter()
                .find(|v| self.values.get(slot(*v)).is_none_or(|x| x.is_nan()))
            {
                return Err(unbound(self.robot, v));
            }
        }
        Ok(x)
    }

    /// The value bound to a variable (NaN if none).
    pub fn value(&self, v: Var) -> f64 {
        self.values.get(slot(v)).copied().unwrap_or(f64::NAN)
    }

    /// Evaluates a matrix of polynomials.
    ///
    /// # Errors
    /// As [`Binding::eval`].
    pub fn eval_mat(&self, m: &[Vec<Poly>]) -> Result<Vec<Vec<f64>>> {
        m.iter().map(|row| self.eval_vec(row)).collect()
    }

    /// Evaluates a vector of polynomials.
    ///
    /// # Errors
    /// As [`Binding::eval`].
    pub fn eval_vec(&self, v: &[Poly]) -> Result<Vec<f64>> {
        v.iter().map(|p| self.eval(p)).collect()
    }
}

fn eval_checked(robot: &Robot, p: &Poly, values: &HashMap<Var, f64>) -> Result<f64> {
    let mut missing: Option<Var> = None;
    let x = p.eval(&mut |v| match values.get(&v) {
        Some(x) => *x,
        None => {
            missing.get_or_insert(v);
            f64::NAN
        }
    });
    match missing {
        None => Ok(x),
        Some(v) => Err(unbound(robot, v)),
    }
}

fn unbound(robot: &Robot, v: Var) -> Error {
    let name = match (robot.symbols.role(v), v.kind()) {
        (Role::ConstAngle, VarKind::Cos | VarKind::Sin) => {
            let ca = robot.const_angles.iter().find(|c| c.index == v.index());
            let free = ca.map(|c| robot.free_symbols(&c.value)).unwrap_or_default();
            free.first()
                .cloned()
                .unwrap_or_else(|| robot.symbols.name(v).to_string())
        }
        _ => robot.symbols.name(v).to_string(),
    };
    Error::Unbound(name)
}

/// The numeric model at one state, as printed by `dyngen eval`.
///
/// With the feature `serialize` it writes as a JSON object whose keys are the field names, but
/// `B`, `C`, `J`, `Y` and `Yb` for the matrices.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The coordinates' names, in order ([`Robot::joint_names`]).
    pub joints: Vec<String>,
    /// B(q).
    pub b: Vec<Vec<f64>>,
    /// C(q, q̇).
    pub c: Vec<Vec<f64>>,
    /// g(q).
    pub g: Vec<f64>,
    /// τ = B q̈ + C q̇ + g (+ friction when asked).
    pub tau: Vec<f64>,
    /// Geometric Jacobian of the end effector, 6×n (rows v then ω).
    pub j: Vec<Vec<f64>>,
    /// End-effector pose, 4×4.
    pub pose: Vec<Vec<f64>>,
    /// Regressor Y(q, q̇, q̈), n×p (friction columns included when the robot declares friction).
    pub y: Vec<Vec<f64>>,
    /// Standard parameters π from the description.
    pub pi: Vec<f64>,
    /// Base regressor Y_b, n×p_b.
    pub yb: Vec<Vec<f64>>,
    /// Base parameters π_b = K π.
    pub pib: Vec<f64>,
}

#[cfg(feature = "serialize")]
impl serde::Serialize for Evaluation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Evaluation", 11)?;
        st.serialize_field("joints", &self.joints)?;
        st.serialize_field("B", &self.b)?;
        st.serialize_field("C", &self.c)?;
        st.serialize_field("g", &self.g)?;
        st.serialize_field("tau", &self.tau)?;
        st.serialize_field("J", &self.j)?;
        st.serialize_field("pose", &self.pose)?;
        st.serialize_field("Y", &self.y)?;
        st.serialize_field("pi", &self.pi)?;
        st.serialize_field("Yb", &self.yb)?;
        st.serialize_field("pib", &self.pib)?;
        st.end()
    }
}

/// Everything `evaluate` needs, derived once.
pub struct Evaluator<'a> {
    robot: &'a Robot,
    route: Route,
}

/// How an [`Evaluator`] evaluates.
enum Route {
    /// The closed forms: the model, the regressor and the base parameters.
    Closed {
        model: Box<SymbolicModel>,
        reg: Box<Regressor>,
        base: BaseParams,
    },
    /// The Newton–Euler recursion in numbers (see [`crate::model::recursive`]) with exact base
    /// parameters: for entirely numeric robots whose closed forms are long.
    Recursive {
        params: Vec<StdParam>,
        base: BaseParams,
    },
}

/// Whether `robot` is evaluated by the recursion rather than through its closed forms: an
/// entirely numeric robot of 7 joints or more, or one with numeric angles kept by their
/// residues (whose closed forms are long: an angle a hair off a quarter turn keeps every term
/// it would have cancelled).
pub fn evaluates_recursively(robot: &Robot) -> bool {
    // (Coupled joints go through the closed forms, which are reduced to the coordinates.)
    recursive::is_numeric(robot)
        && robot.coupled.is_empty()
        && (robot.n() >= 7 || recursive::has_residues(robot))
}

impl<'a> Evaluator<'a> {
    /// Derives what evaluating `robot` needs: the closed forms, or for a robot that
    /// [`evaluates_recursively`] its standard parameters and exact base parameters.
    pub fn new(robot: &'a Robot) -> Evaluator<'a> {
        if evaluates_recursively(robot) {
            if let Some(e) = Self::recursive(robot) {
                return e;
            }
        }
        let model = SymbolicModel::new(robot);
        let reg = Regressor::new(robot);
        let base = reg.base_params();
        Evaluator {
            robot,
            route: Route::Closed {
                model: Box::new(model),
                reg: Box::new(reg),
                base,
            },
        }
    }

    /// An evaluator by the Newton–Euler recursion, whatever the robot's size (`None` unless
    /// the robot is entirely numeric, and for a robot with coupled joints).
    pub fn recursive(robot: &'a Robot) -> Option<Evaluator<'a>> {
        if !recursive::is_numeric(robot) || !robot.coupled.is_empty() {
            return None;
        }
        let route = {
            let (_, params) = crate::model::regressor::standard_params(robot);
            let base = recursive::Recursion::new(robot, &params).base_params();
            Route::Recursive { params, base }
        };
        Some(Evaluator { robot, route })
    }

    /// Evaluates everything at one state.
    ///
    /// # Errors
    /// [`Error::Request`] for a malformed state, [`Error::Numeric`] for a result that is not
    /// finite (naming the
    /// entry and the state), [`Error::Unbound`] for a free symbol.
    pub fn evaluate(
        &self,
        params: &HashMap<Var, f64>,
        state: &State,
        with_friction: bool,
    ) -> Result<Evaluation> {
        let robot = self.robot;
        let state = state.validated(robot.dof())?;
        let e = match &self.route {
            Route::Closed { model, reg, base } => {
                closed_evaluation(robot, model, reg, base, params, &state, with_friction)?
            }
            Route::Recursive { params: sp, base } => {
                recursive_evaluation(robot, sp, base, params, &state, with_friction)?
            }
        };
        e.check_finite(&state)?;
        Ok(e)
    }
}

/// [`Evaluator::evaluate`] through the closed forms.
fn closed_evaluation(
    robot: &Robot,
    model: &SymbolicModel,
    reg: &Regressor,
    base: &BaseParams,
    params: &HashMap<Var, f64>,
    state: &State,
    with_friction: bool,
) -> Result<Evaluation> {
    let n = robot.dof();
    let bind = Binding::new(robot, params, state)?;
    let b = bind.eval_mat(&model.b)?;
    let c = bind.eval_mat(&model.c)?;
    let g = bind.eval_vec(&model.g)?;
    let fr = if with_friction {
        bind.eval_vec(&model.friction)?
    } else {
        vec![0.0; n]
    };
    let tau = (0..n)
        .map(|i| {
            let bq: f64 = (0..n).map(|j| b[i][j] * state.qdd[j]).sum();
            let cq: f64 = (0..n).map(|j| c[i][j] * state.qd[j]).sum();
            bq + cq + g[i] + fr[i]
        })
        .collect();
    let j = bind.eval_mat(&model.jacobian)?;
    let pose = bind.eval_mat(
        &model
            .kin
            .ee
            .to_mat4()
            .iter()
            .map(|r| r.to_vec())
            .collect::<Vec<_>>(),
    )?;
    let rbind = Binding::new(&reg.robot, params, state)?;
    let y = rbind.eval_mat(&reg.y)?;
    let yb = rbind.eval_mat(&base.yb)?;
    let pi = bind.eval_vec(&reg.pi())?;
    let pib = base.values_f64(&pi, &mut |v| rbind.value(v));
    Ok(Evaluation {
        joints: robot.joint_names(),
        b,
        c,
        g,
        tau,
        j,
        pose,
        y,
        pi,
        yb,
        pib,
    })
}

/// [`Evaluator::evaluate`] through the recursion (the state's values enter as residues of
/// their `f64`s, so the arithmetic is that of `f64`).
fn recursive_evaluation(
    robot: &Robot,
    std_params: &[StdParam],
    base: &BaseParams,
    params: &HashMap<Var, f64>,
    state: &State,
    with_friction: bool,
) -> Result<Evaluation> {
    let num = |x: f64| crate::poly::Q::from_f64(x).residue();
    let mut position = Vec::with_capacity(robot.n());
    for (i, l) in robot.links.iter().enumerate() {
        let off = eval_checked(robot, &l.offset, params)?;
        let x = state.q[i] + off;
        position.push(match l.q {
            JointVar::Revolute { .. } => (num(x.cos()), num(x.sin())),
            JointVar::Prismatic { .. } => (num(x), crate::poly::Q::ZERO),
        });
    }
    let s = recursive::JointState {
        position,
        qd: state.qd.iter().map(|&x| num(x)).collect(),
        qdd: state.qdd.iter().map(|&x| num(x)).collect(),
    };
    let rec = recursive::Recursion::new(robot, std_params);
    let m = rec.model(&s, with_friction);
    let f = |v: &[crate::poly::Q]| v.iter().map(|x| x.to_f64()).collect::<Vec<f64>>();
    let fm = |m: &[Vec<crate::poly::Q>]| m.iter().map(|r| f(r)).collect::<Vec<_>>();
    let y = fm(&m.y);
    let pi = f(rec.pi());
    let idx: Vec<usize> = base.params.iter().map(|b| b.std).collect();
    let yb = y
        .iter()
        .map(|row| idx.iter().map(|&k| row[k]).collect())
        .collect();
    let pib = base.values_f64(&pi, &mut |_| f64::NAN);
    Ok(Evaluation {
        joints: robot.joint_names(),
        b: fm(&m.b),
        c: fm(&m.c),
        g: f(&m.g),
        tau: f(&m.tau),
        j: fm(&m.jacobian),
        pose: fm(&m.pose),
        y,
        pi,
        yb,
        pib,
    })
}

impl Evaluation {
    /// The first entry that is not a finite number, as its JSON key and indices from 0
    /// (`tau[1]`, `B[0][1]`), with its value.
    pub fn first_non_finite(&self) -> Option<(String, f64)> {
        let mat = |name: &str, m: &[Vec<f64>]| {
            m.iter().enumerate().find_map(|(i, row)| {
                let j = row.iter().position(|x| !x.is_finite())?;
                Some((format!("{name}[{i}][{j}]"), row[j]))
            })
        };
        let vec = |name: &str, v: &[f64]| {
            let i = v.iter().position(|x| !x.is_finite())?;
            Some((format!("{name}[{i}]"), v[i]))
        };
        // In the order of the JSON output.
        mat("B", &self.b)
            .or_else(|| mat("C", &self.c))
            .or_else(|| vec("g", &self.g))
            .or_else(|| vec("tau", &self.tau))
            .or_else(|| mat("J", &self.j))
            .or_else(|| mat("pose", &self.pose))
            .or_else(|| mat("Y", &self.y))
            .or_else(|| vec("pi", &self.pi))
            .or_else(|| mat("Yb", &self.yb))
            .or_else(|| vec("pib", &self.pib))
    }

    /// Fails when any entry is not finite (an overflow of f64), naming the entry and `state`.
    ///
    /// # Errors
    /// [`Error::Numeric`]: `` `tau[1]` is inf at q = [..], qd = [..], qdd = [..] ``.
    pub fn check_finite(&self, state: &State) -> Result<()> {
        match self.first_non_finite() {
            None => Ok(()),
            Some((entry, x)) => Err(Error::Numeric(format!(
                "`{entry}` is {x} at q = {:?}, qd = {:?}, qdd = {:?} (indices from 0, as in the \
                 JSON output): the value does not fit in f64; the state or the parameters are \
                 too large",
                state.q, state.qd, state.qdd
            ))),
        }
    }
}

/// Evaluates the model (and the regressor, derived on the way) at one state through the
/// closed forms; for many states build an [`Evaluator`] once instead.
///
/// # Errors
/// [`Error::Request`] for a malformed state, [`Error::Unbound`] for a free symbol.
pub fn evaluate(
    robot: &Robot,
    model: &SymbolicModel,
    params: &HashMap<Var, f64>,
    state: &State,
    with_friction: bool,
) -> Result<Evaluation> {
    let reg = Regressor::new(robot);
    let base = reg.base_params();
    Evaluator {
        robot,
        route: Route::Closed {
            model: Box::new(model.clone()),
            reg: Box::new(reg),
            base,
        },
    }
    .evaluate(params, state, with_friction)
}
