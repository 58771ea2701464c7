//! Symbolic differentiation over the [`Graph`]: the gradient of a scalar by
//! reverse mode (one sweep, adjoints shared across variables), and the total
//! time derivative along given tangents by forward mode. Both add their nodes
//! to the same graph, through the folding constructors.
//!
//! ```text
//! use delta_codegen::{diff, graph::Graph};
//! let mut g = Graph::new();
//! let (x, y) = (g.input("x"), g.input("y"));
//! let xy = g.mul(x, y);
//! let f = g.sin(xy); // f = sin(x y)
//! let grad = diff::gradient(&mut g, f, &[x, y]);
//! let v = g.eval(&grad, &[0.5, 2.0], &[]);
//! assert!((v[0] - 2.0 * 1.0f64.cos()).abs() < 1e-15);
//! ```

use crate::graph::op::Op;
use crate::graph::{Graph, Id, Node};
use std::collections::HashMap;

/// The local partial derivatives of node `id` with respect to each of its
/// children, `(child, d node / d child)`: the one table both modes use.
fn partials(g: &mut Graph, id: Id) -> Vec<(Id, Id)> {
    let one = g.constant(1.0);
    match g.node(id) {
        Node::Const(_) | Node::Input(_) | Node::Param(_) => Vec::new(),
        Node::Powi(x, p) => {
            let xp = g.powi(x, p - 1);
            let k = g.constant(p as f64);
            vec![(x, g.mul(k, xp))]
        }
        Node::Binary(op, l, r) => match op {
            Op::Add => vec![(l, one), (r, one)],
            Op::Sub => vec![(l, one), (r, g.constant(-1.0))],
            Op::Mul => vec![(l, r), (r, l)],
            Op::Div => {
                // d(l/r) = dl / r - (l/r) dr / r
                let inv = g.div(one, r);
                let q = g.mul(id, inv);
                vec![(l, inv), (r, g.neg(q))]
            }
            Op::Atan2 => {
                // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
                let (y, x) = (l, r);
                let x2 = g.powi(x, 2);
                let y2 = g.powi(y, 2);
                let r2 = g.add(x2, y2);
                let dy = g.div(x, r2);
                let t = g.div(y, r2);
                vec![(y, dy), (x, g.neg(t))]
            }
            unary => unreachable!("{unary} is unary"),
        },
        Node::Unary(op, x) => {
            let d = match op {
                Op::Neg => g.constant(-1.0),
                Op::Sqrt => {
                    // d sqrt(x) = dx / (2 sqrt(x))
                    let two = g.constant(2.0);
                    let den = g.mul(two, id);
                    g.div(one, den)
                }
                // Piecewise constant; its jump (at zero rate) is not
                // differentiated through: friction enters the torques, and
                // derivatives are taken of them only by parameters and
                // accelerations, on which its argument does not depend.
                Op::Sign => g.constant(0.0),
                Op::Sin => g.cos(x),
                Op::Cos => {
                    let s = g.sin(x);
                    g.neg(s)
                }
                Op::Asin | Op::Acos => {
                    // d asin(x) = dx / sqrt(1 - x^2) = -d acos(x)
                    let x2 = g.powi(x, 2);
                    let w = g.sub(one, x2);
                    let s = g.sqrt(w);
                    let d = g.div(one, s);
                    if op == Op::Acos {
                        g.neg(d)
                    } else {
                        d
                    }
                }
                binary => unreachable!("{binary} is binary"),
            };
            vec![(x, d)]
        }
    }
}

/// `d y / d v` for each `v` in `vars` (which must be input or parameter nodes).
pub fn gradient(g: &mut Graph, y: Id, vars: &[Id]) -> Vec<Id> {
    let n = y.index() + 1;
    let depends = g.depends_on(vars);
    let mut adj: Vec<Option<Id>> = vec![None; n];
    adj[y.index()] = Some(g.constant(1.0));
    for k in (0..n).rev() {
        let Some(a) = adj[k] else { continue };
        if !depends[k] {
            continue;
        }
        for (child, partial) in partials(g, Id(k as u32)) {
            let c = child.index();
            if depends[c] {
                let contribution = g.mul(a, partial);
                adj[c] = Some(match adj[c] {
                    Some(prev) => g.add(prev, contribution),
                    None => contribution,
                });
            }
        }
    }
    vars.iter().map(|v| if v.index() < n { adj[v.index()] } else { None }.unwrap_or_else(|| g.constant(0.0))).collect()
}

/// The total time derivative of `e` when each input `v` in `tangents` moves
/// with rate `tangents[v]` (for example `q -> qd`, `qd -> qdd`); everything
/// else is constant in time.
pub fn time_derivative(g: &mut Graph, e: Id, tangents: &[(Id, Id)]) -> Id {
    let mut memo: HashMap<Id, Id> = HashMap::new();
    let leaves: Vec<Id> = tangents.iter().map(|t| t.0).collect();
    let depends = g.depends_on(&leaves);
    for &(v, t) in tangents {
        memo.insert(v, t);
    }
    let zero = g.constant(0.0);
    for (k, &dep) in depends.iter().enumerate().take(e.index() + 1) {
        let id = Id(k as u32);
        if !dep || memo.contains_key(&id) {
            continue;
        }
        let mut total = zero;
        for (child, partial) in partials(g, id) {
            if let Some(&dc) = memo.get(&child) {
                let t = g.mul(partial, dc);
                total = g.add(total, t);
            }
        }
        memo.insert(id, total);
    }
    memo.get(&e).copied().unwrap_or(zero)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn gradients_of_known_functions() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let (xv, yv) = (0.4, -1.3);
        // f = x^3 / y + atan2(y, x) + sqrt(x) cos(y) - asin(x)
        let x3 = g.powi(x, 3);
        let t1 = g.div(x3, y);
        let t2 = g.atan2(y, x);
        let sx = g.sqrt(x);
        let cy = g.cos(y);
        let t3 = g.mul(sx, cy);
        let t4 = g.asin(x);
        let s = g.add(t1, t2);
        let s = g.add(s, t3);
        let f = g.sub(s, t4);
        let grad = gradient(&mut g, f, &[x, y]);
        let v = g.eval(&grad, &[xv, yv], &[]);
        let r2 = xv * xv + yv * yv;
        let dfx = 3.0 * xv * xv / yv - yv / r2 + 0.5 / xv.sqrt() * yv.cos() - 1.0 / (1.0 - xv * xv).sqrt();
        let dfy = -xv.powi(3) / (yv * yv) + xv / r2 - xv.sqrt() * yv.sin();
        assert!(close(v[0], dfx), "{} {}", v[0], dfx);
        assert!(close(v[1], dfy), "{} {}", v[1], dfy);
    }

    #[test]
    fn gradient_of_an_independent_variable_is_zero() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let f = g.sin(x);
        let grad = gradient(&mut g, f, &[y]);
        assert_eq!(g.const_value(grad[0]), Some(0.0));
    }

    #[test]
    fn time_derivative_follows_the_chain_rule() {
        let mut g = Graph::new();
        let (q, qd, qdd) = (g.input("q"), g.input("qd"), g.input("qdd"));
        // e = qd * sin(q): de/dt = qdd sin(q) + qd^2 cos(q)
        let s = g.sin(q);
        let e = g.mul(qd, s);
        let de = time_derivative(&mut g, e, &[(q, qd), (qd, qdd)]);
        let (a, b, c) = (0.7, -2.0, 3.5);
        let v = g.eval(&[de], &[a, b, c], &[])[0];
        assert!(close(v, c * a.sin() + b * b * a.cos()));
    }
}
