//! The model at a state without closed forms: a Newton–Euler regressor evaluated in numbers,
//! and from it τ, B, C, g, the Jacobian, the pose and exact base parameters.
//!
//! The closed forms of a long chain, or of a file whose angles sit a hair off quarter turns,
//! run to tens of thousands of terms (TIAGo's arm: 74,697 in B): deriving them to evaluate
//! them at one state costs tens of seconds. Here the same quantities come from the recursion,
//! O(n²) per regressor evaluation:
//!
//! - Y(q, q̇, q̈): the Newton–Euler recursion in the world frame, one unit wrench per standard
//!   parameter (linear in them), projected onto the joint axes;
//! - τ = Y π, g = Y(q, 0, 0) π, B's column j = Y(q, 0, e_j) π − g, and the Christoffel-form C
//!   by polarisation of the quadratic h(v) = Y(q, v, 0) π − g (friction excluded):
//!   C_ij = (h(q̇ + e_j) − h(q̇ − e_j))_i / 4, exact since h is exactly quadratic with c_ijk = c_ikj;
//! - the base parameters by exact elimination of Y evaluated at random rational states (in
//!   residues, [`crate::Q::residue`]): a column independent at a random state is independent,
//!   and one dependent at enough random states is dependent but for a chance far below
//!   2⁻⁶⁰ (Schwartz–Zippel), with the same greedy order, and so the same base parameters and
//!   coefficients, as the symbolic elimination.
//!
//! The numbers are [`Q`]: the state enters as residues of its `f64` values, so one
//! implementation gives the `f64` results and the exact structure.

use crate::model::kinematics::dh_transform;
use crate::model::regressor::{ParamKind, StdParam};
use crate::poly::{Poly, Var, Q};
use crate::robot::{JointAxis, JointKind, JointVar, Robot};

type V = [Q; 3];
type M = [[Q; 3]; 3];

fn zero() -> V {
    [Q::ZERO, Q::ZERO, Q::ZERO]
}
fn add(a: &V, b: &V) -> V {
    std::array::from_fn(|i| &a[i] + &b[i])
}
fn sub(a: &V, b: &V) -> V {
    std::array::from_fn(|i| &a[i] - &b[i])
}
fn scale(a: &V, k: &Q) -> V {
    std::array::from_fn(|i| &a[i] * k)
}
fn dot(a: &V, b: &V) -> Q {
    &(&(&a[0] * &b[0]) + &(&a[1] * &b[1])) + &(&a[2] * &b[2])
}
fn cross(a: &V, b: &V) -> V {
    [
        &(&a[1] * &b[2]) - &(&a[2] * &b[1]),
        &(&a[2] * &b[0]) - &(&a[0] * &b[2]),
        &(&a[0] * &b[1]) - &(&a[1] * &b[0]),
    ]
}
fn mat_vec(m: &M, v: &V) -> V {
    std::array::from_fn(|i| dot(&m[i], v))
}
fn mat_mul(a: &M, b: &M) -> M {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            &(&(&a[i][0] * &b[0][j]) + &(&a[i][1] * &b[1][j])) + &(&a[i][2] * &b[2][j])
        })
    })
}
fn column(m: &M, j: usize) -> V {
    std::array::from_fn(|i| m[i][j].clone())
}

/// A polynomial's value with `val` for its variables.
fn eval(p: &Poly, val: &dyn Fn(Var) -> Q) -> Q {
    let mut acc = Q::ZERO;
    for (m, c) in p.terms() {
        let mut t = c.clone();
        for (v, e) in m.factors() {
            let x = val(v);
            for _ in 0..e {
                t = &t * &x;
            }
        }
        acc = &acc + &t;
    }
    acc
}

/// A rigid transform in numbers.
#[derive(Clone)]
struct Pose {
    r: M,
    p: V,
}

