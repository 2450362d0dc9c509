//! Simulation of the direct dynamics q̈ = B(q)⁻¹ (τ − C(q, q̇) q̇ − g(q) − friction) (course
//! §25) by fixed-step integration, with the torque from a [`Controller`].
//!
//! ```
//! use dyngen_rt::sim::{Passive, SimOptions, Simulator};
//! # use dyngen_rt::Model;
//! # struct Pendulum; // ml² q̈ + m g l sin q = τ with m = l = 1
//! # impl Model<1> for Pendulum {
//! #     fn inverse_dynamics(&self, q: &[f64; 1], _: &[f64; 1], a: &[f64; 1]) -> [f64; 1] { [a[0] + 9.81 * q[0].sin()] }
//! #     fn inertia(&self, _: &[f64; 1]) -> [[f64; 1]; 1] { [[1.0]] }
//! #     fn coriolis(&self, _: &[f64; 1], _: &[f64; 1]) -> [[f64; 1]; 1] { [[0.0]] }
//! #     fn gravity(&self, q: &[f64; 1]) -> [f64; 1] { [9.81 * q[0].sin()] }
//! #     fn friction(&self, _: &[f64; 1]) -> [f64; 1] { [0.0] }
//! #     fn forward_dynamics(&self, q: &[f64; 1], _: &[f64; 1], t: &[f64; 1]) -> [f64; 1] { [t[0] - 9.81 * q[0].sin()] }
//! #     fn forward_kinematics(&self, _: &[f64; 1]) -> [[f64; 4]; 4] { [[0.0; 4]; 4] }
//! #     fn jacobian(&self, _: &[f64; 1]) -> [[f64; 1]; 6] { [[0.0]; 6] }
//! #     fn jacobian_dot_qdot(&self, _: &[f64; 1], _: &[f64; 1]) -> [f64; 6] { [0.0; 6] }
//! #     fn kinetic_energy(&self, _: &[f64; 1], qd: &[f64; 1]) -> f64 { 0.5 * qd[0] * qd[0] }
//! #     fn potential_energy(&self, q: &[f64; 1]) -> f64 { -9.81 * q[0].cos() }
//! #     fn inverse_dynamics_derivatives(&self, q: &[f64; 1], _: &[f64; 1], _: &[f64; 1]) -> ([[f64; 1]; 1], [[f64; 1]; 1]) { ([[9.81 * q[0].cos()]], [[0.0]]) }
//! #     fn gravity_jacobian(&self, q: &[f64; 1]) -> [[f64; 1]; 1] { [[9.81 * q[0].cos()]] }
//! # }
//! let robot = Pendulum; // any generated model: `puma560::Robot`, `planar2::Params { … }`
//! let mut sim = Simulator::new(&robot, SimOptions::rk4(1e-3), [0.5], [0.0]).unwrap();
//! let e0 = sim.energy();
//! for _ in 0..1000 {
//!     sim.step(&mut Passive).unwrap();
//! }
//! assert!((sim.energy() - e0).abs() < 1e-9 * e0.abs());
//! assert!((sim.state().t - 1.0).abs() < 1e-12);
//! ```
//!
//! Closed-loop conventions: the controller is a continuous-time law, evaluated at every
//! stage of the integrator ([`Sampling::Continuous`], the default), or sampled once per step
//! and held ([`Sampling::ZeroOrderHold`], a digital controller running at 1/dt). Either way
//! the torque reported for a step is the one at its start, (t_k, q_k, q̇_k).

use crate::linalg;
use crate::Model;
use core::fmt;

/// The integration scheme.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta on (q, q̇): four forward-dynamics calls per step.
    #[default]
    Rk4,
    /// Semi-implicit (symplectic) Euler: q̇ₖ₊₁ = q̇ₖ + dt q̈ₖ, qₖ₊₁ = qₖ + dt q̇ₖ₊₁; one call.
    SemiImplicitEuler,
}

/// How the controller is sampled within a step.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Sampling {
    /// Evaluated at every integrator stage (a continuous-time control law).
    #[default]
    Continuous,
    /// Evaluated once at the start of each step and held over it (a digital controller).
    ZeroOrderHold,
}

