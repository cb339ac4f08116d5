//! No file-level import cycle inside any crate: the files of a crate, with an edge A → B when
//! A's code names an item that B defines (a `use`, a re-export, or a path such as
//! `crate::data::Clip` in a signature), form a DAG. A module file that re-exports an item
//! (`pub use table::Clip`) is looked through to the file that defines it, so importing a
//! re-export is an edge to its source, not to the module that lists it; a child that imports its
//! own parent's items while the parent re-exports the child is a cycle.
//!
//! Read as text, like a reviewer reads it: comments and the trailing `#[cfg(test)] mod tests`
//! block are left out (a test may `use super::*`). This is what keeps "one concept per module"
//! true as the code grows: a cycle means two files are one concept, or a shared piece wants a
//! file of its own.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The source folders checked: every library and binary of the workspace.
const CRATES: &[&str] = &[
    "sim/src",
    "scenes/src",
    "footsteps/src",
    "gen/src",
    "train/src",
    "crates/format/src",
    "crates/cli/src",
    "crates/seed/src",
    "crates/plot/src",
    "crates/doa/src",
];

/// A module path below the crate root (`[]` is lib.rs / main.rs).
type ModPath = Vec<String>;

struct Module {
    /// Code with comments and the trailing test block removed.
    code: String,
    /// Child modules it declares (`mod x;`).
    children: BTreeSet<String>,
    /// Re-exported names → the path they come from (`pub use a::b::Name` gives Name → a::b::Name;
    /// None for another crate's item).
    reexports: Vec<(String, Option<Vec<String>>)>,
}

