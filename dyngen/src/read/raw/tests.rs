//! The YAML walker's tests, in one file beside the walker.
use super::suggest::*;
use super::*;

/// A valid description; tests edit it and know its line numbers.
const VALID: &str = r#"name: planar2
description: "Two-link planar arm"
dh: standard
gravity: [0, -g, 0]
params:
  g: 9.81
  a1: ~
  l1: 0.4318
links:
  - joint: revolute
    name: shoulder
    a: a1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [l1 - a1, 0, 0]
    inertia: [0, 0, I1, 0, 0, 0]
    friction: {viscous: Fv1, coulomb: Fs1}
    motor: {inertia: Im1, gear_ratio: kr1}
  - joint: prismatic
    a: 0
    alpha: -90deg
    d: q0
    theta: "pi/2"
    mass: 2*pi/3
    com: [0, 0, 1e-3]
    inertia:
      - [1, 0, 0]
      - [0, 1, 0]
      - [0, 0, 1]
base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
"#;

fn edit(from: &str, to: &str) -> String {
    assert!(VALID.contains(from), "test edit `{from}` not in VALID");
    VALID.replacen(from, to, 1)
}

fn parse_err(text: &str) -> Diagnostic {
    match parse_raw("robot.yaml", text) {
        Ok(r) => panic!("expected an error, got {r:#?}"),
        Err(d) => d,
    }
}

/// Asserts the diagnostic's position and that its message contains `msg`.
#[track_caller]
fn check(d: &Diagnostic, line: u32, col: u32, msg: &str) {
    assert_eq!(d.pos, Some(Pos::new(line, col)), "wrong position for: {d}");
    assert!(
        d.message.contains(msg),
        "message `{}` lacks `{msg}`",
        d.message
    );
    assert_eq!(d.file, "robot.yaml");
    let first = d.message.chars().next().unwrap();
    assert!(
        !first.is_uppercase() || d.message.starts_with("YAML"),
        "message should start in lower case: {}",
        d.message
    );
}

#[track_caller]
fn hint(d: &Diagnostic) -> &str {
    d.hint
        .as_deref()
        .unwrap_or_else(|| panic!("no hint in {d}"))
}

fn s(text: &str, line: u32, col: u32) -> RawScalar {
    RawScalar {
        text: text.to_owned(),
        pos: Pos::new(line, col),
    }
}

#[test]
fn parses_the_valid_document() {
    let r = parse_raw("robot.yaml", VALID).unwrap();
    assert_eq!(r.name, "planar2");
    assert_eq!(r.name_pos, Pos::new(1, 7));
    assert_eq!(r.description.as_deref(), Some("Two-link planar arm"));
    assert_eq!(r.source, None);
    assert_eq!(r.dh, Convention::Standard);
    assert_eq!(
        r.gravity,
        RawVec {
            items: vec![s("0", 4, 11), s("-g", 4, 14), s("0", 4, 18)],
            pos: Pos::new(4, 10)
        }
    );
    assert_eq!(
        r.params,
        vec![
            RawParam {
                name: "g".into(),
                value: Some(s("9.81", 6, 6)),
                pos: Pos::new(6, 3)
            },
            RawParam {
                name: "a1".into(),
                value: None,
                pos: Pos::new(7, 3)
            },
            RawParam {
                name: "l1".into(),
                value: Some(s("0.4318", 8, 7)),
                pos: Pos::new(8, 3)
            },
        ]
    );
    assert_eq!(r.links.len(), 2);
    let l1 = &r.links[0];
    assert_eq!(l1.joint, JointKind::Revolute);
    assert_eq!(l1.joint_pos, Pos::new(10, 12));
    assert_eq!(l1.pos, Pos::new(10, 3));
    assert_eq!(l1.name.as_deref(), Some("shoulder"));
    assert_eq!(l1.a, s("a1", 12, 8));
    assert_eq!(l1.alpha, s("0", 13, 12));
    assert_eq!(l1.mass, s("m1", 16, 11));
    assert_eq!(l1.com.items[0], s("l1 - a1", 17, 11));
    assert_eq!(l1.com.pos, Pos::new(17, 10));
    match &l1.inertia {
        RawInertia::Six(v) => {
            let texts: Vec<_> = v.items.iter().map(|x| x.text.as_str()).collect();
            assert_eq!(texts, ["0", "0", "I1", "0", "0", "0"]);
        }
        other => panic!("expected six entries, got {other:?}"),
    }
    assert_eq!(
        l1.friction,
        Some(RawFriction {
            viscous: Some(s("Fv1", 19, 25)),
            coulomb: Some(s("Fs1", 19, 39)),
            pos: Pos::new(19, 15)
        })
    );
    assert_eq!(
        l1.motor,
        Some(RawMotor {
            inertia: s("Im1", 20, 22),
            gear_ratio: Some(s("kr1", 20, 39)),
            pos: Pos::new(20, 12)
        })
    );
    let l2 = &r.links[1];
    assert_eq!(l2.joint, JointKind::Prismatic);
    assert_eq!(l2.pos, Pos::new(21, 3));
    assert_eq!(l2.name, None);
    assert_eq!(l2.alpha.text, "-90deg");
    assert_eq!(l2.theta, s("pi/2", 25, 12));
    assert_eq!(l2.mass.text, "2*pi/3");
    assert_eq!(l2.com.items[2].text, "1e-3");
    assert_eq!((l2.friction.clone(), l2.motor.clone()), (None, None));
    match &l2.inertia {
        RawInertia::Matrix(m) => {
            assert_eq!(m.pos, Pos::new(29, 7));
            assert_eq!(m.rows.len(), 3);
            assert_eq!(m.rows[1][1], s("1", 30, 13));
        }
        other => panic!("expected a matrix, got {other:?}"),
    }
    let base = r.base.unwrap();
    assert_eq!(base.pos, Pos::new(32, 7));
    assert_eq!(base.rows[3][3], s("1", 32, 60));
    assert_eq!(r.tool, None);
}

