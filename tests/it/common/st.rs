//! An interpreter of exactly the Structured Text subset the ST backend
//! emits (written for the tests, independent of the emitter): `TYPE`
//! structs of reals and real arrays and named array types, `VAR_GLOBAL
//! CONSTANT` integers, and `FUNCTION`s with `VAR_INPUT`, `VAR_IN_OUT`,
//! `VAR_OUTPUT` and `VAR` blocks, assignments, `IF`/`ELSIF`/`ELSE`, the IEC
//! operators, typed literals (`LREAL#0.5`, `INT#3`), the functions `ABS`,
//! `SQRT`, `SIN`, `COS`, `ASIN`, `ACOS`, `ATAN`, and calls of the file's
//! own functions, positional in expressions or formal (`name := value`,
//! `output => place`) as a statement's right-hand side, where a
//! `VAR_IN_OUT` argument is written back and an output may be left out.
//! Values are evaluated in `f64`, or rounded to `f32` after every operation
//! when the files declare `REAL` (the float build). Anything else is a
//! parse error, so that a broken file fails.
//!
//! [`Program::parse`] is strict IEC 61131-3, as a standard compiler reads
//! it; it refuses what TwinCAT and CODESYS let pass: an `END_IF` or
//! `END_STRUCT` without its `;`, a function that reads a global, an
//! anonymous `ARRAY` type outside a `TYPE`, an untyped literal in the code
//! (array indices excepted), and a line longer than [`MAX_LINE`].
//! [`Program::parse_lenient`] lets those pass, so that a test can show each
//! rule is what refuses its construct.

use std::collections::HashMap;

/// The longest line strict mode accepts.
pub const MAX_LINE: usize = 200;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Num(f64, Lit),
    Sym(&'static str),
}

/// How a number is written.
#[derive(Clone, Debug, PartialEq)]
enum Lit {
    /// Digits only: `3`.
    Int,
    /// With a point: `0.5`.
    Real,
    /// With its type: `LREAL#0.5`, `INT#3`.
    Typed,
}

/// The tokens of `text`, each with its line (from 1).
fn lex(text: &str) -> Result<Vec<(Tok, usize)>, String> {
    let c: Vec<char> = text.chars().collect();
    let (mut i, mut out) = (0, Vec::new());
    let mut line = 1;
    const SYMS: [&str; 21] =
        [":=", "=>", "<=", ">=", "<>", "..", "(", ")", "[", "]", ";", ":", ",", ".", "+", "-", "*", "/", "<", ">", "="];
    while i < c.len() {
        if c[i].is_whitespace() {
            line += usize::from(c[i] == '\n');
            i += 1;
        } else if c[i] == '(' && c.get(i + 1) == Some(&'*') {
            let end = (i + 2..c.len() - 1).find(|&j| c[j] == '*' && c[j + 1] == ')').ok_or("unterminated comment")?;
            line += c[i..end].iter().filter(|&&ch| ch == '\n').count();
            i = end + 2;
        } else if c[i].is_ascii_alphabetic() || c[i] == '_' {
            let s = i;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let name = c[s..i].iter().collect::<String>().to_uppercase();
            if c.get(i) == Some(&'#') {
                // A typed literal: the type, '#', an optional sign, the number.
                if !matches!(name.as_str(), "LREAL" | "REAL" | "INT") {
                    return Err(format!("line {line}: the typed literal {name}#"));
                }
                i += 1;
                let negative = c.get(i) == Some(&'-');
                if matches!(c.get(i), Some('-') | Some('+')) {
                    i += 1;
                }
                let (v, kind, next) = number(&c, i)?;
                if (name == "INT") != (kind == Lit::Int) {
                    return Err(format!("line {line}: {name}# with the number {v}"));
                }
                i = next;
                out.push((Tok::Num(if negative { -v } else { v }, Lit::Typed), line));
            } else {
                out.push((Tok::Ident(name), line));
            }
        } else if c[i].is_ascii_digit() {
            let (v, kind, next) = number(&c, i)?;
            i = next;
            out.push((Tok::Num(v, kind), line));
        } else {
            let rest: String = c[i..(i + 2).min(c.len())].iter().collect();
            let sym = SYMS.iter().find(|s| rest.starts_with(**s)).ok_or(format!("unexpected character {:?}", c[i]))?;
            out.push((Tok::Sym(sym), line));
            i += sym.len();
        }
    }
    Ok(out)
}

