//! Exports the target triple to the tests (`DYNGEN_TESTS_TARGET`): the `cc` crate configures
//! the C compilers of the C-output tests for it.

fn main() {
    let target = std::env::var("TARGET").unwrap_or_default();
    println!("cargo:rustc-env=DYNGEN_TESTS_TARGET={target}");
    println!("cargo:rerun-if-changed=build.rs");
}
