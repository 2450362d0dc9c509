//! `scalar = generic`: one module, generic over `T: dyngen_rt::Real`, run on three number
//! types.
//!
//! - On `f64`, from the same trig table, it gives the same bits as the `f64` module generated
//!   with `math = libm` (the same operations in the same order), and the tables are within
//!   1 ulp (both call libm's sincos here; an f64 module on std computes its angles together,
//!   `sin_cos_all`, within 1 ulp of std).
//! - On a forward-mode dual number it reproduces the generated derivative functions
//!   (`inverse_dynamics_derivatives`, `forward_dynamics_derivatives`, `gravity_jacobian`),
//!   which are built by an independent route (forward mode on the expression graph, and
//!   −B⁻¹∂τ/∂x from one LDLᵀ).
//! - On `wide::f64x4` every lane is the scalar call on that lane's state.

use core::ops::{Add, Div, Mul, Neg, Sub};
use dyngen_rt::Real;
use generated_examples::{planar2, planar2_generic, puma560, puma560_generic as gen};
use rand::{Rng, SeedableRng};

const N: usize = puma560::N;

/// The same bits: `{:?}` of an f64 is its shortest round-trip form, so equal strings mean
/// equal values, −0 and +0 told apart.
#[track_caller]
fn same<A: core::fmt::Debug>(what: &str, got: A, want: A) {
    assert_eq!(format!("{got:?}"), format!("{want:?}"), "{what}");
}

fn state(rng: &mut impl Rng, r: f64) -> [f64; N] {
    core::array::from_fn(|_| rng.gen_range(-r..r))
}

#[test]
fn generic_module_on_f64_is_the_libm_module_bit_for_bit_from_one_table() {
    same("PI", gen::PI, puma560::PI);
    same("PIB", gen::PIB, puma560::PIB);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for _ in 0..300 {
        let (q, qd, qdd, tau) = (
            state(&mut rng, 3.0),
            state(&mut rng, 2.0),
            state(&mut rng, 2.0),
            state(&mut rng, 20.0),
        );
        let (t, tn) = (puma560::Trig::new(&q), gen::Trig::new(&q));
        for i in 0..N {
            for (a, b) in [(tn.c[i], t.c[i]), (tn.s[i], t.s[i])] {
                assert!(a.to_bits().abs_diff(b.to_bits()) <= 1, "Trig: {a} vs {b}");
            }
        }
        let tg = gen::Trig {
            q: t.q,
            c: t.c,
            s: t.s,
        };
        same(
            "inverse_dynamics",
            gen::inverse_dynamics_with(&tg, &qd, &qdd),
            puma560::inverse_dynamics_with(&t, &qd, &qdd),
        );
        same("inertia", gen::inertia_with(&tg), puma560::inertia_with(&t));
        same(
            "coriolis",
            gen::coriolis_with(&tg, &qd),
            puma560::coriolis_with(&t, &qd),
        );
        same("gravity", gen::gravity_with(&tg), puma560::gravity_with(&t));
        same("friction", gen::friction(&qd), puma560::friction(&qd));
        same(
            "forward_dynamics",
            gen::forward_dynamics_with(&tg, &qd, &tau),
            puma560::forward_dynamics_with(&t, &qd, &tau),
        );
        same(
            "regressor",
            gen::regressor_with(&tg, &qd, &qdd),
            puma560::regressor_with(&t, &qd, &qdd),
        );
        same(
            "base_regressor",
            gen::base_regressor_with(&tg, &qd, &qdd),
            puma560::base_regressor_with(&t, &qd, &qdd),
        );
        same(
            "forward_kinematics",
            gen::forward_kinematics_with(&tg),
            puma560::forward_kinematics_with(&t),
        );
        same(
            "jacobian",
            gen::jacobian_with(&tg),
            puma560::jacobian_with(&t),
        );
        same(
            "jacobian_dot_qdot",
            gen::jacobian_dot_qdot_with(&tg, &qd),
            puma560::jacobian_dot_qdot_with(&t, &qd),
        );
        same(
            "energies",
            (
                gen::kinetic_energy_with(&tg, &qd),
                gen::potential_energy_with(&tg),
            ),
            (
                puma560::kinetic_energy_with(&t, &qd),
                puma560::potential_energy_with(&t),
            ),
        );
        same(
            "inverse_dynamics_derivatives",
            gen::inverse_dynamics_derivatives_with(&tg, &qd, &qdd),
            puma560::inverse_dynamics_derivatives_with(&t, &qd, &qdd),
        );
        same(
            "inertia_inverse",
            gen::inertia_inverse_with(&tg),
            puma560::inertia_inverse_with(&t),
        );
        same(
            "forward_dynamics_derivatives",
            gen::forward_dynamics_derivatives_with(&tg, &qd, &tau),
            puma560::forward_dynamics_derivatives_with(&t, &qd, &tau),
        );
        same(
            "gravity_jacobian",
            gen::gravity_jacobian_with(&tg),
            puma560::gravity_jacobian_with(&t),
        );
        let pi: [f64; puma560::P] = core::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        same(
            "base_parameters",
            gen::base_parameters(&pi),
            puma560::base_parameters(&pi),
        );
    }
}

