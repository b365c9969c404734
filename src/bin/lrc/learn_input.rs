//! The inputs of the learning commands: demonstrations or LIBSVM training
//! sets, turned into `(window, label)` pairs and the provenance the model
//! file records.

use std::path::PathBuf;

use lrc::learn::{InputHash, Provenance};
use lrc::runtime::{Label, WindowKey};

/// Reads a LIBSVM file of windows.
pub fn read_libsvm(path: &std::path::Path) -> lrc::Result<Vec<(Label, WindowKey)>> {
    lrc::dataset::read_libsvm(&lrc::io::read_source(path)?)
}

/// The training pairs of `inputs` (`.libsvm` files as they are, everything
/// else as demonstrations; demonstrations first, then the LIBSVM files in
/// the order given) and their provenance.
pub fn training_data(inputs: &[PathBuf]) -> lrc::Result<(Vec<(WindowKey, Label)>, Provenance)> {
    let (libsvm, demos): (Vec<PathBuf>, Vec<PathBuf>) = inputs
        .iter()
        .cloned()
        .partition(|p| p.extension().is_some_and(|e| e == "libsvm"));
    let mut data = Vec::new();
    let mut hashes = Vec::new();
    if !demos.is_empty() {
        let set = lrc::demo::load(&demos)?;
        lrc::controllers::check_teachers(&set)?;
        let ts = lrc::dataset::TrainingSet::from_demos(&set);
        data.extend(ts.samples.iter().map(|s| (s.key, s.label)));
        hashes.extend(set.files.iter().map(|f| InputHash {
            path: f.path.clone(),
            sha256: f.sha256.clone(),
        }));
    }
    for path in &libsvm {
        let source = lrc::io::read_source(path)?;
        data.extend(
            lrc::dataset::read_libsvm(&source)?
                .into_iter()
                .map(|(l, k)| (k, l)),
        );
        hashes.extend(Provenance::of_sources(std::slice::from_ref(&source)).inputs);
    }
    let files: Vec<String> = hashes.iter().map(|h| h.path.clone()).collect();
    lrc::learn::check_classes(&data, &files)?;
    Ok((
        data,
        Provenance {
            inputs: hashes,
            ..Provenance::default()
        },
    ))
}
