//! The hybrid controller (hybrid-force-control.md §5.6–§5.11) and the constrained simulator.
//!
//! Stated tolerances (also in docs/runtime.md, "Hybrid position/force control"):
//! - decoupling on random data (n = 7, m = 6, k = 2): [s̈; λ] = u to 1e-9 (relative);
//! - planar arm on a wall, exact model, u_λ = λ_d, 1 kHz with the torque held over a step:
//!   after 1 s, |s − s_d| < 1e-5 m and |ṡ − ṡ_d| < 2e-5 m/s (what is left is the O(dt) effect
//!   of the zero-order hold, about 4 µm at 1 kHz); at every sample |λ − λ_d| < 1e-6 N (λ_d
//!   steps 10 → 20 N at 1 s); the contact drift max |φ| < 1e-9 m;
//! - the same with the controller's model 20 % off in link 2's mass and inertia and the
//!   integral force term K_i = 50/s: after 1.5 s, |λ − λ_d| < 0.05 N and |s − s_d| < 5 mm
//!   (without K_i the force error stays above 0.5 N);
//! - PUMA 560 (generated, viscous friction) sliding on a table at 0.1 m/s pressing 20 N:
//!   after 1 s, ‖s − s_d‖ < 1e-6 (m, rad) and ‖λ − λ_d‖ < 1e-6 (N, N·m); max |φ| < 1e-9.

use crate::common;

use common::{planar_ik, Planar2, Rng};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::hybrid::{
    ConstrainedSimulator, Gains, HybridController, HybridError, Reference, TaskGeometry,
    TaskSpaceDynamics, Wall,
};
use dyngen_rt::Model;
use nalgebra::{SMatrix, SVector};

#[test]
fn control_law_decouples_motion_and_force() {
    // Course §5.10 (closed-loop check of §7): for random B ≻ 0, J (6×7), n, J̇q̇, Ṫṡ and a random
    // geometry (k = 2), the torque of the control law gives back [s̈; λ] = u exactly.
    let mut rng = Rng(0x5eed);
    for _ in 0..20 {
        let a = SMatrix::<f64, 7, 7>::from_fn(|_, _| rng.uniform());
        let b = a * a.transpose() + SMatrix::identity() * 0.5;
        let j = SMatrix::<f64, 6, 7>::from_fn(|_, _| rng.uniform());
        let n = SVector::<f64, 7>::from_fn(|_, _| rng.uniform() * 10.0);
        let jdqd = SVector::<f64, 6>::from_fn(|_, _| rng.uniform());
        let tdsd = SVector::<f64, 6>::from_fn(|_, _| rng.uniform());
        let q = SMatrix::<f64, 6, 6>::from_fn(|_, _| rng.uniform()).qr().q();
        let t = q.fixed_columns::<2>(0) * SMatrix::<f64, 2, 2>::from_fn(|_, _| rng.uniform());
        let y = q.fixed_columns::<4>(2)
            * (SMatrix::<f64, 4, 4>::from_fn(|_, _| rng.uniform() * 0.3) + SMatrix::identity());
        let g = TaskGeometry::new(t.into_owned(), y.into_owned()).unwrap();
        let d = TaskSpaceDynamics::from_matrices(b, n, j, jdqd).unwrap();
        let u_s = SVector::<f64, 2>::from_fn(|_, _| rng.uniform());
        let u_l = SVector::<f64, 4>::from_fn(|_, _| rng.uniform() * 20.0);
        let tau0 = SVector::<f64, 7>::from_fn(|_, _| rng.uniform() * 5.0);
        let (tau, h_int) = d.torque(&g, &tdsd, &u_s, &u_l, &tau0);
        let (sdd, lambda) = d.contact_response(&g, &tdsd, &tau).unwrap();
        assert!(
            (sdd - u_s).norm() < 1e-9 * (1.0 + u_s.norm()),
            "{sdd} vs {u_s}"
        );
        assert!(
            (lambda - u_l).norm() < 1e-9 * (1.0 + u_l.norm()),
            "{lambda} vs {u_l}"
        );
        // §5.7: τ = Jᵀ h_int + τ₀ with J B⁻¹ τ₀ = 0, and decompose() splits it back.
        let (h2, t0) = d.decompose(&tau);
        assert!((h2 - h_int).norm() < 1e-9 * (1.0 + h_int.norm()));
        assert!((j * b.cholesky().unwrap().solve(&t0)).norm() < 1e-9 * (1.0 + tau.norm()));
        assert!((j.transpose() * h2 + t0 - tau).norm() < 1e-9 * (1.0 + tau.norm()));
        // The literal (misprinted) form of §5.8, inverse on û only, does not decouple.
        let m_inv = d.j_binv_jt().cholesky().unwrap();
        let u_hat = d.task_matrix(&g)
            * SVector::<f64, 6>::from_iterator(u_s.iter().chain(u_l.iter()).copied());
        let binv_jt = b.cholesky().unwrap().solve(&j.transpose());
        let h_bad = m_inv.solve(&u_hat) + binv_jt.transpose() * n - jdqd + tdsd;
        let (sdd_bad, _) = d
            .contact_response(&g, &tdsd, &(j.transpose() * h_bad))
            .unwrap();
        assert!((sdd_bad - u_s).norm() > 1e-6);
    }
}

