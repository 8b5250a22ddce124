//! What a release needs beyond working code: every dependency (of the crate
//! and of the Python package) under a permissive licence, so that a new one
//! under another licence fails here; and the crate's declared oldest Rust no
//! lower than any dependency's own.

use std::path::Path;
use std::process::Command;

/// Licences a dependency may carry (SPDX identifiers): permissive ones that
/// ask for no more than the notice the crate's own licences ask for.
const ALLOWED: &[&str] = &[
    "MIT",
    "Apache-2.0",
    "Apache-2.0 WITH LLVM-exception",
    "BSD-2-Clause",
    "BSD-3-Clause",
    "ISC",
    "Zlib",
    "0BSD",
    "BSL-1.0",
    "CC0-1.0",
    "Unlicense",
    "Unicode-3.0",
    "Unicode-DFS-2016",
];

/// The packages of a manifest's dependency graph: (name, version, licence,
/// oldest Rust), from `cargo metadata`.
fn packages(manifest: &Path) -> Vec<(String, String, Option<String>, Option<String>)> {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--manifest-path"])
        .arg(manifest)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let s = |k: &str| p[k].as_str().map(String::from);
            (
                s("name").unwrap(),
                s("version").unwrap(),
                s("license"),
                s("rust_version"),
            )
        })
        .collect()
}

/// Whether an SPDX expression lets us use the package under allowed licences:
/// some alternative (`OR`, or the old `/`) whose every part (`AND`) is allowed.
fn allowed(expression: &str) -> bool {
    let expression = expression.replace(['(', ')'], "");
    expression
        .split(" OR ")
        .flat_map(|alt| alt.split('/'))
        .any(|alt| {
            alt.split(" AND ")
                .all(|part| ALLOWED.contains(&part.trim()))
        })
}

#[test]
fn every_dependency_has_a_permissive_licence() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for manifest in ["Cargo.toml", "python/Cargo.toml"] {
        for (name, version, licence, _) in packages(&repo.join(manifest)) {
            let licence = licence.unwrap_or_else(|| {
                panic!("{name} {version} ({manifest}) declares no SPDX licence")
            });
            assert!(
                allowed(&licence),
                "{name} {version} ({manifest}) is under {licence}, not on the allow-list"
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} packages");
}

#[test]
fn the_declared_oldest_rust_is_no_older_than_any_dependency_needs() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let version = |v: &str| -> Vec<u32> {
        let mut parts: Vec<u32> = v.split('.').map(|x| x.parse().unwrap()).collect();
        parts.resize(3, 0);
        parts
    };
    let all = packages(&repo.join("Cargo.toml"));
    let ours = all
        .iter()
        .find(|p| p.0 == env!("CARGO_PKG_NAME"))
        .and_then(|p| p.3.clone())
        .expect("the crate declares rust-version");
    for (name, v, _, needs) in &all {
        if let Some(needs) = needs {
            assert!(
                version(&ours) >= version(needs),
                "{name} {v} needs Rust {needs}, the crate declares {ours}"
            );
        }
    }
}

#[test]
fn the_licence_expressions_are_read_as_spdx_says() {
    assert!(allowed("MIT OR Apache-2.0"));
    assert!(allowed("(MIT OR Apache-2.0) AND Unicode-3.0"));
    assert!(allowed("MIT/Apache-2.0"));
    assert!(!allowed("GPL-3.0"));
    assert!(!allowed("MIT AND GPL-3.0"));
    assert!(allowed("GPL-3.0 OR MIT"));
}
