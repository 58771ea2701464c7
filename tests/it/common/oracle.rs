//! An independent oracle for the inverse dynamics: the energies of docs/model.md
//! sections 3, 4 (first block, with p_i and u_i) and 5 written as functions of
//! positions, velocities obtained by differentiating the positions along qd
//! (dual numbers), and the Euler-Lagrange terms and the constraint Jacobian
//! obtained numerically with hyper-dual numbers. The constrained system is
//! solved with nalgebra's LU, not with Cramer's rule as in the code under test.

use delta_runtime::{MixedState, Params};
use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual, DualNum, HyperDual64};

/// The three models of docs/model.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    S,
    F,
    Fp,
}

type V<D> = [D; 3];

fn sub<D: DualNum<f64> + Copy>(a: V<D>, b: V<D>) -> V<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot<D: DualNum<f64> + Copy>(a: V<D>, b: V<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn alpha(i: usize) -> f64 {
    i as f64 * 2.0 * std::f64::consts::PI / 3.0
}

/// The shrunk elbow j'_i of docs/model.md section 1, computed from alpha_i with
/// sin and cos (not from tabulated constants).
fn elbow<D: DualNum<f64> + Copy>(p: &Params, i: usize, th: D) -> V<D> {
    let (ca, sa) = (alpha(i).cos(), alpha(i).sin());
    let rho = th.cos() * p.l1 + p.r();
    [rho * ca, rho * sa, -(th.sin() * p.l1)]
}

/// The Lagrangian L = T - V at (q, qd), q = [x, y, z, th1, th2, th3].
pub fn lagrangian(p: &Params, model: Model, q: [HyperDual64; 6], qd: [HyperDual64; 6]) -> HyperDual64 {
    let (t, v) = energies(p, model, q, qd);
    t - v
}

/// Kinetic and potential energy at (q, qd).
pub fn energies<D: DualNum<f64> + Copy>(p: &Params, model: Model, q: [D; 6], qd: [D; 6]) -> (D, D) {
    // Positions as dual numbers whose derivative part is the velocity: any
    // point P(q) evaluated at q + eps qd carries Pd in its eps part.
    let qq: [Dual<D, f64>; 6] = std::array::from_fn(|k| Dual::new(q[k], qd[k]));
    let m0 = p.m0 + p.m_p;
    let x = [qq[0], qq[1], qq[2]];
    let xd = x.map(|c| c.eps);
    let th = [qq[3], qq[4], qq[5]];
    let thd = [qd[3], qd[4], qd[5]];
    let g = p.g;
    match model {
        Model::S => {
            let mt = m0 + 1.5 * p.m2;
            let t = dot(xd, xd) * (0.5 * mt)
                + thd.iter().fold(D::zero(), |acc, &w| acc + w * w) * (0.5 * (p.m1 / 3.0 + p.m2 / 2.0) * p.l1 * p.l1);
            let v = (q[2] * mt
                - [q[3], q[4], q[5]].iter().fold(D::zero(), |a, t| a + t.sin()) * ((p.m1 / 2.0 + p.m2 / 2.0) * p.l1))
                * g;
            (t, v)
        }
        Model::F | Model::Fp => {
            let mut t = dot(xd, xd) * (0.5 * m0);
            let mut v = q[2] * m0;
            let s = p.a2 / p.l2;
            for i in 0..3 {
                let j = elbow(p, i, th[i]);
                let dvec = sub(x, j);
                // p_i = j'_i + (a2/l2)(x - j'_i), u_i = (x - j'_i)/l2
                let pc: V<Dual<D, f64>> = std::array::from_fn(|k| j[k] + dvec[k] * s);
                let u: V<Dual<D, f64>> = dvec.map(|c| c / p.l2);
                let pd = pc.map(|c| c.eps);
                t += thd[i] * thd[i] * (0.5 * (p.m1 * p.a1 * p.a1 + p.i1 + p.i3 * p.kr * p.kr));
                t += dot(pd, pd) * (0.5 * p.m2);
                if model == Model::F {
                    let ud = u.map(|c| c.eps);
                    t += dot(ud, ud) * (0.5 * p.i2);
                } else {
                    let (ca, sa) = (alpha(i).cos(), alpha(i).sin());
                    let u_r = u[0] * ca + u[1] * sa;
                    let u_t = u[1] * ca - u[0] * sa;
                    let u_z = u[2];
                    let psi = u_t.asin();
                    let beta = (-u_z).atan2(u_r);
                    let i2p = p.m2 * p.l2 * p.l2 / 3.0;
                    t += (beta.eps * beta.eps + psi.eps * psi.eps) * (0.5 * i2p);
                }
                v += -(th[i].re.sin() * (p.m1 * p.a1)) + pc[2].re * p.m2;
            }
            (t, v * g)
        }
    }
}

fn hd(re: f64, e1: f64, e2: f64) -> HyperDual64 {
    HyperDual64::new(re, e1, e2, 0.0)
}

fn state_vectors(s: &MixedState<f64>) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let cat = |a: [f64; 3], b: [f64; 3]| [a[0], a[1], a[2], b[0], b[1], b[2]];
    (cat(s.x, s.th), cat(s.xd, s.thd), cat(s.xdd, s.thdd))
}

