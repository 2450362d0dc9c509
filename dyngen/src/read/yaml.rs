//! The YAML description's [`Robot`], from the parsed schema ([`RawRobot`]) in named steps: the
//! settings that apply to URDF only are refused, the parameters are read (with `--set`
//! overrides), the joint variables created ([`super::joint_variables`], shared with the URDF
//! reader), each link read by a [`LinkReader`], then gravity, base and tool.

use super::raw::{RawLimits, RawLink, RawMotor, RawParam, RawRobot, RawScalar};
use super::{
    classify_angle, inertia, is_reserved, latex_name, mat4, normalise_angle_key,
    parse_gravity_override, parse_with, snap_angle, urdf, vec3, AngleTrig, ConstAngle, Ctx,
    JointKind, JointVar, Keep, Limits, Link, Param, Placement, Robot,
};
use crate::config::Config;
use crate::config::Spell;
use crate::error::Diagnostic;
use crate::poly::{Poly, Var, Q};
use crate::read::expr;
use crate::spatial::Inertial;
use crate::symbols::{Role, Symbols};
use std::collections::HashMap;

type R<T> = std::result::Result<T, Diagnostic>;

pub(super) fn build(ctx: &Ctx, raw: RawRobot, opts: &Config) -> R<Robot> {
    refuse_urdf_settings(ctx, opts)?;
    let mut order = super::SymbolOrder::new();
    let pi = order.pi;
    let params = read_params(ctx, &raw.params, opts, &mut order.symbols, pi)?;
    let joints = joint_labels(ctx, &raw)?;
    let qvars = order.joint_variables(&joints);
    let mut reader = LinkReader {
        ctx,
        robot: &raw.name,
        face: opts.face,
        params: &params,
        pi,
        order,
        angle_keys: HashMap::new(),
        const_angles: Vec::new(),
        warnings: Vec::new(),
        convention: raw.dh,
    };
    let mut links = raw
        .links
        .iter()
        .enumerate()
        .map(|(i, rl)| reader.link(i, rl, qvars[i]))
        .collect::<R<Vec<Link>>>()?;
    for (i, rl) in raw.links.iter().enumerate() {
        if let Some((name, pos)) = &rl.parent {
            links[i].parent = Some(parent_index(ctx, &raw, i, name, *pos)?);
        }
    }
    let LinkReader {
        order,
        const_angles,
        warnings,
        ..
    } = reader;
    let gravity = match &opts.gravity {
        Some(gv) => parse_gravity_override(gv, opts.face, &mut |name: &str| {
            if name == "pi" {
                return Some(Poly::var(pi));
            }
            let p = params.iter().find(|p| p.name == name)?;
            if p.substituted {
                p.value.clone()
            } else {
                Some(Poly::var(p.var))
            }
        })?,
        None => vec3(ctx, &raw.gravity, "`gravity`", &order.symbols, &params)?,
    };
    let frame = |m: &Option<_>, what| {
        m.as_ref()
            .map(|m| mat4(ctx, m, what, &order.symbols, &params))
            .transpose()
    };
    let (base, tool) = (frame(&raw.base, "`base`")?, frame(&raw.tool, "`tool`")?);
    let (symbols, wrench) = order.finish();
    Ok(Robot {
        name: raw.name,
        file: ctx.file.to_string(),
        description: raw.description,
        source: raw.source,
        convention: raw.dh,
        symbols,
        params,
        links,
        gravity,
        warnings,
        base,
        tool,
        const_angles,
        coupled: Vec::new(),
        pi,
        wrench,
        floating: None,
        frames: Vec::new(),
        contacts: Vec::new(),
    })
}

/// `--tip`, `--root` and `--lock` select a URDF chain: an error for a YAML description.
fn refuse_urdf_settings(ctx: &Ctx, opts: &Config) -> R<()> {
    for (setting, given) in [
        (Spell::Tip("LINK"), opts.tip.is_some()),
        (Spell::Root("LINK"), opts.root.is_some()),
        (Spell::Lock("JOINT", "VALUE"), !opts.lock.is_empty()),
        (Spell::Floating, opts.floating),
        (Spell::Frames, !opts.frames.is_empty()),
        (Spell::Contacts, !opts.contacts.is_empty()),
    ] {
        if given {
            return Err(Diagnostic::file(
                ctx.file,
                format!("{} applies to URDF files only; {} is a YAML description", opts.face.spell(setting), ctx.file),
            )
            .with_hint("chain selection, locks, a floating base and named frames are read from URDF files (a YAML description has no base body and no link names): remove the option, or describe the robot in URDF"));
        }
    }
    Ok(())
}

