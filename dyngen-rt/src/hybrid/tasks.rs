//! Ready-made tasks: the course's three examples (cube on a rail, rotating crank, screw) and
//! the two contact tasks of the demonstrations (planar wall, spatial plane).

use core::f64::consts::PI;

use nalgebra::{Matrix2x1, Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::geometry::{rot6, Task, TaskGeometry};
use super::linalg::{finite_arr, rot_z, split_pose, tilt, yaw};
use super::HybridError;

/// The full twist [v_x v_y v_z ω_x ω_y ω_z] as task space.
pub const SPATIAL: [usize; 6] = [0, 1, 2, 3, 4, 5];
/// The planar task space [v_x v_y] of an arm moving in the base xy plane.
pub const PLANAR_XY: [usize; 2] = [0, 1];

/// A task frame Z in the base frame: rotation R (columns: the axes of Z in base components)
/// and origin p.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Rotation: components in Z → components in the base frame.
    pub r: Matrix3<f64>,
    /// Origin of Z in the base frame.
    pub p: Vector3<f64>,
}

impl Frame {
    /// The base frame itself.
    pub fn identity() -> Self {
        Self {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }

    /// From a homogeneous transform (base ← Z).
    ///
    /// # Errors
    /// [`HybridError::NonFinite`] for NaN/∞, [`HybridError::InvalidParameter`] if the
    /// rotation block is not orthonormal with determinant +1 (within 1e-9).
    pub fn from_pose(pose: &[[f64; 4]; 4]) -> Result<Self, HybridError> {
        finite_arr(pose.as_flattened(), "frame pose")?;
        let (r, p) = split_pose(pose);
        let err = (r.transpose() * r - Matrix3::identity()).abs().max();
        if err > 1e-9 || (r.determinant() - 1.0).abs() > 1e-9 {
            return Err(HybridError::InvalidParameter {
                what: "frame rotation must be orthonormal with determinant +1",
            });
        }
        Ok(Self { r, p })
    }

    fn axis(&self, i: usize) -> Vector3<f64> {
        self.r.column(i).into_owned()
    }

    /// End-effector position in Z components.
    fn local(&self, pose: &[[f64; 4]; 4]) -> Vector3<f64> {
        let (_, p) = split_pose(pose);
        self.r.transpose() * (p - self.p)
    }
}

/// Orientation error R · R_refᵀ (base frame) of a pose.
fn orientation_error(pose: &[[f64; 4]; 4], r_ref: &Matrix3<f64>) -> Matrix3<f64> {
    let (r, _) = split_pose(pose);
    r * r_ref.transpose()
}

fn reference_rotation(r_ref: &[[f64; 3]; 3]) -> Result<Matrix3<f64>, HybridError> {
    let mut pose = [[0.0; 4]; 4];
    for i in 0..3 {
        pose[i][..3].copy_from_slice(&r_ref[i]);
    }
    pose[3][3] = 1.0;
    Ok(Frame::from_pose(&pose)?.r)
}

fn wrap(a: f64) -> f64 {
    let w = libm::remainder(a, 2.0 * PI);
    if w.is_finite() {
        w
    } else {
        a
    }
}

/// Course §2: a cube sliding along a rail. k = 2: v_x and ω_y free; the rail exerts F_y, F_z,
/// μ_x, μ_z (all in the rail frame Z).
///
/// s = [x, θ_y]: the displacement along the rail's x axis from its origin, and the rotation of
/// the end effector about the rail's y axis from the reference orientation `r_ref`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rail {
    frame: Frame,
    r_ref: Matrix3<f64>,
    geometry: TaskGeometry<6, 2, 4>,
}

impl Rail {
    /// T in the rail frame (course §2).
    pub fn t_local() -> SMatrix<f64, 6, 2> {
        let mut t = SMatrix::<f64, 6, 2>::zeros();
        t[(0, 0)] = 1.0;
        t[(4, 1)] = 1.0;
        t
    }

