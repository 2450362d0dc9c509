//! The command line: clap's builder, without its derive macro (which alone would add a second
//! build of syn and clap_derive to every build of the CLI, about a sixth of the README's first
//! command). The texts are those a derive would take from doc comments: one line each, no
//! final period; the commands and flags are declared in the order their help lists them.

use clap::builder::{PossibleValue, PossibleValuesParser};
use clap::{value_parser, Arg, ArgAction, ArgMatches, Command};
use dyngen::codegen::Scalar;
use dyngen::print::Format;
use dyngen_cli::simulate::ControllerKind;
use dyngen_cli::text::bounded;
use dyngen_rt::sim::Integrator;
use std::io::Write as _;
use std::path::PathBuf;

/// The parsed command line.
pub struct Cli {
    pub cmd: Cmd,
    /// `--tip`, `--root`, `--lock` (repeatable) and `--gravity`, valid on every command.
    pub tip: Option<String>,
    pub root: Option<String>,
    pub lock: Vec<String>,
    pub gravity: Option<String>,
    /// `--floating`: the URDF's root body is a free-flyer.
    pub floating: bool,
    /// `--frames LINK,…` (repeatable): the named frames.
    pub frames: Vec<String>,
    /// `--contacts LINK,…` (repeatable): the point contacts.
    pub contacts: Vec<String>,
}

/// A command and its arguments.
pub enum Cmd {
    Print(PrintArgs),
    Eval(EvalArgs),
    Identify(IdentifyArgs),
    Excite(ExciteArgs),
    Generate(GenerateArgs),
    Simulate(SimulateArgs),
}

/// The arguments of `dyngen print`.
pub struct PrintArgs {
    pub robot: PathBuf,
    pub format: Format,
    pub only: Option<Vec<String>>,
    pub symbolic: bool,
    pub expand: bool,
}

/// The arguments of `dyngen eval`.
pub struct EvalArgs {
    pub robot: PathBuf,
    pub q: Option<Vec<f64>>,
    pub qd: Option<Vec<f64>>,
    pub qdd: Option<Vec<f64>>,
    pub tau: Option<Vec<f64>>,
    pub states: Option<PathBuf>,
    pub friction: bool,
    pub derivatives: bool,
    pub set: Vec<String>,
}

/// The arguments of `dyngen identify`.
pub struct IdentifyArgs {
    pub robot: PathBuf,
    pub data: PathBuf,
    pub set: Vec<String>,
}

/// The arguments of `dyngen excite`.
pub struct ExciteArgs {
    pub robot: PathBuf,
    pub duration: f64,
    pub rate: f64,
    pub harmonics: usize,
    pub freq: f64,
    pub amplitude: f64,
    pub seed: u64,
    pub noise: f64,
    pub set: Vec<String>,
    pub output: Option<PathBuf>,
}

/// The arguments of `dyngen generate`.
pub struct GenerateArgs {
    pub robot: PathBuf,
    pub output: Option<PathBuf>,
    pub scalar: Scalar,
    pub libm: bool,
    pub module: Option<String>,
    pub runtime: bool,
    /// `--fma` / `--no-fma`; neither: fused where the target has FMA.
    pub fma: Option<bool>,
    pub lang: dyngen::codegen::Lang,
}

/// The arguments of `dyngen simulate`.
pub struct SimulateArgs {
    pub robot: PathBuf,
    pub q0: Option<Vec<f64>>,
    pub qd0: Option<Vec<f64>>,
    pub duration: f64,
    pub dt: f64,
    pub integrator: Integrator,
    pub controller: ControllerKind,
    pub ref_amplitude: f64,
    pub ref_freq: f64,
    pub omega_n: f64,
    pub no_friction: bool,
    pub csv: PathBuf,
    pub plot: Option<PathBuf>,
    pub set: Vec<String>,
    pub max_steps: u64,
}

