//! The checked-in generated modules (`generated-examples/generated/`, what `dyngen generate
//! robots/NAME.yaml` prints) compiled as a user's crate compiles them: included in this std
//! target, where CI's `cargo clippy --all-targets -- -D warnings` lints them as it lints a
//! crate that includes a module written by `dyngen generate` or `Config::write_to_out_dir` (the macro's output
//! is not linted). Their τ agrees with the independent Newton–Euler reference.

include!("../../generated-examples/generated/planar2.rs");
include!("../../generated-examples/generated/puma560.rs");
include!("../../generated-examples/generated/solo12_floating.rs");

use dyngen::{Config, Robot};
use dyngen_tests::{assert_close, RefRobot};
use rand::{Rng, SeedableRng};

#[test]
fn checked_in_puma560_is_the_reference() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
    let r = Robot::from_file(path, &Config::new()).expect("loads");
    let reference = RefRobot::new(&r, &r.param_values(&[]).expect("values"));
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for _ in 0..100 {
        let mut v =
            |s: f64| -> [f64; puma560::N] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let want = reference.rnea(&q, &qd, &qdd, true, true);
        assert_close("τ", &puma560::inverse_dynamics(&q, &qd, &qdd), &want, 1e-10);
        // h = τ at q̈ = 0 (friction included), the floating modules' name for it.
        let h = reference.rnea(&q, &qd, &[0.0; puma560::N], true, true);
        assert_close("h", &puma560::nonlinear_effects(&q, &qd), &h, 1e-10);
        assert_eq!((puma560::NQ, puma560::NV), (puma560::N, puma560::N));
        let (dq, _) = puma560::inverse_dynamics_derivatives(&q, &qd, &qdd);
        assert!(dq.iter().flatten().all(|x| x.is_finite()));
    }
}

#[test]
fn checked_in_planar2_is_the_course_model() {
    // b11 = I1 + I2 + m1 l1² + m2 (a1² + l2² + 2 a1 l2 c2) + … (course, two-link planar arm).
    let p = planar2::Params {
        a1: 1.0,
        a2: 0.8,
        l1: 0.5,
        l2: 0.4,
        m1: 2.0,
        m2: 1.5,
        I1: 0.1,
        I2: 0.05,
        g: 9.81,
    };
    let q = [0.3, -0.7];
    let b = planar2::inertia(&p, &q);
    let c2 = q[1].cos();
    let b11 = p.I1
        + p.m1 * p.l1 * p.l1
        + p.I2
        + p.m2 * (p.a1 * p.a1 + p.l2 * p.l2 + 2.0 * p.a1 * p.l2 * c2);
    let b12 = p.I2 + p.m2 * (p.l2 * p.l2 + p.a1 * p.l2 * c2);
    let b22 = p.I2 + p.m2 * p.l2 * p.l2;
    assert_close(
        "B",
        &[b[0][0], b[0][1], b[1][0], b[1][1]],
        &[b11, b12, b12, b22],
        1e-14,
    );
}

/// The checked-in free-flying Solo-12's regressor items: `regressor` · `PI` and
/// `base_regressor` · `PIB` are its `inverse_dynamics` (NV rows), and `base_parameters(&PI)`
/// is `PIB`.
#[test]
fn checked_in_floating_solo_regressor_is_its_tau() {
    use solo12_floating::{NQ, NV, P, PB, PI, PIB};
    assert_eq!((P, PB), (154, 118));
    let mut rng = rand::rngs::StdRng::seed_from_u64(44);
    for _ in 0..20 {
        let mut q: [f64; NQ] = core::array::from_fn(|_| rng.gen_range(-1.5..1.5));
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let mut v = || -> [f64; NV] { core::array::from_fn(|_| rng.gen_range(-2.0..2.0)) };
        let (qd, qdd) = (v(), v());
        let tau = solo12_floating::inverse_dynamics(&q, &qd, &qdd);
        let y = solo12_floating::regressor(&q, &qd, &qdd);
        let yb = solo12_floating::base_regressor(&q, &qd, &qdd);
        let ypi: Vec<f64> = y
            .iter()
            .map(|r| r.iter().zip(&PI).map(|(a, b)| a * b).sum())
            .collect();
        let ybpib: Vec<f64> = yb
            .iter()
            .map(|r| r.iter().zip(&PIB).map(|(a, b)| a * b).sum())
            .collect();
        assert_close("Y π", &ypi, &tau, 1e-10);
        assert_close("Y_b π_b", &ybpib, &tau, 1e-10);
    }
    assert_close("K π", &solo12_floating::base_parameters(&PI), &PIB, 1e-12);
}

