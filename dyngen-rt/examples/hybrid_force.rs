//! Hybrid position/force control (hybrid-force-control.md §5) in the constrained simulator.
//!
//! 1. The course's two-link planar arm (robots/planar2.yaml with 1 m links, 2 kg each) slides
//!    its end effector up a wall at x = 1.2 m at 0.2 m/s from a 2 cm initial error while
//!    pressing with 10 N, stepping to 20 N at t = 1 s: (a) the controller's model is exact,
//!    u_λ = λ_d; (b) its link-2 mass and inertia are 20 % off, u_λ = λ_d; (c) as (b) with
//!    the integral force term K_i = 50/s.
//! 2. A PUMA 560 (robots/puma560.yaml) slides its tool along a table (normal −z) at 0.1 m/s
//!    while pressing down with 20 N and holding the tool's yaw; once with viscous friction
//!    only, once with the Coulomb friction too (then joints 1, 4, 6, which hardly move,
//!    chatter about q̇ = 0 and the discontinuous sgn(q̇) seen by the controller at the sample
//!    differs from the one inside the simulator's RK4 stages).
//!
//! ```sh
//! cargo run --release -p dyngen-rt --example hybrid_force [-- OUT_DIR]
//! ```
//!
//! Prints the tracking and force errors, writes one CSV per run (`target/examples/
//! hybrid_force_*.csv`) and the plot `docs/img/hybrid_force.svg` (both to OUT_DIR if given).

#[path = "support/mod.rs"]
mod out;

use std::error::Error;
use std::path::{Path, PathBuf};

use dyngen_rt::adapters::WithFriction;
use dyngen_rt::hybrid::{
    ConstrainedSimulator, Gains, HybridController, Plane, Reference, Task, Wall,
};
use dyngen_rt::Model;
use nalgebra::SVector;
use plotters::prelude::*;

dyngen_macros::dynamics!("../robots/planar2.yaml", runtime = true);
dyngen_macros::dynamics!("../robots/puma560.yaml", runtime = true);

const DT: f64 = 1e-3;

/// One logged sample.
#[derive(Clone, Debug)]
struct Sample {
    t: f64,
    s: Vec<f64>,
    s_d: Vec<f64>,
    s_dot: Vec<f64>,
    lambda: Vec<f64>,
    lambda_d: Vec<f64>,
    violation: f64,
    q: Vec<f64>,
    tau: Vec<f64>,
}

