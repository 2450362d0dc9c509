//! The `dyngen` command-line tool: print the symbolic model of a robot, evaluate it,
//! generate exciting trajectories and identify its base parameters.

use dyngen::identify::{self, Excitation};
use dyngen::model::numeric::{Evaluator, State};
use dyngen::print::{render, Part, Printout};
use dyngen::robot::Keep;
use dyngen::{Error, LoadOptions, Robot, SymbolicModel};
use dyngen_cli::outfile::{check_outputs, write_atomic};
use std::io::Write as _;
use std::process::ExitCode;

mod args;
use args::{Cli, Cmd, EvalArgs, ExciteArgs, GenerateArgs, IdentifyArgs, PrintArgs, SimulateArgs};

/// The load options of the global chain flags (`chain`), with `keep` and `set` added.
fn load_options(chain: &LoadOptions, keep: Keep, set: Vec<(String, String)>) -> LoadOptions {
    LoadOptions {
        keep,
        set,
        ..chain.clone()
    }
}

/// Reads the global chain flags into load options.
fn chain_options(cli: &Cli) -> Result<LoadOptions, Error> {
    let mut lock = Vec::new();
    for l in &cli.lock {
        lock.extend(LoadOptions::parse_locks(l).map_err(Error::Invalid)?);
    }
    let gravity = cli
        .gravity
        .as_deref()
        .map(LoadOptions::parse_gravity)
        .transpose()
        .map_err(|e| Error::Invalid(format!("`--gravity`: {e}")))?;
    Ok(LoadOptions {
        tip: cli.tip.clone(),
        root: cli.root.clone(),
        lock,
        gravity,
        face: dyngen::Face::Cli,
        ..LoadOptions::default()
    })
}

/// The exit status after a write to a closed pipe: 128 + SIGPIPE, what a shell reports for
/// `cat` or `grep` killed by the signal (Rust ignores SIGPIPE, so the write fails instead).
const EXIT_BROKEN_PIPE: u8 = 141;

/// A line on stderr; a failure to write it (a closed or full stderr) is ignored rather
/// than a panic, as `eprintln!` would.
fn note(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}");
    let _ = err.flush();
}

/// Writes the command's output to stdout. A closed pipe (`dyngen … | head -1`) ends quietly
/// with status [`EXIT_BROKEN_PIPE`]; any other failure (a full disk) is an error, status 1.
fn emit(out: &str) -> ExitCode {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(EXIT_BROKEN_PIPE),
        Err(e) => {
            note(&format!("error: cannot write to standard output: {e}"));
            ExitCode::FAILURE
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(out) => emit(&out),
        Err(Error::Unbound(s)) => {
            // The library names the description; here the command line can give the value.
            note(&format!(
                "error: symbol `{s}` has no value; give it one in the description's `params:` \
                 or with `--set {s}=VALUE`"
            ));
            ExitCode::FAILURE
        }
        Err(e) => {
            note(&format!("error: {e}"));
            ExitCode::FAILURE
        }
    }
}

/// `NAME=VALUE` pairs; the value is kept as exact text (a decimal is its rational).
fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>, Error> {
    sets.iter()
        .map(|s| {
            let (name, value) = s.split_once('=').ok_or_else(|| {
                Error::Invalid(format!(
                    "`--set {s}`: expected NAME=VALUE, e.g. `--set g=9.81`"
                ))
            })?;
            Ok((name.trim().to_string(), value.trim().to_string()))
        })
        .collect()
}

/// Loads a description with the chain flags and `--set NAME=VALUE` overrides.
fn load(chain: &LoadOptions, robot: &std::path::Path, set: &[String]) -> Result<Robot, Error> {
    let set = parse_sets(set)?;
    let r = Robot::from_file(robot, &load_options(chain, Keep::None, set))?;
    warn(&r);
    Ok(r)
}

/// Prints the description's warnings to stderr.
fn warn(r: &Robot) {
    for w in r
        .warnings()
        .iter()
        .chain(&dyngen::print::unchecked_conditions(r))
    {
        note(&format!("warning: {w}"));
    }
}

fn run(cli: Cli) -> Result<String, Error> {
    let chain = chain_options(&cli)?;
    match cli.cmd {
        Cmd::Print(a) => print(&chain, a),
        Cmd::Eval(a) => eval(&chain, a),
        Cmd::Identify(a) => identify(&chain, a),
        Cmd::Excite(a) => excite(&chain, a),
        Cmd::Generate(a) => generate(&chain, a),
        Cmd::Simulate(a) => simulate(&chain, a),
    }
}

