//! C output of free-flyers and of trees with named frames and contacts (issues 29 and 31):
//! the hopper fixture (floating, two feet as frames and contacts; always here), Solo-12
//! floating with its four feet and the Allegro hand fixed with its four fingertips (where
//! ../shared/urdf is here). The files compile under the contract's strict flags (gcc, clang,
//! g++ as C++17, the C++ header with and without Eigen); a harness built from them through
//! the `cc` crate's commands computes every function, which equals the graphs the Rust
//! module computes to the last bit (`-ffp-contract=off`), both variants (`NAME_f` and
//! `NAME_f_with`); Solo-12's C equals the checked-in Rust module of the same settings to the
//! last bit (the Rust trig kernel, `-DDYNGEN_RUST_TRIG`), `integrate` and `difference`
//! included; the hopper's `integrate` equals the checked-in module's base map bit for bit and
//! an independent SE(3) exponential (nalgebra's matrix exponential) to 1e-14, and the
//! identities difference(q, integrate(q, v, dt)) = v dt and B B⁻¹ = I hold.

use super::c_output::{
    c_compilers, c_config, cc_command, compile_strictly, run, scratch, urdf_dir, write,
};
use dyngen::codegen::{self, File, Scalar};
use dyngen::ir::graph::{Graph, Id};
use dyngen::ir::{eval_graph, Arg, EvalInput, Shape};
use dyngen::{Config, Robot};
use rand::{Rng, SeedableRng};
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// One C function for the harness: its name, its inputs (of `q`, `qd`, `qdd`, `tau`, `q1`,
/// `dt`) and the sizes of its output arrays; `with`: it has a `NAME_f_with(t, …)` form.
struct Spec {
    name: String,
    inputs: Vec<&'static str>,
    outs: Vec<usize>,
    with: bool,
}

/// A state of the harness's inputs.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    q1: Vec<f64>,
    dt: f64,
}

