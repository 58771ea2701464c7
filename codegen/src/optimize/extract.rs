//! DAG-aware extraction: choose one e-node per e-class so that the selected
//! DAG is cheap, counting each shared class once.
//!
//! egg's `Extractor` minimises the cost of each class's *tree*, which counts
//! a shared subexpression once per use and so undervalues sharing. This is a
//! deterministic greedy DAG extractor in the style of extraction-gym's
//! faster-greedy-dag: every candidate's cost is the cost of the *set* of
//! classes it needs (the union of its children's sets plus itself), so a
//! class used twice is paid for once. Classes are visited in id order and
//! only strict improvements replace a choice, which makes the result repeat
//! exactly. The selection is checked to be complete and acyclic.

use super::analysis::ConstFold;
use super::cost::CostModel;
use super::language::Math;
use egg::{EGraph, Id, Language};
use std::collections::{BTreeSet, HashMap};
use std::rc::Rc;

/// Parameter-only classes move to `prepare`; this weight makes them nearly
/// free, so that they never trade against per-evaluation work, yet the
/// cheaper of two prepare forms still wins.
const PREPARE_WEIGHT: f64 = 1e-6;

/// The chosen e-node of every class the root needs, in dependency order
/// (children before parents).
#[derive(Clone, Debug)]
pub struct Selection {
    /// `(class, node)`, children first; the last entry is the root.
    pub order: Vec<(Id, Math)>,
}

#[derive(Clone, Debug)]
struct Best {
    total: f64,
    /// Sorted `(class index, own cost)` of every class in the sub-DAG.
    set: Rc<Vec<(u32, f64)>>,
    node: usize,
}

