//! Derivation, the first stage: the three models of docs/model.md, each a
//! Lagrangian written as physics in the DSL (positions, velocities as time
//! derivatives of positions, energies; `simplified`, `full`, `paper`, with
//! the arms' geometry in `arms` and the kinematics in `kinematics`), the
//! constrained Euler-Lagrange machinery (`mechanics`), and each entry
//! point's graph derived from them, one function per step (`steps`).
//!
//! Parameters stay graph parameters (not folded constants), so one graph
//! serves every robot.

pub(crate) mod arms;
mod full;
mod kinematics;
pub(crate) mod mechanics;
mod paper;
mod simplified;
mod steps;

pub(crate) use steps::Lagrangian;

use crate::graph::dsl::{Ctx, Expr, Vec3};
use crate::graph::{Graph, Id};
use crate::signature::{self as sig, OutputId, Signature};
use std::fmt;

/// Which model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Model {
    /// M_s, the simplified model (docs/model.md section 3).
    Simplified,
    /// M_f, the full model (docs/model.md section 4).
    Full,
    /// M_fp, the paper-form variant (docs/model.md section 5).
    PaperForm,
}

impl Model {
    /// All three, in docs/model.md order.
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

/// Parameter names, in docs/model.md section 2 order (see [`crate::signature::PARAMS`]).
pub const PARAMS: [&str; sig::PARAMS.len()] = {
    let mut names = [""; sig::PARAMS.len()];
    let mut k = 0;
    while k < names.len() {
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
    /// A parameter, by its identifier (a name that does not exist does
    /// not compile).
    pub fn p(&self, p: delta_runtime::params::Param) -> Expr<'c> {
        self.ctx.param(p.name())
    }

    /// The velocity of a scalar position quantity: its time derivative with
    /// `q` moving at `qd`.
    pub fn rate(&self, e: Expr<'c>) -> Expr<'c> {
        let id = self.ctx.with_graph(|g| crate::graph::diff::time_derivative(g, e.id(), &self.tangents));
        self.ctx.expr(id)
    }

    /// The velocity of a point.
    pub fn velocity(&self, v: Vec3<'c>) -> Vec3<'c> {
        Vec3::new(self.rate(v.x), self.rate(v.y), self.rate(v.z))
    }
}

/// A model's graph for one entry point: the Lagrangian's derivation, the
/// kinematics of the entry point's form and the constrained inverse
/// dynamics, with the entry point's signature.
#[derive(Clone, Debug)]
pub(crate) struct ModelGraph {
    /// The entry point's interface.
    pub signature: Signature,
    /// The graph.
    pub graph: Graph,
    /// Every value the form defines, by the signature's output names.
    named: Vec<(OutputId, Id)>,
    /// The nodes whose polynomial normal forms help the optimiser: the
    /// Euler-Lagrange terms and the constraint Jacobian (in the form's
    /// variables).
    hints: Vec<Id>,
}

impl ModelGraph {
    /// The node of each output of the signature, in its order.
    pub fn outputs(&self) -> Result<Vec<(OutputId, Id)>, String> {
        self.signature
            .outputs
            .iter()
            .map(|o| {
                let id = self.named(o.id);
                let id = id.ok_or_else(|| format!("{}: the model has no output {}", self.signature.name, o.id))?;
                Ok((o.id, id))
            })
            .collect()
    }

    /// The node of the value the form named `id` (an output, or an
    /// intermediate such as `tau1` in the regressor's graph).
    pub fn named(&self, id: OutputId) -> Option<Id> {
        self.named.iter().find(|(n, _)| *n == id).map(|v| v.1)
    }

    /// The nodes whose normal forms help the optimiser (the `hints` field).
    pub fn hints(&self) -> Vec<Id> {
        self.hints.clone()
    }
}

/// The entry points every model offers: inverse dynamics in each form and
/// forward dynamics, without and with the external force, the mass matrix,
/// the energies, and the regressor in the joint and mixed forms.
pub(crate) fn signatures() -> Vec<Signature> {
    Signature::all()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signature::Form;

    /// Evaluates the named outputs of `m` at the D3-1200 and `inputs` (by
    /// name; the others zero).
    fn eval_named(m: &ModelGraph, names: &[OutputId], inputs: &[(&str, f64)]) -> Vec<f64> {
        let params = delta_runtime::Params::d3_1200().fields();
        let p: Vec<f64> = m.graph.params().iter().map(|n| params.iter().find(|f| f.0 == n).unwrap().1).collect();
        let v: Vec<f64> =
            m.graph.inputs().iter().map(|n| inputs.iter().find(|i| i.0 == n).map_or(0.0, |i| i.1)).collect();
        let roots: Vec<Id> = names.iter().map(|&n| m.named(n).unwrap()).collect();
        m.graph.eval(&roots, &v, &p)
    }

    #[test]
    fn forward_kinematics_gives_the_determinant_of_the_cofactor_expansion() {
        // The joint form takes det Phi_x from forward kinematics
        // (-sgn(n_z) sqrt(Delta), see derive::kinematics); the mixed form
        // expands the cofactors of the rods it computes from x and th. At the
        // pose forward kinematics finds, the two must agree. The reciprocal is held by the joint
        // torques' agreement with the hand-derived runtime (tests/).
        let lagrangian = Lagrangian::derive(Model::Full);
        let joint = lagrangian.entry(&Signature::of(Form::Joint, false)).unwrap();
        let mixed = lagrangian.entry(&Signature::of(Form::Mixed, false)).unwrap();
        for th in [[0.4, 0.4, 0.4], [0.1, 0.7, -0.2], [1.2, 0.3, 0.9], [-0.3, -0.1, 0.5]] {
            let angles = [("th1", th[0]), ("th2", th[1]), ("th3", th[2])];
            let xyz = sig::X.slots.map(OutputId::State);
            let v = eval_named(&joint, &[OutputId::DetPhiX, xyz[0], xyz[1], xyz[2]], &angles);
            assert!(v.iter().all(|e| e.is_finite()), "{th:?}: {v:?}");
            let mut state = angles.to_vec();
            state.extend([("x", v[1]), ("y", v[2]), ("z", v[3])]);
            let f = [1, 2, 3].map(OutputId::Residual);
            let w = eval_named(&mixed, &[OutputId::DetPhiX, f[0], f[1], f[2]], &state);
            assert!(w[1..].iter().all(|f| f.abs() < 1e-12), "{th:?}: not on the constraints: {w:?}");
            assert!((v[0] - w[0]).abs() <= 1e-12 * w[0].abs(), "{th:?}: {} against {}", v[0], w[0]);
        }
    }

    #[test]
    fn the_regressor_passes_its_numeric_check_and_a_wrong_column_fails_it() {
        let sig = Signature::regressor(Form::Mixed);
        let mut m = Lagrangian::derive(Model::Full).entry(&sig).unwrap();
        assert_eq!(crate::pipeline::check_linear(&m), Ok(()));
        // m0's column in place of m1 a1's: tau is no longer Y phi.
        let m0 = m.named(OutputId::Regressor(1, 1)).unwrap();
        for entry in m.named.iter_mut().filter(|(n, _)| *n == OutputId::Regressor(1, 4)) {
            entry.1 = m0;
        }
        let err = crate::pipeline::check_linear(&m).unwrap_err();
        assert!(err.contains("not linear in the standard parameters"), "{err}");
    }
}
