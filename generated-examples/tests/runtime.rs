//! Every generated module implements `dyngen_rt::Model` (`runtime = true`), and the trait
//! methods are the generated functions.

use dyngen_rt::Model;
use generated_examples as ge;

fn check<const N: usize>(m: &impl Model<N>, q: [f64; N], qd: [f64; N], qdd: [f64; N]) {
    let tau = m.inverse_dynamics(&q, &qd, &qdd);
    // τ = B q̈ + C q̇ + g + friction, each term from its own trait method.
    let (b, c, g, f) = (
        m.inertia(&q),
        m.coriolis(&q, &qd),
        m.gravity(&q),
        m.friction(&qd),
    );
    for i in 0..N {
        let mut x = g[i] + f[i];
        for j in 0..N {
            x += b[i][j] * qdd[j] + c[i][j] * qd[j];
        }
        assert!(
            (x - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()),
            "τ_{i}: {x} vs {}",
            tau[i]
        );
    }
    let back = m.forward_dynamics(&q, &qd, &tau);
    for i in 0..N {
        assert!(
            (back[i] - qdd[i]).abs() < 1e-8,
            "q̈_{i}: {} vs {}",
            back[i],
            qdd[i]
        );
    }
    let mut t = 0.0;
    for i in 0..N {
        for j in 0..N {
            t += 0.5 * qd[i] * b[i][j] * qd[j];
        }
    }
    let k = m.kinetic_energy(&q, &qd);
    assert!((t - k).abs() <= 1e-9 * (1.0 + k.abs()), "T: {t} vs {k}");
}

#[test]
fn numeric_robots_implement_the_runtime_model_on_robot() {
    check(
        &ge::puma560::Robot,
        [0.1, -0.4, 0.3, 0.7, -0.2, 0.5],
        [0.3, 0.1, -0.2, 0.4, 0.5, -0.6],
        [1.0, -0.5, 0.2, 0.3, -0.1, 0.4],
    );
    assert_eq!(
        ge::puma560::Robot.forward_kinematics(&[0.0; 6]),
        ge::puma560::forward_kinematics(&[0.0; 6])
    );
    assert_eq!(
        ge::panda::Robot.jacobian(&[0.2; 7]),
        ge::panda::jacobian(&[0.2; 7])
    );
    check(&ge::rx90::Robot, [0.2; 6], [0.1; 6], [-0.3; 6]);
}

#[test]
fn symbolic_robots_implement_the_runtime_model_on_params() {
    let p = ge::planar2::Params {
        a1: 1.0,
        a2: 0.8,
        l1: 0.5,
        l2: 0.4,
        m1: 2.0,
        m2: 1.5,
        I1: 0.1,
        I2: 0.08,
        g: 9.81,
    };
    check(&p, [0.3, -0.7], [0.4, 0.9], [-1.0, 0.5]);
    assert_eq!(
        p.potential_energy(&[0.3, 0.2]),
        ge::planar2::potential_energy(&p, &[0.3, 0.2])
    );
}

/// `WithFriction` replaces the model's friction in the derivatives too: ∂τ/∂q̇ of the PUMA 560
/// with its friction replaced by other viscous coefficients (and with none) against central
/// differences of the adapter's own `inverse_dynamics`, and ∂q̈/∂q̇ against those of its
/// `forward_dynamics`.
#[test]
fn with_friction_derivatives_are_the_adapters() {
    use dyngen_rt::adapters::WithFriction;
    let (q, qd, qdd) = (
        [0.3, -0.5, 0.4, 0.1, 0.6, -0.2],
        [0.7, -0.4, 0.9, -1.1, 0.5, 0.8],
        [0.2, 0.1, -0.3, 0.4, -0.5, 0.6],
    );
    let h = 1e-6;
    for m in [
        WithFriction::viscous(ge::puma560::Robot, [1.0, 2.0, 3.0, 0.5, 0.25, 0.125]),
        WithFriction::none(ge::puma560::Robot),
    ] {
        let (_, dqd) = m.inverse_dynamics_derivatives(&q, &qd, &qdd);
        let tau = m.inverse_dynamics(&q, &qd, &qdd);
        let (_, dfd, _) = m.forward_dynamics_derivatives(&q, &qd, &tau);
        for j in 0..6 {
            let (mut p, mut n) = (qd, qd);
            p[j] += h;
            n[j] -= h;
            let (tp, tn) = (
                m.inverse_dynamics(&q, &p, &qdd),
                m.inverse_dynamics(&q, &n, &qdd),
            );
            let (ap, an) = (
                m.forward_dynamics(&q, &p, &tau),
                m.forward_dynamics(&q, &n, &tau),
            );
            for i in 0..6 {
                let d = (tp[i] - tn[i]) / (2.0 * h);
                assert!(
                    (dqd[i][j] - d).abs() <= 1e-5 * (1.0 + d.abs()),
                    "∂τ{i}/∂q̇{j}: {} vs {d}",
                    dqd[i][j]
                );
                let d = (ap[i] - an[i]) / (2.0 * h);
                assert!(
                    (dfd[i][j] - d).abs() <= 1e-5 * (1.0 + d.abs()),
                    "∂q̈{i}/∂q̇{j}: {} vs {d}",
                    dfd[i][j]
                );
            }
        }
    }
}
