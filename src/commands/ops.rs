//! `delta ops`: operation counts per evaluation at each stage of the
//! generator, in the layout of the paper's Table 6, with the hand-derived
//! runtime counted by the counting scalar.

use crate::cli::{EntryArg, OpsArgs};
use delta_codegen::emit::checks::CheckCounts;
use delta_codegen::op::Op;
use delta_codegen::ops::OpCounts;
use delta_codegen::optimize::{cost::CostModel, Options};
use delta_codegen::pipeline;
use delta_codegen::signature::Form;
use delta_codegen::Model;
use delta_runtime::count::{measure, Counted};
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::{ForwardDynamics, Full, InverseDynamics, JointState, MixedState, Params, Regressor, Simplified};
use serde_json::{json, Value};
use std::process::ExitCode;

/// One row: per-evaluation counts and the parameter-only (prepare) total.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stage {
    /// Per-evaluation operations.
    pub per_eval: OpCounts,
    /// Operations that depend on parameters only (computed once per robot).
    pub prepare: u64,
}

impl Stage {
    fn weighted(&self) -> f64 {
        CostModel::default().weigh(&self.per_eval)
    }

    fn json(&self) -> Value {
        let c = &self.per_eval;
        let mut obj = serde_json::Map::new();
        for (op, n) in c.iter().filter(|(op, _)| op.in_table6()) {
            obj.insert(op.column().into(), n.into());
        }
        obj.insert("other".into(), c.other().into());
        obj.insert("total".into(), c.total().into());
        obj.insert("prepare".into(), self.prepare.into());
        obj.insert("weighted".into(), self.weighted().into());
        Value::Object(obj)
    }
}

/// The entry point `delta ops` counts: inverse dynamics in a form, or one
/// of the joint-space entry points of forward dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    /// `tau_<form>`.
    Inverse(Form),
    /// `forward_joint`.
    Forward,
    /// `mass_joint`.
    Mass,
    /// `energy_joint`.
    Energy,
    /// `regressor_<form>` (joint or mixed).
    Regressor(Form),
}

impl Entry {
    /// The generator's name of the entry point.
    pub fn name(self) -> String {
        match self {
            Entry::Inverse(form) => format!("tau_{}", form.name()),
            Entry::Forward => "forward_joint".into(),
            Entry::Mass => "mass_joint".into(),
            Entry::Energy => "energy_joint".into(),
            Entry::Regressor(form) => format!("regressor_{}", form.name()),
        }
    }
}

/// The counts of every stage of `model`'s entry point `entry`: tree, DAG,
/// after the e-graph, and the hand-derived runtime (M_s and M_f inverse
/// dynamics only).
pub fn stages(model: Model, entry: Entry) -> Result<Vec<(&'static str, Option<Stage>)>, String> {
    let derived = pipeline::derived(model).map_err(|e| e.to_string())?;
    let optimized = pipeline::optimized(model, &Options::default()).map_err(|e| e.to_string())?;
    let c = pipeline::stage_counts(&derived, &optimized, &entry.name()).map_err(|e| e.to_string())?;
    let stage = |c: pipeline::Counts| Some(Stage { per_eval: c.per_eval, prepare: c.prepare.total() });
    let emitted = emitted_stage(model, entry);
    let runtime = match entry {
        Entry::Inverse(form) => runtime_stage(model, form),
        _ => None,
    };
    Ok(vec![
        ("tree", stage(c.tree)),
        ("dag", stage(c.dag)),
        ("egraph", stage(c.optimized)),
        ("runtime", runtime),
        ("egraph_with_checks", stage(c.with_checks)),
        ("emitted_counted", emitted),
        ("emitted_trig_expanded", emitted.map(expand_trig)),
    ])
}

/// The comparisons of the emitted entry point (check, then compute): the
/// input bounds, the guards and the domain checks of its plan.
pub fn checks(model: Model, entry: Entry) -> Result<CheckCounts, String> {
    let optimized = pipeline::optimized(model, &Options::default()).map_err(|e| e.to_string())?;
    let program = optimized.elaborate(None).map_err(|e| e.to_string())?;
    let name = entry.name();
    let e = program.entries.iter().find(|e| e.signature.name == name).ok_or(format!("no entry point {name}"))?;
    delta_codegen::emit::checks::counts(&e.program, &e.signature)
}

/// `stage` with every sine and cosine pair replaced by one call of the
/// polynomial kernel's own operations, as the code generated with `--trig
/// poly` computes them (one call per angle): the cost that the Table 6
/// convention (sin and cos one each) hides.
pub fn expand_trig(stage: Stage) -> Stage {
    let mut per_eval = stage.per_eval;
    let calls = per_eval[Op::Sin].max(per_eval[Op::Cos]);
    per_eval[Op::Sin] = 0;
    per_eval[Op::Cos] = 0;
    per_eval.add_scaled(&convert(&delta_runtime::count::sin_cos_counts(&delta_runtime::trig::F64)), calls);
    Stage { per_eval, ..stage }
}

