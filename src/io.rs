//! The one place where lrc touches the file system.
//!
//! Every pass takes text and returns values; this module reads sources
//! (checking UTF-8 and reporting where it breaks), finds input files in
//! folders in a fixed order, and writes outputs atomically: a temporary file
//! in the destination's folder, renamed over the destination only when it is
//! whole, so an interrupted run leaves the previous file intact.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Error, Result, Source};

/// Reads a UTF-8 text file. A file that is not UTF-8 is bad input, reported
/// at the line and column of its first invalid byte.
pub fn read_source(path: &Path) -> Result<Source> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| io_error(&shown, &e))?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source::new(shown, text)),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let prefix = String::from_utf8_lossy(&e.as_bytes()[..valid]).into_owned();
            let src = Source::new(shown, prefix);
            Err(Diagnostic::at(&src, valid, "the file is not UTF-8 text").into())
        }
    }
}

/// The files named by `paths`: a file as itself, a folder as every file
/// under it whose extension is `ext`, recursively, sorted by path. A path
/// that does not exist is bad input.
pub fn collect_files(paths: &[PathBuf], ext: &str) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        let meta = std::fs::metadata(p).map_err(|e| io_error(&p.display().to_string(), &e))?;
        if meta.is_dir() {
            let mut found = Vec::new();
            walk(p, ext, &mut found)?;
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn walk(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|e| io_error(&dir.display().to_string(), &e))?;
    for entry in entries {
        let entry = entry.map_err(|e| io_error(&dir.display().to_string(), &e))?;
        let path = entry.path();
        if path.is_dir() {
            walk(&path, ext, out)?;
        } else if path.extension().is_some_and(|e| e == ext) {
            out.push(path);
        }
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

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