/// `dyngen print`.
fn print(chain: &LoadOptions, a: PrintArgs) -> Result<String, Error> {
    let PrintArgs {
        robot,
        format,
        only,
        symbolic,
        expand,
    } = a;
    let keep = if symbolic { Keep::All } else { Keep::None };
    let r = Robot::from_file(&robot, &load_options(chain, keep, Vec::new()))?;
    warn(&r);
    let parts = match only {
        Some(list) => Part::parse_list(&list.join(",")).map_err(Error::Invalid)?,
        None => Part::MODEL.to_vec(),
    };
    let b = match expand {
        true => dyngen::model::lagrange::inertia_matrix(&r),
        false => match Printout::of(&r, &parts) {
            Printout::Closed(b) => b,
            Printout::Steps => {
                note(&format!(
                    "note: `{}` is printed as the computation of each part, not as \
                     expanded closed forms; `--expand` expands them (long)",
                    r.name()
                ));
                return dyngen::print::render_steps(&r, &parts, format);
            }
        },
    };
    if let Some(w) = dyngen::print::size_warning(&r, &b, &parts) {
        eprintln!(
            "warning: {w}; print fewer with `--only` (e.g. `--only B,g`), or use `eval` \
             or `generate`, which do not expand them"
        );
    }
    let model = SymbolicModel::with_inertia(&r, b);
    Ok(render(&r, &model, &parts, format))
}

/// `dyngen eval`.
fn eval(chain: &LoadOptions, a: EvalArgs) -> Result<String, Error> {
    let EvalArgs {
        robot,
        q,
        qd,
        qdd,
        states,
        friction,
        set,
    } = a;
    let r = load(chain, &robot, &set)?;
    let params = r.param_values(&[])?;
    // A state of the wrong length fails before the model is derived.
    if let Some(q) = q.as_ref().filter(|q| q.len() != r.dof()) {
        let n = r.dof();
        let what = if r.coupled().is_empty() {
            "joints".to_string()
        } else {
            format!(
                "coordinates ({} joints, {} of them coupled)",
                r.n(),
                r.coupled().len()
            )
        };
        return Err(Error::Invalid(format!(
            "`q` has {} values but the robot has {n} {what}: give {n}",
            q.len()
        )));
    }
    let ev = Evaluator::new(&r);
    match states {
        Some(path) => {
            let label = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
                path: label.clone(),
                source: e,
            })?;
            let list: Vec<State> = serde_json::from_str(&text).map_err(|e| {
                Error::Input(Box::new(
                    dyngen::Diagnostic::at(
                        &label,
                        dyngen::Pos::new(e.line() as u32, e.column() as u32),
                        e.to_string(),
                    )
                    .with_hint(
                        "expected a JSON array of {\"q\": [...], \"qd\": [...], \"qdd\": [...]}",
                    ),
                ))
            })?;
            let mut out = Vec::with_capacity(list.len());
            for (k, s) in list.iter().enumerate() {
                let e = ev.evaluate(&params, s, friction).map_err(|e| match e {
                    Error::Invalid(m) => Error::Invalid(format!("{label}: state {}: {m}", k + 1)),
                    other => other,
                })?;
                out.push(e);
            }
            Ok(serde_json::to_string_pretty(&out).expect("serialisable") + "\n")
        }
        None => {
            let q = q.ok_or_else(|| {
                Error::Invalid(
                    "give the joint positions with `--q 0.1,0.2,…` or a file with `--states FILE`"
                        .into(),
                )
            })?;
            let s = State {
                q,
                qd: qd.unwrap_or_default(),
                qdd: qdd.unwrap_or_default(),
            };
            let e = ev.evaluate(&params, &s, friction)?;
            Ok(serde_json::to_string_pretty(&e).expect("serialisable") + "\n")
        }
    }
}

/// `dyngen identify`.
fn identify(chain: &LoadOptions, a: IdentifyArgs) -> Result<String, Error> {
    let IdentifyArgs { robot, data, set } = a;
    let r = load(chain, &robot, &set)?;
    let label = data.display().to_string();
    let file = std::fs::File::open(&data).map_err(|e| Error::Io {
        path: label.clone(),
        source: e,
    })?;
    // The rows stream from the file into the least-squares problem: memory does not
    // grow with the number of samples.
    let reader = identify::SampleReader::new(
        &label,
        std::io::BufReader::with_capacity(1 << 16, file),
        r.dof(),
    )?;
    let in_file = |e: Error| match e {
        Error::Invalid(m) => Error::Invalid(format!("{label}: {m}")),
        other => other,
    };
    let ident = identify::Identifier::new(&r, &[]).map_err(in_file)?;
    let mut acc = ident.accumulator();
    for s in reader {
        acc.push(&s?).map_err(in_file)?;
    }
    let id = acc.finish().map_err(in_file)?;
    for w in &id.warnings {
        note(&format!("warning: {w}"));
    }
    Ok(serde_json::to_string_pretty(&id).expect("serialisable") + "\n")
}

