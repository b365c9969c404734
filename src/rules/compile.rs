//! Execution of a table: patterns lowered to (mask, value) pairs over the
//! 50-bit window key, combined by the header's rule.
//!
//! A key design decision is to lower into the runtime's own
//! [`CompiledRule`], so a table loaded from a `.lr` file, a `RuleSet` in
//! generated Rust and this controller decide by the very same
//! mask-and-compare; only the ownership differs (this one owns its rules).

use crate::runtime::{CompiledRule, Controller, Label, RuleSet, WindowKey, SIDE};

use super::{Combine, Pattern, Table};

impl Pattern {
    /// The (mask, value) pair of this pattern over the window key: cell
    /// k = 5c + r owns bits 2k (robot) and 2k + 1 (obstacle).
    pub fn mask_value(&self) -> (u64, u64) {
        let (mut mask, mut value) = (0u64, 0u64);
        for c in 0..SIDE {
            for r in 0..SIDE {
                if let Some(p) = self.get(c, r) {
                    let k = WindowKey::cell_index(c, r);
                    let (m, v) = p.bits();
                    mask |= m << (2 * k);
                    value |= v << (2 * k);
                }
            }
        }
        (mask, value)
    }

    /// Whether a module seeing `key` matches this pattern.
    pub fn matches(&self, key: WindowKey) -> bool {
        let (mask, value) = self.mask_value();
        key.bits() & mask == value
    }

    /// Whether some window matches both patterns: no cell asks for
    /// incompatible things.
    pub fn overlaps(&self, other: &Pattern) -> bool {
        let (ma, va) = self.mask_value();
        let (mb, vb) = other.mask_value();
        // Bits both constrain must agree; and no cell may be forced to be
        // both robot and obstacle by the union of the constraints.
        if (va ^ vb) & ma & mb != 0 {
            return false;
        }
        let ones = va | vb;
        let robot_bits = 0x5_5555_5555_5555u64 & ((1 << 50) - 1);
        ones & (ones >> 1) & robot_bits == 0
    }
}

impl Table {
    /// Each rule's pattern as a (mask, value) pair with its action, in order.
    pub fn compile(&self) -> Vec<CompiledRule> {
        self.rules()
            .iter()
            .map(|rule| {
                let (mask, value) = rule.pattern.mask_value();
                CompiledRule {
                    mask,
                    value,
                    action: rule.action,
                }
            })
            .collect()
    }

    /// Per rule, whether its pattern alone proves its move safe: every
    /// window it matches proves the robot stays connected
    /// ([`super::unproved_window`] finds none; where the move is blocked
    /// too, or the guard would turn a blocked move into STAY and emitted
    /// code without it would decide otherwise), so the guard never changes
    /// its answer. STAY rules are trivially so.
    pub fn self_guarded(&self) -> Vec<bool> {
        self.compile()
            .iter()
            .map(|r| super::unproved_window(r).is_none())
            .collect()
    }

    /// The controller that executes this table by its combining rule,
    /// guarded unless the header says `meta unguarded`.
    pub fn controller(&self) -> TableController {
        TableController {
            combine: self.header().combine,
            rules: self.compile(),
            guarded: self.header().guarded(),
        }
    }
}

/// A compiled table: decides like its `.lr` file says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableController {
    combine: Combine,
    rules: Vec<CompiledRule>,
    guarded: bool,
}

impl TableController {
    /// The compiled rules, in order.
    pub fn rules(&self) -> &[CompiledRule] {
        &self.rules
    }

    /// Whether moves pass the runtime's guard (the header does not say
    /// `meta unguarded`).
    pub fn is_guarded(&self) -> bool {
        self.guarded
    }

    /// The index of the rule that decides for `key` (the first that
    /// matches), `None` when the module stays for want of a match. The
    /// guard may still make its move STAY ([`TableController::decide`]).
    pub fn deciding_rule(&self, key: WindowKey) -> Option<usize> {
        match self.combine {
            Combine::FirstMatch => RuleSet::new(&self.rules).first_match(key),
        }
    }

    /// The deciding rule's action before the guard: what the patterns say.
    pub fn decide_unguarded(&self, key: WindowKey) -> Label {
        self.rule_set().first_match_action(key)
    }

    /// The rules as the runtime's `RuleSet`, guarded as the header says.
    fn rule_set(&self) -> RuleSet<'_> {
        match (self.combine, self.guarded) {
            (Combine::FirstMatch, true) => RuleSet::new(&self.rules),
            (Combine::FirstMatch, false) => RuleSet::unguarded(&self.rules),
        }
    }
}

impl Controller for TableController {
    fn decide(&self, key: WindowKey) -> Label {
        self.rule_set().decide(key)
    }
}
