//! The guard in every form against the runtime's `proves_connected` on
//! every input it has: the 2^24 arrangements of modules on the 24 cells
//! around the centre (the guard reads robot bits alone, so obstacles add
//! no input; the runtime's unit tests hold it equal to the guard it
//! replaced on the same arrangements). One table whose single rule moves
//! NE on every window asks the guard everything: its decision is NE
//! exactly where the guard proves the move safe. It is run through the
//! runtime's lookup (which reads the ring off its own tables) and through
//! the C of `lrc emit --c`, chain, lookup and packed, compiled by the host's `cc`.

use std::process::Command;

use lrc::emit::c::{CSettings, CShape};
use lrc::runtime::lookup::{carries_block, chunk_count, Lookup};
use lrc::runtime::{proves_connected, CompiledRule, Label, WindowKey};

use crate::emit_c::{cc, run, STRICT};

/// Every window moves NE, through the guard.
const ALWAYS_NE: &str = "lrc-rules 1
name \"always-ne\"
window 5x5
combine first match wins, no match: STAY

rule anywhere -> NE
  ? ? ? ? ?
  ? ? ? ? ?
  ? ? @ ? ?
  ? ? ? ? ?
  ? ? ? ? ?
";

const ARRANGEMENTS: u32 = 1 << 24;

/// Arrangement `a` (bit i: cell i for i < 12, cell i + 1 above, so the
/// centre is skipped) as a key: those cells and the centre modules, the
/// rest empty.
fn arrangement(a: u32) -> WindowKey {
    let cells = (a & 0xfff) | (a >> 12) << 13 | 1 << 12;
    let mut bits = 0u64;
    for k in 0..25 {
        if (cells >> k) & 1 != 0 {
            bits |= 1 << (2 * k);
        }
    }
    WindowKey::from_bits(bits).expect("a valid key")
}

/// Bit a: whether the runtime's guard proves arrangement a.
fn proved() -> Vec<u8> {
    let mut out = vec![0u8; (ARRANGEMENTS / 8) as usize];
    for a in 0..ARRANGEMENTS {
        if proves_connected(arrangement(a)) {
            out[(a / 8) as usize] |= 1 << (a % 8);
        }
    }
    out
}

/// The first arrangement where two bitmaps differ, as a picture.
fn first_difference(got: &[u8], want: &[u8]) -> Option<String> {
    let byte = got.iter().zip(want).position(|(g, w)| g != w)?;
    let bit = (got[byte] ^ want[byte]).trailing_zeros();
    let key = arrangement(byte as u32 * 8 + bit);
    Some(format!(
        "{key}\nproved by the runtime: {}",
        proves_connected(key)
    ))
}

#[test]
fn the_runtime_lookup_guards_as_the_guard_on_every_arrangement() {
    static RULES: [CompiledRule; 1] = [CompiledRule {
        mask: 0,
        value: 0,
        action: Label::NE,
    }];
    // A guarded one-word lookup carries the 3x3 block: three chunks cover
    // its robot bits though the rule constrains none.
    assert!(carries_block(1, 1, true));
    assert_eq!(chunk_count(&RULES, true), 3);
    static LOOKUP: Lookup<1, 3> = Lookup::new(&RULES, [1]);
    let mut got = vec![0u8; (ARRANGEMENTS / 8) as usize];
    for a in 0..ARRANGEMENTS {
        if LOOKUP.decide(arrangement(a)) == Label::NE {
            got[(a / 8) as usize] |= 1 << (a % 8);
        }
    }
    let want = proved();
    assert!(
        first_difference(&got, &want).is_none(),
        "the lookup differs on\n{}",
        first_difference(&got, &want).unwrap()
    );
}

/// Decides every arrangement with `lrc_decide`: one bit per arrangement,
/// set when it moves, to `argv[1]`.
const DRIVER: &str = r#"#include <stdio.h>
#include <stdint.h>
#include "rules.h"

int main(int argc, char **argv)
{
    FILE *out;
    uint32_t a;
    unsigned byte = 0;
    if (argc != 2) {
        return 2;
    }
    out = fopen(argv[1], "wb");
    if (out == NULL) {
        return 2;
    }
    for (a = 0; a < (UINT32_C(1) << 24); a++) {
        uint32_t cells = (a & 0xfffu) | ((a >> 12) << 13) | (UINT32_C(1) << 12);
        uint64_t key = 0;
        int k;
        for (k = 0; k < 25; k++) {
            if ((cells >> k) & 1u) {
                key |= (uint64_t)1 << (2 * k);
            }
        }
        if (lrc_decide(key) != LRC_STAY) {
            byte |= 1u << (a & 7u);
        }
        if ((a & 7u) == 7u) {
            fputc((int)byte, out);
            byte = 0;
        }
    }
    return fclose(out) != 0 ? 2 : 0;
}
"#;

#[test]
fn the_c_guard_is_the_runtimes_on_every_arrangement() {
    let Some(cc) = cc("the_c_guard_is_the_runtimes_on_every_arrangement") else {
        return;
    };
    let table = lrc::rules::parse(&lrc::Source::new("always-ne.lr", ALWAYS_NE)).unwrap();
    let want = proved();
    for shape in [
        CShape::Chain,
        CShape::Lookup,
        CShape::Packed,
        CShape::Automaton,
    ] {
        let settings = CSettings::builder().shape(shape).build().unwrap();
        let code =
            lrc::emit::c::generate_with(&table, "always-ne.lr", "rules.h", &settings).unwrap();
        // The automaton of a rule that tests nothing has no chunk and
        // keeps the guard as a flag (folding it in would take 70 states;
        // `emit::automaton`'s unit test holds the folded guard to the
        // runtime's on every arrangement).
        assert!(code.source.contains("lrc_proves_connected"), "{shape:?}");
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("rules.h"), &code.header).unwrap();
        std::fs::write(dir.path().join("rules.c"), &code.source).unwrap();
        std::fs::write(dir.path().join("driver.c"), DRIVER).unwrap();
        run(Command::new(&cc)
            .current_dir(dir.path())
            .args(STRICT)
            .args(["-O2", "-c", "rules.c", "-o", "rules.o"]));
        run(Command::new(&cc)
            .current_dir(dir.path())
            .args(["-std=c99", "-O2", "rules.c", "driver.c", "-o", "every"]));
        run(Command::new(dir.path().join("every"))
            .current_dir(dir.path())
            .arg("moves.bin"));
        let got = std::fs::read(dir.path().join("moves.bin")).unwrap();
        assert_eq!(got.len(), want.len(), "{shape:?}");
        assert!(
            first_difference(&got, &want).is_none(),
            "the C {shape:?} differs on\n{}",
            first_difference(&got, &want).unwrap()
        );
    }
}
