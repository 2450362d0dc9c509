//! A budget for the whole derivation, checked when a description is read, before any of the
//! model is derived. Each expression of a description is bounded when it is parsed
//! (`expr::MAX_TERMS`), but a product of many expressions each within its bound can still be
//! too large: a parameter `(a+b+c+d+e+f+g+h+1)^4` (495 terms) used in every length, mass,
//! centre of mass and inertia of two links makes an inertia matrix of about 10¹⁰ terms.
//!
//! The estimate follows how the closed forms are made. The velocity of link i's centre of
//! mass is a sum over the joints before it of lengths times trigonometric factors: its
//! entries hold about L_i terms times trigonometric monomials, L_i the sum of the term counts
//! of the lengths (and placement entries) up to link i. B's n² entries collect, for each
//! link, m_i·vᵀv (m_i's terms times L_i²), the first moment m·r times v (its terms times L_i)
//! and the rotated inertia (its terms). The Christoffel symbols, C, g and the regressor are
//! derivatives and sums of the same products: no larger in order of magnitude. The
//! trigonometric monomials are left out: they fold (angle sums), and what they cost grows
//! with the joints alone, which the robots of robots/ and the published URDFs show to be
//! affordable; the estimate grows with the products of long expressions, which are what
//! make a derivation slow.

use crate::config::{Face, Spell};
use crate::error::truncate_text;
use crate::error::Diagnostic;
use crate::poly::Poly;
use crate::robot::{Param, Placement, Robot};

/// The largest estimate of the model's closed forms that a description may lead to. The
/// arms of robots/ are below 10⁵, numeric or with every parameter a symbol of its own (a
/// planar chain of 10 symbolic links, 2·10⁵). Two links whose lengths are a 165-term
/// parameter and whose masses a 45-term one (inertias numeric) estimate 10⁸ and print in
/// 2.1 s (release, 2 cores); with a 165-term mass, 3.6·10⁸ and 4.4 s (530 MB); with
/// 495-term lengths, 8.8·10⁸ and 9 s (900 MB), which this budget refuses. (The description of the module docs is refused earlier, by the
/// reader's own budget on m·r²: its `^3` took 24 s and 330 MB to generate.)
pub const MAX_MODEL_TERMS: f64 = 4.0e8;

/// The estimated term count of the model's closed forms (see the module docs).
pub(crate) fn model_terms(robot: &Robot) -> f64 {
    let size = |p: &Poly| p.len().max(1) as f64;
    let max = |ps: &mut dyn Iterator<Item = &Poly>| ps.map(size).fold(1.0, f64::max);
    let mut lengths = 0.0;
    let mut total = 0.0;
    for link in &robot.links {
        lengths += match &link.placement {
            Placement::Dh(_) => size(&link.a) + size(&link.d),
            Placement::General { pos, rot, .. } => {
                pos.iter().map(size).sum::<f64>() * max(&mut rot.iter().flatten())
            }
        };
        let inertial = &link.inertial;
        let m = size(&inertial.mass);
        let first = max(&mut inertial.first_moment.iter());
        let rotated = max(&mut inertial.inertia_origin.iter().flatten());
        total += m * lengths * lengths + first * lengths + rotated;
    }
    let n = robot.links.len() as f64;
    total * n * n
}

/// The most terms the reader computes for one link's inertia about its frame (m·r, and
/// m·(r·r) in I_O, before any of the model): past it, the reading alone would take seconds.
const MAX_INERTIAL_TERMS: f64 = 1.0e6;

/// Checks, before link `k`'s inertial data are moved to its frame, that the products the
/// reader is about to compute (the mass times the centre of mass, twice) stay within a
/// budget: they are the first products of a description whose model would be too large.
///
/// # Errors
/// As [`check`], naming the link.
pub(crate) fn check_inertial(
    file: &str,
    robot: &str,
    params: &[Param],
    face: Face,
    k: usize,
    mass: &Poly,
    com: &[Poly; 3],
) -> Result<(), Diagnostic> {
    let size = |p: &Poly| p.len().max(1) as f64;
    let c = com.iter().map(size).fold(1.0, f64::max);
    let terms = size(mass) * c * c;
    if terms <= MAX_INERTIAL_TERMS {
        return Ok(());
    }
    Err(too_large(
        file,
        robot,
        params,
        face,
        format!(
            "the inertia of link {k} about its frame alone would hold about {terms:.1e} terms \
             (mass × centre of mass², the budget is {MAX_INERTIAL_TERMS:.0e})"
        ),
    ))
}

/// Checks the budget of the whole derivation.
///
/// # Errors
/// A diagnostic about the description when [`model_terms`] passes [`MAX_MODEL_TERMS`], naming
/// the parameters whose values are the largest expressions (to give numbers, or to keep
/// symbolic).
pub(crate) fn check(file: &str, robot: &Robot, face: Face) -> Result<(), Diagnostic> {
    // A robot lowered from its graphs alone never derives the closed forms (the one call
    // from this stage into the model's: the route is decided by the description).
    if crate::model::graph_only(robot) {
        return Ok(());
    }
    let terms = model_terms(robot);
    if terms <= MAX_MODEL_TERMS {
        return Ok(());
    }
    Err(too_large(
        file,
        &robot.name,
        &robot.params,
        face,
        format!(
            "its closed forms would hold about {terms:.1e} terms (the budget is \
             {MAX_MODEL_TERMS:.0e}), from products of its lengths, masses and inertias"
        ),
    ))
}

