//! Graph <-> e-graph: every output becomes a child of one `root` e-node, so
//! that the outputs share work; parameter-only subgraphs enter as opaque
//! coefficient leaves; and the extracted selection becomes a graph again.

use super::analysis::ConstFold;
use super::extract::Selection;
use super::language::{Constant, Leaf, Math};
use crate::graph::{Graph, Id as GId, Node};
use egg::{EGraph, Id, Symbol};

/// An e-graph built from a graph, with the e-class of every converted node.
pub struct Converted {
    /// The e-graph.
    pub egraph: EGraph<Math, ConstFold>,
    /// The root e-class.
    pub root: Id,
}

/// Adds the nodes of `g` reachable from `roots` and from the targets of
/// `equal`, unions each pair of `equal`, and adds a root over `roots`.
pub fn to_egraph(g: &Graph, roots: &[GId], equal: &[(GId, GId)]) -> Converted {
    let mut all: Vec<GId> = roots.to_vec();
    all.extend(equal.iter().flat_map(|&(a, b)| [a, b]));
    let live = g.reachable(&all);
    let param_only = g.param_only();
    let mut egraph = EGraph::<Math, ConstFold>::default();
    let mut class_of: Vec<Option<Id>> = vec![None; g.len()];
    for k in 0..g.len() {
        if !live[k] {
            continue;
        }
        let node = g.nodes()[k];
        let c = |x: GId| class_of[x.index()].expect("children come first");
        let enode = match node {
            Node::Const(bits) => Math::Num(Constant::new(f64::from_bits(bits))),
            Node::Input(i) => Math::Leaf(Leaf::Input(Symbol::from(&g.inputs()[i as usize]))),
            Node::Param(i) => Math::Leaf(Leaf::Param(Symbol::from(&g.params()[i as usize]))),
            _ if param_only[k] => Math::Leaf(Leaf::Coef(k as u32)),
            Node::Unary(op, a) => Math::Op1(op, [c(a)]),
            Node::Binary(op, a, b) => Math::Op2(op, [c(a), c(b)]),
            Node::Powi(a, n) => {
                let e = egraph.add(Math::Num(Constant::new(n as f64)));
                Math::Pow([c(a), e])
            }
        };
        class_of[k] = Some(egraph.add(enode));
    }
    for &(a, b) in equal {
        if let (Some(x), Some(y)) = (class_of[a.index()], class_of[b.index()]) {
            egraph.union(x, y);
        }
    }
    let root_children: Vec<Id> = roots.iter().map(|r| class_of[r.index()].expect("root converted")).collect();
    let root = egraph.add(Math::Root(root_children.into_boxed_slice()));
    egraph.rebuild();
    Converted { egraph, root }
}

/// The graph of an extracted selection: the same inputs and parameters as
/// `source` (whose parameter-only nodes the coefficient leaves name), and
/// the ids of the root's children, in order.
pub fn from_selection(
    source: &Graph,
    egraph: &EGraph<Math, ConstFold>,
    sel: &Selection,
) -> Result<(Graph, Vec<GId>), String> {
    let mut g = Graph::new();
    for n in source.inputs() {
        g.input(n);
    }
    for n in source.params() {
        g.param(n);
    }
    let mut copied: Vec<Option<GId>> = vec![None; source.len()];
    let mut built: std::collections::HashMap<Id, GId> = std::collections::HashMap::new();
    let mut outputs = Vec::new();
    for (class, node) in &sel.order {
        let ch = |i: &Id| built.get(&egraph.find(*i)).copied().ok_or("extraction: child missing");
        let id = match node {
            Math::Num(k) => g.constant(k.value()),
            Math::Leaf(leaf) => match leaf {
                Leaf::Input(n) => g.input(n.as_str()),
                Leaf::Param(n) => g.param(n.as_str()),
                Leaf::Coef(k) => copy_into(source, &mut g, &mut copied, GId(*k)),
            },
            Math::Op1(op, [a]) => g.intern(Node::Unary(*op, ch(a)?)),
            Math::Op2(op, [a, b]) => g.intern(Node::Binary(*op, ch(a)?, ch(b)?)),
            Math::Pow([a, e]) => {
                let n = egraph[*e].data.constant.ok_or("extraction: pow without a constant exponent")?;
                let a = ch(a)?;
                g.powi(a, n as i32)
            }
            Math::Root(children) => {
                outputs = children.iter().map(&ch).collect::<Result<Vec<_>, _>>()?;
                continue;
            }
        };
        built.insert(egraph.find(*class), id);
    }
    Ok((g, outputs))
}

/// Copies node `id` of `source` (a parameter-only subgraph) into `g`.
fn copy_into(source: &Graph, g: &mut Graph, copied: &mut Vec<Option<GId>>, id: GId) -> GId {
    if let Some(c) = copied[id.index()] {
        return c;
    }
    let node = source.node(id);
    let new = match node {
        Node::Const(_) => g.intern(node),
        Node::Input(k) => g.input(&source.inputs()[k as usize]),
        Node::Param(k) => g.param(&source.params()[k as usize]),
        _ => {
            let m = node.map_children(|c| copy_into(source, g, copied, c));
            g.intern(m)
        }
    };
    copied[id.index()] = Some(new);
    new
}
