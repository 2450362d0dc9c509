//! Phase timings of the derivation, for profiling.
use dyngen::{model, Config, Robot};
use std::time::Instant;
fn main() {
    for arg in std::env::args().skip(1) {
        let r = Robot::from_file(&arg, &Config::new()).unwrap();
        let t = Instant::now();
        let b = model::inertia_matrix(&r);
        let n = r.n();
        let bs: usize = (0..n)
            .flat_map(|i| (i..n).map(move |j| (i, j)))
            .map(|(i, j)| b[i][j].len())
            .sum();
        println!(
            "{arg}: B {:?} ({bs} monomials, b11 {})",
            t.elapsed(),
            b[0][0].len()
        );
        let t = Instant::now();
        let m = dyngen::SymbolicModel::new(&r);
        let cs: usize = m.c.iter().flatten().map(|p| p.len()).sum();
        let ks: usize = m
            .christoffel
            .iter()
            .flatten()
            .flatten()
            .map(|p| p.len())
            .sum();
        println!(
            "  full model {:?} (christoffel {ks}, C {cs}, g {})",
            t.elapsed(),
            m.g.iter().map(|p| p.len()).sum::<usize>()
        );
    }
}
