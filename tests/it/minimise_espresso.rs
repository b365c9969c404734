//! lrc's minimiser against Espresso on the same on-, off- and don't-care
//! sets: never more rules, label by label.
//!
//! Each `tests/fixtures/minimise/<name>_problems.json` (exported by lrc) has
//! a `<name>_espresso.json` beside it, written by
//! `scripts/espresso_reference.py` with the real Espresso (PyPI `pyeda`);
//! this test needs no Python.

use std::path::Path;

use lrc::minimise::{cover_problem, problems_from_json, MinimiseConfig, Problem};

fn load_problems(path: &Path) -> Vec<Problem> {
    problems_from_json(&std::fs::read_to_string(path).unwrap()).expect("a problems file")
}

/// Checks every problem of one fixture pair; returns lines for the log.
fn check_fixture(name: &str) -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/minimise");
    let problems = load_problems(&dir.join(format!("{name}_problems.json")));
    let espresso: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(format!("{name}_espresso.json"))).unwrap(),
    )
    .unwrap();
    assert!(!problems.is_empty());
    let mut lines = Vec::new();
    let mut worse = Vec::new();
    for p in &problems {
        let cover = cover_problem(p, &MinimiseConfig::default());
        for k in &p.on {
            assert!(
                cover.cubes.iter().any(|c| c.contains(k.bits())),
                "{}: on window uncovered",
                p.label
            );
        }
        for k in &p.off {
            assert!(
                !cover.cubes.iter().any(|c| c.contains(k.bits())),
                "{}: off window covered",
                p.label
            );
        }
        let reference = espresso["labels"][p.label.name()]["cubes"]
            .as_u64()
            .unwrap_or_else(|| panic!("no Espresso count for {}", p.label))
            as usize;
        lines.push(format!(
            "{name} {}: on {} off {}: lrc {} rules ({} cells), Espresso {}",
            p.label,
            p.on.len(),
            p.off.len(),
            cover.cubes.len(),
            cover.cubes.iter().map(|c| c.cells()).sum::<u32>(),
            reference
        ));
        eprintln!("{}", lines.last().unwrap());
        if cover.cubes.len() > reference {
            worse.push(lines.last().unwrap().clone());
        }
    }
    assert!(
        worse.is_empty(),
        "more rules than Espresso:\n{}",
        worse.join("\n")
    );
    lines
}

#[test]
fn no_more_rules_than_espresso() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/minimise");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix("_problems.json").map(str::to_string)
        })
        .collect();
    names.sort();
    assert!(!names.is_empty(), "no fixtures in {}", dir.display());
    for name in names {
        check_fixture(&name);
    }
}
