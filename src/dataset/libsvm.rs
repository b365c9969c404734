//! The LIBSVM text form of a training set, written and read.
//!
//! One line per sample: `label idx:1 idx:1 …`, the label its number (0
//! STAY, 1..8 N..NW) and the indices the 1-based numbers of the key's set
//! bits (bit i is feature i + 1), ascending. LIBSVM, scikit-learn's
//! `load_svmlight_file(…, n_features=50)` and lrc itself read the same
//! file. The reader is strict where a mistake would silently change the
//! data (indices out of 1..=50, values other than 0 and 1, unsorted or
//! repeated indices, keys that break the window invariants) and every
//! complaint is located.

use crate::diag::{Diagnostic, Result, Source};
use crate::lattice::{Label, WindowKey};

use super::TrainingSet;

/// The set as LIBSVM text, one line per sample, in sample order.
pub fn write_libsvm(set: &TrainingSet) -> String {
    libsvm_text(set.samples.iter().map(|s| (s.key, s.label)))
}

/// Labelled windows as LIBSVM text, one line each, in the order given.
pub fn libsvm_text(samples: impl IntoIterator<Item = (WindowKey, Label)>) -> String {
    let mut out = String::new();
    for (key, label) in samples {
        out.push_str(&label.index().to_string());
        let bits = key.bits();
        for i in 0..crate::runtime::KEY_BITS {
            if bits >> i & 1 == 1 {
                out.push_str(&format!(" {}:1", i + 1));
            }
        }
        out.push('\n');
    }
    out
}

/// Reads LIBSVM text: blank lines and `#` comments are skipped; a value of
/// 0 means "not set".
pub fn read_libsvm(source: &Source) -> Result<Vec<(Label, WindowKey)>> {
    let mut out = Vec::new();
    // Lines end as in lrc's other readers (and its diagnostics): `\n`,
    // `\r\n` or a lone `\r`.
    for (start, line) in crate::diag::lines(&source.text) {
        let content = line.split('#').next().unwrap_or("");
        let mut tokens = tokens(content, start).peekable();
        let Some((label_at, label_text)) = tokens.next() else {
            continue;
        };
        let label = label_text
            .parse::<u8>()
            .ok()
            .and_then(Label::from_index)
            .ok_or_else(|| {
                Diagnostic::at(
                    source,
                    label_at,
                    format!("`{label_text}` is not a label: expected a number 0..=8"),
                )
            })?;
        let mut bits = 0u64;
        let mut last = 0u32;
        for (at, tok) in tokens {
            let bad = |what: &str| Diagnostic::at(source, at, format!("`{tok}`: {what}"));
            let (idx, value) = tok
                .split_once(':')
                .ok_or_else(|| bad("expected index:value"))?;
            let idx: u32 = idx
                .parse()
                .ok()
                .filter(|i| (1..=crate::runtime::KEY_BITS).contains(i))
                .ok_or_else(|| bad("the index must be a number 1..=50"))?;
            if idx <= last {
                return Err(bad("indices must be ascending, each at most once").into());
            }
            last = idx;
            match value {
                "1" => bits |= 1 << (idx - 1),
                "0" => {}
                _ => return Err(bad("the value must be 1 (or 0 for not set)").into()),
            }
        }
        let key = WindowKey::from_bits(bits).map_err(|e| {
            Diagnostic::at(
                source,
                label_at,
                format!("these features are not a window: {e}"),
            )
        })?;
        out.push((label, key));
    }
    Ok(out)
}

/// The whitespace-separated words of `line` with their byte offsets.
fn tokens(line: &str, start: usize) -> impl Iterator<Item = (usize, &str)> {
    line.split([' ', '\t', '\n', '\r'])
        .scan(start, |at, w| {
            let here = *at;
            *at += w.len() + 1;
            Some((here, w))
        })
        .filter(|(_, w)| !w.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::{Origin, Sample};
    use crate::lattice::Pos;

    fn read(text: &str) -> Result<Vec<(Label, WindowKey)>> {
        read_libsvm(&Source::new("s.libsvm", text))
    }

    #[test]
    fn writes_one_based_indices_of_set_bits() {
        let key = WindowKey::LONE.with_cell(11, crate::lattice::Cell::Module);
        let set = TrainingSet {
            samples: vec![Sample {
                key,
                label: Label::NE,
                origin: Origin {
                    demo: 0,
                    move_index: 0,
                    at: Pos::new(0, 0),
                },
            }],
            demos: vec![],
            files: vec![],
        };
        // Bits 22 and 24 are features 23 and 25.
        assert_eq!(write_libsvm(&set), "2 23:1 25:1\n");
        assert_eq!(read("2 23:1 25:1\n").unwrap(), [(Label::NE, key)]);
    }

    #[test]
    fn zeros_comments_and_blank_lines_are_accepted() {
        let got = read("# header\n\n0 3:0 25:1 # lone\n").unwrap();
        assert_eq!(got, [(Label::Stay, WindowKey::LONE)]);
    }

    #[test]
    fn bad_lines_are_located() {
        let cases = [
            ("9 25:1\n", "s.libsvm:1:1: error: `9` is not a label"),
            ("0 25:1\n0 51:1\n", "s.libsvm:2:3: error: `51:1`: the index must be a number 1..=50"),
            ("0 25:2\n", "s.libsvm:1:3: error: `25:2`: the value must be 1"),
            ("0 25:1 3:1\n", "s.libsvm:1:8: error: `3:1`: indices must be ascending"),
            ("0 25\n", "s.libsvm:1:3: error: `25`: expected index:value"),
            ("0 1:1\n", "s.libsvm:1:1: error: these features are not a window: the centre cell is not a module"),
            ("0 1:1 2:1 25:1\n", "s.libsvm:1:1: error: these features are not a window: cell 0 is both robot and obstacle"),
        ];
        for (text, want) in cases {
            let got = read(text).unwrap_err().to_string();
            assert!(got.starts_with(want), "{text:?}: {got}");
        }
    }
}
