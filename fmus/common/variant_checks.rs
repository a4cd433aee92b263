//! The check every Q-type variant crate runs (`fmus/*-q/tests/description.rs` include this file
//! with `#[path]`): its committed `modelDescription.xml` is the derivation of its model's
//! (`q_type::description`). With `BLESS=1` the test rewrites the file first.

/// The test of a variant crate: `variant_description_test!(base_identifier, base_path, PORTS,
/// [port descriptions])`. The variant's identifier is the base's with `Q` appended and its
/// crate directory is the package name, as for every `fmus/*-q` crate.
#[allow(unused_macros)]
macro_rules! variant_description_test {
    ($base:literal, $base_path:literal, $ports:expr, [$($port_description:literal),* $(,)?]) => {
        #[test]
        fn model_description_is_derived_from_the_models() {
            variant_checks::committed_description_is_derived(
                env!("CARGO_MANIFEST_DIR"),
                &q_type::description::Variant {
                    base_identifier: $base,
                    identifier: concat!($base, "Q"),
                    base_path: $base_path,
                    crate_dir: env!("CARGO_PKG_NAME"),
                    ports: $ports,
                    port_descriptions: &[$($port_description),*],
                },
            );
        }
    };
}

use q_type::description::{Variant, derive};

/// Derives the description of `variant` from the model's file (`variant.base_path`, relative to
/// the repository root) and compares it with the crate's committed `modelDescription.xml`.
pub fn committed_description_is_derived(manifest_dir: &str, variant: &Variant<'_>) {
    let root = format!("{manifest_dir}/../..");
    let base = std::fs::read_to_string(format!("{root}/{}", variant.base_path)).unwrap();
    let derived = derive(&base, variant).unwrap();
    let path = format!("{manifest_dir}/modelDescription.xml");
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, &derived).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == derived,
        "{path} is not the derivation of {}; run BLESS=1 cargo test -p {} --test description",
        variant.base_path,
        variant.crate_dir
    );
}