/// One consistent state of the D3-1200 in counting scalars.
fn counted_state(p: &Params) -> Option<MixedState<Counted>> {
    let st = *consistent_states(p, 1, 1, &Limits::default()).first()?;
    let c = |a: [f64; 3]| a.map(Counted::from);
    Some(MixedState { x: c(st.x), xd: c(st.xd), xdd: c(st.xdd), th: c(st.th), thd: c(st.thd), thdd: c(st.thdd) })
}

/// The counts of one evaluation of `model` in `form`, and of its
/// construction, with the counting scalar.
fn count<M: InverseDynamics<Counted>, E>(
    new: impl FnOnce() -> Result<M, E>,
    form: Form,
    s: &MixedState<Counted>,
) -> Option<Stage> {
    count_entry(new, |m: &M| {
        match form {
            Form::Mixed => m.tau_mixed(s),
            Form::Joint => m.tau_joint(&s.joint()),
            Form::Cartesian => m.tau_cartesian(&s.cartesian()),
        }
        .is_ok()
    })
}

/// The counts of `eval` on the model `new` builds (false: the evaluation
/// failed), and of its construction.
fn count_entry<M, E>(new: impl FnOnce() -> Result<M, E>, eval: impl FnOnce(&M) -> bool) -> Option<Stage> {
    let (m, prepare) = measure(new);
    let m = m.ok()?;
    let (ok, per_eval) = measure(|| eval(&m));
    ok.then(|| Stage { per_eval: convert(&per_eval), prepare: prepare.total() })
}

/// The counts of the generated model `new` builds at `entry`.
fn count_generated<M: InverseDynamics<Counted> + ForwardDynamics<Counted> + Regressor<Counted>, E>(
    new: impl FnOnce() -> Result<M, E>,
    entry: Entry,
    s: &MixedState<Counted>,
) -> Option<Stage> {
    let tau = [-4.0, -5.0, -6.0].map(Counted::from);
    match entry {
        Entry::Inverse(form) => count(new, form, s),
        Entry::Forward => count_entry(new, |m: &M| m.forward_joint(&s.th, &s.thd, &tau).is_ok()),
        Entry::Mass => count_entry(new, |m: &M| m.mass_joint(&s.th).is_ok()),
        Entry::Energy => count_entry(new, |m: &M| m.energy_joint(&s.th, &s.thd).is_ok()),
        Entry::Regressor(Form::Mixed) => count_entry(new, |m: &M| m.regressor_mixed(s).is_ok()),
        Entry::Regressor(_) => {
            let joint = JointState { th: s.th, thd: s.thd, thdd: s.thdd };
            count_entry(new, |m: &M| m.regressor_joint(&joint).is_ok())
        }
    }
}

/// The emitted Rust (crate `delta-generated`) measured with the counting
/// scalar: the entry point `entry`, whose work includes the input checks.
pub fn emitted_stage(model: Model, entry: Entry) -> Option<Stage> {
    let p = Params::d3_1200();
    let s = counted_state(&p)?;
    match model {
        Model::Simplified => count_generated(|| delta_generated::Simplified::<Counted>::new(&p), entry, &s),
        Model::Full => count_generated(|| delta_generated::Full::<Counted>::new(&p), entry, &s),
        Model::PaperForm => count_generated(|| delta_generated::PaperForm::<Counted>::new(&p), entry, &s),
    }
}

/// The counting scalar's counts in the generator's columns: the two are
/// independent instruments with the same column names (a test holds them to
/// the same set).
fn convert(c: &delta_runtime::count::OpCounts) -> OpCounts {
    let mut out = OpCounts::default();
    for (column, n) in c.fields() {
        if let Some(op) = Op::from_column(column) {
            out[op] = n;
        }
    }
    out
}

/// The hand-derived runtime measured with the counting scalar: `new` is the
/// prepare work; per evaluation, the mixed form's `tau_mixed_trusted` (no
/// input prologue), the joint and Cartesian forms through the runtime's
/// generic kinematics.
pub fn runtime_stage(model: Model, form: Form) -> Option<Stage> {
    let p = Params::d3_1200();
    let s = counted_state(&p)?;
    if form != Form::Mixed {
        return match model {
            Model::Simplified => count(|| Simplified::<Counted>::new(&p), form, &s),
            Model::Full => count(|| Full::<Counted>::new(&p), form, &s),
            Model::PaperForm => None,
        };
    }
    let (prepare, per_eval) = match model {
        Model::Simplified => {
            let (m, prep) = measure(|| Simplified::<Counted>::new(&p));
            let m = m.ok()?;
            (prep, measure(|| m.tau_mixed_trusted(&s, None)).1)
        }
        Model::Full => {
            let (m, prep) = measure(|| Full::<Counted>::new(&p));
            let m = m.ok()?;
            (prep, measure(|| m.tau_mixed_trusted(&s, None)).1)
        }
        Model::PaperForm => return None,
    };
    Some(Stage { per_eval: convert(&per_eval), prepare: prepare.total() })
}

