//! Operation counts of a graph: per kind, as a DAG (each shared node once) and
//! as a tree (every use counted).

use crate::graph::{Graph, Id, Node};
use std::fmt;

/// Counts by kind, in the columns of the paper's Table 6 plus the others.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OpCounts {
    /// Additions.
    pub add: u64,
    /// Subtractions.
    pub sub: u64,
    /// Multiplications (an integer power `x^n` counts as `|n| - 1`).
    pub mul: u64,
    /// Divisions (a negative power adds one).
    pub div: u64,
    /// Negations.
    pub neg: u64,
    /// Sines.
    pub sin: u64,
    /// Cosines.
    pub cos: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Arc sines.
    pub asin: u64,
    /// Arc cosines.
    pub acos: u64,
    /// Two-argument arc tangents.
    pub atan2: u64,
}

impl OpCounts {
    /// sqrt, asin, acos and atan2: the operations outside Table 6's columns.
    pub fn other(&self) -> u64 {
        self.sqrt + self.asin + self.acos + self.atan2
    }

    /// Every operation.
    pub fn total(&self) -> u64 {
        self.add + self.sub + self.mul + self.div + self.neg + self.sin + self.cos + self.other()
    }

    /// The counts of one node (zero for leaves).
    pub fn of_node(node: &Node) -> OpCounts {
        let mut c = OpCounts::default();
        match *node {
            Node::Const(_) | Node::Input(_) | Node::Param(_) => {}
            Node::Add(..) => c.add = 1,
            Node::Sub(..) => c.sub = 1,
            Node::Mul(..) => c.mul = 1,
            Node::Div(..) => c.div = 1,
            Node::Neg(_) => c.neg = 1,
            Node::Powi(_, n) => {
                c.mul = u64::from(n.unsigned_abs()) - 1;
                c.div = u64::from(n < 0);
            }
            Node::Sqrt(_) => c.sqrt = 1,
            Node::Sin(_) => c.sin = 1,
            Node::Cos(_) => c.cos = 1,
            Node::Asin(_) => c.asin = 1,
            Node::Acos(_) => c.acos = 1,
            Node::Atan2(..) => c.atan2 = 1,
        }
        c
    }

    /// `self + k * other`, saturating.
    pub fn add_scaled(&mut self, o: &OpCounts, k: u64) {
        let f = |a: &mut u64, b: u64| *a = a.saturating_add(b.saturating_mul(k));
        f(&mut self.add, o.add);
        f(&mut self.sub, o.sub);
        f(&mut self.mul, o.mul);
        f(&mut self.div, o.div);
        f(&mut self.neg, o.neg);
        f(&mut self.sin, o.sin);
        f(&mut self.cos, o.cos);
        f(&mut self.sqrt, o.sqrt);
        f(&mut self.asin, o.asin);
        f(&mut self.acos, o.acos);
        f(&mut self.atan2, o.atan2);
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} +, {} -, {} *, {} /, {} neg, {} sin, {} cos, {} other ({} in all)",
            self.add,
            self.sub,
            self.mul,
            self.div,
            self.neg,
            self.sin,
            self.cos,
            self.other(),
            self.total()
        )
    }
}

/// Counts of the nodes reachable from `roots`, each once, restricted to the
/// nodes for which `keep` holds.
pub fn dag_counts_where(g: &Graph, roots: &[Id], keep: impl Fn(usize) -> bool) -> OpCounts {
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
pub fn dag_counts(g: &Graph, roots: &[Id]) -> OpCounts {
    dag_counts_where(g, roots, |_| true)
}

/// Counts of the expression trees of `roots`: every use of a shared node
/// counts again (saturating at `u64::MAX`).
pub fn tree_counts(g: &Graph, roots: &[Id]) -> OpCounts {
    tree_counts_where(g, roots, |_| true)
}

/// Tree counts restricted to the nodes for which `keep` holds.
pub fn tree_counts_where(g: &Graph, roots: &[Id], keep: impl Fn(usize) -> bool) -> OpCounts {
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
        assert_eq!((tree.sin, tree.total()), (2, 4));
        let p = g.powi(x, -3);
        let pc = dag_counts(&g, &[p]);
        assert_eq!((pc.mul, pc.div), (2, 1));
    }
}