impl Cli {
    /// Parses the process's arguments; prints help, the version or the error and exits where
    /// clap says so.
    pub fn parse() -> Cli {
        match command().try_get_matches() {
            Ok(m) => Cli::from(m),
            Err(e) => exit(e),
        }
    }

    fn from(m: ArgMatches) -> Cli {
        let (name, sub) = m.subcommand().expect("a command is required");
        let cmd = match name {
            "print" => Cmd::Print(PrintArgs {
                robot: path(sub, "robot"),
                format: match text(sub, "format").as_str() {
                    "latex" => Format::Latex,
                    _ => Format::Text,
                },
                only: sub.get_many::<String>("only").map(|v| v.cloned().collect()),
                symbolic: sub.get_flag("symbolic"),
                expand: sub.get_flag("expand"),
            }),
            "eval" => Cmd::Eval(EvalArgs {
                robot: path(sub, "robot"),
                q: floats(sub, "q"),
                qd: floats(sub, "qd"),
                qdd: floats(sub, "qdd"),
                tau: floats(sub, "tau"),
                states: sub.get_one::<PathBuf>("states").cloned(),
                friction: sub.get_flag("friction"),
                derivatives: sub.get_flag("derivatives"),
                set: texts(sub, "set"),
            }),
            "identify" => Cmd::Identify(IdentifyArgs {
                robot: path(sub, "robot"),
                data: path(sub, "data"),
                set: texts(sub, "set"),
            }),
            "excite" => Cmd::Excite(ExciteArgs {
                robot: path(sub, "robot"),
                duration: value(sub, "duration"),
                rate: value(sub, "rate"),
                harmonics: value(sub, "harmonics"),
                freq: value(sub, "freq"),
                amplitude: value(sub, "amplitude"),
                seed: value(sub, "seed"),
                noise: value(sub, "noise"),
                set: texts(sub, "set"),
                output: sub.get_one::<PathBuf>("output").cloned(),
            }),
            "generate" => Cmd::Generate(GenerateArgs {
                robot: path(sub, "robot"),
                output: sub.get_one::<PathBuf>("output").cloned(),
                // One of the possible values, which are the library's spellings.
                scalar: text(sub, "scalar").parse().expect("a possible value"),
                libm: sub.get_flag("libm"),
                module: sub.get_one::<String>("module").cloned(),
                runtime: sub.get_flag("runtime"),
                fma: if sub.get_flag("fma") {
                    Some(true)
                } else if sub.get_flag("no-fma") {
                    Some(false)
                } else {
                    None
                },
                lang: text(sub, "lang").parse().expect("a possible value"),
            }),
            _ => Cmd::Simulate(SimulateArgs {
                robot: path(sub, "robot"),
                q0: floats(sub, "q0"),
                qd0: floats(sub, "qd0"),
                duration: value(sub, "duration"),
                dt: value(sub, "dt"),
                integrator: match text(sub, "integrator").as_str() {
                    "euler" => Integrator::SemiImplicitEuler,
                    _ => Integrator::Rk4,
                },
                controller: match text(sub, "controller").as_str() {
                    "gravity-comp" => ControllerKind::GravityComp,
                    "computed-torque" => ControllerKind::ComputedTorque,
                    _ => ControllerKind::Passive,
                },
                ref_amplitude: value(sub, "ref_amplitude"),
                ref_freq: value(sub, "ref_freq"),
                omega_n: value(sub, "omega_n"),
                no_friction: sub.get_flag("no_friction"),
                csv: path(sub, "csv"),
                plot: sub.get_one::<PathBuf>("plot").cloned(),
                set: texts(sub, "set"),
                max_steps: value(sub, "max_steps"),
            }),
        };
        Cli {
            cmd,
            tip: m.get_one::<String>("tip").cloned(),
            root: m.get_one::<String>("root").cloned(),
            lock: texts(&m, "lock"),
            gravity: m.get_one::<String>("gravity").cloned(),
            floating: m.get_flag("floating"),
            frames: texts(&m, "frames"),
            contacts: texts(&m, "contacts"),
        }
    }
}

