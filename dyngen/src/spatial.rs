//! Spatial algebra with exact polynomial entries: 3-vectors, 3×3 matrices, rigid transforms,
//! rotations from (cos, sin) pairs, and the inertial data of a rigid body moved between points.
//! Shared by the description readers (`robot`), the kinematics and the code generator; it
//! knows nothing of robots.

use crate::poly::Poly;

/// A 4×4 homogeneous transform with polynomial entries.
pub type Mat4 = [[Poly; 4]; 4];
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
    pub fn from_mat4(m: &Mat4) -> Frame {
        Frame {
            r: std::array::from_fn(|i| std::array::from_fn(|j| m[i][j].clone())),
            p: std::array::from_fn(|i| m[i][3].clone()),
        }
    }

    /// As a 4×4 homogeneous matrix.
    pub fn to_mat4(&self) -> Mat4 {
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
/// R = c 1 + s \[u\]× + (1 − c) u uᵀ. For u = ±e_k the entries are exactly those of Rx, Ry, Rz.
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

/// The inertial data of a rigid body about a reference point O, in the axes of a frame: the
/// mass m, the first moment m·r (r the centre of mass seen from O) and the inertia tensor I_O
/// about O. These are the quantities the dynamics are linear in, and each is held once; the
/// centre of mass and the inertia about it are derived ([`Inertial::com`],
/// [`Inertial::inertia_com`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inertial {
    pub(crate) mass: Poly,
    pub(crate) first_moment: V3,
    pub(crate) inertia_origin: M3,
}

impl Inertial {
    /// From the mass, the first moment m·r and the inertia about O.
    pub fn new(mass: Poly, first_moment: V3, inertia_origin: M3) -> Inertial {
        Inertial {
            mass,
            first_moment,
            inertia_origin,
        }
    }

    /// From the mass, the centre of mass r and the inertia I_C about it (Steiner):
    /// m·r and I_O = I_C + m (rᵀr 1 − r rᵀ).
    pub fn from_com(mass: Poly, com: &V3, inertia_com: &M3) -> Inertial {
        let first_moment = std::array::from_fn(|i| &mass * &com[i]);
        let rr: Poly = com.iter().map(|x| x * x).sum();
        let inertia_origin = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let shift = if i == j {
                    &rr - &(&com[i] * &com[j])
                } else {
                    -&(&com[i] * &com[j])
                };
                &inertia_com[i][j] + &(&mass * &shift)
            })
        });
        Inertial {
            mass,
            first_moment,
            inertia_origin,
        }
    }

    /// The mass m.
    pub fn mass(&self) -> &Poly {
        &self.mass
    }

    /// The first moment m·r about O.
    pub fn first_moment(&self) -> &V3 {
        &self.first_moment
    }

    /// The inertia tensor about O.
    pub fn inertia_origin(&self) -> &M3 {
        &self.inertia_origin
    }

    /// The centre of mass r = (m·r)/m, exact; `None` where it is not a polynomial (a zero
    /// mass, or a symbolic one that does not divide the first moment).
    pub fn com(&self) -> Option<V3> {
        let c = [0, 1, 2].map(|k| self.first_moment[k].div_exact(&self.mass));
        match c {
            [Some(x), Some(y), Some(z)] => Some([x, y, z]),
            _ => None,
        }
    }

    /// The inertia about the centre of mass, I_C = I_O − m (rᵀr 1 − r rᵀ), exact; `None`
    /// where the centre of mass is not a polynomial ([`Inertial::com`]).
    pub fn inertia_com(&self) -> Option<M3> {
        let c = self.com()?;
        let cc: Poly = c.iter().map(|x| x * x).sum();
        Some(std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let shift = if a == b {
                    &cc - &(&c[a] * &c[b])
                } else {
                    -&(&c[a] * &c[b])
                };
                &self.inertia_origin[a][b] - &(&self.mass * &shift)
            })
        }))
    }

    /// The same body about the origin of a new frame J, whose axes and origin are given by
    /// x_J = R x + t for the points x of the old one: m·r_J = R (m·r) + m t, and
    /// I_J = R I_O Rᵀ − (t hᵀ + h tᵀ) − m t tᵀ + (2 tᵀh + m tᵀt) 1 with h = R (m·r).
    pub fn moved(&self, rot: &M3, t: &V3) -> Inertial {
        let hr = mat_vec(rot, &self.first_moment);
        let th = dot(t, &hr);
        let tt = dot(t, t);
        let ir = mat_mul(&mat_mul(rot, &self.inertia_origin), &transpose(rot));
        let m = &self.mass;
        let inertia_origin = std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let mut e = &ir[a][b] - &(&(&t[a] * &hr[b]) + &(&hr[a] * &t[b]));
                e = &e - &(m * &(&t[a] * &t[b]));
                if a == b {
                    e = &(&e + &(&th * &Poly::int(2))) + &(m * &tt);
                }
                e
            })
        });
        let first_moment = std::array::from_fn(|a| &hr[a] + &(m * &t[a]));
        Inertial {
            mass: m.clone(),
            first_moment,
            inertia_origin,
        }
    }

    /// The body made of this one and `other`, both about the same point in the same axes.
    pub fn plus(&self, other: &Inertial) -> Inertial {
        Inertial {
            mass: &self.mass + &other.mass,
            first_moment: vadd(&self.first_moment, &other.first_moment),
            inertia_origin: std::array::from_fn(|a| {
                std::array::from_fn(|b| &self.inertia_origin[a][b] + &other.inertia_origin[a][b])
            }),
        }
    }

    /// Every polynomial of the data: m, then m·r, then I_O row by row.
    pub fn polys(&self) -> impl Iterator<Item = &Poly> {
        std::iter::once(&self.mass)
            .chain(self.first_moment.iter())
            .chain(self.inertia_origin.iter().flatten())
    }
}
