//! Simulation of a robot known only at run time (`dyngen simulate`): the lowered expression
//! graphs of [`dyngen::lower::lower`](fn@dyngen::lower::lower) are interpreted behind the [`dyngen_rt::Model`] trait and
//! integrated by [`dyngen_rt::sim`], with the trajectory written as CSV and plotted as SVG.
//!
//! The interpreter evaluates the same graphs the code generator emits, so a simulation here
//! and one with the generated code agree to rounding; the generated code is much faster (the
//! interpreter walks the graph and allocates per call).
//!
//! The reference of the computed-torque controller: every joint follows
//! q_d,i(t) = q0_i + A (1 − cos 2π f t) (rest at q0 at t = 0, a swing of 2A with period 1/f),
//! with critically damped gains K_p = ω_n², K_d = 2 ω_n.

use crate::outfile::AtomicFile;
use dyngen::error::{Error, Result};
use dyngen::ir::{EvalInput, Func, Function, Lowered};
use dyngen::robot::Robot;
use dyngen_rt::adapters::WithFriction;
use dyngen_rt::sim::{
    ComputedTorque, Controller, CosineSwing, GravityCompensation, Integrator, Passive, Reference,
    SimError, SimOptions, Simulator,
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
    params: Vec<f64>,
    /// Index in `lowered.functions` of each of [`Func::MODEL`].
    fns: [usize; Func::MODEL.len()],
}

impl Interpreter {
    /// Lowers `robot`, whose parameters must all have values.
    ///
    /// # Errors
    /// [`Error::Invalid`] when a symbol has no value (name it with `--set NAME=VALUE`), or
    /// any error of [`codegen::lower`](fn@codegen::lower).
    pub fn new(robot: &Robot) -> Result<Interpreter> {
        let lowered = dyngen::lower::lower(robot)?;
        if !lowered.params.is_empty() {
            return Err(Error::Invalid(format!(
                "{}: simulation needs a value for every symbol; without one: {} (give each \
                 with `--set NAME=VALUE`)",
                robot.name(),
                lowered.params.join(", ")
            )));
        }
        let mut fns = [0; Func::MODEL.len()];
        for (k, func) in Func::MODEL.iter().enumerate() {
            fns[k] = lowered
                .functions
                .iter()
                .position(|f| f.func == *func)
                .ok_or_else(|| Error::Invalid(format!("lowered model has no `{}`", func.name())))?;
        }
        Ok(Interpreter {
            lowered,
            params: Vec::new(),
            fns,
        })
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

    fn f(&self, func: Func) -> &Function {
        let k = Func::MODEL
            .iter()
            .position(|f| *f == func)
            .expect("a method of the Model trait");
        &self.lowered.functions[self.fns[k]]
    }

    fn eval(&self, func: Func, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) -> Vec<f64> {
        let x = EvalInput {
            q,
            qd,
            qdd,
            tau,
            pi: &[],
            params: &self.params,
        };
        self.f(func).eval(&self.lowered, &x)
    }

    /// The model with `N` joints.
    ///
    /// # Errors
    /// [`Error::Invalid`] when the robot does not have `N` joints.
    pub fn model<const N: usize>(&self) -> Result<Interpreted<'_, N>> {
        if self.n() != N {
            return Err(Error::Invalid(format!(
                "{} has {} joints, not {N}",
                self.name(),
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

/// The number of steps round(`duration` / `dt`) of a run, checked against `max_steps`
/// before any work is done.
///
/// # Errors
/// [`Error::Invalid`] for a time step that is not finite and > 0, a duration that is not
/// finite and ≥ 0, or more than `max_steps` steps (the message names the count and
/// `--max-steps`).
pub fn check_steps(duration: f64, dt: f64, max_steps: u64) -> Result<u64> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(sim_error(SimError::InvalidStep { dt }));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(sim_error(SimError::InvalidDuration { duration }));
    }
    let k = (duration / dt).round();
    if k > max_steps as f64 {
        return Err(Error::Invalid(format!(
            "--duration {} s at --dt {} s is {k:e} steps (one CSV row each); at most \
             {max_steps} are allowed: use a larger `--dt`, a shorter `--duration`, or raise the \
             cap with `--max-steps N`",
            csv_float(duration),
            csv_float(dt)
        )));
    }
    Ok(k as u64)
}

/// What a run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Number of CSV rows (steps + 1).
    pub rows: u64,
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
/// [`Error::Invalid`] when the file cannot be written.
pub fn plot_svg(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<()> {
    use plotters::prelude::*;
    let fail = |e: &dyn std::fmt::Display| {
        Error::Invalid(format!("{}: cannot write the plot: {e}", path.display()))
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
        let (lo, hi) = (lo - pad, hi + pad);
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

fn sim_error(e: SimError) -> Error {
    Error::Invalid(format!("simulation stopped: {e}"))
}

/// Runs `dyngen simulate` for a robot with `interp.n()` joints.
///
/// # Errors
/// [`Error::Invalid`] for bad settings (lengths of q0/qd0, dt ≤ 0, …), a simulation error
/// (non-finite state, singular B), or a file that cannot be written.
pub fn run(interp: &Interpreter, cfg: &Config) -> Result<Summary> {
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match interp.n() {
                $($n => run_n::<$n>(interp, cfg),)*
                n => Err(Error::Invalid(format!(
                    "{}: simulation supports 1 to {MAX_JOINTS} joints, not {n}",
                    interp.name()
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
        return Err(Error::Invalid(format!(
            "`{what}` has {} values but {name} has {N} joints",
            v.len()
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
        return Err(Error::Invalid(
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
    let mut sim = Simulator::new(m, opts, q0, qd0).map_err(sim_error)?;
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
    let mut write_err = None;
    let start = std::time::Instant::now();
    let mut next_report = 1.0;
    let mut line = String::new();
    let mut rows = 0u64;
    let res = sim.run(cfg.duration, ctrl, |s, tau| {
        let t_kin = m.kinetic_energy(&s.q, &s.qd);
        let u = m.potential_energy(&s.q);
        let e = t_kin + u;
        if rows == 0 {
            e0 = e;
        }
        e_end = e;
        worst = worst.max((e - e0).abs());
        tmax = tmax.max(t_kin);
        if let (Some(r), Some(tr)) = (reference, track.as_mut()) {
            let (qr, _, _) = r.at(s.t);
            for i in 0..N {
                *tr = tr.max((qr[i] - s.q[i]).abs());
            }
        }
        line.clear();
        line.push_str(&csv_float(s.t));
        for &v in s.q.iter().chain(&s.qd).chain(tau).chain(&[t_kin, u, e]) {
            line.push(',');
            line.push_str(&csv_float(v));
        }
        if write_err.is_none() {
            if let Err(err) = writeln!(out, "{line}") {
                write_err = Some(err);
            }
        }
        if keep_plot {
            ts.push(s.t);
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
                    s.t,
                    cfg.duration,
                    100.0 * rows as f64 / (steps + 1) as f64
                );
                next_report = el + 1.0;
            }
        }
    });
    if let Some(e) = write_err {
        return Err(io(e));
    }
    out.flush().map_err(io)?;
    drop(out);
    res.map_err(sim_error)?;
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
            Error::Invalid(m) => Error::Invalid(m.replace(
                &plot_file.path().display().to_string(),
                &path.display().to_string(),
            )),
            other => other,
        })?;
        csv_file.commit()?;
        plot_file.commit()?;
    } else {
        csv_file.commit()?;
    }
    Ok(Summary {
        rows,
        e0,
        e_end,
        energy_drift: worst / e0.abs().max(tmax),
        tracking_error: track,
        seconds,
    })
}
