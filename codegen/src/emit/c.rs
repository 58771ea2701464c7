//! The C99 backend: `delta_common.h`, and `delta_<m>.h` / `delta_<m>.c` per
//! model, rendered from the templates in `templates/` with tinytemplate.
//! `math.h` only, no allocation, no I/O, no recursion, no global state, fully
//! parenthesised expressions, one return point per function; `double` by
//! default, `float` with `f` literals and `sinf`, `cosf`, ... on request.

use super::{wrap, Backend, EntryProgram, File, Float, ModelProgram, Spelling, Trig};
use crate::elaborate::checks::{self, CheckSpelling, Operand, Step};
use crate::elaborate::params::{param_checks, ParamCheck};
use crate::elaborate::selftest::{self, RobotTest, SelfTest};
use crate::elaborate::{Block, Expr, Line};
use crate::graph::op::Notation;
use delta_runtime::params::{PARAM_MAX, PARAM_MIN_POSITIVE};

/// How close, relative to the folded value, each parameter given to a
/// folded build's `prepare` must be: 1e-12 in double; in float a few units
/// of the format's last place, which a value rounded to `float` on its way
/// into the parameter struct stays within.
pub fn folded_tolerance(float: Float) -> f64 {
    match float {
        Float::F64 => 1e-12,
        Float::F32 => 1e-6,
    }
}
use crate::signature::{param_spec, Form, OutputId, OutputKind, Signature, Status, PARAMS};
use serde::Serialize;
use tinytemplate::TinyTemplate;

const COMMON_H: &str = include_str!("templates/delta_common.h.tt");
const MODEL_H: &str = include_str!("templates/delta_model.h.tt");
const MODEL_C: &str = include_str!("templates/delta_model.c.tt");
/// The definitions, shared by the `.c` file and the header-only form.
const MODEL_DEFS: &str = include_str!("templates/delta_model_defs.tt");

/// Writes C99 sources.
#[derive(Clone, Copy, Debug, Default)]
pub struct CBackend {
    /// `double` or `float`.
    pub float: Float,
    /// Header-only: every function `static inline` in `delta_<m>.h`, no
    /// `.c` file, so that the caller's compiler can inline the entry points.
    pub inline: bool,
    /// How sines and cosines are computed.
    pub trig: Trig,
}

#[derive(Serialize)]
struct StatusCtx {
    name: &'static str,
    value: i32,
    comment: &'static str,
}

#[derive(Serialize)]
struct CommonCtx {
    real: &'static str,
    real_note: &'static str,

    zero: &'static str,
    one: &'static str,
    statuses: Vec<StatusCtx>,
    fields: Vec<&'static str>,
    checks: Vec<String>,
    /// The sine and cosine kernel's functions (empty with libm).
    trig_kernel: String,
    /// Whether a model has a self-test (which needs `delta_selftest_far`).
    selftest: bool,
    /// `fabs` or `fabsf`.
    fabs: &'static str,
    /// The literal of [`crate::elaborate::checks::INPUT_BOUND`].
    bound: String,
    /// `uint64_t` or `uint32_t`: the integer as wide as a `delta_real`.
    bits: &'static str,
    /// The mask of every bit but the sign, a C literal of that integer.
    magnitude_mask: String,
    /// The bits of [`crate::elaborate::checks::INPUT_BOUND`], a C literal of that integer.
    bound_bits: String,
    /// The literal of [`PARAM_MAX`] and its bits.
    param_max: String,
    param_max_bits: String,
}

#[derive(Serialize)]
struct FunctionCtx {
    /// The declaration, without the trailing `;`.
    decl: String,
    doc: Vec<String>,
    /// When the call is refused before any arithmetic.
    invalid: String,
    /// The checked evaluation and the output writes, joined at the body's
    /// indentation.
    body: String,
}

#[derive(Serialize)]
struct ModelCtx {
    m: &'static str,
    #[serde(rename = "M")]
    upper: String,
    title: String,
    entries: String,
    model_ops: String,
    check_ops: String,
    prepare_ops: u64,
    n: usize,
    /// The prepare step's lines, joined at the body's indentation.
    prepare: String,
    /// The prepare step's documentation lines.
    prepare_doc: Vec<String>,
    /// Header-only form.
    inline: bool,
    /// What precedes each function definition: nothing, or `static inline `.
    linkage: &'static str,
    /// The rendered definitions (the `.c` file's body, or the header's in
    /// the header-only form).
    definitions: String,
    functions: Vec<FunctionCtx>,
    /// The self-test's documentation lines, empty without one.
    selftest_doc: Vec<String>,
    /// The self-test's definition, empty without one.
    selftest: String,
}

