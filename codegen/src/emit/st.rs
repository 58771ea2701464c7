//! The IEC 61131-3 Structured Text backend: `delta_common.st` (the
//! parameter type, the status constants, the finiteness, sign and
//! two-argument arc tangent helpers) and `delta_<m>.st` per model (its
//! coefficient type, `delta_<m>_prepare` and one `FUNCTION` per entry
//! point, as the C has them).
//!
//! Strict IEC 61131-3, which TwinCAT 3 and CODESYS accept too: straight-line
//! assignments, one per temporary, `IF`/`ELSIF` only for the guards, no
//! loops, no pointers, no dynamic memory, no recursion. Every statement ends
//! in `;` (`END_IF;`, and `END_STRUCT;` in a type), every literal in the code
//! is typed (`LREAL#0.5`, `INT#3`), every array passed between functions has
//! a named type (`delta_vec3`), no function reads a global (the status codes
//! are typed literals with their names in a comment; the `VAR_GLOBAL
//! CONSTANT` list is for the caller's programs) and no line is longer than
//! [`MAX_LINE`] characters. The coefficients and the results are
//! `VAR_IN_OUT` (passed by reference, written on `DELTA_OK` only); the other
//! half of the state, where an entry point has one, is computed when
//! `with_state` is `TRUE` and returned in `VAR_OUTPUT`s, which a formal call
//! may leave out. IEC 61131-3 has no `isfinite` and no two-argument arc
//! tangent: `delta_finite` tests `ABS(v) <= max` (false for NaN and
//! infinities), and `delta_atan2` is built on `ATAN`.

use super::{wrap, Backend, EntryProgram, File, Float, ModelProgram, Spelling};
use crate::elaborate::checks::{self, CheckSpelling, Operand, Step};
use crate::elaborate::params::{param_checks, ParamCheck};
use crate::elaborate::selftest::{self, RobotTest, SelfTest};
use crate::elaborate::{Block, Expr, Line};
use crate::graph::op::Op;
use crate::signature::{param_spec, OutputId, OutputKind, Signature, Status, PARAMS};
use delta_runtime::params::{PARAM_MAX, PARAM_MIN_POSITIVE};

/// The longest line the files have: IEC 61131-3 sets no limit, but PLC
/// editors and some importers do.
pub const MAX_LINE: usize = 200;

/// The named array types of `delta_common.st`, by length: every array that
/// more than one model passes has one (strict IEC gives two anonymous
/// `ARRAY` declarations different types).
const COMMON_ARRAYS: [(usize, &str, &str); 3] = [
    (3, "delta_vec3", "three values: a position, a velocity or an acceleration, joint values or torques"),
    (2, "delta_vec2", "two values: the kinetic and potential energy"),
    (9, "delta_mat3", "a 3 x 3 matrix, row-major"),
];

/// The named type of an array of `n` reals in model `short`'s files.
fn array_type(n: usize, short: &str) -> String {
    match COMMON_ARRAYS.iter().find(|a| a.0 == n) {
        Some(a) => a.1.to_string(),
        None => format!("delta_{short}_vec{n}"),
    }
}

/// A status as the functions return it: a typed literal (strict IEC
/// functions read no globals), named in a comment.
fn status(s: Status) -> String {
    format!("INT#{} (* {} *)", s.code(), s.c_name())
}

/// Writes Structured Text.
#[derive(Clone, Copy, Debug, Default)]
pub struct StBackend {
    /// `LREAL` or `REAL`.
    pub float: Float,
}

