//! Shared test helpers: a hand-written two-link planar arm (the course's closed forms,
//! independent of the generator) and a deterministic pseudo-random generator.
#![allow(dead_code)]

use dyngen_rt::Model;

/// The course's two-link planar arm (Sciavicco–Siciliano §7.3.2), gravity along −y.
#[derive(Clone, Copy, Debug)]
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

/// The arm of the simulation and operational-space tests: unequal links.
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

impl Planar2 {
    /// 1 m links, CoM at mid-length, 2 kg each, thin-rod inertias m a²/12.
    pub fn nominal() -> Self {
        Self {
            a1: 1.0,
            a2: 1.0,
            l1: 0.5,
            l2: 0.5,
            m1: 2.0,
            m2: 2.0,
            i1: 2.0 / 12.0,
            i2: 2.0 / 12.0,
            g: 9.81,
        }
    }
}

impl Model<2> for Planar2 {
    fn inverse_dynamics(&self, q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2]) -> [f64; 2] {
        let b = self.inertia(q);
        let c = self.coriolis(q, qd);
        let g = self.gravity(q);
        core::array::from_fn(|i| {
            (0..2)
                .map(|j| b[i][j] * qdd[j] + c[i][j] * qd[j])
                .sum::<f64>()
                + g[i]
        })
    }
    fn inertia(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        let c2 = q[1].cos();
        let b11 = self.i1
            + self.m1 * self.l1 * self.l1
            + self.i2
            + self.m2 * (self.a1 * self.a1 + self.l2 * self.l2 + 2.0 * self.a1 * self.l2 * c2);
        let b12 = self.i2 + self.m2 * (self.l2 * self.l2 + self.a1 * self.l2 * c2);
        let b22 = self.i2 + self.m2 * self.l2 * self.l2;
        [[b11, b12], [b12, b22]]
    }
    fn coriolis(&self, q: &[f64; 2], qd: &[f64; 2]) -> [[f64; 2]; 2] {
        let h = -self.m2 * self.a1 * self.l2 * q[1].sin();
        [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]]
    }
    fn gravity(&self, q: &[f64; 2]) -> [f64; 2] {
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        let g2 = self.m2 * self.l2 * self.g * c12;
        [
            (self.m1 * self.l1 + self.m2 * self.a1) * self.g * c1 + g2,
            g2,
        ]
    }
    fn friction(&self, _qd: &[f64; 2]) -> [f64; 2] {
        [0.0; 2]
    }
    fn forward_dynamics(&self, q: &[f64; 2], qd: &[f64; 2], tau: &[f64; 2]) -> [f64; 2] {
        let b = self.inertia(q);
        let n = self.inverse_dynamics(q, qd, &[0.0; 2]);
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
        [
            [-self.a1 * s1 - self.a2 * s12, -self.a2 * s12],
            [self.a1 * c1 + self.a2 * c12, self.a2 * c12],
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
        0.5 * (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| qd[i] * b[i][j] * qd[j])
            .sum::<f64>()
    }
    fn potential_energy(&self, q: &[f64; 2]) -> f64 {
        let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
        (self.m1 * self.l1 + self.m2 * self.a1) * self.g * s1 + self.m2 * self.l2 * self.g * s12
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; 2],
        qd: &[f64; 2],
        qdd: &[f64; 2],
    ) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        // B and C depend on q2 only: b11' = 2k s2', b12' = k s2' with k = −m2 a1 l2, and
        // C q̇ = h (2 q̇1 q̇2 + q̇2², −q̇1²) with h = −m2 a1 l2 sin q2.
        let k = self.m2 * self.a1 * self.l2;
        let (s2, c2) = (q[1].sin(), q[1].cos());
        let (h, dh) = (-k * s2, -k * c2);
        let dg = self.gravity_jacobian(q);
        let t1 =
            -2.0 * k * s2 * qdd[0] - k * s2 * qdd[1] + dh * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]);
        let t2 = -k * s2 * qdd[0] - dh * qd[0] * qd[0];
        (
            [[dg[0][0], dg[0][1] + t1], [dg[1][0], dg[1][1] + t2]],
            [
                [2.0 * h * qd[1], 2.0 * h * (qd[0] + qd[1])],
                [-2.0 * h * qd[0], 0.0],
            ],
        )
    }
    fn gravity_jacobian(&self, q: &[f64; 2]) -> [[f64; 2]; 2] {
        let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
        let d2 = -self.m2 * self.l2 * self.g * s12;
        [
            [
                -(self.m1 * self.l1 + self.m2 * self.a1) * self.g * s1 + d2,
                d2,
            ],
            [d2, d2],
        ]
    }
}

/// Elbow-down inverse kinematics of the planar arm for the end-effector point (x, y).
pub fn planar_ik(m: &Planar2, x: f64, y: f64) -> [f64; 2] {
    let c2 = (x * x + y * y - m.a1 * m.a1 - m.a2 * m.a2) / (2.0 * m.a1 * m.a2);
    let q2 = -c2.acos();
    let q1 = y.atan2(x) - (m.a2 * q2.sin()).atan2(m.a1 + m.a2 * q2.cos());
    [q1, q2]
}

/// xorshift64*: deterministic numbers in [−1, 1).
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
