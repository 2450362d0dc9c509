//! `scalar = generic` on SIMD lanes: one call of PUMA 560's generic module on `wide::f64x4`
//! (four states) against four calls on `f64`, and on `wide::f32x8` (eight states) against
//! eight calls on `f32`. Each iteration takes the next of 1024 random states.
//!
//! `cargo bench -p generated-examples --features bench --bench generic -- --warm-up-time 1 --measurement-time 3`
//! (add `RUSTFLAGS="-C target-cpu=native"` for AVX: without it, x86-64 has 2-lane SSE2 and
//! `wide` runs each 4-lane operation as two).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use generated_examples::puma560_generic as gen;
use rand::{Rng, SeedableRng};
use wide::{f32x8, f64x4};

const N: usize = gen::N;
const STATES: usize = 1024;

fn generic(c: &mut Criterion) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut v = || -> [f64; N] { core::array::from_fn(|_| rng.gen_range(-1.0..1.0)) };
    // (q, q̇, q̈ or τ) per state.
    let states: Vec<[[f64; N]; 3]> = (0..STATES).map(|_| [v(), v(), v()]).collect();
    let narrow = |s: &[[f64; N]; 3]| s.map(|x| x.map(|y| y as f32));
    let states32: Vec<[[f32; N]; 3]> = states.iter().map(narrow).collect();
    // Lane l of pack k holds state 4k + l (8k + l for f32x8).
    let packs: Vec<[[f64x4; N]; 3]> = (0..STATES / 4)
        .map(|k| {
            core::array::from_fn(|j| {
                core::array::from_fn(|i| f64x4::from([0, 1, 2, 3].map(|l| states[4 * k + l][j][i])))
            })
        })
        .collect();
    let packs32: Vec<[[f32x8; N]; 3]> = (0..STATES / 8)
        .map(|k| {
            core::array::from_fn(|j| {
                core::array::from_fn(|i| {
                    f32x8::from(core::array::from_fn::<f32, 8, _>(|l| {
                        states32[8 * k + l][j][i]
                    }))
                })
            })
        })
        .collect();
    macro_rules! compare {
        ($name:literal, |$s:ident| $call:expr) => {{
            let mut g = c.benchmark_group(concat!("generic/", $name));
            let mut k = 0usize;
            g.bench_function(BenchmarkId::from_parameter("f64, 4 calls"), |b| {
                b.iter(|| {
                    k = (k + 4) & (STATES - 1);
                    let r: [_; 4] = core::array::from_fn(|l| {
                        let $s = black_box(&states[k + l]);
                        $call
                    });
                    r
                })
            });
            let mut k = 0usize;
            g.bench_function(BenchmarkId::from_parameter("f64x4, 1 call"), |b| {
                b.iter(|| {
                    k = (k + 1) & (STATES / 4 - 1);
                    let $s = black_box(&packs[k]);
                    $call
                })
            });
            let mut k = 0usize;
            g.bench_function(BenchmarkId::from_parameter("f32, 8 calls"), |b| {
                b.iter(|| {
                    k = (k + 8) & (STATES - 1);
                    let r: [_; 8] = core::array::from_fn(|l| {
                        let $s = black_box(&states32[k + l]);
                        $call
                    });
                    r
                })
            });
            let mut k = 0usize;
            g.bench_function(BenchmarkId::from_parameter("f32x8, 1 call"), |b| {
                b.iter(|| {
                    k = (k + 1) & (STATES / 8 - 1);
                    let $s = black_box(&packs32[k]);
                    $call
                })
            });
            g.finish();
        }};
    }
    compare!("inverse_dynamics", |s| gen::inverse_dynamics(
        &s[0], &s[1], &s[2]
    ));
    compare!("inertia", |s| gen::inertia(&s[0]));
    compare!("forward_dynamics", |s| gen::forward_dynamics(
        &s[0], &s[1], &s[2]
    ));
    compare!("inverse_dynamics_derivatives", |s| {
        gen::inverse_dynamics_derivatives(&s[0], &s[1], &s[2])
    });
}

criterion_group!(benches, generic);
criterion_main!(benches);