#[test]
fn number_text_is_kept_exactly() {
    let doc = "name: n\ndh: modified\ngravity: [0, 0, -9.80665]\nparams:\n\
                   \x20 a: 0.4318\n  b: 1.5707963267948966\n  c: 1e-3\n  d: -1\n  e: 0.43180\n\
                   \x20 f: 1_000\n  g: 0x1F\n  h: .5\n  i: 1e999\n  j: 123456789012345678901234567890\n\
                   \x20 k: &K 0.10\n  l: *K\n  m: \"0.4318\"\n  n: '2*pi/3'\n  o: -90deg\n\
                   \x20 p: 1.\n  q: +2.50   # comment\n  r: !!float 3\n  s: 0.1e+01\n  t: -.inf\n\
                   \x20 u: y\n  v: on\n  w: |\n    l1 + l2\n\
                   links: [{joint: revolute, a: 0.1000, alpha: 0, d: 0, theta: 0, mass: 1, \
                   com: [0, 0, 0], inertia: [0, 0, 0.00100, 0, 0, 0]}]\n";
    let r = parse_raw("robot.yaml", doc).unwrap();
    assert_eq!(r.dh, Convention::Modified);
    assert_eq!(r.gravity.items[2].text, "-9.80665");
    let texts: Vec<(&str, &str)> = r
        .params
        .iter()
        .map(|p| (p.name.as_str(), p.value.as_ref().unwrap().text.as_str()))
        .collect();
    assert_eq!(
        texts,
        [
            ("a", "0.4318"),
            ("b", "1.5707963267948966"),
            ("c", "1e-3"),
            ("d", "-1"),
            ("e", "0.43180"),
            ("f", "1_000"),
            ("g", "0x1F"),
            ("h", ".5"),
            ("i", "1e999"),
            ("j", "123456789012345678901234567890"),
            ("k", "0.10"),
            ("l", "0.10"),
            ("m", "0.4318"),
            ("n", "2*pi/3"),
            ("o", "-90deg"),
            ("p", "1."),
            ("q", "+2.50"),
            ("r", "3"),
            ("s", "0.1e+01"),
            ("t", "-.inf"),
            ("u", "y"),
            ("v", "on"),
            ("w", "l1 + l2\n"),
        ]
    );
    // An alias is positioned where it is used; its text comes from the anchor.
    assert_eq!(r.params[11].value.as_ref().unwrap().pos, Pos::new(16, 6));
    assert_eq!(r.links[0].a.text, "0.1000");
    match &r.links[0].inertia {
        RawInertia::Six(v) => assert_eq!(v.items[2].text, "0.00100"),
        other => panic!("{other:?}"),
    }
    // Flow-sequence links have no `-`: the link is positioned at its `{`.
    assert_eq!(r.links[0].pos, Pos::new(29, 9));
}

