// Settings that cannot be generated together: each problem is reported on its own setting.
dyngen_macros::dynamics!("ui/arm.yaml", scalar = generic, fma = true, math = libm);

fn main() {}
