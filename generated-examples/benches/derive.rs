//! Time to parse a description and derive B, C and g (release), for the real arms in robots/
//! and a synthetic chain, with numeric and with fully symbolic inertial parameters.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::{Config, Robot, SymbolicModel};
use std::hint::black_box;
use std::time::Duration;

fn robot_file(name: &str) -> String {
    format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}

/// A generic n-joint revolute chain: numeric, non-degenerate geometry (a and d non-zero at
/// every joint, twists cycling π/2, −π/2, 0) and full inertia tensors — the worst case for
/// expanded closed forms.
fn generic_chain(n: usize) -> String {
    let mut s = format!("name: chain{n}\ndh: standard\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 0..n {
        let alpha = ["pi/2", "-pi/2", "0"][i % 3];
        s += &format!(
            "  - {{joint: revolute, a: 0.{a}, alpha: \"{alpha}\", d: 0.0{d}, theta: 0, mass: {m}.5, \
             com: [0.01, 0.02, -0.0{d}], inertia: [0.3, 0.2, 0.25, 0.01, 0.02, 0.03]}}\n",
            a = 1 + i % 4,
            d = 1 + i % 7,
            m = 1 + i % 3,
        );
    }
    s
}

/// An n-joint revolute chain shaped like real arms: twists alternating ±π/2, only one of a, d
/// non-zero per link, principal-axis inertias.
fn sparse_chain(n: usize) -> String {
    let mut s = format!("name: sparse{n}\ndh: standard\ngravity: [0, 0, -9.81]\nlinks:\n");
    for i in 0..n {
        let alpha = ["pi/2", "-pi/2"][i % 2];
        let (a, d) = if i % 2 == 0 {
            (format!("0.{}", 1 + i % 4), "0".to_string())
        } else {
            ("0".to_string(), format!("0.0{}", 1 + i % 7))
        };
        s += &format!(
            "  - {{joint: revolute, a: {a}, alpha: \"{alpha}\", d: {d}, theta: 0, mass: {m}.5, \
             com: [0, 0.02, -0.0{c}], inertia: [0.3, 0.2, 0.25, 0, 0, 0]}}\n",
            m = 1 + i % 3,
            c = 1 + i % 7,
        );
    }
    s
}

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_B_C_g");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    for name in ["planar2", "puma560", "stanford", "ur5", "rx90", "panda"] {
        let text = std::fs::read_to_string(robot_file(name)).expect("robot file");
        g.bench_with_input(BenchmarkId::new("numeric", name), &text, |b, text| {
            b.iter(|| {
                let r = Robot::from_yaml(name, text, &Config::new()).expect("loads");
                black_box(SymbolicModel::new(&r))
            })
        });
        g.bench_with_input(
            BenchmarkId::new("symbolic_inertials", name),
            &text,
            |b, text| {
                b.iter(|| {
                    let r = Robot::from_yaml(name, text, &Config::new())
                        .expect("loads")
                        .with_symbolic_inertials();
                    black_box(SymbolicModel::new(&r))
                })
            },
        );
    }
    // Growth with n. The 12-joint chain takes tens of seconds per derivation (the expanded
    // closed form grows roughly 4x per joint); it runs only with DYNGEN_BENCH_LONG=1.
    let mut sparse = vec![4, 6, 8, 10];
    if std::env::var_os("DYNGEN_BENCH_LONG").is_some() {
        sparse.push(12);
    }
    let chains = [3, 6, 8].map(|n| ("chain_generic", n, generic_chain(n)));
    let sparse = sparse
        .into_iter()
        .map(|n| ("chain_sparse", n, sparse_chain(n)));
    for (label, n, text) in chains.into_iter().chain(sparse) {
        g.bench_with_input(BenchmarkId::new(label, n), &text, |b, text| {
            b.iter(|| {
                let r = Robot::from_yaml("chain", text, &Config::new()).expect("loads");
                black_box(SymbolicModel::new(&r))
            })
        });
    }
    g.finish();
}

fn regressor(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_Y_pi_base");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    for name in ["planar2", "puma560", "rx90", "ur5", "stanford", "panda"] {
        let text = std::fs::read_to_string(robot_file(name)).expect("robot file");
        g.bench_with_input(BenchmarkId::from_parameter(name), &text, |b, text| {
            b.iter(|| {
                let r = Robot::from_yaml(name, text, &Config::new()).expect("loads");
                let reg = dyngen::model::regressor::Regressor::new(&r);
                black_box(reg.base_params())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, derive, regressor);
criterion_main!(benches);
