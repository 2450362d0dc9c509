//! With every standard inertial parameter a run-time `Params` field, the lowered functions
//! (whose parameter-only linear forms are shared, `codegen::linear`) still agree with the
//! independent f64 reference when the fields hold the description's own values.

use dyngen::ir::{EvalInput, Function, Lowered};
use dyngen::{Config, Robot};
use dyngen_tests::{assert_close, RefRobot};
use rand::{Rng, SeedableRng};

fn close(what: &str, got: &[f64], want: &[f64]) {
    assert_close(what, got, want, 1e-9);
}

fn f<'a>(lw: &'a Lowered, name: &str) -> &'a Function {
    lw.functions
        .iter()
        .find(|f| f.name() == name)
        .unwrap_or_else(|| panic!("no function {name}"))
}

#[test]
fn symbolic_inertial_functions_match_the_reference() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for name in ["puma560", "stanford", "scara"] {
        let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
        let r0 = Robot::from_file(path, &Config::new()).expect("loads");
        let vals = r0.param_values(&[]).expect("values");
        let reference = RefRobot::new(&r0, &vals);
        // The description's standard parameters: the values of the symbolic robot's fields.
        let lw0 = dyngen::lower::lower(&r0).expect("lowers");
        let pi0 = lw0.pi.eval(&lw0, &EvalInput::default());
        let lw = dyngen::lower::lower(&r0.with_symbolic_inertials()).expect("lowers");
        let params: Vec<f64> = lw
            .params
            .iter()
            .map(|p| {
                let k = lw0.std_names.iter().position(|s| s == p);
                pi0[k.unwrap_or_else(|| panic!("{name}: no standard parameter {p}"))]
            })
            .collect();
        assert!(!params.is_empty(), "{name}: no Params fields");
        let base = EvalInput {
            params: &params,
            ..EvalInput::default()
        };
        let pi = lw.pi.eval(&lw, &base);
        let pib = lw.pib.eval(&lw, &base);
        let x = EvalInput { pi: &pi, ..base };
        close(
            &format!("{name}: base_parameters(π)"),
            &f(&lw, "base_parameters").eval(&lw, &x),
            &pib,
        );
        close(
            &format!("{name}: π_b"),
            &pib,
            &lw0.pib.eval(&lw0, &EvalInput::default()),
        );
        let n = r0.n();
        let zero = vec![0.0; n];
        for _ in 0..20 {
            let mut v = |s: f64| (0..n).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
            let (q, qd, qdd) = (v(3.0), v(2.0), v(2.0));
            let x = EvalInput {
                q: &q,
                qd: &qd,
                qdd: &qdd,
                ..base
            };
            let tau = reference.rnea(&q, &qd, &qdd, true, true);
            close(
                &format!("{name}: inverse_dynamics"),
                &f(&lw, "inverse_dynamics").eval(&lw, &x),
                &tau,
            );
            let b: Vec<f64> = reference.crba(&q).into_iter().flatten().collect();
            close(
                &format!("{name}: inertia"),
                &f(&lw, "inertia").eval(&lw, &x),
                &b,
            );
            close(
                &format!("{name}: gravity"),
                &f(&lw, "gravity").eval(&lw, &x),
                &reference.rnea(&q, &zero, &zero, true, false),
            );
            let c = f(&lw, "coriolis").eval(&lw, &x);
            let cqd: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| c[i * n + j] * qd[j]).sum())
                .collect();
            close(
                &format!("{name}: coriolis·q̇"),
                &cqd,
                &reference.rnea(&q, &qd, &zero, false, false),
            );
            let y = f(&lw, "regressor").eval(&lw, &x);
            let ypi: Vec<f64> = (0..n)
                .map(|i| (0..lw.p).map(|k| y[i * lw.p + k] * pi[k]).sum())
                .collect();
            close(&format!("{name}: regressor·π"), &ypi, &tau);
            let xt = EvalInput { tau: &tau, ..x };
            close(
                &format!("{name}: forward_dynamics"),
                &f(&lw, "forward_dynamics").eval(&lw, &xt),
                &qdd,
            );
            let bq: f64 = (0..n)
                .map(|i| (0..n).map(|j| qd[i] * b[i * n + j] * qd[j]).sum::<f64>())
                .sum();
            close(
                &format!("{name}: kinetic_energy"),
                &f(&lw, "kinetic_energy").eval(&lw, &x),
                &[0.5 * bq],
            );
        }
    }
}
