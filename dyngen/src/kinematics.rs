//! Forward kinematics and Jacobians with exact polynomial entries.

use crate::poly::Poly;
use crate::robot::{Convention, JointAxis, JointKind, JointVar, Placement, Robot};

/// A 3-vector of polynomials.
pub type V3 = [Poly; 3];
/// A 3×3 matrix of polynomials (row-major).
pub type M3 = [[Poly; 3]; 3];

/// `a · b`.
pub fn dot(a: &V3, b: &V3) -> Poly {
    [&a[0] * &b[0], &a[1] * &b[1], &a[2] * &b[2]]
        .into_iter()
        .sum()
}

/// `a × b`.
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        &(&a[1] * &b[2]) - &(&a[2] * &b[1]),
        &(&a[2] * &b[0]) - &(&a[0] * &b[2]),
        &(&a[0] * &b[1]) - &(&a[1] * &b[0]),
    ]
}

/// `a + b`.
pub fn vadd(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| &a[i] + &b[i])
}

/// `a − b`.
pub fn vsub(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| &a[i] - &b[i])
}

/// `M v`.
pub fn mat_vec(m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| dot(&m[i], v))
}

/// `Mᵀ v`.
pub fn mat_t_vec(m: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| {
        [&m[0][i] * &v[0], &m[1][i] * &v[1], &m[2][i] * &v[2]]
            .into_iter()
            .sum()
    })
}

/// `A B`.
pub fn mat_mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| &a[i][k] * &b[k][j]).sum()))
}

/// `Aᵀ`.
pub fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i].clone()))
}

/// The zero vector.
pub fn zero3() -> V3 {
    Default::default()
}

/// The unit vector along z.
pub fn ez() -> V3 {
    [Poly::zero(), Poly::zero(), Poly::one()]
}

/// A rigid transform: rotation `r` and translation `p` (frame a ← frame b).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Rotation.
    pub r: M3,
    /// Origin of frame b in frame a.
    pub p: V3,
}

impl Frame {
    /// The identity.
    pub fn identity() -> Frame {
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { Poly::one() } else { Poly::zero() })
        });
        Frame { r, p: zero3() }
    }

    /// From a 4×4 homogeneous matrix.
    pub fn from_mat4(m: &crate::robot::Mat4) -> Frame {
        Frame {
            r: std::array::from_fn(|i| std::array::from_fn(|j| m[i][j].clone())),
            p: std::array::from_fn(|i| m[i][3].clone()),
        }
    }

    /// As a 4×4 homogeneous matrix.
    pub fn to_mat4(&self) -> crate::robot::Mat4 {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| match (i, j) {
                (3, 3) => Poly::one(),
                (3, _) => Poly::zero(),
                (_, 3) => self.p[i].clone(),
                _ => self.r[i][j].clone(),
            })
        })
    }

    /// `self · other`.
    pub fn compose(&self, other: &Frame) -> Frame {
        Frame {
            r: mat_mul(&self.r, &other.r),
            p: vadd(&mat_vec(&self.r, &other.p), &self.p),
        }
    }

    /// The inverse transform (exact for rotations whose entries satisfy RᵀR = I symbolically).
    pub fn inverse(&self) -> Frame {
        let rt = transpose(&self.r);
        let p = mat_vec(&rt, &self.p);
        Frame {
            r: rt,
            p: std::array::from_fn(|i| -&p[i]),
        }
    }

    /// Applies the transform to a point.
    pub fn apply(&self, x: &V3) -> V3 {
        vadd(&mat_vec(&self.r, x), &self.p)
    }

    /// The z axis (third column of the rotation).
    pub fn z(&self) -> V3 {
        std::array::from_fn(|i| self.r[i][2].clone())
    }
}

/// URDF's roll-pitch-yaw rotation Rz(yaw) Ry(pitch) Rx(roll), from the (cos, sin) of roll,
/// pitch and yaw.
pub fn rpy_rotation(angles: [(Poly, Poly); 3]) -> M3 {
    let [(cr, sr), (cp, sp), (cy, sy)] = angles;
    let (o, z) = (Poly::one, Poly::zero);
    let rx = [[o(), z(), z()], [z(), cr.clone(), -&sr], [z(), sr, cr]];
    let ry = [
        [cp.clone(), z(), sp.clone()],
        [z(), o(), z()],
        [-&sp, z(), cp],
    ];
    let rz = [[cy.clone(), -&sy, z()], [sy, cy, z()], [z(), z(), o()]];
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

/// The rotation by the angle with cosine `c` and sine `s` about the unit vector `u` (Rodrigues):
/// R = c 1 + s [u]× + (1 − c) u uᵀ. For u = ±e_k the entries are exactly those of Rx, Ry, Rz.
pub fn axis_rotation(u: &V3, c: &Poly, s: &Poly) -> M3 {
    let one_c = &Poly::one() - c;
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut e = &(&u[i] * &u[j]) * &one_c;
            if i == j {
                e += c;
            } else {
                // [u]× entry (i, j) = −ε_ijk u_k.
                let k = 3 - i - j;
                let sign = if (i + 1) % 3 == j { -1 } else { 1 };
                let t = s * &u[k];
                if sign < 0 {
                    e -= &t;
                } else {
                    e += &t;
                }
            }
            e
        })
    })
}

