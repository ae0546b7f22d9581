//! The crate's layers (ARCHITECTURE.md) depend one way: each file's `crate::` paths may name
//! only the layers below its own, and within each engine the steps run line -> tile -> walk.
#![cfg(not(target_arch = "wasm32"))]

use std::path::{Path, PathBuf};

/// The layers each layer may use, besides itself.
const ALLOWED: [(&str, &[&str]); 5] = [
    ("model", &[]),
    ("eval", &["model"]),
    ("api", &["model", "eval"]),
    ("input", &["model"]),
    ("bindings", &["model", "eval", "api", "input"]),
];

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

/// The layers a file's code names through `crate::<layer>` (comments left out).
fn layers_named(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for (i, _) in line.match_indices("crate::") {
            let rest = &line[i + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            found.push(name);
        }
    }
    found
}

#[test]
fn every_layer_depends_only_on_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut checked = 0;
    for file in &files {
        let relative = file.strip_prefix(&src).unwrap();
        let layer = relative.iter().next().unwrap().to_str().unwrap();
        let Some((_, allowed)) = ALLOWED.iter().find(|(name, _)| *name == layer) else {
            continue;
        };
        // Tests beside the code may reach the shared test helpers and the public API.
        if relative.iter().any(|part| part == "tests") {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        for named in layers_named(&text) {
            let ok = named == layer || allowed.contains(&named.as_str()) || named == "test_support";
            assert!(
                ok,
                "{}: names crate::{named}, but {layer}/ may use only {allowed:?}",
                relative.display()
            );
        }
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} files checked");
}

#[test]
fn each_engine_runs_line_then_tile_then_walk() {
    let eval = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/eval");
    for engine in ["flat", "sphere"] {
        let read = |step: &str| {
            std::fs::read_to_string(eval.join(engine).join(format!("{step}.rs"))).unwrap()
        };
        for (step, later) in [("line", &["tile", "walk"][..]), ("tile", &["walk"][..])] {
            let text = read(step);
            for next in later {
                let needle = format!("super::{next}");
                assert!(
                    !text.contains(&needle),
                    "{engine}/{step}.rs uses {needle}: the steps would form a circle"
                );
            }
        }
    }
}
