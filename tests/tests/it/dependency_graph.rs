//! The workspace's dependency graph is the one docs/ARCHITECTURE.md draws: read from
//! `cargo metadata` (offline, no resolution), every workspace crate depends on exactly the
//! workspace crates listed here, the optional ones only through the named feature, and no
//! dev- or build-dependency points between workspace crates. Adding a dependency that goes the
//! wrong way (sim on scenes, train on the generator outside `generate`, …) fails this test; a
//! deliberate change updates the table here and the drawing in ARCHITECTURE.md together. One
//! test reads the resolved graph (from Cargo.lock, still offline): sneak-doa links no burn crate.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// A workspace dependency and the feature that enables it (None = always).
type Edge = (&'static str, Option<&'static str>);

/// (crate, its workspace dependencies).
const EXPECTED: &[(&str, &[Edge])] = &[
    ("sneak-seed", &[]),
    ("sneak-sim", &[("sneak-seed", None)]),
    ("sneak-scenes", &[("sneak-sim", None), ("sneak-seed", None)]),
    ("sneak-format", &[]),
    (
        "sneak-footsteps",
        &[
            ("sneak-scenes", None),
            ("sneak-format", None),
            ("sneak-seed", None),
        ],
    ),
    ("sneak-plot", &[]),
    ("sneak-cli", &[]),
    ("sneak-doa", &[("sneak-sim", None), ("sneak-format", None)]),
    (
        "sneak-gen",
        &[
            ("sneak-sim", None),
            ("sneak-scenes", None),
            ("sneak-footsteps", None),
            ("sneak-format", None),
            ("sneak-plot", None),
            ("sneak-cli", None),
            ("sneak-seed", None),
        ],
    ),
    (
        "sneak-train",
        &[
            ("sneak-doa", None),
            ("sneak-format", None),
            ("sneak-plot", None),
            ("sneak-cli", None),
            ("sneak-seed", None),
            ("sneak-gen", Some("generate")),
        ],
    ),
    (
        "sneak-tests",
        &[
            ("sneak-sim", None),
            ("sneak-scenes", None),
            ("sneak-footsteps", None),
            ("sneak-format", None),
            ("sneak-gen", None),
            ("sneak-train", None),
            ("sneak-seed", None),
        ],
    ),
];

/// `cargo metadata --format-version 1 --no-deps --offline` of the workspace.
fn metadata() -> Value {
    cargo_metadata(&["--no-deps"])
}

