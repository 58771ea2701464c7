//! Optimisation of model graphs: polynomial normal forms, equality
//! saturation with egg, DAG-aware extraction and translation validation.
//!
//! ```text
//! graph --normal forms--> graph + (node, normal form) pairs
//!       --convert-------> e-graph, one root over all outputs, pairs unioned
//!       --saturate------> rule groups of [`rules`], iteration and node limits
//!       --extract-------> cheapest DAG (shared nodes counted once)
//!       --convert-------> graph, never costlier than the input
//!       --validate------> equal to the original on sample states, or an error
//! ```

pub(crate) mod analysis;
pub(crate) mod convert;
pub mod cost;
pub(crate) mod extract;
pub(crate) mod language;
pub(crate) mod normal;
pub mod rules;
pub(crate) mod validate;

use crate::graph::ops::{dag_counts_where, OpCounts};
use crate::graph::{Graph, Id};
use cost::CostModel;
use rules::Group;
use std::fmt;
use std::time::Duration;
pub(crate) use validate::Case;

/// How to optimise.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Rule groups to run.
    pub groups: Vec<Group>,
    /// Whether to add the polynomial normal form of every node.
    pub normal_forms: bool,
    /// Largest number of monomials of a normal form (bounds the expansion).
    pub max_terms: usize,
    /// Saturation iterations.
    pub iter_limit: usize,
    /// E-graph node limit.
    pub node_limit: usize,
    /// A safety net only: hitting it is reported (the result then depends on
    /// the machine's speed, so determinism is lost for that run).
    pub time_limit: Duration,
    /// The cost model the extraction minimises.
    pub cost: CostModel,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            groups: Group::DEFAULT.to_vec(),
            normal_forms: true,
            max_terms: normal::MAX_TERMS,
            iter_limit: 3,
            node_limit: 60_000,
            time_limit: Duration::from_secs(60),
            cost: CostModel::default(),
        }
    }
}

/// What the optimiser did.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// E-graph size when saturation stopped.
    pub egraph_nodes: usize,
    /// E-classes when saturation stopped.
    pub egraph_classes: usize,
    /// Iterations run.
    pub iterations: usize,
    /// Why saturation stopped.
    pub stop_reason: String,
    /// Whether the time limit (the safety net) was hit.
    pub hit_time_limit: bool,
    /// Weighted per-evaluation cost before and after.
    pub cost_before: f64,
    /// Weighted per-evaluation cost of the result.
    pub cost_after: f64,
    /// Whether the input was kept because the extraction was not cheaper.
    pub fell_back: bool,
    /// States the result was validated on.
    pub validated_cases: usize,
    /// Largest relative difference to the original seen in validation.
    pub max_rel_error: f64,
}

/// An optimised graph, its outputs named by `N` (an entry point's
/// [`crate::signature::OutputId`]s, the prepare step's coefficients).
#[derive(Clone, Debug)]
pub(crate) struct Optimized<N> {
    /// The graph.
    pub graph: Graph,
    /// The outputs, in input order.
    pub outputs: Vec<(N, Id)>,
    /// What happened.
    pub report: Report,
}

/// Why optimisation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimizeError {
    /// The optimised graph computes something else (output, case, value
    /// before and after): never emitted.
    Validation(String, usize, f64, f64),
    /// The extraction could not produce a selection.
    Extraction(String),
    /// No validation cases were given.
    NoValidationCases,
}

impl fmt::Display for OptimizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimizeError::Validation(output, case, before, after) => write!(
                f,
                "translation validation failed: output {output} differs on case {case} ({before} before, {after} after optimisation)"
            ),
            OptimizeError::Extraction(e) => write!(f, "{e}"),
            OptimizeError::NoValidationCases => write!(f, "optimisation needs validation cases"),
        }
    }
}

impl std::error::Error for OptimizeError {}

/// `roots` replaced by their polynomial normal forms where that is cheaper
/// (see [`normal`]): the graph (holding `g`'s nodes under the same ids) and
/// the new roots.
pub(crate) fn normal_forms(g: &Graph, roots: &[Id], opts: &Options) -> (Graph, Vec<Id>) {
    normal::Normalizer::new(g).max_terms(opts.max_terms).substitute(roots, roots, &opts.cost)
}

