//! Every integration test of `dyngen-cli` in one binary: one build and one link instead of
//! one per file (CI builds the workspace on 2 cores). Each file is a module; run one
//! with `cargo test -p <crate> --test all <module>::`.

pub mod cli;
pub mod common;
pub mod fuzz;
pub mod hostile;
pub mod opspace;
pub mod sim_physics;
pub mod simulate;
pub mod urdf_cli;