/// The code without comments and with string and char literals emptied (`"…"` → `""`), so that
/// neither prose nor a help text is read as a path.
fn strip_comments(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let c: Vec<char> = src.chars().collect();
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        match (c[i], next) {
            ('/', Some('/')) => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
                continue;
            }
            ('/', Some('*')) => {
                let mut depth = 0;
                while i < c.len() {
                    if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                        depth += 1;
                        i += 1;
                    } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                        depth -= 1;
                        i += 1;
                        if depth == 0 {
                            i += 1;
                            break;
                        }
                    }
                    i += 1;
                }
                continue;
            }
            ('r', Some('"' | '#')) if i == 0 || !is_ident(c[i - 1]) => {
                // A raw string r#"…"#: skip to the quote followed by as many hashes.
                let mut j = i + 1;
                let mut hashes = 0;
                while c.get(j) == Some(&'#') {
                    hashes += 1;
                    j += 1;
                }
                if c.get(j) != Some(&'"') {
                    out.push(c[i]);
                    i += 1;
                    continue;
                }
                j += 1;
                while j < c.len()
                    && !(c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')))
                {
                    j += 1;
                }
                out.push_str("\"\"");
                i = j + 1 + hashes;
                continue;
            }
            ('"', _) => {
                let mut j = i + 1;
                while j < c.len() && c[j] != '"' {
                    j += if c[j] == '\\' { 2 } else { 1 };
                }
                out.push_str("\"\"");
                i = j + 1;
                continue;
            }
            ('\'', Some('\\')) => {
                let mut j = i + 2;
                while j < c.len() && c[j] != '\'' {
                    j += 1;
                }
                out.push_str("' '");
                i = j + 1;
                continue;
            }
            ('\'', Some(_)) if c.get(i + 2) == Some(&'\'') => {
                out.push_str("' '");
                i += 3;
                continue;
            }
            (ch, _) => out.push(ch),
        }
        i += 1;
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Drops the conventional trailing `#[cfg(test)] mod tests { … }` block and `#[cfg(test)]`
/// module declarations (test helpers are not part of the library's graph).
fn strip_tests(code: &str) -> String {
    let mut out = String::new();
    let mut lines = code.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "#[cfg(test)]" {
            let Some(next) = lines.next() else { break };
            let t = next.trim();
            if t.ends_with('{') && t.contains("mod ") {
                break;
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// Expands the use trees of `code` into full paths (`a::{b, c::d}` → `a::b`, `a::c::d`), each with
/// whether it is a `pub use`.
fn use_paths(code: &str) -> Vec<(bool, Vec<String>)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = find_word(rest, "use") {
        let head = rest[..at].trim_end();
        let public = head.ends_with("pub") || head.ends_with(')') && head.contains("pub(");
        let after = &rest[at + 3..];
        let Some(end) = after.find(';') else { break };
        let tree = after[..end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        expand(&tree, &mut Vec::new(), &mut |p| out.push((public, p)));
        rest = &after[end..];
    }
    out
}

/// The byte offset of `word` standing alone (not part of a longer identifier).
fn find_word(s: &str, word: &str) -> Option<usize> {
    let is_id = |c: char| c.is_alphanumeric() || c == '_';
    let mut from = 0;
    while let Some(i) = s[from..].find(word) {
        let at = from + i;
        let before = s[..at].chars().next_back();
        let after = s[at + word.len()..].chars().next();
        let lead = s[..at].trim_end();
        let starts_item = lead.is_empty()
            || lead.ends_with([';', '{', '}', ']'])
            || lead.ends_with("pub")
            || lead.ends_with(')')
                && lead
                    .rsplit_once("pub(")
                    .is_some_and(|(_, r)| !r.contains(' '));
        if !before.is_some_and(is_id) && after.is_some_and(char::is_whitespace) && starts_item {
            return Some(at);
        }
        from = at + word.len();
    }
    None
}

fn expand(tree: &str, prefix: &mut Vec<String>, emit: &mut dyn FnMut(Vec<String>)) {
    if let Some(open) = tree.find('{') {
        let base: Vec<String> = tree[..open]
            .split("::")
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let n = prefix.len();
        prefix.extend(base);
        let (mut depth, mut start) = (0, 0);
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&inner[start..i], prefix, emit);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand(&inner[start..], prefix, emit);
        prefix.truncate(n);
    } else {
        // `a::b as c` names a::b.
        let tree = tree.split(" as ").next().unwrap_or(tree).trim();
        if !tree.is_empty() {
            let mut p = prefix.clone();
            p.extend(
                tree.split("::")
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(String::from),
            );
            emit(p);
        }
    }
}

/// Paths written inline in code: `crate::a::b`, `super::x`, `self::y`.
fn inline_paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let b = code.as_bytes();
    let is_id = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < b.len() {
        let starts = ["crate::", "super::", "self::"]
            .iter()
            .find(|k| b[i..].starts_with(k.as_bytes()));
        if let Some(k) = starts.filter(|_| i == 0 || !is_id(b[i - 1]) && b[i - 1] != b':') {
            let mut j = i + k.len();
            while j < b.len() && (is_id(b[j]) || b[j..].starts_with(b"::")) {
                j += if b[j] == b':' { 2 } else { 1 };
            }
            let p: Vec<String> = code[i..j]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            // `super::{a, b}` of a use tree is read by `use_paths`; a bare keyword names nothing.
            if p.iter()
                .any(|s| !matches!(s.as_str(), "crate" | "super" | "self"))
            {
                out.push(p);
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn load(root: &Path) -> BTreeMap<ModPath, Module> {
    let mut mods = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path: PathBuf = entry.unwrap().path();
            if path.is_dir() {
                // Binaries' folders (src/bin/NAME/) are crates of their own.
                if path.file_name().is_some_and(|n| n != "bin") {
                    stack.push(path);
                }
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(root).unwrap().with_extension("");
            let mut mp: ModPath = rel
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if matches!(mp.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                mp.pop();
            }
            if mp.first().is_some_and(|s| s == "bin") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let code = strip_tests(&strip_comments(&text));
            let children = code
                .lines()
                .filter_map(|l| {
                    let l = l.trim();
                    let l = l
                        .strip_prefix("pub ")
                        .or_else(|| {
                            l.split_once(") ")
                                .filter(|_| l.starts_with("pub("))
                                .map(|x| x.1)
                        })
                        .unwrap_or(l);
                    l.strip_prefix("mod ")?
                        .strip_suffix(';')
                        .map(|s| s.trim().to_string())
                })
                .collect();
            mods.insert(
                mp,
                Module {
                    code,
                    children,
                    reexports: Vec::new(),
                },
            );
        }
    }
    let keys: Vec<ModPath> = mods.keys().cloned().collect();
    for k in keys {
        let m = &mods[&k];
        let mut re = Vec::new();
        for (public, p) in use_paths(&m.code) {
            if public {
                let name = p.last().cloned().unwrap_or_default();
                re.push((name, absolute(&mods, &k, &p)));
            }
        }
        mods.get_mut(&k).unwrap().reexports = re;
    }
    mods
}

/// `p` as written in module `at`, made absolute (from the crate root); None for other crates.
fn absolute(mods: &BTreeMap<ModPath, Module>, at: &ModPath, p: &[String]) -> Option<Vec<String>> {
    let mut base = at.clone();
    let mut rest = p;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
        }
        Some("super") => {
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        Some("self") => rest = &rest[1..],
        Some(first) if mods[at].children.contains(first) => {}
        _ => return None,
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

/// The file that defines what the absolute path `p` names: down the declared modules, then
/// through re-exports (None: another crate's item, re-exported).
fn resolve(mods: &BTreeMap<ModPath, Module>, p: &[String], depth: usize) -> Option<ModPath> {
    let mut m: ModPath = Vec::new();
    let mut i = 0;
    while i < p.len() && mods.contains_key(&[m.clone(), vec![p[i].clone()]].concat()) {
        m.push(p[i].clone());
        i += 1;
    }
    if depth < 8
        && let Some(name) = p.get(i)
        && let Some((_, from)) = mods[&m].reexports.iter().find(|(re, _)| re == name)
    {
        return from.as_ref().and_then(|f| resolve(mods, f, depth + 1));
    }
    Some(m)
}

fn edges(mods: &BTreeMap<ModPath, Module>) -> BTreeMap<ModPath, BTreeSet<ModPath>> {
    let mut out = BTreeMap::new();
    for (k, m) in mods {
        let written = use_paths(&m.code)
            .into_iter()
            .map(|x| x.1)
            .chain(inline_paths(&m.code));
        let targets: BTreeSet<ModPath> = written
            .filter_map(|p| absolute(mods, k, &p))
            .filter_map(|abs| resolve(mods, &abs, 0))
            .filter(|t| t != k)
            .collect();
        out.insert(k.clone(), targets);
    }
    out
}

/// The strongly connected components of more than one file (each a set of files that import
/// each other, directly or not), with the edges inside each: empty iff the graph is a DAG.
fn cycles(g: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Vec<Vec<(ModPath, ModPath)>> {
    let reach = |from: &ModPath| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(v) = stack.pop() {
            for w in g.get(&v).into_iter().flatten() {
                if seen.insert(w.clone()) {
                    stack.push(w.clone());
                }
            }
        }
        seen
    };
    let reachable: BTreeMap<&ModPath, BTreeSet<ModPath>> =
        g.keys().map(|v| (v, reach(v))).collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for v in g.keys() {
        if done.contains(v) || !reachable[v].contains(v) {
            continue;
        }
        let scc: BTreeSet<ModPath> = reachable[v]
            .iter()
            .filter(|w| reachable[*w].contains(v))
            .cloned()
            .collect();
        done.extend(scc.iter().cloned());
        let inner = scc
            .iter()
            .flat_map(|a| {
                g[a].iter()
                    .filter(|b| scc.contains(*b))
                    .map(move |b| (a.clone(), b.clone()))
            })
            .collect();
        out.push(inner);
    }
    out
}

fn show(p: &ModPath) -> String {
    if p.is_empty() {
        "(crate root)".into()
    } else {
        p.join("::")
    }
}

#[test]
fn no_crate_has_a_file_level_import_cycle() {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut found = Vec::new();
    for krate in CRATES {
        let mods = load(&ws.join(krate));
        assert!(
            mods.len() > 1 || *krate == "crates/seed/src" || *krate == "crates/cli/src",
            "{krate}: no modules read"
        );
        for scc in cycles(&edges(&mods)) {
            let e: Vec<String> = scc
                .iter()
                .map(|(a, b)| format!("{} → {}", show(a), show(b)))
                .collect();
            found.push(format!("{krate}: {}", e.join(", ")));
        }
    }
    assert!(
        found.is_empty(),
        "file-level import cycles:\n  {}",
        found.join("\n  ")
    );
}

/// The checker itself finds a cycle when one is there, looks through re-exports, and leaves
/// out test blocks and comments.
#[test]
fn the_checker_sees_cycles_through_reexports_and_ignores_tests() {
    let dir = tempfile::tempdir().unwrap();
    let write = |rel: &str, text: &str| {
        let p = dir.path().join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    };
    write("lib.rs", "pub mod a;\npub mod b;\npub use a::Thing;\n");
    write(
        "a.rs",
        "//! uses crate::b::Other in a comment only\npub struct Thing;\n",
    );
    write(
        "b.rs",
        "use crate::Thing;\npub struct Other(Thing);\n#[cfg(test)]\nmod tests {\n    use crate::b::*;\n}\n",
    );
    let g = edges(&load(dir.path()));
    assert_eq!(
        g[&vec!["b".to_string()]],
        BTreeSet::from([vec!["a".to_string()]])
    );
    assert!(cycles(&g).is_empty());
    // a now names b's item: a → b → a (through the root's re-export of a::Thing).
    write(
        "a.rs",
        "pub struct Thing(pub Option<Box<crate::b::Other>>);\n",
    );
    let c = cycles(&edges(&load(dir.path())));
    let [scc] = &c[..] else {
        panic!("one cycle expected: {c:?}")
    };
    let a = vec!["a".to_string()];
    let b = vec!["b".to_string()];
    assert_eq!(scc, &vec![(a.clone(), b.clone()), (b, a)]);
}