/// Extracts the DAG below `root`. Fails when a class has no acyclic choice.
pub fn extract_dag(egraph: &EGraph<Math, ConstFold>, root: Id, cost: &CostModel) -> Result<Selection, String> {
    let mut ids: Vec<Id> = egraph.classes().map(|c| c.id).collect();
    ids.sort();
    let index: HashMap<Id, u32> = ids.iter().enumerate().map(|(k, &id)| (id, k as u32)).collect();
    let nodes: Vec<Vec<Math>> = ids.iter().map(|&id| egraph[id].nodes.clone()).collect();
    let free: Vec<bool> = ids.iter().map(|&id| egraph[id].data.param_only).collect();

    let mut parents: Vec<Vec<u32>> = vec![Vec::new(); ids.len()];
    for (k, ns) in nodes.iter().enumerate() {
        for n in ns {
            for ch in n.children() {
                let c = index[&egraph.find(*ch)] as usize;
                if !parents[c].contains(&(k as u32)) {
                    parents[c].push(k as u32);
                }
            }
        }
    }

    let own_cost = |k: usize, n: &Math| -> f64 {
        let exponent = match n {
            Math::Pow([_, e]) => egraph[*e].data.constant,
            _ => None,
        };
        let c = cost.node(n, exponent);
        if free[k] {
            c * PREPARE_WEIGHT
        } else {
            c
        }
    };

    let mut best: Vec<Option<Best>> = vec![None; ids.len()];
    // Worklist of classes to (re)evaluate, lowest index first.
    let mut pending: BTreeSet<u32> = (0..ids.len() as u32).collect();
    let mut rounds = 0usize;
    let max_rounds = 50 * ids.len().max(1);
    while let Some(k) = pending.pop_first() {
        rounds += 1;
        if rounds > max_rounds {
            break;
        }
        let k = k as usize;
        let mut improved = false;
        for (ni, n) in nodes[k].iter().enumerate() {
            let children: Vec<usize> = n.children().iter().map(|c| index[&egraph.find(*c)] as usize).collect();
            if children.iter().any(|&c| best[c].is_none() || c == k) {
                continue;
            }
            let mut merged: Vec<(u32, f64)> = Vec::new();
            for &c in &children {
                if let Some(b) = &best[c] {
                    merged = union(&merged, &b.set);
                }
            }
            if merged.binary_search_by_key(&(k as u32), |e| e.0).is_ok() {
                continue; // the candidate needs its own class: a cycle
            }
            merged = union(&merged, &[(k as u32, own_cost(k, n))]);
            // Summed in class order, as every candidate's, so that equal
            // sets give equal totals bit for bit.
            let total: f64 = merged.iter().map(|e| e.1).sum();
            let better = match &best[k] {
                None => true,
                Some(b) => total < b.total - 1e-12,
            };
            if better {
                best[k] = Some(Best { total, set: Rc::new(merged), node: ni });
                improved = true;
            }
        }
        if improved {
            pending.extend(parents[k].iter().copied());
        }
    }

    let root_k = index[&egraph.find(root)] as usize;
    let child_classes = |k: usize, ni: usize| -> Vec<usize> {
        nodes[k][ni].children().iter().map(|c| index[&egraph.find(*c)] as usize).collect()
    };
    let mut choice: Vec<Option<usize>> = best.iter().map(|b| b.as_ref().map(|b| b.node)).collect();
    let Some(mut current) = walk(root_k, &choice, &child_classes).map(|o| total_cost(&o, &choice, &nodes, &own_cost))
    else {
        return Err(format!("extraction: the root (class {root}) has no acyclic choice"));
    };

    // Local search: the greedy choice of each class ignores what its
    // siblings share, so try every alternative of every selected class
    // against the exact cost of the whole DAG, keeping strict improvements.
    for _pass in 0..4 {
        let mut improved = false;
        let Some(reach) = walk(root_k, &choice, &child_classes) else { break };
        for &k in &reach {
            if nodes[k].len() < 2 {
                continue;
            }
            for ni in 0..nodes[k].len() {
                if Some(ni) == choice[k] || child_classes(k, ni).iter().any(|&c| choice[c].is_none()) {
                    continue;
                }
                let old = choice[k];
                choice[k] = Some(ni);
                match walk(root_k, &choice, &child_classes).map(|o| total_cost(&o, &choice, &nodes, &own_cost)) {
                    Some(c) if c < current - 1e-9 => {
                        current = c;
                        improved = true;
                    }
                    _ => choice[k] = old,
                }
            }
        }
        if !improved {
            break;
        }
    }

    let order_k = walk(root_k, &choice, &child_classes).ok_or("extraction: the selection has a cycle")?;
    let order: Vec<(Id, Math)> = order_k.iter().map(|&k| (ids[k], nodes[k][choice[k].unwrap_or(0)].clone())).collect();
    Ok(Selection { order })
}

/// The union of two class sets sorted by class, in one linear merge; a
/// class in both takes `b`'s cost (the later child's, as inserting `b`'s
/// entries into `a` one by one would).
fn union(a: &[(u32, f64)], b: &[(u32, f64)]) -> Vec<(u32, f64)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                out.push(b[j]);
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// The classes below `root` under `choice`, children first; `None` when a
/// class has no choice or the choices form a cycle.
fn walk(root: usize, choice: &[Option<usize>], children: &dyn Fn(usize, usize) -> Vec<usize>) -> Option<Vec<usize>> {
    let mut order = Vec::new();
    let mut state = vec![0u8; choice.len()]; // 0 unvisited, 1 on the path, 2 done
    let mut stack: Vec<(usize, bool)> = vec![(root, false)];
    while let Some((k, expanded)) = stack.pop() {
        if expanded {
            state[k] = 2;
            order.push(k);
            continue;
        }
        match state[k] {
            2 => continue,
            1 => return None,
            _ => {}
        }
        let ni = choice[k]?;
        state[k] = 1;
        stack.push((k, true));
        for c in children(k, ni).into_iter().rev() {
            match state[c] {
                1 => return None,
                0 => stack.push((c, false)),
                _ => {}
            }
        }
    }
    Some(order)
}

fn total_cost(
    order: &[usize],
    choice: &[Option<usize>],
    nodes: &[Vec<Math>],
    own: &dyn Fn(usize, &Math) -> f64,
) -> f64 {
    order.iter().map(|&k| own(k, &nodes[k][choice[k].unwrap_or(0)])).sum()
}
