//! What the command-line tests share: running the built `lrc` binary, in
//! one place, so every CLI test runs it the same way (the crate's folder,
//! progress bars off).

#![allow(dead_code)] // helpers for every area; not each is used in every build

use std::path::Path;
use std::process::{Command, Output};

/// Runs `lrc` with `args` in `dir` with progress bars off.
pub fn output_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lrc"))
        .args(args)
        .current_dir(dir)
        .env("LRC_NO_PROGRESS", "1")
        .output()
        .expect("lrc runs")
}

/// Runs `lrc` in the crate's folder (so paths show as `demos/…`).
pub fn output(args: &[&str]) -> Output {
    output_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Runs `lrc` in `dir`; returns (exit code, stdout, stderr).
pub fn lrc_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = output_in(dir, args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `lrc` in the crate's folder; returns (exit code, stdout, stderr).
pub fn lrc(args: &[&str]) -> (i32, String, String) {
    lrc_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}