#[test]
fn merged_values_keep_their_text() {
    let doc = "name: n\ndh: standard\ngravity: [0, 0, -g]\nlinks:\n\
                   \x20 - &L {joint: revolute, a: 0.250, alpha: 0, d: 0, theta: 0, mass: 1.0,\n\
                   \x20      com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}\n\
                   \x20 - <<: *L\n    a: 0.5\n";
    let r = parse_raw("robot.yaml", doc).unwrap();
    assert_eq!(r.links[1].a.text, "0.5");
    assert_eq!(r.links[1].mass.text, "1.0");
    assert_eq!(r.links[1].pos, Pos::new(7, 3));
}

#[test]
fn yaml_syntax_error() {
    // The unclosed flow list runs on into the next line, where the parser notices.
    let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0, 0"));
    check(&d, 18, 12, "YAML syntax error");
    let d = parse_err(&edit("    name: shoulder", "   name: shoulder"));
    assert!(d.message.starts_with("YAML syntax error"), "{d}");
    assert_eq!(d.pos.map(|p| p.line), Some(11), "{d}");
    let d = parse_err(&edit("  a1: ~", "  a1: 'x"));
    check(&d, 7, 7, "YAML syntax error: unclosed quote");
    let d = parse_err("name: a\n\tdh: standard\n");
    assert!(d.message.starts_with("YAML syntax error"), "{d}");
    assert!(hint(&d).contains("tabs"));
}

#[test]
fn other_yaml_errors() {
    let d = parse_err(&format!("{VALID}---\nname: b\n"));
    check(&d, 34, 1, "more than one YAML document");
    let d = parse_err(&edit("  a1: ~", "  a1: *nope"));
    check(&d, 7, 7, "invalid YAML");
    let deep = format!("name: {}{}", "[".repeat(200), "]".repeat(200));
    let d = parse_err(&deep);
    assert!(d.message.contains("too deeply nested"), "{d}");
}

// Issue 16: 100,000-deep YAML sequences and mappings are stopped by the depth budget, on a
// small stack, without recursing once per level.
#[test]
fn very_deep_yaml_is_an_error_not_a_stack_overflow() {
    let texts = [
        format!("name: {}{}", "[".repeat(100_000), "]".repeat(100_000)),
        format!("name: {}1{}", "{a: ".repeat(100_000), "}".repeat(100_000)),
        format!("name: {}", "- ".repeat(100_000)),
    ];
    for text in texts {
        let d = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || parse_err(&text))
            .expect("thread")
            .join()
            .expect("no panic");
        assert!(d.pos.is_some(), "{d}");
        assert!(
            d.message.contains("too deeply nested") || d.message.contains("YAML"),
            "{d}"
        );
    }
}

// Issue 16: an unknown YAML tag (`!python/object 1.5`) was ignored silently.
#[test]
fn unknown_tags_are_errors() {
    let d = parse_err(&edit("  l1: 0.4318", "  l1: !python/object 0.4318"));
    check(&d, 8, 7, "unsupported YAML tag `!python/object`");
    assert!(hint(&d).contains("uses no tags"), "{d}");
    let d = parse_err(&edit("    mass: m1", "    mass: !custom m1"));
    check(&d, 16, 11, "unsupported YAML tag");
    let d = parse_err(&edit(
        "    com: [l1 - a1, 0, 0]",
        "    com: !!python/tuple [l1 - a1, 0, 0]",
    ));
    assert!(d.message.contains("unsupported YAML tag"), "{d}");
    // The YAML core tags are fine.
    let r = parse_raw("robot.yaml", &edit("  l1: 0.4318", "  l1: !!float 0.4318")).unwrap();
    assert_eq!(r.params[2].value.as_ref().unwrap().text, "0.4318");
    parse_raw("robot.yaml", &edit("    mass: m1", "    mass: !!str m1")).unwrap();
}