/// The checked-in free-flying Solo-12 (`dyngen generate ../shared/urdf/solo12.urdf --floating
/// --module solo12_floating`), compiled as a user's crate would: its τ is the independent
/// reference's floating Newton–Euler, B v̇ + h = τ, and its forward dynamics inverts τ.
#[test]
fn checked_in_floating_solo_is_the_reference() {
    use solo12_floating::{NQ, NV};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/urdf/solo12.urdf");
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("../shared/urdf is not here: skipped");
        return;
    };
    let rf = dyngen_tests::urdf_ref::UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81])
        .expect("reference");
    assert_eq!(solo12_floating::JOINTS.to_vec(), rf.coordinate_joints());
    assert_eq!(solo12_floating::FRAMES, ["FL_FOOT", "HR_FOOT"]);
    let mut conf = Config::new();
    conf.floating(true)
        .frame("FL_FOOT")
        .frame("HR_FOOT")
        .contact("FL_FOOT")
        .contact("HR_FOOT");
    let robot = Robot::from_file(path, &conf).expect("loads");
    let leaves = dyngen::lower::Leaves::new(&robot, &robot.param_values(&[]).expect("values"), &[])
        .expect("leaves");
    let frames = dyngen::lower::named_frames::named_frames(&leaves, &robot).expect("frames");
    let centroidal = dyngen::lower::named_frames::centroidal(&leaves, &robot).expect("centroidal");
    let mut rng = rand::rngs::StdRng::seed_from_u64(43);
    for _ in 0..50 {
        let mut q: [f64; NQ] = core::array::from_fn(|_| rng.gen_range(-1.5..1.5));
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let mut v = || -> [f64; NV] { core::array::from_fn(|_| rng.gen_range(-2.0..2.0)) };
        let (qd, qdd) = (v(), v());
        let tau = solo12_floating::inverse_dynamics(&q, &qd, &qdd);
        // (The file's joint damping and friction are zero: the rigid reference is τ.)
        assert_close("floating τ", &tau, &rf.rnea_floating(&q, &qd, &qdd), 1e-10);
        let b = solo12_floating::inertia(&q);
        let h = solo12_floating::nonlinear_effects(&q, &qd);
        let bh: Vec<f64> = (0..NV)
            .map(|i| (0..NV).map(|j| b[i][j] * qdd[j]).sum::<f64>() + h[i])
            .collect();
        assert_close("B v̇ + h", &bh, &tau, 1e-10);
        assert_close(
            "forward dynamics",
            &solo12_floating::forward_dynamics(&q, &qd, &tau),
            &qdd,
            1e-8,
        );
        // B⁻¹ B = 1, and the derivatives: ∂τ/∂v against differences of the emitted τ, ∂v̇/∂x
        // = −B⁻¹ ∂τ/∂x at v̇ = FD(τ) (the tangent-space q-derivatives are checked against the
        // reference in trees.rs, whose graphs these functions are).
        let bi = solo12_floating::inertia_inverse(&q);
        for i in 0..NV {
            for j in 0..NV {
                let x: f64 = (0..NV).map(|k| bi[i][k] * b[k][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-8, "B⁻¹ B [{i}][{j}] = {x}");
            }
        }
        let (dq, dv) = solo12_floating::inverse_dynamics_derivatives(&q, &qd, &qdd);
        for k in 0..NV {
            let (mut p, mut m) = (qd, qd);
            p[k] += 1e-6;
            m[k] -= 1e-6;
            let (tp, tm) = (
                solo12_floating::inverse_dynamics(&q, &p, &qdd),
                solo12_floating::inverse_dynamics(&q, &m, &qdd),
            );
            let col: Vec<f64> = (0..NV).map(|i| (tp[i] - tm[i]) / 2e-6).collect();
            let got: Vec<f64> = (0..NV).map(|i| dv[i][k]).collect();
            assert_close("∂τ/∂v", &got, &col, 1e-6);
        }
        let (fq, fv, fi) = solo12_floating::forward_dynamics_derivatives(&q, &qd, &tau);
        for (what, f, d) in [("∂v̇/∂q", &fq, &dq), ("∂v̇/∂v", &fv, &dv)] {
            let want: Vec<f64> = (0..NV * NV)
                .map(|e| {
                    let (i, j) = (e / NV, e % NV);
                    -(0..NV).map(|k| bi[i][k] * d[k][j]).sum::<f64>()
                })
                .collect();
            let got: Vec<f64> = f.iter().flatten().copied().collect();
            assert_close(what, &got, &want, 1e-7);
        }
        assert_close(
            "∂v̇/∂τ",
            &fi.iter().flatten().copied().collect::<Vec<_>>(),
            &bi.iter().flatten().copied().collect::<Vec<_>>(),
            1e-12,
        );
        // Contact dynamics (the feet of CONTACTS held): with the reference's B and h,
        // B v̇ + h = τ + J_cᵀ λ, and each contact point's acceleration J_c v̇ + J̇_c v is zero
        // (J, J̇ v of the frame functions, which are the reference's below).
        assert_eq!(solo12_floating::CONTACTS, ["FL_FOOT", "HR_FOOT"]);
        let (acc, lam) = solo12_floating::contact_dynamics(&q, &qd, &tau);
        let zero = [0.0; NV];
        let h_ref = rf.rnea_floating(&q, &qd, &zero);
        let bv: Vec<f64> = (0..NV)
            .map(|i| rf.rnea_floating(&q, &zero, &acc)[i] - rf.rnea_floating(&q, &zero, &zero)[i])
            .collect();
        let (jac, drift) = (
            solo12_floating::frame_jacobians(&q),
            solo12_floating::frame_drifts(&q, &qd),
        );
        let lhs: Vec<f64> = (0..NV).map(|i| bv[i] + h_ref[i]).collect();
        let rhs: Vec<f64> = (0..NV)
            .map(|i| {
                tau[i]
                    + (0..solo12_floating::NC)
                        .map(|c| (0..3).map(|r| jac[c][r][i] * lam[c][r]).sum::<f64>())
                        .sum::<f64>()
            })
            .collect();
        assert_close("B v̇ + h = τ + J_cᵀ λ", &lhs, &rhs, 1e-8);
        for c in 0..solo12_floating::NC {
            for r in 0..3 {
                let a: f64 = (0..NV).map(|i| jac[c][r][i] * acc[i]).sum::<f64>() + drift[c][r];
                assert!(
                    a.abs() < 1e-8 * (1.0 + drift[c][r].abs()),
                    "contact {c} row {r}: {a}"
                );
            }
        }
        // The feet: the emitted frame functions are the named-frame graph's values.
        let state = dyngen::ir::EvalInput {
            q: &q,
            qd: &qd,
            ..Default::default()
        };
        let no_offsets = [0.0; solo12_floating::N];
        let at = |(g, o): &(dyngen::ir::graph::Graph, Vec<dyngen::ir::graph::Id>)| {
            dyngen::ir::eval_graph(g, o, &no_offsets, 7, &state)
        };
        let graph = at(&frames);
        let per = dyngen::lower::named_frames::per_frame(NV);
        let (pl, jac, dr) = (
            solo12_floating::frame_placements(&q),
            solo12_floating::frame_jacobians(&q),
            solo12_floating::frame_drifts(&q, &qd),
        );
        for k in 0..solo12_floating::NF {
            let o = &graph[k * per..(k + 1) * per];
            let p: Vec<f64> = (0..3).map(|i| pl[k][i][3]).collect();
            let r: Vec<f64> = (0..3)
                .flat_map(|i| (0..3).map(move |c| pl[k][i][c]))
                .collect();
            assert_close("frame p", &p, &o[..3], 1e-12);
            assert_close("frame R", &r, &o[3..12], 1e-12);
            assert_eq!(pl[k][3], [0.0, 0.0, 0.0, 1.0]);
            let j: Vec<f64> = jac[k].iter().flatten().copied().collect();
            assert_close("frame J", &j, &o[12..12 + 6 * NV], 1e-12);
            assert_close("frame drift", &dr[k], &o[12 + 6 * NV..], 1e-12);
        }
        // The centroidal functions are the centroidal graph's values.
        let cx = at(&centroidal);
        let flat = |m: &[[f64; NV]]| m.iter().flatten().copied().collect::<Vec<f64>>();
        assert_close("com", &solo12_floating::center_of_mass(&q), &cx[..3], 1e-12);
        assert_close(
            "Jcom",
            &flat(&solo12_floating::com_jacobian(&q)),
            &cx[3..3 + 3 * NV],
            1e-12,
        );
        assert_close(
            "A_G",
            &flat(&solo12_floating::centroidal_momentum_matrix(&q)),
            &cx[3 + 3 * NV..3 + 9 * NV],
            1e-12,
        );
        assert_close(
            "dA_G v",
            &solo12_floating::centroidal_drift(&q, &qd),
            &cx[3 + 9 * NV..],
            1e-12,
        );
    }
}