/// Prints clap's error (or help, or version) and exits with its status, as clap does; an
/// error that echoes a long value is printed short ([`bounded`]: its quoted values cut).
fn exit(e: clap::Error) -> ! {
    use clap::error::ErrorKind;
    let text = e.render().to_string();
    let short = bounded(&text, true);
    if short == text
        || matches!(
            e.kind(),
            ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
        )
    {
        e.exit()
    }
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(short.as_bytes());
    let _ = err.flush();
    std::process::exit(e.exit_code())
}

/// A required path.
fn path(m: &ArgMatches, id: &str) -> PathBuf {
    value(m, id)
}

/// A required value or one with a default.
fn value<T: Clone + Send + Sync + 'static>(m: &ArgMatches, id: &str) -> T {
    m.get_one::<T>(id).cloned().expect("required or defaulted")
}

/// A value of a list of possible values (with a default).
fn text(m: &ArgMatches, id: &str) -> String {
    value(m, id)
}

/// A repeatable text argument (empty if absent).
fn texts(m: &ArgMatches, id: &str) -> Vec<String> {
    m.get_many::<String>(id)
        .map(|v| v.cloned().collect())
        .unwrap_or_default()
}

/// Comma-separated numbers, `None` if absent.
fn floats(m: &ArgMatches, id: &str) -> Option<Vec<f64>> {
    m.get_many::<f64>(id).map(|v| v.copied().collect())
}

/// The whole command line.
fn command() -> Command {
    Command::new("dyngen")
        .version(env!("CARGO_PKG_VERSION"))
        .about("Exact symbolic dynamics of serial manipulators")
        .subcommand_required(true)
        .arg_required_else_help(true)
        // The commands first, then the global flags: clap numbers both in one sequence, which
        // sets where the global flags appear among each command's own in its help.
        .subcommands([
            print(),
            eval(),
            identify(),
            excite(),
            generate(),
            simulate(),
        ])
        .arg(
            long(
                "tip",
                "URDF only: end the chain at this link (without it, a URDF whose joints branch is \
                 modelled whole)",
            )
            .value_name("LINK")
            .global(true),
        )
        .arg(
            flag(
                "floating",
                "URDF only: the root link moves freely (a free-flyer, Pinocchio's conventions: \
                 q = [x, y, z, qx, qy, qz, qw, joints], v and tau with the base's 6 first, in \
                 the base frame); print, eval, generate and simulate (passive)",
            )
            .global(true),
        )
        .arg(
            long(
                "frames",
                "URDF only: frames (link names, comma-separated) whose placement, Jacobian and \
                 drift eval prints and generate emits",
            )
            .value_name("LINK,…")
            .value_delimiter(',')
            .action(ArgAction::Append)
            .global(true),
        )
        .arg(
            long(
                "contacts",
                "URDF only: point contacts at these links' origins (also frames): eval prints \
                 and generate emits contact_dynamics (the acceleration and contact forces)",
            )
            .value_name("LINK,…")
            .value_delimiter(',')
            .action(ArgAction::Append)
            .global(true),
        )
        .arg(
            long(
                "root",
                "URDF only: start the chain at this link, held fixed as the base (default: the \
                 root link)",
            )
            .value_name("LINK")
            .global(true),
        )
        .arg(
            long(
                "lock",
                "URDF only: lock a joint at a position (rad or m; repeatable). Every moving \
                 joint off the chain is locked, at 0 unless given here; a chain joint named \
                 here leaves the chain",
            )
            .value_name("JOINT=VALUE")
            .action(ArgAction::Append)
            .global(true),
        )
        .arg(
            long(
                "gravity",
                "Gravity g0 in the world frame, replacing the description's (URDF default \
                 0,0,-9.81)",
            )
            .value_name("GX,GY,GZ")
            .allow_hyphen_values(true)
            .global(true),
        )
}

