//! Drawing worlds as text, in the picture notation shared by lrc's
//! languages: `o` a module (a capital letter a named one), `#` an obstacle,
//! `.` empty, a line of `=` the floor.
//!
//! Diagnostics draw "the world around" a rejected move with [`render_around`];
//! the demonstration language's pictures use the same symbols, so what the
//! checker prints can be pasted back into a demonstration.

use super::{Cell, Pos, World};

/// Draws the part of `world` within `margin` cells of `centre` (north row
/// first), marking the given cells with their characters. When the floor is
/// in view it is drawn as one line of `=` under y = 0.
pub fn render_around(world: &World, centre: Pos, margin: i32, marks: &[(Pos, char)]) -> String {
    let lo = centre.offset(-margin, -margin);
    let hi = centre.offset(margin, margin);
    render_box(world, lo, hi, marks)
}

/// Draws the box `lo..=hi` of `world`; see [`render_around`].
pub fn render_box(world: &World, lo: Pos, hi: Pos, marks: &[(Pos, char)]) -> String {
    let floor_in_view = world.has_floor() && lo.y < 0;
    let bottom = if world.has_floor() { lo.y.max(0) } else { lo.y };
    let mut out = String::new();
    for y in (bottom..=hi.y).rev() {
        for x in lo.x..=hi.x {
            let p = Pos::new(x, y);
            let ch = match marks.iter().find(|(q, _)| *q == p) {
                Some(&(_, c)) => c,
                None => match world.cell(p) {
                    Cell::Empty => '.',
                    Cell::Module => 'o',
                    Cell::Obstacle => '#',
                },
            };
            out.push(ch);
        }
        out.push('\n');
    }
    if floor_in_view {
        out.extend(std::iter::repeat_n('=', (hi.x - lo.x + 1) as usize));
        out.push('\n');
    }
    out
}

/// Parses a small drawn world for unit tests: rows north first, the lowest
/// non-floor row is y = 0, the first column x = 0; a trailing `=` line is the
/// floor.
#[cfg(test)]
pub(crate) fn test_world(picture: &str) -> World {
    let (rows, floor) = test_rows(picture);
    let mut modules = Vec::new();
    let mut obstacles = Vec::new();
    let drawn: Vec<_> = cells(&rows).collect();
    for (p, ch) in drawn {
        match ch {
            'o' | 'A'..='Z' => modules.push(p),
            '#' => obstacles.push(p),
            '.' => {}
            other => panic!("unknown picture symbol {other:?}"),
        }
    }
    World::new(floor, modules, obstacles).expect("test picture is a world")
}

/// The position of the module drawn as `name` in a test picture.
#[cfg(test)]
pub(crate) fn test_named(picture: &str, name: char) -> Pos {
    let (rows, _) = test_rows(picture);
    let found = cells(&rows).find(|&(_, c)| c == name);
    found
        .map(|(p, _)| p)
        .unwrap_or_else(|| panic!("no {name} in picture"))
}

#[cfg(test)]
fn test_rows(picture: &str) -> (Vec<String>, bool) {
    let mut rows: Vec<String> = picture
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect();
    let floor = rows.last().is_some_and(|l| l.chars().all(|c| c == '='));
    if floor {
        rows.pop();
    }
    (rows, floor)
}

#[cfg(test)]
fn cells(rows: &[String]) -> impl Iterator<Item = (Pos, char)> + '_ {
    let n = rows.len() as i32;
    rows.iter().enumerate().flat_map(move |(i, row)| {
        row.chars()
            .enumerate()
            .map(move |(x, c)| (Pos::new(x as i32, n - 1 - i as i32), c))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_draws_what_the_test_picture_reads() {
        let pic = "
            .o.
            oo#
            ===";
        let w = test_world(pic);
        assert_eq!(
            render_box(&w, Pos::new(0, -2), Pos::new(2, 1), &[]),
            ".o.\noo#\n===\n"
        );
        assert_eq!(
            render_around(&w, Pos::new(1, 1), 1, &[(Pos::new(1, 1), 'A')]),
            "...\n.A.\noo#\n"
        );
        assert_eq!(render_around(&w, Pos::new(1, 0), 1, &[]), ".o.\noo#\n===\n");
    }
}
