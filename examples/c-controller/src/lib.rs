//! The C that `lrc emit --c` generates for `rules/eastward.lr` and
//! `rules/demos.lr`, compiled by `build.rs` (the cc crate, C99, warnings
//! as errors) and linked into Rust, so that the controller benchmark
//! (`examples/controller/benches/decide.rs`) measures C beside the
//! generated Rust and the interpreter. `tests/emit_c.rs` checks the same C
//! against the interpreter through the host's `cc`; here each table's
//! `lrc_decide` keeps its own name (`lrc_decide_eastward`, …).
//!
//! The step function and the Makefile of a C firmware are the `.c` files
//! beside this crate (`make`); this crate is only how Rust calls the C.

#![no_std]

use lrc_runtime::{Label, WindowKey};

extern "C" {
    fn lrc_decide_eastward(window: u64) -> u8;
    fn lrc_decide_demos(window: u64) -> u8;
}

fn label(n: u8) -> Label {
    Label::from_index(n).expect("lrc_decide returns MODEL.md's labels 0..=8")
}

/// `rules/eastward.lr`'s C `lrc_decide`.
#[inline]
pub fn eastward(key: WindowKey) -> Label {
    // SAFETY: the generated function reads only its argument: no pointer,
    // no global state, any 64-bit value.
    label(unsafe { lrc_decide_eastward(key.bits()) })
}

/// `rules/demos.lr`'s C `lrc_decide`.
#[inline]
pub fn demos(key: WindowKey) -> Label {
    // SAFETY: as for `eastward`.
    label(unsafe { lrc_decide_demos(key.bits()) })
}
