// Generates the C of every table in rules/ (`lrc::emit::c`, as `lrc emit
// --c` does) under OUT_DIR in every shape, the chain, the lookup, the
// packed byte string, (but for rules/demos.lr, too large for it) the
// automaton and the bit-sliced batches, and compiles each with the cc crate. Each file's names carry their own
// prefix (`lrc emit --c --prefix`: `demos_lookup_decide`, …), so all of
// them link into one binary.
use std::path::PathBuf;

use lrc::emit::c::{CSettings, CShape};

/// The tables, with the prefix their names take.
const TABLES: [(&str, &str); 3] = [
    ("eastward", "eastward"),
    ("demos", "demos"),
    ("eastward-obstacles", "obstacles"),
];

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    for (file, name) in TABLES {
        let path = format!("../../rules/{file}.lr");
        println!("cargo:rerun-if-changed={path}");
        let source = lrc::io::read_source(path.as_ref()).unwrap_or_else(|e| fail(&e));
        let table = lrc::rules::parse(&source).unwrap_or_else(|e| fail(&e));
        for (shape, shape_name) in [
            (CShape::Chain, "chain"),
            (CShape::Lookup, "lookup"),
            (CShape::Packed, "packed"),
            (CShape::Automaton, "automaton"),
            (CShape::Sliced, "sliced"),
        ] {
            // rules/demos.lr's automaton is far past the shape's states.
            if shape == CShape::Automaton && name == "demos" {
                continue;
            }
            let prefix = format!("{name}_{shape_name}");
            let settings = CSettings::builder()
                .shape(shape)
                .prefix(prefix.as_str())
                .build()
                .unwrap_or_else(|e| fail(&e));
            let dir = out.join(&prefix);
            std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
            let c = dir.join("rules.c");
            let (header_path, header_name) =
                lrc::emit::c::header_path(&c).unwrap_or_else(|e| fail(&e));
            let code = lrc::emit::c::generate_with(&table, &source.path, &header_name, &settings)
                .unwrap_or_else(|e| fail(&e));
            lrc::io::write_atomic(&header_path, code.header.as_bytes())
                .unwrap_or_else(|e| fail(&e));
            lrc::io::write_atomic(&c, code.source.as_bytes()).unwrap_or_else(|e| fail(&e));
            cc::Build::new()
                .file(&c)
                .std("c99")
                .flag_if_supported("-pedantic")
                .warnings_into_errors(true)
                .extra_warnings(true)
                .compile(&format!("lrc_rules_{prefix}"));
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}

fn fail(e: &lrc::Error) -> ! {
    eprintln!("{e}");
    std::process::exit(1);
}
