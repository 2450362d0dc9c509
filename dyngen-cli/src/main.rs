//! The `dyngen` command-line tool: print the symbolic model of a robot, evaluate it,
//! generate exciting trajectories and identify its base parameters.

use dyngen::identify::{self, Excitation};
use dyngen::model::numeric::{Evaluator, State};
use dyngen::print::{render, Part, Printout};
use dyngen::Keep;
use dyngen::{Config, Error, Robot, SymbolicModel};
use dyngen_cli::outfile::{check_outputs, write_atomic};
use dyngen_cli::text::{bounded, clip, clip_path, num};
use std::io::Write as _;
use std::process::ExitCode;

mod args;
mod eval_tree;
use args::{Cli, Cmd, EvalArgs, ExciteArgs, GenerateArgs, IdentifyArgs, PrintArgs, SimulateArgs};
use eval_tree::{
    contact_entry, eval_floating, fixed_frames, non_finite, offsets, recursion_entries, sized,
    FloatingState, GraphState,
};

/// The configuration of the global chain flags (`chain`), with `keep` and the parameter
/// values `set` added.
fn load_options(chain: &Config, keep: Keep, set: Vec<(String, String)>) -> Config {
    let mut c = chain.clone();
    c.keep(keep);
    for (name, value) in set {
        c.value(name, value);
    }
    c
}

/// Reads the global chain flags into a configuration.
fn chain_options(cli: &Cli) -> Result<Config, Error> {
    let mut c = Config::new();
    c.face(dyngen::Face::Cli);
    for l in &cli.lock {
        for (joint, value) in Config::parse_locks(l).map_err(Error::Request)? {
            c.lock(joint, value);
        }
    }
    if let Some(g) = cli.gravity.as_deref() {
        c.gravity(
            Config::parse_gravity(g).map_err(|e| Error::Request(format!("`--gravity`: {e}")))?,
        );
    }
    if let Some(tip) = &cli.tip {
        c.tip(tip);
    }
    if let Some(root) = &cli.root {
        c.root(root);
    }
    c.floating(cli.floating);
    for f in &cli.frames {
        c.frame(f);
    }
    for f in &cli.contacts {
        c.contact(f);
    }
    Ok(c)
}

/// The exit status after a write to a closed pipe: 128 + SIGPIPE, what a shell reports for
/// `cat` or `grep` killed by the signal (Rust ignores SIGPIPE, so the write fails instead).
const EXIT_BROKEN_PIPE: u8 = 141;

/// A line on stderr, made short whoever wrote it ([`bounded`]: long numbers in short form,
/// long echoed values and lines cut); a failure to write it (a closed or full stderr) is
/// ignored rather than a panic, as `eprintln!` would.
fn note(line: &str) {
    let line = bounded(line, false);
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
            let s = clip(&s);
            note(&format!(
                "error: symbol `{s}` has no value; give it one in the description's `params:` \
                 or with `--set {s}=VALUE`"
            ));
            ExitCode::FAILURE
        }
        Err(Error::Settings(list)) => {
            for e in list {
                note(&format!("error: {e}"));
            }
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
                Error::Request(format!(
                    "`--set {}`: expected NAME=VALUE, e.g. `--set g=9.81`",
                    clip(s)
                ))
            })?;
            Ok((name.trim().to_string(), value.trim().to_string()))
        })
        .collect()
}

/// Loads a description with the chain flags and `--set NAME=VALUE` overrides.
fn load(chain: &Config, robot: &std::path::Path, set: &[String]) -> Result<Robot, Error> {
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
        Cmd::Generate(a) => generate(&chain, cli.gravity, a),
        Cmd::Simulate(a) => simulate(&chain, cli.gravity, a),
    }
}

