//! Packs every FMU twice and compares the archives byte for byte.
//!
//! This builds the FMU crates in release mode (through `cargo build`, as `fmu-pack` does), so it
//! needs them to compile and takes as long as that build.

use std::path::{Path, PathBuf};
use std::process::Command;

fn pack_into(dir: &Path) -> Vec<PathBuf> {
    let _ = std::fs::remove_dir_all(dir);
    let out = Command::new(env!("CARGO_BIN_EXE_fmu-pack"))
        .arg("pack")
        .arg("--out-dir")
        .arg(dir)
        .output()
        .expect("fmu-pack runs");
    assert!(
        out.status.success(),
        "fmu-pack failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut fmus: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
        .collect();
    fmus.sort();
    fmus
}

#[test]
fn two_packs_give_identical_bytes() {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let a = pack_into(&tmp.join("pack-a"));
    let b = pack_into(&tmp.join("pack-b"));
    assert!(!a.is_empty(), "no FMU was written");
    assert_eq!(
        a.iter().map(|p| p.file_name()).collect::<Vec<_>>(),
        b.iter().map(|p| p.file_name()).collect::<Vec<_>>()
    );
    for (x, y) in a.iter().zip(&b) {
        let (bx, by) = (std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
        assert!(bx == by, "{} and {} differ", x.display(), y.display());
        // The archive names no absolute path and holds the three parts of an FMU.
        let z = zip::ZipArchive::new(std::io::Cursor::new(bx)).unwrap();
        let names: Vec<String> = z.file_names().map(|n| n.unwrap().into_owned()).collect();
        assert_eq!(names[0], "modelDescription.xml");
        assert!(names[1].starts_with("binaries/"), "{names:?}");
        assert_eq!(names[2], "documentation/index.html");
        assert!(names.iter().all(|n| !n.starts_with('/')), "{names:?}");
    }
}
