// A setting name the macro does not know.
dyngen_macros::dynamics!("ui/arm.yaml", colour = red);

fn main() {}
