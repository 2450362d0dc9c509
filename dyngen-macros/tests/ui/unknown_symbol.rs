// A symbol that `params` does not declare.
dyngen_macros::dynamics!("ui/unknown_symbol.yaml");

fn main() {}
