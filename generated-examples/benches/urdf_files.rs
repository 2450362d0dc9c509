//! Time of `print`, `eval` and `generate` (the library calls behind each subcommand: load,
//! derive, render / evaluate / emit) for the chains of the published URDF files in
//! ../shared/urdf/ that a user would pick (release).
//!
//! `cargo bench -p generated-examples --features bench --bench urdf_files`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dyngen::model::numeric::{Evaluator, State};
use dyngen::print::{render, render_steps, Format, Part, Printout};
use dyngen::{Config, Robot, SymbolicModel};
use std::hint::black_box;
use std::time::Duration;

/// (file, tip, root, label): every chain of `tests/tests/urdf_files.rs`.
const CHAINS: &[(&str, &str, Option<&str>, &str)] = &[
    ("pr2.urdf", "r_gripper_palm_link", None, "pr2_right_arm"),
    (
        "pr2.urdf",
        "l_gripper_palm_link",
        Some("torso_lift_link"),
        "pr2_left_arm_from_torso",
    ),
    ("romeo_small.urdf", "r_sole", None, "romeo_right_leg"),
    (
        "allegro_right_hand.urdf",
        "link_3.0_tip",
        None,
        "allegro_finger_0",
    ),
    (
        "allegro_right_hand.urdf",
        "link_15.0_tip",
        None,
        "allegro_thumb",
    ),
    ("solo12.urdf", "FL_FOOT", None, "solo12_front_left_leg"),
    ("solo12.urdf", "HR_FOOT", None, "solo12_hind_right_leg"),
    ("ur5_gripper.urdf", "tool0", None, "ur5"),
    (
        "bluevolta_bravo7_gripper.urdf",
        "bravo_finger_jaws_base_link",
        None,
        "bravo7",
    ),
    ("romeo_small.urdf", "l_wrist", None, "romeo_left_arm"),
    ("icub_reduced.urdf", "r_sole", None, "icub_right_leg"),
    (
        "icub_reduced.urdf",
        "l_hand",
        Some("chest"),
        "icub_left_arm_from_chest",
    ),
    (
        "tiago.urdf",
        "arm_tool_link",
        Some("torso_lift_link"),
        "tiago_arm_from_torso",
    ),
    ("tiago.urdf", "arm_tool_link", None, "tiago_arm"),
];

fn load(file: &str, tip: &str, root: Option<&str>) -> Robot {
    let path = format!("{}/../../shared/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let opts = {
        let mut conf = Config::new();
        conf.tip(tip);
        if let Some(x) = root.map(str::to_string) {
            conf.root(x);
        }
        conf
    };
    Robot::from_file(path, &opts).expect("loads")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("urdf_files");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(3));
    for &(file, tip, root, label) in CHAINS {
        let here = format!("{}/../../shared/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
        if !std::path::Path::new(&here).exists() {
            eprintln!("{here} is not here: skipped");
            continue;
        }
        // `print` as the CLI runs it: the computations of the long chains, the closed forms
        // of the others.
        g.bench_function(BenchmarkId::new("print", label), |b| {
            b.iter(|| {
                let r = load(file, tip, root);
                black_box(match Printout::of(&r, Part::MODEL) {
                    Printout::Steps => render_steps(&r, Part::MODEL, Format::Text).expect("prints"),
                    Printout::Closed(b) => {
                        let m = SymbolicModel::with_inertia(&r, b);
                        render(&r, &m, Part::MODEL, Format::Text).unwrap()
                    }
                })
            })
        });
        g.bench_function(BenchmarkId::new("eval", label), |b| {
            b.iter(|| {
                let r = load(file, tip, root);
                let p = r.param_values(&[]).expect("values");
                let s = State {
                    q: vec![0.1; r.dof()],
                    qd: vec![0.2; r.dof()],
                    qdd: vec![0.3; r.dof()],
                };
                black_box(
                    Evaluator::new(&r)
                        .evaluate(&p, &s, true)
                        .expect("evaluates"),
                )
            })
        });
        g.bench_function(BenchmarkId::new("generate", label), |b| {
            b.iter(|| {
                let r = load(file, tip, root);
                black_box(dyngen::codegen::generate(&r, &Default::default()).expect("generates"))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
