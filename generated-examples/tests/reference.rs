//! The compiled output of `dynamics!` agrees with the independent f64 reference
//! (`dyngen_tests::RefRobot`: world-frame RNEA, Jacobian-form B, CRBA, pose, J) on 1000 random
//! states per robot, to 1e-9 relative, for every robot in robots/: τ (also `_with`), B
//! (against both the Jacobian form and the CRBA; also `_with`), C q̇, g, friction, Y π, Y_b π_b,
//! forward dynamics (against the course's Newton–Euler method as an oracle, and
//! forward_dynamics(inverse_dynamics(q̈)) = q̈), J, J̇q̇ (Richardson-extrapolated central
//! differences of the reference J along q̇), pose, kinetic and potential energy.

use dyngen::{Config, Robot};
use dyngen_rt::Model;
use dyngen_tests::{rel_err, RefRobot};
use generated_examples as ge;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::collections::HashMap;

/// Random states per robot.
const STATES: usize = 1000;

fn load(name: &str) -> Robot {
    let file = match name.strip_suffix("_urdf") {
        Some(stem) => format!("{stem}.urdf"),
        None => format!("{name}.yaml"),
    };
    let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).expect("loads")
}

#[track_caller]
fn close_tol(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let s = want.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            rel_err(*a, *b, s) < tol,
            "{what}[{i}] = {a}, reference {b} (relative error {:e})",
            rel_err(*a, *b, s)
        );
    }
}

#[track_caller]
fn close(what: &str, got: &[f64], want: &[f64]) {
    close_tol(what, got, want, 1e-9);
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn matvec<const R: usize, const C: usize>(m: &[[f64; C]; R], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

fn matvec_dyn(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .expect("non-empty");
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

/// The course's Newton–Euler method for direct dynamics (§25.1): n from one reference RNEA
/// pass with q̈ = 0, B column by column from passes with g0 = 0, q̇ = 0, q̈ = e_i; then solve.
fn newton_euler_forward_dynamics(r: &RefRobot, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
    let n = q.len();
    let zero = vec![0.0; n];
    let bias = r.rnea(q, qd, &zero, true, true);
    let mut b = vec![vec![0.0; n]; n];
    for i in 0..n {
        let mut e = zero.clone();
        e[i] = 1.0;
        let col = r.rnea(q, &zero, &e, false, false);
        for j in 0..n {
            b[j][i] = col[j];
        }
    }
    solve(b, tau.iter().zip(&bias).map(|(t, n)| t - n).collect())
}

/// J̇ q̇ of the reference: d/dt (J(q + t q̇) q̇) at t = 0 (q̈ = 0 along that path), by central
/// differences with one Richardson step (error O(h⁴)).
fn reference_jdot_qdot(r: &RefRobot, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let jqd = |t: f64| -> Vec<f64> {
        let qt: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + t * b).collect();
        matvec_dyn(&r.jacobian(&qt), qd)
    };
    let d = |h: f64| -> Vec<f64> {
        let (p, m) = (jqd(h), jqd(-h));
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
    };
    let h = 2e-3;
    let (d1, d2) = (d(h), d(h / 2.0));
    d2.iter()
        .zip(&d1)
        .map(|(a, b)| (4.0 * a - b) / 3.0)
        .collect()
}

/// U = −Σ m_i g0ᵀ p_Ci from the reference's frames.
fn reference_potential(r: &RefRobot, q: &[f64]) -> f64 {
    let f = r.frames(q);
    r.links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let (rot, p) = f[i + 1];
            let c: Vec<f64> = (0..3)
                .map(|k| p[k] + (0..3).map(|j| rot[k][j] * l.com[j]).sum::<f64>())
                .collect();
            -l.m * (0..3).map(|k| r.gravity[k] * c[k]).sum::<f64>()
        })
        .sum()
}

/// A function of (q, q̇, q̈).
type StateFn<'a, const N: usize, T> = &'a dyn Fn(&[f64; N], &[f64; N], &[f64; N]) -> T;

/// The parts of a generated module that `dyngen_rt::Model` does not cover.
struct Extra<'a, const N: usize, const P: usize, const PB: usize> {
    pi: [f64; P],
    pib: [f64; PB],
    base_parameters: &'a dyn Fn(&[f64; P]) -> [f64; PB],
    regressor: StateFn<'a, N, [[f64; P]; N]>,
    base_regressor: StateFn<'a, N, [[f64; PB]; N]>,
    /// `inverse_dynamics_with(&Trig::new(q), …)`.
    inverse_dynamics_with: StateFn<'a, N, [f64; N]>,
    /// `inertia_with(&Trig::new(q))`.
    inertia_with: &'a dyn Fn(&[f64; N]) -> [[f64; N]; N],
}