impl Pose {
    fn identity() -> Pose {
        Pose {
            r: std::array::from_fn(|i| {
                std::array::from_fn(|j| if i == j { Q::ONE } else { Q::ZERO })
            }),
            p: zero(),
        }
    }
    fn compose(&self, o: &Pose) -> Pose {
        Pose {
            r: mat_mul(&self.r, &o.r),
            p: add(&mat_vec(&self.r, &o.p), &self.p),
        }
    }
    fn of(m: &[[Poly; 4]; 4], val: &dyn Fn(Var) -> Q) -> Pose {
        Pose {
            r: std::array::from_fn(|i| std::array::from_fn(|j| eval(&m[i][j], val))),
            p: std::array::from_fn(|i| eval(&m[i][3], val)),
        }
    }
}

/// The joint values of a state: per joint its position variable's value (cos/sin or the
/// displacement), q̇ and q̈.
pub struct JointState {
    /// (cos θ, sin θ) of a revolute joint's full angle (offset included), or (d, 0) of a
    /// prismatic joint's displacement (offset included).
    pub position: Vec<(Q, Q)>,
    /// q̇.
    pub qd: Vec<Q>,
    /// q̈.
    pub qdd: Vec<Q>,
}

/// Is `robot` entirely numeric (no symbol but the joint state's), so that the recursion can
/// evaluate it?
pub fn is_numeric(robot: &Robot) -> bool {
    let ok = numeric_in(robot);
    geometry_is_numeric(robot)
        && robot.links[..robot.n()].iter().all(|l| {
            ok(l.mass())
                && l.first_moment().iter().all(&ok)
                && l.inertia_origin().iter().flatten().all(&ok)
                && [&l.viscous, &l.coulomb]
                    .iter()
                    .all(|x| x.as_ref().is_none_or(&ok))
                && l.motor.as_ref().is_none_or(|(a, b)| ok(a) && ok(b))
        })
}

/// Whether a polynomial of `robot` has no symbol besides the joint state (and π).
fn numeric_in(robot: &Robot) -> impl Fn(&Poly) -> bool + '_ {
    move |p: &Poly| {
        p.vars()
            .into_iter()
            .all(|v| crate::model::regressor::is_state(robot, v) || v == robot.pi)
    }
}

/// Whether the kinematics and gravity of `robot` are numeric (the joint transforms, axes,
/// base, tool and gravity; no kept constant angle), whatever its inertial data and friction:
/// then the regressor's column dependencies, and so the base parameters, are exact numbers
/// (they depend on the geometry and gravity only).
pub fn geometry_is_numeric(robot: &Robot) -> bool {
    let ok = numeric_in(robot);
    let mat4 = |m: &Option<[[Poly; 4]; 4]>| m.as_ref().is_none_or(|m| m.iter().flatten().all(&ok));
    robot.const_angles.is_empty()
        && robot.gravity.iter().all(&ok)
        && mat4(&robot.base)
        && mat4(&robot.tool)
        && (0..robot.n()).all(|i| {
            let f = dh_transform(robot, i);
            f.r.iter().flatten().chain(&f.p).all(&ok)
                && match robot.links[i].axis() {
                    JointAxis::Own(u) => u.iter().all(&ok),
                    JointAxis::Previous => true,
                }
        })
}

/// Does `robot`'s geometry hold numbers known by their residues (numeric angles with long
/// denominators)?
pub fn has_residues(robot: &Robot) -> bool {
    let res = |p: &Poly| p.terms().iter().any(|(_, c)| c.is_residue());
    (0..robot.n()).any(|i| {
        let f = dh_transform(robot, i);
        f.r.iter().flatten().chain(&f.p).any(res)
    }) || [&robot.base, &robot.tool]
        .iter()
        .any(|m| m.as_ref().is_some_and(|m| m.iter().flatten().any(res)))
}

/// The world-frame kinematics of one state.
struct Frames {
    /// World ← frame i, i = 0..=n.
    frames: Vec<Pose>,
    /// World ← end effector.
    ee: Pose,
    /// Per joint: axis direction and a point on it, world frame.
    axes: Vec<(V, V)>,
}