struct Run {
    t: Vec<f64>,
    s_err: Vec<f64>,
    sd_err: Vec<f64>,
    l_err: Vec<f64>,
    violation: f64,
}

/// The wall scenario: x = 1.2 m, sliding up along y at 0.2 m/s from a 2 cm initial error,
/// pressing with 10 N, 20 N from t = 1 s.
fn wall_run(controller_model: &Planar2, ki: f64, duration: f64) -> Run {
    let plant = Planar2::nominal();
    let wall = Wall::new([1.2, 0.0], [0.0, 1.0], [1.0, 0.0]).unwrap();
    let q0 = planar_ik(&plant, 1.2, -0.3);
    let mut sim = ConstrainedSimulator::new(plant, wall, q0, [0.0; 2]).unwrap();
    sim.project().unwrap();
    let mut ctl = HybridController::new(wall, Gains::diagonal(400.0, 40.0, ki).unwrap());
    let dt = 1e-3;
    let steps = (duration / dt).round() as usize;
    let mut run = Run {
        t: vec![],
        s_err: vec![],
        sd_err: vec![],
        l_err: vec![],
        violation: 0.0,
    };
    let mut wrench = None;
    for i in 0..steps {
        let t = i as f64 * dt;
        let reference = Reference {
            s: SVector::<f64, 1>::new(-0.28 + 0.2 * t),
            s_dot: SVector::<f64, 1>::new(0.2),
            s_ddot: SVector::<f64, 1>::zeros(),
            lambda: SVector::<f64, 1>::new(if t < 1.0 { 10.0 } else { 20.0 }),
        };
        let out = ctl
            .torque(
                controller_model,
                sim.q(),
                sim.qd(),
                &reference,
                wrench.as_ref(),
                dt,
            )
            .unwrap();
        let c = sim.step(&out.tau, dt).unwrap();
        wrench = Some(c.wrench);
        run.t.push(t);
        run.s_err.push(c.s[0] - reference.s[0]);
        run.sd_err.push(c.s_dot[0] - reference.s_dot[0]);
        run.l_err.push(c.lambda[0] - reference.lambda[0]);
        run.violation = run.violation.max(c.violation.norm());
    }
    run
}

fn max_after(t: &[f64], x: &[f64], t0: f64) -> f64 {
    t.iter()
        .zip(x)
        .filter(|(t, _)| **t >= t0)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max)
}

#[test]
fn planar_arm_slides_along_a_wall_and_presses() {
    let run = wall_run(&Planar2::nominal(), 0.0, 2.0);
    let s = max_after(&run.t, &run.s_err, 1.0);
    let sd = max_after(&run.t, &run.sd_err, 1.0);
    let l = max_after(&run.t, &run.l_err, 0.0);
    eprintln!(
        "exact model: |s−s_d| {s:e} m, |ṡ−ṡ_d| {sd:e} m/s after 1 s; |λ−λ_d| {l:e} N; max |φ| {:e}",
        run.violation
    );
    assert!(run.s_err[0].abs() > 0.019, "starts 2 cm off");
    assert!(s < 1e-5, "{s}");
    assert!(sd < 2e-5, "{sd}");
    assert!(l < 1e-6, "{l}");
    assert!(run.violation < 1e-9);
}

