//! The C files of a floating-base robot ([`crate::lower::floating`]), in Pinocchio's
//! free-flyer conventions, as the Rust emitter's `emit/floating.rs` writes its module:
//! `NAME_N` (joints), `NAME_NQ = 7 + N`, `NAME_NV = 6 + N`, `NAME_JOINTS`; a trig table of the
//! joint angles q[7 + i]; `inverse_dynamics(q, qd, qdd)`, `inertia(q)`, `gravity(q)`,
//! `nonlinear_effects(q, qd)`, `forward_dynamics(q, qd, tau)`, `inertia_inverse(q)`, the
//! derivatives, the named frames, centroidal and contact functions, each with its `*_with(t,
//! …)` form, and `integrate(q, v, dt)` and `difference(q0, q1)` on the configuration space
//! (the Rust module's formulas and branch thresholds, operation for operation).

use super::items::{self, Item};
use super::{c_comment, c_module, check_items, cpp, source_name, CEmitter};
use crate::codegen::{File, Lang, Scalar};
use crate::config::Config;
use crate::error::Result;
use crate::ir::{Func, Function, Lowered};
use crate::lower::floating::FloatingModel;
use crate::lower::Leaves;
use crate::robot::{JointKind, Robot};
use std::fmt::Write as _;

/// The C files (`NAME.h`, `NAME.c`, and `NAME.hpp` for [`Lang::Cpp`]) of the floating robot
/// `robot`.
///
/// # Errors
/// [`Config::validate`]'s, a module name C cannot spell, a parameter without a value, a
/// constant the scalar type cannot hold; as [`FloatingModel::new`].
pub(crate) fn files(robot: &Robot, opts: &Config) -> Result<Vec<File>> {
    opts.validate()?;
    let module = c_module(robot, opts)?;
    let values = robot.param_values(&[])?;
    let leaves = Leaves::new(robot, &values, &[])?;
    let fm = FloatingModel::new(&leaves, robot)?;
    let coords = robot.coordinates();
    let n = coords.len();
    let offsets = coords
        .iter()
        .map(|&i| crate::lower::offset_value(robot, i, &values))
        .collect::<Result<Vec<f64>>>()?;
    let empty = |func: Func| Function {
        func,
        doc: String::new(),
        graph: crate::ir::graph::Graph::new(),
        outputs: Vec::new(),
    };
    // N is the joints' here (the trig table's); every function's sizes are NQ and NV.
    let lowered = Lowered {
        name: robot.name.clone(),
        n,
        p: 0,
        pb: 0,
        revolute: coords
            .iter()
            .map(|&l| robot.links[l].joint == JointKind::Revolute)
            .collect(),
        offsets,
        params: Vec::new(),
        std_names: Vec::new(),
        base_names: Vec::new(),
        functions: Vec::new(),
        pi: empty(Func::StandardParameters),
        pib: empty(Func::BaseParameterValues),
    };
    let (nq, nv) = (fm.nq, fm.nv);
    let e = CEmitter {
        lowered: &lowered,
        scalar: opts.scalar,
        prefix: module.clone(),
        fields: Vec::new(),
        nq,
        qoff: 7,
    };
    let vec = |name: &'static str| vec![(name, vec![nv])];
    let mat = |names: &[&'static str]| -> Vec<(&'static str, Vec<usize>)> {
        names.iter().map(|m| (*m, vec![nv, nv])).collect()
    };
    let mut list = vec![
        Item::plain(
            "inverse_dynamics",
            "tau = B(q) vdot + h(q, v): [the base wrench (force, moment about the base origin, \
             base frame), joint torques] for the configuration q (base position, unit \
             quaternion qx, qy, qz, qw, joints), the velocity `qd` and the acceleration `qdd` \
             (base linear and angular in the base frame, then joint rates).",
            fm.tau.clone(),
            &["qd", "qdd"],
            vec("y"),
        ),
        Item::plain(
            "inertia",
            "The mass matrix B(q), NV x NV (it depends on the joint coordinates only).",
            fm.inertia.clone(),
            &[],
            mat(&["Y"]),
        ),
        Item::plain(
            "gravity",
            "The generalized gravity g(q): the base's rows hold the weight in the base frame.",
            fm.gravity.clone(),
            &[],
            vec("y"),
        ),
        Item::plain(
            "nonlinear_effects",
            "h(q, v) = C(q, v) v + g(q) (+ the description's joint friction).",
            fm.nonlinear_effects.clone(),
            &["qd"],
            vec("y"),
        ),
        Item::plain(
            "forward_dynamics",
            "The acceleration vdot = B^-1 (tau - h) for the generalized force `tau` (B factored \
             leaves first, the base last).",
            fm.forward_dynamics.clone(),
            &["qd", "tau"],
            vec("y"),
        ),
        Item::plain(
            "inertia_inverse",
            "B(q)^-1, NV x NV, as L^-T D^-1 L^-1 from B factored leaves first, the base last.",
            fm.inertia_inverse(),
            &[],
            mat(&["Y"]),
        ),
        Item::plain(
            "inverse_dynamics_derivatives",
            "(dtau/dq, dtau/dv), `d[i][j] = dtau_i/dx_j` (dtau/dvdot = B is `inertia`): the \
             q-derivatives in the tangent space, as Pinocchio's computeRNEADerivatives (the \
             base moved by q + delta: delta = [position, rotation] in the base frame, v held \
             in the base frame); friction's sgn(v) taken as constant. Forward-mode \
             derivatives of the graph of `inverse_dynamics`.",
            fm.inverse_dynamics_derivatives(),
            &["qd", "qdd"],
            mat(&["dtau_dq", "dtau_dqd"]),
        ),
        Item::plain(
            "forward_dynamics_derivatives",
            "(dvdot/dq, dvdot/dv, dvdot/dtau = B^-1) of the forward dynamics at vdot = FD(q, v, \
             tau), `d[i][j] = dvdot_i/dx_j`, q in the tangent space as Pinocchio's \
             computeABADerivatives: -B^-1 dtau/dx at that vdot, from one factorisation of B.",
            fm.forward_dynamics_derivatives(),
            &["qd", "tau"],
            mat(&["dqdd_dq", "dqdd_dqd", "dqdd_dtau"]),
        ),
    ];
    let fr = if robot.frames.is_empty() {
        None
    } else {
        let fr = crate::lower::named_frames::named_frames(&leaves, robot)?;
        list.extend(items::frame_items(robot, &fr, nv));
        Some(fr)
    };
    let cg = crate::lower::named_frames::centroidal(&leaves, robot)?;
    list.extend(items::centroidal_items(&cg, nv));
    if let (false, Some(fr)) = (robot.contacts.is_empty(), &fr) {
        let cd = crate::lower::contacts::contact_dynamics(robot, &fm, fr);
        list.push(items::contact_item(robot, cd, nv));
    }
    check_items(&lowered, &list, opts)?;
    let source = source_name(robot, opts);
    let (upper, ty) = (module.to_uppercase(), e.ty());
    let banner = format!(
        "/* @generated by dyngen from {} — do not edit */\n",
        c_comment(&source)
    );
    let mut h = banner.clone();
    let _ = write!(
        h,
        "/* Floating-base dynamics of `{}` generated by dyngen from `{}`: a free-flyer and {n}
   joints, in Pinocchio's conventions (q = [x, y, z, qx, qy, qz, qw, joints], v = [base
   linear, angular velocity in the base frame, joint rates], tau = [base wrench in the base
   frame, joint torques]), as C99 ({ty}). Every function writes its results into the
   caller's arrays (row-major, the Rust module's shapes), allocates nothing and keeps no
   state; SI units (rad, m, N·m, N, kg). */
{}/* Number of joints (the free-flyer not counted). */
#define {upper}_N {n}

