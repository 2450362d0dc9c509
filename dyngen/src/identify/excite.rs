//! Exciting trajectories: finite Fourier series per joint, their settings checked before any
//! work, and the samples they give (the exact model's torques plus Gaussian noise).

use super::Sample;
use crate::error::{Error, Result};
use crate::model::lagrange::SymbolicModel;
use crate::model::numeric::{Binding, State};
use crate::robot::Robot;
use rand::{Rng, SeedableRng};

/// Most samples [`excitation_samples`] generates in one call.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Parameters of an exciting trajectory: per joint a finite Fourier series
/// q_i(t) = q0_i + Σ_{l=1}^{L} a_il/(ω_f l) sin(ω_f l t) − b_il/(ω_f l) cos(ω_f l t),
/// ω_f = 2π `base_freq_hz`, with q0 = 0 and seeded random a_il, b_il scaled so that
/// |q_i(t) − q0_i| ≤ `amplitude` at all times.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Number of harmonics L.
    pub harmonics: usize,
    /// Fundamental frequency f = ω_f / 2π in Hz; the trajectory is periodic with period 1/f.
    pub base_freq_hz: f64,
    /// Bound on |q_i − q0_i| (rad for revolute joints, m for prismatic ones).
    pub amplitude: f64,
    /// Seed of the random Fourier coefficients (and of the torque noise).
    pub seed: u64,
}

impl Default for Excitation {
    /// 5 harmonics of 0.1 Hz, amplitude 0.8, seed 1.
    fn default() -> Self {
        Excitation {
            harmonics: 5,
            base_freq_hz: 0.1,
            amplitude: 0.8,
            seed: 1,
        }
    }
}

/// A standard normal number (Box–Muller).
pub(super) fn normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.gen::<f64>(); // (0, 1]
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A setting of an exciting trajectory ([`excitation_samples`]), as its errors name it: the
/// library says "the base frequency", the command line says `` `--freq` ``
/// ([`excitation_samples_named`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum ExciteSetting {
    /// The duration (s).
    Duration,
    /// The sampling rate (Hz).
    Rate,
    /// The number of harmonics ([`Excitation::harmonics`]).
    Harmonics,
    /// The base frequency (Hz, [`Excitation::base_freq_hz`]).
    Freq,
    /// The amplitude ([`Excitation::amplitude`]).
    Amplitude,
    /// The relative torque noise.
    Noise,
}

impl ExciteSetting {
    /// The library's name of the setting: `the duration`, `the sampling rate`, `the number of
    /// harmonics`, `the base frequency`, `the amplitude`, `the noise level`.
    pub fn describe(self) -> &'static str {
        match self {
            ExciteSetting::Duration => "the duration",
            ExciteSetting::Rate => "the sampling rate",
            ExciteSetting::Harmonics => "the number of harmonics",
            ExciteSetting::Freq => "the base frequency",
            ExciteSetting::Amplitude => "the amplitude",
            ExciteSetting::Noise => "the noise level",
        }
    }
}

/// A number for a message: the shortest text that reads back to `x`, in exponent form when
/// small or large (`1e300`, `1.2e12`, never 300 digits).
fn short(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e7).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Samples of an exciting trajectory ([`Excitation`]) at `rate_hz` for `duration` seconds
/// (t_k = k / `rate_hz`, k = 0 … round(`duration`·`rate_hz`) − 1), with analytic q̇, q̈ and
/// τ from the exact model ([`SymbolicModel::new`], friction included) plus Gaussian noise of
/// standard deviation `noise` × (RMS of that joint's noiseless τ), e.g. 0.01 for 1 %.
/// The trajectory depends only on `ex`; the noise is drawn after the coefficients from the
/// same seed. A free-flyer's base moves too (six more series: its position and ZYX Euler
/// angles), its samples in Pinocchio's conventions (q of 7 + n, v, v̇ and τ of 6 + n, τ from
/// the free-flyer's Newton–Euler graph). Every value returned is finite: each is checked after its last operation.
///
/// # Errors
/// [`Error::Request`] for non-positive or non-finite settings, no samples or more than
/// [`MAX_SAMPLES`], or settings whose trajectory overflows f64 (amplitude × (2π × frequency ×
/// harmonics)², the bound on |q̈|, must be finite); [`Error::Numeric`] for a trajectory value
/// or a torque that is not finite, before or after the noise (naming the column, the sample
/// and its time); [`Error::Unbound`] naming a symbol without a value.
pub fn excitation_samples(
    robot: &Robot,
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
) -> Result<Vec<Sample>, Error> {
    excitation_samples_with(robot, &[], ex, duration, rate_hz, noise)
}

