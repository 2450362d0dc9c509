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

// A free-flyer with `runtime = true` implements `dyngen_rt::FloatingBase` (issue 29).
dyngen_macros::dynamics!(
    "fixtures/hopper.urdf",
    floating = true,
    runtime = true,
    module = hopper_rt
);

/// Checks of any free-flyer through the trait alone: B v̇ + h = τ and FD inverts it, B B⁻¹ =
/// I, the linear rows of A_G are the total mass (B's first entry) times the CoM Jacobian, and
/// `difference` undoes `integrate`.
fn check_floating<const NQ: usize, const NV: usize>(
    m: &impl dyngen_rt::FloatingBase<NQ, NV>,
    q: &[f64; NQ],
    v: &[f64; NV],
    a: &[f64; NV],
) {
    let tau = m.inverse_dynamics(q, v, a);
    let (b, h) = (m.inertia(q), m.nonlinear_effects(q, v));
    let binv = m.inertia_inverse(q);
    for i in 0..NV {
        let x = h[i] + (0..NV).map(|j| b[i][j] * a[j]).sum::<f64>();
        assert!((x - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()), "τ_{i}");
        for j in 0..NV {
            let e = (0..NV).map(|k| b[i][k] * binv[k][j]).sum::<f64>();
            assert!(
                (e - f64::from(u8::from(i == j))).abs() < 1e-9,
                "B B⁻¹ [{i}][{j}] = {e}"
            );
        }
    }
    let back = m.forward_dynamics(q, v, &tau);
    assert!((0..NV).all(|i| (back[i] - a[i]).abs() < 1e-8), "FD(τ)");
    let (ag, jc) = (m.centroidal_momentum_matrix(q), m.com_jacobian(q));
    for r in 0..3 {
        for j in 0..NV {
            assert!(
                (ag[r][j] - b[0][0] * jc[r][j]).abs() < 1e-12,
                "A_G[{r}][{j}]"
            );
        }
    }
    let d = m.difference(q, &m.integrate(q, v, 0.01));
    assert!(
        (0..NV).all(|k| (d[k] - 0.01 * v[k]).abs() < 1e-12),
        "difference ∘ integrate"
    );
}

#[test]
fn a_free_flyer_implements_floating_base() {
    use dyngen_rt::FloatingBase;
    use hopper_rt::{NQ, NV};
    let q: [f64; NQ] = [
        0.1,
        -0.2,
        0.9,
        0.1,
        -0.2,
        0.3,
        0.9273618495495704,
        0.4,
        -0.7,
        0.2,
        0.5,
    ];
    let v: [f64; NV] = [0.5, -0.2, 0.3, 1.2, -0.8, 0.6, 2.0, -1.0, 1.5, -2.0];
    let a: [f64; NV] = [-0.3, 0.1, 0.7, -1.0, 0.4, 0.2, 0.5, 1.0, -0.5, 0.3];
    check_floating(&hopper_rt::Robot, &q, &v, &a);
    // The trait's methods are the module's functions.
    let r = hopper_rt::Robot;
    assert_eq!(
        r.inverse_dynamics(&q, &v, &a),
        hopper_rt::inverse_dynamics(&q, &v, &a)
    );
    assert_eq!(
        r.forward_dynamics_derivatives(&q, &v, &a),
        hopper_rt::forward_dynamics_derivatives(&q, &v, &a)
    );
    assert_eq!(
        r.centroidal_drift(&q, &v),
        hopper_rt::centroidal_drift(&q, &v)
    );
}
