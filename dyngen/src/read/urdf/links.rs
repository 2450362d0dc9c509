//! A chain link's geometry and inertia: the joint's motion and placement (origin, axis),
//! the inertial data merged from the links it carries, transmissions (rotor inertia), limits.

use super::*;

/// The motion of a held joint at position `v`: a rotation about its axis, a translation along
/// it, or nothing for a floating or planar joint.
pub(super) fn motion(rd: &Reader, jt: &UJoint, what: &str, v: &Poly, pi: Var) -> R<Frame> {
    if jt.kind == Kind::Free || v.is_zero() {
        return Ok(Frame::identity());
    }
    let axis = joint_axis(rd, jt.node, what, pi)?;
    Ok(if jt.kind.revolute() {
        let (c, s) = angle_trig(v, pi);
        Frame {
            r: axis_rotation(&axis, &c, &s),
            p: Default::default(),
        }
    } else {
        let x = match v.as_constant() {
            Some(x) => Poly::constant(x),
            // A displacement written with π: its f64 value, exactly.
            None => Poly::constant(Q::from_f64(v.eval(&mut |_| std::f64::consts::PI))),
        };
        Frame {
            r: Frame::identity().r,
            p: std::array::from_fn(|k| &axis[k] * &x),
        }
    })
}

/// The link of chain coordinate `i`, moved by joint `jt` whose joint frame sits at `at` in the
/// previous link's frame.
#[allow(clippy::too_many_arguments)]
pub(super) fn coordinate_link(
    rd: &Reader,
    jt: &UJoint,
    what: &str,
    at: Frame,
    q: JointVar,
    (qd, qdd, sgn): (Var, Var, Var),
    motors: &HashMap<String, (Poly, Poly)>,
    link_name: &str,
    pi: Var,
) -> R<Link> {
    let axis = joint_axis(rd, jt.node, what, pi)?;
    let limits = limits(rd, jt, what)?;
    let (viscous, coulomb) = match rd.child(jt.node, "dynamics") {
        None => (None, None),
        Some(d) => {
            let coefficient = |attr: &str| -> R<Option<Poly>> {
                let v = rd.number(d, attr, what)?;
                if let Some(x) = v.as_ref().filter(|x| x.is_negative()) {
                    return Err(rd
                        .attr_at(
                            d,
                            attr,
                            0,
                            format!("negative `{attr}` {x} in the <dynamics> of {what}"),
                        )
                        .with_hint(
                            "friction coefficients are zero or positive (they dissipate energy)",
                        ));
                }
                Ok(v.map(Poly::constant))
            };
            (coefficient("damping")?, coefficient("friction")?)
        }
    };
    let (cos_theta, sin_theta, d) = match q {
        JointVar::Revolute { angle } => (
            Poly::var(Var::cos(angle)),
            Poly::var(Var::sin(angle)),
            Poly::zero(),
        ),
        JointVar::Prismatic { d } => (Poly::one(), Poly::zero(), Poly::var(d)),
    };
    Ok(Link {
        name: Some(link_name.to_string()),
        joint: if jt.kind == Kind::Prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        },
        q,
        qd,
        qdd,
        sgn,
        offset: Poly::zero(),
        a: Poly::zero(),
        d,
        cos_theta,
        sin_theta,
        cos_alpha: Poly::one(),
        sin_alpha: Poly::zero(),
        inertial: Inertial::default(),
        viscous,
        coulomb,
        motor: motors.get(&jt.name).cloned(),
        placement: Placement::General {
            rot: at.r,
            pos: at.p,
            axis,
        },
        limits,
        parent: None,
        joint_name: Some(jt.name.clone()),
    })
}

/// Transmissions: joint name → (rotor inertia, gear ratio).
pub(super) fn transmissions(rd: &Reader, robot: Node) -> R<HashMap<String, (Poly, Poly)>> {
    let mut motors = HashMap::new();
    for t in elements(robot, "transmission") {
        let Some(jn) = rd.child(t, "joint").and_then(|j| j.attribute("name")) else {
            continue;
        };
        let what = format!("the transmission of joint `{jn}`");
        let mut inertia = None;
        let mut ratio = None;
        for e in t.descendants().filter(|e| e.is_element()) {
            match e.tag_name().name() {
                "rotor_inertia" => inertia = rd.number(e, "value", &what)?,
                "gear_ratio" => ratio = rd.number(e, "value", &what)?,
                "mechanicalReduction" if ratio.is_none() => {
                    if let Some(txt) = e.text() {
                        ratio = Some(Q::parse_decimal(txt).ok_or_else(|| {
                            rd.at(
                                e,
                                format!(
                                    "`{}` in <mechanicalReduction> of {what} is not a number",
                                    txt.trim()
                                ),
                            )
                        })?);
                    }
                }
                _ => {}
            }
        }
        if let Some(im) = inertia {
            let kr = ratio.map(Poly::constant).unwrap_or_else(Poly::one);
            motors.insert(jn.to_string(), (Poly::constant(im), kr));
        }
    }
    Ok(motors)
}