// Issue 28 item 7: `!!binary MSsx` was decoded and read as `1+1`, `!!binary AAAA` put NUL
// bytes into the message; every tag but the core ones is refused at the tag, in every field,
// on scalars and collections, keys and values.
#[test]
fn non_core_tags_are_refused_at_the_tag() {
    let cases: [(&str, &str, u32, u32, &str, &str); 14] = [
        (
            "  l1: 0.4318",
            "  l1: !!binary MSsx",
            8,
            7,
            "`!!binary`",
            "base64",
        ),
        (
            "  g: 9.81",
            "  g: !!binary AAAA",
            6,
            6,
            "`!!binary`",
            "base64",
        ),
        (
            "    mass: m1",
            "    mass: !!timestamp 2001-12-14",
            16,
            11,
            "`!!timestamp`",
            "a date",
        ),
        (
            "    mass: m1",
            "    mass: ! m1",
            16,
            11,
            "`!`",
            "non-specific",
        ),
        (
            "gravity: [0, -g, 0]",
            "gravity: [0, !!binary LWc=, 0]",
            4,
            14,
            "`!!binary`",
            "base64",
        ),
        (
            "gravity: [0, -g, 0]",
            "gravity: !!set [0, -g, 0]",
            4,
            10,
            "`!!set`",
            "uses no tags",
        ),
        (
            "  a1: ~",
            "  !!binary YTE=: ~",
            7,
            3,
            "`!!binary`",
            "base64",
        ),
        (
            "    name: shoulder",
            "    !!binary bmFtZQ==: shoulder",
            11,
            5,
            "`!!binary`",
            "base64",
        ),
        (
            "    a: a1\n",
            "    a: &a !!binary YTE=\n",
            12,
            11,
            "`!!binary`",
            "base64",
        ),
        (
            "    friction: {viscous: Fv1,",
            "    friction: {viscous: !!binary RnYx,",
            19,
            25,
            "`!!binary`",
            "base64",
        ),
        (
            "    motor: {inertia: Im1,",
            "    motor: !!omap {inertia: Im1,",
            20,
            12,
            "`!!omap`",
            "uses no tags",
        ),
        (
            "    inertia:\n      - [1, 0, 0]",
            "    inertia: !!pairs\n      - [1, 0, 0]",
            28,
            14,
            "`!!pairs`",
            "uses no tags",
        ),
        (
            "base: [[1, 0, 0, 0],",
            "base: [!<tag:yaml.org,2002:binary> MSwwLDAsMA==,",
            32,
            8,
            "`!<tag:yaml.org,2002:binary>`",
            "base64",
        ),
        (
            "links:\n",
            "links: !!binary\n",
            9,
            8,
            "`!!binary`",
            "only the YAML core tags",
        ),
    ];
    for (from, to, line, col, tag, hint_has) in cases {
        let d = parse_err(&edit(from, to));
        check(&d, line, col, &format!("unsupported YAML tag {tag}"));
        assert!(hint(&d).contains(hint_has), "{to}: {d}");
        assert!(!d.to_string().contains('\0'), "{d}");
    }
    // A limits mapping.
    let d = parse_err(&edit(
        "    theta: 0\n",
        "    theta: 0\n    limits: {lower: !!binary LTE=, upper: 1}\n",
    ));
    check(&d, 16, 21, "unsupported YAML tag `!!binary`");
}

#[test]
fn core_tags_that_do_not_fit_their_value_are_errors_at_the_tag() {
    let cases: [(&str, &str, u32, u32, &str); 5] = [
        (
            "  l1: 0.4318",
            "  l1: !!int abc",
            8,
            7,
            "the YAML tag `!!int` does not fit the value `abc`",
        ),
        (
            "  l1: 0.4318",
            "  l1: !!float x",
            8,
            7,
            "the YAML tag `!!float` does not fit the value `x`",
        ),
        (
            "  l1: 0.4318",
            "  l1: !!null 5",
            8,
            7,
            "the YAML tag `!!null` does not fit the value `5`",
        ),
        (
            "  l1: 0.4318",
            "  l1: !!bool 1",
            8,
            7,
            "the YAML tag `!!bool` does not fit the value `1`",
        ),
        (
            "gravity: [0, -g, 0]",
            "gravity: !!map [0, -g, 0]",
            4,
            10,
            "the YAML tag `!!map` does not fit the value `[0, -g, 0]`",
        ),
    ];
    for (from, to, line, col, msg) in cases {
        let d = parse_err(&edit(from, to));
        check(&d, line, col, msg);
        assert!(hint(&d).contains("remove the tag"), "{to}: {d}");
    }
    // Where they fit, the core tags are accepted, on values and on keys.
    for (from, to) in [
        ("  l1: 0.4318", "  l1: !!float 0.4318"),
        ("  l1: 0.4318", "  l1: !!str 0.4318"),
        ("  a1: ~", "  a1: !!null ~"),
        ("  a1: ~", "  !!str a1: ~"),
        (
            "gravity: [0, -g, 0]",
            "gravity: !!seq [0, !!int 0, !!str -g]",
        ),
        ("    friction: {", "    friction: !!map {"),
        ("    mass: m1", "    mass: !<tag:yaml.org,2002:str> m1"),
    ] {
        parse_raw("robot.yaml", &edit(from, to)).unwrap_or_else(|d| panic!("{to}: {d}"));
    }
}

