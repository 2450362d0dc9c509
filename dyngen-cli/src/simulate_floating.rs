//! `dyngen simulate --floating`: a free-flyer (Pinocchio's conventions: q = [x, y, z, qx, qy,
//! qz, qw, joints], v = [base linear, angular velocity in the base frame, joint rates]) in
//! passive motion (τ = 0: free flight under gravity, the joints limp but for their friction),
//! its forward dynamics, mass matrix and centre of mass interpreted from the graphs the
//! generated module runs ([`FloatingModel`], [`dyngen::lower::named_frames::centroidal`]).
//!
//! RK4 (the default) integrates (q, v) as an ODE in R^(NQ + NV), the quaternion's rate
//! ½ q ⊗ (ω, 0) and the base position's R v (fourth order; the quaternion made unit after
//! each step); semi-implicit Euler moves the configuration on its manifold, q ⊕ v dt (the
//! base by the SE(3) exponential of its body twist, as Pinocchio's `integrate` and the
//! generated `integrate`).

use crate::outfile::AtomicFile;
use crate::simulate::{
    check_steps, csv_float, non_finite_cell, plot_svg, Config, ControllerKind, Panel, Summary,
};
use crate::text::{clip, num};
use dyngen::ir::graph::{Graph, Id, Input};
use dyngen::ir::Program;
use dyngen::lower::floating::FloatingModel;
use dyngen::Robot;
use dyngen::{Error, Result};
use dyngen_rt::sim::Integrator;
use std::io::Write as _;

/// The free-flyer's functions compiled, over the input layout of [`Free::inputs`].
struct Free {
    n: usize,
    offsets: Vec<f64>,
    fd: Program,
    inertia: Program,
    com: Program,
    /// g0 in the world.
    g0: [f64; 3],
}

impl Free {
    fn new(robot: &Robot) -> Result<Free> {
        let values = robot.param_values(&[])?;
        let leaves = dyngen::lower::Leaves::new(robot, &values, &[])?;
        let fm = FloatingModel::new(&leaves, robot)?;
        let coords = robot.coordinates();
        let n = coords.len();
        let offsets = coords
            .iter()
            .map(|&i| dyngen::lower::offset_value(robot, i, &values))
            .collect::<Result<Vec<f64>>>()?;
        let (nq, nv) = (fm.nq, fm.nv);
        let slot = move |x: Input| {
            Ok(match x {
                Input::Cos(i) => i as usize,
                Input::Sin(i) => n + i as usize,
                Input::Q(k) => 2 * n + k as usize,
                Input::Qd(k) => 2 * n + nq + k as usize,
                Input::Tau(k) => 2 * n + nq + nv + k as usize,
                Input::Sgn(k) => 2 * n + nq + 2 * nv + k as usize,
                _ => 2 * n + nq + 3 * nv,
            })
        };
        let compile = |(g, outs): &(Graph, Vec<Id>)| Program::compile(g, outs, slot);
        let (cg, couts) = dyngen::lower::named_frames::centroidal(&leaves, robot)?;
        let mut g0 = [0.0; 3];
        for (k, p) in robot.gravity().iter().enumerate() {
            g0[k] = p.eval(&mut |v| values.get(&v).copied().unwrap_or(f64::NAN));
        }
        Ok(Free {
            n,
            offsets,
            fd: compile(&fm.forward_dynamics)?,
            inertia: compile(&fm.inertia)?,
            com: compile(&(cg, couts[..3].to_vec()))?,
            g0,
        })
    }

    fn nq(&self) -> usize {
        7 + self.n
    }

    fn nv(&self) -> usize {
        6 + self.n
    }

    /// The input vector at (q, v), τ = 0.
    fn inputs(&self, q: &[f64], v: &[f64]) -> Vec<f64> {
        let (n, nq, nv) = (self.n, self.nq(), self.nv());
        let mut x = vec![0.0; 2 * n + nq + 3 * nv + 1];
        for i in 0..n {
            (x[n + i], x[i]) = (q[7 + i] + self.offsets[i]).sin_cos();
        }
        x[2 * n..2 * n + nq].copy_from_slice(q);
        x[2 * n + nq..2 * n + nq + nv].copy_from_slice(v);
        for k in 0..nv {
            x[2 * n + nq + 2 * nv + k] = if v[k] > 0.0 {
                1.0
            } else if v[k] < 0.0 {
                -1.0
            } else {
                0.0
            };
        }
        x
    }

