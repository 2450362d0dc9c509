//! A free-flyer's regressor (issue 29, item 2 for a floating base): τ = Y(q, v, v̇) π in
//! Pinocchio's conventions, π the ten standard parameters of every body (the floating root's
//! first), and its exact base parameters π_b with τ = Y_b π_b. On the hopper fixture (always
//! here) and Solo-12 (../shared/urdf, when it is here): Y π and Y_b π_b are the free-flyer's τ
//! (the graphs of `lower::floating`) and the independent reference's floating Newton–Euler at
//! random states, and the rank of Y stacked over many random states (SVD) is the number of
//! base parameters.

use super::trees::{floating_q, state_eval, uniform, urdf_dir};
use dyngen::lower::floating::FloatingModel;
use dyngen::lower::floating_regressor::FloatingRegressor;
use dyngen::lower::Leaves;
use dyngen::{Config, Robot};
use dyngen_tests::assert_close;
use dyngen_tests::urdf_ref::UrdfRef;
use rand::SeedableRng;
use std::path::PathBuf;

/// The hopper fixture of generated-examples.
pub(crate) fn hopper() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated-examples/fixtures/hopper.urdf"
    ))
}

/// The free-flyers the tests read: the hopper, and Solo-12 where ../shared/urdf is.
pub(crate) fn free_flyers() -> Vec<PathBuf> {
    let mut v = vec![hopper()];
    if let Some(d) = urdf_dir() {
        v.push(d.join("solo12.urdf"));
    }
    v
}

/// `robot` loaded as a free-flyer.
pub(crate) fn load_floating(path: &PathBuf) -> Robot {
    let mut conf = Config::new();
    conf.floating(true);
    Robot::from_file(path, &conf).expect("loads")
}

/// (Y π, Y_b π_b) at one state.
fn products(fr: &FloatingRegressor, q: &[f64], v: &[f64], a: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let y = state_eval(&fr.regressor, 7, q, v, a, &[]);
    let yb = state_eval(&fr.base_regressor, 7, q, v, a, &[]);
    let times = |m: &[f64], x: &[f64]| -> Vec<f64> {
        m.chunks(x.len())
            .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    };
    (times(&y, &fr.pi), times(&yb, &fr.pib))
}

/// Y π = Y_b π_b = τ of the free-flyer's graphs and of the independent reference (rigid:
/// the reference has no friction), 1e-9 relative, at random states.
#[test]
fn regressor_times_pi_is_the_floating_tau() {
    for path in free_flyers() {
        let name = path
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .to_string();
        let r = load_floating(&path).rigid();
        let values = r.param_values(&[]).expect("values");
        let fr = FloatingRegressor::new(&r, &values).expect("regressor");
        let n = r.n();
        let nv = 6 + n;
        assert_eq!(fr.nv, nv);
        assert_eq!(
            fr.p(),
            10 * (n + 1),
            "{name}: ten per body, the root included"
        );
        assert_eq!(fr.regressor.1.len(), nv * fr.p());
        assert_eq!(fr.base_regressor.1.len(), nv * fr.pb());
        assert_eq!(
            &fr.names()[..10],
            ["XX0", "XY0", "XZ0", "YY0", "YZ0", "ZZ0", "MX0", "MY0", "MZ0", "M0"]
        );
        let leaves = Leaves::new(&r, &values, &[]).expect("leaves");
        let fm = FloatingModel::new(&leaves, &r).expect("model");
        let text = std::fs::read_to_string(&path).expect("readable");
        let rf = UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81]).expect("reference");
        let mut rng = rand::rngs::StdRng::seed_from_u64(29);
        let mut worst = 0.0f64;
        for _ in 0..10 {
            let q = floating_q(&mut rng, 7 + n);
            let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
            let tau = state_eval(&fm.tau, 7, &q, &v, &a, &[]);
            let (ypi, ybpib) = products(&fr, &q, &v, &a);
            assert_close(&format!("{name}: Y π vs τ"), &ypi, &tau, 1e-9);
            assert_close(&format!("{name}: Y_b π_b vs τ"), &ybpib, &tau, 1e-9);
            let want = rf.rnea_floating(&q, &v, &a);
            assert_close(&format!("{name}: Y π vs the reference"), &ypi, &want, 1e-9);
            let scale = tau.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (x, y) in ypi.iter().zip(&tau) {
                worst = worst.max((x - y).abs() / scale);
            }
        }
        eprintln!(
            "{name}: P = {}, P_b = {}, max |Y π − τ| / max |τ| = {worst:.1e}",
            fr.p(),
            fr.pb()
        );
    }
}