/// The free-flyer's configuration space in the checked-in module: `difference` undoes
/// `integrate` (and the reverse), at large motions and near zero rotation; the quaternion
/// stays unit; a pure base translation moves the base by R v dt.
#[test]
fn checked_in_floating_solo_integrates_and_differences() {
    use solo12_floating::{difference, integrate, NQ, NV};
    let mut rng = rand::rngs::StdRng::seed_from_u64(61);
    for scale in [1.0, 1e-4, 1e-8, 0.0] {
        for _ in 0..20 {
            let mut q: [f64; NQ] = core::array::from_fn(|_| rng.gen_range(-1.0..1.0));
            let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            q[3..7].iter_mut().for_each(|x| *x /= norm);
            let v: [f64; NV] = core::array::from_fn(|_| scale * rng.gen_range(-2.0..2.0));
            let dt = 0.3;
            let q1 = integrate(&q, &v, dt);
            let unit = q1[3..7].iter().map(|x| x * x).sum::<f64>();
            assert!((unit - 1.0).abs() < 1e-14, "{unit}");
            let d = difference(&q, &q1);
            let want: Vec<f64> = v.iter().map(|x| x * dt).collect();
            let err = d
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err <= 1e-12 * (1.0 + scale), "scale {scale}: {err:e}");
            let back = integrate(&q, &d, 1.0);
            let sign = if back[3..7]
                .iter()
                .zip(&q1[3..7])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                < 0.0
            {
                -1.0
            } else {
                1.0
            };
            for k in 0..NQ {
                let b = if (3..7).contains(&k) {
                    sign * back[k]
                } else {
                    back[k]
                };
                assert!(
                    (b - q1[k]).abs() < 1e-12,
                    "scale {scale}: q[{k}] {b} vs {}",
                    q1[k]
                );
            }
        }
    }
    // A pure translation of the base turned 90° about z: x in the base is y in the world.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let mut q = [0.0; NQ];
    (q[5], q[6]) = (h, h);
    let mut v = [0.0; NV];
    v[0] = 1.0;
    let q1 = integrate(&q, &v, 0.5);
    assert!(
        q1[0].abs() < 1e-15 && (q1[1] - 0.5).abs() < 1e-15 && q1[2].abs() < 1e-15,
        "{q1:?}"
    );
}

