//! fmuResourceLocation: a `file:` URI (RFC 8089) to a local directory.
//!
//! Importers differ: `file:///abs`, `file:/abs`, `file://localhost/abs`, with or
//! without percent-escapes, sometimes with raw spaces. `+` is a literal plus
//! (form-encoding does not apply to URIs).

use std::path::PathBuf;

use percent_encoding::percent_decode_str;

/// Decode to a path; `Err` says why the URI is not usable.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let scheme_len = "file:".len();
    let is_file = uri.len() >= scheme_len && uri[..scheme_len].eq_ignore_ascii_case("file:");
    if !is_file {
        return Err(format!("resource location '{uri}' is not a file: URI"));
    }
    let rest = &uri[scheme_len..];
    let path = if let Some(after) = rest.strip_prefix("//") {
        // Authority: empty or "localhost"; anything else is a remote host.
        let slash = after.find('/').unwrap_or(after.len());
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location '{uri}' names host '{host}', not a local path"
            ));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location '{uri}' has no absolute path"));
    }
    // Query and fragment are not part of a file path.
    let path = path.split(['?', '#']).next().unwrap_or(path);
    let bytes: Vec<u8> = percent_decode_str(path).collect();
    Ok(bytes_to_path(bytes))
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    use std::os::unix::ffi::OsStringExt;
    PathBuf::from(std::ffi::OsString::from_vec(bytes))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    let s = String::from_utf8_lossy(&bytes).into_owned();
    // `/C:/dir` -> `C:/dir`
    let b = s.as_bytes();
    if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        return PathBuf::from(&s[1..]);
    }
    PathBuf::from(s)
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn p(uri: &str) -> PathBuf {
        resource_path(uri).unwrap_or_else(|e| panic!("{uri}: {e}"))
    }

    #[test]
    fn forms() {
        assert_eq!(
            p("file:///tmp/fmu/resources"),
            PathBuf::from("/tmp/fmu/resources")
        );
        assert_eq!(
            p("file:/tmp/fmu/resources/"),
            PathBuf::from("/tmp/fmu/resources/")
        );
        assert_eq!(p("file://localhost/tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("FILE:///tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("file://LocalHost/tmp/x"), PathBuf::from("/tmp/x"));
    }

    #[test]
    fn escapes_spaces_plus_unicode() {
        assert_eq!(p("file:///tmp/my%20dir/r"), PathBuf::from("/tmp/my dir/r"));
        assert_eq!(p("file:///tmp/my dir/r"), PathBuf::from("/tmp/my dir/r"));
        assert_eq!(p("file:///tmp/a+b"), PathBuf::from("/tmp/a+b"));
        assert_eq!(p("file:///tmp/a%2Bb"), PathBuf::from("/tmp/a+b"));
        assert_eq!(
            p("file:///tmp/%C3%BCber/%E2%82%AC"),
            PathBuf::from("/tmp/über/€")
        );
        assert_eq!(p("file:///tmp/über"), PathBuf::from("/tmp/über"));
        // A stray % that is no escape stays as it is.
        assert_eq!(p("file:///tmp/100%/x"), PathBuf::from("/tmp/100%/x"));
        assert_eq!(p("file:///tmp/x?query#frag"), PathBuf::from("/tmp/x"));
    }

    #[test]
    fn rejects_non_local() {
        assert!(resource_path("http://example.org/r").is_err());
        assert!(resource_path("file://server/share")
            .unwrap_err()
            .contains("host 'server'"));
        assert!(resource_path("file:relative/path").is_err());
        assert!(resource_path("").is_err());
        assert!(resource_path("/tmp/plain/path").is_err());
    }
}
