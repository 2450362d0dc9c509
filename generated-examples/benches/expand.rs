//! Time of the `dynamics!` expansion itself (`dyngen::codegen::expand`, which the
//! proc macro calls): read and validate the YAML, derive the model, lower, emit tokens.
//!
//! The proc macro runs with `[profile.dev.build-override] opt-level = 3` (debug assertions
//! and overflow checks on, as in dev). To time that same code generation, run the bench
//! with those checks switched on:
//!
//! ```sh
//! CARGO_PROFILE_BENCH_DEBUG_ASSERTIONS=true CARGO_PROFILE_BENCH_OVERFLOW_CHECKS=true \
//!   cargo bench -p generated-examples --features bench --bench expand
//! ```

use criterion::{criterion_group, criterion_main, Criterion};
use std::str::FromStr;

fn expand(c: &mut Criterion) {
    let dir = env!("CARGO_MANIFEST_DIR");
    let mut g = c.benchmark_group("expand");
    g.sample_size(10);
    for robot in ["puma560", "panda"] {
        let input = proc_macro2::TokenStream::from_str(&format!(
            "\"../robots/{robot}.yaml\", math = libm, runtime = true"
        ))
        .expect("tokens");
        let out = dyngen::codegen::expand(input.clone(), dir).to_string();
        assert!(!out.contains("compile_error"), "{out}");
        g.bench_function(robot, |b| {
            b.iter(|| dyngen::codegen::expand(input.clone(), dir))
        });
    }
    g.finish();
}

criterion_group!(benches, expand);
criterion_main!(benches);
