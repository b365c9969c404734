#!/usr/bin/env python3
"""Reads lrc's LIBSVM training set with scikit-learn, as an outside tool would.

Usage:
    cargo run --release --locked -- samples demos/ --format libsvm -o /tmp/samples.libsvm
    python3 scripts/check_libsvm.py /tmp/samples.libsvm

Prints the matrix shape (samples x 50 features) and the count per class
(0 STAY, 1 N, 2 NE, 3 E, 4 SE, 5 S, 6 SW, 7 W, 8 NW). Needs scikit-learn
(`pip install scikit-learn`); lrc's own tests never run this script.
"""

import sys
from collections import Counter

from sklearn.datasets import load_svmlight_file

NAMES = ["STAY", "N", "NE", "E", "SE", "S", "SW", "W", "NW"]


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    x, y = load_svmlight_file(sys.argv[1], n_features=50)
    print(f"shape: {x.shape[0]} samples x {x.shape[1]} features, {x.nnz} set bits")
    counts = Counter(int(label) for label in y)
    print("classes: " + "  ".join(f"{NAMES[c]} {counts.get(c, 0)}" for c in range(9)))
    # Every row has the centre robot bit (feature 25, index 24) and no
    # value other than 1.
    assert (x[:, 24].toarray() == 1).all(), "a window without its centre module"
    assert set(x.data) <= {1.0}, "a feature value other than 1"
    print("every window has its centre module; all values are 1")


if __name__ == "__main__":
    main()
