//! Worlds as the page sends them: `{"floor": true, "modules": [[x, y], …],
//! "obstacles": [[x, y], …], "goal": 5}`, bounded so that no request can
//! ask for a huge world.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::{field, optional, Answer, Refusal, Studio};
use crate::lattice::{Pos, World};

/// The most cells (modules and obstacles together) a page's world may list.
pub const MAX_CELLS: usize = 4000;

/// The farthest a page's cell may lie from the origin, in each coordinate.
pub const MAX_COORD: i32 = 10_000;

/// A world as JSON.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WorldJson {
    pub floor: bool,
    pub modules: Vec<[i32; 2]>,
    #[serde(default)]
    pub obstacles: Vec<[i32; 2]>,
    /// The goal distance, when the world sets one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<u32>,
}

impl WorldJson {
    pub fn from_world(world: &World, goal: Option<u32>) -> WorldJson {
        let xy = |p: &Pos| [p.x, p.y];
        WorldJson {
            floor: world.has_floor(),
            modules: world.modules().iter().map(xy).collect(),
            obstacles: world.obstacles().iter().map(xy).collect(),
            goal,
        }
    }

    /// The world, refused when it is too large, lists a cell twice or puts
    /// a module on an obstacle or under the floor. Connectivity is the
    /// checker's and the simulator's to report.
    pub(crate) fn to_world(&self) -> Result<World, Refusal> {
        if self.modules.len() + self.obstacles.len() > MAX_CELLS {
            return Err(Refusal::bad(format!(
                "the world lists more than {MAX_CELLS} cells"
            )));
        }
        let all = self.modules.iter().chain(&self.obstacles);
        if let Some(c) = all.clone().find(|c| c.iter().any(|v| v.abs() > MAX_COORD)) {
            return Err(Refusal::bad(format!(
                "({}, {}) is farther than {MAX_COORD} cells from the origin",
                c[0], c[1]
            )));
        }
        let pos = |c: &[i32; 2]| Pos::new(c[0], c[1]);
        let mut seen = std::collections::BTreeSet::new();
        if let Some(c) = all.clone().find(|c| !seen.insert(**c)) {
            return Err(Refusal::bad(format!("({}, {}) is listed twice", c[0], c[1])));
        }
        if self.modules.is_empty() {
            return Err(Refusal::bad("the world has no modules"));
        }
        World::new(
            self.floor,
            self.modules.iter().map(pos),
            self.obstacles.iter().map(pos),
        )
        .map_err(|e| Refusal::bad(e.to_string()))
    }
}

/// The world as a world file: `goal N` when it sets one, then its picture.
pub fn world_file_text(world: &World, goal: Option<u32>) -> String {
    let mut out = String::new();
    if let Some(g) = goal {
        out.push_str(&format!("goal {g}\n"));
    }
    out.push_str(&crate::demo::draw(world, &Default::default()));
    out
}

/// `/api/save-world {path, world, overwrite}`: the world as a `.world`
/// file, read back by the world parser before it is written.
pub fn save(studio: &Studio, body: &Value) -> Answer {
    let w: WorldJson = field(body, "world")?;
    let world = w.to_world()?;
    let text = world_file_text(&world, w.goal);
    let checked = crate::demo::load_world(&crate::diag::Source::new("page.world", text.clone()))?;
    if checked.world != world {
        return Err(Refusal::bad(
            "the world cannot be drawn as a world file (its cells west of x = 0 or under y = 0 without a floor are not kept)",
        ));
    }
    let _: Option<bool> = optional(body, "overwrite")?;
    super::save_text(studio, body, "world", &text).map(|v| json!({ "saved": v["saved"] }))
}