    /// Y in the rail frame (course §2): columns F_y, F_z, μ_x, μ_z.
    pub fn y_local() -> SMatrix<f64, 6, 4> {
        let mut y = SMatrix::<f64, 6, 4>::zeros();
        y[(1, 0)] = 1.0;
        y[(2, 1)] = 1.0;
        y[(3, 2)] = 1.0;
        y[(5, 3)] = 1.0;
        y
    }

    /// A rail with frame `frame` (in the base frame); `r_ref` is the end-effector orientation
    /// (base frame) at θ_y = 0.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] if `r_ref` is not a rotation.
    pub fn new(frame: Frame, r_ref: &[[f64; 3]; 3]) -> Result<Self, HybridError> {
        let geometry = TaskGeometry::new(Self::t_local(), Self::y_local())?.rotated(&frame.r);
        Ok(Self {
            frame,
            r_ref: reference_rotation(r_ref)?,
            geometry,
        })
    }
}

impl Task<6, 2, 4> for Rail {
    fn rows(&self) -> [usize; 6] {
        SPATIAL
    }
    fn geometry(&self, _s: &SVector<f64, 2>) -> Result<TaskGeometry<6, 2, 4>, HybridError> {
        Ok(self.geometry)
    }
    fn t_dot_s_dot(&self, _s: &SVector<f64, 2>, _sd: &SVector<f64, 2>) -> SVector<f64, 6> {
        SVector::zeros()
    }
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 2> {
        let e = orientation_error(pose, &self.r_ref);
        let (x, z) = (self.frame.axis(0), self.frame.axis(2));
        // (z, x, y) is right-handed: the rotation about y is read off the image of z.
        SVector::<f64, 2>::new(self.frame.local(pose).x, yaw(&e, &z, &x))
    }
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 4> {
        let e = orientation_error(pose, &self.r_ref);
        let (x, y, z) = (self.frame.axis(0), self.frame.axis(1), self.frame.axis(2));
        let p = self.frame.local(pose);
        // (z, x, y) is right-handed; the tilt of y is a rotation about z then about x.
        let (about_z, about_x) = tilt(&e, &z, &x, &y);
        SVector::<f64, 4>::new(p.y, p.z, about_x, about_z)
    }
}

/// Course §3, §5.2, §5.12: a rotating crank of radius e grasped at its handle. k = 2:
/// s = [α, β], the crank angle and the rotation of the grip about the crank axis;
/// [v; ω] = T(s) ṡ with T(s) = diag(R(α), R(α)) T_Z, where T_Z has e in the v_y row and 1 in
/// the ω_z row; Y(s) = diag(R(α), R(α)) Y_Z with columns F_x, F_z, M_x, M_y of the rotated
/// frame.
///
/// **Convention.** The course writes R_zᵀ(α) and P⁰ = [l cos α, l sin α, 0]ᵀ; with the frame
/// Z obtained from Z₀ by a rotation α about z, components are mapped from Z to Z₀ by R_z(α),
/// which is what this type uses (so that α(q) = atan2(y, x) of the handle position, course
/// §5.12). The course's matrices are these with α replaced by −α; TᵀY = 0 either way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crank {
    frame: Frame,
    radius: f64,
    r_ref: Matrix3<f64>,
}

impl Crank {
    /// T_Z (course §5.2): e in the v_y row, 1 in the ω_z row.
    pub fn t_local(radius: f64) -> SMatrix<f64, 6, 2> {
        let mut t = SMatrix::<f64, 6, 2>::zeros();
        t[(1, 0)] = radius;
        t[(5, 1)] = 1.0;
        t
    }

    /// Y_Z (course §3, §5.2): columns F_x, F_z, M_x, M_y.
    pub fn y_local() -> SMatrix<f64, 6, 4> {
        let mut y = SMatrix::<f64, 6, 4>::zeros();
        y[(0, 0)] = 1.0;
        y[(2, 1)] = 1.0;
        y[(3, 2)] = 1.0;
        y[(4, 3)] = 1.0;
        y
    }