/// One moving link being assembled: the sum of the inertials merged into it, about its frame
/// origin, and how many there were.
#[derive(Default)]
pub(super) struct Body {
    pub(super) inertial: Inertial,
    pub(super) inertials: usize,
}

/// Adds one link's `<inertial>` (if any), placed at `t` in the body frame.
pub(super) fn add_inertial(
    rd: &Reader,
    link: &ULink,
    t: &Frame,
    body: &mut Body,
    pi: Var,
    warnings: &mut Vec<String>,
) -> R<()> {
    let Some(inl) = rd.child(link.node, "inertial") else {
        return Ok(());
    };
    let what = format!("the <inertial> of link `{}`", link.name);
    let mass_el = rd.child(inl, "mass").ok_or_else(|| {
        rd.at(inl, format!("{what} has no <mass>"))
            .with_hint("add `<mass value=\"…\"/>` (kg)")
    })?;
    let m = rd.number(mass_el, "value", &what)?.ok_or_else(|| {
        rd.at(mass_el, format!("the <mass> in {what} has no `value`"))
            .with_hint("write `<mass value=\"1.5\"/>`")
    })?;
    if m.is_negative() {
        return Err(rd
            .attr_at(mass_el, "value", 0, format!("negative mass {m} in {what}"))
            .with_hint("a mass must be zero or positive"));
    }
    let in_el = rd.child(inl, "inertia").ok_or_else(|| {
        rd.at(inl, format!("{what} has no <inertia>"))
            .with_hint("add `<inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/>` (about the centre of mass)")
    })?;
    let mut e: [Q; 6] = Default::default();
    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
        .iter()
        .enumerate()
    {
        e[k] = rd.number(in_el, a, &what)?.ok_or_else(|| {
            rd.at(in_el, format!("the <inertia> in {what} has no `{a}`"))
                .with_hint("give all six: ixx, ixy, ixz, iyy, iyz, izz")
        })?;
    }
    let [xx, xy, xz, yy, yz, zz] = e;
    let mut ic: [[Q; 3]; 3] = [
        [xx, xy.clone(), xz.clone()],
        [xy, yy, yz.clone()],
        [xz, yz, zz],
    ];
    // Positive semi-definite up to round-off, which is clamped (a published tensor may fail
    // the triangle inequality; URDF has no way to say so knowingly, so that is not checked).
    let f: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| ic[a][b].to_f64()));
    let checked = crate::read::TensorCheck::of(&f, m.to_f64()).map_err(|ev| {
        rd.at(in_el, format!("the inertia tensor in {what} is not positive semi-definite (smallest principal moment {:.6e})", ev[0]))
            .with_hint("the entries are the tensor's (ixy = −∫xy dm); check their signs and values")
    })?;
    if checked.clamp > 0.0 {
        let shift = Q::from_f64(checked.clamp);
        for (k, row) in ic.iter_mut().enumerate() {
            row[k] = &row[k] + &shift;
        }
        warnings.push(checked.clamp_warning(&rd.pos_label(in_el), &what));
    }
    let ic: M3 = std::array::from_fn(|a| std::array::from_fn(|b| Poly::constant(ic[a][b].clone())));
    let o = origin_frame(rd, rd.child(inl, "origin"), &what, pi)?;
    let f = t.compose(&o);
    let mp = Poly::constant(m);
    // Rotate into body axes and shift to the body origin: I_O += R I Rᵀ + m (rᵀr 1 − r rᵀ).
    let rot = mat_mul(&mat_mul(&f.r, &ic), &transpose(&f.r));
    body.inertial = body.inertial.plus(&Inertial::from_com(mp, &f.p, &rot));
    body.inertials += 1;
    Ok(())
}

/// Rz(yaw) Ry(pitch) Rx(roll), exactly.
pub(super) fn rpy(rpy: &[Q], pi: Var) -> M3 {
    rpy_rotation([0, 1, 2].map(|k| angle_trig(&Poly::constant(rpy[k].clone()), pi)))
}

