//! Instruction counts for the benchmarks (each includes this file with `#[path]`): callgrind
//! runs the benchmark's own binary on one piece of work and counts the instructions executed
//! inside the functions it names (exact and noise-free, where wall times on a shared machine
//! are not).

use std::process::Command;

/// Whether valgrind runs here and the environment variable `skip_var` is not `0`.
pub fn usable(skip_var: &str) -> bool {
    std::env::var(skip_var).map_or(true, |v| v != "0")
        && Command::new("valgrind")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
}

/// Instructions executed inside the functions that match `toggle` (a callgrind
/// `--toggle-collect` pattern) when this binary runs with `args`, or `None` if valgrind is not
/// usable.
pub fn instructions(toggle: &str, args: &[&str]) -> Option<u64> {
    let exe = std::env::current_exe().ok()?;
    let out = Command::new("valgrind")
        .args([
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            &format!("--toggle-collect={toggle}"),
        ])
        .arg(exe)
        .args(args)
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err.lines().find(|l| l.contains("Collected :"))?;
    line.rsplit(':').next()?.trim().parse().ok()
}