/// The harness: reads `NAME q[NQ] qd[NV] qdd[NV] tau[NV] q1[NQ] dt` lines, answers with the
/// outputs of `NAME` (`%.17g`, which round-trips); `NAME_with` calls the trig-table form
/// with the table of `NAME_trig_new(q)`.
fn harness_source(m: &str, nq: usize, nv: usize, specs: &[Spec]) -> String {
    let mut s = format!(
        "#include <stdio.h>\n#include <string.h>\n#include \"{m}.h\"\n\
         static int get(double *x, int n) {{ int i; for (i = 0; i < n; ++i) if (scanf(\"%lf\", &x[i]) != 1) return 0; return 1; }}\n\
         static void put(const double *x, int n) {{ int i; for (i = 0; i < n; ++i) printf(i ? \" %.17g\" : \"%.17g\", x[i]); printf(\"\\n\"); fflush(stdout); }}\n\
         int main(void) {{\n char name[96];\n double q[{nq}], qd[{nv}], qdd[{nv}], tau[{nv}], q1[{nq}], dt;\n static double out[1 << 17];\n {m}_trig t;\n\
          while (scanf(\"%95s\", name) == 1) {{\n  if (!(get(q, {nq}) && get(qd, {nv}) && get(qdd, {nv}) && get(tau, {nv}) && get(q1, {nq}) && get(&dt, 1))) return 1;\n  {m}_trig_new(q, &t);\n  if (0) {{ }}\n"
    );
    for sp in specs {
        let mut off = 0;
        let outs: Vec<String> = sp
            .outs
            .iter()
            .map(|len| {
                let o = format!("(void *)(out + {off})");
                off += len;
                o
            })
            .collect();
        let call = |lead: Vec<String>| -> String {
            lead.into_iter()
                .chain(outs.iter().cloned())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let plain: Vec<String> = sp.inputs.iter().map(|a| a.to_string()).collect();
        s += &format!(
            "  else if (!strcmp(name, \"{n}\")) {{ {m}_{n}({}); put(out, {off}); }}\n",
            call(plain),
            n = sp.name
        );
        if sp.with {
            let with: Vec<String> = ["&t".to_string()]
                .into_iter()
                .chain(sp.inputs[1..].iter().map(|a| a.to_string()))
                .collect();
            s += &format!(
                "  else if (!strcmp(name, \"{n}_with\")) {{ {m}_{n}_with({}); put(out, {off}); }}\n",
                call(with),
                n = sp.name
            );
        }
    }
    s += "  else { printf(\"unknown\\n\"); fflush(stdout); }\n }\n return 0;\n}\n";
    s
}

/// A running harness.
struct Harness {
    nq: usize,
    nv: usize,
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl Harness {
    /// Writes `files`, builds the harness with `gcc -O1 -ffp-contract=off` (and
    /// `-DDYNGEN_RUST_TRIG` with `rust_trig`) through the `cc` crate's command, starts it.
    fn start(
        what: &str,
        files: &[File],
        nq: usize,
        nv: usize,
        specs: &[Spec],
        rust_trig: bool,
    ) -> Harness {
        let m = files[0].name.trim_end_matches(".h").to_string();
        let dir = scratch(&format!("float-{what}-{rust_trig}"));
        write(&dir, files);
        std::fs::write(dir.join("harness.c"), harness_source(&m, nq, nv, specs)).expect("writes");
        let exe = dir.join("harness");
        run(
            &format!("{what}: harness"),
            cc_command("gcc", false, 1)
                .args(["-std=c99", "-ffp-contract=off"])
                .args(rust_trig.then_some("-DDYNGEN_RUST_TRIG"))
                .arg("-o")
                .arg(&exe)
                .arg(dir.join("harness.c"))
                .arg(dir.join(format!("{m}.c")))
                .arg("-lm"),
        );
        let mut child = Command::new(&exe)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("harness starts");
        let input = child.stdin.take().expect("stdin");
        let output = BufReader::new(child.stdout.take().expect("stdout"));
        Harness {
            nq,
            nv,
            child,
            input,
            output,
        }
    }

    fn call(&mut self, name: &str, x: &State) -> Vec<f64> {
        // (A short line would leave the harness waiting for the rest.)
        let sizes = [x.q.len(), x.qd.len(), x.qdd.len(), x.tau.len(), x.q1.len()];
        assert_eq!(
            sizes,
            [self.nq, self.nv, self.nv, self.nv, self.nq],
            "{name}: input sizes"
        );
        let mut line = name.to_string();
        for v in [&x.q, &x.qd, &x.qdd, &x.tau, &x.q1] {
            for a in v.iter() {
                line += &format!(" {a:?}");
            }
        }
        line += &format!(" {:?}", x.dt);
        writeln!(self.input, "{line}").expect("harness reads");
        self.input.flush().expect("flush");
        let mut answer = String::new();
        self.output.read_line(&mut answer).expect("harness answers");
        assert!(
            answer != "unknown\n" && !answer.is_empty(),
            "harness: no function {name}"
        );
        answer
            .split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .unwrap_or_else(|_| panic!("{name}: not a number {t}"))
            })
            .collect()
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The graph's outputs at a state.
type Want = Box<dyn Fn(&State) -> Vec<f64>>;

/// A model's C functions with what the graphs give for each: (specs, expectations), for a
/// floating robot (q of NQ, joint i's angle q[7 + i]) or a fixed tree (its lowered
/// functions too, those without π).
struct Model {
    robot: Robot,
    nq: usize,
    nv: usize,
    specs: Vec<Spec>,
    wants: Vec<Want>,
}

fn graph_want(g: (Graph, Vec<Id>), offsets: Vec<f64>, first: usize) -> Want {
    Box::new(move |x: &State| {
        let e = EvalInput {
            q: &x.q,
            qd: &x.qd,
            qdd: &x.qdd,
            tau: &x.tau,
            ..Default::default()
        };
        eval_graph(&g.0, &g.1, &offsets, first, &e)
    })
}

fn model(robot: Robot) -> Model {
    let leaves = dyngen::lower::Leaves::new(&robot, &robot.param_values(&[]).expect("values"), &[])
        .expect("leaves");
    let fm = dyngen::lower::floating::FloatingModel::new(&leaves, &robot).expect("model");
    let floating = fm.floating;
    let (nq, nv) = (fm.nq, fm.nv);
    let first = if floating { 7 } else { 0 };
    let mut specs = Vec::new();
    let mut wants: Vec<Want> = Vec::new();
    let lowered = (!floating).then(|| dyngen::lower::lower(&robot).expect("lowers"));
    let offsets: Vec<f64> = match &lowered {
        None => vec![0.0; nq - 7],
        Some(lw) => lw.offsets.clone(),
    };
    let mut fixed: Vec<(Spec, Want)> = Vec::new();
    if let Some(lw) = &lowered {
        for f in lw.functions.iter().filter(|f| !f.args().contains(&Arg::Pi)) {
            let (len, count) = match f.shape() {
                Shape::Scalar => (1, 1),
                Shape::Vector(d) => (lw.len(d), 1),
                Shape::Matrix(r, c) => (lw.len(r) * lw.len(c), 1),
                Shape::Matrices(k, r, c) => (lw.len(r) * lw.len(c), k),
            };
            let inputs: Vec<&'static str> = f.args().iter().map(|a| a.name()).collect();
            let g = (f.graph.clone(), f.outputs.clone());
            let w = graph_want(g, offsets.clone(), 0);
            fixed.push((
                Spec {
                    name: f.name().to_string(),
                    inputs,
                    outs: vec![len; count],
                    with: f.args().contains(&Arg::Q),
                },
                w,
            ));
        }
    }
    let mut add = |name: &str, inputs: &[&'static str], outs: Vec<usize>, want: Want| {
        specs.push(Spec {
            name: name.to_string(),
            inputs: inputs.to_vec(),
            outs,
            with: true,
        });
        wants.push(want);
    };
    let (vv, mm) = (nv, nv * nv);
    if floating {
        let gw = |g: (Graph, Vec<Id>)| graph_want(g, offsets.clone(), first);
        add(
            "inverse_dynamics",
            &["q", "qd", "qdd"],
            vec![vv],
            gw(fm.tau.clone()),
        );
        add("inertia", &["q"], vec![mm], gw(fm.inertia.clone()));
        add("gravity", &["q"], vec![vv], gw(fm.gravity.clone()));
        add(
            "nonlinear_effects",
            &["q", "qd"],
            vec![vv],
            gw(fm.nonlinear_effects.clone()),
        );
        add(
            "forward_dynamics",
            &["q", "qd", "tau"],
            vec![vv],
            gw(fm.forward_dynamics.clone()),
        );
        add(
            "inertia_inverse",
            &["q"],
            vec![mm],
            gw(fm.inertia_inverse()),
        );
        add(
            "inverse_dynamics_derivatives",
            &["q", "qd", "qdd"],
            vec![mm, mm],
            gw(fm.inverse_dynamics_derivatives()),
        );
        add(
            "forward_dynamics_derivatives",
            &["q", "qd", "tau"],
            vec![mm, mm, mm],
            gw(fm.forward_dynamics_derivatives()),
        );
    }
    let nf = robot.frames().len();
    if nf > 0 {
        let fr = dyngen::lower::named_frames::named_frames(&leaves, &robot).expect("frames");
        let per = dyngen::lower::named_frames::per_frame(nv);
        let f = graph_want(fr.clone(), offsets.clone(), first);
        let f = std::rc::Rc::new(f);
        let g = f.clone();
        add(
            "frame_placements",
            &["q"],
            vec![16 * nf],
            Box::new(move |x| {
                let o = g(x);
                (0..nf)
                    .flat_map(|k| {
                        let o = &o[k * per..k * per + 12];
                        let mut m = Vec::new();
                        for i in 0..3 {
                            m.extend_from_slice(&o[3 + 3 * i..6 + 3 * i]);
                            m.push(o[i]);
                        }
                        m.extend([0.0, 0.0, 0.0, 1.0]);
                        m
                    })
                    .collect()
            }),
        );
        let g = f.clone();
        add(
            "frame_jacobians",
            &["q"],
            vec![6 * nv * nf],
            Box::new(move |x| {
                let o = g(x);
                (0..nf)
                    .flat_map(|k| o[k * per + 12..k * per + 12 + 6 * nv].to_vec())
                    .collect()
            }),
        );
        let g = f.clone();
        add(
            "frame_drifts",
            &["q", "qd"],
            vec![6 * nf],
            Box::new(move |x| {
                let o = g(x);
                (0..nf)
                    .flat_map(|k| o[k * per + 12 + 6 * nv..(k + 1) * per].to_vec())
                    .collect()
            }),
        );
        let cg = dyngen::lower::named_frames::centroidal(&leaves, &robot).expect("centroidal");
        let c = std::rc::Rc::new(graph_want(cg, offsets.clone(), first));
        for (name, inputs, range) in [
            ("center_of_mass", &["q"][..], 0..3),
            ("com_jacobian", &["q"][..], 3..3 + 3 * nv),
            (
                "centroidal_momentum_matrix",
                &["q"][..],
                3 + 3 * nv..3 + 9 * nv,
            ),
            (
                "centroidal_drift",
                &["q", "qd"][..],
                3 + 9 * nv..3 + 9 * nv + 6,
            ),
        ] {
            let g = c.clone();
            let len = range.len();
            add(
                name,
                inputs,
                vec![len],
                Box::new(move |x| g(x)[range.clone()].to_vec()),
            );
        }
        let ncontacts = robot.contacts().len();
        if ncontacts > 0 {
            let cd = dyngen::lower::contacts::contact_dynamics(&robot, &fm, &fr);
            add(
                "contact_dynamics",
                &["q", "qd", "tau"],
                vec![nv, 3 * ncontacts],
                graph_want(cd, offsets.clone(), first),
            );
        }
    }
    if floating {
        specs.push(Spec {
            name: "integrate".to_string(),
            inputs: vec!["q", "qd", "dt"],
            outs: vec![nq],
            with: false,
        });
        wants.push(Box::new(|_| Vec::new()));
        specs.push(Spec {
            name: "difference".to_string(),
            inputs: vec!["q", "q1"],
            outs: vec![nv],
            with: false,
        });
        wants.push(Box::new(|_| Vec::new()));
    }
    for (sp, w) in fixed {
        specs.push(sp);
        wants.push(w);
    }
    Model {
        robot,
        nq,
        nv,
        specs,
        wants,
    }
}

fn hopper() -> Robot {
    let mut conf = Config::new();
    conf.floating(true)
        .frame("l_foot")
        .frame("r_foot")
        .contact("l_foot")
        .contact("r_foot");
    Robot::from_file(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated-examples/fixtures/hopper.urdf"
        ),
        &conf,
    )
    .expect("loads")
}

/// Solo-12 floating with frames (and contacts) `feet`.
fn solo(feet: &[&str]) -> Option<Robot> {
    let dir = urdf_dir()?;
    let mut conf = Config::new();
    conf.floating(true);
    for f in feet {
        conf.frame(*f).contact(*f);
    }
    Some(Robot::from_file(dir.join("solo12.urdf"), &conf).expect("loads"))
}

/// The Allegro hand, fixed, its four fingertips as frames and contacts.
fn allegro() -> Option<Robot> {
    let dir = urdf_dir()?;
    let mut conf = Config::new();
    for f in [
        "link_3.0_tip",
        "link_7.0_tip",
        "link_11.0_tip",
        "link_15.0_tip",
    ] {
        conf.frame(f).contact(f);
    }
    Some(Robot::from_file(dir.join("allegro_right_hand.urdf"), &conf).expect("loads"))
}

const SOLO_FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

fn random_state(rng: &mut impl Rng, nq: usize, nv: usize, floating: bool) -> State {
    let mut v = |n: usize, s: f64| (0..n).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
    let (mut q, qd, qdd, tau, mut q1) =
        (v(nq, 1.5), v(nv, 2.0), v(nv, 2.0), v(nv, 5.0), v(nq, 1.5));
    if floating {
        for x in [&mut q, &mut q1] {
            let norm = x[3..7].iter().map(|a| a * a).sum::<f64>().sqrt();
            x[3..7].iter_mut().for_each(|a| *a /= norm);
        }
    }
    State {
        q,
        qd,
        qdd,
        tau,
        q1,
        dt: rng.gen_range(0.001..0.5),
    }
}

/// The contract's strict compiles: the hopper (f64 and f32), Solo-12 with its four feet and
/// the Allegro hand with its fingertips (f64), each under gcc and clang as C99 (libm's and the
/// Rust trig kernel), g++ as C++17 and the C++ header with and without Eigen; the header
/// declares the Rust module's names; two generations are the same bytes.
#[test]
fn floating_and_tree_c_compiles_strictly() {
    let mut cases: Vec<(String, Robot, Scalar)> = vec![
        ("hopper".to_string(), hopper(), Scalar::F64),
        ("hopper-f32".to_string(), hopper(), Scalar::F32),
    ];
    cases.extend(solo(&SOLO_FEET).map(|r| ("solo12".to_string(), r, Scalar::F64)));
    cases.extend(allegro().map(|r| ("allegro".to_string(), r, Scalar::F64)));
    for (what, r, scalar) in &cases {
        let conf = c_config(*scalar);
        let t0 = std::time::Instant::now();
        let files = codegen::generate_c(r, &conf).expect("C generates");
        eprintln!("{what}: C generated in {:.1} s", t0.elapsed().as_secs_f64());
        assert!(
            files == codegen::generate_c(r, &conf).expect("C"),
            "{what}: bytes differ"
        );
        let m = files[0].name.trim_end_matches(".h").to_string();
        let (h, c) = (&files[0].text, &files[1].text);
        let upper = m.to_uppercase();
        let floating = r.floating().is_some();
        let mut names = vec![
            "frame_placements",
            "frame_jacobians",
            "frame_drifts",
            "center_of_mass",
            "com_jacobian",
            "centroidal_momentum_matrix",
            "centroidal_drift",
            "contact_dynamics",
            "inverse_dynamics",
            "inertia",
            "gravity",
            "forward_dynamics",
            "inverse_dynamics_derivatives",
            "forward_dynamics_derivatives",
        ];
        if floating {
            names.extend([
                "nonlinear_effects",
                "inertia_inverse",
                "integrate",
                "difference",
            ]);
        }
        for f in names {
            assert!(h.contains(&format!("void {m}_{f}(")), "{what}: {f}");
        }
        for d in ["NQ", "NV", "NF", "NC"] {
            assert!(h.contains(&format!("#define {upper}_{d} ")), "{what}: {d}");
        }
        for t in ["JOINTS", "FRAMES", "CONTACTS"] {
            assert!(
                h.contains(&format!("static const char *const {m}_{t}[")),
                "{what}: {t}"
            );
        }
        if *what == "hopper" {
            // The same operation counts and critical paths as the Rust module's, function for
            // function.
            let rust = codegen::generate(r, &Config::new()).expect("Rust");
            let counts = |text: &str| -> Vec<String> {
                let mut v: Vec<String> = text
                    .lines()
                    .filter_map(|l| {
                        let i = l.find("Operations: ")?;
                        let j = l.find(" operations)")?;
                        Some(l[i..j].to_string())
                    })
                    .collect();
                v.sort();
                v
            };
            let (in_c, mut in_rust) = (counts(h), counts(&rust));
            assert_eq!(in_c.len(), 32, "16 functions, each in two forms");
            // The Rust module also has the regressor items (`regressor` and `base_regressor`
            // in two forms, `base_parameters`), which the C module has not yet: the rest is
            // the C module's, count for count.
            for c in &in_c {
                let k = in_rust.iter().position(|r| r == c);
                assert!(
                    k.is_some(),
                    "the op counts of the C and of the Rust module: {c}"
                );
                in_rust.remove(k.expect("found"));
            }
            assert_eq!(
                in_rust.len(),
                5,
                "the Rust module's regressor items: {in_rust:?}"
            );
            let (nq, nv) = (11, 10);
            for decl in [
                format!("void hopper_frame_jacobians(const double q[{nq}], double Y[HOPPER_RESTRICT 2][6][{nv}]);"),
                format!("void hopper_contact_dynamics_with(const hopper_trig *t, const double qd[{nv}], const double tau[{nv}], double vdot[HOPPER_RESTRICT {nv}], double lambda[HOPPER_RESTRICT 2][3]);"),
                format!("void hopper_integrate(const double q[{nq}], const double v[{nv}], double dt, double y[HOPPER_RESTRICT {nq}]);"),
                format!("void hopper_difference(const double q0[{nq}], const double q1[{nq}], double y[HOPPER_RESTRICT {nv}]);"),
                "static const char *const hopper_FRAMES[2] = {\"l_foot\", \"r_foot\"};".to_string(),
            ] {
                assert!(h.contains(&decl), "missing: {decl}");
            }
        }
        // <math.h> only, no allocation, no global data.
        let includes: Vec<&str> = c.lines().filter(|l| l.starts_with("#include")).collect();
        assert_eq!(includes, [format!("#include \"{m}.h\"")], "{what}");
        assert!(!c.contains("malloc"), "{what}");
        for line in c
            .lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_alphabetic()))
        {
            assert!(line.ends_with(')'), "{what}: file-scope line `{line}`");
        }
        if *scalar == Scalar::F32 {
            assert!(
                !c.contains("double") && c.contains("atan2f("),
                "{what}: float only"
            );
        }
        let dir = scratch(&format!("float-strict-{what}"));
        write(&dir, &files);
        let t0 = std::time::Instant::now();
        compile_strictly(what, &dir, &m);
        eprintln!(
            "{what}: strict compiles in {:.1} s",
            t0.elapsed().as_secs_f64()
        );
        if std::env::var_os("DYNGEN_KEEP_C").is_none() {
            let _ = std::fs::remove_dir_all(&dir);
        } else {
            eprintln!("{what}: kept {}", dir.display());
        }
    }
    assert!(!c_compilers().is_empty());
}

