//! Shared helpers for the end-to-end tests: small configs and folder comparisons.

use sneak_gen::config::GenConfig;
use sneak_gen::generate::GenerateOptions;
use std::collections::BTreeMap;
use std::path::Path;

/// A dataset small enough to generate several times in one test (2 rooms, ~2.5 min of audio).
pub fn tiny_config(seed: u64) -> GenConfig {
    GenConfig {
        seed,
        rooms: 2,
        minutes: 0.4,
        max_take_s: 10.0,
        empty_fraction: 0.25,
        emptycond_s: 23.0,
        participants_per_room: 1,
        ..GenConfig::default()
    }
}

/// Options for one unsharded, fresh, quiet run into `out`.
pub fn opts(out: &Path) -> GenerateOptions {
    GenerateOptions {
        out: out.to_path_buf(),
        shard: 0,
        num_shards: 1,
        resume: false,
        progress: false,
    }
}

/// Every regular file under `dir` (relative path → bytes), for byte-exact comparisons.
pub fn read_tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .expect("readable dir")
            .flatten()
            .collect();
        entries.sort_by_key(|e| e.path());
        for e in entries {
            let p = e.path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                let rel = p
                    .strip_prefix(base)
                    .expect("under base")
                    .to_string_lossy()
                    .into_owned();
                out.insert(rel, std::fs::read(&p).expect("readable file"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Asserts two dataset folders hold the same files with the same bytes (names the first difference).
pub fn assert_same_tree(a: &Path, b: &Path) {
    let ta = read_tree(a);
    let tb = read_tree(b);
    let ka: Vec<&String> = ta.keys().collect();
    let kb: Vec<&String> = tb.keys().collect();
    if ka != kb {
        let only_a: Vec<_> = ka
            .iter()
            .filter(|k| !tb.contains_key(**k))
            .take(5)
            .collect();
        let only_b: Vec<_> = kb
            .iter()
            .filter(|k| !ta.contains_key(**k))
            .take(5)
            .collect();
        panic!(
            "file lists differ: only in {}: {only_a:?}; only in {}: {only_b:?}",
            a.display(),
            b.display()
        );
    }
    for (k, v) in &ta {
        assert!(
            v == &tb[k],
            "{k} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}