    /// A crank turning about the z axis of `frame` (the crank frame Z₀ in the base frame),
    /// grasped at `radius` from the axis; `r_ref` is the end-effector orientation (base frame)
    /// at β = 0.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] for a radius that is not positive and finite or an
    /// `r_ref` that is not a rotation.
    pub fn new(frame: Frame, radius: f64, r_ref: &[[f64; 3]; 3]) -> Result<Self, HybridError> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(HybridError::InvalidParameter {
                what: "crank radius must be positive and finite",
            });
        }
        Ok(Self {
            frame,
            radius,
            r_ref: reference_rotation(r_ref)?,
        })
    }

    fn rotation(&self, alpha: f64) -> Matrix3<f64> {
        self.frame.r * rot_z(alpha)
    }
}

impl Task<6, 2, 4> for Crank {
    fn rows(&self) -> [usize; 6] {
        SPATIAL
    }
    fn geometry(&self, s: &SVector<f64, 2>) -> Result<TaskGeometry<6, 2, 4>, HybridError> {
        finite_arr(s.as_slice(), "s")?;
        Ok(
            TaskGeometry::new(Self::t_local(self.radius), Self::y_local())?
                .rotated(&self.rotation(s[0])),
        )
    }
    fn t_dot_s_dot(&self, s: &SVector<f64, 2>, sd: &SVector<f64, 2>) -> SVector<f64, 6> {
        // d/dt diag(R(α), R(α)) = α̇ diag(R₀ R_z'(α), R₀ R_z'(α)).
        let (sa, ca) = (libm::sin(s[0]), libm::cos(s[0]));
        let dr = self.frame.r * Matrix3::new(-sa, -ca, 0.0, ca, -sa, 0.0, 0.0, 0.0, 0.0);
        let v = rot6(&dr, &(Self::t_local(self.radius) * sd));
        v * sd[0]
    }
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 2> {
        let p = self.frame.local(pose);
        let e = orientation_error(pose, &self.r_ref);
        SVector::<f64, 2>::new(
            libm::atan2(p.y, p.x),
            yaw(&e, &self.frame.axis(0), &self.frame.axis(1)),
        )
    }
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 4> {
        let p = self.frame.local(pose);
        let alpha = libm::atan2(p.y, p.x);
        let r = self.rotation(alpha);
        let e = orientation_error(pose, &self.r_ref);
        let (rx, ry) = (r.column(0).into_owned(), r.column(1).into_owned());
        let (about_x, about_y) = tilt(&e, &rx, &ry, &self.frame.axis(2));
        SVector::<f64, 4>::new(libm::hypot(p.x, p.y) - self.radius, p.z, about_x, about_y)
    }
}

/// Course §4: a screw of pitch P (axial advance per revolution) along the z axis of its frame.
/// k = 1: s = z, the axial advance, with [v; ω] = [0 0 1 0 0 2π/P]ᵀ ż; Y (6×5) from the
/// zero-work condition, columns f_x, f_y, μ_x, μ_y, μ_z (with f_z = −μ_z 2π/P).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screw {
    frame: Frame,
    pitch: f64,
    r_ref: Matrix3<f64>,
    geometry: TaskGeometry<6, 1, 5>,
}

impl Screw {
    /// T in the screw frame (course §4).
    pub fn t_local(pitch: f64) -> SMatrix<f64, 6, 1> {
        let mut t = SMatrix::<f64, 6, 1>::zeros();
        t[(2, 0)] = 1.0;
        t[(5, 0)] = 2.0 * PI / pitch;
        t
    }

    /// Y in the screw frame (course §4).
    pub fn y_local(pitch: f64) -> SMatrix<f64, 6, 5> {
        let mut y = SMatrix::<f64, 6, 5>::zeros();
        y[(0, 0)] = 1.0;
        y[(1, 1)] = 1.0;
        y[(2, 4)] = -2.0 * PI / pitch;
        y[(3, 2)] = 1.0;
        y[(4, 3)] = 1.0;
        y[(5, 4)] = 1.0;
        y
    }

