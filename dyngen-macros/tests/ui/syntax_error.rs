// A YAML syntax error: an unclosed flow sequence.
dyngen_macros::dynamics!("ui/syntax_error.yaml");

fn main() {}
