//! The three models of MODEL.md, each a Lagrangian written as physics in the
//! DSL (positions, velocities as time derivatives of positions, energies),
//! and the constrained inverse dynamics derived from it.
//!
//! Parameters stay graph parameters (not folded constants), so one graph
//! serves every robot.

mod arms;
mod full;
mod paper;
pub mod samples;
mod simplified;

use crate::dsl::{Ctx, Expr, Vec3};
use crate::graph::{Graph, Id};
use crate::mechanics::{inverse_dynamics, Coordinates, Dynamics};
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

/// Parameter names, in MODEL.md section 2 order (and the order of
/// [`ModelGraph::evaluate`]'s parameter slice).
pub const PARAMS: [&str; 15] =
    ["r_f", "r_e", "l1", "l2", "a1", "a2", "m0", "m1", "m2", "I1", "I2", "I3", "kr", "m_p", "g"];

/// Input names of the mixed entry point, in the order of
/// [`ModelGraph::evaluate`]'s input slice: `x, xd, xdd, th, thd, thdd, h_ext`.
pub const INPUTS: [&str; 21] = [
    "x", "y", "z", "xd", "yd", "zd", "xdd", "ydd", "zdd", "th1", "th2", "th3", "thd1", "thd2", "thd3", "thdd1",
    "thdd2", "thdd3", "hx", "hy", "hz",
];

/// The handles a model's Lagrangian is written with.
pub struct Symbols<'c> {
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

/// A model's graph: the Lagrangian's derivation and the inverse dynamics.
#[derive(Clone, Debug)]
pub struct ModelGraph {
    /// Which model.
    pub model: Model,
    /// Whether `h_ext` is an input (otherwise it is zero).
    pub with_force: bool,
    /// The graph.
    pub graph: Graph,
    /// Coordinates.
    pub coords: Coordinates,
    /// The Lagrangian `T - V`.
    pub lagrangian: Id,
    /// Kinetic and potential energy.
    pub energies: (Id, Id),
    /// Torques and check quantities.
    pub dynamics: Dynamics,
}

/// One evaluation of a [`ModelGraph`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// Motor torques.
    pub tau: [f64; 3],
    /// `det Phi_x` (`det D`, `D` with the rows `x - j'_i`).
    pub det_phi_x: f64,
    /// Constraint residuals `F_i`.
    pub residuals: [f64; 3],
}

impl ModelGraph {
    /// The named outputs: `tau1..3`, `det_phi_x`, `F1..3`.
    pub fn outputs(&self) -> Vec<(String, Id)> {
        let d = &self.dynamics;
        let mut out: Vec<(String, Id)> = (0..3).map(|i| (format!("tau{}", i + 1), d.tau[i])).collect();
        out.push(("det_phi_x".into(), d.det_phi_x));
        out.extend((0..3).map(|i| (format!("F{}", i + 1), d.residuals[i])));
        out
    }
}

/// Evaluates the seven outputs of [`ModelGraph::outputs`] (in that order) of
/// any graph with the model's input and parameter names: the derived graph or
/// an optimised one.
pub fn evaluate_outputs(graph: &Graph, outputs: &[Id], inputs: &[f64; 21], params: &[f64; 15]) -> Evaluation {
    let ins: Vec<f64> =
        graph.inputs().iter().map(|n| INPUTS.iter().position(|k| k == n).map_or(f64::NAN, |i| inputs[i])).collect();
    let ps: Vec<f64> =
        graph.params().iter().map(|n| PARAMS.iter().position(|k| k == n).map_or(f64::NAN, |i| params[i])).collect();
    let v = graph.eval(outputs, &ins, &ps);
    let at = |k: usize| v.get(k).copied().unwrap_or(f64::NAN);
    Evaluation { tau: [at(0), at(1), at(2)], det_phi_x: at(3), residuals: [at(4), at(5), at(6)] }
}

/// The robots whose states validate an optimisation by default.
pub fn validation_robots() -> Vec<[f64; 15]> {
    let mut v = vec![samples::D3_1200];
    v.extend(samples::OTHER_ROBOTS);
    v
}

impl ModelGraph {
    /// Optimises the torques and the check quantities together (they share
    /// the elbow-to-platform vectors), with the Euler-Lagrange terms and the
    /// constraint Jacobian as normal-form hints, validated on 64 or more
    /// consistent states of the validation robots.
    pub fn optimize(
        &self,
        opts: &crate::optimize::Options,
    ) -> Result<crate::optimize::Optimized, crate::optimize::OptimizeError> {
        let robots = validation_robots();
        let per_robot = 64usize.div_ceil(robots.len()) + 2;
        let cases = samples::validation_cases(self, &robots, per_robot, 0x5EED);
        let mut hints: Vec<Id> = self.dynamics.e.to_vec();
        for row in &self.dynamics.phi {
            hints.extend(row);
        }
        crate::optimize::optimize(&self.graph, &self.outputs(), &hints, &cases, opts)
    }
}

/// Builds the graph of `model`: its Lagrangian, and the constrained inverse
/// dynamics of the mixed entry point, with `h_ext` inputs when `with_force`.
pub fn build(model: Model, with_force: bool) -> ModelGraph {
    let ctx = Ctx::new();
    // Fixed creation order, so that input and parameter slots are stable.
    let vars: Vec<Expr<'_>> =
        INPUTS.iter().filter(|n| with_force || !n.starts_with('h')).map(|n| ctx.input(n)).collect();
    for p in PARAMS {
        ctx.param(p);
    }
    let v3 = |k: usize| Vec3::new(vars[k], vars[k + 1], vars[k + 2]);
    let a3 = |k: usize| [vars[k], vars[k + 1], vars[k + 2]];
    let (x, xd, xdd) = (v3(0), v3(3), v3(6));
    let (th, thd, thdd) = (a3(9), a3(12), a3(15));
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
    let h_ext = with_force.then(|| [vars[18].id(), vars[19].id(), vars[20].id()]);
    let (t, v) = (t.id(), v.id());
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
    ModelGraph { model, with_force, graph: ctx.into_graph(), coords, lagrangian, energies: (t, v), dynamics }
}
