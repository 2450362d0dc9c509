//! Shared helpers for the workspace-level tests, above all an independent numeric reference:
//! plain f64 forward kinematics, recursive Newton–Euler and the Jacobian form of B, written
//! straight from the course's recursions (../shared/course/dynamics.md §9–10, §22). It shares
//! no code with dyngen's symbolic path: only the numbers of the description are taken from a
//! loaded [`dyngen::Robot`]. [`urdf_ref`] is a second reference that reads URDF files itself
//! (trees, locked joints, mimic couplings, a chosen root), independent of dyngen's reader.

use dyngen::{Convention, JointKind, Placement};
use dyngen::{Poly, Robot};
use std::collections::HashMap;

pub mod printed;
pub mod urdf_ref;

type V = [f64; 3];
type M = [[f64; 3]; 3];

fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn mv(m: &M, v: V) -> V {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
fn mm(a: &M, b: &M) -> M {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}
fn tr(a: &M) -> M {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[j][i];
        }
    }
    c
}

/// One link's numbers.
#[derive(Clone, Debug)]
pub struct RefLink {
    /// Revolute (true) or prismatic.
    pub revolute: bool,
    /// DH a, α, d, θ (offsets of the joint variable included in d or θ).
    pub a: f64,
    /// DH α.
    pub alpha: f64,
    /// DH d.
    pub d: f64,
    /// DH θ.
    pub theta: f64,
    /// Mass.
    pub m: f64,
    /// CoM in link frame.
    pub com: V,
    /// Inertia about the CoM in link-frame axes.
    pub inertia: M,
    /// Viscous friction.
    pub fv: f64,
    /// Coulomb friction.
    pub fs: f64,
    /// Reflected rotor inertia kr² Im.
    pub ia: f64,
    /// How the joint places the link.
    pub placement: RefPlacement,
}

/// A joint's placement as numbers.
#[derive(Clone, Debug)]
pub enum RefPlacement {
    /// A DH row (a, α, d, θ above); `modified` for Craig's convention.
    Dh {
        /// Craig's (modified) convention?
        modified: bool,
    },
    /// frame i−1 ← frame i = Trans(pos) · rot · Motion(axis, q).
    General {
        /// Constant rotation.
        rot: M,
        /// Constant origin.
        pos: V,
        /// Unit joint axis (frame i).
        axis: V,
    },
}

/// A robot as plain numbers.
#[derive(Clone, Debug)]
pub struct RefRobot {
    /// Modified (Craig) DH? (The robot's convention; each link's [`RefPlacement`] decides.)
    pub modified: bool,
    /// Links.
    pub links: Vec<RefLink>,
    /// g0 in the world frame.
    pub gravity: V,
    /// World ← frame 0 (rotation, translation).
    pub base: (M, V),
    /// Frame n ← tool.
    pub tool: (M, V),
}

fn num(p: &Poly, vals: &HashMap<dyngen::Var, f64>) -> f64 {
    p.eval(&mut |v| {
        *vals
            .get(&v)
            .unwrap_or_else(|| panic!("reference: unbound symbol in {p:?}"))
    })
}

fn angle_of(cos: &Poly, sin: &Poly, vals: &HashMap<dyngen::Var, f64>) -> f64 {
    num(sin, vals).atan2(num(cos, vals))
}

