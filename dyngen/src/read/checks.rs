//! The physical check of a numeric inertia tensor (positive semi-definite, triangle
//! inequality on the principal moments).

/// The principal moments (eigenvalues) of a symmetric 3×3 tensor.
///
/// Cyclic Jacobi rotations (Golub & Van Loan, §8.5): each zeroes one off-diagonal entry; the
/// sweeps converge quadratically and stop when the off-diagonal part is below round-off of
/// the diagonal. Accurate to round-off of the largest moment, as the checks need.
pub(crate) fn principal_moments(f: &[[f64; 3]; 3]) -> [f64; 3] {
    let mut a = *f;
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= f64::EPSILON * 1e-3 * diag || off == 0.0 || !off.is_finite() {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation (c, s) that zeroes a[p][q], with |θ| ≤ π/4.
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J, with J the rotation in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
        }
    }
    [a[0][0], a[1][1], a[2][2]]
}

/// A numeric inertia tensor as both readers check it (YAML and URDF alike).
pub(crate) struct TensorCheck {
    /// The principal moments, ascending.
    pub moments: [f64; 3],
    /// A negative principal moment within round-off (1e-9 of the largest, or the moment of
    /// the body's mass at 1 µm, m · 1e-12 kg m², for the near-zero tensors published files
    /// round to ±1e-20), clamped to 0 by raising the diagonal by its magnitude; 0 if none.
    pub clamp: f64,
}

impl TensorCheck {
    /// Checks the tensor `f` of a body of mass `mass`: `Err` with the principal moments
    /// (ascending) when it is not positive semi-definite beyond round-off.
    pub fn of(f: &[[f64; 3]; 3], mass: f64) -> std::result::Result<TensorCheck, [f64; 3]> {
        let mut moments = principal_moments(f);
        moments.sort_by(|a, b| a.total_cmp(b));
        let scale = moments.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let tol = (1e-9 * scale).max(1e-12 * mass.abs());
        match moments[0] {
            least if least < -tol => Err(moments),
            least if least < 0.0 => Ok(TensorCheck {
                moments,
                clamp: -least,
            }),
            _ => Ok(TensorCheck {
                moments,
                clamp: 0.0,
            }),
        }
    }

    /// Whether the moments break the triangle inequality I1 + I2 ≥ I3 by more than 1e-9 of the
    /// largest (no rigid body has such moments, but the course's planar links and much
    /// published data do).
    pub fn breaks_triangle(&self) -> bool {
        let ev = &self.moments;
        let scale = ev.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        ev[0] + ev[1] < ev[2] - 1e-9 * scale
    }

    /// The warning line for a clamped tensor, `at` its position.
    pub fn clamp_warning(&self, at: &str, what: &str) -> String {
        format!(
            "{at}: the inertia tensor in {what} has a round-off principal moment {:.3e}: clamped to 0 (diagonal raised by {:.3e})",
            -self.clamp, self.clamp
        )
    }
}