/// The parameters, in declaration order (each value may use earlier parameters), with the
/// `--set` overrides (every one must parse and name a parameter; the last one wins).
fn read_params(
    ctx: &Ctx,
    raw: &[RawParam],
    opts: &Config,
    symbols: &mut Symbols,
    pi: Var,
) -> R<Vec<Param>> {
    let mut params: Vec<Param> = Vec::new();
    for rp in raw {
        if is_reserved(&rp.name) {
            return Err(ctx
                .diag(rp.pos, format!("parameter name `{}` is reserved", rp.name))
                .with_hint("names like c1, s12, q1, qd1, qdd1, h1, pi and sgn… denote model variables; rename the parameter"));
        }
        let set = set_value(opts, &rp.name, &params, pi)?;
        let value = match (&rp.value, set) {
            (_, Some(v)) => Some(v),
            (None, None) => None,
            (Some(s), None) => Some(parse_with(ctx, s, &format!("the value of `{}`", rp.name), symbols, &params).map_err(|d| {
                // A parameter declared further down is not yet known here.
                let later = raw.iter().find(|p| d.message.starts_with(&format!("unknown symbol `{}` ", p.name)));
                match later {
                    Some(p) if p.pos <= rp.pos => d.with_hint(format!("`{}` cannot be defined in terms of itself", p.name)),
                    Some(p) => d.with_hint(format!(
                        "`{}` is declared later, at line {}; a parameter's value may only use parameters declared before it, so move `{}` up",
                        p.name, p.pos.line, p.name
                    )),
                    None => d,
                }
            })?),
        };
        let keep = match &opts.keep {
            Keep::None => false,
            Keep::All => true,
            Keep::Names(n) => n.contains(&rp.name),
        };
        let var = symbols.add_plain(&rp.name, &latex_name(&rp.name), Role::Param);
        let substituted = value.is_some() && !keep;
        params.push(Param {
            name: rp.name.clone(),
            var,
            value,
            substituted,
        });
    }
    if let Some((name, _)) = opts
        .set
        .iter()
        .find(|(n, _)| !raw.iter().any(|p| &p.name == n))
    {
        let names: Vec<&str> = raw.iter().map(|p| p.name.as_str()).collect();
        return Err(Diagnostic::file(
            ctx.file,
            format!(
                "{}: {} has no parameter `{name}`",
                opts.face.spell(Spell::Set(name, "…")),
                ctx.file
            ),
        )
        .with_hint(if names.is_empty() {
            "the description declares no parameters".to_string()
        } else {
            format!("parameters: {}", names.join(", "))
        }));
    }
    Ok(params)
}

/// The last `--set` value of parameter `name`, over π and the parameters before it (every
/// `--set` of it must parse).
fn set_value(opts: &Config, name: &str, params: &[Param], pi: Var) -> R<Option<Poly>> {
    let mut set: Option<Poly> = None;
    for (n, text) in opts.set.iter().filter(|(n, _)| n == name) {
        let mut resolve = |id: &str| -> Option<Poly> {
            if id == "pi" {
                return Some(Poly::var(pi));
            }
            params.iter().find(|p| p.name == id).map(|p| {
                if p.substituted {
                    p.value.clone().unwrap_or_default()
                } else {
                    Poly::var(p.var)
                }
            })
        };
        let v = expr::parse(text, &mut resolve).map_err(|e| {
            opts.face.unparsed_value(
                n,
                text,
                &e.message,
                "give a number or an expression of parameters declared before it",
            )
        })?;
        set = Some(v);
    }
    Ok(set)
}