impl CBackend {
    fn real(&self) -> &'static str {
        match self.float {
            Float::F64 => "double",
            Float::F32 => "float",
        }
    }

    /// A literal of the build's type, exactly as the Rust `T::from_f64` rounds it.
    fn lit(&self, v: f64) -> Result<String, String> {
        let float = self.float;
        float.literal(v, |digits| if float == Float::F32 { format!("{digits}f") } else { digits })
    }

    /// The bits of `v` in the build's type, sign cleared, as a C literal of
    /// the integer as wide: what `delta_magnitude_bits` compares against.
    /// For numbers, the order of these integers is the order of the magnitudes.
    fn bits_literal(&self, v: f64) -> String {
        match self.float {
            Float::F32 => format!("UINT32_C({:#010x})", (v as f32).abs().to_bits()),
            Float::F64 => format!("UINT64_C({:#018x})", v.abs().to_bits()),
        }
    }

    /// The C name of an elementary function: `sin`, or `sinf` in the float build.
    fn func(&self, name: &str) -> String {
        if name == "sign" {
            // Not in math.h: delta_common.h defines it for delta_real.
            return "delta_sign".to_string();
        }
        match self.float {
            Float::F64 => name.to_string(),
            Float::F32 => format!("{name}f"),
        }
    }

    fn expr(&self, e: &Expr, temp: char, sig: Option<&Signature>) -> Result<String, String> {
        self.spell(e, temp, sig)
    }

    fn prepare_lines(&self, b: &Block, lines: &mut Vec<String>) -> Result<(), String> {
        let used = b.params_used();
        // A block scope keeps the names local to the prepare step.
        lines.push("{".into());
        for name in &used {
            lines.push(format!("    const delta_real p_{} = p->{name};", param_spec(name)?.field));
        }
        for s in &b.stmts {
            lines.push(format!("    const delta_real q{} = {};", s.temp, self.expr(&s.value, 'q', None)?));
        }
        for (i, (_, e)) in b.results.iter().enumerate() {
            lines.push(format!("    k->c[{i}] = {};", self.expr(e, 'q', None)?));
        }
        lines.push("}".into());
        Ok(())
    }

    /// The lines of a per-evaluation block's statements.
    fn statements(&self, b: &Block, sig: &Signature) -> Result<Vec<String>, String> {
        let single = |s: &crate::elaborate::Stmt| -> Result<String, String> {
            Ok(format!("const delta_real t{} = {};", s.temp, self.expr(&s.value, 't', Some(sig))?))
        };
        let mut lines = Vec::new();
        for line in b.lines(self.trig == Trig::Poly) {
            match line {
                Line::Single(s) => lines.push(single(s)?),
                Line::SinCos { arg, sin: Some(ts), cos: Some(tc) } => {
                    // One declaration a line: MISRA C:2012 rule 12.3 (as
                    // cppcheck reads it) takes a comma there for the operator.
                    lines.push(format!("delta_real t{ts};"));
                    lines.push(format!("delta_real t{tc};"));
                    lines.push(format!("delta_sincos({}, &t{ts}, &t{tc});", self.expr(arg, 't', Some(sig))?));
                }
                Line::SinCos { arg, sin, cos } => {
                    let (t, f) = match (sin, cos) {
                        (Some(t), _) => (t, "delta_sin"),
                        (_, Some(t)) => (t, "delta_cos"),
                        _ => return Err("a sine and cosine statement without either".into()),
                    };
                    lines.push(format!("const delta_real t{t} = {f}({});", self.expr(arg, 't', Some(sig))?));
                }
            }
        }
        Ok(lines)
    }

    /// The function of one entry point.
    fn function(&self, m: &ModelProgram, e: &EntryProgram) -> Result<FunctionCtx, String> {
        let sig = &e.signature;
        let short = m.model.short_name();
        let head = format!("int delta_{short}_{}(", sig.name);
        let indent = " ".repeat(head.len());
        let mut args: Vec<String> = vec![format!("const delta_{short}_coeffs *k")];
        let groups: Vec<String> = sig.groups().map(|g| format!("const delta_real {}[3]", g.name)).collect();
        for chunk in groups.chunks(3) {
            args.push(chunk.join(", "));
        }
        let state = state_type(sig);
        let results = sig.results.name;
        let n_results = sig.outputs_of(OutputKind::Primary).count();
        match state {
            Some((ty, arg, _)) => args.push(format!("delta_real {results}[{n_results}], {ty} *{arg}")),
            None => args.push(format!("delta_real {results}[{n_results}]")),
        }
        let decl = format!("{head}{})", args.join(&format!(",\n{indent}")));
        // Refused before any arithmetic: a NULL pointer, and an input that is
        // NaN, infinite or beyond the bound (read from the bits, so that not
        // even a signaling NaN raises FE_INVALID).
        let mut invalid = vec!["!k".to_string()];
        invalid.extend(sig.groups().map(|g| format!("!{}", g.name)));
        invalid.push(format!("!{results}"));
        invalid.extend(sig.groups().map(|g| format!("!delta_bounded3({})", g.name)));
        // Check, then compute: each check opens the block of what follows it.
        let mut body: Vec<String> = Vec::new();
        let mut depth = 0usize;
        let pad = |depth: usize| "    ".repeat(depth);
        let steps = crate::elaborate::checks::plan(&e.program, sig)?;
        for step in &steps {
            let (test, status) = match step {
                Step::Run(b) => {
                    body.extend(self.statements(b, sig)?.into_iter().map(|l| format!("{}{l}", pad(depth))));
                    continue;
                }
                Step::Bind(name, v) => {
                    body.push(format!(
                        "{}const delta_real {} = {};",
                        pad(depth),
                        name.local(),
                        self.expr(v, 't', Some(sig))?
                    ));
                    continue;
                }
                check => self.check_test(m, e, check)?,
            };
            let p = pad(depth);
            body.push(format!("{p}if (!({test})) {{"));
            body.push(format!("{p}    status = {};", status.c_name()));
            body.push(format!("{p}}} else {{"));
            depth += 1;
        }
        let p = pad(depth);
        for (i, o) in sig.outputs_of(OutputKind::Primary).enumerate() {
            body.push(format!("{p}{results}[{i}] = {};", o.id.local()));
        }
        let result = |b: &Block, slot: &'static str| self.expr(b.result(OutputId::State(slot))?, 't', Some(sig));
        if let Some((_, arg, _)) = state {
            // The other half of the state: computed only when asked for.
            body.push(format!("{p}if ({arg} != NULL) {{"));
            body.extend(self.statements(&e.program.state, sig)?.into_iter().map(|l| format!("{p}    {l}")));
            for g in sig.state_groups() {
                for (i, n) in g.slots.iter().enumerate() {
                    body.push(format!("{p}    {arg}->{}[{i}] = {};", g.name, result(&e.program.state, n)?));
                }
            }
            body.push(format!("{p}}}"));
        }
        for d in (0..depth).rev() {
            body.push(format!("{}}}", pad(d)));
        }
        let doc = function_doc(sig, &steps);
        Ok(FunctionCtx { decl, doc, invalid: invalid.join(" || "), body: body.join("\n        ") })
    }

    /// The C test of a check step and the status it returns when it fails.
    fn check_test(&self, m: &ModelProgram, e: &EntryProgram, step: &Step) -> Result<(String, Status), String> {
        let t = checks::check_test(&e.signature, &e.guard_tolerances, step)?;
        let spelling = CheckC { c: self, m, sig: &e.signature };
        Ok((spelling.spell_test(&t)?, t.status))
    }

    fn model_files(&self, m: &ModelProgram) -> Result<Vec<File>, String> {
        let short = m.model.short_name();
        let first = m.first()?;
        let mut prepare = Vec::new();
        if m.folded.is_none() {
            self.prepare_lines(&m.prepare, &mut prepare)?;
        }
        let eps = match self.float {
            Float::F64 => f64::EPSILON,
            Float::F32 => f64::from(f32::EPSILON),
        };
        // The same tolerances as the runtime: a factor times a parameter-only value.
        for (j, (factor, scale, negated)) in m.tolerances.iter().enumerate() {
            let scale = self.expr(scale, 'q', None)?;
            let f = factor.value(eps);
            let f = self.lit(if *negated { -f } else { f })?;
            prepare.push(format!("k->c[{}] = {f} * {scale};", m.coefficients + j));
        }
        // A folded build computes for its own robot only: prepare refuses
        // any other (it would return that robot's torques for this one).
        let contract = if let Some(values) = &m.folded {
            let fabs = if self.float == Float::F32 { "fabsf" } else { "fabs" };
            let same = values
                .iter()
                .map(|(n, v)| {
                    let (bound, v) = (self.lit(folded_tolerance(self.float) * v.abs())?, self.lit(*v)?);
                    Ok(format!("islessequal({fabs}(p->{n} - {v}), {bound})"))
                })
                .collect::<Result<Vec<_>, String>>()?;
            let mut lines =
                vec![format!("if (!({})) {{", same.join(" &&\n            ")), "    status = DELTA_EINVAL;".into()];
            lines.push("} else {".into());
            lines.extend(prepare.iter().map(|l| format!("    {l}")));
            lines.push("}".into());
            prepare = lines;
            let list: Vec<String> = values.iter().map(|(n, v)| format!("{n} = {v:?}")).collect();
            format!(
                "The parameters are folded into this build: it returns DELTA_EINVAL unless p holds them, each \
                 within a relative {:e} ({}), as well as for invalid parameters or NULL pointers.",
                folded_tolerance(self.float),
                list.join(", ")
            )
        } else {
            "Returns DELTA_OK, or DELTA_EINVAL for invalid parameters or NULL pointers.".to_string()
        };
        let prepare_doc = wrap(&format!("Validates the parameters and computes the coefficients. {contract}"), 76);
        let functions = m.entries.iter().map(|e| self.function(m, e)).collect::<Result<Vec<_>, _>>()?;
        let ctx = ModelCtx {
            m: short,
            upper: short.to_uppercase(),
            title: m.model.to_string(),
            entries: m.entries.iter().map(|e| e.signature.name.as_str()).collect::<Vec<_>>().join(", "),
            model_ops: first.model_counts.to_string(),
            check_ops: first.check_counts.to_string(),
            prepare_ops: m.prepare_counts.total(),
            n: m.coefficients + m.tolerances.len(),
            prepare: prepare.join("\n        "),
            prepare_doc,
            inline: self.inline,
            linkage: if self.inline { "static inline " } else { "" },
            definitions: String::new(),
            functions,
            selftest_doc: Vec::new(),
            selftest: String::new(),
        };
        let mut ctx = ctx;
        if let Some(test) = &m.selftest {
            ctx.selftest_doc = wrap(&selftest::describe(test, self.float, m.folded.is_some()), 76);
            ctx.selftest = self.selftest(m, test)?;
        }
        ctx.definitions = render(MODEL_DEFS, &ctx)?;
        let header = File { path: format!("delta_{short}.h"), text: render(MODEL_H, &ctx)? };
        if self.inline {
            return Ok(vec![header]);
        }
        Ok(vec![header, File { path: format!("delta_{short}.c"), text: render(MODEL_C, &ctx)? }])
    }
}

