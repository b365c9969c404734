//! The JSON form of a training set, for people and for tools that want the
//! provenance LIBSVM cannot carry.
//!
//! Schema (version 1): the top-level keys in this order, each file, demo and
//! sample object on one line with its keys sorted (serde_json's map), so the
//! text is byte-stable and diffs line by line:
//! ```text
//! { "lrc_samples": 1,
//!   "files":   [ { "path": "demos/x.demo", "sha256": "…hex…" } ],
//!   "demos":   [ { "name": "east-2x2", "file": 0, "moves": 6 } ],
//!   "counts":  { "STAY": 14, "N": 1, … every label … },
//!   "samples": [ { "label": "NE", "class": 2, "key": 123, "window": [".....", …5 rows north first],
//!                  "demo": 0, "move": 0, "at": [x, y] } ] }
//! ```
//! `class` is the label's number, `key` the 50-bit window key as an integer
//! (exact in a double), `demo` an index into `demos`, `move` the 0-based
//! move that gave the sample and `at` where the module stood.

use serde_json::{json, Map, Value};

use crate::lattice::Label;

use super::TrainingSet;

/// The set as JSON (ends with a newline).
pub fn write_json(set: &TrainingSet) -> String {
    let counts = set.counts();
    let mut count_map = Map::new();
    for l in Label::ALL {
        count_map.insert(l.name().to_string(), json!(counts[l.index() as usize]));
    }
    let samples: Vec<Value> = set
        .samples
        .iter()
        .map(|s| {
            let window: Vec<String> = s.key.to_string().lines().map(String::from).collect();
            json!({
                "label": s.label.name(),
                "class": s.label.index(),
                "key": s.key.bits(),
                "window": window,
                "demo": s.origin.demo,
                "move": s.origin.move_index,
                "at": [s.origin.at.x, s.origin.at.y],
            })
        })
        .collect();
    let files: Vec<Value> = set
        .files
        .iter()
        .map(|f| json!({"path": f.path, "sha256": f.sha256}))
        .collect();
    let demos: Vec<Value> = set
        .demos
        .iter()
        .map(|d| json!({"name": d.name, "file": d.file, "moves": d.moves}))
        .collect();
    // One item per line: diffable, and still one JSON document.
    let list = |items: &[Value]| -> String {
        if items.is_empty() {
            return "[]".to_string();
        }
        let lines: Vec<String> = items.iter().map(|v| format!("    {v}")).collect();
        format!("[\n{}\n  ]", lines.join(",\n"))
    };
    format!(
        "{{\n  \"lrc_samples\": 1,\n  \"files\": {},\n  \"demos\": {},\n  \"counts\": {},\n  \"samples\": {}\n}}\n",
        list(&files),
        list(&demos),
        Value::Object(count_map),
        list(&samples)
    )
}
