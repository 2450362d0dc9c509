//! The robot description: links (joint variable, exact transform, inertial data), a symbol
//! table, parameters, gravity, friction, limits and coupled joints, every quantity an exact
//! polynomial over the model's symbols ([`Robot`]). Reading a file into it is
//! [`crate::read`]; the other forms of a robot (modified-DH equivalent, standard parameters
//! replaced, rigid) are `forms.rs`.

mod forms;

pub use crate::read::raw::{Convention, JointKind};

use crate::error::{Error, Result};
use crate::poly::{Poly, Var, Q};
use crate::read::expr::{self, ParseError};
use crate::read::latex_name;
use crate::spatial::Inertial;
pub use crate::spatial::Mat4;
use crate::symbols::{Role, Symbols};
pub use forms::{ParamKind, PARAM_KINDS};
use std::collections::{BTreeSet, HashMap};

/// Which parameters with a value stay symbols in the derived model.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Keep {
    /// Every parameter with a value is substituted exactly (the default).
    #[default]
    None,
    /// Every parameter stays a symbol; values are used only for numbers.
    All,
    /// These parameters stay symbols.
    Names(BTreeSet<String>),
}

/// Where a joint sits and how it moves its link: frame i−1 ← frame i.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per link; boxing would only add indirection
pub enum Placement {
    /// A Denavit–Hartenberg row (the link's `a`, `alpha`, `d`, `theta`) in this convention:
    /// standard DH turns about z_{i−1} through O_{i−1}, modified DH about z_i through O_i.
    Dh(Convention),
    /// A general placement, as URDF writes it: frame i−1 ← frame i is
    /// `Trans(pos) · rot · Motion(axis, q)`, where the motion is a rotation by θ_i about the
    /// constant unit vector `axis` (revolute) or a translation by d_i along it (prismatic);
    /// the joint axis passes through O_i along `axis` (frame i).
    General {
        /// Constant rotation of the joint frame (frame i−1 axes ← joint frame axes).
        rot: [[Poly; 3]; 3],
        /// Constant origin of the joint frame in frame i−1.
        pos: [Poly; 3],
        /// Unit joint axis in frame i (exactly uᵀu = 1).
        axis: [Poly; 3],
    },
}

/// Declared limits of a joint (each optional; URDF's `<limit>`, YAML's `limits:`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits {
    /// Lower position limit (rad or m).
    pub lower: Option<Poly>,
    /// Upper position limit.
    pub upper: Option<Poly>,
    /// Velocity limit |q̇| ≤ velocity.
    pub velocity: Option<Poly>,
    /// Effort limit |τ| ≤ effort.
    pub effort: Option<Poly>,
}

impl Limits {
    /// Whether any limit is declared.
    pub fn any(&self) -> bool {
        self.lower.is_some()
            || self.upper.is_some()
            || self.velocity.is_some()
            || self.effort.is_some()
    }
}

/// Where joint i's axis is, for the recursions.
#[derive(Clone, Debug, PartialEq)]
pub enum JointAxis {
    /// z_{i−1} through O_{i−1} (a standard-DH row): the axis is fixed in frame i−1.
    Previous,
    /// This unit vector (in frame i) through O_i (modified DH: z_i; general placements).
    Own([Poly; 3]),
}

/// A named parameter of the description.
#[derive(Clone, Debug)]
pub struct Param {
    /// Its name.
    pub name: String,
    /// Its variable (it occurs in the model unless substituted).
    pub var: Var,
    /// Its value, if the description gives one (exact, over earlier parameters).
    pub value: Option<Poly>,
    /// Whether the value was substituted into the model.
    pub substituted: bool,
}

/// How the joint variable enters the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointVar {
    /// Revolute: the angle θ_i = q_i + offset, as the angle with this symbol index (c_i, s_i).
    Revolute {
        /// Symbol index of the angle.
        angle: u32,
    },
    /// Prismatic: the displacement d_i = q_i + offset.
    Prismatic {
        /// The variable d_i.
        d: Var,
    },
}