/// The trig table of an f64 module (every angle together, `sin_cos_all`: fdlibm's reduction
/// and kernels, std's `sin_cos` beyond |x| = 1e5) is within 1 ulp of std's `sin_cos` over
/// the whole range: small, medium and large angles, angles next to multiples of π/2 (where
/// the reduction cancels), ±0, subnormals, infinities and NaN.
#[test]
fn checked_in_trig_is_within_one_ulp() {
    let ulps = |a: f64, b: f64| -> u64 {
        if a == b || (a.is_nan() && b.is_nan()) {
            return 0;
        }
        if a.is_sign_negative() != b.is_sign_negative() {
            return u64::MAX;
        }
        a.to_bits().abs_diff(b.to_bits())
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let mut xs: Vec<f64> = Vec::new();
    for &w in &[1.0, 4.0, 100.0, 1e4, 99_999.0, 1e6, 1e300] {
        xs.extend((0..20_000).map(|_| rng.gen_range(-w..w)));
    }
    for k in (-60_000i64..60_000).filter(|&k| k != 0) {
        let m = k as f64 * std::f64::consts::FRAC_PI_2;
        xs.extend([
            m,
            f64::from_bits(m.to_bits() + 1),
            f64::from_bits(m.to_bits() - 1),
        ]);
    }
    xs.extend([
        0.0,
        -0.0,
        5e-324,
        -5e-324,
        1e-310,
        f64::MIN_POSITIVE,
        1e-8,
        f64::INFINITY,
    ]);
    xs.extend([f64::NEG_INFINITY, f64::NAN, 1e5, -1e5, 99_999.999_999]);
    let mut worst = (0u64, 0.0f64);
    for &x in &xs {
        let t = planar2::Trig::new(&[x, 0.0]);
        let (s, c) = x.sin_cos();
        let e = ulps(t.s[0], s).max(ulps(t.c[0], c));
        if e > worst.0 {
            worst = (e, x);
        }
    }
    assert!(worst.0 <= 1, "{} ulp at x = {:e}", worst.0, worst.1);
}

/// Simulation certificates of a free-flyer (item 7): Solo-12 moving freely from a random
/// state, its forward dynamics integrated on the configuration space (symplectic Euler, v then
/// q ⊕ v dt by the checked-in module's `integrate`, 1e-4 s steps for 0.2 s). Without gravity
/// its kinetic energy ½ vᵀBv, its linear momentum and its angular momentum about the centre of
/// mass (A_G v, world axes) stay where they started, within the integrator's O(dt) drift; with
/// gravity the centre of mass follows the parabola c0 + ċ0 t + ½ g t².
#[test]
fn a_free_flyer_keeps_its_momentum_and_energy() {
    let Some(dir) = crate::trees::urdf_dir() else {
        return;
    };
    let run = |gravity: f64| {
        let mut conf = Config::new();
        conf.floating(true)
            .gravity(["0".to_string(), "0".to_string(), format!("{gravity}")]);
        let r = Robot::from_file(dir.join("solo12.urdf"), &conf)
            .expect("loads")
            .rigid();
        let vals = r.param_values(&[]).expect("values");
        let leaves = dyngen::lower::Leaves::new(&r, &vals, &[]).expect("leaves");
        let fm = dyngen::lower::floating::FloatingModel::new(&leaves, &r).expect("model");
        let cg = dyngen::lower::named_frames::centroidal(&leaves, &r).expect("centroidal");
        let nv = fm.nv;
        let mut rng = rand::rngs::StdRng::seed_from_u64(9);
        let mut q = crate::trees::floating_q(&mut rng, fm.nq);
        let mut v = crate::trees::uniform(&mut rng, nv);
        let zero = vec![0.0; nv];
        // (energy, momentum (6), centre of mass (3), its velocity (3)) at (q, v).
        let measure = |q: &[f64], v: &[f64]| {
            let b = crate::trees::state_eval(&fm.inertia, 7, q, v, &[], &[]);
            let e: f64 = (0..nv)
                .map(|i| {
                    (0..nv)
                        .map(|j| 0.5 * v[i] * b[i * nv + j] * v[j])
                        .sum::<f64>()
                })
                .sum();
            let c = crate::trees::state_eval(&cg, 7, q, v, &[], &[]);
            let (com, jc, ag) = (&c[..3], &c[3..3 + 3 * nv], &c[3 + 3 * nv..3 + 9 * nv]);
            let h: Vec<f64> = (0..6)
                .map(|r| (0..nv).map(|j| ag[r * nv + j] * v[j]).sum())
                .collect();
            let cd: Vec<f64> = (0..3)
                .map(|r| (0..nv).map(|j| jc[r * nv + j] * v[j]).sum())
                .collect();
            (e, h, com.to_vec(), cd)
        };
        let start = measure(&q, &v);
        let dt = 1e-4;
        let steps = 2000;
        for _ in 0..steps {
            let a = crate::trees::state_eval(&fm.forward_dynamics, 7, &q, &v, &zero, &zero);
            for i in 0..nv {
                v[i] += a[i] * dt;
            }
            let qa: [f64; solo12_floating::NQ] = q.clone().try_into().expect("NQ");
            let va: [f64; solo12_floating::NV] = v.clone().try_into().expect("NV");
            q = solo12_floating::integrate(&qa, &va, dt).to_vec();
        }
        (start, measure(&q, &v), dt * steps as f64)
    };
    let ((e0, h0, _, _), (e1, h1, _, _), _) = run(0.0);
    assert!((e1 - e0).abs() < 2e-4 * e0, "energy {e0} -> {e1}");
    let scale = h0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..6 {
        assert!(
            (h1[k] - h0[k]).abs() < 2e-4 * scale,
            "momentum [{k}]: {} -> {}",
            h0[k],
            h1[k]
        );
    }
    // With gravity: the centre of mass falls on the parabola.
    let ((_, _, c0, cd0), (_, _, c1, _), t) = run(-9.81);
    for k in 0..3 {
        let g = if k == 2 { -9.81 } else { 0.0 };
        let want = c0[k] + cd0[k] * t + 0.5 * g * t * t;
        assert!(
            (c1[k] - want).abs() < 1e-3,
            "c[{k}] = {} vs the parabola's {want}",
            c1[k]
        );
    }
}
