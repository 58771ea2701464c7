//! A model's Lagrangian derived once, and each entry point's graph from
//! it, one function per step of docs/model.md:
//!
//! 1. [`leaves`]: the state as graph leaves, in a fixed order;
//! 2. [`Lagrangian::derive`]: the Euler-Lagrange terms `E` and the
//!    constraint Jacobian `Phi` of the Lagrangian's parts, in the mixed
//!    coordinates, once per model; then, per entry point
//!    ([`Lagrangian::entry`]), [`constraint_rates`], their time derivatives;
//! 3. the form: [`mixed_form`] keeps the state, [`cartesian_form`] and
//!    [`joint_form`] substitute the half they are not given (inverse or
//!    forward kinematics and the rate maps), each identity checked;
//! 4. [`joint_torques`]: the constrained torques with joint friction;
//! 5. [`kind_outputs`]: what the entry point computes from them (nothing
//!    more, the mass matrix, forward dynamics, the energies, the regressor);
//! 6. [`check_given`]: no output reads an input the entry point is not given.

use super::mechanics::{
    cofactors, equations, factorize, factorize_known, phi_x, torques, torques_scaled, Coordinates, Equations,
    Factorized, Known,
};
use super::{arms, full, kinematics, paper, simplified, Model, ModelGraph, Symbols, PARAMS};
use crate::graph::diff::time_derivative;
use crate::graph::dsl::{Ctx, Expr, Vec3};
use crate::graph::{Graph, Id};
use crate::signature::{self as sig, Form, Group, Kind, OutputId, Scale, Signature};
use delta_runtime::params::Param as P;
use std::collections::HashMap;

/// A transformation of the derived equations before a form's kinematics
/// are substituted into them: the graph and the `E` and `Phi` nodes in, a
/// graph holding the old one's nodes (same ids) and the new nodes out.
pub(crate) type Rewrite<'a> = &'a dyn Fn(&Graph, &[Id]) -> (Graph, Vec<Id>);

/// The values a form defines, by the names outputs and guards use.
type Named = Vec<(OutputId, Id)>;

/// The state of an entry point as graph leaves.
struct Leaves<'c> {
    /// What the Lagrangians are written with.
    sym: Symbols<'c>,
    /// The mixed coordinates `q = (x, th)` and their rates.
    coords: Coordinates,
    /// Platform acceleration.
    xdd: Vec3<'c>,
    /// Joint accelerations.
    thdd: [Expr<'c>; 3],
    /// The external force on the platform, when the entry point takes one.
    h_ext: Option<[Id; 3]>,
}

/// The equations in a form's variables.
struct FormEquations {
    /// `E` and `Phi` with the form's kinematics substituted.
    eq: Equations,
    /// `Phi_x`, factorised for its solves.
    phi_x: Factorized,
    /// The joint form's pivots times `-1 / det Phi_x`, which its torques
    /// reuse ([`torques_scaled`]); `None` in the other forms.
    scaled: Option<[Id; 3]>,
}

/// The arm or joint number of index `i`: 1 to 3.
fn arm(i: usize) -> u8 {
    i as u8 + 1
}

/// A model's Lagrangian derived once, for every entry point: the
/// Euler-Lagrange terms `E` of its parts and the constraint Jacobian `Phi`,
/// in the mixed coordinates, and its kinetic and potential energies. Each
/// entry point's graph ([`Lagrangian::entry`]) goes on from a copy.
#[derive(Clone, Debug)]
pub(crate) struct Lagrangian {
    model: Model,
    /// The state's leaves and the derivation.
    graph: Graph,
    /// `E` of each part (M_fp: see derive::paper; the others are one part).
    parts: Vec<[Id; 6]>,
    /// `Phi`, one row per arm.
    phi: [[Id; 6]; 3],
    /// `T` and `V`.
    energies: [Id; 2],
}

impl Lagrangian {
    /// Derives `E` and `Phi` of the model's Lagrangian in the mixed
    /// coordinates (docs/model.md's constrained Euler-Lagrange equations).
    pub fn derive(model: Model) -> Lagrangian {
        let ctx = Ctx::new();
        let st = leaves(&ctx, None);
        let sym = &st.sym;
        // The Lagrangian in parts whose Euler-Lagrange terms are simplified
        // one by one (M_fp: see derive::paper); E is their sum.
        let (t, v, parts) = match model {
            Model::Simplified => whole(simplified::energies(sym)),
            Model::Full => whole(full::energies(sym)),
            Model::PaperForm => paper::energies_and_parts(sym),
        };
        let energies = [t.id(), v.id()];
        let parts: Vec<Id> = parts.into_iter().map(Expr::id).collect();
        let constraints = arms::constraints(sym).map(Expr::id);
        let derived: Vec<Equations> =
            parts.iter().map(|&l| ctx.with_graph(|g| equations(g, l, constraints, &st.coords))).collect();
        let parts = derived.iter().map(|d| d.e).collect();
        let phi = derived[0].phi;
        Lagrangian { model, graph: ctx.into_graph(), parts, phi, energies }
    }

