//! Reading robot parameter files.

use delta_runtime::{Params, ParamsFile};
use std::path::Path;

/// The parameters in `path` (TOML), validated; the D3-1200 when `path` is `None`.
/// Errors name the file and the offending key.
pub fn load(path: Option<&Path>) -> Result<Params, String> {
    let Some(path) = path else { return Ok(Params::d3_1200()) };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let file: ParamsFile = toml::from_str(&text).map_err(|e| describe(path, &text, &e))?;
    let params = Params::from(file);
    params.validate().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(params)
}

/// `file:line: key 'k': message`, from the span the TOML error points at.
fn describe(path: &Path, text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else { return format!("{}: {}", path.display(), e.message()) };
    let line_no = text[..span.start.min(text.len())].matches('\n').count() + 1;
    let line = text.lines().nth(line_no - 1).unwrap_or("");
    match line.split_once('=') {
        Some((key, _)) if !e.message().contains('`') => {
            format!("{}: line {line_no}: key '{}': {}", path.display(), key.trim(), e.message())
        }
        _ => format!("{}: line {line_no}: {}", path.display(), e.message()),
    }
}
