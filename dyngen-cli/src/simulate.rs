//! Simulation of a robot known only at run time (`dyngen simulate`): the lowered expression
//! graphs of [`dyngen::lower::lower`](fn@dyngen::lower::lower) are interpreted behind the [`dyngen_rt::Model`] trait and
//! integrated by [`dyngen_rt::sim`], with the trajectory written as CSV and plotted as SVG.
//!
//! The interpreter evaluates the same graphs the code generator emits, so a simulation here
//! and one with the generated code agree to rounding; the generated code is much faster (the
//! interpreter runs each graph compiled once to a [`Program`], and allocates per call).
//!
//! The reference of the computed-torque controller: every joint follows
//! q_d,i(t) = q0_i + A (1 − cos 2π f t) (rest at q0 at t = 0, a swing of 2A with period 1/f),
//! with critically damped gains K_p = ω_n², K_d = 2 ω_n.

use crate::outfile::AtomicFile;
use crate::text::{clip, num};
use dyngen::ir::graph::Input;
use dyngen::ir::{Func, Lowered, Program};
use dyngen::Robot;
use dyngen::{Error, Result};
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{
    ComputedTorque, Controller, CosineSwing, GravityCompensation, Integrator, Passive, Reference,
    SimError, SimOptions, Simulator, State,
};
use dyngen_rt::Model;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The largest number of joints `dyngen simulate` handles.
pub const MAX_JOINTS: usize = 12;

/// A robot's lowered model evaluated by interpreting its expression graphs.
#[derive(Clone, Debug)]
pub struct Interpreter {
    lowered: Lowered,
    /// Each of [`Func::MODEL`], compiled; inputs as [`Interpreter::slot`] lays them out.
    programs: Vec<Compiled>,
}

/// A function of the model as a [`Program`].
#[derive(Clone, Debug)]
struct Compiled {
    prog: Program,
    /// Does it read cos θ or sin θ?
    trig: bool,
}

