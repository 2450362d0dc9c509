//! Operation counts of the derivative functions, split by output block: `deriv_ops ROBOT.yaml`.
use dyngen::ir::Func;
use dyngen::{Config, Robot};
fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: deriv_ops ROBOT.yaml");
    let r = Robot::from_file(&path, &Config::new()).expect("loads");
    let lw = dyngen::lower::lower(&r).expect("lowers");
    let n = lw.n;
    for f in &lw.functions {
        let o = f.ops();
        println!(
            "{:32} {:5} (× {:4}, ± {:4}) critical path {:4}",
            f.name(),
            o.arith(),
            o.mul,
            o.add,
            f.critical_path()
        );
        if matches!(
            f.func,
            Func::InverseDynamicsDerivatives | Func::ForwardDynamicsDerivatives
        ) {
            for (k, block) in f.outputs.chunks(n * n).enumerate() {
                println!("   block {k}: {}", f.graph.count(block).arith());
            }
        }
    }
}