/// Settings of a [`Simulator`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Step size (s); must be finite and > 0.
    pub dt: f64,
    /// Integration scheme.
    pub integrator: Integrator,
    /// Controller sampling.
    pub sampling: Sampling,
}

impl SimOptions {
    /// RK4 with step `dt`, continuous controller.
    pub fn rk4(dt: f64) -> SimOptions {
        SimOptions {
            dt,
            integrator: Integrator::Rk4,
            sampling: Sampling::Continuous,
        }
    }

    /// Semi-implicit Euler with step `dt`, continuous controller.
    pub fn euler(dt: f64) -> SimOptions {
        SimOptions {
            dt,
            integrator: Integrator::SemiImplicitEuler,
            sampling: Sampling::Continuous,
        }
    }
}

/// The state of the simulation at time `t`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct State<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// Joint positions.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
}

/// What went wrong in a simulation. Nothing non-finite is ever returned as a state.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum SimError {
    /// The step size is not finite and positive.
    InvalidStep {
        /// The step given.
        dt: f64,
    },
    /// A duration that is negative or not finite.
    InvalidDuration {
        /// The duration given.
        duration: f64,
    },
    /// A joint position or velocity (initial, or reached) is NaN or infinite.
    NonFiniteState {
        /// Time of the state.
        t: f64,
        /// First offending joint (0-based).
        joint: usize,
    },
    /// The controller returned a NaN or infinite torque.
    NonFiniteTorque {
        /// Time of the evaluation.
        t: f64,
        /// First offending joint (0-based).
        joint: usize,
    },
    /// B(q) is not (numerically) positive definite, so q̈ is undefined.
    SingularInertia {
        /// Time of the evaluation.
        t: f64,
    },
    /// The model returned a non-finite acceleration although B(q) is regular.
    NonFiniteAcceleration {
        /// Time of the evaluation.
        t: f64,
        /// First offending joint (0-based).
        joint: usize,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SimError::InvalidStep { dt } => {
                write!(f, "the time step must be finite and > 0 (got dt = {dt})")
            }
            SimError::InvalidDuration { duration } => {
                write!(f, "the duration must be finite and ≥ 0 (got {duration})")
            }
            SimError::NonFiniteState { t, joint } => write!(
                f,
                "non-finite state at t = {t} s: q{0} or qd{0} is NaN or infinite",
                joint + 1
            ),
            SimError::NonFiniteTorque { t, joint } => write!(
                f,
                "the controller returned a non-finite torque tau{} at t = {t} s",
                joint + 1
            ),
            SimError::SingularInertia { t } => write!(
                f,
                "the inertia matrix B(q) is singular (not positive definite) at t = {t} s"
            ),
            SimError::NonFiniteAcceleration { t, joint } => write!(
                f,
                "the forward dynamics returned a non-finite qdd{} at t = {t} s",
                joint + 1
            ),
        }
    }
}

impl core::error::Error for SimError {}

/// Relative pivot tolerance below which B(q) is reported singular.
pub const INERTIA_TOL: f64 = 1e-12;

/// The joint torque of a control law, τ(t, q, q̇). Closures `FnMut(f64, &[f64; N], &[f64; N])
/// -> [f64; N]` are controllers.
pub trait Controller<const N: usize> {
    /// The torque at time `t` in state (`q`, `qd`).
    fn torque(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N];
}

impl<F, const N: usize> Controller<N> for F
where
    F: FnMut(f64, &[f64; N], &[f64; N]) -> [f64; N],
{
    fn torque(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        self(t, q, qd)
    }
}

/// τ = 0.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Passive;

impl<const N: usize> Controller<N> for Passive {
    fn torque(&mut self, _t: f64, _q: &[f64; N], _qd: &[f64; N]) -> [f64; N] {
        [0.0; N]
    }
}

/// Gravity compensation τ = g(q), optionally with a joint PD term towards a set point:
/// τ = g(q) + K_p (q_d − q) − K_d q̇ (globally asymptotically stable for K_p, K_d ≻ 0).
#[derive(Copy, Clone, Debug)]
pub struct GravityCompensation<'m, M, const N: usize> {
    model: &'m M,
    pd: Option<([f64; N], [f64; N], [f64; N])>,
}

