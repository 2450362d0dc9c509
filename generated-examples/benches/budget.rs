//! The budget of the whole derivation (issue 28): a two-link description whose every length,
//! mass, centre of mass and inertia is one parameter `P = (a+b+c+d+e+f+g+h+1)^k`. Under the
//! budget (k = 1, 2) the whole model is derived and generated; over it (k = 3, 4) reading the
//! description fails fast, before any of the model is derived. Before the budget, k = 3 took
//! 24 s and 329 MB to generate and k = 4 did not print in 150 s. `long` (495-term lengths, a
//! 45-term mass: 9 s and 900 MB to print before) is refused by the whole model's estimate.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::{Config, Robot};
use std::hint::black_box;
use std::time::Duration;

/// The description with `P = (a+…+h+1)^k`.
fn blowup(k: u32) -> String {
    let link = "  - { joint: revolute, a: P, alpha: 0, d: P, theta: 0, mass: P, com: [P, P, P], \
                inertia: [P, P, P, P, P, P] }\n";
    format!(
        "name: blow{k}\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n  a: ~\n  b: ~\n  \
         c: ~\n  d: ~\n  e: ~\n  f: ~\n  g: ~\n  h: ~\n  P: (a+b+c+d+e+f+g+h+1)^{k}\n\
         links:\n{link}{link}"
    )
}

fn budget(c: &mut Criterion) {
    let mut group = c.benchmark_group("budget");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    let long = blowup(4)
        .replace(
            "P: (a+b+c+d+e+f+g+h+1)^4",
            "P: (a+b+c+d+e+f+g+h+1)^4\n  M: (a+b+c+d+e+f+g+h+1)^2",
        )
        .replace(
            "mass: P, com: [P, P, P], inertia: [P, P, P, P, P, P]",
            "mass: M, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]",
        );
    for (name, text) in [("3", blowup(3)), ("4", blowup(4)), ("long", long)] {
        assert!(Robot::from_yaml("blow.yaml", &text, &Config::new()).is_err());
        group.bench_with_input(BenchmarkId::new("refused", name), &text, |b, t| {
            b.iter(|| black_box(Robot::from_yaml("blow.yaml", t, &Config::new()).is_err()))
        });
    }
    for k in [1u32, 2] {
        let text = blowup(k);
        group.bench_with_input(BenchmarkId::new("generated", k), &text, |b, t| {
            b.iter(|| {
                let r = Robot::from_yaml("blow.yaml", t, &Config::new()).expect("under budget");
                black_box(dyngen::codegen::generate(&r, &Config::new()).expect("generates"))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, budget);
criterion_main!(benches);
