//! What the reader reads of each `<link>` and `<joint>`, checked before it is read: an element
//! URDF allows once (a joint's `<parent>`, `<axis>`, …, a link's `<inertial>` and its `<mass>`,
//! `<origin>`, `<inertia>`) given twice is an error, since which one is meant is ambiguous;
//! an attribute URDF does not define on an element the reader reads is ignored with a warning
//! (readers tolerate extensions), except `quat` on an `<origin>`, which would change the
//! rotation and is an error. Attributes in a namespace (`xacro:…`, `drake:…`) are extensions by
//! construction and pass; so does everything in elements the reader ignores (`<visual>`,
//! `<collision>`, `<gazebo>`, …).

use super::*;

/// The elements a `<joint>` holds at most once.
const JOINT_ONCE: [&str; 7] = [
    "parent", "child", "origin", "axis", "limit", "mimic", "dynamics",
];

/// The elements an `<inertial>` holds at most once.
const INERTIAL_ONCE: [&str; 3] = ["origin", "mass", "inertia"];

/// The attributes URDF defines on each element the reader reads.
fn urdf_attributes(element: &str) -> &'static [&'static str] {
    match element {
        "origin" => &["xyz", "rpy"],
        "axis" => &["xyz"],
        "mass" => &["value"],
        "inertia" => &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        "limit" => &["lower", "upper", "velocity", "effort"],
        "mimic" => &["joint", "multiplier", "offset"],
        "dynamics" => &["damping", "friction"],
        "parent" | "child" => &["link"],
        _ => &[],
    }
}

/// Checks the elements of joint `name` the reader reads (see the module docs).
pub(super) fn check_joint(
    rd: &Reader,
    joint: Node,
    name: &str,
    warnings: &mut Vec<String>,
) -> R<()> {
    let owner = format!("joint `{name}`");
    for e in once(rd, joint, &JOINT_ONCE, &owner)? {
        check_attributes(rd, e, &owner, warnings)?;
    }
    Ok(())
}

/// Checks the `<inertial>` of link `name` (see the module docs).
pub(super) fn check_link(rd: &Reader, link: Node, name: &str, warnings: &mut Vec<String>) -> R<()> {
    let owner = format!("link `{name}`");
    let Some(&inertial) = once(rd, link, &["inertial"], &owner)?.first() else {
        return Ok(());
    };
    let owner = format!("the <inertial> of link `{name}`");
    for e in once(rd, inertial, &INERTIAL_ONCE, &owner)? {
        check_attributes(rd, e, &owner, warnings)?;
    }
    Ok(())
}

/// The children of `parent` named in `tags` (matched by local name, as the reader finds
/// them), an error at the second of any.
fn once<'n, 'i>(
    rd: &Reader,
    parent: Node<'n, 'i>,
    tags: &[&str],
    owner: &str,
) -> R<Vec<Node<'n, 'i>>> {
    let mut seen: Vec<Node> = Vec::new();
    for e in parent.children().filter(|c| c.is_element()) {
        let tag = e.tag_name().name();
        if !tags.contains(&tag) {
            continue;
        }
        if let Some(first) = seen.iter().find(|f| f.tag_name().name() == tag) {
            let line = rd.pos_of(first.range().start).line;
            return Err(rd
                .at(
                    e,
                    format!("{owner} has a second <{tag}>; the first is at line {line}"),
                )
                .with_hint(format!(
                    "URDF allows one <{tag}> here and which one is meant is ambiguous: remove \
                     one of them"
                )));
        }
        seen.push(e);
    }
    Ok(seen)
}

/// A warning for each attribute of `e` URDF does not define; `quat` on an origin is an error.
fn check_attributes(rd: &Reader, e: Node, owner: &str, warnings: &mut Vec<String>) -> R<()> {
    let tag = e.tag_name().name();
    let known = urdf_attributes(tag);
    for a in e.attributes() {
        if a.namespace().is_some() || known.contains(&a.name()) {
            continue;
        }
        let p = rd.pos_of(a.range().start);
        if tag == "origin" && a.name() == "quat" {
            return Err(Diagnostic::at(
                rd.file,
                p,
                format!("the <origin> of {owner} has a `quat` attribute: URDF origins take `rpy`"),
            )
            .with_hint(
                "write the rotation as `rpy=\"roll pitch yaw\"` (radians, R = Rz(yaw) Ry(pitch) \
                 Rx(roll)); a `quat` would not be read, and the frame would be wrong",
            ));
        }
        let names: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
        warnings.push(format!(
            "{}:{}:{}: unknown attribute `{}` of the <{tag}> of {owner} is ignored (URDF's \
             <{tag}> takes {})",
            rd.file,
            p.line,
            p.col,
            a.name(),
            names.join(", ")
        ));
    }
    Ok(())
}
