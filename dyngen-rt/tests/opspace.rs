//! Operational-space model on the hand-written planar arm (task [x, y]).

use crate::common;

use common::PLANAR2;
use dyngen_rt::linalg::{mat_mul, mat_vec, transpose, Lu};
use dyngen_rt::opspace::{operational_space, task_jacobian, OpSpaceError, Orientation, Task};
use dyngen_rt::Model;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn planar_task_xy() {
    let task = Task::<2>::leading(Orientation::Geometric).unwrap();
    let (q, qd) = ([0.4, 1.1], [0.7, -0.3]);
    let os = operational_space(&PLANAR2, &task, &q, &qd).unwrap();
    // J_A against finite differences of the position.
    let h = 1e-6;
    for j in 0..2 {
        let (mut qp, mut qm) = (q, q);
        qp[j] += h;
        qm[j] -= h;
        let (pp, pm) = (
            PLANAR2.forward_kinematics(&qp),
            PLANAR2.forward_kinematics(&qm),
        );
        for i in 0..2 {
            let fd = (pp[i][3] - pm[i][3]) / (2.0 * h);
            assert!(close(os.ja[i][j], fd, 1e-8), "J[{i}][{j}]");
        }
    }
    // J̇ q̇ against d/dt (J(q + t q̇) q̇).
    let (mut qp, mut qm) = (q, q);
    for i in 0..2 {
        qp[i] += h * qd[i];
        qm[i] -= h * qd[i];
    }
    let (jp, _) = task_jacobian(&PLANAR2, &task, &qp, &qd).unwrap();
    let (jm, _) = task_jacobian(&PLANAR2, &task, &qm, &qd).unwrap();
    let (vp, vm) = (mat_vec(&jp, &qd), mat_vec(&jm, &qd));
    for i in 0..2 {
        assert!(close(os.ja_dot_qd[i], (vp[i] - vm[i]) / (2.0 * h), 1e-7));
    }
    // B_A = J⁻ᵀ B J⁻¹.
    let jinv = Lu::new(&os.ja, 1e-12).unwrap().inverse();
    let other = mat_mul(&transpose(&jinv), &mat_mul(&PLANAR2.inertia(&q), &jinv));
    for i in 0..2 {
        for j in 0..2 {
            assert!(close(os.b_a[i][j], other[i][j], 1e-10));
        }
    }
    // B_A ẍ + C_A ẋ + g_A = γ_A along the joint-space dynamics.
    let tau = [3.0, -1.5];
    let qdd = PLANAR2.forward_dynamics(&q, &qd, &tau);
    let gamma = os.inverse_dynamics(&os.task_acceleration(&qdd));
    let back = os.joint_torque(&gamma);
    for i in 0..2 {
        assert!(close(back[i], tau[i], 1e-10), "{back:?} vs {tau:?}");
    }
    let g = os.task_force(&tau);
    let t2 = os.joint_torque(&g);
    assert!(close(t2[0], tau[0], 1e-12) && close(t2[1], tau[1], 1e-12));
}

#[test]
fn singular_and_bad_tasks_are_errors() {
    let task = Task::<2>::leading(Orientation::Geometric).unwrap();
    // Outstretched arm: q2 = 0.
    assert_eq!(
        operational_space(&PLANAR2, &task, &[0.3, 0.0], &[0.0; 2]).unwrap_err(),
        OpSpaceError::SingularJacobian
    );
    assert_eq!(
        operational_space(&PLANAR2, &task, &[0.3, f64::NAN], &[0.0; 2]).unwrap_err(),
        OpSpaceError::NonFiniteState
    );
    // The planar arm has no z motion: the task [x, z] is singular everywhere.
    let xz = Task::new([0, 2], Orientation::Geometric).unwrap();
    assert_eq!(
        operational_space(&PLANAR2, &xz, &[0.3, 1.0], &[0.0; 2]).unwrap_err(),
        OpSpaceError::SingularJacobian
    );
    // ZYZ angles of a planar arm sit at ϑ = 0.
    let euler = Task::new([0, 3], Orientation::EulerZyz).unwrap();
    assert!(matches!(
        operational_space(&PLANAR2, &euler, &[0.3, 1.0], &[0.0; 2]),
        Err(OpSpaceError::EulerSingularity { .. })
    ));
    assert_eq!(
        Task::<2>::new([1, 1], Orientation::Geometric).unwrap_err(),
        OpSpaceError::InvalidTask { row: 1 }
    );
    assert_eq!(
        Task::<2>::new([0, 6], Orientation::Geometric).unwrap_err(),
        OpSpaceError::InvalidTask { row: 6 }
    );
    assert!(Task::<7>::leading(Orientation::Geometric).is_err());
}
