//! # dyngen-cli
//!
//! The `dyngen` command-line tool (`cargo install dyngen-cli` installs the `dyngen` binary)
//! and what only it needs: the simulation of a robot known at run time, which interprets the
//! generator's lowered expression graphs behind [`dyngen_rt::Model`] and plots the result.
//! The generator itself is the `dyngen` library crate; this crate adds clap, serde_json,
//! plotters and the runtime on top of it.
//!
//! ```
//! use dyngen::{Config, Robot};
//! use dyngen_cli::simulate::Interpreter;
//! use dyngen_rt::Model;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
//! let robot = Robot::from_file(path, &Config::new()).unwrap();
//! let interpreter = Interpreter::new(&robot).unwrap();
//! let arm = interpreter.model::<6>().unwrap();
//! // At rest, τ is the gravity torque.
//! let q = [0.3, -0.2, 0.5, 0.1, 0.4, -0.6];
//! let (tau, g) = (arm.inverse_dynamics(&q, &[0.0; 6], &[0.0; 6]), arm.gravity(&q));
//! assert!((0..6).all(|i| (tau[i] - g[i]).abs() <= 1e-12 * (1.0 + g[i].abs())));
//! ```
#![warn(missing_docs)]

pub mod outfile;
pub mod simulate;
pub mod simulate_floating;
pub mod text;
