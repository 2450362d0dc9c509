//! The course's published formulas (../shared/course/dynamics.md) are the ground truth:
//! each is stated as text, parsed into the canonical normal form and compared exactly.

use dyngen::{Config, Poly, Robot, SymbolicModel};

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).expect("robot loads")
}

fn f(r: &Robot, s: &str) -> Poly {
    r.formula(s)
        .unwrap_or_else(|e| panic!("course formula `{s}` does not parse: {e:?}"))
}

#[test]
fn planar2_inertia_matrix() {
    let r = load("planar2");
    let m = SymbolicModel::new(&r);
    assert_eq!(
        m.b[0][0],
        f(&r, "m1*l1^2 + I1 + m2*(a1^2 + l2^2 + 2*a1*l2*c2) + I2")
    );
    assert_eq!(m.b[0][1], f(&r, "m2*(l2^2 + a1*l2*c2) + I2"));
    assert_eq!(m.b[1][0], m.b[0][1]);
    assert_eq!(m.b[1][1], f(&r, "m2*l2^2 + I2"));
}

#[test]
fn planar2_christoffel_and_c() {
    let r = load("planar2");
    let m = SymbolicModel::new(&r);
    let h = f(&r, "-m2*a1*l2*s2");
    let c = &m.christoffel;
    assert!(c[0][0][0].is_zero());
    assert_eq!(c[0][0][1], h);
    assert_eq!(c[0][1][0], h);
    assert_eq!(c[0][1][1], h);
    assert_eq!(c[1][0][0], -&h);
    assert!(c[1][0][1].is_zero() && c[1][1][0].is_zero() && c[1][1][1].is_zero());
    assert_eq!(m.c[0][0], f(&r, "-m2*a1*l2*s2*qd2"));
    assert_eq!(m.c[0][1], f(&r, "-m2*a1*l2*s2*(qd1 + qd2)"));
    assert_eq!(m.c[1][0], f(&r, "m2*a1*l2*s2*qd1"));
    assert!(m.c[1][1].is_zero());
}

#[test]
fn planar2_gravity_and_equations_of_motion() {
    let r = load("planar2");
    let m = SymbolicModel::new(&r);
    assert_eq!(m.g[0], f(&r, "(m1*l1 + m2*a1)*g*c1 + m2*g*l2*c12"));
    assert_eq!(m.g[1], f(&r, "m2*g*l2*c12"));
    let tau = m.tau(&r, false);
    assert_eq!(
        tau[0],
        f(
            &r,
            "(m1*l1^2 + I1 + m2*(a1^2 + l2^2 + 2*a1*l2*c2) + I2)*qdd1 + (m2*(l2^2 + a1*l2*c2) + I2)*qdd2 \
             - 2*m2*a1*l2*s2*qd1*qd2 - m2*a1*l2*s2*qd2^2 + (m1*l1 + m2*a1)*g*c1 + m2*g*l2*c12"
        )
    );
    assert_eq!(
        tau[1],
        f(&r, "(m2*(l2^2 + a1*l2*c2) + I2)*qdd1 + (m2*l2^2 + I2)*qdd2 + m2*a1*l2*s2*qd1^2 + m2*l2*g*c12")
    );
}

#[test]
fn cartesian2_model() {
    let r = load("cartesian2");
    let m = SymbolicModel::new(&r);
    assert_eq!(m.b[0][0], f(&r, "m1 + m2"));
    assert!(m.b[0][1].is_zero() && m.b[1][0].is_zero());
    assert_eq!(m.b[1][1], f(&r, "m2"));
    assert!(m.c.iter().flatten().all(Poly::is_zero));
    assert_eq!(m.g[0], f(&r, "(m1 + m2)*g"));
    assert!(m.g[1].is_zero());
    let tau = m.tau(&r, false);
    assert_eq!(tau[0], f(&r, "(m1 + m2)*qdd1 + (m1 + m2)*g"));
    assert_eq!(tau[1], f(&r, "m2*qdd2"));
}

#[test]
fn friction_terms_parse_back() {
    let r = load("puma560");
    let m = SymbolicModel::new(&r);
    let fr = &m.friction[1];
    let fv = r.links()[1].viscous().cloned().expect("declared");
    let fs = r.links()[1].coulomb().cloned().expect("declared");
    let text = &(&fv * &f(&r, "qd2")) + &(&fs * &f(&r, "sgn(qd2)"));
    assert_eq!(*fr, text);
    assert!(r.formula("sgn(qd9)").is_err());
}
