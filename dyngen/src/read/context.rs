//! What the YAML and URDF readers share: the parse context of a file (its lines, for
//! positions), expression, vector, matrix and inertia readers, the order of the symbols a
//! reader creates, reserved names and LaTeX names.

use super::{rotation_conditions, TensorCheck};
use crate::config::{Face, Spell};
use crate::error::{Diagnostic, Pos};
use crate::poly::{Poly, Var, Q};
use crate::read::expr::{self, ParseError};
use crate::read::raw::{RawInertia, RawMatrix, RawScalar, RawVec};
use crate::robot::{JointKind, JointVar, Param};
use crate::spatial::Mat4;
use crate::symbols::{Role, Symbols};
use std::collections::BTreeSet;

pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a str,
    pub(crate) lines: Vec<&'a str>,
}

impl Ctx<'_> {
    /// Position of byte `offset` of a scalar's value in the source.
    ///
    /// Walks the source from the scalar's start alongside the value, so that a leading quote,
    /// escape sequences (`\t`, `\x41`), doubled single quotes and line breaks folded into the
    /// value (an expression continued on the next line) are accounted for. Where the two do not
    /// line up (e.g. an alias, whose value is written elsewhere) the scalar's start is returned.
    pub(crate) fn pos_in(&self, s: &RawScalar, offset: usize) -> Pos {
        let start = s.pos;
        let chars_of = |li: usize| self.lines.get(li).map(|l| l.chars().collect::<Vec<char>>());
        let (Some(mut li), Some(mut ci)) = (
            (start.line as usize).checked_sub(1),
            (start.col as usize).checked_sub(1),
        ) else {
            return start;
        };
        let Some(mut line) = chars_of(li) else {
            return start;
        };
        let quote = match line.get(ci) {
            Some(&q @ ('"' | '\'')) => {
                ci += 1;
                Some(q)
            }
            _ => None,
        };
        // The value's characters up to the one at `offset`, whose source position is wanted.
        let mut value = s
            .text
            .char_indices()
            .take_while(|&(b, _)| b <= offset)
            .peekable();
        while let Some(&(b, c)) = value.peek() {
            let here = Pos::new((li + 1) as u32, (ci + 1) as u32);
            // How many source characters the value's character `c` takes, once found.
            let width = match line.get(ci).copied() {
                Some('\\') if quote == Some('"') => match line.get(ci + 1) {
                    // An escaped line break adds nothing to the value.
                    None => {
                        li += 1;
                        let Some(next) = chars_of(li) else {
                            return start;
                        };
                        line = next;
                        ci = line.iter().take_while(|x| matches!(x, ' ' | '\t')).count();
                        continue;
                    }
                    Some('x') => 4,
                    Some('u') => 6,
                    Some('U') => 10,
                    Some(_) => 2,
                },
                Some('\'') if quote == Some('\'') && line.get(ci + 1) == Some(&'\'') => 2,
                Some(x) if x == c => 1,
                None | Some(' ' | '\t') => {
                    // A line break, with the blanks around it, folded into the value.
                    loop {
                        ci += line[ci.min(line.len())..]
                            .iter()
                            .take_while(|x| matches!(x, ' ' | '\t'))
                            .count();
                        if ci < line.len() {
                            break;
                        }
                        li += 1;
                        let Some(next) = chars_of(li) else {
                            return start;
                        };
                        line = next;
                        ci = 0;
                    }
                    if !c.is_whitespace() {
                        continue;
                    }
                    0
                }
                Some(_) if c.is_whitespace() => 0,
                Some(_) => return start,
            };
            if b == offset {
                return here;
            }
            ci += width;
            value.next();
        }
        Pos::new((li + 1) as u32, (ci + 1) as u32)
    }

    pub(crate) fn diag(&self, pos: Pos, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, pos, msg)
    }

    pub(crate) fn parse_err(&self, s: &RawScalar, what: &str, e: ParseError) -> Diagnostic {
        let mut d = self.diag(self.pos_in(s, e.offset), format!("{} in {what}", e.message));
        if e.message.starts_with("unknown symbol") {
            let name = e
                .message
                .trim_start_matches("unknown symbol `")
                .trim_end_matches('`');
            d = d.with_hint(if is_reserved(name) {
                format!("`{name}` names a model variable (joint angle, velocity, sign, wrench), which a description cannot use; the joint variable is added to `theta` (revolute) or `d` (prismatic) by itself")
            } else {
                format!("declare it under `params:` (`{name}: ~` for a free symbol, or `{name}: VALUE`)")
            });
        } else {
            d = d.with_hint(e.hint.unwrap_or_else(|| {
                "expressions are polynomials: numbers, parameters, `pi`, + - *, / by a non-zero number, ^ by a whole number, and parentheses".to_string()
            }));
        }
        d
    }
}