/// `dyngen excite`.
fn excite(chain: &LoadOptions, a: ExciteArgs) -> Result<String, Error> {
    let ExciteArgs {
        robot,
        duration,
        rate,
        harmonics,
        freq,
        amplitude,
        seed,
        noise,
        set,
        output,
    } = a;
    if let Some(path) = &output {
        check_outputs(&[&robot], &[("-o", path)])?;
    }
    let r = load(chain, &robot, &set)?;
    let ex = Excitation {
        harmonics,
        base_freq_hz: freq,
        amplitude,
        seed,
    };
    let samples = identify::excitation_samples(&r, &ex, duration, rate, noise)?;
    let csv = identify::write_samples_csv(&samples, r.dof());
    match output {
        None => Ok(csv),
        Some(path) => {
            write_atomic(&path, csv.as_bytes())?;
            note(&format!(
                "wrote {} samples to {}",
                samples.len(),
                path.display()
            ));
            Ok(String::new())
        }
    }
}

/// `dyngen generate`.
fn generate(chain: &LoadOptions, a: GenerateArgs) -> Result<String, Error> {
    let GenerateArgs {
        robot,
        output,
        scalar,
        libm,
        module,
        runtime,
        fma,
    } = a;
    if let Some(path) = &output {
        check_outputs(&[&robot], &[("-o", path)])?;
    }
    let mut opts = dyngen::Options::new(dyngen::Face::Cli);
    opts.load = load_options(chain, Keep::None, Vec::new());
    let g = &mut opts.generate;
    g.module = module;
    g.scalar = scalar;
    if libm {
        g.math = dyngen::codegen::Math::Libm;
    }
    g.source = robot.display().to_string();
    g.runtime = runtime;
    g.fma = fma;
    let r = Robot::from_file(&robot, &opts.load)?;
    warn(&r);
    let code = dyngen::codegen::generate(&r, &opts.generate)?;
    match output {
        None => Ok(code),
        Some(path) => {
            write_atomic(&path, code.as_bytes())?;
            Ok(String::new())
        }
    }
}

/// `dyngen simulate`.
fn simulate(chain: &LoadOptions, a: SimulateArgs) -> Result<String, Error> {
    let SimulateArgs {
        robot,
        q0,
        qd0,
        duration,
        dt,
        integrator,
        controller,
        ref_amplitude,
        ref_freq,
        omega_n,
        no_friction,
        csv,
        plot,
        set,
        max_steps,
    } = a;
    use dyngen_cli::simulate::{self, Interpreter};
    // Before any work: the step cap and outputs that would clobber an input.
    simulate::check_steps(duration, dt, max_steps)?;
    let mut outputs = vec![("--csv", csv.as_path())];
    if let Some(p) = &plot {
        outputs.push(("--plot", p.as_path()));
    }
    check_outputs(&[&robot], &outputs)?;
    let r = load(chain, &robot, &set)?;
    let interp = Interpreter::new(&r)?;
    let cfg = simulate::Config {
        q0: q0.unwrap_or_else(|| vec![0.0; r.dof()]),
        qd0: qd0.unwrap_or_default(),
        duration,
        dt,
        integrator,
        controller,
        no_friction,
        ref_amplitude,
        ref_freq,
        omega_n,
        csv: csv.clone(),
        plot: plot.clone(),
        progress: true,
        max_steps,
    };
    let s = simulate::run(&interp, &cfg)?;
    let mut out = format!(
        "{}: {} rows (t = 0 to {} s, dt = {dt}) in {:.2} s; E(0) = {}, E(end) = {}, max |E - E(0)| relative = {:.3e}\n",
        r.name(),
        s.rows,
        (s.rows.saturating_sub(1)) as f64 * dt,
        s.seconds,
        s.e0,
        s.e_end,
        s.energy_drift
    );
    if let Some(e) = s.tracking_error {
        out += &format!("computed torque: max |q_d - q| = {e:.3e}\n");
    }
    out += &format!("wrote {}\n", csv.display());
    if let Some(p) = plot {
        out += &format!("wrote {}\n", p.display());
    }
    Ok(out)
}
