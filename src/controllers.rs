//! Controllers from the command line: a controller file (a trained model,
//! a rule table) or one of a few built-in reference controllers, loaded
//! into one `Box<dyn Controller>` that `sim`, `eval` and later passes use.
//!
//! A key design decision is that the kind of controller is chosen by the
//! file's extension alone (`.json` a model, `.lr` a rule table), checked
//! before the file is read, so a wrong file is refused with a clear message
//! rather than half-parsed. The built-ins (`builtin:NAME`) are hand-written
//! rule sets that need no file: baselines and test fixtures for the
//! simulator, not learned gaits.

use std::path::Path;

use crate::diag::{Diagnostic, Error, Result};
use crate::runtime::{CompiledRule, Controller, Label, RuleSet, WindowKey};

/// A controller as the binary holds it.
pub type BoxedController = Box<dyn Controller + Send + Sync>;

/// The prefix that names a built-in controller instead of a file.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The built-in controllers: name and one-line description.
pub const BUILTINS: [(&str, &str); 4] = [
    ("stay", "every module always stays"),
    ("east", "every module always decides E"),
    (
        "roll",
        "the westmost bottom module rolls over its east neighbour (a two-module wheel)",
    ),
    (
        "caterpillar",
        "the top-west module climbs, crosses the top and walks down the east face",
    ),
];

/// Loads the controller named by `arg`: `builtin:NAME`, or a file whose
/// extension says what it holds.
pub fn load(arg: &str) -> Result<BoxedController> {
    load_with_warning(arg).map(|l| l.controller)
}

/// [`load`], with the warning a command that runs the controller prints
/// (`lrc eval`, `sim`, `verify`): a table that opts out of the guard.
pub fn load_with_warning(arg: &str) -> Result<Loaded> {
    if let Some(name) = arg.strip_prefix(BUILTIN_PREFIX) {
        return builtin(name)
            .map(|controller| Loaded {
                controller,
                warning: None,
            })
            .ok_or_else(|| {
            let names: Vec<_> = BUILTINS.iter().map(|(n, _)| *n).collect();
            Error::usage(format!(
                "unknown built-in controller `{name}`: expected one of {}",
                names.join(", ")
            ))
        });
    }
    let path = Path::new(arg);
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match ext {
        "json" | "lr" => {}
        _ => {
            return Err(Diagnostic::file(
                arg,
                "unknown controller file: expected a trained model (.json), a rule table (.lr) or builtin:NAME",
            )
            .into())
        }
    }
    let source = crate::io::read_source(path)?;
    if ext == "json" {
        let model = crate::learn::load_model(&source)?;
        return Ok(Loaded {
            controller: Box::new(crate::memo::Memoized::new(model)),
            warning: None,
        });
    }
    let table = crate::rules::parse(&source)?;
    let warning = (!table.header().guarded()).then(|| {
        format!(
            "warning: {arg} is unguarded (meta unguarded): its moves are executed even where the window cannot prove the robot stays connected"
        )
    });
    Ok(Loaded {
        controller: Box::new(table.controller()),
        warning,
    })
}

/// A loaded controller and what a person should be told about it.
pub struct Loaded {
    pub controller: BoxedController,
    /// A warning to print before using it: a rule table that opts out of
    /// the guard.
    pub warning: Option<String>,
}

/// A built-in controller by name.
pub fn builtin(name: &str) -> Option<BoxedController> {
    match name {
        "stay" => Some(Box::new(Rules(Vec::new()))),
        "east" => Some(Box::new(Rules(vec![CompiledRule {
            mask: 0,
            value: 0,
            action: Label::E,
        }]))),
        "roll" => Some(Box::new(Rules(roll_rules()))),
        "caterpillar" => Some(Box::new(Rules(caterpillar_rules()))),
        _ => None,
    }
}

/// An owned rule list, decided with [`RuleSet`] (first match wins, no match
/// is STAY), unguarded: the builtins are baselines that show what a rule
/// set does on its own, disconnections included.
struct Rules(Vec<CompiledRule>);

impl Controller for Rules {
    fn decide(&self, key: WindowKey) -> Label {
        RuleSet::unguarded(&self.0).decide(key)
    }
}

/// What a rule asks of one cell.
#[derive(Clone, Copy)]
enum Want {
    Module,
    Empty,
    /// Empty or obstacle.
    NotModule,
}

/// Compiles a rule from conditions on offsets `(dx, dy)` (y north).
fn rule(conds: &[(i32, i32, Want)], action: Label) -> CompiledRule {
    let (mut mask, mut value) = (0u64, 0u64);
    for &(dx, dy, want) in conds {
        let k = WindowKey::offset_index(dx, dy).expect("conditions lie in the window");
        let robot = 1u64 << (2 * k);
        let both = 3u64 << (2 * k);
        match want {
            Want::Module => {
                mask |= both;
                value |= robot;
            }
            Want::Empty => mask |= both,
            Want::NotModule => mask |= robot,
        }
    }
    CompiledRule {
        mask,
        value,
        action,
    }
}

