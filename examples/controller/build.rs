// Turns the rule tables into Rust under OUT_DIR: the hand-written gait and
// the table compiled from demos/ (committed as rules/demos.lr, so nothing
// is trained here), plus the small tables the tests pin, all in the default
// shape (the chain), decision-tree twins of the two gaits (unbounded, and
// three cells deep), lookup twins of every table (`*_lookup.rs`) and
// automaton twins of every table whose automaton fits (`*_automaton.rs`:
// all but rules/demos.lr, whose diagram is far past the shape's 512
// states) and sliced twins of every table (`*_sliced.rs`, with
// `decide_many`) for the tests and the benchmark's shape figures.
use lrc::emit::rust::{RustSettings, Shape};

/// Every table the tests and the benchmark link.
const ALL: [&str; 6] = [
    "../../rules/eastward.lr",
    "../../rules/demos.lr",
    "../../rules/eastward-obstacles.lr",
    "tests/tables/no_rules.lr",
    "tests/tables/one_rule.lr",
    "tests/tables/overlapping.lr",
];

/// `files` generated in `settings`' shape, each `NAME{suffix}.rs`.
fn twins(files: &[&str], settings: RustSettings, suffix: &str) {
    files
        .iter()
        .fold(lrc::build::Rules::new(), |rules, file| rules.file(file))
        .settings(settings)
        .suffix(suffix)
        .compile_or_exit();
}

fn shape(shape: Shape) -> RustSettings {
    RustSettings::builder()
        .shape(shape)
        .build()
        .expect("valid settings")
}

fn main() {
    twins(&ALL, RustSettings::default(), "");
    twins(&ALL, shape(Shape::Lookup), "_lookup");
    twins(&ALL, shape(Shape::Sliced), "_sliced");
    // All but rules/demos.lr, whose diagram is far past the shape's states.
    let fits: Vec<&str> = ALL
        .iter()
        .copied()
        .filter(|f| !f.ends_with("/demos.lr"))
        .collect();
    twins(&fits, shape(Shape::Automaton), "_automaton");
    let gaits = ["../../rules/eastward.lr", "../../rules/demos.lr"];
    twins(&gaits, shape(Shape::Tree), "_tree");
    let shallow_tree = RustSettings::builder()
        .shape(Shape::Tree)
        .max_depth(3)
        .build()
        .expect("valid settings");
    twins(&gaits, shallow_tree, "_tree3");
}
