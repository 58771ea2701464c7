//! The generator's stages as one public face: derive, optimise, elaborate.
//!
//! ```text
//! Model --derive--> Derived (the Lagrangian's equations, derived once, and
//!                   one graph per entry point built from them)
//!       --optimize-> Optimized (normal forms, e-graph, extraction, validated)
//!       --elaborate> ModelProgram (straight-line statements, one shared prepare step)
//! ```
//!
//! Each stage reports its operation counts, so that `delta ops` prints what
//! the stages did without reaching into them, and each can be evaluated on
//! numbers, so that the tests can hold every stage to an independent oracle.
//!
//! ```
//! use delta_codegen::{optimize::Options, pipeline, Model};
//! let derived = pipeline::derive(Model::Simplified)?;
//! let optimized = derived.optimize(&Options::default())?;
//! let stages = pipeline::stage_counts(&derived, &optimized, "tau_mixed")?;
//! assert!(stages.optimized.per_eval.total() < stages.dag.per_eval.total());
//! let program = optimized.elaborate(None)?;
//! let names: Vec<&str> = program.entries.iter().map(|e| e.signature.name.as_str()).collect();
//! assert_eq!(&names[..6], ["tau_mixed", "tau_mixed_ext", "tau_joint", "tau_joint_ext", "tau_cartesian", "tau_cartesian_ext"]);
//! assert_eq!(&names[6..10], ["forward_joint", "forward_joint_ext", "mass_joint", "energy_joint"]);
//! assert_eq!(&names[10..], ["regressor_joint", "regressor_mixed"]);
//! # Ok::<(), delta_codegen::pipeline::PipelineError>(())
//! ```

mod selftest;
pub use selftest::SYNTHETIC;
pub use validation::OTHER_ROBOTS;
pub(crate) mod validation;

use crate::derive::{signatures, Lagrangian, Model, ModelGraph};
use crate::elaborate::{elaborate, prepare, Expr};
use crate::emit::{EntryProgram, ModelProgram};
use crate::graph::ops::{dag_counts_where, tree_counts_where, OpCounts};
use crate::graph::{Graph, Id};
use crate::optimize::{optimize, OptimizeError, Options, Report};
use crate::signature::{param_index, Factor, Form, Kind, OutputId, OutputKind, Signature, Test, PARAMS};
use std::fmt;
use std::sync::{Arc, Mutex, OnceLock};