/// [`excitation_samples`] with parameter values `overrides` (`--set NAME=VALUE`).
///
/// # Errors
/// As [`excitation_samples`], and the errors of [`Robot::param_values`] for an override
/// naming no parameter.
pub fn excitation_samples_with(
    robot: &Robot,
    overrides: &[(String, f64)],
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
) -> Result<Vec<Sample>, Error> {
    let names = |s: ExciteSetting| s.describe().to_string();
    excitation_samples_named(robot, overrides, ex, duration, rate_hz, noise, &names)
}

/// Checks the settings of [`excitation_samples`] before any work, and returns the number of
/// samples. `name` names each setting in the messages (see [`excitation_samples_named`]).
///
/// # Errors
/// [`Error::Request`] as [`excitation_samples`] for the settings alone.
pub fn check_excitation(
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
    name: &dyn Fn(ExciteSetting) -> String,
) -> Result<usize, Error> {
    use ExciteSetting as S;
    let positive = |s: ExciteSetting, x: f64| -> Result<()> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(Error::Request(format!(
                "{} must be a positive finite number, not {}",
                name(s),
                short(x)
            )))
        }
    };
    positive(S::Duration, duration)?;
    positive(S::Rate, rate_hz)?;
    positive(S::Freq, ex.base_freq_hz)?;
    for (s, x) in [(S::Amplitude, ex.amplitude), (S::Noise, noise)] {
        if !(x.is_finite() && x >= 0.0) {
            return Err(Error::Request(format!(
                "{} must be a finite number ≥ 0, not {}",
                name(s),
                short(x)
            )));
        }
    }
    if ex.harmonics == 0 || ex.harmonics > 1000 {
        return Err(Error::Request(format!(
            "{} must be between 1 and 1000, not {}",
            name(S::Harmonics),
            ex.harmonics
        )));
    }
    let count = (duration * rate_hz).round();
    if count < 1.0 {
        return Err(Error::Request(format!(
            "{} {} s at {} {} Hz gives no samples",
            name(S::Duration),
            short(duration),
            name(S::Rate),
            short(rate_hz)
        )));
    }
    if count > MAX_SAMPLES as f64 {
        return Err(Error::Request(format!(
            "{} {} s at {} {} Hz gives {} samples; at most {MAX_SAMPLES} are supported",
            name(S::Duration),
            short(duration),
            name(S::Rate),
            short(rate_hz),
            short(count)
        )));
    }
    // |q_i| ≤ A, |q̇_i| ≤ A ω_f L and |q̈_i| ≤ A (ω_f L)² (the coefficients' scaling), and
    // ω_f L t stays below ω_f L × duration: all must be finite for the trajectory to be.
    let w_top = std::f64::consts::TAU * ex.base_freq_hz * ex.harmonics as f64;
    let qdd_top = ex.amplitude * w_top * w_top;
    let settings = format!(
        "{} {} Hz with {} {} and {} {}",
        name(S::Freq),
        short(ex.base_freq_hz),
        name(S::Harmonics),
        ex.harmonics,
        name(S::Amplitude),
        short(ex.amplitude)
    );
    if !(qdd_top.is_finite() && (w_top * w_top).is_finite()) {
        return Err(Error::Request(format!(
            "{settings} makes accelerations beyond the range of f64 (amplitude × (2π × \
             frequency × harmonics)² is {}; f64 ends at about 1.8e308): lower {}, {} or {}",
            short(ex.amplitude * w_top * w_top),
            name(S::Freq),
            name(S::Amplitude),
            name(S::Harmonics)
        )));
    }
    if !(w_top * duration).is_finite() {
        return Err(Error::Request(format!(
            "{settings} over {} {} s makes phases beyond the range of f64 (2π × frequency × \
             harmonics × duration is {}): lower {} or {}",
            name(S::Duration),
            short(duration),
            short(w_top * duration),
            name(S::Freq),
            name(S::Duration)
        )));
    }
    Ok(count as usize)
}

