//! Other forms of a robot: the modified-DH equivalent of a standard-DH robot (same joint
//! variables, same dynamics), the robot with some standard parameters replaced (symbols, or
//! base-parameter values), and the rigid robot without friction and motors.

use super::{Convention, Link, Mat4, Placement, Robot};
use crate::poly::Poly;

/// What a standard parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ParamKind {
    /// I_xx about the frame origin.
    XX,
    /// I_xy (tensor entry) about the frame origin.
    XY,
    /// I_xz.
    XZ,
    /// I_yy.
    YY,
    /// I_yz.
    YZ,
    /// I_zz.
    ZZ,
    /// m·r_x.
    MX,
    /// m·r_y.
    MY,
    /// m·r_z.
    MZ,
    /// Mass.
    M,
    /// Rotor inertia reflected through the gear, k_r² I_m.
    IA,
    /// Viscous friction coefficient.
    FV,
    /// Coulomb friction coefficient.
    FS,
}

impl ParamKind {
    /// The name prefix (`XX`, `MX`, `IA`, …).
    pub fn prefix(self) -> &'static str {
        match self {
            ParamKind::XX => "XX",
            ParamKind::XY => "XY",
            ParamKind::XZ => "XZ",
            ParamKind::YY => "YY",
            ParamKind::YZ => "YZ",
            ParamKind::ZZ => "ZZ",
            ParamKind::MX => "MX",
            ParamKind::MY => "MY",
            ParamKind::MZ => "MZ",
            ParamKind::M => "M",
            ParamKind::IA => "IA",
            ParamKind::FV => "FV",
            ParamKind::FS => "FS",
        }
    }
}

/// Every standard parameter kind of a link, in the order of π: the ten inertial ones, then
/// the rotor and the two friction coefficients (present where the link declares them).
pub const PARAM_KINDS: [ParamKind; 13] = {
    use ParamKind as K;
    [
        K::XX,
        K::XY,
        K::XZ,
        K::YY,
        K::YZ,
        K::ZZ,
        K::MX,
        K::MY,
        K::MZ,
        K::M,
        K::IA,
        K::FV,
        K::FS,
    ]
};

impl Link {
    /// The value of the standard parameter `kind` of this link; `None` for a rotor or a
    /// friction coefficient the link does not declare.
    pub fn standard_param(&self, kind: ParamKind) -> Option<Poly> {
        use ParamKind as K;
        let (io, mr) = (self.inertia_origin(), self.first_moment());
        Some(match kind {
            K::XX => io[0][0].clone(),
            K::XY => io[0][1].clone(),
            K::XZ => io[0][2].clone(),
            K::YY => io[1][1].clone(),
            K::YZ => io[1][2].clone(),
            K::ZZ => io[2][2].clone(),
            K::MX => mr[0].clone(),
            K::MY => mr[1].clone(),
            K::MZ => mr[2].clone(),
            K::M => self.mass().clone(),
            K::IA => {
                let (im, kr) = self.motor.as_ref()?;
                &(kr * kr) * im
            }
            K::FV => self.viscous.clone()?,
            K::FS => self.coulomb.clone()?,
        })
    }

    /// Sets the standard parameter `kind` to `v` (a rotor becomes k_r = 1, I_m = `v`).
    pub(crate) fn set_standard_param(&mut self, kind: ParamKind, v: Poly) {
        use ParamKind as K;
        let inertial = &mut self.inertial;
        let mut sym = |i: usize, j: usize| {
            inertial.inertia_origin[i][j] = v.clone();
            inertial.inertia_origin[j][i] = v.clone();
        };
        match kind {
            K::XX => sym(0, 0),
            K::XY => sym(0, 1),
            K::XZ => sym(0, 2),
            K::YY => sym(1, 1),
            K::YZ => sym(1, 2),
            K::ZZ => sym(2, 2),
            K::MX => inertial.first_moment[0] = v,
            K::MY => inertial.first_moment[1] = v,
            K::MZ => inertial.first_moment[2] = v,
            K::M => inertial.mass = v,
            K::IA => self.motor = Some((v, Poly::one())),
            K::FV => self.viscous = Some(v),
            K::FS => self.coulomb = Some(v),
        }
    }
}

