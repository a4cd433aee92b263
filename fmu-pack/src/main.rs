//! `fmu-pack`: builds and packs the workspace's FMUs, and keeps their GUIDs current.
//!
//! ```text
//! cargo run --release -p fmu-pack [-- pack] [--out-dir DIR] [--fmu NAME] [--platform P]
//! cargo run -p fmu-pack -- update-guid [--fmu NAME]
//! cargo run -p fmu-pack -- check [--fmu NAME]
//! fmu-pack rerun FMU... [--max-diff X]
//! ```
//!
//! `pack` (the default) builds each FMU's `cdylib` with `cargo build --release`, on Linux
//! for the host (`linux64`) and for `x86_64-pc-windows-gnu` (`win64`, with mingw-w64), and
//! writes `<target>/fmu/<modelIdentifier>.fmu`: `modelDescription.xml`,
//! `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` and `documentation/index.html`.
//! Two packs of the same sources give the same bytes. `update-guid` rewrites the `guid`
//! attribute of each `modelDescription.xml` to its content GUID and changes nothing else.
//! `check` only reads and checks each `modelDescription.xml`.
//!
//! `pack` also runs each FMU's reference cases ([`cases`]) on the host library, stores the
//! results in the FMU (`documentation/reference/`) and writes the FMI cross-check tree
//! `<target>/cross-check/` ([`reference`]). `rerun` runs those cases again on the FMU's
//! binary for the running host (the Windows build of `fmu-pack`, under wine, runs the DLLs)
//! and prints the largest relative difference from the stored results; `--max-diff` makes a
//! larger one an error.

mod archive;
mod cargo;
mod cases;
mod docs;
mod fmus;
mod reference;
mod sim;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use archive::Entry;
use fmus::{FMUS, FmuSpec};

const USAGE: &str = "\
usage: fmu-pack [pack] [--out-dir DIR] [--fmu NAME] [--platform P]   build and pack the FMUs (default)
       fmu-pack update-guid [--fmu NAME]              set each modelDescription.xml's guid to its content GUID
       fmu-pack check [--fmu NAME]                    check each modelDescription.xml
       fmu-pack rerun FMU... [--max-diff X]           rerun the FMUs' reference cases on this host's binary
NAME is a model identifier or a Cargo package name; DIR defaults to <target>/fmu;
P is linux64 or win64 (default: both, on Linux; win64 needs mingw-w64, see scripts/bootstrap).";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Command {
    Pack,
    UpdateGuid,
    Check,
    Rerun,
}

#[derive(Debug)]
struct Args {
    command: Command,
    out_dir: Option<PathBuf>,
    only: Vec<String>,
    platforms: Vec<String>,
    files: Vec<PathBuf>,
    max_diff: Option<f64>,
}

