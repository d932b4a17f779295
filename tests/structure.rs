//! The shape of the code, held as tests: one concern per file (no library file over 700
//! lines before its unit tests), no module circles, a thin binary (at most 1,300 lines besides its clap declarations,
//! clap definitions included, no untyped JSON), `unsafe` only in `anfis-native`.
//!
//! Module dependencies are read from the source text: a file depends on the module a
//! `crate::a::…` or `super::…` path names. Two graphs must be acyclic in every crate:
//! the crate root's modules (`fis`, `io`, `train`, …), and, inside each module, its
//! sibling files (`sweep::manifest`, `sweep::run`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::support::{files_under, root};

const CRATES: [&str; 10] = [
    "anfis/src",
    "codegen/src",
    "flight/src",
    "firmware/src",
    "tune/src",
    "plot/src",
    "study/src",
    "native/src",
    "cli/src",
    "python/src",
];

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect()
}

/// The text before the file's unit tests, without line comments.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let body = text.split("#[cfg(test)]").next().unwrap_or("");
    body.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module path of a file relative to its crate's `src` (`fis/eval.rs` → [fis, eval]).
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .with_extension("")
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

fn ident_path(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    for seg in s.split("::") {
        let seg: String = seg
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if seg.is_empty() {
            break;
        }
        out.push(seg);
    }
    out
}

/// Every module path a file names through `crate::` or `super::`.
fn references(module: &[String], text: &str) -> Vec<Vec<String>> {
    let mut refs = Vec::new();
    for (i, _) in text.match_indices("crate::") {
        let before = text[..i].chars().last();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &text[i + 7..];
        if let Some(list) = rest.strip_prefix('{') {
            let end = list.find('}').unwrap_or(list.len());
            for item in list[..end].split(',') {
                refs.push(ident_path(item.trim()));
            }
        } else {
            refs.push(ident_path(rest));
        }
    }
    for (i, _) in text.match_indices("super::") {
        let before = text[..i].chars().last();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let mut rest = &text[i..];
        let mut up = 0;
        while let Some(r) = rest.strip_prefix("super::") {
            up += 1;
            rest = r;
        }
        let base = &module[..module.len().saturating_sub(up)];
        let tail = if let Some(list) = rest.strip_prefix('{') {
            let end = list.find('}').unwrap_or(list.len());
            list[..end]
                .split(',')
                .map(|item| ident_path(item.trim()))
                .collect()
        } else {
            vec![ident_path(rest)]
        };
        for t in tail {
            let mut p = base.to_vec();
            p.extend(t);
            refs.push(p);
        }
    }
    refs.into_iter().filter(|r| !r.is_empty()).collect()
}

/// The cycles (strongly connected components of more than one node) of `g`.
fn cycles(g: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    // Reachability by depth-first search from every node: small graphs.
    let reach = |from: &String| -> BTreeSet<String> {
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
    let nodes: BTreeSet<String> = g
        .iter()
        .flat_map(|(k, v)| std::iter::once(k.clone()).chain(v.iter().cloned()))
        .collect();
    let all: BTreeMap<String, BTreeSet<String>> =
        nodes.iter().map(|n| (n.clone(), reach(n))).collect();
    let mut out: Vec<Vec<String>> = Vec::new();
    for n in &nodes {
        let comp: Vec<String> = nodes
            .iter()
            .filter(|m| *m == n || (all[n].contains(*m) && all[*m].contains(n)))
            .cloned()
            .collect();
        if comp.len() > 1 && !out.contains(&comp) {
            out.push(comp);
        }
    }
    out
}

#[test]
fn no_module_circles_in_any_crate() {
    let mut found = Vec::new();
    for krate in CRATES {
        let src = root().join(krate);
        // (parent module path) → sibling → siblings it names.
        let mut graphs: BTreeMap<Vec<String>, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
        for f in rust_files(&src) {
            let module = module_of(f.strip_prefix(&src).unwrap());
            if module.is_empty() {
                continue;
            }
            for r in references(&module, &code(&f)) {
                // The deepest common parent: the two siblings under it depend.
                let k = module.iter().zip(&r).take_while(|(a, b)| a == b).count();
                if k < module.len() && k < r.len() {
                    graphs
                        .entry(module[..k].to_vec())
                        .or_default()
                        .entry(module[k].clone())
                        .or_default()
                        .insert(r[k].clone());
                }
            }
        }
        for (parent, g) in &graphs {
            for c in cycles(g) {
                found.push(format!("{krate} {}: {}", parent.join("::"), c.join(" ⇄ ")));
            }
        }
    }
    assert!(found.is_empty(), "module circles:\n{}", found.join("\n"));
}

#[test]
fn no_library_file_mixes_concerns_by_size() {
    let mut long = Vec::new();
    for krate in CRATES {
        for f in rust_files(&root().join(krate)) {
            let text = std::fs::read_to_string(&f).unwrap();
            let lines = text
                .split("#[cfg(test)]")
                .next()
                .unwrap_or("")
                .lines()
                .count();
            if lines > 700 {
                long.push(format!("{} ({lines} lines)", f.display()));
            }
        }
    }
    assert!(
        long.is_empty(),
        "files over 700 lines before their tests: {long:?}"
    );
}

#[test]
fn the_binary_is_thin() {
    // The clap structs (args.rs) are declarations — a flag and its help text each — and
    // grow with every command; what must stay small is the code that does something.
    let files = rust_files(&root().join("cli/src"));
    let mut code = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let lines = text.lines().count();
        if !f.ends_with("args.rs") {
            code += lines;
        }
        assert!(
            !f.starts_with(root().join("cli/src/cmd")) || lines <= 200,
            "{}: {lines} lines (a command is at most 200: its logic belongs in a library)",
            f.display()
        );
        assert!(
            !text.contains("json!("),
            "{}: untyped JSON output (every --json prints a typed struct)",
            f.display()
        );
    }
    assert!(
        code <= 1300,
        "the binary has {code} lines besides its flag declarations (at most 1,300)"
    );
}