/// Every C function of the hopper, Solo-12 (four feet) and the Allegro hand (fingertips) equals
/// the graph it is emitted from, to the last bit, in both forms (`NAME_f(q, …)` and
/// `NAME_f_with(t, …)`), on random states; the configuration-space maps keep their
/// identities (difference(q, integrate(q, v, dt)) = v dt), and B B⁻¹ = I.
#[test]
fn floating_and_tree_c_equal_the_graphs_to_the_last_bit() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(2931);
    let mut models = vec![("hopper", hopper())];
    models.extend(solo(&SOLO_FEET).map(|r| ("solo12", r)));
    models.extend(allegro().map(|r| ("allegro", r)));
    // Four states of every function in both forms: the hopper alone gives 8,152 outputs,
    // Solo-12 and the Allegro hand (from ../shared, when here) far more.
    let least = if models.len() == 3 { 20_000 } else { 8_000 };
    let mut compared = 0usize;
    for (what, r) in models {
        let m = model(r);
        let files = codegen::generate_c(&m.robot, &c_config(Scalar::F64)).expect("C");
        let mut h = Harness::start(what, &files, m.nq, m.nv, &m.specs, false);
        let floating = m.robot.floating().is_some();
        for _ in 0..4 {
            let x = random_state(&mut rng, m.nq, m.nv, floating);
            for (sp, want) in m.specs.iter().zip(&m.wants) {
                if sp.name == "integrate" || sp.name == "difference" {
                    continue;
                }
                let w = want(&x);
                let forms = if sp.with {
                    vec![sp.name.clone(), format!("{}_with", sp.name)]
                } else {
                    vec![sp.name.clone()]
                };
                for name in forms {
                    let got = h.call(&name, &x);
                    assert_eq!(got.len(), w.len(), "{what}: {name}");
                    for (i, (a, b)) in got.iter().zip(&w).enumerate() {
                        assert!(
                            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                            "{what}: {name}[{i}] = {a:e} in C, {b:e} from the graph"
                        );
                    }
                    assert!(w.iter().all(|v| v.is_finite()), "{what}: {name} not finite");
                    compared += got.len();
                }
            }
            // B B⁻¹ = I.
            if floating {
                let (b, bi) = (h.call("inertia", &x), h.call("inertia_inverse", &x));
                let nv = m.nv;
                for i in 0..nv {
                    for j in 0..nv {
                        let s: f64 = (0..nv).map(|k| b[i * nv + k] * bi[k * nv + j]).sum();
                        let want = if i == j { 1.0 } else { 0.0 };
                        assert!((s - want).abs() < 1e-9, "{what}: (B B^-1)[{i}][{j}] = {s}");
                    }
                }
                // difference(q, integrate(q, v, dt)) = v dt.
                let q1 = h.call("integrate", &x);
                let moved = State {
                    q: x.q.clone(),
                    qd: x.qd.clone(),
                    qdd: x.qdd.clone(),
                    tau: x.tau.clone(),
                    q1,
                    dt: x.dt,
                };
                let y = h.call("difference", &moved);
                for (k, yk) in y.iter().enumerate() {
                    let want = x.qd[k] * x.dt;
                    assert!(
                        (yk - want).abs() < 1e-12 * (1.0 + want.abs()),
                        "{what}: difference(q, integrate(q, v, dt))[{k}] = {yk}, v dt = {want}"
                    );
                }
            }
        }
    }
    eprintln!("C = graphs, bit for bit: {compared} outputs");
    assert!(compared >= least, "{compared} outputs compared");
}

