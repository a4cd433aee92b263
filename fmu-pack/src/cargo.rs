//! Talking to Cargo: where the workspace and its target directory are, and building a
//! package's `cdylib` in release mode.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;

/// Paths of the workspace `fmu-pack` belongs to.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// The workspace root (holds the root `Cargo.toml`).
    pub root: PathBuf,
    /// Cargo's target directory (honours `CARGO_TARGET_DIR` and Cargo configuration).
    pub target_dir: PathBuf,
}

/// The Cargo binary: the one running us if any (`CARGO`), else `cargo` from `PATH`.
fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// Asks `cargo metadata` for the workspace containing this crate.
pub fn workspace() -> Result<Workspace, String> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let out = cargo()
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--manifest-path",
        ])
        .arg(&manifest)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err("cargo metadata failed".into());
    }
    let v: Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| format!("cannot read cargo metadata output: {e}"))?;
    let path = |key: &str| {
        v[key]
            .as_str()
            .map(PathBuf::from)
            .ok_or_else(|| format!("cargo metadata has no `{key}`"))
    };
    Ok(Workspace {
        root: path("workspace_root")?,
        target_dir: path("target_directory")?,
    })
}

/// Builds `package` with `cargo build --release` and returns the path of its `cdylib`.
///
/// Cargo's progress and diagnostics go to our stderr; the artifact is found in Cargo's JSON
/// messages, so the library's name and location are Cargo's, not guessed.
pub fn build_cdylib(ws: &Workspace, package: &str, manifest: &Path) -> Result<PathBuf, String> {
    let out = cargo()
        .current_dir(&ws.root)
        .args([
            "build",
            "--release",
            "--message-format=json-render-diagnostics",
            "-p",
            package,
        ])
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    if !out.status.success() {
        return Err(format!("cargo build --release -p {package} failed"));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    cdylib_from_messages(&stdout, manifest).ok_or_else(|| {
        format!("cargo build -p {package} reported no cdylib (is crate-type cdylib set?)")
    })
}

/// The `cdylib` file among Cargo's JSON messages for the package with this manifest.
fn cdylib_from_messages(messages: &str, manifest: &Path) -> Option<PathBuf> {
    let same_manifest = |m: &str| {
        let m = Path::new(m);
        m == manifest
            || matches!((m.canonicalize(), manifest.canonicalize()), (Ok(a), Ok(b)) if a == b)
    };
    messages
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v["reason"] == "compiler-artifact")
        .filter(|v| v["manifest_path"].as_str().is_some_and(same_manifest))
        .filter(|v| {
            v["target"]["kind"]
                .as_array()
                .is_some_and(|k| k.iter().any(|k| k == "cdylib"))
        })
        .flat_map(|v| {
            v["filenames"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .into_iter()
                .filter_map(|f| f.as_str().map(PathBuf::from))
                .collect::<Vec<_>>()
        })
        .find(|f| {
            f.extension()
                .is_some_and(|e| e == std::env::consts::DLL_EXTENSION)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_cdylib_of_the_right_package() {
        let msgs = r#"{"reason":"compiler-artifact","manifest_path":"/w/other/Cargo.toml","target":{"kind":["cdylib"]},"filenames":["/t/release/libother.so"]}
{"reason":"compiler-artifact","manifest_path":"/w/Cargo.toml","target":{"kind":["cdylib","rlib"]},"filenames":["/t/release/libpc.so","/t/release/libpc.rlib"]}
{"reason":"build-finished","success":true}"#;
        let found = cdylib_from_messages(msgs, Path::new("/w/Cargo.toml"));
        if std::env::consts::DLL_EXTENSION == "so" {
            assert_eq!(found, Some(PathBuf::from("/t/release/libpc.so")));
        }
        assert_eq!(
            cdylib_from_messages("not json", Path::new("/w/Cargo.toml")),
            None
        );
    }
}