/* Size of q: the base position and unit quaternion, then the joints (7 + N). */
#define {upper}_NQ {nq}

/* Size of v, vdot and tau: the base's six, then the joints (6 + N). */
#define {upper}_NV {nv}

",
        c_comment(&robot.name),
        c_comment(&source),
        e.header_open(),
    );
    h.push_str(&e.joints_table(
        robot,
        "The joints' names, in the order of q and v after the base (depth first from the root).",
    ));
    h.push_str(&items::frame_tables(&module, robot));
    h.push_str(&e.trig_decl());
    let funcs: Vec<&Function> = list.iter().map(|i| &i.f).collect();
    let mut c = e.source_open(&banner, &funcs);
    for it in &list {
        let (hh, cc) = e.item(it, nv);
        h.push_str(&hh);
        c.push_str(&cc);
    }
    let (hh, cc) = configuration_space(&e, nq, nv);
    h.push_str(&hh);
    c.push_str(&cc);
    h.push_str(&e.header_close());
    let c = c.trim_end().to_string() + "\n";
    let mut out = vec![
        File {
            name: format!("{module}.h"),
            text: h,
        },
        File {
            name: format!("{module}.c"),
            text: c,
        },
    ];
    if opts.lang == Lang::Cpp {
        out.push(File {
            name: format!("{module}.hpp"),
            text: cpp::header(&e, &lowered, &source, &list, Some((nq, nv))),
        });
    }
    Ok(out)
}

