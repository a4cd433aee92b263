//! `fmuResourceLocation` URIs to paths.

use std::path::PathBuf;

/// The directory of an `fmuResourceLocation` as a path.
///
/// Accepts what importers pass in practice: `file:///home/x/resources` and
/// `file://localhost/home/x/resources` (RFC 8089), the short `file:/home/x/resources`, Windows
/// forms `file:///C:/x/resources` and `file:/C:/x/resources` (on Windows only the leading `/`
/// before the drive is dropped), and a plain path without a scheme. `%XX` escapes are decoded.
/// Other schemes (`http:` …), a host other than `localhost`, a bad escape or a result that is
/// not UTF-8 are errors. A trailing `/` is kept out of the path.
pub fn resource_path(location: &str) -> Result<PathBuf, String> {
    let path = if let Some(rest) = strip_prefix_ci(location, "file:") {
        if let Some(after) = rest.strip_prefix("//") {
            // file://host/path: the authority ends at the next '/'.
            let (host, path) = match after.find('/') {
                Some(i) => after.split_at(i),
                None => (after, ""),
            };
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "fmuResourceLocation {location:?} names host {host:?}; only local files are \
                     supported"
                ));
            }
            path
        } else {
            rest
        }
    } else if location.contains("://") {
        return Err(format!(
            "fmuResourceLocation {location:?} is not a file: URI"
        ));
    } else {
        location
    };
    let decoded =
        percent_decode(path).map_err(|e| format!("fmuResourceLocation {location:?}: {e}"))?;
    let decoded = windows_drive(decoded);
    let trimmed = if decoded.len() > 1 {
        decoded.trim_end_matches('/')
    } else {
        &decoded
    };
    if trimmed.is_empty() {
        return Err(format!("fmuResourceLocation {location:?} has no path"));
    }
    Ok(PathBuf::from(trimmed))
}

fn strip_prefix_ci<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    let head = s.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &s[prefix.len()..])
}

#[cfg(windows)]
fn windows_drive(path: String) -> String {
    let b = path.as_bytes();
    if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        path[1..].to_owned()
    } else {
        path
    }
}

#[cfg(not(windows))]
fn windows_drive(path: String) -> String {
    path
}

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
                .ok_or_else(|| format!("bad escape at byte {i}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the decoded path is not UTF-8".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uri_forms() {
        for (uri, path) in [
            ("file:///tmp/fmu/resources", "/tmp/fmu/resources"),
            ("file:///tmp/fmu/resources/", "/tmp/fmu/resources"),
            ("file:/tmp/fmu/resources", "/tmp/fmu/resources"),
            ("file://localhost/tmp/fmu/resources", "/tmp/fmu/resources"),
            ("FILE:///tmp/a%20b", "/tmp/a b"),
            ("/tmp/plain", "/tmp/plain"),
        ] {
            assert_eq!(resource_path(uri).unwrap(), PathBuf::from(path), "{uri}");
        }
        assert!(resource_path("file://server/share").is_err());
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file:///tmp/%zz").is_err());
        assert!(resource_path("file://").is_err());
    }
}
