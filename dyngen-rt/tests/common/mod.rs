//! A hand-written model of the course's two-link planar arm (§20), independent of the
//! generator: the closed forms as the course prints them.
#![allow(dead_code)]

use dyngen_rt::Model;

/// Course planar arm, gravity along −y0.
#[derive(Copy, Clone, Debug)]
pub struct Planar2 {
    pub a1: f64,
    pub a2: f64,
    pub l1: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    pub i1: f64,
    pub i2: f64,
    pub g: f64,
}

pub const PLANAR2: Planar2 = Planar2 {
    a1: 1.0,
    a2: 0.8,
    l1: 0.5,
    l2: 0.4,
    m1: 2.0,
    m2: 1.5,
    i1: 0.2,
    i2: 0.1,
    g: 9.81,
};

impl Model<2> for Planar2 {
    fn inverse_dynamics(&self, q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2]) -> [f64; 2] {
        let b = self.inertia(q);
        let c = self.coriolis(q, qd);
        let g = self.gravity(q);
        let mut t = [0.0; 2];
        for i in 0..2 {
            t[i] = b[i][0] * qdd[0] + b[i][1] * qdd[1] + c[i][0] * qd[0] + c[i][1] * qd[1] + g[i];
        }
        t
    }
    fn inertia(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        let c2 = q[1].cos();
        let s = self;
        let b11 = s.i1
            + s.m1 * s.l1 * s.l1
            + s.i2
            + s.m2 * (s.a1 * s.a1 + s.l2 * s.l2 + 2.0 * s.a1 * s.l2 * c2);
        let b12 = s.i2 + s.m2 * (s.l2 * s.l2 + s.a1 * s.l2 * c2);
        let b22 = s.i2 + s.m2 * s.l2 * s.l2;
        [[b11, b12], [b12, b22]]
    }
    fn coriolis(&self, q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        let h = -self.m2 * self.a1 * self.l2 * q[1].sin();
        [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]]
    }
    fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        let s = self;
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        [
            (s.m1 * s.l1 + s.m2 * s.a1) * s.g * c1 + s.m2 * s.l2 * s.g * c12,
            s.m2 * s.l2 * s.g * c12,
        ]
    }
    fn friction(&self, _qd: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn forward_dynamics(&self, q: &[f64; 2], qd: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        let n = self.inverse_dynamics(q, qd, &[0.0; 2]);
        let b = self.inertia(q);
        let r = [tau[0] - n[0], tau[1] - n[1]];
        let det = b[0][0] * b[1][1] - b[0][1] * b[1][0];
        [
            (b[1][1] * r[0] - b[0][1] * r[1]) / det,
            (b[0][0] * r[1] - b[1][0] * r[0]) / det,
        ]
    }
    fn forward_kinematics(&self, q: &[f64; 2]) -> [[f64; 4]; 4] {
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        [
            [c12, -s12, 0.0, self.a1 * c1 + self.a2 * c12],
            [s12, c12, 0.0, self.a1 * s1 + self.a2 * s12],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }
    fn jacobian(&self, q: &[f64; 2]) -> [[f64; 2]; 6] {
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let (a1, a2) = (self.a1, self.a2);
        [
            [-a1 * s1 - a2 * s12, -a2 * s12],
            [a1 * c1 + a2 * c12, a2 * c12],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [1.0, 1.0],
        ]
    }
    fn jacobian_dot_qdot(&self, q: &[f64; 2], qd: &[f64; 2]) -> [f64; 6] {
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let w = qd[0] + qd[1];
        [
            -self.a1 * c1 * qd[0] * qd[0] - self.a2 * c12 * w * w,
            -self.a1 * s1 * qd[0] * qd[0] - self.a2 * s12 * w * w,
            0.0,
            0.0,
            0.0,
            0.0,
        ]
    }
    fn kinetic_energy(&self, q: &[f64; 2], qd: &[f64; 2]) -> f64 {
        let b = self.inertia(q);
        0.5 * (b[0][0] * qd[0] * qd[0] + 2.0 * b[0][1] * qd[0] * qd[1] + b[1][1] * qd[1] * qd[1])
    }
    fn potential_energy(&self, q: &[f64; 2]) -> f64 {
        let s = self;
        let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
        s.m1 * s.g * s.l1 * s1 + s.m2 * s.g * (s.a1 * s1 + s.l2 * s12)
    }
}