#[test]
fn unknown_keys() {
    let d = parse_err(&edit("    inertia: [0, 0, I1", "    inertai: [0, 0, I1"));
    check(&d, 18, 5, "unknown key `inertai` in link 1");
    assert!(hint(&d).contains("did you mean `inertia`?"), "{d}");
    assert!(hint(&d).contains("`joint`, `name`, `a`, `alpha`"), "{d}");

    let d = parse_err(&edit("    d: q0", "    offset: q0"));
    check(&d, 24, 5, "unknown key `offset` in link 2");
    assert!(!hint(&d).contains("did you mean"), "{d}");

    let d = parse_err(&edit("gravity:", "gravty:"));
    check(&d, 4, 1, "unknown key `gravty` at the top level");
    assert!(hint(&d).contains("did you mean `gravity`?"), "{d}");

    let d = parse_err(&edit("links:", "joints:"));
    check(&d, 9, 1, "unknown key `joints`");
    assert!(hint(&d).contains("did you mean `links`?"), "{d}");

    let d = parse_err(&edit("coulomb: Fs1", "colomb: Fs1"));
    check(&d, 19, 30, "unknown key `colomb` in `friction` of link 1");
    assert!(hint(&d).contains("did you mean `coulomb`?"), "{d}");

    let d = parse_err(&edit("gear_ratio: kr1", "gearratio: kr1"));
    check(&d, 20, 27, "unknown key `gearratio` in `motor` of link 1");
    assert!(hint(&d).contains("did you mean `gear_ratio`?"), "{d}");

    let d = parse_err(&edit("    mass: m1", "    Mass: m1"));
    check(&d, 16, 5, "unknown key `Mass`");
    assert!(hint(&d).contains("did you mean `mass`?"), "{d}");
}

#[test]
fn duplicate_keys() {
    let d = parse_err(&edit("    d: 0\n", "    d: 0\n    d: 1\n"));
    check(&d, 15, 5, "duplicate key `d` in link 1");
    assert!(hint(&d).contains("line 14"), "{d}");
    let d = parse_err(&format!("{VALID}dh: modified\n"));
    check(&d, 33, 1, "duplicate key `dh` at the top level");
}

#[test]
fn missing_keys() {
    let d = parse_err(&edit("    mass: m1\n", ""));
    check(&d, 10, 3, "missing key `mass` in link 1");
    assert!(hint(&d).contains("mass: m1"), "{d}");

    let d = parse_err(&edit("    d: q0\n", ""));
    check(&d, 21, 3, "missing key `d` in link 2");

    let d = parse_err(&edit("  - joint: prismatic\n", "  - \n"));
    check(&d, 21, 3, "missing key `joint` in link 2");
    assert!(hint(&d).contains("revolute"), "{d}");

    let d = parse_err(&edit(
        "    inertia:\n      - [1, 0, 0]\n      - [0, 1, 0]\n      - [0, 0, 1]\n",
        "",
    ));
    check(&d, 21, 3, "missing key `inertia` in link 2");

    let d = parse_err(&edit("dh: standard\n", ""));
    check(&d, 1, 1, "missing key `dh` at the top level");
    assert!(hint(&d).contains("dh: standard"), "{d}");

    let d = parse_err(&edit("name: planar2\n", ""));
    check(&d, 1, 1, "missing key `name`");

    let d = parse_err(&edit(
        "{inertia: Im1, gear_ratio: kr1}",
        "{gear_ratio: kr1}",
    ));
    check(&d, 20, 12, "missing key `inertia` in `motor` of link 1");

    // A `-` followed by comment lines still positions the link at the `-`.
    let d = parse_err(
        &edit(
            "  - joint: prismatic\n",
            "  -   # second\n\n    # joint\n    joint: prismatic\n",
        )
        .replace("    d: q0\n", ""),
    );
    check(&d, 21, 3, "missing key `d` in link 2");
}