/// `dyngen print`.
fn print(chain: &Config, a: PrintArgs) -> Result<String, Error> {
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
        Some(list) => Part::parse_list(&list.join(",")).map_err(Error::Request)?,
        None if r.floating().is_some() => {
            vec![Part::B, Part::C, Part::G, Part::Friction, Part::Tau]
        }
        None => Part::MODEL.to_vec(),
    };
    if r.floating().is_some() {
        note(&format!(
            "note: `{}` has a floating base: printed as the computation of each part",
            clip(r.name())
        ));
        return dyngen::print::render_floating(&r, &parts, format);
    }
    let b = match expand {
        true => dyngen::model::inertia_matrix(&r),
        false => match Printout::of(&r, &parts) {
            Printout::Closed(b) => b,
            Printout::Steps => {
                note(&format!(
                    "note: `{}` is printed as the computation of each part, not as \
                     expanded closed forms; `--expand` expands them (long)",
                    clip(r.name())
                ));
                return dyngen::print::render_steps(&r, &parts, format);
            }
        },
    };
    if let Some(w) = dyngen::print::size_warning(&r, &b, &parts) {
        note(&format!(
            "warning: {w}; print fewer with `--only` (e.g. `--only B,g`), or use `eval` \
             or `generate`, which do not expand them"
        ));
    }
    let model = SymbolicModel::with_inertia(&r, b);
    render(&r, &model, &parts, format)
}

/// `dyngen eval`.
fn eval(chain: &Config, a: EvalArgs) -> Result<String, Error> {
    let EvalArgs {
        robot,
        q,
        qd,
        qdd,
        tau,
        states,
        friction,
        derivatives,
        set,
    } = a;
    let r = load(chain, &robot, &set)?;
    let params = r.param_values(&[])?;
    if r.floating().is_some() {
        let state = FloatingState { q, qd, qdd, tau };
        return eval_floating(&r, &params, state, states, friction, derivatives);
    }
    let recursions = tau.is_some() || derivatives || !r.contacts().is_empty();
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
        return Err(Error::Request(format!(
            "`q` has {} values but the robot has {n} {what}: give {n}",
            q.len()
        )));
    }
    let ev = Evaluator::new(&r);
    match states {
        Some(path) => {
            let label = clip_path(&path);
            let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
                path: label.clone(),
                source: e,
            })?;
            let list = read_states(&label, &text, (r.dof(), r.dof()))?;
            let mut out = Vec::with_capacity(list.len());
            for (k, s) in list.iter().enumerate() {
                let e = ev.evaluate(&params, s, friction).map_err(|e| match e {
                    Error::Request(m) => Error::Request(format!("{label}: state {}: {m}", k + 1)),
                    Error::Numeric(m) => Error::Numeric(format!("{label}: state {}: {m}", k + 1)),
                    other => other,
                })?;
                out.push(e);
            }
            Ok(serde_json::to_string_pretty(&out).expect("serialisable") + "\n")
        }
        None => {
            let q = q.ok_or_else(|| {
                Error::Request(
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
            if r.frames().is_empty() && !recursions {
                return Ok(serde_json::to_string_pretty(&e).expect("serialisable") + "\n");
            }
            let mut value = serde_json::to_value(&e).expect("serialisable");
            let serde_json::Value::Object(m) = &mut value else {
                unreachable!("an evaluation is a JSON object")
            };
            if !r.frames().is_empty() {
                if let serde_json::Value::Object(x) = fixed_frames(&r, &params, &s)? {
                    m.extend(x);
                }
            }
            if recursions {
                let leaves = dyngen::lower::Leaves::new(&r, &params, &[])?;
                let rigid = r.rigid();
                let fm = dyngen::lower::floating::FloatingModel::new(
                    &leaves,
                    if friction { &r } else { &rigid },
                )?;
                let v = vec![0.0; r.dof()];
                let (qd, qdd) = (
                    if s.qd.is_empty() { &v } else { &s.qd },
                    if s.qdd.is_empty() { &v } else { &s.qdd },
                );
                let tau = tau.map(|t| sized("tau", t, r.dof(), "robot")).transpose()?;
                let x = GraphState {
                    q: &s.q,
                    v: qd,
                    a: qdd,
                    tau: tau.as_deref(),
                    offsets: &offsets(&r, &params)?,
                };
                m.extend(recursion_entries(&fm, &x, derivatives));
                if !r.contacts().is_empty() {
                    let fr = dyngen::lower::named_frames::named_frames(&leaves, &r)?;
                    let model_robot = if friction { &r } else { &rigid };
                    let cd = dyngen::lower::contacts::contact_dynamics(model_robot, &fm, &fr);
                    m.insert("contacts".into(), contact_entry(&r, &fm, &cd, &x));
                }
            }
            if let Some(bad) = non_finite(&value) {
                return Err(Error::Numeric(format!(
                    "`{bad}` is not finite at this state: the state or the parameters are too \
                     large"
                )));
            }
            Ok(serde_json::to_string_pretty(&value).expect("serialisable") + "\n")
        }
    }
}

/// The states of an `eval --states` file: a JSON array of `{"q": [...], "qd": [...], "qdd":
/// [...]}` (a UTF-8 byte-order mark first is skipped, as in YAML), each of `n` values (`qd`,
/// `qdd` may be left out for zeros). Errors are at their line:column, in characters.
fn read_states(label: &str, text: &str, (nq, nv): (usize, usize)) -> Result<Vec<State>, Error> {
    const HINT: &str = "expected a JSON array of {\"q\": [...], \"qd\": [...], \"qdd\": [...]}";
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let list: Vec<State> = serde_json::from_str(text).map_err(|e| {
        // serde_json's message ends with its position, in bytes; the diagnostic has its own.
        let m = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        let m = m.strip_suffix(&suffix).unwrap_or(&m);
        // (It quotes a string of the file whole: `invalid type: string "…"`.)
        let m = dyngen_cli::text::short_spans(m, '"');
        Error::Input(Box::new(
            dyngen::Diagnostic::at(label, json_pos(text, e.line(), e.column()), m).with_hint(HINT),
        ))
    })?;
    for (k, s) in list.iter().enumerate() {
        for (name, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd)] {
            let n = if name == "q" { nq } else { nv };
            if v.len() != n && (name == "q" || !v.is_empty()) {
                let zeros = if name == "q" {
                    ""
                } else {
                    ", or leave it out for zeros"
                };
                let what = if nq == nv { "joints" } else { "coordinates" };
                return Err(Error::Request(format!(
                    "{label}: state {}: `{name}` has {} values but the robot has {n} {what}; \
                     give `\"{name}\"` as a JSON array of {n} numbers{zeros}",
                    k + 1,
                    v.len()
                )));
            }
        }
    }
    Ok(list)
}