impl CBackend {
    /// The body of `delta_<m>_selftest`: one block per call, each comparison
    /// one `delta_selftest_far` (no loop, as in the rest of the file).
    fn selftest(&self, m: &ModelProgram, test: &SelfTest) -> Result<String, String> {
        let mut s = String::from("{\n    int bad = 0;\n");
        for robot in &test.robots {
            s += &self.selftest_robot(m, robot)?;
        }
        s += "    return bad;\n}";
        Ok(s)
    }

    /// One robot's block of the self-test: its parameters, prepare, and
    /// its calls.
    fn selftest_robot(&self, m: &ModelProgram, test: &RobotTest) -> Result<String, String> {
        let short = m.model.short_name();
        let lits = |v: &[f64]| v.iter().map(|&x| self.lit(x)).collect::<Result<Vec<_>, _>>().map(|l| l.join(", "));
        let zero = self.lit(0.0)?;
        let mut s = format!("    {{ /* {}. */\n", test.what);
        let fields: Vec<String> = PARAMS
            .iter()
            .zip(&test.params)
            .map(|(p, &v)| Ok(format!("            {} /* {} */", self.lit(v)?, p.name)))
            .collect::<Result<_, String>>()?;
        s += &format!("        const delta_params p = {{\n{}\n        }};\n", fields.join(",\n"));
        s += &format!("        delta_{short}_coeffs k;\n");
        s += &format!(
            "        if (delta_{short}_prepare(&p, &k) != DELTA_OK) {{\n            bad += {};\n        }} else {{\n",
            test.results()
        );
        for call in selftest::calls(&m.entries, test, self.float)? {
            let sig = call.sig;
            s += &format!("            {{ /* {}: {}. */\n", sig.name, call.case.what);
            let mut args = vec!["&k".to_string()];
            for (g, v) in &call.inputs {
                s += &format!("                const delta_real {g}[3] = {{ {} }};\n", lits(v)?);
                args.push(g.to_string());
            }
            let results = sig.results.name;
            let n = sig.outputs_of(OutputKind::Primary).count();
            s += &format!("                delta_real {results}[{n}] = {{ {} }};\n", vec![zero.as_str(); n].join(", "));
            args.push(results.to_string());
            if let Some((ty, arg, _)) = state_type(sig) {
                if call.with_state {
                    let groups = vec![format!("{{ {} }}", [zero.as_str(); 3].join(", ")); sig.state_groups().len()];
                    s += &format!("                {ty} {arg} = {{ {} }};\n", groups.join(", "));
                    args.push(format!("&{arg}"));
                } else {
                    args.push("NULL".into());
                }
            }
            let status = call.case.status.c_name();
            s += &format!("                if (delta_{short}_{}({}) != {status}) {{\n", sig.name, args.join(", "));
            s += "                    bad += 1;\n                }";
            let mut compare = Vec::new();
            for (i, want, bound) in &call.results {
                compare.push(format!("{results}[{i}], {}, {}", self.lit(*want)?, self.lit(*bound)?));
            }
            let arg = state_type(sig).map_or("", |t| t.1);
            for (g, i, want, bound) in &call.state {
                compare.push(format!("{arg}.{g}[{i}], {}, {}", self.lit(*want)?, self.lit(*bound)?));
            }
            if compare.is_empty() {
                s += "\n";
            } else {
                s += " else {\n";
                for c in compare {
                    s += &format!("                    bad += delta_selftest_far({c});\n");
                }
                s += "                }\n";
            }
            s += "            }\n";
        }
        s += "        }\n    }\n";
        Ok(s)
    }
}

