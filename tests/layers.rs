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

/// The source folders of the workspace's two library crates: the application (`src/`) and the
/// core (`crates/sphmoments-core/src/`). The application re-exports the core's modules under the
/// same names (and its `solver` re-exports the core's `solver`), so both form one module tree.
fn source_roots() -> [PathBuf; 2] {
    [
        root().join("src"),
        root().join("crates/sphmoments-core/src"),
    ]
}

/// The top-level modules declared in the lib.rs files (`pub mod x;`, `mod x;`).
fn top_level_modules() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for src in source_roots() {
        let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
        out.extend(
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
                }),
        );
    }
    out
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

/// Every source file of both crates with its root-relative path and module path.
fn source_files() -> Vec<(String, Vec<String>, String)> {
    let mut out = Vec::new();
    for src in source_roots() {
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        files.sort();
        let shown = src.strip_prefix(root()).unwrap().to_path_buf();
        for file in files {
            let rel = file.strip_prefix(&src).unwrap().to_path_buf();
            let place = shown.join(&rel).display().to_string();
            out.push((
                place,
                module_path(&rel),
                std::fs::read_to_string(&file).unwrap(),
            ));
        }
    }
    out
}

/// The absolute module paths that `code`, in the module `own`, names through `crate::…` and
/// `super::…` (each path's identifiers up to a brace group's first level).
fn named_paths(code: &str, own: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let split = |base: &[String], tail: &str| {
        let mut v = base.to_vec();
        v.extend(
            tail.split("::")
                .map(str::trim)
                .take_while(|t| !t.is_empty() && t.chars().all(|c| c.is_alphanumeric() || c == '_'))
                .map(str::to_string),
        );
        v
    };
    for (at, _) in code.match_indices("crate::") {
        if code[..at]
            .chars()
            .last()
            .is_some_and(|c| c.is_alphanumeric() || "_:$".contains(c))
        {
            continue; // part of a longer path, e.g. `$crate`
        }
        out.extend(group_tails(&code[at + "crate::".len()..]).map(|t| split(&[], t)));
    }
    // `super::` chains (the longest at each place)
    for (at, _) in code.match_indices("super::") {
        if code[..at].ends_with("super::")
            || code[..at]
                .chars()
                .last()
                .is_some_and(|c| c.is_alphanumeric() || c == '_')
        {
            continue;
        }
        let mut rest = &code[at..];
        let mut up = 0;
        while let Some(r) = rest.strip_prefix("super::") {
            rest = r;
            up += 1;
        }
        if up > own.len() {
            continue;
        }
        let base = &own[..own.len() - up];
        out.extend(group_tails(rest).map(|t| split(base, t)));
    }
    out
}

/// `a::b` gives a::b; `{a, b::c}` gives a and b::c.
fn group_tails(rest: &str) -> impl Iterator<Item = &str> {
    let items: Vec<&str> = match rest.strip_prefix('{') {
        Some(group) => group[..group.find('}').unwrap_or(group.len())]
            .split(',')
            .map(|i| i.split('{').next().unwrap_or("").trim_end_matches("::"))
            .collect(),
        None => vec![
            rest.split(['{', ' ', ';', ',', '(', ')', '<', '>', '&', '[', ']', '!'])
                .next()
                .unwrap_or("")
                .trim_end_matches("::"),
        ],
    };
    items.into_iter()
}

/// (importing module, imported module) → the first place it happens, between the modules of
/// one parent (`parent` = [] for the top level): each file counts as the child of `parent` that
/// it lies in.
fn imports_under(
    parent: &[String],
    children: &BTreeSet<String>,
) -> BTreeMap<(String, String), String> {
    let mut edges = BTreeMap::new();
    for (place, path, text) in source_files() {
        if !path.starts_with(parent) || path.len() <= parent.len() {
            continue; // lib.rs, main.rs, or outside `parent`
        }
        let own = &path[parent.len()];
        if !children.contains(own) {
            continue;
        }
        for (ln, line) in text.lines().enumerate() {
            for named in named_paths(strip_comment(line), &path) {
                if !named.starts_with(parent) || named.len() <= parent.len() {
                    continue;
                }
                let to = &named[parent.len()];
                if to != own && children.contains(to) {
                    edges
                        .entry((own.clone(), to.clone()))
                        .or_insert_with(|| format!("{place}:{}", ln + 1));
                }
            }
        }
    }
    edges
}

/// Top-level imports.
fn imports(modules: &BTreeSet<String>) -> BTreeMap<(String, String), String> {
    imports_under(&[], modules)
}

