//! Linearisation and LQR on the PUMA 560 from the generated derivatives.
//!
//! The state is x = (q, q̇) and the input u = τ, with ẋ = f(x, u) = (q̇, FD(q, q̇, τ)). The
//! generated `forward_dynamics_derivatives` gives
//! A = ∂f/∂x = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]] and B = ∂f/∂u = [[0], [B⁻¹]] in one call. The example
//!
//! 1. linearises the arm along a trajectory (q = q0 + A (1 − cos ω t), τ from the inverse
//!    dynamics) and checks A and B against central differences of `forward_dynamics`;
//! 2. designs a discrete LQR (1 kHz, zero-order hold) about a pose from A and B there, and
//!    simulates it from a disturbed start, the controller sampled and held at 1 kHz.
//!
//! The plant is the rigid arm (`WithFriction::none`): Coulomb friction has no derivative at
//! rest, where the regulator works.
//!
//! `cargo run -p dyngen-rt --example linearize [-- OUT_DIR]`

#[path = "support/mod.rs"]
mod out;

use dyngen_cli::simulate::{plot_svg, Panel};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::linalg::{mat_mul, transpose, Lu};
use dyngen_rt::sim::{Sampling, SimOptions, Simulator};
use dyngen_rt::Model;
use generated_examples::puma560;

const N: usize = 6;
const X: usize = 2 * N;
type Mx = [[f64; X]; X];
type Mu = [[f64; N]; X];

/// (A, B) of ẋ = f(x, u) at (q, q̇, τ).
fn linearize(m: &impl Model<N>, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> (Mx, Mu) {
    let (dq, dqd, minv) = m.forward_dynamics_derivatives(q, qd, tau);
    let (mut a, mut b) = ([[0.0; X]; X], [[0.0; N]; X]);
    for i in 0..N {
        a[i][N + i] = 1.0;
        for j in 0..N {
            a[N + i][j] = dq[i][j];
            a[N + i][N + j] = dqd[i][j];
            b[N + i][j] = minv[i][j];
        }
    }
    (a, b)
}

/// (A, B) by central differences of f (step h per coordinate).
fn linearize_by_differences(
    m: &impl Model<N>,
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
    h: f64,
) -> (Mx, Mu) {
    let f = |x: &[f64; X], u: &[f64; N]| -> [f64; X] {
        let (q, qd): ([f64; N], [f64; N]) = (
            core::array::from_fn(|i| x[i]),
            core::array::from_fn(|i| x[N + i]),
        );
        let qdd = m.forward_dynamics(&q, &qd, u);
        core::array::from_fn(|i| if i < N { qd[i] } else { qdd[i - N] })
    };
    let x: [f64; X] = core::array::from_fn(|i| if i < N { q[i] } else { qd[i - N] });
    let (mut a, mut b) = ([[0.0; X]; X], [[0.0; N]; X]);
    for j in 0..X {
        let (mut p, mut n) = (x, x);
        p[j] += h;
        n[j] -= h;
        let (fp, fn_) = (f(&p, tau), f(&n, tau));
        for i in 0..X {
            a[i][j] = (fp[i] - fn_[i]) / (2.0 * h);
        }
    }
    for j in 0..N {
        let (mut p, mut n) = (*tau, *tau);
        p[j] += h;
        n[j] -= h;
        let (fp, fn_) = (f(&x, &p), f(&x, &n));
        for i in 0..X {
            b[i][j] = (fp[i] - fn_[i]) / (2.0 * h);
        }
    }
    (a, b)
}

/// Largest |a − b| over the largest |b|.
fn rel<const R: usize, const C: usize>(a: &[[f64; C]; R], b: &[[f64; C]; R]) -> f64 {
    let (mut d, mut s) = (0.0f64, 1e-12f64);
    for (ra, rb) in a.iter().zip(b) {
        for (x, y) in ra.iter().zip(rb) {
            d = d.max((x - y).abs());
            s = s.max(y.abs());
        }
    }
    d / s
}

fn add<const R: usize, const C: usize>(a: &[[f64; C]; R], b: &[[f64; C]; R]) -> [[f64; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j] + b[i][j]))
}

fn scale<const R: usize, const C: usize>(a: &[[f64; C]; R], s: f64) -> [[f64; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j] * s))
}

fn eye<const K: usize>() -> [[f64; K]; K] {
    core::array::from_fn(|i| core::array::from_fn(|j| f64::from(u8::from(i == j))))
}

/// The zero-order-hold discretisation of (A, B) over `dt`, by the series of e^{A dt} to
/// fourth order (A dt is small at 1 kHz).
fn discretize(a: &Mx, b: &Mu, dt: f64) -> (Mx, Mu) {
    // Φ = Σ (A dt)^k / k!, Γ = Σ A^k dt^(k+1) / (k+1)! · B
    let (mut phi, mut gamma) = (eye::<X>(), scale(&eye::<X>(), dt));
    let mut term = eye::<X>();
    for k in 1..=4 {
        term = scale(&mat_mul(&term, a), dt / k as f64);
        phi = add(&phi, &term);
        gamma = add(&gamma, &scale(&term, dt / (k + 1) as f64));
    }
    (phi, mat_mul(&gamma, b))
}

