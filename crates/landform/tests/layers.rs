//! The import rule: the library is built in layers (see `src/lib.rs`), each module importing only
//! from layers below it, and no crate of the workspace has an import circle between its modules.
//!
//! The check reads the sources: every `crate::<module>` path outside comments is an import of
//! that top-level module (a file `src/a.rs` or a folder `src/a/`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's layers, bottom first: a module may import from any module of a lower layer.
/// Modules of one layer may import each other only where this list orders them within it
/// (`layout` before `biome`).
const LAYERS: &[&[&str]] = &[
    &["limits", "memo", "seed", "simd", "slot"],
    &["curve", "noise"],
    &["config"],
    &["grid"],
    &["layout"],
    &["analyze", "biome", "erosion", "mesh", "scatter"],
    &["world"],
    &["join"],
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read source folder") {
        let path = entry.expect("folder entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The lines of `text` without `//` comments (doc comments included); string literals are left
/// as they are (`crate::` appears in none of this project's).
fn code_lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines().map(|l| l.split("//").next().unwrap_or(""))
}

/// The top-level modules named by `crate::a` paths and `crate::{a, b::C}` groups in `code`.
fn crate_imports(code: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        if code[..at]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_')
        {
            continue; // `other_crate::`, not ours
        }
        let rest = &code[at + 7..];
        if let Some(group) = rest.strip_prefix('{') {
            // Top-level items of the group: split at commas outside nested braces.
            let mut depth = 0;
            let mut start = 0;
            for (k, ch) in group.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        out.push(ident(&group[start..k]));
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(ident(&group[start..k]));
                        start = k + 1;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident(rest));
        }
    }
    out.retain(|n| n.chars().next().is_some_and(char::is_lowercase) && n != "self");
    out
}

/// Top-level module of every file of a crate's `src` and the top-level modules it imports.
fn import_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(src).expect("inside src");
        let first = rel.components().next().expect("a path").as_os_str();
        let module = first.to_string_lossy().trim_end_matches(".rs").to_string();
        let text = std::fs::read_to_string(&file).expect("read source");
        let code: Vec<&str> = code_lines(&text).collect();
        let code = code.join("\n");
        let imports = graph.entry(module.clone()).or_default();
        for name in crate_imports(&code) {
            if name != module {
                imports.insert(name);
            }
        }
    }
    graph
}

/// An import circle in `graph`, if there is one, as the modules along it.
fn find_circle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == node) {
            let mut circle = path[i..].to_vec();
            circle.push(node.to_string());
            return Some(circle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

#[test]
fn library_modules_import_only_from_lower_layers() {
    let graph = import_graph(&workspace().join("crates/landform/src"));
    let mut wrong = Vec::new();
    for (module, imports) in &graph {
        if module == "lib" {
            continue;
        }
        let Some(own) = rank(module) else {
            wrong.push(format!(
                "module `{module}` is in no layer of tests/layers.rs"
            ));
            continue;
        };
        for import in imports {
            match rank(import) {
                Some(r) if r < own => {}
                Some(r) if r == own && module == "biome" && import == "layout" => {}
                _ => wrong.push(format!(
                    "`{module}` imports `{import}` from its layer or above"
                )),
            }
        }
    }
    assert!(wrong.is_empty(), "layer rule broken:\n{}", wrong.join("\n"));
}

#[test]
fn no_crate_of_the_workspace_has_an_import_circle() {
    for krate in ["landform", "landform-io", "landform-cli", "landform-view"] {
        let graph = import_graph(&workspace().join("crates").join(krate).join("src"));
        assert!(graph.len() > 1, "{krate}: found its modules");
        if let Some(circle) = find_circle(&graph) {
            panic!("{krate}: import circle {}", circle.join(" -> "));
        }
    }
}

#[test]
fn imports_are_read_from_paths_and_groups() {
    let code =
        "use crate::grid::Region;\nuse crate::{config::{A, B}, mesh, self};\nx = other_crate::z;";
    assert_eq!(crate_imports(code), ["grid", "config", "mesh"]);
}

#[test]
fn the_circle_finder_finds_circles() {
    let graph: BTreeMap<String, BTreeSet<String>> = [
        ("a", vec!["b"]),
        ("b", vec!["c"]),
        ("c", vec!["a"]),
        ("d", vec![]),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.into_iter().map(String::from).collect()))
    .collect();
    assert_eq!(
        find_circle(&graph),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
}
