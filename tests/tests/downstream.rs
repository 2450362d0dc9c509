//! Descriptions written the way outside users write them (not in `robots/`), which broke
//! dyngen before being fixed here.

use dyngen::linsolve::Frac;
use dyngen::regressor::Regressor;
use dyngen::{LoadOptions, Model, Poly, Robot};

/// A general joint placement with a generic constant angle (an exact (cos, sin) pair) and
/// an exact oblique axis on one link: the base-parameter elimination over rational functions
/// of the pair's symbols overflowed a monomial exponent (a panic in `dyngen eval`, `dyngen
/// generate` and `dynamics!`).
const OBLIQUE: &str = "\
name: oblique
gravity: [0, -9.81, 0]
links:
  - joint: revolute
    origin: {xyz: [0, 0.3, 0], rpy: [-pi/2, 0, 0]}
    mass: 3
    com: [0.05, 0.0, 0.1]
    inertia: [0.03, 0.03, 0.01, 0.001, 0, 0]
  - joint: revolute
    origin: {xyz: [0.1, 0, 0.2], rpy: [0.3, -0.2, 0.5]}
    axis: [0.6, 0.8, 0]
    mass: 2
    com: [0.2, 0.02, 0]
    inertia: [0.005, 0.02, 0.02, 0, 0, 0]
  - joint: prismatic
    origin: {xyz: [0.4, 0, 0]}
    axis: [1, 0, 0]
    mass: 1
    com: [-0.05, 0, 0.01]
    inertia: [0.001, 0.004, 0.004, 0, 0, 0]
  - joint: revolute
    origin: {xyz: [0, 0, 0.05], rpy: [0, pi/2, 0]}
    axis: [0, 1, 0]
    mass: 0.5
    com: [0, 0.02, 0.03]
    inertia: [0.0005, 0.0004, 0.0003, 0, 0.00001, 0]
";

#[test]
fn base_parameters_of_a_generic_angle_with_an_oblique_axis() {
    let r = Robot::from_yaml("oblique.yaml", OBLIQUE, &LoadOptions::default()).expect("loads");
    let reg = Regressor::new(&r);
    let base = reg.base_params();
    let tau = Model::new(&r).tau(&r, true);
    let pib = base.values(&reg.pi()).expect("polynomial base values");
    let ybpib: Vec<Poly> = base
        .yb
        .iter()
        .map(|row| row.iter().zip(&pib).map(|(y, p)| y * p).sum())
        .collect();
    assert_eq!(ybpib, tau, "Y_b π_b ≠ τ");
    for (p, list) in &base.regrouped {
        for (i, row) in reg.y.iter().enumerate() {
            let mut rhs = Frac::zero();
            for (j, k) in list {
                rhs = rhs.add(&k.mul(&Frac::from(row[*j].clone())));
            }
            assert_eq!(
                Frac::from(row[*p].clone()),
                rhs,
                "regrouping of column {p}, row {i}"
            );
        }
    }
}

