//! Physics of the simulator on the robots of `robots/` (interpreted lowered models): energy
//! conservation without torque and friction, dissipation with viscous friction, the energy
//! balance, and computed-torque tracking on the nominal model.

use dyngen::{Config, Robot};
use dyngen_cli::simulate::Interpreter;
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{ComputedTorque, CosineSwing, Passive, Reference, SimOptions, Simulator};
use dyngen_rt::Model;

fn robot(name: &str, set: &[(&str, &str)]) -> Interpreter {
    let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let opts = {
        let mut conf = Config::new();
        for (n, v) in set {
            conf.value(*n, *v);
        }
        conf
    };
    Interpreter::new(&Robot::from_file(&path, &opts).unwrap()).unwrap()
}

const PLANAR2: [(&str, &str); 9] = [
    ("a1", "1"),
    ("a2", "0.8"),
    ("l1", "0.5"),
    ("l2", "0.4"),
    ("m1", "2"),
    ("m2", "1.5"),
    ("I1", "0.2"),
    ("I2", "0.1"),
    ("g", "9.81"),
];

/// max |E − E0| / max(|E0|, max T) over a passive run of `duration` at 1 kHz (RK4).
fn drift<M: Model<N>, const N: usize>(m: &M, q0: [f64; N], duration: f64) -> f64 {
    let mut sim = Simulator::new(m, SimOptions::rk4(1e-3), q0, [0.0; N]).unwrap();
    let e0 = sim.energy();
    let (mut worst, mut tmax) = (0.0f64, 0.0f64);
    sim.run(duration, &mut Passive, |s, _| {
        let t = m.kinetic_energy(&s.q, &s.qd);
        worst = worst.max((t + m.potential_energy(&s.q) - e0).abs());
        tmax = tmax.max(t);
    })
    .unwrap();
    worst / e0.abs().max(tmax)
}

#[test]
fn energy_is_conserved_without_torque_and_friction() {
    let p = robot("planar2", &PLANAR2);
    let d = drift(&p.model::<2>().unwrap(), [0.3, 0.2], 10.0);
    eprintln!("planar2: relative energy drift over 10 s at 1 kHz (RK4): {d:.2e}");
    assert!(d < 1e-6, "{d}");
    let puma = robot("puma560", &[]);
    let m = WithFriction::none(puma.model::<6>().unwrap());
    let d = drift(&m, [0.0, 0.5, 0.3, 0.0, 0.4, 0.0], 10.0);
    eprintln!("puma560: relative energy drift over 10 s at 1 kHz (RK4): {d:.2e}");
    assert!(d < 1e-6, "{d}");
}

#[test]
fn viscous_friction_dissipates_monotonically() {
    let puma = robot("puma560", &[]);
    let m = WithFriction::viscous(puma.model::<6>().unwrap(), [2.0, 3.0, 1.0, 0.2, 0.2, 0.1]);
    let q0 = [0.0, 0.5, 0.3, 0.0, 0.4, 0.0];
    let mut sim = Simulator::new(
        &m,
        SimOptions::rk4(1e-3),
        q0,
        [1.0, 0.0, -1.0, 2.0, 0.0, 1.0],
    )
    .unwrap();
    let (mut prev, mut ups) = (f64::INFINITY, 0);
    sim.run(3.0, &mut Passive, |s, _| {
        let e = m.kinetic_energy(&s.q, &s.qd) + m.potential_energy(&s.q);
        if e > prev {
            ups += 1;
        }
        prev = e;
    })
    .unwrap();
    assert_eq!(ups, 0);
}

#[test]
fn energy_balance_with_the_description_friction() {
    // PUMA 560 with its own viscous and Coulomb friction, τ(t) smooth:
    // dT/dt = q̇ᵀ (τ − F_v q̇ − f_s − g), dT/dt by a five-point stencil. Where a joint is
    // near q̇ = 0 the Coulomb term switches inside a step (a fixed-step integrator chatters
    // there, stick–slip): those windows are left out, and must be the minority.
    let puma = robot("puma560", &[]);
    let m = puma.model::<6>().unwrap();
    let dt = 1e-4;
    let mut ctrl = |t: f64, q: &[f64; 6], qd: &[f64; 6]| {
        let (g, f) = (m.gravity(q), m.friction(qd));
        let mut tau = [0.0; 6];
        for i in 0..6 {
            tau[i] = g[i] + f[i] + 5.0 * (t * (1.0 + i as f64)).sin();
        }
        tau
    };
    let q0 = [0.0, 0.5, 0.3, 0.0, 0.4, 0.0];
    let qd0 = [1.0, -1.0, 1.5, 2.0, -2.0, 3.0];
    let mut sim = Simulator::new(&m, SimOptions::rk4(dt), q0, qd0).unwrap();
    let mut rows: Vec<(f64, f64, bool)> = Vec::new(); // (T, power, a joint near rest)
    sim.run(0.3, &mut ctrl, |s, tau| {
        let f = m.friction(&s.qd);
        let g = m.gravity(&s.q);
        let p: f64 = (0..6).map(|i| s.qd[i] * (tau[i] - f[i] - g[i])).sum();
        let near = s.qd.iter().any(|v| v.abs() < 1e-2);
        rows.push((m.kinetic_energy(&s.q, &s.qd), p, near));
    })
    .unwrap();
    let pmax = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let (mut worst, mut checked) = (0.0f64, 0);
    for k in 3..rows.len() - 3 {
        if rows[k - 3..=k + 3].iter().any(|r| r.2) {
            continue;
        }
        let dtdt = (rows[k - 2].0 - 8.0 * rows[k - 1].0 + 8.0 * rows[k + 1].0 - rows[k + 2].0)
            / (12.0 * dt);
        worst = worst.max((dtdt - rows[k].1).abs());
        checked += 1;
    }
    eprintln!(
        "puma560 energy balance: max residual {worst:.2e} W (max power {pmax:.1} W) at \
         {checked} of {} samples",
        rows.len()
    );
    assert!(checked > rows.len() / 2, "{checked}");
    assert!(worst < 1e-8 * pmax, "{worst} vs {pmax}");
}

#[test]
fn computed_torque_tracks_on_the_nominal_model() {
    let puma = robot("puma560", &[]);
    let m = puma.model::<6>().unwrap();
    let r = CosineSwing {
        q0: [0.0, 0.5, 0.3, 0.0, 0.4, 0.0],
        amplitude: [0.4, -0.3, 0.3, 0.5, 0.3, 0.6],
        omega: [2.0, 3.0, 2.5, 4.0, 3.5, 5.0],
    };
    let mut ctrl = ComputedTorque::critically_damped(&m, r, 20.0);
    let mut sim = Simulator::new(&m, SimOptions::rk4(1e-3), r.q0, [0.0; 6]).unwrap();
    let mut worst = 0.0f64;
    sim.run(2.0, &mut ctrl, |s, _| {
        let (qr, _, _) = r.at(s.t);
        for i in 0..6 {
            worst = worst.max((qr[i] - s.q[i]).abs());
        }
    })
    .unwrap();
    eprintln!("puma560 computed torque (with friction): max |q_d − q| = {worst:.2e} rad");
    assert!(worst < 1e-6, "{worst}");
}
