//! Errors located in a TOML file: the file, line, column and key, found
//! from the `toml` crate's own spans (so inline tables and dotted keys are
//! located as well as `[table]` headers).

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// A scene or sweep file that cannot be used, with where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file or folder could not be read.
    #[error("{path}: cannot read{what}: {reason}", what = if *.folder { " the scene folder" } else { "" })]
    Read {
        /// The file or folder.
        path: String,
        /// Whether it is a folder of scene files.
        folder: bool,
        /// The operating system's reason.
        reason: String,
    },
    /// The text is not a valid scene or sweep.
    #[error("{path}:{line}:{column}: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong: the key and what was expected.
        message: String,
    },
}

impl SceneError {
    /// `path` could not be read.
    #[must_use]
    pub fn read(path: &std::path::Path, folder: bool, e: &std::io::Error) -> Self {
        Self::Read {
            path: path.display().to_string(),
            folder,
            reason: if e.kind() == std::io::ErrorKind::InvalidData {
                "not UTF-8 text: expected a TOML file".to_owned()
            } else {
                e.to_string()
            },
        }
    }
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..floor_char_boundary(text, offset)];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// The largest char boundary at or below `offset` (spans are byte offsets).
fn floor_char_boundary(text: &str, offset: usize) -> usize {
    let mut i = offset.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The dotted path of the innermost key whose key or value contains
/// `offset`. Tables are searched whatever their own span (a `[table]`
/// header's value span need not cover its body).
fn key_path_at(table: &DeTable<'_>, offset: usize) -> Option<Vec<String>> {
    let inside = |r: &Range<usize>| r.start <= offset && offset < r.end.max(r.start + 1);
    for (key, value) in table {
        let name = key.get_ref().to_string();
        if let DeValue::Table(inner) = value.get_ref()
            && let Some(rest) = key_path_at(inner, offset)
        {
            return Some(std::iter::once(name).chain(rest).collect());
        }
        if inside(&key.span()) || inside(&value.span()) {
            return Some(vec![name]);
        }
    }
    None
}

/// The span of the key at `path`, or `None` if it is not written in the file.
fn key_span(table: &DeTable<'_>, path: &[&str]) -> Option<Range<usize>> {
    let (first, rest) = path.split_first()?;
    let (key, value) = table.iter().find(|(k, _)| k.get_ref() == first)?;
    if rest.is_empty() {
        return Some(key.span());
    }
    match value.get_ref() {
        DeValue::Table(inner) => key_span(inner, rest),
        _ => None,
    }
}

/// The key a "duplicate key" parse error points at, as written (the
/// document does not parse, so no table can name it).
fn duplicate_key(text: &str, message: &str, span: &Range<usize>) -> Option<String> {
    if !message.starts_with("duplicate key") {
        return None;
    }
    let written = text.get(span.clone())?.trim();
    (!written.is_empty()).then(|| written.to_owned())
}

/// Parse TOML into `T`, locating any error at the file, line, column and key.
///
/// # Errors
/// [`SceneError::Invalid`] at the offending place.
pub fn parse_located<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, SceneError> {
    toml::from_str(text).map_err(|e| {
        let span = e.span();
        let offset = span.as_ref().map_or(0, |s| s.start);
        let (line, column) = line_col(text, offset);
        let message = e.message().trim().to_owned();
        // no span, an empty one at the start (what toml gives for a
        // top-level field left out) or one over the whole document: the
        // error is the document's, not its first key's
        let whole =
            |s: &Range<usize>| s.start == 0 && (s.end == 0 || s.end >= text.trim_end().len());
        let key = span.as_ref().filter(|s| !whole(s)).and_then(|s| {
            DeTable::parse(text)
                .ok()
                .and_then(|t| key_path_at(t.get_ref(), offset))
                .map(|p| p.join("."))
                .or_else(|| duplicate_key(text, &message, s))
        });
        let message = match key {
            Some(key) if !message.contains(&key) => format!("`{key}`: {message}"),
            _ => message,
        };
        SceneError::Invalid {
            path: origin.to_owned(),
            line,
            column,
            message,
        }
    })
}

/// A [`SceneError`] at the place `key` of `[table]` is set (`table = ""`
/// for the top level, `key = ""` for the table itself; a dotted `key` is a
/// path into nested tables). A key left out of
/// the file (its value a default) is reported at the start of its table's
/// line, and a table left out at 1:1.
#[must_use]
pub fn error_at(text: &str, origin: &str, table: &str, key: &str, message: String) -> SceneError {
    let parsed = DeTable::parse(text).ok();
    let root = parsed.as_ref().map(toml::Spanned::get_ref);
    // A dotted key (`bumper.corner_radius_m`) is a path into nested tables.
    let path: Vec<&str> = [table, key]
        .into_iter()
        .flat_map(|s| s.split('.'))
        .filter(|s| !s.is_empty())
        .collect();
    let at_key = root.and_then(|t| key_span(t, &path));
    let (line, column) = match at_key {
        Some(span) => line_col(text, span.start),
        None => root
            .and_then(|t| key_span(t, &path[..path.len().saturating_sub(1)]))
            .map_or((1, 1), |span| (line_col(text, span.start).0, 1)),
    };
    SceneError::Invalid {
        path: origin.to_owned(),
        line,
        column,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, table: &str, key: &str) -> (usize, usize) {
        match error_at(text, "f.toml", table, key, String::new()) {
            SceneError::Invalid { line, column, .. } => (line, column),
            SceneError::Read { .. } => (0, 0),
        }
    }

    #[test]
    fn a_key_under_a_table_header_is_found_at_its_line() {
        let text = "description = \"x\"\n[robot]\nd_m = 0.02\n";
        assert_eq!(at(text, "robot", "d_m"), (3, 1));
    }

    #[test]
    fn a_dotted_key_is_found_in_its_nested_inline_table() {
        let text =
            "description = \"x\"\n[engine]\nbumper = { shape = \"ball\", corner_radius_m = 0.9 }\n";
        assert_eq!(at(text, "engine", "bumper.corner_radius_m"), (3, 28));
    }

    #[test]
    fn a_key_in_an_inline_table_is_found_where_it_is_written() {
        let text = "description = \"x\"\nrobot = { wheel_radius_m = 0.03, d_m = 0.02 }\n";
        assert_eq!(at(text, "robot", "d_m"), (2, 34));
    }

    #[test]
    fn a_dotted_key_is_found_where_it_is_written() {
        let text = "description = \"x\"\nrobot.d_m = 0.02\n";
        assert_eq!(at(text, "robot", "d_m"), (2, 7));
    }

    #[test]
    fn a_key_left_out_points_at_its_table_and_a_table_left_out_at_the_top() {
        let text = "description = \"x\"\n\n[robot]\nd_m = 0.02\n";
        assert_eq!(at(text, "robot", "l_m"), (3, 1));
        assert_eq!(at(text, "engine", "dt_s"), (1, 1));
    }

    #[test]
    fn a_type_error_inside_an_inline_table_names_the_dotted_key() {
        #[derive(Debug, serde::Deserialize)]
        #[expect(dead_code)] // only parsed
        struct T {
            a: Inner,
        }
        #[derive(Debug, serde::Deserialize)]
        #[expect(dead_code)] // only parsed
        struct Inner {
            b: f64,
        }
        let e = parse_located::<T>("a = { b = \"no\" }\n", "f.toml").unwrap_err();
        let text = e.to_string();
        assert!(
            text.starts_with("f.toml:1:") && text.contains("a.b"),
            "{text}"
        );
    }

    #[test]
    fn a_top_level_field_left_out_is_not_blamed_on_the_first_key() {
        #[derive(Debug, serde::Deserialize)]
        #[expect(dead_code)]
        struct Two {
            first: f64,
            second: f64,
        }
        let text = "first = 1.0\n\n[other]\nx = 1\n";
        let e = toml::from_str::<Two>(text).unwrap_err();
        let err = parse_located::<Two>(text, "f.toml").unwrap_err();
        assert_eq!(
            err.to_string(),
            "f.toml:1:1: missing field `second`",
            "span {:?}",
            e.span()
        );
    }

    #[test]
    fn a_key_set_twice_is_named() {
        let text = "[a]\nx = 1\nx = 2\n";
        let err = parse_located::<toml::Table>(text, "f.toml").unwrap_err();
        assert_eq!(err.to_string(), "f.toml:3:1: `x`: duplicate key");
    }

    #[test]
    fn a_read_error_has_no_invented_position() {
        let e = SceneError::read(
            std::path::Path::new("missing.toml"),
            false,
            &std::io::Error::from(std::io::ErrorKind::NotFound),
        );
        assert!(
            e.to_string().starts_with("missing.toml: cannot read: "),
            "{e}"
        );
    }
}
