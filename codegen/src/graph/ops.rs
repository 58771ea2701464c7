//! Operation counts of a graph: per kind, as a DAG (each shared node once) and
//! as a tree (every use counted).

use crate::graph::op::Op;
use crate::graph::{Graph, Id, Node};
use std::fmt;
use std::ops::{Index, IndexMut};

/// Counts by operator, one column per row of the operator table ([`Op`]).
///
/// ```
/// use delta_codegen::{op::Op, ops::OpCounts};
/// let mut c = OpCounts::default();
/// c[Op::Mul] += 3;
/// c[Op::Sqrt] += 1;
/// assert_eq!((c.total(), c.other()), (4, 1));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OpCounts([u64; Op::COUNT]);

impl Index<Op> for OpCounts {
    type Output = u64;
    fn index(&self, op: Op) -> &u64 {
        &self.0[op.index()]
    }
}

impl IndexMut<Op> for OpCounts {
    fn index_mut(&mut self, op: Op) -> &mut u64 {
        &mut self.0[op.index()]
    }
}

impl OpCounts {
    /// `(operator, count)` in table order.
    pub fn iter(&self) -> impl Iterator<Item = (Op, u64)> + '_ {
        Op::ALL.into_iter().map(|op| (op, self[op]))
    }

    /// The operations outside Table 6's columns (sqrt, asin, acos, atan2).
    pub fn other(&self) -> u64 {
        self.iter().filter(|(op, _)| !op.in_table6()).map(|(_, n)| n).sum()
    }

    /// Every operation.
    pub fn total(&self) -> u64 {
        self.0.iter().sum()
    }

    /// The counts of one node (zero for leaves).
    pub(crate) fn of_node(node: &Node) -> OpCounts {
        let mut c = OpCounts::default();
        match *node {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => {}
            Node::Unary(op, _) | Node::Binary(op, ..) => c[op] = 1,
            Node::Powi(_, n) => {
                c[Op::Mul] = u64::from(n.unsigned_abs()) - 1;
                c[Op::Div] = u64::from(n < 0);
            }
        }
        c
    }

    /// `self + k * other`, saturating.
    pub fn add_scaled(&mut self, o: &OpCounts, k: u64) {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a = a.saturating_add(b.saturating_mul(k));
        }
    }

    /// `self - other` per operator, saturating at zero.
    pub fn minus(&self, o: &OpCounts) -> OpCounts {
        OpCounts(std::array::from_fn(|k| self.0[k].saturating_sub(o.0[k])))
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for op in Op::ALL.into_iter().filter(|op| op.in_table6()) {
            write!(f, "{} {}, ", self[op], op.name())?;
        }
        write!(f, "{} other ({} in all)", self.other(), self.total())
    }
}

/// Counts of the nodes reachable from `roots`, each once, restricted to the
/// nodes for which `keep` holds.
pub(crate) fn dag_counts_where(g: &Graph, roots: &[Id], keep: impl Fn(usize) -> bool) -> OpCounts {
    let live = g.reachable(roots);
    let mut c = OpCounts::default();
    for (k, node) in g.nodes().iter().enumerate() {
        if live[k] && keep(k) {
            c.add_scaled(&OpCounts::of_node(node), 1);
        }
    }
    c
}

/// Counts of the nodes reachable from `roots`, each once.
pub(crate) fn dag_counts(g: &Graph, roots: &[Id]) -> OpCounts {
    dag_counts_where(g, roots, |_| true)
}

/// Counts of the expression trees of `roots`: every use of a shared node
/// counts again (saturating at `u64::MAX`).
#[cfg(test)]
pub(crate) fn tree_counts(g: &Graph, roots: &[Id]) -> OpCounts {
    tree_counts_where(g, roots, |_| true)
}

/// Tree counts restricted to the nodes for which `keep` holds.
pub(crate) fn tree_counts_where(g: &Graph, roots: &[Id], keep: impl Fn(usize) -> bool) -> OpCounts {
    // uses[k]: how many times node k occurs in the unfolded trees.
    let mut uses = vec![0u64; g.len()];
    for r in roots {
        uses[r.index()] = uses[r.index()].saturating_add(1);
    }
    let mut c = OpCounts::default();
    for k in (0..g.len()).rev() {
        if uses[k] == 0 {
            continue;
        }
        let node = g.nodes()[k];
        if keep(k) {
            c.add_scaled(&OpCounts::of_node(&node), uses[k]);
        }
        for ch in node.children() {
            uses[ch.index()] = uses[ch.index()].saturating_add(uses[k]);
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dag_counts_shared_nodes_once_and_trees_every_use() {
        let mut g = Graph::new();
        let (x, y) = (g.input("x"), g.input("y"));
        let s = g.sin(x);
        let a = g.mul(s, y);
        let b = g.add(s, a); // sin(x) used twice
        assert_eq!(dag_counts(&g, &[b]).total(), 3);
        let tree = tree_counts(&g, &[b]);
        assert_eq!((tree[Op::Sin], tree.total()), (2, 4));
        let p = g.powi(x, -3);
        let pc = dag_counts(&g, &[p]);
        assert_eq!((pc[Op::Mul], pc[Op::Div]), (2, 1));
    }
}
