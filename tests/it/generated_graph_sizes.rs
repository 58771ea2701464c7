//! The size of each model's derivation: graph nodes and operation counts as
//! a hash-consed DAG and as trees. Printed for the record (`--nocapture`),
//! and checked for what hash-consing must achieve.

use delta_codegen::op::Op;
use delta_codegen::pipeline;
use delta_codegen::Model;

#[test]
fn graph_sizes_of_each_model() {
    for model in Model::ALL {
        let d = pipeline::derived(model).unwrap();
        let (tree, dag) = d.counts("tau_mixed").unwrap();
        let nodes = d.graph_len("tau_mixed").unwrap();
        let (dag_all, tree_all) =
            (dag.per_eval.total() + dag.prepare.total(), tree.per_eval.total() + tree.prepare.total());
        println!(
            "{model}: {nodes} nodes; DAG {} (+{} prepare); tree {}",
            dag.per_eval,
            dag.prepare.total(),
            tree.per_eval
        );
        assert!(dag_all < tree_all, "{model}: sharing must make the DAG smaller than the tree");
        let dag = dag.per_eval;
        // Each model needs exactly the three sines and cosines of the joint angles.
        assert_eq!((dag[Op::Sin], dag[Op::Cos]), (3, 3), "{model}");
        // M_fp's passive angles enter through their rates only, written in
        // their rational form on the manifold (codegen derive::paper): no
        // inverse trigonometric function and no square root is left.
        assert_eq!(dag[Op::Asin] + dag[Op::Acos] + dag[Op::Atan2], 0, "{model}");
        assert_eq!(dag[Op::Sqrt], 0, "{model}");
    }
}
