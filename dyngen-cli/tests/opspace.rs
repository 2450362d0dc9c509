//! Operational-space model of a 6-joint arm (PUMA 560, interpreted lowered model) with the
//! geometric and the ZYZ analytical Jacobian: finite differences, B_A computed both ways, the
//! operational-space equation along the joint dynamics, and singular configurations.

use dyngen::{Config, Robot};
use dyngen_cli::simulate::Interpreter;
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::linalg::{mat_mul, mat_vec, transpose, Lu};
use dyngen_rt::opspace::{
    euler_zyz, operational_space, task_jacobian, OpSpaceError, Orientation, Task,
};
use dyngen_rt::Model;

fn puma() -> Interpreter {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
    let r = Robot::from_file(path, &Config::new()).unwrap();
    Interpreter::new(&r).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

const Q: [f64; 6] = [0.3, -0.6, 0.4, 0.5, 0.8, -0.2];
const QD: [f64; 6] = [0.4, -0.3, 0.6, -0.8, 0.5, 0.9];

fn check<M: Model<6>>(m: &M, orientation: Orientation) {
    let task = Task::<6>::leading(orientation).unwrap();
    let os = operational_space(m, &task, &Q, &QD).unwrap();
    let h = 1e-6;
    // J_A against finite differences: of (position, ZYZ angles) for the analytical
    // Jacobian; of position and of R (skew(ω) = Ṙ Rᵀ) for the geometric one.
    let pose = m.forward_kinematics(&Q);
    for j in 0..6 {
        let (mut qp, mut qm) = (Q, Q);
        qp[j] += h;
        qm[j] -= h;
        let (pp, pm) = (m.forward_kinematics(&qp), m.forward_kinematics(&qm));
        let mut col = [0.0; 6];
        for i in 0..3 {
            col[i] = (pp[i][3] - pm[i][3]) / (2.0 * h);
        }
        match orientation {
            Orientation::EulerZyz => {
                let (ep, em) = (euler_zyz(&pp), euler_zyz(&pm));
                for i in 0..3 {
                    col[3 + i] = (ep[i] - em[i]) / (2.0 * h);
                }
            }
            Orientation::Geometric => {
                // Ṙ Rᵀ = skew(ω).
                let mut rd = [[0.0; 3]; 3];
                for a in 0..3 {
                    for b in 0..3 {
                        rd[a][b] = (pp[a][b] - pm[a][b]) / (2.0 * h);
                    }
                }
                let mut w = [[0.0; 3]; 3];
                for a in 0..3 {
                    for b in 0..3 {
                        for k in 0..3 {
                            w[a][b] += rd[a][k] * pose[b][k];
                        }
                    }
                }
                col[3] = w[2][1];
                col[4] = w[0][2];
                col[5] = w[1][0];
            }
        }
        for i in 0..6 {
            assert!(
                close(os.ja[i][j], col[i], 1e-7),
                "{orientation:?} J_A[{i}][{j}] = {} vs {}",
                os.ja[i][j],
                col[i]
            );
        }
    }
    // J̇_A q̇ against d/dt (J_A(q + t q̇) q̇) at t = 0.
    let (mut qp, mut qm) = (Q, Q);
    for i in 0..6 {
        qp[i] += h * QD[i];
        qm[i] -= h * QD[i];
    }
    let (jp, _) = task_jacobian(m, &task, &qp, &QD).unwrap();
    let (jm, _) = task_jacobian(m, &task, &qm, &QD).unwrap();
    let (vp, vm) = (mat_vec(&jp, &QD), mat_vec(&jm, &QD));
    for i in 0..6 {
        let fd = (vp[i] - vm[i]) / (2.0 * h);
        assert!(
            close(os.ja_dot_qd[i], fd, 1e-6),
            "{orientation:?} J̇q̇[{i}] {} vs {fd}",
            os.ja_dot_qd[i]
        );
    }
    // B_A = (J_A B⁻¹ J_Aᵀ)⁻¹ = J_A⁻ᵀ B J_A⁻¹.
    let jinv = Lu::new(&os.ja, 1e-12).unwrap().inverse();
    let other = mat_mul(&transpose(&jinv), &mat_mul(&m.inertia(&Q), &jinv));
    let scale = os.b_a.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    for i in 0..6 {
        for j in 0..6 {
            assert!(
                (os.b_a[i][j] - other[i][j]).abs() < 1e-9 * scale,
                "B_A[{i}][{j}]"
            );
        }
    }
    // B_A ẍ + C_A ẋ + g_A = γ_A for q̈ of the (frictionless) joint-space dynamics.
    let tau = [10.0, -20.0, 5.0, 1.0, -0.5, 0.2];
    let qdd = m.forward_dynamics(&Q, &QD, &tau);
    let gamma = os.inverse_dynamics(&os.task_acceleration(&qdd));
    let back = os.joint_torque(&gamma);
    for i in 0..6 {
        assert!(
            close(back[i], tau[i], 1e-8),
            "{orientation:?} τ {back:?} vs {tau:?}"
        );
    }
}

#[test]
fn puma560_operational_space() {
    let p = puma();
    let m = WithFriction::none(p.model::<6>().unwrap());
    check(&m, Orientation::Geometric);
    check(&m, Orientation::EulerZyz);
}

#[test]
fn puma560_singularities_are_errors() {
    let p = puma();
    let m = WithFriction::none(p.model::<6>().unwrap());
    let task = Task::<6>::leading(Orientation::Geometric).unwrap();
    // Wrist singularity: q5 = 0 aligns the axes of joints 4 and 6.
    let mut q = Q;
    q[4] = 0.0;
    assert_eq!(
        operational_space(&m, &task, &q, &QD).unwrap_err(),
        OpSpaceError::SingularJacobian
    );
    // The ZYZ representation singularity away from kinematic singularities: with q5 = π/2
    // and q2 + q3 = ±π/2 the tool z axis is vertical (ϑ = 0 or π); the geometric task is fine.
    let euler = Task::<6>::leading(Orientation::EulerZyz).unwrap();
    let mut hits = 0;
    for d in [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2] {
        let q = [0.2, 0.3, d - 0.3, 0.0, std::f64::consts::FRAC_PI_2, 0.4];
        let pose = m.forward_kinematics(&q);
        if (pose[0][2].powi(2) + pose[1][2].powi(2)).sqrt() < 1e-9 {
            hits += 1;
            assert!(matches!(
                operational_space(&m, &euler, &q, &QD),
                Err(OpSpaceError::EulerSingularity { .. })
            ));
            assert!(operational_space(&m, &task, &q, &QD).is_ok());
        }
    }
    assert!(hits > 0);
    let mut nan = Q;
    nan[0] = f64::NAN;
    assert_eq!(
        operational_space(&m, &task, &nan, &QD).unwrap_err(),
        OpSpaceError::NonFiniteState
    );
}