impl Robot {
    /// The robot with the standard parameters listed (link index, kind, value) replaced.
    pub fn with_standard_params(
        &self,
        values: impl IntoIterator<Item = (usize, ParamKind, Poly)>,
    ) -> Robot {
        let mut r = self.clone();
        for (link, kind, v) in values {
            r.links[link].set_standard_param(kind, v);
        }
        r
    }

    /// The robot without rotors (k_r² I_m).
    pub fn without_rotors(&self) -> Robot {
        let mut r = self.clone();
        for l in &mut r.links {
            l.motor = None;
        }
        r
    }

    /// The robot without rotors and friction: the rigid-body part of its dynamics.
    pub fn rigid(&self) -> Robot {
        let mut r = self.without_rotors();
        for l in &mut r.links {
            l.viscous = None;
            l.coulomb = None;
        }
        r
    }

    /// A standard-DH robot rewritten in modified DH with the same joint variables and dynamics:
    /// link i's new frame is frame i−1 turned by θ_i and moved by d_i (so joint i is its z axis
    /// through its origin), reached by the previous link's (a, α); the last (a, α) moves into the
    /// tool. Inertial data are carried into the new frames exactly. `None` for a modified-DH
    /// robot.
    pub fn modified_equivalent(&self) -> Option<Robot> {
        let robot = self;
        let standard = |l: &Link| matches!(l.placement, Placement::Dh(Convention::Standard));
        // A tree's standard-DH rows would need one frame per branch: chains only.
        if robot.n() == 0 || !robot.links.iter().all(standard) || !robot.is_chain() {
            return None;
        }
        let mut r = robot.clone();
        r.convention = Convention::Modified;
        for l in &mut r.links {
            l.placement = Placement::Dh(Convention::Modified);
        }
        let n = robot.n();
        for i in 0..n {
            let old = &robot.links[i];
            // Frame J_i (new) ← frame i (old): Rx(α_i) then Tx(a_i): x_J = R x + t.
            let (ca, sa) = (&old.cos_alpha, &old.sin_alpha);
            let z = Poly::zero;
            let rot: [[Poly; 3]; 3] = [
                [Poly::one(), z(), z()],
                [z(), ca.clone(), -sa],
                [z(), sa.clone(), ca.clone()],
            ];
            let t = [old.a.clone(), z(), z()];
            let l = &mut r.links[i];
            l.inertial = old.inertial.moved(&rot, &t);
            // Reached from the previous new frame by the previous link's (a, α).
            if i == 0 {
                l.a = Poly::zero();
                l.cos_alpha = Poly::one();
                l.sin_alpha = Poly::zero();
            } else {
                let prev = &robot.links[i - 1];
                l.a = prev.a.clone();
                l.cos_alpha = prev.cos_alpha.clone();
                l.sin_alpha = prev.sin_alpha.clone();
            }
        }
        // Tool: Tx(a_n) Rx(α_n), then the old tool.
        let last = &robot.links[n - 1];
        let z = Poly::zero;
        let (ca, sa) = (&last.cos_alpha, &last.sin_alpha);
        let m: Mat4 = [
            [Poly::one(), z(), z(), last.a.clone()],
            [z(), ca.clone(), -sa, z()],
            [z(), sa.clone(), ca.clone(), z()],
            [z(), z(), z(), Poly::one()],
        ];
        r.tool = Some(match &robot.tool {
            None => m,
            Some(t) => std::array::from_fn(|a| {
                std::array::from_fn(|b| (0..4).map(|k| &m[a][k] * &t[k][b]).sum())
            }),
        });
        Some(r)
    }
}
