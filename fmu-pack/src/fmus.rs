//! The FMUs of this workspace: one line each. The model identifier, and with it the names of
//! the archive and of the shared library inside it, comes from each `modelDescription.xml`.

/// One FMU to pack.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuSpec {
    /// Cargo package whose `cdylib` is the FMU's binary.
    pub package: &'static str,
    /// Directory of that package relative to the workspace root; holds `modelDescription.xml`.
    pub dir: &'static str,
    /// Hand-written part of the FMU's documentation (Markdown), relative to the workspace root.
    pub docs: &'static str,
}

/// Every FMU `fmu-pack` builds.
#[rustfmt::skip]
pub const FMUS: &[FmuSpec] = &[
    FmuSpec { package: "pc-flow-control-valve", dir: ".", docs: "docs/fmu-documentation.md" },
    FmuSpec { package: "piston-pump", dir: "fmus/piston-pump", docs: "fmus/piston-pump/documentation.md" },
    FmuSpec { package: "needle-valve", dir: "fmus/needle-valve", docs: "fmus/needle-valve/documentation.md" },
    FmuSpec { package: "accumulator", dir: "fmus/accumulator", docs: "fmus/accumulator/documentation.md" },
    FmuSpec { package: "table-source", dir: "fmus/table-source", docs: "fmus/table-source/documentation.md" },
    FmuSpec { package: "hydraulic-line", dir: "fmus/hydraulic-line", docs: "fmus/hydraulic-line/documentation.md" },
    FmuSpec { package: "pc-valve-q", dir: "fmus/pc-valve-q", docs: "fmus/pc-valve-q/documentation.md" },
    FmuSpec { package: "piston-pump-q", dir: "fmus/piston-pump-q", docs: "fmus/piston-pump-q/documentation.md" },
    FmuSpec { package: "needle-valve-q", dir: "fmus/needle-valve-q", docs: "fmus/needle-valve-q/documentation.md" },
    FmuSpec { package: "accumulator-q", dir: "fmus/accumulator-q", docs: "fmus/accumulator-q/documentation.md" },
];
