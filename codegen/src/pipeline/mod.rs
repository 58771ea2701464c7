//! The generator's stages as one public face: derive, optimise, elaborate.
//!
//! ```text
//! Model --derive--> Derived (one graph per entry point, as the Lagrangian gives it)
//!       --optimize-> Optimized (normal forms, e-graph, extraction, validated)
//!       --elaborate> ModelProgram (straight-line statements, one shared prepare step)
//! ```
//!
//! Each stage reports its operation counts, so that `delta ops` prints what
//! the stages did without reaching into them, and each can be evaluated on
//! numbers, so that the tests can hold every stage to an independent oracle.
//!
//! ```
//! use delta_codegen::{models::Model, optimize::Options, pipeline};
//! let derived = pipeline::derive(Model::Simplified);
//! let optimized = derived.optimize(&Options::default())?;
//! let stages = pipeline::stage_counts(&derived, &optimized, "tau_mixed")?;
//! assert!(stages.optimized.per_eval.total() < stages.dag.per_eval.total());
//! let program = optimized.elaborate(None)?;
//! assert_eq!(program.entries.len(), 2); // tau_mixed and tau_mixed_ext
//! # Ok::<(), delta_codegen::pipeline::PipelineError>(())
//! ```

mod prepare;
pub(crate) mod validation;

use crate::emit::elaborate::elaborate;
use crate::emit::{EntryProgram, ModelProgram};
use crate::graph::{Graph, Id};
use crate::models::{build, signatures, Model, ModelGraph};
use crate::ops::{dag_counts_where, tree_counts_where, OpCounts};
use crate::optimize::{optimize, OptimizeError, Options, Report};
use crate::signature::{param_index, OutputKind, Signature, PARAMS};
use std::fmt;

/// Why a stage failed.
#[derive(Clone, Debug, PartialEq)]
pub enum PipelineError {
    /// The optimiser rejected its own result (translation validation), or
    /// could not extract one.
    Optimize(Model, String, OptimizeError),
    /// Elaboration failed (for example a folded coefficient that is not finite).
    Elaborate(Model, String),
    /// No entry point of that name.
    UnknownEntry(Model, String),
    /// The values handed to an evaluation do not fit the entry point.
    Evaluate(String),
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PipelineError::Optimize(m, entry, e) => write!(f, "{m}, {entry}: {e}"),
            PipelineError::Elaborate(m, e) => write!(f, "{m}: {e}"),
            PipelineError::UnknownEntry(m, name) => write!(f, "{m} has no entry point {name}"),
            PipelineError::Evaluate(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PipelineError {}

/// Operation counts of one stage: per evaluation, and once per robot (the
/// parameter-only work of `prepare`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Per evaluation.
    pub per_eval: OpCounts,
    /// Parameter-only, computed once per robot.
    pub prepare: OpCounts,
}

impl Counts {
    fn of(g: &Graph, roots: &[Id], tree: bool) -> Counts {
        let po = g.param_only();
        let count = |keep: &dyn Fn(usize) -> bool| {
            if tree {
                tree_counts_where(g, roots, keep)
            } else {
                dag_counts_where(g, roots, keep)
            }
        };
        Counts { per_eval: count(&|k| !po[k]), prepare: count(&|k| po[k]) }
    }
}

/// The counts `delta ops` reports for one entry point, stage by stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StageCounts {
    /// The torques as expression trees (every use of a shared value counted).
    pub tree: Counts,
    /// The torques as the hash-consed DAG the derivation builds.
    pub dag: Counts,
    /// The torques after the optimiser.
    pub optimized: Counts,
    /// Every output after the optimiser: the torques and the values the
    /// input checks test.
    pub with_checks: Counts,
}