/// serde_json's position (1-based line; column = the bytes read on that line, 0 before its
/// first) as a 1-based line and column in characters, as every other diagnostic has it.
fn json_pos(text: &str, line: usize, column: usize) -> dyngen::Pos {
    let line = line.max(1);
    let l = text.split('\n').nth(line - 1).unwrap_or("");
    let mut at = column.min(l.len());
    while !l.is_char_boundary(at) {
        at += 1;
    }
    let col = l[..at].chars().count().max(1);
    dyngen::Pos::new(
        u32::try_from(line).unwrap_or(u32::MAX),
        u32::try_from(col).unwrap_or(u32::MAX),
    )
}

/// Every number `identify` prints is finite, but where the data do not determine it: a
/// standard error or the condition number may be +∞, written `null` (docs/cli.md).
fn check_identification(id: &identify::Identification) -> Result<(), Error> {
    let bad = |entry: String, x: f64| {
        Err(Error::Numeric(format!(
            "{entry} is {}: the result does not fit in f64 (the samples' values are too \
             large); nothing was written",
            num(x)
        )))
    };
    let named = |key: &str, j: usize| match id.names.get(j) {
        Some(n) => format!("`{key}[{j}]` (`{}`)", clip(n)),
        None => format!("`{key}[{j}]`"),
    };
    if let Some(j) = id.pib.iter().position(|x| !x.is_finite()) {
        return bad(named("pib", j), id.pib[j]);
    }
    if let Some(j) = id
        .std_err
        .iter()
        .position(|&x| !(x.is_finite() || x == f64::INFINITY))
    {
        return bad(named("std_err", j), id.std_err[j]);
    }
    if !(id.cond.is_finite() || id.cond == f64::INFINITY) {
        return bad("`cond`".into(), id.cond);
    }
    if !id.residual.is_finite() {
        return bad("`residual`".into(), id.residual);
    }
    Ok(())
}