/// A symbolic description: `Params<T>`, and its run-time parameters as `T` too.
#[test]
fn generic_params_on_f64_are_the_libm_module_bit_for_bit_from_one_table() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(8);
    for _ in 0..300 {
        let mut x = |lo: f64, hi: f64| rng.gen_range(lo..hi);
        let p = planar2::Params {
            a1: x(0.2, 1.0),
            a2: x(0.2, 1.0),
            l1: x(0.1, 0.5),
            l2: x(0.1, 0.5),
            m1: x(0.5, 5.0),
            m2: x(0.5, 5.0),
            I1: x(0.01, 0.5),
            I2: x(0.01, 0.5),
            g: 9.81,
        };
        let pg = planar2_generic::Params {
            a1: p.a1,
            a2: p.a2,
            l1: p.l1,
            l2: p.l2,
            m1: p.m1,
            m2: p.m2,
            I1: p.I1,
            I2: p.I2,
            g: p.g,
        };
        let (q, qd, qdd) = (
            [x(-3.0, 3.0), x(-3.0, 3.0)],
            [x(-2.0, 2.0), x(-2.0, 2.0)],
            [x(-2.0, 2.0), x(-2.0, 2.0)],
        );
        let t = planar2::Trig::new(&q);
        let tg = planar2_generic::Trig {
            q: t.q,
            c: t.c,
            s: t.s,
        };
        same(
            "inverse_dynamics",
            planar2_generic::inverse_dynamics_with(&pg, &tg, &qd, &qdd),
            planar2::inverse_dynamics_with(&p, &t, &qd, &qdd),
        );
        same(
            "inverse_dynamics_derivatives",
            planar2_generic::inverse_dynamics_derivatives_with(&pg, &tg, &qd, &qdd),
            planar2::inverse_dynamics_derivatives_with(&p, &t, &qd, &qdd),
        );
        same(
            "standard_parameters",
            planar2_generic::standard_parameters(&pg),
            planar2::standard_parameters(&p),
        );
        same(
            "base_parameter_values",
            planar2_generic::base_parameter_values(&pg),
            planar2::base_parameter_values(&p),
        );
    }
}

/// A forward-mode dual number with `K` partial derivatives: x = v + Σ d_k ε_k, ε_j ε_k = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dual<const K: usize> {
    v: f64,
    d: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// The `k`-th independent variable at `v`.
    fn var(v: f64, k: usize) -> Dual<K> {
        let mut d = [0.0; K];
        d[k] = 1.0;
        Dual { v, d }
    }
    fn scaled(self, a: f64, b: Dual<K>, c: f64) -> Dual<K> {
        // a·self.d + c·b.d
        Dual {
            v: 0.0,
            d: core::array::from_fn(|k| a * self.d[k] + c * b.d[k]),
        }
    }
}