    /// The same equations with `rewrite` applied to `E` and `Phi` (the
    /// optimiser's normal forms, best applied while the state is still
    /// atoms, before a form substitutes expressions for half of it).
    pub fn rewritten(&self, rewrite: Rewrite<'_>) -> Lagrangian {
        let flat: Vec<Id> = self.parts.iter().flatten().chain(self.phi.iter().flatten()).copied().collect();
        let (graph, new) = rewrite(&self.graph, &flat);
        let (e_new, phi_new) = new.split_at(6 * self.parts.len());
        Lagrangian {
            model: self.model,
            graph,
            parts: e_new.chunks(6).map(|c| std::array::from_fn(|k| c[k])).collect(),
            phi: std::array::from_fn(|i| std::array::from_fn(|k| phi_new[6 * i + k])),
            energies: self.energies,
        }
    }

    /// The graph of the entry point `signature`.
    ///
    /// The joint and Cartesian forms replace the half of the state they
    /// are not given by its kinematics (forward kinematics and the rate
    /// maps, or inverse kinematics and the rate maps), substituted into `E`
    /// and `Phi` before the constrained solve. The rate maps come from the
    /// time derivatives of the constraints (`Phi qd = 0`, `Phi qdd + Phidot
    /// qd = 0`), so they are derived, not written by hand.
    pub fn entry(&self, signature: &Signature) -> Result<ModelGraph, String> {
        let model = self.model;
        let ctx = Ctx::from_graph(self.graph.clone());
        let st = leaves(&ctx, Some(signature));
        let e: [Id; 6] = std::array::from_fn(|k| {
            let mut sum = ctx.expr(self.parts[0][k]);
            for p in &self.parts[1..] {
                sum = sum + ctx.expr(p[k]);
            }
            sum.id()
        });
        let eq = Equations { e, phi: self.phi };
        let fddot = constraint_rates(&ctx, &st, &eq);
        let mut named = scales(&st.sym);
        // The form's substitution of the other half of the state.
        let mut map: HashMap<Id, Id> = HashMap::new();
        let form = match signature.form {
            Form::Mixed => mixed_form(&ctx, &st.sym, eq, &mut named),
            Form::Cartesian => cartesian_form(&ctx, &st, signature, eq, &fddot, &mut map, &mut named)?,
            Form::Joint => joint_form(&ctx, &st, signature, eq, &fddot, &mut map, &mut named)?,
        };
        let signature = paper_singular_checks(model, signature, &ctx, &st.sym, &form.eq, &mut named);
        let tau = joint_torques(&ctx, &st, &form, &map, &signature)?;
        for (i, t) in tau.iter().enumerate() {
            named.push((OutputId::Tau(arm(i)), *t));
        }
        named.push((OutputId::DetPhiX, form.phi_x.det));
        kind_outputs(&ctx, &st, model, &signature, tau, self.energies, &map, &mut named)?;
        // The parts' terms, not their sum: expanded together, M_fp's arms
        // would mix their reciprocals' polynomials (a single part is its own sum).
        let mut hints: Vec<Id> = self.parts.iter().flatten().copied().collect();
        for row in &form.eq.phi {
            hints.extend(row);
        }
        let graph = ctx.into_graph();
        let mg = ModelGraph { signature, graph, named, hints };
        check_given(&mg, model)?;
        Ok(mg)
    }
}