fn check<const N: usize, const P: usize, const PB: usize>(
    m: &impl Model<N>,
    x: &Extra<'_, N, P, PB>,
    r: &RefRobot,
    seed: u64,
) {
    close("base_parameters(π)", &(x.base_parameters)(&x.pi), &x.pib);
    let mut rng = StdRng::seed_from_u64(seed);
    let zero = [0.0; N];
    for _ in 0..STATES {
        let mut v = |s: f64| -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let tau_ref = r.rnea(&q, &qd, &qdd, true, true);
        close(
            "inverse_dynamics",
            &m.inverse_dynamics(&q, &qd, &qdd),
            &tau_ref,
        );
        close(
            "inverse_dynamics_with",
            &(x.inverse_dynamics_with)(&q, &qd, &qdd),
            &tau_ref,
        );

        let b = flat(&m.inertia(&q));
        let b_jac: Vec<f64> = r.inertia(&q).into_iter().flatten().collect();
        let b_crba: Vec<f64> = r.crba(&q).into_iter().flatten().collect();
        close("inertia vs Jacobian-form B", &b, &b_jac);
        close("inertia vs CRBA", &b, &b_crba);
        close("inertia_with", &flat(&(x.inertia_with)(&q)), &b_crba);

        let g_ref = r.rnea(&q, &zero, &zero, true, false);
        close("gravity", &m.gravity(&q), &g_ref);
        let cqd_ref = r.rnea(&q, &qd, &zero, false, false);
        close("coriolis·q̇", &matvec(&m.coriolis(&q, &qd), &qd), &cqd_ref);
        let f_ref: Vec<f64> = r
            .rnea(&q, &qd, &zero, false, true)
            .iter()
            .zip(&cqd_ref)
            .map(|(a, b)| a - b)
            .collect();
        close("friction", &m.friction(&qd), &f_ref);

        let tau: [f64; N] = core::array::from_fn(|i| tau_ref[i]);
        close(
            "forward_dynamics(τ_ref)",
            &m.forward_dynamics(&q, &qd, &tau),
            &qdd,
        );
        let tau_gen = m.inverse_dynamics(&q, &qd, &qdd);
        close(
            "forward_dynamics(inverse_dynamics(q̈))",
            &m.forward_dynamics(&q, &qd, &tau_gen),
            &qdd,
        );
        // Any torque: the course's Newton–Euler method is the oracle.
        let gmax = g_ref.iter().fold(1.0, |a: f64, b| a.max(b.abs()));
        let tau_any: [f64; N] = core::array::from_fn(|_| rng.gen_range(-gmax..gmax));
        close(
            "forward_dynamics vs Newton–Euler method",
            &m.forward_dynamics(&q, &qd, &tau_any),
            &newton_euler_forward_dynamics(r, &q, &qd, &tau_any),
        );

        close(
            "regressor·π",
            &matvec(&(x.regressor)(&q, &qd, &qdd), &x.pi),
            &tau_ref,
        );
        close(
            "base_regressor·π_b",
            &matvec(&(x.base_regressor)(&q, &qd, &qdd), &x.pib),
            &tau_ref,
        );

        let j_ref: Vec<f64> = r.jacobian(&q).into_iter().flatten().collect();
        close("jacobian", &flat(&m.jacobian(&q)), &j_ref);
        close(
            "jacobian_dot_qdot",
            &m.jacobian_dot_qdot(&q, &qd),
            &reference_jdot_qdot(r, &q, &qd),
        );
        close(
            "forward_kinematics",
            &flat(&m.forward_kinematics(&q)),
            &flat(&r.pose(&q)),
        );
        let t_ref = 0.5
            * matvec_dyn(&r.crba(&q), &qd)
                .iter()
                .zip(&qd)
                .map(|(a, b)| a * b)
                .sum::<f64>();
        close("kinetic_energy", &[m.kinetic_energy(&q, &qd)], &[t_ref]);
        close(
            "potential_energy",
            &[m.potential_energy(&q)],
            &[reference_potential(r, &q)],
        );
    }
}