/// The index of the link named `name` that link `i` (0-based) hangs from: a link written
/// before it.
fn parent_index(ctx: &Ctx, raw: &RawRobot, i: usize, name: &str, pos: crate::Pos) -> R<usize> {
    let shown = crate::error::truncate_text(name);
    match raw
        .links
        .iter()
        .position(|l| l.name.as_deref() == Some(name))
    {
        Some(p) if p < i => Ok(p),
        Some(_) => Err(ctx
            .diag(
                pos,
                format!(
                    "link {} hangs from `{shown}`, which is not written before it",
                    i + 1
                ),
            )
            .with_hint(
                "write a link after the link it hangs from (`parent:` names an earlier link)",
            )),
        None => {
            let names: Vec<String> = raw.links[..i]
                .iter()
                .filter_map(|l| l.name.as_deref().map(crate::error::truncate_text))
                .collect();
            let hint = match names.is_empty() {
                true => "name the links with `name: …` and give `parent:` one of the names written before it".to_string(),
                false => format!("`parent:` names a link written before it: {}", names.join(", ")),
            };
            Err(ctx
                .diag(
                    pos,
                    format!(
                        "link {} hangs from `{shown}`, which is not a link's name",
                        i + 1
                    ),
                )
                .with_hint(hint))
        }
    }
}

/// Each joint's kind and label (`1`, `2`, …); a parameter named like a prismatic joint's
/// displacement `d{k}` is an error.
fn joint_labels(ctx: &Ctx, raw: &RawRobot) -> R<Vec<(JointKind, String)>> {
    raw.links
        .iter()
        .enumerate()
        .map(|(i, rl)| {
            let k = i + 1;
            let name = format!("d{k}");
            if rl.joint == JointKind::Prismatic {
                if let Some(p) = raw.params.iter().find(|p| p.name == name) {
                    return Err(ctx
                        .diag(p.pos, format!("parameter `{name}` clashes with the variable of prismatic joint {k}"))
                        .with_hint(format!("rename the parameter; `{name}` is the joint displacement")));
                }
            }
            Ok((rl.joint, k.to_string()))
        })
        .collect()
}

/// Reads links: their values over the parameters, their constant angles (an angle over free
/// symbols becomes its own (cos, sin) pair, shared by equal angles) and their warnings.
struct LinkReader<'a> {
    ctx: &'a Ctx<'a>,
    robot: &'a str,
    face: crate::config::Face,
    params: &'a [Param],
    pi: Var,
    order: super::SymbolOrder,
    angle_keys: HashMap<Poly, u32>,
    const_angles: Vec<ConstAngle>,
    warnings: Vec<String>,
    convention: super::Convention,
}