/// The comment above an entry point's function: what it computes, its
/// arguments, and its statuses, one phrase per C code (several statuses
/// can share one).
fn function_doc(sig: &Signature, steps: &[Step]) -> Vec<String> {
    let results = sig.results.name;
    let n_results = sig.outputs_of(OutputKind::Primary).count();
    let mut failures: Vec<(&str, Vec<&str>)> = vec![(Status::Invalid.c_name(), vec![Status::Invalid.describe()])];
    let domain = steps.iter().any(|s| matches!(s, Step::Domain(..))).then_some(Status::Singular);
    for status in sig.guards.iter().map(|g| g.status).chain(domain) {
        let (code, what) = (status.c_name(), status.describe());
        match failures.iter_mut().find(|f| f.0 == code) {
            Some(f) if !f.1.contains(&what) => f.1.push(what),
            Some(_) => {}
            None => failures.push((code, vec![what])),
        }
    }
    let failures: Vec<String> = failures.iter().map(|(c, w)| format!("{c} for {}", w.join(" or "))).collect();
    let inputs: Vec<String> = sig.groups().map(|g| format!("{}[3]: {}", g.name, g.doc)).collect();
    let mut doc = wrap(&sig.doc.replace('`', ""), 76);
    doc.extend(wrap(&format!("{}.", inputs.join("; ")), 76));
    doc.extend(wrap(&format!("{results}[{n_results}]: {}, written on DELTA_OK only.", sig.results.doc), 76));
    if let Some((ty, arg, what)) = state_type(sig) {
        doc.extend(wrap(&format!("{arg}: NULL, or a {ty} that receives the {what} (on DELTA_OK only)."), 76));
    }
    doc.extend(wrap(&format!("Returns DELTA_OK, {}.", failures.join(", ")), 76));
    doc
}