/// The two-module wheel: NE over an east neighbour from the ground, SE
/// down its far side.
pub fn roll_rules() -> Vec<CompiledRule> {
    use Want::*;
    vec![
        rule(
            &[
                (1, 0, Module),
                (0, 1, Empty),
                (1, 1, Empty),
                (0, -1, NotModule),
            ],
            Label::NE,
        ),
        rule(&[(0, -1, Module), (1, 0, Empty), (1, -1, Empty)], Label::SE),
    ]
}

/// An eastward gait for rectangles: the top-west module climbs NE, slides
/// E along the top, swings SE over the east edge and slides S down the east
/// face until it stands on something.
pub fn caterpillar_rules() -> Vec<CompiledRule> {
    use Want::*;
    // Each rule also asks that every other edge neighbour of the mover be
    // joined to the rest through its 8-neighbourhood (the simulator's local
    // connectivity argument), so no move of this gait can cut the robot.
    vec![
        // Down the east face, along the column to the west; a module above
        // must lean on the column too.
        rule(
            &[
                (-1, 0, Module),
                (-1, -1, Module),
                (0, -1, Empty),
                (0, 1, NotModule),
                (1, 0, NotModule),
            ],
            Label::S,
        ),
        rule(
            &[
                (-1, 0, Module),
                (-1, -1, Module),
                (0, -1, Empty),
                (-1, 1, Module),
                (1, 0, NotModule),
            ],
            Label::S,
        ),
        // Over the east edge, from the top only.
        rule(
            &[
                (0, -1, Module),
                (-1, -1, Module),
                (1, 0, Empty),
                (1, -1, Empty),
                (0, 1, Empty),
            ],
            Label::SE,
        ),
        // Along the top.
        rule(
            &[
                (0, -1, Module),
                (-1, -1, Module),
                (1, -1, Module),
                (1, 0, Empty),
                (0, 1, Empty),
            ],
            Label::E,
        ),
        // The top-west corner climbs onto its east neighbour.
        rule(
            &[
                (-1, 0, NotModule),
                (0, 1, Empty),
                (1, 0, Module),
                (1, 1, Empty),
                (1, -1, Module),
            ],
            Label::NE,
        ),
    ]
}

/// Checks that every teacher a demonstration file names in its `taught by`
/// header loads (`builtin:NAME` or a controller file): a located error at
/// the teacher's name for each that does not, so provenance never names a
/// teacher nobody can run again.
pub fn check_teachers(set: &crate::demo::DemoSet) -> Result<()> {
    let mut diagnostics = Vec::new();
    let mut loaded = std::collections::BTreeSet::new();
    for file in &set.files {
        let crate::demo::Author::Taught(t) = &file.author else {
            continue;
        };
        if loaded.contains(&t.teacher) {
            continue;
        }
        match load(&t.teacher) {
            Ok(_) => {
                loaded.insert(t.teacher.clone());
            }
            Err(e) => {
                let why = e.to_string();
                let why = why.lines().next().unwrap_or_default().to_string();
                diagnostics.push(Diagnostic {
                    location: Some(t.at.clone()),
                    path: file.path.clone(),
                    message: format!(
                        "the teacher `{}` named by `taught by` does not load: {why}",
                        t.teacher
                    ),
                    source_line: None,
                    notes: Vec::new(),
                });
            }
        }
    }
    if diagnostics.is_empty() {
        Ok(())
    } else {
        Err(Error::Input(diagnostics))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_told_apart_by_extension_before_reading() {
        let err = load("gait.txt").err().unwrap().to_string();
        assert!(err.contains("unknown controller file"), "{err}");
        let err = load("missing.lr").err().unwrap().to_string();
        assert!(err.contains("missing.lr: no such file"), "{err}");
        let err = load("builtin:nope").err().unwrap().to_string();
        assert!(
            err.contains("expected one of stay, east, roll, caterpillar"),
            "{err}"
        );
        for (name, _) in BUILTINS {
            assert!(load(&format!("builtin:{name}")).is_ok());
        }
    }

    #[test]
    fn rules_read_the_window_as_drawn() {
        let roll = builtin("roll").unwrap();
        // A lone pair on the floor: the west one rolls NE.
        let w = crate::lattice::World::rectangle(1, 2);
        assert_eq!(
            roll.decide(w.window(crate::lattice::Pos::new(0, 0))),
            Label::NE
        );
        assert_eq!(
            roll.decide(w.window(crate::lattice::Pos::new(1, 0))),
            Label::Stay
        );
    }
}