    fn run(&self, p: &Program, q: &[f64], v: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; p.outputs()];
        p.run(&self.inputs(q, v), &mut Vec::new(), &mut out);
        out
    }

    /// (T, U): ½ vᵀ B v and −M g0ᵀ c (M = B's first entry, the total mass).
    fn energies(&self, q: &[f64], v: &[f64]) -> (f64, f64) {
        let nv = self.nv();
        let b = self.run(&self.inertia, q, v);
        let t = 0.5
            * (0..nv)
                .map(|i| v[i] * (0..nv).map(|j| b[i * nv + j] * v[j]).sum::<f64>())
                .sum::<f64>();
        let c = self.run(&self.com, q, v);
        let u = -b[0] * (0..3).map(|k| self.g0[k] * c[k]).sum::<f64>();
        (t, u)
    }
}

/// q ⊕ δ: the base moved by the SE(3) exponential of the body twist δ[0..6] (Pinocchio's
/// `integrate(model, q, δ)`), the joints by δ[6..].
pub fn integrate(q: &[f64], d: &[f64]) -> Vec<f64> {
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let (lin, w) = ([d[0], d[1], d[2]], [d[3], d[4], d[5]]);
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let t = t2.sqrt();
    let (s, co) = (0.5 * t).sin_cos();
    let k = if t < 1e-6 { 0.5 - t2 / 48.0 } else { s / t };
    let e = [k * w[0], k * w[1], k * w[2], co];
    // V(ω) = I + b [ω]× + c [ω]×², by its series where the closed forms cancel.
    let (b, c) = if t < 0.01 {
        (
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
        )
    } else {
        let (st, ct) = t.sin_cos();
        ((1.0 - ct) / t2, (t - st) / (t2 * t))
    };
    let wl = cross(w, lin);
    let wwl = cross(w, wl);
    let p: [f64; 3] = std::array::from_fn(|k| lin[k] + b * wl[k] + c * wwl[k]);
    let r = [q[3], q[4], q[5], q[6]];
    // p in the world: r p r*.
    let u = [r[0], r[1], r[2]];
    let tt = cross(u, p).map(|x| 2.0 * x);
    let ut = cross(u, tt);
    let mut out = q.to_vec();
    for k in 0..3 {
        out[k] = q[k] + p[k] + r[3] * tt[k] + ut[k];
    }
    let m = [
        r[3] * e[0] + r[0] * e[3] + r[1] * e[2] - r[2] * e[1],
        r[3] * e[1] - r[0] * e[2] + r[1] * e[3] + r[2] * e[0],
        r[3] * e[2] + r[0] * e[1] - r[1] * e[0] + r[2] * e[3],
        r[3] * e[3] - r[0] * e[0] - r[1] * e[1] - r[2] * e[2],
    ];
    let norm = m.iter().map(|x| x * x).sum::<f64>().sqrt();
    for k in 0..4 {
        out[3 + k] = m[k] / norm;
    }
    for i in 6..d.len() {
        out[i + 1] = q[i + 1] + d[i];
    }
    out
}

/// q̇ for the velocity v: the base position's rate R v_lin (R of the quaternion made unit),
/// the quaternion's ½ q ⊗ (ω, 0), the joints' rates.
fn rate(q: &[f64], v: &[f64]) -> Vec<f64> {
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    let n2 = x * x + y * y + z * z + w * w;
    let r = [
        [
            n2 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            n2 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            n2 - 2.0 * (x * x + y * y),
        ],
    ];
    let mut out = vec![0.0; q.len()];
    for i in 0..3 {
        out[i] = (0..3).map(|k| r[i][k] * v[k]).sum::<f64>() / n2;
    }
    let (a, b, c) = (v[3], v[4], v[5]);
    out[3] = 0.5 * (w * a + y * c - z * b);
    out[4] = 0.5 * (w * b + z * a - x * c);
    out[5] = 0.5 * (w * c + x * b - y * a);
    out[6] = -0.5 * (x * a + y * b + z * c);
    out[7..].copy_from_slice(&v[6..]);
    out
}

/// Whether the symmetric `n` × `n` matrix `b` (row-major) has a Cholesky factor with
/// positive pivots.
pub fn positive_definite(b: &[f64], n: usize) -> bool {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let d = b[j * n + j] - (0..j).map(|k| l[j * n + k] * l[j * n + k]).sum::<f64>();
        // Relative to the diagonal's scale: a pivot lost to round-off is singular.
        let pivot = d > 1e-12 * b[j * n + j].abs().max(f64::MIN_POSITIVE);
        if !pivot {
            return false;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let x = b[i * n + j] - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
            l[i * n + j] = x / d;
        }
    }
    true
}

/// The CSV header of a free-flyer: `t`, the base's `x, y, z, qx, qy, qz, qw` and the joints'
/// `q1..qn`, the base's `vx, vy, vz, wx, wy, wz` and `qd1..qdn`, then `T, U, E`.
pub fn csv_header(n: usize) -> String {
    let mut h: Vec<String> = vec!["t".into()];
    h.extend(["x", "y", "z", "qx", "qy", "qz", "qw"].map(String::from));
    h.extend((1..=n).map(|i| format!("q{i}")));
    h.extend(["vx", "vy", "vz", "wx", "wy", "wz"].map(String::from));
    h.extend((1..=n).map(|i| format!("qd{i}")));
    h.extend(["T", "U", "E"].map(String::from));
    h.join(",")
}

