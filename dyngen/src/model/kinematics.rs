//! Forward kinematics and Jacobians with exact polynomial entries.

use crate::poly::Poly;
use crate::robot::{Convention, JointAxis, JointKind, JointVar, Placement, Robot};
pub(crate) use crate::spatial::{
    axis_rotation, cross, dot, mat_mul, mat_vec, vadd, vsub, zero3, Frame, M3, V3,
};

/// The transform of link `i` (0-based): frame i ← frame i+1 in 1-based DH numbering, i.e.
/// A_{i+1} = frame (i) ← frame (i+1), from the link's DH row or its general placement.
pub fn dh_transform(robot: &Robot, i: usize) -> Frame {
    let l = &robot.links[i];
    let (ct, st, ca, sa) = (&l.cos_theta, &l.sin_theta, &l.cos_alpha, &l.sin_alpha);
    let z = Poly::zero;
    let convention = match &l.placement {
        Placement::Dh(c) => *c,
        Placement::General { rot, pos, axis } => {
            return match l.q {
                JointVar::Revolute { .. } => Frame {
                    r: mat_mul(rot, &axis_rotation(axis, ct, st)),
                    p: pos.clone(),
                },
                JointVar::Prismatic { d } => {
                    let shift: V3 = std::array::from_fn(|k| &axis[k] * &Poly::var(d));
                    Frame {
                        r: rot.clone(),
                        p: vadd(pos, &mat_vec(rot, &shift)),
                    }
                }
            };
        }
    };
    match convention {
        Convention::Standard => Frame {
            r: [
                [ct.clone(), -&(st * ca), st * sa],
                [st.clone(), ct * ca, -&(ct * sa)],
                [z(), sa.clone(), ca.clone()],
            ],
            p: [&l.a * ct, &l.a * st, l.d.clone()],
        },
        Convention::Modified => Frame {
            r: [
                [ct.clone(), -st, z()],
                [st * ca, ct * ca, -sa],
                [st * sa, ct * sa, ca.clone()],
            ],
            p: [l.a.clone(), -&(sa * &l.d), ca * &l.d],
        },
    }
}

/// Forward kinematics of a robot: every frame, joint axis and centre of mass in the world frame.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// World ← frame i for i = 0..=n (frame 0 is the robot base, after the `base` transform).
    pub frames: Vec<Frame>,
    /// For each joint j: (axis direction z, a point on the axis), in the world frame.
    pub axes: Vec<(V3, V3)>,
    /// World ← end effector (frame n with the `tool` transform).
    pub ee: Frame,
}

impl Kinematics {
    /// Computes the kinematics of `robot`.
    pub fn new(robot: &Robot) -> Kinematics {
        let n = robot.n();
        let mut frames = Vec::with_capacity(n + 1);
        frames.push(
            robot
                .base
                .as_ref()
                .map(Frame::from_mat4)
                .unwrap_or_else(Frame::identity),
        );
        for i in 0..n {
            let next = frames[robot.parent_frame(i)].compose(&dh_transform(robot, i));
            frames.push(next);
        }
        let axes = (0..n)
            .map(|j| match robot.links[j].axis() {
                JointAxis::Previous => {
                    let f = &frames[robot.parent_frame(j)];
                    (f.z(), f.p.clone())
                }
                JointAxis::Own(u) => {
                    let f = &frames[j + 1];
                    (mat_vec(&f.r, &u), f.p.clone())
                }
            })
            .collect();
        let ee = match &robot.tool {
            Some(t) => frames[n].compose(&Frame::from_mat4(t)),
            None => frames[n].clone(),
        };
        Kinematics { frames, axes, ee }
    }

    /// Linear and angular Jacobian columns of a point of link `link`: the joints it hangs
    /// from move it, the others (zero columns) do not.
    fn point_jacobian(&self, robot: &Robot, point: &V3, link: usize) -> (Vec<V3>, Vec<V3>) {
        let n = robot.n();
        let mut jp = vec![zero3(); n];
        let mut jo = vec![zero3(); n];
        for j in robot.path_to_base(link) {
            let (z, o) = &self.axes[j];
            match robot.links[j].joint {
                JointKind::Prismatic => jp[j] = z.clone(),
                JointKind::Revolute => {
                    jp[j] = cross(z, &vsub(point, o));
                    jo[j] = z.clone();
                }
            }
        }
        (jp, jo)
    }

    /// The geometric Jacobian of the end effector (6×n, rows v then ω, world frame; v of the
    /// tool origin).
    pub fn jacobian(&self, robot: &Robot) -> Vec<Vec<Poly>> {
        let (jp, jo) = self.point_jacobian(robot, &self.ee.p, robot.n() - 1);
        (0..6)
            .map(|r| {
                (0..robot.n())
                    .map(|j| {
                        if r < 3 {
                            jp[j][r].clone()
                        } else {
                            jo[j][r - 3].clone()
                        }
                    })
                    .collect()
            })
            .collect()
    }
}