/// One link and the joint that moves it.
#[derive(Clone, Debug)]
pub struct Link {
    /// Optional name.
    pub(crate) name: Option<String>,
    /// The joint type.
    pub(crate) joint: JointKind,
    /// The joint variable.
    pub(crate) q: JointVar,
    /// q̇_i.
    pub(crate) qd: Var,
    /// q̈_i.
    pub(crate) qdd: Var,
    /// sgn(q̇_i).
    pub(crate) sgn: Var,
    /// Joint offset: θ for revolute, d for prismatic (exact; may contain π).
    pub(crate) offset: Poly,
    /// DH a.
    pub(crate) a: Poly,
    /// DH d (the joint variable for prismatic joints).
    pub(crate) d: Poly,
    /// cos θ (the joint variable's cosine for revolute joints).
    pub(crate) cos_theta: Poly,
    /// sin θ.
    pub(crate) sin_theta: Poly,
    /// cos α.
    pub(crate) cos_alpha: Poly,
    /// sin α.
    pub(crate) sin_alpha: Poly,
    /// Mass, first moment and inertia about the origin of link frame i, link-frame axes.
    pub(crate) inertial: Inertial,
    /// Viscous friction coefficient.
    pub(crate) viscous: Option<Poly>,
    /// Coulomb friction coefficient.
    pub(crate) coulomb: Option<Poly>,
    /// Rotor inertia and gear ratio.
    pub(crate) motor: Option<(Poly, Poly)>,
    /// How the joint places the link (a DH row or a general origin + axis).
    pub(crate) placement: Placement,
    /// Declared joint limits.
    pub(crate) limits: Limits,
    /// The link this one hangs from (an earlier index), `None` for the base: a chain has
    /// link i − 1, a tree any earlier link. Frame "i − 1" of the placement is this link's.
    pub(crate) parent: Option<usize>,
    /// The joint's own name, where the description names joints apart from links (URDF).
    pub(crate) joint_name: Option<String>,
}

impl Link {
    /// Optional name.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The joint type.
    pub fn joint(&self) -> JointKind {
        self.joint
    }

    /// The joint variable.
    pub fn q(&self) -> JointVar {
        self.q
    }

    /// q̇_i.
    pub fn qd(&self) -> Var {
        self.qd
    }

    /// q̈_i.
    pub fn qdd(&self) -> Var {
        self.qdd
    }

    /// sgn(q̇_i).
    pub fn sgn(&self) -> Var {
        self.sgn
    }

    /// Joint offset: θ for revolute, d for prismatic (exact; may contain π).
    pub fn offset(&self) -> &Poly {
        &self.offset
    }

    /// DH a.
    pub fn a(&self) -> &Poly {
        &self.a
    }

    /// DH d (the joint variable for prismatic joints).
    pub fn d(&self) -> &Poly {
        &self.d
    }

    /// cos θ (the joint variable's cosine for revolute joints).
    pub fn cos_theta(&self) -> &Poly {
        &self.cos_theta
    }

    /// sin θ.
    pub fn sin_theta(&self) -> &Poly {
        &self.sin_theta
    }

    /// cos α.
    pub fn cos_alpha(&self) -> &Poly {
        &self.cos_alpha
    }

    /// sin α.
    pub fn sin_alpha(&self) -> &Poly {
        &self.sin_alpha
    }

    /// Viscous friction coefficient.
    pub fn viscous(&self) -> Option<&Poly> {
        self.viscous.as_ref()
    }

    /// Coulomb friction coefficient.
    pub fn coulomb(&self) -> Option<&Poly> {
        self.coulomb.as_ref()
    }

    /// Rotor inertia and gear ratio.
    pub fn motor(&self) -> Option<&(Poly, Poly)> {
        self.motor.as_ref()
    }

    /// How the joint places the link (a DH row or a general origin + axis).
    pub fn placement(&self) -> &Placement {
        &self.placement
    }

