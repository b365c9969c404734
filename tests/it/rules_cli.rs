//! The rule language from the command line: `lrc fmt` on the hand-written
//! rules and on the bad-input corpus (`tests/bad_rules/*.lr`, each pinned
//! by a snapshot of its exit code and stderr).

use std::path::Path;

use crate::common::lrc;

#[test]
fn bad_rule_files_are_located_diagnostics_with_exit_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_rules");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lr"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "the corpus has {} files", files.len());
    for path in files {
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let shown = format!("tests/bad_rules/{name}.lr");
        let (code, stdout, stderr) = lrc(&["fmt", &shown]);
        assert_eq!(code, 2, "{shown}: {stderr}");
        assert_eq!(stdout, "", "{shown} printed something");
        assert!(stderr.starts_with(&format!("{shown}:")), "{stderr}");
        insta::assert_snapshot!(
            format!("bad_rules__{name}"),
            format!("exit {code}\n{stderr}")
        );
    }
}

#[test]
fn fmt_check_passes_on_canonical_files() {
    for file in [
        "rules/eastward.lr",
        "tests/rules/eastward_one_rule_changed.lr",
    ] {
        let (code, stdout, stderr) = lrc(&["fmt", "--check", file]);
        assert_eq!(
            (code, stdout.as_str(), stderr.as_str()),
            (0, "", ""),
            "{file}"
        );
        let (code, stdout, _) = lrc(&["fmt", file]);
        assert_eq!(code, 0);
        assert_eq!(
            stdout,
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap()
        );
    }
}

#[test]
fn fmt_canonicalises_and_check_says_when_it_would() {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.lr");
    std::fs::write(
        &messy,
        "// a file\nlrc-rules 1\n  combine first match wins, no match: STAY\nwindow 5x5\nname \"messy\"\nmeta model  \"none\"   \nrule east->E\n    ?????\n    ?????\n    ??@.?\n    ??oo?\n    ?????\n\n\n",
    )
    .unwrap();
    let m = messy.to_str().unwrap();
    let (code, _, stderr) = lrc(&["fmt", "--check", m]);
    assert_eq!(code, 1);
    assert!(stderr.contains("not in canonical form"), "{stderr}");
    let (code, stdout, _) = lrc(&["fmt", m]);
    assert_eq!(code, 0);
    insta::assert_snapshot!("fmt_messy", stdout);
    let (code, _, _) = lrc(&["fmt", "--write", m]);
    assert_eq!(code, 0);
    assert_eq!(std::fs::read_to_string(&messy).unwrap(), stdout);
    assert_eq!(lrc(&["fmt", "--check", m]).0, 0);
}

#[test]
fn fmt_of_a_missing_file_is_exit_2() {
    let (code, _, stderr) = lrc(&["fmt", "tests/bad_rules/no_such_file.lr"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no such file"), "{stderr}");
}