pub(crate) fn is_reserved(name: &str) -> bool {
    let digits_after = |p: &str| {
        name.strip_prefix(p)
            .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit() || b == b'_'))
    };
    name == "pi"
        || name == "deg"
        || digits_after("c")
        || digits_after("s")
        || digits_after("q")
        || digits_after("qd")
        || digits_after("qdd")
        || digits_after("h")
        || name.starts_with("sgn")
}

/// The symbols of a robot being read, created in the one order both readers follow (so that
/// the same chain gets the same symbols from YAML and URDF): π ([`SymbolOrder::new`]), the
/// parameters, the joint variables ([`SymbolOrder::joint_variables`]), per link q̇, q̈ and
/// sgn q̇ as the links are read, and the contact wrench last ([`SymbolOrder::finish`]).
pub(crate) struct SymbolOrder {
    /// The table so far.
    pub symbols: Symbols,
    /// The symbol π.
    pub pi: Var,
}

impl SymbolOrder {
    /// A table holding π.
    pub fn new() -> SymbolOrder {
        let mut symbols = Symbols::new();
        let pi = symbols.add_plain("pi", "\\pi", Role::Param);
        SymbolOrder { symbols, pi }
    }

    /// The joint variables of a chain, in chain order: for joint i labelled k, the angle
    /// `c{k}`, `s{k}` of a revolute joint or the displacement `d{k}` of a prismatic one.
    pub fn joint_variables(&mut self, joints: &[(JointKind, String)]) -> Vec<JointVar> {
        let symbols = &mut self.symbols;
        joints
            .iter()
            .enumerate()
            .map(|(i, (kind, k))| match kind {
                JointKind::Revolute => JointVar::Revolute {
                    angle: symbols.add_angle(
                        (&format!("c{k}"), &format!("c_{{{k}}}")),
                        (&format!("s{k}"), &format!("s_{{{k}}}")),
                        Role::JointAngle(i),
                    ),
                },
                JointKind::Prismatic => JointVar::Prismatic {
                    d: symbols.add_plain(
                        &format!("d{k}"),
                        &format!("d_{{{k}}}"),
                        Role::JointDisp(i),
                    ),
                },
            })
            .collect()
    }

    /// The finished table, with the contact wrench h = (f, μ) added last.
    pub fn finish(mut self) -> (Symbols, [Var; 6]) {
        let wrench = self.symbols.add_wrench();
        (self.symbols, wrench)
    }
}

/// The gravity vector of `Config::gravity`, each component parsed over `resolve`.
pub(crate) fn parse_gravity_override(
    gv: &[String; 3],
    face: Face,
    resolve: &mut dyn FnMut(&str) -> Option<Poly>,
) -> std::result::Result<[Poly; 3], Diagnostic> {
    let mut out: [Poly; 3] = Default::default();
    for (k, text) in gv.iter().enumerate() {
        out[k] = expr::parse(text, resolve).map_err(|e| {
            Diagnostic::file(
                face.origin(Spell::Gravity("")),
                format!(
                    "gravity component {} `{text}`: {}",
                    ["x", "y", "z"][k],
                    e.message
                ),
            )
            .with_hint(format!("give g0 in the world frame as three numbers or expressions over the description's parameters, e.g. {}", face.spell(Spell::Gravity("0, 0, -9.81"))))
        })?;
    }
    Ok(out)
}

/// m·r and the inertia about the frame origin, I_O = I_C + m (rᵀr 1 − r rᵀ).
pub(crate) fn latex_name(name: &str) -> String {
    // m1 → m_{1}, I2 → I_{2}, l1 → l_{1}; keep anything else verbatim (underscores escaped).
    let split = name
        .find(|c: char| c.is_ascii_digit())
        .unwrap_or(name.len());
    let (head, tail) = name.split_at(split);
    let head = head.replace('_', "\\_");
    if !tail.is_empty() && tail.bytes().all(|b| b.is_ascii_digit()) && !head.is_empty() {
        let greek = [
            "alpha", "beta", "gamma", "delta", "theta", "mu", "rho", "tau", "omega", "lambda",
        ];
        let h = if greek.contains(&head.as_str()) {
            format!("\\{head}")
        } else {
            head
        };
        format!("{h}_{{{tail}}}")
    } else {
        let t = format!("{head}{}", tail.replace('_', "\\_"));
        if t.chars().count() > 1 {
            format!("\\mathit{{{t}}}")
        } else {
            t
        }
    }
}