impl StBackend {
    fn real(&self) -> &'static str {
        match self.float {
            Float::F64 => "LREAL",
            Float::F32 => "REAL",
        }
    }

    /// A typed literal of the build's type (`LREAL#1.5`, `(-REAL#2.0)`),
    /// exactly as the Rust rounds it: IEC real literals need digits on both
    /// sides of the point, and `E` for the exponent.
    fn lit(&self, v: f64) -> Result<String, String> {
        let real = self.real();
        self.float.literal(v, |digits| match digits.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{real}#{m}E{e}"),
            Some((m, e)) => format!("{real}#{m}.0E{e}"),
            None => format!("{real}#{digits}"),
        })
    }

    /// A real literal for a declaration or a comment: untyped, as a number reads.
    fn plain(&self, v: f64) -> Result<String, String> {
        Ok(self.lit(v)?.replace(&format!("{}#", self.real()), ""))
    }

    fn func(op: Op) -> Result<&'static str, String> {
        Ok(match op {
            Op::Sin => "SIN",
            Op::Cos => "COS",
            Op::Sqrt => "SQRT",
            Op::Asin => "ASIN",
            Op::Acos => "ACOS",
            Op::Atan2 => "delta_atan2",
            Op::Sign => "delta_sign",
            other => return Err(format!("{other} has no Structured Text function")),
        })
    }

    fn expr(&self, e: &Expr, temp: char, sig: Option<&Signature>) -> Result<String, String> {
        self.spell(e, temp, sig)
    }

    /// The assignments of a block's statements, and the temporaries they declare.
    fn statements(&self, b: &Block, temp: char, sig: Option<&Signature>) -> Result<(Vec<String>, Vec<String>), String> {
        let (mut lines, mut vars) = (Vec::new(), Vec::new());
        for line in b.lines(false) {
            let Line::Single(s) = line else { return Err("a paired sine and cosine in Structured Text".into()) };
            vars.push(format!("{temp}{}", s.temp));
            lines.push(format!("{temp}{} := {};", s.temp, self.expr(&s.value, temp, sig)?));
        }
        Ok((lines, vars))
    }

    /// `delta_common.st`; `selftest`: with the self-test's comparison.
    fn common(&self, selftest: bool) -> Result<String, String> {
        let real = self.real();
        let zero = self.lit(0.0)?;
        let max = match self.float {
            Float::F64 => "1.7976931348623157E308",
            Float::F32 => "3.4028235E38",
        };
        let mut s = String::from(
            "(* delta_common.st: shared definitions of the generated delta-robot dynamics.\n   \
             Generated by delta-codegen; do not edit, regenerate. IEC 61131-3 Structured Text. *)\n\n",
        );
        s += "(* Robot parameters, SI units, as in docs/model.md section 2, then the joint friction. *)\n";
        s += "TYPE delta_params :\nSTRUCT\n";
        for p in &PARAMS {
            s += &format!("    {} : {real};\n", p.name);
        }
        s += "END_STRUCT;\nEND_TYPE\n\n";
        for (n, name, doc) in COMMON_ARRAYS {
            s += &format!("(* {}. *)\nTYPE {name} : ARRAY[0..{}] OF {real};\nEND_TYPE\n\n", capitalised(doc), n - 1);
        }
        s += "(* The status codes, for the caller's programs; the functions return them as\n   \
              typed literals (INT#3), since IEC 61131-3 functions read no globals. *)\n";
        s += "VAR_GLOBAL CONSTANT\n";
        for st in Status::ALL {
            let comment = st.code_comment();
            let note = if comment.is_empty() { String::new() } else { format!(" (* {comment} *)") };
            s += &format!("    {} : INT := {};{note}\n", st.c_name(), st.code());
        }
        s += "END_VAR\n\n";
        // NaN is told by an equality, which is quiet: an ordered comparison
        // with a NaN raises the invalid-operation exception a PLC may trap.
        s += &format!(
            "(* Whether v is a finite number: false for NaN and the infinities. *)\n\
             FUNCTION delta_finite : BOOL\nVAR_INPUT\n    v : {real};\nEND_VAR\n\
             IF v = v THEN\n    delta_finite := ABS(v) <= {real}#{max};\nELSE\n    delta_finite := FALSE;\nEND_IF;\n\
             END_FUNCTION\n\n"
        );
        let (bound, said) =
            (self.lit(crate::elaborate::checks::INPUT_BOUND)?, self.plain(crate::elaborate::checks::INPUT_BOUND)?);
        s += &format!(
            "(* Whether three values are numbers of magnitude at most {said}, the bound on\n   \
             every input (SI units), so that no product of inputs overflows. *)\n\
             FUNCTION delta_bounded3 : BOOL\nVAR_INPUT\n    v : delta_vec3;\nEND_VAR\n\
             IF v[0] = v[0] AND v[1] = v[1] AND v[2] = v[2] THEN\n    \
             delta_bounded3 := ABS(v[0]) <= {bound} AND ABS(v[1]) <= {bound} AND ABS(v[2]) <= {bound};\n\
             ELSE\n    delta_bounded3 := FALSE;\nEND_IF;\nEND_FUNCTION\n\n"
        );
        let (one, minus_one) = (self.lit(1.0)?, self.lit(-1.0)?);
        s += &format!(
            "(* The direction of Coulomb friction: 1, -1, or 0 at rest. *)\n\
             FUNCTION delta_sign : {real}\nVAR_INPUT\n    v : {real};\nEND_VAR\n\
             IF v > {zero} THEN\n    delta_sign := {one};\nELSIF v < {zero} THEN\n    delta_sign := {minus_one};\n\
             ELSE\n    delta_sign := {zero};\nEND_IF;\nEND_FUNCTION\n\n"
        );
        let (pi, half_pi) = (self.lit(std::f64::consts::PI)?, self.lit(std::f64::consts::FRAC_PI_2)?);
        let minus_half_pi = self.lit(-std::f64::consts::FRAC_PI_2)?;
        s += &format!(
            "(* The angle of the point (x, y), in (-pi, pi]: IEC 61131-3 has ATAN only. *)\n\
             FUNCTION delta_atan2 : {real}\nVAR_INPUT\n    y : {real};\n    x : {real};\nEND_VAR\n\
             IF x > {zero} THEN\n    delta_atan2 := ATAN(y / x);\n\
             ELSIF x < {zero} AND y >= {zero} THEN\n    delta_atan2 := ATAN(y / x) + {pi};\n\
             ELSIF x < {zero} THEN\n    delta_atan2 := ATAN(y / x) - {pi};\n\
             ELSIF y > {zero} THEN\n    delta_atan2 := {half_pi};\n\
             ELSIF y < {zero} THEN\n    delta_atan2 := {minus_half_pi};\n\
             ELSE\n    delta_atan2 := {zero};\nEND_IF;\nEND_FUNCTION\n\n"
        );
        let (pmax, pmin) = (self.lit(PARAM_MAX)?, self.lit(PARAM_MIN_POSITIVE)?);
        let finite: Vec<String> = PARAMS.iter().map(|p| format!("delta_finite(p.{})", p.name)).collect();
        let checks: Vec<String> = param_checks()
            .into_iter()
            .map(|c| match c {
                ParamCheck::Bounded(p) => format!("ABS(p.{p}) <= {pmax}"),
                ParamCheck::Positive(p) => format!("p.{p} >= {pmin}"),
                ParamCheck::NonNegative(p) => format!("p.{p} >= {zero}"),
                ParamCheck::Below(a, b) => format!("p.{a} < p.{b}"),
                ParamCheck::AtMost(a, b) => format!("p.{a} <= p.{b}"),
            })
            .collect();
        if selftest {
            s += &format!(
                "(* 1 when got is further than bound from want, or not a number; else 0.\n   \
             One comparison of a model's delta_<m>_selftest. *)\n\
             FUNCTION delta_selftest_far : INT\nVAR_INPUT\n    got : {real};\n    want : {real};\n    bound : {real};\n\
             END_VAR\nVAR\n    d : {real};\nEND_VAR\nd := got - want;\n\
             IF d <> d THEN\n    delta_selftest_far := INT#1;\nELSIF ABS(d) <= bound THEN\n    \
             delta_selftest_far := INT#0;\nELSE\n    delta_selftest_far := INT#1;\nEND_IF;\nEND_FUNCTION\n\n"
            );
        }
        s += "(* Whether p satisfies docs/model.md section 2: finite values, positive lengths and\n   \
              masses, non-negative inertias and friction, r_e < r_f, centres of mass on their links. *)\n";
        s += "FUNCTION delta_params_valid : BOOL\nVAR_IN_OUT\n    p : delta_params;\nEND_VAR\n";
        // The rules compare only finite values (no short-circuit AND in ST).
        s += &format!(
            "IF NOT ({}) THEN\n    delta_params_valid := FALSE;\nELSE\n    delta_params_valid := {};\nEND_IF;\nEND_FUNCTION\n",
            finite.join("\n    AND "),
            checks.join("\n        AND ")
        );
        Ok(s)
    }

    fn prepare(&self, m: &ModelProgram) -> Result<String, String> {
        let short = m.model.short_name();
        let eps = match self.float {
            Float::F64 => f64::EPSILON,
            Float::F32 => f64::from(f32::EPSILON),
        };
        let (mut lines, vars) =
            if m.folded.is_none() { self.statements(&m.prepare, 'q', None)? } else { (Vec::new(), Vec::new()) };
        if m.folded.is_none() {
            for (i, (_, e)) in m.prepare.results.iter().enumerate() {
                lines.push(format!("k.c[{i}] := {};", self.expr(e, 'q', None)?));
            }
        }
        for (j, (factor, scale, negated)) in m.tolerances.iter().enumerate() {
            let f = factor.value(eps);
            let f = self.lit(if *negated { -f } else { f })?;
            lines.push(format!("k.c[{}] := {f} * {};", m.coefficients + j, self.expr(scale, 'q', None)?));
        }
        let folded = if m.folded.is_some() {
            "\n   The parameters are folded into this build: DELTA_EINVAL unless p holds them."
        } else {
            ""
        };
        let mut s = format!(
            "(* Validates the parameters and computes the coefficients, once per robot.\n   \
             Returns DELTA_OK, or DELTA_EINVAL for invalid parameters. Prepare: {} operations.{folded} *)\n",
            m.prepare_counts.total()
        );
        s += &format!("FUNCTION delta_{short}_prepare : INT\nVAR_IN_OUT\n    p : delta_params;\n");
        s += &format!("    k : delta_{short}_coeffs;\nEND_VAR\n");
        s += &declare(&vars, self.real());
        let einval = status(Status::Invalid);
        s += &format!("IF NOT delta_params_valid(p) THEN\n    delta_{short}_prepare := {einval};\n");
        // A folded build computes for its own robot only: it refuses any other.
        if let Some(values) = &m.folded {
            let same = values
                .iter()
                .map(|(n, v)| {
                    let (bound, v) = (self.lit(super::c::folded_tolerance(self.float) * v.abs())?, self.lit(*v)?);
                    Ok(format!("ABS(p.{n} - {v}) <= {bound}"))
                })
                .collect::<Result<Vec<_>, String>>()?;
            s += &format!(
                "ELSIF NOT ({}) THEN\n    delta_{short}_prepare := {einval}; (* not the folded robot *)\n",
                same.join("\n        AND ")
            );
        }
        s += "ELSE\n";
        for l in &lines {
            s += &format!("    {l}\n");
        }
        s += &format!("    delta_{short}_prepare := {};\nEND_IF;\nEND_FUNCTION\n", status(Status::Ok));
        Ok(s)
    }

    fn function(&self, m: &ModelProgram, e: &EntryProgram) -> Result<String, String> {
        let sig = &e.signature;
        let short = m.model.short_name();
        let real = self.real();
        let name = format!("delta_{short}_{}", sig.name);
        let results = sig.results.name;
        let n_results = sig.outputs_of(OutputKind::Primary).count();
        let mut s = format!(
            "(* {}: {} {}\n   Operations per evaluation: {} (input checks {} more). *)\n",
            m.model,
            sig.name,
            sig.doc.replace('`', ""),
            e.model_counts.total(),
            e.check_counts.total()
        );
        s += &format!("FUNCTION {name} : INT\nVAR_INPUT\n");
        for g in sig.groups() {
            s += &format!("    {} : delta_vec3; (* {} *)\n", g.name, g.doc);
        }
        let state = !sig.state_groups().is_empty();
        if state {
            s += "    with_state : BOOL; (* also compute the other half of the state *)\n";
        }
        s += &format!("END_VAR\nVAR_IN_OUT\n    k : delta_{short}_coeffs;\n");
        s += &format!(
            "    {results} : {}; (* {}, written on DELTA_OK only *)\n",
            array_type(n_results, short),
            sig.results.doc
        );
        s += "END_VAR\n";
        // Outputs, which a formal call may leave out (`th_out => th`).
        if state {
            s += "VAR_OUTPUT\n";
            for g in sig.state_groups() {
                s += &format!(
                    "    {}_out : delta_vec3; (* {}, with_state and DELTA_OK only, else 0 *)\n",
                    g.name, g.doc
                );
            }
            s += "END_VAR\n";
        }
        let (_, mut vars) = self.statements(&e.program.eval, 't', Some(sig))?;
        let (state_lines, state_vars) =
            if state { self.statements(&e.program.state, 't', Some(sig))? } else { (Vec::new(), Vec::new()) };
        vars.extend(state_vars.into_iter().filter(|v| !vars.contains(v)).collect::<Vec<_>>());
        let named = sig.outputs.iter().filter(|o| matches!(o.kind, OutputKind::Primary | OutputKind::Check));
        vars.extend(named.map(|o| format!("v_{}", o.id.local())));
        s += &declare(&vars, real);
        s += "VAR\n    status : INT;\nEND_VAR\n";
        let result = |b: &Block, slot: &'static str| self.expr(b.result(OutputId::State(slot))?, 't', Some(sig));
        // Refused before any arithmetic: an input that is NaN, infinite or
        // beyond the bound (delta_bounded3 tests NaN with an equality, which
        // is quiet).
        let within = sig.groups().map(|g| format!("delta_bounded3({})", g.name)).collect::<Vec<_>>().join(" AND ");
        s += &format!("status := {};\n", status(Status::Ok));
        s += &format!("IF NOT ({within}) THEN\n    status := {};\nELSE\n", status(Status::Invalid));
        // Check, then compute: each check opens the branch of what follows it.
        let steps = crate::elaborate::checks::plan(&e.program, sig)?;
        let mut depth = 1usize;
        let pad = |depth: usize| "    ".repeat(depth);
        for step in &steps {
            let (test, status) = match step {
                Step::Run(b) => {
                    for l in self.statements(b, 't', Some(sig))?.0 {
                        s += &format!("{}{l}\n", pad(depth));
                    }
                    continue;
                }
                Step::Bind(name, v) => {
                    s += &format!("{}v_{} := {};\n", pad(depth), name.local(), self.expr(v, 't', Some(sig))?);
                    continue;
                }
                check => self.check_test(m, e, check)?,
            };
            let p = pad(depth);
            s += &format!("{p}IF NOT ({test}) THEN\n{p}    status := {};\n{p}ELSE\n", self::status(status));
            depth += 1;
        }
        let p = pad(depth);
        for (i, o) in sig.outputs_of(OutputKind::Primary).enumerate() {
            s += &format!("{p}{results}[{i}] := v_{};\n", o.id.local());
        }
        if state {
            s += &format!("{p}IF with_state THEN\n");
            for l in &state_lines {
                s += &format!("{p}    {l}\n");
            }
            for g in sig.state_groups() {
                for (i, n) in g.slots.iter().enumerate() {
                    s += &format!("{p}    {}_out[{i}] := {};\n", g.name, result(&e.program.state, n)?);
                }
            }
            s += &format!("{p}END_IF;\n");
        }
        for d in (0..depth).rev() {
            s += &format!("{}END_IF;\n", pad(d));
        }
        s += &format!("{name} := status;\nEND_FUNCTION\n");
        Ok(s)
    }

    /// The Structured Text test of a check step and the status it returns
    /// when it fails.
    fn check_test(&self, m: &ModelProgram, e: &EntryProgram, step: &Step) -> Result<(String, Status), String> {
        let t = checks::check_test(&e.signature, &e.guard_tolerances, step)?;
        let spelling = CheckSt { st: self, m, sig: &e.signature };
        Ok((spelling.spell_test(&t)?, t.status))
    }

    fn model_file(&self, m: &ModelProgram) -> Result<File, String> {
        let short = m.model.short_name();
        let first = m.first()?;
        let entries: Vec<&str> = m.entries.iter().map(|e| e.signature.name.as_str()).collect();
        let mut s = format!(
            "(* delta_{short}.st: {}, entry points {}.\n   Generated by delta-codegen; do not edit, regenerate. \
             Needs delta_common.st.\n   Mixed entry point: {} operations per evaluation (input checks {} more). *)\n\n",
            m.model,
            entries.join(", "),
            first.model_counts,
            first.check_counts.total()
        );
        let n = m.coefficients + m.tolerances.len();
        s += &format!(
            "(* The coefficients delta_{short}_prepare computes from the parameters. *)\n\
             TYPE delta_{short}_coeffs :\nSTRUCT\n    c : ARRAY[0..{}] OF {};\nEND_STRUCT;\nEND_TYPE\n\n",
            n.max(1) - 1,
            self.real()
        );
        // The model's own array lengths (the regressor's), once each.
        let mut own: Vec<usize> = Vec::new();
        for e in &m.entries {
            let n = e.signature.outputs_of(OutputKind::Primary).count();
            if !COMMON_ARRAYS.iter().any(|a| a.0 == n) && !own.contains(&n) {
                own.push(n);
            }
        }
        for n in own {
            s += &format!(
                "(* An array of {n} values, as this model's regressor entry points pass it. *)\n\
                 TYPE {} : ARRAY[0..{}] OF {};\nEND_TYPE\n\n",
                array_type(n, short),
                n - 1,
                self.real()
            );
        }
        s += &self.prepare(m)?;
        for e in &m.entries {
            s += "\n";
            s += &self.function(m, e)?;
        }
        if let Some(test) = &m.selftest {
            s += "\n";
            s += &self.selftest(m, test)?;
        }
        Ok(File { path: format!("delta_{short}.st"), text: s })
    }
}