/// An entry point's graph at some stage, evaluated by the interpreter.
fn evaluate_graph(
    sig: &Signature,
    g: &Graph,
    roots: &[Id],
    inputs: &[f64],
    params: &[f64],
) -> Result<Vec<f64>, PipelineError> {
    let names: Vec<&str> = sig.inputs().collect();
    if inputs.len() != names.len() || params.len() != PARAMS.len() {
        return Err(PipelineError::Evaluate(format!(
            "{} takes {} inputs and {} parameters, not {} and {}",
            sig.name,
            names.len(),
            PARAMS.len(),
            inputs.len(),
            params.len()
        )));
    }
    let ins = g
        .inputs()
        .iter()
        .map(|n| names.iter().position(|k| k == n).map(|i| inputs[i]).ok_or(format!("{}: no input {n}", sig.name)))
        .collect::<Result<Vec<f64>, String>>()
        .map_err(PipelineError::Evaluate)?;
    let ps = g
        .params()
        .iter()
        .map(|n| param_index(n).map(|i| params[i]))
        .collect::<Result<Vec<f64>, String>>()
        .map_err(PipelineError::Evaluate)?;
    Ok(g.eval(roots, &ins, &ps))
}

/// A model derived from its Lagrangian: one graph per entry point.
#[derive(Clone, Debug)]
pub struct Derived {
    model: Model,
    entries: Vec<ModelGraph>,
}

/// Derives every entry point of `model` from its Lagrangian.
pub fn derive(model: Model) -> Derived {
    Derived { model, entries: signatures().iter().map(|s| build(model, s)).collect() }
}

impl Derived {
    /// Which model.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The entry points' signatures.
    pub fn signatures(&self) -> impl Iterator<Item = &Signature> {
        self.entries.iter().map(|e| &e.signature)
    }

    fn entry(&self, name: &str) -> Result<&ModelGraph, PipelineError> {
        self.entries
            .iter()
            .find(|e| e.signature.name == name)
            .ok_or_else(|| PipelineError::UnknownEntry(self.model, name.into()))
    }

    fn roots(&self, e: &ModelGraph) -> Result<Vec<Id>, PipelineError> {
        let outputs = e.outputs().map_err(|m| PipelineError::Elaborate(self.model, m))?;
        Ok(outputs.into_iter().map(|o| o.1).collect())
    }

    /// The nodes of the derived graph of `entry`.
    pub fn graph_len(&self, entry: &str) -> Result<usize, PipelineError> {
        Ok(self.entry(entry)?.graph.len())
    }

    /// The torques of `entry` as trees and as the derived DAG.
    pub fn counts(&self, entry: &str) -> Result<(Counts, Counts), PipelineError> {
        let e = self.entry(entry)?;
        let tau = e.dynamics.tau.to_vec();
        Ok((Counts::of(&e.graph, &tau, true), Counts::of(&e.graph, &tau, false)))
    }

    /// Evaluates every output of `entry` (in its signature's order) with the
    /// interpreter: `inputs` in the signature's input order, `params` in
    /// [`PARAMS`] order.
    pub fn evaluate(&self, entry: &str, inputs: &[f64], params: &[f64]) -> Result<Vec<f64>, PipelineError> {
        let e = self.entry(entry)?;
        evaluate_graph(&e.signature, &e.graph, &self.roots(e)?, inputs, params)
    }

    /// Optimises every entry point, each validated against its derived graph
    /// on 64 or more consistent states of three robots.
    pub fn optimize(&self, opts: &Options) -> Result<Optimized, PipelineError> {
        let robots = validation::robots();
        let per_robot = 64usize.div_ceil(robots.len()) + 2;
        let entries = self
            .entries
            .iter()
            .map(|e| {
                let outputs = e.outputs().map_err(|m| PipelineError::Elaborate(self.model, m))?;
                let cases = validation::validation_cases(e, &robots, per_robot, 0x5EED);
                let o = optimize(&e.graph, &outputs, &e.hints(), &cases, opts)
                    .map_err(|err| PipelineError::Optimize(self.model, e.signature.name.clone(), err))?;
                Ok(OptimizedEntry {
                    signature: e.signature.clone(),
                    roots: o.outputs.iter().map(|o| o.1).collect(),
                    graph: o.graph,
                    report: o.report,
                })
            })
            .collect::<Result<Vec<_>, PipelineError>>()?;
        Ok(Optimized { model: self.model, entries, options: opts.clone() })
    }
}

