//! The walk over the node tree that builds the raw structs, checking keys, types and sizes.
//!
//! One file: the walk over the YAML node tree, one function per key of the description, sharing
//! the walker's checks of keys, types and sizes.

use super::suggest::*;
use super::tree::*;
use super::*;
use crate::error::{Diagnostic, Pos};

/// A mapping being read: its entries, checked for unknown and duplicate keys.
pub(super) struct Fields<'n> {
    pub(super) entries: Vec<(String, &'n Node, &'n Node)>,
}

impl Fields<'_> {
    fn get(&self, key: &str) -> Option<&Node> {
        self.entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, _, v)| *v)
    }
}

/// Walks the node tree and builds the raw structs.
pub(super) struct Walker<'f> {
    pub(super) file: &'f str,
    pub(super) src: &'f str,
}

impl Walker<'_> {
    fn err(&self, pos: Pos, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, pos, msg)
    }

    /// The name of a mapping key.
    fn key_name(&self, key: &Node, ctx: &str) -> Result<String, Diagnostic> {
        match &key.kind {
            Kind::Str(s) | Kind::Num(s) | Kind::Bool(s) => Ok(s.clone()),
            Kind::Null => Err(self
                .err(key.pos, format!("empty key {ctx}"))
                .with_hint("every entry needs a name before its `:`")),
            Kind::Seq(_) | Kind::Map(_) => Err(self
                .err(
                    key.pos,
                    format!("a {} used as a key {ctx}", describe_kind(key)),
                )
                .with_hint("keys must be plain names such as `mass`")),
        }
    }

    /// An optional mapping `name` of link `number` (`origin`, `limits`, `friction`, `motor`):
    /// `None` when it is null, its fields checked against `valid` otherwise, an error naming
    /// `hint` when it is not a mapping.
    fn section<'n>(
        &self,
        node: &'n Node,
        name: &str,
        number: usize,
        (valid, synonyms): (&[&str], &[(&str, &str)]),
        hint: &str,
    ) -> Result<Option<Fields<'n>>, Diagnostic> {
        let map = match &node.kind {
            Kind::Null => return Ok(None),
            Kind::Map(m) => m,
            _ => {
                return Err(self.wrong_type(
                    node,
                    "a mapping",
                    &format!("`{name}` in link {number}"),
                    hint,
                ))
            }
        };
        let ctx = format!("in `{name}` of link {number}");
        self.fields(map, valid, synonyms, &ctx).map(Some)
    }

    /// The expression at `key` of a section of link `number` ([`Walker::section`]), if given.
    fn section_expr(
        &self,
        fields: &Fields,
        key: &str,
        name: &str,
        number: usize,
    ) -> Result<Option<RawScalar>, Diagnostic> {
        fields
            .get(key)
            .map(|v| self.expr(v, &format!("`{key}` in `{name}` of link {number}")))
            .transpose()
    }

    /// Reads a mapping's keys: rejects unknown and duplicate keys (in document order).
    fn fields<'n>(
        &self,
        map: &'n [(Node, Node)],
        valid: &[&str],
        synonyms: &[(&str, &str)],
        ctx: &str,
    ) -> Result<Fields<'n>, Diagnostic> {
        let mut entries: Vec<(String, &Node, &Node)> = Vec::with_capacity(map.len());
        for (k, v) in map {
            let name = self.key_name(k, ctx)?;
            if !valid.contains(&name.as_str()) {
                let list = valid
                    .iter()
                    .map(|v| format!("`{v}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                let mut hint = format!("valid keys {ctx}: {list}");
                if let Some(s) = suggest(&name, valid, synonyms) {
                    hint.push_str(&format!("; did you mean `{s}`?"));
                }
                return Err(self
                    .err(k.pos, format!("unknown key `{}` {ctx}", shorten(&name)))
                    .with_hint(hint));
            }
            if let Some((_, first, _)) = entries.iter().find(|(n, _, _)| *n == name) {
                return Err(self
                    .err(k.pos, format!("duplicate key `{name}` {ctx}"))
                    .with_hint(format!(
                        "`{name}` is already given at line {}; keep only one",
                        first.pos.line
                    )));
            }
            entries.push((name, k, v));
        }
        Ok(Fields { entries })
    }

    fn missing(&self, pos: Pos, key: &str, ctx: &str, example: &str) -> Diagnostic {
        self.err(pos, format!("missing key `{key}` {ctx}"))
            .with_hint(format!("add a line such as `{example}`"))
    }

    fn wrong_type(&self, node: &Node, expected: &str, what: &str, hint: &str) -> Diagnostic {
        self.err(
            node.pos,
            format!("expected {expected} for {what}, found {}", node.describe()),
        )
        .with_hint(hint)
    }

    /// An expression: a number or a non-empty string.
    fn expr(&self, node: &Node, what: &str) -> Result<RawScalar, Diagnostic> {
        match &node.kind {
            Kind::Num(t) => Ok(RawScalar {
                text: t.clone(),
                pos: node.pos,
            }),
            Kind::Str(s) if !s.trim().is_empty() => Ok(RawScalar {
                text: s.clone(),
                pos: node.pos,
            }),
            Kind::Str(_) => Err(self
                .err(node.pos, format!("empty expression for {what}"))
                .with_hint(EXPR_HINT)),
            _ => Err(self.wrong_type(
                node,
                "an expression (a number or a string)",
                what,
                EXPR_HINT,
            )),
        }
    }

    /// Free text (description, names): any scalar but null, a list or a mapping.
    fn text(&self, node: &Node, what: &str) -> Result<Option<String>, Diagnostic> {
        match &node.kind {
            Kind::Null => Ok(None),
            Kind::Str(s) | Kind::Num(s) | Kind::Bool(s) => Ok(Some(s.clone())),
            _ => Err(self.wrong_type(node, "text", what, "write it on one line, quoted if needed")),
        }
    }

    /// A list of exactly `n` expressions.
    fn vector(
        &self,
        node: &Node,
        n: usize,
        what: &str,
        example: &str,
    ) -> Result<RawVec, Diagnostic> {
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                &format!("a list of {n} expressions"),
                what,
                &format!("write it as `{example}`"),
            ));
        };
        if items.len() != n {
            return Err(self
                .err(
                    node.pos,
                    format!(
                        "{what} has {} {}, expected {n}",
                        items.len(),
                        entries(items.len())
                    ),
                )
                .with_hint(format!("write it as `{example}`")));
        }
        let items = items
            .iter()
            .enumerate()
            .map(|(i, item)| self.expr(item, &format!("entry {} of {what}", i + 1)))
            .collect::<Result<_, _>>()?;
        Ok(RawVec {
            items,
            pos: node.pos,
        })
    }

    /// A list of `rows` lists of `cols` expressions each.
    fn matrix(
        &self,
        node: &Node,
        rows: usize,
        cols: usize,
        what: &str,
        example: &str,
    ) -> Result<RawMatrix, Diagnostic> {
        let hint = format!("write it as {rows} rows of {cols}, e.g. `{example}`");
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                &format!("a {rows}x{cols} matrix (a list of {rows} rows)"),
                what,
                &hint,
            ));
        };
        if items.len() != rows {
            let found = items.len();
            let row_word = if found == 1 { "row" } else { "rows" };
            return Err(self
                .err(
                    node.pos,
                    format!("{what} has {found} {row_word}, expected {rows}"),
                )
                .with_hint(hint));
        }
        let mut out = Vec::with_capacity(rows);
        for (r, row) in items.iter().enumerate() {
            let row_what = format!("row {} of {what}", r + 1);
            let Kind::Seq(entries_) = &row.kind else {
                return Err(self.wrong_type(
                    row,
                    &format!("a list of {cols} expressions"),
                    &row_what,
                    &hint,
                ));
            };
            if entries_.len() != cols {
                return Err(self
                    .err(
                        row.pos,
                        format!(
                            "{row_what} has {} {}, expected {cols}",
                            entries_.len(),
                            entries(entries_.len())
                        ),
                    )
                    .with_hint(hint));
            }
            let row_items = entries_
                .iter()
                .enumerate()
                .map(|(c, e)| self.expr(e, &format!("row {}, column {} of {what}", r + 1, c + 1)))
                .collect::<Result<Vec<_>, _>>()?;
            out.push(row_items);
        }
        Ok(RawMatrix {
            rows: out,
            pos: node.pos,
        })
    }

    pub(super) fn robot(&self, root: &Node) -> Result<RawRobot, Diagnostic> {
        let map = match &root.kind {
            Kind::Map(m) => m,
            Kind::Null => {
                return Err(self
                    .err(Pos::new(1, 1), "the robot description is empty")
                    .with_hint(
                        "start with `name:`, `dh:`, `gravity:` and `links:`; see the examples in \
                         `robots/`",
                    ))
            }
            _ => {
                return Err(self
                    .err(
                        root.pos,
                        format!(
                            "expected a mapping of keys (`name:`, `dh:`, `links:`, ...) at the \
                             top level, found {}",
                            root.describe()
                        ),
                    )
                    .with_hint("a robot description starts with lines such as `name: planar2`"))
            }
        };
        let ctx = "at the top level";
        let fields = self.fields(map, TOP_KEYS, TOP_SYNONYMS, ctx)?;

        let mut name = None;
        let mut description = None;
        let mut source = None;
        let mut dh = None;
        let mut gravity = None;
        let mut params = Vec::new();
        let mut links = None;
        let mut base = None;
        let mut tool = None;
        for (key, _, value) in &fields.entries {
            match key.as_str() {
                "name" => name = Some(self.robot_name(value)?),
                "description" => description = self.text(value, "`description`")?,
                "source" => source = self.text(value, "`source`")?,
                "dh" => dh = Some(self.convention(value)?),
                "gravity" => gravity = Some(self.vector(value, 3, "`gravity`", "[0, 0, -g]")?),
                "params" => params = self.params(value)?,
                "links" => links = Some(self.links(value)?),
                "base" => base = self.transform(value, "`base`")?,
                "tool" => tool = self.transform(value, "`tool`")?,
                _ => unreachable!("keys are checked by `fields`"),
            }
        }
        let at = root.pos;
        let (name, name_pos) =
            name.ok_or_else(|| self.missing(at, "name", ctx, "name: planar2"))?;
        let gravity =
            gravity.ok_or_else(|| self.missing(at, "gravity", ctx, "gravity: [0, 0, -9.81]"))?;
        let links: Vec<RawLink> = links.ok_or_else(|| {
            self.missing(at, "links", ctx, "links:")
                .with_hint("add a `links:` list with one entry per joint, from the base out")
        })?;
        // `dh:` is needed only by links given as DH rows.
        let all_general = links.iter().all(|l| l.origin.is_some() || l.axis.is_some());
        let dh = match dh {
            Some(d) => d,
            None if all_general => Convention::Modified,
            None => {
                return Err(self
                    .missing(at, "dh", ctx, "dh: standard")
                    .with_hint("add `dh: standard` (classic DH) or `dh: modified` (Craig's)"))
            }
        };
        Ok(RawRobot {
            name,
            name_pos,
            description,
            source,
            dh,
            gravity,
            params,
            links,
            base,
            tool,
        })
    }

    fn robot_name(&self, node: &Node) -> Result<(String, Pos), Diagnostic> {
        let hint = "use letters, digits and `_`, not starting with a digit, e.g. `puma560`";
        let Some(text) = node.scalar_text() else {
            return Err(self.wrong_type(node, "a name", "`name`", hint));
        };
        if !is_identifier(text) {
            return Err(self
                .err(
                    node.pos,
                    format!("robot name `{}` is not an identifier", shorten(text)),
                )
                .with_hint(hint));
        }
        Ok((text.to_owned(), node.pos))
    }

    fn convention(&self, node: &Node) -> Result<Convention, Diagnostic> {
        let hint = "use `dh: standard` (classic Denavit-Hartenberg, frame i at the distal end of \
                    link i) or `dh: modified` (Craig's convention, frame i at the proximal end)";
        match node.scalar_text() {
            Some("standard") => Ok(Convention::Standard),
            Some("modified") => Ok(Convention::Modified),
            Some(other) => Err(self
                .err(
                    node.pos,
                    format!("unknown DH convention `{}` for `dh`", shorten(other)),
                )
                .with_hint(hint)),
            None => Err(self.wrong_type(node, "`standard` or `modified`", "`dh`", hint)),
        }
    }

    fn params(&self, node: &Node) -> Result<Vec<RawParam>, Diagnostic> {
        let map =
            match &node.kind {
                Kind::Null => return Ok(Vec::new()),
                Kind::Map(m) => m,
                _ => return Err(self.wrong_type(
                    node,
                    "a mapping of parameter names to values",
                    "`params`",
                    "write one parameter per line, e.g. `g: 9.81`, or `m1: ~` for a free symbol",
                )),
            };
        let mut out: Vec<RawParam> = Vec::with_capacity(map.len());
        for (k, v) in map {
            let name = self.key_name(k, "in `params`")?;
            if !is_identifier(&name) {
                return Err(self
                    .err(
                        k.pos,
                        format!("parameter name `{}` is not an identifier", shorten(&name)),
                    )
                    .with_hint("use letters, digits and `_`, not starting with a digit"));
            }
            if crate::symbols::NOT_IDENTIFIERS.contains(&name.as_str()) {
                return Err(self
                    .err(
                        k.pos,
                        format!(
                            "parameter name `{name}` cannot name a field of the generated \
                             `Params`: `self`, `Self`, `super`, `crate` and `_` are not Rust \
                             identifiers, not even raw ones"
                        ),
                    )
                    .with_hint(
                        "rename the parameter (any other name of letters, digits and `_`)",
                    ));
            }
            if let Some(first) = out.iter().find(|p| p.name == name) {
                return Err(self
                    .err(k.pos, format!("duplicate parameter `{name}`"))
                    .with_hint(format!(
                        "`{name}` is already declared at line {}; keep only one",
                        first.pos.line
                    )));
            }
            let value = match v.kind {
                Kind::Null => None,
                _ => Some(self.expr(v, &format!("parameter `{name}`")).map_err(|d| {
                    d.with_hint("give a number, an expression of other parameters, or `~` to leave it a free symbol")
                })?),
            };
            out.push(RawParam {
                name,
                value,
                pos: k.pos,
            });
        }
        Ok(out)
    }

    fn transform(&self, node: &Node, what: &str) -> Result<Option<RawMatrix>, Diagnostic> {
        if let Kind::Null = node.kind {
            return Ok(None);
        }
        let example = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
        self.matrix(node, 4, 4, what, example).map(Some)
    }

    fn links(&self, node: &Node) -> Result<Vec<RawLink>, Diagnostic> {
        let hint = "give one entry per joint, from the base out, e.g. `- {joint: revolute, a: a1, \
                    alpha: 0, d: 0, theta: 0, mass: m1, com: [0, 0, 0], inertia: [0, 0, I1, 0, \
                    0, 0]}`";
        let items = match &node.kind {
            Kind::Seq(items) => items,
            Kind::Null => return Err(self.err(node.pos, "`links` is empty").with_hint(hint)),
            _ => return Err(self.wrong_type(node, "a list of links", "`links`", hint)),
        };
        if items.is_empty() {
            return Err(self.err(node.pos, "`links` is empty").with_hint(hint));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| self.link(item, i + 1))
            .collect()
    }

    fn link(&self, node: &Node, number: usize) -> Result<RawLink, Diagnostic> {
        let Kind::Map(map) = &node.kind else {
            return Err(self.wrong_type(
                node,
                "a mapping of link keys",
                &format!("link {number}"),
                "each link is a mapping such as `- {joint: revolute, a: 0, alpha: 0, d: 0, \
                 theta: 0, mass: m1, com: [0, 0, 0], inertia: [0, 0, I1, 0, 0, 0]}`",
            ));
        };
        let pos = node
            .offset
            .and_then(|o| dash_before(self.src, o))
            .unwrap_or(node.pos);
        let ctx = format!("in link {number}");
        let fields = self.fields(map, LINK_KEYS, LINK_SYNONYMS, &ctx)?;

        let mut joint = None;
        let mut name = None;
        let mut dh: [Option<RawScalar>; 5] = Default::default();
        let mut com = None;
        let mut inertia = None;
        let mut friction = None;
        let mut motor = None;
        let mut inertia_check = true;
        let mut origin = None;
        let mut axis = None;
        let mut limits = None;
        let mut parent = None;
        for (key, _, value) in &fields.entries {
            let what = format!("`{key}` in link {number}");
            match key.as_str() {
                "joint" => joint = Some((self.joint(value, number)?, value.pos)),
                "name" => name = self.text(value, &what)?,
                "a" => dh[0] = Some(self.expr(value, &what)?),
                "alpha" => dh[1] = Some(self.expr(value, &what)?),
                "d" => dh[2] = Some(self.expr(value, &what)?),
                "theta" => dh[3] = Some(self.expr(value, &what)?),
                "mass" => dh[4] = Some(self.expr(value, &what)?),
                "com" => com = Some(self.vector(value, 3, &what, "[x, y, z]")?),
                "inertia" => inertia = Some(self.inertia(value, &what)?),
                "friction" => friction = self.friction(value, number)?,
                "motor" => motor = self.motor(value, number)?,
                "origin" => origin = self.origin(value, number)?,
                "axis" => axis = Some(self.vector(value, 3, &what, "[0, 0, 1]")?),
                "limits" => limits = self.limits(value, number)?,
                "parent" => parent = self.text(value, &what)?.map(|p| (p, value.pos)),
                "inertia_check" => match &value.kind {
                    Kind::Bool(t) if t == "true" || t == "false" => inertia_check = t == "true",
                    _ => {
                        return Err(Diagnostic::at(self.file, value.pos, format!("expected `true` or `false` for {what}"))
                            .with_hint("write `inertia_check: false` to accept a tensor that fails the physical check"))
                    }
                },
                _ => unreachable!("keys are checked by `fields`"),
            }
        }
        let missing = |key: &str, example: &str| self.missing(pos, key, &ctx, example);
        let (joint, joint_pos) = joint.ok_or_else(|| {
            missing("joint", "joint: revolute")
                .with_hint("add `joint: revolute` or `joint: prismatic`")
        })?;
        let [a, alpha, d, theta, mass] = dh;
        let num = number;
        let general = origin.is_some() || axis.is_some();
        let zero = || RawScalar {
            text: "0".to_string(),
            pos,
        };
        if general {
            if let Some((key, s)) = [("a", &a), ("alpha", &alpha), ("d", &d), ("theta", &theta)]
                .into_iter()
                .find_map(|(k, s)| s.as_ref().map(|s| (k, s)))
            {
                return Err(self
                    .err(s.pos, format!("link {number} has both a DH row (`{key}`) and a general placement (`origin`/`axis`)"))
                    .with_hint("give either the DH row `a`, `alpha`, `d`, `theta` or `origin: {xyz: [x, y, z], rpy: [roll, pitch, yaw]}` with `axis: [ux, uy, uz]`, not both"));
            }
        }
        let dh_or = |s: Option<RawScalar>,
                     key: &str,
                     example: &str|
         -> Result<RawScalar, Diagnostic> {
            match s {
                Some(s) => Ok(s),
                None if general => Ok(zero()),
                None => Err(missing(key, example).with_hint(format!(
                    "add `{example}` (a DH row: `a`, `alpha`, `d`, `theta`), or place the joint with `origin: {{xyz: [...], rpy: [...]}}` and `axis: [...]`"
                ))),
            }
        };
        Ok(RawLink {
            joint,
            joint_pos,
            name,
            a: dh_or(a, "a", "a: 0")?,
            alpha: dh_or(alpha, "alpha", "alpha: 0")?,
            d: dh_or(d, "d", "d: 0")?,
            theta: dh_or(theta, "theta", "theta: 0")?,
            mass: mass.ok_or_else(|| missing("mass", &format!("mass: m{num}")))?,
            com: com.ok_or_else(|| missing("com", &format!("com: [c{num}x, 0, 0]")))?,
            inertia: inertia.ok_or_else(|| {
                missing("inertia", &format!("inertia: [0, 0, I{num}, 0, 0, 0]")).with_hint(format!(
                    "add a line such as `inertia: [0, 0, I{num}, 0, 0, 0]` (Ixx, Iyy, Izz, \
                         Ixy, Iyz, Ixz about the centre of mass) or a 3x3 matrix"
                ))
            })?,
            friction,
            motor,
            origin,
            axis,
            limits,
            parent,
            inertia_check,
            pos,
        })
    }

    fn origin(&self, node: &Node, number: usize) -> Result<Option<RawOrigin>, Diagnostic> {
        let hint =
            "write it as `origin: {xyz: [x, y, z], rpy: [roll, pitch, yaw]}` (each key optional)";
        let Some(fields) = self.section(
            node,
            "origin",
            number,
            (ORIGIN_KEYS, &[("translation", "xyz"), ("rotation", "rpy")]),
            hint,
        )?
        else {
            return Ok(None);
        };
        let get = |key: &str, example: &str| {
            fields
                .get(key)
                .map(|v| {
                    self.vector(
                        v,
                        3,
                        &format!("`{key}` in `origin` of link {number}"),
                        example,
                    )
                })
                .transpose()
        };
        Ok(Some(RawOrigin {
            xyz: get("xyz", "[x, y, z]")?,
            rpy: get("rpy", "[roll, pitch, yaw]")?,
            pos: node.pos,
        }))
    }

    fn limits(&self, node: &Node, number: usize) -> Result<Option<RawLimits>, Diagnostic> {
        let hint = "write it as `limits: {lower: -2.9, upper: 2.9, velocity: 2.1, effort: 87}` (each key optional)";
        let Some(fields) = self.section(
            node,
            "limits",
            number,
            (LIMIT_KEYS, &[("min", "lower"), ("max", "upper")]),
            hint,
        )?
        else {
            return Ok(None);
        };
        let get = |key: &str| self.section_expr(&fields, key, "limits", number);
        Ok(Some(RawLimits {
            lower: get("lower")?,
            upper: get("upper")?,
            velocity: get("velocity")?,
            effort: get("effort")?,
            pos: node.pos,
        }))
    }

    fn joint(&self, node: &Node, number: usize) -> Result<JointKind, Diagnostic> {
        let hint = "supported joint types: `revolute`, `prismatic`";
        match node.scalar_text() {
            Some("revolute") => Ok(JointKind::Revolute),
            Some("prismatic") => Ok(JointKind::Prismatic),
            Some(other) => Err(self
                .err(
                    node.pos,
                    format!(
                        "unsupported joint type `{}` in link {number}",
                        shorten(other)
                    ),
                )
                .with_hint(hint)),
            None => Err(self.wrong_type(
                node,
                "a joint type",
                &format!("`joint` in link {number}"),
                hint,
            )),
        }
    }

    fn inertia(&self, node: &Node, what: &str) -> Result<RawInertia, Diagnostic> {
        let hint = "write `[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]` (about the centre of mass, in the link \
                    frame) or a 3x3 matrix `[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]`";
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                "a list of 6 expressions or a 3x3 matrix",
                what,
                hint,
            ));
        };
        if matches!(
            items.first(),
            Some(Node {
                kind: Kind::Seq(_),
                ..
            })
        ) {
            let example = "[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]";
            return self
                .matrix(node, 3, 3, what, example)
                .map(RawInertia::Matrix);
        }
        if items.len() != 6 {
            return Err(self
                .err(
                    node.pos,
                    format!(
                        "{what} has {} {}, expected 6 (Ixx, Iyy, Izz, Ixy, Iyz, Ixz) or a 3x3 \
                         matrix",
                        items.len(),
                        entries(items.len())
                    ),
                )
                .with_hint(hint));
        }
        self.vector(node, 6, what, "[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]")
            .map(RawInertia::Six)
    }

    fn friction(&self, node: &Node, number: usize) -> Result<Option<RawFriction>, Diagnostic> {
        let hint = "write it as `friction: {viscous: Fv1, coulomb: Fs1}` (each key optional)";
        let Some(fields) = self.section(
            node,
            "friction",
            number,
            (FRICTION_KEYS, FRICTION_SYNONYMS),
            hint,
        )?
        else {
            return Ok(None);
        };
        let get = |key: &str| self.section_expr(&fields, key, "friction", number);
        Ok(Some(RawFriction {
            viscous: get("viscous")?,
            coulomb: get("coulomb")?,
            pos: node.pos,
        }))
    }

    fn motor(&self, node: &Node, number: usize) -> Result<Option<RawMotor>, Diagnostic> {
        let hint = "write it as `motor: {inertia: Im1, gear_ratio: kr1}` (gear_ratio optional)";
        let Some(fields) =
            self.section(node, "motor", number, (MOTOR_KEYS, MOTOR_SYNONYMS), hint)?
        else {
            return Ok(None);
        };
        let get = |key: &str| self.section_expr(&fields, key, "motor", number);
        let inertia = get("inertia")?;
        let gear_ratio = get("gear_ratio")?;
        let inertia = inertia.ok_or_else(|| {
            self.err(node.pos, format!("missing key `inertia` in `motor` of link {number}"))
                .with_hint(format!("add the rotor inertia, e.g. `motor: {{inertia: Im{number}, gear_ratio: kr{number}}}`"))
        })?;
        Ok(Some(RawMotor {
            inertia,
            gear_ratio,
            pos: node.pos,
        }))
    }
}

pub(super) fn describe_kind(node: &Node) -> &'static str {
    match node.kind {
        Kind::Seq(_) => "list",
        Kind::Map(_) => "mapping",
        _ => "scalar",
    }
}

pub(super) fn entries(n: usize) -> &'static str {
    if n == 1 {
        "entry"
    } else {
        "entries"
    }
}
