//! `fmuResourceLocation`: the `file:` URI of the unzipped `resources/` directory (spec 2.0.5
//! §2.1.6). Accepted forms: `file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path`;
//! the path is percent-decoded.

use std::path::PathBuf;

/// Why a resource URI could not be turned into a local path.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UriError {
    /// Only `file:` URIs are supported.
    #[error("resource location `{0}` is not a file: URI")]
    NotFile(String),
    /// An authority other than empty or `localhost`.
    #[error("resource location `{0}` names a remote host")]
    RemoteHost(String),
    /// The path is not absolute.
    #[error("resource location `{0}` has no absolute path")]
    NotAbsolute(String),
    /// A `%` not followed by two hex digits, or a decoded path that is not UTF-8.
    #[error("resource location `{0}` has an invalid percent-encoding")]
    BadEncoding(String),
}

/// Turns a resource URI into a local directory path.
pub fn resource_path(uri: &str) -> Result<PathBuf, UriError> {
    let err_uri = || uri.to_owned();
    let rest = match uri.get(..5) {
        Some(scheme) if scheme.eq_ignore_ascii_case("file:") => &uri[5..],
        _ => return Err(UriError::NotFile(err_uri())),
    };
    let path = if let Some(after) = rest.strip_prefix("//") {
        let (authority, path) = match after.find('/') {
            Some(i) => (&after[..i], &after[i..]),
            None => (after, ""),
        };
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(UriError::RemoteHost(err_uri()));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(UriError::NotAbsolute(err_uri()));
    }
    let decoded = percent_decode(path).ok_or_else(|| UriError::BadEncoding(err_uri()))?;
    Ok(PathBuf::from(decoded))
}

fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(uri: &str) -> String {
        resource_path(uri).unwrap().to_str().unwrap().to_owned()
    }

    #[test]
    fn accepts_the_three_forms() {
        assert_eq!(ok("file:///tmp/fmu/resources"), "/tmp/fmu/resources");
        assert_eq!(ok("file:/tmp/fmu/resources"), "/tmp/fmu/resources");
        assert_eq!(
            ok("file://localhost/tmp/fmu/resources"),
            "/tmp/fmu/resources"
        );
        assert_eq!(ok("FILE://LocalHost/x"), "/x");
    }

    #[test]
    fn percent_decodes_spaces_and_utf8() {
        assert_eq!(
            ok("file:///tmp/my%20dir/resources"),
            "/tmp/my dir/resources"
        );
        assert_eq!(ok("file:///tmp/%C3%A4%25/r"), "/tmp/ä%/r");
        assert_eq!(ok("file:///tmp/a%2Fb"), "/tmp/a/b");
    }

    #[test]
    fn rejects_what_it_cannot_map() {
        assert!(matches!(
            resource_path("http://x/y"),
            Err(UriError::NotFile(_))
        ));
        assert!(matches!(resource_path("fil"), Err(UriError::NotFile(_))));
        assert!(matches!(
            resource_path("file://server/share"),
            Err(UriError::RemoteHost(_))
        ));
        assert!(matches!(
            resource_path("file:relative"),
            Err(UriError::NotAbsolute(_))
        ));
        assert!(matches!(
            resource_path("file://"),
            Err(UriError::NotAbsolute(_))
        ));
        assert!(matches!(
            resource_path("file:///a%2"),
            Err(UriError::BadEncoding(_))
        ));
        assert!(matches!(
            resource_path("file:///a%zz"),
            Err(UriError::BadEncoding(_))
        ));
        assert!(matches!(
            resource_path("file:///%FF"),
            Err(UriError::BadEncoding(_))
        ));
    }
}
