//! The numeric baseline of the benchmarks: a clean, allocation-free, const-generic f64
//! recursive Newton–Euler algorithm and composite-rigid-body algorithm, with every vector in
//! the link's own frame (course §22.6 for standard DH; Craig's form of the same recursions for
//! modified DH). The numbers come from a loaded description (through
//! `dyngen_tests::RefRobot::new`) once, at start-up; per call only sin/cos of the joint angles
//! and the recursions are computed. Sin/cos go through `libm`, as in the generated code.

use dyngen_tests::{RefPlacement, RefRobot};

type V = [f64; 3];
type M = [[f64; 3]; 3];

#[inline(always)]
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
#[inline(always)]
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline(always)]
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
#[inline(always)]
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline(always)]
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
#[inline(always)]
fn mv(m: &M, v: V) -> V {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
/// Rᵀ v.
#[inline(always)]
fn mtv(m: &M, v: V) -> V {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// One link's constants.
#[derive(Clone, Copy, Debug, Default)]
struct Link {
    revolute: bool,
    a: f64,
    ca: f64,
    sa: f64,
    d: f64,
    theta: f64,
    m: f64,
    /// m · centre of mass, link frame.
    mc: V,
    /// Centre of mass, link frame.
    c: V,
    /// Inertia about the centre of mass, link-frame axes.
    ic: M,
    fv: f64,
    fs: f64,
    ia: f64,
}

/// A robot with `N` joints as constants.
#[derive(Clone, Debug)]
pub struct Reference<const N: usize> {
    modified: bool,
    links: [Link; N],
    /// −g0 in frame 0 (the base acceleration of the recursion).
    a0: V,
}

/// Rotation R_i^{i-1} and the origin of frame i in frame i−1 (`p`), for joint angle/offset.
#[inline(always)]
fn dh(modified: bool, l: &Link, q: f64) -> (M, V) {
    let (th, d) = if l.revolute {
        (l.theta + q, l.d)
    } else {
        (l.theta, l.d + q)
    };
    let (st, ct) = libm::sincos(th);
    let (ca, sa) = (l.ca, l.sa);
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

#[inline(always)]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl<const N: usize> Reference<N> {
    /// The constants of `r` (which must have `N` links).
    pub fn new(r: &RefRobot) -> Self {
        assert_eq!(r.links.len(), N, "joint count");
        let links = core::array::from_fn(|i| {
            let l = &r.links[i];
            assert!(
                matches!(l.placement, RefPlacement::Dh { modified } if modified == r.modified),
                "the bench reference takes DH rows only"
            );
            Link {
                revolute: l.revolute,
                a: l.a,
                ca: l.alpha.cos(),
                sa: l.alpha.sin(),
                d: l.d,
                theta: l.theta,
                m: l.m,
                mc: scale(l.com, l.m),
                c: l.com,
                ic: l.inertia,
                fv: l.fv,
                fs: l.fs,
                ia: l.ia,
            }
        });
        // g0 in frame 0: R_baseᵀ g0.
        let g0 = mtv(&r.base.0, r.gravity);
        Reference {
            modified: r.modified,
            links,
            a0: scale(g0, -1.0),
        }
    }

    /// τ = B q̈ + C q̇ + g + F_v q̇ + F_s sgn(q̇) (rotor inertias on q̈), by recursive
    /// Newton–Euler in link frames.
    pub fn rnea(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        let mut rot = [[[0.0; 3]; 3]; N];
        let mut pos = [[0.0; 3]; N];
        let mut w = [[0.0; 3]; N];
        let mut wd = [[0.0; 3]; N];
        let mut acc_c = [[0.0; 3]; N];
        let (mut w_p, mut wd_p, mut a_p) = ([0.0; 3], [0.0; 3], self.a0);
        for i in 0..N {
            let l = &self.links[i];
            let (r, p) = dh(self.modified, l, q[i]);
            rot[i] = r;
            pos[i] = p;
            let (wi, wdi, ai);
            if self.modified {
                // Craig: joint i turns about z_i of frame i; p = origin i in frame i−1.
                let a_par = mtv(&r, add(add(a_p, cross(wd_p, p)), cross(w_p, cross(w_p, p))));
                let w_r = mtv(&r, w_p);
                let wd_r = mtv(&r, wd_p);
                if l.revolute {
                    wi = [w_r[0], w_r[1], w_r[2] + qd[i]];
                    wdi = add(
                        [wd_r[0], wd_r[1], wd_r[2] + qdd[i]],
                        scale([w_r[1], -w_r[0], 0.0], qd[i]),
                    );
                    ai = a_par;
                } else {
                    wi = w_r;
                    wdi = wd_r;
                    ai = add(
                        add(a_par, scale([wi[1], -wi[0], 0.0], 2.0 * qd[i])),
                        [0.0, 0.0, qdd[i]],
                    );
                }
            } else {
                // Course §22.6: joint i turns about z_{i−1}; r = r^i_{i−1,i} = Rᵀ p.
                let rr = [l.a, l.sa * p[2], l.ca * p[2]];
                if l.revolute {
                    wi = mtv(&r, [w_p[0], w_p[1], w_p[2] + qd[i]]);
                    wdi = mtv(
                        &r,
                        add(
                            [wd_p[0], wd_p[1], wd_p[2] + qdd[i]],
                            scale([w_p[1], -w_p[0], 0.0], qd[i]),
                        ),
                    );
                    ai = add(add(mtv(&r, a_p), cross(wdi, rr)), cross(wi, cross(wi, rr)));
                } else {
                    wi = mtv(&r, w_p);
                    wdi = mtv(&r, wd_p);
                    let z = [0.0, l.sa, l.ca];
                    ai = add(
                        add(
                            add(
                                mtv(&r, [a_p[0], a_p[1], a_p[2] + qdd[i]]),
                                scale(cross(wi, z), 2.0 * qd[i]),
                            ),
                            cross(wdi, rr),
                        ),
                        cross(wi, cross(wi, rr)),
                    );
                }
            }
            w[i] = wi;
            wd[i] = wdi;
            acc_c[i] = add(add(ai, cross(wdi, l.c)), cross(wi, cross(wi, l.c)));
            w_p = wi;
            wd_p = wdi;
            a_p = ai;
        }
        let mut tau = [0.0; N];
        let (mut f_n, mut n_n) = ([0.0; 3], [0.0; 3]);
        for i in (0..N).rev() {
            let l = &self.links[i];
            // Force and moment of link i+1 on link i, in frame i.
            let (f_c, n_c) = if i + 1 < N {
                (mv(&rot[i + 1], f_n), mv(&rot[i + 1], n_n))
            } else {
                ([0.0; 3], [0.0; 3])
            };
            let ma = scale(acc_c[i], l.m);
            let f = add(f_c, ma);
            let iw = mv(&l.ic, w[i]);
            let euler = add(mv(&l.ic, wd[i]), cross(w[i], iw));
            let (n, t);
            if self.modified {
                // Moment about origin i; the child's origin is p_{i+1}.
                let p_c = if i + 1 < N { pos[i + 1] } else { [0.0; 3] };
                n = add(add(add(euler, n_c), cross(l.c, ma)), cross(p_c, f_c));
                t = if l.revolute { n[2] } else { f[2] };
            } else {
                // Course §22.6: μ_i about origin i−1, in frame i.
                let rr = [l.a, l.sa * pos[i][2], l.ca * pos[i][2]];
                n = add(
                    add(sub(n_c, cross(f, add(rr, l.c))), cross(f_c, l.c)),
                    euler,
                );
                let z = [0.0, l.sa, l.ca];
                t = if l.revolute { dot(n, z) } else { dot(f, z) };
            }
            tau[i] = t + l.ia * qdd[i] + l.fv * qd[i] + l.fs * sgn(qd[i]);
            f_n = f;
            n_n = n;
        }
        tau
    }

    /// B(q) by the composite-rigid-body algorithm in link frames: composite mass, first
    /// moment and inertia about the link origin, carried back link by link; the force and
    /// moment a unit acceleration of joint i needs are carried down to joints j < i.
    pub fn crba(&self, q: &[f64; N]) -> [[f64; N]; N] {
        let mut rot = [[[0.0; 3]; 3]; N];
        let mut pos = [[0.0; 3]; N];
        for i in 0..N {
            (rot[i], pos[i]) = dh(self.modified, &self.links[i], q[i]);
        }
        // Axis of joint i in frame i: direction u and a point o on it.
        let axis = |i: usize| -> (V, V) {
            let l = &self.links[i];
            if self.modified {
                ([0.0, 0.0, 1.0], [0.0; 3])
            } else {
                let dd = pos[i][2];
                ([0.0, l.sa, l.ca], [-l.a, -l.sa * dd, -l.ca * dd])
            }
        };
        let mut b = [[0.0; N]; N];
        let (mut mass, mut h, mut j) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        for i in (0..N).rev() {
            let l = &self.links[i];
            // Composite of links i+1..n from frame i+1 into frame i: about the CoM, rotate,
            // shift to origin i; then add link i (parallel axes to origin i).
            if i + 1 < N && mass > 0.0 {
                let (r, p) = (&rot[i + 1], pos[i + 1]);
                let c_old = scale(h, 1.0 / mass);
                let k_old = kmat(c_old, mass);
                let jc = msub(&j, &k_old);
                let jr = rot_sym(r, &jc);
                h = add(mv(r, h), scale(p, mass));
                let c_new = scale(h, 1.0 / mass);
                j = madd(&jr, &kmat(c_new, mass));
            }
            j = madd(&madd(&j, &l.ic), &kmat(l.c, l.m));
            mass += l.m;
            h = add(h, l.mc);
            // Unit acceleration of joint i.
            let (u, o) = axis(i);
            let (wd, a) = if l.revolute {
                (u, cross(o, u))
            } else {
                ([0.0; 3], u)
            };
            let mut f = add(scale(a, mass), cross(wd, h));
            let mut n = add(mv(&j, wd), cross(h, a));
            let mut k = i;
            loop {
                let (uk, ok) = axis(k);
                let v = if self.links[k].revolute {
                    dot(uk, sub(n, cross(ok, f)))
                } else {
                    dot(uk, f)
                };
                b[k][i] = v;
                b[i][k] = v;
                if k == 0 {
                    break;
                }
                // To frame k−1 (moment about origin k−1).
                let (r, p) = (&rot[k], pos[k]);
                f = mv(r, f);
                n = add(mv(r, n), cross(p, f));
                k -= 1;
            }
            b[i][i] += l.ia;
        }
        b
    }
}

/// m (|c|² 1 − c cᵀ): the parallel-axis term.
#[inline(always)]
fn kmat(c: V, m: f64) -> M {
    let cc = dot(c, c);
    let mut k = [[0.0; 3]; 3];
    for r in 0..3 {
        for s in 0..3 {
            k[r][s] = m * (if r == s { cc } else { 0.0 } - c[r] * c[s]);
        }
    }
    k
}

#[inline(always)]
fn madd(a: &M, b: &M) -> M {
    core::array::from_fn(|r| core::array::from_fn(|s| a[r][s] + b[r][s]))
}

#[inline(always)]
fn msub(a: &M, b: &M) -> M {
    core::array::from_fn(|r| core::array::from_fn(|s| a[r][s] - b[r][s]))
}

/// R J Rᵀ.
#[inline(always)]
fn rot_sym(r: &M, j: &M) -> M {
    let rj: M = core::array::from_fn(|x| mtv(j, r[x]));
    core::array::from_fn(|x| core::array::from_fn(|y| dot(rj[x], r[y])))
}
