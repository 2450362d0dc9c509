//! The growth curve of long chains: for a numeric serial chain of n = 6, 12, 20 and 30 joints
//! (`dyngen_tests::chain_yaml`), the time of the whole module (`codegen::lower` and its source)
//! and the operation counts (`+ − × ÷`) of the dynamics functions, printed as a table first.
//!
//! `cargo bench -p generated-examples --features bench --bench growth`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::codegen;
use dyngen::ir::Func;
use dyngen::{Config, Robot};
use std::time::Instant;

const NS: [usize; 4] = [6, 12, 20, 30];
const FUNCS: [Func; 7] = [
    Func::InverseDynamics,
    Func::Inertia,
    Func::ForwardDynamics,
    Func::InverseDynamicsDerivatives,
    Func::InertiaInverse,
    Func::ForwardDynamicsDerivatives,
    Func::GravityJacobian,
];

fn chain(n: usize) -> Robot {
    let yaml = dyngen_tests::chain_yaml(n);
    Robot::from_text(&format!("chain{n}.yaml"), &yaml, &Config::new()).expect("loads")
}

fn module(r: &Robot) -> String {
    let lw = dyngen::lower::lower(r).expect("lowers");
    codegen::source_of(&lw, r, &dyngen::Config::new()).expect("emits")
}

fn growth(c: &mut Criterion) {
    print!("| n | module (one run) |");
    for f in FUNCS {
        print!(" {} |", f.name());
    }
    println!("\n|---|---|{}", "---|".repeat(FUNCS.len()));
    for n in NS {
        let r = chain(n);
        let t = Instant::now();
        let src = module(&r);
        let secs = t.elapsed().as_secs_f64();
        let lw = dyngen::lower::lower(&r).expect("lowers");
        print!("| {n} | {secs:.2} s ({} kB) |", src.len() / 1000);
        for f in FUNCS {
            print!(" {} |", lw.get(f).expect("lowered").ops().arith());
        }
        println!();
    }
    let mut g = c.benchmark_group("growth");
    g.sample_size(10);
    for n in NS {
        let r = chain(n);
        g.bench_with_input(BenchmarkId::new("module", n), &r, |b, r| {
            b.iter(|| module(r))
        });
    }
    g.finish();
}

criterion_group!(benches, growth);
criterion_main!(benches);
