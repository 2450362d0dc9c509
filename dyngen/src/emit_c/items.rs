//! The C functions that a tree's named frames, its centroidal quantities, its contacts and a
//! free-flyer add beside the [`Func`] table's (the Rust emitter's `emit/floating.rs` items):
//! each an [`Item`], a graph with its inputs after q and its output arrays, written as
//! `NAME_f_with(t, …, outputs)` and `NAME_f(q, …, outputs)` as the table's functions are.

use super::{c_comment, decl_names, CEmitter};
use crate::ir::graph::{Graph, Id};
use crate::ir::{Func, Function};
use crate::lower::named_frames::per_frame;
use crate::robot::Robot;
use std::fmt::Write as _;

/// One generated function beyond the [`Func`] table's.
pub(super) struct Item {
    /// Its name, without the module prefix.
    pub name: &'static str,
    /// Its doc comment's text.
    pub doc: String,
    /// The graph (its `func` only a placeholder).
    pub f: Function,
    /// The inputs after q (`qd`, `qdd`, `tau`), each of NV.
    pub args: Vec<&'static str>,
    /// The output arrays, in the Rust tuple's order: name and dimensions (row-major).
    pub outs: Vec<(&'static str, Vec<usize>)>,
    /// The C lvalue of each graph output (`Y[1][2][3]`).
    pub entries: Vec<String>,
    /// Entries that are constants (a placement's last row): the lvalue and its value.
    pub consts: Vec<(String, f64)>,
}

impl Item {
    /// The output entry of flat index `k` of the array `name` of dimensions `dims`.
    fn entry(name: &str, dims: &[usize], mut k: usize) -> String {
        let mut idx = vec![0; dims.len()];
        for (i, &d) in dims.iter().enumerate().rev() {
            let d = d.max(1);
            idx[i] = k % d;
            k /= d;
        }
        let mut s = name.to_string();
        for i in idx {
            let _ = write!(s, "[{i}]");
        }
        s
    }