/// `E = d/dt dL/dqd - dL/dq` at a state, by hyper-dual differentiation:
/// seeding eps1 on qd_j and eps2 along (qd, qdd) makes the eps1eps2 part of L
/// the total time derivative of dL/dqd_j.
pub fn euler_lagrange(p: &Params, model: Model, s: &MixedState<f64>) -> [f64; 6] {
    let (q, qd, qdd) = state_vectors(s);
    std::array::from_fn(|j| {
        let qa = std::array::from_fn(|k| hd(q[k], 0.0, qd[k]));
        let qda = std::array::from_fn(|k| hd(qd[k], if k == j { 1.0 } else { 0.0 }, qdd[k]));
        let ddt = lagrangian(p, model, qa, qda).eps1eps2;
        let qb = std::array::from_fn(|k| hd(q[k], if k == j { 1.0 } else { 0.0 }, 0.0));
        let qdb = std::array::from_fn(|k| hd(qd[k], 0.0, 0.0));
        let dq = lagrangian(p, model, qb, qdb).eps1;
        ddt - dq
    })
}

/// The constraint Jacobian dF/dq (3 x 6), `F_i = |x - j'_i|^2 - l2^2`, by dual numbers.
pub fn constraint_jacobian(p: &Params, s: &MixedState<f64>) -> [[f64; 6]; 3] {
    let (q, _, _) = state_vectors(s);
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let qq: [HyperDual64; 6] = std::array::from_fn(|k| hd(q[k], if k == j { 1.0 } else { 0.0 }, 0.0));
            let d = sub([qq[0], qq[1], qq[2]], elbow(p, i, qq[3 + i]));
            (dot(d, d) - p.l2 * p.l2).eps1
        })
    })
}

/// Torques of `model` at a consistent state, with optional external force.
pub fn tau(p: &Params, model: Model, s: &MixedState<f64>, h_ext: Option<[f64; 3]>) -> [f64; 3] {
    let e = euler_lagrange(p, model, s);
    let phi = constraint_jacobian(p, s);
    let h = h_ext.unwrap_or([0.0; 3]);
    // Cartesian rows: Phi_x^T lambda = E_x - h.
    let phi_x_t = Matrix3::from_fn(|r, c| phi[c][r]);
    let rhs = Vector3::new(e[0] - h[0], e[1] - h[1], e[2] - h[2]);
    let lambda = phi_x_t.lu().solve(&rhs).expect("oracle: singular Phi_x");
    // Joint rows: tau = E_th - Phi_th^T lambda, plus the joint friction.
    std::array::from_fn(|j| {
        e[3 + j] - (0..3).map(|i| phi[i][3 + j] * lambda[i]).sum::<f64>() + friction(p, j, s.thd[j])
    })
}

/// The friction torque of joint `j` at rate `thd`: `fv thd + fc sign(thd)`,
/// with `sign(0) = 0` (written out: `f64::signum(0.0)` is 1).
pub fn friction(p: &Params, j: usize, thd: f64) -> f64 {
    let sign = if thd > 0.0 {
        1.0
    } else if thd < 0.0 {
        -1.0
    } else {
        0.0
    };
    p.fv()[j] * thd + p.fc()[j] * sign
}

/// Total energy T + V and its time derivative along (qd, qdd).
pub fn energy_rate(p: &Params, model: Model, s: &MixedState<f64>) -> f64 {
    let (q, qd, qdd) = state_vectors(s);
    let qa: [HyperDual64; 6] = std::array::from_fn(|k| hd(q[k], qd[k], 0.0));
    let qda: [HyperDual64; 6] = std::array::from_fn(|k| hd(qd[k], qdd[k], 0.0));
    let (t, v) = energies(p, model, qa, qda);
    (t + v).eps1
}