impl Sample {
    fn s_err(&self) -> f64 {
        self.s
            .iter()
            .zip(&self.s_d)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    }
    fn l_err(&self) -> f64 {
        self.lambda
            .iter()
            .zip(&self.lambda_d)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

/// Runs the controller against the simulator for `duration` seconds.
fn run<Pm, Cm, Tk, const N: usize, const M: usize, const K: usize, const L: usize>(
    plant: Pm,
    controller_model: &Cm,
    task: Tk,
    q0: [f64; N],
    gains: Gains<K, L>,
    reference: impl Fn(f64) -> Reference<K, L>,
    duration: f64,
) -> Result<Vec<Sample>, Box<dyn Error>>
where
    Pm: Model<N>,
    Cm: Model<N>,
    Tk: Task<M, K, L> + Clone,
{
    let mut sim = ConstrainedSimulator::new(plant, task.clone(), q0, [0.0; N])?;
    sim.project()?;
    let mut ctl = HybridController::new(task, gains);
    let mut wrench: Option<SVector<f64, M>> = None;
    let mut log = Vec::new();
    let steps = (duration / DT).round() as usize;
    for i in 0..steps {
        let t = i as f64 * DT;
        let r = reference(t);
        let out = ctl.torque(controller_model, sim.q(), sim.qd(), &r, wrench.as_ref(), DT)?;
        let q = sim.q().to_vec();
        let c = sim.step(&out.tau, DT)?;
        wrench = Some(c.wrench);
        log.push(Sample {
            t,
            s: c.s.iter().copied().collect(),
            s_d: r.s.iter().copied().collect(),
            s_dot: c.s_dot.iter().copied().collect(),
            lambda: c.lambda.iter().copied().collect(),
            lambda_d: r.lambda.iter().copied().collect(),
            violation: c.violation.norm(),
            q,
            tau: out.tau.to_vec(),
        });
    }
    Ok(log)
}

/// One CSV per run: t, s, s_d, ṡ, λ, λ_d, q, τ (at the sampling instants) and |φ|.
fn write_csv(path: &Path, log: &[Sample]) {
    let (k, l, n) = (log[0].s.len(), log[0].lambda.len(), log[0].tau.len());
    let mut head = vec!["t".to_string()];
    for (name, count) in [
        ("s", k),
        ("s_d", k),
        ("sdot", k),
        ("lambda", l),
        ("lambda_d", l),
        ("q", n),
        ("tau", n),
    ] {
        head.extend((1..=count).map(|i| format!("{name}{i}")));
    }
    head.push("violation".into());
    let rows: Vec<Vec<f64>> = log
        .iter()
        .map(|s| {
            let mut row = vec![s.t];
            for v in [&s.s, &s.s_d, &s.s_dot, &s.lambda, &s.lambda_d, &s.q, &s.tau] {
                row.extend(v.iter().copied());
            }
            row.push(s.violation);
            row
        })
        .collect();
    out::write_csv(path, &head.join(","), &rows);
}

/// Max of `f` over the samples with t ≥ t0.
fn max_after(log: &[Sample], t0: f64, f: impl Fn(&Sample) -> f64) -> f64 {
    log.iter().filter(|s| s.t >= t0).map(f).fold(0.0, f64::max)
}

fn summary(name: &str, log: &[Sample]) {
    println!(
        "{name:<34} |s−s_d| max after 1 s {:9.2e}   |λ−λ_d| max after 1.5 s {:9.2e} N   max |φ| {:8.1e}",
        max_after(log, 1.0, Sample::s_err),
        max_after(log, 1.5, Sample::l_err),
        max_after(log, 0.0, |s| s.violation),
    );
}

fn planar_ik(p: &planar2::Params, x: f64, y: f64) -> [f64; 2] {
    let c2 = (x * x + y * y - p.a1 * p.a1 - p.a2 * p.a2) / (2.0 * p.a1 * p.a2);
    let q2 = -c2.acos();
    [
        y.atan2(x) - (p.a2 * q2.sin()).atan2(p.a1 + p.a2 * q2.cos()),
        q2,
    ]
}

fn main() -> Result<(), Box<dyn Error>> {
    let (csv_base, svg) = out::paths("hybrid_force");
    let csv_dir: PathBuf = csv_base.parent().map(Path::to_path_buf).unwrap_or_default();

    // 1. Planar arm on a wall.
    let arm = planar2::Params {
        a1: 1.0,
        a2: 1.0,
        l1: 0.5,
        l2: 0.5,
        m1: 2.0,
        m2: 2.0,
        I1: 2.0 / 12.0,
        I2: 2.0 / 12.0,
        g: 9.81,
    };
    let mut wrong = arm;
    wrong.m2 *= 1.2;
    wrong.I2 *= 1.2;
    let wall = Wall::new([1.2, 0.0], [0.0, 1.0], [1.0, 0.0])?;
    let q0 = planar_ik(&arm, 1.2, -0.3);
    let wall_ref = |t: f64| Reference {
        s: SVector::<f64, 1>::new(-0.28 + 0.2 * t),
        s_dot: SVector::<f64, 1>::new(0.2),
        s_ddot: SVector::<f64, 1>::zeros(),
        lambda: SVector::<f64, 1>::new(if t < 1.0 { 10.0 } else { 20.0 }),
    };
    let exact = run(
        arm,
        &arm,
        wall,
        q0,
        Gains::diagonal(400.0, 40.0, 0.0)?,
        wall_ref,
        2.0,
    )?;
    let off = run(
        arm,
        &wrong,
        wall,
        q0,
        Gains::diagonal(400.0, 40.0, 0.0)?,
        wall_ref,
        2.0,
    )?;
    let off_ki = run(
        arm,
        &wrong,
        wall,
        q0,
        Gains::diagonal(400.0, 40.0, 50.0)?,
        wall_ref,
        2.0,
    )?;

    // 2. PUMA 560 on a table.
    let puma = puma560::Robot;
    let qp = [
        0.0,
        core::f64::consts::FRAC_PI_4,
        core::f64::consts::PI,
        0.0,
        core::f64::consts::FRAC_PI_4,
        0.0,
    ];
    let pose = puma.forward_kinematics(&qp);
    let r0: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|j| pose[i][j]));
    let table = Plane::new(
        [pose[0][3], pose[1][3], pose[2][3]],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
        &r0,
    )?;
    let puma_ref = |t: f64| Reference {
        s: SVector::<f64, 3>::new(0.1 * t, 0.0, 0.0),
        s_dot: SVector::<f64, 3>::new(0.1, 0.0, 0.0),
        s_ddot: SVector::<f64, 3>::zeros(),
        lambda: SVector::<f64, 3>::new(20.0, 0.0, 0.0),
    };
    let gains = Gains::diagonal(400.0, 40.0, 0.0)?;
    // Coulomb friction removed, viscous kept (F_v = f(2·1) − f(1)).
    let (f1, f2) = (puma.friction(&[1.0; 6]), puma.friction(&[2.0; 6]));
    let viscous = WithFriction::viscous(puma, core::array::from_fn(|i| f2[i] - f1[i]));
    let table_run = run(viscous, &viscous, table, qp, gains, puma_ref, 2.0)?;
    let table_coulomb = run(puma, &puma, table, qp, gains, puma_ref, 2.0)?;

