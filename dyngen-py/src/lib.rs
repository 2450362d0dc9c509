//! # dyngen-py
//!
//! The Python face of dyngen (`import dyngen`): a robot description loaded, lowered to the
//! expression graphs the code generator emits, and each function of the model evaluated on
//! numpy arrays of states, many states at once (a block of states per instruction, on all
//! cores, without the GIL); the printed equations, code generation and identification through
//! the same library calls as the command line. The Python package (`python/dyngen`) adds
//! what is easier in Python: SymPy expressions and Jupyter's rendering.
//!
//! Nothing here panics across the FFI boundary: every error of the library becomes a Python
//! exception with the library's message (file:line:col and a hint for a bad description).
#![warn(missing_docs)]

mod batch;
mod errors;

use batch::{Arg as BatchArg, Bad, Compiled, Layout};
use dyngen::ir::{Arg, Dim, Func, Lowered, Shape};
use dyngen::print::{Format, Part, Printout};
use dyngen::{Config, Error, Keep, Robot, SymbolicModel};
use errors::{py_err, DescriptionError};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyNotImplementedError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::collections::HashMap;
use std::path::PathBuf;

/// A robot model: the description read with its settings, and every function of the model
/// compiled for evaluation.
#[pyclass(subclass, frozen, module = "dyngen._dyngen")]
struct Model {
    path: PathBuf,
    config: Config,
    robot: Robot,
    /// The fixed-base model's lowered functions (`None` for a free-flyer).
    lowered: Option<Lowered>,
    /// The sizes of the inputs.
    layout: Layout,
    /// Each function of the model, compiled, by its `Func`.
    programs: HashMap<Func, Compiled>,
    /// π and π_b (a fixed base).
    pi: Option<Compiled>,
    pib: Option<Compiled>,
    /// The named frames (`frames=`): their placements, Jacobians and drifts, and their names.
    frames: Option<(Compiled, Vec<String>)>,
    /// The centre of mass, its Jacobian, the centroidal momentum matrix and its drift (when
    /// every symbol has a value).
    centroidal: Option<Compiled>,
    /// The contact dynamics (`contacts=`) and the contacts' names.
    contacts: Option<(Compiled, Vec<String>)>,
    /// The number of base parameters.
    pb: usize,
    /// Free symbols: `Params` fields that evaluation would need values of.
    free: Vec<String>,
    /// The robot's parameters: name and value (`None` for a free symbol).
    params: Vec<(String, Option<f64>)>,
}

/// A Python number or string as the exact text the description's reader takes (a float's
/// shortest round-trip decimal, which is read as that decimal's rational; a string as it is).
fn value_text(v: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyValueError::new_err(format!(
            "{what}: expected a number or an expression, not a bool"
        )));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(i.to_string());
    }
    match v.extract::<f64>() {
        Ok(x) if x.is_finite() => Ok(format!("{x:?}")),
        Ok(x) => Err(PyValueError::new_err(format!(
            "{what}: {x} is not finite: give a finite number"
        ))),
        Err(_) => Err(PyValueError::new_err(format!(
            "{what}: expected a number or an expression string, got {}",
            v.get_type().name()?
        ))),
    }
}