/// The recursion for one robot.
pub struct Recursion<'a> {
    robot: &'a Robot,
    params: &'a [StdParam],
    /// Values of the standard parameters.
    pi: Vec<Q>,
}

impl<'a> Recursion<'a> {
    /// For `robot` (entirely numeric, see [`is_numeric`]) and its standard parameters.
    pub fn new(robot: &'a Robot, params: &'a [StdParam]) -> Recursion<'a> {
        let none = |_: Var| Q::ZERO;
        let pi = params.iter().map(|p| eval(&p.value, &none)).collect();
        Recursion { robot, params, pi }
    }

    /// The standard parameters' values.
    pub fn pi(&self) -> &[Q] {
        &self.pi
    }

    fn value_of<'s>(&'s self, s: &'s JointState) -> impl Fn(Var) -> Q + 's {
        move |v: Var| {
            if v == self.robot.pi {
                return Q::from_f64(std::f64::consts::PI).residue();
            }
            for (i, l) in self.robot.links.iter().enumerate() {
                match l.q {
                    JointVar::Revolute { angle } if angle == v.index() => {
                        return match v.kind() {
                            crate::poly::VarKind::Cos => s.position[i].0.clone(),
                            crate::poly::VarKind::Sin => s.position[i].1.clone(),
                            crate::poly::VarKind::Plain => Q::ZERO,
                        };
                    }
                    JointVar::Prismatic { d } if d == v => return s.position[i].0.clone(),
                    _ => {}
                }
            }
            Q::ZERO
        }
    }

    fn frames(&self, s: &JointState) -> Frames {
        let r = self.robot;
        let val = self.value_of(s);
        let n = r.n();
        let mut frames = vec![r
            .base
            .as_ref()
            .map_or_else(Pose::identity, |m| Pose::of(m, &val))];
        for i in 0..n {
            let f = dh_transform(r, i);
            let local = Pose {
                r: std::array::from_fn(|a| std::array::from_fn(|b| eval(&f.r[a][b], &val))),
                p: std::array::from_fn(|a| eval(&f.p[a], &val)),
            };
            let next = frames[r.parent_frame(i)].compose(&local);
            frames.push(next);
        }
        let axes = (0..n)
            .map(|j| match r.links[j].axis() {
                JointAxis::Previous => {
                    let f = &frames[r.parent_frame(j)];
                    (column(&f.r, 2), f.p.clone())
                }
                JointAxis::Own(u) => {
                    let u: V = std::array::from_fn(|a| eval(&u[a], &val));
                    let f = &frames[j + 1];
                    (mat_vec(&f.r, &u), f.p.clone())
                }
            })
            .collect();
        let ee = match &r.tool {
            Some(t) => frames[n].compose(&Pose::of(t, &val)),
            None => frames[n].clone(),
        };
        Frames { frames, ee, axes }
    }

    /// Y(q, q̇, q̈), n × p, in the order of the standard parameters.
    pub fn regressor(&self, s: &JointState) -> Vec<Vec<Q>> {
        let val = self.value_of(s);
        let g0: V = std::array::from_fn(|a| eval(&self.robot.gravity[a], &val));
        // The base: at rest, accelerating by −g0.
        self.regressor_moving(s, &(zero(), zero(), scale(&g0, &-Q::ONE)), None)
    }

    /// The regressor with the base frame moving as `base` (ω, ω̇ and the acceleration of its
    /// origin, world frame, gravity included). With `root` (the standard parameters of a
    /// free-flying root body, in its frame 0), the free-flyer's: six rows in front (the
    /// wrench the base receives: force, then moment about the base origin, world axes) and
    /// the root's columns in front of the links'.
    fn regressor_moving(
        &self,
        s: &JointState,
        base: &(V, V, V),
        root: Option<&[StdParam]>,
    ) -> Vec<Vec<Q>> {
        let r = self.robot;
        let n = r.n();
        let k = self.frames(s);
        // Forward: ω, ω̇ and the acceleration of each link frame's origin O_i (world frame),
        // each link from the one it hangs from (or the base).
        let mut motion: Vec<(V, V, V)> = Vec::with_capacity(n);
        for i in 0..n {
            let (w, wd, acc) = r.links[i].parent.map_or(base, |p| &motion[p]).clone();
            let o_prev = &k.frames[r.parent_frame(i)].p;
            let (z, o) = &k.axes[i];
            let oi = &k.frames[i + 1].p;
            // The point of link i−1 on the joint axis, then link i about it.
            let r1 = sub(o, o_prev);
            let a_axis = add(&add(&acc, &cross(&wd, &r1)), &cross(&w, &cross(&w, &r1)));
            let (qd, qdd) = (&s.qd[i], &s.qdd[i]);
            let (w_i, wd_i, a_p) = match r.links[i].joint {
                JointKind::Revolute => {
                    let wz = scale(z, qd);
                    let w_i = add(&w, &wz);
                    let wd_i = add(&add(&wd, &scale(z, qdd)), &cross(&w, &wz));
                    (w_i, wd_i, a_axis)
                }
                JointKind::Prismatic => {
                    let vz = scale(z, qd);
                    let a_p = add(
                        &add(&a_axis, &scale(z, qdd)),
                        &scale(&cross(&w, &vz), &Q::int(2)),
                    );
                    (w.clone(), wd.clone(), a_p)
                }
            };
            let r2 = sub(oi, o);
            let a_i = add(
                &add(&a_p, &cross(&wd_i, &r2)),
                &cross(&w_i, &cross(&w_i, &r2)),
            );
            motion.push((w_i, wd_i, a_i));
        }
        let (rows0, cols0) = match root {
            Some(root) => (6, root.len()),
            None => (0, 0),
        };
        let mut y = vec![vec![Q::ZERO; cols0 + self.params.len()]; rows0 + n];
        let o0 = &k.frames[0].p;
        // The base's rows of a wrench (f, n about `at`), world frame.
        let base_rows = |y: &mut Vec<Vec<Q>>, col: usize, (f, nm): &(V, V), at: &V| {
            let m0 = add(nm, &cross(&sub(at, o0), f));
            for a in 0..3 {
                y[a][col] = f[a].clone();
                y[3 + a][col] = m0[a].clone();
            }
        };
        for (col, p) in root.unwrap_or(&[]).iter().enumerate() {
            if let Some(w) = unit_wrench(p.kind, base, &k.frames[0].r) {
                base_rows(&mut y, col, &w, o0);
            }
        }
        for (col, p) in self.params.iter().enumerate() {
            let col = cols0 + col;
            let i = p.link;
            let row = rows0 + i;
            let wrench = match p.kind {
                ParamKind::IA => {
                    y[row][col] = s.qdd[i].clone();
                    continue;
                }
                ParamKind::FV => {
                    y[row][col] = s.qd[i].clone();
                    continue;
                }
                ParamKind::FS => {
                    y[row][col] = sgn(&s.qd[i]);
                    continue;
                }
                kind => unit_wrench(kind, &motion[i], &k.frames[i + 1].r)
                    .expect("an inertial parameter"),
            };
            let (f, nm) = &wrench;
            let oi = &k.frames[i + 1].p;
            for j in r.path_to_base(i) {
                let (z, o) = &k.axes[j];
                y[rows0 + j][col] = match r.links[j].joint {
                    JointKind::Revolute => dot(z, &add(nm, &cross(&sub(oi, o), f))),
                    JointKind::Prismatic => dot(z, f),
                };
            }
            if root.is_some() {
                base_rows(&mut y, col, &wrench, oi);
            }
        }
        y
    }

    /// Y π with some parameters' values replaced by zero (`keep` false).
    fn tau_with(&self, s: &JointState, keep: &dyn Fn(&StdParam) -> bool) -> Vec<Q> {
        self.times_pi(&self.regressor(s), keep)
    }

    /// `y` π with some parameters' values replaced by zero (`keep` false).
    fn times_pi(&self, y: &[Vec<Q>], keep: &dyn Fn(&StdParam) -> bool) -> Vec<Q> {
        y.iter()
            .map(|row| {
                row.iter()
                    .zip(&self.pi)
                    .zip(self.params)
                    .filter(|(_, p)| keep(p))
                    .fold(Q::ZERO, |acc, ((y, v), _)| &acc + &(y * v))
            })
            .collect()
    }

    /// Y, τ, B, C (Christoffel form), g, J (6 × n, rows v then ω) and the end-effector pose
    /// (4 × 4) at a state.
    pub fn model(&self, s: &JointState, with_friction: bool) -> NumericModel {
        let n = self.robot.n();
        let rigid = |p: &StdParam| !matches!(p.kind, ParamKind::FV | ParamKind::FS);
        let all = |p: &StdParam| with_friction || rigid(p);
        let at = |qd: Vec<Q>, qdd: Vec<Q>| JointState {
            position: s.position.clone(),
            qd,
            qdd,
        };
        let zeros = vec![Q::ZERO; n];
        let y = self.regressor(s);
        let tau = self.times_pi(&y, &all);
        let g = self.tau_with(&at(zeros.clone(), zeros.clone()), &rigid);
        let mut b = vec![vec![Q::ZERO; n]; n];
        for j in 0..n {
            let mut e = zeros.clone();
            e[j] = Q::ONE;
            let col = self.tau_with(&at(zeros.clone(), e), &rigid);
            for i in 0..n {
                b[i][j] = &col[i] - &g[i];
            }
        }
        let quarter = Q::frac(1, 4);
        let mut c = vec![vec![Q::ZERO; n]; n];
        for j in 0..n {
            let mut plus = s.qd.clone();
            let mut minus = s.qd.clone();
            plus[j] = &plus[j] + &Q::ONE;
            minus[j] = &minus[j] - &Q::ONE;
            let hp = self.tau_with(&at(plus, zeros.clone()), &rigid);
            let hm = self.tau_with(&at(minus, zeros.clone()), &rigid);
            for i in 0..n {
                c[i][j] = &(&hp[i] - &hm[i]) * &quarter;
            }
        }
        let k = self.frames(s);
        let pe = &k.ee.p;
        let mut jac = vec![vec![Q::ZERO; n]; 6];
        for (j, (z, o)) in k.axes.iter().enumerate() {
            if !self.robot.supports(j, n - 1) {
                continue; // the end effector does not hang from joint j
            }
            let (v, w) = match self.robot.links[j].joint {
                JointKind::Revolute => (cross(z, &sub(pe, o)), z.clone()),
                JointKind::Prismatic => (z.clone(), zero()),
            };
            for a in 0..3 {
                jac[a][j] = v[a].clone();
                jac[a + 3][j] = w[a].clone();
            }
        }
        let mut pose = vec![vec![Q::ZERO; 4]; 4];
        for a in 0..3 {
            for bb in 0..3 {
                pose[a][bb] = k.ee.r[a][bb].clone();
            }
            pose[a][3] = k.ee.p[a].clone();
        }
        pose[3][3] = Q::ONE;
        NumericModel {
            y,
            tau,
            b,
            c,
            g,
            jacobian: jac,
            pose,
        }
    }

    /// For each standard parameter in order: `None` if its column is independent of the
    /// earlier independent ones, or `Some(list)` with column_p = Σ k · column_j (empty for a
    /// zero column), from Y at random rational states (see the module's documentation).
    pub fn dependencies(&self) -> Vec<Option<Vec<(usize, Q)>>> {
        self.dependencies_with(None)
    }

    /// [`Recursion::dependencies`] of a free-flyer whose root body has the standard
    /// parameters `root` (the base moving at random too: its velocity and acceleration,
    /// gravity included, are free; the rows and columns as [`Recursion::floating_regressor`]'s).
    pub fn floating_dependencies(&self, root: &[StdParam]) -> Vec<Option<Vec<(usize, Q)>>> {
        self.dependencies_with(Some(root))
    }

    /// The free-flyer's regressor, (6 + n) × (10 + p): the rows the wrench the base receives
    /// (force, moment about the base origin, world axes) then the joints', the columns the
    /// root body's `root` parameters then the links', with the base frame moving as `base`
    /// (ω, ω̇ and its origin's acceleration, gravity included: a₀ − g0, world frame).
    pub fn floating_regressor(
        &self,
        root: &[StdParam],
        s: &JointState,
        base: &[[Q; 3]; 3],
    ) -> Vec<Vec<Q>> {
        let [w, wd, a] = base.clone();
        self.regressor_moving(s, &(w, wd, a), Some(root))
    }

    fn dependencies_with(&self, root: Option<&[StdParam]>) -> Vec<Option<Vec<(usize, Q)>>> {
        let rows0 = if root.is_some() { 6 } else { 0 };
        let n = (rows0 + self.robot.n()).max(1);
        let p = self.params.len() + root.map_or(0, <[StdParam]>::len);
        let states = p.div_ceil(n) + 3;
        // A fixed generator: the same description gives the same bytes.
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            // A rational in (−1, 1) with a denominator of 2¹⁶.
            let k = (seed >> 40) as i64 % 65_536;
            Q::frac(k - 32_768, 32_768)
        };
        let mut rows: Vec<Vec<Q>> = Vec::new();
        for _ in 0..states {
            let position = self
                .robot
                .links
                .iter()
                .map(|l| match l.q {
                    JointVar::Revolute { .. } => {
                        // An exact rational point of the unit circle.
                        let t = next();
                        let t2 = &t * &t;
                        let d = &Q::ONE + &t2;
                        (
                            (&(&Q::ONE - &t2) / &d).residue(),
                            (&(&t * &Q::int(2)) / &d).residue(),
                        )
                    }
                    JointVar::Prismatic { .. } => (next().residue(), Q::ZERO),
                })
                .collect();
            let nj = self.robot.n();
            let s = JointState {
                position,
                qd: (0..nj).map(|_| next().residue()).collect(),
                qdd: (0..nj).map(|_| next().residue()).collect(),
            };
            match root {
                None => rows.extend(self.regressor(&s)),
                Some(root) => {
                    let base: [[Q; 3]; 3] =
                        std::array::from_fn(|_| std::array::from_fn(|_| next().residue()));
                    rows.extend(self.floating_regressor(root, &s, &base));
                }
            }
        }
        column_dependencies(&rows, p)
    }
}

