//! Linearity in the dynamic parameters: τ ≡ Y π, τ ≡ Y_b π_b, the base-parameter counts known
//! from the literature, the numeric rank of stacked regressors, and the course's π for the
//! planar arm "by inspection".

use crate::common;
use common::{assert_base_form_exact, numeric_rank};
use dyngen::model::linsolve::Frac;
use dyngen::model::regressor::{by_inspection, ParamKind, Regressor};
use dyngen::{Config, Poly, Robot, SymbolicModel};
use rand::SeedableRng;

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).expect("robot loads")
}

fn all_robots() -> Vec<Robot> {
    dyngen_tests::robot_paths()
        .iter()
        .map(|p| Robot::from_file(p, &Config::new()).expect("loads"))
        .collect()
}

#[test]
fn y_pi_and_yb_pib_reproduce_tau_for_every_robot() {
    for r in all_robots() {
        let model = SymbolicModel::new(&r);
        let tau = model.tau(&r, true);
        let reg = Regressor::new(&r);
        assert_eq!(reg.y_times(&reg.pi()), tau, "{}: Y π ≠ τ", r.name());
        let base = reg.base_params();
        assert_base_form_exact(r.name(), &reg, &base, &tau);
    }
}

#[test]
fn base_counts_match_numeric_rank_for_every_robot() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for r in all_robots() {
        let reg = Regressor::new(&r);
        let base = reg.base_params();
        let rank = numeric_rank(&r, &reg, &mut rng);
        eprintln!(
            "{}: {} base parameters of {}",
            r.name(),
            base.len(),
            reg.p()
        );
        assert_eq!(
            base.len(),
            rank,
            "{}: exact base count ≠ numeric rank",
            r.name()
        );
    }
}

fn without_motors_and_friction(r: Robot) -> Robot {
    r.rigid()
}

fn with_motors_and_friction(r: Robot) -> Robot {
    let mut set = Vec::new();
    for (i, l) in r.links().iter().enumerate() {
        if l.standard_param(ParamKind::IA).is_none() {
            set.push((i, ParamKind::IA, Poly::one()));
        }
        set.push((i, ParamKind::FV, Poly::one()));
        set.push((i, ParamKind::FS, Poly::one()));
    }
    r.with_standard_params(set)
}

#[test]
fn known_base_parameter_counts() {
    let count = |r: &Robot| {
        let reg = Regressor::new(r);
        (reg.base_params().len(), reg.p())
    };
    let puma = load("puma560");
    assert_eq!(
        count(&puma),
        (52, 78),
        "PUMA 560 with friction and rotor inertias"
    );
    assert_eq!(
        count(&without_motors_and_friction(puma)),
        (36, 60),
        "PUMA 560 inertial"
    );
    let rx90 = load("rx90");
    assert_eq!(count(&rx90), (40, 66), "RX-90 with rotor inertias");
    assert_eq!(
        count(&without_motors_and_friction(rx90.clone())),
        (36, 60),
        "RX-90 inertial"
    );
    assert_eq!(
        count(&with_motors_and_friction(rx90)),
        (52, 78),
        "RX-90 with friction and rotor inertias"
    );
    assert_eq!(
        count(&without_motors_and_friction(load("ur5"))),
        (36, 60),
        "UR5 inertial"
    );
    let planar = Robot::from_yaml(
        "planar-numeric.yaml",
        &std::fs::read_to_string(format!(
            "{}/../robots/planar2.yaml",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("planar2")
        .replace("a1: ~", "a1: 1")
        .replace("a2: ~", "a2: 0.8")
        .replace("g: ~", "g: 9.81"),
        &Config::new(),
    )
    .expect("loads");
    assert_eq!(count(&planar), (6, 20), "planar 2R with numeric lengths");
}

#[test]
fn planar2_by_inspection_is_the_courses_pi_and_y() {
    let r = load("planar2");
    let m = SymbolicModel::new(&r);
    let f = |s: &str| r.formula(s).expect("parses");
    let groups = by_inspection(&r, &m);
    let pi: Vec<Poly> = groups.iter().map(|g| g.value.clone()).collect();
    assert_eq!(
        pi,
        ["m1*l1", "I1 + m1*l1^2", "m2", "m2*l2", "I2 + m2*l2^2"]
            .map(f)
            .to_vec()
    );
    let y = |k: usize, i: usize| groups[k].column[i].clone();
    assert_eq!(y(0, 0), f("g*c1"));
    assert_eq!(y(1, 0), f("qdd1"));
    assert_eq!(y(2, 0), f("a1^2*qdd1 + a1*g*c1"));
    assert_eq!(
        y(3, 0),
        f("2*a1*c2*qdd1 + a1*c2*qdd2 - 2*a1*s2*qd1*qd2 - a1*s2*qd2^2 + g*c12")
    );
    assert_eq!(y(4, 0), f("qdd1 + qdd2"));
    for k in 0..3 {
        assert!(y(k, 1).is_zero(), "y2{} = 0", k + 1);
    }
    assert_eq!(y(3, 1), f("a1*c2*qdd1 + a1*s2*qd1^2 + g*c12"));
    assert_eq!(y(4, 1), f("qdd1 + qdd2"));
    // The five columns are dependent: column 3 = a1^2 column 2 + a1 column 1, so the minimal
    // set has 4 elements.
    let columns: Vec<Vec<Poly>> = groups.iter().map(|g| g.column.clone()).collect();
    let dep = dyngen::model::regressor::dependencies(&r, &columns);
    assert_eq!(dep.iter().filter(|d| d.is_none()).count(), 4);
    assert_eq!(
        dep[2],
        Some(vec![(0, Frac::from(f("a1"))), (1, Frac::from(f("a1^2")))])
    );
}

#[test]
fn standard_parameters_convert_back_to_the_description_exactly() {
    for r in all_robots() {
        let reg = Regressor::new(&r);
        let Some(pi) = reg
            .pi()
            .iter()
            .map(|p| p.as_constant())
            .collect::<Option<Vec<_>>>()
        else {
            continue; // symbolic descriptions: the inverse needs numbers
        };
        let data = reg.link_data(&pi).expect("length");
        for (l, d) in r.links().iter().zip(&data) {
            let q = |p: &Poly| p.as_constant().expect("numeric");
            assert_eq!(d.mass, q(l.mass()), "{}: mass", r.name());
            if !d.mass.is_zero() {
                let (com, inertia) = (l.com().expect("numeric"), l.inertia_com().expect("numeric"));
                for k in 0..3 {
                    assert_eq!(d.com[k], q(&com[k]), "{}: com", r.name());
                    for j in 0..3 {
                        assert_eq!(d.inertia[k][j], q(&inertia[k][j]), "{}: inertia", r.name());
                    }
                }
            }
            assert_eq!(d.viscous, l.viscous().map(q), "{}: viscous", r.name());
            assert_eq!(d.coulomb, l.coulomb().map(q), "{}: coulomb", r.name());
            assert_eq!(
                d.rotor,
                l.motor().map(|(im, kr)| q(&(kr * kr)) * q(im)),
                "{}: rotor",
                r.name()
            );
        }
        assert!(reg.link_data(&pi[1..]).is_err());
    }
}
