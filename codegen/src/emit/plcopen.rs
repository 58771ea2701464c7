//! The Structured Text program as a PLCopen XML project (TC6 XML, version
//! 2.01), the exchange format CODESYS and TwinCAT import: each `TYPE` (a
//! struct or a named array) a `dataType`, each `FUNCTION` a `pou` whose body
//! is its ST text, and the status constants a constant `globalVars` list of
//! one configuration.
//!
//! It is built from the ST backend's files, which it reads back with a
//! reader of exactly the declarations that backend writes (anything else is
//! an error, not a guess), so the two forms cannot drift apart: the bodies
//! are the same text. The file header's date is fixed, so that generating
//! twice gives the same bytes.

use super::File;

/// A declared variable: name, type as written in ST, comment.
#[derive(Debug)]
struct Var {
    name: String,
    ty: String,
    value: Option<String>,
    comment: String,
}

#[derive(Debug)]
enum Unit {
    Struct {
        name: String,
        doc: String,
        fields: Vec<Var>,
    },
    /// A named array type: its name, comment and type as written in ST.
    Array {
        name: String,
        doc: String,
        ty: String,
    },
    Constants {
        vars: Vec<Var>,
    },
    Function {
        name: String,
        doc: String,
        ret: String,
        blocks: Vec<(String, Vec<Var>)>,
        body: String,
    },
}

/// The declarations of one `VAR...`/`STRUCT` block's lines,
/// `    a, b : T; (* comment *)` or `    A : INT := 3;`.
fn var_line(line: &str) -> Result<Vec<Var>, String> {
    let bad = || format!("PLCopen export: cannot read the declaration {line:?}");
    let (decl, comment) = match line.split_once("(*") {
        Some((d, c)) => (d.trim(), c.trim().strip_suffix("*)").ok_or_else(bad)?.trim().to_string()),
        None => (line.trim(), String::new()),
    };
    let decl = decl.strip_suffix(';').ok_or_else(bad)?;
    let (names, ty) = decl.split_once(" : ").ok_or_else(bad)?;
    let (ty, value) = match ty.split_once(" := ") {
        Some((t, v)) => (t.trim().to_string(), Some(v.trim().to_string())),
        None => (ty.trim().to_string(), None),
    };
    Ok(names
        .split(", ")
        .map(|n| Var { name: n.trim().to_string(), ty: ty.clone(), value: value.clone(), comment: comment.clone() })
        .collect())
}

/// The units of one ST file, in order.
fn units(text: &str) -> Result<Vec<Unit>, String> {
    let mut lines = text.lines().peekable();
    let mut out = Vec::new();
    let mut doc = String::new();
    let unexpected = |l: &str| format!("PLCopen export: unexpected line {l:?}");
    while let Some(line) = lines.next() {
        if line.trim().is_empty() {
            continue;
        }
        if line.starts_with("(*") {
            let mut text = line.to_string();
            while !text.trim_end().ends_with("*)") {
                text += "\n";
                text += lines.next().ok_or("PLCopen export: an unterminated comment")?;
            }
            let inner = text.trim().trim_start_matches("(*").trim_end_matches("*)");
            doc = inner.lines().map(str::trim).collect::<Vec<_>>().join("\n").trim().to_string();
        } else if let Some((name, ty)) = line.strip_prefix("TYPE ").and_then(|r| r.split_once(" : ")) {
            let ty = ty.strip_suffix(';').ok_or_else(|| unexpected(line))?.to_string();
            if lines.next() != Some("END_TYPE") {
                return Err(format!("PLCopen export: {name} has no END_TYPE"));
            }
            out.push(Unit::Array { name: name.to_string(), doc: std::mem::take(&mut doc), ty });
        } else if let Some(rest) = line.strip_prefix("TYPE ") {
            let name = rest.strip_suffix(" :").ok_or_else(|| unexpected(line))?.to_string();
            if lines.next() != Some("STRUCT") {
                return Err(unexpected(line));
            }
            let mut fields = Vec::new();
            for l in lines.by_ref() {
                if l == "END_STRUCT;" {
                    break;
                }
                fields.extend(var_line(l)?);
            }
            if lines.next() != Some("END_TYPE") {
                return Err(format!("PLCopen export: {name} has no END_TYPE"));
            }
            out.push(Unit::Struct { name, doc: std::mem::take(&mut doc), fields });
        } else if line == "VAR_GLOBAL CONSTANT" {
            let mut vars = Vec::new();
            for l in lines.by_ref() {
                if l == "END_VAR" {
                    break;
                }
                vars.extend(var_line(l)?);
            }
            doc.clear();
            out.push(Unit::Constants { vars });
        } else if let Some(rest) = line.strip_prefix("FUNCTION ") {
            let (name, ret) = rest.split_once(" : ").ok_or_else(|| unexpected(line))?;
            let mut blocks = Vec::new();
            while let Some(&kind) = lines.peek() {
                if !matches!(kind, "VAR_INPUT" | "VAR_IN_OUT" | "VAR_OUTPUT" | "VAR") {
                    break;
                }
                lines.next();
                let mut vars = Vec::new();
                for l in lines.by_ref() {
                    if l == "END_VAR" {
                        break;
                    }
                    vars.extend(var_line(l)?);
                }
                blocks.push((kind.to_string(), vars));
            }
            let mut body = String::new();
            for l in lines.by_ref() {
                if l == "END_FUNCTION" {
                    break;
                }
                body += l;
                body += "\n";
            }
            let (name, ret) = (name.to_string(), ret.to_string());
            out.push(Unit::Function { name, doc: std::mem::take(&mut doc), ret, blocks, body });
        } else {
            return Err(unexpected(line));
        }
    }
    Ok(out)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The XML of an ST type: `LREAL`, `ARRAY[0..2] OF LREAL`, a derived name.
fn xml_type(ty: &str) -> Result<String, String> {
    const ELEMENTARY: [&str; 4] = ["LREAL", "REAL", "INT", "BOOL"];
    if ELEMENTARY.contains(&ty) {
        return Ok(format!("<{ty}/>"));
    }
    if let Some(rest) = ty.strip_prefix("ARRAY[0..") {
        let (upper, base) = rest.split_once("] OF ").ok_or(format!("PLCopen export: the type {ty}"))?;
        let upper: usize = upper.parse().map_err(|_| format!("PLCopen export: the type {ty}"))?;
        return Ok(format!(
            "<array><dimension lower=\"0\" upper=\"{upper}\"/><baseType>{}</baseType></array>",
            xml_type(base)?
        ));
    }
    if ty.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Ok(format!("<derived name=\"{ty}\"/>"));
    }
    Err(format!("PLCopen export: the type {ty}"))
}

