//! The size of each model's derivation: graph nodes and operation counts as
//! a hash-consed DAG and as trees. Printed for the record (`--nocapture`),
//! and checked for what hash-consing must achieve.

use delta_codegen::models::{build, Model};
use delta_codegen::op::Op;
use delta_codegen::ops::{dag_counts, tree_counts};

#[test]
fn graph_sizes_of_each_model() {
    for model in Model::ALL {
        let m = build(model, false);
        let roots: Vec<_> = m.dynamics.tau.to_vec();
        let dag = dag_counts(&m.graph, &roots);
        let tree = tree_counts(&m.graph, &roots);
        println!("{model}: {} nodes; DAG {}; tree {}", m.graph.len(), dag, tree);
        assert!(dag.total() < tree.total(), "{model}: sharing must make the DAG smaller than the tree");
        // Each model needs exactly the three sines and cosines of the joint angles.
        assert_eq!((dag[Op::Sin], dag[Op::Cos]), (3, 3), "{model}");
        // Only the rates of M_fp's passive angles enter the Lagrangian, so the
        // angles themselves drop out; the rate of asin(u_t) leaves one square
        // root per arm.
        assert_eq!(dag[Op::Asin] + dag[Op::Acos] + dag[Op::Atan2], 0, "{model}");
        assert_eq!(dag[Op::Sqrt], if model == Model::PaperForm { 3 } else { 0 }, "{model}");
    }
}
