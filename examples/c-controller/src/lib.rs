//! The C that `lrc emit --c` generates for every table in `rules/`, in
//! every shape (the chain, the lookup, the packed byte string, the sliced
//! shape and, but for `rules/demos.lr`, the automaton), compiled by `build.rs` (the cc
//! crate, C99, warnings as errors) and linked into Rust, so that the
//! controller benchmark (`examples/controller/benches/decide.rs`) measures
//! C beside the generated Rust and the interpreter. `tests/emit_c.rs`
//! checks the same C against the interpreter through the host's `cc`; here
//! each file was generated with its own prefix (`lrc emit --c --prefix`),
//! so all fourteen `*_decide` functions and the three `*_decide_many` link
//! into one binary.
//!
//! The step function and the Makefile of a C firmware are the `.c` files
//! beside this crate (`make`); this crate is only how Rust calls the C.

#![no_std]

use lrc_runtime::{Label, WindowKey};

fn label(n: u8) -> Label {
    Label::from_index(n).expect("the generated decide returns MODEL.md's labels 0..=8")
}

/// Declares each generated C function and its safe wrapper.
macro_rules! linked {
    ($($symbol:ident => $name:ident: $doc:literal,)*) => {
        extern "C" {
            $(fn $symbol(window: u64) -> u8;)*
        }
        $(
            #[doc = $doc]
            #[inline]
            pub fn $name(key: WindowKey) -> Label {
                // SAFETY: the generated function reads only its argument and
                // `static const` tables: no pointer, no mutable state, any
                // 64-bit value.
                label(unsafe { $symbol(key.bits()) })
            }
        )*
    };
}

linked! {
    eastward_chain_decide => eastward: "`rules/eastward.lr`, the chain.",
    eastward_lookup_decide => eastward_lookup: "`rules/eastward.lr`, the lookup.",
    eastward_packed_decide => eastward_packed: "`rules/eastward.lr`, the packed bytes.",
    demos_chain_decide => demos: "`rules/demos.lr`, the chain.",
    demos_lookup_decide => demos_lookup: "`rules/demos.lr`, the lookup.",
    demos_packed_decide => demos_packed: "`rules/demos.lr`, the packed bytes.",
    obstacles_chain_decide => obstacles: "`rules/eastward-obstacles.lr`, the chain.",
    obstacles_lookup_decide => obstacles_lookup: "`rules/eastward-obstacles.lr`, the lookup.",
    obstacles_packed_decide => obstacles_packed: "`rules/eastward-obstacles.lr`, the packed bytes.",
    eastward_automaton_decide => eastward_automaton: "`rules/eastward.lr`, the automaton.",
    obstacles_automaton_decide => obstacles_automaton: "`rules/eastward-obstacles.lr`, the automaton.",
}

/// Declares each generated C batch function and its safe wrapper.
macro_rules! linked_many {
    ($($symbol:ident => $name:ident: $doc:literal,)*) => {
        extern "C" {
            $(fn $symbol(windows: *const u64, out: *mut u8, count: u32);)*
        }
        $(
            #[doc = $doc]
            #[doc = ""]
            #[doc = "`out[j]` for `keys[j]`; panics unless the lengths agree or past 2^32 keys."]
            #[inline]
            pub fn $name(keys: &[WindowKey], out: &mut [Label]) {
                assert_eq!(keys.len(), out.len(), "one label per key");
                let count = u32::try_from(keys.len()).expect("at most 2^32 keys");
                // SAFETY: `WindowKey` is `repr(transparent)` over `u64` and
                // `Label` is `repr(u8)`; the generated function reads
                // `count` windows and writes `count` labels, each one of
                // MODEL.md's numbers 0..=8, which are `Label`'s discriminants.
                unsafe { $symbol(keys.as_ptr().cast(), out.as_mut_ptr().cast(), count) }
            }
        )*
    };
}

linked_many! {
    eastward_sliced_decide_many => eastward_sliced_many: "`rules/eastward.lr`, bit-sliced batches.",
    demos_sliced_decide_many => demos_sliced_many: "`rules/demos.lr`, bit-sliced batches.",
    obstacles_sliced_decide_many => obstacles_sliced_many: "`rules/eastward-obstacles.lr`, bit-sliced batches.",
}

linked! {
    eastward_sliced_decide => eastward_sliced: "`rules/eastward.lr`, the sliced shape's single decision (the lookup's).",
    demos_sliced_decide => demos_sliced: "`rules/demos.lr`, the sliced shape's single decision (the lookup's).",
    obstacles_sliced_decide => obstacles_sliced: "`rules/eastward-obstacles.lr`, the sliced shape's single decision (the lookup's).",
}
