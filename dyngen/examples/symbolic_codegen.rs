//! Operation counts of the generated functions with every standard inertial parameter kept
//! symbolic (runtime `Params`), as the SymPyBotics comparison measures them; with `-o FILE`
//! also writes the generated source.
//!
//! `cargo run --release -p dyngen --example symbolic_codegen -- robots/puma560.yaml [--rigid] [-o out.rs]`
use dyngen::codegen;
use dyngen::{Config, Robot};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args
        .first()
        .expect("usage: symbolic_codegen ROBOT [--rigid] [-o FILE]");
    let mut r = Robot::from_file(path, &Config::new()).expect("loads");
    if args.iter().any(|a| a == "--rigid") {
        r = r.rigid();
    }
    let r = r.with_symbolic_inertials();
    let t = std::time::Instant::now();
    let lw = dyngen::lower::lower(&r).expect("lowers");
    eprintln!("lowered in {:?}", t.elapsed());
    for (name, o) in dyngen::ir::op_counts(&lw) {
        println!(
            "{name:>22}: {:5} (mul {}, add {}, div {}; and {} negations)",
            o.arith(),
            o.mul,
            o.add,
            o.div,
            o.neg
        );
    }
    if let Some(k) = args.iter().position(|a| a == "-o") {
        let src = codegen::source_of(&lw, &r, &dyngen::Config::new()).expect("emits");
        std::fs::write(&args[k + 1], src).expect("writes");
    }
}