/// `dyngen identify`.
fn identify(chain: &Config, a: IdentifyArgs) -> Result<String, Error> {
    let IdentifyArgs { robot, data, set } = a;
    let r = load(chain, &robot, &set)?;
    let label = clip_path(&data);
    let file = std::fs::File::open(&data).map_err(|e| Error::Io {
        path: label.clone(),
        source: e,
    })?;
    // The rows stream from the file into the least-squares problem: memory does not
    // grow with the number of samples.
    let input = std::io::BufReader::with_capacity(1 << 16, file);
    // A free-flyer's rows: q of 7 + n values, v, v̇ and τ of 6 + n (Pinocchio's conventions).
    let reader = match r.floating() {
        Some(_) => identify::SampleReader::floating(&label, input, r.dof())?,
        None => identify::SampleReader::new(&label, input, r.dof())?,
    };
    let in_file = |e: Error| match e {
        Error::Request(m) => Error::Request(format!("{label}: {m}")),
        Error::Numeric(m) => Error::Numeric(format!("{label}: {m}")),
        Error::Identification(m) => Error::Identification(format!("{label}: {m}")),
        other => other,
    };
    let ident = identify::Identifier::new(&r, &[]).map_err(in_file)?;
    let mut acc = ident.accumulator();
    for s in reader {
        acc.push(&s?).map_err(in_file)?;
    }
    let id = acc.finish().map_err(in_file)?;
    check_identification(&id).map_err(in_file)?;
    for w in &id.warnings {
        note(&format!("warning: {w}"));
    }
    Ok(serde_json::to_string_pretty(&id).expect("serialisable") + "\n")
}

/// `dyngen excite`.
fn excite(chain: &Config, a: ExciteArgs) -> Result<String, Error> {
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
    let samples =
        identify::excitation_samples_named(&r, &[], &ex, duration, rate, noise, &excite_option)?;
    let csv = match r.floating() {
        Some(_) => identify::write_samples_csv_floating(&samples, r.dof()),
        None => identify::write_samples_csv(&samples, r.dof()),
    };
    match output {
        None => Ok(csv),
        Some(path) => {
            write_atomic(&path, csv.as_bytes())?;
            note(&format!(
                "wrote {} samples to {}",
                samples.len(),
                clip_path(&path)
            ));
            Ok(String::new())
        }
    }
}

/// The option of `excite` that sets each setting of the trajectory, for its messages.
fn excite_option(s: identify::ExciteSetting) -> String {
    use identify::ExciteSetting as S;
    let option = match s {
        S::Duration => "--duration",
        S::Rate => "--rate",
        S::Harmonics => "--harmonics",
        S::Freq => "--freq",
        S::Amplitude => "--amplitude",
        S::Noise => "--noise",
    };
    format!("`{option}`")
}

/// A code-generation overflow in the gravity terms (`gravity`, `potential_energy`,
/// `gravity_jacobian`) while `--gravity` replaces the description's gravity, said in terms of
/// the option; any other error as it is.
fn gravity_overflow(gravity: Option<&str>) -> impl Fn(Error) -> Error + '_ {
    move |e| match (e, gravity) {
        (
            Error::Generation {
                function: Some(f),
                message: m,
            },
            Some(g),
        ) if m.contains("too large for f64")
            && ["gravity", "potential_energy", "gravity_jacobian"].contains(&f.as_str()) =>
        {
            let constant = m
                .split_once("the constant ")
                .and_then(|(_, rest)| rest.split_once(" of the model"))
                .map_or(String::new(), |(c, _)| format!(" (a constant {c} of g(q))"));
            Error::Request(format!(
                "`--gravity {}` is too large for this robot: the gravity terms of the model \
                 overflow f64{constant}, whose range ends at about 1.8e308; give the gravity \
                 vector in m/s², e.g. `--gravity 0,0,-9.81`, and the description's values in SI \
                 units",
                clip(g)
            ))
        }
        (e, _) => e,
    }
}

