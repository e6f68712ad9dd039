//! The layout's one rule (#14): dependencies between the top-level modules of `src/` point one
//! way. Every `crate::<module>` a file names (in code or in a doc link) is an edge from the
//! file's top-level module to that one; the graph must have no cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Names `lib.rs` re-exports at the crate root, and the module each comes from.
const ROOT_REEXPORTS: &[(&str, &str)] =
    &[("Result", "error"), ("Error", "error"), ("AoParams", "ao"), ("Preset", "ao"), ("TapLayout", "ao"), ("Technique", "ao"), ("Variant", "ao")];

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The identifiers that follow `crate::` in `text`.
fn crate_paths(text: &str) -> Vec<&str> {
    text.match_indices("crate::")
        .map(|(i, m)| {
            let rest = &text[i + m.len()..];
            let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
            &rest[..end]
        })
        .collect()
}

fn module_graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let relative = file.strip_prefix(&src).unwrap();
        let first = relative.components().next().unwrap().as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
        if first == "lib" || first == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let edges = graph.entry(first.clone()).or_default();
        for name in crate_paths(&text) {
            let target = ROOT_REEXPORTS.iter().find(|(n, _)| *n == name).map_or(name, |(_, m)| m);
            if target != first && !target.is_empty() && target != "open_device" {
                edges.insert(target.to_string());
            }
        }
    }
    graph
}

/// A cycle through the graph, if any (depth-first search with colours).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(node: &str, graph: &BTreeMap<String, BTreeSet<String>>, done: &mut BTreeSet<String>, path: &mut Vec<String>) -> Option<Vec<String>> {
        if let Some(start) = path.iter().position(|n| n == node) {
            let mut cycle = path[start..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, done, path) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph.keys().find_map(|n| visit(n, graph, &mut done, &mut Vec::new()))
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    graph.entry("a".into()).or_default().insert("b".into());
    graph.entry("b".into()).or_default().insert("c".into());
    assert_eq!(find_cycle(&graph), None);
    graph.entry("c".into()).or_default().insert("a".into());
    assert_eq!(find_cycle(&graph), Some(vec!["a".to_string(), "b".into(), "c".into(), "a".into()]));
}

#[test]
fn no_import_cycle_between_the_top_level_modules() {
    let graph = module_graph();
    for (module, deps) in &graph {
        eprintln!("{module} -> {}", deps.iter().cloned().collect::<Vec<_>>().join(", "));
    }
    // the layout's folders are all there, and the experiments sit on top of the rest
    for folder in ["ao", "cpu", "eval", "experiments", "gpu", "scene", "vk"] {
        assert!(graph.contains_key(folder), "src/{folder}/ is missing");
    }
    assert!(graph.values().all(|deps| !deps.contains("experiments")), "a module depends on the experiments");
    assert_eq!(find_cycle(&graph), None, "an import cycle between top-level modules");
}
