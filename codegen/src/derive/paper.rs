//! M_fp (docs/model.md section 5): M_f with the passive kinetic term of the
//! paper's Eq. (9), written with the passive angles of each arm:
//!
//! ```text
//! psi_i  = asin(u_t)           out-of-plane angle
//! beta_i = atan2(-u_z, u_r)    in-plane angle
//! T_passive,i = 1/2 m2 |pdot_i|^2 + 1/2 I2p (betadot_i^2 + psidot_i^2),  I2p = m2 l2^2 / 3
//! ```
//!
//! The potential energy equals V_f.
//!
//! # The rotational term on the constraint manifold
//!
//! The torques depend on the Lagrangian only through its values on the
//! tangent bundle of the constraint manifold (docs/model.md section 6): positions
//! with `|d_i| = l2` (`d_i = x - j'_i`, so `|u_i| = 1`) and velocities with
//! `d_i . ddot_i = 0`. There the angles' rates have a rational form, which is
//! what the optimiser cannot reach from `asin` and `atan2` (their derivatives
//! bring `sqrt(1 - u_t^2)` and `u_r^2 + u_z^2`, which equal `cos psi` and
//! `cos^2 psi` only on the manifold). With `Y = d . e_t` (the elbow has no
//! tangential part, so `Y = x . e_t`) and `D = l2^2 - Y^2 = l2^2 cos^2 psi`:
//!
//! ```text
//! psidot^2  = Ydot^2 / D                                   (u_t = Y / l2)
//! |udot|^2  = psidot^2 + cos^2 psi betadot^2              (|u| = 1)
//! psidot^2 + betadot^2 = |ddot|^2 / D - (Y Ydot / D)^2    (both, with u . udot = 0)
//! ```
//!
//! so that each arm's term is a quadratic form in the rates with the single
//! reciprocal `1/D` as its only non-polynomial factor. [`rotation_on_manifold`]
//! is that form and `rotation_paper` (test-only) the paper's; a test holds the two equal
//! on the manifold and different off it, and the generated torques are
//! checked against a numeric differentiation of the paper's form (the tests'
//! oracle) and against the reference vectors.

use super::arms::{elbow, tangential};
use super::full::{passive_link, platform_and_active_links};
use super::Symbols;
use crate::graph::dsl::{Expr, Vec3};
use delta_runtime::params::Param as P;

/// `(T_fp, V_fp)`, and the Lagrangian `T_fp - V_fp` as four parts whose
/// Euler-Lagrange terms are derived and simplified one by one: the
/// polynomial part (everything but the passive links' rotation), then each
/// arm's rotational term, which carries its own reciprocal `1/D_i`
/// (expanded together, the three would mix their arms' polynomials in the
/// base frame).
pub fn energies_and_parts<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>, Vec<Expr<'c>>) {
    let (t, v, rotation) = pieces(s);
    let [r1, r2, r3] = rotation;
    (t + r1 + r2 + r3, v, std::iter::once(t - v).chain(rotation).collect())
}

/// The kinetic energy but the passive links' rotation, the potential energy,
/// and each arm's rotational kinetic energy.
fn pieces<'c>(s: &Symbols<'c>) -> (Expr<'c>, Expr<'c>, [Expr<'c>; 3]) {
    let (m2, l2) = (s.p(P::M2), s.p(P::L2));
    let i2p = m2 * l2 * l2 / 3.0;
    let (mut t, v) = platform_and_active_links(s);
    for i in 0..3 {
        let (p, _) = passive_link(s, i);
        t = t + 0.5 * m2 * s.velocity(p).norm2();
    }
    (t, v, [0, 1, 2].map(|i| 0.5 * i2p * rotation_on_manifold(s, i)))
}

/// `psidot_i^2 + betadot_i^2` in its rational form on the manifold:
/// `|ddot|^2 / D - (Y Ydot / D)^2`.
pub fn rotation_on_manifold<'c>(s: &Symbols<'c>, i: usize) -> Expr<'c> {
    let d = s.x - elbow(s, i);
    let (y, den) = out_of_plane(s, i, d);
    let inv = 1.0 / den;
    let w = y * s.rate(y) * inv;
    s.velocity(d).norm2() * inv - w * w
}