/// The transform of an `<origin xyz rpy>` (identity when absent).
pub(super) fn origin_frame(rd: &Reader, origin: Option<Node>, what: &str, pi: Var) -> R<Frame> {
    let Some(o) = origin else {
        return Ok(Frame::identity());
    };
    let w = format!("the <origin> of {what}");
    let xyz = rd
        .numbers(o, "xyz", 3, &w)?
        .unwrap_or_else(|| vec![Q::ZERO; 3]);
    let angles = rd
        .numbers(o, "rpy", 3, &w)?
        .unwrap_or_else(|| vec![Q::ZERO; 3]);
    Ok(Frame {
        r: rpy(&angles, pi),
        p: std::array::from_fn(|k| Poly::constant(xyz[k].clone())),
    })
}

/// The joint's unit axis (URDF's default is `1 0 0`). An axis of length exactly 1, or a
/// multiple of a coordinate axis, is taken exactly; any other (URDF normalises it) becomes
/// (sin ϑ cos φ, sin ϑ sin φ, cos ϑ) with constant angles ϑ, φ of its direction, each an exact
/// rational point of the unit circle, so the axis is still exactly a unit vector.
pub(super) fn joint_axis(rd: &Reader, joint: Node, what: &str, pi: Var) -> R<V3> {
    let Some(a) = rd.child(joint, "axis") else {
        return Ok([Poly::one(), Poly::zero(), Poly::zero()]);
    };
    let u = rd
        .numbers(a, "xyz", 3, &format!("the <axis> of {what}"))?
        .unwrap_or_else(|| vec![Q::int(1), Q::int(0), Q::int(0)]);
    if let Some(v) = unit_axis(&u) {
        return Ok(v);
    }
    let f: Vec<f64> = u.iter().map(Q::to_f64).collect();
    let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(rd
            .attr_at(
                a,
                "xyz",
                0,
                format!("the axis of {what} is the zero vector"),
            )
            .with_hint("give the direction of the joint axis, e.g. `0 0 1`"));
    }
    let angle = |x: f64| angle_trig(&Poly::constant(Q::from_f64(x)), pi);
    let (ct, st) = angle((f[2] / norm).clamp(-1.0, 1.0).acos());
    let (cp, sp) = angle(f[1].atan2(f[0]));
    Ok([&st * &cp, &st * &sp, ct])
}

/// The exact unit vector of `u`: itself if uᵀu = 1, ±e_k for a non-zero multiple of e_k.
pub(crate) fn unit_axis(u: &[Q]) -> Option<V3> {
    let nz: Vec<usize> = (0..3).filter(|&k| !u[k].is_zero()).collect();
    if nz.len() == 1 {
        let k = nz[0];
        let mut v: V3 = Default::default();
        v[k] = Poly::int(if u[k].is_negative() { -1 } else { 1 });
        return Some(v);
    }
    let n2 = &(&(&u[0] * &u[0]) + &(&u[1] * &u[1])) + &(&u[2] * &u[2]);
    n2.is_one()
        .then(|| std::array::from_fn(|k| Poly::constant(u[k].clone())))
}

pub(super) fn limits(rd: &Reader, jt: &UJoint, what: &str) -> R<Limits> {
    let Some(l) = rd.child(jt.node, "limit") else {
        return Ok(Limits::default());
    };
    let w = format!("the <limit> of {what}");
    let num = |a: &str| rd.number(l, a, &w);
    let (mut lower, mut upper) = (num("lower")?, num("upper")?);
    if jt.kind == Kind::Continuous {
        lower = None;
        upper = None;
    }
    if let (Some(lo), Some(up)) = (&lower, &upper) {
        if up < lo {
            return Err(rd
                .attr_at(l, "upper", 0, format!("upper {up} is below lower {lo} in {w}"))
                .with_hint("`lower` is the smallest allowed joint position and `upper` the largest; swap them"));
        }
    }
    let magnitude = |a: &str| -> R<Option<Poly>> {
        let v = num(a)?;
        if let Some(x) = v.as_ref().filter(|x| x.is_negative()) {
            return Err(rd
                .attr_at(l, a, 0, format!("negative `{a}` {x} in {w}"))
                .with_hint(format!(
                "a `{a}` limit is a magnitude (|q̇| or |τ| at most this): write it without the sign"
            )));
        }
        Ok(v.map(Poly::constant))
    };
    Ok(Limits {
        lower: lower.map(Poly::constant),
        upper: upper.map(Poly::constant),
        velocity: magnitude("velocity")?,
        effort: magnitude("effort")?,
    })
}
