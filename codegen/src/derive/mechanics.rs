//! Constrained Euler-Lagrange equations, built as straight-line graph code.
//!
//! Given `L(q, qd)` and holonomic constraints `F(q) = 0` over coordinates
//! split into three unactuated Cartesian ones `x` and three actuated joints
//! `th` (docs/model.md section 6):
//!
//! ```text
//! E      = d/dt dL/dqd - dL/dq              (reverse-mode gradient, forward-mode d/dt)
//! Phi    = dF/dq                            (3 x 6)
//! Phi_x^T lambda = E_x - h_ext              (adjugate, one determinant, Cramer)
//! tau    = E_th - Phi_th^T lambda
//! ```
//!
//! The factorisation of `Phi_x` is a value of its own, so that the joint-space
//! entry point solves its rate maps (`Phi_x xd = ...`) with the same
//! determinant and reciprocal as the multipliers.

use crate::graph::diff::{gradient, time_derivative};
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

/// The Euler-Lagrange terms and the constraint Jacobian of a Lagrangian,
/// before the constrained solve.
#[derive(Clone, Copy, Debug)]
pub struct Equations {
    /// `E = d/dt dL/dqd - dL/dq`.
    pub e: [Id; 6],
    /// `Phi = dF/dq`, row `i` for constraint `i`.
    pub phi: [[Id; 6]; 3],
}

/// Builds `E` and `Phi` for `lagrangian` and `constraints`.
pub fn equations(g: &mut Graph, lagrangian: Id, constraints: [Id; 3], c: &Coordinates) -> Equations {
    let vars: Vec<Id> = c.q.iter().chain(c.qd.iter()).copied().collect();
    let grad = gradient(g, lagrangian, &vars);
    let tangents = c.tangents();
    let e: [Id; 6] = std::array::from_fn(|k| {
        let ddt = time_derivative(g, grad[6 + k], &tangents);
        g.sub(ddt, grad[k])
    });
    let phi: [[Id; 6]; 3] = constraints.map(|f| {
        let row = gradient(g, f, &c.q);
        std::array::from_fn(|k| row[k])
    });
    Equations { e, phi }
}

impl Coordinates {
    /// `q -> qd` and `qd -> qdd`: the tangents of a total time derivative.
    pub fn tangents(&self) -> Vec<(Id, Id)> {
        (0..6).flat_map(|k| [(self.q[k], self.qd[k]), (self.qd[k], self.qdd[k])]).collect()
    }
}

/// A 3x3 matrix factorised once, by Cramer's rule in adjugate form: the
/// cofactors, the determinant and one reciprocal, shared by every solve with
/// the matrix or its transpose.
#[derive(Clone, Copy, Debug)]
pub struct Factorized {
    cof: [[Id; 3]; 3],
    /// The determinant.
    pub det: Id,
    reciprocal: Reciprocal,
}

/// The one reciprocal a factorisation holds: the other is its negation,
/// formed only where a solve asks for it.
#[derive(Clone, Copy, Debug)]
enum Reciprocal {
    /// `1 / det`, from the expansion.
    Inv(Id),
    /// `-1 / det`, as forward kinematics has it.
    MinusInv(Id),
}

/// Factorises `a`.
pub fn factorize(g: &mut Graph, a: [[Id; 3]; 3]) -> Factorized {
    let cof = cofactors(g, a);
    let mut det = g.constant(0.0);
    for c in 0..3 {
        let t = g.mul(a[0][c], cof[0][c]);
        det = g.add(det, t);
    }
    let one = g.constant(1.0);
    let inv = g.div(one, det);
    Factorized { cof, det, reciprocal: Reciprocal::Inv(inv) }
}

/// What a matrix's geometry gives in a cheaper or shorter form than the
/// cofactor expansion (forward kinematics has it: see `derive::kinematics`).
pub struct Known {
    /// The cofactors `C[r][c]`, as [`factorize`] would expand them.
    pub cof: [[Id; 3]; 3],
    /// The determinant.
    pub det: Id,
    /// Minus its reciprocal (the reciprocal itself is its negation, formed
    /// only if a solve asks for it).
    pub minus_inv: Id,
}

/// A matrix factorised by what is known of it: nothing is expanded. The
/// caller holds its cofactors to the expansion ([`cofactors`]).
pub fn factorize_known(k: Known) -> Factorized {
    Factorized { cof: k.cof, det: k.det, reciprocal: Reciprocal::MinusInv(k.minus_inv) }
}