impl Interpreter {
    /// Lowers `robot`, whose parameters must all have values.
    ///
    /// # Errors
    /// [`Error::Request`] when a symbol has no value (name it with `--set NAME=VALUE`), or
    /// any error of [`dyngen::lower::lower`](fn@dyngen::lower::lower).
    pub fn new(robot: &Robot) -> Result<Interpreter> {
        let lowered = dyngen::lower::lower(robot)?;
        if !lowered.params.is_empty() {
            return Err(Error::Request(format!(
                "{}: simulation needs a value for every symbol; without one: {} (give each \
                 with `--set NAME=VALUE`)",
                clip(robot.name()),
                lowered
                    .params
                    .iter()
                    .map(|p| clip(p))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let n = lowered.n;
        let mut programs = Vec::with_capacity(Func::MODEL.len());
        for func in Func::MODEL {
            let f = lowered.get(*func).ok_or_else(|| {
                Error::Internal(format!("lowered model has no `{}`", func.name()))
            })?;
            let prog = Program::compile(&f.graph, &f.outputs, |i| Ok(Self::slot(i, n)))?;
            let trig = prog.slots().any(|s| s < 2 * n);
            programs.push(Compiled { prog, trig });
        }
        Ok(Interpreter { lowered, programs })
    }

    /// Where an input sits in the vector a [`Program`] of the model reads: cos θ, sin θ, q, q̇,
    /// q̈, sgn q̇, τ (n values each), then one 0 for the standard parameters and the `Params`
    /// fields (there are none: every symbol has a value, and no function of the model reads
    /// π).
    fn slot(i: Input, n: usize) -> usize {
        let Some((kind, j)) = i.joint_slot() else {
            return 7 * n;
        };
        // (An index past n, which lowering never makes, reads 0 as the graph's own evaluation
        // would.)
        if (j as usize) < n {
            kind * n + j as usize
        } else {
            7 * n
        }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.lowered.n
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.lowered.name
    }

    /// The lowered model.
    pub fn lowered(&self) -> &Lowered {
        &self.lowered
    }

    /// `func` at a state (missing vectors read as 0): the values of
    /// [`dyngen::ir::Function::eval`], bit for bit.
    fn eval(&self, func: Func, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Vec<f64> {
        let k = Func::MODEL
            .iter()
            .position(|f| *f == func)
            .expect("a method of the Model trait");
        let c = &self.programs[k];
        let n = self.lowered.n;
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        let mut x = vec![0.0; 7 * n + 1];
        for i in 0..n {
            let qi = at(q, i);
            if c.trig {
                let th = qi + self.lowered.offsets[i];
                (x[i], x[n + i]) = (th.cos(), th.sin());
            }
            let v = at(qd, i);
            x[2 * n + i] = qi;
            x[3 * n + i] = v;
            x[4 * n + i] = at(qdd, i);
            x[5 * n + i] = if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            };
            x[6 * n + i] = at(tau, i);
        }
        let mut out = vec![0.0; c.prog.outputs()];
        c.prog.run(&x, &mut Vec::new(), &mut out);
        out
    }

    /// The model with `N` joints.
    ///
    /// # Errors
    /// [`Error::Request`] when the robot does not have `N` joints.
    pub fn model<const N: usize>(&self) -> Result<Interpreted<'_, N>> {
        if self.n() != N {
            return Err(Error::Request(format!(
                "{} has {} joints, not {N}",
                clip(self.name()),
                self.n()
            )));
        }
        Ok(Interpreted(self))
    }
}

/// [`Interpreter`] as a [`Model`] with `N` joints (see [`Interpreter::model`]).
#[derive(Clone, Copy, Debug)]
pub struct Interpreted<'a, const N: usize>(&'a Interpreter);

fn vec_n<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(&v[..N]);
    a
}

fn mat<const R: usize, const C: usize>(v: &[f64]) -> [[f64; C]; R] {
    let mut m = [[0.0; C]; R];
    for i in 0..R {
        m[i].copy_from_slice(&v[i * C..(i + 1) * C]);
    }
    m
}

impl<const N: usize> Model<N> for Interpreted<'_, N> {
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        vec_n(&self.0.eval(Func::InverseDynamics, q, qd, qdd, &[]))
    }
    fn inertia(&self, q: &[f64; N]) -> [[f64; N]; N] {
        mat(&self.0.eval(Func::Inertia, q, &[], &[], &[]))
    }
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        mat(&self.0.eval(Func::Coriolis, q, qd, &[], &[]))
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        vec_n(&self.0.eval(Func::Gravity, q, &[], &[], &[]))
    }
    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        vec_n(&self.0.eval(Func::Friction, &[], qd, &[], &[]))
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        vec_n(&self.0.eval(Func::ForwardDynamics, q, qd, &[], tau))
    }
    fn forward_kinematics(&self, q: &[f64; N]) -> [[f64; 4]; 4] {
        mat(&self.0.eval(Func::ForwardKinematics, q, &[], &[], &[]))
    }
    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6] {
        mat(&self.0.eval(Func::Jacobian, q, &[], &[], &[]))
    }
    fn jacobian_dot_qdot(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        vec_n(&self.0.eval(Func::JacobianDotQdot, q, qd, &[], &[]))
    }
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        self.0.eval(Func::KineticEnergy, q, qd, &[], &[])[0]
    }
    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        self.0.eval(Func::PotentialEnergy, q, &[], &[], &[])[0]
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> ([[f64; N]; N], [[f64; N]; N]) {
        let v = self
            .0
            .eval(Func::InverseDynamicsDerivatives, q, qd, qdd, &[]);
        (mat(&v), mat(&v[N * N..]))
    }
    fn inertia_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        mat(&self.0.eval(Func::InertiaInverse, q, &[], &[], &[]))
    }
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> ([[f64; N]; N], [[f64; N]; N], [[f64; N]; N]) {
        let v = self
            .0
            .eval(Func::ForwardDynamicsDerivatives, q, qd, &[], tau);
        (mat(&v), mat(&v[N * N..]), mat(&v[2 * N * N..]))
    }
    fn gravity_jacobian(&self, q: &[f64; N]) -> [[f64; N]; N] {
        mat(&self.0.eval(Func::GravityJacobian, q, &[], &[], &[]))
    }
}

