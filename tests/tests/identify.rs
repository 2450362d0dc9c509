//! Least-squares identification of the base parameters (course §21): torques generated from
//! known parameters on an exciting trajectory are identified back (exactly up to rounding
//! without noise, statistically consistently with 1 % noise); poorly exciting data are
//! reported; malformed CSV data are rejected with their location.

use dyngen::identify::{
    excitation_samples, identify, read_samples_csv, write_samples_csv, Excitation, Identification,
    Identifier, Sample,
};
use dyngen::model::numeric::{Binding, State};
use dyngen::model::regressor::Regressor;
use dyngen::{Config, Error, Robot, SymbolicModel};

fn load(name: &str) -> Robot {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    Robot::from_file(path, &Config::new()).expect("robot loads")
}

/// robots/planar2.yaml with its free symbols (`name: ~`) given numbers; `keep_free` stay `~`.
fn planar2_numeric(keep_free: &[&str]) -> Robot {
    let path = format!("{}/../robots/planar2.yaml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("planar2.yaml");
    let values = [
        ("a1", "1"),
        ("a2", "0.8"),
        ("l1", "0.5"),
        ("l2", "0.35"),
        ("m1", "2"),
        ("m2", "1.5"),
        ("I1", "0.12"),
        ("I2", "0.05"),
        ("g", "9.81"),
    ];
    let mut out = String::new();
    let mut given = 0;
    for line in text.lines() {
        let mut line = line.to_string();
        for (name, v) in values {
            if line.trim() == format!("{name}: ~") && !keep_free.contains(&name) {
                line = line.replace('~', v);
                given += 1;
            }
        }
        out.push_str(&line);
        out.push('\n');
        // Only I_zz enters the planar motion; whatever the file gives for the other moments,
        // do not ask them to form a 3-D rigid body.
        if let Some(rest) = line.strip_suffix(line.trim_start()) {
            if line.trim_start().starts_with("inertia:") {
                out.push_str(&format!("{rest}inertia_check: false\n"));
            }
        }
    }
    assert_eq!(
        given,
        values.len() - keep_free.len(),
        "planar2.yaml: `name: ~` lines"
    );
    Robot::from_yaml("planar2-numeric.yaml", &out, &Config::new()).expect("loads")
}

/// The true base parameters π_b = K π, exact from the description, then as numbers.
fn true_pib(robot: &Robot) -> Vec<f64> {
    let reg = Regressor::new(robot);
    let exact = reg
        .base_params()
        .values(&reg.pi())
        .expect("polynomial base values");
    exact
        .iter()
        .map(|p| {
            assert!(
                p.vars().is_empty(),
                "π_b of a numeric robot is a number: {p:?}"
            );
            p.eval(&mut |_| f64::NAN)
        })
        .collect()
}

/// |π̂_j − π_j| / max(|π_j|, 1e-6·max|π|), largest over j.
fn max_rel_err(est: &[f64], truth: &[f64]) -> f64 {
    let scale = 1e-6 * truth.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    est.iter()
        .zip(truth)
        .map(|(e, t)| (e - t).abs() / t.abs().max(scale))
        .fold(0.0, f64::max)
}

fn rich() -> Excitation {
    Excitation::default()
}

/// Faster and wider than the default, for the noisy test: inertial torques well above 1 %
/// of the (gravity- and friction-dominated) torque RMS.
fn richer() -> Excitation {
    Excitation {
        harmonics: 5,
        base_freq_hz: 0.2,
        amplitude: 1.0,
        seed: 1,
    }
}

#[test]
fn noiseless_torques_are_identified_back_exactly() {
    for (robot, duration, rate) in [
        (load("puma560"), 20.0, 10.0),
        (planar2_numeric(&[]), 10.0, 10.0),
    ] {
        let samples = excitation_samples(&robot, &rich(), duration, rate, 0.0).expect("samples");
        let id = identify(&robot, &samples).expect("identifies");
        let truth = true_pib(&robot);
        let err = max_rel_err(&id.pib, &truth);
        eprintln!(
            "{}: {} samples, {} base parameters, cond {:.3e}, residual {:.3e}, max rel err {err:.3e}",
            robot.name(),
            samples.len(),
            id.pib.len(),
            id.cond,
            id.residual
        );
        assert_eq!(id.names.len(), truth.len());
        assert!(
            id.warnings.is_empty(),
            "{}: {:?}",
            robot.name(),
            id.warnings
        );
        assert!(err <= 1e-8, "{}: max relative error {err:e}", robot.name());
        assert!(id.std_err.iter().all(|s| s.is_finite()));
    }
    // The PUMA 560 with friction and rotor inertias has 52 base parameters.
    let puma = load("puma560");
    let samples = excitation_samples(&puma, &rich(), 3.0, 10.0, 0.0).expect("samples");
    assert_eq!(
        identify(&puma, &samples).expect("identifies").names.len(),
        52
    );
}

/// ‖Ȳ_b π̂ − τ̄_true‖ / ‖τ̄_true‖.
fn prediction_error(ident: &Identifier, id: &Identification, clean: &[Sample]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for s in clean {
        let yb = ident.yb_at(&s.q, &s.qd, &s.qdd).expect("Y_b");
        for (row, t) in yb.iter().zip(&s.tau) {
            let pred: f64 = row.iter().zip(&id.pib).map(|(y, p)| y * p).sum();
            num += (pred - t) * (pred - t);
            den += t * t;
        }
    }
    (num / den).sqrt()
}

#[test]
fn one_percent_noise_gives_consistent_estimates() {
    for (robot, duration, rate, min_well) in [
        (load("puma560"), 20.0, 10.0, 6),
        (planar2_numeric(&[]), 20.0, 20.0, 4),
    ] {
        let clean = excitation_samples(&robot, &richer(), duration, rate, 0.0).expect("samples");
        let noisy = excitation_samples(&robot, &richer(), duration, rate, 0.01).expect("samples");
        // Same trajectory, only the torques differ.
        assert!(clean
            .iter()
            .zip(&noisy)
            .all(|(a, b)| a.q == b.q && a.qdd == b.qdd));
        assert!(clean.iter().zip(&noisy).any(|(a, b)| a.tau != b.tau));
        let ident = Identifier::new(&robot, &[]).expect("identifier");
        let id = ident.identify(&noisy).expect("identifies");
        let truth = true_pib(&robot);
        assert!(id.warnings.is_empty(), "{:?}", id.warnings);

        // 1. The identified model predicts the noiseless torques to well within the noise.
        let pred = prediction_error(&ident, &id, &clean);
        // 2. Every estimate lies within 5 standard errors of the truth (the pooled σ̂ of
        //    ordinary least squares with per-joint noise levels: 5σ leaves room for that).
        let z: Vec<f64> = (0..truth.len())
            .map(|j| (id.pib[j] - truth[j]).abs() / id.std_err[j])
            .collect();
        let zmax = z.iter().copied().fold(0.0, f64::max);
        //    … and the standard errors are not inflated either: mean z² ≈ 1.
        let z2 = z.iter().map(|z| z * z).sum::<f64>() / z.len() as f64;
        // 3. Well-excited parameters (std_err ≤ 0.5 % of the value) are within 3 %.
        let well: Vec<usize> = (0..truth.len())
            .filter(|&j| id.std_err[j] <= 1e-2 * truth[j].abs())
            .collect();
        let well_err = well
            .iter()
            .map(|&j| (id.pib[j] - truth[j]).abs() / truth[j].abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: 1 % noise, {} samples: cond {:.3e}, prediction error {:.3e}, max |error|/std_err {zmax:.2}, mean z² {z2:.2}, \
             {} well-excited parameters with max rel err {well_err:.3e}",
            robot.name(),
            noisy.len(),
            id.cond,
            pred,
            well.len()
        );
        for j in 0..truth.len() {
            eprintln!(
                "  {:8} true {:+.6e} est {:+.6e} std_err {:.3e} z {:.2}",
                id.names[j], truth[j], id.pib[j], id.std_err[j], z[j]
            );
        }
        assert!(pred < 5e-3, "{}: prediction error {pred:e}", robot.name());
        assert!(
            zmax < 5.0,
            "{}: an estimate is {zmax} std_err off",
            robot.name()
        );
        assert!(
            (0.25..4.0).contains(&z2),
            "{}: mean z² = {z2}",
            robot.name()
        );
        assert!(
            well.len() >= min_well,
            "{}: only {} well-excited",
            robot.name(),
            well.len()
        );
        assert!(
            well_err < 0.03,
            "{}: well-excited error {well_err}",
            robot.name()
        );
    }
}

#[test]
fn constant_configuration_is_reported_as_poorly_exciting() {
    let robot = planar2_numeric(&[]);
    let still = Excitation {
        amplitude: 0.0,
        ..rich()
    };
    let samples = excitation_samples(&robot, &still, 5.0, 10.0, 0.0).expect("samples");
    assert!(samples.iter().all(|s| s.q == samples[0].q));
    let id = identify(&robot, &samples).expect("still returns an estimate");
    eprintln!(
        "planar2 at rest: cond {:e}, warnings {:?}",
        id.cond, id.warnings
    );
    assert_eq!(id.warnings.len(), 1);
    assert!(id.warnings[0].contains("condition"), "{}", id.warnings[0]);
    assert!(id.std_err.iter().any(|s| s.is_infinite()));
    // The torques are still reproduced (gravity only, at one configuration).
    assert!(id.residual < 1e-9, "residual {}", id.residual);
    let json = serde_json::to_value(&id).expect("json");
    assert!(json["std_err"]
        .as_array()
        .expect("array")
        .iter()
        .any(|x| x.is_null()));
}

#[test]
fn tiny_motion_is_reported_as_ill_conditioned() {
    // Full rank, but barely: with |q − q0| ≤ 1e-8 rad the velocity and acceleration columns
    // are tiny next to the gravity columns, which themselves hardly change (κ ∝ 1/amplitude:
    // 4.4e7 at 1e-6 rad, without warning).
    let robot = planar2_numeric(&[]);
    let tiny = Excitation {
        amplitude: 1e-8,
        ..rich()
    };
    let samples = excitation_samples(&robot, &tiny, 10.0, 10.0, 0.0).expect("samples");
    let id = identify(&robot, &samples).expect("still returns an estimate");
    eprintln!(
        "planar2, amplitude 1e-8: cond {:e}, warnings {:?}",
        id.cond, id.warnings
    );
    assert!(id.cond > 1e8 && id.cond < 1e12, "cond {}", id.cond);
    assert_eq!(id.warnings.len(), 1);
    assert!(
        id.warnings[0].contains("condition number of Ȳ_b is 4.4"),
        "{}",
        id.warnings[0]
    );
    assert!(id.std_err.iter().all(|s| s.is_finite()));
    // The data are still fitted to rounding; the parameters are not pinned down (with κ ≈ 4e9
    // the rounding of the noiseless torques alone moves them by about 1 %).
    let norm = samples
        .iter()
        .flat_map(|s| &s.tau)
        .map(|t| t * t)
        .sum::<f64>()
        .sqrt();
    assert!(
        id.residual < 1e-12 * norm,
        "residual {} of {norm}",
        id.residual
    );
}

#[test]
fn one_joint_moving_is_reported_as_poorly_exciting() {
    let robot = load("puma560");
    let model = SymbolicModel::new(&robot);
    let tau = model.tau(&robot, true);
    let params = robot.param_values(&[]).expect("values");
    let mut samples = excitation_samples(&robot, &rich(), 20.0, 10.0, 0.0).expect("samples");
    for s in &mut samples {
        for i in 1..6 {
            s.q[i] = 0.3;
            s.qd[i] = 0.0;
            s.qdd[i] = 0.0;
        }
        let st = State {
            q: s.q.clone(),
            qd: s.qd.clone(),
            qdd: s.qdd.clone(),
        };
        s.tau = Binding::new(&robot, &params, &st)
            .expect("bind")
            .eval_vec(&tau)
            .expect("τ");
    }
    let id = identify(&robot, &samples).expect("still returns an estimate");
    eprintln!(
        "puma560, joint 1 only: cond {:e}, warnings {:?}",
        id.cond, id.warnings
    );
    assert_eq!(id.warnings.len(), 1);
    assert!(id.warnings[0].contains("condition"), "{}", id.warnings[0]);
    assert!(id.warnings[0].contains("rank"), "{}", id.warnings[0]);
}

#[test]
fn identification_json_has_the_documented_keys() {
    let robot = planar2_numeric(&[]);
    let samples = excitation_samples(&robot, &rich(), 10.0, 5.0, 0.01).expect("samples");
    let id = identify(&robot, &samples).expect("identifies");
    let json = serde_json::to_value(&id).expect("json");
    let obj = json.as_object().expect("object");
    for key in ["names", "pib", "std_err", "cond", "residual"] {
        assert!(obj.contains_key(key), "missing {key}");
    }
    assert_eq!(obj["names"].as_array().expect("names").len(), id.pib.len());
    assert!(obj["cond"].as_f64().expect("finite cond") >= 1.0);
}

#[test]
fn csv_round_trips_exactly() {
    let robot = planar2_numeric(&[]);
    let samples = excitation_samples(&robot, &rich(), 2.0, 7.0, 0.01).expect("samples");
    let text = write_samples_csv(&samples, 2);
    assert!(text.starts_with("q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n"));
    let back = read_samples_csv("s.csv", &text, 2).expect("reads back");
    assert_eq!(back, samples);
    // Whitespace around names and cells, CRLF line ends and blank lines are fine.
    let spaced = " q1 , q2,qd1,qd2 ,qdd1,qdd2,tau1,tau2\r\n\r\n1, 2 ,3,4,5,6,7,8\r\n";
    let s = read_samples_csv("s.csv", spaced, 2).expect("reads");
    assert_eq!(
        s,
        vec![Sample {
            q: vec![1.0, 2.0],
            qd: vec![3.0, 4.0],
            qdd: vec![5.0, 6.0],
            tau: vec![7.0, 8.0]
        }]
    );
}

fn input_error(e: Error) -> dyngen::Diagnostic {
    match e {
        Error::Input(d) => *d,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn csv_errors_are_located() {
    // Wrong header: names the expected one.
    let e =
        input_error(read_samples_csv("s.csv", "q1,q2,qd1,qd2,qdd1,qdd2,tau1\n", 2).unwrap_err());
    let msg = e.to_string();
    assert!(msg.contains("q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2"), "{msg}");
    assert!(msg.starts_with("s.csv:1:"), "{msg}");
    let e = input_error(
        read_samples_csv("s.csv", "q1,qd1,q2,qd2,qdd1,qdd2,tau1,tau2\n", 2).unwrap_err(),
    );
    assert!(e.to_string().starts_with("s.csv:1:4: "), "{e}");
    assert!(e.to_string().contains("`qd1`, not `q2`"), "{e}");
    // Empty file.
    assert!(read_samples_csv("s.csv", "", 1)
        .unwrap_err()
        .to_string()
        .contains("q1,qd1,qdd1,tau1"));
    // NaN and garbage cells: file:line:col of the cell.
    let text = "q1,qd1,qdd1,tau1\n0,1,2,3\n0, 1,NaN,3\n";
    let e = input_error(read_samples_csv("s.csv", text, 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:3:6");
    assert!(
        e.message.contains("`NaN`") && e.message.contains("qdd1"),
        "{e}"
    );
    let e = input_error(read_samples_csv("s.csv", "q1,qd1,qdd1,tau1\n0,1,2,inf\n", 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:2:7");
    let e = input_error(read_samples_csv("s.csv", "q1,qd1,qdd1,tau1\n0,x1,2,3\n", 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:2:3");
    assert!(e.message.contains("not a number"), "{e}");
    let e = input_error(read_samples_csv("s.csv", "q1,qd1,qdd1,tau1\n0,1,,3\n", 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:2:5");
    // Wrong number of cells.
    let e = input_error(read_samples_csv("s.csv", "q1,qd1,qdd1,tau1\n0,1,2\n", 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:2:6");
    assert!(
        e.message.contains("3 cells") && e.message.contains('4'),
        "{e}"
    );
    let e = input_error(read_samples_csv("s.csv", "q1,qd1,qdd1,tau1\n0,1,2,3,4\n", 1).unwrap_err());
    assert_eq!(e.location(), "s.csv:2:9");
}

#[test]
fn bad_sample_sets_are_rejected() {
    let robot = planar2_numeric(&[]);
    let ident = Identifier::new(&robot, &[]).expect("identifier");
    let pb = ident.base().len();
    // Too few samples: n·N must exceed p_b; the message says how many are needed.
    let need = ident.min_samples();
    assert!(2 * need > pb && 2 * (need - 1) <= pb);
    let samples = excitation_samples(&robot, &rich(), 1.0, need as f64, 0.0).expect("samples");
    assert_eq!(samples.len(), need);
    assert!(ident.identify(&samples).is_ok());
    let text = write_samples_csv(&samples[..need - 1], 2);
    let few = read_samples_csv("few.csv", &text, 2).expect("reads");
    let msg = ident.identify(&few).unwrap_err().to_string();
    assert!(
        msg.contains("too few samples") && msg.contains(&format!("at least {need} samples")),
        "{msg}"
    );
    assert!(identify(&robot, &[])
        .unwrap_err()
        .to_string()
        .contains("too few samples"));
    // Wrong lengths and non-finite values.
    let mut bad = samples.clone();
    bad[1].qd.pop();
    let msg = ident.identify(&bad).unwrap_err().to_string();
    assert!(msg.contains("sample 2") && msg.contains("`qd`"), "{msg}");
    let mut bad = samples.clone();
    bad[2].tau[1] = f64::NAN;
    let msg = ident.identify(&bad).unwrap_err().to_string();
    assert!(msg.contains("sample 3") && msg.contains("tau2"), "{msg}");
    let mut bad = samples;
    bad[0].q[0] = f64::INFINITY;
    assert!(ident.identify(&bad).is_err());
    // Absurd excitation settings.
    for (ex, d, r, nz) in [
        (
            Excitation {
                harmonics: 0,
                ..rich()
            },
            1.0,
            10.0,
            0.0,
        ),
        (
            Excitation {
                base_freq_hz: 0.0,
                ..rich()
            },
            1.0,
            10.0,
            0.0,
        ),
        (
            Excitation {
                amplitude: f64::NAN,
                ..rich()
            },
            1.0,
            10.0,
            0.0,
        ),
        (rich(), -1.0, 10.0, 0.0),
        (rich(), 1.0, f64::INFINITY, 0.0),
        (rich(), 1.0, 10.0, -0.1),
        (rich(), 1e300, 1e300, 0.0),
        (rich(), 0.01, 1.0, 0.0),
    ] {
        assert!(excitation_samples(&robot, &ex, d, r, nz).is_err());
    }
}

#[test]
fn a_kinematic_symbol_without_value_is_named() {
    let robot = planar2_numeric(&["a1"]);
    let e = identify(&robot, &[]).unwrap_err();
    assert!(matches!(&e, Error::Unbound(name) if name == "a1"), "{e}");
    // A free dynamic parameter does not matter for identification (it is what is identified),
    // but torques cannot be generated without it.
    let robot = planar2_numeric(&["m2"]);
    let ident = Identifier::new(&robot, &[]).expect("m2 is not needed");
    assert!(!ident.base().is_empty());
    let e = excitation_samples(&robot, &rich(), 1.0, 10.0, 0.0).unwrap_err();
    assert!(matches!(&e, Error::Unbound(name) if name == "m2"), "{e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// Whatever the text, reading and identifying return a value or an error, never panic.
    #[test]
    fn arbitrary_csv_never_panics(body in "[0-9eE.,+\\- \\tNaifnx\\n]{0,200}", header in proptest::bool::ANY) {
        let text = if header { format!("q1,qd1,qdd1,tau1\n{body}") } else { body };
        if let Ok(samples) = read_samples_csv("fuzz.csv", &text, 1) {
            let _ = identify(&pendulum(), &samples);
        }
    }
}

fn pendulum() -> Robot {
    let yaml = "name: pendulum\ndh: standard\ngravity: [0, -9.81, 0]\nlinks:\n  - { joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 2, com: [-0.5, 0, 0], inertia: [0, 0.1, 0.1, 0, 0, 0] }\n";
    Robot::from_yaml("pendulum.yaml", yaml, &Config::new()).expect("loads")
}

/// The streaming solver (rows folded block by block into a QR factorisation, then an SVD of
/// R) gives the dense one's answer (the whole stacked Ȳ_b and its SVD): same names and
/// warnings, estimates, standard errors, condition number and residual to rounding, on noisy
/// PUMA 560 data spanning several blocks, on rank-deficient data and on too few samples.
#[test]
fn streaming_matches_the_dense_solution() {
    let close = |a: f64, b: f64, tol: f64, what: &str| {
        assert!(
            (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300),
            "{what}: streaming {a:e}, dense {b:e}"
        );
    };
    let puma = load("puma560");
    let still = Excitation {
        amplitude: 0.0,
        ..rich()
    };
    for (robot, ex, duration, rate, noise) in [
        (&puma, richer(), 40.0, 10.0, 0.01),
        (&puma, rich(), 20.0, 10.0, 0.0),
        (&planar2_numeric(&[]), still, 5.0, 10.0, 0.0),
    ] {
        let samples = excitation_samples(robot, &ex, duration, rate, noise).expect("samples");
        let ident = Identifier::new(robot, &[]).expect("identifier");
        let s = ident.identify(&samples).expect("streaming");
        let d = ident.identify_dense(&samples).expect("dense");
        eprintln!(
            "{}: {} rows, cond {:.3e} / {:.3e}, residual {:.6e} / {:.6e}",
            robot.name(),
            samples.len() * robot.n(),
            s.cond,
            d.cond,
            s.residual,
            d.residual
        );
        assert_eq!(s.names, d.names);
        assert_eq!(
            s.warnings.len(),
            d.warnings.len(),
            "{:?} / {:?}",
            s.warnings,
            d.warnings
        );
        if s.cond.is_finite() && s.cond < 1e8 {
            close(s.cond, d.cond, 1e-9, "cond");
            if noise > 0.0 {
                close(s.residual, d.residual, 1e-9, "residual");
                for (a, b) in s.std_err.iter().zip(&d.std_err) {
                    close(*a, *b, 1e-7, "std_err");
                }
            } else {
                assert!(s.residual < 1e-8 && d.residual < 1e-8);
            }
            let scale = d.pib.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, (a, b)) in s.pib.iter().zip(&d.pib).enumerate() {
                assert!((a - b).abs() <= 1e-8 * scale, "{}: {a} / {b}", s.names[k]);
            }
        } else {
            // Rank-deficient: the same undetermined parameters, the data fitted alike.
            assert_eq!(
                s.warnings[0].split(':').next(),
                d.warnings[0].split(':').next()
            );
            let inf = |v: &[f64]| v.iter().map(|x| x.is_infinite()).collect::<Vec<_>>();
            assert_eq!(inf(&s.std_err), inf(&d.std_err));
            assert!(s.residual < 1e-9 && d.residual < 1e-9);
        }
    }
    // Too few samples: the same error.
    let robot = planar2_numeric(&[]);
    let ident = Identifier::new(&robot, &[]).expect("identifier");
    let few = excitation_samples(&robot, &rich(), 1.0, 1.0, 0.0).expect("samples");
    assert_eq!(
        ident.identify(&few).unwrap_err().to_string(),
        ident.identify_dense(&few).unwrap_err().to_string()
    );
}

/// Every robot of `robots/` whose kinematics have values identifies through the compiled
/// regressor graph (a few hundred operations per sample), not the polynomial fallback (tens of
/// thousands): the speed of streaming identification rests on it.
#[test]
fn every_robot_identifies_through_the_compiled_regressor() {
    let dir = format!("{}/../robots", env!("CARGO_MANIFEST_DIR"));
    let mut checked = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("robots/") {
        let path = entry.expect("entry").path();
        if !matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("yaml" | "urdf")
        ) {
            continue;
        }
        let Ok(robot) = Robot::from_file(&path, &Config::new()) else {
            continue;
        };
        let Ok(ident) = Identifier::new(&robot, &[]) else {
            continue; // free kinematic symbols
        };
        assert!(ident.uses_compiled_regressor(), "{}", path.display());
        checked.push(robot.name().to_string());
    }
    eprintln!("compiled regressor: {checked:?}");
    assert!(checked.len() >= 6, "{checked:?}");
}