/// The rank of Y stacked over many random states is the number of base parameters, and the
/// base columns alone have that rank (SVD, relative tolerance 1e-10).
#[test]
fn stacked_rank_is_the_number_of_base_parameters() {
    for path in free_flyers() {
        let name = path
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .to_string();
        let r = load_floating(&path);
        let values = r.param_values(&[]).expect("values");
        let fr = FloatingRegressor::new(&r, &values).expect("regressor");
        let (n, nv, p, pb) = (r.n(), fr.nv, fr.p(), fr.pb());
        let states = 3 * p / nv + 10;
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let mut y = nalgebra::DMatrix::<f64>::zeros(states * nv, p);
        let mut yb = nalgebra::DMatrix::<f64>::zeros(states * nv, pb);
        for s in 0..states {
            let q = floating_q(&mut rng, 7 + n);
            let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
            let full = state_eval(&fr.regressor, 7, &q, &v, &a, &[]);
            let base = state_eval(&fr.base_regressor, 7, &q, &v, &a, &[]);
            for i in 0..nv {
                for k in 0..p {
                    y[(s * nv + i, k)] = full[i * p + k];
                }
                for k in 0..pb {
                    yb[(s * nv + i, k)] = base[i * pb + k];
                }
            }
        }
        let rank = |m: nalgebra::DMatrix<f64>| {
            let sv = m.singular_values();
            let max = sv.max();
            sv.iter().filter(|&&x| x > 1e-10 * max).count()
        };
        assert_eq!(rank(y), pb, "{name}: rank of stacked Y");
        assert_eq!(rank(yb), pb, "{name}: rank of stacked Y_b");
        eprintln!("{name}: {pb} base parameters of {p}: {:?}", fr.base_names());
    }
}

/// The Python that runs the Pinocchio comparison: `DYNGEN_PYTHON`, else `python3`.
fn python() -> String {
    std::env::var("DYNGEN_PYTHON").unwrap_or_else(|_| "python3".to_string())
}