/// The state's leaves: every state input, the entry point's other inputs
/// (none for the Lagrangian itself), and every parameter, created in a
/// fixed order, so that input and parameter slots are stable.
fn leaves<'c>(ctx: &'c Ctx, entry: Option<&Signature>) -> Leaves<'c> {
    for g in &sig::GROUPS[0..6] {
        for n in g.slots {
            ctx.input(n);
        }
    }
    for n in entry.into_iter().flat_map(Signature::inputs) {
        ctx.input(n);
    }
    for p in PARAMS {
        ctx.param(p);
    }
    let a3 = |group: Group| -> [Expr<'c>; 3] { group.slots.map(|n| ctx.input(n)) };
    let v3 = |group: Group| {
        let [a, b, c] = a3(group);
        Vec3::new(a, b, c)
    };
    let (x, xd, xdd) = (v3(sig::X), v3(sig::XD), v3(sig::XDD));
    let (th, thd, thdd) = (a3(sig::TH), a3(sig::THD), a3(sig::THDD));
    let id3 = |v: [Expr<'c>; 3]| v.map(Expr::id);
    let cat = |a: [Expr<'c>; 3], b: [Expr<'c>; 3]| {
        let (a, b) = (id3(a), id3(b));
        [a[0], a[1], a[2], b[0], b[1], b[2]]
    };
    let coords = Coordinates { q: cat(x.to_array(), th), qd: cat(xd.to_array(), thd), qdd: cat(xdd.to_array(), thdd) };
    let tangents = (0..6).map(|k| (coords.q[k], coords.qd[k])).collect();
    // Declared above with the entry point's inputs: no new leaf.
    let with_force = entry.is_some_and(|s| s.groups().any(|g| *g == sig::H_EXT));
    let h_ext = with_force.then(|| a3(sig::H_EXT).map(Expr::id));
    Leaves { sym: Symbols { ctx, x, xd, th, thd, tangents }, coords, xdd, thdd, h_ext }
}

/// The constraints' second time derivatives `Fddot_i`, for the rate maps
/// (through the first, `Fdot_i = Phi_x,i . xd + Phi_th,ii thd_i`).
fn constraint_rates(ctx: &Ctx, st: &Leaves<'_>, eq: &Equations) -> [Id; 3] {
    let (xd, thd) = (st.sym.xd, st.sym.thd);
    let fdot: [Id; 3] = std::array::from_fn(|i| {
        let row = rod(ctx, &eq.phi[i]);
        (row.dot(xd) + ctx.expr(eq.phi[i][3 + i]) * thd[i]).id()
    });
    ctx.with_graph(|g| fdot.map(|f| time_derivative(g, f, &st.coords.tangents())))
}

/// The powers of the lengths that the guards scale their thresholds by.
fn scales(sym: &Symbols<'_>) -> Named {
    let l2 = sym.p(P::L2);
    let l1 = sym.p(P::L1);
    vec![
        (OutputId::Scale(Scale::L2Sq), (l2 * l2).id()),
        (OutputId::Scale(Scale::L2Cubed), (l2 * l2 * l2).id()),
        (OutputId::Scale(Scale::L2Pow4), (l2 * l2 * l2 * l2).id()),
        (OutputId::Scale(Scale::L1L2), (l1 * l2).id()),
        (OutputId::Scale(Scale::Reach8), (l1 + sym.p(P::Rf) - sym.p(P::Re)).powi(8).id()),
    ]
}

/// The mixed form: the state as given, and the check residuals
/// `F_i = |x - j'_i|^2 - l2^2` (docs/model.md's scale), through the
/// Jacobian so that they share its entries: with the constraints halved,
/// `dF_i/dx = x - j'_i` identically.
fn mixed_form(ctx: &Ctx, sym: &Symbols<'_>, eq: Equations, named: &mut Named) -> FormEquations {
    let l2 = sym.p(P::L2);
    for i in 0..3 {
        let d = rod(ctx, &eq.phi[i]);
        named.push((OutputId::Residual(arm(i)), (d.norm2() - l2 * l2).id()));
    }
    let f = ctx.with_graph(|g| factorize(g, phi_x(&eq)));
    FormEquations { eq, phi_x: f, scaled: None }
}

/// The Cartesian form: inverse kinematics for the angles' sines and
/// cosines, and the rate maps written with its terms, each held to the maps
/// derived from the constraints.
fn cartesian_form(
    ctx: &Ctx,
    st: &Leaves<'_>,
    signature: &Signature,
    eq: Equations,
    fddot: &[Id; 3],
    map: &mut HashMap<Id, Id>,
    named: &mut Named,
) -> Result<FormEquations, String> {
    let (sym, x, xd, xdd) = (&st.sym, st.sym.x, st.sym.xd, st.xdd);
    let (th, thd, thdd) = (st.sym.th, st.sym.thd, st.thdd);
    let arms = kinematics::inverse(sym, x);
    for (i, a) in arms.iter().enumerate() {
        map.insert(th[i].sin().id(), a.s.id());
        map.insert(th[i].cos().id(), a.c.id());
        named.push((OutputId::Disc(arm(i)), a.disc.id()));
        named.push((OutputId::State(sig::TH.slots[i]), a.s.atan2(a.c).id()));
    }
    let phi = subst_rows(ctx, &eq.phi, map);
    // Phi_th is diagonal: thd_i = -(Phi_x,i . xd) / Phi_th,ii, and
    // thdd_i from Fddot_i with thdd_i = 0, likewise. Written with
    // the terms of inverse kinematics (kinematics::rates), and held
    // here to the maps derived from the constraints.
    let rods = [0, 1, 2].map(|i| rod(ctx, &phi[i]));
    let rates = kinematics::rates(sym, &arms, &rods, xd, xdd);
    let pivot: [Expr<'_>; 3] = std::array::from_fn(|i| ctx.expr(phi[i][3 + i]));
    let rate: [Expr<'_>; 3] = std::array::from_fn(|i| -(rods[i].dot(xd)) / pivot[i]);
    let mut with_rates = map.clone();
    for i in 0..3 {
        with_rates.insert(thd[i].id(), rate[i].id());
        with_rates.insert(thdd[i].id(), ctx.constant(0.0).id());
    }
    let rest = ctx.with_graph(|g| g.substitute(fddot, &with_rates));
    let derived = flatten((0..3).map(|i| [pivot[i].id(), rate[i].id(), (-ctx.expr(rest[i]) / pivot[i]).id()]));
    let written = flatten(rates.iter().map(|r| [r.pivot.id(), r.thd.id(), r.thdd.id()]));
    ctx.with_graph(|g| same_values_at(g, &derived, &written, &cartesian_states())).map_err(|k| {
        let map = ["pivot", "thd", "thdd"][k % 3];
        format!("{}: the rate map {map} of arm {} is not the derived one", signature.name, k / 3 + 1)
    })?;
    let mut phi = phi;
    for (i, r) in rates.iter().enumerate() {
        // The multiplier's torque `Phi_th,ii lambda_i` takes the
        // short pivot too.
        phi[i][3 + i] = r.pivot.id();
        map.insert(thd[i].id(), r.thd.id());
        map.insert(thdd[i].id(), r.thdd.id());
        named.push((OutputId::Pivot(arm(i)), r.pivot.id()));
        named.push((OutputId::State(sig::THD.slots[i]), r.thd.id()));
        named.push((OutputId::State(sig::THDD.slots[i]), r.thdd.id()));
    }
    let e = ctx.with_graph(|g| g.substitute(&eq.e, map));
    let eq = Equations { e: std::array::from_fn(|k| e[k]), phi };
    let f = ctx.with_graph(|g| factorize(g, phi_x(&eq)));
    Ok(FormEquations { eq, phi_x: f, scaled: None })
}

/// The joint form: forward kinematics for the platform, its rods, pivots
/// and cofactors in place of the derived ones (each identity checked), and
/// the platform's rates from the constraints' rate maps.
fn joint_form(
    ctx: &Ctx,
    st: &Leaves<'_>,
    signature: &Signature,
    eq: Equations,
    fddot: &[Id; 3],
    map: &mut HashMap<Id, Id>,
    named: &mut Named,
) -> Result<FormEquations, String> {
    let (sym, x, xd, xdd) = (&st.sym, st.sym.x, st.sym.xd, st.xdd);
    let (thd, thdd) = (st.sym.thd, st.thdd);
    let l1 = sym.p(P::L1);
    let fk = kinematics::forward(sym);
    let pos = fk.x;
    named.push((OutputId::GramZ, fk.denominator.id()));
    named.push((OutputId::FkDisc, fk.disc.id()));
    for (k, c) in pos.to_array().iter().enumerate() {
        map.insert(x.to_array()[k].id(), c.id());
    }
    let mut phi = subst_rows(ctx, &eq.phi, map);
    // With the constraints halved, dF_i/dx = x - j'_i (arms.rs):
    // forward kinematics has those vectors at hand, where the derived
    // row would recompute x and subtract the elbow again. The
    // identity is checked on the derived rows, not assumed.
    let rods = [0, 1, 2].map(|i| sym.x - arms::elbow(sym, i));
    let derived = flatten(eq.phi.iter().map(|row| &row[..3]));
    let rod = flatten(rods.iter().map(|d| d.to_array().map(Expr::id)));
    ctx.with_graph(|g| same_values(g, &derived, &rod))
        .map_err(|k| format!("{}: the Jacobian row entry {k} is not x - j'_i", signature.name))?;
    for (row, d) in phi.iter_mut().zip(&fk.d) {
        for (entry, v) in row.iter_mut().zip(d.to_array()) {
            *entry = v.id();
        }
    }
    // The pivots, with the rods' radial parts that the
    // acceleration terms share, and held to the derived ones.
    let unit = kinematics::joint_pivots_per_l1(sym, &fk.d);
    let pivots = unit.map(|u| l1 * u);
    let derived: Vec<Id> = (0..3).map(|i| phi[i][3 + i]).collect();
    ctx.with_graph(|g| same_values_at(g, &derived, &pivots.map(Expr::id), &joint_states()))
        .map_err(|k| format!("{}: the pivot of arm {} is not the derived one", signature.name, k + 1))?;
    for (i, p) in pivots.iter().enumerate() {
        phi[i][3 + i] = p.id();
    }
    let pe = Equations { e: eq.e, phi };
    // Forward kinematics has the cofactors, the determinant of the
    // rods and its reciprocals in a shorter form (derive::kinematics);
    // the cofactors are held here to the expansion of the rods, the
    // determinant in the tests.
    let cof = fk.cofactors.map(|c| c.to_array().map(Expr::id));
    let expanded = ctx.with_graph(|g| cofactors(g, phi_x(&pe)));
    ctx.with_graph(|g| same_values_at(g, &flatten(expanded), &flatten(cof), &joint_states())).map_err(|k| {
        format!("{}: the cofactor C{}{} is not the expansion of the rods", signature.name, k / 3 + 1, k % 3 + 1)
    })?;
    let known = Known { cof, det: fk.det.id(), minus_inv: fk.minus_inv_det.id() };
    let f = factorize_known(known);
    // The pivots times -1 / det serve twice: Phi_x xd = -Phi_th thd
    // is xd = C^T (scaled thd), and the multipliers' torques are
    // scaled_i (C E_x)_i (mechanics::torques_scaled). With l1 in the
    // one scale, the pivots need no product of their own.
    let l1_minus_inv = l1 * fk.minus_inv_det;
    let scaled = unit.map(|u| u * l1_minus_inv);
    let rhs: [Id; 3] = std::array::from_fn(|i| (scaled[i] * thd[i]).id());
    let vel = ctx.with_graph(|g| f.adjugate_times(g, rhs));
    // Phi_x xdd = -(Fddot with xdd = 0), with the same factorisation.
    let mut with_vel = map.clone();
    for ((v, a), value) in xd.to_array().iter().zip(xdd.to_array()).zip(vel) {
        with_vel.insert(v.id(), value);
        with_vel.insert(a.id(), ctx.constant(0.0).id());
    }
    let rest = ctx.with_graph(|g| g.substitute(fddot, &with_vel));
    let vel_v = Vec3::new(ctx.expr(vel[0]), ctx.expr(vel[1]), ctx.expr(vel[2]));
    let written = kinematics::joint_accelerations(sym, &fk.d, &unit, vel_v, thdd).map(Expr::id);
    ctx.with_graph(|g| same_values_at(g, &rest, &written, &joint_states()))
        .map_err(|k| format!("{}: the acceleration term of arm {} is not the derived one", signature.name, k + 1))?;
    let acc = ctx.with_graph(|g| f.solve_negated(g, written));
    for k in 0..3 {
        map.insert(xd.to_array()[k].id(), vel[k]);
        map.insert(xdd.to_array()[k].id(), acc[k]);
        named.push((OutputId::State(sig::X.slots[k]), pos.to_array()[k].id()));
        named.push((OutputId::State(sig::XD.slots[k]), vel[k]));
        named.push((OutputId::State(sig::XDD.slots[k]), acc[k]));
    }
    let e = ctx.with_graph(|g| g.substitute(&eq.e, map));
    Ok(FormEquations {
        eq: Equations { e: std::array::from_fn(|k| e[k]), phi },
        phi_x: f,
        scaled: Some(scaled.map(Expr::id)),
    })
}

/// M_fp's kinetic term divides by each arm's `D_i` (derive::paper): where
/// one vanishes the pose is singular for this model, checked on the rods of
/// the form. The other models' signature is the one given.
fn paper_singular_checks(
    model: Model,
    signature: &Signature,
    ctx: &Ctx,
    sym: &Symbols<'_>,
    eq: &Equations,
    named: &mut Named,
) -> Signature {
    match model {
        Model::PaperForm => {
            let ids: Vec<OutputId> = (0..3).map(|i| OutputId::Passive(arm(i))).collect();
            for (i, &id) in ids.iter().enumerate() {
                let d = rod(ctx, &eq.phi[i]);
                named.push((id, paper::out_of_plane(sym, i, d).1.id()));
            }
            signature.with_singular_checks(&ids, Scale::L2Sq)
        }
        Model::Simplified | Model::Full => signature.clone(),
    }
}

/// The constrained torques of the form's equations (docs/model.md's
/// multiplier solve), with joint friction at the joint rates of the form
/// (derived from `xd` in the Cartesian form): `tau_i += fv_i thd_i + fc_i
/// sign(thd_i)`.
fn joint_torques(
    ctx: &Ctx,
    st: &Leaves<'_>,
    form: &FormEquations,
    map: &HashMap<Id, Id>,
    signature: &Signature,
) -> Result<[Id; 3], String> {
    let rigid = match form.scaled {
        Some(s) => ctx
            .with_graph(|g| torques_scaled(g, &form.eq, &form.phi_x, st.h_ext, s))
            .map_err(|e| format!("{}: {e}", signature.name))?,
        None => ctx.with_graph(|g| torques(g, &form.eq, &form.phi_x, st.h_ext)),
    };
    let (sym, thd) = (&st.sym, st.sym.thd);
    Ok(std::array::from_fn(|i| {
        let rate = ctx.expr(map.get(&thd[i].id()).copied().unwrap_or(thd[i].id()));
        let friction = sym.p(P::FV[i]) * rate + sym.p(P::FC[i]) * rate.sign();
        (ctx.expr(rigid[i]) + friction).id()
    }))
}

/// What the entry point's kind adds to the torques: the joint-space mass
/// matrix, forward dynamics, the energies (in the form's variables) or the
/// regressor.
#[allow(clippy::too_many_arguments)] // the steps' shared state, passed as it is
fn kind_outputs(
    ctx: &Ctx,
    st: &Leaves<'_>,
    model: Model,
    signature: &Signature,
    tau: [Id; 3],
    energies: [Id; 2],
    map: &HashMap<Id, Id>,
    named: &mut Named,
) -> Result<(), String> {
    match signature.kind {
        Kind::Inverse => {}
        Kind::Forward | Kind::Mass => {
            let m = ctx.with_graph(|g| joint_mass(g, tau, st.thdd.map(Expr::id)));
            if signature.kind == Kind::Mass {
                for (k, v) in m.iter().flatten().enumerate() {
                    named.push((OutputId::Mass(arm(k / 3), arm(k % 3)), *v));
                }
            } else {
                forward(ctx, &st.sym, tau, m, st.thdd, named);
            }
        }
        Kind::Energy => {
            let e = ctx.with_graph(|g| g.substitute(&energies, map));
            named.push((OutputId::Kinetic, e[0]));
            named.push((OutputId::Potential, e[1]));
        }
        Kind::Regressor => {
            let ids = P::ALL.map(|p| ctx.param(p.name()).id());
            let y = ctx
                .with_graph(|g| regressor(g, tau, |p| ids[p.index()]))
                .map_err(|e| format!("{}: {model}: {e}", signature.name))?;
            for (i, row) in y.iter().enumerate() {
                for (k, v) in row.iter().enumerate() {
                    named.push((OutputId::Regressor(arm(i), arm(k)), *v));
                }
            }
        }
    }
    Ok(())
}

/// What the entry point is not given must be gone from every output.
fn check_given(mg: &ModelGraph, model: Model) -> Result<(), String> {
    let given: Vec<&str> = mg.signature.inputs().collect();
    let roots: Vec<Id> = mg.outputs()?.into_iter().map(|n| n.1).collect();
    let read = mg.graph.inputs_read(&roots);
    for (n, read) in mg.graph.inputs().iter().zip(read) {
        if read && !given.contains(&n.as_str()) {
            return Err(format!(
                "{}: {model} still depends on {n}, which the entry point is not given",
                mg.signature.name
            ));
        }
    }
    Ok(())
}

/// The joint-space mass matrix of the torques `tau`, which are affine in the
/// joint accelerations `thdd`: `A[i][j] = d tau_i / d thdd_j`. The upper
/// triangle is derived and mirrored (`A` is `G^T M G` with `G` the map from
/// joint rates to `qd`, so symmetric; the tests hold the mirrored entries to
/// differences of the torques).
fn joint_mass(g: &mut Graph, tau: [Id; 3], thdd: [Id; 3]) -> [[Id; 3]; 3] {
    let rows: Vec<Vec<Id>> = tau.iter().map(|&t| crate::graph::diff::gradient(g, t, &thdd)).collect();
    std::array::from_fn(|i| std::array::from_fn(|j| rows[i.min(j)][i.max(j)]))
}

/// Forward dynamics on top of the joint form's torques: `b` is `tau` at
/// `thdd = 0`, `acc = A^-1 (tau_in - b)` by `L D L^T` with pivots `pd1..3`;
/// the platform acceleration outputs are re-expressed with `acc` for `thdd`.
fn forward(ctx: &Ctx, sym: &Symbols<'_>, tau: [Id; 3], m: [[Id; 3]; 3], thdd: [Expr<'_>; 3], named: &mut Named) {
    let zero = ctx.constant(0.0).id();
    let at_rest: HashMap<Id, Id> = thdd.iter().map(|a| (a.id(), zero)).collect();
    let b = ctx.with_graph(|g| g.substitute(&tau, &at_rest));
    let rhs: [Id; 3] = std::array::from_fn(|i| (ctx.input(sig::TAU.slots[i]) - ctx.expr(b[i])).id());
    let (pivots, acc) = ctx.with_graph(|g| super::mechanics::solve_symmetric(g, m, rhs));
    let solved: HashMap<Id, Id> = thdd.iter().zip(acc).map(|(a, v)| (a.id(), v)).collect();
    let accelerations = sig::XDD.slots.map(OutputId::State);
    for entry in named.iter_mut().filter(|(n, _)| accelerations.contains(n)) {
        entry.1 = ctx.with_graph(|g| g.substitute(&[entry.1], &solved))[0];
    }
    for i in 0..3 {
        named.push((OutputId::Pd(arm(i)), pivots[i]));
        named.push((OutputId::Acc(arm(i)), acc[i]));
    }
    // A parameter-only inertia: what the pivots are measured against.
    let (l1, kr) = (sym.p(P::L1), sym.p(P::Kr));
    let masses = sym.p(P::M0) + sym.p(P::Mp) + sym.p(P::M1) + sym.p(P::M2);
    let inertia = masses * l1 * l1 + sym.p(P::I1) + sym.p(P::I2) + sym.p(P::I3) * kr * kr;
    named.push((OutputId::Scale(Scale::Inertia), inertia.id()));
}

/// The regressor of the torques `tau` in the standard parameters
/// ([`delta_runtime::regressor::STANDARD`]): column `k` of standard
/// parameter `factor * lever^n` is `(1/n!) d^(1+n) tau / d factor d lever^n`
/// with every lever (`a1`, `a2`, `kr`) then set to zero, which is its
/// coefficient if the torques are linear in the standard parameters. No
/// column may depend on a factor (a torque quadratic in a mass would); that
/// `Y phi` equals the torques is checked numerically by the tests, on
/// consistent states of several robots (the graph's own sample points are
/// not states, and M_fp's arc sine is undefined at most of them).
fn regressor(g: &mut Graph, tau: [Id; 3], param: impl Fn(P) -> Id) -> Result<[[Id; 17]; 3], String> {
    use delta_runtime::regressor::{COLUMNS, LEVERS, STANDARD};
    let zero = g.constant(0.0);
    let levers: HashMap<Id, Id> = LEVERS.iter().map(|&l| (param(l), zero)).collect();
    let factors: Vec<Id> = STANDARD.iter().map(|s| param(s.factor)).collect();
    let mut y = [[zero; COLUMNS]; 3];
    for (i, row) in y.iter_mut().enumerate() {
        let first = crate::graph::diff::gradient(g, tau[i], &factors);
        for (k, s) in STANDARD.iter().enumerate() {
            let mut d = first[k];
            if let Some((lever, power)) = s.lever {
                for n in 1..=power {
                    d = crate::graph::diff::gradient(g, d, &[param(lever)])[0];
                    let inv = g.constant(1.0 / f64::from(n));
                    d = g.mul(d, inv);
                }
            }
            row[k] = g.substitute(&[d], &levers)[0];
        }
    }
    let flat: Vec<Id> = y.iter().flatten().copied().collect();
    let inertial: Vec<Id> = factors.iter().copied().chain(levers.keys().copied()).collect();
    let depends = g.depends_on(&inertial);
    if let Some(k) = flat.iter().position(|c| depends[c.index()]) {
        return Err(format!(
            "the torques are not linear in the standard parameters: column {} ({}) depends on them",
            k % COLUMNS + 1,
            STANDARD[k % COLUMNS].name
        ));
    }
    Ok(y)
}

/// `(T, V)` with the Lagrangian as one part.
fn whole<'c>((t, v): (Expr<'c>, Expr<'c>)) -> (Expr<'c>, Expr<'c>, Vec<Expr<'c>>) {
    (t, v, vec![t - v])
}

/// Whether `a[k]` and `b[k]` agree at a few pseudo-random points of the
/// inputs and parameters (polynomials that agree there are the same
/// polynomial, to any practical certainty); `Err(k)` names the first that
/// does not.
fn same_values(g: &Graph, a: &[Id], b: &[Id]) -> Result<(), usize> {
    let mut next = crate::graph::sample_sequence(0x9e37_79b9_7f4a_7c15, 0.2);
    for _ in 0..3 {
        let inputs: Vec<f64> = g.inputs().iter().map(|_| next()).collect();
        let params: Vec<f64> = g.params().iter().map(|_| next()).collect();
        first_difference(g, a, b, &inputs, &params, 1e-12)?;
    }
    Ok(())
}

/// The Cartesian part `dF_i/dx` of a row of the constraint Jacobian: with
/// the constraints halved, the rod `d_i = x - j'_i` in the terms of the form.
fn rod<'c>(ctx: &'c Ctx, row: &[Id; 6]) -> Vec3<'c> {
    Vec3::new(ctx.expr(row[0]), ctx.expr(row[1]), ctx.expr(row[2]))
}

