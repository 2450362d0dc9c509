//! Computed-torque tracking on the PUMA 560 (generated code, with its friction): exact
//! model, a controller that ignores friction, and the exact controller sampled at 1 kHz
//! (zero-order hold). Reference: q_d = q0 + A (1 − cos ω t) per joint; ω_n = 20 rad/s.
//!
//! `cargo run -p dyngen-rt --example computed_torque [-- OUT_DIR]`

#[path = "support/mod.rs"]
mod out;

use dyngen_cli::simulate::{plot_svg, Panel};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{ComputedTorque, CosineSwing, Reference, Sampling, SimOptions, Simulator};
use dyngen_rt::Model;
use generated_examples::puma560;

fn run<C: Model<6>>(
    ctrl_model: &C,
    r: CosineSwing<6>,
    sampling: Sampling,
) -> (Vec<Vec<f64>>, Vec<[f64; 6]>) {
    let plant = puma560::Robot;
    let mut ctrl = ComputedTorque::critically_damped(ctrl_model, r, 20.0);
    let opts = SimOptions {
        sampling,
        ..SimOptions::rk4(1e-3)
    };
    let mut sim = Simulator::new(&plant, opts, r.q0, [0.0; 6]).expect("valid start");
    let (mut rows, mut errs) = (Vec::new(), Vec::new());
    sim.run(4.0, &mut ctrl, |s, tau| {
        let (t, u) = (
            plant.kinetic_energy(&s.q, &s.qd),
            plant.potential_energy(&s.q),
        );
        let mut row = vec![s.t];
        row.extend(s.q.iter().chain(&s.qd).chain(tau));
        row.extend([t, u, t + u]);
        rows.push(row);
        let (qr, _, _) = r.at(s.t);
        errs.push(std::array::from_fn(|i| qr[i] - s.q[i]));
    })
    .expect("simulation");
    (rows, errs)
}

fn max_err(e: &[[f64; 6]]) -> f64 {
    e.iter().flatten().fold(0.0, |a, b| a.max(b.abs()))
}

fn main() {
    let r = CosineSwing {
        q0: [0.0, 0.5, 0.3, 0.0, 0.4, 0.0],
        amplitude: [0.4, -0.3, 0.3, 0.5, 0.3, 0.6],
        omega: [2.0, 3.0, 2.5, 4.0, 3.5, 5.0],
    };
    let (rows, exact) = run(&puma560::Robot, r, Sampling::Continuous);
    let (_, nofric) = run(&WithFriction::none(puma560::Robot), r, Sampling::Continuous);
    let (_, zoh) = run(&puma560::Robot, r, Sampling::ZeroOrderHold);
    println!("PUMA 560 computed torque, 4 s, RK4 at 1 kHz, Kp = 400, Kd = 40:");
    println!(
        "  exact model, continuous:          max |q_d - q| = {:.2e} rad",
        max_err(&exact)
    );
    println!(
        "  exact model, zero-order hold 1 kHz: max |q_d - q| = {:.2e} rad",
        max_err(&zoh)
    );
    println!(
        "  controller without friction:      max |q_d - q| = {:.2e} rad",
        max_err(&nofric)
    );
    let (csv, svg) = out::paths("computed_torque");
    out::write_csv(&csv, &dyngen_cli::simulate::csv_header(6), &rows);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let col = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<_>>();
    let err = |e: &[[f64; 6]], i: usize| e.iter().map(|x| x[i] * 1e3).collect::<Vec<_>>();
    let panels = [
        Panel {
            title: "joint positions (tracking q0 + A (1 - cos wt))".into(),
            y_label: "q (rad)".into(),
            series: (0..6)
                .map(|i| (format!("q{}", i + 1), col(1 + i)))
                .collect(),
        },
        Panel {
            title: "tracking error of a controller that ignores friction".into(),
            y_label: "q_d - q (mrad)".into(),
            series: (0..6)
                .map(|i| (format!("e{}", i + 1), err(&nofric, i)))
                .collect(),
        },
        Panel {
            title: "tracking error, exact model sampled at 1 kHz (zero-order hold)".into(),
            y_label: "q_d - q (mrad)".into(),
            series: (0..6)
                .map(|i| (format!("e{}", i + 1), err(&zoh, i)))
                .collect(),
        },
    ];
    plot_svg(&svg, "PUMA 560, computed torque", &t, &panels).expect("plot");
    println!("wrote {} and {}", csv.display(), svg.display());
}
