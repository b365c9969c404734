//! Rule execution: a rule is a (mask, value) pair over the 50-bit key.
//!
//! A pattern with don't-care cells compiles to the bits it constrains (mask)
//! and what they must be (value); a window matches when `key & mask ==
//! value`. "Not a module" constrains the robot bit alone, "empty" both bits.
//! A [`RuleSet`] combines its rules by *first match wins, no match means
//! STAY*, the rule of every `.lr` file lrc writes, and guards the answer:
//! a move the window cannot prove safe is STAY ([`crate::guard`]), unless
//! the set was made [`RuleSet::unguarded`].

use crate::guard::guard;
use crate::{Controller, Label, WindowKey};

/// One rule, compiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CompiledRule {
    /// The constrained bits.
    pub mask: u64,
    /// The required value of the constrained bits (`value & !mask == 0`).
    pub value: u64,
    /// What a matching module does.
    pub action: Label,
}

impl CompiledRule {
    /// Whether a module seeing `key` matches this rule.
    #[inline]
    pub const fn matches(&self, key: WindowKey) -> bool {
        key.bits() & self.mask == self.value
    }
}

/// An ordered list of compiled rules: first match wins, no match is STAY,
/// and (unless made [`RuleSet::unguarded`]) a move the window cannot prove
/// keeps the robot connected is STAY.
///
/// Borrowing the slice lets generated code keep its table in a `static`.
#[derive(Clone, Copy, Debug)]
pub struct RuleSet<'a> {
    rules: &'a [CompiledRule],
    guarded: bool,
}

impl<'a> RuleSet<'a> {
    /// Wraps an ordered list of rules, guarded.
    pub const fn new(rules: &'a [CompiledRule]) -> RuleSet<'a> {
        RuleSet {
            rules,
            guarded: true,
        }
    }

    /// Wraps an ordered list of rules without the guard: the table's own
    /// answer, even a move that may disconnect the robot (a table whose
    /// header says `meta unguarded`).
    pub const fn unguarded(rules: &'a [CompiledRule]) -> RuleSet<'a> {
        RuleSet {
            rules,
            guarded: false,
        }
    }

    /// Whether moves pass the guard.
    pub const fn is_guarded(&self) -> bool {
        self.guarded
    }

    /// The first matching rule's action (STAY when none matches), before
    /// the guard.
    #[inline]
    pub fn first_match_action(&self, key: WindowKey) -> Label {
        match self.first_match(key) {
            Some(i) => self.rules[i].action,
            None => Label::Stay,
        }
    }

    /// The rules, in order.
    pub const fn rules(&self) -> &'a [CompiledRule] {
        self.rules
    }

    /// The index of the first rule that matches `key`.
    #[inline]
    pub fn first_match(&self, key: WindowKey) -> Option<usize> {
        self.rules.iter().position(|r| r.matches(key))
    }
}

impl Controller for RuleSet<'_> {
    #[inline]
    fn decide(&self, key: WindowKey) -> Label {
        let label = self.first_match_action(key);
        if self.guarded {
            guard(key, label)
        } else {
            label
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Cell;

    #[test]
    fn first_match_wins_and_no_match_is_stay() {
        let east_empty = WindowKey::offset_index(1, 0).unwrap();
        let north = WindowKey::offset_index(0, 1).unwrap();
        let rules = [
            // East cell empty (both bits clear) → E.
            CompiledRule {
                mask: 3 << (2 * east_empty),
                value: 0,
                action: Label::E,
            },
            // North cell a module → N (only reached when east is not empty).
            CompiledRule {
                mask: 1 << (2 * north),
                value: 1 << (2 * north),
                action: Label::N,
            },
        ];
        let set = RuleSet::new(&rules);
        assert_eq!(set.decide(WindowKey::LONE), Label::E);
        let blocked = WindowKey::LONE.with_cell(east_empty, Cell::Obstacle);
        assert_eq!(set.decide(blocked), Label::Stay);
        assert_eq!(set.decide(blocked.with_cell(north, Cell::Module)), Label::N);
        assert_eq!(set.first_match(blocked), None);
    }

    #[test]
    fn the_guard_stays_where_the_window_cannot_prove_the_move_safe() {
        // Every window → NE. A module with W and E neighbours joined only
        // through itself may not go; a lone tip may.
        let rules = [CompiledRule {
            mask: 0,
            value: 0,
            action: Label::NE,
        }];
        let west = WindowKey::offset_index(-1, 0).unwrap();
        let east = WindowKey::offset_index(1, 0).unwrap();
        let bridge = WindowKey::LONE
            .with_cell(west, Cell::Module)
            .with_cell(east, Cell::Module);
        let tip = WindowKey::LONE.with_cell(east, Cell::Module);
        assert_eq!(RuleSet::new(&rules).decide(bridge), Label::Stay);
        assert_eq!(RuleSet::new(&rules).decide(tip), Label::NE);
        assert_eq!(RuleSet::unguarded(&rules).decide(bridge), Label::NE);
        assert_eq!(RuleSet::new(&rules).first_match_action(bridge), Label::NE);
    }
}
