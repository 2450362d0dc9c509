//! The simulator and the operational-space model on generated code (`runtime = true`):
//! the energy and tracking criteria for puma560 and planar2.

use dyngen_rt::adapters::WithFriction;
use dyngen_rt::opspace::{operational_space, Orientation, Task};
use dyngen_rt::sim::{ComputedTorque, CosineSwing, Passive, Reference, SimOptions, Simulator};
use dyngen_rt::Model;
use generated_examples::{planar2, puma560};

const PLANAR2: planar2::Params = planar2::Params {
    a1: 1.0,
    a2: 0.8,
    l1: 0.5,
    l2: 0.4,
    m1: 2.0,
    m2: 1.5,
    I1: 0.2,
    I2: 0.1,
    g: 9.81,
};

const PUMA_Q0: [f64; 6] = [0.0, 0.5, 0.3, 0.0, 0.4, 0.0];

/// max |E − E0| / max(|E0|, max T) over a passive run, and the wall time per step.
fn drift<M: Model<N>, const N: usize>(m: &M, q0: [f64; N], seconds: f64) -> (f64, f64) {
    let mut sim = Simulator::new(m, SimOptions::rk4(1e-3), q0, [0.0; N]).unwrap();
    let e0 = sim.energy();
    let (mut worst, mut tmax) = (0.0f64, 0.0f64);
    let start = std::time::Instant::now();
    sim.run(seconds, &mut Passive, |s, _| {
        let t = m.kinetic_energy(&s.q, &s.qd);
        worst = worst.max((t + m.potential_energy(&s.q) - e0).abs());
        tmax = tmax.max(t);
    })
    .unwrap();
    let per_step = start.elapsed().as_secs_f64() / (seconds * 1e3);
    (worst / e0.abs().max(tmax), per_step)
}

#[test]
fn passive_energy_drift_below_1e_6_over_10_s() {
    let (d, us) = drift(&PLANAR2, [0.3, 0.2], 10.0);
    eprintln!(
        "planar2 (generated): relative energy drift {d:.2e} over 10 s at 1 kHz, RK4 ({:.2} µs/step incl. energies)",
        us * 1e6
    );
    assert!(d < 1e-6, "{d}");
    let m = WithFriction::none(puma560::Robot);
    let (d, us) = drift(&m, PUMA_Q0, 10.0);
    eprintln!(
        "puma560 (generated, friction removed): relative energy drift {d:.2e} over 10 s at 1 kHz, RK4 ({:.2} µs/step incl. energies)",
        us * 1e6
    );
    assert!(d < 1e-6, "{d}");
}

#[test]
fn viscous_friction_energy_decreases() {
    let m = WithFriction::viscous(puma560::Robot, [2.0, 3.0, 1.0, 0.2, 0.2, 0.1]);
    let mut sim = Simulator::new(
        &m,
        SimOptions::rk4(1e-3),
        PUMA_Q0,
        [1.0, 0.0, -1.0, 2.0, 0.0, 1.0],
    )
    .unwrap();
    let (mut prev, mut ups, mut first) = (f64::INFINITY, 0, None);
    sim.run(5.0, &mut Passive, |s, _| {
        let e = m.kinetic_energy(&s.q, &s.qd) + m.potential_energy(&s.q);
        first.get_or_insert(e);
        ups += usize::from(e > prev);
        prev = e;
    })
    .unwrap();
    assert_eq!(ups, 0);
    assert!(prev < first.unwrap());
}

#[test]
fn computed_torque_tracks_below_1e_6_rad() {
    let r = CosineSwing {
        q0: PUMA_Q0,
        amplitude: [0.4, -0.3, 0.3, 0.5, 0.3, 0.6],
        omega: [2.0, 3.0, 2.5, 4.0, 3.5, 5.0],
    };
    // The description's friction (viscous + Coulomb) is in the model and in the controller.
    let m = puma560::Robot;
    let mut ctrl = ComputedTorque::critically_damped(&m, r, 20.0);
    let mut sim = Simulator::new(&m, SimOptions::rk4(1e-3), r.q0, [0.0; 6]).unwrap();
    let mut worst = 0.0f64;
    sim.run(5.0, &mut ctrl, |s, _| {
        let (qr, _, _) = r.at(s.t);
        for i in 0..6 {
            worst = worst.max((qr[i] - s.q[i]).abs());
        }
    })
    .unwrap();
    eprintln!("puma560 (generated) computed torque, 5 s: max |q_d − q| = {worst:.2e} rad");
    assert!(worst < 1e-6, "{worst}");
    // Starting 0.1 rad off the reference: the error decays as (1 + ω t) e^{−ω t}.
    let mut q0 = r.q0;
    q0[1] += 0.1;
    let mut sim = Simulator::new(&m, SimOptions::rk4(1e-3), q0, [0.0; 6]).unwrap();
    let mut ctrl = ComputedTorque::critically_damped(&m, r, 20.0);
    let mut late = 0.0f64;
    sim.run(2.0, &mut ctrl, |s, _| {
        let (qr, _, _) = r.at(s.t);
        let e = (qr[1] - s.q[1]).abs();
        let expected = 0.1 * (1.0 + 20.0 * s.t) * (-20.0 * s.t).exp();
        assert!(
            (e - expected).abs() < 1e-6,
            "t = {}: {e} vs {expected}",
            s.t
        );
        if s.t > 1.0 {
            late = late.max(e);
        }
    })
    .unwrap();
    assert!(late < 1e-6);
}

#[test]
fn operational_space_on_generated_puma() {
    let m = puma560::Robot;
    let q = [0.3, -0.6, 0.4, 0.5, 0.8, -0.2];
    let qd = [0.4, -0.3, 0.6, -0.8, 0.5, 0.9];
    for o in [Orientation::Geometric, Orientation::EulerZyz] {
        let task = Task::<6>::leading(o).unwrap();
        let os = operational_space(&WithFriction::none(m), &task, &q, &qd).unwrap();
        let tau = [10.0, -20.0, 5.0, 1.0, -0.5, 0.2];
        let qdd = WithFriction::none(m).forward_dynamics(&q, &qd, &tau);
        let back = os.joint_torque(&os.inverse_dynamics(&os.task_acceleration(&qdd)));
        for i in 0..6 {
            assert!((back[i] - tau[i]).abs() < 1e-8 * (1.0 + tau[i].abs()));
        }
    }
}
