//! Generated dynamics for every robot in `robots/`, expanded by `dyngen_macros::dynamics!` in
//! a `#![no_std]` crate (sin/cos through `libm`). `planar2` and `cartesian2` are symbolic (a
//! `Params` struct is passed first); the others have numeric parameters folded in.
//! `puma560_f32` is PUMA 560 with `scalar = f32`.
#![no_std]
#![forbid(unsafe_code)]
#![deny(warnings)]

dyngen_macros::dynamics!("../robots/cartesian2.yaml", math = libm, runtime = true);
dyngen_macros::dynamics!("../robots/panda.yaml", math = libm, runtime = true);
dyngen_macros::dynamics!("../robots/planar2.yaml", math = libm, runtime = true);
dyngen_macros::dynamics!("../robots/puma560.yaml", math = libm, runtime = true);
// The same arm in single precision (compared with the f64 module in tests/f32.rs).
dyngen_macros::dynamics!(
    "../robots/puma560.yaml",
    scalar = f32,
    module = puma560_f32,
    math = libm
);
dyngen_macros::dynamics!("../robots/rx90.yaml", math = libm, runtime = true);
// The same robot from its URDF (general joint placements, a continuous joint, a tool flange;
// joint limits as Q_MIN, Q_MAX, QD_MAX, TAU_MAX).
dyngen_macros::dynamics!(
    "../robots/rx90.urdf",
    module = rx90_urdf,
    math = libm,
    runtime = true
);
// Through dyngen-rt's re-export (feature `macros`): firmware needs only dyngen-rt.
dyngen_rt::dynamics!("../robots/scara.yaml", math = libm, runtime = true);
dyngen_macros::dynamics!("../robots/stanford.yaml", math = libm, runtime = true);
dyngen_macros::dynamics!("../robots/ur5.yaml", math = libm, runtime = true);
