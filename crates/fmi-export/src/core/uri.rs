//! Parsing of `fmuResourceLocation` (a URI, see fmi2-notes.md pitfall 9).

use std::path::PathBuf;

/// Convert a `file:` URI to a local path: accepts `file:///abs/path`, `file://localhost/abs`,
/// `file:/abs/path` (and `FILE:`), decodes `%XX` escapes, drops a `?query` or `#fragment`.
/// Returns `None` for other schemes, remote hosts or malformed escapes. A plain absolute path
/// (no scheme) is accepted as is, since some masters pass one.
pub fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    if uri.starts_with('/') {
        return Some(PathBuf::from(uri));
    }
    let (scheme, rest) = uri.split_once(':')?;
    if !scheme.eq_ignore_ascii_case("file") {
        return None;
    }
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    let path = if let Some(after) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = after.find('/').unwrap_or(after.len());
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let decoded = percent_decode(path)?;
    Some(PathBuf::from(decoded))
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let h = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(h, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        let p = |s| file_uri_to_path(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(
            p("file:///tmp/a%20b/resources").as_deref(),
            Some("/tmp/a b/resources")
        );
        assert_eq!(p("file:/tmp/x/").as_deref(), Some("/tmp/x/"));
        assert_eq!(p("file://localhost/tmp/x").as_deref(), Some("/tmp/x"));
        assert_eq!(p("FILE:///tmp/%C3%A4").as_deref(), Some("/tmp/ä"));
        assert_eq!(p("/plain/path").as_deref(), Some("/plain/path"));
        assert_eq!(p("file://server/share"), None);
        assert_eq!(p("http://x/y"), None);
        assert_eq!(p("file:///bad%zz"), None);
        assert_eq!(p("file:///bad%2"), None);
        assert_eq!(p("file:relative"), None);
    }
}
