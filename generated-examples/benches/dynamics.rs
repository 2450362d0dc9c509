//! Per-call time of every generated function for PUMA 560 (6 joints, standard DH) and the
//! Franka Panda (7 joints, modified DH), against two numeric baselines in the same run:
//! `oracle_rnea`/`oracle_crba`, the independent f64 reference of the verification tests
//! (`dyngen_tests::RefRobot`: the course's recursions in the world frame, general joint
//! placements, `Vec` results), and `reference_rnea`/`reference_crba`, a tuned link-frame,
//! allocation-free, const-generic RNEA and CRBA (`reference/mod.rs`).
//!
//! `cargo bench -p generated-examples --features bench --bench dynamics -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::{Config, Robot};
use dyngen_tests::RefRobot;
use generated_examples::{panda, puma560};
use rand::{Rng, SeedableRng};

mod reference;
use reference::Reference;

fn oracle_of(name: &str) -> RefRobot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let robot = Robot::from_file(path, &Config::new()).expect("loads");
    let vals = robot.param_values(&[]).expect("numeric robot");
    RefRobot::new(&robot, &vals)
}

/// The baseline must compute what the generated code computes, or the comparison means
/// nothing: checked once before timing.
fn assert_agrees<const N: usize>(what: &str, got: &[f64], want: &[f64]) {
    let s = want.iter().fold(1.0, |a: f64, b| a.max(b.abs()));
    for (a, b) in got.iter().zip(want) {
        assert!((a - b).abs() <= 1e-9 * s, "{what}: {a} vs {b}");
    }
}

macro_rules! bench_robot {
    ($c:expr, $m:ident, $label:literal) => {{
        use $m::*;
        let oracle = oracle_of(stringify!($m));
        let reference: Reference<N> = Reference::new(&oracle);
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        let mut v = |s: f64| -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
        let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
        let tau = inverse_dynamics(&q, &qd, &qdd);
        for k in 0..10 {
            let q: [f64; N] = core::array::from_fn(|i| q[i] + 0.3 * k as f64);
            assert_agrees::<N>(
                "reference RNEA",
                &reference.rnea(&q, &qd, &qdd),
                &inverse_dynamics(&q, &qd, &qdd),
            );
            let b: Vec<f64> = inertia(&q).iter().flatten().copied().collect();
            let r: Vec<f64> = reference.crba(&q).iter().flatten().copied().collect();
            assert_agrees::<N>("reference CRBA", &r, &b);
            let r: Vec<f64> = oracle.crba(&q).into_iter().flatten().collect();
            assert_agrees::<N>("oracle CRBA", &r, &b);
            assert_agrees::<N>(
                "oracle RNEA",
                &oracle.rnea(&q, &qd, &qdd, true, true),
                &inverse_dynamics(&q, &qd, &qdd),
            );
        }
        let t = Trig::new(&q);
        let mut g = $c.benchmark_group($label);
        let id = |name: &str| BenchmarkId::from_parameter(name);
        g.bench_function(id("oracle_rnea"), |b| {
            b.iter(|| oracle.rnea(black_box(&q), black_box(&qd), black_box(&qdd), true, true))
        });
        g.bench_function(id("oracle_crba"), |b| b.iter(|| oracle.crba(black_box(&q))));
        g.bench_function(id("reference_rnea"), |b| {
            b.iter(|| reference.rnea(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function(id("reference_crba"), |b| {
            b.iter(|| reference.crba(black_box(&q)))
        });
        g.bench_function(id("inverse_dynamics"), |b| {
            b.iter(|| inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function(id("inverse_dynamics_with"), |b| {
            b.iter(|| inverse_dynamics_with(black_box(&t), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function(id("inertia"), |b| b.iter(|| inertia(black_box(&q))));
        g.bench_function(id("inertia_with"), |b| {
            b.iter(|| inertia_with(black_box(&t)))
        });
        g.bench_function(id("Trig::new"), |b| b.iter(|| Trig::new(black_box(&q))));
        g.bench_function(id("coriolis"), |b| {
            b.iter(|| coriolis(black_box(&q), black_box(&qd)))
        });
        g.bench_function(id("gravity"), |b| b.iter(|| gravity(black_box(&q))));
        g.bench_function(id("friction"), |b| b.iter(|| friction(black_box(&qd))));
        g.bench_function(id("forward_dynamics"), |b| {
            b.iter(|| forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
        });
        g.bench_function(id("regressor"), |b| {
            b.iter(|| regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function(id("base_regressor"), |b| {
            b.iter(|| base_regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function(id("base_parameters"), |b| {
            b.iter(|| base_parameters(black_box(&PI)))
        });
        g.bench_function(id("forward_kinematics"), |b| {
            b.iter(|| forward_kinematics(black_box(&q)))
        });
        g.bench_function(id("jacobian"), |b| b.iter(|| jacobian(black_box(&q))));
        g.bench_function(id("jacobian_dot_qdot"), |b| {
            b.iter(|| jacobian_dot_qdot(black_box(&q), black_box(&qd)))
        });
        g.bench_function(id("kinetic_energy"), |b| {
            b.iter(|| kinetic_energy(black_box(&q), black_box(&qd)))
        });
        g.bench_function(id("potential_energy"), |b| {
            b.iter(|| potential_energy(black_box(&q)))
        });
        g.finish();
    }};
}

fn generated(c: &mut Criterion) {
    bench_robot!(c, puma560, "puma560");
    bench_robot!(c, panda, "panda");
}

criterion_group!(benches, generated);
criterion_main!(benches);
