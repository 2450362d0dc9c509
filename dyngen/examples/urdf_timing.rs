//! Phase timings on a URDF chain: `urdf_timing FILE TIP [ROOT]`.
use dyngen::{model::regressor::Regressor, print, Config, Robot, SymbolicModel};
use std::time::Instant;
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let o = {
        let mut conf = Config::new();
        conf.tip(a[1].clone());
        if let Some(x) = a.get(2).cloned() {
            conf.root(x);
        }
        conf
    };
    let t = Instant::now();
    let r = Robot::from_file(&a[0], &o).unwrap();
    println!("load {:?} n={}", t.elapsed(), r.n());
    let t = Instant::now();
    let b = dyngen::model::inertia_matrix(&r);
    let bs: usize = b.iter().flatten().map(|p| p.len()).sum();
    let bits = b
        .iter()
        .flatten()
        .flat_map(|p| p.terms().iter().map(|(_, c)| c.to_string().len()))
        .max();
    println!("B {:?} terms {bs} max coeff chars {bits:?}", t.elapsed());
    let t = Instant::now();
    let m = SymbolicModel::new(&r);
    println!("SymbolicModel::new {:?}", t.elapsed());
    let t = Instant::now();
    let reg = Regressor::new(&r);
    println!("Regressor::new {:?}", t.elapsed());
    let t = Instant::now();
    let _bp = reg.base_params();
    println!("base_params {:?}", t.elapsed());
    let t = Instant::now();
    let s = print::render(&r, &m, print::Part::MODEL, print::Format::Text).unwrap();
    println!("render {:?} ({} bytes)", t.elapsed(), s.len());
    let t = Instant::now();
    let _l = dyngen::lower::lower(&r).unwrap();
    println!("lower {:?}", t.elapsed());
}
