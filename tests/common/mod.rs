//! What the command-line tests share: running the built `lrc` binary.

use std::process::Command;

/// Runs `lrc` in the crate's folder with progress bars off; returns (exit
/// code, stdout, stderr).
pub fn lrc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lrc"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("LRC_NO_PROGRESS", "1")
        .output()
        .expect("lrc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
