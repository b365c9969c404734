// Turns the rule tables into Rust under OUT_DIR: the hand-written gait and
// the table compiled from demos/ (committed as rules/demos.lr, so nothing
// is trained here), plus the small tables the tests pin, all in the default
// shape (the chain), decision-tree twins of the two gaits (unbounded, and
// three cells deep), lookup twins of every table (`*_lookup.rs`) and
// automaton twins of every table whose automaton fits (`*_automaton.rs`:
// all but rules/demos.lr, whose diagram is far past the shape's 512
// states) for the tests and the benchmark's shape figures.
use lrc::emit::rust::{RustSettings, Shape};

fn main() {
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/demos.lr")
        .file("../../rules/eastward-obstacles.lr")
        .file("tests/tables/no_rules.lr")
        .file("tests/tables/one_rule.lr")
        .file("tests/tables/overlapping.lr")
        .compile_or_exit();
    let lookup = RustSettings::builder()
        .shape(Shape::Lookup)
        .build()
        .expect("valid settings");
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/demos.lr")
        .file("../../rules/eastward-obstacles.lr")
        .file("tests/tables/no_rules.lr")
        .file("tests/tables/one_rule.lr")
        .file("tests/tables/overlapping.lr")
        .settings(lookup)
        .suffix("_lookup")
        .compile_or_exit();
    let automaton = RustSettings::builder()
        .shape(Shape::Automaton)
        .build()
        .expect("valid settings");
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/eastward-obstacles.lr")
        .file("tests/tables/no_rules.lr")
        .file("tests/tables/one_rule.lr")
        .file("tests/tables/overlapping.lr")
        .settings(automaton)
        .suffix("_automaton")
        .compile_or_exit();
    let sliced = RustSettings::builder()
        .shape(Shape::Sliced)
        .build()
        .expect("valid settings");
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/demos.lr")
        .file("../../rules/eastward-obstacles.lr")
        .file("tests/tables/no_rules.lr")
        .file("tests/tables/one_rule.lr")
        .file("tests/tables/overlapping.lr")
        .settings(sliced)
        .suffix("_sliced")
        .compile_or_exit();
    let tree = RustSettings::builder()
        .shape(Shape::Tree)
        .build()
        .expect("valid settings");
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/demos.lr")
        .settings(tree)
        .suffix("_tree")
        .compile_or_exit();
    let shallow_tree = RustSettings::builder()
        .shape(Shape::Tree)
        .max_depth(3)
        .build()
        .expect("valid settings");
    lrc::build::Rules::new()
        .file("../../rules/eastward.lr")
        .file("../../rules/demos.lr")
        .settings(shallow_tree)
        .suffix("_tree3")
        .compile_or_exit();
}
