//! `dyngen eval` for trees and free-flyers: the recursions' JSON (frames, centroidal
//! quantities, contacts, derivatives) and `eval --floating`.

use super::*;

/// The named frames of a fixed-base robot at the state `s` (see [`frames_json`]) and its
/// centroidal quantities (see [`centroidal_json`]), as one JSON object.
pub(super) fn fixed_frames(
    r: &Robot,
    params: &std::collections::HashMap<dyngen::Var, f64>,
    s: &State,
) -> Result<serde_json::Value, Error> {
    use dyngen::ir::{eval_graph, EvalInput};
    let leaves = dyngen::lower::Leaves::new(r, params, &[])?;
    let (g, outs) = dyngen::lower::named_frames::named_frames(&leaves, r)?;
    let n = r.dof();
    let offsets = offsets(r, params)?;
    let qd = if s.qd.is_empty() {
        vec![0.0; n]
    } else {
        s.qd.clone()
    };
    let input = EvalInput {
        q: &s.q,
        qd: &qd,
        ..EvalInput::default()
    };
    let x = eval_graph(&g, &outs, &offsets, 0, &input);
    let (cg, couts) = dyngen::lower::named_frames::centroidal(&leaves, r)?;
    let cx = eval_graph(&cg, &couts, &offsets, 0, &input);
    if x.iter().chain(&cx).any(|v| !v.is_finite()) {
        return Err(Error::Numeric(
            "a frame's placement, Jacobian or drift, or the centre of mass, is not finite at \
             this state"
                .into(),
        ));
    }
    let mut m = serde_json::Map::new();
    m.insert("frames".into(), frames_json(r, n, &x));
    for (k, v) in centroidal_json(n, &cx) {
        m.insert(k, v);
    }
    Ok(serde_json::Value::Object(m))
}

/// A floating robot's state as given on the command line (q of NQ, the others NV numbers).
pub(super) struct FloatingState {
    pub(super) q: Option<Vec<f64>>,
    pub(super) qd: Option<Vec<f64>>,
    pub(super) qdd: Option<Vec<f64>>,
    pub(super) tau: Option<Vec<f64>>,
}

/// `v` if it has `len` values, else the request error naming it.
pub(super) fn sized(name: &str, v: Vec<f64>, len: usize, what: &str) -> Result<Vec<f64>, Error> {
    if v.len() != len {
        return Err(Error::Request(format!(
            "`{name}` has {} values but the {what} has {len}: give {len}",
            v.len()
        )));
    }
    Ok(v)
}

/// Each coordinate's angle offset (the leaders of coupled joints, not their followers).
pub(super) fn offsets(
    r: &Robot,
    params: &std::collections::HashMap<dyngen::Var, f64>,
) -> Result<Vec<f64>, Error> {
    r.coordinates()
        .into_iter()
        .map(|i| dyngen::lower::offset_value(r, i, params))
        .collect()
}

/// A state for the graphs of [`dyngen::lower::floating::FloatingModel`].
pub(super) struct GraphState<'a> {
    pub(super) q: &'a [f64],
    pub(super) v: &'a [f64],
    pub(super) a: &'a [f64],
    pub(super) tau: Option<&'a [f64]>,
    pub(super) offsets: &'a [f64],
}

impl GraphState<'_> {
    /// The outputs of `graph` at this state (τ zero when not given), for a model of `fm`'s
    /// layout.
    fn eval(
        &self,
        fm: &dyngen::lower::floating::FloatingModel,
        (g, outs): &(dyngen::ir::graph::Graph, Vec<dyngen::ir::graph::Id>),
    ) -> Vec<f64> {
        let zero = vec![0.0; fm.nv];
        let x = dyngen::ir::EvalInput {
            q: self.q,
            qd: self.v,
            qdd: self.a,
            tau: self.tau.unwrap_or(&zero),
            ..dyngen::ir::EvalInput::default()
        };
        let first = if fm.floating { 7 } else { 0 };
        dyngen::ir::eval_graph(g, outs, self.offsets, first, &x)
    }
}

/// NV × NV row-major as rows.
fn rows(x: &[f64], nv: usize) -> Vec<Vec<f64>> {
    x.chunks(nv.max(1)).map(<[f64]>::to_vec).collect()
}

/// "qdd" (with `--tau`) and, with `--derivatives`, "dtau_dq", "dtau_dqd" (at q, v, a),
/// "dqdd_dq" and "dqdd_dqd" (at q, v, τ; τ zero when not given), from the recursions.
pub(super) fn recursion_entries(
    fm: &dyngen::lower::floating::FloatingModel,
    x: &GraphState,
    derivatives: bool,
) -> Vec<(String, serde_json::Value)> {
    let nv = fm.nv;
    let mut out = Vec::new();
    if x.tau.is_some() {
        out.push((
            "qdd".into(),
            serde_json::json!(x.eval(fm, &fm.forward_dynamics)),
        ));
    }
    if derivatives {
        let d = x.eval(fm, &fm.inverse_dynamics_derivatives());
        let f = x.eval(fm, &fm.forward_dynamics_derivatives());
        let n2 = nv * nv;
        for (k, m) in [
            ("dtau_dq", &d[..n2]),
            ("dtau_dqd", &d[n2..2 * n2]),
            ("dqdd_dq", &f[..n2]),
            ("dqdd_dqd", &f[n2..2 * n2]),
        ] {
            out.push((k.into(), serde_json::json!(rows(m, nv))));
        }
    }
    out
}

