//! The symbol table of a model: names (text and LaTeX) and roles of the variables that
//! appear in its polynomials.

use crate::poly::{Poly, Var, VarKind};
use std::collections::HashMap;

/// Names that cannot be Rust identifiers, not even raw ones (`r#self` is refused): a symbol of
/// the description that reaches generated code (a `Params` field) may not be one of them.
pub(crate) const NOT_IDENTIFIERS: [&str; 5] = ["self", "Self", "super", "crate", "_"];

/// What a symbol stands for in the model.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Role {
    /// A named parameter from the description (`params:`) or a built-in constant like π.
    Param,
    /// The angle θ_i of revolute joint `i` (0-based), offset included.
    JointAngle(usize),
    /// The displacement d_i of prismatic joint `i` (0-based), offset included.
    JointDisp(usize),
    /// q̇_i.
    Qd(usize),
    /// q̈_i.
    Qdd(usize),
    /// sgn(q̇_i).
    SgnQd(usize),
    /// Component `k` (0..6: fx, fy, fz, μx, μy, μz) of the contact wrench h.
    Wrench(usize),
    /// A constant angle of the description that is not a multiple of π/2.
    ConstAngle,
}

#[derive(Clone, Debug)]
struct Entry {
    angle: bool,
    text: [String; 2],
    latex: [String; 2],
    role: Role,
}

/// Names and roles of a model's variables.
#[derive(Clone, Debug, Default)]
pub struct Symbols {
    entries: Vec<Entry>,
    by_name: HashMap<String, Var>,
}

impl Symbols {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the rate symbols of joint `i` (0-based): q̇, q̈ and sgn(q̇), named `qd{i+1}`,
    /// `qdd{i+1}`, `sgn(qd{i+1})`, written with ϑ (revolute) or d (prismatic) in LaTeX.
    pub fn add_joint_rates(&mut self, i: usize, prismatic: bool) -> (Var, Var, Var) {
        self.add_joint_rates_labelled(i, &(i + 1).to_string(), prismatic)
    }

    /// As [`Symbols::add_joint_rates`], the names numbered by `k` (`qd{k}`, …) rather than
    /// by i + 1.
    pub fn add_joint_rates_labelled(
        &mut self,
        i: usize,
        k: &str,
        prismatic: bool,
    ) -> (Var, Var, Var) {
        let dot = if prismatic { "d" } else { "\\vartheta" };
        let qd = self.add_plain(
            &format!("qd{k}"),
            &format!("\\dot{{{dot}}}_{{{k}}}"),
            Role::Qd(i),
        );
        let qdd = self.add_plain(
            &format!("qdd{k}"),
            &format!("\\ddot{{{dot}}}_{{{k}}}"),
            Role::Qdd(i),
        );
        let sgn = self.add_plain(
            &format!("sgn(qd{k})"),
            &format!("\\operatorname{{sgn}}(\\dot{{{dot}}}_{{{k}}})"),
            Role::SgnQd(i),
        );
        (qd, qdd, sgn)
    }

    /// Adds the contact wrench h1…h6 (forces then moments), after every other symbol.
    pub fn add_wrench(&mut self) -> [Var; 6] {
        std::array::from_fn(|k| {
            self.add_plain(
                &format!("h{}", k + 1),
                &format!("h_{{{}}}", k + 1),
                Role::Wrench(k),
            )
        })
    }

    /// Adds a plain symbol. Returns the existing variable if the name is taken by a plain
    /// symbol of the same role.
    pub fn add_plain(&mut self, text: &str, latex: &str, role: Role) -> Var {
        if let Some(&v) = self.by_name.get(text) {
            return v;
        }
        let v = Var::plain(self.entries.len() as u32);
        self.entries.push(Entry {
            angle: false,
            text: [text.to_string(), String::new()],
            latex: [latex.to_string(), String::new()],
            role,
        });
        self.by_name.insert(text.to_string(), v);
        v
    }

    /// Adds an angle with the given names for its cosine and sine; returns the angle index.
    pub fn add_angle(&mut self, cos: (&str, &str), sin: (&str, &str), role: Role) -> u32 {
        let idx = self.entries.len() as u32;
        self.entries.push(Entry {
            angle: true,
            text: [cos.0.to_string(), sin.0.to_string()],
            latex: [cos.1.to_string(), sin.1.to_string()],
            role,
        });
        self.by_name.insert(cos.0.to_string(), Var::cos(idx));
        self.by_name.insert(sin.0.to_string(), Var::sin(idx));
        idx
    }

    /// The variable with this text name.
    pub fn lookup(&self, name: &str) -> Option<Var> {
        self.by_name.get(name).copied()
    }

    /// Text name of a variable.
    pub fn name(&self, v: Var) -> &str {
        let e = &self.entries[v.index() as usize];
        match v.kind() {
            VarKind::Sin => &e.text[1],
            _ => &e.text[0],
        }
    }

    /// LaTeX name of a variable.
    pub fn latex(&self, v: Var) -> &str {
        let e = &self.entries[v.index() as usize];
        match v.kind() {
            VarKind::Sin => &e.latex[1],
            _ => &e.latex[0],
        }
    }

    /// Role of a variable.
    pub fn role(&self, v: Var) -> Role {
        self.entries[v.index() as usize].role
    }

    /// Number of entries (plain symbols and angles).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Is the table empty?
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Every variable (plain symbols, and cosine and sine of each angle).
    pub fn vars(&self) -> impl Iterator<Item = Var> + '_ {
        self.entries.iter().enumerate().flat_map(|(i, e)| {
            let i = i as u32;
            if e.angle {
                vec![Var::cos(i), Var::sin(i)]
            } else {
                vec![Var::plain(i)]
            }
        })
    }

    /// A polynomial for a name as used in formulas: a symbol of the table, or the shorthand
    /// `c12`/`s123` for cos/sin of a sum of revolute joint angles (expanded exactly).
    pub fn formula_name(&self, name: &str) -> Option<Poly> {
        if let Some(v) = self.lookup(name) {
            return Some(Poly::var(v));
        }
        let (kind, digits) = match name.as_bytes().first()? {
            b'c' => (true, &name[1..]),
            b's' => (false, &name[1..]),
            _ => return None,
        };
        // Joint lists: "12" (single digits) or "1_10" (underscore-separated).
        let joints: Vec<&str> = if digits.contains('_') {
            digits.split('_').collect()
        } else {
            digits.split("").filter(|s| !s.is_empty()).collect()
        };
        if joints.len() < 2
            || joints
                .iter()
                .any(|j| j.is_empty() || !j.bytes().all(|b| b.is_ascii_digit()))
        {
            return None;
        }
        let mut c = Poly::one();
        let mut s = Poly::zero();
        for j in joints {
            let cv = self.lookup(&format!("c{j}"))?;
            let sv = self.lookup(&format!("s{j}"))?;
            let (cj, sj) = (Poly::var(cv), Poly::var(sv));
            let nc = &(&c * &cj) - &(&s * &sj);
            let ns = &(&s * &cj) + &(&c * &sj);
            c = nc;
            s = ns;
        }
        Some(if kind { c } else { s })
    }
}
