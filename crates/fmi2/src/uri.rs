//! file:// URIs (RFC 8089) as FMI importers write them for fmi2Instantiate's resourceLocation,
//! and as a user may write gearbox_file: `file:///abs/path`, `file://localhost/abs/path`,
//! `file:/abs/path`, with %-encoded bytes (spaces arrive as %20). The `url` crate parses and
//! decodes them; this module adds the two rules of RFC 8089 and RFC 3986 that its WHATWG parser
//! is lenient about (relative paths, malformed escapes).

use std::path::PathBuf;
use url::Url;

/// Why a text is not the file URI of a local path. Each variant carries the URI as given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UriError {
    #[error("\"{uri}\" is not a URI: {reason}")]
    Unparsable {
        uri: String,
        #[source]
        reason: url::ParseError,
    },
    #[error("\"{uri}\" is not a file: URI (its scheme is \"{scheme}\")")]
    NotFileScheme { uri: String, scheme: String },
    #[error("\"{uri}\" has a relative path; a file URI's path starts with '/'")]
    RelativePath { uri: String },
    #[error(
        "malformed %-escape at byte {at} of \"{uri}\" ('%' must be followed by two hex digits)"
    )]
    MalformedEscape { uri: String, at: usize },
    #[error("\"{uri}\" names the remote host \"{host}\"; only local files can be read")]
    RemoteHost { uri: String, host: String },
    #[error("\"{uri}\" does not name a local file path")]
    NotALocalPath { uri: String },
}

/// The byte offset of the first '%' in `uri` not followed by two hex digits (RFC 3986, 2.1).
/// The WHATWG parser keeps such a '%' as it stands, which would name another file than meant.
fn malformed_escape(uri: &str) -> Option<usize> {
    let bytes = uri.as_bytes();
    (0..bytes.len()).find(|&i| {
        bytes[i] == b'%'
            && !bytes
                .get(i + 1..i + 3)
                .is_some_and(|h| h.iter().all(u8::is_ascii_hexdigit))
    })
}

/// The local path of a file URI.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, UriError> {
    let url = Url::parse(uri).map_err(|reason| UriError::Unparsable {
        uri: uri.to_owned(),
        reason,
    })?;
    if url.scheme() != "file" {
        return Err(UriError::NotFileScheme {
            uri: uri.to_owned(),
            scheme: url.scheme().to_owned(),
        });
    }
    // RFC 8089 has only absolute paths (`file:/p`, `file:///p`, `file://host/p`); the WHATWG
    // parser would read `file:rel/p` as `/rel/p`, a file the user did not name.
    if !uri["file:".len()..].starts_with('/') {
        return Err(UriError::RelativePath {
            uri: uri.to_owned(),
        });
    }
    if let Some(at) = malformed_escape(uri) {
        return Err(UriError::MalformedEscape {
            uri: uri.to_owned(),
            at,
        });
    }
    // The parser already turns `localhost` into the empty host (WHATWG URL, file host state).
    if let Some(host) = url.host_str().filter(|h| !h.is_empty()) {
        if !host.eq_ignore_ascii_case("localhost") {
            return Err(UriError::RemoteHost {
                uri: uri.to_owned(),
                host: host.to_owned(),
            });
        }
    }
    url.to_file_path().map_err(|()| UriError::NotALocalPath {
        uri: uri.to_owned(),
    })
}

/// A user-supplied location: a file URI, or else a plain path used as it is.
pub fn path_or_uri(s: &str) -> Result<PathBuf, UriError> {
    if s.starts_with("file:") {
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
        assert_eq!(p("file://LOCALHOST/tmp/x"), PathBuf::from("/tmp/x"));
        assert_eq!(p("file:/tmp/x%25y"), PathBuf::from("/tmp/x%y"));
        assert_eq!(p("file:///tmp/a b"), PathBuf::from("/tmp/a b"));
        assert_eq!(p("file:///tmp/%C3%A9t%C3%A9"), PathBuf::from("/tmp/été"));
        assert!(matches!(
            file_uri_to_path("http://x/y"),
            Err(UriError::NotFileScheme { scheme, .. }) if scheme == "http"
        ));
        let remote = file_uri_to_path("file://server/share").unwrap_err();
        assert!(matches!(&remote, UriError::RemoteHost { host, .. } if host == "server"));
        assert!(remote.to_string().contains("server"));
        let escape = file_uri_to_path("file:///a%zz").unwrap_err();
        assert_eq!(
            escape,
            UriError::MalformedEscape {
                uri: "file:///a%zz".into(),
                at: 9
            }
        );
        assert!(escape.to_string().contains("%-escape"));
        assert!(matches!(
            file_uri_to_path("file:///a%2"),
            Err(UriError::MalformedEscape { at: 9, .. })
        ));
        assert!(matches!(
            file_uri_to_path("file:rel/g.toml"),
            Err(UriError::RelativePath { .. })
        ));
        assert!(matches!(
            file_uri_to_path("not a uri"),
            Err(UriError::Unparsable { .. })
        ));
        assert_eq!(
            path_or_uri("rel/g.toml").unwrap(),
            PathBuf::from("rel/g.toml")
        );
        assert_eq!(
            path_or_uri("/abs/my g.toml").unwrap(),
            PathBuf::from("/abs/my g.toml")
        );
    }
}