impl<'m, M: Model<N>, const N: usize> GravityCompensation<'m, M, N> {
    /// τ = g(q) from `model` (which may differ from the simulated one).
    pub fn new(model: &'m M) -> Self {
        GravityCompensation { model, pd: None }
    }

    /// Adds K_p (q_d − q) − K_d q̇ (diagonal gains).
    pub fn with_pd(mut self, q_d: [f64; N], kp: [f64; N], kd: [f64; N]) -> Self {
        self.pd = Some((q_d, kp, kd));
        self
    }
}

impl<M: Model<N>, const N: usize> Controller<N> for GravityCompensation<'_, M, N> {
    fn torque(&mut self, _t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let mut tau = self.model.gravity(q);
        if let Some((qr, kp, kd)) = &self.pd {
            for i in 0..N {
                tau[i] += kp[i] * (qr[i] - q[i]) - kd[i] * qd[i];
            }
        }
        tau
    }
}

/// A reference trajectory q_d(t) with its first two derivatives.
pub trait Reference<const N: usize> {
    /// (q_d, q̇_d, q̈_d) at time `t`.
    fn at(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]);
}

/// q_d(t) = q0 + A ⊙ (1 − cos(ω t)): starts at rest at q0 (q̇_d(0) = 0), swings between q0
/// and q0 + 2A; smooth (all derivatives bounded).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CosineSwing<const N: usize> {
    /// Start (and mean − A) position.
    pub q0: [f64; N],
    /// Half the swing, per joint.
    pub amplitude: [f64; N],
    /// Angular frequency ω (rad/s), per joint.
    pub omega: [f64; N],
}

impl<const N: usize> Reference<N> for CosineSwing<N> {
    fn at(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        let (mut q, mut qd, mut qdd) = ([0.0; N], [0.0; N], [0.0; N]);
        for i in 0..N {
            let (a, w) = (self.amplitude[i], self.omega[i]);
            let (s, c) = (libm::sin(w * t), libm::cos(w * t));
            q[i] = self.q0[i] + a * (1.0 - c);
            qd[i] = a * w * s;
            qdd[i] = a * w * w * c;
        }
        (q, qd, qdd)
    }
}

impl<F, const N: usize> Reference<N> for F
where
    F: Fn(f64) -> ([f64; N], [f64; N], [f64; N]),
{
    fn at(&self, t: f64) -> ([f64; N], [f64; N], [f64; N]) {
        self(t)
    }
}

/// Computed torque (inverse-dynamics control):
/// τ = B(q) (q̈_d + K_d ė + K_p e) + C(q, q̇) q̇ + g(q) + F_v q̇ + F_s sgn(q̇), e = q_d − q,
/// evaluated as one `inverse_dynamics(q, q̇, q̈_d + K_d ė + K_p e)` call of `model`. On the
/// nominal model the error obeys ë + K_d ė + K_p e = 0.
#[derive(Copy, Clone, Debug)]
pub struct ComputedTorque<'m, M, R, const N: usize> {
    model: &'m M,
    reference: R,
    /// Proportional gains K_p (diagonal).
    pub kp: [f64; N],
    /// Derivative gains K_d (diagonal).
    pub kd: [f64; N],
}

impl<'m, M: Model<N>, R: Reference<N>, const N: usize> ComputedTorque<'m, M, R, N> {
    /// Tracks `reference` with gains K_p, K_d.
    pub fn new(model: &'m M, reference: R, kp: [f64; N], kd: [f64; N]) -> Self {
        ComputedTorque {
            model,
            reference,
            kp,
            kd,
        }
    }

    /// Critically damped gains for natural frequency ω_n: K_p = ω_n², K_d = 2 ω_n.
    pub fn critically_damped(model: &'m M, reference: R, omega_n: f64) -> Self {
        Self::new(model, reference, [omega_n * omega_n; N], [2.0 * omega_n; N])
    }

    /// The reference.
    pub fn reference(&self) -> &R {
        &self.reference
    }
}

