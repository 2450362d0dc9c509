//! Sections for the regressor parts: `Y` (Y_b, and the course's Y by inspection), `pi`
//! (standard parameters, and the course's π by inspection) and `base` (π_b = K π, values,
//! unidentifiable parameters; and the minimal set of the course's π).

use super::{index_names, Entry, Label, Part, Section};
use crate::model::linsolve::{Dependency, Frac};
use crate::model::regressor::{
    by_inspection, dependencies, dynamic_symbols, BaseParams, InspectionParam, Regressor,
};
use crate::poly::Poly;
use crate::robot::Robot;
use crate::SymbolicModel;

/// The regressor, base parameters and (for symbolic dynamic parameters) the course's grouping.
pub(super) struct Linear {
    pub reg: Regressor,
    base: BaseParams,
    inspection: Option<(Vec<InspectionParam>, Vec<Dependency>)>,
}

impl Linear {
    pub fn new(robot: &Robot, model: &SymbolicModel) -> Linear {
        let reg = Regressor::new(robot);
        let base = reg.base_params();
        let inspection = if dynamic_symbols(robot).is_empty() {
            None
        } else {
            let groups = by_inspection(robot, model);
            let cols: Vec<Vec<Poly>> = groups.iter().map(|g| g.column.clone()).collect();
            let dep = dependencies(robot, &cols);
            Some((groups, dep))
        };
        Linear {
            reg,
            base,
            inspection,
        }
    }

    /// The standard and base parameters of a chain whose closed forms are not derived
    /// ([`crate::model::graph_only`]): the base parameters from the exact numeric recursion
    /// (the same set and coefficients), without the regressor's closed forms or the course's
    /// grouping by inspection. Its `Pi` and `Base` sections are the closed-form ones; `Y` is
    /// printed as a computation.
    pub fn for_graphs(robot: &Robot) -> Linear {
        let (reg, base) = crate::model::regressor_and_base(robot);
        Linear {
            reg,
            base,
            inspection: None,
        }
    }

    /// The base parameters' names.
    pub fn base_names(&self) -> Vec<&str> {
        self.base.params.iter().map(|b| b.name.as_str()).collect()
    }

    fn param_poly(&self, p: usize) -> Poly {
        Poly::var(self.reg.params[p].var)
    }

    pub fn sections(&self, part: Part) -> Vec<Section> {
        match part {
            Part::Pi => self.pi_sections(),
            Part::Base => self.base_sections(),
            Part::Y => self.y_sections(),
            _ => Vec::new(),
        }
    }

    /// The standard parameters, and the course's π by inspection.
    fn pi_sections(&self) -> Vec<Section> {
        let (part, p) = (Part::Pi, self.reg.p());
        let none = Label::new("(none)", "None.");
        let mut out = Vec::new();
        let entries = self
            .reg
            .params
            .iter()
            .map(|sp| entry(sp.name.clone(), latex_param(&sp.name), sp.value.clone()))
            .collect();
        out.push(Section {
            part,
            title: Label::new(format!("standard parameters pi ({p})"), format!("Standard parameters $\\pi$ ({p})")),
            note: Some(Label::new(
                "per link, in link frame i about its origin: XX..ZZ = I_O entries, MX..MZ = m*r, M = m, IA = kr^2*Im, FV, FS",
                "Per link, in link frame $i$ about its origin: $XX\\dots ZZ$ the inertia tensor, $MX, MY, MZ = m\\,r$, $M = m$, $IA = k_r^2 I_m$, $FV$, $FS$.",
            )),
            entries,
            empty: none.clone(),
        });
        if let Some((groups, dep)) = &self.inspection {
            let entries = groups
                .iter()
                .enumerate()
                .map(|(k, g)| {
                    let (t, l) = index_names(groups.len(), &[k + 1]);
                    entry(format!("pi{t}"), format!("\\pi_{{{l}}}"), g.value.clone())
                })
                .collect();
            let minimal = dep.iter().all(Option::is_none);
            out.push(Section {
                part,
                title: Label::new("pi by inspection", "$\\pi$ by inspection"),
                note: Some(Label::new(
                    format!(
                        "the course's grouping of the dynamic symbols; {}",
                        if minimal {
                            "minimal"
                        } else {
                            "not minimal: see `base`"
                        }
                    ),
                    format!(
                        "The course's grouping of the dynamic symbols; {}.",
                        if minimal {
                            "minimal"
                        } else {
                            "not minimal (see the base parameters)"
                        }
                    ),
                )),
                entries,
                empty: none.clone(),
            });
        }
        out
    }

