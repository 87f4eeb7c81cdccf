//! The module layers of ARCHITECTURE.md hold in the source: every `crate::…` path (and every
//! `super::…` path that climbs to the crate root) in `src/` is an import of one top-level module
//! by another; none goes to a module of a higher layer, and the top-level modules import each
//! other without a circle.
//!
//! The layers are read from ARCHITECTURE.md's table (§ Layers, bottom up): each row's modules are
//! the backticked names outside parentheses in its second column. `error`, the library's error
//! type, lies below every layer.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The top-level modules declared in src/lib.rs (`pub mod x;`, `mod x;`).
fn top_level_modules() -> BTreeSet<String> {
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    lib.lines()
        .map(|l| strip_comment(l).trim().to_string())
        .filter_map(|l| {
            let l = l.strip_prefix("pub ").unwrap_or(&l).to_string();
            let name = l
                .strip_prefix("mod ")?
                .strip_suffix(';')?
                .trim()
                .to_string();
            Some(name)
        })
        .collect()
}

/// Layer index (0 = bottom) of every module named in ARCHITECTURE.md's layer table.
fn layers(modules: &BTreeSet<String>) -> BTreeMap<String, usize> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let table = text
        .split("\n## Layers")
        .nth(1)
        .expect("ARCHITECTURE.md has a § Layers");
    let rows: Vec<&str> = table
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2) // header and separator
        .collect();
    assert!(rows.len() >= 5, "no layer table under § Layers");
    let mut layer = BTreeMap::new();
    for (i, row) in rows.iter().enumerate() {
        let cells: Vec<&str> = row.split('|').collect();
        for name in names_outside_parentheses(cells[2]) {
            if modules.contains(&name) {
                assert!(
                    layer.insert(name.clone(), i).is_none(),
                    "`{name}` is in two layers of ARCHITECTURE.md"
                );
            }
        }
    }
    layer.insert("error".to_string(), 0);
    layer
}

/// The backticked identifiers of `cell` at parenthesis depth 0.
fn names_outside_parentheses(cell: &str) -> Vec<String> {
    let (mut depth, mut names, mut inside, mut word) = (0i32, Vec::new(), false, String::new());
    for c in cell.chars() {
        match c {
            '(' if !inside => depth += 1,
            ')' if !inside => depth -= 1,
            '`' => {
                if inside && depth == 0 && word.chars().all(|c| c.is_alphanumeric() || c == '_') {
                    names.push(word.clone());
                }
                inside = !inside;
                word.clear();
            }
            _ if inside => word.push(c),
            _ => {}
        }
    }
    names
}

fn strip_comment(line: &str) -> &str {
    line.find("//").map_or(line, |i| &line[..i])
}

/// Every .rs file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file below src/: src/a/b.rs and src/a/b/mod.rs are [a, b].
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The identifiers that follow `prefix` in `code`: `crate::a::…` gives a, `crate::{a, b::c}`
/// gives a and b.
fn paths_after<'a>(code: &'a str, prefix: &str) -> Vec<(usize, &'a str)> {
    let mut out = Vec::new();
    let ident = |s: &'a str| {
        let end = s
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(s.len());
        &s[..end]
    };
    for (at, _) in code.match_indices(prefix) {
        let before = code[..at].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || "_:$".contains(c)) {
            continue; // part of a longer path, e.g. `super::crate` or `$crate`
        }
        let rest = &code[at + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let body = &group[..group.find('}').unwrap_or(group.len())];
            for item in body.split(',') {
                out.push((at, ident(item.trim())));
            }
        } else {
            out.push((at, ident(rest)));
        }
    }
    out
}

