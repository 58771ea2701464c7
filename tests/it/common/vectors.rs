//! The reference vectors of `tests/data/reference_vectors.json` (Pinocchio).

use delta_runtime::{MixedState, Params};
use serde_json::Value;

/// One reference entry.
pub struct Vector {
    pub id: u64,
    pub kind: String,
    pub params: Params,
    /// Reachable entries: the state, the external force and the torques
    /// (`tau_s`, `tau_f`, `tau_fp`).
    pub reachable: Option<Reachable>,
    /// Unreachable entries: the pose given, Cartesian or joint.
    pub x: Option<[f64; 3]>,
    pub th: Option<[f64; 3]>,
}

pub struct Reachable {
    pub state: MixedState<f64>,
    pub h_ext: Option<[f64; 3]>,
    pub tau_s: [f64; 3],
    pub tau_f: [f64; 3],
    pub tau_fp: [f64; 3],
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("3-vector");
    std::array::from_fn(|k| a[k].as_f64().expect("number"))
}

fn params(v: &Value) -> Params {
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("param {k}"));
    Params {
        r_f: f("r_f"),
        r_e: f("r_e"),
        l1: f("l1"),
        l2: f("l2"),
        a1: f("a1"),
        a2: f("a2"),
        m0: f("m0"),
        m1: f("m1"),
        m2: f("m2"),
        i1: f("I1"),
        i2: f("I2"),
        i3: f("I3"),
        kr: f("kr"),
        m_p: f("m_p"),
        g: f("g"),
        ..Params::d3_1200()
    }
}

/// The path of the file, in the repository's test data.
pub fn path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference_vectors.json")
}

/// Every entry of the file.
pub fn load() -> Vec<Vector> {
    let text = std::fs::read_to_string(path()).unwrap_or_else(|e| panic!("{}: {e}", path().display()));
    let doc: Value = serde_json::from_str(&text).expect("vectors.json parses");
    let sets = &doc["param_sets"];
    doc["vectors"]
        .as_array()
        .expect("vectors")
        .iter()
        .map(|v| {
            let params = params(&sets[v["params"].as_str().expect("params name")]);
            let reachable = v["reachable"].as_bool().expect("reachable").then(|| Reachable {
                state: MixedState {
                    x: v3(&v["x"]),
                    xd: v3(&v["xd"]),
                    xdd: v3(&v["xdd"]),
                    th: v3(&v["th"]),
                    thd: v3(&v["thd"]),
                    thdd: v3(&v["thdd"]),
                },
                h_ext: v.get("h_ext").map(v3),
                tau_s: v3(&v["tau_s"]),
                tau_f: v3(&v["tau_f"]),
                tau_fp: v3(&v["tau_fp"]),
            });
            Vector {
                id: v["id"].as_u64().expect("id"),
                kind: v["kind"].as_str().unwrap_or("").to_owned(),
                params,
                reachable,
                x: v.get("x").map(v3),
                th: v.get("th").map(v3),
            }
        })
        .collect()
}
