//! The C99 backend: `delta_common.h`, and `delta_<m>.h` / `delta_<m>.c` per
//! model, rendered from the templates in `templates/` with tinytemplate.
//! `math.h` only, no allocation, no I/O, no recursion, no global state, fully
//! parenthesised expressions, one return point per function; `double` by
//! default, `float` with `f` literals and `sinf`, `cosf`, ... on request.

use super::elaborate::{Block, Expr, Program};
use super::{Backend, File, Float, ModelProgram};
use crate::op::Notation;
use serde::Serialize;
use tinytemplate::TinyTemplate;

const COMMON_H: &str = include_str!("templates/delta_common.h.tt");
const MODEL_H: &str = include_str!("templates/delta_model.h.tt");
const MODEL_C: &str = include_str!("templates/delta_model.c.tt");

/// Writes C99 sources.
#[derive(Clone, Copy, Debug, Default)]
pub struct CBackend {
    /// `double` or `float`.
    pub float: Float,
}

#[derive(Serialize)]
struct CommonCtx {
    real: &'static str,
    real_note: &'static str,
    zero: &'static str,
    finite: Vec<&'static str>,
    positive: Vec<&'static str>,
    non_negative: Vec<&'static str>,
}

#[derive(Serialize)]
struct FunctionCtx {
    name: &'static str,
    extra_param: &'static str,
    finite: String,
    body: Vec<String>,
}

