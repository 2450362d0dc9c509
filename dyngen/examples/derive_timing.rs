//! Quick timing of the derivation (benchmarks proper live in benches/).
use dyngen::{Config, Robot, SymbolicModel};
use std::time::Instant;
fn main() {
    for arg in std::env::args().skip(1) {
        let r0 = Robot::from_file(&arg, &Config::new()).unwrap();
        for sym in [false, true] {
            let t = Instant::now();
            let r = if sym {
                r0.with_symbolic_inertials()
            } else {
                r0.clone()
            };
            let m = SymbolicModel::new(&r);
            let n = r.n();
            let bsize: usize = (0..n)
                .flat_map(|i| (i..n).map(move |j| (i, j)))
                .map(|(i, j)| m.b[i][j].len())
                .sum();
            let csize: usize = m.c.iter().flatten().map(|p| p.len()).sum();
            let gsize: usize = m.g.iter().map(|p| p.len()).sum();
            println!("{arg} symbolic={sym}: {:?}, B upper {bsize} monomials (b11 {}), C {csize}, g {gsize}", t.elapsed(), m.b[0][0].len());
        }
    }
}
