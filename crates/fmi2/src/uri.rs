//! file:// URIs (RFC 8089) as FMI importers write them for fmi2Instantiate's resourceLocation,
//! and as a user may write gearbox_file: `file:///abs/path`, `file://localhost/abs/path`,
//! `file:/abs/path`, with %-encoded bytes (spaces arrive as %20). The scheme is
//! case-insensitive (RFC 3986, 3.1: `FILE://` is `file://`); a `?query` or `#fragment` is not
//! part of the path (RFC 3986, 3.4 and 3.5: a literal `?` or `#` in a path is sent as `%3F`,
//! `%23`).

use std::path::PathBuf;

/// Decodes %XX escapes; a malformed escape is an error naming it.
fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("malformed %-escape at byte {i} of \"{s}\""))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("\"{s}\" does not decode to UTF-8"))
}

/// Is `s` a file: URI (the scheme in any case)?
pub fn is_file_uri(s: &str) -> bool {
    s.get(..5).is_some_and(|p| p.eq_ignore_ascii_case("file:"))
}

/// The local path of a file URI.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    if !is_file_uri(uri) {
        return Err(format!("\"{uri}\" is not a file: URI"));
    }
    let rest = &uri[5..];
    // The path ends where a query or a fragment starts.
    let rest = &rest[..rest.find(['?', '#']).unwrap_or(rest.len())];
    let path = if let Some(after) = rest.strip_prefix("//") {
        // file://host/path: only the local host is reachable.
        let slash = after
            .find('/')
            .ok_or_else(|| format!("\"{uri}\" has no path after the host"))?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("\"{uri}\" names the remote host \"{host}\""));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("\"{uri}\" has a relative path"));
    }
    Ok(PathBuf::from(percent_decode(path)?))
}

/// A user-supplied location: a file URI, or else a plain path used as it is.
pub fn path_or_uri(s: &str) -> Result<PathBuf, String> {
    if is_file_uri(s) {
        file_uri_to_path(s)
    } else {
        Ok(PathBuf::from(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forms_importers_send() {
        let p = |s| file_uri_to_path(s).unwrap();
        assert_eq!(p("file:///tmp/a%20b/res"), PathBuf::from("/tmp/a b/res"));
        assert_eq!(p("file://localhost/tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("file:/tmp/x%25y"), PathBuf::from("/tmp/x%y"));
        assert_eq!(p("file:///tmp/%C3%A9t%C3%A9"), PathBuf::from("/tmp/été"));
        assert!(file_uri_to_path("http://x/y").is_err());
        assert!(file_uri_to_path("file://server/share")
            .unwrap_err()
            .contains("server"));
        assert!(file_uri_to_path("file:///a%zz")
            .unwrap_err()
            .contains("%-escape"));
        assert_eq!(
            path_or_uri("rel/g.toml").unwrap(),
            PathBuf::from("rel/g.toml")
        );
    }

    /// Issue 14, "Also": the scheme in any case; query and fragment are not part of the path.
    #[test]
    fn scheme_in_any_case_query_and_fragment_cut() {
        let p = |s| file_uri_to_path(s).unwrap();
        assert_eq!(p("FILE:///tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("File://LOCALHOST/tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("file:///tmp/g.toml?v=2"), PathBuf::from("/tmp/g.toml"));
        assert_eq!(p("file:///tmp/g.toml#stage"), PathBuf::from("/tmp/g.toml"));
        assert_eq!(p("file:///tmp/a%3Fb%23c"), PathBuf::from("/tmp/a?b#c"));
        assert_eq!(path_or_uri("FILE:/tmp/y").unwrap(), PathBuf::from("/tmp/y"));
        // A plain path keeps its characters: it is not a URI.
        assert_eq!(path_or_uri("/tmp/a?b").unwrap(), PathBuf::from("/tmp/a?b"));
        assert!(!is_file_uri("fil"));
    }
}
