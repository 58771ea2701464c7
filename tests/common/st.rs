//! An interpreter of exactly the Structured Text subset the ST backend
//! emits (written for the tests, independent of the emitter): `TYPE`
//! structs of reals and real arrays, `VAR_GLOBAL CONSTANT` integers, and
//! `FUNCTION`s with `VAR_INPUT`, `VAR_IN_OUT` and `VAR` blocks, assignments,
//! `IF`/`ELSIF`/`ELSE`, the IEC operators, the functions `ABS`, `SQRT`,
//! `SIN`, `COS`, `ASIN`, `ACOS`, `ATAN`, and calls of the file's own
//! functions, positional in expressions or formal (`name := value`) as a
//! statement's right-hand side, where a `VAR_IN_OUT` argument is written
//! back. Values are evaluated in `f64`, or rounded to `f32` after every
//! operation when the files declare `REAL` (the float build). Anything else
//! is a parse error, so that a broken file fails.

use std::collections::HashMap;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Num(f64, bool), // value, written as an integer
    Sym(&'static str),
}

fn lex(text: &str) -> Result<Vec<Tok>, String> {
    let c: Vec<char> = text.chars().collect();
    let (mut i, mut out) = (0, Vec::new());
    const SYMS: [&str; 20] =
        [":=", "<=", ">=", "<>", "..", "(", ")", "[", "]", ";", ":", ",", ".", "+", "-", "*", "/", "<", ">", "="];
    while i < c.len() {
        if c[i].is_whitespace() {
            i += 1;
        } else if c[i] == '(' && c.get(i + 1) == Some(&'*') {
            let end = (i + 2..c.len() - 1).find(|&j| c[j] == '*' && c[j + 1] == ')').ok_or("unterminated comment")?;
            i = end + 2;
        } else if c[i].is_ascii_alphabetic() || c[i] == '_' {
            let s = i;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Ident(c[s..i].iter().collect::<String>().to_uppercase()));
        } else if c[i].is_ascii_digit() {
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
            out.push(Tok::Num(t.parse().map_err(|_| format!("bad number {t}"))?, integer));
        } else {
            let rest: String = c[i..(i + 2).min(c.len())].iter().collect();
            let sym = SYMS.iter().find(|s| rest.starts_with(**s)).ok_or(format!("unexpected character {:?}", c[i]))?;
            out.push(Tok::Sym(sym));
            i += sym.len();
        }
    }
    Ok(out)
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
    Call(String, Vec<(Option<String>, Ex)>),
    Neg(Box<Ex>),
    Not(Box<Ex>),
    Bin(&'static str, Box<Ex>, Box<Ex>),
}

#[derive(Clone, Debug)]
enum St {
    Assign(Ex, Ex),
    If(Vec<(Ex, Vec<St>)>, Vec<St>),
}

#[derive(Clone, Debug)]
struct Function {
    params: Vec<(String, Ty)>,
    /// Per parameter, whether it is `VAR_IN_OUT` (passed by reference).
    in_out: Vec<bool>,
    locals: Vec<(String, Ty)>,
    body: Vec<St>,
}

/// A parsed set of files.
#[derive(Debug, Default)]
pub struct Program {
    types: HashMap<String, Vec<(String, Ty)>>,
    constants: HashMap<String, f64>,
    functions: HashMap<String, Function>,
    /// The files declare `REAL`: every result is rounded to `f32`.
    single: bool,
}

