// A scalar type the generator does not emit.
dyngen_macros::dynamics!("ui/arm.yaml", scalar = f16);

fn main() {}
