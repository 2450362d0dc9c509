// The path names no file.
dyngen_macros::dynamics!("ui/no_such_robot.yaml");

fn main() {}