/// The C type, argument name and description of the other half of the
/// state an entry point returns on request, if any.
fn state_type(sig: &Signature) -> Option<(&'static str, &'static str, &'static str)> {
    if sig.state_groups().is_empty() {
        return None;
    }
    match sig.form {
        Form::Mixed => None,
        Form::Joint => Some(("delta_cartesian_state", "cart", "platform position, velocity and acceleration")),
        Form::Cartesian => Some(("delta_joint_state", "joint", "joint angles, rates and accelerations")),
    }
}

fn render<C: Serialize>(template: &str, ctx: &C) -> Result<String, String> {
    let mut tt = TinyTemplate::new();
    tt.set_default_formatter(&tinytemplate::format_unescaped);
    tt.add_template("t", template).map_err(|e| format!("C template: {e}"))?;
    tt.render("t", ctx).map_err(|e| format!("C template: {e}"))
}

/// The C spelling of a check test.
struct CheckC<'a> {
    c: &'a CBackend,
    m: &'a ModelProgram,
    sig: &'a Signature,
}

impl CheckSpelling for CheckC<'_> {
    fn operand(&self, o: &Operand<'_>) -> Result<String, String> {
        Ok(match o {
            Operand::Value(v) => self.c.expr(v, 't', Some(self.sig))?,
            Operand::Output(name) => name.local(),
            Operand::Tolerance(t) => format!("k->c[{}]", self.m.coefficients + t),
            Operand::Zero => (if self.c.float == Float::F32 { "0.0f" } else { "0.0" }).to_string(),
            Operand::One => self.c.lit(1.0)?,
        })
    }
    fn abs(&self, v: &str) -> String {
        format!("{}({v})", if self.c.float == Float::F32 { "fabsf" } else { "fabs" })
    }
    fn finite(&self, v: &str) -> String {
        format!("isfinite({v})")
    }
    fn not_equal(&self) -> &'static str {
        "!="
    }
    fn and(&self) -> &'static str {
        " && "
    }
}