/// `--NAME VALUE` (the id with `_` as `-`; the value named as the id in capitals).
fn long(id: &'static str, help: &'static str) -> Arg {
    Arg::new(id)
        .long(id.replace('_', "-"))
        .value_name(id.to_uppercase())
        .help(help)
        .action(ArgAction::Set)
}

/// A `--NAME` switch.
fn flag(id: &'static str, help: &'static str) -> Arg {
    Arg::new(id)
        .long(id.replace('_', "-"))
        .help(help)
        .action(ArgAction::SetTrue)
}

/// `--NAME X,Y,…` (repeatable, the lists joined), numbers that may be negative.
fn numbers(id: &'static str, help: &'static str) -> Arg {
    long(id, help)
        .value_parser(value_parser!(f64))
        .value_delimiter(',')
        .allow_hyphen_values(true)
        .action(ArgAction::Append)
}

/// `--set NAME=VALUE` (repeatable).
fn set() -> Arg {
    long(
        "set",
        "Give a free symbol a value or override one: name=value (repeatable)",
    )
    .value_name("NAME=VALUE")
    .action(ArgAction::Append)
}

/// The positional robot description.
fn robot(help: &'static str) -> Arg {
    Arg::new("robot")
        .value_name("ROBOT")
        .help(help)
        .required(true)
        .value_parser(value_parser!(PathBuf))
}

/// `-o, --output FILE`.
fn output(file: &'static str) -> Arg {
    long("output", "Output file (stdout if absent)")
        .short('o')
        .value_name(file)
        .value_parser(value_parser!(PathBuf))
}