#[test]
fn wrong_types() {
    let d = parse_err(&edit("mass: m1", "mass: [1, 2]"));
    check(
        &d,
        16,
        11,
        "expected an expression (a number or a string) for `mass` in link 1, found a list",
    );

    let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: \"abc\""));
    check(
        &d,
        17,
        10,
        "expected a list of 3 expressions for `com` in link 1, found the string `abc`",
    );

    let d = parse_err(&edit("    a: a1", "    a: {x: 1}"));
    check(&d, 12, 8, "for `a` in link 1, found a mapping");

    let d = parse_err(&edit("    a: a1", "    a:"));
    check(&d, 12, 6, "for `a` in link 1, found no value");

    let d = parse_err(&edit("    a: a1", "    a: true"));
    check(&d, 12, 8, "found the boolean `true`");

    let d = parse_err(&edit("    a: a1", "    a: ''"));
    check(&d, 12, 8, "empty expression for `a` in link 1");

    let d = parse_err("name: x\ndh: standard\ngravity: [0, 0, 0]\nlinks: 3\n");
    check(
        &d,
        4,
        8,
        "expected a list of links for `links`, found the number `3`",
    );

    let d = parse_err(&edit("  - joint: prismatic", "  - 7\n  - joint: prismatic"));
    check(
        &d,
        21,
        5,
        "expected a mapping of link keys for link 2, found the number `7`",
    );

    let d = parse_err(&edit("gravity: [0, -g, 0]", "gravity: [0, [g], 0]"));
    check(&d, 4, 14, "for entry 2 of `gravity`, found a list");

    let d = parse_err(&edit("  a1: ~", "  a1: [1]"));
    check(&d, 7, 7, "for parameter `a1`, found a list");

    let d = parse_err(&edit("  a1: ~", "  2a: 1"));
    check(&d, 7, 3, "parameter name `2a` is not an identifier");

    let d = parse_err(&edit(
        "params:\n  g: 9.81\n  a1: ~\n  l1: 0.4318\n",
        "params: 5\n",
    ));
    check(&d, 5, 9, "for `params`");

    let d = parse_err(&edit("{viscous: Fv1, coulomb: Fs1}", "[Fv1, Fs1]"));
    check(
        &d,
        19,
        15,
        "expected a mapping for `friction` in link 1, found a list",
    );

    let d = parse_err(&edit("{inertia: Im1, gear_ratio: kr1}", "Im1"));
    check(&d, 20, 12, "expected a mapping for `motor` in link 1");

    let d = parse_err(&edit("coulomb: Fs1", "coulomb: [1]"));
    check(&d, 19, 39, "`coulomb` in `friction` of link 1");

    let d = parse_err(&edit("      - [0, 1, 0]", "      - 5"));
    check(
        &d,
        30,
        9,
        "expected a list of 3 expressions for row 2 of `inertia` in link 2, found the number `5`",
    );

    let d = parse_err(&edit("base: [[1, 0, 0, 0]", "base: [[1, {a: b}, 0, 0]"));
    check(&d, 32, 12, "for row 1, column 2 of `base`, found a mapping");

    let d = parse_err("- 1\n- 2\n");
    check(&d, 1, 1, "at the top level, found a list");

    let d = parse_err(&edit(
        "description: \"Two-link planar arm\"",
        "description: [a]",
    ));
    check(&d, 2, 14, "expected text for `description`");

    let d = parse_err(&edit("  - joint: revolute", "  - joint: [revolute]"));
    check(&d, 10, 12, "expected a joint type for `joint` in link 1");

    let d = parse_err(&edit("  g: 9.81", "  [g]: 9.81"));
    check(&d, 6, 3, "a list used as a key in `params`");
}

