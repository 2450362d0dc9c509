//! Every integration test of `tests` in one binary: one build and one link instead of
//! one per file (CI builds the workspace on 2 cores). Each file is a module; run one
//! with `cargo test -p <crate> --test all <module>::`.

pub mod bad_input;
pub mod c_floating;
pub mod c_output;
pub mod certificates;
pub mod checked_in;
pub mod codegen;
pub mod codegen_rnea;
pub mod codegen_symbolic;
pub mod common;
pub mod course;
pub mod downstream;
pub mod floating_regressor;
pub mod identify;
pub mod print;
pub mod recursive_eval;
pub mod reference;
pub mod regressor;
pub mod trees;
pub mod urdf;
pub mod urdf_files;