fn parse_args(args: impl IntoIterator<Item = String>) -> Result<Option<Args>, String> {
    let mut a = Args {
        command: Command::Pack,
        out_dir: None,
        only: Vec::new(),
        platforms: Vec::new(),
        files: Vec::new(),
        max_diff: None,
    };
    let mut args = args.into_iter();
    let mut command_seen = false;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-h" | "--help" | "help" => return Ok(None),
            "--out-dir" => {
                a.out_dir = Some(args.next().ok_or("--out-dir needs a directory")?.into());
            }
            "--fmu" => a.only.push(args.next().ok_or("--fmu needs a name")?),
            "--max-diff" => {
                let x = args.next().ok_or("--max-diff needs a number")?;
                a.max_diff = Some(
                    x.parse()
                        .map_err(|_| format!("--max-diff {x}: not a number"))?,
                );
            }
            file if a.command == Command::Rerun && !file.starts_with('-') => {
                a.files.push(file.into());
            }
            "--platform" => a.platforms.push(
                args.next()
                    .ok_or("--platform needs a platform folder name")?,
            ),
            cmd if !command_seen && !cmd.starts_with('-') => {
                a.command = match cmd {
                    "pack" => Command::Pack,
                    "update-guid" => Command::UpdateGuid,
                    "check" => Command::Check,
                    "rerun" => Command::Rerun,
                    other => return Err(format!("unknown command `{other}`")),
                };
                command_seen = true;
            }
            other => return Err(format!("unexpected argument `{other}`")),
        }
    }
    Ok(Some(a))
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("fmu-pack: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    if args.command == Command::Rerun {
        return rerun(args);
    }
    let ws = cargo::workspace()?;
    let selected: Vec<&FmuSpec> = FMUS
        .iter()
        .filter(|s| args.only.is_empty() || args.only.iter().any(|n| selects(&ws, s, n)))
        .collect();
    if selected.is_empty() {
        return Err(format!("no FMU matches {:?}", args.only));
    }
    // The valve's version names the packing tool; update-guid must not need a current guid.
    let tool_version = if args.command == Command::UpdateGuid {
        String::new()
    } else {
        fmi2_build::load(&model_description(&ws, &FMUS[0]))?
            .version
            .unwrap_or_else(|| "0".to_owned())
    };
    let mut first_pack = true;
    for spec in selected {
        match args.command {
            Command::UpdateGuid => update_guid(&ws, spec)?,
            Command::Check => {
                let md = fmi2_build::load(&model_description(&ws, spec))?;
                println!(
                    "{}: ok ({} variables, guid {})",
                    md.model_identifier().unwrap_or(&md.model_name),
                    md.variables.len(),
                    md.guid
                );
            }
            Command::Pack => {
                let (out_dir, cross_check) = match &args.out_dir {
                    Some(d) => (d.clone(), d.join("cross-check")),
                    None => (ws.target_dir.join("fmu"), ws.target_dir.join("cross-check")),
                };
                if first_pack && args.only.is_empty() {
                    // Packing every FMU makes the tree afresh: no directory is left of a case
                    // that no longer exists. Packing some keeps the others' directories.
                    let _ = std::fs::remove_dir_all(&cross_check);
                }
                first_pack = false;
                let dest = Destination {
                    out_dir: &out_dir,
                    cross_check: &cross_check,
                    tool_version: &tool_version,
                };
                pack(&ws, spec, &dest, &args.platforms)?;
            }
            Command::Rerun => unreachable!("handled before the FMU loop"),
        }
    }
    Ok(())
}

/// `rerun`: every reference case of each FMU on the FMU's binary for this host, compared with
/// the stored reference. Needs no Cargo workspace, so that a Windows build of `fmu-pack` runs
/// it on the DLLs (under wine on Linux).
fn rerun(args: &Args) -> Result<(), String> {
    if args.files.is_empty() {
        return Err("rerun needs FMU files".into());
    }
    let host = platforms()?[0];
    let work = std::env::temp_dir().join(format!("fmu-pack-rerun-{}", std::process::id()));
    let mut worst = 0.0_f64;
    let result = args.files.iter().try_for_each(|fmu| {
        for (case, d, column, row) in reference::rerun(fmu, (host.folder, host.ext), &work)? {
            let how = if d == 0.0 {
                "identical to the reference, bit for bit".to_owned()
            } else {
                format!(
                    "largest relative difference from the reference {d:.3e} ({column}, row {row})"
                )
            };
            println!("{} ({}): {case}: {how}", fmu.display(), host.folder);
            worst = worst.max(d);
        }
        Ok::<(), String>(())
    });
    let _ = std::fs::remove_dir_all(&work);
    result?;
    match args.max_diff {
        Some(max) if worst > max => Err(format!(
            "the largest relative difference {worst:.3e} exceeds {max:e}"
        )),
        _ => Ok(()),
    }
}

/// Whether `name` (a package name or model identifier) selects this FMU.
fn selects(ws: &cargo::Workspace, spec: &FmuSpec, name: &str) -> bool {
    spec.package == name
        || std::fs::read_to_string(model_description(ws, spec))
            .ok()
            .and_then(|t| fmi2_build::parse(&t).ok())
            .is_some_and(|md| md.model_identifier() == Some(name))
}