impl super::Spelling for CBackend {
    fn param(&self, name: &str) -> Result<String, String> {
        Ok(format!("p_{}", param_spec(name)?.field))
    }
    fn coef(&self, i: usize) -> String {
        format!("k->c[{i}]")
    }
    fn lit(&self, v: f64) -> Result<String, String> {
        CBackend::lit(self, v)
    }
    fn call(&self, op: crate::graph::op::Op) -> Result<String, String> {
        match op.notation() {
            Notation::Call(f) => Ok(self.func(f)),
            _ => Err(format!("{op} is not a function")),
        }
    }
}

impl Backend for CBackend {
    fn files(&self, models: &[ModelProgram]) -> Result<Vec<File>, String> {
        let note = match self.float {
            Float::F64 => "double build",
            Float::F32 => "float build",
        };
        let zero = if self.float == Float::F32 { "0.0f" } else { "0.0" };
        // The magnitudes first, read from the bits (no floating-point
        // operation, so not even a signaling NaN raises FE_INVALID), then the
        // rules, which the && reaches only for numbers.
        let min = self.lit(PARAM_MIN_POSITIVE)?;
        let checks: Vec<String> = param_checks()
            .into_iter()
            .map(|c| match c {
                ParamCheck::Bounded(p) => format!("(delta_magnitude_bits(p->{p}) <= DELTA_PARAM_MAX_BITS)"),
                ParamCheck::Positive(p) => format!("(p->{p} >= {min})"),
                ParamCheck::NonNegative(p) => format!("(p->{p} >= {zero})"),
                ParamCheck::Below(a, b) => format!("(p->{a} < p->{b})"),
                ParamCheck::AtMost(a, b) => format!("(p->{a} <= p->{b})"),
            })
            .collect();
        let statuses = Status::ALL
            .into_iter()
            .map(|s| StatusCtx { name: s.c_name(), value: s.code(), comment: s.code_comment() })
            .collect();
        let fields = PARAMS.iter().map(|p| p.name).collect();
        let one = if self.float == Float::F32 { "1.0f" } else { "1.0" };
        let trig_kernel = match self.trig {
            Trig::Poly => super::c_trig::kernel(self.float, &|v| self.lit(v), &|f| self.func(f), !self.inline)?,
            Trig::Libm => String::new(),
        };
        let selftest = models.iter().any(|m| m.selftest.is_some());
        let common = CommonCtx {
            real: self.real(),
            real_note: note,

            zero,
            one,
            statuses,
            fields,
            checks,
            trig_kernel,
            selftest,
            fabs: if self.float == Float::F32 { "fabsf" } else { "fabs" },
            bound: self.lit(crate::elaborate::checks::INPUT_BOUND)?,
            bits: if self.float == Float::F32 { "uint32_t" } else { "uint64_t" },
            magnitude_mask: match self.float {
                Float::F32 => "UINT32_C(0x7fffffff)".into(),
                Float::F64 => "UINT64_C(0x7fffffffffffffff)".into(),
            },
            bound_bits: self.bits_literal(crate::elaborate::checks::INPUT_BOUND),
            param_max: self.lit(PARAM_MAX)?,
            param_max_bits: self.bits_literal(PARAM_MAX),
        };
        let mut files = vec![File { path: "delta_common.h".into(), text: render(COMMON_H, &common)? }];
        if self.trig == Trig::Poly && !self.inline {
            let text = super::c_trig::table_file(self.float, &|v| self.lit(v))?;
            files.push(File { path: "delta_trig.c".into(), text });
        }
        for m in models {
            files.extend(self.model_files(m)?);
        }
        Ok(files)
    }
}