/// (importing module, imported module) → the first place it happens.
fn imports(modules: &BTreeSet<String>) -> BTreeMap<(String, String), String> {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    files.sort();
    let mut edges = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(root().join("src")).unwrap().to_path_buf();
        let path = module_path(&rel);
        let Some(own) = path.first().filter(|m| modules.contains(*m)) else {
            continue; // lib.rs, main.rs
        };
        let text = std::fs::read_to_string(&file).unwrap();
        for (ln, line) in text.lines().enumerate() {
            let code = strip_comment(line);
            let mut found: Vec<&str> = paths_after(code, "crate::")
                .into_iter()
                .map(|(_, m)| m)
                .collect();
            // `super::super::m` from a file whose parent chain ends at the crate root
            let depth = path.len();
            let climb = "super::".repeat(depth);
            found.extend(paths_after(code, &climb).into_iter().map(|(_, m)| m));
            for m in found {
                if m != own && modules.contains(m) {
                    let place = format!("src/{}:{}", rel.display(), ln + 1);
                    edges.entry((own.clone(), m.to_string())).or_insert(place);
                }
            }
        }
    }
    edges
}

#[test]
fn no_module_imports_one_of_a_higher_layer() {
    let modules = top_level_modules();
    let layer = layers(&modules);
    for m in &modules {
        assert!(
            layer.contains_key(m),
            "top-level module `{m}` is in no layer of ARCHITECTURE.md"
        );
    }
    let mut upward = Vec::new();
    for ((from, to), place) in imports(&modules) {
        if layer[&from] < layer[&to] {
            upward.push(format!(
                "{place}: `{from}` (layer {}) imports `{to}` (layer {})",
                layer[&from], layer[&to]
            ));
        }
    }
    assert!(
        upward.is_empty(),
        "imports up the layers:\n{}",
        upward.join("\n")
    );
}

#[test]
fn top_level_modules_import_each_other_without_a_circle() {
    let modules = top_level_modules();
    let edges = imports(&modules);
    let mut next: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (from, to) in edges.keys() {
        next.entry(from).or_default().push(to);
    }
    // depth-first search; a grey node reached again closes a circle
    fn visit<'a>(
        m: &'a str,
        next: &BTreeMap<&'a str, Vec<&'a str>>,
        state: &mut BTreeMap<&'a str, u8>,
        stack: &mut Vec<&'a str>,
    ) -> Option<Vec<&'a str>> {
        state.insert(m, 1);
        stack.push(m);
        for &n in next.get(m).map(Vec::as_slice).unwrap_or(&[]) {
            match state.get(n).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|&s| s == n).unwrap();
                    let mut circle = stack[start..].to_vec();
                    circle.push(n);
                    return Some(circle);
                }
                0 => {
                    if let Some(c) = visit(n, next, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(m, 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in &modules {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0 {
            let circle = visit(m, &next, &mut state, &mut Vec::new());
            if let Some(circle) = circle {
                let places: Vec<String> = circle
                    .windows(2)
                    .map(|w| {
                        format!(
                            "{} → {}: {}",
                            w[0],
                            w[1],
                            edges[&(w[0].to_string(), w[1].to_string())]
                        )
                    })
                    .collect();
                panic!(
                    "import circle {}:\n{}",
                    circle.join(" → "),
                    places.join("\n")
                );
            }
        }
    }
}

/// The parser finds the imports it is meant to find (a check of the test itself).
#[test]
fn the_import_scan_sees_known_imports() {
    let modules = top_level_modules();
    assert!(modules.contains("kernel") && modules.contains("cli") && modules.len() >= 10);
    let edges = imports(&modules);
    for (from, to) in [
        ("moments", "kernel"),
        ("criterion", "moments"),
        ("cli", "solver"),
    ] {
        assert!(
            edges.contains_key(&(from.to_string(), to.to_string())),
            "{from} → {to}"
        );
    }
    assert_eq!(
        paths_after("use crate::{io::Table, kernel};", "crate::")
            .into_iter()
            .map(|(_, m)| m)
            .collect::<Vec<_>>(),
        ["io", "kernel"]
    );
    assert!(paths_after("$crate::x", "crate::").is_empty());
    let layer = layers(&modules);
    assert!(layer["kernel"] < layer["neighbors"] && layer["moments"] < layer["criterion"]);
    assert!(layer["criterion"] < layer["solver"] && layer["solver"] < layer["cli"]);
}
