//! The one place where lrc touches the file system.
//!
//! Every pass takes text and returns values; this module reads sources
//! (checking UTF-8 and reporting where it breaks), finds input files in
//! folders in a fixed order, and writes outputs atomically: a temporary file
//! in the destination's folder, renamed over the destination only when it is
//! whole, so an interrupted run leaves the previous file intact.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Error, Result, Source};

/// Reads a UTF-8 text file. A file that is not UTF-8 is bad input, reported
/// at the line and column of its first invalid byte. A leading byte-order
/// mark (U+FEFF, which some editors write) is skipped
/// ([`Source::from_file_text`]).
pub fn read_source(path: &Path) -> Result<Source> {
    let shown = path.display().to_string();
    // A FIFO or a device would block the read or never end: only regular
    // files (or links to them) are read.
    let meta = std::fs::metadata(path).map_err(|e| io_error(&shown, &e))?;
    if !meta.is_file() {
        return Err(not_regular(&shown, &meta));
    }
    let bytes = std::fs::read(path).map_err(|e| io_error(&shown, &e))?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source::from_file_text(shown, text)),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let prefix = String::from_utf8_lossy(&e.as_bytes()[..valid]).into_owned();
            let src = Source::from_file_text(shown, prefix);
            let at = valid - if src.byte_order_mark { 3 } else { 0 };
            Err(Diagnostic::at(&src, at, "the file is not UTF-8 text").into())
        }
    }
}

/// The files named by `paths`: a file as itself, a folder as every file
/// under it whose extension is `ext`, recursively, sorted by path. A path
/// that does not exist is bad input, and so is one that is not a regular
/// file (a FIFO, a socket, a device: reading it could block for ever).
/// Each folder is walked once, however many links lead to it, so a link
/// that loops back is harmless.
pub fn collect_files(paths: &[PathBuf], ext: &str) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        let shown = p.display().to_string();
        let meta = std::fs::metadata(p).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => not_found(p),
            _ => io_error(&shown, &e),
        })?;
        if meta.is_dir() {
            let mut found = Vec::new();
            walk(p, ext, &mut found, &mut BTreeSet::new())?;
            found.sort();
            out.extend(found);
        } else if meta.is_file() {
            out.push(p.clone());
        } else {
            return Err(not_regular(&shown, &meta));
        }
    }
    Ok(out)
}

/// Adds the files under `dir` with extension `ext` to `out`; `seen` holds
/// the canonical paths of the folders walked so far.
fn walk(dir: &Path, ext: &str, out: &mut Vec<PathBuf>, seen: &mut BTreeSet<PathBuf>) -> Result<()> {
    let shown = dir.display().to_string();
    let canonical = std::fs::canonicalize(dir).map_err(|e| io_error(&shown, &e))?;
    if !seen.insert(canonical) {
        return Ok(());
    }
    // In sorted order, so that of two links to one folder the same one is
    // always walked.
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| io_error(&shown, &e))? {
        paths.push(entry.map_err(|e| io_error(&shown, &e))?.path());
    }
    paths.sort();
    for path in paths {
        let wanted = path.extension().is_some_and(|e| e == ext);
        // Links are followed: to a folder, to a file.
        match std::fs::metadata(&path) {
            Ok(meta) if meta.is_dir() => walk(&path, ext, out, seen)?,
            Ok(meta) if wanted && !meta.is_file() => {
                return Err(not_regular(&path.display().to_string(), &meta))
            }
            Ok(_) if wanted => out.push(path),
            Ok(_) => {}
            Err(e) if wanted => return Err(io_error(&path.display().to_string(), &e)),
            // A broken link that is no input is not the run's business.
            Err(_) => {}
        }
    }
    Ok(())
}

/// The error for a path that exists but is not a regular file.
fn not_regular(path: &str, meta: &std::fs::Metadata) -> Error {
    let what = file_kind(meta);
    Error::Io {
        path: path.to_string(),
        message: format!("not a regular file ({what}); lrc reads regular files only"),
    }
}

#[cfg(unix)]
fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

#[cfg(not(unix))]
fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

/// The memory the system can still give (`MemAvailable` of
/// `/proc/meminfo`), in bytes; `None` where that is not known.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line
        .trim_start_matches("MemAvailable:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kb.checked_mul(1024)
}

/// Checks, before any long work, that `path` could be written by
/// [`write_atomic`]: its folder exists.
pub fn check_output_folder(path: &Path) -> Result<()> {
    output_folder(path).map(|_| ())
}

/// Creates the folder `path` (and its parents) if it does not exist, for
/// commands that write several files into one folder.
pub fn create_folder(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: format!("cannot create the folder: {e}"),
    })
}

/// Whether something (a file, a folder) is at `path`: what a command
/// checks before it would overwrite it.
pub fn exists(path: &Path) -> bool {
    path.exists()
}

/// Whether `path` is a folder.
pub fn is_folder(path: &Path) -> bool {
    path.is_dir()
}