/// Y against Pinocchio's computeJointTorqueRegressor (free-flyer), through
/// scripts/pin_regressor_check.py: each entry (Pinocchio's parameter order mapped to ours)
/// and Y π against Pinocchio's RNEA, relative 1e-9. Skipped where the Python (`DYNGEN_PYTHON`,
/// else `python3`) has no Pinocchio, unless `DYNGEN_REQUIRE_PINOCCHIO=1`.
#[test]
fn regressor_is_pinocchios() {
    let py = python();
    let has_pin = std::process::Command::new(&py)
        .args(["-c", "import pinocchio"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_pin {
        assert!(
            std::env::var("DYNGEN_REQUIRE_PINOCCHIO").as_deref() != Ok("1"),
            "DYNGEN_REQUIRE_PINOCCHIO=1 but `{py}` has no pinocchio"
        );
        eprintln!("no Pinocchio in `{py}` (DYNGEN_PYTHON): skipped");
        return;
    }
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scripts/pin_regressor_check.py"
    );
    for path in free_flyers() {
        let name = path
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .to_string();
        let r = load_floating(&path).rigid();
        let values = r.param_values(&[]).expect("values");
        let fr = FloatingRegressor::new(&r, &values).expect("regressor");
        let (n, nv) = (r.n(), fr.nv);
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let states: Vec<serde_json::Value> = (0..5)
            .map(|_| {
                let q = floating_q(&mut rng, 7 + n);
                let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
                let y = state_eval(&fr.regressor, 7, &q, &v, &a, &[]);
                serde_json::json!({"q": q, "v": v, "a": a, "Y": y})
            })
            .collect();
        let doc = serde_json::json!({"urdf": path, "p": fr.p(), "states": states});
        let file = std::env::temp_dir().join(format!(
            "dyngen-pin-regressor-{}-{name}.json",
            std::process::id()
        ));
        std::fs::write(&file, doc.to_string()).expect("writes");
        let out = std::process::Command::new(&py)
            .arg(script)
            .arg(&file)
            .output()
            .expect("runs");
        let _ = std::fs::remove_file(&file);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let res: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        eprintln!("{name} vs Pinocchio: {res}");
        for key in ["Y", "Y_pi_vs_rnea"] {
            let e = res[key].as_f64().expect("a number");
            assert!(
                e < 1e-9,
                "{name}: {key} differs from Pinocchio's by {e:.2e}"
            );
        }
    }
}

/// What `print --floating --only tau,Y` writes: the base regressor with gravity as g_b = Rᵀ g0
/// (no base coordinate printed), read back by the independent evaluator at random states:
/// Σ_j yb_ij π_b,j is the printed τ and the reference's (zero entries omitted).
#[test]
fn the_printed_floating_base_regressor_is_tau() {
    use dyngen::print::{Format, Part};
    use std::collections::HashMap;
    let r = load_floating(&hopper());
    let values = r.param_values(&[]).expect("values");
    let fr = FloatingRegressor::new(&r, &values).expect("regressor");
    let text =
        dyngen::print::render_floating(&r, &[Part::Tau, Part::Y], Format::Text).expect("prints");
    let (nv, pb) = (fr.nv, fr.pb());
    assert!(
        text.contains(&format!("base regressor Y_b ({nv} x {pb})")),
        "{text}"
    );
    for (name, expr) in dyngen_tests::printed::assignments(&text) {
        for base in ["qx", "qy", "qz", "qw"] {
            assert!(
                !expr
                    .split(|c: char| !c.is_alphanumeric())
                    .any(|w| w == base),
                "{name} = {expr}"
            );
        }
    }
    let text_ref = std::fs::read_to_string(hopper()).expect("readable");
    let rf = UrdfRef::whole_tree(&text_ref, None, &[], [0.0, 0.0, -9.81]).expect("reference");
    let mut rng = rand::rngs::StdRng::seed_from_u64(13);
    for _ in 0..3 {
        let q = floating_q(&mut rng, 7 + r.n());
        let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
        let rot = [
            2.0 * (q[3] * q[5] - q[4] * q[6]),
            2.0 * (q[4] * q[5] + q[3] * q[6]),
            1.0 - 2.0 * (q[3] * q[3] + q[4] * q[4]),
        ];
        let mut x: HashMap<String, f64> = HashMap::new();
        for (c, name) in ["gb_x", "gb_y", "gb_z"].iter().enumerate() {
            x.insert(name.to_string(), rot[c] * -9.81);
        }
        let base = ["vx", "vy", "vz", "wx", "wy", "wz"];
        for k in 0..6 {
            x.insert(base[k].to_string(), v[k]);
            x.insert(format!("{}d", base[k]), a[k]);
        }
        for (i, &l) in r.coordinates().iter().enumerate() {
            let link = &r.links()[l];
            if let dyngen::JointVar::Revolute { angle } = link.q() {
                x.insert(
                    r.symbols().name(dyngen::Var::cos(angle)).to_string(),
                    q[7 + i].cos(),
                );
                x.insert(
                    r.symbols().name(dyngen::Var::sin(angle)).to_string(),
                    q[7 + i].sin(),
                );
            }
            x.insert(r.symbols().name(link.qd()).to_string(), v[6 + i]);
            x.insert(r.symbols().name(link.qdd()).to_string(), a[6 + i]);
        }
        let env = dyngen_tests::printed::evaluate(&text, &x);
        let width = nv.max(pb);
        let ybpib: Vec<f64> = (1..=nv)
            .map(|i| {
                (1..=pb)
                    .map(|j| {
                        let (t, _) = dyngen::print::index_names(width, &[i, j]);
                        env.get(&format!("yb{t}")).copied().unwrap_or(0.0) * fr.pib[j - 1]
                    })
                    .sum()
            })
            .collect();
        let tau: Vec<f64> = (1..=nv)
            .map(|i| env[&format!("tau{}", dyngen::print::index_names(nv, &[i]).0)])
            .collect();
        assert_close("printed Y_b π_b vs printed τ", &ybpib, &tau, 1e-9);
        assert_close(
            "printed Y_b π_b vs the reference",
            &ybpib,
            &rf.rnea_floating(&q, &v, &a),
            1e-9,
        );
    }
}

/// Identification of a free-flyer (`identify --floating`): noiseless samples at random states
/// (τ of the free-flyer's graphs, friction included), written as the floating CSV and read
/// back, give back the description's base parameters to 1e-8 (relative to the largest).
#[test]
fn a_free_flyer_is_identified_back_exactly() {
    use dyngen::identify::{
        csv_header_floating, write_samples_csv_floating, Identifier, Sample, SampleReader,
    };
    for path in free_flyers() {
        let name = path
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .to_string();
        let r = load_floating(&path);
        let values = r.param_values(&[]).expect("values");
        let fr = FloatingRegressor::new(&r, &values).expect("regressor");
        let leaves = Leaves::new(&r, &values, &[]).expect("leaves");
        let fm = FloatingModel::new(&leaves, &r).expect("model");
        let (n, nv) = (r.n(), fr.nv);
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let samples: Vec<Sample> = (0..3 * fr.pb() / nv + 20)
            .map(|_| {
                let q = floating_q(&mut rng, 7 + n);
                let (v, a) = (uniform(&mut rng, nv), uniform(&mut rng, nv));
                let tau = state_eval(&fm.tau, 7, &q, &v, &a, &[]);
                Sample {
                    q,
                    qd: v,
                    qdd: a,
                    tau,
                }
            })
            .collect();
        let csv = write_samples_csv_floating(&samples, n);
        assert!(csv.starts_with(&csv_header_floating(n).join(",")));
        assert!(csv.starts_with("x,y,z,qx,qy,qz,qw,q1,"), "{}", &csv[..80]);
        let read: Vec<Sample> = SampleReader::floating("samples.csv", csv.as_bytes(), n)
            .expect("header")
            .collect::<Result<_, _>>()
            .expect("rows");
        assert_eq!(read, samples);
        let ident = Identifier::new(&r, &[]).expect("identifier");
        assert_eq!(ident.sizes(), (7 + n, nv));
        assert_eq!(ident.names(), fr.base_names());
        let id = ident.identify(&read).expect("identifies");
        let dense = ident.identify_dense(&read).expect("identifies");
        let scale = fr.pib.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut worst = 0.0f64;
        for (k, (e, t)) in id.pib.iter().zip(&fr.pib).enumerate() {
            assert!(
                (e - t).abs() <= 1e-8 * scale,
                "{name}: {}: {e} vs {t}",
                id.names[k]
            );
            assert!(
                (dense.pib[k] - t).abs() <= 1e-8 * scale,
                "{name}: dense {}",
                id.names[k]
            );
            worst = worst.max((e - t).abs() / scale);
        }
        eprintln!(
            "{name}: {} base parameters identified from {} samples: max error {worst:.1e} \
             (relative), cond {:.1e}, warnings {:?}",
            fr.pb(),
            read.len(),
            id.cond,
            id.warnings
        );
        // A fixed-base header is refused with the floating one in the message.
        let bad =
            SampleReader::floating("s.csv", "q1,q2\n".as_bytes(), n).expect_err("a fixed header");
        assert!(bad.to_string().contains("x,y,z,qx,qy,qz,qw"), "{bad}");
    }
}

/// `excite --floating`: the base's samples are a trajectory (finite differences of the
/// position are R v_lin, of the quaternion ½ q ⊗ (ω, 0), of v are v̇), the torques the
/// free-flyer's; the noiseless samples identify the base parameters back to 1e-8.
#[test]
fn a_free_flyer_excitation_is_consistent_and_identifies() {
    use dyngen::identify::{excitation_samples, identify, Excitation};
    let r = load_floating(&hopper());
    let values = r.param_values(&[]).expect("values");
    let fr = FloatingRegressor::new(&r, &values).expect("regressor");
    let ex = Excitation::default();
    let rate = 1000.0;
    let s = excitation_samples(&r, &ex, 10.0, rate, 0.0).expect("samples");
    let (n, nv) = (r.n(), fr.nv);
    assert_eq!((s[0].q.len(), s[0].qd.len()), (7 + n, nv));
    let h = 1.0 / rate;
    for k in [1, 2500, 7000] {
        let (a, b, c) = (&s[k - 1], &s[k], &s[k + 1]);
        let (x, y, z, w) = (b.q[3], b.q[4], b.q[5], b.q[6]);
        let rot = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - z * w),
                2.0 * (x * z + y * w),
            ],
            [
                2.0 * (x * y + z * w),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - x * w),
            ],
            [
                2.0 * (x * z - y * w),
                2.0 * (y * z + x * w),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        let fd = |i: usize| (c.q[i] - a.q[i]) / (2.0 * h);
        let pd: Vec<f64> = (0..3).map(fd).collect();
        let rv: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| rot[i][j] * b.qd[j]).sum())
            .collect();
        assert_close("ṗ = R v", &pd, &rv, 1e-5);
        // q̇ = ½ q ⊗ (ω, 0), (x, y, z, w) order.
        let om = [b.qd[3], b.qd[4], b.qd[5]];
        let qd = [
            0.5 * (w * om[0] + y * om[2] - z * om[1]),
            0.5 * (w * om[1] + z * om[0] - x * om[2]),
            0.5 * (w * om[2] + x * om[1] - y * om[0]),
            -0.5 * (x * om[0] + y * om[1] + z * om[2]),
        ];
        let qfd: Vec<f64> = (3..7).map(fd).collect();
        assert_close("quaternion rate", &qfd, &qd, 1e-5);
        let vd: Vec<f64> = (0..nv).map(|i| (c.qd[i] - a.qd[i]) / (2.0 * h)).collect();
        assert_close("v̇", &vd, &b.qdd, 1e-5);
        let jd: Vec<f64> = (7..7 + n).map(fd).collect();
        assert_close("joint rates", &jd, &b.qd[6..], 1e-5);
    }
    let id = identify(&r, &s).expect("identifies");
    let scale = fr.pib.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, (e, t)) in id.pib.iter().zip(&fr.pib).enumerate() {
        assert!((e - t).abs() <= 1e-8 * scale, "{}: {e} vs {t}", id.names[k]);
    }
    eprintln!(
        "hopper excitation: cond {:.1e}, warnings {:?}",
        id.cond, id.warnings
    );
}