impl Recursion<'_> {
    /// The base parameters from [`Recursion::dependencies`] (without the base regressor's
    /// closed forms: `yb` is empty).
    pub fn base_params(&self) -> crate::model::regressor::BaseParams {
        let dep: Vec<crate::model::linsolve::Dependency> = self
            .dependencies()
            .into_iter()
            .map(|d| {
                d.map(|list| {
                    list.into_iter()
                        .map(|(j, k)| (j, crate::model::linsolve::Frac::from(Poly::constant(k))))
                        .collect()
                })
            })
            .collect();
        crate::model::regressor::BaseParams::from_dependencies(self.params, &dep, Vec::new())
    }
}

/// The wrench (force, moment about the body's origin, world frame) of a unit inertial
/// parameter `kind` of a body moving as (ω, ω̇, origin acceleration) with orientation `rot`
/// (world ← body); `None` for the joint parameters (IA, FV, FS).
fn unit_wrench(kind: ParamKind, (w, wd, a): &(V, V, V), rot: &M) -> Option<(V, V)> {
    let unit = |a: usize, b: usize| -> M {
        std::array::from_fn(|x| {
            std::array::from_fn(|yy| {
                if (x == a && yy == b) || (x == b && yy == a) {
                    Q::ONE
                } else {
                    Q::ZERO
                }
            })
        })
    };
    let inertia = |e: M| {
        let rt: M = std::array::from_fn(|x| std::array::from_fn(|yy| rot[yy][x].clone()));
        let iw = mat_mul(&mat_mul(rot, &e), &rt);
        (zero(), add(&mat_vec(&iw, wd), &cross(w, &mat_vec(&iw, w))))
    };
    let moment = |e: usize| {
        let mr = column(rot, e);
        (
            add(&cross(wd, &mr), &cross(w, &cross(w, &mr))),
            cross(&mr, a),
        )
    };
    Some(match kind {
        ParamKind::XX => inertia(unit(0, 0)),
        ParamKind::XY => inertia(unit(0, 1)),
        ParamKind::XZ => inertia(unit(0, 2)),
        ParamKind::YY => inertia(unit(1, 1)),
        ParamKind::YZ => inertia(unit(1, 2)),
        ParamKind::ZZ => inertia(unit(2, 2)),
        ParamKind::MX => moment(0),
        ParamKind::MY => moment(1),
        ParamKind::MZ => moment(2),
        ParamKind::M => (a.clone(), zero()),
        ParamKind::IA | ParamKind::FV | ParamKind::FS => return None,
    })
}