impl StBackend {
    /// `FUNCTION delta_<m>_selftest : INT`: the calls one after the other,
    /// each comparison one `delta_selftest_far`, straight-line as the rest.
    fn selftest(&self, m: &ModelProgram, test: &SelfTest) -> Result<String, String> {
        let short = m.model.short_name();
        let robots = test
            .robots
            .iter()
            .map(|r| Ok((r, selftest::calls(&m.entries, r, self.float)?)))
            .collect::<Result<Vec<_>, String>>()?;
        // Every array the calls pass, once, by name (their sizes agree).
        let mut arrays: Vec<(String, usize)> = Vec::new();
        let mut array = |name: String, n: usize| -> Result<(), String> {
            match arrays.iter().find(|a| a.0 == name) {
                Some((_, m)) if *m != n => Err(format!("the self-test's array {name} has sizes {m} and {n}")),
                Some(_) => Ok(()),
                None => {
                    arrays.push((name, n));
                    Ok(())
                }
            }
        };
        for c in robots.iter().flat_map(|r| &r.1) {
            for g in c.sig.groups() {
                array(g.name.to_string(), 3)?;
            }
            array(c.sig.results.name.to_string(), c.sig.outputs_of(OutputKind::Primary).count())?;
            for g in c.sig.state_groups() {
                array(format!("{}_out", g.name), 3)?;
            }
        }
        let mut s = format!("(* {} *)\n", comment_lines(&selftest::describe(test, self.float, m.folded.is_some())));
        s += &format!(
            "FUNCTION delta_{short}_selftest : INT\nVAR\n    p : delta_params;\n    k : delta_{short}_coeffs;\n"
        );
        for (name, n) in &arrays {
            s += &format!("    {name} : {};\n", array_type(*n, short));
        }
        s += "    status : INT;\n    bad : INT;\nEND_VAR\nbad := INT#0;\n";
        for (robot, calls) in &robots {
            s += &self.selftest_robot(m, robot, calls)?;
        }
        s += &format!("delta_{short}_selftest := bad;\nEND_FUNCTION\n");
        Ok(s)
    }

