//! Descriptions written the way outside users write them (not in `robots/`), which broke
//! dyngen before being fixed here.

use crate::common;
use common::{assert_base_form_exact, numeric_rank};
use dyngen::model::regressor::Regressor;
use dyngen::{Config, Robot, SymbolicModel};
use rand::SeedableRng;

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
    let r = Robot::from_yaml("oblique.yaml", OBLIQUE, &Config::new()).expect("loads");
    let reg = Regressor::new(&r);
    let base = reg.base_params();
    assert_eq!(
        base.len(),
        numeric_rank(&r, &reg, &mut rand::rngs::StdRng::seed_from_u64(3)),
        "base count ≠ numeric rank"
    );
    let tau = SymbolicModel::new(&r).tau(&r, true);
    assert_base_form_exact("oblique.yaml", &reg, &base, &tau);
}

/// A joint limit of exactly 180° is π in the generated `QD_MAX`: `clippy::approx_constant`
/// (deny by default) rejected the downstream crate under `cargo clippy -- -D warnings`, as
/// the limit constants lacked the allow every other generated item has.
#[test]
fn limit_constants_allow_approx_constant() {
    let text = "\
name: half_turn
dh: standard
gravity: [0, 0, -9.81]
links:
  - joint: revolute
    a: 0.3
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [-0.15, 0, 0]
    inertia: [0.001, 0.01, 0.01, 0, 0, 0]
    limits: {lower: -180deg, upper: 180deg, velocity: 180deg, effort: 3.14159}
";
    let r = Robot::from_yaml("half_turn.yaml", text, &Config::new()).expect("loads");
    let src = dyngen::codegen::generate(&r, &dyngen::Config::new()).expect("source");
    for name in ["Q_MIN", "Q_MAX", "QD_MAX", "TAU_MAX"] {
        let at = src
            .find(&format!("pub const {name}"))
            .expect("constant emitted");
        let attrs = &src[src[..at].rfind("#[allow(").expect("an allow")..at];
        assert!(
            attrs.contains("clippy::approx_constant"),
            "{name} lacks clippy::approx_constant: {attrs}"
        );
    }
}

/// A robot named like a Rust keyword: the error had no hint (and came only after the whole
/// model was lowered); it now says how to name the module instead.
#[test]
fn a_keyword_robot_name_says_how_to_name_the_module() {
    let text = "\
name: fn
dh: standard
gravity: [0, 0, -9.81]
links:
  - {joint: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.15, 0, 0], inertia: [0.001, 0.01, 0.01, 0, 0, 0]}
";
    let r = Robot::from_yaml("fn.yaml", text, &Config::new()).expect("loads");
    let e = dyngen::codegen::generate(&r, &dyngen::Config::new())
        .expect_err("`fn` cannot name a module")
        .to_string();
    for want in ["`fn`", "keyword", "`Config::module(\"NAME\")`"] {
        assert!(e.contains(want), "lacks `{want}`: {e}");
    }
    // The command line and the macro get their own spelling of the setting.
    for (face, want) in [
        (dyngen::Face::Cli, "`--module NAME`"),
        (dyngen::Face::Macro, "`module = NAME`"),
    ] {
        let opts = {
            let mut conf = Config::new();
            conf.face(face);
            conf
        };
        let e = dyngen::codegen::generate(&r, &opts)
            .expect_err("fails")
            .to_string();
        assert!(e.contains(want), "lacks `{want}`: {e}");
    }
    let opts = {
        let mut conf = Config::new();
        conf.module("fn_arm");
        conf
    };
    let src = dyngen::codegen::generate(&r, &opts).expect("generates under another name");
    assert!(src.contains("pub mod fn_arm"));
}

/// A revolute joint with a θ offset: `Trig::new` called `::libm::sincos((q[0] + 0.25))`,
/// which `cargo clippy -- -D warnings` rejects (clippy::double_parens) in a crate that
/// includes the module written by `Config::write_to_out_dir` or `dyngen generate` (the macro's output is
/// not linted).
#[test]
fn trig_of_an_offset_joint_has_no_double_parentheses() {
    let text = "\
name: offset
dh: standard
gravity: [0, 0, -9.81]
links:
  - {joint: revolute, a: 0.3, alpha: 0, d: 0, theta: 0.25, mass: 1, com: [-0.15, 0, 0], inertia: [0.001, 0.01, 0.01, 0, 0, 0]}
  - {joint: revolute, a: 0.2, alpha: 0, d: 0, theta: -0.5, mass: 1, com: [-0.1, 0, 0], inertia: [0.001, 0.01, 0.01, 0, 0, 0]}
";
    let r = Robot::from_yaml("offset.yaml", text, &Config::new()).expect("loads");
    use dyngen::codegen::{Math, Scalar};
    use dyngen::Config;
    for (math, scalar) in [
        (Math::Libm, Scalar::F64),
        (Math::Libm, Scalar::F32),
        (Math::Std, Scalar::F64),
    ] {
        let opts = {
            let mut conf = Config::new();
            conf.math(math);
            conf.scalar(scalar);
            conf
        };
        let src = dyngen::codegen::generate(&r, &opts).expect("source");
        let new = &src[src.find("pub fn new").expect("Trig::new")..];
        let new = &new[..new.find("q: *q").expect("constructor")];
        // (An f64 module on std puts its angles together into `sin_cos_all`, defined in
        // `new`.)
        let new = new.find("let (sv, cv)").map_or(new, |k| &new[k..]);
        assert!(!new.contains("(("), "double parentheses in\n{new}");
        assert!(new.contains("0.25") && new.contains("0.5"), "{new}");
        if scalar == Scalar::F64 && math == Math::Std {
            assert!(
                new.contains("sin_cos_all([q[0] + 0.25, q[1] - 0.5])"),
                "{new}"
            );
        }
    }
}

/// A URDF joint along `1 1 0` is normalised through two exact angle pairs; its regrouping
/// coefficients are quotients (a sine of an axis angle divides them), so no polynomial
/// combination exists and the rational-function elimination overflowed (the same panic).
#[test]
fn base_parameters_of_an_oblique_urdf_axis() {
    let urdf = r#"<?xml version="1.0"?>
<robot name="arm3">
  <link name="world"/>
  <joint name="j1" type="revolute">
    <parent link="world"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.01 0 0.05"/><mass value="2.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.05 0.1" rpy="0.2 0 0"/>
    <axis xyz="1 1 0"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0" rpy="0 0.1 0"/><mass value="1.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
  </link>
</robot>
"#;
    let r = Robot::from_urdf("arm3.urdf", urdf, &Config::new()).expect("loads");
    let reg = Regressor::new(&r);
    let base = reg.base_params();
    assert_eq!(base.len(), 12, "base parameters");
    assert_eq!(
        base.len(),
        numeric_rank(&r, &reg, &mut rand::rngs::StdRng::seed_from_u64(3)),
        "base count ≠ numeric rank"
    );
    assert!(!base.regrouped.is_empty());
    let tau = SymbolicModel::new(&r).tau(&r, true);
    assert_base_form_exact("arm3.urdf", &reg, &base, &tau);
}
