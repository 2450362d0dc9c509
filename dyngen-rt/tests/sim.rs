//! Simulation tests on the hand-written course planar arm (independent of the generator).

use crate::common;

use common::{Planar2, PLANAR2};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{
    ComputedTorque, CosineSwing, GravityCompensation, Passive, SimError, SimOptions, Simulator,
};
use dyngen_rt::Model;

/// max |E − E0| / max(|E0|, max T) over a passive run.
fn passive_drift<M: Model<N>, const N: usize>(
    m: &M,
    opts: SimOptions,
    q0: [f64; N],
    duration: f64,
) -> f64 {
    let mut sim = Simulator::new(m, opts, q0, [0.0; N]).unwrap();
    let e0 = sim.energy();
    let (mut worst, mut tmax) = (0.0f64, 0.0f64);
    sim.run(duration, &mut Passive, |s, _| {
        let t = m.kinetic_energy(&s.q, &s.qd);
        let e = t + m.potential_energy(&s.q);
        worst = worst.max((e - e0).abs());
        tmax = tmax.max(t);
    })
    .unwrap();
    worst / e0.abs().max(tmax)
}

#[test]
fn rk4_conserves_energy() {
    let d = passive_drift(&PLANAR2, SimOptions::rk4(1e-3), [0.3, 0.2], 10.0);
    eprintln!("planar2 (hand-written) RK4 10 s @ 1 kHz: relative energy drift {d:.3e}");
    assert!(d < 1e-6, "drift {d}");
}

#[test]
fn semi_implicit_euler_energy_bounded() {
    let d = passive_drift(&PLANAR2, SimOptions::euler(1e-3), [0.3, 0.2], 10.0);
    eprintln!(
        "planar2 (hand-written) semi-implicit Euler 10 s @ 1 kHz: relative energy error {d:.3e}"
    );
    assert!(d < 0.1, "drift {d}");
}

#[test]
fn viscous_friction_dissipates() {
    let m = WithFriction::viscous(PLANAR2, [0.5, 0.3]);
    let mut sim = Simulator::new(&m, SimOptions::rk4(1e-3), [0.3, 0.2], [1.0, -2.0]).unwrap();
    let mut prev = f64::INFINITY;
    let mut violations = 0;
    let e0 = sim.energy();
    sim.run(10.0, &mut Passive, |s, _| {
        let e = m.kinetic_energy(&s.q, &s.qd) + m.potential_energy(&s.q);
        if e > prev {
            violations += 1;
        }
        prev = e;
    })
    .unwrap();
    assert_eq!(violations, 0);
    assert!(prev < e0 - 1.0);
}

#[test]
fn energy_balance_along_a_trajectory() {
    // ½ d/dt(q̇ᵀ B q̇) = q̇ᵀ (τ − F_v q̇ − f_s − g) with τ(t), viscous and Coulomb friction.
    let m = WithFriction::new(PLANAR2, [0.4, 0.2], [0.3, 0.1]);
    let mut ctrl =
        |t: f64, _q: &[f64; 2], _qd: &[f64; 2]| [8.0 * t.sin() + 20.0, 3.0 * (2.0 * t).cos()];
    let dt = 1e-4;
    let mut sim = Simulator::new(&m, SimOptions::rk4(dt), [0.3, 0.2], [0.5, 0.0]).unwrap();
    let mut rows: Vec<(f64, f64)> = Vec::new(); // (T, power)
    sim.run(2.0, &mut ctrl, |s, tau| {
        let f = m.friction(&s.qd);
        let g = m.gravity(&s.q);
        let p: f64 = (0..2).map(|i| s.qd[i] * (tau[i] - f[i] - g[i])).sum();
        rows.push((m.kinetic_energy(&s.q, &s.qd), p));
    })
    .unwrap();
    let pmax = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for k in 1..rows.len() - 1 {
        let dtdt = (rows[k + 1].0 - rows[k - 1].0) / (2.0 * dt);
        // Central differences straddle a sign change of q̇ (Coulomb jump): skip those.
        let jump = (rows[k + 1].1 - rows[k - 1].1).abs() > 1e-2 * pmax;
        if !jump {
            worst = worst.max((dtdt - rows[k].1).abs());
        }
    }
    eprintln!("energy balance: max |dT/dt − q̇ᵀ(τ − f − g)| = {worst:.3e} (max power {pmax:.3})");
    assert!(worst < 1e-5 * pmax, "{worst} vs {pmax}");
}

