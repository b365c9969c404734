//! For build scripts: `.lr` files turned into Rust modules under `OUT_DIR`,
//! the way prost-build or lalrpop fit into a build.
//!
//! ```text
//! // build.rs of a controller crate (build-dependency: lrc)
//! fn main() {
//!     lrc::build::Rules::new()
//!         .file("rules/eastward.lr")
//!         .compile_or_exit();
//! }
//! // src/lib.rs: pub mod eastward { include!(concat!(env!("OUT_DIR"), "/eastward.rs")); }
//! ```
//!
//! A key design decision is that a build script gets exactly what the
//! command line gives: the file is read and checked by the same
//! `rules::parse`, so a bad `.lr` file fails the build with the located
//! message `lrc fmt` prints, and the module is the bytes `lrc emit --rust`
//! writes (through `io::write_atomic`, so an interrupted build never leaves
//! half a module). Each file is named to cargo with `rerun-if-changed`, so
//! the module is regenerated exactly when its table changes.

use std::path::{Path, PathBuf};

use crate::diag::{Error, Result};
use crate::emit::rust::{generate, RustSettings};

/// The `.lr` files of one build and how to generate them.
#[derive(Clone, Debug, Default)]
pub struct Rules {
    files: Vec<PathBuf>,
    settings: RustSettings,
    out_dir: Option<PathBuf>,
    suffix: String,
}

/// One generated module: the `.lr` file it came from and the `.rs` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generated {
    pub source: PathBuf,
    pub module: PathBuf,
}

impl Rules {
    /// No files yet, default [`RustSettings`], output to `OUT_DIR`.
    pub fn new() -> Rules {
        Rules::default()
    }

    /// One more `.lr` file (relative to the crate's folder, where cargo
    /// runs build scripts). Its module is `OUT_DIR/STEM.rs`, with `-`
    /// in the stem written `_`.
    pub fn file(mut self, path: impl Into<PathBuf>) -> Rules {
        self.files.push(path.into());
        self
    }

    /// How the code is generated (default: [`RustSettings::default`]).
    pub fn settings(mut self, settings: RustSettings) -> Rules {
        self.settings = settings;
        self
    }

    /// A suffix for the module files' stems (`eastward_chain.rs` for
    /// `_chain`), to generate one table twice with other settings.
    pub fn suffix(mut self, suffix: impl Into<String>) -> Rules {
        self.suffix = suffix.into();
        self
    }

    /// Where the modules go instead of `OUT_DIR` (tests, tools).
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Rules {
        self.out_dir = Some(dir.into());
        self
    }

    /// Generates every module; the first bad file is the error (a located
    /// diagnostic for a file that does not parse). Prints nothing.
    pub fn compile(&self) -> Result<Vec<Generated>> {
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| {
                    Error::usage("OUT_DIR is not set: run from a build script, or give out_dir")
                })?,
        };
        let mut done = Vec::new();
        for file in &self.files {
            let source = crate::io::read_source(file)?;
            let table = crate::rules::parse(&source)?;
            let code = generate(&table, &source.path, &self.settings)?;
            let module = out_dir.join(module_file(file, &self.suffix));
            crate::io::write_atomic(&module, code.as_bytes())?;
            done.push(Generated {
                source: file.clone(),
                module,
            });
        }
        Ok(done)
    }

    /// For `build.rs`: tells cargo to rerun when a file changes, generates
    /// every module and, on bad input, prints the diagnostic (file, line,
    /// column, what is wrong) and ends the build script with exit code 1,
    /// which fails the build.
    pub fn compile_or_exit(&self) -> Vec<Generated> {
        for file in &self.files {
            println!("cargo:rerun-if-changed={}", file.display());
        }
        match self.compile() {
            Ok(done) => done,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1)
            }
        }
    }
}

/// `rules/eastward-obstacles.lr` → `eastward_obstacles.rs`.
fn module_file(path: &Path, suffix: &str) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "rules".into());
    format!("{}{suffix}.rs", stem.replace(['-', '.', ' '], "_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modules_are_named_after_their_files() {
        assert_eq!(
            module_file(Path::new("rules/eastward.lr"), ""),
            "eastward.rs"
        );
        assert_eq!(
            module_file(Path::new("../x/eastward-obstacles.lr"), "_chain"),
            "eastward_obstacles_chain.rs"
        );
    }

    #[test]
    fn a_bad_file_is_the_located_error_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("bad.lr");
        std::fs::write(&bad, "lrc-rules 1\nname \"t\"\nwindow 5x5\ncombine first match wins, no match: STAY\n\nrule a -> UP\n  ? ? ? ? ?\n  ? ? ? ? ?\n  ? ? @ ? ?\n  ? ? ? ? ?\n  ? ? ? ? ?\n").unwrap();
        let out = dir.path().join("out");
        std::fs::create_dir(&out).unwrap();
        let err = Rules::new().file(&bad).out_dir(&out).compile().unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("bad.lr:6:11: error: unknown action `UP`"),
            "{text}"
        );
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
        let good = Rules::new()
            .file(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/eastward.lr"))
            .out_dir(&out)
            .compile()
            .unwrap();
        assert_eq!(good[0].module, out.join("eastward.rs"));
        let missing = Rules::new()
            .file(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/eastward.lr"))
            .out_dir(dir.path().join("no-such-folder"))
            .compile();
        assert!(missing.is_err());
    }
}
