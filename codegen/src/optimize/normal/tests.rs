//! Table tests of the normal forms: an expression, and the operations per
//! evaluation its normal form needs, or the simpler expression whose normal
//! form it must match (the cancellations that take M_f from 462 to 164).

use super::Normalizer;
use crate::derive::Model;
use crate::graph::diff::{gradient, time_derivative};
use crate::graph::{Graph, Id};
use crate::optimize::{split_counts, Options};
use crate::pipeline;

/// The per-evaluation operations of the normal form of `id`.
fn normal_ops(g: &Graph, id: Id) -> u64 {
    let mut n = Normalizer::new(g);
    let p = n.poly(id);
    let nf = n.build(&p);
    split_counts(&n.dst, &[nf]).0.total()
}

type Row = (&'static str, fn(&mut Graph) -> Id, u64);

const ROWS: &[Row] = &[
    (
        "sin^2 + cos^2 = 1",
        |g| {
            let (x, y) = (g.input("x"), g.input("y"));
            let (s, c) = (g.sin(x), g.cos(x));
            let (s2, c2) = (g.powi(s, 2), g.powi(c, 2));
            let one = g.add(s2, c2);
            g.mul(one, y)
        },
        0,
    ),
    (
        "like terms cancel: x y + y x - 2 x y",
        |g| {
            let (x, y) = (g.input("x"), g.input("y"));
            let (a, b) = (g.mul(x, y), g.mul(y, x));
            let two = g.constant(2.0);
            let c = g.mul(two, a);
            let s = g.add(a, b);
            g.sub(s, c)
        },
        0,
    ),
    (
        "a shared coefficient is factored: k a + k b",
        |g| {
            let (a, b, k) = (g.input("a"), g.input("b"), g.param("k"));
            let (ka, kb) = (g.mul(k, a), g.mul(k, b));
            g.add(ka, kb)
        },
        2,
    ),
    (
        "Horner on the most frequent atom: x^2 y + x y",
        |g| {
            let (x, y) = (g.input("x"), g.input("y"));
            let x2 = g.powi(x, 2);
            let a = g.mul(x2, y);
            let b = g.mul(x, y);
            g.add(a, b)
        },
        3,
    ),
    (
        "sin^3 is reduced to sin (1 - cos^2)",
        |g| {
            let x = g.input("x");
            let s = g.sin(x);
            let c = g.cos(x);
            let s3 = g.powi(s, 3);
            let sc2 = {
                let c2 = g.powi(c, 2);
                g.mul(s, c2)
            };
            g.add(s3, sc2) // = sin x
        },
        1,
    ),
];

#[test]
fn each_row_has_the_expected_normal_form() {
    for (name, build, want) in ROWS {
        let mut g = Graph::new();
        let root = build(&mut g);
        assert_eq!(normal_ops(&g, root), *want, "{name}");
    }
}

/// `-(d . w)` in arm coordinates (`X` radial, `z`), with
/// `d = (X - r - l1 cos th, z + l1 sin th)` and `w = (-sin th, -cos th)`.
fn d_dot_w(g: &mut Graph, expanded: bool) -> Id {
    let (x, z, th) = (g.input("X"), g.input("z"), g.input("th"));
    let (r, l1) = (g.param("r"), g.param("l1"));
    let (s, c) = (g.sin(th), g.cos(th));
    if expanded {
        let l1c = g.mul(l1, c);
        let rho = g.add(r, l1c);
        let dx = g.sub(x, rho);
        let l1s = g.mul(l1, s);
        let dz = g.add(z, l1s);
        let a = g.mul(dx, s);
        let b = g.mul(dz, c);
        g.add(a, b)
    } else {
        // The same with the l1 sin cos terms cancelled by hand: s (X - r) + c z.
        let xr = g.sub(x, r);
        let a = g.mul(s, xr);
        let b = g.mul(c, z);
        g.add(a, b)
    }
}

#[test]
fn d_dot_w_loses_its_l1_sin_cos_terms() {
    let mut g = Graph::new();
    let expanded = d_dot_w(&mut g, true);
    let mut h = Graph::new();
    let simple = d_dot_w(&mut h, false);
    assert!(split_counts(&g, &[expanded]).0.total() > split_counts(&h, &[simple]).0.total());
    assert_eq!(normal_ops(&g, expanded), normal_ops(&h, simple));
}

#[test]
fn the_thd_w_prime_xd_terms_of_euler_lagrange_cancel() {
    // L = k thd (w . xd), w = (-sin th, -cos th): E_th = d/dt dL/dthd - dL/dth
    // has thd (w' . xd) in both terms; what is left is k (w . xdd).
    let mut g = Graph::new();
    let (th, thd, thdd) = (g.input("th"), g.input("thd"), g.input("thdd"));
    let (xd, zd, xdd, zdd) = (g.input("xd"), g.input("zd"), g.input("xdd"), g.input("zdd"));
    let k = g.param("k");
    let (s, c) = (g.sin(th), g.cos(th));
    let (a, b) = (g.mul(s, xd), g.mul(c, zd));
    let wxd = g.add(a, b);
    let wxd = g.neg(wxd);
    let kthd = g.mul(k, thd);
    let l = g.mul(kthd, wxd);
    let grad = gradient(&mut g, l, &[th, thd]);
    let tangents = [(th, thd), (thd, thdd), (xd, xdd), (zd, zdd)];
    let ddt = time_derivative(&mut g, grad[1], &tangents);
    let e_th = g.sub(ddt, grad[0]);
    let mut h = Graph::new();
    let (th2, xdd2, zdd2, k2) = (h.input("th"), h.input("xdd"), h.input("zdd"), h.param("k"));
    let (s2, c2) = (h.sin(th2), h.cos(th2));
    let (a2, b2) = (h.mul(s2, xdd2), h.mul(c2, zdd2));
    let w_xdd = h.add(a2, b2);
    let w_xdd = h.neg(w_xdd);
    let want = h.mul(k2, w_xdd);
    assert!(split_counts(&g, &[e_th]).0.total() > normal_ops(&h, want) + 4);
    assert_eq!(normal_ops(&g, e_th), normal_ops(&h, want));
}

#[test]
fn normal_forms_take_m_f_from_477_to_179_operations() {
    // Both counts include the joint friction, 15 operations of each (3 signs,
    // 6 products, 6 sums) that no rewrite can remove: 462 and 164 without.
    let d = pipeline::derive(Model::Full).unwrap();
    assert_eq!(d.counts("tau_mixed").unwrap().1.per_eval.total(), 477);
    let with = d.optimize(&Options::default()).unwrap();
    assert_eq!(with.counts("tau_mixed").unwrap().0.per_eval.total(), 179);
    let without = d.optimize(&Options { normal_forms: false, ..Options::default() }).unwrap();
    let n = without.counts("tau_mixed").unwrap().0.per_eval.total();
    assert!(n > 250, "without normal forms the e-graph alone reaches {n}");
}