/// With `--contacts`, `{"qdd": NV, "forces": {NAME: [fx, fy, fz]}}`: the contact dynamics
/// `cd` (of `lower::contacts`) at this state (τ zero when not given), the forces on the robot
/// in world axes.
pub(super) fn contact_entry(
    r: &Robot,
    fm: &dyngen::lower::floating::FloatingModel,
    cd: &(dyngen::ir::graph::Graph, Vec<dyngen::ir::graph::Id>),
    x: &GraphState,
) -> serde_json::Value {
    let y = x.eval(fm, cd);
    let (qdd, f) = y.split_at(fm.nv);
    let mut forces = serde_json::Map::new();
    for (&c, xyz) in r.contacts().iter().zip(f.chunks(3)) {
        forces.insert(r.frames()[c].name.clone(), serde_json::json!(xyz));
    }
    serde_json::json!({"qdd": qdd, "forces": forces})
}

/// `dyngen eval --floating`: the free-flyer model (lower::floating) at one state, as JSON with
/// "joints" (the free-flyer first, as `root_joint`), "nq", "nv", "tau", "B", "C", "g", "h",
/// the centroidal quantities, the named frames and, with `--tau`, "qdd"; with
/// `--derivatives`, the derivatives of [`recursion_entries`]; with `--states FILE`, an array
/// of such objects, one per state of the file.
pub(super) fn eval_floating(
    r: &Robot,
    params: &std::collections::HashMap<dyngen::Var, f64>,
    state: FloatingState,
    states: Option<std::path::PathBuf>,
    friction: bool,
    derivatives: bool,
) -> Result<String, Error> {
    let leaves = dyngen::lower::Leaves::new(r, params, &[])?;
    let rigid = r.rigid();
    let model_robot = if friction { r } else { &rigid };
    let fm = dyngen::lower::floating::FloatingModel::new(&leaves, model_robot)?;
    let (nq, nv) = (fm.nq, fm.nv);
    let what = "floating robot";
    let offsets = offsets(r, params)?;
    let coriolis = dyngen::lower::named_frames::coriolis(&leaves, r)?;
    let frames = if r.frames().is_empty() {
        None
    } else {
        Some(dyngen::lower::named_frames::named_frames(&leaves, r)?)
    };
    let cg = dyngen::lower::named_frames::centroidal(&leaves, r)?;
    // (Contacts are frames too.)
    let contacts = frames
        .as_ref()
        .filter(|_| !r.contacts().is_empty())
        .map(|fr| dyngen::lower::contacts::contact_dynamics(model_robot, &fm, fr));
    let mut joints = vec!["root_joint".to_string()];
    joints.extend(r.joint_names());
    // One state's object.
    let one =
        |q: &[f64], v: &[f64], a: &[f64], t: Option<&[f64]>| -> Result<serde_json::Value, Error> {
            let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-6 {
                return Err(Error::Request(format!(
                    "the base orientation qx, qy, qz, qw = {} has norm {}, not 1: give a unit \
                 quaternion",
                    q[3..7]
                        .iter()
                        .map(|x| num(*x))
                        .collect::<Vec<_>>()
                        .join(", "),
                    num(norm)
                )));
            }
            let x = GraphState {
                q,
                v,
                a,
                tau: t,
                offsets: &offsets,
            };
            let mut out = serde_json::Map::new();
            out.insert("joints".into(), serde_json::json!(joints));
            out.insert("nq".into(), serde_json::json!(nq));
            out.insert("nv".into(), serde_json::json!(nv));
            let entries = [
                ("tau", serde_json::json!(x.eval(&fm, &fm.tau))),
                ("B", serde_json::json!(rows(&x.eval(&fm, &fm.inertia), nv))),
                ("C", serde_json::json!(rows(&x.eval(&fm, &coriolis), nv))),
                ("g", serde_json::json!(x.eval(&fm, &fm.gravity))),
                ("h", serde_json::json!(x.eval(&fm, &fm.nonlinear_effects))),
            ];
            for (k, v) in entries {
                out.insert(k.into(), v);
            }
            out.extend(recursion_entries(&fm, &x, derivatives));
            if let Some(cd) = &contacts {
                out.insert("contacts".into(), contact_entry(r, &fm, cd, &x));
            }
            if let Some(fr) = &frames {
                out.insert("frames".into(), frames_json(r, nv, &x.eval(&fm, fr)));
            }
            for (k, v) in centroidal_json(nv, &x.eval(&fm, &cg)) {
                out.insert(k, v);
            }
            let value = serde_json::Value::Object(out);
            // What is solved with B (q̈, its derivatives, the contacts) needs B nonsingular:
            // a body that moves with no energy gives huge or infinite numbers otherwise.
            let solved = t.is_some() || derivatives || contacts.is_some();
            if solved
                && !dyngen_cli::simulate_floating::positive_definite(&x.eval(&fm, &fm.inertia), nv)
            {
                return Err(Error::Numeric(
                    "the mass matrix B(q) is singular (not positive definite): a body can move \
                     with no kinetic energy (a floating root link without mass or inertia, \
                     say), so the accelerations are not defined; give the root link an \
                     `<inertial>`, or leave out `--floating`"
                        .into(),
                ));
            }
            if let Some(bad) = non_finite(&value) {
                return Err(Error::Numeric(format!(
                "`{bad}` is not finite at this state: the state or the parameters are too large"
            )));
            }
            Ok(value)
        };
    let value = match states {
        Some(path) => {
            let label = clip_path(&path);
            let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
                path: label.clone(),
                source: e,
            })?;
            let list = read_states(&label, &text, (nq, nv))?;
            let zero = vec![0.0; nv];
            let or_zero = |x: &Vec<f64>| {
                if x.is_empty() {
                    zero.clone()
                } else {
                    x.clone()
                }
            };
            let mut out = Vec::with_capacity(list.len());
            for (k, s) in list.iter().enumerate() {
                let e =
                    one(&s.q, &or_zero(&s.qd), &or_zero(&s.qdd), None).map_err(|e| match e {
                        Error::Request(m) => {
                            Error::Request(format!("{label}: state {}: {m}", k + 1))
                        }
                        Error::Numeric(m) => {
                            Error::Numeric(format!("{label}: state {}: {m}", k + 1))
                        }
                        other => other,
                    })?;
                out.push(e);
            }
            serde_json::Value::Array(out)
        }
        None => {
            let q = state.q.ok_or_else(|| {
                Error::Request(format!(
                    "give the configuration with `--q x,y,z,qx,qy,qz,qw,…` ({nq} numbers: the \
                     base position, its unit quaternion, then the joints), or states with \
                     `--states FILE`"
                ))
            })?;
            let q = sized("q", q, nq, what)?;
            let or_zero =
                |name: &str, v: Option<Vec<f64>>| sized(name, v.unwrap_or(vec![0.0; nv]), nv, what);
            let (v, a) = (or_zero("qd", state.qd)?, or_zero("qdd", state.qdd)?);
            let t = state.tau.map(|t| sized("tau", t, nv, what)).transpose()?;
            one(&q, &v, &a, t.as_deref())?
        }
    };
    Ok(serde_json::to_string_pretty(&value).expect("serialisable") + "\n")
}

