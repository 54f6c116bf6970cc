//! RON text → the raw file structs ([`super::file`]), and back.
//!
//! Options may be written bare (`tissue: (..)`, no `Some(..)`: RON's `implicit_some`).
//! A parse error names the file, line and column, and the field being read when RON's own
//! message does not ("Expected float (in field `width_mm`)").

use super::file::SceneFile;
use crate::error::SceneError;

/// Write a raw scene back as RON (bare options, unset fields left out), e.g. an optimised design.
pub fn to_ron(raw: &SceneFile) -> Result<String, ron::Error> {
    let cfg = ron::ser::PrettyConfig::default()
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME)
        .struct_names(true);
    ron::ser::to_string_pretty(raw, cfg)
}

/// Where and why RON text does not parse: the 1-based line and column, and RON's message,
/// naming the field being read when RON's own message does not.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RonError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What is wrong there.
    pub message: String,
}

/// Parse RON text (implicit `Some`) into any of the workspace's file structs (a scene, a design
/// space, a population); each crate wraps the [`RonError`] in its own error with the file name.
pub fn parse_ron<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, RonError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<T>(text)
        .map_err(|e| {
            let (line, col) = (e.span.start.line, e.span.start.col);
            let mut message = e.code.to_string();
            if let Some(field) = field_near(text, line, col) {
                if !message.contains(&format!("`{field}`")) {
                    message = format!("{message} (in field `{field}`)");
                }
            }
            RonError { line, col, message }
        })
}

/// Parse RON text into the raw scene (implicit `Some`); `file` names the text in errors.
pub fn parse_scene(text: &str, file: &str) -> Result<SceneFile, SceneError> {
    parse_ron(text).map_err(|e: RonError| SceneError::Parse {
        file: file.to_string(),
        line: e.line,
        col: e.col,
        message: e.message,
    })
}

/// The `name:` field whose value starts before `(line, col)` on that line, if any: so that
/// "Expected float" can say which field it was reading. `line` and `col` count from 1.
pub fn field_near(text: &str, line: usize, col: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let upto: String = l.chars().take(col.saturating_sub(1)).collect();
    // `rfind` gives a byte offset of `:` (one byte) inside `upto`: a char boundary
    let colon = upto.rfind(':')?;
    let name: String = upto[..colon]
        .trim_end()
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!name.is_empty()).then_some(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_near_names_the_field_before_the_column() {
        let text = "Cuff(\n    width_mm: \"forty\", x: 1)";
        assert_eq!(field_near(text, 2, 15).as_deref(), Some("width_mm"));
        assert_eq!(field_near(text, 0, 3), None);
        assert_eq!(field_near(text, 9, 3), None);
        assert_eq!(field_near("(1, 2)", 1, 4), None);
    }
}