/// Whether `dir` holds any entry (false when it does not exist).
pub fn folder_has_entries(dir: &Path) -> Result<bool> {
    if !dir.exists() {
        return Ok(false);
    }
    let mut entries =
        std::fs::read_dir(dir).map_err(|e| io_error(&dir.display().to_string(), &e))?;
    Ok(entries.next().is_some())
}

/// Removes the `*.demo` files directly in `dir` for which `stale` holds
/// (given the file's name and text): what a command that rewrites its
/// output folder (`lrc teach --force`) wrote there before and would not
/// write again. Returns the removed paths, sorted.
pub fn remove_stale_demos(
    dir: &Path,
    stale: impl Fn(&str, &Source) -> bool,
) -> Result<Vec<PathBuf>> {
    let mut removed = Vec::new();
    if !dir.is_dir() {
        return Ok(removed);
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| io_error(&dir.display().to_string(), &e))?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "demo"))
        .collect();
    entries.sort();
    for path in entries {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let Ok(source) = read_source(&path) else {
            continue; // not lrc's: lrc writes UTF-8
        };
        if stale(&name, &source) {
            std::fs::remove_file(&path).map_err(|e| io_error(&path.display().to_string(), &e))?;
            removed.push(path);
        }
    }
    Ok(removed)
}

fn output_folder(path: &Path) -> Result<PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(Error::Io {
            path: path.display().to_string(),
            message: format!("the folder {} does not exist", dir.display()),
        });
    }
    Ok(dir)
}

/// Writes `bytes` to `path` atomically (temporary file, then rename). The
/// folder must exist: lrc does not create folders it was not asked for.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let shown = path.display().to_string();
    let dir = output_folder(path)?;
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(|e| io_error(&shown, &e))?;
    tmp.write_all(bytes).map_err(|e| io_error(&shown, &e))?;
    tmp.as_file().sync_all().map_err(|e| io_error(&shown, &e))?;
    // tempfile creates its files owner-only (0600); an output file should
    // have the permissions of the one it replaces, or the usual 0644.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path).map_or(0o644, |m| m.permissions().mode() & 0o7777);
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(mode))
            .map_err(|e| io_error(&shown, &e))?;
    }
    tmp.persist(path).map_err(|e| io_error(&shown, &e.error))?;
    Ok(())
}

/// An input path that does not exist, with the nearest name beside it when
/// one is a likely typo (`demo/` for `demos/`: at most two edits).
fn not_found(path: &Path) -> Error {
    let shown = path.display().to_string();
    let message = match near_miss(path) {
        Some(near) => format!("no such file or folder; did you mean `{near}`?"),
        None => "no such file or folder".to_string(),
    };
    Error::Io {
        path: shown,
        message,
    }
}

/// The entry of `path`'s folder whose name is nearest to `path`'s (at most
/// two edits, ties to the first in sorted order), written as the user would
/// type it (a folder with its `/` when they gave one).
fn near_miss(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_str()?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut names: Vec<String> = std::fs::read_dir(&parent)
        .ok()?
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    names.sort();
    let (distance, best) = names
        .iter()
        .map(|n| (strsim::levenshtein(name, n), n))
        .min_by_key(|(d, _)| *d)?;
    if distance == 0 || distance > 2 || distance >= name.chars().count() {
        return None;
    }
    let suggestion = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.join(best).display().to_string(),
        _ => best.clone(),
    };
    let slash = path.to_str().is_some_and(|s| s.ends_with('/'));
    Some(if slash {
        format!("{suggestion}/")
    } else {
        suggestion
    })
}

fn io_error(path: &str, e: &std::io::Error) -> Error {
    let message = match e.kind() {
        std::io::ErrorKind::NotFound => "no such file or folder".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        _ => e.to_string(),
    };
    Error::Io {
        path: path.to_string(),
        message,
    }
}

/// A path a client named, relative to `root`, checked to stay inside it:
/// relative, no `..`, no root or drive prefix, and, where it or its folder
/// exists, no link that leads out of `root` (`lrc studio`'s file access).
/// The error message says which rule the path breaks.
pub fn inside(root: &Path, relative: &str) -> std::result::Result<PathBuf, String> {
    use std::path::Component;
    if relative.is_empty() {
        return Err("the path is empty".to_string());
    }
    let rel = Path::new(relative);
    for c in rel.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!(
                    "`{relative}`: `..` is refused; paths stay inside the folder"
                ))
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!(
                    "`{relative}`: absolute paths are refused; give a path inside the folder"
                ))
            }
        }
    }
    let joined = root.join(rel);
    let root_real = std::fs::canonicalize(root).map_err(|e| format!("the folder: {e}"))?;
    // The deepest existing ancestor must resolve inside the root (a link
    // out of the folder is refused as `..` is).
    let mut probe = joined.clone();
    loop {
        if let Ok(real) = std::fs::canonicalize(&probe) {
            if !real.starts_with(&root_real) {
                return Err(format!("`{relative}` leads out of the folder"));
            }
            break;
        }
        if !probe.pop() {
            break;
        }
    }
    Ok(joined)
}