impl<const K: usize> Add for Dual<K> {
    type Output = Dual<K>;
    fn add(self, o: Dual<K>) -> Dual<K> {
        Dual {
            v: self.v + o.v,
            ..self.scaled(1.0, o, 1.0)
        }
    }
}
impl<const K: usize> Sub for Dual<K> {
    type Output = Dual<K>;
    fn sub(self, o: Dual<K>) -> Dual<K> {
        Dual {
            v: self.v - o.v,
            ..self.scaled(1.0, o, -1.0)
        }
    }
}
impl<const K: usize> Mul for Dual<K> {
    type Output = Dual<K>;
    fn mul(self, o: Dual<K>) -> Dual<K> {
        Dual {
            v: self.v * o.v,
            ..self.scaled(o.v, o, self.v)
        }
    }
}
impl<const K: usize> Div for Dual<K> {
    type Output = Dual<K>;
    fn div(self, o: Dual<K>) -> Dual<K> {
        let r = 1.0 / o.v;
        Dual {
            v: self.v * r,
            ..self.scaled(r, o, -self.v * r * r)
        }
    }
}
impl<const K: usize> Neg for Dual<K> {
    type Output = Dual<K>;
    fn neg(self) -> Dual<K> {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const K: usize> Real for Dual<K> {
    fn from_f64(x: f64) -> Dual<K> {
        Dual { v: x, d: [0.0; K] }
    }
    fn sin_cos(self) -> (Dual<K>, Dual<K>) {
        let (s, c) = libm::sincos(self.v);
        (
            Dual {
                v: s,
                d: self.d.map(|x| c * x),
            },
            Dual {
                v: c,
                d: self.d.map(|x| -s * x),
            },
        )
    }
    fn sqrt(self) -> Dual<K> {
        let r = libm::sqrt(self.v);
        Dual {
            v: r,
            d: self.d.map(|x| x / (2.0 * r)),
        }
    }
    fn sgn(self) -> Dual<K> {
        Dual::from_f64(self.v.sgn())
    }
}

/// `got` against `want` entry by entry, relative to the largest entry of `want`.
#[track_caller]
fn close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(1.0f64, |a, b| a.max(b.abs()));
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            (a - b).abs() <= tol * scale,
            "{what}[{k}]: dual numbers {a}, generated {b} (scale {scale})"
        );
    }
}

/// Column `k` of `d[i][k]`, i.e. ∂out/∂x_k, as a flat vector over i (row-major).
fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// ∂out_i/∂x_k from the dual parts of `out`, for k in `ks`, as `d[i][j]` row-major.
fn jacobian<const K: usize>(out: &[Dual<K>], ks: core::ops::Range<usize>) -> Vec<f64> {
    out.iter()
        .flat_map(|o| ks.clone().map(move |k| o.d[k]))
        .collect()
}

#[test]
fn dual_numbers_reproduce_the_generated_derivatives() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(9);
    for _ in 0..1000 {
        let (q, qd, qdd, tau) = (
            state(&mut rng, 3.0),
            state(&mut rng, 2.0),
            state(&mut rng, 2.0),
            state(&mut rng, 20.0),
        );
        // Seeds 0..6: q, 6..12: q̇, 12..18: τ; q̈ constant.
        let dq: [Dual<18>; N] = core::array::from_fn(|i| Dual::var(q[i], i));
        let dqd: [Dual<18>; N] = core::array::from_fn(|i| Dual::var(qd[i], N + i));
        let dtau: [Dual<18>; N] = core::array::from_fn(|i| Dual::var(tau[i], 2 * N + i));
        let dqdd: [Dual<18>; N] = qdd.map(Dual::from_f64);

        let t = gen::inverse_dynamics(&dq, &dqd, &dqdd);
        let (dtau_dq, dtau_dqd) = puma560::inverse_dynamics_derivatives(&q, &qd, &qdd);
        close(
            "τ",
            &t.map(|x| x.v),
            &puma560::inverse_dynamics(&q, &qd, &qdd),
            1e-14,
        );
        close("∂τ/∂q", &jacobian(&t, 0..N), &flat(&dtau_dq), 1e-12);
        close("∂τ/∂q̇", &jacobian(&t, N..2 * N), &flat(&dtau_dqd), 1e-12);
        // ∂τ/∂q̈ = B, through the generic inertia (no seed on q̈ needed).
        assert!(jacobian(&t, 2 * N..3 * N).iter().all(|&x| x == 0.0));

        let a = gen::forward_dynamics(&dq, &dqd, &dtau);
        let (da_dq, da_dqd, da_dtau) = puma560::forward_dynamics_derivatives(&q, &qd, &tau);
        close(
            "q̈",
            &a.map(|x| x.v),
            &puma560::forward_dynamics(&q, &qd, &tau),
            1e-13,
        );
        close("∂q̈/∂q", &jacobian(&a, 0..N), &flat(&da_dq), 1e-11);
        close("∂q̈/∂q̇", &jacobian(&a, N..2 * N), &flat(&da_dqd), 1e-11);
        close("∂q̈/∂τ", &jacobian(&a, 2 * N..3 * N), &flat(&da_dtau), 1e-11);

        let g = gen::gravity(&dq);
        close(
            "∂g/∂q",
            &jacobian(&g, 0..N),
            &flat(&puma560::gravity_jacobian(&q)),
            1e-12,
        );
    }
}

