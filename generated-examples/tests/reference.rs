//! The compiled output of `dynamics!` agrees with the independent f64 reference
//! (`dyngen_tests::RefRobot`: RNEA, Jacobian-form B, pose, J) on random states.

use dyngen::{LoadOptions, Robot};
use dyngen_tests::{rel_err, RefRobot};
use generated_examples::planar2;
use rand::{Rng, SeedableRng};
use std::collections::HashMap;

fn load(name: &str) -> Robot {
    let file = match name.strip_suffix("_urdf") {
        Some(stem) => format!("{stem}.urdf"),
        None => format!("{name}.yaml"),
    };
    let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &LoadOptions::default()).expect("loads")
}

fn close(what: &str, got: &[f64], want: &[f64]) {
    let s = want.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            rel_err(*a, *b, s) < 1e-9,
            "{what}[{i}] = {a}, reference {b}"
        );
    }
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn matvec<const R: usize, const C: usize>(m: &[[f64; C]; R], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

#[test]
fn planar2_matches_the_reference() {
    use planar2::*;
    let r = load("planar2");
    let mut rng = rand::rngs::StdRng::seed_from_u64(6);
    let mut vals: HashMap<dyngen::Var, f64> = r.param_values(&[]).expect("values");
    let mut x = HashMap::new();
    for p in &r.params {
        let v = rng.gen_range(0.5..2.0);
        vals.insert(p.var, v);
        x.insert(p.name.clone(), v);
    }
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
    let reference = RefRobot::new(&r, &vals);
    let pi = standard_parameters(&p);
    let pib = base_parameter_values(&p);
    close("base_parameters(π)", &base_parameters(&p, &pi), &pib);
    for _ in 0..200 {
        let mut v = |s: f64| -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let tau_ref = reference.rnea(&q, &qd, &qdd, true, true);
        close(
            "inverse_dynamics",
            &inverse_dynamics(&p, &q, &qd, &qdd),
            &tau_ref,
        );
        let b_ref: Vec<f64> = reference.inertia(&q).into_iter().flatten().collect();
        close("inertia", &flat(&inertia(&p, &q)), &b_ref);
        let tau: [f64; N] = core::array::from_fn(|i| tau_ref[i]);
        close(
            "forward_dynamics",
            &forward_dynamics(&p, &q, &qd, &tau),
            &qdd,
        );
        close(
            "regressor·π",
            &matvec(&regressor(&p, &q, &qd, &qdd), &pi),
            &tau_ref,
        );
        close(
            "base_regressor·π_b",
            &matvec(&base_regressor(&p, &q, &qd, &qdd), &pib),
            &tau_ref,
        );
        let j_ref: Vec<f64> = reference.jacobian(&q).into_iter().flatten().collect();
        close("jacobian", &flat(&jacobian(&p, &q)), &j_ref);
        close(
            "forward_kinematics",
            &flat(&forward_kinematics(&p, &q)),
            &flat(&reference.pose(&q)),
        );
    }
}

macro_rules! check_numeric_robot {
    ($test:ident, $m:ident) => {
        #[test]
        fn $test() {
            use generated_examples::$m::*;
            let r = load(stringify!($m));
            let vals = r.param_values(&[]).expect("values");
            let reference = RefRobot::new(&r, &vals);
            let mut rng = rand::rngs::StdRng::seed_from_u64(7);
            close("base_parameters(PI)", &base_parameters(&PI), &PIB);
            for _ in 0..200 {
                let mut v = |s: f64| -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
                let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
                let zero = [0.0; N];
                let t = Trig::new(&q);
                let tau_ref = reference.rnea(&q, &qd, &qdd, true, true);
                close(
                    "inverse_dynamics",
                    &inverse_dynamics(&q, &qd, &qdd),
                    &tau_ref,
                );
                close(
                    "inverse_dynamics_with",
                    &inverse_dynamics_with(&t, &qd, &qdd),
                    &tau_ref,
                );
                let b_ref: Vec<f64> = reference.inertia(&q).into_iter().flatten().collect();
                close("inertia", &flat(&inertia(&q)), &b_ref);
                close(
                    "gravity",
                    &gravity(&q),
                    &reference.rnea(&q, &zero, &zero, true, false),
                );
                close(
                    "coriolis·q̇",
                    &matvec(&coriolis(&q, &qd), &qd),
                    &reference.rnea(&q, &qd, &zero, false, false),
                );
                let with_f = reference.rnea(&q, &qd, &zero, false, true);
                let without_f = reference.rnea(&q, &qd, &zero, false, false);
                let f_ref: Vec<f64> = with_f.iter().zip(&without_f).map(|(a, b)| a - b).collect();
                close("friction", &friction(&qd), &f_ref);
                let tau: [f64; N] = core::array::from_fn(|i| tau_ref[i]);
                close("forward_dynamics", &forward_dynamics(&q, &qd, &tau), &qdd);
                close(
                    "regressor·PI",
                    &matvec(&regressor(&q, &qd, &qdd), &PI),
                    &tau_ref,
                );
                close(
                    "base_regressor·PIB",
                    &matvec(&base_regressor(&q, &qd, &qdd), &PIB),
                    &tau_ref,
                );
                let j_ref: Vec<f64> = reference.jacobian(&q).into_iter().flatten().collect();
                close("jacobian", &flat(&jacobian(&q)), &j_ref);
                close(
                    "forward_kinematics",
                    &flat(&forward_kinematics(&q)),
                    &flat(&reference.pose(&q)),
                );
                let bq = matvec(&inertia(&q), &qd);
                let t_ref: f64 = 0.5 * bq.iter().zip(&qd).map(|(a, b)| a * b).sum::<f64>();
                close("kinetic_energy", &[kinetic_energy(&q, &qd)], &[t_ref]);
            }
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
