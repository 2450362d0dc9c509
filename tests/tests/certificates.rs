//! Symbolic certificates for every robot in robots/: B = Bᵀ, N = Ḃ − 2C skew-symmetric,
//! h_iii ≡ 0, C q̇ ≡ Σ_jk h_ijk q̇_k q̇_j, g = ∂U/∂q, T = ½ q̇ᵀBq̇; and numerically B ≻ 0.

use dyngen::model::numeric::{Binding, State};
use dyngen::{Config, Poly, Robot, SymbolicModel};
use rand::{Rng, SeedableRng};

fn robots() -> Vec<Robot> {
    let paths = dyngen_tests::robot_paths();
    assert!(
        paths.len() >= 8,
        "robots/ holds the course examples and the real arms"
    );
    paths
        .iter()
        .map(|p| Robot::from_file(p, &Config::new()).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

#[test]
fn symbolic_certificates_hold_for_every_robot() {
    for r in robots() {
        certify(&r);
    }
}

/// The certificates of a tree (issue 29, item 7), in the normal form: a symbolic Y-shaped
/// YAML tree (a trunk and two branches, `parent:`), and the whole Allegro hand (four fingers
/// on the palm) from its URDF when ../shared/urdf is here; entries of B between the branches
/// are the zero polynomial.
#[test]
fn symbolic_certificates_hold_for_trees() {
    let yaml = "name: y\ndh: standard\ngravity: [0, 0, -g]\nparams: {g: 9.81, a1: ~, a2: ~, l1: ~, l2: ~, l3: ~, m1: ~, m2: ~, m3: ~, I1: ~, I2: ~}\nlinks:\n\
        \x20 - {name: trunk, joint: revolute, a: a1, alpha: pi/2, d: 0, theta: 0, mass: m1, com: [l1, 0, 0], inertia: [0, I1, I1, 0, 0, 0]}\n\
        \x20 - {name: left, joint: revolute, a: a2, alpha: 0, d: 0, theta: 0, mass: m2, com: [l2, 0, 0], inertia: [0, 0, I2, 0, 0, 0]}\n\
        \x20 - {name: right, joint: prismatic, a: 0, alpha: 0, d: 0, theta: 0, mass: m3, com: [0, 0, l3], inertia: [0, 0, 0, 0, 0, 0], parent: trunk}\n";
    let y = Robot::from_yaml("y.yaml", yaml, &Config::new()).expect("loads");
    assert!(!y.is_chain());
    assert!(SymbolicModel::new(&y).b[1][2].is_zero());
    certify(&y);
    let hand = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/urdf/allegro_right_hand.urdf"
    );
    if std::path::Path::new(hand).exists() {
        let r = Robot::from_file(hand, &Config::new()).expect("loads");
        assert_eq!(r.n(), 16);
        let m = SymbolicModel::new(&r);
        for (i, j) in [(0, 4), (3, 15), (7, 8)] {
            assert!(m.b[i][j].is_zero(), "B[{i}][{j}] between two fingers");
        }
        certify(&r);
    }
}

/// B = Bᵀ, N = Ḃ − 2C skew, h_iii ≡ 0, C q̇ ≡ Σ h_ijk q̇_k q̇_j, c_ijk = c_ikj, g = ∂U/∂q and
/// Euler–Lagrange ≡ B q̈ + C q̇ + g, as exact polynomial identities.
fn certify(r: &Robot) {
    {
        let m = SymbolicModel::new(r);
        let n = r.n();
        let name = &r.name();
        for i in 0..n {
            for j in 0..n {
                assert_eq!(m.b[i][j], m.b[j][i], "{name}: B symmetric at {i},{j}");
            }
        }
        let nm = m.n_matrix(r);
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (&nm[i][j] + &nm[j][i]).is_zero(),
                    "{name}: N + Nᵀ ≠ 0 at {i},{j}"
                );
            }
        }
        let qd: Vec<Poly> = r.links().iter().map(|l| Poly::var(l.qd())).collect();
        let cqd = m.c_qd(r);
        for i in 0..n {
            assert!(m.h(r, i, i, i).is_zero(), "{name}: h_iii ≠ 0 for i = {i}");
            let mut sum = Poly::zero();
            for j in 0..n {
                for k in 0..n {
                    sum += &(&(&m.h(r, i, j, k) * &qd[k]) * &qd[j]);
                }
            }
            assert_eq!(cqd[i], sum, "{name}: C q̇ ≠ Σ h_ijk q̇_k q̇_j in row {i}");
            // c_ijk = c_ikj
            for j in 0..n {
                for k in 0..n {
                    assert_eq!(
                        m.christoffel[i][j][k], m.christoffel[i][k][j],
                        "{name}: c_{i}{j}{k} ≠ c_{i}{k}{j}"
                    );
                }
            }
        }
        // g_i = ∂U/∂q_i, and the Lagrangian route: d/dt ∂T/∂q̇ − ∂T/∂q + ∂U/∂q = B q̈ + C q̇ + g.
        let tau = m.tau(r, false);
        for i in 0..n {
            assert_eq!(
                m.g[i],
                r.diff_q(&m.potential, i),
                "{name}: g_{i} ≠ ∂U/∂q_{i}"
            );
            let dtdqd = r.dt(&m.kinetic.diff_var(r.links()[i].qd()));
            let lagr = &(&dtdqd - &r.diff_q(&m.kinetic, i)) + &r.diff_q(&m.potential, i);
            assert_eq!(
                lagr, tau[i],
                "{name}: Euler–Lagrange ≠ B q̈ + C q̇ + g in row {i}"
            );
        }
    }
}

#[test]
fn inertia_matrix_is_positive_definite_at_random_configurations() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for r in robots() {
        let params = r.param_values(&[]).expect("params");
        // Symbolic robots get random positive values for their free symbols (lengths, masses,
        // inertias), with CoM offsets inside the links.
        let mut params = params;
        for p in r.params() {
            params
                .entry(p.var)
                .or_insert_with(|| rng.gen_range(0.5..2.0));
        }
        let m = SymbolicModel::new(&r);
        for _ in 0..100 {
            let q: Vec<f64> = (0..r.n()).map(|_| rng.gen_range(-3.0..3.0)).collect();
            let bind = Binding::new(
                &r,
                &params,
                &State {
                    q,
                    qd: vec![0.0; r.n()],
                    qdd: vec![0.0; r.n()],
                },
            )
            .expect("bind");
            let b = bind.eval_mat(&m.b).expect("numeric B");
            let mat = nalgebra::DMatrix::from_fn(r.n(), r.n(), |i, j| b[i][j]);
            let ev = mat.symmetric_eigen().eigenvalues;
            let min = ev.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(
                min > 0.0,
                "{}: B not positive definite (λmin = {min:e}) at {:?}",
                r.name(),
                b
            );
        }
    }
}