impl<M: Model<N>, R: Reference<N>, const N: usize> Controller<N> for ComputedTorque<'_, M, R, N> {
    fn torque(&mut self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let (qr, qdr, qddr) = self.reference.at(t);
        let mut v = [0.0; N];
        for i in 0..N {
            v[i] = qddr[i] + self.kd[i] * (qdr[i] - qd[i]) + self.kp[i] * (qr[i] - q[i]);
        }
        self.model.inverse_dynamics(q, qd, &v)
    }
}

fn first_non_finite<const N: usize>(x: &[f64; N]) -> Option<usize> {
    x.iter().position(|v| !v.is_finite())
}

/// q̈ = forward_dynamics(q, q̇, τ), with every failure typed.
///
/// # Errors
/// [`SimError::NonFiniteTorque`] for a non-finite τ, [`SimError::SingularInertia`] when
/// the model's q̈ is not finite because B(q) is singular, [`SimError::NonFiniteAcceleration`]
/// when it is not finite for another reason.
pub fn acceleration<M: Model<N>, const N: usize>(
    model: &M,
    t: f64,
    q: &[f64; N],
    qd: &[f64; N],
    tau: &[f64; N],
) -> Result<[f64; N], SimError> {
    if let Some(joint) = first_non_finite(tau) {
        return Err(SimError::NonFiniteTorque { t, joint });
    }
    let qdd = model.forward_dynamics(q, qd, tau);
    match first_non_finite(&qdd) {
        None => Ok(qdd),
        Some(joint) => {
            if linalg::cholesky(&model.inertia(q), INERTIA_TOL).is_none() {
                Err(SimError::SingularInertia { t })
            } else {
                Err(SimError::NonFiniteAcceleration { t, joint })
            }
        }
    }
}

/// A fixed-step simulator of one model.
#[derive(Clone, Debug)]
pub struct Simulator<'m, M, const N: usize> {
    model: &'m M,
    opts: SimOptions,
    state: State<N>,
    steps: u64,
    t0: f64,
}

fn axpy<const N: usize>(x: &[f64; N], a: f64, y: &[f64; N]) -> [f64; N] {
    let mut r = *x;
    for i in 0..N {
        r[i] += a * y[i];
    }
    r
}

impl<'m, M: Model<N>, const N: usize> Simulator<'m, M, N> {
    /// A simulator starting at t = 0 in (`q0`, `qd0`).
    ///
    /// # Errors
    /// [`SimError::InvalidStep`] for dt ≤ 0 or non-finite, [`SimError::NonFiniteState`] for a
    /// non-finite initial state.
    pub fn new(
        model: &'m M,
        opts: SimOptions,
        q0: [f64; N],
        qd0: [f64; N],
    ) -> Result<Self, SimError> {
        if !(opts.dt.is_finite() && opts.dt > 0.0) {
            return Err(SimError::InvalidStep { dt: opts.dt });
        }
        let state = State {
            t: 0.0,
            q: q0,
            qd: qd0,
        };
        check_state(&state)?;
        Ok(Simulator {
            model,
            opts,
            state,
            steps: 0,
            t0: 0.0,
        })
    }

    /// The current state.
    pub fn state(&self) -> &State<N> {
        &self.state
    }

    /// The settings.
    pub fn options(&self) -> &SimOptions {
        &self.opts
    }

    /// The simulated model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// Total energy E = T + U of the current state.
    pub fn energy(&self) -> f64 {
        self.model.kinetic_energy(&self.state.q, &self.state.qd)
            + self.model.potential_energy(&self.state.q)
    }