/// The paper's Table 6 (docs/model.md section 8): `+ - * / sin cos total`.
fn paper_row(model: Model) -> Option<[u64; 7]> {
    match model {
        Model::Simplified => Some([50, 27, 79, 6, 7, 9, 178]),
        Model::Full => Some([669, 477, 2029, 2016, 12, 15, 5218]),
        Model::PaperForm => None,
    }
}

/// One row of the table: the label, then the columns as text.
fn row(label: &str, cols: [String; 11]) -> String {
    let w = [6, 6, 6, 6, 5, 5, 5, 6, 7, 8, 9];
    let cells: String = cols.iter().zip(w).map(|(c, w)| format!(" {c:>w$}")).collect();
    format!("{label:<22}{cells}\n")
}

/// The report of `model`'s stages: the table in the paper's Table 6 layout,
/// or (with `json`) the machine-readable form.
pub fn report(model: Model, entry: Entry, json: bool) -> Result<String, String> {
    let stages = stages(model, entry)?;
    let checks = checks(model, entry)?;
    let form = match entry {
        Entry::Inverse(form) => form,
        _ => Form::Joint,
    };
    if json {
        let mut obj = serde_json::Map::new();
        for (name, s) in &stages {
            obj.insert((*name).into(), s.map_or(Value::Null, |s| s.json()));
        }
        let checks = json!({ "inputs": checks.inputs, "guards": checks.guards, "domains": checks.domains });
        let v = json!({
            "model": model.short_name(),
            "entry": entry.name(),
            "form": form.name(),
            "stages": obj,
            "checks": checks,
        });
        return serde_json::to_string_pretty(&v).map(|t| t + "\n").map_err(|e| e.to_string());
    }
    let what = match entry {
        Entry::Inverse(form) => format!("{} entry point", form.name()),
        _ => format!("entry point {}", entry.name()),
    };
    let mut out =
        format!("{model}, {what}: operations per evaluation (prepare: parameter-only work, once per robot)\n");
    let head = ["+", "-", "*", "/", "neg", "sin", "cos", "other", "total", "prepare", "weighted"];
    out += &row("stage", head.map(String::from));
    if let Some(r) = paper_row(model).filter(|_| entry == Entry::Inverse(Form::Mixed)) {
        let v = |k: usize| r[k].to_string();
        out += &row(
            "paper (Table 6)",
            [v(0), v(1), v(2), v(3), "-".into(), v(4), v(5), "-".into(), v(6), "-".into(), "-".into()],
        );
    }
    for (name, s) in &stages {
        let label = match *name {
            "tree" => "tree (no sharing)",
            "dag" => "hash-consed DAG",
            "egraph" => "after the e-graph",
            "runtime" => "hand-derived runtime",
            "egraph_with_checks" => "e-graph + input checks",
            "emitted_counted" => "emitted Rust, counted",
            _ => "--trig poly, expanded",
        };
        match s {
            Some(s) => {
                let c = &s.per_eval;
                let cols = [Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Neg, Op::Sin, Op::Cos].map(|op| c[op].to_string());
                let [a, b, m, d, n, si, co] = cols;
                let rest =
                    [c.other().to_string(), c.total().to_string(), s.prepare.to_string(), s.weighted().to_string()];
                let [o, t, p, w] = rest;
                out += &row(label, [a, b, m, d, n, si, co, o, t, p, w]);
            }
            None if matches!(entry, Entry::Inverse(_)) => {
                out += &format!("{label:<22} (none: M_fp has no hand-derived implementation)\n")
            }
            None => out += &format!("{label:<22} (none: the runtime has no hand-derived {})\n", entry.name()),
        }
    }
    out += &format!(
        "checks per evaluation (comparisons, no arithmetic): {} input bounds, {} guards, {} domain checks\n",
        checks.inputs, checks.guards, checks.domains
    );
    Ok(out)
}

/// Runs the command.
pub fn run(args: &OpsArgs) -> Result<ExitCode, String> {
    let entry = match args.entry {
        EntryArg::Inverse => Entry::Inverse(args.form.form()),
        EntryArg::Regressor => match args.form.form() {
            Form::Cartesian => return Err("the regressor has joint and mixed entry points: --form joint|mixed".into()),
            form => Entry::Regressor(form),
        },
        _ if args.form != crate::cli::InputForm::Mixed => {
            return Err(
                "--form applies to --entry inverse and regressor; forward dynamics, the mass matrix and the energies \
             take joint states"
                    .into(),
            )
        }
        EntryArg::Forward => Entry::Forward,
        EntryArg::Mass => Entry::Mass,
        EntryArg::Energy => Entry::Energy,
    };
    print!("{}", report(args.model.model(), entry, args.json)?);
    Ok(ExitCode::SUCCESS)
}
