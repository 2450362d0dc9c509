//! Every integration test of `generated-examples` in one binary: one build and one link instead of
//! one per file (CI builds the workspace on 2 cores). Each file is a module; run one
//! with `cargo test -p <crate> --test all <module>::`.

pub mod f32;
pub mod fma;
pub mod generic;
pub mod reference;
pub mod runtime;