/// Which controller `dyngen simulate` runs.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum ControllerKind {
    /// τ = 0.
    #[default]
    Passive,
    /// τ = g(q).
    GravityComp,
    /// Computed torque tracking q0 + A (1 − cos 2π f t).
    ComputedTorque,
}

/// Settings of one `dyngen simulate` run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Initial positions (n values).
    pub q0: Vec<f64>,
    /// Initial velocities (n values, or empty for zero).
    pub qd0: Vec<f64>,
    /// Simulated time (s).
    pub duration: f64,
    /// Step (s).
    pub dt: f64,
    /// Integrator.
    pub integrator: Integrator,
    /// Controller.
    pub controller: ControllerKind,
    /// Simulate without the description's friction.
    pub no_friction: bool,
    /// Reference amplitude A (rad or m) of the computed-torque controller.
    pub ref_amplitude: f64,
    /// Reference frequency f (Hz).
    pub ref_freq: f64,
    /// Natural frequency ω_n (rad/s) of the computed-torque error dynamics.
    pub omega_n: f64,
    /// CSV output.
    pub csv: PathBuf,
    /// SVG plot output.
    pub plot: Option<PathBuf>,
    /// Report progress on stderr (after the first second of wall time).
    pub progress: bool,
    /// Most steps a run may take ([`MAX_STEPS`] by default; `--max-steps`).
    pub max_steps: u64,
}

/// The default cap on the steps of one `dyngen simulate` run (each step is a CSV row).
pub const MAX_STEPS: u64 = 10_000_000;

/// How a run of `duration` is cut into steps of `dt`: `full` steps of `dt`, then, when `dt`
/// does not divide the duration, one shorter step of `last` seconds that ends at t =
/// `duration`. No row is past the duration. A duration within 1e-9 steps of a multiple of
/// `dt` is that multiple (round-off leaves no sliver of a step: 1 s at 0.001 s is 1000
/// steps).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Steps {
    /// The number of whole steps of `dt`.
    pub full: u64,
    /// The length of the last, shorter step (s), if `dt` does not divide the duration.
    pub last: Option<f64>,
}

impl Steps {
    /// The number of steps of the run (one CSV row each, after the row at t = 0).
    pub fn count(&self) -> u64 {
        self.full + u64::from(self.last.is_some())
    }
}

/// The steps of a run of `duration` at `dt` ([`Steps`]: floor(`duration` / `dt`) whole
/// steps, then the last one shortened to end at `duration`), checked against `max_steps`
/// before any work is done.
///
/// # Errors
/// [`Error::Request`] for a time step that is not finite and > 0, a duration that is not
/// finite and ≥ 0, or more than `max_steps` steps (the message names the count and
/// `--max-steps`).
pub fn check_steps(duration: f64, dt: f64, max_steps: u64) -> Result<Steps> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(sim_error(SimError::InvalidStep { dt }, 0.0));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(sim_error(SimError::InvalidDuration { duration }, 0.0));
    }
    let x = duration / dt;
    let near = x.round();
    let (full, last) = if (x - near).abs() <= 1e-9 * near.max(1.0) {
        (near, None)
    } else {
        let full = x.floor();
        (full, Some(duration - full * dt))
    };
    let k = full + f64::from(u8::from(last.is_some()));
    if k > max_steps as f64 {
        return Err(Error::Request(format!(
            "--duration {} s at --dt {} s is {k:e} steps (one CSV row each); at most \
             {max_steps} are allowed: use a larger `--dt`, a shorter `--duration`, or raise the \
             cap with `--max-steps N`",
            num(duration),
            num(dt)
        )));
    }
    Ok(Steps {
        full: full as u64,
        last,
    })
}

/// What a run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Number of CSV rows (steps + 1).
    pub rows: u64,
    /// The time of the last row (s): the duration, up to round-off of the whole steps.
    pub t_end: f64,
    /// The length of the last step when it was shortened to end at the duration.
    pub last_step: Option<f64>,
    /// E at t = 0.
    pub e0: f64,
    /// E at the end.
    pub e_end: f64,
    /// max |E − E(0)| / max(|E(0)|, max T).
    pub energy_drift: f64,
    /// max |q_d − q| for the computed-torque controller.
    pub tracking_error: Option<f64>,
    /// Wall time of the integration (s).
    pub seconds: f64,
}