/// The floating state `x` with the base twist scaled to rotate by about `angle` rad in `dt`.
fn with_angle(mut x: State, angle: f64) -> State {
    let w: f64 = x.qd[3..6].iter().map(|a| a * a).sum::<f64>().sqrt() * x.dt;
    if w > 0.0 {
        x.qd[3..6].iter_mut().for_each(|a| *a *= angle / w);
    }
    x
}

/// `integrate` and `difference` of the hopper's C equal the checked-in Rust module's (Solo-12,
/// the same hand-written maps: the base part does not depend on the joints) to the last bit,
/// on every branch (rotations of 0, 1e-8, 1e-4, 0.005, 0.3 and 3 rad); `integrate` equals an
/// independent computation, M0 exp(ξ dt) by nalgebra's matrix exponential, to 1e-14; and with
/// ../shared/urdf, every function of Solo-12's C with the Rust trig kernel equals the
/// checked-in module (`--frames FL_FOOT,HR_FOOT`, the same contacts) to the last bit.
#[test]
fn floating_c_equals_the_rust_module_to_the_last_bit() {
    use super::checked_in::solo12_floating as rs;
    use nalgebra::{Matrix3, Matrix4, UnitQuaternion, Vector3};
    let m = model(hopper());
    let files = codegen::generate_c(&m.robot, &c_config(Scalar::F64)).expect("C");
    let mut h = Harness::start("hopper-rs", &files, m.nq, m.nv, &m.specs, true);
    let mut rng = rand::rngs::StdRng::seed_from_u64(2932);
    let (nq, nv) = (m.nq, m.nv);
    let mut worst = 0.0f64;
    let mut compared = 0usize;
    for k in 0..120 {
        let angle = [0.0, 1e-8, 1e-4, 0.005, 0.3, 3.0][k % 6];
        let x = with_angle(random_state(&mut rng, nq, nv, true), angle);
        let y = h.call("integrate", &x);
        // The checked-in module's integrate, the hopper's base and zeros for Solo's joints.
        let mut qs = [0.0; rs::NQ];
        let mut vs = [0.0; rs::NV];
        qs[..7].copy_from_slice(&x.q[..7]);
        vs[..6].copy_from_slice(&x.qd[..6]);
        let ys = rs::integrate(&qs, &vs, x.dt);
        for i in 0..7 {
            assert!(
                y[i].to_bits() == ys[i].to_bits(),
                "integrate[{i}] at {angle} rad: C {:e}, Rust {:e}",
                y[i],
                ys[i]
            );
        }
        for i in 7..nq {
            assert!(
                y[i].to_bits() == (x.q[i] + x.qd[i - 1] * x.dt).to_bits(),
                "integrate[{i}]"
            );
        }
        // Every other state: difference back from the end of that (small) move, so that
        // its branches on the angle are the ones taken too; else from a random q1.
        let x = if (k / 6) % 2 == 0 {
            State { q1: y.clone(), ..x }
        } else {
            x
        };
        let mut q1s = [0.0; rs::NQ];
        q1s[..7].copy_from_slice(&x.q1[..7]);
        let ds = rs::difference(&qs, &q1s);
        let d = h.call("difference", &x);
        for i in 0..6 {
            assert!(
                d[i].to_bits() == ds[i].to_bits(),
                "difference[{i}]: C {:e}, Rust {:e}",
                d[i],
                ds[i]
            );
        }
        for i in 6..nv {
            assert!(
                d[i].to_bits() == (x.q1[i + 1] - x.q[i + 1]).to_bits(),
                "difference[{i}]"
            );
        }
        compared += y.len() + d.len();
        // Independently: M1 = M0 exp(ξ^ dt), ξ = (v, ω) the body twist.
        let quat = |q: &[f64]| {
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
        };
        let r0 = quat(&x.q).to_rotation_matrix().into_inner();
        let mut m0 = Matrix4::identity();
        m0.fixed_view_mut::<3, 3>(0, 0).copy_from(&r0);
        m0.fixed_view_mut::<3, 1>(0, 3)
            .copy_from(&Vector3::new(x.q[0], x.q[1], x.q[2]));
        let (lin, om) = (
            Vector3::new(x.qd[0], x.qd[1], x.qd[2]) * x.dt,
            Vector3::new(x.qd[3], x.qd[4], x.qd[5]) * x.dt,
        );
        let mut xi = Matrix4::zeros();
        xi.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&om.cross_matrix());
        xi.fixed_view_mut::<3, 1>(0, 3).copy_from(&lin);
        let m1 = m0 * xi.exp();
        let r1: Matrix3<f64> = m1.fixed_view::<3, 3>(0, 0).into_owned();
        let got = quat(&y).to_rotation_matrix().into_inner();
        for i in 0..3 {
            worst = worst.max((y[i] - m1[(i, 3)]).abs());
            for j in 0..3 {
                worst = worst.max((got[(i, j)] - r1[(i, j)]).abs());
            }
        }
        let norm = y[3..7].iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "|quaternion| = {norm}");
    }
    eprintln!("integrate against M0 exp(xi dt): worst difference {worst:e}");
    assert!(
        worst < 1e-14,
        "integrate vs the matrix exponential: {worst:e}"
    );
    drop(h);
    // Solo-12 with the checked-in module's settings, every function to the last bit.
    let Some(r) = solo(&["FL_FOOT", "HR_FOOT"]) else {
        return;
    };
    let m = model(r);
    assert_eq!((m.nq, m.nv), (rs::NQ, rs::NV));
    let files = codegen::generate_c(&m.robot, &c_config(Scalar::F64)).expect("C");
    let mut h = Harness::start("solo-rs", &files, m.nq, m.nv, &m.specs, true);
    let flat2 = |a: &[[f64; rs::NV]]| a.iter().flatten().copied().collect::<Vec<f64>>();
    for _ in 0..20 {
        let x = random_state(&mut rng, m.nq, m.nv, true);
        let q: [f64; rs::NQ] = x.q.clone().try_into().expect("NQ");
        let q1: [f64; rs::NQ] = x.q1.clone().try_into().expect("NQ");
        let v = |a: &Vec<f64>| -> [f64; rs::NV] { a.clone().try_into().expect("NV") };
        let (qd, qdd, tau) = (v(&x.qd), v(&x.qdd), v(&x.tau));
        let (a, b) = rs::inverse_dynamics_derivatives(&q, &qd, &qdd);
        let (c, d, e) = rs::forward_dynamics_derivatives(&q, &qd, &tau);
        let (acc, lambda) = rs::contact_dynamics(&q, &qd, &tau);
        let cases: Vec<(&str, Vec<f64>)> = vec![
            (
                "inverse_dynamics",
                rs::inverse_dynamics(&q, &qd, &qdd).to_vec(),
            ),
            ("inertia", flat2(&rs::inertia(&q))),
            ("gravity", rs::gravity(&q).to_vec()),
            ("nonlinear_effects", rs::nonlinear_effects(&q, &qd).to_vec()),
            (
                "forward_dynamics",
                rs::forward_dynamics(&q, &qd, &tau).to_vec(),
            ),
            ("inertia_inverse", flat2(&rs::inertia_inverse(&q))),
            (
                "inverse_dynamics_derivatives",
                [flat2(&a), flat2(&b)].concat(),
            ),
            (
                "forward_dynamics_derivatives",
                [flat2(&c), flat2(&d), flat2(&e)].concat(),
            ),
            (
                "frame_placements",
                rs::frame_placements(&q)
                    .iter()
                    .flatten()
                    .flatten()
                    .copied()
                    .collect(),
            ),
            (
                "frame_jacobians",
                rs::frame_jacobians(&q)
                    .iter()
                    .flatten()
                    .flatten()
                    .copied()
                    .collect(),
            ),
            (
                "frame_drifts",
                rs::frame_drifts(&q, &qd)
                    .iter()
                    .flatten()
                    .copied()
                    .collect(),
            ),
            ("center_of_mass", rs::center_of_mass(&q).to_vec()),
            ("com_jacobian", flat2(&rs::com_jacobian(&q))),
            (
                "centroidal_momentum_matrix",
                flat2(&rs::centroidal_momentum_matrix(&q)),
            ),
            ("centroidal_drift", rs::centroidal_drift(&q, &qd).to_vec()),
            (
                "contact_dynamics",
                [acc.to_vec(), lambda.iter().flatten().copied().collect()].concat(),
            ),
            ("integrate", rs::integrate(&q, &qd, x.dt).to_vec()),
            ("difference", rs::difference(&q, &q1).to_vec()),
        ];
        for (name, want) in cases {
            let got = h.call(name, &x);
            assert_eq!(got.len(), want.len(), "{name}");
            for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!(
                    a.to_bits() == b.to_bits(),
                    "solo12 {name}[{i}]: C {a:e}, Rust {b:e}"
                );
            }
            compared += got.len();
        }
    }
    eprintln!("C = the Rust modules, bit for bit: {compared} outputs");
}

