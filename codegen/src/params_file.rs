//! Reading robot parameter files (TOML, the keys of docs/model.md section 2): one
//! reader for the command line and for build scripts ([`crate::Builder::params_file`]).

use delta_runtime::params::Param;
use delta_runtime::{Params, ParamsFile};
use std::path::Path;

/// The parameters in `path` (TOML), validated; the D3-1200 when `path` is `None`.
/// Errors name the file and the offending key.
pub fn load(path: Option<&Path>) -> Result<Params, String> {
    let Some(path) = path else { return Ok(Params::d3_1200()) };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    parse(&path.display().to_string(), &text)
}

/// The parameters in `text`, the contents of the file called `file`,
/// validated. Every error names the file, and the key (with its line) or the
/// line the problem is on.
pub fn parse(file: &str, text: &str) -> Result<Params, String> {
    let raw: ParamsFile = toml::from_str(text).map_err(|e| describe(file, text, &e))?;
    let defaulted_i2 = raw.given(Param::I2).is_none();
    let params = Params::from(raw);
    params.validate().map_err(|e| {
        if defaulted_i2 && e.param == Param::I2 {
            // The file has no I2: name what its default is made of.
            format!("{file}: {e}: the file gives none, and its default m2 l2^2 / 12 is {}", params.i2)
        } else {
            format!("{file}: {e}")
        }
    })?;
    Ok(params)
}

/// The parameters as a file [`parse`] reads back to the same values: every
/// key of docs/model.md section 2 and the friction arrays `fv`, `fc`, shortest
/// round-trip decimal form.
pub fn to_toml(p: &Params) -> String {
    let mut out: String =
        p.fields().iter().filter(|(k, _)| !is_friction(k)).map(|(k, v)| format!("{k} = {v:?}\n")).collect();
    let list = |v: [f64; 3]| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]);
    out.push_str(&format!("fv = {}\nfc = {}\n", list(p.fv()), list(p.fc())));
    out
}

/// Whether `field` is one of the per-joint friction fields (`fv1`..`fc3`),
/// which a file writes as the arrays `fv` and `fc`.
fn is_friction(field: &str) -> bool {
    field.len() == 3 && (field.starts_with("fv") || field.starts_with("fc"))
}

/// `file: line N: key 'k': message`, from the span the TOML error points at;
/// a missing key is reported at the table that lacks it.
fn describe(file: &str, text: &str, e: &toml::de::Error) -> String {
    let message = e.message();
    if let Some(key) = message.strip_prefix("missing field `").and_then(|m| m.split('`').next()) {
        return format!("{file}: the top-level table has no key '{key}' (required, docs/model.md section 2)");
    }
    let Some(span) = e.span() else { return format!("{file}: {message}") };
    let start = span.start.min(text.len());
    let line_no = text.as_bytes()[..start].iter().filter(|&&b| b == b'\n').count() + 1;
    let line = text.lines().nth(line_no - 1).unwrap_or("");
    match line.split_once('=') {
        Some((key, _)) if !message.contains('`') => {
            format!("{file}: line {line_no}: key '{}': {message}", key.trim())
        }
        _ => format!("{file}: line {line_no}: {message}"),
    }
}