/// The diagnostic of a model too large to derive (`what`: the estimate), naming the
/// parameters whose values are the largest expressions.
fn too_large(file: &str, robot: &str, params: &[Param], face: Face, what: String) -> Diagnostic {
    let mut big: Vec<(usize, &str)> = params
        .iter()
        .filter(|p| p.substituted)
        .filter_map(|p| p.value.as_ref().map(|v| (v.len(), p.name.as_str())))
        .filter(|&(len, _)| len > 1)
        .collect();
    big.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(b.1)));
    let (culprits, hint) = match big.first() {
        Some(&(_, first)) => {
            let named: Vec<String> = big
                .iter()
                .take(3)
                .map(|(len, name)| format!("`{}` ({len} terms)", truncate_text(name)))
                .collect();
            (
                format!("; the largest values are those of {}", named.join(", ")),
                format!(
                    "give numbers to the symbols these values are made of, or a number to the \
                     parameter itself, e.g. {}; or keep it a symbol of its own (`{}: ~`), which \
                     the model then carries whole",
                    face.spell(Spell::Set(first, "VALUE")),
                    truncate_text(first),
                ),
            )
        }
        None => (
            String::new(),
            "write the lengths, masses and inertias as numbers or as symbols of their own \
             (`params:` entries `NAME: ~`), not as long expressions"
                .to_string(),
        ),
    };
    Diagnostic::file(
        file,
        format!(
            "the model of `{}` would be too large to derive: {what}{culprits}",
            truncate_text(robot)
        ),
    )
    .with_hint(hint)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    /// The description of the module docs with `P = (a+…+h+1)^k`.
    fn blowup(k: u32) -> String {
        let link = "  - { joint: revolute, a: P, alpha: 0, d: P, theta: 0, mass: P, com: [P, P, \
                    P], inertia: [P, P, P, P, P, P] }\n";
        format!(
            "name: blow{k}\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n  a: ~\n  b: ~\n  \
             c: ~\n  d: ~\n  e: ~\n  f: ~\n  g: ~\n  h: ~\n  P: (a+b+c+d+e+f+g+h+1)^{k}\n\
             links:\n{link}{link}"
        )
    }

    #[test]
    fn the_robots_are_far_below_the_budget_and_the_blowups_above() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
        let mut paths: Vec<_> = std::fs::read_dir(dir)
            .expect("robots/")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        paths.sort();
        assert!(paths.len() >= 8, "{paths:?}");
        for p in paths {
            let mut c = Config::new();
            c.keep(crate::robot::Keep::All);
            let text = std::fs::read_to_string(&p).expect("reads");
            let r = crate::Robot::from_yaml(&p.display().to_string(), &text, &c).expect("loads");
            let t = model_terms(&r);
            assert!(crate::model::graph_only(&r) || t < 1e5, "{p:?}: {t:e}");
        }
        let terms = |k| {
            model_terms(
                &crate::Robot::from_yaml("b.yaml", &blowup(k), &Config::new()).expect("loads"),
            )
        };
        assert!(terms(1) < MAX_MODEL_TERMS && terms(2) < MAX_MODEL_TERMS);
        for k in [3, 4] {
            let e =
                crate::Robot::from_yaml("b.yaml", &blowup(k), &Config::new()).expect_err("over");
            assert!(
                e.to_string().contains("would be too large to derive"),
                "{e}"
            );
        }
    }

    #[test]
    fn over_the_budget_the_error_names_the_parameter_on_each_face() {
        for (face, set) in [
            (Face::Cli, "`--set P=VALUE`"),
            (Face::Macro, "`P: VALUE` in the description's `params:`"),
            (Face::Library, "`Config::value(\"P\", \"VALUE\")`"),
            (Face::Python, "`params={\"P\": VALUE}`"),
        ] {
            let mut c = Config::new();
            c.face(face);
            let e = crate::Robot::from_yaml("blow.yaml", &blowup(3), &c)
                .expect_err("over the budget")
                .to_string();
            assert!(
                e.starts_with("blow.yaml: the model of `blow3` would be too large"),
                "{e}"
            );
            assert!(e.contains("`P` (165 terms)"), "{e}");
            assert!(e.contains(set), "{e}");
        }
        crate::Robot::from_yaml("blow.yaml", &blowup(2), &Config::new()).expect("under the budget");
        // Long lengths and a long mass, each product within the reader's budget: the whole
        // model's estimate refuses it.
        let long = blowup(4)
            .replace(
                "P: (a+b+c+d+e+f+g+h+1)^4",
                "P: (a+b+c+d+e+f+g+h+1)^4\n  M: (a+b+c+d+e+f+g+h+1)^2",
            )
            .replace(
                "mass: P, com: [P, P, P], inertia: [P, P, P, P, P, P]",
                "mass: M, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]",
            );
        let e = crate::Robot::from_yaml("long.yaml", &long, &Config::new())
            .expect_err("over the budget")
            .to_string();
        assert!(e.contains("its closed forms would hold about"), "{e}");
        assert!(e.contains("`P` (495 terms), `M` (45 terms)"), "{e}");
    }
}
