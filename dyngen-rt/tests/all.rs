//! Every integration test of `dyngen-rt` in one binary: one build and one link instead of
//! one per file (CI builds the workspace on 2 cores). Each file is a module; run one
//! with `cargo test -p <crate> --test all <module>::`.

pub mod common;
pub mod generated;
pub mod hybrid_control;
pub mod hybrid_geometry;
pub mod opspace;
pub mod sim;
