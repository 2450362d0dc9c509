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
