//! Unit tests and laws of rule tables: round trip, stable printing,
//! compilation to (mask, value), matching, overlap.

use proptest::prelude::*;

use super::*;
use crate::runtime::{Cell, Controller, WindowKey};

fn eastward() -> Table {
    let text = include_str!("../../rules/eastward.lr");
    parse(&Source::new("rules/eastward.lr", text)).expect("eastward.lr parses")
}

#[test]
fn eastward_parses_and_prints_to_itself() {
    let text = include_str!("../../rules/eastward.lr");
    let table = eastward();
    assert_eq!(print(&table), text, "eastward.lr is canonical");
    insta::assert_debug_snapshot!("eastward_parsed", table);
    insta::assert_snapshot!("eastward_printed", print(&table));
}

/// A `.lr` file reads the same with `\r\n` or CR-only line ends (as the
/// demonstration language and the diagnostics count lines), and its errors
/// are on the lines the reader sees.
#[test]
fn crlf_and_cr_line_ends_read_as_lines() {
    let text = include_str!("../../rules/eastward.lr");
    for end in ["\r\n", "\r"] {
        let other = text.replace('\n', end);
        assert_eq!(
            parse(&Source::new("e.lr", other.as_str())).unwrap(),
            eastward()
        );
        let bad = other.replacen("-> ", "-> UP ", 1);
        let err = parse(&Source::new("e.lr", bad.as_str()))
            .unwrap_err()
            .to_string();
        let line = text[..text.find("-> ").unwrap()].matches('\n').count() + 1;
        assert!(err.starts_with(&format!("e.lr:{line}:")), "{end:?}: {err}");
    }
}

#[test]
fn each_symbol_compiles_to_its_bits() {
    // North neighbour: offset (0, 1) is cell 11, bits 22 (robot), 23 (obstacle).
    let expect = [
        ('o', 0b01, 0b01),
        ('.', 0b11, 0b00),
        ('#', 0b10, 0b10),
        ('x', 0b01, 0b00),
        ('+', 0b10, 0b00),
        ('?', 0b00, 0b00),
    ];
    for (symbol, mask, value) in expect {
        let row1 = format!("? ? {symbol} ? ?");
        let p = Pattern::from_picture(["? ? ? ? ?", &row1, "? ? @ ? ?", "? ? ? ? ?", "? ? ? ? ?"])
            .unwrap();
        assert_eq!(p.mask_value(), (mask << 22, value << 22), "symbol {symbol}");
        for cell in [Cell::Empty, Cell::Module, Cell::Obstacle] {
            let key = WindowKey::LONE.with_cell(11, cell);
            let p_sym = CellPattern::from_symbol(symbol).unwrap();
            assert_eq!(p.matches(key), p_sym.admits(cell), "{symbol} on {cell:?}");
        }
    }
    assert!(Pattern::from_picture(["?????", "?????", "??o??", "?????", "?????"]).is_none());
    assert!(Pattern::from_picture(["?????", "?????", "??@??", "?????", "????"]).is_none());
}

#[test]
fn first_match_wins_and_no_match_stays() {
    let east = Rule::new(
        "east",
        Pattern::from_picture(["?????", "?????", "??@.?", "??oo?", "?????"]).unwrap(),
        Label::E,
    );
    let up = Rule::new(
        "up",
        Pattern::from_picture(["?????", "??.??", "??@??", "?????", "?????"]).unwrap(),
        Label::N,
    );
    let t = Table::new(Header::new("t"), vec![east, up]).unwrap();
    let c = t.controller();
    let south = WindowKey::offset_index(0, -1).unwrap();
    let south_east = WindowKey::offset_index(1, -1).unwrap();
    let on_row = WindowKey::LONE
        .with_cell(south, Cell::Module)
        .with_cell(south_east, Cell::Module);
    assert_eq!(c.decide(on_row), Label::E, "both match: the first decides");
    assert_eq!(c.deciding_rule(on_row), Some(0));
    assert_eq!(c.decide(WindowKey::LONE), Label::N);
    let covered = WindowKey::LONE.with_cell(WindowKey::offset_index(0, 1).unwrap(), Cell::Obstacle);
    assert_eq!(c.decide(covered), Label::Stay);
    assert_eq!(c.deciding_rule(covered), None);
    // The runtime's RuleSet decides the same on the compiled rules.
    let compiled = t.compile();
    let set = crate::runtime::RuleSet::new(&compiled);
    for key in [on_row, WindowKey::LONE, covered] {
        assert_eq!(set.decide(key), c.decide(key));
    }
}

