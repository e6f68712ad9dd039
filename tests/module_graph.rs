//! The layout's one rule (#14): the top-level modules of `src/` depend only on modules below
//! them in docs/architecture.md's layout table (`LAYERS`, top first), so dependencies point one way and
//! no import cycle can form. Every `crate::<module>` a file names (in code or in a doc link) is
//! an edge from the file's top-level module to that one.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The top-level modules, highest first, as docs/architecture.md's layout table lists them (checked
/// against that table below).
const LAYERS: &[&str] = &["viewer", "experiments", "eval", "gpu", "cpu", "scene", "output", "shaders", "ao", "vk", "progress", "error"];

/// The `src/` modules docs/architecture.md's layout table names, in its order: each row's first cell, as
/// `src/name/` or `src/name.rs`, several to a row where the cell lists several (`main.rs`
/// aside: it is the binary, not a module).
fn readme_layers() -> Vec<String> {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md")).unwrap();
    let table = readme.split("## Layout").nth(1).expect("a Layout section").split("\n## ").next().unwrap();
    let mut modules = Vec::new();
    for row in table.lines().filter(|l| l.starts_with("| `src/")) {
        let first_cell = row.split('|').nth(1).unwrap();
        for path in first_cell.split('`').filter(|p| p.starts_with("src/")) {
            let name = path.trim_start_matches("src/").trim_end_matches('/').trim_end_matches(".rs");
            if name != "main" {
                modules.push(name.to_string());
            }
        }
    }
    modules
}

/// What `lib.rs` re-exports at the crate root (`pub use module::…` lines): name → module.
fn root_reexports(lib: &str) -> BTreeMap<String, String> {
    let mut names = BTreeMap::new();
    for line in lib.lines().filter_map(|l| l.strip_prefix("pub use ")) {
        let (module, rest) = line.split_once("::").expect("a `pub use module::…` line");
        let list = rest.trim_end_matches(';');
        let list = list.rsplit_once("::").map_or(list, |(_, tail)| tail);
        for name in list.trim_matches(|c| c == '{' || c == '}').split(',') {
            names.insert(name.trim().to_string(), module.trim().to_string());
        }
    }
    names
}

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
    let reexports = root_reexports(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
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
            let target = reexports.get(name).map_or(name, String::as_str);
            if target != first {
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
fn every_dependency_points_down_the_layers() {
    let graph = module_graph();
    for (module, deps) in &graph {
        eprintln!("{module} -> {}", deps.iter().cloned().collect::<Vec<_>>().join(", "));
    }
    let layer = |m: &str| LAYERS.iter().position(|&l| l == m);
    let modules: BTreeSet<&str> = graph.keys().map(String::as_str).collect();
    assert_eq!(modules, LAYERS.iter().copied().collect(), "the top-level modules are not the layers listed");
    assert_eq!(readme_layers(), LAYERS, "docs/architecture.md's layout table lists the modules in another order than LAYERS");
    for (module, deps) in &graph {
        for dep in deps {
            let (from, to) = (layer(module).unwrap(), layer(dep).unwrap_or_else(|| panic!("src/{module} names crate::{dep}, which is no top-level module")));
            assert!(to > from, "src/{module} depends on {dep}, which the layout lists above it");
        }
    }
    assert_eq!(find_cycle(&graph), None, "an import cycle between top-level modules");
}