    /// One robot's part of the self-test: its parameters, prepare, its calls.
    fn selftest_robot(&self, m: &ModelProgram, test: &RobotTest, calls: &[selftest::Call]) -> Result<String, String> {
        let short = m.model.short_name();
        let mut s = format!("(* {}. *)\n", test.what);
        for (p, &v) in PARAMS.iter().zip(&test.params) {
            s += &format!("p.{} := {};\n", p.name, self.lit(v)?);
        }
        s += &format!("status := delta_{short}_prepare(p := p, k := k);\n");
        s += &format!("IF status <> {} THEN\n    bad := bad + INT#{};\nELSE\n", status(Status::Ok), test.results());
        for c in calls {
            let sig = c.sig;
            s += &format!("    (* {}: {}. *)\n", sig.name, c.case.what);
            let mut args: Vec<String> = Vec::new();
            for (g, v) in &c.inputs {
                for (i, x) in v.iter().enumerate() {
                    s += &format!("    {g}[{i}] := {};\n", self.lit(*x)?);
                }
                args.push(format!("{g} := {g}"));
            }
            if !sig.state_groups().is_empty() {
                args.push(format!("with_state := {}", if c.with_state { "TRUE" } else { "FALSE" }));
            }
            args.push("k := k".into());
            let results = sig.results.name;
            args.push(format!("{results} := {results}"));
            for g in sig.state_groups() {
                args.push(format!("{0}_out => {0}_out", g.name));
            }
            if c.case.status != Status::Ok {
                // The arrays are shared by the calls: zero the results that
                // a failing call must leave alone.
                for i in 0..c.results.len() {
                    s += &format!("    {results}[{i}] := {};\n", self.lit(0.0)?);
                }
            }
            s += &format!("    status := delta_{short}_{}({});\n", sig.name, args.join(", "));
            s += &format!("    IF status <> {} THEN\n        bad := bad + INT#1;\n", status(c.case.status));
            let mut compare = Vec::new();
            for (i, want, bound) in &c.results {
                compare.push(format!("{results}[{i}], {}, {}", self.lit(*want)?, self.lit(*bound)?));
            }
            for (g, i, want, bound) in &c.state {
                compare.push(format!("{g}_out[{i}], {}, {}", self.lit(*want)?, self.lit(*bound)?));
            }
            if !compare.is_empty() {
                s += "    ELSE\n";
                for x in compare {
                    s += &format!("        bad := bad + delta_selftest_far({x});\n");
                }
            }
            s += "    END_IF;\n";
        }
        s += "END_IF;\n";
        Ok(s)
    }
}