#[test]
fn table_new_refuses_what_would_not_round_trip() {
    let r = |name: &str| Rule::new(name, Pattern::ANY, Label::Stay);
    assert!(Table::new(Header::new("t"), vec![r("a"), r("a")]).is_err());
    assert!(Table::new(Header::new("t"), vec![r("1a")]).is_err());
    assert!(Table::new(Header::new("t"), vec![r("a b")]).is_err());
    assert!(Table::new(
        Header::new("t").with_meta("k", "v").with_meta("k", "w"),
        vec![]
    )
    .is_err());
    assert!(Table::new(Header::new("t").with_meta("9", "v"), vec![]).is_err());
    assert!(Table::new(Header::new("t").with_meta("k", "a\nb"), vec![]).is_err());
    assert!(Table::new(Header::new("t\n"), vec![]).is_err());
    assert!(Table::new(Header::new("t"), vec![r("a").with_comment(["x "])]).is_err());
    let ok = Table::new(
        Header::new("say \"hi\"\\").with_meta("loocv.error", "0.05"),
        vec![r("a").with_comment(["", "  indented"])],
    )
    .unwrap();
    assert_eq!(ok.header().meta("loocv.error"), Some("0.05"));
    let again = parse(&Source::new("t.lr", print(&ok))).unwrap();
    assert_eq!(again, ok);
}

/// A large table reads back as itself, and its duplicate names are found
/// where they are: the checks that once compared every rule with every
/// earlier one (quadratic: 20 s for 100,000 rules) now keep one map of the
/// names seen.
#[test]
fn a_large_table_reads_and_its_duplicates_are_located() {
    let n = 50_000;
    let rules: Vec<Rule> = (0..n)
        .map(|i| Rule::new(format!("r{i}"), Pattern::ANY, Label::Stay))
        .collect();
    let table = Table::new(Header::new("big"), rules).unwrap();
    let text = print(&table);
    assert_eq!(parse(&Source::new("big.lr", text.as_str())).unwrap(), table);
    // Two late rules take the names of early ones.
    let renamed = text
        .replace("rule r49998 ->", "rule r7 ->")
        .replace("rule r49999 ->", "rule r0 ->");
    let err = parse(&Source::new("big.lr", renamed.as_str()))
        .unwrap_err()
        .to_string();
    let line_of = |name: &str| {
        text[..text.find(&format!("rule {name} ->")).unwrap()]
            .matches('\n')
            .count()
            + 1
    };
    for (late, early) in [("r49998", "r7"), ("r49999", "r0")] {
        let expected = format!(
            "big.lr:{}:6: error: a second rule named `{early}`",
            line_of(late)
        );
        assert!(err.contains(&expected), "{expected}\n{err}");
        assert!(
            err.contains(&format!("the first is on line {}", line_of(early))),
            "{err}"
        );
    }
    assert_eq!(err.matches("error:").count(), 2, "{err}");
}

