//! Parsing TOML text: errors name the dotted path of the offending key and its line:column.

use super::error::FieldError;
use serde::de::DeserializeOwned;

/// 1-based line and column of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Parses TOML, naming the dotted path of the offending key and its line:column on failure.
pub fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let at = inner.span().map(|s| line_column(text, s.start));
        let message = match at {
            Some((l, c)) => format!("line {l}, column {c}: {}", inner.message()),
            None => inner.message().to_string(),
        };
        FieldError {
            field: if path == "." { "(file)".into() } else { path },
            message,
        }
    })
}

/// Whether the dotted `key` is set in the TOML `text` (which parsed already).
pub(super) fn has_key(text: &str, key: &str) -> bool {
    let Ok(table) = text.parse::<toml::Table>() else {
        return false;
    };
    let mut parts = key.split('.');
    let Some(first) = parts.next() else {
        return false;
    };
    let mut value = table.get(first);
    for p in parts {
        value = value.and_then(|v| v.get(p));
    }
    value.is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let t = "a = 1\nbb = [\n";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 6), (2, 1));
        assert_eq!(line_column(t, 11), (2, 6));
    }
}