/// `(Y_i, D_i)` for arm `i` with the rod `d`: its tangential part `Y = d .
/// e_t` and `D = l2^2 - Y^2 = l2^2 cos^2 psi_i`, the denominator of the
/// rotational term. `D_i = 0` (the passive link perpendicular to its arm's
/// plane, `psi_i` at 90 degrees and `beta_i` undefined) is a singularity of
/// this model's coordinates: the entry points check `D_i` and report the
/// pose singular.
pub fn out_of_plane<'c>(s: &Symbols<'c>, i: usize, d: Vec3<'c>) -> (Expr<'c>, Expr<'c>) {
    let l2 = s.p(P::L2);
    let y = d.dot(tangential(s, i));
    (y, l2 * l2 - y * y)
}

/// `psidot_i^2 + betadot_i^2` as the paper writes it, from the angles (the
/// test holds [`rotation_on_manifold`] to it).
#[cfg(test)]
pub fn rotation_paper<'c>(s: &Symbols<'c>, i: usize) -> Expr<'c> {
    let (_, u) = passive_link(s, i);
    let (u_r, u_t, u_z) = (u.dot(super::arms::radial(s, i)), u.dot(tangential(s, i)), u.z);
    let psid = s.rate(u_t.asin());
    let betad = s.rate((-u_z).atan2(u_r));
    psid * psid + betad * betad
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::derive::PARAMS;
    use crate::graph::dsl::{Ctx, Vec3};
    use crate::graph::Id;
    use crate::pipeline::validation::{robots, state, Rng};
    use crate::signature::{self as sig, Group};

    /// `(on the manifold, the paper's)` for each arm, at `s`, for robot `p`.
    fn both(p: &[f64], s: &[[f64; 3]; 6]) -> Vec<(f64, f64)> {
        let ctx = Ctx::new();
        let v3 = |g: Group| {
            let [a, b, c] = g.slots.map(|n| ctx.input(n));
            Vec3::new(a, b, c)
        };
        let (x, xd) = (v3(sig::X), v3(sig::XD));
        let (th, thd) = (sig::TH.slots.map(|n| ctx.input(n)), sig::THD.slots.map(|n| ctx.input(n)));
        for n in PARAMS {
            ctx.param(n);
        }
        let q = x.to_array().into_iter().chain(th);
        let tangents = q.zip(xd.to_array().into_iter().chain(thd)).map(|(a, b)| (a.id(), b.id())).collect();
        let sym = Symbols { ctx: &ctx, x, xd, th, thd, tangents };
        let ids: Vec<Id> =
            (0..3).flat_map(|i| [rotation_on_manifold(&sym, i).id(), rotation_paper(&sym, i).id()]).collect();
        let g = ctx.into_graph();
        let inputs: Vec<f64> = [s[0], s[1], s[3], s[4]].concat();
        let v = g.eval(&ids, &inputs, p);
        v.chunks(2).map(|c| (c[0], c[1])).collect()
    }

    #[test]
    fn the_rational_rotation_equals_the_papers_on_the_manifold_and_not_off_it() {
        let mut rng = Rng(7);
        let mut checked = 0;
        for p in robots() {
            for _ in 0..200 {
                let Some(s) = state(&p, &mut rng, 0.05) else { continue };
                for (a, b) in both(&p, &s) {
                    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} against {b}");
                }
                // 1 mm off the manifold the identities no longer hold.
                let mut off = s;
                off[0][1] += 1e-3;
                let differ = both(&p, &off).iter().any(|(a, b)| (a - b).abs() > 1e-6 * b.abs().max(1.0));
                assert!(differ, "the two forms agree off the manifold: the test could not fail");
                checked += 1;
            }
        }
        assert!(checked > 300, "{checked} states");
    }
}
