//! The module graph as docs/architecture.md draws it: its first table lists every library
//! module, and no module's code (tests aside) uses one listed below it. A new arrow that points
//! the wrong way, or a module left out of the table, fails here rather than in review.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Modules used by every stage rather than being one (the page says so in a line of its own).
const BESIDE_THE_STAGES: &[&str] = &["tolerance"];

/// The library's top-level modules, from `pub mod` lines of src/lib.rs.
fn library_modules() -> BTreeSet<String> {
    let lib = fs::read_to_string(Path::new(ROOT).join("src/lib.rs")).unwrap();
    lib.lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';').to_string())
        .collect()
}

/// The module names of the first table of docs/architecture.md, in its order.
fn table_order() -> Vec<String> {
    let page = fs::read_to_string(Path::new(ROOT).join("docs/architecture.md")).unwrap();
    let first_table = page
        .split("\n## ")
        .find(|section| section.starts_with("Stages"))
        .expect("docs/architecture.md has a section `## Stages`");
    first_table
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`').map(|(name, _)| name.to_string()))
        .collect()
}

/// The Rust files of a top-level module, its test files left out.
fn files_of(module: &str) -> Vec<PathBuf> {
    let src = Path::new(ROOT).join("src");
    let mut files = Vec::new();
    let single = src.join(format!("{module}.rs"));
    if single.exists() {
        files.push(single);
    }
    let mut dirs = vec![src.join(module)];
    while let Some(dir) = dirs.pop() {
        let Ok(entries) = fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.map(Result::unwrap) {
            let path = entry.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") && !path.ends_with("tests.rs") {
                files.push(path);
            }
        }
    }
    files
}

/// The top-level modules that a file's code names as `crate::m`: comments and the
/// `#[cfg(test)]` part at the end of a file are not code the module depends on.
fn uses_in(file: &Path, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let text = fs::read_to_string(file).unwrap();
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut used = BTreeSet::new();
    for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for (at, _) in line.match_indices("crate::") {
            let name: String = line[at + "crate::".len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if modules.contains(&name) {
                used.insert(name);
            }
        }
    }
    used
}

#[test]
fn every_library_module_is_in_the_architecture_table_once() {
    let order = table_order();
    let listed: BTreeSet<String> = order.iter().cloned().collect();
    assert_eq!(
        listed.len(),
        order.len(),
        "a module listed twice: {order:?}"
    );
    let mut expected = library_modules();
    for beside in BESIDE_THE_STAGES {
        assert!(expected.remove(*beside), "{beside} is no longer a module");
    }
    assert_eq!(
        listed, expected,
        "docs/architecture.md's table against src/lib.rs"
    );
}

#[test]
fn no_module_uses_one_listed_below_it() {
    let modules = library_modules();
    let order = table_order();
    let mut upward = Vec::new();
    for (place, module) in order.iter().enumerate() {
        for file in files_of(module) {
            for used in uses_in(&file, &modules) {
                let below = order
                    .iter()
                    .position(|m| *m == used)
                    .is_some_and(|p| p > place);
                if below {
                    upward.push(format!("{} uses {used}", file.display()));
                }
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports against docs/architecture.md's order:\n{}",
        upward.join("\n")
    );
}
