//! The intermediate representation between the model and the emitters: hash-consed
//! expression graphs ([`graph`]), the one table of generated functions ([`Func`]), and a
//! robot's functions lowered to graphs ([`Lowered`], [`Function`]), which every emitter and
//! the numeric faces (simulation, printing of computations, identification) read, and a
//! graph's outputs compiled for repeated evaluation ([`Program`]).
//!
//! This stage knows the description only through the numbers `Lowered` carries.

mod functions;
pub mod graph;
mod program;
pub(crate) mod text;

pub use functions::Func;
use graph::{Graph, Id, Input, OpCount};
pub use program::Program;

/// An argument of a generated function (besides `p: &Params`).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Arg {
    /// `q` (read through the trig table `t` in the `_with` variant).
    Q,
    /// `qd`.
    Qd,
    /// `qdd`.
    Qdd,
    /// `tau`.
    Tau,
    /// `pi` (standard parameters).
    Pi,
}

impl Arg {
    /// The argument's name in generated code (`q`, `qd`, `qdd`, `tau`, `pi`).
    pub const fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::Pi => "pi",
        }
    }

    /// Its length: `N`, or `P` for π.
    pub const fn dim(self) -> Dim {
        match self {
            Arg::Pi => Dim::P,
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau => Dim::N,
        }
    }
}

/// A dimension of an output.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Dim {
    /// `N`.
    N,
    /// `P`.
    P,
    /// `PB`.
    Pb,
    /// A literal size.
    Lit(usize),
}

/// The shape of a function's result.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One scalar.
    Scalar,
    /// `[T; d]`.
    Vector(Dim),
    /// `[[T; cols]; rows]`.
    Matrix(Dim, Dim),
    /// A tuple of `count` matrices `[[T; cols]; rows]` (outputs one matrix after the other,
    /// each row-major).
    Matrices(usize, Dim, Dim),
}

/// One generated function: its graph and outputs (row-major).
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function (its name, arguments and shape).
    pub func: Func,
    /// What it computes and how (its doc comment).
    pub doc: String,
    /// The expression graph.
    pub graph: Graph,
    /// Output nodes, row-major.
    pub outputs: Vec<Id>,
}

impl Function {
    /// Name (`inertia`, …).
    pub fn name(&self) -> &'static str {
        self.func.name()
    }

    /// Arguments, in order.
    pub fn args(&self) -> &'static [Arg] {
        self.func.args()
    }

    /// Shape of the result.
    pub fn shape(&self) -> Shape {
        self.func.shape()
    }

    /// Operation counts of what is emitted (sin/cos excluded: see [`Lowered::sincos`]).
    pub fn ops(&self) -> OpCount {
        self.graph.count(&self.outputs)
    }

    /// The critical path of what is emitted: the longest chain of dependent `+ − × ÷ √`
    /// (see [`Graph::critical_path`]).
    pub fn critical_path(&self) -> usize {
        self.graph.critical_path(&self.outputs)
    }

    /// The generated doc's account of the cost, "Operations: … mul, … add/sub, … neg, … div, …
    /// sqrt; critical path …": the words both emitters write, with `trig` (the call that
    /// computes the joint trig table, when the function's plain form includes it) after it.
    pub fn ops_text(&self, trig: Option<(usize, &str)>) -> String {
        let o = self.ops();
        let trig = match trig {
            Some((k, call)) => format!("plus {k} sin_cos in `{call}`"),
            None => "no sin/cos".to_string(),
        };
        format!(
            "Operations: {} mul, {} add/sub, {} neg, {} div, {} sqrt; critical path {} (the \
             longest chain of dependent operations); {trig}.",
            o.mul,
            o.add,
            o.neg,
            o.div,
            o.sqrt,
            self.critical_path()
        )
    }

    /// Does it read `Params`?
    pub fn uses_params(&self) -> bool {
        self.graph
            .uses(&self.outputs, |i| matches!(i, Input::Param(_)))
    }

    /// Evaluates the graph in f64 for the given state (`q`, `qd`, `qdd`, `tau`, `pi` as
    /// needed; missing ones read as 0), parameter field values and joint offsets.
    pub fn eval(&self, lowered: &Lowered, x: &EvalInput<'_>) -> Vec<f64> {
        eval_graph(&self.graph, &self.outputs, &lowered.offsets, 0, x)
    }
}