pub(crate) fn parse_with(
    ctx: &Ctx,
    s: &RawScalar,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<Poly, Diagnostic> {
    let mut resolve = |name: &str| -> Option<Poly> {
        if name == "pi" {
            return symbols.lookup("pi").map(Poly::var);
        }
        let p = params.iter().find(|p| p.name == name)?;
        if p.substituted {
            p.value.clone()
        } else {
            Some(Poly::var(p.var))
        }
    };
    let v = expr::parse(&s.text, &mut resolve).map_err(|e| ctx.parse_err(s, what, e))?;
    // Exact values are folded to the scalar type for evaluation and code generation; one
    // that has no finite f64 would become inf/NaN there (or an invalid literal).
    if v.terms().iter().any(|(_, c)| !c.to_f64().is_finite()) {
        return Err(ctx
            .diag(
                ctx.pos_in(s, 0),
                format!(
                    "{what}: `{}` is too large for a 64-bit float",
                    expr::truncate_text(s.text.trim())
                ),
            )
            .with_hint("give the value in SI units (kg, m, kg·m², N·m·s/rad); its magnitude must be below about 1.8e308"));
    }
    // A non-zero value that rounds to zero (or to a subnormal, losing its digits) would
    // silently drop out of the numeric model.
    if v.terms()
        .iter()
        .any(|(_, c)| !c.is_zero() && c.to_f64().abs() < f64::MIN_POSITIVE)
    {
        return Err(ctx
            .diag(
                ctx.pos_in(s, 0),
                format!(
                    "{what}: `{}` is too small for a 64-bit float (it would be rounded to zero)",
                    expr::truncate_text(s.text.trim())
                ),
            )
            .with_hint("give the value in SI units (kg, m, kg·m², N·m·s/rad); a non-zero magnitude must be above about 2.2e-308, or write 0"));
    }
    Ok(v)
}

pub(crate) fn vec3(
    ctx: &Ctx,
    v: &RawVec,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<[Poly; 3], Diagnostic> {
    if v.items.len() != 3 {
        return Err(ctx
            .diag(
                v.pos,
                format!("{what} has {} entries, expected 3", v.items.len()),
            )
            .with_hint("write a vector of three values, e.g. `[0, 0, 0]`"));
    }
    let mut out: [Poly; 3] = Default::default();
    for (o, s) in out.iter_mut().zip(&v.items) {
        *o = parse_with(ctx, s, what, symbols, params)?;
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn inertia(
    ctx: &Ctx,
    ri: &RawInertia,
    lname: &str,
    check: bool,
    mass: Option<f64>,
    symbols: &Symbols,
    params: &[Param],
    warnings: &mut Vec<String>,
) -> std::result::Result<[[Poly; 3]; 3], Diagnostic> {
    let what = format!("`inertia` of {lname}");
    let (mut m, pos): ([[Poly; 3]; 3], Pos) = match ri {
        RawInertia::Six(v) => {
            if v.items.len() != 6 {
                return Err(ctx
                    .diag(
                        v.pos,
                        format!("{what} has {} entries, expected 6", v.items.len()),
                    )
                    .with_hint("write [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3x3 matrix"));
            }
            let e: Vec<Poly> = v
                .items
                .iter()
                .map(|s| parse_with(ctx, s, &what, symbols, params))
                .collect::<std::result::Result<_, _>>()?;
            let [xx, yy, zz, xy, yz, xz] = <[Poly; 6]>::try_from(e).expect("six entries");
            (
                [
                    [xx, xy.clone(), xz.clone()],
                    [xy, yy, yz.clone()],
                    [xz, yz, zz],
                ],
                v.pos,
            )
        }
        RawInertia::Matrix(mt) => {
            let m = mat3(ctx, mt, &what, symbols, params)?;
            for i in 0..3 {
                for j in 0..i {
                    if m[i][j] != m[j][i] {
                        return Err(ctx
                            .diag(
                                mt.rows[i][j].pos,
                                format!(
                                    "{what} is not symmetric (entry {},{} differs from {},{})",
                                    i + 1,
                                    j + 1,
                                    j + 1,
                                    i + 1
                                ),
                            )
                            .with_hint("an inertia tensor is symmetric"));
                    }
                }
            }
            (m, mt.pos)
        }
    };
    // Numeric tensors must be physically valid: positive semi-definite up to round-off (an
    // error otherwise); a tensor breaking the triangle inequality is only a warning, since
    // the course's planar links and much published data are such tensors.
    let num: Option<Vec<f64>> = m
        .iter()
        .flatten()
        .map(|p| p.as_constant().map(|q| q.to_f64()))
        .collect();
    if let Some(v) = num.filter(|_| check) {
        let f: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| v[3 * a + b]));
        let checked = TensorCheck::of(&f, mass.unwrap_or(0.0)).map_err(|ev| {
            ctx.diag(pos, format!("{what} is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})", ev[0], ev[1], ev[2]))
                .with_hint("check the signs of the products of inertia: the entries are the tensor's (Ixy = −∫xy dm); `inertia_check: false` on the link accepts published data as they are")
        })?;
        let at = format!("{}:{}:{}", ctx.file, pos.line, pos.col);
        if checked.clamp > 0.0 {
            let shift = Poly::constant(Q::from_f64(checked.clamp));
            for (k, row) in m.iter_mut().enumerate() {
                row[k] = &row[k] + &shift;
            }
            warnings.push(checked.clamp_warning(&at, &what));
        }
        if checked.breaks_triangle() {
            let ev = checked.moments;
            warnings.push(format!(
                "{at}: {what} breaks the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e} (no rigid body has these moments; accepted as given; check the values, which are about the centre of mass, or add `inertia_check: false` to the link to silence this)",
                ev[0], ev[1], ev[2]
            ));
        }
    }
    Ok(m)
}

pub(crate) fn mat3(
    ctx: &Ctx,
    m: &RawMatrix,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<[[Poly; 3]; 3], Diagnostic> {
    if m.rows.len() != 3 || m.rows.iter().any(|r| r.len() != 3) {
        return Err(ctx
            .diag(m.pos, format!("{what} is {}, expected 3x3", shape(m)))
            .with_hint("write three rows of three values"));
    }
    let mut out: [[Poly; 3]; 3] = Default::default();
    for (i, row) in m.rows.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            out[i][j] = parse_with(ctx, s, what, symbols, params)?;
        }
    }
    Ok(out)
}

pub(crate) fn shape(m: &RawMatrix) -> String {
    let cols: BTreeSet<usize> = m.rows.iter().map(|r| r.len()).collect();
    match cols.len() {
        1 => format!(
            "{}x{}",
            m.rows.len(),
            cols.iter().next().copied().unwrap_or(0)
        ),
        _ => format!("{} rows of unequal length", m.rows.len()),
    }
}

pub(crate) fn mat4(
    ctx: &Ctx,
    m: &RawMatrix,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<Mat4, Diagnostic> {
    if m.rows.len() != 4 || m.rows.iter().any(|r| r.len() != 4) {
        return Err(ctx
            .diag(m.pos, format!("{what} is {}, expected 4x4", shape(m)))
            .with_hint("write a homogeneous transform: four rows of four values, the last row [0, 0, 0, 1]"));
    }
    let mut out: Mat4 = Default::default();
    for (i, row) in m.rows.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            out[i][j] = parse_with(ctx, s, what, symbols, params)?;
        }
    }
    let last = [Poly::zero(), Poly::zero(), Poly::zero(), Poly::one()];
    if out[3] != last {
        return Err(ctx
            .diag(
                m.rows[3][0].pos,
                format!("the last row of {what} is not [0, 0, 0, 1]"),
            )
            .with_hint("a homogeneous transform ends with the row [0, 0, 0, 1]"));
    }
    // A numeric rotation part must be orthonormal.
    let num: Option<Vec<f64>> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| out[i][j].as_constant().map(|q| q.to_f64()))
        .collect();
    if let Some(v) = num {
        let r = |i: usize, j: usize| v[3 * i + j];
        // The largest entry of |R Rᵀ − I|, and det R.
        let err = (0..9)
            .map(|k| {
                let (i, j) = (k / 3, k % 3);
                let dot: f64 = (0..3).map(|l| r(i, l) * r(j, l)).sum();
                (dot - if i == j { 1.0 } else { 0.0 }).abs()
            })
            .fold(0.0, f64::max);
        let det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1))
            - r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0))
            + r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
        if err > 1e-6 || det < 0.0 {
            return Err(ctx
                .diag(m.pos, format!("the rotation part of {what} is not a rotation (|R Rᵀ − I| = {err:.2e}, det R = {det:.4})"))
                .with_hint("the upper-left 3x3 block must be orthonormal with determinant +1"));
        }
    } else {
        // Symbolic entries: R Rᵀ = I and det R = 1 are checked exactly, as polynomials. One
        // that fails whatever the symbols' values (a non-zero constant) is an error; one
        // that holds only for some values cannot be decided here and is returned by
        // `Robot::unchecked_conditions`, for the caller to show.
        for c in rotation_conditions(&out) {
            if let Some(v) = c.value.as_constant() {
                return Err(ctx
                    .diag(
                        m.pos,
                        format!(
                            "the rotation part of {what} is not a rotation: {} is {} (it must be {}) whatever the values of its symbols",
                            c.what,
                            expr::truncate_text(&(&v + &c.want).to_string()),
                            c.want
                        ),
                    )
                    .with_hint("the upper-left 3x3 block must be orthonormal with determinant +1: every row of unit length, the rows orthogonal"));
            }
        }
    }
    Ok(out)
}
