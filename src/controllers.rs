//! Controllers from the command line: a controller file (a trained model,
//! a rule table) or one of a few built-in reference controllers, loaded
//! into one `Box<dyn Controller>` that `sim`, `eval` and later passes use.
//!
//! A key design decision is that the kind of controller is chosen by the
//! file's extension alone (`.json` a model, `.lr` a rule table), checked
//! before the file is read, so a wrong file is refused with a clear message
//! rather than half-parsed. The built-ins (`builtin:NAME`) are hand-written
//! rule sets that need no file: baselines and test fixtures for the
//! simulator, not learned gaits; `builtin:planner` ([`crate::plan`]) is the
//! one built-in that is no window controller but a `sim::Decider`, loaded
//! by [`load_decider`] for the commands that run episodes.

use std::path::Path;

use crate::diag::{Diagnostic, Error, Result};
use crate::runtime::{CompiledRule, Controller, Label, RuleSet, WindowKey};
use crate::sim::Decider;

/// A controller as the binary holds it.
pub type BoxedController = Box<dyn Controller + Send + Sync>;

/// The prefix that names a built-in controller instead of a file.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The repair teacher of `lrc teach` (`teach::repair_lessons`): it plans
/// over the table being taught and its examination, so it runs only there,
/// never as a controller, but a `taught by` header may name it.
pub const REPAIR_TEACHER: &str = "builtin:repair";

/// The built-in controllers: name and one-line description.
pub const BUILTINS: [(&str, &str); 5] = [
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
    (
        "planner",
        "an exact search from each start to its goal; every turn a move that brings the goal nearer, or STAY (eval, sim, demos record, teach --teacher; options: builtin:planner,states=N,height=H,west=W,prefer=FILE)",
    ),
];

/// The name of the planner among the built-ins.
pub const PLANNER: &str = "planner";

/// Loads the controller named by `arg`: `builtin:NAME`, or a file whose
/// extension says what it holds.
pub fn load(arg: &str) -> Result<BoxedController> {
    load_with_warning(arg).map(|l| l.controller)
}

/// [`load`], with the warning a command that runs the controller prints
/// (`lrc eval`, `sim`, `verify`): a table that opts out of the guard.
pub fn load_with_warning(arg: &str) -> Result<Loaded> {
    if let Some(name) = arg.strip_prefix(BUILTIN_PREFIX) {
        if is_planner(name) {
            return Err(Error::usage(format!(
                "{arg} sees the whole world, not only a window, so it is no rule table's controller: it runs in lrc eval, sim, demos record and teach --teacher, not here"
            )));
        }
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

fn is_planner(name: &str) -> bool {
    name == PLANNER || name.starts_with("planner,")
}

/// What decides episodes, as the binary holds it: a window controller or
/// the planner.
pub enum AnyDecider {
    Window(BoxedController),
    Planner(crate::plan::Planner),
}

impl AnyDecider {
    pub fn decider(&self) -> &dyn Decider {
        match self {
            AnyDecider::Window(c) => c,
            AnyDecider::Planner(p) => p,
        }
    }

    /// The window controller, when it is one (the planner is not).
    pub fn window(&self) -> Option<&dyn Controller> {
        match self {
            AnyDecider::Window(c) => Some(c),
            AnyDecider::Planner(_) => None,
        }
    }
}

/// A loaded decider and what a person should be told about it.
pub struct LoadedDecider {
    pub decider: AnyDecider,
    pub warning: Option<String>,
}

/// Loads what decides the turns of episodes (`lrc eval`, `sim`, `demos
/// record`, `teach --teacher`): `builtin:planner` with its options
/// (`builtin:planner,states=N,height=H,west=W,prefer=FILE`, each
/// [`crate::plan::PlanSettings`]'s setting, `prefer` a controller whose
/// answers win the planner's ties), or any controller [`load_with_warning`]
/// loads.
pub fn load_decider(arg: &str) -> Result<LoadedDecider> {
    let Some(name) = arg.strip_prefix(BUILTIN_PREFIX).filter(|n| is_planner(n)) else {
        let loaded = load_with_warning(arg)?;
        return Ok(LoadedDecider {
            decider: AnyDecider::Window(loaded.controller),
            warning: loaded.warning,
        });
    };
    let mut settings = crate::plan::PlanSettings::builder();
    let mut preferred = None;
    for option in name.split(',').skip(1) {
        let bad = || {
            Error::usage(format!(
                "{arg}: `{option}` is not a planner option: expected states=N, height=H, west=W or prefer=FILE"
            ))
        };
        let (key, value) = option.split_once('=').ok_or_else(bad)?;
        let number = || -> Result<u64> {
            value.parse::<u64>().map_err(|_| {
                Error::usage(format!("{arg}: `{option}`: {key} is a whole number"))
            })
        };
        match key {
            "states" => settings = settings.max_states(number()? as usize),
            "height" => settings = settings.height(number()?.min(u32::MAX as u64) as u32),
            "west" => settings = settings.west(number()?.min(u32::MAX as u64) as u32),
            "prefer" => preferred = Some(load(value)?),
            _ => return Err(bad()),
        }
    }
    Ok(LoadedDecider {
        decider: AnyDecider::Planner(crate::plan::Planner::new(settings.build()?, preferred)),
        warning: None,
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
        if loaded.contains(&t.teacher) || t.teacher == REPAIR_TEACHER {
            continue;
        }
        match load_decider(&t.teacher) {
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
            err.contains("expected one of stay, east, roll, caterpillar, planner"),
            "{err}"
        );
        for (name, _) in BUILTINS {
            assert!(load_decider(&format!("builtin:{name}")).is_ok());
            assert_eq!(load(&format!("builtin:{name}")).is_ok(), name != PLANNER);
        }
        let err = load("builtin:planner").err().unwrap().to_string();
        assert!(err.contains("sees the whole world"), "{err}");
        for bad in ["builtin:planner,states", "builtin:planner,depth=3", "builtin:planner,states=x", "builtin:planner,states=0"] {
            assert_eq!(load_decider(bad).err().unwrap().exit_code(), 2, "{bad}");
        }
        assert!(load_decider("builtin:planner,states=10,height=2,west=0,prefer=builtin:east").is_ok());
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