/// `dyngen generate`.
fn generate(chain: &Config, gravity: Option<String>, a: GenerateArgs) -> Result<String, Error> {
    let GenerateArgs {
        robot,
        output,
        scalar,
        libm,
        module,
        runtime,
        fma,
        lang,
    } = a;
    let c = lang != dyngen::codegen::Lang::Rust;
    if c && output.is_none() {
        return Err(Error::Request(
            "`--lang c` and `--lang cpp` write two or three files (NAME.h, NAME.c, NAME.hpp): \
             give the directory with `-o DIR`"
                .to_string(),
        ));
    }
    if let Some(path) = &output {
        if !c {
            check_outputs(&[&robot], &[("-o", path)])?;
        }
    }
    let mut config = load_options(chain, Keep::None, Vec::new());
    if let Some(m) = module {
        config.module(m);
    }
    if libm {
        config.math(dyngen::codegen::Math::Libm);
    }
    config
        .scalar(scalar)
        .source(robot.display().to_string())
        .runtime(runtime)
        .lang(lang);
    if let Some(on) = fma {
        config.fma(on);
    }
    let warn = &mut |w: &str| note(&format!("warning: {w}"));
    if let (true, Some(dir)) = (c, &output) {
        let (_, files) =
            dyngen::codegen::generate_files(dyngen::codegen::Source::File(&robot), &config, warn)
                .map_err(gravity_overflow(gravity.as_deref()))?;
        std::fs::create_dir_all(dir).map_err(|e| {
            Error::Request(format!(
                "cannot create the directory {}: {e}",
                clip_path(dir)
            ))
        })?;
        let paths: Vec<std::path::PathBuf> = files.iter().map(|f| dir.join(&f.name)).collect();
        let outs: Vec<(&str, &std::path::Path)> =
            paths.iter().map(|p| ("-o", p.as_path())).collect();
        check_outputs(&[&robot], &outs)?;
        let mut out = String::new();
        for (f, p) in files.iter().zip(&paths) {
            write_atomic(p, f.text.as_bytes())?;
            out += &format!("wrote {}\n", clip_path(p));
        }
        return Ok(out);
    }
    let code = dyngen::generate(dyngen::codegen::Source::File(&robot), &config, warn)
        .and_then(|g| g.text())
        .map_err(gravity_overflow(gravity.as_deref()))?;
    match output {
        None => Ok(code),
        Some(path) => {
            write_atomic(&path, code.as_bytes())?;
            Ok(String::new())
        }
    }
}

/// `dyngen simulate`.
fn simulate(chain: &Config, gravity: Option<String>, a: SimulateArgs) -> Result<String, Error> {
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
    let floating = r.floating().is_some();
    // A free-flyer's default: the base at the origin, level; the joints at zero.
    let rest = match floating {
        true => (0..7 + r.dof())
            .map(|k| f64::from(u8::from(k == 6)))
            .collect(),
        false => vec![0.0; r.dof()],
    };
    let cfg = simulate::Config {
        q0: q0.unwrap_or(rest),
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
    let s = if floating {
        dyngen_cli::simulate_floating::run(&r, &cfg)
            .map_err(gravity_overflow(gravity.as_deref()))?
    } else {
        let interp = Interpreter::new(&r).map_err(gravity_overflow(gravity.as_deref()))?;
        simulate::run(&interp, &cfg)?
    };
    let last = match s.last_step {
        Some(h) => format!(", the last step {} s", num(h)),
        None => String::new(),
    };
    let mut out = format!(
        "{}: {} rows (t = 0 to {} s, dt = {}{last}) in {:.2} s; E(0) = {}, E(end) = {}, max |E - E(0)| relative = {:.3e}\n",
        clip(r.name()),
        s.rows,
        num(s.t_end),
        num(dt),
        s.seconds,
        num(s.e0),
        num(s.e_end),
        s.energy_drift
    );
    if let Some(e) = s.tracking_error {
        out += &format!("computed torque: max |q_d - q| = {e:.3e}\n");
    }
    out += &format!("wrote {}\n", clip_path(&csv));
    if let Some(p) = plot {
        out += &format!("wrote {}\n", clip_path(&p));
    }
    Ok(out)
}