#[test]
fn unsupported_joint() {
    let d = parse_err(&edit("joint: prismatic", "joint: spherical"));
    check(&d, 21, 12, "unsupported joint type `spherical` in link 2");
    assert!(hint(&d).contains("`revolute`, `prismatic`"), "{d}");
}

#[test]
fn bad_dh_and_name() {
    let d = parse_err(&edit("dh: standard", "dh: distal"));
    check(&d, 3, 5, "unknown DH convention `distal`");
    assert!(hint(&d).contains("modified"), "{d}");

    let d = parse_err(&edit("dh: standard", "dh: [standard]"));
    check(
        &d,
        3,
        5,
        "expected `standard` or `modified` for `dh`, found a list",
    );

    let d = parse_err(&edit("name: planar2", "name: 2link"));
    check(&d, 1, 7, "robot name `2link` is not an identifier");

    let d = parse_err(&edit("name: planar2", "name: \"my robot\""));
    check(&d, 1, 7, "robot name `my robot` is not an identifier");

    let d = parse_err(&edit("name: planar2", "name:"));
    check(&d, 1, 5, "expected a name for `name`, found no value");
}

#[test]
fn wrong_sizes() {
    let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0]"));
    check(&d, 17, 10, "`com` in link 1 has 2 entries, expected 3");

    let d = parse_err(&edit(
        "inertia: [0, 0, I1, 0, 0, 0]",
        "inertia: [0, 0, I1, 0, 0]",
    ));
    check(&d, 18, 14, "`inertia` in link 1 has 5 entries, expected 6");

    let d = parse_err(&edit("gravity: [0, -g, 0]", "gravity: [-g]"));
    check(&d, 4, 10, "`gravity` has 1 entry, expected 3");

    let d = parse_err(&edit(", [0, 0, 0, 1]]", "]"));
    check(&d, 32, 7, "`base` has 3 rows, expected 4");

    let d = parse_err(&edit("[0, 1, 0, 0]", "[0, 1, 0]"));
    check(&d, 32, 22, "row 2 of `base` has 3 entries, expected 4");

    let d = parse_err(&edit("      - [0, 1, 0]", "      - [0, 1]"));
    check(
        &d,
        30,
        9,
        "row 2 of `inertia` in link 2 has 2 entries, expected 3",
    );

    let d = parse_err(&edit("      - [0, 0, 1]\n", ""));
    check(&d, 29, 7, "`inertia` in link 2 has 2 rows, expected 3");

    let d = parse_err(&format!("{VALID}tool: []\n"));
    check(&d, 33, 7, "`tool` has 0 rows, expected 4");
}

#[test]
fn duplicate_param() {
    let d = parse_err(&edit("  a1: ~\n", "  a1: ~\n  g: 2\n"));
    check(&d, 8, 3, "duplicate parameter `g`");
    assert!(hint(&d).contains("line 6"), "{d}");
}

#[test]
fn empty_links_and_files() {
    let head = "name: x\ndh: standard\ngravity: [0, 0, 0]\n";
    let d = parse_err(&format!("{head}links: []\n"));
    check(&d, 4, 8, "`links` is empty");
    let d = parse_err(&format!("{head}links:\n"));
    check(&d, 4, 6, "`links` is empty");
    let d = parse_err(head);
    check(&d, 1, 1, "missing key `links`");
    let d = parse_err("");
    check(&d, 1, 1, "the robot description is empty");
    let d = parse_err("# only a comment\n");
    check(&d, 1, 1, "the robot description is empty");
}

#[test]
fn optional_parts_may_be_null() {
    let text = VALID
        .replace("{viscous: Fv1, coulomb: Fs1}", "~")
        .replace("{inertia: Im1, gear_ratio: kr1}", "{inertia: Im1}")
        .replace(
            "description: \"Two-link planar arm\"",
            "description:\nsource: Craig 2005, table 3.1",
        );
    let r = parse_raw("robot.yaml", &text).unwrap();
    assert_eq!(r.description, None);
    assert_eq!(r.source.as_deref(), Some("Craig 2005, table 3.1"));
    assert_eq!(r.links[0].friction, None);
    assert_eq!(r.links[0].motor.as_ref().unwrap().gear_ratio, None);
    let r = parse_raw(
        "robot.yaml",
        &text.replace("params:\n  g: 9.81\n  a1: ~\n  l1: 0.4318\n", "params:\n"),
    )
    .unwrap();
    assert!(r.params.is_empty());
}