/// The cofactors `C[r][c]` of `a`; the inverse is `C^T / det`. The cyclic
/// choice of rows and columns carries the sign.
pub fn cofactors(g: &mut Graph, a: [[Id; 3]; 3]) -> [[Id; 3]; 3] {
    let minor = |g: &mut Graph, r0: usize, r1: usize, c0: usize, c1: usize| {
        let p = g.mul(a[r0][c0], a[r1][c1]);
        let q = g.mul(a[r0][c1], a[r1][c0]);
        g.sub(p, q)
    };
    std::array::from_fn(|r| std::array::from_fn(|c| minor(g, (r + 1) % 3, (r + 2) % 3, (c + 1) % 3, (c + 2) % 3)))
}

impl Factorized {
    /// `x` with `a x = -b` (`x_i = -sum_r C[r][i] b_r / det`), scaled by
    /// `-1 / det` so that the negation is paid once (or not at all, where it
    /// is known) rather than per term.
    pub fn solve_negated(&self, g: &mut Graph, b: [Id; 3]) -> [Id; 3] {
        let scale = self.minus_inv(g);
        self.combine(g, b, scale, |cof, r, i| cof[r][i])
    }

    /// `x` with `a^T x = b`: `x_i = sum_r C[i][r] b_r / det`.
    pub fn solve_transposed(&self, g: &mut Graph, b: [Id; 3]) -> [Id; 3] {
        let scale = self.inv(g);
        self.combine(g, b, scale, |cof, r, i| cof[i][r])
    }

    /// `C^T b` (`y_i = sum_r C[r][i] b_r`): `det` times the solution of `a y
    /// = b`, for a caller that has folded the scale into `b`.
    pub fn adjugate_times(&self, g: &mut Graph, b: [Id; 3]) -> [Id; 3] {
        self.combine_unscaled(g, b, |cof, r, i| cof[r][i])
    }

    /// `C b` (`y_i = sum_r C[i][r] b_r`): `det` times the solution of `a^T y
    /// = b`.
    pub fn adjugate_transposed_times(&self, g: &mut Graph, b: [Id; 3]) -> [Id; 3] {
        self.combine_unscaled(g, b, |cof, r, i| cof[i][r])
    }

    /// `1 / det`: the one held, or the other negated.
    fn inv(&self, g: &mut Graph) -> Id {
        match self.reciprocal {
            Reciprocal::Inv(r) => r,
            Reciprocal::MinusInv(m) => g.neg(m),
        }
    }

    /// `-1 / det`: the one held, or the other negated.
    fn minus_inv(&self, g: &mut Graph) -> Id {
        match self.reciprocal {
            Reciprocal::Inv(r) => g.neg(r),
            Reciprocal::MinusInv(m) => m,
        }
    }

    fn combine(
        &self,
        g: &mut Graph,
        b: [Id; 3],
        scale: Id,
        pick: impl Fn(&[[Id; 3]; 3], usize, usize) -> Id,
    ) -> [Id; 3] {
        self.combine_unscaled(g, b, pick).map(|s| g.mul(s, scale))
    }

    fn combine_unscaled(&self, g: &mut Graph, b: [Id; 3], pick: impl Fn(&[[Id; 3]; 3], usize, usize) -> Id) -> [Id; 3] {
        std::array::from_fn(|i| {
            let mut s = g.constant(0.0);
            for (r, &br) in b.iter().enumerate() {
                let t = g.mul(pick(&self.cof, r, i), br);
                s = g.add(s, t);
            }
            s
        })
    }
}

/// The constrained solve on top of `E` and `Phi`: `Phi_x^T lambda = E_x - h`,
/// `tau = E_th - Phi_th^T lambda`, with `Phi_x` factorised as `phi_x`.
pub fn torques(g: &mut Graph, eq: &Equations, phi_x: &Factorized, h_ext: Option<[Id; 3]>) -> [Id; 3] {
    let b = generalized_forces(g, eq, h_ext);
    let lambda = phi_x.solve_transposed(g, b);
    std::array::from_fn(|j| {
        let mut t = eq.e[3 + j];
        for (i, &l) in lambda.iter().enumerate() {
            let p = g.mul(eq.phi[i][3 + j], l);
            t = g.sub(t, p);
        }
        t
    })
}

/// [`torques`] for a diagonal `Phi_th` whose entries come multiplied by `-1
/// / det Phi_x` as `scaled`: `tau_j = E_th_j + scaled_j (C (E_x - h))_j`.
/// The multipliers are never formed, and the products `scaled` serve other
/// solves with `Phi_x` too (the joint form's velocities). An error if an
/// off-diagonal entry of `Phi_th` is not the constant zero.
pub fn torques_scaled(
    g: &mut Graph,
    eq: &Equations,
    phi_x: &Factorized,
    h_ext: Option<[Id; 3]>,
    scaled: [Id; 3],
) -> Result<[Id; 3], String> {
    for (i, row) in eq.phi.iter().enumerate() {
        for j in (0..3).filter(|&j| j != i) {
            if g.const_value(row[3 + j]) != Some(0.0) {
                return Err(format!("Phi_th is not diagonal: constraint {} depends on th{}", i + 1, j + 1));
            }
        }
    }
    let b = generalized_forces(g, eq, h_ext);
    let c = phi_x.adjugate_transposed_times(g, b);
    Ok(std::array::from_fn(|j| {
        let p = g.mul(scaled[j], c[j]);
        g.add(eq.e[3 + j], p)
    }))
}