    /// An item whose graph outputs fill its output arrays in order, row-major.
    pub fn plain(
        name: &'static str,
        doc: &str,
        (graph, outputs): (Graph, Vec<Id>),
        args: &[&'static str],
        outs: Vec<(&'static str, Vec<usize>)>,
    ) -> Item {
        let entries = outs
            .iter()
            .flat_map(|(n, dims)| {
                let len: usize = dims.iter().product();
                (0..len).map(move |k| Item::entry(n, dims, k))
            })
            .collect();
        Item {
            name,
            doc: doc.to_string(),
            f: Function {
                func: Func::Jacobian,
                doc: String::new(),
                graph,
                outputs,
            },
            args: args.to_vec(),
            outs,
            entries,
            consts: Vec::new(),
        }
    }
}

/// The outputs `sel` of a graph as a graph of their own.
fn pick((graph, _): &(Graph, Vec<Id>), sel: &[Id]) -> (Graph, Vec<Id>) {
    graph.substitute(sel, |_| None)
}

/// The named frames' functions ([`crate::lower::named_frames::named_frames`]):
/// `frame_placements` (`Y[NF][4][4]`, world ← frame), `frame_jacobians` (`Y[NF][6][NV]`,
/// linear rows first, world-aligned axes at the frame's origin) and `frame_drifts`
/// (`Y[NF][6]`, J̇ v at v̇ = 0).
pub(super) fn frame_items(robot: &Robot, fr: &(Graph, Vec<Id>), nv: usize) -> Vec<Item> {
    let nf = robot.frames.len();
    let per = per_frame(nv);
    let sel = |range: std::ops::Range<usize>| -> Vec<Id> {
        (0..nf)
            .flat_map(|k| range.clone().map(move |i| fr.1[k * per + i]))
            .collect()
    };
    let mut place = Item::plain(
        "frame_placements",
        "World <- each frame of `FRAMES` (4 x 4 homogeneous transforms).",
        pick(fr, &sel(0..12)),
        &[],
        vec![("Y", vec![nf, 4, 4])],
    );
    // The graph's p (3) then R (9) of each frame: R in the 3 x 3 block, p in the last column.
    place.entries = (0..nf)
        .flat_map(|k| {
            (0..12).map(move |i| {
                if i < 3 {
                    format!("Y[{k}][{i}][3]")
                } else {
                    format!("Y[{k}][{}][{}]", (i - 3) / 3, (i - 3) % 3)
                }
            })
        })
        .collect();
    place.consts = (0..nf)
        .flat_map(|k| (0..4).map(move |j| (format!("Y[{k}][3][{j}]"), f64::from(j == 3))))
        .collect();
    let jac = Item::plain(
        "frame_jacobians",
        "Each frame's Jacobian: rows v (of its origin) then omega, world-aligned axes at the \
         frame's origin (Pinocchio's LOCAL_WORLD_ALIGNED), columns those of v.",
        pick(fr, &sel(12..12 + 6 * nv)),
        &[],
        vec![("Y", vec![nf, 6, nv])],
    );
    let drift = Item::plain(
        "frame_drifts",
        "Each frame's Jdot v: the classical acceleration of its origin and its angular \
         acceleration at vdot = 0, world-aligned axes.",
        pick(fr, &sel(12 + 6 * nv..per)),
        &["qd"],
        vec![("Y", vec![nf, 6])],
    );
    vec![place, jac, drift]
}

/// The centroidal functions ([`crate::lower::named_frames::centroidal`]): `center_of_mass`
/// (`y[3]`, world), `com_jacobian` (`Y[3][NV]`), `centroidal_momentum_matrix` (A_G,
/// `Y[6][NV]`, linear rows first) and `centroidal_drift` (`y[6]`, Adot_G v).
pub(super) fn centroidal_items(cg: &(Graph, Vec<Id>), nv: usize) -> Vec<Item> {
    let o = &cg.1;
    vec![
        Item::plain(
            "center_of_mass",
            "The centre of mass of the moving bodies (world frame).",
            pick(cg, &o[0..3]),
            &[],
            vec![("y", vec![3])],
        ),
        Item::plain(
            "com_jacobian",
            "The Jacobian of the centre of mass (3 x NV, world axes).",
            pick(cg, &o[3..3 + 3 * nv]),
            &[],
            vec![("Y", vec![3, nv])],
        ),
        Item::plain(
            "centroidal_momentum_matrix",
            "The centroidal momentum matrix A_G (6 x NV: linear momentum rows, then the \
             angular momentum about the centre of mass; world axes).",
            pick(cg, &o[3 + 3 * nv..3 + 9 * nv]),
            &[],
            vec![("Y", vec![6, nv])],
        ),
        Item::plain(
            "centroidal_drift",
            "Adot_G v, the rate of the centroidal momentum at vdot = 0 (linear first).",
            pick(cg, &o[3 + 9 * nv..3 + 9 * nv + 6]),
            &["qd"],
            vec![("y", vec![6])],
        ),
    ]
}

/// `contact_dynamics(q, qd, tau, vdot[NV], lambda[NC][3])`
/// ([`crate::lower::contacts::contact_dynamics`]).
pub(super) fn contact_item(robot: &Robot, cd: (Graph, Vec<Id>), nv: usize) -> Item {
    Item::plain(
        "contact_dynamics",
        "The contact dynamics of the point contacts `CONTACTS`: (vdot, lambda) with B vdot + h \
         = tau + J_c^T lambda and J_c vdot + Jdot_c v = 0 (each contact point does not \
         accelerate), J_c the contacts' linear Jacobian rows (world-aligned, at each point) and \
         lambda the force on the robot at each point (world axes). By the Schur complement of \
         the KKT system on B's factorisation; not finite for redundant contacts.",
        cd,
        &["qd", "tau"],
        vec![
            ("vdot", vec![nv]),
            ("lambda", vec![robot.contacts.len(), 3]),
        ],
    )
}

/// The header's tables of the named frames and contacts (`NAME_NF`, `NAME_FRAMES`, `NAME_NC`,
/// `NAME_CONTACTS`), empty without frames.
pub(super) fn frame_tables(prefix: &str, robot: &Robot) -> String {
    let upper = prefix.to_uppercase();
    let mut h = String::new();
    let list = |names: &[&str]| -> String {
        let v: Vec<String> = names.iter().map(|n| super::c_string(n)).collect();
        v.join(", ")
    };
    let frames: Vec<&str> = robot.frames.iter().map(|f| f.name.as_str()).collect();
    if !frames.is_empty() {
        let _ = write!(
            h,
            "/* Number of named frames. */\n#define {upper}_NF {}\n\n/* The named frames (URDF links), in the order of the frame functions' results. */\nstatic const char *const {prefix}_FRAMES[{}] = {{{}}};\n\n",
            frames.len(),
            frames.len(),
            list(&frames)
        );
    }
    let contacts: Vec<&str> = robot
        .contacts
        .iter()
        .map(|&c| robot.frames[c].name.as_str())
        .collect();
    if !contacts.is_empty() {
        let _ = write!(
            h,
            "/* Number of point contacts. */\n#define {upper}_NC {}\n\n/* The point contacts (URDF links, also in FRAMES), in the order of the forces. */\nstatic const char *const {prefix}_CONTACTS[{}] = {{{}}};\n\n",
            contacts.len(),
            contacts.len(),
            list(&contacts)
        );
    }
    h
}

impl CEmitter<'_> {
    /// The declaration of an output array (`double Y[RESTRICT 2][4][4]`).
    fn out_decl(&self, (name, dims): &(&str, Vec<usize>)) -> String {
        let mut s = format!("{} {name}[{}{}]", self.ty(), self.restrict(), dims[0]);
        for d in &dims[1..] {
            let _ = write!(s, "[{d}]");
        }
        s
    }

    /// The doc comment of an item (`with`: its trig-table variant).
    fn item_doc(&self, it: &Item, with: bool) -> String {
        let mut d = format!("/* {}", c_comment(&it.doc));
        if with {
            let _ = write!(
                d,
                " With the joint trig table `t` computed once by `{}_trig_new`.",
                self.prefix
            );
        }
        let names: Vec<&str> = it.outs.iter().map(|o| o.0).collect();
        if names.len() > 1 {
            let _ = write!(d, " Results: {}, each row-major.", names.join(", "));
        } else if it.outs[0].1.len() > 1 {
            let _ = write!(d, " Result: {}, row-major.", names[0]);
        } else {
            let _ = write!(d, " Result: {}.", names[0]);
        }
        let _ = write!(d, "\n   {} */\n", self.ops_doc(&it.f, !with));
        d
    }

    /// An item's declarations (header) and definitions (source): `NAME_f_with(t, args…,
    /// outputs…)` and `NAME_f(q, args…, outputs…)`, the arguments after q of NV each.
    pub(super) fn item(&self, it: &Item, nv: usize) -> (String, String) {
        let (ty, p) = (self.ty(), &self.prefix);
        let args: Vec<String> = it
            .args
            .iter()
            .map(|a| format!("const {ty} {a}[{nv}]"))
            .collect();
        let outs: Vec<String> = it.outs.iter().map(|o| self.out_decl(o)).collect();
        let inputs: Vec<String> = [format!("const {p}_trig *t")]
            .into_iter()
            .chain(args.iter().cloned())
            .collect();
        let decl = inputs.join(", ");
        let with_all: Vec<String> = inputs.iter().chain(&outs).cloned().collect();
        let plain_all: Vec<String> = [format!("const {ty} q[{}]", self.nq)]
            .into_iter()
            .chain(args.iter().cloned())
            .chain(outs.iter().cloned())
            .collect();
        let name = format!("{p}_{}", it.name);
        let with = format!("void {name}_with({})", with_all.join(", "));
        let plain = format!("void {name}({})", plain_all.join(", "));
        let names: Vec<&str> = ["t"].into_iter().chain(it.args.iter().copied()).collect();
        let pass = decl_names(&decl).join(", ");
        let entry = |k: usize| it.entries[k].clone();
        let (parts, mut body) = self.body(&it.f, &name, &names, &decl, &pass, &entry);
        for (l, x) in &it.consts {
            let _ = writeln!(body, "    {l} = {};", self.lit(*x));
        }
        let h = format!(
            "{}{with};\n{}{plain};\n\n",
            self.item_doc(it, true),
            self.item_doc(it, false)
        );
        let call: Vec<&str> = ["&t"]
            .into_iter()
            .chain(it.args.iter().copied())
            .chain(it.outs.iter().map(|o| o.0))
            .collect();
        let c = format!(
            "{parts}{with}\n{{\n{body}}}\n\n{plain}\n{{\n    {p}_trig t;\n{}    {name}_with({});\n}}\n\n",
            self.plain_fill(&it.f),
            call.join(", ")
        );
        (h, c)
    }
}