#[test]
fn crlf_and_bom() {
    let text = format!("\u{feff}{}", VALID.replace('\n', "\r\n"));
    let r = parse_raw("robot.yaml", &text).unwrap();
    assert_eq!(r.params[2].value.as_ref().unwrap().text, "0.4318");
    assert_eq!(r.links[1].pos, Pos::new(21, 3));
    let d = parse_err(&text.replacen("    d: q0\r\n", "", 1));
    check(&d, 21, 3, "missing key `d` in link 2");
}

#[test]
fn display_has_location_and_hint() {
    let d = parse_err(&edit("joint: prismatic", "joint: spherical"));
    let shown = d.to_string();
    assert!(
        shown.starts_with("robot.yaml:21:12: unsupported joint type"),
        "{shown}"
    );
    assert!(shown.contains("\n  help: supported joint types"), "{shown}");
}

#[test]
fn edit_distance_and_suggestions() {
    assert_eq!(edit_distance("inertai", "inertia"), 1);
    assert_eq!(edit_distance("mas", "mass"), 1);
    assert_eq!(edit_distance("", "abc"), 3);
    assert_eq!(suggest("thta", LINK_KEYS, LINK_SYNONYMS), Some("theta"));
    assert_eq!(suggest("x", LINK_KEYS, LINK_SYNONYMS), None);
    assert_eq!(suggest("zzzzzz", LINK_KEYS, LINK_SYNONYMS), None);
    assert!(
        is_identifier("_a1") && !is_identifier("1a") && !is_identifier("") && !is_identifier("a-b")
    );
}

/// Small deterministic generator for the fuzz test.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

fn mutate(rng: &mut Rng, text: &str) -> String {
    const INSERTS: &[char] = &[
        ':', '-', '[', ']', '{', '}', ',', '#', '&', '*', '!', '|', '>', '\'', '"', '\t', '\n',
        ' ', '~', '?', '%', '@', '`', '\\', 'é', '\u{feff}', '0', '.', 'e',
    ];
    let chars: Vec<char> = text.chars().collect();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    match rng.below(7) {
        0 => {
            let i = rng.below(chars.len());
            chars
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, c)| c)
                .collect()
        }
        1 => {
            let i = rng.below(chars.len());
            let mut out = chars.clone();
            if let Some(&c) = chars.get(i) {
                out.insert(i, c);
            }
            out.into_iter().collect()
        }
        2 => {
            let i = rng.below(chars.len() + 1);
            let mut out = chars.clone();
            out.insert(i.min(out.len()), INSERTS[rng.below(INSERTS.len())]);
            out.into_iter().collect()
        }
        3 => {
            let i = rng.below(lines.len());
            lines
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, l)| *l)
                .collect()
        }
        4 => {
            let i = rng.below(lines.len());
            let mut out = lines.clone();
            if let Some(&l) = lines.get(i) {
                out.insert(i, l);
            }
            out.concat()
        }
        5 => {
            let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
            let mut out = lines.clone();
            if i < out.len() && j < out.len() {
                out.swap(i, j);
            }
            out.concat()
        }
        _ => chars[..rng.below(chars.len() + 1)].iter().collect(),
    }
}

#[test]
fn fuzz_never_panics() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ok, mut err) = (0, 0);
    for round in 0..3000 {
        let mut text = VALID.to_owned();
        for _ in 0..=rng.below(4) {
            text = mutate(&mut rng, &text);
        }
        match parse_raw("fuzz.yaml", &text) {
            Ok(_) => ok += 1,
            Err(d) => {
                err += 1;
                assert!(!d.message.is_empty(), "round {round}: empty message");
                if let Some(p) = d.pos {
                    let lines = text.split('\n').count() as u32;
                    assert!(
                        p.line >= 1 && p.line <= lines + 1 && p.col >= 1,
                        "round {round}: position {p:?} outside the text:\n{text}\n{d}"
                    );
                }
            }
        }
    }
    assert!(ok > 0 && err > 0, "ok {ok}, err {err}");
}