/// `E_x - h`, the right-hand side of the multipliers' equations.
fn generalized_forces(g: &mut Graph, eq: &Equations, h_ext: Option<[Id; 3]>) -> [Id; 3] {
    std::array::from_fn(|r| match h_ext {
        Some(h) => g.sub(eq.e[r], h[r]),
        None => eq.e[r],
    })
}

/// The solution of `A x = b` for a symmetric `A` (its upper triangle is
/// read) by `A = L D L^T`, with the pivots `D`: all three positive exactly
/// when `A` is positive definite, which the caller checks. One division per
/// pivot; the solve multiplies by the reciprocals.
pub fn solve_symmetric(g: &mut Graph, a: [[Id; 3]; 3], b: [Id; 3]) -> ([Id; 3], [Id; 3]) {
    let d1 = a[0][0];
    let r1 = recip(g, d1);
    let l21 = g.mul(a[0][1], r1);
    let l31 = g.mul(a[0][2], r1);
    let p = g.mul(l21, a[0][1]);
    let d2 = g.sub(a[1][1], p);
    let r2 = recip(g, d2);
    // u = A23 - l31 A12 = l32 d2.
    let p = g.mul(l31, a[0][1]);
    let u = g.sub(a[1][2], p);
    let l32 = g.mul(u, r2);
    let p = g.mul(l31, a[0][2]);
    let q = g.mul(l32, u);
    let d3 = {
        let t = g.sub(a[2][2], p);
        g.sub(t, q)
    };
    let r3 = recip(g, d3);
    // L y = b, then D z = y, then L^T x = z.
    let y1 = b[0];
    let p = g.mul(l21, y1);
    let y2 = g.sub(b[1], p);
    let (p, q) = (g.mul(l31, y1), g.mul(l32, y2));
    let y3 = {
        let t = g.sub(b[2], p);
        g.sub(t, q)
    };
    let x3 = g.mul(y3, r3);
    let z2 = g.mul(y2, r2);
    let p = g.mul(l32, x3);
    let x2 = g.sub(z2, p);
    let z1 = g.mul(y1, r1);
    let (p, q) = (g.mul(l21, x2), g.mul(l31, x3));
    let x1 = {
        let t = g.sub(z1, p);
        g.sub(t, q)
    };
    ([d1, d2, d3], [x1, x2, x3])
}

fn recip(g: &mut Graph, a: Id) -> Id {
    let one = g.constant(1.0);
    g.div(one, a)
}