/// `NAME_integrate(q, v, dt, y)` and `NAME_difference(q0, q1, y)`, C twins of the Rust
/// module's `integrate` and `difference` (the same formulas, operations in the same order and
/// branch thresholds: series below 0.01 rad, the quaternion's below 1e-6, 1e-3 for `float`),
/// and their helpers: (header, source).
fn configuration_space(e: &CEmitter<'_>, nq: usize, nv: usize) -> (String, String) {
    let (p, ty, r) = (&e.prefix, e.ty(), e.restrict());
    let small = if e.scalar == Scalar::F32 { 1e-3 } else { 1e-6 };
    let h = format!(
        "/* The configuration reached from `q` by moving with `v` for `dt` (Pinocchio's
   integrate(model, q, v * dt)): the base by the SE(3) exponential of its body twist (the
   quaternion renormalised), the joints by qdot dt. Result: y. */
void {p}_integrate(const {ty} q[{nq}], const {ty} v[{nv}], {ty} dt, {ty} y[{r}{nq}]);

/* The velocity that moves `q0` to `q1` in unit time (Pinocchio's difference(model, q0, q1)):
   the SE(3) logarithm of M0^-1 M1 for the base, q1 - q0 for the joints. Result: y. */
void {p}_difference(const {ty} q0[{nq}], const {ty} q1[{nq}], {ty} y[{r}{nv}]);

"
    );
    let n = nq - 7;
    let template = "/* a x b. */