    /// Declared joint limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The link this one hangs from (an earlier index), `None` for the base.
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }

    /// The link's inertial data: mass, first moment, inertia about the frame origin.
    pub fn inertial(&self) -> &Inertial {
        &self.inertial
    }

    /// The mass.
    pub fn mass(&self) -> &Poly {
        self.inertial.mass()
    }

    /// The first moment m·r about the frame origin, link-frame axes.
    pub fn first_moment(&self) -> &[Poly; 3] {
        self.inertial.first_moment()
    }

    /// The inertia tensor about the origin of link frame i, link-frame axes.
    pub fn inertia_origin(&self) -> &[[Poly; 3]; 3] {
        self.inertial.inertia_origin()
    }

    /// The centre of mass in link frame i, derived: `None` where it is not a polynomial (a
    /// massless link, or a symbolic mass that does not divide the first moment).
    pub fn com(&self) -> Option<[Poly; 3]> {
        self.inertial.com()
    }

    /// The inertia tensor about the centre of mass, link-frame axes, derived (see
    /// [`Link::com`]).
    pub fn inertia_com(&self) -> Option<[[Poly; 3]; 3]> {
        self.inertial.inertia_com()
    }

    /// Where the joint's axis is (see [`JointAxis`]).
    pub fn axis(&self) -> JointAxis {
        match &self.placement {
            Placement::Dh(Convention::Standard) => JointAxis::Previous,
            Placement::Dh(Convention::Modified) => {
                JointAxis::Own([Poly::zero(), Poly::zero(), Poly::one()])
            }
            Placement::General { axis, .. } => JointAxis::Own(axis.clone()),
        }
    }
}

/// A constant angle over free symbols (an angle left symbolic with `~`), with its own (cos,
/// sin) symbol pair. Numeric angles are exact rational points instead and need no symbol.
#[derive(Clone, Debug)]
pub struct ConstAngle {
    /// Symbol index of the pair.
    pub index: u32,
    /// The angle in radians (exact; may contain π and parameters).
    pub value: Poly,
}

/// A robot: its symbols and exact description.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The robot's name (a Rust identifier).
    pub(crate) name: String,
    /// The file it was read from, as given.
    pub(crate) file: String,
    /// Free-text description.
    pub(crate) description: Option<String>,
    /// Where the data come from.
    pub(crate) source: Option<String>,
    /// DH convention.
    pub(crate) convention: Convention,
    /// Symbol table.
    pub(crate) symbols: Symbols,
    /// Declared parameters, in order.
    pub(crate) params: Vec<Param>,
    /// Links 1..n.
    pub(crate) links: Vec<Link>,
    /// g0 in the world frame.
    pub(crate) gravity: [Poly; 3],
    /// What the reader accepted but a user should hear of (a massless link, a clamped
    /// round-off inertia, a tensor breaking the triangle inequality), one line each; the CLI
    /// prints them to stderr.
    pub(crate) warnings: Vec<String>,
    /// World ← frame 0.
    pub(crate) base: Option<Mat4>,
    /// Frame n ← end effector.
    pub(crate) tool: Option<Mat4>,
    /// Constant angles with symbol pairs.
    pub(crate) const_angles: Vec<ConstAngle>,
    /// The symbol π.
    pub(crate) pi: Var,
    /// Contact wrench h = (f, μ) the end effector exerts on the environment.
    pub(crate) wrench: [Var; 6],
    /// Joints of the chain that follow another (URDF `<mimic>`), in chain order: each of their
    /// links is derived as a free joint, and the model then keeps only the leaders'
    /// coordinates (see [`crate::model::coupling`]). Empty for every other robot.
    pub(crate) coupled: Vec<Coupled>,
    /// The root body, when it moves freely (a free-flyer: [`crate::Config::floating`]): its
    /// mass, first moment and inertia about the base frame's origin, base-frame axes (the
    /// root link and everything fixed to it). `None` for a fixed base.
    pub(crate) floating: Option<Inertial>,
    /// Frames named at loading ([`crate::Config::frame`]), in the order given.
    pub(crate) frames: Vec<NamedFrame>,
    /// The point contacts (see [`crate::Config::contact`]): indices into `frames`.
    pub(crate) contacts: Vec<usize>,
}