    println!("hybrid position/force control, 1 kHz, RK4, torque held over each step");
    summary("planar2 wall, exact model", &exact);
    summary("planar2 wall, 20 % model error", &off);
    summary("planar2 wall, 20 % error, K_i = 50", &off_ki);
    summary("puma560 table, viscous friction", &table_run);
    summary("puma560 table, + Coulomb friction", &table_coulomb);

    for (name, log) in [
        ("planar2_exact", &exact),
        ("planar2_model_error", &off),
        ("planar2_model_error_ki", &off_ki),
        ("puma560_table", &table_run),
        ("puma560_table_coulomb", &table_coulomb),
    ] {
        write_csv(&csv_dir.join(format!("hybrid_force_{name}.csv")), log);
    }
    plot(&svg, &exact, &off, &off_ki, &table_run)?;
    println!(
        "wrote {}/hybrid_force_{{planar2_exact,planar2_model_error,planar2_model_error_ki,puma560_table,puma560_table_coulomb}}.csv and {}",
        csv_dir.display(),
        svg.display()
    );
    Ok(())
}

fn plot(
    path: &Path,
    exact: &[Sample],
    off: &[Sample],
    off_ki: &[Sample],
    puma: &[Sample],
) -> Result<(), Box<dyn Error>> {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(450);
    let t_end = exact.last().map_or(1.0, |s| s.t);

    let mut c = ChartBuilder::on(&left)
        .caption("tracking error |s − s_d| (m)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..t_end, (1e-9..1e-1).log_scale())?;
    c.configure_mesh()
        .x_desc("t (s)")
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    let floor = |x: f64| x.max(1e-9);
    for (log, colour, label) in [
        (exact, &BLUE, "planar2, exact model"),
        (off_ki, &RED, "planar2, 20 % error, K_i"),
        (puma, &GREEN, "puma560 table (viscous)"),
    ] {
        c.draw_series(LineSeries::new(
            log.iter().map(|s| (s.t, floor(s.s_err()))),
            colour,
        ))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;

    let mut c = ChartBuilder::on(&right)
        .caption("planar2 wall force λ (N)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..t_end, 8.0..22.0)?;
    c.configure_mesh().x_desc("t (s)").draw()?;
    let black = BLACK.stroke_width(2);
    for (log, style, label, desired) in [
        (exact, black, "λ_d", true),
        (exact, BLUE.stroke_width(1), "exact model", false),
        (off, MAGENTA.stroke_width(1), "20 % error, K_i = 0", false),
        (off_ki, RED.stroke_width(1), "20 % error, K_i = 50", false),
    ] {
        let pts = log
            .iter()
            .step_by(4)
            .map(|s| (s.t, if desired { s.lambda_d[0] } else { s.lambda[0] }));
        c.draw_series(LineSeries::new(pts, style))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
