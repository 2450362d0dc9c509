//! The recursive evaluation (Newton–Euler regressor in numbers, exact base parameters from
//! random rational states) against the closed forms, on every numeric robot of robots/ and on
//! published URDF chains.

use dyngen::model::numeric::{evaluate, Evaluation, Evaluator, State};
use dyngen::{Config, Robot, SymbolicModel};
use rand::{Rng, SeedableRng};

fn close(what: &str, a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "{what}: length");
    let scale = b.iter().fold(1e-12f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    assert!(err < 1e-10, "{what}: {a:?} vs {b:?} (relative {err:.1e})");
    err
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn compare(what: &str, r: &Robot, rng: &mut impl Rng) -> f64 {
    let rec = Evaluator::recursive(r).expect("numeric robot");
    let model = SymbolicModel::new(r);
    let params = r.param_values(&[]).expect("values");
    let n = r.n();
    let mut worst = 0.0f64;
    for k in 0..3 {
        let mut v = || {
            (0..n)
                .map(|_| rng.gen_range(-1.5..1.5))
                .collect::<Vec<f64>>()
        };
        let s = State {
            q: v(),
            qd: v(),
            qdd: v(),
        };
        let friction = k % 2 == 0;
        let a: Evaluation = rec.evaluate(&params, &s, friction).expect("recursive");
        let b: Evaluation = evaluate(r, &model, &params, &s, friction).expect("closed");
        for (name, x, y) in [
            ("tau", a.tau.clone(), b.tau.clone()),
            ("g", a.g.clone(), b.g.clone()),
            ("B", flat(&a.b), flat(&b.b)),
            ("C", flat(&a.c), flat(&b.c)),
            ("J", flat(&a.j), flat(&b.j)),
            ("pose", flat(&a.pose), flat(&b.pose)),
            ("Y", flat(&a.y), flat(&b.y)),
            ("pi", a.pi.clone(), b.pi.clone()),
            ("Yb", flat(&a.yb), flat(&b.yb)),
            ("pib", a.pib.clone(), b.pib.clone()),
        ] {
            worst = worst.max(close(&format!("{what}: {name}"), &x, &y));
        }
    }
    worst
}

#[test]
fn the_recursion_agrees_with_the_closed_forms_on_every_robot() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
    let mut seen = 0;
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("robots/")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("yaml" | "urdf")
            )
        })
        .collect();
    files.sort();
    for path in files {
        let r = Robot::from_file(&path, &Config::new()).expect("loads");
        if !dyngen::model::recursive::is_numeric(&r) {
            continue;
        }
        let worst = compare(&path.display().to_string(), &r, &mut rng);
        eprintln!("{}: worst relative difference {worst:.1e}", path.display());
        seen += 1;
    }
    assert!(seen >= 6, "numeric robots compared: {seen}");
}

#[test]
fn the_recursion_agrees_on_published_chains() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/urdf");
    if !std::path::Path::new(dir).exists() {
        eprintln!("{dir} is not here: skipped");
        return;
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for (file, tip) in [
        ("ur5_gripper.urdf", "tool0"),
        ("solo12.urdf", "FL_FOOT"),
        ("allegro_right_hand.urdf", "link_15.0_tip"),
    ] {
        let opts = {
            let mut conf = Config::new();
            conf.tip(tip);
            conf
        };
        let r = Robot::from_file(format!("{dir}/{file}"), &opts).expect("loads");
        let worst = compare(file, &r, &mut rng);
        eprintln!("{file} --tip {tip}: worst relative difference {worst:.1e}");
    }
}
