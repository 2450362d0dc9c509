//! A free-flyer's exciting trajectory ([`super::excitation_samples`] for a floating base): the
//! joints' finite Fourier series as for a fixed base (the same coefficients), then six more
//! for the base, its position (x, y, z) and its orientation as ZYX Euler angles (roll φ,
//! pitch θ, yaw ψ: R = Rz(ψ) Ry(θ) Rx(φ), |θ| ≤ the amplitude), the samples in Pinocchio's
//! conventions: q = [x, y, z, qx, qy, qz, qw, joints], v = [Rᵀ ṗ, ω in the base frame, q̇],
//! v̇ = [Rᵀ p̈ − ω × Rᵀ ṗ, ω̇, q̈] (the derivative of v, as Pinocchio's free-flyer
//! acceleration), τ of the free-flyer's Newton–Euler graph (friction included) plus noise.

use super::{ExciteSetting, Sample};
use crate::error::{Error, Result};
use crate::ir::EvalInput;
use crate::lower::floating::FloatingModel;
use crate::lower::Leaves;
use crate::robot::Robot;
use rand::{Rng, SeedableRng};

/// The samples of [`super::excitation_samples_named`] for the free-flyer `robot`, `count` of
/// them (checked by [`super::check_excitation`]).
///
/// # Errors
/// As [`super::excitation_samples_named`].
pub(super) fn samples(
    robot: &Robot,
    overrides: &[(String, f64)],
    ex: &super::Excitation,
    (count, rate_hz, noise): (usize, f64, f64),
    name: &dyn Fn(ExciteSetting) -> String,
) -> Result<Vec<Sample>> {
    let n = robot.dof();
    let (nq, nv) = (7 + n, 6 + n);
    let params = robot.param_values(overrides)?;
    let leaves = Leaves::new(robot, &params, &[])?;
    let fm = FloatingModel::new(&leaves, robot)?;
    let offsets = robot
        .coordinates()
        .iter()
        .map(|&i| crate::lower::offset_value(robot, i, &params))
        .collect::<Result<Vec<f64>>>()?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(ex.seed);
    let wf = std::f64::consts::TAU * ex.base_freq_hz;
    let harm = ex.harmonics;
    // The joints' n series first (as a fixed base draws them), then the base's six.
    let coef: Vec<Vec<(f64, f64)>> = (0..n + 6)
        .map(|_| {
            let raw: Vec<(f64, f64)> = (0..harm)
                .map(|_| (rng.gen_range(-1.0..=1.0), rng.gen_range(-1.0..=1.0)))
                .collect();
            let bound: f64 = raw
                .iter()
                .enumerate()
                .map(|(l, (a, b))| (a.abs() + b.abs()) / (wf * (l + 1) as f64))
                .sum();
            let k = if bound > 0.0 {
                ex.amplitude / bound
            } else {
                0.0
            };
            raw.into_iter().map(|(a, b)| (a * k, b * k)).collect()
        })
        .collect();
    // (value, rate, acceleration) of series `i` at t.
    let series = |i: usize, t: f64| {
        let (mut x, mut xd, mut xdd) = (0.0, 0.0, 0.0);
        for (l, (a, b)) in coef[i].iter().enumerate() {
            let w = wf * (l + 1) as f64;
            let (s, c) = (w * t).sin_cos();
            x += a / w * s - b / w * c;
            xd += a * c + b * s;
            xdd += w * (b * c - a * s);
        }
        (x, xd, xdd)
    };
    let mut out = Vec::with_capacity(count);
    for step in 0..count {
        let t = step as f64 / rate_hz;
        let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
        for i in 0..n {
            (q[7 + i], v[6 + i], a[6 + i]) = series(i, t);
        }
        let b: Vec<(f64, f64, f64)> = (0..6).map(|k| series(n + k, t)).collect();
        let (p, pd, pdd) = (
            [b[0].0, b[1].0, b[2].0],
            [b[0].1, b[1].1, b[2].1],
            [b[0].2, b[1].2, b[2].2],
        );
        let [(f, fd, fdd), (th, thd, thdd), (ps, psd, psdd)] = [b[3], b[4], b[5]];
        let (sf, cf) = f.sin_cos();
        let (st, ct) = th.sin_cos();
        let (sp, cp) = ps.sin_cos();
        // R = Rz(ψ) Ry(θ) Rx(φ), world ← base.
        let r = [
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ];
        let rt = |x: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|c| (0..3).map(|k| r[k][c] * x[k]).sum())
        };
        // The quaternion qz ⊗ qy ⊗ qx (x, y, z, w).
        let half = |x: f64| (x / 2.0).sin_cos();
        let ((s1, c1), (s2, c2), (s3, c3)) = (half(f), half(th), half(ps));
        let quat = [
            c3 * c2 * s1 - s3 * s2 * c1,
            c3 * s2 * c1 + s3 * c2 * s1,
            s3 * c2 * c1 - c3 * s2 * s1,
            c3 * c2 * c1 + s3 * s2 * s1,
        ];
        q[..3].copy_from_slice(&p);
        q[3..7].copy_from_slice(&quat);
        // ω in the base frame and its derivative.
        let w = [
            fd - psd * st,
            thd * cf + psd * sf * ct,
            -thd * sf + psd * cf * ct,
        ];
        let wd = [
            fdd - psdd * st - psd * thd * ct,
            thdd * cf - thd * fd * sf + psdd * sf * ct + psd * fd * cf * ct - psd * thd * sf * st,
            -thdd * sf - thd * fd * cf + psdd * cf * ct - psd * fd * sf * ct - psd * thd * cf * st,
        ];
        let vb = rt(pd);
        let ab = rt(pdd);
        let wxv = [
            w[1] * vb[2] - w[2] * vb[1],
            w[2] * vb[0] - w[0] * vb[2],
            w[0] * vb[1] - w[1] * vb[0],
        ];
        for k in 0..3 {
            v[k] = vb[k];
            v[3 + k] = w[k];
            a[k] = ab[k] - wxv[k];
            a[3 + k] = wd[k];
        }
        let bad = |v: &[f64]| v.iter().position(|x| !x.is_finite());
        for (kind, x) in [("q", &q), ("qd", &v), ("qdd", &a)] {
            if let Some(i) = bad(x) {
                return Err(Error::Numeric(format!(
                    "`{kind}{}` is {} at sample {} (t = {t} s): the trajectory does not fit \
                     in f64; lower {}, {} or {}",
                    i + 1,
                    x[i],
                    step + 1,
                    name(ExciteSetting::Freq),
                    name(ExciteSetting::Amplitude),
                    name(ExciteSetting::Harmonics)
                )));
            }
        }
        let x = EvalInput {
            q: &q,
            qd: &v,
            qdd: &a,
            ..Default::default()
        };
        let tau = crate::ir::eval_graph(&fm.tau.0, &fm.tau.1, &offsets, 7, &x);
        if let Some(i) = bad(&tau) {
            return Err(Error::Numeric(format!(
                "`tau{}` is {} at sample {} (t = {t} s): the torques overflow along the \
                 trajectory; lower {} or {}, or give the description's values in SI units",
                i + 1,
                tau[i],
                step + 1,
                name(ExciteSetting::Freq),
                name(ExciteSetting::Amplitude)
            )));
        }
        out.push(Sample {
            q,
            qd: v,
            qdd: a,
            tau,
        });
    }
    if noise > 0.0 {
        for i in 0..nv {
            let top = out.iter().map(|s| s.tau[i].abs()).fold(0.0, f64::max);
            if top == 0.0 {
                continue;
            }
            let ss: f64 = out.iter().map(|s| (s.tau[i] / top).powi(2)).sum();
            let rms = top * (ss / count as f64).sqrt();
            for s in &mut out {
                s.tau[i] += noise * rms * super::excite::normal(&mut rng);
                if !s.tau[i].is_finite() {
                    return Err(Error::Numeric(format!(
                        "`tau{}` does not fit in f64 once the noise is added; lower {}",
                        i + 1,
                        name(ExciteSetting::Noise)
                    )));
                }
            }
        }
    }
    Ok(out)
}