#[test]
fn simd_lanes_are_scalar_calls() {
    use wide::f64x4;
    let mut rng = rand::rngs::StdRng::seed_from_u64(10);
    for _ in 0..250 {
        let lanes: [[[f64; N]; 3]; 4] = core::array::from_fn(|_| {
            [
                state(&mut rng, 3.0),
                state(&mut rng, 2.0),
                state(&mut rng, 2.0),
            ]
        });
        let pack = |j: usize| -> [f64x4; N] {
            core::array::from_fn(|i| {
                f64x4::from(core::array::from_fn::<f64, 4, _>(|l| lanes[l][j][i]))
            })
        };
        let (q, qd, qdd) = (pack(0), pack(1), pack(2));
        let tau = gen::inverse_dynamics(&q, &qd, &qdd);
        let b = gen::inertia(&q);
        let (dq, _) = gen::inverse_dynamics_derivatives(&q, &qd, &qdd);
        for (l, [ql, qdl, qddl]) in lanes.iter().enumerate() {
            let lane = |x: &f64x4| x.to_array()[l];
            close(
                "τ lane",
                &tau.map(|x| lane(&x)),
                &puma560::inverse_dynamics(ql, qdl, qddl),
                1e-13,
            );
            close(
                "B lane",
                &flat(&b.map(|r| r.map(|x| lane(&x)))),
                &flat(&puma560::inertia(ql)),
                1e-13,
            );
            close(
                "∂τ/∂q lane",
                &flat(&dq.map(|r| r.map(|x| lane(&x)))),
                &flat(&puma560::inverse_dynamics_derivatives(ql, qdl, qddl).0),
                1e-13,
            );
        }
    }
}

// A free-flyer (issue 29) generic over its number type, with a frame and a contact, beside
// the same module in f64 with `math = libm`.
dyngen_macros::dynamics!(
    "fixtures/hopper.urdf",
    floating = true,
    frames = "l_foot, r_foot",
    contacts = "l_foot",
    scalar = generic,
    module = hopper_generic
);
dyngen_macros::dynamics!(
    "fixtures/hopper.urdf",
    floating = true,
    frames = "l_foot, r_foot",
    contacts = "l_foot",
    math = libm,
    module = hopper
);

/// A random free-flyer state of the hopper: q with a unit quaternion, v, a, τ.
pub fn hopper_state(
    rng: &mut impl Rng,
) -> (
    [f64; hopper::NQ],
    [f64; hopper::NV],
    [f64; hopper::NV],
    [f64; hopper::NV],
) {
    let mut q: [f64; hopper::NQ] = core::array::from_fn(|_| rng.gen_range(-1.0..1.0));
    let n = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    q[3..7].iter_mut().for_each(|x| *x /= n);
    let mut v = || -> [f64; hopper::NV] { core::array::from_fn(|_| rng.gen_range(-1.0..1.0)) };
    (q, v(), v(), v())
}