/// The load settings of `Model(...)` as a `Config`.
#[allow(clippy::too_many_arguments)] // (one per keyword of the Python signature)
fn load_config(
    tip: Option<String>,
    root: Option<String>,
    lock: Option<&Bound<'_, PyDict>>,
    gravity: Option<&Bound<'_, PyAny>>,
    params: Option<&Bound<'_, PyDict>>,
    floating: bool,
    frames: Option<Vec<String>>,
    contacts: Option<Vec<String>>,
) -> PyResult<Config> {
    let mut c = Config::new();
    c.face(dyngen::Face::Python);
    c.floating(floating);
    for f in frames.unwrap_or_default() {
        c.frame(f);
    }
    for f in contacts.unwrap_or_default() {
        c.contact(f);
    }
    if let Some(t) = tip {
        c.tip(t);
    }
    if let Some(r) = root {
        c.root(r);
    }
    if let Some(l) = lock {
        for (k, v) in l.iter() {
            let k: String = k.extract()?;
            let v = value_text(&v, &format!("lock[{k:?}]"))?;
            c.lock(k, v);
        }
    }
    if let Some(g) = gravity {
        let items: Vec<Bound<'_, PyAny>> = g
            .try_iter()
            .map_err(|_| PyValueError::new_err("gravity: expected three numbers [gx, gy, gz]"))?
            .collect::<PyResult<_>>()?;
        if items.len() != 3 {
            return Err(PyValueError::new_err(format!(
                "gravity: expected three numbers [gx, gy, gz], got {}",
                items.len()
            )));
        }
        let t = items
            .iter()
            .enumerate()
            .map(|(i, v)| value_text(v, &format!("gravity[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        c.gravity([t[0].clone(), t[1].clone(), t[2].clone()]);
    }
    if let Some(p) = params {
        for (k, v) in p.iter() {
            let k: String = k.extract()?;
            let v = value_text(&v, &format!("params[{k:?}]"))?;
            c.value(k, v);
        }
    }
    Ok(c)
}

/// Issues each warning as a Python `UserWarning`.
fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    for w in warnings {
        let msg = std::ffi::CString::new(w.replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, &category, &msg, 1)?;
    }
    Ok(())
}

/// The model's functions that Python names, by name.
fn func_named(name: &str) -> Option<Func> {
    Func::ALL.iter().copied().find(|f| f.name() == name)
}

/// The shape of one result of `func` (a tuple of matrices gives one matrix's shape).
fn result_shape(l: &Layout, pb: usize, func: Func) -> (usize, Vec<usize>) {
    let len = |d: Dim| match d {
        Dim::N => l.nv,
        Dim::P => l.p,
        Dim::Pb => pb,
        Dim::Lit(k) => k,
    };
    match func.shape() {
        Shape::Scalar => (1, vec![]),
        Shape::Vector(d) => (1, vec![len(d)]),
        Shape::Matrix(r, c) => (1, vec![len(r), len(c)]),
        Shape::Matrices(k, r, c) => (k, vec![len(r), len(c)]),
    }
}

fn arg_name(a: Arg) -> &'static str {
    match a {
        Arg::Q => "q",
        Arg::Qd => "qd",
        Arg::Qdd => "qdd",
        Arg::Tau => "tau",
        Arg::Pi => "pi",
    }
}

/// What a model is evaluated with.
struct Built {
    lowered: Option<Lowered>,
    layout: Layout,
    programs: HashMap<Func, Compiled>,
    pi: Option<Compiled>,
    pib: Option<Compiled>,
    extras: Extras,
}

/// The named frames', the centroidal and the contact dynamics' graphs of `robot`, compiled
/// (`None` for the frames and the contacts when none is named).
struct Extras {
    frames: Option<(Compiled, Vec<String>)>,
    centroidal: Option<Compiled>,
    contacts: Option<(Compiled, Vec<String>)>,
}

/// The extras of `robot` (whose model is `fm`, built when `None` and needed).
fn extras(
    robot: &Robot,
    leaves: &dyngen::lower::Leaves,
    layout: &Layout,
    fm: Option<&dyngen::lower::floating::FloatingModel>,
) -> Result<Extras, Error> {
    let mut frames = None;
    let mut contacts = None;
    if !robot.frames().is_empty() {
        let fr = dyngen::lower::named_frames::named_frames(leaves, robot)?;
        let names = robot.frames().iter().map(|f| f.name.clone()).collect();
        if !robot.contacts().is_empty() {
            let built;
            let fm = match fm {
                Some(fm) => fm,
                None => {
                    built = dyngen::lower::floating::FloatingModel::new(leaves, robot)?;
                    &built
                }
            };
            let (g, outs) = dyngen::lower::contacts::contact_dynamics(robot, fm, &fr);
            let names = robot
                .contacts()
                .iter()
                .map(|&c| robot.frames()[c].name.clone())
                .collect();
            contacts = Some((Compiled::new(layout, &g, &outs)?, names));
        }
        frames = Some((Compiled::new(layout, &fr.0, &fr.1)?, names));
    }
    let (g, outs) = dyngen::lower::named_frames::centroidal(leaves, robot)?;
    Ok(Extras {
        frames,
        centroidal: Some(Compiled::new(layout, &g, &outs)?),
        contacts,
    })
}

/// A fixed-base robot: every function the code generator emits, compiled.
fn build_fixed(robot: &Robot) -> Result<Built, Error> {
    let lowered = dyngen::lower::lower(robot)?;
    let n = lowered.n;
    let layout = Layout {
        nj: n,
        nq: n,
        nv: n,
        first: 0,
        p: lowered.p,
        params: lowered.params.len(),
        offsets: lowered.offsets.clone(),
        floating: false,
    };
    let mut programs = HashMap::new();
    for f in &lowered.functions {
        programs.insert(f.func, Compiled::new(&layout, &f.graph, &f.outputs)?);
    }
    let pi = Compiled::new(&layout, &lowered.pi.graph, &lowered.pi.outputs)?;
    let pib = Compiled::new(&layout, &lowered.pib.graph, &lowered.pib.outputs)?;
    // Frames and centroidal quantities need every symbol's value.
    let extras = match robot.param_values(&[]).and_then(|values| {
        let leaves = dyngen::lower::Leaves::new(robot, &values, &[])?;
        extras(robot, &leaves, &layout, None)
    }) {
        Ok(x) => x,
        Err(_) if !lowered.params.is_empty() => Extras {
            frames: None,
            centroidal: None,
            contacts: None,
        },
        Err(e) => return Err(e),
    };
    Ok(Built {
        lowered: Some(lowered),
        layout,
        programs,
        pi: Some(pi),
        pib: Some(pib),
        extras,
    })
}

/// A free-flyer (Pinocchio's conventions, as `dyngen eval --floating`): τ, B, C, g, h, the
/// forward dynamics, B⁻¹ and the derivatives, from the recursions of
/// `dyngen::lower::floating` (friction included where the description has it).
fn build_floating(robot: &Robot) -> Result<Built, Error> {
    use dyngen::lower::floating::FloatingModel;
    let values = robot.param_values(&[])?;
    let leaves = dyngen::lower::Leaves::new(robot, &values, &[])?;
    let fm = FloatingModel::new(&leaves, robot)?;
    let offsets = robot
        .coordinates()
        .into_iter()
        .map(|i| dyngen::lower::offset_value(robot, i, &values))
        .collect::<Result<Vec<f64>, Error>>()?;
    let layout = Layout {
        nj: fm.nv - 6,
        nq: fm.nq,
        nv: fm.nv,
        first: 7,
        p: 0,
        params: 0,
        offsets,
        floating: true,
    };
    let coriolis = dyngen::lower::named_frames::coriolis(&leaves, robot)?;
    let graphs = [
        (Func::InverseDynamics, fm.tau.clone()),
        (Func::Inertia, fm.inertia.clone()),
        (Func::Coriolis, coriolis),
        (Func::Gravity, fm.gravity.clone()),
        (Func::NonlinearEffects, fm.nonlinear_effects.clone()),
        (Func::ForwardDynamics, fm.forward_dynamics.clone()),
        (Func::InertiaInverse, fm.inertia_inverse()),
        (
            Func::InverseDynamicsDerivatives,
            fm.inverse_dynamics_derivatives(),
        ),
        (
            Func::ForwardDynamicsDerivatives,
            fm.forward_dynamics_derivatives(),
        ),
    ];
    let mut programs = HashMap::new();
    for (f, (g, outs)) in graphs {
        programs.insert(f, Compiled::new(&layout, &g, &outs)?);
    }
    let extras = extras(robot, &leaves, &layout, Some(&fm))?;
    Ok(Built {
        lowered: None,
        layout,
        programs,
        pi: None,
        pib: None,
        extras,
    })
}

impl Model {
    /// The error for what a free-flyer does not have here.
    fn fixed_only(&self, what: &str) -> PyErr {
        PyNotImplementedError::new_err(format!(
            "`{what}` is not available for a floating base in the Python package (it has \
             inverse_dynamics, inertia, coriolis, gravity, nonlinear_effects, \
             forward_dynamics, inertia_inverse, the derivatives, frames and centroidal)"
        ))
    }

    /// The robot with `keep` (for printing with symbols).
    fn robot_keeping(&self, symbolic: bool) -> PyResult<Robot> {
        if !symbolic {
            return Ok(self.robot.clone());
        }
        let mut c = self.config.clone();
        c.keep(Keep::All);
        Robot::from_file(&self.path, &c).map_err(py_err)
    }

    /// Free symbols left: evaluation needs a value for each.
    fn check_bound(&self) -> PyResult<()> {
        if self.free.is_empty() {
            return Ok(());
        }
        let list = self
            .free
            .iter()
            .map(|p| format!("`{p}`"))
            .collect::<Vec<_>>()
            .join(", ");
        Err(PyValueError::new_err(format!(
            "{}: evaluation needs a value for every symbol; without one: {list} (give each in \
             the description's `params:` or with `dyngen.Model(..., params={{\"NAME\": VALUE}})`)",
            self.robot.name()
        )))
    }

    /// `func` at the states of `args` (each a 1-D array of one state or a 2-D array of
    /// states), in the shapes of its result.
    fn call(
        &self,
        py: Python<'_>,
        func: Func,
        args: &[Bound<'_, PyAny>],
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.check_bound()?;
        let c = self.programs.get(&func).ok_or_else(|| {
            if self.layout.floating {
                self.fixed_only(func.name())
            } else {
                PyNotImplementedError::new_err(format!(
                    "`{}` is not available for {}",
                    func.name(),
                    self.robot.name()
                ))
            }
        })?;
        let (out, count, batched) = self.run(py, c, func.name(), func.args(), args, threads)?;
        shaped(py, &self.layout, self.pb, func, out, count, batched)
    }

    /// The compiled `c` (called `name`, taking `kinds`) at the states of `args`: the outputs
    /// of each state one after the other, the number of states, and whether they were given
    /// as a batch (2-D arrays).
    fn run(
        &self,
        py: Python<'_>,
        c: &Compiled,
        name: &str,
        kinds: &[Arg],
        args: &[Bound<'_, PyAny>],
        threads: Option<usize>,
    ) -> PyResult<(Vec<f64>, usize, bool)> {
        let l = &self.layout;
        if kinds.len() != args.len() {
            return Err(PyValueError::new_err(format!(
                "`{}` takes {} arguments ({}), got {}",
                name,
                kinds.len(),
                kinds
                    .iter()
                    .map(|a| arg_name(*a))
                    .collect::<Vec<_>>()
                    .join(", "),
                args.len()
            )));
        }
        // Each argument as a contiguous f64 buffer, and the number of states.
        let mut arrays = Vec::with_capacity(args.len());
        let mut states: Option<(usize, bool)> = None;
        for (a, x) in kinds.iter().zip(args) {
            let name = arg_name(*a);
            let w = l.width_of(*a);
            let arr = Held::of(x).map_err(|_| {
                PyValueError::new_err(format!(
                    "`{name}`: expected an array of numbers of shape ({w},) or (N, {w})"
                ))
            })?;
            let shape = arr.shape();
            let (count, batched) = match shape.as_slice() {
                [k] if *k == w => (1, false),
                [s, k] if *k == w => (*s, true),
                _ => {
                    let what = match a {
                        Arg::Pi => "standard parameters".to_string(),
                        Arg::Q if l.floating => {
                            "configuration values (the base's position and quaternion x, y, z, \
                             w, then the joints)"
                                .to_string()
                        }
                        _ if l.floating => {
                            "velocity coordinates (the base's 6, then the joints)".to_string()
                        }
                        _ if l.nv == self.robot.n() => "joints".to_string(),
                        _ => "coordinates".to_string(),
                    };
                    let got = match shape.as_slice() {
                        [k] => format!("{k} values"),
                        s => format!(
                            "shape ({})",
                            s.iter()
                                .map(|d| d.to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    };
                    return Err(PyValueError::new_err(format!(
                        "`{name}` has {got} but the robot has {w} {what}: give {w} values, or \
                         an array of shape (N, {w}) for N states"
                    )));
                }
            };
            match states {
                None => states = Some((count, batched)),
                Some((s, b)) if s == count && b == batched => {}
                Some((s, b)) => {
                    let first = arg_name(kinds[0]);
                    let said = |k: usize, b: bool| {
                        if b {
                            format!("{k} states")
                        } else {
                            "one state".to_string()
                        }
                    };
                    return Err(PyValueError::new_err(format!(
                        "`{name}` has {} but `{first}` has {}: give the same number of states \
                         to every argument",
                        said(count, batched),
                        said(s, b)
                    )));
                }
            }
            arrays.push(arr);
        }
        let slices: Vec<&[f64]> = arrays.iter().map(Held::values).collect();
        let (count, batched) = states.unwrap_or((1, false));
        let bargs: Vec<BatchArg<'_>> = kinds
            .iter()
            .zip(&slices)
            .map(|(a, d)| BatchArg {
                kind: *a,
                data: d,
                width: l.width_of(*a),
            })
            .collect();
        let nout = c.outputs();
        // (Releasing the GIL costs more than a few states take.)
        let out = if count < 64 {
            batch::eval(c, l, &bargs, count, threads)
        } else {
            py.allow_threads(|| batch::eval(c, l, &bargs, count, threads))
        };
        let out = out.map_err(|e| {
            let at = |state: usize| {
                if batched {
                    format!("state {} (row {}), ", state + 1, state)
                } else {
                    String::new()
                }
            };
            PyValueError::new_err(match e {
                Bad::NotFinite {
                    arg,
                    state,
                    index,
                    value,
                } => format!(
                    "`{}`: {}entry {index} is {value}: give finite numbers",
                    arg_name(kinds[arg]),
                    at(state)
                ),
                Bad::Quaternion { state, norm } => format!(
                    "`q`: {}the base orientation q[3:7] (x, y, z, w) has norm {norm}, not \
                         1: give a unit quaternion",
                    at(state)
                ),
            })
        })?;
        debug_assert_eq!(out.len(), count * nout);
        Ok((out, count, batched))
    }

    /// `qd`, or zeros shaped as `q` (one state or a batch) for a function of q and q̇.
    fn velocity_or_zeros<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if let Some(v) = qd {
            return Ok(v.clone());
        }
        let shape = Held::of(q)?.shape();
        let nv = self.layout.nv;
        let zeros = match shape.as_slice() {
            [s, _] => ArrayD::<f64>::zeros(IxDyn(&[*s, nv])),
            _ => ArrayD::<f64>::zeros(IxDyn(&[nv])),
        };
        Ok(zeros.into_pyarray(py).into_any())
    }
}

/// Splits each state's outputs `out` (`per` values a state) into the named numpy arrays of
/// `parts` (`(name, shape of one state)`, in output order).
fn split_parts<'py>(
    py: Python<'py>,
    out: &[f64],
    count: usize,
    batched: bool,
    parts: &[(String, Vec<usize>)],
) -> PyResult<Bound<'py, PyDict>> {
    let per: usize = parts.iter().map(|(_, s)| s.iter().product::<usize>()).sum();
    let d = PyDict::new(py);
    let mut at = 0;
    for (name, one) in parts {
        let len: usize = one.iter().product();
        let mut v = Vec::with_capacity(count * len);
        for k in 0..count {
            v.extend_from_slice(&out[k * per + at..k * per + at + len]);
        }
        let mut shape = Vec::new();
        if batched {
            shape.push(count);
        }
        shape.extend(one);
        let a = ArrayD::from_shape_vec(IxDyn(&shape), v)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        d.set_item(name, a.into_pyarray(py))?;
        at += len;
    }
    Ok(d)
}

/// An argument's values: a small float64 array copied (without numpy's borrow tracking, which
/// costs more than the copy), any other array-like read through numpy (in place when
/// C-contiguous float64, else converted to a row-major copy).
enum Held<'py> {
    Copied(Vec<f64>, Vec<usize>),
    Numpy(PyArrayLikeDyn<'py, f64, AllowTypeChange>, Option<Vec<f64>>),
}

impl<'py> Held<'py> {
    /// Up to this many values are copied.
    const COPY: usize = 4096;

    fn of(x: &Bound<'py, PyAny>) -> PyResult<Held<'py>> {
        if let Ok(a) = x.downcast::<numpy::PyArrayDyn<f64>>() {
            if a.len() <= Self::COPY && a.is_c_contiguous() {
                if let Ok(v) = numpy::PyArrayMethods::to_vec(a) {
                    return Ok(Held::Copied(v, a.shape().to_vec()));
                }
            }
        }
        let arr: PyArrayLikeDyn<'py, f64, AllowTypeChange> = x.extract()?;
        let copy = match arr.as_slice() {
            Ok(_) if arr.is_c_contiguous() => None,
            _ => Some(arr.as_array().iter().copied().collect()),
        };
        Ok(Held::Numpy(arr, copy))
    }

    fn shape(&self) -> Vec<usize> {
        match self {
            Held::Copied(_, s) => s.clone(),
            Held::Numpy(a, _) => a.shape().to_vec(),
        }
    }

    fn values(&self) -> &[f64] {
        match self {
            Held::Copied(v, _) => v,
            Held::Numpy(_, Some(v)) => v,
            // (`of` checked that the slice exists.)
            Held::Numpy(a, None) => a.as_slice().unwrap_or_default(),
        }
    }
}

/// The flat results `out` (`count` states, each one result of `func`) as numpy arrays.
fn shaped(
    py: Python<'_>,
    l: &Layout,
    pb: usize,
    func: Func,
    out: Vec<f64>,
    count: usize,
    batched: bool,
) -> PyResult<PyObject> {
    let (k, one) = result_shape(l, pb, func);
    let per: usize = one.iter().product();
    let mut shape = Vec::with_capacity(one.len() + 1);
    if batched {
        shape.push(count);
    }
    shape.extend(&one);
    let array = |v: Vec<f64>| -> PyResult<PyObject> {
        if shape.is_empty() {
            return Ok(v[0].into_pyobject(py)?.into_any().unbind());
        }
        let a = ArrayD::from_shape_vec(IxDyn(&shape), v)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py).into_any().unbind())
    };
    if k == 1 {
        return array(out);
    }
    // A tuple: each state's outputs are the k matrices one after the other.
    let mut parts = vec![Vec::with_capacity(count * per); k];
    for s in out.chunks(k * per) {
        for (j, p) in parts.iter_mut().enumerate() {
            p.extend_from_slice(&s[j * per..(j + 1) * per]);
        }
    }
    let items = parts.into_iter().map(array).collect::<PyResult<Vec<_>>>()?;
    Ok(PyTuple::new(py, items)?.into_any().unbind())
}

/// A polynomial for SymPy: its terms `(numerator, denominator, [(symbol, exponent), …])`.
type Terms = Vec<(String, String, Vec<(usize, u32)>)>;

/// The parts of `only` (names as `dyngen print --only` takes them), or the model's.
fn parts_of(only: Option<Vec<String>>) -> PyResult<Vec<Part>> {
    match only {
        Some(list) => Part::parse_list(&list.join(",")).map_err(PyValueError::new_err),
        None => Ok(Part::MODEL.to_vec()),
    }
}

#[pymethods]
impl Model {
    /// Model(path, tip=None, root=None, lock=None, gravity=None, params=None)
    ///
    /// Reads the description at `path` (YAML, or URDF by its extension) with the settings of
    /// the command line's flags: the URDF chain from `root` to `tip`, `lock` joints at values
    /// (`{"joint": 0.1}`), `gravity` replacing the description's (`[0, 0, -9.81]`), `params`
    /// giving parameters values (`{"m2": 1.5}`; a string is read as an exact expression,
    /// `"pi/2"`). Raises `dyngen.DescriptionError` for a description that cannot be read
    /// (file:line:col and a hint). `floating=True`: the root link moves freely (URDF; a
    /// free-flyer in Pinocchio's conventions, q = [position, quaternion x, y, z, w, joints]).
    #[new]
    // (One argument per keyword of the Python signature.)
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (path, *, tip=None, root=None, lock=None, gravity=None, params=None, floating=false, frames=None, contacts=None))]
    fn new(
        py: Python<'_>,
        path: PathBuf,
        tip: Option<String>,
        root: Option<String>,
        lock: Option<&Bound<'_, PyDict>>,
        gravity: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, PyDict>>,
        floating: bool,
        frames: Option<Vec<String>>,
        contacts: Option<Vec<String>>,
    ) -> PyResult<Model> {
        let config = load_config(tip, root, lock, gravity, params, floating, frames, contacts)?;
        let p = path.clone();
        let c = config.clone();
        let (robot, built) = py
            .allow_threads(move || -> Result<_, Error> {
                let robot = Robot::from_file(&p, &c)?;
                let built = match robot.floating() {
                    Some(_) => build_floating(&robot)?,
                    None => build_fixed(&robot)?,
                };
                Ok((robot, built))
            })
            .map_err(py_err)?;
        let Built {
            lowered,
            layout,
            programs,
            pi,
            pib,
            extras,
        } = built;
        let mut warnings: Vec<String> = robot.warnings().to_vec();
        warnings.extend(dyngen::print::unchecked_conditions(&robot));
        warn_all(py, &warnings)?;
        let values = robot.param_values(&[]).map_err(py_err)?;
        let params = robot
            .params()
            .iter()
            .map(|p| (p.name.clone(), values.get(&p.var).copied()))
            .collect();
        let (pb, free) = match &lowered {
            Some(l) => (l.pb, l.params.clone()),
            None => (0, Vec::new()),
        };
        Ok(Model {
            path,
            config,
            robot,
            lowered,
            layout,
            programs,
            pi,
            pib,
            frames: extras.frames,
            centroidal: extras.centroidal,
            contacts: extras.contacts,
            pb,
            free,
            params,
        })
    }

    /// Number of coordinates (joints, less the followers of coupled joints; a free-flyer's
    /// velocity coordinates, 6 + joints).
    #[getter]
    fn n(&self) -> usize {
        self.layout.nv
    }

    /// Size of a configuration q (n, or 7 + joints for a free-flyer).
    #[getter]
    fn nq(&self) -> usize {
        self.layout.nq
    }

    /// Size of a velocity q̇ (n).
    #[getter]
    fn nv(&self) -> usize {
        self.layout.nv
    }

    /// Does the base float (a free-flyer)?
    #[getter]
    fn floating(&self) -> bool {
        self.layout.floating
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// The description's path, as given.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The coordinates' names (URDF joint names, else link names, else `joint{k}`).
    #[getter]
    fn joints(&self) -> Vec<String> {
        let mut names = Vec::new();
        if self.layout.floating {
            names.push("root_joint".to_string());
        }
        names.extend(self.robot.joint_names());
        names
    }

    /// The description's parameters, `{name: value}` (`None` for a free symbol).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.params {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The names of the standard parameters (the order of `pi` and of the regressor's
    /// columns).
    #[getter]
    fn pi_names(&self) -> Vec<String> {
        self.lowered
            .as_ref()
            .map_or_else(Vec::new, |l| l.std_names.clone())
    }

    /// The names of the base parameters (the order of `pib` and of the base regressor's
    /// columns).
    #[getter]
    fn pib_names(&self) -> Vec<String> {
        self.lowered
            .as_ref()
            .map_or_else(Vec::new, |l| l.base_names.clone())
    }

    /// The standard parameters π of the description.
    #[getter]
    fn pi(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.check_bound()?;
        let c = self.pi.as_ref().ok_or_else(|| self.fixed_only("pi"))?;
        let v = batch::eval(c, &self.layout, &[], 1, Some(1))
            .map_err(|_| PyValueError::new_err("π is not finite"))?;
        Ok(v.into_pyarray(py).into_any().unbind())
    }

    /// The base parameters π_b = K π of the description.
    #[getter]
    fn pib(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.check_bound()?;
        let c = self.pib.as_ref().ok_or_else(|| self.fixed_only("pib"))?;
        let v = batch::eval(c, &self.layout, &[], 1, Some(1))
            .map_err(|_| PyValueError::new_err("π_b is not finite"))?;
        Ok(v.into_pyarray(py).into_any().unbind())
    }

    /// The names of the functions `evaluate` takes.
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        Func::ALL
            .iter()
            .filter(|f| self.programs.contains_key(f))
            .map(|f| f.name())
            .collect()
    }

    /// evaluate(name, *args, threads=None)
    ///
    /// The function `name` of the model (`"inverse_dynamics"`, `"inertia"`, …: see
    /// `functions`) at the states of `args`, each a 1-D array (one state) or a 2-D array of
    /// N states (rows); the result has the function's shape, with N in front for N states.
    /// States are evaluated in parallel on `threads` threads (default: every core, or the
    /// environment's `DYNGEN_NUM_THREADS`), without the GIL.
    #[pyo3(signature = (name, *args, threads=None))]
    fn evaluate(
        &self,
        py: Python<'_>,
        name: &str,
        args: &Bound<'_, PyTuple>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        let func = func_named(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "no function `{name}`; the functions are {}",
                self.functions().join(", ")
            ))
        })?;
        if matches!(func, Func::StandardParameters | Func::BaseParameterValues) {
            return match func {
                Func::StandardParameters => self.pi(py),
                _ => self.pib(py),
            };
        }
        let args: Vec<Bound<'_, PyAny>> = args.iter().collect();
        self.call(py, func, &args, threads)
    }

    /// The joint-space inertia matrix B(q): (n, n), or (N, n, n).
    #[pyo3(signature = (q, *, threads=None))]
    fn inertia(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::Inertia, std::slice::from_ref(q), threads)
    }

    /// C(q, q̇) in Christoffel form: (n, n), or (N, n, n).
    #[pyo3(signature = (q, qd, *, threads=None))]
    fn coriolis(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::Coriolis, &[q.clone(), qd.clone()], threads)
    }

    /// The gravity torques g(q): (n,), or (N, n).
    #[pyo3(signature = (q, *, threads=None))]
    fn gravity(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::Gravity, std::slice::from_ref(q), threads)
    }

    /// The friction torques F_v q̇ + F_s sgn(q̇).
    #[pyo3(signature = (qd, *, threads=None))]
    fn friction(
        &self,
        py: Python<'_>,
        qd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::Friction, std::slice::from_ref(qd), threads)
    }

    /// h(q, q̇) = C q̇ + g + friction.
    #[pyo3(signature = (q, qd, *, threads=None))]
    fn nonlinear_effects(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::NonlinearEffects,
            &[q.clone(), qd.clone()],
            threads,
        )
    }

    /// τ = B(q) q̈ + C(q, q̇) q̇ + g(q) + friction: (n,), or (N, n).
    #[pyo3(signature = (q, qd, qdd, *, threads=None))]
    fn inverse_dynamics(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::InverseDynamics,
            &[q.clone(), qd.clone(), qdd.clone()],
            threads,
        )
    }

    /// q̈ = B(q)⁻¹ (τ − C q̇ − g − friction): (n,), or (N, n).
    #[pyo3(signature = (q, qd, tau, *, threads=None))]
    fn forward_dynamics(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::ForwardDynamics,
            &[q.clone(), qd.clone(), tau.clone()],
            threads,
        )
    }

    /// B(q)⁻¹.
    #[pyo3(signature = (q, *, threads=None))]
    fn inertia_inverse(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::InertiaInverse, std::slice::from_ref(q), threads)
    }

    /// The end-effector pose, a 4×4 homogeneous transform: (4, 4), or (N, 4, 4).
    #[pyo3(signature = (q, *, threads=None))]
    fn forward_kinematics(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::ForwardKinematics,
            std::slice::from_ref(q),
            threads,
        )
    }

    /// The geometric Jacobian of the end effector (rows v then ω, world frame): (6, n).
    #[pyo3(signature = (q, *, threads=None))]
    fn jacobian(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::Jacobian, std::slice::from_ref(q), threads)
    }

    /// J̇(q, q̇) q̇: (6,), or (N, 6).
    #[pyo3(signature = (q, qd, *, threads=None))]
    fn jacobian_dot_qdot(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::JacobianDotQdot, &[q.clone(), qd.clone()], threads)
    }

    /// T = ½ q̇ᵀ B q̇: a float, or (N,).
    #[pyo3(signature = (q, qd, *, threads=None))]
    fn kinetic_energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::KineticEnergy, &[q.clone(), qd.clone()], threads)
    }

    /// U(q): a float, or (N,).
    #[pyo3(signature = (q, *, threads=None))]
    fn potential_energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::PotentialEnergy, std::slice::from_ref(q), threads)
    }

    /// (∂τ/∂q, ∂τ/∂q̇), each (n, n) or (N, n, n); ∂τ/∂q̈ is B.
    #[pyo3(signature = (q, qd, qdd, *, threads=None))]
    fn inverse_dynamics_derivatives(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::InverseDynamicsDerivatives,
            &[q.clone(), qd.clone(), qdd.clone()],
            threads,
        )
    }

    /// (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = B⁻¹), each (n, n) or (N, n, n).
    #[pyo3(signature = (q, qd, tau, *, threads=None))]
    fn forward_dynamics_derivatives(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::ForwardDynamicsDerivatives,
            &[q.clone(), qd.clone(), tau.clone()],
            threads,
        )
    }

    /// ∂g/∂q: (n, n), or (N, n, n).
    #[pyo3(signature = (q, *, threads=None))]
    fn gravity_jacobian(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::GravityJacobian, std::slice::from_ref(q), threads)
    }

    /// Y(q, q̇, q̈) with τ = Y π (columns in the order of ``pi_names``).
    #[pyo3(signature = (q, qd, qdd, *, threads=None))]
    fn regressor(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::Regressor,
            &[q.clone(), qd.clone(), qdd.clone()],
            threads,
        )
    }

    /// Y_b(q, q̇, q̈) with τ = Y_b π_b (columns in the order of ``pib_names``).
    #[pyo3(signature = (q, qd, qdd, *, threads=None))]
    fn base_regressor(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(
            py,
            Func::BaseRegressor,
            &[q.clone(), qd.clone(), qdd.clone()],
            threads,
        )
    }

    /// π_b = K π for standard parameters π (one vector, or N as rows).
    #[pyo3(signature = (pi, *, threads=None))]
    fn base_parameters(
        &self,
        py: Python<'_>,
        pi: &Bound<'_, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<PyObject> {
        self.call(py, Func::BaseParameters, std::slice::from_ref(pi), threads)
    }

    /// frames(q, qd=None, *, threads=None)
    ///
    /// The frames named with `Model(..., frames=["LINK", …])` (URDF links), as `dyngen eval
    /// --frames`: `{name: {"pose": (4, 4), "J": (6, nv), "Jdot_qd": (6,)}}` (N in front for N
    /// states): the placement in the world, the geometric Jacobian (rows v then ω, world axes,
    /// at the frame's origin) and J̇ q̇; `qd` zero when not given.
    #[pyo3(signature = (q, qd=None, *, threads=None))]
    fn frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (c, names) = self.frames.as_ref().ok_or_else(|| {
            PyValueError::new_err(
                "no frames are named: give them at loading, `dyngen.Model(path, \
                 frames=[\"LINK\", …])`",
            )
        })?;
        let qd = self.velocity_or_zeros(py, q, qd)?;
        let (out, count, batched) = self.run(
            py,
            c,
            "frames",
            &[Arg::Q, Arg::Qd],
            &[q.clone(), qd],
            threads,
        )?;
        let nv = self.layout.nv;
        let per = dyngen::lower::named_frames::per_frame(nv);
        let total = per * names.len();
        let d = PyDict::new(py);
        for (f, name) in names.iter().enumerate() {
            let (mut pose, mut jac, mut drift) = (Vec::new(), Vec::new(), Vec::new());
            for k in 0..count {
                let o = &out[k * total + f * per..k * total + (f + 1) * per];
                let (p, rot) = (&o[..3], &o[3..12]);
                for i in 0..3 {
                    pose.extend_from_slice(&rot[3 * i..3 * i + 3]);
                    pose.push(p[i]);
                }
                pose.extend_from_slice(&[0.0, 0.0, 0.0, 1.0]);
                jac.extend_from_slice(&o[12..12 + 6 * nv]);
                drift.extend_from_slice(&o[12 + 6 * nv..]);
            }
            let parts = [
                ("pose", vec![4, 4], pose),
                ("J", vec![6, nv], jac),
                ("Jdot_qd", vec![6], drift),
            ];
            let e = PyDict::new(py);
            for (key, one, v) in parts {
                let mut shape = if batched { vec![count] } else { Vec::new() };
                shape.extend(one);
                let a = ArrayD::from_shape_vec(IxDyn(&shape), v)
                    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
                e.set_item(key, a.into_pyarray(py))?;
            }
            d.set_item(name, e)?;
        }
        Ok(d)
    }

    /// contact_dynamics(q, qd, tau, *, threads=None)
    ///
    /// The dynamics with the point contacts of `Model(..., contacts=["LINK", …])` held (each
    /// contact's acceleration zero), as `dyngen eval --contacts`: `{"qdd": (nv,), "forces":
    /// {name: (3,)}}` (N in front for N states), the forces on the robot in world axes.
    #[pyo3(signature = (q, qd, tau, *, threads=None))]
    fn contact_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.check_bound()?;
        let (c, names) = self.contacts.as_ref().ok_or_else(|| {
            PyValueError::new_err(
                "no contacts are named: give them at loading, `dyngen.Model(path, \
                 contacts=[\"LINK\", …])`",
            )
        })?;
        let args = [q.clone(), qd.clone(), tau.clone()];
        let (out, count, batched) = self.run(
            py,
            c,
            "contact_dynamics",
            &[Arg::Q, Arg::Qd, Arg::Tau],
            &args,
            threads,
        )?;
        let mut parts = vec![("qdd".to_string(), vec![self.layout.nv])];
        // (Keys no link name can take.)
        parts.extend(names.iter().map(|n| (format!("force {n}"), vec![3])));
        let all = split_parts(py, &out, count, batched, &parts)?;
        let d = PyDict::new(py);
        let forces = PyDict::new(py);
        for n in names {
            if let Some(f) = all.get_item(format!("force {n}"))? {
                forces.set_item(n, f)?;
            }
        }
        d.set_item("qdd", all.get_item("qdd")?)?;
        d.set_item("forces", forces)?;
        Ok(d)
    }

    /// centroidal(q, qd=None, *, threads=None)
    ///
    /// The centre of mass and the centroidal quantities, as `dyngen eval` prints them: `{"com":
    /// (3,), "Jcom": (3, nv), "Ag": (6, nv), "dAg_v": (6,)}` (N in front for N states): the
    /// centre of mass in the world, its Jacobian, the centroidal momentum matrix A_G and
    /// Ȧ_G q̇; `qd` zero when not given.
    #[pyo3(signature = (q, qd=None, *, threads=None))]
    fn centroidal<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.check_bound()?;
        let c = self.centroidal.as_ref().ok_or_else(|| {
            PyValueError::new_err("the centroidal quantities need a value for every symbol")
        })?;
        let qd = self.velocity_or_zeros(py, q, qd)?;
        let (out, count, batched) = self.run(
            py,
            c,
            "centroidal",
            &[Arg::Q, Arg::Qd],
            &[q.clone(), qd],
            threads,
        )?;
        let nv = self.layout.nv;
        let parts = [
            ("com".to_string(), vec![3]),
            ("Jcom".to_string(), vec![3, nv]),
            ("Ag".to_string(), vec![6, nv]),
            ("dAg_v".to_string(), vec![6]),
        ];
        split_parts(py, &out, count, batched, &parts)
    }

    /// text(only=None, symbolic=False, expand=False)
    ///
    /// The model's equations as `dyngen print` writes them: `only` a list of parts (`"B"`,
    /// `"c"`, `"C"`, `"g"`, `"friction"`, `"tau"`, `"energy"`, `"J"`, `"contact"`, `"Y"`,
    /// `"pi"`, `"base"`), `symbolic` keeps every parameter a symbol, `expand` expands the
    /// closed forms of a long chain (printed otherwise as computations).
    #[pyo3(signature = (only=None, symbolic=false, expand=false))]
    fn text(
        &self,
        py: Python<'_>,
        only: Option<Vec<String>>,
        symbolic: bool,
        expand: bool,
    ) -> PyResult<String> {
        self.render(py, only, symbolic, expand, Format::Text)
    }

    /// latex(only=None, symbolic=False, expand=False)
    ///
    /// The equations as a standalone LaTeX document (`dyngen print --format latex`); the
    /// arguments as for `text`.
    #[pyo3(signature = (only=None, symbolic=false, expand=false))]
    fn latex(
        &self,
        py: Python<'_>,
        only: Option<Vec<String>>,
        symbolic: bool,
        expand: bool,
    ) -> PyResult<String> {
        self.render(py, only, symbolic, expand, Format::Latex)
    }

    /// The closed forms of `parts` for SymPy (used by `Model.sympy`): `(symbols, entries)`
    /// with `symbols` the names of the variables, and `entries` a dict part → nested lists
    /// (entries of a vector or matrix) of polynomials, each a list of terms `(numerator,
    /// denominator, [(symbol index, exponent), …])`, numerator and denominator as decimal
    /// strings; a coefficient known only in f64 has denominator `""` and its value as the
    /// numerator. Also the angles: `(cos index, sin index, joint or -1, offset as a term
    /// list)` for each angle symbol pair.
    #[pyo3(signature = (symbolic=false))]
    fn _closed_forms<'py>(&self, py: Python<'py>, symbolic: bool) -> PyResult<Bound<'py, PyTuple>> {
        let robot = self.robot_keeping(symbolic)?;
        robot.fixed_base_only("closed forms").map_err(py_err)?;
        if dyngen::model::graph_only(&robot) {
            return Err(PyValueError::new_err(format!(
                "{}: the closed forms of this robot are not derived (a chain of {} joints with \
                 numeric angles: they would be too long); `text()` prints its computations",
                robot.name(),
                robot.n()
            )));
        }
        let model = py.allow_threads(|| SymbolicModel::new(&robot));
        let sym = robot.symbols();
        let mut names: Vec<String> = Vec::new();
        let mut index: HashMap<dyngen::Var, usize> = HashMap::new();
        let mut poly = |p: &dyngen::Poly| -> Terms {
            p.terms()
                .iter()
                .map(|(m, q)| {
                    let (num, den) = if q.is_residue() {
                        (format!("{:e}", q.to_f64()), String::new())
                    } else {
                        q.parts()
                    };
                    let f = m
                        .factors()
                        .map(|(v, e)| {
                            let k = *index.entry(v).or_insert_with(|| {
                                names.push(sym.name(v).to_string());
                                names.len() - 1
                            });
                            (k, e)
                        })
                        .collect();
                    (num, den, f)
                })
                .collect()
        };
        let entries = PyDict::new(py);
        let mat = |m: &[Vec<dyngen::Poly>],
                   poly: &mut dyn FnMut(&dyngen::Poly) -> _|
         -> Vec<Vec<Terms>> {
            m.iter()
                .map(|r| r.iter().map(&mut *poly).collect())
                .collect()
        };
        entries.set_item("B", mat(&model.b, &mut poly))?;
        entries.set_item("C", mat(&model.c, &mut poly))?;
        entries.set_item("J", mat(&model.jacobian, &mut poly))?;
        let vec = |v: &[dyngen::Poly], poly: &mut dyn FnMut(&dyngen::Poly) -> _| {
            v.iter().map(&mut *poly).collect::<Vec<_>>()
        };
        entries.set_item("g", vec(&model.g, &mut poly))?;
        entries.set_item("friction", vec(&model.friction, &mut poly))?;
        entries.set_item("T", poly(&model.kinetic))?;
        entries.set_item("U", poly(&model.potential))?;
        let c = vec(
            &model
                .christoffel
                .iter()
                .flat_map(|a| a.iter().flat_map(|b| b.iter().cloned()))
                .collect::<Vec<_>>(),
            &mut poly,
        );
        entries.set_item("c", c)?;
        // The joint variables of each coordinate, and every angle symbol pair.
        let coords = PyList::empty(py);
        for &i in &model.coords {
            let link = &robot.links()[i];
            let (qd, qdd) = (link.qd(), link.qdd());
            let q = match link.q() {
                dyngen::JointVar::Revolute { angle } => {
                    let (c, s) = (dyngen::Var::cos(angle), dyngen::Var::sin(angle));
                    let (ci, si) = (poly(&dyngen::Poly::var(c)), poly(&dyngen::Poly::var(s)));
                    ("revolute", ci, si, poly(link.offset()))
                }
                dyngen::JointVar::Prismatic { d: var } => {
                    let d = poly(&dyngen::Poly::var(var));
                    ("prismatic", d, Vec::new(), poly(link.offset()))
                }
            };
            let qd = poly(&dyngen::Poly::var(qd));
            let qdd = poly(&dyngen::Poly::var(qdd));
            coords.append((q.0, q.1, q.2, q.3, qd, qdd))?;
        }
        PyTuple::new(
            py,
            [
                names.into_pyobject(py)?.into_any(),
                entries.into_any(),
                coords.into_any(),
            ],
        )
    }

    /// generate_rust(path, *, module=None, scalar="f64", math="std", runtime=False,
    /// fma=False)
    ///
    /// Generates the Rust module of this description with its load settings (as `dyngen
    /// generate` does) and writes it to `path`; returns the path. The settings are those of
    /// `dynamics!` (`scalar` = `"f64" | "f32" | "generic"`, `math` = `"std" | "libm"`, …).
    #[pyo3(signature = (path, **settings))]
    fn generate_rust(
        &self,
        py: Python<'_>,
        path: PathBuf,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PathBuf> {
        let mut config = self.config.clone();
        if let Some(s) = settings {
            for (k, v) in s.iter() {
                let key: String = k.extract()?;
                let value = if v.is_instance_of::<pyo3::types::PyBool>() {
                    v.extract::<bool>()?.to_string()
                } else {
                    v.str()?.to_string()
                };
                config
                    .setting(&key, &value)
                    .map_err(|e| PyValueError::new_err(e.message))?;
            }
        }
        config.source(self.path.display().to_string());
        let src = self.path.clone();
        let mut warnings = Vec::new();
        let code = py
            .allow_threads(|| {
                let warn = &mut |w: &str| warnings.push(w.to_string());
                dyngen::generate(dyngen::codegen::Source::File(&src), &config, warn)
                    .and_then(|g| g.text())
            })
            .map_err(py_err)?;
        warn_all(py, &warnings)?;
        std::fs::write(&path, code).map_err(|e| {
            py_err(Error::Write {
                path: path.display().to_string(),
                source: e,
            })
        })?;
        Ok(path)
    }

    /// Generates the C99 header and source of this description (`NAME.h`, `NAME.c`; with
    /// `cpp=True` also the C++ header `NAME.hpp`), as `dyngen generate --lang c|cpp -o DIR`
    /// does, into the directory `dir`; returns the paths written. The settings are those of
    /// `generate_rust` that C takes (`module`, `scalar` = `"f64" | "f32"`, …).
    #[pyo3(signature = (dir, cpp = false, **settings))]
    fn generate_c(
        &self,
        py: Python<'_>,
        dir: PathBuf,
        cpp: bool,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Vec<PathBuf>> {
        let mut config = self.config.clone();
        if let Some(s) = settings {
            for (k, v) in s.iter() {
                let key: String = k.extract()?;
                let value = if v.is_instance_of::<pyo3::types::PyBool>() {
                    v.extract::<bool>()?.to_string()
                } else {
                    v.str()?.to_string()
                };
                config
                    .setting(&key, &value)
                    .map_err(|e| PyValueError::new_err(e.message))?;
            }
        }
        config.lang(if cpp {
            dyngen::codegen::Lang::Cpp
        } else {
            dyngen::codegen::Lang::C
        });
        let src = self.path.clone();
        py.allow_threads(|| config.write_files_to(&src, &dir))
            .map_err(py_err)
    }

    /// Identification of the base parameters by least squares (see `dyngen.identify`):
    /// `(names, pib, std_err, cond, residual, warnings)`.
    fn _identify(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
    ) -> PyResult<PyObject> {
        if self.layout.floating {
            return Err(self.fixed_only("identify"));
        }
        let n = self.layout.nv;
        let mut cols = Vec::new();
        let mut count = None;
        for (name, x) in [("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)] {
            let arr: PyArrayLikeDyn<'_, f64, AllowTypeChange> = x.extract().map_err(|_| {
                PyValueError::new_err(format!(
                    "`{name}`: expected an array of numbers of shape (N, {n})"
                ))
            })?;
            let shape = arr.shape().to_vec();
            if shape.len() != 2 || shape[1] != n {
                return Err(PyValueError::new_err(format!(
                    "`{name}` has shape {shape:?} but the robot has {n} joints: give an array \
                     of shape (N, {n}), one sample a row"
                )));
            }
            match count {
                None => count = Some(shape[0]),
                Some(c) if c == shape[0] => {}
                Some(c) => {
                    return Err(PyValueError::new_err(format!(
                        "`{name}` has {} samples but `q` has {c}: give the same number of rows",
                        shape[0]
                    )))
                }
            }
            cols.push(arr.as_array().iter().copied().collect::<Vec<f64>>());
        }
        let robot = &self.robot;
        let id = py
            .allow_threads(|| -> Result<_, Error> {
                let ident = dyngen::identify::Identifier::new(robot, &[])?;
                let mut acc = ident.accumulator();
                for k in 0..count.unwrap_or(0) {
                    let row = |v: &Vec<f64>| v[k * n..(k + 1) * n].to_vec();
                    let s = dyngen::identify::Sample {
                        q: row(&cols[0]),
                        qd: row(&cols[1]),
                        qdd: row(&cols[2]),
                        tau: row(&cols[3]),
                    };
                    acc.push(&s)?;
                }
                acc.finish()
            })
            .map_err(py_err)?;
        warn_all(py, &id.warnings)?;
        Ok((
            id.names,
            id.pib.into_pyarray(py),
            id.std_err.into_pyarray(py),
            id.cond,
            id.residual,
            id.warnings,
        )
            .into_pyobject(py)?
            .into_any()
            .unbind())
    }

    fn __repr__(&self) -> String {
        format!(
            "dyngen.Model({:?}: {}, {} joints)",
            self.path.display().to_string(),
            self.robot.name(),
            self.layout.nv
        )
    }
}

