//! The closed-form Lagrange model: B(q), Christoffel symbols, C(q, q̇), g(q), friction,
//! energies and the contact term Jᵀh.

use crate::model::kinematics::{cross, dot, mat_vec, zero3, Frame, Kinematics, M3, V3};
use crate::poly::{Poly, Q};
use crate::robot::{JointAxis, JointKind, Robot};

/// The joint-space dynamic model of a robot, exactly.
#[derive(Clone, Debug)]
pub struct SymbolicModel {
    /// Number of coordinates (joints, less the followers of coupled joints).
    pub n: usize,
    /// The link of each coordinate ([`Robot::coordinates`]).
    pub coords: Vec<usize>,
    /// Forward kinematics the model was derived with.
    pub kin: Kinematics,
    /// Inertia matrix B(q), n×n (full, symmetric).
    pub b: Vec<Vec<Poly>>,
    /// Christoffel symbols of the first kind, `christoffel[i][j][k]` = c_ijk (0-based).
    pub christoffel: Vec<Vec<Vec<Poly>>>,
    /// C(q, q̇) with c_ij = Σ_k c_ijk q̇_k.
    pub c: Vec<Vec<Poly>>,
    /// Gravity vector g(q).
    pub g: Vec<Poly>,
    /// F_v q̇ + F_s sgn(q̇).
    pub friction: Vec<Poly>,
    /// Kinetic energy T = ½ q̇ᵀ B q̇.
    pub kinetic: Poly,
    /// Potential energy U = −Σ m_i g0ᵀ p_{l_i}.
    pub potential: Poly,
    /// Geometric Jacobian of the end effector, 6×n (rows v then ω, world frame).
    pub jacobian: Vec<Vec<Poly>>,
    /// Jᵀh with the symbolic contact wrench h.
    pub contact: Vec<Poly>,
}

impl SymbolicModel {
    /// Derives the model of `robot`.
    pub fn new(robot: &Robot) -> SymbolicModel {
        SymbolicModel::with_inertia(robot, inertia_matrix(robot))
    }

    /// Derives the model of `robot` from its inertia matrix `b` (as [`inertia_matrix`] gives
    /// it), for a caller that looked at B first. A robot with coupled joints gets the model of
    /// its coordinates (see [`crate::model::coupling`]).
    pub fn with_inertia(robot: &Robot, b: Vec<Vec<Poly>>) -> SymbolicModel {
        let free = SymbolicModel::free_with_inertia(robot, b);
        match crate::model::coupling::Reduction::of(robot) {
            None => free,
            Some(red) => free.reduced(robot, &red),
        }
    }

    /// The model restricted to the coordinates by `red`.
    fn reduced(self, robot: &Robot, red: &crate::model::coupling::Reduction) -> SymbolicModel {
        let v3 = |v: &V3| -> V3 { std::array::from_fn(|k| red.poly(&v[k])) };
        let frame = |f: &Frame| Frame {
            r: std::array::from_fn(|i| v3(&f.r[i])),
            p: v3(&f.p),
        };
        let kin = Kinematics {
            frames: self.kin.frames.iter().map(frame).collect(),
            axes: self.kin.axes.iter().map(|(z, o)| (v3(z), v3(o))).collect(),
            ee: frame(&self.kin.ee),
        };
        SymbolicModel {
            n: red.dof(),
            coords: robot.coordinates(),
            kin,
            b: red.matrix(&self.b),
            christoffel: red.tensor(&self.christoffel),
            c: red.matrix(&self.c),
            g: red.vector(&self.g),
            friction: red.vector(&self.friction),
            kinetic: red.poly(&self.kinetic),
            potential: red.poly(&self.potential),
            jacobian: red.columns(&self.jacobian),
            contact: red.vector(&self.contact),
        }
    }