#[test]
fn unsafe_code_lives_only_in_native() {
    for krate in CRATES.iter().filter(|k| **k != "native/src") {
        for f in rust_files(&root().join(krate)) {
            let text = code(&f);
            assert!(
                !text.contains("unsafe {") && !text.contains("unsafe fn"),
                "{} has unsafe code",
                f.display()
            );
        }
    }
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("a".into());
    g.entry("b".into()).or_default().insert("c".into());
    assert_eq!(cycles(&g), vec![vec!["a".to_string(), "b".to_string()]]);
    let refs = references(
        &["sweep".into(), "run".into()],
        "use super::manifest::Manifest; use crate::{io::json, fis};",
    );
    assert!(refs.contains(&vec![
        "sweep".to_string(),
        "manifest".into(),
        "Manifest".into()
    ]));
    assert!(refs.contains(&vec!["fis".to_string()]));
}

/// What `cargo ARGS` prints in the workspace (offline: the build has fetched everything).
fn cargo(args: &[&str]) -> Vec<u8> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args(args)
        .arg("--offline")
        .current_dir(root())
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// `cargo metadata` of the workspace's own packages.
fn metadata() -> serde_json::Value {
    serde_json::from_slice(&cargo(&["metadata", "--format-version", "1", "--no-deps"])).unwrap()
}

/// Each workspace crate's normal (non-dev, non-build) dependencies inside the workspace.
fn workspace_deps(m: &serde_json::Value) -> BTreeMap<String, BTreeSet<String>> {
    let pkgs = m["packages"].as_array().unwrap();
    let members: BTreeSet<String> = m["workspace_members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|id| id.as_str().unwrap().to_string())
        .collect();
    let ours: Vec<&serde_json::Value> = pkgs
        .iter()
        .filter(|p| members.contains(p["id"].as_str().unwrap()))
        .collect();
    let names: BTreeSet<String> = ours
        .iter()
        .map(|p| p["name"].as_str().unwrap().into())
        .collect();
    ours.iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|d| d["kind"].is_null() && names.contains(d["name"].as_str().unwrap()))
                .map(|d| d["name"].as_str().unwrap().to_string())
                .collect();
            (p["name"].as_str().unwrap().to_string(), deps)
        })
        .collect()
}

/// Every package `name` depends on through normal dependencies, for this host
/// (`cargo tree`, which resolves only the host's platform-specific dependencies).
fn normal_closure(name: &str) -> BTreeSet<String> {
    let out = cargo(&["tree", "-p", name, "-e", "normal", "--prefix", "none"]);
    String::from_utf8_lossy(&out)
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

/// ARCHITECTURE.md's crate table: crate → the workspace crates it may depend on.
fn crate_table() -> BTreeMap<String, BTreeSet<String>> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let start = text
        .find("| crate | path |")
        .expect("ARCHITECTURE.md has the crate table");
    text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let ticked = |c: &str| -> Vec<String> {
                c.split('`')
                    .skip(1)
                    .step_by(2)
                    .map(str::to_string)
                    .collect()
            };
            let name = ticked(cells[1]).remove(0);
            (name, ticked(cells[4]).into_iter().collect())
        })
        .collect()
}

