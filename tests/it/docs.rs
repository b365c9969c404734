//! Every console example in README.md and `docs/guide/` is run, and its
//! output compared (trycmd): a `$ lrc …` line runs from the repository root,
//! `? N` gives a non-zero exit code, `...` on its own line elides lines and
//! `[..]` part of a line. An example whose output drifts fails here, so the
//! docs cannot go stale. Blocks fenced as `text` or `sh` are not run: they are
//! long-running, machine-dependent or illustrative.

#[test]
fn console_examples_in_the_docs_give_their_printed_output() {
    trycmd::TestCases::new()
        .register_bin("lrc", std::path::PathBuf::from(env!("CARGO_BIN_EXE_lrc")))
        .env("LRC_NO_PROGRESS", "1")
        .timeout(std::time::Duration::from_secs(300))
        .case("README.md")
        .case("docs/guide/*.md");
}
