//! Hostile input on the command line, second round (issue 28): nothing non-finite written
//! with status 0, messages that say what went wrong in terms of the options, short messages
//! whatever the input, outputs through symbolic links, runs that end at `--duration`, and
//! JSON state files located in lines and characters.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::dyngen;

/// The longest message any of these runs may print on stderr, in bytes.
const MESSAGE_BYTES: usize = 600;

/// A fresh, empty scratch directory of its own for `test`.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The planar arm's parameters as `--set` arguments.
const PLANAR2: [&str; 18] = [
    "--set", "a1=1", "--set", "a2=1", "--set", "l1=0.5", "--set", "l2=0.5", "--set", "m1=1",
    "--set", "m2=1", "--set", "I1=0.1", "--set", "I2=0.1", "--set", "g=9.81",
];

/// The Cartesian arm's parameters (two prismatic joints: T = m q̇²/2 overflows on its own).
const CARTESIAN2: [&str; 6] = ["--set", "m1=1", "--set", "m2=1", "--set", "g=9.81"];

/// `dyngen` with `args` then `sets`.
fn run(args: &[&str], sets: &[&str]) -> Output {
    let mut all = args.to_vec();
    all.extend_from_slice(sets);
    dyngen(&all)
}

/// Asserts a clean failure (status 1, no panic, nothing on stdout, a message of at most
/// [`MESSAGE_BYTES`] without a long digit run) and returns the message.
#[track_caller]
fn fails(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(1),
        "status {:?}:\n{err}",
        out.status
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    short(&err);
    err
}

/// Asserts success and returns stdout and stderr.
#[track_caller]
fn succeeds(out: &Output) -> (String, String) {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{:?}:\n{err}", out.status);
    (String::from_utf8_lossy(&out.stdout).into_owned(), err)
}

/// Asserts that a message is at most [`MESSAGE_BYTES`] long and prints no number of more
/// than 24 digits.
#[track_caller]
fn short(text: &str) {
    assert!(
        text.len() <= MESSAGE_BYTES,
        "{} bytes:\n{}",
        text.len(),
        &text[..text.len().min(2000)]
    );
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run <= 24, "a long number in:\n{text}");
    }
}

#[track_caller]
fn has(text: &str, pieces: &[&str]) {
    for p in pieces {
        assert!(text.contains(p), "`{p}` missing in:\n{text}");
    }
}