/// `text` in lines of at most 76 characters, continued with three spaces
/// (inside a comment).
fn comment_lines(text: &str) -> String {
    wrap(text, 76).join("\n   ")
}

/// `text` with every line longer than [`MAX_LINE`] broken at spaces (a
/// statement, or an `AND` chain), each continuation indented four spaces
/// more: Structured Text reads a line break as a space.
fn fold_long_lines(text: &str) -> Result<String, String> {
    let mut out = String::with_capacity(text.len() + text.len() / 50);
    for line in text.lines() {
        let indent = line.len() - line.trim_start().len();
        let more = " ".repeat(indent + 4);
        let mut rest = line;
        let mut first = true;
        loop {
            let room = if first { MAX_LINE } else { MAX_LINE - more.len() };
            if !first {
                out += &more;
            }
            if rest.len() <= room {
                out += rest;
                out += "\n";
                break;
            }
            // The last space that leaves a line within the limit, past the indentation.
            let floor = if first { indent } else { 0 };
            let cut = rest
                .char_indices()
                .take_while(|&(i, _)| i <= room)
                .filter(|&(i, c)| c == ' ' && i > floor)
                .last()
                .map(|(i, _)| i)
                .ok_or_else(|| format!("a Structured Text line with no space to break it at: {line:.60}..."))?;
            out += &rest[..cut];
            out += "\n";
            rest = &rest[cut + 1..];
            first = false;
        }
    }
    Ok(out)
}