#[test]
fn the_crate_table_is_the_dependency_graph() {
    let m = metadata();
    let table = crate_table();
    let actual = workspace_deps(&m);
    assert_eq!(
        table.keys().collect::<Vec<_>>(),
        actual.keys().collect::<Vec<_>>(),
        "ARCHITECTURE.md's crate table lists every workspace crate"
    );
    for (name, deps) in &actual {
        assert_eq!(
            &table[name], deps,
            "{name}: ARCHITECTURE.md's allowed dependencies vs Cargo.toml"
        );
    }
}

#[test]
fn the_core_and_the_python_module_carry_no_flight_plots_or_report() {
    let core = normal_closure("anfis");
    for absent in [
        "anfis-flight",
        "anfis-firmware",
        "anfis-plot",
        "anfis-study",
        "anfis-tune",
        "anfis-native",
        "anfis-codegen",
        "plotters",
        "pulldown-cmark",
        "dejavu",
        "clap",
        "libloading",
    ] {
        assert!(!core.contains(absent), "the core depends on {absent}");
    }
    let python = normal_closure("anfis-python");
    for absent in [
        "anfis-study",
        "anfis-plot",
        "plotters",
        "pulldown-cmark",
        "dejavu",
        "png",
    ] {
        assert!(
            !python.contains(absent),
            "the Python module depends on {absent}"
        );
    }
    assert!(
        python.contains("anfis-firmware") && python.contains("anfis-tune"),
        "the closure is read at all"
    );
    // Tuning, which Python users run (and distribute), carries no study, report or CLI.
    let tune = normal_closure("anfis-tune");
    for absent in [
        "anfis-study",
        "anfis-plot",
        "anfis-native",
        "plotters",
        "pulldown-cmark",
        "clap",
        "libloading",
    ] {
        assert!(!tune.contains(absent), "anfis-tune depends on {absent}");
    }
}

#[test]
fn the_core_holds_no_flight_module() {
    for gone in [
        "quad",
        "control",
        "design",
        "sweep",
        "flightlog",
        "metrics.rs",
        "identify.rs",
    ] {
        assert!(
            !root().join("anfis/src").join(gone).exists(),
            "anfis/src/{gone}: the flight side lives in flight/"
        );
    }
}

/// The library crates: every one but the binary, the Python binding and the native host
/// (whose strings are other programs' arguments).
fn libraries() -> impl Iterator<Item = &'static str> {
    CRATES
        .into_iter()
        .filter(|k| !["cli/src", "python/src", "native/src"].contains(k))
}

#[test]
fn libraries_speak_in_fields_not_flags() {
    // The arguments handed to other programs (Chromium, cargo, the ARM compiler) are
    // their flags, not ours.
    let external = ["study/src/report/browser.rs"];
    let mut found = Vec::new();
    for krate in libraries() {
        for f in rust_files(&root().join(krate)) {
            if external.iter().any(|e| f.ends_with(e)) {
                continue;
            }
            for (k, line) in code(&f).lines().enumerate() {
                let in_string = line.split('"').skip(1).step_by(2);
                if in_string.into_iter().any(|s| {
                    s.match_indices("--").any(|(i, _)| {
                        s[i + 2..].starts_with(|c: char| c.is_ascii_lowercase())
                            && !s[..i].ends_with(|c: char| c.is_ascii_alphanumeric())
                    })
                }) {
                    found.push(format!("{}:{}: {}", f.display(), k + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "library strings naming a --flag:\n{}",
        found.join("\n")
    );
}

#[test]
fn shared_file_names_are_spelled_once() {
    for name in ["\"manifest.json\"", "\"pd-tuned.json\""] {
        let mut at = Vec::new();
        // Every crate but the binary, whose tests and messages may name the files.
        for krate in CRATES.into_iter().filter(|k| *k != "cli/src") {
            for f in rust_files(&root().join(krate)) {
                if code(&f).contains(name) {
                    at.push(f.display().to_string());
                }
            }
        }
        assert_eq!(at.len(), 1, "{name} spelled in {at:?}");
    }
}