#[track_caller]
fn lacks(text: &str, pieces: &[&str]) {
    for p in pieces {
        assert!(!text.contains(p), "`{p}` in:\n{text}");
    }
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every cell of a CSV (after its header) as a number; each must be finite.
#[track_caller]
fn finite_cells(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| {
                    let v: f64 = x.parse().expect("a number");
                    assert!(v.is_finite(), "non-finite `{x}` in row `{l}`");
                    v
                })
                .collect()
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// 4. Nothing non-finite written with status 0
// ---------------------------------------------------------------------------------------------

/// `excite --noise 1e308` overflowed the torques after the overflow check and wrote `inf`:
/// now the check runs after the noise, and the error names the column, the sample, its time
/// and the option; the existing output is left as it was, with no temporary file beside it.
#[test]
fn excite_noise_that_overflows_is_an_error() {
    let dir = scratch("excite_noise");
    let csv = dir.join("samples.csv");
    std::fs::write(&csv, "keep\n").unwrap();
    let args = [
        "excite",
        "robots/planar2.yaml",
        "--duration",
        "0.05",
        "--noise",
        "1e308",
        "-o",
        s(&csv),
    ];
    let err = fails(&run(&args, &PLANAR2));
    has(
        &err,
        &[
            "`tau1` is",
            "at sample 1 (t = 0 s)",
            "once the noise is added",
            "`--noise` 1e308",
        ],
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "keep\n");
    assert_eq!(names(&dir), ["samples.csv"]);
    // A large noise that fits is written, every value finite.
    let mut ok = args;
    ok[5] = "1e290";
    succeeds(&run(&ok, &PLANAR2));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(finite_cells(&text).len(), 5);
}

/// `simulate --qd0 1e300,…` wrote `inf` kinetic and total energy in every row; now the first
/// such value stops the run, naming the column and the time, and nothing is written.
#[test]
fn simulate_energy_that_overflows_is_an_error() {
    let dir = scratch("simulate_energy");
    let csv = dir.join("out.csv");
    let svg = dir.join("out.svg");
    std::fs::write(&csv, "keep\n").unwrap();
    let err = fails(&run(
        &[
            "simulate",
            "robots/cartesian2.yaml",
            "--qd0",
            "1e300,0",
            "--duration",
            "0.003",
            "--csv",
            s(&csv),
            "--plot",
            s(&svg),
        ],
        &CARTESIAN2,
    ));
    has(
        &err,
        &["`T` (the kinetic energy) is inf", "at t = 0 s", "`--qd0`"],
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "keep\n");
    assert_eq!(names(&dir), ["out.csv"]);
    // Finite but large: written, every cell finite.
    succeeds(&run(
        &[
            "simulate",
            "robots/cartesian2.yaml",
            "--qd0",
            "1e150,0",
            "--duration",
            "0.003",
            "--csv",
            s(&csv),
        ],
        &CARTESIAN2,
    ));
    assert_eq!(
        finite_cells(&std::fs::read_to_string(&csv).unwrap()).len(),
        4
    );
}

/// A plot whose values span more than f64's range has no scale (plotters' ticks never
/// ended: the run hung); it is an error naming the panel, and no file is written.
#[test]
fn a_plot_beyond_the_range_of_f64_is_an_error() {
    let dir = scratch("plot_range");
    let csv = dir.join("out.csv");
    let svg = dir.join("out.svg");
    let err = fails(&run(
        &[
            "simulate",
            "robots/planar2.yaml",
            "--q0",
            "1e308,-1e308",
            "--duration",
            "0.002",
            "--csv",
            s(&csv),
            "--plot",
            s(&svg),
        ],
        &PLANAR2,
    ));
    has(
        &err,
        &[
            "out.svg: cannot plot `joint positions`",
            "-1e308 to 1e308",
            "`--plot`",
        ],
    );
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
}

// ---------------------------------------------------------------------------------------------
// 5. Messages say what went wrong
// ---------------------------------------------------------------------------------------------

/// `excite --freq 1e154` said that symbol `qdd1` has no value (at 1e307, `c2`): an internal
/// overflow leaked out as advice about a joint variable. The options whose size overflows
/// the trajectory are checked before any work and named.
#[test]
fn excite_options_that_overflow_the_trajectory_are_named() {
    let dir = scratch("excite_options");
    let csv = dir.join("samples.csv");
    let excite = |extra: &[&str]| {
        let mut args = vec!["excite", "robots/planar2.yaml", "-o", s(&csv)];
        if !extra.contains(&"--duration") {
            args.extend(["--duration", "0.05"]);
        }
        args.extend_from_slice(extra);
        run(&args, &PLANAR2)
    };
    for (extra, want) in [
        (
            &["--freq", "1e154"][..],
            &["`--freq` 1e154 Hz", "accelerations", "lower `--freq`"][..],
        ),
        (
            &["--freq", "1e307"],
            &["`--freq` 1e307 Hz", "lower `--freq`"],
        ),
        (
            &["--harmonics", "1000", "--freq", "1e152"],
            &["`--harmonics` 1000", "`--freq` 1e152 Hz"],
        ),
        (
            &["--amplitude", "1e300", "--freq", "1e10"],
            &["`--amplitude` 1e300"],
        ),
        // Within f64 for the trajectory, but not for the model's torques.
        (
            &["--amplitude", "1e300"],
            &[
                "`tau1` is",
                "at sample 1 (t = 0 s)",
                "lower `--freq`, `--amplitude` or `--harmonics`",
            ],
        ),
        (
            &["--rate", "1e-300"],
            &["`--rate` 1e-300 Hz gives no samples"],
        ),
        (
            &["--duration", "1e300"],
            &["`--duration` 1e300 s", "1e302 samples"],
        ),
    ] {
        let err = fails(&excite(extra));
        has(&err, want);
        lacks(&err, &["has no value", "--set qdd", "--set c"]);
        assert!(!csv.exists(), "{extra:?} wrote {}", csv.display());
    }
}

/// `simulate --gravity 1e308,0,0` spoke of "code generation of `gravity`"; it now names the
/// option (YAML and URDF alike).
#[test]
fn gravity_that_overflows_names_the_option() {
    let dir = scratch("gravity");
    let csv = dir.join("out.csv");
    for robot in ["robots/puma560.yaml", "robots/puma560.urdf"] {
        let err = fails(&dyngen(&[
            "simulate",
            robot,
            "--gravity",
            "1e308,0,0",
            "--duration",
            "0.01",
            "--csv",
            s(&csv),
        ]));
        has(
            &err,
            &[
                "`--gravity 1e308,0,0` is too large",
                "e.g. `--gravity 0,0,-9.81`",
            ],
        );
        lacks(&err, &["code generation of"]);
    }
    let err = fails(&dyngen(&[
        "generate",
        "robots/puma560.yaml",
        "--gravity",
        "1e308,0,0",
    ]));
    has(&err, &["`--gravity 1e308,0,0` is too large"]);
    assert!(!csv.exists());
}

/// `simulate --help` said YAML only; URDF works.
#[test]
fn simulate_takes_urdf_and_says_so() {
    let (help, _) = succeeds(&dyngen(&["simulate", "--help"]));
    has(&help, &["Robot description (YAML or URDF)"]);
    let dir = scratch("urdf");
    let csv = dir.join("out.csv");
    succeeds(&dyngen(&[
        "simulate",
        "robots/puma560.urdf",
        "--duration",
        "0.002",
        "--csv",
        s(&csv),
    ]));
    assert_eq!(
        finite_cells(&std::fs::read_to_string(&csv).unwrap()).len(),
        3
    );
}

// ---------------------------------------------------------------------------------------------
// 6. Short messages
// ---------------------------------------------------------------------------------------------

/// `--duration 1e300`, `--rate 1e-300` and `--dt 1e300` printed 300-digit numbers; every
/// number is now in short form, on stderr and in `simulate`'s summary on stdout.
#[test]
fn numbers_in_messages_are_short() {
    let dir = scratch("short_numbers");
    let csv = dir.join("out.csv");
    let sim = |extra: &[&str]| {
        let mut args = vec!["simulate", "robots/planar2.yaml", "--csv", s(&csv)];
        args.extend_from_slice(extra);
        run(&args, &PLANAR2)
    };
    has(
        &fails(&sim(&["--duration", "1e300"])),
        &["--duration 1e300 s", "1e303 steps"],
    );
    has(&fails(&sim(&["--dt", "-1e300"])), &["dt = -1e300"]);
    has(&fails(&sim(&["--duration", "-1e300"])), &["(got -1e300)"]);
    let (summary, _) = succeeds(&sim(&["--dt", "1e300"]));
    short(&summary);
    has(&summary, &["dt = 1e300", "relative = 0.000e0"]);
    lacks(&summary, &["NaN"]);
    let excite = |extra: &[&str]| {
        let mut args = vec!["excite", "robots/planar2.yaml"];
        args.extend_from_slice(extra);
        run(&args, &PLANAR2)
    };
    has(&fails(&excite(&["--rate", "1e-300"])), &["1e-300 Hz"]);
    has(&fails(&excite(&["--duration", "1e300"])), &["1e300 s"]);
    // A number of 400 digits is read as inf, and said so.
    let long = "1".repeat(400);
    has(&fails(&sim(&["--dt", &long])), &["dt = inf"]);
}

/// Echoed values are cut to a few dozen characters with `…`, whoever writes the message:
/// this command line, the library, or clap.
#[test]
fn echoed_values_are_cut() {
    let dir = scratch("short_echo");
    let csv = dir.join("out.csv");
    let x = "x".repeat(100_000);
    let set = format!("{x}=1");
    let lock = format!("{x}=0");
    for args in [
        vec![
            "eval",
            "robots/planar2.yaml",
            "--q",
            "1,2",
            "--set",
            x.as_str(),
        ],
        vec![
            "eval",
            "robots/planar2.yaml",
            "--q",
            "1,2",
            "--set",
            set.as_str(),
        ],
        vec!["print", "robots/planar2.yaml", "--gravity", x.as_str()],
        vec!["print", "robots/puma560.urdf", "--lock", lock.as_str()],
        vec![
            "simulate",
            "robots/planar2.yaml",
            "--csv",
            s(&csv),
            "--dt",
            x.as_str(),
        ],
        vec![
            "simulate",
            "robots/planar2.yaml",
            "--csv",
            s(&csv),
            "--integrator",
            x.as_str(),
        ],
        vec![x.as_str()],
    ] {
        let out = dyngen(&args);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(
            matches!(out.status.code(), Some(1 | 2)),
            "{:?}: {err}",
            out.status
        );
        short(&err);
        has(&err, &["xxxxxxxxxx…"]);
    }
    // A JSON state file quoting a long string.
    let states = dir.join("states.json");
    std::fs::write(&states, format!("[{{\"q\": \"{x}\"}}]")).unwrap();
    let err = fails(&run(
        &["eval", "robots/planar2.yaml", "--states", s(&states)],
        &PLANAR2,
    ));
    has(
        &err,
        &[
            "invalid type: string \"xxxxxxxxxx",
            "xxxxxxxxxx…\", expected a sequence",
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// 9. Links and aliases
// ---------------------------------------------------------------------------------------------

/// A dangling symbolic link to another output passed the same-file check (both were
/// written, and the link replaced by the SVG); a write onto a dangling link replaced the link
/// instead of writing its target. Links are now resolved (dangling ones and chains of them)
/// before the check, and a write goes through the link, as the shell's `>` does.
#[cfg(unix)]
#[test]
fn outputs_through_links_write_their_targets() {
    use std::os::unix::fs::symlink;
    let dir = scratch("links");
    let a = dir.join("a.csv");
    let al = dir.join("al.csv");
    symlink("a.csv", &al).unwrap();
    let err = fails(&run(
        &[
            "simulate",
            "robots/planar2.yaml",
            "--duration",
            "0.002",
            "--csv",
            s(&a),
            "--plot",
            s(&al),
        ],
        &PLANAR2,
    ));
    has(&err, &["`--csv` and `--plot` name the same file"]);
    assert!(!a.exists());
    assert!(std::fs::symlink_metadata(&al)
        .unwrap()
        .file_type()
        .is_symlink());
    // Through a chain of links, one of them dangling, to the input: refused.
    let robot = dir.join("robot.yaml");
    std::fs::copy(crate::common::root().join("robots/planar2.yaml"), &robot).unwrap();
    symlink("robot.yaml", dir.join("l1")).unwrap();
    symlink("l1", dir.join("l2")).unwrap();
    let err = fails(&dyngen(&["generate", s(&robot), "-o", s(&dir.join("l2"))]));
    has(&err, &["is the input file"]);
    // `-o` onto a dangling link (to another directory) writes the link's target.
    std::fs::create_dir(dir.join("sub")).unwrap();
    let out = dir.join("out.rs");
    symlink("sub/target.rs", &out).unwrap();
    succeeds(&dyngen(&["generate", "robots/planar2.yaml", "-o", s(&out)]));
    assert!(std::fs::symlink_metadata(&out)
        .unwrap()
        .file_type()
        .is_symlink());
    let code = std::fs::read_to_string(dir.join("sub/target.rs")).unwrap();
    assert!(code.contains("pub mod planar2"), "{}", &code[..200]);
    assert_eq!(names(&dir.join("sub")), ["target.rs"]);
    // Again through a chain of two links, now that the target exists: replaced in place.
    symlink("out.rs", dir.join("out2.rs")).unwrap();
    succeeds(&dyngen(&[
        "generate",
        "robots/planar2.yaml",
        "--module",
        "again",
        "-o",
        s(&dir.join("out2.rs")),
    ]));
    let code = std::fs::read_to_string(dir.join("sub/target.rs")).unwrap();
    assert!(code.contains("pub mod again"));
    // A loop of links is an error, not a hang, and writes nothing.
    symlink("loop2", dir.join("loop1")).unwrap();
    symlink("loop1", dir.join("loop2")).unwrap();
    let err = fails(&dyngen(&[
        "generate",
        "robots/planar2.yaml",
        "-o",
        s(&dir.join("loop1")),
    ]));
    has(&err, &["loop1: cannot write file", "symbolic links"]);
    assert!(names(&dir).iter().all(|n| !n.ends_with(".tmp")));
}

// ---------------------------------------------------------------------------------------------
// 10. Time limits are kept
// ---------------------------------------------------------------------------------------------

/// `simulate --dt 2 --duration 1` wrote rows up to t = 2 (the step count was rounded to
/// nearest). Now whole steps of dt are taken while they fit, then one shorter step ends the
/// run at the duration; no row is past it, and the help says so.
#[test]
fn no_run_goes_past_its_duration() {
    let dir = scratch("duration");
    let csv = dir.join("out.csv");
    for (dt, duration, times) in [
        ("2", "1", &[0.0, 1.0][..]),
        ("0.3", "1", &[0.0, 0.3, 0.6, 0.9, 1.0]),
        ("0.1", "0.3", &[0.0, 0.1, 0.2, 0.3]),
        ("0.25", "1", &[0.0, 0.25, 0.5, 0.75, 1.0]),
        ("1", "0", &[0.0]),
    ] {
        let (summary, _) = succeeds(&run(
            &[
                "simulate",
                "robots/planar2.yaml",
                "--dt",
                dt,
                "--duration",
                duration,
                "--csv",
                s(&csv),
            ],
            &PLANAR2,
        ));
        let rows = finite_cells(&std::fs::read_to_string(&csv).unwrap());
        let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let end: f64 = duration.parse().unwrap();
        assert!(
            t.iter().all(|&x| x <= end),
            "dt {dt}, duration {duration}: {t:?}"
        );
        assert_eq!(t.len(), times.len(), "{t:?}");
        for (a, b) in t.iter().zip(times) {
            assert!((a - b).abs() < 1e-12, "dt {dt}, duration {duration}: {t:?}");
        }
        has(&summary, &[&format!("t = 0 to {duration} s")]);
    }
    let (help, _) = succeeds(&dyngen(&["simulate", "--help"]));
    has(
        &help,
        &[
            "floor(duration/dt) steps of dt, then one shorter step",
            "never past it",
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// 11. JSON state files
// ---------------------------------------------------------------------------------------------

/// `eval --states`: errors at the right line:column (in characters; serde_json's column is
/// in bytes, and 0 before a line's first byte, and it repeated the position in its message),
/// a UTF-8 byte-order mark accepted as in YAML, and hints that speak of JSON.
#[test]
fn json_state_files_are_located_in_characters() {
    let dir = scratch("states");
    let eval = |name: &str, text: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let label = path.to_str().unwrap().to_string();
        (
            label,
            run(
                &["eval", "robots/planar2.yaml", "--states", s(&path)],
                &PLANAR2,
            ),
        )
    };
    for (name, text, at, what) in [
        ("empty.json", &b""[..], "1:1", "EOF while parsing a value"),
        ("open.json", b"[\n", "2:1", "EOF while parsing a list"),
        (
            "map.json",
            b"{\"q\": [1, 2]}",
            "1:1",
            "invalid type: map, expected a sequence",
        ),
        (
            "wide.json",
            "[{\"q\u{e9}\": 1}]".as_bytes(),
            "1:6",
            "unknown field `q\u{e9}`",
        ),
        (
            "bom_wide.json",
            "\u{feff}[{\"q\": [1, 2]},\n {\"\u{e9}\u{e9}\": [1, 2]}]".as_bytes(),
            "2:6",
            "unknown field `\u{e9}\u{e9}`",
        ),
    ] {
        let (label, out) = eval(name, text);
        let err = fails(&out);
        has(
            &err,
            &[
                &format!("{label}:{at}: {what}"),
                "help: expected a JSON array",
            ],
        );
        lacks(&err, &[" at line ", " column "]);
    }
    // A byte-order mark is skipped.
    let (_, out) = eval("bom.json", "\u{feff}[{\"q\": [0.1, 0.2]}]".as_bytes());
    let (json, _) = succeeds(&out);
    assert!(json.contains("\"tau\""), "{json}");
    // A state of the wrong length: JSON's words, not the comma-separated `--q`'s.
    let (label, out) = eval(
        "short.json",
        b"[{\"q\": [0.1, 0.2]}, {\"q\": [1, 2], \"qd\": [1]}]",
    );
    let err = fails(&out);
    has(
        &err,
        &[
            &format!("{label}: state 2: `qd` has 1 values but the robot has 2 joints"),
            "as a JSON array of 2 numbers",
        ],
    );
    lacks(&err, &["comma-separated"]);
}

// ---------------------------------------------------------------------------------------------
// 7, 8. YAML tags refused; nothing in a URDF silently ignored
// ---------------------------------------------------------------------------------------------

/// A two-joint URDF arm, one element a line: line 14 is j1's `<axis>`, line 20 j2's `<limit>`.
const TWO_JOINTS: &str = r#"<robot name="two">
  <link name="base"/>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="l2">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.3"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <axis xyz="0 0 1" foo="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.4 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
"#;

/// What the CLI says of the new findings: the warnings (an unknown attribute, a lock outside
/// the joint's limits) on stderr with status 0, the errors (a second `<axis>`, a `!!binary`
/// tag) with status 1, each at its file:line:col.
#[test]
fn urdf_warnings_print_with_status_0_and_refusals_fail() {
    let dir = scratch("urdf_findings");
    let urdf = dir.join("two.urdf");
    std::fs::write(&urdf, TWO_JOINTS).expect("write");
    let path = s(&urdf);
    let (_, err) = succeeds(&run(&["print", path, "--lock", "j2=5"], &[]));
    has(
        &err,
        &[
            &format!(
                "warning: {path}:14:23: unknown attribute `foo` of the <axis> of joint `j1` is \
                 ignored (URDF's <axis> takes `xyz`)"
            ),
            &format!(
                "warning: `--lock j2=5` holds joint `j2` at 5, outside the limits [-1, 1] of its \
                 <limit> ({path}:20); it is held there all the same"
            ),
        ],
    );
    let twice = TWO_JOINTS.replacen(
        "    <axis xyz=\"0 1 0\"/>",
        "    <axis xyz=\"0 1 0\"/>\n    <axis xyz=\"1 0 0\"/>",
        1,
    );
    std::fs::write(&urdf, twice).expect("write");
    let err = fails(&run(&["print", path], &[]));
    has(
        &err,
        &[&format!(
            "{path}:22:5: joint `j2` has a second <axis>; the first is at line 21"
        )],
    );
    let yaml = dir.join("tagged.yaml");
    let text = std::fs::read_to_string(crate::common::root().join("robots/planar2.yaml"))
        .expect("planar2")
        .replacen("gravity: [", "gravity: [!!binary MSsx, ", 1);
    let line = text
        .lines()
        .position(|l| l.starts_with("gravity:"))
        .expect("gravity")
        + 1;
    std::fs::write(&yaml, &text).expect("write");
    let err = fails(&run(&["print", s(&yaml)], &[]));
    has(
        &err,
        &[&format!(
            "{}:{line}:11: unsupported YAML tag `!!binary`",
            s(&yaml)
        )],
    );
}

/// Class 3: a description whose every expression is within its bound but whose model would
/// be too large to derive (`P = (a+…+h+1)^3` in every length, mass, centre of mass and
/// inertia: `generate` took 24 s and 329 MB, `print` of `^4` did not end in 150 s) fails on
/// every command before any of the model is derived, naming the parameter and `--set`; the
/// same description with `^1` is derived as before.
#[test]
fn models_too_large_to_derive_fail_fast_naming_the_parameter() {
    let dir = scratch("budget");
    let blowup = |k: u32| {
        let link = "  - { joint: revolute, a: P, alpha: 0, d: P, theta: 0, mass: P, com: [P, P, \
                    P], inertia: [P, P, P, P, P, P] }\n";
        format!(
            "name: blow\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n  a: ~\n  b: ~\n  \
             c: ~\n  d: ~\n  e: ~\n  f: ~\n  g: ~\n  h: ~\n  P: (a+b+c+d+e+f+g+h+1)^{k}\n\
             links:\n{link}{link}"
        )
    };
    for k in [3, 4] {
        let file = dir.join(format!("blow{k}.yaml"));
        std::fs::write(&file, blowup(k)).expect("writes");
        for cmd in ["print", "generate", "eval"] {
            let mut args = vec![cmd, s(&file)];
            if cmd == "eval" {
                args.extend(["--q", "0,0"]);
            }
            let e = fails(&run(&args, &[]));
            has(
                &e,
                &["would be too large to derive", "`P` (", "`--set P=VALUE`"],
            );
            short(&e);
        }
    }
    let file = dir.join("blow1.yaml");
    std::fs::write(&file, blowup(1)).expect("writes");
    let (out, _) = succeeds(&run(&["print", s(&file), "--only", "g"], &[]));
    assert!(out.contains("g1 ="), "{out}");
}