fn xhtml(text: &str) -> String {
    format!("<xhtml xmlns=\"http://www.w3.org/1999/xhtml\">{}</xhtml>", escape(text))
}

fn variable(v: &Var, indent: &str) -> Result<String, String> {
    let mut s = format!("{indent}<variable name=\"{}\">\n{indent}  <type>{}</type>\n", v.name, xml_type(&v.ty)?);
    if let Some(value) = &v.value {
        s += &format!("{indent}  <initialValue><simpleValue value=\"{}\"/></initialValue>\n", escape(value));
    }
    if !v.comment.is_empty() {
        s += &format!("{indent}  <documentation>{}</documentation>\n", xhtml(&v.comment));
    }
    Ok(s + &format!("{indent}</variable>\n"))
}

/// `project.xml` for the ST files `files` (the common file first, as the
/// backend writes them); `name` names the project.
pub(crate) fn project(files: &[File], name: &str) -> Result<File, String> {
    let mut types = String::new();
    let mut pous = String::new();
    let mut constants = String::new();
    for f in files {
        for unit in units(&f.text).map_err(|e| format!("{}: {e}", f.path))? {
            match unit {
                Unit::Struct { name, doc, fields } => {
                    types += &format!("      <dataType name=\"{name}\">\n        <baseType>\n          <struct>\n");
                    for v in &fields {
                        types += &variable(v, "            ")?;
                    }
                    types += "          </struct>\n        </baseType>\n";
                    types += &format!("        <documentation>{}</documentation>\n      </dataType>\n", xhtml(&doc));
                }
                Unit::Array { name, doc, ty } => {
                    types +=
                        &format!("      <dataType name=\"{name}\">\n        <baseType>{}</baseType>\n", xml_type(&ty)?);
                    types += &format!("        <documentation>{}</documentation>\n      </dataType>\n", xhtml(&doc));
                }
                Unit::Constants { vars } => {
                    for v in &vars {
                        constants += &variable(v, "          ")?;
                    }
                }
                Unit::Function { name, doc, ret, blocks, body } => {
                    pous += &format!("      <pou name=\"{name}\" pouType=\"function\">\n        <interface>\n");
                    pous += &format!("          <returnType>{}</returnType>\n", xml_type(&ret)?);
                    for (kind, vars) in &blocks {
                        let tag = match kind.as_str() {
                            "VAR_INPUT" => "inputVars",
                            "VAR_IN_OUT" => "inOutVars",
                            "VAR_OUTPUT" => "outputVars",
                            _ => "localVars",
                        };
                        pous += &format!("          <{tag}>\n");
                        for v in vars {
                            pous += &variable(v, "            ")?;
                        }
                        pous += &format!("          </{tag}>\n");
                    }
                    pous += "        </interface>\n        <body>\n";
                    pous += &format!("          <ST>{}</ST>\n        </body>\n", xhtml(&body));
                    pous += &format!("        <documentation>{}</documentation>\n      </pou>\n", xhtml(&doc));
                }
            }
        }
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    s += "<project xmlns=\"http://www.plcopen.org/xml/tc6_0201\">\n";
    s += &format!(
        "  <fileHeader companyName=\"delta-dynamics\" productName=\"delta-codegen\" productVersion=\"{}\" \
         creationDateTime=\"2000-01-01T00:00:00\"/>\n",
        env!("CARGO_PKG_VERSION")
    );
    s += &format!("  <contentHeader name=\"{name}\">\n    <coordinateInfo>\n");
    for language in ["fbd", "ld", "sfc"] {
        s += &format!("      <{language}><scaling x=\"1\" y=\"1\"/></{language}>\n");
    }
    s += "    </coordinateInfo>\n  </contentHeader>\n";
    s += &format!("  <types>\n    <dataTypes>\n{types}    </dataTypes>\n    <pous>\n{pous}    </pous>\n  </types>\n");
    s += "  <instances>\n    <configurations>\n      <configuration name=\"delta\">\n";
    s += &format!("        <globalVars constant=\"true\">\n{constants}        </globalVars>\n");
    s += "      </configuration>\n    </configurations>\n  </instances>\n</project>\n";
    Ok(File { path: format!("{name}.xml"), text: s })
}
