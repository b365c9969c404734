//! What a drawn picture means: a world and the letters that name modules.
//!
//! The lowest row above the floor line is y = 0 and every row's first
//! character is x = 0. A row containing `=` is the floor line; it must be
//! solid (`=` or `#`), and rows drawn below it are under the floor, where
//! only obstacles may be.

use std::collections::BTreeMap;

use crate::diag::{Diagnostic, Source};
use crate::lattice::{Pos, World};
use crate::syntax::demo::Picture;

/// A picture read as a world.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Drawn {
    pub world: World,
    /// Each drawn letter and where it is.
    pub names: BTreeMap<char, Pos>,
    /// Each drawn letter's byte offset, for diagnostics.
    pub name_offsets: BTreeMap<char, usize>,
}

/// Reads a picture; a misdrawn one is a diagnostic at the offending cell.
pub fn read(source: &Source, picture: &Picture) -> Result<Drawn, Box<Diagnostic>> {
    let floor_rows: Vec<usize> = (0..picture.rows.len())
        .filter(|&i| picture.rows[i].text.contains('='))
        .collect();
    if let Some(&second) = floor_rows.get(1) {
        return Err(boxed(
            source,
            picture.rows[second].offset,
            "a picture has at most one floor line",
        ));
    }
    let floor_at = floor_rows.first().copied();
    // y of row i: the floor line is y = -1.
    let top_y = match floor_at {
        Some(f) => f as i32 - 1,
        None => picture.rows.len() as i32 - 1,
    };
    let mut modules = Vec::new();
    let mut obstacles = Vec::new();
    let mut names = BTreeMap::new();
    let mut name_offsets: BTreeMap<char, usize> = BTreeMap::new();
    for (i, row) in picture.rows.iter().enumerate() {
        let y = top_y - i as i32;
        for (x, (byte, ch)) in row.text.char_indices().enumerate() {
            let offset = row.offset + byte;
            let p = Pos::new(x as i32, y);
            let is_module = ch == 'o' || ch.is_ascii_uppercase();
            if Some(i) == floor_at {
                match ch {
                    '=' | '#' => {}
                    '.' => {
                        return Err(boxed(
                            source,
                            offset,
                            "a hole in the floor: the floor line is drawn with `=` only",
                        ))
                    }
                    _ => {
                        return Err(boxed(
                            source,
                            offset,
                            format!("module `{ch}` stands on an obstacle: the floor line is solid"),
                        ))
                    }
                }
                continue;
            }
            if is_module && floor_at.is_some_and(|f| i > f) {
                return Err(boxed(
                    source,
                    offset,
                    format!("module `{ch}` is under the floor (at y = {y})"),
                ));
            }
            match ch {
                '.' => {}
                '#' => obstacles.push(p),
                _ if is_module => {
                    modules.push(p);
                    if ch != 'o' {
                        if let Some(&first) = name_offsets.get(&ch) {
                            let (line, col) = source.line_col(first);
                            let d = Diagnostic::at(
                                source,
                                offset,
                                format!("duplicate name `{ch}`: a letter names one module"),
                            );
                            let note =
                                format!("`{ch}` is first drawn at line {line}, column {col}");
                            return Err(Box::new(d.with_note(note)));
                        }
                        names.insert(ch, p);
                        name_offsets.insert(ch, offset);
                    }
                }
                _ => unreachable!("the grammar admits picture symbols only"),
            }
        }
    }
    // Obstacles drawn under the floor add nothing: drop them so that equal
    // worlds compare equal however they were drawn.
    let floor = floor_at.is_some();
    obstacles.retain(|p| !(floor && p.y < 0));
    let world = World::new(floor, modules, obstacles)
        .expect("modules and obstacles are drawn in distinct cells above the floor");
    Ok(Drawn {
        world,
        names,
        name_offsets,
    })
}

/// A diagnostic at `offset`, boxed so that `Err` values stay small.
fn boxed(source: &Source, offset: usize, message: impl Into<String>) -> Box<Diagnostic> {
    Box::new(Diagnostic::at(source, offset, message))
}

/// The world drawn over its whole extent (x from 0 or less, the floor
/// included), named modules by their letters: how the checker shows a
/// world in a note, in the notation a demonstration can paste back.
pub fn draw(world: &World, names: &BTreeMap<char, Pos>) -> String {
    let (lo, hi) = world.bounds().unwrap_or((Pos::new(0, 0), Pos::new(0, 0)));
    let lo = Pos::new(
        lo.x.min(0),
        if world.has_floor() { -1 } else { lo.y.min(0) },
    );
    let marks: Vec<(Pos, char)> = names.iter().map(|(&c, &p)| (p, c)).collect();
    crate::lattice::render_box(world, lo, hi, &marks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::demo::Word;

    fn pic(rows: &[&str]) -> (Source, Picture) {
        let text = rows.join("\n");
        let mut offset = 0;
        let mut words = Vec::new();
        for r in rows {
            words.push(Word {
                text: r.to_string(),
                offset,
            });
            offset += r.len() + 1;
        }
        (
            Source::new("p.demo", text),
            Picture {
                offset: 0,
                rows: words,
            },
        )
    }

    #[test]
    fn rows_count_up_from_the_floor_and_columns_from_the_left() {
        let (s, p) = pic(&["A.#", "oB", "==="]);
        let d = read(&s, &p).unwrap();
        assert!(d.world.has_floor());
        assert_eq!(d.names[&'A'], Pos::new(0, 1));
        assert_eq!(d.names[&'B'], Pos::new(1, 0));
        assert_eq!(d.world.modules().len(), 3);
        assert_eq!(
            d.world.obstacles().iter().copied().collect::<Vec<_>>(),
            [Pos::new(2, 1)]
        );
        assert_eq!(draw(&d.world, &d.names), "A.#\noB.\n===\n");
        // Without a floor the last row is y = 0.
        let (s, p) = pic(&["o", "A"]);
        let d = read(&s, &p).unwrap();
        assert!(!d.world.has_floor());
        assert_eq!(d.names[&'A'], Pos::new(0, 0));
    }

    #[test]
    fn misdrawn_pictures_are_located() {
        let cases: [(&[&str], &str); 5] = [
            (
                &["oo", "==", "o."],
                "p.demo:3:1: error: module `o` is under the floor",
            ),
            (
                &["oo", "=A"],
                "p.demo:2:2: error: module `A` stands on an obstacle",
            ),
            (&["oo", "=."], "p.demo:2:2: error: a hole in the floor"),
            (&["AA"], "p.demo:1:2: error: duplicate name `A`"),
            (
                &["o", "==", "=="],
                "p.demo:3:1: error: a picture has at most one floor line",
            ),
        ];
        for (rows, want) in cases {
            let (s, p) = pic(rows);
            let got = read(&s, &p).unwrap_err().to_string();
            assert!(got.starts_with(want), "{rows:?}: {got}");
        }
    }
}