impl RefRobot {
    /// The numbers of a loaded description; `vals` gives every free symbol a value.
    pub fn new(r: &Robot, vals: &HashMap<dyngen::Var, f64>) -> RefRobot {
        let links = r
            .links()
            .iter()
            .map(|l| {
                let revolute = l.joint() == JointKind::Revolute;
                let (d, theta) = if revolute {
                    (num(l.d(), vals), num(l.offset(), vals))
                } else {
                    (
                        num(l.offset(), vals),
                        angle_of(l.cos_theta(), l.sin_theta(), vals),
                    )
                };
                let placement = match l.placement() {
                    Placement::Dh(c) => RefPlacement::Dh {
                        modified: *c == Convention::Modified,
                    },
                    Placement::General { rot, pos, axis } => RefPlacement::General {
                        rot: std::array::from_fn(|i| {
                            std::array::from_fn(|j| num(&rot[i][j], vals))
                        }),
                        pos: std::array::from_fn(|i| num(&pos[i], vals)),
                        axis: std::array::from_fn(|i| num(&axis[i], vals)),
                    },
                };
                // The description holds m, m·r and I_O; the reference takes the centre of
                // mass and the inertia about it, recovered here in f64.
                let m = num(l.mass(), vals);
                let h: [f64; 3] = std::array::from_fn(|k| num(&l.first_moment()[k], vals));
                let com: [f64; 3] = if m == 0.0 { [0.0; 3] } else { h.map(|x| x / m) };
                let cc: f64 = com.iter().map(|x| x * x).sum();
                let inertia: [[f64; 3]; 3] = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        let shift = if i == j { cc } else { 0.0 } - com[i] * com[j];
                        num(&l.inertia_origin()[i][j], vals) - m * shift
                    })
                });
                RefLink {
                    revolute,
                    a: num(l.a(), vals),
                    alpha: angle_of(l.cos_alpha(), l.sin_alpha(), vals),
                    d,
                    theta,
                    m,
                    com,
                    inertia,
                    fv: l.viscous().map(|p| num(p, vals)).unwrap_or(0.0),
                    fs: l.coulomb().map(|p| num(p, vals)).unwrap_or(0.0),
                    ia: l
                        .motor()
                        .as_ref()
                        .map(|(im, kr)| num(kr, vals).powi(2) * num(im, vals))
                        .unwrap_or(0.0),
                    placement,
                }
            })
            .collect();
        let mat = |m: Option<&dyngen::Mat4>| -> (M, V) {
            match m {
                None => (
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    [0.0; 3],
                ),
                Some(t) => {
                    let mut r = [[0.0; 3]; 3];
                    let mut p = [0.0; 3];
                    for i in 0..3 {
                        for j in 0..3 {
                            r[i][j] = num(&t[i][j], vals);
                        }
                        p[i] = num(&t[i][3], vals);
                    }
                    (r, p)
                }
            }
        };
        RefRobot {
            modified: r.convention() == Convention::Modified,
            links,
            gravity: [
                num(&r.gravity()[0], vals),
                num(&r.gravity()[1], vals),
                num(&r.gravity()[2], vals),
            ],
            base: mat(r.base()),
            tool: mat(r.tool()),
        }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    fn dh(&self, i: usize, q: f64) -> (M, V) {
        let l = &self.links[i];
        let (th, d) = if l.revolute {
            (l.theta + q, l.d)
        } else {
            (l.theta, l.d + q)
        };
        let (ct, st, ca, sa) = (th.cos(), th.sin(), l.alpha.cos(), l.alpha.sin());
        let modified = match &l.placement {
            RefPlacement::Dh { modified } => *modified,
            RefPlacement::General { rot, pos, axis } => {
                // Rotation about the axis by q (revolute) or a slide along it (prismatic).
                let u = *axis;
                if l.revolute {
                    let (c, s) = (q.cos(), q.sin());
                    let k = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
                    let mut m = [[0.0; 3]; 3];
                    for i in 0..3 {
                        for j in 0..3 {
                            let id = if i == j { 1.0 } else { 0.0 };
                            m[i][j] = c * id + s * k[i][j] + (1.0 - c) * u[i] * u[j];
                        }
                    }
                    return (mm(rot, &m), *pos);
                }
                return (*rot, add(*pos, mv(rot, scale(u, q))));
            }
        };
        if modified {
            (
                [
                    [ct, -st, 0.0],
                    [st * ca, ct * ca, -sa],
                    [st * sa, ct * sa, ca],
                ],
                [l.a, -sa * d, ca * d],
            )
        } else {
            (
                [
                    [ct, -st * ca, st * sa],
                    [st, ct * ca, -ct * sa],
                    [0.0, sa, ca],
                ],
                [l.a * ct, l.a * st, d],
            )
        }
    }

    /// World ← frame i for i = 0..=n.
    pub fn frames(&self, q: &[f64]) -> Vec<(M, V)> {
        let mut out = vec![self.base];
        for (i, &qi) in q.iter().enumerate() {
            let (r0, p0) = out[i];
            let (r, p) = self.dh(i, qi);
            out.push((mm(&r0, &r), add(mv(&r0, p), p0)));
        }
        out
    }

    /// Joint axes: (point, unit direction) of each joint in the world frame.
    fn axes(&self, frames: &[(M, V)]) -> Vec<(V, V)> {
        (0..self.n())
            .map(|j| match &self.links[j].placement {
                RefPlacement::Dh { modified: false } => {
                    let (r, p) = frames[j];
                    (p, [r[0][2], r[1][2], r[2][2]])
                }
                RefPlacement::Dh { modified: true } => {
                    let (r, p) = frames[j + 1];
                    (p, [r[0][2], r[1][2], r[2][2]])
                }
                RefPlacement::General { axis, .. } => {
                    let (r, p) = frames[j + 1];
                    (p, mv(&r, *axis))
                }
            })
            .collect()
    }

    /// End-effector pose (4×4).
    pub fn pose(&self, q: &[f64]) -> [[f64; 4]; 4] {
        let f = self.frames(q);
        let (rn, pn) = f[self.n()];
        let (rt, pt) = self.tool;
        let r = mm(&rn, &rt);
        let p = add(mv(&rn, pt), pn);
        let mut t = [[0.0; 4]; 4];
        for i in 0..3 {
            t[i][..3].copy_from_slice(&r[i]);
            t[i][3] = p[i];
        }
        t[3][3] = 1.0;
        t
    }

    /// Geometric Jacobian (6×n, rows v then ω) of the tool origin.
    pub fn jacobian(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let f = self.frames(q);
        let axes = self.axes(&f);
        let pe = {
            let t = self.pose(q);
            [t[0][3], t[1][3], t[2][3]]
        };
        let mut j = vec![vec![0.0; self.n()]; 6];
        for (k, (o, z)) in axes.iter().enumerate() {
            let (v, w) = if self.links[k].revolute {
                (cross(*z, sub(pe, *o)), *z)
            } else {
                (*z, [0.0; 3])
            };
            for r in 0..3 {
                j[r][k] = v[r];
                j[r + 3][k] = w[r];
            }
        }
        j
    }

    /// Recursive Newton–Euler inverse dynamics in the world frame (course §22.4–22.5, with the
    /// recursion carried by the joint axis points so that both DH conventions are covered):
    /// τ = B q̈ + C q̇ + g (+ F_v q̇ + F_s sgn(q̇) when `friction`), with `gravity` scaling g0.
    pub fn rnea(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: bool,
        friction: bool,
    ) -> Vec<f64> {
        let n = self.n();
        let f = self.frames(q);
        let axes = self.axes(&f);
        let mut w = [0.0; 3];
        let mut wd = [0.0; 3];
        // Acceleration of the previous axis point, as a point of the previous link.
        let mut a_prev = if gravity {
            scale(self.gravity, -1.0)
        } else {
            [0.0; 3]
        };
        let mut o_prev = axes.first().map(|a| a.0).unwrap_or([0.0; 3]);
        let mut link_w = Vec::with_capacity(n);
        let mut link_wd = Vec::with_capacity(n);
        let mut link_acc_c = Vec::with_capacity(n);
        let mut pc = Vec::with_capacity(n);
        for i in 0..n {
            let (o, z) = axes[i];
            // Acceleration of point o as a point of link i-1.
            let r = sub(o, o_prev);
            let mut a_o = add(add(a_prev, cross(wd, r)), cross(w, cross(w, r)));
            let w_prev = w;
            if self.links[i].revolute {
                w = add(w_prev, scale(z, qd[i]));
                wd = add(add(wd, scale(z, qdd[i])), scale(cross(w_prev, z), qd[i]));
            } else {
                a_o = add(
                    add(a_o, scale(z, qdd[i])),
                    scale(cross(w_prev, z), 2.0 * qd[i]),
                );
            }
            let (ri, pi) = f[i + 1];
            let c = add(mv(&ri, self.links[i].com), pi);
            let rc = sub(c, o);
            let acc_c = add(add(a_o, cross(wd, rc)), cross(w, cross(w, rc)));
            link_w.push(w);
            link_wd.push(wd);
            link_acc_c.push(acc_c);
            pc.push(c);
            a_prev = a_o;
            o_prev = o;
        }
        let mut tau = vec![0.0; n];
        let mut f_next = [0.0; 3];
        let mut n_next = [0.0; 3]; // moment about the next axis point
        let mut o_next = [0.0; 3];
        for i in (0..n).rev() {
            let l = &self.links[i];
            let (o, z) = axes[i];
            let ri = f[i + 1].0;
            let iw = mm(&mm(&ri, &l.inertia), &tr(&ri));
            let fi = add(f_next, scale(link_acc_c[i], l.m));
            let ni = add(
                add(
                    add(n_next, cross(sub(o_next, o), f_next)),
                    cross(sub(pc[i], o), scale(link_acc_c[i], l.m)),
                ),
                add(mv(&iw, link_wd[i]), cross(link_w[i], mv(&iw, link_w[i]))),
            );
            let mut t = if l.revolute { dot(ni, z) } else { dot(fi, z) };
            t += l.ia * qdd[i];
            if friction {
                t += l.fv * qd[i] + l.fs * sgn(qd[i]);
            }
            tau[i] = t;
            f_next = fi;
            n_next = ni;
            o_next = o;
        }
        tau
    }

    /// B(q) from the course's Jacobian formula B = Σ m J_Pᵀ J_P + J_Oᵀ R I Rᵀ J_O (+ rotors).
    pub fn inertia(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let f = self.frames(q);
        let axes = self.axes(&f);
        let mut b = vec![vec![0.0; n]; n];
        for i in 0..n {
            let l = &self.links[i];
            let (ri, pi) = f[i + 1];
            let c = add(mv(&ri, l.com), pi);
            let iw = mm(&mm(&ri, &l.inertia), &tr(&ri));
            let cols: Vec<(V, V)> = (0..n)
                .map(|j| {
                    if j > i {
                        ([0.0; 3], [0.0; 3])
                    } else if self.links[j].revolute {
                        (cross(axes[j].1, sub(c, axes[j].0)), axes[j].1)
                    } else {
                        (axes[j].1, [0.0; 3])
                    }
                })
                .collect();
            for j in 0..n {
                for k in 0..n {
                    b[j][k] += l.m * dot(cols[j].0, cols[k].0) + dot(cols[j].1, mv(&iw, cols[k].1));
                }
            }
        }
        for (j, l) in self.links.iter().enumerate() {
            b[j][j] += l.ia;
        }
        b
    }

    /// B(q) by the composite-rigid-body algorithm, in the world frame: links i..n are summed
    /// backwards into one composite body (mass M, first moment h = M c, inertia J about the
    /// world origin); a unit acceleration of joint i at rest moves that body only, and the
    /// force and moment it needs, projected on the axes of joints j ≤ i, are B_ji (+ rotors on
    /// the diagonal).
    pub fn crba(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let f = self.frames(q);
        let axes = self.axes(&f);
        let mut b = vec![vec![0.0; n]; n];
        let (mut mass, mut h, mut j_o) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        for i in (0..n).rev() {
            let l = &self.links[i];
            let (ri, pi) = f[i + 1];
            let c = add(mv(&ri, l.com), pi);
            let ic = mm(&mm(&ri, &l.inertia), &tr(&ri));
            // Parallel axes: I_O = I_C + m (|c|² 1 − c cᵀ).
            let cc = dot(c, c);
            for r in 0..3 {
                for s in 0..3 {
                    let delta = if r == s { cc } else { 0.0 };
                    j_o[r][s] += ic[r][s] + l.m * (delta - c[r] * c[s]);
                }
            }
            mass += l.m;
            h = add(h, scale(c, l.m));
            // Unit acceleration of joint i: angular acceleration wd, acceleration a of the
            // body point at the world origin.
            let (o, z) = axes[i];
            let (wd, a) = if l.revolute {
                (z, cross(o, z))
            } else {
                ([0.0; 3], z)
            };
            let force = add(scale(a, mass), cross(wd, h));
            let moment_o = add(mv(&j_o, wd), cross(h, a));
            for (jj, &(oj, zj)) in axes.iter().enumerate().take(i + 1) {
                let v = if self.links[jj].revolute {
                    dot(zj, sub(moment_o, cross(oj, force)))
                } else {
                    dot(zj, force)
                };
                b[jj][i] = v;
                b[i][jj] = v;
            }
            b[i][i] += l.ia;
        }
        b
    }
}