    /// Advances one step of `dt` and returns the torque applied at its start.
    /// Time is t₀ + k·dt (no accumulated rounding). On error the state is left unchanged.
    ///
    /// # Errors
    /// Any [`SimError`] of [`acceleration`], or [`SimError::NonFiniteState`] when the new
    /// state is not finite.
    pub fn step(&mut self, ctrl: &mut impl Controller<N>) -> Result<[f64; N], SimError> {
        let State { t, q, qd } = self.state;
        let dt = self.opts.dt;
        let m = self.model;
        let tau0 = ctrl.torque(t, &q, &qd);
        let hold = self.opts.sampling == Sampling::ZeroOrderHold;
        let (qn, qdn) = match self.opts.integrator {
            Integrator::SemiImplicitEuler => {
                let a = acceleration(m, t, &q, &qd, &tau0)?;
                let qdn = axpy(&qd, dt, &a);
                (axpy(&q, dt, &qdn), qdn)
            }
            Integrator::Rk4 => {
                let mut tau_at = |tt: f64, qq: &[f64; N], vv: &[f64; N]| {
                    if hold {
                        tau0
                    } else {
                        ctrl.torque(tt, qq, vv)
                    }
                };
                let h2 = 0.5 * dt;
                let (k1q, k1v) = (qd, acceleration(m, t, &q, &qd, &tau0)?);
                let (q2, v2) = (axpy(&q, h2, &k1q), axpy(&qd, h2, &k1v));
                let tau2 = tau_at(t + h2, &q2, &v2);
                let (k2q, k2v) = (v2, acceleration(m, t + h2, &q2, &v2, &tau2)?);
                let (q3, v3) = (axpy(&q, h2, &k2q), axpy(&qd, h2, &k2v));
                let tau3 = tau_at(t + h2, &q3, &v3);
                let (k3q, k3v) = (v3, acceleration(m, t + h2, &q3, &v3, &tau3)?);
                let (q4, v4) = (axpy(&q, dt, &k3q), axpy(&qd, dt, &k3v));
                let tau4 = tau_at(t + dt, &q4, &v4);
                let (k4q, k4v) = (v4, acceleration(m, t + dt, &q4, &v4, &tau4)?);
                let (mut qn, mut qdn) = (q, qd);
                for i in 0..N {
                    qn[i] += dt / 6.0 * (k1q[i] + 2.0 * (k2q[i] + k3q[i]) + k4q[i]);
                    qdn[i] += dt / 6.0 * (k1v[i] + 2.0 * (k2v[i] + k3v[i]) + k4v[i]);
                }
                (qn, qdn)
            }
        };
        let next = State {
            t: self.t0 + (self.steps + 1) as f64 * dt,
            q: qn,
            qd: qdn,
        };
        check_state(&next)?;
        self.state = next;
        self.steps += 1;
        Ok(tau0)
    }

    /// Runs for `duration` (rounded to a whole number of steps, k = round(duration/dt)) and
    /// calls `record(state, tau)` for every sample, t = 0 and the final time included
    /// (k + 1 calls). The torque of the last sample is the controller's output there.
    ///
    /// # Errors
    /// [`SimError::InvalidDuration`], or the first error of [`Simulator::step`]; the samples
    /// recorded so far have been passed to `record`.
    pub fn run(
        &mut self,
        duration: f64,
        ctrl: &mut impl Controller<N>,
        mut record: impl FnMut(&State<N>, &[f64; N]),
    ) -> Result<(), SimError> {
        let k = steps_for(duration, self.opts.dt)?;
        for _ in 0..k {
            let before = self.state;
            let tau = self.step(ctrl)?;
            record(&before, &tau);
        }
        let s = self.state;
        let tau = ctrl.torque(s.t, &s.q, &s.qd);
        if let Some(joint) = first_non_finite(&tau) {
            return Err(SimError::NonFiniteTorque { t: s.t, joint });
        }
        record(&s, &tau);
        Ok(())
    }
}

/// k = round(duration / dt), the number of steps of a run.
///
/// # Errors
/// [`SimError::InvalidStep`] or [`SimError::InvalidDuration`].
pub fn steps_for(duration: f64, dt: f64) -> Result<u64, SimError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SimError::InvalidStep { dt });
    }
    let k = duration / dt;
    if !(duration.is_finite() && duration >= 0.0 && k < 1e15) {
        return Err(SimError::InvalidDuration { duration });
    }
    Ok(libm::round(k) as u64)
}

fn check_state<const N: usize>(s: &State<N>) -> Result<(), SimError> {
    for i in 0..N {
        if !(s.q[i].is_finite() && s.qd[i].is_finite()) {
            return Err(SimError::NonFiniteState { t: s.t, joint: i });
        }
    }
    Ok(())
}
