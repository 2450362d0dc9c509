//! # dyngen
//!
//! Exact symbolic dynamics of serial manipulators from a Denavit–Hartenberg description.
//!
//! ```
//! use dyngen::{Config, SymbolicModel, Robot};
//! let yaml = r#"
//! name: pendulum
//! dh: standard
//! gravity: [0, -g, 0]
//! params: { g: ~, m: ~, l: ~, I: ~ }
//! links:
//!   - { joint: revolute, a: l, alpha: 0, d: 0, theta: 0, mass: m, com: [0, 0, 0], inertia: [0, 0, I, 0, 0, 0] }
//! "#;
//! let robot = Robot::from_yaml("pendulum.yaml", yaml, &Config::new()).unwrap();
//! let model = SymbolicModel::new(&robot);
//! assert_eq!(model.b[0][0], robot.formula("m*l^2 + I").unwrap());
//! assert_eq!(model.g[0], robot.formula("m*g*l*c1").unwrap());
//! ```
#![warn(missing_docs)]
#![warn(unnameable_types)]

// The compiler's token API, for the emitter inside the proc macro (see `codegen`).
extern crate proc_macro;

pub mod codegen;
mod config;
mod emit;
mod emit_c;
mod error;
#[cfg(feature = "identify")]
pub mod identify;
pub mod ir;
pub mod lower;
pub mod model;
mod par;
mod poly;
pub mod print;
pub mod read;
mod robot;
mod spatial;
mod symbols;

pub use codegen::driver::generate;
pub use config::{Config, Face, Setting, SettingError};
pub use error::{Diagnostic, Error, Pos, Result};
pub use model::kinematics::Kinematics;
pub use model::lagrange::SymbolicModel;
pub use poly::{Monomial, Poly, Residue, Small, Var, VarKind, Q};
pub use robot::{
    ConstAngle, Convention, Coupled, JointAxis, JointKind, JointVar, Keep, Limits, Link,
    NamedFrame, Param, ParamKind, Placement, Robot, PARAM_KINDS,
};
pub use spatial::{Frame, Inertial, Mat4, M3, V3};
pub use symbols::{Role, Symbols};