/// Every module that has submodules, with the names of its direct submodules (from the folders
/// of both crates).
fn parents_with_children() -> BTreeMap<Vec<String>, BTreeSet<String>> {
    let mut out: BTreeMap<Vec<String>, BTreeSet<String>> = BTreeMap::new();
    for (_, path, _) in source_files() {
        for k in 1..path.len() {
            out.entry(path[..k].to_vec())
                .or_default()
                .insert(path[k].clone());
        }
    }
    out
}

/// A circle in the directed graph `edges`, as the modules along it.
fn find_circle(edges: &BTreeMap<(String, String), String>) -> Option<Vec<String>> {
    let mut next: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (from, to) in edges.keys() {
        next.entry(from).or_default().push(to);
    }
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
    let starts: Vec<&str> = next.keys().copied().collect();
    for m in starts {
        if state.get(m).copied().unwrap_or(0) == 0
            && let Some(c) = visit(m, &next, &mut state, &mut Vec::new())
        {
            return Some(c.into_iter().map(str::to_string).collect());
        }
    }
    None
}

/// The message for a circle: each import along it with its place.
fn describe(circle: &[String], edges: &BTreeMap<(String, String), String>) -> String {
    let places: Vec<String> = circle
        .windows(2)
        .map(|w| {
            format!(
                "{} → {}: {}",
                w[0],
                w[1],
                edges[&(w[0].clone(), w[1].clone())]
            )
        })
        .collect();
    format!(
        "import circle {}:\n{}",
        circle.join(" → "),
        places.join("\n")
    )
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
    if let Some(circle) = find_circle(&edges) {
        panic!("{}", describe(&circle, &edges));
    }
}

/// The submodules of every module (`solver::figures` and `solver::summary`, …) import each
/// other without a circle too.
#[test]
fn submodules_import_each_other_without_a_circle() {
    let mut circles = Vec::new();
    for (parent, children) in parents_with_children() {
        if parent.is_empty() {
            continue;
        }
        let edges = imports_under(&parent, &children);
        if let Some(circle) = find_circle(&edges) {
            circles.push(format!(
                "in `{}`: {}",
                parent.join("::"),
                describe(&circle, &edges)
            ));
        }
    }
    assert!(circles.is_empty(), "{}", circles.join("\n"));
}

/// The core crate builds without the application's dependencies: no argument parser, plotting,
/// fonts, terminal or signal handling, and indicatif only behind its `progress` feature.
#[test]
fn the_core_crate_has_none_of_the_application_dependencies() {
    let manifest =
        std::fs::read_to_string(root().join("crates/sphmoments-core/Cargo.toml")).unwrap();
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .expect("[dependencies]")
        .split("\n[")
        .next()
        .unwrap();
    let architecture = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let forbidden = [
        "clap",
        "plotters",
        "dejavu",
        "ctrlc",
        "anyhow",
        "mpi",
        "serde_json",
    ];
    for line in deps
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
    {
        let name = line.split(['=', ' ']).next().unwrap();
        assert!(!forbidden.contains(&name), "the core depends on `{name}`");
        if name == "indicatif" {
            assert!(
                line.contains("optional = true"),
                "indicatif must be optional: {line}"
            );
        }
        assert!(
            architecture.contains(&format!("`{name}`")),
            "ARCHITECTURE.md does not name the core's dependency `{name}`"
        );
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
    let own = ["solver".to_string(), "driver".to_string()];
    assert_eq!(
        named_paths("use crate::{io::Table, kernel};", &own),
        [vec!["io", "Table"], vec!["kernel"]]
    );
    assert_eq!(
        named_paths(
            "use super::{checkpoint, Solver}; super::super::io::x()",
            &own
        ),
        [
            vec!["solver", "checkpoint"],
            vec!["solver", "Solver"],
            vec!["io", "x"]
        ]
    );
    assert!(named_paths("$crate::x", &own).is_empty());
    let solver = parents_with_children()[&vec!["solver".to_string()]].clone();
    assert!(solver.contains("driver") && solver.contains("momentum"));
    let edges = imports_under(&["solver".to_string()], &solver);
    assert!(edges.contains_key(&("driver".to_string(), "checkpoint".to_string())));
    let layer = layers(&modules);
    assert!(layer["kernel"] < layer["neighbors"] && layer["moments"] < layer["criterion"]);
    assert!(layer["criterion"] < layer["solver"] && layer["solver"] < layer["cli"]);
}
