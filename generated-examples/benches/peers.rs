//! The peer comparison: the generated functions of the rigid PUMA 560 of
//! `../shared/pinocchio-bench/models/puma560.txt` (`benches/puma560_rigid.yaml`, same data), of
//! the Panda of `models/panda.txt` (`robots/panda.yaml`, same data) and of the PUMA 560 in
//! `f32`, timed the way `../shared/casadi-bench` times CasADi's generated C: each call on the
//! next of 1024 random states in [−1, 1], so that neither side gets one state's branch history
//! and cache for free. The modules take the default settings (fused multiply-adds where the
//! compiled target has FMA). `scripts/floor.sh` runs it with and without `-C target-cpu=native`
//! beside `../shared/casadi-bench` and `../shared/pinocchio-bench`, in one sitting.
//!
//! `cargo bench -p generated-examples --features bench --bench peers -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};

dyngen_macros::dynamics!("benches/puma560_rigid.yaml");
dyngen_macros::dynamics!("../robots/panda.yaml");
dyngen_macros::dynamics!(
    "benches/puma560_rigid.yaml",
    scalar = f32,
    module = puma560_rigid_f32
);
use puma560_rigid::*;

/// The reference state of the model file: τ(q, q̇, q̈) there is Pinocchio's.
const Q: [f64; N] = [
    -0.42324216812752535,
    -0.04532721623048719,
    -3.2813091171284454,
    2.8984207119326055,
    1.4623389906066973,
    3.4630170426530507,
];
const QD: [f64; N] = [
    0.3635424056673924,
    -0.5073379491330416,
    0.7862282034230512,
    -1.3625623017736523,
    0.2838910165575488,
    1.1411737711123262,
];
const QDD: [f64; N] = [
    -3.8556546697608054,
    1.6934445980473791,
    -4.588956702358643,
    -3.8007974341911277,
    3.1016541792188583,
    4.945777549704145,
];
const TAU: [f64; N] = [
    -12.089594380735017,
    36.696537552494746,
    -3.6926529411629305,
    -0.0006116458584405151,
    0.03452369769065199,
    0.0001721253908655301,
];

/// The reference state of a Pinocchio model file (the four lines after the links: q, q̇, q̈, τ),
/// when `../shared` is here.
fn reference_state(file: &str, n: usize) -> Option<[Vec<f64>; 4]> {
    let path = format!(
        "{}/../../shared/pinocchio-bench/models/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).ok()?;
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(2 + n)
        .take(4)
        .map(|l| {
            l.split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect();
    Some([
        rows[0].clone(),
        rows[1].clone(),
        rows[2].clone(),
        rows[3].clone(),
    ])
}

/// Times every function of one generated module (`$m`, scalar `$t`) on 1024 random states.
macro_rules! bench_module {
    ($c:expr, $m:ident, $t:ty) => {{
        use $m::*;
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        let mut v = || -> [$t; N] { core::array::from_fn(|_| rng.gen_range(-1.0..1.0)) };
        let states: Vec<[[$t; N]; 3]> = (0..1024).map(|_| [v(), v(), v()]).collect();
        let mut g = $c.benchmark_group(stringify!($m));
        let id = BenchmarkId::from_parameter;
        macro_rules! time {
            ($name:literal, |$s:ident| $call:expr) => {{
                let mut k = 0usize;
                g.bench_function(id($name), |b| {
                    b.iter(|| {
                        k = (k + 1) & 1023;
                        let $s = black_box(&states[k]);
                        $call
                    })
                });
            }};
        }
        time!("inverse_dynamics", |s| inverse_dynamics(
            &s[0], &s[1], &s[2]
        ));
        time!("inertia", |s| inertia(&s[0]));
        time!("coriolis", |s| coriolis(&s[0], &s[1]));
        time!("gravity", |s| gravity(&s[0]));
        time!("forward_dynamics", |s| forward_dynamics(
            &s[0], &s[1], &s[2]
        ));
        time!("inverse_dynamics_derivatives", |s| {
            inverse_dynamics_derivatives(&s[0], &s[1], &s[2])
        });
        time!("inertia_inverse", |s| inertia_inverse(&s[0]));
        time!("forward_dynamics_derivatives", |s| {
            forward_dynamics_derivatives(&s[0], &s[1], &s[2])
        });
        time!("gravity_jacobian", |s| gravity_jacobian(&s[0]));
        time!("trig_new", |s| Trig::new(&s[0]));
        g.finish();
    }};
}

fn peers(c: &mut Criterion) {
    let tau = inverse_dynamics(&Q, &QD, &QDD);
    for i in 0..N {
        assert!(
            (tau[i] - TAU[i]).abs() <= 1e-12 * 40.0,
            "not the model of the file: τ{i} = {} vs {}",
            tau[i],
            TAU[i]
        );
    }
    if let Some([q, qd, qdd, t]) = reference_state("panda.txt", panda::N) {
        let f = |x: &[f64]| -> [f64; panda::N] { x.try_into().expect("N numbers") };
        let tau = panda::inverse_dynamics(&f(&q), &f(&qd), &f(&qdd));
        let scale = t.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..panda::N {
            assert!(
                (tau[i] - t[i]).abs() <= 1e-10 * scale,
                "robots/panda.yaml is not the model of models/panda.txt: τ{i} = {} vs {}",
                tau[i],
                t[i]
            );
        }
    }
    bench_module!(c, puma560_rigid, f64);
    bench_module!(c, panda, f64);
    bench_module!(c, puma560_rigid_f32, f32);
}

criterion_group!(benches, peers);
criterion_main!(benches);
