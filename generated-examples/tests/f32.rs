//! `dynamics!(…, scalar = f32)` compiles under no_std (it is expanded in this `#![no_std]`
//! crate as `puma560_f32`) and agrees with the f64 module to single precision.

use generated_examples::{puma560 as d, puma560_f32 as s};
use rand::{Rng, SeedableRng};

/// Relative agreement asked of f32 against f64 (scaled by the largest entry).
const TOL: f64 = 1e-4;

#[track_caller]
fn close(what: &str, got: &[f32], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        let e = (f64::from(*a) - b).abs() / scale;
        assert!(e < TOL, "{what}[{i}] = {a} (f32), {b} (f64): {e:e}");
    }
}

fn flat<T: Copy, const R: usize, const C: usize>(m: &[[T; C]; R]) -> Vec<T> {
    m.iter().flatten().copied().collect()
}

#[test]
fn f32_module_agrees_with_f64() {
    const N: usize = d::N;
    assert_eq!((s::N, s::P, s::PB), (d::N, d::P, d::PB));
    let narrow = |x: &[f64; N]| -> [f32; N] { core::array::from_fn(|i| x[i] as f32) };
    close("PI", &s::PI, &d::PI);
    close("PIB", &s::PIB, &d::PIB);
    let mut rng = rand::rngs::StdRng::seed_from_u64(32);
    for _ in 0..1000 {
        let mut v = |r: f64| -> [f64; N] {
            // Values exactly representable in f32, so both modules see the same state.
            core::array::from_fn(|_| f64::from(rng.gen_range(-r..r) as f32))
        };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let (qs, qds, qdds) = (narrow(&q), narrow(&qd), narrow(&qdd));
        let tau = d::inverse_dynamics(&q, &qd, &qdd);
        close(
            "inverse_dynamics",
            &s::inverse_dynamics(&qs, &qds, &qdds),
            &tau,
        );
        let t = s::Trig::new(&qs);
        close(
            "inverse_dynamics_with",
            &s::inverse_dynamics_with(&t, &qds, &qdds),
            &tau,
        );
        close("inertia", &flat(&s::inertia(&qs)), &flat(&d::inertia(&q)));
        close(
            "inertia_with",
            &flat(&s::inertia_with(&t)),
            &flat(&d::inertia(&q)),
        );
        close(
            "coriolis",
            &flat(&s::coriolis(&qs, &qds)),
            &flat(&d::coriolis(&q, &qd)),
        );
        close("gravity", &s::gravity(&qs), &d::gravity(&q));
        close("friction", &s::friction(&qds), &d::friction(&qd));
        let taus = narrow(&tau);
        let tau_exact: [f64; N] = core::array::from_fn(|i| f64::from(taus[i]));
        close(
            "forward_dynamics",
            &s::forward_dynamics(&qs, &qds, &taus),
            &d::forward_dynamics(&q, &qd, &tau_exact),
        );
        close(
            "regressor",
            &flat(&s::regressor(&qs, &qds, &qdds)),
            &flat(&d::regressor(&q, &qd, &qdd)),
        );
        close(
            "base_regressor",
            &flat(&s::base_regressor(&qs, &qds, &qdds)),
            &flat(&d::base_regressor(&q, &qd, &qdd)),
        );
        close(
            "forward_kinematics",
            &flat(&s::forward_kinematics(&qs)),
            &flat(&d::forward_kinematics(&q)),
        );
        close(
            "jacobian",
            &flat(&s::jacobian(&qs)),
            &flat(&d::jacobian(&q)),
        );
        close(
            "jacobian_dot_qdot",
            &s::jacobian_dot_qdot(&qs, &qds),
            &d::jacobian_dot_qdot(&q, &qd),
        );
        close(
            "kinetic_energy",
            &[s::kinetic_energy(&qs, &qds)],
            &[d::kinetic_energy(&q, &qd)],
        );
        close(
            "potential_energy",
            &[s::potential_energy(&qs)],
            &[d::potential_energy(&q)],
        );
    }
}