/// A value of `values` with a default.
fn choice(
    id: &'static str,
    help: &'static str,
    values: &[&'static str],
    default: &'static str,
) -> Arg {
    long(id, help)
        .value_parser(PossibleValuesParser::new(values.iter().copied()))
        .default_value(default)
}

const ROBOT: &str = "Robot description (YAML or URDF)";

fn print() -> Command {
    Command::new("print")
        .about(
            "Print the symbolic model: B, Christoffel symbols, C, g, friction, equations of \
             motion",
        )
        .arg(robot(ROBOT))
        .arg(choice(
            "format",
            "Output format",
            &["text", "latex"],
            "text",
        ))
        .arg(
            long(
                "only",
                "Comma-separated parts to print (B, c, C, g, friction, tau, energy, J, contact, \
                 Y, pi, base)",
            )
            .value_delimiter(',')
            .action(ArgAction::Append),
        )
        .arg(flag(
            "symbolic",
            "Keep every parameter symbolic, even those with a value in the file",
        ))
        .arg(flag(
            "expand",
            "Expand the closed forms even for a chain that is printed as its computation (7 \
             joints or more with numeric data, or numeric angles that are not multiples of \
             pi/2): long, and slow",
        ))
}

fn eval() -> Command {
    Command::new("eval")
        .about(
            "Evaluate the model numerically and print JSON with B, C, g, tau, J, pose, Y, pi, \
             Yb and pib",
        )
        .arg(robot(ROBOT))
        .arg(numbers("q", "Joint positions, comma-separated"))
        .arg(numbers("qd", "Joint velocities (default zero)"))
        .arg(numbers("qdd", "Joint accelerations (default zero)"))
        .arg(numbers(
            "tau",
            "Generalized forces for the forward dynamics qdd (a floating base's wrench first)",
        ))
        .arg(
            long(
                "states",
                "A JSON file with an array of {\"q\": [...], \"qd\": [...], \"qdd\": [...]}",
            )
            .value_parser(value_parser!(PathBuf))
            .conflicts_with_all(["q", "qd", "qdd", "tau"]),
        )
        .arg(flag(
            "friction",
            "Include friction F_v q̇ + F_s sgn(q̇) in tau",
        ))
        .arg(
            flag(
                "derivatives",
                "Also dtau_dq, dtau_dqd (at --q, --qd, --qdd) and dqdd_dq, dqdd_dqd (at --q, \
                 --qd, --tau), q-derivatives in the tangent space",
            )
            .conflicts_with("states"),
        )
        .arg(set())
}

fn identify() -> Command {
    Command::new("identify")
        .about(
            "Identify the base dynamic parameters from samples by least squares (SVD) and \
             print JSON with names, pib, std_err, cond, residual and warnings; warnings also \
             go to stderr",
        )
        .arg(robot(ROBOT))
        .arg(
            long(
                "data",
                "Samples: CSV with the header q1..qn,qd1..qdn,qdd1..qddn,tau1..taun; with \
                 --floating x,y,z,qx,qy,qz,qw,q1..qn,vx..wz,qd1..qdn,vxd..wzd,qdd1..qddn,\
                 fx,fy,fz,mx,my,mz,tau1..taun (base velocities and wrench in the base frame)",
            )
            .value_name("SAMPLES.csv")
            .value_parser(value_parser!(PathBuf))
            .required(true),
        )
        .arg(set())
}

fn excite() -> Command {
    let number = |id, help, default| {
        long(id, help)
            .value_parser(value_parser!(f64))
            .default_value(default)
    };
    Command::new("excite")
        .about(
            "Write samples of an exciting trajectory (a finite Fourier series per joint) with \
             torques from the exact model (friction included) as CSV for `dyngen identify`",
        )
        .arg(robot(
            "Robot description (YAML or URDF); every dynamic parameter needs a value",
        ))
        .arg(number("duration", "Duration in seconds", "20"))
        .arg(number("rate", "Sampling rate in Hz", "100"))
        .arg(
            long("harmonics", "Number of harmonics")
                .value_parser(value_parser!(usize))
                .default_value("5"),
        )
        .arg(number("freq", "Fundamental frequency in Hz", "0.1"))
        .arg(number(
            "amplitude",
            "Bound on |q_i − q0_i| (rad; m for prismatic joints)",
            "0.8",
        ))
        .arg(
            long(
                "seed",
                "Seed of the random Fourier coefficients and of the noise",
            )
            .value_parser(value_parser!(u64))
            .default_value("1"),
        )
        .arg(number(
            "noise",
            "Torque noise as a relative standard deviation (0.01 = 1 % of each joint's τ RMS)",
            "0",
        ))
        .arg(set())
        .arg(output("SAMPLES.csv"))
}

fn generate() -> Command {
    Command::new("generate")
        .about(
            "Generate a self-contained, allocation-free Rust module with the robot's dynamics \
             (or C99 files with `--lang c`)",
        )
        .arg(robot(ROBOT))
        .arg(
            long(
                "output",
                "Output file (stdout if absent); with `--lang c` or `cpp`, the directory that \
                 receives NAME.h and NAME.c (and NAME.hpp)",
            )
            .short('o')
            .value_name("FILE.rs|DIR")
            .value_parser(value_parser!(PathBuf)),
        )
        .arg(
            long("lang", "Language of the generated code")
                .value_parser([
                    PossibleValue::new("rust"),
                    PossibleValue::new("c").help("C99: NAME.h and NAME.c (needs -o DIR)"),
                    PossibleValue::new("cpp")
                        .help("The C files and a C++ convenience header NAME.hpp (needs -o DIR)"),
                ])
                .default_value("rust"),
        )
        .arg(
            long("scalar", "Scalar type of the generated code")
                .value_parser([
                    PossibleValue::new("f64"),
                    PossibleValue::new("f32"),
                    PossibleValue::new("generic").help(
                        "Every function generic over `T: dyngen_rt::Real` (the crate depends \
                         on dyngen-rt)",
                    ),
                ])
                .default_value("f64"),
        )
        .arg(flag(
            "libm",
            "Compute sin/cos with `::libm` instead of std (for no_std targets)",
        ))
        .arg(long("module", "Module name (default: the robot's name)"))
        .arg(flag(
            "runtime",
            "Also implement `dyngen_rt::Model<N>` (with --floating `dyngen_rt::FloatingBase<NQ, \
             NV>`; f64 or generic; the crate then depends on dyngen-rt)",
        ))
        .arg(
            flag(
                "fma",
                "Fuse each product that feeds one sum into a multiply-add (`mul_add`) on every \
                 target, also where the hardware has no FMA (slow there). By default the \
                 generated Rust fuses them where the compiled target has FMA (e.g. `-C \
                 target-cpu=native`) and not elsewhere; needs std math",
            )
            .conflicts_with("libm"),
        )
        .arg(
            flag(
                "no-fma",
                "Never fuse products and sums (the same bits on every target)",
            )
            .conflicts_with("fma"),
        )
}

fn simulate() -> Command {
    // Every number of `simulate` may be negative (a check after parsing says what is wrong).
    let number = |id, help, default| {
        long(id, help)
            .value_parser(value_parser!(f64))
            .default_value(default)
            .allow_hyphen_values(true)
    };
    Command::new("simulate")
        .about(
            "Simulate the direct dynamics (RK4 or semi-implicit Euler) under a controller and \
             write the trajectory as CSV (t,q1..qn,qd1..qdn,tau1..taun,T,U,E; one row per \
             step, t = 0 included; with --floating t,x,y,z,qx,qy,qz,qw,q1..qn,vx..wz,qd1..qdn,\
             T,U,E, passive) and optionally an SVG plot of q and the energies",
        )
        .arg(robot(
            "Robot description (YAML or URDF); every parameter needs a value (`--set`)",
        ))
        .arg(numbers(
            "q0",
            "Initial joint positions, comma-separated (default zero; with --floating nq values, \
             the base at the origin and level by default)",
        ))
        .arg(numbers("qd0", "Initial joint velocities (default zero)"))
        .arg(number(
            "duration",
            "Simulated time in seconds; the run ends at t = duration, never past it",
            "1",
        ))
        .arg(number(
            "dt",
            "Time step in seconds: floor(duration/dt) steps of dt, then one shorter step to end \
             at the duration when dt does not divide it",
            "0.001",
        ))
        .arg(choice(
            "integrator",
            "Integration scheme",
            &["rk4", "euler"],
            "rk4",
        ))
        .arg(choice(
            "controller",
            "Controller: passive (tau = 0), gravity-comp (tau = g(q)) or computed-torque \
             (tracks q0 + A (1 - cos 2 pi f t) on every joint)",
            &["passive", "gravity-comp", "computed-torque"],
            "passive",
        ))
        .arg(number(
            "ref_amplitude",
            "Amplitude A of the computed-torque reference (rad or m)",
            "0.2",
        ))
        .arg(number(
            "ref_freq",
            "Frequency f of the computed-torque reference (Hz)",
            "0.5",
        ))
        .arg(number(
            "omega_n",
            "Natural frequency of the computed-torque error dynamics (rad/s): Kp = w^2, Kd = 2w",
            "20",
        ))
        .arg(flag("no_friction", "Leave out the description's friction"))
        .arg(
            long("csv", "CSV output file")
                .value_name("OUT.csv")
                .value_parser(value_parser!(PathBuf))
                .required(true),
        )
        .arg(
            long("plot", "SVG plot of q and T, U, E against t")
                .value_name("OUT.svg")
                .value_parser(value_parser!(PathBuf)),
        )
        .arg(set())
        .arg(
            long(
                "max_steps",
                "Most steps (CSV rows) a run may take; checked before the simulation starts",
            )
            .value_name("N")
            .value_parser(value_parser!(u64))
            .default_value(dyngen_cli::simulate::MAX_STEPS.to_string()),
        )
}