/// Evaluates `outputs` of `graph` in f64 at the state `x` (missing entries read as 0), joint
/// i's angle being `q[first_joint + i]` plus `offsets[i]` (`first_joint` is 7 for a
/// free-flyer's configuration, 0 otherwise).
pub fn eval_graph(
    graph: &Graph,
    outputs: &[Id],
    offsets: &[f64],
    first_joint: usize,
    x: &EvalInput<'_>,
) -> Vec<f64> {
    let at = |v: &[f64], i: u32| v.get(i as usize).copied().unwrap_or(0.0);
    let angle = |i: u32| at(x.q, (first_joint + i as usize) as u32) + offsets[i as usize];
    graph.eval(outputs, &mut |inp| match inp {
        Input::Cos(i) => angle(i).cos(),
        Input::Sin(i) => angle(i).sin(),
        Input::Q(i) => at(x.q, i),
        Input::Qd(i) => at(x.qd, i),
        Input::Qdd(i) => at(x.qdd, i),
        Input::Sgn(i) => {
            let v = at(x.qd, i);
            if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
        Input::Tau(i) => at(x.tau, i),
        Input::Pi(i) => at(x.pi, i),
        Input::Param(i) => at(x.params, i),
    })
}

/// Inputs for [`Function::eval`].
#[derive(Clone, Copy, Debug, Default)]
pub struct EvalInput<'a> {
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub qd: &'a [f64],
    /// Joint accelerations.
    pub qdd: &'a [f64],
    /// Joint torques.
    pub tau: &'a [f64],
    /// Standard parameters.
    pub pi: &'a [f64],
    /// Values of the `Params` fields, in field order.
    pub params: &'a [f64],
}

/// A robot's model lowered to expression graphs, ready for emission.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// Robot name.
    pub name: String,
    /// Number of joints.
    pub n: usize,
    /// Number of standard parameters.
    pub p: usize,
    /// Number of base parameters.
    pub pb: usize,
    /// Which joints are revolute.
    pub revolute: Vec<bool>,
    /// Numeric joint offsets (θ or d added to q).
    pub offsets: Vec<f64>,
    /// `Params` fields: free symbols of the description, in declaration order.
    pub params: Vec<String>,
    /// Names of the standard parameters.
    pub std_names: Vec<String>,
    /// Names of the base parameters.
    pub base_names: Vec<String>,
    /// The functions, in emission order.
    pub functions: Vec<Function>,
    /// π (values of the standard parameters): constants, or a function of `Params`.
    pub pi: Function,
    /// π_b.
    pub pib: Function,
}

impl Lowered {
    /// The function `func`, if emitted.
    pub fn get(&self, func: Func) -> Option<&Function> {
        self.functions.iter().find(|f| f.func == func)
    }

    /// The size of a dimension.
    pub fn len(&self, d: Dim) -> usize {
        match d {
            Dim::N => self.n,
            Dim::P => self.p,
            Dim::Pb => self.pb,
            Dim::Lit(k) => k,
        }
    }

    /// Number of sin_cos evaluations in `Trig::new` (one per revolute joint).
    pub fn sincos(&self) -> usize {
        self.revolute.iter().filter(|r| **r).count()
    }
}

/// Per-function operation counts, `(name, ops)`, in emission order.
pub fn op_counts(lowered: &Lowered) -> Vec<(&'static str, OpCount)> {
    lowered
        .functions
        .iter()
        .map(|f| (f.name(), f.ops()))
        .collect()
}