/// `scalar = generic` for a floating base: on f64, from one trig table, every function is the
/// `math = libm` module's bit for bit (the frames, the centroidal quantities and the contact
/// dynamics included; `integrate` and `difference` are f64 in both); on dual numbers seeded
/// in v and in the joint coordinates, τ's derivatives are the generated
/// `inverse_dynamics_derivatives` (∂τ/∂v, and the joints' columns of ∂τ/∂q).
#[test]
fn a_generic_free_flyer_is_the_libm_module_and_differentiates() {
    use hopper_generic as gen;
    const NV: usize = hopper::NV;
    let mut rng = rand::rngs::StdRng::seed_from_u64(29);
    for _ in 0..100 {
        let (q, v, a, tau) = hopper_state(&mut rng);
        let t = hopper::Trig::new(&q);
        let tg = gen::Trig {
            q: t.q,
            c: t.c,
            s: t.s,
        };
        let gt = gen::Trig::new(&q);
        for i in 0..hopper::N {
            for (x, y) in [(gt.c[i], t.c[i]), (gt.s[i], t.s[i])] {
                assert!(x.to_bits().abs_diff(y.to_bits()) <= 1, "Trig: {x} vs {y}");
            }
        }
        same(
            "τ",
            gen::inverse_dynamics_with(&tg, &v, &a),
            hopper::inverse_dynamics_with(&t, &v, &a),
        );
        same("B", gen::inertia_with(&tg), hopper::inertia_with(&t));
        same("g", gen::gravity_with(&tg), hopper::gravity_with(&t));
        same(
            "h",
            gen::nonlinear_effects_with(&tg, &v),
            hopper::nonlinear_effects_with(&t, &v),
        );
        same(
            "FD",
            gen::forward_dynamics_with(&tg, &v, &tau),
            hopper::forward_dynamics_with(&t, &v, &tau),
        );
        same(
            "B⁻¹",
            gen::inertia_inverse_with(&tg),
            hopper::inertia_inverse_with(&t),
        );
        same(
            "∂τ",
            gen::inverse_dynamics_derivatives_with(&tg, &v, &a),
            hopper::inverse_dynamics_derivatives_with(&t, &v, &a),
        );
        same(
            "∂FD",
            gen::forward_dynamics_derivatives_with(&tg, &v, &tau),
            hopper::forward_dynamics_derivatives_with(&t, &v, &tau),
        );
        same(
            "frames",
            gen::frame_placements_with(&tg),
            hopper::frame_placements_with(&t),
        );
        same(
            "J",
            gen::frame_jacobians_with(&tg),
            hopper::frame_jacobians_with(&t),
        );
        same(
            "J̇v",
            gen::frame_drifts_with(&tg, &v),
            hopper::frame_drifts_with(&t, &v),
        );
        same(
            "com",
            gen::center_of_mass_with(&tg),
            hopper::center_of_mass_with(&t),
        );
        same(
            "A_G",
            gen::centroidal_momentum_matrix_with(&tg),
            hopper::centroidal_momentum_matrix_with(&t),
        );
        same(
            "contacts",
            gen::contact_dynamics_with(&tg, &v, &tau),
            hopper::contact_dynamics_with(&t, &v, &tau),
        );
        same(
            "integrate",
            gen::integrate(&q, &v, 0.01),
            hopper::integrate(&q, &v, 0.01),
        );
        // Dual numbers: v seeded (NV directions), and the joints' coordinates.
        let vd: [Dual<NV>; NV] = core::array::from_fn(|k| Dual::var(v[k], k));
        let qc: [Dual<NV>; hopper::NQ] = core::array::from_fn(|k| Dual::from_f64(q[k]));
        let ad: [Dual<NV>; NV] = a.map(Dual::from_f64);
        let tau_v = gen::inverse_dynamics(&qc, &vd, &ad);
        let (dq, dv) = hopper::inverse_dynamics_derivatives(&q, &v, &a);
        close("∂τ/∂v", &jacobian(&tau_v, 0..NV), &flat(&dv), 1e-12);
        let qj: [Dual<NV>; hopper::NQ] = core::array::from_fn(|k| {
            if k >= 7 {
                Dual::var(q[k], k - 7)
            } else {
                Dual::from_f64(q[k])
            }
        });
        let vc: [Dual<NV>; NV] = v.map(Dual::from_f64);
        let tau_q = gen::inverse_dynamics(&qj, &vc, &ad);
        let joints: Vec<f64> = dq.iter().flat_map(|row| row[6..].to_vec()).collect();
        close(
            "∂τ/∂q (joints)",
            &jacobian(&tau_q, 0..hopper::N),
            &joints,
            1e-12,
        );
    }
}