    /// π_b = K π, the base parameters' values, and the minimal set of the course's π.
    fn base_sections(&self) -> Vec<Section> {
        let (part, p, pb) = (Part::Base, self.reg.p(), self.base.len());
        let none = Label::new("(none)", "None.");
        let mut out = Vec::new();
        let unid: Vec<&str> = self
            .base
            .unidentifiable
            .iter()
            .map(|&i| self.reg.params[i].name.as_str())
            .collect();
        let entries = self
            .base
            .params
            .iter()
            .map(|b| {
                let terms: Vec<(Frac, Poly)> = b
                    .combination
                    .iter()
                    .map(|(j, k)| (k.clone(), self.param_poly(*j)))
                    .collect();
                let (t, l, value) = combination(&self.reg.robot, &b.name, &terms);
                entry(t, l, value)
            })
            .collect();
        out.push(Section {
            part,
            title: Label::new(
                format!("base parameters pi_b = K pi (minimal: {pb} of {p})"),
                format!("Base parameters $\\pi_b = K\\pi$ (minimal: {pb} of {p})"),
            ),
            note: Some(Label::new(
                format!(
                    "unidentifiable (zero columns): {}",
                    if unid.is_empty() {
                        "none".to_string()
                    } else {
                        unid.join(", ")
                    }
                ),
                format!(
                    "Unidentifiable (zero columns): {}.",
                    if unid.is_empty() {
                        "none".to_string()
                    } else {
                        unid.iter()
                            .map(|u| format!("${}$", latex_param(u)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ),
            )),
            entries,
            empty: none.clone(),
        });
        if let Some(values) = self.base.values(&self.reg.pi()) {
            let entries = self
                .base
                .params
                .iter()
                .zip(values)
                .map(|(b, v)| entry(b.name.clone(), latex_param(&b.name), v))
                .collect();
            out.push(Section {
                part,
                title: Label::new("base parameter values", "Base parameter values"),
                note: Some(Label::new("from the description", "From the description.")),
                entries,
                empty: none.clone(),
            });
        }
        if let Some((groups, dep)) = &self.inspection {
            let kept: Vec<usize> = (0..groups.len()).filter(|k| dep[*k].is_none()).collect();
            let entries = kept
                .iter()
                .enumerate()
                .map(|(m, &k)| {
                    let mut terms = vec![(Frac::one(), groups[k].value.clone())];
                    for (d, list) in dep.iter().enumerate() {
                        for (j, coef) in list.iter().flatten() {
                            if *j == k {
                                terms.push((coef.clone(), groups[d].value.clone()));
                            }
                        }
                    }
                    let (t, _) = index_names(kept.len(), &[m + 1]);
                    let (text, latex, v) = combination(&self.reg.robot, &format!("pib{t}"), &terms);
                    entry(text, latex, v)
                })
                .collect();
            out.push(Section {
                part,
                title: Label::new(
                    format!(
                        "minimal set of pi by inspection ({} of {})",
                        kept.len(),
                        groups.len()
                    ),
                    format!(
                        "Minimal set of $\\pi$ by inspection ({} of {})",
                        kept.len(),
                        groups.len()
                    ),
                ),
                note: Some(Label::new(
                    "dependent columns regrouped into the earlier ones",
                    "Dependent columns regrouped into the earlier ones.",
                )),
                entries,
                empty: none.clone(),
            });
        }
        out
    }

    /// The base regressor Y_b, and the course's Y by inspection.
    fn y_sections(&self) -> Vec<Section> {
        let (part, n, pb) = (Part::Y, self.reg.robot.n(), self.base.len());
        let none = Label::new("(none)", "None.");
        let mut out = Vec::new();
        let width = n.max(pb);
        let mut entries = Vec::new();
        for (i, row) in self.base.yb.iter().enumerate() {
            for (j, y) in row.iter().enumerate() {
                if !y.is_zero() {
                    let (t, l) = index_names(width, &[i + 1, j + 1]);
                    entries.push(entry(
                        format!("yb{t}"),
                        format!("y^{{b}}_{{{l}}}"),
                        y.clone(),
                    ));
                }
            }
        }
        let (title, note, empty) = y_heading(n, &self.base_names());
        out.push(Section {
            part,
            title,
            note,
            entries,
            empty,
        });
        if let Some((groups, _)) = &self.inspection {
            let width = n.max(groups.len());
            let mut entries = Vec::new();
            for i in 0..n {
                for (k, g) in groups.iter().enumerate() {
                    let (t, l) = index_names(width, &[i + 1, k + 1]);
                    entries.push(entry(
                        format!("y{t}"),
                        format!("y_{{{l}}}"),
                        g.column[i].clone(),
                    ));
                }
            }
            out.push(Section {
                part,
                title: Label::new("Y by inspection", "$Y$ by inspection"),
                note: Some(Label::new(
                    "tau = Y*pi with pi by inspection",
                    "$\\tau = Y\\pi$ with $\\pi$ by inspection.",
                )),
                entries,
                empty: none,
            });
        }
        out
    }
}

/// The base regressor's title, note and empty text, for `n` joints and the base parameters
/// `cols`.
pub(super) fn y_heading(n: usize, cols: &[&str]) -> (Label, Option<Label>, Label) {
    let pb = cols.len();
    (
        Label::new(
            format!("base regressor Y_b ({n} x {pb})"),
            format!("Base regressor $Y_b$ (${n} \\times {pb}$)"),
        ),
        Some(Label::new(
            format!(
                "tau = Y_b*pi_b; columns: {}; zero entries omitted",
                cols.join(", ")
            ),
            "$\\tau = Y_b\\,\\pi_b$, columns in the order of $\\pi_b$; zero entries omitted."
                .to_string(),
        )),
        Label::new("(all zero)", "All entries are zero."),
    )
}

/// An entry named `text` (LaTeX `latex`).
fn entry(text: String, latex: String, value: Poly) -> Entry {
    Entry {
        name: Label::new(text, latex),
        value,
    }
}

/// `name = Σ k_j π_j` with polynomial coefficients; if some k_j are rational functions, the
/// entry is scaled by the product D of their denominators and named `(D)*name`.
fn combination(robot: &Robot, name: &str, terms: &[(Frac, Poly)]) -> (String, String, Poly) {
    let mut d = Poly::one();
    for (k, _) in terms {
        if k.to_poly().is_none() && crate::model::linsolve::div_exact(&d, &k.den).is_none() {
            d = &d * &k.den;
        }
    }
    let value = terms
        .iter()
        .map(|(k, p)| {
            let scaled = k.mul(&Frac::from(d.clone()));
            &scaled.to_poly().unwrap_or_else(|| scaled.num.clone()) * p
        })
        .sum();
    if d == Poly::one() {
        (name.to_string(), latex_param(name), value)
    } else {
        let (t, l) = (
            super::format_poly(robot, &d, super::Format::Text),
            super::format_poly(robot, &d, super::Format::Latex),
        );
        (
            format!("({t})*{name}"),
            format!(r"({l})\,{}", latex_param(name)),
            value,
        )
    }
}

/// `ZZR1` → `ZZR_{1}`.
fn latex_param(name: &str) -> String {
    let split = name
        .find(|c: char| c.is_ascii_digit())
        .unwrap_or(name.len());
    let (head, tail) = name.split_at(split);
    if tail.is_empty() {
        format!("\\mathit{{{head}}}")
    } else {
        format!("\\mathit{{{head}}}_{{{}}}", tail.replace('_', "\\_"))
    }
}
