//! Prints the base-parameter count of robots and the time to derive Y and π_b.
use dyngen::model::regressor::Regressor;
use dyngen::{Config, Robot};
use std::time::Instant;
fn main() {
    for arg in std::env::args().skip(1) {
        let t = Instant::now();
        let r = Robot::from_file(&arg, &Config::new()).unwrap();
        let reg = Regressor::new(&r);
        let t1 = t.elapsed();
        let base = reg.base_params();
        println!(
            "{arg}: p = {}, base = {}, unidentifiable = {}; Y in {t1:?}, total {:?}",
            reg.p(),
            base.len(),
            base.unidentifiable.len(),
            t.elapsed()
        );
        if std::env::var_os("SHOW").is_some() {
            for b in &base.params {
                let terms: Vec<String> = b
                    .combination
                    .iter()
                    .map(|(p, k)| format!("({:?})*{}", k.num.terms().len(), reg.params[*p].name))
                    .collect();
                println!("  {} = {}", b.name, terms.join(" + "));
            }
        }
    }
}