macro_rules! check_numeric_robot {
    ($test:ident, $m:ident) => {
        #[test]
        fn $test() {
            use ge::$m::*;
            let r = load(stringify!($m));
            let reference = RefRobot::new(&r, &r.param_values(&[]).expect("values"));
            let extra = Extra {
                pi: PI,
                pib: PIB,
                base_parameters: &base_parameters,
                regressor: &regressor,
                base_regressor: &base_regressor,
                inverse_dynamics_with: &|q, qd, qdd| inverse_dynamics_with(&Trig::new(q), qd, qdd),
                inertia_with: &|q| inertia_with(&Trig::new(q)),
            };
            check(&Robot, &extra, &reference, 7);
        }
    };
}

check_numeric_robot!(panda_matches_the_reference, panda);
check_numeric_robot!(puma560_matches_the_reference, puma560);
check_numeric_robot!(rx90_matches_the_reference, rx90);
check_numeric_robot!(rx90_urdf_matches_the_reference, rx90_urdf);

#[test]
fn urdf_joint_limits_are_constants() {
    use generated_examples::rx90_urdf::{QD_MAX, Q_MAX, Q_MIN, TAU_MAX};
    assert!((Q_MIN[0] + 160f64.to_radians()).abs() < 1e-15);
    assert!((Q_MAX[4] - 120f64.to_radians()).abs() < 1e-15);
    // Joint 6 is `continuous`: no position limits.
    assert_eq!((Q_MIN[5], Q_MAX[5]), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(QD_MAX, [6.0, 6.0, 7.0, 8.0, 8.0, 10.0]);
    assert_eq!(TAU_MAX, [300.0, 300.0, 150.0, 50.0, 50.0, 30.0]);
}
check_numeric_robot!(scara_matches_the_reference, scara);
check_numeric_robot!(stanford_matches_the_reference, stanford);
check_numeric_robot!(ur5_matches_the_reference, ur5);

/// Random values in [0.5, 2) for the symbolic parameters of `r`, by name, and the reference
/// built from them.
fn symbolic_values(r: &Robot, rng: &mut StdRng) -> (HashMap<String, f64>, RefRobot) {
    let mut vals: HashMap<dyngen::Var, f64> = r.param_values(&[]).expect("values");
    let mut x = HashMap::new();
    for p in r.params() {
        let v = rng.gen_range(0.5..2.0);
        vals.insert(p.var, v);
        x.insert(p.name.clone(), v);
    }
    (x, RefRobot::new(r, &vals))
}

#[test]
fn planar2_matches_the_reference() {
    use ge::planar2::*;
    let r = load("planar2");
    let (x, reference) = symbolic_values(&r, &mut StdRng::seed_from_u64(6));
    let p = Params {
        a1: x["a1"],
        a2: x["a2"],
        l1: x["l1"],
        l2: x["l2"],
        m1: x["m1"],
        m2: x["m2"],
        I1: x["I1"],
        I2: x["I2"],
        g: x["g"],
    };
    let extra = Extra {
        pi: standard_parameters(&p),
        pib: base_parameter_values(&p),
        base_parameters: &|pi| base_parameters(&p, pi),
        regressor: &|q, qd, qdd| regressor(&p, q, qd, qdd),
        base_regressor: &|q, qd, qdd| base_regressor(&p, q, qd, qdd),
        inverse_dynamics_with: &|q, qd, qdd| inverse_dynamics_with(&p, &Trig::new(q), qd, qdd),
        inertia_with: &|q| inertia_with(&p, &Trig::new(q)),
    };
    check(&p, &extra, &reference, 6);
}

#[test]
fn cartesian2_matches_the_reference() {
    use ge::cartesian2::*;
    let r = load("cartesian2");
    let (x, reference) = symbolic_values(&r, &mut StdRng::seed_from_u64(5));
    let p = Params {
        m1: x["m1"],
        m2: x["m2"],
        g: x["g"],
    };
    let extra = Extra {
        pi: standard_parameters(&p),
        pib: base_parameter_values(&p),
        base_parameters: &base_parameters,
        regressor: &|q, qd, qdd| regressor(&p, q, qd, qdd),
        base_regressor: &|q, qd, qdd| base_regressor(&p, q, qd, qdd),
        inverse_dynamics_with: &|q, qd, qdd| inverse_dynamics_with(&p, &Trig::new(q), qd, qdd),
        inertia_with: &|q| inertia_with(&p, &Trig::new(q)),
    };
    check(&p, &extra, &reference, 5);
}