/// The discrete LQR gain K (u = −K x) for (Φ, Γ) with weights Q, R, by iterating the Riccati
/// equation to convergence; returns K and the number of iterations.
fn lqr(phi: &Mx, gamma: &Mu, q: &Mx, r: &[[f64; N]; N]) -> ([[f64; X]; N], usize) {
    let mut p = *q;
    let (phit, gammat) = (transpose(phi), transpose(gamma));
    for it in 1..=200_000 {
        // K = (R + Γᵀ P Γ)⁻¹ Γᵀ P Φ; P' = Q + Φᵀ P (Φ − Γ K).
        let gtp = mat_mul(&gammat, &p);
        let s = add(r, &mat_mul(&gtp, gamma));
        let k = mat_mul(
            &Lu::new(&s, 1e-14)
                .expect("R + ΓᵀPΓ is positive definite")
                .inverse(),
            &mat_mul(&gtp, phi),
        );
        let closed = add(phi, &scale(&mat_mul(gamma, &k), -1.0));
        let next = add(q, &mat_mul(&phit, &mat_mul(&p, &closed)));
        let change = rel(&next, &p);
        p = next;
        if change < 1e-12 {
            return (k, it);
        }
    }
    panic!("the Riccati iteration did not converge");
}

fn main() {
    let plant = WithFriction::none(puma560::Robot);
    // 1. Linearisation along a trajectory, checked against differences.
    let (q0, amp, omega) = (
        [0.0, 0.5, 0.3, 0.0, 0.4, 0.0],
        [0.4, -0.3, 0.3, 0.5, 0.3, 0.6],
        [2.0, 3.0, 2.5, 4.0, 3.5, 5.0],
    );
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..=20 {
        let t = 0.1 * f64::from(k);
        let q: [f64; N] = core::array::from_fn(|i| q0[i] + amp[i] * (1.0 - (omega[i] * t).cos()));
        let qd: [f64; N] = core::array::from_fn(|i| amp[i] * omega[i] * (omega[i] * t).sin());
        let qdd: [f64; N] =
            core::array::from_fn(|i| amp[i] * omega[i] * omega[i] * (omega[i] * t).cos());
        let tau = plant.inverse_dynamics(&q, &qd, &qdd);
        let (a, b) = linearize(&plant, &q, &qd, &tau);
        let (a_fd, b_fd) = linearize_by_differences(&plant, &q, &qd, &tau, 1e-6);
        worst = (worst.0.max(rel(&a, &a_fd)), worst.1.max(rel(&b, &b_fd)));
    }
    println!("PUMA 560 (rigid), ẋ = f(x, u) linearised at 21 points of a 2 s swing:");
    println!(
        "  A = ∂f/∂x, B = ∂f/∂u against central differences (h = 1e-6): max relative \
         difference {:.1e} (A), {:.1e} (B)",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "derivatives disagree");

    // 2. LQR about a pose, 1 kHz, from a disturbed start.
    let dt = 1e-3;
    let pose = [0.3, 0.6, -0.4, 0.2, 0.5, -0.3];
    let hold = plant.gravity(&pose);
    let (a, b) = linearize(&plant, &pose, &[0.0; N], &hold);
    let (phi, gamma) = discretize(&a, &b, dt);
    let mut qw = eye::<X>();
    for (i, row) in qw.iter_mut().enumerate() {
        row[i] = if i < N { 1e4 } else { 10.0 };
    }
    let (k, iterations) = lqr(&phi, &gamma, &qw, &eye::<N>());
    println!(
        "  discrete LQR at 1 kHz about q* = {pose:?}: Riccati converged in {iterations} iterations"
    );
    let mut ctrl = |_t: f64, q: &[f64; N], qd: &[f64; N]| -> [f64; N] {
        let dx: [f64; X] = core::array::from_fn(|i| if i < N { q[i] - pose[i] } else { qd[i - N] });
        core::array::from_fn(|i| hold[i] - (0..X).map(|j| k[i][j] * dx[j]).sum::<f64>())
    };
    let start: [f64; N] =
        core::array::from_fn(|i| pose[i] + 0.1 * if i % 2 == 0 { 1.0 } else { -1.0 });
    let opts = SimOptions {
        sampling: Sampling::ZeroOrderHold,
        ..SimOptions::rk4(dt)
    };
    let mut sim = Simulator::new(&plant, opts, start, [0.0; N]).expect("valid start");
    let mut rows: Vec<Vec<f64>> = Vec::new();
    sim.run(3.0, &mut ctrl, |s, tau| {
        let mut row = vec![s.t];
        row.extend(s.q.iter().chain(&s.qd).chain(tau));
        let (t, u) = (
            plant.kinetic_energy(&s.q, &s.qd),
            plant.potential_energy(&s.q),
        );
        row.extend([t, u, t + u]);
        rows.push(row);
    })
    .expect("simulation");
    let s = sim.state();
    let err = (0..N)
        .map(|i| (s.q[i] - pose[i]).abs().max(s.qd[i].abs()))
        .fold(0.0, f64::max);
    println!(
        "  from q* ± 0.1 rad at rest: after 3 s max |q - q*|, |q̇| = {err:.1e} (started at 1.0e-1)"
    );
    assert!(err < 1e-4, "the regulator did not settle");

    let (csv, svg) = out::paths("linearize");
    out::write_csv(&csv, &dyngen_cli::simulate::csv_header(N), &rows);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let col = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<_>>();
    let panels = [
        Panel {
            title: "joint positions under the LQR (1 kHz, zero-order hold)".into(),
            y_label: "q - q* (rad)".into(),
            series: (0..N)
                .map(|i| {
                    let v = col(1 + i).into_iter().map(|x| x - pose[i]).collect();
                    (format!("q{}", i + 1), v)
                })
                .collect(),
        },
        Panel {
            title: "joint torques".into(),
            y_label: "tau (N m)".into(),
            series: (0..N)
                .map(|i| (format!("tau{}", i + 1), col(1 + 2 * N + i)))
                .collect(),
        },
    ];
    plot_svg(
        &svg,
        "PUMA 560, LQR from the generated derivatives",
        &t,
        &panels,
    )
    .expect("plot");
    println!("wrote {} and {}", csv.display(), svg.display());
}
