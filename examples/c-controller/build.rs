// Generates the C of the two gaits (`lrc::emit::c`, as `lrc emit --c`
// does) under OUT_DIR and compiles it with the cc crate into one static
// library. Each table's `lrc_decide` is renamed by the preprocessor
// (`-Dlrc_decide=lrc_decide_NAME`), so both link into one binary.
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    for name in ["eastward", "demos"] {
        let path = format!("../../rules/{name}.lr");
        println!("cargo:rerun-if-changed={path}");
        let source = lrc::io::read_source(path.as_ref()).unwrap_or_else(|e| fail(&e));
        let table = lrc::rules::parse(&source).unwrap_or_else(|e| fail(&e));
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
        let c = dir.join("rules.c");
        let (header_path, header_name) = lrc::emit::c::header_path(&c).unwrap_or_else(|e| fail(&e));
        let code = lrc::emit::c::generate(&table, &source.path, &header_name);
        lrc::io::write_atomic(&header_path, code.header.as_bytes()).unwrap_or_else(|e| fail(&e));
        lrc::io::write_atomic(&c, code.source.as_bytes()).unwrap_or_else(|e| fail(&e));
        cc::Build::new()
            .file(&c)
            .std("c99")
            .flag_if_supported("-pedantic")
            .warnings_into_errors(true)
            .extra_warnings(true)
            .define("lrc_decide", format!("lrc_decide_{name}").as_str())
            .compile(&format!("lrc_rules_{name}"));
    }
    println!("cargo:rerun-if-changed=build.rs");
}

fn fail(e: &lrc::Error) -> ! {
    eprintln!("{e}");
    std::process::exit(1);
}