/// The FMU's package directory (`.` components dropped, for tidy messages).
fn package_dir(ws: &cargo::Workspace, spec: &FmuSpec) -> PathBuf {
    ws.root.join(spec.dir).components().collect()
}

fn model_description(ws: &cargo::Workspace, spec: &FmuSpec) -> PathBuf {
    package_dir(ws, spec).join("modelDescription.xml")
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn update_guid(ws: &cargo::Workspace, spec: &FmuSpec) -> Result<(), String> {
    let path = model_description(ws, spec);
    let text =
        String::from_utf8(read(&path)?).map_err(|_| format!("{} is not UTF-8", path.display()))?;
    let updated = fmi2_build::update_guid(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let guid = fmi2_build::content_guid(&text);
    if updated == text {
        println!("{}: guid {guid} is current", path.display());
    } else {
        std::fs::write(&path, &updated)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("{}: guid set to {guid}", path.display());
    }
    fmi2_build::load_str(&updated, &path.display().to_string())
        .map(|_| ())
        .map_err(|e| format!("the guid is current, but the file has other problems:\n{e}"))
}

/// One binary of an FMU: the FMI 2.0 platform folder, the library's file extension, and the
/// Rust target triple it is cross-built for (`None`: the host).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Platform {
    folder: &'static str,
    ext: &'static str,
    target: Option<&'static str>,
}

/// The Windows DLL, cross-built on Linux with mingw-w64 (`gcc-mingw-w64-x86-64`).
const WIN64: Platform = Platform {
    folder: "win64",
    ext: "dll",
    target: Some("x86_64-pc-windows-gnu"),
};

/// The platforms packed on this host: the host's own, and on Linux also `win64`.
fn platforms() -> Result<Vec<Platform>, String> {
    use std::env::consts::{ARCH, OS};
    let host = |folder, ext| Platform {
        folder,
        ext,
        target: None,
    };
    match (OS, ARCH) {
        ("linux", "x86_64") => Ok(vec![host("linux64", "so"), WIN64]),
        ("windows", "x86_64") => Ok(vec![host("win64", "dll")]),
        ("macos", _) => Ok(vec![host("darwin64", "dylib")]),
        _ => Err(format!("no FMI 2.0 platform folder for {OS}/{ARCH}")),
    }
}

/// Where packing writes: the FMUs, the cross-check tree, and the exporting tool's version
/// (the valve's) that names a folder of that tree.
struct Destination<'a> {
    out_dir: &'a Path,
    cross_check: &'a Path,
    tool_version: &'a str,
}

