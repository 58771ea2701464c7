//! The three models of MODEL.md, each a Lagrangian written as physics in the
//! DSL (positions, velocities as time derivatives of positions, energies),
//! and the constrained inverse dynamics derived from it.
//!
//! Parameters stay graph parameters (not folded constants), so one graph
//! serves every robot.

pub(crate) mod arms;
mod full;
mod paper;
mod simplified;

use crate::dsl::{Ctx, Expr, Vec3};
use crate::graph::{Graph, Id};
use crate::mechanics::{inverse_dynamics, Coordinates, Dynamics};
use crate::signature::{self as sig, Group, Signature};
use std::fmt;

/// Which model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Model {
    /// M_s, the simplified model (MODEL.md section 3).
    Simplified,
    /// M_f, the full model (MODEL.md section 4).
    Full,
    /// M_fp, the paper-form variant (MODEL.md section 5).
    PaperForm,
}

impl Model {
    /// All three, in MODEL.md order.
    pub const ALL: [Model; 3] = [Model::Simplified, Model::Full, Model::PaperForm];

    /// The short name used on the command line and in file names: `s`, `f`, `fp`.
    pub fn short_name(self) -> &'static str {
        match self {
            Model::Simplified => "s",
            Model::Full => "f",
            Model::PaperForm => "fp",
        }
    }

    /// The model with short name `s`, `f` or `fp`.
    pub fn from_short_name(name: &str) -> Option<Model> {
        Model::ALL.into_iter().find(|m| m.short_name() == name)
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Model::Simplified => "M_s (simplified)",
            Model::Full => "M_f (full)",
            Model::PaperForm => "M_fp (paper form)",
        })
    }
}

/// Parameter names, in MODEL.md section 2 order (see [`crate::signature::PARAMS`]).
pub const PARAMS: [&str; 15] = {
    let mut names = [""; 15];
    let mut k = 0;
    while k < 15 {
        names[k] = crate::signature::PARAMS[k].name;
        k += 1;
    }
    names
};