impl Model {
    fn render(
        &self,
        py: Python<'_>,
        only: Option<Vec<String>>,
        symbolic: bool,
        expand: bool,
        format: Format,
    ) -> PyResult<String> {
        let r = self.robot_keeping(symbolic)?;
        let parts = match only {
            None if r.floating().is_some() => {
                vec![Part::B, Part::C, Part::G, Part::Friction, Part::Tau]
            }
            only => parts_of(only)?,
        };
        let mut notes = Vec::new();
        let out = py
            .allow_threads(|| -> Result<String, Error> {
                if r.floating().is_some() {
                    notes.push(format!(
                        "`{}` has a floating base: printed as the computation of each part",
                        r.name()
                    ));
                    return dyngen::print::render_floating(&r, &parts, format);
                }
                let b = match expand {
                    true => dyngen::model::inertia_matrix(&r),
                    false => match Printout::of(&r, &parts) {
                        Printout::Closed(b) => b,
                        Printout::Steps => {
                            notes.push(format!(
                                "`{}` is printed as the computation of each part, not as \
                                 expanded closed forms; `expand=True` expands them (long)",
                                r.name()
                            ));
                            return dyngen::print::render_steps(&r, &parts, format);
                        }
                    },
                };
                if let Some(w) = dyngen::print::size_warning(&r, &b, &parts) {
                    notes.push(format!(
                        "{w}; print fewer with `only=` (e.g. `only=[\"B\", \"g\"]`), or \
                         evaluate the model, which does not expand them"
                    ));
                }
                let model = SymbolicModel::with_inertia(&r, b);
                dyngen::print::render(&r, &model, &parts, format)
            })
            .map_err(py_err)?;
        warn_all(py, &notes)?;
        Ok(out)
    }
}

/// The Rust extension of the `dyngen` Python package.
#[pymodule]
fn _dyngen(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add("DescriptionError", m.py().get_type::<DescriptionError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