static void P_cross3(const TY a[3], const TY b[3], TY out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* a (x) b for quaternions (x, y, z, w). */
static void P_qmul(const TY a[4], const TY b[4], TY out[4])
{
    out[0] = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
    out[2] = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

/* The quaternion q rotating v: q v q*. */
static void P_qrot(const TY q[4], const TY v[3], TY out[3])
{
    TY t[3], ut[3];
    int i;
    P_cross3(q, v, t);
    for (i = 0; i < 3; ++i) {
        t[i] = L(2.0) * t[i];
    }
    P_cross3(q, t, ut);
    for (i = 0; i < 3; ++i) {
        out[i] = v[i] + q[3] * t[i] + ut[i];
    }
}

void P_integrate(const TY q[NQ], const TY v[NV], TY dt, TY y[RNQ])
{
    TY lin[3], w[3], qe[4], wl[3], wwl[3], p[3], q0[4], dp[3], r[4];
    TY t2, t, s, co, k, b, c, n;
    int i;
    for (i = 0; i < 3; ++i) {
        lin[i] = v[i] * dt;
        w[i] = v[3 + i] * dt;
    }
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    t = SQRT(t2);
    /* exp(omega) as a quaternion, and V(omega) = I + b [omega]x + c [omega]x^2 (series
       below 0.01 rad, where the closed forms cancel). */
    s = SIN(L(0.5) * t);
    co = COS(L(0.5) * t);
    k = t < L(SMALL) ? L(0.5) - t2 / L(48.0) : s / t;
    for (i = 0; i < 3; ++i) {
        qe[i] = k * w[i];
    }
    qe[3] = co;
    if (t < L(0.01)) {
        b = L(0.5) - t2 / L(24.0) + t2 * t2 / L(720.0);
        c = L(1.0) / L(6.0) - t2 / L(120.0) + t2 * t2 / L(5040.0);
    } else {
        const TY st = SIN(t);
        const TY ct = COS(t);
        b = (L(1.0) - ct) / t2;
        c = (t - st) / (t2 * t);
    }
    P_cross3(w, lin, wl);
    P_cross3(w, wl, wwl);
    for (i = 0; i < 3; ++i) {
        p[i] = lin[i] + b * wl[i] + c * wwl[i];
    }
    for (i = 0; i < 4; ++i) {
        q0[i] = q[3 + i];
    }
    P_qrot(q0, p, dp);
    P_qmul(q0, qe, r);
    n = SQRT(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (i = 0; i < 3; ++i) {
        y[i] = q[i] + dp[i];
    }
    for (i = 0; i < 4; ++i) {
        y[3 + i] = r[i] / n;
    }
    for (i = 0; i < JOINTS; ++i) {
        y[7 + i] = q[7 + i] + v[6 + i] * dt;
    }
}

void P_difference(const TY q0[NQ], const TY q1[NQ], TY y[RNV])
{
    TY a[4], b[4], r[4], dq[3], p[3], w[3], wp[3], wwp[3];
    TY s, t, k, t2, d;
    int i;
    a[0] = -q0[3];
    a[1] = -q0[4];
    a[2] = -q0[5];
    a[3] = q0[6];
    for (i = 0; i < 4; ++i) {
        b[i] = q1[3 + i];
    }
    P_qmul(a, b, r);
    if (r[3] < L(0.0)) {
        for (i = 0; i < 4; ++i) {
            r[i] = -r[i];
        }
    }
    for (i = 0; i < 3; ++i) {
        dq[i] = q1[i] - q0[i];
    }
    P_qrot(a, dq, p);
    s = SQRT(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    t = L(2.0) * ATAN2(s, r[3]);
    k = s < L(SMALL) ? L(2.0) / r[3] : t / s;
    for (i = 0; i < 3; ++i) {
        w[i] = k * r[i];
    }
    t2 = t * t;
    /* V^-1(omega) = I - 1/2 [omega]x + d [omega]x^2. */
    if (t < L(0.01)) {
        d = L(1.0) / L(12.0) + t2 / L(720.0) + t2 * t2 / L(30240.0);
    } else {
        const TY st = SIN(t);
        const TY ct = COS(t);
        d = (L(1.0) - t * st / (L(2.0) * (L(1.0) - ct))) / t2;
    }
    P_cross3(w, p, wp);
    P_cross3(w, wp, wwp);
    for (i = 0; i < 3; ++i) {
        y[i] = p[i] - L(0.5) * wp[i] + d * wwp[i];
        y[3 + i] = w[i];
    }
    for (i = 0; i < JOINTS; ++i) {
        y[6 + i] = q1[7 + i] - q0[7 + i];
    }
}

";
    let mut c = template
        .replace("P_", &format!("{p}_"))
        .replace("RNQ", &format!("{r}{nq}"))
        .replace("RNV", &format!("{r}{nv}"))
        .replace("NQ", &nq.to_string())
        .replace("NV", &nv.to_string())
        .replace("JOINTS", &n.to_string())
        .replace("SMALL", &format!("{small:?}"))
        .replace("SQRT(", &format!("{}(", e.math("sqrt")))
        .replace("SIN(", &format!("{}(", e.math("sin")))
        .replace("COS(", &format!("{}(", e.math("cos")))
        .replace("ATAN2(", &format!("{}(", e.math("atan2")))
        .replace("TY", ty);
    // Literals of the scalar type: `L(0.5)` as `0.5` (`0.5f` for float).
    while let Some(i) = c.find("L(") {
        let j = i + c[i..].find(')').unwrap_or(0);
        let x: f64 = c[i + 2..j].parse().unwrap_or(f64::NAN);
        c.replace_range(i..=j, &e.lit(x));
    }
    (h, c)
}
