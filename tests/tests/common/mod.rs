//! Helpers shared by integration-test files (`mod common;`).

use dyngen::model::linsolve::Frac;
use dyngen::model::numeric::{Binding, State};
use dyngen::model::regressor::{BaseParams, Regressor};
use dyngen::{Poly, Robot};
use rand::Rng;

/// Numeric rank of Y stacked at random states, by SVD (the cross-check; the exact count does
/// not use it).
pub fn numeric_rank(r: &Robot, reg: &Regressor, rng: &mut impl Rng) -> usize {
    let mut params = r.param_values(&[]).expect("values");
    for p in r.params() {
        params
            .entry(p.var)
            .or_insert_with(|| rng.gen_range(0.5..2.0));
    }
    let (n, p) = (r.n(), reg.p());
    let samples = (3 * p).div_ceil(n).max(10);
    let mut rows = Vec::new();
    for _ in 0..samples {
        let mut s = || {
            (0..n)
                .map(|_| rng.gen_range(-2.0..2.0))
                .collect::<Vec<f64>>()
        };
        let st = State {
            q: s(),
            qd: s(),
            qdd: s(),
        };
        let bind = Binding::new(&reg.robot, &params, &st).expect("bind");
        for row in bind.eval_mat(&reg.y).expect("numeric Y") {
            rows.push(row);
        }
    }
    let m = nalgebra::DMatrix::from_fn(rows.len(), p, |i, j| rows[i][j]);
    let sv = m.svd(false, false).singular_values;
    let max = sv.iter().cloned().fold(0.0, f64::max);
    sv.iter().filter(|s| **s > max * 1e-9).count()
}

/// Y_b π_b ≡ τ exactly, and every regrouping relation column_p = Σ k_j column_j of `base`
/// holds as an identity in every row of Y (`what` names the robot in failures).
pub fn assert_base_form_exact(what: &str, reg: &Regressor, base: &BaseParams, tau: &[Poly]) {
    let pib = base.values(&reg.pi()).expect("polynomial base values");
    let ybpib: Vec<Poly> = base
        .yb
        .iter()
        .map(|row| row.iter().zip(&pib).map(|(y, p)| y * p).sum())
        .collect();
    assert_eq!(ybpib, tau, "{what}: Y_b π_b ≠ τ");
    for (p, list) in &base.regrouped {
        for (i, row) in reg.y.iter().enumerate() {
            let mut rhs = Frac::zero();
            for (j, k) in list {
                rhs = rhs.add(&k.mul(&Frac::from(row[*j].clone())));
            }
            assert!(
                rhs.sub(&Frac::from(row[*p].clone())).is_zero(),
                "{what}: regrouping of {} in row {i}",
                reg.params[*p].name
            );
        }
    }
}
