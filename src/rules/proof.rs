//! Whether a rule's move can disconnect the robot, over every window its
//! pattern matches: the symbolic half of `lrc check`.
//!
//! A key design decision is that the question splits at the 3×3 ring. Local
//! legality (target, substrate, pivot, the cell swung through) reads only
//! the mover's eight neighbours, and the proof of connectivity
//! ([`crate::runtime::proves_connected`]) only gets harder when a cell
//! outside the ring holds no module (such a cell is never an edge neighbour;
//! it can only add paths). So the ring's assignments the pattern admits are
//! enumerated (at most 3^8), each completed with as few modules outside the
//! ring as the pattern allows, and the pattern proves its move safe exactly
//! when none of them gives a legal move the window cannot prove safe. No
//! window of the pattern's 3^16 outer completions is skipped by this: each
//! is at least as well connected as the one tried.

use crate::runtime::{
    proves_connected, Cell, CompiledRule, Label, Motion, WindowKey, CENTRE, SIDE,
};

/// Whether `label` is locally legal for the centre of `key`: MODEL.md's
/// rules but connectivity, as the runtime plans them (`Motion::plan`, held
/// equal to `lattice::check_local` by a proptest).
fn legal(key: WindowKey, label: Label) -> bool {
    Motion::plan(label, key).is_ok()
}

/// The cells a pattern's (mask, value) admits at cell k.
fn admitted(rule: &CompiledRule, k: usize) -> Vec<Cell> {
    let m = (rule.mask >> (2 * k)) & 3;
    let v = (rule.value >> (2 * k)) & 3;
    [Cell::Empty, Cell::Module, Cell::Obstacle]
        .into_iter()
        .filter(|c| {
            let bits = match c {
                Cell::Empty => 0,
                Cell::Module => 1,
                Cell::Obstacle => 2,
            };
            bits & m == v
        })
        .collect()
}

/// A window `rule` matches in which its move is locally legal and the
/// window cannot prove the robot stays connected, or `None` when every
/// window it matches proves its move safe (or the rule is STAY, or matches
/// no window). Of several, the first in the enumeration order for which
/// `fires` holds (the rule decides there, no earlier rule matching first),
/// else the first.
pub fn counterexample(rule: &CompiledRule, fires: impl Fn(WindowKey) -> bool) -> Option<WindowKey> {
    find_unproved(rule, true, fires)
}

/// A window `rule` matches that cannot prove the robot stays connected,
/// its move legal there or not, or `None` when every window it matches
/// proves it (or the rule is STAY): then the runtime's guard never changes
/// the rule's answer, not even where the move is blocked, and emitted code
/// may leave the guard out and still decide as the interpreter does.
pub fn unproved_window(rule: &CompiledRule) -> Option<WindowKey> {
    find_unproved(rule, false, |_| true)
}

fn find_unproved(
    rule: &CompiledRule,
    legal_only: bool,
    fires: impl Fn(WindowKey) -> bool,
) -> Option<WindowKey> {
    if rule.action == Label::Stay {
        return None;
    }
    let ring: Vec<usize> = (-1..=1)
        .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
        .filter(|&d| d != (0, 0))
        .filter_map(|(dx, dy)| WindowKey::offset_index(dx, dy))
        .collect();
    let mut base = WindowKey::LONE;
    for k in 0..SIDE * SIDE {
        if k == CENTRE || ring.contains(&k) {
            continue;
        }
        let cells = admitted(rule, k);
        // Fewest modules outside the ring: the hardest window to prove.
        let pick = cells
            .iter()
            .copied()
            .find(|&c| c != Cell::Module)
            .or(cells.first().copied())?;
        base = base.with_cell(k, pick);
    }
    if !admitted(rule, CENTRE).contains(&Cell::Module) {
        return None;
    }
    let choices: Vec<Vec<Cell>> = ring.iter().map(|&k| admitted(rule, k)).collect();
    if choices.iter().any(Vec::is_empty) {
        return None;
    }
    let mut first = None;
    let mut index = vec![0usize; ring.len()];
    loop {
        let mut key = base;
        for (i, &k) in ring.iter().enumerate() {
            key = key.with_cell(k, choices[i][index[i]]);
        }
        if (!legal_only || legal(key, rule.action)) && !proves_connected(key) {
            if fires(key) {
                return Some(key);
            }
            first.get_or_insert(key);
        }
        // Next assignment (odometer).
        let mut i = 0;
        loop {
            if i == ring.len() {
                return first;
            }
            index[i] += 1;
            if index[i] < choices[i].len() {
                break;
            }
            index[i] = 0;
            i += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::Pattern;

    fn rule(rows: [&str; 5], action: Label) -> CompiledRule {
        let p = Pattern::from_picture(rows).expect("a picture");
        let (mask, value) = p.mask_value();
        CompiledRule {
            mask,
            value,
            action,
        }
    }

    #[test]
    fn a_pattern_that_joins_the_neighbours_proves_its_move() {
        // Slide E along the row below; W and S are joined through SW, and
        // N and E must be empty (x: not a module, `.`: empty).
        let tread = rule(["?????", "??x??", "?o@.?", "?oo??", "?????"], Label::E);
        assert_eq!(counterexample(&tread, |_| true), None);
    }

    #[test]
    fn a_pattern_that_leaves_a_neighbour_open_has_a_counterexample() {
        // The same slide with N unconstrained: a module at N joined to
        // nothing else in view.
        let open = rule(["?????", "?????", "?o@.?", "?oo??", "?????"], Label::E);
        let key = counterexample(&open, |_| true).expect("a counterexample");
        assert!(!proves_connected(key));
        assert_eq!(key.at(0, 1), Some(Cell::Module));
        assert!(legal(key, Label::E));
        // STAY never disconnects.
        let stay = rule(["?????", "?????", "?o@.?", "?oo??", "?????"], Label::Stay);
        assert_eq!(counterexample(&stay, |_| true), None);
    }

    #[test]
    fn brute_force_agrees_on_small_patterns() {
        // Every window of a pattern with few free cells, tried one by one.
        let p = rule(["..?..", ".?o?.", "??@??", ".?o..", "....."], Label::E);
        let free: Vec<usize> = (0..25)
            .filter(|&k| k != CENTRE && (p.mask >> (2 * k)) & 3 != 3)
            .collect();
        let mut any = false;
        let n = free.len() as u32;
        for code in 0..3u32.pow(n) {
            let mut key = WindowKey::LONE;
            let mut c = code;
            for &k in &free {
                let cell = [Cell::Empty, Cell::Module, Cell::Obstacle][(c % 3) as usize];
                c /= 3;
                key = key.with_cell(k, cell);
            }
            if !p.matches(key) {
                continue; // not a window of the pattern
            }
            if legal(key, p.action) && !proves_connected(key) {
                any = true;
            }
        }
        assert_eq!(counterexample(&p, |_| true).is_some(), any);
    }
}
