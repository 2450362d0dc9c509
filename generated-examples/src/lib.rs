//! Generated dynamics for every robot in `robots/`, expanded by `dyngen_macros::dynamics!` in
//! a `#![no_std]` crate (sin/cos through `libm`). `planar2` and `cartesian2` are symbolic (a
//! `Params` struct is passed first); the others have numeric parameters folded in.
//! `puma560_f32` is PUMA 560 with `scalar = f32`; `puma560_generic` and `planar2_generic`
//! are generic over their number type (`scalar = generic`).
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
// The same arm generic over its number type `T: dyngen_rt::Real` (run on f64, dual numbers
// and SIMD lanes in tests/generic.rs and benches/generic.rs), and a symbolic one with
// `Params<T>`.
dyngen_macros::dynamics!(
    "../robots/puma560.yaml",
    scalar = generic,
    module = puma560_generic,
    runtime = true
);
dyngen_macros::dynamics!(
    "../robots/planar2.yaml",
    scalar = generic,
    module = planar2_generic,
    runtime = true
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
