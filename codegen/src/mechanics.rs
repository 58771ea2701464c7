//! Constrained Euler-Lagrange equations, built as straight-line graph code.
//!
//! Given `L(q, qd)` and holonomic constraints `F(q) = 0` over coordinates
//! split into three unactuated Cartesian ones `x` and three actuated joints
//! `th` (MODEL.md section 6):
//!
//! ```text
//! E      = d/dt dL/dqd - dL/dq              (reverse-mode gradient, forward-mode d/dt)
//! Phi    = dF/dq                            (3 x 6)
//! Phi_x^T lambda = E_x - h_ext              (adjugate, one determinant, Cramer)
//! tau    = E_th - Phi_th^T lambda
//! ```

use crate::diff::{gradient, time_derivative};
use crate::graph::{Graph, Id};

/// The coordinates of a delta-like system: input node ids of `q`, `qd`, `qdd`
/// (the first three Cartesian, the last three actuated).
#[derive(Clone, Copy, Debug)]
pub struct Coordinates {
    /// Positions `[x, y, z, th1, th2, th3]`.
    pub q: [Id; 6],
    /// Velocities.
    pub qd: [Id; 6],
    /// Accelerations.
    pub qdd: [Id; 6],
}

/// The inverse-dynamics outputs and the intermediate quantities the checks use.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    /// Motor torques.
    pub tau: [Id; 3],
    /// `det Phi_x`: zero at a singular configuration.
    pub det_phi_x: Id,
    /// The constraint values `F_i(q)`: zero on a consistent state.
    pub residuals: [Id; 3],
    /// The Euler-Lagrange terms `E`.
    pub e: [Id; 6],
    /// The constraint Jacobian `Phi = dF/dq`, row `i` for constraint `i`.
    pub phi: [[Id; 6]; 3],
}

/// Builds `E`, `Phi`, `lambda` and `tau` for `lagrangian` and `constraints`.
/// `h_ext` (input ids) is an external force on the Cartesian coordinates.
pub fn inverse_dynamics(
    g: &mut Graph,
    lagrangian: Id,
    constraints: [Id; 3],
    c: &Coordinates,
    h_ext: Option<[Id; 3]>,
) -> Dynamics {
    let vars: Vec<Id> = c.q.iter().chain(c.qd.iter()).copied().collect();
    let grad = gradient(g, lagrangian, &vars);
    let tangents: Vec<(Id, Id)> = (0..6).flat_map(|k| [(c.q[k], c.qd[k]), (c.qd[k], c.qdd[k])]).collect();
    let e: [Id; 6] = std::array::from_fn(|k| {
        let ddt = time_derivative(g, grad[6 + k], &tangents);
        g.sub(ddt, grad[k])
    });

    let phi: [[Id; 6]; 3] = constraints.map(|f| {
        let row = gradient(g, f, &c.q);
        std::array::from_fn(|k| row[k])
    });
    let (tau, det_phi_x, _lambda) = assemble(g, &e, &phi, h_ext);
    Dynamics { tau, det_phi_x, residuals: constraints, e, phi }
}

/// The constrained solve on top of `E` and `Phi`: `Phi_x^T lambda = E_x - h`,
/// `tau = E_th - Phi_th^T lambda`. Returns `(tau, det Phi_x, lambda)`.
pub fn assemble(g: &mut Graph, e: &[Id; 6], phi: &[[Id; 6]; 3], h_ext: Option<[Id; 3]>) -> ([Id; 3], Id, [Id; 3]) {
    // A = Phi_x^T: A[r][k] = dF_k/dx_r.
    let a: [[Id; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|k| phi[k][r]));
    let b: [Id; 3] = std::array::from_fn(|r| match h_ext {
        Some(h) => g.sub(e[r], h[r]),
        None => e[r],
    });
    let (det, lambda) = solve3(g, a, b);
    let tau = std::array::from_fn(|j| {
        let mut t = e[3 + j];
        for (i, &l) in lambda.iter().enumerate() {
            let p = g.mul(phi[i][3 + j], l);
            t = g.sub(t, p);
        }
        t
    });
    (tau, det, lambda)
}

/// Solves `a x = b` for a 3x3 `a` by Cramer's rule in adjugate form: the
/// cofactors once, the determinant once, one reciprocal. Returns `(det a, x)`.
pub fn solve3(g: &mut Graph, a: [[Id; 3]; 3], b: [Id; 3]) -> (Id, [Id; 3]) {
    let minor = |g: &mut Graph, r0: usize, r1: usize, c0: usize, c1: usize| {
        let p = g.mul(a[r0][c0], a[r1][c1]);
        let q = g.mul(a[r0][c1], a[r1][c0]);
        g.sub(p, q)
    };
    // Cofactor C[r][c]; the inverse is C^T / det.
    let cof: [[Id; 3]; 3] = std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let (r0, r1) = ((r + 1) % 3, (r + 2) % 3);
            let (c0, c1) = ((c + 1) % 3, (c + 2) % 3);
            // The cyclic choice of rows and columns carries the sign.
            minor(g, r0, r1, c0, c1)
        })
    });
    let mut det = g.constant(0.0);
    for c in 0..3 {
        let t = g.mul(a[0][c], cof[0][c]);
        det = g.add(det, t);
    }
    let one = g.constant(1.0);
    let inv = g.div(one, det);
    let x = std::array::from_fn(|i| {
        let mut s = g.constant(0.0);
        for (r, &br) in b.iter().enumerate() {
            let t = g.mul(cof[r][i], br);
            s = g.add(s, t);
        }
        g.mul(s, inv)
    });
    (det, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cramer_solves_a_3x3_system() {
        let mut g = Graph::new();
        let m = [[2.0, -1.0, 0.5], [0.3, 4.0, -2.0], [1.0, 1.0, 3.0]];
        let a: [[Id; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| g.input(&format!("a{r}{c}"))));
        let b: [Id; 3] = std::array::from_fn(|r| g.input(&format!("b{r}")));
        let (det, x) = solve3(&mut g, a, b);
        let mut inputs: Vec<f64> = m.iter().flatten().copied().collect();
        inputs.extend([1.0, -2.0, 0.5]);
        let v = g.eval(&[det, x[0], x[1], x[2]], &inputs, &[]);
        let want_det = 2.0 * (12.0 + 2.0) + 1.0 * (0.9 + 2.0) + 0.5 * (0.3 - 4.0);
        assert!((v[0] - want_det).abs() < 1e-12);
        for r in 0..3 {
            let lhs: f64 = (0..3).map(|c| m[r][c] * v[1 + c]).sum();
            assert!((lhs - inputs[9 + r]).abs() < 1e-12, "row {r}");
        }
    }
}
