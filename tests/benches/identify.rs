//! The numeric hot loops over expression graphs (release): identification (Y_b at every
//! sample, folded into the QR factor, then the SVD) and the graph evaluation of the `simulate`
//! interpreter (one call per model function per step).
//!
//! `cargo bench -p dyngen-tests --features bench --bench identify`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::identify::{excitation_samples, Excitation, Identifier};
use dyngen::ir::graph::Input;
use dyngen::ir::{EvalInput, Func, Program};
use dyngen::{Config, Robot};
use std::hint::black_box;
use std::time::Duration;

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).expect("robot loads")
}

/// 1,000 samples (10 s at 100 Hz) of the default exciting trajectory, identified.
fn identify(c: &mut Criterion) {
    let mut g = c.benchmark_group("identify_1000_samples");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    for name in ["puma560", "stanford"] {
        let robot = load(name);
        let samples =
            excitation_samples(&robot, &Excitation::default(), 10.0, 100.0, 0.01).expect("samples");
        let ident = Identifier::new(&robot, &[]).expect("identifier");
        assert!(ident.uses_compiled_regressor(), "{name}: compiled Y_b");
        g.bench_with_input(BenchmarkId::from_parameter(name), &samples, |b, s| {
            b.iter(|| black_box(ident.identify(s).expect("identifies")))
        });
    }
    g.finish();
}

/// The lowered graphs of the `simulate` interpreter, evaluated at one state.
fn interpret(c: &mut Criterion) {
    let mut g = c.benchmark_group("interpret");
    g.sample_size(30).measurement_time(Duration::from_secs(3));
    let robot = load("puma560");
    let lowered = dyngen::lower::lower(&robot).expect("lowers");
    let q = [0.1, -0.4, 0.7, 0.2, -0.3, 0.5];
    let qd = [0.3, 0.2, -0.1, 0.5, 0.4, -0.2];
    let tau = [1.0, -2.0, 0.5, 0.1, 0.2, -0.1];
    let x = EvalInput {
        q: &q,
        qd: &qd,
        qdd: &qd,
        tau: &tau,
        pi: &[],
        params: &[],
    };
    for func in [Func::InverseDynamics, Func::ForwardDynamics, Func::Inertia] {
        let f = lowered.get(func).expect("lowered");
        g.bench_function(BenchmarkId::new("graph_eval", func.name()), |b| {
            b.iter(|| black_box(f.eval(&lowered, black_box(&x))))
        });
        // The interpreter's way: compiled once, then the inputs laid out and run per call
        // (cos, sin, q, qd, qdd, sgn, tau; allocations as in dyngen_cli::simulate).
        let n = q.len();
        let prog = Program::compile(&f.graph, &f.outputs, |i| {
            Ok(match i {
                Input::Cos(j) => j as usize,
                Input::Sin(j) => n + j as usize,
                Input::Q(j) => 2 * n + j as usize,
                Input::Qd(j) => 3 * n + j as usize,
                Input::Qdd(j) => 4 * n + j as usize,
                Input::Sgn(j) => 5 * n + j as usize,
                Input::Tau(j) => 6 * n + j as usize,
                Input::Pi(_) | Input::Param(_) => 7 * n,
            })
        })
        .expect("compiles");
        g.bench_function(BenchmarkId::new("program", func.name()), |b| {
            b.iter(|| {
                let x = black_box(&x);
                let mut v = vec![0.0; 7 * n + 1];
                for i in 0..n {
                    let th = x.q[i] + lowered.offsets[i];
                    (v[i], v[n + i]) = (th.cos(), th.sin());
                    v[2 * n + i] = x.q[i];
                    v[3 * n + i] = x.qd[i];
                    v[4 * n + i] = x.qdd[i];
                    v[5 * n + i] = x.qd[i].signum();
                    v[6 * n + i] = x.tau[i];
                }
                let mut out = vec![0.0; prog.outputs()];
                prog.run(&v, &mut Vec::new(), &mut out);
                black_box(out)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, identify, interpret);
criterion_main!(benches);