    /// A screw along the z axis of `frame`; `r_ref` is the end-effector orientation at s = 0.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] for a pitch that is zero or not finite, or an `r_ref`
    /// that is not a rotation.
    pub fn new(frame: Frame, pitch: f64, r_ref: &[[f64; 3]; 3]) -> Result<Self, HybridError> {
        if !(pitch != 0.0 && pitch.is_finite()) {
            return Err(HybridError::InvalidParameter {
                what: "screw pitch must be non-zero and finite",
            });
        }
        let geometry =
            TaskGeometry::new(Self::t_local(pitch), Self::y_local(pitch))?.rotated(&frame.r);
        Ok(Self {
            frame,
            pitch,
            r_ref: reference_rotation(r_ref)?,
            geometry,
        })
    }
}

impl Task<6, 1, 5> for Screw {
    fn rows(&self) -> [usize; 6] {
        SPATIAL
    }
    fn geometry(&self, _s: &SVector<f64, 1>) -> Result<TaskGeometry<6, 1, 5>, HybridError> {
        Ok(self.geometry)
    }
    fn t_dot_s_dot(&self, _s: &SVector<f64, 1>, _sd: &SVector<f64, 1>) -> SVector<f64, 6> {
        SVector::zeros()
    }
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(self.frame.local(pose).z)
    }
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 5> {
        let p = self.frame.local(pose);
        let e = orientation_error(pose, &self.r_ref);
        let (x, y, z) = (self.frame.axis(0), self.frame.axis(1), self.frame.axis(2));
        let (about_x, about_y) = tilt(&e, &x, &y, &z);
        let turn = wrap(yaw(&e, &x, &y) - 2.0 * PI / self.pitch * p.z);
        SVector::<f64, 5>::new(p.x, p.y, about_x, about_y, turn)
    }
}

/// A planar arm's end effector on a straight wall in the base xy plane (task space [v_x v_y],
/// k = 1): s is the distance travelled along the unit tangent from the wall's reference point,
/// λ the force the end effector exerts on the wall along the unit normal (into the wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    point: Vector2<f64>,
    tangent: Vector2<f64>,
    normal: Vector2<f64>,
    geometry: TaskGeometry<2, 1, 1>,
}

impl Wall {
    /// A wall through `point` with direction `tangent` (the direction of increasing s) and
    /// `normal` pointing into the wall; both are normalised.
    ///
    /// # Errors
    /// [`HybridError::NonFinite`], [`HybridError::RankDeficient`] for a zero vector,
    /// [`HybridError::NotOrthogonal`] if tangent and normal are not perpendicular.
    pub fn new(point: [f64; 2], tangent: [f64; 2], normal: [f64; 2]) -> Result<Self, HybridError> {
        finite_arr(&point, "wall point")?;
        // Checks finiteness, zero vectors and orthogonality of the given directions.
        TaskGeometry::<2, 1, 1>::new(
            Matrix2x1::new(tangent[0], tangent[1]),
            Matrix2x1::new(normal[0], normal[1]),
        )?;
        let t = Vector2::new(tangent[0], tangent[1]).normalize();
        let n = Vector2::new(normal[0], normal[1]).normalize();
        Ok(Self {
            point: Vector2::new(point[0], point[1]),
            tangent: t,
            normal: n,
            geometry: TaskGeometry::new(Matrix2x1::new(t.x, t.y), Matrix2x1::new(n.x, n.y))?,
        })
    }

    fn offset(&self, pose: &[[f64; 4]; 4]) -> Vector2<f64> {
        Vector2::new(pose[0][3], pose[1][3]) - self.point
    }

    /// The point of the wall at s.
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let p = self.point + self.tangent * s;
        [p.x, p.y]
    }
}

impl Task<2, 1, 1> for Wall {
    fn rows(&self) -> [usize; 2] {
        PLANAR_XY
    }
    fn geometry(&self, _s: &SVector<f64, 1>) -> Result<TaskGeometry<2, 1, 1>, HybridError> {
        Ok(self.geometry)
    }
    fn t_dot_s_dot(&self, _s: &SVector<f64, 1>, _sd: &SVector<f64, 1>) -> SVector<f64, 2> {
        SVector::zeros()
    }
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(self.tangent.dot(&self.offset(pose)))
    }
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(self.normal.dot(&self.offset(pose)))
    }
}

