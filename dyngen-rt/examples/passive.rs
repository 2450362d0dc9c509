//! Passive simulation (τ = 0) of the PUMA 560 from generated code, friction removed: the arm
//! falls under gravity and the total energy E = T + U stays constant (RK4, 1 kHz).
//!
//! `cargo run -p dyngen-rt --example passive [-- OUT_DIR]`

#[path = "support/mod.rs"]
mod out;

use dyngen_cli::simulate::{plot_svg, Panel};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{Passive, SimOptions, Simulator};
use dyngen_rt::Model;
use generated_examples::puma560;

fn main() {
    let m = WithFriction::none(puma560::Robot);
    let q0 = [0.0, 0.5, 0.3, 0.0, 0.4, 0.0];
    let mut sim = Simulator::new(&m, SimOptions::rk4(1e-3), q0, [0.0; 6]).expect("valid start");
    let mut rows = Vec::new();
    let start = std::time::Instant::now();
    sim.run(5.0, &mut Passive, |s, tau| {
        let (t, u) = (m.kinetic_energy(&s.q, &s.qd), m.potential_energy(&s.q));
        let mut r = vec![s.t];
        r.extend(s.q.iter().chain(&s.qd).chain(tau));
        r.extend([t, u, t + u]);
        rows.push(r);
    })
    .expect("simulation");
    let wall = start.elapsed().as_secs_f64();
    let e0 = rows[0][21];
    let tmax = rows.iter().map(|r| r[19]).fold(0.0, f64::max);
    let drift = rows.iter().map(|r| (r[21] - e0).abs()).fold(0.0, f64::max);
    println!(
        "PUMA 560, tau = 0, no friction, RK4 at 1 kHz for 5 s: {} steps in {:.1} ms",
        rows.len() - 1,
        wall * 1e3
    );
    println!(
        "E(0) = {e0:.6} J, max T = {tmax:.3} J, max |E - E(0)| = {drift:.2e} J ({:.1e} relative)",
        drift / e0.abs().max(tmax)
    );
    let (csv, svg) = out::paths("passive");
    out::write_csv(&csv, &dyngen_cli::simulate::csv_header(6), &rows);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let col = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<_>>();
    let panels = [
        Panel {
            title: "joint positions".into(),
            y_label: "q (rad)".into(),
            series: (0..6)
                .map(|i| (format!("q{}", i + 1), col(1 + i)))
                .collect(),
        },
        Panel {
            title: "energy (E = T + U is conserved)".into(),
            y_label: "J".into(),
            series: vec![
                ("T".into(), col(19)),
                ("U".into(), col(20)),
                ("E".into(), col(21)),
            ],
        },
    ];
    plot_svg(
        &svg,
        "PUMA 560, passive (tau = 0, no friction)",
        &t,
        &panels,
    )
    .expect("plot");
    println!("wrote {} and {}", csv.display(), svg.display());
}