/// Per-evaluation and prepare operation counts of `roots` in `g`.
pub(crate) fn split_counts(g: &Graph, roots: &[Id]) -> (OpCounts, OpCounts) {
    let po = g.param_only();
    (dag_counts_where(g, roots, |k| !po[k]), dag_counts_where(g, roots, |k| po[k]))
}

/// Optimises the `outputs` of `graph`, validated on `cases`. The nodes of
/// `hints` (for the models: the Euler-Lagrange terms and the constraint
/// Jacobian) are replaced by their polynomial normal forms where that is
/// cheaper before the e-graph sees the graph.
pub(crate) fn optimize<N: Clone + std::fmt::Display>(
    graph: &Graph,
    outputs: &[(N, Id)],
    hints: &[Id],
    cases: &[Case],
    opts: &Options,
) -> Result<Optimized<N>, OptimizeError> {
    if cases.is_empty() {
        return Err(OptimizeError::NoValidationCases);
    }
    let roots: Vec<Id> = outputs.iter().map(|o| o.1).collect();
    let names: Vec<String> = outputs.iter().map(|o| o.0.to_string()).collect();
    let (work, pairs, work_roots) = if opts.normal_forms {
        let (staged, staged_roots) =
            normal::Normalizer::new(graph).max_terms(opts.max_terms).substitute(&roots, hints, &opts.cost);
        let (work, pairs) =
            normal::Normalizer::new(&staged).max_terms(opts.max_terms).alternatives(&staged_roots, &opts.cost);
        (work, pairs, staged_roots)
    } else {
        (graph.clone(), Vec::new(), roots.clone())
    };
    let roots_in_work = work_roots;
    let conv = convert::to_egraph(&work, &roots_in_work, &pairs);
    let runner = egg::Runner::default()
        .with_egraph(conv.egraph)
        .with_iter_limit(opts.iter_limit)
        .with_node_limit(opts.node_limit)
        .with_time_limit(opts.time_limit)
        .run(&rules::rewrites(&opts.groups));
    let stop_reason = format!("{:?}", runner.stop_reason);
    let hit_time_limit = matches!(runner.stop_reason, Some(egg::StopReason::TimeLimit(_)));
    let egraph = runner.egraph;
    let selection =
        extract::extract_dag(&egraph, egraph.find(conv.root), &opts.cost).map_err(OptimizeError::Extraction)?;
    let (extracted, new_roots) =
        convert::from_selection(&work, &egraph, &selection).map_err(OptimizeError::Extraction)?;

    // The result is the cheapest of the extraction, the graph the e-graph
    // started from, and the input: never costlier than the input.
    let weigh = |g: &Graph, r: &[Id]| opts.cost.weigh(&split_counts(g, r).0);
    let cost_before = weigh(graph, &roots);
    let candidates = [extracted.compact(&new_roots), work.compact(&roots_in_work), graph.compact(&roots)];
    let costs: Vec<f64> = candidates.iter().map(|(g, r)| weigh(g, r)).collect();
    let pick = (0..candidates.len()).min_by(|&a, &b| costs[a].total_cmp(&costs[b]).then(a.cmp(&b))).unwrap_or(2);
    let fell_back = pick == 2;
    let cost_after = costs[pick];
    let [c0, c1, c2] = candidates;
    let (result, result_roots) = [c0, c1, c2].into_iter().nth(pick).unwrap_or_else(|| graph.compact(&roots));
    let max_rel_error = validate::validate((graph, &roots), (&result, &result_roots), &names, cases)
        .map_err(|m| OptimizeError::Validation(m.output, m.case, m.original, m.optimized))?;
    Ok(Optimized {
        outputs: outputs.iter().map(|o| o.0.clone()).zip(result_roots).collect(),
        report: Report {
            egraph_nodes: egraph.total_number_of_nodes(),
            egraph_classes: egraph.number_of_classes(),
            iterations: runner.iterations.len(),
            stop_reason,
            hit_time_limit,
            cost_before,
            cost_after,
            fell_back,
            validated_cases: cases.len(),
            max_rel_error,
        },
        graph: result,
    })
}
