//! A deterministic zip: entries in the given order, each with the same fixed timestamp
//! (1980-01-01 00:00, the earliest a zip can hold), Unix permissions 0644, no extra fields,
//! Deflate at a fixed level. The same entries always give the same bytes.

use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, System, ZipWriter};

/// One file of the archive: a relative path with `/` separators, and its content.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Path inside the archive, e.g. `binaries/linux64/X.so`.
    pub path: String,
    /// File content.
    pub data: Vec<u8>,
}

/// Zips the entries, in their order, into a byte vector.
pub fn zip(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(9))
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644)
        .system(System::Unix);
    let mut w = ZipWriter::new(Cursor::new(Vec::new()));
    for e in entries {
        if e.path.starts_with('/') || e.path.contains('\\') || e.path.split('/').any(|s| s == "..")
        {
            return Err(format!("`{}` is not a relative archive path", e.path));
        }
        w.start_file(e.path.as_str(), options)
            .and_then(|()| w.write_all(&e.data).map_err(Into::into))
            .map_err(|err| format!("cannot add {} to the archive: {err}", e.path))?;
    }
    w.finish()
        .map(Cursor::into_inner)
        .map_err(|e| format!("cannot finish the archive: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Entry> {
        vec![
            Entry {
                path: "modelDescription.xml".into(),
                data: b"<x/>".to_vec(),
            },
            Entry {
                path: "binaries/linux64/M.so".into(),
                data: vec![7; 10_000],
            },
        ]
    }

    #[test]
    fn same_entries_same_bytes() {
        let a = zip(&sample()).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        let b = zip(&sample()).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn entries_keep_order_time_and_mode() {
        let bytes = zip(&sample()).unwrap();
        let mut z = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        assert_eq!(z.len(), 2);
        for (i, expected) in ["modelDescription.xml", "binaries/linux64/M.so"]
            .iter()
            .enumerate()
        {
            let f = z.by_index(i).unwrap();
            assert_eq!(f.name().unwrap(), *expected);
            assert_eq!(f.last_modified(), Some(DateTime::default()));
            assert_eq!(f.unix_mode().map(|m| m & 0o777), Some(0o644));
        }
    }

    #[test]
    fn refuses_absolute_and_parent_paths() {
        for bad in ["/etc/x", "a/../b", "a\\b"] {
            assert!(
                zip(&[Entry {
                    path: bad.into(),
                    data: vec![]
                }])
                .is_err(),
                "{bad}"
            );
        }
    }
}