/// The handles a model's Lagrangian is written with.
pub(crate) struct Symbols<'c> {
    /// The graph context.
    pub ctx: &'c Ctx,
    /// Platform position.
    pub x: Vec3<'c>,
    /// Platform velocity.
    pub xd: Vec3<'c>,
    /// Joint angles.
    pub th: [Expr<'c>; 3],
    /// Joint rates.
    pub thd: [Expr<'c>; 3],
    /// Position coordinates `q` and their rates, for velocities of points.
    tangents: Vec<(Id, Id)>,
}

impl<'c> Symbols<'c> {
    /// A parameter by its MODEL.md name.
    pub fn p(&self, name: &str) -> Expr<'c> {
        debug_assert!(PARAMS.contains(&name), "unknown parameter {name}");
        self.ctx.param(name)
    }

    /// The velocity of a scalar position quantity: its time derivative with
    /// `q` moving at `qd`.
    pub fn rate(&self, e: Expr<'c>) -> Expr<'c> {
        let id = self.ctx.with_graph(|g| crate::diff::time_derivative(g, e.id(), &self.tangents));
        self.ctx.expr(id)
    }

    /// The velocity of a point.
    pub fn velocity(&self, v: Vec3<'c>) -> Vec3<'c> {
        Vec3::new(self.rate(v.x), self.rate(v.y), self.rate(v.z))
    }
}

/// A model's graph for one entry point: the Lagrangian's derivation and the
/// inverse dynamics, with the entry point's signature.
#[derive(Clone, Debug)]
pub(crate) struct ModelGraph {
    /// The entry point's interface.
    pub signature: Signature,
    /// The graph.
    pub graph: Graph,
    /// Torques and check quantities.
    pub dynamics: Dynamics,
}

impl ModelGraph {
    /// The node of each output of the signature, in its order.
    pub fn outputs(&self) -> Result<Vec<(String, Id)>, String> {
        let d = &self.dynamics;
        self.signature
            .outputs
            .iter()
            .map(|o| {
                let id = match o.name.as_str() {
                    "tau1" => d.tau[0],
                    "tau2" => d.tau[1],
                    "tau3" => d.tau[2],
                    "det_phi_x" => d.det_phi_x,
                    "F1" => d.residuals[0],
                    "F2" => d.residuals[1],
                    "F3" => d.residuals[2],
                    other => return Err(format!("{}: the model has no output {other}", self.signature.name)),
                };
                Ok((o.name.clone(), id))
            })
            .collect()
    }

    /// The nodes whose polynomial normal forms help the optimiser: the
    /// Euler-Lagrange terms and the constraint Jacobian.
    pub fn hints(&self) -> Vec<Id> {
        let mut hints: Vec<Id> = self.dynamics.e.to_vec();
        for row in &self.dynamics.phi {
            hints.extend(row);
        }
        hints
    }
}

/// The entry points every model offers.
pub(crate) fn signatures() -> Vec<Signature> {
    vec![Signature::mixed(false), Signature::mixed(true)]
}

/// Builds the graph of `model` for the entry point `signature`: its
/// Lagrangian, and the constrained inverse dynamics of the mixed form, with
/// the external force when the signature takes it.
pub(crate) fn build(model: Model, signature: &Signature) -> ModelGraph {
    let ctx = Ctx::new();
    // Fixed creation order, so that input and parameter slots are stable.
    for n in signature.inputs() {
        ctx.input(n);
    }
    for p in PARAMS {
        ctx.param(p);
    }
    // The mixed form's groups (every model derives from the mixed form).
    let a3 = |group: Group| -> [Expr<'_>; 3] { group.slots.map(|n| ctx.input(n)) };
    let v3 = |group: Group| {
        let [a, b, c] = a3(group);
        Vec3::new(a, b, c)
    };
    let (x, xd, xdd) = (v3(sig::X), v3(sig::XD), v3(sig::XDD));
    let (th, thd, thdd) = (a3(sig::TH), a3(sig::THD), a3(sig::THDD));
    let id3 = |v: [Expr<'_>; 3]| v.map(Expr::id);
    let cat = |a: [Expr<'_>; 3], b: [Expr<'_>; 3]| {
        let (a, b) = (id3(a), id3(b));
        [a[0], a[1], a[2], b[0], b[1], b[2]]
    };
    let coords = Coordinates { q: cat(x.to_array(), th), qd: cat(xd.to_array(), thd), qdd: cat(xdd.to_array(), thdd) };
    let tangents = (0..6).map(|k| (coords.q[k], coords.qd[k])).collect();
    let sym = Symbols { ctx: &ctx, x, xd, th, thd, tangents };

    let (t, v) = match model {
        Model::Simplified => simplified::energies(&sym),
        Model::Full => full::energies(&sym),
        Model::PaperForm => paper::energies(&sym),
    };
    let lagrangian = (t - v).id();
    let constraints = arms::constraints(&sym).map(Expr::id);
    let h_ext = signature.groups().any(|g| *g == sig::H_EXT).then(|| a3(sig::H_EXT).map(Expr::id));
    let mut dynamics = ctx.with_graph(|g| inverse_dynamics(g, lagrangian, constraints, &coords, h_ext));
    // The check residuals F_i = |x - j'_i|^2 - l2^2 (MODEL.md's scale),
    // written through the Jacobian so that they share its entries: with the
    // constraints halved, dF_i/dx = x - j'_i identically, for every q.
    dynamics.residuals = std::array::from_fn(|i| {
        let phi = dynamics.phi[i];
        let l2 = ctx.param("l2");
        let d = Vec3::new(ctx.expr(phi[0]), ctx.expr(phi[1]), ctx.expr(phi[2]));
        (d.norm2() - l2 * l2).id()
    });
    ModelGraph { signature: signature.clone(), graph: ctx.into_graph(), dynamics }
}