/// The named frames' JSON, `{NAME: {"pose": 4 × 4, "J": 6 × nv, "Jdot_qd": 6}}`, from the
/// outputs of `named_frames`.
fn frames_json(r: &Robot, nv: usize, x: &[f64]) -> serde_json::Value {
    let per = dyngen::lower::named_frames::per_frame(nv);
    let mut m = serde_json::Map::new();
    for (f, o) in r.frames().iter().zip(x.chunks(per)) {
        let (p, rot, j, d) = (&o[..3], &o[3..12], &o[12..12 + 6 * nv], &o[12 + 6 * nv..]);
        let pose: Vec<Vec<f64>> = (0..4)
            .map(|i| match i {
                3 => vec![0.0, 0.0, 0.0, 1.0],
                _ => vec![rot[3 * i], rot[3 * i + 1], rot[3 * i + 2], p[i]],
            })
            .collect();
        let jr: Vec<&[f64]> = j.chunks(nv.max(1)).collect();
        m.insert(
            f.name.clone(),
            serde_json::json!({"pose": pose, "J": jr, "Jdot_qd": d}),
        );
    }
    serde_json::Value::Object(m)
}

/// "com", "Jcom", "Ag" and "dAg_v" from the outputs of `centroidal`.
fn centroidal_json(nv: usize, x: &[f64]) -> Vec<(String, serde_json::Value)> {
    let rows = |x: &[f64]| x.chunks(nv.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>();
    let (c, rest) = x.split_at(3);
    let (jc, rest) = rest.split_at(3 * nv);
    let (ag, d) = rest.split_at(6 * nv);
    vec![
        ("com".into(), serde_json::json!(c)),
        ("Jcom".into(), serde_json::json!(rows(jc))),
        ("Ag".into(), serde_json::json!(rows(ag))),
        ("dAg_v".into(), serde_json::json!(d)),
    ]
}

/// The key of the first entry of `v` that is not a finite number (serde_json writes them as
/// `null`).
pub(super) fn non_finite(v: &serde_json::Value) -> Option<String> {
    let serde_json::Value::Object(m) = v else {
        return None;
    };
    m.iter().find_map(|(k, x)| {
        let mut stack = vec![x];
        while let Some(x) = stack.pop() {
            match x {
                serde_json::Value::Null => return Some(k.clone()),
                serde_json::Value::Array(a) => stack.extend(a),
                _ => {}
            }
        }
        None
    })
}