#[derive(Serialize)]
struct ModelCtx {
    m: &'static str,
    #[serde(rename = "M")]
    upper: String,
    title: String,
    model_ops: String,
    check_ops: String,
    prepare_ops: u64,
    n: usize,
    abs: &'static str,
    prepare: Vec<String>,
    functions: Vec<FunctionCtx>,
    tol_residual: usize,
    tol_det: usize,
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
        if !v.is_finite() {
            return Err(format!("cannot emit the non-finite constant {v}"));
        }
        let text = match self.float {
            Float::F64 => format!("{:?}", v.abs()),
            Float::F32 => format!("{:?}f", (v as f32).abs()),
        };
        Ok(if v.is_sign_negative() && v != 0.0 { format!("(-{text})") } else { text })
    }

    /// The C name of an elementary function: `sin`, or `sinf` in the float build.
    fn func(&self, name: &str) -> String {
        match self.float {
            Float::F64 => name.to_string(),
            Float::F32 => format!("{name}f"),
        }
    }

    fn expr(&self, e: &Expr, temp: char, coef_offset: usize) -> Result<String, String> {
        Ok(match e {
            Expr::Input(n) => {
                let (field, i) = super::rust::input_access(n).ok_or(format!("unknown input {n}"))?;
                let field = if field == "h" { "h_ext" } else { field };
                format!("{field}[{i}]")
            }
            Expr::Param(n) => format!("p_{}", super::rust::param_field(n)),
            Expr::Coef(i) => format!("k->c[{}]", coef_offset + i),
            Expr::Const(v) => self.lit(*v)?,
            Expr::Temp(i) => format!("{temp}{i}"),
            Expr::Unary(op, a) => {
                let a = self.expr(a, temp, coef_offset)?;
                match op.notation() {
                    Notation::Prefix(sym) => format!("({sym}{a})"),
                    Notation::Call(f) => format!("{}({a})", self.func(f)),
                    Notation::Infix(..) => return Err(format!("{op} is written between two operands")),
                }
            }
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.expr(a, temp, coef_offset)?, self.expr(b, temp, coef_offset)?);
                match op.notation() {
                    Notation::Infix(sym, _) => format!("({a} {sym} {b})"),
                    Notation::Call(f) => format!("{}({a}, {b})", self.func(f)),
                    Notation::Prefix(_) => return Err(format!("{op} takes one operand")),
                }
            }
        })
    }

    fn prepare_lines(&self, b: &Block, offset: usize, lines: &mut Vec<String>) -> Result<(), String> {
        let used = b.params_used();
        // A block scope keeps the names local to the prepare step.
        lines.push("{".into());
        for name in &used {
            let f = super::rust::param_field(name);
            lines.push(format!("    const delta_real p_{f} = p->{name};"));
        }
        for s in &b.stmts {
            lines.push(format!("    const delta_real q{} = {};", s.temp, self.expr(&s.value, 'q', 0)?));
        }
        for (i, (_, e)) in b.results.iter().enumerate() {
            lines.push(format!("    k->c[{}] = {};", offset + i, self.expr(e, 'q', 0)?));
        }
        lines.push("}".into());
        Ok(())
    }

    fn body_lines(&self, p: &Program, offset: usize) -> Result<Vec<String>, String> {
        let mut lines = Vec::new();
        for s in &p.eval.stmts {
            lines.push(format!("const delta_real t{} = {};", s.temp, self.expr(&s.value, 't', offset)?));
        }
        for (name, var) in [
            ("tau1", "tau1"),
            ("tau2", "tau2"),
            ("tau3", "tau3"),
            ("det_phi_x", "det"),
            ("F1", "f1"),
            ("F2", "f2"),
            ("F3", "f3"),
        ] {
            let e = p.eval.results.iter().find(|(n, _)| n == name).ok_or(format!("output {name} missing"))?;
            lines.push(format!("const delta_real {var} = {};", self.expr(&e.1, 't', offset)?));
        }
        Ok(lines)
    }

    fn model_files(&self, m: &ModelProgram) -> Result<Vec<File>, String> {
        let short = m.model.short_name();
        let na = m.plain.coefficients.len();
        let nb = m.with_force.coefficients.len();
        let folded = m.plain.folded.is_some();
        let mut prepare = Vec::new();
        if !folded {
            self.prepare_lines(&m.prepare, 0, &mut prepare)?;
        }
        let (eps_sqrt, eps) = match self.float {
            Float::F64 => (f64::EPSILON.sqrt(), f64::EPSILON),
            Float::F32 => (f64::from(f32::EPSILON.sqrt()), f64::from(f32::EPSILON)),
        };
        let (tol_residual, tol_det) = (na + nb, na + nb + 1);
        // The same tolerances as the runtime: sqrt(eps) l2^2 and 1000 eps l2^3.
        let l2 = match &m.plain.folded {
            Some(v) => self.lit(v.iter().find(|(k, _)| k == "l2").map_or(f64::NAN, |x| x.1))?,
            None => "p->l2".to_string(),
        };
        prepare.push(format!("k->c[{tol_residual}] = {} * {l2} * {l2};", self.lit(eps_sqrt)?));
        prepare.push(format!("k->c[{tol_det}] = {} * {l2} * {l2} * {l2};", self.lit(1000.0 * eps)?));

        let inputs = ["x", "xd", "xdd", "th", "thd", "thdd"];
        let finite_of = |arrays: &[&str]| {
            arrays
                .iter()
                .flat_map(|a| (0..3).map(move |i| format!("isfinite({a}[{i}])")))
                .collect::<Vec<_>>()
                .join(" && ")
        };
        let mut with_h = inputs.to_vec();
        with_h.push("h_ext");
        let functions = vec![
            FunctionCtx {
                name: "tau_mixed",
                extra_param: "",
                finite: finite_of(&inputs),
                body: self.body_lines(&m.plain, 0)?,
            },
            FunctionCtx {
                name: "tau_mixed_ext",
                extra_param: "const delta_real h_ext[3], ",
                finite: finite_of(&with_h),
                body: self.body_lines(&m.with_force, na)?,
            },
        ];
        let ctx = ModelCtx {
            m: short,
            upper: short.to_uppercase(),
            title: m.model.to_string(),
            model_ops: m.model_counts.to_string(),
            check_ops: m.check_counts.to_string(),
            prepare_ops: m.prepare_counts.total(),
            n: na + nb + 2,
            abs: if self.float == Float::F32 { "fabsf" } else { "fabs" },
            prepare,
            functions,
            tol_residual,
            tol_det,
        };
        Ok(vec![
            File { path: format!("delta_{short}.h"), text: render(MODEL_H, &ctx)? },
            File { path: format!("delta_{short}.c"), text: render(MODEL_C, &ctx)? },
        ])
    }
}

fn render<C: Serialize>(template: &str, ctx: &C) -> Result<String, String> {
    let mut tt = TinyTemplate::new();
    tt.set_default_formatter(&tinytemplate::format_unescaped);
    tt.add_template("t", template).map_err(|e| format!("C template: {e}"))?;
    tt.render("t", ctx).map_err(|e| format!("C template: {e}"))
}

impl Backend for CBackend {
    fn files(&self, models: &[ModelProgram]) -> Result<Vec<File>, String> {
        let note = match self.float {
            Float::F64 => "double build",
            Float::F32 => "float build",
        };
        let mut files = vec![File {
            path: "delta_common.h".into(),
            text: render(
                COMMON_H,
                &CommonCtx {
                    real: self.real(),
                    real_note: note,
                    zero: if self.float == Float::F32 { "0.0f" } else { "0.0" },
                    finite: crate::models::PARAMS.to_vec(),
                    positive: vec!["r_f", "l1", "l2", "m0", "m1", "m2", "kr"],
                    non_negative: vec!["r_e", "a1", "a2", "I1", "I2", "I3", "m_p", "g"],
                },
            )?,
        }];
        for m in models {
            files.extend(self.model_files(m)?);
        }
        Ok(files)
    }
}