/// Why a stage failed.
#[derive(Clone, Debug, PartialEq)]
pub enum PipelineError {
    /// Derivation failed: the Lagrangian's equations, a form's kinematics or
    /// the checks on the derived graph (an output that reads an input it is
    /// not given, a torque that is not linear in the accelerations).
    Derive(Model, String),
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
            PipelineError::Derive(m, e) => write!(f, "{m}: derivation: {e}"),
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
    // An input the entry point is not given (the graph keeps every name) must
    // not reach an output; it is then never read.
    let read = g.inputs_read(roots);
    let ins = g
        .inputs()
        .iter()
        .enumerate()
        .map(|(slot, n)| match names.iter().position(|k| k == n) {
            Some(i) => Ok(inputs[i]),
            None if !read[slot] => Ok(0.0),
            None => Err(format!("{}: the graph reads {n}, which the entry point is not given", sig.name)),
        })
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

/// A model derived from its Lagrangian: the Lagrangian's equations, and one
/// graph per entry point.
#[derive(Clone, Debug)]
pub struct Derived {
    model: Model,
    lagrangian: Lagrangian,
    entries: Vec<ModelGraph>,
}

/// Derives the Lagrangian's equations of `model` once, and every entry
/// point from them.
pub fn derive(model: Model) -> Result<Derived, PipelineError> {
    let lagrangian = Lagrangian::derive(model);
    let entries = signatures()
        .iter()
        .map(|s| lagrangian.entry(s).map_err(|e| PipelineError::Derive(model, e)))
        .collect::<Result<Vec<_>, _>>()?;
    for e in entries.iter().filter(|e| e.signature.kind == Kind::Regressor) {
        check_linear(e).map_err(|m| PipelineError::Derive(model, format!("{}: {m}", e.signature.name)))?;
    }
    Ok(Derived { model, lagrangian, entries })
}

/// [`derive()`], done once per process for each model and shared, as
/// [`optimized`] is: the optimiser, the stage counts of `delta ops` and the
/// tests all start from the same derivation.
pub fn derived(model: Model) -> Result<Arc<Derived>, PipelineError> {
    static DONE: [OnceLock<Result<Arc<Derived>, PipelineError>>; 3] =
        [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let k = Model::ALL.iter().position(|m| *m == model).unwrap_or(0);
    DONE[k].get_or_init(|| derive(model).map(Arc::new)).clone()
}

/// [`derived()`] then [`Derived::optimize`], done once per process for each
/// model and set of options, and shared: the result depends on nothing else
/// (the generator is deterministic), and a program that writes several
/// builds of one model (a build script writing the `f64` and `f32` Rust,
/// the tests writing every C variant) would otherwise run the e-graph again
/// for each, about ten seconds for M_fp. Threads asking for the same model
/// at once wait for the one that computes it.
pub fn optimized(model: Model, opts: &Options) -> Result<Arc<Optimized>, PipelineError> {
    type Slot = Arc<OnceLock<Result<Arc<Optimized>, PipelineError>>>;
    static DONE: Mutex<Vec<(Model, Options, Slot)>> = Mutex::new(Vec::new());
    let slot = {
        // A panic elsewhere while the lock was held leaves the list whole.
        let mut done = DONE.lock().unwrap_or_else(|e| e.into_inner());
        match done.iter().find(|(m, o, _)| *m == model && o == opts) {
            Some((_, _, slot)) => slot.clone(),
            None => {
                let slot = Slot::default();
                done.push((model, opts.clone(), slot.clone()));
                slot
            }
        }
    };
    slot.get_or_init(|| derived(model)?.optimize(opts).map(Arc::new)).clone()
}

/// That the regressor reproduces the torques, `Y phi = tau`, on consistent
/// states of the validation robots (with their masses, inertias and
/// friction): the numerical half of the linearity check (the symbolic half
/// is in the regressor's construction).
pub(crate) fn check_linear(m: &ModelGraph) -> Result<(), String> {
    use delta_runtime::regressor::{COLUMNS, STANDARD};
    let id = |name: OutputId| m.named(name).ok_or(format!("the graph has no value {name}"));
    let tau: Vec<Id> = (1..=3).map(|i| id(OutputId::Tau(i))).collect::<Result<_, _>>()?;
    let columns = COLUMNS as u8;
    let y: Vec<Id> = (1..=3)
        .flat_map(|i| (1..=columns).map(move |k| OutputId::Regressor(i, k)))
        .map(id)
        .collect::<Result<_, _>>()?;
    let cases = validation::validation_cases(m, &validation::robots(), 8, 0x11ea);
    if cases.is_empty() {
        return Err("no validation state".into());
    }
    for case in &cases {
        let value = |p: delta_runtime::Param| {
            m.graph.params().iter().position(|n| n == p.name()).map_or(f64::NAN, |k| case.params[k])
        };
        let phi: Vec<f64> = STANDARD
            .iter()
            .map(|s| match s.lever {
                None => value(s.factor),
                Some((lever, n)) => value(s.factor) * value(lever).powi(n as i32),
            })
            .collect();
        let v = m.graph.eval(&[tau.clone(), y.clone()].concat(), &case.inputs, &case.params);
        for i in 0..3 {
            let terms = (0..COLUMNS).map(|k| v[3 + COLUMNS * i + k] * phi[k]);
            let (sum, size) = terms.fold((0.0, 0.0), |(s, a), t| (s + t, a + t.abs()));
            if !((sum - v[i]).abs() <= 1e-9 * size + 1e-12) {
                return Err(format!(
                    "Y phi = {sum} but tau{} = {} at a validation state: the torques are not linear in the \
                     standard parameters",
                    i + 1,
                    v[i]
                ));
            }
        }
    }
    Ok(())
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
        let outputs = e.outputs().map_err(|m| PipelineError::Elaborate(self.model, m))?;
        let tau: Vec<Id> = e
            .signature
            .outputs
            .iter()
            .zip(&outputs)
            .filter(|(o, _)| o.kind == OutputKind::Primary)
            .map(|(_, o)| o.1)
            .collect();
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
    ///
    /// The joint and Cartesian forms start from the Lagrangian's equations
    /// with the normal forms applied, once for all of them, before the
    /// kinematics go in; each such entry point is held to its derived graph
    /// before it is optimised.
    pub fn optimize(&self, opts: &Options) -> Result<Optimized, PipelineError> {
        let robots = validation::robots();
        let per_robot = 64usize.div_ceil(robots.len()) + 2;
        let normal = opts
            .normal_forms
            .then(|| self.lagrangian.rewritten(&|g: &Graph, ids: &[Id]| crate::optimize::normal_forms(g, ids, opts)));
        let entries = self
            .entries
            .iter()
            .map(|derived| {
                let fail = |err| PipelineError::Optimize(self.model, derived.signature.name.clone(), err);
                let cases = validation::validation_cases(derived, &robots, per_robot, 0x5EED);
                let e = match &normal {
                    Some(normal) if derived.signature.form != Form::Mixed => {
                        let e = normal.entry(&derived.signature).map_err(|m| PipelineError::Derive(self.model, m))?;
                        let (a, b) = (self.roots(derived)?, self.roots(&e)?);
                        let names: Vec<String> = derived.signature.outputs.iter().map(|o| o.id.to_string()).collect();
                        crate::optimize::validate::validate((&derived.graph, &a), (&e.graph, &b), &names, &cases)
                            .map_err(|m| fail(OptimizeError::Validation(m.output, m.case, m.original, m.optimized)))?;
                        e
                    }
                    _ => derived.clone(),
                };
                let outputs = e.outputs().map_err(|m| PipelineError::Derive(self.model, m))?;
                let hints = if e.signature.form == Form::Mixed { e.hints() } else { Vec::new() };
                let o = optimize(&e.graph, &outputs, &hints, &cases, opts).map_err(fail)?;
                Ok(OptimizedEntry {
                    signature: derived.signature.clone(),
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

    /// The entry points' signatures.
    pub fn signatures(&self) -> impl Iterator<Item = &Signature> {
        self.entries.iter().map(|e| &e.signature)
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
            .filter(|(o, _)| o.kind == OutputKind::Primary)
            .map(|(_, &r)| r)
            .collect();
        let checked: Vec<Id> = e
            .signature
            .outputs
            .iter()
            .zip(&e.roots)
            .filter(|(o, _)| o.kind != OutputKind::State)
            .map(|(_, &r)| r)
            .collect();
        Ok((Counts::of(&e.graph, &tau, false), Counts::of(&e.graph, &checked, false)))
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
            let outputs: Vec<(OutputId, Id)> =
                e.signature.outputs.iter().map(|o| o.id).zip(e.roots.iter().copied()).collect();
            let deferred: Vec<bool> = e.signature.outputs.iter().map(|o| o.kind == OutputKind::State).collect();
            let program = elaborate(&e.graph, &outputs, &deferred, folded).map_err(err)?;
            programs.push(program);
        }
        let parts: Vec<(&Graph, &[Id])> =
            self.entries.iter().zip(&programs).map(|(e, p)| (&e.graph, p.coefficients.as_slice())).collect();
        let shared = prepare::shared(&parts, &validation::robots(), &self.options).map_err(err)?;
        let mut entries = Vec::new();
        let mut tolerances: Vec<(Factor, Expr, bool)> = Vec::new();
        for ((e, mut program), slots) in self.entries.iter().zip(programs).zip(&shared.slots) {
            program.renumber_coefficients(slots);
            let (torques, _) = self.counts(&e.signature.name)?;
            let check_counts = program.eval_counts.minus(&torques.per_eval);
            let mut guard_tolerances = Vec::new();
            for g in &e.signature.guards {
                let Some(t) = &g.tolerance else {
                    guard_tolerances.push(None);
                    continue;
                };
                let scale = program.eval.results.iter().find(|(n, _)| *n == t.scale);
                let scale = scale.map(|s| s.1.clone()).ok_or_else(|| err(format!("no scale output {}", t.scale)))?;
                if !matches!(scale, Expr::Coef(_) | Expr::Const(_)) {
                    return Err(err(format!("the scale {} of a tolerance depends on the state", t.scale)));
                }
                // `v >= -tol` is written `v >= k` with k = -tol stored: no
                // negation per evaluation.
                let pair = (t.factor, scale, g.test == Test::AtLeast);
                let k = tolerances.iter().position(|x| *x == pair).unwrap_or_else(|| {
                    tolerances.push(pair);
                    tolerances.len() - 1
                });
                guard_tolerances.push(Some(k));
            }
            let guarded: Vec<Id> = e
                .signature
                .outputs
                .iter()
                .zip(&e.roots)
                .filter(|(o, _)| matches!(o.kind, OutputKind::Primary | OutputKind::Check))
                .map(|(_, &r)| r)
                .collect();
            let read = e.graph.inputs_read(&guarded);
            let unread_inputs = e
                .signature
                .inputs()
                .filter(|n| !e.graph.inputs().iter().zip(&read).any(|(m, &r)| r && m == n))
                .collect();
            entries.push(EntryProgram {
                signature: e.signature.clone(),
                program,
                model_counts: torques.per_eval,
                check_counts,
                guard_tolerances,
                unread_inputs,
            });
        }
        Ok(ModelProgram {
            model: self.model,
            entries,
            prepare: shared.block,
            prepare_counts: shared.counts,
            coefficients: shared.len,
            tolerances,
            folded: folded.map(|v| v.to_vec()),
            selftest: None,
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
