//! URDF input: the URDF versions of robots in robots/ give the same exact model as their DH
//! descriptions, agree with the independent f64 reference, and bad files are reported with
//! file:line:col.

use dyngen::numeric::{Binding, State};
use dyngen::regressor::Regressor;
use dyngen::{LoadOptions, Model, Robot};
use dyngen_tests::{rel_err, urdf_paths, RefRobot};
use rand::{Rng, SeedableRng};

fn robots_dir() -> std::path::PathBuf {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots")).to_path_buf()
}

fn load(name: &str) -> Robot {
    Robot::from_file(robots_dir().join(name), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// B, C, g, friction and τ (and Y π) of the URDF are canonically equal to the DH description's.
fn same_model(yaml: &str, urdf: &str) {
    let (ry, ru) = (load(yaml), load(urdf));
    assert_eq!(ry.n(), ru.n());
    let (my, mu) = (Model::new(&ry), Model::new(&ru));
    for i in 0..ry.n() {
        for j in 0..ry.n() {
            assert!(my.b[i][j] == mu.b[i][j], "{urdf}: b{}{} differs", i + 1, j + 1);
            assert!(my.c[i][j] == mu.c[i][j], "{urdf}: C{}{} differs", i + 1, j + 1);
        }
        assert!(my.g[i] == mu.g[i], "{urdf}: g{} differs", i + 1);
        assert!(my.friction[i] == mu.friction[i], "{urdf}: friction{} differs", i + 1);
    }
    assert_eq!(my.tau(&ry, true), mu.tau(&ru, true), "{urdf}: tau differs");
    assert_eq!(my.kinetic, mu.kinetic, "{urdf}: T differs");
    // The regressor of the URDF (standard parameters in its own link frames) gives the same τ.
    let yu = Regressor::new(&ru);
    assert_eq!(yu.y_times(&yu.pi()), mu.tau(&ru, true), "{urdf}: Y π ≠ τ");
    let (by, bu) = (Regressor::new(&ry).base_params(), yu.base_params());
    assert_eq!(by.len(), bu.len(), "{urdf}: number of base parameters");
}

#[test]
fn puma560_urdf_is_the_dh_model() {
    same_model("puma560.yaml", "puma560.urdf");
}