/// The number at `c[i..]`: its value, how it is written, and where it ends.
fn number(c: &[char], mut i: usize) -> Result<(f64, Lit, usize), String> {
    let s = i;
    while i < c.len() && c[i].is_ascii_digit() {
        i += 1;
    }
    let mut integer = true;
    if c.get(i) == Some(&'.') && c.get(i + 1).is_some_and(|d| d.is_ascii_digit()) {
        integer = false;
        i += 1;
        while i < c.len() && c[i].is_ascii_digit() {
            i += 1;
        }
        if c.get(i) == Some(&'E') {
            i += 1;
            if matches!(c.get(i), Some('-') | Some('+')) {
                i += 1;
            }
            while i < c.len() && c[i].is_ascii_digit() {
                i += 1;
            }
        }
    }
    let t: String = c[s..i].iter().collect();
    let v = t.parse().map_err(|_| format!("bad number {t}"))?;
    Ok((v, if integer { Lit::Int } else { Lit::Real }, i))
}

/// A value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real (also holds INT values).
    Real(f64),
    /// A boolean.
    Bool(bool),
    /// An array of reals.
    Array(Vec<f64>),
    /// A struct by field name.
    Struct(HashMap<String, Value>),
}

#[derive(Clone, Debug)]
enum Ty {
    Real,
    Bool,
    Int,
    Array(usize),
    Named(String),
}

#[derive(Clone, Debug)]
enum Ex {
    Num(f64),
    Bool(bool),
    Var(String),
    Index(Box<Ex>, Box<Ex>),
    Field(Box<Ex>, String),
    /// The function, and its arguments with their names in a formal call.
    Call(String, Vec<Arg>),
    Neg(Box<Ex>),
    Not(Box<Ex>),
    Bin(&'static str, Box<Ex>, Box<Ex>),
}

/// One argument of a call: `value`, `name := value` or `name => place`.
#[derive(Clone, Debug)]
struct Arg {
    name: Option<String>,
    /// `=>`: an output, and `value` the place it is written to.
    output: bool,
    value: Ex,
}

#[derive(Clone, Debug)]
enum St {
    Assign(Ex, Ex),
    If(Vec<(Ex, Vec<St>)>, Vec<St>),
}

/// How a function's parameter is passed.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pass {
    /// `VAR_INPUT`: by value, zero when a formal call leaves it out.
    Input,
    /// `VAR_IN_OUT`: by reference, always given.
    InOut,
    /// `VAR_OUTPUT`: zero at the start of every call, bound with `=>` or left out.
    Output,
}

#[derive(Clone, Debug)]
struct Function {
    params: Vec<(String, Ty)>,
    /// Per parameter, how it is passed.
    pass: Vec<Pass>,
    locals: Vec<(String, Ty)>,
    body: Vec<St>,
}

/// A parsed set of files.
#[derive(Debug, Default)]
pub struct Program {
    types: HashMap<String, Vec<(String, Ty)>>,
    /// The named array types, by name: their length.
    arrays: HashMap<String, usize>,
    constants: HashMap<String, f64>,
    functions: HashMap<String, Function>,
    /// The files declare `REAL`: every result is rounded to `f32`.
    single: bool,
}