/// The relative energy drift of a run: the largest |E − E(0)| over max(|E(0)|, max T); 0 for a
/// run that never moves (not 0/0).
pub(crate) fn drift(worst: f64, e0: f64, tmax: f64) -> f64 {
    if worst == 0.0 {
        0.0
    } else {
        worst / e0.abs().max(tmax)
    }
}

/// The CSV header `t,q1..qn,qd1..qdn,tau1..taun,T,U,E`.
pub fn csv_header(n: usize) -> String {
    let mut h = String::from("t");
    for p in ["q", "qd", "tau"] {
        for i in 1..=n {
            let _ = write!(h, ",{p}{i}");
        }
    }
    h.push_str(",T,U,E");
    h
}

/// A panel of an SVG plot: named series over the common time axis.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption of the panel.
    pub title: String,
    /// Label of the y axis.
    pub y_label: String,
    /// (name, values) pairs, each as long as the time axis.
    pub series: Vec<(String, Vec<f64>)>,
}

/// Draws `panels` stacked vertically against `t` into an SVG file (plotters' SVG backend;
/// text as SVG `<text>`, no fonts needed). Long series are decimated to ≤ 1000 points.
///
/// # Errors
/// [`Error::Write`] when the file cannot be written.
pub fn plot_svg(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<()> {
    use plotters::prelude::*;
    let fail = |e: &dyn std::fmt::Display| Error::Write {
        path: crate::text::clip_path(path),
        source: std::io::Error::other(format!("the plot: {e}")),
    };
    let stride = t.len().div_ceil(1000).max(1);
    let idx: Vec<usize> = (0..t.len())
        .step_by(stride)
        .chain((t.len() > 1 && (t.len() - 1) % stride != 0).then_some(t.len() - 1))
        .collect();
    let height = 40 + 300 * panels.len() as u32;
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = root
        .titled(title, ("sans-serif", 20))
        .map_err(|e| fail(&e))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    let (t0, t1) = match (t.first(), t.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a, a + 1.0),
        _ => (0.0, 1.0),
    };
    for (panel, area) in panels.iter().zip(&areas) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, v) in &panel.series {
            for &i in &idx {
                if let Some(&y) = v.get(i) {
                    if y.is_finite() {
                        lo = lo.min(y);
                        hi = hi.max(y);
                    }
                }
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05)
            .max(1e-9 * lo.abs().max(hi.abs()))
            .max(1e-12);
        let (vlo, vhi) = (lo, hi);
        let (lo, hi) = (lo - pad, hi + pad);
        // A span beyond f64's range has no scale (plotters' ticks would never end).
        if !(lo.is_finite() && hi.is_finite() && (hi - lo).is_finite()) {
            return Err(Error::Numeric(format!(
                "{}: cannot plot `{}`: its values span {} to {}, beyond the range of f64 \
                 (about 1.8e308); leave out `--plot` or make the values smaller",
                crate::text::clip_path(path),
                clip(&panel.title),
                num(vlo),
                num(vhi)
            )));
        }
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label.as_str())
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| fail(&e))?;
        for (k, (name, v)) in panel.series.iter().enumerate() {
            let (r, g, b) = TAB10[k % TAB10.len()];
            let color = RGBColor(r, g, b).to_rgba();
            let pts = idx
                .iter()
                .filter_map(|&i| Some((t[i], *v.get(i)?)))
                .filter(|p| p.1.is_finite());
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(|e| fail(&e))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// The "tab10" colour cycle (readable on white).
const TAB10: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// A float for CSV: shortest round-trip text, in exponent form when very small or large
/// (`{}` alone would print 1e-300 with 300 zeros).
pub fn csv_float(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A simulation error as a message, its times shifted by `t0` (the start of a shortened
/// last step) and every number in short form ([`num`]); the words are those of
/// [`SimError`]'s `Display`.
fn sim_error(e: SimError, t0: f64) -> Error {
    let request = matches!(
        e,
        SimError::InvalidStep { .. } | SimError::InvalidDuration { .. }
    );
    let at = |t: f64| num(t0 + t);
    let m = match e {
        SimError::InvalidStep { dt } => {
            format!(
                "the time step must be finite and > 0 (got dt = {})",
                num(dt)
            )
        }
        SimError::InvalidDuration { duration } => {
            format!(
                "the duration must be finite and ≥ 0 (got {})",
                num(duration)
            )
        }
        SimError::NonFiniteState { t, joint } => format!(
            "non-finite state at t = {} s: q{1} or qd{1} is NaN or infinite",
            at(t),
            joint + 1
        ),
        SimError::NonFiniteTorque { t, joint } => format!(
            "the controller returned a non-finite torque tau{} at t = {} s",
            joint + 1,
            at(t)
        ),
        SimError::SingularInertia { t } => format!(
            "the inertia matrix B(q) is singular (not positive definite) at t = {} s",
            at(t)
        ),
        SimError::NonFiniteAcceleration { t, joint } => format!(
            "the forward dynamics returned a non-finite qdd{} at t = {} s",
            joint + 1,
            at(t)
        ),
    };
    let m = format!("simulation stopped: {m}");
    if request {
        Error::Request(m)
    } else {
        Error::Numeric(m)
    }
}

/// Runs `dyngen simulate` for a robot with `interp.n()` joints.
///
/// # Errors
/// [`Error::Request`] for bad settings (lengths of q0/qd0, dt ≤ 0, …), a simulation error
/// (non-finite state, singular B), or a file that cannot be written.
pub fn run(interp: &Interpreter, cfg: &Config) -> Result<Summary> {
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match interp.n() {
                $($n => run_n::<$n>(interp, cfg),)*
                n => Err(Error::Request(format!(
                    "{}: simulation supports 1 to {MAX_JOINTS} joints, not {n}",
                    clip(interp.name())
                ))),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}

fn array_of<const N: usize>(what: &str, v: &[f64], name: &str) -> Result<[f64; N]> {
    if v.is_empty() && what == "--qd0" {
        return Ok([0.0; N]);
    }
    if v.len() != N {
        return Err(Error::Request(format!(
            "`{what}` has {} values but {} has {N} joints",
            v.len(),
            clip(name)
        )));
    }
    Ok(vec_n(v))
}

fn run_n<const N: usize>(interp: &Interpreter, cfg: &Config) -> Result<Summary> {
    let model = interp.model::<N>()?;
    let q0: [f64; N] = array_of("--q0", &cfg.q0, interp.name())?;
    let qd0: [f64; N] = array_of("--qd0", &cfg.qd0, interp.name())?;
    if cfg.controller == ControllerKind::ComputedTorque
        && !(cfg.ref_amplitude.is_finite() && cfg.ref_freq.is_finite() && cfg.omega_n > 0.0)
    {
        return Err(Error::Request(
            "the computed-torque reference needs a finite amplitude and frequency and a gain > 0"
                .into(),
        ));
    }
    let opts = SimOptions {
        dt: cfg.dt,
        integrator: cfg.integrator,
        sampling: Default::default(),
    };
    let reference = CosineSwing {
        q0,
        amplitude: [cfg.ref_amplitude; N],
        omega: [2.0 * std::f64::consts::PI * cfg.ref_freq; N],
    };
    if cfg.no_friction {
        let m = WithFriction::none(model);
        simulate_with(&m, interp.name(), cfg, opts, q0, qd0, &reference)
    } else {
        simulate_with(&model, interp.name(), cfg, opts, q0, qd0, &reference)
    }
}

fn simulate_with<M: Model<N>, const N: usize>(
    m: &M,
    name: &str,
    cfg: &Config,
    opts: SimOptions,
    q0: [f64; N],
    qd0: [f64; N],
    reference: &CosineSwing<N>,
) -> Result<Summary> {
    match cfg.controller {
        ControllerKind::Passive => record(m, name, cfg, opts, q0, qd0, &mut Passive, None),
        ControllerKind::GravityComp => {
            let mut c = GravityCompensation::new(m);
            record(m, name, cfg, opts, q0, qd0, &mut c, None)
        }
        ControllerKind::ComputedTorque => {
            let mut c = ComputedTorque::critically_damped(m, *reference, cfg.omega_n);
            record(m, name, cfg, opts, q0, qd0, &mut c, Some(reference))
        }
    }
}

/// The CSV columns after `t` and the joints' columns, with what each is.
const ENERGY_COLUMNS: [(&str, &str); 3] = [
    ("T", "the kinetic energy"),
    ("U", "the potential energy"),
    ("E", "the total energy T + U"),
];

/// The error for a value of row `t` that is not finite: the column, the time and, at t = 0,
/// the options that set the initial state.
pub(crate) fn non_finite_cell(column: &str, what: &str, x: f64, t: f64) -> Error {
    let origin = if t == 0.0 {
        " (the initial state of `--q0` and `--qd0`)"
    } else {
        ""
    };
    Error::Numeric(format!(
        "simulation stopped: `{column}` ({what}) is {} at t = {} s{origin}: the value does not \
         fit in f64; the state or the description's values are too large (nothing was written)",
        num(x),
        num(t)
    ))
}

#[allow(clippy::too_many_arguments)]
fn record<M: Model<N>, const N: usize>(
    m: &M,
    name: &str,
    cfg: &Config,
    opts: SimOptions,
    q0: [f64; N],
    qd0: [f64; N],
    ctrl: &mut impl Controller<N>,
    reference: Option<&CosineSwing<N>>,
) -> Result<Summary> {
    let steps = check_steps(cfg.duration, cfg.dt, cfg.max_steps)?;
    let mut sim = Simulator::new(m, opts, q0, qd0).map_err(|e| sim_error(e, 0.0))?;
    let io = |e: std::io::Error| crate::outfile::write_error(&cfg.csv, &e);
    // Written to a temporary file renamed over the target at the end, so that a failed run
    // leaves an existing file untouched.
    let mut csv_file = AtomicFile::create(&cfg.csv)?;
    let mut out = std::io::BufWriter::new(csv_file.file());
    writeln!(out, "{}", csv_header(N)).map_err(io)?;
    let keep_plot = cfg.plot.is_some();
    let mut ts = Vec::new();
    let mut qs: Vec<Vec<f64>> = vec![Vec::new(); N];
    let mut es: [Vec<f64>; 3] = Default::default();
    let (mut e0, mut e_end, mut worst, mut tmax) = (f64::NAN, 0.0, 0.0f64, 0.0f64);
    let mut track = reference.map(|_| 0.0f64);
    let start = std::time::Instant::now();
    let mut next_report = 1.0;
    let mut line = String::new();
    let mut rows = 0u64;
    // One CSV row: the state at time `t` and the torque applied from there. Every value is
    // checked after its last operation: a value that is not finite stops the run.
    let mut row = |s: &State<N>, t: f64, tau: &[f64; N]| -> Result<()> {
        let t_kin = m.kinetic_energy(&s.q, &s.qd);
        let u = m.potential_energy(&s.q);
        let e = t_kin + u;
        for ((column, what), x) in ENERGY_COLUMNS.iter().zip([t_kin, u, e]) {
            if !x.is_finite() {
                return Err(non_finite_cell(column, what, x, t));
            }
        }
        // (The simulator has checked q, qd and tau already; checked again as written.)
        let cells = s.q.iter().chain(&s.qd).chain(tau);
        if let Some(k) = cells.clone().position(|x| !x.is_finite()) {
            let (kind, what) = [
                ("q", "a position"),
                ("qd", "a velocity"),
                ("tau", "a torque"),
            ][k / N];
            let x = cells.clone().nth(k).copied().unwrap_or(f64::NAN);
            return Err(non_finite_cell(&format!("{kind}{}", k % N + 1), what, x, t));
        }
        if rows == 0 {
            e0 = e;
        }
        e_end = e;
        worst = worst.max((e - e0).abs());
        tmax = tmax.max(t_kin);
        if let (Some(r), Some(tr)) = (reference, track.as_mut()) {
            let (qr, _, _) = r.at(t);
            for i in 0..N {
                *tr = tr.max((qr[i] - s.q[i]).abs());
            }
        }
        line.clear();
        line.push_str(&csv_float(t));
        for &v in cells.chain(&[t_kin, u, e]) {
            line.push(',');
            line.push_str(&csv_float(v));
        }
        writeln!(out, "{line}").map_err(io)?;
        if keep_plot {
            ts.push(t);
            for i in 0..N {
                qs[i].push(s.q[i]);
            }
            es[0].push(t_kin);
            es[1].push(u);
            es[2].push(e);
        }
        rows += 1;
        if cfg.progress && rows % 256 == 0 {
            let el = start.elapsed().as_secs_f64();
            if el >= next_report {
                // Progress is best effort: a closed stderr must not stop the run.
                let _ = writeln!(
                    std::io::stderr(),
                    "simulate: t = {:.3} of {} s ({:.0} %), {el:.0} s elapsed",
                    t,
                    num(cfg.duration),
                    100.0 * rows as f64 / (steps.count() + 1) as f64
                );
                next_report = el + 1.0;
            }
        }
        Ok(())
    };
    // The whole steps of dt; no row is past the duration (round-off of k·dt included).
    for _ in 0..steps.full {
        let before = *sim.state();
        let tau = sim.step(ctrl).map_err(|e| sim_error(e, 0.0))?;
        row(&before, before.t.min(cfg.duration), &tau)?;
    }
    let mut last = *sim.state();
    let mut t_end = last.t.min(cfg.duration);
    if let Some(h) = steps.last {
        // The last step, shortened to end at the duration: a simulator of step h from the
        // state reached, its controller's clock shifted to the time of that state.
        let t0 = t_end;
        let short_opts = SimOptions { dt: h, ..opts };
        let mut short =
            Simulator::new(m, short_opts, last.q, last.qd).map_err(|e| sim_error(e, t0))?;
        let mut shifted = |t: f64, q: &[f64; N], qd: &[f64; N]| ctrl.torque(t0 + t, q, qd);
        let tau = short.step(&mut shifted).map_err(|e| sim_error(e, t0))?;
        row(&last, t0, &tau)?;
        last = *short.state();
        t_end = cfg.duration;
    }
    let tau = ctrl.torque(t_end, &last.q, &last.qd);
    if let Some(joint) = tau.iter().position(|x| !x.is_finite()) {
        return Err(sim_error(
            SimError::NonFiniteTorque { t: t_end, joint },
            0.0,
        ));
    }
    row(&last, t_end, &tau)?;
    out.flush().map_err(io)?;
    drop(out);
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &cfg.plot {
        let mut panels = vec![Panel {
            title: "joint positions".into(),
            y_label: "q (rad or m)".into(),
            series: (0..N)
                .map(|i| (format!("q{}", i + 1), qs[i].clone()))
                .collect(),
        }];
        panels.push(Panel {
            title: "energy".into(),
            y_label: "J".into(),
            series: ["T", "U", "E"]
                .iter()
                .zip(es)
                .map(|(n, v)| (n.to_string(), v))
                .collect(),
        });
        let plot_file = AtomicFile::create(path)?;
        plot_svg(plot_file.path(), name, &ts, &panels).map_err(|e| match e {
            Error::Numeric(m) => Error::Numeric(m.replace(
                &plot_file.path().display().to_string(),
                &path.display().to_string(),
            )),
            Error::Write { path: p, source } => Error::Write {
                path: p.replace(
                    &plot_file.path().display().to_string(),
                    &path.display().to_string(),
                ),
                source,
            },
            other => other,
        })?;
        csv_file.commit()?;
        plot_file.commit()?;
    } else {
        csv_file.commit()?;
    }
    Ok(Summary {
        rows,
        t_end,
        last_step: steps.last,
        e0,
        e_end,
        energy_drift: drift(worst, e0, tmax),
        tracking_error: track,
        seconds,
    })
}
