//! The library's modules are the stages of the data flow, and a stage only uses the stages
//! before it: no module imports a later one (so there are no cycles). And no function outside
//! tests is longer than 80 lines. Read from the sources, as a newcomer would see them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The stages in data-flow order (README "Layout").
const ORDER: [&str; 13] = [
    "math", "progress", "model", "statics", "rig", "curve", "record", "pulltest", "engine",
    "sweep", "campaign", "report", "figures",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The library's top-level module a file under src/ belongs to (None for the binary's files).
fn stage_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let top = rel.components().next()?.as_os_str().to_string_lossy();
    let top = top.trim_end_matches(".rs").to_string();
    ORDER.contains(&top.as_str()).then_some(top)
}

/// The code of a file before its `#[cfg(test)]` part, without comments.
fn code(text: &str) -> Vec<String> {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| l.split("//").next().unwrap_or("").to_string())
        .collect()
}

/// The stages a line names: `crate::stage` and the items of `use crate::{a, b::c}`.
fn named_stages(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        let group = rest.strip_prefix('{');
        let names: Vec<&str> = match group {
            Some(g) => g
                .split('}')
                .next()
                .unwrap_or("")
                .split(',')
                .map(|s| s.trim().split("::").next().unwrap_or(""))
                .collect(),
            None => vec![rest
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .next()
                .unwrap_or("")],
        };
        out.extend(names.into_iter().map(str::to_string));
    }
    out
}

#[test]
fn no_stage_uses_a_later_stage() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let rank: BTreeMap<&str, usize> = ORDER.iter().enumerate().map(|(i, s)| (*s, i)).collect();
    let mut wrong = Vec::new();
    let mut checked = 0;
    for f in &files {
        let Some(stage) = stage_of(&src, f) else {
            continue;
        };
        checked += 1;
        for (n, line) in code(&std::fs::read_to_string(f).unwrap())
            .iter()
            .enumerate()
        {
            for used in named_stages(line) {
                if let Some(&r) = rank.get(used.as_str()) {
                    if r > rank[stage.as_str()] {
                        wrong.push(format!("{}:{}: {stage} uses {used}", f.display(), n + 1));
                    }
                }
            }
        }
    }
    assert!(checked > 20, "found only {checked} library files");
    assert!(
        wrong.is_empty(),
        "stages used before their turn:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_check_sees_a_backward_use() {
    assert_eq!(named_stages("use crate::rig::RigRun;"), ["rig"]);
    assert_eq!(
        named_stages("use crate::{model::Hand, statics::StaticModel};"),
        ["model", "statics"]
    );
    assert_eq!(
        code("let a = 1; // crate::figures\n#[cfg(test)]\ncrate::report"),
        ["let a = 1; "]
    );
}

#[test]
fn no_function_outside_tests_is_longer_than_80_lines() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut long = Vec::new();
    for f in &files {
        let lines = code(&std::fs::read_to_string(f).unwrap());
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim_start();
            let is_fn = ["fn ", "pub fn ", "pub(crate) fn ", "pub(super) fn "]
                .iter()
                .any(|p| t.starts_with(p));
            if !is_fn || t.trim_end().ends_with(';') {
                continue;
            }
            // Count to the brace that closes the body (strings blanked out).
            let (mut depth, mut started, mut j) = (0i32, false, i);
            while j < lines.len() {
                let s = blank_strings(&lines[j]);
                depth += s.matches('{').count() as i32 - s.matches('}').count() as i32;
                started |= s.contains('{');
                if started && depth <= 0 {
                    break;
                }
                j += 1;
            }
            if j - i + 1 > 80 {
                long.push(format!("{}:{}: {} lines", f.display(), i + 1, j - i + 1));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over 80 lines:\n{}",
        long.join("\n")
    );
}

/// The line with the contents of its string literals removed.
fn blank_strings(line: &str) -> String {
    let mut out = String::new();
    let mut in_str = false;
    let mut escaped = false;
    for c in line.chars() {
        match (in_str, escaped, c) {
            (true, false, '\\') => escaped = true,
            (true, true, _) => escaped = false,
            (true, false, '"') => in_str = false,
            (false, _, '"') => in_str = true,
            (false, _, c) => out.push(c),
            _ => {}
        }
    }
    out
}