    fn free_with_inertia(robot: &Robot, b: Vec<Vec<Poly>>) -> SymbolicModel {
        let n = robot.n();
        let kin = Kinematics::new(robot);
        let potential = potential_energy(robot, &kin);
        let g: Vec<Poly> = (0..n).map(|k| robot.diff_q(&potential, k)).collect();
        // ∂B/∂q_k, upper triangle.
        let db: Vec<Vec<Vec<Poly>>> = (0..n)
            .map(|k| {
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| {
                                if j >= i {
                                    robot.diff_q(&b[i][j], k)
                                } else {
                                    Poly::zero()
                                }
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let d = |k: usize, i: usize, j: usize| -> &Poly {
            let (i, j) = if i <= j { (i, j) } else { (j, i) };
            &db[k][i][j]
        };
        let half = Q::frac(1, 2);
        let christoffel: Vec<Vec<Vec<Poly>>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        (0..n)
                            .map(|k| (&(d(k, i, j) + d(j, i, k)) - d(i, j, k)).scale(&half))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let c: Vec<Vec<Poly>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        (0..n)
                            .map(|k| &christoffel[i][j][k] * &Poly::var(robot.links[k].qd))
                            .sum()
                    })
                    .collect()
            })
            .collect();
        let friction = friction(robot);
        let qd: Vec<Poly> = robot.links.iter().map(|l| Poly::var(l.qd)).collect();
        let kinetic = quad_form(&b, &qd).scale(&half);
        let jacobian = kin.jacobian(robot);
        let contact = (0..n)
            .map(|j| {
                (0..6)
                    .map(|r| &jacobian[r][j] * &Poly::var(robot.wrench[r]))
                    .sum()
            })
            .collect();
        SymbolicModel {
            n,
            coords: (0..n).collect(),
            kin,
            b,
            christoffel,
            c,
            g,
            friction,
            kinetic,
            potential,
            jacobian,
            contact,
        }
    }

    /// The coefficients h_ijk = ∂b_ij/∂q_k − ½ ∂b_jk/∂q_i (0-based).
    pub fn h(&self, robot: &Robot, i: usize, j: usize, k: usize) -> Poly {
        let d = |p: &Poly, k: usize| robot.diff_q(p, self.coords[k]);
        &d(&self.b[i][j], k) - &d(&self.b[j][k], i).scale(&Q::frac(1, 2))
    }

    /// q̇ of each coordinate, as polynomials.
    fn qd(&self, robot: &Robot) -> Vec<Poly> {
        self.coords
            .iter()
            .map(|&l| Poly::var(robot.links[l].qd))
            .collect()
    }

    /// C q̇.
    pub fn c_qd(&self, robot: &Robot) -> Vec<Poly> {
        let qd = self.qd(robot);
        self.c
            .iter()
            .map(|row| row.iter().zip(&qd).map(|(c, v)| c * v).sum())
            .collect()
    }

    /// Ḃ = Σ_k ∂B/∂q_k q̇_k.
    pub fn b_dot(&self, robot: &Robot) -> Vec<Vec<Poly>> {
        self.b
            .iter()
            .map(|row| row.iter().map(|b| robot.dt(b)).collect())
            .collect()
    }

    /// N = Ḃ − 2C.
    pub fn n_matrix(&self, robot: &Robot) -> Vec<Vec<Poly>> {
        let bd = self.b_dot(robot);
        (0..self.n)
            .map(|i| {
                (0..self.n)
                    .map(|j| &bd[i][j] - &self.c[i][j].scale(&Q::int(2)))
                    .collect()
            })
            .collect()
    }

    /// The joint torques τ = B q̈ + C q̇ + g (+ friction if `with_friction`), without contact.
    pub fn tau(&self, robot: &Robot, with_friction: bool) -> Vec<Poly> {
        let qdd: Vec<Poly> = self
            .coords
            .iter()
            .map(|&l| Poly::var(robot.links[l].qdd))
            .collect();
        let cqd = self.c_qd(robot);
        (0..self.n)
            .map(|i| {
                let mut t: Poly = self.b[i].iter().zip(&qdd).map(|(b, a)| b * a).sum();
                t += &cqd[i];
                t += &self.g[i];
                if with_friction {
                    t += &self.friction[i];
                }
                t
            })
            .collect()
    }

    /// The vector n(q, q̇) = C q̇ + g + F_v q̇ + F_s sgn(q̇).
    pub fn n_vector(&self, robot: &Robot) -> Vec<Poly> {
        let cqd = self.c_qd(robot);
        (0..self.n)
            .map(|i| &(&cqd[i] + &self.g[i]) + &self.friction[i])
            .collect()
    }
}

/// The friction torques F_v q̇ + F_s sgn(q̇), joint by joint (zero where none is declared).
pub fn friction(robot: &Robot) -> Vec<Poly> {
    robot
        .links
        .iter()
        .map(|l| {
            let mut f = Poly::zero();
            if let Some(fv) = &l.viscous {
                f += &(fv * &Poly::var(l.qd));
            }
            if let Some(fs) = &l.coulomb {
                f += &(fs * &Poly::var(l.sgn));
            }
            f
        })
        .collect()
}