/// The entries of `rows`, row after row: the flat lists that
/// [`same_values`] and [`same_values_at`] compare.
fn flatten<R: AsRef<[Id]>>(rows: impl IntoIterator<Item = R>) -> Vec<Id> {
    rows.into_iter().flat_map(|r| r.as_ref().to_vec()).collect()
}

/// Whether `a[k]` and `b[k]` agree at `states` (inputs by name, the others
/// zero) of the D3-1200 and of a robot of other proportions, for identities
/// that hold where the kinematics are defined rather than at any point
/// (such as inverse kinematics' rate maps against the derived ones);
/// `Err(k)` names the first that does not, or is not finite.
fn same_values_at(g: &Graph, a: &[Id], b: &[Id], states: &[Vec<(&str, f64)>]) -> Result<(), usize> {
    let d3 = delta_runtime::Params::d3_1200();
    let mut other = d3;
    other.l1 *= 1.3;
    other.r_e *= 0.7;
    for params in [d3, other] {
        let fields = params.fields();
        let p: Vec<f64> = g.params().iter().map(|n| fields.iter().find(|f| f.0 == n).map_or(0.0, |f| f.1)).collect();
        for state in states {
            let v: Vec<f64> = g.inputs().iter().map(|n| state.iter().find(|i| i.0 == n).map_or(0.0, |i| i.1)).collect();
            first_difference(g, a, b, &v, &p, 1e-10)?;
        }
    }
    Ok(())
}