/// The transform of link `i` (0-based): frame i ← frame i+1 in 1-based DH numbering, i.e.
/// A_{i+1} = frame (i) ← frame (i+1), from the link's DH row or its general placement.
pub fn dh_transform(robot: &Robot, i: usize) -> Frame {
    let l = &robot.links[i];
    let (ct, st, ca, sa) = (&l.cos_theta, &l.sin_theta, &l.cos_alpha, &l.sin_alpha);
    let z = Poly::zero;
    let convention = match &l.placement {
        Placement::Dh(c) => *c,
        Placement::General { rot, pos, axis } => {
            return match l.q {
                JointVar::Revolute { .. } => Frame {
                    r: mat_mul(rot, &axis_rotation(axis, ct, st)),
                    p: pos.clone(),
                },
                JointVar::Prismatic { d } => {
                    let shift: V3 = std::array::from_fn(|k| &axis[k] * &Poly::var(d));
                    Frame {
                        r: rot.clone(),
                        p: vadd(pos, &mat_vec(rot, &shift)),
                    }
                }
            };
        }
    };
    match convention {
        Convention::Standard => Frame {
            r: [
                [ct.clone(), -&(st * ca), st * sa],
                [st.clone(), ct * ca, -&(ct * sa)],
                [z(), sa.clone(), ca.clone()],
            ],
            p: [&l.a * ct, &l.a * st, l.d.clone()],
        },
        Convention::Modified => Frame {
            r: [
                [ct.clone(), -st, z()],
                [st * ca, ct * ca, -sa],
                [st * sa, ct * sa, ca.clone()],
            ],
            p: [l.a.clone(), -&(sa * &l.d), ca * &l.d],
        },
    }
}

/// Forward kinematics of a robot: every frame, joint axis and centre of mass in the world frame.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// World ← frame i for i = 0..=n (frame 0 is the robot base, after the `base` transform).
    pub frames: Vec<Frame>,
    /// For each joint j: (axis direction z, a point on the axis), in the world frame.
    pub axes: Vec<(V3, V3)>,
    /// p_{l_i}: centre of mass of each link, world frame.
    pub com: Vec<V3>,
    /// World ← end effector (frame n with the `tool` transform).
    pub ee: Frame,
}

impl Kinematics {
    /// Computes the kinematics of `robot`.
    pub fn new(robot: &Robot) -> Kinematics {
        let n = robot.n();
        let mut frames = Vec::with_capacity(n + 1);
        frames.push(
            robot
                .base
                .as_ref()
                .map(Frame::from_mat4)
                .unwrap_or_else(Frame::identity),
        );
        for i in 0..n {
            let next = frames[i].compose(&dh_transform(robot, i));
            frames.push(next);
        }
        let axes = (0..n)
            .map(|j| match robot.links[j].axis() {
                JointAxis::Previous => (frames[j].z(), frames[j].p.clone()),
                JointAxis::Own(u) => {
                    let f = &frames[j + 1];
                    (mat_vec(&f.r, &u), f.p.clone())
                }
            })
            .collect();
        let com = (0..n)
            .map(|i| frames[i + 1].apply(&robot.links[i].com))
            .collect();
        let ee = match &robot.tool {
            Some(t) => frames[n].compose(&Frame::from_mat4(t)),
            None => frames[n].clone(),
        };
        Kinematics {
            frames,
            axes,
            com,
            ee,
        }
    }

    /// The columns of J_P^{(l_i)} (position Jacobian of the CoM of link `i`, 0-based), world
    /// frame; columns j > i are zero.
    pub fn jp_link(&self, robot: &Robot, i: usize) -> Vec<V3> {
        self.point_jacobian(robot, &self.com[i], i + 1).0
    }

    /// The columns of J_O^{(l_i)}.
    pub fn jo_link(&self, robot: &Robot, i: usize) -> Vec<V3> {
        self.point_jacobian(robot, &self.com[i], i + 1).1
    }

    /// Linear and angular Jacobian columns of a point moved by the first `upto` joints.
    fn point_jacobian(&self, robot: &Robot, point: &V3, upto: usize) -> (Vec<V3>, Vec<V3>) {
        let n = robot.n();
        let mut jp = vec![zero3(); n];
        let mut jo = vec![zero3(); n];
        for j in 0..upto {
            let (z, o) = &self.axes[j];
            match robot.links[j].joint {
                JointKind::Prismatic => jp[j] = z.clone(),
                JointKind::Revolute => {
                    jp[j] = cross(z, &vsub(point, o));
                    jo[j] = z.clone();
                }
            }
        }
        (jp, jo)
    }

    /// The geometric Jacobian of the end effector (6×n, rows v then ω, world frame; v of the
    /// tool origin).
    pub fn jacobian(&self, robot: &Robot) -> Vec<Vec<Poly>> {
        let (jp, jo) = self.point_jacobian(robot, &self.ee.p, robot.n());
        (0..6)
            .map(|r| {
                (0..robot.n())
                    .map(|j| {
                        if r < 3 {
                            jp[j][r].clone()
                        } else {
                            jo[j][r - 3].clone()
                        }
                    })
                    .collect()
            })
            .collect()
    }
}