fn tracking_error<M: Model<N>, const N: usize>(
    m: &M,
    opts: SimOptions,
    reference: CosineSwing<N>,
    duration: f64,
) -> f64 {
    let mut ctrl = ComputedTorque::critically_damped(m, reference, 20.0);
    let mut sim = Simulator::new(m, opts, reference.q0, [0.0; N]).unwrap();
    let mut worst = 0.0f64;
    sim.run(duration, &mut ctrl, |s, _| {
        let (qr, _, _) = dyngen_rt::sim::Reference::at(&reference, s.t);
        for i in 0..N {
            worst = worst.max((qr[i] - s.q[i]).abs());
        }
    })
    .unwrap();
    worst
}

#[test]
fn computed_torque_tracks() {
    let r = CosineSwing {
        q0: [0.3, 0.2],
        amplitude: [0.5, -0.4],
        omega: [2.0, 3.0],
    };
    let e = tracking_error(&PLANAR2, SimOptions::rk4(1e-3), r, 5.0);
    eprintln!("computed torque (continuous): max |q_d − q| = {e:.3e} rad");
    assert!(e < 1e-6);
    let mut zoh = SimOptions::rk4(1e-3);
    zoh.sampling = dyngen_rt::sim::Sampling::ZeroOrderHold;
    let e = tracking_error(&PLANAR2, zoh, r, 5.0);
    eprintln!("computed torque (zero-order hold at 1 kHz): max |q_d − q| = {e:.3e} rad");
    assert!(e < 1e-3);
}

#[test]
fn gravity_compensation_holds_still() {
    let mut ctrl = GravityCompensation::new(&PLANAR2);
    let mut sim = Simulator::new(&PLANAR2, SimOptions::rk4(1e-3), [0.3, 0.2], [0.0; 2]).unwrap();
    for _ in 0..1000 {
        sim.step(&mut ctrl).unwrap();
    }
    let s = sim.state();
    assert!((s.q[0] - 0.3).abs() < 1e-12 && (s.q[1] - 0.2).abs() < 1e-12);
    // With PD: converges to the set point.
    let mut ctrl = GravityCompensation::new(&PLANAR2).with_pd([1.0, -0.5], [100.0; 2], [20.0; 2]);
    for _ in 0..5000 {
        sim.step(&mut ctrl).unwrap();
    }
    let s = sim.state();
    assert!(
        (s.q[0] - 1.0).abs() < 1e-4 && (s.q[1] + 0.5).abs() < 1e-4,
        "{s:?}"
    );
}