/// A flat tool face on a plane (full task space, k = 3): free are the translations along the
/// plane's tangents t₁, t₂ and the rotation about its normal n; the plane exerts the normal
/// force f_n and the moments about t₁ and t₂. s = [t₁·Δp, t₂·Δp, ψ] (ψ: rotation about n from
/// the reference orientation), λ = [f_n, μ₁, μ₂] (wrench the end effector exerts, n pointing
/// into the plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    point: Vector3<f64>,
    t1: Vector3<f64>,
    t2: Vector3<f64>,
    n: Vector3<f64>,
    r_ref: Matrix3<f64>,
    geometry: TaskGeometry<6, 3, 3>,
}

impl Plane {
    /// A plane through `point` with inward normal `normal` and first tangent `tangent`
    /// (normalised; t₂ = n × t₁), and the end-effector orientation `r_ref` at ψ = 0.
    ///
    /// # Errors
    /// [`HybridError::NonFinite`], [`HybridError::RankDeficient`] for a zero vector,
    /// [`HybridError::NotOrthogonal`] if tangent and normal are not perpendicular,
    /// [`HybridError::InvalidParameter`] if `r_ref` is not a rotation.
    pub fn new(
        point: [f64; 3],
        tangent: [f64; 3],
        normal: [f64; 3],
        r_ref: &[[f64; 3]; 3],
    ) -> Result<Self, HybridError> {
        finite_arr(&point, "plane point")?;
        let t1 = Vector3::from(tangent);
        let n = Vector3::from(normal);
        // Checks finiteness, zero vectors and orthogonality of the two given directions.
        TaskGeometry::<3, 1, 2>::new(
            SMatrix::<f64, 3, 1>::from_column_slice(t1.as_slice()),
            SMatrix::<f64, 3, 2>::from_columns(&[n, n.cross(&t1)]),
        )?;
        let (t1, n) = (t1.normalize(), n.normalize());
        let t2 = n.cross(&t1);
        let z = Vector3::zeros();
        let col = |a: &Vector3<f64>, b: &Vector3<f64>| {
            SVector::<f64, 6>::from_iterator(a.iter().chain(b.iter()).copied())
        };
        let t = SMatrix::<f64, 6, 3>::from_columns(&[col(&t1, &z), col(&t2, &z), col(&z, &n)]);
        let y = SMatrix::<f64, 6, 3>::from_columns(&[col(&n, &z), col(&z, &t1), col(&z, &t2)]);
        Ok(Self {
            point: Vector3::from(point),
            t1,
            t2,
            n,
            r_ref: reference_rotation(r_ref)?,
            geometry: TaskGeometry::new(t, y)?,
        })
    }
}

impl Task<6, 3, 3> for Plane {
    fn rows(&self) -> [usize; 6] {
        SPATIAL
    }
    fn geometry(&self, _s: &SVector<f64, 3>) -> Result<TaskGeometry<6, 3, 3>, HybridError> {
        Ok(self.geometry)
    }
    fn t_dot_s_dot(&self, _s: &SVector<f64, 3>, _sd: &SVector<f64, 3>) -> SVector<f64, 6> {
        SVector::zeros()
    }
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 3> {
        let (_, p) = split_pose(pose);
        let d = p - self.point;
        let e = orientation_error(pose, &self.r_ref);
        SVector::<f64, 3>::new(
            self.t1.dot(&d),
            self.t2.dot(&d),
            yaw(&e, &self.t1, &self.t2),
        )
    }
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, 3> {
        let (_, p) = split_pose(pose);
        let e = orientation_error(pose, &self.r_ref);
        let (a1, a2) = tilt(&e, &self.t1, &self.t2, &self.n);
        SVector::<f64, 3>::new(self.n.dot(&(p - self.point)), a1, a2)
    }
}