impl LinkReader<'_> {
    /// A value of link `k` (`what` names it in messages).
    fn value(&self, s: &RawScalar, what: &str, k: usize) -> R<Poly> {
        parse_with(
            self.ctx,
            s,
            &format!("{what} of link {k}"),
            &self.order.symbols,
            self.params,
        )
    }

    /// The cosine and sine of the angle `label` (`alpha`, `theta`, `phi`, …) of link `k`.
    fn angle(&mut self, s: &RawScalar, label: &str, k: usize) -> R<(Poly, Poly)> {
        let v = self.value(s, &format!("`{label}`"), k)?;
        Ok(match classify_angle(&v, self.pi) {
            AngleTrig::Exact(c, s) => (Poly::int(c), Poly::int(s)),
            AngleTrig::Rational(c, s) => (Poly::constant(c), Poly::constant(s)),
            AngleTrig::Pair(key) => {
                let (key, flip) = normalise_angle_key(key);
                let idx = match self.angle_keys.get(&key) {
                    Some(&i) => i,
                    None => {
                        let idx = self.order.symbols.add_angle(
                            (&format!("c{label}{k}"), &format!("\\cos\\{label}_{{{k}}}")),
                            (&format!("s{label}{k}"), &format!("\\sin\\{label}_{{{k}}}")),
                            Role::ConstAngle,
                        );
                        self.angle_keys.insert(key.clone(), idx);
                        self.const_angles.push(ConstAngle {
                            index: idx,
                            value: key,
                        });
                        idx
                    }
                };
                let s = Poly::var(Var::sin(idx));
                (Poly::var(Var::cos(idx)), if flip { -s } else { s })
            }
        })
    }

    /// Link `i` (0-based) with joint variable `q`.
    fn link(&mut self, i: usize, rl: &RawLink, q: JointVar) -> R<Link> {
        let (ctx, k) = (self.ctx, i + 1);
        let lname = format!("link {k}");
        let (qd, qdd, sgn) = self
            .order
            .symbols
            .add_joint_rates(i, rl.joint == JointKind::Prismatic);
        let a = self.value(&rl.a, "`a`", k)?;
        let placement = self.placement(rl, k)?;
        let limits = match &rl.limits {
            None => Limits::default(),
            Some(l) => self.limits(l, k)?,
        };
        let (cos_alpha, sin_alpha) = self.angle(&rl.alpha, "alpha", k)?;
        let (offset, d, cos_theta, sin_theta) = match q {
            JointVar::Revolute { angle: idx } => {
                let off = snap_angle(&self.value(&rl.theta, "`theta`", k)?, self.pi);
                let d = self.value(&rl.d, "`d`", k)?;
                (off, d, Poly::var(Var::cos(idx)), Poly::var(Var::sin(idx)))
            }
            JointVar::Prismatic { d: dv } => {
                let (ct, st) = self.angle(&rl.theta, "theta", k)?;
                let off = self.value(&rl.d, "`d`", k)?;
                (off, Poly::var(dv), ct, st)
            }
        };
        let mass = self.value(&rl.mass, "`mass`", k)?;
        if let Some(m) = mass.as_constant().filter(Q::is_negative) {
            return Err(ctx
                .diag(
                    ctx.pos_in(&rl.mass, 0),
                    format!(
                        "negative mass {} of {lname}",
                        expr::truncate_text(&m.to_string())
                    ),
                )
                .with_hint("a mass must be zero or positive"));
        }
        let com = vec3(
            ctx,
            &rl.com,
            &format!("`com` of {lname}"),
            &self.order.symbols,
            self.params,
        )?;
        let inertia = inertia(
            ctx,
            &rl.inertia,
            &lname,
            rl.inertia_check,
            mass.as_constant().map(|m| m.to_f64()),
            &self.order.symbols,
            self.params,
            &mut self.warnings,
        )?;
        let (viscous, coulomb) = match &rl.friction {
            None => (None, None),
            Some(f) => (
                f.viscous
                    .as_ref()
                    .map(|s| self.friction(s, "viscous", k))
                    .transpose()?,
                f.coulomb
                    .as_ref()
                    .map(|s| self.friction(s, "coulomb", k))
                    .transpose()?,
            ),
        };
        let motor = rl.motor.as_ref().map(|m| self.motor(m, k)).transpose()?;
        super::budget::check_inertial(
            ctx.file,
            self.robot,
            self.params,
            self.face,
            k,
            &mass,
            &com,
        )?;
        Ok(Link {
            name: rl.name.clone(),
            joint: rl.joint,
            q,
            qd,
            qdd,
            sgn,
            offset,
            a,
            d,
            cos_theta,
            sin_theta,
            cos_alpha,
            sin_alpha,
            inertial: Inertial::from_com(mass, &com, &inertia),
            viscous,
            coulomb,
            motor,
            placement,
            limits,
            parent: k.checked_sub(2),
            joint_name: None,
        })
    }

    /// The joint's placement: DH, or (with `origin` or `axis`) a general one, its rotation
    /// R = Rz(yaw) Ry(pitch) Rx(roll) with each angle exact (or its own (cos, sin) pair) and
    /// an exact unit axis.
    fn placement(&mut self, rl: &RawLink, k: usize) -> R<Placement> {
        if rl.origin.is_none() && rl.axis.is_none() {
            return Ok(Placement::Dh(self.convention));
        }
        let (ctx, lname) = (self.ctx, format!("link {k}"));
        let (xyz, rpy) = match &rl.origin {
            Some(o) => (o.xyz.as_ref(), o.rpy.as_ref()),
            None => (None, None),
        };
        let pos = match xyz {
            Some(v) => vec3(
                ctx,
                v,
                &format!("`origin.xyz` of {lname}"),
                &self.order.symbols,
                self.params,
            )?,
            None => Default::default(),
        };
        let mut rot = crate::spatial::Frame::identity().r;
        if let Some(v) = rpy {
            let mut cs = Vec::with_capacity(3);
            for (s, label) in v.items.iter().zip(["phi", "chi", "psi"]) {
                cs.push(self.angle(s, label, k)?);
            }
            rot = crate::spatial::rpy_rotation(cs.try_into().expect("three angles"));
        }
        let axis = match &rl.axis {
            None => [Poly::zero(), Poly::zero(), Poly::one()],
            Some(v) => {
                let u = vec3(
                    ctx,
                    v,
                    &format!("`axis` of {lname}"),
                    &self.order.symbols,
                    self.params,
                )?;
                let exact = u
                    .iter()
                    .map(|p| p.as_constant())
                    .collect::<Option<Vec<Q>>>();
                let unit = match exact {
                    Some(q) => urdf::unit_axis(&q),
                    None => {
                        let n2: Poly = u.iter().map(|x| x * x).sum();
                        (n2 == Poly::one()).then(|| u.clone())
                    }
                };
                unit.ok_or_else(|| {
                    ctx.diag(v.pos, format!("the `axis` of {lname} is not a unit vector"))
                        .with_hint("dyngen keeps the axis exact: give a vector of length exactly 1 (e.g. `[0, 0, 1]`, `[0, -1, 0]`, `[0.6, 0.8, 0]`) or a multiple of a coordinate axis; for an oblique axis turn the joint frame with `rpy` so that the axis is a coordinate axis")
                })?
            }
        };
        Ok(Placement::General { rot, pos, axis })
    }

    /// The declared limits: `upper` not below `lower`, velocity and effort not negative.
    fn limits(&self, l: &RawLimits, k: usize) -> R<Limits> {
        let (ctx, lname) = (self.ctx, format!("link {k}"));
        let get = |s: &Option<RawScalar>, key: &str| {
            s.as_ref()
                .map(|s| self.value(s, &format!("`limits.{key}`"), k))
                .transpose()
        };
        let limits = Limits {
            lower: get(&l.lower, "lower")?,
            upper: get(&l.upper, "upper")?,
            velocity: get(&l.velocity, "velocity")?,
            effort: get(&l.effort, "effort")?,
        };
        let constant = |p: &Option<Poly>| p.as_ref().and_then(Poly::as_constant);
        if let (Some(lo), Some(hi), Some(at)) =
            (constant(&limits.lower), constant(&limits.upper), &l.upper)
        {
            if hi < lo {
                return Err(ctx
                    .diag(
                        ctx.pos_in(at, 0),
                        format!(
                            "`limits` of {lname}: upper {} is below lower {}",
                            hi.to_f64(),
                            lo.to_f64()
                        ),
                    )
                    .with_hint("`lower` is the smallest allowed joint position and `upper` the largest; swap them"));
            }
        }
        for (key, value, raw) in [
            ("velocity", &limits.velocity, &l.velocity),
            ("effort", &limits.effort, &l.effort),
        ] {
            if let (Some(x), Some(at)) = (constant(value), raw) {
                if x.is_negative() {
                    return Err(ctx
                        .diag(
                            ctx.pos_in(at, 0),
                            format!("negative `{key}` limit {} of {lname}", x.to_f64()),
                        )
                        .with_hint(format!("a `{key}` limit is a magnitude (|q̇| or |τ| at most this): write it without the sign")));
                }
            }
        }
        Ok(limits)
    }

    /// A friction coefficient: a loss, so not negative (that would feed energy into the joint).
    fn friction(&self, s: &RawScalar, key: &str, k: usize) -> R<Poly> {
        let ctx = self.ctx;
        let v = self.value(s, &format!("`friction.{key}`"), k)?;
        match v.as_constant() {
            Some(c) if c.is_negative() => Err(ctx
                .diag(
                    ctx.pos_in(s, 0),
                    format!(
                        "negative {key} friction {} of link {k}",
                        expr::truncate_text(&c.to_string())
                    ),
                )
                .with_hint(format!(
                    "a friction coefficient must be zero or positive (the `{key}` torque \
                     opposes the motion by itself)"
                ))),
            _ => Ok(v),
        }
    }

    /// The rotor inertia (not negative) and gear ratio (not 0; 1 by default).
    fn motor(&self, m: &RawMotor, k: usize) -> R<(Poly, Poly)> {
        let ctx = self.ctx;
        let im = self.value(&m.inertia, "`motor.inertia`", k)?;
        if im.as_constant().is_some_and(|c| c.is_negative()) {
            return Err(ctx
                .diag(
                    ctx.pos_in(&m.inertia, 0),
                    format!("negative rotor inertia of link {k}"),
                )
                .with_hint("a rotor inertia must be zero or positive"));
        }
        let kr = match &m.gear_ratio {
            Some(s) => {
                let kr = self.value(s, "`motor.gear_ratio`", k)?;
                if kr.is_zero() {
                    return Err(ctx
                        .diag(
                            ctx.pos_in(s, 0),
                            format!("gear ratio 0 for the motor of link {k}"),
                        )
                        .with_hint("the gear ratio k_r is rotor angle over joint angle and is never 0 (1 for a direct drive); to leave the rotor out, remove `motor`"));
                }
                kr
            }
            None => Poly::one(),
        };
        Ok((im, kr))
    }
}