/// Every file under `root` whose extension is one of `exts`, as paths
/// relative to `root` with `/` between components, sorted; hidden entries
/// (names starting with `.`) and `target` folders are skipped, and at most
/// `limit` files are listed.
pub fn list_relative(root: &Path, exts: &[&str], limit: usize) -> Result<Vec<String>> {
    fn go(
        dir: &Path,
        prefix: &str,
        exts: &[&str],
        limit: usize,
        depth: usize,
        out: &mut Vec<String>,
    ) -> Result<()> {
        let shown = dir.display().to_string();
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .map_err(|e| io_error(&shown, &e))?
            .filter_map(|e| e.ok())
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            if out.len() >= limit {
                return Ok(());
            }
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') || name == "target" {
                continue;
            }
            let Ok(kind) = e.file_type() else { continue };
            let rel = format!("{prefix}{name}");
            if kind.is_dir() && depth < 8 {
                go(&e.path(), &format!("{rel}/"), exts, limit, depth + 1, out)?;
            } else if kind.is_file()
                && Path::new(&name)
                    .extension()
                    .is_some_and(|x| exts.iter().any(|w| x == *w))
            {
                out.push(rel);
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    go(root, "", exts, limit, 0, &mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_input_suggests_the_nearest_name_beside_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("demos")).unwrap();
        let err = collect_files(&[dir.path().join("demo/")], "demo")
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean `"), "{err}");
        assert!(err.ends_with("demos/`?"), "{err}");
        let err = collect_files(&[dir.path().join("elsewhere")], "demo")
            .unwrap_err()
            .to_string();
        assert!(!err.contains("did you mean"), "{err}");
    }

    #[test]
    fn invalid_utf8_is_located() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.demo");
        std::fs::write(&p, b"ok\nab\xff\n").unwrap();
        let err = read_source(&p).unwrap_err().to_string();
        assert!(
            err.contains("bad.demo:2:3: error: the file is not UTF-8 text"),
            "{err}"
        );
    }

    #[test]
    fn atomic_write_refuses_a_missing_folder_and_replaces_whole() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.lr");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
            assert_eq!(
                mode, 0o644,
                "a new output file is readable by all, not 0600"
            );
        }
        let missing = dir.path().join("nope").join("out.lr");
        assert!(check_output_folder(&missing).is_err());
        assert!(check_output_folder(&p).is_ok());
        let err = write_atomic(&missing, b"x").unwrap_err().to_string();
        assert!(err.contains("does not exist"), "{err}");
        assert!(!missing.exists());
        // Nothing but the output is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_leading_byte_order_mark_is_skipped_and_kept_for_the_hash() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bom.demo");
        std::fs::write(&p, "\u{feff}ab\n").unwrap();
        let s = read_source(&p).unwrap();
        assert_eq!(s.text, "ab\n");
        assert!(s.byte_order_mark);
        assert_eq!(s.file_text().as_bytes(), std::fs::read(&p).unwrap());
        std::fs::write(&p, b"\xef\xbb\xbfok\nab\xff\n").unwrap();
        let err = read_source(&p).unwrap_err().to_string();
        assert!(
            err.contains("bom.demo:2:3: error: the file is not UTF-8"),
            "{err}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn only_regular_files_are_read_and_each_folder_is_walked_once() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("sub")).unwrap();
        std::fs::write(d.join("sub/a.world"), "oo\n==\n").unwrap();
        // A loop: sub/back leads to the top again, and twin to sub.
        std::os::unix::fs::symlink(d, d.join("sub/back")).unwrap();
        std::os::unix::fs::symlink(d.join("sub"), d.join("twin")).unwrap();
        let files = collect_files(&[d.to_path_buf()], "world").unwrap();
        assert_eq!(files, [d.join("sub/a.world")], "one world, found once");
        // A FIFO is refused, named, before anything reads it.
        let fifo = d.join("sub/pipe.world");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo is not available; FIFOs not checked");
            return;
        }
        for err in [
            collect_files(&[d.to_path_buf()], "world").unwrap_err(),
            collect_files(std::slice::from_ref(&fifo), "world").unwrap_err(),
            read_source(&fifo).unwrap_err(),
        ] {
            assert_eq!(err.exit_code(), 2);
            assert_eq!(
                err.to_string(),
                format!(
                    "{}: not a regular file (a FIFO); lrc reads regular files only",
                    fifo.display()
                )
            );
        }
        // A FIFO that is no input is not looked at.
        assert_eq!(
            collect_files(&[d.to_path_buf()], "demo").unwrap(),
            Vec::<PathBuf>::new()
        );
    }

    #[test]
    fn folders_are_walked_in_sorted_order() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        for f in ["b.demo", "a.demo", "sub/c.demo", "note.txt"] {
            std::fs::write(dir.path().join(f), "").unwrap();
        }
        let files = collect_files(&[dir.path().to_path_buf()], "demo").unwrap();
        let names: Vec<_> = files
            .iter()
            .map(|p| p.strip_prefix(dir.path()).unwrap().display().to_string())
            .collect();
        assert_eq!(names, ["a.demo", "b.demo", "sub/c.demo"]);
        assert!(collect_files(&[dir.path().join("missing")], "demo").is_err());
    }
}
