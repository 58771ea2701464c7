//! Gradients and time derivatives of random expressions agree with hyper-dual
//! numbers evaluated on the same expressions.

use crate::graph::diff::{gradient, time_derivative};
use crate::graph::{Graph, Id};
use num_dual::{DualNum, HyperDual64};
use proptest::prelude::*;

/// A random expression over three variables. Functions with a restricted
/// domain are applied to arguments that stay inside it.
#[derive(Clone, Debug)]
enum E {
    Var(usize),
    Const(f64),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    /// a / (b^2 + 1)
    Div(Box<E>, Box<E>),
    Neg(Box<E>),
    Square(Box<E>),
    /// sqrt(a^2 + 1)
    Sqrt(Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    /// asin(sin(a) / 2)
    Asin(Box<E>),
    /// acos(cos(a) / 2)
    Acos(Box<E>),
    /// atan2(a, b^2 + 1)
    Atan2(Box<E>, Box<E>),
}

fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![(0usize..3).prop_map(E::Var), (-2.0f64..2.0).prop_map(E::Const)];
    leaf.prop_recursive(5, 40, 2, |inner| {
        let b = |e: E| Box::new(e);
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| E::Add(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| E::Sub(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| E::Mul(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| E::Div(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| E::Atan2(b(x), b(y))),
            inner.clone().prop_map(move |x| E::Neg(b(x))),
            inner.clone().prop_map(move |x| E::Square(b(x))),
            inner.clone().prop_map(move |x| E::Sqrt(b(x))),
            inner.clone().prop_map(move |x| E::Sin(b(x))),
            inner.clone().prop_map(move |x| E::Cos(b(x))),
            inner.clone().prop_map(move |x| E::Asin(b(x))),
            inner.prop_map(move |x| E::Acos(b(x))),
        ]
    })
}

fn build(g: &mut Graph, e: &E, vars: &[Id; 3]) -> Id {
    let one = g.constant(1.0);
    match e {
        E::Var(k) => vars[*k],
        E::Const(c) => g.constant(*c),
        E::Add(a, b) => {
            let (a, b) = (build(g, a, vars), build(g, b, vars));
            g.add(a, b)
        }
        E::Sub(a, b) => {
            let (a, b) = (build(g, a, vars), build(g, b, vars));
            g.sub(a, b)
        }
        E::Mul(a, b) => {
            let (a, b) = (build(g, a, vars), build(g, b, vars));
            g.mul(a, b)
        }
        E::Div(a, b) => {
            let (a, b) = (build(g, a, vars), build(g, b, vars));
            let b2 = g.powi(b, 2);
            let den = g.add(b2, one);
            g.div(a, den)
        }
        E::Neg(a) => {
            let a = build(g, a, vars);
            g.neg(a)
        }
        E::Square(a) => {
            let a = build(g, a, vars);
            g.mul(a, a)
        }
        E::Sqrt(a) => {
            let a = build(g, a, vars);
            let a2 = g.powi(a, 2);
            let w = g.add(a2, one);
            g.sqrt(w)
        }
        E::Sin(a) => {
            let a = build(g, a, vars);
            g.sin(a)
        }
        E::Cos(a) => {
            let a = build(g, a, vars);
            g.cos(a)
        }
        E::Asin(a) => {
            let a = build(g, a, vars);
            let s = g.sin(a);
            let half = g.constant(0.5);
            let w = g.mul(s, half);
            g.asin(w)
        }
        E::Acos(a) => {
            let a = build(g, a, vars);
            let s = g.cos(a);
            let half = g.constant(0.5);
            let w = g.mul(s, half);
            g.acos(w)
        }
        E::Atan2(a, b) => {
            let (a, b) = (build(g, a, vars), build(g, b, vars));
            let b2 = g.powi(b, 2);
            let den = g.add(b2, one);
            g.atan2(a, den)
        }
    }
}

fn eval(e: &E, v: &[HyperDual64; 3]) -> HyperDual64 {
    let one = HyperDual64::from(1.0);
    match e {
        E::Var(k) => v[*k],
        E::Const(c) => HyperDual64::from(*c),
        E::Add(a, b) => eval(a, v) + eval(b, v),
        E::Sub(a, b) => eval(a, v) - eval(b, v),
        E::Mul(a, b) => eval(a, v) * eval(b, v),
        E::Div(a, b) => {
            let bb = eval(b, v);
            eval(a, v) / (bb * bb + one)
        }
        E::Neg(a) => -eval(a, v),
        E::Square(a) => {
            let x = eval(a, v);
            x * x
        }
        E::Sqrt(a) => {
            let x = eval(a, v);
            (x * x + one).sqrt()
        }
        E::Sin(a) => eval(a, v).sin(),
        E::Cos(a) => eval(a, v).cos(),
        E::Asin(a) => (eval(a, v).sin() * 0.5).asin(),
        E::Acos(a) => (eval(a, v).cos() * 0.5).acos(),
        E::Atan2(a, b) => {
            let bb = eval(b, v);
            eval(a, v).atan2(bb * bb + one)
        }
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn gradient_matches_hyper_dual_partials(e in expr(), p in prop::array::uniform3(-1.5f64..1.5)) {
        let mut g = Graph::new();
        let vars = [g.input("a"), g.input("b"), g.input("c")];
        let f = build(&mut g, &e, &vars);
        let grad = gradient(&mut g, f, &vars);
        let got = g.eval(&grad, &p, &[]);
        for (k, &got_k) in got.iter().enumerate() {
            let v: [HyperDual64; 3] =
                std::array::from_fn(|j| HyperDual64::new(p[j], if j == k { 1.0 } else { 0.0 }, 0.0, 0.0));
            let want = eval(&e, &v).eps1;
            prop_assert!(close(got_k, want), "d/d{k}: {got_k} vs {want}");
        }
    }

    #[test]
    fn time_derivative_matches_hyper_dual_second_order(
        e in expr(),
        p in prop::array::uniform3(-1.5f64..1.5),
        rate in -2.0f64..2.0,
        accel in -2.0f64..2.0,
    ) {
        // Variable 0 is q, variable 1 is its rate qd (with rate qdd); variable
        // 2 is constant. Seeding eps1 and eps2 both along (qd, qdd) gives the
        // first time derivative in eps1.
        let mut g = Graph::new();
        let vars = [g.input("q"), g.input("qd"), g.input("c")];
        let qdd = g.input("qdd");
        let f = build(&mut g, &e, &vars);
        let df = time_derivative(&mut g, f, &[(vars[0], vars[1]), (vars[1], qdd)]);
        let got = g.eval(&[df], &[p[0], rate, p[2], accel], &[])[0];
        let v = [
            HyperDual64::new(p[0], rate, 0.0, 0.0),
            HyperDual64::new(rate, accel, 0.0, 0.0),
            HyperDual64::from(p[2]),
        ];
        let want = eval(&e, &v).eps1;
        prop_assert!(close(got, want), "{got} vs {want}");
    }
}