#[test]
fn integral_force_term_rejects_model_error() {
    let mut wrong = Planar2::nominal();
    wrong.m2 *= 1.2;
    wrong.i2 *= 1.2;
    let without = wall_run(&wrong, 0.0, 2.0);
    let with = wall_run(&wrong, 50.0, 2.0);
    let l0 = max_after(&without.t, &without.l_err, 1.5);
    let l = max_after(&with.t, &with.l_err, 1.5);
    let s = max_after(&with.t, &with.s_err, 1.5);
    eprintln!(
        "20 % model error: |λ−λ_d| after 1.5 s {l0:e} N without K_i, {l:e} N with; |s−s_d| {s:e} m"
    );
    assert!(
        l0 > 0.5,
        "the model error shows in the force without integral action: {l0}"
    );
    assert!(l < 0.05, "{l}");
    assert!(s < 5e-3, "{s}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let plant = Planar2::nominal();
    let wall = Wall::new([1.2, 0.0], [0.0, 1.0], [1.0, 0.0]).unwrap();
    let q0 = planar_ik(&plant, 1.2, 0.0);
    let mut ctl = HybridController::new(wall, Gains::diagonal(1.0, 1.0, 0.0).unwrap());
    let r = Reference {
        s: SVector::<f64, 1>::zeros(),
        s_dot: SVector::<f64, 1>::zeros(),
        s_ddot: SVector::<f64, 1>::zeros(),
        lambda: SVector::<f64, 1>::new(1.0),
    };
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            ctl.torque(&plant, &q0, &[0.0; 2], &r, None, dt),
            Err(HybridError::InvalidTimeStep { .. })
        ));
    }
    assert_eq!(
        ctl.torque(&plant, &[f64::NAN, 0.0], &[0.0; 2], &r, None, 1e-3)
            .unwrap_err(),
        HybridError::NonFinite { what: "q" }
    );
    assert_eq!(
        ctl.torque(&plant, &q0, &[0.0, f64::INFINITY], &r, None, 1e-3)
            .unwrap_err(),
        HybridError::NonFinite { what: "qd" }
    );
    let bad_h = SVector::<f64, 2>::new(f64::NAN, 0.0);
    assert!(matches!(
        ctl.torque(&plant, &q0, &[0.0; 2], &r, Some(&bad_h), 1e-3),
        Err(HybridError::NonFinite { .. })
    ));
    assert_eq!(ctl.integral()[0], 0.0, "nothing updated on error");
    // Singular J: stretched arm (q2 = 0) and folded arm (q2 = π).
    for q in [[0.3, 0.0], [0.3, core::f64::consts::PI]] {
        assert!(matches!(
            ctl.torque(&plant, &q, &[0.0; 2], &r, None, 1e-3),
            Err(HybridError::SingularJacobian { .. })
        ));
    }
    // Singular B: a massless arm.
    let mut massless = plant;
    (massless.m1, massless.m2, massless.i1, massless.i2) = (0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        ctl.torque(&massless, &q0, &[0.0; 2], &r, None, 1e-3),
        Err(HybridError::SingularInertia { .. })
    ));
    assert!(Gains::<1, 1>::diagonal(-1.0, 0.0, 0.0).is_err());
    assert!(Gains::<1, 1>::diagonal(f64::NAN, 0.0, 0.0).is_err());

    // Simulator.
    assert!(ConstrainedSimulator::new(plant, wall, [f64::NAN, 0.0], [0.0; 2]).is_err());
    let mut sim = ConstrainedSimulator::new(plant, wall, q0, [0.0; 2]).unwrap();
    for dt in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            sim.step(&[0.0; 2], dt),
            Err(HybridError::InvalidTimeStep { .. })
        ));
    }
    assert_eq!(
        sim.step(&[f64::NAN, 0.0], 1e-3).unwrap_err(),
        HybridError::NonFinite { what: "tau" }
    );
    assert_eq!(sim.q(), &q0, "state unchanged on error");
    assert!(sim.clone().with_baumgarte(-1.0, 1.0).is_err());
    let mut stretched = ConstrainedSimulator::new(plant, wall, [0.0, 0.0], [0.0; 2]).unwrap();
    assert!(matches!(
        stretched.step(&[0.0; 2], 1e-3),
        Err(HybridError::SingularJacobian { .. })
    ));
    // A wall out of reach: the projection cannot converge.
    let far = Wall::new([5.0, 0.0], [0.0, 1.0], [1.0, 0.0]).unwrap();
    let mut out_of_reach = ConstrainedSimulator::new(plant, far, q0, [0.0; 2]).unwrap();
    let e = out_of_reach.project().unwrap_err();
    assert!(
        matches!(
            e,
            HybridError::NoConvergence { .. } | HybridError::SingularConstraint { .. }
        ),
        "{e}"
    );
    assert_eq!(out_of_reach.q(), &q0);
    // An absurd torque blows the state up: caught as non-finite, never returned as NaN.
    let mut sim = ConstrainedSimulator::new(plant, wall, q0, [0.0; 2]).unwrap();
    let mut last = Ok(());
    for _ in 0..100 {
        match sim.step(&[1e300, -1e300], 1e-3) {
            Ok(c) => assert!(c.lambda.iter().all(|x| x.is_finite())),
            Err(e) => {
                last = Err(e);
                break;
            }
        }
    }
    assert!(last.is_err(), "an infinite blow-up must be reported");
    assert!(sim.q().iter().all(|x| x.is_finite()));
}

dyngen_macros::dynamics!("../robots/planar2.yaml", runtime = true);
dyngen_macros::dynamics!("../robots/puma560.yaml", runtime = true);

