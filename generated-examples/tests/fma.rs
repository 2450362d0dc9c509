//! `dynamics!(…, fma = true)` computes what the plain module computes: every function of the
//! PUMA 560 with its products fused into multiply-adds agrees with `generated_examples::puma560`
//! to 1e-12 (fused where this build's target has FMA, `a * b + c` where it has not: either way
//! each `fma(x, y, c)` must stand for the sum it replaced, signs included).

use generated_examples::puma560 as plain;
use rand::{Rng, SeedableRng};

dyngen_macros::dynamics!("../robots/puma560.yaml", module = fused, fma = true);

#[track_caller]
fn close(what: &str, got: &[f64], want: &[f64]) {
    let scale = want.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!((a - b).abs() <= 1e-12 * scale, "{what}[{i}]: {a} vs {b}");
    }
}

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

#[test]
fn fused_module_agrees_with_the_plain_one() {
    const N: usize = plain::N;
    let mut rng = rand::rngs::StdRng::seed_from_u64(47);
    for _ in 0..200 {
        let mut v = |r: f64| -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-r..r)) };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let tau = plain::inverse_dynamics(&q, &qd, &qdd);
        close("τ", &fused::inverse_dynamics(&q, &qd, &qdd), &tau);
        close("B", &flat(&fused::inertia(&q)), &flat(&plain::inertia(&q)));
        close(
            "C",
            &flat(&fused::coriolis(&q, &qd)),
            &flat(&plain::coriolis(&q, &qd)),
        );
        close("g", &fused::gravity(&q), &plain::gravity(&q));
        close(
            "q̈",
            &fused::forward_dynamics(&q, &qd, &tau),
            &plain::forward_dynamics(&q, &qd, &tau),
        );
        close(
            "Y",
            &flat(&fused::regressor(&q, &qd, &qdd)),
            &flat(&plain::regressor(&q, &qd, &qdd)),
        );
        close(
            "pose",
            &flat(&fused::forward_kinematics(&q)),
            &flat(&plain::forward_kinematics(&q)),
        );
        close(
            "J",
            &flat(&fused::jacobian(&q)),
            &flat(&plain::jacobian(&q)),
        );
        close(
            "J̇q̇",
            &fused::jacobian_dot_qdot(&q, &qd),
            &plain::jacobian_dot_qdot(&q, &qd),
        );
        let (a, b) = (
            fused::inverse_dynamics_derivatives(&q, &qd, &qdd),
            plain::inverse_dynamics_derivatives(&q, &qd, &qdd),
        );
        close("∂τ/∂q", &flat(&a.0), &flat(&b.0));
        close("∂τ/∂q̇", &flat(&a.1), &flat(&b.1));
        let (a, b) = (
            fused::forward_dynamics_derivatives(&q, &qd, &tau),
            plain::forward_dynamics_derivatives(&q, &qd, &tau),
        );
        close("∂q̈/∂q", &flat(&a.0), &flat(&b.0));
        close("∂q̈/∂q̇", &flat(&a.1), &flat(&b.1));
        close("B⁻¹", &flat(&a.2), &flat(&b.2));
        close(
            "∂g/∂q",
            &flat(&fused::gravity_jacobian(&q)),
            &flat(&plain::gravity_jacobian(&q)),
        );
    }
}

// A free-flyer fused (issue 29), against the plain one of tests/generic.rs.
dyngen_macros::dynamics!(
    "fixtures/hopper.urdf",
    floating = true,
    frames = "l_foot, r_foot",
    contacts = "l_foot",
    fma = true,
    module = hopper_fused
);

#[test]
fn a_fused_free_flyer_agrees_with_the_plain_one() {
    use crate::generic::hopper as plain;
    use hopper_fused as fused;
    let mut rng = rand::rngs::StdRng::seed_from_u64(48);
    for _ in 0..100 {
        let (q, qd, qdd, tau) = crate::generic::hopper_state(&mut rng);
        close(
            "τ",
            &fused::inverse_dynamics(&q, &qd, &qdd),
            &plain::inverse_dynamics(&q, &qd, &qdd),
        );
        close("B", &flat(&fused::inertia(&q)), &flat(&plain::inertia(&q)));
        close(
            "h",
            &fused::nonlinear_effects(&q, &qd),
            &plain::nonlinear_effects(&q, &qd),
        );
        close(
            "v̇",
            &fused::forward_dynamics(&q, &qd, &tau),
            &plain::forward_dynamics(&q, &qd, &tau),
        );
        let (a, b) = (
            fused::inverse_dynamics_derivatives(&q, &qd, &qdd),
            plain::inverse_dynamics_derivatives(&q, &qd, &qdd),
        );
        close("∂τ/∂q", &flat(&a.0), &flat(&b.0));
        close("∂τ/∂v", &flat(&a.1), &flat(&b.1));
        let (a, b) = (
            fused::forward_dynamics_derivatives(&q, &qd, &tau),
            plain::forward_dynamics_derivatives(&q, &qd, &tau),
        );
        close("∂v̇/∂q", &flat(&a.0), &flat(&b.0));
        close("∂v̇/∂v", &flat(&a.1), &flat(&b.1));
        let j = |m: [[[f64; plain::NV]; 6]; plain::NF]| -> Vec<f64> {
            m.iter().flat_map(flat).collect()
        };
        close(
            "J",
            &j(fused::frame_jacobians(&q)),
            &j(plain::frame_jacobians(&q)),
        );
        close(
            "A_G",
            &flat(&fused::centroidal_momentum_matrix(&q)),
            &flat(&plain::centroidal_momentum_matrix(&q)),
        );
        let (a, b) = (
            fused::contact_dynamics(&q, &qd, &tau),
            plain::contact_dynamics(&q, &qd, &tau),
        );
        close("contact v̇", &a.0, &b.0);
        close("contact λ", &flat(&a.1), &flat(&b.1));
    }
}
