//! The exact Lagrange model, evaluated numerically, agrees with an independent plain-f64
//! recursive Newton–Euler implementation (and the Jacobian form of B, the pose and the
//! geometric Jacobian) for every robot in robots/, at random states.

use dyngen::model::numeric::{Binding, State};
use dyngen::{Config, Robot, SymbolicModel};
use dyngen_tests::{rel_err, robot_paths, RefRobot};
use rand::{Rng, SeedableRng};

#[test]
fn lagrange_equals_newton_euler_reference() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for path in robot_paths() {
        let r = Robot::from_file(&path, &Config::new()).expect("loads");
        let mut vals = r.param_values(&[]).expect("values");
        for p in r.params() {
            vals.entry(p.var).or_insert_with(|| rng.gen_range(0.5..2.0));
        }
        let reference = RefRobot::new(&r, &vals);
        let m = SymbolicModel::new(&r);
        let tau_sym = m.tau(&r, true);
        let n = r.n();
        for _ in 0..200 {
            let mut v = |s: f64| (0..n).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
            let st = State {
                q: v(3.0),
                qd: v(2.0),
                qdd: v(2.0),
            };
            let bind = Binding::new(&r, &vals, &st).expect("bind");
            let tau = bind.eval_vec(&tau_sym).expect("tau");
            let tau_ref = reference.rnea(&st.q, &st.qd, &st.qdd, true, true);
            let scale = tau_ref.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
            for i in 0..n {
                assert!(
                    rel_err(tau[i], tau_ref[i], scale) < 1e-9,
                    "{}: tau{} {} vs reference {}",
                    r.name(),
                    i + 1,
                    tau[i],
                    tau_ref[i]
                );
            }
            let b = bind.eval_mat(&m.b).expect("B");
            let b_ref = reference.inertia(&st.q);
            let bscale = b_ref
                .iter()
                .flatten()
                .fold(1e-6, |a: f64, b| a.max(b.abs()));
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        rel_err(b[i][j], b_ref[i][j], bscale) < 1e-9,
                        "{}: B{}{}",
                        r.name(),
                        i + 1,
                        j + 1
                    );
                }
            }
            let jac = bind.eval_mat(&m.jacobian).expect("J");
            let jac_ref = reference.jacobian(&st.q);
            let pose = bind
                .eval_mat(
                    &m.kin
                        .ee
                        .to_mat4()
                        .iter()
                        .map(|row| row.to_vec())
                        .collect::<Vec<_>>(),
                )
                .expect("pose");
            let pose_ref = reference.pose(&st.q);
            for i in 0..6 {
                for j in 0..n {
                    assert!(
                        (jac[i][j] - jac_ref[i][j]).abs() < 1e-9,
                        "{}: J{}{}",
                        r.name(),
                        i + 1,
                        j + 1
                    );
                }
            }
            for i in 0..4 {
                for j in 0..4 {
                    assert!(
                        (pose[i][j] - pose_ref[i][j]).abs() < 1e-9,
                        "{}: pose{}{}",
                        r.name(),
                        i + 1,
                        j + 1
                    );
                }
            }
        }
    }
}