/// sgn(x), 0 at 0 (as the generated friction reads it).
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Every robot description in robots/, sorted by file name.
pub fn robot_paths() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("robots/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    paths.sort();
    paths
}

/// Every URDF description in robots/, sorted by file name.
pub fn urdf_paths() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("robots/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    paths.sort();
    paths
}

/// Relative difference |a − b| / max(1, |a|, |b|)... scaled by `scale`.
pub fn rel_err(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.max(a.abs()).max(b.abs()).max(1e-300)
}

/// The scale of a reference vector for [`rel_err`]: its largest magnitude, at least 1e-3.
pub fn scale_of(v: &[f64]) -> f64 {
    v.iter().fold(1e-3, |a: f64, b| a.max(b.abs()))
}

/// Asserts that `got` has the length of `want` and agrees with it entry by entry to `tol`
/// relative to [`scale_of`]`(want)`; `what` names the quantity in the message.
pub fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let s = scale_of(want);
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            rel_err(*a, *b, s) < tol,
            "{what}[{i}] = {a}, reference {b} (scale {s})"
        );
    }
}

/// A numeric modified-DH chain of `n` revolute joints: twists 0, π/2, −π/2 in turn, lengths
/// and inertial data from a fixed deterministic sequence (physically consistent tensors).
pub fn chain_yaml(n: usize) -> String {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = move |lo: f64, hi: f64| {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        let u = (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        ((lo + (hi - lo) * u) * 1000.0).round() / 1000.0
    };
    let mut y = format!("name: chain{n}\ndh: modified\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 0..n {
        let alpha = ["0", "pi/2", "-pi/2"][i % 3];
        let a = if i % 2 == 1 { next(0.05, 0.3) } else { 0.0 };
        let d = if i % 3 == 1 { next(0.05, 0.3) } else { 0.0 };
        let (m, c) = (
            next(0.5, 3.0),
            [next(-0.05, 0.05), next(-0.05, 0.05), next(-0.05, 0.05)],
        );
        // Principal moments in [0.01, 0.02]: each at most the sum of the other two.
        let (p, q, r) = (next(0.01, 0.02), next(0.01, 0.02), next(0.01, 0.02));
        y += &format!(
            "  - {{joint: revolute, a: {a}, alpha: \"{alpha}\", d: {d}, theta: 0, mass: {m}, \
             com: [{}, {}, {}], inertia: [{p}, {q}, {r}, 0, 0, 0]}}\n",
            c[0], c[1], c[2]
        );
    }
    y
}