/// A frame fixed to one of the model's bodies: a URDF link, placed in the frame of the
/// moving link it is carried by (or of the base).
#[derive(Clone, Debug)]
pub struct NamedFrame {
    /// The link's name.
    pub name: String,
    /// The link it is fixed to (0-based), `None` for the base (fixed or floating).
    pub body: Option<usize>,
    /// Its placement in that body's frame (exact).
    pub pose: crate::spatial::Frame,
}

/// A chain joint that follows another: q_follower = multiplier · q_leader + offset (a URDF
/// `<mimic>` whose leader is a coordinate of the chain). Both are links of [`Robot::links`]
/// of the same kind; a revolute follower has multiplier ±1, so that its cos and sin stay
/// polynomial in the leader's.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupled {
    /// Index of the follower's link.
    pub follower: usize,
    /// Index of the leader's link (itself not a follower).
    pub leader: usize,
    /// The multiplier k.
    pub multiplier: Q,
    /// The offset c (rad or m).
    pub offset: Q,
    /// (cos c, sin c), exact, for a revolute follower; (1, 0) for a prismatic one.
    pub offset_trig: (Q, Q),
}

impl Robot {
    /// Joints of the chain that follow another (URDF `<mimic>`), in chain order: each is
    /// derived as a free joint, and the model keeps only the leaders' coordinates (see
    /// [`crate::model::coupling`]). Empty for every other robot.
    pub fn coupled(&self) -> &[Coupled] {
        &self.coupled
    }

    /// The robot's name (a Rust identifier).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file it was read from, as given.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Free-text description.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// Where the data come from.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }

    /// DH convention.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// Symbol table.
    pub fn symbols(&self) -> &Symbols {
        &self.symbols
    }

    /// Declared parameters, in order.
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// Links 1..n.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// g0 in the world frame.
    pub fn gravity(&self) -> &[Poly; 3] {
        &self.gravity
    }

    /// What the reader accepted but a user should hear of (a massless link, a clamped
    /// round-off inertia, a tensor breaking the triangle inequality), one line each; the CLI
    /// prints them to stderr.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// World ← frame 0.
    pub fn base(&self) -> Option<&Mat4> {
        self.base.as_ref()
    }

    /// Frame n ← end effector.
    pub fn tool(&self) -> Option<&Mat4> {
        self.tool.as_ref()
    }

    /// Constant angles with symbol pairs.
    pub fn const_angles(&self) -> &[ConstAngle] {
        &self.const_angles
    }

    /// The symbol π.
    pub fn pi(&self) -> Var {
        self.pi
    }

    /// Contact wrench h = (f, μ) the end effector exerts on the environment.
    pub fn wrench(&self) -> [Var; 6] {
        self.wrench
    }