#[test]
fn generated_planar2_agrees_with_the_hand_written_model() {
    // The controller and simulator only see `Model`; the generated impl (runtime = true) and
    // the hand-written closed forms of the tests must be the same model.
    let hand = Planar2::nominal();
    let gen = planar2::Params {
        a1: hand.a1,
        a2: hand.a2,
        l1: hand.l1,
        l2: hand.l2,
        m1: hand.m1,
        m2: hand.m2,
        I1: hand.i1,
        I2: hand.i2,
        g: hand.g,
    };
    let mut rng = Rng(7);
    for _ in 0..50 {
        let q = [rng.uniform() * 3.0, rng.uniform() * 3.0];
        let qd = [rng.uniform() * 2.0, rng.uniform() * 2.0];
        let qdd = [rng.uniform(), rng.uniform()];
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(close(
            &gen.inverse_dynamics(&q, &qd, &qdd),
            &hand.inverse_dynamics(&q, &qd, &qdd)
        ));
        assert!(close(
            gen.inertia(&q).as_flattened(),
            hand.inertia(&q).as_flattened()
        ));
        assert!(close(
            gen.jacobian(&q).as_flattened(),
            hand.jacobian(&q).as_flattened()
        ));
        assert!(close(
            &gen.jacobian_dot_qdot(&q, &qd),
            &hand.jacobian_dot_qdot(&q, &qd)
        ));
        assert!(close(
            gen.forward_kinematics(&q).as_flattened(),
            hand.forward_kinematics(&q).as_flattened()
        ));
    }
}

/// The model with its Coulomb friction removed and its viscous friction kept (F_v read off as
/// f(2·1) − f(1) for f(q̇) = F_v q̇ + F_s sgn(q̇)).
fn viscous_only<Md: Model<6>>(m: Md) -> WithFriction<Md, 6> {
    let (f1, f2) = (m.friction(&[1.0; 6]), m.friction(&[2.0; 6]));
    WithFriction::viscous(m, core::array::from_fn(|i| f2[i] - f1[i]))
}

#[test]
fn puma560_slides_on_a_plane_and_presses() {
    use dyngen_rt::hybrid::Plane;
    // Coulomb friction is left out: joints 1, 4 and 6 hardly move while the tool slides along
    // x, their q̇ chatters about 0, and sgn(q̇) evaluated by the controller at the sample and
    // by the simulator inside the RK4 stages disagree (with it the error grows to ~2 mm in
    // 1.5 s; see the example).
    let robot = viscous_only(puma560::Robot);
    let q0 = [
        0.0,
        core::f64::consts::FRAC_PI_4,
        core::f64::consts::PI,
        0.0,
        core::f64::consts::FRAC_PI_4,
        0.0,
    ];
    let pose = robot.forward_kinematics(&q0);
    let r0: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|j| pose[i][j]));
    let p0 = [pose[0][3], pose[1][3], pose[2][3]];
    // A table under the tool: normal −z (the arm presses down), sliding along +x.
    let plane = Plane::new(p0, [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], &r0).unwrap();
    let mut sim = ConstrainedSimulator::new(robot, plane, q0, [0.0; 6]).unwrap();
    sim.project().unwrap();
    let mut ctl = HybridController::new(plane, Gains::diagonal(400.0, 40.0, 0.0).unwrap());
    let dt = 1e-3;
    let (mut s_max, mut l_max, mut phi_max) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut wrench = None;
    for i in 0..1500 {
        let t = i as f64 * dt;
        let reference = Reference {
            s: SVector::<f64, 3>::new(0.1 * t, 0.0, 0.0),
            s_dot: SVector::<f64, 3>::new(0.1, 0.0, 0.0),
            s_ddot: SVector::<f64, 3>::zeros(),
            lambda: SVector::<f64, 3>::new(20.0, 0.0, 0.0),
        };
        let out = ctl
            .torque(&robot, sim.q(), sim.qd(), &reference, wrench.as_ref(), dt)
            .unwrap();
        let c = sim.step(&out.tau, dt).unwrap();
        wrench = Some(c.wrench);
        phi_max = phi_max.max(c.violation.norm());
        if t >= 1.0 {
            s_max = s_max.max((c.s - reference.s).norm());
            l_max = l_max.max((c.lambda - reference.lambda).norm());
        }
    }
    eprintln!(
        "puma: |s−s_d| {s_max:e}, |λ−λ_d| {l_max:e}, max |φ| {phi_max:e}, q {:?}",
        sim.q()
    );
    assert!(s_max < 1e-6, "{s_max}");
    assert!(l_max < 1e-6, "{l_max}");
    assert!(phi_max < 1e-9, "{phi_max}");
}