/// B ≡ 0: forward dynamics divides by zero.
struct Degenerate;
impl Model<2> for Degenerate {
    fn inverse_dynamics(&self, _: &[f64; 2], _: &[f64; 2], _: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn inertia(&self, _: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0; 2]; 2]
    }
    fn coriolis(&self, _: &[f64; 2], _: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0; 2]; 2]
    }
    fn gravity(&self, _: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn friction(&self, _: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn forward_dynamics(&self, _: &[f64; 2], _: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        [tau[0] / 0.0, tau[1] / 0.0]
    }
    fn forward_kinematics(&self, _: &[f64; 2]) -> [[f64; 4]; 4] {
        [[0.0; 4]; 4]
    }
    fn jacobian(&self, _: &[f64; 2]) -> [[f64; 2]; 6] {
        [[0.0; 2]; 6]
    }
    fn jacobian_dot_qdot(&self, _: &[f64; 2], _: &[f64; 2]) -> [f64; 6] {
        [0.0; 6]
    }
    fn kinetic_energy(&self, _: &[f64; 2], _: &[f64; 2]) -> f64 {
        0.0
    }
    fn potential_energy(&self, _: &[f64; 2]) -> f64 {
        0.0
    }
    fn inverse_dynamics_derivatives(
        &self,
        _: &[f64; 2],
        _: &[f64; 2],
        _: &[f64; 2],
    ) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        ([[0.0; 2]; 2], [[0.0; 2]; 2])
    }
    fn gravity_jacobian(&self, _: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0; 2]; 2]
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let p: &Planar2 = &PLANAR2;
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Simulator::new(p, SimOptions::rk4(dt), [0.0; 2], [0.0; 2]),
            Err(SimError::InvalidStep { .. })
        ));
    }
    assert_eq!(
        Simulator::new(p, SimOptions::rk4(1e-3), [0.0, f64::NAN], [0.0; 2]).unwrap_err(),
        SimError::NonFiniteState { t: 0.0, joint: 1 }
    );
    let mut sim = Simulator::new(p, SimOptions::rk4(1e-3), [0.0; 2], [0.0; 2]).unwrap();
    assert!(matches!(
        sim.run(-1.0, &mut Passive, |_, _| {}),
        Err(SimError::InvalidDuration { .. })
    ));
    let mut nan = |_t: f64, _q: &[f64; 2], _qd: &[f64; 2]| [0.0, f64::NAN];
    assert_eq!(
        sim.step(&mut nan).unwrap_err(),
        SimError::NonFiniteTorque { t: 0.0, joint: 1 }
    );
    assert_eq!(sim.state().q, [0.0; 2]);
    // A torque that makes the state blow up to infinity: stops with an error, no NaN state.
    let mut huge = |_t: f64, _q: &[f64; 2], _qd: &[f64; 2]| [1e308, 1e308];
    let err = sim.run(1.0, &mut huge, |s, _| {
        assert!(s.q.iter().all(|x| x.is_finite()))
    });
    assert!(
        matches!(
            err,
            Err(SimError::NonFiniteState { .. } | SimError::NonFiniteAcceleration { .. })
        ),
        "{err:?}"
    );
    let mut sim = Simulator::new(&Degenerate, SimOptions::rk4(1e-3), [0.0; 2], [0.0; 2]).unwrap();
    let mut one = |_t: f64, _q: &[f64; 2], _qd: &[f64; 2]| [1.0, 1.0];
    assert_eq!(
        sim.step(&mut one).unwrap_err(),
        SimError::SingularInertia { t: 0.0 }
    );
    assert!(SimError::SingularInertia { t: 0.0 }
        .to_string()
        .contains("singular"));
}

#[test]
fn run_records_every_step() {
    let mut sim = Simulator::new(&PLANAR2, SimOptions::euler(0.01), [0.1, 0.0], [0.0; 2]).unwrap();
    let mut ts = Vec::new();
    sim.run(1.0, &mut Passive, |s, _| ts.push(s.t)).unwrap();
    assert_eq!(ts.len(), 101);
    assert_eq!(ts[0], 0.0);
    assert!((ts[100] - 1.0).abs() < 1e-12);
}

#[test]
fn frictionless_adapter_cancels_friction() {
    let m = WithFriction::new(PLANAR2, [0.4, 0.2], [0.3, 0.1]);
    let none = WithFriction::none(m);
    let (q, qd, tau) = ([0.3, -0.2], [0.7, -1.1], [1.0, 2.0]);
    let a = none.forward_dynamics(&q, &qd, &tau);
    let b = PLANAR2.forward_dynamics(&q, &qd, &tau);
    assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    let t = m.inverse_dynamics(&q, &qd, &a);
    let back = m.forward_dynamics(&q, &qd, &t);
    assert!((back[0] - a[0]).abs() < 1e-12 && (back[1] - a[1]).abs() < 1e-12);
}