#[derive(Clone, Debug)]
struct OptimizedEntry {
    signature: Signature,
    graph: Graph,
    roots: Vec<Id>,
    report: Report,
}

/// A model after the optimiser: one validated graph per entry point.
#[derive(Clone, Debug)]
pub struct Optimized {
    model: Model,
    entries: Vec<OptimizedEntry>,
    options: Options,
}

impl Optimized {
    /// Which model.
    pub fn model(&self) -> Model {
        self.model
    }

    fn entry(&self, name: &str) -> Result<&OptimizedEntry, PipelineError> {
        self.entries
            .iter()
            .find(|e| e.signature.name == name)
            .ok_or_else(|| PipelineError::UnknownEntry(self.model, name.into()))
    }

    /// What the optimiser did for `entry`.
    pub fn report(&self, entry: &str) -> Result<&Report, PipelineError> {
        Ok(&self.entry(entry)?.report)
    }

    /// The optimised counts of `entry`: the torques alone, and every output
    /// (the torques and the values the input checks test).
    pub fn counts(&self, entry: &str) -> Result<(Counts, Counts), PipelineError> {
        let e = self.entry(entry)?;
        let tau: Vec<Id> = e
            .signature
            .outputs
            .iter()
            .zip(&e.roots)
            .filter(|(o, _)| o.kind == OutputKind::Torque)
            .map(|(_, &r)| r)
            .collect();
        Ok((Counts::of(&e.graph, &tau, false), Counts::of(&e.graph, &e.roots, false)))
    }

    /// Evaluates every output of `entry`, as [`Derived::evaluate`] does.
    pub fn evaluate(&self, entry: &str, inputs: &[f64], params: &[f64]) -> Result<Vec<f64>, PipelineError> {
        let e = self.entry(entry)?;
        evaluate_graph(&e.signature, &e.graph, &e.roots, inputs, params)
    }

    /// Elaborates every entry point into straight-line statements, with one
    /// `prepare` step for all of them (itself optimised, each distinct
    /// coefficient stored once). With `folded` parameter values, the
    /// coefficients become literals and `prepare` is empty.
    pub fn elaborate(&self, folded: Option<&[(String, f64)]>) -> Result<ModelProgram, PipelineError> {
        let err = |e: String| PipelineError::Elaborate(self.model, e);
        let mut programs = Vec::new();
        for e in &self.entries {
            let outputs: Vec<(String, Id)> =
                e.signature.outputs.iter().map(|o| o.name.clone()).zip(e.roots.iter().copied()).collect();
            let program = elaborate(&e.graph, &outputs, folded).map_err(err)?;
            programs.push(program);
        }
        let parts: Vec<(&Graph, &[Id])> =
            self.entries.iter().zip(&programs).map(|(e, p)| (&e.graph, p.coefficients.as_slice())).collect();
        let shared = prepare::shared(&parts, &self.options).map_err(err)?;
        let mut entries = Vec::new();
        for ((e, mut program), slots) in self.entries.iter().zip(programs).zip(&shared.slots) {
            program.renumber_coefficients(slots);
            let (torques, _) = self.counts(&e.signature.name)?;
            let check_counts = program.eval_counts.minus(&torques.per_eval);
            entries.push(EntryProgram {
                signature: e.signature.clone(),
                program,
                model_counts: torques.per_eval,
                check_counts,
            });
        }
        Ok(ModelProgram {
            model: self.model,
            entries,
            prepare: shared.block,
            prepare_counts: shared.counts,
            coefficients: shared.len,
            folded: folded.map(|v| v.to_vec()),
        })
    }
}

/// Every stage's counts of `entry`: trees and DAG from the derivation, the
/// torques and every output after the optimiser.
pub fn stage_counts(derived: &Derived, optimized: &Optimized, entry: &str) -> Result<StageCounts, PipelineError> {
    let (tree, dag) = derived.counts(entry)?;
    let (opt, with_checks) = optimized.counts(entry)?;
    Ok(StageCounts { tree, dag, optimized: opt, with_checks })
}