struct Parser {
    t: Vec<(Tok, usize)>,
    i: usize,
    /// A `REAL` was declared.
    single: bool,
    /// Strict IEC 61131-3 (see the module's comment).
    strict: bool,
    /// Inside an array index, where an untyped integer is the rule.
    in_index: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.i).map(|t| &t.0)
    }
    /// The line of the current token (of the last, at the end).
    fn line(&self) -> usize {
        self.t.get(self.i.min(self.t.len().saturating_sub(1))).map_or(0, |t| t.1)
    }
    fn next(&mut self) -> Result<Tok, String> {
        let t = self.peek().cloned().ok_or("unexpected end of file")?;
        self.i += 1;
        Ok(t)
    }
    fn is(&self, kw: &str) -> bool {
        matches!(self.peek(), Some(Tok::Ident(s)) if s == kw) || matches!(self.peek(), Some(Tok::Sym(s)) if *s == kw)
    }
    fn expect(&mut self, kw: &str) -> Result<(), String> {
        if self.is(kw) {
            self.i += 1;
            Ok(())
        } else {
            Err(format!("line {}: expected {kw}, found {:?}", self.line(), self.peek()))
        }
    }
    /// The `;` after `END_IF` or `END_STRUCT`: the grammar's, which strict
    /// mode requires and TwinCAT lets go.
    fn end_semicolon(&mut self, what: &str) -> Result<(), String> {
        if self.is(";") {
            self.i += 1;
        } else if self.strict {
            return Err(format!("line {}: {what} without its ';' (strict IEC 61131-3)", self.t[self.i - 1].1));
        }
        Ok(())
    }
    fn ident(&mut self) -> Result<String, String> {
        match self.next()? {
            Tok::Ident(s) => Ok(s),
            t => Err(format!("line {}: expected a name, found {t:?}", self.line())),
        }
    }
    fn int(&mut self) -> Result<usize, String> {
        match self.next()? {
            Tok::Num(v, Lit::Int) => Ok(v as usize),
            t => Err(format!("line {}: expected an integer, found {t:?}", self.line())),
        }
    }
    fn ty(&mut self) -> Result<Ty, String> {
        let name = self.ident()?;
        self.single |= name == "REAL";
        Ok(match name.as_str() {
            "LREAL" | "REAL" => Ty::Real,
            "BOOL" => Ty::Bool,
            "INT" => Ty::Int,
            "ARRAY" => {
                self.expect("[")?;
                let lo = self.int()?;
                self.expect("..")?;
                let hi = self.int()?;
                self.expect("]")?;
                self.expect("OF")?;
                let elem = self.ident()?;
                self.single |= elem == "REAL";
                if lo != 0 || !(elem == "LREAL" || elem == "REAL") {
                    return Err("only ARRAY[0..n] OF LREAL/REAL".into());
                }
                Ty::Array(hi + 1)
            }
            _ => Ty::Named(name),
        })
    }
    /// `a, b : T;` declarations up to END_VAR, of `function`.
    fn decls(&mut self, function: &str, out: &mut Vec<(String, Ty)>) -> Result<(), String> {
        while !self.is("END_VAR") {
            let line = self.line();
            let mut names = vec![self.ident()?];
            while self.is(",") {
                self.i += 1;
                names.push(self.ident()?);
            }
            self.expect(":")?;
            let ty = self.ty()?;
            if self.strict && matches!(ty, Ty::Array(_)) {
                // Two anonymous ARRAY declarations are two types: what one
                // function passes another must be one named type.
                return Err(format!(
                    "line {line}: {function} declares {} with an anonymous ARRAY type (strict IEC 61131-3 passes \
                     named types)",
                    names.join(", ")
                ));
            }
            self.expect(";")?;
            out.extend(names.into_iter().map(|n| (n, ty.clone())));
        }
        self.expect("END_VAR")
    }
    fn statements(&mut self, end: &[&str]) -> Result<Vec<St>, String> {
        let mut v = Vec::new();
        while !end.iter().any(|e| self.is(e)) {
            if self.is("IF") {
                self.i += 1;
                let mut arms = Vec::new();
                let c = self.expr()?;
                self.expect("THEN")?;
                arms.push((c, self.statements(&["ELSIF", "ELSE", "END_IF"])?));
                let mut other = Vec::new();
                loop {
                    if self.is("ELSIF") {
                        self.i += 1;
                        let c = self.expr()?;
                        self.expect("THEN")?;
                        arms.push((c, self.statements(&["ELSIF", "ELSE", "END_IF"])?));
                    } else if self.is("ELSE") {
                        self.i += 1;
                        other = self.statements(&["END_IF"])?;
                    } else {
                        break;
                    }
                }
                self.expect("END_IF")?;
                self.end_semicolon("END_IF")?;
                v.push(St::If(arms, other));
            } else {
                let lhs = self.postfix()?;
                self.expect(":=")?;
                let rhs = self.expr()?;
                self.expect(";")?;
                v.push(St::Assign(lhs, rhs));
            }
        }
        Ok(v)
    }
    fn expr(&mut self) -> Result<Ex, String> {
        self.binary(0)
    }
    fn binary(&mut self, level: usize) -> Result<Ex, String> {
        const LEVELS: [&[&str]; 5] = [&["OR"], &["AND"], &["=", "<>", "<", ">", "<=", ">="], &["+", "-"], &["*", "/"]];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        while let Some(op) = LEVELS[level].iter().find(|op| self.is(op)) {
            self.i += 1;
            let rhs = self.binary(level + 1)?;
            lhs = Ex::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> Result<Ex, String> {
        if self.is("-") {
            self.i += 1;
            return Ok(Ex::Neg(Box::new(self.unary()?)));
        }
        if self.is("NOT") {
            self.i += 1;
            return Ok(Ex::Not(Box::new(self.unary()?)));
        }
        self.postfix()
    }
    fn postfix(&mut self) -> Result<Ex, String> {
        let line = self.line();
        let mut e = match self.next()? {
            Tok::Num(v, kind) => {
                if self.strict && kind != Lit::Typed && self.in_index == 0 {
                    return Err(format!(
                        "line {line}: the untyped literal {v} (strict IEC 61131-3: LREAL#, REAL#, INT#)"
                    ));
                }
                Ex::Num(v)
            }
            Tok::Sym("(") => {
                let e = self.expr()?;
                self.expect(")")?;
                e
            }
            Tok::Ident(s) if s == "TRUE" => Ex::Bool(true),
            Tok::Ident(s) if s == "FALSE" => Ex::Bool(false),
            Tok::Ident(s) if self.is("(") => {
                self.i += 1;
                let mut args = Vec::new();
                while !self.is(")") {
                    let (name, output) = match (self.t.get(self.i), self.t.get(self.i + 1)) {
                        (Some((Tok::Ident(n), _)), Some((Tok::Sym(sym @ (":=" | "=>")), _))) => {
                            let named = (Some(n.clone()), *sym == "=>");
                            self.i += 2;
                            named
                        }
                        _ => (None, false),
                    };
                    let value = if output { self.postfix()? } else { self.expr()? };
                    args.push(Arg { name, output, value });
                    if self.is(",") {
                        self.i += 1;
                    }
                }
                self.i += 1;
                Ex::Call(s, args)
            }
            Tok::Ident(s) => Ex::Var(s),
            t => return Err(format!("line {line}: unexpected {t:?} in an expression")),
        };
        loop {
            if self.is("[") {
                self.i += 1;
                self.in_index += 1;
                let ix = self.expr()?;
                self.in_index -= 1;
                self.expect("]")?;
                e = Ex::Index(Box::new(e), Box::new(ix));
            } else if self.is(".") {
                self.i += 1;
                e = Ex::Field(Box::new(e), self.ident()?);
            } else {
                return Ok(e);
            }
        }
    }
}

/// The variables `body` reads or writes, by name (not the functions it calls).
fn names(body: &[St], out: &mut Vec<String>) {
    fn ex(e: &Ex, out: &mut Vec<String>) {
        match e {
            Ex::Var(n) => out.push(n.clone()),
            Ex::Index(a, b) | Ex::Bin(_, a, b) => {
                ex(a, out);
                ex(b, out);
            }
            Ex::Field(a, _) | Ex::Neg(a) | Ex::Not(a) => ex(a, out),
            Ex::Call(_, args) => args.iter().for_each(|a| ex(&a.value, out)),
            Ex::Num(_) | Ex::Bool(_) => {}
        }
    }
    for s in body {
        match s {
            St::Assign(a, b) => {
                ex(a, out);
                ex(b, out);
            }
            St::If(arms, other) => {
                for (c, b) in arms {
                    ex(c, out);
                    names(b, out);
                }
                names(other, out);
            }
        }
    }
}

impl Program {
    /// Parses the files' texts, in order, as strict IEC 61131-3.
    pub fn parse(texts: &[&str]) -> Result<Program, String> {
        Self::parse_as(texts, true)
    }

    /// Parses the files' texts, in order, with what TwinCAT and CODESYS let
    /// pass and strict IEC 61131-3 does not.
    pub fn parse_lenient(texts: &[&str]) -> Result<Program, String> {
        Self::parse_as(texts, false)
    }

    fn parse_as(texts: &[&str], strict: bool) -> Result<Program, String> {
        let mut prog = Program::default();
        for text in texts {
            if strict {
                if let Some((n, l)) = text.lines().enumerate().find(|(_, l)| l.chars().count() > MAX_LINE) {
                    return Err(format!("line {}: {} characters, more than {MAX_LINE}", n + 1, l.chars().count()));
                }
            }
            let mut p = Parser { t: lex(text)?, i: 0, single: false, strict, in_index: 0 };
            while p.peek().is_some() {
                if p.is("TYPE") {
                    p.i += 1;
                    let name = p.ident()?;
                    p.expect(":")?;
                    if p.is("ARRAY") {
                        let Ty::Array(n) = p.ty()? else { return Err(format!("the type {name}")) };
                        p.expect(";")?;
                        p.expect("END_TYPE")?;
                        prog.arrays.insert(name, n);
                        continue;
                    }
                    p.expect("STRUCT")?;
                    let mut fields = Vec::new();
                    while !p.is("END_STRUCT") {
                        let f = p.ident()?;
                        p.expect(":")?;
                        let ty = p.ty()?;
                        p.expect(";")?;
                        fields.push((f, ty));
                    }
                    p.expect("END_STRUCT")?;
                    p.end_semicolon("END_STRUCT")?;
                    p.expect("END_TYPE")?;
                    prog.types.insert(name, fields);
                } else if p.is("VAR_GLOBAL") {
                    p.i += 1;
                    p.expect("CONSTANT")?;
                    while !p.is("END_VAR") {
                        let name = p.ident()?;
                        p.expect(":")?;
                        p.expect("INT")?;
                        p.expect(":=")?;
                        let v = p.int()?;
                        p.expect(";")?;
                        prog.constants.insert(name, v as f64);
                    }
                    p.expect("END_VAR")?;
                } else if p.is("FUNCTION") {
                    p.i += 1;
                    let name = p.ident()?;
                    p.expect(":")?;
                    let ret = p.ty()?;
                    let (mut params, mut locals) = (Vec::new(), vec![(name.clone(), ret)]);
                    let mut pass = Vec::new();
                    loop {
                        let kind = match p.peek() {
                            Some(Tok::Ident(k)) if k == "VAR_INPUT" => Some(Pass::Input),
                            Some(Tok::Ident(k)) if k == "VAR_IN_OUT" => Some(Pass::InOut),
                            Some(Tok::Ident(k)) if k == "VAR_OUTPUT" => Some(Pass::Output),
                            _ => None,
                        };
                        if let Some(kind) = kind {
                            p.i += 1;
                            p.decls(&name, &mut params)?;
                            pass.resize(params.len(), kind);
                        } else if p.is("VAR") {
                            p.i += 1;
                            p.decls(&name, &mut locals)?;
                        } else {
                            break;
                        }
                    }
                    let body = p.statements(&["END_FUNCTION"])?;
                    p.expect("END_FUNCTION")?;
                    prog.functions.insert(name, Function { params, pass, locals, body });
                } else {
                    return Err(format!("line {}: unexpected {:?} at the top level", p.line(), p.peek()));
                }
            }
            prog.single |= p.single;
        }
        if strict {
            // A function reads only its own variables: IEC 61131-3 gives
            // functions no access to globals.
            let mut sorted: Vec<_> = prog.functions.iter().collect();
            sorted.sort_by_key(|f| f.0);
            for (name, f) in sorted {
                let mut used = Vec::new();
                names(&f.body, &mut used);
                let own = |n: &String| f.params.iter().chain(&f.locals).any(|v| &v.0 == n);
                if let Some(global) = used.iter().find(|n| !own(n) && prog.constants.contains_key(*n)) {
                    return Err(format!("FUNCTION {name} reads the global {global} (strict IEC 61131-3)"));
                }
            }
        }
        Ok(prog)
    }

    /// `v` in the files' precision.
    fn round(&self, v: f64) -> f64 {
        if self.single {
            v as f32 as f64
        } else {
            v
        }
    }

    /// A zero value of `ty`.
    fn zero(&self, ty: &Ty) -> Result<Value, String> {
        Ok(match ty {
            Ty::Real | Ty::Int => Value::Real(0.0),
            Ty::Bool => Value::Bool(false),
            Ty::Array(n) => Value::Array(vec![0.0; *n]),
            Ty::Named(n) if self.arrays.contains_key(n) => Value::Array(vec![0.0; self.arrays[n]]),
            Ty::Named(n) => {
                let fields = self.types.get(n).ok_or(format!("unknown type {n}"))?;
                Value::Struct(
                    fields.iter().map(|(f, t)| Ok((f.clone(), self.zero(t)?))).collect::<Result<_, String>>()?,
                )
            }
        })
    }

    /// A struct of type `name` with the real fields `values` (by field name, any case).
    pub fn make(&self, name: &str, values: &[(&str, f64)]) -> Result<Value, String> {
        let mut v = self.zero(&Ty::Named(name.to_uppercase()))?;
        if let Value::Struct(m) = &mut v {
            for (k, x) in values {
                *m.get_mut(&k.to_uppercase()).ok_or(format!("{name} has no field {k}"))? = Value::Real(*x);
            }
        }
        Ok(v)
    }

    /// Calls `name` with `args` (positionally: its inputs, then its
    /// in-outs) and returns its result and every parameter's value after
    /// the call, outputs included, in the order of their declarations.
    pub fn call(&self, name: &str, args: Vec<Value>) -> Result<(Value, Vec<Value>), String> {
        let f = self.functions.get(&name.to_uppercase()).ok_or(format!("no function {name}"))?;
        let given: Vec<&String> =
            f.params.iter().zip(&f.pass).filter(|p| *p.1 != Pass::Output).map(|p| &p.0 .0).collect();
        if args.len() != given.len() {
            return Err(format!("{name} takes {} arguments, given {}", given.len(), args.len()));
        }
        self.invoke(name, f, given.into_iter().cloned().zip(args).collect())
    }

    /// Runs `f` with the named arguments `args` (every `VAR_IN_OUT` one
    /// given, no output; a missing input is zero, or `FALSE`, and every
    /// output starts at zero).
    fn invoke(&self, name: &str, f: &Function, args: Vec<(String, Value)>) -> Result<(Value, Vec<Value>), String> {
        let mut vars: HashMap<String, Value> = HashMap::new();
        for (n, a) in args {
            match f.params.iter().position(|p| p.0 == n) {
                None => return Err(format!("{name} has no parameter {n}")),
                Some(i) if f.pass[i] == Pass::Output => return Err(format!("{name}: the output {n} given with :=")),
                Some(_) => {}
            }
            if vars.insert(n.clone(), a).is_some() {
                return Err(format!("{name}: {n} given twice"));
            }
        }
        for ((n, t), pass) in f.params.iter().zip(&f.pass) {
            if !vars.contains_key(n) {
                if *pass == Pass::InOut {
                    return Err(format!("{name}: the VAR_IN_OUT {n} is not given"));
                }
                vars.insert(n.clone(), self.zero(t)?);
            }
        }
        for (n, t) in &f.locals {
            vars.insert(n.clone(), self.zero(t)?);
        }
        self.run(&f.body, &mut vars)?;
        let ret = vars.get(&name.to_uppercase()).cloned().ok_or("no result")?;
        Ok((ret, f.params.iter().map(|(n, _)| vars[n].clone()).collect()))
    }

    fn run(&self, body: &[St], vars: &mut HashMap<String, Value>) -> Result<(), String> {
        for s in body {
            match s {
                St::Assign(lhs, Ex::Call(name, args)) if args.iter().any(|a| a.name.is_some()) => {
                    let f = self.functions.get(name).ok_or(format!("no function {name}"))?;
                    let mut given = Vec::new();
                    for a in args.iter().filter(|a| !a.output) {
                        let n = a.name.clone().ok_or(format!("{name}: a formal call with a positional argument"))?;
                        given.push((n, self.eval(&a.value, vars)?));
                    }
                    let (ret, after) = self.invoke(name, f, given)?;
                    // The VAR_IN_OUT arguments, passed by reference, keep
                    // what the call wrote; the outputs bound with => are copied out.
                    for (((p, _), pass), value) in f.params.iter().zip(&f.pass).zip(after) {
                        let Some(a) = args.iter().find(|a| a.name.as_ref() == Some(p)) else { continue };
                        match (pass, a.output) {
                            (Pass::InOut, false) | (Pass::Output, true) => *self.place(&a.value, vars)? = value,
                            (Pass::Input, false) => {}
                            _ => return Err(format!("{name}: {p} bound with the wrong one of := and =>")),
                        }
                    }
                    *self.place(lhs, vars)? = ret;
                }
                St::Assign(Ex::Index(a, ix), rhs) => {
                    let v = self.eval(rhs, vars)?;
                    let i = match self.eval(ix, vars)? {
                        Value::Real(i) => i as usize,
                        _ => return Err("a non-numeric index".into()),
                    };
                    match (self.place(a, vars)?, v) {
                        (Value::Array(arr), Value::Real(x)) => {
                            let len = arr.len();
                            *arr.get_mut(i).ok_or(format!("index {i} out of 0..{len}"))? = x;
                        }
                        _ => return Err("an element assignment that is not a real into an array".into()),
                    }
                }
                St::Assign(lhs, rhs) => {
                    let v = self.eval(rhs, vars)?;
                    *self.place(lhs, vars)? = v;
                }
                St::If(arms, other) => {
                    let mut done = false;
                    for (c, b) in arms {
                        if self.eval(c, vars)? == Value::Bool(true) {
                            self.run(b, vars)?;
                            done = true;
                            break;
                        }
                    }
                    if !done {
                        self.run(other, vars)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The storage an assignment writes: a variable or a struct field (an
    /// array element is written by `run`, through its array's place).
    fn place<'v>(&self, e: &Ex, vars: &'v mut HashMap<String, Value>) -> Result<&'v mut Value, String> {
        match e {
            Ex::Var(n) => vars.get_mut(n).ok_or(format!("unknown variable {n}")),
            Ex::Field(s, f) => match self.place(s, vars)? {
                Value::Struct(m) => m.get_mut(f).ok_or(format!("no field {f}")),
                _ => Err("a field of a non-struct".into()),
            },
            _ => Err("not assignable".into()),
        }
    }

    /// The stored value a variable, field or array names, read in place:
    /// reading `k.c[7]` copies one number, not the coefficients.
    fn stored<'v>(&self, e: &Ex, vars: &'v HashMap<String, Value>) -> Result<&'v Value, String> {
        match e {
            Ex::Var(n) => vars.get(n).ok_or(format!("unknown variable {n}")),
            Ex::Field(s, f) => match self.stored(s, vars)? {
                Value::Struct(m) => m.get(f).ok_or(format!("no field {f}")),
                _ => Err("a field of a non-struct".into()),
            },
            _ => Err("an index or field of a value that is not stored".into()),
        }
    }

    fn eval(&self, e: &Ex, vars: &HashMap<String, Value>) -> Result<Value, String> {
        let real = |v: Value| match v {
            Value::Real(x) => Ok(x),
            other => Err(format!("expected a number, found {other:?}")),
        };
        let boolean = |v: Value| match v {
            Value::Bool(b) => Ok(b),
            other => Err(format!("expected a boolean, found {other:?}")),
        };
        Ok(match e {
            Ex::Num(v) => Value::Real(self.round(*v)),
            Ex::Bool(b) => Value::Bool(*b),
            Ex::Var(n) => match vars.get(n) {
                Some(v) => v.clone(),
                None => Value::Real(*self.constants.get(n).ok_or(format!("unknown name {n}"))?),
            },
            Ex::Index(a, ix) => {
                let i = real(self.eval(ix, vars)?)? as usize;
                match self.stored(a, vars)? {
                    Value::Array(v) => Value::Real(*v.get(i).ok_or(format!("index {i} out of range"))?),
                    _ => return Err("an index of a non-array".into()),
                }
            }
            Ex::Field(..) => self.stored(e, vars)?.clone(),
            Ex::Neg(a) => Value::Real(-real(self.eval(a, vars)?)?),
            Ex::Not(a) => Value::Bool(!boolean(self.eval(a, vars)?)?),
            Ex::Bin(op, a, b) => {
                let (x, y) = (self.eval(a, vars)?, self.eval(b, vars)?);
                match *op {
                    "AND" => Value::Bool(boolean(x)? && boolean(y)?),
                    "OR" => Value::Bool(boolean(x)? || boolean(y)?),
                    _ => {
                        let (x, y) = (real(x)?, real(y)?);
                        // As a PLC with floating-point traps on stops: a
                        // division by zero, and an ordered comparison with
                        // a NaN (IEEE's invalid operation), are errors.
                        if *op == "/" && y == 0.0 {
                            return Err(format!("division by zero ({x} / 0)"));
                        }
                        if matches!(*op, "<" | ">" | "<=" | ">=") && (x.is_nan() || y.is_nan()) {
                            return Err(format!("ordered comparison {op} with NaN"));
                        }
                        match *op {
                            "+" => Value::Real(self.round(x + y)),
                            "-" => Value::Real(self.round(x - y)),
                            "*" => Value::Real(self.round(x * y)),
                            "/" => Value::Real(self.round(x / y)),
                            "<" => Value::Bool(x < y),
                            ">" => Value::Bool(x > y),
                            "<=" => Value::Bool(x <= y),
                            ">=" => Value::Bool(x >= y),
                            "=" => Value::Bool(x == y),
                            "<>" => Value::Bool(x != y),
                            _ => return Err(format!("operator {op}")),
                        }
                    }
                }
            }
            Ex::Call(f, args) => {
                let builtin: Option<fn(f64) -> f64> = match f.as_str() {
                    "ABS" => Some(f64::abs),
                    "SQRT" => Some(f64::sqrt),
                    "SIN" => Some(f64::sin),
                    "COS" => Some(f64::cos),
                    "ASIN" => Some(f64::asin),
                    "ACOS" => Some(f64::acos),
                    "ATAN" => Some(f64::atan),
                    _ => None,
                };
                if let Some(g) = builtin {
                    let [Arg { name: None, value: a, .. }] = args.as_slice() else {
                        return Err(format!("{f} takes one argument"));
                    };
                    let v = real(self.eval(a, vars)?)?;
                    // Outside the function's domain: the invalid operation a
                    // PLC with traps on stops at.
                    let outside = match f.as_str() {
                        "SQRT" => v < 0.0,
                        "ASIN" | "ACOS" => v.abs() > 1.0,
                        "SIN" | "COS" => v.is_infinite(),
                        _ => false,
                    };
                    if outside || v.is_nan() && f != "ABS" {
                        return Err(format!("{f}({v}) is an invalid operation"));
                    }
                    return Ok(Value::Real(self.round(g(v))));
                }
                if args.iter().any(|a| a.name.is_some()) {
                    return Err(format!("a formal call of {f} inside an expression"));
                }
                let values = args.iter().map(|a| self.eval(&a.value, vars)).collect::<Result<Vec<_>, _>>()?;
                self.call(f, values)?.0
            }
        })
    }
}