#[test]
fn overlap_is_exactly_a_common_window() {
    let p = |rows: [&str; 5]| Pattern::from_picture(rows).unwrap();
    let n_module = p(["?????", "??o??", "??@??", "?????", "?????"]);
    let n_empty = p(["?????", "??.??", "??@??", "?????", "?????"]);
    let n_not_obstacle = p(["?????", "??+??", "??@??", "?????", "?????"]);
    let n_not_module = p(["?????", "??x??", "??@??", "?????", "?????"]);
    let n_obstacle = p(["?????", "??#??", "??@??", "?????", "?????"]);
    assert!(!n_module.overlaps(&n_empty));
    assert!(n_module.overlaps(&n_not_obstacle));
    assert!(!n_module.overlaps(&n_not_module));
    assert!(n_empty.overlaps(&n_not_module));
    assert!(n_empty.overlaps(&n_not_obstacle));
    assert!(!n_obstacle.overlaps(&n_not_obstacle));
    // `x` and `+` together leave only empty.
    assert!(n_not_module.overlaps(&n_not_obstacle));
}

fn cell_pattern() -> impl Strategy<Value = CellPattern> {
    proptest::sample::select(CellPattern::ALL.to_vec())
}

fn line() -> impl Strategy<Value = String> {
    // Printable text with quotes, backslashes, tabs and `//`, trimmed at the end.
    "[ -~\t]{0,20}".prop_map(|s| s.trim_end().to_string())
}

fn word(dots: bool) -> impl Strategy<Value = String> {
    if dots {
        "[a-z][a-z0-9_.-]{0,8}".boxed()
    } else {
        "[a-zA-Z][a-zA-Z0-9_-]{0,8}".boxed()
    }
}

fn rule() -> impl Strategy<Value = Rule> {
    (
        word(false),
        proptest::sample::select(Label::ALL.to_vec()),
        proptest::collection::vec(cell_pattern(), 25),
        proptest::collection::vec(line(), 0..3),
    )
        .prop_map(|(name, action, cells, comment)| {
            let pattern = Pattern::from_fn(|dx, dy| cells[((dx + 2) * 5 + (2 - dy)) as usize]);
            Rule::new(name, pattern, action).with_comment(comment)
        })
}

fn table() -> impl Strategy<Value = Table> {
    (
        "[ -~]{0,12}",
        proptest::collection::btree_map(word(true), line(), 0..4),
        proptest::collection::vec(rule(), 0..5),
        proptest::collection::vec(line(), 0..3),
    )
        .prop_map(|(name, meta, rules, comment)| {
            let mut header = Header::new(name);
            header.meta = meta.into_iter().collect();
            let mut seen = std::collections::BTreeSet::new();
            let rules = rules
                .into_iter()
                .filter(|r| seen.insert(r.name.clone()))
                .collect();
            Table::with_comment(header, rules, comment).expect("generated tables are valid")
        })
}

proptest! {
    #[test]
    fn parse_of_print_is_identity(t in table()) {
        let text = print(&t);
        let back = parse(&Source::new("t.lr", text.clone()));
        prop_assert!(back.is_ok(), "{}\n{}", text, back.unwrap_err());
        let back = back.unwrap();
        prop_assert_eq!(&back, &t);
        prop_assert_eq!(print(&back), text);
    }

    #[test]
    fn compiled_patterns_match_cell_by_cell(
        cells in proptest::collection::vec(cell_pattern(), 25),
        window in proptest::collection::vec(0u8..3, 25),
    ) {
        let pattern = Pattern::from_fn(|dx, dy| cells[((dx + 2) * 5 + (2 - dy)) as usize]);
        let cell = |v: u8| match v { 0 => Cell::Empty, 1 => Cell::Module, _ => Cell::Obstacle };
        let key = WindowKey::from_fn(|c, r| cell(window[c * 5 + r]));
        let by_cells = (0..5).all(|c| (0..5).all(|r| match pattern.get(c, r) {
            None => true,
            Some(p) => p.admits(key.cell(c, r)),
        }));
        prop_assert_eq!(pattern.matches(key), by_cells);
        // A matching window is a witness of overlap with itself and with Any.
        if by_cells {
            prop_assert!(pattern.overlaps(&Pattern::ANY));
        }
    }
}