/// `cargo metadata --format-version 1 --offline` with `extra` flags, of the workspace.
fn cargo_metadata(extra: &[&str]) -> Value {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml");
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(extra)
        .arg("--manifest-path")
        .arg(&manifest)
        .output()
        .expect("running cargo metadata");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

fn packages(m: &Value) -> BTreeMap<String, &Value> {
    m["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| (p["name"].as_str().expect("name").to_string(), p))
        .collect()
}

/// The feature of `pkg` that enables the optional dependency `dep` (`dep:NAME` or `NAME` in
/// its list); panics unless exactly one does.
fn enabling_feature(pkg: &Value, dep: &str) -> String {
    let features = pkg["features"].as_object().expect("features");
    let on: Vec<&String> = features
        .iter()
        .filter(|(_, list)| {
            list.as_array().expect("feature list").iter().any(|f| {
                let f = f.as_str().unwrap_or("");
                f == format!("dep:{dep}") || f == dep
            })
        })
        .map(|(name, _)| name)
        .collect();
    assert_eq!(
        on.len(),
        1,
        "{}: optional {dep} should be enabled by exactly one feature, found {on:?}",
        pkg["name"]
    );
    on[0].clone()
}

#[test]
fn workspace_crates_depend_on_each_other_as_architecture_md_draws() {
    let m = metadata();
    let pkgs = packages(&m);
    let members: BTreeSet<&str> = pkgs.keys().map(String::as_str).collect();
    let expected_members: BTreeSet<&str> = EXPECTED.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        members, expected_members,
        "the workspace's crates are not the ones this test (and ARCHITECTURE.md) knows"
    );
    for (name, want) in EXPECTED {
        let pkg = pkgs[*name];
        let mut normal = BTreeMap::new();
        for d in pkg["dependencies"].as_array().expect("dependencies") {
            let dep = d["name"].as_str().expect("dependency name");
            if !members.contains(dep) {
                continue;
            }
            let kind = d["kind"].as_str();
            assert!(
                kind.is_none(),
                "{name} has a {} dependency on the workspace crate {dep}: only normal \
                 dependencies may point between workspace crates",
                kind.unwrap_or("?")
            );
            let feature = d["optional"]
                .as_bool()
                .unwrap_or(false)
                .then(|| enabling_feature(pkg, dep));
            normal.insert(dep.to_string(), feature);
        }
        let want: BTreeMap<String, Option<String>> = want
            .iter()
            .map(|(d, f)| (d.to_string(), f.map(str::to_string)))
            .collect();
        assert_eq!(
            normal, want,
            "{name}'s workspace dependencies (name → enabling feature) differ from \
             docs/ARCHITECTURE.md"
        );
    }
}

#[test]
fn the_trainer_builds_without_the_generator_by_default_and_the_workspace_tests_ablate() {
    let m = metadata();
    let pkgs = packages(&m);
    let train = pkgs["sneak-train"];
    let default: Vec<&str> = train["features"]["default"]
        .as_array()
        .map(|v| v.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    assert!(
        !default.contains(&"ablate") && !default.contains(&"generate"),
        "sneak-train's default features {default:?} must not link the generator"
    );
    // `ablate` renders its datasets through the streaming feature's link to the generator.
    let ablate: Vec<&str> = train["features"]["ablate"]
        .as_array()
        .map(|v| v.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    assert_eq!(ablate, ["generate"], "sneak-train's ablate feature");
    // `cargo test --workspace` unifies features: the tests crate switching `ablate` on is what
    // builds and runs the trainer's ablate tests there.
    let tests = pkgs["sneak-tests"];
    let dep = tests["dependencies"]
        .as_array()
        .expect("dependencies")
        .iter()
        .find(|d| d["name"] == "sneak-train" && d["kind"].is_null())
        .expect("sneak-tests depends on sneak-train");
    let features: Vec<&str> = dep["features"]
        .as_array()
        .map(|v| v.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    assert!(
        features.contains(&"ablate"),
        "sneak-tests must enable sneak-train/ablate (found {features:?})"
    );
}

/// The pipeline's stages, each a top-level folder (the design's crates, upstream first).
const STAGES: &[&str] = &["sim", "scenes", "footsteps", "gen", "train", "tests"];

/// The folder tree shows the arrows: the pipeline's stages at the top level, the building blocks
/// that stages share (the format, the seed scheme, the binaries' CLI glue, plotting, classical
/// DOA) under `crates/`. A block depends on no stage but the physics root `sim` (sneak-doa takes
/// the speed of sound from it), and every block is used by at least one stage.
#[test]
fn stages_sit_at_the_top_level_and_shared_blocks_under_crates() {
    let m = metadata();
    let pkgs = packages(&m);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let root = root.canonicalize().expect("workspace root");
    let folder = |name: &str| -> String {
        let manifest = Path::new(pkgs[name]["manifest_path"].as_str().expect("manifest_path"));
        let dir = manifest
            .parent()
            .expect("crate folder")
            .canonicalize()
            .expect("crate folder");
        dir.strip_prefix(&root)
            .expect("a member inside the workspace")
            .to_string_lossy()
            .replace('\\', "/")
    };
    let deps = |name: &str| -> Vec<String> {
        pkgs[name]["dependencies"]
            .as_array()
            .expect("dependencies")
            .iter()
            .filter(|d| d["kind"].is_null())
            .filter_map(|d| d["name"].as_str())
            .filter(|d| pkgs.contains_key(*d))
            .map(str::to_string)
            .collect()
    };
    let mut blocks = Vec::new();
    for name in pkgs.keys() {
        let dir = folder(name);
        if let Some(block) = dir.strip_prefix("crates/") {
            assert!(
                !block.contains('/'),
                "{name}: nested below crates/ at {dir}"
            );
            blocks.push(name.clone());
        } else {
            assert!(
                STAGES.contains(&dir.as_str()),
                "{name} at {dir}/: neither a pipeline stage ({STAGES:?}) nor under crates/"
            );
        }
    }
    for b in &blocks {
        for d in deps(b) {
            let dir = folder(&d);
            assert!(
                dir.starts_with("crates/") || dir == "sim",
                "{b} (a shared block) depends on the stage {d} at {dir}/"
            );
        }
        let users: Vec<&String> = pkgs.keys().filter(|p| deps(p).contains(b)).collect();
        assert!(
            users.iter().any(|u| !folder(u).starts_with("crates/")),
            "{b} is under crates/ but no stage uses it (users: {users:?})"
        );
    }
    for expected in [
        "sneak-format",
        "sneak-seed",
        "sneak-cli",
        "sneak-plot",
        "sneak-doa",
    ] {
        assert!(
            blocks.iter().any(|b| b == expected),
            "{expected} not under crates/"
        );
    }
}

/// The host's target triple (`rustc -vV`), whose dependencies the resolved graph is filtered
/// to: offline, cargo has only the manifests of the crates this platform builds.
fn host_triple() -> String {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .arg("-vV")
        .output()
        .expect("running rustc -vV");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV names the host")
        .to_string()
}

/// sneak-doa is the classical signal processing the trainer learns from, usable without the
/// trainer: nothing it links, directly or through any crate in the resolved graph (lock file,
/// workspace features unified, this platform), is a burn crate. Normal and build dependencies
/// count; dev dependencies do not link into the library.
#[test]
fn the_doa_crate_links_no_burn_even_transitively() {
    let m = cargo_metadata(&["--filter-platform", &host_triple()]);
    let names: BTreeMap<&str, &str> = m["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| {
            (
                p["id"].as_str().expect("id"),
                p["name"].as_str().expect("name"),
            )
        })
        .collect();
    let nodes: BTreeMap<&str, &Value> = m["resolve"]["nodes"]
        .as_array()
        .expect("resolve.nodes")
        .iter()
        .map(|n| (n["id"].as_str().expect("node id"), n))
        .collect();
    let root = names
        .iter()
        .find(|(_, n)| **n == "sneak-doa")
        .map(|(id, _)| *id)
        .expect("sneak-doa in the resolved graph");
    // Breadth first, remembering how each crate was reached, to name the path on failure.
    let mut via: BTreeMap<&str, &str> = BTreeMap::new();
    let mut queue = vec![root];
    let mut seen = BTreeSet::from([root]);
    while let Some(id) = queue.pop() {
        for d in nodes[id]["deps"].as_array().expect("deps") {
            let links = d["dep_kinds"]
                .as_array()
                .expect("dep_kinds")
                .iter()
                .any(|k| k["kind"].as_str() != Some("dev"));
            let dep = d["pkg"].as_str().expect("pkg");
            if links && seen.insert(dep) {
                via.insert(dep, id);
                queue.push(dep);
            }
        }
    }
    assert!(seen.len() > 3, "sneak-doa's graph looks empty: {seen:?}");
    for id in &seen {
        if names[id].starts_with("burn") {
            let mut path = vec![names[id]];
            let mut at = *id;
            while let Some(&from) = via.get(at) {
                path.push(names[from]);
                at = from;
            }
            path.reverse();
            panic!("sneak-doa links burn: {}", path.join(" -> "));
        }
    }
    // And the trainer does take its signal processing from it.
    let train = nodes[names
        .iter()
        .find(|(_, n)| **n == "sneak-train")
        .map(|(id, _)| *id)
        .expect("sneak-train")];
    assert!(
        train["deps"]
            .as_array()
            .expect("deps")
            .iter()
            .any(|d| d["pkg"].as_str() == Some(root)),
        "sneak-train depends on sneak-doa"
    );
}
