//! The crate's modules (and every other crate's of the repository) import one another in one
//! direction only, and no CLI command imports another command: the graph of `crate::` and
//! `super::` paths between the files of `src/` has no circle (issue 23, item 6). A module's own
//! `mod` declarations are not edges, nor are the paths of its `#[cfg(test)]` unit tests; a path that names the crate root (`crate::InputError`) is
//! not either, since `lib.rs` only declares modules and re-exports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`short::grid`) of every source file, with its text.
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<String, String>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).expect("src readable").flatten().collect();
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let p = e.path();
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            let mut pre = prefix.to_vec();
            pre.push(name);
            modules(&p, &pre, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            let mut path = prefix.to_vec();
            if name != "mod" && name != "lib" {
                path.push(name);
            }
            out.insert(path.join("::"), std::fs::read_to_string(&p).unwrap());
        }
    }
}

/// The modules `text` (of module `me`) names through `crate::` or `super::` paths.
fn edges(me: &str, text: &str, known: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    // Depth of braces inside a `#[cfg(test)]` module (`None`: not in one); its unit tests may
    // use any module.
    let mut in_test: Option<i64> = None;
    let mut test_next = false;
    for line in text.lines() {
        let code = line.trim_start();
        if code.starts_with("#[cfg(test)]") {
            test_next = true;
            continue;
        }
        if test_next || in_test.is_some() {
            let opens = code.matches('{').count() as i64 - code.matches('}').count() as i64;
            let depth = in_test.unwrap_or(0) + opens;
            test_next = test_next && depth == 0 && !code.ends_with(';');
            in_test = (depth > 0).then_some(depth);
            continue;
        }
        if code.starts_with("//") {
            continue;
        }
        for (anchor, base) in [("crate::", String::new()), ("super::", parent(me))] {
            let mut rest = code;
            while let Some(i) = rest.find(anchor) {
                let before = rest[..i].chars().last();
                let tail = &rest[i + anchor.len()..];
                rest = tail;
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                let mut path: Vec<String> = if base.is_empty() {
                    Vec::new()
                } else {
                    base.split("::").map(str::to_string).collect()
                };
                let mut best = None;
                for seg in tail.split("::") {
                    let id: String = seg
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if id.is_empty() || id.len() != seg.len() && !seg.starts_with(&id) {
                        break;
                    }
                    path.push(id.clone());
                    let p = path.join("::");
                    if known.contains(&p) {
                        best = Some(p);
                    }
                    if id.len() != seg.len() {
                        break;
                    }
                }
                if let Some(t) = best {
                    if t != me && !t.is_empty() {
                        out.insert(t);
                    }
                }
            }
        }
    }
    out
}

fn parent(me: &str) -> String {
    me.rsplit_once("::")
        .map(|(p, _)| p.to_string())
        .unwrap_or_default()
}

/// A circle of the graph, if any (depth-first search).
fn circle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == m).unwrap();
                    let mut c = stack[at..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(n, graph, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

/// The module graph of the crate whose sources are in `src` (relative to the workspace root).
fn graph_of(src: &str) -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(src);
    let mut files = BTreeMap::new();
    modules(&root, &[], &mut files);
    assert!(!files.is_empty(), "no sources in {}", root.display());
    let known: BTreeSet<String> = files.keys().cloned().collect();
    files
        .iter()
        .map(|(m, text)| (m.clone(), edges(m, text, &known)))
        .collect()
}

#[test]
fn the_module_graph_has_no_circle() {
    let graph = graph_of("crates/analysis/src");
    // The graph is what it claims to be: the edges the layering rests on are seen.
    assert!(graph["short::sweep"].contains("short::ip"));
    assert!(graph["short::grid"].contains("short::checkpoint"));
    assert!(graph["flights"].contains("validation::case"));
    if let Some(c) = circle(&graph) {
        panic!("import circle: {}", c.join(" -> "));
    }
}

/// Every other crate of the repository (the workspace's members with sources) has no circle
/// either, and no CLI command imports another command.
#[test]
fn no_crate_of_the_repository_has_a_circle_and_no_command_imports_another() {
    let manifest = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../Cargo.toml"))
        .expect("workspace manifest");
    let members: Vec<String> = manifest
        .split("members = [")
        .nth(1)
        .and_then(|r| r.split(']').next())
        .expect("members list")
        .split(',')
        .map(|m| m.trim().trim_matches('"').to_string())
        .filter(|m| !m.is_empty())
        .collect();
    assert!(members.len() >= 5, "{members:?}");
    for m in &members {
        let graph = graph_of(&format!("{m}/src"));
        if let Some(c) = circle(&graph) {
            panic!("import circle in {m}: {}", c.join(" -> "));
        }
    }
    let cli = graph_of("crates/tetherdyn/src");
    let command = |m: &str| {
        m.strip_prefix("commands::")
            .map(|r| r.split("::").next().unwrap_or(r).to_string())
    };
    assert!(cli.keys().any(|m| command(m).is_some()), "the CLI has commands");
    for (m, to) in &cli {
        let Some(a) = command(m) else { continue };
        for t in to {
            if let Some(b) = command(t) {
                assert_eq!(a, b, "command `{a}` ({m}) imports command `{b}` ({t})");
            }
        }
    }
}