    /// The links that are coordinates of the model, in order: every link but the followers of
    /// [`Robot::coupled`] (all of them for a robot without couplings).
    pub fn coordinates(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|i| self.coupled.iter().all(|c| c.follower != *i))
            .collect()
    }

    /// Number of coordinates of the model (degrees of freedom): [`Robot::n`] less the
    /// followers of [`Robot::coupled`].
    pub fn dof(&self) -> usize {
        self.n() - self.coupled.len()
    }

    /// Number of joints (links), followers of [`Robot::coupled`] included.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// The names of the model's coordinates, in order (the followers of
    /// [`Robot::coupled`] left out): a URDF joint's name, else the link's name, else
    /// `joint{k}` (k from 1).
    pub fn joint_names(&self) -> Vec<String> {
        let followers: BTreeSet<usize> = self.coupled.iter().map(|c| c.follower).collect();
        self.links
            .iter()
            .enumerate()
            .filter(|(i, _)| !followers.contains(i))
            .map(|(i, l)| {
                l.joint_name
                    .clone()
                    .or_else(|| l.name.clone())
                    .unwrap_or_else(|| format!("joint{}", i + 1))
            })
            .collect()
    }

    /// The frames named at loading, in order.
    pub fn frames(&self) -> &[NamedFrame] {
        &self.frames
    }

    /// The point contacts named at loading, in order: indices into [`Robot::frames`].
    pub fn contacts(&self) -> &[usize] {
        &self.contacts
    }

    /// The free-flying root body's inertial data (see [`crate::Config::floating`]), `None`
    /// for a fixed base.
    pub fn floating(&self) -> Option<&Inertial> {
        self.floating.as_ref()
    }

    /// `Ok` for a fixed base; for a floating one the error that `what` is not done for a
    /// free-flyer yet (its free-flyer model is [`crate::lower::floating`], `eval`).
    ///
    /// # Errors
    /// [`Error::Request`] for a floating robot.
    pub fn fixed_base_only(&self, what: &str) -> Result<()> {
        match self.floating {
            None => Ok(()),
            Some(_) => Err(Error::Request(format!(
                "`{}` has a floating base: {what} is not done for a free-flyer yet (`eval` \
                 is); for the joints on a fixed base, leave out `--floating` (or start at a \
                 link below the floating joint with `--root`)",
                self.name
            ))),
        }
    }

    /// Whether the links form one serial chain (each hangs from the one before).
    pub fn is_chain(&self) -> bool {
        self.links
            .iter()
            .enumerate()
            .all(|(i, l)| l.parent == i.checked_sub(1))
    }

    /// Link `i` and the links it hangs from, down to the base: `i`, its parent, … (0-based).
    pub fn path_to_base(&self, i: usize) -> Vec<usize> {
        let mut path = vec![i];
        while let Some(p) = self.links[*path.last().expect("not empty")].parent {
            path.push(p);
        }
        path
    }

    /// The links that hang from `parent` (`None`: from the base), in order.
    pub fn children(&self, parent: Option<usize>) -> impl Iterator<Item = usize> + '_ {
        let from = parent.map_or(0, |p| p + 1);
        (from..self.n()).filter(move |&c| self.links[c].parent == parent)
    }

    /// Whether joint `j` moves link `i`: `j` is `i` or a link it hangs from.
    pub fn supports(&self, j: usize, i: usize) -> bool {
        let mut x = Some(i);
        while let Some(k) = x {
            if k == j {
                return true;
            }
            if k < j {
                return false;
            }
            x = self.links[k].parent;
        }
        false
    }

    /// The frame the placement of link `i` starts from: 0 for the base, p + 1 for parent
    /// link p (frame k + 1 is link k's, as in [`crate::Kinematics::frames`]).
    pub fn parent_frame(&self, i: usize) -> usize {
        self.links[i].parent.map_or(0, |p| p + 1)
    }

    /// ∂p/∂q_k (k 0-based).
    pub fn diff_q(&self, p: &Poly, k: usize) -> Poly {
        match self.links[k].q {
            JointVar::Revolute { angle } => p.diff_angle(angle),
            JointVar::Prismatic { d } => p.diff_var(d),
        }
    }

    /// The time derivative d/dt along q̇, q̈: Σ_k q̇_k ∂/∂q_k + q̈_k ∂/∂q̇_k.
    pub fn dt(&self, p: &Poly) -> Poly {
        let mut acc = Poly::zero();
        for (k, l) in self.links.iter().enumerate() {
            let dq = self.diff_q(p, k);
            if !dq.is_zero() {
                acc += &(&dq * &Poly::var(l.qd));
            }
            let dqd = p.diff_var(l.qd);
            if !dqd.is_zero() {
                acc += &(&dqd * &Poly::var(l.qdd));
            }
        }
        acc
    }

    /// Parses a formula over the model's symbols: parameters, `c1`, `s2`, `d3`, `qd1`, `qdd2`,
    /// `h1`…`h6`, `pi`, and the shorthands `c12`, `s123` for sums of revolute joint angles.
    /// Parameters whose value was substituted are replaced by it.
    ///
    /// # Errors
    /// A [`ParseError`] for syntax errors and unknown names.
    pub fn formula(&self, text: &str) -> std::result::Result<Poly, ParseError> {
        let mut resolve = |name: &str| -> Option<Poly> {
            if let Some(p) = self.params.iter().find(|p| p.name == name) {
                if p.substituted {
                    return p.value.clone();
                }
                return Some(Poly::var(p.var));
            }
            self.symbols.formula_name(name)
        };
        expr::parse(text, &mut resolve)
    }

    /// Numeric values of the parameters and constants (π, parameter values), with overrides
    /// `name → value`. Free symbols without a value are absent.
    ///
    /// # Errors
    /// An [`Error::Request`] when an override names no parameter.
    pub fn param_values(&self, overrides: &[(String, f64)]) -> Result<HashMap<Var, f64>> {
        let mut vals: HashMap<Var, f64> = HashMap::new();
        vals.insert(self.pi, std::f64::consts::PI);
        for (name, _) in overrides {
            if !self.params.iter().any(|p| &p.name == name) {
                return Err(Error::Request(format!(
                    "a value for `{name}`: {} has no parameter `{name}` (parameters: {})",
                    self.file,
                    self.params
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
        for p in &self.params {
            if let Some((_, v)) = overrides.iter().find(|(n, _)| n == &p.name) {
                vals.insert(p.var, *v);
            } else if let Some(val) = &p.value {
                let mut missing = None;
                let x = val.eval(&mut |v| match vals.get(&v) {
                    Some(x) => *x,
                    None => {
                        missing = Some(v);
                        f64::NAN
                    }
                });
                if missing.is_none() {
                    vals.insert(p.var, x);
                }
            }
        }
        for ca in &self.const_angles {
            let mut ok = true;
            let x = ca.value.eval(&mut |v| match vals.get(&v) {
                Some(x) => *x,
                None => {
                    ok = false;
                    f64::NAN
                }
            });
            if ok {
                vals.insert(Var::cos(ca.index), x.cos());
                vals.insert(Var::sin(ca.index), x.sin());
            }
        }
        Ok(vals)
    }

    /// A copy of the robot whose inertial data are all free symbols, the standard parameters
    /// of each link i (frame i, about its origin): `XX{i}`, `XY{i}`, `XZ{i}`, `YY{i}`, `YZ{i}`,
    /// `ZZ{i}`, `MX{i}`, `MY{i}`, `MZ{i}`, `M{i}` (a trailing `_` is added where a name is
    /// taken). The model is then linear in them. Kinematics, gravity, friction and motors are
    /// unchanged.
    pub fn with_symbolic_inertials(&self) -> Robot {
        let mut r = self.clone();
        for i in 0..r.links.len() {
            for kind in &PARAM_KINDS[..10] {
                let v = r.fresh_param(&format!("{}{}", kind.prefix(), i + 1));
                r.links[i].set_standard_param(*kind, v);
            }
        }
        r
    }

    /// Adds a free parameter named `base` (or `base_`, `base__`, … if taken).
    pub fn fresh_param(&mut self, base: &str) -> Poly {
        let mut name = base.to_string();
        while self.symbols.lookup(&name).is_some() {
            name.push('_');
        }
        let var = self
            .symbols
            .add_plain(&name, &latex_name(&name), Role::Param);
        self.params.push(Param {
            name,
            var,
            value: None,
            substituted: false,
        });
        Poly::var(var)
    }

    /// The names of the free symbols (parameters without a value) that occur in `p`.
    pub fn free_symbols(&self, p: &Poly) -> Vec<String> {
        p.vars()
            .into_iter()
            .filter(|v| {
                self.symbols.role(*v) == Role::Param && self.params.iter().any(|q| q.var == *v)
            })
            .map(|v| self.symbols.name(v).to_string())
            .collect()
    }
}
