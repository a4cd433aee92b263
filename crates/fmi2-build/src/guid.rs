//! A GUID derived from the content of `modelDescription.xml`, so that any edit of the file
//! changes it and nothing else does.
//!
//! The hash covers the whole text with the value of the root element's `guid` attribute
//! removed (so that writing the GUID into the file does not change it) and with CRLF line ends
//! read as LF (so that a checkout with Windows line ends gives the same GUID).

use sha2::{Digest, Sha256};

/// The content GUID of a model description's text, formatted `{xxxxxxxx-xxxx-8xxx-yxxx-xxxxxxxxxxxx}`.
///
/// It is the first 128 bits of the SHA-256 of the text (with the root `guid` value blanked),
/// marked as an RFC 9562 version-8 ("custom") UUID. If the text is not well-formed XML or the
/// root has no `guid` attribute, the whole text is hashed.
pub fn content_guid(xml_text: &str) -> String {
    let blanked = match guid_value_range(xml_text) {
        Some(r) => format!("{}{}", &xml_text[..r.start], &xml_text[r.end..]),
        None => xml_text.to_owned(),
    };
    let normalized = blanked.replace("\r\n", "\n");
    let digest = Sha256::digest(normalized.as_bytes());
    let mut b = [0u8; 16];
    b.copy_from_slice(&digest[..16]);
    b[6] = (b[6] & 0x0f) | 0x80; // version 8
    b[8] = (b[8] & 0x3f) | 0x80; // RFC 9562 variant
    let hex = hex(&b);
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Returns the text with the root element's `guid` attribute value replaced by `guid`,
/// every other byte unchanged.
pub fn with_guid(xml_text: &str, guid: &str) -> Result<String, String> {
    if guid.contains(['"', '\'', '<', '&']) {
        return Err(format!(
            "`{guid}` cannot be written into an attribute unescaped"
        ));
    }
    let r = guid_value_range(xml_text)
        .ok_or("the root element has no `guid` attribute (or the XML is malformed)")?;
    Ok(format!(
        "{}{guid}{}",
        &xml_text[..r.start],
        &xml_text[r.end..]
    ))
}

/// Returns the text with its `guid` set to [`content_guid`].
pub fn update_guid(xml_text: &str) -> Result<String, String> {
    with_guid(xml_text, &content_guid(xml_text))
}

/// Lower-case hex SHA-256 of some bytes (used for reporting artefacts).
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// Byte range of the root element's `guid` attribute value in the text.
fn guid_value_range(xml_text: &str) -> Option<std::ops::Range<usize>> {
    let doc = roxmltree::Document::parse(xml_text).ok()?;
    let attr = doc
        .root_element()
        .attributes()
        .find(|a| a.name() == "guid" && a.namespace().is_none())?;
    Some(attr.range_value())
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{old}">
  <ModelVariables/>
</fmiModelDescription>
"#;

    #[test]
    fn format_is_braced_8_4_4_4_12_version_8() {
        let g = content_guid(XML);
        let parts: Vec<&str> = g.trim_matches(['{', '}']).split('-').collect();
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(
            parts.iter().map(|p| p.len()).collect::<Vec<_>>(),
            [8, 4, 4, 4, 12]
        );
        assert!(parts[2].starts_with('8'));
        assert!(matches!(parts[3].as_bytes()[0], b'8' | b'9' | b'a' | b'b'));
    }

    #[test]
    fn changes_with_content() {
        let edited = XML.replace("modelName=\"M\"", "modelName=\"N\"");
        assert_ne!(content_guid(XML), content_guid(&edited));
        let edited = XML.replace("  <ModelVariables/>", "  <ModelVariables />");
        assert_ne!(content_guid(XML), content_guid(&edited));
    }

    #[test]
    fn ignores_the_guid_value_and_line_ends() {
        let other = XML.replace("{old}", "{something else entirely}");
        assert_eq!(content_guid(XML), content_guid(&other));
        assert_eq!(content_guid(XML), content_guid(&XML.replace('\n', "\r\n")));
    }

    #[test]
    fn update_rewrites_only_the_guid_and_is_idempotent() {
        let once = update_guid(XML).unwrap();
        let guid = content_guid(XML);
        assert_eq!(once, XML.replace("{old}", &guid));
        assert_eq!(update_guid(&once).unwrap(), once);
    }

    #[test]
    fn update_refuses_a_file_without_guid() {
        assert!(update_guid("<fmiModelDescription/>").is_err());
        assert!(update_guid("<fmiModelDescription").is_err());
    }
}