/// `text` with its first letter in capitals.
fn capitalised(text: &str) -> String {
    let mut c = text.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

/// A `VAR` block declaring `names` of type `real`, several to a line.
fn declare(names: &[String], real: &str) -> String {
    if names.is_empty() {
        return String::new();
    }
    let mut s = String::from("VAR\n");
    for chunk in names.chunks(8) {
        s += &format!("    {} : {real};\n", chunk.join(", "));
    }
    s + "END_VAR\n"
}

/// The Structured Text spelling of a check test.
struct CheckSt<'a> {
    st: &'a StBackend,
    m: &'a ModelProgram,
    sig: &'a Signature,
}

impl CheckSpelling for CheckSt<'_> {
    fn operand(&self, o: &Operand<'_>) -> Result<String, String> {
        Ok(match o {
            Operand::Value(v) => self.st.expr(v, 't', Some(self.sig))?,
            Operand::Output(name) => format!("v_{}", name.local()),
            Operand::Tolerance(t) => format!("k.c[{}]", self.m.coefficients + t),
            Operand::Zero => self.st.lit(0.0)?,
            Operand::One => self.st.lit(1.0)?,
        })
    }
    fn abs(&self, v: &str) -> String {
        format!("ABS({v})")
    }
    fn finite(&self, v: &str) -> String {
        format!("delta_finite({v})")
    }
    fn not_equal(&self) -> &'static str {
        "<>"
    }
    fn and(&self) -> &'static str {
        " AND "
    }
}

impl Spelling for StBackend {
    fn param(&self, name: &str) -> Result<String, String> {
        Ok(format!("p.{}", param_spec(name)?.name))
    }
    fn coef(&self, i: usize) -> String {
        format!("k.c[{i}]")
    }
    fn lit(&self, v: f64) -> Result<String, String> {
        StBackend::lit(self, v)
    }
    fn call(&self, op: Op) -> Result<String, String> {
        Self::func(op).map(str::to_string)
    }
}

impl Backend for StBackend {
    fn files(&self, models: &[ModelProgram]) -> Result<Vec<File>, String> {
        let selftest = models.iter().any(|m| m.selftest.is_some());
        let mut files = vec![File { path: "delta_common.st".into(), text: self.common(selftest)? }];
        for m in models {
            files.push(self.model_file(m)?);
        }
        for f in &mut files {
            f.text = fold_long_lines(&f.text)?;
        }
        Ok(files)
    }
}