/// `Err(k)` for the first `k` where `a[k]` and `b[k]` differ at one point
/// by more than `tol` relative (or either is not finite).
fn first_difference(g: &Graph, a: &[Id], b: &[Id], inputs: &[f64], params: &[f64], tol: f64) -> Result<(), usize> {
    let (va, vb) = (g.eval(a, inputs, params), g.eval(b, inputs, params));
    match va.iter().zip(&vb).position(|(p, q)| !((p - q).abs() <= tol * (1.0 + p.abs()))) {
        Some(k) => Err(k),
        None => Ok(()),
    }
}

/// Reachable states in the Cartesian inputs, for [`same_values_at`].
fn cartesian_states() -> Vec<Vec<(&'static str, f64)>> {
    let states: [[f64; 9]; 3] = [
        [0.05, -0.1, -0.9, 0.3, -0.7, 0.4, 2.0, -1.5, 3.0],
        [-0.2, 0.15, -1.0, -1.1, 0.2, -0.5, -4.0, 0.5, 1.0],
        [0.25, 0.2, -0.75, 0.6, 0.9, 1.3, 0.7, 2.5, -2.0],
    ];
    let slots = || sig::X.slots.iter().chain(&sig::XD.slots).chain(&sig::XDD.slots).copied();
    states.iter().map(|s| slots().zip(s.iter().copied()).collect()).collect()
}

/// Joint states with a forward-kinematics solution, for [`same_values_at`].
fn joint_states() -> Vec<Vec<(&'static str, f64)>> {
    let states: [[f64; 9]; 3] = [
        [0.4, 0.4, 0.4, 1.5, -2.0, 0.7, 10.0, -4.0, 3.0],
        [0.1, 0.7, -0.2, -0.3, 0.8, 2.2, -6.0, 12.0, 0.5],
        [1.2, 0.3, 0.9, 2.5, 1.0, -1.7, 1.0, 2.0, -8.0],
    ];
    let slots = || sig::TH.slots.iter().chain(&sig::THD.slots).chain(&sig::THDD.slots).copied();
    states.iter().map(|s| slots().zip(s.iter().copied()).collect()).collect()
}

/// The rows of `phi` with `map` substituted.
fn subst_rows(ctx: &Ctx, phi: &[[Id; 6]; 3], map: &HashMap<Id, Id>) -> [[Id; 6]; 3] {
    let flat: Vec<Id> = phi.iter().flatten().copied().collect();
    let new = ctx.with_graph(|g| g.substitute(&flat, map));
    std::array::from_fn(|i| std::array::from_fn(|k| new[6 * i + k]))
}