struct Parser {
    t: Vec<Tok>,
    i: usize,
    /// A `REAL` was declared.
    single: bool,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.i)
    }
    fn next(&mut self) -> Result<Tok, String> {
        let t = self.t.get(self.i).cloned().ok_or("unexpected end of file")?;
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
            Err(format!("expected {kw}, found {:?} (token {})", self.peek(), self.i))
        }
    }
    fn ident(&mut self) -> Result<String, String> {
        match self.next()? {
            Tok::Ident(s) => Ok(s),
            t => Err(format!("expected a name, found {t:?}")),
        }
    }
    fn int(&mut self) -> Result<usize, String> {
        match self.next()? {
            Tok::Num(v, true) => Ok(v as usize),
            t => Err(format!("expected an integer, found {t:?}")),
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
                if lo != 0 || !(elem == "LREAL" || elem == "REAL") {
                    return Err("only ARRAY[0..n] OF LREAL/REAL".into());
                }
                Ty::Array(hi + 1)
            }
            _ => Ty::Named(name),
        })
    }
    /// `a, b : T;` declarations up to END_VAR.
    fn decls(&mut self, out: &mut Vec<(String, Ty)>) -> Result<(), String> {
        while !self.is("END_VAR") {
            let mut names = vec![self.ident()?];
            while self.is(",") {
                self.i += 1;
                names.push(self.ident()?);
            }
            self.expect(":")?;
            let ty = self.ty()?;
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
                self.expect(";").ok();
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
        let mut e = match self.next()? {
            Tok::Num(v, _) => Ex::Num(v),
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
                    let name = match (self.t.get(self.i), self.t.get(self.i + 1)) {
                        (Some(Tok::Ident(n)), Some(Tok::Sym(":="))) => {
                            let n = n.clone();
                            self.i += 2;
                            Some(n)
                        }
                        _ => None,
                    };
                    args.push((name, self.expr()?));
                    if self.is(",") {
                        self.i += 1;
                    }
                }
                self.i += 1;
                Ex::Call(s, args)
            }
            Tok::Ident(s) => Ex::Var(s),
            t => return Err(format!("unexpected {t:?} in an expression (token {})", self.i)),
        };
        loop {
            if self.is("[") {
                self.i += 1;
                let ix = self.expr()?;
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

impl Program {
    /// Parses the files' texts, in order.
    pub fn parse(texts: &[&str]) -> Result<Program, String> {
        let mut prog = Program::default();
        for text in texts {
            let mut p = Parser { t: lex(text)?, i: 0, single: false };
            while p.peek().is_some() {
                if p.is("TYPE") {
                    p.i += 1;
                    let name = p.ident()?;
                    p.expect(":")?;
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
                    let mut in_out = Vec::new();
                    loop {
                        if p.is("VAR_INPUT") || p.is("VAR_IN_OUT") {
                            let by_reference = p.is("VAR_IN_OUT");
                            p.i += 1;
                            p.decls(&mut params)?;
                            in_out.resize(params.len(), by_reference);
                        } else if p.is("VAR") {
                            p.i += 1;
                            p.decls(&mut locals)?;
                        } else {
                            break;
                        }
                    }
                    let body = p.statements(&["END_FUNCTION"])?;
                    p.expect("END_FUNCTION")?;
                    prog.functions.insert(name, Function { params, in_out, locals, body });
                } else {
                    return Err(format!("unexpected {:?} at the top level", p.peek()));
                }
            }
            prog.single |= p.single;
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

    /// Calls `name` with `args` (positionally: inputs, then in-outs) and
    /// returns its result and the arguments' values after the call.
    pub fn call(&self, name: &str, args: Vec<Value>) -> Result<(Value, Vec<Value>), String> {
        let f = self.functions.get(&name.to_uppercase()).ok_or(format!("no function {name}"))?;
        if args.len() != f.params.len() {
            return Err(format!("{name} takes {} arguments, given {}", f.params.len(), args.len()));
        }
        self.invoke(name, f, f.params.iter().map(|p| p.0.clone()).zip(args).collect())
    }

    /// Runs `f` with the named arguments `args` (every `VAR_IN_OUT` one
    /// given; a missing input is zero, or `FALSE`).
    fn invoke(&self, name: &str, f: &Function, args: Vec<(String, Value)>) -> Result<(Value, Vec<Value>), String> {
        let mut vars: HashMap<String, Value> = HashMap::new();
        for (n, a) in args {
            if !f.params.iter().any(|p| p.0 == n) {
                return Err(format!("{name} has no parameter {n}"));
            }
            if vars.insert(n.clone(), a).is_some() {
                return Err(format!("{name}: {n} given twice"));
            }
        }
        for ((n, t), by_reference) in f.params.iter().zip(&f.in_out) {
            if !vars.contains_key(n) {
                if *by_reference {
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
                St::Assign(lhs, Ex::Call(name, args)) if args.iter().any(|a| a.0.is_some()) => {
                    let f = self.functions.get(name).ok_or(format!("no function {name}"))?;
                    let mut given = Vec::new();
                    for (n, e) in args {
                        let n = n.clone().ok_or(format!("{name}: a formal call with a positional argument"))?;
                        given.push((n, self.eval(e, vars)?));
                    }
                    let (ret, after) = self.invoke(name, f, given)?;
                    // The VAR_IN_OUT arguments, passed by reference, keep what the call wrote.
                    for (((p, _), by_reference), value) in f.params.iter().zip(&f.in_out).zip(after) {
                        if let (true, Some((_, e))) = (by_reference, args.iter().find(|a| a.0.as_ref() == Some(p))) {
                            *self.place(e, vars)? = value;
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
                    let [(None, a)] = args.as_slice() else { return Err(format!("{f} takes one argument")) };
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
                if args.iter().any(|a| a.0.is_some()) {
                    return Err(format!("a formal call of {f} inside an expression"));
                }
                let values = args.iter().map(|a| self.eval(&a.1, vars)).collect::<Result<Vec<_>, _>>()?;
                self.call(f, values)?.0
            }
        })
    }
}