fn pack(
    ws: &cargo::Workspace,
    spec: &FmuSpec,
    dest: &Destination,
    only_platforms: &[String],
) -> Result<(), String> {
    let Destination {
        out_dir,
        cross_check,
        tool_version,
    } = *dest;
    let xml_path = model_description(ws, spec);
    let xml = read(&xml_path)?;
    let text =
        std::str::from_utf8(&xml).map_err(|_| format!("{} is not UTF-8", xml_path.display()))?;
    // Check before the (slow) build, so that a stale guid is reported at once.
    let md = fmi2_build::load_str(text, &xml_path.display().to_string())?;
    let id = md
        .model_identifier()
        .ok_or_else(|| format!("{}: no modelIdentifier", xml_path.display()))?
        .to_owned();
    let manifest = package_dir(ws, spec).join("Cargo.toml");
    let mut entries = vec![Entry {
        path: "modelDescription.xml".into(),
        data: xml.clone(),
    }];
    let all = platforms()?;
    let selected: Vec<&Platform> = all
        .iter()
        .filter(|p| only_platforms.is_empty() || only_platforms.iter().any(|o| o == p.folder))
        .collect();
    if selected.is_empty() {
        let names: Vec<&str> = all.iter().map(|p| p.folder).collect();
        return Err(format!(
            "no platform of {only_platforms:?} is built here (these are: {names:?})"
        ));
    }
    let mut host_lib = None;
    for p in &selected {
        let lib = cargo::build_cdylib(ws, spec.package, &manifest, p.target, p.ext)?;
        entries.push(Entry {
            path: format!("binaries/{}/{id}.{}", p.folder, p.ext),
            data: read(&lib)?,
        });
        if p.target.is_none() {
            host_lib = Some((p.folder, lib));
        }
    }
    // The reference results run on the host's library; without it (a cross-only pack) the
    // FMU carries none.
    let references = match &host_lib {
        Some((folder, lib)) => cases::of(&id)
            .map(|c| reference::compute(c, &md, lib, folder))
            .collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    let case_list: Vec<(&str, &str)> = cases::of(&id)
        .filter(|c| references.iter().any(|r| r.name == c.name))
        .map(|c| (c.name, c.summary))
        .collect();
    let page = docs::page(&md, &ws.root, spec.docs, &case_list)?;
    entries.push(Entry {
        path: "documentation/index.html".into(),
        data: page.into_bytes(),
    });
    entries.extend(reference::fmu_entries(&references));
    let bytes = archive::zip(&entries)?;
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let fmu = out_dir.join(format!("{id}.fmu"));
    let partial = out_dir.join(format!(".{id}.fmu.partial"));
    std::fs::write(&partial, &bytes)
        .and_then(|()| std::fs::rename(&partial, &fmu))
        .map_err(|e| format!("cannot write {}: {e}", fmu.display()))?;
    println!(
        "{}\n  sha256 {}  ({} bytes)",
        fmu.display(),
        fmi2_build::sha256_hex(&bytes),
        bytes.len()
    );
    let folders: Vec<&str> = selected.iter().map(|p| p.folder).collect();
    let dirs = reference::write_tree(
        cross_check,
        &md,
        &folders,
        tool_version,
        &bytes,
        &references,
    )?;
    if !dirs.is_empty() {
        println!(
            "  {} cross-check models in {}",
            dirs.len(),
            cross_check.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &[&str]) -> Result<Option<Args>, String> {
        parse_args(s.iter().map(|s| s.to_string()))
    }

    #[test]
    fn command_line() {
        let a = args(&[]).unwrap().unwrap();
        assert_eq!(a.command, Command::Pack);
        let a = args(&["update-guid"]).unwrap().unwrap();
        assert_eq!(a.command, Command::UpdateGuid);
        let a = args(&["--out-dir", "/tmp/x", "pack", "--fmu", "PCFlowControlValve"])
            .unwrap()
            .unwrap();
        assert_eq!(a.out_dir, Some(PathBuf::from("/tmp/x")));
        assert_eq!(a.only, ["PCFlowControlValve"]);
        let a = args(&["--platform", "win64"]).unwrap().unwrap();
        assert_eq!(a.platforms, ["win64"]);
        assert!(args(&["--platform"]).is_err());
        assert!(args(&["--help"]).unwrap().is_none());
        assert!(args(&["frobnicate"]).is_err());
        assert!(args(&["pack", "check"]).is_err());
        assert!(args(&["--out-dir"]).is_err());
    }

    #[test]
    fn documentation_lists_every_variable() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for spec in FMUS {
            let md = fmi2_build::load(&root.join(spec.dir).join("modelDescription.xml")).unwrap();
            let html = docs::page(&md, &root, spec.docs, &[("Case_1", "A <case>")]).unwrap();
            for v in &md.variables {
                assert!(
                    html.contains(&format!("<tr><td><code>{}</code>", v.name)),
                    "{}",
                    v.name
                );
            }
            assert!(!html.contains("fmu-pack:"), "a marker was left in the page");
            assert!(html.contains("<td><code>Case_1</code></td><td>A &lt;case&gt;</td>"));
            assert!(
                !html.contains("src=") && !html.contains("<link"),
                "external resource"
            );
        }
    }

    #[test]
    fn every_fmu_in_the_table_has_its_files() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for spec in FMUS {
            assert!(
                root.join(spec.dir).join("modelDescription.xml").is_file(),
                "{spec:?}"
            );
            assert!(root.join(spec.dir).join("Cargo.toml").is_file(), "{spec:?}");
            assert!(root.join(spec.docs).is_file(), "{spec:?}");
        }
    }
}