/// The hopper's C against the independent reference (`urdf_ref`'s floating Newton–Euler) at
/// the Rust module's tolerance, and its contact dynamics against the equations it solves,
/// with the C's own B, h and frame Jacobians and drifts: B v̇ + h = τ + J_cᵀ λ and
/// J_c v̇ + J̇_c v = 0 (the contacts are both feet, the hopper's two frames).
#[test]
fn floating_c_meets_the_reference_and_the_contact_equations() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated-examples/fixtures/hopper.urdf"
    );
    let text = std::fs::read_to_string(path).expect("reads");
    let rf = dyngen_tests::urdf_ref::UrdfRef::whole_tree(&text, None, &[], [0.0, 0.0, -9.81])
        .expect("reference");
    let m = model(hopper());
    let files = codegen::generate_c(&m.robot, &c_config(Scalar::F64)).expect("C");
    let mut h = Harness::start("hopper-ref", &files, m.nq, m.nv, &m.specs, false);
    let mut rng = rand::rngs::StdRng::seed_from_u64(2933);
    let nv = m.nv;
    for _ in 0..20 {
        let x = random_state(&mut rng, m.nq, nv, true);
        let tau = h.call("inverse_dynamics", &x);
        dyngen_tests::assert_close(
            "hopper C τ",
            &tau,
            &rf.rnea_floating(&x.q, &x.qd, &x.qdd),
            1e-10,
        );
        let back = h.call(
            "forward_dynamics",
            &State {
                q: x.q.clone(),
                qd: x.qd.clone(),
                qdd: x.qdd.clone(),
                tau: tau.clone(),
                q1: x.q1.clone(),
                dt: x.dt,
            },
        );
        dyngen_tests::assert_close("hopper C FD(τ(a)) = a", &back, &x.qdd, 1e-8);
        let (b, nle) = (h.call("inertia", &x), h.call("nonlinear_effects", &x));
        let cd = h.call("contact_dynamics", &x);
        let (a, lambda) = cd.split_at(nv);
        let (jac, drift) = (h.call("frame_jacobians", &x), h.call("frame_drifts", &x));
        // B v̇ + h − J_cᵀ λ = τ.
        let lhs: Vec<f64> = (0..nv)
            .map(|i| {
                let ba: f64 = (0..nv).map(|j| b[i * nv + j] * a[j]).sum();
                let jl: f64 = (0..2)
                    .flat_map(|c| (0..3).map(move |r| (c, r)))
                    .map(|(c, r)| jac[c * 6 * nv + r * nv + i] * lambda[3 * c + r])
                    .sum();
                ba + nle[i] - jl
            })
            .collect();
        dyngen_tests::assert_close("hopper C B v̇ + h − J_cᵀ λ = τ", &lhs, &x.tau, 1e-9);
        // Each foot's linear acceleration J_c v̇ + J̇_c v is zero.
        for c in 0..2 {
            for r in 0..3 {
                let acc: f64 = (0..nv)
                    .map(|j| jac[c * 6 * nv + r * nv + j] * a[j])
                    .sum::<f64>()
                    + drift[6 * c + r];
                assert!(
                    acc.abs() < 1e-9 * (1.0 + a.iter().fold(0.0f64, |s, v| s.max(v.abs()))),
                    "foot {c} accelerates: {acc}"
                );
            }
        }
    }
}