/// sgn as a number.
fn sgn(x: &Q) -> Q {
    if x.is_zero() {
        Q::ZERO
    } else if x.is_negative() {
        -Q::ONE
    } else {
        Q::ONE
    }
}

/// Exact greedy column elimination of a dense matrix (rows × p): each column in order is
/// reduced against the kept ones (partial pivoting on the largest value for the residues'
/// `f64` accuracy; the result does not depend on the pivots).
fn column_dependencies(rows: &[Vec<Q>], p: usize) -> Vec<Option<Vec<(usize, Q)>>> {
    struct Kept {
        pivot: usize,
        vec: Vec<Q>,
        combo: Vec<(usize, Q)>,
    }
    let mut kept: Vec<Kept> = Vec::new();
    let mut out = Vec::with_capacity(p);
    for col in 0..p {
        let mut v: Vec<Q> = rows.iter().map(|r| r[col].clone()).collect();
        // column − Σ f_k kept_k, as coefficients over the original columns.
        let mut combo: Vec<(usize, Q)> = vec![(col, Q::ONE)];
        for k in &kept {
            if v[k.pivot].is_zero() {
                continue;
            }
            let f = &v[k.pivot] / &k.vec[k.pivot];
            for (x, y) in v.iter_mut().zip(&k.vec) {
                if !y.is_zero() {
                    *x = &*x - &(&f * y);
                }
            }
            for (j, c) in &k.combo {
                let t = &f * c;
                match combo.iter_mut().find(|(i, _)| i == j) {
                    Some((_, e)) => *e = &*e - &t,
                    None => combo.push((*j, -t)),
                }
            }
        }
        let pivot = (0..v.len())
            .filter(|&i| !v[i].is_zero())
            .max_by(|&a, &b| v[a].to_f64().abs().total_cmp(&v[b].to_f64().abs()));
        match pivot {
            None => {
                let mut list: Vec<(usize, Q)> = combo
                    .into_iter()
                    .filter(|(j, c)| *j != col && !c.is_zero())
                    .map(|(j, c)| (j, -c))
                    .collect();
                list.sort_by_key(|(j, _)| *j);
                out.push(Some(list));
            }
            Some(pivot) => {
                kept.push(Kept {
                    pivot,
                    vec: v,
                    combo,
                });
                out.push(None);
            }
        }
    }
    out
}

/// The model's values at one state (see [`Recursion::model`]).
pub struct NumericModel {
    /// Y(q, q̇, q̈), n × p.
    pub y: Vec<Vec<Q>>,
    /// τ.
    pub tau: Vec<Q>,
    /// B(q).
    pub b: Vec<Vec<Q>>,
    /// C(q, q̇), Christoffel form.
    pub c: Vec<Vec<Q>>,
    /// g(q).
    pub g: Vec<Q>,
    /// J, 6 × n.
    pub jacobian: Vec<Vec<Q>>,
    /// The end-effector pose, 4 × 4.
    pub pose: Vec<Vec<Q>>,
}