/// Runs `dyngen simulate --floating` (see the module documentation): `cfg.q0` has NQ values
/// (a unit quaternion), `cfg.qd0` NV or none; passive only.
///
/// # Errors
/// [`Error::Request`] for another controller, wrong lengths or a quaternion that is not unit;
/// [`Error::Numeric`] for a state that stops being finite; [`Error::Write`] for the files.
pub fn run(robot: &Robot, cfg: &Config) -> Result<Summary> {
    if cfg.controller != ControllerKind::Passive {
        return Err(Error::Request(format!(
            "{}: a free-flyer is simulated passive (τ = 0: free flight; the gravity and \
             computed-torque controllers hold a fixed base): leave out `--controller`, or \
             simulate without `--floating`",
            clip(robot.name())
        )));
    }
    let steps = check_steps(cfg.duration, cfg.dt, cfg.max_steps)?;
    let sim = if cfg.no_friction {
        Free::new(&robot.rigid())?
    } else {
        Free::new(robot)?
    };
    let (nq, nv) = (sim.nq(), sim.nv());
    let name = clip(robot.name());
    if cfg.q0.len() != nq {
        return Err(Error::Request(format!(
            "`--q0` has {} values but the floating {name} has nq = {nq} (x, y, z, qx, qy, qz, \
             qw, then the {} joints)",
            cfg.q0.len(),
            sim.n
        )));
    }
    let v0 = match cfg.qd0.len() {
        0 => vec![0.0; nv],
        k if k == nv => cfg.qd0.clone(),
        k => {
            return Err(Error::Request(format!(
                "`--qd0` has {k} values but the floating {name} has nv = {nv} (vx, vy, vz, \
                 wx, wy, wz in the base frame, then the joint rates)"
            )))
        }
    };
    let norm = cfg.q0[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    let unit = (norm - 1.0).abs() <= 1e-6;
    if !unit {
        return Err(Error::Request(format!(
            "`--q0`'s quaternion (qx, qy, qz, qw) = q0[3..7] has norm {}, not 1: give a unit \
             quaternion",
            num(norm)
        )));
    }
    let accel = |q: &[f64], v: &[f64]| sim.run(&sim.fd, q, v);
    let axpy = |a: &[f64], h: f64, b: &[f64]| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| a + h * b).collect()
    };
    // One step of h from (q, v).
    let step = |q: &[f64], v: &[f64], h: f64| -> (Vec<f64>, Vec<f64>) {
        match cfg.integrator {
            Integrator::SemiImplicitEuler => {
                let v1 = axpy(v, h, &accel(q, v));
                let q1 = integrate(q, &v1.iter().map(|x| x * h).collect::<Vec<_>>());
                (q1, v1)
            }
            Integrator::Rk4 => {
                // Classical RK4 on (q, v) in R^(NQ + NV), the quaternion's rate ½ q ⊗ (ω, 0)
                // (its flow keeps the norm, so the scheme is of fourth order), each stage read
                // at its quaternion made unit, and the step's made unit at the end.
                let unit = |q: Vec<f64>| -> Vec<f64> {
                    let mut q = q;
                    let n = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
                    q[3..7].iter_mut().for_each(|x| *x /= n);
                    q
                };
                let stage = |q: &[f64], v: &[f64]| (rate(q, v), accel(&unit(q.to_vec()), v));
                let (k1, a1) = stage(q, v);
                let (q2, v2) = (axpy(q, 0.5 * h, &k1), axpy(v, 0.5 * h, &a1));
                let (k2, a2) = stage(&q2, &v2);
                let (q3, v3) = (axpy(q, 0.5 * h, &k2), axpy(v, 0.5 * h, &a2));
                let (k3, a3) = stage(&q3, &v3);
                let (q4, v4) = (axpy(q, h, &k3), axpy(v, h, &a3));
                let (k4, a4) = stage(&q4, &v4);
                let mean = |x: &[f64], y: &[f64], z: &[f64], w: &[f64]| -> Vec<f64> {
                    (0..x.len())
                        .map(|k| (x[k] + 2.0 * y[k] + 2.0 * z[k] + w[k]) / 6.0)
                        .collect()
                };
                (
                    unit(axpy(q, h, &mean(&k1, &k2, &k3, &k4))),
                    axpy(v, h, &mean(&a1, &a2, &a3, &a4)),
                )
            }
        }
    };
    let io = |e: std::io::Error| crate::outfile::write_error(&cfg.csv, &e);
    let mut csv_file = AtomicFile::create(&cfg.csv)?;
    let mut out = std::io::BufWriter::new(csv_file.file());
    let header = csv_header(sim.n);
    writeln!(out, "{header}").map_err(io)?;
    // The columns after `t`, to name a value that is not finite.
    let columns: Vec<&str> = header.split(',').skip(1).collect();
    let start = std::time::Instant::now();
    let (mut q, mut v) = (cfg.q0.clone(), v0);
    let (mut e0, mut e_end, mut worst, mut tmax, mut rows) = (f64::NAN, 0.0, 0.0f64, 0.0f64, 0u64);
    let (mut ts, mut base, mut es) = (Vec::new(), vec![Vec::new(); 3], vec![Vec::new(); 3]);
    let mut line = String::new();
    let mut row = |q: &[f64], v: &[f64], t: f64| -> Result<()> {
        if let Some(k) = q.iter().chain(v).position(|x| !x.is_finite()) {
            let x = q.iter().chain(v).nth(k).copied().unwrap_or(f64::NAN);
            let what = if k < nq { "a coordinate" } else { "a velocity" };
            return Err(non_finite_cell(columns[k], what, x, t));
        }
        let (tk, u) = sim.energies(q, v);
        let e = tk + u;
        for (k, x) in [tk, u, e].into_iter().enumerate() {
            if !x.is_finite() {
                return Err(non_finite_cell(columns[nq + nv + k], "an energy", x, t));
            }
        }
        if rows == 0 {
            e0 = e;
        }
        e_end = e;
        worst = worst.max((e - e0).abs());
        tmax = tmax.max(tk);
        line.clear();
        line.push_str(&csv_float(t));
        for &x in q.iter().chain(v).chain(&[tk, u, e]) {
            line.push(',');
            line.push_str(&csv_float(x));
        }
        writeln!(out, "{line}").map_err(io)?;
        if cfg.plot.is_some() {
            ts.push(t);
            for k in 0..3 {
                base[k].push(q[k]);
            }
            for (k, x) in [tk, u, e].into_iter().enumerate() {
                es[k].push(x);
            }
        }
        rows += 1;
        Ok(())
    };
    // A step that leaves the finite numbers: B(q) singular where it started (a body that
    // moves with no kinetic energy: a massless root link, say), or a state too large.
    let singular = |q: &[f64], t: f64| -> Option<Error> {
        let b = sim.run(&sim.inertia, q, &vec![0.0; nv]);
        (!positive_definite(&b, nv)).then(|| {
            Error::Numeric(format!(
                "simulation stopped: the mass matrix B(q) is singular (not positive definite) \
                 at t = {} s: a body can move with no kinetic energy (a floating root link \
                 without mass or inertia, say); give the root link an `<inertial>`, or \
                 simulate without `--floating`",
                num(t)
            ))
        })
    };
    // (A body that moves without energy does so everywhere: checked before the first step,
    // where round-off would otherwise give huge finite accelerations for a while.)
    if let Some(e) = singular(&q, 0.0) {
        return Err(e);
    }
    row(&q, &v, 0.0)?;
    let whole = (0..steps.full).map(|k| (cfg.dt, ((k + 1) as f64 * cfg.dt).min(cfg.duration)));
    for (h, t) in whole.chain(steps.last.map(|h| (h, cfg.duration))) {
        let (q1, v1) = step(&q, &v, h);
        if !v1.iter().all(|x| x.is_finite()) {
            if let Some(e) = singular(&q, t - h) {
                return Err(e);
            }
        }
        (q, v) = (q1, v1);
        row(&q, &v, t)?;
    }
    out.flush().map_err(io)?;
    drop(out);
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &cfg.plot {
        let series = |names: [&str; 3], vals: Vec<Vec<f64>>| {
            names
                .iter()
                .zip(vals)
                .map(|(n, v)| (n.to_string(), v))
                .collect()
        };
        let panels = [
            Panel {
                title: "base position".into(),
                y_label: "m".into(),
                series: series(["x", "y", "z"], base),
            },
            Panel {
                title: "energy".into(),
                y_label: "J".into(),
                series: series(["T", "U", "E"], es),
            },
        ];
        let plot_file = AtomicFile::create(path)?;
        plot_svg(plot_file.path(), robot.name(), &ts, &panels)?;
        csv_file.commit()?;
        plot_file.commit()?;
    } else {
        csv_file.commit()?;
    }
    Ok(Summary {
        rows,
        t_end: cfg.duration,
        last_step: steps.last,
        e0,
        e_end,
        energy_drift: crate::simulate::drift(worst, e0, tmax),
        tracking_error: None,
        seconds,
    })
}