/// `Phi_x` (rows `dF_i/dx`) of `eq`.
pub fn phi_x(eq: &Equations) -> [[Id; 3]; 3] {
    std::array::from_fn(|i| [eq.phi[i][0], eq.phi[i][1], eq.phi[i][2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_solve_finds_the_solution_and_the_pivots() {
        let mut g = Graph::new();
        // Positive definite; the lower triangle is junk and must not be read.
        let m = [[4.0, 1.0, -0.5], [99.0, 3.0, 0.25], [99.0, 99.0, 2.0]];
        let a: [[Id; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| g.input(&format!("a{r}{c}"))));
        let b: [Id; 3] = std::array::from_fn(|r| g.input(&format!("b{r}")));
        let (d, x) = solve_symmetric(&mut g, a, b);
        let mut inputs: Vec<f64> = m.iter().flatten().copied().collect();
        inputs.extend([1.0, -2.0, 0.5]);
        let v = g.eval(&[d[0], d[1], d[2], x[0], x[1], x[2]], &inputs, &[]);
        let sym = |r: usize, c: usize| m[r.min(c)][r.max(c)];
        for r in 0..3 {
            let ax: f64 = (0..3).map(|c| sym(r, c) * v[3 + c]).sum();
            assert!((ax - inputs[9 + r]).abs() < 1e-12, "row {r}");
        }
        // The product of the pivots is the determinant.
        let det = 4.0 * (3.0 * 2.0 - 0.0625) - 1.0 * (2.0 + 0.125) - 0.5 * (0.25 + 1.5);
        assert!((v[0] * v[1] * v[2] - det).abs() < 1e-12);
        assert!(v[..3].iter().all(|&p| p > 0.0));
    }

    #[test]
    fn one_factorisation_solves_a_3x3_system_and_its_transpose() {
        let m = [[2.0, -1.0, 0.5], [0.3, 4.0, -2.0], [1.0, 1.0, 3.0]];
        let want_det = 2.0 * (12.0 + 2.0) + 1.0 * (0.9 + 2.0) + 0.5 * (0.3 - 4.0);
        // Both the expansion and a factorisation told minus its reciprocal
        // (so that the transposed solve forms the reciprocal itself), which
        // must not differ in what they solve.
        for told in [false, true] {
            let mut g = Graph::new();
            let a: [[Id; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|c| g.input(&format!("a{r}{c}"))));
            let b: [Id; 3] = std::array::from_fn(|r| g.input(&format!("b{r}")));
            let mut f = factorize(&mut g, a);
            if told {
                let det = g.constant(want_det);
                let minus_inv = g.constant(-1.0 / want_det);
                let cof = cofactors(&mut g, a);
                f = factorize_known(Known { cof, det, minus_inv });
            }
            let x = f.solve_negated(&mut g, b);
            let y = f.solve_transposed(&mut g, b);
            // The adjugate's products are det times the solutions.
            let z = f.adjugate_transposed_times(&mut g, b);
            let w = f.adjugate_times(&mut g, b);
            let mut inputs: Vec<f64> = m.iter().flatten().copied().collect();
            inputs.extend([1.0, -2.0, 0.5]);
            let out = [f.det, x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2], w[0], w[1], w[2]];
            let v = g.eval(&out, &inputs, &[]);
            assert!((v[0] - want_det).abs() < 1e-12);
            for r in 0..3 {
                let ax: f64 = (0..3).map(|c| m[r][c] * v[1 + c]).sum();
                let aty: f64 = (0..3).map(|c| m[c][r] * v[4 + c]).sum();
                let atz: f64 = (0..3).map(|c| m[c][r] * v[7 + c]).sum();
                let aw: f64 = (0..3).map(|c| m[r][c] * v[10 + c]).sum();
                assert!((ax + inputs[9 + r]).abs() < 1e-12, "row {r}, told {told}");
                assert!((aty - inputs[9 + r]).abs() < 1e-12, "transposed row {r}, told {told}");
                assert!((atz - want_det * inputs[9 + r]).abs() < 1e-12, "adjugate transposed row {r}, told {told}");
                assert!((aw - want_det * inputs[9 + r]).abs() < 1e-12, "adjugate row {r}, told {told}");
            }
        }
    }

    /// Equations of a constrained system with inputs for every entry of
    /// `E` and `Phi`, and `Phi_th` diagonal unless `coupled`.
    fn system(g: &mut Graph, coupled: bool) -> Equations {
        let e: [Id; 6] = std::array::from_fn(|k| g.input(&format!("e{k}")));
        let phi: [[Id; 6]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|k| match k {
                0..=2 => g.input(&format!("px{i}{k}")),
                _ if k == 3 + i || coupled => g.input(&format!("pt{i}{k}")),
                _ => g.constant(0.0),
            })
        });
        Equations { e, phi }
    }

    #[test]
    fn scaled_torques_are_the_multipliers_torques() {
        let mut g = Graph::new();
        let eq = system(&mut g, false);
        let h: [Id; 3] = std::array::from_fn(|r| g.input(&format!("h{r}")));
        let f = factorize(&mut g, phi_x(&eq));
        let want = torques(&mut g, &eq, &f, Some(h));
        // scaled_j = Phi_th,jj * (-1 / det), as the joint form forms it.
        let minus_inv = f.minus_inv(&mut g);
        let scaled: [Id; 3] = std::array::from_fn(|j| g.mul(eq.phi[j][3 + j], minus_inv));
        let got = torques_scaled(&mut g, &eq, &f, Some(h), scaled).expect("Phi_th is diagonal");
        // A well-conditioned Phi_x and unrelated values elsewhere.
        let mut next = crate::graph::sample_sequence(7, 0.4);
        let inputs: Vec<f64> = g
            .inputs()
            .iter()
            .map(|n| match n.strip_prefix("px").map(|rc| rc.as_bytes()) {
                Some([r, c]) if r == c => 3.0 + next(),
                _ => next(),
            })
            .collect();
        let v = g.eval(&[want, got].concat(), &inputs, &[]);
        for j in 0..3 {
            assert!(
                (v[j] - v[3 + j]).abs() <= 1e-12 * (1.0 + v[j].abs()),
                "tau{}: {} against {}",
                j + 1,
                v[3 + j],
                v[j]
            );
        }
    }

    #[test]
    fn scaled_torques_refuse_a_coupled_phi_th() {
        let mut g = Graph::new();
        let eq = system(&mut g, true);
        let f = factorize(&mut g, phi_x(&eq));
        let scaled = [eq.phi[0][3], eq.phi[1][4], eq.phi[2][5]];
        let err = torques_scaled(&mut g, &eq, &f, None, scaled).expect_err("Phi_th is coupled");
        assert!(err.contains("not diagonal") && err.contains("constraint 1 depends on th2"), "{err}");
    }
}
