//! Identification on simulated data: the PUMA 560 (generated code, with friction) tracks an
//! exciting trajectory under computed torque (RK4, 1 kHz); q, q̇ and τ are sampled at
//! 100 Hz, q̈ by central differences of q̇, τ with 1 % noise; `dyngen::identify` recovers
//! the 52 base parameters, checked against the description's π_b and by the torque it
//! predicts.
//!
//! `cargo run -p dyngen-rt --example identification [-- OUT_DIR]`

#[path = "support/mod.rs"]
mod out;

use dyngen::identify::{identify, Sample};
use dyngen::{Config, Robot};
use dyngen_cli::simulate::{plot_svg, Panel};
use dyngen_rt::sim::{ComputedTorque, SimOptions, Simulator};
use generated_examples::puma560;

const Q0: [f64; 6] = [0.0, 0.5, 0.3, 0.0, 0.4, 0.0];
const HARMONICS: usize = 5;
const F0: f64 = 0.1; // Hz

/// q_i = q0_i + Σ_l (0.5 / l) sin(2π f0 l t + φ_il), and its derivatives.
fn exciting(t: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let (mut q, mut qd, mut qdd) = (Q0, [0.0; 6], [0.0; 6]);
    for i in 0..6 {
        for l in 1..=HARMONICS {
            let w = 2.0 * std::f64::consts::PI * F0 * l as f64;
            let a = 0.5 / l as f64;
            let ph = 0.9 * i as f64 + 1.7 * l as f64 + 0.3 * (i * l) as f64;
            let (s, c) = (w * t + ph).sin_cos();
            q[i] += a * s;
            qd[i] += a * w * c;
            qdd[i] -= a * w * w * s;
        }
    }
    (q, qd, qdd)
}

/// A deterministic standard normal sequence (xorshift + Box–Muller).
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

fn main() {
    let m = puma560::Robot;
    let dt = 1e-3;
    let mut ctrl = ComputedTorque::critically_damped(&m, exciting, 20.0);
    let (q_start, qd_start, _) = exciting(0.0);
    let mut sim = Simulator::new(&m, SimOptions::rk4(dt), q_start, qd_start).expect("start");
    let mut states = Vec::new();
    sim.run(1.0 / F0, &mut ctrl, |s, tau| states.push((s.q, s.qd, *tau)))
        .expect("simulation");
    // Samples at 100 Hz; q̈ by central differences of q̇ at 1 kHz.
    let mut clean = Vec::new();
    let mut times = Vec::new();
    for k in (10..states.len() - 1).step_by(10) {
        let qdd: Vec<f64> = (0..6)
            .map(|i| (states[k + 1].1[i] - states[k - 1].1[i]) / (2.0 * dt))
            .collect();
        clean.push(Sample {
            q: states[k].0.to_vec(),
            qd: states[k].1.to_vec(),
            qdd,
            tau: states[k].2.to_vec(),
        });
        times.push(k as f64 * dt);
    }
    let rms: Vec<f64> = (0..6)
        .map(|i| {
            (clean.iter().map(|s| s.tau[i] * s.tau[i]).sum::<f64>() / clean.len() as f64).sqrt()
        })
        .collect();
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let noisy: Vec<Sample> = clean
        .iter()
        .map(|s| {
            let mut n = s.clone();
            for i in 0..6 {
                n.tau[i] += 0.01 * rms[i] * noise.normal();
            }
            n
        })
        .collect();
    let robot = Robot::from_file(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml"),
        &Config::new(),
    )
    .expect("robot");
    let truth = puma560::PIB;
    println!(
        "PUMA 560: {} samples at 100 Hz over {} s of computed-torque tracking (RK4, 1 kHz)",
        clean.len(),
        1.0 / F0
    );
    let mut predicted = Vec::new();
    for (label, data) in [("exact torques", &clean), ("1 % torque noise", &noisy)] {
        let id = identify(&robot, data).expect("identification");
        assert_eq!(id.pib.len(), truth.len());
        let err = id
            .pib
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm = truth.iter().map(|b| b * b).sum::<f64>().sqrt();
        // Torque prediction Y_b π̂_b against the exact torque.
        let mut tau_err = 0.0f64;
        let mut pred = Vec::new();
        for s in &clean {
            let q: [f64; 6] = s.q.clone().try_into().expect("6");
            let qd: [f64; 6] = s.qd.clone().try_into().expect("6");
            let qdd: [f64; 6] = s.qdd.clone().try_into().expect("6");
            let y = puma560::base_regressor(&q, &qd, &qdd);
            let t: [f64; 6] =
                std::array::from_fn(|i| (0..truth.len()).map(|j| y[i][j] * id.pib[j]).sum());
            for i in 0..6 {
                tau_err = tau_err.max((t[i] - s.tau[i]).abs() / rms[i]);
            }
            pred.push(t);
        }
        println!(
            "  {label}: cond(Y_b) = {:.3e}, residual = {:.3e}, |pi_b - pi_b_true| / |pi_b_true| = {:.2e}, max torque prediction error = {:.2e} of the joint RMS",
            id.cond,
            id.residual,
            err / norm,
            tau_err
        );
        for w in &id.warnings {
            println!("    warning: {w}");
        }
        predicted = pred;
    }
    let (csv, svg) = out::paths("identification");
    let mut header = dyngen::identify::csv_header(6).join(",");
    header.insert_str(0, "t,");
    let rows: Vec<Vec<f64>> = noisy
        .iter()
        .zip(&times)
        .map(|(s, &t)| {
            let mut r = vec![t];
            r.extend(s.q.iter().chain(&s.qd).chain(&s.qdd).chain(&s.tau));
            r
        })
        .collect();
    out::write_csv(&csv, &header, &rows);
    let panels: Vec<Panel> = (0..3)
        .map(|i| Panel {
            title: format!(
                "joint {}: measured torque (1 % noise) and Y_b pi_b identified",
                i + 1
            ),
            y_label: "tau (N m)".into(),
            series: vec![
                ("measured".into(), noisy.iter().map(|s| s.tau[i]).collect()),
                ("predicted".into(), predicted.iter().map(|t| t[i]).collect()),
            ],
        })
        .collect();
    plot_svg(
        &svg,
        "PUMA 560, identification on simulated data",
        &times,
        &panels,
    )
    .expect("plot");
    println!("wrote {} and {}", csv.display(), svg.display());
}
