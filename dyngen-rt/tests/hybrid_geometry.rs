//! Task geometry (hybrid-force-control.md §2–§5.3, §5.11): the course's examples, the checks
//! of `TaskGeometry::new`, the pseudo-inverse estimate of λ.

use core::f64::consts::PI;

use dyngen_rt::hybrid::{Crank, Frame, HybridError, Plane, Rail, Screw, Task, TaskGeometry, Wall};
use nalgebra::{DMatrixView, Matrix3, SMatrix, SVector, Vector3};

fn assert_valid<const M: usize, const K: usize, const L: usize>(g: &TaskGeometry<M, K, L>) {
    let tty = g.t().transpose() * g.y();
    assert!(tty.abs().max() < 1e-14, "TᵀY = {tty}");
    let basis = g.basis();
    let chol = nalgebra::Cholesky::new(basis.transpose() * basis).expect("[T Y] singular");
    let min = (0..M)
        .map(|i| chol.l_dirty()[(i, i)])
        .fold(f64::INFINITY, f64::min);
    assert!(min > 1e-3, "[T Y] nearly singular: {basis}");
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[test]
fn rail_matrices_are_the_course_ones() {
    // Course §2: T picks v_x and ω_y, Y picks F_y, F_z, μ_x, μ_z.
    #[rustfmt::skip]
    let t = SMatrix::<f64, 6, 2>::from_row_slice(&[
        1.0, 0.0,
        0.0, 0.0,
        0.0, 0.0,
        0.0, 0.0,
        0.0, 1.0,
        0.0, 0.0,
    ]);
    #[rustfmt::skip]
    let y = SMatrix::<f64, 6, 4>::from_row_slice(&[
        0.0, 0.0, 0.0, 0.0,
        1.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    ]);
    assert_eq!(Rail::t_local(), t);
    assert_eq!(Rail::y_local(), y);
    let rail = Rail::new(Frame::identity(), &I3).unwrap();
    let g = rail.geometry(&SVector::zeros()).unwrap();
    assert_eq!(g.t(), &t);
    assert_eq!(g.y(), &y);
    assert_valid(&g);
    // [v; ω] = T [v_x; ω_y]
    let tw = g.t() * SVector::<f64, 2>::new(0.3, -2.0);
    assert_eq!(tw.as_slice(), &[0.3, 0.0, 0.0, 0.0, -2.0, 0.0]);
}

#[test]
fn crank_matches_the_course_for_every_angle() {
    let e = 0.25;
    let crank = Crank::new(Frame::identity(), e, &I3).unwrap();
    for i in 0..24 {
        let alpha = -PI + i as f64 * PI / 12.0;
        let g = crank.geometry(&SVector::<f64, 2>::new(alpha, 0.3)).unwrap();
        assert_valid(&g);
        // The course's T(α) = diag(R_zᵀ(α'), R_zᵀ(α')) T_Z with α' = −α (see Crank's doc).
        let rzt = rz(-alpha).transpose();
        let blk = |x: &SMatrix<f64, 6, 2>| {
            let mut out = SMatrix::<f64, 6, 2>::zeros();
            out.fixed_view_mut::<3, 2>(0, 0)
                .copy_from(&(rzt * x.fixed_view::<3, 2>(0, 0)));
            out.fixed_view_mut::<3, 2>(3, 0)
                .copy_from(&(rzt * x.fixed_view::<3, 2>(3, 0)));
            out
        };
        assert!((g.t() - blk(&Crank::t_local(e))).abs().max() < 1e-15);
        // Column 1 of T is e times the tangent of the circle P⁰ = e [cos α, sin α, 0].
        let tangent = Vector3::new(-alpha.sin(), alpha.cos(), 0.0) * e;
        assert!((g.t().fixed_view::<3, 1>(0, 0) - tangent).norm() < 1e-15);
        // Y's first column is the radial force F_x of the rotated frame.
        assert!((g.y()[(0, 0)] - alpha.cos()).abs() < 1e-15);
        assert!((g.y()[(1, 0)] - alpha.sin()).abs() < 1e-15);
    }
}

#[test]
fn crank_measures_s_and_t_dot_is_the_derivative() {
    let frame = Frame::from_pose(&[
        [0.0, -1.0, 0.0, 0.5],
        [1.0, 0.0, 0.0, 0.2],
        [0.0, 0.0, 1.0, 0.1],
        [0.0, 0.0, 0.0, 1.0],
    ])
    .unwrap();
    let e = 0.3;
    let crank = Crank::new(frame, e, &I3).unwrap();
    // A pose on the crank at α = 0.7 with the grip turned by β = −0.4.
    let (alpha, beta) = (0.7_f64, -0.4_f64);
    let local = Vector3::new(e * alpha.cos(), e * alpha.sin(), 0.0);
    let p = frame.r * local + frame.p;
    let r = rz(PI / 2.0 + beta) * rz(-PI / 2.0); // β about the crank axis (= base z here)
    let pz = pose(&r, &p);
    let s = crank.s_from_pose(&pz);
    assert!(
        (s[0] - alpha).abs() < 1e-12 && (s[1] - beta).abs() < 1e-12,
        "{s}"
    );
    assert!(crank.violation(&pz).norm() < 1e-12);
    // Ṫ ṡ against a central difference of T(s(t)) ṡ.
    let sd = SVector::<f64, 2>::new(1.3, -0.2);
    let h = 1e-6;
    let t_at = |a: f64| {
        *crank
            .geometry(&SVector::<f64, 2>::new(a, beta))
            .unwrap()
            .t()
    };
    let fd = (t_at(alpha + h * sd[0]) - t_at(alpha - h * sd[0])) / (2.0 * h) * sd;
    let an = crank.t_dot_s_dot(&s, &sd);
    assert!((fd - an).norm() < 1e-8, "{fd} vs {an}");
}

#[test]
fn screw_matrices_are_the_course_ones() {
    let pitch = 0.005;
    let k = 2.0 * PI / pitch;
    let t = Screw::t_local(pitch);
    assert_eq!(t.as_slice(), &[0.0, 0.0, 1.0, 0.0, 0.0, k]);
    #[rustfmt::skip]
    let y = SMatrix::<f64, 6, 5>::from_row_slice(&[
        1.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0, -k,
        0.0, 0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    assert_eq!(Screw::y_local(pitch), y);
    let screw = Screw::new(Frame::identity(), pitch, &I3).unwrap();
    let g = screw.geometry(&SVector::zeros()).unwrap();
    assert_valid(&g);
    // Zero work: f_z = −μ_z 2π/P for every admissible wrench.
    let h = g.y() * SVector::<f64, 5>::new(1.0, 2.0, 3.0, 4.0, 5.0);
    assert!((h[2] + h[5] * k).abs() < 1e-9);
    assert!((h.transpose() * g.t())[0].abs() < 1e-9);
    // Advancing z by P/8 turns the end effector by π/4: on the contact, s = z.
    let p = pose(&rz(PI / 4.0), &Vector3::new(0.0, 0.0, pitch / 8.0));
    assert!(screw.violation(&p).norm() < 1e-12);
    assert!((screw.s_from_pose(&p)[0] - pitch / 8.0).abs() < 1e-15);
    assert!(matches!(
        Screw::new(Frame::identity(), 0.0, &I3),
        Err(HybridError::InvalidParameter { .. })
    ));
}

#[test]
fn rotated_geometry_stays_orthogonal() {
    let r = rz(0.4) * rx(1.1);
    let g = TaskGeometry::new(Screw::t_local(0.01), Screw::y_local(0.01))
        .unwrap()
        .rotated(&r);
    assert!((g.t().transpose() * g.y()).abs().max() < 1e-9);
    // The stored pseudo-inverses are still the pseudo-inverses.
    let eye = g.y_pinv() * g.y();
    assert!((eye - SMatrix::<f64, 5, 5>::identity()).abs().max() < 1e-12);
    let eye = g.t_pinv() * g.t();
    assert!((eye[(0, 0)] - 1.0).abs() < 1e-12);
}

#[test]
fn lambda_is_recovered_by_the_pseudo_inverse() {
    // Course §5.11: λ = Y⁺ h, exact for h = Y λ, least squares otherwise.
    let g = TaskGeometry::new(Screw::t_local(0.02), Screw::y_local(0.02)).unwrap();
    let lambda = SVector::<f64, 5>::new(3.0, -1.0, 0.5, 2.0, -0.01);
    let h = g.y() * lambda;
    assert!((g.lambda(&h) - lambda).norm() < 1e-12);
    // A component along T (not a constraint wrench) is ignored by the estimate.
    let noisy = h + g.t() * 7.0;
    assert!((g.lambda(&noisy) - lambda).norm() < 1e-12);
}

#[test]
fn plane_and_wall_geometry() {
    let plane = Plane::new([0.1, 0.2, 0.3], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], &I3).unwrap();
    let g = plane.geometry(&SVector::zeros()).unwrap();
    assert_valid(&g);
    let p = pose(&rz(0.3), &Vector3::new(0.5, 0.7, 0.3));
    let s = plane.s_from_pose(&p);
    // t₂ = n × t₁ = −y.
    assert!(
        (s - SVector::<f64, 3>::new(0.4, -0.5, -0.3)).norm() < 1e-12,
        "{s}"
    );
    assert!(plane.violation(&p).norm() < 1e-12);

    let wall = Wall::new([1.2, 0.0], [0.0, 2.0], [3.0, 0.0]).unwrap();
    let g = wall.geometry(&SVector::zeros()).unwrap();
    assert_eq!(g.t().as_slice(), &[0.0, 1.0]);
    assert_eq!(g.y().as_slice(), &[1.0, 0.0]);
    let p = pose(&Matrix3::identity(), &Vector3::new(1.25, -0.3, 0.0));
    assert!((wall.s_from_pose(&p)[0] + 0.3).abs() < 1e-15);
    assert!((wall.violation(&p)[0] - 0.05).abs() < 1e-15);
}

#[test]
fn bad_geometry_is_a_typed_error() {
    // Not orthogonal.
    let mut t = Rail::t_local();
    t[(1, 0)] = 0.1;
    assert!(matches!(
        TaskGeometry::new(t, Rail::y_local()),
        Err(HybridError::NotOrthogonal { .. })
    ));
    // Rank deficient: a zero column, and two equal columns.
    let mut y = Rail::y_local();
    y.column_mut(3).fill(0.0);
    assert!(matches!(
        TaskGeometry::new(Rail::t_local(), y),
        Err(HybridError::RankDeficient { matrix: "Y", .. })
    ));
    let mut y = Rail::y_local();
    let c0 = y.column(0).into_owned();
    y.column_mut(1).copy_from(&c0);
    assert!(matches!(
        TaskGeometry::new(Rail::t_local(), y),
        Err(HybridError::RankDeficient { matrix: "Y", .. })
    ));
    // Non-finite.
    let mut t = Rail::t_local();
    t[(0, 0)] = f64::NAN;
    assert_eq!(
        TaskGeometry::new(t, Rail::y_local()),
        Err(HybridError::NonFinite { what: "T" })
    );
    // k + (m − k) ≠ m.
    assert!(matches!(
        TaskGeometry::<6, 2, 3>::new(Rail::t_local(), SMatrix::<f64, 6, 3>::zeros()),
        Err(HybridError::Dimensions { m: 6, k: 2, l: 3 })
    ));
    // Wrong run-time shapes.
    let data = [0.0; 36];
    let t5 = DMatrixView::from_slice(&data[..10], 5, 2);
    let y = DMatrixView::from_slice(&data[..24], 6, 4);
    assert_eq!(
        TaskGeometry::<6, 2, 4>::from_dyn(t5, y),
        Err(HybridError::Shape {
            matrix: "T",
            expected: (6, 2),
            found: (5, 2)
        })
    );
    let t = DMatrixView::from_slice(&data[..12], 6, 2);
    let y3 = DMatrixView::from_slice(&data[..18], 6, 3);
    assert!(matches!(
        TaskGeometry::<6, 2, 4>::from_dyn(t, y3),
        Err(HybridError::Shape { matrix: "Y", .. })
    ));
    // The right shapes go through to the checks.
    let tt = Rail::t_local();
    let yy = Rail::y_local();
    let g = TaskGeometry::<6, 2, 4>::from_dyn(
        DMatrixView::from_slice(tt.as_slice(), 6, 2),
        DMatrixView::from_slice(yy.as_slice(), 6, 4),
    )
    .unwrap();
    assert_eq!(g.t(), &tt);
    // Wall and plane with non-perpendicular directions.
    assert!(matches!(
        Wall::new([0.0, 0.0], [1.0, 1.0], [1.0, 0.0]),
        Err(HybridError::NotOrthogonal { .. })
    ));
    assert!(matches!(
        Plane::new([0.0; 3], [0.0; 3], [0.0, 0.0, 1.0], &I3),
        Err(HybridError::RankDeficient { .. })
    ));
    assert!(matches!(
        Crank::new(Frame::identity(), -1.0, &I3),
        Err(HybridError::InvalidParameter { .. })
    ));
    assert!(matches!(
        Rail::new(
            Frame::identity(),
            &[[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        ),
        Err(HybridError::InvalidParameter { .. })
    ));
    // Every error prints.
    let e = TaskGeometry::new(Rail::t_local(), SMatrix::<f64, 6, 4>::zeros()).unwrap_err();
    assert!(e.to_string().contains("full column rank"), "{e}");
}

fn rz(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), -a.sin(), 0.0, a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0)
}

fn rx(a: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), -a.sin(), 0.0, a.sin(), a.cos())
}

fn pose(r: &Matrix3<f64>, p: &Vector3<f64>) -> [[f64; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = r[(i, j)];
        }
        out[i][3] = p[i];
    }
    out[3][3] = 1.0;
    out
}