/// `xᵀ A x`.
fn quad_form(a: &[Vec<Poly>], x: &[Poly]) -> Poly {
    let mut terms = Vec::new();
    for (i, row) in a.iter().enumerate() {
        for (j, aij) in row.iter().enumerate() {
            terms.push(&(aij * &x[i]) * &x[j]);
        }
    }
    terms.into_iter().sum()
}

/// The inertia matrix, computed per link in the link's own frame, where the inertial data are
/// constant and the expressions smallest. With v, ω the velocity of the frame origin and the
/// angular velocity (columns J_v, J_ω in frame i) and the standard parameters m, m·r, I_O of
/// the link (about the frame origin):
/// T_i = ½ m vᵀv + vᵀ(ω × m r) + ½ ωᵀ I_O ω, so
/// b_jk += m J_vjᵀJ_vk + J_vjᵀ(J_ωk × m r) + J_vkᵀ(J_ωj × m r) + J_ωjᵀ I_O J_ωk,
/// which is linear in the standard parameters (and equals Σ m J_Pᵀ J_P + J_Oᵀ R I Rᵀ J_O).
pub fn inertia_matrix(robot: &Robot) -> Vec<Vec<Poly>> {
    let n = robot.n();
    let inv: Vec<Frame> = (0..n)
        .map(|k| crate::model::kinematics::dh_transform(robot, k).inverse())
        .collect();
    let mut b = vec![vec![Poly::zero(); n]; n];
    for i in 0..n {
        let link = &robot.links[i];
        // Axes of the joints that move link i (i and the links it hangs from) expressed in
        // frame i+1 (1-based frame of link i); the other joints do not move it.
        let path = robot.path_to_base(i);
        let mut moves = vec![false; i + 1];
        for &k in &path {
            moves[k] = true;
        }
        let mut axes: Vec<(V3, V3)> = vec![(zero3(), zero3()); i + 1];
        let mut x = Frame::identity(); // frame (i+1) ← frame (k+1)
        for &k in &path {
            let axis = robot.links[k].axis();
            if let JointAxis::Own(u) = &axis {
                axes[k] = (mat_vec(&x.r, u), x.p.clone());
            }
            x = x.compose(&inv[k]);
            if axis == JointAxis::Previous {
                axes[k] = (x.z(), x.p.clone());
            }
        }
        // Velocity of the frame origin: ω × (0 − o) for revolute joints.
        let (jv, jw): (Vec<V3>, Vec<V3>) = axes
            .iter()
            .enumerate()
            .map(|(k, (z, o))| match robot.links[k].joint {
                JointKind::Prismatic => (z.clone(), zero3()),
                JointKind::Revolute => (cross(o, z), z.clone()),
            })
            .unzip();
        let mr = link.first_moment();
        let iw: Vec<V3> = jw
            .iter()
            .map(|w| mat_vec(link.inertia_origin() as &M3, w))
            .collect();
        let wxmr: Vec<V3> = jw.iter().map(|w| cross(w, mr)).collect();
        for j in (0..=i).filter(|&j| moves[j]) {
            for k in (j..=i).filter(|&k| moves[k]) {
                let mut t = Poly::zero();
                if !link.mass().is_zero() {
                    t += &(&dot(&jv[j], &jv[k]) * link.mass());
                }
                t += &dot(&jv[j], &wxmr[k]);
                t += &dot(&jv[k], &wxmr[j]);
                t += &dot(&jw[j], &iw[k]);
                b[j][k] += &t;
            }
        }
    }
    for (j, l) in robot.links.iter().enumerate() {
        if let Some((im, kr)) = &l.motor {
            b[j][j] += &(&(kr * kr) * im);
        }
    }
    for j in 0..n {
        for k in 0..j {
            b[j][k] = b[k][j].clone();
        }
    }
    b
}

/// U = −Σ m_i g0ᵀ p_{l_i} = −Σ g0ᵀ (m_i p_i + R_i m_i r_i) (world frame), linear in the
/// standard parameters.
pub fn potential_energy(robot: &Robot, kin: &Kinematics) -> Poly {
    robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let f = &kin.frames[i + 1];
            let mut mp: V3 = std::array::from_fn(|r| &f.p[r] * l.mass());
            let rmr = mat_vec(&f.r, l.first_moment());
            mp = std::array::from_fn(|r| &mp[r] + &rmr[r]);
            -&dot(&robot.gravity, &mp)
        })
        .sum()
}
