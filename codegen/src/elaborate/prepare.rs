//! The `prepare` step shared by every entry point of a model: the
//! parameter-only coefficients, each distinct one stored once, computed by
//! code that went through the optimiser like the rest.
//!
//! The optimiser treats parameter-only nodes as free (they are `prepare`'s
//! business), so here the parameters are turned into inputs of a graph of
//! their own, optimised and validated on parameter sets, and turned back.

use super::{block, Block};
use crate::graph::ops::{dag_counts, OpCounts};
use crate::graph::{Graph, Id, Node};
use crate::optimize::{optimize, Case, Options};
use crate::signature::{param_index, OutputId, PARAMS};
use std::collections::HashMap;

/// One parameter set: a value per entry of [`PARAMS`], in its order.
pub type Robot = [f64; PARAMS.len()];

/// The shared prepare step.
pub struct Shared {
    /// Computes the results `k0, k1, ...`, one per slot.
    pub block: Block,
    /// Its operations.
    pub counts: OpCounts,
    /// For each part, the slot of each of its coefficients.
    pub slots: Vec<Vec<usize>>,
    /// The number of slots.
    pub len: usize,
}

/// Which kind of leaf the parameters and inputs of a copy become.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Leaves {
    /// Inputs: the optimiser then works on the parameter-only code.
    Inputs,
    /// Parameters: back to what `prepare` reads.
    Params,
}

/// Copies `id` of `src` into `dst`, every parameter and input becoming a leaf
/// of kind `leaves` with the same name: through the folding constructors on
/// the way to the optimiser, node for node on the way back from it.
fn copy(src: &Graph, id: Id, dst: &mut Graph, leaves: Leaves, memo: &mut HashMap<Id, Id>) -> Id {
    if let Some(&c) = memo.get(&id) {
        return c;
    }
    let leaf = |dst: &mut Graph, name: &str| match leaves {
        Leaves::Inputs => dst.input(name),
        Leaves::Params => dst.param(name),
    };
    let new = match src.node(id) {
        Node::Const(bits) => dst.constant(f64::from_bits(bits)),
        Node::Param(k) => leaf(dst, &src.params()[k as usize]),
        Node::Input(k) => leaf(dst, &src.inputs()[k as usize]),
        node => {
            let m = node.map_children(|c| copy(src, c, dst, leaves, memo));
            match leaves {
                Leaves::Inputs => dst.rebuild(m),
                Leaves::Params => dst.intern(m),
            }
        }
    };
    memo.insert(id, new);
    new
}

/// Parameter sets for validating the prepare step: the validation
/// `robots` (each a value per entry of [`PARAMS`]), and each of them with
/// every parameter scaled by a fixed factor.
fn cases(joint: &Graph, robots: &[Robot]) -> Result<Vec<Case>, String> {
    let slots: Vec<usize> = joint.inputs().iter().map(|n| param_index(n)).collect::<Result<_, _>>()?;
    let mut sets = Vec::new();
    for (r, &robot) in robots.iter().enumerate() {
        sets.push(robot);
        for (s, factor) in [0.9, 1.1, 1.3].into_iter().enumerate() {
            let mut p = robot;
            for (k, v) in p.iter_mut().enumerate() {
                // Different factors per parameter, so that no two move together.
                *v *= factor + 0.01 * ((k + 3 * s + 7 * r) % 5) as f64;
            }
            sets.push(p);
        }
    }
    Ok(sets.into_iter().map(|p| Case { inputs: slots.iter().map(|&k| p[k]).collect(), params: Vec::new() }).collect())
}

/// The prepare step of `parts` (each a graph and its coefficients' nodes),
/// optimised with `opts` and validated on `robots` and variations of them.
pub fn shared(parts: &[(&Graph, &[Id])], robots: &[Robot], opts: &Options) -> Result<Shared, String> {
    let mut joint = Graph::new();
    let mut roots: Vec<Id> = Vec::new();
    let mut root_of: Vec<Vec<Id>> = Vec::new();
    for (g, coefficients) in parts {
        let mut memo = HashMap::new();
        let ids: Vec<Id> = coefficients.iter().map(|&c| copy(g, c, &mut joint, Leaves::Inputs, &mut memo)).collect();
        for &id in &ids {
            if !roots.contains(&id) {
                roots.push(id);
            }
        }
        root_of.push(ids);
    }
    if roots.is_empty() {
        let slots = parts.iter().map(|_| Vec::new()).collect();
        return Ok(Shared { block: Block::default(), counts: OpCounts::default(), slots, len: 0 });
    }
    let names: Vec<(OutputId, Id)> = roots.iter().enumerate().map(|(i, &r)| (OutputId::Coef(i as u32), r)).collect();
    let optimized =
        optimize(&joint, &names, &[], &cases(&joint, robots)?, opts).map_err(|e| format!("prepare: {e}"))?;
    // Back from inputs to parameters, in the order of PARAMS.
    let mut g = Graph::new();
    for p in PARAMS {
        g.param(p.name);
    }
    let mut memo: HashMap<Id, Id> = HashMap::new();
    let mut back = |id: Id, g: &mut Graph| -> Id { copy(&optimized.graph, id, g, Leaves::Params, &mut memo) };
    let final_roots: Vec<Id> = optimized.outputs.iter().map(|o| back(o.1, &mut g)).collect();
    // Coefficients the optimiser made equal share a slot too.
    let mut distinct: Vec<Id> = Vec::new();
    let slot_of_root: Vec<usize> = final_roots
        .iter()
        .map(|r| {
            distinct.iter().position(|d| d == r).unwrap_or_else(|| {
                distinct.push(*r);
                distinct.len() - 1
            })
        })
        .collect();
    let slots = root_of
        .iter()
        .map(|ids| {
            ids.iter()
                .map(|id| {
                    roots.iter().position(|r| r == id).map(|k| slot_of_root[k]).ok_or("prepare: lost a coefficient")
                })
                .collect::<Result<Vec<usize>, &str>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Shared { block: block(&g, &distinct), counts: dag_counts(&g, &distinct), slots, len: distinct.len() })
}
