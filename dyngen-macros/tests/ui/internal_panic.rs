// A panic inside the expansion (made reachable by the hidden, test-only setting
// `__dyngen_test_panic`) is caught at the macro boundary and becomes a compile error
// naming the description, not "proc macro panicked".
dyngen_macros::dynamics!("ui/arm.yaml", __dyngen_test_panic = "an internal assertion failed");

fn main() {}