/// [`excitation_samples_with`], its messages naming each setting as `name` says (the
/// command line's `` `--freq` ``, the library's "the base frequency").
///
/// # Errors
/// As [`excitation_samples_with`].
pub fn excitation_samples_named(
    robot: &Robot,
    overrides: &[(String, f64)],
    ex: &Excitation,
    duration: f64,
    rate_hz: f64,
    noise: f64,
    name: &dyn Fn(ExciteSetting) -> String,
) -> Result<Vec<Sample>, Error> {
    use ExciteSetting as S;
    let count = check_excitation(ex, duration, rate_hz, noise, name)?;
    if robot.floating().is_some() {
        // A free-flyer: the base moves too (Pinocchio's q, v, v̇; see excite_floating.rs).
        return super::excite_floating::samples(
            robot,
            overrides,
            ex,
            (count, rate_hz, noise),
            name,
        );
    }
    let n = robot.dof();
    let params = robot.param_values(overrides)?;
    let model = SymbolicModel::new(robot);
    let tau_polys = model.tau(robot, true);

    let mut rng = rand::rngs::StdRng::seed_from_u64(ex.seed);
    let wf = std::f64::consts::TAU * ex.base_freq_hz;
    let harm = ex.harmonics;
    // coef[i][l] = (a_il, b_il), scaled so that Σ_l (|a| + |b|)/(ω_f l) = amplitude.
    let coef: Vec<Vec<(f64, f64)>> = (0..n)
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

    // The sample, its time and the column of a value that is not finite.
    let at = |step: usize, column: String, x: f64| {
        format!(
            "`{column}` is {} at sample {} (t = {} s)",
            short(x),
            step + 1,
            short(step as f64 / rate_hz)
        )
    };
    let lower_trajectory = format!(
        "lower {}, {} or {}",
        name(S::Freq),
        name(S::Amplitude),
        name(S::Harmonics)
    );
    let mut samples = Vec::with_capacity(count);
    for step in 0..count {
        let t = step as f64 / rate_hz;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            for (l, (a, b)) in coef[i].iter().enumerate() {
                let w = wf * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                q[i] += a / w * s - b / w * c;
                qd[i] += a * c + b * s;
                qdd[i] += w * (b * c - a * s);
            }
        }
        // The state's last operation is above: checked before the model sees it (a NaN
        // would read as a variable without a value).
        for (kind, v) in [("q", &q), ("qd", &qd), ("qdd", &qdd)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::Numeric(format!(
                    "{}: the trajectory does not fit in f64; {lower_trajectory}",
                    at(step, format!("{kind}{}", i + 1), v[i])
                )));
            }
        }
        let state = State { q, qd, qdd };
        let tau = Binding::new(robot, &params, &state)?.eval_vec(&tau_polys)?;
        if let Some(i) = tau.iter().position(|x| !x.is_finite()) {
            return Err(Error::Numeric(format!(
                "{}: the torques overflow along the trajectory (values too large for f64); \
                 {lower_trajectory}, or give the description's values in SI units",
                at(step, format!("tau{}", i + 1), tau[i])
            )));
        }
        let State { q, qd, qdd } = state;
        samples.push(Sample { q, qd, qdd, tau });
    }
    if noise > 0.0 {
        let rms: Vec<f64> = (0..n)
            .map(|i| {
                let ss: f64 = samples.iter().map(|s| s.tau[i] * s.tau[i]).sum();
                let rms = (ss / count as f64).sqrt();
                if rms.is_finite() {
                    return rms;
                }
                // The squares overflow: the same RMS, scaled by the largest |τ_i|.
                let top = samples.iter().map(|s| s.tau[i].abs()).fold(0.0, f64::max);
                let ss: f64 = samples.iter().map(|s| (s.tau[i] / top).powi(2)).sum();
                top * (ss / count as f64).sqrt()
            })
            .collect();
        for s in &mut samples {
            for (i, t) in s.tau.iter_mut().enumerate() {
                *t += noise * rms[i] * normal(&mut rng);
            }
        }
        // The torques' last operation is the noise: checked after it.
        for (step, s) in samples.iter().enumerate() {
            if let Some(i) = s.tau.iter().position(|x| !x.is_finite()) {
                return Err(Error::Numeric(format!(
                    "{} once the noise is added ({} {} × the RMS {} of joint {}'s torques): \
                     the value does not fit in f64 (about 1.8e308); lower {}",
                    at(step, format!("tau{}", i + 1), s.tau[i]),
                    name(S::Noise),
                    short(noise),
                    short(rms[i]),
                    i + 1,
                    name(S::Noise)
                )));
            }
        }
    }
    Ok(samples)
}
